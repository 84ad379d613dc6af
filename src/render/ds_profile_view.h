/* ds_profile_view: the bottomhole profile unrolled over one revolution.
 *
 * x is the angle around the hole in the rock's frame (0..360 deg), y the
 * depth below the blades [mm], down.  Drawn: the rock surface now (n copies
 * of the last 2 pi/n of one blade's path, the helicoidal staircase of the
 * paper's Fig. 3b) filled as rock; the earlier passes of every blade over
 * the last revolution, faint, above it (rock since cut away); the blades
 * where they are; the depth of cut d_n marked and labelled in front of one
 * blade; the direction of rotation.  Pure ds_canvas drawing, no state. */
#ifndef DS_PROFILE_VIEW_H
#define DS_PROFILE_VIEW_H

#include "ds_canvas.h"
#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_profile_view_data {
    /* One blade's path over the last revolution, oldest first: depth of the
     * bit when it passed each angle, relative to the bit now [m]
     * (ds_sim_profile with span 2 pi). */
    const double *revolution;
    int n;
    double bit_angle; /* Phi_b [rad]: where blade 0 is */
    int blades;
    double doc; /* d_n [m], for the label */
    ds_regime regime;
} ds_profile_view_data;

/* Draws into the pixel rectangle (x, y, w, h) with labels of font_size px,
 * over what is there: the caller gives it a white background (a frame is
 * cleared white).  The depth axis is fixed per call from depth_range [m]
 * (the relief shown, e.g. the largest d_n expected; at least the relief in
 * the data). */
void ds_profile_view_draw(ds_canvas *c, float x, float y, float w, float h,
                          const ds_profile_view_data *d, double depth_range, float font_size);

#ifdef __cplusplus
}
#endif
#endif
