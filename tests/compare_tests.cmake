# drillscope compare: the readers it needs, the comparison, its outputs, the
# inline player, the CI pipelines and the pages in a browser.
ds_add_test(test_sha256 ${CMAKE_CURRENT_LIST_DIR}/test_sha256.c)
ds_add_test(test_json_parse ${CMAKE_CURRENT_LIST_DIR}/test_json_parse.c)
ds_add_test(test_csv_read ${CMAKE_CURRENT_LIST_DIR}/test_csv_read.c)
# the comparison, and the program end to end on directories the test makes (~2 s)
add_executable(test_compare ${CMAKE_CURRENT_LIST_DIR}/test_compare.c)
target_include_directories(test_compare PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_compare PRIVATE ${DS_WARNINGS})
target_link_libraries(test_compare PRIVATE drillscope)
add_test(NAME test_compare
         COMMAND test_compare $<TARGET_FILE:drillscope_cli> ${PROJECT_BINARY_DIR}/test_compare_work)
set_tests_properties(test_compare PROPERTIES LABELS unit)
# The diff page and the inline player in headless Chromium (skipped, with
# how to install it, when there is no browser).
add_executable(test_browser ${CMAKE_CURRENT_LIST_DIR}/test_browser.c)
target_include_directories(test_browser PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_browser PRIVATE ${DS_WARNINGS})
target_link_libraries(test_browser PRIVATE drillscope)
add_test(NAME test_browser
         COMMAND test_browser $<TARGET_FILE:drillscope_cli> ${PROJECT_BINARY_DIR}/test_browser_work
                 ${CMAKE_CURRENT_LIST_DIR}/configs/report_small.ini)
set_tests_properties(test_browser PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 300)
# The CI pipelines parse as YAML and run README's commands (python3 with
# python3-yaml; a missing python3 fails with what to install).
add_test(NAME test_pipelines
         COMMAND sh -c "command -v python3 >/dev/null || { echo 'test_pipelines: python3 is missing: apt-get install python3 python3-yaml' >&2; exit 1; }; exec python3 \"$0\" \"$1\""
                 ${CMAKE_CURRENT_LIST_DIR}/test_pipelines.py ${PROJECT_SOURCE_DIR})
set_tests_properties(test_pipelines PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
# libFuzzer target for the JSON and CSV readers (sources compiled in, for
# the fuzzer's coverage instrumentation).
if(DS_FUZZ)
  add_executable(fuzz_readers ${CMAKE_CURRENT_LIST_DIR}/fuzz_readers.c
    ${PROJECT_SOURCE_DIR}/src/base/json_parse.c ${PROJECT_SOURCE_DIR}/src/base/csv_read.c
    ${PROJECT_SOURCE_DIR}/src/base/file.c ${PROJECT_SOURCE_DIR}/src/base/utf8.c
    ${PROJECT_SOURCE_DIR}/src/base/error.c)
  target_include_directories(fuzz_readers PRIVATE ${PROJECT_SOURCE_DIR}/include
    ${DS_LAYER_INCLUDE_DIRS})
  target_compile_options(fuzz_readers PRIVATE ${DS_WARNINGS} -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all)
  target_link_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_readers PRIVATE m)
endif()
