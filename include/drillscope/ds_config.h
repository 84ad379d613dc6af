/* ds_config: the configuration file, its scenarios and command-line
 * overrides, applied to ds_physical_params/ds_run_settings.
 *
 * Every key lives in one table (name, type, unit, range, target, help; the
 * default comes from ds_params_defaults/ds_run_defaults), from which both the
 * parser and the key documentation are generated.  A file's plain sections
 * ([bit], [string], [tool], [drive], [run], [initial]) set base values; a
 * `[scenario NAME]` section holds overrides written `section.key = value`
 * plus an optional `description = "..."`; "section.key=value" overrides from
 * the command line ("--set") come last.  Dimensional values need a unit
 * ("0.16 m", "50 rpm"); they are SI inside.  Every error is one line
 * "FILE:LINE: what is wrong" with DS_ERR_CONFIG (DS_ERR_RANGE for a value
 * outside its range or a request beyond the limits below). */
#ifndef DS_CONFIG_H
#define DS_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Requests refused before anything is allocated downstream. */
#define DS_CONFIG_MAX_STEPS 1e10  /* run.duration / run.step */
#define DS_CONFIG_MAX_SAMPLES 1e9 /* run.sample_rate * run.duration */

typedef struct ds_config ds_config;

/* What `drillscope report` sweeps and reads off ([report] keys). */
typedef struct ds_report_settings {
    double sweep_from, sweep_to; /* prescribed ROP range of the V_0 sweeps [m/s] */
    int sweep_points;            /* points per sweep, evenly spaced */
    double target_wob;           /* <W> at which the ROP is read off (Fig. 7) [N] */
    int threads;                 /* simulation threads; 0: one per core */
    int frame_chunk;             /* animation frames per task (the unit shards share) */
    /* the start-up check of the 120 rev/min read-offs: V_0 sweeps started
     * from a displaced string and averaged from t = 0 */
    double transient_check_offset;   /* initial bit depth [m]; negative: compressed */
    double transient_check_duration; /* [s] */
    int transient_check_points;      /* V_0 points over the sweep's range; 0: no check */
    char expected_deviations[512];   /* comparison ids, separated by spaces or commas */
    char maps[256];                  /* [map NAME] sections the report computes */
} ds_report_settings;

/* Fills the [report] defaults: 4..40 ft/hr in 19 points, 75 kN, all cores,
 * a start-up check from a string compressed by 0.3 m over 400 s, no expected
 * deviations. */
void ds_report_settings_defaults(ds_report_settings *r);

/* What `drillscope animate` renders ([animation] keys; the command line
 * overrides them). */
typedef struct ds_animation_settings {
    double from, to;          /* simulated interval [s]; to < 0: the end of the run */
    double fps;               /* video frames per second */
    double speed;             /* simulated seconds per video second */
    int width, height;        /* frame size [px] */
    double exaggeration;      /* bit axial motion and rock relief drawn this many times */
    double tool_exaggeration; /* tool contraction drawn this many times */
    double window;            /* strip charts' trailing window [s] */
    double trail;             /* E-S diagram trail [s] */
    int captions;             /* 1: teaching captions on every frame */
    double text_scale;        /* every text of a frame this many times its size (1: as designed
                                 for a screen; about 1.4 for a projector) */
} ds_animation_settings;

/* Fills the [animation] defaults: the whole run at 30 fps, speed 1,
 * 1280x720, exaggerations 50 and 5, a 10 s window and a 3 s trail. */
void ds_animation_settings_defaults(ds_animation_settings *a);

/* One resolved scenario: everything a run needs.  New settings (animation,
 * report) become fields here plus rows in the key table. */
typedef struct ds_scenario {
    char name[64]; /* "" for the base configuration */
    char description[256];
    ds_physical_params phys;
    ds_run_settings run;
    ds_report_settings report;
    ds_animation_settings animation;
} ds_scenario;

/* A scenario of every section's defaults, unnamed and unresolved: set what
 * differs, then ds_params_resolve(&s->phys). */
void ds_scenario_defaults(ds_scenario *s);

/* Reads and checks a file: syntax, known sections and keys, every value's
 * type, unit and range.  *out is owned by the caller (ds_config_free); NULL
 * on failure.  DS_ERR_IO if the file cannot be read. */
int ds_config_load(const char *path, ds_config **out, ds_error *err);
/* The same from memory; name is used in messages. */
int ds_config_load_memory(const char *text, size_t len, const char *name, ds_config **out,
                          ds_error *err);
void ds_config_free(ds_config *cfg);

/* Scenarios in file order; the name is owned by cfg. */
int ds_config_scenario_count(const ds_config *cfg);
const char *ds_config_scenario_name(const ds_config *cfg, int i);

/* Defaults -> base sections -> scenario (NULL: none) -> overrides
 * ("section.key=value", reported as "--set"), without deriving anything:
 * derived properties not set by the user stay NaN. */
int ds_config_apply(const ds_config *cfg, const char *scenario, const char *const *overrides,
                    int n_overrides, ds_scenario *out, ds_error *err);

/* ds_config_apply, then ds_params_resolve, then the cross-key checks
 * (radii, averaging window, step and sample limits) and ds_params_check,
 * each reported against the line that set the offending key where known,
 * otherwise the scenario header. */
int ds_config_resolve(const ds_config *cfg, const char *scenario, const char *const *overrides,
                      int n_overrides, ds_scenario *out, ds_error *err);

/* The key documentation, generated from the table: name, type and unit,
 * default, range, description. */
void ds_config_print_keys(FILE *out);

#ifdef __cplusplus
}
#endif
#endif
