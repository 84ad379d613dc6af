/* ds_units: values with units as a drilling engineer writes them.
 *
 * "60 MPa", "12.25 in", "50 rpm", "20 ft/hr", "273.9 N m/rad", "853.6 kg m^2":
 * a number, then a unit expression made of atoms (m, kN, lbf, rev, ...)
 * separated by spaces, '*' or '.', with integer powers written '^' (m^2,
 * s^-1) and at most one '/' after which every atom is in the denominator
 * ("N s/m", "1/s").  Values are converted to SI.  Angles are a dimension of
 * their own, so torque (N m) and torsional stiffness (N m/rad) differ and
 * rpm is an angular velocity, not a frequency. */
#ifndef DS_UNITS_H
#define DS_UNITS_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Exponents of kg, m, s and rad. */
typedef struct ds_dim {
    int kg, m, s, rad;
} ds_dim;

/* Brace initialisers for the dimensions the configuration uses; write
 * (ds_dim)DS_DIM_LENGTH in an expression. */
#define DS_DIM_NONE                                                                                \
    { 0, 0, 0, 0 }
#define DS_DIM_LENGTH                                                                              \
    { 0, 1, 0, 0 }
#define DS_DIM_MASS                                                                                \
    { 1, 0, 0, 0 }
#define DS_DIM_TIME                                                                                \
    { 0, 0, 1, 0 }
#define DS_DIM_ANGLE                                                                               \
    { 0, 0, 0, 1 }
#define DS_DIM_VELOCITY                                                                            \
    { 0, 1, -1, 0 }
#define DS_DIM_ANGULAR_VELOCITY                                                                    \
    { 0, 0, -1, 1 }
#define DS_DIM_FREQUENCY                                                                           \
    { 0, 0, -1, 0 }
#define DS_DIM_FORCE                                                                               \
    { 1, 1, -2, 0 }
#define DS_DIM_PRESSURE                                                                            \
    { 1, -1, -2, 0 }
#define DS_DIM_DENSITY                                                                             \
    { 1, -3, 0, 0 }
#define DS_DIM_INERTIA                                                                             \
    { 1, 2, 0, 0 }
#define DS_DIM_TORQUE                                                                              \
    { 1, 2, -2, 0 }
#define DS_DIM_TORSIONAL_STIFFNESS                                                                 \
    { 1, 2, -2, -1 }
#define DS_DIM_STIFFNESS                                                                           \
    { 1, 0, -2, 0 }
#define DS_DIM_DAMPING                                                                             \
    { 1, 0, -1, 0 }

typedef struct ds_quantity {
    double value; /* in SI */
    ds_dim dim;
    int has_unit;   /* 0: a bare number (dim is dimensionless) */
    size_t unit_at; /* offset of the unit expression in the parsed text */
} ds_quantity;

/* Parses a unit expression: value_in_unit * *factor is the SI value.
 * DS_ERR_CONFIG with a message without location ("unknown unit 'mpa'; did
 * you mean 'MPa'?") otherwise. */
int ds_unit_parse(const char *unit, double *factor, ds_dim *dim, ds_error *err);

/* Parses "number [unit]" ("0.16 m", "1.2mm", "6").  DS_ERR_CONFIG on a
 * missing or non-finite number or a bad unit. */
int ds_quantity_parse(const char *text, ds_quantity *q, ds_error *err);

int ds_dim_equal(ds_dim a, ds_dim b);

/* Writes the dimension's name ("length", "angular velocity") or, for one
 * without a name, its exponents ("kg m^2 s^-3") into buf; returns buf. */
const char *ds_dim_name(ds_dim d, char *buf, size_t size);

/* The dimension's SI unit in base units, as the unit parser reads it
 * ("m s^-1", "kg m^2 s^-2 rad^-1"; "" when dimensionless); returns buf. */
const char *ds_dim_si_unit(ds_dim d, char *buf, size_t size);

/* As ds_dim_name with an article for messages: "a length", "an angle",
 * "dimensionless", "kg m^2 s^-3". */
const char *ds_dim_describe(ds_dim d, char *buf, size_t size);

/* Writes an SI value in the display unit, "%g unit" ("20 ft/hr"; a bare
 * number when unit is ""); DS_ERR_CONFIG if unit does not parse. */
int ds_unit_format(double value_si, const char *unit, char *buf, size_t size, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
