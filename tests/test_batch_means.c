/* The batch-means interval on processes whose answer is known: Student's t,
 * the coverage of the 95 % interval on correlated AR(1) noise (whose mean's
 * variance is known in closed form), its width against that variance, a
 * ratio estimator, a noisy limit cycle, and the check of the two halves. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ds_batch_means.h"
#include "ds_test.h"

/* xorshift64* and Box-Muller: a reproducible normal generator */
typedef struct rng {
    uint64_t s;
} rng;
static double uniform01(rng *r) {
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return (double)((r->s * UINT64_C(2685821657736338717)) >> 11) * 0x1.0p-53;
}
static double normal(rng *r) {
    double u = uniform01(r), v = uniform01(r);
    if (u < 1e-300) u = 1e-300;
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

enum { BATCHES = DS_BM_MAX_BATCHES, PER_BATCH = 64, N = BATCHES * PER_BATCH };

/* An AR(1) series x_t = phi x_{t-1} + e_t (unit innovations), started in
 * its stationary law, summed into BATCHES batches of PER_BATCH samples. */
static void ar1_batches(rng *r, double phi, double *x, double *y) {
    double v = normal(r) / sqrt(1.0 - phi * phi);
    for (int b = 0; b < BATCHES; b++) {
        x[b] = 0.0;
        y[b] = PER_BATCH;
        for (int k = 0; k < PER_BATCH; k++) {
            v = phi * v + normal(r);
            x[b] += v;
        }
    }
}

static void test_t_quantiles(void) {
    CHECK_NEAR(ds_bm_t975(1), 12.706, 1e-3);
    CHECK_NEAR(ds_bm_t975(7), 2.365, 1e-3);
    CHECK_NEAR(ds_bm_t975(30), 2.042, 1e-3);
    /* the expansion beyond the table: published values */
    CHECK_NEAR(ds_bm_t975(40), 2.0211, 2e-4);
    CHECK_NEAR(ds_bm_t975(60), 2.0003, 2e-4);
    CHECK_NEAR(ds_bm_t975(120), 1.9799, 2e-4);
    CHECK_NEAR(ds_bm_t975(100000), 1.95998, 2e-4);
    CHECK(isnan(ds_bm_t975(0)));
}

/* Coverage of the true mean 0 over many replicates, and the interval's
 * width against the exact standard deviation of an AR(1) mean. */
static void test_ar1_coverage(void) {
    const double phis[3] = {0.0, 0.9, 0.98};
    for (int k = 0; k < 3; k++) {
        const double phi = phis[k];
        rng r = {UINT64_C(0x9E3779B97F4A7C15) + (uint64_t)k};
        const int reps = 400;
        int covered = 0;
        double width = 0.0;
        double x[BATCHES], y[BATCHES];
        for (int i = 0; i < reps; i++) {
            ar1_batches(&r, phi, x, y);
            ds_bm_interval iv = ds_bm_ratio(x, y, BATCHES);
            covered += fabs(iv.estimate) <= iv.half_width;
            width += iv.half_width / reps;
        }
        /* var of the mean of N samples: sigma^2/(1-phi)^2 / N, to first
         * order in 1/N, with sigma = 1 */
        const double sd = 1.0 / ((1.0 - phi) * sqrt((double)N));
        const double coverage = (double)covered / reps;
        printf("AR(1) phi = %.2f: coverage %.3f, mean half-width %.4g, 1.96 sd = %.4g\n", phi,
               coverage, width, 1.96 * sd);
        /* binomial(400, 0.95) has sd 0.011: 0.91 is 3.6 sd below */
        CHECK(coverage >= 0.91 && coverage <= 0.99);
        CHECK(width > 0.8 * 1.96 * sd && width < 1.4 * 1.96 * sd);
    }
}

/* Strongly correlated batches are merged: with phi = 0.995 (correlation
 * time ~200 samples, 3 batches) the estimator must not keep all 256. */
static void test_merging(void) {
    rng r = {42};
    double x[BATCHES], y[BATCHES];
    ar1_batches(&r, 0.995, x, y);
    ds_bm_interval iv = ds_bm_ratio(x, y, BATCHES);
    CHECK(iv.batches < BATCHES && iv.batches >= DS_BM_MIN_BATCHES);
    ar1_batches(&r, 0.0, x, y);
    iv = ds_bm_ratio(x, y, BATCHES);
    CHECK(iv.batches >= BATCHES / 2); /* white noise needs no merging (up to one false alarm) */
}

/* A ratio of integrals whose value and scatter are known: x_b = R y_b + e_b
 * with batch lengths that vary. */
static void test_ratio(void) {
    rng r = {7};
    const int reps = 400;
    int covered = 0;
    for (int i = 0; i < reps; i++) {
        double x[BATCHES], y[BATCHES];
        for (int b = 0; b < BATCHES; b++) {
            y[b] = 1.0 + 0.5 * uniform01(&r);
            x[b] = 3.0 * y[b] + 0.2 * normal(&r);
        }
        ds_bm_interval iv = ds_bm_ratio(x, y, BATCHES);
        covered += fabs(iv.estimate - 3.0) <= iv.half_width;
    }
    const double coverage = (double)covered / reps;
    printf("ratio: coverage %.3f\n", coverage);
    CHECK(coverage >= 0.91 && coverage <= 0.99);
    /* empty batches are skipped, zero time is no estimate */
    double x[4] = {1, 0, 3, 5}, y[4] = {1, 0, 1, 1};
    ds_bm_interval iv = ds_bm_ratio(x, y, 4);
    CHECK_NEAR(iv.estimate, 3.0, 1e-15);
    CHECK(iv.batches == 3);
    double zx[2] = {1, 2}, zy[2] = {0, 0};
    CHECK(isnan(ds_bm_ratio(zx, zy, 2).estimate));
}

/* A limit cycle: a sine of period P with a random phase plus noise, its
 * time average over the window against the exact 0.  Batches shorter than
 * P correlate at lags up to P over their length, which lag 1 alone can
 * miss; the interval must still cover. */
static void test_limit_cycle(void) {
    rng r = {99};
    const int reps = 300;
    int covered = 0;
    const double period = 11.3 * PER_BATCH; /* samples */
    for (int i = 0; i < reps; i++) {
        const double phase = 6.283185307179586 * uniform01(&r);
        double x[BATCHES], y[BATCHES];
        for (int b = 0; b < BATCHES; b++) {
            x[b] = 0.0;
            y[b] = PER_BATCH;
            for (int k = 0; k < PER_BATCH; k++) {
                const double t = (double)(b * PER_BATCH + k);
                x[b] += sin(6.283185307179586 * t / period + phase) + 0.3 * normal(&r);
            }
        }
        ds_bm_interval iv = ds_bm_ratio(x, y, BATCHES);
        covered += fabs(iv.estimate) <= iv.half_width;
    }
    const double coverage = (double)covered / reps;
    printf("limit cycle: coverage %.3f\n", coverage);
    CHECK(coverage >= 0.9);
}

static void test_halves(void) {
    ds_bm_interval a = {1.0, 0.1, 16}, b = {1.15, 0.1, 16}, c = {1.25, 0.1, 16};
    CHECK(ds_bm_halves_agree(a, b));  /* intervals overlap */
    CHECK(!ds_bm_halves_agree(a, c)); /* they do not */
    ds_bm_interval flat1 = {80.0, 0.0, 16}, flat2 = {80.0 * (1 + 1e-12), 0.0, 16};
    CHECK(ds_bm_halves_agree(flat1, flat2)); /* rounding is not a drift */
    ds_bm_interval none = {(double)NAN, (double)NAN, 0};
    CHECK(ds_bm_halves_agree(none, a));
    /* a drifting series: the halves of a ramp disagree */
    double x[BATCHES], y[BATCHES];
    for (int k = 0; k < BATCHES; k++) {
        x[k] = 1.0 + 0.01 * k + 0.001 * sin(k);
        y[k] = 1.0;
    }
    CHECK(!ds_bm_halves_agree(ds_bm_ratio(x, y, BATCHES / 2),
                              ds_bm_ratio(x + BATCHES / 2, y + BATCHES / 2, BATCHES / 2)));
}

int main(void) {
    DS_RUN(test_t_quantiles);
    DS_RUN(test_ar1_coverage);
    DS_RUN(test_merging);
    DS_RUN(test_ratio);
    DS_RUN(test_limit_cycle);
    DS_RUN(test_halves);
    return ds_test_finish();
}
