/* ds_plot: figures, panels, layout from font metrics, drawing.  Dense series
 * go through plot_series.* (a few quads per panel); the rest through
 * ds_canvas. */
#include "ds_plot.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ds_gl.h"
#include "ds_shader.h"
#include "gl_impl.h"

/* ---- style (pixels at scale 1) ------------------------------------------- */

#define INK 0x222222u        /* text */
#define FRAME 0x404040u      /* axes frame and ticks */
#define GRID 0xe3e3e3u       /* grid lines */
#define LEGEND_EDGE 0xc8c8c8u
#define NOTE_INK 0x555555u

static const float TICK_FONT = 12.0f, LABEL_FONT = 13.0f, TITLE_FONT = 14.0f;
static const float FIG_TITLE_FONT = 16.5f, LEGEND_FONT = 12.0f, NOTE_FONT = 11.5f;
static const float TICK_LEN = 5.0f, GAP = 4.0f, PAD = 10.0f;
static const float LEGEND_SAMPLE = 26.0f; /* length of a legend's line sample */
/* widest line [px] the dense-series shader draws (it reads one column either side) */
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
    if (!isfinite(lo) || !isfinite(hi) || !(hi - lo > 0) || !isfinite(hi - lo))
        return DS_ERR_RANGE;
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

double ds_plot_tick_value(const ds_ticks *t, int i) {
    double k = floor(t->first / t->step + 0.5) + i;
    double v = k * t->step;
    return k == 0 ? 0.0 : v;
}

void ds_plot_tick_label(const ds_ticks *t, int i, char *buf, size_t size) {
    if (size == 0) return;
    double v = ds_plot_tick_value(t, i);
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

/* Columns from u = (x*xs - ua) * ku, values v = y*ys*kv + bv.  Returns 1 if
 * the x values never decrease. */
static int column_ranges(const ds_xy *d, double ua, double ku, double kv, double bv, int cols,
                         float *lo, float *hi) {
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

void ds_plot_column_ranges(const double *x, const double *y, size_t n, size_t stride,
                           double x0, double x1, int cols, float *lo, float *hi) {
    if (cols < 1) return;
    ds_xy d = ds_xy_strided(x, y, n, stride, 1, 1);
    double ku = x1 != x0 ? cols / (x1 - x0) : 0;
    column_ranges(&d, x0, ku, 1, 0, cols, lo, hi);
}

/* ---- figure model -------------------------------------------------------- */

typedef struct series {
    char *label;
    ds_xy d;
    ds_series_style st;
    const double *yerr; /* error bar half-widths at d's stride and y scale; NULL: none */
    /* layout results */
    int dense;       /* drawn from columns by the shader */
    float *lo, *hi;  /* pixel spans per plot column (top-down y) */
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

typedef struct legend_entry {
    int kind;  /* 0 series, 1 hline, 2 shade */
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
    /* layout */
    ds_panel_layout lay;
    ds_legend_pos legend_used;
    legend_entry *le;
    int nle, cap_le;
    float left, right, top, bottom; /* margins [px] */
    float ytick_w;
};

struct ds_figure {
    int w, h, rows, cols;
    float scale;
    float text_scale; /* fonts only, on top of scale */
    char *title, *note;
    ds_panel *p;
    int np;
    ds_error error; /* sticky */
};

static void fig_fail(ds_figure *f, const char *what) {
    if (f->error.code == DS_OK) ds_error_set(&f->error, DS_ERR_NOMEM, "plot: out of memory %s", what);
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
        return ds_error_set(err, DS_ERR_RANGE, "plot: bad figure %dx%d px with %dx%d panels",
                            width, height, rows, cols);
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

void ds_panel_annotate(ds_panel *p, const char *markup, double x, double y, double tx,
                       double ty, int arrow) {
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

/* ---- layout -------------------------------------------------------------- */

static float text_w(const char *m, float size) { return m ? ds_font_measure(m, size).width : 0; }

/* Data extent of the panel's series (and reference lines for y). */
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
            x *= s->d.x_scale;
            y *= s->d.y_scale;
            if (!isfinite(x) || !isfinite(y)) continue;
            if (x < *x0) *x0 = x;
            if (x > *x1) *x1 = x;
            if (y < *y0) *y0 = y;
            if (y > *y1) *y1 = y;
        }
    }
    for (int k = 0; k < p->nh; k++)
        if (isfinite(p->h[k].y)) {
            *y0 = fmin(*y0, p->h[k].y);
            *y1 = fmax(*y1, p->h[k].y);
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

/* Ticks for an axis `len` px long, whose labels need `room_px` each. */
static void axis_ticks(double lo, double hi, float len, float per_tick, ds_ticks *t) {
    int target = (int)(len / per_tick);
    if (target < 2) target = 2;
    if (target > 10) target = 10;
    if (ds_plot_ticks(lo, hi, target, t) != DS_OK) memset(t, 0, sizeof *t);
}

/* x ticks whose labels do not collide: fewer ticks until they fit. */
static void x_axis_ticks(double lo, double hi, float len, float font, ds_ticks *t) {
    float per = 7.0f * font;
    for (int iter = 0; iter < 8; iter++) {
        axis_ticks(lo, hi, len, per, t);
        if (t->count < 2) return;
        float w = widest_tick_label(t, font);
        float spacing = len * (float)(t->step / (hi - lo));
        if (w + 1.5f * font <= spacing) return;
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
}

/* Size of the boxed (vertical) legend. */
static void legend_box_size(const ds_panel *p, float s, float *w, float *h) {
    float lw = 0;
    for (int i = 0; i < p->nle; i++) lw = fmaxf(lw, p->le[i].label_w);
    float pad = 6.0f * s;
    *w = 2 * pad + LEGEND_SAMPLE * s + 6.0f * s + lw;
    *h = 2 * pad + (float)p->nle * LEGEND_FONT * s * p->fig->text_scale * 1.45f - 0.45f * LEGEND_FONT * s * p->fig->text_scale;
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
        double y = p->h[k].y * p->lay.to_px.sy + p->lay.to_px.ty;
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
    float row_h = LEGEND_FONT * s * p->fig->text_scale * 1.2f;
    int above_ok = header_needed(p) && title_right + 20.0f * s + row_w <= a->x + a->w;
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
    if (want == DS_LEGEND_AUTO) {
        int best = 0, best_n = busy(p, &corner[0]);
        for (int k = 1; k < 4; k++) {
            int n = busy(p, &corner[k]);
            if (n < best_n) {
                best_n = n;
                best = k;
            }
        }
        want = best_n > 0 && above_ok ? DS_LEGEND_ABOVE : (ds_legend_pos)(DS_LEGEND_UPPER_RIGHT + best);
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
        int monotonic = column_ranges(&s->d, ua, t->sx, t->sy, t->ty, cols, s->lo, s->hi);
        /* the column shader reaches one column either side: lines up to
         * DENSE_MAX_WIDTH px; wider ones are drawn as strokes */
        s->dense = monotonic && s->st.line == DS_PLOT_SOLID && s->d.n >= (size_t)cols / 2 &&
                   s->st.marker < 0 && s->st.width * p->fig->scale <= DENSE_MAX_WIDTH;
    }
    return 1;
}

int ds_figure_layout(ds_figure *f, ds_error *err) {
    if (f->error.code != DS_OK) return ds_error_set(err, f->error.code, "%s", f->error.message);
    const float s = f->scale;
    const float tick_f = TICK_FONT * s * f->text_scale, label_f = LABEL_FONT * s * f->text_scale, title_f = TITLE_FONT * s * f->text_scale;
    float top = PAD * s, bottom = (float)f->h - PAD * s;
    if (f->title) top += FIG_TITLE_FONT * s * f->text_scale * 1.5f;
    if (f->note) bottom -= NOTE_FONT * s * f->text_scale * 1.6f;
    float cell_w = ((float)f->w - 2 * PAD * s) / (float)f->cols;
    float cell_h = (bottom - top) / (float)f->rows;
    /* pass 1: ranges, ticks and the margins they need */
    for (int i = 0; i < f->np; i++) {
        ds_panel *p = &f->p[i];
        double x0, x1, y0, y1;
        data_extent(p, &x0, &x1, &y0, &y1);
        settle_range(&x0, &x1, p->xr, 0.0);
        settle_range(&y0, &y1, p->yr, 0.05);
        p->lay.x0 = x0;
        p->lay.x1 = x1;
        p->lay.y0 = y0;
        p->lay.y1 = y1;
        p->top = header_needed(p) ? title_f * 1.35f + GAP * s : 0.6f * tick_f;
        p->bottom = TICK_LEN * s + GAP * s + (p->xtick_labels ? tick_f * 0.95f : 0) +
                    (p->xlabel ? GAP * s + label_f * 1.1f : 0) + 2.0f * s;
        float est_h = cell_h - p->top - p->bottom - 6.0f * s;
        axis_ticks(y0, y1, est_h, 2.6f * tick_f, &p->lay.yticks);
        p->ytick_w = widest_tick_label(&p->lay.yticks, tick_f);
        p->left = (p->ylabel ? label_f * 1.15f + GAP * s : 0) + p->ytick_w + GAP * s + TICK_LEN * s;
        p->right = 8.0f * s;
        if (p->xtick_labels) { /* the last x label is centred on the right edge */
            ds_ticks xt;
            x_axis_ticks(x0, x1, cell_w - p->left - 20.0f * s, tick_f, &xt);
            p->right = fmaxf(p->right, 0.5f * widest_tick_label(&xt, tick_f) + 3.0f * s);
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
                                "labels", f->w, f->h, f->rows, f->cols);
        x_axis_ticks(p->lay.x0, p->lay.x1, a->w, tick_f, &p->lay.xticks);
        /* the frame's border pixels hold the axis ends */
        p->lay.to_px = ds_transform_data_to_rect(p->lay.x0, p->lay.x1, p->lay.y0, p->lay.y1,
                                                 (double)a->x + 0.5, (double)a->y + 0.5,
                                                 (double)a->w - 1, (double)a->h - 1);
        if (!panel_columns(p)) break;
        build_legend(p, LEGEND_FONT * s * f->text_scale);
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

/* ---- GPU state for dense series ----------------------------------------- */

/* Columns per quad: few triangles, few idle fragments.  Quads start on
 * multiples of CHUNK pixels and their tops and bottoms on multiples of
 * BLOCK, so llvmpipe's 4x4 blocks inside them are whole: a partly covered
 * block is rasterised by the slow path and shaded for all 16 pixels. */
enum { CHUNK = 16, BLOCK = 4 };

static float snap_down(float y) { return floorf(y / BLOCK) * BLOCK; }
static float snap_up(float y) { return ceilf(y / BLOCK) * BLOCK; }

/* The column spans reach the shader through a uniform buffer of PIECE
 * columns (16 KiB: the least GL 3.3 allows, so every driver has it); a
 * wider series is drawn in pieces.  A uniform read is cheaper than the
 * texture fetch per pixel it replaced. */
enum { PIECE = 1024 };

struct ds_plot_gpu {
    GLuint program, vao, vbo, ubo;
    GLint u_target, u_x0, u_height, u_hw, u_color;
    float quads[12 * (PIECE / CHUNK)]; /* one piece's: 12 floats (two triangles) per chunk */
    float spans[4 * PIECE];            /* one piece's columns, as the buffer holds them */
};

int ds_plot_gpu_create(ds_plot_gpu **out, ds_error *err) {
    *out = NULL;
    ds_plot_gpu *g = calloc(1, sizeof *g);
    if (!g) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory");
    int rc = ds_shader_program("plot_series.vert", "plot_series.frag", &g->program, err);
    if (rc != DS_OK) {
        free(g);
        return rc;
    }
    GLuint pr = g->program;
    g->u_target = glGetUniformLocation(pr, "u_target");
    g->u_x0 = glGetUniformLocation(pr, "u_x0");
    g->u_height = glGetUniformLocation(pr, "u_height");
    g->u_hw = glGetUniformLocation(pr, "u_hw");
    g->u_color = glGetUniformLocation(pr, "u_color");
    const GLuint block = glGetUniformBlockIndex(pr, "Columns");
    if (block != GL_INVALID_INDEX) glUniformBlockBinding(pr, block, 0);
    glGenVertexArrays(1, &g->vao);
    glGenBuffers(1, &g->vbo);
    glGenBuffers(1, &g->ubo);
    glBindVertexArray(g->vao);
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), (const void *)0);
    glBindVertexArray(0);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR || g->u_color < 0 || block == GL_INVALID_INDEX) {
        ds_plot_gpu_free(g);
        return ds_error_set(err, DS_ERR_GL, "plot: cannot set up the series program: %s",
                            e != GL_NO_ERROR ? ds_gl_error_name(e) : "uniform not found");
    }
    *out = g;
    return DS_OK;
}

void ds_plot_gpu_free(ds_plot_gpu *g) {
    if (!g) return;
    if (g->vao) glDeleteVertexArrays(1, &g->vao);
    if (g->vbo) glDeleteBuffers(1, &g->vbo);
    if (g->ubo) glDeleteBuffers(1, &g->ubo);
    ds_shader_delete(g->program);
    free(g);
}

/* An empty span: its distance to any pixel is huge, with no test in the
 * shader. */
static const float EMPTY_LO = 1e15f, EMPTY_HI = -1e15f;

/* Columns c0 .. c0+n of s into g->spans: each column's span (offset by the
 * drawing origin oy) and the union of its two neighbours' spans. */
static void piece_spans(ds_plot_gpu *g, const series *s, int c0, int n, float oy) {
    for (int i = 0; i < n; i++) {
        const int c = c0 + i;
        float lo = EMPTY_LO, hi = EMPTY_HI, nlo = EMPTY_LO, nhi = EMPTY_HI;
        if (s->lo[c] <= s->hi[c]) {
            lo = s->lo[c] + oy;
            hi = s->hi[c] + oy;
        }
        for (int j = c - 1; j <= c + 1; j += 2)
            if (j >= 0 && j < s->cols && s->lo[j] <= s->hi[j]) {
                nlo = fminf(nlo, s->lo[j] + oy);
                nhi = fmaxf(nhi, s->hi[j] + oy);
            }
        float *t = g->spans + 4 * i;
        t[0] = lo;
        t[1] = hi;
        t[2] = nlo;
        t[3] = nhi;
    }
}

/* Draws one dense series as quads over strips of CHUNK columns, each only
 * as tall as the spans that can reach it, piece by piece. */
static void draw_dense(ds_plot_gpu *g, const ds_panel *p, const series *s, float ox, float oy,
                       int target_w, int target_h) {
    const ds_plot_rect *a = &p->lay.plot;
    float hw = 0.5f * s->st.width * p->fig->scale, alpha = 1.0f;
    if (hw < 0.5f) {
        alpha = 2.0f * hw;
        hw = 0.5f;
    }
    /* chunks start at multiples of CHUNK framebuffer pixels, pieces at
     * multiples of PIECE columns of chunks */
    const float x_first = a->x + ox;
    const int shift = ((int)x_first % CHUNK + CHUNK) % CHUNK;
    const int nchunks = (s->cols + shift + CHUNK - 1) / CHUNK, per_piece = PIECE / CHUNK;
    glUseProgram(g->program);
    glUniform2f(g->u_target, (float)target_w, (float)target_h);
    glUniform1f(g->u_height, (float)target_h);
    glUniform1f(g->u_hw, hw);
    glUniform4f(g->u_color, s->st.color.r, s->st.color.g, s->st.color.b, s->st.color.a * alpha);
    glBindVertexArray(g->vao);
    glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, g->ubo);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
    const float top = a->y + oy, bot = a->y + a->h + oy;
    for (int ch0 = 0; ch0 < nchunks; ch0 += per_piece) {
        const int ch1 = ch0 + per_piece < nchunks ? ch0 + per_piece : nchunks;
        int nq = 0;
        for (int ch = ch0; ch < ch1; ch++) {
            int c0 = ch * CHUNK - shift, c1 = c0 + CHUNK < s->cols ? c0 + CHUNK : s->cols;
            if (c0 < 0) c0 = 0;
            float lo = INFINITY, hi = -INFINITY;
            for (int c = c0 - 1; c < c1 + 1; c++) { /* a neighbour reaches 1 column */
                if (c < 0 || c >= s->cols || !(s->lo[c] <= s->hi[c])) continue;
                lo = fminf(lo, s->lo[c]);
                hi = fmaxf(hi, s->hi[c]);
            }
            if (!(lo <= hi)) continue;
            float y0 = fmaxf(snap_down(lo - hw - 1.0f + oy), top);
            float y1 = fminf(snap_up(hi + hw + 1.0f + oy), bot);
            if (!(y1 > y0)) continue;
            float x0 = x_first + (float)c0, x1 = x_first + (float)c1;
            float *q = g->quads + (size_t)nq * 12;
            if (nq > 0 && q[-12 + 2] == x0 && q[-12 + 1] == y0 && q[-12 + 11] == y1) {
                q[-12 + 2] = q[-12 + 8] = q[-12 + 10] = x1; /* widen the previous quad */
                continue;
            }
            float v[12] = {x0, y0, x1, y0, x0, y1, x0, y1, x1, y0, x1, y1};
            memcpy(q, v, sizeof v);
            nq++;
        }
        if (nq == 0) continue;
        int first = ch0 * CHUNK - shift, last = ch1 * CHUNK - shift;
        if (first < 0) first = 0;
        if (last > s->cols) last = s->cols;
        piece_spans(g, s, first, last - first, oy);
        glBufferData(GL_UNIFORM_BUFFER, (GLsizeiptr)sizeof g->spans, g->spans, GL_STREAM_DRAW);
        glUniform1f(g->u_x0, x_first + (float)first);
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)nq * 12 * sizeof(float)), g->quads,
                     GL_STREAM_DRAW);
        glDrawArrays(GL_TRIANGLES, 0, nq * 6);
    }
    glBindVertexArray(0);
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
    if (st->hollow) ds_canvas_marker(c, (ds_marker)st->marker, x, y, 0.5f * size, ds_rgb_hex(0xffffff, 1));
}

/* Sparse or non-monotonic series: the polyline thinned to points at least
 * 0.4 px apart (the line stays within that of the data), then markers. */
static void draw_sparse(ds_canvas *c, const ds_panel *p, const series *s, float ox, float oy,
                        float *buf, int cap) {
    float sc = p->fig->scale;
    const ds_transform *t = &p->lay.to_px;
    ds_line_style ls = line_style(&s->st, sc);
    const char *px = (const char *)s->d.x, *py = (const char *)s->d.y;
    int n = 0;
    float lx = 0, ly = 0;
    for (size_t i = 0; i < s->d.n; i++) {
        double x, y;
        memcpy(&x, px + i * s->d.stride, sizeof x);
        memcpy(&y, py + i * s->d.stride, sizeof y);
        float X = (float)(x * s->d.x_scale * t->sx + t->tx) + ox;
        float Y = (float)(y * s->d.y_scale * t->sy + t->ty) + oy;
        int finite = isfinite(X) && isfinite(Y);
        if (s->yerr && finite) {
            double e;
            memcpy(&e, (const char *)s->yerr + i * s->d.stride, sizeof e);
            const float E = (float)fabs(e * s->d.y_scale * t->sy), tick = 3.0f * sc;
            if (E > 0.5f) {
                ds_line_style bar = ds_line_solid(1.2f * sc, s->st.color);
                ds_canvas_line(c, X, Y - E, X, Y + E, &bar);
                ds_canvas_line(c, X - tick, Y - E, X + tick, Y - E, &bar);
                ds_canvas_line(c, X - tick, Y + E, X + tick, Y + E, &bar);
            }
        }
        if (s->st.marker >= 0 && finite) {
            if (s->st.line == DS_PLOT_NO_LINE) /* a white halo keeps points visible on lines */
                ds_canvas_marker(c, (ds_marker)s->st.marker, X, Y, (s->st.marker_size + 4) * sc,
                                 ds_rgb_hex(0xffffff, 1));
            draw_marker(c, &s->st, X, Y, s->st.marker_size * sc);
        }
        if (s->st.line == DS_PLOT_NO_LINE) continue;
        if (finite && n > 0 && i + 1 < s->d.n && isfinite(buf[2 * n - 2]) &&
            fabsf(X - lx) < 0.4f && fabsf(Y - ly) < 0.4f)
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
    const ds_transform *t = &p->lay.to_px;
    const int cols = (int)a->w;
    const float top = a->y + oy, bottom = a->y + a->h + oy;
    for (int g0 = 0; g0 < p->nsh;) {
        int g1 = g0 + 1; /* a group: consecutive shades of one colour */
        while (g1 < p->nsh && memcmp(&p->sh[g1].color, &p->sh[g0].color, sizeof(ds_rgba)) == 0)
            g1++;
        int n = 0, sorted = 1;
        for (int i = g0; i < g1; i++) {
            double u0 = p->sh[i].x0 * t->sx + t->tx - (double)a->x;
            double u1 = p->sh[i].x1 * t->sx + t->tx - (double)a->x;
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

static void legend_sample(ds_canvas *c, const ds_panel *p, const legend_entry *e, float x,
                          float y, float s) {
    float len = LEGEND_SAMPLE * s;
    if (e->kind == 2) {
        float hh = 0.45f * LEGEND_FONT * s * p->fig->text_scale;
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
    return e->kind == 0 ? p->s[e->index].label : e->kind == 1 ? p->h[e->index].label
                                                              : p->sh[e->index].label;
}

static void draw_legend(ds_canvas *c, const ds_panel *p, float ox, float oy) {
    if (p->legend_used == DS_LEGEND_NONE) return;
    float s = p->fig->scale, font = LEGEND_FONT * s * p->fig->text_scale;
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

static void draw_annotation(ds_canvas *c, const ds_panel *p, const annot *an, float ox,
                            float oy) {
    float s = p->fig->scale, font = LEGEND_FONT * s * p->fig->text_scale;
    const ds_transform *t = &p->lay.to_px;
    float tx = (float)(an->tx * t->sx + t->tx) + ox, ty = (float)(an->ty * t->sy + t->ty) + oy;
    float x = (float)(an->x * t->sx + t->tx) + ox, y = (float)(an->y * t->sy + t->ty) + oy;
    if (!isfinite(tx) || !isfinite(ty)) return;
    ds_text_metrics m = ds_font_measure(an->text, font);
    float bw = 0.5f * m.width + 3.0f * s, bh = 0.5f * 0.7f * font + 4.0f * s;
    ds_rgba ink = ds_rgb_hex(INK, 1);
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
                ds_canvas_line(c, ex, ey, ex - h * (ux * ca - uy * sa), ey - h * (uy * ca + ux * sa),
                               &ls);
                ds_canvas_line(c, ex, ey, ex - h * (ux * ca + uy * sa), ey - h * (uy * ca - ux * sa),
                               &ls);
            }
        }
    }
    ds_canvas_fill_rect(c, tx - bw, ty - bh, 2 * bw, 2 * bh, ds_rgb_hex(0xffffff, 0.85f));
    ds_text_style ts = {font, DS_ALIGN_CENTER, DS_VALIGN_MIDDLE, 0};
    ds_canvas_text(c, an->text, tx, ty, &ts, ink);
}

/* Grid, frame, ticks, labels, letter and title of one panel. */
static void draw_axes(ds_canvas *c, const ds_panel *p, float ox, float oy, int grid_only) {
    const float s = p->fig->scale, tick_f = TICK_FONT * s * p->fig->text_scale, label_f = LABEL_FONT * s * p->fig->text_scale;
    const ds_plot_rect a = {p->lay.plot.x + ox, p->lay.plot.y + oy, p->lay.plot.w, p->lay.plot.h};
    const ds_transform *t = &p->lay.to_px;
    ds_rgba ink = ds_rgb_hex(INK, 1), frame = ds_rgb_hex(FRAME, 1), grid = ds_rgb_hex(GRID, 1);
    char buf[64];
    float gw = fmaxf(1.0f, roundf(s));
    if (grid_only) {
        for (int i = 0; i < p->lay.xticks.count; i++) {
            float x = floorf((float)(ds_plot_tick_value(&p->lay.xticks, i) * t->sx + t->tx)) + ox;
            if (x > a.x && x < a.x + a.w - 1) ds_canvas_fill_rect(c, x, a.y, gw, a.h, grid);
        }
        for (int i = 0; i < p->lay.yticks.count; i++) {
            float y = floorf((float)(ds_plot_tick_value(&p->lay.yticks, i) * t->sy + t->ty)) + oy;
            if (y > a.y && y < a.y + a.h - 1) ds_canvas_fill_rect(c, a.x, y, a.w, gw, grid);
        }
        return;
    }
    ds_canvas_stroke_rect(c, a.x, a.y, a.w, a.h, gw, frame);
    ds_text_style xt = {tick_f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0};
    ds_text_style yt = {tick_f, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0};
    float tl = TICK_LEN * s;
    for (int i = 0; i < p->lay.xticks.count; i++) {
        float x = floorf((float)(ds_plot_tick_value(&p->lay.xticks, i) * t->sx + t->tx)) + ox;
        ds_canvas_fill_rect(c, x, a.y + a.h, gw, tl, frame);
        if (p->xtick_labels) {
            ds_plot_tick_label(&p->lay.xticks, i, buf, sizeof buf);
            ds_canvas_text(c, buf, x + 0.5f * gw, a.y + a.h + tl + GAP * s, &xt, ink);
        }
    }
    for (int i = 0; i < p->lay.yticks.count; i++) {
        float y = floorf((float)(ds_plot_tick_value(&p->lay.yticks, i) * t->sy + t->ty)) + oy;
        ds_canvas_fill_rect(c, a.x - tl, y, tl, gw, frame);
        ds_plot_tick_label(&p->lay.yticks, i, buf, sizeof buf);
        ds_canvas_text(c, buf, a.x - tl - GAP * s, y + 0.5f * gw, &yt, ink);
    }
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
    float title_f = TITLE_FONT * s * p->fig->text_scale, x = a.x;
    ds_text_style hs = {title_f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0};
    float base = a.y - GAP * s - 0.3f * title_f;
    if (p->letter) {
        ds_canvas_text(c, p->letter, x, base, &hs, ink);
        x += text_w(p->letter, title_f) + 0.4f * title_f;
    }
    if (p->title) ds_canvas_text(c, p->title, x, base, &hs, ink);
}

static void draw_overlays(ds_canvas *c, const ds_panel *p, float ox, float oy, float *buf) {
    const float s = p->fig->scale;
    const ds_plot_rect a = {p->lay.plot.x + ox, p->lay.plot.y + oy, p->lay.plot.w, p->lay.plot.h};
    const ds_transform *t = &p->lay.to_px;
    ds_canvas_push_clip(c, a.x, a.y, a.w, a.h);
    for (int i = 0; i < p->nh; i++) {
        float y = (float)(p->h[i].y * t->sy + t->ty) + oy;
        ds_line_style ls = line_style(&p->h[i].st, s);
        buf[0] = a.x;
        buf[1] = y;
        buf[2] = a.x + a.w;
        buf[3] = y;
        ds_canvas_polyline(c, buf, 2, &ls);
    }
    if (isfinite(p->cursor)) {
        float x = (float)(p->cursor * t->sx + t->tx) + ox;
        ds_line_style ls = ds_line_solid(1.25f * s, ds_rgb_hex(0x111111, 0.85f));
        ds_canvas_line(c, x, a.y, x, a.y + a.h, &ls);
        if (p->cursor_label) {
            ds_text_style ts = {LEGEND_FONT * s * p->fig->text_scale, DS_ALIGN_LEFT, DS_VALIGN_TOP, 0};
            float w = text_w(p->cursor_label, LEGEND_FONT * s * p->fig->text_scale);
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

int ds_figure_draw(ds_figure *f, ds_canvas *c, ds_plot_gpu *g, float ox, float oy,
                   ds_error *err) {
    int rc = ds_figure_layout(f, err);
    if (rc != DS_OK) return rc;
    GLint vp[4];
    glGetIntegerv(GL_VIEWPORT, vp);
    int tw = vp[2], th = vp[3];
    size_t most_shades = 0;
    for (int i = 0; i < f->np; i++)
        if ((size_t)f->p[i].nsh > most_shades) most_shades = (size_t)f->p[i].nsh;
    float *buf = malloc(sizeof(float) * (2 * SPARSE_BUF + 2 * most_shades + (size_t)f->w));
    if (!buf) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory");
    float *intervals = buf + 2 * SPARSE_BUF, *cov = intervals + 2 * most_shades;
    ds_canvas_set_transform(c, ds_transform_identity());
    rc = ds_canvas_clear_rect(c, ox, oy, (float)f->w, (float)f->h, ds_rgb_hex(0xffffff, 1), err);
    for (int i = 0; i < f->np && rc == DS_OK; i++) {
        ds_panel *p = &f->p[i];
        draw_shades(c, p, ox, oy, intervals, cov);
        draw_axes(c, p, ox, oy, 1);
        const ds_plot_rect *a = &p->lay.plot;
        for (int k = 0; k < p->ns && rc == DS_OK; k++) {
            const series *s = &p->s[k];
            if (s->dense) {
                rc = ds_canvas_flush(c, err);
                if (rc == DS_OK) draw_dense(g, p, s, ox, oy, tw, th);
                /* hands what is queued to llvmpipe's rasteriser threads, which
                 * then work while this thread builds the next panel */
                glFlush();
            } else {
                ds_canvas_push_clip(c, a->x + ox, a->y + oy, a->w, a->h);
                draw_sparse(c, p, s, ox, oy, buf, SPARSE_BUF);
                ds_canvas_pop_clip(c);
            }
        }
    }
    for (int i = 0; i < f->np && rc == DS_OK; i++) {
        draw_overlays(c, &f->p[i], ox, oy, buf);
        draw_axes(c, &f->p[i], ox, oy, 0);
        draw_legend(c, &f->p[i], ox, oy);
    }
    if (rc == DS_OK && f->title) {
        ds_text_style ts = {FIG_TITLE_FONT * f->scale * f->text_scale, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0};
        ds_canvas_text(c, f->title, ox + 0.5f * (float)f->w, oy + PAD * f->scale, &ts,
                       ds_rgb_hex(INK, 1));
    }
    if (rc == DS_OK && f->note) {
        ds_text_style ts = {NOTE_FONT * f->scale * f->text_scale, DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0};
        ds_canvas_text(c, f->note, ox + PAD * f->scale, oy + (float)f->h - PAD * f->scale, &ts,
                       ds_rgb_hex(NOTE_INK, 1));
    }
    if (rc == DS_OK) rc = ds_canvas_flush(c, err);
    free(buf);
    return rc;
}

/* ---- renderer ------------------------------------------------------------- */

struct ds_plot_renderer {
    ds_gl *gl;
    ds_canvas *canvas;
    ds_plot_gpu *gpu;
    unsigned char *rgb;
    int w, h;
};

int ds_plot_renderer_create(int width, int height, int samples, ds_plot_renderer **out,
                            ds_error *err) {
    *out = NULL;
    ds_plot_renderer *r = calloc(1, sizeof *r);
    if (!r) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory");
    r->w = width;
    r->h = height;
    int rc = ds_gl_create(width, height, samples, &r->gl, err);
    if (rc == DS_OK) rc = ds_canvas_create(&r->canvas, err);
    if (rc == DS_OK) rc = ds_plot_gpu_create(&r->gpu, err);
    if (rc == DS_OK && !(r->rgb = malloc((size_t)width * (size_t)height * 3)))
        rc = ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for a %dx%d image", width, height);
    if (rc != DS_OK) {
        ds_plot_renderer_free(r);
        return rc;
    }
    *out = r;
    return DS_OK;
}

void ds_plot_renderer_free(ds_plot_renderer *r) {
    if (!r) return;
    if (r->gl) ds_gl_bind(r->gl);
    ds_plot_gpu_free(r->gpu);
    ds_canvas_free(r->canvas);
    ds_gl_free(r->gl);
    free(r->rgb);
    free(r);
}

int ds_plot_renderer_render(ds_plot_renderer *r, ds_figure *f, const unsigned char **rgb,
                            ds_error *err) {
    if (rgb) *rgb = NULL;
    ds_gl_bind(r->gl);
    if (f->w != r->w || f->h != r->h) {
        unsigned char *q = realloc(r->rgb, (size_t)f->w * (size_t)f->h * 3);
        if (!q) return ds_error_set(err, DS_ERR_NOMEM, "plot: out of memory for an image");
        r->rgb = q;
        int rc = ds_gl_resize(r->gl, f->w, f->h, err);
        if (rc != DS_OK) return rc;
        r->w = f->w;
        r->h = f->h;
    }
    ds_canvas_begin(r->canvas, r->w, r->h);
    int rc = ds_figure_draw(f, r->canvas, r->gpu, 0, 0, err);
    if (rc == DS_OK) rc = ds_gl_read_rgb(r->gl, r->rgb, err);
    if (rgb && rc == DS_OK) *rgb = r->rgb;
    return rc;
}

void ds_figure_size(const ds_figure *f, int *width, int *height) {
    *width = f->w;
    *height = f->h;
}
