# bubbles::io: scenes, mesh export (the project's own OFF/PLY writers) and import (PLY its own,
# OFF/OBJ/STL through OpenMesh IO), the run's series writer and output directory, atomic file
# writes, and the field readers (VTK legacy and XML, PLOT3D; gzip input through zlib). Scenes are
# read in scene_parse.cpp and scene_seeds.cpp through the JSON key reader of scene_json.cpp
# (internal, not installed: cmake/install.cmake) and built in scene_build.cpp; the glob picks
# every source up.
file(GLOB BUBBLES_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bubbles_io ${BUBBLES_IO_SOURCES})
add_library(bubbles::io ALIAS bubbles_io)
target_link_libraries(bubbles_io PUBLIC bubbles::flow bubbles::geometry OpenMeshCore
  PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json bubbles_warnings)
# VTK XML field input (io/vtk_xml_reader*.cpp): expat parses the XML, liblz4 (no CMake config in
# Debian: pkg-config) and zlib decompress the data arrays.
find_package(EXPAT REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
target_link_libraries(bubbles_io PRIVATE EXPAT::EXPAT PkgConfig::LZ4)
