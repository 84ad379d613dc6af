# One small test program per module; each registers itself with ds_add_test.
function(ds_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${DS_WARNINGS})
  target_link_libraries(${name} PRIVATE drillscope)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "DS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

include(${CMAKE_CURRENT_LIST_DIR}/core_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/io_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/render_tests.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/cli_tests.cmake OPTIONAL)
