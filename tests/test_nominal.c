/* A run started exactly on the nominal solution stays on it. */
#include <math.h>

#include "ds_test.h"
#include "sim_fixture.h"

static void check_nominal(ds_model_kind model, double rpm) {
    DS_CASE(model == DS_MODEL_TOOL
                ? (rpm < 100 ? "nominal, tool, 50 rev/min" : "nominal, tool, 120 rev/min")
                : "nominal, benchmark, 50 rev/min");
    fixture f;
    fixture_init(&f, model, rpm);
    f.run.duration = 60.0;
    f.run.average_from = 10.0;
    CHECK(fixture_run(&f) == DS_OK);
    ds_groups g;
    ds_groups_compute(&f.phys, &g);
    const double V0 = f.phys.drive.rop, W0 = f.phys.drive.rotary_speed;
    CHECK(f.n_events == 0);
    CHECK_NEAR(f.last.bit_velocity, V0, 1e-12 * V0 + 1e-15);
    CHECK_NEAR(f.last.bit_speed, W0, 1e-12 * W0);
    CHECK_NEAR(f.last.delay, 2.0 * 3.14159265358979323846 / (6.0 * W0), 1e-9);
    CHECK_NEAR(f.last.doc, V0 * 2.0 * 3.14159265358979323846 / (6.0 * W0), 1e-12);
    CHECK_NEAR(f.last.wob, g.wob_nominal, 1e-6 * g.wob_nominal);
    CHECK_NEAR(f.last.tob, g.tob_nominal, 1e-6 * g.tob_nominal);
    CHECK_NEAR(f.last.wf, g.wf_max, 1e-9 * g.wf_max);
    /* the tool stays at its nominal compression A/(alpha K_b) + B/K_b */
    CHECK_NEAR(f.last.tool_contraction, 0.0, 1e-12);
    CHECK_NEAR(f.stats.contraction_max - f.stats.contraction_min, 0.0, 1e-12);
    CHECK_NEAR(f.stats.wob_mean, g.wob_nominal, 1e-6 * g.wob_nominal);
    CHECK_NEAR(f.stats.bit_velocity_max - f.stats.bit_velocity_min, 0.0, 1e-12);
    CHECK_NEAR(f.stats.regime_fraction[DS_REGIME_DRILLING], 1.0, 1e-12);
    /* efficiency of the nominal state: eps / (eps + mu xi l_n sigma / d_n0) */
    double dn0 = V0 * 2.0 * 3.14159265358979323846 / (6.0 * W0);
    CHECK_NEAR(f.stats.efficiency, 60e6 / (60e6 + 0.6 * 1.2e-3 * 60e6 / dn0), 1e-6);
}

int main(void) {
    check_nominal(DS_MODEL_BENCHMARK, 50.0);
    check_nominal(DS_MODEL_TOOL, 50.0);
    check_nominal(DS_MODEL_TOOL, 120.0);
    /* the nominal tool compression itself, from Eq. 18 */
    DS_CASE("the nominal tool compression itself, from Eq. 18");
    fixture f;
    fixture_init(&f, DS_MODEL_TOOL, 50.0);
    ds_params_resolve(&f.phys);
    ds_groups g;
    ds_groups_compute(&f.phys, &g);
    double Kb = f.phys.tool.spring_stiffness;
    CHECK_NEAR(g.nominal_contraction, g.tob_nominal / (g.alpha * Kb) + g.wob_nominal / Kb, 1e-15);
    return ds_test_finish();
}
