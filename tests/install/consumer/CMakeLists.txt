# An outside project that uses an installed bubbles through its CMake package.
cmake_minimum_required(VERSION 3.25)
project(bubbles_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(bubbles 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bubbles::io bubbles::flow bubbles::geometry)
