/* bench_sim: what a step of the integrator costs, and how converged the
 * scenarios' averages are at their step. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drillscope/ds_sim.h"
#include "ds_bench.h"
#include "ds_clock.h"

/* Best of `repeats` wall times of one run; fills stats of the last run. */
static int time_run(const ds_scenario *s, int repeats, double *best, ds_sim_stats *st,
                    ds_error *err) {
    *best = HUGE_VAL;
    for (int k = 0; k < repeats; k++) {
        ds_sim *sim = NULL;
        double t0 = ds_clock_seconds();
        int rc = ds_sim_create(&s->phys, &s->run, NULL, &sim, err);
        if (rc == DS_OK) rc = ds_sim_run(sim, err);
        double t1 = ds_clock_seconds();
        if (rc < 0) {
            ds_sim_free(sim);
            return rc;
        }
        ds_sim_get_stats(sim, st);
        ds_sim_free(sim);
        if (t1 - t0 < *best) *best = t1 - t0;
    }
    return DS_OK;
}

static void print_step_cost(FILE *out, const ds_scenario *s, const char *start, double t,
                            const ds_sim_stats *st) {
    fprintf(out, "  %-10s %s model, %s %6.1f ns/step (%lld steps, %lld switches)\n", s->name,
            s->run.model == DS_MODEL_TOOL ? "tool     " : "benchmark", start,
            t / (double)st->steps * 1e9, st->steps, st->events);
}

int ds_bench_simulation(const ds_config *cfg, const char *config_name, FILE *out, ds_error *err) {
    fprintf(out, "simulation (one core, best of 5)\n");
    /* per-step cost of each model: the 50 rev/min scenario of each */
    static const char *const per_step[] = {"bm_50", "ast_50"};
    for (int k = 0; k < 2; k++) {
        ds_scenario s;
        int rc = ds_config_resolve(cfg, per_step[k], NULL, 0, &s, err);
        double t;
        ds_sim_stats st;
        if (rc == DS_OK) rc = time_run(&s, 5, &t, &st, err);
        if (rc != DS_OK) return rc;
        print_step_cost(out, &s, "limit cycle:     ", t, &st);
        /* the same run started on its nominal solution stays there: no
         * switches, every branch predictable, the step's cost alone */
        memset(&s.run.initial, 0, sizeof s.run.initial);
        rc = time_run(&s, 5, &t, &st, err);
        if (rc != DS_OK) return rc;
        print_step_cost(out, &s, "nominal solution:", t, &st);
    }
    fprintf(out, "wall time per scenario of %s (best of 3)\n", config_name);
    for (int i = 0; i < ds_config_scenario_count(cfg); i++) {
        ds_scenario s;
        int rc = ds_config_resolve(cfg, ds_config_scenario_name(cfg, i), NULL, 0, &s, err);
        double t, t2;
        ds_sim_stats st, st2;
        if (rc == DS_OK) rc = time_run(&s, 3, &t, &st, err);
        /* the same run at half the step: how converged are the averages? */
        ds_scenario half = s;
        half.run.step *= 0.5;
        if (rc == DS_OK) rc = time_run(&half, 1, &t2, &st2, err);
        if (rc != DS_OK) return rc;
        fprintf(out,
                "  %-10s %6.0f s simulated in %8.2f ms at step %.3g ms; halving the step moves "
                "<W> by %.3f %%, efficiency by %.3f %%\n",
                s.name, s.run.duration, t * 1e3, s.run.step * 1e3,
                100.0 * fabs(st2.wob_mean - st.wob_mean) / st.wob_mean,
                100.0 * fabs(st2.efficiency - st.efficiency) / st.efficiency);
    }
    return DS_OK;
}
