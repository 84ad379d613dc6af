/* drillscope report / merge: the paper reproduced, sharded or not. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "progress.h"
#include "ds_file.h"
#include "ds_gl.h"
#include "drillscope/ds_report.h"

/* Exit status of report and merge: 1 when a scenario failed; with
 * --strict also when a sweep point failed or a comparison with the paper
 * deviated unexpectedly (report.expected_deviations).  Temporaries left
 * behind are removed: ours (a write cut short) and those of runs that were
 * killed; another live run's in the same DIR stay. */
static int finish(int rc, const ds_error *err, const ds_report_outcome *o, int strict,
                  const char *dir, const char *what, const volatile int *interrupted) {
    if (rc == DS_STOP_INTERRUPTED || *interrupted) {
        ds_remove_temporaries(dir, DS_TEMP_TREE);
        fprintf(stderr,
                "drillscope %s: interrupted; finished results are kept in %s/parts; run "
                "the same command again to finish the job\n",
                what, dir);
        return DS_EXIT_INTERRUPTED;
    }
    if (rc != DS_OK) {
        ds_remove_temporaries(dir, DS_TEMP_TREE);
        fprintf(stderr, "%s\n", err->message);
        return ds_cli_exit_code(rc);
    }
    if (o->failed_scenarios) {
        fprintf(stderr,
                "drillscope %s: %d scenario(s) left the model's domain; see %s/index.html\n", what,
                o->failed_scenarios, dir);
        return DS_EXIT_FAILED;
    }
    if (strict && (o->failed_points || o->unexpected)) {
        fprintf(stderr,
                "drillscope %s: --strict: %d sweep point(s) failed, %d of %d comparisons with "
                "the paper deviate unexpectedly; see %s/index.html\n",
                what, o->failed_points, o->unexpected, o->comparisons, dir);
        return DS_EXIT_FAILED;
    }
    return DS_EXIT_OK;
}

static void print_timings(const ds_report_timings *t, const char *dir) {
    fprintf(stderr,
            "report written: %s/index.html\n"
            "time: simulate %.2f s, sweeps %.2f s, maps %.2f s, render %.2f s (frames %.2f s, "
            "figures %.2f s%s), encode %.2f s, total %.2f s (CPU %.2f s, %.0f %%)\n",
            dir, t->simulate, t->sweep, t->maps, t->render, t->frames, t->figures,
            ds_report_figures_beside_frames(t) ? " beside them" : "", t->encode, t->total, t->cpu,
            t->total > 0 ? 100.0 * t->cpu / t->total : 0.0);
}

static void report_help(void) {
    printf("usage: drillscope report CONFIG -o DIR [--shard K/N] [--threads T] [--strict]\n"
           "                         [--no-animations] [--set section.key=value]... [--quiet]\n\n"
           "Reproduces the paper: the scenarios bm_50, ast_50, bm_120, ast_120 of CONFIG, the\n"
           "V_0 sweeps ([report] keys), Figs. 5-11 and Table 2 (PNG + CSV each), beyond the\n"
           "paper the maps of report.maps (Figs. 12-14: envelope, tool design, stability)\n"
           "and the scenarios' characteristic roots, the animations, summary.json and\n"
           "index.html, into DIR (created if missing).\n\n"
           "--shard K/N runs only tasks K, K+N, ... and writes partial results to DIR/parts;\n"
           "'drillscope merge DIR... -o OUT' then assembles the report.  Without --shard the\n"
           "variables SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT choose the shard when set.\n"
           "An interrupted report (SIGINT, SIGTERM, SIGHUP) keeps what it finished; running it\n"
           "again does the rest (and redoes any part whose outputs were deleted or changed).\n"
           "Results do not depend on --threads or on the sharding.\n\n"
           "Every failed run prints a warning.  Exit status 1 when a scenario failed; with\n"
           "--strict (for CI) also when a V_0 sweep point failed, or a comparison with the\n"
           "paper deviates beyond its tolerance and is not listed in\n"
           "report.expected_deviations, or a listed one agrees again.\n");
}

int ds_cmd_report(int argc, char **argv) {
    ds_cli_common c = {0};
    /* frames in worker processes: this program has made no GL context yet */
    ds_report_options opt = {
        .shard_index = 0, .shard_count = 1, .threads = -1, .animations = 1, .frame_processes = -1};
    int sharded = 0, strict = 0;
    ds_error err;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            report_help();
            return DS_EXIT_OK;
        } else if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0) {
            if (!(opt.out_dir = ds_cli_path(argc, argv, &i, "report"))) return DS_EXIT_USAGE;
        } else if (strcmp(argv[i], "--shard") == 0) {
            const char *v = ds_cli_value(argc, argv, &i, "report");
            if (!v) return DS_EXIT_USAGE;
            if (ds_report_parse_shard(v, &opt.shard_index, &opt.shard_count, &err) != DS_OK) {
                ds_cli_error("report", "%s", err.message);
                return DS_EXIT_USAGE;
            }
            sharded = 1;
        } else if (strcmp(argv[i], "--threads") == 0) {
            const char *v = ds_cli_value(argc, argv, &i, "report");
            char *end;
            long t = v ? strtol(v, &end, 10) : -1;
            if (!v || *end || t < 0 || t > 1024) {
                ds_cli_error("report", "--threads needs a number from 0 (all cores) to 1024");
                return DS_EXIT_USAGE;
            }
            opt.threads = (int)t;
        } else if (strcmp(argv[i], "--no-animations") == 0) {
            opt.animations = 0;
        } else if (strcmp(argv[i], "--strict") == 0) {
            strict = 1;
        } else {
            int r = ds_cli_common_arg(&c, argc, argv, &i, "report");
            if (r < 0) return DS_EXIT_USAGE;
            if (r == 0) {
                ds_cli_error("report", "unknown option '%s' (see --help)", argv[i]);
                return DS_EXIT_USAGE;
            }
        }
    }
    if (!c.config || !opt.out_dir) {
        ds_cli_error("report", "needs CONFIG and -o DIR (see --help)");
        return DS_EXIT_USAGE;
    }
    if (c.scenario) {
        ds_cli_error("report", "--scenario does not apply: the report runs all four");
        return DS_EXIT_USAGE;
    }
    const char *sid = getenv("SLURM_ARRAY_TASK_ID"), *scount = getenv("SLURM_ARRAY_TASK_COUNT");
    if (!sharded && sid && scount) {
        char spec[64];
        snprintf(spec, sizeof spec, "%s/%s", sid, scount);
        if (ds_report_parse_shard(spec, &opt.shard_index, &opt.shard_count, &err) != DS_OK) {
            ds_cli_error("report", "SLURM_ARRAY_TASK_ID/COUNT: %s", err.message);
            return DS_EXIT_USAGE;
        }
    }
    char config_path[DS_CLI_PATH_MAX];
    if (ds_cli_find_config(c.config, config_path) != 0) return DS_EXIT_USAGE;
    opt.config_path = config_path;
    opt.config_name = c.config;
    opt.sets = c.sets;
    opt.n_sets = c.n_sets;
    ds_progress prog;
    ds_progress_init(&prog, c.quiet);
    opt.progress = ds_progress_update;
    opt.progress_user = &prog;
    opt.warning = ds_progress_warning;
    opt.warning_user = &prog;
    opt.cancel = ds_cli_interrupt_flag();
    /* the user's choice of shader cache stands; without one, the report's own */
    opt.shader_cache = !ds_gl_disk_cache_chosen();
    ds_report_outcome outcome;
    ds_report_timings t;
    opt.timings = &t;
    int rc = ds_report_run(&opt, &outcome, &err);
    ds_progress_finish(&prog);
    if (rc == DS_OK && !c.quiet) {
        if (opt.shard_count > 1)
            fprintf(stderr, "shard %d/%d done: partial results in %s/parts\n", opt.shard_index,
                    opt.shard_count, opt.out_dir);
        else
            print_timings(&t, opt.out_dir);
    }
    return finish(rc, &err, &outcome, strict, opt.out_dir, "report", opt.cancel);
}

int ds_cmd_merge(int argc, char **argv) {
    /* at most argc directories: no limit of its own */
    const char **dirs = calloc((size_t)argc + 1, sizeof *dirs);
    if (!dirs) {
        ds_cli_error("merge", "out of memory");
        return DS_EXIT_FAILED;
    }
    int n = 0, quiet = 0, strict = 0, rc = DS_EXIT_USAGE;
    const char *out = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            printf(
                "usage: drillscope merge DIR... -o OUT [--strict] [--quiet]\n\n"
                "Assembles the report from the partial results of 'drillscope report --shard'\n"
                "in each DIR (any number of them; OUT may be one of them).  Every DIR must hold\n"
                "parts of the same configuration; the order they are given in does not\n"
                "matter.  If any DIR was run with --no-animations, the report has no frame\n"
                "sequences.  Fails, naming what is missing, unless every task is there.\n"
                "--strict as for report.\n");
            free(dirs);
            return DS_EXIT_OK;
        } else if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0) {
            if (!(out = ds_cli_path(argc, argv, &i, "merge"))) goto done;
        } else if (strcmp(argv[i], "--quiet") == 0 || strcmp(argv[i], "-q") == 0) {
            quiet = 1;
        } else if (strcmp(argv[i], "--strict") == 0) {
            strict = 1;
        } else if (argv[i][0] == '-') {
            ds_cli_error("merge", "unknown option '%s' (see --help)", argv[i]);
            goto done;
        } else if (ds_path_blank(argv[i])) {
            ds_cli_error("merge", "directory argument '%s' is empty", argv[i]);
            goto done;
        } else {
            dirs[n++] = argv[i];
        }
    }
    if (n == 0 || !out) {
        ds_cli_error("merge", "needs at least one DIR and -o OUT (see --help)");
        goto done;
    }
    ds_progress prog;
    ds_progress_init(&prog, quiet);
    ds_report_options opt = {.shard_count = 1,
                             .threads = -1,
                             .animations = 1,
                             .progress = ds_progress_update,
                             .progress_user = &prog,
                             .warning = ds_progress_warning,
                             .warning_user = &prog,
                             .cancel = ds_cli_interrupt_flag()};
    ds_error err;
    ds_report_outcome outcome;
    ds_report_timings t;
    opt.timings = &t;
    int status = ds_report_merge(dirs, n, out, &opt, &outcome, &err);
    ds_progress_finish(&prog);
    if (status == DS_OK && !quiet) print_timings(&t, out);
    rc = finish(status, &err, &outcome, strict, out, "merge", opt.cancel);
done:
    free(dirs);
    return rc;
}
