/* ds_animate: simulation -> composite frames -> PNG, with rendering on the
 * calling thread and PNG encoding on worker threads (a bounded queue of
 * image slots between them: the renderer waits for a free slot, so memory
 * never grows with the frame count). */
#define _POSIX_C_SOURCE 200809L
#include "ds_animate.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ds_clock.h"
#include "ds_csv.h"
#include "ds_file.h"
#include "ds_frame.h"
#include "ds_gl.h"
#include "ds_png.h"
#include "drillscope/ds_sim.h"
#include "ds_constants.h"

enum { MAX_ENCODERS = 8, SECTOR_POINTS = 65, REVOLUTION_POINTS = 721 };

void ds_animate_options_from(const ds_animation_settings *a, ds_animate_options *o) {
    memset(o, 0, sizeof *o);
    o->from = a->from;
    o->to = a->to;
    o->fps = a->fps;
    o->speed = a->speed;
    o->width = a->width;
    o->height = a->height;
    o->axial_exaggeration = a->exaggeration;
    o->tool_exaggeration = a->tool_exaggeration;
    o->window = a->window;
    o->trail = a->trail;
    o->captions = a->captions;
    o->encoders = 1;
}

int ds_animate_frame_count(double from, double to, double fps, double speed) {
    if (!(to >= from) || !(fps > 0) || !(speed > 0)) return 0;
    /* a relative tolerance so that a frame landing exactly on `to` counts */
    double n = floor((to - from) * fps / speed * (1 + 1e-12) + 1e-9) + 1;
    return n > 1e9 ? 1000000000 : (int)n;
}

double ds_animate_frame_time(double from, double fps, double speed, int k) {
    return from + (double)(k - 1) * speed / fps;
}

/* ---- the trailing window of samples ----------------------------------- */

typedef struct history {
    ds_sample *s;
    size_t n, cap;
    double window;
    int failed;
} history;

/* Appends; when full, drops what is older than the window (one memmove
 * per cap/2 samples: amortised O(1), memory fixed). */
static void on_sample(const ds_sample *smp, void *user) {
    history *h = user;
    if (h->n == h->cap) {
        size_t keep = 0;
        while (keep < h->n && h->s[keep].t < smp->t - h->window) keep++;
        if (keep == 0) {
            h->failed = 1; /* cannot happen: cap holds two windows */
            return;
        }
        memmove(h->s, h->s + keep, (h->n - keep) * sizeof *h->s);
        h->n -= keep;
    }
    h->s[h->n++] = *smp;
}

/* First sample inside [t - window, ...]. */
static size_t window_start(const history *h, double t) {
    size_t i = 0;
    while (i < h->n && h->s[i].t < t - h->window) i++;
    return i;
}

/* ---- the encoder queue ------------------------------------------------ */

typedef struct slot {
    unsigned char *rgb;
    int frame; /* 1-based; 0: free */
} slot;

typedef struct queue {
    pthread_mutex_t mu;
    pthread_cond_t changed;
    slot *slots;
    int n_slots;
    int *order; /* ring of full slot indices, FIFO */
    int head, count;
    int closing;
    int written;
    int failed;
    ds_error error;
    const char *dir;
    int width, height;
    ds_png_options png;
    double png_wall, png_cpu; /* summed over the encoders, under mu */
} queue;

static void *encoder_main(void *arg) {
    queue *q = arg;
    char path[4096];
    for (;;) {
        pthread_mutex_lock(&q->mu);
        while (q->count == 0 && !q->closing) pthread_cond_wait(&q->changed, &q->mu);
        if (q->count == 0) {
            pthread_mutex_unlock(&q->mu);
            return NULL;
        }
        int i = q->order[q->head];
        q->head = (q->head + 1) % q->n_slots;
        q->count--;
        int frame = q->slots[i].frame, failed = q->failed;
        pthread_mutex_unlock(&q->mu);
        ds_error e;
        int rc = DS_OK;
        const double w0 = ds_clock_seconds(), c0 = ds_clock_thread_cpu_seconds();
        if (!failed) {
            snprintf(path, sizeof path, "%s/frame_%05d.png", q->dir, frame);
            rc = ds_png_write_rgb(path, q->slots[i].rgb, q->width, q->height, 0, &q->png, &e);
        }
        const double w1 = ds_clock_seconds(), c1 = ds_clock_thread_cpu_seconds();
        pthread_mutex_lock(&q->mu);
        q->png_wall += w1 - w0;
        q->png_cpu += c1 - c0;
        if (rc != DS_OK && !q->failed) {
            q->failed = 1;
            q->error = e;
        }
        if (rc == DS_OK && !failed) q->written++;
        q->slots[i].frame = 0;
        pthread_cond_broadcast(&q->changed);
        pthread_mutex_unlock(&q->mu);
    }
}

/* Waits for a free slot; -1 if an encoder failed. */
static int queue_acquire(queue *q) {
    pthread_mutex_lock(&q->mu);
    for (;;) {
        if (q->failed) {
            pthread_mutex_unlock(&q->mu);
            return -1;
        }
        for (int i = 0; i < q->n_slots; i++)
            if (q->slots[i].frame == 0) {
                q->slots[i].frame = -1; /* being filled */
                pthread_mutex_unlock(&q->mu);
                return i;
            }
        pthread_cond_wait(&q->changed, &q->mu);
    }
}

static void queue_push(queue *q, int i, int frame) {
    pthread_mutex_lock(&q->mu);
    q->slots[i].frame = frame;
    q->order[(q->head + q->count) % q->n_slots] = i;
    q->count++;
    pthread_cond_broadcast(&q->changed);
    pthread_mutex_unlock(&q->mu);
}

/* Waits until the encoders have written every queued image (profiling:
 * their work then never overlaps a stage being timed). */
static void queue_drain(queue *q) {
    pthread_mutex_lock(&q->mu);
    for (;;) {
        int busy = 0;
        for (int i = 0; i < q->n_slots; i++) busy |= q->slots[i].frame != 0;
        if (!busy || q->failed) break;
        pthread_cond_wait(&q->changed, &q->mu);
    }
    pthread_mutex_unlock(&q->mu);
}

static void queue_release(queue *q, int i) {
    pthread_mutex_lock(&q->mu);
    q->slots[i].frame = 0;
    pthread_cond_broadcast(&q->changed);
    pthread_mutex_unlock(&q->mu);
}

/* ---- frames.csv ------------------------------------------------------- */

static const char *const CSV_HEADER[] = {
    "frame",          "t [s]",           "bit_velocity [mm/s]", "bit_speed [rev/min]",
    "wob [kN]",       "wc [kN]",         "wf [kN]",             "tob [kN m]",
    "doc [mm]",       "tool_contraction [mm]", "bit_depth [mm]", "bit_angle [rad]",
    "bha_angle [rad]", "regime"};
enum { CSV_COLUMNS = sizeof CSV_HEADER / sizeof CSV_HEADER[0] };

static void csv_frame(ds_csv *csv, int k, const ds_sample *s) {
    double v[CSV_COLUMNS - 1] = {k,
                                 s->t,
                                 s->bit_velocity * 1e3,
                                 s->bit_speed * DS_RPM_PER_RAD_S,
                                 s->wob * 1e-3,
                                 s->wc * 1e-3,
                                 s->wf * 1e-3,
                                 s->tob * 1e-3,
                                 s->doc * 1e3,
                                 s->tool_contraction * 1e3,
                                 s->bit_depth * 1e3,
                                 s->bit_angle,
                                 s->bha_angle};
    ds_csv_row(csv, v, ds_regime_name(s->regime));
}

/* ---- the loop --------------------------------------------------------- */

static int check_options(const ds_animate_options *o, double to, ds_error *err) {
    if (!o->out_dir || !*o->out_dir)
        return ds_error_set(err, DS_ERR_RANGE, "animate: no output directory");
    if (!(o->fps > 0 && o->fps <= 1000) || !(o->speed > 0 && o->speed <= 1e6))
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: fps must be in (0, 1000] and speed in (0, 1e6] (got %g, %g)",
                            o->fps, o->speed);
    if (!(o->from >= 0) || !(to >= o->from))
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: need 0 <= from <= to (got from %g s, to %g s)", o->from, to);
    if (!(o->axial_exaggeration > 0 && o->axial_exaggeration <= 1e5) ||
        !(o->tool_exaggeration > 0 && o->tool_exaggeration <= 1e4))
        return ds_error_set(err, DS_ERR_RANGE, "animate: exaggerations must be positive");
    if (!(o->window > 0 && o->window <= 3600) || !(o->trail > 0))
        return ds_error_set(err, DS_ERR_RANGE, "animate: window and trail must be positive");
    const double frames = (to - o->from) * o->fps / o->speed + 1.0;
    if (frames > DS_ANIMATE_MAX_FRAMES)
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: %.3g frames requested (from %g s to %g s at %g frames/s, "
                            "speed %g); the limit is %d: raise the speed, lower fps or shorten "
                            "the interval",
                            frames, o->from, to, o->fps, o->speed, DS_ANIMATE_MAX_FRAMES);
    if (o->encoders < 1 || o->encoders > MAX_ENCODERS)
        return ds_error_set(err, DS_ERR_RANGE, "animate: 1 to %d encoder threads", MAX_ENCODERS);
    return DS_OK;
}

int ds_animate_run(const ds_scenario *sc, const ds_animate_options *o, ds_animate_result *res,
                   ds_error *err) {
    memset(res, 0, sizeof *res);
    double t_start = ds_clock_seconds();
    double to = o->to < 0 ? sc->run.duration : o->to;
    int rc = check_options(o, to, err);
    if (rc != DS_OK) return rc;
    int total = ds_animate_frame_count(o->from, to, o->fps, o->speed);
    res->total = total;
    if ((rc = ds_mkdir_p(o->out_dir, err)) != DS_OK) return rc;

    ds_scenario s = *sc;
    if (s.run.duration < to) s.run.duration = to;
    if (s.run.average_from >= s.run.duration) s.run.average_from = 0;
    double trail = o->trail < o->window ? o->trail : o->window;

    history h = {0};
    h.window = o->window;
    h.cap = (size_t)(2.0 * o->window * s.run.sample_rate) + 64;
    h.s = malloc(h.cap * sizeof *h.s);
    queue q = {0};
    q.n_slots = 2 * o->encoders + 1;
    q.slots = calloc((size_t)q.n_slots, sizeof *q.slots);
    q.order = calloc((size_t)q.n_slots, sizeof *q.order);
    double *sector = malloc(SECTOR_POINTS * sizeof *sector);
    double *rev = malloc(REVOLUTION_POINTS * sizeof *rev);
    size_t img = (size_t)o->width * (size_t)o->height * 3;
    int ok = h.s && q.slots && q.order && sector && rev;
    for (int i = 0; ok && i < q.n_slots; i++) ok = (q.slots[i].rgb = malloc(img)) != NULL;
    ds_sim *sim = NULL;
    ds_gl *gl = NULL;
    ds_frame *frame = NULL;
    ds_csv csv;
    int csv_open = 0, threads = 0;
    pthread_t tid[MAX_ENCODERS];
    if (!ok) rc = ds_error_set(err, DS_ERR_NOMEM, "animate: out of memory");

    if (rc == DS_OK) {
        ds_sim_options so = {0};
        so.on_sample = on_sample;
        so.sample_user = &h;
        so.history_angle = DS_TWO_PI;
        so.cancel = o->cancel;
        rc = ds_sim_create(&s.phys, &s.run, &so, &sim, err);
    }
    /* single-sampled: the frame multisamples its 3-D view in a layer */
    if (rc == DS_OK) rc = ds_gl_create(o->width, o->height, 0, &gl, err);
    if (rc == DS_OK) {
        ds_frame_setup fs = {gl, o->width, o->height, s.name, s.run.model, &s.phys,
                             ds_sim_groups(sim),
                             o->axial_exaggeration, o->tool_exaggeration, o->window, trail,
                             o->captions};
        rc = ds_frame_create(&fs, &frame, err);
    }
    ds_animate_profile *prof = o->profile;
    if (rc == DS_OK && prof) ds_frame_set_profile(frame, &prof->frame);
    char csv_path[4096];
    if (o->csv_path)
        snprintf(csv_path, sizeof csv_path, "%s", o->csv_path);
    else
        snprintf(csv_path, sizeof csv_path, "%s/frames.csv", o->out_dir);
    const int first_frame = o->first > 0 ? o->first : 1;
    const int last_frame = o->last > 0 && o->last < total ? o->last : total;
    if (rc == DS_OK && (rc = ds_csv_open(&csv, csv_path, CSV_HEADER, CSV_COLUMNS, err)) == DS_OK)
        csv_open = 1;
    if (rc == DS_OK) {
        pthread_mutex_init(&q.mu, NULL);
        pthread_cond_init(&q.changed, NULL);
        q.dir = o->out_dir;
        q.width = o->width;
        q.height = o->height;
        q.png = ds_png_options_default();
        q.png.threads = 1; /* the encoder threads are the parallelism */
        q.png.title = s.name;
        for (; threads < o->encoders; threads++)
            if (pthread_create(&tid[threads], NULL, encoder_main, &q) != 0) break;
        if (threads == 0) rc = ds_error_set(err, DS_ERR_NOMEM, "animate: no encoder thread");
    }

    for (int k = 1; rc == DS_OK && k <= last_frame; k++) {
        if (o->cancel && *o->cancel) {
            rc = ds_error_set(err, DS_STOP_INTERRUPTED, "animate: interrupted at frame %d", k);
            break;
        }
        double t = ds_animate_frame_time(o->from, o->fps, o->speed, k);
        double w0 = ds_clock_seconds();
        int st = ds_sim_advance(sim, t, err);
        if (st < 0) {
            rc = st;
            break;
        }
        if (st == DS_STOP_INTERRUPTED) {
            rc = ds_error_set(err, DS_STOP_INTERRUPTED, "animate: interrupted at frame %d", k);
            break;
        }
        if (st != DS_OK) {
            ds_sim_stats stats;
            ds_sim_get_stats(sim, &stats);
            res->status = st;
            snprintf(res->message, sizeof res->message, "%s", stats.message);
            break;
        }
        if (h.failed) {
            rc = ds_error_set(err, DS_ERR_INTERNAL, "animate: sample window overflow");
            break;
        }
        if (k < first_frame) continue; /* simulated at its time, not drawn */
        ds_sample now;
        ds_sim_current(sim, &now);
        size_t first = window_start(&h, t);
        ds_frame_input in = {&now, h.s + first, h.n - first, sector, 0, rev, 0};
        in.n_sector = ds_sim_profile(sim, DS_TWO_PI / s.phys.bit.blades, SECTOR_POINTS, sector);
        in.n_revolution = ds_sim_profile(sim, DS_TWO_PI, REVOLUTION_POINTS, rev);
        if (prof) prof->simulate_wall += ds_clock_seconds() - w0;
        ds_gl_bind(gl);
        rc = ds_frame_draw(frame, &in, err);
        if (rc != DS_OK) break;
        w0 = ds_clock_seconds();
        int i = queue_acquire(&q);
        if (i < 0) break; /* the encoder's error is reported below */
        const double w1 = ds_clock_seconds(), c1 = ds_clock_cpu_seconds();
        rc = ds_gl_read_rgb(gl, q.slots[i].rgb, err);
        if (prof) {
            prof->queue_wait_wall += w1 - w0;
            prof->readback_wall += ds_clock_seconds() - w1;
            prof->readback_cpu += ds_clock_cpu_seconds() - c1;
        }
        if (rc != DS_OK) {
            queue_release(&q, i);
            break;
        }
        queue_push(&q, i, k);
        if (prof) queue_drain(&q);
        csv_frame(&csv, k, &now);
        if (o->progress) o->progress(k, total, t, o->progress_user);
    }

    if (threads > 0) {
        pthread_mutex_lock(&q.mu);
        q.closing = 1;
        pthread_cond_broadcast(&q.changed);
        pthread_mutex_unlock(&q.mu);
        for (int i = 0; i < threads; i++) pthread_join(tid[i], NULL);
        if (q.failed && rc == DS_OK) {
            rc = q.error.code;
            if (err) *err = q.error;
        }
        res->frames = q.written;
        if (prof) {
            prof->png_wall += q.png_wall;
            prof->png_cpu += q.png_cpu;
        }
        pthread_cond_destroy(&q.changed);
        pthread_mutex_destroy(&q.mu);
    }
    if (csv_open) {
        if (rc == DS_OK || rc == DS_STOP_INTERRUPTED) {
            ds_error ce;
            int crc = ds_csv_close(&csv, &ce);
            if (crc != DS_OK && rc == DS_OK) {
                rc = crc;
                if (err) *err = ce;
            }
        } else {
            ds_csv_abort(&csv);
        }
    }
    ds_frame_free(frame);
    ds_gl_free(gl);
    ds_sim_free(sim);
    for (int i = 0; q.slots && i < q.n_slots; i++) free(q.slots[i].rgb);
    free(q.slots);
    free(q.order);
    free(h.s);
    free(sector);
    free(rev);
    res->seconds = ds_clock_seconds() - t_start;
    return rc;
}
