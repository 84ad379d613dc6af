/* Many random operating points, parameter sets and initial kicks: every run
 * either reaches its end or stops with a domain status (bit bounce, backward
 * rotation), never with an internal error (chattering regimes, a delay with
 * no solution, a singular system); finished runs have consistent averages. */
#include <math.h>
#include <stdlib.h>

#include "ds_test.h"
#include "sim_fixture.h"

/* a fixed sequence: the test sees the same cases every time */
static unsigned long long state = 0x9E3779B97F4A7C15ULL;
static double uniform(double a, double b) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return a + (b - a) * (double)(state >> 11) / 9007199254740992.0;
}

int main(void) {
    int finished = 0, stopped = 0;
    for (int k = 0; k < 250; k++) {
        fixture f;
        fixture_init(&f, k % 2 ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK, uniform(20.0, 200.0));
        f.phys.drive.rop = uniform(2.0, 100.0) * FT_PER_HR;
        f.run.duration = 60.0;
        f.run.average_from = 20.0; /* a transient window, on purpose */
        f.run.step = uniform(1e-3, 5e-3);
        f.run.initial.bit_velocity = uniform(-0.02, 0.05);
        f.run.initial.bit_speed = uniform(-0.8, 0.8) * f.phys.drive.rotary_speed;
        f.run.initial.tool_contraction = uniform(-0.01, 0.01);
        f.run.initial.bit_depth = uniform(-0.5, 0.5);
        if (k % 3 == 0) {
            f.phys.tool.spring_stiffness *= uniform(0.2, 5.0);
            f.phys.string.axial_damping *= uniform(0.1, 3.0);
            f.phys.bit.wearflat_length *= uniform(0.0, 2.0);
        }
        int rc = fixture_run(&f);
        if (rc < 0) fprintf(stderr, "case %d: internal error %s\n", k, ds_status_name(rc));
        CHECK(rc >= 0);
        if (rc == DS_OK) {
            finished++;
            const ds_sim_stats *st = &f.stats;
            double sum = 0.0;
            for (int r = 0; r < DS_REGIME_COUNT; r++) sum += st->regime_fraction[r];
            CHECK_NEAR(sum, 1.0, 1e-9);
            CHECK(isfinite(st->wob_mean) && st->wob_mean > 0.0);
            /* the wearflat never carries more than n a l_n sigma, the DOC is
             * never negative (bounces stop the run) */
            const ds_bit_params *b = &f.phys.bit;
            const double wf_max = b->blades * b->radius * b->wearflat_length * b->contact_strength;
            CHECK(st->wf_mean >= -1e-6 && st->wf_mean <= wf_max * (1.0 + 1e-12) + 1e-9);
            /* a bit at rest for the whole window has d_n = 0: its mean comes
             * from integrals whose rounding is ~1e-13 of the nominal DOC */
            CHECK(st->doc_mean >= -1e-12 && st->wc_mean >= -1e-3);
            CHECK(st->w_hold_mean >= 0.0);
            /* efficiency eps/E uses the nominal depth per revolution: above 1
             * only when the window is still a transient (the bit then drills
             * faster than V_0 on average); never zero or negative */
            CHECK(st->efficiency > 0.0);
            CHECK(st->bit_speed_min >= -1e-9); /* never backwards */
        } else {
            stopped++;
            CHECK(rc == DS_STOP_BIT_BOUNCE || rc == DS_STOP_BACKWARD_ROTATION);
        }
    }
    printf("%d runs finished, %d left the model's domain\n", finished, stopped);
    CHECK(finished > 100 && stopped > 0); /* both kinds are exercised */
    return ds_test_finish();
}
