/* ds_report: tasks, shards, part files, merge. */
#define _POSIX_C_SOURCE 200809L
#include "drillscope/ds_report.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ds_animate.h"
#include "ds_clock.h"
#include "ds_constants.h"
#include "ds_file.h"
#include "ds_gl.h"
#include "ds_ini.h"
#include "ds_png.h"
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

/* Parts and chunk rows are small; 256 MiB bounds a corrupted or hostile
 * directory (a configuration is bounded by DS_INI_MAX_BYTES). */
static int read_file(const char *path, char **text, size_t *len, ds_error *err) {
    return ds_file_read(path, (size_t)256 << 20, text, len, err);
}

/* A doubt about an input that the report resolves itself (a part it
 * recomputes, a timing it ignores): said through opt->warning. */
static void warn(const ds_report_options *opt, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void warn(const ds_report_options *opt, const char *fmt, ...) {
    if (!opt->warning) return;
    char msg[DS_ERROR_MESSAGE_MAX + 512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    opt->warning(msg, opt->warning_user);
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

/* The maps of report.maps, planned: every cell resolved, the runs listed. */
static int plan_maps(const ds_config *cfg, const char *name, const char *const *sets, int n_sets,
                     ds_report_data *d, ds_error *err) {
    const char *list = d->scen[DS_BM_50].report.maps;
    int rc = DS_OK;
    for (const char *p = list; *p && rc == DS_OK;) {
        p += strspn(p, " ,\t");
        const size_t w = strcspn(p, " ,\t");
        if (w == 0) break;
        char map[64];
        snprintf(map, sizeof map, "%.*s", (int)(w < sizeof map ? w : sizeof map - 1), p);
        p += w;
        if (d->n_maps >= DS_REPORT_MAX_MAPS)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: report.maps: at most %d maps", name,
                                DS_REPORT_MAX_MAPS);
        ds_map_spec spec;
        rc = ds_config_map(cfg, map, &spec, err);
        ds_map_request rq = {
            .cfg = cfg, .config_name = name, .spec = &spec, .sets = sets, .n_sets = n_sets};
        if (rc == DS_OK) rc = ds_map_plan(&rq, &d->maps[d->n_maps], err);
        if (rc == DS_OK) d->n_maps++;
    }
    return rc;
}

const ds_map_result *ds_report_map(const ds_report_data *d, const char *name) {
    for (int k = 0; k < d->n_maps; k++)
        if (strcmp(ds_map_spec_of(d->maps[k])->name, name) == 0) return d->maps[k];
    return NULL;
}

/* The four scenarios of the configuration text, with the overrides, and
 * the maps the report computes. */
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
            rc =
                ds_config_resolve(cfg, ds_report_scenario_names[s], sets, n_sets, &d->scen[s], err);
    }
    if (rc == DS_OK) rc = plan_maps(cfg, name, sets, n_sets, d, err);
    ds_config_free(cfg);
    return rc;
}

/* ---- tasks ------------------------------------------------------------------- */

typedef enum task_kind { TASK_RUN, TASK_SWEEP, TASK_TRANSIENT, TASK_MAP, TASK_FRAMES } task_kind;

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
        n += frame_chunks(d, s) + (d->transient[s] ? d->transient_points : 0);
    for (int m = 0; m < d->n_maps; m++) n += ds_map_run_count(d->maps[m]);
    task *t = calloc((size_t)n, sizeof *t);
    if (!t) return -1;
    int k = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) t[k++] = (task){TASK_RUN, s, 0};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int p = 0; p < d->points; p++) t[k++] = (task){TASK_SWEEP, s, p};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int p = 0; d->transient[s] && p < d->transient_points; p++)
            t[k++] = (task){TASK_TRANSIENT, s, p};
    for (int m = 0; m < d->n_maps; m++)
        for (int p = 0; p < ds_map_run_count(d->maps[m]); p++) t[k++] = (task){TASK_MAP, m, p};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int c = 0; c < frame_chunks(d, s); c++) t[k++] = (task){TASK_FRAMES, s, c};
    *out = t;
    return n;
}

static void task_job(const ds_report_data *d, const task *t, ds_batch_job *job) {
    if (t->kind == TASK_MAP) {
        *job = *ds_map_run_job(d->maps[t->scen], t->point);
        return;
    }
    job->phys = d->scen[t->scen].phys;
    job->run = d->scen[t->scen].run;
    if (t->kind == TASK_SWEEP) job->phys.drive.rop = d->sweep_rop[t->point];
    if (t->kind == TASK_TRANSIENT) job->phys.drive.rop = d->transient_rop[t->point];
    if (t->kind == TASK_TRANSIENT) {
        const ds_report_settings *rs = &d->scen[t->scen].report;
        memset(&job->run.initial, 0, sizeof job->run.initial);
        job->run.initial.bit_depth = rs->transient_check_offset;
        job->run.duration = rs->transient_check_duration;
        job->run.average_from = 0.0;
    }
}

static void part_name(const ds_report_data *d, const task *t, char *out, size_t size) {
    if (t->kind == TASK_MAP) {
        snprintf(out, size, "map_%s_%05d.part", ds_map_spec_of(d->maps[t->scen])->name, t->point);
        return;
    }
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
    if (t->kind == TASK_MAP) return ds_map_run_result(d->maps[t->scen], t->point);
    if (t->kind == TASK_TRANSIENT) return &d->transient[t->scen][t->point];
    return t->kind == TASK_RUN ? &d->run[t->scen] : &d->sweep[t->scen][t->point];
}

/* ---- part files: "key value" lines, numbers with %.17g ------------------------ */

#define STAT(f)                                                                                    \
    { #f, offsetof(ds_sim_stats, f) }
static const struct {
    const char *name;
    size_t offset;
} STAT_DOUBLES[] = {
    STAT(t_end),
    STAT(window),
    STAT(wob_mean),
    STAT(wc_mean),
    STAT(wf_mean),
    STAT(w_hold_mean),
    STAT(tob_mean),
    STAT(tc_mean),
    STAT(tf_mean),
    STAT(doc_mean),
    STAT(bit_velocity_min),
    STAT(bit_velocity_max),
    STAT(bit_speed_min),
    STAT(bit_speed_max),
    STAT(contraction_min),
    STAT(contraction_max),
    STAT(regime_fraction[0]),
    STAT(regime_fraction[1]),
    STAT(regime_fraction[2]),
    STAT(regime_fraction[3]),
    STAT(axial_stick_fraction),
    STAT(torsional_stick_fraction),
    STAT(mse),
    STAT(drilling_strength),
    STAT(efficiency),
    STAT(mse_time_averaged_doc),
    STAT(drilling_strength_time_averaged_doc),
    STAT(efficiency_time_averaged_doc),
    STAT(ci95[DS_AVG_WOB]),
    STAT(ci95[DS_AVG_WC]),
    STAT(ci95[DS_AVG_WF]),
    STAT(ci95[DS_AVG_W_HOLD]),
    STAT(ci95[DS_AVG_TOB]),
    STAT(ci95[DS_AVG_TC]),
    STAT(ci95[DS_AVG_TF]),
    STAT(ci95[DS_AVG_DOC]),
    STAT(ci95[DS_AVG_MSE]),
    STAT(ci95[DS_AVG_DRILLING_STRENGTH]),
    STAT(ci95[DS_AVG_EFFICIENCY]),
    STAT(ci95[DS_AVG_MSE_TA]),
    STAT(ci95[DS_AVG_DRILLING_STRENGTH_TA]),
    STAT(ci95[DS_AVG_EFFICIENCY_TA]),
    STAT(ci95[DS_AVG_AXIAL_STICK]),
    STAT(ci95[DS_AVG_TORSIONAL_STICK]),
    STAT(ci_batch_length),
};
_Static_assert(DS_AVG_COUNT == 16, "every interval has its line in the part file");
#undef STAT
enum { N_STAT_DOUBLES = sizeof STAT_DOUBLES / sizeof STAT_DOUBLES[0] };

/* Writes s and a newline, control characters as spaces. */
static void put_line(FILE *fp, const char *s) {
    for (; *s; s++) fputc((unsigned char)*s < 0x20 ? ' ' : *s, fp);
    fputc('\n', fp);
}

static int write_part(const char *path, const char *hash, const ds_batch_result *r, ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    fprintf(fp,
            "drillscope-part 3\nconfig %s\nrc %d\nstatus %d\nsteps %lld\nevents %lld\n"
            "impulsive %lld\nhistory %lld\nci_batches %d\nunsettled %u\n",
            hash, r->rc, r->stats.status, r->stats.steps, r->stats.events,
            r->stats.impulsive_entries, r->stats.history_bytes, r->stats.ci_batches,
            r->stats.unsettled);
    for (int i = 0; i < N_STAT_DOUBLES; i++) {
        double v;
        memcpy(&v, (const char *)&r->stats + STAT_DOUBLES[i].offset, sizeof v);
        fprintf(fp, "%s %.17g\n", STAT_DOUBLES[i].name, v);
    }
    /* one line each, as read_part reads them */
    fputs("message ", fp);
    put_line(fp, r->stats.message);
    fputs("error ", fp);
    put_line(fp, r->error);
    return ds_afile_commit(&f, err);
}

/* ---- strict reading of "key value" lines ------------------------------------ */

/* A cursor over a part's lines; the first failure is kept in why. */
typedef struct lines {
    char *p;
    int line;
    int bad;
    char why[160];
} lines;

static void bad_line(lines *c, const char *what) {
    if (!c->bad) snprintf(c->why, sizeof c->why, "line %d: %s", c->line, what);
    c->bad = 1;
}

/* The value of the next line, which must be "key value" (or just "key"
 * when the value is empty); NULL (and bad) otherwise. */
static const char *next_value(lines *c, const char *key) {
    if (c->bad) return NULL;
    c->line++;
    char *nl = c->p ? strchr(c->p, '\n') : NULL;
    if (!nl) {
        bad_line(c, "the file ends early");
        return NULL;
    }
    *nl = '\0';
    char *line = c->p;
    c->p = nl + 1;
    size_t k = strlen(key);
    if (strncmp(line, key, k) != 0 || (line[k] != ' ' && line[k] != '\0')) {
        char what[96];
        snprintf(what, sizeof what, "expected '%s'", key);
        bad_line(c, what);
        return NULL;
    }
    for (const char *q = line; *q; q++)
        if ((unsigned char)*q < 0x20 && *q != '\t') {
            bad_line(c, "control character");
            return NULL;
        }
    return line[k] ? line + k + 1 : line + k;
}

static long long int_value(lines *c, const char *key, long long lo, long long hi) {
    const char *v = next_value(c, key);
    if (!v) return lo;
    char *end;
    errno = 0;
    long long x = strtoll(v, &end, 10);
    if (end == v || *end || errno || x < lo || x > hi) {
        char what[128];
        snprintf(what, sizeof what, "%s: '%.40s' is not a whole number from %lld to %lld", key, v,
                 lo, hi);
        bad_line(c, what);
        return lo;
    }
    return x;
}

/* NaN is a legal value (a failed run's averages); text that is not a
 * number is not. */
static double double_value(lines *c, const char *key) {
    const char *v = next_value(c, key);
    if (!v) return (double)NAN;
    char *end;
    double x = strtod(v, &end);
    if (end == v || *end) {
        char what[128];
        snprintf(what, sizeof what, "%s: '%.40s' is not a number", key, v);
        bad_line(c, what);
    }
    return x;
}

static void text_value(lines *c, const char *key, char *out, size_t size) {
    const char *v = next_value(c, key);
    if (!v) return;
    if (strlen(v) >= size) {
        bad_line(c, "text too long");
        return;
    }
    memcpy(out, v, strlen(v) + 1);
}

static void end_of_part(lines *c) {
    if (!c->bad && c->p && *c->p) bad_line(c, "unexpected text after the last line");
}

/* Part outcomes: the part is there and sound, absent (or of another
 * configuration: silently redone), or in doubt (why says why). */
enum { PART_ABSENT = 0, PART_OK = 1, PART_DOUBT = -1 };

static int open_part(const char *path, const char *header, const char *hash, char **text,
                     lines *c) {
    size_t len = 0;
    memset(c, 0, sizeof *c);
    struct stat st;
    if (lstat(path, &st) != 0) return PART_ABSENT;
    ds_error e;
    if (read_file(path, text, &len, &e) != DS_OK) {
        snprintf(c->why, sizeof c->why, "%.150s", e.message);
        return PART_DOUBT;
    }
    c->p = *text;
    next_value(c, header);
    const char *h = next_value(c, "config");
    if (c->bad) return PART_DOUBT;
    return strcmp(h, hash) == 0 ? PART_OK : PART_ABSENT;
}

/* Reads a part strictly: every line in the order write_part writes it,
 * every number whole and in range. */
static int read_part(const char *path, const char *hash, ds_batch_result *r, char *why,
                     size_t why_size) {
    char *text = NULL;
    lines c;
    memset(r, 0, sizeof *r);
    int state = open_part(path, "drillscope-part 3", hash, &text, &c);
    if (state == PART_OK) {
        r->rc = (int)int_value(&c, "rc", DS_ERR_INTERNAL, DS_STOP_INTERRUPTED);
        r->stats.status = (int)int_value(&c, "status", DS_OK, DS_STOP_INTERRUPTED);
        r->stats.steps = int_value(&c, "steps", 0, (long long)4e18);
        r->stats.events = int_value(&c, "events", 0, (long long)4e18);
        r->stats.impulsive_entries = int_value(&c, "impulsive", 0, (long long)4e18);
        r->stats.history_bytes = int_value(&c, "history", 0, (long long)4e18);
        r->stats.ci_batches = (int)int_value(&c, "ci_batches", 0, 256);
        r->stats.unsettled = (unsigned)int_value(&c, "unsettled", 0, (1ll << DS_AVG_COUNT) - 1);
        r->stats.settled = r->stats.unsettled == 0;
        for (int i = 0; i < N_STAT_DOUBLES; i++) {
            double v = double_value(&c, STAT_DOUBLES[i].name);
            memcpy((char *)&r->stats + STAT_DOUBLES[i].offset, &v, sizeof v);
        }
        text_value(&c, "message", r->stats.message, sizeof r->stats.message);
        text_value(&c, "error", r->error, sizeof r->error);
        end_of_part(&c);
        /* an interrupted run leaves no part: one that says so was edited */
        if (!c.bad && (r->rc == DS_STOP_INTERRUPTED || r->stats.status == DS_STOP_INTERRUPTED))
            bad_line(&c, "an interrupted run's part");
        if (c.bad) state = PART_DOUBT;
    }
    if (state == PART_DOUBT) snprintf(why, why_size, "%s", c.why);
    if (state != PART_OK) memset(r, 0, sizeof *r);
    free(text);
    return state;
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
    char name[128], path[4096];
    part_name(k->d, t, name, sizeof name);
    path_join(path, sizeof path, k->parts_dir, name);
    /* an interrupted run's averages are incomplete: no part for it */
    if (r->rc != DS_STOP_INTERRUPTED && !k->write_failed &&
        write_part(path, k->d->config_hash, r, &k->err) != DS_OK)
        k->write_failed = 1;
    if (k->opt->progress) k->opt->progress(k->stage, done, total, k->opt->progress_user);
}

/* 4 runs of 1e6 samples: about 0.5 GB at most */
#define MAX_RECORDED_SAMPLES 1e6

/* The overrides as shell words for the commands the gallery prints:
 * " --set 'k=v'" each, a quote inside written '\''. */
static void shell_sets(const char *const *sets, int n, char *buf, size_t size) {
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < n; i++) {
        const char *head = " --set '";
        for (const char *c = head; *c && k + 1 < size; c++) buf[k++] = *c;
        for (const char *c = sets[i]; *c && k + 5 < size; c++) {
            if (*c == '\'') {
                memcpy(buf + k, "'\\''", 4);
                k += 4;
            } else {
                buf[k++] = *c;
            }
        }
        if (k + 1 < size) buf[k++] = '\'';
        buf[k] = '\0';
    }
}

/* Resolves and checks everything the report will do, before anything is
 * written: the four scenarios (ds_config_resolve: every key, the cross-key
 * and step checks), the animations and the memory the figures need.
 * display names the configuration on the report's pages, source in the
 * messages (the file that holds the text). */
static int load_common(const ds_report_options *opt, const char *display, const char *source,
                       const char *text, size_t len, ds_report_data *d, ds_error *err) {
    memset(d, 0, sizeof *d);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) ds_record_init(&d->rec[s]);
    snprintf(d->config_name, sizeof d->config_name, "%s", display);
    shell_sets(opt->sets, opt->n_sets, d->set_args, sizeof d->set_args);
    d->animations = opt->animations;
    config_hash(text, len, opt->sets, opt->n_sets, d->config_hash);
    int rc = resolve_scenarios(source, text, len, opt->sets, opt->n_sets, d, err);
    if (rc != DS_OK) return rc;
    const ds_report_settings *rs = &d->scen[DS_BM_50].report;
    d->points = rs->sweep_points;
    d->sweep_rop = calloc((size_t)d->points, sizeof *d->sweep_rop);
    d->transient_points = rs->transient_check_points;
    d->transient_rop =
        calloc((size_t)(d->transient_points ? d->transient_points : 1), sizeof *d->transient_rop);
    int ok = d->sweep_rop != NULL && d->transient_rop != NULL;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        d->sweep[s] = calloc((size_t)d->points, sizeof *d->sweep[s]);
        ok = ok && d->sweep[s];
        if (ds_report_has_transient_check(s) && d->transient_points > 0) {
            d->transient[s] = calloc((size_t)d->transient_points, sizeof *d->transient[s]);
            ok = ok && d->transient[s];
        }
    }
    if (!ok) return ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    for (int p = 0; p < d->points; p++)
        d->sweep_rop[p] =
            rs->sweep_from + (rs->sweep_to - rs->sweep_from) * p / (double)(d->points - 1);
    for (int p = 0; p < d->transient_points; p++)
        d->transient_rop[p] = d->transient_points == 1
                                  ? rs->sweep_from
                                  : rs->sweep_from + (rs->sweep_to - rs->sweep_from) * p /
                                                         (double)(d->transient_points - 1);
    for (int s = 0; opt->animations && s < DS_REPORT_SCENARIOS; s++) {
        const ds_scenario *sc = &d->scen[s];
        const ds_animation_settings *a = &sc->animation;
        double to = a->to < 0 ? sc->run.duration : a->to;
        double frames = (to - a->from) * a->fps / a->speed + 1.0;
        if (frames > DS_ANIMATE_MAX_FRAMES)
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: scenario %s: %.3g animation frames requested; the limit is "
                                "%d (raise animation.speed, lower animation.fps or narrow "
                                "animation.from/to)",
                                source, sc->name, frames, DS_ANIMATE_MAX_FRAMES);
        if (a->from > sc->run.duration || to > sc->run.duration)
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: scenario %s: the animation (%g to %g s) must lie inside the "
                                "run (0 to %g s)",
                                source, sc->name, a->from, to, sc->run.duration);
        ds_animate_options ao;
        ds_animate_options_from(a, &ao);
        ds_error e;
        if ((rc = ds_animate_check(sc, &ao, &e)) != DS_OK)
            return ds_error_set(err, rc, "%s: scenario %s: %s", source, sc->name, e.message);
    }
    /* the figures keep every sample of the four runs in memory */
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        double n = d->scen[s].run.duration * d->scen[s].run.sample_rate;
        if (n > MAX_RECORDED_SAMPLES)
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: scenario %s: run.duration x run.sample_rate = %.3g samples; "
                                "the report keeps every sample for its figures and allows at "
                                "most %.0g (about %.0f MB): lower run.sample_rate",
                                source, d->scen[s].name, n, MAX_RECORDED_SAMPLES,
                                MAX_RECORDED_SAMPLES * (double)sizeof(ds_sample) / 1e6);
    }
    return DS_OK;
}

static void free_data(ds_report_data *d) {
    for (int m = 0; m < d->n_maps; m++) ds_map_free(d->maps[m]);
    d->n_maps = 0;
    free(d->sweep_rop);
    free(d->transient_rop);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        free(d->sweep[s]);
        free(d->transient[s]);
        d->transient[s] = NULL;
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
        char name[128], path[4096], why[256];
        part_name(d, &tasks[i], name, sizeof name);
        path_join(path, sizeof path, parts, name);
        int state = read_part(path, d->config_hash, task_result(d, &tasks[i]), why, sizeof why);
        if (state == PART_OK) continue;
        if (state == PART_DOUBT) warn(opt, "%s: %s; computing it again", path, why);
        task_job(d, &tasks[i], &jobs[n_jobs]);
        task_of_job[n_jobs++] = i;
    }
    if (rc == DS_OK && n_jobs > 0) {
        job_sink sink = {.d = d,
                         .tasks = tasks,
                         .task_of_job = task_of_job,
                         .results = results,
                         .parts_dir = parts,
                         .opt = opt,
                         .stage = stage};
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

static void frames_dir(const char *dir, int s, char *out, size_t size) {
    ds_path_printf(out, size, NULL, "%s/frames/%s", dir, ds_report_scenario_names[s]);
}

/* A frame chunk's files in a report directory, and its frames first..last
 * (1-based, last clipped to the sequence). */
typedef struct chunk_files {
    char part[4096];   /* what was done */
    char frames[4096]; /* the scenario's frames directory */
    char csv[4096];    /* the chunk's rows of frames.csv */
    int first, last;
} chunk_files;

static void chunk_files_of(const char *dir, const ds_report_data *d, const task *t,
                           chunk_files *c) {
    char name[64];
    part_name(d, t, name, sizeof name);
    ds_path_printf(c->part, sizeof c->part, NULL, "%s/parts/%s", dir, name);
    frames_dir(dir, t->scen, c->frames, sizeof c->frames);
    ds_path_printf(c->csv, sizeof c->csv, NULL, "%s/parts/frames_%s_%03d.csv", dir,
                   ds_report_scenario_names[t->scen], t->point);
    const int chunk = d->scen[DS_BM_50].report.frame_chunk;
    const int total = frame_total(&d->scen[t->scen]);
    c->first = t->point * chunk + 1;
    c->last = c->first + chunk - 1 < total ? c->first + chunk - 1 : total;
}

static long long file_size(const char *path) {
    struct stat st;
    return lstat(path, &st) == 0 && S_ISREG(st.st_mode) ? (long long)st.st_size : -1;
}

/* The chunk's part names every frame it wrote with its size, and the size
 * of its CSV rows, so a rerun (or merge) can tell a deleted, truncated or
 * replaced output from a finished one. */
static int write_frames_part(const chunk_files *c, const char *config_hash,
                             const ds_animate_result *r, ds_error *err) {
    ds_afile f;
    int rc = ds_afile_open(&f, c->part, err);
    if (rc != DS_OK) return rc;
    fprintf(f.fp, "drillscope-frames 2\nconfig %s\nfirst %d\nframes %d\nstatus %d\nmessage ",
            config_hash, c->first, r->frames, r->status);
    put_line(f.fp, r->message);
    fprintf(f.fp, "csv %lld\n", file_size(c->csv));
    for (int k = c->first; k < c->first + r->frames; k++) {
        char frame[4096];
        long long size = -1;
        ds_path_printf(frame, sizeof frame, NULL, "%s/frame_%05d.png", c->frames, k);
        if (!ds_png_check_file(frame, &size, NULL)) {
            ds_afile_abort(&f);
            return ds_error_set(err, DS_ERR_IO, "%s: incomplete right after it was written", frame);
        }
        fprintf(f.fp, "frame %d %lld\n", k, size);
    }
    fputs("end\n", f.fp);
    return ds_afile_commit(&f, err);
}

/* Reads a chunk's part in dir strictly and checks the outputs it names:
 * every frame a complete PNG of the recorded size, the CSV rows of the
 * recorded size.  PART_OK with *frames, PART_ABSENT, or PART_DOUBT (why). */
static int read_frames_part(const chunk_files *cf, const ds_report_data *d, const task *t,
                            int *frames, char *why, size_t why_size) {
    const int first = cf->first, expected = cf->last - cf->first + 1;
    char *text = NULL, message[512];
    lines c;
    *frames = 0;
    int state = open_part(cf->part, "drillscope-frames 2", d->config_hash, &text, &c);
    if (state == PART_OK) {
        int_value(&c, "first", first, first);
        const int n = (int)int_value(&c, "frames", 0, expected);
        const int status = (int)int_value(&c, "status", DS_OK, DS_STOP_NONFINITE);
        if (!c.bad && status == DS_OK && n != expected) {
            char what[96];
            snprintf(what, sizeof what, "frames: %d, the chunk has %d", n, expected);
            bad_line(&c, what);
        }
        text_value(&c, "message", message, sizeof message);
        const long long csv_size = int_value(&c, "csv", 0, (long long)1 << 40);
        if (!c.bad && file_size(cf->csv) != csv_size) bad_line(&c, "the chunk's CSV rows changed");
        for (int k = 0; k < n && !c.bad; k++) {
            const char *v = next_value(&c, "frame");
            char *end = NULL;
            long long idx = v ? strtoll(v, &end, 10) : -1, size = -1;
            if (v && end != v && *end == ' ') size = strtoll(end + 1, &end, 10);
            if (!v || *end || idx != first + k || size <= 0) {
                bad_line(&c, "expected 'frame K SIZE' for the next frame");
                break;
            }
            char frame[4096];
            long long got = -1;
            ds_path_printf(frame, sizeof frame, NULL, "%s/frame_%05d.png", cf->frames, first + k);
            if (!ds_png_check_file(frame, &got, NULL) || got != size) {
                char what[128];
                snprintf(what, sizeof what, "frames/%s/frame_%05d.png is missing or incomplete",
                         ds_report_scenario_names[t->scen], first + k);
                bad_line(&c, what);
            }
        }
        next_value(&c, "end");
        end_of_part(&c);
        if (c.bad)
            state = PART_DOUBT;
        else
            *frames = n;
    }
    if (state == PART_DOUBT) snprintf(why, why_size, "%s", c.why);
    free(text);
    return state;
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

/* This shard's frame chunks that are not done yet (or whose outputs are
 * no longer what their part says), as animation jobs, rendered in worker
 * processes that start before the simulations and overlap them, or in this
 * process after them. */
typedef struct frame_stage {
    ds_animate_job *jobs;
    chunk_files *files; /* each job's */
    int n, total;       /* jobs, frames */
    const char *config_hash;
    ds_animate_jobs *workers; /* NULL: render in this process */
    double seconds;           /* wall time from the first frame job's start to the last's end */
} frame_stage;

/* In the worker, after a chunk: its part, so a rerun skips it. */
static int frame_chunk_done(int job, const ds_animate_result *r, void *user, ds_error *err) {
    const frame_stage *f = user;
    return write_frames_part(&f->files[job], f->config_hash, r, err);
}

static int frame_processes(const ds_report_options *opt, const ds_report_data *d) {
    if (opt->frame_processes == 0) return 0;
    int n = opt->frame_processes > 0 ? opt->frame_processes : threads_for(opt, d);
    return n > 0 ? n : ds_batch_default_threads();
}

static int frames_start(const ds_report_data *d, const ds_report_options *opt, const task *tasks,
                        int n_tasks, frame_stage *f, ds_error *err) {
    memset(f, 0, sizeof *f);
    f->config_hash = d->config_hash;
    const int count = opt->shard_count > 0 ? opt->shard_count : 1;
    int n = 0;
    for (int i = 0; i < n_tasks; i++)
        n += tasks[i].kind == TASK_FRAMES && i % count == opt->shard_index;
    if (n == 0) return DS_OK;
    f->jobs = calloc((size_t)n, sizeof *f->jobs);
    f->files = calloc((size_t)n, sizeof *f->files);
    if (!f->jobs || !f->files) return ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    for (int i = 0; i < n_tasks; i++) {
        const task *t = &tasks[i];
        if (t->kind != TASK_FRAMES || i % count != opt->shard_index) continue;
        chunk_files *c = &f->files[f->n];
        chunk_files_of(opt->out_dir, d, t, c);
        int done;
        char why[256];
        const int state = read_frames_part(c, d, t, &done, why, sizeof why);
        if (state == PART_OK) continue;
        if (state == PART_DOUBT)
            warn(opt, "%s: %s; rendering frames %d to %d again", c->part, why, c->first, c->last);
        const ds_scenario *sc = &d->scen[t->scen];
        ds_animate_job *j = &f->jobs[f->n];
        j->scenario = sc;
        ds_animate_options_from(&sc->animation, &j->options);
        j->options.out_dir = c->frames;
        j->options.first = c->first;
        j->options.last = c->last;
        j->options.csv_path = c->csv;
        f->total += c->last - c->first + 1;
        f->n++;
    }
    const int procs = frame_processes(opt, d);
    if (f->n == 0 || procs == 0) return DS_OK;
    const double t0 = ds_clock_seconds();
    const int rc =
        ds_animate_jobs_start(f->jobs, f->n, procs, frame_chunk_done, f, &f->workers, err);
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
        /* the frames' time ends with the last job, not when this process,
         * busy with the maps or the figures, came to wait for it */
        ds_animate_result *res = calloc((size_t)f->n, sizeof *res);
        rc = ds_animate_jobs_wait(f->workers, opt->cancel, on_frames, &prog, res, err);
        double ended = 0.0;
        for (int i = 0; res && i < f->n; i++) ended = fmax(ended, res[i].ended);
        if (ended <= -f->seconds) ended = ds_clock_seconds(); /* no job told its end */
        f->seconds += ended;
        free(res);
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
    free(f->files);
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
    int n =
        snprintf(text, sizeof text,
                 "simulate %.6f\nsweep %.6f\nmaps %.6f\nrender %.6f\nencode %.6f\n"
                 "frames %.6f\nwall %.6f\ncpu %.6f\n",
                 t->simulate, t->sweep, t->maps, t->render, t->encode, t->frames, t->total, t->cpu);
    return write_text(path, text, (size_t)n, err);
}

/* Every path the report builds is the output directory plus a short name:
 * checking the directory once keeps them all within their 4096-byte
 * buffers. */
enum { MAX_DIR = 3000 };
static int check_dir(const char *dir, ds_error *err) {
    if (ds_path_blank(dir))
        return ds_error_set(err, DS_ERR_USAGE, "output directory '%s' is empty", dir ? dir : "");
    if (strlen(dir) > MAX_DIR)
        return ds_error_set(err, DS_ERR_RANGE, "output directory path longer than %d bytes",
                            MAX_DIR);
    return DS_OK;
}

/* Mesa's shader cache in DIR/parts/shader-cache, a directory of the
 * report's own (a link planted there fails the run): a later run into DIR
 * compiles none of the 3-D view's shaders. */
static int shader_cache_here(const char *dir, ds_error *err) {
    int rc = ds_mkdir_below(dir, "parts/shader-cache", err);
    char path[4096];
    path_join(path, sizeof path, dir, "parts/shader-cache");
    if (rc == DS_OK) ds_gl_disk_cache_at(path);
    return rc;
}

/* DIR/parts/{config.ini, sets.txt, config_name.txt, animations.txt}: what
 * merge needs to plan the same tasks.  The configuration travels with the
 * parts. */
static int write_meta(const char *dir, const char *text, size_t len, const char *const *sets,
                      int n_sets, const char *name, int animations, ds_error *err) {
    char path[4096];
    /* the report's own subdirectories first: a link planted in their place
     * fails the run now, before anything is written through it */
    int rc = ds_mkdir_below(dir, "parts", err);
    if (rc == DS_OK) rc = ds_mkdir_below(dir, "thumbs", err);
    for (int s = 0; rc == DS_OK && animations && s < DS_REPORT_SCENARIOS; s++) {
        char sub[128];
        snprintf(sub, sizeof sub, "frames/%s", ds_report_scenario_names[s]);
        rc = ds_mkdir_below(dir, sub, err);
    }
    path_join(path, sizeof path, dir, "parts/config.ini");
    if (rc == DS_OK) rc = write_text(path, text, len, err);
    size_t n = 1;
    for (int k = 0; k < n_sets; k++) n += strlen(sets[k]) + 1;
    char *all = malloc(n);
    if (!all && rc == DS_OK) rc = ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    size_t at = 0;
    for (int k = 0; all && k < n_sets; k++)
        at += (size_t)snprintf(all + at, n - at, "%s\n", sets[k]);
    path_join(path, sizeof path, dir, "parts/sets.txt");
    if (rc == DS_OK) rc = write_text(path, all, at, err);
    free(all);
    /* the name the user gave, for the report's pages */
    path_join(path, sizeof path, dir, "parts/config_name.txt");
    if (rc == DS_OK) rc = write_text(path, name, strlen(name), err);
    /* whether the shards render frames: merge must expect them */
    path_join(path, sizeof path, dir, "parts/animations.txt");
    if (rc == DS_OK) rc = write_text(path, animations ? "1\n" : "0\n", 2, err);
    return rc;
}

/* ---- merge ------------------------------------------------------------------- */

/* What a directory's parts/ says about the report its parts belong to. */
typedef struct parts_meta {
    char *text; /* config.ini */
    size_t len;
    char **sets; /* sets.txt, one override a line */
    int n_sets;
    char name[256]; /* config_name.txt */
    int animations; /* animations.txt */
    char hash[17];
    char source[4096]; /* DIR/parts/config.ini, for messages */
} parts_meta;

static void free_meta(parts_meta *m) {
    free(m->text);
    for (int i = 0; i < m->n_sets; i++) free(m->sets[i]);
    free(m->sets);
    memset(m, 0, sizeof *m);
}

static int no_parts(const char *dir, const char *file, const char *why, ds_error *err) {
    return ds_error_set(err, DS_ERR_CONFIG,
                        "%s: no report parts here (%s/parts/%s %s); give the directories that "
                        "'drillscope report ... -o DIR' wrote",
                        dir, dir, file, why);
}

static int load_meta(const char *dir, parts_meta *m, ds_error *err) {
    memset(m, 0, sizeof *m);
    char path[4096];
    ds_error e;
    ds_path_printf(m->source, sizeof m->source, NULL, "%s/parts/config.ini", dir);
    if (ds_file_read(m->source, (size_t)DS_INI_MAX_BYTES + 1, &m->text, &m->len, &e) != DS_OK)
        return no_parts(dir, "config.ini", "cannot be read", err);
    char *st = NULL;
    size_t sl = 0;
    path_join(path, sizeof path, dir, "parts/sets.txt");
    if (read_file(path, &st, &sl, &e) != DS_OK) return no_parts(dir, "sets.txt", "is missing", err);
    int n_lines = 0;
    for (size_t i = 0; i < sl; i++) n_lines += st[i] == '\n';
    m->sets = calloc((size_t)n_lines + 1, sizeof *m->sets);
    char *save = NULL;
    for (char *tok = strtok_r(st, "\n", &save); tok && m->sets; tok = strtok_r(NULL, "\n", &save)) {
        size_t n = strlen(tok) + 1;
        char *copy = malloc(n);
        if (!copy) break;
        memcpy(copy, tok, n);
        m->sets[m->n_sets++] = copy;
    }
    free(st);
    if (!m->sets) return ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    path_join(path, sizeof path, dir, "parts/config_name.txt");
    if (read_file(path, &st, &sl, &e) != DS_OK)
        return no_parts(dir, "config_name.txt", "is missing", err);
    snprintf(m->name, sizeof m->name, "%.*s", (int)strcspn(st, "\n"), st);
    free(st);
    path_join(path, sizeof path, dir, "parts/animations.txt");
    if (read_file(path, &st, &sl, &e) != DS_OK)
        return no_parts(dir, "animations.txt", "is missing", err);
    int flag = strcmp(st, "1\n") == 0 ? 1 : strcmp(st, "0\n") == 0 ? 0 : -1;
    free(st);
    if (flag < 0) return no_parts(dir, "animations.txt", "holds neither 0 nor 1", err);
    m->animations = flag;
    config_hash(m->text, m->len, (const char *const *)m->sets, m->n_sets, m->hash);
    return DS_OK;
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

/* Frames of shards into out_dir, one frames.csv per scenario from the
 * chunks' rows, in frame order; then the frames an earlier, longer sequence
 * left in out_dir go. */
static int assemble_frames(ds_report_data *d, const task *tasks, int n_tasks,
                           const char *const *dirs, const int *home, const int *count,
                           const char *out_dir, ds_error *err) {
    int rc = DS_OK;
    for (int s = 0; rc == DS_OK && s < DS_REPORT_SCENARIOS; s++) {
        if (!frame_chunks(d, s)) continue;
        char out[4096], path[4096], sub[128];
        snprintf(sub, sizeof sub, "frames/%s", ds_report_scenario_names[s]);
        if ((rc = ds_mkdir_below(out_dir, sub, err)) != DS_OK) break;
        frames_dir(out_dir, s, out, sizeof out);
        ds_afile csv;
        path_join(path, sizeof path, out, "frames.csv");
        if ((rc = ds_afile_open(&csv, path, err)) != DS_OK) break;
        int header_done = 0, last_frame = 0;
        d->frames[s] = 0;
        d->frame_fps[s] = d->scen[s].animation.fps;
        for (int i = 0; rc == DS_OK && i < n_tasks; i++) {
            const task *t = &tasks[i];
            if (t->kind != TASK_FRAMES || t->scen != s) continue;
            const char *src = dirs[home[i]];
            chunk_files c;
            chunk_files_of(src, d, t, &c);
            const int first = c.first;
            if (strcmp(src, out_dir) != 0) {
                for (int k = first; rc == DS_OK && k < first + count[i]; k++) {
                    char a[4096], b[4096];
                    ds_path_printf(a, sizeof a, NULL, "%s/frame_%05d.png", c.frames, k);
                    ds_path_printf(b, sizeof b, NULL, "%s/frame_%05d.png", out, k);
                    rc = copy_file(a, b, err);
                }
            }
            d->frames[s] += count[i];
            if (count[i] > 0) last_frame = first + count[i] - 1;
            char *rows = NULL;
            size_t len = 0;
            /* read_frames_part checked the rows' size: failing now is an error */
            if (rc == DS_OK) rc = read_file(c.csv, &rows, &len, err);
            if (rc == DS_OK) {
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
        if (rc == DS_OK) ds_animate_remove_frames_after(out, last_frame);
    }
    return rc;
}

/* Adds the seconds the shards recorded in dir (timings_K_of_N.txt); returns
 * their wall time.  A file that is not eight finite, non-negative timings
 * is ignored, with a warning. */
static double add_shard_timings(const char *dir, const ds_report_options *opt,
                                ds_report_timings *t) {
    static const char *const KEYS[8] = {"simulate", "sweep",  "maps", "render",
                                        "encode",   "frames", "wall", "cpu"};
    double wall = 0.0;
    char parts[4096];
    ds_path_printf(parts, sizeof parts, NULL, "%s/parts", dir);
    DIR *dp = opendir(parts);
    if (!dp) return 0.0;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL) {
        if (strncmp(e->d_name, "timings_", 8) != 0 || strstr(e->d_name, ".tmp-")) continue;
        char path[8192], *text = NULL;
        size_t len = 0;
        ds_error er;
        ds_path_printf(path, sizeof path, NULL, "%s/%s", parts, e->d_name);
        if (read_file(path, &text, &len, &er) != DS_OK) {
            warn(opt, "%s; its timings are left out", er.message);
            continue;
        }
        lines c = {.p = text};
        double v[8];
        for (int k = 0; k < 8; k++) {
            v[k] = double_value(&c, KEYS[k]);
            if (!c.bad && !(isfinite(v[k]) && v[k] >= 0.0))
                bad_line(&c, "a timing must be a finite number of seconds");
        }
        end_of_part(&c);
        free(text);
        if (c.bad) {
            warn(opt, "%s: %s; its timings are left out", path, c.why);
            continue;
        }
        t->simulate += v[0];
        t->sweep += v[1];
        t->maps += v[2];
        t->render += v[3];
        t->encode += v[4];
        t->frames += v[5];
        wall += v[6];
        t->cpu += v[7];
    }
    closedir(dp);
    return wall;
}

/* The ROP at the target WOB of every sweep, and of every start-up check. */
static int read_offs(ds_report_data *d, ds_error *err) {
    const int most = d->points > d->transient_points ? d->points : d->transient_points;
    double *wob = malloc(sizeof(double) * (size_t)most);
    if (!wob) return ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const double target = d->scen[s].report.target_wob;
        for (int k = 0; k < 2; k++) {
            const ds_batch_result *r = k == 0 ? d->sweep[s] : d->transient[s];
            const int n = k == 0 ? d->points : d->transient_points;
            if (!r) continue;
            for (int p = 0; p < n; p++)
                wob[p] = r[p].stats.status == DS_OK ? r[p].stats.wob_mean : (double)NAN;
            if (k == 0)
                d->rop_at_target[s] =
                    ds_batch_rop_at_wob(d->sweep_rop, wob, n, target, &d->rop_spans_failed[s]);
            else
                d->rop_at_target_transient[s] = ds_batch_rop_at_wob(
                    d->transient_rop, wob, n, target, &d->rop_transient_spans_failed[s]);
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
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const ds_sim_stats *st = &d->run[s].stats;
        if (st->status != DS_OK)
            warn(opt, "scenario %s failed: %s", ds_report_scenario_names[s], st->message);
        for (int p = 0; p < d->points; p++) {
            const ds_sim_stats *sp = &d->sweep[s][p].stats;
            if (sp->status != DS_OK)
                warn(opt, "sweep %s, V_0 = %.4g ft/hr failed: %s", ds_report_scenario_names[s],
                     d->sweep_rop[p] * DS_FT_HR_PER_M_S, sp->message);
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

/* Reads every shard's parts/ metadata and checks that they hold one
 * configuration; *animations: whether every shard rendered its frames
 * (and opt asks for them); *name_at: the shard whose configuration name the
 * pages show (the first in byte order, whatever the order given). */
static int load_shards(const char *const *dirs, int n_dirs, const ds_report_options *opt,
                       parts_meta *meta, int *animations, int *name_at, ds_error *err) {
    int rc = DS_OK;
    for (int k = 0; rc == DS_OK && k < n_dirs; k++) rc = load_meta(dirs[k], &meta[k], err);
    for (int k = 1; rc == DS_OK && k < n_dirs; k++)
        if (strcmp(meta[k].hash, meta[0].hash) != 0)
            rc = ds_error_set(err, DS_ERR_CONFIG,
                              "merge: %s and %s hold parts of different configurations (their "
                              "parts/config.ini or parts/sets.txt differ); merge the shards of "
                              "one report",
                              dirs[0], dirs[k]);
    *animations = opt->animations;
    *name_at = 0;
    for (int k = 0; rc == DS_OK && k < n_dirs; k++) {
        if (!meta[k].animations && opt->animations)
            warn(opt,
                 "merge: %s was run with --no-animations: the merged report has no frame "
                 "sequences",
                 dirs[k]);
        *animations = *animations && meta[k].animations;
        if (strcmp(meta[k].name, meta[*name_at].name) < 0) *name_at = k;
    }
    return rc;
}

/* Which parts gather_parts reads: the results (runs, sweeps, checks, maps),
 * the frame chunks, or both. */
enum { PARTS_RESULTS = 1, PARTS_FRAMES = 2, PARTS_ALL = PARTS_RESULTS | PARTS_FRAMES };

/* Finds every task's part (of the kinds `which` names) among the shards (the
 * first that holds a sound one), reads it into d, and for frame chunks
 * records which shard holds the frames (frame_home) and how many
 * (frame_count).  A part in doubt is warned about and not used; a task that
 * no shard holds fails the merge. */
static int gather_parts(ds_report_data *d, const task *tasks, int n_tasks, const char *const *dirs,
                        int n_dirs, const ds_report_options *opt, int which, int *frame_home,
                        int *frame_count, ds_error *err) {
    int missing = 0, wanted = 0;
    char first_missing[128] = "";
    for (int i = 0; i < n_tasks; i++) {
        if (!(which & (tasks[i].kind == TASK_FRAMES ? PARTS_FRAMES : PARTS_RESULTS))) continue;
        wanted++;
        char name[128];
        part_name(d, &tasks[i], name, sizeof name);
        int found = 0;
        for (int k = 0; k < n_dirs && !found; k++) {
            char path[4096], why[256];
            ds_path_printf(path, sizeof path, NULL, "%s/parts/%s", dirs[k], name);
            int state;
            if (tasks[i].kind == TASK_FRAMES) {
                int frames = 0;
                chunk_files c;
                chunk_files_of(dirs[k], d, &tasks[i], &c);
                state = read_frames_part(&c, d, &tasks[i], &frames, why, sizeof why);
                if (state == PART_OK) {
                    frame_home[i] = k;
                    frame_count[i] = frames;
                }
            } else {
                state = read_part(path, d->config_hash, task_result(d, &tasks[i]), why, sizeof why);
            }
            if (state == PART_DOUBT) warn(opt, "%s: %s; not used", path, why);
            found = state == PART_OK;
        }
        if (!found && missing++ == 0) snprintf(first_missing, sizeof first_missing, "%s", name);
    }
    if (missing)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "merge: %d of %d results are missing (first: %s); run the missing "
                            "shards, with the same configuration, first",
                            missing, wanted, first_missing);
    return DS_OK;
}

int ds_report_figures_beside_frames(const ds_report_timings *t) {
    return t->render + 1e-3 < t->frames + t->figures;
}

/* A merge in two halves: merge_begin gathers the results and writes what
 * they make (the recorded series, the figures), merge_end gathers the
 * frames and writes the rest (the frame sequences, posters, summary.json,
 * index.html).  ds_report_merge runs one after the other; an unsharded
 * report runs merge_begin while its workers still render the frames. */
typedef struct merging {
    const char *const *dirs;
    int n_dirs;
    const char *out_dir;
    const ds_report_options *opt;
    parts_meta *meta;
    ds_report_data d;
    task *tasks;
    int n_tasks;
    int *frame_home, *frame_count;
    double t_start, cpu_start; /* what this process spent merging is counted from here */
    double figures_beside;     /* of d.timings.figures, drawn while the frames rendered */
} merging;

static void merging_clock(merging *m) {
    m->t_start = ds_clock_seconds();
    m->cpu_start = ds_clock_cpu_seconds_with_children();
}

/* Loads and checks every shard's metadata and the results' parts (the frame
 * chunks' too unless frames_pending: this process's workers are still
 * rendering them into out_dir); then, from the results: the maps' read-offs
 * and roots, the scenarios' roots, the sweeps' read-offs, the recorded
 * series and the figures. */
static int merge_begin(merging *m, const char *const *dirs, int n_dirs, const char *out_dir,
                       const ds_report_options *opt, int frames_pending, ds_error *err) {
    memset(m, 0, sizeof *m);
    merging_clock(m);
    m->dirs = dirs;
    m->n_dirs = n_dirs;
    m->out_dir = out_dir;
    m->opt = opt;
    if (n_dirs < 1) return ds_error_set(err, DS_ERR_USAGE, "merge: no directories given");
    for (int k = 0; k < n_dirs; k++)
        if (check_dir(dirs[k], err) != DS_OK) return err->code;
    if (check_dir(out_dir, err) != DS_OK) return err->code;
    m->meta = calloc((size_t)n_dirs, sizeof *m->meta);
    if (!m->meta) return ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    int animations = 0, name_at = 0;
    int rc = load_shards(dirs, n_dirs, opt, m->meta, &animations, &name_at, err);
    ds_report_options o = *opt;
    o.animations = animations;
    ds_report_data *d = &m->d;
    if (rc == DS_OK) {
        o.sets = (const char *const *)m->meta[0].sets;
        o.n_sets = m->meta[0].n_sets;
        rc = load_common(&o, m->meta[name_at].name, m->meta[0].source, m->meta[0].text,
                         m->meta[0].len, d, err);
    }
    m->n_tasks = rc == DS_OK ? plan_tasks(d, &m->tasks) : 0;
    if (rc == DS_OK && m->n_tasks < 0) {
        m->n_tasks = 0;
        rc = ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    }
    m->frame_home = calloc((size_t)(m->n_tasks > 0 ? m->n_tasks : 1), sizeof *m->frame_home);
    m->frame_count = calloc((size_t)(m->n_tasks > 0 ? m->n_tasks : 1), sizeof *m->frame_count);
    if (rc == DS_OK && (!m->frame_home || !m->frame_count))
        rc = ds_error_set(err, DS_ERR_NOMEM, "merge: out of memory");
    if (rc == DS_OK)
        rc = gather_parts(d, m->tasks, m->n_tasks, dirs, n_dirs, opt,
                          frames_pending ? PARTS_RESULTS : PARTS_ALL, m->frame_home, m->frame_count,
                          err);
    /* everything is checked: the first byte (pending frames are the
     * caller's own run, which cleared the leftovers and wrote this meta) */
    if (rc == DS_OK && !frames_pending) {
        ds_remove_temporaries(out_dir, DS_TEMP_TREE);
        rc = write_meta(out_dir, m->meta[0].text, m->meta[0].len, o.sets, o.n_sets,
                        m->meta[name_at].name, animations, err);
    }
    for (int k = 0; rc == DS_OK && k < d->n_maps; k++)
        rc = ds_map_finish(d->maps[k], threads_for(opt, d), NULL, err);
    if (rc == DS_OK) ds_report_stability(d);
    if (rc == DS_OK) {
        rc = read_offs(d, err);
        warn_failures(d, opt);
        double t0 = ds_clock_seconds();
        if (rc == DS_OK) rc = record_all(d, opt->cancel, err);
        d->timings.simulate += ds_clock_seconds() - t0;
        d->transient_bm_50 = transient_time(&d->rec[DS_BM_50], d->scen[DS_BM_50].run.average_from);
    }
    if (rc == DS_OK) rc = ds_report_figures(d, out_dir, err);
    return rc;
}

/* The frame chunks' parts (if merge_begin left them), the frame sequences,
 * the posters, summary.json and index.html; fills *outcome (may be NULL). */
static int merge_end(merging *m, int frames_pending, ds_report_outcome *outcome, ds_error *err) {
    ds_report_data *d = &m->d;
    int rc = DS_OK;
    if (frames_pending)
        rc = gather_parts(d, m->tasks, m->n_tasks, m->dirs, m->n_dirs, m->opt, PARTS_FRAMES,
                          m->frame_home, m->frame_count, err);
    double shard_seconds = 0.0;
    for (int k = 0; rc == DS_OK && k < m->n_dirs; k++)
        shard_seconds += add_shard_timings(m->dirs[k], m->opt, &d->timings);
    if (rc == DS_OK)
        rc = assemble_frames(d, m->tasks, m->n_tasks, m->dirs, m->frame_home, m->frame_count,
                             m->out_dir, err);
    if (rc == DS_OK) rc = ds_report_posters(d, m->out_dir, err);
    d->timings.render += d->timings.figures - m->figures_beside;
    d->timings.total = ds_clock_seconds() - m->t_start + shard_seconds;
    d->timings.cpu += ds_clock_cpu_seconds_with_children() - m->cpu_start;
    if (m->opt->timings) *m->opt->timings = d->timings;
    if (rc == DS_OK) rc = ds_report_summary(d, m->out_dir, err);
    if (rc == DS_OK) rc = ds_report_html(d, m->out_dir, err);
    if (rc == DS_OK && outcome) count_outcome(d, outcome);
    return rc;
}

static void merging_free(merging *m) {
    free(m->frame_home);
    free(m->frame_count);
    free(m->tasks);
    for (int k = 0; m->meta && k < m->n_dirs; k++) free_meta(&m->meta[k]);
    free(m->meta);
    free_data(&m->d);
}

int ds_report_merge(const char *const *dirs, int n_dirs, const char *out_dir,
                    const ds_report_options *opt, ds_report_outcome *outcome, ds_error *err) {
    if (outcome) memset(outcome, 0, sizeof *outcome);
    merging m;
    int rc = merge_begin(&m, dirs, n_dirs, out_dir, opt, 0, err);
    if (rc == DS_OK) rc = merge_end(&m, 0, outcome, err);
    merging_free(&m);
    return rc;
}

int ds_report_run(const ds_report_options *opt, ds_report_outcome *outcome, ds_error *err) {
    const double wall0 = ds_clock_seconds(), cpu0 = ds_clock_cpu_seconds_with_children();
    if (outcome) memset(outcome, 0, sizeof *outcome);
    int rc = check_dir(opt->out_dir, err);
    if (rc != DS_OK) return rc;
    char *text = NULL;
    size_t len = 0;
    /* one byte past the limit: the INI reader words "larger than" itself */
    rc = ds_file_read(opt->config_path, (size_t)DS_INI_MAX_BYTES + 1, &text, &len, err);
    if (rc != DS_OK) return err->code = DS_ERR_CONFIG; /* a missing config is bad input */
    ds_report_data d;
    const char *display = opt->config_name ? opt->config_name : opt->config_path;
    rc = load_common(opt, display, opt->config_path, text, len, &d, err);
    char parts[4096];
    path_join(parts, sizeof parts, opt->out_dir, "parts");
    /* everything is checked: now the first byte; first the leftovers of
     * runs that were killed */
    if (rc == DS_OK) ds_remove_temporaries(opt->out_dir, DS_TEMP_TREE);
    if (rc == DS_OK)
        rc = write_meta(opt->out_dir, text, len, opt->sets, opt->n_sets, display, opt->animations,
                        err);
    if (rc == DS_OK && opt->shader_cache) rc = shader_cache_here(opt->out_dir, err);
    task *tasks = NULL;
    int n_tasks = rc == DS_OK ? plan_tasks(&d, &tasks) : 0;
    if (rc == DS_OK && n_tasks < 0) rc = ds_error_set(err, DS_ERR_NOMEM, "report: out of memory");
    /* the frames first: in worker processes they render while this one
     * simulates (forked before any thread or GL context exists here) */
    frame_stage frames = {0};
    if (rc == DS_OK) rc = frames_start(&d, opt, tasks, n_tasks, &frames, err);
    double t0 = ds_clock_seconds();
    if (rc == DS_OK) rc = run_stage(&d, opt, tasks, n_tasks, TASK_RUN, parts, "scenarios", err);
    d.timings.simulate += ds_clock_seconds() - t0;
    t0 = ds_clock_seconds();
    if (rc == DS_OK) rc = run_stage(&d, opt, tasks, n_tasks, TASK_SWEEP, parts, "sweeps", err);
    if (rc == DS_OK)
        rc = run_stage(&d, opt, tasks, n_tasks, TASK_TRANSIENT, parts, "start-up checks", err);
    d.timings.sweep += ds_clock_seconds() - t0;
    t0 = ds_clock_seconds();
    if (rc == DS_OK) rc = run_stage(&d, opt, tasks, n_tasks, TASK_MAP, parts, "maps", err);
    d.timings.maps += ds_clock_seconds() - t0;
    /* unsharded, the merge's first half (the recorded series, the figures)
     * runs here while the workers render, not after them on one core */
    const int merge = opt->shard_count <= 1;
    const char *dirs[1] = {opt->out_dir};
    merging m;
    memset(&m, 0, sizeof m);
    if (rc == DS_OK && merge) rc = merge_begin(&m, dirs, 1, opt->out_dir, opt, 1, err);
    if (rc == DS_OK && frames.workers && ds_animate_jobs_frames(frames.workers) < frames.total)
        m.figures_beside = m.d.timings.figures; /* within the frames' wall time */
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
    if (rc == DS_OK && merge) {
        merging_clock(&m); /* the first half's time is in this run's timings */
        rc = merge_end(&m, 1, outcome, err);
    }
    merging_free(&m);
    return rc;
}
