/* bench_plot: the plot engine's speed on a figure like the time-series
 * figure of a run: four panels of 22,000-point series at 1280x720, and
 * two 100 x 50 heatmaps with contours, as a map draws. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "drillscope/ds_batch.h"
#include "ds_bench.h"
#include "ds_constants.h"
#include "ds_plot.h"
#include "ds_png.h"
#include "ds_colormap.h"

enum { W = 1280, H = 720, PANELS = 4, N = 22000, WARMUP = 3, FRAMES = 25 };

/* Stick-slip-like signals over 220 s: sawtooth bursts, noise, a spike. */
static void make_signals(double *t, double *y) {
    unsigned int seed = 12345u;
    for (int i = 0; i < N; i++) t[i] = 220.0 * i / (N - 1);
    for (int k = 0; k < PANELS; k++)
        for (int i = 0; i < N; i++) {
            seed = seed * 1103515245u + 12345u;
            double noise = ((double)(seed >> 8) / 16777216.0 - 0.5) * 0.05;
            double ph = fmod(t[i] * (0.8 + 0.15 * k), 1.0);
            double v = ph < 0.6 ? 0.0 : sin((ph - 0.6) / 0.4 * DS_PI) * (1.0 + 0.3 * k);
            y[(size_t)k * N + (size_t)i] = (k + 1) * 10.0 * (v + noise) + 5.0 * k;
        }
    y[N / 2] = 60; /* one sample spike: must survive decimation */
}

static int build(ds_figure **out, const double *t, const double *y, ds_error *err) {
    static const char *ylab[PANELS] = {"dU_b/dt [mm/s]", "W [kN]", "T [kN m]",
                                       "\\Omega_b [rev/min]"};
    int rc = ds_figure_create(W, H, PANELS, 1, out, err);
    if (rc != DS_OK) return rc;
    ds_figure *f = *out;
    ds_figure_title(f, "Benchmark figure: \\Omega_0 = 50 rev/min, V_0 = 20 ft/hr");
    for (int k = 0; k < PANELS; k++) {
        ds_panel *p = ds_figure_panel(f, k);
        ds_panel_ylabel(p, ylab[k]);
        ds_panel_xtick_labels(p, k == PANELS - 1);
        if (k == PANELS - 1) ds_panel_xlabel(p, "t [s]");
        ds_panel_series(p, "with tool", ds_xy_arrays(t, y + (size_t)k * N, N), NULL);
        ds_panel_hline(p, 5.0 * k, k == 1 ? "W_{f,max}" : NULL, NULL);
        for (int j = 0; j < 40; j++)
            ds_panel_shade(p, 5.0 * j, 5.0 * j + 1.5, ds_rgb_hex(0x999999, 0.18f), "axial stick");
        ds_panel_legend(p, DS_LEGEND_ABOVE);
    }
    return DS_OK; /* drawing lays the figure out, as it does for every caller */
}

int ds_bench_plot(FILE *out, ds_error *err) {
    double *t = malloc(sizeof(double) * N), *y = malloc(sizeof(double) * N * PANELS);
    ds_plot_renderer *r = NULL;
    int rc = t && y ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    if (rc == DS_OK) rc = ds_plot_renderer_create(W, H, ds_batch_default_threads(), &r, err);
    const char *tmp = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/drillscope-bench-plot.png", tmp && *tmp ? tmp : "/tmp");
    double tb[FRAMES], tr[FRAMES], tp[FRAMES], tt[FRAMES];
    if (rc == DS_OK) make_signals(t, y);
    for (int i = 0; i < WARMUP + FRAMES && rc == DS_OK; i++) {
        ds_figure *f = NULL;
        const unsigned char *rgb = NULL;
        double t0 = ds_bench_now_ms();
        rc = build(&f, t, y, err);
        double t1 = ds_bench_now_ms();
        if (rc == DS_OK) rc = ds_plot_renderer_render(r, f, &rgb, err);
        double t2 = ds_bench_now_ms();
        if (rc == DS_OK) rc = ds_png_write_rgb(path, rgb, W, H, 0, NULL, err);
        double t3 = ds_bench_now_ms();
        ds_figure_free(f);
        if (i >= WARMUP) {
            tb[i - WARMUP] = t1 - t0;
            tr[i - WARMUP] = t2 - t1;
            tp[i - WARMUP] = t3 - t2;
            tt[i - WARMUP] = t3 - t0;
        }
    }
    if (rc == DS_OK) {
        double mb = ds_bench_median(tb, FRAMES), mr = ds_bench_median(tr, FRAMES),
               mp = ds_bench_median(tp, FRAMES);
        double mt = ds_bench_median(tt, FRAMES);
        fprintf(out,
                "plot: figure %dx%d, %d panels of %d-point series, drawn on %d threads (medians "
                "of %d)\n",
                W, H, PANELS, N, ds_batch_default_threads(), FRAMES);
        fprintf(out, "plot:   build %.2f ms, layout + drawing + RGB %.2f ms, PNG write %.2f ms\n",
                mb, mr, mp);
        /* tt is sorted by the median: its spread says how noisy the host was */
        fprintf(out,
                "plot:   total %.2f ms per figure (%s); fastest %.2f, 90th percentile %.2f ms\n",
                mt, path, tt[0], tt[(FRAMES * 9) / 10]);
    }
    ds_plot_renderer_free(r);
    free(t);
    free(y);
    return rc;
}

/* ---- heatmaps ------------------------------------------------------------ */

enum { HX = 100, HY = 50, HPANELS = 2 };

typedef struct heat_data {
    double x[HX], y[HY], z[HPANELS][HX * HY];
    unsigned char st[HX * HY];
    double px[2], py[2];
} heat_data;

/* A wavy field with a ridge, failed cells in a corner, a few not settled. */
static void heat_fill(heat_data *d) {
    for (int i = 0; i < HX; i++) d->x[i] = 30 + 120.0 * i / (HX - 1);
    for (int j = 0; j < HY; j++) d->y[j] = 5 + 35.0 * j / (HY - 1);
    for (int j = 0; j < HY; j++)
        for (int i = 0; i < HX; i++) {
            const int k = j * HX + i;
            const double u = (double)i / (HX - 1), v = (double)j / (HY - 1);
            d->z[0][k] = exp(-2 * u) * (0.6 + 0.5 * v) + 0.1 * sin(9 * u + 5 * v);
            d->z[1][k] = exp(0.4 * sin(4 * u) * cos(3 * v) - 0.2 * (u - 0.5));
            d->st[k] = u < 0.12 && v > 0.8 ? DS_CELL_FAILED
                       : k % 97 == 0       ? DS_CELL_UNSETTLED
                                           : DS_CELL_OK;
            if (d->st[k] == 1) d->z[0][k] = d->z[1][k] = (double)NAN;
        }
    d->px[0] = 50;
    d->px[1] = 120;
    d->py[0] = d->py[1] = 20;
}

/* level 0: axes and markers only; 1: heatmaps; 2: heatmaps and contours. */
static int heat_build(ds_figure **out, const heat_data *d, const ds_colormap maps[HPANELS],
                      int level, ds_error *err) {
    int rc = ds_figure_create(W, H, 1, HPANELS, out, err);
    if (rc != DS_OK) return rc;
    ds_figure *f = *out;
    ds_figure_title(f, "Operating envelope: 100 x 50 cells per panel");
    for (int k = 0; k < HPANELS; k++) {
        ds_panel *p = ds_figure_panel(f, k);
        ds_panel_title(p, k ? "efficiency gain" : "stick/slip severity");
        ds_panel_xlabel(p, "\\Omega_0 [rev/min]");
        ds_panel_ylabel(p, "V_0 [ft/hr]");
        ds_panel_xrange(p, 29.4, 150.6);
        ds_panel_yrange(p, 4.64, 40.36);
        ds_series_style st = ds_series_style_default(1);
        st.line = DS_PLOT_NO_LINE;
        st.marker = DS_MARKER_DIAMOND;
        st.marker_size = 10;
        ds_panel_series(p, "paper", ds_xy_arrays(d->px, d->py, 2), &st);
        if (level >= 1) {
            const ds_field fl = {d->x, d->y, HX, HY, d->z[k], d->st};
            ds_panel_heatmap(p, &fl, &maps[k], k ? "gain" : "severity");
        }
        if (level >= 2) ds_panel_contours(p, NULL, 0, k ? 1.0 : (double)NAN, NULL);
    }
    return DS_OK;
}

int ds_bench_heatmap(FILE *out, ds_error *err) {
    heat_data *d = malloc(sizeof *d);
    ds_plot_renderer *r = NULL;
    int rc = d ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    ds_colormap maps[HPANELS];
    if (rc == DS_OK) rc = ds_colormap_sequential(0, 1.2, 0, &maps[0], err);
    if (rc == DS_OK) rc = ds_colormap_diverging(0.6, 1, 1.6, 1, &maps[1], err);
    if (rc == DS_OK) rc = ds_plot_renderer_create(W, H, ds_batch_default_threads(), &r, err);
    if (rc == DS_OK) heat_fill(d);
    double med[3] = {0, 0, 0};
    for (int level = 0; level < 3 && rc == DS_OK; level++) {
        double tr[FRAMES];
        for (int i = 0; i < WARMUP + FRAMES && rc == DS_OK; i++) {
            ds_figure *f = NULL;
            const unsigned char *rgb = NULL;
            rc = heat_build(&f, d, maps, level, err);
            const double t0 = ds_bench_now_ms();
            if (rc == DS_OK) rc = ds_plot_renderer_render(r, f, &rgb, err);
            const double t1 = ds_bench_now_ms();
            ds_figure_free(f);
            if (i >= WARMUP) tr[i - WARMUP] = t1 - t0;
        }
        if (rc == DS_OK) med[level] = ds_bench_median(tr, FRAMES);
    }
    if (rc == DS_OK) {
        fprintf(out, "heatmap: figure %dx%d, %d panels of %dx%d cells (medians of %d)\n", W, H,
                HPANELS, HX, HY, FRAMES);
        fprintf(out,
                "heatmap:   layout + drawing + RGB: axes only %.2f ms, with heatmaps %.2f ms, "
                "with heatmaps and labelled contours %.2f ms\n",
                med[0], med[1], med[2]);
        fprintf(out, "heatmap:   per panel: cells and colour bar %.2f ms, contours %.2f ms\n",
                (med[1] - med[0]) / HPANELS, (med[2] - med[1]) / HPANELS);
    }
    ds_plot_renderer_free(r);
    free(d);
    return rc;
}
