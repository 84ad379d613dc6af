/* Minimal test harness.  A test program is a set of named cases:
 * DS_RUN(fn) runs the case fn (a void function), DS_CASE("name") names the
 * checks that follow in place.  CHECK records a failure with file:line and
 * the case's name and goes on; ds_test_finish() prints one line per case
 * that failed and "N passed, N failed", and returns the exit status. */
#ifndef DS_TEST_H
#define DS_TEST_H
#include <math.h>
#include <stdio.h>
#include <string.h>

enum { DS_TEST_MAX_FAILED_CASES = 64 };
static int ds_test_passed, ds_test_failed;
static const char *ds_test_case = "main";
static const char *ds_test_failed_cases[DS_TEST_MAX_FAILED_CASES];
static int ds_test_n_failed_cases;

static inline void ds_test_fail_case(void) {
    for (int i = 0; i < ds_test_n_failed_cases; i++)
        if (strcmp(ds_test_failed_cases[i], ds_test_case) == 0) return;
    if (ds_test_n_failed_cases < DS_TEST_MAX_FAILED_CASES)
        ds_test_failed_cases[ds_test_n_failed_cases++] = ds_test_case;
}

#define DS_CASE(name) (ds_test_case = (name))

#define DS_RUN(fn)                                                                                 \
    do {                                                                                           \
        ds_test_case = #fn;                                                                        \
        fn();                                                                                      \
        ds_test_case = "main";                                                                     \
    } while (0)

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        if (cond) {                                                                                \
            ds_test_passed++;                                                                      \
        } else {                                                                                   \
            ds_test_failed++;                                                                      \
            ds_test_fail_case();                                                                   \
            fprintf(stderr, "%s:%d: [%s] check failed: %s\n", __FILE__, __LINE__, ds_test_case,    \
                    #cond);                                                                        \
        }                                                                                          \
    } while (0)

/* |a - b| <= tol, printing both values when it fails */
#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double ds_a_ = (double)(a), ds_b_ = (double)(b), ds_t_ = (double)(tol);                    \
        if (fabs(ds_a_ - ds_b_) <= ds_t_) {                                                        \
            ds_test_passed++;                                                                      \
        } else {                                                                                   \
            ds_test_failed++;                                                                      \
            ds_test_fail_case();                                                                   \
            fprintf(stderr, "%s:%d: [%s] check failed: %s = %.17g, %s = %.17g, tolerance %.3g\n",  \
                    __FILE__, __LINE__, ds_test_case, #a, ds_a_, #b, ds_b_, ds_t_);                \
        }                                                                                          \
    } while (0)

static inline int ds_test_finish(void) {
    for (int i = 0; i < ds_test_n_failed_cases; i++)
        printf("FAILED case: %s\n", ds_test_failed_cases[i]);
    printf("%d passed, %d failed\n", ds_test_passed, ds_test_failed);
    return ds_test_failed == 0 && ds_test_passed > 0 ? 0 : 1;
}
#endif
