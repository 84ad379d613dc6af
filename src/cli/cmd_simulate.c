/* drillscope simulate: one scenario; samples to CSV, averages to JSON. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ds_file.h"
#include "ds_json.h"
#include "ds_results.h"
#include "drillscope/ds_sim.h"
#include "ds_constants.h"

static void help(void) {
    printf("usage: drillscope simulate CONFIG --scenario NAME [--set section.key=value]...\n"
           "                           [--csv FILE] [--json FILE] [--quiet]\n\n"
           "Runs one scenario to its end.  --csv writes every sample (run.sample_rate) with a\n"
           "header of names and units; --json writes the averages over the window\n"
           "[run.average_from, run.duration] and the run's counters ('-' for stdout).  A run\n"
           "that leaves the model's domain (bit bounce, backward rotation) exits with 1 and\n"
           "reports when and where; files are still written, with status and no averages.\n");
}

typedef struct csv_sink {
    ds_csv csv;
    ds_model_kind model;
} csv_sink;

static void on_sample(const ds_sample *s, void *user) {
    csv_sink *k = user;
    ds_results_csv_row(&k->csv, s, k->model);
}

/* Writes the averages into an output opened before the run ("-" is stdout,
 * through ds_afile as any other output: a failed write, say a full disk
 * behind the redirection, is exit 3, not a silent 0). */
static int write_json(ds_afile *f, const ds_scenario *s, const ds_sim_stats *st, ds_error *err) {
    ds_json j;
    ds_json_init(&j, f->fp);
    ds_json_begin_object(&j, NULL);
    ds_results_json_members(&j, s, st);
    ds_json_end_object(&j);
    return ds_afile_commit(f, err);
}

/* The leftovers of killed runs beside an output file go; a live run's stay. */
static void clean_beside(const char *path) {
    if (!path || strcmp(path, "-") == 0) return;
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else if (snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path) >= (int)sizeof dir)
        return;
    ds_remove_temporaries(dir, DS_TEMP_DIR_ONLY);
}

int ds_cmd_simulate(int argc, char **argv) {
    ds_cli_common c = {0};
    const char *csv_path = NULL, *json_path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            help();
            return DS_EXIT_OK;
        }
        if (strcmp(argv[i], "--csv") == 0) {
            if (!(csv_path = ds_cli_path(argc, argv, &i, "simulate"))) return DS_EXIT_USAGE;
            continue;
        }
        if (strcmp(argv[i], "--json") == 0) {
            if (!(json_path = ds_cli_path(argc, argv, &i, "simulate"))) return DS_EXIT_USAGE;
            continue;
        }
        int r = ds_cli_common_arg(&c, argc, argv, &i, "simulate");
        if (r < 0) return DS_EXIT_USAGE;
        if (r == 0) {
            ds_cli_error("simulate", "unknown option '%s' (see --help)", argv[i]);
            return DS_EXIT_USAGE;
        }
    }
    if (!c.config || !c.scenario) {
        ds_cli_error("simulate", "needs CONFIG and --scenario NAME (see --help)");
        return DS_EXIT_USAGE;
    }
    ds_scenario s;
    int rc = ds_cli_load_scenario(&c, &s);
    if (rc) return rc;

    clean_beside(csv_path);
    clean_beside(json_path);
    ds_error err;
    csv_sink sink = {.model = s.run.model};
    ds_sim_options opt = {0};
    opt.cancel = ds_cli_interrupt_flag();
    /* both outputs are opened before the run: a bad path fails at once */
    ds_afile json;
    if (json_path && (rc = ds_afile_open(&json, json_path, &err)) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return ds_cli_exit_code(rc);
    }
    if (csv_path) {
        if ((rc = ds_results_csv_open(&sink.csv, csv_path, &err)) != DS_OK) {
            fprintf(stderr, "%s\n", err.message);
            if (json_path) ds_afile_abort(&json);
            return ds_cli_exit_code(rc);
        }
        opt.on_sample = on_sample;
        opt.sample_user = &sink;
    }
    ds_sim *sim = NULL;
    rc = ds_sim_create(&s.phys, &s.run, &opt, &sim, &err);
    if (rc == DS_OK) rc = ds_sim_run(sim, &err);
    ds_sim_stats st;
    if (rc >= 0) ds_sim_get_stats(sim, &st);
    ds_sim_free(sim);
    if (rc < 0 || st.status == DS_STOP_INTERRUPTED) {
        /* a run cut short is no result: no CSV or JSON under the final names */
        if (csv_path) ds_csv_abort(&sink.csv);
        if (json_path) ds_afile_abort(&json);
        if (rc < 0) {
            fprintf(stderr, "%s: scenario %s: %s\n", c.config, s.name, err.message);
            return ds_cli_exit_code(rc);
        }
        fprintf(stderr, "%s: scenario %s: %s; nothing written\n", c.config, s.name, st.message);
        return DS_EXIT_INTERRUPTED;
    }
    if (csv_path && (rc = ds_csv_close(&sink.csv, &err)) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        if (json_path) ds_afile_abort(&json);
        return ds_cli_exit_code(rc);
    }
    if (json_path && (rc = write_json(&json, &s, &st, &err)) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return ds_cli_exit_code(rc);
    }
    if (st.status != DS_OK) {
        fprintf(stderr, "%s: scenario %s stopped outside the model: %s\n", c.config, s.name,
                st.message);
        return ds_cli_exit_code(st.status);
    }
    if (!c.quiet)
        fprintf(stderr,
                "%s: %s model, %.4g rev/min: <W> = %.3f kN (<W_c> = %.3f, <W_f> = %.3f), "
                "<T> = %.4f kN m, efficiency %.4f, %lld steps\n",
                s.name, s.run.model == DS_MODEL_TOOL ? "tool" : "benchmark",
                s.phys.drive.rotary_speed * DS_RPM_PER_RAD_S, st.wob_mean / 1e3, st.wc_mean / 1e3,
                st.wf_mean / 1e3, st.tob_mean / 1e3, st.efficiency, st.steps);
    return DS_EXIT_OK;
}
