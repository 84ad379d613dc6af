/* Table 1 and the derived quantities from the Appendix B parameters. */
#include <math.h>

#include "drillscope/ds_params.h"
#include "ds_test.h"

/* |x - printed| within half a unit of the last printed digit */
#define CHECK_PRINTED(x, printed, unit) CHECK_NEAR((x), (printed), 0.5 * (unit))

int main(void) {
    ds_physical_params p;
    ds_params_defaults(&p);
    CHECK(isnan(p.string.mass)); /* derived until resolved */
    ds_params_resolve(&p);
    ds_groups g;
    ds_groups_compute(&p, &g);

    /* Table B-2 values, recomputed from the geometry */
    DS_CASE("Table B-2 values, recomputed from the geometry");
    CHECK_PRINTED(p.string.mass, 1.39e5, 0.01e5);
    CHECK_PRINTED(p.string.inertia, 853.6, 0.1);
    CHECK_PRINTED(p.string.torsional_stiffness, 273.9, 0.1);
    CHECK_PRINTED(p.string.axial_stiffness, 1.12e5, 0.01e5);
    CHECK_PRINTED(p.tool.lower_mass, 1.11e4, 0.01e4);
    CHECK_PRINTED(p.tool.lower_inertia, 69.8, 0.1);
    CHECK_PRINTED(p.tool.lead, 0.509, 0.001);
    CHECK_PRINTED(g.alpha, 0.081, 0.001);

    /* Table 1, to the digits the seed prints */
    DS_CASE("Table 1, to the digits the seed prints");
    CHECK_PRINTED(g.psi, 129.4, 0.1);
    CHECK_PRINTED(g.beta, 0.36, 0.01);
    CHECK_PRINTED(g.lambda_n, 5.6, 0.1);
    CHECK_PRINTED(g.eta, 1.59, 0.01);
    CHECK_PRINTED(g.gamma, 0.86, 0.01);
    CHECK_PRINTED(g.eta_b, 4.62, 0.01);
    CHECK_PRINTED(g.gamma_b, 0.18, 0.01);
    CHECK_PRINTED(g.m_star, 0.080, 0.001);
    CHECK_PRINTED(g.i, 0.082, 0.001);
    CHECK_PRINTED(g.kappa, 0.94, 0.01);
    CHECK_PRINTED(g.nu, 213.0, 0.1);

    /* scales ("t* ~ 1 s, L* ~ 1 mm") and W_f,max = n a l_n sigma */
    DS_CASE("scales");
    CHECK_NEAR(g.t_star, 1.765, 0.0005);
    CHECK_NEAR(g.L_star * 1e3, 0.357, 0.0005);
    CHECK_NEAR(g.wf_max, 69120.0, 1e-6);
    CHECK_NEAR(g.wf_max / 1e3, 69.12, 0.005);

    /* nominal WOB and TOB at 50 rev/min, 20 ft/hr: d_n0 = V0 2 pi/(n Omega0) */
    DS_CASE("nominal WOB and TOB at 50 rev/min, 20 ft/hr");
    double d_n0 = 20.0 * 0.3048 / 3600.0 * 60.0 / 50.0 / 6.0;
    CHECK_NEAR(g.wob_nominal, 6 * 0.16 * 0.6 * 60e6 * d_n0 + 69120.0, 1e-6);
    CHECK_NEAR(g.tob_nominal, 0.5 * 6 * 0.0256 * 60e6 * d_n0 + 0.5 * 0.6 * 0.16 * 69120.0, 1e-6);
    CHECK_NEAR(g.delta0, d_n0 / g.L_star, 1e-12);

    /* rounded table values instead of the geometry: psi moves off 129.4 */
    DS_CASE("rounded table values instead of the geometry");
    ds_physical_params q;
    ds_params_defaults(&q);
    q.string.mass = 1.39e5;
    ds_params_resolve(&q);
    ds_groups gq;
    ds_groups_compute(&q, &gq);
    CHECK(fabs(gq.psi - 129.4) > 0.2);
    return ds_test_finish();
}
