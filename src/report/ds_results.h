/* ds_results: a run's averages as JSON and its samples as CSV, in the
 * engineering units the report and users read (kN, kN m, mm, rev/min). */
#ifndef DS_RESULTS_H
#define DS_RESULTS_H

#include "drillscope/ds_config.h"
#include "ds_csv.h"
#include "ds_json.h"
#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Name of a stop status for JSON: "ok", "bit_bounce", "backward_rotation",
 * "non_finite", "interrupted". */
const char *ds_results_status_name(int status);

/* The JSON key of average k ("wob_mean_kN", "efficiency", ...). */
const char *ds_results_average_key(ds_average k);
/* Average k in the unit of its key, as the JSON gives it (kN, MPa, ...), and
 * *ci95 (may be NULL) its 95 % half-width in the same unit. */
double ds_results_average(const ds_sim_stats *st, ds_average k, double *ci95);

/* Writes the members of a run's result object (the caller opens and
 * closes the object): model, rotary_speed_rpm, rop_ft_per_hr, duration_s,
 * status, every average with its 95 % half-width as KEY_ci95 (wob_mean_kN,
 * wob_mean_kN_ci95, ..., efficiency, efficiency_time_averaged_doc, stick
 * fractions), settled and the unsettled averages, extremes, counters. */
void ds_results_json_members(ds_json *j, const ds_scenario *s, const ds_sim_stats *st);

/* The sample CSV: header of names and units, one row per sample (one layout
 * for both models: the contraction column is 0 for the benchmark). */
int ds_results_csv_open(ds_csv *csv, const char *path, ds_error *err);
void ds_results_csv_row(ds_csv *csv, const ds_sample *s, ds_model_kind model);

#ifdef __cplusplus
}
#endif
#endif
