/* drillscope plot: one scenario's time-series figure and E-S diagram. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ds_figures.h"
#include "ds_file.h"
#include "drillscope/ds_record.h"

static void help(void) {
    printf("usage: drillscope plot CONFIG --scenario NAME -o DIR [--set section.key=value]...\n"
           "                       [--size WxH] [--quiet]\n\n"
           "Runs one scenario and writes, in DIR (created if needed):\n"
           "  NAME_timeseries.png  bit axial velocity, WOB (W, W_c, W_f, W_f,max), TOB, bit\n"
           "                       rotary speed and, for the tool model, tool contraction;\n"
           "                       axial-stick intervals shaded; every sample drawn\n"
           "  NAME_es.png          E-S diagram: friction line, cutting point, the run's state\n"
           "                       point and its instantaneous trajectory over the window\n"
           "each with a CSV of exactly the plotted data beside it (NAME_*.csv).\n"
           "--size sets the time-series figure (default 1280x960); the E-S diagram is\n"
           "0.7 W x 0.75 H.  A run that leaves the model's domain is still plotted up to the\n"
           "stop, with the reason in the figure, and exits with 1.\n");
}

static int parse_size(const char *s, int *w, int *h) {
    char x = 0, extra = 0;
    return sscanf(s, "%d%c%d%c", w, &x, h, &extra) == 3 && (x == 'x' || x == 'X') && *w >= 320 &&
           *h >= 240 && *w <= 8192 && *h <= 8192;
}

int ds_cmd_plot(int argc, char **argv) {
    ds_cli_common c = {0};
    const char *dir = NULL;
    int w = 1280, h = 960;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help();
            return DS_EXIT_OK;
        }
        if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0) {
            if (!(dir = ds_cli_path(argc, argv, &i, "plot"))) return DS_EXIT_USAGE;
            continue;
        }
        if (strcmp(argv[i], "--size") == 0) {
            const char *v = ds_cli_value(argc, argv, &i, "plot");
            if (!v) return DS_EXIT_USAGE;
            if (!parse_size(v, &w, &h)) {
                ds_cli_error("plot", "--size '%s': expected WxH, 320x240 to 8192x8192", v);
                return DS_EXIT_USAGE;
            }
            continue;
        }
        int r = ds_cli_common_arg(&c, argc, argv, &i, "plot");
        if (r < 0) return DS_EXIT_USAGE;
        if (r == 0) {
            ds_cli_error("plot", "unknown option '%s' (see --help)", argv[i]);
            return DS_EXIT_USAGE;
        }
    }
    if (!c.config || !c.scenario || !dir) {
        ds_cli_error("plot", "needs CONFIG, --scenario NAME and -o DIR (see --help)");
        return DS_EXIT_USAGE;
    }
    ds_scenario s;
    int rc = ds_cli_load_scenario(&c, &s);
    if (rc) return rc;
    ds_error err;
    ds_record rec;
    ds_record_init(&rec);
    rc = ds_record_run(&s.phys, &s.run, ds_cli_interrupt_flag(), &rec, &err);
    if (rc == DS_STOP_INTERRUPTED) {
        ds_record_free(&rec);
        fprintf(stderr, "drillscope plot: interrupted; nothing written\n");
        return DS_EXIT_INTERRUPTED;
    }
    if (rc < 0) {
        fprintf(stderr, "%s: scenario %s: %s\n", c.config, s.name, err.message);
        ds_record_free(&rec);
        return ds_cli_exit_code(rc);
    }
    ds_remove_temporaries(dir, DS_TEMP_DIR_ONLY); /* the leftovers of killed runs */
    int wes = (int)(0.7 * w), hes = (int)(0.75 * h);
    rc = ds_figures_write_run(NULL, &rec, &s, dir, w, h, wes, hes, &err);
    int status = rec.status;
    if (rc != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        ds_record_free(&rec);
        return ds_cli_exit_code(rc);
    }
    if (status != DS_OK)
        fprintf(stderr, "%s: scenario %s stopped outside the model: %s\n", c.config, s.name,
                rec.stats.message);
    else if (!c.quiet)
        fprintf(stderr, "%s: wrote %s/%s_timeseries.{png,csv} and %s/%s_es.{png,csv}\n", s.name,
                dir, s.name, dir, s.name);
    ds_record_free(&rec);
    return status != DS_OK ? ds_cli_exit_code(status) : DS_EXIT_OK;
}
