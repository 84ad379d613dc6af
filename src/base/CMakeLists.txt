# base: errors, clock, atomic files, CSV and JSON writers, constants, version.
ds_layer(base SOURCES error.c clock.c file.c csv.c csv_read.c json.c json_parse.c sha256.c utf8.c version.c)
