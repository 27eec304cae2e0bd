# `import wmsim`, tested from ctest with the Python the module was built for; one ctest per case.
# In the sanitizer build the module needs the sanitizers' runtimes in a Python that has none
# (WMSIM_PYTHON_PRELOAD, tests/CMakeLists.txt).
set(preload "${WMSIM_PYTHON_PRELOAD}")
foreach(case run_matches_the_command_line sweep_pools_seeds_as_the_command_line_does a_grid_sweep_matches_the_command_lines
    a_one_at_a_time_sweep_matches_the_command_lines
    a_match_gives_the_opponents_statistics_and_samples
    threads_change_no_number
    plugins_and_bad_input
    a_sweep_is_planned_as_the_command_line_plans_it
    a_space_filling_design_is_planned_as_the_command_line_plans_it
    a_failing_plugin_raises_plugin_error_and_the_interpreter_lives_on)
  add_test(NAME python/Module.${case}
    COMMAND ${Python_EXECUTABLE} -m unittest -v wmsim_module_test.Module.test_${case}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python/Module.${case} PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;WMSIM_EXE=$<TARGET_FILE:wmsim>;WMSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;${preload}")
endforeach()
