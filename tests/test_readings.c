/* The two readings of the E-S diagram (docs/model.md section 6): they agree
 * on the nominal solution, and where the bit sticks torsionally the
 * time-averaged depth of cut exceeds the angle-averaged (kinematic) one by
 * exactly what the frozen stretch adds: its time share times its frozen
 * depth of cut, checked against the run's own samples. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_record.h"
#include "ds_test.h"
#include "sim_fixture.h"

static void test_nominal_agree(void) {
    for (int m = 0; m < 2; m++) {
        fixture f;
        fixture_init(&f, m ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK, 50.0);
        f.run.duration = 20.0;
        f.run.average_from = 5.0;
        memset(&f.run.initial, 0, sizeof f.run.initial); /* on the nominal solution */
        CHECK(fixture_run(&f) == DS_OK);
        const ds_sim_stats *st = &f.stats;
        CHECK_NEAR(st->efficiency_time_averaged_doc, st->efficiency, 1e-9 * st->efficiency);
        CHECK_NEAR(st->mse_time_averaged_doc, st->mse, 1e-9 * st->mse);
        CHECK_NEAR(st->drilling_strength_time_averaged_doc, st->drilling_strength,
                   1e-9 * st->drilling_strength);
        /* nothing fluctuates: the intervals vanish and the run is settled */
        CHECK(st->ci95[DS_AVG_EFFICIENCY] < 1e-9 && st->ci95[DS_AVG_WOB] < 1e-6);
        CHECK(st->settled && st->torsional_stick_fraction == 0.0);
    }
}

/* Trapezoid time integral of the samples' depth of cut over [t0, t1]. */
static double doc_integral(const ds_record *r, double t0, double t1) {
    double sum = 0.0;
    for (size_t i = 0; i + 1 < r->n_samples; i++) {
        const ds_sample *a = &r->samples[i], *b = &r->samples[i + 1];
        if (b->t <= t0 || a->t >= t1) continue;
        sum += 0.5 * (a->doc + b->doc) * (b->t - a->t);
    }
    return sum;
}

/* The benchmark with its bit slowed to 0.3 rev/min sticks torsionally once
 * for a stretch of known length; the depth of cut stays frozen through it. */
static void test_frozen_share(void) {
    ds_physical_params p;
    ds_run_settings run;
    ds_params_defaults(&p);
    ds_run_defaults(&run);
    p.drive.rotary_speed = 50.0 * RPM_TO_RAD_S;
    run.model = DS_MODEL_BENCHMARK;
    run.duration = 1.5;
    run.average_from = 0.0;
    run.step = 1e-4;
    run.sample_rate = 2e4;
    run.initial.bit_speed = -5.2;
    ds_params_resolve(&p);
    ds_record rec;
    ds_record_init(&rec);
    ds_error err;
    CHECK(ds_record_run(&p, &run, NULL, &rec, &err) == DS_OK);
    /* the torsional stick, from the located switches */
    double t_in = -1.0, t_out = -1.0;
    for (size_t i = 0; i < rec.n_events; i++) {
        if (rec.events[i].to == DS_REGIME_TORSIONAL_STICK && t_in < 0) t_in = rec.events[i].t;
        if (rec.events[i].from == DS_REGIME_TORSIONAL_STICK && t_out < 0) t_out = rec.events[i].t;
    }
    CHECK(t_in > 0.0 && t_out > t_in);
    const ds_sim_stats *st = &rec.stats;
    const double T = st->window, f = (t_out - t_in) / T;
    CHECK_NEAR(st->torsional_stick_fraction, f, 1e-9);
    CHECK(f > 0.05); /* a stretch that matters */
    /* frozen: every sample inside has the same depth of cut */
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < rec.n_samples; i++)
        if (rec.samples[i].t > t_in && rec.samples[i].t < t_out) {
            lo = fmin(lo, rec.samples[i].doc);
            hi = fmax(hi, rec.samples[i].doc);
        }
    CHECK(hi - lo < 1e-12 && hi > 0.0);
    const double d_frozen = 0.5 * (lo + hi);
    /* the run's time average against the samples: moving part plus the
     * frozen depth of cut held for the stick's time share */
    const double moving = doc_integral(&rec, 0.0, t_in) + doc_integral(&rec, t_out, T);
    const double expected = (moving + d_frozen * (t_out - t_in)) / T;
    CHECK_NEAR(st->doc_mean, expected, 2e-4 * expected);
    /* the readings differ by the ratio of the depths of cut, nothing else:
     * eta_ta / eta_kin = n <d_n> / (2 pi V_0 / Omega_0) */
    const double n = (double)p.bit.blades;
    const double d_kin = 2.0 * 3.14159265358979323846 * p.drive.rop / p.drive.rotary_speed;
    CHECK_NEAR(st->efficiency_time_averaged_doc / st->efficiency, n * st->doc_mean / d_kin, 1e-12);
    /* and the frozen stretch is what inflates the time-averaged one: without
     * it (the moving part over the moving time) the reading is lower by the
     * frozen share's weight */
    const double d_moving = moving / (T - (t_out - t_in));
    CHECK_NEAR(n * st->doc_mean, n * ((1.0 - f) * d_moving + f * d_frozen),
               2e-4 * n * st->doc_mean);
    printf("torsional stick %.4f s of %.2f s (share %.3f): n<d_n> %.4f mm = (1 - f) %.4f + f %.4f; "
           "kinematic %.4f mm\n",
           t_out - t_in, T, f, n * st->doc_mean * 1e3, n * d_moving * 1e3, n * d_frozen * 1e3,
           d_kin * 1e3);
    ds_record_free(&rec);
}

int main(void) {
    DS_RUN(test_nominal_agree);
    DS_RUN(test_frozen_share);
    return ds_test_finish();
}
