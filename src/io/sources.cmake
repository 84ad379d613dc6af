# Sources of src/io (config, files, PNG/CSV/JSON/HTML writers), listed explicitly.
set(DS_IO_SOURCES
  src/io/file.c
  src/io/csv.c
  src/io/json.c
  src/io/results.c
  src/io/report.c
  src/io/report_summary.c
  src/io/report_html.c
  src/io/report_figures.c
  src/io/units.c
  src/io/ini.c
  src/io/config.c
  src/io/deflate.c
  src/io/png.c
)
