/* bench_render: a realistic plot figure timed through the canvas alone, and
 * the PNG encoders on its image. */
#define _POSIX_C_SOURCE 200809L
#include "ds_bench.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_batch.h"
#include "bench_util.h"
#include "ds_canvas.h"
#include "ds_png.h"

enum { FIG_W = 1280, FIG_H = 720, N_PANELS = 4, N_RAW = 22000, WARMUP = 3, FRAMES = 20 };

typedef struct panel {
    float x, y, w, h; /* plot area [px] */
    double *px, *py;  /* decimated series, in data units */
    int n;
    double y0, y1; /* data range of the y axis */
} panel;

/* A stick-slip-like signal: a sawtooth with noise and a slow modulation. */
static double signal_at(int k, int i, unsigned int *seed) {
    double t = 10.0 * i / N_RAW;
    *seed = *seed * 1103515245u + 12345u;
    double noise = ((double)(*seed >> 8) / 16777216.0 - 0.5) * 0.15;
    double saw = fmod(t * (1.3 + 0.4 * k), 1.0);
    return (k + 1) * (saw * saw + 0.3 * sin(2.0 * t + k)) + noise;
}

/* Min/max decimation: per pixel column the smaller and the larger value, in
 * the order they occur, so the drawn line keeps every extreme. */
static int decimate(panel *p, int k) {
    int cols = (int)p->w;
    p->px = malloc(sizeof(double) * (size_t)cols * 2);
    p->py = malloc(sizeof(double) * (size_t)cols * 2);
    if (!p->px || !p->py) return 0;
    unsigned int seed = 17u + (unsigned int)k;
    p->n = 0;
    p->y0 = 1e300;
    p->y1 = -1e300;
    for (int c = 0; c < cols; c++) {
        int a = (int)((long)c * N_RAW / cols), b = (int)((long)(c + 1) * N_RAW / cols);
        double lo = 1e300, hi = -1e300;
        int ilo = a, ihi = a;
        for (int i = a; i < b; i++) {
            double v = signal_at(k, i, &seed);
            if (v < lo) {
                lo = v;
                ilo = i;
            }
            if (v > hi) {
                hi = v;
                ihi = i;
            }
        }
        int first_lo = ilo <= ihi;
        double t0 = 10.0 * (first_lo ? ilo : ihi) / N_RAW,
               t1 = 10.0 * (first_lo ? ihi : ilo) / N_RAW;
        p->px[p->n] = t0;
        p->py[p->n++] = first_lo ? lo : hi;
        p->px[p->n] = t1;
        p->py[p->n++] = first_lo ? hi : lo;
        if (lo < p->y0) p->y0 = lo;
        if (hi > p->y1) p->y1 = hi;
    }
    double pad = 0.05 * (p->y1 - p->y0);
    p->y0 -= pad;
    p->y1 += pad;
    return 1;
}

/* Draws the whole figure; returns the number of text labels. */
static int draw_figure(ds_canvas *c, const panel *panels) {
    static const unsigned int colors[N_PANELS] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd};
    static const char *titles[N_PANELS] = {"bit speed \\omega_b [rpm]", "torque on bit T_b [kN m]",
                                           "weight on bit W_b [kN]", "depth of cut d [mm]"};
    const ds_rgba ink = ds_rgb_hex(0x222222, 1), grid = ds_rgb_hex(0xbbbbbb, 1);
    ds_text_style tick = {11.0f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0.0f};
    ds_text_style ytick = {11.0f, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0.0f};
    ds_text_style title = {13.0f, DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0.0f};
    ds_text_style ylab = {11.0f, DS_ALIGN_CENTER, DS_VALIGN_BOTTOM, 1.5707963f};
    int labels = 0;
    char buf[32];
    ds_canvas_clear(c, ds_rgb_hex(0xffffff, 1));
    ds_canvas_text(c, "Drillstring with antistall tool: steady state, \\Omega = 60 rpm", 640, 8,
                   &(ds_text_style){16.0f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0.0f}, ink);
    labels++;
    for (int k = 0; k < N_PANELS; k++) {
        const panel *p = &panels[k];
        ds_line_style gs = ds_line_solid(1.0f, grid);
        gs.dash[0] = 4;
        gs.dash[1] = 3;
        gs.n_dash = 2;
        ds_line_style ts = ds_line_solid(1.0f, ink);
        for (int i = 0; i <= 10; i++) { /* x grid and ticks every second */
            float x = p->x + p->w * (float)i / 10.0f;
            ds_canvas_line(c, x, p->y, x, p->y + p->h, &gs);
            ds_canvas_line(c, x, p->y + p->h, x, p->y + p->h + 4, &ts);
            snprintf(buf, sizeof buf, "%d", i);
            ds_canvas_text(c, buf, x, p->y + p->h + 6, &tick, ink);
            labels++;
        }
        for (int i = 0; i <= 4; i++) {
            float y = p->y + p->h * (float)i / 4.0f;
            double v = p->y1 - (p->y1 - p->y0) * i / 4.0;
            ds_canvas_line(c, p->x, y, p->x + p->w, y, &gs);
            ds_canvas_line(c, p->x - 4, y, p->x, y, &ts);
            snprintf(buf, sizeof buf, "%.2f", v);
            ds_canvas_text(c, buf, p->x - 6, y, &ytick, ink);
            labels++;
        }
        ds_canvas_push_clip(c, p->x, p->y, p->w, p->h);
        ds_canvas_set_transform(c, ds_transform_data_to_rect(0, 10, (double)p->y0, (double)p->y1,
                                                             (double)p->x, (double)p->y,
                                                             (double)p->w, (double)p->h));
        ds_line_style ls = ds_line_solid(1.5f, ds_rgb_hex(colors[k], 1));
        ds_canvas_polyline_xy(c, p->px, p->py, p->n, &ls);
        ds_canvas_set_transform(c, ds_transform_identity());
        ds_canvas_pop_clip(c);
        ds_canvas_stroke_rect(c, p->x - 0.5f, p->y - 0.5f, p->w + 1, p->h + 1, 1.0f, ink);
        ds_canvas_text(c, titles[k], p->x, p->y - 4, &title, ink);
        ds_canvas_text(c, "t [s]", p->x + p->w - 58, p->y + p->h + 6, &tick, ink);
        ds_canvas_text(c, k % 2 ? "T" : "\\omega", p->x - 42, p->y + p->h / 2, &ylab, ink);
        labels += 3;
        /* legend */
        ds_canvas_fill_rect(c, p->x + p->w - 150, p->y + 6, 142, 40, ds_rgb_hex(0xffffff, 0.85f));
        ds_canvas_stroke_rect(c, p->x + p->w - 150, p->y + 6, 142, 40, 1.0f, grid);
        ds_canvas_line(c, p->x + p->w - 142, p->y + 18, p->x + p->w - 118, p->y + 18, &ls);
        ds_canvas_text(c, "with tool", p->x + p->w - 112, p->y + 18,
                       &(ds_text_style){11.0f, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f}, ink);
        ds_canvas_marker(c, DS_MARKER_CIRCLE, p->x + p->w - 130, p->y + 35, 7,
                         ds_rgb_hex(colors[k], 1));
        ds_canvas_text(c, "\\langle\\omega_b\\rangle = 59.8", p->x + p->w - 112, p->y + 35,
                       &(ds_text_style){11.0f, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f}, ink);
        labels += 2;
    }
    return labels;
}

static long file_size(const char *path) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return -1;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fclose(fp);
    return n;
}

/* Times the figure; leaves the last image in rgb. */
static int bench_figure(FILE *out, const panel *panels, unsigned char *rgb, const char *path,
                        ds_error *err) {
    ds_canvas *c = NULL;
    int rc = ds_canvas_create(ds_batch_default_threads(), &c, err);
    double t_build[FRAMES], t_draw[FRAMES], t_read[FRAMES], t_frame[FRAMES], t_png[FRAMES];
    int labels = 0, verts = 0;
    for (int f = 0; f < WARMUP + FRAMES && rc == DS_OK; f++) {
        double t0 = ds_bench_now_ms();
        ds_canvas_begin(c, FIG_W, FIG_H);
        ds_canvas_clear(c, ds_rgb_hex(0xffffff, 1));
        labels = draw_figure(c, panels);
        verts = ds_canvas_pending_vertices(c);
        double t1 = ds_bench_now_ms();
        rc = ds_canvas_flush(c, err);
        double t2 = ds_bench_now_ms();
        if (rc == DS_OK) ds_canvas_read_rgb(c, rgb);
        double t3 = ds_bench_now_ms();
        if (rc == DS_OK) rc = ds_png_write_rgb(path, rgb, FIG_W, FIG_H, 0, NULL, err);
        double t4 = ds_bench_now_ms();
        if (f >= WARMUP) {
            int i = f - WARMUP;
            t_build[i] = t1 - t0;
            t_draw[i] = t2 - t1;
            t_read[i] = t3 - t2;
            t_frame[i] = t3 - t0;
            t_png[i] = t4 - t0;
        }
    }
    if (rc == DS_OK) {
        int pts = 0;
        for (int k = 0; k < N_PANELS; k++) pts += panels[k].n;
        fprintf(out,
                "render: figure %dx%d: %d panels, %d points (min/max of %d each), %d labels, %d "
                "vertices\n",
                FIG_W, FIG_H, N_PANELS, pts, N_RAW, labels, verts);
        fprintf(out, "render:   geometry %.2f + draw %.2f + to RGB %.2f ms (medians)\n",
                ds_bench_median(t_build, FRAMES), ds_bench_median(t_draw, FRAMES),
                ds_bench_median(t_read, FRAMES));
        fprintf(out, "render:   canvas figure         %7.2f ms/frame\n",
                ds_bench_median(t_frame, FRAMES));
        fprintf(out, "render:   canvas figure and PNG %7.2f ms/frame\n",
                ds_bench_median(t_png, FRAMES));
    }
    ds_canvas_free(c);
    return rc;
}

int ds_bench_render_base(FILE *out, ds_error *err) {
    panel panels[N_PANELS];
    memset(panels, 0, sizeof panels);
    unsigned char *rgb = malloc((size_t)FIG_W * FIG_H * 3);
    const char *tmp = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/drillscope-bench-figure.png", tmp && *tmp ? tmp : "/tmp");
    int rc = rgb ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    for (int k = 0; k < N_PANELS && rc == DS_OK; k++) {
        panel *p = &panels[k];
        p->x = 80;
        p->y = 60.0f + 165.0f * (float)k;
        p->w = 1170;
        p->h = 120;
        if (!decimate(p, k)) rc = ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    }
    if (rc == DS_OK) rc = bench_figure(out, panels, rgb, path, err);

    static const struct {
        const char *name;
        ds_png_encoder e;
        int level;
        ds_png_filter f;
        ds_png_strategy s;
    } enc[] = {
        {"own deflate (default)", DS_PNG_ENCODER_RUNS, 0, DS_PNG_FILTER_NONE,
         DS_PNG_STRATEGY_DEFAULT},
        {"zlib level 1, NONE", DS_PNG_ENCODER_ZLIB, 1, DS_PNG_FILTER_NONE, DS_PNG_STRATEGY_DEFAULT},
        {"zlib level 1, NONE, Z_RLE", DS_PNG_ENCODER_ZLIB, 1, DS_PNG_FILTER_NONE,
         DS_PNG_STRATEGY_RLE},
        {"zlib level 1, SUB", DS_PNG_ENCODER_ZLIB, 1, DS_PNG_FILTER_SUB, DS_PNG_STRATEGY_DEFAULT},
        {"zlib level 6, adaptive filters (libpng default)", DS_PNG_ENCODER_ZLIB, 6,
         DS_PNG_FILTER_ALL, DS_PNG_STRATEGY_DEFAULT},
    };
    for (size_t i = 0; i < sizeof enc / sizeof enc[0] && rc == DS_OK; i++) {
        ds_png_options o = ds_png_options_default();
        o.encoder = enc[i].e;
        o.zlib_level = enc[i].level;
        o.filter = enc[i].f;
        o.strategy = enc[i].s;
        double t[FRAMES];
        for (int r = 0; r < FRAMES && rc == DS_OK; r++) {
            double t0 = ds_bench_now_ms();
            rc = ds_png_write_rgb(path, rgb, FIG_W, FIG_H, 0, &o, err);
            t[r] = ds_bench_now_ms() - t0;
        }
        if (rc == DS_OK)
            fprintf(out, "render: PNG encode+write %dx%d %-48s %6.2f ms, %5ld KiB\n", FIG_W, FIG_H,
                    enc[i].name, ds_bench_median(t, FRAMES), file_size(path) / 1024);
    }
    if (rc == DS_OK) rc = ds_png_write_rgb(path, rgb, FIG_W, FIG_H, 0, NULL, err);
    if (rc == DS_OK) fprintf(out, "render: last figure kept as %s\n", path);
    for (int k = 0; k < N_PANELS; k++) {
        free(panels[k].px);
        free(panels[k].py);
    }
    free(rgb);
    return rc;
}
