ds_layer(a DEPENDS b SOURCES a.c)
