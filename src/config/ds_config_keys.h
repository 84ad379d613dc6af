/* ds_config_keys: the configuration's key table (name, type, unit, range,
 * target, help), from which the parser, `drillscope keys` and the
 * documentation are generated.  Internal to drillscope: programs embedding
 * the library configure it through ds_config.h. */
#ifndef DS_CONFIG_KEYS_H
#define DS_CONFIG_KEYS_H

#include <stddef.h>

#include "drillscope/ds_config.h"
#include "ds_ini.h"
#include "ds_units.h"

typedef enum ds_key_type {
    DS_KEY_NUMBER,  /* double with a dimension (or dimensionless) */
    DS_KEY_INTEGER, /* int */
    DS_KEY_BOOLEAN, /* int 0/1: on/off, true/false, yes/no, 1/0 */
    DS_KEY_ENUM,    /* int (or an int-sized enum): index into choices */
    DS_KEY_STRING   /* char[size] */
} ds_key_type;

typedef enum ds_bound { DS_BOUND_NONE, DS_BOUND_OPEN, DS_BOUND_CLOSED } ds_bound;

typedef struct ds_range {
    ds_bound lo_kind;
    double lo; /* SI */
    ds_bound hi_kind;
    double hi;
} ds_range;

typedef struct ds_config_key {
    const char *name; /* "section.key" */
    ds_key_type type;
    ds_dim dim;                 /* numbers */
    const char *unit;           /* numbers: display unit, "" when dimensionless */
    ds_range range;             /* numbers and integers */
    const char *const *choices; /* enums: names in value order, NULL-terminated */
    size_t offset;              /* target: offsetof(ds_scenario, ...) */
    size_t size;                /* strings: capacity including the terminator */
    const char *help;           /* one line */
} ds_config_key;

/* The key table (static, never NULL for 0 <= i < count). */
int ds_config_key_count(void);
const ds_config_key *ds_config_key_at(int i);
/* Looks up "section.key"; NULL if unknown. */
const ds_config_key *ds_config_find_key(const char *name);

/* The configuration's parsed file (for the [map NAME] sections). */
const ds_ini *ds_config_ini(const ds_config *cfg);

/* Parses a value for a number or integer key as a configuration line would
 * ("50 rpm", "6"): unit, dimension and range checked, SI out.  loc starts
 * the error message ("file:line" or "--x"). */
int ds_config_parse_number(const ds_config_key *k, const char *text, const char *loc, double *si,
                           ds_error *err);

/* The override "section.key=VALUE UNIT" that sets key k to si exactly
 * (%.17g in SI base units, which read back to the same double). */
void ds_config_override_si(const ds_config_key *k, double si, char *buf, size_t size);

#endif
