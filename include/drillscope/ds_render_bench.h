/* ds_render_bench: timings of the rendering base for `drillscope bench`. */
#ifndef DS_RENDER_BENCH_H
#define DS_RENDER_BENCH_H

#include <stdio.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Renders a 1280x720 four-panel plot figure (22,000-point series min/max
 * decimated to 2 points per pixel column, axes, dashed grids, ~100 labels)
 * through ds_gl + ds_canvas, and prints one line per figure to out:
 * milliseconds per frame for building the geometry, for render + readback,
 * with PNG writing, and per PNG encode for several encoder settings.  The
 * last figure is kept as $TMPDIR/drillscope-bench-figure.png (or /tmp) for a
 * look.  Returns DS_OK or the first error (DS_ERR_GL without a context). */
int ds_bench_render_base(FILE *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
