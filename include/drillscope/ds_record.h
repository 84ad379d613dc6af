/* ds_record: a simulation's samples kept in memory, for figures.
 *
 * ds_record_run runs one simulation to its end and keeps every sample (at the
 * run's sample_rate) and every regime switch; plots and the report read the
 * arrays.  The record owns its memory (ds_record_free). */
#ifndef DS_RECORD_H
#define DS_RECORD_H

#include <stddef.h>

#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_record {
    ds_sample *samples; /* n_samples, in time order */
    size_t n_samples, cap_samples;
    ds_event *events; /* n_events regime switches */
    size_t n_events, cap_events;
    ds_sim_stats stats; /* averages over the run's window, status */
    ds_groups groups;   /* the run's dimensionless groups and scales */
    int status;         /* DS_OK or the DS_STOP_* code that ended the run */
} ds_record;

void ds_record_init(ds_record *r);
void ds_record_free(ds_record *r);

/* Runs the simulation and records it.  Returns DS_OK, a DS_STOP_* code (the
 * record holds everything up to the stop and stats.message says why), or an
 * error < 0.  cancel may be NULL. */
int ds_record_run(const ds_physical_params *p, const ds_run_settings *run,
                  const volatile int *cancel, ds_record *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
