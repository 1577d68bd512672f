# `cmake --install`: the libraries bubbles::geometry, bubbles::flow and bubbles::io with their
# headers under include/bubbles/ (so `#include <bubbles/geometry/surface.h>` and the headers'
# own `#include "geometry/..."` both resolve), the `bubbles` program, and a CMake package
# (lib/cmake/bubbles) that another project uses with find_package(bubbles) and links as
# bubbles::geometry etc.; the package finds the libraries' dependencies itself.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(bubbles_geometry PROPERTIES EXPORT_NAME geometry)
set_target_properties(bubbles_flow PROPERTIES EXPORT_NAME flow)
set_target_properties(bubbles_io PROPERTIES EXPORT_NAME io)
set_target_properties(bubbles_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS bubbles_geometry bubbles_flow bubbles_io bubbles_warnings
        EXPORT bubblesTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bubbles RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Every header of the three folders is public except the internal ones excluded below (each says
# "Internal" at its top), which only the library's own sources and tests include.
foreach(folder geometry flow io)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bubbles/${folder}
          FILES_MATCHING PATTERN "*.h"
          PATTERN "fairing_pass.h" EXCLUDE
          PATTERN "radial_pass.h" EXCLUDE
          PATTERN "adaptive_refine.h" EXCLUDE
          PATTERN "kernel_lp.h" EXCLUDE
          PATTERN "mesh_checks.h" EXCLUDE
          PATTERN "mesh_text.h" EXCLUDE
          PATTERN "message_text.h" EXCLUDE
          PATTERN "obstacle_checks.h" EXCLUDE
          PATTERN "ply_read.h" EXCLUDE
          PATTERN "scene_error.h" EXCLUDE
          PATTERN "scene_json.h" EXCLUDE
          PATTERN "verify_cgal_internal.h" EXCLUDE
          PATTERN "vtk_legacy_parser.h" EXCLUDE
          PATTERN "vtk_xml_data_arrays.h" EXCLUDE
          PATTERN "vtk_xml_document.h" EXCLUDE
          PATTERN "vtk_xml_reader_file.h" EXCLUDE
          PATTERN "vtk_xml_text.h" EXCLUDE)
endforeach()
set(BUBBLES_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bubbles)
install(EXPORT bubblesTargets NAMESPACE bubbles:: DESTINATION ${BUBBLES_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/bubblesConfig.cmake.in
  ${PROJECT_BINARY_DIR}/bubblesConfig.cmake INSTALL_DESTINATION ${BUBBLES_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bubblesConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bubblesConfig.cmake
              ${PROJECT_BINARY_DIR}/bubblesConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindOpenSubdiv.cmake
        DESTINATION ${BUBBLES_CMAKE_DIR})
