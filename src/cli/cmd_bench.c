/* drillscope bench: speed figures printed, never asserted (machines are
 * shared and noisy; CI runs the tests, people read these). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "drillscope/ds_animate.h"
#include "drillscope/ds_clock.h"
#include "drillscope/ds_plot.h"
#include "drillscope/ds_render_bench.h"
#include "drillscope/ds_sim.h"

/* Best of `repeats` wall times of one run; fills stats of the last run. */
static int time_run(const ds_scenario *s, int repeats, double *best, ds_sim_stats *st) {
    *best = HUGE_VAL;
    for (int k = 0; k < repeats; k++) {
        ds_sim *sim;
        ds_error err;
        double t0 = ds_clock_seconds();
        int rc = ds_sim_create(&s->phys, &s->run, NULL, &sim, &err);
        if (rc == DS_OK) rc = ds_sim_run(sim, &err);
        double t1 = ds_clock_seconds();
        if (rc < 0) {
            fprintf(stderr, "bench: %s: %s\n", s->name, err.message);
            ds_sim_free(sim);
            return rc;
        }
        ds_sim_get_stats(sim, st);
        ds_sim_free(sim);
        if (t1 - t0 < *best) *best = t1 - t0;
    }
    return DS_OK;
}

static void print_step_cost(const ds_scenario *s, const char *start, double t,
                            const ds_sim_stats *st) {
    printf("  %-10s %s model, %s %6.1f ns/step (%lld steps, %lld switches)\n", s->name,
           s->run.model == DS_MODEL_TOOL ? "tool     " : "benchmark", start,
           t / (double)st->steps * 1e9, st->steps, st->events);
}

static void help(void) {
    printf("usage: drillscope bench [CONFIG] [--no-render]\n\n"
           "Prints nanoseconds per integrator step for both models, in their stick/slip\n"
           "limit cycles and on their nominal solutions (where no switch occurs), the wall\n"
           "time of every scenario in CONFIG (default configs/paper.ini), how far the\n"
           "averages of ast_50 move when the step is halved, and the rendering figures (PNG\n"
           "encode, canvas figure, heatmaps with contours).  Timings are the best of several\n"
           "runs on one core.\n");
}

int ds_cmd_bench(int argc, char **argv) {
    const char *config = "configs/paper.ini";
    int render = 1;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            help();
            return DS_EXIT_OK;
        } else if (strcmp(argv[i], "--no-render") == 0) {
            render = 0;
        } else if (argv[i][0] != '-') {
            config = argv[i];
        } else {
            ds_cli_error("bench", "unknown option '%s' (see --help)", argv[i]);
            return DS_EXIT_USAGE;
        }
    }
    ds_config *cfg = NULL;
    ds_error err;
    if (ds_config_load(config, &cfg, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return DS_EXIT_USAGE;
    }
    printf("simulation (one core, best of 5)\n");
    /* per-step cost of each model: the 50 rev/min scenario of each */
    const char *per_step[] = {"bm_50", "ast_50"};
    for (int k = 0; k < 2; k++) {
        ds_scenario s;
        if (ds_config_resolve(cfg, per_step[k], NULL, 0, &s, &err) != DS_OK) {
            fprintf(stderr, "%s\n", err.message);
            continue;
        }
        double t;
        ds_sim_stats st;
        if (time_run(&s, 5, &t, &st) != DS_OK) continue;
        print_step_cost(&s, "limit cycle:     ", t, &st);
        /* the same run started on its nominal solution stays there: no
         * switches, every branch predictable, the step's cost alone */
        memset(&s.run.initial, 0, sizeof s.run.initial);
        if (time_run(&s, 5, &t, &st) != DS_OK) continue;
        print_step_cost(&s, "nominal solution:", t, &st);
    }
    printf("wall time per scenario of %s (best of 3)\n", config);
    for (int i = 0; i < ds_config_scenario_count(cfg); i++) {
        ds_scenario s;
        if (ds_config_resolve(cfg, ds_config_scenario_name(cfg, i), NULL, 0, &s, &err) != DS_OK) {
            fprintf(stderr, "%s\n", err.message);
            continue;
        }
        double t;
        ds_sim_stats st;
        if (time_run(&s, 3, &t, &st) != DS_OK) continue;
        /* the same run at half the step: how converged are the averages? */
        ds_scenario half = s;
        half.run.step *= 0.5;
        double t2;
        ds_sim_stats st2;
        if (time_run(&half, 1, &t2, &st2) != DS_OK) continue;
        printf("  %-10s %6.0f s simulated in %8.2f ms at step %.3g ms; halving the step moves "
               "<W> by %.3f %%, efficiency by %.3f %%\n",
               s.name, s.run.duration, t * 1e3, s.run.step * 1e3,
               100.0 * fabs(st2.wob_mean - st.wob_mean) / st.wob_mean,
               100.0 * fabs(st2.efficiency - st.efficiency) / st.efficiency);
    }
    ds_config_free(cfg);
    if (render) {
        printf("rendering\n");
        if (ds_bench_render_base(stdout, &err) != DS_OK || ds_bench_plot(stdout, &err) != DS_OK ||
            ds_bench_heatmap(stdout, &err) != DS_OK || ds_bench_animation(stdout, &err) != DS_OK) {
            fprintf(stderr, "bench: %s\n", err.message);
            return ds_cli_exit_code(err.code);
        }
    }
    return DS_EXIT_OK;
}
