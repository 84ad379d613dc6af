# config: units, the INI reader, the key table, scenarios and overrides.
ds_layer(config DEPENDS base core SOURCES units.c ini.c config.c map_spec.c)
