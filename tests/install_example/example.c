/* A separate program using the installed library through its public API:
 * load the installed paper configuration, run its ast_50 scenario for 60 s
 * and print the averages. */
#include <stdio.h>
#include <string.h>

#include <drillscope/drillscope.h>

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: example PAPER_INI\n");
        return 2;
    }
    if (strcmp(ds_version(), DRILLSCOPE_VERSION) != 0) {
        fprintf(stderr, "library %s, headers %s\n", ds_version(), DRILLSCOPE_VERSION);
        return 1;
    }
    ds_config *cfg = NULL;
    ds_scenario sc;
    ds_error err;
    const char *sets[] = {"run.duration=60s", "run.average_from=30s"};
    if (ds_config_load(argv[1], &cfg, &err) != DS_OK ||
        ds_config_resolve(cfg, "ast_50", sets, 2, &sc, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        ds_config_free(cfg);
        return 1;
    }
    ds_config_free(cfg);
    ds_sim *sim = NULL;
    if (ds_sim_create(&sc.phys, &sc.run, NULL, &sim, &err) != DS_OK || ds_sim_run(sim, &err) < 0) {
        fprintf(stderr, "%s\n", err.message);
        ds_sim_free(sim);
        return 1;
    }
    ds_sim_stats st;
    ds_sim_get_stats(sim, &st);
    ds_sim_free(sim);
    printf("drillscope %s: wob_mean_kN %.3f efficiency %.4f steps %lld\n", ds_version(),
           st.wob_mean / 1e3, st.efficiency, st.steps);
    return st.steps > 0 && st.wob_mean > 0 ? 0 : 1;
}
