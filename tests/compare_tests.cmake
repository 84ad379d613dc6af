# drillscope compare: the readers it needs, the comparison, its outputs, the
# inline player, the CI pipelines and the pages in a browser.
ds_add_test(test_sha256 ${CMAKE_CURRENT_LIST_DIR}/test_sha256.c)
ds_add_test(test_json_parse ${CMAKE_CURRENT_LIST_DIR}/test_json_parse.c)
ds_add_test(test_csv_read ${CMAKE_CURRENT_LIST_DIR}/test_csv_read.c)
