/* ds_scene through a real context: both models render, the drawn parts sit
 * where ds_scene_layout_of says, the tool's two bodies separate by the
 * scaled contraction (in the geometry and in the image), the picture
 * depends on the state only, and the parts whose back faces are culled
 * show none. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ds_canvas.h"
#include "ds_compare.h"
#include "ds_gl.h"
#include "ds_png.h"
#include "ds_scene.h"
#include "ds_test.h"

enum { W = 480, H = 640 };

static ds_scene_setup setup_for(ds_model_kind model) {
    ds_scene_setup s = {0};
    s.model = model;
    s.blades = 6;
    s.bit_radius = 0.16;
    s.nominal_contraction = 0.148;
    s.helix_lead = 0.509;
    s.axial_exaggeration = 50;
    s.tool_exaggeration = 5;
    s.width = W;
    s.height = H;
    return s;
}

/* A scene of the test's setup for `model` (NULL, after a failed check, if
 * it cannot be made). */
static ds_scene *scene_for(ds_gl *gl, ds_model_kind model) {
    ds_error err;
    ds_scene_setup su = setup_for(model);
    ds_scene *s = NULL;
    CHECK(ds_scene_create(gl, &su, &s, &err) == DS_OK);
    return s;
}

/* A staircase like the simulation's: the last 2 pi/n of one blade's path,
 * rising linearly by doc towards the oldest point. */
static void ramp(double *profile, int n, double doc) {
    for (int i = 0; i < n; i++) profile[i] = -doc * (1.0 - (double)i / (n - 1));
}

static void render(ds_gl *gl, ds_canvas *c, ds_scene *s, const ds_scene_state *st,
                   unsigned char *rgb, int annotate) {
    ds_error err;
    ds_gl_bind(gl);
    ds_canvas_begin(c, W, H);
    CHECK(ds_scene_draw(s, st, W, H, &err) == DS_OK);
    /* the scene, drawn by GL, under the canvas's annotations, as a frame has it */
    CHECK(ds_gl_read_rgba(gl, 0, 0, W, H, ds_canvas_pixels(c), (size_t)W * 4, &err) == DS_OK);
    if (annotate) ds_scene_annotate(s, st, c);
    CHECK(ds_canvas_flush(c, &err) == DS_OK);
    ds_canvas_read_rgb(c, rgb);
}

static void save(const char *name, const unsigned char *rgb) {
    const char *dir = getenv("DS_BINARY_DIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir ? dir : ".", name);
    ds_error err;
    CHECK(ds_png_write_rgb(path, rgb, W, H, 0, NULL, &err) == DS_OK);
}

/* Lowest image row (largest y) in column x where the housing's orange is
 * seen: the housing is the only orange part. */
static int housing_bottom_row(const unsigned char *rgb, int x) {
    int last = -1;
    for (int y = 0; y < H; y++) {
        const unsigned char *p = rgb + ((size_t)y * W + (size_t)x) * 3;
        if (p[0] > 120 && p[0] > p[1] + 40 && p[1] > p[2] + 30) last = y;
    }
    return last;
}

static void test_tool(ds_gl *gl, ds_canvas *c) {
    ds_scene *s = scene_for(gl, DS_MODEL_TOOL);
    if (!s) return;
    double profile[33];
    ramp(profile, 33, 0.4e-3);
    ds_scene_state st = {0.3, 0.25, 0.2e-3, 0.0, 0.4e-3, DS_REGIME_DRILLING, profile, 33};
    unsigned char *a = malloc((size_t)W * H * 3), *b = malloc((size_t)W * H * 3);
    render(gl, c, s, &st, a, 1);
    save("test_scene_tool.png", a);
    printf("tool scene: %d triangles\n", ds_scene_triangles(s));
    CHECK(ds_scene_triangles(s) < 6000);

    /* geometry: the bodies separate by exaggeration x contraction */
    ds_scene_layout l0, l1;
    ds_scene_layout_of(s, &st, &l0);
    ds_scene_state st1 = st;
    st1.tool_contraction = 12e-3;
    ds_scene_layout_of(s, &st1, &l1);
    CHECK_NEAR(l0.exposed_spline - l1.exposed_spline, 5 * 12e-3, 1e-12);
    CHECK_NEAR(l0.spring_length - l1.spring_length, 5 * 12e-3, 1e-12);
    CHECK_NEAR(l1.bit_offset, -50 * 0.2e-3, 1e-12);
    CHECK(!l0.clamped && !l1.clamped);

    /* image: the housing's lower edge moves down by the projected amount */
    render(gl, c, s, &st1, b, 0);
    save("test_scene_tool_contracted.png", b);
    render(gl, c, s, &st, a, 0);
    float x0, y0, x1, y1;
    CHECK(ds_scene_project(s, 0, l0.housing_bottom, 0.106, &x0, &y0));
    CHECK(ds_scene_project(s, 0, l1.housing_bottom, 0.106, &x1, &y1));
    int col = (int)x0;
    int r0 = housing_bottom_row(a, col), r1 = housing_bottom_row(b, col);
    printf("housing bottom row %d -> %d (projected %.1f -> %.1f)\n", r0, r1, (double)y0,
           (double)y1);
    CHECK(r0 > 0 && r1 > 0);
    CHECK_NEAR(r1 - r0, y1 - y0, 3.0);
    CHECK(y1 - y0 > 10.0f);

    /* the same state draws the same picture; a new angle draws another */
    render(gl, c, s, &st, b, 1);
    render(gl, c, s, &st, a, 1);
    CHECK(memcmp(a, b, (size_t)W * H * 3) == 0);
    st1 = st;
    st1.bit_angle += 0.2;
    render(gl, c, s, &st1, b, 1);
    CHECK(memcmp(a, b, (size_t)W * H * 3) != 0);

    /* a clamped contraction says so */
    st1 = st;
    st1.tool_contraction = 1.0;
    ds_scene_layout_of(s, &st1, &l1);
    CHECK(l1.clamped);
    CHECK(l1.exposed_spline > 0 && l1.spring_length > 0);
    free(a);
    free(b);
    ds_scene_free(s);
}

static void test_benchmark(ds_gl *gl, ds_canvas *c) {
    ds_scene *s = scene_for(gl, DS_MODEL_BENCHMARK);
    if (!s) return;
    double profile[33];
    ramp(profile, 33, 0.3e-3);
    ds_scene_state st = {1.0, 1.0, -0.5e-3, 0.0, 0.3e-3, DS_REGIME_TORSIONAL_STICK, profile, 33};
    unsigned char *a = malloc((size_t)W * H * 3);
    render(gl, c, s, &st, a, 1);
    save("test_scene_benchmark.png", a);
    /* no orange housing without the tool */
    CHECK(housing_bottom_row(a, W / 2) < 0);
    ds_scene_layout l;
    ds_scene_layout_of(s, &st, &l);
    CHECK(l.exposed_spline == 0.0 && l.upper_offset == l.bit_offset);
    free(a);
    ds_scene_free(s);
}

/* The box x0, y0, x1, y1 of the pixels where images a and b differ (x0 > x1
 * when none do). */
static void changed_box(const unsigned char *a, const unsigned char *b, int box[4]) {
    box[0] = W, box[1] = H, box[2] = -1, box[3] = -1;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const size_t i = ((size_t)y * W + (size_t)x) * 3;
            if (memcmp(a + i, b + i, 3) == 0) continue;
            box[0] = x < box[0] ? x : box[0];
            box[2] = x > box[2] ? x : box[2];
            box[1] = y < box[1] ? y : box[1];
            box[3] = y > box[3] ? y : box[3];
        }
}

/* The rectangle ds_scene_draw_objects reports holds every pixel the objects
 * changed, and not much more: a frame copies back and resolves only it. */
static void test_drawn_rect(ds_gl *gl) {
    ds_error err;
    unsigned char *bg = malloc((size_t)W * H * 3), *img = malloc((size_t)W * H * 3);
    double profile[33];
    ramp(profile, 33, 0.4e-3);
    const ds_scene_state states[] = {
        {0.3, 0.25, 0.2e-3, 0.0, 0.4e-3, DS_REGIME_DRILLING, profile, 33},
        {2.0, 1.4, -4e-3, 30e-3, 0.4e-3, DS_REGIME_AXIAL_STICK, profile, 33},
        {4.0, 4.1, 6e-3, 1.0, 0.4e-3, DS_REGIME_LIFT_OFF, profile, 33}, /* clamped */
    };
    for (int model = 0; model < 2; model++) {
        ds_scene *s = scene_for(gl, model ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK);
        if (!s || !bg || !img) break;
        ds_gl_bind(gl);
        ds_scene_draw_background(s, W, H);
        CHECK(ds_gl_read_rgb(gl, bg, &err) == DS_OK);
        for (size_t k = 0; k < sizeof states / sizeof states[0]; k++) {
            ds_gl_rect r = {-1, -1, -1, -1};
            ds_gl_bind(gl);
            ds_scene_draw_background(s, W, H);
            CHECK(ds_scene_draw_objects(s, &states[k], W, H, &r, &err) == DS_OK);
            CHECK(ds_gl_read_rgb(gl, img, &err) == DS_OK);
            int box[4];
            changed_box(bg, img, box);
            const int x0 = box[0], y0 = box[1], x1 = box[2], y1 = box[3];
            printf("%s state %zu: changed pixels %d..%d x %d..%d, rectangle %d..%d x %d..%d\n",
                   model ? "tool" : "benchmark", k, x0, x1, y0, y1, r.x, r.x + r.w - 1, r.y,
                   r.y + r.h - 1);
            CHECK(x1 > x0 && y1 > y0);
            CHECK(r.x >= 0 && r.y >= 0 && r.x + r.w <= W && r.y + r.h <= H);
            CHECK(r.x <= x0 && r.y <= y0 && r.x + r.w > x1 && r.y + r.h > y1);
            /* tight: the margin, and a pixel more where a vertex projects
             * beyond the pixels its triangles cover (clamped at the edges) */
            CHECK(x0 - r.x <= 3 && r.x + r.w - 1 - x1 <= 3);
            CHECK(y0 - r.y <= 3 && r.y + r.h - 1 - y1 <= 3);
        }
        ds_scene_free(s);
    }
    free(bg);
    free(img);
}

/* The camera keeps the string inside the view in a short view (a lecture's
 * frame, its captions' band below), the collar at the tool's full drawn
 * extension included; a label whose anchor the exaggerated bit motion lifts
 * out of the view points at what shows of its part instead. */
static void test_framing(ds_gl *gl, ds_canvas *c) {
    ds_error err;
    ds_scene *s = scene_for(gl, DS_MODEL_TOOL);
    unsigned char *bg = malloc((size_t)W * H * 3), *img = malloc((size_t)W * H * 3);
    if (!s || !bg || !img) {
        free(bg);
        free(img);
        ds_scene_free(s);
        return;
    }
    double profile[33];
    ramp(profile, 33, 0.4e-3);
    /* the tool extended beyond its drawn travel (clamped), the bit at its mean */
    ds_scene_state st = {0.3, 0.25, 0.0, -1.0, 0.4e-3, DS_REGIME_DRILLING, profile, 33};
    ds_scene_layout l;
    ds_scene_layout_of(s, &st, &l);
    CHECK(l.clamped);
    ds_gl_bind(gl);
    ds_scene_draw_background(s, W, H);
    CHECK(ds_gl_read_rgb(gl, bg, &err) == DS_OK);
    render(gl, c, s, &st, img, 0);
    int box[4];
    changed_box(bg, img, box);
    const int top = box[1], bottom = box[3]; /* rows the objects changed */
    printf("framing: objects in rows %d..%d of %d\n", top, bottom, H);
    /* 8 px of margin, less the multisample positions' reach */
    CHECK(top >= 6 && bottom <= H - 7);
    /* the string drawn 0.3 m high: the collar's label anchor leaves the view */
    st.tool_contraction = 0.0;
    st.bit_depth = -0.3 / setup_for(DS_MODEL_TOOL).axial_exaggeration;
    render(gl, c, s, &st, bg, 0);
    render(gl, c, s, &st, img, 1);
    save("test_scene_framing.png", img);
    int top_marks = 0, label_marks = 0;
    for (int y = 0; y < H / 3; y++)
        for (int x = 0; x < W; x++) {
            const size_t i = ((size_t)y * W + (size_t)x) * 3;
            if (memcmp(bg + i, img + i, 3) == 0) continue;
            top_marks += y < 3;
            /* left, in the row right below the regime badge (rows 8 to 37 here) */
            label_marks += x < W / 4 && y >= 40 && y < 60;
        }
    printf("framing: string drawn high: %d annotation pixels in the top rows, %d in the collar "
           "label's row\n",
           top_marks, label_marks);
    CHECK(top_marks == 0);   /* no leader line runs out of the view */
    CHECK(label_marks > 50); /* the collar keeps its label */
    free(bg);
    free(img);
    ds_scene_free(s);
}

/* A frame's way to draw the scene, state after state: the background (with
 * the rock block) drawn once into a layer, its colour and depth copied back
 * where the last state drew, the objects over that.  It gives the pixels of
 * the whole scene drawn at once: the block hides the rock behind it, and
 * nothing of the last state stays. */
static void test_layered(void) {
    ds_error err;
    ds_gl *gl = NULL;
    ds_gl_layer *whole = NULL, *bg = NULL, *view = NULL;
    ds_scene *s = NULL;
    unsigned char *want = malloc((size_t)W * H * 3), *got = malloc((size_t)W * H * 3);
    CHECK(ds_gl_create(W, H, 0, &gl, &err) == DS_OK); /* layers need a single-sampled image */
    if (gl) {
        CHECK(ds_gl_layer_create(gl, W, H, 4, &whole, &err) == DS_OK);
        CHECK(ds_gl_layer_create(gl, W, H, 4, &bg, &err) == DS_OK);
        CHECK(ds_gl_layer_create(gl, W, H, 4, &view, &err) == DS_OK);
        ds_gl_bind(gl);
        s = scene_for(gl, DS_MODEL_TOOL);
    }
    double profile[33];
    ramp(profile, 33, 0.4e-3);
    const ds_scene_state states[] = {
        {0.3, 0.25, 0.2e-3, 0.0, 0.4e-3, DS_REGIME_DRILLING, profile, 33},
        {2.0, 1.4, -4e-3, 30e-3, 0.4e-3, DS_REGIME_AXIAL_STICK, profile, 33},
        {4.0, 4.1, 6e-3, 0.08, 0.4e-3, DS_REGIME_LIFT_OFF, profile, 33},
        {5.1, 4.6, 0.0, 0.01, 0.4e-3, DS_REGIME_TORSIONAL_STICK, profile, 33},
    };
    if (s && whole && bg && view && want && got) {
        ds_gl_layer_bind(bg);
        ds_scene_draw_background(s, W, H);
        ds_gl_rect dirty = ds_gl_layer_rect(view); /* not drawn yet */
        for (size_t k = 0; k < sizeof states / sizeof states[0]; k++) {
            ds_gl_layer_bind(whole);
            CHECK(ds_scene_draw(s, &states[k], W, H, &err) == DS_OK);
            CHECK(ds_gl_layer_resolve(whole, ds_gl_layer_rect(whole), 0, 0, &err) == DS_OK);
            CHECK(ds_gl_read_rgb(gl, want, &err) == DS_OK);
            ds_gl_rect drawn;
            CHECK(ds_gl_layer_copy(view, bg, dirty, &err) == DS_OK);
            ds_gl_layer_bind(view);
            CHECK(ds_scene_draw_objects(s, &states[k], W, H, &drawn, &err) == DS_OK);
            dirty = drawn;
            CHECK(ds_gl_layer_resolve(view, ds_gl_layer_rect(view), 0, 0, &err) == DS_OK);
            CHECK(ds_gl_read_rgb(gl, got, &err) == DS_OK);
            int differ = 0;
            for (size_t i = 0; i < (size_t)W * H; i++)
                differ += memcmp(want + 3 * i, got + 3 * i, 3) != 0;
            printf("layered, state %zu: %d pixels differ from the scene drawn at once\n", k,
                   differ);
            CHECK(differ == 0);
        }
    }
    ds_scene_free(s);
    ds_gl_layer_free(whole);
    ds_gl_layer_free(bg);
    ds_gl_layer_free(view);
    ds_gl_free(gl);
    free(want);
    free(got);
}

/* Does label i's anchor lie in another label's backing? */
static int anchor_covered(const ds_scene_label *lab, int n, int i) {
    for (int j = 0; j < n; j++) {
        const float *c = lab[j].box;
        if (j != i && lab[i].anchor_x >= c[0] && lab[i].anchor_x <= c[0] + c[2] &&
            lab[i].anchor_y >= c[1] && lab[i].anchor_y <= c[1] + c[3])
            return 1;
    }
    return 0;
}

/* The pixel under a label's anchor shows the anchor's dot in the labels'
 * ink (0x1d2733), whatever backing lies there. */
static int dot_shows(const unsigned char *rgb, const ds_scene_label *l) {
    const int x = (int)floorf(l->anchor_x), y = (int)floorf(l->anchor_y);
    if (x < 0 || x >= W || y < 0 || y >= H) return 0;
    const unsigned char *p = rgb + 3 * ((size_t)y * W + (size_t)x);
    return abs(p[0] - 0x1d) <= 8 && abs(p[1] - 0x27) <= 8 && abs(p[2] - 0x33) <= 8;
}

/* Labels on one side never overlap, however the exaggerated motions move
 * their parts: the bit lifted or sunk (its bottomhole label meets the
 * rock's), the tool contracted or extended.  Each stays in the view, its
 * leader at its row, its anchor in the view; where an anchor falls in
 * another label's backing, its dot still shows there.  At the text scale
 * of the lecture (1.3) the wider backings cover more anchors: drawn with
 * their labels, 40 of the tool's dots were hidden. */
static void test_labels(ds_gl *gl, ds_canvas *c) {
    unsigned char *img = malloc((size_t)W * H * 3);
    CHECK(img != NULL);
    double profile[33];
    ramp(profile, 33, 0.4e-3);
    for (int run = 0; run < 4; run++) {
        const int model = run % 2;
        ds_scene_setup su = setup_for(model ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK);
        su.text_scale = run < 2 ? 1.0f : 1.3f;
        ds_scene *s = NULL;
        ds_error err;
        CHECK(ds_scene_create(gl, &su, &s, &err) == DS_OK);
        if (!s) break;
        ds_gl_bind(gl);
        ds_scene_draw_background(s, W, H); /* sets the camera for W x H */
        int states = 0, overlaps = 0, outside = 0, tight = 0, covered = 0, hidden = 0;
        for (double depth = -8e-3; depth <= 8e-3; depth += 0.25e-3)
            for (double contraction = -0.02; contraction <= 0.04; contraction += 0.02) {
                ds_scene_state st = {1.0,     0.7, depth, contraction, 0.4e-3, DS_REGIME_DRILLING,
                                     profile, 33};
                ds_scene_label lab[DS_SCENE_LABELS];
                const int n = ds_scene_labels(s, &st, lab);
                states++;
                for (int i = 0; i < n; i++) {
                    const float *b = lab[i].box;
                    outside += b[1] < 0 || b[1] + b[3] > H || lab[i].anchor_y < 0 ||
                               lab[i].anchor_y > H || lab[i].leader_x < b[0] - 4 ||
                               lab[i].leader_x > b[0] + b[2] + 4;
                    if (anchor_covered(lab, n, i) && img) {
                        covered++;
                        render(gl, c, s, &st, img, 1);
                        hidden += !dot_shows(img, &lab[i]);
                    }
                    for (int j = 0; j < n; j++) {
                        if (j == i || lab[j].right != lab[i].right) continue;
                        const float *d = lab[j].box;
                        const float gap = d[1] - (b[1] + b[3]); /* j below i: >= 0 */
                        if (d[1] >= b[1]) {
                            overlaps += gap < -1e-3f;
                            tight += gap < 1.5f;
                        }
                    }
                }
            }
        printf("%s labels, text scale %.1f: %d states, %d overlaps, %d outside, %d pairs spread "
               "to touch, %d anchors in another's backing (%d of their dots hidden)\n",
               model ? "tool" : "benchmark", (double)su.text_scale, states, overlaps, outside,
               tight, covered, hidden);
        CHECK(overlaps == 0 && outside == 0);
        CHECK(covered > 0 && hidden == 0); /* the sweep put anchors under backings */
        CHECK(tight > 0); /* the sweep made labels meet: the spreading was needed */
        ds_scene_free(s);
    }
    free(img);
}

/* The closed parts (culled back faces) are closed: drawn with their back
 * faces too, over the motions the frames show, the picture is the same but
 * for edge pixels where one of the 4 samples shows a back face tied with
 * the front face on a silhouette (a quarter of 255 at most).  A gap or an
 * open end in view would show back faces over whole pixels: specks.
 * (Culling every part, open ones included, makes specks: checked.) */
static void test_closed_parts(ds_gl *gl, ds_canvas *c) {
    unsigned char *culled = malloc((size_t)W * H * 3), *all = malloc((size_t)W * H * 3);
    double profile[33];
    ramp(profile, 33, 0.4e-3);
    for (int model = 0; model < 2 && culled && all; model++) {
        ds_error err;
        ds_scene_setup su = setup_for(model ? DS_MODEL_TOOL : DS_MODEL_BENCHMARK);
        ds_scene *cull = NULL, *both = NULL;
        CHECK(ds_scene_create(gl, &su, &cull, &err) == DS_OK);
        su.back_faces = 1;
        CHECK(ds_scene_create(gl, &su, &both, &err) == DS_OK);
        if (!cull || !both) {
            ds_scene_free(cull);
            ds_scene_free(both);
            break;
        }
        int states = 0, worst = 0;
        long long changed = 0;
        for (double angle = 0.0; angle < 6.3; angle += 0.7)
            for (double contraction = -0.02; contraction <= 0.04; contraction += 0.03) {
                ds_scene_state st = {angle,  1.3 * angle,        4e-3 * sin(angle), contraction,
                                     0.4e-3, DS_REGIME_DRILLING, profile,           33};
                render(gl, c, cull, &st, culled, 0);
                render(gl, c, both, &st, all, 0);
                ds_compare_image_stats d;
                ds_compare_image_stats_of(culled, all, W, H, &d);
                states++;
                changed += d.changed;
                worst = d.max_diff > worst ? d.max_diff : worst;
            }
        printf("%s closed parts: %d states, %lld edge pixels changed, by up to %d levels\n",
               model ? "tool" : "benchmark", states, changed, worst);
        CHECK(worst <= 64); /* no speck */
        ds_scene_free(cull);
        ds_scene_free(both);
    }
    free(culled);
    free(all);
}

static void test_bad_setup(ds_gl *gl) {
    ds_error err;
    ds_scene_setup su = setup_for(DS_MODEL_TOOL);
    su.blades = 0;
    ds_scene *s = (ds_scene *)&su;
    CHECK(ds_scene_create(gl, &su, &s, &err) == DS_ERR_RANGE && s == NULL);
    su = setup_for(DS_MODEL_TOOL);
    su.axial_exaggeration = 0;
    CHECK(ds_scene_create(gl, &su, &s, &err) == DS_ERR_RANGE);
}

int main(void) {
    ds_gl *gl = NULL;
    ds_canvas *c = NULL;
    ds_error err;
    if (ds_gl_create(W, H, 4, &gl, &err) != DS_OK || ds_canvas_create(1, &c, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    test_tool(gl, c);
    test_benchmark(gl, c);
    test_drawn_rect(gl);
    test_framing(gl, c);
    test_labels(gl, c);
    test_closed_parts(gl, c);
    test_layered();
    ds_gl_bind(gl);
    test_bad_setup(gl);
    ds_canvas_free(c);
    ds_gl_free(gl);
    return ds_test_finish();
}
