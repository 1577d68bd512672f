# libFuzzer targets, one per reader (docs/reliability.md). Built only with BUBBLES_BUILD_FUZZ=ON and clang.
# For coverage-guided fuzzing of the project's own code, configure with
#   CMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined"
# (scripts/fuzz.sh does), so that the libraries are instrumented too; the targets themselves
# link libFuzzer's main. OpenMesh is Debian's prebuilt library: its readers run under the
# sanitizers' interceptors but without coverage feedback or ASan instrumentation.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "BUBBLES_BUILD_FUZZ needs clang (libFuzzer); the fuzz targets are not built")
  return()
endif()

foreach(target off ply obj stl vtk vtk_xml plot3d scene)
  if(target MATCHES "^(off|ply|obj|stl)$")
    # The four mesh readers share one source: only the file's extension differs.
    add_executable(fuzz_${target} fuzz_mesh.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE BUBBLES_FUZZ_MESH_EXT=".${target}")
  else()
    add_executable(fuzz_${target} fuzz_${target}.cpp)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE bubbles::io bubbles_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(fuzz_${target} PRIVATE BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_custom_target(fuzz_all DEPENDS fuzz_off fuzz_ply fuzz_obj fuzz_stl fuzz_vtk fuzz_vtk_xml fuzz_plot3d
                                   fuzz_scene)
