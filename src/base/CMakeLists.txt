# base: errors, clock, atomic files, CSV and JSON writers, constants, version.
ds_layer(base SOURCES error.c clock.c file.c csv.c json.c version.c)
