file(GLOB BUBBLES_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(BUBBLES_BENCH_SOURCES)
  add_executable(bench_surface ${BUBBLES_BENCH_SOURCES})
  target_link_libraries(bench_surface PRIVATE bubbles::geometry benchmark::benchmark
                        CGAL::CGAL OpenSubdiv::osdCPU OpenMeshTools bubbles_warnings)
endif()
