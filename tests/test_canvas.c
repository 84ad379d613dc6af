/* ds_canvas: lines, joins, dashes, fills, alpha, clipping, draw order,
 * markers and text land where they should, read back from the canvas's
 * image; the bytes are the same whatever the flushes and the threads. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ds_canvas.h"
#include "ds_png.h"
#include "ds_test.h"
#include "glyph_atlas.h"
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
static void finish(ds_canvas *c, const char *name) {
    ds_error err;
    CHECK(ds_canvas_flush(c, &err) == DS_OK);
    ds_canvas_read_rgb(c, img);
    const char *bin = getenv("DS_BINARY_DIR");
    char path[512];
    snprintf(path, sizeof path, "%s/test_canvas_%s.png", bin ? bin : ".", name);
    CHECK(ds_png_write_rgb(path, img, W, H, 0, NULL, &err) == DS_OK);
}

static void start(ds_canvas *c) {
    ds_canvas_begin(c, W, H);
    ds_canvas_clear(c, WHITE);
}

static void test_lines(ds_canvas *c) {
    start(c);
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
    finish(c, "lines");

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

static void test_fills(ds_canvas *c) {
    start(c);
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
    finish(c, "fills");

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

static void test_markers_and_text(ds_canvas *c) {
    start(c);
    const ds_marker kinds[6] = {DS_MARKER_CIRCLE,  DS_MARKER_SQUARE, DS_MARKER_TRIANGLE,
                                DS_MARKER_DIAMOND, DS_MARKER_PLUS,   DS_MARKER_CROSS};
    for (int i = 0; i < 6; i++)
        ds_canvas_marker(c, kinds[i], 20.0f + 30.0f * (float)i, 20, 12, BLACK);
    ds_canvas_fill_circle(c, 200, 20, 8, ds_rgb_hex(0xff0000, 1));
    const char *label = "Hello, T_{bit} \\Omega";
    ds_text_style st = {20.0f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
    const float tx = 20, ty = 100;
    ds_canvas_text(c, label, tx, ty, &st, BLACK);
    finish(c, "markers_text");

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

/* Blending as an 8-bit target does it: black at alpha k/255 over white
 * leaves 255 - k in every channel, exactly; white at k/255 over black, k. */
static void test_blend_levels(ds_canvas *c) {
    start(c);
    ds_canvas_fill_rect(c, 0, 0, W, H / 2, BLACK);
    for (int k = 0; k <= 255; k += 15) {
        const float x = 2.0f + 13.0f * (float)(k / 15);
        ds_canvas_fill_rect(c, x, 90, 10, 10, ds_rgb_hex(0x000000, (float)k / 255.0f));
        ds_canvas_fill_rect(c, x, 40, 10, 10, ds_rgb_hex(0xffffff, (float)k / 255.0f));
    }
    finish(c, "blend_levels");
    for (int k = 0; k <= 255; k += 15) {
        const int x = 7 + 13 * (k / 15);
        CHECK(near_rgb(x, 95, 255 - k, 255 - k, 255 - k, 0));
        CHECK(near_rgb(x, 45, k, k, k, 0));
    }
}

/* Triangles that share an edge cover each pixel once: a square split
 * along its diagonal, tilted so the edges pass between pixel centres at
 * every angle, drawn at half alpha shows one level inside, no seam of
 * double coverage and no gap. */
static void test_shared_edges(ds_canvas *c) {
    start(c);
    const float cx = 120.3f, cy = 80.7f, r = 60.0f, t = 0.37f;
    float p[8];
    for (int k = 0; k < 4; k++) {
        p[2 * k] = cx + r * cosf(t + 1.5707963f * (float)k);
        p[2 * k + 1] = cy + r * sinf(t + 1.5707963f * (float)k);
    }
    const ds_rgba half = ds_rgb_hex(0x000000, 0.5f);
    ds_canvas_fill_triangle(c, p[0], p[1], p[2], p[3], p[4], p[5], half);
    ds_canvas_fill_triangle(c, p[0], p[1], p[4], p[5], p[6], p[7], half);
    /* and a fan of eight around a pixel centre, its edges through rows,
     * columns and diagonals of centres: each taken by one triangle */
    for (int k = 0; k < 8; k++) {
        const float a0 = 0.785398163f * (float)k, a1 = a0 + 0.785398163f;
        ds_canvas_fill_triangle(c, 40.5f, 40.5f, 40.5f + 25.0f * cosf(a0), 40.5f + 25.0f * sinf(a0),
                                40.5f + 25.0f * cosf(a1), 40.5f + 25.0f * sinf(a1), half);
    }
    finish(c, "shared_edges");
    int inside = 0, odd = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const int l = lum(x, y);
            if (l == 255) continue;
            inside++;
            odd += l != 127; /* alpha 0.5 is 128/255 (127.5 to even), leaving 127 */
        }
    printf("shared edges: %d pixels covered, %d not at one layer's level\n", inside, odd);
    CHECK(inside > 8000);
    CHECK(odd == 0);
}

/* Vertices far outside the image (a line of data off the axes' range):
 * what falls inside is drawn as for near ones. */
static void test_far_vertices(ds_canvas *c) {
    start(c);
    ds_line_style s = ds_line_solid(3.0f, BLACK);
    ds_canvas_line(c, -1e7f, 50.0f, 1e7f, 50.0f, &s);
    ds_canvas_line(c, 20.0f, -3e9f, 20.0f, 3e9f, &s);
    ds_canvas_fill_triangle(c, 150.0f, 100.0f, 2e9f, 100.0f, 150.0f, 2e9f, BLACK);
    finish(c, "far_vertices");
    CHECK(dark(0, 50) && dark(120, 50) && dark(239, 50) && white(120, 46) && white(120, 54));
    CHECK(dark(20, 0) && dark(20, 80) && dark(20, 159) && white(16, 80) && white(24, 80));
    CHECK(dark(151, 101) && dark(239, 159) && white(148, 120) && white(200, 98));
}

static void test_errors_and_reuse(ds_canvas *c) {
    ds_error err;
    start(c);
    for (int i = 0; i <= DS_CANVAS_CLIP_DEPTH; i++) ds_canvas_push_clip(c, 0, 0, 10, 10);
    CHECK(ds_canvas_flush(c, &err) == DS_ERR_RANGE);
    CHECK(strstr(err.message, "clip") != NULL);
    /* begin resets everything, including the error */
    start(c);
    CHECK(ds_canvas_flush(c, &err) == DS_OK);
    /* transform: data [0, 10] x [0, 1] onto the rect (20, 20, 200, 100), y up */
    ds_canvas_set_transform(c, ds_transform_data_to_rect(0, 10, 0, 1, 20, 20, 200, 100));
    double x[2] = {0, 10}, y[2] = {0, 1};
    ds_line_style s = ds_line_solid(4.0f, BLACK);
    ds_canvas_polyline_xy(c, x, y, 2, &s); /* from (20, 120) to (220, 20) */
    ds_canvas_fill_rect(c, 5, 0.5f, 1, 0.2f, ds_rgb_hex(0xff0000, 1)); /* (120..140, 50..70) */
    CHECK(ds_canvas_pending_vertices(c) == 8);
    finish(c, "transform");
    CHECK(ds_canvas_pending_vertices(c) == 0);
    CHECK(dark(21, 119) && dark(120, 70) && dark(219, 21) && white(120, 100));
    CHECK(near_rgb(130, 52, 255, 0, 0, 2) && white(130, 47) && white(142, 50));
}

/* The pixel (x, y) of a kept image, in its glyph's whole-pixel frame. */
static int cell_px(const glyph_atlas *a, const glyph_cell *g, int x, int y) {
    int i = x - g->dx, j = y - g->dy;
    if (i < 0 || j < 0 || i >= g->w || j >= g->h) return 0;
    size_t row = (size_t)(g->ay + j), col = (size_t)(g->ax + i);
    return glyph_atlas_pixels(a)[row * (size_t)glyph_atlas_size(a) + col];
}

static int expected_byte(float c) {
    c = c < 0 ? 0 : c > 1 ? 1 : c;
    return (int)(c * 255.0f + 0.5f);
}

/* The glyph atlas alone (no GL): a kept image is the capsules' coverage as
 * canvas.frag computes it, trimmed to its ink, the same bytes whatever was
 * kept before it, and an atlas that is full says so. */
static void test_glyph_atlas(void) {
    glyph_atlas *a = glyph_atlas_create(256), *b = glyph_atlas_create(256);
    CHECK(a && b);
    if (!a || !b) return;
    /* a horizontal capsule, half width 1, along y = 5.25 from x = 2 to 12 */
    const float bar[4] = {2.0f, 5.25f, 12.0f, 5.25f};
    glyph_key key = {'-', 12.0f, 0.0f, 2.0f, 1, 2};
    glyph_status st = GLYPH_FULL;
    const glyph_cell *g = glyph_atlas_keep(a, &key, bar, 1, 1.0f, 1.0f, &st);
    CHECK(g != NULL && st == GLYPH_KEPT);
    if (!g) return;
    int exact = 0;
    for (int y = 0; y < 12; y++) { /* across the middle: clamp(1.5 - |y + 0.5 - 5.25|) */
        int want = expected_byte(1.5f - fabsf((float)y + 0.5f - 5.25f));
        exact += cell_px(a, g, 7, y) == want;
    }
    CHECK(exact == 12);
    /* the round cap: the pixel centred (12.5, 5.5) is 0.56 px from (12, 5.25) */
    CHECK(abs(cell_px(a, g, 12, 5) - expected_byte(1.5f - hypotf(0.5f, 0.25f))) <= 1);
    /* trimmed: its outer rows and columns have ink, the ones beyond are outside it */
    int top = 0, bottom = 0, left = 0, right = 0;
    for (int i = 0; i < g->w; i++) {
        top += cell_px(a, g, g->dx + i, g->dy) > 0;
        bottom += cell_px(a, g, g->dx + i, g->dy + g->h - 1) > 0;
    }
    for (int j = 0; j < g->h; j++) {
        left += cell_px(a, g, g->dx, g->dy + j) > 0;
        right += cell_px(a, g, g->dx + g->w - 1, g->dy + j) > 0;
    }
    CHECK(top > 0 && bottom > 0 && left > 0 && right > 0);
    CHECK(g->dx == 1 && g->w == 12 && g->dy == 4 && g->h == 3); /* centres within 1.5 px */
    CHECK(glyph_atlas_find(a, &key) == g);
    glyph_key other = key;
    other.fx = 2;
    CHECK(glyph_atlas_find(a, &other) == NULL);

    /* the same key kept after 40 others: another place, the same bytes */
    for (int k = 0; k < 40; k++) {
        glyph_key o = {'a' + (unsigned int)k, 10.0f, 0.0f, 1.5f, k % 4, k / 10};
        const float seg[8] = {0.0f, 0.0f, (float)(k % 7) + 1.0f, 3.0f, 3.0f, 3.0f, 0.0f, 8.0f};
        CHECK(glyph_atlas_keep(b, &o, seg, 2, 0.8f, 0.9f, &st) != NULL);
    }
    const glyph_cell *h = glyph_atlas_keep(b, &key, bar, 1, 1.0f, 1.0f, &st);
    CHECK(h != NULL);
    if (h) {
        CHECK(h->ax != g->ax || h->ay != g->ay);
        CHECK(h->w == g->w && h->h == g->h && h->dx == g->dx && h->dy == g->dy);
        int differ = 0;
        for (int y = g->dy; y < g->dy + g->h; y++)
            for (int x = g->dx; x < g->dx + g->w; x++)
                differ += cell_px(a, g, x, y) != cell_px(b, h, x, y);
        CHECK(differ == 0);
    }

    /* an atlas with no room left says so; after a reset it keeps again */
    int kept = 0;
    for (unsigned int k = 0; k < 10000; k++) {
        glyph_key o = {k, 30.0f, 0.0f, 3.0f, 0, 0};
        const float box[4] = {0.0f, 0.0f, 20.0f, 20.0f};
        if (!glyph_atlas_keep(a, &o, box, 1, 1.5f, 1.0f, &st)) break;
        kept++;
    }
    CHECK(st == GLYPH_FULL && kept > 10 && kept < 10000);
    glyph_atlas_reset(a);
    CHECK(glyph_atlas_find(a, &key) == NULL);
    CHECK(glyph_atlas_keep(a, &key, bar, 1, 1.0f, 1.0f, &st) != NULL);
    /* larger than the atlas: no cell, and the atlas is not full */
    const float huge[4] = {0.0f, 0.0f, 300.0f, 0.0f};
    other.cp = 'X';
    CHECK(glyph_atlas_keep(a, &other, huge, 1, 1.0f, 1.0f, &st) == NULL && st == GLYPH_TOO_LARGE);
    glyph_atlas_free(a);
    glyph_atlas_free(b);
}

static void read_into(ds_canvas *c, unsigned char *out) {
    ds_error err;
    CHECK(ds_canvas_flush(c, &err) == DS_OK);
    ds_canvas_read_rgb(c, out);
}

/* Largest difference of a channel between two images, and how many
 * channels differ. */
static int image_diff(const unsigned char *a, const unsigned char *b, int *n_differ) {
    int worst = 0;
    *n_differ = 0;
    for (size_t i = 0; i < (size_t)W * H * 3; i++) {
        int d = abs(a[i] - b[i]);
        *n_differ += d > 0;
        if (d > worst) worst = d;
    }
    return worst;
}

static const char *const TEXTS[] = {"Hello, T_{bit} \\Omega", "x_i^2 = 10^{-3} kN",
                                    "\\langle W_f \\rangle @ 9px"};

static void draw_texts(ds_canvas *c, float x, float y, float angle) {
    for (int i = 0; i < 3; i++) {
        ds_text_style st = {9.0f + 6.0f * (float)i, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, angle};
        ds_canvas_text(c, TEXTS[i], x, y + 30.0f * (float)i, &st, ds_rgb_hex(0x203040, 1));
    }
}

/* Text drawn from kept glyph images is its strokes: the same pixels, to
 * the rounding of blending capsule by capsule, as drawing each glyph's
 * strokes at its origin put on the nearest quarter pixel; moving it by
 * whole pixels moves its pixels exactly; and its pixels do not depend on
 * what the canvas drew before, even across an atlas that filled up. */
static void test_text_images(ds_canvas *c) {
    static unsigned char a[W * H * 3], b[W * H * 3];
    const float x = 12.37f, y = 40.61f;
    start(c);
    draw_texts(c, x, y, 0.0f);
    read_into(c, a);

    start(c);
    ds_glyph_places places;
    ds_strokes strokes;
    ds_glyph_places_init(&places);
    ds_strokes_init(&strokes);
    for (int i = 0; i < 3; i++) {
        ds_text_style st = {9.0f + 6.0f * (float)i, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
        CHECK(ds_font_layout_glyphs(TEXTS[i], x, y + 30.0f * (float)i, &st, &places) == 0);
        ds_line_style ls = ds_line_solid(ds_font_stroke_width(st.size), ds_rgb_hex(0x203040, 1));
        for (int k = 0; k < places.n; k++) {
            const ds_glyph_place *g = &places.g[k];
            float gx = (float)lroundf(g->x * GLYPH_SUBPIXEL) / GLYPH_SUBPIXEL;
            float gy = (float)lroundf(g->y * GLYPH_SUBPIXEL) / GLYPH_SUBPIXEL;
            ds_strokes_clear(&strokes);
            CHECK(ds_font_glyph_strokes(g->cp, g->em, 0.0f, gx, gy, &strokes) == 0);
            for (int l = 0; l < strokes.n_lines; l++) {
                float *xy = strokes.xy + 2 * strokes.start[l];
                int n = strokes.start[l + 1] - strokes.start[l];
                ds_canvas_polyline(c, xy, ds_polyline_simplify(xy, n, 0.15f), &ls);
            }
        }
    }
    ds_glyph_places_free(&places);
    ds_strokes_free(&strokes);
    read_into(c, b);
    int n_differ, worst = image_diff(a, b, &n_differ), inked = 0;
    for (size_t i = 0; i < (size_t)W * H * 3; i++) inked += a[i] < 250;
    printf("text from glyph images vs its strokes: %d of %d inked channels differ, by at most "
           "%d levels\n",
           n_differ, inked, worst);
    CHECK(inked > 1000);
    CHECK(worst <= 6);

    /* moved by whole pixels: the same pixels, moved */
    start(c);
    draw_texts(c, x + 31.0f, y + 17.0f, 0.0f);
    read_into(c, b);
    int moved = 0, region = 0;
    for (int yy = 0; yy + 17 < H; yy++)
        for (int xx = 0; xx + 31 < W; xx++, region++)
            moved += memcmp(a + ((size_t)yy * W + (size_t)xx) * 3,
                            b + ((size_t)(yy + 17) * W + (size_t)(xx + 31)) * 3, 3) == 0;
    CHECK(moved == region);

    /* after the atlas filled (large glyphs at every quarter-pixel offset),
     * the same text as from a fresh canvas, rotated text too */
    ds_canvas *fresh = NULL;
    ds_error err;
    CHECK(ds_canvas_create(1, &fresh, &err) == DS_OK);
    if (!fresh) return;
    start(fresh);
    draw_texts(fresh, x, y, 0.0f);
    draw_texts(fresh, 200.3f, 150.2f, 0.5f * 3.14159265f);
    read_into(fresh, a);
    ds_canvas_free(fresh);
    start(c);
    for (int k = 0; k < 48; k++) { /* about 3 M pixels of images, against the atlas's 1 M */
        ds_text_style big = {70.0f + 10.0f * (float)(k / 16), DS_ALIGN_LEFT, DS_VALIGN_BASELINE,
                             0.0f};
        ds_canvas_text(c, "ABCDEFGHIJKLMNOPQRSTUVWXYZ", 0.25f * (float)(k % 4),
                       0.25f * (float)(k / 4 % 4) + 60.0f, &big, BLACK);
    }
    start(c);
    draw_texts(c, x, y, 0.0f);
    draw_texts(c, 200.3f, 150.2f, 0.5f * 3.14159265f);
    read_into(c, b);
    worst = image_diff(a, b, &n_differ);
    CHECK(n_differ == 0);

    /* a glyph larger than the atlas is drawn from its strokes: an 'I' of
     * 1500 px, its stem (98 px wide) down the middle of the target */
    start(c);
    ds_text_style huge = {1500.0f, DS_ALIGN_CENTER, DS_VALIGN_MIDDLE, 0.0f};
    ds_canvas_text(c, "I", 120.0f, 80.0f, &huge, BLACK);
    read_into(c, b);
    memcpy(img, b, sizeof img);
    CHECK(dark(120, 80) && dark(90, 10) && dark(150, 150) && white(40, 80) && white(200, 80));
}

/* Primitives drawn in one flush or one flush each, on one thread or two:
 * the same pixels. */
static void test_flushes_and_threads(ds_canvas *one) {
    static unsigned char a[W * H * 3], b[W * H * 3];
    ds_canvas *two = NULL;
    ds_error e2;
    CHECK(ds_canvas_create(2, &two, &e2) == DS_OK);
    if (!two) return;
    for (int pass = 0; pass < 3; pass++) {
        /* 0: one flush; 1: a flush a primitive; 2: one flush on two threads */
        ds_canvas *c = pass == 2 ? two : one;
        start(c);
        ds_error err;
        for (int i = 0; i < 12; i++) {
            float x = 10.0f + 18.0f * (float)i, y = 20.0f + 9.0f * (float)(i % 5);
            ds_line_style s = ds_line_solid(2.5f, ds_rgb_hex(0x3060a0, 0.7f));
            if (i % 3 == 1) {
                s.dash[0] = 4;
                s.dash[1] = 3;
                s.n_dash = 2;
            }
            ds_canvas_line(c, x, y, x + 40.0f, y + 60.0f, &s); /* crosses its neighbours */
            if (pass == 1) CHECK(ds_canvas_flush(c, &err) == DS_OK);
            ds_text_style st = {11.0f, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f};
            ds_canvas_text(c, "10^3", x + 3.0f, y + 20.0f, &st, ds_rgb_hex(0xa02020, 0.8f));
            if (pass == 1) CHECK(ds_canvas_flush(c, &err) == DS_OK);
            if (i % 4 == 0) {
                ds_canvas_push_clip(c, x, y, 30, 30);
                ds_canvas_fill_circle(c, x + 10.0f, y + 25.0f, 9.0f, ds_rgb_hex(0x20a040, 0.5f));
                ds_canvas_pop_clip(c);
                if (pass == 1) CHECK(ds_canvas_flush(c, &err) == DS_OK);
            }
            ds_canvas_fill_triangle(c, x, y + 70.0f, x + 12.3f, y + 75.5f, x + 3.7f, y + 88.0f,
                                    ds_rgb_hex(0x404040, 0.6f));
        }
        read_into(c, pass == 0 ? a : b);
        if (pass == 0) continue;
        int n_differ, worst = image_diff(a, b, &n_differ);
        CHECK(n_differ == 0 && worst == 0);
    }
    ds_canvas_free(two);
    int inked = 0;
    for (size_t i = 0; i < (size_t)W * H * 3; i++) inked += a[i] < 250;
    CHECK(inked > 2000);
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
    DS_RUN(test_glyph_atlas);
    ds_error err;
    ds_canvas *c = NULL;
    CHECK(ds_canvas_create(1, &c, &err) == DS_OK);
    if (!c) {
        fprintf(stderr, "%s\n", err.message);
        return ds_test_finish();
    }
    test_lines(c);
    test_fills(c);
    test_markers_and_text(c);
    test_errors_and_reuse(c);
    test_text_images(c);
    test_blend_levels(c);
    test_far_vertices(c);
    test_shared_edges(c);
    test_flushes_and_threads(c);
    ds_canvas_free(c);
    return ds_test_finish();
}
