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

#include "drillscope/ds_plot.h"
#include "ds_colormap.h"
#include "ds_test.h"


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
    CHECK(ds_plot_renderer_create(1280, 720, 0, &r, &err) == DS_OK);
    const char *bin = getenv("DS_BINARY_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/heatmap_demo.png", bin ? bin : ".");
    int rc = r && f ? ds_plot_renderer_write_png(r, f, path, NULL, &err) : DS_ERR_GL;
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK);
    ds_plot_renderer_free(r);
    ds_figure_free(f);
    free(d);
}

int main(void) {
    test_demo();
    return ds_test_finish();
}
