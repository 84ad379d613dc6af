/* Minimal test harness: CHECK records a failure with file:line and goes on;
 * ds_test_finish() prints "N passed, N failed" and returns the exit status. */
#ifndef DS_TEST_H
#define DS_TEST_H
#include <math.h>
#include <stdio.h>

static int ds_test_passed, ds_test_failed;

#define CHECK(cond)                                                            \
    do {                                                                       \
        if (cond) {                                                            \
            ds_test_passed++;                                                  \
        } else {                                                               \
            ds_test_failed++;                                                  \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                      \
    } while (0)

/* |a - b| <= tol, printing both values when it fails */
#define CHECK_NEAR(a, b, tol)                                                  \
    do {                                                                       \
        double ds_a_ = (double)(a), ds_b_ = (double)(b), ds_t_ = (double)(tol);                        \
        if (fabs(ds_a_ - ds_b_) <= ds_t_) {                                    \
            ds_test_passed++;                                                  \
        } else {                                                               \
            ds_test_failed++;                                                  \
            fprintf(stderr, "%s:%d: check failed: %s = %.17g, %s = %.17g, tolerance %.3g\n", \
                    __FILE__, __LINE__, #a, ds_a_, #b, ds_b_, ds_t_);           \
        }                                                                      \
    } while (0)

static inline int ds_test_finish(void) {
    printf("%d passed, %d failed\n", ds_test_passed, ds_test_failed);
    return ds_test_failed == 0 && ds_test_passed > 0 ? 0 : 1;
}
#endif
