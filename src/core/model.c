/* model: assembles the regime systems of the benchmark and the tool model. */
#include "model.h"

#include <math.h>
#include <string.h>

#include "linalg.h"

/* unknowns of a regime: q'' (nq), then g (axial stick and torsional stick),
 * then the reaction torque (torsional stick) */
enum { MAX_UNKNOWNS = DS_MAX_Q + 2, MAX_INPUTS = 2 * DS_MAX_Q + 2 };

/* Fills the mass, damping and stiffness matrices and the bit/rock force
 * directions: the generalized force is -s delta^ + s_g g. */
static void assemble(ds_model *m, const ds_groups *g, double *damp, double *stiff, double *s,
                     double *sg) {
    const double n = (double)g->n;
    const int nq = m->nq;
    memset(m->mass, 0, sizeof m->mass);
    memset(m->cz, 0, sizeof m->cz);
    for (int i = 0; i < nq * nq; i++) damp[i] = stiff[i] = 0.0;
    if (m->kind == DS_MODEL_BENCHMARK) {
        /* Eqs.: u'' + gamma u' + eta^2 u = -psi h + psi lambda g,
         * phi'' + phi = -h + beta lambda g, h = n delta^ */
        m->mass[0] = m->mass[3] = 1.0;
        damp[0] = g->gamma;
        stiff[0] = g->eta * g->eta;
        stiff[3] = 1.0;
        s[0] = n * g->psi;
        s[1] = n;
        sg[0] = n * g->psi * g->lambda_n;
        sg[1] = n * g->beta * g->lambda_n;
    } else {
        /* Eqs. 21-23 in (u, u_b, phi_b) */
        const double k = g->kappa, nu = g->nu, eb2 = g->eta_b * g->eta_b;
        const double mass[9] = {1.0 + k, -k,     nu,      -k,        g->m_star + k,
                                -nu,     k / nu, -k / nu, 1.0 + g->i};
        const double dmp[9] = {
            g->gamma + g->gamma_b, -g->gamma_b, 0, -g->gamma_b, g->gamma_b, 0, 0, 0, 0};
        const double stf[9] = {g->eta * g->eta + eb2 + k,
                               -(eb2 + k),
                               nu,
                               -(eb2 + k),
                               eb2 + k,
                               -nu,
                               k / nu,
                               -k / nu,
                               1.0};
        memcpy(m->mass, mass, sizeof mass);
        memcpy(damp, dmp, sizeof dmp);
        memcpy(stiff, stf, sizeof stf);
        s[0] = 0.0;
        s[1] = n * g->psi;
        s[2] = n;
        sg[0] = 0.0;
        sg[1] = n * g->psi * g->lambda_n;
        sg[2] = n * g->beta * g->lambda_n;
    }
    m->cz[m->ia] = 1.0;
    m->cz[m->it] = -g->v0 / g->omega0;
    if (!m->bit_rock)
        for (int i = 0; i < nq; i++) s[i] = sg[i] = 0.0;
}

/* Solves the regime's equations for its unknowns as affine functions of the
 * inputs (q, q', zhat, 1) and stores the state-space form. */
static int build_regime(ds_model *m, ds_regime r, const double *damp, const double *stiff,
                        const double *s, const double *sg) {
    const int nq = m->nq, nx = m->nx;
    const int has_g = (r == DS_REGIME_AXIAL_STICK || r == DS_REGIME_TORSIONAL_STICK);
    const int has_torque = (r == DS_REGIME_TORSIONAL_STICK);
    const int nu = nq + has_g + has_torque;
    const int ni = 2 * nq + 2; /* inputs: q, q', zhat, 1 */
    const int col_z = 2 * nq, col_1 = 2 * nq + 1;
    const int ug = nq, ut = nq + 1; /* unknown indices of g and the torque */
    double L[MAX_UNKNOWNS * MAX_UNKNOWNS] = {0};
    double R[MAX_UNKNOWNS * MAX_INPUTS] = {0};

    for (int row = 0; row < nq; row++) {
        const int torque_row = has_torque && row == m->it;
        for (int j = 0; j < nq; j++) {
            L[row * nu + j] = m->mass[row * nq + j];
            /* -(K + s cz^T) q - D q' (+ s zhat); the held bit's torque row
             * carries its reaction instead of the bit/rock law */
            double rock = torque_row ? 0.0 : s[row] * m->cz[j];
            R[row * ni + j] = -(stiff[row * nq + j] + rock);
            R[row * ni + nq + j] = -damp[row * nq + j];
        }
        if (torque_row) {
            L[row * nu + ut] = 1.0; /* ... + T/C = A/C */
            R[row * ni + col_1] = m->nominal_torque;
            continue;
        }
        R[row * ni + col_z] = s[row];
        if (has_g)
            L[row * nu + ug] = -sg[row];
        else if (r == DS_REGIME_LIFT_OFF)
            R[row * ni + col_1] = sg[row];
    }
    if (has_g) L[ug * nu + m->ia] = 1.0;      /* bit axial acceleration 0 */
    if (has_torque) L[ut * nu + m->it] = 1.0; /* bit angular acceleration 0 */
    if (ds_la_solve(nu, L, ni, R) != 0) return -1;

    ds_regime_system *sys = &m->regime[r];
    memset(sys, 0, sizeof *sys);
    for (int i = 0; i < nq; i++) {
        sys->A[i * nx + nq + i] = 1.0; /* q' */
        for (int j = 0; j < 2 * nq; j++) sys->A[(nq + i) * nx + j] = R[i * ni + j];
        sys->b[nq + i] = R[i * ni + col_z];
        sys->c[nq + i] = R[i * ni + col_1];
    }
    if (has_g) {
        for (int j = 0; j < 2 * nq; j++) sys->g.x[j] = R[ug * ni + j];
        sys->g.z = R[ug * ni + col_z];
        sys->g.c = R[ug * ni + col_1];
    } else {
        sys->g.c = (r == DS_REGIME_LIFT_OFF) ? 1.0 : 0.0;
    }
    if (has_torque) {
        for (int j = 0; j < 2 * nq; j++) sys->torque.x[j] = R[ut * ni + j];
        sys->torque.z = R[ut * ni + col_z];
        sys->torque.c = R[ut * ni + col_1];
    }
    return 0;
}

int ds_model_build(ds_model *m, const ds_groups *g, ds_model_kind kind, int bit_rock,
                   ds_error *err) {
    memset(m, 0, sizeof *m);
    m->kind = kind;
    m->g = *g;
    m->bit_rock = bit_rock;
    m->nq = ds_model_nq(kind);
    m->nx = ds_model_nx(kind);
    m->ia = ds_model_ia(kind);
    m->it = ds_model_it(kind);
    m->nominal_torque = (double)g->n * (g->delta0 + g->beta * g->lambda_n);
    assemble(m, g, m->damp, m->stiff, m->rock, m->rock_g);
    const double *damp = m->damp, *stiff = m->stiff, *s = m->rock, *sg = m->rock_g;

    double L[DS_MAX_Q * DS_MAX_Q], I[DS_MAX_Q * DS_MAX_Q] = {0};
    memcpy(L, m->mass, sizeof L);
    for (int i = 0; i < m->nq; i++) I[i * m->nq + i] = 1.0;
    if (ds_la_solve(m->nq, L, m->nq, I) != 0)
        return ds_error_set(err, DS_ERR_NUMERIC, "model: singular mass matrix");
    memcpy(m->inv_mass, I, sizeof I);

    for (int r = 0; r < DS_REGIME_COUNT; r++) {
        /* without bit/rock contact nothing can stick: only drilling is used */
        if (!bit_rock && r != DS_REGIME_DRILLING) {
            m->regime[r] = m->regime[DS_REGIME_DRILLING];
            continue;
        }
        if (build_regime(m, (ds_regime)r, damp, stiff, s, sg) != 0)
            return ds_error_set(err, DS_ERR_NUMERIC, "model: singular equations in regime %s",
                                ds_regime_name((ds_regime)r));
    }
    return DS_OK;
}

double ds_model_hold_bit(const ds_model *m, double *X) {
    const int nq = m->nq, ia = m->ia, it = m->it;
    double *qd = X + nq;
    const double jump_a = -m->g.v0 - qd[ia], jump_t = -m->g.omega0 - qd[it];
    /* impulses P (axial) and Pt (torque) on the bit: dq' = M^-1 (e_a P + e_t Pt) */
    const double *Mi = m->inv_mass;
    double a = Mi[ia * nq + ia], b = Mi[ia * nq + it], c = Mi[it * nq + ia], d = Mi[it * nq + it];
    double det = a * d - b * c;
    double P = (d * jump_a - b * jump_t) / det, Pt = (a * jump_t - c * jump_a) / det;
    for (int i = 0; i < nq; i++) qd[i] += Mi[i * nq + ia] * P + Mi[i * nq + it] * Pt;
    qd[ia] = -m->g.v0; /* exact, not up to rounding */
    qd[it] = -m->g.omega0;
    return jump_a;
}

void ds_propagator_compute(const ds_model *m, ds_regime r, double h, ds_propagator *p) {
    /* exp of the augmented system X' = A X + b w0 + c wc, w0' = w1,
     * w1' = w2, w2' = 0, wc' = 0 gives the response to a quadratic input */
    const ds_regime_system *sys = &m->regime[r];
    const int nx = m->nx, na = nx + 4;
    double Aug[DS_LA_MAX * DS_LA_MAX] = {0}, E[DS_LA_MAX * DS_LA_MAX];
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) Aug[i * na + j] = sys->A[i * nx + j] * h;
        Aug[i * na + nx] = sys->b[i] * h;
        Aug[i * na + nx + 3] = sys->c[i] * h;
    }
    Aug[nx * na + nx + 1] = h;
    Aug[(nx + 1) * na + nx + 2] = h;
    ds_la_expm(na, Aug, E);
    memset(p, 0, sizeof *p);
    p->h = h;
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) p->Phi_col[j * DS_MAX_X + i] = E[i * na + j];
        /* w0(s) = z0 + z1 s + z2 s^2 needs w0(0)=z0, w1(0)=z1, w2(0)=2 z2 */
        p->g0[i] = E[i * na + nx];
        p->g1[i] = E[i * na + nx + 1];
        p->g2_h2[i] = 2.0 * E[i * na + nx + 2] / (h * h);
        p->gc[i] = E[i * na + nx + 3];
    }
}
