/* A sweep with failed points is never hidden, and --strict makes CI fail on
 * it: the warnings on the console, the figure's CSV, summary.json and the
 * exit codes with and without --strict, and report.expected_deviations in
 * both directions (a listed deviation passes, a listed comparison that
 * agrees fails). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "ds_test.h"
#include "ds_test_files.h"

/* Exit status of a shell command (-1 if it did not exit normally). */
static int count(const char *text, const char *what) {
    int n = 0;
    for (const char *p = text; p && (p = strstr(p, what)) != NULL; p += strlen(what)) n++;
    return n;
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: test_strict DRILLSCOPE SOURCE_DIR WORKDIR\n");
        return 2;
    }
    const char *bin = argv[1], *src = argv[2], *work = argv[3];
    char cmd[16384], dir[4096], path[8192], log[4096];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    CHECK(ds_test_run(cmd) == 0);
    snprintf(log, sizeof log, "%s/stderr.txt", work);

    DS_CASE("a sweep with bounced points: shown everywhere, exit 0 without --strict");
    snprintf(dir, sizeof dir, "%s/bounce", work);
    snprintf(cmd, sizeof cmd,
             "'%s' report '%s/tests/configs/report_bounce.ini' -o '%s' --no-animations --quiet "
             "2> '%s'",
             bin, src, dir, log);
    CHECK(ds_test_run(cmd) == 0);
    char *err = ds_test_slurp(log, NULL);
    CHECK(err && count(err, "drillscope: warning: sweep bm_50, V_0 = ") == 2);
    CHECK(err && count(err, "failed: bit bounce") == 2);
    free(err);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *summary = ds_test_slurp(path, NULL);
    CHECK(summary != NULL);
    const char *failed = summary ? strstr(summary, "\"failed_points\": [") : NULL;
    CHECK(failed != NULL);
    if (failed) {
        /* two entries, each with the point's scenario, key, value, reason and time */
        const char *end = strstr(failed, "]");
        const char *second = strstr(failed + 1, "\"scenario\": \"bm_50\"");
        CHECK(second && second < end);
        CHECK(second && strstr(second + 1, "\"scenario\": \"bm_50\"") < end);
        CHECK(strstr(failed, "\"key\": \"drive.rop\"") && strstr(failed, "\"value\": 10,"));
        CHECK(strstr(failed, "\"reason\": \"bit_bounce\"") != NULL);
        CHECK(strstr(failed, "\"t_s\": ") != NULL);
    }
    free(summary);
    snprintf(path, sizeof path, "%s/fig07.csv", dir);
    char *csv = ds_test_slurp(path, NULL);
    CHECK(csv && count(csv, "bm_50: bit bounce at t = ") == 2);
    /* the failed points carry no averages: empty cells, not numbers */
    CHECK(csv && strstr(csv, "\n10,,,") != NULL && strstr(csv, "\n20,,,") != NULL);
    free(csv);
    snprintf(path, sizeof path, "%s/index.html", dir);
    char *html = ds_test_slurp(path, NULL);
    CHECK(html && strstr(html, "<h2>Failed runs</h2>") != NULL);
    CHECK(html && strstr(html, "bm_50: 1 of 3 ran (bit bounce at V_0 = 10 ft/hr, bit bounce "
                               "at V_0 = 20 ft/hr)") != NULL);
    free(html);

    DS_CASE("--strict fails on failed sweep points, whatever deviations are expected");
    snprintf(cmd, sizeof cmd, "'%s' merge '%s' -o '%s' --strict --quiet 2> '%s'", bin, dir, dir,
             log);
    CHECK(ds_test_run(cmd) == 1);
    err = ds_test_slurp(log, NULL);
    CHECK(err && strstr(err, "--strict: 2 sweep point(s) failed") != NULL);
    free(err);

    DS_CASE("--strict with every deviation expected: exit 0");
    snprintf(dir, sizeof dir, "%s/clean", work);
    snprintf(cmd, sizeof cmd,
             "'%s' report '%s/tests/configs/report_small.ini' -o '%s' --no-animations --quiet", bin,
             src, dir);
    CHECK(ds_test_run(cmd) == 0);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    summary = ds_test_slurp(path, NULL);
    /* the ids of the comparisons that disagree, from summary.json */
    char expected[2048] = "";
    size_t at = 0;
    int disagree = 0;
    for (const char *p = summary; p && (p = strstr(p, "\"id\": \"")) != NULL;) {
        p += 7;
        const char *q = strchr(p, '"');
        const char *agrees = q ? strstr(q, "\"agrees\": ") : NULL;
        if (!q || !agrees) break;
        if (strncmp(agrees + 10, "false", 5) == 0 && at + (size_t)(q - p) + 2 < sizeof expected) {
            at += (size_t)snprintf(expected + at, sizeof expected - at, "%s%.*s", at ? "," : "",
                                   (int)(q - p), p);
            disagree++;
        }
        p = q;
    }
    free(summary);
    CHECK(disagree > 0); /* the short runs of the small report deviate */
    snprintf(cmd, sizeof cmd,
             "'%s' report '%s/tests/configs/report_small.ini' -o '%s/strict' --no-animations "
             "--quiet --strict 2>/dev/null",
             bin, src, work);
    CHECK(ds_test_run(cmd) == 1); /* unexpected deviations */
    snprintf(cmd, sizeof cmd,
             "'%s' report '%s/tests/configs/report_small.ini' -o '%s/expected' --no-animations "
             "--quiet --strict --set 'report.expected_deviations=\"%s\"'",
             bin, src, work, expected);
    CHECK(ds_test_run(cmd) == 0);

    DS_CASE("--strict fails on an expected deviation that agrees");
    snprintf(cmd, sizeof cmd,
             "'%s' report '%s/tests/configs/report_small.ini' -o '%s/xpass' --no-animations "
             "--quiet --strict --set 'report.expected_deviations=\"%s,wf_max\"' 2> '%s'",
             bin, src, work, expected, log);
    CHECK(ds_test_run(cmd) == 1);
    err = ds_test_slurp(log, NULL);
    CHECK(err && strstr(err, "1 of 15 comparisons with the paper deviate unexpectedly") != NULL);
    free(err);
    return ds_test_finish();
}
