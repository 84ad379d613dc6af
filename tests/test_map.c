/* End to end: `drillscope map` on tests/configs/map_small.ini.
 *  - every cell is the run `simulate --set KEY=<SI value>` gives: the map's
 *    averages equal simulate's to the last bit, its gains are their ratios;
 *  - the thread count changes no byte of the CSV, JSON (timings aside) or PNG;
 *  - over the tool's keys the benchmark runs once (and its values are the
 *    same in every cell), and the ROP gain is the ratio of the two V_0
 *    sweeps' read-offs, interpolated here independently;
 *  - a cell whose run fails is reported as failed (CSV, JSON, warning,
 *    exit status under --strict), the others still run;
 *  - bad axes are "file:line" or "--x:" errors with nothing written;
 *  - the approximations (early stop, warm start) are named in the CSV, JSON
 *    and figure note, and keep <W> within their tolerance (1 %) of the exact
 *    cells where those have settled (the gains, ratios of two averages,
 *    within 2 %); a report refuses a warm start (its runs are independent).
 *
 * usage: test_map DRILLSCOPE CONFIG WORK_DIR */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ds_png.h"
#include "ds_test.h"
#include "ds_test_files.h"

static const char *bin, *cfg, *work;

/* The text of "key": VALUE on the line at or after *pos (the rest of the
 * line, no trailing comma), advancing *pos past it; NULL when absent. */
static const char *json_member(const char **pos, const char *key, char *buf, size_t size) {
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(*pos, pat);
    if (!p) return NULL;
    p += strlen(pat);
    size_t n = strcspn(p, ",\n");
    if (n >= size) n = size - 1;
    memcpy(buf, p, n);
    buf[n] = '\0';
    *pos = p + n;
    return buf;
}

/* simulate's value of key for the scenario with the overrides; 0 on success. */
static int simulate(const char *scenario, const char *sets, const char *key, char *value,
                    size_t size) {
    char cmd[16384], json[4096];
    snprintf(json, sizeof json, "%s/sim.json", work);
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario %s %s --json '%s' --quiet", bin, cfg,
             scenario, sets, json);
    if (ds_test_run(cmd) != 0) return -1;
    char *text = ds_test_slurp(json, NULL);
    const char *pos = text;
    int rc = text && json_member(&pos, key, value, size) ? 0 : -1;
    free(text);
    return rc;
}

/* A map cell of the JSON: the next one at or after *pos. */
typedef struct cell {
    char x_si[64], y_si[64], model[32], wob[64], gain[64], status[32];
} cell;

static int next_cell(const char **pos, cell *c) {
    const char *p = strstr(*pos, "\"x_si\"");
    if (!p) return 0;
    const char *end = strstr(p, "\"reason\"");
    if (!end) return 0;
    memset(c, 0, sizeof *c);
    const char *q = p;
    json_member(&q, "x_si", c->x_si, sizeof c->x_si);
    json_member(&q, "y_si", c->y_si, sizeof c->y_si);
    json_member(&q, "model", c->model, sizeof c->model);
    const char *w = q;
    if (json_member(&w, "wob_mean_kN", c->wob, sizeof c->wob) && w > end) c->wob[0] = '\0';
    const char *g = q;
    if (json_member(&g, "efficiency_gain", c->gain, sizeof c->gain) && g > end) c->gain[0] = '\0';
    const char *s = q;
    /* the cell's own status: the last "status" before "reason" */
    char st[32];
    while (json_member(&s, "status", st, sizeof st) && s < end)
        snprintf(c->status, sizeof c->status, "%s", st);
    *pos = end + 1;
    return 1;
}

/* ---- cells are simulate's runs ------------------------------------------------ */

static void cells_are_simulate_runs(void) {
    char cmd[8192], path[4096];
    snprintf(cmd, sizeof cmd, "'%s' map '%s' --map speed -o '%s/t1' --threads 1 --quiet", bin, cfg,
             work);
    CHECK(ds_test_run(cmd) == 0);
    snprintf(path, sizeof path, "%s/t1/speed.json", work);
    char *json = ds_test_slurp(path, NULL);
    CHECK(json != NULL);
    if (!json) return;
    int cells = 0, matched = 0, gains = 0;
    const char *pos = json;
    cell c, bm = {0};
    while (next_cell(&pos, &c)) {
        cells++;
        char sets[1024], wob[64], eff[64];
        snprintf(sets, sizeof sets,
                 "--set 'drive.rotary_speed=%s rad/s' --set 'drive.rop=%s m/s'%s", c.x_si, c.y_si,
                 strcmp(c.model, "\"benchmark\"") == 0 ? " --set run.model=benchmark" : "");
        CHECK(simulate("ast_50", sets, "wob_mean_kN", wob, sizeof wob) == 0);
        if (strcmp(wob, c.wob) == 0)
            matched++;
        else
            fprintf(stderr, "cell %s %s %s: map %s, simulate %s\n", c.x_si, c.y_si, c.model, c.wob,
                    wob);
        CHECK(simulate("ast_50", sets, "efficiency", eff, sizeof eff) == 0);
        if (strcmp(c.model, "\"benchmark\"") == 0) {
            bm = c;
            snprintf(bm.gain, sizeof bm.gain, "%s", eff); /* the benchmark's efficiency */
        } else if (strcmp(bm.x_si, c.x_si) == 0 && strcmp(bm.y_si, c.y_si) == 0) {
            const double ratio = strtod(eff, NULL) / strtod(bm.gain, NULL);
            CHECK(strtod(c.gain, NULL) == ratio);
            gains++;
        }
    }
    CHECK(cells == 12 && matched == cells && gains == 6);
    free(json);

    /* the thread count changes nothing */
    snprintf(cmd, sizeof cmd, "'%s' map '%s' --map speed -o '%s/t2' --threads 2 --quiet", bin, cfg,
             work);
    CHECK(ds_test_run(cmd) == 0);
    static const char *const ext[] = {"csv", "json", "png"};
    for (int k = 0; k < 3; k++) {
        char a[4096], b[4096];
        snprintf(a, sizeof a, "%s/t1/speed.%s", work, ext[k]);
        snprintf(b, sizeof b, "%s/t2/speed.%s", work, ext[k]);
        CHECK(ds_test_same_until(a, b, ",\n  \"timings_s\"")); /* all but the timings */
    }
    /* the figure: its size, and the diverging colours of the gain panel */
    unsigned char *rgb = NULL;
    int w = 0, h = 0;
    ds_error err;
    snprintf(path, sizeof path, "%s/t1/speed.png", work);
    CHECK(ds_png_read(path, &rgb, &w, &h, &err) == DS_OK && w == 1280 && h == 720);
    long red = 0, white = 0;
    for (long i = 0; rgb && i < (long)w * h; i++) {
        const unsigned char *p = rgb + 3 * i;
        red += p[0] > p[2] + 60;
        white += p[0] > 250 && p[1] > 250 && p[2] > 250;
    }
    CHECK(red > 2000 && white > (long)w * h / 10);
    free(rgb);
}

/* ---- the benchmark runs once over the tool's keys ------------------------------- */

/* V_0 where the sweep's WOB first reaches target (linear interpolation). */
static double read_off(const double *v, const double *wob, int n, double target) {
    for (int k = 0; k + 1 < n; k++)
        if ((wob[k] - target) * (wob[k + 1] - target) <= 0 && wob[k] != wob[k + 1])
            return v[k] + (target - wob[k]) * (v[k + 1] - v[k]) / (wob[k + 1] - wob[k]);
    return (double)NAN;
}

static void benchmark_shared(void) {
    char cmd[8192], path[4096], buf[64];
    snprintf(cmd, sizeof cmd, "'%s' map '%s' --map design -o '%s/d' --quiet", bin, cfg, work);
    CHECK(ds_test_run(cmd) == 0);
    snprintf(path, sizeof path, "%s/d/design.json", work);
    char *json = ds_test_slurp(path, NULL);
    CHECK(json != NULL);
    if (!json) return;
    const char *pos = json;
    /* 6 tool cells + 1 benchmark, each with a 4-point V_0 sweep for the read-off */
    CHECK(json_member(&pos, "simulations", buf, sizeof buf) && strcmp(buf, "35") == 0);
    CHECK(json_member(&pos, "shared_runs", buf, sizeof buf) && strcmp(buf, "25") == 0);
    cell c, first_bm = {0}, first_tool = {0};
    int bm = 0, same = 0;
    while (next_cell(&pos, &c)) {
        if (strcmp(c.model, "\"benchmark\"") != 0) {
            if (!first_tool.x_si[0]) first_tool = c;
            continue;
        }
        if (!bm++) first_bm = c;
        same += strcmp(c.wob, first_bm.wob) == 0;
    }
    CHECK(bm == 6 && same == 6);
    /* the ROP gain of the first cell from eight simulate runs */
    const char *gpos = strstr(json, "\"rop_gain\": ");
    CHECK(gpos != NULL);
    double gain = gpos ? strtod(gpos + strlen("\"rop_gain\": "), NULL) : (double)NAN;
    double v[4], wt[4], wb[4];
    for (int k = 0; k < 4; k++) {
        v[k] = 5.0 + k * (40.0 - 5.0) / 3.0;
        char sets[1024], wob[64];
        snprintf(sets, sizeof sets,
                 "--set 'tool.spring_stiffness=%s N/m' --set 'tool.lead_angle=%s rad' "
                 "--set 'drive.rop=%.17g ft/hr'",
                 first_tool.x_si, first_tool.y_si, v[k]);
        CHECK(simulate("ast_50", sets, "wob_mean_kN", wob, sizeof wob) == 0);
        wt[k] = strtod(wob, NULL);
        snprintf(sets, sizeof sets, "--set 'drive.rop=%.17g ft/hr'", v[k]);
        CHECK(simulate("bm_50", sets, "wob_mean_kN", wob, sizeof wob) == 0);
        wb[k] = strtod(wob, NULL);
    }
    const double expect = read_off(v, wt, 4, 75.0) / read_off(v, wb, 4, 75.0);
    CHECK_NEAR(gain, expect, 1e-9 * fabs(expect));
    free(json);
}

/* ---- failed cells ------------------------------------------------------------------ */

static void failed_cells(void) {
    char cmd[8192], path[4096];
    snprintf(cmd, sizeof cmd, "'%s' map '%s' --map kick -o '%s/k' --quiet 2>'%s/k.err'", bin, cfg,
             work, work);
    CHECK(ds_test_run(cmd) == 0);
    snprintf(path, sizeof path, "%s/k.err", work);
    char *err = ds_test_slurp(path, NULL);
    CHECK(err && strstr(err, "drillscope: warning: map kick, drive.rop = 10 ft/hr, "
                             "initial.bit_velocity = 35 mm/s (benchmark): bit bounce"));
    free(err);
    snprintf(path, sizeof path, "%s/k/kick.csv", work);
    char *csv = ds_test_slurp(path, NULL);
    CHECK(csv && strstr(csv, "\n10,35,benchmark,,,failed,\"bit bounce"));
    CHECK(csv && strstr(csv, "\n30,35,benchmark,8")); /* its neighbour ran */
    free(csv);
    snprintf(path, sizeof path, "%s/k/kick.json", work);
    char *json = ds_test_slurp(path, NULL);
    const char *pos = json;
    char buf[64];
    CHECK(json && json_member(&pos, "failed", buf, sizeof buf) && strcmp(buf, "1") == 0);
    CHECK(json && strstr(json, "\"wob_mean_kN\": null"));
    free(json);
    snprintf(path, sizeof path, "%s/k/kick.png", work);
    long long size = 0;
    int ours = 0;
    CHECK(ds_png_check_file(path, &size, &ours) == 1 && ours);
    snprintf(cmd, sizeof cmd, "'%s' map '%s' --map kick -o '%s/k' --quiet --strict 2>/dev/null",
             bin, cfg, work);
    const int rc = ds_test_run(cmd);
    CHECK(rc == 1);
}

/* ---- bad axes ---------------------------------------------------------------------- */

static void bad_axes(void) {
    char cmd[8192], path[4096];
    static const struct {
        const char *args, *message;
    } BAD[] = {
        {"--scenario ast_50 --x drive.bogus=1..2:3 --y drive.rop=5..10ft/hr:2",
         "--x: unknown key 'drive.bogus'"},
        {"--scenario ast_50 --x 'drive.rotary_speed=30..150 kN:3' --y drive.rop=5..10ft/hr:2",
         "--x:"},
        {"--scenario ast_50 --x drive.rotary_speed=30..150rpm:1 --y drive.rop=5..10ft/hr:2",
         "--x:"},
        {"--map nosuch", "no map 'nosuch'"},
    };
    for (size_t k = 0; k < sizeof BAD / sizeof BAD[0]; k++) {
        snprintf(cmd, sizeof cmd, "'%s' map '%s' %s -o '%s/bogus%zu' --quiet 2>'%s/bad.err'", bin,
                 cfg, BAD[k].args, work, k, work);
        const int rc = ds_test_run(cmd);
        CHECK(rc == 2);
        snprintf(path, sizeof path, "%s/bad.err", work);
        char *err = ds_test_slurp(path, NULL);
        CHECK(err && strstr(err, BAD[k].message));
        if (err && !strstr(err, BAD[k].message))
            fprintf(stderr, "expected '%s' in: %s", BAD[k].message, err);
        free(err);
        struct stat st;
        snprintf(path, sizeof path, "%s/bogus%zu", work, k);
        CHECK(stat(path, &st) != 0); /* nothing written */
    }
}

/* ---- approximations ------------------------------------------------------------- */

/* The column's values of the map CSV at path, row by row (n at most max). */
static int csv_column(const char *path, const char *name, double *v, char (*text)[96], int max) {
    char *csv = ds_test_slurp(path, NULL);
    if (!csv) return -1;
    int col = -1, n = 0, k = 0;
    char *line = strtok(csv, "\n");
    for (char *f = line; line && f; k++) {
        const size_t w = strcspn(f, ",");
        if (strlen(name) == w && strncmp(f, name, w) == 0) col = k;
        f = f[w] ? f + w + 1 : NULL;
    }
    while (col >= 0 && (line = strtok(NULL, "\n")) && n < max) {
        char *f = line;
        for (k = 0; k < col && f; k++) {
            if (*f == '"') f = strchr(f + 1, '"'); /* quoted texts hold no commas here */
            f = f ? strchr(f, ',') : NULL;
            if (f) f++;
        }
        if (!f) break;
        v[n] = *f == ',' || !*f ? (double)NAN : strtod(f, NULL);
        if (text) snprintf(text[n], sizeof text[n], "%.*s", (int)strcspn(f, ","), f);
        n++;
    }
    free(csv);
    return col < 0 ? -1 : n;
}

static void approximations(void) {
    /* long enough for the exact cells to reach their limit cycles */
    static const char LONG[] = "--set 'run.duration=300 s' --set 'run.average_from=150 s'";
    static const struct {
        const char *dir, *flags, *names[2];
    } RUNS[] = {
        {"ax", "", {NULL, NULL}},
        {"ae", "--early-stop", {"early_stop", NULL}},
        {"aw", "--warm-start", {"warm_start", NULL}},
        {"ab", "--early-stop --warm-start", {"early_stop", "warm_start"}},
    };
    enum { ROWS = 12 };
    double wob[4][ROWS], gain[4][ROWS];
    char how[4][ROWS][96];
    for (int k = 0; k < 4; k++) {
        char cmd[8192], path[4096];
        snprintf(cmd, sizeof cmd, "'%s' map '%s' --map speed %s %s -o '%s/%s' --quiet", bin, cfg,
                 LONG, RUNS[k].flags, work, RUNS[k].dir);
        CHECK(ds_test_run(cmd) == 0);
        snprintf(path, sizeof path, "%s/%s/speed.csv", work, RUNS[k].dir);
        CHECK(csv_column(path, "wob_mean_kN", wob[k], NULL, ROWS) == ROWS);
        CHECK(csv_column(path, "efficiency_gain", gain[k], NULL, ROWS) == ROWS);
        double dummy[ROWS];
        const int named = csv_column(path, "approximation", dummy, how[k], ROWS);
        snprintf(path, sizeof path, "%s/%s/speed.json", work, RUNS[k].dir);
        char *json = ds_test_slurp(path, NULL);
        CHECK(json != NULL);
        if (k == 0) {
            /* exact: no column, no note */
            CHECK(named < 0 && json && !strstr(json, "approximation"));
        } else {
            CHECK(named == ROWS && json && strstr(json, "\"approximations\": {") &&
                  strstr(json, "\"note\": \"Approximations:"));
            for (int m = 0; m < 2; m++) {
                if (!RUNS[k].names[m]) continue;
                char key[64];
                snprintf(key, sizeof key, "\"%s\": {", RUNS[k].names[m]);
                CHECK(json && strstr(json, key));
            }
            /* the cells say which runs were changed, and some were */
            int early = 0, warm = 0;
            for (int r = 0; r < ROWS; r++) {
                early += strstr(how[k][r], "early stop at") != NULL;
                warm += strstr(how[k][r], "warm start") != NULL;
            }
            CHECK((early > 0) == (strstr(RUNS[k].flags, "early") != NULL));
            CHECK((warm > 0) == (strstr(RUNS[k].flags, "warm") != NULL));
            /* within the tolerance of the exact cells */
            for (int r = 0; r < ROWS; r++) {
                CHECK(fabs(wob[k][r] / wob[0][r] - 1.0) <= 0.01);
                if (isfinite(gain[0][r])) CHECK(fabs(gain[k][r] / gain[0][r] - 1.0) <= 0.02);
            }
        }
        free(json);
    }
    /* an option's bad value is the option's error, nothing written */
    char cmd[8192], path[4096];
    snprintf(
        cmd, sizeof cmd,
        "'%s' map '%s' --map speed --early-stop-tolerance 2 -o '%s/bogus_a' --quiet 2>'%s/a.err'",
        bin, cfg, work, work);
    int rc = ds_test_run(cmd);
    CHECK(rc == 2);
    snprintf(path, sizeof path, "%s/a.err", work);
    char *err = ds_test_slurp(path, NULL);
    CHECK(err && strstr(err, "--early-stop-tolerance: early_stop_tolerance is a fraction"));
    free(err);
    /* a report's runs are independent tasks: it refuses a warm start */
    char tiny[4096], own[4096];
    snprintf(tiny, sizeof tiny, "%s", cfg);
    char *slash = strrchr(tiny, '/');
    snprintf(slash ? slash + 1 : tiny, sizeof tiny - (size_t)(slash ? slash + 1 - tiny : 0),
             "report_tiny.ini");
    char *text = ds_test_slurp(tiny, NULL);
    CHECK(text && strstr(text, "[report]\n"));
    snprintf(own, sizeof own, "%s/warm_report.ini", work);
    FILE *fp = text ? fopen(own, "w") : NULL;
    if (fp) {
        char *at = strstr(text, "[report]\n") + strlen("[report]\n");
        fprintf(fp,
                "%.*smaps = warm\n%s\n[map warm]\nscenario = ast_50\n"
                "x = drive.rotary_speed=40..60 rpm:2\ny = drive.rop=10..20 ft/hr:2\n"
                "metrics = wob_mean_kN\nwarm_start = yes\n",
                (int)(at - text), text, at);
        fclose(fp);
    }
    free(text);
    snprintf(cmd, sizeof cmd,
             "'%s' report '%s' -o '%s/bogus_w' --no-animations --quiet 2>'%s/w.err'", bin, own,
             work, work);
    rc = ds_test_run(cmd);
    CHECK(rc == 2);
    snprintf(path, sizeof path, "%s/w.err", work);
    err = ds_test_slurp(path, NULL);
    CHECK(err && strstr(err, "map warm: warm_start chains the cells' runs"));
    free(err);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: test_map DRILLSCOPE CONFIG WORKDIR\n");
        return 2;
    }
    bin = argv[1];
    cfg = argv[2];
    work = argv[3];
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    CHECK(ds_test_run(cmd) == 0);
    DS_RUN(cells_are_simulate_runs);
    DS_RUN(benchmark_shared);
    DS_RUN(failed_cells);
    DS_RUN(bad_axes);
    DS_RUN(approximations);
    return ds_test_finish();
}
