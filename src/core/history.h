/* history: the bit's past motion, kept as samples with velocities so that
 * cubic Hermite interpolation between them is as accurate as the
 * integrator, and searched by bit angle to solve the delay equation
 * theta(tau) - theta(tau - tau_n) = 2 pi / n.
 *
 * Before the first sample the motion is the nominal one (shifted by the
 * initial perturbation), known in closed form.  Only the samples the delay
 * can still reach (plus a requested angle for drawing the bottomhole
 * profile) are kept, in a ring buffer, so memory does not grow with the run
 * (only with the longest torsional stick, during which the delay grows).
 *
 * Every lookup of the delay (one per integrator step) needs the cubics of
 * one interval; they are built once, when the interval's right-hand sample
 * is pushed, instead of at each lookup. */
#ifndef DS_CORE_HISTORY_H
#define DS_CORE_HISTORY_H

#include <stddef.h>

/* dimensionless perturbation coordinates of the bit at time t */
typedef struct ds_hist_sample {
    double t;
    double ub, dub;    /* u_b, u_b' */
    double phi, dphi;  /* phi_b, phi_b' */
} ds_hist_sample;

/* A kept sample and the interval from it to the next sample, as cubics in
 * u = (t - s.t) / dt over [0, 1] (filled when the next sample arrives). */
typedef struct ds_hist_node {
    ds_hist_sample s;
    double theta;      /* total bit angle omega0 t + phi_b at the sample */
    double dt;         /* interval length; 0 at an event (left/right limits) */
    double th[3];      /* theta(u) - theta = th[0] u + th[1] u^2 + th[2] u^3 */
    double z[4];       /* z(u) = z[0] + z[1] u + z[2] u^2 + z[3] u^3 */
    /* first guess of u at an angle: the cubic Hermite interpolant of the
     * inverse, u ~ s (g[0] + s (g[1] + s g[2])), s = (theta - theta_a) inv_dtheta */
    double inv_dtheta;
    double guess[3];
} ds_hist_node;

typedef struct ds_history {
    ds_hist_node *buf;   /* ring buffer, owned */
    size_t cap, head, count;
    size_t cursor;       /* interval (from head) of the last delay lookup */
    double omega0, v_over_w;
    double keep_angle;   /* angle kept behind the newest sample */
    ds_hist_sample before; /* constant perturbation of the motion before t = 0 */
    int nominal_kept;    /* 1 while the first sample (t = 0-) is still kept */
} ds_history;

/* The delayed point found by ds_history_delay. */
typedef struct ds_delayed {
    double t;          /* tau - tau_n */
    double z;          /* z = u_b - (v0/omega0) phi_b at that time */
    double dz_dtheta;  /* dz/dtheta there (for the input's time derivative) */
} ds_delayed;

int ds_history_init(ds_history *h, double omega0, double v0, double keep_angle,
                    const ds_hist_sample *start);
void ds_history_free(ds_history *h);

/* Appends a sample (time not before the newest).  With replace_last, the
 * newest sample is overwritten instead: used while the bit is held still, when
 * the motion is linear and its end points describe it exactly.  Returns 0 or
 * -1 when memory runs out. */
int ds_history_push(ds_history *h, const ds_hist_sample *s, int replace_last);

/* Solves theta(t_d) = theta_target with the moving cursor.  Returns 0, or -1
 * if the target lies beyond the newest sample (the delay is shorter than the
 * step) or before what is kept. */
int ds_history_delay(ds_history *h, double theta_target, ds_delayed *out);

/* The bit's axial perturbation u_b and time at a given angle, without moving
 * the cursor (for drawing).  Returns 0, or -1 outside the kept range. */
int ds_history_at_angle(const ds_history *h, double theta, double *t, double *ub);

/* Oldest angle that can be looked up. */
double ds_history_oldest_theta(const ds_history *h);

#endif
