/* Parallel batches give the same results whatever the thread count; the
 * ROP read-off interpolates the sweep; the approximations a map can ask
 * for: an early stop ends a run once its averages have settled, a chain
 * starts each run where the one before it ended. */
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

    DS_CASE("an early stop ends a run once its averages have settled");
    {
        ds_batch_job e; /* the tool at 50 rev/min and 20 ft/hr, 400 s averaged after 200 s */
        ds_params_defaults(&e.phys);
        ds_run_defaults(&e.run);
        e.run.initial.bit_velocity = 1e-3;
        ds_params_resolve(&e.phys);
        ds_batch_job f = e;
        f.run.early_stop_tolerance = 0.01;
        f.run.early_stop_min_window = 20.0;
        f.run.early_stop_averages = 1u << DS_AVG_WOB | 1u << DS_AVG_EFFICIENCY;
        ds_batch_result full, early;
        CHECK(ds_batch_run(&e, 1, 1, &full, NULL, NULL, NULL, &err) == DS_OK);
        CHECK(ds_batch_run(&f, 1, 1, &early, NULL, NULL, NULL, &err) == DS_OK);
        CHECK(full.rc == DS_OK && !full.stats.stopped_early && full.stats.t_end == 400.0);
        CHECK(early.rc == DS_OK && early.stats.status == DS_OK && early.stats.stopped_early);
        /* at a check, after the minimum window, before the end */
        CHECK(early.stats.t_end >= 220.0 && early.stats.t_end < 400.0);
        CHECK_NEAR(early.stats.window, early.stats.t_end - 200.0, 1e-9);
        CHECK(early.stats.steps < full.stats.steps);
        /* the judged averages are as settled as asked, and near the full run's */
        CHECK(early.stats.ci95[DS_AVG_WOB] <= 0.01 * early.stats.wob_mean);
        CHECK(early.stats.ci95[DS_AVG_EFFICIENCY] <= 0.01 * early.stats.efficiency);
        CHECK(fabs(early.stats.wob_mean / full.stats.wob_mean - 1.0) <= 0.01);
        CHECK(fabs(early.stats.efficiency / full.stats.efficiency - 1.0) <= 0.01);
        /* an impossible tolerance never stops it: the full run to the bit */
        f.run.early_stop_tolerance = 1e-12;
        CHECK(ds_batch_run(&f, 1, 1, &early, NULL, NULL, NULL, &err) == DS_OK);
        CHECK(!early.stats.stopped_early && early.stats.wob_mean == full.stats.wob_mean);
        /* and a tolerance that judges nothing is refused */
        f.run.early_stop_averages = 0;
        CHECK(ds_batch_run(&f, 1, 1, &early, NULL, NULL, NULL, &err) == DS_OK);
        CHECK(early.rc == DS_ERR_RANGE && strstr(early.error, "judges no average"));
    }

    DS_CASE("a perturbation reads back as the initial state");
    for (int m = 0; m < 2; m++) {
        ds_batch_job a = jobs[m];
        a.run.duration = 35.0;
        ds_sim *sim = NULL, *again = NULL;
        CHECK(ds_sim_create(&a.phys, &a.run, NULL, &sim, &err) == DS_OK);
        CHECK(sim && ds_sim_run(sim, &err) == DS_OK);
        ds_batch_job b = a;
        if (sim) ds_sim_perturbation(sim, &b.run.initial);
        CHECK(ds_sim_create(&b.phys, &b.run, NULL, &again, &err) == DS_OK);
        ds_sample end, start;
        if (sim && again) {
            ds_sim_current(sim, &end);
            ds_sim_current(again, &start);
            /* the same velocities, contraction and depth perturbation */
            CHECK_NEAR(start.bit_velocity, end.bit_velocity, 1e-12);
            CHECK_NEAR(start.bit_speed, end.bit_speed, 1e-12);
            CHECK_NEAR(start.tool_contraction, end.tool_contraction, 1e-15);
            CHECK_NEAR(start.bit_depth, end.bit_depth, 1e-15);
            CHECK(m == 0 || fabs(end.tool_contraction) > 1e-6); /* not a trivial one */
        }
        ds_sim_free(sim);
        ds_sim_free(again);
    }

    DS_CASE("chains: warm starts, cold restarts after a failure, any thread count");
    {
        enum { C = 5 };
        ds_batch_job ch[C];
        for (int i = 0; i < C; i++) {
            ch[i] = jobs[1];
            ch[i].phys.drive.rotary_speed = (50.0 + 5.0 * i) * 0.10471975511965977; /* rpm */
            ch[i].run.duration = 60.0;
            ch[i].run.average_from = 30.0;
        }
        /* job 2 cannot run (its step is too long for the delay), so job 3
         * after it starts cold */
        ch[2].run.step = 0.5;
        const int after[C] = {-1, 0, 1, 2, -1};
        ds_batch_result a[C], b[C], alone[C];
        CHECK(ds_batch_run_chains(ch, after, C, 10.0, 1, a, NULL, NULL, NULL, &err) == DS_OK);
        CHECK(ds_batch_run_chains(ch, after, C, 10.0, 3, b, NULL, NULL, NULL, &err) == DS_OK);
        CHECK(ds_batch_run(ch, C, 2, alone, NULL, NULL, NULL, &err) == DS_OK);
        for (int i = 0; i < C; i++)
            CHECK(memcmp(&a[i].stats, &b[i].stats, sizeof a[i].stats) == 0 &&
                  a[i].warm == b[i].warm);
        CHECK(!a[0].warm && a[1].warm && a[2].rc == DS_ERR_RANGE && !a[2].warm);
        CHECK(!a[3].warm && !a[4].warm);
        /* a warm run averages after the transient, over the window it had */
        CHECK_NEAR(a[1].stats.t_end, 40.0, 1e-9);
        CHECK_NEAR(a[1].stats.window, 30.0, 1e-9);
        CHECK(a[1].stats.wob_mean != alone[1].stats.wob_mean);
        /* the cold ones are the runs alone, to the bit */
        CHECK(memcmp(&a[0].stats, &alone[0].stats, sizeof a[0].stats) == 0);
        CHECK(memcmp(&a[3].stats, &alone[3].stats, sizeof a[3].stats) == 0);
        CHECK(memcmp(&a[4].stats, &alone[4].stats, sizeof a[4].stats) == 0);
        /* a job cannot follow a later one, nor two jobs the same one */
        const int backwards[C] = {1, -1, -1, -1, -1}, twice[C] = {-1, 0, 0, -1, -1};
        CHECK(ds_batch_run_chains(ch, backwards, C, 10.0, 1, a, NULL, NULL, NULL, &err) ==
              DS_ERR_INTERNAL);
        CHECK(ds_batch_run_chains(ch, twice, C, 10.0, 1, a, NULL, NULL, NULL, &err) ==
              DS_ERR_INTERNAL);
        CHECK(ds_batch_run_chains(ch, after, C, -1.0, 1, a, NULL, NULL, NULL, &err) ==
              DS_ERR_RANGE);
    }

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
