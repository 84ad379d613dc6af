/* ds_contour: contour lines of a field on a rectilinear grid (marching
 * squares), joined into polylines, and where to label them.
 *
 * The field: values z[j * nx + i] at the grid's NODES (x[i], y[j]), the
 * points where a map was computed, with x and y strictly monotone (either
 * direction, any spacing).  Each cell between four nodes is interpolated
 * linearly along its edges, so a line crosses an edge where the linear
 * interpolant of its two end values equals the level; a node counts as
 * above the level when z >= level.  A cell with a non-finite corner (a
 * failed run) has no lines: they stop at the edges of the cells around a
 * missing node and leave a hole, never a guessed line.  A saddle cell (two
 * opposite corners above, two below) is resolved by the mean of its four
 * corners: when it is above the level the two above corners are joined
 * through the cell.
 *
 * Lines are oriented with the higher values on their LEFT in a frame where
 * x and y grow to the right and up (grid index order); a line ends where it
 * reaches the grid's border or a hole, or is a closed loop, whose last
 * vertex repeats its first.  The output is a function of the input alone
 * (same order, same bits every time).
 *
 * Coordinates are whatever the caller gives: data units, log10 of them, or
 * pixels.  Interpolation is linear in those coordinates, so a caller
 * drawing on a log axis passes log10 values or pixels (what the plot engine
 * does: interpolation linear in what the reader sees). */
#ifndef DS_CONTOUR_H
#define DS_CONTOUR_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Polylines of one level.  Owned by the caller: ds_contour_init before the
 * first use, ds_contour_free at the end; reuse across levels and grids
 * (each trace replaces the previous lines and keeps the memory). */
typedef struct ds_contour {
    double *xy; /* vertex k is (xy[2k], xy[2k+1]) */
    int *start; /* line l is vertices start[l] .. start[l+1]-1 (start[n_lines] == n_points) */
    unsigned char *closed; /* line l is a closed loop */
    int n_points, n_lines;
    /* private */
    int cap_points, cap_lines;
    int *next; /* per grid edge: the edge the line goes on to, or -1 */
    unsigned char *mark;
    int *touched; /* the edges a segment leaves from */
    size_t cap_edges;
} ds_contour;

void ds_contour_init(ds_contour *c);
void ds_contour_free(ds_contour *c);

/* The lines of z = level (see above); z has nx * ny values.  DS_ERR_RANGE
 * if nx or ny < 2, the grid has more than 2^28 nodes, or x or y are not
 * finite and strictly monotone (the message says where); DS_ERR_NOMEM.
 * On error c holds no lines.  A non-finite level gives no lines. */
int ds_contour_trace(ds_contour *c, const double *x, int nx, const double *y, int ny,
                     const double *z, double level, ds_error *err);

/* Vertex count of line l and a pointer to its first vertex. */
int ds_contour_line(const ds_contour *c, int l, const double **xy);

/* A place for a label along a line: a stretch of the requested length
 * whose chord the line stays near. */
typedef struct ds_contour_label {
    double x, y;      /* the stretch's midpoint (on its chord) */
    double ux, uy;    /* unit vector along the chord, in the line's direction */
    double s0, s1;    /* the stretch as arc length from the line's first vertex; on a
                         closed loop s1 may pass the loop's length (it wraps) */
    double deviation; /* largest distance of the line from the chord in the stretch */
} ds_contour_label;

/* Up to `max` stretches of arc length `length` along line l, best first:
 * every point of a stretch inside box = {x0, y0, x1, y1} (the caller's
 * margins from the panel's edges), the line within `tol` of the stretch's
 * chord and the chord at least 0.8 length long (a straight enough run),
 * preferring the straightest and, on an open line, the middle; centres at
 * least `spacing` apart along the line.  A line shorter than 2 * length
 * gets none (a label would hide most of it).  Returns how many were
 * written.  Pure: no allocation, deterministic. */
int ds_contour_label_anchors(const ds_contour *c, int l, double length, double tol,
                             const double box[4], double spacing, ds_contour_label *out, int max);

#ifdef __cplusplus
}
#endif
#endif
