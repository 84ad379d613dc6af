ds_layer(core DEPENDS base SOURCES high.c)
