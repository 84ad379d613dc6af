/* history: the buffer of bit samples, Hermite interpolation, angle search. */
#include "history.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* the i-th kept sample */
static ds_hist_node *node(const ds_history *h, size_t i) { return &h->buf[h->first + i]; }

/* A cubic on one interval in monomial form, c0 + c1 u + c2 u^2 + c3 u^3
 * over u in [0, 1], from Hermite end values and time derivatives. */
typedef struct cubic {
    double c0, c1, c2, c3;
} cubic;

static cubic hermite_cubic(double dt, double p0, double d0, double p1, double d1) {
    const double m0 = d0 * dt, m1 = d1 * dt, dp = p1 - p0;
    return (cubic){p0, m0, 3.0 * dp - 2.0 * m0 - m1, -2.0 * dp + m0 + m1};
}

int ds_history_init(ds_history *h, double omega0, double v0, double keep_angle,
                    const ds_hist_sample *start) {
    memset(h, 0, sizeof *h);
    h->omega0 = omega0;
    h->v_over_w = v0 / omega0;
    h->keep_angle = keep_angle;
    h->cap = 1024;
    h->buf = malloc(h->cap * sizeof *h->buf);
    if (!h->buf) return -1;
    h->before = *start;
    h->before.dub = h->before.dphi = 0.0;
    /* the nominal motion up to t = 0, then the (perturbed) start */
    ds_hist_sample left = h->before;
    left.t = start->t;
    ds_history_set_node(h, &h->buf[0], &left);
    h->end = 1;
    h->nominal_kept = 1;
    return ds_history_push(h, start, 0);
}

void ds_history_free(ds_history *h) {
    free(h->buf);
    h->buf = NULL;
}

int ds_history_make_room(ds_history *h) {
    /* keep the interval holding the cursor, the last two samples and
     * every sample within keep_angle of the newest: the new first sample
     * is the one before the oldest needed, found by bisection (the angles
     * never decrease: the bit does not turn back within a run) */
    const double oldest_needed = h->buf[h->end - 1].p[DS_TH] - h->keep_angle;
    size_t lo = h->first + 1, hi = h->end; /* the first angle >= oldest_needed is in [lo, hi] */
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (h->buf[mid].p[DS_TH] < oldest_needed)
            lo = mid + 1;
        else
            hi = mid;
    }
    size_t first = lo - 1;
    if (first > h->cursor) first = h->cursor;
    if (first > h->end - 2) first = h->end - 2;
    if (first > h->first) {
        h->first = first;
        h->nominal_kept = 0;
    }
    const size_t count = ds_history_count(h);
    if (2 * count > h->cap) {
        const size_t cap = 2 * h->cap;
        ds_hist_node *nb = malloc(cap * sizeof *nb);
        if (!nb) return -1;
        memcpy(nb, h->buf + h->first, count * sizeof *nb);
        free(h->buf);
        h->buf = nb;
        h->cap = cap;
    } else {
        memmove(h->buf, h->buf + h->first, count * sizeof *h->buf);
    }
    h->cursor -= h->first;
    h->first = 0;
    h->end = count;
    h->buf[count].p[DS_TH] = HUGE_VAL; /* the sentinel */
    return 0;
}

double ds_history_solve_from(const ds_hist_node *a, double target, double u, double lo, double hi) {
    const double f0 = a->p[DS_TH] - target, ftol = ds_history_ftol(target);
    for (int iter = 1; iter < 60; iter++)
        if (ds_history_newton(a, f0, ftol, &u, &lo, &hi)) break;
    return u;
}

/* Finds u in [0,1] with theta(u) = target on the interval of node a
 * (theta_a <= target <= theta_b): the first step, then Newton steps
 * kept inside a shrinking bracket. */
static double solve_interval(const ds_hist_node *a, double theta_b, double target) {
    if (a->p[DS_TH] - target >= 0.0) return 0.0;
    if (theta_b - target <= 0.0) return 1.0;
    double u, lo = 0.0, hi = 1.0;
    if (ds_history_first_step(a, target, &u, &lo, &hi)) return u;
    return ds_history_solve_from(a, target, u, lo, hi);
}

int ds_history_delay_search(ds_history *h, double theta_target, ds_delayed *out) {
    const double vw = h->v_over_w;
    if (theta_target < node(h, 0)->p[DS_TH]) {
        if (!h->nominal_kept) return -1; /* older than what is kept */
        /* before t = 0: nominal motion theta = omega0 t + phi_before */
        out->t = (theta_target - h->before.phi) / h->omega0;
        out->z = h->before.ub - vw * h->before.phi;
        out->dz_dtheta = 0.0; /* z is constant on the nominal motion */
        return 0;
    }
    const size_t count = ds_history_count(h);
    size_t i = h->cursor - h->first;
    if (i + 1 >= count) i = count >= 2 ? count - 2 : 0;
    while (i > 0 && node(h, i)->p[DS_TH] > theta_target) i--;
    while (i + 1 < count && node(h, i + 1)->p[DS_TH] < theta_target) i++;
    if (i + 1 >= count) return -1;
    /* skip zero-length intervals (left/right limits at an event) */
    while (!(node(h, i)->dt > 0.0) && i + 2 < count && node(h, i + 1)->p[DS_TH] <= theta_target)
        i++;
    h->cursor = h->first + i;
    const ds_hist_node *a = node(h, i), *b = node(h, i + 1);
    if (!(a->dt > 0.0)) {
        out->t = b->t;
        out->z = b->p[DS_Z];
        /* dz/dtheta = y'/theta' - v0/omega0, with y' = v0 + u_b'; at a point
         * where the bit is at rest both vanish together and y'/theta' -> 0 */
        out->dz_dtheta = b->dp[DS_TH] > 1e-12 * h->omega0 ? b->dp[DS_Z] / b->dp[DS_TH] : -vw;
        return 0;
    }
    ds_history_eval(h, a, solve_interval(a, b->p[DS_TH], theta_target), out);
    return 0;
}

double ds_history_oldest_theta(const ds_history *h) { return node(h, 0)->p[DS_TH]; }

int ds_history_at_angle(const ds_history *h, double theta, double *t, double *ub) {
    if (theta < ds_history_oldest_theta(h) && h->nominal_kept) {
        *t = (theta - h->before.phi) / h->omega0;
        *ub = h->before.ub;
        return 0;
    }
    const size_t count = ds_history_count(h);
    if (count < 2 || theta < ds_history_oldest_theta(h) || theta > node(h, count - 1)->p[DS_TH])
        return -1;
    size_t lo = 0, hi = count - 1; /* theta(lo) <= theta <= theta(hi) */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (node(h, mid)->p[DS_TH] <= theta)
            lo = mid;
        else
            hi = mid;
    }
    const ds_hist_node *a = node(h, lo), *b = node(h, hi);
    if (!(a->dt > 0.0)) {
        *t = b->t;
        *ub = b->ub;
        return 0;
    }
    const double u = solve_interval(a, b->p[DS_TH], theta);
    const cubic c = hermite_cubic(a->dt, a->ub, a->dub, b->ub, b->dub);
    *t = a->t + u * a->dt;
    *ub = c.c0 + u * (c.c1 + u * (c.c2 + u * c.c3));
    return 0;
}
