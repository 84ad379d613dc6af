/* bench_util: what the render benchmarks share: a millisecond clock and a
 * median of timings (robust against a busy, shared machine). */
#ifndef DS_RENDER_BENCH_UTIL_H
#define DS_RENDER_BENCH_UTIL_H

#include <stdlib.h>

#include "ds_clock.h"

static inline double ds_bench_now_ms(void) { return 1e3 * ds_clock_seconds(); }

static inline int ds_bench_cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of n timings (sorts them in place). */
static inline double ds_bench_median(double *t, int n) {
    qsort(t, (size_t)n, sizeof *t, ds_bench_cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

#endif
