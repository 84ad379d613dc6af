/* ds_workers: a fixed set of forked processes claiming jobs from shared
 * memory. */
#define _GNU_SOURCE /* prctl */
#include "ds_workers.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

enum { JOB_FREE = 0, JOB_CLAIMED = 1, JOB_DONE = 2 };

/* One job's slot in shared memory. */
typedef struct job_slot {
    int state;  /* JOB_*, claimed by compare-and-swap */
    int worker; /* who claimed it */
    int rc;
    ds_error err;
} job_slot;

/* The shared block: header, then jobs slots, then the result records. */
typedef struct shared {
    int units;  /* progress, atomic adds */
    int cancel; /* set by the caller */
    int init_rc[DS_WORKERS_MAX];
    ds_error init_err[DS_WORKERS_MAX];
} shared;

struct ds_workers {
    ds_workers_spec spec;
    void *map;
    size_t map_size;
    shared *sh;
    job_slot *slots;
    unsigned char *results;
    pid_t pid[DS_WORKERS_MAX];
    int reaped[DS_WORKERS_MAX], status[DS_WORKERS_MAX]; /* waitpid's */
    int n;
};

static size_t align16(size_t n) { return (n + 15) & ~(size_t)15; }

static void *result_of(const ds_workers *w, int j) {
    return w->results + (size_t)j * w->spec.result_size;
}

/* Claims the first free job from `from` on, wrapping around; -1 if none. */
static int claim(ds_workers *w, int from, int worker) {
    const int n = w->spec.jobs;
    for (int k = 0; k < n; k++) {
        const int j = (from + k) % n;
        int expected = JOB_FREE;
        if (__atomic_load_n(&w->slots[j].state, __ATOMIC_ACQUIRE) != JOB_FREE) continue;
        if (__atomic_compare_exchange_n(&w->slots[j].state, &expected, JOB_CLAIMED, 0,
                                        __ATOMIC_ACQ_REL, __ATOMIC_ACQUIRE)) {
            w->slots[j].worker = worker;
            return j;
        }
    }
    return -1;
}

/* The body of worker `id`; never returns. */
static void worker_main(ds_workers *w, int id) {
#ifdef __linux__
    /* a worker outliving a killed caller would go on writing its files */
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() == 1) _exit(1);
#endif
    const ds_workers_spec *sp = &w->spec;
    void *state = NULL;
    ds_error e;
    ds_error_clear(&e);
    int rc = sp->init ? sp->init(sp->user, id, &state, &e) : DS_OK;
    w->sh->init_rc[id] = rc;
    if (rc != DS_OK) {
        w->sh->init_err[id] = e;
    } else {
        int j = claim(w, (int)((long)id * sp->jobs / w->n), id);
        while (j >= 0) {
            job_slot *s = &w->slots[j];
            ds_error_clear(&e);
            if (__atomic_load_n(&w->sh->cancel, __ATOMIC_RELAXED)) {
                rc = ds_error_set(&e, DS_STOP_INTERRUPTED, "interrupted");
            } else {
                rc =
                    sp->run(sp->user, state, j, result_of(w, j), &w->sh->units, &w->sh->cancel, &e);
            }
            s->rc = rc;
            s->err = e;
            __atomic_store_n(&s->state, JOB_DONE, __ATOMIC_RELEASE);
            j = claim(w, j + 1, id);
        }
        if (sp->fini) sp->fini(sp->user, state);
    }
    _exit(0);
}

int ds_workers_start(const ds_workers_spec *spec, ds_workers **out, ds_error *err) {
    *out = NULL;
    if (!spec || !spec->run || spec->jobs < 0 || spec->workers < 1 ||
        spec->workers > DS_WORKERS_MAX || spec->result_size > ((size_t)1 << 20))
        return ds_error_set(err, DS_ERR_RANGE,
                            "workers: bad spec (1 to %d workers, a run callback, results of at "
                            "most 1 MiB)",
                            DS_WORKERS_MAX);
    ds_workers *w = calloc(1, sizeof *w);
    if (!w) return ds_error_set(err, DS_ERR_NOMEM, "workers: out of memory");
    w->spec = *spec;
    const int jobs = spec->jobs;
    const size_t off_slots = align16(sizeof(shared));
    const size_t off_results = off_slots + align16((size_t)jobs * sizeof(job_slot));
    w->map_size = off_results + (size_t)jobs * spec->result_size + 16;
    w->map = mmap(NULL, w->map_size, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (w->map == MAP_FAILED) {
        free(w);
        return ds_error_set(err, DS_ERR_NOMEM, "workers: no shared memory for %d jobs (%s)", jobs,
                            strerror(errno));
    }
    /* mmap gives zeroed pages: every job free, every result zero */
    w->sh = w->map;
    w->slots = (job_slot *)(void *)((unsigned char *)w->map + off_slots);
    w->results = (unsigned char *)w->map + off_results;
    const int n = jobs < spec->workers ? (jobs > 0 ? jobs : 1) : spec->workers;
    w->n = n;
    /* buffered output would be written again by every worker */
    fflush(NULL);
    for (int i = 0; i < n; i++) {
        pid_t pid = fork();
        if (pid == 0) worker_main(w, i);
        if (pid < 0) {
            if (i == 0) {
                munmap(w->map, w->map_size);
                free(w);
                return ds_error_set(err, DS_ERR_INTERNAL, "workers: cannot start a process (%s)",
                                    strerror(errno));
            }
            w->n = i; /* the ones started take every job */
            break;
        }
        w->pid[i] = pid;
    }
    *out = w;
    return DS_OK;
}

int ds_workers_units(const ds_workers *w) {
    return __atomic_load_n(&w->sh->units, __ATOMIC_RELAXED);
}

/* Reaps worker i if it has ended (or, wait: waits for it); 1 once reaped. */
static int reap(ds_workers *w, int i, int wait) {
    while (!w->reaped[i]) {
        int status = 0;
        const pid_t r = waitpid(w->pid[i], &status, wait ? 0 : WNOHANG);
        if (r == w->pid[i]) {
            w->reaped[i] = 1;
            w->status[i] = status;
        } else if (r == 0) {
            return 0;
        } else if (errno != EINTR) {
            w->reaped[i] = 1; /* not our child any more: nothing to wait for */
            w->status[i] = -1;
        }
    }
    return 1;
}

int ds_workers_done(ds_workers *w) {
    /* a worker killed by a signal never counts itself as ended */
    int all = 1;
    for (int i = 0; i < w->n; i++) all &= reap(w, i, 0);
    return all;
}

void ds_workers_cancel(ds_workers *w) { __atomic_store_n(&w->sh->cancel, 1, __ATOMIC_RELAXED); }

int ds_workers_finish(ds_workers *w, int *job_rc, void *results, ds_error *err) {
    int rc = DS_OK;
    char died[256] = "";
    for (int i = 0; i < w->n; i++) {
        reap(w, i, 1);
        const int status = w->status[i];
        const int clean = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
        if (!clean && !died[0]) {
            if (status != -1 && WIFSIGNALED(status))
                snprintf(died, sizeof died, "worker %d (pid %d) was killed by signal %d", i,
                         (int)w->pid[i], WTERMSIG(status));
            else
                snprintf(died, sizeof died, "worker %d (pid %d) ended without finishing", i,
                         (int)w->pid[i]);
        }
    }
    int first_init = -1, started = 0;
    for (int i = 0; i < w->n; i++) {
        if (w->sh->init_rc[i] != DS_OK && first_init < 0) first_init = i;
        started += w->sh->init_rc[i] == DS_OK;
    }
    const int none_started = started == 0 && first_init >= 0;
    for (int j = 0; j < w->spec.jobs; j++) {
        const job_slot *s = &w->slots[j];
        int code = s->rc;
        if (s->state == JOB_FREE) {
            /* nobody ran it: a cancel, no worker started, or all of them died */
            if (w->sh->cancel) {
                code = DS_STOP_INTERRUPTED;
                if (rc == DS_OK) rc = ds_error_set(err, code, "workers: interrupted");
            } else if (none_started) {
                code = w->sh->init_rc[first_init];
                if (rc == DS_OK) {
                    rc = code;
                    if (err) *err = w->sh->init_err[first_init];
                }
            } else {
                code = DS_ERR_INTERNAL;
                if (rc == DS_OK)
                    rc = ds_error_set(err, code, "workers: job %d never ran (%s)", j,
                                      died[0] ? died : "no worker left");
            }
        } else if (s->state == JOB_CLAIMED) {
            code = DS_ERR_INTERNAL;
            if (rc == DS_OK)
                rc = ds_error_set(err, code, "workers: job %d did not finish: %s", j,
                                  died[0] ? died : "its worker ended");
        } else if (code != DS_OK && rc == DS_OK) {
            rc = code;
            if (err) *err = s->err;
        }
        if (job_rc) job_rc[j] = code;
    }
    if (results && w->spec.result_size)
        memcpy(results, w->results, (size_t)w->spec.jobs * w->spec.result_size);
    munmap(w->map, w->map_size);
    free(w);
    return rc;
}
