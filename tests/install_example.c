/* A separate program using the installed library through its public API:
 * run the antistall-tool model at 50 rev/min for 60 s and print averages. */
#include <stdio.h>

#include <drillscope/ds_params.h>
#include <drillscope/ds_sim.h>

int main(void) {
    ds_physical_params p;
    ds_run_settings r;
    ds_params_defaults(&p);
    ds_run_defaults(&r);
    r.duration = 60.0;
    r.average_from = 30.0;
    r.initial.bit_velocity = 1e-3;
    ds_params_resolve(&p);
    ds_sim *sim;
    ds_error err;
    if (ds_sim_create(&p, &r, NULL, &sim, &err) != DS_OK || ds_sim_run(sim, &err) < 0) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    ds_sim_stats st;
    ds_sim_get_stats(sim, &st);
    ds_sim_free(sim);
    printf("wob_mean_kN %.3f efficiency %.4f steps %lld\n", st.wob_mean / 1e3, st.efficiency,
           st.steps);
    return st.steps > 0 && st.wob_mean > 0 ? 0 : 1;
}
