# The plugin's tests: pvbatch scripts, run by ctest as paraview.* (docs/paraview.md).
set(_scripts ${CMAKE_CURRENT_SOURCE_DIR})
function(bubbles_pvbatch_test name script)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${name})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME paraview.${name}
           COMMAND ${BUBBLES_PVBATCH} ${_scripts}/${script} ${ARGN}
           WORKING_DIRECTORY ${dir})
  set_tests_properties(paraview.${name} PROPERTIES
    ENVIRONMENT "BUBBLES_PARAVIEW_PLUGIN=$<TARGET_FILE:BubblesPlugin>;PYTHONPATH=${_scripts};OMPI_MCA_rmaps_base_oversubscribe=1"
    PASS_REGULAR_EXPRESSION "PASSED"
    FAIL_REGULAR_EXPRESSION "FAILED|Traceback|Segmentation|Aborted"
    TIMEOUT 600)
endfunction()

bubbles_pvbatch_test(load_and_time test_load_and_time.py)
bubbles_pvbatch_test(matches_cli test_matches_cli.py $<TARGET_FILE:bubbles>)
bubbles_pvbatch_test(obstacle_hole test_obstacle_hole.py)
bubbles_pvbatch_test(bad_inputs test_bad_inputs.py)
bubbles_pvbatch_test(walls test_walls.py)
bubbles_pvbatch_test(blanked test_blanked.py)
bubbles_pvbatch_test(walls_bluntfin test_walls_bluntfin.py ${PROJECT_SOURCE_DIR}/data/real)
bubbles_pvbatch_test(point_arrays test_point_arrays.py)
bubbles_pvbatch_test(adaptive test_adaptive.py $<TARGET_FILE:bubbles>)

# -np 2 equals -np 1: two MPI runs write their gathered outputs, a third run compares them.
if(BUBBLES_MPIEXEC)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/parallel)
  file(MAKE_DIRECTORY ${dir})
  foreach(n 1 2)
    add_test(NAME paraview.parallel_np${n}
             COMMAND ${BUBBLES_MPIEXEC} --allow-run-as-root --oversubscribe -np ${n}
                     ${BUBBLES_PVBATCH} ${_scripts}/test_parallel.py ${dir}/bubbles_np${n}.vtp ${n}
             WORKING_DIRECTORY ${dir})
    set_tests_properties(paraview.parallel_np${n} PROPERTIES
      ENVIRONMENT "BUBBLES_PARAVIEW_PLUGIN=$<TARGET_FILE:BubblesPlugin>;PYTHONPATH=${_scripts}"
      PASS_REGULAR_EXPRESSION "PASSED" FAIL_REGULAR_EXPRESSION "FAILED|Traceback|Segmentation"
      FIXTURES_SETUP bubbles_parallel_outputs RESOURCE_LOCK bubbles_parallel TIMEOUT 600)
  endforeach()
  bubbles_pvbatch_test(parallel_equal compare_outputs.py ${dir}/bubbles_np1.vtp
                       ${dir}/bubbles_np2.vtp)
  set_tests_properties(paraview.parallel_equal PROPERTIES FIXTURES_REQUIRED bubbles_parallel_outputs)
  # pvserver under MPI: the same script as a pvpython client of `mpirun -np 2 pvserver`
  # (run_pvserver.sh starts and stops the server); its bubbles must equal -np 1's too.
  find_program(BUBBLES_PVSERVER pvserver HINTS ${ParaView_PREFIX_PATH}/bin)
  find_program(BUBBLES_PVPYTHON pvpython HINTS ${ParaView_PREFIX_PATH}/bin)
  if(BUBBLES_PVSERVER AND BUBBLES_PVPYTHON)
    set(server_dir ${CMAKE_CURRENT_BINARY_DIR}/pvserver)
    file(MAKE_DIRECTORY ${server_dir})
    add_test(NAME paraview.pvserver_np2
             COMMAND bash ${_scripts}/run_pvserver.sh ${BUBBLES_MPIEXEC} ${BUBBLES_PVSERVER}
                     ${BUBBLES_PVPYTHON} ${_scripts}/test_parallel.py
                     ${server_dir}/bubbles_server.vtp
             WORKING_DIRECTORY ${server_dir})
    set_tests_properties(paraview.pvserver_np2 PROPERTIES
      ENVIRONMENT "BUBBLES_PARAVIEW_PLUGIN=$<TARGET_FILE:BubblesPlugin>;PYTHONPATH=${_scripts}"
      PASS_REGULAR_EXPRESSION "PASSED" FAIL_REGULAR_EXPRESSION "FAILED|Traceback|Segmentation"
      FIXTURES_SETUP bubbles_parallel_outputs RESOURCE_LOCK bubbles_parallel TIMEOUT 600)
    bubbles_pvbatch_test(pvserver_equal compare_outputs.py ${dir}/bubbles_np1.vtp
                         ${server_dir}/bubbles_server.vtp)
    set_tests_properties(paraview.pvserver_equal PROPERTIES
      FIXTURES_REQUIRED bubbles_parallel_outputs)
  else()
    message(STATUS "paraview.pvserver_np2 not registered: pvserver or pvpython not found")
  endif()
endif()
