/* ds_units: unit-expression parser, SI conversion, dimension names. */
#include "ds_units.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "ds_constants.h"

typedef struct unit_atom {
    const char *name;
    double factor; /* SI value of one unit */
    ds_dim dim;
} unit_atom;

/* Case matters: mm is not Mm, MPa is not mPa. */
static const unit_atom ATOMS[] = {
    {"m", 1.0, DS_DIM_LENGTH},
    {"mm", 1e-3, DS_DIM_LENGTH},
    {"cm", 1e-2, DS_DIM_LENGTH},
    {"km", 1e3, DS_DIM_LENGTH},
    {"in", 0.0254, DS_DIM_LENGTH},
    {"ft", DS_M_PER_FT, DS_DIM_LENGTH},
    {"kg", 1.0, DS_DIM_MASS},
    {"g", 1e-3, DS_DIM_MASS},
    {"t", 1e3, DS_DIM_MASS},
    {"lb", 0.45359237, DS_DIM_MASS},
    {"s", 1.0, DS_DIM_TIME},
    {"ms", 1e-3, DS_DIM_TIME},
    {"min", 60.0, DS_DIM_TIME},
    {"h", 3600.0, DS_DIM_TIME},
    {"hr", 3600.0, DS_DIM_TIME},
    {"N", 1.0, DS_DIM_FORCE},
    {"kN", 1e3, DS_DIM_FORCE},
    {"MN", 1e6, DS_DIM_FORCE},
    {"lbf", 4.4482216152605, DS_DIM_FORCE},
    {"klbf", 4448.2216152605, DS_DIM_FORCE},
    {"Pa", 1.0, DS_DIM_PRESSURE},
    {"kPa", 1e3, DS_DIM_PRESSURE},
    {"MPa", 1e6, DS_DIM_PRESSURE},
    {"GPa", 1e9, DS_DIM_PRESSURE},
    {"psi", 6894.757293168361, DS_DIM_PRESSURE},
    {"ksi", 6894757.293168361, DS_DIM_PRESSURE},
    {"bar", 1e5, DS_DIM_PRESSURE},
    {"rad", 1.0, DS_DIM_ANGLE},
    {"deg", DS_PI / 180.0, DS_DIM_ANGLE},
    {"rev", DS_TWO_PI, DS_DIM_ANGLE},
    {"rpm", DS_RAD_S_PER_RPM, DS_DIM_ANGULAR_VELOCITY},
    {"Hz", 1.0, DS_DIM_FREQUENCY},
    {"J", 1.0, DS_DIM_TORQUE},
};
enum { N_ATOMS = sizeof ATOMS / sizeof ATOMS[0] };

/* Atom names are short; anything longer is not worth echoing in full. */
enum { ATOM_NAME_MAX = 16, POWER_MAX = 12 };

static int is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
static int is_digit(char c) { return c >= '0' && c <= '9'; }
static int is_space(char c) { return c == ' ' || c == '\t'; }
static char lower(char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

static const unit_atom *find_atom(const char *name, size_t len, int fold_case) {
    for (int i = 0; i < N_ATOMS; i++) {
        const char *a = ATOMS[i].name;
        if (strlen(a) != len) continue;
        size_t k = 0;
        while (k < len && (fold_case ? lower(a[k]) == lower(name[k]) : a[k] == name[k])) k++;
        if (k == len) return &ATOMS[i];
    }
    return NULL;
}

static ds_dim dim_add(ds_dim a, ds_dim b, int times) {
    return (ds_dim){a.kg + times * b.kg, a.m + times * b.m, a.s + times * b.s,
                    a.rad + times * b.rad};
}

int ds_unit_parse(const char *unit, double *factor, ds_dim *dim, ds_error *err) {
    double f = 1.0;
    ds_dim d = DS_DIM_NONE;
    int denominator = 0, atoms = 0, need_atom = 0;
    const char *p = unit;
    while (*p) {
        if (is_space(*p)) {
            p++;
            continue;
        }
        if (*p == '/') {
            if (denominator)
                return ds_error_set(err, DS_ERR_CONFIG, "only one '/' is allowed in unit '%s'",
                                    unit);
            denominator = 1;
            need_atom = 1;
            p++;
            continue;
        }
        if (*p == '*' || *p == '.') {
            if (atoms == 0 || need_atom)
                return ds_error_set(err, DS_ERR_CONFIG, "misplaced '*' or '.' in unit '%s'", unit);
            need_atom = 1;
            p++;
            continue;
        }
        if (*p == '1' && atoms == 0 && !denominator) { /* the numerator of "1/s" */
            const char *q = p + 1;
            while (is_space(*q)) q++;
            if (*q == '/') {
                p = q;
                continue;
            }
        }
        if (!is_alpha(*p))
            return ds_error_set(err, DS_ERR_CONFIG, "unexpected character '%c' in unit '%s'",
                                (*p > ' ' && *p < 127) ? *p : '?', unit);
        const char *start = p;
        while (is_alpha(*p)) p++;
        size_t len = (size_t)(p - start);
        if (is_digit(*p)) { /* "m2", "s-1" are common slips for m^2 */
            const char *end = p;
            while (is_digit(*end)) end++;
            int shown = (int)(end - start) > ATOM_NAME_MAX ? ATOM_NAME_MAX : (int)(end - start);
            return ds_error_set(err, DS_ERR_CONFIG,
                                "unknown unit '%.*s'; write powers with '^', e.g. m^2", shown,
                                start);
        }
        const unit_atom *atom = find_atom(start, len, 0);
        if (!atom) {
            int shown = len > ATOM_NAME_MAX ? ATOM_NAME_MAX : (int)len;
            const unit_atom *near = find_atom(start, len, 1);
            if (near)
                return ds_error_set(err, DS_ERR_CONFIG, "unknown unit '%.*s'; did you mean '%s'?",
                                    shown, start, near->name);
            return ds_error_set(err, DS_ERR_CONFIG,
                                "unknown unit '%.*s' (known: m mm cm km in ft, kg g t lb, s ms "
                                "min h hr, N kN MN lbf klbf, Pa kPa MPa GPa psi ksi bar, rad deg "
                                "rev rpm, Hz, J)",
                                shown, start);
        }
        int power = 1;
        if (*p == '^') {
            p++;
            int sign = 1;
            if (*p == '-' || *p == '+') sign = (*p++ == '-') ? -1 : 1;
            if (!is_digit(*p))
                return ds_error_set(err, DS_ERR_CONFIG,
                                    "'^' needs an integer power in unit '%s', e.g. m^2", unit);
            power = 0;
            while (is_digit(*p)) {
                power = power * 10 + (*p++ - '0');
                if (power > POWER_MAX)
                    return ds_error_set(err, DS_ERR_CONFIG, "power too large in unit '%s'", unit);
            }
            if (power == 0) return ds_error_set(err, DS_ERR_CONFIG, "power ^0 in unit '%s'", unit);
            power *= sign;
        }
        if (denominator) power = -power;
        d = dim_add(d, atom->dim, power);
        /* integer power by repeated product: exact for the decimal prefixes */
        for (int k = 0; k < abs(power); k++) f = power > 0 ? f * atom->factor : f / atom->factor;
        atoms++;
        need_atom = 0;
    }
    if (need_atom)
        return ds_error_set(err, DS_ERR_CONFIG, "unit '%s' ends with '/', '*' or '.'", unit);
    if (!(f > 0.0) || !isfinite(f))
        return ds_error_set(err, DS_ERR_CONFIG, "unit '%s' is out of range", unit);
    *factor = f;
    *dim = d;
    return DS_OK;
}

/* Longest number worth writing; more digits than this is a typo. */
enum { NUMBER_MAX = 64 };

static int word_is(const char *p, const char *word) {
    size_t n = strlen(word), k = 0;
    while (k < n && lower(p[k]) == word[k]) k++;
    return k == n && !is_alpha(p[k]);
}

int ds_quantity_parse(const char *text, ds_quantity *q, ds_error *err) {
    const char *p = text;
    while (is_space(*p)) p++;
    const char *start = p;
    if (*p == '+' || *p == '-') p++;
    if (word_is(p, "nan") || word_is(p, "inf") || word_is(p, "infinity"))
        return ds_error_set(err, DS_ERR_CONFIG, "'%s' is not a finite number", text);
    /* scanned by hand: strtod would also take hex, "inf" and "nan" */
    const char *digits = p;
    while (is_digit(*p)) p++;
    size_t int_digits = (size_t)(p - digits);
    size_t frac_digits = 0;
    if (*p == '.') {
        const char *f = ++p;
        while (is_digit(*p)) p++;
        frac_digits = (size_t)(p - f);
    }
    if (int_digits + frac_digits == 0)
        return ds_error_set(err, DS_ERR_CONFIG, "expected a number, got '%s'", text);
    if ((*p == 'e' || *p == 'E')) {
        const char *e = p + 1;
        if (*e == '+' || *e == '-') e++;
        if (is_digit(*e)) {
            while (is_digit(*e)) e++;
            p = e;
        }
    }
    size_t len = (size_t)(p - start);
    if (len >= NUMBER_MAX)
        return ds_error_set(err, DS_ERR_CONFIG, "number too long in '%.20s...'", text);
    char number[NUMBER_MAX];
    memcpy(number, start, len);
    number[len] = '\0';
    double value = strtod(number, NULL);
    if (!isfinite(value))
        return ds_error_set(err, DS_ERR_CONFIG, "'%s' is not a finite number", number);
    if (*p == ',' && is_digit(p[1]))
        return ds_error_set(err, DS_ERR_CONFIG, "unexpected ',' in '%s'; write decimals with '.'",
                            text);
    while (is_space(*p)) p++;
    q->value = value;
    q->dim = (ds_dim)DS_DIM_NONE;
    q->has_unit = *p != '\0';
    q->unit_at = (size_t)(p - text);
    if (!q->has_unit) return DS_OK;
    double factor;
    int rc = ds_unit_parse(p, &factor, &q->dim, err);
    if (rc != DS_OK) return rc;
    q->value = value * factor;
    if (!isfinite(q->value))
        return ds_error_set(err, DS_ERR_CONFIG, "'%s' is too large to represent", text);
    return DS_OK;
}

int ds_dim_equal(ds_dim a, ds_dim b) {
    return a.kg == b.kg && a.m == b.m && a.s == b.s && a.rad == b.rad;
}

typedef struct named_dim {
    ds_dim dim;
    const char *name;
} named_dim;

static const named_dim NAMES[] = {
    {DS_DIM_NONE, "dimensionless"},
    {DS_DIM_LENGTH, "length"},
    {DS_DIM_MASS, "mass"},
    {DS_DIM_TIME, "time"},
    {DS_DIM_ANGLE, "angle"},
    {{0, 2, 0, 0}, "area"},
    {{0, 3, 0, 0}, "volume"},
    {DS_DIM_VELOCITY, "velocity"},
    {{0, 1, -2, 0}, "acceleration"},
    {DS_DIM_ANGULAR_VELOCITY, "angular velocity"},
    {{0, 0, -2, 1}, "angular acceleration"},
    {DS_DIM_FREQUENCY, "frequency"},
    {DS_DIM_FORCE, "force"},
    {DS_DIM_PRESSURE, "pressure"},
    {DS_DIM_DENSITY, "density"},
    {DS_DIM_INERTIA, "moment of inertia"},
    {DS_DIM_TORQUE, "torque or energy"},
    {DS_DIM_TORSIONAL_STIFFNESS, "torsional stiffness"},
    {DS_DIM_STIFFNESS, "axial stiffness"},
    {DS_DIM_DAMPING, "axial damping"},
    {{1, 2, -1, -1}, "torsional damping"},
};

static const char *known_name(ds_dim d) {
    for (size_t i = 0; i < sizeof NAMES / sizeof NAMES[0]; i++)
        if (ds_dim_equal(NAMES[i].dim, d)) return NAMES[i].name;
    return NULL;
}

const char *ds_dim_name(ds_dim d, char *buf, size_t size) {
    if (size == 0) return buf;
    const char *name = known_name(d);
    if (name) {
        snprintf(buf, size, "%s", name);
        return buf;
    }
    return ds_dim_si_unit(d, buf, size);
}

const char *ds_dim_si_unit(ds_dim d, char *buf, size_t size) {
    if (size == 0) return buf;
    const int exps[4] = {d.kg, d.m, d.s, d.rad};
    static const char *const base[4] = {"kg", "m", "s", "rad"};
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < 4 && used < size; i++) {
        if (exps[i] == 0) continue;
        int n = exps[i] == 1 ? snprintf(buf + used, size - used, "%s%s", used ? " " : "", base[i])
                             : snprintf(buf + used, size - used, "%s%s^%d", used ? " " : "",
                                        base[i], exps[i]);
        if (n < 0) break;
        used += (size_t)n;
    }
    return buf;
}

const char *ds_dim_describe(ds_dim d, char *buf, size_t size) {
    const char *name = known_name(d);
    if (!name || ds_dim_equal(d, (ds_dim)DS_DIM_NONE)) return ds_dim_name(d, buf, size);
    int vowel = strchr("aeiou", name[0]) != NULL;
    if (size) snprintf(buf, size, "%s %s", vowel ? "an" : "a", name);
    return buf;
}

int ds_unit_format(double value_si, const char *unit, char *buf, size_t size, ds_error *err) {
    if (unit[0] == '\0') {
        snprintf(buf, size, "%g", value_si);
        return DS_OK;
    }
    double factor;
    ds_dim dim;
    int rc = ds_unit_parse(unit, &factor, &dim, err);
    if (rc != DS_OK) return rc;
    snprintf(buf, size, "%g %s", value_si / factor, unit);
    return DS_OK;
}
