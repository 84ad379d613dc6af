/* ds_batch: many independent simulations on a pool of threads.
 *
 * Each job is one (parameters, settings) pair; job i's result lands in
 * results[i] whatever thread ran it, and a simulation never depends on
 * another, so the results are identical for any thread count. */
#ifndef DS_BATCH_H
#define DS_BATCH_H

#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_batch_job {
    ds_physical_params phys; /* resolved */
    ds_run_settings run;
} ds_batch_job;

typedef struct ds_batch_result {
    int rc; /* ds_sim_run's code: DS_OK, DS_STOP_* (> 0) or an error (< 0) */
    ds_sim_stats stats;
    char error[DS_ERROR_MESSAGE_MAX]; /* the message when rc < 0 */
    int warm;                         /* ds_batch_run_chains: 1 when the run started where the one
                                         before it ended (with the shortened transient) */
} ds_batch_result;

/* Called from worker threads, one call at a time, after job `index`
 * finished (its result is in place); done of total jobs have finished. */
typedef void (*ds_batch_progress_fn)(int index, int done, int total, void *user);

/* Runs n jobs on `threads` threads (0: one per online core).  Returns DS_OK
 * when every job ran (their own outcomes are in results), DS_STOP_INTERRUPTED
 * if cancel became nonzero, or DS_ERR_NOMEM/DS_ERR_INTERNAL. */
int ds_batch_run(const ds_batch_job *jobs, int n, int threads, ds_batch_result *results,
                 const volatile int *cancel, ds_batch_progress_fn progress, void *user,
                 ds_error *err);

/* ds_batch_run for chains of runs (a map's warm start).  Job i with
 * after[i] = k >= 0 runs after job k, on the same thread, and starts where
 * k ended (ds_sim_perturbation) instead of at its own initial state, with
 * its transient cut to `transient` seconds: its averaging window keeps its
 * length (duration - average_from) and starts at `transient` (when that is
 * earlier than its own average_from).  Each job follows at most one other,
 * and an earlier one (after[i] < i); after[i] = -1 starts a chain.  A job
 * whose predecessor failed or was not run, or whose warm start fails (the
 * state lies outside its own model's domain, or the run stops), runs as
 * given: results[i].warm says which.  Chains run in parallel; the results do
 * not depend on the thread count.  Returns as ds_batch_run. */
int ds_batch_run_chains(const ds_batch_job *jobs, const int *after, int n, double transient,
                        int threads, ds_batch_result *results, const volatile int *cancel,
                        ds_batch_progress_fn progress, void *user, ds_error *err);

/* Number of online cores (at least 1). */
int ds_batch_default_threads(void);

/* The prescribed ROP at which a sweep's averaged WOB first crosses wob:
 * linear interpolation between the bracketing points (rop and wob_mean in
 * any consistent units, rop increasing).  Failed points (wob_mean NaN) are
 * skipped: the bracket is then the nearest points that ran on either side,
 * and *spans_failed (may be NULL) is set to 1 when failed points lie between
 * them.  NaN if the curve does not reach wob. */
double ds_batch_rop_at_wob(const double *rop, const double *wob_mean, int n, double wob,
                           int *spans_failed);

#ifdef __cplusplus
}
#endif
#endif
