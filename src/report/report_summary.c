/* report_summary: the comparison with the paper and summary.json. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "ds_file.h"
#include "ds_json.h"
#include "ds_results.h"
#include "ds_map_output.h"
#include "report_impl.h"
#include "ds_constants.h"
#include "drillscope/ds_version.h"

static int ok(const ds_report_data *d, int s) { return d->run[s].stats.status == DS_OK; }

/* Largest wearflat reduction 1 - <W_f>/W_f,max over a sweep [%], and the
 * V_0 where it occurs [ft/hr]. */
static double max_wf_reduction(const ds_report_data *d, int s, double *at) {
    double best = (double)NAN;
    const double wf_max = d->rec[s].groups.wf_max;
    *at = (double)NAN;
    for (int p = 0; p < d->points; p++) {
        const ds_sim_stats *st = &d->sweep[s][p].stats;
        if (st->status != DS_OK) continue;
        double r = 100.0 * (1.0 - st->wf_mean / wf_max);
        if (!(r <= best)) {
            best = r;
            *at = d->sweep_rop[p] * DS_FT_HR_PER_M_S;
        }
    }
    return best;
}

/* <W> of a sweep interpolated at V_0 = rop [N] (NaN outside it or next to a
 * failed point). */
static double wob_at(const ds_report_data *d, const ds_batch_result *r, double rop) {
    for (int p = 0; p + 1 < d->points; p++) {
        const double r0 = d->sweep_rop[p], r1 = d->sweep_rop[p + 1];
        if (rop < r0 || rop > r1) continue;
        if (r[p].stats.status != DS_OK || r[p + 1].stats.status != DS_OK) return (double)NAN;
        const double w = (rop - r0) / (r1 - r0);
        return r[p].stats.wob_mean * (1.0 - w) + r[p + 1].stats.wob_mean * w;
    }
    return (double)NAN;
}

/* The 95 % half-width of a read-off at the target WOB [ft/hr], from the
 * <W> intervals of the two points around it and the curve's slope there. */
static double read_off_ci(const ds_report_data *d, const ds_batch_result *r, double rop) {
    for (int p = 0; p + 1 < d->points; p++) {
        const double r0 = d->sweep_rop[p], r1 = d->sweep_rop[p + 1];
        if (!(rop >= r0 && rop <= r1)) continue;
        const ds_sim_stats *a = &r[p].stats, *b = &r[p + 1].stats;
        if (a->status != DS_OK || b->status != DS_OK) return (double)NAN;
        const double slope = (b->wob_mean - a->wob_mean) / (r1 - r0);
        const double hw = fmax(a->ci95[DS_AVG_WOB], b->ci95[DS_AVG_WOB]);
        return fabs(hw / slope) * DS_FT_HR_PER_M_S;
    }
    return (double)NAN;
}

const char *ds_report_stop_words(int status) {
    switch (status) {
    case DS_STOP_BIT_BOUNCE: return "bit bounce";
    case DS_STOP_BACKWARD_ROTATION: return "backward rotation";
    case DS_STOP_NONFINITE: return "a non-finite state";
    case DS_STOP_INTERRUPTED: return "interrupted";
    default: return "an error";
    }
}

void ds_report_failures_text(const double *rop, int points, const ds_batch_result *r, char *buf,
                             size_t size) {
    int n = 0, first = -1, last = -1, same = 1;
    for (int p = 0; p < points; p++) {
        if (r[p].stats.status == DS_OK) continue;
        if (first < 0) first = p;
        same = same && r[p].stats.status == r[first].stats.status;
        last = p;
        n++;
    }
    buf[0] = '\0';
    if (n == 0) return;
    if (n <= 3) {
        size_t at = 0;
        for (int p = first; p <= last; p++) {
            if (r[p].stats.status == DS_OK) continue;
            int w = snprintf(buf + at, size - at, "%s%s at V_0 = %.4g ft/hr", at ? ", " : "",
                             ds_report_stop_words(r[p].stats.status), rop[p] * DS_FT_HR_PER_M_S);
            if (w < 0 || (size_t)w >= size - at) break;
            at += (size_t)w;
        }
        return;
    }
    snprintf(buf, size, "%s at %d of %d points, V_0 = %.4g to %.4g ft/hr",
             same ? ds_report_stop_words(r[first].stats.status) : "failures", n, points,
             rop[first] * DS_FT_HR_PER_M_S, rop[last] * DS_FT_HR_PER_M_S);
}

static void relative(ds_comparison *c, double tolerance) {
    double dev = (c->ours - c->paper) / c->paper;
    snprintf(c->deviation, sizeof c->deviation, "%+.1f %%", 100.0 * dev);
    c->agrees = fabs(dev) <= tolerance;
    c->beyond_scatter = isfinite(c->ours_ci95) ? fabs(c->ours - c->paper) > c->ours_ci95 : 1;
}

static void points(ds_comparison *c, double tolerance) {
    double dev = c->ours - c->paper;
    snprintf(c->deviation, sizeof c->deviation, "%+.1f points", dev);
    c->agrees = fabs(dev) <= tolerance;
    c->beyond_scatter = 1;
}

static void add_reason(ds_comparison *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void add_reason(ds_comparison *c, const char *fmt, ...) {
    size_t at = strlen(c->reason);
    if (at + 2 >= sizeof c->reason) return;
    if (at) {
        c->reason[at++] = ' ';
        c->reason[at] = '\0';
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->reason + at, sizeof c->reason - at, fmt, ap);
    va_end(ap);
}

/* ---- the comparisons: one function per kind of printed number ----------- */

/* Table 2: the paper's efficiency is compared with the time-averaged
 * reading, the one that matches its definition (docs/model.md section 6). */
static void cmp_efficiency(const ds_report_data *d, int s, ds_comparison *c) {
    const ds_sim_stats *st = &d->run[s].stats;
    if (!ok(d, s)) {
        c->ours = c->ours_ci95 = (double)NAN;
        snprintf(c->ours_text, sizeof c->ours_text, "failed");
        relative(c, 0.05);
        add_reason(c, "the run stopped: %s", st->message);
        return;
    }
    c->ours = st->efficiency_time_averaged_doc;
    c->ours_ci95 = st->ci95[DS_AVG_EFFICIENCY_TA];
    snprintf(c->ours_text, sizeof c->ours_text, "%.3f \u00b1 %.3f (kinematic %.3f)", c->ours,
             c->ours_ci95, st->efficiency);
    relative(c, 0.05);
    if (c->agrees) return;
    const double ratio_paper = c->paper / st->efficiency;
    const double ratio_ours = st->efficiency_time_averaged_doc / st->efficiency;
    add_reason(c,
               "The paper's value lies %s this run's kinematic reading (%.3f) and its "
               "time-averaged one (%.3f): it corresponds to a time-averaged depth of cut %.2f "
               "times the kinematic one, where this run's is %.2f times (it spends %.1f %% of "
               "its window in torsional stick, where the depth of cut stays frozen while time "
               "runs on).",
               c->paper > st->efficiency && c->paper < c->ours ? "between" : "outside",
               st->efficiency, c->ours, ratio_paper, ratio_ours,
               100.0 * st->torsional_stick_fraction);
    if (c->beyond_scatter)
        add_reason(c, "The deviation is %.1f times the run's own 95 %% interval.",
                   fabs(c->ours - c->paper) / c->ours_ci95);
}

/* Fig. 7: the ROP at which the sweep's <W> reaches the target WOB. */
static void cmp_rop(const ds_report_data *d, int s, ds_comparison *c) {
    c->ours = d->rop_at_target[s] * DS_FT_HR_PER_M_S;
    c->ours_ci95 = read_off_ci(d, d->sweep[s], d->rop_at_target[s]);
    if (isnan(c->ours))
        snprintf(c->ours_text, sizeof c->ours_text, "not reached");
    else
        snprintf(c->ours_text, sizeof c->ours_text, "%.1f \u00b1 %.2f ft/hr", c->ours,
                 c->ours_ci95);
    relative(c, 0.05);
    char failures[256];
    ds_report_failures_text(d->sweep_rop, d->points, d->sweep[s], failures, sizeof failures);
    if (d->rop_spans_failed[s])
        add_reason(c, "The read-off interpolates across a failed point (%s).", failures);
    else if (failures[0])
        add_reason(c, "The sweep has failed points (%s), away from the read-off.", failures);
    if (c->agrees) return;
    const double target = d->scen[s].report.target_wob;
    const double steady = wob_at(d, d->sweep[s], c->paper * DS_M_S_PER_FT_HR);
    add_reason(c, "In steady state <W> at the paper's %.1f ft/hr is %.1f kN, not %.0f kN.",
               c->paper, steady / 1e3, target / 1e3);
    if (d->transient[s]) {
        const ds_report_settings *rs = &d->scen[s].report;
        const double tr = d->rop_at_target_transient[s] * DS_FT_HR_PER_M_S;
        char tf[256];
        ds_report_failures_text(d->transient_rop, d->transient_points, d->transient[s], tf,
                                sizeof tf);
        if (isfinite(tr))
            add_reason(
                c,
                "Start-up check: started from a string %s by %.2f m and averaged from "
                "t = 0 over %.0f s, the model reads %.1f ft/hr (%+.1f %% from the paper)%s%s%s.",
                rs->transient_check_offset < 0 ? "compressed" : "extended",
                fabs(rs->transient_check_offset), rs->transient_check_duration, tr,
                100.0 * (tr - c->paper) / c->paper, tf[0] ? "; failed points: " : "", tf,
                d->rop_transient_spans_failed[s] ? ", interpolated across one" : "");
        else
            add_reason(c,
                       "Start-up check: started from a string %s by %.2f m and averaged from "
                       "t = 0 over %.0f s, the model %s%s.",
                       rs->transient_check_offset < 0 ? "compressed" : "extended",
                       fabs(rs->transient_check_offset), rs->transient_check_duration,
                       tf[0] ? "leaves its domain: " : "does not reach the target WOB", tf);
    }
    const int bm = s == DS_AST_50 ? DS_BM_50 : (s == DS_AST_120 ? DS_BM_120 : -1);
    if (bm >= 0) {
        const double paper_bm = bm == DS_BM_50 ? 10.0 : 15.7;
        add_reason(c,
                   "The tool's gain over the benchmark at equal WOB is %.2fx here, %.2fx in "
                   "the paper.",
                   d->rop_at_target[s] / d->rop_at_target[bm], c->paper / paper_bm);
    }
}

static void cmp_wf_max(const ds_report_data *d, int s, ds_comparison *c) {
    c->ours = d->rec[s].groups.wf_max / 1e3;
    c->ours_ci95 = (double)NAN; /* exact: a formula of the parameters */
    snprintf(c->ours_text, sizeof c->ours_text, "%.2f kN", c->ours);
    relative(c, 0.001);
}

/* The text's wearflat reduction: the largest over the V_0 sweep. */
static void cmp_wf_reduction(const ds_report_data *d, int s, ds_comparison *c) {
    double at;
    c->ours = max_wf_reduction(d, s, &at);
    c->ours_ci95 = (double)NAN;
    const int tool = s == DS_AST_50 || s == DS_AST_120;
    snprintf(c->ours_text, sizeof c->ours_text, "%s%.1f %%", tool ? "up to " : "", c->ours);
    points(c, tool ? 5.0 : 1.0);
    if (!c->agrees)
        add_reason(c,
                   "Largest reduction over this sweep (%.0f to %.0f ft/hr, at %.0f ft/hr); the "
                   "paper reads it off its Fig. 8, whose sweep range and resolution it does not "
                   "state.",
                   d->sweep_rop[0] * DS_FT_HR_PER_M_S,
                   d->sweep_rop[d->points - 1] * DS_FT_HR_PER_M_S, at);
}

static void cmp_peak_velocity(const ds_report_data *d, int s, ds_comparison *c) {
    const int bm = s == DS_AST_120 ? DS_BM_120 : DS_BM_50;
    const double vb = d->run[bm].stats.bit_velocity_max, vt = d->run[s].stats.bit_velocity_max;
    c->ours = (ok(d, bm) && ok(d, s)) ? vt / vb : (double)NAN;
    c->ours_ci95 = (double)NAN;
    snprintf(c->ours_text, sizeof c->ours_text, "%.1fx (%.1f vs %.1f mm/s)", c->ours, vt * 1e3,
             vb * 1e3);
    relative(c, 0.25); /* "up to" read off a plot */
    if (!c->agrees)
        add_reason(c, "Peaks of a stick/slip limit cycle vary from cycle to cycle; the paper "
                      "gives an upper bound read off Fig. 5.");
}

static void cmp_transient(const ds_report_data *d, int s, ds_comparison *c) {
    c->ours = d->transient_bm_50;
    c->ours_ci95 = (double)NAN;
    snprintf(c->ours_text, sizeof c->ours_text, "%.0f s", c->ours);
    relative(c, 0.25);
    add_reason(c,
               "Measured as the first time after which the bit speed swings by 95 %% of its "
               "limit-cycle amplitude within 20 s; it depends on the initial kick (%s's "
               "initial.* keys), which the paper gives only as \"small\".",
               ds_report_scenario_names[s]);
}

typedef void (*compare_fn)(const ds_report_data *d, int s, ds_comparison *c);

/* Every number the paper prints that the report checks. */
static const struct {
    const char *id; /* stem; the scenario's name is appended */
    int scen;
    const char *item, *paper_text;
    double paper;
    compare_fn fn;
} COMPARISONS[] = {
    {"efficiency", DS_BM_50, "efficiency, benchmark, 50 rev/min (Table 2)", "0.321", 0.321,
     cmp_efficiency},
    {"efficiency", DS_AST_50, "efficiency, with tool, 50 rev/min (Table 2)", "0.372", 0.372,
     cmp_efficiency},
    {"efficiency", DS_BM_120, "efficiency, benchmark, 120 rev/min (Table 2)", "0.166", 0.166,
     cmp_efficiency},
    {"efficiency", DS_AST_120, "efficiency, with tool, 120 rev/min (Table 2)", "0.205", 0.205,
     cmp_efficiency},
    {"rop_at_target", DS_BM_50, "ROP at <W> = 75 kN, benchmark, 50 rev/min (Fig. 7a)", "10 ft/hr",
     10.0, cmp_rop},
    {"rop_at_target", DS_AST_50, "ROP at <W> = 75 kN, with tool, 50 rev/min (Fig. 7a)",
     "22.9 ft/hr", 22.9, cmp_rop},
    {"rop_at_target", DS_BM_120, "ROP at <W> = 75 kN, benchmark, 120 rev/min (Fig. 7b)",
     "15.7 ft/hr", 15.7, cmp_rop},
    {"rop_at_target", DS_AST_120, "ROP at <W> = 75 kN, with tool, 120 rev/min (Fig. 7b)",
     "23.8 ft/hr", 23.8, cmp_rop},
    {"wf_max", DS_BM_50, "W_f,max = n a l_n sigma", "69.12 kN", 69.12, cmp_wf_max},
    {"wf_reduction", DS_BM_50, "<W_f> below W_f,max, benchmark, 50 rev/min (text, Fig. 8a)", "~0",
     0.0, cmp_wf_reduction},
    {"wf_reduction", DS_AST_50, "<W_f> below W_f,max, with tool, 50 rev/min (text, Fig. 8a)",
     "up to 20 %", 20.0, cmp_wf_reduction},
    {"wf_reduction", DS_BM_120, "<W_f> below W_f,max, benchmark, 120 rev/min (text, Figs. 8b, 9a)",
     "~0", 0.0, cmp_wf_reduction},
    {"wf_reduction", DS_AST_120, "<W_f> below W_f,max, with tool, 120 rev/min (text, Figs. 8b, 9b)",
     "up to 10 %", 10.0, cmp_wf_reduction},
    {"peak_velocity_ratio", DS_AST_50,
     "peak bit axial velocity, tool vs benchmark, 50 rev/min (Fig. 5)", "up to 5x", 5.0,
     cmp_peak_velocity},
    {"transient", DS_BM_50, "transient before the limit cycle, benchmark, 50 rev/min (text)",
     "~80 s", 80.0, cmp_transient},
};
enum { N_COMPARISONS = (int)(sizeof COMPARISONS / sizeof COMPARISONS[0]) };
_Static_assert((int)N_COMPARISONS <= (int)DS_REPORT_MAX_COMPARISONS, "room for every comparison");

/* Whether id is one of the space- or comma-separated words of list. */
static int listed(const char *list, const char *id) {
    const size_t n = strlen(id);
    for (const char *p = list; *p;) {
        p += strspn(p, " ,\t");
        const size_t w = strcspn(p, " ,\t");
        if (w == n && strncmp(p, id, n) == 0) return 1;
        p += w;
    }
    return 0;
}

int ds_report_compare(const ds_report_data *d, ds_comparison *rows) {
    const char *expected = d->scen[DS_BM_50].report.expected_deviations;
    for (int i = 0; i < N_COMPARISONS; i++) {
        ds_comparison *c = &rows[i];
        memset(c, 0, sizeof *c);
        const int s = COMPARISONS[i].scen;
        if (strcmp(COMPARISONS[i].id, "wf_max") == 0 || strcmp(COMPARISONS[i].id, "transient") == 0)
            snprintf(c->id, sizeof c->id, "%s", COMPARISONS[i].id);
        else
            snprintf(c->id, sizeof c->id, "%s_%s", COMPARISONS[i].id, ds_report_scenario_names[s]);
        c->item = COMPARISONS[i].item;
        c->paper_text = COMPARISONS[i].paper_text;
        c->paper = COMPARISONS[i].paper;
        COMPARISONS[i].fn(d, s, c);
        c->expected = listed(expected, c->id);
    }
    return N_COMPARISONS;
}

/* ---- summary.json --------------------------------------------------------- */

static void per_scenario(ds_json *j, const char *key, const ds_report_data *d,
                         double (*value)(const ds_report_data *, int)) {
    ds_json_begin_object(j, key);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        ds_json_number(j, ds_report_scenario_names[s], value(d, s));
    ds_json_end_object(j);
}

static double v_eff(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.efficiency : (double)NAN;
}
static double v_eff_ta(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.efficiency_time_averaged_doc : (double)NAN;
}
static double v_wob(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.wob_mean / 1e3 : (double)NAN;
}
static double v_wf(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.wf_mean / 1e3 : (double)NAN;
}
static double v_wc(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.wc_mean / 1e3 : (double)NAN;
}
static double v_rop(const ds_report_data *d, int s) {
    return d->rop_at_target[s] / DS_M_S_PER_FT_HR;
}

/* One sweep's averages with their intervals, point by point (null where a
 * point failed: its status says why). */
static void sweep_members(ds_json *j, int points, const ds_batch_result *r) {
    static const struct {
        ds_average k;
        const char *key;
        double scale;
    } COLUMNS[] = {{DS_AVG_WOB, "wob_mean_kN", 1e-3},
                   {DS_AVG_WC, "wc_mean_kN", 1e-3},
                   {DS_AVG_WF, "wf_mean_kN", 1e-3},
                   {DS_AVG_EFFICIENCY, "efficiency", 1.0},
                   {DS_AVG_EFFICIENCY_TA, "efficiency_time_averaged_doc", 1.0}};
    for (size_t c = 0; c < sizeof COLUMNS / sizeof COLUMNS[0]; c++)
        for (int ci = 0; ci < 2; ci++) {
            char key[80];
            snprintf(key, sizeof key, "%s%s", COLUMNS[c].key, ci ? "_ci95" : "");
            ds_json_begin_array(j, key);
            for (int p = 0; p < points; p++) {
                const ds_sim_stats *st = &r[p].stats;
                const double v = ci ? st->ci95[COLUMNS[c].k] : ds_sim_average(st, COLUMNS[c].k);
                ds_json_number(j, NULL, st->status == DS_OK ? v * COLUMNS[c].scale : (double)NAN);
            }
            ds_json_end_array(j);
        }
    ds_json_begin_array(j, "status");
    for (int p = 0; p < points; p++)
        ds_json_string(j, NULL, ds_results_status_name(r[p].stats.status));
    ds_json_end_array(j);
}

static void axis_members(ds_json *j, const char *key, const ds_map_axis *a) {
    ds_json_begin_object(j, key);
    ds_json_string(j, "key", a->key);
    ds_json_string(j, "unit", a->unit);
    ds_json_number_digits(j, "from", ds_map_axis_display(a, a->lo), 15);
    ds_json_number_digits(j, "to", ds_map_axis_display(a, a->hi), 15);
    ds_json_integer(j, "points", a->n);
    ds_json_bool(j, "log", a->log);
    ds_json_end_object(j);
}

/* The report's maps: what they ran and, per panel, the range of the metric
 * with where it is reached and how many cells lie above 1 (gains) or 0. */
static void maps_members(ds_json *j, const ds_report_data *d) {
    ds_json_begin_object(j, "maps");
    for (int m = 0; m < d->n_maps; m++) {
        const ds_map_result *r = d->maps[m];
        const ds_map_spec *s = ds_map_spec_of(r);
        ds_map_counts c;
        ds_map_counts_of(r, &c);
        ds_json_begin_object(j, s->name);
        ds_json_string(j, "description", s->description);
        ds_json_string(j, "scenario", s->scenario);
        axis_members(j, "x", &s->x);
        axis_members(j, "y", &s->y);
        ds_json_integer(j, "cells", c.cells);
        ds_json_integer(j, "simulations", c.simulations);
        ds_json_integer(j, "shared_runs", c.shared);
        ds_json_integer(j, "failed", c.failed);
        ds_json_integer(j, "not_settled", c.not_settled);
        ds_json_integer(j, "not_reached", c.not_reached);
        ds_json_begin_array(j, "panels");
        for (int k = 0; k < s->n_metrics; k++)
            for (int model = 0; model < 2; model++) {
                const ds_map_metric mt = s->metrics[k];
                const int on = ds_map_metric_compares(mt)
                                   ? model == DS_MODEL_TOOL
                                   : (s->models & (model ? DS_MAP_TOOL : DS_MAP_BENCHMARK)) != 0;
                if (!on) continue;
                const double threshold = ds_map_metric_is_gain(mt) ? 1.0 : 0.0;
                ds_map_summary g;
                ds_map_summarize(r, mt, (ds_model_kind)model, threshold, &g);
                ds_json_begin_object(j, NULL);
                ds_json_string(j, "metric", ds_map_metric_name(mt));
                if (!ds_map_metric_compares(mt))
                    ds_json_string(j, "model", model ? "tool" : "benchmark");
                ds_json_integer(j, "valued", g.valued);
                ds_json_integer(j, "not_settled", g.not_settled);
                ds_json_number(j, "min", g.min);
                ds_json_begin_array(j, "min_at");
                ds_json_number(j, NULL, g.valued ? g.min_x : (double)NAN);
                ds_json_number(j, NULL, g.valued ? g.min_y : (double)NAN);
                ds_json_end_array(j);
                ds_json_number(j, "max", g.max);
                ds_json_begin_array(j, "max_at");
                ds_json_number(j, NULL, g.valued ? g.max_x : (double)NAN);
                ds_json_number(j, NULL, g.valued ? g.max_y : (double)NAN);
                ds_json_end_array(j);
                ds_json_integer(j, threshold == 1.0 ? "above_1" : "above_0", g.above);
                ds_json_end_object(j);
            }
        ds_json_end_array(j);
        ds_json_end_object(j);
    }
    ds_json_end_object(j);
}

/* The rightmost roots of each scenario's nominal drilling. */
static void stability_members(ds_json *j, const ds_report_data *d) {
    ds_json_begin_object(j, "stability");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const ds_stab_result *r = &d->stab[s];
        ds_json_begin_object(j, ds_report_scenario_names[s]);
        ds_json_bool(j, "resolved", d->stab_rc[s] == DS_OK);
        if (d->stab_rc[s] == DS_OK) {
            ds_json_integer(j, "unstable_count", r->unstable_count);
            ds_json_begin_array(j, "roots");
            for (int k = 0; k < r->n_roots && k < DS_STAB_MIN_ROOTS; k++) {
                const ds_stab_root *x = &r->roots[k];
                ds_json_begin_object(j, NULL);
                ds_json_number(j, "growth_per_s", x->growth_per_s);
                ds_json_number(j, "frequency_rad_s", x->omega_rad_s);
                ds_json_number(j, "frequency_hz", x->frequency_hz);
                ds_json_number(j, "period_s", isfinite(x->period_s) ? x->period_s : (double)NAN);
                ds_json_string(j, "mode", ds_stab_mode_name(x->mode));
                ds_json_number(j, "bit_axial_over_rotary", x->bit_axial_over_rotary);
                ds_json_end_object(j);
            }
            ds_json_end_array(j);
            const int t = ds_report_torsional_root(r);
            ds_json_number(j, "torsional_mode_growth_per_s",
                           t >= 0 ? r->roots[t].growth_per_s : (double)NAN);
        }
        ds_json_end_object(j);
    }
    char words[2048];
    ds_report_stability_findings(d, words, sizeof words);
    ds_json_string(j, "findings", words);
    ds_json_end_object(j);
}

int ds_report_summary(const ds_report_data *d, const char *out_dir, ds_error *err) {
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/summary.json", out_dir);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    ds_json j;
    ds_json_init(&j, f.fp);
    ds_json_begin_object(&j, NULL);
    ds_json_string(&j, "software", "drillscope " DRILLSCOPE_VERSION);
    ds_json_string(&j, "config", d->config_name);
    ds_json_string(&j, "config_hash", d->config_hash);
    per_scenario(&j, "efficiency", d, v_eff);
    per_scenario(&j, "efficiency_time_averaged_doc", d, v_eff_ta);
    per_scenario(&j, "wob_mean_kN", d, v_wob);
    per_scenario(&j, "wc_mean_kN", d, v_wc);
    per_scenario(&j, "wf_mean_kN", d, v_wf);
    per_scenario(&j, "rop_at_75kN_ft_per_hr", d, v_rop);
    ds_json_number(&j, "target_wob_kN", d->scen[DS_BM_50].report.target_wob / 1e3);
    ds_json_begin_object(&j, "status");
    int failed = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_json_string(&j, ds_report_scenario_names[s], ok(d, s) ? "ok" : "failed");
        failed += !ok(d, s);
    }
    ds_json_end_object(&j);
    ds_json_integer(&j, "failed_scenarios", failed);
    ds_json_begin_object(&j, "settled");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        if (ok(d, s))
            ds_json_bool(&j, ds_report_scenario_names[s], d->run[s].stats.settled);
        else
            ds_json_number(&j, ds_report_scenario_names[s], (double)NAN);
    }
    ds_json_end_object(&j);
    /* every sweep point that did not run to its end, in sweep order */
    ds_json_begin_array(&j, "failed_points");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int p = 0; p < d->points; p++) {
            const ds_sim_stats *st = &d->sweep[s][p].stats;
            if (st->status == DS_OK) continue;
            ds_json_begin_object(&j, NULL);
            ds_json_string(&j, "scenario", ds_report_scenario_names[s]);
            ds_json_string(&j, "key", "drive.rop");
            ds_json_number_digits(&j, "value", d->sweep_rop[p] * DS_FT_HR_PER_M_S, 15);
            ds_json_string(&j, "unit", "ft/hr");
            ds_json_string(&j, "reason", ds_results_status_name(st->status));
            ds_json_string(&j, "message", st->message);
            ds_json_number(&j, "t_s", st->t_end);
            ds_json_end_object(&j);
        }
    ds_json_end_array(&j);

    ds_comparison rows[DS_REPORT_MAX_COMPARISONS];
    int n = ds_report_compare(d, rows);
    ds_json_begin_array(&j, "comparison");
    for (int i = 0; i < n; i++) {
        ds_json_begin_object(&j, NULL);
        ds_json_string(&j, "id", rows[i].id);
        ds_json_string(&j, "item", rows[i].item);
        ds_json_string(&j, "paper", rows[i].paper_text);
        ds_json_string(&j, "drillscope", rows[i].ours_text);
        ds_json_string(&j, "deviation", rows[i].deviation);
        ds_json_number(&j, "paper_value", rows[i].paper);
        ds_json_number(&j, "drillscope_value", rows[i].ours);
        ds_json_number(&j, "drillscope_ci95", rows[i].ours_ci95);
        ds_json_bool(&j, "agrees", rows[i].agrees);
        if (isfinite(rows[i].ours_ci95))
            ds_json_bool(&j, "beyond_scatter", rows[i].beyond_scatter);
        else
            ds_json_number(&j, "beyond_scatter", (double)NAN); /* null: no interval */
        ds_json_bool(&j, "expected_deviation", rows[i].expected);
        ds_json_string(&j, "reason", rows[i].reason);
        ds_json_end_object(&j);
    }
    ds_json_end_array(&j);
    int disagree = 0, unexpected = 0;
    for (int i = 0; i < n; i++) {
        disagree += !rows[i].agrees;
        unexpected += rows[i].agrees == rows[i].expected;
    }
    ds_json_integer(&j, "comparisons_disagreeing", disagree);
    ds_json_integer(&j, "comparisons_unexpected", unexpected);

    ds_json_begin_object(&j, "scenarios");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_json_begin_object(&j, ds_report_scenario_names[s]);
        ds_results_json_members(&j, &d->scen[s], &d->run[s].stats);
        ds_json_end_object(&j);
    }
    ds_json_end_object(&j);

    ds_json_begin_object(&j, "sweeps");
    ds_json_begin_array(&j, "rop_ft_per_hr");
    for (int p = 0; p < d->points; p++)
        ds_json_number(&j, NULL, d->sweep_rop[p] / DS_M_S_PER_FT_HR);
    ds_json_end_array(&j);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_json_begin_object(&j, ds_report_scenario_names[s]);
        sweep_members(&j, d->points, d->sweep[s]);
        ds_json_end_object(&j);
    }
    ds_json_end_object(&j);

    /* the start-up check of the 120 rev/min read-offs */
    const ds_report_settings *rs = &d->scen[DS_BM_50].report;
    ds_json_begin_object(&j, "startup_check");
    ds_json_number_digits(&j, "initial_bit_depth_m", rs->transient_check_offset, 15);
    ds_json_number_digits(&j, "duration_s", rs->transient_check_duration, 15);
    ds_json_number(&j, "average_from_s", 0.0);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        if (!d->transient[s]) continue;
        ds_json_begin_object(&j, ds_report_scenario_names[s]);
        ds_json_number(&j, "rop_at_target_ft_per_hr",
                       d->rop_at_target_transient[s] * DS_FT_HR_PER_M_S);
        ds_json_begin_array(&j, "rop_ft_per_hr");
        for (int p = 0; p < d->transient_points; p++)
            ds_json_number_digits(&j, NULL, d->transient_rop[p] * DS_FT_HR_PER_M_S, 15);
        ds_json_end_array(&j);
        sweep_members(&j, d->transient_points, d->transient[s]);
        ds_json_end_object(&j);
    }
    ds_json_end_object(&j);

    maps_members(&j, d);
    stability_members(&j, d);

    ds_json_begin_array(&j, "figures");
    for (int i = 0; i < d->n_figures; i++) {
        ds_json_begin_object(&j, NULL);
        ds_json_string(&j, "png", d->figures[i].stem);
        ds_json_string(&j, "title", d->figures[i].title);
        if (d->figures[i].beyond) {
            char words[4096];
            ds_report_findings(d, d->figures[i].stem, words, sizeof words);
            ds_json_string(&j, "findings", words);
        }
        ds_json_end_object(&j);
    }
    ds_json_end_array(&j);
    /* measurements: the only member that differs between identical runs;
     * kept last and on one line so comparisons can drop it */
    const char *const timing_names[9] = {"simulate", "sweep",  "maps",  "render", "frames",
                                         "figures",  "encode", "total", "cpu"};
    const double timing[9] = {d->timings.simulate, d->timings.sweep,  d->timings.maps,
                              d->timings.render,   d->timings.frames, d->timings.figures,
                              d->timings.encode,   d->timings.total,  d->timings.cpu};
    fputs(",\n  \"timings_s\": {", f.fp);
    for (int k = 0; k < 9; k++) {
        fprintf(f.fp, "%s\"%s\": ", k ? ", " : "", timing_names[k]);
        ds_json_write_fixed(f.fp, timing[k], 3);
    }
    fputc('}', f.fp);
    j.count[j.depth]++;
    ds_json_end_object(&j);
    return ds_afile_commit(&f, err);
}
