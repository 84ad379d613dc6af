/* ds_workers: jobs shared out to worker processes that each keep a state
 * from one job to the next.
 *
 * Why processes and not threads: llvmpipe rasterises the scenes of every GL
 * context of a process one at a time (its rasteriser belongs to the
 * process's one screen), so two rendering threads wait for each other;
 * processes do not.  A worker is a fork of the caller: it sees the caller's
 * memory as it was at ds_workers_start, and hands back only each job's
 * status, error and a fixed-size result record (in shared memory).
 *
 * Precondition: no GL context may have been created in the calling process
 * before ds_workers_start (OSMesa's state does not survive a fork), and the
 * caller should have no other threads running (only the forking thread
 * exists in a worker).  Linux and POSIX (fork, mmap, waitpid).
 *
 * Jobs are claimed, not dealt: worker w starts at job w * jobs / workers
 * and goes on in order, taking every job nobody has taken, then wraps
 * around; neighbouring jobs (the chunks of one animation) thus tend to
 * share a worker and its state, and a slow job holds up no one.  What a
 * job computes must not depend on which worker runs it. */
#ifndef DS_WORKERS_H
#define DS_WORKERS_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { DS_WORKERS_MAX = 64 };

typedef struct ds_workers_spec {
    int jobs;           /* >= 0 */
    int workers;        /* processes, 1..DS_WORKERS_MAX (capped at jobs) */
    size_t result_size; /* bytes of each job's result record (may be 0) */
    void *user;         /* passed to the callbacks (in the worker's copy of memory) */
    /* In a worker, before its first job: its state (NULL allowed).  A
     * worker whose init fails runs no job (the others take them); when no
     * worker starts, ds_workers_finish returns the first init error. */
    int (*init)(void *user, int worker, void **state, ds_error *err);
    /* Runs job j, writing its result record (zeroed before).  *units may be
     * incremented as work gets done (progress, read by the caller);
     * *cancel turns nonzero when the caller asks to stop.  Returns DS_OK or
     * an error code (err set). */
    int (*run)(void *user, void *state, int job, void *result, volatile int *units,
               const volatile int *cancel, ds_error *err);
    /* In a worker, after its last job (NULL allowed). */
    void (*fini)(void *user, void *state);
} ds_workers_spec;

typedef struct ds_workers ds_workers;

/* Forks the workers; they start at once.  *out is the caller's, to be
 * ended by ds_workers_finish.  DS_ERR_RANGE for a bad spec, DS_ERR_NOMEM,
 * DS_ERR_INTERNAL when no process could be started. */
int ds_workers_start(const ds_workers_spec *spec, ds_workers **out, ds_error *err);

/* Units the jobs have counted so far (all workers). */
int ds_workers_units(const ds_workers *w);
/* 1 once every worker has ended (reaps those that have). */
int ds_workers_done(ds_workers *w);
/* Asks the workers to stop after what they are doing (their *cancel). */
void ds_workers_cancel(ds_workers *w);

/* Waits for every worker and frees w.  job_rc[j] (may be NULL) receives job
 * j's code (DS_STOP_INTERRUPTED for one never run after a cancel) and
 * results (may be NULL) its record, at j * result_size.  Returns DS_OK, or
 * the first failed job's code with its error, or DS_ERR_INTERNAL naming a
 * worker that died (a signal, an exit without finishing its job). */
int ds_workers_finish(ds_workers *w, int *job_rc, void *results, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
