/* ds_sim: one simulation of the benchmark or antistall-tool drillstring model
 * (docs/model.md sections 4-5): a delay-differential inclusion with a
 * state-dependent delay, set-valued wearflat contact and four regimes.
 *
 * Life cycle (after SUNDIALS' CVodeCreate/CVodeFree): ds_sim_create with
 * resolved parameters and settings, optionally ds_sim_advance in pieces (for
 * animations) or ds_sim_run to the end, read ds_sim_stats, ds_sim_free.  A
 * handle owns all its memory; distinct handles share nothing, so sweeps run
 * one simulation per thread. */
#ifndef DS_SIM_H
#define DS_SIM_H

#include <stddef.h>

#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_regime {
    DS_REGIME_DRILLING = 0,       /* bit moves down and rotates; W_f = W_f,max */
    DS_REGIME_AXIAL_STICK = 1,    /* bit axially at rest, W_f from equilibrium */
    DS_REGIME_LIFT_OFF = 2,       /* bit moves up; no wearflat contact */
    DS_REGIME_TORSIONAL_STICK = 3 /* bit neither rotates nor moves axially */
} ds_regime;
enum { DS_REGIME_COUNT = 4 };

const char *ds_regime_name(ds_regime r);

/* State at one instant, in physical units (SI; depth positive downwards). */
typedef struct ds_sample {
    double t;                /* time [s] */
    double bit_velocity;     /* dU_b/dt [m/s] */
    double bit_speed;        /* dPhi_b/dt [rad/s] */
    double wob, wc, wf;      /* W = W_c + W_f + W_hold [N] */
    double w_hold;           /* torsional stick only: the axial reaction of the held bit
                                beyond W_c + W_f,max (W_f never exceeds W_f,max) [N] */
    double tob, tc, tf;      /* T = T_c + T_f [N m] */
    double doc;              /* depth of cut per blade d_n [m] */
    double delay;            /* t_n [s] */
    double tool_contraction; /* (U - U_b) - (U_0 - U_b0) [m]; 0 for the benchmark */
    double bit_depth;        /* U_b - U_b0(t), perturbation of the bit depth [m] */
    double bit_angle;        /* Phi_b, total bit angle [rad] */
    double bha_angle;        /* Phi, angle of the BHA above the tool [rad] (= Phi_b without tool) */
    double bha_depth;        /* U - U_0(t) [m] (= bit_depth without tool) */
    ds_regime regime;
} ds_sample;

/* A regime switch, located inside the step. */
typedef struct ds_event {
    double t; /* [s] */
    ds_regime from, to;
    int impulsive;        /* 1: entering torsional stick needed an axial velocity jump */
    double velocity_jump; /* bit axial velocity change at an impulsive entry [m/s] */
} ds_event;

typedef void (*ds_sample_fn)(const ds_sample *s, void *user);
typedef void (*ds_event_fn)(const ds_event *e, void *user);

typedef struct ds_sim_options {
    ds_sample_fn on_sample; /* called at t = 0, 1/rate, 2/rate, ... (may be NULL) */
    void *sample_user;
    ds_event_fn on_event; /* called at every regime switch (may be NULL) */
    void *event_user;
    double history_angle;       /* bit rotation the history keeps [rad]; at least 2 pi/n
                                   is always kept; 2 pi for a full-revolution profile */
    const volatile int *cancel; /* if not NULL and nonzero, the run stops (DS_STOP_INTERRUPTED) */
} ds_sim_options;

/* The averages of ds_sim_stats that carry a confidence interval, in the
 * order of ds_sim_stats.ci95 and of the bits of ds_sim_stats.unsettled. */
typedef enum ds_average {
    DS_AVG_WOB,
    DS_AVG_WC,
    DS_AVG_WF,
    DS_AVG_W_HOLD, /* [N] */
    DS_AVG_TOB,
    DS_AVG_TC,
    DS_AVG_TF,  /* [N m] */
    DS_AVG_DOC, /* [m] */
    DS_AVG_MSE,
    DS_AVG_DRILLING_STRENGTH,
    DS_AVG_EFFICIENCY, /* kinematic d */
    DS_AVG_MSE_TA,
    DS_AVG_DRILLING_STRENGTH_TA,
    DS_AVG_EFFICIENCY_TA, /* time-averaged d */
    DS_AVG_AXIAL_STICK,
    DS_AVG_TORSIONAL_STICK, /* fractions of the window */
    DS_AVG_COUNT
} ds_average;

/* Averages over the window [average_from, end of run], and run counters. */
typedef struct ds_sim_stats {
    int status;                        /* DS_OK, or the DS_STOP_* code that ended the run */
    char message[512];                 /* why it stopped, with time and state, if status != 0 */
    double t_end;                      /* time reached [s] */
    double window;                     /* length of the averaging window covered [s] */
    long long steps;                   /* integrator steps taken */
    long long events;                  /* regime switches */
    long long impulsive_entries;       /* torsional stick entries with an axial velocity jump */
    long long history_bytes;           /* memory of the delay's history buffer, at its largest */
    double wob_mean, wc_mean, wf_mean; /* [N]; wob_mean includes w_hold_mean */
    double w_hold_mean;                /* [N] */
    double tob_mean, tc_mean, tf_mean; /* [N m] */
    double doc_mean;                   /* [m] */
    double bit_velocity_min, bit_velocity_max; /* over the window [m/s] */
    double bit_speed_min, bit_speed_max;       /* over the window [rad/s] */
    double contraction_min, contraction_max;   /* over the window [m] */
    double regime_fraction[DS_REGIME_COUNT];   /* share of the window in each regime */
    double axial_stick_fraction;               /* bit axially at rest: axial or torsional stick */
    double torsional_stick_fraction;
    /* E-S diagram (Detournay & Defourny 1992) with the kinematic depth of
     * cut per revolution d = 2 pi V_0 / Omega_0: E is the energy spent per
     * volume of rock removed (docs/model.md section 6) */
    double mse;               /* E = 2 <T> / (a^2 d) [Pa] */
    double drilling_strength; /* S = <W> / (a d) [Pa] */
    double efficiency;        /* eps / E */
    /* the same with the time-averaged depth of cut d = n <d_n>, which
     * exceeds the kinematic one by the share of time in torsional stick */
    double mse_time_averaged_doc, drilling_strength_time_averaged_doc;
    double efficiency_time_averaged_doc;
    /* 95 % confidence half-widths of the averages (ds_average order, their
     * units), from batch means over the window; NaN with too few batches */
    double ci95[DS_AVG_COUNT];
    int ci_batches;         /* batches behind the WOB's interval, after merging */
    double ci_batch_length; /* their length [s] */
    unsigned unsettled;     /* bit k: average k differs between the window's two
                               halves by more than their intervals allow */
    int settled;            /* no average is unsettled */
    int stopped_early;      /* 1: the run's early stop ended it at t_end, before its
                               duration (ds_run_settings.early_stop_tolerance) */
} ds_sim_stats;

/* Average k of st, in its SI unit (the field ds_average names). */
double ds_sim_average(const ds_sim_stats *st, ds_average k);

typedef struct ds_sim ds_sim;

/* Creates a simulation at t = 0.  p must be resolved (ds_params_resolve) and
 * checked; opt may be NULL.  DS_ERR_RANGE if the step cannot resolve the
 * delay, DS_ERR_NOMEM, DS_ERR_NUMERIC if a regime's equations are singular. */
int ds_sim_create(const ds_physical_params *p, const ds_run_settings *r, const ds_sim_options *opt,
                  ds_sim **out, ds_error *err);
void ds_sim_free(ds_sim *sim);

/* Integrates until the time is exactly t_end (clamped to the run's
 * duration); the last step is shortened to land on it.  Advancing in pieces
 * changes the step grid, so results differ from one ds_sim_run by the
 * integration error only.
 * Returns DS_OK, a DS_STOP_* code (the run is over; stats say why) or an
 * error < 0. */
int ds_sim_advance(ds_sim *sim, double t_end, ds_error *err);
/* ds_sim_advance to the run's duration. */
int ds_sim_run(ds_sim *sim, ds_error *err);

double ds_sim_time(const ds_sim *sim);
/* The state at the current time (the end of the last step). */
void ds_sim_current(const ds_sim *sim, ds_sample *out);
/* The current state as a perturbation of the nominal solution, what
 * ds_run_settings.initial takes: another run, of the same model with other
 * parameters, can start where this one is (a map's warm start).  The
 * history before that start is then the nominal motion, as for any
 * initial perturbation. */
void ds_sim_perturbation(const ds_sim *sim, ds_initial_state *out);
/* Statistics so far (averages over the part of the window already run). */
void ds_sim_get_stats(const ds_sim *sim, ds_sim_stats *out);
const ds_groups *ds_sim_groups(const ds_sim *sim);

/* Bottomhole profile swept by one blade: for n_points bit angles spread over
 * [theta_now - span, theta_now] (span no more than the history angle), the
 * bit depth when the bit passed that angle, relative to the bit depth now:
 * depth[k] = U_b(at angle theta_now - span + k span/(n_points-1)) - U_b(now)
 * [m], usually <= 0 (the blade is below the rock it cut earlier).  With n
 * blades the rock surface is n copies of the last 2 pi/n of this profile.
 * Returns the number of points written (fewer if the history is shorter). */
int ds_sim_profile(const ds_sim *sim, double span, int n_points, double *depth);

#ifdef __cplusplus
}
#endif
#endif
