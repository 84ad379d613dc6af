/* ds_plot: figures, panels, layout from font metrics, drawing.  Dense series
 * are drawn from their column spans straight into the canvas's image; the
 * rest through ds_canvas. */
#include "ds_plot.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ds_colormap.h"
#include "ds_contour.h"
#include "raster.h"

/* ---- style (pixels at scale 1) ------------------------------------------- */

#define INK 0x222222u   /* text */
#define FRAME 0x404040u /* axes frame and ticks */
#define GRID 0xe3e3e3u  /* grid lines */
#define LEGEND_EDGE 0xc8c8c8u
#define NOTE_INK 0x555555u

static const float TICK_FONT = 12.0f, LABEL_FONT = 13.0f, TITLE_FONT = 14.0f;
static const float FIG_TITLE_FONT = 16.5f, LEGEND_FONT = 12.0f, NOTE_FONT = 11.5f;
static const float TICK_LEN = 5.0f, GAP = 4.0f, PAD = 10.0f;
static const float LEGEND_SAMPLE = 26.0f; /* length of a legend's line sample */
/* widest line [px] drawn from column spans (a pixel sees one column either side) */
static const float DENSE_MAX_WIDTH = 3.0f;

/* ---- ticks --------------------------------------------------------------- */

static double pow10i(int e) { return pow(10.0, (double)e); }

/* The 1-2-5 step whose tick count over `span` is closest to target. */
static double nice_step(double span, int target) {
    double raw = span / target;
    int e = (int)floor(log10(raw));
    double best = 0, best_err = DBL_MAX;
    for (int de = -1; de <= 1; de++) {
        static const double m[3] = {1, 2, 5};
        for (int k = 0; k < 3; k++) {
            double s = m[k] * pow10i(e + de);
            double n = floor(span / s) + 1;
            double d = fabs(n - (target + 1));
            if (d < best_err - 1e-9) {
                best_err = d;
                best = s;
            }
        }
    }
    return best;
}

int ds_plot_ticks(double lo, double hi, int target, ds_ticks *out) {
    memset(out, 0, sizeof *out);
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    if (!isfinite(lo) || !isfinite(hi) || !(hi - lo > 0) || !isfinite(hi - lo)) return DS_ERR_RANGE;
    /* a span below the double resolution of its values cannot be labelled */
    double mag = fmax(fabs(lo), fabs(hi));
    if (hi - lo < mag * 1e-12) return DS_ERR_RANGE;
    if (target < 2) target = 2;
    if (target > DS_TICKS_MAX / 2) target = DS_TICKS_MAX / 2;
    double span = hi - lo;
    double step = nice_step(span, target);
    double tol = step * 1e-9;
    double k0 = ceil((lo - tol) / step), k1 = floor((hi + tol) / step);
    while (k1 - k0 + 1 > DS_TICKS_MAX) { /* can only happen through rounding */
        step *= 2;
        k0 = ceil((lo - tol) / step);
        k1 = floor((hi + tol) / step);
    }
    out->step = step;
    out->first = k0 * step;
    out->count = (int)(k1 - k0 + 1);
    int e = (int)floor(log10(step) + 1e-9);
    double top = fmax(fabs(k0 * step), fabs(k1 * step));
    out->sci = top >= 1e5 || top < 1e-3;
    out->decimals = e < 0 ? -e : 0;
    return DS_OK;
}

/* The k-th value of ..., 0.5, 1, 2, 5, 10, ... (k = 0: 1). */
static const double M125[3] = {1, 2, 5};
static double value_125(long k) {
    long e = k >= 0 ? k / 3 : -((-k + 2) / 3);
    return M125[k - 3 * e] * pow10i((int)e);
}

int ds_plot_log_ticks(double lo, double hi, int target, ds_ticks *out) {
    memset(out, 0, sizeof *out);
    if (lo > hi) {
        double t = lo;
        lo = hi;
        hi = t;
    }
    if (!(lo > 0) || !isfinite(hi) || !(hi > lo * (1 + 1e-12))) return DS_ERR_RANGE;
    if (target < 2) target = 2;
    if (target > DS_TICKS_MAX / 2) target = DS_TICKS_MAX / 2;
    const double l0 = log10(lo), l1 = log10(hi), tol = 1e-9;
    /* 1-2-5 x 10^k inside [lo, hi] */
    long k0 = 3 * (long)floor(l0) - 3, k1;
    while (value_125(k0) < lo * (1 - tol)) k0++;
    for (k1 = k0; value_125(k1 + 1) <= hi * (1 + tol) && k1 - k0 < 3 * DS_TICKS_MAX; k1++) {
    }
    const long n125 = value_125(k1) <= hi * (1 + tol) ? k1 - k0 + 1 : 0;
    const double d0 = ceil(l0 - tol), d1 = floor(l1 + tol);
    const double decades = d1 - d0 + 1;
    double top = hi, bottom = lo;
    if (n125 >= 3 && n125 <= target + 2) {
        out->log = 2;
        out->first = (double)k0;
        out->step = 1;
        out->count = (int)n125;
        top = value_125(k1);
        bottom = value_125(k0);
    } else if (decades >= 2) {
        static const double steps[] = {1, 2, 3, 5, 10, 20, 30, 50, 100};
        double st = 1;
        for (size_t k = 0; k < sizeof steps / sizeof steps[0]; k++) {
            st = steps[k];
            if (floor(d1 / st) - ceil(d0 / st) + 1 <= target + 1) break;
        }
        const double a = ceil(d0 / st) * st, b = floor(d1 / st) * st;
        out->log = 1;
        out->first = a;
        out->step = st;
        out->count = (int)((b - a) / st + 0.5) + 1;
        top = pow10i((int)b);
        bottom = pow10i((int)a);
    } else {
        return ds_plot_ticks(lo, hi, target, out);
    }
    out->sci = top >= 1e5 || bottom < 1e-3;
    return DS_OK;
}

double ds_plot_tick_value(const ds_ticks *t, int i) {
    if (t->log == 1) return pow10i((int)(t->first + i * t->step));
    if (t->log == 2) return value_125((long)t->first + i);
    double k = floor(t->first / t->step + 0.5) + i;
    double v = k * t->step;
    return k == 0 ? 0.0 : v;
}

/* A log tick's label: m\times10^{e} with m = 1, 2 or 5 (10^{e} for 1), or
 * the plain number. */
static void log_tick_label(const ds_ticks *t, double v, char *buf, size_t size) {
    const int e = (int)floor(log10(v) + 1e-9);
    const int m = (int)(v / pow10i(e) + 0.5);
    if (t->sci) {
        if (m == 1)
            snprintf(buf, size, "10^{%d}", e);
        else
            snprintf(buf, size, "%d\\times10^{%d}", m, e);
        return;
    }
    snprintf(buf, size, "%.*f", e < 0 ? -e : 0, v);
}

void ds_plot_tick_label(const ds_ticks *t, int i, char *buf, size_t size) {
    if (size == 0) return;
    double v = ds_plot_tick_value(t, i);
    if (t->log) {
        log_tick_label(t, v, buf, size);
        return;
    }
    if (v == 0.0) {
        snprintf(buf, size, "0");
        return;
    }
    if (!t->sci) {
        snprintf(buf, size, "%.*f", t->decimals, v);
        return;
    }
    int e = (int)floor(log10(fabs(v)) + 1e-9);
    double m = v / pow10i(e);
    /* mantissa digits: enough for the step at this exponent */
    int se = (int)floor(log10(t->step) + 1e-9);
    int d = e - se;
    if (d < 0) d = 0;
    if (d > 6) d = 6;
    char mant[32];
    snprintf(mant, sizeof mant, "%.*f", d, m);
    /* 1\times10^{5} reads better as 10^{5} */
    if (strcmp(mant, "1") == 0)
        snprintf(buf, size, "10^{%d}", e);
    else if (strcmp(mant, "-1") == 0)
        snprintf(buf, size, "-10^{%d}", e);
    else
        snprintf(buf, size, "%s\\times10^{%d}", mant, e);
}

/* ---- min/max per pixel column ------------------------------------------- */

/* Written as selects so they compile to minss/maxss: noisy data would
 * mispredict branches. */
static void extend(float *lo, float *hi, int c, double v) {
    float f = (float)v;
    lo[c] = f < lo[c] ? f : lo[c];
    hi[c] = f > hi[c] ? f : hi[c];
}

static void merge_run(float *lo, float *hi, int c, float run_lo, float run_hi) {
    lo[c] = run_lo < lo[c] ? run_lo : lo[c];
    hi[c] = run_hi > hi[c] ? run_hi : hi[c];
}

/* One segment in column space (u in columns, v already mapped). */
static void span_segment(float *lo, float *hi, int cols, double u0, double v0, double u1,
                         double v1) {
    if (u0 > u1) {
        double t = u0;
        u0 = u1;
        u1 = t;
        t = v0;
        v0 = v1;
        v1 = t;
    }
    if (u1 < 0 || u0 >= cols) return;
    double du = u1 - u0, dv = v1 - v0;
    double a = u0, b = u1, va = v0, vb = v1;
    if (du > 0) {
        if (a < 0) {
            va = v0 + dv * (0 - u0) / du;
            a = 0;
        }
        if (b > cols) {
            vb = v0 + dv * (cols - u0) / du;
            b = cols;
        }
    }
    int c0 = (int)floor(a), c1 = (int)floor(b);
    if (c1 >= cols) c1 = cols - 1;
    if (c0 >= cols) c0 = cols - 1;
    extend(lo, hi, c0, va);
    extend(lo, hi, c1, vb);
    for (int c = c0; c < c1; c++) { /* the line's height at each inner column edge */
        double v = v0 + dv * ((c + 1) - u0) / du;
        extend(lo, hi, c, v);
        extend(lo, hi, c + 1, v);
    }
}

/* An axis coordinate: the value, or on a log axis its log10 (NaN for a
 * value <= 0, which then drops out like any non-finite point). */
static double axis_u(int log, double v) {
    if (!log) return v;
    return v > 0 ? log10(v) : (double)NAN;
}
static double axis_v(int log, double u) { return log ? pow(10.0, u) : u; }

/* Columns from u = (X - ua) * ku, values v = Y*kv + bv, where X and Y are
 * the axis coordinates of x*xs and y*ys.  Returns 1 if the x values never
 * decrease. */
static int column_ranges(const ds_xy *d, int xlog, int ylog, double ua, double ku, double kv,
                         double bv, int cols, float *lo, float *hi) {
    for (int c = 0; c < cols; c++) {
        lo[c] = INFINITY;
        hi[c] = -INFINITY;
    }
    size_t stride = d->stride ? d->stride : sizeof(double);
    const char *px = (const char *)d->x, *py = (const char *)d->y;
    double pu = 0, pv = 0, last_x = -HUGE_VAL;
    int have = 0, monotonic = 1, alone = 0;
    /* dense data: most segments start and end in one column.  A run of them
     * is reduced in registers and merged into lo/hi when the column changes
     * (min/max merge in any order, so the other segments need not wait). */
    int run_c = -1;
    float run_lo = 0, run_hi = 0;
    for (size_t i = 0; i < d->n; i++) {
        double x, y;
        memcpy(&x, px + i * stride, sizeof x);
        memcpy(&y, py + i * stride, sizeof y);
        x *= d->x_scale;
        y *= d->y_scale;
        if (xlog) x = axis_u(1, x);
        if (ylog) y = axis_u(1, y);
        if (!isfinite(x) || !isfinite(y)) {
            if (alone && pu >= 0 && pu < cols) extend(lo, hi, (int)pu, pv);
            have = alone = 0;
            continue;
        }
        if (x < last_x) monotonic = 0;
        last_x = x;
        double u = (x - ua) * ku, v = y * kv + bv;
        if (have && u >= 0 && pu >= 0 && u < cols && (int)u == (int)pu) {
            if ((int)u != run_c) {
                if (run_c >= 0) merge_run(lo, hi, run_c, run_lo, run_hi);
                run_c = (int)u;
                run_lo = run_hi = (float)pv;
            }
            float f = (float)v;
            run_lo = f < run_lo ? f : run_lo;
            run_hi = f > run_hi ? f : run_hi;
            alone = 0;
            /* the points that follow in this column, without the tests
             * above: u in [run_c, run_c + 1) is (int)u == run_c for u >= 0
             * and fails for NaN; anything else goes back to the loop */
            const double ulo = run_c, uhi = run_c + 1.0;
            while (i + 1 < d->n) {
                double x1, y1;
                memcpy(&x1, px + (i + 1) * stride, sizeof x1);
                memcpy(&y1, py + (i + 1) * stride, sizeof y1);
                x1 *= d->x_scale;
                y1 *= d->y_scale;
                if (xlog) x1 = axis_u(1, x1);
                if (ylog) y1 = axis_u(1, y1);
                const double u1 = (x1 - ua) * ku;
                if (!(u1 >= ulo && u1 < uhi) || !isfinite(y1) || x1 < last_x) break;
                const double v1 = y1 * kv + bv;
                f = (float)v1;
                run_lo = f < run_lo ? f : run_lo;
                run_hi = f > run_hi ? f : run_hi;
                last_x = x1;
                u = u1;
                v = v1;
                i++;
            }
        } else if (have) {
            span_segment(lo, hi, cols, pu, pv, u, v);
            alone = 0;
        } else {
            alone = 1;
        }
        pu = u;
        pv = v;
        have = 1;
    }
    if (alone && pu >= 0 && pu < cols) extend(lo, hi, (int)pu, pv);
    if (run_c >= 0) merge_run(lo, hi, run_c, run_lo, run_hi);
    return monotonic;
}

void ds_plot_column_ranges(const double *x, const double *y, size_t n, size_t stride, double x0,
                           double x1, int cols, float *lo, float *hi) {
    if (cols < 1) return;
    ds_xy d = ds_xy_strided(x, y, n, stride, 1, 1);
    double ku = x1 != x0 ? cols / (x1 - x0) : 0;
    column_ranges(&d, 0, 0, x0, ku, 1, 0, cols, lo, hi);
}

/* ---- figure model -------------------------------------------------------- */

typedef struct series {
    char *label;
    ds_xy d;
    ds_series_style st;
    const double *yerr; /* error bar half-widths at d's stride and y scale; NULL: none */
    /* layout results */
    int dense;      /* drawn from its column spans */
    float *lo, *hi; /* pixel spans per plot column (top-down y) */
    int cols;
} series;

typedef struct hline {
    double y;
    char *label;
    ds_series_style st;
} hline;

typedef struct shade {
    double x0, x1;
    ds_rgba color;
    char *label; /* shared with the first shade of the same label: owner flag below */
    int owns_label, legend;
} shade;

typedef struct annot {
    char *text;
    double x, y, tx, ty;
    int arrow;
} annot;

/* The panel's field, its colours and its contour lines. */
typedef struct heatmap {
    ds_field f;
    ds_colormap map;
    char *bar_label, *failed_label, *unsettled_label;
    int failed_default, unsettled_default; /* labels not set: use the defaults */
    double *levels;
    int n_levels, contours;
    double bold;
    ds_contour_lines_style cst;
    /* layout */
    double *ex, *ey; /* cell edges in axis coordinates, nx + 1 and ny + 1 */
    int has_failed, has_unsettled;
} heatmap;

enum { LEGEND_SERIES, LEGEND_HLINE, LEGEND_SHADE, LEGEND_FAILED, LEGEND_UNSETTLED };

typedef struct legend_entry {
    int kind; /* LEGEND_* */
    int index;
    float label_w;
} legend_entry;

struct ds_panel {
    ds_figure *fig;
    char *letter, *title, *xlabel, *ylabel, *cursor_label;
    double xr[2], yr[2];
    int xtick_labels;
    ds_legend_pos legend;
    series *s;
    int ns, cap_s;
    hline *h;
    int nh, cap_h;
    shade *sh;
    int nsh, cap_sh;
    annot *a;
    int na, cap_a;
    double cursor;
    int xlog, ylog;
    heatmap *heat; /* NULL: none */
    /* layout */
    ds_panel_layout lay;
    ds_legend_pos legend_used;
    legend_entry *le;
    int nle, cap_le;
    float left, right, top, bottom; /* margins [px] */
    float ytick_w, ctick_w;
    int legend_row;     /* a heatmap's legend has a row of its own under the title */
    float header_extra; /* how much higher than usual the title sits (row alignment) */
};

struct ds_figure {
    int w, h, rows, cols;
    float scale;
    float text_scale; /* fonts only, on top of scale */
    int on_white;     /* ds_figure_on_white: the target is white already */
    char *title, *note;
    ds_panel *p;
    int np;
    ds_error error; /* sticky */
};

static void fig_fail(ds_figure *f, const char *what) {
    if (f->error.code == DS_OK)
        ds_error_set(&f->error, DS_ERR_NOMEM, "plot: out of memory %s", what);
}

static void set_str(ds_figure *f, char **dst, const char *src) {
    free(*dst);
    *dst = NULL;
    if (!src || !*src) return;
    size_t n = strlen(src) + 1;
    *dst = malloc(n);
    if (!*dst) {
        fig_fail(f, "for a label");
        return;
    }
    memcpy(*dst, src, n);
}

/* Makes room for one more element; 0 (sticky error) on failure. */
static int room(ds_figure *f, void **arr, int *cap, int n, size_t elem) {
    if (n < *cap) return 1;
    int nc = *cap ? *cap * 2 : 8;
    void *q = realloc(*arr, (size_t)nc * elem);
    if (!q) {
        fig_fail(f, "for plot items");
        return 0;
    }
    *arr = q;
    *cap = nc;
    return 1;
}

static const unsigned int PALETTE[7] = {0x0072b2, 0xd55e00, 0x009e73, 0xcc79a7,
                                        0xe69f00, 0x56b4e9, 0x000000};

ds_rgba ds_plot_color(int index) {
    int i = index % 7;
    if (i < 0) i += 7;
    return ds_rgb_hex(PALETTE[i], 1.0f);
}

ds_series_style ds_series_style_default(int index) {
    ds_series_style s = {ds_plot_color(index), 1.5f, DS_PLOT_SOLID, -1, 7.0f, 0};
    return s;
}

ds_xy ds_xy_arrays(const double *x, const double *y, size_t n) {
    ds_xy d = {x, y, n, sizeof(double), 1, 1};
    return d;
}

ds_xy ds_xy_strided(const double *x, const double *y, size_t n, size_t stride, double x_scale,
                    double y_scale) {
    ds_xy d = {x, y, n, stride ? stride : sizeof(double), x_scale, y_scale};
    return d;
}

int ds_figure_create(int width, int height, int rows, int cols, ds_figure **out, ds_error *err) {
    *out = NULL;
    if (width < 64 || height < 64 || width > 8192 || height > 8192 || rows < 1 || cols < 1 ||
        rows > 16 || cols > 16)
        return ds_error_set(err, DS_ERR_RANGE, "plot: bad figure %dx%d px with %dx%d panels", width,
                            height, rows, cols);
    ds_figure *f = calloc(1, sizeof *f);
    if (f) f->p = calloc((size_t)(rows * cols), sizeof *f->p);
    if (!f || !f->p) {
        free(f);
        return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for a figure");
    }
    f->w = width;
    f->h = height;
    f->rows = rows;
    f->cols = cols;
    f->np = rows * cols;
    float s = fminf((float)width / 1280.0f, (float)height / 720.0f);
    f->scale = fminf(fmaxf(s, 0.75f), 3.0f);
    f->text_scale = 1.0f;
    for (int i = 0; i < f->np; i++) {
        ds_panel *p = &f->p[i];
        p->fig = f;
        p->xr[0] = p->xr[1] = p->yr[0] = p->yr[1] = (double)NAN;
        p->xtick_labels = 1;
        p->cursor = (double)NAN;
        char letter[8];
        snprintf(letter, sizeof letter, "(%c)", i < 26 ? 'a' + i : '?');
        set_str(f, &p->letter, letter);
    }
    *out = f;
    return DS_OK;
}

static void panel_free(ds_panel *p) {
    free(p->letter);
    free(p->title);
    free(p->xlabel);
    free(p->ylabel);
    free(p->cursor_label);
    for (int i = 0; i < p->ns; i++) {
        free(p->s[i].label);
        free(p->s[i].lo);
        free(p->s[i].hi);
    }
    for (int i = 0; i < p->nh; i++) free(p->h[i].label);
    for (int i = 0; i < p->nsh; i++)
        if (p->sh[i].owns_label) free(p->sh[i].label);
    for (int i = 0; i < p->na; i++) free(p->a[i].text);
    if (p->heat) {
        free(p->heat->bar_label);
        free(p->heat->failed_label);
        free(p->heat->unsettled_label);
        free(p->heat->levels);
        free(p->heat->ex);
        free(p->heat->ey);
        free(p->heat);
    }
    free(p->s);
    free(p->h);
    free(p->sh);
    free(p->a);
    free(p->le);
}

void ds_figure_free(ds_figure *f) {
    if (!f) return;
    for (int i = 0; i < f->np; i++) panel_free(&f->p[i]);
    free(f->p);
    free(f->title);
    free(f->note);
    free(f);
}

void ds_figure_title(ds_figure *f, const char *markup) { set_str(f, &f->title, markup); }
void ds_figure_note(ds_figure *f, const char *markup) { set_str(f, &f->note, markup); }
void ds_figure_scale(ds_figure *f, float scale) {
    if (scale > 0.1f && scale < 10.0f) f->scale = scale;
}
void ds_figure_text_scale(ds_figure *f, float k) {
    if (k >= 0.25f && k <= 4.0f) f->text_scale = k;
}
void ds_figure_on_white(ds_figure *f) { f->on_white = 1; }

/* A font size in pixels: points times the figure's scale and text scale. */
static float font_px(const ds_figure *f, float points) { return points * f->scale * f->text_scale; }
int ds_figure_panel_count(const ds_figure *f) { return f->np; }
ds_panel *ds_figure_panel(ds_figure *f, int i) { return i >= 0 && i < f->np ? &f->p[i] : NULL; }

void ds_panel_letter(ds_panel *p, const char *m) { set_str(p->fig, &p->letter, m); }
void ds_panel_title(ds_panel *p, const char *m) { set_str(p->fig, &p->title, m); }
void ds_panel_xlabel(ds_panel *p, const char *m) { set_str(p->fig, &p->xlabel, m); }
void ds_panel_ylabel(ds_panel *p, const char *m) { set_str(p->fig, &p->ylabel, m); }
void ds_panel_xrange(ds_panel *p, double lo, double hi) {
    p->xr[0] = lo;
    p->xr[1] = hi;
}
void ds_panel_yrange(ds_panel *p, double lo, double hi) {
    p->yr[0] = lo;
    p->yr[1] = hi;
}
void ds_panel_xtick_labels(ds_panel *p, int show) { p->xtick_labels = show != 0; }
void ds_panel_legend(ds_panel *p, ds_legend_pos pos) { p->legend = pos; }

void ds_panel_series(ds_panel *p, const char *label, ds_xy data, const ds_series_style *style) {
    if (!room(p->fig, (void **)&p->s, &p->cap_s, p->ns, sizeof *p->s)) return;
    series *s = &p->s[p->ns];
    memset(s, 0, sizeof *s);
    s->d = data;
    if (!s->d.stride) s->d.stride = sizeof(double);
    if (s->d.x_scale == 0) s->d.x_scale = 1;
    if (s->d.y_scale == 0) s->d.y_scale = 1;
    s->st = style ? *style : ds_series_style_default(p->ns);
    set_str(p->fig, &s->label, label);
    p->ns++;
}

void ds_panel_series_errors(ds_panel *p, const double *half_widths) {
    if (p->ns > 0) p->s[p->ns - 1].yerr = half_widths;
}

void ds_panel_hline(ds_panel *p, double y, const char *label, const ds_series_style *style) {
    if (!room(p->fig, (void **)&p->h, &p->cap_h, p->nh, sizeof *p->h)) return;
    hline *h = &p->h[p->nh];
    memset(h, 0, sizeof *h);
    h->y = y;
    if (style) {
        h->st = *style;
    } else {
        h->st = ds_series_style_default(6);
        h->st.line = DS_PLOT_DASHED;
        h->st.width = 1.25f;
    }
    set_str(p->fig, &h->label, label);
    p->nh++;
}

void ds_panel_shade(ds_panel *p, double x0, double x1, ds_rgba color, const char *label) {
    if (!(x1 > x0) && !(x0 > x1)) return;
    if (!room(p->fig, (void **)&p->sh, &p->cap_sh, p->nsh, sizeof *p->sh)) return;
    shade *s = &p->sh[p->nsh];
    memset(s, 0, sizeof *s);
    s->x0 = fmin(x0, x1);
    s->x1 = fmax(x0, x1);
    s->color = color;
    if (label && *label) {
        for (int i = 0; i < p->nsh; i++)
            if (p->sh[i].label && strcmp(p->sh[i].label, label) == 0) {
                s->label = p->sh[i].label;
                break;
            }
        if (!s->label) {
            set_str(p->fig, &s->label, label);
            s->owns_label = s->legend = s->label != NULL;
        }
    }
    p->nsh++;
}

void ds_panel_annotate(ds_panel *p, const char *markup, double x, double y, double tx, double ty,
                       int arrow) {
    if (!room(p->fig, (void **)&p->a, &p->cap_a, p->na, sizeof *p->a)) return;
    annot *a = &p->a[p->na];
    memset(a, 0, sizeof *a);
    a->x = x;
    a->y = y;
    a->tx = tx;
    a->ty = ty;
    a->arrow = arrow;
    set_str(p->fig, &a->text, markup);
    p->na++;
}

void ds_panel_cursor(ds_panel *p, double x, const char *label) {
    p->cursor = x;
    set_str(p->fig, &p->cursor_label, label);
}

void ds_panel_xlog(ds_panel *p, int on) { p->xlog = on != 0; }
void ds_panel_ylog(ds_panel *p, int on) { p->ylog = on != 0; }

/* The panel's heatmap record, created on first use (NULL: out of memory). */
static heatmap *heat_of(ds_panel *p) {
    if (p->heat) return p->heat;
    p->heat = calloc(1, sizeof *p->heat);
    if (!p->heat) {
        fig_fail(p->fig, "for a heatmap");
        return NULL;
    }
    p->heat->failed_default = p->heat->unsettled_default = 1;
    p->heat->bold = (double)NAN;
    return p->heat;
}

void ds_panel_heatmap(ds_panel *p, const ds_field *field, const ds_colormap *map,
                      const char *bar_label) {
    heatmap *h = heat_of(p);
    if (!h) return;
    if (!field || !map) { /* nothing to draw: no heatmap */
        memset(&h->f, 0, sizeof h->f);
        return;
    }
    h->f = *field;
    h->map = *map;
    set_str(p->fig, &h->bar_label, bar_label);
}

void ds_panel_heatmap_labels(ds_panel *p, const char *failed, const char *unsettled) {
    heatmap *h = heat_of(p);
    if (!h) return;
    h->failed_default = failed == NULL;
    h->unsettled_default = unsettled == NULL;
    set_str(p->fig, &h->failed_label, failed);
    set_str(p->fig, &h->unsettled_label, unsettled);
}

ds_contour_lines_style ds_contour_lines_style_default(void) {
    ds_contour_lines_style s = {ds_rgb_hex(0x262626, 1), 1.0f, 2.2f, 1};
    return s;
}

void ds_panel_contours(ds_panel *p, const double *levels, int n, double bold,
                       const ds_contour_lines_style *style) {
    heatmap *h = heat_of(p);
    if (!h) return;
    free(h->levels);
    h->levels = NULL;
    h->n_levels = 0;
    if (levels && n > 0) {
        h->levels = malloc(sizeof(double) * (size_t)n);
        if (!h->levels) {
            fig_fail(p->fig, "for contour levels");
            return;
        }
        memcpy(h->levels, levels, sizeof(double) * (size_t)n);
        h->n_levels = n;
    }
    h->contours = 1;
    h->bold = bold;
    h->cst = style ? *style : ds_contour_lines_style_default();
}

/* ---- layout -------------------------------------------------------------- */

/* The colour bar: gap from the plot area and width [px at scale 1]. */
static const float BAR_GAP = 12.0f, BAR_W = 14.0f;

static float text_w(const char *m, float size) { return m ? ds_font_measure(m, size).width : 0; }

static int has_field(const ds_panel *p) {
    return p->heat && p->heat->f.z && p->heat->f.x && p->heat->f.y;
}

/* Data -> pixel on the panel's laid-out axes (NaN for <= 0 on a log axis). */
static double map_x(const ds_panel *p, double x) {
    return axis_u(p->xlog, x) * p->lay.to_px.sx + p->lay.to_px.tx;
}
static double map_y(const ds_panel *p, double y) {
    return axis_u(p->ylog, y) * p->lay.to_px.sy + p->lay.to_px.ty;
}

void ds_panel_layout_point(const ds_panel_layout *L, double x, double y, double *px, double *py) {
    *px = axis_u(L->xlog, x) * L->to_px.sx + L->to_px.tx;
    *py = axis_u(L->ylog, y) * L->to_px.sy + L->to_px.ty;
}

/* The n + 1 edges of the cells around n grid coordinates, in axis
 * coordinates: halfway between neighbours, the outer ones mirrored. */
static void cell_edges(const double *v, int n, int log, double *e) {
    const double u0 = axis_u(log, v[0]);
    if (n == 1) {
        e[0] = u0 - 0.5;
        e[1] = u0 + 0.5;
        return;
    }
    for (int i = 1; i < n; i++) e[i] = 0.5 * (axis_u(log, v[i - 1]) + axis_u(log, v[i]));
    const double un = axis_u(log, v[n - 1]);
    e[0] = u0 - (e[1] - u0);
    e[n] = un + (un - e[n - 1]);
}

/* Why grid coordinates v cannot be a heatmap axis, or NULL. */
static const char *bad_axis(const double *v, int n, int log, int *where) {
    int dir = 0;
    for (int i = 0; i < n; i++) {
        *where = i;
        if (!isfinite(axis_u(log, v[i])))
            return log ? "is not positive and finite (a log axis)" : "is not finite";
        if (i == 0) continue;
        const int d = v[i] > v[i - 1] ? 1 : v[i] < v[i - 1] ? -1 : 0;
        if (d == 0 || (dir && d != dir)) return "breaks the strictly monotone grid";
        dir = d;
    }
    return NULL;
}

/* Checks the heatmap's grid and lays out its cells. */
static int heat_prepare(ds_panel *p, int index, ds_error *err) {
    heatmap *h = p->heat;
    const ds_field *f = &h->f;
    if (f->nx < 1 || f->ny < 1 || (double)f->nx * (double)f->ny > (double)(1 << 28))
        return ds_error_set(err, DS_ERR_RANGE, "plot: panel %d: a heatmap of %d x %d points",
                            index + 1, f->nx, f->ny);
    int where = 0;
    const char *why = bad_axis(f->x, f->nx, p->xlog, &where);
    if (why)
        return ds_error_set(err, DS_ERR_RANGE, "plot: panel %d: heatmap x[%d] = %g %s", index + 1,
                            where, f->x[where], why);
    why = bad_axis(f->y, f->ny, p->ylog, &where);
    if (why)
        return ds_error_set(err, DS_ERR_RANGE, "plot: panel %d: heatmap y[%d] = %g %s", index + 1,
                            where, f->y[where], why);
    double *ex = realloc(h->ex, sizeof(double) * (size_t)(f->nx + 1));
    if (ex) h->ex = ex;
    double *ey = ex ? realloc(h->ey, sizeof(double) * (size_t)(f->ny + 1)) : NULL;
    if (ey) h->ey = ey;
    if (!ex || !ey) {
        fig_fail(p->fig, "for heatmap cells");
        return ds_error_set(err, DS_ERR_NOMEM, "%s", p->fig->error.message);
    }
    cell_edges(f->x, f->nx, p->xlog, h->ex);
    cell_edges(f->y, f->ny, p->ylog, h->ey);
    h->has_failed = h->has_unsettled = 0;
    const size_t n = (size_t)f->nx * (size_t)f->ny;
    for (size_t k = 0; f->status && k < n; k++) {
        h->has_failed |= f->status[k] == DS_CELL_FAILED;
        h->has_unsettled |= f->status[k] == DS_CELL_UNSETTLED;
    }
    return DS_OK;
}

static const char *failed_label(const heatmap *h) {
    return h->failed_default ? "failed" : h->failed_label;
}
static const char *unsettled_label(const heatmap *h) {
    return h->unsettled_default ? "not settled" : h->unsettled_label;
}

/* Extent of the panel's series, reference lines (y) and heatmap cells, in
 * axis coordinates. */
static void data_extent(const ds_panel *p, double *x0, double *x1, double *y0, double *y1) {
    *x0 = *y0 = HUGE_VAL;
    *x1 = *y1 = -HUGE_VAL;
    for (int k = 0; k < p->ns; k++) {
        const series *s = &p->s[k];
        const char *px = (const char *)s->d.x, *py = (const char *)s->d.y;
        for (size_t i = 0; i < s->d.n; i++) {
            double x, y;
            memcpy(&x, px + i * s->d.stride, sizeof x);
            memcpy(&y, py + i * s->d.stride, sizeof y);
            x = axis_u(p->xlog, x * s->d.x_scale);
            y = axis_u(p->ylog, y * s->d.y_scale);
            if (!isfinite(x) || !isfinite(y)) continue;
            if (x < *x0) *x0 = x;
            if (x > *x1) *x1 = x;
            if (y < *y0) *y0 = y;
            if (y > *y1) *y1 = y;
        }
    }
    for (int k = 0; k < p->nh; k++) {
        const double y = axis_u(p->ylog, p->h[k].y);
        if (isfinite(y)) {
            *y0 = fmin(*y0, y);
            *y1 = fmax(*y1, y);
        }
    }
    if (has_field(p)) {
        const heatmap *h = p->heat;
        *x0 = fmin(*x0, fmin(h->ex[0], h->ex[h->f.nx]));
        *x1 = fmax(*x1, fmax(h->ex[0], h->ex[h->f.nx]));
        *y0 = fmin(*y0, fmin(h->ey[0], h->ey[h->f.ny]));
        *y1 = fmax(*y1, fmax(h->ey[0], h->ey[h->f.ny]));
    }
}

/* Turns a data extent and the user's fixed ends into a drawable range. */
static void settle_range(double *lo, double *hi, const double fixed[2], double pad) {
    if (!(*lo <= *hi)) {
        *lo = 0;
        *hi = 1;
    }
    double span = *hi - *lo;
    *lo -= pad * span;
    *hi += pad * span;
    if (isfinite(fixed[0])) *lo = fixed[0];
    if (isfinite(fixed[1])) *hi = fixed[1];
    if (*lo > *hi) {
        double t = *lo;
        *lo = *hi;
        *hi = t;
    }
    double mag = fmax(fabs(*lo), fabs(*hi));
    if (!(*hi - *lo > mag * 1e-9)) { /* degenerate: open around the value */
        double d = mag > 0 ? 0.1 * mag : 1.0;
        *lo -= d;
        *hi += d;
    }
}

static float widest_tick_label(const ds_ticks *t, float size) {
    float w = 0;
    char buf[64];
    for (int i = 0; i < t->count; i++) {
        ds_plot_tick_label(t, i, buf, sizeof buf);
        w = fmaxf(w, text_w(buf, size));
    }
    return w;
}

/* Ticks for a linear or log axis `len` px long, whose labels need
 * `per_tick` px each. */
static void axis_ticks(int log, double lo, double hi, float len, float per_tick, ds_ticks *t) {
    int target = (int)(len / per_tick);
    if (target < 2) target = 2;
    if (target > 10) target = 10;
    int rc = log ? ds_plot_log_ticks(lo, hi, target, t) : ds_plot_ticks(lo, hi, target, t);
    if (rc != DS_OK) memset(t, 0, sizeof *t);
}

/* The least distance between neighbouring ticks on an axis len px long. */
static float tick_spacing(const ds_ticks *t, int log, double lo, double hi, float len) {
    if (!log) return len * (float)(t->step / (hi - lo));
    const double u0 = axis_u(1, lo), k = (double)len / (axis_u(1, hi) - u0);
    double least = HUGE_VAL;
    for (int i = 1; i < t->count; i++)
        least = fmin(least, k * (axis_u(1, ds_plot_tick_value(t, i)) -
                                 axis_u(1, ds_plot_tick_value(t, i - 1))));
    return (float)least;
}

/* x ticks whose labels do not collide: fewer ticks until they fit. */
static void x_axis_ticks(int log, double lo, double hi, float len, float font, ds_ticks *t) {
    float per = 7.0f * font;
    for (int iter = 0; iter < 8; iter++) {
        axis_ticks(log, lo, hi, len, per, t);
        if (t->count < 2) return;
        float w = widest_tick_label(t, font);
        if (w + 1.5f * font <= tick_spacing(t, log, lo, hi, len)) return;
        per *= 1.4f;
    }
}

static int header_needed(const ds_panel *p) { return p->letter || p->title; }

static void build_legend(ds_panel *p, float font) {
    p->nle = 0;
    for (int i = 0; i < p->ns; i++)
        if (p->s[i].label && room(p->fig, (void **)&p->le, &p->cap_le, p->nle, sizeof *p->le))
            p->le[p->nle++] = (legend_entry){0, i, text_w(p->s[i].label, font)};
    for (int i = 0; i < p->nh; i++)
        if (p->h[i].label && room(p->fig, (void **)&p->le, &p->cap_le, p->nle, sizeof *p->le))
            p->le[p->nle++] = (legend_entry){1, i, text_w(p->h[i].label, font)};
    for (int i = 0; i < p->nsh; i++)
        if (p->sh[i].legend && room(p->fig, (void **)&p->le, &p->cap_le, p->nle, sizeof *p->le))
            p->le[p->nle++] = (legend_entry){2, i, text_w(p->sh[i].label, font)};
    if (!has_field(p)) return;
    const heatmap *h = p->heat;
    const char *fl = failed_label(h), *ul = unsettled_label(h);
    if (h->has_failed && fl && room(p->fig, (void **)&p->le, &p->cap_le, p->nle, sizeof *p->le))
        p->le[p->nle++] = (legend_entry){LEGEND_FAILED, 0, text_w(fl, font)};
    if (h->has_unsettled && ul && room(p->fig, (void **)&p->le, &p->cap_le, p->nle, sizeof *p->le))
        p->le[p->nle++] = (legend_entry){LEGEND_UNSETTLED, 0, text_w(ul, font)};
}

/* Size of the boxed (vertical) legend. */
static void legend_box_size(const ds_panel *p, float s, float *w, float *h) {
    float lw = 0;
    for (int i = 0; i < p->nle; i++) lw = fmaxf(lw, p->le[i].label_w);
    float pad = 6.0f * s;
    *w = 2 * pad + LEGEND_SAMPLE * s + 6.0f * s + lw;
    *h = 2 * pad + font_px(p->fig, (float)p->nle * LEGEND_FONT) * 1.45f -
         font_px(p->fig, 0.45f * LEGEND_FONT);
}

/* Width of the one-row legend above the plot. */
static float legend_row_width(const ds_panel *p, float s) {
    float w = 0;
    for (int i = 0; i < p->nle; i++)
        w += LEGEND_SAMPLE * s + 5.0f * s + p->le[i].label_w + (i + 1 < p->nle ? 14.0f * s : 0);
    return w;
}

/* How many columns' data fall inside a pixel rectangle (legend placement). */
static int busy(const ds_panel *p, const ds_plot_rect *r) {
    int n = 0;
    int c0 = (int)(r->x - p->lay.plot.x), c1 = (int)(r->x + r->w - p->lay.plot.x);
    for (int k = 0; k < p->ns; k++) {
        const series *s = &p->s[k];
        if (!s->lo) continue;
        for (int c = c0 < 0 ? 0 : c0; c < c1 && c < s->cols; c++)
            if (s->lo[c] <= r->y + r->h + 2 && s->hi[c] >= r->y - 2) n++;
    }
    for (int k = 0; k < p->nh; k++) {
        double y = map_y(p, p->h[k].y);
        if (y >= (double)r->y - 2 && y <= (double)(r->y + r->h) + 2) n += (int)r->w;
    }
    return n;
}

static void place_legend(ds_panel *p, float s, float title_right) {
    p->lay.legend = (ds_plot_rect){0, 0, 0, 0};
    p->legend_used = DS_LEGEND_NONE;
    if (p->nle == 0 || p->legend == DS_LEGEND_NONE) return;
    const ds_plot_rect *a = &p->lay.plot;
    float row_w = legend_row_width(p, s);
    float row_h = font_px(p->fig, LEGEND_FONT) * 1.2f;
    int above_ok =
        p->legend_row || (header_needed(p) && title_right + 20.0f * s + row_w <= a->x + a->w);
    ds_plot_rect above = {a->x + a->w - row_w, a->y - GAP * s - row_h, row_w, row_h};
    float bw, bh;
    legend_box_size(p, s, &bw, &bh);
    float m = 6.0f * s;
    ds_plot_rect corner[6] = {
        {a->x + a->w - m - bw, a->y + m, bw, bh}, /* upper right */
        {a->x + m, a->y + m, bw, bh},             /* upper left */
        {a->x + a->w - m - bw, a->y + a->h - m - bh, bw, bh},
        {a->x + m, a->y + a->h - m - bh, bw, bh},
        {a->x + a->w - m - bw, a->y + 0.5f * (a->h - bh), bw, bh}, /* right, centred */
        {a->x + m, a->y + 0.5f * (a->h - bh), bw, bh}};
    ds_legend_pos want = p->legend;
    if (want == DS_LEGEND_ABOVE && !above_ok) want = DS_LEGEND_AUTO;
    /* over a heatmap every corner hides data: above if there is room */
    if (want == DS_LEGEND_AUTO && has_field(p))
        want = above_ok ? DS_LEGEND_ABOVE : DS_LEGEND_UPPER_RIGHT;
    if (want == DS_LEGEND_AUTO) {
        int best = 0, best_n = busy(p, &corner[0]);
        for (int k = 1; k < 4; k++) {
            int n = busy(p, &corner[k]);
            if (n < best_n) {
                best_n = n;
                best = k;
            }
        }
        want = best_n > 0 && above_ok ? DS_LEGEND_ABOVE
                                      : (ds_legend_pos)(DS_LEGEND_UPPER_RIGHT + best);
    }
    p->legend_used = want;
    ds_plot_rect r = want == DS_LEGEND_ABOVE ? above : corner[want - DS_LEGEND_UPPER_RIGHT];
    /* whole pixels: the box's 1-px border stays sharp without MSAA */
    p->lay.legend = (ds_plot_rect){floorf(r.x), floorf(r.y), ceilf(r.w), ceilf(r.h)};
}

/* Series columns (pixel spans), after the transform is known. */
static int panel_columns(ds_panel *p) {
    const ds_plot_rect *a = &p->lay.plot;
    const ds_transform *t = &p->lay.to_px;
    int cols = (int)a->w;
    for (int k = 0; k < p->ns; k++) {
        series *s = &p->s[k];
        if (s->cols != cols) {
            free(s->lo);
            free(s->hi);
            s->lo = malloc(sizeof(float) * (size_t)cols);
            s->hi = malloc(sizeof(float) * (size_t)cols);
            s->cols = cols;
            if (!s->lo || !s->hi) {
                free(s->lo);
                free(s->hi);
                s->lo = s->hi = NULL;
                s->cols = 0;
                fig_fail(p->fig, "for series columns");
                return 0;
            }
        }
        /* column c covers pixels [a->x + c, a->x + c + 1] */
        double ua = ((double)a->x - t->tx) / t->sx;
        int monotonic =
            column_ranges(&s->d, p->xlog, p->ylog, ua, t->sx, t->sy, t->ty, cols, s->lo, s->hi);
        /* a pixel sees one column either side: lines up to
         * DENSE_MAX_WIDTH px; wider ones are drawn as strokes */
        s->dense = monotonic && s->st.line == DS_PLOT_SOLID && s->d.n >= (size_t)cols / 2 &&
                   s->st.marker < 0 && s->st.width * p->fig->scale <= DENSE_MAX_WIDTH;
    }
    return 1;
}

int ds_figure_layout(ds_figure *f, ds_error *err) {
    if (f->error.code != DS_OK) return ds_error_set(err, f->error.code, "%s", f->error.message);
    const float s = f->scale;
    const float tick_f = font_px(f, TICK_FONT), label_f = font_px(f, LABEL_FONT),
                title_f = font_px(f, TITLE_FONT);
    float top = PAD * s, bottom = (float)f->h - PAD * s;
    if (f->title) top += font_px(f, FIG_TITLE_FONT) * 1.5f;
    if (f->note) bottom -= font_px(f, NOTE_FONT) * 1.6f;
    float cell_w = ((float)f->w - 2 * PAD * s) / (float)f->cols;
    float cell_h = (bottom - top) / (float)f->rows;
    /* pass 1: ranges, ticks and the margins they need */
    for (int i = 0; i < f->np; i++) {
        ds_panel *p = &f->p[i];
        if (has_field(p)) {
            int rc = heat_prepare(p, i, err);
            if (rc != DS_OK) return rc;
        }
        double x0, x1, y0, y1;
        data_extent(p, &x0, &x1, &y0, &y1);
        const double fx[2] = {axis_u(p->xlog, p->xr[0]), axis_u(p->xlog, p->xr[1])};
        const double fy[2] = {axis_u(p->ylog, p->yr[0]), axis_u(p->ylog, p->yr[1])};
        settle_range(&x0, &x1, fx, 0.0);
        settle_range(&y0, &y1, fy, has_field(p) ? 0.0 : 0.05); /* cells fill the plot */
        p->lay.x0 = axis_v(p->xlog, x0);
        p->lay.x1 = axis_v(p->xlog, x1);
        p->lay.y0 = axis_v(p->ylog, y0);
        p->lay.y1 = axis_v(p->ylog, y1);
        p->lay.xlog = p->xlog;
        p->lay.ylog = p->ylog;
        p->top = header_needed(p) ? title_f * 1.35f + GAP * s : 0.6f * tick_f;
        p->bottom = TICK_LEN * s + GAP * s + (p->xtick_labels ? tick_f * 0.95f : 0) +
                    (p->xlabel ? GAP * s + label_f * 1.1f : 0) + 2.0f * s;
        float est_h = cell_h - p->top - p->bottom - 6.0f * s;
        axis_ticks(p->ylog, p->lay.y0, p->lay.y1, est_h, 2.6f * tick_f, &p->lay.yticks);
        p->ytick_w = widest_tick_label(&p->lay.yticks, tick_f);
        p->left = (p->ylabel ? label_f * 1.15f + GAP * s : 0) + p->ytick_w + GAP * s + TICK_LEN * s;
        p->right = 8.0f * s;
        if (p->xtick_labels) { /* the last x label is centred on the right edge */
            ds_ticks xt;
            x_axis_ticks(p->xlog, p->lay.x0, p->lay.x1, cell_w - p->left - 20.0f * s, tick_f, &xt);
            p->right = fmaxf(p->right, 0.5f * widest_tick_label(&xt, tick_f) + 3.0f * s);
        }
        memset(&p->lay.cticks, 0, sizeof p->lay.cticks);
        p->legend_row = 0;
        if (has_field(p)) { /* the colour bar, its ticks and label take the right margin */
            const ds_colormap *m = &p->heat->map;
            axis_ticks(m->log, m->lo, m->hi, est_h, 2.6f * tick_f, &p->lay.cticks);
            p->ctick_w = widest_tick_label(&p->lay.cticks, tick_f);
            const float bar = (BAR_GAP + BAR_W + 0.8f * TICK_LEN + GAP + 4.0f) * s + p->ctick_w +
                              (p->heat->bar_label ? GAP * s + label_f * 1.15f : 0);
            p->right = fmaxf(p->right, bar);
            /* a legend over the cells would hide data: if it cannot share
             * the title's row, it gets a row of its own under it */
            build_legend(p, font_px(f, LEGEND_FONT));
            const float title_w = (p->letter ? text_w(p->letter, title_f) + 0.4f * title_f : 0) +
                                  text_w(p->title, title_f);
            const float est_w = cell_w - p->left - p->right;
            if (p->nle > 0 && header_needed(p) &&
                (p->legend == DS_LEGEND_AUTO || p->legend == DS_LEGEND_ABOVE) &&
                title_w + 20.0f * s + legend_row_width(p, s) > est_w) {
                p->legend_row = 1;
                p->top += font_px(f, LEGEND_FONT) * 1.2f + GAP * s;
            }
        }
    }
    /* pass 2: align plot areas along rows and columns */
    for (int i = 0; i < f->np; i++) {
        ds_panel *p = &f->p[i];
        int r = i / f->cols, c = i % f->cols;
        float left = 0, right = 0, top_m = 0, bot = 0;
        for (int j = 0; j < f->np; j++) {
            const ds_panel *q = &f->p[j];
            if (j % f->cols == c) {
                left = fmaxf(left, q->left);
                right = fmaxf(right, q->right);
            }
            if (j / f->cols == r) {
                top_m = fmaxf(top_m, q->top);
                bot = fmaxf(bot, q->bottom);
            }
        }
        /* titles of a row line up at the top of its header */
        p->header_extra = header_needed(p) ? top_m - (title_f * 1.35f + GAP * s) : 0;
        float cx = PAD * s + cell_w * (float)c, cy = top + cell_h * (float)r;
        ds_plot_rect *a = &p->lay.plot;
        a->x = floorf(cx + left);
        a->y = floorf(cy + top_m);
        float x_end = floorf(cx + cell_w - right), y_end = floorf(cy + cell_h - bot);
        a->w = x_end - a->x;
        a->h = y_end - a->y;
        if (a->w < 16 || a->h < 16)
            return ds_error_set(err, DS_ERR_RANGE,
                                "plot: a %dx%d px figure with %dx%d panels is too small for its "
                                "labels",
                                f->w, f->h, f->rows, f->cols);
        x_axis_ticks(p->xlog, p->lay.x0, p->lay.x1, a->w, tick_f, &p->lay.xticks);
        /* the frame's border pixels hold the axis ends */
        p->lay.to_px = ds_transform_data_to_rect(
            axis_u(p->xlog, p->lay.x0), axis_u(p->xlog, p->lay.x1), axis_u(p->ylog, p->lay.y0),
            axis_u(p->ylog, p->lay.y1), (double)a->x + 0.5, (double)a->y + 0.5, (double)a->w - 1,
            (double)a->h - 1);
        p->lay.colorbar = (ds_plot_rect){0, 0, 0, 0};
        if (has_field(p))
            p->lay.colorbar =
                (ds_plot_rect){floorf(a->x + a->w + BAR_GAP * s), a->y, roundf(BAR_W * s), a->h};
        if (!panel_columns(p)) break;
        build_legend(p, font_px(f, LEGEND_FONT));
        p->lay.legend_entries = p->nle;
        float title_right = a->x;
        if (p->letter) title_right += text_w(p->letter, title_f) + 0.4f * title_f;
        if (p->title) title_right += text_w(p->title, title_f);
        place_legend(p, s, title_right);
    }
    if (f->error.code != DS_OK) return ds_error_set(err, f->error.code, "%s", f->error.message);
    return DS_OK;
}

int ds_figure_panel_layout(const ds_figure *f, int i, ds_panel_layout *out) {
    if (i < 0 || i >= f->np) return -1;
    *out = f->p[i].lay;
    return 0;
}

/* ---- memory the drawing reuses ------------------------------------------- */

struct ds_plot_buffers {
    unsigned char *scratch; /* images, their tables, the dense series' columns */
    size_t cap_scratch;
};

int ds_plot_buffers_create(ds_plot_buffers **out, ds_error *err) {
    *out = calloc(1, sizeof **out);
    return *out ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory");
}

void ds_plot_buffers_free(ds_plot_buffers *g) {
    if (!g) return;
    free(g->scratch);
    free(g);
}

/* At least `bytes` of scratch memory (its contents are not kept). */
static void *scratch(ds_plot_buffers *g, size_t bytes) {
    if (bytes <= g->cap_scratch) return g->scratch;
    free(g->scratch);
    g->scratch = malloc(bytes);
    g->cap_scratch = g->scratch ? bytes : 0;
    return g->scratch;
}

/* The canvas's image, to draw into between its flushes. */
static raster_image canvas_image(ds_canvas *c) {
    raster_image im = {ds_canvas_pixels(c), 0, 0};
    ds_canvas_size(c, &im.w, &im.h);
    return im;
}

/* An empty span: its distance to any pixel is huge, with no test. */
static const float EMPTY_LO = 1e15f, EMPTY_HI = -1e15f;

typedef struct columns_job {
    raster_image *im;
    int x0, n, r0, r1;
    const float *lo, *hi, *nlo, *nhi;
    float hw, rgb[3], alpha;
} columns_job;

/* One share of a job's rows. */
static void columns_rows(void *arg, int share, int shares) {
    const columns_job *j = arg;
    raster_columns(j->im, j->x0, j->n, j->r0, j->r1, j->lo, j->hi, j->nlo, j->nhi, j->hw, j->rgb,
                   j->alpha, share, shares);
}

/* Draws one dense series from its column spans (s->lo, s->hi): each
 * column's own span and the union of its two neighbours', offset by the
 * drawing origin, over the rows of the plot. */
static void draw_dense(ds_plot_buffers *g, raster_image *im, raster_pool *pool, const ds_panel *p,
                       const series *s, float ox, float oy) {
    const ds_plot_rect *a = &p->lay.plot;
    float hw = 0.5f * s->st.width * p->fig->scale, alpha = 1.0f;
    if (hw < 0.5f) {
        alpha = 2.0f * hw;
        hw = 0.5f;
    }
    const int n = s->cols, stride = n + 3; /* 3 floats of slack: four at a time */
    float *t = scratch(g, sizeof(float) * 4 * (size_t)stride);
    if (!t) return; /* out of memory: the series is left out, as a failed draw was */
    float *lo = t, *hi = t + stride, *nlo = hi + stride, *nhi = nlo + stride;
    for (int c = 0; c < stride; c++) {
        lo[c] = nlo[c] = EMPTY_LO;
        hi[c] = nhi[c] = EMPTY_HI;
        if (c >= n) continue;
        if (s->lo[c] <= s->hi[c]) {
            lo[c] = s->lo[c] + oy;
            hi[c] = s->hi[c] + oy;
        }
        for (int j = c - 1; j <= c + 1; j += 2)
            if (j >= 0 && j < n && s->lo[j] <= s->hi[j]) {
                nlo[c] = fminf(nlo[c], s->lo[j] + oy);
                nhi[c] = fmaxf(nhi[c], s->hi[j] + oy);
            }
    }
    /* the rows whose centres lie in the plot; column c is pixel a->x + ox + c */
    const float top = a->y + oy, bottom = a->y + a->h + oy;
    columns_job job = {im,
                       (int)lroundf(a->x + ox),
                       n,
                       (int)ceilf(top - 0.5f),
                       (int)floorf(bottom - 0.5f),
                       lo,
                       hi,
                       nlo,
                       nhi,
                       hw,
                       {s->st.color.r, s->st.color.g, s->st.color.b},
                       s->st.color.a * alpha};
    raster_pool_run(pool, columns_rows, &job);
}

/* ---- drawing with the canvas ------------------------------------------- */

static ds_line_style line_style(const ds_series_style *st, float s) {
    ds_line_style l = ds_line_solid(st->width * s, st->color);
    if (st->line == DS_PLOT_DASHED) {
        l.dash[0] = 6.0f * s;
        l.dash[1] = 4.0f * s;
        l.n_dash = 2;
    } else if (st->line == DS_PLOT_DOTTED) {
        l.dash[0] = 1.5f * s;
        l.dash[1] = 3.0f * s;
        l.n_dash = 2;
    }
    return l;
}

/* A series' marker at (x, y), hollow ones with a white inside. */
static void draw_marker(ds_canvas *c, const ds_series_style *st, float x, float y, float size) {
    ds_canvas_marker(c, (ds_marker)st->marker, x, y, size, st->color);
    if (st->hollow)
        ds_canvas_marker(c, (ds_marker)st->marker, x, y, 0.5f * size, ds_rgb_hex(0xffffff, 1));
}

/* Sparse or non-monotonic series: the polyline thinned to points at least
 * 0.4 px apart (the line stays within that of the data), then markers. */
static void draw_sparse(ds_canvas *c, const ds_panel *p, const series *s, float ox, float oy,
                        float *buf, int cap) {
    float sc = p->fig->scale;
    ds_line_style ls = line_style(&s->st, sc);
    const char *px = (const char *)s->d.x, *py = (const char *)s->d.y;
    int n = 0;
    float lx = 0, ly = 0;
    for (size_t i = 0; i < s->d.n; i++) {
        double x, y;
        memcpy(&x, px + i * s->d.stride, sizeof x);
        memcpy(&y, py + i * s->d.stride, sizeof y);
        float X = (float)map_x(p, x * s->d.x_scale) + ox;
        float Y = (float)map_y(p, y * s->d.y_scale) + oy;
        int finite = isfinite(X) && isfinite(Y);
        if (s->yerr && finite) {
            double e;
            memcpy(&e, (const char *)s->yerr + i * s->d.stride, sizeof e);
            /* through the axis' mapping, so log axes get their bars right */
            const float top = (float)map_y(p, (y + e) * s->d.y_scale) + oy;
            const float bot = (float)map_y(p, (y - e) * s->d.y_scale) + oy;
            const float tick = 3.0f * sc;
            if (isfinite(top) && isfinite(bot) && fabsf(bot - top) > 1.0f) {
                ds_line_style bar = ds_line_solid(1.2f * sc, s->st.color);
                ds_canvas_line(c, X, top, X, bot, &bar);
                ds_canvas_line(c, X - tick, top, X + tick, top, &bar);
                ds_canvas_line(c, X - tick, bot, X + tick, bot, &bar);
            }
        }
        if (s->st.marker >= 0 && finite) {
            if (s->st.line == DS_PLOT_NO_LINE) /* a white halo keeps points visible on lines */
                ds_canvas_marker(c, (ds_marker)s->st.marker, X, Y, (s->st.marker_size + 4) * sc,
                                 ds_rgb_hex(0xffffff, 1));
            draw_marker(c, &s->st, X, Y, s->st.marker_size * sc);
        }
        if (s->st.line == DS_PLOT_NO_LINE) continue;
        if (finite && n > 0 && i + 1 < s->d.n && isfinite(buf[2 * n - 2]) && fabsf(X - lx) < 0.4f &&
            fabsf(Y - ly) < 0.4f)
            continue;
        if (n == cap) { /* flush a full buffer, keeping its last point */
            ds_canvas_polyline(c, buf, n, &ls);
            buf[0] = buf[2 * n - 2];
            buf[1] = buf[2 * n - 1];
            n = 1;
        }
        buf[2 * n] = finite ? X : NAN;
        buf[2 * n + 1] = finite ? Y : NAN;
        n++;
        lx = X;
        ly = Y;
    }
    if (n > 1) ds_canvas_polyline(c, buf, n, &ls);
}

/* Shaded intervals.  Intervals of one colour that overlap are joined first,
 * so an overlap is not shaded twice.  One at least BAND_MIN px wide is one
 * band, anti-aliased on its edges; narrower ones (a long run's many short
 * sticks) add their overlap to each pixel column they touch, drawn as runs
 * of equal coverage, so their cost is bounded by the plot's width however
 * many there are.  (Where a band and a narrow interval share a column,
 * both blend: within 1/255 of their summed coverage at the usual alphas.)
 * iv has room for 2 * p->nsh floats, cov for the plot's columns. */
enum { BAND_MIN = 2 };

static int compare_intervals(const void *a, const void *b) {
    const float *x = a, *y = b;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

static void draw_shades(ds_canvas *c, const ds_panel *p, float ox, float oy, float *iv,
                        float *cov) {
    const ds_plot_rect *a = &p->lay.plot;
    const int cols = (int)a->w;
    const float top = a->y + oy, bottom = a->y + a->h + oy;
    for (int g0 = 0; g0 < p->nsh;) {
        int g1 = g0 + 1; /* a group: consecutive shades of one colour */
        while (g1 < p->nsh && memcmp(&p->sh[g1].color, &p->sh[g0].color, sizeof(ds_rgba)) == 0)
            g1++;
        int n = 0, sorted = 1;
        for (int i = g0; i < g1; i++) {
            double u0 = map_x(p, p->sh[i].x0) - (double)a->x;
            double u1 = map_x(p, p->sh[i].x1) - (double)a->x;
            if (u1 < u0) {
                double tmp = u0;
                u0 = u1;
                u1 = tmp;
            }
            if (!(u1 > 0 && u0 < cols)) continue; /* outside, or NaN */
            iv[2 * n] = (float)fmax(u0, 0);
            iv[2 * n + 1] = (float)fmin(u1, cols);
            sorted &= n == 0 || iv[2 * n] >= iv[2 * n - 2];
            n++;
        }
        if (!sorted) qsort(iv, (size_t)n, 2 * sizeof(float), compare_intervals);
        const ds_rgba col = p->sh[g0].color;
        int narrow = 0;
        for (int k = 0; k < cols; k++) cov[k] = 0;
        for (int i = 0; i < n;) {
            float u0 = iv[2 * i], u1 = iv[2 * i + 1];
            for (i++; i < n && iv[2 * i] < u1; i++) u1 = fmaxf(u1, iv[2 * i + 1]);
            if (u1 - u0 >= (float)BAND_MIN) {
                ds_canvas_fill_band(c, a->x + u0 + ox, a->x + u1 + ox, top, bottom, col);
                continue;
            }
            int k0 = (int)u0, k1 = (int)u1 < cols ? (int)u1 : cols - 1;
            for (int k = k0; k <= k1; k++)
                cov[k] += fminf(u1, (float)(k + 1)) - fmaxf(u0, (float)k);
            narrow = 1;
        }
        for (int k = 0; narrow && k < cols;) {
            float v = fminf(cov[k], 1.0f);
            int run = k + 1;
            while (run < cols && fabsf(fminf(cov[run], 1.0f) - v) < 0.002f) run++;
            if (v > 0.002f) {
                ds_rgba cc = col;
                cc.a *= v;
                ds_canvas_fill_rect(c, a->x + (float)k + ox, top, (float)(run - k), a->h, cc);
            }
            k = run;
        }
        g0 = g1;
    }
}

/* ---- heatmaps ------------------------------------------------------------ */

/* Hatching of failed cells: lines at 45 degrees ("/"), HATCH px apart and
 * HATCH_W px wide at scale 1, continuous across neighbouring cells. */
static const float HATCH = 6.0f, HATCH_W = 1.0f;
#define HATCH_INK 0x505050u
#define UNSETTLED_INK 0x1a1a1au
static const float CONTOUR_FONT = 11.0f;

/* The cell holding axis coordinate u between monotone edges e[0..n], or -1. */
static int cell_of(const double *e, int n, double u) {
    const int up = e[n] > e[0];
    if (!(up ? u >= e[0] && u < e[n] : u <= e[0] && u > e[n])) return -1; /* NaN: outside */
    int lo = 0, hi = n; /* e[lo] <= u < e[hi], or the mirror image */
    while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        if (up ? e[mid] <= u : e[mid] >= u)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Coverage of the hatch lines at pixel centre (x, y) (figure pixels). */
static float hatch_cover(float x, float y, float spacing, float half_width) {
    const float period = spacing * 1.41421356f; /* along x + y */
    const float q = fmodf(x + y, period);
    const float d = fminf(q, period - q) * 0.70710678f;
    const float cov = half_width + 0.5f - d;
    return cov < 0 ? 0 : cov > 1 ? 1 : cov;
}

/* The first and last of n indices that are >= 0 (they are contiguous:
 * the cells of a rectilinear grid form one block); 0 if there are none. */
static int covered(const int *idx, int n, int *first, int *last) {
    *first = 0;
    while (*first < n && idx[*first] < 0) ++*first;
    *last = n - 1;
    while (*last >= *first && idx[*last] < 0) --*last;
    return *first <= *last;
}

/* The cells as an image of the block of plot pixels they cover (a pixel
 * belongs to the cell its centre lies in), failed ones hatched, and the
 * colour bar's gradient; both put into the canvas's image, one pixel each. */
static int draw_heatmap(ds_plot_buffers *g, ds_canvas *c, const ds_panel *p, float ox, float oy,
                        ds_error *err) {
    const heatmap *h = p->heat;
    const ds_field *f = &h->f;
    const ds_plot_rect *a = &p->lay.plot, *bar = &p->lay.colorbar;
    const ds_transform *t = &p->lay.to_px;
    const float s = p->fig->scale;
    const int pw = (int)a->w, ph = (int)a->h, nx = f->nx, ny = f->ny;
    const int bw = (int)bar->w, bh = (int)bar->h;
    const size_t n_cells = (size_t)nx * (size_t)ny;
    const size_t img_bytes = 4 * (size_t)pw * (size_t)ph, bar_bytes = 4 * (size_t)bw * (size_t)bh;
    unsigned char *img =
        scratch(g, img_bytes + bar_bytes + sizeof(int) * (size_t)(pw + ph) + 4 * n_cells);
    if (!img) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for a heatmap");
    unsigned char *bar_img = img + img_bytes;
    int *col = (int *)(void *)(bar_img + bar_bytes), *row = col + pw;
    unsigned char *cell = (unsigned char *)(row + ph);
    for (int k = 0; k < pw; k++)
        col[k] = cell_of(h->ex, nx, ((double)a->x + k + 0.5 - t->tx) / t->sx);
    for (int k = 0; k < ph; k++)
        row[k] = cell_of(h->ey, ny, ((double)a->y + k + 0.5 - t->ty) / t->sy);
    int c0, c1, r0, r1;
    const int any = covered(col, pw, &c0, &c1) && covered(row, ph, &r0, &r1);
    const int w = any ? c1 - c0 + 1 : 0, hh = any ? r1 - r0 + 1 : 0;
    int opaque = 1;
    for (size_t k = 0; k < n_cells && any; k++) {
        ds_rgba_premultiplied(ds_colormap_color(&h->map, f->z[k]), cell + 4 * k);
        opaque &= cell[4 * k + 3] == 255;
    }
    unsigned char ink[4];
    ds_rgba_premultiplied(ds_rgb_hex(HATCH_INK, 1), ink);
    const float spacing = HATCH * s, half_width = 0.5f * HATCH_W * s;
    const size_t stride = 4 * (size_t)w;
    for (int r = 0; r < hh; r++) {
        unsigned char *dst = img + stride * (size_t)(hh - 1 - r); /* GL's rows run bottom-up */
        const int j = row[r0 + r];
        const unsigned char *srow = f->status ? f->status + (size_t)j * (size_t)nx : NULL;
        int hatched = 0;
        for (int i = 0; srow && i < nx && !hatched; i++) hatched = srow[i] == DS_CELL_FAILED;
        if (r > 0 && row[r0 + r - 1] == j && !hatched) { /* the same cells as the row above */
            memcpy(dst, dst + stride, stride);
            continue;
        }
        const unsigned char *crow = cell + 4 * (size_t)j * (size_t)nx;
        for (int k = 0; k < w; k++) {
            const int i = col[c0 + k];
            unsigned char *px = dst + 4 * k;
            memcpy(px, crow + 4 * i, 4);
            if (!srow || srow[i] != DS_CELL_FAILED) continue;
            const float cov = hatch_cover(a->x + (float)(c0 + k) + 0.5f,
                                          a->y + (float)(r0 + r) + 0.5f, spacing, half_width);
            for (int ch = 0; ch < 4; ch++)
                px[ch] = (unsigned char)((float)ink[ch] * cov + (float)px[ch] * (1 - cov) + 0.5f);
        }
    }
    /* the bar, from the low end at the bottom (GL's first row) up */
    for (int r = 0; r < bh; r++) {
        const double q = ((double)r + 0.5) / bh;
        unsigned char rgba[4];
        ds_rgba_premultiplied(ds_colormap_color(&h->map, ds_colormap_bar_value(&h->map, q)), rgba);
        for (int k = 0; k < bw; k++)
            memcpy(bar_img + 4 * ((size_t)r * (size_t)bw + (size_t)k), rgba, 4);
    }
    int rc = ds_canvas_flush(c, err);
    if (rc != DS_OK) return rc;
    raster_image im = canvas_image(c);
    if (any)
        raster_image_over(&im, img, w, hh, (int)lroundf(a->x + ox) + c0,
                          (int)lroundf(a->y + oy) + r0, opaque);
    if (bw > 0 && bh > 0)
        raster_image_over(&im, bar_img, bw, bh, (int)lroundf(bar->x + ox),
                          (int)lroundf(bar->y + oy), 1);
    return DS_OK;
}

/* A not-settled mark: a dark dot on a white rim, sized to its cell. */
static void unsettled_dot(ds_canvas *c, float x, float y, float r, float s) {
    ds_canvas_fill_circle(c, x, y, r + 0.9f * s, ds_rgb_hex(0xffffff, 1));
    ds_canvas_fill_circle(c, x, y, r, ds_rgb_hex(UNSETTLED_INK, 1));
}

static void draw_unsettled(ds_canvas *c, const ds_panel *p, const double *xs, const double *ys) {
    const heatmap *h = p->heat;
    const ds_field *f = &h->f;
    if (!h->has_unsettled) return;
    const float s = p->fig->scale;
    const double kx = fabs(p->lay.to_px.sx), ky = fabs(p->lay.to_px.sy);
    for (int j = 0; j < f->ny; j++)
        for (int i = 0; i < f->nx; i++) {
            if (f->status[(size_t)j * (size_t)f->nx + (size_t)i] != DS_CELL_UNSETTLED) continue;
            const double cw = fabs(h->ex[i + 1] - h->ex[i]) * kx;
            const double ch = fabs(h->ey[j + 1] - h->ey[j]) * ky;
            float r = (float)(0.2 * fmin(cw, ch));
            r = fminf(fmaxf(r, 1.2f * s), 2.6f * s);
            unsettled_dot(c, (float)xs[i], (float)ys[j], r, s);
        }
}

/* A level's label: the shortest exact decimal, or m\times10^{e}. */
static void level_label(double v, char *buf, size_t size) {
    const double a = fabs(v);
    if (v == 0) {
        snprintf(buf, size, "0");
        return;
    }
    if (a >= 1e5 || a < 1e-3) {
        const int e = (int)floor(log10(a) + 1e-12);
        const double m = v / pow10i(e);
        char mant[16];
        for (int d = 0; d <= 4; d++) { /* the fewest digits that give m back */
            snprintf(mant, sizeof mant, "%.*f", d, m);
            if (fabs(strtod(mant, NULL) - m) <= 1e-9 * fabs(m)) break;
        }
        if (strcmp(mant, "1") == 0)
            snprintf(buf, size, "10^{%d}", e);
        else
            snprintf(buf, size, "%.15s\\times10^{%d}", mant, e);
        return;
    }
    for (int d = 0; d <= 6; d++) {
        snprintf(buf, size, "%.*f", d, v);
        if (fabs(strtod(buf, NULL) - v) <= 1e-9 * a) return;
    }
}

/* An oriented box (a label or an obstacle), for keeping labels apart. */
typedef struct obox {
    double x, y, ux, uy, hl, hh; /* centre, unit axis, half length along it, half height */
} obox;

static int boxes_overlap(const obox *a, const obox *b) {
    const double dx = b->x - a->x, dy = b->y - a->y;
    const double axes[4][2] = {{a->ux, a->uy}, {-a->uy, a->ux}, {b->ux, b->uy}, {-b->uy, b->ux}};
    for (int k = 0; k < 4; k++) {
        const double kx = axes[k][0], ky = axes[k][1];
        const double ra =
            a->hl * fabs(a->ux * kx + a->uy * ky) + a->hh * fabs(-a->uy * kx + a->ux * ky);
        const double rb =
            b->hl * fabs(b->ux * kx + b->uy * ky) + b->hh * fabs(-b->uy * kx + b->ux * ky);
        if (fabs(dx * kx + dy * ky) > ra + rb) return 0;
    }
    return 1;
}

enum { MAX_BOXES = 320, MAX_LABELS = 64, LABELS_PER_LINE = 3 };

typedef struct pending_label {
    float x, y, angle;
    char text[40];
} pending_label;

/* Arc length as ds_contour measures it. */
static double distance(const double *a, const double *b) {
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    return sqrt(dx * dx + dy * dy);
}

static int in_gap(const double (*gap)[2], int n, double s) {
    for (int k = 0; k < n; k++)
        if (s > gap[k][0] && s < gap[k][1]) return 1;
    return 0;
}

/* A polyline drawn except over the arc-length intervals `gap` (where its
 * labels sit); buf holds cap points. */
static void stroke_with_gaps(ds_canvas *c, const double *p, int n, const double (*gap)[2], int ng,
                             const ds_line_style *ls, float *buf, int cap) {
    int m = 0;
    double s = 0;
    for (int k = 0; k + 1 < n; k++) {
        const double *a = p + 2 * k, *b = a + 2;
        const double len = distance(a, b);
        double cuts[2 + 2 * 2 * LABELS_PER_LINE];
        int nc = 0;
        cuts[nc++] = 0;
        for (int q = 0; q < ng; q++)
            for (int e = 0; e < 2; e++)
                if (gap[q][e] > s && gap[q][e] < s + len) cuts[nc++] = (gap[q][e] - s) / len;
        cuts[nc++] = 1;
        for (int i = 1; i < nc; i++) /* insertion sort: a handful */
            for (int j = i; j > 0 && cuts[j] < cuts[j - 1]; j--) {
                const double tmp = cuts[j];
                cuts[j] = cuts[j - 1];
                cuts[j - 1] = tmp;
            }
        for (int q = 0; q + 1 < nc; q++) {
            const double t0 = cuts[q], t1 = cuts[q + 1];
            if (t1 < t0 || (t1 == t0 && len > 0)) continue;
            if (in_gap(gap, ng, s + 0.5 * (t0 + t1) * len)) {
                if (m >= 2) ds_canvas_polyline(c, buf, m, ls);
                m = 0;
                continue;
            }
            if (m + 2 > cap) { /* full: draw, keep the last point */
                ds_canvas_polyline(c, buf, m, ls);
                buf[0] = buf[2 * m - 2];
                buf[1] = buf[2 * m - 1];
                m = 1;
            }
            if (m == 0) {
                buf[0] = (float)(a[0] + t0 * (b[0] - a[0]));
                buf[1] = (float)(a[1] + t0 * (b[1] - a[1]));
                m = 1;
            }
            buf[2 * m] = (float)(a[0] + t1 * (b[0] - a[0]));
            buf[2 * m + 1] = (float)(a[1] + t1 * (b[1] - a[1]));
            m++;
        }
        s += len;
    }
    if (m >= 2) ds_canvas_polyline(c, buf, m, ls);
}

/* A legend inside the plot, markers of marker-only series and not-settled
 * dots: labels keep clear of them (as many as fit in max). */
static int obstacles(const ds_panel *p, float ox, float oy, obox *box, int max) {
    const float s = p->fig->scale;
    int n = 0;
    const ds_plot_rect *l = &p->lay.legend;
    if (l->w > 0 && p->legend_used != DS_LEGEND_ABOVE && n < max)
        box[n++] =
            (obox){(double)(l->x + 0.5f * l->w + ox), (double)(l->y + 0.5f * l->h + oy), 1, 0,
                   (double)(0.5f * l->w + 2 * s),     (double)(0.5f * l->h + 2 * s)};
    for (int k = 0; k < p->ns; k++) {
        const series *se = &p->s[k];
        if (se->st.line != DS_PLOT_NO_LINE || se->st.marker < 0) continue;
        const char *px = (const char *)se->d.x, *py = (const char *)se->d.y;
        for (size_t i = 0; i < se->d.n && n < max; i++) {
            double x, y;
            memcpy(&x, px + i * se->d.stride, sizeof x);
            memcpy(&y, py + i * se->d.stride, sizeof y);
            const double X = map_x(p, x * se->d.x_scale) + (double)ox;
            const double Y = map_y(p, y * se->d.y_scale) + (double)oy;
            if (!isfinite(X) || !isfinite(Y)) continue;
            const double r = (double)((0.5f * (se->st.marker_size + 4.0f) + 2.0f) * s);
            box[n++] = (obox){X, Y, 1, 0, r, r};
        }
    }
    const heatmap *h = p->heat;
    for (int j = 0; h->has_unsettled && j < h->f.ny; j++)
        for (int i = 0; i < h->f.nx && n < max; i++)
            if (h->f.status[(size_t)j * (size_t)h->f.nx + (size_t)i] == DS_CELL_UNSETTLED) {
                const double X = map_x(p, h->f.x[i]) + (double)ox;
                const double Y = map_y(p, h->f.y[j]) + (double)oy;
                const double r = (double)(3.5f * s);
                box[n++] = (obox){X, Y, 1, 0, r, r};
            }
    return n;
}

/* A contour level, its label and whether it is the bold one. */
typedef struct level_item {
    double v;
    int bold;
    char text[40];
} level_item;

static int same_level(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(1, fabs(b)); }

/* The levels to draw (the caller's, or the colour bar's ticks labelled as
 * the bar labels them), the bold one first so its label has the first
 * pick.  Returns how many, or -1 when out of memory; *out is the caller's
 * to free. */
static int contour_levels(const heatmap *h, const ds_ticks *bar, level_item **out) {
    const int own = h->n_levels > 0, n = own ? h->n_levels : bar->count;
    level_item *l = malloc(sizeof *l * (size_t)(n + 1));
    *out = l;
    if (!l) return -1;
    int m = 0;
    if (isfinite(h->bold)) {
        l[m] = (level_item){h->bold, 1, {0}};
        level_label(h->bold, l[m].text, sizeof l[m].text);
        for (int k = 0; !own && k < n; k++) /* as the bar writes it, if it is a tick */
            if (same_level(ds_plot_tick_value(bar, k), h->bold))
                ds_plot_tick_label(bar, k, l[m].text, sizeof l[m].text);
        m++;
    }
    for (int k = 0; k < n; k++) {
        const double v = own ? h->levels[k] : ds_plot_tick_value(bar, k);
        if (isfinite(h->bold) && same_level(v, h->bold)) continue;
        l[m] = (level_item){v, 0, {0}};
        if (own)
            level_label(v, l[m].text, sizeof l[m].text);
        else
            ds_plot_tick_label(bar, k, l[m].text, sizeof l[m].text);
        m++;
    }
    return m;
}

/* Labels, and the obstacles they keep clear of, placed so far in a panel. */
typedef struct label_set {
    obox *box;
    int nb;
    pending_label *lab;
    int nl;
} label_set;

/* Places up to LABELS_PER_LINE labels of `text` along line l of ct where
 * they clash with nothing placed, and returns the arc-length gaps the line
 * leaves for them (ng of them). */
static int place_labels(const ds_contour *ct, int l, const char *text, const ds_plot_rect *a,
                        float s, label_set *ls, double (*gap)[2]) {
    const float font = CONTOUR_FONT * s, pad = 3.0f * s;
    const double len = (double)(text_w(text, font) + 2 * pad);
    const double half_h = (double)(0.35f * font + pad), inset = half_h + (double)(2.0f * s);
    const double keep[4] = {(double)a->x + inset, (double)a->y + inset,
                            (double)(a->x + a->w) - inset, (double)(a->y + a->h) - inset};
    const double spacing = fmax(6 * len, 0.6 * (double)fmaxf(a->w, a->h));
    ds_contour_label cand[LABELS_PER_LINE];
    const int nc = ds_contour_label_anchors(ct, l, len, (double)(0.22f * font), keep, spacing, cand,
                                            LABELS_PER_LINE);
    const double *pts;
    const int n = ds_contour_line(ct, l, &pts);
    double loop = 0; /* a closed line's length: a gap may wrap past its start */
    for (int v = 0; ct->closed[l] && v + 1 < n; v++) loop += distance(pts + 2 * v, pts + 2 * v + 2);
    int ng = 0;
    for (int k = 0; k < nc && ls->nl < MAX_LABELS && ls->nb < MAX_BOXES; k++) {
        const obox q = {cand[k].x, cand[k].y, cand[k].ux, cand[k].uy, 0.5 * len, half_h};
        int clash = 0;
        for (int b = 0; b < ls->nb && !clash; b++) clash = boxes_overlap(&q, &ls->box[b]);
        if (clash) continue;
        ls->box[ls->nb++] = q;
        /* upright, and a steep line's label reads upward, as a y label
         * does ("6" and "9" stay apart) */
        float angle = (float)atan2(-cand[k].uy, cand[k].ux);
        if (angle > 1.5707964f + 0.35f) angle -= 3.1415927f;
        if (angle <= -1.5707964f + 0.35f) angle += 3.1415927f;
        pending_label *pl = &ls->lab[ls->nl++];
        *pl = (pending_label){(float)cand[k].x, (float)cand[k].y, angle, {0}};
        snprintf(pl->text, sizeof pl->text, "%s", text);
        /* the line stops a little inside the label's box */
        const double g0 = cand[k].s0 + (double)(0.3f * pad), g1 = cand[k].s1 - (double)(0.3f * pad);
        if (ct->closed[l] && g1 > loop) {
            gap[ng][0] = g0;
            gap[ng++][1] = loop + 1;
            gap[ng][0] = -1;
            gap[ng++][1] = g1 - loop;
        } else {
            gap[ng][0] = g0;
            gap[ng++][1] = g1;
        }
    }
    return ng;
}

/* Contour lines (with gaps for their labels), not-settled dots, then the
 * labels on their halos.  ct: the tracing workspace; buf: cap points. */
static int draw_heat_overlays(ds_canvas *c, const ds_panel *p, float ox, float oy, ds_contour *ct,
                              float *buf, int cap, ds_error *err) {
    const heatmap *h = p->heat;
    const ds_field *f = &h->f;
    const ds_contour_lines_style *cs = &h->cst;
    const float s = p->fig->scale;
    const ds_plot_rect a = {p->lay.plot.x + ox, p->lay.plot.y + oy, p->lay.plot.w, p->lay.plot.h};
    double *xs = malloc(sizeof(double) * (size_t)(f->nx + f->ny));
    label_set ls = {malloc(sizeof(obox) * MAX_BOXES), 0, malloc(sizeof(pending_label) * MAX_LABELS),
                    0};
    level_item *levels = NULL;
    const int n_levels = h->contours ? contour_levels(h, &p->lay.cticks, &levels) : 0;
    if (!xs || !ls.box || !ls.lab || n_levels < 0) {
        free(xs);
        free(ls.box);
        free(ls.lab);
        free(levels);
        return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for contour lines");
    }
    double *ys = xs + f->nx;
    for (int i = 0; i < f->nx; i++) xs[i] = map_x(p, f->x[i]) + (double)ox;
    for (int j = 0; j < f->ny; j++) ys[j] = map_y(p, f->y[j]) + (double)oy;
    ls.nb = obstacles(p, ox, oy, ls.box, MAX_BOXES / 2);
    int rc = DS_OK;
    ds_canvas_push_clip(c, a.x, a.y, a.w, a.h);
    for (int k = 0; k < n_levels && f->nx >= 2 && f->ny >= 2; k++) {
        rc = ds_contour_trace(ct, xs, f->nx, ys, f->ny, f->z, levels[k].v, err);
        if (rc != DS_OK) break;
        const ds_line_style line =
            ds_line_solid((levels[k].bold ? cs->bold_width : cs->width) * s, cs->color);
        for (int l = 0; l < ct->n_lines; l++) {
            double gap[2 * LABELS_PER_LINE][2];
            const int ng = cs->labels ? place_labels(ct, l, levels[k].text, &a, s, &ls, gap) : 0;
            const double *pts;
            const int n = ds_contour_line(ct, l, &pts);
            stroke_with_gaps(c, pts, n, (const double(*)[2])gap, ng, &line, buf, cap);
        }
    }
    draw_unsettled(c, p, xs, ys);
    ds_canvas_pop_clip(c);
    for (int k = 0; k < ls.nl; k++) {
        const pending_label *pl = &ls.lab[k];
        const ds_text_style ts = {CONTOUR_FONT * s, DS_ALIGN_CENTER, DS_VALIGN_MIDDLE, pl->angle};
        ds_canvas_text_halo(c, pl->text, pl->x, pl->y, &ts, cs->color, ds_rgb_hex(0xffffff, 0.8f),
                            1.6f * s);
    }
    free(xs);
    free(ls.box);
    free(ls.lab);
    free(levels);
    return rc;
}

/* The colour bar's frame, ticks, tick labels and label. */
static void draw_colorbar_axes(ds_canvas *c, const ds_panel *p, float ox, float oy) {
    const ds_plot_rect b = {p->lay.colorbar.x + ox, p->lay.colorbar.y + oy, p->lay.colorbar.w,
                            p->lay.colorbar.h};
    if (!(b.w > 0)) return;
    const float s = p->fig->scale, tick_f = font_px(p->fig, TICK_FONT);
    const float tl = 0.8f * TICK_LEN * s;
    const float gw = fmaxf(1.0f, roundf(s));
    const ds_rgba ink = ds_rgb_hex(INK, 1), frame = ds_rgb_hex(FRAME, 1);
    const ds_colormap *m = &p->heat->map;
    ds_canvas_stroke_rect(c, b.x, b.y, b.w, b.h, gw, frame);
    const ds_text_style ts = {tick_f, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0};
    char buf[64];
    for (int i = 0; i < p->lay.cticks.count; i++) {
        const double q = ds_colormap_bar_position(m, ds_plot_tick_value(&p->lay.cticks, i));
        if (!isfinite(q)) continue;
        const float y = floorf(b.y + 0.5f + (float)(1 - q) * (b.h - 1));
        ds_canvas_fill_rect(c, b.x + b.w, y, tl, gw, frame);
        ds_plot_tick_label(&p->lay.cticks, i, buf, sizeof buf);
        ds_canvas_text(c, buf, b.x + b.w + tl + GAP * s, y + 0.5f * gw, &ts, ink);
    }
    if (p->heat->bar_label) {
        const ds_text_style ls = {font_px(p->fig, LABEL_FONT), DS_ALIGN_CENTER, DS_VALIGN_TOP,
                                  1.5707963f};
        const float x = b.x + b.w + tl + GAP * s + p->ctick_w + GAP * s;
        ds_canvas_text(c, p->heat->bar_label, x, b.y + 0.5f * b.h, &ls, ink);
    }
}

static void legend_sample(ds_canvas *c, const ds_panel *p, const legend_entry *e, float x, float y,
                          float s) {
    float len = LEGEND_SAMPLE * s;
    if (e->kind == LEGEND_FAILED) { /* a hatched swatch, as on the map */
        const float hh = font_px(p->fig, 0.45f * LEGEND_FONT), x1 = x + len, y0 = y - hh,
                    y1 = y + hh;
        ds_canvas_fill_rect(c, x, y0, len, 2 * hh, p->heat->map.nodata);
        ds_canvas_push_clip(c, x, y0, len, 2 * hh);
        const ds_line_style ls = ds_line_solid(HATCH_W * s, ds_rgb_hex(HATCH_INK, 1));
        const float step = HATCH * s * 1.41421356f;
        for (float k = floorf((x + y0) / step) * step; k < x1 + y1 + step; k += step)
            ds_canvas_line(c, k - y1 - 1, y1 + 1, k - y0 + 1, y0 - 1, &ls);
        ds_canvas_pop_clip(c);
        ds_canvas_stroke_rect(c, x, y0, len, 2 * hh, 1.0f, ds_rgb_hex(LEGEND_EDGE, 1));
        return;
    }
    if (e->kind == LEGEND_UNSETTLED) {
        unsettled_dot(c, x + 0.5f * len, y, 2.4f * s, s);
        return;
    }
    if (e->kind == 2) {
        float hh = font_px(p->fig, 0.45f * LEGEND_FONT);
        ds_rgba col = p->sh[e->index].color;
        ds_canvas_fill_rect(c, x, y - hh, len, 2 * hh, col);
        return;
    }
    const ds_series_style *st = e->kind == 0 ? &p->s[e->index].st : &p->h[e->index].st;
    if (st->line != DS_PLOT_NO_LINE) {
        ds_line_style ls = line_style(st, s);
        ds_canvas_line(c, x, y, x + len, y, &ls);
    }
    if (st->marker >= 0) draw_marker(c, st, x + 0.5f * len, y, st->marker_size * s);
}

static const char *entry_label(const ds_panel *p, const legend_entry *e) {
    switch (e->kind) {
    case LEGEND_SERIES: return p->s[e->index].label;
    case LEGEND_HLINE: return p->h[e->index].label;
    case LEGEND_SHADE: return p->sh[e->index].label;
    case LEGEND_FAILED: return failed_label(p->heat);
    default: return unsettled_label(p->heat);
    }
}

static void draw_legend(ds_canvas *c, const ds_panel *p, float ox, float oy) {
    if (p->legend_used == DS_LEGEND_NONE) return;
    float s = p->fig->scale, font = font_px(p->fig, LEGEND_FONT);
    ds_plot_rect r = p->lay.legend;
    r.x += ox;
    r.y += oy;
    ds_text_style ts = {font, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0};
    ds_rgba ink = ds_rgb_hex(INK, 1);
    if (p->legend_used == DS_LEGEND_ABOVE) {
        float x = r.x, y = r.y + 0.5f * r.h;
        for (int i = 0; i < p->nle; i++) {
            legend_sample(c, p, &p->le[i], x, y, s);
            x += LEGEND_SAMPLE * s + 5.0f * s;
            ds_canvas_text(c, entry_label(p, &p->le[i]), x, y, &ts, ink);
            x += p->le[i].label_w + 14.0f * s;
        }
        return;
    }
    ds_canvas_fill_rect(c, r.x, r.y, r.w, r.h, ds_rgb_hex(0xffffff, 0.9f));
    ds_canvas_stroke_rect(c, r.x, r.y, r.w, r.h, 1.0f, ds_rgb_hex(LEGEND_EDGE, 1));
    float pad = 6.0f * s;
    for (int i = 0; i < p->nle; i++) {
        float y = r.y + pad + 0.5f * font + (float)i * font * 1.45f;
        legend_sample(c, p, &p->le[i], r.x + pad, y, s);
        ds_canvas_text(c, entry_label(p, &p->le[i]), r.x + pad + LEGEND_SAMPLE * s + 6.0f * s, y,
                       &ts, ink);
    }
}

/* Does the box of half sizes (bw, bh) about (cx, cy) meet rectangle r? */
static int box_meets(float cx, float cy, float bw, float bh, const ds_plot_rect *r) {
    return cx + bw > r->x && cx - bw < r->x + r->w && cy + bh > r->y && cy - bh < r->y + r->h;
}

/* A label (centre *tx, *ty) that the legend box, drawn later, would hide
 * moves to the other side of the point it marks (x, y) when that side is
 * clear and inside the plot area, else just below the box.  (A legend
 * above the plot has no box and hides nothing.) */
static void clear_of_legend(const ds_panel *p, float x, float y, float bw, float bh, float ox,
                            float oy, float *tx, float *ty) {
    if (p->legend_used == DS_LEGEND_NONE || p->legend_used == DS_LEGEND_ABOVE) return;
    const ds_plot_rect L = {p->lay.legend.x + ox, p->lay.legend.y + oy, p->lay.legend.w,
                            p->lay.legend.h};
    if (!(L.w > 0) || !box_meets(*tx, *ty, bw, bh, &L)) return;
    const ds_plot_rect *a = &p->lay.plot;
    const float mx = 2.0f * x - *tx, my = 2.0f * y - *ty;
    if (!box_meets(mx, my, bw, bh, &L) && mx - bw >= a->x + ox && mx + bw <= a->x + a->w + ox &&
        my - bh >= a->y + oy && my + bh <= a->y + a->h + oy) {
        *tx = mx;
        *ty = my;
    } else {
        *ty = L.y + L.h + bh + 4.0f * p->fig->scale;
    }
}

static void draw_annotation(ds_canvas *c, const ds_panel *p, const annot *an, float ox, float oy) {
    float s = p->fig->scale, font = font_px(p->fig, LEGEND_FONT);
    float tx = (float)map_x(p, an->tx) + ox, ty = (float)map_y(p, an->ty) + oy;
    float x = (float)map_x(p, an->x) + ox, y = (float)map_y(p, an->y) + oy;
    if (!isfinite(tx) || !isfinite(ty)) return;
    ds_text_metrics m = ds_font_measure(an->text, font);
    float bw = 0.5f * m.width + 3.0f * s, bh = 0.5f * 0.7f * font + 4.0f * s;
    ds_rgba ink = ds_rgb_hex(INK, 1);
    if (isfinite(x) && isfinite(y)) clear_of_legend(p, x, y, bw, bh, ox, oy, &tx, &ty);
    if (an->arrow && isfinite(x) && isfinite(y)) {
        float dx = x - tx, dy = y - ty, len = sqrtf(dx * dx + dy * dy);
        if (len > 1.0f) {
            float ux = dx / len, uy = dy / len;
            float k = fminf(fabsf(ux) > 1e-6f ? bw / fabsf(ux) : 1e9f,
                            fabsf(uy) > 1e-6f ? bh / fabsf(uy) : 1e9f);
            float sx = tx + ux * k, sy = ty + uy * k;
            float ex = x - ux * 2.0f * s, ey = y - uy * 2.0f * s;
            ds_line_style ls = ds_line_solid(1.1f * s, ink);
            if ((ex - sx) * ux + (ey - sy) * uy > 0) {
                ds_canvas_line(c, sx, sy, ex, ey, &ls);
                float h = 7.0f * s, ca = 0.906f, sa = 0.423f; /* +-25 degrees */
                ds_canvas_line(c, ex, ey, ex - h * (ux * ca - uy * sa),
                               ey - h * (uy * ca + ux * sa), &ls);
                ds_canvas_line(c, ex, ey, ex - h * (ux * ca + uy * sa),
                               ey - h * (uy * ca - ux * sa), &ls);
            }
        }
    }
    ds_canvas_fill_rect(c, tx - bw, ty - bh, 2 * bw, 2 * bh, ds_rgb_hex(0xffffff, 0.85f));
    ds_text_style ts = {font, DS_ALIGN_CENTER, DS_VALIGN_MIDDLE, 0};
    ds_canvas_text(c, an->text, tx, ty, &ts, ink);
}

/* The minor ticks of a log axis labelled at every decade: 2..9 x 10^k
 * inside [lo, hi]; calls back with each value. */
static int minor_ticks(const ds_ticks *t, double lo, double hi, double *out, int max) {
    if (t->log != 1 || t->step != 1) return 0;
    int n = 0;
    for (int e = (int)floor(log10(lo)); e <= (int)ceil(log10(hi)) && n < max; e++)
        for (int m = 2; m <= 9 && n < max; m++) {
            const double v = m * pow10i(e);
            if (v >= lo && v <= hi) out[n++] = v;
        }
    return n;
}

/* Grid, frame, ticks, labels, letter and title of one panel. */
static void draw_axes(ds_canvas *c, const ds_panel *p, float ox, float oy, int grid_only) {
    const float s = p->fig->scale, tick_f = font_px(p->fig, TICK_FONT),
                label_f = font_px(p->fig, LABEL_FONT);
    const ds_plot_rect a = {p->lay.plot.x + ox, p->lay.plot.y + oy, p->lay.plot.w, p->lay.plot.h};
    ds_rgba ink = ds_rgb_hex(INK, 1), frame = ds_rgb_hex(FRAME, 1), grid = ds_rgb_hex(GRID, 1);
    char buf[64];
    float gw = fmaxf(1.0f, roundf(s));
    if (grid_only) {
        if (has_field(p)) return; /* the cells would cover it */
        for (int i = 0; i < p->lay.xticks.count; i++) {
            float x = floorf((float)map_x(p, ds_plot_tick_value(&p->lay.xticks, i))) + ox;
            if (x > a.x && x < a.x + a.w - 1) ds_canvas_fill_rect(c, x, a.y, gw, a.h, grid);
        }
        for (int i = 0; i < p->lay.yticks.count; i++) {
            float y = floorf((float)map_y(p, ds_plot_tick_value(&p->lay.yticks, i))) + oy;
            if (y > a.y && y < a.y + a.h - 1) ds_canvas_fill_rect(c, a.x, y, a.w, gw, grid);
        }
        return;
    }
    ds_canvas_stroke_rect(c, a.x, a.y, a.w, a.h, gw, frame);
    ds_text_style xt = {tick_f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0};
    ds_text_style yt = {tick_f, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0};
    float tl = TICK_LEN * s;
    for (int i = 0; i < p->lay.xticks.count; i++) {
        float x = floorf((float)map_x(p, ds_plot_tick_value(&p->lay.xticks, i))) + ox;
        ds_canvas_fill_rect(c, x, a.y + a.h, gw, tl, frame);
        if (p->xtick_labels) {
            ds_plot_tick_label(&p->lay.xticks, i, buf, sizeof buf);
            ds_canvas_text(c, buf, x + 0.5f * gw, a.y + a.h + tl + GAP * s, &xt, ink);
        }
    }
    for (int i = 0; i < p->lay.yticks.count; i++) {
        float y = floorf((float)map_y(p, ds_plot_tick_value(&p->lay.yticks, i))) + oy;
        ds_canvas_fill_rect(c, a.x - tl, y, tl, gw, frame);
        ds_plot_tick_label(&p->lay.yticks, i, buf, sizeof buf);
        ds_canvas_text(c, buf, a.x - tl - GAP * s, y + 0.5f * gw, &yt, ink);
    }
    double minor[8 * DS_TICKS_MAX];
    int nm =
        p->xlog ? minor_ticks(&p->lay.xticks, p->lay.x0, p->lay.x1, minor, 8 * DS_TICKS_MAX) : 0;
    for (int i = 0; i < nm; i++)
        ds_canvas_fill_rect(c, floorf((float)map_x(p, minor[i])) + ox, a.y + a.h, gw, 0.55f * tl,
                            frame);
    nm = p->ylog ? minor_ticks(&p->lay.yticks, p->lay.y0, p->lay.y1, minor, 8 * DS_TICKS_MAX) : 0;
    for (int i = 0; i < nm; i++)
        ds_canvas_fill_rect(c, a.x - 0.55f * tl, floorf((float)map_y(p, minor[i])) + oy, 0.55f * tl,
                            gw, frame);
    if (p->xlabel) {
        ds_text_style ls = {label_f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0};
        float y = a.y + a.h + tl + GAP * s + (p->xtick_labels ? tick_f * 0.95f + GAP * s : 0);
        ds_canvas_text(c, p->xlabel, a.x + 0.5f * a.w, y, &ls, ink);
    }
    if (p->ylabel) {
        ds_text_style ls = {label_f, DS_ALIGN_CENTER, DS_VALIGN_BOTTOM, 1.5707963f};
        float x = a.x - tl - GAP * s - p->ytick_w - GAP * s;
        ds_canvas_text(c, p->ylabel, x, a.y + 0.5f * a.h, &ls, ink);
    }
    float title_f = font_px(p->fig, TITLE_FONT), x = a.x;
    ds_text_style hs = {title_f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0};
    float base = a.y - GAP * s - 0.3f * title_f - p->header_extra;
    if (p->letter) {
        ds_canvas_text(c, p->letter, x, base, &hs, ink);
        x += text_w(p->letter, title_f) + 0.4f * title_f;
    }
    if (p->title) ds_canvas_text(c, p->title, x, base, &hs, ink);
}

static void draw_overlays(ds_canvas *c, const ds_panel *p, float ox, float oy, float *buf) {
    const float s = p->fig->scale;
    const ds_plot_rect a = {p->lay.plot.x + ox, p->lay.plot.y + oy, p->lay.plot.w, p->lay.plot.h};
    ds_canvas_push_clip(c, a.x, a.y, a.w, a.h);
    for (int i = 0; i < p->nh; i++) {
        float y = (float)map_y(p, p->h[i].y) + oy;
        ds_line_style ls = line_style(&p->h[i].st, s);
        buf[0] = a.x;
        buf[1] = y;
        buf[2] = a.x + a.w;
        buf[3] = y;
        ds_canvas_polyline(c, buf, 2, &ls);
    }
    if (isfinite(p->cursor)) {
        float x = (float)map_x(p, p->cursor) + ox;
        ds_line_style ls = ds_line_solid(1.25f * s, ds_rgb_hex(0x111111, 0.85f));
        ds_canvas_line(c, x, a.y, x, a.y + a.h, &ls);
        if (p->cursor_label) {
            ds_text_style ts = {font_px(p->fig, LEGEND_FONT), DS_ALIGN_LEFT, DS_VALIGN_TOP, 0};
            float w = text_w(p->cursor_label, font_px(p->fig, LEGEND_FONT));
            int left = x + 4 * s + w > a.x + a.w;
            if (left) ts.halign = DS_ALIGN_RIGHT;
            ds_canvas_text(c, p->cursor_label, left ? x - 4 * s : x + 4 * s, a.y + 4 * s, &ts,
                           ds_rgb_hex(INK, 1));
        }
    }
    ds_canvas_pop_clip(c);
    for (int i = 0; i < p->na; i++) draw_annotation(c, p, &p->a[i], ox, oy);
}

enum { SPARSE_BUF = 4096 };

int ds_figure_draw(ds_figure *f, ds_canvas *c, ds_plot_buffers *g, float ox, float oy,
                   ds_error *err) {
    int rc = ds_figure_layout(f, err);
    if (rc != DS_OK) return rc;
    size_t most_shades = 0;
    for (int i = 0; i < f->np; i++)
        if ((size_t)f->p[i].nsh > most_shades) most_shades = (size_t)f->p[i].nsh;
    float *buf = malloc(sizeof(float) * (2 * SPARSE_BUF + 2 * most_shades + (size_t)f->w));
    if (!buf) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory");
    float *intervals = buf + 2 * SPARSE_BUF, *cov = intervals + 2 * most_shades;
    ds_canvas_set_transform(c, ds_transform_identity());
    if (!f->on_white)
        rc =
            ds_canvas_clear_rect(c, ox, oy, (float)f->w, (float)f->h, ds_rgb_hex(0xffffff, 1), err);
    ds_contour ct;
    ds_contour_init(&ct);
    for (int i = 0; i < f->np && rc == DS_OK; i++) {
        ds_panel *p = &f->p[i];
        draw_shades(c, p, ox, oy, intervals, cov);
        draw_axes(c, p, ox, oy, 1);
        if (has_field(p)) { /* under the series: operating points stay on top */
            rc = draw_heatmap(g, c, p, ox, oy, err);
            if (rc == DS_OK) rc = draw_heat_overlays(c, p, ox, oy, &ct, buf, SPARSE_BUF, err);
        }
        const ds_plot_rect *a = &p->lay.plot;
        for (int k = 0; k < p->ns && rc == DS_OK; k++) {
            const series *s = &p->s[k];
            if (s->dense) {
                rc = ds_canvas_flush(c, err);
                raster_image im = canvas_image(c);
                if (rc == DS_OK) draw_dense(g, &im, ds_canvas_raster_pool(c), p, s, ox, oy);
            } else {
                ds_canvas_push_clip(c, a->x + ox, a->y + oy, a->w, a->h);
                draw_sparse(c, p, s, ox, oy, buf, SPARSE_BUF);
                ds_canvas_pop_clip(c);
            }
        }
    }
    ds_contour_free(&ct);
    for (int i = 0; i < f->np && rc == DS_OK; i++) {
        draw_overlays(c, &f->p[i], ox, oy, buf);
        draw_axes(c, &f->p[i], ox, oy, 0);
        if (has_field(&f->p[i])) draw_colorbar_axes(c, &f->p[i], ox, oy);
        draw_legend(c, &f->p[i], ox, oy);
    }
    if (rc == DS_OK && f->title) {
        ds_text_style ts = {font_px(f, FIG_TITLE_FONT), DS_ALIGN_CENTER, DS_VALIGN_TOP, 0};
        ds_canvas_text(c, f->title, ox + 0.5f * (float)f->w, oy + PAD * f->scale, &ts,
                       ds_rgb_hex(INK, 1));
    }
    if (rc == DS_OK && f->note) {
        ds_text_style ts = {font_px(f, NOTE_FONT), DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0};
        ds_canvas_text(c, f->note, ox + PAD * f->scale, oy + (float)f->h - PAD * f->scale, &ts,
                       ds_rgb_hex(NOTE_INK, 1));
    }
    if (rc == DS_OK) rc = ds_canvas_flush(c, err);
    free(buf);
    return rc;
}

/* ---- renderer ------------------------------------------------------------- */

struct ds_plot_renderer {
    ds_canvas *canvas;
    ds_plot_buffers *buffers;
    unsigned char *rgb;
    int w, h;
};

int ds_plot_renderer_create(int width, int height, int threads, ds_plot_renderer **out,
                            ds_error *err) {
    *out = NULL;
    if (width < 1 || height < 1)
        return ds_error_set(err, DS_ERR_RANGE, "plot: bad image size %dx%d", width, height);
    ds_plot_renderer *r = calloc(1, sizeof *r);
    if (!r) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory");
    r->w = width;
    r->h = height;
    int rc = ds_canvas_create(threads, &r->canvas, err);
    if (rc == DS_OK) rc = ds_plot_buffers_create(&r->buffers, err);
    if (rc == DS_OK && !(r->rgb = malloc((size_t)width * (size_t)height * 3)))
        rc =
            ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for a %dx%d image", width, height);
    if (rc != DS_OK) {
        ds_plot_renderer_free(r);
        return rc;
    }
    *out = r;
    return DS_OK;
}

void ds_plot_renderer_free(ds_plot_renderer *r) {
    if (!r) return;
    ds_plot_buffers_free(r->buffers);
    ds_canvas_free(r->canvas);
    free(r->rgb);
    free(r);
}

/* Begins r's canvas at width x height (its RGB image resized when the size
 * differs). */
static int renderer_begin(ds_plot_renderer *r, int width, int height, ds_error *err) {
    if (width != r->w || height != r->h) {
        unsigned char *q = realloc(r->rgb, (size_t)width * (size_t)height * 3);
        if (!q) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for an image");
        r->rgb = q;
        r->w = width;
        r->h = height;
    }
    ds_canvas_begin(r->canvas, r->w, r->h);
    return DS_OK;
}

/* What was drawn (rc: the drawing's status) into r's RGB image. */
static int renderer_finish(ds_plot_renderer *r, int rc, const unsigned char **rgb) {
    if (rc != DS_OK) return rc;
    ds_canvas_read_rgb(r->canvas, r->rgb);
    if (rgb) *rgb = r->rgb;
    return rc;
}

int ds_plot_renderer_render(ds_plot_renderer *r, ds_figure *f, const unsigned char **rgb,
                            ds_error *err) {
    if (rgb) *rgb = NULL;
    int rc = renderer_begin(r, f->w, f->h, err);
    if (rc == DS_OK) rc = ds_figure_draw(f, r->canvas, r->buffers, 0, 0, err);
    return renderer_finish(r, rc, rgb);
}

int ds_plot_renderer_draw(ds_plot_renderer *r, int width, int height,
                          int (*draw)(ds_canvas *c, void *user, ds_error *err), void *user,
                          const unsigned char **rgb, ds_error *err) {
    if (rgb) *rgb = NULL;
    if (width < 1 || height < 1)
        return ds_error_set(err, DS_ERR_RANGE, "plot: bad image size %dx%d", width, height);
    int rc = renderer_begin(r, width, height, err);
    if (rc == DS_OK) {
        ds_canvas_clear(r->canvas, ds_rgb_hex(0xffffff, 1));
        rc = draw(r->canvas, user, err);
    }
    if (rc == DS_OK) rc = ds_canvas_flush(r->canvas, err);
    return renderer_finish(r, rc, rgb);
}

void ds_figure_size(const ds_figure *f, int *width, int *height) {
    *width = f->w;
    *height = f->h;
}
