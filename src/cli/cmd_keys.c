/* drillscope keys: the configuration reference, from the key table. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

int ds_cmd_keys(int argc, char **argv) {
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            printf("usage: drillscope keys\n\nLists every configuration key: name, type and "
                   "unit, default, allowed range, meaning.\n");
            return DS_EXIT_OK;
        }
        ds_cli_error("keys", "unknown option '%s'", argv[i]);
        return DS_EXIT_USAGE;
    }
    ds_config_print_keys(stdout);
    return DS_EXIT_OK;
}
