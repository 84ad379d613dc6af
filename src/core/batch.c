/* ds_batch: a fixed pool of pthreads pulling job indices from a counter. */
#define _POSIX_C_SOURCE 200809L
#include "drillscope/ds_batch.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct pool {
    const ds_batch_job *jobs;
    ds_batch_result *results;
    int n, next, done;
    const volatile int *cancel;
    ds_batch_progress_fn progress;
    void *user;
    pthread_mutex_t lock;
} pool;

static void run_one(const ds_batch_job *job, const volatile int *cancel, ds_batch_result *out) {
    ds_sim_options opt = {.cancel = cancel};
    ds_sim *sim = NULL;
    ds_error err;
    ds_error_clear(&err);
    memset(out, 0, sizeof *out);
    out->rc = ds_sim_create(&job->phys, &job->run, &opt, &sim, &err);
    if (out->rc == DS_OK) out->rc = ds_sim_run(sim, &err);
    if (sim) ds_sim_get_stats(sim, &out->stats);
    if (out->rc < 0) snprintf(out->error, sizeof out->error, "%s", err.message);
    ds_sim_free(sim);
}

static void *worker(void *arg) {
    pool *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        int i = p->next < p->n && !(p->cancel && *p->cancel) ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (i < 0) return NULL;
        run_one(&p->jobs[i], p->cancel, &p->results[i]);
        pthread_mutex_lock(&p->lock);
        p->done++;
        if (p->progress) p->progress(i, p->done, p->n, p->user);
        pthread_mutex_unlock(&p->lock);
    }
}

int ds_batch_default_threads(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}

int ds_batch_run(const ds_batch_job *jobs, int n, int threads, ds_batch_result *results,
                 const volatile int *cancel, ds_batch_progress_fn progress, void *user,
                 ds_error *err) {
    if (threads <= 0) threads = ds_batch_default_threads();
    if (threads > n) threads = n;
    if (n <= 0) return DS_OK;
    pool p = {.jobs = jobs, .results = results, .n = n, .cancel = cancel,
              .progress = progress, .user = user};
    pthread_mutex_init(&p.lock, NULL);
    pthread_t *tid = calloc((size_t)threads, sizeof *tid);
    if (!tid) {
        pthread_mutex_destroy(&p.lock);
        return ds_error_set(err, DS_ERR_NOMEM, "batch: out of memory");
    }
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, worker, &p) != 0) break;
    if (started == 0) worker(&p); /* no thread could start: run here */
    for (int t = 0; t < started; t++) pthread_join(tid[t], NULL);
    free(tid);
    pthread_mutex_destroy(&p.lock);
    if (cancel && *cancel && p.done < n) return DS_STOP_INTERRUPTED;
    return p.done == n ? DS_OK : ds_error_set(err, DS_ERR_INTERNAL, "batch: %d of %d jobs ran", p.done, n);
}

double ds_batch_rop_at_wob(const double *rop, const double *wob_mean, int n, double wob,
                           int *spans_failed) {
    if (spans_failed) *spans_failed = 0;
    int i = 0;
    while (i < n && !isfinite(wob_mean[i])) i++;
    for (int j = i + 1; j < n; j++) {
        if (!isfinite(wob_mean[j])) continue;
        const double w0 = wob_mean[i] - wob, w1 = wob_mean[j] - wob;
        if ((w0 <= 0.0 && w1 >= 0.0) || (w0 >= 0.0 && w1 <= 0.0)) {
            if (spans_failed) *spans_failed = j > i + 1;
            if (w1 == w0) return rop[i];
            return rop[i] + (rop[j] - rop[i]) * (-w0) / (w1 - w0);
        }
        i = j;
    }
    return (double)NAN;
}
