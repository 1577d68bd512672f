# The ParaView plugin BubblesPlugin with the StreamBubbles filter (docs/paraview.md).
# BUBBLES_PARAVIEW: AUTO builds it when ParaView's CMake package is found, ON makes a missing
# ParaView an error, OFF skips this folder (top-level CMakeLists.txt). VTK and ParaView headers
# appear only below this folder.
#
# Only the ParaView modules the plugin needs are requested: ParaView's config then looks for the
# third-party packages of those modules only (docs/dependencies.md lists them), not for Qt, FFmpeg
# or GDAL, which the GUI and readers use but a server-side plugin does not.
enable_language(C)  # FindMPI's C component (the project itself is C++ only)
# Debian's ParaView is built with MPI: its VTK::mpi target links MPI::MPI_C, which ParaView's
# config does not define when only these components are asked for.
if(BUBBLES_PARAVIEW STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS C)
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
else()
  # ParaView's config makes a missing double-conversion a hard error even when asked QUIET, so
  # AUTO checks for it first (libdouble-conversion-dev, docs/dependencies.md).
  find_package(MPI QUIET COMPONENTS C)
  find_path(BUBBLES_DOUBLE_CONVERSION_INCLUDE double-conversion/double-conversion.h)
  if(MPI_C_FOUND AND BUBBLES_DOUBLE_CONVERSION_INCLUDE)
    find_package(ParaView 5.11 QUIET COMPONENTS RemotingCore RemotingServerManager)
  endif()
  if(NOT ParaView_FOUND)
    message(STATUS "ParaView plugin: not built (BUBBLES_PARAVIEW=AUTO and ParaView 5.11's CMake "
                   "package, MPI or double-conversion was not found; scripts/install-deps.sh installs them)")
    return()
  endif()
endif()
find_program(BUBBLES_PVBATCH pvbatch HINTS ${ParaView_PREFIX_PATH}/bin)
find_program(BUBBLES_MPIEXEC NAMES mpiexec mpirun)
message(STATUS "ParaView plugin: building BubblesPlugin against ParaView ${ParaView_VERSION} "
               "(VTK ${VTK_VERSION}); pvbatch: ${BUBBLES_PVBATCH}")

# ParaView plugins are shared objects with their VTK modules as shared libraries next to them;
# only this folder builds shared (the core libraries stay static and are linked in, PIC).
set(BUILD_SHARED_LIBS ON)
include(GNUInstallDirs)
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/plugin/paraview.plugin"
  PROVIDES_PLUGINS bubbles_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
  PLUGINS ${bubbles_plugins}
  # The in-GUI help is compiled with Qt's qhelpgenerator; the filter's documentation is in the
  # server-manager XML (tooltips) and docs/paraview.md, so no Qt development package is needed.
  DISABLE_XML_DOCUMENTATION ON)

if(BUBBLES_BUILD_TESTS AND BUBBLES_PVBATCH)
  enable_testing()  # the top level enables it after this folder is added
  add_subdirectory(tests)
endif()
