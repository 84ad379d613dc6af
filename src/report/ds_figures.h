/* ds_figures: the figures of one run, as `drillscope plot` and the report
 * write them: each a PNG with a CSV of exactly the plotted data beside it.
 *
 *   NAME_timeseries.png/.csv  stacked panels over time: (a) bit axial
 *       velocity, (b) WOB W with W_c, W_f and W_f,max (dashed), (c) TOB T,
 *       (d) bit rotary speed with Omega_0 (dashed), (e) tool contraction
 *       (tool model only); axial-stick intervals (axial or torsional
 *       stick: the bit at rest axially) shaded on every panel.  Full
 *       resolution: every recorded sample is plotted (min/max per pixel
 *       column on screen) and written to the CSV.
 *   NAME_es.png/.csv  the E-S diagram (ds_esdiagram) of the run: friction
 *       line, cutting point, the run's state point and its instantaneous
 *       trajectory over the averaging window. */
#ifndef DS_FIGURES_H
#define DS_FIGURES_H

#include "drillscope/ds_config.h"
#include "drillscope/ds_error.h"
#include "ds_esdiagram.h"
#include "ds_plot.h"
#include "ds_png.h"
#include "drillscope/ds_record.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Builds the time-series figure of a run (width x height px).  The figure
 * refers to rec's samples: keep rec alive until it is drawn.  *out owned by
 * the caller (ds_figure_free). */
int ds_figures_timeseries(const ds_record *rec, const ds_scenario *sc, int width, int height,
                          ds_figure **out, ds_error *err);
/* Writes the time-series figure's data: t, dU_b/dt, W, W_c, W_f, W_f,max,
 * T, Omega_b, Omega_0, contraction (tool only), axial stick (0/1), regime. */
int ds_figures_timeseries_csv(const ds_record *rec, const ds_scenario *sc, const char *path,
                              ds_error *err);

/* Renders a figure with r and writes it as a PNG (opts NULL: the defaults). */
int ds_figures_write_png(ds_plot_renderer *r, ds_figure *f, const char *path,
                         const ds_png_options *opts, ds_error *err);

/* Writes exactly what ds_es_plot draws: "S [MPa],E [MPa],item" rows for the
 * friction line's two ends, the cutting point, each state point and each
 * trajectory point, the item naming which. */
int ds_figures_write_es_csv(const ds_es_diagram *es, const char *path, ds_error *err);

/* Writes DIR/NAME_timeseries.{png,csv} and DIR/NAME_es.{png,csv} (DIR is
 * created; NAME is the scenario's name, "run" for the base config), with r
 * (NULL: a renderer is made for the call).  The E-S diagram is
 * es_width x es_height.  Returns DS_OK or the first error. */
int ds_figures_write_run(ds_plot_renderer *r, const ds_record *rec, const ds_scenario *sc,
                         const char *dir, int width, int height, int es_width, int es_height,
                         ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
