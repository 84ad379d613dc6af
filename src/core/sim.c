/* ds_sim: the integrator.
 *
 * Method.  Between regime switches each model is a linear system with
 * constant coefficients driven by one scalar input, zhat(tau) = z(tau_d), the
 * helical coordinate of the bit one blade back (see core/model.h).  We
 * therefore use an exponential integrator: the linear part is propagated
 * exactly by precomputed matrices exp(A h) (one per regime), and only the
 * input is approximated, by the quadratic through zhat(tau_k), its slope and
 * zhat(tau_k + h) (predictor: the linear part; then zhat at the predicted
 * angle; corrector: the quadratic term).  Why this and not Runge-Kutta:
 *  - the stiff parts (bit/rock spring n psi, tool spring, helix coupling nu)
 *    cost no accuracy and impose no step limit, so the step is set by how
 *    smooth the delayed input is, i.e. by the delay, not by the stiffest mode;
 *  - a step is one 6x6 matrix-vector product and one history lookup,
 *    against four right-hand sides and four lookups for RK4.  The step is
 *    bound by its instruction count more than by its chain of dependent
 *    operations (predicted angle -> delay lookup -> corrector -> next
 *    step, written with short sums), so fewer instructions is what makes
 *    it faster (docs/performance.md has the costs);
 *  - it is third order (local error O(h^4) from the quadratic input), which
 *    the convergence test measures.
 * Switches (stick, slip, lift-off, landing, torsional stick and slip, bit
 * bounce, backward rotation) are roots of switching functions located inside
 * the step on the cubic Hermite dense output (Illinois method, on each
 * function's own cubic along that output; see event_form); the step then
 * restarts from the switch in the new regime, so trajectories converge as the
 * step shrinks: at third order too, since a switch keeps the velocities
 * continuous and the delayed input stays C^1 where it passes one
 * (test_reference checks it through axial stick/slip against an
 * independent solution).  A velocity jump (a
 * kick at t = 0, an impulsive torsional-stick entry) does leave a kink in
 * the delayed input one blade later, and the step across it is not split
 * (a split needs a propagator for its length, one more matrix exponential):
 * the input's quadratic is off in slope there, that step's error is
 * O(h^2) with a constant that depends on where the kink falls, and
 * convergence after it is irregular, about second order.
 * The history keeps what the delay can reach (core/history.h).
 */
#include "drillscope/ds_sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_batch_means.h"
#include "history.h"
#include "model.h"
#include "sim_isa.h"
#include "ds_constants.h"

/* the AVX2 step needs GCC's prefer-vector-width (see DEFINE_STEP) */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define DS_HAVE_AVX2_STEP 1
#define DS_AVX2_128 __attribute__((target("avx2,prefer-vector-width=128")))
#else
#define DS_HAVE_AVX2_STEP 0
#endif

const char *ds_regime_name(ds_regime r) {
    switch (r) {
    case DS_REGIME_DRILLING: return "drilling";
    case DS_REGIME_AXIAL_STICK: return "axial stick";
    case DS_REGIME_LIFT_OFF: return "lift-off";
    case DS_REGIME_TORSIONAL_STICK: return "torsional stick";
    }
    return "unknown";
}

/* Switching functions: an event fires when one crosses from > 0 to <= 0. */
typedef enum event_kind {
    EV_BIT_STOPS,      /* y' (drilling -> stick or lift-off) */
    EV_BIT_LANDS,      /* -y' (lift-off -> contact) */
    EV_ROTATION_STOPS, /* theta' (-> torsional stick) */
    EV_DOC,            /* depth of cut (-> bit bounce, outside the model) */
    EV_G_LOW,          /* g (axial stick -> drilling) */
    EV_G_HIGH,         /* 1 - g (-> lift-off) */
    EV_SLIP,           /* torque capacity - reaction (torsional stick -> slip) */
    EV_BACKWARD,       /* capacity + reaction (-> backward rotation, outside) */
    EV_NONE = -1
} event_kind;

enum { MAX_EVENTS = 4, MAX_SWITCHES_AT_ONE_TIME = 8 };
static const event_kind REGIME_EVENTS[DS_REGIME_COUNT][MAX_EVENTS] = {
    [DS_REGIME_DRILLING] = {EV_BIT_STOPS, EV_ROTATION_STOPS, EV_DOC, EV_NONE},
    [DS_REGIME_AXIAL_STICK] = {EV_G_LOW, EV_G_HIGH, EV_ROTATION_STOPS, EV_DOC},
    [DS_REGIME_LIFT_OFF] = {EV_BIT_LANDS, EV_ROTATION_STOPS, EV_DOC, EV_NONE},
    [DS_REGIME_TORSIONAL_STICK] = {EV_SLIP, EV_BACKWARD, EV_G_HIGH, EV_NONE},
};
/* switching functions are O(1)-O(10) in the dimensionless variables */
static const double EVENT_TOL = 1e-10;
static const double DOC_TOL = 1e-9;

/* Integrands of the averages, dimensionless. */
typedef struct observation {
    double delta;     /* DOC delta */
    double g;         /* wearflat variable (leaves [0,1] only in torsional stick) */
    double g_contact; /* g clamped to [0, 1]: what the wearflat carries */
    double torque;    /* T / C */
} observation;

/* Every switching function is affine in (X, zhat), except that the held
 * bit's capacity reads g clamped to [0, 1].  Along a step X is the cubic
 * Hermite dense output and zhat a quadratic, so each affine part is a cubic
 * in u = sigma / h, built once per located switch from its values and rates
 * at the step's ends; the root search then evaluates that cubic, not the
 * whole dense state. */
typedef struct event_form {
    ds_affine f; /* affine part */
    ds_affine
        df; /* rate of f.x . X along the regime's flow: (A^T f.x) . X + (f.x . b) zhat + f.x . c */
    double kc;       /* coefficient of clamp01(g); 0 when the function has no such term */
    ds_affine g, dg; /* g and its rate, when kc != 0 */
} event_form;

/* Integrals over the averaging window so far, from which every average
 * follows (dimensionless; times in tau). */
typedef struct window_sums {
    double time;    /* window covered */
    double delta;   /* DOC delta */
    double g;       /* raw wearflat variable */
    double held;    /* torsional stick: g clamped minus g, carried by the held bit */
    double torque;  /* T / C */
    double t_axial; /* bit axially at rest: axial or torsional stick */
    double t_torsional;
} window_sums;

struct ds_sim {
    ds_physical_params phys;
    ds_run_settings run;
    ds_sim_options opt;
    ds_model model;
    ds_propagator prop[DS_REGIME_COUNT];            /* at the regular step */
    event_form events[DS_REGIME_COUNT][MAX_EVENTS]; /* REGIME_EVENTS as forms */
    ds_history hist;
    /* the instance of the step loop (DEFINE_STEP) */
    int (*step)(ds_sim *, const ds_propagator *, double, unsigned *, ds_error *);

    double h;         /* regular step */
    double blade;     /* 2 pi / n, the angle between blades */
    double tau_end;   /* duration */
    double tau_avg;   /* start of the averaging window */
    double sample_dt; /* output sampling interval */
    long long next_sample;

    /* state at tau */
    double tau;
    double X[DS_MAX_X];
    double zhat;   /* z(tau_d) */
    double zslope; /* dz/dtheta at tau_d: zhat' = zslope theta'(tau) */
    double tau_d;
    ds_regime regime;
    unsigned armed;   /* bit j: REGIME_EVENTS[regime][j] has been above EVENT_TOL */
    int held_samples; /* history samples pushed during this torsional stick */
    int done;         /* the run ended (duration reached or stopped) */
    double target;    /* where the current ds_sim_advance ends [tau]; an early stop
                         moves it to the step that stops */

    /* integrals over the averaging window */
    /* trapezoid integrals of the state and of zhat per regime: every
     * averaged quantity is affine in (X, zhat) within a regime, so its mean
     * follows from these at the end (no per-step force evaluation) */
    double acc_time[DS_REGIME_COUNT];
    double acc_X[DS_REGIME_COUNT][DS_MAX_X];
    double acc_z[DS_REGIME_COUNT];
    /* torsional stick: the wearflat takes g clamped to [0, 1], the held bit
     * the rest, g_clamped - g >= 0; the clamp is not affine, so this excess
     * is integrated on its own (and so can never come out negative) */
    double acc_held;
    double vmin, vmax, wmin, wmax, cmin, cmax;
    /* batch means (ds_batch_means): the window's sums at the end of each of
     * its n_batches equal parts, taken at the end of the step that crosses
     * each boundary */
    int n_batches, batches_done;
    double batch_len, next_batch; /* [tau] */
    int check_every;              /* batches between the early stop's checks */
    window_sums batch_end[DS_BM_MAX_BATCHES];
    ds_sim_stats stats;
};

/* The helpers below take the model kind separately from the model: called
 * with a constant kind (the specialised step) they index the state with
 * constants and unroll their loops; elsewhere they get m->kind. */
static inline int bit_axial(ds_model_kind k) { return ds_model_nq(k) + ds_model_ia(k); }
static inline int bit_rot(ds_model_kind k) { return ds_model_nq(k) + ds_model_it(k); }

/* z = cz . q; cz has only the bit's entries, 1 and -v0/omega0 */
static inline double helical(const ds_model *m, ds_model_kind k, const double *X) {
    return X[ds_model_ia(k)] + m->cz[ds_model_it(k)] * X[ds_model_it(k)];
}

static double clamp01(double g) { return g < 0.0 ? 0.0 : (g > 1.0 ? 1.0 : g); }

static observation observe(const ds_model *m, const double *X, double zhat, ds_regime r) {
    const ds_groups *g = &m->g;
    const double n = (double)g->n;
    observation o;
    o.delta = g->delta0 + helical(m, m->kind, X) - zhat;
    o.g = ds_affine_eval(&m->regime[r].g, X, zhat, m->nx);
    if (r == DS_REGIME_TORSIONAL_STICK)
        o.torque = ds_affine_eval(&m->regime[r].torque, X, zhat, m->nx);
    else
        o.torque = n * o.delta + n * g->beta * g->lambda_n * (1.0 - o.g);
    if (!m->bit_rock) {
        o.g = 1.0; /* no contact at all */
        o.torque = 0.0;
    }
    o.g_contact = clamp01(o.g);
    return o;
}

/* Switching function ev of regime r at (X, zhat); each reads only what it
 * needs (g and the reaction exist only in the stuck regimes). */
static inline __attribute__((always_inline)) double event_value_k(const ds_model *m,
                                                                  ds_model_kind k, ds_regime r,
                                                                  event_kind ev, const double *X,
                                                                  double zhat) {
    const ds_groups *g = &m->g;
    const int nx = ds_model_nx(k);
    switch (ev) {
    case EV_BIT_STOPS: return g->v0 + X[bit_axial(k)];
    case EV_BIT_LANDS: return -(g->v0 + X[bit_axial(k)]);
    case EV_ROTATION_STOPS: return g->omega0 + X[bit_rot(k)];
    /* d_n = 0 is allowed (a bit resting on its own cut for a whole blade
     * passage); only a negative DOC, beyond rounding, is a bounce */
    case EV_DOC: return g->delta0 + helical(m, k, X) - zhat + DOC_TOL;
    case EV_G_LOW: return ds_affine_eval(&m->regime[r].g, X, zhat, nx);
    case EV_G_HIGH: return 1.0 - ds_affine_eval(&m->regime[r].g, X, zhat, nx);
    case EV_SLIP:
    case EV_BACKWARD: {
        /* the held bit resists up to the frozen cutting torque plus the
         * wearflat friction torque, in either direction */
        const double n = (double)g->n;
        const double delta = g->delta0 + helical(m, k, X) - zhat;
        const double gc = clamp01(ds_affine_eval(&m->regime[r].g, X, zhat, nx));
        const double reaction = ds_affine_eval(&m->regime[r].torque, X, zhat, nx);
        const double capacity = n * delta + n * g->beta * g->lambda_n * (1.0 - gc);
        return ev == EV_SLIP ? capacity - reaction : capacity + reaction;
    }
    case EV_NONE: break;
    }
    return 1.0;
}

static double event_value(const ds_model *m, ds_regime r, event_kind ev, const double *X,
                          double zhat) {
    return m->kind == DS_MODEL_TOOL ? event_value_k(m, DS_MODEL_TOOL, r, ev, X, zhat)
                                    : event_value_k(m, DS_MODEL_BENCHMARK, r, ev, X, zhat);
}

static inline __attribute__((always_inline)) void derivative_k(const ds_model *m, ds_model_kind k,
                                                               ds_regime r, const double *X,
                                                               double zhat, double *dX) {
    const ds_regime_system *sys = &m->regime[r];
    const int nx = ds_model_nx(k);
    for (int i = 0; i < nx; i++) {
        double v = sys->b[i] * zhat + sys->c[i];
        for (int j = 0; j < nx; j++) v += sys->A[i * nx + j] * X[j];
        dX[i] = v;
    }
}

static void derivative(const ds_model *m, ds_regime r, const double *X, double zhat, double *dX) {
    if (m->kind == DS_MODEL_TOOL)
        derivative_k(m, DS_MODEL_TOOL, r, X, zhat, dX);
    else
        derivative_k(m, DS_MODEL_BENCHMARK, r, X, zhat, dX);
}

/* ---- physical output ---------------------------------------------------- */

static void make_sample(const ds_sim *s, double tau, const double *X, double zhat, double tau_d,
                        ds_regime r, ds_sample *o) {
    const ds_model *m = &s->model;
    const ds_groups *g = &m->g;
    const ds_bit_params *b = &s->phys.bit;
    const double n = (double)b->blades, Ls = g->L_star, ts = g->t_star;
    observation ob = observe(m, X, zhat, r);
    o->t = tau * ts;
    o->doc = Ls * ob.delta;
    o->wc = n * b->radius * b->zeta * b->specific_energy * o->doc;
    o->wf = g->wf_max * (1.0 - ob.g_contact);
    o->w_hold = g->wf_max * (ob.g_contact - ob.g);
    o->wob = o->wc + o->wf + o->w_hold;
    o->tc = 0.5 * n * b->radius * b->radius * b->specific_energy * o->doc;
    o->tob = s->phys.string.torsional_stiffness * ob.torque;
    o->tf = o->tob - o->tc;
    o->delay = (tau - tau_d) * ts;
    o->bit_velocity = (g->v0 + X[bit_axial(m->kind)]) * Ls / ts;
    o->bit_speed = (g->omega0 + X[bit_rot(m->kind)]) / ts;
    o->bit_depth = X[m->ia] * Ls;
    o->bha_depth = X[0] * Ls;
    o->bit_angle = g->omega0 * tau + X[m->it];
    if (m->kind == DS_MODEL_TOOL) {
        o->tool_contraction = (X[0] - X[1]) * Ls;
        o->bha_angle = o->bit_angle + o->tool_contraction / g->alpha;
    } else {
        o->tool_contraction = 0.0;
        o->bha_angle = o->bit_angle;
    }
    o->regime = r;
}

static void describe_state(const ds_sim *s, double tau, const double *X, double zhat, ds_regime r,
                           char *buf, size_t len) {
    ds_sample o;
    make_sample(s, tau, X, zhat, s->tau_d, r, &o);
    snprintf(buf, len,
             "t = %.6f s (%s): bit velocity %.4g m/s, rotary speed %.4g rev/min, "
             "depth of cut %.4g mm, WOB %.4g kN, TOB %.4g kN m",
             o.t, ds_regime_name(r), o.bit_velocity, o.bit_speed * DS_RPM_PER_RAD_S, o.doc * 1e3,
             o.wob * 1e-3, o.tob * 1e-3);
}

/* ---- statistics ---------------------------------------------------------- */

static void end_batch(ds_sim *s, double tau);
static int early_stop_now(const ds_sim *s);

/* Adds the step [tau0, tau1] of regime r to the integrals (inline: every
 * step of the averaging window passes here). */
static inline __attribute__((always_inline)) void
accumulate_k(ds_sim *s, ds_model_kind k, ds_regime r, double tau0, const double *X0, double z0,
             double tau1, const double *X1, double z1) {
    if (tau1 <= s->tau_avg) return;
    const ds_model *m = &s->model;
    const int nx = ds_model_nx(k);
    /* trapezoid; a window starting inside the step starts from the value
     * interpolated there */
    double w0 = 0.0, dt = tau1 - tau0;
    if (tau0 < s->tau_avg) {
        w0 = (s->tau_avg - tau0) / (tau1 - tau0);
        dt = tau1 - s->tau_avg;
    }
    const double ha = 0.5 * dt * (1.0 - w0), hb = 0.5 * dt * (1.0 + w0);
    s->acc_time[r] += dt;
    for (int i = 0; i < nx; i++) s->acc_X[r][i] += ha * X0[i] + hb * X1[i];
    s->acc_z[r] += ha * z0 + hb * z1;
    if (r == DS_REGIME_TORSIONAL_STICK) {
        const ds_affine *ga = &m->regime[r].g;
        const double g0 = ds_affine_eval(ga, X0, z0, nx), g1 = ds_affine_eval(ga, X1, z1, nx);
        s->acc_held += ha * (clamp01(g0) - g0) + hb * (clamp01(g1) - g1);
    }
    double v = m->g.v0 + X1[bit_axial(k)], w = m->g.omega0 + X1[bit_rot(k)];
    double c = (k == DS_MODEL_TOOL) ? X1[0] - X1[1] : 0.0;
    if (v < s->vmin) s->vmin = v;
    if (v > s->vmax) s->vmax = v;
    if (w < s->wmin) s->wmin = w;
    if (w > s->wmax) s->wmax = w;
    if (c < s->cmin) s->cmin = c;
    if (c > s->cmax) s->cmax = c;
    if (tau1 >= s->next_batch) end_batch(s, tau1);
}

/* The window's sums so far, from the per-regime integrals. */
static window_sums sums_now(const ds_sim *s) {
    const ds_model *m = &s->model;
    const ds_groups *g = &m->g;
    const double n = (double)g->n;
    window_sums w = {0.0, 0.0, 0.0, s->acc_held, 0.0, 0.0, 0.0};
    for (int r = 0; r < DS_REGIME_COUNT; r++) {
        const double t = s->acc_time[r];
        if (t <= 0.0) continue;
        const ds_regime_system *sys = &m->regime[r];
        double q = 0.0, gi = sys->g.c * t + sys->g.z * s->acc_z[r];
        for (int i = 0; i < m->nq; i++) q += m->cz[i] * s->acc_X[r][i];
        for (int i = 0; i < m->nx; i++) gi += sys->g.x[i] * s->acc_X[r][i];
        const double delta = g->delta0 * t + q - s->acc_z[r];
        double torque;
        if (r == DS_REGIME_TORSIONAL_STICK) {
            torque = sys->torque.c * t + sys->torque.z * s->acc_z[r];
            for (int i = 0; i < m->nx; i++) torque += sys->torque.x[i] * s->acc_X[r][i];
        } else {
            torque = n * delta + n * g->beta * g->lambda_n * (t - gi);
        }
        if (!m->bit_rock) {
            gi = t;
            torque = 0.0;
        }
        w.delta += delta;
        w.g += gi;
        w.torque += torque;
        w.time += t;
    }
    w.t_axial = s->acc_time[DS_REGIME_AXIAL_STICK] + s->acc_time[DS_REGIME_TORSIONAL_STICK];
    w.t_torsional = s->acc_time[DS_REGIME_TORSIONAL_STICK];
    return w;
}

/* Time means of delta, g and T/C over the window so far. */
static observation mean_observation(const ds_sim *s, double *total_time) {
    const window_sums w = sums_now(s);
    observation mean = {w.delta, w.g, 0.0, w.torque};
    *total_time = w.time;
    if (w.time > 0.0) {
        mean.delta /= w.time;
        mean.g /= w.time;
        mean.torque /= w.time;
    }
    return mean;
}

/* Called from the step that crosses a batch boundary: keeps the sums
 * there and moves to the next boundary (a step longer than a batch leaves
 * the batches it spans empty, which the estimator skips). */
static __attribute__((noinline)) void end_batch(ds_sim *s, double tau) {
    const window_sums w = sums_now(s);
    const int before = s->batches_done;
    while (s->batches_done < s->n_batches && tau >= s->next_batch) {
        s->batch_end[s->batches_done++] = w;
        s->next_batch = s->tau_avg + s->batch_len * (double)(s->batches_done + 1);
    }
    if (s->batches_done >= s->n_batches) s->next_batch = HUGE_VAL;
    /* the early stop looks at every check_every-th boundary crossed */
    if (s->run.early_stop_tolerance > 0.0 &&
        s->batches_done / s->check_every > before / s->check_every &&
        s->batch_len * s->batches_done * s->model.g.t_star >= s->run.early_stop_min_window &&
        s->batches_done < s->n_batches && early_stop_now(s)) {
        s->stats.stopped_early = 1;
        s->next_batch = HUGE_VAL;
        s->target = tau; /* the step loops end with this step */
    }
}

/* ---- history interface ---------------------------------------------------- */

static inline void hist_sample(ds_model_kind k, double tau, const double *X, ds_hist_sample *o) {
    o->t = tau;
    o->ub = X[ds_model_ia(k)];
    o->dub = X[bit_axial(k)];
    o->phi = X[ds_model_it(k)];
    o->dphi = X[bit_rot(k)];
}

/* inline with a constant kind in the step (one push per step) */
static inline __attribute__((always_inline)) int push_history_k(ds_sim *s, ds_model_kind k,
                                                                double tau, const double *X) {
    ds_hist_sample hs;
    hist_sample(k, tau, X, &hs);
    /* while the bit is held its motion is linear in time, so the samples
     * between the first and the newest of one stick add nothing */
    int replace = (s->regime == DS_REGIME_TORSIONAL_STICK && s->held_samples >= 2);
    if (s->regime == DS_REGIME_TORSIONAL_STICK) s->held_samples++;
    return ds_history_push(&s->hist, &hs, replace);
}

static int push_history(ds_sim *s, double tau, const double *X) {
    return push_history_k(s, s->model.kind, tau, X);
}

/* Delayed input at the bit angle theta: zhat, dz/dtheta there, tau_d
 * (inline: once per step, and the predicted state stays in registers). */
static inline __attribute__((always_inline)) int
delayed_input_at(ds_sim *s, double theta_d, double *zhat, double *zslope, double *tau_d) {
    ds_delayed d;
    if (ds_history_delay(&s->hist, theta_d, &d) != 0) return -1;
    *zhat = d.z;
    *zslope = d.dz_dtheta;
    *tau_d = d.t;
    return 0;
}

static inline __attribute__((always_inline)) int
delayed_input(ds_sim *s, double theta, double *zhat, double *zslope, double *tau_d) {
    return delayed_input_at(s, theta - s->blade, zhat, zslope, tau_d);
}

static double bit_theta(const ds_sim *s, double tau, const double *X) {
    return s->model.g.omega0 * tau + X[s->model.it];
}

/* ---- dense output over one step ----------------------------------------- */

typedef struct dense {
    double h;
    const double *X0, *X1;
    double dX0[DS_MAX_X], dX1[DS_MAX_X];
    double z0, z1, z2; /* zhat(s) = z0 + z1 s + z2 s^2 */
    ds_model_kind kind;
} dense;

/* zhat over the step is z0 + dz0 s + (z2h2 / h^2) s^2 */
static void dense_init(dense *d, const ds_sim *s, double h, const double *X0, const double *X1,
                       double z0, double dz0, double z2h2, double zend) {
    d->h = h;
    d->X0 = X0;
    d->X1 = X1;
    d->kind = s->model.kind;
    d->z0 = z0;
    d->z1 = dz0;
    d->z2 = z2h2 / (h * h);
    derivative(&s->model, s->regime, X0, z0, d->dX0);
    derivative(&s->model, s->regime, X1, zend, d->dX1);
}

static inline __attribute__((always_inline)) void dense_eval_k(const dense *d, ds_model_kind k,
                                                               double sigma, double *X, double *z) {
    double u = sigma / d->h, u2 = u * u, u3 = u2 * u;
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    for (int i = 0; i < ds_model_nx(k); i++)
        X[i] = h00 * d->X0[i] + h10 * d->h * d->dX0[i] + h01 * d->X1[i] + h11 * d->h * d->dX1[i];
    *z = d->z0 + sigma * (d->z1 + sigma * d->z2);
}

static void dense_eval(const dense *d, double sigma, double *X, double *z) {
    if (d->kind == DS_MODEL_TOOL)
        dense_eval_k(d, DS_MODEL_TOOL, sigma, X, z);
    else
        dense_eval_k(d, DS_MODEL_BENCHMARK, sigma, X, z);
}

typedef struct event_cubic {
    double c[4];
} event_cubic;

/* the rate form of a along regime system sys */
static ds_affine rate_form(const ds_affine *a, const ds_regime_system *sys, int nx) {
    ds_affine r = {{0.0}, 0.0, 0.0};
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) r.x[j] += a->x[i] * sys->A[i * nx + j];
        r.z += a->x[i] * sys->b[i];
        r.c += a->x[i] * sys->c[i];
    }
    return r;
}

/* The form of event ev in regime r (the same functions as event_value_k). */
static event_form make_event_form(const ds_model *m, ds_regime r, event_kind ev) {
    const ds_groups *g = &m->g;
    const ds_regime_system *sys = &m->regime[r];
    const double n = (double)g->n, fric = n * g->beta * g->lambda_n;
    const int nx = m->nx;
    event_form e;
    memset(&e, 0, sizeof e);
    switch (ev) {
    case EV_BIT_STOPS:
        e.f.x[bit_axial(m->kind)] = 1.0;
        e.f.c = g->v0;
        break;
    case EV_BIT_LANDS:
        e.f.x[bit_axial(m->kind)] = -1.0;
        e.f.c = -g->v0;
        break;
    case EV_ROTATION_STOPS:
        e.f.x[bit_rot(m->kind)] = 1.0;
        e.f.c = g->omega0;
        break;
    case EV_DOC:
        e.f.x[m->ia] = 1.0;
        e.f.x[m->it] = m->cz[m->it];
        e.f.z = -1.0;
        e.f.c = g->delta0 + DOC_TOL;
        break;
    case EV_G_LOW: e.f = sys->g; break;
    case EV_G_HIGH:
        for (int i = 0; i < nx; i++) e.f.x[i] = -sys->g.x[i];
        e.f.z = -sys->g.z;
        e.f.c = 1.0 - sys->g.c;
        break;
    case EV_SLIP:
    case EV_BACKWARD: {
        /* n delta + fric (1 - clamp01(g)) -+ reaction */
        const double sign = ev == EV_SLIP ? -1.0 : 1.0;
        for (int i = 0; i < nx; i++) e.f.x[i] = sign * sys->torque.x[i];
        e.f.x[m->ia] += n;
        e.f.x[m->it] += n * m->cz[m->it];
        e.f.z = -n + sign * sys->torque.z;
        e.f.c = n * g->delta0 + fric + sign * sys->torque.c;
        e.kc = -fric;
        e.g = sys->g;
        e.dg = rate_form(&sys->g, sys, nx);
        break;
    }
    case EV_NONE: break;
    }
    e.df = rate_form(&e.f, sys, nx);
    return e;
}

/* The cubic in u of affine a (rate form da) over the step: Hermite in the
 * state part, plus a.z times zhat = z0 + dz0 h u + e u^2. */
static inline __attribute__((always_inline)) event_cubic
event_cubic_k(ds_model_kind k, const ds_affine *a, const ds_affine *da, double h, const double *X0,
              const double *X1, double z0, double dz0, double e, double zend) {
    const int nx = ds_model_nx(k);
    double F0 = 0.0, F1 = 0.0, r0 = da->c + da->z * z0, r1 = da->c + da->z * zend;
    for (int i = 0; i < nx; i++) {
        F0 += a->x[i] * X0[i];
        F1 += a->x[i] * X1[i];
        r0 += da->x[i] * X0[i];
        r1 += da->x[i] * X1[i];
    }
    const double m0 = h * r0, m1 = h * r1, dF = F1 - F0;
    event_cubic c = {{a->c + a->z * z0 + F0, m0 + a->z * dz0 * h,
                      3.0 * dF - 2.0 * m0 - m1 + a->z * e, -2.0 * dF + m0 + m1}};
    return c;
}

static inline double cubic_at(const event_cubic *c, double u) {
    return c->c[0] + u * (c->c[1] + u * (c->c[2] + u * c->c[3]));
}

/* Root of switching function j of the current regime on (0, h], Illinois
 * method on its cubic; returns the first point where the function is
 * <= -offset.  f0 and f1 are its values at the step's ends. */
static inline __attribute__((always_inline)) double
locate_k(ds_model_kind k, const event_form *ef, double h, const double *X0, const double *X1,
         double z0, double dz0, double e, double zend, double f0, double f1, double offset) {
    double flo = f0 + offset, fhi = f1 + offset;
    if (!(flo > 0.0)) return 0.0;
    const event_cubic P = event_cubic_k(k, &ef->f, &ef->df, h, X0, X1, z0, dz0, e, zend);
    event_cubic G = {{0.0, 0.0, 0.0, 0.0}};
    const int clamped = ef->kc != 0.0;
    if (clamped) G = event_cubic_k(k, &ef->g, &ef->dg, h, X0, X1, z0, dz0, e, zend);
    double lo = 0.0, hi = 1.0;
    int side = 0;
    for (int iter = 0; iter < 100 && hi - lo > 1e-14; iter++) {
        double c = hi - fhi * (hi - lo) / (fhi - flo);
        if (!(c > lo && c < hi)) c = 0.5 * (lo + hi);
        double fc = cubic_at(&P, c) + offset;
        if (clamped) fc += ef->kc * clamp01(cubic_at(&G, c));
        if (fc <= 0.0) {
            hi = c;
            fhi = fc;
            if (side == -1) flo *= 0.5; /* Illinois: halve the stale end */
            side = -1;
        } else {
            lo = c;
            flo = fc;
            if (side == 1) fhi *= 0.5;
            side = 1;
        }
    }
    return hi * h;
}

/* Emits the samples due in (tau0, upto] from the step's dense output. */
static void emit_samples(ds_sim *s, const dense *d, double tau0, double upto, double tau_d0,
                         double tau_d1) {
    if (!s->opt.on_sample) return;
    for (;;) {
        double ts = (double)s->next_sample * s->sample_dt;
        if (ts > upto * (1.0 + 1e-14) || ts > s->tau_end * (1.0 + 1e-14)) break;
        double sigma = fmin(fmax(ts - tau0, 0.0), d->h);
        double X[DS_MAX_X], z;
        dense_eval(d, sigma, X, &z);
        double w = sigma / d->h;
        ds_sample out;
        make_sample(s, ts, X, z, (1.0 - w) * tau_d0 + w * tau_d1, s->regime, &out);
        s->opt.on_sample(&out, s->opt.sample_user);
        s->next_sample++;
    }
}

/* ---- regime switches ------------------------------------------------------ */

static int stop_run(ds_sim *s, int status, const char *what) {
    char state[384];
    describe_state(s, s->tau, s->X, s->zhat, s->regime, state, sizeof state);
    s->stats.status = status;
    snprintf(s->stats.message, sizeof s->stats.message, "%s at %s", what, state);
    s->done = 1;
    return status;
}

static double g_if_stuck(const ds_sim *s) {
    return ds_affine_eval(&s->model.regime[DS_REGIME_AXIAL_STICK].g, s->X, s->zhat, s->model.nx);
}

/* Picks the regime that follows event ev at the current state; adjusts the
 * constrained velocities.  Returns DS_OK or a DS_STOP_* code. */
static int switch_regime(ds_sim *s, event_kind ev, ds_error *err) {
    ds_model *m = &s->model;
    for (int guard = 0; guard < MAX_SWITCHES_AT_ONE_TIME; guard++) {
        const ds_regime from = s->regime;
        ds_regime to = from;
        double jump = 0.0;
        double before[DS_MAX_X];
        memcpy(before, s->X, sizeof before);
        switch (ev) {
        case EV_DOC: return stop_run(s, DS_STOP_BIT_BOUNCE, "bit bounce (depth of cut below zero)");
        case EV_BACKWARD:
            return stop_run(
                s, DS_STOP_BACKWARD_ROTATION,
                "backward rotation (the held bit's reaction torque exceeds its capacity)");
        case EV_BIT_STOPS:
        case EV_BIT_LANDS: {
            s->X[bit_axial(m->kind)] = -m->g.v0;
            double g = g_if_stuck(s);
            to = g > 1.0 ? DS_REGIME_LIFT_OFF
                         : (g >= 0.0 ? DS_REGIME_AXIAL_STICK : DS_REGIME_DRILLING);
            break;
        }
        case EV_ROTATION_STOPS:
            jump = ds_model_hold_bit(m, s->X);
            to = DS_REGIME_TORSIONAL_STICK;
            break;
        case EV_G_LOW: to = DS_REGIME_DRILLING; break;
        case EV_G_HIGH: to = DS_REGIME_LIFT_OFF; break;
        case EV_SLIP: {
            double g = g_if_stuck(s);
            to = g < 0.0 ? DS_REGIME_DRILLING
                         : (g > 1.0 ? DS_REGIME_LIFT_OFF : DS_REGIME_AXIAL_STICK);
            break;
        }
        case EV_NONE: return ds_error_set(err, DS_ERR_INTERNAL, "sim: event without kind");
        }
        if (from == DS_REGIME_TORSIONAL_STICK && to == DS_REGIME_LIFT_OFF) {
            double dX[DS_MAX_X];
            derivative(m, to, s->X, s->zhat, dX);
            if (dX[bit_rot(m->kind)] < 0.0)
                return stop_run(
                    s, DS_STOP_BACKWARD_ROTATION,
                    "backward rotation (the bit lifted off while held and would turn back)");
        }
        s->regime = to;
        s->held_samples = 0;
        if (memcmp(before, s->X, sizeof before) != 0 && push_history(s, s->tau, s->X) != 0)
            return ds_error_set(err, DS_ERR_NOMEM, "sim: out of memory for the history");
        s->stats.events++;
        if (jump != 0.0 && fabs(jump) > 1e-12) s->stats.impulsive_entries++;
        if (s->opt.on_event) {
            ds_event e = {.t = s->tau * m->g.t_star,
                          .from = from,
                          .to = to,
                          .impulsive = fabs(jump) > 1e-12,
                          .velocity_jump = jump * m->g.L_star / m->g.t_star};
            s->opt.on_event(&e, s->opt.event_user);
        }
        /* arm the new regime's switches; one already violated fires now */
        ev = EV_NONE;
        s->armed = 0;
        for (int k = 0; k < MAX_EVENTS && REGIME_EVENTS[to][k] != EV_NONE; k++) {
            double v = event_value(m, to, REGIME_EVENTS[to][k], s->X, s->zhat);
            s->armed |= (unsigned)(v > EVENT_TOL) << k;
            if (v < -EVENT_TOL && ev == EV_NONE) ev = REGIME_EVENTS[to][k];
        }
        if (ev == EV_NONE) return DS_OK;
    }
    return ds_error_set(err, DS_ERR_NUMERIC,
                        "sim: regimes chatter at t = %.9g s (more than %d switches at one instant)",
                        s->tau * m->g.t_star, MAX_SWITCHES_AT_ONE_TIME);
}

/* ---- one step ------------------------------------------------------------- */

static int delay_failure(ds_sim *s, ds_error *err) {
    return ds_error_set(err, DS_ERR_NUMERIC,
                        "sim: the delay equation has no solution in the history at t = %.9g s "
                        "(step %.3g s too long for the delay %.3g s?)",
                        s->tau * s->model.g.t_star, s->h * s->model.g.t_star,
                        (s->tau - s->tau_d) * s->model.g.t_star);
}

/* The step, inlined for each model and regime (the hot path: every step of
 * every run), so the state is indexed with constants, the loops unroll and
 * the switch checks fold to the regime's own switching functions. */
static inline __attribute__((always_inline)) int take_step_k(ds_sim *s, const ds_propagator *P,
                                                             ds_error *err, const ds_model_kind k,
                                                             const ds_regime r) {
    const ds_model *m = &s->model;
    const int nx = ds_model_nx(k);
    const double h = P->h, tau0 = s->tau, z0 = s->zhat;
    const double dz0 = s->zslope * (m->g.omega0 + s->X[bit_rot(k)]);
    double X1[DS_MAX_X];
    /* predictor: exact response to the linear part of the input */
    for (int i = 0; i < nx; i++) X1[i] = P->gc[i] + P->g0[i] * z0 + P->g1[i] * dz0;
    for (int j = 0; j < nx; j++)
        for (int i = 0; i < nx; i++) X1[i] += P->Phi_col[j * DS_MAX_X + i] * s->X[j];
    /* the predicted angle gates the history lookup, the longest chain of
     * dependent operations from one step to the next: it gets its own
     * short sum (pairs, then the pairs) instead of waiting for X1's last
     * column */
    const int it = ds_model_it(k);
    double part[DS_MAX_X / 2 + 1];
    for (int j = 0; j < nx / 2; j++)
        part[j] = P->Phi_col[2 * j * DS_MAX_X + it] * s->X[2 * j] +
                  P->Phi_col[(2 * j + 1) * DS_MAX_X + it] * s->X[2 * j + 1];
    part[nx / 2] = P->g0[it] * z0 + P->g1[it] * dz0;
    double dtheta1 =
        nx == 6 ? (part[0] + part[1]) + (part[2] + part[3]) : (part[0] + part[1]) + part[2];
    /* the angle one blade back: the part not depending on X added last */
    const double theta_d = (m->g.omega0 * (tau0 + h) - s->blade) + (dtheta1 + P->gc[it]);
    double z1, slope1, tau_d1;
    if (delayed_input_at(s, theta_d, &z1, &slope1, &tau_d1) != 0) return delay_failure(s, err);
    /* corrector: the quadratic term through the delayed value at the end,
     * z2 = e / h^2 (z1 is the last to arrive: subtracted last) */
    const double e = z1 - (z0 + dz0 * h);
    for (int i = 0; i < nx; i++) X1[i] += P->g2_h2[i] * e;
    /* the correction moves the angle by O(h^3): follow it to first order
     * (the second-order remainder is far below the step's error) */
    z1 += slope1 * (P->g2_h2[ds_model_it(k)] * e);
    double sum = 0.0;
    for (int i = 0; i < nx; i++) sum += X1[i];
    if (!isfinite(sum) || !isfinite(z1)) return stop_run(s, DS_STOP_NONFINITE, "non-finite state");
    s->stats.steps++;

    /* switches inside the step */
    event_kind first = EV_NONE;
    double first_sigma = h;
    dense d;
    if (m->bit_rock) {
        /* fixed trip counts, unrolled, so each REGIME_EVENTS[r][j] is a
         * constant and only the regime's own functions are evaluated (the
         * values first, so g is computed once where two functions read it);
         * an armed function fires at <= 0, one not yet armed (violated
         * within rounding since the switch) only beyond -EVENT_TOL */
        double v1[MAX_EVENTS], lowest = 1.0;
        unsigned armed = s->armed, fired = 0, all = 0;
#pragma GCC unroll 4
        for (int j = 0; j < MAX_EVENTS; j++) {
            if (REGIME_EVENTS[r][j] == EV_NONE) {
                v1[j] = 1.0;
                continue;
            }
            v1[j] = event_value_k(m, k, r, REGIME_EVENTS[r][j], X1, z1);
            lowest = v1[j] < lowest ? v1[j] : lowest;
            all |= 1u << j;
        }
        /* the common case: every function armed, none at or below zero */
        if (armed != all || !(lowest > 0.0)) {
#pragma GCC unroll 4
            for (int j = 0; j < MAX_EVENTS; j++) {
                if (REGIME_EVENTS[r][j] == EV_NONE) continue;
                const int was_armed = (armed >> j) & 1u;
                fired |= (unsigned)(was_armed ? v1[j] <= 0.0 : v1[j] < -EVENT_TOL) << j;
                armed |= (unsigned)(v1[j] > EVENT_TOL) << j;
            }
            s->armed = armed;
        }
        if (fired) {
#pragma GCC unroll 4
            for (int j = 0; j < MAX_EVENTS; j++) {
                const event_kind ev = REGIME_EVENTS[r][j];
                if (ev == EV_NONE || !((fired >> j) & 1u)) continue;
                /* a function that fires is <= 0 at the end: its bit is as before */
                const double v0 = event_value_k(m, k, r, ev, s->X, z0);
                const double sigma = locate_k(k, &s->events[r][j], h, s->X, X1, z0, dz0, e, z1, v0,
                                              v1[j], ((armed >> j) & 1u) ? 0.0 : EVENT_TOL);
                if (first == EV_NONE || sigma < first_sigma) {
                    first = ev;
                    first_sigma = sigma;
                }
            }
        }
    }

    if (first == EV_NONE) {
        if (s->opt.on_sample && (double)s->next_sample * s->sample_dt <= tau0 + h) {
            dense_init(&d, s, h, s->X, X1, z0, dz0, e, z1);
            emit_samples(s, &d, tau0, tau0 + h, s->tau_d, tau_d1);
        }
        accumulate_k(s, k, r, tau0, s->X, z0, tau0 + h, X1, z1);
        s->tau = tau0 + h;
        memcpy(s->X, X1, sizeof(double) * (size_t)nx);
        s->zhat = z1;
        s->zslope = slope1;
        s->tau_d = tau_d1;
        if (push_history_k(s, k, s->tau, s->X) != 0)
            return ds_error_set(err, DS_ERR_NOMEM, "sim: out of memory for the history");
        return DS_OK;
    }

    /* advance to the switch on the dense output, then change regime */
    dense_init(&d, s, h, s->X, X1, z0, dz0, e, z1);
    double Xe[DS_MAX_X], ze;
    dense_eval(&d, first_sigma, Xe, &ze);
    const double tau_e = tau0 + first_sigma;
    double slope_e, tau_de;
    if (delayed_input(s, bit_theta(s, tau_e, Xe), &ze, &slope_e, &tau_de) != 0)
        return delay_failure(s, err);
    if (first_sigma > 0.0) {
        emit_samples(s, &d, tau0, tau_e, s->tau_d, tau_d1);
        accumulate_k(s, k, r, tau0, s->X, z0, tau_e, Xe, ze);
    }
    s->tau = tau_e;
    memcpy(s->X, Xe, sizeof(double) * (size_t)nx);
    s->zhat = ze;
    s->zslope = slope_e;
    s->tau_d = tau_de;
    if (first_sigma > 0.0 && push_history(s, s->tau, s->X) != 0)
        return ds_error_set(err, DS_ERR_NOMEM, "sim: out of memory for the history");
    return switch_regime(s, first, err);
}

/* Steps until the run must leave regime r's loop: the regime changed, a
 * step ended the run, the next regular step would pass `target` (the
 * caller cuts the last one), or every 1024 steps for a look at the cancel
 * flag.  Inline per model and regime: consecutive steps of one regime (two
 * dozen on average in a stick/slip cycle, all of them on the nominal
 * solution) then pay neither a call nor the dispatch on the regime. */
static inline __attribute__((always_inline)) int run_regime_k(ds_sim *s, double eps,
                                                              unsigned *polls, ds_error *err,
                                                              const ds_model_kind k,
                                                              const ds_regime r) {
    const ds_propagator *P = &s->prop[r];
    const double full = s->h * (1.0 + 1e-9);
    while (s->regime == r && s->tau < s->target - eps && !(s->target - s->tau < full)) {
        const int rc = take_step_k(s, P, err, k, r);
        if (rc != DS_OK) return rc;
        if ((++*polls & 1023u) == 0) return DS_OK;
    }
    return DS_OK;
}

/* The step that ends a piece, cut to land on its end: one in a frame's
 * worth of steps at most, so one copy for every model and regime, with
 * both known only at run time, instead of one inlined into every instance
 * below (it halves sim.c's compile time).  The same operations in the same
 * order as the instances': the same bits (test_step_isa). */
static __attribute__((noinline)) int take_last_step(ds_sim *s, const ds_propagator *last,
                                                    ds_error *err) {
    const ds_regime r = s->regime;
    if (r != DS_REGIME_DRILLING && r != DS_REGIME_AXIAL_STICK && r != DS_REGIME_LIFT_OFF &&
        r != DS_REGIME_TORSIONAL_STICK)
        return ds_error_set(err, DS_ERR_INTERNAL, "sim: unknown regime");
    return take_step_k(s, last, err, s->model.kind, r);
}

/* One instance of the step loop per model and regime, compiled twice: for
 * any x86-64 and with AVX2 limited to 128-bit vectors (three-operand
 * forms, fewer instructions; 256-bit vectors were slower).  Both round
 * identically: the same operations in the same order, no contraction into
 * fused multiply-adds (AVX2 does not imply FMA, and sim.c is built with
 * -ffp-contract=off); test_step_isa compares them bit for bit.  With last
 * != NULL the instance hands the one step with that propagator to
 * take_last_step; else it runs regular steps until run_regime_k returns
 * for anything but a change of regime. */
#define DEFINE_STEP(NAME, K, ATTR)                                                                 \
    static ATTR int NAME(ds_sim *s, const ds_propagator *last, double eps, unsigned *polls,        \
                         ds_error *err) {                                                          \
        if (last) return take_last_step(s, last, err);                                             \
        for (;;) {                                                                                 \
            const ds_regime before = s->regime;                                                    \
            const unsigned polled = *polls;                                                        \
            int rc = DS_OK;                                                                        \
            switch (before) {                                                                      \
            case DS_REGIME_DRILLING:                                                               \
                rc = run_regime_k(s, eps, polls, err, K, DS_REGIME_DRILLING);                      \
                break;                                                                             \
            case DS_REGIME_AXIAL_STICK:                                                            \
                rc = run_regime_k(s, eps, polls, err, K, DS_REGIME_AXIAL_STICK);                   \
                break;                                                                             \
            case DS_REGIME_LIFT_OFF:                                                               \
                rc = run_regime_k(s, eps, polls, err, K, DS_REGIME_LIFT_OFF);                      \
                break;                                                                             \
            case DS_REGIME_TORSIONAL_STICK:                                                        \
                rc = run_regime_k(s, eps, polls, err, K, DS_REGIME_TORSIONAL_STICK);               \
                break;                                                                             \
            default: return ds_error_set(err, DS_ERR_INTERNAL, "sim: unknown regime");             \
            }                                                                                      \
            /* back to the caller for anything but a change of regime, and at                      \
             * every 1024th step (the cancel flag) */                                              \
            if (rc != DS_OK || s->regime == before || *polls == polled || (*polls & 1023u) == 0)   \
                return rc;                                                                         \
        }                                                                                          \
    }

DEFINE_STEP(step_tool, DS_MODEL_TOOL, )
DEFINE_STEP(step_benchmark, DS_MODEL_BENCHMARK, )
#if DS_HAVE_AVX2_STEP
DEFINE_STEP(step_tool_avx2, DS_MODEL_TOOL, DS_AVX2_128)
DEFINE_STEP(step_benchmark_avx2, DS_MODEL_BENCHMARK, DS_AVX2_128)
#endif
#undef DEFINE_STEP

int ds_sim_use_avx2(ds_sim *s, int on) {
    const int tool = s->model.kind == DS_MODEL_TOOL;
    s->step = tool ? step_tool : step_benchmark;
#if DS_HAVE_AVX2_STEP
    if (on && __builtin_cpu_supports("avx2")) {
        s->step = tool ? step_tool_avx2 : step_benchmark_avx2;
        return 1;
    }
#else
    (void)on;
#endif
    return 0;
}

/* ---- life cycle ----------------------------------------------------------- */

static void initial_state(const ds_model *m, const ds_initial_state *in, double *X) {
    const double Ls = m->g.L_star, ts = m->g.t_star;
    const int nq = m->nq;
    memset(X, 0, sizeof(double) * DS_MAX_X);
    X[m->ia] = in->bit_depth / Ls;
    X[nq + m->ia] = in->bit_velocity * ts / Ls;
    X[m->it] = in->bit_angle;
    X[nq + m->it] = in->bit_speed * ts;
    if (m->kind == DS_MODEL_TOOL) {
        X[0] = X[1] + in->tool_contraction / Ls;
        X[nq] = X[nq + 1] + in->tool_contraction_rate * ts / Ls;
    }
}

static ds_regime initial_regime(const ds_sim *s) {
    const ds_model *m = &s->model;
    if (!m->bit_rock) return DS_REGIME_DRILLING;
    double y = m->g.v0 + s->X[bit_axial(m->kind)];
    if (y > 0.0) return DS_REGIME_DRILLING;
    if (y < 0.0) return DS_REGIME_LIFT_OFF;
    double g = g_if_stuck(s);
    return g < 0.0 ? DS_REGIME_DRILLING : (g > 1.0 ? DS_REGIME_LIFT_OFF : DS_REGIME_AXIAL_STICK);
}

int ds_sim_create(const ds_physical_params *p, const ds_run_settings *r, const ds_sim_options *opt,
                  ds_sim **out, ds_error *err) {
    *out = NULL;
    int rc = ds_params_check(p, r, err);
    if (rc != DS_OK) return rc;
    ds_sim *s = calloc(1, sizeof *s);
    if (!s) return ds_error_set(err, DS_ERR_NOMEM, "sim: out of memory");
    s->phys = *p;
    s->run = *r;
    if (opt) s->opt = *opt;
    ds_groups g;
    ds_groups_compute(p, &g);
    rc = ds_model_build(&s->model, &g, r->model, r->bit_rock, err);
    if (rc != DS_OK) {
        free(s);
        return rc;
    }
    s->h = r->step / g.t_star; /* ds_params_check bounded it by the delay */
    s->blade = DS_TWO_PI / (double)g.n;
    s->tau_end = r->duration / g.t_star;
    s->tau_avg = r->average_from / g.t_star;
    s->sample_dt = 1.0 / (r->sample_rate * g.t_star);
    /* batches of at least 4 steps, a power of two of them so that they
     * merge evenly */
    const double window_steps = (s->tau_end - s->tau_avg) / s->h;
    s->n_batches = DS_BM_MAX_BATCHES;
    while (s->n_batches > 1 && 4.0 * s->n_batches > window_steps) s->n_batches /= 2;
    s->batch_len = (s->tau_end - s->tau_avg) / s->n_batches;
    s->check_every = s->n_batches >= 16 ? s->n_batches / 16 : 1;
    s->next_batch = s->tau_avg + s->batch_len;
    for (int k = 0; k < DS_REGIME_COUNT; k++) {
        ds_propagator_compute(&s->model, (ds_regime)k, s->h, &s->prop[k]);
        for (int j = 0; j < MAX_EVENTS && REGIME_EVENTS[k][j] != EV_NONE; j++)
            s->events[k][j] = make_event_form(&s->model, (ds_regime)k, REGIME_EVENTS[k][j]);
    }

    initial_state(&s->model, &r->initial, s->X); /* turning forward: ds_params_check */
    ds_hist_sample start;
    hist_sample(s->model.kind, 0.0, s->X, &start);
    double keep = fmax(s->opt.history_angle, s->blade) + 0.25 * s->blade;
    if (ds_history_init(&s->hist, g.omega0, g.v0, keep, &start) != 0) {
        ds_history_free(&s->hist);
        free(s);
        return ds_error_set(err, DS_ERR_NOMEM, "sim: out of memory for the history");
    }
    if (delayed_input(s, bit_theta(s, 0.0, s->X), &s->zhat, &s->zslope, &s->tau_d) != 0) {
        ds_sim_free(s);
        return ds_error_set(err, DS_ERR_INTERNAL, "sim: no delayed state at t = 0");
    }
    s->vmin = s->wmin = s->cmin = HUGE_VAL;
    s->vmax = s->wmax = s->cmax = -HUGE_VAL;
    s->regime = initial_regime(s);
    ds_sim_use_avx2(s, 1);
    for (int k = 0; k < MAX_EVENTS && REGIME_EVENTS[s->regime][k] != EV_NONE; k++)
        s->armed |= (unsigned)(event_value(&s->model, s->regime, REGIME_EVENTS[s->regime][k], s->X,
                                           s->zhat) > EVENT_TOL)
                    << k;
    *out = s;
    return DS_OK;
}

void ds_sim_free(ds_sim *s) {
    if (!s) return;
    ds_history_free(&s->hist);
    free(s);
}

int ds_sim_advance(ds_sim *s, double t_end, ds_error *err) {
    if (s->done) return s->stats.status;
    s->target = fmin(t_end / s->model.g.t_star, s->tau_end);
    if (s->next_sample == 0 && s->opt.on_sample) {
        ds_sample o;
        make_sample(s, 0.0, s->X, s->zhat, s->tau_d, s->regime, &o);
        s->opt.on_sample(&o, s->opt.sample_user);
        s->next_sample = 1;
    }
    const double eps = 1e-12 * (1.0 + s->tau_end);
    unsigned polls = 0;
    while (s->tau < s->target - eps) {
        const double remaining = s->target - s->tau;
        const unsigned polled = polls;
        int rc;
        if (remaining < s->h * (1.0 + 1e-9)) {
            /* the last step is cut to end exactly on the target, so a caller
             * advancing frame by frame sees the state at the frame's time */
            ds_propagator last;
            ds_propagator_compute(&s->model, s->regime, remaining, &last);
            rc = s->step(s, &last, eps, &polls, err);
            polls++;
        } else {
            rc = s->step(s, NULL, eps, &polls, err);
        }
        if (rc != DS_OK) {
            if (rc < 0) s->done = 1;
            return rc;
        }
        /* every 1024 steps (the loop returns when a count is a multiple) */
        if ((polls & 1023u) == 0 && polls != polled && s->opt.cancel && *s->opt.cancel) {
            s->stats.status = DS_STOP_INTERRUPTED;
            snprintf(s->stats.message, sizeof s->stats.message, "interrupted at t = %.6f s",
                     s->tau * s->model.g.t_star);
            s->done = 1;
            return DS_STOP_INTERRUPTED;
        }
    }
    if (s->tau >= s->tau_end - eps || s->stats.stopped_early) s->done = 1;
    return DS_OK;
}

int ds_sim_run(ds_sim *s, ds_error *err) { return ds_sim_advance(s, s->run.duration, err); }

double ds_sim_time(const ds_sim *s) { return s->tau * s->model.g.t_star; }

const ds_groups *ds_sim_groups(const ds_sim *s) { return &s->model.g; }

void ds_sim_current(const ds_sim *s, ds_sample *out) {
    make_sample(s, s->tau, s->X, s->zhat, s->tau_d, s->regime, out);
}

void ds_sim_perturbation(const ds_sim *s, ds_initial_state *out) {
    /* the inverse of initial_state */
    const ds_model *m = &s->model;
    const double Ls = m->g.L_star, ts = m->g.t_star;
    const int nq = m->nq;
    memset(out, 0, sizeof *out);
    out->bit_depth = s->X[m->ia] * Ls;
    out->bit_velocity = s->X[nq + m->ia] * Ls / ts;
    out->bit_angle = s->X[m->it];
    out->bit_speed = s->X[nq + m->it] / ts;
    if (m->kind == DS_MODEL_TOOL) {
        out->tool_contraction = (s->X[0] - s->X[1]) * Ls;
        out->tool_contraction_rate = (s->X[nq] - s->X[nq + 1]) * Ls / ts;
    }
}

/* Per batch, the integral over it of every averaged quantity (physical
 * units times dimensionless time), from the sums at the batch ends. */
enum {
    I_TIME,
    I_DOC,
    I_WC,
    I_WF,
    I_WHOLD,
    I_WOB,
    I_TOB,
    I_TC,
    I_TF,
    I_AXIAL,
    I_TORSIONAL,
    I_COUNT
};

static int batch_integrals(const ds_sim *s, double I[I_COUNT][DS_BM_MAX_BATCHES]) {
    const ds_groups *g = &s->model.g;
    const ds_bit_params *b = &s->phys.bit;
    const double n = (double)b->blades, a = b->radius, eps = b->specific_energy;
    const int rock = s->model.bit_rock;
    window_sums prev = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    int nb = 0;
    for (int k = 0; k <= s->batches_done && nb < DS_BM_MAX_BATCHES; k++) {
        /* the batch in progress ends now, if anything of it has run */
        const window_sums w = k < s->batches_done ? s->batch_end[k] : sums_now(s);
        const double dt = w.time - prev.time;
        if (k == s->batches_done && !(dt > 1e-9 * s->batch_len)) break;
        const double doc = g->L_star * (w.delta - prev.delta);
        const double held = w.held - prev.held;
        I[I_TIME][nb] = dt;
        I[I_DOC][nb] = doc;
        I[I_WC][nb] = rock ? n * a * b->zeta * eps * doc : 0.0;
        I[I_WF][nb] = rock ? g->wf_max * (dt - (w.g - prev.g) - held) : 0.0;
        I[I_WHOLD][nb] = rock ? g->wf_max * held : 0.0;
        I[I_WOB][nb] = I[I_WC][nb] + I[I_WF][nb] + I[I_WHOLD][nb];
        I[I_TOB][nb] = s->phys.string.torsional_stiffness * (w.torque - prev.torque);
        I[I_TC][nb] = rock ? 0.5 * n * a * a * eps * doc : 0.0;
        I[I_TF][nb] = I[I_TOB][nb] - I[I_TC][nb];
        I[I_AXIAL][nb] = w.t_axial - prev.t_axial;
        I[I_TORSIONAL][nb] = w.t_torsional - prev.t_torsional;
        prev = w;
        nb++;
    }
    return nb;
}

/* Every average is scale * sum(num) / sum(den) over the batches. */
static const struct {
    int num, den;
} RATIO[DS_AVG_COUNT] = {
    [DS_AVG_WOB] = {I_WOB, I_TIME},
    [DS_AVG_WC] = {I_WC, I_TIME},
    [DS_AVG_WF] = {I_WF, I_TIME},
    [DS_AVG_W_HOLD] = {I_WHOLD, I_TIME},
    [DS_AVG_TOB] = {I_TOB, I_TIME},
    [DS_AVG_TC] = {I_TC, I_TIME},
    [DS_AVG_TF] = {I_TF, I_TIME},
    [DS_AVG_DOC] = {I_DOC, I_TIME},
    [DS_AVG_MSE] = {I_TOB, I_TIME},
    [DS_AVG_DRILLING_STRENGTH] = {I_WOB, I_TIME},
    [DS_AVG_EFFICIENCY] = {I_TIME, I_TOB},
    [DS_AVG_MSE_TA] = {I_TOB, I_DOC},
    [DS_AVG_DRILLING_STRENGTH_TA] = {I_WOB, I_DOC},
    [DS_AVG_EFFICIENCY_TA] = {I_DOC, I_TOB},
    [DS_AVG_AXIAL_STICK] = {I_AXIAL, I_TIME},
    [DS_AVG_TORSIONAL_STICK] = {I_TORSIONAL, I_TIME},
};

static void average_scales(const ds_sim *s, double scale[DS_AVG_COUNT]) {
    const ds_bit_params *b = &s->phys.bit;
    const double n = (double)b->blades, a = b->radius, eps = b->specific_energy;
    const double d_rev = DS_TWO_PI * s->phys.drive.rop / s->phys.drive.rotary_speed;
    for (int k = 0; k < DS_AVG_COUNT; k++) scale[k] = 1.0;
    scale[DS_AVG_MSE] = 2.0 / (a * a * d_rev);
    scale[DS_AVG_DRILLING_STRENGTH] = 1.0 / (a * d_rev);
    scale[DS_AVG_EFFICIENCY] = eps * a * a * d_rev / 2.0;
    scale[DS_AVG_MSE_TA] = 2.0 / (a * a * n);
    scale[DS_AVG_DRILLING_STRENGTH_TA] = 1.0 / (a * n);
    scale[DS_AVG_EFFICIENCY_TA] = eps * a * a * n / 2.0;
}

/* Confidence half-widths of every average, and the steady-state check:
 * each average's intervals over the window's two halves must overlap. */
static void intervals(const ds_sim *s, ds_sim_stats *o) {
    double I[I_COUNT][DS_BM_MAX_BATCHES], scale[DS_AVG_COUNT];
    const int nb = batch_integrals(s, I);
    average_scales(s, scale);
    o->unsettled = 0;
    o->ci_batches = 0;
    o->ci_batch_length = (double)NAN;
    for (int k = 0; k < DS_AVG_COUNT; k++) {
        const double *x = I[RATIO[k].num], *y = I[RATIO[k].den];
        const ds_bm_interval all = ds_bm_ratio(x, y, nb);
        o->ci95[k] = fabs(scale[k]) * all.half_width;
        if (k == DS_AVG_WOB && all.batches > 0) {
            o->ci_batches = all.batches;
            o->ci_batch_length = o->window / all.batches;
        }
        if (nb >= 4) {
            const ds_bm_interval first = ds_bm_ratio(x, y, nb / 2);
            const ds_bm_interval second = ds_bm_ratio(x + nb / 2, y + nb / 2, nb - nb / 2);
            if (!ds_bm_halves_agree(first, second)) o->unsettled |= 1u << k;
        }
    }
    o->settled = o->unsettled == 0;
}

/* The early stop's test on the batches so far (ds_run_settings): the
 * same intervals and halves as the statistics, for the judged averages. */
static int early_stop_now(const ds_sim *s) {
    double I[I_COUNT][DS_BM_MAX_BATCHES], scale[DS_AVG_COUNT];
    const int nb = batch_integrals(s, I);
    if (nb < 2 * DS_BM_MIN_BATCHES) return 0;
    average_scales(s, scale);
    for (int k = 0; k < DS_AVG_COUNT; k++) {
        if (!((s->run.early_stop_averages >> k) & 1u)) continue;
        const double *x = I[RATIO[k].num], *y = I[RATIO[k].den];
        const ds_bm_interval all = ds_bm_ratio(x, y, nb);
        const int fraction = k == DS_AVG_AXIAL_STICK || k == DS_AVG_TORSIONAL_STICK;
        const double size = fraction ? 1.0 : fabs(scale[k] * all.estimate);
        if (!(fabs(scale[k]) * all.half_width <= s->run.early_stop_tolerance * size)) return 0;
        const ds_bm_interval first = ds_bm_ratio(x, y, nb / 2);
        const ds_bm_interval second = ds_bm_ratio(x + nb / 2, y + nb / 2, nb - nb / 2);
        if (!ds_bm_halves_agree(first, second)) return 0;
    }
    return 1;
}

void ds_sim_get_stats(const ds_sim *s, ds_sim_stats *o) {
    *o = s->stats;
    o->history_bytes = (long long)(s->hist.cap * sizeof *s->hist.buf);
    const ds_groups *g = &s->model.g;
    const ds_bit_params *b = &s->phys.bit;
    const double n = (double)b->blades, a = b->radius, eps = b->specific_energy;
    double T;
    const observation mean = mean_observation(s, &T);
    const double Ls = g->L_star, vs = g->L_star / g->t_star;
    o->t_end = s->tau * g->t_star;
    o->window = T * g->t_star;
    const double nan = (double)NAN;
    o->doc_mean = T > 0 ? Ls * mean.delta : nan;
    o->wc_mean = n * a * b->zeta * eps * o->doc_mean;
    /* mean.g integrates the raw g; the wearflat carries it clamped */
    const double held = T > 0 ? s->acc_held / T : 0.0;
    o->wf_mean = T > 0 ? g->wf_max * (1.0 - mean.g - held) : nan;
    o->w_hold_mean = g->wf_max * held;
    if (!s->model.bit_rock) o->wc_mean = o->wf_mean = o->w_hold_mean = 0.0;
    o->wob_mean = o->wc_mean + o->wf_mean + o->w_hold_mean;
    o->tob_mean = T > 0 ? s->phys.string.torsional_stiffness * mean.torque : nan;
    o->tc_mean = s->model.bit_rock ? 0.5 * n * a * a * eps * o->doc_mean : 0.0;
    o->tf_mean = o->tob_mean - o->tc_mean;
    o->bit_velocity_min = s->vmin * vs;
    o->bit_velocity_max = s->vmax * vs;
    o->bit_speed_min = s->wmin / g->t_star;
    o->bit_speed_max = s->wmax / g->t_star;
    o->contraction_min = s->cmin * Ls;
    o->contraction_max = s->cmax * Ls;
    for (int r = 0; r < DS_REGIME_COUNT; r++)
        o->regime_fraction[r] = T > 0 ? s->acc_time[r] / T : nan;
    o->axial_stick_fraction =
        o->regime_fraction[DS_REGIME_AXIAL_STICK] + o->regime_fraction[DS_REGIME_TORSIONAL_STICK];
    o->torsional_stick_fraction = o->regime_fraction[DS_REGIME_TORSIONAL_STICK];
    const double d_rev = DS_TWO_PI * s->phys.drive.rop / s->phys.drive.rotary_speed;
    o->mse = 2.0 * o->tob_mean / (a * a * d_rev);
    o->drilling_strength = o->wob_mean / (a * d_rev);
    o->efficiency = eps / o->mse;
    const double d_ta = n * o->doc_mean; /* the time-averaged depth of cut per revolution */
    o->mse_time_averaged_doc = 2.0 * o->tob_mean / (a * a * d_ta);
    o->drilling_strength_time_averaged_doc = o->wob_mean / (a * d_ta);
    o->efficiency_time_averaged_doc = eps / o->mse_time_averaged_doc;
    intervals(s, o);
}

double ds_sim_average(const ds_sim_stats *st, ds_average k) {
    switch (k) {
    case DS_AVG_WOB: return st->wob_mean;
    case DS_AVG_WC: return st->wc_mean;
    case DS_AVG_WF: return st->wf_mean;
    case DS_AVG_W_HOLD: return st->w_hold_mean;
    case DS_AVG_TOB: return st->tob_mean;
    case DS_AVG_TC: return st->tc_mean;
    case DS_AVG_TF: return st->tf_mean;
    case DS_AVG_DOC: return st->doc_mean;
    case DS_AVG_MSE: return st->mse;
    case DS_AVG_DRILLING_STRENGTH: return st->drilling_strength;
    case DS_AVG_EFFICIENCY: return st->efficiency;
    case DS_AVG_MSE_TA: return st->mse_time_averaged_doc;
    case DS_AVG_DRILLING_STRENGTH_TA: return st->drilling_strength_time_averaged_doc;
    case DS_AVG_EFFICIENCY_TA: return st->efficiency_time_averaged_doc;
    case DS_AVG_AXIAL_STICK: return st->axial_stick_fraction;
    case DS_AVG_TORSIONAL_STICK: return st->torsional_stick_fraction;
    case DS_AVG_COUNT: break;
    }
    return (double)NAN;
}

int ds_sim_profile(const ds_sim *s, double span, int n_points, double *depth) {
    const ds_model *m = &s->model;
    const double theta_now = bit_theta(s, s->tau, s->X);
    const double y_now = m->g.v0 * s->tau + s->X[m->ia];
    int valid = 0;
    for (int k = 0; k < n_points; k++) {
        double theta = theta_now - span + (n_points > 1 ? span * k / (n_points - 1) : span);
        double t, ub;
        if (ds_history_at_angle(&s->hist, theta, &t, &ub) == 0) {
            depth[k] = (m->g.v0 * t + ub - y_now) * m->g.L_star;
            valid++;
        } else {
            depth[k] = (double)NAN;
        }
    }
    return valid;
}
