# New report-layer sources of this branch (compare, the inline player); the
# lead's restructure lists them in src/report/CMakeLists.txt.
set(DS_REPORT_NEW_SOURCES
  src/report/compare_rules.c
  src/report/compare.c
  src/report/compare_report.c
  src/report/player.c
)
