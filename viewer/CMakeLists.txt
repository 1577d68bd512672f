# bubbles::viewer: the OpenGL 3.3 renderer, headless PNG rendering (EGL surfaceless on Mesa) and
# the interactive GLFW + Dear ImGui window. The only library that links OpenGL.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)  # libepoxy-dev: GL and EGL loader
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # libimgui-dev: carries the GLFW/GL3 back ends
find_package(glfw3 3.3 REQUIRED)                         # libglfw3-dev
find_package(PNG REQUIRED)                               # libpng-dev

file(GLOB BUBBLES_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bubbles_viewer ${BUBBLES_VIEWER_SOURCES})
add_library(bubbles::viewer ALIAS bubbles_viewer)
target_include_directories(bubbles_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bubbles_viewer PUBLIC bubbles::io bubbles::flow bubbles::geometry
  PRIVATE PkgConfig::EPOXY PkgConfig::IMGUI glfw PNG::PNG TBB::tbb Threads::Threads ${CMAKE_DL_LIBS}
  bubbles_warnings)

if(BUBBLES_BUILD_BENCH)
  # bench_viewer: frame time of the renderer on the software rasterizer, vertex-buffer build apart.
  find_package(benchmark REQUIRED)
  add_executable(bench_viewer ${PROJECT_SOURCE_DIR}/bench/bench_viewer.cpp)
  target_link_libraries(bench_viewer PRIVATE bubbles::viewer benchmark::benchmark bubbles_warnings)
endif()
