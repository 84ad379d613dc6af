/* ds_map: maps of the operating envelope and of the tool's design.
 *
 * A map (ds_map_spec) is a grid of cells over two configuration keys; in
 * each cell both models (or one) run the base scenario with the cell's
 * values, exactly as `drillscope simulate` would run it with those values
 * as --set overrides: the same averages, bit for bit.  A metric is read off
 * each cell's run (ds_map_metric): averages with their 95 % intervals,
 * comparisons of the two models, the ROP at a target WOB (read off a V_0
 * sweep by linear interpolation, as Fig. 7 does), and the rightmost root of
 * the linearised model (no simulation).
 *
 * Runs that do not depend on a cell's values are run once: a benchmark
 * cell of a map over the tool's keys is the same run everywhere.  Work runs
 * on a thread pool; the results do not depend on the thread count. */
#ifndef DS_MAP_H
#define DS_MAP_H

#include "drillscope/ds_batch.h"
#include "drillscope/ds_config.h"
#include "drillscope/ds_report.h"
#include "ds_map_spec.h"
#include "ds_stability.h"

/* What a cell's value is worth. */
typedef enum ds_map_status {
    DS_MAP_OK = 0,
    DS_MAP_NOT_SETTLED = 1, /* the metric's average differs between the run's two window
                               halves (ds_sim_stats.unsettled; extremes: the stick share's) */
    DS_MAP_NOT_REACHED = 2, /* the sweep's <W> never reaches the target WOB */
    DS_MAP_FAILED = 3       /* the run left the model's domain, or no root could be resolved */
} ds_map_status;

/* "ok", "not_settled", "not_reached", "failed". */
const char *ds_map_status_name(ds_map_status s);

typedef struct ds_map_request {
    const ds_config *cfg;
    const char *config_name;
    const ds_map_spec *spec;
    const char *const *sets; /* --set overrides, before the spec's own and the axes */
    int n_sets;
    int threads;                    /* 0: one per core */
    ds_report_progress_fn progress; /* (stage, done, total): may be NULL */
    void *progress_user;
    const volatile int *cancel;
} ds_map_request;

typedef struct ds_map_result ds_map_result;

/* Resolves every cell (a cell the configuration rejects fails the call
 * with its message before anything runs: DS_ERR_CONFIG/DS_ERR_RANGE), runs
 * what the metrics need and keeps it (with the spec's approximations:
 * early stop in every run, warm start along rows and V_0 sweeps).  *out owned by the caller
 * (ds_map_free).  DS_STOP_INTERRUPTED when cancelled. */
int ds_map_compute(const ds_map_request *rq, ds_map_result **out, ds_error *err);
void ds_map_free(ds_map_result *r);

/* ds_map_compute in its three steps, for a caller that runs the
 * simulations itself (the report, in shardable tasks): plan (resolve the
 * cells, list the runs), make every run k, its result in
 * *ds_map_run_result(r, k), then finish (read-offs and roots).  The runs
 * of a warm start depend on each other: plan refuses it (DS_ERR_CONFIG);
 * an early stop is part of each run's settings. */
int ds_map_plan(const ds_map_request *rq, ds_map_result **out, ds_error *err);
int ds_map_run_count(const ds_map_result *r);
const ds_batch_job *ds_map_run_job(const ds_map_result *r, int k);
ds_batch_result *ds_map_run_result(ds_map_result *r, int k);
/* rq may be NULL (no progress). */
int ds_map_finish(ds_map_result *r, int threads, const ds_map_request *rq, ds_error *err);

const ds_map_spec *ds_map_spec_of(const ds_map_result *r);
/* Axis values in SI: x(i), i < spec.x.n; y(j), j < spec.y.n.  Cell (i, j)
 * is index i + nx * j. */
double ds_map_x(const ds_map_result *r, int i);
double ds_map_y(const ds_map_result *r, int j);

/* Metric m of model (DS_MODEL_BENCHMARK or DS_MODEL_TOOL; ignored for the
 * comparisons) in cell (i, j), in the unit its name gives; *ci its 95 %
 * half-width (NaN when it has none), *status what it is worth and *reason
 * (may be NULL) why it failed ("" otherwise; valid while r lives).  The
 * value is NaN when the status is DS_MAP_FAILED or DS_MAP_NOT_REACHED. */
double ds_map_value(const ds_map_result *r, ds_map_metric m, ds_model_kind model, int i, int j,
                    double *ci, ds_map_status *status, const char **reason);

/* Whether the map solved model's characteristic roots in every cell (the
 * growth = 0 boundary can be drawn). */
int ds_map_has_stability(const ds_map_result *r, ds_model_kind model);

/* The base scenario of mark k of the spec, resolved (for drawing the
 * paper's operating points on the map): its values of the two axes in SI
 * (NaN when the scenario does not set the key). */
int ds_map_mark(const ds_map_result *r, int k, double *x, double *y, const char **name);

/* The approximations the map's spec switched on (early stop, warm start),
 * as a sentence for a figure's note and the JSON, with how many runs each
 * changed; "" when every cell is exactly the run simulate gives. */
void ds_map_approximations(const ds_map_result *r, char *buf, size_t size);
/* What changed the run(s) behind model's value in cell (i, j): "early
 * stop at 262.5 s", "warm start", both ("; "), counts for the runs of a
 * V_0 sweep, or "". */
void ds_map_cell_approximation(const ds_map_result *r, ds_model_kind model, int i, int j, char *buf,
                               size_t size);

/* Runs the map needed, runs it ran once for cells that share it. */
typedef struct ds_map_counts {
    long cells, simulations, shared, stability_points;
    long failed, not_settled, not_reached;
    double seconds;
} ds_map_counts;
void ds_map_counts_of(const ds_map_result *r, ds_map_counts *out);

#endif
