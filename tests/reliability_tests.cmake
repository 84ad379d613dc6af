# Reliability and security (issue #14): the JSON writer, and the attack
# table run against the built program.
ds_add_test(test_json ${CMAKE_CURRENT_LIST_DIR}/test_json.c)
add_executable(test_attack ${CMAKE_CURRENT_LIST_DIR}/test_attack.c)
target_include_directories(test_attack PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_attack PRIVATE ${DS_WARNINGS})
# two halves, each a few seconds: outputs and inputs; reports and merges
add_test(NAME test_attack_files
         COMMAND test_attack $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_attack_files "non-regular" "temporaries" "blank"
                 "checked" "link")
add_test(NAME test_attack_reports
         COMMAND test_attack $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_attack_reports "rerun" "json" "merge")
set_tests_properties(test_attack_files test_attack_reports PROPERTIES LABELS e2e)
