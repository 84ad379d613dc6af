/* bench_map: what a map costs per run, on one core and on all. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "drillscope/ds_batch.h"
#include "ds_bench.h"
#include "ds_clock.h"

enum { GRID = 10, MODELS = 2, ROUNDS = 3, MAP_RUNS = 10000 };

/* Job k of model m: cell (k % GRID, k / GRID) of the envelope around the
 * base scenario, resolved as `simulate --set` resolves it. */
static int envelope_job(const ds_config *cfg, const char *base, int m, int k, ds_batch_job *job,
                        ds_error *err) {
    char model[32], speed[64], rop[64];
    snprintf(model, sizeof model, "run.model=%s", m == DS_MODEL_TOOL ? "tool" : "benchmark");
    snprintf(speed, sizeof speed, "drive.rotary_speed=%.17g rpm",
             30.0 + 120.0 * (double)(k % GRID) / (GRID - 1));
    snprintf(rop, sizeof rop, "drive.rop=%.17g ft/hr", 5.0 + 35.0 * (double)(k / GRID) / (GRID - 1));
    const char *over[] = {model, speed, rop};
    ds_scenario sc;
    int rc = ds_config_resolve(cfg, base, over, 3, &sc, err);
    if (rc != DS_OK) return rc;
    job->phys = sc.phys;
    job->run = sc.run;
    return DS_OK;
}

static int batch_seconds(const ds_batch_job *jobs, int n, int threads, ds_batch_result *res,
                         double *seconds, ds_error *err) {
    const double t0 = ds_clock_seconds();
    const int rc = ds_batch_run(jobs, n, threads, res, NULL, NULL, NULL, err);
    *seconds = ds_clock_seconds() - t0;
    return rc;
}

int ds_bench_map(const ds_config *cfg, const char *base, FILE *out, ds_error *err) {
    const int n = GRID * GRID, cores = ds_batch_default_threads();
    ds_batch_job *jobs = malloc(sizeof *jobs * MODELS * (size_t)n);
    ds_batch_result *res = malloc(sizeof *res * (size_t)n);
    if (!jobs || !res) {
        free(jobs);
        free(res);
        return ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    }
    int rc = DS_OK;
    for (int m = 0; m < MODELS && rc == DS_OK; m++)
        for (int k = 0; k < n && rc == DS_OK; k++)
            rc = envelope_job(cfg, base, m, k, &jobs[m * n + k], err);
    /* best[t][m]: t = 0 one thread, 1 all cores; rounds alternate them so
     * that a slow minute of a shared machine hits both alike */
    double best[2][MODELS] = {{HUGE_VAL, HUGE_VAL}, {HUGE_VAL, HUGE_VAL}};
    long long steps[MODELS] = {0, 0};
    int failed[MODELS] = {0, 0};
    for (int round = 0; round < ROUNDS && rc == DS_OK; round++)
        for (int t = 0; t < 2 && rc == DS_OK; t++)
            for (int m = 0; m < MODELS && rc == DS_OK; m++) {
                double s;
                rc = batch_seconds(jobs + m * n, n, t == 0 ? 1 : cores, res, &s, err);
                if (s < best[t][m]) best[t][m] = s;
                steps[m] = failed[m] = 0;
                for (int k = 0; k < n; k++) {
                    steps[m] += res[k].stats.steps;
                    failed[m] += res[k].rc != DS_OK;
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
                    best[t][DS_MODEL_TOOL] * threads / (double)steps[DS_MODEL_TOOL] * 1e9,
                    1.0 / bm, 0.5 * MAP_RUNS * (tool + bm));
        }
    }
    free(jobs);
    free(res);
    return rc;
}
