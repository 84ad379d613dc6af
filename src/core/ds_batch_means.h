/* ds_batch_means: 95 % confidence intervals of time averages from a run's
 * own fluctuations, by the method of batch means.
 *
 * A window is cut into n consecutive batches; batch i holds the integrals
 * x[i] and y[i] of two quantities over it (y is often the batch's length,
 * so x/y is a time average).  The estimate is R = sum x / sum y.  Batches
 * that are too short are correlated, which would make the interval too
 * narrow, so adjacent batches are merged in pairs while an
 * autocorrelation of the batch residuals x_b - R y_b at lags 1 to
 * min(8, B/4) exceeds 1/sqrt(B) for B batches (one standard error of an
 * uncorrelated series), down to at least DS_BM_MIN_BATCHES.  The half-width is then the delta
 * method's for a ratio: t(0.975, B-1) sqrt(sum (x_b - R y_b)^2 / (B (B-1))) / mean(y_b). */
#ifndef DS_BATCH_MEANS_H
#define DS_BATCH_MEANS_H

enum {
    DS_BM_MIN_BATCHES = 8,  /* merging stops here: t(0.975, 7) = 2.36 */
    DS_BM_MAX_BATCHES = 256 /* the finest cut a simulation records */
};

typedef struct ds_bm_interval {
    double estimate;   /* sum x / sum y (NaN when sum y is 0) */
    double half_width; /* 95 % half-width (NaN with fewer than 2 batches) */
    int batches;       /* batches after merging */
} ds_bm_interval;

/* The interval of sum x / sum y over n <= DS_BM_MAX_BATCHES batches;
 * batches with y = 0 (empty) are skipped.  Pure: no allocation, no state. */
ds_bm_interval ds_bm_ratio(const double *x, const double *y, int n);

/* The 97.5 % quantile of Student's t with dof degrees of freedom (dof >= 1),
 * to 4 significant digits. */
double ds_bm_t975(int dof);

/* Whether two halves of a window agree: their intervals overlap, with a
 * relative floor of 1e-9 of the larger estimate so that averages that do
 * not fluctuate at all are not flagged for rounding. */
int ds_bm_halves_agree(ds_bm_interval first, ds_bm_interval second);

#endif
