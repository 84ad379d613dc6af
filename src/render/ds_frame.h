/* ds_frame: one composite animation frame.
 *
 * Layout (any size; presets 1280x720 and 1920x1080): a title bar (scenario,
 * model, rev/min, ROP, simulated time); the 3-D BHA on the left (ds_scene);
 * on the right the unrolled blade profile (ds_profile_view), strip charts
 * over a trailing window with a cursor at the current time (bit axial
 * velocity; WOB split into W_c and W_f; TOB; tool contraction, or bit speed
 * for the benchmark), shaded by regime, and the E-S diagram with the
 * current state point and its trail (ds_esdiagram).
 *
 * The 3-D view is drawn by GL (in setup.gl), everything else on the CPU
 * into an image the frame keeps.  What a frame shows depends only on the
 * state, the profile and the samples it is given: the same input draws the
 * same pixels.  Needs a current GL context for create, draw and free. */
#ifndef DS_FRAME_H
#define DS_FRAME_H

#include <stddef.h>

#include "drillscope/ds_error.h"
#include "ds_gl.h"
#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_frame_setup {
    ds_gl *gl;         /* single-sampled, width x height: the 3-D view is drawn there */
    int width, height; /* [px] */
    const char *name;  /* shown in the title bar (the scenario's name); copied */
    ds_model_kind model;
    const ds_physical_params *phys; /* resolved; copied */
    const ds_groups *groups;        /* of the run's simulation; copied */
    double axial_exaggeration;      /* bit axial motion and rock relief */
    double tool_exaggeration;       /* tool contraction */
    double window;                  /* strip charts' trailing window [s] */
    double trail;                   /* E-S trail [s] (at most window) */
    int captions;                   /* 1: captions explain the current regime, in a band across
                                       the bottom that covers nothing */
    double text_scale;              /* every text this many times its designed size (0.5 to 3) */
} ds_frame_setup;

typedef struct ds_frame_input {
    const ds_sample *now;     /* the state shown */
    const ds_sample *history; /* samples, time order, covering [t - window, t] */
    size_t n_history;
    const double *sector; /* ds_sim_profile over 2 pi/n */
    int n_sector;
    const double *revolution; /* ds_sim_profile over 2 pi */
    int n_revolution;
} ds_frame_input;

typedef struct ds_frame ds_frame;

/* *out owned by the caller (ds_frame_free).  DS_ERR_RANGE, DS_ERR_GL,
 * DS_ERR_NOMEM. */
int ds_frame_create(const ds_frame_setup *setup, ds_frame **out, ds_error *err);
void ds_frame_free(ds_frame *f);

/* Where the parts of a frame go [px, origin top-left]: none overlaps
 * another; caption has height 0 without captions. */
typedef struct ds_frame_rect {
    float x, y, w, h;
} ds_frame_rect;
typedef struct ds_frame_layout {
    ds_frame_rect title, view, profile, strips, es, caption;
} ds_frame_layout;
void ds_frame_get_layout(const ds_frame *f, ds_frame_layout *out);

/* Draws the whole frame (width x height). */
int ds_frame_draw(ds_frame *f, const ds_frame_input *in, ds_error *err);

/* The last frame drawn, as RGB8 rows top-down (width * height * 3 bytes). */
void ds_frame_read_rgb(ds_frame *f, unsigned char *rgb);

/* Where a frame's time goes, for benchmarks.  With a profile set, every
 * stage of ds_frame_draw ends by drawing what it queued on the canvas, and
 * adds its wall seconds and the process's CPU seconds (all threads). */
typedef enum ds_frame_stage {
    DS_FRAME_STAGE_SCENE = 0, /* the 3-D view: drawn, resolved, annotated */
    DS_FRAME_STAGE_TEXT,      /* title bar and captions */
    DS_FRAME_STAGE_PROFILE,   /* the unrolled blade profile */
    DS_FRAME_STAGE_STRIPS,    /* the four strip charts */
    DS_FRAME_STAGE_ES,        /* the E-S diagram */
    DS_FRAME_STAGES
} ds_frame_stage;

typedef struct ds_frame_profile {
    double wall[DS_FRAME_STAGES], cpu[DS_FRAME_STAGES]; /* [s], summed over frames */
    int frames;
} ds_frame_profile;

/* Profiles the following draws into *p (not reset here; NULL: off).  *p
 * stays the caller's and must outlive its use. */
void ds_frame_set_profile(ds_frame *f, ds_frame_profile *p);
/* The stage's name ("scene", "text", "profile view", "strips", "E-S"). */
const char *ds_frame_stage_name(ds_frame_stage s);

#ifdef __cplusplus
}
#endif
#endif
