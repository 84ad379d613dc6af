/* ds_config: the key table, value parsing, scenarios and overrides. */
#include "drillscope/ds_config.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ds_config_keys.h"
#include "ds_constants.h"
#include "ds_ini.h"
#include "ds_map_spec.h"

/* ---- the key table --------------------------------------------------- */

#define AT(member) offsetof(ds_scenario, member)
#define ANY                                                                                        \
    { DS_BOUND_NONE, 0.0, DS_BOUND_NONE, 0.0 }
#define GT0                                                                                        \
    { DS_BOUND_OPEN, 0.0, DS_BOUND_NONE, 0.0 }
#define GE0                                                                                        \
    { DS_BOUND_CLOSED, 0.0, DS_BOUND_NONE, 0.0 }
#define OPEN(lo, hi)                                                                               \
    { DS_BOUND_OPEN, lo, DS_BOUND_OPEN, hi }
#define CLOSED(lo, hi)                                                                             \
    { DS_BOUND_CLOSED, lo, DS_BOUND_CLOSED, hi }

#define NUM(name_, member, dim_, unit_, range_, help_)                                             \
    {                                                                                              \
        .name = name_, .type = DS_KEY_NUMBER, .dim = dim_, .unit = unit_, .range = range_,         \
        .offset = AT(member), .help = help_                                                        \
    }
#define INT(name_, member, range_, help_)                                                          \
    {                                                                                              \
        .name = name_, .type = DS_KEY_INTEGER, .unit = "", .range = range_, .offset = AT(member),  \
        .help = help_                                                                              \
    }
#define BOOL(name_, member, help_)                                                                 \
    { .name = name_, .type = DS_KEY_BOOLEAN, .unit = "", .offset = AT(member), .help = help_ }
#define ENUM(name_, member, choices_, help_)                                                       \
    {                                                                                              \
        .name = name_, .type = DS_KEY_ENUM, .unit = "", .choices = choices_, .offset = AT(member), \
        .help = help_                                                                              \
    }
#define STR(name_, member, help_)                                                                  \
    {                                                                                              \
        .name = name_, .type = DS_KEY_STRING, .unit = "", .offset = AT(member),                    \
        .size = sizeof(((ds_scenario *)0)->member), .help = help_                                  \
    }

static const char *const MODELS[] = {"benchmark", "tool", NULL};
_Static_assert(sizeof(ds_model_kind) == sizeof(int), "run.model is stored as an int");
_Static_assert(DS_MODEL_BENCHMARK == 0 && DS_MODEL_TOOL == 1, "MODELS follows ds_model_kind");

/* Only [scenario NAME] sections hold keys of this pseudo-section. */
static const char SCENARIO[] = "scenario";

static const ds_config_key KEYS[] = {
    NUM("bit.radius", phys.bit.radius, DS_DIM_LENGTH, "m", GT0, "bit radius a"),
    NUM("bit.specific_energy", phys.bit.specific_energy, DS_DIM_PRESSURE, "MPa", GT0,
        "intrinsic specific energy of the rock epsilon"),
    NUM("bit.wearflat_length", phys.bit.wearflat_length, DS_DIM_LENGTH, "mm", GE0,
        "wear-flat length of each blade l_n"),
    NUM("bit.contact_strength", phys.bit.contact_strength, DS_DIM_PRESSURE, "MPa", GE0,
        "contact strength under the wear flats sigma"),
    NUM("bit.zeta", phys.bit.zeta, DS_DIM_NONE, "", GT0, "cutting-face orientation zeta"),
    NUM("bit.xi", phys.bit.xi, DS_DIM_NONE, "", GE0, "bit geometry parameter xi"),
    NUM("bit.mu", phys.bit.mu, DS_DIM_NONE, "", GE0, "friction coefficient at the wear flats mu"),
    INT("bit.blades", phys.bit.blades, CLOSED(1.0, 64.0), "number of blades n"),

    NUM("string.steel_density", phys.string.steel_density, DS_DIM_DENSITY, "kg/m^3", GT0,
        "density of the steel rho_s"),
    NUM("string.shear_modulus", phys.string.shear_modulus, DS_DIM_PRESSURE, "GPa", GT0,
        "shear modulus of the steel G"),
    NUM("string.young_modulus", phys.string.young_modulus, DS_DIM_PRESSURE, "GPa", GT0,
        "Young's modulus of the steel E"),
    NUM("string.drillpipe_length", phys.string.drillpipe_length, DS_DIM_LENGTH, "m", GT0,
        "drill pipe length L_p"),
    NUM("string.heavy_length", phys.string.heavy_length, DS_DIM_LENGTH, "m", GE0,
        "heavy pipe/BHA length above the tool L_hp"),
    NUM("string.drillpipe_outer_radius", phys.string.drillpipe_outer_radius, DS_DIM_LENGTH, "m",
        GT0, "drill pipe outer radius r_po"),
    NUM("string.drillpipe_inner_radius", phys.string.drillpipe_inner_radius, DS_DIM_LENGTH, "m",
        GE0, "drill pipe inner radius r_pi"),
    NUM("string.heavy_outer_radius", phys.string.heavy_outer_radius, DS_DIM_LENGTH, "m", GT0,
        "heavy pipe outer radius r_hpo"),
    NUM("string.heavy_inner_radius", phys.string.heavy_inner_radius, DS_DIM_LENGTH, "m", GE0,
        "heavy pipe inner radius r_hpi"),
    NUM("string.mass", phys.string.mass, DS_DIM_MASS, "kg", GT0, "lumped axial mass M"),
    NUM("string.inertia", phys.string.inertia, DS_DIM_INERTIA, "kg m^2", GT0,
        "lumped moment of inertia I"),
    NUM("string.torsional_stiffness", phys.string.torsional_stiffness, DS_DIM_TORSIONAL_STIFFNESS,
        "N m/rad", GT0, "torsional stiffness of the pipe C"),
    NUM("string.axial_stiffness", phys.string.axial_stiffness, DS_DIM_STIFFNESS, "N/m", GT0,
        "axial stiffness of the pipe K"),
    NUM("string.axial_damping", phys.string.axial_damping, DS_DIM_DAMPING, "N s/m", GE0,
        "axial damping D"),

    NUM("tool.lower_length", phys.tool.lower_length, DS_DIM_LENGTH, "m", GT0,
        "BHA length below the tool L_b"),
    NUM("tool.outer_radius", phys.tool.outer_radius, DS_DIM_LENGTH, "m", GT0,
        "outer radius below the tool r_bo"),
    NUM("tool.inner_radius", phys.tool.inner_radius, DS_DIM_LENGTH, "m", GE0,
        "inner radius below the tool r_bi"),
    NUM("tool.helix_radius", phys.tool.helix_radius, DS_DIM_LENGTH, "m", GT0,
        "radius of the tool's helical spline r_h"),
    NUM("tool.lead_angle", phys.tool.lead_angle, DS_DIM_ANGLE, "deg", OPEN(0.0, (0.5 * DS_PI)),
        "lead angle of the helix theta"),
    NUM("tool.spring_stiffness", phys.tool.spring_stiffness, DS_DIM_STIFFNESS, "N/m", GT0,
        "stiffness of the tool's spring K_b"),
    NUM("tool.damping", phys.tool.damping, DS_DIM_DAMPING, "N s/m", GE0, "damping of the tool D_b"),
    NUM("tool.lower_mass", phys.tool.lower_mass, DS_DIM_MASS, "kg", GT0, "mass below the tool M_b"),
    NUM("tool.lower_inertia", phys.tool.lower_inertia, DS_DIM_INERTIA, "kg m^2", GT0,
        "moment of inertia below the tool I_b"),
    NUM("tool.lead", phys.tool.lead, DS_DIM_LENGTH, "mm", GT0,
        "lead of the helix p = 2 pi r_h tan(theta)"),

    NUM("drive.rotary_speed", phys.drive.rotary_speed, DS_DIM_ANGULAR_VELOCITY, "rpm", GT0,
        "rotary speed imposed at the rig Omega_0"),
    NUM("drive.rop", phys.drive.rop, DS_DIM_VELOCITY, "ft/hr", GT0,
        "rate of penetration imposed at the rig V_0"),

    ENUM("run.model", run.model, MODELS, "benchmark: no tool; tool: with the antistall tool"),
    NUM("run.duration", run.duration, DS_DIM_TIME, "s", GT0, "simulated time"),
    NUM("run.average_from", run.average_from, DS_DIM_TIME, "s", GE0,
        "start of the window the steady state is averaged over"),
    NUM("run.step", run.step, DS_DIM_TIME, "ms", GT0, "integrator step"),
    NUM("run.sample_rate", run.sample_rate, DS_DIM_FREQUENCY, "Hz", GT0,
        "output samples per second"),
    BOOL("run.bit_rock", run.bit_rock, "off: no bit/rock interaction (free linear string)"),

    NUM("initial.bit_depth", run.initial.bit_depth, DS_DIM_LENGTH, "mm", ANY,
        "initial bit depth perturbation (downwards positive)"),
    NUM("initial.bit_velocity", run.initial.bit_velocity, DS_DIM_VELOCITY, "m/s", ANY,
        "initial bit axial velocity perturbation"),
    NUM("initial.bit_angle", run.initial.bit_angle, DS_DIM_ANGLE, "rad", ANY,
        "initial bit angle perturbation"),
    NUM("initial.bit_speed", run.initial.bit_speed, DS_DIM_ANGULAR_VELOCITY, "rpm", ANY,
        "initial bit angular velocity perturbation"),
    NUM("initial.tool_contraction", run.initial.tool_contraction, DS_DIM_LENGTH, "mm", ANY,
        "initial tool contraction perturbation (tool model)"),
    NUM("initial.tool_contraction_rate", run.initial.tool_contraction_rate, DS_DIM_VELOCITY, "m/s",
        ANY, "initial tool contraction rate (tool model)"),

    NUM("report.sweep_from", report.sweep_from, DS_DIM_VELOCITY, "ft/hr", GT0,
        "lowest prescribed ROP of the V_0 sweeps (Figs. 7, 8)"),
    NUM("report.sweep_to", report.sweep_to, DS_DIM_VELOCITY, "ft/hr", GT0,
        "highest prescribed ROP of the V_0 sweeps"),
    INT("report.sweep_points", report.sweep_points, CLOSED(2.0, 10000.0),
        "simulations per sweep, evenly spaced in ROP"),
    NUM("report.target_wob", report.target_wob, DS_DIM_FORCE, "kN", GT0,
        "averaged WOB at which the ROP of each model is read off (Fig. 7)"),
    INT("report.threads", report.threads, CLOSED(0.0, 1024.0),
        "simulation threads; 0: one per core (results do not depend on it)"),
    INT("report.frame_chunk", report.frame_chunk, CLOSED(1.0, 1e6),
        "animation frames per task: the unit of work shards share and resumes redo"),
    NUM("report.transient_check_offset", report.transient_check_offset, DS_DIM_LENGTH, "m", ANY,
        "initial bit depth of the start-up check at 120 rev/min (negative: compressed string)"),
    NUM("report.transient_check_duration", report.transient_check_duration, DS_DIM_TIME, "s",
        OPEN(0.0, 1e5), "length of the start-up check's runs, averaged from t = 0"),
    INT("report.transient_check_points", report.transient_check_points, CLOSED(0.0, 1000.0),
        "V_0 points of the start-up check, over the sweep's range (0: no check)"),
    STR("report.maps", report.maps,
        "the [map NAME] sections the report computes (space or comma separated); its figures "
        "12-14 draw the maps envelope, envelope_wob, design_50, design_120, stability"),
    STR("report.expected_deviations", report.expected_deviations,
        "comparison ids known to deviate from the paper (explained in the report); --strict "
        "fails on any other deviation and on any of these that agrees again"),

    NUM("animation.from", animation.from, DS_DIM_TIME, "s", GE0,
        "simulated time of the first frame"),
    NUM("animation.to", animation.to, DS_DIM_TIME, "s", ANY,
        "simulated time the frames end at; negative: the end of the run"),
    NUM("animation.fps", animation.fps, DS_DIM_NONE, "", CLOSED(0.01, 1000.0),
        "video frames per second"),
    NUM("animation.speed", animation.speed, DS_DIM_NONE, "", CLOSED(1e-4, 1e6),
        "simulated seconds per video second (< 1 slow motion, > 1 time lapse)"),
    INT("animation.width", animation.width, CLOSED(480.0, 8192.0), "frame width [px]"),
    INT("animation.height", animation.height, CLOSED(270.0, 8192.0), "frame height [px]"),
    NUM("animation.exaggeration", animation.exaggeration, DS_DIM_NONE, "", CLOSED(1.0, 1e5),
        "bit axial motion and rock relief drawn this many times (stated on screen)"),
    NUM("animation.tool_exaggeration", animation.tool_exaggeration, DS_DIM_NONE, "",
        CLOSED(0.1, 1e4), "tool contraction drawn this many times (stated on screen)"),
    NUM("animation.window", animation.window, DS_DIM_TIME, "s", OPEN(0.0, 3600.0),
        "trailing window of the strip charts"),
    NUM("animation.trail", animation.trail, DS_DIM_TIME, "s", OPEN(0.0, 3600.0),
        "trail of the state in the E-S diagram"),
    BOOL("animation.captions", animation.captions,
         "on: captions explain on every frame what the bit, the tool and the weight do"),
    NUM("animation.text_scale", animation.text_scale, DS_DIM_NONE, "", CLOSED(0.5, 3.0),
        "size of every text in a frame (labels, ticks, legends, captions, title) relative to "
        "the default; about 1.4 makes a 1280x720 frame readable on a projector"),

    STR("scenario.description", description,
        "one line describing the scenario (write `description = \"...\"`)"),
};
enum { N_KEYS = sizeof KEYS / sizeof KEYS[0] };

int ds_config_key_count(void) { return N_KEYS; }

const ds_config_key *ds_config_key_at(int i) { return i >= 0 && i < N_KEYS ? &KEYS[i] : NULL; }

const ds_config_key *ds_config_find_key(const char *name) {
    for (int i = 0; i < N_KEYS; i++)
        if (strcmp(KEYS[i].name, name) == 0) return &KEYS[i];
    return NULL;
}

void ds_report_settings_defaults(ds_report_settings *r) {
    const double ft_per_hr = DS_M_S_PER_FT_HR;
    *r = (ds_report_settings){.sweep_from = 4.0 * ft_per_hr,
                              .sweep_to = 40.0 * ft_per_hr,
                              .sweep_points = 19,
                              .target_wob = 75e3,
                              .threads = 0,
                              .frame_chunk = 60,
                              .transient_check_offset = -0.3,
                              .transient_check_duration = 400.0,
                              .transient_check_points = 19,
                              .expected_deviations = ""};
}

void ds_animation_settings_defaults(ds_animation_settings *a) {
    *a = (ds_animation_settings){.from = 0.0,
                                 .to = -1.0,
                                 .fps = 30.0,
                                 .speed = 1.0,
                                 .width = 1280,
                                 .height = 720,
                                 .exaggeration = 50.0,
                                 .tool_exaggeration = 5.0,
                                 .window = 10.0,
                                 .trail = 3.0,
                                 .text_scale = 1.0};
}

void ds_scenario_defaults(ds_scenario *s) {
    memset(s, 0, sizeof *s);
    ds_params_defaults(&s->phys);
    ds_run_defaults(&s->run);
    ds_report_settings_defaults(&s->report);
    ds_animation_settings_defaults(&s->animation);
}

/* ---- names, suggestions, formatting ---------------------------------- */

/* Names longer than this get no suggestion. */
enum { SUGGEST_MAX = 64, KEY_MAX = 128, LOC_MAX = 320 };

static int edit_distance(const char *a, const char *b) {
    size_t la = strlen(a), lb = strlen(b);
    if (la > SUGGEST_MAX || lb > SUGGEST_MAX) return INT32_MAX;
    int row[SUGGEST_MAX + 1];
    for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* Close enough to be a typo: a third of the name, at least two edits. */
static int close_enough(int d, const char *name) {
    int len = (int)strlen(name);
    return d <= 2 || 3 * d <= len;
}

static const char *nearest_key(const char *name) {
    const char *best = NULL;
    int best_d = INT32_MAX;
    for (int i = 0; i < N_KEYS; i++) {
        int d = edit_distance(name, KEYS[i].name);
        if (d < best_d) {
            best_d = d;
            best = KEYS[i].name;
        }
    }
    return best && close_enough(best_d, name) ? best : NULL;
}

static int section_len(const char *key_name) { return (int)(strchr(key_name, '.') - key_name); }

static int is_base_section(const char *name) {
    if (strcmp(name, SCENARIO) == 0) return 0;
    size_t n = strlen(name);
    for (int i = 0; i < N_KEYS; i++)
        if ((size_t)section_len(KEYS[i].name) == n && strncmp(KEYS[i].name, name, n) == 0) return 1;
    return 0;
}

/* Writes "[bit], [string], ..." in table order. */
static void list_sections(char *buf, size_t size) {
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < N_KEYS && used < size; i++) {
        int n = section_len(KEYS[i].name);
        if (i > 0 && section_len(KEYS[i - 1].name) == n &&
            strncmp(KEYS[i - 1].name, KEYS[i].name, (size_t)n) == 0)
            continue;
        int w =
            strncmp(KEYS[i].name, SCENARIO, (size_t)n) == 0
                ? snprintf(buf + used, size - used, "%s[scenario NAME]", used ? ", " : "")
                : snprintf(buf + used, size - used, "%s[%.*s]", used ? ", " : "", n, KEYS[i].name);
        if (w < 0) break;
        used += (size_t)w;
    }
}

static const char *nearest_section(const char *name) {
    const char *best = NULL;
    int best_d = INT32_MAX;
    char section[KEY_MAX];
    for (int i = 0; i < N_KEYS; i++) {
        snprintf(section, sizeof section, "%.*s", section_len(KEYS[i].name), KEYS[i].name);
        if (!is_base_section(section)) continue;
        int d = edit_distance(name, section);
        if (d < best_d) {
            best_d = d;
            best = KEYS[i].name;
        }
    }
    return best && close_enough(best_d, name) ? best : NULL;
}

static void format_value(const ds_config_key *k, double si, char *buf, size_t size) {
    if (k->type == DS_KEY_NUMBER && ds_unit_format(si, k->unit, buf, size, NULL) == DS_OK) return;
    snprintf(buf, size, "%g", si);
}

/* "> 0 s", ">= 0 mm", "between 1 and 64", "> 0 deg and < 90 deg"; "" if any */
static void range_text(const ds_config_key *k, char *buf, size_t size) {
    const ds_range *r = &k->range;
    char lo[64], hi[64];
    format_value(k, r->lo, lo, sizeof lo);
    format_value(k, r->hi, hi, sizeof hi);
    const char *lo_op = r->lo_kind == DS_BOUND_OPEN ? ">" : ">=";
    const char *hi_op = r->hi_kind == DS_BOUND_OPEN ? "<" : "<=";
    if (r->lo_kind == DS_BOUND_CLOSED && r->hi_kind == DS_BOUND_CLOSED)
        snprintf(buf, size, "between %s and %s", lo, hi);
    else if (r->lo_kind != DS_BOUND_NONE && r->hi_kind != DS_BOUND_NONE)
        snprintf(buf, size, "%s %s and %s %s", lo_op, lo, hi_op, hi);
    else if (r->lo_kind != DS_BOUND_NONE)
        snprintf(buf, size, "%s %s", lo_op, lo);
    else if (r->hi_kind != DS_BOUND_NONE)
        snprintf(buf, size, "%s %s", hi_op, hi);
    else
        snprintf(buf, size, "%s", "");
}

static int in_range(const ds_range *r, double v) {
    if (r->lo_kind == DS_BOUND_OPEN && !(v > r->lo)) return 0;
    if (r->lo_kind == DS_BOUND_CLOSED && !(v >= r->lo)) return 0;
    if (r->hi_kind == DS_BOUND_OPEN && !(v < r->hi)) return 0;
    if (r->hi_kind == DS_BOUND_CLOSED && !(v <= r->hi)) return 0;
    return 1;
}

/* "0.16 m" for "e.g." hints: the resolved default in the display unit */
static const char *example_value(const ds_config_key *k, char *buf, size_t size) {
    ds_scenario d;
    ds_scenario_defaults(&d);
    ds_params_resolve(&d.phys);
    double v;
    memcpy(&v, (const char *)&d + k->offset, sizeof v);
    format_value(k, v, buf, size);
    return buf;
}

static void format_where(char *buf, size_t size, const char *file, int line) {
    if (line > 0)
        snprintf(buf, size, "%.300s:%d", file, line);
    else
        snprintf(buf, size, "%.300s", file);
}

/* ---- values ---------------------------------------------------------- */

static int lower_equal(const char *a, const char *b) {
    for (; *a && *b; a++, b++) {
        char x = (*a >= 'A' && *a <= 'Z') ? (char)(*a - 'A' + 'a') : *a;
        if (x != *b) return 0;
    }
    return *a == *b;
}

static int parse_boolean(const char *v, int *out) {
    static const char *const YES[] = {"on", "true", "yes", "1"};
    static const char *const NO[] = {"off", "false", "no", "0"};
    for (int i = 0; i < 4; i++) {
        if (lower_equal(v, YES[i])) return *out = 1, 1;
        if (lower_equal(v, NO[i])) return *out = 0, 1;
    }
    return 0;
}

/* Whole numbers of at most 9 digits, so the value always fits an int. */
static int parse_integer(const char *v, int *out) {
    const char *p = v;
    int sign = 1;
    if (*p == '+' || *p == '-') sign = *p++ == '-' ? -1 : 1;
    int n = 0, digits = 0;
    for (; *p >= '0' && *p <= '9'; p++, digits++) {
        if (digits == 9) return 0;
        n = n * 10 + (*p - '0');
    }
    if (digits == 0 || *p) return 0;
    *out = sign * n;
    return 1;
}

static int parse_number(const ds_config_key *k, const char *v, const char *loc, double *out,
                        ds_error *err) {
    ds_quantity q;
    ds_error e;
    char example[64], need[64], got[64];
    if (ds_quantity_parse(v, &q, &e) != DS_OK)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: %s: %s", loc, k->name, e.message);
    const char *unit = v + q.unit_at;
    int dimensionless = ds_dim_equal(k->dim, (ds_dim)DS_DIM_NONE);
    if (dimensionless && !ds_dim_equal(q.dim, k->dim))
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: '%.40s' is %s, %s is dimensionless: write the number alone, "
                            "e.g. %s",
                            loc, unit, ds_dim_describe(q.dim, got, sizeof got), k->name,
                            example_value(k, example, sizeof example));
    if (!dimensionless && !q.has_unit)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: %s needs a unit of %s, e.g. %s", loc, k->name,
                            ds_dim_name(k->dim, need, sizeof need),
                            example_value(k, example, sizeof example));
    if (!ds_dim_equal(q.dim, k->dim))
        return ds_error_set(err, DS_ERR_CONFIG, "%s: '%.40s' is %s, %s needs %s, e.g. %s", loc,
                            unit, ds_dim_describe(q.dim, got, sizeof got), k->name,
                            ds_dim_describe(k->dim, need, sizeof need),
                            example_value(k, example, sizeof example));
    if (!in_range(&k->range, q.value)) {
        char range[160], is[64];
        range_text(k, range, sizeof range);
        format_value(k, q.value, is, sizeof is);
        return ds_error_set(err, DS_ERR_RANGE, "%s: %s must be %s (is %s)", loc, k->name, range,
                            is);
    }
    *out = q.value;
    return DS_OK;
}

static int enum_error(const ds_config_key *k, const char *v, const char *loc, ds_error *err) {
    char list[256] = "";
    const char *best = NULL;
    int best_d = INT32_MAX;
    size_t used = 0;
    for (int i = 0; k->choices[i]; i++) {
        int w = snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", k->choices[i]);
        if (w > 0 && (size_t)w < sizeof list - used) used += (size_t)w;
        int d = edit_distance(v, k->choices[i]);
        if (d < best_d) best_d = d, best = k->choices[i];
    }
    if (best && close_enough(best_d, v))
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: %s must be one of %s, got '%.40s'; did you "
                            "mean '%s'?",
                            loc, k->name, list, v, best);
    return ds_error_set(err, DS_ERR_CONFIG, "%s: %s must be one of %s, got '%.40s'", loc, k->name,
                        list, v);
}

int ds_config_parse_number(const ds_config_key *k, const char *text, const char *loc, double *si,
                           ds_error *err) {
    if (k->type == DS_KEY_NUMBER) return parse_number(k, text, loc, si, err);
    int n;
    if (k->type != DS_KEY_INTEGER)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: %s is not a number", loc, k->name);
    if (!parse_integer(text, &n))
        return ds_error_set(err, DS_ERR_CONFIG, "%s: %s expects a whole number, got '%.40s'", loc,
                            k->name, text);
    if (!in_range(&k->range, n)) {
        char range[160];
        range_text(k, range, sizeof range);
        return ds_error_set(err, DS_ERR_RANGE, "%s: %s must be %s (is %d)", loc, k->name, range, n);
    }
    *si = n;
    return DS_OK;
}

void ds_config_override_si(const ds_config_key *k, double si, char *buf, size_t size) {
    char unit[64];
    ds_dim_si_unit(k->dim, unit, sizeof unit);
    if (k->type == DS_KEY_INTEGER)
        snprintf(buf, size, "%s=%.0f", k->name, si);
    else
        snprintf(buf, size, "%s=%.17g%s%s", k->name, si, unit[0] ? " " : "", unit);
}

/* Parses value for key k and stores it into s. */
static int store_value(const ds_config_key *k, const char *v, int quoted, const char *loc,
                       ds_scenario *s, ds_error *err) {
    char *field = (char *)s + k->offset;
    if (quoted && k->type != DS_KEY_STRING)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: %s takes a value without quotes", loc,
                            k->name);
    switch (k->type) {
    case DS_KEY_NUMBER: {
        double x = 0.0;
        int rc = parse_number(k, v, loc, &x, err);
        if (rc == DS_OK) memcpy(field, &x, sizeof x);
        return rc;
    }
    case DS_KEY_INTEGER: {
        int n;
        if (!parse_integer(v, &n))
            return ds_error_set(err, DS_ERR_CONFIG, "%s: %s expects a whole number, got '%.40s'",
                                loc, k->name, v);
        if (!in_range(&k->range, n)) {
            char range[160];
            range_text(k, range, sizeof range);
            return ds_error_set(err, DS_ERR_RANGE, "%s: %s must be %s (is %d)", loc, k->name, range,
                                n);
        }
        memcpy(field, &n, sizeof n);
        return DS_OK;
    }
    case DS_KEY_BOOLEAN: {
        int b;
        if (!parse_boolean(v, &b))
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: %s expects on/off (or true/false, yes/no, 1/0), got '%.40s'",
                                loc, k->name, v);
        memcpy(field, &b, sizeof b);
        return DS_OK;
    }
    case DS_KEY_ENUM:
        for (int i = 0; k->choices[i]; i++)
            if (strcmp(v, k->choices[i]) == 0) {
                memcpy(field, &i, sizeof i);
                return DS_OK;
            }
        return enum_error(k, v, loc, err);
    case DS_KEY_STRING: {
        size_t n = strlen(v);
        if (n >= k->size)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: %s is longer than %zu bytes", loc, k->name,
                                k->size - 1);
        memcpy(field, v, n + 1);
        return DS_OK;
    }
    }
    return ds_error_set(err, DS_ERR_INTERNAL, "%s: %s has no type", loc, k->name);
}

/* ---- resolution state ------------------------------------------------ */

/* Where a key got its value: file NULL for the default. */
typedef struct origin {
    const char *file;
    int line; /* 0 for --set */
    int seq;  /* order of application: later wins */
} origin;

typedef struct state {
    ds_scenario s;
    origin set[N_KEYS];
    int seq;
    const char *fallback_file; /* where to report what no key explains */
    int fallback_line;
} state;

static int set_key(state *st, const ds_config_key *k, const char *value, int quoted,
                   const char *file, int line, ds_error *err) {
    char loc[LOC_MAX];
    format_where(loc, sizeof loc, file, line);
    int rc = store_value(k, value, quoted, loc, &st->s, err);
    if (rc == DS_OK) st->set[k - KEYS] = (origin){file, line, ++st->seq};
    return rc;
}

struct ds_config {
    ds_ini *ini;
    int n_scenarios;
    const ds_ini_section **scenarios;
};

static int unknown_key(const char *loc, const char *name, const char *written, ds_error *err) {
    const char *near = nearest_key(name);
    if (near)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: unknown key '%.80s'; did you mean '%s'?", loc,
                            written, near);
    return ds_error_set(err, DS_ERR_CONFIG, "%s: unknown key '%.80s'", loc, written);
}

/* In [scenario NAME], "description" stands for scenario.description and a
 * key without a section is a mistake worth explaining. */
static int scenario_key(const char *file, const ds_ini_entry *e, const ds_config_key **out,
                        ds_error *err) {
    char loc[LOC_MAX];
    format_where(loc, sizeof loc, file, e->line);
    if (strcmp(e->key, "description") == 0) {
        *out = ds_config_find_key("scenario.description");
        return DS_OK;
    }
    if (!strchr(e->key, '.')) {
        for (int i = 0; i < N_KEYS; i++)
            if (strcmp(strchr(KEYS[i].name, '.') + 1, e->key) == 0)
                return ds_error_set(err, DS_ERR_CONFIG,
                                    "%s: a scenario key names its section: did you mean '%s'?", loc,
                                    KEYS[i].name);
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: unknown key '%.80s': a scenario key is written section.key, "
                            "e.g. drive.rotary_speed = 120 rpm",
                            loc, e->key);
    }
    *out = ds_config_find_key(e->key);
    return *out ? DS_OK : unknown_key(loc, e->key, e->key, err);
}

static int base_key(const char *file, const ds_ini_section *sec, const ds_ini_entry *e,
                    const ds_config_key **out, ds_error *err) {
    char name[KEY_MAX], loc[LOC_MAX];
    int n = snprintf(name, sizeof name, "%s.%s", sec->name, e->key);
    *out = n > 0 && (size_t)n < sizeof name ? ds_config_find_key(name) : NULL;
    if (*out) return DS_OK;
    format_where(loc, sizeof loc, file, e->line);
    return unknown_key(loc, name, name, err);
}

static int apply_section(state *st, const char *file, const ds_ini_section *sec, ds_error *err) {
    int scenario = sec->arg != NULL;
    for (int i = 0; i < sec->n_entries; i++) {
        const ds_ini_entry *e = &sec->entries[i];
        const ds_config_key *k;
        int rc = scenario ? scenario_key(file, e, &k, err) : base_key(file, sec, e, &k, err);
        if (rc == DS_OK) rc = set_key(st, k, e->value, e->quoted, file, e->line, err);
        if (rc != DS_OK) return rc;
    }
    return DS_OK;
}

static int check_header(const char *file, const ds_ini_section *sec, ds_error *err) {
    char loc[LOC_MAX];
    format_where(loc, sizeof loc, file, sec->line);
    if (strcmp(sec->name, "map") == 0) { /* checked by ds_config_map once all is loaded */
        if (!sec->arg)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: a map needs a name: [map NAME]", loc);
        if (strlen(sec->arg) >= sizeof((ds_map_spec *)0)->name)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: map name longer than %zu characters", loc,
                                sizeof((ds_map_spec *)0)->name - 1);
        return DS_OK;
    }
    int is_scenario = strcmp(sec->name, SCENARIO) == 0;
    if (is_scenario && !sec->arg)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: a scenario needs a name: [scenario NAME]",
                            loc);
    if (is_scenario && strlen(sec->arg) >= sizeof((ds_scenario *)0)->name)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: scenario name longer than %zu characters", loc,
                            sizeof((ds_scenario *)0)->name - 1);
    if (is_scenario) return DS_OK;
    if (!is_base_section(sec->name)) {
        const char *near = nearest_section(sec->name);
        char list[256];
        list_sections(list, sizeof list);
        if (near)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: unknown section [%.40s]; did you mean "
                                "[%.*s]?",
                                loc, sec->name, section_len(near), near);
        return ds_error_set(err, DS_ERR_CONFIG, "%s: unknown section [%.40s]; the sections are %s",
                            loc, sec->name, list);
    }
    if (sec->arg)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: [%s %.40s]: only [scenario NAME] headers take a name", loc,
                            sec->name, sec->arg);
    return DS_OK;
}

/* ---- loading --------------------------------------------------------- */

void ds_config_free(ds_config *cfg) {
    if (!cfg) return;
    ds_ini_free(cfg->ini);
    free(cfg->scenarios);
    free(cfg);
}

static int load_ini(ds_ini *ini, ds_config **out, ds_error *err) {
    ds_config *cfg = calloc(1, sizeof *cfg);
    if (cfg) cfg->scenarios = malloc((size_t)ini->n_sections * sizeof *cfg->scenarios);
    if (!cfg || !cfg->scenarios) {
        free(cfg);
        ds_ini_free(ini);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", ini->name);
    }
    cfg->ini = ini;
    /* every value is checked now, so a typo in a scenario not run today
     * still fails today */
    state *scratch = malloc(sizeof *scratch);
    int rc = scratch ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", ini->name);
    for (int i = 0; rc == DS_OK && i < ini->n_sections; i++) {
        const ds_ini_section *sec = &ini->sections[i];
        rc = check_header(ini->name, sec, err);
        if (rc != DS_OK) break;
        if (strcmp(sec->name, "map") == 0) continue;
        ds_scenario_defaults(&scratch->s);
        scratch->seq = 0;
        rc = apply_section(scratch, ini->name, sec, err);
        if (sec->arg) cfg->scenarios[cfg->n_scenarios++] = sec;
    }
    free(scratch);
    /* every map too, now that the scenarios they name are known */
    ds_map_spec *map = rc == DS_OK ? malloc(sizeof *map) : NULL;
    if (rc == DS_OK && !map) rc = ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", ini->name);
    for (int i = 0; rc == DS_OK && i < ds_config_map_count(cfg); i++)
        rc = ds_config_map(cfg, ds_config_map_name(cfg, i), map, err);
    free(map);
    if (rc != DS_OK) {
        ds_config_free(cfg);
        return rc;
    }
    *out = cfg;
    return DS_OK;
}

int ds_config_load_memory(const char *text, size_t len, const char *name, ds_config **out,
                          ds_error *err) {
    *out = NULL;
    ds_ini *ini;
    int rc = ds_ini_parse(text, len, name, DS_INI_MAX_BYTES, &ini, err);
    return rc == DS_OK ? load_ini(ini, out, err) : rc;
}

int ds_config_load(const char *path, ds_config **out, ds_error *err) {
    *out = NULL;
    ds_ini *ini;
    int rc = ds_ini_load(path, DS_INI_MAX_BYTES, &ini, err);
    return rc == DS_OK ? load_ini(ini, out, err) : rc;
}

const ds_ini *ds_config_ini(const ds_config *cfg) { return cfg->ini; }

int ds_config_scenario_count(const ds_config *cfg) { return cfg->n_scenarios; }

const char *ds_config_scenario_name(const ds_config *cfg, int i) {
    return i >= 0 && i < cfg->n_scenarios ? cfg->scenarios[i]->arg : NULL;
}

/* ---- resolving ------------------------------------------------------- */

static int unknown_scenario(const ds_config *cfg, const char *name, ds_error *err) {
    if (cfg->n_scenarios == 0)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%.300s: unknown scenario '%.64s'; the file defines no scenarios",
                            cfg->ini->name, name);
    char list[512];
    size_t used = 0;
    list[0] = '\0';
    for (int i = 0; i < cfg->n_scenarios; i++) {
        const char *s = cfg->scenarios[i]->arg;
        /* keep room for ", ..." */
        if (used + strlen(s) + 8 > sizeof list) {
            snprintf(list + used, sizeof list - used, ", ...");
            break;
        }
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", s);
    }
    return ds_error_set(err, DS_ERR_CONFIG,
                        "%.300s: unknown scenario '%.64s'; the file defines: %s", cfg->ini->name,
                        name, list);
}

static const char SET[] = "--set";

static int apply_override(state *st, const char *text, ds_error *err) {
    const char *eq = strchr(text, '=');
    const char *k0 = text, *k1 = eq ? eq : text;
    while (*k0 == ' ' || *k0 == '\t') k0++;
    while (k1 > k0 && (k1[-1] == ' ' || k1[-1] == '\t')) k1--;
    size_t klen = (size_t)(k1 - k0);
    if (!eq || klen == 0 || klen >= KEY_MAX || !memchr(k0, '.', klen))
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: malformed override '%.80s': expected section.key=value, e.g. "
                            "run.duration=600 s",
                            SET, text);
    for (const char *c = text; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7F)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: control character in override '%.80s'",
                                SET, text);
    char key[KEY_MAX];
    memcpy(key, k0, klen);
    key[klen] = '\0';
    const ds_config_key *k = ds_config_find_key(key);
    if (!k) return unknown_key(SET, key, key, err);
    const char *v = eq + 1;
    while (*v == ' ' || *v == '\t') v++;
    size_t vlen = strlen(v);
    while (vlen && (v[vlen - 1] == ' ' || v[vlen - 1] == '\t')) vlen--;
    /* a string may be quoted, as in the file: section.key="a b" */
    const int quoted = vlen >= 2 && v[0] == '"' && v[vlen - 1] == '"';
    if (quoted) {
        v++;
        vlen -= 2;
    }
    char *value = malloc(vlen + 1);
    if (!value) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", SET);
    memcpy(value, v, vlen);
    value[vlen] = '\0';
    int rc = set_key(st, k, value, quoted, SET, 0, err);
    free(value);
    return rc;
}

static int apply_all(const ds_config *cfg, const char *scenario, const char *const *overrides,
                     int n_overrides, state *st, ds_error *err) {
    ds_scenario_defaults(&st->s);
    memset(st->set, 0, sizeof st->set);
    st->seq = 0;
    st->fallback_file = cfg->ini->name;
    st->fallback_line = 0;
    const ds_ini_section *chosen = NULL;
    if (scenario) {
        for (int i = 0; i < cfg->n_scenarios && !chosen; i++)
            if (strcmp(cfg->scenarios[i]->arg, scenario) == 0) chosen = cfg->scenarios[i];
        if (!chosen) return unknown_scenario(cfg, scenario, err);
    }
    const ds_ini *ini = cfg->ini;
    for (int i = 0; i < ini->n_sections; i++) {
        if (ini->sections[i].arg) continue;
        int rc = apply_section(st, ini->name, &ini->sections[i], err);
        if (rc != DS_OK) return rc;
    }
    if (chosen) {
        /* the name fits: check_header refused longer ones */
        snprintf(st->s.name, sizeof st->s.name, "%s", chosen->arg);
        st->fallback_line = chosen->line;
        int rc = apply_section(st, ini->name, chosen, err);
        if (rc != DS_OK) return rc;
    }
    for (int i = 0; i < n_overrides; i++) {
        int rc = apply_override(st, overrides[i], err);
        if (rc != DS_OK) return rc;
    }
    return DS_OK;
}

int ds_config_apply(const ds_config *cfg, const char *scenario, const char *const *overrides,
                    int n_overrides, ds_scenario *out, ds_error *err) {
    state *st = malloc(sizeof *st);
    if (!st) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", cfg->ini->name);
    int rc = apply_all(cfg, scenario, overrides, n_overrides, st, err);
    if (rc == DS_OK) *out = st->s;
    free(st);
    return rc;
}

/* Location of the most recent of the given keys (up to three, NULL ends the
 * list early) that the user set, else the scenario header (or the file);
 * then the scenario's name, since a base line or --set applies to every
 * scenario: "paper.ini:12: scenario bm_120". */
static void blame(const state *st, const char *a, const char *b, const char *c, char *loc,
                  size_t size) {
    const origin *best = NULL;
    const char *names[3] = {a, b, c};
    for (int i = 0; i < 3; i++) {
        const ds_config_key *k = names[i] ? ds_config_find_key(names[i]) : NULL;
        const origin *o = k ? &st->set[k - KEYS] : NULL;
        if (o && o->file && (!best || o->seq > best->seq)) best = o;
    }
    if (best)
        format_where(loc, size, best->file, best->line);
    else
        format_where(loc, size, st->fallback_file, st->fallback_line);
    size_t used = strlen(loc);
    if (st->s.name[0] && used + 1 < size)
        snprintf(loc + used, size - used, ": scenario %s", st->s.name);
}

static double get_double(const state *st, const char *name) {
    double v;
    memcpy(&v, (const char *)&st->s + ds_config_find_key(name)->offset, sizeof v);
    return v;
}

static int check_radii(const state *st, const char *inner, const char *outer, ds_error *err) {
    double ri = get_double(st, inner), ro = get_double(st, outer);
    if (ri < ro) return DS_OK;
    char loc[LOC_MAX], a[64], b[64];
    blame(st, inner, outer, NULL, loc, sizeof loc);
    format_value(ds_config_find_key(inner), ri, a, sizeof a);
    format_value(ds_config_find_key(outer), ro, b, sizeof b);
    return ds_error_set(err, DS_ERR_RANGE, "%s: %s (%s) must be smaller than %s (%s)", loc, inner,
                        a, outer, b);
}

static int check_cross(const state *st, ds_error *err) {
    const ds_run_settings *r = &st->s.run;
    int rc = check_radii(st, "string.drillpipe_inner_radius", "string.drillpipe_outer_radius", err);
    if (rc == DS_OK)
        rc = check_radii(st, "string.heavy_inner_radius", "string.heavy_outer_radius", err);
    if (rc == DS_OK && r->model == DS_MODEL_TOOL)
        rc = check_radii(st, "tool.inner_radius", "tool.outer_radius", err);
    if (rc != DS_OK) return rc;
    char loc[LOC_MAX];
    if (!(r->average_from < r->duration)) {
        blame(st, "run.average_from", "run.duration", NULL, loc, sizeof loc);
        return ds_error_set(err, DS_ERR_RANGE,
                            "%s: run.average_from (%g s) must be before the end of the run "
                            "(run.duration = %g s)",
                            loc, r->average_from, r->duration);
    }
    double steps = r->duration / r->step;
    if (steps > DS_CONFIG_MAX_STEPS) {
        blame(st, "run.step", "run.duration", NULL, loc, sizeof loc);
        return ds_error_set(err, DS_ERR_RANGE,
                            "%s: run.duration / run.step is %.3g integration steps, above the "
                            "limit of %g: use a larger run.step or a shorter run.duration",
                            loc, steps, DS_CONFIG_MAX_STEPS);
    }
    double samples = r->sample_rate * r->duration;
    if (samples > DS_CONFIG_MAX_SAMPLES) {
        blame(st, "run.sample_rate", "run.duration", NULL, loc, sizeof loc);
        return ds_error_set(err, DS_ERR_RANGE,
                            "%s: run.sample_rate * run.duration is %.3g samples, above the limit "
                            "of %g: lower run.sample_rate",
                            loc, samples, DS_CONFIG_MAX_SAMPLES);
    }
    const ds_report_settings *rs = &st->s.report;
    if (!(rs->sweep_to > rs->sweep_from)) {
        char a[64], b[64];
        blame(st, "report.sweep_from", "report.sweep_to", NULL, loc, sizeof loc);
        format_value(ds_config_find_key("report.sweep_from"), rs->sweep_from, a, sizeof a);
        format_value(ds_config_find_key("report.sweep_to"), rs->sweep_to, b, sizeof b);
        return ds_error_set(err, DS_ERR_RANGE,
                            "%s: report.sweep_to (%s) must be above report.sweep_from (%s)", loc, b,
                            a);
    }
    const ds_animation_settings *an = &st->s.animation;
    const double to = an->to < 0 ? r->duration : an->to;
    if (!(an->from <= to)) {
        blame(st, "animation.from", "animation.to", an->to < 0 ? "run.duration" : NULL, loc,
              sizeof loc);
        return ds_error_set(err, DS_ERR_RANGE,
                            "%s: animation.from (%g s) must not be after animation.to (%g s%s)",
                            loc, an->from, to, an->to < 0 ? ", the end of the run" : "");
    }
    /* H.264 in yuv420p, what a browser and the printed ffmpeg command play,
     * halves both sides: an odd one cannot be encoded */
    static const char *const SIDES[2] = {"animation.width", "animation.height"};
    const int side[2] = {an->width, an->height};
    for (int k = 0; k < 2; k++)
        if (side[k] % 2) {
            blame(st, SIDES[k], NULL, NULL, loc, sizeof loc);
            return ds_error_set(err, DS_ERR_RANGE,
                                "%s: %s must be even (is %d): video encoders (H.264, yuv420p) "
                                "need even frame sizes; use %d",
                                loc, SIDES[k], side[k], side[k] + 1);
        }
    return DS_OK;
}

int ds_config_resolve(const ds_config *cfg, const char *scenario, const char *const *overrides,
                      int n_overrides, ds_scenario *out, ds_error *err) {
    state *st = malloc(sizeof *st);
    if (!st) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", cfg->ini->name);
    int rc = apply_all(cfg, scenario, overrides, n_overrides, st, err);
    if (rc == DS_OK) {
        ds_params_resolve(&st->s.phys);
        rc = check_cross(st, err);
    }
    ds_error e;
    if (rc == DS_OK && (rc = ds_params_check(&st->s.phys, &st->s.run, &e)) != DS_OK) {
        /* ds_params_check names the key first: blame the line that set it,
         * or the last of the keys its check also depends on */
        char name[KEY_MAX], loc[LOC_MAX];
        size_t n = strspn(e.message, "abcdefghijklmnopqrstuvwxyz_.");
        snprintf(name, sizeof name, "%.*s", (int)(n < KEY_MAX ? n : KEY_MAX - 1), e.message);
        if (strcmp(name, "run.step") == 0)
            blame(st, name, "drive.rotary_speed", "bit.blades", loc, sizeof loc);
        else if (strcmp(name, "initial.bit_speed") == 0)
            blame(st, name, "drive.rotary_speed", NULL, loc, sizeof loc);
        else
            blame(st, name, NULL, NULL, loc, sizeof loc);
        ds_error_set(err, rc, "%s: %s", loc, e.message);
    }
    if (rc == DS_OK) *out = st->s;
    free(st);
    return rc;
}

/* ---- documentation --------------------------------------------------- */

static void type_text(const ds_config_key *k, char *buf, size_t size) {
    char dim[64];
    switch (k->type) {
    case DS_KEY_NUMBER:
        if (k->unit[0])
            snprintf(buf, size, "%s [%s]", ds_dim_name(k->dim, dim, sizeof dim), k->unit);
        else
            snprintf(buf, size, "number");
        return;
    case DS_KEY_INTEGER: snprintf(buf, size, "integer"); return;
    case DS_KEY_BOOLEAN: snprintf(buf, size, "on/off"); return;
    case DS_KEY_ENUM: {
        size_t used = 0;
        buf[0] = '\0';
        for (int i = 0; k->choices[i] && used < size; i++) {
            int w = snprintf(buf + used, size - used, "%s%s", i ? "|" : "", k->choices[i]);
            if (w < 0) break;
            used += (size_t)w;
        }
        return;
    }
    case DS_KEY_STRING: snprintf(buf, size, "string"); return;
    }
}

static void default_text(const ds_config_key *k, const ds_scenario *d, char *buf, size_t size) {
    const char *field = (const char *)d + k->offset;
    double x;
    int n;
    switch (k->type) {
    case DS_KEY_NUMBER:
        memcpy(&x, field, sizeof x);
        if (isnan(x))
            snprintf(buf, size, "derived from the geometry");
        else
            format_value(k, x, buf, size);
        return;
    case DS_KEY_INTEGER:
        memcpy(&n, field, sizeof n);
        snprintf(buf, size, "%d", n);
        return;
    case DS_KEY_BOOLEAN:
        memcpy(&n, field, sizeof n);
        snprintf(buf, size, "%s", n ? "on" : "off");
        return;
    case DS_KEY_ENUM:
        memcpy(&n, field, sizeof n);
        snprintf(buf, size, "%s", k->choices[n]);
        return;
    case DS_KEY_STRING: snprintf(buf, size, "\"%s\"", field); return;
    }
}

void ds_config_print_keys(FILE *out) {
    ds_scenario d;
    ds_scenario_defaults(&d);
    fprintf(out, "Configuration keys.  Dimensional values need a unit (0.16 m, 50 rpm, "
                 "20 ft/hr); [scenario NAME]\nsections override them as section.key = value; "
                 "--set section.key=value comes last.\n");
    for (int i = 0; i < N_KEYS; i++) {
        const ds_config_key *k = &KEYS[i];
        int n = section_len(k->name);
        if (i == 0 || section_len(KEYS[i - 1].name) != n ||
            strncmp(KEYS[i - 1].name, k->name, (size_t)n) != 0) {
            if (strncmp(k->name, SCENARIO, (size_t)n) == 0)
                fprintf(out, "\n[scenario NAME]\n");
            else
                fprintf(out, "\n[%.*s]\n", n, k->name);
        }
        char type[96], def[96], range[160];
        type_text(k, type, sizeof type);
        default_text(k, &d, def, sizeof def);
        range_text(k, range, sizeof range);
        fprintf(out, "  %-32s %-30s default %s%s%s\n      %s\n", k->name, type, def,
                range[0] ? ", " : "", range, k->help);
    }
}
