/* ds_animate: simulation -> composite frames -> PNG, with rendering on the
 * calling thread and PNG encoding on worker threads (a bounded queue of
 * image slots between them: the renderer waits for a free slot, so memory
 * never grows with the frame count). */
#define _POSIX_C_SOURCE 200809L
#include "ds_animate.h"

#include <dirent.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ds_clock.h"
#include "ds_csv.h"
#include "ds_file.h"
#include "ds_frame.h"
#include "ds_gl.h"
#include "ds_png.h"
#include "ds_workers.h"
#include "drillscope/ds_batch.h"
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
    o->text_scale = a->text_scale;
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

/* ---- frames.csv ------------------------------------------------------- */

static const char *const CSV_HEADER[] = {"frame",
                                         "t [s]",
                                         "bit_velocity [mm/s]",
                                         "bit_speed [rev/min]",
                                         "wob [kN]",
                                         "wc [kN]",
                                         "wf [kN]",
                                         "tob [kN m]",
                                         "doc [mm]",
                                         "tool_contraction [mm]",
                                         "bit_depth [mm]",
                                         "bit_angle [rad]",
                                         "bha_angle [rad]",
                                         "regime"};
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

static int check_options(const ds_scenario *sc, const ds_animate_options *o, double to,
                         ds_error *err) {
    if (!(o->fps > 0 && o->fps <= 1000) || !(o->speed > 0 && o->speed <= 1e6))
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: fps must be in (0, 1000] and speed in (0, 1e6] (got %g, %g)",
                            o->fps, o->speed);
    if (!(o->from >= 0) || !(to >= o->from) || !isfinite(to))
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: need 0 <= from <= to (got from %g s, to %g s)", o->from, to);
    if (!(o->axial_exaggeration > 0 && o->axial_exaggeration <= 1e5) ||
        !(o->tool_exaggeration > 0 && o->tool_exaggeration <= 1e4))
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: the exaggerations must be in (0, 1e5] (axial) and (0, 1e4] "
                            "(tool); got %g and %g",
                            o->axial_exaggeration, o->tool_exaggeration);
    if (!(o->window > 0 && o->window <= 3600) || !(o->trail > 0 && o->trail <= 3600))
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: window and trail must be in (0, 3600] s (got %g, %g)",
                            o->window, o->trail);
    const double frames = (to - o->from) * o->fps / o->speed + 1.0;
    if (frames > DS_ANIMATE_MAX_FRAMES)
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: %.3g frames requested (from %g s to %g s at %g frames/s, "
                            "speed %g); the limit is %d: raise the speed, lower fps or shorten "
                            "the interval",
                            frames, o->from, to, o->fps, o->speed, DS_ANIMATE_MAX_FRAMES);
    /* the run is extended to the last frame: the configuration's limit on
     * run.duration / run.step holds for it too */
    const double steps = to / sc->run.step;
    if (steps > DS_CONFIG_MAX_STEPS)
        return ds_error_set(err, DS_ERR_RANGE,
                            "animate: frames up to %g s need %.3g integration steps at run.step = "
                            "%g ms, above the limit of %g: animate an earlier interval or use a "
                            "larger run.step",
                            to, steps, sc->run.step * 1e3, DS_CONFIG_MAX_STEPS);
    if (o->width < 1 || o->height < 1 || o->width > 8192 || o->height > 8192)
        return ds_error_set(err, DS_ERR_RANGE, "animate: frame size %dx%d outside 1x1..8192x8192",
                            o->width, o->height);
    if (!(o->text_scale >= 0.5 && o->text_scale <= 3.0))
        return ds_error_set(err, DS_ERR_RANGE, "animate: text scale must be in [0.5, 3] (got %g)",
                            o->text_scale);
    if (o->encoders < 1 || o->encoders > MAX_ENCODERS)
        return ds_error_set(err, DS_ERR_RANGE, "animate: 1 to %d encoder threads", MAX_ENCODERS);
    return DS_OK;
}

/* What every run checks first: *to, the last frame's time, and the options. */
static int begin_run(const ds_scenario *sc, const ds_animate_options *o, double *to,
                     ds_error *err) {
    *to = o->to < 0 ? sc->run.duration : o->to;
    if (ds_path_blank(o->out_dir))
        return ds_error_set(err, DS_ERR_USAGE, "animate: no output directory");
    return check_options(sc, o, *to, err);
}

int ds_animate_check(const ds_scenario *s, const ds_animate_options *o, ds_error *err) {
    return check_options(s, o, o->to < 0 ? s->run.duration : o->to, err);
}

int ds_animate_remove_frames_after(const char *dir, int last) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    int count = 0;
    struct dirent *e;
    char path[4096];
    while ((e = readdir(d)) != NULL) {
        /* exactly the names this module writes: frame_ and five or more digits */
        const char *n = e->d_name;
        size_t digits = strspn(n + (strncmp(n, "frame_", 6) == 0 ? 6 : 0), "0123456789");
        if (strncmp(n, "frame_", 6) != 0 || digits < 5 || strcmp(n + 6 + digits, ".png") != 0)
            continue;
        long k = strtol(n + 6, NULL, 10);
        if (k <= last) continue;
        int ours = 0;
        if (snprintf(path, sizeof path, "%s/%s", dir, n) >= (int)sizeof path) continue;
        /* only a complete PNG that drillscope wrote: never someone else's file */
        if (ds_png_check_file(path, NULL, &ours) && ours && unlink(path) == 0) count++;
    }
    closedir(d);
    return count;
}

/* ---- the renderer kept between runs ------------------------------------ */

struct ds_animator {
    ds_gl *gl;
    ds_frame *frame;
    /* what frame was made for (ds_frame_setup's pointers point here) */
    ds_frame_setup setup;
    char name[64];
    ds_physical_params phys;
    ds_groups groups;
};

int ds_animator_create(ds_animator **out, ds_error *err) {
    *out = calloc(1, sizeof **out);
    return *out ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "animate: out of memory");
}

void ds_animator_free(ds_animator *a) {
    if (!a) return;
    if (a->gl) ds_gl_bind(a->gl);
    ds_frame_free(a->frame);
    ds_gl_free(a->gl);
    free(a);
}

/* The frame draws only from its setup: the same setup, the same frame
 * (groups follow from phys and the model). */
static int same_setup(const ds_frame_setup *a, const ds_frame_setup *b) {
    const ds_bit_params *x = &a->phys->bit, *y = &b->phys->bit;
    return a->width == b->width && a->height == b->height && strcmp(a->name, b->name) == 0 &&
           a->model == b->model && a->axial_exaggeration == b->axial_exaggeration &&
           a->tool_exaggeration == b->tool_exaggeration && a->window == b->window &&
           a->trail == b->trail && a->captions == b->captions && a->text_scale == b->text_scale &&
           x->radius == y->radius && x->specific_energy == y->specific_energy &&
           x->wearflat_length == y->wearflat_length && x->contact_strength == y->contact_strength &&
           x->zeta == y->zeta && x->xi == y->xi && x->mu == y->mu && x->blades == y->blades &&
           memcmp(&a->phys->string, &b->phys->string, sizeof a->phys->string) == 0 &&
           memcmp(&a->phys->tool, &b->phys->tool, sizeof a->phys->tool) == 0 &&
           memcmp(&a->phys->drive, &b->phys->drive, sizeof a->phys->drive) == 0;
}

/* The context and frame for setup fs (fs->gl is ignored): the ones of the
 * last run when they fit, since a new context compiles its shaders again
 * and a new frame builds its meshes and layers. */
static int animator_frame(ds_animator *a, ds_frame_setup fs, ds_error *err) {
    if (a->frame && same_setup(&a->setup, &fs)) {
        ds_gl_bind(a->gl);
        return DS_OK;
    }
    if (a->gl) ds_gl_bind(a->gl);
    ds_frame_free(a->frame);
    a->frame = NULL;
    int rc = DS_OK;
    if (a->gl && (ds_gl_width(a->gl) != fs.width || ds_gl_height(a->gl) != fs.height))
        rc = ds_gl_resize(a->gl, fs.width, fs.height, err);
    /* single-sampled: the frame multisamples its 3-D view in a layer */
    if (rc == DS_OK && !a->gl) rc = ds_gl_create(fs.width, fs.height, 0, &a->gl, err);
    if (rc != DS_OK) return rc;
    snprintf(a->name, sizeof a->name, "%s", fs.name);
    a->phys = *fs.phys;
    a->groups = *fs.groups;
    fs.gl = a->gl;
    fs.name = a->name;
    fs.phys = &a->phys;
    fs.groups = &a->groups;
    a->setup = fs;
    return ds_frame_create(&a->setup, &a->frame, err);
}

static int animate_in_workers(const ds_scenario *sc, const ds_animate_options *o,
                              ds_animate_result *res, ds_error *err);

int ds_animate_run(const ds_scenario *sc, const ds_animate_options *o, ds_animate_result *res,
                   ds_error *err) {
    memset(res, 0, sizeof *res);
    if (o->processes > 1) return animate_in_workers(sc, o, res, err);
    ds_animator *a = NULL;
    int rc = ds_animator_create(&a, err);
    if (rc == DS_OK) rc = ds_animator_run(a, sc, o, res, err);
    ds_animator_free(a);
    return rc;
}

/* One run's working state: the simulation feeding the frame, its sample
 * window and profiles, the CSV of frame states, and the encoder threads
 * with their image slots. */
typedef struct animation_run {
    ds_scenario s; /* the scenario, run extended to the last frame */
    history h;
    queue q;
    double *sector, *rev;
    ds_sim *sim;
    ds_frame *frame;
    ds_csv csv;
    int csv_open, threads;
    pthread_t tid[MAX_ENCODERS];
} animation_run;

static int run_alloc(animation_run *r, const ds_animate_options *o, ds_error *err) {
    r->h.window = o->window;
    r->h.cap = (size_t)(2.0 * o->window * r->s.run.sample_rate) + 64;
    r->h.s = malloc(r->h.cap * sizeof *r->h.s);
    r->q.n_slots = 2 * o->encoders + 1;
    r->q.slots = calloc((size_t)r->q.n_slots, sizeof *r->q.slots);
    r->q.order = calloc((size_t)r->q.n_slots, sizeof *r->q.order);
    r->sector = malloc(SECTOR_POINTS * sizeof *r->sector);
    r->rev = malloc(REVOLUTION_POINTS * sizeof *r->rev);
    const size_t img = (size_t)o->width * (size_t)o->height * 3;
    int ok = r->h.s && r->q.slots && r->q.order && r->sector && r->rev;
    for (int i = 0; ok && i < r->q.n_slots; i++) ok = (r->q.slots[i].rgb = malloc(img)) != NULL;
    return ok ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "animate: out of memory");
}

/* The simulation, the frame (the animator's), the CSV and the encoders. */
static int run_open(animation_run *r, ds_animator *a, const ds_animate_options *o,
                    const char *csv_path, ds_error *err) {
    ds_sim_options so = {0};
    so.on_sample = on_sample;
    so.sample_user = &r->h;
    so.history_angle = DS_TWO_PI;
    so.cancel = o->cancel;
    int rc = ds_sim_create(&r->s.phys, &r->s.run, &so, &r->sim, err);
    if (rc != DS_OK) return rc;
    const double trail = o->trail < o->window ? o->trail : o->window;
    const ds_frame_setup fs = {NULL,
                               o->width,
                               o->height,
                               r->s.name,
                               r->s.run.model,
                               &r->s.phys,
                               ds_sim_groups(r->sim),
                               o->axial_exaggeration,
                               o->tool_exaggeration,
                               o->window,
                               trail,
                               o->captions,
                               o->text_scale};
    if ((rc = animator_frame(a, fs, err)) != DS_OK) return rc;
    r->frame = a->frame;
    ds_frame_set_profile(r->frame, o->profile ? &o->profile->frame : NULL);
    if ((rc = ds_csv_open(&r->csv, csv_path, CSV_HEADER, CSV_COLUMNS, err)) != DS_OK) return rc;
    r->csv_open = 1;
    queue *q = &r->q;
    pthread_mutex_init(&q->mu, NULL);
    pthread_cond_init(&q->changed, NULL);
    q->dir = o->out_dir;
    q->width = o->width;
    q->height = o->height;
    q->png = ds_png_options_default();
    q->png.threads = 1; /* the encoder threads are the parallelism */
    q->png.title = r->s.name;
    for (; r->threads < o->encoders; r->threads++)
        if (pthread_create(&r->tid[r->threads], NULL, encoder_main, q) != 0) break;
    if (r->threads == 0) {
        pthread_cond_destroy(&q->changed);
        pthread_mutex_destroy(&q->mu);
        return ds_error_set(err, DS_ERR_NOMEM, "animate: no encoder thread");
    }
    return DS_OK;
}

/* Advances the simulation to frame k's time and, from first_frame on,
 * draws the frame, reads it back into a free slot for the encoders and
 * writes its CSV row.  *stopped is set when the run left the model's domain
 * (res says where). */
static int run_frame(animation_run *r, ds_animator *a, const ds_animate_options *o, int k,
                     int first_frame, int total, int *stopped, ds_animate_result *res,
                     ds_error *err) {
    ds_animate_profile *prof = o->profile;
    if (o->cancel && *o->cancel)
        return ds_error_set(err, DS_STOP_INTERRUPTED, "animate: interrupted at frame %d", k);
    const double t = ds_animate_frame_time(o->from, o->fps, o->speed, k);
    double w0 = ds_clock_seconds();
    const int st = ds_sim_advance(r->sim, t, err);
    if (st < 0) return st;
    if (st == DS_STOP_INTERRUPTED)
        return ds_error_set(err, DS_STOP_INTERRUPTED, "animate: interrupted at frame %d", k);
    if (st != DS_OK) {
        ds_sim_stats stats;
        ds_sim_get_stats(r->sim, &stats);
        res->status = st;
        snprintf(res->message, sizeof res->message, "%s", stats.message);
        *stopped = 1;
        return DS_OK;
    }
    if (r->h.failed) return ds_error_set(err, DS_ERR_INTERNAL, "animate: sample window overflow");
    if (k < first_frame) return DS_OK; /* simulated at its time, not drawn */
    ds_sample now;
    ds_sim_current(r->sim, &now);
    const size_t first = window_start(&r->h, t);
    ds_frame_input in = {&now, r->h.s + first, r->h.n - first, r->sector, 0, r->rev, 0};
    in.n_sector =
        ds_sim_profile(r->sim, DS_TWO_PI / r->s.phys.bit.blades, SECTOR_POINTS, r->sector);
    in.n_revolution = ds_sim_profile(r->sim, DS_TWO_PI, REVOLUTION_POINTS, r->rev);
    if (prof) prof->simulate_wall += ds_clock_seconds() - w0;
    ds_gl_bind(a->gl);
    int rc = ds_frame_draw(r->frame, &in, err);
    if (rc != DS_OK) return rc;
    w0 = ds_clock_seconds();
    const int i = queue_acquire(&r->q);
    if (i < 0) {
        *stopped = 1; /* an encoder failed: run_close reports its error */
        return DS_OK;
    }
    const double w1 = ds_clock_seconds(), c1 = ds_clock_cpu_seconds();
    ds_frame_read_rgb(r->frame, r->q.slots[i].rgb);
    if (prof) {
        prof->queue_wait_wall += w1 - w0;
        prof->readback_wall += ds_clock_seconds() - w1;
        prof->readback_cpu += ds_clock_cpu_seconds() - c1;
    }
    queue_push(&r->q, i, k);
    if (prof) queue_drain(&r->q);
    csv_frame(&r->csv, k, &now);
    if (o->progress) o->progress(k, total, t, o->progress_user);
    return DS_OK;
}

/* Joins the encoders (their error wins over DS_OK), closes the CSV (kept
 * when done or interrupted) and frees the run; returns the final code. */
static int run_close(animation_run *r, const ds_animate_options *o, int rc, ds_animate_result *res,
                     ds_error *err) {
    queue *q = &r->q;
    if (r->threads > 0) {
        pthread_mutex_lock(&q->mu);
        q->closing = 1;
        pthread_cond_broadcast(&q->changed);
        pthread_mutex_unlock(&q->mu);
        for (int i = 0; i < r->threads; i++) pthread_join(r->tid[i], NULL);
        if (q->failed && rc == DS_OK) {
            rc = q->error.code;
            if (err) *err = q->error;
        }
        res->frames = q->written;
        if (o->profile) {
            o->profile->png_wall += q->png_wall;
            o->profile->png_cpu += q->png_cpu;
        }
        pthread_cond_destroy(&q->changed);
        pthread_mutex_destroy(&q->mu);
    }
    if (r->csv_open) {
        if (rc == DS_OK || rc == DS_STOP_INTERRUPTED) {
            ds_error ce;
            const int crc = ds_csv_close(&r->csv, &ce);
            if (crc != DS_OK && rc == DS_OK) {
                rc = crc;
                if (err) *err = ce;
            }
        } else {
            ds_csv_abort(&r->csv);
        }
    }
    if (r->frame) ds_frame_set_profile(r->frame, NULL);
    ds_sim_free(r->sim);
    for (int i = 0; q->slots && i < q->n_slots; i++) free(q->slots[i].rgb);
    free(q->slots);
    free(q->order);
    free(r->h.s);
    free(r->sector);
    free(r->rev);
    return rc;
}

int ds_animator_run(ds_animator *a, const ds_scenario *sc, const ds_animate_options *o,
                    ds_animate_result *res, ds_error *err) {
    memset(res, 0, sizeof *res);
    const double t_start = ds_clock_seconds();
    double to;
    int rc = begin_run(sc, o, &to, err);
    if (rc != DS_OK) return rc;
    const int total = ds_animate_frame_count(o->from, to, o->fps, o->speed);
    res->total = total;
    if ((rc = ds_mkdir_p(o->out_dir, err)) != DS_OK) return rc;
    animation_run r;
    memset(&r, 0, sizeof r);
    r.s = *sc;
    if (r.s.run.duration < to) r.s.run.duration = to;
    if (r.s.run.average_from >= r.s.run.duration) r.s.run.average_from = 0;
    char csv_path[4096];
    if (o->csv_path)
        snprintf(csv_path, sizeof csv_path, "%s", o->csv_path);
    else
        snprintf(csv_path, sizeof csv_path, "%s/frames.csv", o->out_dir);
    rc = run_alloc(&r, o, err);
    if (rc == DS_OK) rc = run_open(&r, a, o, csv_path, err);
    const int first_frame = o->first > 0 ? o->first : 1;
    const int last_frame = o->last > 0 && o->last < total ? o->last : total;
    int stopped = 0;
    for (int k = 1; rc == DS_OK && !stopped && k <= last_frame; k++)
        rc = run_frame(&r, a, o, k, first_frame, total, &stopped, res, err);
    rc = run_close(&r, o, rc, res, err);
    res->ended = ds_clock_seconds();
    res->seconds = res->ended - t_start;
    return rc;
}

/* ---- frame jobs in worker processes ------------------------------------ */

struct ds_animate_jobs {
    ds_workers *workers;
    const ds_animate_job *jobs;
    int n, processes;
    int (*on_done)(int job, const ds_animate_result *r, void *user, ds_error *err);
    void *user;
};

/* llvmpipe's rasteriser threads per worker: with a core or less each, the
 * worker rasterises on its own thread (0), which spends no time handing
 * tiles over; a setting of the user's wins. */
static void match_rasteriser_threads(int processes) {
    if (getenv("LP_NUM_THREADS")) return;
    const long per = processes > 0 ? ds_batch_default_threads() / processes : 1;
    char value[24];
    snprintf(value, sizeof value, "%ld", per <= 1 ? 0L : per);
    setenv("LP_NUM_THREADS", value, 0);
}

static int job_init(void *user, int worker, void **state, ds_error *err) {
    (void)worker;
    const ds_animate_jobs *b = user;
    match_rasteriser_threads(b->processes);
    ds_animator *a = NULL;
    int rc = ds_animator_create(&a, err);
    *state = a;
    return rc;
}

static void job_fini(void *user, void *state) {
    (void)user;
    ds_animator_free(state);
}

static void count_frame(int frame, int total, double t, void *user) {
    (void)frame;
    (void)total;
    (void)t;
    __atomic_add_fetch((volatile int *)user, 1, __ATOMIC_RELAXED);
}

static int job_run(void *user, void *state, int job, void *result, volatile int *units,
                   const volatile int *cancel, ds_error *err) {
    const ds_animate_jobs *b = user;
    const ds_animate_job *j = &b->jobs[job];
    ds_animate_options o = j->options;
    o.cancel = cancel;
    o.progress = count_frame;
    o.progress_user = (void *)units;
    o.processes = 0;
    ds_animate_result *r = result;
    int rc = ds_animator_run(state, j->scenario, &o, r, err);
    if (rc == DS_OK && b->on_done) rc = b->on_done(job, r, b->user, err);
    return rc;
}

int ds_animate_jobs_start(const ds_animate_job *jobs, int n, int processes,
                          int (*on_done)(int job, const ds_animate_result *r, void *user,
                                         ds_error *err),
                          void *user, ds_animate_jobs **out, ds_error *err) {
    *out = NULL;
    ds_animate_jobs *b = calloc(1, sizeof *b);
    if (!b) return ds_error_set(err, DS_ERR_NOMEM, "animate: out of memory");
    b->jobs = jobs;
    b->n = n;
    b->processes = processes < 1 ? 1 : processes > DS_WORKERS_MAX ? DS_WORKERS_MAX : processes;
    if (b->processes > n && n > 0) b->processes = n;
    b->on_done = on_done;
    b->user = user;
    ds_workers_spec spec = {.jobs = n,
                            .workers = b->processes,
                            .result_size = sizeof(ds_animate_result),
                            .user = b,
                            .init = job_init,
                            .run = job_run,
                            .fini = job_fini};
    int rc = ds_workers_start(&spec, &b->workers, err);
    if (rc != DS_OK) {
        free(b);
        return rc;
    }
    *out = b;
    return DS_OK;
}

int ds_animate_jobs_frames(const ds_animate_jobs *b) { return ds_workers_units(b->workers); }
void ds_animate_jobs_cancel(ds_animate_jobs *b) { ds_workers_cancel(b->workers); }

int ds_animate_jobs_wait(ds_animate_jobs *b, const volatile int *cancel,
                         void (*progress)(int frames, void *user), void *user,
                         ds_animate_result *results, ds_error *err) {
    int last = -1;
    while (!ds_workers_done(b->workers)) {
        if (cancel && *cancel) ds_workers_cancel(b->workers);
        const int frames = ds_workers_units(b->workers);
        if (progress && frames != last) progress(frames, user);
        last = frames;
        struct timespec nap = {0, 50 * 1000 * 1000};
        nanosleep(&nap, NULL);
    }
    if (progress) progress(ds_workers_units(b->workers), user);
    int rc = ds_workers_finish(b->workers, NULL, results, err);
    free(b);
    return rc;
}

/* ---- one animation over worker processes -------------------------------- */

typedef struct run_progress {
    const ds_animate_options *o;
    int first, total;
} run_progress;

static void run_progress_fn(int frames, void *user) {
    const run_progress *p = user;
    if (frames > 0 && p->o->progress)
        p->o->progress(
            p->first + frames - 1, p->total,
            ds_animate_frame_time(p->o->from, p->o->fps, p->o->speed, p->first + frames - 1),
            p->o->progress_user);
}

/* The chunks' CSV rows, in frame order, under one header: the file one
 * process writes. */
static int join_csv(const char *path, char (*parts)[4096], int n, ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    for (int i = 0; rc == DS_OK && i < n; i++) {
        char *text = NULL;
        size_t len = 0;
        if (ds_file_read(parts[i], (size_t)1 << 30, &text, &len, NULL) != DS_OK) continue;
        const char *body = memchr(text, '\n', len);
        body = body ? body + 1 : text + len;
        if (i == 0) fwrite(text, 1, (size_t)(body - text), f.fp);
        fwrite(body, 1, len - (size_t)(body - text), f.fp);
        free(text);
    }
    return rc == DS_OK ? ds_afile_commit(&f, err) : rc;
}

static int animate_in_workers(const ds_scenario *sc, const ds_animate_options *o,
                              ds_animate_result *res, ds_error *err) {
    const double t_start = ds_clock_seconds();
    double to;
    int rc = begin_run(sc, o, &to, err);
    if (rc != DS_OK) return rc;
    const int total = ds_animate_frame_count(o->from, to, o->fps, o->speed);
    const int first = o->first > 0 ? o->first : 1;
    const int last = o->last > 0 && o->last < total ? o->last : total;
    res->total = total;
    if ((rc = ds_mkdir_p(o->out_dir, err)) != DS_OK) return rc;
    char csv_path[4096];
    ds_path_printf(csv_path, sizeof csv_path, NULL, "%s", o->csv_path ? o->csv_path : "");
    if (!o->csv_path) ds_path_printf(csv_path, sizeof csv_path, NULL, "%s/frames.csv", o->out_dir);
    /* a few chunks per worker: an uneven one (stick-slip draws more) delays
     * no one for long; each pre-rolls the simulation to its first frame */
    const int frames = last >= first ? last - first + 1 : 0;
    int n = o->processes * 4 < frames ? o->processes * 4 : frames;
    if (n < 1) n = 1;
    ds_animate_job *jobs = calloc((size_t)n, sizeof *jobs);
    char(*parts)[4096] = calloc((size_t)n, sizeof *parts);
    ds_animate_result *results = calloc((size_t)n, sizeof *results);
    if (!jobs || !parts || !results) rc = ds_error_set(err, DS_ERR_NOMEM, "animate: out of memory");
    for (int i = 0; rc == DS_OK && i < n; i++) {
        ds_path_printf(parts[i], sizeof parts[i], NULL, "%s.part%03d", csv_path, i);
        jobs[i].scenario = sc;
        jobs[i].options = *o;
        jobs[i].options.first = first + (int)((long)frames * i / n);
        jobs[i].options.last = first + (int)((long)frames * (i + 1) / n) - 1;
        jobs[i].options.csv_path = parts[i];
    }
    ds_animate_jobs *b = NULL;
    if (rc == DS_OK) rc = ds_animate_jobs_start(jobs, n, o->processes, NULL, NULL, &b, err);
    run_progress p = {o, first, total};
    if (rc == DS_OK) rc = ds_animate_jobs_wait(b, o->cancel, run_progress_fn, &p, results, err);
    for (int i = 0; results && i < n; i++) {
        res->frames += results[i].frames;
        if (results[i].status != DS_OK && res->status == DS_OK) {
            res->status = results[i].status;
            snprintf(res->message, sizeof res->message, "%s", results[i].message);
        }
    }
    /* as one process: the CSV when done or interrupted, none after an error */
    if (jobs && (rc == DS_OK || rc == DS_STOP_INTERRUPTED)) {
        ds_error ce;
        int crc = join_csv(csv_path, parts, n, &ce);
        if (crc != DS_OK && rc == DS_OK) {
            rc = crc;
            if (err) *err = ce;
        }
    }
    for (int i = 0; parts && i < n; i++) remove(parts[i]);
    free(jobs);
    free(parts);
    free(results);
    res->ended = ds_clock_seconds();
    res->seconds = res->ended - t_start;
    return rc;
}
