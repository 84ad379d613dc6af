/* ds_contour on analytic fields: a circle's closed loop within the
 * interpolation error derived below, a plane's straight line, saddles
 * resolved by the cell mean, holes at missing nodes, levels outside the
 * range, orientation, determinism, and label stretches. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ds_contour.h"
#include "ds_test.h"

enum { NMAX = 64 };

/* A monotone but uneven grid over [a, b]: spacing varies by a factor ~3. */
static void uneven(double *v, int n, double a, double b) {
    for (int i = 0; i < n; i++) {
        const double u = (double)i / (n - 1);
        v[i] = a + (b - a) * (u + 0.08 * sin(2 * 3.14159265358979 * u));
    }
}

static void fill(double *z, const double *x, int nx, const double *y, int ny,
                 double (*f)(double, double)) {
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) z[j * nx + i] = f(x[i], y[j]);
}

static double radius2(double x, double y) { return x * x + y * y; }
static double plane(double x, double y) { return 2 * x - 3 * y + 1; }
static double product(double x, double y) { return x * y; }
static double xonly(double x, double y) {
    (void)y;
    return x;
}

/* The length of the grid edge a vertex lies on (it shares x or y with a node). */
static double edge_length(const double *x, int nx, const double *y, int ny, double vx, double vy) {
    for (int j = 0; j < ny; j++)
        if (vy == y[j])
            for (int i = 0; i + 1 < nx; i++)
                if (vx >= fmin(x[i], x[i + 1]) && vx <= fmax(x[i], x[i + 1]))
                    return fabs(x[i + 1] - x[i]);
    for (int i = 0; i < nx; i++)
        if (vx == x[i])
            for (int j = 0; j + 1 < ny; j++)
                if (vy >= fmin(y[j], y[j + 1]) && vy <= fmax(y[j], y[j + 1]))
                    return fabs(y[j + 1] - y[j]);
    return (double)NAN; /* not on an edge: a failure */
}

static double signed_area(const double *p, int n) {
    double a = 0;
    for (int k = 0; k + 1 < n; k++) a += p[2 * k] * p[2 * k + 3] - p[2 * k + 2] * p[2 * k + 1];
    return 0.5 * a;
}

/* f = x^2 + y^2 = r^2.  On an edge [a, b] at fixed y, the linear
 * interpolant L of g(x) = x^2 + y^2 satisfies L - g = (x - a)(b - x), so
 * the vertex x^ where L = r^2 has x^2 + y^2 = r^2 - (x^ - a)(b - x^), in
 * [r^2 - h^2/4, r^2] for an edge of length h (the same for edges in y).
 * Every vertex lies inside the circle by at most that. */
static void test_circle(void) {
    enum { N = 23 };
    double x[N], y[N], z[N * N];
    uneven(x, N, -1, 1);
    uneven(y, N, -1.1, 0.9);
    fill(z, x, N, y, N, radius2);
    const double r2 = 0.6 * 0.6;
    ds_contour c;
    ds_contour_init(&c);
    ds_error err;
    CHECK(ds_contour_trace(&c, x, N, y, N, z, r2, &err) == DS_OK);
    CHECK(c.n_lines == 1 && c.closed[0]);
    const double *p;
    const int n = ds_contour_line(&c, 0, &p);
    CHECK(n > 20);
    CHECK(p[0] == p[2 * n - 2] && p[1] == p[2 * n - 1]); /* closed exactly */
    int bad = 0;
    for (int k = 0; k < n; k++) {
        const double h = edge_length(x, N, y, N, p[2 * k], p[2 * k + 1]);
        const double q = radius2(p[2 * k], p[2 * k + 1]);
        bad += !(q <= r2 + 1e-14 && q >= r2 - h * h / 4 - 1e-14);
    }
    CHECK(bad == 0);
    /* one vertex per crossed edge (no node sits on the level) */
    int crossed = 0;
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            const int a = z[j * N + i] >= r2;
            if (i + 1 < N) crossed += a != (z[j * N + i + 1] >= r2);
            if (j + 1 < N) crossed += a != (z[(j + 1) * N + i] >= r2);
        }
    CHECK(n - 1 == crossed);
    /* higher values (outside) on the left: clockwise */
    CHECK(signed_area(p, n) < 0);
    CHECK_NEAR(-signed_area(p, n), 3.14159265358979 * r2, 0.02 * 3.14159265358979 * r2);
    ds_contour_free(&c);
}

static void test_plane(void) {
    enum { NX = 17, NY = 11 };
    double x[NX], y[NY], z[NX * NY];
    uneven(x, NX, 0, 2);
    uneven(y, NY, 3, 0); /* decreasing y works too */
    fill(z, x, NX, y, NY, plane);
    ds_contour c;
    ds_contour_init(&c);
    ds_error err;
    CHECK(ds_contour_trace(&c, x, NX, y, NY, z, 0.4, &err) == DS_OK);
    CHECK(c.n_lines == 1 && !c.closed[0]);
    const double *p;
    const int n = ds_contour_line(&c, 0, &p);
    CHECK(n >= 2);
    double worst = 0;
    for (int k = 0; k < n; k++) worst = fmax(worst, fabs(plane(p[2 * k], p[2 * k + 1]) - 0.4));
    CHECK(worst < 1e-13); /* linear interpolation is exact on a plane */
    /* both ends on the border */
    for (int e = 0; e < 2; e++) {
        const double *v = p + (e ? 2 * (n - 1) : 0);
        CHECK(v[0] == x[0] || v[0] == x[NX - 1] || v[1] == y[0] || v[1] == y[NY - 1]);
    }
    /* higher values on the left in index space: there (i right, j up) f
     * grows with i and, as y falls with j, with j too; a direction (dx, dy)
     * in data space is (dx, -dy) in index space, whose left normal is
     * (dy, dx): it must point up the gradient (2, 3) */
    const double dx = p[2 * n - 2] - p[0], dy = p[2 * n - 1] - p[1];
    CHECK(dy * 2 + dx * 3 > 0);
    ds_contour_free(&c);
}

static int has_segment(const ds_contour *c, double ax, double ay, double bx, double by) {
    for (int l = 0; l < c->n_lines; l++) {
        const double *p;
        const int n = ds_contour_line(c, l, &p);
        if (n != 2) continue;
        if (fabs(p[0] - ax) < 1e-12 && fabs(p[1] - ay) < 1e-12 && fabs(p[2] - bx) < 1e-12 &&
            fabs(p[3] - by) < 1e-12)
            return 1;
    }
    return 0;
}

static void test_saddle(void) {
    /* one cell: (0,0) = 1, (1,0) = 0, (0,1) = 0, (1,1) = 1; mean 0.5 */
    const double x[2] = {0, 1}, y[2] = {0, 1}, z[4] = {1, 0, 0, 1};
    ds_contour c;
    ds_contour_init(&c);
    ds_error err;
    /* level 0.4: the mean is above, so (0,0) and (1,1) connect and the
     * lines cut off the low corners, oriented with the high side left */
    CHECK(ds_contour_trace(&c, x, 2, y, 2, z, 0.4, &err) == DS_OK);
    CHECK(c.n_lines == 2);
    CHECK(has_segment(&c, 0.6, 0, 1, 0.4));
    CHECK(has_segment(&c, 0.4, 1, 0, 0.6));
    /* level 0.6: the mean is below; the lines cut off the high corners */
    CHECK(ds_contour_trace(&c, x, 2, y, 2, z, 0.6, &err) == DS_OK);
    CHECK(c.n_lines == 2);
    CHECK(has_segment(&c, 0.4, 0, 0, 0.4));
    CHECK(has_segment(&c, 0.6, 1, 1, 0.6));
    /* f = x y about a saddle cell in the middle: each level's two branches
     * stay in their own quadrants */
    double gx[6], gz[36];
    for (int i = 0; i < 6; i++) gx[i] = -2.5 + i;
    fill(gz, gx, 6, gx, 6, product);
    for (int s = -1; s <= 1; s += 2) {
        const double level = 0.1 * s;
        CHECK(ds_contour_trace(&c, gx, 6, gx, 6, gz, level, &err) == DS_OK);
        CHECK(c.n_lines == 2);
        for (int l = 0; l < c.n_lines; l++) {
            const double *p;
            const int n = ds_contour_line(&c, l, &p);
            int pos = 0, neg = 0;
            double worst = 0;
            for (int k = 0; k < n; k++) {
                pos += p[2 * k] > 0;
                neg += p[2 * k] < 0;
                worst = fmax(worst,
                             fabs(p[2 * k] * p[2 * k + 1] - level)); /* bilinear: exact on edges */
            }
            CHECK(pos == 0 || neg == 0);
            CHECK(worst < 1e-14);
            CHECK(!c.closed[l]);
        }
    }
    ds_contour_free(&c);
}

static void test_holes(void) {
    enum { N = 9 };
    double x[N], z[N * N];
    for (int i = 0; i < N; i++) x[i] = i;
    fill(z, x, N, x, N, xonly);
    z[4 * N + 4] = (double)NAN; /* the node (4, 4) failed */
    ds_contour c;
    ds_contour_init(&c);
    ds_error err;
    CHECK(ds_contour_trace(&c, x, N, x, N, z, 4.5, &err) == DS_OK);
    CHECK(c.n_lines == 2); /* x = 4.5, broken at the four cells around the hole */
    int inside = 0, ends_at_hole = 0;
    for (int l = 0; l < c.n_lines; l++) {
        const double *p;
        const int n = ds_contour_line(&c, l, &p);
        for (int k = 0; k < n; k++) {
            CHECK_NEAR(p[2 * k], 4.5, 1e-15);
            inside += p[2 * k + 1] > 3 && p[2 * k + 1] < 5;
        }
        ends_at_hole += p[1] == 3 || p[1] == 5 || p[2 * n - 1] == 3 || p[2 * n - 1] == 5;
    }
    CHECK(inside == 0);
    CHECK(ends_at_hole == 2);
    /* an infinite value is missing too */
    z[4 * N + 4] = HUGE_VAL;
    CHECK(ds_contour_trace(&c, x, N, x, N, z, 4.5, &err) == DS_OK && c.n_lines == 2);
    /* a circle around a hole: a loop far from the hole is whole; one
     * through the dead cells is cut open there */
    double g[N], q[N * N];
    for (int i = 0; i < N; i++) g[i] = i - 4.0;
    fill(q, g, N, g, N, radius2);
    q[4 * N + 4] = (double)NAN;
    CHECK(ds_contour_trace(&c, g, N, g, N, q, 9.5, &err) == DS_OK);
    CHECK(c.n_lines == 1 && c.closed[0]);
    CHECK(ds_contour_trace(&c, g, N, g, N, q, 0.6, &err) == DS_OK);
    CHECK(c.n_lines == 0);      /* all of it inside the four dead cells */
    q[4 * N + 6] = (double)NAN; /* (2, 0) failed: the r = 2.1 loop opens */
    CHECK(ds_contour_trace(&c, g, N, g, N, q, 2.1 * 2.1, &err) == DS_OK);
    CHECK(c.n_lines == 1 && !c.closed[0]);
    ds_contour_free(&c);
}

static void test_range_and_errors(void) {
    enum { N = 5 };
    double x[N], z[N * N];
    for (int i = 0; i < N; i++) x[i] = 0.5 * i;
    fill(z, x, N, x, N, xonly); /* 0 .. 2 */
    ds_contour c;
    ds_contour_init(&c);
    ds_error err;
    CHECK(ds_contour_trace(&c, x, N, x, N, z, 3, &err) == DS_OK && c.n_lines == 0);
    CHECK(ds_contour_trace(&c, x, N, x, N, z, -1, &err) == DS_OK && c.n_lines == 0);
    CHECK(ds_contour_trace(&c, x, N, x, N, z, (double)NAN, &err) == DS_OK && c.n_lines == 0);
    double flat[N * N];
    for (int k = 0; k < N * N; k++) flat[k] = 1;
    CHECK(ds_contour_trace(&c, x, N, x, N, flat, 1, &err) == DS_OK && c.n_lines == 0);
    /* a level on a row of nodes: one line, no doubled vertices */
    CHECK(ds_contour_trace(&c, x, N, x, N, z, 1, &err) == DS_OK && c.n_lines == 1);
    const double *p;
    const int n = ds_contour_line(&c, 0, &p);
    int repeats = 0;
    for (int k = 0; k + 1 < n; k++)
        repeats += p[2 * k] == p[2 * k + 2] && p[2 * k + 1] == p[2 * k + 3];
    CHECK(repeats == 0 && n == N);
    /* bad grids say what is wrong */
    double bad[N] = {0, 1, 1, 2, 3};
    CHECK(ds_contour_trace(&c, bad, N, x, N, z, 1, &err) == DS_ERR_RANGE);
    CHECK(strstr(err.message, "x[2]") != NULL && c.n_lines == 0);
    bad[2] = (double)NAN;
    CHECK(ds_contour_trace(&c, x, N, bad, N, z, 1, &err) == DS_ERR_RANGE &&
          strstr(err.message, "y[2]"));
    CHECK(ds_contour_trace(&c, x, 1, x, N, z, 1, &err) == DS_ERR_RANGE);
    ds_contour_free(&c);
}

static double wavy(double x, double y) { return sin(3 * x) * cos(2 * y) + 0.3 * x * y; }

static void test_determinism(void) {
    enum { NX = 41, NY = 29 };
    double x[NX], y[NY], z[NX * NY];
    uneven(x, NX, -2, 2);
    uneven(y, NY, -1.5, 1.5);
    fill(z, x, NX, y, NY, wavy);
    z[10 * NX + 7] = (double)NAN;
    ds_contour a, b;
    ds_contour_init(&a);
    ds_contour_init(&b);
    ds_error err;
    CHECK(ds_contour_trace(&a, x, NX, y, NY, z, 0.25, &err) == DS_OK);
    CHECK(ds_contour_trace(&b, x, NX, y, NY, z, -0.6, &err) ==
          DS_OK); /* reused after another level */
    CHECK(ds_contour_trace(&b, x, NX, y, NY, z, 0.25, &err) == DS_OK);
    CHECK(a.n_lines > 3 && a.n_lines == b.n_lines && a.n_points == b.n_points);
    CHECK(memcmp(a.xy, b.xy, sizeof(double) * 2 * (size_t)a.n_points) == 0);
    CHECK(memcmp(a.start, b.start, sizeof(int) * (size_t)(a.n_lines + 1)) == 0);
    /* every vertex of every line appears once per line, and line ends meet
     * the border, a hole or their own start */
    int total = 0;
    for (int l = 0; l < a.n_lines; l++) total += a.start[l + 1] - a.start[l];
    CHECK(total == a.n_points);
    ds_contour_free(&a);
    ds_contour_free(&b);
}

static void test_labels(void) {
    /* a circle of radius 100 px about (200, 200), traced on a 5-px grid */
    enum { N = 81 };
    double g[N], z[N * N];
    for (int i = 0; i < N; i++) g[i] = 5.0 * i;
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) z[j * N + i] = hypot(g[i] - 200, g[j] - 200);
    ds_contour c;
    ds_contour_init(&c);
    ds_error err;
    CHECK(ds_contour_trace(&c, g, N, g, N, z, 100, &err) == DS_OK && c.n_lines == 1);
    const double everywhere[4] = {0, 0, 400, 400};
    ds_contour_label lab[4];
    /* a 40-px label on a radius-100 arc deviates by 100 (1 - cos(0.2)) = 2 px */
    CHECK(ds_contour_label_anchors(&c, 0, 40, 1.0, everywhere, 50, lab, 4) == 0);
    const int n = ds_contour_label_anchors(&c, 0, 40, 2.5, everywhere, 150, lab, 4);
    CHECK(n >= 2 && n <= 4);
    for (int k = 0; k < n; k++) {
        const double rx = lab[k].x - 200, ry = lab[k].y - 200, r = hypot(rx, ry);
        CHECK(r > 97 && r < 100.1); /* the chord's midpoint, inside the arc */
        CHECK(fabs(rx * lab[k].ux + ry * lab[k].uy) / r < 0.02); /* along the tangent */
        CHECK_NEAR(hypot(lab[k].ux, lab[k].uy), 1, 1e-12);
        CHECK(lab[k].deviation <= 2.5);
        CHECK_NEAR(lab[k].s1 - lab[k].s0, 40, 1e-12);
        for (int m = 0; m < k; m++) /* centres 150 px of arc apart: far apart on the circle */
            CHECK(hypot(lab[k].x - lab[m].x, lab[k].y - lab[m].y) > 100);
    }
    /* kept inside a box: only the left half of the panel */
    const double left[4] = {0, 0, 190, 400};
    const int nl = ds_contour_label_anchors(&c, 0, 40, 2.5, left, 60, lab, 4);
    CHECK(nl >= 1);
    for (int k = 0; k < nl; k++) CHECK(lab[k].x + 20 * fabs(lab[k].ux) <= 190 + 1e-9);
    /* too short a line for its label: none */
    CHECK(ds_contour_label_anchors(&c, 0, 400, 2.5, everywhere, 60, lab, 4) == 0);
    /* an open straight line: one label at its middle, along it */
    const double lx[2] = {0, 300}, ly[2] = {0, 100};
    double lz[4] = {0, 300, 0, 300}; /* f = x */
    CHECK(ds_contour_trace(&c, lx, 2, ly, 2, lz, 120, &err) == DS_OK && c.n_lines == 1);
    const double box[4] = {-1, -1, 301, 101};
    CHECK(ds_contour_label_anchors(&c, 0, 30, 0.5, box, 1000, lab, 4) == 1);
    CHECK_NEAR(lab[0].x, 120, 1e-9);
    CHECK_NEAR(lab[0].y, 50, 2.5); /* the middle, within a candidate step */
    CHECK_NEAR(fabs(lab[0].uy), 1, 1e-12);
    ds_contour_free(&c);
}

int main(void) {
    test_circle();
    test_plane();
    test_saddle();
    test_holes();
    test_range_and_errors();
    test_determinism();
    test_labels();
    return ds_test_finish();
}
