# One small test program per module; each registers itself with ds_add_test.
function(ds_add_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE ${DS_WARNINGS})
  target_link_libraries(${name} PRIVATE drillscope)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit
    ENVIRONMENT "DS_SOURCE_DIR=${PROJECT_SOURCE_DIR};DS_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# Each area keeps its own list so parallel work does not collide.
foreach(area core config font render plot cli animate reliability)
  include(${CMAKE_CURRENT_LIST_DIR}/${area}_tests.cmake OPTIONAL)
endforeach()
