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
    const int *next_in_chain; /* [n]: the job that follows each, -1 at a chain's end */
    const int *heads;         /* [n_heads]: the first job of each chain, in order */
    int n, n_heads, next, done;
    double transient;
    const volatile int *cancel;
    ds_batch_progress_fn progress;
    void *user;
    pthread_mutex_t lock;
} pool;

/* Runs job (with run settings `run`); *end receives its final state as a
 * perturbation when it ran. */
static void run_one(const ds_batch_job *job, const ds_run_settings *run, const volatile int *cancel,
                    ds_batch_result *out, ds_initial_state *end) {
    ds_sim_options opt = {.cancel = cancel};
    ds_sim *sim = NULL;
    ds_error err;
    ds_error_clear(&err);
    memset(out, 0, sizeof *out);
    out->rc = ds_sim_create(&job->phys, run, &opt, &sim, &err);
    if (out->rc == DS_OK) out->rc = ds_sim_run(sim, &err);
    if (sim) {
        ds_sim_get_stats(sim, &out->stats);
        if (end) ds_sim_perturbation(sim, end);
    }
    if (out->rc < 0) snprintf(out->error, sizeof out->error, "%s", err.message);
    ds_sim_free(sim);
}

static int ran_through(const ds_batch_result *r) {
    return r->rc == DS_OK && r->stats.status == DS_OK;
}

/* The jobs of one chain, in order: each warm from the one before when that
 * one ran through, else (and when the warm start fails) as given. */
static void run_chain(pool *p, int head) {
    ds_initial_state end;
    int have_end = 0;
    for (int i = head; i >= 0; i = p->next_in_chain ? p->next_in_chain[i] : -1) {
        if (p->cancel && *p->cancel) return;
        const ds_batch_job *job = &p->jobs[i];
        ds_batch_result *res = &p->results[i];
        int warm = 0;
        if (have_end) {
            ds_run_settings run = job->run;
            run.initial = end;
            if (p->transient < run.average_from) {
                const double window = run.duration - run.average_from;
                run.average_from = p->transient;
                run.duration = p->transient + window;
            }
            run_one(job, &run, p->cancel, res, &end);
            warm = ran_through(res);
        }
        if (!warm) run_one(job, &job->run, p->cancel, res, &end);
        res->warm = warm;
        have_end = ran_through(res);
        pthread_mutex_lock(&p->lock);
        p->done++;
        if (p->progress) p->progress(i, p->done, p->n, p->user);
        pthread_mutex_unlock(&p->lock);
    }
}

static void *worker(void *arg) {
    pool *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        int k = p->next < p->n_heads && !(p->cancel && *p->cancel) ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (k < 0) return NULL;
        run_chain(p, p->heads[k]);
    }
}

int ds_batch_default_threads(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (int)n;
}

static int run_pool(pool *p, int threads, ds_error *err) {
    if (threads <= 0) threads = ds_batch_default_threads();
    if (threads > p->n_heads) threads = p->n_heads;
    if (p->n <= 0) return DS_OK;
    pthread_mutex_init(&p->lock, NULL);
    pthread_t *tid = calloc((size_t)threads, sizeof *tid);
    if (!tid) {
        pthread_mutex_destroy(&p->lock);
        return ds_error_set(err, DS_ERR_NOMEM, "batch: out of memory");
    }
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, worker, p) != 0) break;
    if (started == 0) worker(p); /* no thread could start: run here */
    for (int t = 0; t < started; t++) pthread_join(tid[t], NULL);
    free(tid);
    pthread_mutex_destroy(&p->lock);
    if (p->cancel && *p->cancel && p->done < p->n) return DS_STOP_INTERRUPTED;
    return p->done == p->n
               ? DS_OK
               : ds_error_set(err, DS_ERR_INTERNAL, "batch: %d of %d jobs ran", p->done, p->n);
}

int ds_batch_run(const ds_batch_job *jobs, int n, int threads, ds_batch_result *results,
                 const volatile int *cancel, ds_batch_progress_fn progress, void *user,
                 ds_error *err) {
    return ds_batch_run_chains(jobs, NULL, n, 0.0, threads, results, cancel, progress, user, err);
}

int ds_batch_run_chains(const ds_batch_job *jobs, const int *after, int n, double transient,
                        int threads, ds_batch_result *results, const volatile int *cancel,
                        ds_batch_progress_fn progress, void *user, ds_error *err) {
    if (n <= 0) return DS_OK;
    if (!(transient >= 0.0) || !isfinite(transient))
        return ds_error_set(err, DS_ERR_RANGE,
                            "batch: the warm start's transient must be "
                            "non-negative and finite (is %g s)",
                            transient);
    int *heads = malloc(sizeof(int) * (size_t)n), *next = NULL;
    if (!heads) return ds_error_set(err, DS_ERR_NOMEM, "batch: out of memory");
    int n_heads = 0;
    if (after) {
        next = malloc(sizeof(int) * (size_t)n);
        if (!next) {
            free(heads);
            return ds_error_set(err, DS_ERR_NOMEM, "batch: out of memory");
        }
        for (int i = 0; i < n; i++) next[i] = -1;
        for (int i = 0; i < n; i++) {
            const int k = after[i];
            if (k < 0) {
                heads[n_heads++] = i;
            } else if (k >= i || next[k] >= 0) {
                free(heads);
                free(next);
                return ds_error_set(err, DS_ERR_INTERNAL,
                                    "batch: job %d cannot follow job %d (chains run forward, "
                                    "one job after another)",
                                    i, k);
            } else {
                next[k] = i;
            }
        }
    } else {
        for (int i = 0; i < n; i++) heads[n_heads++] = i;
    }
    pool p = {.jobs = jobs,
              .results = results,
              .next_in_chain = next,
              .heads = heads,
              .n = n,
              .n_heads = n_heads,
              .transient = transient,
              .cancel = cancel,
              .progress = progress,
              .user = user};
    const int rc = run_pool(&p, threads, err);
    free(heads);
    free(next);
    return rc;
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
