/* report_impl: what the report's parts (runner, summary, figures, HTML)
 * share: the assembled results of every task. */
#ifndef DS_REPORT_IMPL_H
#define DS_REPORT_IMPL_H

#include "drillscope/ds_batch.h"
#include "drillscope/ds_config.h"
#include "drillscope/ds_record.h"
#include "drillscope/ds_report.h"
#include "ds_map.h"
#include "ds_stability.h"

enum { DS_REPORT_SCENARIOS = 4 };

/* Indices of the paper scenarios. */
enum { DS_BM_50 = 0, DS_AST_50 = 1, DS_BM_120 = 2, DS_AST_120 = 3 };
extern const char *const ds_report_scenario_names[DS_REPORT_SCENARIOS];

/* The 120 rev/min scenarios, whose read-offs the paper may have taken over
 * a start-up transient: the report tests that hypothesis on them. */
static inline int ds_report_has_transient_check(int s) { return s == DS_BM_120 || s == DS_AST_120; }

/* A figure written by the report: file stem and caption for the gallery. */
typedef struct ds_report_figure {
    char stem[32]; /* "fig05" -> fig05.png, fig05.csv */
    char title[128];
    char caption[2048];
    int beyond; /* 1: beyond the paper (a map), in its own gallery section */
} ds_report_figure;

enum { DS_REPORT_MAX_FIGURES = 16, DS_REPORT_MAX_MAPS = 8 };

/* The width [px] of the poster (thumbs/anim_NAME.png) that stands before
 * each animation's player in the gallery, and of the player. */
enum { DS_REPORT_POSTER_WIDTH = 960 };

typedef struct ds_report_data {
    char config_name[256]; /* the CONFIG argument as given */
    char set_args[1024];   /* its --set overrides as shell words (" --set 'k=v'"), or "" */
    char config_hash[17];
    ds_scenario scen[DS_REPORT_SCENARIOS];
    ds_batch_result run[DS_REPORT_SCENARIOS];
    int points;                                  /* sweep points */
    double *sweep_rop;                           /* [points] prescribed ROP [m/s] */
    ds_batch_result *sweep[DS_REPORT_SCENARIOS]; /* [points] each */
    double rop_at_target[DS_REPORT_SCENARIOS];   /* [m/s], NaN if not reached */
    int rop_spans_failed[DS_REPORT_SCENARIOS]; /* the read-off interpolates across a failed point */
    /* the start-up check (ds_report_has_transient_check): the same sweep
     * started from a displaced string and averaged from t = 0 */
    int transient_points;  /* V_0 points of the check */
    double *transient_rop; /* [transient_points] [m/s] */
    ds_batch_result
        *transient[DS_REPORT_SCENARIOS]; /* [transient_points], NULL without the check */
    double rop_at_target_transient[DS_REPORT_SCENARIOS];
    int rop_transient_spans_failed[DS_REPORT_SCENARIOS];
    ds_record rec[DS_REPORT_SCENARIOS]; /* time series for the figures */
    double transient_bm_50;             /* seconds before the bm_50 limit cycle, NaN if unknown */
    ds_report_figure figures[DS_REPORT_MAX_FIGURES];
    int n_figures;
    int animations;                  /* 1: the report renders the frame sequences */
    int frames[DS_REPORT_SCENARIOS]; /* frames rendered per scenario (0: none) */
    double frame_fps[DS_REPORT_SCENARIOS];
    ds_report_timings timings;
    /* the maps of report.maps, in its order (Beyond the paper) */
    int n_maps;
    ds_map_result *maps[DS_REPORT_MAX_MAPS];
    /* the rightmost characteristic roots of each scenario's nominal drilling
     * (no simulation: computed when the report is assembled) */
    ds_stab_result stab[DS_REPORT_SCENARIOS];
    int stab_rc[DS_REPORT_SCENARIOS];
} ds_report_data;

/* The map of that name among the report's, or NULL. */
const ds_map_result *ds_report_map(const ds_report_data *d, const char *name);

/* A run's stop in words: "bit bounce", "backward rotation". */
const char *ds_report_stop_words(int status);

/* Where a sweep's failed points stopped: "bit bounce at V_0 = 16 ft/hr", or
 * for many "backward rotation at 19 of 19 points, V_0 = 4 to 40 ft/hr";
 * "" when none failed. */
void ds_report_failures_text(const double *rop, int n, const ds_batch_result *r, char *buf,
                             size_t size);

/* The number of V_0 sweep points of scenario s that failed. */
int ds_report_failed_points(const ds_report_data *d, int s);

/* Figures fig05..fig11 and table2 (PNG + CSV each) and their thumbnails;
 * fills d->figures.  Adds figures/encode time to d->timings.  Reads no
 * frame, so it may run while the frames render. */
int ds_report_figures(ds_report_data *d, const char *out_dir, ds_error *err);

/* thumbs/anim_NAME.png: the first frame of each animation (d->frames), for
 * its player.  Adds its time to d->timings.figures. */
int ds_report_posters(ds_report_data *d, const char *out_dir, ds_error *err);

/* ---- beyond the paper (report_beyond.c) ---- */

/* Solves d->stab for the four scenarios (d->stab_rc: DS_OK or why not). */
void ds_report_stability(ds_report_data *d);
/* The root of r that is the torsional string's own mode (the largest share
 * of its energy in the string's rotation), -1 when none is listed. */
int ds_report_torsional_root(const ds_stab_result *r);
/* What a figure beyond the paper shows, in plain sentences read off its
 * maps ("" for other stems or when its maps are missing). */
void ds_report_findings(const ds_report_data *d, const char *stem, char *buf, size_t size);
/* What the stability table of the four scenarios means, in sentences. */
void ds_report_stability_findings(const ds_report_data *d, char *buf, size_t size);
/* How to read a figure beyond the paper (fixed text per stem; "" otherwise). */
const char *ds_report_how_to_read(const char *stem);
/* The map names behind a figure beyond the paper ("envelope envelope_wob"). */
const char *ds_report_figure_maps(const char *stem);

/* summary.json. */
int ds_report_summary(const ds_report_data *d, const char *out_dir, ds_error *err);

/* index.html: gallery, comparison, parameters, timings, ffmpeg commands. */
int ds_report_html(const ds_report_data *d, const char *out_dir, ds_error *err);

/* The comparison with the paper (docs/model.md, sections 6 and 8). */
typedef struct ds_comparison {
    char id[40];            /* stable name, for report.expected_deviations: "efficiency_ast_50" */
    const char *item;       /* what is compared */
    const char *paper_text; /* as printed: "0.321", "up to 20 %" */
    double paper;           /* the printed number (NaN for text only) */
    double ours;            /* drillscope's value, same units */
    double ours_ci95;       /* its 95 % half-width (NaN when it has none) */
    char ours_text[64];
    char deviation[64]; /* "+6.2 %", "-3.1 points" */
    char reason[640];   /* most likely reason for a deviation ("" when it agrees) */
    int agrees;         /* within its tolerance, or the qualitative claim holds */
    int beyond_scatter; /* the deviation exceeds the run's own 95 % interval */
    int expected;       /* listed in report.expected_deviations */
} ds_comparison;

enum { DS_REPORT_MAX_COMPARISONS = 24 };

/* Fills up to DS_REPORT_MAX_COMPARISONS rows; returns the count. */
int ds_report_compare(const ds_report_data *d, ds_comparison *rows);

#endif
