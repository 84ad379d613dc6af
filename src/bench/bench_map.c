/* bench_map: what a map costs per run, on one core and on all. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_batch.h"
#include "ds_bench.h"
#include "ds_clock.h"

enum { GRID = 10, MODELS = 2, ROUNDS = 3, MAP_RUNS = 10000 };
/* the map options' defaults (ds_map_spec_defaults) */
static const double EARLY_TOLERANCE = 0.01, EARLY_MIN_WINDOW = 40.0, WARM_TRANSIENT = 50.0;

/* Job k of model m: cell (k % GRID, k / GRID) of the envelope around the
 * base scenario, resolved as `simulate --set` resolves it. */
static int envelope_job(const ds_config *cfg, const char *base, int m, int k, ds_batch_job *job,
                        ds_error *err) {
    char model[32], speed[64], rop[64];
    snprintf(model, sizeof model, "run.model=%s", m == DS_MODEL_TOOL ? "tool" : "benchmark");
    snprintf(speed, sizeof speed, "drive.rotary_speed=%.17g rpm",
             30.0 + 120.0 * (double)(k % GRID) / (GRID - 1));
    snprintf(rop, sizeof rop, "drive.rop=%.17g ft/hr",
             5.0 + 35.0 * (double)(k / GRID) / (GRID - 1));
    const char *over[] = {model, speed, rop};
    ds_scenario sc;
    int rc = ds_config_resolve(cfg, base, over, 3, &sc, err);
    if (rc != DS_OK) return rc;
    job->phys = sc.phys;
    job->run = sc.run;
    return DS_OK;
}

static int batch_seconds(const ds_batch_job *jobs, const int *after, int n, int threads,
                         ds_batch_result *res, double *seconds, ds_error *err) {
    const double t0 = ds_clock_seconds();
    const int rc =
        ds_batch_run_chains(jobs, after, n, WARM_TRANSIENT, threads, res, NULL, NULL, NULL, err);
    *seconds = ds_clock_seconds() - t0;
    return rc;
}

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median and maximum of |a / b - 1| over the runs that ran in both. */
static int relative_change(const ds_batch_result *a, const ds_batch_result *b, int n, int which,
                           double *median, double *max) {
    double *d = malloc(sizeof(double) * (size_t)n);
    int k = 0;
    for (int i = 0; d && i < n; i++) {
        if (a[i].rc != DS_OK || b[i].rc != DS_OK || a[i].stats.status || b[i].stats.status)
            continue;
        const double x = which ? a[i].stats.efficiency : a[i].stats.wob_mean;
        const double y = which ? b[i].stats.efficiency : b[i].stats.wob_mean;
        d[k++] = fabs(x / y - 1.0);
    }
    *median = *max = (double)NAN;
    if (k > 0) {
        qsort(d, (size_t)k, sizeof *d, cmp_double);
        *median = k % 2 ? d[k / 2] : 0.5 * (d[k / 2 - 1] + d[k / 2]);
        *max = d[k - 1];
    }
    free(d);
    return k;
}

/* The approximations of a map's runs, as its options set them. */
enum { EXACT, EARLY, WARM, BOTH, MODES };
static const char *const MODE_NAME[MODES] = {"exact", "early stop", "warm start",
                                             "early stop + warm start"};

int ds_bench_map(const ds_config *cfg, const char *base, FILE *out, ds_error *err) {
    const int n = GRID * GRID, cores = ds_batch_default_threads();
    ds_batch_job *jobs = malloc(sizeof *jobs * MODELS * (size_t)n);
    ds_batch_job *early = malloc(sizeof *early * MODELS * (size_t)n);
    ds_batch_result *res = malloc(sizeof *res * MODELS * (size_t)n);
    ds_batch_result *mode_res[MODES];
    int *after = malloc(sizeof(int) * MODELS * (size_t)n);
    int ok = jobs && early && res && after;
    for (int k = 0; k < MODES; k++) {
        mode_res[k] = malloc(sizeof *res * MODELS * (size_t)n);
        ok = ok && mode_res[k];
    }
    int rc = ok ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    for (int m = 0; m < MODELS && rc == DS_OK; m++)
        for (int k = 0; k < n && rc == DS_OK; k++) {
            rc = envelope_job(cfg, base, m, k, &jobs[m * n + k], err);
            early[m * n + k] = jobs[m * n + k];
            early[m * n + k].run.early_stop_tolerance = EARLY_TOLERANCE;
            early[m * n + k].run.early_stop_min_window = EARLY_MIN_WINDOW;
            early[m * n + k].run.early_stop_averages = 1u << DS_AVG_WOB | 1u << DS_AVG_EFFICIENCY;
            /* warm: along each row of rotary speeds, rows in parallel */
            after[m * n + k] = k % GRID ? m * n + k - 1 : -1;
        }
    /* best[t][m]: t = 0 one thread, 1 all cores; rounds alternate every
     * measurement so that a slow minute of a shared machine hits all alike */
    double best[2][MODELS] = {{HUGE_VAL, HUGE_VAL}, {HUGE_VAL, HUGE_VAL}};
    double best_mode[MODES] = {HUGE_VAL, HUGE_VAL, HUGE_VAL, HUGE_VAL};
    long long steps[MODELS] = {0, 0};
    int failed[MODELS] = {0, 0};
    for (int round = 0; round < ROUNDS && rc == DS_OK; round++) {
        for (int t = 0; t < 2 && rc == DS_OK; t++)
            for (int m = 0; m < MODELS && rc == DS_OK; m++) {
                double s;
                rc = batch_seconds(jobs + m * n, NULL, n, t == 0 ? 1 : cores, res, &s, err);
                if (s < best[t][m]) best[t][m] = s;
                steps[m] = failed[m] = 0;
                for (int k = 0; k < n; k++) {
                    steps[m] += res[k].stats.steps;
                    failed[m] += res[k].rc != DS_OK || res[k].stats.status != DS_OK;
                }
            }
        for (int k = 0; k < MODES && rc == DS_OK; k++) {
            double s;
            rc = batch_seconds(k == EARLY || k == BOTH ? early : jobs,
                               k == WARM || k == BOTH ? after : NULL, MODELS * n, cores,
                               mode_res[k], &s, err);
            if (s < best_mode[k]) best_mode[k] = s;
        }
    }
    if (rc == DS_OK) {
        fprintf(out,
                "map runs: %d x %d cells of %s (30-150 rev/min x 5-40 ft/hr), both models, "
                "%.0f s each at step %.3g ms (%d + %d failed), best of %d\n",
                GRID, GRID, base, jobs[0].run.duration, jobs[0].run.step * 1e3,
                failed[DS_MODEL_BENCHMARK], failed[DS_MODEL_TOOL], ROUNDS);
        for (int t = 0; t < 2; t++) {
            const double tool = best[t][DS_MODEL_TOOL] / n, bm = best[t][DS_MODEL_BENCHMARK] / n;
            const int threads = t == 0 ? 1 : cores;
            fprintf(out,
                    "  exact, %d thread%s: %7.1f runs/s, %5.2f ms/run; tool model %7.1f runs/s "
                    "(%5.2f ms/run, %4.1f core-ns/step), benchmark %7.1f runs/s; "
                    "10^4-run map %5.1f s\n",
                    threads, threads == 1 ? " " : "s", 2.0 / (tool + bm), 0.5e3 * (tool + bm),
                    1.0 / tool, tool * 1e3,
                    best[t][DS_MODEL_TOOL] * threads / (double)steps[DS_MODEL_TOOL] * 1e9, 1.0 / bm,
                    0.5 * MAP_RUNS * (tool + bm));
        }
        fprintf(out,
                "  approximations on %d threads (early stop: %.3g %% at 95 %% on <W> and "
                "efficiency after %.0f s; warm start: rows of %d, averaged after %.0f s), against "
                "the exact runs:\n",
                cores, 100.0 * EARLY_TOLERANCE, EARLY_MIN_WINDOW, GRID, WARM_TRANSIENT);
        for (int k = 0; k < MODES; k++) {
            const double per_run = best_mode[k] / (MODELS * n);
            double simulated = 0.0;
            int warm = 0;
            for (int i = 0; i < MODELS * n; i++) {
                simulated += mode_res[k][i].stats.t_end;
                warm += mode_res[k][i].warm;
            }
            fprintf(out,
                    "    %-24s %7.1f runs/s, %5.2f ms/run (x%.2f), 10^4-run map %5.1f s; "
                    "%3.0f s simulated per run, %d warm",
                    MODE_NAME[k], 1.0 / per_run, per_run * 1e3, best_mode[EXACT] / best_mode[k],
                    MAP_RUNS * per_run, simulated / (MODELS * n), warm);
            if (k != EXACT) {
                double wm, wx, em, ex;
                relative_change(mode_res[k], mode_res[EXACT], MODELS * n, 0, &wm, &wx);
                const int both =
                    relative_change(mode_res[k], mode_res[EXACT], MODELS * n, 1, &em, &ex);
                fprintf(out,
                        "; over %d runs <W> moves by median %.3f %%, max %.3f %%, "
                        "efficiency by median %.3f %%, max %.3f %%",
                        both, 100.0 * wm, 100.0 * wx, 100.0 * em, 100.0 * ex);
            }
            fputc('\n', out);
        }
    }
    free(jobs);
    free(early);
    free(res);
    free(after);
    for (int k = 0; k < MODES; k++) free(mode_res[k]);
    return rc;
}
