/* ds_units: conversions to SI, dimensions, names, formatting, errors. */
#include <string.h>

#include "ds_units.h"
#include "ds_test.h"

static const double PI = 3.14159265358979323846;

static ds_dim dim(int kg, int m, int s, int rad) { return (ds_dim){kg, m, s, rad}; }

/* text converts to si (relative tolerance 1e-12) with dimension d */
static void check_value(const char *text, double si, ds_dim d) {
    ds_quantity q;
    ds_error err;
    int rc = ds_quantity_parse(text, &q, &err);
    if (rc != DS_OK) fprintf(stderr, "'%s': %s\n", text, err.message);
    CHECK(rc == DS_OK);
    CHECK_NEAR(q.value, si, 1e-12 * fabs(si));
    CHECK(ds_dim_equal(q.dim, d));
    CHECK(q.has_unit == !ds_dim_equal(d, dim(0, 0, 0, 0)));
}

/* text fails with a message containing want */
static void check_error(const char *text, const char *want) {
    ds_quantity q;
    ds_error err;
    ds_error_clear(&err);
    int rc = ds_quantity_parse(text, &q, &err);
    CHECK(rc == DS_ERR_CONFIG);
    CHECK(err.code == DS_ERR_CONFIG);
    int found = strstr(err.message, want) != NULL;
    if (!found) fprintf(stderr, "'%s': got '%s', want '%s'\n", text, err.message, want);
    CHECK(found);
}

static void test_values(void) {
    const double lbf = 4.4482216152605;
    check_value("60 MPa", 60e6, (ds_dim)DS_DIM_PRESSURE);
    check_value("1.2 mm", 1.2e-3, (ds_dim)DS_DIM_LENGTH);
    check_value("1.2mm", 1.2e-3, (ds_dim)DS_DIM_LENGTH);
    check_value("9.5e5 N/m", 9.5e5, (ds_dim)DS_DIM_STIFFNESS);
    check_value("14.3e3 N s/m", 14.3e3, (ds_dim)DS_DIM_DAMPING);
    check_value("14.3e3 N*s/m", 14.3e3, (ds_dim)DS_DIM_DAMPING);
    check_value("14.3e3 N.s/m", 14.3e3, (ds_dim)DS_DIM_DAMPING);
    check_value("273.9 N m/rad", 273.9, (ds_dim)DS_DIM_TORSIONAL_STIFFNESS);
    check_value("853.6 kg m^2", 853.6, (ds_dim)DS_DIM_INERTIA);
    check_value("8000 kg/m^3", 8000.0, (ds_dim)DS_DIM_DENSITY);
    check_value("50 rpm", 50.0 * 2.0 * PI / 60.0, (ds_dim)DS_DIM_ANGULAR_VELOCITY);
    check_value("50 rev/min", 50.0 * 2.0 * PI / 60.0, (ds_dim)DS_DIM_ANGULAR_VELOCITY);
    check_value("5.2 rad/s", 5.2, (ds_dim)DS_DIM_ANGULAR_VELOCITY);
    check_value("20 ft/hr", 20.0 * 0.3048 / 3600.0, (ds_dim)DS_DIM_VELOCITY);
    check_value("6 m/h", 6.0 / 3600.0, (ds_dim)DS_DIM_VELOCITY);
    check_value("400 s", 400.0, (ds_dim)DS_DIM_TIME);
    check_value("2 ms", 2e-3, (ds_dim)DS_DIM_TIME);
    check_value("10 min", 600.0, (ds_dim)DS_DIM_TIME);
    check_value("100 Hz", 100.0, (ds_dim)DS_DIM_FREQUENCY);
    check_value("100 1/s", 100.0, (ds_dim)DS_DIM_FREQUENCY);
    check_value("45 deg", PI / 4.0, (ds_dim)DS_DIM_ANGLE);
    check_value("0.16 m", 0.16, (ds_dim)DS_DIM_LENGTH);
    check_value("12.25 in", 0.31115, (ds_dim)DS_DIM_LENGTH);
    check_value("3 cm", 0.03, (ds_dim)DS_DIM_LENGTH);
    check_value("8.0135 km", 8013.5, (ds_dim)DS_DIM_LENGTH);
    check_value("77 GPa", 77e9, (ds_dim)DS_DIM_PRESSURE);
    check_value("75 kN", 75e3, (ds_dim)DS_DIM_FORCE);
    check_value("1 MN", 1e6, (ds_dim)DS_DIM_FORCE);
    check_value("16.9 klbf", 16.9e3 * lbf, (ds_dim)DS_DIM_FORCE);
    check_value("5 kN m", 5e3, (ds_dim)DS_DIM_TORQUE);
    check_value("3 ft lbf", 3.0 * 0.3048 * lbf, (ds_dim)DS_DIM_TORQUE);
    check_value("2 J", 2.0, (ds_dim)DS_DIM_TORQUE);
    check_value("139 t", 139e3, (ds_dim)DS_DIM_MASS);
    check_value("1000 g", 1.0, (ds_dim)DS_DIM_MASS);
    check_value("1 lb", 0.45359237, (ds_dim)DS_DIM_MASS);
    check_value("1 psi", 6894.757293168361, (ds_dim)DS_DIM_PRESSURE);
    check_value("1 ksi", 6894757.293168361, (ds_dim)DS_DIM_PRESSURE);
    check_value("2 bar", 2e5, (ds_dim)DS_DIM_PRESSURE);
    check_value("3 kPa", 3e3, (ds_dim)DS_DIM_PRESSURE);
    check_value("1 m/s^2", 1.0, dim(0, 1, -2, 0));
    check_value("1 Pa", 1.0, (ds_dim)DS_DIM_PRESSURE);
    check_value("1 N/m^2", 1.0, (ds_dim)DS_DIM_PRESSURE);
    check_value("2 m^-1", 2.0, dim(0, -1, 0, 0));
    check_value("0.5 rev", PI, (ds_dim)DS_DIM_ANGLE);
    check_value("0.6", 0.6, dim(0, 0, 0, 0));
    check_value("-.5", -0.5, dim(0, 0, 0, 0));
    check_value("+5.", 5.0, dim(0, 0, 0, 0));
    check_value("  7  ", 7.0, dim(0, 0, 0, 0));
    check_value("1E3 mm", 1.0, (ds_dim)DS_DIM_LENGTH);
    check_value("1e+3 mm", 1.0, (ds_dim)DS_DIM_LENGTH);
}

static void test_unit_parse(void) {
    double f = 0.0;
    ds_dim d = dim(9, 9, 9, 9);
    ds_error err;
    CHECK(ds_unit_parse("kg m^2 s^-2", &f, &d, &err) == DS_OK);
    CHECK(ds_dim_equal(d, (ds_dim)DS_DIM_TORQUE));
    CHECK_NEAR(f, 1.0, 0.0);
    CHECK(ds_unit_parse("ft/hr", &f, &d, &err) == DS_OK);
    CHECK_NEAR(f, 0.3048 / 3600.0, 1e-20);
    CHECK(ds_dim_equal(d, (ds_dim)DS_DIM_VELOCITY));
    /* torque and torsional stiffness differ only by the angle */
    CHECK(ds_unit_parse("N m", &f, &d, &err) == DS_OK);
    CHECK(!ds_dim_equal(d, (ds_dim)DS_DIM_TORSIONAL_STIFFNESS));
    /* rpm is an angular velocity, Hz a frequency */
    ds_dim rpm, hz;
    CHECK(ds_unit_parse("rpm", &f, &rpm, &err) == DS_OK);
    CHECK(ds_unit_parse("Hz", &f, &hz, &err) == DS_OK);
    CHECK(!ds_dim_equal(rpm, hz));
    CHECK(ds_dim_equal(rpm, (ds_dim)DS_DIM_ANGULAR_VELOCITY));
}

static void test_errors(void) {
    check_error("60 mpa", "unknown unit 'mpa'; did you mean 'MPa'?");
    check_error("1 RPM", "did you mean 'rpm'?");
    check_error("1 furlong", "unknown unit 'furlong' (known: m mm");
    check_error("1 kg m2", "unknown unit 'm2'; write powers with '^', e.g. m^2");
    check_error("1 m^", "'^' needs an integer power");
    check_error("1 m^x", "'^' needs an integer power");
    check_error("1 m^0", "power ^0");
    check_error("1 m^99", "power too large");
    check_error("1 N/m/s", "only one '/' is allowed in unit 'N/m/s'");
    check_error("1 N/", "ends with '/'");
    check_error("1 N*", "ends with '/'");
    check_error("1 *N", "misplaced '*' or '.'");
    check_error("1 N**m", "misplaced '*' or '.'");
    check_error("1 m+s", "unexpected character '+' in unit 'm+s'");
    check_error("abc", "expected a number, got 'abc'");
    check_error("", "expected a number");
    check_error("- 5", "expected a number");
    check_error(". m", "expected a number");
    check_error("nan", "'nan' is not a finite number");
    check_error("-inf m", "not a finite number");
    check_error("Infinity", "not a finite number");
    check_error("1e999", "'1e999' is not a finite number");
    check_error("1e300 km^3", "too large to represent");
    check_error("0,16 m", "write decimals with '.'");
    check_error("0x10", "unknown unit 'x10'");
    check_error("1234567890123456789012345678901234567890123456789012345678901234567890",
                "number too long");
}

static void test_names(void) {
    char buf[64];
    CHECK(strcmp(ds_dim_name((ds_dim)DS_DIM_LENGTH, buf, sizeof buf), "length") == 0);
    CHECK(strcmp(ds_dim_name((ds_dim)DS_DIM_PRESSURE, buf, sizeof buf), "pressure") == 0);
    CHECK(strcmp(ds_dim_name((ds_dim)DS_DIM_ANGULAR_VELOCITY, buf, sizeof buf),
                 "angular velocity") == 0);
    CHECK(strcmp(ds_dim_name((ds_dim)DS_DIM_TORSIONAL_STIFFNESS, buf, sizeof buf),
                 "torsional stiffness") == 0);
    CHECK(strcmp(ds_dim_name(dim(1, 2, -3, 0), buf, sizeof buf), "kg m^2 s^-3") == 0);
    CHECK(strcmp(ds_dim_name(dim(0, 1, 0, 2), buf, sizeof buf), "m rad^2") == 0);
    CHECK(strcmp(ds_dim_describe((ds_dim)DS_DIM_PRESSURE, buf, sizeof buf), "a pressure") == 0);
    CHECK(strcmp(ds_dim_describe((ds_dim)DS_DIM_ANGLE, buf, sizeof buf), "an angle") == 0);
    CHECK(strcmp(ds_dim_describe((ds_dim)DS_DIM_ANGULAR_VELOCITY, buf, sizeof buf),
                 "an angular velocity") == 0);
    CHECK(strcmp(ds_dim_describe((ds_dim)DS_DIM_NONE, buf, sizeof buf), "dimensionless") == 0);
    CHECK(strcmp(ds_dim_describe(dim(1, 2, -3, 0), buf, sizeof buf), "kg m^2 s^-3") == 0);
    /* a short buffer is truncated, not overrun */
    char tiny[4];
    CHECK(strcmp(ds_dim_name(dim(1, 2, -3, 0), tiny, sizeof tiny), "kg ") == 0);
}

static void test_format(void) {
    char buf[64];
    ds_error err;
    CHECK(ds_unit_format(20.0 * 0.3048 / 3600.0, "ft/hr", buf, sizeof buf, &err) == DS_OK);
    CHECK(strcmp(buf, "20 ft/hr") == 0);
    CHECK(ds_unit_format(50.0 * 2.0 * PI / 60.0, "rpm", buf, sizeof buf, &err) == DS_OK);
    CHECK(strcmp(buf, "50 rpm") == 0);
    CHECK(ds_unit_format(2e-3, "ms", buf, sizeof buf, &err) == DS_OK);
    CHECK(strcmp(buf, "2 ms") == 0);
    CHECK(ds_unit_format(PI / 4.0, "deg", buf, sizeof buf, &err) == DS_OK);
    CHECK(strcmp(buf, "45 deg") == 0);
    CHECK(ds_unit_format(0.6, "", buf, sizeof buf, &err) == DS_OK);
    CHECK(strcmp(buf, "0.6") == 0);
    CHECK(ds_unit_format(1.0, "parsec", buf, sizeof buf, &err) == DS_ERR_CONFIG);
}

int main(void) {
    DS_RUN(test_values);
    DS_RUN(test_unit_parse);
    DS_RUN(test_errors);
    DS_RUN(test_names);
    DS_RUN(test_format);
    return ds_test_finish();
}
