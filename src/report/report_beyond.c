/* report_beyond: the words beside figs. 12-14 (read off their maps, never
 * written in advance) and the rightmost roots of the four scenarios. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "ds_map_output.h"
#include "report_impl.h"

void ds_report_stability(ds_report_data *d) {
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_error err;
        d->stab_rc[s] =
            ds_stability(&d->scen[s].phys, d->scen[s].run.model, NULL, &d->stab[s], &err);
    }
}

int ds_report_torsional_root(const ds_stab_result *r) {
    int best = -1;
    for (int k = 0; k < r->n_roots; k++)
        if (r->roots[k].mode == DS_STAB_TORSIONAL_STRING &&
            (best < 0 || r->roots[k].energy_share[DS_STAB_TORSIONAL_STRING] >
                             r->roots[best].energy_share[DS_STAB_TORSIONAL_STRING]))
            best = k;
    return best;
}

/* ---- sentences -------------------------------------------------------------------- */

typedef struct text {
    char *buf;
    size_t size, used;
} text;

static void say(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(text *t, const char *fmt, ...) {
    if (t->used >= t->size) return;
    va_list ap;
    va_start(ap, fmt);
    const int w = vsnprintf(t->buf + t->used, t->size - t->used, fmt, ap);
    va_end(ap);
    if (w > 0) t->used += (size_t)w;
    if (t->used >= t->size) t->used = t->size - 1;
}

/* What an axis is called in a sentence. */
static const char *axis_words(const ds_map_axis *a) {
    static const struct {
        const char *key, *words;
    } KNOWN[] = {{"drive.rotary_speed", "Omega_0"}, {"drive.rop", "V_0"},
                 {"tool.spring_stiffness", "K_b"},  {"tool.damping", "D_b"},
                 {"tool.lead_angle", "lead angle"}, {"tool.lead", "helix lead"},
                 {"target_wob", "target WOB"}};
    for (size_t i = 0; i < sizeof KNOWN / sizeof KNOWN[0]; i++)
        if (strcmp(KNOWN[i].key, a->key) == 0) return KNOWN[i].words;
    return a->key;
}

/* "Omega_0 = 40 rpm, V_0 = 20 ft/hr" for a cell given in display units. */
static void say_at(text *t, const ds_map_result *r, double x, double y) {
    const ds_map_spec *s = ds_map_spec_of(r);
    say(t, "%s = %.3g %s, %s = %.3g %s", axis_words(&s->x), x, s->x.unit, axis_words(&s->y), y,
        s->y.unit);
}

static const char *cells(int n) { return n == 1 ? "cell" : "cells"; }

/* A gain's panel: where it is above 1 and how far either way. */
static void say_gain(text *t, const ds_map_result *r, ds_map_metric m, const char *helps) {
    ds_map_summary g;
    ds_map_summarize(r, m, DS_MODEL_TOOL, 1.0, &g);
    if (!g.valued) {
        say(t, "No cell has a value. ");
        return;
    }
    if (g.above == g.valued)
        say(t, "The tool %s in all %d %s that have a value", helps, g.valued, cells(g.valued));
    else
        say(t, "The tool %s in %d of the %d %s that have a value", helps, g.above, g.valued,
            cells(g.valued));
    say(t, " (gain %.2f to %.2f; highest at ", g.min, g.max);
    say_at(t, r, g.max_x, g.max_y);
    say(t, ")");
    if (g.above < g.valued) {
        say(t, "; the lowest, %.3f, at ", g.min);
        say_at(t, r, g.min_x, g.min_y);
    }
    say(t, ". ");
    if (g.failed) say(t, "%d %s have no value. ", g.failed, cells(g.failed));
    if (g.not_settled)
        say(t, "%d of the values are not settled (their runs' halves disagree). ", g.not_settled);
}

static void fig12(const ds_report_data *d, text *t) {
    const ds_map_result *env = ds_report_map(d, "envelope"),
                        *wob = ds_report_map(d, "envelope_wob");
    if (!env || !wob) return;
    say_gain(t, env, DS_MAP_EFFICIENCY_GAIN, "raises the efficiency");
    const double threshold = 0.5;
    ds_map_summary sb, st;
    ds_map_summarize(env, DS_MAP_SEVERITY, DS_MODEL_BENCHMARK, threshold, &sb);
    ds_map_summarize(env, DS_MAP_SEVERITY, DS_MODEL_TOOL, threshold, &st);
    const char *unit = ds_map_spec_of(env)->x.unit;
    say(t,
        "Torsional stick/slip (severity above %.1f: the bit speed swings by more than "
        "Omega_0/2 either way) fills %d of %d cells without the tool",
        threshold, sb.above, sb.valued);
    if (sb.above)
        say(t, " (%s %.3g to %.3g %s)", axis_words(&ds_map_spec_of(env)->x), sb.above_x_lo,
            sb.above_x_hi, unit);
    say(t, " and %d with it", st.above);
    if (st.above) say(t, " (%.3g to %.3g %s)", st.above_x_lo, st.above_x_hi, unit);
    say(t, "%s; its severity peaks at %.2f without and %.2f with the tool. ",
        st.above > sb.above   ? ": the tool widens the region of stick/slip"
        : st.above < sb.above ? ": the tool narrows the region of stick/slip"
                              : "",
        sb.max, st.max);
    say_gain(t, wob, DS_MAP_ROP_GAIN, "drills faster at equal WOB");
    ds_map_summary rg;
    ds_map_summarize(wob, DS_MAP_ROP_GAIN, DS_MODEL_TOOL, 1.0, &rg);
    if (rg.failed)
        say(t,
            "Hatched cells: a V_0 sweep (%.3g to %.3g ft/hr) of one of the models never "
            "reaches that WOB, or failed.",
            ds_map_axis_display(&ds_map_spec_of(wob)->rop_sweep, ds_map_spec_of(wob)->rop_sweep.lo),
            ds_map_axis_display(&ds_map_spec_of(wob)->rop_sweep,
                                ds_map_spec_of(wob)->rop_sweep.hi));
}

/* One design map: the ROP and efficiency gains, and the paper's tool. */
static void design(text *t, const ds_map_result *r, const char *speed) {
    ds_map_summary rg, eg;
    ds_map_summarize(r, DS_MAP_ROP_GAIN, DS_MODEL_TOOL, 1.0, &rg);
    ds_map_summarize(r, DS_MAP_EFFICIENCY_GAIN, DS_MODEL_TOOL, 1.0, &eg);
    const ds_map_spec *s = ds_map_spec_of(r);
    say(t, "At %s: ", speed);
    if (!rg.valued) {
        say(t, "no cell has an ROP gain. ");
    } else {
        say(t,
            "the ROP gain at equal WOB runs from %.2f to %.2f (%d of %d cells above 1), "
            "highest at ",
            rg.min, rg.max, rg.above, rg.valued);
        say_at(t, r, rg.max_x, rg.max_y);
        say(t, "; ");
    }
    if (eg.valued) {
        say(t, "the efficiency gain runs from %.3f to %.3f, highest at ", eg.min, eg.max);
        say_at(t, r, eg.max_x, eg.max_y);
        say(t, ". ");
    }
    double mx, my;
    if (s->n_marks > 0 && ds_map_mark(r, 0, &mx, &my, NULL) == DS_OK && isfinite(mx) &&
        isfinite(my)) {
        ds_map_status a, b;
        const double vr = ds_map_value_near(r, DS_MAP_ROP_GAIN, DS_MODEL_TOOL, mx, my, &a);
        const double ve = ds_map_value_near(r, DS_MAP_EFFICIENCY_GAIN, DS_MODEL_TOOL, mx, my, &b);
        say(t, "The paper's tool (");
        say_at(t, r, ds_map_axis_display(&s->x, mx), ds_map_axis_display(&s->y, my));
        say(t, ") reads %.2f and %.3f in the nearest cell. ", vr, ve);
    }
    if (rg.not_settled || eg.not_settled)
        say(t, "%d ROP and %d efficiency values are not settled", rg.not_settled, eg.not_settled);
    ds_map_summary bm;
    ds_map_summarize(r, DS_MAP_ROP_AT_WOB, DS_MODEL_BENCHMARK, 0.0, &bm);
    if (rg.not_settled && rg.not_settled == rg.valued && bm.not_settled == bm.valued)
        say(t, ": the benchmark's read-off, one run for the whole chart since the benchmark "
               "has no tool, is itself not settled (the WOB of a bracketing V_0 point still "
               "drifts within its window)");
    if (rg.not_settled || eg.not_settled) say(t, ". ");
}

static void fig13(const ds_report_data *d, text *t) {
    const ds_map_result *a = ds_report_map(d, "design_50"), *b = ds_report_map(d, "design_120");
    if (!a || !b) return;
    design(t, a, "50 rev/min");
    design(t, b, "120 rev/min");
}

/* The x beyond which every cell's growth stays below level (NaN: nowhere). */
static double calm_from(const ds_map_result *r, ds_model_kind model, double level) {
    const ds_map_spec *s = ds_map_spec_of(r);
    double from = (double)NAN;
    for (int i = s->x.n - 1; i >= 0; i--) {
        int calm = 1;
        for (int j = 0; j < s->y.n && calm; j++) {
            double ci;
            ds_map_status st;
            const double g = ds_map_value(r, DS_MAP_GROWTH, model, i, j, &ci, &st, NULL);
            calm = isfinite(g) && g < level;
        }
        if (!calm) break;
        from = ds_map_axis_display(&s->x, ds_map_x(r, i));
    }
    return from;
}

static void fig14(const ds_report_data *d, text *t) {
    const ds_map_result *r = ds_report_map(d, "stability");
    if (!r) return;
    ds_map_summary gb, gt;
    ds_map_summarize(r, DS_MAP_GROWTH, DS_MODEL_BENCHMARK, 0.0, &gb);
    ds_map_summarize(r, DS_MAP_GROWTH, DS_MODEL_TOOL, 0.0, &gt);
    say(t,
        "Nominal drilling is linearly unstable in %d of %d cells without the tool and in %d "
        "of %d with it. ",
        gb.above, gb.valued, gt.above, gt.valued);
    if (gb.valued) {
        say(t, "Without the tool the growth rate runs from %.3g/s (", gb.max);
        say_at(t, r, gb.max_x, gb.max_y);
        say(t, ") down to %.3g/s (", gb.min);
        say_at(t, r, gb.min_x, gb.min_y);
        say(t, ")");
        const double level = 0.01, from = calm_from(r, DS_MODEL_BENCHMARK, level);
        if (isfinite(from))
            say(t,
                "; from %.3g %s on it stays below %.2g/s, a mode that takes %.0f s or more "
                "to grow e-fold, which is why the 120 rev/min runs need a far-off start",
                from, ds_map_spec_of(r)->x.unit, level, 1.0 / level);
        say(t, ". ");
    }
    if (gt.valued) {
        say(t, "With the tool the rightmost root grows at %.3g/s to %.3g/s", gt.min, gt.max);
        if (d->stab_rc[DS_AST_50] == DS_OK && d->stab[DS_AST_50].n_roots > 0)
            say(t, " (at the paper's points: the %s, table below)",
                ds_stab_mode_name(d->stab[DS_AST_50].roots[0].mode));
        say(t, ". ");
    }
}

void ds_report_findings(const ds_report_data *d, const char *stem, char *buf, size_t size) {
    text t = {buf, size, 0};
    buf[0] = '\0';
    if (strcmp(stem, "fig12") == 0) fig12(d, &t);
    if (strcmp(stem, "fig13") == 0) fig13(d, &t);
    if (strcmp(stem, "fig14") == 0) fig14(d, &t);
    while (t.used > 0 && buf[t.used - 1] == ' ') buf[--t.used] = '\0';
}

void ds_report_stability_findings(const ds_report_data *d, char *buf, size_t size) {
    text tt = {buf, size, 0}, *t = &tt;
    buf[0] = '\0';
    double g[DS_REPORT_SCENARIOS], period = (double)NAN;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const int k = d->stab_rc[s] == DS_OK ? ds_report_torsional_root(&d->stab[s]) : -1;
        if (k < 0) return; /* nothing certain to say */
        g[s] = d->stab[s].roots[k].growth_per_s;
        if (s == DS_BM_50) period = d->stab[s].roots[k].period_s;
    }
    say(t, "The torsional string's own mode (period %.3g s, that of the stick/slip cycle) ",
        period);
    static const struct {
        int bm, ast;
        const char *speed;
    } AT[2] = {{DS_BM_50, DS_AST_50, "50"}, {DS_BM_120, DS_AST_120, "120"}};
    for (int k = 0; k < 2; k++) {
        const double b = g[AT[k].bm], a = g[AT[k].ast];
        say(t, "%s at %s rev/min %s at %.2g/s without the tool and %s at %.2g/s with it",
            k ? "; and" : "", AT[k].speed, b > 0 ? "grows" : "decays", fabs(b),
            a > 0 ? "grows" : "decays", fabs(a));
    }
    say(t, ". ");
    const int slower = g[DS_AST_50] < g[DS_BM_50] && g[DS_AST_120] < g[DS_BM_120];
    if (slower)
        say(t, "Linearly, the tool slows the growth of torsional stick/slip at both speeds%s. ",
            g[DS_AST_120] < 0 ? " and stops it at 120 rev/min" : "");
    if (d->stab_rc[DS_AST_50] == DS_OK && d->stab[DS_AST_50].n_roots > 0)
        say(t,
            "What grows fastest with the tool is the %s (%.3g/s at 50 rev/min), an axial "
            "motion of the bit (ax/rot column); ",
            ds_stab_mode_name(d->stab[DS_AST_50].roots[0].mode),
            d->stab[DS_AST_50].roots[0].growth_per_s);
    const ds_map_result *env = ds_report_map(d, "envelope");
    if (env) {
        ds_map_summary sb, st;
        ds_map_summarize(env, DS_MAP_SEVERITY, DS_MODEL_BENCHMARK, 0.5, &sb);
        ds_map_summarize(env, DS_MAP_SEVERITY, DS_MODEL_TOOL, 0.5, &st);
        if (slower && st.above > sb.above)
            say(t,
                "yet in the simulations the tool's runs stick and slip torsionally over more "
                "of the envelope (Fig. 12 b, c: %d against %d cells): the limit cycles are "
                "decided by the nonlinear coupling through the bit's axial stick, not by "
                "the linear growth of the torsional mode.",
                st.above, sb.above);
        else
            say(t,
                "the simulations (Fig. 12 b, c) show torsional stick/slip in %d cells "
                "with the tool and %d without.",
                st.above, sb.above);
    }
    while (t->used > 0 && buf[t->used - 1] == ' ') buf[--t->used] = '\0';
}

const char *ds_report_how_to_read(const char *stem) {
    if (strcmp(stem, "fig12") == 0)
        return "Each cell is one operating point, run with and without the tool as simulate "
               "runs it. (a) and (d) are ratios, tool over benchmark: red where the tool "
               "helps, blue where it hurts, the bold contour at 1 where it stops helping; "
               "(b) and (c) share one colour scale, so their colours compare. (d) holds WOB, "
               "not V_0, fixed: the V_0 each model drills at that WOB is read off a V_0 sweep, "
               "as Fig. 7 reads its 75 kN. Diamonds are the paper's operating points.";
    if (strcmp(stem, "fig13") == 0)
        return "The tool's two design parameters, the spring stiffness K_b (log axis) and the "
               "helix lead angle, at the paper's operating point of each row; every cell is "
               "a different tool against the same benchmark (run once). Red: the tool gains, "
               "bold contour: gain = 1. The diamond is the paper's tool.";
    if (strcmp(stem, "fig14") == 0)
        return "The growth rate of the rightmost root of the linearised model about nominal "
               "drilling (steady cutting at V_0 and Omega_0): positive, and nominal drilling "
               "is unstable, the run leaves it e-fold every 1/growth seconds. No simulation: "
               "a cell is a root solve. Both panels share one colour scale (logarithmic when "
               "every cell grows).";
    return "";
}

const char *ds_report_figure_maps(const char *stem) {
    if (strcmp(stem, "fig12") == 0) return "envelope envelope_wob";
    if (strcmp(stem, "fig13") == 0) return "design_50 design_120";
    if (strcmp(stem, "fig14") == 0) return "stability";
    return "";
}
