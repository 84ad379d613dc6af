/* ds_stability: linear stability of nominal drilling, both models.
 *
 * While the bit drills (no switch, g = 0) the perturbation equations
 * (Eqs. 21-23, or for the benchmark) are linear except for the
 * delay, which Eq. 24 fixes to first order; what remains is a linear
 * delay equation with the one constant delay tau_n0 = 2 pi/(n omega_0).  A
 * solution q(tau) = v e^{s tau} exists where Delta(s) v = 0, with the
 * characteristic matrix
 *
 *     Delta(s) = M s^2 + D s + K + (1 - e^{-s tau_n0}) r c^T
 *
 * (M, D, K the mass, damping and stiffness matrices of the equations as
 * written, r the bit/rock force directions, c^T q = u_b - (v0/omega0) phi_b
 * the bit's helical coordinate).  The delayed term has rank one, so
 *
 *     det Delta(s) = P(s) + Q(s) e^{-s tau_n0},
 *
 * P of degree 2 nq (leading coefficient det M), Q of degree 2 nq - 2 at
 * most.  s is dimensionless (tau = t/t*): a root's growth rate is Re s/t*
 * [1/s] and its angular frequency Im s/t* [rad/s].
 *
 * Roots are found and verified so that none is missed in a region that
 * holds at least the DS_STAB_MIN_ROOTS rightmost ones (docs/stability.md):
 * candidates from a Chebyshev collocation of the delay equation's
 * infinitesimal generator (Breda, Maset and Vermiglio 2005), or from a
 * neighbouring parameter point's roots (continuation), each refined by
 * Newton and certified by a winding number of one on a small circle
 * around it; then the argument principle, on a contour enclosing every root
 * right of the region's edge (a rigorous bound on |s| closes it), must count
 * exactly the roots found.  Anything else is an error, never a guess.
 *
 * Everything is reentrant: a ds_stab_system and a ds_stab_result are plain
 * values owned by the caller, no call keeps state, so points of a map run
 * on any number of threads. */
#ifndef DS_STABILITY_H
#define DS_STABILITY_H

#include <complex.h>

#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A mode is named after the part of the drillstring that holds the largest
 * share of its energy (ds_stab_root.energy_share): energy is what the parts
 * have in common, whatever their coordinates (metres, radians) and scales.
 * Which stick/slip a growing mode leads to is a different question, that
 * of its motion at the bit (ds_stab_root.bit_axial_over_rotary): the
 * benchmark's fast bit/rock modes keep 74 % of their energy in the string's
 * rotation, yet move the bit axially 140 times more, relative to nominal,
 * than they change its rotary speed. */
typedef enum ds_stab_mode {
    DS_STAB_AXIAL_STRING = 0,     /* the string's axial mass and spring */
    DS_STAB_TORSIONAL_STRING = 1, /* the string's inertia and torsional spring */
    DS_STAB_TOOL_SPRING = 2       /* the bit and BHA below the tool on the tool spring */
} ds_stab_mode;
enum { DS_STAB_MODE_COUNT = 3 };

/* "axial string", "torsional string", "bit on the tool spring"; never NULL. */
const char *ds_stab_mode_name(ds_stab_mode m);

enum {
    DS_STAB_MIN_ROOTS = 5, /* rightmost roots (Im s >= 0) every result resolves, at least */
    DS_STAB_MAX_ROOTS = 32 /* roots a result holds */
};

/* One characteristic root with Im s >= 0 (its conjugate is a root too). */
typedef struct ds_stab_root {
    double s_re, s_im;   /* s, dimensionless */
    double growth_per_s; /* Re s / t* [1/s]; > 0: the mode grows */
    double omega_rad_s;  /* Im s / t* [rad/s] */
    double frequency_hz; /* omega / (2 pi) */
    double period_s;     /* 2 pi / omega; +inf for a real root */
    ds_stab_mode mode;
    double energy_share[DS_STAB_MODE_COUNT]; /* of the mode's stored energy, by part; sum 1 */
    /* the mode at the bit: its axial velocity swing relative to V_0 over its
     * rotary speed swing relative to Omega_0.  Above 1 a growing mode stops
     * the bit axially (axial stick) before it stops it turning (torsional
     * stick, which in this model holds the bit axially too) */
    double bit_axial_over_rotary;
    double residual; /* |det Delta(s)| over the size of its terms, after Newton */
} ds_stab_root;

typedef struct ds_stab_result {
    ds_model_kind model;
    double t_star; /* [s] */
    /* roots in the open right half plane, a complex pair counting as two,
     * by the argument principle (and equal to the roots listed there) */
    int unstable_count;
    /* roots[0 .. n_roots-1]: every root with Re s > sigma_edge and
     * Im s >= 0, fastest growth first (at least DS_STAB_MIN_ROOTS);
     * roots[n_roots .. n_roots+n_extra-1]: verified roots left of the edge,
     * not necessarily all of them, kept for continuation */
    int n_roots, n_extra;
    ds_stab_root roots[DS_STAB_MAX_ROOTS];
    double sigma_edge; /* the region's left edge, Re s (dimensionless) */
    int region_count;  /* roots right of it by the argument principle (pair = 2) */
    /* how the roots were found: 1 continuation from the hint, 0 the
     * generator's eigenvalues (collocation points in spectral_points) */
    int continued;
    int spectral_points;
    long evaluations; /* evaluations of det Delta, Newton and contours */
} ds_stab_result;

/* The characteristic function of one parameter set: built once per point
 * (about a microsecond), read only afterwards. */
typedef struct ds_stab_system {
    ds_model_kind kind;
    int nq;                  /* coordinates: 2 (u, phi) or 3 (u, u_b, phi_b) */
    int degree;              /* of P: 2 nq */
    double tau;              /* tau_n0 */
    double t_star;           /* [s] */
    double M[9], D[9], K[9]; /* nq x nq, row-major, of the equations as written */
    double r[3], c[3];       /* Delta's delayed part (1 - e^{-s tau}) r c^T */
    double P[7], Q[7];       /* coefficients, P[k] of s^k */
    /* the first-order form X' = A0 X + b c^T q(tau - tau_n0), X = (q, q'), for
     * the collocation */
    double A0[36], b[6];
    /* energy weights of the mode naming, physical units (see stability.c) */
    double mass_axial, stiff_axial, inertia, stiff_torsion;
    double mass_bit, inertia_bit, stiff_tool, L_star, alpha;
    double v0, omega0; /* the nominal rates, dimensionless */
} ds_stab_system;

/* Builds the system of resolved parameters p (ds_params_resolve) for the
 * model kind.  DS_ERR_RANGE if p is out of range (ds_params_check),
 * DS_ERR_NUMERIC if the equations are singular. */
int ds_stab_system_init(ds_stab_system *sys, const ds_physical_params *p, ds_model_kind kind,
                        ds_error *err);

/* Delta(s), nq x nq row-major, from the matrices (not from P and Q). */
void ds_stab_matrix(const ds_stab_system *sys, double complex s, double complex *delta);

/* det Delta(s) = P(s) + Q(s) e^{-s tau}; its derivative in *deriv (may be NULL). */
double complex ds_stab_det(const ds_stab_system *sys, double complex s, double complex *deriv);

/* The mode of a root: the null vector v of Delta(s), in the coordinates q
 * of Eqs. 21-23 (u, u_b, phi_b) or A-1/A-2 (u, phi), dimensionless
 * (displacements in L*, angles in rad), its largest component 1: the
 * perturbation Re(v e^{s tau}) solves the linearised equations. */
void ds_stab_mode_shape(const ds_stab_system *sys, const ds_stab_root *r, double complex *v);

/* Roots with Re s > sigma (a complex pair counting as two) by the argument
 * principle on a rectangle that encloses all of them, sampled adaptively.
 * DS_ERR_NUMERIC if a root lies on (or within rounding of) its contour. */
int ds_stab_count(const ds_stab_system *sys, double sigma, int *count, ds_error *err);

/* The rightmost roots of sys, verified (see the top of this header).  hint:
 * a neighbouring point's result to continue from (its physical growth
 * rates and frequencies are the starting points; any t* is fine), or NULL.
 * DS_ERR_NUMERIC when the roots cannot be resolved; out is then unusable. */
int ds_stab_solve(const ds_stab_system *sys, const ds_stab_result *hint, ds_stab_result *out,
                  ds_error *err);

/* ds_stab_system_init then ds_stab_solve. */
int ds_stability(const ds_physical_params *p, ds_model_kind kind, const ds_stab_result *hint,
                 ds_stab_result *out, ds_error *err);

/* ---- maps ----------------------------------------------------------------
 * A grid of points, each solved with continuation from its neighbour along
 * a fixed path (down the first column, then along each row), so the result
 * does not depend on the thread count, and each still verified on its own. */

/* What a map keeps of one point. */
typedef struct ds_stab_cell {
    int status; /* DS_OK, or the error that point gave */
    int unstable_count;
    double growth_per_s; /* the rightmost root's; NaN if status != DS_OK */
    double omega_rad_s;
    ds_stab_mode mode;
    int continued; /* 1 if continuation sufficed */
} ds_stab_cell;

/* Sets the parameters of point (i, j), 0 <= i < ni, 0 <= j < nj; p arrives
 * as the base set.  Called from several threads at once: it must only read
 * user.  The parameters must come out resolved. */
typedef void (*ds_stab_point_fn)(int i, int j, ds_physical_params *p, void *user);

/* Solves the ni x nj grid on `threads` threads (0: one per online core);
 * cells[i * nj + j] receives point (i, j).  Returns DS_OK when every point
 * ran (their own outcomes are in cells; *failed counts the errors and err
 * gets the message of the first to fail in time, which with several
 * threads may be any of them), DS_ERR_NOMEM otherwise. */
int ds_stab_grid(const ds_physical_params *base, ds_model_kind kind, int ni, int nj,
                 ds_stab_point_fn point, void *user, int threads, ds_stab_cell *cells, int *failed,
                 ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
