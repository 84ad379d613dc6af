/* ds_figures: the time-series figure and E-S diagram of one run. */
#include "ds_figures.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_batch.h"
#include "ds_csv.h"
#include "ds_esdiagram.h"
#include "ds_file.h"
#include "ds_png.h"
#include "ds_constants.h"

static int at_rest(ds_regime r) {
    return r == DS_REGIME_AXIAL_STICK || r == DS_REGIME_TORSIONAL_STICK;
}

/* Shades the bit's axial-rest intervals, from the located switches (exact
 * times, not the sample grid). */
static void shade_stick(ds_panel *p, const ds_record *rec, const char *label) {
    if (rec->n_samples == 0) return;
    const ds_rgba col = ds_rgb_hex(0x9aa5b1, 0.22f);
    double t0 = rec->samples[0].t, t_end = rec->samples[rec->n_samples - 1].t;
    int rest = at_rest(rec->samples[0].regime);
    double start = t0;
    for (size_t i = 0; i < rec->n_events; i++) {
        const ds_event *e = &rec->events[i];
        int now = at_rest(e->to);
        if (now == rest) continue;
        if (rest) ds_panel_shade(p, start, e->t, col, label);
        start = e->t;
        rest = now;
    }
    if (rest) ds_panel_shade(p, start, t_end, col, label);
}

static void drive_text(const ds_scenario *sc, char *buf, size_t n) {
    snprintf(buf, n, "\\Omega_0 = %.0f rev/min, V_0 = %.0f ft/hr",
             sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S, sc->phys.drive.rop / DS_M_S_PER_FT_HR);
}

int ds_figures_timeseries(const ds_record *rec, const ds_scenario *sc, int width, int height,
                          ds_figure **out, ds_error *err) {
    int tool = sc->run.model == DS_MODEL_TOOL;
    int rows = tool ? 5 : 4;
    int rc = ds_figure_create(width, height, rows, 1, out, err);
    if (rc != DS_OK) return rc;
    ds_figure *f = *out;
    char buf[640], drive[128];
    drive_text(sc, drive, sizeof drive);
    if (sc->description[0])
        snprintf(buf, sizeof buf, "%s", sc->description);
    else
        snprintf(buf, sizeof buf, "%s: %s", tool ? "Antistall-tool model" : "Benchmark model",
                 drive);
    ds_figure_title(f, buf);
    const ds_sample *s = rec->samples;
    size_t n = rec->n_samples, st = sizeof(ds_sample);
    static const char *titles[5] = {"bit axial velocity", "weight on bit", "torque on bit",
                                    "bit rotary speed", "tool contraction"};
    static const char *ylabels[5] = {"dU_b/dt [mm/s]", "W [kN]", "T [kN m]", "\\Omega_b [rev/min]",
                                     "U - U_b [mm]"};
    for (int k = 0; k < rows; k++) {
        ds_panel *p = ds_figure_panel(f, k);
        ds_panel_title(p, titles[k]);
        ds_panel_ylabel(p, ylabels[k]);
        ds_panel_xtick_labels(p, k == rows - 1);
        if (k == rows - 1) ds_panel_xlabel(p, "t [s]");
        ds_panel_legend(p, DS_LEGEND_ABOVE);
        if (n > 0) ds_panel_xrange(p, s[0].t, s[n - 1].t);
        shade_stick(p, rec, k == 0 ? "bit axially at rest" : NULL);
    }
    ds_series_style one = ds_series_style_default(0);
    ds_panel_series(ds_figure_panel(f, 0), NULL,
                    ds_xy_strided(&s[0].t, &s[0].bit_velocity, n, st, 1, 1e3), &one);
    ds_panel *w = ds_figure_panel(f, 1);
    ds_series_style wc = ds_series_style_default(1), wf = ds_series_style_default(2);
    wc.width = wf.width = 1.25f;
    ds_panel_series(w, "W", ds_xy_strided(&s[0].t, &s[0].wob, n, st, 1, 1e-3), &one);
    ds_panel_series(w, "W_c", ds_xy_strided(&s[0].t, &s[0].wc, n, st, 1, 1e-3), &wc);
    ds_panel_series(w, "W_f", ds_xy_strided(&s[0].t, &s[0].wf, n, st, 1, 1e-3), &wf);
    ds_panel_hline(w, rec->groups.wf_max * 1e-3, "W_{f,max}", NULL);
    ds_panel_series(ds_figure_panel(f, 2), NULL, ds_xy_strided(&s[0].t, &s[0].tob, n, st, 1, 1e-3),
                    &one);
    ds_panel *o = ds_figure_panel(f, 3);
    ds_panel_series(o, "\\Omega_b",
                    ds_xy_strided(&s[0].t, &s[0].bit_speed, n, st, 1, DS_RPM_PER_RAD_S), &one);
    snprintf(buf, sizeof buf, "\\Omega_0 = %.0f rev/min",
             sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
    ds_panel_hline(o, sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S, buf, NULL);
    if (tool)
        ds_panel_series(ds_figure_panel(f, 4), NULL,
                        ds_xy_strided(&s[0].t, &s[0].tool_contraction, n, st, 1, 1e3), &one);
    if (rec->status != DS_OK)
        snprintf(buf, sizeof buf, "Run stopped early: %s", rec->stats.message);
    else
        snprintf(buf, sizeof buf,
                 "Every sample (%.0f Hz) is drawn, as min/max per pixel column.  Shaded: the bit "
                 "is axially at rest (axial or torsional stick).",
                 sc->run.sample_rate);
    ds_figure_note(f, buf);
    return DS_OK;
}

int ds_figures_timeseries_csv(const ds_record *rec, const ds_scenario *sc, const char *path,
                              ds_error *err) {
    int tool = sc->run.model == DS_MODEL_TOOL;
    const char *h[13] = {"t [s]",    "dU_b/dt [mm/s]",    "W [kN]",
                         "W_c [kN]", "W_f [kN]",          "W_f_max [kN]",
                         "T [kN m]", "Omega_b [rev/min]", "Omega_0 [rev/min]"};
    int nc = 9;
    if (tool) h[nc++] = "U - U_b [mm]";
    h[nc++] = "axial stick";
    h[nc++] = "regime";
    ds_csv csv;
    int rc = ds_csv_open(&csv, path, h, nc, err);
    if (rc != DS_OK) return rc;
    double v[12];
    for (size_t i = 0; i < rec->n_samples; i++) {
        const ds_sample *s = &rec->samples[i];
        int k = 0;
        v[k++] = s->t;
        v[k++] = s->bit_velocity * 1e3;
        v[k++] = s->wob * 1e-3;
        v[k++] = s->wc * 1e-3;
        v[k++] = s->wf * 1e-3;
        v[k++] = rec->groups.wf_max * 1e-3;
        v[k++] = s->tob * 1e-3;
        v[k++] = s->bit_speed * DS_RPM_PER_RAD_S;
        v[k++] = sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S;
        if (tool) v[k++] = s->tool_contraction * 1e3;
        v[k++] = at_rest(s->regime);
        ds_csv_row(&csv, v, ds_regime_name(s->regime));
    }
    return ds_csv_close(&csv, err);
}

int ds_figures_write_png(ds_plot_renderer *r, ds_figure *f, const char *path,
                         const ds_png_options *opts, ds_error *err) {
    const unsigned char *rgb = NULL;
    int rc = ds_plot_renderer_render(r, f, &rgb, err);
    int w, h;
    ds_figure_size(f, &w, &h);
    if (rc == DS_OK) rc = ds_png_write_rgb(path, rgb, w, h, 0, opts, err);
    return rc;
}

static void es_csv_row(double S, double E, const char *item, void *csv) {
    const double v[2] = {S * 1e-6, E * 1e-6};
    ds_csv_row(csv, v, item);
}

int ds_figures_write_es_csv(const ds_es_diagram *es, const char *path, ds_error *err) {
    static const char *const header[3] = {"S [MPa]", "E [MPa]", "item"};
    ds_csv csv;
    int rc = ds_csv_open(&csv, path, header, 3, err);
    if (rc != DS_OK) return rc;
    ds_es_each_point(es, es_csv_row, &csv);
    return ds_csv_close(&csv, err);
}

static int write_es(ds_plot_renderer *r, const ds_record *rec, const ds_scenario *sc,
                    const char *png, const char *csv, int w, int h, ds_error *err) {
    ds_es_diagram *es = NULL;
    ds_figure *f = NULL;
    int rc = ds_es_create(&sc->phys.bit, &es, err);
    char label[96], buf[512], drive[128];
    snprintf(label, sizeof label, "%s %.0f rev/min", sc->run.model == DS_MODEL_TOOL ? "AST" : "BM",
             sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
    if (rc == DS_OK)
        rc = ds_es_add_stats(es, label, &rec->stats, &sc->phys.drive, sc->run.average_from,
                             rec->samples, rec->n_samples, err);
    if (rc == DS_OK) rc = ds_figure_create(w, h, 1, 1, &f, err);
    if (rc == DS_OK) {
        drive_text(sc, drive, sizeof drive);
        snprintf(buf, sizeof buf, "E-S diagram: %s", sc->description[0] ? sc->description : drive);
        ds_figure_title(f, buf);
        ds_panel_letter(ds_figure_panel(f, 0), NULL);
        double d = 2 * DS_PI * sc->phys.drive.rop / sc->phys.drive.rotary_speed;
        snprintf(buf, sizeof buf,
                 "State point: averages over t = %.0f-%.0f s.  Trajectory (faint): instantaneous "
                 "W/(a d), 2T/(a^2 d) over that window, d = 2\\pi V_0/\\Omega_0 = %.3f mm.",
                 sc->run.average_from, rec->stats.t_end, d * 1e3);
        ds_figure_note(f, buf);
        rc = ds_es_plot(es, f, 0, err);
    }
    ds_png_options o = ds_png_options_default();
    o.title = "E-S diagram";
    if (rc == DS_OK) rc = ds_figures_write_png(r, f, png, &o, err);
    if (rc == DS_OK) rc = ds_figures_write_es_csv(es, csv, err);
    ds_figure_free(f);
    ds_es_free(es);
    return rc;
}

int ds_figures_write_run(ds_plot_renderer *r, const ds_record *rec, const ds_scenario *sc,
                         const char *dir, int width, int height, int es_width, int es_height,
                         ds_error *err) {
    int rc = ds_mkdir_p(dir, err);
    ds_plot_renderer *own = NULL;
    if (rc == DS_OK && !r) {
        rc = ds_plot_renderer_create(width, height, ds_batch_default_threads(), &own, err);
        r = own;
    }
    const char *name = sc->name[0] ? sc->name : "run";
    size_t len = strlen(dir) + strlen(name) + 32;
    char *path = malloc(len);
    if (rc == DS_OK && !path) rc = ds_error_set(err, DS_ERR_NOMEM, "figures: out of memory");
    ds_figure *f = NULL;
    if (rc == DS_OK) rc = ds_figures_timeseries(rec, sc, width, height, &f, err);
    ds_png_options o = ds_png_options_default();
    o.title = "time series";
    if (rc == DS_OK) {
        snprintf(path, len, "%s/%s_timeseries.png", dir, name);
        rc = ds_figures_write_png(r, f, path, &o, err);
    }
    if (rc == DS_OK) {
        snprintf(path, len, "%s/%s_timeseries.csv", dir, name);
        rc = ds_figures_timeseries_csv(rec, sc, path, err);
    }
    ds_figure_free(f);
    if (rc == DS_OK) {
        char *csv = malloc(len);
        if (!csv) rc = ds_error_set(err, DS_ERR_NOMEM, "figures: out of memory");
        if (rc == DS_OK) {
            snprintf(path, len, "%s/%s_es.png", dir, name);
            snprintf(csv, len, "%s/%s_es.csv", dir, name);
            rc = write_es(r, rec, sc, path, csv, es_width, es_height, err);
        }
        free(csv);
    }
    free(path);
    ds_plot_renderer_free(own);
    return rc;
}
