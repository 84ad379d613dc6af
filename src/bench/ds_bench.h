/* ds_bench: the speed figures `drillscope bench` prints.  They are printed,
 * never asserted (machines are shared and noisy); docs/performance.md keeps
 * the measurements with their dates. */
#ifndef DS_BENCH_H
#define DS_BENCH_H

#include <stdio.h>

#include "drillscope/ds_config.h"
#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"

/* Integrator cost per step of both models (bm_50 and ast_50 of cfg), in
 * their limit cycles and on their nominal solutions, then the wall time of
 * every scenario of cfg and how far its averages move when the step is
 * halved.  Best of several runs on one core.  DS_OK or the first error. */
int ds_bench_simulation(const ds_config *cfg, const char *config_name, FILE *out, ds_error *err);

/* Times the runs of a map: a 10 x 10 grid of base (a scenario of cfg) over
 * 30-150 rev/min and 5-40 ft/hr, both models, through ds_batch_run on one
 * thread and on every core, and with the map's approximations (early stop,
 * warm start along the rows, both; the map options' defaults) on every
 * core, best of 3 rounds that alternate them all.  Prints runs per second
 * and milliseconds per run (of both models together and of each, for the
 * exact runs), the projected wall time of a 10^4-run map (100 x 50 cells x 2
 * models) over the same envelope, and for each approximation the time it
 * simulated per run and the median and largest relative change of <W> and
 * of the efficiency against the exact runs.  DS_OK or the first error. */
int ds_bench_map(const ds_config *cfg, const char *base, FILE *out, ds_error *err);

/* Times a 100 x 100 stability map of `kind` over rotary speed 30-150 rev/min
 * and V_0 5-40 ft/hr, the other parameters from base (resolved), on one
 * thread and on two, and prints cells per second and the wall time of each
 * to out (one line each).  Returns DS_OK, or the first point's error. */
int ds_bench_stability(const ds_physical_params *base, ds_model_kind kind, FILE *out,
                       ds_error *err);

/* Renders a 1280x720 four-panel plot figure (22,000-point series min/max
 * decimated to 2 points per pixel column, axes, dashed grids, ~100 labels)
 * through ds_canvas, and prints to out: milliseconds per figure for
 * building the geometry, for drawing it and copying it to RGB, with PNG
 * writing, and per PNG encode for several encoder settings.  The last
 * figure is kept as $TMPDIR/drillscope-bench-figure.png (or /tmp) for a
 * look.  Returns DS_OK or the first error. */
int ds_bench_render_base(FILE *out, ds_error *err);

/* A 1280x720 four-panel figure of 22,000-point series (two series per
 * panel, legend, shading, labels) built, rendered and written as PNG
 * repeatedly; prints medians in ms of build, render + readback, PNG write
 * and total per figure, and PNG encode alone.  Keeps the last figure as
 * $TMPDIR/drillscope-bench-plot.png (or /tmp). */
int ds_bench_plot(FILE *out, ds_error *err);

/* A 1280x720 figure of two 100 x 50 heatmaps (failed and not-settled
 * cells, colour bars, markers) drawn with axes only, with the heatmaps and
 * with labelled contours too; prints the medians of layout + render +
 * readback and the cost per panel of cells and of contours. */
int ds_bench_heatmap(FILE *out, ds_error *err);

/* Composite 1280x720 frames per second with PNG writing (Appendix B tool
 * model at 50 rev/min, into a temporary directory), for 100 and 300 frames,
 * and the peak RSS growth between the two runs. */
int ds_bench_animation(FILE *out, ds_error *err);

#endif
