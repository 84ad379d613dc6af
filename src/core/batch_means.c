/* ds_batch_means: confidence intervals of time averages (see the header). */
#include "ds_batch_means.h"

#include <math.h>

double ds_bm_t975(int dof) {
    static const double TABLE[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                     2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                     2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                     2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
    if (dof < 1) return (double)NAN;
    if (dof <= 30) return TABLE[dof - 1];
    /* Cornish-Fisher expansion about the normal quantile (Abramowitz and
     * Stegun 26.7.5): below 1e-4 off for dof > 30 */
    const double z = 1.959963984540054, v = (double)dof;
    const double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2;
    return z + (z3 + z) / (4.0 * v) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * v * v) +
           (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * v * v * v);
}

/* Whether the residuals x_b - R y_b of B batches are correlated: any
 * autocorrelation at lags 1 .. min(8, B/4) beyond one standard error of
 * an uncorrelated series, 1/sqrt(B).  More than lag 1, because a limit
 * cycle's batch means correlate at the lag of its period over the batch
 * length, and lag 1 of a periodic series can be small; one standard error
 * rather than a 5 % test, because batches merged too early make the
 * interval too narrow (its coverage on AR(1) noise fell to 0.92 with the
 * 5 % test), while merging too often only widens it. */
static int correlated(const double *x, const double *y, int b, double R) {
    double z[DS_BM_MAX_BATCHES], den = 0.0;
    for (int i = 0; i < b; i++) {
        z[i] = x[i] - R * y[i];
        den += z[i] * z[i];
    }
    if (!(den > 0.0)) return 0;
    const double limit = 1.0 / sqrt((double)b);
    const int lags = b / 4 < 8 ? b / 4 : 8;
    for (int k = 1; k <= lags; k++) {
        double num = 0.0;
        for (int i = 0; i + k < b; i++) num += z[i] * z[i + k];
        if (num / den > limit) return 1;
    }
    return 0;
}

ds_bm_interval ds_bm_ratio(const double *x_in, const double *y_in, int n) {
    ds_bm_interval out = {(double)NAN, (double)NAN, 0};
    double x[DS_BM_MAX_BATCHES], y[DS_BM_MAX_BATCHES];
    int b = 0;
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < n && i < DS_BM_MAX_BATCHES; i++) {
        if (!(y_in[i] != 0.0)) continue; /* empty (or NaN) */
        x[b] = x_in[i];
        y[b] = y_in[i];
        sx += x[b];
        sy += y[b];
        b++;
    }
    if (!(sy != 0.0)) return out;
    const double R = sx / sy;
    out.estimate = R;
    out.batches = b;
    if (b < 2) return out;
    while (b >= 2 * DS_BM_MIN_BATCHES && correlated(x, y, b, R)) {
        /* merge pairs; an odd last batch joins the pair before it */
        int m = 0;
        for (int i = 0; i + 1 < b; i += 2, m++) {
            x[m] = x[i] + x[i + 1];
            y[m] = y[i] + y[i + 1];
        }
        if (b % 2) {
            x[m - 1] += x[b - 1];
            y[m - 1] += y[b - 1];
        }
        b = m;
    }
    double ss = 0.0;
    for (int i = 0; i < b; i++) {
        const double z = x[i] - R * y[i];
        ss += z * z;
    }
    const double ybar = sy / (double)b;
    out.batches = b;
    out.half_width = ds_bm_t975(b - 1) * sqrt(ss / ((double)b * (double)(b - 1))) / fabs(ybar);
    return out;
}

int ds_bm_halves_agree(ds_bm_interval a, ds_bm_interval b) {
    if (!isfinite(a.estimate) || !isfinite(b.estimate)) return 1; /* nothing to compare */
    const double hw = (isfinite(a.half_width) ? a.half_width : 0.0) +
                      (isfinite(b.half_width) ? b.half_width : 0.0);
    const double floor = 1e-9 * fmax(fabs(a.estimate), fabs(b.estimate));
    return fabs(a.estimate - b.estimate) <= hw + floor;
}
