/* ds_plot: publication-style figures of one or more panels, rendered with
 * ds_canvas and, for dense series, from a table of column spans.
 *
 * A figure is a grid of panels (row-major).  Each panel has x and y axes
 * (automatic or fixed ranges, 1-2-5 ticks, tick labels, axis labels with
 * units in ds_font markup), a light grid, a panel letter "(a)", "(b)", ...,
 * an optional title, series (solid, dashed or dotted lines, optional
 * markers), reference lines, shaded x-intervals, annotations with arrows, a
 * vertical cursor and a legend.  The layout is computed from font metrics
 * (ds_font_measure), so labels neither overlap nor leave the figure.
 *
 * Axes are linear or logarithmic (ds_panel_xlog / ds_panel_ylog: ticks at
 * 1-2-5 x 10^k or at decades, data <= 0 left out).  A panel may hold a
 * heatmap of a field on a rectilinear grid (ds_panel_heatmap) with a colour
 * bar beside it, hatched failed cells and marked not-settled ones with
 * legend entries, and labelled contour lines of that field
 * (ds_panel_contours); series drawn on the same panel (operating points as
 * markers) sit above it.
 *
 * Dense series (x non-decreasing, solid, more points than the panel has
 * pixel columns / 2) are reduced to the min/max of the line over every
 * pixel column and drawn from that table, at a cost set by the panel's
 * pixels whatever the number of samples: peaks of single samples survive,
 * and a 400-s run at full resolution looks like the data.
 * Everything else goes through ds_canvas.
 *
 * Data is NOT copied: the arrays given to ds_panel_series must stay valid
 * until the figure is drawn.  Strings are copied.  Builder calls never fail
 * visibly: running out of memory is a sticky error reported by
 * ds_figure_layout / ds_figure_draw / ds_plot_renderer_render.
 *
 * Layout needs no drawing, so tests can ask where things are. */
#ifndef DS_PLOT_H
#define DS_PLOT_H

#include <stddef.h>
#include <stdio.h>

#include "ds_canvas.h"
#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- ticks ------------------------------------------------------------- */

/* Nice ticks covering [lo, hi]: step is 1, 2 or 5 times a power of ten, the
 * ticks are first + i*step for 0 <= i < count, all inside [lo, hi] (up to
 * rounding), and count is as close to `target` as the 1-2-5 steps allow.
 * decimals: digits after the decimal point that label every tick exactly
 * (fixed notation); sci: 1 when labels use m\times10^{e} (|values| >= 1e5
 * or all below 1e-3). */
typedef struct ds_ticks {
    double step, first;
    int count, decimals, sci;
    /* 0: linear, tick i = first + i*step; 1: decades, tick i = 10^(first + i*step);
     * 2: 1-2-5 x 10^k, tick i the (first + i)-th of ..., 1, 2, 5, 10, 20, ... (1 is the 0th) */
    int log;
} ds_ticks;

enum { DS_TICKS_MAX = 64 };

/* lo > hi is swapped; lo == hi or non-finite input gives count 0 and
 * DS_ERR_RANGE.  target is clamped to 2..DS_TICKS_MAX/2. */
int ds_plot_ticks(double lo, double hi, int target, ds_ticks *out);
/* Ticks for a logarithmic axis over [lo, hi], 0 < lo < hi: 1-2-5 x 10^k
 * when that gives at least 3 ticks and at most target + 2; otherwise, if
 * the range holds at least two powers of ten, decades (every 1, 2, 3, 5,
 * 10, ... decades, the fewest that stay within target + 1 ticks); else the
 * linear ticks of ds_plot_ticks (log 0), which a log axis places at their
 * logarithms.  sci: labels as m\times10^{e} (values >= 1e5 or < 1e-3).
 * DS_ERR_RANGE (count 0) for lo <= 0 or a degenerate or non-finite range. */
int ds_plot_log_ticks(double lo, double hi, int target, ds_ticks *out);
/* Value of tick i (exact zero for the tick at 0). */
double ds_plot_tick_value(const ds_ticks *t, int i);
/* Label of tick i in ds_font markup ("0.5", "-20", "2\times10^{5}", "10^{5}"). */
void ds_plot_tick_label(const ds_ticks *t, int i, char *buf, size_t size);

/* ---- min/max decimation -------------------------------------------------- */

/* The y-range a polyline covers in each of `cols` pixel columns: column c
 * spans x in [x0 + c*(x1-x0)/cols, x0 + (c+1)*(x1-x0)/cols].  Segments are
 * interpolated across column edges, so a connected line leaves no gaps; a
 * non-finite point breaks the line; an isolated point marks its column.
 * lo[c] > hi[c] (+inf, -inf) for a column the line does not touch.
 * x and y are read with `stride` bytes between points (0: sizeof(double)). */
void ds_plot_column_ranges(const double *x, const double *y, size_t n, size_t stride, double x0,
                           double x1, int cols, float *lo, float *hi);

/* ---- building a figure --------------------------------------------------- */

typedef struct ds_figure ds_figure;
typedef struct ds_panel ds_panel; /* owned by its figure */

/* The palette: Okabe & Ito's colour-blind-safe colours (blue, vermillion,
 * bluish green, reddish purple, orange, sky blue, black), index modulo 7. */
ds_rgba ds_plot_color(int index);

typedef enum ds_plot_line {
    DS_PLOT_SOLID = 0,
    DS_PLOT_DASHED,
    DS_PLOT_DOTTED,
    DS_PLOT_NO_LINE /* markers only */
} ds_plot_line;

typedef struct ds_series_style {
    ds_rgba color;
    float width; /* [px] at scale 1 (the figure scale multiplies it) */
    ds_plot_line line;
    int marker;        /* a ds_marker, or -1 for none */
    float marker_size; /* [px] at scale 1 */
    int hollow;        /* 1: the marker's inside is left white */
} ds_series_style;

/* Palette colour `index`, solid, 1.5 px, no markers. */
ds_series_style ds_series_style_default(int index);

/* Points of a series: x[i] and y[i] live `stride` bytes apart (0:
 * sizeof(double)), so arrays of structs (ds_sample) plot without a copy;
 * plotted values are value * scale. */
typedef struct ds_xy {
    const double *x, *y;
    size_t n, stride;
    double x_scale, y_scale;
} ds_xy;

/* Plain arrays, scale 1. */
ds_xy ds_xy_arrays(const double *x, const double *y, size_t n);
/* Fields of an array of structs (stride = sizeof the struct). */
ds_xy ds_xy_strided(const double *x, const double *y, size_t n, size_t stride, double x_scale,
                    double y_scale);

typedef enum ds_legend_pos {
    DS_LEGEND_AUTO = 0, /* the inside corner the data crosses least; ABOVE if all are busy */
    DS_LEGEND_NONE,
    DS_LEGEND_ABOVE, /* one row above the plot area, right-aligned (never hides data) */
    DS_LEGEND_UPPER_RIGHT,
    DS_LEGEND_UPPER_LEFT,
    DS_LEGEND_LOWER_RIGHT,
    DS_LEGEND_LOWER_LEFT,
    DS_LEGEND_RIGHT, /* inside, at the right edge, centred vertically (never chosen by AUTO) */
    DS_LEGEND_LEFT   /* the same at the left edge */
} ds_legend_pos;

/* A figure of rows x cols panels on a width x height pixel image.  *out is
 * owned by the caller (ds_figure_free).  DS_ERR_RANGE for a bad size or
 * grid (1..16 rows and columns, 64..8192 pixels), DS_ERR_NOMEM. */
int ds_figure_create(int width, int height, int rows, int cols, ds_figure **out, ds_error *err);
void ds_figure_free(ds_figure *f);

/* Title above all panels; note (e.g. a caption) in small type below them. */
void ds_figure_title(ds_figure *f, const char *markup);
void ds_figure_note(ds_figure *f, const char *markup);
/* Size multiplier for fonts, line widths and margins (default: from the
 * image size, 1 at 1280x720). */
void ds_figure_scale(ds_figure *f, float scale);
/* A further multiplier for the fonts alone (default 1; 0.25 to 4, else
 * ignored): larger text, same lines; the layout makes room for it. */
void ds_figure_text_scale(ds_figure *f, float k);
/* The figure is drawn where the target is white already (a frame is
 * cleared white), so ds_figure_draw does not clear its rectangle: on
 * llvmpipe a clear of part of a target is a quad over every pixel. */
void ds_figure_on_white(ds_figure *f);
int ds_figure_panel_count(const ds_figure *f);
/* Panel i (row-major), NULL if out of range. */
ds_panel *ds_figure_panel(ds_figure *f, int i);

/* Panel letters default to "(a)", "(b)", ... in row-major order; NULL or ""
 * removes it. */
void ds_panel_letter(ds_panel *p, const char *markup);
void ds_panel_title(ds_panel *p, const char *markup);
void ds_panel_xlabel(ds_panel *p, const char *markup);
void ds_panel_ylabel(ds_panel *p, const char *markup);
/* Fixed axis range; NaN for either end keeps that end automatic (x: the
 * data range; y: the data range plus 5 %). */
void ds_panel_xrange(ds_panel *p, double lo, double hi);
void ds_panel_yrange(ds_panel *p, double lo, double hi);
/* Whether the x tick labels are drawn (default 1; 0 for stacked panels
 * sharing the x axis of the panel below). */
void ds_panel_xtick_labels(ds_panel *p, int show);
void ds_panel_legend(ds_panel *p, ds_legend_pos pos);
/* Logarithmic axes (on = 1; default 0).  Data, ranges and reference lines
 * at values <= 0 are left out; a fixed range end <= 0 stays automatic. */
void ds_panel_xlog(ds_panel *p, int on);
void ds_panel_ylog(ds_panel *p, int on);

/* A series; label NULL keeps it out of the legend.  style NULL: the next
 * palette colour of this panel. */
void ds_panel_series(ds_panel *p, const char *label, ds_xy data, const ds_series_style *style);
/* Vertical error bars on the series added last: +-half_widths[i] (NaN or
 * 0: none; a bar shorter than a pixel is not drawn), read at the series'
 * stride and y scale.  Not copied: keep the array valid until drawn.
 * Dense series (drawn by columns) show no error bars. */
void ds_panel_series_errors(ds_panel *p, const double *half_widths);

/* A horizontal reference line at y across the axes (e.g. W_f,max). */
void ds_panel_hline(ds_panel *p, double y, const char *label, const ds_series_style *style);
/* A shaded interval x0..x1 over the full height; intervals with the same
 * label share one legend entry (label NULL: none). */
void ds_panel_shade(ds_panel *p, double x0, double x1, ds_rgba color, const char *label);
/* Text at data point (tx, ty) (its centre) with an arrow to the data point
 * (x, y); arrow 0 draws the text only. */
void ds_panel_annotate(ds_panel *p, const char *markup, double x, double y, double tx, double ty,
                       int arrow);
/* A vertical cursor line at x (NaN removes it), with an optional label. */
void ds_panel_cursor(ds_panel *p, double x, const char *label);

/* ---- heatmaps and contour lines ----------------------------------------- */

typedef struct ds_colormap ds_colormap; /* src/render/ds_colormap.h */

/* What became of the run at a grid point. */
typedef enum ds_cell_status {
    DS_CELL_OK = 0,
    DS_CELL_FAILED = 1,   /* no value: hatched, with a legend entry */
    DS_CELL_UNSETTLED = 2 /* a value whose averages had not settled: a dot, with a legend entry */
} ds_cell_status;

/* A field on a rectilinear grid: z[j * nx + i] is the value at the grid
 * point (x[i], y[j]), NaN where there is none.  x and y are strictly
 * monotone (either way, any spacing; positive on a log axis).  status is
 * NULL (all ok) or one ds_cell_status per point, in z's order.  Not
 * copied: the arrays must stay valid until the figure is drawn. */
typedef struct ds_field {
    const double *x, *y;
    int nx, ny;
    const double *z;
    const unsigned char *status;
} ds_field;

/* A heatmap of the field: each grid point's cell is a rectangle centred on
 * it with edges halfway (in axis coordinates, so geometric on a log axis)
 * to its neighbours, the outer cells as wide as their inner neighbour's
 * half-spacing on both sides (a single point: one unit, or one decade, in
 * all), coloured through `map` (copied; values outside its range take its
 * end colours, NaN its nodata colour).  Failed cells are hatched and
 * not-settled ones carry a small dot; the legend gets an entry for each
 * kind present ("failed", "not settled" unless ds_panel_heatmap_labels
 * says otherwise).  A colour bar with ticks and bar_label (NULL: none)
 * stands right of the plot area, inside the panel's space.  Without a
 * fixed range the axes span the cells exactly.  One heatmap per panel (a
 * second call replaces the first).  A grid that is not strictly monotone
 * (or not positive on a log axis), or nx or ny < 1, is a DS_ERR_RANGE from
 * ds_figure_layout naming the panel. */
void ds_panel_heatmap(ds_panel *p, const ds_field *field, const ds_colormap *map,
                      const char *bar_label);
/* The legend's words for failed and not-settled cells (NULL: the defaults;
 * "" leaves the entry out). */
void ds_panel_heatmap_labels(ds_panel *p, const char *failed, const char *unsettled);

typedef struct ds_contour_lines_style {
    ds_rgba color;    /* lines and their labels; opaque draws cleanest (the canvas
                         darkens a translucent polyline at its vertices) */
    float width;      /* [px] at scale 1 */
    float bold_width; /* the bold level's [px] */
    int labels;       /* label the levels along the lines (1) or not (0) */
} ds_contour_lines_style;

/* Opaque dark grey, 1 px, bold 2.2 px, labelled. */
ds_contour_lines_style ds_contour_lines_style_default(void);

/* Contour lines of the panel's heatmap field at the n given levels
 * (copied), or, for levels NULL or n = 0, at the colour bar's ticks.
 * bold: a level drawn bold (added if it is not among them; NaN: none),
 * e.g. gain = 1.  Lines are traced on the grid points (ds_contour: linear
 * between points in axis coordinates, holes at missing values) and carry
 * their level as a label, along a straight enough stretch inside the plot,
 * on a halo, with the line broken under it; labels keep clear of one
 * another and of marker series.  style NULL: the default.  Without a
 * heatmap nothing is drawn. */
void ds_panel_contours(ds_panel *p, const double *levels, int n, double bold,
                       const ds_contour_lines_style *style);

/* ---- layout ------------------------------------------------------------ */

typedef struct ds_plot_rect {
    float x, y, w, h; /* pixels, origin top-left */
} ds_plot_rect;

/* Where a panel ended up, after ds_figure_layout. */
typedef struct ds_panel_layout {
    ds_plot_rect plot;     /* plot area: integer edges; the frame is drawn on its border pixels */
    ds_plot_rect legend;   /* legend box (w = 0: none) */
    double x0, x1, y0, y1; /* axis ranges in data units */
    ds_ticks xticks, yticks;
    ds_transform to_px; /* axis coordinates -> pixel centre coordinates; an axis
                           coordinate is the value, or log10 of it on a log axis */
    int xlog, ylog;
    ds_plot_rect colorbar; /* the colour bar's gradient (w = 0: none) */
    ds_ticks cticks;       /* its ticks (values of the field) */
    int legend_entries;
} ds_panel_layout;

/* The pixel position of data point (x, y) in a panel (log axes included);
 * NaN for a value <= 0 on a log axis. */
void ds_panel_layout_point(const ds_panel_layout *L, double x, double y, double *px, double *py);

/* Computes ranges, ticks and every rectangle.  Drawing calls it again, so
 * call it only to query.  Returns the sticky error (DS_ERR_NOMEM) or
 * DS_ERR_RANGE if the figure is too small for its labels. */
int ds_figure_layout(ds_figure *f, ds_error *err);
/* The layout of panel i (after ds_figure_layout); 0, or -1 if out of range. */
int ds_figure_panel_layout(const ds_figure *f, int i, ds_panel_layout *out);

/* ---- drawing ------------------------------------------------------------- */

/* Memory the drawing of figures reuses (images, column spans), so a warm
 * frame allocates nothing. */
typedef struct ds_plot_buffers ds_plot_buffers;
int ds_plot_buffers_create(ds_plot_buffers **out, ds_error *err);
void ds_plot_buffers_free(ds_plot_buffers *g);

/* Lays out and draws the figure into the canvas's image (ds_canvas_begin),
 * with the figure's top-left corner at pixel (ox, oy) of it (for
 * compositing a plot into a larger frame).  Flushes the canvas.  Clears
 * the figure's rectangle to white first, unless ds_figure_on_white. */
int ds_figure_draw(ds_figure *f, ds_canvas *c, ds_plot_buffers *g, float ox, float oy,
                   ds_error *err);

/* Convenience: a canvas (drawing on `threads` threads), its buffers and an
 * RGB image, for rendering figures to images.  *out owned by the caller
 * (ds_plot_renderer_free). */
typedef struct ds_plot_renderer ds_plot_renderer;
int ds_plot_renderer_create(int width, int height, int threads, ds_plot_renderer **out,
                            ds_error *err);
void ds_plot_renderer_free(ds_plot_renderer *r);
/* Renders a figure (at the figure's size); *rgb (top-down RGB8,
 * width*height*3 of the figure) is owned by the renderer and valid until
 * the next render. */
int ds_plot_renderer_render(ds_plot_renderer *r, ds_figure *f, const unsigned char **rgb,
                            ds_error *err);
/* Draws draw(c, user) on a white width x height image and returns it as
 * ds_plot_renderer_render does: for an image that is not a figure (a
 * table).  draw queues on c; an error it returns stops the image. */
int ds_plot_renderer_draw(ds_plot_renderer *r, int width, int height,
                          int (*draw)(ds_canvas *c, void *user, ds_error *err), void *user,
                          const unsigned char **rgb, ds_error *err);
/* The figure's image size [px]. */
void ds_figure_size(const ds_figure *f, int *width, int *height);

#ifdef __cplusplus
}
#endif
#endif
