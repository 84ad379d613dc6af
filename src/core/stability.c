/* ds_stability: characteristic roots of the linearised drilling regime.
 *
 * How no root is missed (docs/stability.md has the derivation):
 *  1. A bound.  For Re s >= x, |e^{-s tau}| <= W = e^{-x tau}, so
 *     |det Delta(s)| >= |p_n| |s|^n - sum_k (|p_k| + W |q_k|) |s|^k, which is
 *     positive beyond the one positive root rho(x) of the right-hand side
 *     (Cauchy's bound): every root with Re s >= x has |s| <= rho(x).
 *  2. A count.  The rectangle [x, X] x [-Y, Y] with X, Y > rho(x) then
 *     encloses every root right of x; det Delta is real on the real axis, so
 *     the upper half of the contour carries half of the winding, and the
 *     count is (change of arg along it) / pi.  The arg is followed by steps
 *     whose change must agree with the trapezoidal integral of the
 *     logarithmic derivative f'/f: a step that jumps over a nearby root (or
 *     a fast turn of the exponential) fails that test and is halved.
 *  3. Candidates: continuation from a neighbour's roots, else the
 *     eigenvalues of a Chebyshev collocation of the delay equation's
 *     generator (only the helical coordinate z = c^T q is delayed, so the
 *     collocation needs the history of that one scalar: the matrix has
 *     2 nq + N rows, not 2 nq (N + 1)) together with one guess per branch
 *     of the logarithm in s tau = Log(-Q/P) + 2 pi i k (long delays).
 *  4. Refinement: Newton on det Delta, then a winding number of one on a
 *     small circle round the result certifies a simple root there.
 *  5. Verification: the region's edge is put midway in the widest gap
 *     between the real parts after the 5th (or later) root, and the count
 *     right of it, and right of Re s = 0, must equal the certified roots
 *     found there.  If not, more candidates (a finer collocation, branches
 *     offset by half); if that fails too, an error. */
#define _POSIX_C_SOURCE 200809L
#include "ds_stability.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_batch.h"
#include "ds_constants.h"
#include "linalg.h"
#include "model.h"

/* x + i y (glibc's CMPLX is GCC-only; C11 lays a complex out as double[2]) */
static inline double complex cplx(double x, double y) {
    const union {
        double part[2];
        double complex z;
    } u = {.part = {x, y}};
    return u.z;
}
/* Complex arithmetic of the hot loops written out: C's * and / on complex
 * operands guard against infinities and overflow (a library call for /),
 * which the values here (|s| < 1e4, degree 6) never come near. */
static inline double norm2(double complex z) { return creal(z) * creal(z) + cimag(z) * cimag(z); }
static inline double mag(double complex z) { return sqrt(norm2(z)); }
static inline double complex mul(double complex a, double complex b) {
    return cplx(creal(a) * creal(b) - cimag(a) * cimag(b),
                creal(a) * cimag(b) + cimag(a) * creal(b));
}
static inline double complex quot(double complex a, double complex b) {
    return mul(a, conj(b)) / norm2(b);
}
/* e^{-s tau} */
static inline double complex delay_factor(double complex s, double tau) {
    const double m = exp(-creal(s) * tau), y = cimag(s) * tau;
    return cplx(m * cos(y), -m * sin(y));
}

const char *ds_stab_mode_name(ds_stab_mode m) {
    switch (m) {
    case DS_STAB_AXIAL_STRING: return "axial string";
    case DS_STAB_TORSIONAL_STRING: return "torsional string";
    case DS_STAB_TOOL_SPRING: return "bit on the tool spring";
    }
    return "unknown";
}

/* ---- the characteristic function ------------------------------------------ */

enum { POLY_MAX = 7 }; /* coefficients of a polynomial of degree 6 */

typedef struct poly {
    double c[POLY_MAX]; /* c[k] multiplies s^k */
} poly;

static poly poly_mul(poly a, poly b) {
    poly out = {{0}};
    for (int i = 0; i < POLY_MAX; i++)
        for (int j = 0; i + j < POLY_MAX; j++) out.c[i + j] += a.c[i] * b.c[j];
    return out;
}

static poly poly_axpy(double a, poly x, poly y) {
    for (int k = 0; k < POLY_MAX; k++) y.c[k] += a * x.c[k];
    return y;
}

static poly poly_scale(double a, poly x) {
    for (int k = 0; k < POLY_MAX; k++) x.c[k] *= a;
    return x;
}

/* 2x2 determinant of polynomial entries */
static poly poly_det2(poly a, poly b, poly c, poly d) {
    return poly_axpy(-1.0, poly_mul(b, c), poly_mul(a, d));
}

/* The (j, i) cofactor of an n x n polynomial matrix (n = 2 or 3): the (i, j)
 * entry of its adjugate. */
static poly poly_adjugate(const poly *a, int n, int i, int j) {
    if (n == 2) {
        poly e = a[(1 - j) * 2 + (1 - i)];
        return (i == j) ? e : poly_scale(-1.0, e);
    }
    int r[2], c[2];
    for (int k = 0, m = 0; k < 3; k++)
        if (k != j) r[m++] = k;
    for (int k = 0, m = 0; k < 3; k++)
        if (k != i) c[m++] = k;
    poly minor =
        poly_det2(a[r[0] * 3 + c[0]], a[r[0] * 3 + c[1]], a[r[1] * 3 + c[0]], a[r[1] * 3 + c[1]]);
    return ((i + j) % 2 == 0) ? minor : poly_scale(-1.0, minor);
}

/* P = det Delta_0 and Q = -c^T adj(Delta_0) r with Delta_0(s) = M s^2 + D s +
 * K + r c^T, by the matrix determinant lemma (exact for a rank-one term):
 * det(Delta_0 - w r c^T) = det Delta_0 - w c^T adj(Delta_0) r. */
static void characteristic_polynomials(ds_stab_system *sys) {
    const int n = sys->nq;
    poly a[9];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            poly e = {{0}};
            e.c[0] = sys->K[i * n + j] + sys->r[i] * sys->c[j];
            e.c[1] = sys->D[i * n + j];
            e.c[2] = sys->M[i * n + j];
            a[i * n + j] = e;
        }
    poly P = {{0}}, Q = {{0}};
    for (int j = 0; j < n; j++) /* expansion along the first row */
        P = poly_axpy(1.0, poly_mul(a[j], poly_adjugate(a, n, j, 0)), P);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (sys->c[i] != 0.0 && sys->r[j] != 0.0)
                Q = poly_axpy(-sys->c[i] * sys->r[j], poly_adjugate(a, n, i, j), Q);
    memcpy(sys->P, P.c, sizeof sys->P);
    memcpy(sys->Q, Q.c, sizeof sys->Q);
}

int ds_stab_system_init(ds_stab_system *sys, const ds_physical_params *p, ds_model_kind kind,
                        ds_error *err) {
    memset(sys, 0, sizeof *sys);
    ds_run_settings run;
    ds_run_defaults(&run);
    run.model = kind;
    /* the parameters are checked, not a run: a step short enough for any
     * delay, as the linear analysis integrates nothing */
    if (p->drive.rotary_speed > 0.0 && p->bit.blades > 0)
        run.step = DS_TWO_PI / ((double)p->bit.blades * p->drive.rotary_speed) / 16.0;
    int rc = ds_params_check(p, &run, err);
    if (rc != DS_OK) return rc;
    ds_groups g;
    ds_groups_compute(p, &g);
    ds_model m;
    rc = ds_model_build(&m, &g, kind, 1, err);
    if (rc != DS_OK) return rc;

    const int nq = m.nq, nx = m.nx;
    sys->kind = kind;
    sys->nq = nq;
    sys->degree = 2 * nq;
    sys->tau = g.tau_n0;
    sys->t_star = g.t_star;
    memcpy(sys->M, m.mass, sizeof sys->M);
    memcpy(sys->D, m.damp, sizeof sys->D);
    memcpy(sys->K, m.stiff, sizeof sys->K);
    memcpy(sys->r, m.rock, sizeof sys->r);
    memcpy(sys->c, m.cz, sizeof sys->c);
    characteristic_polynomials(sys);
    if (!(fabs(sys->P[sys->degree]) > 0.0) || !isfinite(sys->P[sys->degree]))
        return ds_error_set(err, DS_ERR_NUMERIC, "stability: singular mass matrix");
    for (int k = 0; k < POLY_MAX; k++)
        if (!isfinite(sys->P[k]) || !isfinite(sys->Q[k]))
            return ds_error_set(err, DS_ERR_NUMERIC,
                                "stability: the characteristic function overflows");

    /* the drilling regime's state-space form is the same system divided by
     * the mass matrix; its input b multiplies zhat = c^T q(tau - tau_n0) */
    const ds_regime_system *dr = &m.regime[DS_REGIME_DRILLING];
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) sys->A0[i * nx + j] = dr->A[i * nx + j];
        sys->b[i] = dr->b[i];
    }

    sys->mass_axial = p->string.mass;
    sys->stiff_axial = p->string.axial_stiffness;
    sys->inertia = p->string.inertia;
    sys->stiff_torsion = p->string.torsional_stiffness;
    sys->mass_bit = p->tool.lower_mass;
    sys->inertia_bit = p->tool.lower_inertia;
    sys->stiff_tool = p->tool.spring_stiffness;
    sys->L_star = g.L_star;
    sys->v0 = g.v0;
    sys->omega0 = g.omega0;
    sys->alpha = g.alpha;
    return DS_OK;
}

void ds_stab_matrix(const ds_stab_system *sys, double complex s, double complex *delta) {
    const int n = sys->nq;
    const double complex e = 1.0 - cexp(-s * sys->tau);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            const int k = i * n + j;
            delta[k] = (sys->M[k] * s + sys->D[k]) * s + sys->K[k] + e * sys->r[i] * sys->c[j];
        }
}

/* Horner with the derivative, for real coefficients */
static inline double complex horner(const double *c, int degree, double complex s,
                                    double complex *d) {
    const double x = creal(s), y = cimag(s);
    double vr = c[degree], vi = 0.0, dr = 0.0, di = 0.0;
    for (int k = degree - 1; k >= 0; k--) {
        const double tr = dr * x - di * y + vr, ti = dr * y + di * x + vi;
        dr = tr;
        di = ti;
        const double ur = vr * x - vi * y + c[k], ui = vr * y + vi * x;
        vr = ur;
        vi = ui;
    }
    *d = cplx(dr, di);
    return cplx(vr, vi);
}

double complex ds_stab_det(const ds_stab_system *sys, double complex s, double complex *deriv) {
    const double complex w = delay_factor(s, sys->tau);
    double complex dp, dq;
    const double complex p = horner(sys->P, sys->degree, s, &dp);
    const double complex q = horner(sys->Q, sys->degree - 2, s, &dq);
    if (deriv) *deriv = dp + mul(dq - sys->tau * q, w);
    return p + mul(q, w);
}

/* Sum of the terms' moduli: the scale against which |det Delta(s)| is small. */
static double det_scale(const ds_stab_system *sys, double complex s) {
    const double a = mag(s), w = exp(-creal(s) * sys->tau);
    double p = 0.0, q = 0.0;
    for (int k = sys->degree; k >= 0; k--) p = p * a + fabs(sys->P[k]);
    for (int k = sys->degree - 2; k >= 0; k--) q = q * a + fabs(sys->Q[k]);
    return p + w * q;
}

/* Cauchy's bound: every root with Re s >= x has |s| <= rho(x). */
static double root_bound(const ds_stab_system *sys, double x) {
    const int n = sys->degree;
    const double w = exp(-x * sys->tau), lead = fabs(sys->P[n]);
    /* with u = 1/|s|: g(u) = sum_k a_k u^(n-k), a_k the lower coefficients'
     * bound over the lead; g increases from g(0) = 0, and rho = 1/u where
     * g(u) = 1 */
    double a[POLY_MAX];
    for (int k = 0; k < n; k++)
        a[k] = (fabs(sys->P[k]) + (k <= n - 2 ? w * fabs(sys->Q[k]) : 0.0)) / lead;
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 2100; it++) { /* hi overflows to inf at the latest */
        double g = 0.0;
        for (int k = 0; k < n; k++) g = (g + a[k]) * hi;
        if (g >= 1.0) break;
        lo = hi;
        hi *= 2.0;
    }
    for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; it++) {
        const double mid = 0.5 * (lo + hi);
        double g = 0.0;
        for (int k = 0; k < n; k++) g = (g + a[k]) * mid;
        if (g >= 1.0)
            hi = mid;
        else
            lo = mid;
    }
    return 1.0 / lo;
}

/* ---- the argument principle ------------------------------------------------ */

typedef struct sample {
    double complex f, L; /* det Delta and its logarithmic derivative */
} sample;

static int evaluate(const ds_stab_system *sys, double complex s, sample *o, long *evals) {
    double complex df;
    (*evals)++;
    o->f = ds_stab_det(sys, s, &df);
    const double f2 = norm2(o->f);
    if (!(f2 > 0.0) || !isfinite(f2) || !isfinite(norm2(df))) return -1;
    o->L = mul(df, conj(o->f)) / f2;
    return 0;
}

/* Tolerances of one step of the arg: its change (rad), and its disagreement
 * with the trapezoidal integral of f'/f.  A root at distance d from the
 * path bends the integrand on the scale d, so steps shrink to ~d near it. */
static const double STEP_ARG = 1.0, STEP_TOL = 0.05;
/* a segment never needs this many: the bound on a run-away refinement */
enum { MAX_STEPS = 1000000 };

/* Change of arg det Delta along the segment a -> b. */
static int arg_change(const ds_stab_system *sys, double complex a, double complex b, double *darg,
                      long *evals) {
    const double complex d = b - a;
    const double len = mag(d);
    sample s0, s1;
    if (evaluate(sys, a, &s0, evals) != 0) return -1;
    double t = 0.0, total = 0.0;
    /* first step: a tenth of the distance to the origin or of a turn of
     * the exponential, whichever is shorter; then the error sets it */
    double h = fmin(1.0, fmin(0.1 * (1.0 + mag(a)), 0.5 / sys->tau) / len);
    for (long steps = 0; t < 1.0; steps++) {
        if (steps > MAX_STEPS) return -2;
        const double t1 = fmin(1.0, t + h), dt = t1 - t;
        if (evaluate(sys, a + t1 * d, &s1, evals) != 0) return -1;
        const double complex ratio = mul(s1.f, conj(s0.f)); /* f1/f0 times |f0|^2 */
        const double complex dlog =
            cplx(0.5 * log(norm2(s1.f) / norm2(s0.f)), atan2(cimag(ratio), creal(ratio)));
        const double complex trap = 0.5 * dt * mul(d, s0.L + s1.L);
        const double e = mag(dlog - trap);
        if (fabs(cimag(dlog)) <= STEP_ARG && e <= STEP_TOL) {
            total += cimag(dlog);
            t = t1;
            s0 = s1;
            h = dt * fmin(2.0, 0.8 * cbrt(STEP_TOL / fmax(e, 1e-300)));
        } else {
            h = 0.5 * dt;
            if (h * len < 1e-13 * (1.0 + mag(a + t * d))) return -1;
        }
    }
    *darg = total;
    return 0;
}

/* Counts roots right of x_lo and of x_hi (x_lo <= x_hi), pairs as two. */
static int count_two(const ds_stab_system *sys, double x_lo, double x_hi, int *n_lo, int *n_hi,
                     long *evals, ds_error *err) {
    const double rho = root_bound(sys, x_lo);
    const double X = fmax(1.1 * rho + 1.0, x_hi + 1.0), Y = 1.1 * rho + 1.0;
    double right, top_hi, top_lo = 0.0, v_hi, v_lo = 0.0;
    /* the upper halves of the two rectangles [x_hi, X] and [x_lo, X] x [-Y, Y],
     * counter-clockwise, in pieces that the two share */
    int bad = arg_change(sys, X, cplx(X, Y), &right, evals);
    if (!bad) bad = arg_change(sys, cplx(X, Y), cplx(x_hi, Y), &top_hi, evals);
    if (!bad) bad = arg_change(sys, cplx(x_hi, Y), x_hi, &v_hi, evals);
    if (!bad && x_lo < x_hi) bad = arg_change(sys, cplx(x_hi, Y), cplx(x_lo, Y), &top_lo, evals);
    if (!bad && x_lo < x_hi) bad = arg_change(sys, cplx(x_lo, Y), x_lo, &v_lo, evals);
    if (bad == -2)
        return ds_error_set(err, DS_ERR_NUMERIC,
                            "stability: the counting contour needs more than %d samples a side",
                            MAX_STEPS);
    if (bad)
        return ds_error_set(err, DS_ERR_NUMERIC,
                            "stability: a root lies on the counting contour Re s = %.6g or %.6g "
                            "(within rounding): the count is undefined there",
                            x_lo, x_hi);
    const double c_hi = (right + top_hi + v_hi) / DS_PI;
    const double c_lo = x_lo < x_hi ? (right + top_hi + top_lo + v_lo) / DS_PI : c_hi;
    if (fabs(c_hi - nearbyint(c_hi)) > 0.1 || fabs(c_lo - nearbyint(c_lo)) > 0.1)
        return ds_error_set(err, DS_ERR_NUMERIC,
                            "stability: the argument principle gives no whole count (%.3f, %.3f)",
                            c_lo, c_hi);
    *n_lo = (int)nearbyint(c_lo);
    *n_hi = (int)nearbyint(c_hi);
    return DS_OK;
}

int ds_stab_count(const ds_stab_system *sys, double sigma, int *count, ds_error *err) {
    long evals = 0;
    int dummy;
    return count_two(sys, sigma, sigma, count, &dummy, &evals, err);
}

/* ---- refinement ------------------------------------------------------------ */

typedef struct root {
    double complex s; /* Im s >= 0 */
    double residual;
} root;

/* Winding number of det Delta round the circle |z - s| = radius. */
static int winding(const ds_stab_system *sys, double complex s, double radius, long *evals) {
    enum { POINTS = 8 }; /* a simple root turns the arg by pi/4 a step; pi/2 is refused */
    sample first, prev, cur;
    if (evaluate(sys, s + radius, &first, evals) != 0) return -1;
    prev = first;
    double total = 0.0;
    for (int k = 1; k <= POINTS; k++) {
        if (k < POINTS) {
            if (evaluate(sys,
                         s + radius *
                                 cplx(cos(2.0 * DS_PI * k / POINTS), sin(2.0 * DS_PI * k / POINTS)),
                         &cur, evals) != 0)
                return -1;
        } else {
            cur = first;
        }
        const double complex ratio = mul(cur.f, conj(prev.f));
        const double d = atan2(cimag(ratio), creal(ratio));
        if (fabs(d) > 0.5 * DS_PI) return -1; /* too coarse to follow: not certified */
        total += d;
        prev = cur;
    }
    return (int)nearbyint(total / (2.0 * DS_PI));
}

/* Newton from s0; on success *out is a certified simple root (Im >= 0). */
static int refine(const ds_stab_system *sys, double complex s0, double limit, root *out,
                  long *evals) {
    double complex s = s0;
    double last = HUGE_VAL, before = HUGE_VAL;
    int converged = 0;
    for (int it = 0; it < 60 && !converged; it++) {
        double complex df;
        (*evals)++;
        const double complex f = ds_stab_det(sys, s, &df);
        const double df2 = norm2(df);
        if (!isfinite(norm2(f)) || !(df2 > 0.0) || !isfinite(df2)) return -1;
        double complex step = mul(f, conj(df)) / df2;
        /* a step longer than the distance to the origin only jumps about */
        const double cap = 0.5 * (1.0 + mag(s));
        if (mag(step) > cap) step *= cap / mag(step);
        s -= step;
        if (mag(s) > limit) return -1;
        before = last;
        last = mag(step);
        /* converged, or down at the rounding floor (no longer quadratic) */
        const double size = 1.0 + mag(s);
        converged = last <= 1e-13 * size || (last <= 1e-9 * size && last > 0.5 * before);
    }
    if (!(last <= 1e-9 * (1.0 + cabs(s)))) return -1;
    if (fabs(cimag(s)) <= 1e-8 * (1.0 + cabs(s))) {
        /* det Delta is real on the real axis: a real root is found there */
        double x = creal(s), dx = HUGE_VAL;
        for (int it = 0; it < 20 && fabs(dx) > 1e-15 * (1.0 + fabs(x)); it++) {
            double complex df;
            (*evals)++;
            const double f = creal(ds_stab_det(sys, x, &df));
            if (!(fabs(creal(df)) > 0.0)) break;
            dx = f / creal(df);
            x -= dx;
        }
        if (fabs(dx) <= 1e-9 * (1.0 + fabs(x))) s = x;
    }
    if (cimag(s) < 0.0) s = conj(s);
    /* a root of multiplicity one inside a circle small against its distance
     * to the others (relative 1e-6; 1e-9 if two roots are that close) */
    const double r6 = 1e-6 * (1.0 + cabs(s));
    if (winding(sys, s, r6, evals) != 1 && winding(sys, s, 1e-3 * r6, evals) != 1) return -1;
    out->s = s;
    out->residual = cabs(ds_stab_det(sys, s, NULL)) / det_scale(sys, s);
    return 0;
}

/* The roots found so far; when full, a new root replaces the leftmost one
 * if it lies further right (the rightmost are what a result needs). */
enum { SET_CAPACITY = 256 };
typedef struct root_set {
    root r[SET_CAPACITY];
    int n;
} root_set;

static void add_root(root_set *set, root r) {
    int leftmost = 0;
    for (int i = 0; i < set->n; i++) {
        if (cabs(set->r[i].s - r.s) <= 1e-7 * (1.0 + cabs(r.s))) return;
        if (creal(set->r[i].s) < creal(set->r[leftmost].s)) leftmost = i;
    }
    if (set->n < SET_CAPACITY)
        set->r[set->n++] = r;
    else if (creal(r.s) > creal(set->r[leftmost].s))
        set->r[leftmost] = r;
}

static int by_growth(const void *a, const void *b) {
    const root *x = a, *y = b;
    if (creal(x->s) != creal(y->s)) return creal(x->s) > creal(y->s) ? -1 : 1;
    return cimag(x->s) < cimag(y->s) ? -1 : (cimag(x->s) > cimag(y->s));
}

/* roots counted by the argument principle: a complex pair is two */
static int multiplicity(const root *r) { return cimag(r->s) > 0.0 ? 2 : 1; }

/* ---- candidates from the collocated generator ------------------------------ */

/* Chebyshev differentiation matrix on x_j = cos(j pi / N), j = 0..N
 * (Trefethen, Spectral Methods in MATLAB), the differences written with
 * sines so that nodes near +-1 lose no digits. */
static void chebyshev_matrix(int N, double *Dm) {
    const int n1 = N + 1;
    for (int i = 0; i <= N; i++) {
        double sum = 0.0;
        for (int j = 0; j <= N; j++) {
            if (i == j) continue;
            const double ci = (i == 0 || i == N) ? 2.0 : 1.0, cj = (j == 0 || j == N) ? 2.0 : 1.0;
            const double sign = ((i + j) % 2 == 0) ? 1.0 : -1.0;
            const double diff =
                -2.0 * sin(DS_PI * (i + j) / (2.0 * N)) * sin(DS_PI * (i - j) / (2.0 * N));
            Dm[i * n1 + j] = ci / cj * sign / diff;
            sum += Dm[i * n1 + j];
        }
        Dm[i * n1 + i] = -sum;
    }
}

/* Eigenvalues of the generator of X' = A0 X + b z(tau - tau_n0), z = c^T q,
 * collocated on the history of z at the N Chebyshev nodes theta_j =
 * tau (x_j - 1)/2 of [-tau, 0) (theta_0 = 0 is z of the current state):
 *
 *     [ A0                      b e_N^T          ]
 *     [ (2/tau) D[1:N,0] c^T    (2/tau) D[1:N,1:N] ]
 *
 * Candidates with Im >= 0, sorted by real part, rightmost first. */
static int spectral_candidates(const ds_stab_system *sys, int N, double complex *cand, int cap,
                               int *n_cand) {
    const int nx = 2 * sys->nq, m = nx + N, n1 = N + 1;
    double *G = calloc((size_t)(m * m + n1 * n1 + 2 * m), sizeof *G);
    if (!G) return DS_ERR_NOMEM;
    double *Dm = G + m * m, *wr = Dm + n1 * n1, *wi = wr + m;
    chebyshev_matrix(N, Dm);
    const double scale = 2.0 / sys->tau;
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) G[i * m + j] = sys->A0[i * nx + j];
        G[i * m + nx + N - 1] = sys->b[i];
    }
    for (int i = 1; i <= N; i++) {
        double *row = G + (nx + i - 1) * m;
        for (int j = 0; j < sys->nq; j++) row[j] = scale * Dm[i * n1] * sys->c[j];
        for (int j = 1; j <= N; j++) row[nx + j - 1] = scale * Dm[i * n1 + j];
    }
    int rc = ds_la_eigenvalues(m, G, wr, wi);
    int n = 0;
    if (rc == 0) {
        for (int k = 0; k < m; k++) {
            if (wi[k] < 0.0) continue;
            const double complex z = cplx(wr[k], wi[k]);
            /* sorted insertion, rightmost first, at most cap kept */
            int pos = n < cap ? n : cap;
            while (pos > 0 && creal(cand[pos - 1]) < wr[k]) pos--;
            if (pos >= cap) continue;
            int last = n < cap ? n : cap - 1;
            for (int q = last; q > pos; q--) cand[q] = cand[q - 1];
            cand[pos] = z;
            if (n < cap) n++;
        }
    }
    free(G);
    *n_cand = n;
    return rc == 0 ? DS_OK : DS_ERR_NUMERIC;
}

/* ---- candidates from the branches of the logarithm ----------------------
 * A root satisfies e^{-s tau} = -P(s)/Q(s), i.e. s tau = Log(-Q/P) + 2 pi i k
 * for some integer k: near the imaginary axis, on branch k, s is close to
 * i omega_k + ln|Q/P|(i omega_k) / tau with omega_k tau ~ 2 pi k.  The
 * longer the delay, the better (Lichtner, Wolfrum and Yanchuk 2011, the
 * "pseudo-continuous spectrum"), which is where the collocation would need
 * many points: at a few rev/min the rightmost roots can sit at |s| tau in
 * the hundreds.  A few fixed-point steps of that relation give a guess per
 * branch; Newton on det Delta finishes. */
static int branch_candidates(const ds_stab_system *sys, double ymax, double offset,
                             double complex *cand, int cap) {
    const double tau = sys->tau;
    int n = 0;
    for (int k = 0; n < cap && 2.0 * DS_PI * (k + offset) <= ymax * tau; k++) {
        const double phase = 2.0 * DS_PI * (k + offset);
        double complex s = cplx(0.0, phase / tau);
        int ok = 1;
        for (int it = 0; it < 4 && ok; it++) {
            double complex dp, dq;
            const double complex p = horner(sys->P, sys->degree, s, &dp);
            const double complex q = horner(sys->Q, sys->degree - 2, s, &dq);
            if (!(cabs(p) > 0.0) || !(cabs(q) > 0.0)) {
                ok = it > 0;
                break;
            }
            const double complex next = (clog(-quot(q, p)) + cplx(0.0, phase)) / tau;
            if (!isfinite(creal(next)) || !isfinite(cimag(next))) break;
            s = next;
        }
        if (ok) cand[n++] = s;
    }
    return n;
}

/* ---- the result ------------------------------------------------------------- */

/* Energy shares of the mode with null vector v at root s, in physical
 * units: the string's axial spring and mass, its torsional spring and
 * inertia, and (tool model) the bit and BHA below the tool with the tool
 * spring.  Amplitudes are complex; |.|^2 is twice the time average over a
 * cycle of the real motion, the same factor for every part. */
static void mode_energy(const ds_stab_system *sys, double complex s, const double complex *v,
                        double *share) {
    const double w2 = cabs(s) * cabs(s) / (sys->t_star * sys->t_star); /* |s/t*|^2 [1/s^2] */
    const double Ls = sys->L_star;
    double e[DS_STAB_MODE_COUNT] = {0};
    if (sys->kind == DS_MODEL_BENCHMARK) {
        const double U = cabs(v[0]) * Ls, Phi = cabs(v[1]);
        e[DS_STAB_AXIAL_STRING] = (sys->mass_axial * w2 + sys->stiff_axial) * U * U;
        e[DS_STAB_TORSIONAL_STRING] = (sys->inertia * w2 + sys->stiff_torsion) * Phi * Phi;
    } else {
        const double complex U = v[0] * Ls, Ub = v[1] * Ls, Phib = v[2];
        const double Phi =
            cabs((U - Ub) / sys->alpha + Phib); /* the helix: Phi - Phi_b = (U - U_b)/alpha */
        const double u = cabs(U), ub = cabs(Ub), phib = cabs(Phib), c = cabs(U - Ub);
        e[DS_STAB_AXIAL_STRING] = (sys->mass_axial * w2 + sys->stiff_axial) * u * u;
        e[DS_STAB_TORSIONAL_STRING] = (sys->inertia * w2 + sys->stiff_torsion) * Phi * Phi;
        e[DS_STAB_TOOL_SPRING] = (sys->mass_bit * ub * ub + sys->inertia_bit * phib * phib) * w2 +
                                 sys->stiff_tool * c * c;
    }
    const double total = e[0] + e[1] + e[2];
    for (int k = 0; k < DS_STAB_MODE_COUNT; k++) share[k] = total > 0.0 ? e[k] / total : 0.0;
}

/* Null vector of the singular Delta(s): a column of its adjugate, or for 3x3
 * the cross product of two rows (orthogonal, without conjugation, to every
 * row), the largest of the candidates so that rounding does not pick it. */
static void null_vector(const ds_stab_system *sys, double complex s, double complex *v) {
    double complex a[9];
    ds_stab_matrix(sys, s, a);
    double best = -1.0;
    if (sys->nq == 2) {
        const double complex cand[2][2] = {{a[3], -a[2]}, {-a[1], a[0]}};
        for (int k = 0; k < 2; k++) {
            double nrm = cabs(cand[k][0]) + cabs(cand[k][1]);
            if (nrm > best) {
                best = nrm;
                v[0] = cand[k][0];
                v[1] = cand[k][1];
            }
        }
        return;
    }
    static const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 3; k++) {
        const double complex *x = a + 3 * pairs[k][0], *y = a + 3 * pairs[k][1];
        const double complex c[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2],
                                     x[0] * y[1] - x[1] * y[0]};
        double nrm = cabs(c[0]) + cabs(c[1]) + cabs(c[2]);
        if (nrm > best) {
            best = nrm;
            memcpy(v, c, sizeof c);
        }
    }
}

void ds_stab_mode_shape(const ds_stab_system *sys, const ds_stab_root *r, double complex *v) {
    double complex w[3] = {0};
    null_vector(sys, cplx(r->s_re, r->s_im), w);
    int big = 0;
    for (int k = 1; k < sys->nq; k++)
        if (mag(w[k]) > mag(w[big])) big = k;
    const double complex unit = conj(w[big]) / mag(w[big]);
    for (int k = 0; k < sys->nq; k++) v[k] = mul(w[k], unit) / mag(w[big]);
}

static void fill_root(const ds_stab_system *sys, const root *r, ds_stab_root *out) {
    memset(out, 0, sizeof *out);
    out->s_re = creal(r->s);
    out->s_im = cimag(r->s);
    out->growth_per_s = out->s_re / sys->t_star;
    out->omega_rad_s = out->s_im / sys->t_star;
    out->frequency_hz = out->omega_rad_s / (2.0 * DS_PI);
    out->period_s = out->omega_rad_s > 0.0 ? 2.0 * DS_PI / out->omega_rad_s : HUGE_VAL;
    out->residual = r->residual;
    double complex v[3] = {0};
    null_vector(sys, r->s, v);
    mode_energy(sys, r->s, v, out->energy_share);
    const int ia = sys->kind == DS_MODEL_TOOL ? 1 : 0, it = sys->nq - 1;
    out->bit_axial_over_rotary = mag(v[ia]) * sys->omega0 / (mag(v[it]) * sys->v0);
    int best = 0;
    for (int k = 1; k < DS_STAB_MODE_COUNT; k++)
        if (out->energy_share[k] > out->energy_share[best]) best = k;
    out->mode = (ds_stab_mode)best;
}

/* Places the region's edge, counts, and fills out if the counts agree with
 * the roots found.  1: verified; 0: the roots found are not all there are
 * (more candidates needed); < 0: error. */
enum { EXTRA_ROOTS = 4 };

static int verify(const ds_stab_system *sys, root_set *set, ds_stab_result *out, long *evals,
                  ds_error *err) {
    qsort(set->r, (size_t)set->n, sizeof set->r[0], by_growth);
    const int n = set->n;
    /* the edge: in the widest gap after the first K roots, 5 <= K <= 8 */
    const int k_lo = DS_STAB_MIN_ROOTS;
    int k_hi = k_lo + 3;
    if (k_hi > n - 1) k_hi = n - 1;
    if (k_lo > k_hi) return 0;
    int K = k_lo;
    for (int k = k_lo + 1; k <= k_hi; k++)
        if (creal(set->r[k - 1].s) - creal(set->r[k].s) >
            creal(set->r[K - 1].s) - creal(set->r[K].s))
            K = k;
    const double edge = 0.5 * (creal(set->r[K - 1].s) + creal(set->r[K].s));
    if (!(creal(set->r[K - 1].s) - creal(set->r[K].s) > 1e-9 * (1.0 + fabs(edge)))) return 0;

    int expect_edge = 0, expect_rhp = 0;
    for (int i = 0; i < n; i++) {
        if (creal(set->r[i].s) > edge) expect_edge += multiplicity(&set->r[i]);
        if (creal(set->r[i].s) > 0.0) expect_rhp += multiplicity(&set->r[i]);
    }
    int c_edge, c_rhp, rc;
    if (edge < 0.0)
        rc = count_two(sys, edge, 0.0, &c_edge, &c_rhp, evals, err);
    else
        rc = count_two(sys, 0.0, edge, &c_rhp, &c_edge, evals, err);
    if (rc != DS_OK) return rc;
    if (c_edge != expect_edge) return 0;
    /* right of an edge left of the axis every unstable root is one found;
     * right of an edge in the right half plane the roots found are the
     * rightmost few of more */
    if (edge < 0.0 ? c_rhp != expect_rhp : c_rhp < c_edge) return 0;

    out->model = sys->kind;
    out->t_star = sys->t_star;
    out->unstable_count = c_rhp;
    out->sigma_edge = edge;
    out->region_count = c_edge;
    out->n_roots = K;
    /* a few beyond the edge: enough for the next point's edge to move */
    out->n_extra = (n < K + EXTRA_ROOTS ? n : K + EXTRA_ROOTS) - K;
    for (int i = 0; i < out->n_roots + out->n_extra; i++)
        fill_root(sys, &set->r[i], &out->roots[i]);
    return 1;
}

int ds_stab_solve(const ds_stab_system *sys, const ds_stab_result *hint, ds_stab_result *out,
                  ds_error *err) {
    memset(out, 0, sizeof *out);
    long evals = 0;
    root_set roots = {.n = 0}, *set = &roots;
    /* Newton may wander; beyond this no root of interest can lie */
    const double limit = 4.0 * root_bound(sys, -10.0 / sys->tau) + 10.0;
    int rc = 0;
    if (hint) {
        for (int i = 0; i < hint->n_roots + hint->n_extra; i++) {
            const ds_stab_root *h = &hint->roots[i];
            root r;
            if (refine(sys, cplx(h->growth_per_s * sys->t_star, h->omega_rad_s * sys->t_star),
                       limit, &r, &evals) == 0)
                add_root(set, r);
        }
        rc = verify(sys, set, out, &evals, err);
        if (rc == 1) out->continued = 1;
    }
    /* collocation points: enough to resolve e^{s theta} on [-tau, 0] for the
     * roots within the bound of Re s >= 0, up to a size whose eigenvalues
     * cost a millisecond; the branches of the logarithm cover the rest */
    const double reach = root_bound(sys, 0.0);
    int N = (int)ceil(0.6 * sys->tau * reach) + 12;
    if (N < 16) N = 16;
    if (N > 64) N = 64;
    enum { CAP = 1024 };
    double complex *cand = rc == 0 ? malloc(CAP * sizeof *cand) : NULL;
    if (rc == 0 && !cand) return ds_error_set(err, DS_ERR_NOMEM, "stability: out of memory");
    for (int attempt = 0; rc == 0 && attempt < 3; attempt++, N *= 2) {
        int n_cand = 0;
        if (spectral_candidates(sys, N, cand, 3 * DS_STAB_MAX_ROOTS, &n_cand) == DS_ERR_NOMEM) {
            free(cand);
            return ds_error_set(err, DS_ERR_NOMEM, "stability: out of memory");
        }
        /* attempt 0 on the branches, then half-way between them too */
        n_cand += branch_candidates(sys, 1.2 * reach, attempt == 1 ? 0.5 : 0.0, cand + n_cand,
                                    CAP - n_cand);
        if (attempt == 2)
            n_cand += branch_candidates(sys, 1.2 * reach, 0.25, cand + n_cand, CAP - n_cand);
        for (int i = 0; i < n_cand; i++) {
            root r;
            if (refine(sys, cand[i], limit, &r, &evals) == 0) add_root(set, r);
        }
        rc = verify(sys, set, out, &evals, err);
        out->spectral_points = N;
    }
    free(cand);
    out->evaluations = evals;
    if (rc < 0) return rc;
    if (rc == 0)
        return ds_error_set(err, DS_ERR_NUMERIC,
                            "stability: could not resolve the rightmost roots (the argument "
                            "principle and the roots found disagree, with %d collocation points)",
                            N / 2);
    return DS_OK;
}

int ds_stability(const ds_physical_params *p, ds_model_kind kind, const ds_stab_result *hint,
                 ds_stab_result *out, ds_error *err) {
    ds_stab_system sys;
    int rc = ds_stab_system_init(&sys, p, kind, err);
    if (rc != DS_OK) return rc;
    return ds_stab_solve(&sys, hint, out, err);
}

/* ---- maps ------------------------------------------------------------------- */

typedef struct grid {
    const ds_physical_params *base;
    ds_model_kind kind;
    int ni, nj;
    ds_stab_point_fn point;
    void *user;
    ds_stab_cell *cells;
    ds_stab_result *first_column; /* the seeds of the rows */
    int next_row, failed;
    ds_error first_error;
    pthread_mutex_t lock;
} grid;

/* One point, continued from prev (may be NULL or failed); *res is its full result. */
static void grid_point(grid *g, int i, int j, const ds_stab_result *prev, int prev_ok,
                       ds_stab_result *res, int *ok) {
    ds_physical_params p = *g->base;
    g->point(i, j, &p, g->user);
    ds_error err;
    ds_error_clear(&err);
    ds_stab_cell *c = &g->cells[i * g->nj + j];
    int rc = ds_stability(&p, g->kind, prev_ok ? prev : NULL, res, &err);
    memset(c, 0, sizeof *c);
    c->status = rc;
    *ok = rc == DS_OK;
    if (rc == DS_OK) {
        c->unstable_count = res->unstable_count;
        c->growth_per_s = res->roots[0].growth_per_s;
        c->omega_rad_s = res->roots[0].omega_rad_s;
        c->mode = res->roots[0].mode;
        c->continued = res->continued;
        return;
    }
    c->growth_per_s = c->omega_rad_s = (double)NAN;
    pthread_mutex_lock(&g->lock);
    if (g->failed++ == 0) g->first_error = err;
    pthread_mutex_unlock(&g->lock);
}

/* Rows, each continued from its first point along j. */
static void *grid_worker(void *arg) {
    grid *g = arg;
    ds_stab_result pair[2]; /* this point's result and the one before */
    for (;;) {
        pthread_mutex_lock(&g->lock);
        const int i = g->next_row < g->ni ? g->next_row++ : -1;
        pthread_mutex_unlock(&g->lock);
        if (i < 0) return NULL;
        int ok = g->cells[i * g->nj].status == DS_OK;
        const ds_stab_result *prev = &g->first_column[i];
        for (int j = 1; j < g->nj; j++) {
            grid_point(g, i, j, prev, ok, &pair[j % 2], &ok);
            prev = &pair[j % 2];
        }
    }
}

int ds_stab_grid(const ds_physical_params *base, ds_model_kind kind, int ni, int nj,
                 ds_stab_point_fn point, void *user, int threads, ds_stab_cell *cells, int *failed,
                 ds_error *err) {
    *failed = 0;
    if (ni <= 0 || nj <= 0) return DS_OK;
    if (threads <= 0) threads = ds_batch_default_threads();
    if (threads > ni) threads = ni;
    grid g = {.base = base,
              .kind = kind,
              .ni = ni,
              .nj = nj,
              .point = point,
              .user = user,
              .cells = cells};
    g.first_column = malloc((size_t)ni * sizeof *g.first_column);
    if (!g.first_column) return ds_error_set(err, DS_ERR_NOMEM, "stability map: out of memory");
    pthread_mutex_init(&g.lock, NULL);
    /* the first column, in order: each point continues from the one before */
    int ok = 0;
    for (int i = 0; i < ni; i++)
        grid_point(&g, i, 0, i > 0 ? &g.first_column[i - 1] : NULL, ok, &g.first_column[i], &ok);
    pthread_t *tid = calloc((size_t)threads, sizeof *tid);
    int started = 0;
    if (tid)
        for (; started < threads; started++)
            if (pthread_create(&tid[started], NULL, grid_worker, &g) != 0) break;
    if (started == 0) grid_worker(&g); /* no thread could start: run here */
    for (int t = 0; t < started; t++) pthread_join(tid[t], NULL);
    free(tid);
    pthread_mutex_destroy(&g.lock);
    free(g.first_column);
    *failed = g.failed;
    if (g.failed && err) *err = g.first_error;
    return DS_OK;
}
