/* ds_scene: the 3-D bottomhole assembly (drill collar, antistall tool with
 * its helical spline and spring, lower BHA, PDC bit, rock with the
 * bottomhole staircase and a cut-away), shaded, lit and drawn into a
 * viewport of the current framebuffer.
 *
 * Scene units are metres, y up, origin on the axis at the nominal bit face;
 * the frame follows the nominal motion V_0 t, so only perturbations move
 * things vertically.  Lengths along the string are shortened (the lower BHA
 * is 44.6 m long); radii are true.  Two stated exaggeration factors make
 * sub-millimetre motion visible: one for the bit's axial motion and the rock
 * relief, one for the tool contraction (tens of mm).  Angles are true.
 *
 * Static meshes are built once at create (level of detail from the viewport
 * size); per frame only transforms change, plus the small rock mesh rebuilt
 * from the profile.  Needs a current GL 3.3 context for create, draw, free. */
#ifndef DS_SCENE_H
#define DS_SCENE_H

#include "ds_canvas.h"
#include "ds_gl.h"
#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"
#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_scene_setup {
    ds_model_kind model;        /* benchmark: no tool drawn */
    int blades;                 /* n, 1..64 */
    double bit_radius;          /* a [m] (drawn true) */
    double nominal_contraction; /* U_0 - U_b0 [m], for the labels */
    double helix_lead;          /* p = 2 pi alpha [m]: the spline is drawn with it */
    double axial_exaggeration;  /* bit axial motion and rock relief drawn this many times */
    double tool_exaggeration;   /* tool contraction drawn this many times */
    int width, height;          /* viewport size [px]: chooses the level of detail */
    float text_scale;           /* labels, badge and scale bars this many times the size the
                                   viewport's height gives them (0 counts as 1) */
    int back_faces; /* 1: the closed parts' back faces are drawn too; they never show, so
                       the picture is the same (tests check that it is), only slower */
} ds_scene_setup;

/* What one frame shows (physical units, as ds_sample). */
typedef struct ds_scene_state {
    double bit_angle, bha_angle; /* Phi_b, Phi [rad] */
    double bit_depth;            /* U_b - U_b0(t) [m], down positive */
    double tool_contraction;     /* (U - U_b) - (U_0 - U_b0) [m] */
    double doc;                  /* d_n [m] */
    ds_regime regime;
    /* Rock depth relative to the bit over the last 2 pi/n of bit rotation,
     * oldest first (ds_sim_profile with span 2 pi/n) [m]; NULL: flat. */
    const double *profile;
    int n_profile;
} ds_scene_state;

/* Where the parts are for a state, in scene units: what the picture shows
 * (tests measure the drawn contraction here). */
typedef struct ds_scene_layout {
    double bit_offset;       /* vertical offset of the bit and lower body [m] */
    double upper_offset;     /* vertical offset of the upper body and collar [m] */
    double housing_bottom;   /* y of the upper body's lower end [m] */
    double mandrel_shoulder; /* y of the lower body's shoulder [m] */
    double exposed_spline;   /* housing_bottom - mandrel_shoulder [m] (0 without tool) */
    double spring_length;    /* [m] (0 without tool) */
    int clamped;             /* 1: the exaggerated contraction exceeded the drawn travel */
} ds_scene_layout;

typedef struct ds_scene ds_scene;

/* Builds the static meshes in gl's context, drawn with its programs
 * (scene.*, scene_bg.*, ds_gl_program).  *out owned by the caller
 * (ds_scene_free).  DS_ERR_RANGE for a bad setup, DS_ERR_GL, DS_ERR_NOMEM. */
int ds_scene_create(ds_gl *gl, const ds_scene_setup *setup, ds_scene **out, ds_error *err);
void ds_scene_free(ds_scene *s); /* NULL ok; the creating context must be current */

/* Pure geometry: no GL. */
void ds_scene_layout_of(const ds_scene *s, const ds_scene_state *st, ds_scene_layout *out);

/* Draws the scene over the whole bound target of w x h pixels (a frame
 * gives it a multisampled layer of its own): background, depth cleared,
 * depth test on while drawing.  Leaves the viewport on the target, the
 * depth test and the scissor off, as ds_canvas expects.  DS_ERR_GL. */
int ds_scene_draw(ds_scene *s, const ds_scene_state *st, int w, int h, ds_error *err);
/* The two halves of ds_scene_draw.  The background is the same for every
 * state: the gradient and the rock block, which never moves, with their
 * depth (a frame draws it once and copies its colour and depth).  The
 * objects, the moving parts and the rock the bit shapes, are drawn over
 * the background's colour and depth, which the target must hold.  *drawn
 * (if not NULL) gets a rectangle that holds every pixel the objects
 * touched: outside it the target keeps its colour and depth. */
void ds_scene_draw_background(ds_scene *s, int w, int h);
int ds_scene_draw_objects(ds_scene *s, const ds_scene_state *st, int w, int h, ds_gl_rect *drawn,
                          ds_error *err);

/* Annotations drawn with the canvas over the last ds_scene_draw target (in
 * its pixels, origin top-left; a canvas transform places them elsewhere):
 * part labels with leader lines (to a point of the part in view), the
 * regime badge, and the scale bars that state both exaggeration factors. */
void ds_scene_annotate(const ds_scene *s, const ds_scene_state *st, ds_canvas *c);

/* A part's label as ds_scene_annotate places it, in pixels of the last
 * drawn target (origin top-left). */
typedef struct ds_scene_label {
    char text[64];            /* ds_font markup */
    float x, y;               /* the text's end at the margin (its right end when right), its row */
    float box[4];             /* its light backing: x, y, width, height */
    float leader_x;           /* where its leader leaves it, at row y */
    float anchor_x, anchor_y; /* the point of the part the leader ends at */
    int right;                /* on the right margin */
} ds_scene_label;
enum { DS_SCENE_LABELS = 8 };

/* The labels for state st: each beside its part's silhouette, its row its
 * anchor's where that is free; on each side the rows are spread so that no
 * two backings overlap, within the view and clear of the regime badge and
 * the scale bars where there is room.  A part out of view gets none.
 * Returns their count (at most DS_SCENE_LABELS).  Pure geometry: no GL. */
int ds_scene_labels(const ds_scene *s, const ds_scene_state *st,
                    ds_scene_label out[DS_SCENE_LABELS]);

/* Pixel position (top-left origin) of scene point (x, y, z) in the last
 * drawn rectangle; 0 if behind the camera. */
int ds_scene_project(const ds_scene *s, double x, double y, double z, float *px, float *py);

/* Triangles of the whole scene as ds_scene_draw draws it (the static parts,
 * the rock block included, and the rock the last state shaped). */
int ds_scene_triangles(const ds_scene *s);

/* Colour that stands for a regime everywhere (scene badge, charts). */
ds_rgba ds_regime_color(ds_regime r);

#ifdef __cplusplus
}
#endif
#endif
