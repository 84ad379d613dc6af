/* drillscope animate: composite frames of one scenario as numbered PNGs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "ds_file.h"
#include "drillscope/ds_batch.h"
#include "ds_animate.h"

static void help(void) {
    printf("usage: drillscope animate CONFIG --scenario NAME -o DIR [--from T0] [--to T1]\n"
           "                          [--fps F] [--speed S] [--size WxH] [--exaggeration X]\n"
           "                          [--tool-exaggeration Y] [--encoders N] [--processes P]\n"
           "                          [--set section.key=value]... [--quiet]\n\n"
           "Writes DIR/frame_00001.png, ... and DIR/frames.csv (each frame's time and state).\n"
           "Frame k shows simulated time T0 + (k - 1) S / F: F is the video frame rate, S the\n"
           "simulated seconds per video second (below 1 slow motion, above 1 time lapse).\n"
           "T1 defaults to the end of the run.  --size takes WxH or 720p / 1080p.\n"
           "X scales the bit's axial motion and the rock relief, Y the tool contraction (both\n"
           "stated on every frame).  Defaults come from the [animation] keys (see\n"
           "'drillscope keys'); options given here override them.  Encode the frames with\n"
           "  ffmpeg -framerate F -i DIR/frame_%%05d.png -pix_fmt yuv420p out.mp4\n"
           "P worker processes render chunks of frames side by side (default: one per core;\n"
           "1: this process alone); N PNG encoder threads run beside each renderer.  The\n"
           "frames are the same whatever P and N.\n");
}

/* A number option's value; 0 on a usage error (printed). */
static int number(int argc, char **argv, int *i, double *out) {
    const char *v = ds_cli_value(argc, argv, i, "animate");
    if (!v) return 0;
    char *end;
    double x = strtod(v, &end);
    if (end == v || *end) {
        ds_cli_error("animate", "%s expects a number, got '%s'", argv[*i - 1], v);
        return 0;
    }
    *out = x;
    return 1;
}

static int parse_size(const char *v, int *w, int *h) {
    if (strcmp(v, "720p") == 0) return *w = 1280, *h = 720, 1;
    if (strcmp(v, "1080p") == 0) return *w = 1920, *h = 1080, 1;
    char *end;
    long a = strtol(v, &end, 10);
    if (end == v || (*end != 'x' && *end != 'X')) return 0;
    const char *q = end + 1;
    long b = strtol(q, &end, 10);
    if (end == q || *end || a < 480 || b < 270 || a > 8192 || b > 8192) return 0;
    *w = (int)a;
    *h = (int)b;
    return 1;
}

typedef struct progress {
    int quiet, tty, last_pct;
} progress;

static void on_progress(int frame, int total, double t, void *user) {
    progress *p = user;
    if (p->quiet) return;
    int pct = total > 0 ? (int)(100.0 * frame / total) : 100;
    if (p->tty) {
        if (pct != p->last_pct || frame == total)
            fprintf(stderr, "\ranimate: frame %d/%d (t = %.2f s) %3d %%", frame, total, t, pct);
        if (frame == total) fputc('\n', stderr);
    } else if (pct / 10 != p->last_pct / 10 || frame == total) {
        fprintf(stderr, "animate: frame %d/%d (t = %.2f s) %d %%\n", frame, total, t, pct);
    }
    p->last_pct = pct;
}

int ds_cmd_animate(int argc, char **argv) {
    ds_cli_common c = {0};
    const char *dir = NULL, *size = NULL;
    /* each option overrides its [animation] key only when given: no value
     * of its own stands for "not given" */
    double from = 0, to = 0, fps = 0, speed = 0, xa = 0, xt = 0, enc = 1, procs = 0;
    int has_from = 0, has_to = 0, has_fps = 0, has_speed = 0, has_xa = 0, has_xt = 0;
    int has_procs = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int ok = 1;
        if (strcmp(a, "--help") == 0) {
            help();
            return DS_EXIT_OK;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            ok = (dir = ds_cli_path(argc, argv, &i, "animate")) != NULL;
        } else if (strcmp(a, "--size") == 0) {
            ok = (size = ds_cli_value(argc, argv, &i, "animate")) != NULL;
        } else if (strcmp(a, "--from") == 0) {
            ok = number(argc, argv, &i, &from);
            has_from = 1;
        } else if (strcmp(a, "--to") == 0) {
            ok = number(argc, argv, &i, &to);
            has_to = 1;
        } else if (strcmp(a, "--fps") == 0) {
            ok = number(argc, argv, &i, &fps);
            has_fps = 1;
        } else if (strcmp(a, "--speed") == 0) {
            ok = number(argc, argv, &i, &speed);
            has_speed = 1;
        } else if (strcmp(a, "--exaggeration") == 0) {
            ok = number(argc, argv, &i, &xa);
            has_xa = 1;
        } else if (strcmp(a, "--tool-exaggeration") == 0) {
            ok = number(argc, argv, &i, &xt);
            has_xt = 1;
        } else if (strcmp(a, "--encoders") == 0) {
            ok = number(argc, argv, &i, &enc);
        } else if (strcmp(a, "--processes") == 0) {
            ok = number(argc, argv, &i, &procs);
            has_procs = 1;
        } else {
            int r = ds_cli_common_arg(&c, argc, argv, &i, "animate");
            if (r < 0) return DS_EXIT_USAGE;
            if (r == 0) {
                ds_cli_error("animate", "unknown option '%s' (see --help)", a);
                return DS_EXIT_USAGE;
            }
        }
        if (!ok) return DS_EXIT_USAGE;
    }
    if (!c.config || !c.scenario || !dir) {
        ds_cli_error("animate", "needs CONFIG, --scenario NAME and -o DIR (see --help)");
        return DS_EXIT_USAGE;
    }
    ds_scenario s;
    int rc = ds_cli_load_scenario(&c, &s);
    if (rc) return rc;
    ds_animate_options o;
    ds_animate_options_from(&s.animation, &o);
    o.out_dir = dir;
    if (has_from) o.from = from;
    if (has_to) o.to = to;
    if (has_fps) o.fps = fps;
    if (has_speed) o.speed = speed;
    if (has_xa) o.axial_exaggeration = xa;
    if (has_xt) o.tool_exaggeration = xt;
    if (size && !parse_size(size, &o.width, &o.height)) {
        ds_cli_error("animate",
                     "--size expects WxH (480x270 to 8192x8192), 720p or 1080p, got "
                     "'%s'",
                     size);
        return DS_EXIT_USAGE;
    }
    if (size && (o.width % 2 || o.height % 2)) {
        ds_cli_error("animate",
                     "--size %dx%d: width and height must be even (video encoders, "
                     "H.264 in yuv420p, need even frame sizes); use %dx%d",
                     o.width, o.height, o.width + o.width % 2, o.height + o.height % 2);
        return DS_EXIT_USAGE;
    }
    if (!(enc >= 1 && enc <= 8 && enc == (int)enc)) {
        ds_cli_error("animate", "--encoders expects 1 to 8");
        return DS_EXIT_USAGE;
    }
    o.encoders = (int)enc;
    if (!has_procs) {
        const int cores = ds_batch_default_threads();
        procs = cores > 16 ? 16 : cores;
    }
    if (!(procs >= 1 && procs <= 64 && procs == (int)procs)) {
        ds_cli_error("animate", "--processes expects 1 to 64");
        return DS_EXIT_USAGE;
    }
    o.processes = (int)procs;
    progress p = {c.quiet, isatty(2), -1};
    o.progress = on_progress;
    o.progress_user = &p;
    o.cancel = ds_cli_interrupt_flag();
    ds_animate_result res;
    ds_error err;
    /* every option is checked before the first byte; then the leftovers of
     * killed runs go */
    if ((rc = ds_animate_check(&s, &o, &err)) != DS_OK) {
        fprintf(stderr, "%s: scenario %s: %s\n", c.config, s.name, err.message);
        return ds_cli_exit_code(rc);
    }
    ds_remove_temporaries(dir, DS_TEMP_DIR_ONLY);
    rc = ds_animate_run(&s, &o, &res, &err);
    if (rc == DS_STOP_INTERRUPTED) {
        ds_remove_temporaries(dir, DS_TEMP_DIR_ONLY);
        fprintf(stderr, "drillscope animate: interrupted after %d frames (kept in %s)\n",
                res.frames, dir);
        return DS_EXIT_INTERRUPTED;
    }
    if (rc != DS_OK) {
        ds_remove_temporaries(dir, DS_TEMP_DIR_ONLY);
        fprintf(stderr, "%s: scenario %s: %s\n", c.config, s.name, err.message);
        return ds_cli_exit_code(rc);
    }
    /* a longer sequence written here before must not mix into this one */
    ds_animate_remove_frames_after(dir, res.frames);
    if (res.status != DS_OK) {
        fprintf(stderr, "%s: scenario %s stopped outside the model after %d of %d frames: %s\n",
                c.config, s.name, res.frames, res.total, res.message);
        return ds_cli_exit_code(res.status);
    }
    if (!c.quiet)
        fprintf(stderr, "%s: %d frames %dx%d in %s (%.1f s, %.1f frames/s)\n", s.name, res.frames,
                o.width, o.height, dir, res.seconds, res.frames / res.seconds);
    return DS_EXIT_OK;
}
