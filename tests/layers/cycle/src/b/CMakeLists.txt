ds_layer(b DEPENDS a SOURCES b.c)
