/* Heatmaps, colour bars, contour lines and log axes in the plot engine,
 * rendered offscreen and read back: each cell's centre pixel has its
 * colormap colour, failed cells are hatched and no others, the colour bar
 * is monotone in lightness, a contour of a linear field is where it should
 * be, log ticks sit at their logarithms, legend entries appear exactly when
 * flagged cells exist, markers sit above the cells.  Also writes
 * heatmap_demo.png, a two-panel figure of the kind the map command draws. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ds_figures.h"
#include "ds_plot.h"
#include "ds_colormap.h"
#include "ds_test.h"

/* ---- helpers ------------------------------------------------------------- */

static ds_plot_renderer *R; /* one context for every test (resized as needed) */
static int fig_w;           /* the width of the figure one_panel made last */

/* Renders f (made by one_panel) and gives its image and width. */
static const unsigned char *render(ds_figure *f, int *w) {
    ds_error err;
    const unsigned char *rgb = NULL;
    *w = fig_w;
    if (!R || ds_plot_renderer_render(R, f, &rgb, &err) != DS_OK) {
        fprintf(stderr, "render: %s\n", R ? err.message : "no renderer");
        return NULL;
    }
    return rgb;
}

static const unsigned char *pix(const unsigned char *img, int w, int x, int y) {
    return img + ((size_t)y * (size_t)w + (size_t)x) * 3;
}
static int lum(const unsigned char *p) { return (p[0] + p[1] + p[2]) / 3; }

/* The straight 8-bit colour the heatmap puts in a cell of value v (opaque). */
static void expected(const ds_colormap *m, double v, int out[3]) {
    ds_rgba c = ds_colormap_color(m, v);
    const float ch[3] = {c.r, c.g, c.b};
    for (int k = 0; k < 3; k++) out[k] = (int)(ch[k] * 255.0f + 0.5f);
}

static int close_to(const unsigned char *p, const int want[3], int tol) {
    return abs(p[0] - want[0]) <= tol && abs(p[1] - want[1]) <= tol && abs(p[2] - want[2]) <= tol;
}

/* CIELAB L* of an 8-bit sRGB pixel. */
static double lightness(const unsigned char *p) {
    double lin[3];
    for (int k = 0; k < 3; k++) {
        const double c = p[k] / 255.0;
        lin[k] = c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
    }
    const double y = 0.2126729 * lin[0] + 0.7151522 * lin[1] + 0.0721750 * lin[2];
    const double d = 6.0 / 29.0;
    return 116.0 * (y > d * d * d ? cbrt(y) : y / (3 * d * d) + 4.0 / 29.0) - 16.0;
}

static ds_figure *one_panel(int w, int h, ds_panel **p) {
    ds_error err;
    ds_figure *f = NULL;
    CHECK(ds_figure_create(w, h, 1, 1, &f, &err) == DS_OK);
    if (!f) return NULL;
    fig_w = w;
    ds_figure_scale(f, 1);
    *p = ds_figure_panel(f, 0);
    return f;
}

/* ---- log ticks ------------------------------------------------------------- */

static void label_is(const ds_ticks *t, int i, const char *want) {
    char buf[64];
    ds_plot_tick_label(t, i, buf, sizeof buf);
    if (strcmp(buf, want) != 0) fprintf(stderr, "tick %d: \"%s\", not \"%s\"\n", i, buf, want);
    CHECK(strcmp(buf, want) == 0);
}

static void test_log_ticks(void) {
    ds_ticks t;
    CHECK(ds_plot_log_ticks(1e5, 1e7, 6, &t) == DS_OK && t.log == 2 && t.count == 7 && t.sci);
    const double want[7] = {1e5, 2e5, 5e5, 1e6, 2e6, 5e6, 1e7};
    for (int i = 0; i < 7 && i < t.count; i++)
        CHECK_NEAR(ds_plot_tick_value(&t, i), want[i], want[i] * 1e-15);
    label_is(&t, 0, "10^{5}");
    label_is(&t, 1, "2\\times10^{5}");
    label_is(&t, 2, "5\\times10^{5}");
    label_is(&t, 6, "10^{7}");
    /* fewer wanted: decades */
    CHECK(ds_plot_log_ticks(1e5, 1e7, 4, &t) == DS_OK && t.log == 1 && t.count == 3);
    CHECK(ds_plot_tick_value(&t, 1) == 1e6);
    label_is(&t, 1, "10^{6}");
    /* eight decades in at most five ticks: every second decade */
    CHECK(ds_plot_log_ticks(1e-2, 1e6, 4, &t) == DS_OK && t.log == 1 && t.step == 2);
    CHECK(t.count == 5 && ds_plot_tick_value(&t, 0) == 1e-2 && ds_plot_tick_value(&t, 4) == 1e6);
    /* a gain from 1/2 to 2: 0.5, 1, 2, plain numbers */
    CHECK(ds_plot_log_ticks(0.5, 2, 5, &t) == DS_OK && t.log == 2 && t.count == 3 && !t.sci);
    label_is(&t, 0, "0.5");
    label_is(&t, 1, "1");
    label_is(&t, 2, "2");
    CHECK(ds_plot_log_ticks(3e4, 5e5, 6, &t) == DS_OK && t.log == 2 && t.count == 4);
    CHECK_NEAR(ds_plot_tick_value(&t, 0), 5e4, 1e-10);
    /* too narrow for 1-2-5: linear ticks, placed at their logarithms */
    CHECK(ds_plot_log_ticks(0.8, 1.25, 5, &t) == DS_OK && t.log == 0 && t.count >= 4);
    int one = 0;
    for (int i = 0; i < t.count; i++) one += ds_plot_tick_value(&t, i) == 1.0;
    CHECK(one == 1);
    /* reversed is the same; bad ranges are refused */
    ds_ticks u;
    CHECK(ds_plot_log_ticks(1e7, 1e5, 6, &u) == DS_OK && u.count == 7 && u.log == 2);
    CHECK(ds_plot_log_ticks(0, 10, 5, &t) == DS_ERR_RANGE && t.count == 0);
    CHECK(ds_plot_log_ticks(-1, 10, 5, &t) == DS_ERR_RANGE);
    CHECK(ds_plot_log_ticks(3, 3, 5, &t) == DS_ERR_RANGE);
    CHECK(ds_plot_log_ticks(1, (double)NAN, 5, &t) == DS_ERR_RANGE);
    CHECK(ds_plot_log_ticks(1, HUGE_VAL, 5, &t) == DS_ERR_RANGE);
    /* any range: increasing ticks inside it */
    int bad = 0;
    for (int k = 0; k < 300; k++) {
        const double lo = pow(10.0, -6 + 12 * fabs(sin(k * 1.3))),
                     hi = lo * pow(10.0, 0.05 + 7 * fabs(cos(k * 0.7)));
        if (ds_plot_log_ticks(lo, hi, 2 + k % 9, &t) != DS_OK || t.count < 1) {
            bad++;
            continue;
        }
        for (int i = 0; i < t.count; i++) {
            const double v = ds_plot_tick_value(&t, i);
            bad += !(v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9));
            bad += i > 0 && !(v > ds_plot_tick_value(&t, i - 1));
        }
        bad += t.count > 2 * (2 + k % 9) + 2;
    }
    CHECK(bad == 0);
}

/* ---- cells ----------------------------------------------------------------- */

/* Every cell's centre pixel has its colormap colour, and its edges lie
 * halfway to the neighbours (geometrically on a log axis). */
static void check_cells(int xlog) {
    enum { NX = 7, NY = 5 };
    const double lin_x[NX] = {0, 1, 3, 4, 7, 8, 10}, log_x[NX] = {1, 2, 5, 8, 30, 50, 100};
    const double *x = xlog ? log_x : lin_x, y[NY] = {0, 2, 3, 5, 6};
    double z[NX * NY];
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) z[j * NX + i] = 0.1 + 0.8 * (i * NY + j) / (NX * NY - 1.0);
    ds_panel *p = NULL;
    ds_figure *f = one_panel(640, 400, &p);
    if (!f) return;
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(0, 1, 0, &m, &err) == DS_OK);
    ds_panel_xlog(p, xlog);
    const ds_field fl = {x, y, NX, NY, z, NULL};
    ds_panel_heatmap(p, &fl, &m, "value");
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    CHECK(L.legend_entries == 0 && L.legend.w == 0);
    if (!img) {
        ds_figure_free(f);
        return;
    }
    int bad_centre = 0, bad_edge = 0;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            double cx, cy;
            ds_panel_layout_point(&L, x[i], y[j], &cx, &cy);
            int want[3];
            expected(&m, z[j * NX + i], want);
            bad_centre += !close_to(pix(img, w, (int)cx, (int)cy), want, 1);
            if (i + 1 < NX) { /* the edge to the right neighbour */
                const double mid = xlog ? sqrt(x[i] * x[i + 1]) : 0.5 * (x[i] + x[i + 1]);
                double ex, ey;
                ds_panel_layout_point(&L, mid, y[j], &ex, &ey);
                int right[3];
                expected(&m, z[j * NX + i + 1], right);
                bad_edge += !close_to(pix(img, w, (int)floor(ex - 1.0), (int)cy), want, 1);
                bad_edge += !close_to(pix(img, w, (int)floor(ex + 1.0), (int)cy), right, 1);
            }
        }
    CHECK(bad_centre == 0);
    CHECK(bad_edge == 0);
    /* the axes span the cells: the outer edges are mirrored half-spacings */
    const double x_lo = xlog ? x[0] * x[0] / sqrt(x[0] * x[1]) : x[0] - 0.5 * (x[1] - x[0]);
    CHECK_NEAR(L.x0, x_lo, 1e-9 * fabs(x_lo) + 1e-12);
    CHECK_NEAR(L.y1, 6.5, 1e-12);
    ds_figure_free(f);
}

/* A translucent no-data colour is blended over the background. */
static void check_translucent_nodata(void) {
    double x[2] = {0, 1}, y[2] = {0, 1}, z[4] = {0.2, (double)NAN, 0.4, 0.6};
    ds_panel *p = NULL;
    ds_figure *f = one_panel(640, 400, &p);
    if (!f) return;
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(0, 1, 0, &m, &err) == DS_OK);
    m.nodata = ds_rgb_hex(0xff0000, 0.5f);
    const ds_field fl = {x, y, 2, 2, z, NULL};
    ds_panel_heatmap(p, &fl, &m, NULL);
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    if (img) {
        double cx, cy;
        ds_panel_layout_point(&L, 1, 0, &cx, &cy);
        const int want[3] = {255, 128, 128}; /* half red over white */
        CHECK(close_to(pix(img, w, (int)cx, (int)cy), want, 1));
        int other[3];
        expected(&m, 0.6, other);
        ds_panel_layout_point(&L, 1, 1, &cx, &cy);
        CHECK(close_to(pix(img, w, (int)cx, (int)cy), other, 1));
    }
    ds_figure_free(f);
}

static void test_cells(void) {
    check_cells(0); /* opaque cells: copied */
    check_cells(1);
    check_translucent_nodata(); /* blended */
    ds_plot_renderer *one = R, *two = NULL;
    ds_error err;
    CHECK(ds_plot_renderer_create(640, 400, 2, &two, &err) == DS_OK);
    if (two) {
        R = two; /* drawn on two threads: the same cells */
        check_cells(0);
        check_cells(1);
        ds_plot_renderer_free(two);
        R = one;
    }
}

/* ---- failed and not-settled cells, legend entries -------------------------- */

enum { FX = 6, FY = 4 };

static ds_figure *flagged(const double *z, const unsigned char *status, const ds_colormap *m,
                          const double *x, const double *y) {
    ds_panel *p = NULL;
    ds_figure *f = one_panel(640, 400, &p);
    if (!f) return NULL;
    ds_panel_title(p, "flags");
    const ds_field fl = {x, y, FX, FY, z, status};
    ds_panel_heatmap(p, &fl, m, NULL);
    return f;
}

static void test_flags(void) {
    double x[FX], y[FY], z[FX * FY];
    unsigned char st[FX * FY];
    for (int i = 0; i < FX; i++) x[i] = i;
    for (int j = 0; j < FY; j++) y[j] = j;
    for (int k = 0; k < FX * FY; k++) {
        z[k] = 0.2 + 0.6 * k / (FX * FY);
        st[k] = DS_CELL_OK;
    }
    const int failed = 1 * FX + 2, unsettled = 2 * FX + 4;
    st[failed] = DS_CELL_FAILED;
    z[failed] = (double)NAN;
    st[unsettled] = DS_CELL_UNSETTLED;
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(0, 1, 0, &m, &err) == DS_OK);
    ds_figure *f = flagged(z, st, &m, x, y);
    if (!f) return;
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    CHECK(L.legend_entries == 2 && L.legend.w > 0);
    if (img) {
        const double half = 0.5 * L.to_px.sx; /* a cell's half width [px] */
        const double half_h = -0.5 * L.to_px.sy;
        int hatch_dark = 0, hatch_white = 0, other_bad = 0, other_seen = 0;
        for (int j = 0; j < FY; j++)
            for (int i = 0; i < FX; i++) {
                const int k = j * FX + i;
                if (k == unsettled) continue;
                double cx, cy;
                ds_panel_layout_point(&L, x[i], y[j], &cx, &cy);
                int want[3];
                expected(&m, z[k], want);
                for (int py = (int)(cy - half_h) + 3; py < (int)(cy + half_h) - 3; py++)
                    for (int px = (int)(cx - half) + 3; px < (int)(cx + half) - 3; px++) {
                        const unsigned char *q = pix(img, w, px, py);
                        if (k == failed) {
                            hatch_dark += lum(q) < 140;
                            hatch_white += lum(q) == 255;
                        } else if ((float)px > L.plot.x + 1 && (float)py > L.plot.y + 1 &&
                                   (float)px < L.plot.x + L.plot.w - 2 &&
                                   (float)py < L.plot.y + L.plot.h - 2) {
                            other_seen++;
                            other_bad += !close_to(q, want, 1); /* no hatching elsewhere */
                        }
                    }
            }
        CHECK(hatch_dark > 50 && hatch_white > 50);
        CHECK(other_seen > 1000 && other_bad == 0);
        /* the not-settled cell: a dark dot at its centre on its own colour */
        double ux, uy;
        ds_panel_layout_point(&L, x[unsettled % FX], y[unsettled / FX], &ux, &uy);
        CHECK(lum(pix(img, w, (int)ux, (int)uy)) < 60);
        int want[3];
        expected(&m, z[unsettled], want);
        CHECK(close_to(pix(img, w, (int)(ux + 0.6 * half), (int)uy), want, 1));
        /* the legend (its row above the plot) shows a hatch sample: dark and white */
        int ldark = 0;
        for (int py = (int)L.legend.y; py < (int)(L.legend.y + L.legend.h); py++)
            for (int px = (int)L.legend.x; px < (int)(L.legend.x + 30); px++)
                ldark += lum(pix(img, w, px, py)) < 140;
        CHECK(ldark > 5);
    }
    ds_figure_free(f);
    /* no flags: no entries; one kind: one; a label "" leaves its entry out */
    f = flagged(z, NULL, &m, x, y);
    CHECK(f && ds_figure_layout(f, &err) == DS_OK);
    if (f) {
        CHECK(ds_figure_panel_layout(f, 0, &L) == 0 && L.legend_entries == 0 && L.legend.w == 0);
        ds_figure_free(f);
    }
    st[unsettled] = DS_CELL_OK;
    f = flagged(z, st, &m, x, y);
    CHECK(f && ds_figure_layout(f, &err) == DS_OK);
    if (f) {
        CHECK(ds_figure_panel_layout(f, 0, &L) == 0 && L.legend_entries == 1);
        ds_panel_heatmap_labels(ds_figure_panel(f, 0), "", NULL);
        CHECK(ds_figure_layout(f, &err) == DS_OK && ds_figure_panel_layout(f, 0, &L) == 0);
        CHECK(L.legend_entries == 0);
        ds_figure_free(f);
    }
}

/* ---- the colour bar ------------------------------------------------------- */

static void check_bar(const ds_colormap *m) {
    double x[2] = {0, 1}, y[2] = {0, 1}, z[4] = {m->lo, m->hi, m->lo, m->hi};
    ds_panel *p = NULL;
    ds_figure *f = one_panel(640, 400, &p);
    if (!f) return;
    const ds_field fl = {x, y, 2, 2, z, NULL};
    ds_panel_heatmap(p, &fl, m, "gain");
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    const ds_plot_rect b = L.colorbar;
    CHECK(b.w >= 10 && b.h > 200);
    CHECK(b.x >= L.plot.x + L.plot.w + 4 && b.x + b.w < 640 - 30); /* room for its labels */
    CHECK(L.cticks.count >= 3);
    if (img && b.w > 0) {
        const int cx = (int)(b.x + 0.5f * b.w), top = (int)b.y + 2, bottom = (int)(b.y + b.h) - 3;
        int peak = top;
        for (int r = top; r <= bottom; r++)
            if (lightness(pix(img, w, cx, r)) > lightness(pix(img, w, cx, peak))) peak = r;
        int bad = 0;
        for (int r = top; r < bottom; r++) {
            const double d = lightness(pix(img, w, cx, r + 1)) - lightness(pix(img, w, cx, r));
            /* 8-bit rounding can flatten a step; it must never turn back */
            bad += r < peak ? d < -0.3 : d > 0.3;
        }
        CHECK(bad == 0);
        /* each row of the gradient is the map's colour at its height */
        for (int r = (int)b.y + 1; r < (int)(b.y + b.h) - 1; r += 7) {
            const double q = 1.0 - ((r - (int)b.y) + 0.5) / (double)b.h;
            int want[3];
            expected(m, ds_colormap_bar_value(m, q), want);
            bad += !close_to(pix(img, w, cx, r), want, 1);
        }
        CHECK(bad == 0);
        int hi[3], lo[3];
        expected(m, m->hi, hi);
        expected(m, m->lo, lo);
        CHECK(close_to(pix(img, w, cx, top - 1), hi, 8)); /* the ends: hi at the top */
        CHECK(close_to(pix(img, w, cx, bottom + 1), lo, 8));
        if (m->kind == DS_COLORMAP_COOLWARM) { /* lightest at the centre value */
            const double q = ds_colormap_bar_position(m, m->centre);
            CHECK(fabs(peak - ((double)b.y + (1 - q) * (double)b.h)) <= 2.5);
        } else {
            CHECK(peak == top); /* viridis: lightest at the top, the high end */
        }
        /* the tick at the centre (or the top) is drawn beside the bar */
        int dark = 0;
        for (int i = 0; i < L.cticks.count; i++) {
            const double q = ds_colormap_bar_position(m, ds_plot_tick_value(&L.cticks, i));
            const int ty = (int)floorf(b.y + 0.5f + (float)(1 - q) * (b.h - 1));
            dark += lum(pix(img, w, (int)(b.x + b.w) + 1, ty)) < 120;
        }
        CHECK(dark == L.cticks.count);
    }
    ds_figure_free(f);
}

static void test_colorbar(void) {
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(0, 40, 0, &m, &err) == DS_OK);
    check_bar(&m);
    CHECK(ds_colormap_diverging(0.7, 1, 1.8, 1, &m, &err) == DS_OK);
    check_bar(&m);
    CHECK(ds_colormap_diverging(-3, 0, 1, 0, &m, &err) == DS_OK);
    check_bar(&m);
}

/* ---- contour lines -------------------------------------------------------- */

/* The darkest pixel of row y between columns x0 and x1. */
static int darkest(const unsigned char *img, int w, int y, int x0, int x1) {
    int best = x0;
    for (int x = x0; x <= x1; x++)
        if (lum(pix(img, w, x, y)) < lum(pix(img, w, best, y))) best = x;
    return best;
}

/* A vertical contour line of z = f(x) at `level`: in every row it is the
 * darkest pixel, within 1 px of where the value is the level. */
static void check_vertical_line(int xlog) {
    enum { NX = 11, NY = 6 };
    double x[NX], y[NY], z[NX * NY];
    for (int i = 0; i < NX; i++) x[i] = xlog ? pow(10.0, 2 + 0.2 * i) : i;
    for (int j = 0; j < NY; j++) y[j] = j;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) z[j * NX + i] = xlog ? log10(x[i]) : x[i];
    const double level = xlog ? 3.3 : 3.7, at = xlog ? pow(10.0, 3.3) : 3.7;
    ds_panel *p = NULL;
    ds_figure *f = one_panel(640, 400, &p);
    if (!f) return;
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(0, 10, 0, &m, &err) == DS_OK);
    ds_panel_xlog(p, xlog);
    const ds_field fl = {x, y, NX, NY, z, NULL};
    ds_panel_heatmap(p, &fl, &m, NULL);
    ds_contour_lines_style cs = ds_contour_lines_style_default();
    cs.color = ds_rgb_hex(0x000000, 1);
    cs.labels = 0;
    ds_panel_contours(p, &level, 1, (double)NAN, &cs);
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    if (img) {
        double ex, ey0, ey1;
        ds_panel_layout_point(&L, at, y[0], &ex, &ey0);
        ds_panel_layout_point(&L, at, y[NY - 1], &ex, &ey1);
        int bad = 0, rows = 0;
        for (int r = (int)ey1 + 1; r < (int)ey0;
             r++, rows++) /* between the first and last grid rows */
            bad += abs(darkest(img, w, r, (int)L.plot.x + 3, (int)(L.plot.x + L.plot.w) - 4) -
                       (int)floor(ex)) > 1;
        CHECK(rows > 200 && bad == 0);
        /* beyond the outer grid points there is no line: the field is not extrapolated */
        CHECK(lum(pix(img, w, (int)floor(ex), (int)ey0 + 6)) > 60);
    }
    ds_figure_free(f);
}

/* A bold level is wider; labels break the line and sit on it. */
static void test_contours(void) {
    check_vertical_line(0);
    check_vertical_line(1);
    enum { NX = 11, NY = 6 };
    double x[NX], y[NY], z[NX * NY];
    for (int i = 0; i < NX; i++) x[i] = i;
    for (int j = 0; j < NY; j++) y[j] = j;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) z[j * NX + i] = x[i];
    ds_panel *p = NULL;
    ds_figure *f = one_panel(640, 400, &p);
    if (!f) return;
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(-20, 30, 0, &m, &err) == DS_OK); /* light cells: dark lines show */
    const ds_field fl = {x, y, NX, NY, z, NULL};
    ds_panel_heatmap(p, &fl, &m, NULL);
    const double levels[2] = {2.5, 7.5};
    ds_panel_contours(p, levels, 2, 7.5, NULL);
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    if (img) {
        double x1, x2, ytop, ybot;
        ds_panel_layout_point(&L, 2.5, 0, &x1, &ybot);
        ds_panel_layout_point(&L, 7.5, 5, &x2, &ytop);
        /* the width of each line: the commonest count of dark pixels across it */
        int hist_thin[10] = {0}, hist_bold[10] = {0}, gaps_thin = 0, gaps_bold = 0;
        for (int r = (int)ytop + 2; r < (int)ybot - 1; r++) {
            int nt = 0, nb = 0;
            for (int dx = -4; dx <= 4; dx++) {
                nt += lum(pix(img, w, (int)x1 + dx, r)) < 90;
                nb += lum(pix(img, w, (int)x2 + dx, r)) < 90;
            }
            hist_thin[nt]++;
            hist_bold[nb]++;
            /* under a label the line gives way to the label's halo and glyphs */
            gaps_thin += lum(pix(img, w, (int)x1, r)) >= 90;
            gaps_bold += lum(pix(img, w, (int)x2, r)) >= 90;
        }
        int thin = 0, bold = 0;
        for (int k = 1; k < 10; k++) {
            if (hist_thin[k] > hist_thin[thin]) thin = k;
            if (hist_bold[k] > hist_bold[bold]) bold = k;
        }
        CHECK(thin >= 1 && thin <= 2 && bold > thin);
        CHECK(gaps_thin > 5 && gaps_thin < 60);
        CHECK(gaps_bold > 5 && gaps_bold < 60);
    }
    ds_figure_free(f);
}

/* ---- log axes --------------------------------------------------------------- */

/* Tick marks sit where log10 puts them, worked out here from the plot
 * rectangle alone; decades are equally far apart; minor ticks at 2..9. */
static void test_log_axes(void) {
    ds_panel *p = NULL;
    ds_figure *f = one_panel(700, 420, &p);
    if (!f) return;
    ds_panel_xlog(p, 1);
    ds_panel_ylog(p, 1);
    ds_panel_xrange(p, 1e2, 1e6);
    ds_panel_yrange(p, 1e-3, 1e1);
    static double sx[3] = {1e3, -5, 1e5}, sy[3] = {1e-2, 1, 1};
    ds_series_style st = ds_series_style_default(0);
    st.marker = DS_MARKER_SQUARE;
    st.marker_size = 9;
    st.line = DS_PLOT_NO_LINE;
    st.color = ds_rgb_hex(0xff00ff, 1);
    ds_panel_series(p, NULL, ds_xy_arrays(sx, sy, 3), &st); /* x = -5 is left out */
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    CHECK(L.xlog && L.ylog && L.xticks.log == 1 && L.yticks.log == 1);
    CHECK(L.x0 == 1e2 && L.x1 == 1e6);
    if (img) {
        const double left = (double)L.plot.x + 0.5, span = (double)L.plot.w - 1.0;
        const double top = (double)L.plot.y + 0.5, vspan = (double)L.plot.h - 1.0;
        const int below = (int)(L.plot.y + L.plot.h) + 2, beside = (int)L.plot.x - 2;
        int bad = 0;
        for (int e = 2; e <= 6; e++) {
            const double X = left + span * (e - 2) / 4.0;
            bad += lum(pix(img, w, (int)floor(X), below)) > 100;     /* the tick */
            bad += lum(pix(img, w, (int)floor(X) + 4, below)) < 200; /* and only there */
        }
        for (int e = -3; e <= 1; e++) {
            const double Y = top + vspan * (1 - e) / 4.0;
            bad += lum(pix(img, w, beside, (int)floor(Y))) > 100;
        }
        /* minor ticks: 3 x 10^3 is one, 3.5 x 10^3 halfway to the next is not */
        const double m3 = left + span * (log10(3e3) - 2) / 4,
                     m35 = left + span * (log10(3.5e3) - 2) / 4;
        bad += lum(pix(img, w, (int)floor(m3), below - 1)) > 100;
        bad += lum(pix(img, w, (int)floor(m35), below - 1)) < 200;
        CHECK(bad == 0);
        /* the markers where the log axes put them */
        double mx, my;
        ds_panel_layout_point(&L, 1e5, 1, &mx, &my);
        CHECK_NEAR(mx, left + span * 0.75, 1e-9);
        CHECK_NEAR(my, top + vspan * 0.25, 1e-9);
        const unsigned char *q = pix(img, w, (int)mx, (int)my);
        CHECK(q[0] > 220 && q[1] < 40 && q[2] > 220);
        ds_panel_layout_point(&L, -5, 1, &mx, &my);
        CHECK(isnan(mx));
    }
    ds_figure_free(f);
}

/* ---- markers over the cells, errors ------------------------------------------ */

static void test_markers_and_errors(void) {
    double x[3] = {1, 2, 3}, y[3] = {1, 2, 3}, z[9] = {0, 1, 2, 3, 4, 5, 6, 7, 8};
    ds_panel *p = NULL;
    ds_figure *f = one_panel(500, 360, &p);
    if (!f) return;
    ds_panel_title(p, "markers");
    ds_colormap m;
    ds_error err;
    CHECK(ds_colormap_sequential(0, 8, 0, &m, &err) == DS_OK);
    const ds_field fl = {x, y, 3, 3, z, NULL};
    ds_panel_heatmap(p, &fl, &m, NULL);
    ds_panel_contours(p, NULL, 0, 4, NULL);
    static double mx[1] = {2}, my[1] = {2};
    ds_series_style st = ds_series_style_default(0);
    st.marker = DS_MARKER_SQUARE;
    st.marker_size = 10;
    st.line = DS_PLOT_NO_LINE;
    st.color = ds_rgb_hex(0xff00ff, 1);
    ds_panel_series(p, "operating point", ds_xy_arrays(mx, my, 1), &st);
    int w = 0;
    const unsigned char *img = render(f, &w);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    CHECK(L.legend_entries == 1 && L.legend.w > 0 && L.legend.y + L.legend.h <= L.plot.y);
    if (img) {
        double px, py;
        ds_panel_layout_point(&L, 2, 2, &px, &py);
        const unsigned char *q = pix(img, w, (int)px, (int)py);
        CHECK(q[0] > 220 && q[1] < 40 && q[2] > 220); /* above the cells and the bold contour */
        const unsigned char *again = NULL;
        unsigned char *copy = malloc((size_t)w * 360 * 3);
        if (copy) { /* drawing is deterministic */
            memcpy(copy, img, (size_t)w * 360 * 3);
            again = render(f, &w);
            CHECK(again && memcmp(copy, again, (size_t)w * 360 * 3) == 0);
            free(copy);
        }
    }
    ds_figure_free(f);
    /* bad grids are named, with the panel */
    const double bad_x[3] = {1, 3, 2};
    f = one_panel(500, 360, &p);
    if (!f) return;
    ds_field fb = {bad_x, y, 3, 3, z, NULL};
    ds_panel_heatmap(p, &fb, &m, NULL);
    CHECK(ds_figure_layout(f, &err) == DS_ERR_RANGE);
    CHECK(strstr(err.message, "panel 1") && strstr(err.message, "x[2]"));
    const double neg_x[3] = {-1, 2, 3};
    fb.x = neg_x;
    ds_panel_heatmap(p, &fb, &m, NULL);
    CHECK(ds_figure_layout(f, &err) == DS_OK); /* fine on a linear axis */
    ds_panel_xlog(p, 1);
    CHECK(ds_figure_layout(f, &err) == DS_ERR_RANGE && strstr(err.message, "positive"));
    fb.x = x;
    fb.nx = 0;
    ds_panel_xlog(p, 0);
    ds_panel_heatmap(p, &fb, &m, NULL);
    CHECK(ds_figure_layout(f, &err) == DS_ERR_RANGE);
    ds_figure_free(f);
}

/* ---- the demo ------------------------------------------------------------ */

enum { AX = 41, AY = 36, BX = 40, BY = 26 };

/* Panel (a): a stick/slip-severity-like field over rotary speed and ROP. */
static double severity(double omega, double v0) {
    const double o = (omega - 30) / 120, v = (v0 - 5) / 35;
    return 1.25 * exp(-2.2 * o) * (0.55 + 0.6 * v) + 0.08 * sin(5 * o + 3 * v);
}

/* Panel (b): an efficiency-gain-like field over the tool spring and lead angle. */
static double gain(double kb, double lead) {
    const double k = log10(kb) - 6, l = (lead - 45) / 25;
    return exp(0.35 - 0.45 * (k + 0.2) * (k + 0.2) - 0.5 * l * l + 0.25 * k * l);
}

typedef struct demo {
    double ax[AX], ay[AY], az[AX * AY];
    double bx[BX], by[BY], bz[BX * BY];
    unsigned char bs[BX * BY];
    double op_x[2], op_y[2], tool_x[1], tool_y[1];
} demo;

static void demo_data(demo *d) {
    for (int i = 0; i < AX; i++) d->ax[i] = 30 + 3.0 * i;
    for (int j = 0; j < AY; j++) d->ay[j] = 5 + 1.0 * j;
    for (int j = 0; j < AY; j++)
        for (int i = 0; i < AX; i++) d->az[j * AX + i] = severity(d->ax[i], d->ay[j]);
    for (int i = 0; i < BX; i++) d->bx[i] = pow(10.0, 5 + 2.0 * i / (BX - 1));
    for (int j = 0; j < BY; j++) d->by[j] = 20 + 2.0 * j;
    for (int j = 0; j < BY; j++)
        for (int i = 0; i < BX; i++) {
            const int k = j * BX + i;
            d->bz[k] = gain(d->bx[i], d->by[j]);
            d->bs[k] = DS_CELL_OK;
            /* a soft spring at a steep lead bounces the bit: no result */
            if (d->bx[i] < 2.2e5 && d->by[j] > 57 - 0.4 * i) {
                d->bs[k] = DS_CELL_FAILED;
                d->bz[k] = (double)NAN;
            } else if ((i * 7 + j * 3) % 23 == 0 && fabs(d->bz[k] - 1) < 0.12) {
                d->bs[k] = DS_CELL_UNSETTLED; /* near break-even the averages wander */
            }
        }
    d->op_x[0] = 50;
    d->op_x[1] = 120;
    d->op_y[0] = d->op_y[1] = 20;
    d->tool_x[0] = 9.5e5;
    d->tool_y[0] = 45;
}

static ds_figure *demo_figure(const demo *d, ds_colormap *seq, ds_colormap *div) {
    ds_error err;
    ds_figure *f = NULL;
    if (ds_figure_create(1280, 720, 1, 2, &f, &err) != DS_OK) return NULL;
    ds_figure_title(f, "Operating envelope and tool design (synthetic fields)");
    ds_figure_note(f, "Hatched: no result (the run failed); dots: averages not settled. "
                      "Markers: the paper's operating points and tool.");
    CHECK(ds_colormap_sequential(0, 1.6, 0, seq, &err) == DS_OK);
    CHECK(ds_colormap_diverging(0.6, 1, 1.6, 1, div, &err) == DS_OK);

    ds_panel *a = ds_figure_panel(f, 0);
    ds_panel_title(a, "torsional stick/slip severity");
    ds_panel_xlabel(a, "\\Omega_0 [rev/min]");
    ds_panel_ylabel(a, "V_0 [ft/hr]");
    const ds_field fa = {d->ax, d->ay, AX, AY, d->az, NULL};
    ds_panel_heatmap(a, &fa, seq, "(max - min bit speed) / 2\\Omega_0");
    ds_panel_contours(a, NULL, 0, (double)NAN, NULL);
    ds_series_style op = ds_series_style_default(6);
    op.line = DS_PLOT_NO_LINE;
    op.marker = DS_MARKER_DIAMOND;
    op.marker_size = 10;
    op.color = ds_rgb_hex(0xffffff, 1);
    ds_series_style op_in = op;
    op_in.color = ds_rgb_hex(0xd55e00, 1);
    ds_panel_series(a, "paper's operating points", ds_xy_arrays(d->op_x, d->op_y, 2), &op_in);

    ds_panel *b = ds_figure_panel(f, 1);
    ds_panel_title(b, "efficiency gain, tool / benchmark");
    ds_panel_xlabel(b, "K_b [N/m]");
    ds_panel_ylabel(b, "lead angle [\\deg]");
    ds_panel_xlog(b, 1);
    const ds_field fb = {d->bx, d->by, BX, BY, d->bz, d->bs};
    ds_panel_heatmap(b, &fb, div, "efficiency gain");
    ds_panel_contours(b, NULL, 0, 1.0, NULL);
    ds_series_style tool = op_in;
    tool.marker = DS_MARKER_CIRCLE;
    tool.color = ds_rgb_hex(0x000000, 1);
    ds_panel_series(b, "paper's tool", ds_xy_arrays(d->tool_x, d->tool_y, 1), &tool);
    return f;
}

static void test_demo(void) {
    demo *d = malloc(sizeof *d);
    if (!d) return;
    demo_data(d);
    ds_colormap seq, div;
    ds_figure *f = demo_figure(d, &seq, &div);
    CHECK(f != NULL);
    ds_plot_renderer *r = NULL;
    ds_error err;
    CHECK(ds_plot_renderer_create(1280, 720, 1, &r, &err) == DS_OK);
    const char *bin = getenv("DS_BINARY_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/heatmap_demo.png", bin ? bin : ".");
    int rc = r && f ? ds_figures_write_png(r, f, path, NULL, &err) : DS_ERR_GL;
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK);
    ds_plot_renderer_free(r);
    ds_figure_free(f);
    free(d);
}

int main(void) {
    test_log_ticks();
    ds_error err;
    CHECK(ds_plot_renderer_create(640, 400, 1, &R, &err) == DS_OK);
    test_cells();
    test_flags();
    test_colorbar();
    test_contours();
    test_log_axes();
    test_markers_and_errors();
    ds_plot_renderer_free(R);
    test_demo();
    return ds_test_finish();
}
