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
