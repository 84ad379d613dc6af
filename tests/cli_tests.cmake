# The installed program and library, used as a user would.
add_test(NAME install_check
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_LIST_DIR}/install_check.cmake)
# The report end to end, sharded and not (a reduced config, ~20 s).
add_executable(test_report ${CMAKE_CURRENT_LIST_DIR}/test_report.c)
target_include_directories(test_report PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_report PRIVATE ${DS_WARNINGS})
target_link_libraries(test_report PRIVATE drillscope)
add_test(NAME test_report
         COMMAND test_report $<TARGET_FILE:drillscope_cli> ${CMAKE_CURRENT_LIST_DIR}/configs/report_small.ini
                 ${PROJECT_BINARY_DIR}/test_report_work)
# Faults: bad input, unwritable outputs, file size limit, SIGINT, bit bounce.
add_executable(test_faults ${CMAKE_CURRENT_LIST_DIR}/test_faults.c)
target_include_directories(test_faults PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_faults PRIVATE ${DS_WARNINGS})
add_test(NAME test_faults
         COMMAND test_faults $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_faults_work)
set_tests_properties(test_report test_faults PROPERTIES LABELS e2e)
# installs and links without the sanitizer runtime: not for sanitizer builds
set_tests_properties(install_check PROPERTIES LABELS install)

# One whole (small) report under valgrind memcheck, no leaks of drillscope's
# allowed (the GL driver's own are suppressed: tests/valgrind.supp).
option(DS_VALGRIND "Register the valgrind run of a whole report (label valgrind)" OFF)
if(DS_VALGRIND)
  find_program(DS_VALGRIND_EXE valgrind REQUIRED)
  add_test(NAME valgrind_report
           COMMAND ${DS_VALGRIND_EXE} --error-exitcode=1 --leak-check=full
                   --errors-for-leak-kinds=definite,indirect
                   --suppressions=${CMAKE_CURRENT_LIST_DIR}/valgrind.supp
                   $<TARGET_FILE:drillscope_cli> report ${CMAKE_CURRENT_LIST_DIR}/configs/report_tiny.ini
                   -o ${PROJECT_BINARY_DIR}/valgrind-report --quiet)
  set_tests_properties(valgrind_report PROPERTIES LABELS valgrind TIMEOUT 1200)
endif()

# Failed sweep points shown everywhere; --strict and report.expected_deviations.
add_executable(test_strict ${CMAKE_CURRENT_LIST_DIR}/test_strict.c)
target_include_directories(test_strict PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_strict PRIVATE ${DS_WARNINGS})
add_test(NAME test_strict
         COMMAND test_strict $<TARGET_FILE:drillscope_cli> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_strict_work)
set_tests_properties(test_strict PROPERTIES LABELS e2e)
# Maps end to end: cells are simulate's runs, shared runs, failed cells, bad axes.
add_executable(test_map ${CMAKE_CURRENT_LIST_DIR}/test_map.c)
target_include_directories(test_map PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(test_map PRIVATE ${DS_WARNINGS})
target_link_libraries(test_map PRIVATE drillscope)
add_test(NAME test_map
         COMMAND test_map $<TARGET_FILE:drillscope_cli> ${CMAKE_CURRENT_LIST_DIR}/configs/map_small.ini
                 ${PROJECT_BINARY_DIR}/test_map_work)
set_tests_properties(test_map PROPERTIES LABELS e2e)
