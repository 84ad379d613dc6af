# report: what drillscope writes: run figures, the animation pipeline,
# results, the paper report (tasks, parts, merge, summary, gallery), the
# frame player and the comparison of two reports.
ds_layer(report DEPENDS base core config image render
  SOURCES results.c figures.c animate.c report.c report_summary.c report_html.c report_beyond.c html.c
          report_figures.c player.c compare_rules.c compare.c compare_report.c map.c map_output.c workers.c
  PRIVATE_LIBS Threads::Threads)
