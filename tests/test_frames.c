/* Frames in worker processes and the teaching frame's layout:
 * - ds_workers: every job run once, results back, claims that start apart,
 *   a failing job, a killed worker, workers that cannot start, a cancel;
 * - ds_animate_run over two processes: the same frames and frames.csv,
 *   byte for byte, as one process (these fork: they run before this
 *   process makes a GL context);
 * - the captions' band across the bottom covering nothing, text scale in
 *   the layout, the strips' legends above their plots, animation.text_scale
 *   read and checked. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "drillscope/ds_config.h"
#include "drillscope/ds_sim.h"
#include "ds_animate.h"
#include "ds_clock.h"
#include "ds_file.h"
#include "ds_frame.h"
#include "ds_gl.h"
#include "ds_plot.h"
#include "ds_png.h"
#include "ds_test.h"
#include "ds_test_files.h"
#include "ds_workers.h"

/* ---- ds_workers ------------------------------------------------------- */

typedef struct wres {
    int value;
    int pid;
} wres;

typedef struct wspec {
    int fail_job, kill_job, fail_init, nap_ms;
} wspec;

static int w_init(void *user, int worker, void **state, ds_error *err) {
    (void)worker;
    *state = NULL;
    const wspec *s = user;
    return s->fail_init ? ds_error_set(err, DS_ERR_GL, "no context here") : DS_OK;
}

static int w_run(void *user, void *state, int job, void *result, volatile int *units,
                 const volatile int *cancel, ds_error *err) {
    (void)state;
    const wspec *s = user;
    wres *r = result;
    if (s->nap_ms) {
        struct timespec t = {0, (long)s->nap_ms * 1000000L};
        nanosleep(&t, NULL);
    }
    if (job == s->kill_job) raise(SIGKILL);
    if (*cancel) return ds_error_set(err, DS_STOP_INTERRUPTED, "stopped");
    if (job == s->fail_job) return ds_error_set(err, DS_ERR_IO, "job %d: disk full", job);
    r->value = job * job;
    r->pid = (int)getpid();
    __atomic_add_fetch(units, 1, __ATOMIC_RELAXED);
    return DS_OK;
}

static int run_workers(wspec *s, int jobs, int workers, int cancel_now, int *rc_out, wres *res,
                       int *units, ds_error *err) {
    ds_workers_spec spec = {.jobs = jobs,
                            .workers = workers,
                            .result_size = sizeof(wres),
                            .user = s,
                            .init = w_init,
                            .run = w_run};
    ds_workers *w = NULL;
    int rc = ds_workers_start(&spec, &w, err);
    if (rc != DS_OK) return rc;
    if (cancel_now) ds_workers_cancel(w);
    while (!ds_workers_done(w)) {
        struct timespec t = {0, 5000000L};
        nanosleep(&t, NULL);
    }
    *units = ds_workers_units(w);
    return ds_workers_finish(w, rc_out, res, err);
}

static void test_workers(void) {
    enum { N = 8, MOST = 32 }; /* jobs in most cases; in the cancel case */
    int rc[MOST], units = 0;
    wres res[MOST];
    ds_error err;
    DS_CASE("every job once, results back");
    wspec s = {.fail_job = -1, .kill_job = -1, .nap_ms = 20};
    memset(res, 0, sizeof res);
    CHECK(run_workers(&s, N, 2, 0, rc, res, &units, &err) == DS_OK);
    CHECK(units == N);
    int ok = 1;
    for (int j = 0; j < N; j++)
        ok &= rc[j] == DS_OK && res[j].value == j * j && res[j].pid != (int)getpid() &&
              res[j].pid > 0;
    CHECK(ok);
    /* worker 1 starts at job N/2: the first jobs of the two halves run side by side */
    CHECK(res[0].pid != res[N / 2].pid);

    DS_CASE("a failing job fails the batch with its message");
    s = (wspec){.fail_job = 5, .kill_job = -1};
    CHECK(run_workers(&s, N, 3, 0, rc, res, &units, &err) == DS_ERR_IO);
    CHECK(strstr(err.message, "job 5: disk full") != NULL);
    CHECK(rc[5] == DS_ERR_IO && rc[4] == DS_OK && rc[6] == DS_OK);

    DS_CASE("a killed worker is named, the others finish");
    s = (wspec){.fail_job = -1, .kill_job = 2, .nap_ms = 5};
    CHECK(run_workers(&s, N, 2, 0, rc, res, &units, &err) == DS_ERR_INTERNAL);
    CHECK(strstr(err.message, "signal 9") != NULL);
    CHECK(rc[2] == DS_ERR_INTERNAL && rc[N - 1] == DS_OK);

    DS_CASE("no worker starts: the init error");
    s = (wspec){.fail_job = -1, .kill_job = -1, .fail_init = 1};
    CHECK(run_workers(&s, N, 2, 0, rc, res, &units, &err) == DS_ERR_GL);
    CHECK(strstr(err.message, "no context here") != NULL && units == 0);

    DS_CASE("a cancel stops the workers");
    s = (wspec){.fail_job = -1, .kill_job = -1, .nap_ms = 30};
    CHECK(run_workers(&s, MOST, 2, 1, rc, res, &units, &err) == DS_STOP_INTERRUPTED);
    CHECK(units < MOST);

    DS_CASE("a bad spec");
    ds_workers *w = NULL;
    ds_workers_spec bad = {.jobs = 1, .workers = 0, .run = w_run};
    CHECK(ds_workers_start(&bad, &w, &err) == DS_ERR_RANGE && w == NULL);
}

/* ---- animation over worker processes ------------------------------------ */

static ds_scenario scenario(void) {
    ds_scenario s;
    ds_scenario_defaults(&s);
    snprintf(s.name, sizeof s.name, "test_frames");
    ds_params_resolve(&s.phys);
    s.run.model = DS_MODEL_TOOL;
    s.run.initial.bit_velocity = 1e-3;
    return s;
}

static void dir_for(char *buf, size_t size, const char *name) {
    const char *b = getenv("DS_BINARY_DIR");
    snprintf(buf, size, "%s/test_frames_%s", b ? b : ".", name);
}

static int progress_calls;
static void count_progress(int frame, int total, double t, void *user) {
    (void)frame;
    (void)total;
    (void)t;
    (void)user;
    progress_calls++;
}

static void test_parallel_animate(void) {
    ds_scenario s = scenario();
    char a[1024], b[1024];
    dir_for(a, sizeof a, "two_processes");
    dir_for(b, sizeof b, "one_process");
    ds_animate_options o;
    ds_animate_options_from(&s.animation, &o);
    o.width = 640;
    o.height = 360;
    o.from = 60;
    o.to = 61.5;
    o.fps = 10;
    o.out_dir = a;
    o.processes = 2;
    o.progress = count_progress;
    ds_animate_result r1, r2;
    ds_error err;
    const double before = ds_clock_seconds();
    int rc = ds_animate_run(&s, &o, &r1, &err);
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK && r1.frames == 16 && r1.total == 16 && r1.status == DS_OK);
    CHECK(progress_calls > 0);
    /* this process's first GL context: no fork after it */
    o.out_dir = b;
    o.processes = 1;
    const double between = ds_clock_seconds();
    rc = ds_animate_run(&s, &o, &r2, &err);
    const double after = ds_clock_seconds();
    CHECK(rc == DS_OK && r2.frames == 16);
    /* each run's end on the shared clock: within its call, seconds after its start */
    CHECK(r1.ended - r1.seconds >= before && r1.ended <= between);
    CHECK(r2.ended - r2.seconds >= between && r2.ended <= after);
    int same = 1;
    for (int k = 1; k <= 16; k++) {
        char pa[1100], pb[1100];
        snprintf(pa, sizeof pa, "%s/frame_%05d.png", a, k);
        snprintf(pb, sizeof pb, "%s/frame_%05d.png", b, k);
        same &= ds_test_same_file(pa, pb);
    }
    CHECK(same);
    char ca[1100], cb[1100];
    snprintf(ca, sizeof ca, "%s/frames.csv", a);
    snprintf(cb, sizeof cb, "%s/frames.csv", b);
    CHECK(ds_test_same_file(ca, cb));
    /* no chunk's CSV left behind */
    snprintf(ca, sizeof ca, "%s/frames.csv.part000", a);
    CHECK(access(ca, F_OK) != 0);
}

/* ---- layout --------------------------------------------------------------- */

static int inside(ds_frame_rect r, float W, float H) {
    return r.x >= 0 && r.y >= 0 && r.x + r.w <= W + 0.01f && r.y + r.h <= H + 0.01f;
}

static int apart(ds_frame_rect a, ds_frame_rect b) {
    return a.x + a.w <= b.x + 0.01f || b.x + b.w <= a.x + 0.01f || a.y + a.h <= b.y + 0.01f ||
           b.y + b.h <= a.y + 0.01f;
}

static void test_layout(void) {
    ds_scenario s = scenario();
    ds_sim *sim = NULL;
    ds_error err;
    CHECK(ds_sim_create(&s.phys, &s.run, NULL, &sim, &err) == DS_OK);
    if (!sim) return;
    enum { W = 1280, H = 720 };
    ds_gl *gl = NULL;
    if (ds_gl_create(W, H, 0, &gl, &err) != DS_OK) {
        fprintf(stderr, "no GL: %s\n", err.message);
        CHECK(0);
        ds_sim_free(sim);
        return;
    }
    for (int captions = 0; captions <= 1; captions++)
        for (int k = 0; k < 2; k++) {
            const double scale = k ? 1.3 : 1.0;
            ds_frame_setup fs = {gl, W, H, "lecture", DS_MODEL_TOOL, &s.phys, ds_sim_groups(sim),
                                 50, 4, 4, 1.5,       captions,      scale};
            ds_frame *f = NULL;
            CHECK(ds_frame_create(&fs, &f, &err) == DS_OK);
            if (!f) continue;
            ds_frame_layout L;
            ds_frame_get_layout(f, &L);
            ds_frame_rect all[6] = {L.title, L.view, L.profile, L.strips, L.es, L.caption};
            int ok = 1;
            for (int i = 0; i < 6; i++) {
                ok &= inside(all[i], (float)W, (float)H);
                for (int j = i + 1; j < 6; j++) ok &= apart(all[i], all[j]);
            }
            DS_CASE(captions ? "captions: nothing overlaps" : "no captions: nothing overlaps");
            CHECK(ok);
            if (captions) {
                DS_CASE("captions: a band across the bottom, below everything");
                CHECK(L.caption.h > 20 && L.caption.w == (float)W &&
                      L.caption.y + L.caption.h == (float)H);
                CHECK(L.view.y + L.view.h <= L.caption.y && L.strips.y + L.strips.h <= L.caption.y);
            } else {
                CHECK(L.caption.h == 0 && L.view.y + L.view.h == (float)H);
            }
            DS_CASE("text scale: a taller title bar");
            CHECK(L.title.h == (k ? 52.0f : 40.0f));
            if (captions && k) {
                /* drawn: the band dark with white text; the view's top rows
                 * (under the regime badge) the background, no caption box */
                ds_sample now = {0};
                now.t = 60;
                now.regime = DS_REGIME_AXIAL_STICK;
                now.wc = 9e3;
                now.wf = 68e3;
                ds_sample hist[2] = {now, now};
                hist[0].t = 58;
                double sector[65] = {0}, rev[721] = {0};
                ds_frame_input in = {&now, hist, 2, sector, 65, rev, 721};
                ds_gl_bind(gl);
                CHECK(ds_frame_draw(f, &in, &err) == DS_OK);
                unsigned char *rgb = malloc((size_t)W * (size_t)H * 3);
                CHECK(rgb != NULL);
                if (rgb) ds_frame_read_rgb(f, rgb);
                if (rgb) {
                    int dark = 0, white = 0, n = 0;
                    for (int y = (int)L.caption.y + 1; y < H - 1; y++)
                        for (int x = 0; x < W; x += 3, n++) {
                            const unsigned char *p = rgb + ((size_t)y * (size_t)W + (size_t)x) * 3;
                            dark += p[0] == 0x1d && p[1] == 0x27 && p[2] == 0x33;
                            white += p[0] > 240 && p[1] > 240 && p[2] > 240;
                        }
                    DS_CASE("captions: drawn in their band");
                    CHECK(dark > n / 2 && white > 50);
                    /* a column right of the badge, 100 px below the title: gradient, not box */
                    const unsigned char *q = rgb + ((size_t)(L.view.y + 100) * (size_t)W + 300) * 3;
                    CHECK(!(q[0] == 0x1d && q[1] == 0x27 && q[2] == 0x33) && q[2] > 150);
                }
                free(rgb);
            }
            ds_frame_free(f);
        }
    ds_gl_free(gl);
    ds_sim_free(sim);
}

/* The strips as frame.c lays them out: a title per panel and the legends
 * above the plots, where they hide no data, also with larger text. */
static void test_strip_legends(void) {
    static double t[200], y[200];
    for (int i = 0; i < 200; i++) {
        t[i] = 0.02 * i;
        y[i] = 60 + 20 * sin(t[i] * 7);
    }
    for (int k = 0; k < 2; k++) {
        ds_figure *f = NULL;
        ds_error err;
        CHECK(ds_figure_create(459, 472, 4, 1, &f, &err) == DS_OK);
        if (!f) return;
        ds_figure_scale(f, 0.8f);
        ds_figure_text_scale(f, k ? 1.3f : 1.0f);
        static const char *titles[4] = {"bit axial velocity [mm/s]", "WOB [kN]", "TOB [kN m]",
                                        "tool contraction [mm]"};
        for (int i = 0; i < 4; i++) {
            ds_panel *p = ds_figure_panel(f, i);
            ds_panel_letter(p, NULL);
            ds_panel_title(p, titles[i]);
            ds_panel_xrange(p, 0, 4);
            ds_panel_series(p, i == 1 ? "W" : NULL, ds_xy_arrays(t, y, 200), NULL);
            if (i == 1) {
                ds_panel_series(p, "W_c", ds_xy_arrays(t, y, 200), NULL);
                ds_panel_series(p, "W_f", ds_xy_arrays(t, y, 200), NULL);
                ds_panel_hline(p, 69, "W_{f,max}", NULL);
            }
            if (i == 0) ds_panel_shade(p, 1, 2, ds_rgb_hex(0xf0a030, 0.2f), "axial stick");
            ds_panel_legend(p, i < 2 ? DS_LEGEND_ABOVE : DS_LEGEND_NONE);
        }
        CHECK(ds_figure_layout(f, &err) == DS_OK);
        DS_CASE(k ? "strip legends above their plots, text x1.3"
                  : "strip legends above their plots");
        for (int i = 0; i < 2; i++) {
            ds_panel_layout L;
            CHECK(ds_figure_panel_layout(f, i, &L) == 0);
            CHECK(L.legend.w > 0 && L.legend.y + L.legend.h <= L.plot.y + 0.5f);
        }
        ds_figure_free(f);
    }
}

static void test_text_scale_key(void) {
    const char *good = "[animation]\ntext_scale = 1.3\n[scenario lecture]\n";
    const char *bad = "[animation]\ntext_scale = 5\n[scenario lecture]\n";
    ds_config *cfg = NULL;
    ds_error err;
    ds_scenario s;
    CHECK(ds_config_load_memory(good, strlen(good), "good.ini", &cfg, &err) == DS_OK);
    CHECK(cfg && ds_config_resolve(cfg, "lecture", NULL, 0, &s, &err) == DS_OK);
    CHECK(s.animation.text_scale == 1.3);
    ds_config_free(cfg);
    cfg = NULL;
    int rc = ds_config_load_memory(bad, strlen(bad), "bad.ini", &cfg, &err);
    if (rc == DS_OK) rc = ds_config_resolve(cfg, "lecture", NULL, 0, &s, &err);
    if (rc != DS_OK) fprintf(stderr, "(expected) %s [%d]\n", err.message, rc);
    CHECK(rc != DS_OK && strstr(err.message, "bad.ini:2") && strstr(err.message, "text_scale"));
    ds_config_free(cfg);
    ds_animation_settings a;
    ds_animation_settings_defaults(&a);
    CHECK(a.text_scale == 1.0);
}

int main(void) {
    /* forks first: no GL context may exist in this process before */
    DS_RUN(test_workers);
    DS_RUN(test_parallel_animate);
    DS_RUN(test_layout);
    DS_RUN(test_strip_legends);
    DS_RUN(test_text_scale_key);
    return ds_test_finish();
}
