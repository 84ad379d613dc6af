/* Shared set-up for the simulation tests: Appendix B parameters, one run
 * with its events recorded. */
#ifndef DS_SIM_FIXTURE_H
#define DS_SIM_FIXTURE_H
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drillscope/ds_sim.h"

#define RPM_TO_RAD_S (2.0 * 3.14159265358979323846 / 60.0)
#define FT_PER_HR (0.3048 / 3600.0)

enum { FIXTURE_MAX_EVENTS = 4096 };

typedef struct fixture {
    ds_physical_params phys;
    ds_run_settings run;
    ds_event events[FIXTURE_MAX_EVENTS];
    int n_events;
    ds_sim_stats stats;
    ds_sample last;
    int rc;
} fixture;

static inline void fixture_init(fixture *f, ds_model_kind model, double rpm) {
    memset(f, 0, sizeof *f);
    ds_params_defaults(&f->phys);
    ds_run_defaults(&f->run);
    f->run.model = model;
    f->phys.drive.rotary_speed = rpm * RPM_TO_RAD_S;
}

static inline void fixture_on_event(const ds_event *e, void *user) {
    fixture *f = user;
    if (f->n_events < FIXTURE_MAX_EVENTS) f->events[f->n_events++] = *e;
}

/* A stretch without switches at 50 rev/min: the run starts displaced only
 * (these amounts), so the history before t = 0 is the nominal motion shifted
 * by the same amounts and nothing jumps at t = 0 (a velocity jump would be a
 * kink in the delayed input and cost an order of convergence). */
#define SMOOTH_DEPTH 2e-3       /* m */
#define SMOOTH_ANGLE 0.01       /* rad */
#define SMOOTH_CONTRACTION 2e-5 /* m, tool model */

static inline void fixture_init_smooth(fixture *f, ds_model_kind model, double step,
                                       double duration) {
    fixture_init(f, model, 50.0);
    f->run.duration = duration;
    f->run.average_from = 0.0;
    f->run.step = step;
    f->run.initial.bit_depth = SMOOTH_DEPTH;
    f->run.initial.bit_angle = SMOOTH_ANGLE;
    f->run.initial.tool_contraction = SMOOTH_CONTRACTION;
}

/* A mixed error of the bit's state, each part scaled to its natural size. */
static inline double fixture_state_error(const ds_sample *a, const ds_sample *ref) {
    return fabs(a->bit_velocity - ref->bit_velocity) / 1e-3 +
           fabs(a->bit_depth - ref->bit_depth) / 1e-4 + fabs(a->bit_speed - ref->bit_speed) / 1.0 +
           fabs(a->tool_contraction - ref->tool_contraction) / 1e-4;
}

/* Runs to the duration; returns ds_sim_run's code (or the create error). */
static inline int fixture_run(fixture *f) {
    ds_params_resolve(&f->phys);
    ds_sim_options opt = {0};
    opt.on_event = fixture_on_event;
    opt.event_user = f;
    ds_sim *sim = NULL;
    ds_error err;
    f->n_events = 0;
    f->rc = ds_sim_create(&f->phys, &f->run, &opt, &sim, &err);
    if (f->rc != DS_OK) {
        fprintf(stderr, "create: %s\n", err.message);
        return f->rc;
    }
    f->rc = ds_sim_run(sim, &err);
    if (f->rc < 0) fprintf(stderr, "run: %s\n", err.message);
    ds_sim_get_stats(sim, &f->stats);
    ds_sim_current(sim, &f->last);
    ds_sim_free(sim);
    return f->rc;
}

#endif
