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
 * What a frame shows depends only on the state, the profile and the
 * samples it is given: the same input draws the same pixels.  Needs a
 * current GL context for create, draw and free. */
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
    ds_gl *gl;                   /* the single-sampled image drawn into, width x height */
    int width, height;           /* [px] */
    const char *name;            /* shown in the title bar (the scenario's name); copied */
    ds_model_kind model;
    const ds_physical_params *phys; /* resolved; copied */
    const ds_groups *groups;     /* of the run's simulation; copied */
    double axial_exaggeration;   /* bit axial motion and rock relief */
    double tool_exaggeration;    /* tool contraction */
    double window;               /* strip charts' trailing window [s] */
    double trail;                /* E-S trail [s] (at most window) */
    int captions;                /* 1: a caption box explains the current regime */
} ds_frame_setup;

typedef struct ds_frame_input {
    const ds_sample *now;        /* the state shown */
    const ds_sample *history;    /* samples, time order, covering [t - window, t] */
    size_t n_history;
    const double *sector;        /* ds_sim_profile over 2 pi/n */
    int n_sector;
    const double *revolution;    /* ds_sim_profile over 2 pi */
    int n_revolution;
} ds_frame_input;

typedef struct ds_frame ds_frame;

/* *out owned by the caller (ds_frame_free).  DS_ERR_RANGE, DS_ERR_GL,
 * DS_ERR_NOMEM. */
int ds_frame_create(const ds_frame_setup *setup, ds_frame **out, ds_error *err);
void ds_frame_free(ds_frame *f);

/* Draws the whole frame into the bound framebuffer (width x height). */
int ds_frame_draw(ds_frame *f, const ds_frame_input *in, ds_error *err);


#ifdef __cplusplus
}
#endif
#endif
