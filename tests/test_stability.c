/* Linear stability of nominal drilling: the characteristic function against
 * its closed form (benchmark) and against Delta(s) written here from Eqs.
 * 21-23 and from the simulation's own drilling-regime matrices (tool); the
 * argument principle against the roots found and against a count with fixed
 * fine steps; the rightmost root against simulations started a hair off
 * the nominal solution; transients against the growth rate; extremes. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "model.h"
#include "drillscope/ds_config.h"
#include "drillscope/ds_sim.h"
#include "ds_stability.h"
#include "ds_test.h"

static const double PI = 3.14159265358979323846;
static const double RPM = 3.14159265358979323846 / 30.0;
static const double FT_PER_HR = 0.3048 / 3600.0;

static ds_config *paper;

/* x + i y (glibc's CMPLX is GCC-only) */
static double complex cplx(double x, double y) {
    const union {
        double part[2];
        double complex z;
    } u = {.part = {x, y}};
    return u.z;
}

/* A scenario of configs/paper.ini with overrides. */
static void scenario(const char *name, const char *const *sets, int n_sets, ds_scenario *out) {
    ds_error err;
    if (ds_config_resolve(paper, name, sets, n_sets, out, &err) != DS_OK) {
        fprintf(stderr, "%s: %s\n", name, err.message);
        exit(1);
    }
}

/* ---- the characteristic function ------------------------------------------ */

/* the closed form of Germay et al. (2009) and Besselink et al. (2011) */
static double complex benchmark_closed_form(const ds_groups *g, double complex s, double *scale) {
    const double n = g->n, k = g->v0 / g->omega0;
    const double complex e = 1.0 - cexp(-s * g->tau_n0);
    const double complex a = s * s + g->gamma * s + g->eta * g->eta + g->psi * n * e;
    const double complex b = s * s + 1.0 - n * k * e;
    const double complex c = g->psi * n * n * k * e * e;
    *scale = cabs(a) * cabs(b) + cabs(c);
    return a * b + c;
}

/* Eqs. 21-23 in (u, u_b, phi_b), perturbations e^{s tau}, with delta^ =
 * (1 - e^{-s tau_n0}) (u_b - (v0/omega0) phi_b) moved to the left. */
static void tool_delta(const ds_groups *g, double complex s, double rock_sign, double complex *D) {
    const double k = g->kappa, nu = g->nu, eb2 = g->eta_b * g->eta_b, n = g->n;
    const double kz = g->v0 / g->omega0;
    const double complex e = rock_sign * (1.0 - cexp(-s * g->tau_n0)), s2 = s * s;
    /* (21) */
    D[0] = (1.0 + k) * s2 + (g->gamma + g->gamma_b) * s + g->eta * g->eta + eb2 + k;
    D[1] = -k * s2 - g->gamma_b * s - eb2 - k;
    D[2] = nu * s2 + nu;
    /* (22): right-hand side n psi (-delta^) */
    D[3] = -k * s2 - g->gamma_b * s - eb2 - k;
    D[4] = (g->m_star + k) * s2 + g->gamma_b * s + eb2 + k + n * g->psi * e;
    D[5] = -nu * s2 - nu - n * g->psi * kz * e;
    /* (23): right-hand side n (-delta^) */
    D[6] = (k / nu) * (s2 + 1.0);
    D[7] = -(k / nu) * (s2 + 1.0) + n * e;
    D[8] = (1.0 + g->i) * s2 + 1.0 - n * kz * e;
}

static double complex det3(const double complex *A) {
    return A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
           A[2] * (A[3] * A[7] - A[4] * A[6]);
}

/* determinant by elimination with partial pivoting (n <= 6) */
static double complex det_n(int n, double complex *A) {
    double complex d = 1.0;
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (cabs(A[r * n + c]) > cabs(A[p * n + c])) p = r;
        if (p != c) {
            for (int j = 0; j < n; j++) {
                double complex t = A[c * n + j];
                A[c * n + j] = A[p * n + j];
                A[p * n + j] = t;
            }
            d = -d;
        }
        d *= A[c * n + c];
        if (A[c * n + c] == 0.0) return 0.0;
        for (int r = c + 1; r < n; r++) {
            double complex f = A[r * n + c] / A[c * n + c];
            for (int j = c; j < n; j++) A[r * n + j] -= f * A[c * n + j];
        }
    }
    return d;
}

/* points spread over the region the roots of interest live in */
static double complex grid_point(int i, int j) { return cplx(-30.0 + 2.5 * i, 7.3 * j); }

static void check_benchmark_closed_form(const char *label, const char *name,
                                        const char *const *sets, int n_sets) {
    ds_scenario s;
    scenario(name, sets, n_sets, &s);
    ds_stab_system sys;
    ds_groups g;
    ds_groups_compute(&s.phys, &g);
    CHECK(ds_stab_system_init(&sys, &s.phys, DS_MODEL_BENCHMARK, NULL) == DS_OK);
    double worst = 0.0, worst_matrix = 0.0;
    for (int i = 0; i <= 20; i++)
        for (int j = 0; j <= 40; j++) {
            const double complex z = grid_point(i, j);
            double scale;
            const double complex ref = benchmark_closed_form(&g, z, &scale);
            worst = fmax(worst, cabs(ds_stab_det(&sys, z, NULL) - ref) / scale);
            double complex D[4];
            ds_stab_matrix(&sys, z, D);
            worst_matrix = fmax(worst_matrix, cabs(D[0] * D[3] - D[1] * D[2] - ref) / scale);
        }
    printf("%s: closed form vs det Delta: worst relative difference %.2g (matrix %.2g)\n", label,
           worst, worst_matrix);
    CHECK(worst < 1e-12);
    CHECK(worst_matrix < 1e-12);
}

/* det Delta's derivative against a central difference */
static void check_derivative(const ds_stab_system *sys) {
    double worst = 0.0;
    for (int i = 0; i <= 20; i += 4)
        for (int j = 0; j <= 40; j += 5) {
            const double complex z = grid_point(i, j);
            const double h = 1e-5 * (1.0 + cabs(z));
            double complex d;
            ds_stab_det(sys, z, &d);
            const double complex fd =
                (ds_stab_det(sys, z + h, NULL) - ds_stab_det(sys, z - h, NULL)) / (2.0 * h);
            worst =
                fmax(worst, cabs(d - fd) / (cabs(d) + 1e-12 * cabs(ds_stab_det(sys, z, NULL)) / h));
        }
    CHECK(worst < 1e-6);
}

static void check_tool_matrix(const char *name) {
    ds_scenario s;
    scenario(name, NULL, 0, &s);
    ds_groups g;
    ds_groups_compute(&s.phys, &g);
    ds_stab_system sys;
    CHECK(ds_stab_system_init(&sys, &s.phys, DS_MODEL_TOOL, NULL) == DS_OK);
    /* the simulation's drilling regime: X' = A X + b zhat, zhat = cz . q(tau - tau_n0) */
    ds_model m;
    ds_error err;
    CHECK(ds_model_build(&m, &g, DS_MODEL_TOOL, 1, &err) == DS_OK);
    const double complex M3[9] = {m.mass[0], m.mass[1], m.mass[2], m.mass[3], m.mass[4],
                                  m.mass[5], m.mass[6], m.mass[7], m.mass[8]};
    const double complex det_mass = det3(M3);
    double worst_entry = 0.0, worst_det = 0.0, worst_model = 0.0, flipped = HUGE_VAL;
    for (int i = 0; i <= 20; i++)
        for (int j = 0; j <= 40; j++) {
            const double complex z = grid_point(i, j);
            double complex D[9], E[9], F[9];
            tool_delta(&g, z, 1.0, D);
            tool_delta(&g, z, -1.0, F);
            ds_stab_matrix(&sys, z, E);
            double size = 0.0;
            for (int k = 0; k < 9; k++) size += cabs(D[k]);
            for (int k = 0; k < 9; k++) worst_entry = fmax(worst_entry, cabs(D[k] - E[k]) / size);
            /* scale: the product of the rows' sizes bounds every term of det */
            double scale = 1.0;
            for (int r = 0; r < 3; r++)
                scale *= cabs(D[3 * r]) + cabs(D[3 * r + 1]) + cabs(D[3 * r + 2]);
            const double complex ref = det3(D), f = ds_stab_det(&sys, z, NULL);
            worst_det = fmax(worst_det, cabs(f - ref) / scale);
            /* a sign error in the bit/rock term must show */
            flipped = fmin(flipped, cabs(det3(F) - ref) / scale +
                                        (cimag(z) == 0.0 && creal(z) == 0.0 ? HUGE_VAL : 0.0));
            /* det(s I - A - b cz^T e^{-s tau}) det(M) */
            double complex S[36];
            const double complex w = cexp(-z * g.tau_n0);
            for (int r = 0; r < 6; r++)
                for (int c = 0; c < 6; c++) {
                    S[r * 6 + c] = (r == c ? z : 0.0) - m.regime[DS_REGIME_DRILLING].A[r * 6 + c];
                    if (c < 3) S[r * 6 + c] -= m.regime[DS_REGIME_DRILLING].b[r] * m.cz[c] * w;
                }
            worst_model = fmax(worst_model, cabs(det_n(6, S) * det_mass - ref) / scale);
        }
    printf("%s: Delta vs Eqs. 21-23: entries %.2g, det %.2g; vs the drilling regime's A, b: "
           "%.2g; with the rock term's sign flipped: at least %.2g\n",
           name, worst_entry, worst_det, worst_model, flipped);
    CHECK(worst_entry < 1e-14);
    CHECK(worst_det < 1e-12);
    CHECK(worst_model < 1e-10);
    CHECK(flipped > 1e-8 || flipped == HUGE_VAL);
    check_derivative(&sys);
}

/* The eigenvalue routine on matrices with known spectra: the companion
 * matrix of (x - 1)(x - 2)(x + 3)(x^2 + 2x + 5) (roots 1, 2, -3, -1 +- 2i)
 * and a similarity transform of it that is far from normal. */
static void check_eigenvalues(void) {
    /* the coefficients from the roots: c[j] multiplies x^j, c[5] = 1 */
    double complex c[6] = {1.0};
    const double complex roots[5] = {1.0, 2.0, -3.0, cplx(-1.0, 2.0), cplx(-1.0, -2.0)};
    int deg = 0;
    for (int k = 0; k < 5; k++) { /* c(x) *= (x - root) */
        for (int j = deg + 1; j > 0; j--) c[j] = c[j - 1] - roots[k] * c[j];
        c[0] = -roots[k] * c[0];
        deg++;
    }
    for (int variant = 0; variant < 2; variant++) {
        double A[25] = {0}, wr[5], wi[5];
        for (int j = 0; j < 5; j++) A[j] = -creal(c[4 - j]) / creal(c[5]);
        for (int i = 1; i < 5; i++) A[i * 5 + i - 1] = 1.0;
        if (variant == 1) { /* S A S^-1 with S = diag(1, 10, 100, 1000, 1e4) */
            for (int i = 0; i < 5; i++)
                for (int j = 0; j < 5; j++) A[i * 5 + j] *= pow(10.0, i - j);
        }
        CHECK(ds_la_eigenvalues(5, A, wr, wi) == 0);
        for (int k = 0; k < 5; k++) {
            double best = HUGE_VAL;
            for (int e = 0; e < 5; e++) best = fmin(best, cabs(cplx(wr[e], wi[e]) - roots[k]));
            CHECK(best < 1e-10);
        }
    }
}

/* ---- counting --------------------------------------------------------------- */

static int multiplicity(const ds_stab_root *r) { return r->s_im > 0.0 ? 2 : 1; }

/* Roots right of sigma by the argument principle with fixed steps of h
 * (written independently of stability.c's adaptive one): the rectangle
 * [sigma, X] x [-X, X], X above Cauchy's bound, upper half.  *worst is the
 * largest arg change of one step: the count is trusted if it is small. */
static int fixed_step_count(const ds_stab_system *sys, double sigma, double h, double *worst) {
    /* Cauchy's bound for Re s >= sigma, by bisection */
    const int n = sys->degree;
    const double w = exp(-sigma * sys->tau);
    double lo = 1.0, hi = 1.0;
    for (;;) {
        double rhs = 0.0;
        for (int k = 0; k < n; k++)
            rhs += (fabs(sys->P[k]) + (k <= n - 2 ? w * fabs(sys->Q[k]) : 0.0)) * pow(hi, k);
        if (fabs(sys->P[n]) * pow(hi, n) > rhs) break;
        hi *= 2.0;
    }
    lo = hi / 2.0;
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi), rhs = 0.0;
        for (int k = 0; k < n; k++)
            rhs += (fabs(sys->P[k]) + (k <= n - 2 ? w * fabs(sys->Q[k]) : 0.0)) * pow(mid, k);
        if (fabs(sys->P[n]) * pow(mid, n) > rhs)
            hi = mid;
        else
            lo = mid;
    }
    const double X = 1.5 * hi + 2.0;
    const double complex corners[4] = {X, cplx(X, X), cplx(sigma, X), sigma};
    double total = 0.0;
    *worst = 0.0;
    double complex prev = ds_stab_det(sys, corners[0], NULL);
    for (int side = 0; side < 3; side++) {
        const double complex a = corners[side], b = corners[side + 1];
        const int steps = (int)ceil(cabs(b - a) / h);
        for (int k = 1; k <= steps; k++) {
            const double complex f = ds_stab_det(sys, a + (b - a) * ((double)k / steps), NULL);
            const double d = carg(f / prev);
            *worst = fmax(*worst, fabs(d));
            total += d;
            prev = f;
        }
    }
    return (int)lround(total / PI);
}

/* The region's count against the roots listed, counts between the roots,
 * the unstable count, and optionally the fixed-step count. */
static void check_counts(const char *label, const ds_physical_params *p, ds_model_kind kind,
                         int fixed_steps) {
    ds_stab_system sys;
    ds_stab_result r;
    ds_error err;
    int rc = ds_stab_system_init(&sys, p, kind, &err);
    if (rc == DS_OK) rc = ds_stab_solve(&sys, NULL, &r, &err);
    CHECK(rc == DS_OK);
    if (rc != DS_OK) {
        fprintf(stderr, "%s: %s\n", label, err.message);
        return;
    }
    CHECK(r.n_roots >= DS_STAB_MIN_ROOTS);
    int listed = 0, listed_rhp = 0;
    for (int i = 0; i < r.n_roots; i++) {
        listed += multiplicity(&r.roots[i]);
        if (r.roots[i].s_re > 0.0) listed_rhp += multiplicity(&r.roots[i]);
        CHECK(r.roots[i].s_im >= 0.0);
        CHECK(r.roots[i].s_re > r.sigma_edge);
        CHECK(r.roots[i].residual < 1e-10);
        if (i > 0) CHECK(r.roots[i].growth_per_s <= r.roots[i - 1].growth_per_s);
        /* the physical units */
        CHECK_NEAR(r.roots[i].growth_per_s, r.roots[i].s_re / sys.t_star,
                   1e-12 * (1.0 + fabs(r.roots[i].growth_per_s)));
        CHECK_NEAR(r.roots[i].omega_rad_s, r.roots[i].s_im / sys.t_star,
                   1e-12 * (1.0 + r.roots[i].omega_rad_s));
        if (r.roots[i].omega_rad_s > 0.0)
            CHECK_NEAR(r.roots[i].period_s * r.roots[i].frequency_hz, 1.0, 1e-12);
        /* every root is one: det Delta vanishes there */
        const double complex z = cplx(r.roots[i].s_re, r.roots[i].s_im);
        double complex D[9];
        ds_stab_matrix(&sys, z, D);
        const double complex dm = sys.nq == 2 ? D[0] * D[3] - D[1] * D[2] : det3(D);
        double complex dd;
        ds_stab_det(&sys, z, &dd);
        CHECK(cabs(dm) < 1e-8 * cabs(dd) * (1.0 + cabs(z)));
        /* and Delta(s) v = 0 for its mode */
        double complex v[3];
        ds_stab_mode_shape(&sys, &r.roots[i], v);
        double big = 0.0, size = 0.0;
        for (int a = 0; a < sys.nq; a++) {
            double complex row = 0.0;
            for (int b = 0; b < sys.nq; b++) {
                row += D[a * sys.nq + b] * v[b];
                size += cabs(D[a * sys.nq + b]);
            }
            big = fmax(big, cabs(row));
        }
        CHECK(big < 1e-9 * size);
    }
    for (int i = r.n_roots; i < r.n_roots + r.n_extra; i++) CHECK(r.roots[i].s_re < r.sigma_edge);
    CHECK(listed == r.region_count);
    if (r.sigma_edge < 0.0) CHECK(listed_rhp == r.unstable_count);
    int c0 = -1;
    CHECK(ds_stab_count(&sys, 0.0, &c0, NULL) == DS_OK);
    CHECK(c0 == r.unstable_count);
    /* counts at the gaps between the listed roots */
    int right = 0;
    for (int i = 0; i + 1 < r.n_roots; i++) {
        right += multiplicity(&r.roots[i]);
        const double gap = r.roots[i].s_re - r.roots[i + 1].s_re;
        if (gap < 1e-6) continue;
        int c = -1;
        CHECK(ds_stab_count(&sys, r.roots[i + 1].s_re + 0.5 * gap, &c, NULL) == DS_OK);
        CHECK(c == right);
    }
    printf("%s: %d unstable, %d roots right of Re s = %.4g (%d listed)", label, r.unstable_count,
           r.region_count, r.sigma_edge, r.n_roots);
    if (fixed_steps) {
        double worst;
        const int c = fixed_step_count(&sys, r.sigma_edge, 0.02, &worst);
        printf("; fixed steps count %d (largest step %.2f rad)", c, worst);
        CHECK(worst < 1.0);
        CHECK(c == r.region_count);
    }
    printf("\n");
}

/* ---- against simulation ---------------------------------------------------- */

typedef struct trace {
    double *t, *depth; /* bit depth perturbation U_b - U_b0 [m]: no nominal part, full precision */
    int n, cap;
    double V0, t_nonlinear; /* when |dU_b/dt - V_0| first exceeds 1 % of V_0 */
    double first_event;
} trace;

static void on_sample(const ds_sample *s, void *user) {
    trace *tr = user;
    if (tr->n < tr->cap) {
        tr->t[tr->n] = s->t;
        tr->depth[tr->n] = s->bit_depth;
        tr->n++;
    }
    if (!(tr->t_nonlinear < HUGE_VAL) && fabs(s->bit_velocity - tr->V0) > 1e-2 * tr->V0)
        tr->t_nonlinear = s->t;
}

static void on_event(const ds_event *e, void *user) {
    trace *tr = user;
    if (!(tr->first_event < HUGE_VAL)) tr->first_event = e->t;
}

/* Runs s from the nominal solution with the bit's axial velocity kicked by
 * x0 [m/s]; samples the bit depth. */
static int run_kicked(const ds_scenario *s0, double x0, double duration, double step,
                      double sample_rate, trace *tr) {
    ds_scenario s = *s0;
    memset(&s.run.initial, 0, sizeof s.run.initial);
    s.run.initial.bit_velocity = x0;
    s.run.duration = duration;
    s.run.average_from = 0.0;
    s.run.step = step;
    s.run.sample_rate = sample_rate;
    tr->cap = (int)(duration * sample_rate) + 16;
    tr->t = malloc((size_t)tr->cap * sizeof *tr->t);
    tr->depth = malloc((size_t)tr->cap * sizeof *tr->depth);
    tr->n = 0;
    tr->V0 = s.phys.drive.rop;
    tr->t_nonlinear = tr->first_event = HUGE_VAL;
    ds_sim_options opt = {
        .on_sample = on_sample, .sample_user = tr, .on_event = on_event, .event_user = tr};
    ds_sim *sim = NULL;
    ds_error err;
    int rc = ds_sim_create(&s.phys, &s.run, &opt, &sim, &err);
    if (rc == DS_OK) rc = ds_sim_run(sim, &err);
    if (rc < 0) fprintf(stderr, "%s: %s\n", s.name, err.message);
    ds_sim_free(sim);
    return rc;
}

static void trace_free(trace *tr) {
    free(tr->t);
    free(tr->depth);
}

/* Maxima of the bit depth in [t0, t1] (parabola through three samples):
 * least squares of ln(peak) against time gives the growth rate, the mean
 * spacing the frequency.  Returns the number of peaks used. */
static int fit_peaks(const trace *tr, double t0, double t1, double *growth, double *omega,
                     double *log_amp0) {
    double st = 0, sy = 0, stt = 0, sty = 0, first = 0, last = 0;
    int n = 0;
    for (int i = 1; i + 1 < tr->n; i++) {
        const double a = tr->depth[i - 1], b = tr->depth[i], c = tr->depth[i + 1];
        if (!(b > a && b >= c && b > 0.0)) continue;
        const double den = a - 2.0 * b + c, d = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
        const double tp = tr->t[i] + d * (tr->t[i + 1] - tr->t[i]), vp = b - 0.25 * (a - c) * d;
        if (tp < t0 || tp > t1) continue;
        const double y = log(vp);
        st += tp;
        sy += y;
        stt += tp * tp;
        sty += tp * y;
        if (n == 0) first = tp;
        last = tp;
        n++;
    }
    if (n < 3) return n;
    *growth = (n * sty - st * sy) / (n * stt - st * st);
    *log_amp0 = (sy - *growth * st) / n;
    *omega = 2.0 * PI * (n - 1) / (last - first);
    return n;
}

/* The rightmost root against a run kicked by a hair.  The fit starts when
 * the next root's mode has fallen 1000 times behind (ln 1000 over the two
 * growth rates' difference: a mode of a slightly smaller growth rate
 * dominates the start otherwise) and ends when the bit's velocity swing
 * first reaches 1 % of V_0 (past it the nonlinear terms show).  The kick
 * is as small as the run's length needs, down to 1e-14 m/s. */
static void check_against_simulation(const char *label, const char *name, const char *const *sets,
                                     int n_sets) {
    ds_scenario s;
    scenario(name, sets, n_sets, &s);
    ds_stab_result r;
    ds_error err;
    if (ds_stability(&s.phys, s.run.model, NULL, &r, &err) != DS_OK) {
        fprintf(stderr, "%s: %s\n", label, err.message);
        CHECK(0);
        return;
    }
    const ds_stab_root *top = &r.roots[0];
    const double sigma = top->growth_per_s, omega = top->omega_rad_s, T = 2.0 * PI / omega;
    double next = r.roots[1].growth_per_s;
    const double settle = fmax(3.0 * T, log(1e3) / (sigma - next));
    const double window = fmax(20.0 * T, fmin(log(1e3) / fabs(sigma), 250.0 * T));
    const double duration = settle + window;
    double x0 = 1e-9;
    if (sigma > 0.0) x0 = fmax(1e-14, fmin(1e-9, 1e-3 * s.phys.drive.rop * exp(-sigma * duration)));
    const double delay = 2.0 * PI / (s.phys.drive.rotary_speed * s.phys.bit.blades);
    const double step = fmin(fmin(s.run.step, T / 50.0), delay / 8.0);
    trace tr;
    int rc = run_kicked(&s, x0, duration, step, fmin(1.0 / step, 40.0 / T), &tr);
    CHECK(rc == DS_OK);
    double growth = (double)NAN, w = (double)NAN, a0;
    const int peaks = fit_peaks(&tr, settle, fmin(duration, tr.t_nonlinear), &growth, &w, &a0);
    printf("%s: root %.6g 1/s at %.6g rad/s; run (kick %.1e m/s, fit over %d peaks from %.4g s): "
           "%.6g 1/s (%+.2f %%) at %.6g rad/s (%+.3f %%)\n",
           label, sigma, omega, x0, peaks, settle, growth, 100.0 * (growth - sigma) / fabs(sigma),
           w, 100.0 * (w - omega) / omega);
    CHECK(peaks >= 8);
    CHECK_NEAR(growth, sigma, 0.03 * fabs(sigma));
    CHECK_NEAR(w, omega, 0.01 * omega);
    trace_free(&tr);
}

/* The transient: a run kicked by x0 reaches its first switch (the bit
 * stops axially: the start of the stick/slip limit cycle) when the
 * dominant mode's swing of the bit velocity reaches V_0, about
 * ln(V_0 / (c x0)) / growth later, c the share of the kick the mode takes.
 * Two checks: a 100 times smaller kick must come out ln(100)/growth later,
 * within one period of the mode (the switch comes at a trough of the
 * oscillation); and the first switch must come where the linear envelope,
 * fitted on the early run, reaches V_0, within a tolerance stated below. */
static void check_transient(const char *name) {
    ds_scenario s;
    scenario(name, NULL, 0, &s);
    ds_stab_result r;
    CHECK(ds_stability(&s.phys, s.run.model, NULL, &r, NULL) == DS_OK);
    const ds_stab_root *top = &r.roots[0];
    const double sigma = top->growth_per_s, omega = top->omega_rad_s, T = 2.0 * PI / omega;
    const double delay = 2.0 * PI / (s.phys.drive.rotary_speed * s.phys.bit.blades);
    const double step = fmin(fmin(s.run.step, T / 50.0), delay / 8.0);
    /* kicks small enough for 10 periods of linear growth after the next
     * mode has fallen behind (see check_against_simulation) */
    const double settle = fmax(3.0 * T, log(1e3) / (sigma - r.roots[1].growth_per_s));
    const double big =
        fmax(1e-12, fmin(1e-9, 1e-2 * s.phys.drive.rop * exp(-sigma * (settle + 10.0 * T))));
    const double kicks[2] = {big, big / 100.0};
    double first[2], predicted = (double)NAN;
    for (int k = 0; k < 2; k++) {
        trace tr;
        const double duration = log(s.phys.drive.rop / kicks[k]) / sigma + 20.0 * T;
        CHECK(run_kicked(&s, kicks[k], duration, step, fmin(1.0 / step, 40.0 / T), &tr) >= 0);
        first[k] = tr.first_event;
        if (k == 1) {
            /* the envelope of the bit velocity: |s| / t* times that of the depth */
            double g, w, a0;
            CHECK(fit_peaks(&tr, settle, tr.t_nonlinear, &g, &w, &a0) >= 8);
            const double speed = hypot(sigma, omega);
            predicted = (log(s.phys.drive.rop) - (a0 + log(speed))) / g;
        }
        trace_free(&tr);
    }
    const double later = log(100.0) / sigma;
    printf("%s: first switch at %.4f s (kick %.1e m/s), %.4f s (%.1e m/s): %.4f s later, "
           "ln(100)/growth = %.4f s, period %.4f s; the linear envelope of the second run "
           "reaches V_0 at %.4f s (the switch %+.1f %% later)\n",
           name, first[0], kicks[0], first[1], kicks[1], first[1] - first[0], later, T, predicted,
           100.0 * (first[1] - predicted) / predicted);
    CHECK(isfinite(first[0]) && isfinite(first[1]));
    CHECK_NEAR(first[1] - first[0], later, T);
    /* the switch comes at a trough, within a period after the envelope
     * reaches V_0; the nonlinear terms, which slow the swing near V_0,
     * may delay it a little more: 3 % of the transient is allowed */
    CHECK(first[1] >= predicted - T);
    CHECK(first[1] <= 1.03 * predicted + T);
}

/* ---- extremes, continuation, maps ------------------------------------------ */

/* A very slow or fast rotary speed, a small or large ROP, a very soft or
 * stiff tool, no damping: verified roots, or a clean error. */
static void check_extremes(void) {
    ds_scenario base;
    scenario("ast_50", NULL, 0, &base);
    const struct {
        double rpm, ft_per_hr, kb, damping;
    } cases[] = {
        {3, 20, 9.5e5, 1},   {5, 20, 9.5e5, 1},   {300, 20, 9.5e5, 1}, {600, 20, 9.5e5, 1},
        {50, 0.5, 9.5e5, 1}, {50, 200, 9.5e5, 1}, {50, 20, 1e4, 1},    {50, 20, 1e9, 1},
        {5, 20, 1e9, 1},     {5, 20, 1e4, 1},     {300, 200, 1e9, 1},  {3, 0.5, 1e9, 1},
        {50, 20, 9.5e5, 0},  {150, 40, 1e4, 0},
    };
    int ok = 0, clean = 0;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int model = 0; model < 2; model++) {
            if (model == DS_MODEL_BENCHMARK && cases[c].kb != 9.5e5) continue;
            ds_physical_params p = base.phys;
            p.drive.rotary_speed = cases[c].rpm * RPM;
            p.drive.rop = cases[c].ft_per_hr * FT_PER_HR;
            p.tool.spring_stiffness = cases[c].kb;
            p.string.axial_damping *= cases[c].damping;
            p.tool.damping *= cases[c].damping;
            char label[128];
            snprintf(label, sizeof label, "%s, %g rev/min, %g ft/hr, K_b %g N/m%s",
                     model ? "tool" : "benchmark", cases[c].rpm, cases[c].ft_per_hr, cases[c].kb,
                     cases[c].damping != 0.0 ? "" : ", undamped");
            ds_stab_result r;
            ds_error err;
            ds_error_clear(&err);
            const int rc = ds_stability(&p, (ds_model_kind)model, NULL, &r, &err);
            CHECK(rc == DS_OK || (rc == DS_ERR_NUMERIC && err.message[0] != '\0'));
            if (rc == DS_OK) {
                ok++;
                check_counts(label, &p, (ds_model_kind)model, 0);
            } else {
                clean++;
                printf("%s: %s\n", label, err.message);
            }
        }
    printf("extremes: %d resolved, %d clean errors\n", ok, clean);
    /* parameters outside their range are refused, not solved */
    ds_physical_params p = base.phys;
    p.drive.rotary_speed = 0.0;
    ds_stab_result r;
    ds_error err;
    CHECK(ds_stability(&p, DS_MODEL_TOOL, NULL, &r, &err) == DS_ERR_RANGE);
    p = base.phys;
    p.drive.rop = (double)NAN;
    CHECK(ds_stability(&p, DS_MODEL_BENCHMARK, NULL, &r, &err) == DS_ERR_RANGE);
}

/* Continuation from a neighbour gives the roots a fresh solve gives. */
static void check_continuation(void) {
    ds_scenario s;
    scenario("ast_50", NULL, 0, &s);
    ds_stab_result a, b, c;
    CHECK(ds_stability(&s.phys, DS_MODEL_TOOL, NULL, &a, NULL) == DS_OK);
    s.phys.drive.rotary_speed = 52.0 * RPM;
    s.phys.drive.rop = 21.0 * FT_PER_HR;
    CHECK(ds_stability(&s.phys, DS_MODEL_TOOL, &a, &b, NULL) == DS_OK);
    CHECK(ds_stability(&s.phys, DS_MODEL_TOOL, NULL, &c, NULL) == DS_OK);
    CHECK(b.continued == 1);
    CHECK(c.continued == 0);
    CHECK(b.n_roots == c.n_roots && b.unstable_count == c.unstable_count);
    for (int i = 0; i < b.n_roots && i < c.n_roots; i++) {
        CHECK_NEAR(b.roots[i].s_re, c.roots[i].s_re, 1e-9 * (1.0 + fabs(c.roots[i].s_re)));
        CHECK_NEAR(b.roots[i].s_im, c.roots[i].s_im, 1e-9 * (1.0 + c.roots[i].s_im));
        CHECK(b.roots[i].mode == c.roots[i].mode);
    }
}

typedef struct map_axes {
    double rpm0, drpm, v0, dv;
} map_axes;

static void map_point(int i, int j, ds_physical_params *p, void *user) {
    const map_axes *m = user;
    p->drive.rop = (m->v0 + m->dv * i) * FT_PER_HR;
    p->drive.rotary_speed = (m->rpm0 + m->drpm * j) * RPM;
}

/* A map is the same on one thread and on two, and each point is what a
 * fresh solve of that point gives. */
static void check_map(void) {
    ds_scenario s;
    scenario("ast_50", NULL, 0, &s);
    enum { NI = 6, NJ = 9 };
    map_axes axes = {45.0, 1.2, 15.0, 0.35}; /* the bench's steps */
    ds_stab_cell one[NI * NJ], two[NI * NJ];
    int failed = -1;
    ds_error err;
    CHECK(ds_stab_grid(&s.phys, DS_MODEL_TOOL, NI, NJ, map_point, &axes, 1, one, &failed, &err) ==
          DS_OK);
    CHECK(failed == 0);
    CHECK(ds_stab_grid(&s.phys, DS_MODEL_TOOL, NI, NJ, map_point, &axes, 2, two, &failed, &err) ==
          DS_OK);
    CHECK(failed == 0);
    CHECK(memcmp(one, two, sizeof one) == 0);
    int continued = 0;
    for (int i = 0; i < NI; i++)
        for (int j = 0; j < NJ; j++) {
            ds_physical_params p = s.phys;
            map_point(i, j, &p, &axes);
            ds_stab_result r;
            CHECK(ds_stability(&p, DS_MODEL_TOOL, NULL, &r, NULL) == DS_OK);
            const ds_stab_cell *c = &one[i * NJ + j];
            CHECK(c->status == DS_OK);
            CHECK(c->unstable_count == r.unstable_count);
            CHECK_NEAR(c->growth_per_s, r.roots[0].growth_per_s,
                       1e-9 * (1.0 + fabs(r.roots[0].growth_per_s)));
            CHECK_NEAR(c->omega_rad_s, r.roots[0].omega_rad_s,
                       1e-9 * (1.0 + r.roots[0].omega_rad_s));
            continued += c->continued;
        }
    printf("map %dx%d: %d of %d points by continuation, identical on 1 and 2 threads\n", NI, NJ,
           continued, NI * NJ);
    CHECK(continued == NI * NJ - 1); /* all but the first point */
}

int main(void) {
    const char *src = getenv("DS_SOURCE_DIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/configs/paper.ini", src ? src : ".");
    ds_error err;
    if (ds_config_load(path, &paper, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    const char *scenarios[4] = {"bm_50", "ast_50", "bm_120", "ast_120"};

    check_eigenvalues();
    /* the characteristic function */
    check_benchmark_closed_form("bm_50", "bm_50", NULL, 0);
    check_benchmark_closed_form("bm_120", "bm_120", NULL, 0);
    {
        const char *sets[] = {"drive.rotary_speed=7rpm", "drive.rop=3ft/hr"};
        check_benchmark_closed_form("bm_50 at 7 rev/min, 3 ft/hr", "bm_50", sets, 2);
    }
    check_tool_matrix("ast_50");
    check_tool_matrix("ast_120");

    /* counting, the four scenarios */
    for (int k = 0; k < 4; k++) {
        ds_scenario s;
        scenario(scenarios[k], NULL, 0, &s);
        check_counts(scenarios[k], &s.phys, s.run.model, 1);
    }

    /* against simulation: the four scenarios and points around them */
    for (int k = 0; k < 4; k++) check_against_simulation(scenarios[k], scenarios[k], NULL, 0);
    {
        /* map points where the rightmost root leads the next by enough to
         * dominate before the nonlinear terms do (where two roots grow
         * nearly alike, e.g. the tool at 30 and 80 rev/min, a kicked run
         * shows both at once throughout its linear stretch) */
        const char *p1[] = {"drive.rotary_speed=30rpm", "drive.rop=5ft/hr"};
        check_against_simulation("benchmark, 30 rev/min, 5 ft/hr", "bm_50", p1, 2);
        const char *p2[] = {"drive.rotary_speed=90rpm", "drive.rop=35ft/hr"};
        check_against_simulation("benchmark, 90 rev/min, 35 ft/hr", "bm_50", p2, 2);
        const char *p3[] = {"drive.rotary_speed=150rpm", "drive.rop=35ft/hr"};
        check_against_simulation("benchmark, 150 rev/min, 35 ft/hr", "bm_50", p3, 2);
        const char *p4[] = {"drive.rotary_speed=90rpm", "drive.rop=5ft/hr"};
        check_against_simulation("tool, 90 rev/min, 5 ft/hr", "ast_50", p4, 2);
        const char *p5[] = {"drive.rotary_speed=130rpm", "drive.rop=35ft/hr"};
        check_against_simulation("tool, 130 rev/min, 35 ft/hr", "ast_50", p5, 2);
        /* a stable point: the kick decays as the rightmost root says */
        const char *p6[] = {"drive.rotary_speed=300rpm", "run.step=1ms"};
        check_against_simulation("tool, 300 rev/min, 20 ft/hr (stable)", "ast_50", p6, 2);
    }
    check_transient("bm_50");
    check_transient("ast_50");

    check_extremes();
    check_continuation();
    check_map();

    ds_config_free(paper);
    return ds_test_finish();
}
