# bench_surface: bubble surfaces and their verification against OpenSubdiv, OpenMesh and CGAL.
add_executable(bench_surface bench_loop.cpp bench_verify.cpp main.cpp)
target_link_libraries(bench_surface PRIVATE bubbles::geometry benchmark::benchmark
                      CGAL::CGAL OpenSubdiv::osdCPU OpenMeshTools bubbles_warnings)

# bench_advect: lock-step RK4 advection through a 64^3 grid, serial and on several threads; its
# seeds and end points are compared with VTK's vtkStreamTracer by bench/vtk_stream_tracer.py
# (scripts/bench-advect.sh runs both).
add_executable(bench_advect bench_advect.cpp)
target_link_libraries(bench_advect PRIVATE bubbles::io bubbles::flow bubbles::geometry TBB::tbb
                      bubbles_warnings)

# bench_population: one Simulation step of 1000 bubbles with their depth-2 surfaces, 1 vs 2
# threads.
add_executable(bench_population bench_population.cpp)
target_link_libraries(bench_population PRIVATE bubbles::flow bubbles::geometry bubbles_warnings)

# soak: 10,000 bubbles for 1000 steps with break on; time, live count and memory every 100 steps.
add_executable(soak soak.cpp)
target_link_libraries(soak PRIVATE bubbles::flow bubbles::geometry bubbles_warnings)

# bench_vtp: one Fig. 15 step as .vtp, inline base64 (io::to_vtp) against the raw appended
# encoding written before, in the same run.
add_executable(bench_vtp bench_vtp.cpp)
target_link_libraries(bench_vtp PRIVATE bubbles::io bubbles::flow bubbles::geometry bubbles_warnings)
target_compile_definitions(bench_vtp PRIVATE BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
