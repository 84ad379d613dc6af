# One small test program per module; each registers itself with ds_add_test.
function(ds_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${DS_WARNINGS})
  target_link_libraries(${name} PRIVATE drillscope)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit
    ENVIRONMENT "DS_SOURCE_DIR=${PROJECT_SOURCE_DIR};DS_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# Each area keeps its own list so parallel work does not collide.
foreach(area core config font render plot cli animate compare reliability)
  include(${CMAKE_CURRENT_LIST_DIR}/${area}_tests.cmake OPTIONAL)
endforeach()

# The formatting: every C file against .clang-format (skipped without
# clang-format).
add_test(NAME check_format COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_format.sh)
set_tests_properties(check_format PROPERTIES LABELS format SKIP_RETURN_CODE 77)

# The layering: every include points down the layers' link graph, no cycle;
# the two fixtures show that an upward include and a cycle are caught.
add_test(NAME check_layers COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_LIST_DIR}/layers/check_layers.cmake)
add_test(NAME check_layers_catches_upward COMMAND ${CMAKE_COMMAND}
         -DROOT=${CMAKE_CURRENT_LIST_DIR}/layers/upward -P ${CMAKE_CURRENT_LIST_DIR}/layers/check_layers.cmake)
set_tests_properties(check_layers_catches_upward PROPERTIES PASS_REGULAR_EXPRESSION
  "src/base/low.c: includes \"ds_high.h\" of layer core, which base does not link")
add_test(NAME check_layers_catches_cycle COMMAND ${CMAKE_COMMAND}
         -DROOT=${CMAKE_CURRENT_LIST_DIR}/layers/cycle -P ${CMAKE_CURRENT_LIST_DIR}/layers/check_layers.cmake)
set_tests_properties(check_layers_catches_cycle PROPERTIES PASS_REGULAR_EXPRESSION
  "link graph has a cycle among: a;b")
set_tests_properties(check_layers check_layers_catches_upward check_layers_catches_cycle
                     PROPERTIES LABELS unit)
