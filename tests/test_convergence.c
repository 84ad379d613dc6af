/* Convergence as the step shrinks: averages of the ast_50 limit cycle, and
 * the order of the method on a stretch without switches. */
#include <math.h>

#include "ds_test.h"
#include "sim_fixture.h"

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* state at the end of a short smooth run (no switch) at step h */
static int smooth_run(ds_model_kind model, double h, double duration, ds_sample *out) {
    fixture f;
    fixture_init_smooth(&f, model, h, duration);
    if (fixture_run(&f) != DS_OK) return -1;
    *out = f.last;
    return f.n_events;
}

int main(void) {
    /* 1. ast_50 averages: halving the default step changes them < 0.2 % */
    DS_CASE("ast_50 averages");
    fixture f1, f2;
    fixture_init(&f1, DS_MODEL_TOOL, 50.0);
    f1.run.initial.bit_velocity = 1e-3;
    f2 = f1;
    f2.run.step = f1.run.step / 2.0;
    CHECK(fixture_run(&f1) == DS_OK);
    CHECK(fixture_run(&f2) == DS_OK);
    printf("ast_50 wob %.6f kN / %.6f kN, efficiency %.6f / %.6f\n", f1.stats.wob_mean / 1e3,
           f2.stats.wob_mean / 1e3, f1.stats.efficiency, f2.stats.efficiency);
    CHECK(rel(f1.stats.wob_mean, f2.stats.wob_mean) < 2e-3);
    CHECK(rel(f1.stats.efficiency, f2.stats.efficiency) < 2e-3);
    CHECK(f1.stats.events > 100); /* it is a stick/slip limit cycle, not a trivial run */

    /* 2. order on a smooth stretch, both models */
    DS_CASE("order on a smooth stretch, both models");
    for (int model = 0; model < 2; model++) {
        const double T = 1.0, h0 = 8e-3;
        ds_sample ref = {0}, s[3];
        CHECK(smooth_run((ds_model_kind)model, h0 / 64.0, T, &ref) == 0);
        double err[3];
        for (int k = 0; k < 3; k++) {
            CHECK(smooth_run((ds_model_kind)model, h0 / (1 << k), T, &s[k]) == 0);
            err[k] = fixture_state_error(&s[k], &ref);
        }
        double p1 = log2(err[0] / err[1]), p2 = log2(err[1] / err[2]);
        printf("model %d: errors %.3e %.3e %.3e, observed orders %.2f %.2f (method: 3)\n", model,
               err[0], err[1], err[2], p1, p2);
        CHECK(p1 > 2.5 && p1 < 3.6);
        CHECK(p2 > 2.5 && p2 < 3.6);
    }
    return ds_test_finish();
}
