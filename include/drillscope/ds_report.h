/* ds_report: the paper reproduced by one command.
 *
 * `drillscope report CONFIG -o DIR` runs the four paper scenarios (bm_50,
 * ast_50, bm_120, ast_120, which CONFIG must define), the V_0 sweeps of each
 * (the [report] keys), the animations, then writes the figures (each PNG with
 * a CSV of its plotted data), table2, summary.json and index.html.
 *
 * Work is a fixed, ordered list of tasks (scenario runs, sweep points, frame
 * chunks).  Each finished task leaves a part file in DIR/parts (written
 * atomically, tagged with a hash of the configuration), so
 *  - a shard (--shard K/N) runs tasks K, K+N, K+2N, ... and stops there;
 *    ds_report_merge assembles the report from the parts of every shard;
 *  - an interrupted report keeps its finished parts and a rerun only does
 *    what is missing;
 * and, since every task is deterministic, the result is byte for byte the
 * same however the work was split (timings aside).
 *
 * Parts are read strictly: a part that does not parse, or whose outputs
 * (frame PNGs, chunk rows) are missing or differ from what it records, is
 * in doubt: a rerun computes it again, merge does not use it (each with a
 * warning).  Everything (every scenario, every animation and report
 * setting) is checked before the first byte is written. */
#ifndef DS_REPORT_H
#define DS_REPORT_H

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Wall-clock seconds spent per kind of work (over all shards, after merge). */
typedef struct ds_report_timings {
    double simulate; /* the scenario runs and the recorded series for the figures */
    double sweep;    /* the V_0 sweeps and start-up checks */
    double maps;     /* the maps' runs (report.maps) and their roots */
    double render;   /* the frames and the figures, once where they overlap (frame PNGs
                        encode alongside) */
    double frames;   /* of render, the animation frames: in worker processes they
                        overlap the simulations, so the stages add up to more than total */
    double figures;  /* of render, drawing the figures, their thumbnails and the players'
                        posters; an unsharded report draws them while its workers render
                        the frames, and render then counts only the frames' time */
    double encode;   /* figure PNG encoding */
    double total;
    double cpu; /* CPU seconds of every process (workers too): cpu / total is how
                   busy the cores were */
} ds_report_timings;

/* 1 when the figures were drawn while the frames rendered (render then
 * counts them inside the frames' time). */
int ds_report_figures_beside_frames(const ds_report_timings *t);

/* Progress of a stage: done of total units ("sweep", 12, 76). */
typedef void (*ds_report_progress_fn)(const char *stage, int done, int total, void *user);
/* One line that a reader must not miss (a run of a sweep that failed). */
typedef void (*ds_report_warning_fn)(const char *line, void *user);

/* What the assembled report found, for exit codes (`--strict`). */
typedef struct ds_report_outcome {
    int failed_scenarios; /* scenario runs that left the model's domain */
    int failed_points;    /* V_0 sweep points that did */
    int comparisons;      /* comparisons with the paper's printed numbers */
    int disagreements;    /* of those, outside their tolerance */
    int unexpected;       /* disagreements not listed in report.expected_deviations,
                             plus listed ones that agree */
} ds_report_outcome;

/* A doubt the report resolved itself, one line: a part file that does not
 * parse or whose outputs changed (recomputed, or not used by merge), a
 * timings file left out, a shard without animations. */
typedef void (*ds_report_warn_fn)(const char *message, void *user);

typedef struct ds_report_options {
    const char *config_path;
    const char *config_name; /* as the user named it, for the pages (NULL: config_path) */
    const char *const *sets; /* "section.key=value" overrides */
    int n_sets;
    const char *out_dir;
    int shard_index, shard_count; /* 0 and 1: everything, then merge */
    int threads;                  /* < 0: from the config ([report] threads) */
    int animations;               /* 0: skip the frame sequences */
    int frame_processes;          /* worker processes for the frames, forked before anything
                                     else runs (no GL context or thread may exist in the
                                     caller yet): 0 none, the frames render here after the
                                     simulations; -1 as many as threads; N > 0 */
    int shader_cache;             /* 1: Mesa's shader disk cache in out_dir/parts/shader-cache
                                     (set in the environment, so only before any thread or GL
                                     context exists), shared by the frames' workers and the
                                     figures and reused by a later run; 0: as the environment
                                     says */
    ds_report_progress_fn progress;
    void *progress_user;
    ds_report_warning_fn warning; /* may be NULL */
    void *warning_user;
    const volatile int *cancel; /* nonzero: stop soon (DS_STOP_INTERRUPTED) */
    ds_report_timings *timings; /* if not NULL, filled when the report is assembled */
} ds_report_options;

/* Runs this shard's tasks (all of them unsharded) and, unsharded, merges:
 * the figures are then drawn while the frames' workers render, and written
 * before the frames are checked (if the frames then fail, the figures are
 * new and index.html is not).
 * Returns DS_OK, DS_STOP_INTERRUPTED, or an error (config, I/O, GL).  A run
 * that leaves the model's domain does not fail the report: it is marked
 * failed in the figures, summary.json and index.html, announced through
 * opt->warning, and counted in *outcome (may be NULL; filled when the
 * report is assembled). */
int ds_report_run(const ds_report_options *opt, ds_report_outcome *outcome, ds_error *err);

/* Assembles the report in out_dir from the parts in dirs (any number; out_dir
 * may be one of them).  The order of dirs does not change the result: every
 * directory must hold the parts of one configuration (the same
 * parts/config.ini and overrides), else DS_ERR_CONFIG naming two that
 * differ; the report has frame sequences only if every directory was run
 * with animations (a shard run with --no-animations makes the merged report
 * one without them, with a warning).  DS_ERR_CONFIG also when results are
 * missing (the message says which). */
int ds_report_merge(const char *const *dirs, int n_dirs, const char *out_dir,
                    const ds_report_options *opt, ds_report_outcome *outcome, ds_error *err);

/* Parses "K/N" (0 <= K < N <= 100000); DS_ERR_USAGE otherwise. */
int ds_report_parse_shard(const char *text, int *index, int *count, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
