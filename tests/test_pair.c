/* Two runs stepped together (ds_sim_run_pair) come out as each alone
 * (ds_sim_run) to the bit: statistics and final state, for both models, in
 * every regime, with early stops and with a run that stops (bit bounce)
 * while its partner goes on, on the baseline and the AVX2 instances. */
#include <stdio.h>
#include <string.h>

#include "ds_test.h"
#include "sim_fixture.h"
#include "sim_isa.h"

typedef struct outcome {
    int rc;
    ds_sim_stats stats;
    ds_sample last;
} outcome;

static void finish(ds_sim *sim, int rc, outcome *o) {
    o->rc = rc;
    ds_sim_get_stats(sim, &o->stats);
    ds_sim_current(sim, &o->last);
}

static int create(const fixture *f, int avx2, ds_sim **sim) {
    ds_error err;
    fixture g = *f;
    ds_params_resolve(&g.phys);
    int rc = ds_sim_create(&g.phys, &g.run, NULL, sim, &err);
    if (rc == DS_OK) ds_sim_use_avx2(*sim, avx2);
    return rc;
}

/* f and g alone, then together; 1 when all agree to the bit. */
static int same_alone_and_paired(const fixture *f, const fixture *g, int avx2, long long *steps) {
    const fixture *fx[2] = {f, g};
    outcome alone[2], paired[2];
    memset(alone, 0, sizeof alone); /* the padding too: compared with memcmp */
    memset(paired, 0, sizeof paired);
    ds_sim *sim[2] = {NULL, NULL};
    ds_error err[2];
    for (int l = 0; l < 2; l++) {
        if (create(fx[l], avx2, &sim[l]) != DS_OK) return 0;
        finish(sim[l], ds_sim_run(sim[l], &err[l]), &alone[l]);
        ds_sim_free(sim[l]);
    }
    for (int l = 0; l < 2; l++)
        if (create(fx[l], avx2, &sim[l]) != DS_OK) return 0;
    int rc[2];
    ds_sim_run_pair(sim[0], sim[1], rc, &err[0], &err[1]);
    for (int l = 0; l < 2; l++) {
        finish(sim[l], rc[l], &paired[l]);
        ds_sim_free(sim[l]);
    }
    int same = 1;
    for (int l = 0; l < 2; l++) {
        same &= alone[l].rc == paired[l].rc;
        same &= memcmp(&alone[l].stats, &paired[l].stats, sizeof alone[l].stats) == 0;
        same &= memcmp(&alone[l].last, &paired[l].last, sizeof alone[l].last) == 0;
        *steps += alone[l].stats.steps;
    }
    if (!same)
        fprintf(stderr, "differ: rc %d/%d %d/%d, <W> %.17g/%.17g %.17g/%.17g\n", alone[0].rc,
                paired[0].rc, alone[1].rc, paired[1].rc, alone[0].stats.wob_mean,
                paired[0].stats.wob_mean, alone[1].stats.wob_mean, paired[1].stats.wob_mean);
    return same;
}

int main(void) {
    long long steps = 0;
    for (int avx2 = 0; avx2 < 2; avx2++) {
        DS_CASE(avx2 ? "paired as alone, AVX2 step" : "paired as alone, baseline step");
        for (int m = 0; m < 2; m++) {
            const ds_model_kind model = m ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK;
            fixture f, g;
            /* stick/slip limit cycles at two speeds and feeds: different
             * regimes in the two lanes most of the time */
            fixture_init(&f, model, 50.0);
            fixture_init(&g, model, 70.0);
            f.run.duration = g.run.duration = 150.0;
            f.run.average_from = g.run.average_from = 75.0;
            f.run.initial.bit_velocity = 1e-3;
            g.run.initial.bit_velocity = 2e-3;
            g.phys.drive.rop = 30.0 * FT_PER_HR;
            CHECK(same_alone_and_paired(&f, &g, avx2, &steps));
            /* runs of different lengths: one finishes alone */
            g.run.duration = 100.0;
            CHECK(same_alone_and_paired(&f, &g, avx2, &steps));
            /* an early stop in one lane */
            fixture e = f;
            e.run.duration = 400.0;
            e.run.average_from = 200.0;
            e.run.early_stop_tolerance = 0.02;
            e.run.early_stop_min_window = 10.0;
            e.run.early_stop_averages = 1u << DS_AVG_WOB;
            CHECK(same_alone_and_paired(&e, &g, avx2, &steps));
            /* a run that bounces early while its partner goes on */
            fixture bounce;
            fixture_init(&bounce, model, 50.0);
            bounce.phys.drive.rop = 10.0 * FT_PER_HR;
            bounce.run.initial.bit_velocity = 0.035;
            bounce.run.duration = 40.0;
            bounce.run.average_from = 20.0;
            CHECK(same_alone_and_paired(&f, &bounce, avx2, &steps));
            CHECK(same_alone_and_paired(&bounce, &f, avx2, &steps));
        }
    }
    /* runs of the two models cannot share lanes: they run in turn */
    DS_CASE("different models run in turn");
    fixture f, g;
    fixture_init(&f, DS_MODEL_TOOL, 50.0);
    fixture_init(&g, DS_MODEL_BENCHMARK, 50.0);
    f.run.duration = g.run.duration = 60.0;
    f.run.average_from = g.run.average_from = 30.0;
    f.run.initial.bit_velocity = g.run.initial.bit_velocity = 1e-3;
    CHECK(same_alone_and_paired(&f, &g, 1, &steps));
    CHECK(steps > 500000); /* the comparisons covered many steps */
    return ds_test_finish();
}
