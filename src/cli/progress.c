/* progress: stderr progress for long work. */
#define _POSIX_C_SOURCE 200809L
#include "progress.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "ds_clock.h"

void ds_progress_init(ds_progress *p, int quiet) {
    memset(p, 0, sizeof *p);
    p->quiet = quiet;
    p->tty = isatty(STDERR_FILENO);
    p->last_decile = -1;
}

void ds_progress_update(const char *stage, int done, int total, void *user) {
    ds_progress *p = user;
    if (p->quiet || total <= 0) return;
    if (strcmp(stage, p->stage) != 0) {
        if (p->tty && p->stage[0]) fputc('\n', stderr);
        snprintf(p->stage, sizeof p->stage, "%s", stage);
        p->start = ds_clock_seconds();
        p->last_decile = -1;
    }
    const double elapsed = ds_clock_seconds() - p->start;
    const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
    if (p->tty) {
        enum { WIDTH = 30 };
        int fill = (int)((long)WIDTH * done / total);
        char bar[WIDTH + 1];
        for (int i = 0; i < WIDTH; i++) bar[i] = i < fill ? '#' : '.';
        bar[WIDTH] = '\0';
        fprintf(stderr, "\r%-12s [%s] %d/%d  %.0f s, ETA %.0f s ", stage, bar, done, total, elapsed,
                eta);
        fflush(stderr);
    } else {
        int decile = (int)(10L * done / total);
        if (decile != p->last_decile) {
            p->last_decile = decile;
            fprintf(stderr, "%s: %d/%d (%.1f s, ETA %.0f s)\n", stage, done, total, elapsed, eta);
        }
    }
}

void ds_progress_finish(ds_progress *p) {
    if (!p->quiet && p->tty && p->stage[0]) fputc('\n', stderr);
    p->stage[0] = '\0';
}

void ds_progress_warning(const char *line, void *user) {
    ds_progress *p = user;
    /* the bar's line is unfinished: start the warning on a line of its own */
    if (!p->quiet && p->tty && p->stage[0]) fputc('\n', stderr);
    fprintf(stderr, "drillscope: warning: %s\n", line);
    p->stage[0] = '\0'; /* the next update starts the bar afresh */
}
