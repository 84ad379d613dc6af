/* ds_colormap: values -> sRGB colours for heatmaps and their colour bars.
 *
 * Two maps:
 * - sequential: viridis (van der Walt, Smith and Firing, 2015; CC0), the
 *   published 256-entry sRGB table, interpolated linearly between entries.
 *   Perceptually uniform, CIELAB lightness L* rising from 15 (dark violet)
 *   to 92 (yellow), readable in grey and by colour-blind readers.
 * - diverging: Moreland's cool-warm ("Diverging Color Maps for Scientific
 *   Visualization", 2009), computed exactly by his construction: blue
 *   sRGB (59, 76, 192) and red (180, 4, 38) interpolated in his Msh polar
 *   form of CIELAB (D65) through a neutral grey of M = 88.  L* RISES from
 *   38 at either end to 88 at the neutral centre, monotonically on each
 *   side, so the centre (e.g. gain = 1) is the lightest colour and both
 *   directions away from it darken.  Low values are blue, high ones red.
 *
 * A map covers the caller's value range [lo, hi]; values beyond it take
 * the colour of the nearer end, NaN (and, on a log map, values <= 0) the
 * "no data" colour.  A diverging map puts `centre` at the neutral colour
 * and is symmetric about it: the farther of lo and hi from the centre gets
 * the full end colour, the nearer end a proportionally lighter one.  With
 * log = 1 positions are taken in log(value), which is what a ratio such as
 * a gain needs: a gain of 2 and one of 1/2 are equally far from 1.
 *
 * A ds_colormap is a small value (no allocation): copy it freely.  All
 * functions are pure and thread safe. */
#ifndef DS_COLORMAP_H
#define DS_COLORMAP_H

#include "ds_canvas.h"
#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_colormap_kind {
    DS_COLORMAP_VIRIDIS = 0, /* sequential */
    DS_COLORMAP_COOLWARM = 1 /* diverging */
} ds_colormap_kind;

/* Filled by ds_colormap_sequential / ds_colormap_diverging; the caller may
 * change `nodata` afterwards, nothing else. */
typedef struct ds_colormap {
    ds_colormap_kind kind;
    double lo, hi;  /* value range, lo < hi */
    double centre;  /* diverging: the neutral value, lo <= centre <= hi; NaN otherwise */
    int log;        /* positions from log10(value) */
    ds_rgba nodata; /* NaN input (default: white, the figure's background) */
    /* derived: position t = t0 + dt * u, u the value or its log10; the
     * diverging map's end colours in Moreland's Msh coordinates */
    double t0, dt;
    double ends[2][3];
} ds_colormap;

/* Viridis over [lo, hi] (log: in log10, lo > 0).  DS_ERR_RANGE (and *out
 * untouched) unless lo < hi are finite (and positive for log). */
int ds_colormap_sequential(double lo, double hi, int log, ds_colormap *out, ds_error *err);
/* Cool-warm over [lo, hi] with the neutral colour at centre, symmetric in
 * the value (log 0) or in log10 of it (log 1).  DS_ERR_RANGE unless lo <
 * hi and lo <= centre <= hi are finite (and positive for log). */
int ds_colormap_diverging(double lo, double centre, double hi, int log, ds_colormap *out,
                          ds_error *err);

/* Where a value sits along the map: 0 at the low-end colour, 1 at the
 * high-end one, 0.5 at a diverging map's centre; clamped to [0, 1].  For
 * a diverging map lo and hi map inside [0, 1] (one of them at an end).
 * NaN for NaN input or, on a log map, a value <= 0. */
double ds_colormap_position(const ds_colormap *m, double value);
/* Where a colour bar for [lo, hi] puts a value: 0 at lo, 1 at hi, linear
 * in the value or its log10; clamped; NaN as above. */
double ds_colormap_bar_position(const ds_colormap *m, double value);
/* The value a colour bar for [lo, hi] puts at q in [0, 1] (clamped): the
 * inverse of ds_colormap_bar_position. */
double ds_colormap_bar_value(const ds_colormap *m, double q);
/* The map's colour at position t in [0, 1] (clamped; NaN: nodata). */
ds_rgba ds_colormap_at(const ds_colormap *m, double t);
/* The colour of a value: ds_colormap_at(m, ds_colormap_position(m, value)).
 * Opaque (alpha 1) except the nodata colour, which is the caller's. */
ds_rgba ds_colormap_color(const ds_colormap *m, double value);

#ifdef __cplusplus
}
#endif
#endif
