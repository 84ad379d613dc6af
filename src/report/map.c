/* ds_map: the map engine (see the header). */
#include "ds_map.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_clock.h"
#include "ds_constants.h"
#include "ds_results.h"

enum { MODELS = 2 }; /* index = ds_model_kind */

struct ds_map_result {
    ds_map_spec spec;
    int nx, ny, ncell;
    double *x, *y;                      /* axis values, SI */
    int target_axis;                    /* 0: none, 1: x is target_wob, 2: y is */
    int need_runs, need_rop, need_stab; /* which kinds of work the metrics need */
    int model_on[MODELS];
    ds_batch_job *cell_job[MODELS]; /* [ncell]: the cell's run */
    int *run_of_cell[MODELS];       /* [ncell]: index into unique (runs) */
    /* the V_0 sweeps behind rop_at_wob: one per group of cells that share
     * every setting but the target WOB */
    int ngroup, npts;
    int *group_of_cell;                   /* [ncell] */
    int *sweep_run[MODELS];               /* [ngroup * npts]: index into unique */
    double *rop[MODELS], *rop_ci[MODELS]; /* [ncell] ft/hr */
    ds_map_status *rop_status[MODELS];    /* [ncell] */
    ds_stab_cell *stability[MODELS];      /* [ncell] */
    ds_scenario base;                     /* the base scenario, resolved with --set */
    ds_batch_job *jobs;                   /* [n_unique]: the runs to make */
    int *unique_of;                       /* [n_jobs]: which of them each cell's run is */
    ds_batch_result *unique;              /* [n_unique]: their results */
    int n_unique, n_jobs;
    double mark_x[DS_MAP_MAX_MARKS], mark_y[DS_MAP_MAX_MARKS];
    double seconds;
};

const char *ds_map_status_name(ds_map_status s) {
    switch (s) {
    case DS_MAP_OK: return "ok";
    case DS_MAP_NOT_SETTLED: return "not_settled";
    case DS_MAP_NOT_REACHED: return "not_reached";
    case DS_MAP_FAILED: return "failed";
    }
    return "unknown";
}

void ds_map_free(ds_map_result *r) {
    if (!r) return;
    free(r->x);
    free(r->y);
    free(r->group_of_cell);
    free(r->unique);
    free(r->jobs);
    free(r->unique_of);
    for (int m = 0; m < MODELS; m++) {
        free(r->cell_job[m]);
        free(r->run_of_cell[m]);
        free(r->sweep_run[m]);
        free(r->rop[m]);
        free(r->rop_ci[m]);
        free(r->rop_status[m]);
        free(r->stability[m]);
    }
    free(r);
}

const ds_map_spec *ds_map_spec_of(const ds_map_result *r) { return &r->spec; }
double ds_map_x(const ds_map_result *r, int i) { return r->x[i]; }
double ds_map_y(const ds_map_result *r, int j) { return r->y[j]; }

static int is_target(const ds_map_axis *a) { return a->k == NULL; }

/* ---- resolving the cells ---------------------------------------------------- */

/* The run of model m in cell (i, j): the base scenario with --set, the
 * spec's overrides, the model and the cell's axis values, resolved as
 * simulate resolves its --set. */
static int resolve_cell(const ds_map_request *rq, const ds_map_result *r, int m, int i, int j,
                        ds_batch_job *job, ds_scenario *sc_out, ds_error *err) {
    const ds_map_spec *s = &r->spec;
    const char *over[256 + DS_MAP_MAX_SETS + 3];
    char axis[2][200], model[32];
    int n = 0;
    for (int k = 0; k < rq->n_sets && n < 256; k++) over[n++] = rq->sets[k];
    for (int k = 0; k < s->n_sets; k++) over[n++] = s->sets[k];
    snprintf(model, sizeof model, "run.model=%s", m == DS_MODEL_TOOL ? "tool" : "benchmark");
    over[n++] = model;
    if (!is_target(&s->x)) {
        ds_config_override_si(s->x.k, r->x[i], axis[0], sizeof axis[0]);
        over[n++] = axis[0];
    }
    if (!is_target(&s->y)) {
        ds_config_override_si(s->y.k, r->y[j], axis[1], sizeof axis[1]);
        over[n++] = axis[1];
    }
    ds_scenario sc;
    ds_error e;
    int rc = ds_config_resolve(rq->cfg, s->scenario, over, n, &sc, &e);
    if (rc != DS_OK)
        return ds_error_set(err, rc, "map %s, cell %s = %g %s, %s = %g %s: %s", s->name, s->x.key,
                            ds_map_axis_display(&s->x, r->x[i]), s->x.unit, s->y.key,
                            ds_map_axis_display(&s->y, r->y[j]), s->y.unit, e.message);
    memset(job, 0, sizeof *job);
    job->phys = sc.phys;
    job->run = sc.run;
    if (sc_out) *sc_out = sc;
    return DS_OK;
}

/* ---- shared runs ------------------------------------------------------------ */

/* A job's identity, field by field (struct padding never enters): the tool
 * does not take part in the benchmark model, so benchmark runs that differ
 * only in the tool's keys are the same run. */
static void canonical(const ds_batch_job *j, double *out, int *n) {
    int k = 0;
    const ds_bit_params *b = &j->phys.bit;
    const double bit[] = {
        b->radius, b->specific_energy, b->wearflat_length, b->contact_strength, b->zeta, b->xi,
        b->mu,     (double)b->blades};
    for (size_t i = 0; i < sizeof bit / sizeof bit[0]; i++) out[k++] = bit[i];
    const ds_string_params *s = &j->phys.string;
    const double str[] = {s->steel_density,
                          s->shear_modulus,
                          s->young_modulus,
                          s->drillpipe_length,
                          s->heavy_length,
                          s->drillpipe_outer_radius,
                          s->drillpipe_inner_radius,
                          s->heavy_outer_radius,
                          s->heavy_inner_radius,
                          s->mass,
                          s->inertia,
                          s->torsional_stiffness,
                          s->axial_stiffness,
                          s->axial_damping};
    for (size_t i = 0; i < sizeof str / sizeof str[0]; i++) out[k++] = str[i];
    const int tool = j->run.model == DS_MODEL_TOOL;
    const ds_tool_params *t = &j->phys.tool;
    const double tl[] = {
        t->lower_length,     t->outer_radius, t->inner_radius, t->helix_radius,  t->lead_angle,
        t->spring_stiffness, t->damping,      t->lower_mass,   t->lower_inertia, t->lead};
    for (size_t i = 0; i < sizeof tl / sizeof tl[0]; i++) out[k++] = tool ? tl[i] : 0.0;
    const ds_run_settings *r = &j->run;
    const double run[] = {j->phys.drive.rotary_speed,
                          j->phys.drive.rop,
                          (double)r->model,
                          r->duration,
                          r->average_from,
                          r->step,
                          r->sample_rate,
                          (double)r->bit_rock,
                          r->initial.bit_depth,
                          r->initial.bit_velocity,
                          r->initial.bit_angle,
                          r->initial.bit_speed,
                          r->initial.tool_contraction,
                          r->initial.tool_contraction_rate,
                          r->early_stop_tolerance,
                          r->early_stop_min_window,
                          (double)r->early_stop_averages};
    for (size_t i = 0; i < sizeof run / sizeof run[0]; i++) out[k++] = run[i];
    *n = k;
}

enum { CANON_MAX = 64 };

typedef struct keyed {
    uint64_t hash;
    int job;
} keyed;

static uint64_t hash_doubles(const double *v, int n) {
    uint64_t h = UINT64_C(1469598103934665603);
    const unsigned char *p = (const unsigned char *)v;
    for (size_t i = 0; i < (size_t)n * sizeof *v; i++) h = (h ^ p[i]) * UINT64_C(1099511628211);
    return h;
}

static int cmp_keyed(const void *a, const void *b) {
    const keyed *x = a, *y = b;
    if (x->hash != y->hash) return x->hash < y->hash ? -1 : 1;
    return (x->job > y->job) - (x->job < y->job); /* first occurrence first: deterministic */
}

/* unique_of[i]: the index among the unique jobs that job i shares; the
 * unique jobs in first-occurrence order.  Returns their count, -1 out of
 * memory. */
static int share_jobs(const ds_batch_job *jobs, int n, int *unique_of, ds_batch_job *unique) {
    keyed *k = malloc(sizeof *k * (size_t)(n ? n : 1));
    double *canon = calloc(CANON_MAX * (size_t)(n ? n : 1), sizeof(double));
    int *first = malloc(sizeof(int) * (size_t)(n ? n : 1));
    if (!k || !canon || !first) {
        free(k);
        free(canon);
        free(first);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        int len;
        canonical(&jobs[i], canon + (size_t)i * CANON_MAX, &len);
        k[i].hash = hash_doubles(canon + (size_t)i * CANON_MAX, len);
        k[i].job = i;
    }
    qsort(k, (size_t)n, sizeof *k, cmp_keyed);
    /* first[i]: the earliest job equal to job i */
    for (int a = 0; a < n;) {
        int b = a;
        while (b < n && k[b].hash == k[a].hash) b++;
        for (int x = a; x < b; x++) {
            first[k[x].job] = k[x].job;
            for (int y = a; y < x; y++)
                if (memcmp(canon + (size_t)k[x].job * CANON_MAX,
                           canon + (size_t)k[y].job * CANON_MAX, sizeof(double) * CANON_MAX) == 0) {
                    first[k[x].job] = first[k[y].job];
                    break;
                }
        }
        a = b;
    }
    int u = 0;
    for (int i = 0; i < n; i++) {
        if (first[i] == i) {
            unique[u] = jobs[i];
            unique_of[i] = u++;
        } else {
            unique_of[i] = unique_of[first[i]];
        }
    }
    free(k);
    free(canon);
    free(first);
    return u;
}

/* ---- progress --------------------------------------------------------------- */

typedef struct progress_sink {
    const ds_map_request *rq;
} progress_sink;

static void on_run(int index, int done, int total, void *user) {
    (void)index;
    const progress_sink *p = user;
    if (p->rq->progress) p->rq->progress("map runs", done, total, p->rq->progress_user);
}

/* ---- stability ---------------------------------------------------------------- */

typedef struct stab_points {
    const ds_map_result *r;
    int model;
} stab_points;

static void stab_point(int i, int j, ds_physical_params *p, void *user) {
    const stab_points *sp = user;
    /* grid row i is the map's y index, column j its x index */
    *p = sp->r->cell_job[sp->model][j + sp->r->nx * i].phys;
}

/* ---- read-offs ---------------------------------------------------------------- */

/* The cell that stands for group g (every cell of a group has the same
 * run but for the target WOB). */
static int group_cell(const ds_map_result *r, int g) { return r->target_axis == 1 ? r->nx * g : g; }

static double target_of(const ds_map_result *r, const ds_scenario *base, int i, int j) {
    if (r->target_axis == 1) return r->x[i];
    if (r->target_axis == 2) return r->y[j];
    return isfinite(r->spec.target_wob) ? r->spec.target_wob : base->report.target_wob;
}

/* The read-off of one cell off its group's sweep, with its interval from
 * the two points around it (their <W> intervals over the local slope). */
static void read_off(ds_map_result *r, int m, int cell, double target) {
    const int g = r->group_of_cell[cell], np = r->npts;
    double rop[DS_MAP_MAX_POINTS], wob[DS_MAP_MAX_POINTS];
    int unsettled = 0, failed = 0;
    for (int p = 0; p < np; p++) {
        const ds_sim_stats *st = &r->unique[r->sweep_run[m][g * np + p]].stats;
        rop[p] = ds_map_axis_value(&r->spec.rop_sweep, p);
        wob[p] = st->status == DS_OK ? st->wob_mean : (double)NAN;
        failed += st->status != DS_OK;
    }
    int spans = 0;
    const double v = ds_batch_rop_at_wob(rop, wob, np, target, &spans);
    r->rop[m][cell] = v * DS_FT_HR_PER_M_S;
    r->rop_ci[m][cell] = (double)NAN;
    r->rop_status[m][cell] =
        isfinite(v) ? DS_MAP_OK : (failed == np ? DS_MAP_FAILED : DS_MAP_NOT_REACHED);
    if (!isfinite(v)) return;
    /* the bracket: the nearest finite points on either side */
    int lo = -1, hi = -1;
    for (int p = 0; p < np; p++) {
        if (!isfinite(wob[p])) continue;
        if (rop[p] <= v) lo = p;
        if (rop[p] >= v && hi < 0) hi = p;
    }
    if (lo < 0 || hi < 0) return;
    const ds_sim_stats *a = &r->unique[r->sweep_run[m][g * np + lo]].stats;
    const ds_sim_stats *b = &r->unique[r->sweep_run[m][g * np + hi]].stats;
    unsettled = ((a->unsettled | b->unsettled) & (1u << DS_AVG_WOB)) != 0;
    if (hi != lo) {
        const double slope = (b->wob_mean - a->wob_mean) / (rop[hi] - rop[lo]);
        const double hw = fmax(a->ci95[DS_AVG_WOB], b->ci95[DS_AVG_WOB]);
        r->rop_ci[m][cell] = fabs(hw / slope) * DS_FT_HR_PER_M_S;
    }
    if (unsettled) r->rop_status[m][cell] = DS_MAP_NOT_SETTLED;
    (void)spans; /* interpolating across a failed point is still a read-off */
}

/* ---- compute ------------------------------------------------------------------ */

static int allocate(ds_map_result *r) {
    const size_t nc = (size_t)r->ncell;
    r->x = malloc(sizeof(double) * (size_t)r->nx);
    r->y = malloc(sizeof(double) * (size_t)r->ny);
    r->group_of_cell = calloc(nc, sizeof(int));
    int ok = r->x && r->y && r->group_of_cell;
    for (int m = 0; m < MODELS && ok; m++) {
        if (!r->model_on[m]) continue;
        r->cell_job[m] = calloc(nc, sizeof(ds_batch_job));
        r->run_of_cell[m] = calloc(nc, sizeof(int));
        ok = r->cell_job[m] && r->run_of_cell[m];
        if (ok && r->need_rop) {
            r->sweep_run[m] = calloc((size_t)r->ngroup * (size_t)r->npts, sizeof(int));
            r->rop[m] = calloc(nc, sizeof(double));
            r->rop_ci[m] = calloc(nc, sizeof(double));
            r->rop_status[m] = calloc(nc, sizeof(ds_map_status));
            ok = r->sweep_run[m] && r->rop[m] && r->rop_ci[m] && r->rop_status[m];
        }
        if (ok && r->need_stab) {
            r->stability[m] = calloc(nc, sizeof(ds_stab_cell));
            ok = r->stability[m] != NULL;
        }
    }
    return ok;
}

static ds_average settled_by(ds_map_metric m);

/* The averages an early stop judges: those the metrics read (a
 * comparison's on both models, the WOB behind a read-off; extremes follow
 * their stick share, as their status does). */
static unsigned judged_averages(const ds_map_spec *s) {
    unsigned bits = 0;
    for (int k = 0; k < s->n_metrics; k++) {
        ds_map_metric m = s->metrics[k];
        if (ds_map_metric_linear(m)) continue;
        if (m == DS_MAP_EFFICIENCY_GAIN)
            m = DS_MAP_EFFICIENCY;
        else if (m == DS_MAP_EFFICIENCY_GAIN_TA)
            m = DS_MAP_EFFICIENCY_TA;
        else if (m == DS_MAP_WOB_REDUCTION || m == DS_MAP_ROP_GAIN)
            m = DS_MAP_WOB;
        bits |= 1u << settled_by(m);
    }
    return bits;
}

static int plan(const ds_map_request *rq, int allow_warm, ds_map_result **out, ds_error *err) {
    *out = NULL;
    if (rq->spec->warm_start && !allow_warm)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "map %s: warm_start chains the cells' runs, so only `drillscope map` "
                            "runs it (a report runs every cell on its own, in any shard)",
                            rq->spec->name);
    const double t0 = ds_clock_seconds();
    ds_map_result *r = calloc(1, sizeof *r);
    if (!r) return ds_error_set(err, DS_ERR_NOMEM, "map: out of memory");
    r->spec = *rq->spec;
    const ds_map_spec *s = &r->spec;
    r->nx = s->x.n;
    r->ny = s->y.n;
    r->ncell = r->nx * r->ny;
    r->target_axis = is_target(&s->x) ? 1 : (is_target(&s->y) ? 2 : 0);
    r->model_on[DS_MODEL_BENCHMARK] = (s->models & DS_MAP_BENCHMARK) != 0;
    r->model_on[DS_MODEL_TOOL] = (s->models & DS_MAP_TOOL) != 0;
    for (int k = 0; k < s->n_metrics; k++) {
        const ds_map_metric m = s->metrics[k];
        if (m == DS_MAP_ROP_AT_WOB || m == DS_MAP_ROP_GAIN)
            r->need_rop = 1;
        else if (!ds_map_metric_linear(m))
            r->need_runs = 1;
    }
    /* the roots are cheap: every map that varies the cells' runs knows where
     * nominal drilling turns unstable */
    r->need_stab = r->target_axis == 0;
    r->npts = s->rop_sweep.n;
    r->ngroup = r->target_axis == 1 ? r->ny : (r->target_axis == 2 ? r->nx : r->ncell);
    if (!allocate(r)) {
        ds_map_free(r);
        return ds_error_set(err, DS_ERR_NOMEM, "map: out of memory for %d cells", r->ncell);
    }
    for (int i = 0; i < r->nx; i++) r->x[i] = ds_map_axis_value(&s->x, i);
    for (int j = 0; j < r->ny; j++) r->y[j] = ds_map_axis_value(&s->y, j);

    /* every cell resolved before anything runs: bad cells are bad input */
    int rc = ds_config_resolve(rq->cfg, s->scenario, rq->sets, rq->n_sets, &r->base, err);
    for (int m = 0; m < MODELS && rc == DS_OK; m++) {
        if (!r->model_on[m]) continue;
        for (int j = 0; j < r->ny && rc == DS_OK; j++)
            for (int i = 0; i < r->nx && rc == DS_OK; i++) {
                if (rq->cancel && *rq->cancel)
                    rc = DS_STOP_INTERRUPTED;
                else
                    rc = resolve_cell(rq, r, m, i, j, &r->cell_job[m][i + r->nx * j], NULL, err);
            }
    }
    if (s->early_stop) {
        const unsigned judged = judged_averages(s);
        for (int m = 0; m < MODELS && judged; m++)
            for (int c = 0; r->model_on[m] && c < r->ncell; c++) {
                ds_run_settings *run = &r->cell_job[m][c].run;
                run->early_stop_tolerance = s->early_stop_tolerance;
                run->early_stop_min_window = s->early_stop_min_window;
                run->early_stop_averages = judged;
            }
    }
    for (int c = 0; c < r->ncell; c++) {
        const int i = c % r->nx, j = c / r->nx;
        r->group_of_cell[c] = r->target_axis == 1 ? j : (r->target_axis == 2 ? i : c);
    }
    for (int k = 0; rc == DS_OK && k < s->n_marks; k++) {
        ds_scenario sc;
        rc = ds_config_resolve(rq->cfg, s->marks[k], rq->sets, rq->n_sets, &sc, err);
        const ds_map_axis *ax[2] = {&s->x, &s->y};
        double *dst[2] = {&r->mark_x[k], &r->mark_y[k]};
        for (int a = 0; rc == DS_OK && a < 2; a++) {
            if (is_target(ax[a])) {
                *dst[a] = sc.report.target_wob;
            } else if (ax[a]->k->type == DS_KEY_INTEGER) {
                int v;
                memcpy(&v, (const char *)&sc + ax[a]->k->offset, sizeof v);
                *dst[a] = v;
            } else {
                memcpy(dst[a], (const char *)&sc + ax[a]->k->offset, sizeof(double));
            }
        }
    }

    /* the runs: cells, then the sweeps of each group */
    int n_jobs = 0;
    for (int m = 0; m < MODELS; m++) {
        if (!r->model_on[m]) continue;
        if (r->need_runs) n_jobs += r->ncell;
        if (r->need_rop) n_jobs += r->ngroup * r->npts;
    }
    ds_batch_job *jobs = malloc(sizeof *jobs * (size_t)(n_jobs ? n_jobs : 1));
    r->jobs = malloc(sizeof *r->jobs * (size_t)(n_jobs ? n_jobs : 1));
    r->unique_of = malloc(sizeof(int) * (size_t)(n_jobs ? n_jobs : 1));
    if (rc == DS_OK && (!jobs || !r->jobs || !r->unique_of))
        rc = ds_error_set(err, DS_ERR_NOMEM, "map: out of memory for %d runs", n_jobs);
    int k = 0;
    for (int m = 0; rc == DS_OK && m < MODELS; m++) {
        if (!r->model_on[m]) continue;
        if (r->need_runs)
            for (int c = 0; c < r->ncell; c++) jobs[k++] = r->cell_job[m][c];
        if (r->need_rop)
            for (int g = 0; g < r->ngroup; g++)
                for (int p = 0; p < r->npts; p++) {
                    jobs[k] = r->cell_job[m][group_cell(r, g)];
                    jobs[k].phys.drive.rop = ds_map_axis_value(&s->rop_sweep, p);
                    k++;
                }
    }
    if (rc == DS_OK) {
        r->n_jobs = k;
        r->n_unique = share_jobs(jobs, k, r->unique_of, r->jobs);
        if (r->n_unique < 0) rc = ds_error_set(err, DS_ERR_NOMEM, "map: out of memory");
    }
    free(jobs);
    if (rc == DS_OK) {
        r->unique = calloc((size_t)(r->n_unique ? r->n_unique : 1), sizeof *r->unique);
        if (!r->unique) rc = ds_error_set(err, DS_ERR_NOMEM, "map: out of memory for results");
    }
    if (rc != DS_OK) {
        ds_map_free(r);
        return rc;
    }
    r->seconds = ds_clock_seconds() - t0;
    *out = r;
    return DS_OK;
}

int ds_map_plan(const ds_map_request *rq, ds_map_result **out, ds_error *err) {
    return plan(rq, 0, out, err);
}

int ds_map_run_count(const ds_map_result *r) { return r->n_unique; }
const ds_batch_job *ds_map_run_job(const ds_map_result *r, int k) { return &r->jobs[k]; }
ds_batch_result *ds_map_run_result(ds_map_result *r, int k) { return &r->unique[k]; }

int ds_map_finish(ds_map_result *r, int threads, const ds_map_request *rq, ds_error *err) {
    const double t0 = ds_clock_seconds();
    /* which unique run each cell and sweep point reads */
    int k = 0, rc = DS_OK;
    for (int m = 0; m < MODELS; m++) {
        if (!r->model_on[m]) continue;
        if (r->need_runs)
            for (int c = 0; c < r->ncell; c++) r->run_of_cell[m][c] = r->unique_of[k++];
        if (r->need_rop) {
            for (int g = 0; g < r->ngroup; g++)
                for (int p = 0; p < r->npts; p++)
                    r->sweep_run[m][g * r->npts + p] = r->unique_of[k++];
            for (int c = 0; c < r->ncell; c++)
                read_off(r, m, c, target_of(r, &r->base, c % r->nx, c / r->nx));
        }
    }
    for (int m = 0; rc == DS_OK && r->need_stab && m < MODELS; m++) {
        if (!r->model_on[m]) continue;
        stab_points sp = {r, m};
        int failed = 0;
        ds_error se;
        if (rq && rq->progress) rq->progress("map roots", 0, r->ncell, rq->progress_user);
        rc = ds_stab_grid(&r->base.phys, (ds_model_kind)m, r->ny, r->nx, stab_point, &sp, threads,
                          r->stability[m], &failed, &se);
        if (rc != DS_OK) *err = se;
        if (rq && rq->progress) rq->progress("map roots", r->ncell, r->ncell, rq->progress_user);
    }
    r->seconds += ds_clock_seconds() - t0;
    return rc;
}

/* Warm start: each unique run follows the one before it along a row of
 * cells (x) or along a V_0 sweep, in the order the plan lists the jobs; a
 * run shared with an earlier row or sweep stays where it first ran. */
static int *warm_chains(const ds_map_result *r) {
    int *after = malloc(sizeof(int) * (size_t)(r->n_unique ? r->n_unique : 1));
    char *followed = calloc((size_t)(r->n_unique ? r->n_unique : 1), 1);
    if (!after || !followed) {
        free(after);
        free(followed);
        return NULL;
    }
    for (int u = 0; u < r->n_unique; u++) after[u] = -1;
    int k = 0;
    for (int m = 0; m < MODELS; m++) {
        if (!r->model_on[m]) continue;
        const int rows = r->need_runs ? r->ny : 0, sweeps = r->need_rop ? r->ngroup : 0;
        for (int c = 0; c < rows + sweeps; c++) {
            const int len = c < rows ? r->nx : r->npts;
            int prev = -1;
            for (int p = 0; p < len; p++) {
                const int u = r->unique_of[k++];
                if (prev >= 0 && u > prev && after[u] < 0 && !followed[prev]) {
                    after[u] = prev;
                    followed[prev] = 1;
                }
                prev = u;
            }
        }
    }
    free(followed);
    return after;
}

int ds_map_compute(const ds_map_request *rq, ds_map_result **out, ds_error *err) {
    int rc = plan(rq, 1, out, err);
    if (rc != DS_OK) return rc;
    ds_map_result *r = *out;
    const double t0 = ds_clock_seconds();
    if (r->n_unique > 0) {
        progress_sink ps = {rq};
        int *after = r->spec.warm_start ? warm_chains(r) : NULL;
        if (r->spec.warm_start && !after)
            rc = ds_error_set(err, DS_ERR_NOMEM, "map: out of memory");
        else
            rc = ds_batch_run_chains(r->jobs, after, r->n_unique, r->spec.warm_start_transient,
                                     rq->threads, r->unique, rq->cancel, on_run, &ps, err);
        free(after);
    }
    r->seconds += ds_clock_seconds() - t0;
    if (rc == DS_OK) rc = ds_map_finish(r, rq->threads, rq, err);
    if (rc != DS_OK) {
        ds_map_free(r);
        *out = NULL;
    }
    return rc;
}

/* ---- metrics ------------------------------------------------------------------ */

/* The average whose steady-state check a metric's status follows: its own,
 * or for the extremes (which have none) the stick share they go with. */
static ds_average settled_by(ds_map_metric m) {
    switch (m) {
    case DS_MAP_WOB: return DS_AVG_WOB;
    case DS_MAP_EFFICIENCY: return DS_AVG_EFFICIENCY;
    case DS_MAP_EFFICIENCY_TA: return DS_AVG_EFFICIENCY_TA;
    case DS_MAP_MSE: return DS_AVG_MSE;
    case DS_MAP_AXIAL_STICK:
    case DS_MAP_VELOCITY_MAX: return DS_AVG_AXIAL_STICK;
    case DS_MAP_TORSIONAL_STICK:
    case DS_MAP_SEVERITY: return DS_AVG_TORSIONAL_STICK;
    default: return DS_AVG_WOB; /* read-offs follow the WOB they are read off */
    }
}

static ds_map_status run_status(const ds_sim_stats *st, ds_map_metric m) {
    if (st->status != DS_OK) return DS_MAP_FAILED;
    return st->unsettled & (1u << settled_by(m)) ? DS_MAP_NOT_SETTLED : DS_MAP_OK;
}

static ds_map_status worse(ds_map_status a, ds_map_status b) { return a > b ? a : b; }

/* A per-model metric from its run. */
static double model_value(const ds_map_result *r, ds_map_metric m, int model, int cell, double *ci,
                          ds_map_status *status, const char **reason) {
    const double nan = (double)NAN;
    *ci = nan;
    if (reason) *reason = "";
    if (m == DS_MAP_ROP_AT_WOB) {
        *status = r->rop_status[model][cell];
        *ci = r->rop_ci[model][cell];
        if (*status == DS_MAP_FAILED && reason) *reason = "every run of the V_0 sweep failed";
        if (*status == DS_MAP_NOT_REACHED && reason)
            *reason = "<W> does not reach the target WOB over the V_0 sweep";
        return r->rop[model][cell];
    }
    if (m == DS_MAP_GROWTH || m == DS_MAP_UNSTABLE) {
        const ds_stab_cell *sc = &r->stability[model][cell];
        *status = sc->status == DS_OK ? DS_MAP_OK : DS_MAP_FAILED;
        if (*status == DS_MAP_FAILED) {
            if (reason) *reason = "the characteristic roots could not be resolved";
            return nan;
        }
        return m == DS_MAP_GROWTH ? sc->growth_per_s : (double)sc->unstable_count;
    }
    const ds_batch_result *res = &r->unique[r->run_of_cell[model][cell]];
    const ds_sim_stats *st = &res->stats;
    *status = run_status(st, m);
    if (*status == DS_MAP_FAILED) {
        if (reason) *reason = st->message[0] ? st->message : res->error;
        return nan;
    }
    switch (m) {
    case DS_MAP_WOB: return ds_results_average(st, DS_AVG_WOB, ci);
    case DS_MAP_EFFICIENCY: return ds_results_average(st, DS_AVG_EFFICIENCY, ci);
    case DS_MAP_EFFICIENCY_TA: return ds_results_average(st, DS_AVG_EFFICIENCY_TA, ci);
    case DS_MAP_MSE: return ds_results_average(st, DS_AVG_MSE, ci);
    case DS_MAP_AXIAL_STICK: return ds_results_average(st, DS_AVG_AXIAL_STICK, ci);
    case DS_MAP_TORSIONAL_STICK: return ds_results_average(st, DS_AVG_TORSIONAL_STICK, ci);
    case DS_MAP_VELOCITY_MAX: return st->bit_velocity_max * 1e3;
    case DS_MAP_SEVERITY: {
        const double omega0 = r->cell_job[model][cell].phys.drive.rotary_speed;
        return (st->bit_speed_max - st->bit_speed_min) / (2.0 * omega0);
    }
    default: break;
    }
    return nan;
}

double ds_map_value(const ds_map_result *r, ds_map_metric m, ds_model_kind model, int i, int j,
                    double *ci, ds_map_status *status, const char **reason) {
    const int cell = i + r->nx * j;
    if (!ds_map_metric_compares(m)) return model_value(r, m, (int)model, cell, ci, status, reason);
    /* the tool against the benchmark in the same cell */
    static const ds_map_metric BASE[DS_MAP_METRIC_COUNT] = {
        [DS_MAP_EFFICIENCY_GAIN] = DS_MAP_EFFICIENCY,
        [DS_MAP_EFFICIENCY_GAIN_TA] = DS_MAP_EFFICIENCY_TA,
        [DS_MAP_WOB_REDUCTION] = DS_MAP_WOB,
        [DS_MAP_ROP_GAIN] = DS_MAP_ROP_AT_WOB,
    };
    double cb, ct;
    ds_map_status sb, st;
    const char *rb, *rt;
    const double b = model_value(r, BASE[m], DS_MODEL_BENCHMARK, cell, &cb, &sb, &rb);
    const double t = model_value(r, BASE[m], DS_MODEL_TOOL, cell, &ct, &st, &rt);
    *status = worse(sb, st);
    if (reason) *reason = st >= sb ? rt : rb;
    if (m == DS_MAP_WOB_REDUCTION) {
        *ci = sqrt(cb * cb + ct * ct);
        return b - t;
    }
    const double g = t / b;
    *ci = fabs(g) * sqrt((cb / b) * (cb / b) + (ct / t) * (ct / t));
    return g;
}

int ds_map_has_stability(const ds_map_result *r, ds_model_kind model) {
    return r->need_stab && r->model_on[model];
}

int ds_map_mark(const ds_map_result *r, int k, double *x, double *y, const char **name) {
    if (k < 0 || k >= r->spec.n_marks) return -1;
    *x = r->mark_x[k];
    *y = r->mark_y[k];
    if (name) *name = r->spec.marks[k];
    return 0;
}

void ds_map_counts_of(const ds_map_result *r, ds_map_counts *o) {
    memset(o, 0, sizeof *o);
    o->cells = r->ncell;
    o->simulations = r->n_unique;
    o->shared = r->n_jobs - r->n_unique;
    for (int m = 0; m < MODELS; m++)
        if (r->model_on[m] && r->need_stab) o->stability_points += r->ncell;
    for (int k = 0; k < r->spec.n_metrics; k++) {
        const ds_map_metric m = r->spec.metrics[k];
        for (int model = 0; model < MODELS; model++) {
            if (!r->model_on[model] || (ds_map_metric_compares(m) && model != DS_MODEL_TOOL))
                continue;
            for (int c = 0; c < r->ncell; c++) {
                double ci;
                ds_map_status st;
                ds_map_value(r, m, (ds_model_kind)model, c % r->nx, c / r->nx, &ci, &st, NULL);
                o->failed += st == DS_MAP_FAILED;
                o->not_settled += st == DS_MAP_NOT_SETTLED;
                o->not_reached += st == DS_MAP_NOT_REACHED;
            }
        }
    }
    o->seconds = r->seconds;
}

/* ---- approximations ----------------------------------------------------------- */

/* Whether run u ended early: the flag, or (a report's merged parts keep
 * only the numbers) a cold run that ended before its duration. */
static int stopped_early(const ds_map_result *r, int u) {
    const ds_sim_stats *st = &r->unique[u].stats;
    const double end = r->jobs[u].run.duration;
    return st->status == DS_OK &&
           (st->stopped_early || (!r->unique[u].warm && st->t_end < end * (1.0 - 1e-12)));
}

void ds_map_approximations(const ds_map_result *r, char *buf, size_t size) {
    const ds_map_spec *s = &r->spec;
    buf[0] = '\0';
    const int early = s->early_stop && r->n_unique > 0, warm = s->warm_start && r->n_unique > 0;
    if (!early && !warm) return;
    int n_early = 0, n_warm = 0;
    for (int u = 0; u < r->n_unique; u++) {
        n_early += stopped_early(r, u);
        n_warm += r->unique[u].warm;
    }
    size_t at = (size_t)snprintf(buf, size, "Approximations:");
    if (early && at < size)
        at += (size_t)snprintf(buf + at, size - at,
                               " early stop (averages within %.3g %% at 95 %%, after %.3g s: "
                               "%d of %d runs)%s",
                               100.0 * s->early_stop_tolerance, s->early_stop_min_window, n_early,
                               r->n_unique, warm ? ";" : ".");
    if (warm && at < size)
        snprintf(buf + at, size - at,
                 " warm start (from the end of the run before along %s, averaged after %.3g s: "
                 "%d of %d runs).",
                 r->need_rop && !r->need_runs ? "V_0" : "x", s->warm_start_transient, n_warm,
                 r->n_unique);
}

void ds_map_cell_approximation(const ds_map_result *r, ds_model_kind model, int i, int j, char *buf,
                               size_t size) {
    buf[0] = '\0';
    if (!(r->spec.early_stop || r->spec.warm_start) || !r->model_on[model] || r->n_unique == 0)
        return;
    const int cell = i + r->nx * j;
    int runs = 0, n_early = 0, n_warm = 0, last = -1;
    if (r->need_runs) {
        last = r->run_of_cell[model][cell];
        runs++;
        n_early += stopped_early(r, last);
        n_warm += r->unique[last].warm;
    }
    if (r->need_rop) {
        const int g = r->group_of_cell[cell];
        for (int p = 0; p < r->npts; p++) {
            last = r->sweep_run[model][g * r->npts + p];
            runs++;
            n_early += stopped_early(r, last);
            n_warm += r->unique[last].warm;
        }
    }
    size_t at = 0;
    if (runs == 1) {
        if (n_early)
            at = (size_t)snprintf(buf, size, "early stop at %.1f s", r->unique[last].stats.t_end);
        if (n_warm && at < size) snprintf(buf + at, size - at, "%swarm start", at ? "; " : "");
        return;
    }
    if (n_early) at = (size_t)snprintf(buf, size, "early stop in %d of %d runs", n_early, runs);
    if (n_warm && at < size)
        snprintf(buf + at, size - at, "%swarm start in %d of %d runs", at ? "; " : "", n_warm,
                 runs);
}
