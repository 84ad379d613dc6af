# Configuration layer: units, INI reader, key table.
ds_add_test(test_units ${CMAKE_CURRENT_LIST_DIR}/test_units.c)
ds_add_test(test_config ${CMAKE_CURRENT_LIST_DIR}/test_config.c)

# libFuzzer target for the whole configuration path.  The sources are
# compiled in (rather than linking the library) so they carry the fuzzer's
# coverage instrumentation.
if(DS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DS_FUZZ needs clang (-DCMAKE_C_COMPILER=clang)")
  endif()
  add_executable(fuzz_config ${CMAKE_CURRENT_LIST_DIR}/fuzz_config.c
    ${PROJECT_SOURCE_DIR}/src/config/units.c ${PROJECT_SOURCE_DIR}/src/config/ini.c
    ${PROJECT_SOURCE_DIR}/src/base/file.c ${PROJECT_SOURCE_DIR}/src/base/utf8.c
    ${PROJECT_SOURCE_DIR}/src/config/config.c ${PROJECT_SOURCE_DIR}/src/config/map_spec.c
    ${PROJECT_SOURCE_DIR}/src/core/params.c ${PROJECT_SOURCE_DIR}/src/base/error.c)
  target_include_directories(fuzz_config PRIVATE ${DS_LAYER_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(fuzz_config PRIVATE ${DS_WARNINGS} -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=all)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_config PRIVATE m)
  add_test(NAME fuzz_config_60s COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_config>
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${PROJECT_BINARY_DIR} -DSECONDS=60
           -P ${CMAKE_CURRENT_LIST_DIR}/fuzz_run.cmake)
  set_tests_properties(fuzz_config_60s PROPERTIES LABELS fuzz TIMEOUT 600)
endif()
