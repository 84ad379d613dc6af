/* ds_report: tasks, shards, part files, merge. */
#define _POSIX_C_SOURCE 200809L
#include "drillscope/ds_report.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ds_animate.h"
#include "ds_clock.h"
#include "ds_constants.h"
#include "ds_file.h"
#include "report_impl.h"

const char *const ds_report_scenario_names[DS_REPORT_SCENARIOS] = {"bm_50", "ast_50", "bm_120",
                                                                   "ast_120"};

int ds_report_parse_shard(const char *text, int *index, int *count, ds_error *err) {
    char *end;
    errno = 0;
    long k = strtol(text, &end, 10);
    if (end == text || *end != '/' || errno)
        return ds_error_set(err, DS_ERR_USAGE, "--shard: expected K/N (e.g. 0/4), got '%s'", text);
    const char *rest = end + 1;
    long n = strtol(rest, &end, 10);
    if (end == rest || *end || errno || n < 1 || n > 100000 || k < 0 || k >= n)
        return ds_error_set(err, DS_ERR_USAGE,
                            "--shard: expected K/N with 0 <= K < N <= 100000, got '%s'", text);
    *index = (int)k;
    *count = (int)n;
    return DS_OK;
}

/* ---- configuration ----------------------------------------------------------- */

/* FNV-1a over the configuration text and the overrides: parts from another
 * configuration are never mixed in. */
static void config_hash(const char *text, size_t len, const char *const *sets, int n_sets,
                        char out[17]) {
    unsigned long long h = 1469598103934665603ULL;
    for (size_t i = 0; i < len; i++) h = (h ^ (unsigned char)text[i]) * 1099511628211ULL;
    for (int k = 0; k < n_sets; k++) {
        h = (h ^ 0x1F) * 1099511628211ULL;
        for (const char *p = sets[k]; *p; p++) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
    }
    snprintf(out, 17, "%016llx", h);
}

/* Parts, configurations and chunk rows are small; 256 MiB bounds a
 * corrupted or hostile directory. */
static int read_file(const char *path, char **text, size_t *len, ds_error *err) {
    return ds_file_read(path, (size_t)256 << 20, text, len, err);
}

static int write_text(const char *path, const char *text, size_t len, ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    fwrite(text, 1, len, f.fp);
    return ds_afile_commit(&f, err);
}

static void path_join(char *out, size_t size, const char *a, const char *b) {
    ds_path_printf(out, size, NULL, "%s/%s", a, b);
}

/* The four scenarios of the configuration text, with the overrides. */
static int resolve_scenarios(const char *name, const char *text, size_t len,
                             const char *const *sets, int n_sets, ds_report_data *d,
                             ds_error *err) {
    ds_config *cfg = NULL;
    int rc = ds_config_load_memory(text, len, name, &cfg, err);
    if (rc != DS_OK) return rc;
    for (int s = 0; s < DS_REPORT_SCENARIOS && rc == DS_OK; s++) {
        int found = 0;
        for (int i = 0; i < ds_config_scenario_count(cfg); i++)
            found |= strcmp(ds_config_scenario_name(cfg, i), ds_report_scenario_names[s]) == 0;
        if (!found)
            rc = ds_error_set(err, DS_ERR_CONFIG,
                              "%s: the report needs the scenarios bm_50, ast_50, bm_120 and "
                              "ast_120; '%s' is missing",
                              name, ds_report_scenario_names[s]);
        else
            rc = ds_config_resolve(cfg, ds_report_scenario_names[s], sets, n_sets, &d->scen[s],
                                   err);
    }
    ds_config_free(cfg);
    return rc;
}

/* ---- tasks ------------------------------------------------------------------- */

typedef enum task_kind { TASK_RUN, TASK_SWEEP, TASK_TRANSIENT, TASK_FRAMES } task_kind;

typedef struct task {
    task_kind kind;
    int scen, point; /* point: sweep point, or frame chunk */
} task;

static int frame_total(const ds_scenario *s) {
    const ds_animation_settings *a = &s->animation;
    double to = a->to < 0 ? s->run.duration : a->to;
    return ds_animate_frame_count(a->from, to, a->fps, a->speed);
}

static int frame_chunks(const ds_report_data *d, int s) {
    const int chunk = d->scen[DS_BM_50].report.frame_chunk;
    return d->animations ? (frame_total(&d->scen[s]) + chunk - 1) / chunk : 0;
}

/* The fixed task order: the four runs, each scenario's sweep, the
 * start-up checks, the frame chunks of each animation. */
static int plan_tasks(const ds_report_data *d, task **out) {
    int n = DS_REPORT_SCENARIOS * (1 + d->points);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        n += frame_chunks(d, s) + (ds_report_has_transient_check(s) ? d->points : 0);
    task *t = calloc((size_t)n, sizeof *t);
    if (!t) return -1;
    int k = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) t[k++] = (task){TASK_RUN, s, 0};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int p = 0; p < d->points; p++) t[k++] = (task){TASK_SWEEP, s, p};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int p = 0; ds_report_has_transient_check(s) && p < d->points; p++)
            t[k++] = (task){TASK_TRANSIENT, s, p};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int c = 0; c < frame_chunks(d, s); c++) t[k++] = (task){TASK_FRAMES, s, c};
    *out = t;
    return n;
}

static void task_job(const ds_report_data *d, const task *t, ds_batch_job *job) {
    job->phys = d->scen[t->scen].phys;
    job->run = d->scen[t->scen].run;
    if (t->kind == TASK_SWEEP || t->kind == TASK_TRANSIENT)
        job->phys.drive.rop = d->sweep_rop[t->point];
    if (t->kind == TASK_TRANSIENT) {
        const ds_report_settings *rs = &d->scen[t->scen].report;
        memset(&job->run.initial, 0, sizeof job->run.initial);
        job->run.initial.bit_depth = rs->transient_check_offset;
        job->run.duration = rs->transient_check_duration;
        job->run.average_from = 0.0;
    }
}

static void part_name(const task *t, char *out, size_t size) {
    const char *name = ds_report_scenario_names[t->scen];
    if (t->kind == TASK_RUN)
        snprintf(out, size, "run_%s.part", name);
    else if (t->kind == TASK_SWEEP)
        snprintf(out, size, "sweep_%s_%03d.part", name, t->point);
    else if (t->kind == TASK_TRANSIENT)
        snprintf(out, size, "transient_%s_%03d.part", name, t->point);
    else
        snprintf(out, size, "frames_%s_%03d.part", name, t->point);
}

static ds_batch_result *task_result(ds_report_data *d, const task *t) {
    if (t->kind == TASK_TRANSIENT) return &d->transient[t->scen][t->point];
    return t->kind == TASK_RUN ? &d->run[t->scen] : &d->sweep[t->scen][t->point];
}

/* ---- part files: "key value" lines, numbers with %.17g ------------------------ */

#define STAT(f) {#f, offsetof(ds_sim_stats, f)}
static const struct {
    const char *name;
    size_t offset;
} STAT_DOUBLES[] = {
    STAT(t_end), STAT(window), STAT(wob_mean), STAT(wc_mean), STAT(wf_mean), STAT(w_hold_mean),
    STAT(tob_mean),
    STAT(tc_mean), STAT(tf_mean), STAT(doc_mean), STAT(bit_velocity_min), STAT(bit_velocity_max),
    STAT(bit_speed_min), STAT(bit_speed_max), STAT(contraction_min), STAT(contraction_max),
    STAT(regime_fraction[0]), STAT(regime_fraction[1]), STAT(regime_fraction[2]),
    STAT(regime_fraction[3]), STAT(axial_stick_fraction), STAT(torsional_stick_fraction),
    STAT(mse), STAT(drilling_strength), STAT(efficiency), STAT(mse_time_averaged_doc),
    STAT(drilling_strength_time_averaged_doc), STAT(efficiency_time_averaged_doc),
    STAT(ci95[DS_AVG_WOB]), STAT(ci95[DS_AVG_WC]), STAT(ci95[DS_AVG_WF]),
    STAT(ci95[DS_AVG_W_HOLD]), STAT(ci95[DS_AVG_TOB]), STAT(ci95[DS_AVG_TC]),
    STAT(ci95[DS_AVG_TF]), STAT(ci95[DS_AVG_DOC]), STAT(ci95[DS_AVG_MSE]),
    STAT(ci95[DS_AVG_DRILLING_STRENGTH]), STAT(ci95[DS_AVG_EFFICIENCY]),
    STAT(ci95[DS_AVG_MSE_TA]), STAT(ci95[DS_AVG_DRILLING_STRENGTH_TA]),
    STAT(ci95[DS_AVG_EFFICIENCY_TA]), STAT(ci95[DS_AVG_AXIAL_STICK]),
    STAT(ci95[DS_AVG_TORSIONAL_STICK]), STAT(ci_batch_length),
};
_Static_assert(DS_AVG_COUNT == 16, "every interval has its line in the part file");
#undef STAT
enum { N_STAT_DOUBLES = sizeof STAT_DOUBLES / sizeof STAT_DOUBLES[0] };

static int write_part(const char *path, const char *hash, const ds_batch_result *r,
                      ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    fprintf(fp, "drillscope-part 3\nconfig %s\nrc %d\nstatus %d\nsteps %lld\nevents %lld\n"
                "impulsive %lld\nhistory %lld\nci_batches %d\nunsettled %u\n",
            hash, r->rc, r->stats.status, r->stats.steps, r->stats.events,
            r->stats.impulsive_entries, r->stats.history_bytes, r->stats.ci_batches,
            r->stats.unsettled);
    for (int i = 0; i < N_STAT_DOUBLES; i++) {
        double v;
        memcpy(&v, (const char *)&r->stats + STAT_DOUBLES[i].offset, sizeof v);
        fprintf(fp, "%s %.17g\n", STAT_DOUBLES[i].name, v);
    }
    /* messages are one line by construction */
    fprintf(fp, "message %s\nerror %s\n", r->stats.message, r->error);
    return ds_afile_commit(&f, err);
}

/* Reads a part; 1 if it exists, is complete and belongs to hash, else 0. */
static int read_part(const char *path, const char *hash, ds_batch_result *r) {
    FILE *fp = fopen(path, "r");
    if (!fp) return 0;
    char line[2048];
    int ok = 0, fields = 0;
    memset(r, 0, sizeof *r);
    if (fgets(line, sizeof line, fp) && strcmp(line, "drillscope-part 3\n") == 0) ok = 1;
    while (ok && fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\n")] = '\0';
        char *sp = strchr(line, ' ');
        const char *value = sp ? sp + 1 : "";
        if (sp) *sp = '\0';
        if (strcmp(line, "config") == 0) {
            ok = strcmp(value, hash) == 0;
        } else if (strcmp(line, "rc") == 0) {
            r->rc = atoi(value);
        } else if (strcmp(line, "status") == 0) {
            r->stats.status = atoi(value);
        } else if (strcmp(line, "steps") == 0) {
            r->stats.steps = atoll(value);
        } else if (strcmp(line, "events") == 0) {
            r->stats.events = atoll(value);
        } else if (strcmp(line, "impulsive") == 0) {
            r->stats.impulsive_entries = atoll(value);
        } else if (strcmp(line, "history") == 0) {
            r->stats.history_bytes = atoll(value);
        } else if (strcmp(line, "ci_batches") == 0) {
            r->stats.ci_batches = atoi(value);
        } else if (strcmp(line, "unsettled") == 0) {
            r->stats.unsettled = (unsigned)strtoul(value, NULL, 10);
            r->stats.settled = r->stats.unsettled == 0;
        } else if (strcmp(line, "message") == 0) {
            snprintf(r->stats.message, sizeof r->stats.message, "%s", value);
        } else if (strcmp(line, "error") == 0) {
            snprintf(r->error, sizeof r->error, "%s", value);
            fields++; /* the last line: the part is complete */
        } else {
            for (int i = 0; i < N_STAT_DOUBLES; i++)
                if (strcmp(line, STAT_DOUBLES[i].name) == 0) {
                    double v = strtod(value, NULL);
                    memcpy((char *)&r->stats + STAT_DOUBLES[i].offset, &v, sizeof v);
                    fields++;
                }
        }
    }
    fclose(fp);
    return ok && fields == N_STAT_DOUBLES + 1;
}

/* ---- running a shard -------------------------------------------------------- */

typedef struct job_sink {
    ds_report_data *d;
    const task *tasks;
    const int *task_of_job;
    ds_batch_result *results;
    const char *parts_dir;
    const ds_report_options *opt;
    const char *stage;
    int write_failed;
    ds_error err;
} job_sink;

/* Runs in a batch worker, one call at a time: keep the result and leave its
 * part, so an interrupted report loses only the runs still going. */
static void on_job_done(int index, int done, int total, void *user) {
    job_sink *k = user;
    const task *t = &k->tasks[k->task_of_job[index]];
    ds_batch_result *r = task_result(k->d, t);
    *r = k->results[index];
    char name[64], path[4096];
    part_name(t, name, sizeof name);
    path_join(path, sizeof path, k->parts_dir, name);
    /* an interrupted run's averages are incomplete: no part for it */
    if (r->rc != DS_STOP_INTERRUPTED && !k->write_failed &&
        write_part(path, k->d->config_hash, r, &k->err) != DS_OK)
        k->write_failed = 1;
    if (k->opt->progress) k->opt->progress(k->stage, done, total, k->opt->progress_user);
}

/* 4 runs of 1e6 samples: about 0.5 GB at most */
#define MAX_RECORDED_SAMPLES 1e6

static int load_common(const ds_report_options *opt, const char *config_name, const char *text,
                       size_t len, ds_report_data *d, ds_error *err) {
    memset(d, 0, sizeof *d);
    snprintf(d->config_name, sizeof d->config_name, "%s", config_name);
    d->animations = opt->animations;
    config_hash(text, len, opt->sets, opt->n_sets, d->config_hash);
    int rc = resolve_scenarios(config_name, text, len, opt->sets, opt->n_sets, d, err);
    if (rc != DS_OK) return rc;
    const ds_report_settings *rs = &d->scen[DS_BM_50].report;
    if (!(rs->sweep_to > rs->sweep_from))
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: report.sweep_to must be above report.sweep_from", config_name);
    d->points = rs->sweep_points;
    d->sweep_rop = calloc((size_t)d->points, sizeof *d->sweep_rop);
    int ok = d->sweep_rop != NULL;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        d->sweep[s] = calloc((size_t)d->points, sizeof *d->sweep[s]);
        ok = ok && d->sweep[s];
        if (ds_report_has_transient_check(s)) {
            d->transient[s] = calloc((size_t)d->points, sizeof *d->transient[s]);
            ok = ok && d->transient[s];
        }
        ds_record_init(&d->rec[s]);
    }
    if (!ok) return ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    for (int p = 0; p < d->points; p++)
        d->sweep_rop[p] =
            rs->sweep_from + (rs->sweep_to - rs->sweep_from) * p / (double)(d->points - 1);
    for (int s = 0; opt->animations && s < DS_REPORT_SCENARIOS; s++) {
        const ds_animation_settings *a = &d->scen[s].animation;
        double to = a->to < 0 ? d->scen[s].run.duration : a->to;
        double frames = (to - a->from) * a->fps / a->speed + 1.0;
        if (frames > DS_ANIMATE_MAX_FRAMES)
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: scenario %s: %.3g animation frames requested; the limit is "
                                "%d (raise animation.speed, lower animation.fps or narrow "
                                "animation.from/to)",
                                config_name, d->scen[s].name, frames, DS_ANIMATE_MAX_FRAMES);
        if (a->from > d->scen[s].run.duration || to > d->scen[s].run.duration)
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: scenario %s: the animation (%g to %g s) must lie inside the "
                                "run (0 to %g s)",
                                config_name, d->scen[s].name, a->from, to,
                                d->scen[s].run.duration);
    }
    /* the figures keep every sample of the four runs in memory */
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        double n = d->scen[s].run.duration * d->scen[s].run.sample_rate;
        if (n > MAX_RECORDED_SAMPLES)
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: scenario %s: run.duration x run.sample_rate = %.3g samples; "
                                "the report keeps every sample for its figures and allows at "
                                "most %.0g (about %.0f MB): lower run.sample_rate",
                                config_name, d->scen[s].name, n, MAX_RECORDED_SAMPLES,
                                MAX_RECORDED_SAMPLES * (double)sizeof(ds_sample) / 1e6);
    }
    return DS_OK;
}

static void free_data(ds_report_data *d) {
    free(d->sweep_rop);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        free(d->sweep[s]);
        free(d->transient[s]);
        ds_record_free(&d->rec[s]);
    }
}

static int threads_for(const ds_report_options *opt, const ds_report_data *d) {
    return opt->threads >= 0 ? opt->threads : d->scen[DS_BM_50].report.threads;
}

/* Runs the tasks of one kind that are this shard's and not done yet. */
static int run_stage(ds_report_data *d, const ds_report_options *opt, const task *tasks,
                     int n_tasks, task_kind kind, const char *parts, const char *stage,
                     ds_error *err) {
    ds_batch_job *jobs = calloc((size_t)n_tasks, sizeof *jobs);
    ds_batch_result *results = calloc((size_t)n_tasks, sizeof *results);
    int *task_of_job = calloc((size_t)n_tasks, sizeof *task_of_job);
    int rc = DS_OK, n_jobs = 0;
    if (!jobs || !results || !task_of_job)
        rc = ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    const int count = opt->shard_count > 0 ? opt->shard_count : 1;
    for (int i = 0; rc == DS_OK && i < n_tasks; i++) {
        if (tasks[i].kind != kind || i % count != opt->shard_index) continue;
        char name[64], path[4096];
        part_name(&tasks[i], name, sizeof name);
        path_join(path, sizeof path, parts, name);
        if (read_part(path, d->config_hash, task_result(d, &tasks[i]))) continue;
        task_job(d, &tasks[i], &jobs[n_jobs]);
        task_of_job[n_jobs++] = i;
    }
    if (rc == DS_OK && n_jobs > 0) {
        job_sink sink = {.d = d, .tasks = tasks, .task_of_job = task_of_job, .results = results,
                         .parts_dir = parts, .opt = opt, .stage = stage};
        rc = ds_batch_run(jobs, n_jobs, threads_for(opt, d), results, opt->cancel, on_job_done,
                          &sink, err);
        if (sink.write_failed && rc == DS_OK) {
            *err = sink.err;
            rc = err->code;
        }
    }
    free(jobs);
    free(results);
    free(task_of_job);
    return rc;
}

/* ---- frame chunks ---------------------------------------------------------- */

static int write_frames_part(const char *path, const char *hash, const ds_animate_result *r,
                             ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    fprintf(f.fp, "drillscope-frames 1\nconfig %s\nframes %d\nstatus %d\nmessage %s\n", hash,
            r->frames, r->status, r->message);
    return ds_afile_commit(&f, err);
}

/* 1 if the chunk's part exists for this configuration; *frames written. */
static int read_frames_part(const char *path, const char *hash, int *frames) {
    FILE *fp = fopen(path, "r");
    if (!fp) return 0;
    char line[1024], h[64] = "";
    int ok = fgets(line, sizeof line, fp) && strcmp(line, "drillscope-frames 1\n") == 0 &&
             fscanf(fp, "config %63s frames %d", h, frames) == 2 && strcmp(h, hash) == 0;
    fclose(fp);
    return ok;
}

static void frames_dir(const char *dir, int s, char *out, size_t size) {
    ds_path_printf(out, size, NULL, "%s/frames/%s", dir, ds_report_scenario_names[s]);
}

typedef struct frame_progress {
    const ds_report_options *opt;
    int done, total;
} frame_progress;

static void on_frame(int frame, int total, double t, void *user) {
    (void)total;
    (void)t;
    (void)frame;
    frame_progress *p = user;
    p->done++;
    if (p->opt->progress) p->opt->progress("frames", p->done, p->total, p->opt->progress_user);
}

/* This shard's frame chunks that are not done yet, as animation jobs,
 * rendered in worker processes that start before the simulations and
 * overlap them, or in this process after them. */
typedef struct frame_stage {
    ds_animate_job *jobs;
    char (*part)[4096]; /* each job's part file */
    char (*csv)[4096];  /* each job's CSV rows */
    char (*dir)[4096];  /* each job's frames directory */
    int n, total;       /* jobs, frames */
    const char *hash;
    ds_animate_jobs *workers; /* NULL: render in this process */
    double seconds;     /* wall time from the first frame job's start to the last's end */
} frame_stage;

/* In the worker, after a chunk: its part, so a rerun skips it. */
static int frame_chunk_done(int job, const ds_animate_result *r, void *user, ds_error *err) {
    const frame_stage *f = user;
    return write_frames_part(f->part[job], f->hash, r, err);
}

static int frame_processes(const ds_report_options *opt, const ds_report_data *d) {
    if (opt->frame_processes == 0) return 0;
    int n = opt->frame_processes > 0 ? opt->frame_processes : threads_for(opt, d);
    return n > 0 ? n : ds_batch_default_threads();
}

static int frames_start(ds_report_data *d, const ds_report_options *opt, const task *tasks,
                        int n_tasks, const char *parts, frame_stage *f, ds_error *err) {
    memset(f, 0, sizeof *f);
    f->hash = d->config_hash;
    const int count = opt->shard_count > 0 ? opt->shard_count : 1;
    int n = 0;
    for (int i = 0; i < n_tasks; i++) n += tasks[i].kind == TASK_FRAMES && i % count == opt->shard_index;
    if (n == 0) return DS_OK;
    f->jobs = calloc((size_t)n, sizeof *f->jobs);
    f->part = calloc((size_t)n, sizeof *f->part);
    f->csv = calloc((size_t)n, sizeof *f->csv);
    f->dir = calloc((size_t)n, sizeof *f->dir);
    if (!f->jobs || !f->part || !f->csv || !f->dir)
        return ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    for (int i = 0; i < n_tasks; i++) {
        const task *t = &tasks[i];
        if (t->kind != TASK_FRAMES || i % count != opt->shard_index) continue;
        char name[64];
        part_name(t, name, sizeof name);
        path_join(f->part[f->n], sizeof f->part[f->n], parts, name);
        int done;
        if (read_frames_part(f->part[f->n], d->config_hash, &done)) continue;
        const ds_scenario *sc = &d->scen[t->scen];
        const int chunk = d->scen[DS_BM_50].report.frame_chunk;
        const int total = frame_total(sc), first = t->point * chunk + 1;
        const int last = first + chunk - 1 < total ? first + chunk - 1 : total;
        frames_dir(opt->out_dir, t->scen, f->dir[f->n], sizeof f->dir[f->n]);
        ds_path_printf(f->csv[f->n], sizeof f->csv[f->n], NULL, "%s/frames_%s_%03d.csv", parts,
                       ds_report_scenario_names[t->scen], t->point);
        ds_animate_job *j = &f->jobs[f->n];
        j->scenario = sc;
        ds_animate_options_from(&sc->animation, &j->options);
        j->options.out_dir = f->dir[f->n];
        j->options.first = first;
        j->options.last = last;
        j->options.csv_path = f->csv[f->n];
        f->total += last - first + 1;
        f->n++;
    }
    const int procs = frame_processes(opt, d);
    if (f->n == 0 || procs == 0) return DS_OK;
    const double t0 = ds_clock_seconds();
    const int rc = ds_animate_jobs_start(f->jobs, f->n, procs, frame_chunk_done, f, &f->workers,
                                         err);
    if (rc == DS_OK) f->seconds = -t0;
    return rc;
}

static void on_frames(int frames, void *user) {
    frame_progress *p = user;
    p->done = frames;
    if (p->opt->progress) p->opt->progress("frames", p->done, p->total, p->opt->progress_user);
}

/* Waits for the workers (stopping them first unless `go`), or renders the
 * jobs here if `go`, with one renderer for all of them; frees what
 * frames_start allocated. */
static int frames_finish(const ds_report_options *opt, frame_stage *f, int go, ds_error *err) {
    frame_progress prog = {.opt = opt, .total = f->total};
    int rc = DS_OK;
    if (f->workers) {
        if (!go) ds_animate_jobs_cancel(f->workers);
        rc = ds_animate_jobs_wait(f->workers, opt->cancel, on_frames, &prog, NULL, err);
        f->seconds += ds_clock_seconds();
    } else if (f->n > 0 && go) {
        f->seconds = -ds_clock_seconds();
        ds_animator *a = NULL;
        rc = ds_animator_create(&a, err);
        for (int i = 0; rc == DS_OK && i < f->n; i++) {
            ds_animate_options o = f->jobs[i].options;
            o.cancel = opt->cancel;
            o.progress = on_frame;
            o.progress_user = &prog;
            ds_animate_result res;
            rc = ds_animator_run(a, f->jobs[i].scenario, &o, &res, err);
            if (rc == DS_OK) rc = frame_chunk_done(i, &res, f, err);
        }
        ds_animator_free(a);
        f->seconds += ds_clock_seconds();
    }
    free(f->jobs);
    free(f->part);
    free(f->csv);
    free(f->dir);
    const double seconds = f->seconds;
    memset(f, 0, sizeof *f);
    f->seconds = seconds;
    return rc;
}

/* Seconds each shard spent, added up by merge. */
static int write_timings(const char *parts, const ds_report_options *opt,
                         const ds_report_timings *t, ds_error *err) {
    char path[4096], text[256];
    ds_path_printf(path, sizeof path, NULL, "%s/timings_%d_of_%d.txt", parts, opt->shard_index,
             opt->shard_count > 0 ? opt->shard_count : 1);
    int n = snprintf(text, sizeof text,
                     "simulate %.6f\nsweep %.6f\nrender %.6f\nencode %.6f\nframes %.6f\n"
                     "wall %.6f\ncpu %.6f\n",
                     t->simulate, t->sweep, t->render, t->encode, t->frames, t->total, t->cpu);
    return write_text(path, text, (size_t)n, err);
}

/* Every path the report builds is the output directory plus a short name:
 * checking the directory once keeps them all within their 4096-byte
 * buffers. */
enum { MAX_DIR = 3000 };
static int check_dir(const char *dir, ds_error *err) {
    if (strlen(dir) > MAX_DIR)
        return ds_error_set(err, DS_ERR_RANGE, "output directory path longer than %d bytes",
                            MAX_DIR);
    return DS_OK;
}

int ds_report_run(const ds_report_options *opt, ds_report_outcome *outcome, ds_error *err) {
    const double wall0 = ds_clock_seconds(), cpu0 = ds_clock_cpu_seconds_with_children();
    if (outcome) memset(outcome, 0, sizeof *outcome);
    int rc0 = check_dir(opt->out_dir, err);
    if (rc0 != DS_OK) return rc0;
    char *text = NULL;
    size_t len = 0;
    int rc = read_file(opt->config_path, &text, &len, err);
    if (rc != DS_OK) return err->code = DS_ERR_CONFIG; /* a missing config is bad input */
    ds_report_data d;
    rc = load_common(opt, opt->config_path, text, len, &d, err);
    char parts[4096];
    path_join(parts, sizeof parts, opt->out_dir, "parts");
    if (rc == DS_OK) rc = ds_mkdir_p(parts, err);
    if (rc == DS_OK) {
        /* the configuration travels with the parts, for merge */
        char path[4096];
        path_join(path, sizeof path, parts, "config.ini");
        rc = write_text(path, text, len, err);
        if (rc == DS_OK) {
            size_t n = 1;
            for (int k = 0; k < opt->n_sets; k++) n += strlen(opt->sets[k]) + 1;
            char *sets = malloc(n);
            if (!sets) rc = ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
            size_t at = 0;
            for (int k = 0; sets && k < opt->n_sets; k++)
                at += (size_t)snprintf(sets + at, n - at, "%s\n", opt->sets[k]);
            path_join(path, sizeof path, parts, "sets.txt");
            if (sets) rc = write_text(path, sets, at, err);
            free(sets);
            /* the name the user gave, for the report's pages */
            path_join(path, sizeof path, parts, "config_name.txt");
            if (rc == DS_OK) rc = write_text(path, opt->config_path, strlen(opt->config_path), err);
            /* whether the shards render frames: merge must expect them */
            path_join(path, sizeof path, parts, "animations.txt");
            if (rc == DS_OK) rc = write_text(path, opt->animations ? "1\n" : "0\n", 2, err);
        }
    }
    task *tasks = NULL;
    int n_tasks = rc == DS_OK ? plan_tasks(&d, &tasks) : 0;
    if (rc == DS_OK && n_tasks < 0) rc = ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    /* the frames first: in worker processes they render while this one
     * simulates (forked before any thread or GL context exists here) */
    frame_stage frames = {0};
    if (rc == DS_OK) rc = frames_start(&d, opt, tasks, n_tasks, parts, &frames, err);
    double t0 = ds_clock_seconds();
    if (rc == DS_OK) rc = run_stage(&d, opt, tasks, n_tasks, TASK_RUN, parts, "scenarios", err);
    d.timings.simulate += ds_clock_seconds() - t0;
    t0 = ds_clock_seconds();
    if (rc == DS_OK) rc = run_stage(&d, opt, tasks, n_tasks, TASK_SWEEP, parts, "sweeps", err);
    if (rc == DS_OK)
        rc = run_stage(&d, opt, tasks, n_tasks, TASK_TRANSIENT, parts, "start-up checks", err);
    d.timings.sweep += ds_clock_seconds() - t0;
    {
        ds_error ferr;
        const int frc = frames_finish(opt, &frames, rc == DS_OK, &ferr);
        if (rc == DS_OK && frc != DS_OK) {
            rc = frc;
            if (err) *err = ferr;
        }
    }
    d.timings.frames += frames.seconds;
    d.timings.render += frames.seconds;
    d.timings.total = ds_clock_seconds() - wall0;
    d.timings.cpu = ds_clock_cpu_seconds_with_children() - cpu0;
    if (rc == DS_OK) rc = write_timings(parts, opt, &d.timings, err);
    free(tasks);
    free(text);
    free_data(&d);
    if (rc == DS_OK && (opt->shard_count <= 1)) {
        const char *dirs[1] = {opt->out_dir};
        rc = ds_report_merge(dirs, 1, opt->out_dir, opt, outcome, err);
    }
    return rc;
}

/* ---- merge ------------------------------------------------------------------- */

static int load_parts_config(const char *dir, char **text, size_t *len, char ***sets,
                             int *n_sets, ds_error *err) {
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/parts/config.ini", dir);
    int rc = read_file(path, text, len, err);
    if (rc != DS_OK)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: no report parts here (%s is missing)", dir,
                            path);
    ds_path_printf(path, sizeof path, NULL, "%s/parts/sets.txt", dir);
    char *st = NULL;
    size_t sl = 0;
    *sets = NULL;
    *n_sets = 0;
    if (read_file(path, &st, &sl, err) != DS_OK) return DS_OK; /* no overrides */
    int lines = 0;
    for (size_t i = 0; i < sl; i++) lines += st[i] == '\n';
    *sets = calloc((size_t)lines + 1, sizeof **sets);
    char *save = NULL;
    for (char *tok = strtok_r(st, "\n", &save); tok && *sets; tok = strtok_r(NULL, "\n", &save)) {
        size_t n = strlen(tok) + 1;
        char *copy = malloc(n);
        if (!copy) break;
        memcpy(copy, tok, n);
        (*sets)[(*n_sets)++] = copy;
    }
    free(st);
    return DS_OK;
}

static void free_sets(char **sets, int n) {
    for (int i = 0; i < n; i++) free(sets[i]);
    free(sets);
}

/* The length of the limit cycle's transient: the first time after which the
 * bit speed's oscillation keeps 95 % of its steady peak-to-peak amplitude. */
static double transient_time(const ds_record *r, double average_from) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < r->n_samples; i++)
        if (r->samples[i].t >= average_from) {
            lo = fmin(lo, r->samples[i].bit_speed);
            hi = fmax(hi, r->samples[i].bit_speed);
        }
    const double amplitude = hi - lo;
    if (!(amplitude > 0.0)) return (double)NAN;
    /* windows of 20 s: the transient ends with the first window that
     * already swings as much as the limit cycle */
    const double window = 20.0;
    for (size_t i = 0; i < r->n_samples; i++) {
        double wlo = HUGE_VAL, whi = -HUGE_VAL;
        const double t0 = r->samples[i].t;
        if (t0 + window > r->samples[r->n_samples - 1].t) break;
        for (size_t j = i; j < r->n_samples && r->samples[j].t <= t0 + window; j++) {
            wlo = fmin(wlo, r->samples[j].bit_speed);
            whi = fmax(whi, r->samples[j].bit_speed);
        }
        if (whi - wlo >= 0.95 * amplitude) return t0;
        /* jump ahead a second: a 1 s resolution is all the comparison needs */
        while (i + 1 < r->n_samples && r->samples[i + 1].t < t0 + 1.0) i++;
    }
    return (double)NAN;
}

typedef struct record_job {
    ds_report_data *d;
    int scen;
    int rc;
    ds_error err;
    const volatile int *cancel;
} record_job;

static void *record_thread(void *arg) {
    record_job *j = arg;
    const ds_scenario *s = &j->d->scen[j->scen];
    j->rc = ds_record_run(&s->phys, &s->run, j->cancel, &j->d->rec[j->scen], &j->err);
    return NULL;
}

/* Records the four scenarios' time series, two at a time (one per core). */
static int record_all(ds_report_data *d, const volatile int *cancel, ds_error *err) {
    record_job jobs[DS_REPORT_SCENARIOS];
    pthread_t tid[DS_REPORT_SCENARIOS];
    int started[DS_REPORT_SCENARIOS] = {0};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        jobs[s] = (record_job){.d = d, .scen = s, .cancel = cancel};
        started[s] = pthread_create(&tid[s], NULL, record_thread, &jobs[s]) == 0;
        if (!started[s]) record_thread(&jobs[s]);
    }
    int rc = DS_OK;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        if (started[s]) pthread_join(tid[s], NULL);
        if (jobs[s].rc < 0 && rc == DS_OK) {
            *err = jobs[s].err;
            rc = jobs[s].rc;
        }
        if (jobs[s].rc == DS_STOP_INTERRUPTED && rc == DS_OK) rc = DS_STOP_INTERRUPTED;
    }
    return rc;
}

static int copy_file(const char *from, const char *to, ds_error *err) {
    char *data = NULL;
    size_t len = 0;
    int rc = read_file(from, &data, &len, err);
    if (rc == DS_OK) rc = write_text(to, data, len, err);
    free(data);
    return rc;
}

/* Frames of shards into out_dir, and one frames.csv per scenario from the
 * chunks' rows, in frame order. */
static int assemble_frames(ds_report_data *d, const task *tasks, int n_tasks,
                           const char *const *dirs, const int *home, const int *count,
                           const char *out_dir, ds_error *err) {
    int rc = DS_OK;
    for (int s = 0; rc == DS_OK && s < DS_REPORT_SCENARIOS; s++) {
        if (!frame_chunks(d, s)) continue;
        char out[4096], path[4096];
        frames_dir(out_dir, s, out, sizeof out);
        if ((rc = ds_mkdir_p(out, err)) != DS_OK) break;
        ds_afile csv;
        path_join(path, sizeof path, out, "frames.csv");
        if ((rc = ds_afile_open(&csv, path, err)) != DS_OK) break;
        int header_done = 0;
        d->frames[s] = 0;
        d->frame_fps[s] = d->scen[s].animation.fps;
        for (int i = 0; rc == DS_OK && i < n_tasks; i++) {
            const task *t = &tasks[i];
            if (t->kind != TASK_FRAMES || t->scen != s) continue;
            const char *src = dirs[home[i]];
            const int first = t->point * d->scen[DS_BM_50].report.frame_chunk + 1;
            if (strcmp(src, out_dir) != 0) {
                char sdir[4096];
                frames_dir(src, s, sdir, sizeof sdir);
                for (int k = first; rc == DS_OK && k < first + count[i]; k++) {
                    char a[4096], b[4096];
                    ds_path_printf(a, sizeof a, NULL, "%s/frame_%05d.png", sdir, k);
                    ds_path_printf(b, sizeof b, NULL, "%s/frame_%05d.png", out, k);
                    rc = copy_file(a, b, err);
                }
            }
            d->frames[s] += count[i];
            char chunk[4096];
            ds_path_printf(chunk, sizeof chunk, NULL, "%s/parts/frames_%s_%03d.csv", src,
                           ds_report_scenario_names[s], t->point);
            char *rows = NULL;
            size_t len = 0;
            if (rc == DS_OK && read_file(chunk, &rows, &len, err) == DS_OK) {
                /* the header line once, then every chunk's rows */
                const char *body = strchr(rows, '\n');
                body = body ? body + 1 : rows + len;
                if (!header_done) fwrite(rows, 1, (size_t)(body - rows), csv.fp);
                header_done = 1;
                fwrite(body, 1, len - (size_t)(body - rows), csv.fp);
            }
            free(rows);
        }
        if (rc == DS_OK)
            rc = ds_afile_commit(&csv, err);
        else
            ds_afile_abort(&csv);
    }
    return rc;
}

/* Adds the seconds the shards recorded in dir (timings_K_of_N.txt); returns
 * their wall time (the sum of their stages when they did not record it:
 * stages overlap now). */
static double add_shard_timings(const char *dir, ds_report_timings *t) {
    double sum = 0.0, wall = 0.0;
    int has_wall = 0;
    char parts[4096];
    ds_path_printf(parts, sizeof parts, NULL, "%s/parts", dir);
    DIR *dp = opendir(parts);
    if (!dp) return 0.0;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL) {
        if (strncmp(e->d_name, "timings_", 8) != 0 || strstr(e->d_name, ".tmp-")) continue;
        char path[8192];
        ds_path_printf(path, sizeof path, NULL, "%s/%s", parts, e->d_name);
        FILE *fp = fopen(path, "r");
        if (!fp) continue;
        char key[32];
        double v;
        while (fscanf(fp, "%31s %lf", key, &v) == 2) {
            if (strcmp(key, "wall") == 0) {
                wall += v;
                has_wall = 1;
                continue;
            }
            if (strcmp(key, "frames") == 0) {
                t->frames += v;
                continue;
            }
            if (strcmp(key, "cpu") == 0) {
                t->cpu += v;
                continue;
            }
            if (strcmp(key, "simulate") == 0) t->simulate += v;
            else if (strcmp(key, "sweep") == 0) t->sweep += v;
            else if (strcmp(key, "render") == 0) t->render += v;
            else if (strcmp(key, "encode") == 0) t->encode += v;
            else continue;
            sum += v;
        }
        fclose(fp);
    }
    closedir(dp);
    return has_wall ? wall : sum;
}

/* The ROP at the target WOB of every sweep, and of every start-up check. */
static int read_offs(ds_report_data *d, ds_error *err) {
    double *wob = malloc(sizeof(double) * (size_t)d->points);
    if (!wob) return ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const double target = d->scen[s].report.target_wob;
        for (int k = 0; k < 2; k++) {
            const ds_batch_result *r = k == 0 ? d->sweep[s] : d->transient[s];
            if (!r) continue;
            for (int p = 0; p < d->points; p++)
                wob[p] = r[p].stats.status == DS_OK ? r[p].stats.wob_mean : (double)NAN;
            if (k == 0)
                d->rop_at_target[s] = ds_batch_rop_at_wob(d->sweep_rop, wob, d->points, target,
                                                          &d->rop_spans_failed[s]);
            else
                d->rop_at_target_transient[s] = ds_batch_rop_at_wob(
                    d->sweep_rop, wob, d->points, target, &d->rop_transient_spans_failed[s]);
        }
        if (!d->transient[s]) d->rop_at_target_transient[s] = (double)NAN;
    }
    free(wob);
    return DS_OK;
}

int ds_report_failed_points(const ds_report_data *d, int s) {
    int n = 0;
    for (int p = 0; p < d->points; p++) n += d->sweep[s][p].stats.status != DS_OK;
    return n;
}

/* One warning line per failed scenario run and per failed sweep point. */
static void warn_failures(const ds_report_data *d, const ds_report_options *opt) {
    if (!opt->warning) return;
    char line[1024];
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const ds_sim_stats *st = &d->run[s].stats;
        if (st->status != DS_OK) {
            snprintf(line, sizeof line, "scenario %s failed: %s", ds_report_scenario_names[s],
                     st->message);
            opt->warning(line, opt->warning_user);
        }
        for (int p = 0; p < d->points; p++) {
            const ds_sim_stats *sp = &d->sweep[s][p].stats;
            if (sp->status == DS_OK) continue;
            snprintf(line, sizeof line, "sweep %s, V_0 = %.4g ft/hr failed: %s",
                     ds_report_scenario_names[s], d->sweep_rop[p] * DS_FT_HR_PER_M_S, sp->message);
            opt->warning(line, opt->warning_user);
        }
    }
}

static void count_outcome(const ds_report_data *d, ds_report_outcome *o) {
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        o->failed_scenarios += d->run[s].stats.status != DS_OK;
        o->failed_points += ds_report_failed_points(d, s);
    }
    ds_comparison rows[DS_REPORT_MAX_COMPARISONS];
    o->comparisons = ds_report_compare(d, rows);
    for (int i = 0; i < o->comparisons; i++) {
        o->disagreements += !rows[i].agrees;
        o->unexpected += rows[i].agrees == rows[i].expected;
    }
}

int ds_report_merge(const char *const *dirs, int n_dirs, const char *out_dir,
                    const ds_report_options *opt, ds_report_outcome *outcome, ds_error *err) {
    const double t_start = ds_clock_seconds(), cpu_start = ds_clock_cpu_seconds_with_children();
    if (outcome) memset(outcome, 0, sizeof *outcome);
    if (n_dirs < 1) return ds_error_set(err, DS_ERR_USAGE, "merge: no directories given");
    for (int k = 0; k < n_dirs; k++)
        if (check_dir(dirs[k], err) != DS_OK) return err->code;
    if (check_dir(out_dir, err) != DS_OK) return err->code;
    char *text = NULL, **sets = NULL;
    size_t len = 0;
    int n_sets = 0;
    int rc = load_parts_config(dirs[0], &text, &len, &sets, &n_sets, err);
    if (rc != DS_OK) return rc;
    ds_report_options o = *opt;
    o.sets = (const char *const *)sets;
    o.n_sets = n_sets;
    char config_name[256] = "config.ini", name_path[4096];
    char *stored = NULL;
    size_t stored_len = 0;
    ds_path_printf(name_path, sizeof name_path, NULL, "%s/parts/config_name.txt", dirs[0]);
    if (read_file(name_path, &stored, &stored_len, err) == DS_OK)
        snprintf(config_name, sizeof config_name, "%s", stored);
    free(stored);
    ds_path_printf(name_path, sizeof name_path, NULL, "%s/parts/animations.txt", dirs[0]);
    if (read_file(name_path, &stored, &stored_len, err) == DS_OK) {
        o.animations = stored[0] == '1';
        free(stored);
    }
    ds_report_data d;
    rc = load_common(&o, config_name, text, len, &d, err);
    task *tasks = NULL;
    int n_tasks = rc == DS_OK ? plan_tasks(&d, &tasks) : 0;
    int missing = 0;
    char first_missing[64] = "";
    int *frame_home = calloc((size_t)(n_tasks > 0 ? n_tasks : 1), sizeof *frame_home);
    int *frame_count = calloc((size_t)(n_tasks > 0 ? n_tasks : 1), sizeof *frame_count);
    if (rc == DS_OK && (!frame_home || !frame_count))
        rc = ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    for (int i = 0; rc == DS_OK && i < n_tasks; i++) {
        char name[64];
        part_name(&tasks[i], name, sizeof name);
        int found = 0;
        for (int k = 0; k < n_dirs && !found; k++) {
            char path[4096];
            ds_path_printf(path, sizeof path, NULL, "%s/parts/%s", dirs[k], name);
            if (tasks[i].kind == TASK_FRAMES) {
                int frames = 0;
                found = read_frames_part(path, d.config_hash, &frames);
                if (found) {
                    frame_home[i] = k;
                    frame_count[i] = frames;
                }
            } else {
                found = read_part(path, d.config_hash, task_result(&d, &tasks[i]));
            }
        }
        if (!found && missing++ == 0) snprintf(first_missing, sizeof first_missing, "%s", name);
    }
    if (rc == DS_OK && missing)
        rc = ds_error_set(err, DS_ERR_CONFIG,
                          "merge: %d of %d results are missing (first: %s); run the missing "
                          "shards, with the same configuration, first",
                          missing, n_tasks, first_missing);
    if (rc == DS_OK) rc = ds_mkdir_p(out_dir, err);
    if (rc == DS_OK && strcmp(out_dir, dirs[0]) != 0) {
        /* the merged directory carries the configuration too */
        char path[4096], partsdir[4096];
        path_join(partsdir, sizeof partsdir, out_dir, "parts");
        rc = ds_mkdir_p(partsdir, err);
        path_join(path, sizeof path, partsdir, "config.ini");
        if (rc == DS_OK) rc = write_text(path, text, len, err);
    }
    if (rc == DS_OK) {
        rc = read_offs(&d, err);
        warn_failures(&d, opt);
        double t0 = ds_clock_seconds();
        rc = record_all(&d, opt->cancel, err);
        d.timings.simulate += ds_clock_seconds() - t0;
        d.transient_bm_50 = transient_time(&d.rec[DS_BM_50], d.scen[DS_BM_50].run.average_from);
    }
    double shard_seconds = 0.0;
    for (int k = 0; rc == DS_OK && k < n_dirs; k++)
        shard_seconds += add_shard_timings(dirs[k], &d.timings);
    if (rc == DS_OK)
        rc = assemble_frames(&d, tasks, n_tasks, dirs, frame_home, frame_count, out_dir, err);
    if (rc == DS_OK) rc = ds_report_figures(&d, out_dir, err);
    d.timings.total = ds_clock_seconds() - t_start + shard_seconds;
    d.timings.cpu += ds_clock_cpu_seconds_with_children() - cpu_start;
    if (opt->timings) *opt->timings = d.timings;
    if (rc == DS_OK) rc = ds_report_summary(&d, out_dir, err);
    if (rc == DS_OK) rc = ds_report_html(&d, out_dir, err);
    if (rc == DS_OK && outcome) count_outcome(&d, outcome);
    free(frame_home);
    free(frame_count);
    free(tasks);
    free(text);
    free_sets(sets, n_sets);
    free_data(&d);
    return rc;
}
