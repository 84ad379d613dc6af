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

/* What the parts of the view share: where it is, its data -> pixel
 * transform and the data. */
typedef struct view {
    ds_canvas *c;
    const ds_profile_view_data *d;
    ds_transform t;
    float x, y, px, py, pw, ph; /* the view's corner, then its plot area [px] */
    float fs;                   /* font size [px] */
} view;

static float tx(const view *v, double angle_deg) { return (float)(angle_deg * v->t.sx + v->t.tx); }
static float ty(const view *v, double depth_mm) { return (float)(depth_mm * v->t.sy + v->t.ty); }

static ds_rgba ink(void) { return ds_rgb_hex(0x1d2733, 1); }

/* Grid lines and tick labels: angle every 60 degrees, depth in mm. */
static void draw_axes(const view *v, double top, double bottom) {
    const ds_text_style tick_x = {v->fs * 0.9f, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0.0f};
    const ds_text_style tick_y = {v->fs * 0.9f, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0.0f};
    const ds_text_style ylab = {v->fs * 0.9f, DS_ALIGN_CENTER, DS_VALIGN_BOTTOM, 1.5707963f};
    ds_line_style gs = ds_line_solid(1.0f, ds_rgb_hex(0xc8ced6, 1));
    char buf[48];
    for (int a = 0; a <= 360; a += 60) {
        ds_canvas_line(v->c, tx(v, a), v->py, tx(v, a), v->py + v->ph, &gs);
        snprintf(buf, sizeof buf, "%d\\deg", a);
        ds_canvas_text(v->c, buf, tx(v, a), v->py + v->ph + 4, &tick_x, ink());
    }
    /* four depth ticks, fewer where their labels would touch (large text) */
    int target = (int)(v->ph / (2.0f * tick_y.size));
    target = target < 2 ? 2 : target > 4 ? 4 : target;
    ds_ticks yt;
    if (ds_plot_ticks(top, bottom, target, &yt) == DS_OK)
        for (int i = 0; i < yt.count; i++) {
            double val = ds_plot_tick_value(&yt, i);
            ds_canvas_line(v->c, v->px, ty(v, val), v->px + v->pw, ty(v, val), &gs);
            ds_plot_tick_label(&yt, i, buf, sizeof buf);
            ds_canvas_text(v->c, buf, v->px - 5, ty(v, val), &tick_y, ink());
        }
    ds_canvas_text(v->c, "depth [mm]", v->x + 1.0f * v->fs, v->py + 0.5f * v->ph, &ylab, ink());
}

/* The rock below the current surface, the faint earlier passes of every
 * blade, and the surface's edge with the vertical steps at the blades. */
static void draw_rock(const view *v, int cols) {
    const ds_profile_view_data *d = v->d;
    ds_canvas *c = v->c;
    const ds_rgba rock = ds_rgb_hex(0xd2b48a, 1), rock_edge = ds_rgb_hex(0x7a5a30, 1);
    const ds_rgba ghost = ds_rgb_hex(0x8a6d3b, 0.45f);
    /* vertical strips from the surface down, one per column pair */
    float edge[2 * (MAX_COLS + 1)];
    for (int i = 0; i <= cols; i++) {
        double a = DS_TWO_PI * i / cols;
        edge[2 * i] = tx(v, a * DEG);
        edge[2 * i + 1] = ty(v, surface_at(d, a) * 1e3);
    }
    for (int i = 0; i < cols; i++) {
        float q[8] = {edge[2 * i],     edge[2 * i + 1], edge[2 * i + 2], edge[2 * i + 3],
                      edge[2 * i + 2], v->py + v->ph,   edge[2 * i],     v->py + v->ph};
        ds_canvas_fill_convex(c, q, 4, rock);
    }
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
            float gx = tx(v, wrap(bj - lam) * DEG), gy = ty(v, path_at(d, lam) * 1e3);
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
    /* the steps at the blades are vertical: the edge runs through them */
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
                pts[2 * np] = tx(v, b * DEG);
                pts[2 * np + 1] = ty(v, path_at(d, 0.0) * 1e3);
                np++;
                pts[2 * np] = tx(v, b * DEG);
                pts[2 * np + 1] = ty(v, path_at(d, sector) * 1e3);
                np++;
            }
        }
    }
    ds_canvas_polyline(c, pts, np, &es);
}

/* The bit level and the blades, from their tips up (the cutter face
 * leads); returns the blade nearest 110 degrees, which carries the depth of
 * cut's marker. */
static int draw_blades(const view *v) {
    const ds_profile_view_data *d = v->d;
    ds_line_style zs = ds_line_solid(1.0f, ds_rgb_hex(0x5f7389, 1));
    zs.dash[0] = 5;
    zs.dash[1] = 4;
    zs.n_dash = 2;
    ds_canvas_line(v->c, v->px, ty(v, 0), v->px + v->pw, ty(v, 0), &zs);
    float bw = fmaxf(5.0f, 0.012f * v->pw);
    int marked = -1;
    double best = 1e9;
    for (int j = 0; j < d->blades; j++) {
        double b = wrap(d->bit_angle + DS_TWO_PI * j / d->blades) * DEG;
        float bx = tx(v, b), y0 = ty(v, 0);
        ds_canvas_fill_rect(v->c, bx - bw, v->py, bw, y0 - v->py, ds_rgb_hex(0x5f7389, 1));
        ds_canvas_fill_rect(v->c, bx - 2, y0 - 0.35f * (y0 - v->py), 3, 0.35f * (y0 - v->py),
                            ds_rgb_hex(0x30353d, 1));
        double dist = fabs(b - 110.0);
        if (dist < best) {
            best = dist;
            marked = j;
        }
    }
    return marked;
}

/* d_n in front of blade j: a double arrow from the rock it cuts down to
 * the step the blade ahead left. */
static void draw_doc_marker(const view *v, int j) {
    const ds_profile_view_data *d = v->d;
    const ds_rgba accent = ds_rgb_hex(0xc0392b, 1);
    double b = wrap(d->bit_angle + DS_TWO_PI * j / d->blades) * DEG;
    double dn_mm = -path_at(d, DS_TWO_PI / d->blades) * 1e3 + path_at(d, 0.0) * 1e3;
    float ax = tx(v, b) + 10, y0 = ty(v, path_at(d, 0.0) * 1e3),
          y1 = ty(v, path_at(d, DS_TWO_PI / d->blades) * 1e3);
    ds_line_style as = ds_line_solid(1.6f, accent);
    ds_canvas_line(v->c, ax, y0, ax, y1, &as);
    if (fabsf(y0 - y1) > 8) {
        ds_canvas_fill_triangle(v->c, ax, y0, ax - 3.5f, y0 - 6, ax + 3.5f, y0 - 6, accent);
        ds_canvas_fill_triangle(v->c, ax, y1, ax - 3.5f, y1 + 6, ax + 3.5f, y1 + 6, accent);
    }
    ds_canvas_line(v->c, ax - 5, y1, ax + 18, y1, &as);
    char buf[48];
    snprintf(buf, sizeof buf, "d_n = %.3f mm", d->doc > 0 ? d->doc * 1e3 : dn_mm);
    ds_canvas_text(v->c, buf, ax + 6, fminf(y0, y1) - 4,
                   &(ds_text_style){v->fs, DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0.0f}, accent);
}

/* "blades move ->" in the title row's right corner. */
static void draw_rotation_arrow(const view *v) {
    const float fs = v->fs, ax0 = v->px + v->pw - 8.6f * fs, ay = v->y + 6 + 0.5f * fs;
    ds_line_style as = ds_line_solid(1.6f, ink());
    ds_canvas_fill_rect(v->c, ax0 - 4, ay - 0.7f * fs, 9.5f * fs, 1.4f * fs,
                        ds_rgb_hex(0xffffff, 0.85f));
    ds_canvas_text(v->c, "blades move", ax0, ay,
                   &(ds_text_style){fs * 0.9f, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f}, ink());
    float lx = ax0 + 5.6f * fs;
    ds_canvas_line(v->c, lx, ay, lx + 2.8f * fs, ay, &as);
    ds_canvas_fill_triangle(v->c, lx + 3.2f * fs, ay, lx + 2.5f * fs, ay - 4, lx + 2.5f * fs,
                            ay + 4, ink());
}

void ds_profile_view_draw(ds_canvas *c, float x, float y, float w, float h,
                          const ds_profile_view_data *d, double depth_range, float fs) {
    ds_text_style title = {fs * 1.05f, DS_ALIGN_LEFT, DS_VALIGN_TOP, 0.0f};
    /* the longest title that ends before "blades move" (large text, narrow frames) */
    static const char *const titles[] = {
        ("Bottomhole profile unrolled: angle around the hole (rock frame) vs. depth; "
         "earlier passes faint"),
        "Bottomhole profile unrolled (rock frame); earlier passes faint",
        "Bottomhole profile unrolled"};
    const float room = w - 8.6f * fs - 30; /* to the arrow's box, less a gap */
    int t = 0;
    while (t < 2 && ds_font_measure(titles[t], title.size).width > room) t++;
    ds_canvas_text(c, titles[t], x + 8, y + 6, &title, ink());
    view v = {c,
              d,
              {0, 0, 0, 0},
              x,
              y,
              x + 4.2f * fs,
              y + 2.3f * fs,
              w - 4.2f * fs - 10,
              h - 2.3f * fs - 2.2f * fs,
              fs};
    if (v.pw < 20 || v.ph < 20) return;

    /* depth axis [mm], down: the relief plus room for the blades above */
    double relief = depth_range > 0 ? depth_range : 1e-4;
    for (int k = 0; k < d->n; k++)
        if (d->revolution && -d->revolution[k] > relief && k >= d->n - 1 - d->n / d->blades)
            relief = -d->revolution[k];
    double top = -1.45 * relief * 1e3, bottom = 0.45 * relief * 1e3;
    v.t = ds_transform_data_to_rect(0.0, 360.0, bottom, top, (double)v.px, (double)v.py,
                                    (double)v.pw, (double)v.ph);
    draw_axes(&v, top, bottom);

    ds_canvas_push_clip(c, v.px, v.py, v.pw, v.ph);
    int cols = (int)(v.pw / 3);
    if (cols > MAX_COLS) cols = MAX_COLS;
    if (cols < 8) cols = 8;
    draw_rock(&v, cols);
    int marked = draw_blades(&v);
    ds_canvas_pop_clip(c);

    if (marked >= 0) draw_doc_marker(&v, marked);
    draw_rotation_arrow(&v);
    ds_canvas_stroke_rect(c, v.px - 0.5f, v.py - 0.5f, v.pw + 1, v.ph + 1, 1.0f, ink());
}
