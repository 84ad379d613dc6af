/* ds_record: collect a run's samples and events in growing arrays. */
#include "drillscope/ds_record.h"

#include <stdlib.h>
#include <string.h>

void ds_record_init(ds_record *r) { memset(r, 0, sizeof *r); }

void ds_record_free(ds_record *r) {
    free(r->samples);
    free(r->events);
    ds_record_init(r);
}

typedef struct sink {
    ds_record *rec;
    int failed;
} sink;

static int grow(void **buf, size_t *cap, size_t need, size_t elem) {
    if (need <= *cap) return 0;
    size_t cap2 = *cap ? *cap * 2 : 1024;
    while (cap2 < need) cap2 *= 2;
    void *nb = realloc(*buf, cap2 * elem);
    if (!nb) return -1;
    *buf = nb;
    *cap = cap2;
    return 0;
}

static void on_sample(const ds_sample *s, void *user) {
    sink *k = user;
    ds_record *r = k->rec;
    if (grow((void **)&r->samples, &r->cap_samples, r->n_samples + 1, sizeof *s) != 0) {
        k->failed = 1;
        return;
    }
    r->samples[r->n_samples++] = *s;
}

static void on_event(const ds_event *e, void *user) {
    sink *k = user;
    ds_record *r = k->rec;
    if (grow((void **)&r->events, &r->cap_events, r->n_events + 1, sizeof *e) != 0) {
        k->failed = 1;
        return;
    }
    r->events[r->n_events++] = *e;
}

int ds_record_run(const ds_physical_params *p, const ds_run_settings *run,
                  const volatile int *cancel, ds_record *out, ds_error *err) {
    ds_record_free(out);
    sink k = {out, 0};
    /* reserve the samples up front: one allocation for the whole run */
    size_t expected = (size_t)(run->duration * run->sample_rate) + 2;
    if (grow((void **)&out->samples, &out->cap_samples, expected, sizeof(ds_sample)) != 0)
        return ds_error_set(err, DS_ERR_NOMEM, "record: out of memory for %zu samples", expected);
    ds_sim_options opt = {.on_sample = on_sample,
                          .sample_user = &k,
                          .on_event = on_event,
                          .event_user = &k,
                          .cancel = cancel};
    ds_sim *sim = NULL;
    int rc = ds_sim_create(p, run, &opt, &sim, err);
    if (rc != DS_OK) return rc;
    out->groups = *ds_sim_groups(sim);
    rc = ds_sim_run(sim, err);
    ds_sim_get_stats(sim, &out->stats);
    ds_sim_free(sim);
    if (k.failed) return ds_error_set(err, DS_ERR_NOMEM, "record: out of memory");
    out->status = rc > 0 ? rc : DS_OK;
    return rc;
}
