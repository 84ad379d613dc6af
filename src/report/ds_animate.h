/* ds_animate: the animation frame loop.
 *
 * Runs one scenario's simulation forward and, at video frame k = 1, 2, ...,
 * shows simulated time t_k = from + (k - 1) speed / fps (speed: simulated
 * seconds per video second, below 1 slow motion, above 1 time lapse).  Each
 * composite frame (ds_frame) is rendered on the calling thread and handed
 * through a bounded queue to encoder threads that write
 * DIR/frame_00001.png, ...; DIR/frames.csv gives each frame's time and
 * state.  Memory is flat in the number of frames: a fixed number of image
 * buffers and a trailing window of samples.  Frames already written stay
 * when a run stops early (the result says why). */
#ifndef DS_ANIMATE_H
#define DS_ANIMATE_H

#include "drillscope/ds_config.h"
#include "drillscope/ds_error.h"
#include "ds_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Requests for more frames than this are refused before anything is
 * written (at 1280x720 a frame is ~0.2 MB). */
#define DS_ANIMATE_MAX_FRAMES 1000000

/* Where the time of a run goes (benchmarks; see ds_frame_set_profile):
 * seconds summed over the frames drawn. */
typedef struct ds_animate_profile {
    ds_frame_profile frame;             /* the drawing, stage by stage */
    double simulate_wall;               /* advancing the simulation and sampling profiles */
    double readback_wall, readback_cpu; /* the frame's image copied out as RGB */
    double queue_wait_wall;             /* the renderer waiting for a free image slot */
    double png_wall, png_cpu;           /* encoding and writing, on the encoder threads */
} ds_animate_profile;

typedef struct ds_animate_options {
    const char *out_dir;        /* created if missing */
    double from, to;            /* simulated interval [s]; to < 0: the run's duration */
    double fps;                 /* video frames per second */
    double speed;               /* simulated seconds per video second */
    int width, height;          /* frame size [px] */
    double axial_exaggeration;  /* bit axial motion and rock relief */
    double tool_exaggeration;   /* tool contraction */
    double window;              /* strip charts' trailing window [s] */
    double trail;               /* E-S trail [s] */
    int captions;               /* 1: teaching captions (ds_frame_setup.captions) */
    double text_scale;          /* ds_frame_setup.text_scale (0.5 to 3) */
    int encoders;               /* PNG encoder threads (>= 1) */
    int first, last;            /* write only frames first..last (1-based; 0: from the
                                   first / to the last); the frames before are still
                                   simulated at their times, so a range renders exactly
                                   what the whole sequence would (shards, resumes) */
    const char *csv_path;       /* the frames' CSV (NULL: DIR/frames.csv) */
    const volatile int *cancel; /* nonzero stops after the current frame (may be NULL) */
    /* called after each frame is queued (may be NULL) */
    void (*progress)(int frame, int total, double t, void *user);
    void *progress_user;
    ds_animate_profile *profile; /* NULL, or summed into (slows drawing; benchmarks only) */
    int processes;               /* ds_animate_run only: 0 or 1 renders in this process; N > 1
                                    in N worker processes, chunk by chunk (see
                                    ds_animate_jobs_start for the precondition) */
} ds_animate_options;

/* Options from a scenario's [animation] settings (out_dir NULL, no
 * progress, no cancel, one encoder thread). */
void ds_animate_options_from(const ds_animation_settings *a, ds_animate_options *o);

typedef struct ds_animate_result {
    int frames;        /* frames written */
    int total;         /* frames requested */
    double seconds;    /* wall time */
    double ended;      /* ds_clock_seconds() at the end: a monotonic clock, the same in
                          every process */
    int status;        /* DS_OK or the DS_STOP_* code that ended the simulation */
    char message[512]; /* why it stopped early, if status != DS_OK */
} ds_animate_result;

/* Number of frames for [from, to] at fps and speed: every t_k <= to. */
int ds_animate_frame_count(double from, double to, double fps, double speed);
/* Simulated time of frame k (1-based). */
double ds_animate_frame_time(double from, double fps, double speed, int k);

/* Checks the options against the scenario without writing anything (what
 * ds_animate_run checks first, out_dir aside): the ranges of fps, speed,
 * exaggerations, window, trail, size and encoders, 0 <= from <= to, the
 * frame limit, and the step limit of the run extended to `to`
 * (DS_CONFIG_MAX_STEPS).  DS_ERR_RANGE saying which. */
int ds_animate_check(const ds_scenario *s, const ds_animate_options *o, ds_error *err);

/* Removes the frames an earlier, longer sequence left in dir: every
 * frame_NNNNN.png with NNNNN > last that is a complete PNG written by
 * drillscope (its Software text chunk says so; anything else is left
 * alone).  Returns the count removed. */
int ds_animate_remove_frames_after(const char *dir, int last);

/* A renderer kept from one run to the next: its GL context, and its frame
 * while the next run draws the same scenario at the same settings (a new
 * context compiles its shaders again; a new frame in the same context
 * reuses them, ds_gl_program).  One thread at a time; *out is the caller's
 * (ds_animator_free).  Output is the same as ds_animate_run's. */
typedef struct ds_animator ds_animator;
int ds_animator_create(ds_animator **out, ds_error *err);
void ds_animator_free(ds_animator *a); /* NULL ok */
int ds_animator_run(ds_animator *a, const ds_scenario *s, const ds_animate_options *o,
                    ds_animate_result *result, ds_error *err);

/* ---- frame jobs in worker processes ------------------------------------
 *
 * Ranges of frames (of one animation or of several) rendered by worker
 * processes (ds_workers), each with one ds_animator, so a worker that draws
 * consecutive chunks of a scenario builds its context and frame once; each
 * process's llvmpipe rasterises on its own, without threads when there is
 * one core per worker (LP_NUM_THREADS, unless set).  Precondition: no GL
 * context was created in this process before, and no other thread runs.
 * The frames written are the same as ds_animate_run's. */
typedef struct ds_animate_job {
    const ds_scenario *scenario; /* resolved */
    ds_animate_options options;  /* with first/last and csv_path; progress, cancel and
                                    processes are ignored (the jobs' own) */
} ds_animate_job;

typedef struct ds_animate_jobs ds_animate_jobs;

/* Starts `processes` workers (capped at n) on jobs[0..n), which must stay
 * unchanged until ds_animate_jobs_wait.  on_done (may be NULL) runs in the
 * worker after each job that returned DS_OK, with its result (the report
 * leaves a part file there); its error fails the job.  *out is the
 * caller's (ds_animate_jobs_wait). */
int ds_animate_jobs_start(const ds_animate_job *jobs, int n, int processes,
                          int (*on_done)(int job, const ds_animate_result *r, void *user,
                                         ds_error *err),
                          void *user, ds_animate_jobs **out, ds_error *err);
/* Frames written so far. */
int ds_animate_jobs_frames(const ds_animate_jobs *b);
/* Asks the workers to stop after their current frame. */
void ds_animate_jobs_cancel(ds_animate_jobs *b);
/* Waits for the jobs, polling *cancel (may be NULL; nonzero stops the
 * workers after their current frame) and calling progress (may be NULL)
 * with the frames written, about 20 times a second; fills results[0..n)
 * (may be NULL) and frees b.  Returns DS_OK, DS_STOP_INTERRUPTED, or the
 * first failed job's error. */
int ds_animate_jobs_wait(ds_animate_jobs *b, const volatile int *cancel,
                         void (*progress)(int frames, void *user), void *user,
                         ds_animate_result *results, ds_error *err);

/* Renders the frames.  The scenario must be resolved.  Returns DS_OK (see
 * result->status for a simulation that left the model's domain),
 * DS_ERR_RANGE for bad options, DS_ERR_GL, DS_ERR_IO, DS_ERR_NOMEM, or
 * DS_STOP_INTERRUPTED when cancelled. */
int ds_animate_run(const ds_scenario *s, const ds_animate_options *o, ds_animate_result *result,
                   ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
