# drillscope stability as a user runs it: text, JSON to a file and to
# stdout, and the exit codes of bad input.  -DPROGRAM=... -DSOURCE_DIR=...
# -DWORK=...
set(config ${SOURCE_DIR}/configs/paper.ini)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(expect_run code out_var)
  execute_process(COMMAND ${PROGRAM} stability ${ARGN} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL code)
    message(FATAL_ERROR "stability ${ARGN}: exit ${rc}, expected ${code}\n${out}${err}")
  endif()
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_text text what)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected '${what}' in:\n${text}")
  endif()
endfunction()

# text: the table, the count, the verdict
expect_run(0 out ${config} --scenario ast_50)
expect_text("${out}" "bit on the tool spring")
expect_text("${out}" "unstable: 8 roots in the open right half plane")
expect_text("${out}" "verdict: nominal drilling is unstable")

# JSON to a file (nothing on stdout with --quiet), then to stdout
expect_run(0 out ${config} --scenario bm_50 --json ${WORK}/bm_50.json --quiet)
if(NOT out STREQUAL "")
  message(FATAL_ERROR "--quiet printed:\n${out}")
endif()
file(READ ${WORK}/bm_50.json json)
string(JSON model GET "${json}" model)
string(JSON unstable GET "${json}" unstable_count)
string(JSON n LENGTH "${json}" roots)
string(JSON growth GET "${json}" roots 0 growth_per_s)
string(JSON mode GET "${json}" roots 0 mode)
if(NOT model STREQUAL "benchmark" OR NOT unstable EQUAL 4 OR n LESS 5 OR NOT mode STREQUAL "torsional string")
  message(FATAL_ERROR "bm_50.json: model ${model}, unstable_count ${unstable}, ${n} roots, mode ${mode}")
endif()
if(growth LESS 2.36 OR growth GREATER 2.38)
  message(FATAL_ERROR "bm_50.json: growth_per_s ${growth}")
endif()
expect_run(0 out ${config} --scenario ast_120 --json -)
string(JSON unstable GET "${out}" unstable_count)
if(NOT unstable EQUAL 2)
  message(FATAL_ERROR "ast_120 --json -: unstable_count ${unstable}\n${out}")
endif()
# --set reaches it: the tool at 300 rev/min is stable
expect_run(0 out ${config} --scenario ast_50 --set drive.rotary_speed=300rpm --set run.step=1ms)
expect_text("${out}" "linearly stable")

# bad input: exit 2 and a message; nothing written
expect_run(2 out ${config} --scenario nope --json ${WORK}/nope.json)
expect_text("${out}" "unknown scenario")
expect_run(2 out ${config})
expect_run(2 out ${config} --scenario bm_50 --set drive.rotary_speed=0rpm)
expect_run(2 out ${config} --scenario bm_50 --bogus)
if(EXISTS ${WORK}/nope.json)
  message(FATAL_ERROR "a failed run wrote its JSON")
endif()
# roots it cannot resolve: exit 1, the reason, and no root printed or
# written (the tool at 1 rev/min with a 1e11 N/m spring, past the range
# the method is built for; if it ever resolves, pick another such case)
execute_process(COMMAND ${PROGRAM} stability ${config} --scenario ast_50 --json ${WORK}/hard.json
                        --set tool.spring_stiffness=1e11N/m --set drive.rotary_speed=1rpm
                        --set drive.rop=300ft/hr
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT out STREQUAL "" OR EXISTS ${WORK}/hard.json)
  message(FATAL_ERROR "unresolved roots: exit ${rc}, stdout '${out}'")
endif()
expect_text("${err}" "could not resolve")
# an unwritable output: exit 3
expect_run(3 out ${config} --scenario bm_50 --json ${WORK}/missing/dir/out.json)
