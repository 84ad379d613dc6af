/* ds_map_spec: what a map of the operating envelope or of the tool's design
 * computes, from a `[map NAME]` section of the configuration or from the
 * command line.
 *
 *   [map envelope]
 *   description = "Where the tool raises efficiency"
 *   scenario = ast_50                          # every cell starts from it
 *   x = drive.rotary_speed=30..150 rpm:25      # KEY=LO..HI:N[:log]
 *   y = drive.rop=5..40 ft/hr:15
 *   models = benchmark, tool                   # default: both
 *   metrics = efficiency_gain, stick_slip_severity
 *   target_wob = 75 kN                         # for rop_at_wob (default: report.target_wob)
 *   rop_sweep = 4..60 ft/hr:15                 # the V_0 sweep behind rop_at_wob
 *   set = run.duration=600 s; run.average_from=300 s   # overrides for every cell
 *   marks = ast_50, ast_120                    # scenarios drawn as points
 *   size = 1280x720
 *   early_stop = yes                           # approximations, off by default:
 *   early_stop_tolerance = 0.01                #   a run ends once each metric's 95 %
 *   early_stop_min_window = 40 s               #   half-width is below 1 % of it;
 *   warm_start = yes                           #   a cell starts where its x-neighbour
 *   warm_start_transient = 50 s                #   ended and averages after 50 s
 *
 * Any number or integer key of the configuration can be an axis, in any unit
 * of its dimension; `target_wob` is a pseudo-key (the WOB at which
 * rop_at_wob and rop_gain are read off).  Errors are "file:line: ..." for a
 * section and "--x: ..." (the option's name) for the command line, with
 * DS_ERR_CONFIG or DS_ERR_RANGE. */
#ifndef DS_MAP_SPEC_H
#define DS_MAP_SPEC_H

#include "drillscope/ds_config.h"
#include "ds_config_keys.h"

/* What a map can show.  Per model: each model's own average; comparisons:
 * the tool against the benchmark in the same cell. */
typedef enum ds_map_metric {
    DS_MAP_WOB,                /* wob_mean_kN */
    DS_MAP_EFFICIENCY,         /* efficiency (kinematic depth of cut) */
    DS_MAP_EFFICIENCY_TA,      /* efficiency_time_averaged_doc */
    DS_MAP_MSE,                /* mse_MPa */
    DS_MAP_AXIAL_STICK,        /* axial_stick_fraction */
    DS_MAP_TORSIONAL_STICK,    /* torsional_stick_fraction */
    DS_MAP_VELOCITY_MAX,       /* bit_velocity_max_mm_per_s */
    DS_MAP_SEVERITY,           /* stick_slip_severity: (max - min bit speed) / (2 Omega_0) */
    DS_MAP_ROP_AT_WOB,         /* rop_at_wob_ft_per_hr: V_0 where <W> reaches the target */
    DS_MAP_GROWTH,             /* growth_rate_per_s: the rightmost root (no simulation) */
    DS_MAP_UNSTABLE,           /* unstable_count (no simulation) */
    DS_MAP_EFFICIENCY_GAIN,    /* efficiency_gain: tool / benchmark, kinematic */
    DS_MAP_EFFICIENCY_GAIN_TA, /* efficiency_gain_time_averaged_doc */
    DS_MAP_WOB_REDUCTION,      /* wob_reduction_kN: benchmark - tool */
    DS_MAP_ROP_GAIN,           /* rop_gain: tool / benchmark at equal WOB */
    DS_MAP_METRIC_COUNT
} ds_map_metric;

/* The metric's name, as simulate --json spells it. */
const char *ds_map_metric_name(ds_map_metric m);
/* 1 for the comparisons of the two models (one value per cell). */
int ds_map_metric_compares(ds_map_metric m);
/* 1 for the ratios centred on 1 (a diverging colour map). */
int ds_map_metric_is_gain(ds_map_metric m);
/* 1 for the metrics that need no simulation. */
int ds_map_metric_linear(ds_map_metric m);

typedef struct ds_map_axis {
    char key[64];           /* "drive.rotary_speed", or "target_wob" */
    const ds_config_key *k; /* NULL for target_wob */
    double lo, hi;          /* SI */
    int n;                  /* points, >= 2 */
    int log;                /* log spacing (lo, hi > 0) */
    char unit[32];          /* the unit shown on the axis: as written, else the key's */
} ds_map_axis;

/* Point i of an axis in SI (integers rounded for integer keys). */
double ds_map_axis_value(const ds_map_axis *a, int i);
/* A value in the axis' display unit. */
double ds_map_axis_display(const ds_map_axis *a, double si);

enum {
    DS_MAP_MAX_METRICS = DS_MAP_METRIC_COUNT,
    DS_MAP_MAX_SETS = 16,
    DS_MAP_MAX_MARKS = 8,
    DS_MAP_MAX_POINTS = 1000, /* per axis */
    DS_MAP_MAX_CELLS = 100000
};

enum { DS_MAP_BENCHMARK = 1, DS_MAP_TOOL = 2 };

typedef struct ds_map_spec {
    char name[64];
    char description[256];
    char scenario[64]; /* the base scenario */
    ds_map_axis x, y;
    int models; /* DS_MAP_BENCHMARK | DS_MAP_TOOL */
    int n_metrics;
    ds_map_metric metrics[DS_MAP_MAX_METRICS];
    double target_wob;     /* [N]; NaN: the scenario's report.target_wob */
    ds_map_axis rop_sweep; /* key drive.rop */
    int n_sets;
    char sets[DS_MAP_MAX_SETS][160];
    int n_marks;
    char marks[DS_MAP_MAX_MARKS][64]; /* scenario names */
    int width, height;                /* [px] */
    /* Approximations, off by default (a cell is then the run simulate
     * gives); each changes the numbers, and the outputs name it when on. */
    int early_stop;               /* a run ends once its averages have settled */
    double early_stop_tolerance;  /* ... to this 95 % half-width relative to each (0.01) */
    double early_stop_min_window; /* ... after at least this much averaging [s] (40 s) */
    int warm_start;               /* cells start from their neighbour's final state */
    double warm_start_transient;  /* ... and average after this [s] (50 s) */
} ds_map_spec;

/* Defaults: both models, efficiency_gain, a V_0 sweep of 4..60 ft/hr in 15
 * points for read-offs, 1280x720, no axes yet. */
void ds_map_spec_defaults(ds_map_spec *s);

/* Parses "KEY=LO..HI:N[:log]" ("drive.rotary_speed=30..150 rpm:25",
 * "tool.spring_stiffness=1e5 N/m..1e7 N/m:12:log", "target_wob=60..90 kN:7").
 * where starts every error message. */
int ds_map_parse_axis(const char *text, const char *where, ds_map_axis *out, ds_error *err);
/* A metric by name; DS_ERR_CONFIG naming the known ones otherwise. */
int ds_map_parse_metric(const char *name, const char *where, ds_map_metric *out, ds_error *err);
/* "benchmark", "tool" or both, separated by commas or spaces. */
int ds_map_parse_models(const char *text, const char *where, int *out, ds_error *err);

/* The approximation keys (early_stop, early_stop_tolerance,
 * early_stop_min_window, warm_start, warm_start_transient), as a [map NAME]
 * line or a command-line option gives them: 1 when key is one of them (the
 * value parsed into s, or an error returned through *rc), 0 otherwise. */
int ds_map_parse_approximation(const char *key, const char *value, const char *where,
                               ds_map_spec *s, int *rc, ds_error *err);

/* Checks a spec against a configuration: the scenario and the marks exist,
 * the axes differ, rop_at_wob metrics have a sweep, the cells are not too
 * many, a comparison has both models.  where names the source. */
int ds_map_spec_check(const ds_map_spec *s, const ds_config *cfg, const char *where, ds_error *err);

/* The maps a configuration defines, in file order. */
int ds_config_map_count(const ds_config *cfg);
const char *ds_config_map_name(const ds_config *cfg, int i);
/* Parses and checks [map NAME]; DS_ERR_CONFIG "file: no map 'NAME'; the
 * file defines: ..." when there is none. */
int ds_config_map(const ds_config *cfg, const char *name, ds_map_spec *out, ds_error *err);

#endif
