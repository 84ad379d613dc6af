/* ds_esdiagram: E-S diagram data and its panel. */
#include "ds_esdiagram.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ds_constants.h"

typedef struct es_run {
    char *label;
    double S[1], E[1];           /* state point (arrays: the figure plots them as series) */
    double S_ta[1], E_ta[1];     /* the same with the time-averaged depth of cut (NaN: none) */
    double pair_s[2], pair_e[2]; /* the line joining the two */
    double *ts, *te;             /* trajectory [Pa] */
    size_t n;
} es_run;

struct ds_es_diagram {
    ds_bit_params bit;
    es_run *runs;
    int n_runs, cap_runs;
    double line_s[2], line_e[2]; /* friction line ends, set by ds_es_plot */
    double cut_s[1], cut_e[1];
    int time_averaged; /* some run has its time-averaged point: the legend explains both */
    double none[1];    /* NaN: the legend-only series that say which marker is which */
};

int ds_es_create(const ds_bit_params *bit, ds_es_diagram **out, ds_error *err) {
    *out = calloc(1, sizeof **out);
    if (!*out) return ds_error_set(err, DS_ERR_NOMEM, "es: out of memory");
    (*out)->bit = *bit;
    return DS_OK;
}

void ds_es_free(ds_es_diagram *es) {
    if (!es) return;
    for (int i = 0; i < es->n_runs; i++) {
        free(es->runs[i].label);
        free(es->runs[i].ts);
        free(es->runs[i].te);
    }
    free(es->runs);
    free(es);
}

int ds_es_add_run(ds_es_diagram *es, const char *label, double S, double E,
                  const ds_sample *samples, size_t n, double t_from, double t_to,
                  double depth_per_rev, ds_error *err) {
    if (!(depth_per_rev > 0))
        return ds_error_set(err, DS_ERR_RANGE,
                            "es: depth of cut per revolution %g m is not positive", depth_per_rev);
    if (es->n_runs == es->cap_runs) {
        int nc = es->cap_runs ? 2 * es->cap_runs : 4;
        es_run *q = realloc(es->runs, (size_t)nc * sizeof *q);
        if (!q) return ds_error_set(err, DS_ERR_NOMEM, "es: out of memory");
        es->runs = q;
        es->cap_runs = nc;
    }
    es_run *r = &es->runs[es->n_runs];
    memset(r, 0, sizeof *r);
    r->S[0] = S;
    r->E[0] = E;
    r->S_ta[0] = r->E_ta[0] = (double)NAN;
    size_t len = strlen(label ? label : "") + 1;
    r->label = malloc(len);
    size_t m = 0;
    for (size_t i = 0; samples && i < n; i++)
        if (samples[i].t >= t_from && samples[i].t <= t_to) m++;
    if (m > 0) {
        r->ts = malloc(m * sizeof *r->ts);
        r->te = malloc(m * sizeof *r->te);
    }
    if (!r->label || (m > 0 && (!r->ts || !r->te))) {
        free(r->label);
        free(r->ts);
        free(r->te);
        return ds_error_set(err, DS_ERR_NOMEM, "es: out of memory for a trajectory");
    }
    memcpy(r->label, label ? label : "", len);
    double a = es->bit.radius, d = depth_per_rev;
    for (size_t i = 0; samples && i < n; i++) {
        if (!(samples[i].t >= t_from && samples[i].t <= t_to)) continue;
        r->ts[r->n] = samples[i].wob / (a * d);
        r->te[r->n] = 2.0 * samples[i].tob / (a * a * d);
        r->n++;
    }
    es->n_runs++;
    return DS_OK;
}

int ds_es_add_stats(ds_es_diagram *es, const char *label, const ds_sim_stats *stats,
                    const ds_drive_params *drive, double average_from, const ds_sample *samples,
                    size_t n, ds_error *err) {
    double d = drive->rotary_speed > 0 ? 2.0 * DS_PI * drive->rop / drive->rotary_speed : 0;
    return ds_es_add_run(es, label, stats->drilling_strength, stats->mse, samples, n, average_from,
                         stats->t_end, d, err);
}

void ds_es_add_time_averaged(ds_es_diagram *es, double S, double E) {
    if (es->n_runs == 0) return;
    es->runs[es->n_runs - 1].S_ta[0] = S;
    es->runs[es->n_runs - 1].E_ta[0] = E;
    es->time_averaged = 1;
}

int ds_es_plot(ds_es_diagram *es, ds_figure *f, int panel, ds_error *err) {
    ds_panel *p = ds_figure_panel(f, panel);
    if (!p) return ds_error_set(err, DS_ERR_RANGE, "es: no panel %d", panel);
    const ds_bit_params *b = &es->bit;
    double eps = b->specific_energy, beta = b->zeta * b->mu * b->xi, mx = b->mu * b->xi;
    es->cut_s[0] = b->zeta * eps;
    es->cut_e[0] = eps;
    /* axes from 0 to beyond every point, the cutting point and trajectories */
    double smax = es->cut_s[0], emax = eps;
    for (int i = 0; i < es->n_runs; i++) {
        const es_run *r = &es->runs[i];
        if (isfinite(r->S[0])) smax = fmax(smax, r->S[0]);
        if (isfinite(r->E[0])) emax = fmax(emax, r->E[0]);
        if (isfinite(r->S_ta[0])) smax = fmax(smax, r->S_ta[0]);
        if (isfinite(r->E_ta[0])) emax = fmax(emax, r->E_ta[0]);
        for (size_t k = 0; k < r->n; k++) {
            if (isfinite(r->ts[k])) smax = fmax(smax, r->ts[k]);
            if (isfinite(r->te[k])) emax = fmax(emax, r->te[k]);
        }
    }
    smax *= 1.12;
    emax = fmax(emax, (1 - beta) * eps + mx * smax) * 1.08;
    es->line_s[0] = es->cut_s[0];
    es->line_e[0] = eps;
    es->line_s[1] = smax;
    es->line_e[1] = (1 - beta) * eps + mx * smax;
    ds_panel_xrange(p, 0, smax * 1e-6);
    ds_panel_yrange(p, 0, emax * 1e-6);
    ds_panel_xlabel(p, "S [MPa]");
    ds_panel_ylabel(p, "E [MPa]");
    ds_panel_legend(p, DS_LEGEND_LOWER_RIGHT);
    ds_series_style fl = ds_series_style_default(6);
    fl.width = 1.75f;
    ds_panel_series(p, "friction line E = (1 - \\beta)\\epsilon + \\mu\\xi S",
                    ds_xy_strided(es->line_s, es->line_e, 2, sizeof(double), 1e-6, 1e-6), &fl);
    /* trajectories under the points, translucent: they show the cycle's spread */
    for (int i = 0; i < es->n_runs; i++) {
        const es_run *r = &es->runs[i];
        if (r->n == 0) continue;
        ds_series_style ts = ds_series_style_default(i);
        ts.width = 0.8f;
        ts.color.a = 0.3f;
        ds_panel_series(p, NULL, ds_xy_strided(r->ts, r->te, r->n, sizeof(double), 1e-6, 1e-6),
                        &ts);
    }
    ds_series_style cs = ds_series_style_default(6);
    cs.line = DS_PLOT_NO_LINE;
    cs.marker = DS_MARKER_DIAMOND;
    cs.marker_size = 11.0f;
    ds_panel_series(p, NULL, ds_xy_strided(es->cut_s, es->cut_e, 1, sizeof(double), 1e-6, 1e-6),
                    &cs);
    static const int markers[4] = {DS_MARKER_CIRCLE, DS_MARKER_SQUARE, DS_MARKER_TRIANGLE,
                                   DS_MARKER_DIAMOND};
    for (int i = 0; i < es->n_runs; i++) {
        es_run *r = &es->runs[i];
        ds_series_style ps = ds_series_style_default(i);
        ps.line = DS_PLOT_NO_LINE;
        ps.marker = markers[i % 4];
        ps.marker_size = 10.0f;
        char label[320];
        if (isfinite(r->E_ta[0]))
            snprintf(label, sizeof label, "%s: \\eta = %.3f, hollow %.3f", r->label,
                     r->E[0] > 0 ? eps / r->E[0] : (double)NAN, eps / r->E_ta[0]);
        else
            snprintf(label, sizeof label, "%s: \\eta = %.3f", r->label,
                     r->E[0] > 0 ? eps / r->E[0] : (double)NAN);
        ds_panel_series(p, label, ds_xy_strided(r->S, r->E, 1, sizeof(double), 1e-6, 1e-6), &ps);
        if (isfinite(r->E_ta[0])) {
            /* the time-averaged reading: the same marker, hollow, joined to
             * the kinematic one by a thin line */
            r->pair_s[0] = r->S[0];
            r->pair_s[1] = r->S_ta[0];
            r->pair_e[0] = r->E[0];
            r->pair_e[1] = r->E_ta[0];
            ds_series_style js = ds_series_style_default(i);
            js.width = 1.0f;
            ds_panel_series(
                p, NULL, ds_xy_strided(r->pair_s, r->pair_e, 2, sizeof(double), 1e-6, 1e-6), &js);
            ds_series_style hs = ps;
            hs.hollow = 1;
            ds_panel_series(p, NULL, ds_xy_strided(r->S_ta, r->E_ta, 1, sizeof(double), 1e-6, 1e-6),
                            &hs);
        }
        /* the label beside the point, pointing at it: alternately above-left
         * and below-right of the friction line, so neighbouring points (a
         * model pair at one speed) do not share a spot; kept inside */
        const int above = i % 2 == 0;
        double lx = r->S[0] + (above ? -0.16 : 0.10) * smax;
        double ly = r->E[0] + (above ? 0.11 : -0.11) * emax;
        if (ly > 0.93 * emax) { /* no room above: go left, at the point's height */
            ly = r->E[0];
            lx = r->S[0] - 0.28 * smax;
        }
        if (ly < 0.05 * emax) ly = r->E[0] + 0.11 * emax;
        if (lx < 0.08 * smax) lx = 0.08 * smax;
        if (lx > 0.85 * smax) lx = 0.85 * smax;
        ds_panel_annotate(p, r->label, r->S[0] * 1e-6, r->E[0] * 1e-6, lx * 1e-6, ly * 1e-6, 1);
    }
    if (es->time_averaged) {
        es->none[0] = (double)NAN;
        ds_series_style key = ds_series_style_default(6);
        key.line = DS_PLOT_NO_LINE;
        key.marker = DS_MARKER_CIRCLE;
        key.marker_size = 10.0f;
        ds_panel_series(p, "filled: d = 2\\pi V_0/\\Omega_0 (energy per rock volume)",
                        ds_xy_arrays(es->none, es->none, 1), &key);
        key.hollow = 1;
        ds_panel_series(p, "hollow: d = n\\langle d_n\\rangle (time average, as the paper)",
                        ds_xy_arrays(es->none, es->none, 1), &key);
    }
    /* below-right of the point, but clear of the S axis and its labels */
    const double cut_ly = fmax(eps - 0.12 * emax, 0.07 * emax);
    ds_panel_annotate(p, "cutting point (\\zeta\\epsilon, \\epsilon)", es->cut_s[0] * 1e-6,
                      eps * 1e-6, es->cut_s[0] * 1e-6 + 0.14 * smax * 1e-6, cut_ly * 1e-6, 1);
    return DS_OK;
}

void ds_es_each_point(const ds_es_diagram *es, ds_es_point_fn fn, void *user) {
    for (int k = 0; k < 2; k++) fn(es->line_s[k], es->line_e[k], "friction line", user);
    fn(es->cut_s[0], es->cut_e[0], "cutting point", user);
    char item[320];
    for (int i = 0; i < es->n_runs; i++) {
        const es_run *r = &es->runs[i];
        snprintf(item, sizeof item, "state point %s", r->label);
        fn(r->S[0], r->E[0], item, user);
        if (isfinite(r->E_ta[0])) {
            snprintf(item, sizeof item, "state point %s, time-averaged depth of cut", r->label);
            fn(r->S_ta[0], r->E_ta[0], item, user);
        }
        snprintf(item, sizeof item, "trajectory %s", r->label);
        for (size_t k = 0; k < r->n; k++) fn(r->ts[k], r->te[k], item, user);
    }
}
