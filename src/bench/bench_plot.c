/* bench_plot: the plot engine's speed on a figure like the time-series
 * figure of a run: four panels of 22,000-point series at 1280x720. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "ds_bench.h"
#include "ds_constants.h"
#include "ds_plot.h"
#include "ds_png.h"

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
            ds_panel_shade(p, 5.0 * j, 5.0 * j + 1.5, ds_rgb_hex(0x999999, 0.18f),
                           "axial stick");
        ds_panel_legend(p, DS_LEGEND_ABOVE);
    }
    return DS_OK; /* drawing lays the figure out, as it does for every caller */
}

int ds_bench_plot(FILE *out, ds_error *err) {
    double *t = malloc(sizeof(double) * N), *y = malloc(sizeof(double) * N * PANELS);
    ds_plot_renderer *r = NULL;
    int rc = t && y ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    if (rc == DS_OK) rc = ds_plot_renderer_create(W, H, 0, &r, err);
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
        double mb = ds_bench_median(tb, FRAMES), mr = ds_bench_median(tr, FRAMES), mp = ds_bench_median(tp, FRAMES);
        double mt = ds_bench_median(tt, FRAMES);
        fprintf(out, "plot: figure %dx%d, %d panels of %d-point series, no MSAA (medians of %d)\n",
                W, H, PANELS, N, FRAMES);
        fprintf(out, "plot:   build %.2f ms, layout + render + readback %.2f ms, PNG write %.2f ms\n",
                mb, mr, mp);
        /* tt is sorted by the median: its spread says how noisy the host was */
        fprintf(out, "plot:   total %.2f ms per figure (%s); fastest %.2f, 90th percentile %.2f ms\n",
                mt, path, tt[0], tt[(FRAMES * 9) / 10]);
    }
    ds_plot_renderer_free(r);
    free(t);
    free(y);
    return rc;
}
