/* Without bit/rock interaction the string is a linear oscillator: its
 * simulated periods must match the analytic natural frequencies, computed
 * here independently from the physical (not the dimensionless) equations. */
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdlib.h>

#include "ds_test.h"
#include "sim_fixture.h"

typedef struct trace {
    double t_prev, v_prev;
    double crossings[64];
    int n;
    int which; /* 0: bit axial velocity, 1: bit rotary speed */
    double mean;
} trace;

static void on_sample(const ds_sample *s, void *user) {
    trace *tr = user;
    double v = (tr->which == 0 ? s->bit_velocity : s->bit_speed) - tr->mean;
    if (s->t > 0.0 && tr->v_prev < 0.0 && v >= 0.0 && tr->n < 64)
        tr->crossings[tr->n++] =
            tr->t_prev + (s->t - tr->t_prev) * (-tr->v_prev) / (v - tr->v_prev);
    tr->t_prev = s->t;
    tr->v_prev = v;
}

/* period from upward zero crossings of the velocity */
static double measured_period(fixture *f, int which) {
    ds_params_resolve(&f->phys);
    trace tr = {.which = which,
                .mean = which == 0 ? f->phys.drive.rop : f->phys.drive.rotary_speed};
    ds_sim_options opt = {.on_sample = on_sample, .sample_user = &tr};
    ds_sim *sim;
    ds_error err;
    if (ds_sim_create(&f->phys, &f->run, &opt, &sim, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return -1.0;
    }
    ds_sim_run(sim, &err);
    ds_sim_free(sim);
    if (tr.n < 3) return -1.0;
    return (tr.crossings[tr.n - 1] - tr.crossings[0]) / (tr.n - 1);
}

static double det3(const double *A) {
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

int main(void) {
    /* benchmark: axial sqrt(K/M - (D/2M)^2), torsional sqrt(C/I) */
    DS_CASE("benchmark");
    fixture f;
    fixture_init(&f, DS_MODEL_BENCHMARK, 50.0);
    f.run.bit_rock = 0;
    f.run.duration = 60.0;
    f.run.average_from = 0.0;
    f.run.sample_rate = 2000.0;
    f.run.initial.bit_velocity = 1e-3;
    ds_params_resolve(&f.phys);
    const double M = f.phys.string.mass, K = f.phys.string.axial_stiffness;
    const double D = f.phys.string.axial_damping, C = f.phys.string.torsional_stiffness;
    const double I = f.phys.string.inertia;
    double wa = sqrt(K / M - (D / (2 * M)) * (D / (2 * M)));
    double Ta = measured_period(&f, 0);
    CHECK_NEAR(Ta, 2 * M_PI / wa, 1e-4 * 2 * M_PI / wa);

    fixture_init(&f, DS_MODEL_BENCHMARK, 50.0);
    f.run.bit_rock = 0;
    f.run.duration = 60.0;
    f.run.average_from = 0.0;
    f.run.sample_rate = 2000.0;
    f.run.initial.bit_speed = 0.1;
    double Tt = measured_period(&f, 1);
    CHECK_NEAR(Tt, 2 * M_PI * sqrt(I / C), 1e-4 * 2 * M_PI * sqrt(I / C));

    /* tool model, undamped: Lagrangian in (U, U_b, Phi_b) with
     * Phi = (U - U_b)/alpha + Phi_b; modes from det(K - w^2 M) = 0 */
    DS_CASE("tool model, undamped");
    fixture_init(&f, DS_MODEL_TOOL, 50.0);
    f.phys.string.axial_damping = 0.0;
    f.phys.tool.damping = 0.0;
    ds_params_resolve(&f.phys);
    const double Mb = f.phys.tool.lower_mass, Ib = f.phys.tool.lower_inertia;
    const double Kb = f.phys.tool.spring_stiffness, al = f.phys.tool.lead / (2 * M_PI);
    const double ia2 = I / (al * al), ca2 = C / (al * al);
    const double Mm[9] = {M + ia2, -ia2, I / al, -ia2, Mb + ia2, -I / al, I / al, -I / al, I + Ib};
    const double Km[9] = {K + Kb + ca2, -Kb - ca2, C / al,  -Kb - ca2, Kb + ca2,
                          -C / al,      C / al,    -C / al, C};
    /* roots of p(l) = det(K - l M) by scanning a log grid then bisection */
    double roots[3];
    int nr = 0;
    double prev_l = 1e-4, prev_p;
    {
        double A[9];
        for (int i = 0; i < 9; i++) A[i] = Km[i] - prev_l * Mm[i];
        prev_p = det3(A);
    }
    for (double l = 1e-4; l < 1e4 && nr < 3; l *= 1.001) {
        double A[9];
        for (int i = 0; i < 9; i++) A[i] = Km[i] - l * Mm[i];
        double p = det3(A);
        if ((p < 0) != (prev_p < 0)) {
            double lo = prev_l, hi = l, plo = prev_p;
            for (int it = 0; it < 200; it++) {
                double mid = 0.5 * (lo + hi), B[9];
                for (int i = 0; i < 9; i++) B[i] = Km[i] - mid * Mm[i];
                double pm = det3(B);
                if ((pm < 0) == (plo < 0)) {
                    lo = mid;
                    plo = pm;
                } else
                    hi = mid;
            }
            roots[nr++] = 0.5 * (lo + hi);
        }
        prev_l = l;
        prev_p = p;
    }
    CHECK(nr == 3);
    for (int r = 0; r < nr; r++) {
        /* mode shape: null vector of K - l M (cross product of two rows) */
        double A[9];
        for (int i = 0; i < 9; i++) A[i] = Km[i] - roots[r] * Mm[i];
        double v[3] = {A[1] * A[5] - A[2] * A[4], A[2] * A[3] - A[0] * A[5],
                       A[0] * A[4] - A[1] * A[3]};
        double norm = fabs(v[0]) + fabs(v[1]) + fabs(v[2]);
        for (int i = 0; i < 3; i++) v[i] /= norm;
        fixture g;
        fixture_init(&g, DS_MODEL_TOOL, 50.0);
        g.phys.string.axial_damping = 0.0;
        g.phys.tool.damping = 0.0;
        g.run.bit_rock = 0;
        double period = 2 * M_PI / sqrt(roots[r]);
        g.run.duration = fmin(40.0 * period, 200.0);
        g.run.average_from = 0.0;
        g.run.sample_rate = 400.0 / period;
        g.run.step = fmin(1e-3, period / 200.0);
        /* displace along the mode, start at rest: a pure sinusoid */
        double scale = 1e-3; /* 1 mm and 1 mrad scale */
        g.run.initial.bit_depth = scale * v[1];
        g.run.initial.tool_contraction = scale * (v[0] - v[1]);
        g.run.initial.bit_angle = scale * v[2];
        /* the bit's axial velocity crosses its mean with the mode's period;
         * for a mode without axial bit motion use the rotary speed */
        int which = fabs(v[1]) > 1e-6 ? 0 : 1;
        double T = measured_period(&g, which);
        printf("mode %d: analytic period %.6f s, simulated %.6f s\n", r, period, T);
        CHECK_NEAR(T, period, 1e-4 * period);
    }
    return ds_test_finish();
}
