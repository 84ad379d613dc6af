# Simulation core tests.
ds_add_test(test_params ${CMAKE_CURRENT_LIST_DIR}/test_params.c)
ds_add_test(test_nominal ${CMAKE_CURRENT_LIST_DIR}/test_nominal.c)
ds_add_test(test_linear ${CMAKE_CURRENT_LIST_DIR}/test_linear.c)
ds_add_test(test_convergence ${CMAKE_CURRENT_LIST_DIR}/test_convergence.c)
ds_add_test(test_regimes ${CMAKE_CURRENT_LIST_DIR}/test_regimes.c)
ds_add_test(test_batch ${CMAKE_CURRENT_LIST_DIR}/test_batch.c)
ds_add_test(test_robustness ${CMAKE_CURRENT_LIST_DIR}/test_robustness.c)
ds_add_test(test_history ${CMAKE_CURRENT_LIST_DIR}/test_history.c)
ds_add_test(test_long_run ${CMAKE_CURRENT_LIST_DIR}/test_long_run.c)
ds_add_test(test_reference ${CMAKE_CURRENT_LIST_DIR}/test_reference.c)
ds_add_test(test_step_isa ${CMAKE_CURRENT_LIST_DIR}/test_step_isa.c)
ds_add_test(test_batch_means ${CMAKE_CURRENT_LIST_DIR}/test_batch_means.c)
ds_add_test(test_readings ${CMAKE_CURRENT_LIST_DIR}/test_readings.c)
ds_add_test(test_stability ${CMAKE_CURRENT_LIST_DIR}/test_stability.c)
# The stability command end to end (text, JSON, exit codes).
add_test(NAME stability_cli
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:drillscope_cli> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK=${PROJECT_BINARY_DIR}/stability_cli_work -P ${CMAKE_CURRENT_LIST_DIR}/stability_cli.cmake)
set_tests_properties(stability_cli PROPERTIES LABELS unit)
