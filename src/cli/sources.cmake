# Sources of the drillscope program (src/cli), listed explicitly.
set(DS_CLI_SOURCES
  src/cli/main.c
  src/cli/common.c
  src/cli/cmd_params.c
  src/cli/cmd_simulate.c
  src/cli/cmd_keys.c
  src/cli/cmd_bench.c
  src/cli/cmd_animate.c
  src/cli/cmd_report.c
  src/cli/progress.c
  src/cli/cmd_plot.c
  src/cli/cmd_stability.c
  src/bench/bench_stability.c
)
