# New base-layer sources of this branch (the readers and the digest that
# `drillscope compare` needs); the lead's restructure lists them in
# src/base/CMakeLists.txt.
set(DS_BASE_NEW_SOURCES
  src/base/json_parse.c
  src/base/sha256.c
  src/base/csv_read.c
)
