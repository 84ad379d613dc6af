ds_layer(base SOURCES low.c)
