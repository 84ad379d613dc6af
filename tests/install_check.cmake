# Installs the build into a scratch prefix as a user would, then checks what
# landed there (the program, the library, only the public headers, the
# configurations) and builds tests/install_example twice against it:
# through the CMake package and through pkg-config.  Both runs read the
# installed paper.ini.
set(prefix ${BINARY_DIR}/install-check)
file(REMOVE_RECURSE ${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cmake --install failed")
endif()
foreach(f bin/drillscope share/drillscope/paper.ini share/drillscope/teaching.ini)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "${f} not installed")
  endif()
endforeach()
file(GLOB headers RELATIVE ${prefix}/include/drillscope ${prefix}/include/drillscope/*)
list(SORT headers)
set(expected drillscope.h ds_batch.h ds_config.h ds_error.h ds_params.h ds_record.h ds_report.h
    ds_sim.h ds_version.h)
if(NOT headers STREQUAL expected)
  message(FATAL_ERROR "installed headers: ${headers}; expected only the public API: ${expected}")
endif()
set(paper ${prefix}/share/drillscope/paper.ini)

# 1. the CMake package
set(build ${prefix}/example-cmake)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install_example -B ${build}
                        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${build} RESULT_VARIABLE rc OUTPUT_QUIET)
endif()
if(rc)
  message(FATAL_ERROR "building the example through find_package(drillscope) failed")
endif()
execute_process(COMMAND ${build}/example ${paper} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "example (CMake package): ${out}")
if(rc)
  message(FATAL_ERROR "the example built through the CMake package failed")
endif()

# 2. pkg-config
file(GLOB_RECURSE pc ${prefix}/*/drillscope.pc)
if(NOT pc)
  message(FATAL_ERROR "no drillscope.pc installed")
endif()
get_filename_component(pcdir ${pc} DIRECTORY)
set(ENV{PKG_CONFIG_PATH} ${pcdir})
execute_process(COMMAND pkg-config --cflags --libs --static drillscope
                OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "pkg-config drillscope failed")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
execute_process(COMMAND cc -std=c11 -o ${prefix}/example-pc ${SOURCE_DIR}/tests/install_example/example.c
                        ${flags} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "compiling against the installed library with pkg-config failed")
endif()
execute_process(COMMAND ${prefix}/example-pc ${paper} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "example (pkg-config): ${out}")
if(rc)
  message(FATAL_ERROR "the example built with pkg-config failed")
endif()

# 3. the installed program finds its configurations by name from any directory
execute_process(COMMAND ${prefix}/bin/drillscope params paper.ini --scenario ast_120
                WORKING_DIRECTORY ${prefix} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc OR NOT out MATCHES "rev/min")
  message(FATAL_ERROR "'drillscope params paper.ini' from another directory failed (${rc})")
endif()
execute_process(COMMAND ${prefix}/bin/drillscope params no-such-config.ini
                WORKING_DIRECTORY ${prefix} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no-such-config.ini: no such file \\(looked in the current directory, .*share/drillscope")
  message(FATAL_ERROR "a configuration found nowhere: exit ${rc}, '${err}'")
endif()
