/* ds_profile_view: the unrolled bottomhole profile (paper Fig. 3b), live. */
#include "ds_profile_view.h"

#include <math.h>
#include <stdio.h>

#include "ds_plot.h"
#include "ds_constants.h"

#define DEG (360.0 / DS_TWO_PI)

enum { MAX_COLS = 2048 };

/* Profile value a rotation lam (0..span) after the blade passed. */
static double path_at(const ds_profile_view_data *d, double lam) {
    if (!d->revolution || d->n < 2) return 0.0;
    double f = (1.0 - lam / DS_TWO_PI) * (d->n - 1);
    if (f <= 0) return d->revolution[0];
    if (f >= d->n - 1) return d->revolution[d->n - 1];
    int i = (int)f;
    double w = f - i;
    return d->revolution[i] * (1 - w) + d->revolution[i + 1] * w;
}

static double wrap(double a) {
    a = fmod(a, DS_TWO_PI);
    return a < 0 ? a + DS_TWO_PI : a;
}

/* Rotation since blade j last passed world angle psi, in [0, 2 pi). */
static double since_blade(const ds_profile_view_data *d, int j, double psi) {
    return wrap(d->bit_angle + DS_TWO_PI * j / d->blades - psi);
}

/* The rock surface now: the most recent pass of any blade. */
static double surface_at(const ds_profile_view_data *d, double psi) {
    double sector = DS_TWO_PI / d->blades;
    double lam = fmod(since_blade(d, 0, psi), sector);
    return path_at(d, lam);
}

void ds_profile_view_draw(ds_canvas *c, float x, float y, float w, float h,
                          const ds_profile_view_data *d, double depth_range, float fs) {
    const ds_rgba ink = ds_rgb_hex(0x1d2733, 1), grid = ds_rgb_hex(0xc8ced6, 1);
    const ds_rgba rock = ds_rgb_hex(0xd2b48a, 1), rock_edge = ds_rgb_hex(0x7a5a30, 1);
    const ds_rgba ghost = ds_rgb_hex(0x8a6d3b, 0.45f), blade = ds_rgb_hex(0x5f7389, 1);
    const ds_rgba accent = ds_rgb_hex(0xc0392b, 1);
    ds_text_style title = {fs * 1.05f, DS_ALIGN_LEFT, DS_VALIGN_TOP, 0.0f};
    ds_text_style tick_x = {fs * 0.9f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0.0f};
    ds_text_style tick_y = {fs * 0.9f, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0.0f};
    ds_text_style ylab = {fs * 0.9f, DS_ALIGN_CENTER, DS_VALIGN_BOTTOM, 1.5707963f};

    ds_canvas_fill_rect(c, x, y, w, h, ds_rgb_hex(0xffffff, 1));
    ds_canvas_text(c,
                   "Bottomhole profile unrolled: angle around the hole (rock frame) vs. depth; "
                   "earlier passes faint",
                   x + 8, y + 6, &title, ink);
    float px = x + 4.2f * fs, py = y + 2.3f * fs, pw = w - 4.2f * fs - 10, ph = h - 2.3f * fs - 2.2f * fs;
    if (pw < 20 || ph < 20) return;

    /* depth axis [mm], down: the relief plus room for the blades above */
    double relief = depth_range > 0 ? depth_range : 1e-4;
    for (int k = 0; k < d->n; k++)
        if (d->revolution && -d->revolution[k] > relief && k >= d->n - 1 - d->n / d->blades)
            relief = -d->revolution[k];
    double top = -1.45 * relief * 1e3, bottom = 0.45 * relief * 1e3;
    ds_transform t = ds_transform_data_to_rect(0.0, 360.0, bottom, top, (double)px, (double)py,
                                               (double)pw, (double)ph);
#define TX(a) ((float)((a) * t.sx + t.tx))
#define TY(v) ((float)((v) * t.sy + t.ty))

    /* grid and ticks */
    ds_line_style gs = ds_line_solid(1.0f, grid);
    char buf[48];
    for (int a = 0; a <= 360; a += 60) {
        ds_canvas_line(c, TX(a), py, TX(a), py + ph, &gs);
        snprintf(buf, sizeof buf, "%d\\deg", a);
        ds_canvas_text(c, buf, TX(a), py + ph + 4, &tick_x, ink);
    }
    ds_ticks yt;
    if (ds_plot_ticks(top, bottom, 4, &yt) == DS_OK)
        for (int i = 0; i < yt.count; i++) {
            double v = ds_plot_tick_value(&yt, i);
            ds_canvas_line(c, px, TY(v), px + pw, TY(v), &gs);
            ds_plot_tick_label(&yt, i, buf, sizeof buf);
            ds_canvas_text(c, buf, px - 5, TY(v), &tick_y, ink);
        }
    ds_canvas_text(c, "depth [mm]", x + 1.0f * fs, py + 0.5f * ph, &ylab, ink);

    ds_canvas_push_clip(c, px, py, pw, ph);
    /* rock: vertical strips from the surface down, one per column pair */
    int cols = (int)(pw / 3);
    if (cols > MAX_COLS) cols = MAX_COLS;
    if (cols < 8) cols = 8;
    float edge[2 * (MAX_COLS + 1)];
    for (int i = 0; i <= cols; i++) {
        double a = DS_TWO_PI * i / cols;
        edge[2 * i] = TX(a * DEG);
        edge[2 * i + 1] = TY(surface_at(d, a) * 1e3);
    }
    for (int i = 0; i < cols; i++) {
        float q[8] = {edge[2 * i], edge[2 * i + 1], edge[2 * i + 2], edge[2 * i + 3],
                      edge[2 * i + 2], py + ph, edge[2 * i], py + ph};
        ds_canvas_fill_convex(c, q, 4, rock);
    }
    /* the steps at the blades are vertical: redraw the edge through them */
    ds_line_style es = ds_line_solid(2.0f, rock_edge), gh = ds_line_solid(1.2f, ghost);
    for (int j = 0; j < d->blades; j++) {
        /* earlier passes of blade j: where it was lam ago, for lam beyond
         * 2 pi/n (later blades have cut below it since) */
        float pts[2 * (MAX_COLS + 1)];
        int np = 0;
        double bj = wrap(d->bit_angle + DS_TWO_PI * j / d->blades), sector = DS_TWO_PI / d->blades;
        int steps = (int)(0.5 * cols * (1.0 - 1.0 / d->blades));
        for (int i = 0; i <= steps; i++) {
            double lam = sector + (DS_TWO_PI - sector) * i / (steps > 0 ? steps : 1);
            float gx = TX(wrap(bj - lam) * DEG), gy = TY(path_at(d, lam) * 1e3);
            if (np > 0 && gx > pts[2 * np - 2]) { /* wrapped below 0 deg */
                if (np > 1) ds_canvas_polyline(c, pts, np, &gh);
                np = 0;
            }
            pts[2 * np] = gx;
            pts[2 * np + 1] = gy;
            np++;
        }
        if (np > 1) ds_canvas_polyline(c, pts, np, &gh);
    }
    {
        float pts[2 * (MAX_COLS + 1 + 2 * 64)];
        int np = 0;
        for (int i = 0; i <= cols; i++) {
            double a0 = DS_TWO_PI * i / cols;
            pts[2 * np] = edge[2 * i];
            pts[2 * np + 1] = edge[2 * i + 1];
            np++;
            if (i == cols) break;
            double a1 = DS_TWO_PI * (i + 1) / cols;
            for (int j = 0; j < d->blades && np < MAX_COLS + 1 + 2 * 64 - 2; j++) {
                double b = wrap(d->bit_angle + DS_TWO_PI * j / d->blades);
                if (b > a0 && b <= a1) {
                    double sector = DS_TWO_PI / d->blades;
                    pts[2 * np] = TX(b * DEG);
                    pts[2 * np + 1] = TY(path_at(d, 0.0) * 1e3);
                    np++;
                    pts[2 * np] = TX(b * DEG);
                    pts[2 * np + 1] = TY(path_at(d, sector) * 1e3);
                    np++;
                }
            }
        }
        ds_canvas_polyline(c, pts, np, &es);
    }
    /* bit level */
    ds_line_style zs = ds_line_solid(1.0f, ds_rgb_hex(0x5f7389, 1));
    zs.dash[0] = 5;
    zs.dash[1] = 4;
    zs.n_dash = 2;
    ds_canvas_line(c, px, TY(0), px + pw, TY(0), &zs);
    /* blades: from the blade tips up; the cutter face leads */
    float bw = fmaxf(5.0f, 0.012f * pw);
    int marked = -1;
    double best = 1e9;
    for (int j = 0; j < d->blades; j++) {
        double b = wrap(d->bit_angle + DS_TWO_PI * j / d->blades) * DEG;
        float bx = TX(b);
        ds_canvas_fill_rect(c, bx - bw, py, bw, TY(0) - py, blade);
        ds_canvas_fill_rect(c, bx - 2, TY(0) - 0.35f * (TY(0) - py), 3, 0.35f * (TY(0) - py),
                            ds_rgb_hex(0x30353d, 1));
        double dist = fabs(b - 110.0);
        if (dist < best) {
            best = dist;
            marked = j;
        }
    }
    ds_canvas_pop_clip(c);

    /* d_n in front of one blade */
    if (marked >= 0) {
        double b = wrap(d->bit_angle + DS_TWO_PI * marked / d->blades) * DEG;
        double dn_mm = -path_at(d, DS_TWO_PI / d->blades) * 1e3 + path_at(d, 0.0) * 1e3;
        float ax = TX(b) + 10, y0 = TY(path_at(d, 0.0) * 1e3),
              y1 = TY(path_at(d, DS_TWO_PI / d->blades) * 1e3);
        ds_line_style as = ds_line_solid(1.6f, accent);
        ds_canvas_line(c, ax, y0, ax, y1, &as);
        if (fabsf(y0 - y1) > 8) {
            ds_canvas_fill_triangle(c, ax, y0, ax - 3.5f, y0 - 6, ax + 3.5f, y0 - 6, accent);
            ds_canvas_fill_triangle(c, ax, y1, ax - 3.5f, y1 + 6, ax + 3.5f, y1 + 6, accent);
        }
        ds_canvas_line(c, ax - 5, y1, ax + 18, y1, &as);
        snprintf(buf, sizeof buf, "d_n = %.3f mm", d->doc > 0 ? d->doc * 1e3 : dn_mm);
        ds_canvas_text(c, buf, ax + 6, fminf(y0, y1) - 4,
                       &(ds_text_style){fs, DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0.0f}, accent);
    }
    /* direction of rotation */
    {
        float ax0 = px + pw - 8.6f * fs, ay = y + 6 + 0.5f * fs;
        ds_line_style as = ds_line_solid(1.6f, ink);
        ds_canvas_fill_rect(c, ax0 - 4, ay - 0.7f * fs, 9.5f * fs, 1.4f * fs,
                            ds_rgb_hex(0xffffff, 0.85f));
        ds_canvas_text(c, "blades move", ax0, ay,
                       &(ds_text_style){fs * 0.9f, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f}, ink);
        float lx = ax0 + 5.6f * fs;
        ds_canvas_line(c, lx, ay, lx + 2.8f * fs, ay, &as);
        ds_canvas_fill_triangle(c, lx + 3.2f * fs, ay, lx + 2.5f * fs, ay - 4, lx + 2.5f * fs,
                                ay + 4, ink);
    }
    ds_canvas_stroke_rect(c, px - 0.5f, py - 0.5f, pw + 1, ph + 1, 1.0f, ink);
#undef TX
#undef TY
}
