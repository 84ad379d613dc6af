/* ds_map_spec: map sections and axis specifications (see the header). */
#include "ds_map_spec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_constants.h"
#include "ds_ini.h"
#include "ds_units.h"

static const struct {
    const char *name;
    int compares, gain, linear;
} METRICS[DS_MAP_METRIC_COUNT] = {
    [DS_MAP_WOB] = {"wob_mean_kN", 0, 0, 0},
    [DS_MAP_EFFICIENCY] = {"efficiency", 0, 0, 0},
    [DS_MAP_EFFICIENCY_TA] = {"efficiency_time_averaged_doc", 0, 0, 0},
    [DS_MAP_MSE] = {"mse_MPa", 0, 0, 0},
    [DS_MAP_AXIAL_STICK] = {"axial_stick_fraction", 0, 0, 0},
    [DS_MAP_TORSIONAL_STICK] = {"torsional_stick_fraction", 0, 0, 0},
    [DS_MAP_VELOCITY_MAX] = {"bit_velocity_max_mm_per_s", 0, 0, 0},
    [DS_MAP_SEVERITY] = {"stick_slip_severity", 0, 0, 0},
    [DS_MAP_ROP_AT_WOB] = {"rop_at_wob_ft_per_hr", 0, 0, 0},
    [DS_MAP_GROWTH] = {"growth_rate_per_s", 0, 0, 1},
    [DS_MAP_UNSTABLE] = {"unstable_count", 0, 0, 1},
    [DS_MAP_EFFICIENCY_GAIN] = {"efficiency_gain", 1, 1, 0},
    [DS_MAP_EFFICIENCY_GAIN_TA] = {"efficiency_gain_time_averaged_doc", 1, 1, 0},
    [DS_MAP_WOB_REDUCTION] = {"wob_reduction_kN", 1, 0, 0},
    [DS_MAP_ROP_GAIN] = {"rop_gain", 1, 1, 0},
};

const char *ds_map_metric_name(ds_map_metric m) {
    return m >= 0 && m < DS_MAP_METRIC_COUNT ? METRICS[m].name : "unknown";
}
int ds_map_metric_compares(ds_map_metric m) { return METRICS[m].compares; }
int ds_map_metric_is_gain(ds_map_metric m) { return METRICS[m].gain; }
int ds_map_metric_linear(ds_map_metric m) { return METRICS[m].linear; }

static const char TARGET_WOB[] = "target_wob";

double ds_map_axis_value(const ds_map_axis *a, int i) {
    const double t = a->n > 1 ? (double)i / (double)(a->n - 1) : 0.0;
    double v = a->log ? a->lo * pow(a->hi / a->lo, t) : a->lo + (a->hi - a->lo) * t;
    if (i == a->n - 1) v = a->hi; /* the end exactly as written */
    if (a->k && a->k->type == DS_KEY_INTEGER) v = floor(v + 0.5);
    return v;
}

double ds_map_axis_display(const ds_map_axis *a, double si) {
    double factor = 1.0;
    ds_dim dim;
    if (a->unit[0] && ds_unit_parse(a->unit, &factor, &dim, NULL) != DS_OK) factor = 1.0;
    return si / factor;
}

void ds_map_spec_defaults(ds_map_spec *s) {
    memset(s, 0, sizeof *s);
    s->models = DS_MAP_BENCHMARK | DS_MAP_TOOL;
    s->n_metrics = 1;
    s->metrics[0] = DS_MAP_EFFICIENCY_GAIN;
    s->target_wob = (double)NAN;
    ds_map_parse_axis("drive.rop=4..60 ft/hr:15", "default", &s->rop_sweep, NULL);
    s->width = 1280;
    s->height = 720;
    s->early_stop_tolerance = 0.01;
    s->early_stop_min_window = 40.0;
    s->warm_start_transient = 50.0;
}

/* yes/no, on/off, true/false, 1/0 */
static int parse_yes_no(const char *v, int *out) {
    static const char *const YES[] = {"yes", "on", "true", "1"}, *const NO[] = {"no", "off",
                                                                                "false", "0"};
    for (int i = 0; i < 4; i++) {
        if (strcmp(v, YES[i]) == 0) return *out = 1, 1;
        if (strcmp(v, NO[i]) == 0) return *out = 0, 1;
    }
    return 0;
}

int ds_map_parse_approximation(const char *key, const char *value, const char *where,
                               ds_map_spec *s, int *rc, ds_error *err) {
    int *flag = strcmp(key, "early_stop") == 0   ? &s->early_stop
                : strcmp(key, "warm_start") == 0 ? &s->warm_start
                                                 : NULL;
    double *seconds = strcmp(key, "early_stop_min_window") == 0  ? &s->early_stop_min_window
                      : strcmp(key, "warm_start_transient") == 0 ? &s->warm_start_transient
                                                                 : NULL;
    const int tolerance = strcmp(key, "early_stop_tolerance") == 0;
    if (!flag && !seconds && !tolerance) return 0;
    *rc = DS_OK;
    if (flag) {
        if (!parse_yes_no(value, flag))
            *rc = ds_error_set(err, DS_ERR_CONFIG, "%s: %s expects yes or no, got '%.40s'", where,
                               key, value);
        return 1;
    }
    ds_quantity q;
    ds_error qe;
    if (ds_quantity_parse(value, &q, &qe) != DS_OK) {
        *rc = ds_error_set(err, DS_ERR_CONFIG, "%s: %s: %s", where, key, qe.message);
        return 1;
    }
    if (tolerance) {
        if (q.has_unit || !(q.value > 0.0 && q.value < 1.0))
            *rc = ds_error_set(err, DS_ERR_RANGE,
                               "%s: early_stop_tolerance is a fraction between 0 and 1 without "
                               "a unit (0.01 for 1 %%), got '%.40s'",
                               where, value);
        else
            s->early_stop_tolerance = q.value;
        return 1;
    }
    if (!q.has_unit || !ds_dim_equal(q.dim, (ds_dim)DS_DIM_TIME) || !(q.value >= 0.0))
        *rc = ds_error_set(err, DS_ERR_RANGE,
                           "%s: %s is a time, at least 0 s (e.g. 40 s), got '%.40s'", where, key,
                           value);
    else
        *seconds = q.value;
    return 1;
}

/* Splits a list at any of seps into at most max words of size bytes each,
 * trimmed, empty ones dropped; the count, or -1 when there are more or one
 * is too long. */
static int words(const char *text, const char *seps, char *out, size_t size, int max) {
    int n = 0;
    for (const char *p = text; *p;) {
        const size_t len = strcspn(p, seps);
        const char *a = p, *b = p + len;
        while (a < b && (*a == ' ' || *a == '\t')) a++;
        while (b > a && (b[-1] == ' ' || b[-1] == '\t')) b--;
        if (b > a) {
            if (n >= max || (size_t)(b - a) >= size) return -1;
            snprintf(out + (size_t)n * size, size, "%.*s", (int)(b - a), a);
            n++;
        }
        p += len;
        if (*p) p++;
    }
    return n;
}

/* Trims blanks in place; returns the start. */
static char *trim(char *s) {
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
    return s;
}

/* The unit part of a value text ("150 rpm" -> "rpm"), "" for a bare number. */
static const char *unit_of(const char *text) {
    ds_quantity q;
    if (ds_quantity_parse(text, &q, NULL) != DS_OK || !q.has_unit) return "";
    return text + q.unit_at;
}

int ds_map_parse_axis(const char *text, const char *where, ds_map_axis *out, ds_error *err) {
    memset(out, 0, sizeof *out);
    char buf[256];
    if (strlen(text) >= sizeof buf)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: axis specification too long", where);
    snprintf(buf, sizeof buf, "%s", text);
    char *eq = strchr(buf, '=');
    char *dots = eq ? strstr(eq, "..") : NULL;
    char *colon = dots ? strchr(dots, ':') : NULL;
    if (!eq || !dots || !colon)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: '%.80s': an axis is KEY=LO..HI:N[:log], e.g. "
                            "drive.rotary_speed=30..150 rpm:25",
                            where, text);
    *eq = *dots = *colon = '\0';
    char *key = trim(buf), *lo_text = trim(eq + 1), *hi_text = trim(dots + 2);
    char *n_text = trim(colon + 1), *opt = strchr(n_text, ':');
    if (opt) {
        *opt++ = '\0';
        opt = trim(opt);
        n_text = trim(n_text);
        if (strcmp(opt, "log") != 0)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: '%.80s': after the point count only ':log' may follow, got "
                                "':%.20s'",
                                where, text, opt);
        out->log = 1;
    }
    snprintf(out->key, sizeof out->key, "%s", key);
    char *end;
    long n = strtol(n_text, &end, 10);
    if (!*n_text || *end || n < 2 || n > DS_MAP_MAX_POINTS)
        return ds_error_set(err, DS_ERR_RANGE,
                            "%s: %s: the point count must be 2 to %d, got '%.20s'", where, key,
                            DS_MAP_MAX_POINTS, n_text);
    out->n = (int)n;
    /* "30..150 rpm": a unit written once applies to both ends */
    const char *hi_unit = unit_of(hi_text);
    char lo_full[96], loc[160];
    if (*unit_of(lo_text) == '\0' && hi_unit[0])
        snprintf(lo_full, sizeof lo_full, "%s %s", lo_text, hi_unit);
    else
        snprintf(lo_full, sizeof lo_full, "%s", lo_text);
    snprintf(loc, sizeof loc, "%s: axis %s", where, key);
    if (strcmp(key, TARGET_WOB) == 0) {
        const ds_config_key *wob = ds_config_find_key("report.target_wob");
        int rc = ds_config_parse_number(wob, lo_full, loc, &out->lo, err);
        if (rc == DS_OK) rc = ds_config_parse_number(wob, hi_text, loc, &out->hi, err);
        if (rc != DS_OK) return rc;
        snprintf(out->unit, sizeof out->unit, "%s", hi_unit[0] ? hi_unit : wob->unit);
    } else {
        out->k = ds_config_find_key(key);
        if (!out->k)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: unknown key '%.60s' for an axis (any number of `drillscope "
                                "keys`, or target_wob)",
                                where, key);
        if (out->k->type != DS_KEY_NUMBER && out->k->type != DS_KEY_INTEGER)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: %s is not a number: it cannot be an axis",
                                where, key);
        int rc = ds_config_parse_number(out->k, lo_full, loc, &out->lo, err);
        if (rc == DS_OK) rc = ds_config_parse_number(out->k, hi_text, loc, &out->hi, err);
        if (rc != DS_OK) return rc;
        snprintf(out->unit, sizeof out->unit, "%s", hi_unit[0] ? hi_unit : out->k->unit);
    }
    if (!(out->hi > out->lo))
        return ds_error_set(err, DS_ERR_RANGE, "%s: %s: the range must increase (LO < HI)", where,
                            key);
    if (out->log && !(out->lo > 0.0))
        return ds_error_set(err, DS_ERR_RANGE, "%s: %s: a log axis needs LO > 0", where, key);
    return DS_OK;
}

int ds_map_parse_metric(const char *name, const char *where, ds_map_metric *out, ds_error *err) {
    for (int m = 0; m < DS_MAP_METRIC_COUNT; m++)
        if (strcmp(name, METRICS[m].name) == 0) {
            *out = (ds_map_metric)m;
            return DS_OK;
        }
    char list[1024];
    size_t at = 0;
    for (int m = 0; m < DS_MAP_METRIC_COUNT && at < sizeof list; m++)
        at += (size_t)snprintf(list + at, sizeof list - at, "%s%s", m ? ", " : "", METRICS[m].name);
    return ds_error_set(err, DS_ERR_CONFIG, "%s: unknown metric '%.60s'; the metrics are %s", where,
                        name, list);
}

int ds_map_parse_models(const char *text, const char *where, int *out, ds_error *err) {
    *out = 0;
    char names[4][32];
    const int n = words(text, ", \t", &names[0][0], sizeof names[0], 4);
    if (n < 0)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: models are benchmark and tool, got '%.40s'",
                            where, text);
    for (int i = 0; i < n; i++) {
        const char *tok = names[i];
        if (strcmp(tok, "benchmark") == 0)
            *out |= DS_MAP_BENCHMARK;
        else if (strcmp(tok, "tool") == 0)
            *out |= DS_MAP_TOOL;
        else
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: unknown model '%.40s'; the models are benchmark and tool",
                                where, tok);
    }
    if (!*out)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: no model given (benchmark, tool)", where);
    return DS_OK;
}

static int has_scenario(const ds_config *cfg, const char *name) {
    for (int i = 0; i < ds_config_scenario_count(cfg); i++)
        if (strcmp(ds_config_scenario_name(cfg, i), name) == 0) return 1;
    return 0;
}

int ds_map_spec_check(const ds_map_spec *s, const ds_config *cfg, const char *where,
                      ds_error *err) {
    if (!s->scenario[0])
        return ds_error_set(err, DS_ERR_CONFIG, "%s: a map needs a base scenario (scenario = NAME)",
                            where);
    if (!has_scenario(cfg, s->scenario))
        return ds_error_set(err, DS_ERR_CONFIG, "%s: unknown scenario '%.60s'", where, s->scenario);
    for (int i = 0; i < s->n_marks; i++)
        if (!has_scenario(cfg, s->marks[i]))
            return ds_error_set(err, DS_ERR_CONFIG, "%s: marks: unknown scenario '%.60s'", where,
                                s->marks[i]);
    if (!s->x.n || !s->y.n)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: a map needs both axes (x = ..., y = ...)",
                            where);
    if (strcmp(s->x.key, s->y.key) == 0)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: both axes are %s", where, s->x.key);
    if ((long)s->x.n * s->y.n > DS_MAP_MAX_CELLS)
        return ds_error_set(err, DS_ERR_RANGE, "%s: %d x %d cells; at most %d", where, s->x.n,
                            s->y.n, DS_MAP_MAX_CELLS);
    const int target_axis = strcmp(s->x.key, TARGET_WOB) == 0 || strcmp(s->y.key, TARGET_WOB) == 0;
    for (int i = 0; i < s->n_metrics; i++) {
        const ds_map_metric m = s->metrics[i];
        if (ds_map_metric_compares(m) && s->models != (DS_MAP_BENCHMARK | DS_MAP_TOOL))
            return ds_error_set(err, DS_ERR_CONFIG, "%s: %s compares the models: it needs both",
                                where, ds_map_metric_name(m));
        if (target_axis && m != DS_MAP_ROP_AT_WOB && m != DS_MAP_ROP_GAIN)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: with a target_wob axis only rop_at_wob_ft_per_hr and "
                                "rop_gain can be shown, not %s",
                                where, ds_map_metric_name(m));
    }
    for (int i = 0; i < s->n_metrics; i++)
        if ((s->metrics[i] == DS_MAP_ROP_AT_WOB || s->metrics[i] == DS_MAP_ROP_GAIN) &&
            (strcmp(s->x.key, "drive.rop") == 0 || strcmp(s->y.key, "drive.rop") == 0))
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: %s reads V_0 off a sweep: drive.rop cannot be an axis too",
                                where, ds_map_metric_name(s->metrics[i]));
    return DS_OK;
}

/* ---- [map NAME] sections --------------------------------------------- */

static int next_map(const ds_ini *ini, int from) {
    for (int i = from; i < ini->n_sections; i++)
        if (strcmp(ini->sections[i].name, "map") == 0) return i;
    return -1;
}

int ds_config_map_count(const ds_config *cfg) {
    const ds_ini *ini = ds_config_ini(cfg);
    int n = 0;
    for (int i = next_map(ini, 0); i >= 0; i = next_map(ini, i + 1)) n++;
    return n;
}

const char *ds_config_map_name(const ds_config *cfg, int k) {
    const ds_ini *ini = ds_config_ini(cfg);
    for (int i = next_map(ini, 0); i >= 0; i = next_map(ini, i + 1))
        if (k-- == 0) return ini->sections[i].arg;
    return NULL;
}

static int parse_entry(ds_map_spec *s, const ds_ini_entry *e, const char *loc, ds_error *err) {
    const char *k = e->key, *v = e->value;
    if (strcmp(k, "description") == 0) {
        if (strlen(v) >= sizeof s->description)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: description longer than %zu bytes", loc,
                                sizeof s->description - 1);
        snprintf(s->description, sizeof s->description, "%s", v);
        return DS_OK;
    }
    if (e->quoted)
        return ds_error_set(err, DS_ERR_CONFIG, "%s: %s takes a value without quotes", loc, k);
    if (strcmp(k, "scenario") == 0) {
        if (strlen(v) >= sizeof s->scenario)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: scenario name too long", loc);
        snprintf(s->scenario, sizeof s->scenario, "%s", v);
        return DS_OK;
    }
    if (strcmp(k, "x") == 0) return ds_map_parse_axis(v, loc, &s->x, err);
    if (strcmp(k, "y") == 0) return ds_map_parse_axis(v, loc, &s->y, err);
    if (strcmp(k, "models") == 0) return ds_map_parse_models(v, loc, &s->models, err);
    if (strcmp(k, "metrics") == 0) {
        char names[DS_MAP_MAX_METRICS][48];
        int n = words(v, ", \t", &names[0][0], sizeof names[0], DS_MAP_MAX_METRICS);
        if (n <= 0)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: metrics: give 1 to %d metric names", loc,
                                DS_MAP_MAX_METRICS);
        s->n_metrics = n;
        for (int i = 0; i < n; i++) {
            int rc = ds_map_parse_metric(names[i], loc, &s->metrics[i], err);
            if (rc != DS_OK) return rc;
        }
        return DS_OK;
    }
    if (strcmp(k, "target_wob") == 0)
        return ds_config_parse_number(ds_config_find_key("report.target_wob"), v, loc,
                                      &s->target_wob, err);
    if (strcmp(k, "rop_sweep") == 0) {
        char axis[160];
        snprintf(axis, sizeof axis, "drive.rop=%s", v);
        return ds_map_parse_axis(axis, loc, &s->rop_sweep, err);
    }
    if (strcmp(k, "set") == 0) {
        s->n_sets = words(v, ";", &s->sets[0][0], sizeof s->sets[0], DS_MAP_MAX_SETS);
        if (s->n_sets < 0)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: set: at most %d overrides of at most %zu bytes, separated "
                                "by ';'",
                                loc, DS_MAP_MAX_SETS, sizeof s->sets[0] - 1);
        return DS_OK;
    }
    if (strcmp(k, "marks") == 0) {
        s->n_marks = words(v, ", \t", &s->marks[0][0], sizeof s->marks[0], DS_MAP_MAX_MARKS);
        if (s->n_marks < 0)
            return ds_error_set(err, DS_ERR_CONFIG, "%s: marks: at most %d scenario names", loc,
                                DS_MAP_MAX_MARKS);
        return DS_OK;
    }
    int rc;
    if (ds_map_parse_approximation(k, v, loc, s, &rc, err)) return rc;
    if (strcmp(k, "size") == 0) {
        int w, h;
        char extra;
        if (sscanf(v, "%dx%d%c", &w, &h, &extra) != 2 || w < 480 || h < 270 || w > 8192 || h > 8192)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s: size must be WxH, 480x270 to 8192x8192, got '%.40s'", loc, v);
        s->width = w;
        s->height = h;
        return DS_OK;
    }
    return ds_error_set(
        err, DS_ERR_CONFIG,
        "%s: unknown key '%.60s' in a map; the keys are description, scenario, "
        "x, y, models, metrics, target_wob, rop_sweep, set, marks, size, early_stop, "
        "early_stop_tolerance, early_stop_min_window, warm_start, "
        "warm_start_transient",
        loc, k);
}

int ds_config_map(const ds_config *cfg, const char *name, ds_map_spec *out, ds_error *err) {
    const ds_ini *ini = ds_config_ini(cfg);
    const ds_ini_section *sec = NULL;
    for (int i = next_map(ini, 0); i >= 0 && !sec; i = next_map(ini, i + 1))
        if (ini->sections[i].arg && strcmp(ini->sections[i].arg, name) == 0)
            sec = &ini->sections[i];
    if (!sec) {
        char list[512] = "";
        size_t at = 0;
        for (int i = 0; i < ds_config_map_count(cfg) && at < sizeof list; i++)
            at += (size_t)snprintf(list + at, sizeof list - at, "%s%s", i ? ", " : "",
                                   ds_config_map_name(cfg, i));
        return ds_error_set(err, DS_ERR_CONFIG, "%.300s: no map '%.64s'; the file defines %s",
                            ini->name, name, at ? list : "none");
    }
    ds_map_spec_defaults(out);
    snprintf(out->name, sizeof out->name, "%s", name);
    char loc[400];
    for (int i = 0; i < sec->n_entries; i++) {
        snprintf(loc, sizeof loc, "%.300s:%d", ini->name, sec->entries[i].line);
        int rc = parse_entry(out, &sec->entries[i], loc, err);
        if (rc != DS_OK) return rc;
    }
    snprintf(loc, sizeof loc, "%.300s:%d: [map %.64s]", ini->name, sec->line, name);
    return ds_map_spec_check(out, cfg, loc, err);
}
