# Simulation core tests.
ds_add_test(test_params ${CMAKE_CURRENT_LIST_DIR}/test_params.c)
ds_add_test(test_nominal ${CMAKE_CURRENT_LIST_DIR}/test_nominal.c)
ds_add_test(test_linear ${CMAKE_CURRENT_LIST_DIR}/test_linear.c)
ds_add_test(test_convergence ${CMAKE_CURRENT_LIST_DIR}/test_convergence.c)
ds_add_test(test_regimes ${CMAKE_CURRENT_LIST_DIR}/test_regimes.c)
ds_add_test(test_batch ${CMAKE_CURRENT_LIST_DIR}/test_batch.c)
ds_add_test(test_robustness ${CMAKE_CURRENT_LIST_DIR}/test_robustness.c)
ds_add_test(test_history ${CMAKE_CURRENT_LIST_DIR}/test_history.c)
