/* model: the benchmark and antistall-tool equations (docs/model.md sections 4-5)
 * written as one linear system per regime.
 *
 * Coordinates q (dimensionless perturbations): benchmark (u, phi), tool
 * (u, u_b, phi_b).  With the helical coordinate z = u_bit - (v0/omega0)
 * phi_bit, the DOC perturbation is exactly delta^ = z(tau) - z(tau_d), so
 * every regime reads
 *
 *     X' = A X + b zhat + c,     X = (q, q'),   zhat = z(tau_d(tau)),
 *
 * where zhat, the helical coordinate one blade back, is the only input from
 * the history.  The regime fixes g (drilling 0, lift-off 1) or adds
 * constraints whose multipliers (g; the bit's reaction torque) are affine
 * functions of (X, zhat) too. */
#ifndef DS_CORE_MODEL_H
#define DS_CORE_MODEL_H

#include "drillscope/ds_params.h"
#include "drillscope/ds_sim.h"

enum { DS_MAX_Q = 3, DS_MAX_X = 6 };

/* value = x . X + z * zhat + c */
typedef struct ds_affine {
    double x[DS_MAX_X];
    double z;
    double c;
} ds_affine;

typedef struct ds_regime_system {
    double A[DS_MAX_X * DS_MAX_X];
    double b[DS_MAX_X];
    double c[DS_MAX_X];
    ds_affine g;      /* wearflat variable g = 1/2 (1 - Sign(y')) */
    ds_affine torque; /* torsional stick: bit reaction torque T/C; else unused */
} ds_regime_system;

typedef struct ds_model {
    ds_model_kind kind;
    int nq, nx;   /* coordinates, state size 2 nq */
    int ia, it;   /* index of the bit's axial and angular coordinate in q */
    int bit_rock; /* 0: interaction switched off */
    /* the equations as written (Eqs. 21-23, A-1/A-2): mass q'' + damp q' +
     * stiff q = -rock delta^ + rock_g g; linear stability builds its
     * characteristic matrix from these */
    double mass[DS_MAX_Q * DS_MAX_Q];
    double damp[DS_MAX_Q * DS_MAX_Q];
    double stiff[DS_MAX_Q * DS_MAX_Q];
    double rock[DS_MAX_Q];   /* bit/rock force directions of delta^ */
    double rock_g[DS_MAX_Q]; /* and of the wearflat variable g */
    double inv_mass[DS_MAX_Q * DS_MAX_Q];
    double cz[DS_MAX_Q];   /* z = cz . q */
    double nominal_torque; /* A/C = n (delta0 + beta lambda_n) */
    ds_groups g;
    ds_regime_system regime[DS_REGIME_COUNT];
} ds_model;

/* State layout of each model: q = (u, phi) or (u, u_b, phi_b).  Inline so
 * that, for a constant kind, the integrator's specialised step indexes the
 * state with constants. */
static inline int ds_model_nq(ds_model_kind k) { return k == DS_MODEL_BENCHMARK ? 2 : 3; }
static inline int ds_model_nx(ds_model_kind k) { return 2 * ds_model_nq(k); }
static inline int ds_model_ia(ds_model_kind k) { return k == DS_MODEL_BENCHMARK ? 0 : 1; }
static inline int ds_model_it(ds_model_kind k) { return ds_model_nq(k) - 1; }

int ds_model_build(ds_model *m, const ds_groups *g, ds_model_kind kind, int bit_rock,
                   ds_error *err);

/* Evaluates an affine map (inline: with a constant nx the loop unrolls in
 * the integrator's step). */
static inline double ds_affine_eval(const ds_affine *a, const double *X, double zhat, int nx) {
    double v = a->c + a->z * zhat;
    for (int i = 0; i < nx; i++) v += a->x[i] * X[i];
    return v;
}

/* Bit held still (torsional stick entry): sets the bit's axial and angular
 * velocities to rest (-v0, -omega0) through the impulse the constraints
 * transmit to the rest of the string; returns the bit's axial velocity jump
 * (dimensionless, 0 when it was already at rest). */
double ds_model_hold_bit(const ds_model *m, double *X);

/* Exact propagator of one regime over a step h for inputs zhat(s) = z0 +
 * z1 s + z2 s^2 (0 <= s <= h):  X(h) = Phi X(0) + g0 z0 + g1 z1 + g2 z2 + gc.
 * Phi is stored by columns (column j at Phi_col[j * DS_MAX_X]) so that the
 * product is a sum of scaled columns, which vectorises; the step computes
 * z2 h^2 directly, so g2 comes divided by h^2 (g2_h2). */
typedef struct ds_propagator {
    /* aligned columns: SSE2 can multiply them straight from memory */
    _Alignas(16) double Phi_col[DS_MAX_X * DS_MAX_X];
    double g0[DS_MAX_X], g1[DS_MAX_X], g2_h2[DS_MAX_X], gc[DS_MAX_X];
    double h;
} ds_propagator;

void ds_propagator_compute(const ds_model *m, ds_regime r, double h, ds_propagator *p);

#endif
