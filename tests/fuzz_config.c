/* libFuzzer target: any bytes through the loader and every scenario's
 * resolution must give DS_OK or a one-line error, never a crash. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "drillscope/ds_config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    ds_config *cfg;
    ds_error err;
    if (ds_config_load_memory((const char *)data, size, "fuzz.ini", &cfg, &err) != DS_OK) {
        if (strchr(err.message, '\n')) __builtin_trap();
        return 0;
    }
    ds_scenario s;
    static const char *const overrides[] = {"run.duration=10 s", "bit.blades=3"};
    if (ds_config_resolve(cfg, NULL, overrides, 2, &s, &err) != DS_OK && strchr(err.message, '\n'))
        __builtin_trap();
    for (int i = 0; i < ds_config_scenario_count(cfg); i++)
        if (ds_config_resolve(cfg, ds_config_scenario_name(cfg, i), NULL, 0, &s, &err) != DS_OK &&
            strchr(err.message, '\n'))
            __builtin_trap();
    ds_config_free(cfg);
    return 0;
}
