find_package(GTest REQUIRED)
include(GoogleTest)
# One test program per source folder, mirroring the sources.
foreach(folder geometry flow io apps viewer)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(_srcs)
    add_executable(test_${folder} ${_srcs})
    target_link_libraries(test_${folder} PRIVATE bubbles::io bubbles::flow bubbles::geometry GTest::gtest_main
                          bubbles_warnings)
    target_compile_definitions(test_${folder} PRIVATE
      BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      BUBBLES_EXE="$<TARGET_FILE:bubbles>")
    add_dependencies(test_${folder} bubbles)
    if(folder STREQUAL "viewer")
      # Scenes with colour.array loaded as render and view load them (apps/view_scene.h).
      target_sources(test_${folder} PRIVATE ${PROJECT_SOURCE_DIR}/apps/view_scene.cpp)
      target_link_libraries(test_${folder} PRIVATE bubbles::viewer)
    endif()
    if(folder STREQUAL "apps")
      # The scene-to-viewer mapping and the viewer's Save hook (apps/view_scene.h), called directly.
      target_sources(test_${folder} PRIVATE ${PROJECT_SOURCE_DIR}/apps/view_scene.cpp)
      target_link_libraries(test_${folder} PRIVATE bubbles::viewer)
    endif()
    if(folder STREQUAL "io")
      # The gzip-bomb test writes its bomb with zlib.
      target_link_libraries(test_${folder} PRIVATE ZLIB::ZLIB)
    endif()
    if(folder STREQUAL "geometry")
      # These tests compare with CGAL's own calls, which need CGAL's compile options.
      target_link_libraries(test_${folder} PRIVATE CGAL::CGAL)
    endif()
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# io.vtk_readers: VTK's own readers (python3-vtk9 for /usr/bin/python3) read the .vtp, .pvd and
# .ply files that a small writer program produces (tests/io/read_with_vtk.py).
add_executable(write_vtk_fixtures io/fixtures/write_vtk_fixtures.cpp)
target_link_libraries(write_vtk_fixtures PRIVATE bubbles::io nlohmann_json::nlohmann_json
                      bubbles_warnings)
find_program(BUBBLES_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BUBBLES_PYTHON3)
  execute_process(COMMAND ${BUBBLES_PYTHON3} -c
                  "import vtkmodules.vtkIOXML, vtkmodules.vtkIOPLY"
                  RESULT_VARIABLE _bubbles_vtk_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(BUBBLES_PYTHON3 AND NOT _bubbles_vtk_missing)
  add_test(NAME io.vtk_readers
           COMMAND ${BUBBLES_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/io/read_with_vtk.py
                   --writer $<TARGET_FILE:write_vtk_fixtures> --bubbles $<TARGET_FILE:bubbles>
                   --scenes ${PROJECT_SOURCE_DIR}/data/scenes)
else()
  message(STATUS "io.vtk_readers not registered: /usr/bin/python3 with VTK (python3-vtk9) not found")
endif()

# io.vtk_xml_readers: VTK's own XML writers (python3-vtk9 or python3-paraview) write image,
# rectilinear and structured grids in every mode, pieces and a .vtm; io::read_vtk_dataset (through
# dump_vtk_xml) must read the values VTK wrote, and VTK's readers read where they can
# (tests/io/vtk_xml_with_vtk.py). The script exits 77, a ctest SKIP, only when /usr/bin/python3
# has no VTK.
add_executable(dump_vtk_xml io/fixtures/vtk_xml/dump_vtk_xml.cpp)
target_link_libraries(dump_vtk_xml PRIVATE bubbles::io nlohmann_json::nlohmann_json bubbles_warnings)
if(BUBBLES_PYTHON3)
  add_test(NAME io.vtk_xml_readers
           COMMAND ${BUBBLES_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_xml_with_vtk.py
                   --reader $<TARGET_FILE:dump_vtk_xml>)
  set_tests_properties(io.vtk_xml_readers PROPERTIES SKIP_RETURN_CODE 77)
endif()

# clients.meshlab: MeshLab itself (meshlabserver under xvfb-run) measures every kind of bubble
# file (tests/clients/meshlab_check.py): two-manifold, no hole, one component per bubble, its
# volume equal to the project's. Exits 77, a ctest SKIP, only when MeshLab is not installed.
if(BUBBLES_PYTHON3)
  add_test(NAME clients.meshlab
           COMMAND ${BUBBLES_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/clients/meshlab_check.py
                   --bubbles $<TARGET_FILE:bubbles> --scenes ${PROJECT_SOURCE_DIR}/data/scenes)
  set_tests_properties(clients.meshlab PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# install.find_package: `cmake --install` into a fresh prefix, then an outside project finds the
# package with find_package(bubbles), builds against it and runs (tests/install/).
# Not in a sanitizer build: the outside project would need the sanitizers' runtime flags too.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "install.find_package not registered in a sanitizer build")
else()
  add_test(NAME install.find_package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.find_package PROPERTIES TIMEOUT 900)
endif()
