/* End to end: `drillscope report` on a reduced config writes every output,
 * each valid (PNG sizes and content, CSV and JSON syntax, HTML links), and
 * two shards run as separate processes then merged give byte-for-byte the
 * files of the single-process run (timings aside).
 *
 * usage: test_report DRILLSCOPE_BINARY CONFIG WORK_DIR */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "drillscope/ds_report.h"
#include "ds_png.h"
#include "ds_json_check.h"
#include "ds_test.h"
#include "ds_test_files.h"

/* ---- CSV: every row has the header's number of fields, numbers parse ---- */

static int csv_fields(const char *line, const char *end, int *numeric_ok) {
    int n = 1;
    int in_quotes = 0;
    const char *field = line;
    *numeric_ok = 1;
    for (const char *p = line;; p++) {
        if (p == end || (!in_quotes && *p == ',')) {
            if (field < p && *field != '"') {
                char buf[128];
                size_t k =
                    (size_t)(p - field) < sizeof buf - 1 ? (size_t)(p - field) : sizeof buf - 1;
                memcpy(buf, field, k);
                buf[k] = '\0';
                char *e;
                strtod(buf, &e);
                /* text fields (regime names) are allowed: letters only */
                if (*e && !isalpha((unsigned char)buf[0])) *numeric_ok = 0;
            }
            if (p == end) break;
            n++;
            field = p + 1;
        } else if (*p == '"') {
            in_quotes = !in_quotes;
        }
    }
    return n;
}

static int csv_valid(const char *path, int *rows_out) {
    char *text = ds_test_slurp(path, NULL);
    if (!text) return 0;
    int columns = -1, rows = 0, ok = 1;
    for (char *line = text; *line;) {
        char *nl = strchr(line, '\n');
        if (!nl) {
            ok = 0; /* every line ends with a newline */
            break;
        }
        int numeric;
        int n = csv_fields(line, nl, &numeric);
        if (columns < 0) {
            columns = n;
        } else {
            if (n != columns || !numeric) ok = 0;
            rows++;
        }
        line = nl + 1;
    }
    free(text);
    *rows_out = rows;
    return ok && columns > 1;
}

/* ---- PNG: size and content -------------------------------------------------- */

static int png_ok(const char *path, int want_w, int want_h) {
    unsigned char *rgb;
    int w, h;
    ds_error err;
    if (ds_png_read(path, &rgb, &w, &h, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 0;
    }
    size_t ink = 0, colour = 0, n = (size_t)w * (size_t)h;
    for (size_t i = 0; i < n; i++) {
        const unsigned char *p = rgb + 3 * i;
        if (p[0] < 200 || p[1] < 200 || p[2] < 200) ink++;
        if (abs(p[0] - p[1]) > 40 || abs(p[1] - p[2]) > 40) colour++;
    }
    free(rgb);
    int ok = (want_w <= 0 || w == want_w) && (want_h <= 0 || h == want_h) && ink > n / 200;
    if (!ok) fprintf(stderr, "%s: %dx%d, %zu ink pixels\n", path, w, h, ink);
    (void)colour;
    return ok;
}

/* ---- HTML: every local link exists, nothing external, scripts only inline -- */

static int html_links_ok(const char *dir) {
    char path[8192];
    snprintf(path, sizeof path, "%s/index.html", dir);
    char *html = ds_test_slurp(path, NULL);
    if (!html) return 0;
    int ok = strstr(html, "http://") == NULL && strstr(html, "https://") == NULL;
    for (const char *p = strstr(html, "<script"); p; p = strstr(p + 1, "<script"))
        if (p[strlen("<script")] != '>') {
            fprintf(stderr, "index.html: a script that is not inline: %.60s\n", p);
            ok = 0;
        }
    int links = 0;
    const char *attrs[2] = {"href=\"", "src=\""};
    for (int a = 0; a < 2; a++)
        for (const char *p = strstr(html, attrs[a]); p; p = strstr(p + 1, attrs[a])) {
            const char *v = p + strlen(attrs[a]);
            const char *q = strchr(v, '"');
            if (!q) break;
            char rel[1024];
            snprintf(rel, sizeof rel, "%.*s", (int)(q - v), v);
            snprintf(path, sizeof path, "%s/%s", dir, rel);
            struct stat st;
            /* parts/ is left out of an upload: nothing may point there */
            if (stat(path, &st) != 0 || rel[0] == '/' || strstr(rel, "..") ||
                strncmp(rel, "parts/", 6) == 0) {
                fprintf(stderr, "index.html links to missing or outside file '%s'\n", rel);
                ok = 0;
            }
            links++;
        }
    free(html);
    return ok && links >= 10;
}

/* summary.json without its measured timings (the one line that differs) */
static char *summary_without_timings(const char *dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *s = ds_test_slurp(path, NULL);
    if (!s) return NULL;
    char *t = strstr(s, ",\n  \"timings_s\"");
    if (t) {
        char *end = strchr(t + 2, '\n');
        memmove(t, end ? end : t + strlen(t), strlen(end ? end : t + strlen(t)) + 1);
    }
    return s;
}

/* One of summary.json's timings_s members, in seconds (NAN if missing). */
static double timing_of(const char *dir, const char *key) {
    char path[4096], pattern[64];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    snprintf(pattern, sizeof pattern, "\"%s\": ", key);
    char *s = ds_test_slurp(path, NULL);
    const char *t = s ? strstr(s, "\"timings_s\"") : NULL;
    const char *v = t ? strstr(t, pattern) : NULL;
    const double x = v ? strtod(v + strlen(pattern), NULL) : (double)NAN;
    free(s);
    return x;
}

/* The render stage counts the frames and the figures once each: added up
 * when they ran one after the other (`sequential`), else at least the
 * frames' time and at most the sum.  Timings have 3 decimals. */
static int render_counted_once(const char *dir, int sequential) {
    const double render = timing_of(dir, "render"), frames = timing_of(dir, "frames"),
                 figures = timing_of(dir, "figures");
    if (!(frames > 0 && figures > 0 && render > 0)) return 0;
    if (sequential) return fabs(render - (frames + figures)) <= 0.0025;
    return render >= frames - 0.0025 && render <= frames + figures + 0.0025;
}

static const struct {
    const char *stem;
    int w, h;
} FIGURES[] = {{"fig05", 1280, 960}, {"fig06", 1280, 960},  {"fig07", 1280, 600},
               {"fig08", 1280, 600}, {"fig09", 1280, 720},  {"fig10", 1280, 720},
               {"fig11", 1280, 620}, {"fig12", 1280, 1000}, {"fig13", 1280, 1000},
               {"fig14", 1280, 560}, {"table2", 1200, 430}};
enum { N_FIGURES = sizeof FIGURES / sizeof FIGURES[0] };

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: test_report DRILLSCOPE CONFIG WORKDIR\n");
        return 2;
    }
    const char *bin = argv[1], *cfg = argv[2], *work = argv[3];
    char cmd[16384], single[4096], s0[4096], s1[4096], merged[4096], path[8192];
    snprintf(single, sizeof single, "%s/single", work);
    snprintf(s0, sizeof s0, "%s/shard0", work);
    snprintf(s1, sizeof s1, "%s/shard1", work);
    snprintf(merged, sizeof merged, "%s/merged", work);
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    CHECK(ds_test_run(cmd) == 0);

    /* 1. one process */
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --quiet", bin, cfg, single);
    CHECK(ds_test_run(cmd) == 0);
    for (int i = 0; i < N_FIGURES; i++) {
        snprintf(path, sizeof path, "%s/%s.png", single, FIGURES[i].stem);
        CHECK(png_ok(path, FIGURES[i].w, FIGURES[i].h));
        snprintf(path, sizeof path, "%s/thumbs/%s.png", single, FIGURES[i].stem);
        CHECK(png_ok(path, 360, -1));
        snprintf(path, sizeof path, "%s/%s.csv", single, FIGURES[i].stem);
        int rows = 0;
        CHECK(csv_valid(path, &rows));
        CHECK(rows >= 3);
    }
    snprintf(path, sizeof path, "%s/summary.json", single);
    char *summary = ds_test_slurp(path, NULL);
    CHECK(summary && json_valid(summary));
    /* the keys the report promises */
    const char *keys[] = {
        "\"efficiency\"", "\"wob_mean_kN\"", "\"wf_mean_kN\"", "\"rop_at_75kN_ft_per_hr\"",
        "\"timings_s\"",  "\"simulate\"",    "\"sweep\"",      "\"render\"",
        "\"encode\"",     "\"total\"",       "\"comparison\"", "\"item\"",
        "\"paper\"",      "\"drillscope\"",  "\"deviation\"",  "\"bm_50\"",
        "\"ast_50\"",     "\"bm_120\"",      "\"ast_120\"",    "\"maps\"",
        "\"envelope\"",   "\"panels\"",      "\"stability\"",  "\"unstable_count\"",
        "\"findings\""};
    for (size_t k = 0; summary && k < sizeof keys / sizeof keys[0]; k++)
        CHECK(strstr(summary, keys[k]) != NULL);
    free(summary);
    CHECK(html_links_ok(single));
    /* figures drawn inside the frames' time are told from figures after them */
    const ds_report_timings after = {.render = 7.5, .frames = 7.0, .figures = 0.5},
                            beside = {.render = 7.0, .frames = 7.0, .figures = 0.5};
    CHECK(!ds_report_figures_beside_frames(&after) && ds_report_figures_beside_frames(&beside));
    /* a bad JSON text would be caught: the checker is not vacuous */
    CHECK(!json_valid("{\"a\": 1,}") && !json_valid("[1 2]") &&
          json_valid("{\"a\": [1, -2.5e3, null]}"));

    /* every number of a scenario survives the part files: the report's
     * entry equals `simulate --json` of the same scenario, line by line */
    for (int s = 0; s < 4; s++) {
        static const char *const names[4] = {"bm_50", "ast_50", "bm_120", "ast_120"};
        char sim_json[8192];
        snprintf(sim_json, sizeof sim_json, "%s/%s.json", work, names[s]);
        snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario %s --json '%s' --quiet", bin, cfg,
                 names[s], sim_json);
        CHECK(ds_test_run(cmd) == 0);
        char *direct = ds_test_slurp(sim_json, NULL);
        snprintf(path, sizeof path, "%s/summary.json", single);
        char *report = ds_test_slurp(path, NULL);
        int lines = 0, found = 0;
        for (char *line = direct ? strtok(direct, "\n") : NULL; line && report;
             line = strtok(NULL, "\n")) {
            while (*line == ' ') line++;
            if (!strchr(line, ':')) continue;
            char key[4096];
            snprintf(key, sizeof key, "%s", line);
            size_t n = strlen(key);
            if (n && key[n - 1] == ',') key[n - 1] = '\0'; /* the last member has no comma */
            lines++;
            found += strstr(report, key) != NULL;
            if (!strstr(report, key))
                fprintf(stderr, "%s: not in summary.json: %s\n", names[s], key);
        }
        CHECK(lines > 30 && found == lines);
        free(direct);
        free(report);
    }

    /* 2. two shards, separate processes, different thread counts, merged */
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --shard 0/2 --threads 1 --quiet", bin, cfg,
             s0);
    CHECK(ds_test_run(cmd) == 0);
    snprintf(cmd, sizeof cmd,
             "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 '%s' report '%s' -o '%s' --threads 2 "
             "--quiet",
             bin, cfg, s1);
    CHECK(ds_test_run(cmd) == 0);
    /* one shard alone cannot be merged: the message names what is missing */
    snprintf(cmd, sizeof cmd, "'%s' merge '%s' -o '%s/partial' --quiet 2>/dev/null", bin, s0, work);
    CHECK(ds_test_run(cmd) != 0);
    snprintf(cmd, sizeof cmd, "'%s' merge '%s' '%s' -o '%s' --quiet", bin, s0, s1, merged);
    CHECK(ds_test_run(cmd) == 0);
    char *a = summary_without_timings(single), *b = summary_without_timings(merged);
    CHECK(a && b && strcmp(a, b) == 0);
    free(a);
    free(b);
    /* the single run drew its figures while its workers rendered, the
     * merge after the shards: the same bytes */
    for (int i = 0; i < N_FIGURES; i++) {
        static const char *const kinds[2] = {"csv", "png"};
        for (int k = 0; k < 2; k++) {
            char pa[8192], pb[8192];
            snprintf(pa, sizeof pa, "%s/%s.%s", single, FIGURES[i].stem, kinds[k]);
            snprintf(pb, sizeof pb, "%s/%s.%s", merged, FIGURES[i].stem, kinds[k]);
            CHECK(ds_test_same_file(pa, pb));
        }
    }
    CHECK(render_counted_once(single, 0));
    CHECK(render_counted_once(merged, 1));

    /* the frame sequences: 6 frames per scenario in chunks of 4, so each
     * shard rendered part of every sequence; they match the single run */
    static const char *const scen[4] = {"bm_50", "ast_50", "bm_120", "ast_120"};
    for (int s = 0; s < 4; s++) {
        char pa[8192], pb[8192];
        for (int k = 1; k <= 6; k++) {
            snprintf(pa, sizeof pa, "%s/frames/%s/frame_%05d.png", single, scen[s], k);
            CHECK(png_ok(pa, 640, 360));
            snprintf(pb, sizeof pb, "%s/frames/%s/frame_%05d.png", merged, scen[s], k);
            CHECK(ds_test_same_file(pa, pb));
        }
        snprintf(pa, sizeof pa, "%s/frames/%s/frame_%05d.png", single, scen[s], 7);
        CHECK(png_ok(pa, 0, 0) == 0); /* exactly 6: no seventh frame */
        snprintf(pa, sizeof pa, "%s/frames/%s/frames.csv", single, scen[s]);
        snprintf(pb, sizeof pb, "%s/frames/%s/frames.csv", merged, scen[s]);
        int rows = 0;
        CHECK(csv_valid(pa, &rows) && rows == 6);
        CHECK(ds_test_same_file(pa, pb));
    }

    /* 3. running again reuses every finished part and gives the same files */
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --quiet", bin, cfg, single);
    CHECK(ds_test_run(cmd) == 0);
    a = summary_without_timings(single);
    b = summary_without_timings(merged);
    CHECK(a && b && strcmp(a, b) == 0);
    free(a);
    free(b);
    return ds_test_finish();
}
