/* history: ring buffer of bit samples, Hermite interpolation, angle search. */
#include "core/history.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* cap is a power of two, so the ring index is a mask, not a division */
static const ds_hist_sample *at(const ds_history *h, size_t i) {
    return &h->buf[(h->head + i) & (h->cap - 1)];
}

double ds_history_theta(const ds_history *h, const ds_hist_sample *s) {
    return h->omega0 * s->t + s->phi;
}

int ds_history_init(ds_history *h, double omega0, double v0, double keep_angle,
                    const ds_hist_sample *start) {
    memset(h, 0, sizeof *h);
    h->omega0 = omega0;
    h->v_over_w = v0 / omega0;
    h->keep_angle = keep_angle;
    h->cap = 256;
    h->buf = malloc(h->cap * sizeof *h->buf);
    if (!h->buf) return -1;
    h->before = *start;
    h->before.dub = h->before.dphi = 0.0;
    /* the nominal motion up to t = 0, then the (perturbed) start */
    ds_hist_sample left = h->before;
    left.t = start->t;
    h->buf[0] = left;
    h->count = 1;
    h->nominal_kept = 1;
    return ds_history_push(h, start, 0);
}

void ds_history_free(ds_history *h) {
    free(h->buf);
    h->buf = NULL;
}

static int grow(ds_history *h) {
    size_t cap = h->cap * 2;
    ds_hist_sample *nb = malloc(cap * sizeof *nb);
    if (!nb) return -1;
    for (size_t i = 0; i < h->count; i++) nb[i] = *at(h, i);
    free(h->buf);
    h->buf = nb;
    h->cap = cap;
    h->head = 0;
    return 0;
}

int ds_history_push(ds_history *h, const ds_hist_sample *s, int replace_last) {
    if (replace_last && h->count >= 2) {
        h->buf[(h->head + h->count - 1) & (h->cap - 1)] = *s;
        return 0;
    }
    /* drop samples no lookup can reach any more: keep the interval holding
     * the cursor and everything within keep_angle of the newest sample */
    const double oldest_needed = ds_history_theta(h, s) - h->keep_angle;
    while (h->count > 2 && h->cursor > 0 && ds_history_theta(h, at(h, 1)) < oldest_needed) {
        h->head = (h->head + 1) & (h->cap - 1);
        h->count--;
        h->nominal_kept = 0;
        h->cursor--;
    }
    if (h->count == h->cap && grow(h) != 0) return -1;
    h->buf[(h->head + h->count) & (h->cap - 1)] = *s;
    h->count++;
    return 0;
}

/* A cubic on one interval in monomial form, c0 + c1 u + c2 u^2 + c3 u^3
 * over u in [0, 1], from Hermite end values and time derivatives. */
typedef struct cubic { double c0, c1, c2, c3; } cubic;

static cubic hermite_cubic(double dt, double p0, double d0, double p1, double d1) {
    const double m0 = d0 * dt, m1 = d1 * dt, dp = p1 - p0;
    return (cubic){p0, m0, 3.0 * dp - 2.0 * m0 - m1, -2.0 * dp + m0 + m1};
}
static double cubic_value(const cubic *c, double u) {
    return c->c0 + u * (c->c1 + u * (c->c2 + u * c->c3));
}
/* derivative with respect to u */
static double cubic_slope(const cubic *c, double u) {
    return c->c1 + u * (2.0 * c->c2 + u * 3.0 * c->c3);
}

/* Finds u in [0,1] with theta(u) = target on interval [a, b] (theta(a) <=
 * target <= theta(b)): Newton steps kept inside a shrinking bracket. */
static double solve_interval(const ds_history *h, const ds_hist_sample *a,
                             const ds_hist_sample *b, double target) {
    const double dt = b->t - a->t;
    const double f0 = ds_history_theta(h, a) - target, f1 = ds_history_theta(h, b) - target;
    if (f0 >= 0.0) return 0.0;
    if (f1 <= 0.0) return 1.0;
    /* theta(u) - target as a cubic in u */
    cubic f = hermite_cubic(dt, f0, h->omega0 + a->dphi, f1, h->omega0 + b->dphi);
    /* |f| below the rounding of theta itself cannot be improved */
    const double ftol = 8.0 * 2.2e-16 * (fabs(target) + 1.0);
    double lo = 0.0, hi = 1.0, u = f0 / (f0 - f1);
    for (int iter = 0; iter < 60; iter++) {
        double fu = cubic_value(&f, u);
        if (fabs(fu) <= ftol) return u;
        if (fu < 0.0) lo = u; else hi = u;
        double df = cubic_slope(&f, u);
        double next = (df > 0.0) ? u - fu / df : 0.5 * (lo + hi);
        if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
        /* Newton converges quadratically: after a step below 1e-5 of the
         * interval the remaining error is ~1e-10 of it times the cubic's
         * curvature ratio, far below the Hermite interpolation error */
        if (fabs(next - u) < 1e-5) return next;
        u = next;
    }
    return u;
}

static void evaluate(const ds_hist_sample *a, const ds_hist_sample *b, double u, double *t,
                     double *ub, double *dub, double *phi, double *dphi) {
    const double dt = b->t - a->t;
    cubic cu = hermite_cubic(dt, a->ub, a->dub, b->ub, b->dub);
    cubic cp = hermite_cubic(dt, a->phi, a->dphi, b->phi, b->dphi);
    *t = a->t + u * dt;
    *ub = cubic_value(&cu, u);
    *dub = cubic_slope(&cu, u) / dt;
    *phi = cubic_value(&cp, u);
    *dphi = cubic_slope(&cp, u) / dt;
}

static void fill_delayed(const ds_history *h, double t, double ub, double dub, double phi,
                         double dphi, ds_delayed *out) {
    out->t = t;
    out->z = ub - h->v_over_w * phi;
    const double dtheta = h->omega0 + dphi;
    /* dz/dtheta = y'/theta' - v0/omega0, with y' = v0 + u_b'; at a point
     * where the bit is at rest both vanish together and y'/theta' -> 0 */
    const double dy = h->v_over_w * h->omega0 + dub;
    out->dz_dtheta = (dtheta > 1e-12 * h->omega0 ? dy / dtheta : 0.0) - h->v_over_w;
}

int ds_history_delay(ds_history *h, double theta_target, ds_delayed *out) {
    if (theta_target < ds_history_theta(h, at(h, 0))) {
        if (!h->nominal_kept) return -1; /* older than what is kept */
        /* before t = 0: nominal motion theta = omega0 t + phi_before */
        double t = (theta_target - h->before.phi) / h->omega0;
        fill_delayed(h, t, h->before.ub, 0.0, h->before.phi, 0.0, out);
        return 0;
    }
    size_t i = h->cursor;
    if (i + 1 >= h->count) i = h->count >= 2 ? h->count - 2 : 0;
    while (i > 0 && ds_history_theta(h, at(h, i)) > theta_target) i--;
    while (i + 1 < h->count && ds_history_theta(h, at(h, i + 1)) < theta_target) i++;
    if (i + 1 >= h->count) return -1;
    /* skip zero-length intervals (left/right limits at an event) */
    while (at(h, i + 1)->t <= at(h, i)->t && i + 2 < h->count &&
           ds_history_theta(h, at(h, i + 1)) <= theta_target)
        i++;
    h->cursor = i;
    const ds_hist_sample *a = at(h, i), *b = at(h, i + 1);
    double t, ub, dub, phi, dphi;
    if (b->t <= a->t) {
        t = b->t; ub = b->ub; dub = b->dub; phi = b->phi; dphi = b->dphi;
    } else {
        double u = solve_interval(h, a, b, theta_target);
        evaluate(a, b, u, &t, &ub, &dub, &phi, &dphi);
    }
    fill_delayed(h, t, ub, dub, phi, dphi, out);
    return 0;
}

double ds_history_oldest_theta(const ds_history *h) {
    return ds_history_theta(h, at(h, 0));
}

int ds_history_at_angle(const ds_history *h, double theta, double *t, double *ub) {
    if (theta < ds_history_oldest_theta(h) && h->nominal_kept) {
        *t = (theta - h->before.phi) / h->omega0;
        *ub = h->before.ub;
        return 0;
    }
    if (h->count < 2 || theta < ds_history_oldest_theta(h) ||
        theta > ds_history_theta(h, at(h, h->count - 1)))
        return -1;
    size_t lo = 0, hi = h->count - 1; /* theta(lo) <= theta <= theta(hi) */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (ds_history_theta(h, at(h, mid)) <= theta) lo = mid; else hi = mid;
    }
    const ds_hist_sample *a = at(h, lo), *b = at(h, hi);
    if (b->t <= a->t) {
        *t = b->t;
        *ub = b->ub;
        return 0;
    }
    double u = solve_interval(h, a, b, theta), dub, phi, dphi;
    evaluate(a, b, u, t, ub, &dub, &phi, &dphi);
    return 0;
}
