/* ds_canvas through a real OSMesa context: lines, joins, dashes, fills,
 * alpha, clipping, draw order, markers and text land where they should.
 * Checks are tolerant of anti-aliasing so they survive Mesa updates. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "ds_canvas.h"
#include "ds_gl.h"
#include "ds_png.h"
#include "ds_test.h"
#include "polyline.h"

enum { W = 240, H = 160 };
static unsigned char img[W * H * 3];
static const ds_rgba WHITE = {1, 1, 1, 1}, BLACK = {0, 0, 0, 1};

static const unsigned char *px(int x, int y) { return img + ((size_t)y * W + (size_t)x) * 3; }
static int lum(int x, int y) { return (px(x, y)[0] + px(x, y)[1] + px(x, y)[2]) / 3; }
static int dark(int x, int y) { return lum(x, y) < 60; }
static int white(int x, int y) { return lum(x, y) > 245; }
static int near_rgb(int x, int y, int r, int g, int b, int tol) {
    const unsigned char *p = px(x, y);
    return abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
}

/* Flushes the canvas, reads the image back and saves it for inspection. */
static void finish(ds_gl *gl, ds_canvas *c, const char *name) {
    ds_error err;
    CHECK(ds_canvas_flush(c, &err) == DS_OK);
    CHECK(ds_gl_read_rgb(gl, img, &err) == DS_OK);
    const char *bin = getenv("DS_BINARY_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/test_canvas_%s.png", bin ? bin : ".", name);
    CHECK(ds_png_write_rgb(path, img, W, H, 0, NULL, &err) == DS_OK);
}

static void start(ds_gl *gl, ds_canvas *c) {
    ds_gl_bind(gl);
    ds_canvas_begin(c, W, H);
    ds_canvas_clear(c, WHITE);
}

static void test_lines(ds_gl *gl, ds_canvas *c) {
    start(gl, c);
    ds_line_style s = ds_line_solid(3.0f, BLACK);
    ds_canvas_line(c, 20, 30, 200, 30, &s); /* covers y 28.5 .. 31.5 */
    /* a sharp V: with butt-ended segments the apex would have a notch */
    float v[6] = {40, 140, 60, 60, 80, 140};
    ds_line_style thick = ds_line_solid(8.0f, BLACK);
    ds_canvas_polyline(c, v, 3, &thick);
    /* a NaN breaks a polyline */
    float gap[10] = {120, 60, 160, 60, (float)NAN, (float)NAN, 190, 60, 220, 60};
    ds_canvas_polyline(c, gap, 5, &s);
    /* a dashed line, pattern 10 on 10 off from x = 20 */
    ds_line_style d = ds_line_solid(2.0f, BLACK);
    d.dash[0] = 10;
    d.dash[1] = 10;
    d.n_dash = 2;
    ds_canvas_line(c, 20, 100, 220, 100, &d);
    /* the pattern continues across a polyline's vertices */
    float bent[6] = {120, 120, 135, 120, 220, 120};
    ds_canvas_polyline(c, bent, 3, &d);
    finish(gl, c, "lines");

    int covered = 1, clear_above = 1;
    for (int x = 25; x <= 195; x++) {
        covered &= dark(x, 29) && dark(x, 30);
        clear_above &= white(x, 26) && white(x, 33);
    }
    CHECK(covered);
    CHECK(clear_above);
    CHECK(white(16, 30) && white(204, 30));       /* round caps end 1.5 px beyond */
    CHECK(lum(28, 28) > 60 && lum(28, 28) < 230); /* anti-aliased edge row */
    /* round join: 2 px beyond the apex along the bisector is still ink */
    CHECK(dark(60, 58));
    CHECK(white(60, 50));
    CHECK(dark(60, 62) && dark(47, 110) && dark(72, 110));
    CHECK(white(60, 110)); /* inside the V */
    /* gap where the NaN was */
    CHECK(dark(140, 60) && white(175, 60) && dark(200, 60));
    /* dashes: on at 20..30, 40..50, ..., off at 30..40, ... */
    int on_ok = 1, off_ok = 1;
    for (int k = 0; k < 10; k++) {
        on_ok &= dark(25 + 20 * k, 100);
        off_ok &= white(35 + 20 * k, 100);
    }
    CHECK(on_ok);
    CHECK(off_ok);
    int runs = 0;
    for (int x = 10; x < 230; x++) runs += dark(x, 100) && !dark(x - 1, 100);
    CHECK(runs == 10);
    /* across the vertex at x = 135: dashes 120..130, 140..150, ... */
    CHECK(dark(125, 120) && white(135, 120) && dark(145, 120) && white(155, 120));
}

static void test_fills(ds_gl *gl, ds_canvas *c) {
    start(gl, c);
    ds_canvas_fill_rect(c, 50, 20, 40, 20, ds_rgb_hex(0xff0000, 1));
    ds_canvas_fill_rect(c, 110, 20, 40, 20, ds_rgb_hex(0x000000, 0.5f)); /* half black */
    /* draw order: red, then (clipped) blue, then green on top of both */
    ds_canvas_fill_rect(c, 20, 60, 60, 40, ds_rgb_hex(0xff0000, 1));
    ds_canvas_push_clip(c, 40, 0, 200, 160);
    ds_canvas_fill_rect(c, 30, 70, 60, 40, ds_rgb_hex(0x0000ff, 1));
    ds_canvas_pop_clip(c);
    ds_canvas_fill_rect(c, 60, 80, 40, 40, ds_rgb_hex(0x00ff00, 1));
    ds_canvas_stroke_rect(c, 120, 60, 50, 40, 2, BLACK);
    ds_canvas_fill_triangle(c, 190, 60, 230, 60, 190, 100, ds_rgb_hex(0x0000ff, 1));
    /* clipped thick line: only x >= 100 of it may show */
    ds_canvas_push_clip(c, 100, 120, 140, 40);
    ds_canvas_push_clip(c, 0, 130, 500, 20); /* nested: intersection 100..240 x 130..150 */
    ds_line_style s = ds_line_solid(30.0f, BLACK);
    ds_canvas_line(c, 0, 140, 240, 140, &s);
    ds_canvas_pop_clip(c);
    ds_canvas_pop_clip(c);
    ds_canvas_fill_rect(c, 5, 150, 10, 5, BLACK); /* after the pops: not clipped */
    finish(gl, c, "fills");

    CHECK(near_rgb(51, 21, 255, 0, 0, 2) && near_rgb(89, 39, 255, 0, 0, 2) &&
          near_rgb(70, 30, 255, 0, 0, 2));
    CHECK(white(48, 30) && white(92, 30) && white(70, 18) && white(70, 42));
    CHECK(near_rgb(130, 30, 128, 128, 128, 3)); /* straight alpha 0.5 over white */
    CHECK(near_rgb(25, 65, 255, 0, 0, 2));      /* red alone */
    CHECK(near_rgb(35, 90, 255, 0, 0, 2));      /* blue clipped away left of x = 40 */
    CHECK(near_rgb(45, 90, 0, 0, 255, 2));      /* blue over red */
    CHECK(near_rgb(70, 90, 0, 255, 0, 2));      /* green over blue */
    CHECK(near_rgb(95, 115, 0, 255, 0, 2));
    /* outline inside the rect: x 120..122 ink, 123 clear */
    CHECK(dark(120, 80) && dark(121, 80) && white(123, 80) && white(145, 80));
    CHECK(dark(168, 80) && dark(169, 80) && white(166, 80) && white(171, 80));
    CHECK(dark(145, 60) && dark(145, 99) && white(145, 58) && white(145, 101));
    CHECK(near_rgb(195, 65, 0, 0, 255, 2) && white(225, 95));
    /* clipping */
    CHECK(white(90, 140) && white(98, 140) && dark(102, 140) && dark(230, 140));
    CHECK(white(150, 128) && dark(150, 131) && dark(150, 148) && white(150, 151));
    CHECK(dark(10, 152));
}

static void test_markers_and_text(ds_gl *gl, ds_canvas *c) {
    start(gl, c);
    const ds_marker kinds[6] = {DS_MARKER_CIRCLE,  DS_MARKER_SQUARE, DS_MARKER_TRIANGLE,
                                DS_MARKER_DIAMOND, DS_MARKER_PLUS,   DS_MARKER_CROSS};
    for (int i = 0; i < 6; i++)
        ds_canvas_marker(c, kinds[i], 20.0f + 30.0f * (float)i, 20, 12, BLACK);
    ds_canvas_fill_circle(c, 200, 20, 8, ds_rgb_hex(0xff0000, 1));
    const char *label = "Hello, T_{bit} \\Omega";
    ds_text_style st = {20.0f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
    const float tx = 20, ty = 100;
    ds_canvas_text(c, label, tx, ty, &st, BLACK);
    finish(gl, c, "markers_text");

    for (int i = 0; i < 6; i++) {
        int x = 20 + 30 * i;
        CHECK(dark(x, 20)); /* centre inked */
        CHECK(white(x - 10, 20) && white(x + 10, 20) && white(x, 10) && white(x, 30));
    }
    CHECK(!white(20 + 30 * 1 + 4, 24));                               /* square fills its corner */
    CHECK(white(20 + 30 * 3 + 4, 24));                                /* a diamond does not */
    CHECK(white(20 + 30 * 4 + 4, 24) && !white(20 + 30 * 5 + 3, 23)); /* plus vs cross */
    CHECK(near_rgb(200, 20, 255, 0, 0, 2) && white(200, 10) && white(210, 20));

    ds_text_metrics m = ds_font_measure(label, st.size);
    CHECK(m.width > 50 && m.ascent > 5);
    float margin = ds_font_stroke_width(st.size) + 2.0f;
    int inside = 0, outside = 0;
    for (int y = 40; y < H; y++)
        for (int x = 0; x < W; x++) {
            int in = (float)x >= tx - margin && (float)x <= tx + m.width + margin &&
                     (float)y >= ty - m.ascent - margin && (float)y <= ty + m.descent + margin;
            if (!white(x, y)) {
                if (in)
                    inside++;
                else
                    outside++;
            }
        }
    printf("text: %.1f x (%.1f + %.1f) px box, %d inked pixels inside, %d outside\n",
           (double)m.width, (double)m.ascent, (double)m.descent, inside, outside);
    CHECK(inside > 100);
    CHECK(outside == 0);
}

static void test_errors_and_reuse(ds_gl *gl, ds_canvas *c) {
    ds_error err;
    start(gl, c);
    for (int i = 0; i <= DS_CANVAS_CLIP_DEPTH; i++) ds_canvas_push_clip(c, 0, 0, 10, 10);
    CHECK(ds_canvas_flush(c, &err) == DS_ERR_RANGE);
    CHECK(strstr(err.message, "clip") != NULL);
    /* begin resets everything, including the error */
    start(gl, c);
    CHECK(ds_canvas_flush(c, &err) == DS_OK);
    /* transform: data [0, 10] x [0, 1] onto the rect (20, 20, 200, 100), y up */
    ds_canvas_set_transform(c, ds_transform_data_to_rect(0, 10, 0, 1, 20, 20, 200, 100));
    double x[2] = {0, 10}, y[2] = {0, 1};
    ds_line_style s = ds_line_solid(4.0f, BLACK);
    ds_canvas_polyline_xy(c, x, y, 2, &s); /* from (20, 120) to (220, 20) */
    ds_canvas_fill_rect(c, 5, 0.5f, 1, 0.2f, ds_rgb_hex(0xff0000, 1)); /* (120..140, 50..70) */
    CHECK(ds_canvas_pending_vertices(c) == 8);
    finish(gl, c, "transform");
    CHECK(ds_canvas_pending_vertices(c) == 0);
    CHECK(dark(21, 119) && dark(120, 70) && dark(219, 21) && white(120, 100));
    CHECK(near_rgb(130, 52, 255, 0, 0, 2) && white(130, 47) && white(142, 50));
}

/* Distance from (px, py) to the polyline xy[0 .. n). */
static float polyline_distance(const float *xy, int n, float px, float py) {
    float best = 1e30f;
    for (int i = 0; i + 1 < n; i++) {
        float ax = xy[2 * i], ay = xy[2 * i + 1], dx = xy[2 * i + 2] - ax, dy = xy[2 * i + 3] - ay;
        float len2 = dx * dx + dy * dy, t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        float ex = ax + t * dx - px, ey = ay + t * dy - py, d = sqrtf(ex * ex + ey * ey);
        if (d < best) best = d;
    }
    return best;
}

/* Glyph polylines are simplified before drawing: the shape stays within
 * the tolerance, corners and turnarounds stay, short ones are untouched. */
static void test_polyline_simplify(void) {
    float line[10] = {0, 0, 1, 0, 2, 0, 3, 0, 4, 0};
    CHECK(ds_polyline_simplify(line, 5, 0.15f) == 2 && line[2] == 4 && line[3] == 0);
    float turn[6] = {0, 0, 10, 0, 5, 0}; /* out and back along one line */
    CHECK(ds_polyline_simplify(turn, 3, 0.15f) == 3 && turn[2] == 10);
    float corner[6] = {0, 0, 5, 0, 5, 5};
    CHECK(ds_polyline_simplify(corner, 3, 0.15f) == 3);
    float two[4] = {1, 2, 3, 4};
    CHECK(ds_polyline_simplify(two, 2, 0.15f) == 2 && two[0] == 1 && two[3] == 4);
    /* a circle of radius 5 px in 48 points: fewer points, the same shape */
    enum { N = 48 };
    float arc[2 * N], orig[2 * N];
    for (int i = 0; i < N; i++) {
        float a = 6.2831853f * (float)i / (float)(N - 1);
        arc[2 * i] = orig[2 * i] = 5.0f * cosf(a);
        arc[2 * i + 1] = orig[2 * i + 1] = 5.0f * sinf(a);
    }
    int m = ds_polyline_simplify(arc, N, 0.15f);
    CHECK(m < N / 2 && m > 4);
    float worst = 0;
    for (int i = 0; i < N; i++) {
        float d = polyline_distance(arc, m, orig[2 * i], orig[2 * i + 1]);
        if (d > worst) worst = d;
    }
    CHECK(worst <= 0.15f + 1e-5f);
    printf("circle r = 5 px: %d of %d points kept, farthest dropped point %.3f px off\n", m, N,
           (double)worst);
    /* more than 64 points: left alone */
    float many[2 * 70];
    for (int i = 0; i < 70; i++) {
        many[2 * i] = (float)i;
        many[2 * i + 1] = 0;
    }
    CHECK(ds_polyline_simplify(many, 70, 0.15f) == 70);
}

int main(void) {
    DS_RUN(test_polyline_simplify);
    ds_error err;
    ds_gl *gl = NULL;
    if (ds_gl_create(W, H, 4, &gl, &err) != DS_OK) {
        fprintf(stderr, "cannot create a GL context: %s\n", err.message);
        CHECK(0); /* CI has OSMesa: fail, never skip */
        return ds_test_finish();
    }
    ds_canvas *c = NULL;
    CHECK(ds_canvas_create(gl, &c, &err) == DS_OK);
    if (!c) {
        fprintf(stderr, "%s\n", err.message);
        ds_gl_free(gl);
        return ds_test_finish();
    }
    test_lines(gl, c);
    test_fills(gl, c);
    test_markers_and_text(gl, c);
    test_errors_and_reuse(gl, c);
    ds_canvas_free(c);
    ds_gl_free(gl);
    return ds_test_finish();
}
