# Runs the configuration fuzzer for SECONDS from a fresh corpus of every
# configuration the repository holds (good and bad).
file(REMOVE_RECURSE ${WORK}/corpus)
file(MAKE_DIRECTORY ${WORK}/corpus)
file(GLOB seeds ${SOURCE_DIR}/tests/configs_bad/*.ini ${SOURCE_DIR}/configs/*.ini
     ${SOURCE_DIR}/tests/configs/*.ini)
file(COPY ${seeds} DESTINATION ${WORK}/corpus)
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
                        -dict=${SOURCE_DIR}/tests/fuzz_config.dict -print_final_stats=1 corpus
                WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the fuzzer found a failure (exit ${rc}); the crashing input is in ${WORK}")
endif()
