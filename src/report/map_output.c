/* ds_map output: the map's figure (one heatmap panel per metric and model),
 * its tidy CSV and its JSON. */
#include "ds_map_output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_batch.h"
#include "ds_colormap.h"
#include "ds_constants.h"
#include "ds_contour.h"
#include "ds_figures.h"
#include "ds_file.h"
#include "ds_json.h"
#include "drillscope/ds_version.h"

/* ---- panels ------------------------------------------------------------------- */

typedef struct panel_ref {
    ds_map_metric metric;
    ds_model_kind model; /* ignored for comparisons */
} panel_ref;

/* The panels a map draws: each metric once per model it has, comparisons once. */
static int panels_of(const ds_map_result *r, panel_ref *out) {
    const ds_map_spec *s = ds_map_spec_of(r);
    int n = 0;
    for (int k = 0; k < s->n_metrics; k++) {
        const ds_map_metric m = s->metrics[k];
        if (ds_map_metric_compares(m)) {
            out[n++] = (panel_ref){m, DS_MODEL_TOOL};
            continue;
        }
        if (s->models & DS_MAP_BENCHMARK) out[n++] = (panel_ref){m, DS_MODEL_BENCHMARK};
        if (s->models & DS_MAP_TOOL) out[n++] = (panel_ref){m, DS_MODEL_TOOL};
    }
    return n;
}

int ds_map_panel_count(const ds_map_result *r) {
    panel_ref refs[2 * DS_MAP_MAX_METRICS];
    return panels_of(r, refs);
}

/* What a metric is called on a figure, with its unit. */
static const char *metric_label(ds_map_metric m) {
    switch (m) {
    case DS_MAP_WOB: return "\\langle W\\rangle [kN]";
    case DS_MAP_EFFICIENCY: return "efficiency, d = 2\\pi V_0/\\Omega_0";
    case DS_MAP_EFFICIENCY_TA: return "efficiency, d = n\\langle d_n\\rangle";
    case DS_MAP_MSE: return "MSE E [MPa]";
    case DS_MAP_AXIAL_STICK: return "axial stick, share of time";
    case DS_MAP_TORSIONAL_STICK: return "torsional stick, share of time";
    case DS_MAP_VELOCITY_MAX: return "peak bit velocity [mm/s]";
    case DS_MAP_SEVERITY: return "stick/slip severity (max - min bit speed)/2\\Omega_0";
    case DS_MAP_ROP_AT_WOB: return "V_0 at the target WOB [ft/hr]";
    case DS_MAP_GROWTH: return "growth rate of nominal drilling [1/s]";
    case DS_MAP_UNSTABLE: return "unstable roots";
    case DS_MAP_EFFICIENCY_GAIN: return "efficiency gain, tool/benchmark";
    case DS_MAP_EFFICIENCY_GAIN_TA: return "efficiency gain (d = n\\langle d_n\\rangle)";
    case DS_MAP_WOB_REDUCTION: return "WOB reduction by the tool [kN]";
    case DS_MAP_ROP_GAIN: return "ROP gain at equal WOB, tool/benchmark";
    case DS_MAP_METRIC_COUNT: break;
    }
    return "";
}

/* Plain text for the figure's text engine, where '_' would start a
 * subscript and '^', '{', '}', '\\' are markup too. */
static void literal(const char *text, char *buf, size_t size) {
    size_t k = 0;
    for (const char *c = text; *c && k + 2 < size; c++) {
        if (strchr("\\_^{}", *c)) buf[k++] = '\\';
        buf[k++] = *c;
    }
    buf[k] = '\0';
}

/* An axis label: the symbol of the keys a reader knows, else the key. */
static void axis_label(const ds_map_axis *a, char *buf, size_t size) {
    static const struct {
        const char *key, *label;
    } KNOWN[] = {{"drive.rotary_speed", "\\Omega_0"},
                 {"drive.rop", "V_0"},
                 {"tool.spring_stiffness", "K_b"},
                 {"tool.damping", "D_b"},
                 {"tool.lead", "helix lead p"},
                 {"tool.lead_angle", "lead angle"},
                 {"tool.helix_radius", "helix radius r_h"},
                 {"target_wob", "target \\langle W\\rangle"},
                 {"bit.wearflat_length", "wearflat length l_n"},
                 {"bit.mu", "\\mu"}};
    const char *label = NULL;
    for (size_t i = 0; i < sizeof KNOWN / sizeof KNOWN[0]; i++)
        if (strcmp(KNOWN[i].key, a->key) == 0) label = KNOWN[i].label;
    char escaped[128];
    if (!label) {
        literal(a->key, escaped, sizeof escaped);
        label = escaped;
    }
    if (a->unit[0])
        snprintf(buf, size, "%s [%s]", label, a->unit);
    else
        snprintf(buf, size, "%s", label);
}

struct ds_map_plot {
    const ds_map_result *map;
    int n_panels;
    double *x, *y;                     /* axis values in display units */
    double *z[2 * DS_MAP_MAX_METRICS]; /* per panel, nx * ny */
    unsigned char *st[2 * DS_MAP_MAX_METRICS];
    double *mark_x, *mark_y;
    int n_marks;
    char mark_label[DS_MAP_MAX_MARKS * 132]; /* the marked scenarios' names, literal */
    /* the growth = 0 boundaries, as polylines (x, y pairs in display units) */
    double *bxy[2][64];
    int bn[2][64], n_bound[2];
    /* what the panels show, for the figure's note */
    int has_failed, has_unsettled, has_readoff, has_boundary, has_gain, has_zero;
};

void ds_map_plot_free(ds_map_plot *p) {
    if (!p) return;
    free(p->x);
    free(p->y);
    for (int k = 0; k < 2 * DS_MAP_MAX_METRICS; k++) {
        free(p->z[k]);
        free(p->st[k]);
    }
    free(p->mark_x);
    free(p->mark_y);
    for (int m = 0; m < 2; m++)
        for (int l = 0; l < p->n_bound[m]; l++) free(p->bxy[m][l]);
    free(p);
}

static ds_cell_status cell_status(ds_map_status s) {
    if (s == DS_MAP_FAILED || s == DS_MAP_NOT_REACHED) return DS_CELL_FAILED;
    return s == DS_MAP_NOT_SETTLED ? DS_CELL_UNSETTLED : DS_CELL_OK;
}

/* The range of a panel's values (gains: the positive ones), widened by
 * every other panel of the same metric so that models compare by colour. */
static void value_range(ds_map_metric m, const double *z, int n, double *lo, double *hi) {
    for (int k = 0; k < n; k++)
        if (isfinite(z[k]) && (!ds_map_metric_is_gain(m) || z[k] > 0)) {
            *lo = fmin(*lo, z[k]);
            *hi = fmax(*hi, z[k]);
        }
}

/* The colour map for a metric's range: diverging about 1 (in log) for the
 * gains; diverging about 0 for the reductions and growth rates when their
 * values take both signs, else sequential (growth rates in log when they span
 * two decades, so a growth of 1e-3/s does not read as 0); viridis otherwise. */
static int colormap_for(ds_map_metric m, double lo, double hi, ds_colormap *map, ds_error *err) {
    if (!(hi >= lo)) lo = 0.0, hi = 1.0; /* nothing ran: any range */
    if (ds_map_metric_is_gain(m)) {
        /* symmetric in log(gain) about 1, at least +-10 % */
        const double span = fmax(fmax(fabs(log(lo)), fabs(log(hi))), log(1.1));
        return ds_colormap_diverging(exp(-span), 1.0, exp(span), 1, map, err);
    }
    if ((m == DS_MAP_WOB_REDUCTION || m == DS_MAP_GROWTH) && lo < 0.0 && hi > 0.0) {
        const double span = fmax(fabs(lo), fabs(hi));
        return ds_colormap_diverging(-span, 0.0, span, 0, map, err);
    }
    if (m == DS_MAP_GROWTH && lo > 0.0 && hi >= 100.0 * lo)
        return ds_colormap_sequential(lo, hi, 1, map, err);
    if (!(hi > lo)) hi = lo + (lo != 0.0 ? fabs(lo) * 0.01 : 1.0);
    return ds_colormap_sequential(lo, hi, 0, map, err);
}

int ds_map_plot_create(const ds_map_result *r, ds_figure *fig, int first_panel, const char *prefix,
                       ds_map_plot **out, ds_error *err) {
    *out = NULL;
    const ds_map_spec *s = ds_map_spec_of(r);
    const int nx = s->x.n, ny = s->y.n, nc = nx * ny;
    panel_ref refs[2 * DS_MAP_MAX_METRICS];
    const int np = panels_of(r, refs);
    ds_map_plot *p = calloc(1, sizeof *p);
    if (p) p->map = r;
    if (!p) return ds_error_set(err, DS_ERR_NOMEM, "map: out of memory");
    p->n_panels = np;
    p->x = malloc(sizeof(double) * (size_t)nx);
    p->y = malloc(sizeof(double) * (size_t)ny);
    p->mark_x = malloc(sizeof(double) * DS_MAP_MAX_MARKS);
    p->mark_y = malloc(sizeof(double) * DS_MAP_MAX_MARKS);
    int ok = p->x && p->y && p->mark_x && p->mark_y;
    for (int k = 0; k < np && ok; k++) {
        p->z[k] = malloc(sizeof(double) * (size_t)nc);
        p->st[k] = malloc((size_t)nc);
        ok = p->z[k] && p->st[k];
    }
    if (!ok) {
        ds_map_plot_free(p);
        return ds_error_set(err, DS_ERR_NOMEM, "map: out of memory for the figure");
    }
    for (int i = 0; i < nx; i++) p->x[i] = ds_map_axis_display(&s->x, ds_map_x(r, i));
    for (int j = 0; j < ny; j++) p->y[j] = ds_map_axis_display(&s->y, ds_map_y(r, j));
    for (int k = 0; k < s->n_marks; k++) {
        char name[2 * sizeof s->marks[k]];
        literal(s->marks[k], name, sizeof name);
        const size_t used = strlen(p->mark_label);
        snprintf(p->mark_label + used, sizeof p->mark_label - used, "%s%s", k ? ", " : "", name);
        double mx, my;
        ds_map_mark(r, k, &mx, &my, NULL);
        p->mark_x[p->n_marks] = ds_map_axis_display(&s->x, mx);
        p->mark_y[p->n_marks] = ds_map_axis_display(&s->y, my);
        p->n_marks++;
    }
    /* the boundary where nominal drilling turns unstable, when the map knows
     * it: traced in the axes' own coordinates (log10 on a log axis) */
    double *g = malloc(sizeof(double) * (size_t)nc);
    double *ax = malloc(sizeof(double) * (size_t)nx), *ay = malloc(sizeof(double) * (size_t)ny);
    for (int m = 0; g && ax && ay && m < 2; m++) {
        if (!ds_map_has_stability(r, (ds_model_kind)m)) continue;
        for (int c = 0; c < nc; c++) {
            double ci;
            ds_map_status st;
            g[c] = ds_map_value(r, DS_MAP_GROWTH, (ds_model_kind)m, c % nx, c / nx, &ci, &st, NULL);
        }
        for (int i = 0; i < nx; i++) ax[i] = s->x.log ? log10(p->x[i]) : p->x[i];
        for (int j = 0; j < ny; j++) ay[j] = s->y.log ? log10(p->y[j]) : p->y[j];
        ds_contour con;
        ds_contour_init(&con);
        if (ds_contour_trace(&con, ax, nx, ay, ny, g, 0.0, NULL) == DS_OK)
            for (int l = 0; l < con.n_lines && p->n_bound[m] < 64; l++) {
                const double *xy;
                const int n = ds_contour_line(&con, l, &xy);
                double *copy = malloc(sizeof(double) * 2 * (size_t)n);
                if (!copy) continue;
                for (int v = 0; v < n; v++) {
                    copy[2 * v] = s->x.log ? pow(10.0, xy[2 * v]) : xy[2 * v];
                    copy[2 * v + 1] = s->y.log ? pow(10.0, xy[2 * v + 1]) : xy[2 * v + 1];
                }
                p->bxy[m][p->n_bound[m]] = copy;
                p->bn[m][p->n_bound[m]++] = n;
            }
        ds_contour_free(&con);
    }
    free(g);
    free(ax);
    free(ay);
    for (int k = 0; k < np; k++)
        for (int c = 0; c < nc; c++) {
            double ci;
            ds_map_status st;
            p->z[k][c] =
                ds_map_value(r, refs[k].metric, refs[k].model, c % nx, c / nx, &ci, &st, NULL);
            p->st[k][c] = (unsigned char)cell_status(st);
            p->has_failed |= p->st[k][c] == DS_CELL_FAILED;
            p->has_unsettled |= p->st[k][c] == DS_CELL_UNSETTLED;
        }
    char xl[192], yl[192], title[256];
    axis_label(&s->x, xl, sizeof xl);
    axis_label(&s->y, yl, sizeof yl);
    int rc = DS_OK;
    for (int k = 0; k < np && rc == DS_OK; k++) {
        ds_panel *pn = ds_figure_panel(fig, first_panel + k);
        if (!pn) {
            rc =
                ds_error_set(err, DS_ERR_RANGE, "map: the figure has no panel %d", first_panel + k);
            break;
        }
        const ds_map_metric m = refs[k].metric;
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int q = 0; q < np; q++)
            if (refs[q].metric == m) value_range(m, p->z[q], nc, &lo, &hi);
        ds_colormap map;
        rc = colormap_for(m, lo, hi, &map, err);
        if (rc != DS_OK) break;
        if (ds_map_metric_compares(m))
            snprintf(title, sizeof title, "%s%s", prefix ? prefix : "", metric_label(m));
        else
            snprintf(title, sizeof title, "%s%s, %s", prefix ? prefix : "", metric_label(m),
                     refs[k].model == DS_MODEL_TOOL ? "with tool" : "benchmark");
        ds_panel_title(pn, title);
        ds_panel_xlabel(pn, xl);
        ds_panel_ylabel(pn, yl);
        if (s->x.log) ds_panel_xlog(pn, 1);
        if (s->y.log) ds_panel_ylog(pn, 1);
        const ds_field field = {p->x, p->y, nx, ny, p->z[k], p->st[k]};
        ds_panel_heatmap(pn, &field, &map, ds_map_metric_is_gain(m) ? "gain" : NULL);
        ds_panel_heatmap_labels(pn, "no value", "not settled");
        const double bold =
            ds_map_metric_is_gain(m) ? 1.0 : (m == DS_MAP_GROWTH ? 0.0 : (double)NAN);
        ds_panel_contours(pn, NULL, 0, bold, NULL);
        /* nominal drilling's stability boundary of the panel's model (the
         * tool's on a comparison) */
        const int bm = ds_map_metric_compares(m) ? (int)DS_MODEL_TOOL : (int)refs[k].model;
        p->has_readoff |= m == DS_MAP_ROP_AT_WOB || m == DS_MAP_ROP_GAIN;
        p->has_gain |= ds_map_metric_is_gain(m);
        p->has_zero |= m == DS_MAP_GROWTH && map.kind == DS_COLORMAP_COOLWARM;
        if (m != DS_MAP_GROWTH && m != DS_MAP_UNSTABLE)
            for (int l = 0; l < p->n_bound[bm]; l++) {
                p->has_boundary = 1;
                ds_series_style bs = ds_series_style_default(6);
                bs.line = DS_PLOT_DASHED;
                bs.width = 1.6f;
                bs.color = ds_rgb_hex(0xffffff, 1.0f);
                ds_panel_series(pn, l == 0 ? "growth = 0: nominal drilling stable/unstable" : NULL,
                                ds_xy_strided(p->bxy[bm][l], p->bxy[bm][l] + 1,
                                              (size_t)p->bn[bm][l], 2 * sizeof(double), 1.0, 1.0),
                                &bs);
            }
        if (p->n_marks > 0) {
            ds_series_style ms = ds_series_style_default(6);
            ms.line = DS_PLOT_NO_LINE;
            ms.marker = DS_MARKER_DIAMOND;
            ms.marker_size = 10.0f;
            ms.color = ds_rgb_hex(0xffffff, 1.0f);
            ds_series_style inner = ms;
            inner.marker_size = 6.0f;
            inner.color = ds_rgb_hex(0x000000, 1.0f);
            ds_panel_series(pn, NULL, ds_xy_arrays(p->mark_x, p->mark_y, (size_t)p->n_marks), &ms);
            ds_panel_series(pn, p->mark_label,
                            ds_xy_arrays(p->mark_x, p->mark_y, (size_t)p->n_marks), &inner);
        }
        ds_panel_legend(pn, DS_LEGEND_ABOVE);
    }
    if (rc != DS_OK) {
        ds_map_plot_free(p);
        return rc;
    }
    *out = p;
    return DS_OK;
}

void ds_map_plot_note(const ds_map_plot *const *plots, int n, char *buf, size_t size) {
    ds_map_plot any = {0};
    for (int k = 0; k < n; k++) {
        any.has_failed |= plots[k]->has_failed;
        any.has_unsettled |= plots[k]->has_unsettled;
        any.has_readoff |= plots[k]->has_readoff;
        any.has_boundary |= plots[k]->has_boundary;
        any.has_gain |= plots[k]->has_gain;
        any.has_zero |= plots[k]->has_zero;
        any.n_marks += plots[k]->n_marks;
    }
    const char *part[6];
    int np = 0;
    if (any.has_failed)
        part[np++] = any.has_readoff ? "hatched: no value (a run failed, or the V_0 sweep never "
                                       "reaches the target WOB)"
                                     : "hatched: no value (the run failed)";
    if (any.has_unsettled)
        part[np++] = "dots: not settled (the averaging window's halves disagree)";
    if (any.has_boundary) part[np++] = "dashed white: growth = 0 of nominal drilling";
    if (any.n_marks) part[np++] = "diamonds: the marked scenarios";
    if (any.has_gain) part[np++] = "bold: gain = 1";
    if (any.has_zero) part[np++] = "bold: growth = 0";
    size_t used = 0;
    buf[0] = '\0';
    for (int k = 0; k < np && used < size; k++) {
        int w = snprintf(buf + used, size - used, "%s%s", k ? "; " : "", part[k]);
        if (w < 0) break;
        used += (size_t)w;
    }
    if (used && used < size) used += (size_t)snprintf(buf + used, size - used, ".");
    if (buf[0] >= 'a' && buf[0] <= 'z') buf[0] = (char)(buf[0] - 'a' + 'A');
    /* the approximations that changed the numbers, each once */
    char approx[2][320] = {"", ""};
    for (int k = 0; k < n && used < size; k++) {
        ds_map_approximations(plots[k]->map, approx[k % 2], sizeof approx[0]);
        if (!approx[k % 2][0] || (k && strcmp(approx[0], approx[1]) == 0)) continue;
        int w = snprintf(buf + used, size - used, "%s%s", used ? " " : "", approx[k % 2]);
        if (w > 0) used += (size_t)w;
    }
}

/* ---- summaries ------------------------------------------------------------------ */

void ds_map_summarize(const ds_map_result *r, ds_map_metric m, ds_model_kind model,
                      double threshold, ds_map_summary *out) {
    const ds_map_spec *s = ds_map_spec_of(r);
    memset(out, 0, sizeof *out);
    out->min = out->above_x_lo = HUGE_VAL;
    out->max = out->above_x_hi = -HUGE_VAL;
    for (int j = 0; j < s->y.n; j++)
        for (int i = 0; i < s->x.n; i++) {
            double ci;
            ds_map_status st;
            const double v = ds_map_value(r, m, model, i, j, &ci, &st, NULL);
            out->cells++;
            if (!isfinite(v)) {
                out->failed++;
                continue;
            }
            out->valued++;
            out->not_settled += st == DS_MAP_NOT_SETTLED;
            const double x = ds_map_axis_display(&s->x, ds_map_x(r, i));
            const double y = ds_map_axis_display(&s->y, ds_map_y(r, j));
            if (v > threshold) {
                out->above++;
                out->above_x_lo = fmin(out->above_x_lo, x);
                out->above_x_hi = fmax(out->above_x_hi, x);
            }
            if (v < out->min) {
                out->min = v;
                out->min_x = x;
                out->min_y = y;
            }
            if (v > out->max) {
                out->max = v;
                out->max_x = x;
                out->max_y = y;
            }
        }
    if (!out->valued) out->min = out->max = (double)NAN;
    if (!out->above) out->above_x_lo = out->above_x_hi = (double)NAN;
}

/* The index of the axis point nearest to v (SI). */
static int nearest_point(const ds_map_axis *a, const double *values, int n, double v) {
    int best = 0;
    double gap = HUGE_VAL;
    for (int k = 0; k < n; k++) {
        const double d = a->log ? fabs(log10(values[k]) - log10(v)) : fabs(values[k] - v);
        if (d < gap) {
            gap = d;
            best = k;
        }
    }
    return best;
}

double ds_map_value_near(const ds_map_result *r, ds_map_metric m, ds_model_kind model, double x,
                         double y, ds_map_status *status) {
    const ds_map_spec *s = ds_map_spec_of(r);
    double xs[DS_MAP_MAX_POINTS], ys[DS_MAP_MAX_POINTS];
    for (int i = 0; i < s->x.n; i++) xs[i] = ds_map_x(r, i);
    for (int j = 0; j < s->y.n; j++) ys[j] = ds_map_y(r, j);
    double ci;
    return ds_map_value(r, m, model, nearest_point(&s->x, xs, s->x.n, x),
                        nearest_point(&s->y, ys, s->y.n, y), &ci, status, NULL);
}

/* ---- the map's own files ------------------------------------------------------- */

/* Rows and columns of a figure for n panels: at most 3 columns. */
static void grid_for(int n, int *rows, int *cols) {
    *cols = n <= 3 ? n : (n == 4 ? 2 : 3);
    *rows = (n + *cols - 1) / *cols;
}

int ds_map_write_png(const ds_map_result *r, const char *path, ds_plot_renderer *renderer,
                     ds_error *err) {
    const ds_map_spec *s = ds_map_spec_of(r);
    int rows, cols;
    grid_for(ds_map_panel_count(r), &rows, &cols);
    ds_figure *fig = NULL;
    ds_map_plot *mp = NULL;
    ds_plot_renderer *own = NULL;
    int rc = ds_figure_create(s->width, s->height, rows, cols, &fig, err);
    if (rc == DS_OK) rc = ds_map_plot_create(r, fig, 0, NULL, &mp, err);
    if (rc == DS_OK) {
        char title[1024], words[512];
        if (s->description[0])
            snprintf(words, sizeof words, "%s", s->description);
        else
            snprintf(words, sizeof words, "%s%s%s over %s and %s, from scenario %s",
                     strcmp(s->name, "map") ? "map " : "", strcmp(s->name, "map") ? s->name : "",
                     strcmp(s->name, "map") ? ":" : "the map", s->x.key, s->y.key, s->scenario);
        literal(words, title, sizeof title);
        ds_figure_title(fig, title);
        char note[1024];
        const ds_map_plot *const plots[1] = {mp};
        ds_map_plot_note(plots, 1, note, sizeof note);
        ds_figure_note(fig, note);
        /* empty panels of the last row: nothing in them */
        for (int k = ds_map_panel_count(r); k < rows * cols; k++)
            ds_panel_letter(ds_figure_panel(fig, k), NULL);
        if (!renderer)
            rc =
                ds_plot_renderer_create(s->width, s->height, ds_batch_default_threads(), &own, err);
        if (rc == DS_OK) {
            ds_png_options po = ds_png_options_default();
            po.title = s->name;
            rc = ds_figures_write_png(renderer ? renderer : own, fig, path, &po, err);
        }
    }
    ds_plot_renderer_free(own);
    ds_map_plot_free(mp);
    ds_figure_free(fig);
    return rc;
}

/* The CSV cell of a value: empty when there is none. */
static void csv_number(FILE *fp, double v) {
    if (isfinite(v)) fprintf(fp, "%.10g", v);
}

/* A text cell: no commas, quotes or line breaks in the project's own texts
 * except run messages, which are quoted. */
static void csv_text(FILE *fp, const char *s) {
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s == '\n' ? ' ' : *s, fp);
    }
    fputc('"', fp);
}

int ds_map_write_csv(const ds_map_result *r, const char *path, ds_error *err) {
    const ds_map_spec *s = ds_map_spec_of(r);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    fprintf(fp, "%s [%s],%s [%s],model", s->x.key, s->x.unit, s->y.key, s->y.unit);
    for (int k = 0; k < s->n_metrics; k++) {
        const char *n = ds_map_metric_name(s->metrics[k]);
        fprintf(fp, ",%s,%s_ci95,%s_status", n, n, n);
    }
    char approx[320];
    ds_map_approximations(r, approx, sizeof approx);
    fprintf(fp, ",reason%s\n", approx[0] ? ",approximation" : "");
    /* one row per cell and model; the comparisons on the tool's rows */
    static const char *const MODEL[2] = {"benchmark", "tool"};
    for (int j = 0; j < s->y.n; j++)
        for (int i = 0; i < s->x.n; i++)
            for (int m = 0; m < 2; m++) {
                if (!(s->models & (m == 0 ? DS_MAP_BENCHMARK : DS_MAP_TOOL))) continue;
                fprintf(fp, "%.10g,%.10g,%s", ds_map_axis_display(&s->x, ds_map_x(r, i)),
                        ds_map_axis_display(&s->y, ds_map_y(r, j)), MODEL[m]);
                const char *why = "";
                for (int k = 0; k < s->n_metrics; k++) {
                    const ds_map_metric mt = s->metrics[k];
                    fputc(',', fp);
                    if (ds_map_metric_compares(mt) && m != DS_MODEL_TOOL) {
                        fputs(",,", fp);
                        continue;
                    }
                    double ci;
                    ds_map_status st;
                    const char *reason;
                    const double v = ds_map_value(r, mt, (ds_model_kind)m, i, j, &ci, &st, &reason);
                    csv_number(fp, v);
                    fputc(',', fp);
                    csv_number(fp, ci);
                    fprintf(fp, ",%s", ds_map_status_name(st));
                    if (reason[0] && !why[0]) why = reason;
                }
                fputc(',', fp);
                csv_text(fp, why);
                if (approx[0]) {
                    char cell[128];
                    ds_map_cell_approximation(r, (ds_model_kind)m, i, j, cell, sizeof cell);
                    fputc(',', fp);
                    csv_text(fp, cell);
                }
                fputc('\n', fp);
            }
    return ds_afile_commit(&f, err);
}

static void axis_json(ds_json *j, const char *name, const ds_map_axis *a, const ds_map_result *r,
                      int is_x) {
    ds_json_begin_object(j, name);
    ds_json_string(j, "key", a->key);
    ds_json_string(j, "unit", a->unit);
    ds_json_bool(j, "log", a->log);
    ds_json_begin_array(j, "values");
    for (int i = 0; i < a->n; i++)
        ds_json_number_digits(j, NULL,
                              ds_map_axis_display(a, is_x ? ds_map_x(r, i) : ds_map_y(r, i)), 15);
    ds_json_end_array(j);
    ds_json_begin_array(j, "values_si");
    for (int i = 0; i < a->n; i++) ds_json_number(j, NULL, is_x ? ds_map_x(r, i) : ds_map_y(r, i));
    ds_json_end_array(j);
    ds_json_end_object(j);
}

int ds_map_write_json(const ds_map_result *r, const char *config_name, const char *path,
                      ds_error *err) {
    const ds_map_spec *s = ds_map_spec_of(r);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    ds_json j;
    ds_json_init(&j, f.fp);
    ds_json_begin_object(&j, NULL);
    ds_json_string(&j, "software", "drillscope " DRILLSCOPE_VERSION);
    ds_json_string(&j, "config", config_name);
    ds_json_string(&j, "map", s->name);
    ds_json_string(&j, "description", s->description);
    ds_json_string(&j, "scenario", s->scenario);
    axis_json(&j, "x", &s->x, r, 1);
    axis_json(&j, "y", &s->y, r, 0);
    ds_json_begin_array(&j, "models");
    if (s->models & DS_MAP_BENCHMARK) ds_json_string(&j, NULL, "benchmark");
    if (s->models & DS_MAP_TOOL) ds_json_string(&j, NULL, "tool");
    ds_json_end_array(&j);
    ds_json_begin_array(&j, "metrics");
    for (int k = 0; k < s->n_metrics; k++)
        ds_json_string(&j, NULL, ds_map_metric_name(s->metrics[k]));
    ds_json_end_array(&j);
    ds_map_counts counts;
    ds_map_counts_of(r, &counts);
    ds_json_integer(&j, "simulations", counts.simulations);
    ds_json_integer(&j, "shared_runs", counts.shared);
    ds_json_integer(&j, "failed", counts.failed);
    ds_json_integer(&j, "not_settled", counts.not_settled);
    ds_json_integer(&j, "not_reached", counts.not_reached);
    char approx[320];
    ds_map_approximations(r, approx, sizeof approx);
    if (approx[0]) {
        ds_json_begin_object(&j, "approximations");
        ds_json_string(&j, "note", approx);
        if (s->early_stop) {
            ds_json_begin_object(&j, "early_stop");
            ds_json_number(&j, "tolerance", s->early_stop_tolerance);
            ds_json_number(&j, "min_window_s", s->early_stop_min_window);
            ds_json_end_object(&j);
        }
        if (s->warm_start) {
            ds_json_begin_object(&j, "warm_start");
            ds_json_number(&j, "transient_s", s->warm_start_transient);
            ds_json_end_object(&j);
        }
        ds_json_end_object(&j);
    }
    ds_json_begin_array(&j, "cells");
    static const char *const MODEL[2] = {"benchmark", "tool"};
    for (int jy = 0; jy < s->y.n; jy++)
        for (int i = 0; i < s->x.n; i++)
            for (int m = 0; m < 2; m++) {
                if (!(s->models & (m == 0 ? DS_MAP_BENCHMARK : DS_MAP_TOOL))) continue;
                ds_json_begin_object(&j, NULL);
                ds_json_number(&j, "x_si", ds_map_x(r, i));
                ds_json_number(&j, "y_si", ds_map_y(r, jy));
                ds_json_string(&j, "model", MODEL[m]);
                ds_map_status worst = DS_MAP_OK;
                const char *why = "";
                for (int k = 0; k < s->n_metrics; k++) {
                    const ds_map_metric mt = s->metrics[k];
                    if (ds_map_metric_compares(mt) && m != DS_MODEL_TOOL) continue;
                    double ci;
                    ds_map_status st;
                    const char *reason;
                    const double v =
                        ds_map_value(r, mt, (ds_model_kind)m, i, jy, &ci, &st, &reason);
                    char key[96];
                    ds_json_number(&j, ds_map_metric_name(mt), v);
                    snprintf(key, sizeof key, "%s_ci95", ds_map_metric_name(mt));
                    ds_json_number(&j, key, ci);
                    snprintf(key, sizeof key, "%s_status", ds_map_metric_name(mt));
                    ds_json_string(&j, key, ds_map_status_name(st));
                    if (st > worst) worst = st;
                    if (reason[0] && !why[0]) why = reason;
                }
                ds_json_string(&j, "status", ds_map_status_name(worst));
                ds_json_string(&j, "reason", why);
                if (approx[0]) {
                    char cell[128];
                    ds_map_cell_approximation(r, (ds_model_kind)m, i, jy, cell, sizeof cell);
                    ds_json_string(&j, "approximation", cell);
                }
                ds_json_end_object(&j);
            }
    ds_json_end_array(&j);
    /* measurements last, on their own: the only member that differs between identical runs */
    ds_json_begin_object(&j, "timings_s");
    ds_json_number(&j, "total", counts.seconds);
    ds_json_end_object(&j);
    ds_json_end_object(&j);
    return ds_afile_commit(&f, err);
}

int ds_map_write_long_csv(const ds_map_result *const *maps, int n, const char *path,
                          ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    fprintf(fp, "map,x_key,x,x_unit,y_key,y,y_unit,model,metric,value,ci95,status,reason\n");
    static const char *const MODEL[2] = {"benchmark", "tool"};
    for (int k = 0; k < n; k++) {
        const ds_map_result *r = maps[k];
        const ds_map_spec *s = ds_map_spec_of(r);
        panel_ref refs[2 * DS_MAP_MAX_METRICS];
        const int np = panels_of(r, refs);
        for (int p = 0; p < np; p++)
            for (int j = 0; j < s->y.n; j++)
                for (int i = 0; i < s->x.n; i++) {
                    double ci;
                    ds_map_status st;
                    const char *reason;
                    const double v =
                        ds_map_value(r, refs[p].metric, refs[p].model, i, j, &ci, &st, &reason);
                    fprintf(fp, "%s,%s,%.10g,%s,%s,%.10g,%s,%s,%s,", s->name, s->x.key,
                            ds_map_axis_display(&s->x, ds_map_x(r, i)), s->x.unit, s->y.key,
                            ds_map_axis_display(&s->y, ds_map_y(r, j)), s->y.unit,
                            ds_map_metric_compares(refs[p].metric) ? "tool/benchmark"
                                                                   : MODEL[refs[p].model],
                            ds_map_metric_name(refs[p].metric));
                    csv_number(fp, v);
                    fputc(',', fp);
                    csv_number(fp, ci);
                    fprintf(fp, ",%s,", ds_map_status_name(st));
                    csv_text(fp, reason);
                    fputc('\n', fp);
                }
    }
    return ds_afile_commit(&f, err);
}

int ds_map_write(const ds_map_result *r, const char *config_name, const char *dir,
                 ds_plot_renderer *renderer, ds_error *err) {
    const ds_map_spec *s = ds_map_spec_of(r);
    char path[4096];
    int rc = ds_path_printf(path, sizeof path, err, "%s/%s.csv", dir, s->name);
    if (rc == DS_OK) rc = ds_map_write_csv(r, path, err);
    if (rc == DS_OK) rc = ds_path_printf(path, sizeof path, err, "%s/%s.json", dir, s->name);
    if (rc == DS_OK) rc = ds_map_write_json(r, config_name, path, err);
    if (rc == DS_OK) rc = ds_path_printf(path, sizeof path, err, "%s/%s.png", dir, s->name);
    if (rc == DS_OK) rc = ds_map_write_png(r, path, renderer, err);
    return rc;
}
