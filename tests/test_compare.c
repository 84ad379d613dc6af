/* drillscope compare: the rules, the image statistics against a hand
 * computation, and the program end to end on small report-like
 * directories made here: identical -> 0; a changed pixel, a number, a CSV
 * cell, a missing or extra file, different sizes -> 1 with the right
 * numbers; tolerances and per-key rules; junit.xml well formed and counted;
 * --update then equal; hash files round trip and catch a change; bad input
 * -> 2 with nothing written.
 *
 * usage: test_compare DRILLSCOPE WORKDIR */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ds_csv.h"
#include "ds_file.h"
#include "ds_json.h"
#include "ds_png.h"
#include "ds_compare.h"
#include "ds_compare_rules.h"
#include "ds_json_parse.h"
#include "ds_test.h"

static const char *prog, *work;

/* ---- helpers ---- */

__attribute__((format(printf, 1, 2))) static void sh(const char *fmt, ...) {
    char cmd[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    if (system(cmd) != 0) fprintf(stderr, "command failed: %s\n", cmd);
}

/* Runs drillscope compare with the arguments (a shell string); output to
 * WORK/out.txt; returns the exit status. */
__attribute__((format(printf, 1, 2))) static int run(const char *fmt, ...) {
    char args[4096], cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' compare %s > out.txt 2>&1", work, prog, args);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *rel) {
    char path[1024], *text = NULL;
    snprintf(path, sizeof path, "%s/%s", work, rel);
    size_t len;
    if (ds_file_read(path, 64 << 20, &text, &len, NULL) != DS_OK) return NULL;
    return text;
}

static int output_has(const char *needle) {
    char *t = slurp("out.txt");
    int ok = t && strstr(t, needle) != NULL;
    if (!ok) fprintf(stderr, "  output lacks \"%s\":\n%s\n", needle, t ? t : "(none)");
    free(t);
    return ok;
}

static int exists(const char *rel) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, rel);
    struct stat st;
    return stat(path, &st) == 0;
}

/* A test image: a gradient with a pattern, so that every pixel differs from
 * its neighbours. */
static unsigned char *image(int w, int h) {
    unsigned char *p = malloc((size_t)w * (size_t)h * 3);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char *q = p + 3 * ((size_t)y * (size_t)w + (size_t)x);
            q[0] = (unsigned char)(x * 4);
            q[1] = (unsigned char)(y * 5);
            q[2] = (unsigned char)((x * y) & 0xFF);
        }
    return p;
}

static void write_png(const char *rel, const unsigned char *rgb, int w, int h) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, rel);
    ds_error err;
    if (ds_png_write_rgb(path, rgb, w, h, 0, NULL, &err) != DS_OK)
        fprintf(stderr, "%s\n", err.message);
}

static void write_summary(const char *dir, double efficiency, double timing) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/summary.json", work, dir);
    FILE *fp = fopen(path, "w");
    ds_json j;
    ds_json_init(&j, fp);
    ds_json_begin_object(&j, NULL);
    ds_json_string(&j, "software", timing > 1 ? "drillscope 9.9" : "drillscope 0.1.0");
    ds_json_begin_object(&j, "efficiency");
    ds_json_number(&j, "bm_50", 0.32018609047301055);
    ds_json_number(&j, "ast_50", efficiency);
    ds_json_end_object(&j);
    ds_json_begin_object(&j, "status");
    ds_json_string(&j, "bm_50", "ok");
    ds_json_end_object(&j);
    ds_json_begin_array(&j, "sweep");
    for (int i = 0; i < 3; i++) ds_json_number(&j, NULL, i * 1.5);
    ds_json_end_array(&j);
    ds_json_begin_object(&j, "timings_s");
    ds_json_number(&j, "total", timing);
    ds_json_end_object(&j);
    ds_json_end_object(&j);
    fclose(fp);
}

static void write_csv(const char *dir, double cell) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/fig01.csv", work, dir);
    static const char *const header[] = {"t [s]", "W [kN]", "regime"};
    ds_csv csv;
    ds_error err;
    ds_csv_open(&csv, path, header, 3, &err);
    for (int i = 0; i < 5; i++) {
        double row[2] = {i * 0.01, i == 3 ? cell : 80.0 + i};
        ds_csv_row(&csv, row, i == 2 ? "axial stick" : "drilling");
    }
    ds_csv_close(&csv, &err);
}

/* A small report directory: two figures with CSVs, a summary, a frame and
 * the parts/ and thumbs/ compare must not read. */
static void make_report(const char *dir) {
    sh("rm -rf '%s/%s' && mkdir -p '%s/%s/frames/x' '%s/%s/parts' '%s/%s/thumbs'", work, dir, work,
       dir, work, dir, work, dir);
    char rel[256];
    unsigned char *a = image(64, 48);
    snprintf(rel, sizeof rel, "%s/fig01.png", dir);
    write_png(rel, a, 64, 48);
    snprintf(rel, sizeof rel, "%s/fig02.png", dir);
    write_png(rel, a, 32, 24);
    snprintf(rel, sizeof rel, "%s/frames/x/frame_00001.png", dir);
    write_png(rel, a, 16, 16);
    free(a);
    write_summary(dir, 0.34084761403026081, 0.5);
    write_csv(dir, 83.0);
    sh("echo junk > '%s/%s/parts/run.part' && echo '{bad' > '%s/%s/parts/x.json' && "
       "echo '<p>' > '%s/%s/index.html' && cp '%s/%s/fig01.png' '%s/%s/thumbs/'",
       work, dir, work, dir, work, dir, work, dir, work, dir);
}

/* The item of DIFF/summary.json's "checks" whose path is path. */
static const ds_jdoc_value *check_of(const ds_jdoc *doc, const char *path) {
    const ds_jdoc_value *checks = ds_jdoc_member(doc->root, "checks");
    for (size_t i = 0; checks && i < checks->length; i++) {
        const ds_jdoc_value *p = ds_jdoc_member(&checks->items[i], "path");
        if (p && strcmp(p->string, path) == 0) return &checks->items[i];
    }
    fprintf(stderr, "  no check %s in the summary\n", path);
    return NULL;
}

static ds_jdoc *diff_summary(const char *diff) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/summary.json", work, diff);
    ds_jdoc *doc = NULL;
    ds_error err;
    if (ds_jdoc_load(path, 64 << 20, 0, &doc, &err) != DS_OK) fprintf(stderr, "%s\n", err.message);
    return doc;
}

static double num(const ds_jdoc_value *v, const char *key) {
    const ds_jdoc_value *m = v ? ds_jdoc_member(v, key) : NULL;
    return m && m->type == DS_JDOC_NUMBER ? m->number : -1e300;
}

static const char *str(const ds_jdoc_value *v, const char *key) {
    const ds_jdoc_value *m = v ? ds_jdoc_member(v, key) : NULL;
    return m && m->type == DS_JDOC_STRING ? m->string : "";
}

/* junit.xml: tags balance, attribute values are quoted, and the counts in
 * <testsuites> and <testsuite> match the testcases and failures inside. */
static int junit_well_formed(const char *diff, int *tests_out, int *failures_out) {
    char rel[256];
    snprintf(rel, sizeof rel, "%s/junit.xml", diff);
    char *x = slurp(rel);
    if (!x) return 0;
    int ok = strncmp(x, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 39) == 0;
    const char *stack[8];
    int depth = 0, cases = 0, failures = 0, declared_tests = -1, declared_failures = -1;
    int suite_cases = 0, suite_failures = 0, suite_tests = -1, suite_fail_decl = -1;
    for (char *p = strchr(x + 39, '<'); ok && p; p = strchr(p + 1, '<')) {
        char *end = strchr(p, '>');
        if (!end) {
            ok = 0;
            break;
        }
        int closing = p[1] == '/', self = end[-1] == '/';
        char name[32] = "";
        sscanf(p + 1 + closing, "%31[a-z]", name);
        /* text between tags must not hold a raw '<' or '&' that is not an entity */
        for (char *q = end + 1; *q && *q != '<'; q++)
            if (*q == '&' && !(strncmp(q, "&lt;", 4) == 0 || strncmp(q, "&gt;", 4) == 0 ||
                               strncmp(q, "&amp;", 5) == 0 || strncmp(q, "&quot;", 6) == 0 ||
                               strncmp(q, "&#39;", 5) == 0))
                ok = 0;
        if (!closing) {
            int quotes = 0;
            for (char *q = p; q < end; q++) quotes += *q == '"';
            if (quotes % 2) ok = 0;
            if (strcmp(name, "testsuites") == 0) {
                char *t = strstr(p, "tests=\""), *f = strstr(p, "failures=\"");
                if (t && t < end) declared_tests = atoi(t + 7);
                if (f && f < end) declared_failures = atoi(f + 10);
            } else if (strcmp(name, "testsuite") == 0) {
                char *t = strstr(p, "tests=\""), *f = strstr(p, "failures=\"");
                suite_tests = t && t < end ? atoi(t + 7) : -1;
                suite_fail_decl = f && f < end ? atoi(f + 10) : -1;
                suite_cases = suite_failures = 0;
            } else if (strcmp(name, "testcase") == 0) {
                cases++;
                suite_cases++;
            } else if (strcmp(name, "failure") == 0) {
                failures++;
                suite_failures++;
            }
            if (!self) {
                if (depth == 8)
                    ok = 0;
                else
                    stack[depth++] = p + 1;
            }
        } else {
            if (depth == 0 || strncmp(stack[depth - 1], name, strlen(name)) != 0)
                ok = 0;
            else
                depth--;
            if (strcmp(name, "testsuite") == 0 &&
                (suite_cases != suite_tests || suite_failures != suite_fail_decl))
                ok = 0;
        }
    }
    ok = ok && depth == 0 && cases == declared_tests && failures == declared_failures;
    if (!ok) fprintf(stderr, "  junit.xml is not well formed:\n%.2000s\n", x);
    *tests_out = cases;
    *failures_out = failures;
    free(x);
    return ok;
}

/* ---- unit tests ---- */

static void rules(void) {
    CHECK(ds_compare_rules_glob("summary.json:efficiency.*", "summary.json:efficiency.ast_50"));
    CHECK(!ds_compare_rules_glob("summary.json:efficiency.*", "summary.json:efficiency"));
    CHECK(ds_compare_rules_glob("*.png", "frames/ast_50/frame_00001.png"));
    CHECK(ds_compare_rules_glob("frame_0000?.png", "frame_00001.png"));
    CHECK(!ds_compare_rules_glob("frame_0000?.png", "frame_00011.png"));
    CHECK(ds_compare_rules_glob("a*b*c", "aXXbYYbc") && !ds_compare_rules_glob("a*b*c", "aXXbYYb"));
    CHECK(ds_compare_rules_glob("*", "") && ds_compare_rules_glob("x[3]", "x[3]"));

    const char *text = "[compare]\n"
                       "rtol = 1e-6\n"
                       "eff   = summary.json:efficiency.* rtol 1e-3\n"
                       "times = summary.json:elapsed  ignore\n"
                       "figs  = fig*.png rms 2.5 atol 0.5\n"
                       "whole = other.json exact\n";
    ds_compare_rules *r;
    ds_error err;
    CHECK(ds_compare_rules_parse(text, strlen(text), "c.ini", &r, &err) == DS_OK);
    if (r) {
        ds_compare_tol t =
            ds_compare_rules_lookup(r, "summary.json:efficiency.ast_50", "summary.json");
        CHECK(t.rtol == 1e-3 && t.atol == DS_COMPARE_DEFAULT_ATOL && !t.ignore);
        CHECK(strcmp(t.rule, "eff") == 0 && t.line == 3);
        t = ds_compare_rules_lookup(r, "summary.json:x", "summary.json");
        CHECK(t.rtol == 1e-6 && strcmp(t.rule, "defaults") == 0);
        CHECK(ds_compare_rules_lookup(r, "summary.json:elapsed", NULL).ignore);
        t = ds_compare_rules_lookup(r, "fig05.png", NULL);
        CHECK(t.image_rms == 2.5 && t.atol == 0.5 && t.rtol == 1e-6);
        /* a value takes its file's rule; built-in rules ignore software and timings */
        t = ds_compare_rules_lookup(r, "other.json:a.b", "other.json");
        CHECK(t.rtol == 0 && t.atol == 0 && t.image_rms == 0 && strcmp(t.rule, "whole") == 0);
        CHECK(ds_compare_rules_lookup(r, "summary.json:software", "summary.json").ignore);
        CHECK(ds_compare_rules_lookup(r, "map.json:meta.software", "map.json").ignore);
        CHECK(ds_compare_rules_lookup(r, "summary.json:timings_s.total", "summary.json").ignore);
        CHECK(!ds_compare_rules_lookup(r, "summary.json:software_x", "summary.json").ignore);
        ds_compare_rules_set_defaults(r, 0.5, -1, -1);
        CHECK(ds_compare_rules_lookup(r, "summary.json:x", NULL).rtol == 0.5);
        CHECK(ds_compare_rules_count(r) == 4);
        ds_compare_rules_free(r);
    }
    /* file:line errors */
    struct {
        const char *text, *message;
    } bad[] = {
        {"[compare]\nx = a.json:b\n", "c.ini:2: rule 'x' has no tolerance: end it with ignore, "
                                      "exact, or rtol X, atol X, rms X"},
        {"[compare]\nx = rtol 1\n", "c.ini:2: rule 'x' names nothing: write NAME = GLOB... "
                                    "TOLERANCE, e.g. 'summary.json:efficiency.* rtol 1e-3'"},
        {"[compare]\n\nx = a rtol -1\n", "c.ini:3: rule 'x': 'rtol' needs a number >= 0, found "
                                         "'-1'"},
        {"[compare]\nx = a rtol\n", "c.ini:2: rule 'x': 'rtol' needs a number >= 0, found "
                                    "'nothing'"},
        {"[compare]\nx = a rtol 1 rtol 2\n", "c.ini:2: rule 'x': 'rtol' given twice"},
        {"[compare]\nx = a ignore rtol 1\n", "c.ini:2: rule 'x': 'ignore' stands alone after the "
                                             "globs"},
        {"[compare]\nx = a rtol 1 b\n", "c.ini:2: rule 'x': 'b' after the tolerance: globs come "
                                        "first, then ignore, exact, or rtol X, atol X, rms X"},
        {"[compare]\natol = lots\n", "c.ini:2: atol needs a number >= 0, found 'lots'"},
        {"[other]\nx = 1\n", "c.ini: no [compare] section"},
        {"[compare]\nx = a ignore\nx = b ignore\n", "c.ini:3: duplicate key 'x' in [compare] "
                                                    "(first set at line 2)"},
        {"[compare]\nsummary.json:x = ignore\n", "c.ini:2: invalid character ':' in key "
                                                 "'summary.json:x': use letters, digits, '_', '-' "
                                                 "and '.'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        r = (ds_compare_rules *)1;
        int rc = ds_compare_rules_parse(bad[i].text, strlen(bad[i].text), "c.ini", &r, &err);
        CHECK(rc == DS_ERR_CONFIG && r == NULL);
        if (rc != DS_ERR_CONFIG || strcmp(err.message, bad[i].message) != 0) {
            ds_test_failed++;
            fprintf(stderr, "  rules: got '%s'\n        expected '%s'\n", rc ? err.message : "OK",
                    bad[i].message);
        }
    }
    ds_compare_tol tol = {.rtol = 1e-3, .atol = 1e-6};
    CHECK(ds_compare_rules_numbers_agree(100, 100.1, &tol));
    CHECK(!ds_compare_rules_numbers_agree(100, 100.2, &tol));
    CHECK(ds_compare_rules_numbers_agree(0, 1e-6, &tol) &&
          !ds_compare_rules_numbers_agree(0, 2e-6, &tol));
}

static void image_stats(void) {
    /* 4x2 pixels; pixel (2,1) changes by (+10, 0, -3) and pixel (0,0) by (0, 1, 0):
     * RMS = sqrt((100 + 9 + 1) / 24), largest 10, 2 pixels, box x 0-2, y 0-1 */
    unsigned char a[24], b[24];
    for (int i = 0; i < 24; i++) a[i] = b[i] = (unsigned char)(i * 9);
    b[3 * (1 * 4 + 2) + 0] += 10;
    b[3 * (1 * 4 + 2) + 2] -= 3;
    b[1] += 1;
    ds_compare_image_stats s;
    ds_compare_image_stats_of(a, b, 4, 2, &s);
    CHECK_NEAR(s.rms, sqrt(110.0 / 24.0), 1e-12);
    CHECK(s.max_diff == 10 && s.changed == 2);
    CHECK(s.x0 == 0 && s.x1 == 2 && s.y0 == 0 && s.y1 == 1);
    ds_compare_image_stats_of(a, a, 4, 2, &s);
    CHECK(s.rms == 0 && s.changed == 0 && s.max_diff == 0 && s.x1 < s.x0);
    /* the difference image: unchanged pixels are a faded grey, changed ones red */
    int w = 40, h = 30;
    unsigned char *p = image(w, h), *q = image(w, h), *d = malloc((size_t)w * (size_t)h * 3);
    q[3 * (15 * w + 20)] ^= 1; /* one level in one channel of one pixel */
    ds_compare_diff_image(p, q, w, h, d);
    const unsigned char *c = d + 3 * (15 * w + 20), *u = d + 3 * (2 * w + 2);
    CHECK(c[0] > c[1] + 40 && c[0] > c[2]);             /* red enough to see */
    CHECK(u[0] == u[1] && u[1] == u[2] && u[0] >= 191); /* light grey */
    const unsigned char *f = d + 3 * (15 * w + 14);     /* the frame, 6 px to the left */
    CHECK(f[2] > 200 && f[0] < 60);
    free(p);
    free(q);
    free(d);
}

/* ---- the program ---- */

static void identical_and_ignored(void) {
    make_report("a");
    make_report("b");
    write_summary("b", 0.34084761403026081, 99.0); /* other timings and version: ignored */
    CHECK(run("a b -o d1") == 0);
    CHECK(output_has("compare: passed: 0 of "));
    ds_jdoc *doc = diff_summary("d1");
    if (doc) {
        CHECK(ds_jdoc_member(doc->root, "passed")->boolean == 1);
        CHECK(strcmp(str(check_of(doc, "summary.json:timings_s"), "status"), "skip") == 0);
        CHECK(strcmp(str(check_of(doc, "summary.json:software"), "status"), "skip") == 0);
        CHECK(strcmp(str(check_of(doc, "fig01.png"), "status"), "pass") == 0);
        /* parts/, thumbs/ and frames/ are not read; index.html is not compared */
        const ds_jdoc_value *checks = ds_jdoc_member(doc->root, "checks");
        int stray = 0;
        for (size_t i = 0; checks && i < checks->length; i++) {
            const char *p = str(&checks->items[i], "path");
            stray += strncmp(p, "parts", 5) == 0 || strncmp(p, "thumbs", 6) == 0 ||
                     strncmp(p, "frames", 6) == 0 || strstr(p, "index.html") != NULL;
        }
        CHECK(stray == 0);
        ds_jdoc_free(doc);
    }
    CHECK(exists("d1/index.html") && exists("d1/junit.xml") && !exists("d1/diff"));
    int tests, failures;
    CHECK(junit_well_formed("d1", &tests, &failures) && failures == 0 && tests > 10);
    /* with --frames the frame is compared too */
    CHECK(run("a b -o d1 --frames") == 0);
    doc = diff_summary("d1");
    if (doc) {
        CHECK(strcmp(str(check_of(doc, "frames/x/frame_00001.png"), "status"), "pass") == 0);
        ds_jdoc_free(doc);
    }
}

static void changed_pixel(void) {
    make_report("a");
    make_report("b");
    /* two pixels of fig01.png: (5,7) red 20 -> 60, (60,40) blue 96 -> 255 */
    unsigned char *p = image(64, 48);
    p[3 * (7 * 64 + 5)] += 40;
    p[3 * (40 * 64 + 60) + 2] = 255;
    write_png("b/fig01.png", p, 64, 48);
    free(p);
    CHECK(run("a b -o d2") == 1);
    CHECK(output_has("FAIL fig01.png: RMS "));
    ds_jdoc *doc = diff_summary("d2");
    if (doc) {
        const ds_jdoc_value *c = check_of(doc, "fig01.png");
        double rms = sqrt((40.0 * 40 + 159.0 * 159) / (64.0 * 48 * 3)); /* 1.7081 */
        CHECK_NEAR(num(c, "rms"), rms, 1e-12);
        CHECK(num(c, "max_difference") == 159 && num(c, "changed_pixels") == 2);
        CHECK(strcmp(str(c, "status"), "fail") == 0);
        CHECK(strcmp(str(c, "difference_image"), "diff/fig01.png") == 0);
        CHECK(ds_jdoc_member(doc->root, "passed")->boolean == 0);
        ds_jdoc_free(doc);
    }
    CHECK(exists("d2/diff/fig01.png") && exists("d2/baseline/fig01.png") &&
          exists("d2/new/fig01.png"));
    CHECK(!exists("d2/diff/fig02.png")); /* identical images are not copied */
    char *html = slurp("d2/index.html");
    CHECK(html && strstr(html, "<img src=\"diff/fig01.png\"") && strstr(html, "Failures (1)"));
    /* failures come first: the failure section stands before the passed one */
    CHECK(html && strstr(html, "id=\"failures\"") < strstr(html, "id=\"passed\""));
    CHECK(html && !strstr(html, "http://") && !strstr(html, "https://"));
    free(html);
    int tests, failures;
    CHECK(junit_well_formed("d2", &tests, &failures) && failures == 1);
    /* within a tolerance that allows that RMS it passes, and says it differs */
    CHECK(run("a b -o d2 --image-rms 3") == 0);
    CHECK(exists("d2/diff/fig01.png"));
    html = slurp("d2/index.html");
    CHECK(html && strstr(html, "Within tolerance, not identical (1)"));
    free(html);
    /* a size change fails whatever the tolerance */
    unsigned char *q = image(64, 48);
    write_png("b/fig02.png", q, 33, 24);
    free(q);
    CHECK(run("a b -o d2 --image-rms 100") == 1);
    CHECK(output_has("FAIL fig02.png: sizes differ: baseline 32x24, new 33x24"));
}

static void numbers_tables_files(void) {
    make_report("a");
    make_report("b");
    write_summary("b", 0.3418, 0.5); /* +0.28 % */
    CHECK(run("a b -o d3") == 1);
    CHECK(output_has("FAIL summary.json:efficiency.ast_50: 0.340847614 -> 0.3418"));
    CHECK(run("a b -o d3 --rtol 1e-2") == 0);
    CHECK(run("a b -o d3 --rtol 1e-3") == 1);
    /* a rule for that key only */
    sh("printf '[compare]\\neff = summary.json:efficiency.* rtol 0.01\\n' > '%s/c.ini'", work);
    CHECK(run("a b -o d3 --config c.ini") == 0);
    sh("printf '[compare]\\neff = summary.json:efficiency.bm_50 rtol 0.01\\n' > '%s/c.ini'", work);
    CHECK(run("a b -o d3 --config c.ini") == 1);
    sh("printf '[compare]\\neff = summary.json:efficiency.ast_?0 ignore\\n' > '%s/c.ini'", work);
    CHECK(run("a b -o d3 --config c.ini") == 0);
    ds_jdoc *doc = diff_summary("d3");
    if (doc) {
        const ds_jdoc_value *c = check_of(doc, "summary.json:efficiency.ast_50");
        CHECK(strcmp(str(c, "status"), "skip") == 0 && strcmp(str(c, "rule"), "eff") == 0);
        ds_jdoc_free(doc);
    }
    /* a CSV cell, with a column rule */
    make_report("b");
    write_csv("b", 83.5);
    CHECK(run("a b -o d3") == 1);
    CHECK(output_has("FAIL fig01.csv: 1 of 15 cells differ, the first at line 5, column 'W [kN]' "
                     "(83 -> 83.5)"));
    sh("printf '[compare]\\nw = fig01.csv:W* atol 0.6\\n' > '%s/c.ini'", work);
    CHECK(run("a b -o d3 --config c.ini") == 0);
    ds_jdoc *d = diff_summary("d3");
    if (d) {
        const ds_jdoc_value *c = check_of(d, "fig01.csv");
        CHECK(num(c, "cells") == 15 && num(c, "cells_differ") == 0 && num(c, "max_delta") == 0.5);
        ds_jdoc_free(d);
    }
    /* a text cell and the shape */
    sh("cd '%s' && sed -i 's/axial stick/torsional stick/' b/fig01.csv", work);
    CHECK(run("a b -o d3 --config c.ini") == 1);
    CHECK(output_has("column 'regime' (axial stick -> torsional stick)"));
    sh("cd '%s' && echo '0.05,1,x' >> b/fig01.csv", work);
    CHECK(run("a b -o d3 --config c.ini") == 1);
    CHECK(output_has("FAIL fig01.csv: rows: baseline 5, new 6; "));
    /* files on one side only, and a JSON key on one side only */
    make_report("b");
    sh("cd '%s' && rm b/fig02.png && echo '{\"x\": 1}' > b/extra.json && "
       "sed -i 's/\"sweep\"/\"sweeps\"/' b/summary.json",
       work);
    CHECK(run("a b -o d3") == 1);
    CHECK(output_has("FAIL extra.json: not in the baseline"));
    CHECK(output_has("FAIL fig02.png: missing in new"));
    CHECK(output_has("FAIL summary.json:sweep: missing in new"));
    CHECK(output_has("FAIL summary.json:sweeps: not in the baseline"));
    char *html = slurp("d3/index.html");
    CHECK(html && strstr(html, "<img src=\"baseline/fig02.png\"") &&
          strstr(html, "missing in new"));
    free(html);
    CHECK(exists("d3/baseline/fig02.png") && !exists("d3/new/fig02.png"));
    int tests, failures;
    CHECK(junit_well_formed("d3", &tests, &failures) && failures == 4);
}

static void update_and_hashes(void) {
    make_report("a");
    make_report("b");
    write_summary("b", 0.3418, 0.5);
    sh("cd '%s' && rm b/fig02.png && rm -rf base && mkdir base && echo x > base/keep.txt", work);
    /* base starts as a (with frames), then is updated from b */
    CHECK(run("base a --update --frames") == 0);
    CHECK(exists("base/frames/x/frame_00001.png") && !exists("base/parts") &&
          !exists("base/thumbs"));
    CHECK(run("base b --update") == 0);
    /* summary.json copied; fig01.png, fig01.csv unchanged; fig02.png removed; frames kept */
    CHECK(output_has("1 copied, 2 unchanged, 1 removed"));
    CHECK(exists("base/keep.txt") && exists("base/frames/x/frame_00001.png") &&
          !exists("base/fig02.png"));
    CHECK(run("base b -o d4") == 0);
    /* a NEW with a malformed file is refused before anything is copied */
    sh("cd '%s' && cp -r b bad && echo '{\"a\": }' > bad/summary.json", work);
    CHECK(run("base bad --update") == 2);
    CHECK(output_has("bad/summary.json:1:7: expected a value, found '}'"));
    CHECK(run("base b -o d4") == 0);

    /* hash files */
    CHECK(run("b --hashes h.json --write-hashes") == 0);
    CHECK(output_has("wrote 3 digests of b to h.json"));
    CHECK(run("b --hashes h.json -o d5") == 0);
    /* timings and the version do not enter the digests; the PNG's metadata neither */
    write_summary("b", 0.3418, 77.0);
    CHECK(run("b --hashes h.json -o d5") == 0);
    char *hashes = slurp("h.json");
    CHECK(hashes && strstr(hashes, "\"fig01.png\": \"") && strlen(hashes) < 400);
    free(hashes);
    /* a changed number: the digest tells, without and with a baseline */
    write_summary("b", 0.3419, 0.5);
    CHECK(run("b --hashes h.json -o d5") == 1);
    CHECK(output_has("FAIL summary.json: digest "));
    CHECK(run("base b --hashes h.json -o d5") == 1);
    CHECK(output_has("against the baseline: 1 value differs"));
    CHECK(output_has("FAIL summary.json:efficiency.ast_50: 0.3418 -> 0.3419"));
    /* a changed image: drawn when a baseline is given */
    unsigned char *p = image(64, 48);
    p[0] ^= 0x80;
    write_png("b/fig01.png", p, 64, 48);
    free(p);
    CHECK(run("base b --hashes h.json -o d5") == 1);
    CHECK(output_has("FAIL fig01.png: digest "));
    CHECK(exists("d5/diff/fig01.png") && exists("d5/baseline/fig01.png"));
    CHECK(run("b --hashes h.json -o d5") == 1);
    CHECK(exists("d5/new/fig01.png") && !exists("d5/diff/fig01.png")); /* old copies removed */
    /* a file missing, a file extra */
    sh("cd '%s' && rm b/fig01.csv && cp b/fig01.png b/fig03.png", work);
    CHECK(run("b --hashes h.json -o d5") == 1);
    CHECK(output_has("FAIL fig01.csv: listed in the hash file, missing in new"));
    CHECK(output_has("FAIL fig03.png: not in the hash file"));
    int tests, failures;
    CHECK(junit_well_formed("d5", &tests, &failures) && failures == 4);
}

static void bad_input(void) {
    make_report("a");
    make_report("b");
    sh("cd '%s' && rm -rf nd", work);
    struct {
        const char *args, *message;
    } cases[] = {
        {"a missing -o nd", "missing: no such directory"},
        {"a b", "needs -o DIFF"},
        {"a -o nd", "needs BASELINE and NEW"},
        {"a b c -o nd", "unexpected argument 'c'"},
        {"a b -o nd --rtol x", "--rtol needs a number >= 0, found 'x'"},
        {"a b -o nd --bogus", "unknown option '--bogus'"},
        {"a b -o nd --config nothere.ini", "nothere.ini: cannot read"},
        {"a b -o b/diff", "-o b/diff is inside b"},
        {"a b -o .", "-o . contains a"},
        {"a b -o a", "is the directory a itself"},
        {"a b -o a/../b/x", "is inside b"},
        {"a b --write-hashes -o nd", "--write-hashes takes NEW and --hashes FILE only"},
        {"b --hashes nothere.json -o nd", "nothere.json: cannot read"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run("%s", cases[i].args);
        CHECK(rc == 2);
        if (rc != 2) fprintf(stderr, "  for: %s\n", cases[i].args);
        CHECK(output_has(cases[i].message));
        CHECK(!exists("nd") && !exists("b/diff") && !exists("a/index.html.tmp"));
    }
    /* malformed inputs: file:line messages, nothing written */
    sh("printf '[compare]\\nx = a rtol\\n' > '%s/c.ini'", work);
    CHECK(run("a b -o nd --config c.ini") == 2 && output_has("c.ini:2: rule 'x': 'rtol' needs"));
    sh("cd '%s' && printf '{\\n  \"a\": 1,\\n}' > b/summary.json", work);
    CHECK(run("a b -o nd") == 2);
    CHECK(output_has("b/summary.json:3:1: expected a member name in double quotes, found '}'"));
    make_report("b");
    sh("cd '%s' && printf 'a,b\\n1,2,3\\n' > b/fig01.csv", work);
    CHECK(run("a b -o nd") == 2 && output_has("b/fig01.csv:2: 3 fields, but the header"));
    make_report("b");
    sh("cd '%s' && echo 'not a png' > b/fig01.png", work);
    CHECK(run("a b -o nd") == 2 && output_has("b/fig01.png"));
    CHECK(!exists("nd"));
    sh("cd '%s' && echo '{\"fig01.png\": \"abc\"}' > bad_h.json", work);
    make_report("b");
    CHECK(run("b --hashes bad_h.json -o nd") == 2);
    CHECK(output_has("bad_h.json:1:15: the digest of \"fig01.png\" must be 64 lower-case"));
    CHECK(!exists("nd"));
    /* a directory compare did not write is not overwritten */
    sh("cd '%s' && rm -rf other && mkdir other && echo mine > other/notes.txt", work);
    CHECK(run("a b -o other") == 2 && output_has("exists and is not the output of an earlier "
                                                 "compare"));
    CHECK(!exists("other/index.html"));
    /* an output that cannot be written: 3 */
    sh("cd '%s' && rm -rf ro && mkdir ro && chmod 500 ro", work);
    if (geteuid() != 0) { /* root writes anyway */
        CHECK(run("a b -o ro/d") == 3);
    }
    sh("chmod 700 '%s/ro'", work);
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: test_compare DRILLSCOPE WORKDIR\n");
        return 2;
    }
    prog = argv[1];
    work = argv[2];
    sh("rm -rf '%s' && mkdir -p '%s'", work, work);
    rules();
    image_stats();
    identical_and_ignored();
    changed_pixel();
    numbers_tables_files();
    update_and_hashes();
    bad_input();
    return ds_test_finish();
}
