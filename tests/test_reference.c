/* The integrator against an independent solution of the same equations: the
 * classical Runge-Kutta method at a step 32 to 64 times finer than the
 * finest compared, written here from docs/model.md (Eqs. 21-23 for the tool, A-1 and
 * A-2 for the benchmark) with its own history, its own solve of the delay
 * equation theta(tau) - theta(tau_d) = 2 pi / n, and its own regimes
 * (drilling g = 0, lift-off g = 1, axial stick u_b'' = 0 with g from the
 * equations, torsional stick with the bit held by an impulse and its
 * reaction torque from the equations), whose switches it finds by bisection
 * on the step length.
 * Nothing of core/model.c or core/history.h is used, so an error in the
 * assembled equations, the propagators, the delayed input or a regime's
 * constraint shows here even where the integrator converges to itself.
 *  1. A stretch without switches: the error shrinks at the method's order.
 *  2. Axial stick/slip, lift-off and torsional stick/slip: the same
 *     switches, within microseconds of the reference's; started displaced
 *     only, switch times and states converge at the method's order too. */
#include <math.h>
#include <stdlib.h>

#include "ds_test.h"
#include "sim_fixture.h"

static const double TWO_PI = 6.28318530717958647692;

/* ---- the reference ------------------------------------------------------- */

enum { NQ_MAX = 3, NX_MAX = 6, MAX_SWITCHES = 16 };

typedef struct reference {
    ds_groups g;
    int tool, nq, ia, it;        /* q = (u, u_b, phi_b) or (u, phi); the bit's entries */
    double mass[NQ_MAX][NQ_MAX]; /* M q'' = F + sg g */
    double sg[NQ_MAX];           /* the wearflat force per unit of g */
    double theta0, z0;           /* before tau = 0: theta = omega0 tau + theta0, z = z0 */
    /* history of the bit: time, angle theta, helical z, and their rates */
    double *t, *th, *dth, *z, *dz;
    int count, cap, cursor;
    int failed;    /* a lookup beyond the history, a stop outside the model */
    int impulsive; /* torsional stick entries with an axial velocity jump */
    ds_regime regime;
    ds_event switches[MAX_SWITCHES];
    int n_switches;
} reference;

/* z at the angle target in the past: cubic Hermite on the stored samples
 * (or the nominal motion before t = 0), after solving theta(t) = target */
static double delayed_z(reference *r, double target) {
    if (target <= r->theta0) return r->z0; /* theta before t = 0 is omega0 t + theta0 */
    int k = r->cursor;
    while (k > 0 && r->th[k] > target) k--;
    while (k + 1 < r->count && r->th[k + 1] < target) k++;
    if (k + 1 >= r->count) {
        r->failed = 1;
        return r->z[k];
    }
    r->cursor = k;
    const double dt = r->t[k + 1] - r->t[k];
    if (!(dt > 0.0)) return r->z[k + 1]; /* a switch's left and right limits */
    /* theta on the interval as a cubic in s in [0, 1]: Newton inside a
     * bisection bracket, to the rounding of theta */
    const double p0 = r->th[k], p1 = r->th[k + 1], m0 = r->dth[k] * dt, m1 = r->dth[k + 1] * dt;
    double lo = 0.0, hi = 1.0, s = 0.5;
    for (int it = 0; it < 200; it++) {
        const double s2 = s * s, s3 = s2 * s;
        const double f = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                         (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1 - target;
        const double df = (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 +
                          (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1;
        if (f < 0)
            lo = s;
        else
            hi = s;
        double next = s - f / df;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (fabs(next - s) < 1e-15) break;
        s = next;
    }
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * r->z[k] + (s3 - 2 * s2 + s) * r->dz[k] * dt +
           (-2 * s3 + 3 * s2) * r->z[k + 1] + (s3 - s2) * r->dz[k + 1] * dt;
}

/* Solves a x = b (n <= 3) by Gaussian elimination with partial pivoting. */
static void solve(int n, double a[NQ_MAX][NQ_MAX + 1], double *x) {
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int i = c + 1; i < n; i++)
            if (fabs(a[i][c]) > fabs(a[p][c])) p = i;
        for (int j = 0; j <= n; j++) {
            const double t = a[c][j];
            a[c][j] = a[p][j];
            a[p][j] = t;
        }
        for (int i = c + 1; i < n; i++) {
            const double f = a[i][c] / a[c][c];
            for (int j = c; j <= n; j++) a[i][j] -= f * a[c][j];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = a[i][n];
        for (int j = i + 1; j < n; j++) v -= a[i][j] * x[j];
        x[i] = v / a[i][i];
    }
}

/* What the regime's equations give besides X': the wearflat variable g
 * (0 drilling, 1 lift-off, from the equations while the bit is held
 * axially) and, in torsional stick, the reaction torque T/C on the held bit
 * and the torque it can hold, T/C of the bit/rock law with g clamped. */
typedef struct multipliers {
    double g, reaction, capacity, doc; /* doc: delta, the dimensionless DOC */
} multipliers;

/* X' for X = (q, q') at time tau in the regime */
static multipliers rhs(reference *r, ds_regime regime, double tau, const double *X, double *dX) {
    const ds_groups *g = &r->g;
    const int nq = r->nq;
    const double *q = X, *v = X + nq;
    const double n = (double)g->n;
    const double theta = g->omega0 * tau + q[r->it];
    const double z = q[r->ia] - g->v0 / g->omega0 * q[r->it];
    /* delta^ = z(tau) - z(tau_d), the DOC perturbation */
    const double dhat = z - delayed_z(r, theta - TWO_PI / n);
    double F[NQ_MAX], rock[NQ_MAX] = {0}; /* elastic and damping forces; the cut's */
    if (r->tool) {
        const double u = q[0], ub = q[1], ph = q[2], du = v[0], dub = v[1];
        const double k = g->kappa, nu = g->nu, eb2 = g->eta_b * g->eta_b;
        F[0] = -(g->gamma * du + g->gamma_b * (du - dub) + g->eta * g->eta * u + eb2 * (u - ub) +
                 k * (u - ub) + nu * ph);
        F[1] = -(g->gamma_b * (dub - du) - eb2 * (u - ub) - k * (u - ub) - nu * ph);
        F[2] = -(k / nu * (u - ub) + ph);
        rock[1] = -n * g->psi * dhat;
        rock[2] = -n * dhat;
    } else {
        F[0] = -(g->gamma * v[0] + g->eta * g->eta * q[0]);
        F[1] = -q[1];
        rock[0] = -g->psi * n * dhat;
        rock[1] = -n * dhat;
    }
    /* unknowns: the free accelerations (a held bit's are zero), then g
     * when the bit is held axially, then the reaction when it is held
     * torsionally; the torque row of a held bit carries the reaction and
     * the nominal torque A/C in place of the bit/rock law */
    const int axial_held = regime == DS_REGIME_AXIAL_STICK || regime == DS_REGIME_TORSIONAL_STICK;
    const int turn_held = regime == DS_REGIME_TORSIONAL_STICK;
    const double nominal_torque = n * (g->delta0 + g->beta * g->lambda_n);
    double a[NQ_MAX][NQ_MAX + 1], y[NQ_MAX];
    int col_of[NQ_MAX], c = 0;
    for (int j = 0; j < nq; j++)
        col_of[j] = (axial_held && j == r->ia) || (turn_held && j == r->it) ? -1 : c++;
    const int col_g = axial_held ? c++ : -1, col_t = turn_held ? c++ : -1;
    multipliers m = {.g = regime == DS_REGIME_LIFT_OFF ? 1.0 : 0.0};
    for (int i = 0; i < nq; i++) {
        for (int j = 0; j < nq; j++)
            if (col_of[j] >= 0) a[i][col_of[j]] = r->mass[i][j];
        const int torque_row = turn_held && i == r->it;
        if (col_g >= 0) a[i][col_g] = torque_row ? 0.0 : -r->sg[i];
        if (col_t >= 0) a[i][col_t] = torque_row ? 1.0 : 0.0;
        a[i][nq] = F[i] + (torque_row ? nominal_torque : rock[i] + r->sg[i] * m.g);
    }
    solve(nq, a, y);
    if (col_g >= 0) m.g = y[col_g];
    if (col_t >= 0) m.reaction = y[col_t];
    m.doc = g->delta0 + dhat;
    const double gc = m.g < 0.0 ? 0.0 : (m.g > 1.0 ? 1.0 : m.g);
    m.capacity = n * m.doc + n * g->beta * g->lambda_n * (1.0 - gc);
    for (int i = 0; i < nq; i++) {
        dX[i] = v[i];
        dX[nq + i] = col_of[i] >= 0 ? y[col_of[i]] : 0.0;
    }
    return m;
}

static void rk4(reference *r, ds_regime regime, double tau, const double *X, double h,
                double *out) {
    const int nx = 2 * r->nq;
    double k1[NX_MAX], k2[NX_MAX], k3[NX_MAX], k4[NX_MAX], Y[NX_MAX] = {0};
    rhs(r, regime, tau, X, k1);
    for (int i = 0; i < nx; i++) Y[i] = X[i] + 0.5 * h * k1[i];
    rhs(r, regime, tau + 0.5 * h, Y, k2);
    for (int i = 0; i < nx; i++) Y[i] = X[i] + 0.5 * h * k2[i];
    rhs(r, regime, tau + 0.5 * h, Y, k3);
    for (int i = 0; i < nx; i++) Y[i] = X[i] + h * k3[i];
    rhs(r, regime, tau + h, Y, k4);
    for (int i = 0; i < nx; i++)
        out[i] = X[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* The regime's switching functions, > 0 while it lasts: returns the lowest
 * and which it is */
typedef enum which {
    W_STOPS,
    W_LANDS,
    W_TURN_STOPS,
    W_DOC,
    W_G_LOW,
    W_G_HIGH,
    W_SLIP,
    W_BACK
} which;

static double switching(reference *r, double tau, const double *X, which *w) {
    const int nq = r->nq;
    const double v = r->g.v0 + X[nq + r->ia], turn = r->g.omega0 + X[nq + r->it];
    double dX[NX_MAX];
    const multipliers m = rhs(r, r->regime, tau, X, dX);
    double f[4] = {0.0, 0.0, 0.0, 0.0};
    which k[4] = {W_STOPS, W_STOPS, W_STOPS, W_STOPS};
    int count = 0;
#define ADD(kind, value) (k[count] = (kind), f[count++] = (value))
    switch (r->regime) {
    case DS_REGIME_DRILLING:
        ADD(W_STOPS, v);
        ADD(W_TURN_STOPS, turn);
        ADD(W_DOC, m.doc);
        break;
    case DS_REGIME_LIFT_OFF:
        ADD(W_LANDS, -v);
        ADD(W_TURN_STOPS, turn);
        ADD(W_DOC, m.doc);
        break;
    case DS_REGIME_AXIAL_STICK:
        ADD(W_G_LOW, m.g);
        ADD(W_G_HIGH, 1.0 - m.g);
        ADD(W_TURN_STOPS, turn);
        ADD(W_DOC, m.doc);
        break;
    case DS_REGIME_TORSIONAL_STICK:
        ADD(W_SLIP, m.capacity - m.reaction);
        ADD(W_BACK, m.capacity + m.reaction);
        ADD(W_G_HIGH, 1.0 - m.g);
        break;
    }
#undef ADD
    int low = 0;
    for (int i = 1; i < count; i++)
        if (f[i] < f[low]) low = i;
    *w = k[low];
    return f[low];
}

/* Holds the bit still (torsional stick entry): the impulses on the bit
 * that set its axial and angular velocities to rest, passed to the string
 * through the mass matrix */
static void hold_bit(reference *r, double *X) {
    const int nq = r->nq, ia = r->ia, it = r->it;
    /* the velocity change per unit impulse on each bit coordinate:
     * the columns ia and it of M^-1, by two solves */
    double col[2][NQ_MAX];
    for (int k = 0; k < 2; k++) {
        double a[NQ_MAX][NQ_MAX + 1];
        for (int i = 0; i < nq; i++) {
            for (int j = 0; j < nq; j++) a[i][j] = r->mass[i][j];
            a[i][nq] = i == (k ? it : ia) ? 1.0 : 0.0;
        }
        solve(nq, a, col[k]);
    }
    const double da = -r->g.v0 - X[nq + ia], dt = -r->g.omega0 - X[nq + it];
    const double det = col[0][ia] * col[1][it] - col[1][ia] * col[0][it];
    const double Pa = (da * col[1][it] - dt * col[1][ia]) / det;
    const double Pt = (dt * col[0][ia] - da * col[0][it]) / det;
    for (int i = 0; i < nq; i++) X[nq + i] += col[0][i] * Pa + col[1][i] * Pt;
    if (fabs(da) > 1e-12) r->impulsive++;
}

/* the regime after the switch w at (tau, X) */
static ds_regime next_regime(reference *r, double tau, double *X, which w) {
    double dX[NX_MAX];
    switch (w) {
    case W_STOPS:
    case W_LANDS:
    case W_SLIP: {
        if (w != W_SLIP) X[r->nq + r->ia] = -r->g.v0;
        const double g = rhs(r, DS_REGIME_AXIAL_STICK, tau, X, dX).g;
        return g > 1.0 ? DS_REGIME_LIFT_OFF
                       : (g >= 0.0 ? DS_REGIME_AXIAL_STICK : DS_REGIME_DRILLING);
    }
    case W_G_LOW: return DS_REGIME_DRILLING;
    case W_G_HIGH:
        if (r->regime == DS_REGIME_TORSIONAL_STICK) r->failed = 1; /* lifted while held: not here */
        return DS_REGIME_LIFT_OFF;
    case W_TURN_STOPS: hold_bit(r, X); return DS_REGIME_TORSIONAL_STICK;
    case W_DOC:
    case W_BACK: break;
    }
    r->failed = 1; /* bit bounce, backward rotation: outside the model */
    return r->regime;
}

static void push(reference *r, double t, const double *X) {
    if (r->count == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 4096;
        double **arrays[] = {&r->t, &r->th, &r->dth, &r->z, &r->dz};
        for (int a = 0; a < 5; a++) {
            double *p = realloc(*arrays[a], sizeof(double) * (size_t)r->cap);
            if (!p) {
                fprintf(stderr, "test_reference: out of memory\n");
                exit(1);
            }
            *arrays[a] = p;
        }
    }
    const ds_groups *g = &r->g;
    const int nq = r->nq;
    const double vw = g->v0 / g->omega0;
    r->t[r->count] = t;
    r->th[r->count] = g->omega0 * t + X[r->it];
    r->dth[r->count] = g->omega0 + X[nq + r->it];
    r->z[r->count] = X[r->ia] - vw * X[r->it];
    r->dz[r->count] = X[nq + r->ia] - vw * X[nq + r->it];
    r->count++;
}

/* Runs the reference from the fixture's parameters and initial state at
 * step h; returns the bit's state at the end, as the simulation reports it,
 * and fills r's switches. */
static ds_sample reference_run(const fixture *f, double h_seconds, reference *r) {
    ds_physical_params phys = f->phys; /* resolved here, as fixture_run resolves its own */
    ds_params_resolve(&phys);
    memset(r, 0, sizeof *r);
    ds_groups_compute(&phys, &r->g);
    const ds_groups *g = &r->g;
    r->tool = f->run.model == DS_MODEL_TOOL;
    r->nq = r->tool ? 3 : 2;
    r->ia = r->tool ? 1 : 0;
    r->it = r->nq - 1;
    const double n = (double)g->n;
    if (r->tool) {
        const double k = g->kappa, nu = g->nu;
        const double mass[3][3] = {
            {1.0 + k, -k, nu}, {-k, g->m_star + k, -nu}, {k / nu, -k / nu, 1.0 + g->i}};
        memcpy(r->mass, mass, sizeof mass);
        r->sg[1] = n * g->psi * g->lambda_n;
        r->sg[2] = n * g->beta * g->lambda_n;
    } else {
        r->mass[0][0] = r->mass[1][1] = 1.0;
        r->sg[0] = g->psi * g->lambda; /* lambda = n lambda_n */
        r->sg[1] = g->beta * g->lambda;
    }
    const int nq = r->nq, nx = 2 * nq;
    const ds_initial_state *in = &f->run.initial;
    double X[NX_MAX] = {0};
    X[r->ia] = in->bit_depth / g->L_star;
    X[nq + r->ia] = in->bit_velocity * g->t_star / g->L_star;
    X[r->it] = in->bit_angle;
    X[nq + r->it] = in->bit_speed * g->t_star;
    if (r->tool) {
        X[0] = X[1] + in->tool_contraction / g->L_star;
        X[nq] = X[nq + 1] + in->tool_contraction_rate * g->t_star / g->L_star;
    }
    r->theta0 = X[r->it];
    r->z0 = X[r->ia] - g->v0 / g->omega0 * X[r->it];
    r->regime = g->v0 + X[nq + r->ia] > 0.0 ? DS_REGIME_DRILLING : DS_REGIME_LIFT_OFF;
    const double h = h_seconds / g->t_star, tau_end = f->run.duration / g->t_star;
    double tau = 0.0;
    int armed = 1; /* a switch fires only once its function has been positive */
    push(r, 0.0, X);
    while (tau < tau_end * (1.0 - 1e-12) && !r->failed) {
        const double step = fmin(h, tau_end - tau);
        double Y[NX_MAX];
        rk4(r, r->regime, tau, X, step, Y);
        which w;
        const double s1 = switching(r, tau + step, Y, &w);
        if (!(armed && s1 <= 0.0)) {
            memcpy(X, Y, sizeof(double) * (size_t)nx);
            tau += step;
            armed |= s1 > 1e-12;
        } else {
            /* the switch: bisection on the step length, to rounding */
            double lo = 0.0, hi = step;
            for (int it = 0; it < 60 && hi - lo > 1e-15 * (1.0 + tau); it++) {
                const double mid = 0.5 * (lo + hi);
                rk4(r, r->regime, tau, X, mid, Y);
                if (switching(r, tau + mid, Y, &w) <= 0.0)
                    hi = mid;
                else
                    lo = mid;
            }
            rk4(r, r->regime, tau, X, hi, Y);
            memcpy(X, Y, sizeof(double) * (size_t)nx);
            tau += hi;
            switching(r, tau, X, &w);
            const ds_regime from = r->regime;
            push(r, tau, X); /* the left limit: a held bit's velocities jump */
            r->regime = next_regime(r, tau, X, w);
            if (r->n_switches < MAX_SWITCHES)
                r->switches[r->n_switches++] =
                    (ds_event){.t = tau * g->t_star, .from = from, .to = r->regime};
            armed = 0;
        }
        push(r, tau, X);
    }
    ds_sample s = {0};
    s.bit_depth = X[r->ia] * g->L_star;
    s.bit_velocity = (g->v0 + X[nq + r->ia]) * g->L_star / g->t_star;
    s.bit_speed = (g->omega0 + X[nq + r->it]) / g->t_star;
    s.tool_contraction = r->tool ? (X[0] - X[1]) * g->L_star : 0.0;
    free(r->t);
    free(r->th);
    free(r->dth);
    free(r->z);
    free(r->dz);
    r->t = r->th = r->dth = r->z = r->dz = NULL;
    return s;
}

/* ---- the comparisons ------------------------------------------------------- */

/* 1. a 1-s stretch without switches */
static void smooth_stretch(ds_model_kind model) {
    DS_CASE(model == DS_MODEL_TOOL ? "smooth stretch, tool" : "smooth stretch, benchmark");
    const double duration = 1.0, step = 5e-3;
    fixture f;
    reference r;
    fixture_init_smooth(&f, model, step, duration);
    const ds_sample ref = reference_run(&f, step / 64.0, &r);
    CHECK(!r.failed && r.n_switches == 0);
    const ds_sample ref2 = reference_run(&f, step / 128.0, &r);
    const double ref_error = fixture_state_error(&ref, &ref2);
    double err[3];
    for (int k = 0; k < 3; k++) {
        fixture_init_smooth(&f, model, step / (1 << k), duration);
        CHECK(fixture_run(&f) == DS_OK);
        CHECK(f.n_events == 0);
        err[k] = fixture_state_error(&f.last, &ref);
    }
    const double p1 = log2(err[0] / err[1]), p2 = log2(err[1] / err[2]);
    printf("%s model, no switch: error against the reference at 5, 2.5, 1.25 ms: %.3e %.3e "
           "%.3e (orders %.2f %.2f); the reference's own error %.1e\n",
           model ? "tool" : "benchmark", err[0], err[1], err[2], p1, p2, ref_error);
    CHECK(ref_error < 0.01 * err[2]); /* the reference is far finer than what it measures */
    /* at the default step: within ~1e-6 m/s, ~1e-7 m and ~1e-3 rad/s */
    CHECK(err[0] < 5e-3);
    CHECK(p1 > 2.5 && p1 < 3.6);
    CHECK(p2 > 2.5 && p2 < 3.6);
}

/* 2. a run through axial stick/slip (and lift-off).  Started displaced
 * only, the delayed input stays smooth (a switch keeps the velocities
 * continuous, so the input is C^1 where it passes one), and switch times
 * and states converge at the method's order.  Started with a velocity
 * kick, the input has a kink one blade later, which the step across it
 * does not resolve (see core/sim.c): convergence is then irregular, and
 * only its envelope is checked. */
static void switching_run(const char *name, ds_model_kind model, double duration,
                          ds_initial_state initial, int expect_switches, int kicked) {
    DS_CASE(name);
    const double steps[3] = {2e-3, 1e-3, 5e-4};
    fixture f;
    reference r;
    fixture_init(&f, model, 50.0);
    f.run.duration = duration;
    f.run.average_from = 0.0;
    f.run.initial = initial;
    const ds_sample ref_end = reference_run(&f, steps[2] / 32.0, &r);
    CHECK(!r.failed);
    CHECK(r.n_switches == expect_switches);
    /* the reference at half its step: its switch times move by ~1e-10 s */
    reference r2;
    reference_run(&f, steps[2] / 64.0, &r2);
    double ref_moves = r2.n_switches == r.n_switches ? 0.0 : HUGE_VAL;
    for (int j = 0; j < r.n_switches && j < r2.n_switches; j++)
        ref_moves = fmax(ref_moves, fabs(r.switches[j].t - r2.switches[j].t));
    CHECK(ref_moves < 1e-9);
    double worst[3] = {0.0, 0.0, 0.0}, end_error[3];
    for (int k = 0; k < 3; k++) {
        f.run.step = steps[k];
        CHECK(fixture_run(&f) == DS_OK);
        CHECK(f.n_events == r.n_switches);
        CHECK(f.stats.impulsive_entries == r.impulsive);
        end_error[k] = fixture_state_error(&f.last, &ref_end);
        for (int j = 0; j < r.n_switches && j < f.n_events; j++) {
            CHECK(f.events[j].from == r.switches[j].from && f.events[j].to == r.switches[j].to);
            worst[k] = fmax(worst[k], fabs(f.events[j].t - r.switches[j].t));
        }
    }
    printf("%s: %d switches (%d impulsive) as the reference's (", name, r.n_switches, r.impulsive);
    for (int j = 0; j < r.n_switches; j++)
        printf("%s%s -> %s at %.6f s", j ? ", " : "", ds_regime_name(r.switches[j].from),
               ds_regime_name(r.switches[j].to), r.switches[j].t);
    printf(");\n  largest time difference at 2, 1, 0.5 ms: %.2e %.2e %.2e s (the reference's "
           "own: %.1e s); error at the end: %.2e %.2e %.2e\n",
           worst[0], worst[1], worst[2], ref_moves, end_error[0], end_error[1], end_error[2]);
    /* switches are located to within microseconds at 2 ms */
    CHECK(worst[0] < 1e-5);
    if (!kicked) {
        /* third order: each halving divides the errors by ~8 (at least 5) */
        CHECK(worst[0] > 5.0 * worst[1] && worst[1] > 5.0 * worst[2]);
        CHECK(end_error[0] > 5.0 * end_error[1] && end_error[1] > 5.0 * end_error[2]);
    } else {
        CHECK(worst[1] < 2e-6 && worst[2] < 2e-6 && worst[2] < 0.5 * worst[0]);
        /* the end state too, which a wrong regime constraint moves even
         * where it leaves the switch times alone (g = 0 is where it is) */
        CHECK(end_error[2] < 1e-4 && end_error[2] < 0.5 * end_error[0]);
    }
}

int main(void) {
    smooth_stretch(DS_MODEL_BENCHMARK);
    smooth_stretch(DS_MODEL_TOOL);
    switching_run("tool, string displaced 0.1 mm against the bit", DS_MODEL_TOOL, 1.0,
                  (ds_initial_state){.tool_contraction = 1e-4}, 6, 0);
    switching_run("tool, bit slowed by 1 mm/s", DS_MODEL_TOOL, 0.6,
                  (ds_initial_state){.bit_velocity = -0.001}, 6, 1);
    switching_run("benchmark, bit kicked down at 5 cm/s", DS_MODEL_BENCHMARK, 0.31,
                  (ds_initial_state){.bit_velocity = 0.05}, 3, 1);
    switching_run("benchmark, bit slowed to 0.3 rev/min", DS_MODEL_BENCHMARK, 1.5,
                  (ds_initial_state){.bit_speed = -5.2}, 4, 1);
    switching_run("tool, bit slowed to 0.06 rev/min", DS_MODEL_TOOL, 1.5,
                  (ds_initial_state){.bit_speed = -5.23}, 3, 1);
    return ds_test_finish();
}
