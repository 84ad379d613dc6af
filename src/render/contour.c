/* ds_contour: marching squares over grid edges, joined by following each
 * edge's successor; label stretches by sliding a window along each line. */
#include "ds_contour.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

void ds_contour_init(ds_contour *c) { memset(c, 0, sizeof *c); }

void ds_contour_free(ds_contour *c) {
    free(c->xy);
    free(c->start);
    free(c->closed);
    free(c->next);
    free(c->mark);
    free(c->touched);
    ds_contour_init(c);
}

int ds_contour_line(const ds_contour *c, int l, const double **xy) {
    if (l < 0 || l >= c->n_lines) {
        *xy = NULL;
        return 0;
    }
    *xy = c->xy + 2 * (size_t)c->start[l];
    return c->start[l + 1] - c->start[l];
}

/* ---- tracing --------------------------------------------------------------- */

static int monotone(const double *v, int n) {
    if (!isfinite(v[0])) return 0;
    const int up = v[1] > v[0];
    for (int i = 1; i < n; i++)
        if (!isfinite(v[i]) || (up ? !(v[i] > v[i - 1]) : !(v[i] < v[i - 1]))) return i;
    return -1;
}

static int grow_points(ds_contour *c, int need) {
    if (need <= c->cap_points) return 1;
    int n = c->cap_points ? c->cap_points : 256;
    while (n < need) {
        if (n > INT32_MAX / 4) return 0;
        n *= 2;
    }
    double *q = realloc(c->xy, sizeof(double) * 2 * (size_t)n);
    if (!q) return 0;
    c->xy = q;
    c->cap_points = n;
    return 1;
}

static int grow_lines(ds_contour *c, int need) {
    if (need + 1 <= c->cap_lines) return 1;
    int n = c->cap_lines ? c->cap_lines : 16;
    while (n < need + 1) {
        if (n > INT32_MAX / 4) return 0;
        n *= 2;
    }
    int *s = realloc(c->start, sizeof(int) * (size_t)n);
    if (!s) return 0;
    c->start = s;
    unsigned char *k = realloc(c->closed, (size_t)n);
    if (!k) return 0;
    c->closed = k;
    c->cap_lines = n;
    return 1;
}

/* The grid and level, for computing crossings. */
typedef struct grid {
    const double *x, *y, *z;
    int nx, ny, nh; /* nh: number of horizontal edges, (nx - 1) * ny */
    double level;
} grid;

/* Where the level crosses edge e.  Computed from the edge's own two nodes
 * in a fixed order, so both cells sharing the edge get the same point. */
static void crossing(const grid *g, int e, double *px, double *py) {
    int i, j, i2, j2;
    if (e < g->nh) { /* (i, j) - (i + 1, j) */
        j = e / (g->nx - 1);
        i = e - j * (g->nx - 1);
        i2 = i + 1;
        j2 = j;
    } else { /* (i, j) - (i, j + 1) */
        const int v = e - g->nh;
        j = v / g->nx;
        i = v - j * g->nx;
        i2 = i;
        j2 = j + 1;
    }
    const double za = g->z[(size_t)j * (size_t)g->nx + (size_t)i];
    const double zb = g->z[(size_t)j2 * (size_t)g->nx + (size_t)i2];
    const double t = (g->level - za) / (zb - za); /* the ends straddle the level: zb != za */
    *px = g->x[i] + t * (g->x[i2] - g->x[i]);
    *py = g->y[j] + t * (g->y[j2] - g->y[j]);
}

static int append_point(ds_contour *c, const grid *g, int e) {
    double x, y;
    crossing(g, e, &x, &y);
    const int line_start = c->start[c->n_lines];
    if (c->n_points > line_start && c->xy[2 * c->n_points - 2] == x &&
        c->xy[2 * c->n_points - 1] == y)
        return 1; /* a crossing at a node, shared by two edges: one vertex */
    if (!grow_points(c, c->n_points + 1)) return 0;
    c->xy[2 * c->n_points] = x;
    c->xy[2 * c->n_points + 1] = y;
    c->n_points++;
    return 1;
}

/* Follows successors from edge e0, appending a line. */
static int follow(ds_contour *c, const grid *g, int e0, int closed) {
    if (!grow_lines(c, c->n_lines + 1)) return 0;
    c->start[c->n_lines] = c->n_points;
    int e = e0;
    do {
        c->mark[e] |= 2; /* visited */
        if (!append_point(c, g, e)) return 0;
        e = c->next[e];
    } while (e >= 0 && e != e0);
    /* a loop ends on its first vertex again (the same bits: the same edge) */
    if (closed && !append_point(c, g, e0)) return 0;
    if (c->n_points - c->start[c->n_lines] < 2) { /* a line through one point: none */
        c->n_points = c->start[c->n_lines];
        return 1;
    }
    c->closed[c->n_lines] = (unsigned char)closed;
    c->n_lines++;
    c->start[c->n_lines] = c->n_points;
    return 1;
}

static int fail_nomem(ds_contour *c, ds_error *err) {
    c->n_points = c->n_lines = 0;
    return ds_error_set(err, DS_ERR_NOMEM, "contour: out of memory");
}

int ds_contour_trace(ds_contour *c, const double *x, int nx, const double *y, int ny,
                     const double *z, double level, ds_error *err) {
    c->n_points = c->n_lines = 0;
    if (c->start) c->start[0] = 0;
    if (nx < 2 || ny < 2 || (double)nx * (double)ny > (double)(1 << 28))
        return ds_error_set(err, DS_ERR_RANGE,
                            "contour: a %d x %d grid (2 to 2^28 nodes, at least 2 each way)", nx,
                            ny);
    int bad = monotone(x, nx);
    if (bad >= 0)
        return ds_error_set(err, DS_ERR_RANGE,
                            "contour: x[%d] = %g breaks the strictly monotone, finite grid", bad,
                            x[bad]);
    bad = monotone(y, ny);
    if (bad >= 0)
        return ds_error_set(err, DS_ERR_RANGE,
                            "contour: y[%d] = %g breaks the strictly monotone, finite grid", bad,
                            y[bad]);
    if (!grow_lines(c, 1)) return fail_nomem(c, err);
    c->start[0] = 0;
    if (!isfinite(level)) return DS_OK;
    const grid g = {x, y, z, nx, ny, (nx - 1) * ny, level};
    const size_t edges = (size_t)g.nh + (size_t)nx * (size_t)(ny - 1);
    /* next[] is -1 and mark[] 0 on every edge between calls: a call clears
     * only the edges it touched, so its cost follows the lines, not the grid */
    if (edges > c->cap_edges) {
        free(c->next);
        free(c->mark);
        free(c->touched);
        c->next = malloc(sizeof(int) * edges);
        c->mark = calloc(edges, 1); /* bit 0: has a predecessor; bit 1: visited */
        c->touched = malloc(sizeof(int) * edges);
        c->cap_edges = c->next && c->mark && c->touched ? edges : 0;
        if (!c->cap_edges) return fail_nomem(c, err);
        for (size_t e = 0; e < edges; e++) c->next[e] = -1;
    }
    size_t n_touched = 0; /* edges a segment leaves from, in the order of the cells */
    /* the segments of every cell, each from the edge where the boundary,
     * walked counter-clockwise, goes from above to below ("falling") to one
     * where it goes from below to above ("rising"): above stays on the left */
    for (int j = 0; j + 1 < ny; j++) {
        const double *z0 = z + (size_t)j * (size_t)nx, *z1 = z0 + nx;
        for (int i = 0; i + 1 < nx; i++) {
            const double q[4] = {z0[i], z0[i + 1], z1[i + 1], z1[i]};
            if (!(isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) && isfinite(q[3]))) continue;
            int above[4], n_above = 0;
            for (int k = 0; k < 4; k++) n_above += above[k] = q[k] >= level;
            if (n_above == 0 || n_above == 4) continue;
            /* edge k runs from corner k to corner k + 1 */
            const int e[4] = {j * (nx - 1) + i, g.nh + j * nx + i + 1, (j + 1) * (nx - 1) + i,
                              g.nh + j * nx + i};
            const int saddle = n_above == 2 && above[0] == above[2];
            const int centre_above = (q[0] + q[1] + q[2] + q[3]) * 0.25 >= level;
            for (int k = 0; k < 4; k++) {
                if (!(above[k] && !above[(k + 1) & 3])) continue; /* not falling */
                int r;
                if (saddle) /* the rising edge beside it, on the side the centre says */
                    r = centre_above ? (k + 1) & 3 : (k + 3) & 3;
                else
                    for (r = 0; !((!above[r]) && above[(r + 1) & 3]); r++) {
                    }
                c->next[e[k]] = e[r];
                c->mark[e[r]] |= 1;
                c->touched[n_touched++] = e[k];
            }
        }
    }
    /* open lines start where nothing leads in; what is left are loops */
    int ok = 1;
    for (size_t k = 0; k < n_touched && ok; k++) {
        const int e = c->touched[k];
        if (!(c->mark[e] & 1)) ok = follow(c, &g, e, 0);
    }
    for (size_t k = 0; k < n_touched && ok; k++) {
        const int e = c->touched[k];
        if (!(c->mark[e] & 2)) ok = follow(c, &g, e, 1);
    }
    for (size_t k = 0; k < n_touched; k++) {
        const int e = c->touched[k];
        c->mark[c->next[e]] = 0;
        c->mark[e] = 0;
    }
    for (size_t k = 0; k < n_touched; k++) c->next[c->touched[k]] = -1;
    return ok ? DS_OK : fail_nomem(c, err);
}

/* ---- label stretches ------------------------------------------------------- */

/* A line's segments, walked forward; a closed loop is walked twice round so
 * a stretch may cross its first vertex. */
typedef struct walk {
    const double *p; /* vertices */
    int m;           /* segments in one pass */
    int count;       /* segments walkable: m, or 2m for a loop */
    int k;           /* current segment */
    double s;        /* arc length at its start */
} walk;

static double seg_len(const walk *w, int k) {
    const double *a = w->p + 2 * (k % w->m), *b = a + 2;
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    return sqrt(dx * dx + dy * dy); /* coordinates are moderate: no need for hypot's care */
}

/* The point at arc length s >= w->s (moves forward only). */
static void walk_to(walk *w, double s, double *x, double *y) {
    double len = seg_len(w, w->k);
    while (s > w->s + len && w->k + 1 < w->count) {
        w->s += len;
        w->k++;
        len = seg_len(w, w->k);
    }
    const double *a = w->p + 2 * (w->k % w->m), *b = a + 2;
    double t = len > 0 ? (s - w->s) / len : 0;
    if (t > 1) t = 1;
    *x = a[0] + t * (b[0] - a[0]);
    *y = a[1] + t * (b[1] - a[1]);
}

static int inside(const double box[4], double x, double y) {
    return x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3];
}

/* The stretch [a, a + length] of a line (its walk positioned at or before a):
 * 0 if it leaves the box, is folded or strays more than tol from its chord. */
static int stretch(walk *w, double a, double length, double tol, const double box[4],
                   ds_contour_label *out) {
    double ax, ay, bx, by;
    walk_to(w, a, &ax, &ay);
    walk wb = *w;
    walk_to(&wb, a + length, &bx, &by);
    if (!inside(box, ax, ay) || !inside(box, bx, by)) return 0;
    const double dx = bx - ax, dy = by - ay, chord = sqrt(dx * dx + dy * dy);
    if (!(chord >= 0.8 * length)) return 0;
    const double ux = dx / chord, uy = dy / chord;
    double dev = 0;
    for (int k = w->k + 1; k <= wb.k; k++) { /* the vertices inside the stretch */
        const double *v = w->p + 2 * (k % w->m);
        if (!inside(box, v[0], v[1])) return 0;
        dev = fmax(dev, fabs((v[0] - ax) * uy - (v[1] - ay) * ux));
        if (dev > tol) return 0;
    }
    out->x = 0.5 * (ax + bx);
    out->y = 0.5 * (ay + by);
    out->ux = ux;
    out->uy = uy;
    out->s0 = a;
    out->s1 = a + length;
    out->deviation = dev;
    return 1;
}

int ds_contour_label_anchors(const ds_contour *c, int l, double length, double tol,
                             const double box[4], double spacing, ds_contour_label *out, int max) {
    const double *p;
    const int n = ds_contour_line(c, l, &p);
    if (n < 2 || max < 1 || !(length > 0) || !(tol >= 0)) return 0;
    const int closed = c->closed[l];
    walk w0 = {p, n - 1, closed ? 2 * (n - 1) : n - 1, 0, 0};
    double total = 0;
    for (int k = 0; k < w0.m; k++) total += seg_len(&w0, k);
    if (!(total >= 2 * length)) return 0;
    /* candidate stretches start every `step`; each pick takes the best
     * candidate far enough from those already picked */
    const double step = length / 8;
    const double last = closed ? total - 0.5 * step : total - length;
    int found = 0;
    while (found < max) {
        ds_contour_label best = {0, 0, 0, 0, 0, 0, 0};
        double best_score = HUGE_VAL;
        walk w = w0;
        for (double a = 0; a <= last; a += step) {
            const double mid = a + 0.5 * length;
            int clash = 0;
            for (int k = 0; k < found && !clash; k++) {
                double d = fabs(mid - 0.5 * (out[k].s0 + out[k].s1));
                if (closed) d = fmin(d, total - d);
                clash = d < spacing;
            }
            ds_contour_label cand;
            if (clash || !stretch(&w, a, length, tol, box, &cand)) continue;
            /* an open line's label reads best near its middle */
            double score = cand.deviation;
            if (!closed) score += 0.3 * tol * fabs(mid - 0.5 * total) / (0.5 * total);
            if (score < best_score) {
                best_score = score;
                best = cand;
            }
        }
        if (!(best_score < HUGE_VAL)) break;
        out[found++] = best;
    }
    return found;
}
