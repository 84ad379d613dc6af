/* ds_results: JSON members and CSV columns of a simulation result. */
#include "ds_results.h"

#include <math.h>
#include <stdio.h>

#include "ds_constants.h"

const char *ds_results_status_name(int status) {
    switch (status) {
    case DS_OK: return "ok";
    case DS_STOP_BIT_BOUNCE: return "bit_bounce";
    case DS_STOP_BACKWARD_ROTATION: return "backward_rotation";
    case DS_STOP_NONFINITE: return "non_finite";
    case DS_STOP_INTERRUPTED: return "interrupted";
    default: return "error";
    }
}

/* The averages that carry an interval, by their JSON keys: engineering
 * units as in the CSVs (kN, kN m, mm, MPa), the unit in the key's suffix.
 * The torques also keep their older N m keys for existing readers. */
static const struct {
    ds_average k;
    const char *key;
    double scale; /* from SI */
} AVERAGES[] = {
    {DS_AVG_WOB, "wob_mean_kN", 1e-3},
    {DS_AVG_WC, "wc_mean_kN", 1e-3},
    {DS_AVG_WF, "wf_mean_kN", 1e-3},
    {DS_AVG_W_HOLD, "w_hold_mean_kN", 1e-3},
    {DS_AVG_TOB, "tob_mean_kN_m", 1e-3},
    {DS_AVG_TC, "tc_mean_kN_m", 1e-3},
    {DS_AVG_TF, "tf_mean_kN_m", 1e-3},
    {DS_AVG_TOB, "tob_mean_Nm", 1.0},
    {DS_AVG_TC, "tc_mean_Nm", 1.0},
    {DS_AVG_TF, "tf_mean_Nm", 1.0},
    {DS_AVG_DOC, "doc_mean_mm", 1e3},
    {DS_AVG_MSE, "mse_MPa", 1e-6},
    {DS_AVG_DRILLING_STRENGTH, "drilling_strength_MPa", 1e-6},
    {DS_AVG_EFFICIENCY, "efficiency", 1.0},
    {DS_AVG_MSE_TA, "mse_time_averaged_doc_MPa", 1e-6},
    {DS_AVG_DRILLING_STRENGTH_TA, "drilling_strength_time_averaged_doc_MPa", 1e-6},
    {DS_AVG_EFFICIENCY_TA, "efficiency_time_averaged_doc", 1.0},
    {DS_AVG_AXIAL_STICK, "axial_stick_fraction", 1.0},
    {DS_AVG_TORSIONAL_STICK, "torsional_stick_fraction", 1.0},
};
enum { N_AVERAGES = (int)(sizeof AVERAGES / sizeof AVERAGES[0]) };

const char *ds_results_average_key(ds_average k) {
    for (int i = 0; i < N_AVERAGES; i++)
        if (AVERAGES[i].k == k) return AVERAGES[i].key;
    return "unknown";
}

double ds_results_average(const ds_sim_stats *st, ds_average k, double *ci95) {
    for (int i = 0; i < N_AVERAGES; i++)
        if (AVERAGES[i].k == k) {
            if (ci95) *ci95 = st->ci95[k] * AVERAGES[i].scale;
            return ds_sim_average(st, k) * AVERAGES[i].scale;
        }
    if (ci95) *ci95 = (double)NAN;
    return (double)NAN;
}

void ds_results_json_members(ds_json *j, const ds_scenario *s, const ds_sim_stats *st) {
    const ds_run_settings *r = &s->run;
    ds_json_string(j, "scenario", s->name);
    ds_json_string(j, "description", s->description);
    ds_json_string(j, "model", r->model == DS_MODEL_TOOL ? "tool" : "benchmark");
    /* given in these units: print them as given */
    ds_json_number_digits(j, "rotary_speed_rpm", s->phys.drive.rotary_speed * DS_RPM_PER_RAD_S, 15);
    ds_json_number_digits(j, "rop_ft_per_hr", s->phys.drive.rop * DS_FT_HR_PER_M_S, 15);
    ds_json_number_digits(j, "duration_s", r->duration, 15);
    ds_json_number_digits(j, "average_from_s", r->average_from, 15);
    ds_json_number_digits(j, "step_s", r->step, 15);
    ds_json_string(j, "status", ds_results_status_name(st->status));
    ds_json_string(j, "message", st->message);
    ds_json_number(j, "t_end_s", st->t_end);
    ds_json_number(j, "window_s", st->window);
    /* averages are only meaningful when the run reached its end */
    const int ok = st->status == DS_OK;
    const double nan = (double)NAN;
    for (int i = 0; i < N_AVERAGES; i++) {
        char key[96];
        ds_json_number(j, AVERAGES[i].key,
                       ok ? ds_sim_average(st, AVERAGES[i].k) * AVERAGES[i].scale : nan);
        snprintf(key, sizeof key, "%s_ci95", AVERAGES[i].key);
        ds_json_number(j, key, ok ? st->ci95[AVERAGES[i].k] * AVERAGES[i].scale : nan);
    }
    if (ok)
        ds_json_bool(j, "settled", st->settled);
    else
        ds_json_number(j, "settled", nan); /* null: a failed run has no steady state */
    ds_json_begin_array(j, "unsettled");
    for (int k = 0; ok && k < DS_AVG_COUNT; k++)
        if (st->unsettled & (1u << k))
            ds_json_string(j, NULL, ds_results_average_key((ds_average)k));
    ds_json_end_array(j);
    ds_json_integer(j, "ci_batches", st->ci_batches);
    ds_json_number(j, "ci_batch_length_s", ok ? st->ci_batch_length : nan);
#define AVG(key, value) ds_json_number(j, key, ok ? (value) : nan)
    AVG("lift_off_fraction", st->regime_fraction[DS_REGIME_LIFT_OFF]);
    AVG("bit_velocity_max_mm_per_s", st->bit_velocity_max * 1e3);
    AVG("bit_velocity_min_mm_per_s", st->bit_velocity_min * 1e3);
    AVG("bit_speed_max_rpm", st->bit_speed_max * DS_RPM_PER_RAD_S);
    AVG("bit_speed_min_rpm", st->bit_speed_min * DS_RPM_PER_RAD_S);
    AVG("tool_contraction_max_mm", st->contraction_max * 1e3);
    AVG("tool_contraction_min_mm", st->contraction_min * 1e3);
#undef AVG
    ds_json_integer(j, "steps", st->steps);
    ds_json_integer(j, "events", st->events);
    ds_json_integer(j, "impulsive_torsional_stick_entries", st->impulsive_entries);
    ds_json_integer(j, "history_bytes", st->history_bytes);
}

static const char *const HEADER[] = {"t [s]",
                                     "bit_velocity [mm/s]",
                                     "bit_speed [rev/min]",
                                     "wob [kN]",
                                     "wc [kN]",
                                     "wf [kN]",
                                     "w_hold [kN]",
                                     "tob [kN m]",
                                     "tc [kN m]",
                                     "tf [kN m]",
                                     "doc [mm]",
                                     "delay [s]",
                                     "tool_contraction [mm]",
                                     "regime"};
enum { COLUMNS = (int)(sizeof HEADER / sizeof HEADER[0]) };

int ds_results_csv_open(ds_csv *csv, const char *path, ds_error *err) {
    return ds_csv_open(csv, path, HEADER, COLUMNS, err);
}

void ds_results_csv_row(ds_csv *csv, const ds_sample *s, ds_model_kind model) {
    const double v[COLUMNS - 1] = {s->t,
                                   s->bit_velocity * 1e3,
                                   s->bit_speed * DS_RPM_PER_RAD_S,
                                   s->wob / 1e3,
                                   s->wc / 1e3,
                                   s->wf / 1e3,
                                   s->w_hold / 1e3,
                                   s->tob / 1e3,
                                   s->tc / 1e3,
                                   s->tf / 1e3,
                                   s->doc * 1e3,
                                   s->delay,
                                   model == DS_MODEL_TOOL ? s->tool_contraction * 1e3 : 0.0};
    ds_csv_row(csv, v, ds_regime_name(s->regime));
}
