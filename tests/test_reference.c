/* The integrator against an independent solution of the same equations: a
 * classical Runge-Kutta method at a step 64 times finer, written here from
 * MODEL.md (Eqs. 21-23 for the tool, A-1 and A-2 for the benchmark; the
 * drilling regime, g = 0) with its own history and its own solve of the
 * delay equation theta(tau) - theta(tau_d) = 2 pi / n.  Nothing of
 * core/model.c or core/history.h is used, so an error in the assembled
 * equations, the propagators or the delayed input shows here even where
 * the integrator converges to itself.  On a 1-s stretch without switches:
 * the error at the default step is small, and it shrinks at the method's
 * order (3) as the step halves. */
#include <math.h>
#include <stdlib.h>

#include "ds_test.h"
#include "sim_fixture.h"

static const double DURATION = 1.0, STEP = 5e-3; /* s */
static const double TWO_PI = 6.28318530717958647692;

/* ---- the reference ------------------------------------------------------- */

enum { NQ_MAX = 3 };

typedef struct reference {
    ds_groups g;
    int tool, nq;                 /* q = (u, u_b, phi_b) or (u, phi) */
    double minv[NQ_MAX][NQ_MAX];  /* inverse of the mass matrix */
    double theta0, z0;            /* before tau = 0: theta = omega0 tau + theta0, z = z0 */
    double theta_now;             /* omega0 tau at the stage being evaluated */
    /* history of the bit: time, angle theta, helical z, and their rates */
    double *t, *th, *dth, *z, *dz;
    int count, cap, cursor;
    int failed;                   /* a lookup went beyond the history */
} reference;

/* the bit's coordinates in q: axial, angular */
static int bit_axial(const reference *r) { return r->tool ? 1 : 0; }
static int bit_angular(const reference *r) { return r->nq - 1; }

static void invert3(double a[3][3], double out[3][3]) {
    const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                       a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                       a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            /* cofactor of a[j][i] over det */
            const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            out[i][j] = (a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]) / det;
        }
}

/* z at time t in the past: cubic Hermite on the stored samples (or the
 * nominal motion before t = 0), after solving theta(t) = target */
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
    /* theta on the interval as a cubic in s in [0, 1]; bisection, then
     * Newton, to the rounding of theta */
    const double p0 = r->th[k], p1 = r->th[k + 1], m0 = r->dth[k] * dt, m1 = r->dth[k + 1] * dt;
    double lo = 0.0, hi = 1.0, s = 0.5;
    for (int it = 0; it < 200; it++) {
        const double s2 = s * s, s3 = s2 * s;
        const double f = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                         (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1 - target;
        const double df = (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 +
                          (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1;
        if (f < 0) lo = s; else hi = s;
        double next = s - f / df;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (fabs(next - s) < 1e-15) break;
        s = next;
    }
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * r->z[k] + (s3 - 2 * s2 + s) * r->dz[k] * dt +
           (-2 * s3 + 3 * s2) * r->z[k + 1] + (s3 - s2) * r->dz[k + 1] * dt;
}

/* X' for X = (q, q'), drilling (g = 0), Eqs. 21-23 or */
static void rhs(reference *r, const double *X, double *dX) {
    const ds_groups *g = &r->g;
    const int nq = r->nq;
    const double *q = X, *v = X + nq;
    const double n = (double)g->n;
    const double theta = r->theta_now + q[bit_angular(r)];
    const double z = q[bit_axial(r)] - g->v0 / g->omega0 * q[bit_angular(r)];
    /* delta^ = z(tau) - z(tau_d), the DOC perturbation */
    const double dhat = z - delayed_z(r, theta - TWO_PI / n);
    double f[NQ_MAX]; /* right-hand sides once the accelerations stand alone */
    if (r->tool) {
        const double u = q[0], ub = q[1], ph = q[2], du = v[0], dub = v[1];
        const double k = g->kappa, nu = g->nu, eb2 = g->eta_b * g->eta_b;
        f[0] = -(g->gamma * du + g->gamma_b * (du - dub) + g->eta * g->eta * u +
                 eb2 * (u - ub) + k * (u - ub) + nu * ph);
        f[1] = -(g->gamma_b * (dub - du) - eb2 * (u - ub) - k * (u - ub) - nu * ph) -
               n * g->psi * dhat;
        f[2] = -(k / nu * (u - ub) + ph) - n * dhat;
    } else {
        f[0] = -(g->gamma * v[0] + g->eta * g->eta * q[0]) - g->psi * n * dhat;
        f[1] = -q[1] - n * dhat;
    }
    for (int i = 0; i < nq; i++) {
        dX[i] = v[i];
        dX[nq + i] = 0.0;
        for (int j = 0; j < nq; j++) dX[nq + i] += r->minv[i][j] * f[j];
    }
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
    const int nq = r->nq, ia = bit_axial(r), it = bit_angular(r);
    const double vw = g->v0 / g->omega0;
    r->t[r->count] = t;
    r->th[r->count] = g->omega0 * t + X[it];
    r->dth[r->count] = g->omega0 + X[nq + it];
    r->z[r->count] = X[ia] - vw * X[it];
    r->dz[r->count] = X[nq + ia] - vw * X[nq + it];
    r->count++;
}

/* the bit's state at the end, as the simulation reports it */
static ds_sample reference_run(ds_model_kind model, double h_seconds, int *ok) {
    fixture f;
    fixture_init(&f, model, 50.0);
    ds_params_resolve(&f.phys);
    reference r = {0};
    ds_groups_compute(&f.phys, &r.g);
    const ds_groups *g = &r.g;
    r.tool = model == DS_MODEL_TOOL;
    r.nq = r.tool ? 3 : 2;
    if (r.tool) {
        const double k = g->kappa, nu = g->nu;
        double mass[3][3] = {{1.0 + k, -k, nu}, {-k, g->m_star + k, -nu}, {k / nu, -k / nu, 1.0 + g->i}};
        invert3(mass, r.minv);
    } else {
        r.minv[0][0] = r.minv[1][1] = 1.0;
    }
    const int nq = r.nq, nx = 2 * nq;
    double X[2 * NQ_MAX] = {0};
    X[bit_axial(&r)] = SMOOTH_DEPTH / g->L_star;
    X[bit_angular(&r)] = SMOOTH_ANGLE;
    if (r.tool) X[0] = X[1] + SMOOTH_CONTRACTION / g->L_star;
    r.theta0 = X[bit_angular(&r)];
    r.z0 = X[bit_axial(&r)] - g->v0 / g->omega0 * X[bit_angular(&r)];
    const double h = h_seconds / g->t_star, tau_end = DURATION / g->t_star;
    const long steps = lround(tau_end / h);
    push(&r, 0.0, X);
    for (long k = 0; k < steps; k++) {
        const double tau = (double)k * h;
        double k1[2 * NQ_MAX], k2[2 * NQ_MAX], k3[2 * NQ_MAX], k4[2 * NQ_MAX], Y[2 * NQ_MAX];
        r.theta_now = g->omega0 * tau;
        rhs(&r, X, k1);
        for (int i = 0; i < nx; i++) Y[i] = X[i] + 0.5 * h * k1[i];
        r.theta_now = g->omega0 * (tau + 0.5 * h);
        rhs(&r, Y, k2);
        for (int i = 0; i < nx; i++) Y[i] = X[i] + 0.5 * h * k2[i];
        rhs(&r, Y, k3);
        for (int i = 0; i < nx; i++) Y[i] = X[i] + h * k3[i];
        r.theta_now = g->omega0 * (tau + h);
        rhs(&r, Y, k4);
        for (int i = 0; i < nx; i++) X[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        /* drilling throughout: the bit moves down and turns forward */
        *ok &= g->v0 + X[nq + bit_axial(&r)] > 0.0 && g->omega0 + X[nq + bit_angular(&r)] > 0.0;
        push(&r, (double)(k + 1) * h, X);
    }
    *ok &= !r.failed;
    ds_sample s = {0};
    s.bit_depth = X[bit_axial(&r)] * g->L_star;
    s.bit_velocity = (g->v0 + X[nq + bit_axial(&r)]) * g->L_star / g->t_star;
    s.bit_speed = (g->omega0 + X[nq + bit_angular(&r)]) / g->t_star;
    s.tool_contraction = r.tool ? (X[0] - X[1]) * g->L_star : 0.0;
    free(r.t);
    free(r.th);
    free(r.dth);
    free(r.z);
    free(r.dz);
    return s;
}

/* ---- the integrator -------------------------------------------------------- */

static ds_sample simulated(ds_model_kind model, double h, int *switches) {
    fixture f;
    fixture_init_smooth(&f, model, h, DURATION);
    CHECK(fixture_run(&f) == DS_OK);
    *switches = f.n_events;
    return f.last;
}

int main(void) {
    for (int model = 0; model < 2; model++) {
        int drilling = 1; /* and every lookup inside the history */
        const ds_sample ref = reference_run((ds_model_kind)model, STEP / 64.0, &drilling);
        const ds_sample ref2 = reference_run((ds_model_kind)model, STEP / 128.0, &drilling);
        CHECK(drilling); /* the stretch has no switch: the reference needs none */
        const double ref_error = fixture_state_error(&ref, &ref2);
        double err[3];
        for (int k = 0; k < 3; k++) {
            int switches;
            const ds_sample s = simulated((ds_model_kind)model, STEP / (1 << k), &switches);
            CHECK(switches == 0);
            err[k] = fixture_state_error(&s, &ref);
        }
        const double p1 = log2(err[0] / err[1]), p2 = log2(err[1] / err[2]);
        printf("%s model: error against the reference at 5, 2.5, 1.25 ms: %.3e %.3e %.3e "
               "(orders %.2f %.2f); the reference's own error %.1e\n",
               model ? "tool" : "benchmark", err[0], err[1], err[2], p1, p2, ref_error);
        CHECK(ref_error < 0.01 * err[2]); /* the reference is far finer than what it measures */
        /* at the default step: within ~1e-6 m/s, ~1e-7 m and ~1e-3 rad/s */
        CHECK(err[0] < 5e-3);
        CHECK(p1 > 2.5 && p1 < 3.6);
        CHECK(p2 > 2.5 && p2 < 3.6);
    }
    return ds_test_finish();
}
