/* ds_results: JSON members and CSV columns of a simulation result. */
#include "ds_results.h"

#include <math.h>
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

void ds_results_json_members(ds_json *j, const ds_scenario *s, const ds_sim_stats *st) {
    const ds_run_settings *r = &s->run;
    ds_json_string(j, "scenario", s->name);
    ds_json_string(j, "description", s->description);
    ds_json_string(j, "model", r->model == DS_MODEL_TOOL ? "tool" : "benchmark");
    ds_json_number(j, "rotary_speed_rpm", s->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
    ds_json_number(j, "rop_ft_per_hr", s->phys.drive.rop * DS_FT_HR_PER_M_S);
    ds_json_number(j, "duration_s", r->duration);
    ds_json_number(j, "average_from_s", r->average_from);
    ds_json_number(j, "step_s", r->step);
    ds_json_string(j, "status", ds_results_status_name(st->status));
    ds_json_string(j, "message", st->message);
    ds_json_number(j, "t_end_s", st->t_end);
    ds_json_number(j, "window_s", st->window);
    /* averages are only meaningful when the run reached its end */
    const int ok = st->status == DS_OK;
#define AVG(key, value) ds_json_number(j, key, ok ? (value) : (double)NAN)
    AVG("wob_mean_kN", st->wob_mean / 1e3);
    AVG("wc_mean_kN", st->wc_mean / 1e3);
    AVG("wf_mean_kN", st->wf_mean / 1e3);
    AVG("w_hold_mean_kN", st->w_hold_mean / 1e3);
    AVG("tob_mean_Nm", st->tob_mean);
    AVG("tc_mean_Nm", st->tc_mean);
    AVG("tf_mean_Nm", st->tf_mean);
    AVG("doc_mean_mm", st->doc_mean * 1e3);
    AVG("mse_MPa", st->mse / 1e6);
    AVG("drilling_strength_MPa", st->drilling_strength / 1e6);
    AVG("efficiency", st->efficiency);
    AVG("axial_stick_fraction", st->axial_stick_fraction);
    AVG("torsional_stick_fraction", st->torsional_stick_fraction);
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

static const char *const HEADER[] = {
    "t [s]",         "bit_velocity [mm/s]", "bit_speed [rev/min]", "wob [kN]",
    "wc [kN]",       "wf [kN]",             "w_hold [kN]",         "tob [kN m]",          "tc [kN m]",
    "tf [kN m]",     "doc [mm]",            "delay [s]",           "tool_contraction [mm]",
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
