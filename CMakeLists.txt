cmake_minimum_required(VERSION 3.25)
project(bubbles VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(BUBBLES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BUBBLES_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BUBBLES_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
# The optional layers on top of the core: AUTO builds them when their dependencies are found,
# ON requires them, OFF skips them. The core library, CLI and viewer never need either.
set(BUBBLES_PYTHON AUTO CACHE STRING "Build the Python module (pybind11): AUTO, ON or OFF")
set_property(CACHE BUBBLES_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(BUBBLES_PARAVIEW AUTO CACHE STRING "Build the ParaView plugin: AUTO, ON or OFF")
set_property(CACHE BUBBLES_PARAVIEW PROPERTY STRINGS AUTO ON OFF)
# The static libraries are linked into the Python module and the ParaView plugin (shared objects).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Dependencies, all from Debian packages (see docs/dependencies.md).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenSubdiv REQUIRED) # cmake/FindOpenSubdiv.cmake: Debian's config names a missing .a
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(TBB REQUIRED)                 # oneTBB (libtbb-dev): parallel over bubbles
find_package(nlohmann_json 3.10 REQUIRED)  # nlohmann-json3-dev: scene files

# Warnings for the project's own code only (third-party headers are SYSTEM).
add_library(bubbles_warnings INTERFACE)
target_compile_options(bubbles_warnings INTERFACE -Wall -Wextra
  # GCC 12 reports false maybe-uninitialized warnings inside OpenMesh property containers.
  -Wno-maybe-uninitialized)

add_subdirectory(geometry)
add_subdirectory(flow)
add_subdirectory(io)
add_subdirectory(viewer)
add_subdirectory(apps)
if(NOT BUBBLES_PYTHON STREQUAL "OFF" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
if(NOT BUBBLES_PARAVIEW STREQUAL "OFF" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/paraview/CMakeLists.txt)
  add_subdirectory(paraview)
endif()

include(cmake/install.cmake)

if(BUBBLES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BUBBLES_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(BUBBLES_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
