/* ds_plot: nice ticks (edge cases), min/max decimation keeps a one-sample
 * spike, and a rendered figure read back from PNG has its frame, a known
 * data point and its legend box where the layout says.  Pixel checks are
 * tolerant (anti-aliasing may change with Mesa). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ds_figures.h"
#include "ds_plot.h"
#include "ds_test.h"

static int is_nice(double step) {
    double e = floor(log10(step));
    double m = step / pow(10.0, e);
    return fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9 || fabs(m - 10) < 1e-9;
}

/* The invariants every tick set must satisfy. */
static void check_ticks(double lo, double hi, int target) {
    ds_ticks t;
    CHECK(ds_plot_ticks(lo, hi, target, &t) == DS_OK);
    CHECK(is_nice(t.step));
    CHECK(t.count >= 2 && t.count <= DS_TICKS_MAX);
    double a = fmin(lo, hi), b = fmax(lo, hi), tol = 1e-9 * t.step;
    CHECK(ds_plot_tick_value(&t, 0) >= a - tol);
    CHECK(ds_plot_tick_value(&t, t.count - 1) <= b + tol);
    CHECK(ds_plot_tick_value(&t, 0) - t.step < a + tol);           /* none missing at the start */
    CHECK(ds_plot_tick_value(&t, t.count - 1) + t.step > b - tol); /* nor at the end */
    CHECK(abs(t.count - (target + 1)) <= target);                  /* near the request */
    char buf[64];
    for (int i = 0; i < t.count; i++) {
        ds_plot_tick_label(&t, i, buf, sizeof buf);
        CHECK(buf[0] != 0);
        CHECK(ds_plot_tick_value(&t, i) < 0 || buf[0] != '-'); /* no "-0" */
    }
}

static void test_ticks(void) {
    ds_ticks t;
    CHECK(ds_plot_ticks(0, 400, 8, &t) == DS_OK);
    CHECK_NEAR(t.step, 50, 1e-12);
    CHECK(t.count == 9);
    char buf[64];
    ds_plot_tick_label(&t, 8, buf, sizeof buf);
    CHECK(strcmp(buf, "400") == 0);
    CHECK(ds_plot_ticks(0, 1, 5, &t) == DS_OK);
    CHECK_NEAR(t.step, 0.2, 1e-12);
    ds_plot_tick_label(&t, 3, buf, sizeof buf);
    CHECK(strcmp(buf, "0.6") == 0);
    /* negative, crossing zero: zero is labelled "0", not "-0.0" */
    CHECK(ds_plot_ticks(-0.3, 0.25, 5, &t) == DS_OK);
    int zero = 0;
    for (int i = 0; i < t.count; i++) {
        ds_plot_tick_label(&t, i, buf, sizeof buf);
        if (ds_plot_tick_value(&t, i) == 0.0) zero = strcmp(buf, "0") == 0;
    }
    CHECK(zero);
    check_ticks(-7.3, -2.1, 5);
    check_ticks(1e-9, 3e-9, 5);   /* tiny */
    check_ticks(0, 3e12, 6);      /* huge */
    check_ticks(1e6, 1e6 + 3, 4); /* small span at a large offset */
    check_ticks(5, -5, 4);        /* reversed */
    check_ticks(0, 1e-300, 4);
    check_ticks(-1e300, 1e300, 4);
    for (int k = 0; k < 200; k++) { /* many random ranges */
        double a = sin(k * 1.7) * pow(10.0, k % 13 - 6),
               b = a + fabs(cos(k * 0.3)) * pow(10.0, k % 7 - 3) + 1e-12;
        check_ticks(a, b, 2 + k % 9);
    }
    CHECK(ds_plot_ticks(0, 3e12, 6, &t) == DS_OK && t.sci);
    ds_plot_tick_label(&t, 1, buf, sizeof buf);
    CHECK(strstr(buf, "10^{") != NULL);
    CHECK(ds_plot_ticks(1e-9, 3e-9, 5, &t) == DS_OK && t.sci);
    /* degenerate and non-finite ranges are refused */
    CHECK(ds_plot_ticks(3, 3, 5, &t) == DS_ERR_RANGE && t.count == 0);
    CHECK(ds_plot_ticks(0, (double)NAN, 5, &t) == DS_ERR_RANGE);
    CHECK(ds_plot_ticks(-HUGE_VAL, 1, 5, &t) == DS_ERR_RANGE);
    CHECK(ds_plot_ticks(1, 1 + 1e-15, 5, &t) == DS_ERR_RANGE);
}

static void test_decimation(void) {
    enum { N = 1000000, COLS = 500 };
    double *x = malloc(sizeof(double) * N), *y = malloc(sizeof(double) * N);
    float lo[COLS], hi[COLS];
    for (int i = 0; i < N; i++) {
        x[i] = i;
        y[i] = 0;
    }
    y[654321] = 7.5; /* one sample */
    ds_plot_column_ranges(x, y, N, 0, 0, N, COLS, lo, hi);
    int col = (int)(654321.0 * COLS / N), spikes = 0;
    for (int c = 0; c < COLS; c++) spikes += hi[c] > 7.0f;
    CHECK(hi[col] == 7.5f);
    CHECK(spikes == 1);
    CHECK(lo[col] == 0.0f && lo[0] == 0.0f && hi[0] == 0.0f);
    /* a line crossing many columns between two samples fills every one */
    double x2[2] = {0, 10}, y2[2] = {0, 10};
    float l2[10], h2[10];
    ds_plot_column_ranges(x2, y2, 2, 0, 0, 10, 10, l2, h2);
    for (int c = 0; c < 10; c++) {
        CHECK_NEAR(l2[c], c, 1e-6);
        CHECK_NEAR(h2[c], c + 1, 1e-6);
    }
    /* NaN breaks the line: the columns between stay empty */
    double x3[4] = {0, 1, 8, 9}, y3[4] = {1, 1, (double)NAN, 1};
    ds_plot_column_ranges(x3, y3, 4, 0, 0, 10, 10, l2, h2);
    CHECK(l2[0] <= h2[0] && l2[1] <= h2[1]);
    CHECK(l2[5] > h2[5]);
    CHECK(l2[9] <= h2[9]); /* the isolated last point marks its column */
    free(x);
    free(y);
}

enum { W = 480, H = 320 };
static const unsigned char *img;
static int iw;
static const unsigned char *px(int x, int y) {
    return img + ((size_t)y * (size_t)iw + (size_t)x) * 3;
}
static int lum(int x, int y) { return (px(x, y)[0] + px(x, y)[1] + px(x, y)[2]) / 3; }

static void test_render(void) {
    ds_error err;
    ds_figure *f = NULL;
    CHECK(ds_figure_create(W, H, 1, 1, &f, &err) == DS_OK);
    if (!f) return;
    ds_figure_scale(f, 1); /* legend offsets below are at scale 1 */
    ds_panel *p = ds_figure_panel(f, 0);
    ds_panel_title(p, "layout test");
    ds_panel_xlabel(p, "t [s]");
    ds_panel_ylabel(p, "W [kN]");
    ds_panel_xrange(p, 0, 10);
    ds_panel_yrange(p, 0, 10);
    static double lx[2000], ly[2000];
    for (int i = 0; i < 2000; i++) {
        lx[i] = 10.0 * i / 1999;
        ly[i] = 8; /* a dense horizontal line at y = 8 */
    }
    ds_panel_series(p, "dense", ds_xy_arrays(lx, ly, 2000), NULL);
    static double mx[1] = {7}, my[1] = {3};
    ds_series_style ms = ds_series_style_default(0);
    ms.color = ds_rgb_hex(0xff00ff, 1);
    ms.line = DS_PLOT_NO_LINE;
    ms.marker = DS_MARKER_SQUARE;
    ms.marker_size = 12;
    ds_panel_series(p, "marker", ds_xy_arrays(mx, my, 1), &ms);
    ds_panel_legend(p, DS_LEGEND_UPPER_LEFT);
    ds_plot_renderer *r = NULL;
    CHECK(ds_plot_renderer_create(W, H, 1, &r, &err) == DS_OK);
    const char *bin = getenv("DS_BINARY_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/test_plot_layout.png", bin ? bin : ".");
    int rc = r ? ds_figures_write_png(r, f, path, NULL, &err) : DS_ERR_GL;
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    unsigned char *rgb = NULL;
    int w = 0, h = 0;
    CHECK(ds_png_read(path, &rgb, &w, &h, &err) == DS_OK);
    CHECK(w == W && h == H);
    if (rgb && w == W && h == H) {
        img = rgb;
        iw = w;
        int x0 = (int)L.plot.x, y0 = (int)L.plot.y, x1 = (int)(L.plot.x + L.plot.w) - 1,
            y1 = (int)(L.plot.y + L.plot.h) - 1;
        CHECK(x0 > 20 && y0 > 10 && x1 < W - 2 && y1 < H - 20); /* room for labels */
        /* the frame: dark on its border pixels, light just inside and outside */
        int ym = (y0 + y1) / 2 + 7, xm = (x0 + x1) / 2;
        CHECK(lum(x0, ym) < 100 && lum(x1, ym) < 100);
        CHECK(lum(xm, y0) < 100 && lum(xm, y1) < 100);
        CHECK(lum(x0 + 2, ym) > 200 && lum(x0 - 2, ym) > 200);
        CHECK(lum(xm + 3, y1 + 2) > 200);
        /* the marker at data (7, 3): magenta where the transform puts it */
        double mxp = 7 * L.to_px.sx + L.to_px.tx, myp = 3 * L.to_px.sy + L.to_px.ty;
        const unsigned char *m = px((int)mxp, (int)myp);
        CHECK(m[0] > 220 && m[1] < 40 && m[2] > 220);
        CHECK(lum((int)mxp + 12, (int)myp) > 200); /* and only there */
        /* the dense line at y = 8, drawn by the column shader */
        int ly8 = (int)(8 * L.to_px.sy + L.to_px.ty);
        const unsigned char *d = px(xm + 40, ly8);
        ds_rgba c0 = ds_plot_color(0);
        CHECK(abs(d[0] - (int)(c0.r * 255)) < 40 && abs(d[2] - (int)(c0.b * 255)) < 40);
        CHECK(lum(xm + 40, ly8 + 4) > 200 && lum(xm + 40, ly8 - 4) > 200);
        /* the legend box: upper left inside the frame, light grey border, white inside */
        CHECK(L.legend.w > 20 && L.legend.h > 10);
        CHECK(L.legend.x > L.plot.x && L.legend.y > L.plot.y);
        CHECK(L.legend.x + L.legend.w < L.plot.x + 0.5f * L.plot.w);
        int lx0 = (int)L.legend.x, ly0 = (int)L.legend.y;
        int lxm = lx0 + (int)(L.legend.w * 0.5f);
        CHECK(lum(lxm, ly0) > 150 && lum(lxm, ly0) < 235); /* border */
        CHECK(lum(lx0, ly0 + (int)(L.legend.h * 0.5f)) < 235);
        CHECK(lum(lx0 - 3, ly0 + (int)(L.legend.h * 0.5f)) > 235); /* outside it: background */
        /* its first entry's sample line is the dense series' colour */
        const unsigned char *e = px(lx0 + 6 + 13, ly0 + 6 + 6);
        CHECK(e[2] > e[0] + 60);
    }
    free(rgb);
    ds_plot_renderer_free(r);
    ds_figure_free(f);
}

/* A one-panel figure at scale 1, x from 0 to x_max, y from 0 to 10. */
static ds_figure *one_panel(int w, int h, double x_max, ds_panel **p) {
    ds_error err;
    ds_figure *f = NULL;
    CHECK(ds_figure_create(w, h, 1, 1, &f, &err) == DS_OK);
    if (!f) return NULL;
    ds_figure_scale(f, 1);
    *p = ds_figure_panel(f, 0);
    ds_panel_xrange(*p, 0, x_max);
    ds_panel_yrange(*p, 0, 10);
    return f;
}

/* A dense series wider than the shader's piece of columns (plot.c: PIECE,
 * 1024): a flat line inked in every column, across the pieces' seams, and
 * one-sample spikes in three pieces where the data puts them. */
static void test_dense_pieces(void) {
    enum { WW = 2600, HH = 200, NP = 40000 };
    ds_error err;
    ds_panel *p = NULL;
    ds_figure *f = one_panel(WW, HH, 1, &p);
    if (!f) return;
    static double x[NP], y[NP];
    const double spikes[3] = {0.04, 0.45, 0.87};
    for (int i = 0; i < NP; i++) {
        x[i] = (double)i / (NP - 1);
        y[i] = 2;
    }
    for (int k = 0; k < 3; k++) y[(int)(spikes[k] * (NP - 1))] = 9;
    ds_panel_series(p, "dense", ds_xy_arrays(x, y, NP), NULL);
    ds_plot_renderer *r = NULL;
    CHECK(ds_plot_renderer_create(WW, HH, 1, &r, &err) == DS_OK);
    const unsigned char *rgb = NULL;
    if (r) CHECK(ds_plot_renderer_render(r, f, &rgb, &err) == DS_OK);
    ds_panel_layout L;
    CHECK(ds_figure_panel_layout(f, 0, &L) == 0);
    if (rgb) {
        img = rgb;
        iw = WW;
        CHECK(L.plot.w > 2 * 1024 + 100);
        const int y2 = (int)(2 * L.to_px.sy + L.to_px.ty),
                  y9 = (int)(8.5 * L.to_px.sy + L.to_px.ty);
        int gaps = 0;
        for (int c = (int)L.plot.x + 3; c < (int)(L.plot.x + L.plot.w) - 3; c++)
            gaps += lum(c, y2) > 160;
        CHECK(gaps == 0);
        for (int k = 0; k < 3; k++) {
            const int c = (int)(spikes[k] * L.to_px.sx + L.to_px.tx);
            CHECK(lum(c, y9) < 160 || lum(c + 1, y9) < 160 || lum(c - 1, y9) < 160);
            CHECK(lum(c + 6, y9) > 230 && lum(c - 6, y9) > 230);
        }
    }
    ds_plot_renderer_free(r);
    ds_figure_free(f);
}

/* Shaded intervals, read back pixel by pixel: a wide one is the shade
 * blended over white inside and the covered fraction of its edge columns;
 * two that overlap are shaded once; sub-pixel ones add their coverage in
 * the one column they share; outside stays white. */
static int shade_value(double coverage, int channel) {
    const double alpha = 0.4, c[3] = {0x33, 0x66, 0xcc};
    return (int)lround(255.0 - coverage * alpha * (255.0 - c[channel]));
}

static double overlap(double a0, double a1, double b0, double b1) {
    double lo = a0 > b0 ? a0 : b0, hi = a1 < b1 ? a1 : b1;
    return hi > lo ? hi - lo : 0.0;
}

static void test_shades(void) {
    enum { WW = 800, HH = 300 };
    ds_error err;
    ds_panel *p = NULL;
    ds_figure *f = one_panel(WW, HH, 100, &p);
    if (!f) return;
    ds_panel_legend(p, DS_LEGEND_NONE);
    const ds_rgba col = ds_rgb_hex(0x3366cc, 0.4f);
    /* clear of the grid lines at multiples of 10 */
    ds_panel_shade(p, 12.3, 17.7, col, NULL);
    ds_panel_shade(p, 32.2, 35.0, col, NULL);
    ds_panel_shade(p, 33.0, 37.6, col, NULL);
    ds_panel_layout L;
    CHECK(ds_figure_layout(f, &err) == DS_OK && ds_figure_panel_layout(f, 0, &L) == 0);
    /* four intervals a tenth of a pixel wide in screen column j60 */
    const double sx = L.to_px.sx, tx = L.to_px.tx;
    const int j60 = (int)floor(64.3 * sx + tx);
    for (int k = 0; k < 4; k++) {
        double X = j60 + 0.1 + 0.2 * k;
        ds_panel_shade(p, (X - tx) / sx, (X + 0.1 - tx) / sx, col, NULL);
    }
    ds_plot_renderer *r = NULL;
    CHECK(ds_plot_renderer_create(WW, HH, 1, &r, &err) == DS_OK);
    const unsigned char *rgb = NULL;
    if (r) CHECK(ds_plot_renderer_render(r, f, &rgb, &err) == DS_OK);
    if (rgb) {
        img = rgb;
        iw = WW;
        CHECK(L.plot.x == floorf(L.plot.x)); /* columns on whole pixels */
        const int y = (int)(8.7 * L.to_px.sy + L.to_px.ty);
        int bad = 0;
        const double X0 = 12.3 * sx + tx, X1 = 17.7 * sx + tx;
        for (int j = (int)X0 - 2; j <= (int)X1 + 2; j++) /* A, edges included */
            for (int ch = 0; ch < 3; ch++)
                bad += abs(px(j, y)[ch] - shade_value(overlap(X0, X1, j, j + 1), ch)) > 3;
        const double B0 = 32.2 * sx + tx, B1 = 37.6 * sx + tx;
        for (int j = (int)B0 - 2; j <= (int)B1 + 2; j++) /* B: the union, once */
            for (int ch = 0; ch < 3; ch++)
                bad += abs(px(j, y)[ch] - shade_value(overlap(B0, B1, j, j + 1), ch)) > 3;
        for (int ch = 0; ch < 3; ch++) { /* C: 0.4 of column j60, nothing beside it */
            bad += abs(px(j60, y)[ch] - shade_value(0.4, ch)) > 3;
            bad += px(j60 - 1, y)[ch] != 255 || px(j60 + 1, y)[ch] != 255;
        }
        CHECK(bad == 0);
        CHECK(lum((int)(25 * sx + tx), y) == 255); /* between A and B */
    }
    ds_plot_renderer_free(r);
    ds_figure_free(f);
}

/* Draws a one-panel figure (a series, shades, a legend) at (20, 10) of a
 * target cleared to `under` first, on_white or not; reads the image back
 * into rgb. */
static int draw_over(ds_canvas *c, ds_plot_buffers *g, ds_rgba under, int on_white, int w, int h,
                     unsigned char *rgb) {
    static const double x[3] = {5, 50, 95}, y[3] = {2, 8, 4};
    ds_error err;
    ds_panel *p = NULL;
    ds_figure *f = one_panel(w - 40, h - 20, 100, &p);
    if (!f) return 0;
    ds_panel_series(p, "a series", ds_xy_arrays(x, y, 3), NULL);
    ds_panel_shade(p, 30, 40, ds_rgb_hex(0x3366cc, 0.4f), "a shade");
    if (on_white) ds_figure_on_white(f);
    ds_canvas_begin(c, w, h);
    ds_canvas_clear(c, under);
    int ok = ds_figure_draw(f, c, g, 20, 10, &err) == DS_OK;
    if (ok) ds_canvas_read_rgb(c, rgb);
    ds_figure_free(f);
    return ok;
}

/* A figure on white draws the same pixels over a white target as a
 * figure that clears its rectangle, and leaves what is under its blank
 * margin alone. */
static void test_on_white(void) {
    enum { WW = 400, HH = 260 };
    ds_error err;
    ds_canvas *c = NULL;
    ds_plot_buffers *g = NULL;
    CHECK(ds_canvas_create(1, &c, &err) == DS_OK);
    CHECK(ds_plot_buffers_create(&g, &err) == DS_OK);
    unsigned char *a = malloc((size_t)WW * HH * 3), *b = malloc((size_t)WW * HH * 3);
    const ds_rgba white = ds_rgb_hex(0xffffff, 1), red = ds_rgb_hex(0xff0000, 1);
    if (c && g && a && b) {
        CHECK(draw_over(c, g, white, 0, WW, HH, a));
        CHECK(draw_over(c, g, white, 1, WW, HH, b));
        CHECK(memcmp(a, b, (size_t)WW * HH * 3) == 0);
        CHECK(draw_over(c, g, red, 0, WW, HH, a));
        CHECK(draw_over(c, g, red, 1, WW, HH, b));
        /* (22, 12): inside the figure's rectangle, in its blank margin */
        const size_t in = ((size_t)12 * WW + 22) * 3, out = ((size_t)5 * WW + 5) * 3;
        CHECK(a[in] == 255 && a[in + 1] == 255 && a[in + 2] == 255); /* cleared */
        CHECK(b[in] == 255 && b[in + 1] == 0 && b[in + 2] == 0);     /* left alone */
        CHECK(a[out + 1] == 0 && b[out + 1] == 0);                   /* outside: red both */
    }
    free(a);
    free(b);
    ds_plot_buffers_free(g);
    ds_canvas_free(c);
}

static int draw_square(ds_canvas *c, void *user, ds_error *err) {
    (void)err;
    const int *fail = user;
    ds_canvas_fill_rect(c, 10, 20, 30, 40, ds_rgb_hex(0x204080, 1));
    return *fail ? ds_error_set(err, DS_ERR_RANGE, "test: the drawing failed") : DS_OK;
}

/* An image that is not a figure, in a renderer's context at another size:
 * white but where it drew; a figure after it is drawn at its own size; a
 * drawing's error is the call's. */
static void test_renderer_draw(void) {
    ds_error err;
    ds_plot_renderer *r = NULL;
    CHECK(ds_plot_renderer_create(300, 200, 1, &r, &err) == DS_OK);
    if (!r) return;
    const unsigned char *rgb = NULL;
    int fail = 0;
    CHECK(ds_plot_renderer_draw(r, 120, 90, draw_square, &fail, &rgb, &err) == DS_OK && rgb);
    if (rgb) {
        const unsigned char *in = rgb + ((size_t)40 * 120 + 25) * 3, *out = rgb + (5 * 120 + 5) * 3;
        CHECK(in[0] == 0x20 && in[1] == 0x40 && in[2] == 0x80);
        CHECK(out[0] == 255 && out[1] == 255 && out[2] == 255);
        CHECK(rgb[((size_t)89 * 120 + 119) * 3] == 255); /* the last pixel: white */
    }
    ds_panel *p = NULL;
    ds_figure *f = one_panel(300, 200, 10, &p);
    if (f) CHECK(ds_plot_renderer_render(r, f, &rgb, &err) == DS_OK && rgb);
    ds_figure_free(f);
    fail = 1;
    CHECK(ds_plot_renderer_draw(r, 120, 90, draw_square, &fail, &rgb, &err) == DS_ERR_RANGE);
    CHECK(rgb == NULL && strstr(err.message, "the drawing failed") != NULL);
    CHECK(ds_plot_renderer_draw(r, 0, 90, draw_square, &fail, &rgb, &err) == DS_ERR_RANGE);
    ds_plot_renderer_free(r);
}

/* An annotation whose label would sit under the legend box (drawn after
 * it, over a 90 % white fill) is moved clear of it: with and without the
 * annotation, no pixel inside the box differs, and the label is drawn. */
static ds_figure *legend_figure(int annotate, double px, double py, double ty) {
    static const double x[2] = {60, 95}, y[2] = {1, 2};
    ds_panel *p = NULL;
    ds_figure *f = one_panel(600, 400, 100, &p);
    if (!f) return NULL;
    ds_panel_series(p, "a series with a long legend label", ds_xy_arrays(x, y, 2), NULL);
    ds_panel_legend(p, DS_LEGEND_UPPER_LEFT);
    if (annotate) ds_panel_annotate(p, "the point", px, py, 14, ty, 1);
    return f;
}

static void test_annotation_clear_of_legend(void) {
    ds_error err;
    ds_plot_renderer *r = NULL;
    CHECK(ds_plot_renderer_create(600, 400, 1, &r, &err) == DS_OK);
    if (!r) return;
    unsigned char *plain = malloc(600 * 400 * 3);
    /* point (x, y) and the label's height, in the box: the point's other
     * side is clear; it leaves the plot (the label goes below the box) */
    const double spots[2][3] = {{30, 8, 9.5}, {4, 8.4, 9.6}};
    for (int k = 0; k < 2 && plain; k++) {
        ds_figure *f0 = legend_figure(0, 0, 0, 0),
                  *f1 = legend_figure(1, spots[k][0], spots[k][1], spots[k][2]);
        const unsigned char *rgb = NULL;
        ds_panel_layout L;
        if (!f0 || !f1) break;
        CHECK(ds_plot_renderer_render(r, f0, &rgb, &err) == DS_OK);
        if (rgb) memcpy(plain, rgb, 600 * 400 * 3);
        CHECK(ds_plot_renderer_render(r, f1, &rgb, &err) == DS_OK);
        CHECK(ds_figure_panel_layout(f1, 0, &L) == 0);
        const ds_plot_rect *b = &L.legend;
        CHECK(b->w > 100 && b->h > 10);
        int inside = 0, outside = 0;
        for (int yy = 0; rgb && yy < 400; yy++)
            for (int xx = 0; xx < 600; xx++) {
                const size_t i = ((size_t)yy * 600 + (size_t)xx) * 3;
                if (memcmp(plain + i, rgb + i, 3) == 0) continue;
                const float fx = (float)xx, fy = (float)yy;
                if (fx >= b->x && fx < b->x + b->w && fy >= b->y && fy < b->y + b->h)
                    inside++;
                else
                    outside++;
            }
        printf("point (%g, %g), label at %g: %d changed pixels inside the legend box, %d outside\n",
               spots[k][0], spots[k][1], spots[k][2], inside, outside);
        CHECK(inside == 0 && outside > 100);
        ds_figure_free(f0);
        ds_figure_free(f1);
    }
    free(plain);
    ds_plot_renderer_free(r);
}

static void test_errors(void) {
    ds_error err;
    ds_figure *f = NULL;
    CHECK(ds_figure_create(10, 10, 1, 1, &f, &err) == DS_ERR_RANGE && !f);
    CHECK(ds_figure_create(640, 480, 0, 1, &f, &err) == DS_ERR_RANGE);
    /* too many panels for the size: a clear error, not overlapping labels */
    CHECK(ds_figure_create(200, 100, 8, 1, &f, &err) == DS_OK);
    if (f) {
        CHECK(ds_figure_layout(f, &err) == DS_ERR_RANGE);
        ds_figure_free(f);
    }
    /* an empty panel still lays out: ranges fall back to [0, 1] */
    CHECK(ds_figure_create(300, 200, 1, 1, &f, &err) == DS_OK);
    if (f) {
        ds_panel_layout L;
        CHECK(ds_figure_layout(f, &err) == DS_OK);
        CHECK(ds_figure_panel_layout(f, 0, &L) == 0 && L.x1 > L.x0 && L.y1 > L.y0);
        CHECK(ds_figure_panel_layout(f, 1, &L) == -1);
        ds_figure_free(f);
    }
}

int main(void) {
    DS_RUN(test_ticks);
    DS_RUN(test_decimation);
    DS_RUN(test_errors);
    DS_RUN(test_render);
    DS_RUN(test_dense_pieces);
    DS_RUN(test_shades);
    DS_RUN(test_annotation_clear_of_legend);
    DS_RUN(test_on_white);
    DS_RUN(test_renderer_draw);
    return ds_test_finish();
}
