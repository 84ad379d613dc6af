/* The integrator's step exists as a baseline x86-64 and an AVX2 instance;
 * both must give the same trajectories to the bit (same operations, same
 * order, no fused multiply-adds), for both models, in every regime, with
 * switches and samples along the way. */
#include <stdio.h>
#include <string.h>

#include "sim_isa.h"
#include "ds_test.h"
#include "sim_fixture.h"

typedef struct trace {
    ds_sim_stats stats;
    ds_sample last;
    double sample_sum; /* every sample's fields, summed in order */
    long samples;
    int events;
} trace;

static void on_sample(const ds_sample *o, void *user) {
    trace *t = user;
    t->sample_sum += o->wob + o->tob + o->bit_velocity + o->bit_speed + o->doc + o->delay;
    t->samples++;
}

static void on_event(const ds_event *e, void *user) {
    trace *t = user;
    t->events++;
    t->sample_sum += e->t;
}

static int run(fixture *f, int avx2, trace *t, int *used_avx2) {
    memset(t, 0, sizeof *t);
    ds_params_resolve(&f->phys);
    ds_sim_options opt = {0};
    opt.on_sample = on_sample;
    opt.sample_user = t;
    opt.on_event = on_event;
    opt.event_user = t;
    ds_sim *sim = NULL;
    ds_error err;
    int rc = ds_sim_create(&f->phys, &f->run, &opt, &sim, &err);
    if (rc != DS_OK) return rc;
    *used_avx2 = ds_sim_use_avx2(sim, avx2);
    rc = ds_sim_run(sim, &err);
    ds_sim_get_stats(sim, &t->stats);
    ds_sim_current(sim, &t->last);
    ds_sim_free(sim);
    return rc;
}

int main(void) {
    const ds_model_kind models[2] = {DS_MODEL_BENCHMARK, DS_MODEL_TOOL};
    const double rpm[2] = {50.0, 120.0};
    int compared = 0, with_avx2 = 0, switches = 0;
    for (int m = 0; m < 2; m++) {
        for (int k = 0; k < 2; k++) {
            fixture f;
            fixture_init(&f, models[m], rpm[k]);
            f.run.duration = 120.0;
            f.run.average_from = 60.0;
            f.run.initial.bit_velocity = 1e-3;
            trace base, wide;
            int used = -1, used_wide = -1;
            CHECK(run(&f, 0, &base, &used) == DS_OK);
            CHECK(used == 0);
            CHECK(run(&f, 1, &wide, &used_wide) == DS_OK);
            with_avx2 += used_wide;
            CHECK(base.stats.steps > 1000);
            switches += base.events;
            CHECK(base.samples > 1000);
            /* bit for bit */
            CHECK(memcmp(&base.stats, &wide.stats, sizeof base.stats) == 0);
            CHECK(memcmp(&base.last, &wide.last, sizeof base.last) == 0);
            CHECK(base.sample_sum == wide.sample_sum && base.samples == wide.samples);
            CHECK(base.events == wide.events);
            compared++;
        }
    }
    CHECK(switches > 100); /* the comparison covers the switches too */
    printf("%d runs compared, %d with the AVX2 step%s\n", compared, with_avx2,
           with_avx2 ? "" : " (this CPU has no AVX2: both runs used the baseline step)");
    return ds_test_finish();
}
