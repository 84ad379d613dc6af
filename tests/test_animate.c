/* ds_animate end to end at a small size: frame numbering, count and times
 * as requested, frames.csv, the same request giving the same pixels, and a
 * frame's content changing with the state. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ds_animate.h"
#include "ds_png.h"
#include "ds_test.h"

static ds_scenario scenario(ds_model_kind model) {
    ds_scenario s;
    ds_scenario_defaults(&s);
    snprintf(s.name, sizeof s.name, "test_%s", model == DS_MODEL_TOOL ? "tool" : "bm");
    ds_params_resolve(&s.phys);
    s.run.model = model;
    s.run.initial.bit_velocity = 1e-3;
    return s;
}

static void out_dir(char *buf, size_t size, const char *name) {
    const char *b = getenv("DS_BINARY_DIR");
    snprintf(buf, size, "%s/test_animate_%s", b ? b : ".", name);
}

static int exists(const char *dir, int k) {
    char p[2048];
    snprintf(p, sizeof p, "%s/frame_%05d.png", dir, k);
    return access(p, F_OK) == 0;
}

static unsigned char *load(const char *dir, int k, int *w, int *h) {
    char p[2048];
    snprintf(p, sizeof p, "%s/frame_%05d.png", dir, k);
    unsigned char *rgb = NULL;
    ds_error err;
    if (ds_png_read(p, &rgb, w, h, &err) != DS_OK) return NULL;
    return rgb;
}

/* frames.csv: count the rows and check each frame's time. */
static int check_csv(const char *dir, double from, double step, int n) {
    char p[2048], line[4096];
    snprintf(p, sizeof p, "%s/frames.csv", dir);
    FILE *fp = fopen(p, "r");
    if (!fp) return 0;
    int rows = 0,
        ok = fgets(line, sizeof line, fp) != NULL && strncmp(line, "frame,t [s]", 11) == 0;
    while (fgets(line, sizeof line, fp)) {
        int k;
        double t;
        if (sscanf(line, "%d,%lf", &k, &t) != 2 || k != rows + 1 ||
            fabs(t - (from + rows * step)) > 1e-9)
            ok = 0;
        rows++;
    }
    fclose(fp);
    return ok && rows == n;
}

static void test_counts(void) {
    CHECK(ds_animate_frame_count(0, 1, 30, 1) == 31);
    CHECK(ds_animate_frame_count(10, 12, 30, 2) == 31);
    CHECK(ds_animate_frame_count(10, 12, 30, 0.5) == 121);
    CHECK(ds_animate_frame_count(5, 5, 30, 1) == 1);
    CHECK(ds_animate_frame_count(5, 4, 30, 1) == 0);
    CHECK_NEAR(ds_animate_frame_time(10, 30, 2, 1), 10, 0);
    CHECK_NEAR(ds_animate_frame_time(10, 30, 2, 31), 12, 1e-12);
}

static ds_animate_options options(const ds_scenario *s, const char *dir) {
    ds_animate_options o;
    ds_animate_options_from(&s->animation, &o);
    o.out_dir = dir;
    o.width = 640;
    o.height = 360;
    o.from = 60;
    o.to = 60.5;
    o.fps = 10;
    o.speed = 0.5; /* slow motion: 0.05 s of simulated time per frame */
    return o;
}

static void test_run(ds_model_kind model, const char *name) {
    ds_scenario s = scenario(model);
    char a[1024], b[1100];
    out_dir(a, sizeof a, name);
    ds_animate_options o = options(&s, a);
    ds_animate_result res;
    ds_error err;
    int rc = ds_animate_run(&s, &o, &res, &err);
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK && res.status == DS_OK);
    CHECK(res.total == 11 && res.frames == 11);
    CHECK(exists(a, 1) && exists(a, 11) && !exists(a, 0) && !exists(a, 12));
    CHECK(check_csv(a, 60, 0.05, 11));

    /* the same request again: the same pixels */
    snprintf(b, sizeof b, "%s_again", a);
    o.out_dir = b;
    o.encoders = 2;
    rc = ds_animate_run(&s, &o, &res, &err);
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK && res.frames == 11);
    int w = 0, h = 0, w2 = 0, h2 = 0;
    unsigned char *f1 = load(a, 5, &w, &h), *g1 = load(b, 5, &w2, &h2), *f2 = load(a, 6, &w, &h);
    CHECK(f1 && g1 && f2 && w == 640 && h == 360 && w2 == 640 && h2 == 360);
    if (f1 && g1 && f2) {
        CHECK(memcmp(f1, g1, (size_t)w * (size_t)h * 3) == 0);
        /* the next frame: a new state, a new picture */
        CHECK(memcmp(f1, f2, (size_t)w * (size_t)h * 3) != 0);
    }
    free(f1);
    free(g1);
    free(f2);
}

static void test_bad_options(void) {
    ds_scenario s = scenario(DS_MODEL_TOOL);
    ds_animate_options o = options(&s, "/nonexistent-dir-for-test");
    ds_animate_result res;
    ds_error err;
    o.fps = 0;
    CHECK(ds_animate_run(&s, &o, &res, &err) == DS_ERR_RANGE);
    o = options(&s, "x");
    o.from = 10;
    o.to = 5;
    CHECK(ds_animate_run(&s, &o, &res, &err) == DS_ERR_RANGE);
}

int main(void) {
    DS_RUN(test_counts);
    test_run(DS_MODEL_TOOL, "tool");
    test_run(DS_MODEL_BENCHMARK, "benchmark");
    DS_RUN(test_bad_options);
    return ds_test_finish();
}
