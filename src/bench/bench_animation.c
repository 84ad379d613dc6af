/* bench_animation: composite frames per second of `drillscope animate`, and
 * whether its memory stays flat in the number of frames. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "ds_animate.h"
#include "ds_bench.h"

static long peak_rss_kib(void) {
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
}

static void remove_frames(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char path[4096];
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        unlink(path);
    }
    closedir(d);
    rmdir(dir);
}

/* One run of PROFILED frames with every stage waited for (ds_frame_set_profile):
 * milliseconds per frame of each stage, wall and CPU (all threads). */
enum { PROFILED = 60 };
static int profile_frames(const ds_scenario *s, const char *dir, FILE *out, ds_error *err) {
    ds_animate_options o;
    ds_animate_options_from(&s->animation, &o);
    o.out_dir = dir;
    o.from = 150.0;
    o.to = o.from + (PROFILED - 1) / o.fps;
    ds_animate_profile p;
    memset(&p, 0, sizeof p);
    o.profile = &p;
    ds_animate_result res;
    int rc = ds_animate_run(s, &o, &res, err);
    if (rc != DS_OK) return rc;
    const double n = p.frame.frames > 0 ? p.frame.frames : 1;
    fprintf(out,
            "animate: %d frames 1280x720 stage by stage, each waited for (ms per frame, "
            "wall / CPU of all threads):\n",
            p.frame.frames);
    double wall = 0, cpu = 0;
    for (int k = 0; k < DS_FRAME_STAGES; k++) {
        fprintf(out, "animate:   %-14s %6.2f / %6.2f\n", ds_frame_stage_name((ds_frame_stage)k),
                1e3 * p.frame.wall[k] / n, 1e3 * p.frame.cpu[k] / n);
        wall += p.frame.wall[k];
        cpu += p.frame.cpu[k];
    }
    fprintf(out, "animate:   %-14s %6.2f / %6.2f\n", "drawing", 1e3 * wall / n, 1e3 * cpu / n);
    fprintf(out, "animate:   %-14s %6.2f / %6.2f\n", "RGB copy", 1e3 * p.readback_wall / n,
            1e3 * p.readback_cpu / n);
    fprintf(out, "animate:   %-14s %6.2f / %6.2f (encoder thread)\n", "PNG", 1e3 * p.png_wall / n,
            1e3 * p.png_cpu / n);
    fprintf(out, "animate:   %-14s %6.2f wall\n", "simulation", 1e3 * p.simulate_wall / n);
    return DS_OK;
}

int ds_bench_animation(FILE *out, ds_error *err) {
    ds_scenario s;
    ds_scenario_defaults(&s);
    snprintf(s.name, sizeof s.name, "bench");
    ds_params_resolve(&s.phys);
    s.run.model = DS_MODEL_TOOL;
    s.run.initial.bit_velocity = 1e-3;
    const char *tmp = getenv("TMPDIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/drillscope-bench-anim-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) return ds_error_set(err, DS_ERR_IO, "bench: cannot create %s", dir);
    static const int counts[2] = {100, 300};
    long rss[3];
    rss[0] = peak_rss_kib();
    int rc = DS_OK;
    for (int encoders = 1; encoders <= 2 && rc == DS_OK; encoders++) {
        for (int r = 0; r < 2 && rc == DS_OK; r++) {
            ds_animate_options o;
            ds_animate_options_from(&s.animation, &o);
            o.out_dir = dir;
            o.encoders = encoders;
            o.from = 150.0; /* in the limit cycle: stick-slip, a rich profile */
            o.to = o.from + (counts[r] - 1) / o.fps;
            ds_animate_result res;
            rc = ds_animate_run(&s, &o, &res, err);
            if (rc != DS_OK) break;
            rss[r + 1] = peak_rss_kib();
            /* the pre-roll to `from` is simulation only: time it apart */
            fprintf(
                out,
                "animate: %d composite frames 1280x720 (3-D view 4x MSAA, PNG, %d encoder thread%s): "
                "%.2f s, %.1f frames/s including the %.0f s pre-roll\n",
                res.frames, encoders, encoders > 1 ? "s" : "", res.seconds,
                res.frames / res.seconds, o.from);
        }
        if (rc == DS_OK && encoders == 1)
            fprintf(out,
                    "animate: peak RSS %ld KiB after 100 frames, %ld KiB after 300 (growth "
                    "%+ld KiB)\n",
                    rss[1], rss[2], rss[2] - rss[1]);
    }
    if (rc == DS_OK) rc = profile_frames(&s, dir, out, err);
    remove_frames(dir);
    return rc;
}
