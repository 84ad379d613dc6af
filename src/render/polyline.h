/* ds_polyline_simplify: drops the points of a polyline that a chord of
 * their neighbours passes within tol of (and between its ends), so the
 * shape is the same to tol.  For drawing glyph strokes at small sizes. */
#ifndef DS_RENDER_POLYLINE_H
#define DS_RENDER_POLYLINE_H

/* Simplifies the n points (x, y pairs) of xy in place; the first and last
 * stay.  Polylines of more than 64 points are left as they are.  Returns
 * how many points remain. */
int ds_polyline_simplify(float *xy, int n, float tol);

#endif
