/* history: the bit's past motion, kept as samples with velocities so that
 * cubic Hermite interpolation between them is as accurate as the
 * integrator, and searched by bit angle to solve the delay equation
 * theta(tau) - theta(tau - tau_n) = 2 pi / n.
 *
 * Before the first sample the motion is the nominal one (shifted by the
 * initial perturbation), known in closed form.  The samples are kept in one
 * buffer, and those the delay can no longer reach (beyond a requested angle
 * for drawing the bottomhole profile) are dropped whenever it fills, so
 * memory does not grow with the run (only with the longest torsional stick,
 * during which the delay grows).
 *
 * Every lookup of the delay (one per integrator step) needs the cubics of
 * one interval; they are built once, when the interval's right-hand sample
 * is pushed, instead of at each lookup. */
#ifndef DS_CORE_HISTORY_H
#define DS_CORE_HISTORY_H

#include <math.h>
#include <stddef.h>

/* dimensionless perturbation coordinates of the bit at time t */
typedef struct ds_hist_sample {
    double t;
    double ub, dub;   /* u_b, u_b' */
    double phi, dphi; /* phi_b, phi_b' */
} ds_hist_sample;

/* Index of theta and z in the pairs below: the two are interpolated with the
 * same formulas, so they are stored side by side and built as one vector. */
enum { DS_TH = 0, DS_Z = 1 };

/* A kept sample and the interval from it to the next sample, as cubics in
 * u = (t - t_sample) / dt over [0, 1] (filled when the next sample arrives). */
typedef struct ds_hist_node {
    double t, dt;   /* the sample's time; interval length, 0 at an event */
    double ub, dub; /* u_b and u_b' */
    double p[2];    /* total bit angle theta = omega0 t + phi_b, and
                     * z = u_b - (v0/omega0) phi_b */
    double dp[2];   /* theta', z' */
    /* theta(u) - theta = c1 u + c2 u^2 + c3 u^3, z likewise */
    double c1[2], c2[2], c3[2];
    /* first guess of u at an angle: the cubic Hermite interpolant of the
     * inverse, u ~ s (g[0] + s (g[1] + s g[2])), s = (theta - theta_a) inv_dtheta */
    double inv_dtheta;
    double guess[3];
} ds_hist_node;

/* The kept samples are buf[first, end); new ones are appended and, when
 * they reach the end of the buffer (every few hundred steps), those out of
 * reach are dropped and the rest moved back to the start, so indexing is a
 * plain offset.  buf[end] is a sentinel: only its angle is set, to
 * +infinity. */
typedef struct ds_history {
    ds_hist_node *buf; /* owned, cap nodes */
    size_t cap, first, end;
    size_t cursor; /* absolute index of the last delay lookup's interval */
    double omega0, v_over_w;
    double keep_angle;     /* angle kept behind the newest sample */
    ds_hist_sample before; /* constant perturbation of the motion before t = 0 */
    int nominal_kept;      /* 1 while the first sample (t = 0-) is still kept */
} ds_history;

/* The delayed point found by ds_history_delay. */
typedef struct ds_delayed {
    double t;         /* tau - tau_n */
    double z;         /* z = u_b - (v0/omega0) phi_b at that time */
    double dz_dtheta; /* dz/dtheta there (for the input's time derivative) */
} ds_delayed;

int ds_history_init(ds_history *h, double omega0, double v0, double keep_angle,
                    const ds_hist_sample *start);
void ds_history_free(ds_history *h);

/* Appends a sample (time not before the newest).  With replace_last, the
 * newest sample is overwritten instead: used while the bit is held still, when
 * the motion is linear and its end points describe it exactly.  Returns 0 or
 * -1 when memory runs out.  (Inline below: one call per step.) */
static inline int ds_history_push(ds_history *h, const ds_hist_sample *s, int replace_last);

/* Solves theta(t_d) = theta_target with the moving cursor.  Returns 0, or -1
 * if the target lies beyond the newest sample (the delay is shorter than the
 * step) or before what is kept.  (Inline below: one call per step.) */
static inline int ds_history_delay(ds_history *h, double theta_target, ds_delayed *out);

/* The bit's axial perturbation u_b and time at a given angle, without moving
 * the cursor (for drawing).  Returns 0, or -1 outside the kept range. */
int ds_history_at_angle(const ds_history *h, double theta, double *t, double *ub);

/* Oldest angle that can be looked up. */
double ds_history_oldest_theta(const ds_history *h);

/* Number of kept samples. */
static inline size_t ds_history_count(const ds_history *h) { return h->end - h->first; }

/* ---- the push ----------------------------------------------------------- */

/* Fills the interval cubics of node a, whose next sample is b. */
static inline void ds_history_build_interval(ds_hist_node *a, const ds_hist_node *b) {
    const double dt = b->t - a->t;
    if (!(dt > 0.0)) {
        a->dt = 0.0; /* left/right limits at an event: never interpolated */
        return;
    }
    a->dt = dt;
    /* Hermite cubics from the end values and rates, theta and z alike */
    double m0[2], m1[2], d[2];
    for (int k = 0; k < 2; k++) {
        m0[k] = dt * a->dp[k];
        m1[k] = dt * b->dp[k];
        d[k] = b->p[k] - a->p[k];
        a->c1[k] = m0[k];
        a->c2[k] = 3.0 * d[k] - 2.0 * m0[k] - m1[k];
        a->c3[k] = -2.0 * d[k] + m0[k] + m1[k];
    }
    /* the inverse u(s), s = (theta - theta_a) / dtheta in [0, 1], as a
     * Hermite cubic with end slopes dtheta / theta_u clamped to [0, 3] (the
     * Fritsch-Carlson bound: monotone, so the guess stays in [0, 1]); it
     * is O(dt^4) off the root, so one Newton step usually ends the solve */
    const double dtheta = d[DS_TH];
    if (!(dtheta > 0.0)) {
        /* bit held still: only the end points are ever looked up */
        a->inv_dtheta = 0.0;
        a->guess[0] = a->guess[1] = a->guess[2] = 0.0;
        return;
    }
    const double p0 = 3.0 * m0[DS_TH] > dtheta ? dtheta / m0[DS_TH] : 3.0;
    const double p1 = 3.0 * m1[DS_TH] > dtheta ? dtheta / m1[DS_TH] : 3.0;
    a->inv_dtheta = 1.0 / dtheta;
    a->guess[0] = p0;
    a->guess[1] = 3.0 - 2.0 * p0 - p1;
    a->guess[2] = p0 + p1 - 2.0;
}

/* The interval fields are filled when the next sample arrives. */
static inline void ds_history_set_node(const ds_history *h, ds_hist_node *n,
                                       const ds_hist_sample *s) {
    const double vw = h->v_over_w;
    n->t = s->t;
    n->dt = 0.0;
    n->ub = s->ub;
    n->dub = s->dub;
    n->p[DS_TH] = h->omega0 * s->t + s->phi;
    n->p[DS_Z] = s->ub - vw * s->phi;
    n->dp[DS_TH] = h->omega0 + s->dphi;
    n->dp[DS_Z] = s->dub - vw * s->dphi;
}

/* Drops the samples no lookup can reach any more, moves the rest to the
 * start of the buffer, doubling it first when they fill more than half (out
 * of line: once per few hundred pushes, which is also why old samples are
 * dropped here and not at every push).  Returns 0 or -1. */
int ds_history_make_room(ds_history *h);

/* always inline: the step's only call, and without it GCC keeps one
 * out-of-line copy for all instances of the step */
static inline __attribute__((always_inline)) int
ds_history_push(ds_history *h, const ds_hist_sample *s, int replace_last) {
    if (replace_last && ds_history_count(h) >= 2) {
        ds_hist_node *last = &h->buf[h->end - 1];
        ds_history_set_node(h, last, s);
        ds_history_build_interval(last - 1, last);
        return 0;
    }
    if (h->end + 1 == h->cap && ds_history_make_room(h) != 0) return -1;
    ds_hist_node *n = &h->buf[h->end];
    ds_history_set_node(h, n, s);
    ds_history_build_interval(n - 1, n);
    h->end++;
    n[1].p[DS_TH] = HUGE_VAL; /* the sentinel */
    return 0;
}

/* ---- the delay lookup ------------------------------------------------------
 * The common case is inline: the target lies strictly inside an interval a
 * few steps from the cursor's (the delayed point moves about one interval
 * per step; faster while the bit turns faster than it did one blade back,
 * and back by one after an event's lookup) and the first Newton step from
 * the guess ends the solve.  Anything else goes through the general search,
 * with the same result. */

/* One Newton step on theta(u) - target = f0 + u (c1 + u (c2 + u c3)),
 * kept inside the bracket [lo, hi]; returns 1 when u has converged. */
static inline int ds_history_newton(const ds_hist_node *a, double f0, double ftol, double *u,
                                    double *lo, double *hi) {
    const double c1 = a->c1[DS_TH], c2 = a->c2[DS_TH], c3 = a->c3[DS_TH], x = *u;
    const double fu = f0 + x * (c1 + x * (c2 + x * c3));
    if (fabs(fu) <= ftol) return 1;
    if (fu < 0.0)
        *lo = x;
    else
        *hi = x;
    const double df = c1 + x * (2.0 * c2 + x * 3.0 * c3);
    double next = (df > 0.0) ? x - fu / df : 0.5 * (*lo + *hi);
    if (!(next >= *lo && next <= *hi)) next = 0.5 * (*lo + *hi);
    *u = next;
    /* Newton converges quadratically: after a step below 1e-5 of the
     * interval the remaining error is ~1e-10 of it times the cubic's
     * curvature ratio, far below the Hermite interpolation error */
    return fabs(next - x) < 1e-5;
}

/* |f| below the rounding of theta itself cannot be improved */
static inline double ds_history_ftol(double target) { return 8.0 * 2.2e-16 * (fabs(target) + 1.0); }

/* The solve's first step, for theta_a < target < theta_b: the guess from
 * the inverse interpolant, then one Newton step whose derivative comes from
 * that interpolant too (du/dtheta at the guess: a product, no division).
 * That derivative is off by O(dt^3) relative, which leaves an error
 * |step (1 - theta_u rate)| after the step; the exact derivative, computed
 * beside the chain of dependent operations, bounds it, and the step is
 * accepted only when that is at rounding level (1e-14 of the interval: a
 * looser 1e-10 measurably moved the switches), else the exact iteration
 * goes on (a few per cent of the lookups).  Returns 1 when u has converged;
 * else u and [lo, hi] seed the exact Newton iteration.  The polynomials are in Estrin's form (fewer
 * dependent operations): the lookup is on the longest chain between steps. */
static inline int ds_history_first_step(const ds_hist_node *a, double target, double *u, double *lo,
                                        double *hi) {
    const double s = (target - a->p[DS_TH]) * a->inv_dtheta, s2 = s * s;
    const double g = a->guess[0] * s + s2 * (a->guess[1] + a->guess[2] * s);
    const double rate = ((a->guess[0] + 2.0 * a->guess[1] * s) + 3.0 * a->guess[2] * s2) *
                        a->inv_dtheta; /* du/dtheta of the inverse interpolant */
    const double c1 = a->c1[DS_TH], c2 = a->c2[DS_TH], c3 = a->c3[DS_TH], g2 = g * g;
    const double f = ((a->p[DS_TH] - target) + c1 * g) + g2 * (c2 + c3 * g);
    const int below = f < 0.0;
    *lo = below ? g : 0.0;
    *hi = below ? 1.0 : g;
    const double step = f * rate, next = g - step;
    const double df = c1 + g * (2.0 * c2 + 3.0 * c3 * g);
    /* every test is evaluated and the caller takes one branch on the
     * outcome: separate branches here mispredicted often (their outcomes
     * follow the stick/slip cycle) */
    const int at_root = fabs(f) <= ds_history_ftol(target);
    const int stepped = (rate > 0.0) & (next >= *lo) & (next <= *hi);
    const int settled = (fabs(step) < 1e-5) & (fabs(step * (1.0 - df * rate)) < 1e-14);
    *u = (stepped & !at_root) ? next : g;
    return at_root | (stepped & settled);
}

/* The delayed point at u on the interval of node a. */
static inline void ds_history_eval(const ds_history *h, const ds_hist_node *a, double u,
                                   ds_delayed *out) {
    const double u2 = u * u;
    out->t = a->t + u * a->dt;
    out->z = (a->p[DS_Z] + a->c1[DS_Z] * u) + u2 * (a->c2[DS_Z] + a->c3[DS_Z] * u);
    /* dz/dtheta = (dz/du) / (dtheta/du); where the bit is at rest both
     * vanish together, y'/theta' -> 0 and dz/dtheta -> -v0/omega0 */
    double d[2];
    for (int k = 0; k < 2; k++) d[k] = (a->c1[k] + 2.0 * a->c2[k] * u) + 3.0 * a->c3[k] * u2;
    out->dz_dtheta = d[DS_TH] > 1e-12 * h->omega0 * a->dt ? d[DS_Z] / d[DS_TH] : -h->v_over_w;
}

/* Out of line: the general search, and the Newton iteration continued. */
int ds_history_delay_search(ds_history *h, double theta_target, ds_delayed *out);
double ds_history_solve_from(const ds_hist_node *a, double target, double u, double lo, double hi);

static inline int ds_history_delay(ds_history *h, double theta_target, ds_delayed *out) {
    {
        /* the cursor's interval always exists (init pushes the start); the
         * sentinel after the newest sample stops the forward walk there, on
         * a node whose interval is not built yet (dt = 0: the search then
         * reports a target beyond the history) */
        const ds_hist_node *a = &h->buf[h->cursor];
        while (a[1].p[DS_TH] < theta_target) a++;
        while (a > h->buf + h->first && a->p[DS_TH] > theta_target) a--;
        if (a->p[DS_TH] < theta_target && theta_target < a[1].p[DS_TH] && a->dt > 0.0) {
            h->cursor = (size_t)(a - h->buf);
            double u, lo = 0.0, hi = 1.0;
            if (!ds_history_first_step(a, theta_target, &u, &lo, &hi))
                u = ds_history_solve_from(a, theta_target, u, lo, hi);
            ds_history_eval(h, a, u, out);
            return 0;
        }
    }
    return ds_history_delay_search(h, theta_target, out);
}

#endif
