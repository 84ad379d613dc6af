/* report_figures: the paper's figures (Figs. 5-11) and Table 2, each a PNG
 * with a CSV of the data it plots, plus gallery thumbnails. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_canvas.h"
#include "ds_clock.h"
#include "ds_csv.h"
#include "ds_esdiagram.h"
#include "ds_figures.h"
#include "ds_file.h"
#include "ds_map_output.h"
#include "ds_plot.h"
#include "ds_png.h"
#include "report_impl.h"
#include "ds_constants.h"

/* gallery thumbnails */
enum { THUMB_WIDTH = 360, POSTER_WIDTH = DS_REPORT_POSTER_WIDTH };

typedef struct out {
    ds_report_data *d;
    const char *dir;
    ds_plot_renderer *renderer;
} out;

static void add_figure(ds_report_data *d, const char *stem, const char *title,
                       const char *caption) {
    if (d->n_figures >= DS_REPORT_MAX_FIGURES) return;
    ds_report_figure *f = &d->figures[d->n_figures++];
    snprintf(f->stem, sizeof f->stem, "%s", stem);
    snprintf(f->title, sizeof f->title, "%s", title);
    snprintf(f->caption, sizeof f->caption, "%s", caption);
}

/* A figure beyond the paper: its own section of the gallery. */
static void add_beyond_figure(ds_report_data *d, const char *stem, const char *title,
                              const char *caption) {
    add_figure(d, stem, title, caption);
    if (d->n_figures > 0 && strcmp(d->figures[d->n_figures - 1].stem, stem) == 0)
        d->figures[d->n_figures - 1].beyond = 1;
}

/* A box-filtered copy `width` wide (at most the image's), DIR/thumbs/STEM.png. */
static int write_thumbnail(const char *dir, const char *stem, const unsigned char *rgb, int w,
                           int h, int width, ds_error *err) {
    const int tw = width < w ? width : w;
    const int th = (int)((long)h * tw / w);
    unsigned char *t = malloc((size_t)tw * (size_t)th * 3);
    if (!t) return ds_error_set(err, DS_ERR_NOMEM, "thumbnail: out of memory");
    for (int y = 0; y < th; y++)
        for (int x = 0; x < tw; x++) {
            int x0 = x * w / tw, x1 = (x + 1) * w / tw, y0 = y * h / th, y1 = (y + 1) * h / th;
            unsigned sum[3] = {0, 0, 0}, n = 0;
            for (int yy = y0; yy < y1; yy++)
                for (int xx = x0; xx < x1; xx++, n++)
                    for (int c = 0; c < 3; c++)
                        sum[c] += rgb[((size_t)yy * (size_t)w + (size_t)xx) * 3 + (size_t)c];
            for (int c = 0; c < 3; c++)
                t[((size_t)y * (size_t)tw + (size_t)x) * 3 + (size_t)c] =
                    (unsigned char)(n ? sum[c] / n : 255);
        }
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/thumbs", dir);
    int rc = ds_mkdir_p(path, err);
    ds_path_printf(path, sizeof path, NULL, "%s/thumbs/%s.png", dir, stem);
    if (rc == DS_OK) rc = ds_png_write_rgb(path, t, tw, th, 0, NULL, err);
    free(t);
    return rc;
}

/* Renders a figure of w x h pixels, writes stem.png and its thumbnail. */
static int emit(out *o, ds_figure *fig, int w, int h, const char *stem, const char *title,
                ds_error *err) {
    double t0 = ds_clock_seconds();
    const unsigned char *rgb = NULL;
    int rc = ds_plot_renderer_render(o->renderer, fig, &rgb, err);
    double t1 = ds_clock_seconds();
    o->d->timings.figures += t1 - t0;
    if (rc != DS_OK) return rc;
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/%s.png", o->dir, stem);
    ds_png_options po = ds_png_options_default();
    po.title = title;
    po.config_name = o->d->config_name;
    rc = ds_png_write_rgb(path, rgb, w, h, 0, &po, err);
    if (rc == DS_OK) rc = write_thumbnail(o->dir, stem, rgb, w, h, THUMB_WIDTH, err);
    o->d->timings.encode += ds_clock_seconds() - t1;
    return rc;
}

/* "v \pm ci" with as many decimals as the interval needs to show a digit
 * (at least `least`, at most 5). */
static void with_interval(char *buf, size_t size, double v, double ci, int least) {
    int decimals = least;
    while (decimals < 5 && isfinite(ci) && ci > 0 && ci < 0.5 * pow(10.0, -decimals)) decimals++;
    if (isfinite(ci))
        snprintf(buf, size, "%.*f \\pm %.*f", decimals, v, decimals, ci);
    else
        snprintf(buf, size, "%.*f", decimals, v);
}

/* ---- time series ------------------------------------------------------------ */

static ds_xy field(const ds_record *r, const double *first_field, size_t from, double y_scale) {
    const ds_sample *s = r->samples + from;
    size_t n = r->n_samples - from;
    const double *y =
        (const double *)((const char *)s + ((const char *)first_field - (const char *)r->samples));
    return ds_xy_strided(&s->t, y, n, sizeof(ds_sample), 1.0, y_scale);
}

/* First sample at or after t. */
static size_t index_at(const ds_record *r, double t) {
    size_t i = 0;
    while (i < r->n_samples && r->samples[i].t < t) i++;
    return i;
}

/* Shades every stretch where the bit is axially at rest. */
static void shade_stick(ds_panel *p, const ds_record *r, size_t from) {
    const ds_rgba shade = ds_rgb_hex(0x999999, 0.18f);
    size_t i = from;
    while (i < r->n_samples) {
        while (i < r->n_samples && r->samples[i].regime != DS_REGIME_AXIAL_STICK &&
               r->samples[i].regime != DS_REGIME_TORSIONAL_STICK)
            i++;
        if (i >= r->n_samples) break;
        size_t j = i;
        while (j + 1 < r->n_samples && (r->samples[j + 1].regime == DS_REGIME_AXIAL_STICK ||
                                        r->samples[j + 1].regime == DS_REGIME_TORSIONAL_STICK))
            j++;
        ds_panel_shade(p, r->samples[i].t, r->samples[j].t, shade, "bit axially at rest");
        i = j + 1;
    }
}

/* CSV columns for stacked (t, values...) blocks of several runs; rows
 * padded with empty fields where a run has fewer samples. */
typedef struct column {
    const ds_record *rec;
    size_t from;
    const double *first; /* field of samples[0] */
    double scale;
} column;

static int write_columns(const char *path, const char *const *header, const column *cols, int n,
                         ds_error *err) {
    ds_csv csv;
    int rc = ds_csv_open(&csv, path, header, n, err);
    if (rc != DS_OK) return rc;
    size_t rows = 0;
    for (int c = 0; c < n; c++)
        if (cols[c].rec->n_samples - cols[c].from > rows)
            rows = cols[c].rec->n_samples - cols[c].from;
    double v[16];
    for (size_t i = 0; i < rows; i++) {
        for (int c = 0; c < n; c++) {
            const ds_record *r = cols[c].rec;
            size_t k = cols[c].from + i;
            if (k < r->n_samples) {
                const double *y =
                    (const double *)((const char *)(r->samples + k) +
                                     ((const char *)cols[c].first - (const char *)r->samples));
                v[c] = *y * cols[c].scale;
            } else {
                v[c] = (double)NAN;
            }
        }
        ds_csv_row(&csv, v, NULL);
    }
    return ds_csv_close(&csv, err);
}

static const char *model_label(const ds_scenario *s) {
    return s->run.model == DS_MODEL_TOOL ? "with tool (AST)" : "benchmark (BM)";
}

/* Figs. 5 and 6: bit axial velocity and WOB, benchmark then tool. */
static int fig_velocity_wob(out *o, int bm, int ast, const char *stem, const char *figno,
                            double window, ds_error *err) {
    ds_report_data *d = o->d;
    ds_figure *fig;
    int rc = ds_figure_create(1280, 960, 4, 1, &fig, err);
    if (rc != DS_OK) return rc;
    const ds_scenario *sb = &d->scen[bm];
    const double rpm = sb->phys.drive.rotary_speed * DS_RPM_PER_RAD_S;
    char buf[256];
    snprintf(buf, sizeof buf, "%s  \\Omega_0 = %.0f rev/min, V_0 = %.0f ft/hr", figno, rpm,
             sb->phys.drive.rop / DS_M_S_PER_FT_HR);
    ds_figure_title(fig, buf);
    const int scen[2] = {bm, ast};
    size_t from[2];
    for (int k = 0; k < 2; k++) {
        const ds_record *r = &d->rec[scen[k]];
        const ds_scenario *s = &d->scen[scen[k]];
        double t_end = r->n_samples ? r->samples[r->n_samples - 1].t : 0.0;
        from[k] = window > 0 ? index_at(r, t_end - window) : 0;
        ds_panel *pv = ds_figure_panel(fig, 2 * k), *pw = ds_figure_panel(fig, 2 * k + 1);
        snprintf(buf, sizeof buf, "axial bit velocity, %s", model_label(s));
        ds_panel_title(pv, buf);
        ds_panel_ylabel(pv, s->run.model == DS_MODEL_TOOL ? "dU_b/dt [mm/s]" : "dU/dt [mm/s]");
        ds_series_style st = ds_series_style_default(k == 0 ? 0 : 1);
        ds_panel_series(pv, NULL, field(r, &r->samples[0].bit_velocity, from[k], 1e3), &st);
        snprintf(buf, sizeof buf, "weight on bit, %s", model_label(s));
        ds_panel_title(pw, buf);
        ds_panel_ylabel(pw, "W = W_c + W_f [kN]");
        ds_panel_series(pw, NULL, field(r, &r->samples[0].wob, from[k], 1e-3), &st);
        ds_panel_legend(pv, DS_LEGEND_NONE);
        ds_panel_legend(pw, DS_LEGEND_NONE);
        ds_panel_xlabel(pw, "t [s]");
        ds_panel_xlabel(pv, "t [s]");
        if (r->status != DS_OK) {
            ds_panel_annotate(pw, "run stopped outside the model", t_end, 0.0, t_end, 0.0, 0);
        }
    }
    snprintf(buf, sizeof buf, "%s", figno);
    rc = emit(o, fig, 1280, 960, stem, buf, err);
    ds_figure_free(fig);
    if (rc != DS_OK) return rc;
    const char *header[] = {"t_bm [s]",  "dU/dt_bm [mm/s]",    "W_bm [kN]",
                            "t_ast [s]", "dU_b/dt_ast [mm/s]", "W_ast [kN]"};
    const ds_record *rb = &d->rec[bm], *ra = &d->rec[ast];
    column cols[6] = {{rb, from[0], &rb->samples[0].t, 1.0},
                      {rb, from[0], &rb->samples[0].bit_velocity, 1e3},
                      {rb, from[0], &rb->samples[0].wob, 1e-3},
                      {ra, from[1], &ra->samples[0].t, 1.0},
                      {ra, from[1], &ra->samples[0].bit_velocity, 1e3},
                      {ra, from[1], &ra->samples[0].wob, 1e-3}};
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/%s.csv", o->dir, stem);
    return write_columns(path, header, cols, 6, err);
}

/* Figs. 9 and 10: W_f or W_c over the last seconds at 120 rev/min. */
static int fig_force_window(out *o, int which_wf, const char *stem, const char *figno,
                            double window, ds_error *err) {
    ds_report_data *d = o->d;
    ds_figure *fig;
    int rc = ds_figure_create(1280, 720, 2, 1, &fig, err);
    if (rc != DS_OK) return rc;
    char buf[256];
    const int scen[2] = {DS_BM_120, DS_AST_120};
    size_t from[2];
    const double wf_max = d->rec[DS_BM_120].groups.wf_max;
    snprintf(buf, sizeof buf, "%s  %s, \\Omega_0 = 120 rev/min, V_0 = %.0f ft/hr, last %.0f s",
             figno, which_wf ? "wearflat force W_f" : "cutting force W_c",
             d->scen[DS_BM_120].phys.drive.rop / DS_M_S_PER_FT_HR, window);
    ds_figure_title(fig, buf);
    for (int k = 0; k < 2; k++) {
        const ds_record *r = &d->rec[scen[k]];
        double t_end = r->n_samples ? r->samples[r->n_samples - 1].t : 0.0;
        from[k] = index_at(r, t_end - window);
        ds_panel *p = ds_figure_panel(fig, k);
        ds_panel_title(p, model_label(&d->scen[scen[k]]));
        ds_panel_ylabel(p, which_wf ? "W_f [kN]" : "W_c [kN]");
        ds_panel_xlabel(p, "t [s]");
        shade_stick(p, r, from[k]);
        ds_series_style st = ds_series_style_default(k == 0 ? 0 : 1);
        st.width = 1.8f;
        ds_panel_series(p, which_wf ? "W_f" : "W_c",
                        field(r, which_wf ? &r->samples[0].wf : &r->samples[0].wc, from[k], 1e-3),
                        &st);
        if (which_wf) {
            ds_series_style ref = ds_series_style_default(6);
            ref.line = DS_PLOT_DASHED;
            ref.width = 1.2f;
            ds_panel_hline(p, wf_max / 1e3, "W_{f,max} = n a l_n \\sigma", &ref);
        }
        ds_panel_legend(p, DS_LEGEND_ABOVE);
    }
    rc = emit(o, fig, 1280, 720, stem, figno, err);
    ds_figure_free(fig);
    if (rc != DS_OK) return rc;
    const ds_record *rb = &d->rec[DS_BM_120], *ra = &d->rec[DS_AST_120];
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/%s.csv", o->dir, stem);
    ds_csv csv;
    /* bit_at_rest: the shading (1 in axial or torsional stick) */
    const char *header[] = {
        "t_bm [s]",    which_wf ? "W_f_bm [kN]" : "W_c_bm [kN]",   "bit_at_rest_bm",
        "t_ast [s]",   which_wf ? "W_f_ast [kN]" : "W_c_ast [kN]", "bit_at_rest_ast",
        "W_f_max [kN]"};
    rc = ds_csv_open(&csv, path, header, 7, err);
    if (rc != DS_OK) return rc;
    size_t n0 = rb->n_samples - from[0], n1 = ra->n_samples - from[1];
    size_t rows = n0 > n1 ? n0 : n1;
    for (size_t i = 0; i < rows; i++) {
        double v[7];
        const ds_record *rr[2] = {rb, ra};
        size_t nn[2] = {n0, n1};
        for (int k = 0; k < 2; k++) {
            if (i < nn[k]) {
                const ds_sample *s = &rr[k]->samples[from[k] + i];
                v[3 * k] = s->t;
                v[3 * k + 1] = (which_wf ? s->wf : s->wc) / 1e3;
                v[3 * k + 2] =
                    (s->regime == DS_REGIME_AXIAL_STICK || s->regime == DS_REGIME_TORSIONAL_STICK)
                        ? 1.0
                        : 0.0;
            } else {
                v[3 * k] = v[3 * k + 1] = v[3 * k + 2] = (double)NAN;
            }
        }
        v[6] = wf_max / 1e3;
        ds_csv_row(&csv, v, NULL);
    }
    return ds_csv_close(&csv, err);
}

/* ---- sweeps ----------------------------------------------------------------- */

static const ds_average SWEEP_AVERAGES[3] = {DS_AVG_WOB, DS_AVG_WC, DS_AVG_WF};

typedef struct sweep_arrays {
    double *rop;       /* [points] ft/hr */
    double *v[4][3];   /* [scenario][W, Wc, Wf][points] kN; NaN where the run failed */
    double *ci[4][3];  /* their 95 % half-widths [kN] */
    double *fail_x[4]; /* V_0 of the failed points [ft/hr] */
    double *fail_y[4]; /* where their markers sit, set per panel */
    int n_fail[4];
} sweep_arrays;

static int sweep_arrays_fill(const ds_report_data *d, sweep_arrays *a) {
    memset(a, 0, sizeof *a);
    const size_t n = (size_t)d->points;
    a->rop = malloc(sizeof(double) * n);
    if (!a->rop) return -1;
    for (int p = 0; p < d->points; p++) a->rop[p] = d->sweep_rop[p] * DS_FT_HR_PER_M_S;
    for (int s = 0; s < 4; s++) {
        for (int w = 0; w < 3; w++) {
            a->v[s][w] = malloc(sizeof(double) * n);
            a->ci[s][w] = malloc(sizeof(double) * n);
            if (!a->v[s][w] || !a->ci[s][w]) return -1;
            for (int p = 0; p < d->points; p++) {
                const ds_sim_stats *st = &d->sweep[s][p].stats;
                const int ok = st->status == DS_OK;
                a->v[s][w][p] = ok ? ds_sim_average(st, SWEEP_AVERAGES[w]) / 1e3 : (double)NAN;
                a->ci[s][w][p] = ok ? st->ci95[SWEEP_AVERAGES[w]] / 1e3 : (double)NAN;
            }
        }
        a->fail_x[s] = malloc(sizeof(double) * n);
        a->fail_y[s] = malloc(sizeof(double) * n);
        if (!a->fail_x[s] || !a->fail_y[s]) return -1;
        for (int p = 0; p < d->points; p++)
            if (d->sweep[s][p].stats.status != DS_OK) a->fail_x[s][a->n_fail[s]++] = a->rop[p];
    }
    return 0;
}

static void sweep_arrays_free(sweep_arrays *a) {
    free(a->rop);
    for (int s = 0; s < 4; s++) {
        for (int w = 0; w < 3; w++) {
            free(a->v[s][w]);
            free(a->ci[s][w]);
        }
        free(a->fail_x[s]);
        free(a->fail_y[s]);
    }
}

/* A sweep's failed points as crosses at height y, in the model's colour,
 * with a legend entry saying how they failed. */
static void failed_markers(ds_panel *p, const ds_report_data *d, sweep_arrays *a, int s, int color,
                           double y) {
    if (a->n_fail[s] == 0) return;
    for (int k = 0; k < a->n_fail[s]; k++) a->fail_y[s][k] = y;
    char what[256], name[64], label[400];
    ds_report_failures_text(d->sweep_rop, d->points, d->sweep[s], what, sizeof what);
    /* the font's markup: underscores in the scenario's name are literal */
    size_t k = 0;
    for (const char *c = ds_report_scenario_names[s]; *c && k + 2 < sizeof name; c++) {
        if (*c == '_') name[k++] = '\\';
        name[k++] = *c;
    }
    name[k] = '\0';
    snprintf(label, sizeof label, "failed run (%s): %s", name, what);
    ds_series_style st = ds_series_style_default(color);
    st.line = DS_PLOT_NO_LINE;
    st.marker = DS_MARKER_CROSS;
    st.marker_size = 11.0f;
    ds_panel_series(p, label, ds_xy_arrays(a->fail_x[s], a->fail_y[s], (size_t)a->n_fail[s]), &st);
}

/* What ran of each curve, for a caption: "19 simulations per curve" or
 * "19 simulations per curve; ast_120: 18 of 19 ran (bit bounce at ...)". */
static void ran_text(const ds_report_data *d, char *buf, size_t size) {
    size_t at = (size_t)snprintf(buf, size, "%d simulations per curve", d->points);
    for (int s = 0; s < DS_REPORT_SCENARIOS && at < size; s++) {
        const int failed = ds_report_failed_points(d, s);
        if (!failed) continue;
        char what[256];
        ds_report_failures_text(d->sweep_rop, d->points, d->sweep[s], what, sizeof what);
        int w = snprintf(buf + at, size - at, "; %s: %d of %d ran (%s)",
                         ds_report_scenario_names[s], d->points - failed, d->points, what);
        if (w < 0) break;
        at += (size_t)w;
    }
}

static int write_sweep_csv(const ds_report_data *d, const sweep_arrays *a, const char *path,
                           int what_from, int what_to, ds_error *err) {
    const char *names[3] = {"W", "W_c", "W_f"};
    char hdr[32][48];
    const char *header[32];
    int n = 0;
    snprintf(hdr[n], sizeof hdr[n], "V_0 [ft/hr]");
    header[n] = hdr[n];
    n++;
    for (int w = what_from; w <= what_to; w++)
        for (int s = 0; s < 4; s++)
            for (int ci = 0; ci < 2; ci++) {
                snprintf(hdr[n], sizeof hdr[n], "<%s>_%s%s [kN]", names[w],
                         ds_report_scenario_names[s], ci ? " ci95" : "");
                header[n] = hdr[n];
                n++;
            }
    snprintf(hdr[n], sizeof hdr[n], "failed runs");
    header[n] = hdr[n];
    n++;
    ds_csv csv;
    int rc = ds_csv_open(&csv, path, header, n, err);
    if (rc != DS_OK) return rc;
    for (int p = 0; p < d->points; p++) {
        double v[32];
        int k = 0;
        v[k++] = a->rop[p];
        for (int w = what_from; w <= what_to; w++)
            for (int s = 0; s < 4; s++) {
                v[k++] = a->v[s][w][p];
                v[k++] = a->ci[s][w][p];
            }
        /* the CSV writer quotes nothing: no commas in this text */
        char failed[512] = "";
        size_t at = 0;
        for (int s = 0; s < 4 && at < sizeof failed; s++) {
            const ds_sim_stats *st = &d->sweep[s][p].stats;
            if (st->status == DS_OK) continue;
            int w =
                snprintf(failed + at, sizeof failed - at, "%s%s: %s at t = %.1f s", at ? "; " : "",
                         ds_report_scenario_names[s], ds_report_stop_words(st->status), st->t_end);
            if (w < 0) break;
            at += (size_t)w;
        }
        ds_csv_row(&csv, v, failed);
    }
    return ds_csv_close(&csv, err);
}

/* Fig. 7: <W> against V_0 with the read-off at the target WOB. */
static int fig07(out *o, sweep_arrays *a, ds_error *err) {
    ds_report_data *d = o->d;
    ds_figure *fig;
    int rc = ds_figure_create(1280, 600, 1, 2, &fig, err);
    if (rc != DS_OK) return rc;
    const double target = d->scen[DS_BM_50].report.target_wob / 1e3;
    char buf[256];
    snprintf(buf, sizeof buf,
             "Fig. 7  averaged WOB against the prescribed ROP; read-off at "
             "\\langle W\\rangle = %.0f kN",
             target);
    ds_figure_title(fig, buf);
    /* the read-off lines need fixed lower y limits: same for both panels */
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int s = 0; s < 4; s++)
        for (int p = 0; p < d->points; p++)
            if (isfinite(a->v[s][0][p])) {
                lo = fmin(lo, a->v[s][0][p] - a->ci[s][0][p]);
                hi = fmax(hi, a->v[s][0][p] + a->ci[s][0][p]);
            }
    lo = floor(fmin(lo, target) - 1.0);
    hi = ceil(fmax(hi, target) + 1.0);
    double line_x[4][2], line_y[4][2]; /* the read-off lines: drawn before this returns */
    for (int k = 0; k < 2; k++) {
        ds_panel *p = ds_figure_panel(fig, k);
        const int bm = k == 0 ? DS_BM_50 : DS_BM_120, ast = k == 0 ? DS_AST_50 : DS_AST_120;
        snprintf(buf, sizeof buf, "\\Omega_0 = %.0f rev/min",
                 d->scen[bm].phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        ds_panel_title(p, buf);
        ds_panel_xlabel(p, "V_0 [ft/hr]");
        ds_panel_ylabel(p, "\\langle W\\rangle [kN]");
        ds_panel_yrange(p, lo, hi);
        ds_panel_xrange(p, 0.0, a->rop[d->points - 1] * 1.02);
        const int ids[2] = {bm, ast};
        for (int m = 0; m < 2; m++) {
            ds_series_style st = ds_series_style_default(m);
            st.marker = m == 0 ? DS_MARKER_CIRCLE : DS_MARKER_SQUARE;
            st.marker_size = 6.0f;
            st.width = 2.0f;
            ds_panel_series(p, m == 0 ? "benchmark" : "with antistall tool",
                            ds_xy_arrays(a->rop, a->v[ids[m]][0], (size_t)d->points), &st);
            ds_panel_series_errors(p, a->ci[ids[m]][0]);
            failed_markers(p, d, a, ids[m], m, lo + 0.04 * (hi - lo));
            double rop = d->rop_at_target[ids[m]] * DS_FT_HR_PER_M_S;
            if (isfinite(rop)) {
                int li = 2 * k + m;
                line_x[li][0] = line_x[li][1] = rop;
                line_y[li][0] = lo;
                line_y[li][1] = target;
                ds_series_style dash = ds_series_style_default(m);
                dash.line = DS_PLOT_DASHED;
                dash.width = 1.3f;
                ds_panel_series(p, NULL, ds_xy_arrays(line_x[li], line_y[li], 2), &dash);
                snprintf(buf, sizeof buf, "%.1f ft/hr%s", rop,
                         d->rop_spans_failed[ids[m]] ? " (across a failed run)" : "");
                ds_panel_annotate(p, buf, rop, lo, rop + (m == 0 ? -4.0 : 4.0),
                                  lo + (target - lo) * 0.35, 1);
            }
        }
        ds_series_style ref = ds_series_style_default(6);
        ref.line = DS_PLOT_DASHED;
        ref.width = 1.2f;
        snprintf(buf, sizeof buf, "%.0f kN", target);
        ds_panel_hline(p, target, buf, &ref);
        ds_panel_legend(p, DS_LEGEND_UPPER_LEFT);
    }
    rc = emit(o, fig, 1280, 600, "fig07", "Fig. 7", err);
    ds_figure_free(fig);
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/fig07.csv", o->dir);
    if (rc == DS_OK) rc = write_sweep_csv(d, a, path, 0, 0, err);
    return rc;
}

/* Fig. 8: <W_c> and <W_f> against V_0. */
static int fig08(out *o, sweep_arrays *a, ds_error *err) {
    ds_report_data *d = o->d;
    ds_figure *fig;
    int rc = ds_figure_create(1280, 600, 1, 2, &fig, err);
    if (rc != DS_OK) return rc;
    ds_figure_title(fig, "Fig. 8  averaged cutting and wearflat forces against the prescribed ROP");
    for (int k = 0; k < 2; k++) {
        ds_panel *p = ds_figure_panel(fig, k);
        const int bm = k == 0 ? DS_BM_50 : DS_BM_120, ast = k == 0 ? DS_AST_50 : DS_AST_120;
        char buf[128];
        snprintf(buf, sizeof buf, "\\Omega_0 = %.0f rev/min",
                 d->scen[bm].phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        ds_panel_title(p, buf);
        ds_panel_xlabel(p, "V_0 [ft/hr]");
        ds_panel_ylabel(p, "\\langle W_c\\rangle, \\langle W_f\\rangle [kN]");
        double top = d->rec[bm].groups.wf_max / 1e3;
        for (int m = 0; m < 2; m++)
            for (int w = 1; w <= 2; w++)
                for (int q = 0; q < d->points; q++)
                    if (isfinite(a->v[m == 0 ? bm : ast][w][q]))
                        top = fmax(top,
                                   a->v[m == 0 ? bm : ast][w][q] + a->ci[m == 0 ? bm : ast][w][q]);
        ds_panel_yrange(p, 0.0, 1.05 * top);
        const int ids[2] = {bm, ast};
        const char *lab[2][2] = {
            {"\\langle W_c\\rangle benchmark", "\\langle W_f\\rangle benchmark"},
            {"\\langle W_c\\rangle with tool", "\\langle W_f\\rangle with tool"}};
        for (int m = 0; m < 2; m++)
            for (int w = 1; w <= 2; w++) {
                ds_series_style st = ds_series_style_default(m);
                st.marker = w == 1 ? DS_MARKER_TRIANGLE : DS_MARKER_CIRCLE;
                st.marker_size = 6.0f;
                st.width = 2.0f;
                if (w == 1) st.line = DS_PLOT_DASHED;
                ds_panel_series(p, lab[m][w - 1],
                                ds_xy_arrays(a->rop, a->v[ids[m]][w], (size_t)d->points), &st);
                ds_panel_series_errors(p, a->ci[ids[m]][w]);
            }
        for (int m = 0; m < 2; m++) failed_markers(p, d, a, ids[m], m, 0.04 * top);
        ds_series_style ref = ds_series_style_default(6);
        ref.line = DS_PLOT_DOTTED;
        ref.width = 1.2f;
        ds_panel_hline(p, d->rec[bm].groups.wf_max / 1e3, "W_{f,max}", &ref);
        /* between the W_f curves at the top and the W_c ones at the bottom */
        ds_panel_legend(p, DS_LEGEND_RIGHT);
    }
    rc = emit(o, fig, 1280, 600, "fig08", "Fig. 8", err);
    ds_figure_free(fig);
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/fig08.csv", o->dir);
    if (rc == DS_OK) rc = write_sweep_csv(d, a, path, 1, 2, err);
    return rc;
}

/* ---- Fig. 11: E-S diagram -------------------------------------------------- */

static int fig11(out *o, ds_error *err) {
    ds_report_data *d = o->d;
    const ds_scenario *s50 = &d->scen[DS_BM_50];
    ds_es_diagram *concept = NULL, *runs = NULL;
    ds_figure *fig = NULL;
    int rc = ds_es_create(&s50->phys.bit, &concept, err);
    if (rc == DS_OK) rc = ds_es_create(&s50->phys.bit, &runs, err);
    if (rc == DS_OK) rc = ds_figure_create(1280, 620, 1, 2, &fig, err);
    /* (a): the nominal (steady) states are blunt-bit points on the line */
    for (int k = 0; rc == DS_OK && k < 2; k++) {
        const ds_scenario *s = &d->scen[k == 0 ? DS_BM_50 : DS_BM_120];
        const ds_groups *g = &d->rec[k == 0 ? DS_BM_50 : DS_BM_120].groups;
        const double drev = 2.0 * DS_PI * s->phys.drive.rop / s->phys.drive.rotary_speed;
        const double a = s->phys.bit.radius;
        char label[96];
        snprintf(label, sizeof label, "nominal state, %.0f rev/min",
                 s->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        rc = ds_es_add_run(concept, label, g->wob_nominal / (a * drev),
                           2.0 * g->tob_nominal / (a * a * drev), NULL, 0, 0.0, 0.0, drev, err);
    }
    for (int s = 0; rc == DS_OK && s < 4; s++) {
        if (d->run[s].stats.status != DS_OK) continue;
        const ds_scenario *sc = &d->scen[s];
        char label[96];
        snprintf(label, sizeof label, "%s, %.0f rev/min",
                 sc->run.model == DS_MODEL_TOOL ? "AST" : "BM",
                 sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        rc = ds_es_add_stats(runs, label, &d->run[s].stats, &sc->phys.drive, sc->run.average_from,
                             NULL, 0, err);
        ds_es_add_time_averaged(runs, d->run[s].stats.drilling_strength_time_averaged_doc,
                                d->run[s].stats.mse_time_averaged_doc);
    }
    if (rc == DS_OK) rc = ds_es_plot(concept, fig, 0, err);
    if (rc == DS_OK) rc = ds_es_plot(runs, fig, 1, err);
    if (rc == DS_OK) {
        ds_figure_title(fig, "Fig. 11  E-S diagram: (a) friction line and cutting point, "
                             "(b) the four runs");
        ds_panel_title(ds_figure_panel(fig, 0), "concept: a blunt bit lies on the friction line");
        ds_panel_title(ds_figure_panel(fig, 1), "simulations with and without the tool");
        rc = emit(o, fig, 1280, 620, "fig11", "Fig. 11", err);
    }
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/fig11.csv", o->dir);
    if (rc == DS_OK) rc = ds_figures_write_es_csv(runs, path, err);
    ds_path_printf(path, sizeof path, NULL, "%s/fig11_concept.csv", o->dir);
    if (rc == DS_OK) rc = ds_figures_write_es_csv(concept, path, err);
    ds_figure_free(fig);
    ds_es_free(concept);
    ds_es_free(runs);
    return rc;
}

/* ---- Table 2 ------------------------------------------------------------------ */

/* Table 2's row order: BM 50, BM 120, AST 50, AST 120 */
static const int TABLE2_ORDER[4] = {DS_BM_50, DS_BM_120, DS_AST_50, DS_AST_120};
static const double TABLE2_PAPER[4] = {0.321, 0.372, 0.166, 0.205}; /* by scenario index */

static int table2_csv(const ds_report_data *d, const char *dir, ds_error *err) {
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/table2.csv", dir);
    ds_csv csv;
    const char *header[] = {"model",
                            "rev/min",
                            "efficiency_paper",
                            "efficiency_time_averaged_doc",
                            "efficiency_time_averaged_doc_ci95",
                            "deviation_time_averaged [%]",
                            "efficiency_kinematic",
                            "efficiency_kinematic_ci95",
                            "settled"};
    int rc = ds_csv_open(&csv, path, header, 9, err);
    if (rc != DS_OK) return rc;
    for (int i = 0; i < 4; i++) {
        const int s = TABLE2_ORDER[i];
        const ds_sim_stats *st = &d->run[s].stats;
        const int ok = st->status == DS_OK;
        const double nan = (double)NAN, ta = ok ? st->efficiency_time_averaged_doc : nan;
        fprintf(csv.file.fp, "%s,%.0f,%.3f,%.10g,%.10g,%.10g,%.10g,%.10g,%s\n",
                d->scen[s].run.model == DS_MODEL_TOOL ? "AST" : "Benchmark",
                d->scen[s].phys.drive.rotary_speed * DS_RPM_PER_RAD_S, TABLE2_PAPER[s], ta,
                ok ? st->ci95[DS_AVG_EFFICIENCY_TA] : nan,
                100.0 * (ta - TABLE2_PAPER[s]) / TABLE2_PAPER[s], ok ? st->efficiency : nan,
                ok ? st->ci95[DS_AVG_EFFICIENCY] : nan,
                ok ? (st->settled ? "yes" : "not settled") : "failed");
    }
    return ds_csv_close(&csv, err);
}

enum { TABLE2_W = 1200, TABLE2_H = 430 }; /* the image [px] */

/* The table drawn on the canvas (a ds_plot_renderer_draw drawing of the
 * report's data): the paper's value, both readings with their intervals,
 * the deviation from the reading that matches the paper's. */
static int table2_draw(ds_canvas *cv, void *data, ds_error *err) {
    (void)err;
    const ds_report_data *d = data;
    const int W = TABLE2_W;
    const ds_rgba ink = ds_rgb_hex(0x222222, 1.0f), grey = ds_rgb_hex(0x777777, 1.0f);
    const ds_rgba warn = ds_rgb_hex(0xb03a2e, 1.0f);
    ds_text_style title = {.size = 26.0f, .halign = DS_ALIGN_LEFT, .valign = DS_VALIGN_BASELINE};
    ds_canvas_text(cv, "Table 2  Results of simulations: drilling efficiency \\eta = \\epsilon/E",
                   40.0f, 56.0f, &title, ink);
    const float col[6] = {60.0f, 280.0f, 420.0f, 700.0f, 860.0f, 1120.0f};
    const char *heads[6] = {"model",        "rev/min",
                            "\\eta, paper", "\\eta, d = n\\langle d_n\\rangle",
                            "deviation",    "\\eta, d = 2\\pi V_0/\\Omega_0"};
    ds_text_style hs = {.size = 22.0f, .halign = DS_ALIGN_RIGHT, .valign = DS_VALIGN_BASELINE};
    for (int c = 0; c < 6; c++) {
        hs.halign = c == 0 ? DS_ALIGN_LEFT : DS_ALIGN_RIGHT;
        ds_canvas_text(cv, heads[c], col[c], 120.0f, &hs, ink);
    }
    const float right = (float)W - 40.0f;
    ds_canvas_line(cv, 40.0f, 136.0f, right, 136.0f, &(ds_line_style){.width = 2.0f, .color = ink});
    ds_text_style cs = hs;
    for (int i = 0; i < 4; i++) {
        const int s = TABLE2_ORDER[i];
        const ds_sim_stats *st = &d->run[s].stats;
        const float y = 180.0f + 48.0f * (float)i;
        char cell[6][96];
        snprintf(cell[0], 96, "%s", d->scen[s].run.model == DS_MODEL_TOOL ? "AST" : "Benchmark");
        snprintf(cell[1], 96, "%.0f", d->scen[s].phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        snprintf(cell[2], 96, "%.3f", TABLE2_PAPER[s]);
        if (st->status == DS_OK) {
            const double ta = st->efficiency_time_averaged_doc;
            char v[80];
            with_interval(v, sizeof v, ta, st->ci95[DS_AVG_EFFICIENCY_TA], 3);
            snprintf(cell[3], 96, "%s%s", v, st->settled ? "" : " *");
            snprintf(cell[4], 96, "%+.1f %%", 100.0 * (ta - TABLE2_PAPER[s]) / TABLE2_PAPER[s]);
            with_interval(cell[5], 96, st->efficiency, st->ci95[DS_AVG_EFFICIENCY], 3);
        } else {
            snprintf(cell[3], 96, "failed");
            snprintf(cell[4], 96, "-");
            snprintf(cell[5], 96, "failed");
        }
        const int beyond =
            st->status == DS_OK && fabs(st->efficiency_time_averaged_doc - TABLE2_PAPER[s]) >
                                       st->ci95[DS_AVG_EFFICIENCY_TA];
        for (int c = 0; c < 6; c++) {
            cs.halign = c == 0 ? DS_ALIGN_LEFT : DS_ALIGN_RIGHT;
            ds_canvas_text(cv, cell[c], col[c], y, &cs, c == 4 ? (beyond ? warn : grey) : ink);
        }
    }
    ds_canvas_line(cv, 40.0f, 356.0f, right, 356.0f, &(ds_line_style){.width = 2.0f, .color = ink});
    ds_text_style note = {.size = 15.0f, .halign = DS_ALIGN_LEFT, .valign = DS_VALIGN_BASELINE};
    ds_canvas_text(cv,
                   "AST = antistall tool; V_0 = 20 ft/hr; \\pm: 95 % intervals from batch means "
                   "over each run's window. The paper's values match the time-averaged depth of "
                   "cut n\\langle d_n\\rangle;",
                   40.0f, 386.0f, &note, grey);
    ds_canvas_text(cv,
                   "the deviation is from that reading (red: beyond the run's interval). "
                   "d = 2\\pi V_0/\\Omega_0 gives the energy per rock volume. * not settled.",
                   40.0f, 408.0f, &note, grey);
    return DS_OK;
}

static int table2(out *o, ds_error *err) {
    ds_report_data *d = o->d;
    int rc = table2_csv(d, o->dir, err);
    if (rc != DS_OK) return rc;
    const int W = TABLE2_W, H = TABLE2_H;
    double t0 = ds_clock_seconds();
    /* drawn by the figures' renderer, whose buffers are warm */
    const unsigned char *rgb = NULL;
    rc = ds_plot_renderer_draw(o->renderer, W, H, table2_draw, d, &rgb, err);
    double t1 = ds_clock_seconds();
    d->timings.figures += t1 - t0;
    if (rc == DS_OK) {
        char path[4096];
        ds_path_printf(path, sizeof path, NULL, "%s/table2.png", o->dir);
        ds_png_options po = ds_png_options_default();
        po.title = "Table 2";
        po.config_name = d->config_name;
        rc = ds_png_write_rgb(path, rgb, W, H, 0, &po, err);
        if (rc == DS_OK) rc = write_thumbnail(o->dir, "table2", rgb, W, H, THUMB_WIDTH, err);
    }
    d->timings.encode += ds_clock_seconds() - t1;
    return rc;
}

/* ---- Beyond the paper: maps ------------------------------------------------------ */

/* One figure of several maps' panels, in order, on a grid; its CSV holds
 * every panel's cells (long form). */
static int map_figure(out *o, const char *stem, const char *figno, const char *title,
                      const ds_map_result *const *maps, const char *const *prefixes, int n,
                      int rows, int cols, int w, int h, ds_error *err) {
    ds_figure *fig = NULL;
    ds_map_plot *plots[4] = {NULL, NULL, NULL, NULL};
    int rc = ds_figure_create(w, h, rows, cols, &fig, err);
    int panel = 0;
    for (int k = 0; k < n && rc == DS_OK; k++) {
        rc = ds_map_plot_create(maps[k], fig, panel, prefixes[k], &plots[k], err);
        panel += ds_map_panel_count(maps[k]);
    }
    if (rc == DS_OK) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s  %s", figno, title);
        ds_figure_title(fig, buf);
        char note[512];
        ds_map_plot_note((const ds_map_plot *const *)plots, n, note, sizeof note);
        ds_figure_note(fig, note);
        rc = emit(o, fig, w, h, stem, figno, err);
    }
    for (int k = 0; k < n; k++) ds_map_plot_free(plots[k]);
    ds_figure_free(fig);
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/%s.csv", o->dir, stem);
    if (rc == DS_OK) rc = ds_map_write_long_csv(maps, n, path, err);
    return rc;
}

static int beyond_the_paper(out *o, ds_error *err) {
    ds_report_data *d = o->d;
    const ds_map_result *env = ds_report_map(d, "envelope"),
                        *wob = ds_report_map(d, "envelope_wob");
    const ds_map_result *d50 = ds_report_map(d, "design_50"),
                        *d120 = ds_report_map(d, "design_120");
    const ds_map_result *stab = ds_report_map(d, "stability");
    int rc = DS_OK;
    char caption[2048];
    if (env && wob && ds_map_panel_count(env) == 3 && ds_map_panel_count(wob) == 1) {
        const ds_map_result *maps[2] = {env, wob};
        const char *prefixes[2] = {NULL, NULL};
        rc = map_figure(o, "fig12", "Fig. 12", "the operating envelope, with and without the tool",
                        maps, prefixes, 2, 2, 2, 1280, 1000, err);
        if (rc == DS_OK) {
            ds_map_counts ce, cw;
            ds_map_counts_of(env, &ce);
            ds_map_counts_of(wob, &cw);
            snprintf(caption, sizeof caption,
                     "Rotary speed against V_0 (%ld cells, %ld runs) and against the target WOB "
                     "(%ld cells, %ld runs): (a) efficiency gain of the tool (energy per rock "
                     "volume, d = 2 pi V_0/Omega_0), (b, c) torsional stick/slip severity (max - "
                     "min bit speed)/(2 Omega_0) without and with the tool, (d) ROP gain at equal "
                     "WOB. Every cell is the run simulate gives with its values.",
                     ce.cells, ce.simulations, cw.cells, cw.simulations);
            add_beyond_figure(d, "fig12", "Fig. 12: the operating envelope", caption);
        }
    }
    if (rc == DS_OK && d50 && d120 && ds_map_panel_count(d50) == 2 &&
        ds_map_panel_count(d120) == 2) {
        const ds_map_result *maps[2] = {d50, d120};
        const char *prefixes[2] = {"50 rev/min: ", "120 rev/min: "};
        rc = map_figure(o, "fig13", "Fig. 13",
                        "the tool's design chart: spring stiffness K_b "
                        "against the helix lead angle",
                        maps, prefixes, 2, 2, 2, 1280, 1000, err);
        if (rc == DS_OK) {
            ds_map_counts c5, c12;
            ds_map_counts_of(d50, &c5);
            ds_map_counts_of(d120, &c12);
            snprintf(caption, sizeof caption,
                     "K_b over two decades against the lead angle at 50 (a, b) and 120 rev/min "
                     "(c, d): the ROP gain at the target WOB and the efficiency gain, the "
                     "paper's tool marked (%ld + %ld runs; benchmark runs do not depend on the "
                     "tool and run once).",
                     c5.simulations, c12.simulations);
            add_beyond_figure(d, "fig13", "Fig. 13: the tool's design chart", caption);
        }
    }
    if (rc == DS_OK && stab && ds_map_panel_count(stab) == 2) {
        const ds_map_result *maps[1] = {stab};
        const char *prefixes[1] = {NULL};
        rc = map_figure(o, "fig14", "Fig. 14", "linear stability of nominal drilling", maps,
                        prefixes, 1, 1, 2, 1280, 560, err);
        if (rc == DS_OK) {
            ds_map_counts c;
            ds_map_counts_of(stab, &c);
            snprintf(caption, sizeof caption,
                     "Growth rate of the rightmost characteristic root of nominal drilling "
                     "against rotary speed and V_0 (%ld cells per model, no simulation); "
                     "where it changes sign, the bold contour growth = 0 bounds stable "
                     "drilling.",
                     c.cells);
            add_beyond_figure(d, "fig14", "Fig. 14: linear stability of nominal drilling", caption);
        }
    }
    return rc;
}

int ds_report_posters(ds_report_data *d, const char *out_dir, ds_error *err) {
    const double t0 = ds_clock_seconds();
    int rc = DS_OK;
    for (int s = 0; s < DS_REPORT_SCENARIOS && rc == DS_OK; s++) {
        if (d->frames[s] <= 0) continue;
        char path[4096], stem[64];
        ds_path_printf(path, sizeof path, NULL, "%s/frames/%s/frame_00001.png", out_dir,
                       ds_report_scenario_names[s]);
        unsigned char *rgb = NULL;
        int w = 0, h = 0;
        rc = ds_png_read(path, &rgb, &w, &h, err);
        snprintf(stem, sizeof stem, "anim_%s", ds_report_scenario_names[s]);
        if (rc == DS_OK) rc = write_thumbnail(out_dir, stem, rgb, w, h, POSTER_WIDTH, err);
        free(rgb);
    }
    d->timings.figures += ds_clock_seconds() - t0;
    return rc;
}

int ds_report_figures(ds_report_data *d, const char *out_dir, ds_error *err) {
    out o = {.d = d, .dir = out_dir};
    /* one thread: the report draws its figures beside the frames' workers */
    int rc = ds_plot_renderer_create(1280, 960, 1, &o.renderer, err);
    if (rc != DS_OK) return rc;
    sweep_arrays a;
    if (sweep_arrays_fill(d, &a) != 0)
        rc = ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    char caption[2048];
    if (rc == DS_OK) rc = fig_velocity_wob(&o, DS_BM_50, DS_AST_50, "fig05", "Fig. 5", 0.0, err);
    if (rc == DS_OK) {
        snprintf(caption, sizeof caption,
                 "Benchmark (a, b) and antistall tool (c, d) at 50 rev/min and 20 ft/hr: axial bit "
                 "velocity and weight on bit over the whole run, every sample plotted (min/max per "
                 "pixel column). Compare paper Fig. 5.");
        add_figure(d, "fig05", "Fig. 5: axial bit velocity and WOB, 50 rev/min", caption);
    }
    const double window = 400.0;
    if (rc == DS_OK)
        rc = fig_velocity_wob(&o, DS_BM_120, DS_AST_120, "fig06", "Fig. 6", window, err);
    if (rc == DS_OK) {
        snprintf(caption, sizeof caption,
                 "The same at 120 rev/min, over the last %.0f s of each run (the benchmark is "
                 "started 0.3 m off its set point and needs %.0f s to reach its limit cycle). "
                 "Compare paper Fig. 6.",
                 window, d->scen[DS_BM_120].run.average_from);
        add_figure(d, "fig06", "Fig. 6: axial bit velocity and WOB, 120 rev/min", caption);
    }
    if (rc == DS_OK) rc = fig07(&o, &a, err);
    if (rc == DS_OK) {
        char ran[512];
        ran_text(d, ran, sizeof ran);
        snprintf(caption, sizeof caption,
                 "Averaged WOB against the prescribed ROP V_0 (%s), (a) 50 and (b) 120 rev/min, "
                 "with 95 %% intervals; crosses: runs that failed, at the V_0 where they failed; "
                 "dashed: the ROP each model reaches at <W> = %.0f kN "
                 "(benchmark %.1f / %.1f ft/hr, tool %.1f / %.1f ft/hr). Compare paper Fig. 7.",
                 ran, d->scen[DS_BM_50].report.target_wob / 1e3,
                 d->rop_at_target[DS_BM_50] / DS_M_S_PER_FT_HR,
                 d->rop_at_target[DS_BM_120] / DS_M_S_PER_FT_HR,
                 d->rop_at_target[DS_AST_50] / DS_M_S_PER_FT_HR,
                 d->rop_at_target[DS_AST_120] / DS_M_S_PER_FT_HR);
        add_figure(d, "fig07", "Fig. 7: averaged WOB against V_0", caption);
    }
    if (rc == DS_OK) rc = fig08(&o, &a, err);
    if (rc == DS_OK) {
        char ran[512];
        ran_text(d, ran, sizeof ran);
        snprintf(caption, sizeof caption,
                 "<W_c> (dashed) and <W_f> (solid) against V_0 for both models (%s), (a) 50 and "
                 "(b) 120 rev/min, with 95 %% intervals; crosses: failed runs; dotted: W_f,max = "
                 "n a l_n sigma = %.2f kN. The tool lowers <W_f> and raises <W_c>. Compare paper "
                 "Fig. 8.",
                 ran, d->rec[DS_BM_50].groups.wf_max / 1e3);
        add_figure(d, "fig08", "Fig. 8: averaged cutting and wearflat forces against V_0", caption);
    }
    if (rc == DS_OK) rc = fig_force_window(&o, 1, "fig09", "Fig. 9", 20.0, err);
    if (rc == DS_OK)
        add_figure(d, "fig09", "Fig. 9: wearflat force over time, 120 rev/min",
                   "W_f over the last 20 s at 120 rev/min, 20 ft/hr: (a) benchmark, (b) tool; "
                   "grey: the bit axially at rest (axial or torsional stick); dashed: W_f,max. "
                   "Compare paper Fig. 9.");
    if (rc == DS_OK) rc = fig_force_window(&o, 0, "fig10", "Fig. 10", 20.0, err);
    if (rc == DS_OK)
        add_figure(
            d, "fig10", "Fig. 10: cutting force over time, 120 rev/min",
            "W_c over the last 20 s at 120 rev/min, 20 ft/hr: (a) benchmark, (b) tool; grey: "
            "the bit axially at rest. Compare paper Fig. 10.");
    if (rc == DS_OK) rc = fig11(&o, err);
    if (rc == DS_OK)
        add_figure(d, "fig11", "Fig. 11: E-S diagram",
                   "(a) The friction line E = (1 - beta) eps + mu xi S starting at the cutting "
                   "point (zeta eps, eps), with the nominal states; (b) the state points of the "
                   "four runs, labelled with their efficiency eta = eps/E. Compare paper Fig. 11.");
    if (rc == DS_OK) rc = table2(&o, err);
    if (rc == DS_OK)
        add_figure(d, "table2", "Table 2: drilling efficiency",
                   "The efficiency eta = eps/E of the four runs beside the paper's Table 2.");
    if (rc == DS_OK) rc = beyond_the_paper(&o, err);
    sweep_arrays_free(&a);
    ds_plot_renderer_free(o.renderer);
    return rc;
}
