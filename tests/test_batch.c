/* Parallel batches give the same results whatever the thread count; the
 * ROP read-off interpolates the sweep. */
#include <math.h>
#include <string.h>

#include "drillscope/ds_batch.h"
#include "ds_test.h"

int main(void) {
    enum { N = 6 };
    ds_batch_job jobs[N];
    for (int i = 0; i < N; i++) {
        ds_params_defaults(&jobs[i].phys);
        ds_run_defaults(&jobs[i].run);
        jobs[i].phys.drive.rop = (4.0 + 6.0 * i) * 0.3048 / 3600.0;
        jobs[i].run.model = (i % 2) ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK;
        jobs[i].run.duration = 60.0;
        jobs[i].run.average_from = 30.0;
        jobs[i].run.initial.bit_velocity = 1e-3;
        ds_params_resolve(&jobs[i].phys);
    }
    ds_batch_result one[N], two[N], many[N];
    ds_error err;
    DS_CASE("results bit-identical for 1, 2 and 5 threads");
    CHECK(ds_batch_run(jobs, N, 1, one, NULL, NULL, NULL, &err) == DS_OK);
    CHECK(ds_batch_run(jobs, N, 2, two, NULL, NULL, NULL, &err) == DS_OK);
    CHECK(ds_batch_run(jobs, N, 5, many, NULL, NULL, NULL, &err) == DS_OK);
    for (int i = 0; i < N; i++) {
        CHECK(one[i].rc == DS_OK);
        CHECK(one[i].stats.steps > 0);
        /* bit for bit, not just close */
        CHECK(memcmp(&one[i].stats, &two[i].stats, sizeof one[i].stats) == 0);
        CHECK(memcmp(&one[i].stats, &many[i].stats, sizeof one[i].stats) == 0);
    }
    /* different jobs really differ (the check above is not vacuous) */
    DS_CASE("different jobs really differ");
    CHECK(one[0].stats.wob_mean != one[2].stats.wob_mean);

    /* a cancelled batch stops and says so */
    DS_CASE("a cancelled batch stops and says so");
    volatile int cancel = 1;
    CHECK(ds_batch_run(jobs, N, 2, two, &cancel, NULL, NULL, &err) == DS_STOP_INTERRUPTED);

    DS_CASE("read-off at a target WOB");
    const double rop[] = {4, 8, 12, 16}, wob[] = {70, 72, 76, 80};
    int spans = -1;
    CHECK_NEAR(ds_batch_rop_at_wob(rop, wob, 4, 75.0, &spans), 11.0, 1e-12);
    CHECK(spans == 0);
    CHECK_NEAR(ds_batch_rop_at_wob(rop, wob, 4, 70.0, NULL), 4.0, 1e-12);
    CHECK(isnan(ds_batch_rop_at_wob(rop, wob, 4, 90.0, &spans)) && spans == 0);
    DS_CASE("read-off across a failed point");
    const double gap[] = {70, 72, (double)NAN, 80};
    CHECK_NEAR(ds_batch_rop_at_wob(rop, gap, 4, 75.0, &spans), 8.0 + 8.0 * 3.0 / 8.0, 1e-12);
    CHECK(spans == 1);
    CHECK_NEAR(ds_batch_rop_at_wob(rop, gap, 4, 71.0, &spans), 6.0, 1e-12);
    CHECK(spans == 0); /* the bracket 4..8 holds no failed point */
    const double lead[] = {(double)NAN, 72, 76, 80};
    CHECK_NEAR(ds_batch_rop_at_wob(rop, lead, 4, 74.0, &spans), 10.0, 1e-12);
    CHECK(spans == 0);
    return ds_test_finish();
}
