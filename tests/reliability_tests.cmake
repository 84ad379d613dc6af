# Reliability and security (issue #14): the JSON writer, and the attack
# table run against the built program, in three parts of a few seconds each.
ds_add_test(test_json ${CMAKE_CURRENT_LIST_DIR}/test_json.c)
add_executable(test_attack ${CMAKE_CURRENT_LIST_DIR}/test_attack.c)
target_include_directories(test_attack PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_attack PRIVATE ${DS_WARNINGS})
add_test(NAME test_attack_outputs
         COMMAND test_attack $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_attack_outputs "non-regular" "blank" "link")
add_test(NAME test_attack_runs
         COMMAND test_attack $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_attack_runs "temporaries" "checked" "rerun" "json")
add_test(NAME test_attack_merge
         COMMAND test_attack $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_attack_merge "merge")
set_tests_properties(test_attack_outputs test_attack_runs test_attack_merge PROPERTIES LABELS e2e)
