/* drillscope bench: speed figures printed, never asserted (machines are
 * shared and noisy; CI runs the tests, people read these). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "ds_bench.h"

static void help(void) {
    printf("usage: drillscope bench [CONFIG] [--no-render | --render-only]\n\n"
           "Prints nanoseconds per integrator step for both models, in their stick/slip\n"
           "limit cycles and on their nominal solutions (where no switch occurs), the wall\n"
           "time of every scenario in CONFIG (default: configs/paper.ini here, else the\n"
           "installed paper.ini), how far the averages of ast_50 move when the step is\n"
           "halved, map runs per second (a 10 x 10 grid of both models around ast_50, on one\n"
           "thread and on all cores, with the projected time of a 10^4-run map; then with\n"
           "the map's approximations, early stop and warm start, and how far they move the\n"
           "averages), and the rendering figures (PNG encode, canvas figure, heatmaps with\n"
           "contours, composite frames stage by stage).  Timings are the best of several\n"
           "runs.  --render-only: the rendering figures alone.\n");
}

int ds_cmd_bench(int argc, char **argv) {
    /* a source checkout's configuration, else the installed one */
    const char *config = access("configs/paper.ini", R_OK) == 0 ? "configs/paper.ini" : "paper.ini";
    int render = 1, simulation = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            help();
            return DS_EXIT_OK;
        } else if (strcmp(argv[i], "--no-render") == 0) {
            render = 0;
        } else if (strcmp(argv[i], "--render-only") == 0) {
            simulation = 0;
        } else if (argv[i][0] != '-') {
            config = argv[i];
        } else {
            ds_cli_error("bench", "unknown option '%s' (see --help)", argv[i]);
            return DS_EXIT_USAGE;
        }
    }
    char config_path[DS_CLI_PATH_MAX];
    if (ds_cli_find_config(config, config_path) != 0) return DS_EXIT_USAGE;
    ds_config *cfg = NULL;
    ds_error err;
    if (ds_config_load(config_path, &cfg, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return DS_EXIT_USAGE;
    }
    int rc = simulation ? ds_bench_simulation(cfg, config_path, stdout, &err) : DS_OK;
    if (rc == DS_OK && simulation) rc = ds_bench_map(cfg, "ast_50", stdout, &err);
    /* linear stability: a map around the tool's 50 rev/min scenario */
    ds_scenario ast;
    if (rc == DS_OK && simulation) rc = ds_config_resolve(cfg, "ast_50", NULL, 0, &ast, &err);
    if (rc == DS_OK && simulation) {
        printf("linear stability (no simulation)\n");
        rc = ds_bench_stability(&ast.phys, DS_MODEL_TOOL, stdout, &err);
    }
    ds_config_free(cfg);
    if (rc != DS_OK) {
        fprintf(stderr, "bench: %s\n", err.message);
        return ds_cli_exit_code(rc);
    }
    if (render) {
        printf("rendering\n");
        if (ds_bench_render_base(stdout, &err) != DS_OK || ds_bench_plot(stdout, &err) != DS_OK ||
            ds_bench_heatmap(stdout, &err) != DS_OK || ds_bench_animation(stdout, &err) != DS_OK) {
            fprintf(stderr, "bench: %s\n", err.message);
            return ds_cli_exit_code(err.code);
        }
    }
    return DS_EXIT_OK;
}
