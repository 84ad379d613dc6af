/* ds_polyline_simplify: see render/polyline.h. */
#include "polyline.h"

#include <string.h>

/* Is every point of orig[j0 .. j1] within tol of the segment a-b? */
static int near_chord(const float *orig, int j0, int j1, float ax, float ay, float bx, float by,
                      float tol) {
    float dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    for (int j = j0; j <= j1; j++) {
        float px = orig[2 * j] - ax, py = orig[2 * j + 1] - ay;
        float along = px * dx + py * dy;
        if (len2 < 1e-12f || along < 0 || along > len2) { /* beyond an end: distance to it */
            float ex = along > len2 ? px - dx : px, ey = along > len2 ? py - dy : py;
            if (ex * ex + ey * ey > tol * tol) return 0;
        } else {
            float cross = px * dy - py * dx;
            if (cross * cross > tol * tol * len2) return 0;
        }
    }
    return 1;
}

int ds_polyline_simplify(float *xy, int n, float tol) {
    enum { MAX = 64 };
    if (n <= 2 || n > MAX) return n;
    float orig[2 * MAX];
    memcpy(orig, xy, sizeof(float) * 2 * (size_t)n);
    int m = 1, last = 0; /* kept: xy[0 .. m); the last kept is orig[last] */
    for (int i = 1; i + 1 < n; i++) {
        if (near_chord(orig, last + 1, i, orig[2 * last], orig[2 * last + 1], orig[2 * (i + 1)],
                       orig[2 * (i + 1) + 1], tol))
            continue; /* orig[i] can go: the chord to i + 1 passes within tol of it all */
        xy[2 * m] = orig[2 * i];
        xy[2 * m + 1] = orig[2 * i + 1];
        m++;
        last = i;
    }
    xy[2 * m] = orig[2 * (n - 1)];
    xy[2 * m + 1] = orig[2 * (n - 1) + 1];
    return m + 1;
}
