# cli: the drillscope program: subcommands, progress, exit codes.
ds_layer(cli DEPENDS bench report
  SOURCES main.c common.c cmd_params.c cmd_simulate.c cmd_keys.c cmd_bench.c cmd_animate.c
          cmd_report.c progress.c cmd_plot.c cmd_compare.c cmd_stability.c cmd_map.c)
# where `cmake --install` puts the configurations (found by name from any directory)
target_compile_definitions(ds_cli PRIVATE
  DS_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/drillscope")
