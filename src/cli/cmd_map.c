/* drillscope map: a map of the operating envelope or of the tool's design. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "ds_file.h"
#include "ds_map.h"
#include "ds_map_output.h"
#include "progress.h"

static void help(void) {
    printf("usage: drillscope map CONFIG --map NAME -o DIR [options]\n"
           "       drillscope map CONFIG --scenario BASE --x KEY=LO..HI:N[:log]\n"
           "                      --y KEY=LO..HI:N[:log] [--models benchmark,tool]\n"
           "                      [--metric M]... [--target-wob 75kN] -o DIR [options]\n\n"
           "Runs a map over two configuration keys, in every cell the base scenario with the\n"
           "cell's values (the same runs `simulate --set` gives), and writes DIR/NAME.png (one\n"
           "heatmap per metric and model), DIR/NAME.csv and DIR/NAME.json.  The first form\n"
           "reads a [map NAME] section; the second takes the axes here (NAME: --name, default\n"
           "'map').  Any number key can be an axis, in any unit of its dimension; target_wob\n"
           "is the WOB at which rop_at_wob_ft_per_hr and rop_gain are read off.\n\n"
           "metrics: wob_mean_kN, efficiency, efficiency_time_averaged_doc, mse_MPa,\n"
           "  axial_stick_fraction, torsional_stick_fraction, bit_velocity_max_mm_per_s,\n"
           "  stick_slip_severity, rop_at_wob_ft_per_hr, growth_rate_per_s, unstable_count,\n"
           "  efficiency_gain, efficiency_gain_time_averaged_doc, wob_reduction_kN, rop_gain\n\n"
           "options: --size WxH, --rop-sweep LO..HI:N (the V_0 sweep of read-offs),\n"
           "  --threads T, --set section.key=value, --strict (exit 1 when a cell failed),\n"
           "  --quiet.\n\n"
           "approximations (off by default; they change the numbers, and the PNG, CSV and\n"
           "JSON name them; the [map NAME] keys of the same names set them too):\n"
           "  --early-stop               a run ends once each average its metrics read has a\n"
           "                             95 %% half-width within the tolerance of it (stick\n"
           "                             shares: of the window), checked every 1/16 of the\n"
           "                             window after the minimum window\n"
           "  --early-stop-tolerance F   that tolerance, a fraction (default 0.01)\n"
           "  --early-stop-min-window T  averaging before the first check (default 40 s)\n"
           "  --warm-start               a cell starts from the final state of the cell before\n"
           "                             it along x (V_0 sweeps: the point before), rows in\n"
           "                             parallel, and averages after the transient below\n"
           "  --warm-start-transient T   that transient (default 50 s)\n");
}

/* One warning per failed cell and model (the first few; the CSV has all),
 * as the report warns of each failed run. */
static void warn_failed(const ds_map_result *r) {
    enum { SHOWN = 10 };
    const ds_map_spec *s = ds_map_spec_of(r);
    long failed = 0;
    for (int j = 0; j < s->y.n; j++)
        for (int i = 0; i < s->x.n; i++)
            for (int m = 0; m < 2; m++) {
                if (!(s->models & (m == 0 ? DS_MAP_BENCHMARK : DS_MAP_TOOL))) continue;
                double ci;
                ds_map_status st;
                const char *reason = NULL;
                ds_map_value(r, s->metrics[0], (ds_model_kind)m, i, j, &ci, &st, &reason);
                if (st != DS_MAP_FAILED && st != DS_MAP_NOT_REACHED) continue;
                if (++failed > SHOWN) continue;
                fprintf(stderr,
                        "drillscope: warning: map %s, %s = %.6g %s, %s = %.6g %s (%s): %s\n",
                        s->name, s->x.key, ds_map_axis_display(&s->x, ds_map_x(r, i)), s->x.unit,
                        s->y.key, ds_map_axis_display(&s->y, ds_map_y(r, j)), s->y.unit,
                        m == 0 ? "benchmark" : "tool",
                        st == DS_MAP_NOT_REACHED ? "the sweep never reaches the target WOB"
                                                 : (reason && reason[0] ? reason : "failed"));
            }
    if (failed > SHOWN)
        fprintf(stderr, "drillscope: warning: map %s: %ld more failed cells (%s.csv lists them)\n",
                s->name, failed - SHOWN, s->name);
}

int ds_cmd_map(int argc, char **argv) {
    ds_cli_common c = {0};
    const char *map_name = NULL, *out = NULL, *name = "map";
    const char *x = NULL, *y = NULL, *models = NULL, *target = NULL, *size = NULL, *sweep = NULL;
    const char *metrics[DS_MAP_MAX_METRICS];
    int n_metrics = 0, threads = 0, strict = 0;
    /* approximation options, applied over the spec's own keys */
    struct {
        const char *key, *value;
    } approx[16];
    int n_approx = 0;
    ds_error err;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char **slot = NULL;
        if (strcmp(a, "--help") == 0) {
            help();
            return DS_EXIT_OK;
        }
        if (strcmp(a, "--map") == 0)
            slot = &map_name;
        else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0)
            slot = &out;
        else if (strcmp(a, "--name") == 0)
            slot = &name;
        else if (strcmp(a, "--x") == 0)
            slot = &x;
        else if (strcmp(a, "--y") == 0)
            slot = &y;
        else if (strcmp(a, "--models") == 0)
            slot = &models;
        else if (strcmp(a, "--target-wob") == 0)
            slot = &target;
        else if (strcmp(a, "--size") == 0)
            slot = &size;
        else if (strcmp(a, "--rop-sweep") == 0)
            slot = &sweep;
        if (slot) {
            if (!(*slot = ds_cli_value(argc, argv, &i, "map"))) return DS_EXIT_USAGE;
            continue;
        }
        static const struct {
            const char *flag, *key;
            int takes_value;
        } APPROX[] = {{"--early-stop", "early_stop", 0},
                      {"--early-stop-tolerance", "early_stop_tolerance", 1},
                      {"--early-stop-min-window", "early_stop_min_window", 1},
                      {"--warm-start", "warm_start", 0},
                      {"--warm-start-transient", "warm_start_transient", 1}};
        int known = -1;
        for (int k = 0; k < (int)(sizeof APPROX / sizeof APPROX[0]); k++)
            if (strcmp(a, APPROX[k].flag) == 0) known = k;
        if (known >= 0) {
            const char *v = APPROX[known].takes_value ? ds_cli_value(argc, argv, &i, "map") : "yes";
            if (!v) return DS_EXIT_USAGE;
            if (n_approx >= (int)(sizeof approx / sizeof approx[0])) {
                ds_cli_error("map", "too many approximation options");
                return DS_EXIT_USAGE;
            }
            approx[n_approx].key = APPROX[known].key;
            approx[n_approx++].value = v;
            continue;
        }
        if (strcmp(a, "--metric") == 0) {
            const char *v = ds_cli_value(argc, argv, &i, "map");
            if (!v) return DS_EXIT_USAGE;
            if (n_metrics >= DS_MAP_MAX_METRICS) {
                ds_cli_error("map", "at most %d --metric options", DS_MAP_MAX_METRICS);
                return DS_EXIT_USAGE;
            }
            metrics[n_metrics++] = v;
        } else if (strcmp(a, "--threads") == 0) {
            const char *v = ds_cli_value(argc, argv, &i, "map");
            char *end;
            long t = v ? strtol(v, &end, 10) : -1;
            if (!v || *end || t < 0 || t > 1024) {
                ds_cli_error("map", "--threads needs a number from 0 (all cores) to 1024");
                return DS_EXIT_USAGE;
            }
            threads = (int)t;
        } else if (strcmp(a, "--strict") == 0) {
            strict = 1;
        } else {
            int r = ds_cli_common_arg(&c, argc, argv, &i, "map");
            if (r < 0) return DS_EXIT_USAGE;
            if (r == 0) {
                ds_cli_error("map", "unknown option '%s' (see --help)", a);
                return DS_EXIT_USAGE;
            }
        }
    }
    if (!c.config || !out) {
        ds_cli_error("map", "needs CONFIG and -o DIR (see --help)");
        return DS_EXIT_USAGE;
    }
    if (!map_name == !(x || y || c.scenario)) {
        ds_cli_error("map", "give either --map NAME or --scenario BASE with --x and --y");
        return DS_EXIT_USAGE;
    }
    char config_path[DS_CLI_PATH_MAX];
    if (ds_cli_find_config(c.config, config_path) != 0) return DS_EXIT_USAGE;
    ds_config *cfg = NULL;
    if (ds_config_load(config_path, &cfg, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return DS_EXIT_USAGE;
    }
    ds_map_spec spec;
    int rc = DS_OK;
    if (map_name) {
        rc = ds_config_map(cfg, map_name, &spec, &err);
    } else {
        ds_map_spec_defaults(&spec);
        snprintf(spec.name, sizeof spec.name, "%s", name);
        snprintf(spec.scenario, sizeof spec.scenario, "%s", c.scenario ? c.scenario : "");
        if (!x || !y) rc = ds_error_set(&err, DS_ERR_USAGE, "map: --x and --y are both needed");
        if (rc == DS_OK) rc = ds_map_parse_axis(x, "--x", &spec.x, &err);
        if (rc == DS_OK) rc = ds_map_parse_axis(y, "--y", &spec.y, &err);
        if (rc == DS_OK && models) rc = ds_map_parse_models(models, "--models", &spec.models, &err);
        if (rc == DS_OK && n_metrics) spec.n_metrics = n_metrics;
        for (int k = 0; rc == DS_OK && k < n_metrics; k++)
            rc = ds_map_parse_metric(metrics[k], "--metric", &spec.metrics[k], &err);
        if (rc == DS_OK && target)
            rc = ds_config_parse_number(ds_config_find_key("report.target_wob"), target,
                                        "--target-wob", &spec.target_wob, &err);
        if (rc == DS_OK) rc = ds_map_spec_check(&spec, cfg, "map", &err);
    }
    if (rc == DS_OK && sweep) {
        char axis[160];
        snprintf(axis, sizeof axis, "drive.rop=%s", sweep);
        rc = ds_map_parse_axis(axis, "--rop-sweep", &spec.rop_sweep, &err);
    }
    for (int k = 0; rc == DS_OK && k < n_approx; k++) {
        char flag[64];
        snprintf(flag, sizeof flag, "--%s", approx[k].key);
        for (char *p = flag; *p; p++)
            if (*p == '_') *p = '-';
        ds_map_parse_approximation(approx[k].key, approx[k].value, flag, &spec, &rc, &err);
    }
    if (rc == DS_OK && size) {
        char extra;
        if (sscanf(size, "%dx%d%c", &spec.width, &spec.height, &extra) != 2 || spec.width < 480 ||
            spec.height < 270 || spec.width > 8192 || spec.height > 8192)
            rc = ds_error_set(&err, DS_ERR_USAGE, "--size must be WxH, 480x270 to 8192x8192");
    }
    if (rc != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        ds_config_free(cfg);
        return DS_EXIT_USAGE;
    }
    ds_progress prog;
    ds_progress_init(&prog, c.quiet);
    ds_map_request rq = {.cfg = cfg,
                         .config_name = c.config,
                         .spec = &spec,
                         .sets = c.sets,
                         .n_sets = c.n_sets,
                         .threads = threads,
                         .progress = ds_progress_update,
                         .progress_user = &prog,
                         .cancel = ds_cli_interrupt_flag()};
    ds_map_result *res = NULL;
    rc = ds_map_compute(&rq, &res, &err);
    ds_progress_finish(&prog);
    if (rc == DS_OK) rc = ds_mkdir_p(out, &err);
    if (rc == DS_OK) rc = ds_map_write(res, c.config, out, NULL, &err);
    int exit_code = ds_cli_exit_code(rc);
    if (rc == DS_STOP_INTERRUPTED) {
        fprintf(stderr, "drillscope map: interrupted; nothing written\n");
    } else if (rc != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
    } else {
        ds_map_counts n;
        ds_map_counts_of(res, &n);
        if (!c.quiet)
            fprintf(stderr,
                    "map written: %s/%s.png (%ld cells, %ld simulations, %ld shared, %ld failed, "
                    "%ld not settled) in %.2f s\n",
                    out, spec.name, n.cells, n.simulations, n.shared, n.failed, n.not_settled,
                    n.seconds);
        warn_failed(res);
        if (n.failed && strict) {
            fprintf(stderr, "drillscope map: --strict: %ld cell value%s failed\n", n.failed,
                    n.failed == 1 ? "" : "s");
            exit_code = DS_EXIT_FAILED;
        }
    }
    ds_map_free(res);
    ds_config_free(cfg);
    return exit_code;
}
