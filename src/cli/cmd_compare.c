/* drillscope compare: a report (or map) directory against a baseline
 * directory or a hash file; the baseline and hash file refreshed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "ds_compare.h"
#include "ds_compare_report.h"

static void help(void) {
    printf(
        "usage: drillscope compare BASELINE NEW -o DIFF [--rtol X] [--atol X] [--image-rms X]\n"
        "                          [--config FILE] [--frames] [--quiet]\n"
        "       drillscope compare BASELINE NEW --update [--frames] [--config FILE]\n"
        "       drillscope compare [BASELINE] NEW --hashes FILE -o DIFF [options above]\n"
        "       drillscope compare NEW --hashes FILE --write-hashes [--frames] [--config FILE]\n"
        "\n"
        "Compares two report (or map) directories: every PNG pixel by pixel, every CSV cell\n"
        "by cell, every value of every JSON file (summary.json, ...) by its path, e.g.\n"
        "summary.json:efficiency.ast_50.  parts/ and thumbs/ are never read; frames/ only\n"
        "with --frames.  Files present on one side only fail.\n"
        "\n"
        "  --rtol X, --atol X  a number passes when |new - baseline| <= atol + rtol |baseline|\n"
        "                      (defaults %g and %g: outputs are deterministic, so these only\n"
        "                      absorb a last printed digit and noise around zero); strings,\n"
        "                      booleans and nulls must be equal\n"
        "  --image-rms X       an image passes when the RMS of its pixel differences (0-255,\n"
        "                      every channel, as pytest-mpl) is at most X (default %g: pixel\n"
        "                      for pixel, since one changed digit in a label is an RMS of ~1;\n"
        "                      allow 1-2 to compare renderings of another Mesa or CPU);\n"
        "                      images of different sizes always fail\n"
        "  --config FILE       per-item tolerances from FILE's [compare] section, e.g.\n"
        "                        [compare]\n"
        "                        rtol = 1e-6\n"
        "                        efficiency = summary.json:efficiency.* rtol 1e-3\n"
        "                        timings    = summary.json:timings_s.*  ignore\n"
        "                        frames     = frames*.png  rms 1.5\n"
        "                      a rule is NAME = GLOB... then ignore, exact, or rtol X atol X\n"
        "                      rms X; the first matching rule wins; '*' matches anything;\n"
        "                      a CSV column is FILE.csv:HEADER; --rtol/--atol/--image-rms\n"
        "                      override the section's rtol/atol/image_rms\n"
        "  --frames            also compare frames/ (animation frames)\n"
        "  --update            make BASELINE hold what compare reads of NEW (checked first;\n"
        "                      each file copied atomically; files NEW no longer has removed);\n"
        "                      with -o DIFF, the differences are written first\n"
        "  --hashes FILE       check NEW against FILE, a JSON object of SHA-256 digests\n"
        "                      (\"fig05.png\": \"hex\"); digests are of what compare compares:\n"
        "                      a PNG's size and pixels (not its metadata), a JSON file's values\n"
        "                      (ignored members left out), a CSV file's bytes.  With BASELINE\n"
        "                      too, a file whose digest differs is also compared with it and\n"
        "                      its difference drawn\n"
        "  --write-hashes      write FILE from NEW instead\n"
        "  --quiet             print nothing but errors\n"
        "\n"
        "Always ignored: JSON members named software, or starting with \"timing\" (run\n"
        "times), at any depth.\n"
        "\n"
        "DIFF (refused when it is, contains or lies inside BASELINE or NEW, or is a directory\n"
        "compare did not write) receives index.html (failures first; each differing image\n"
        "as baseline | new | difference, the difference in red over a faded baseline),\n"
        "junit.xml (one testcase per image, table, value and file), summary.json, and\n"
        "copies of the images it shows (baseline/, new/, diff/): it stands on its own.\n"
        "\n"
        "exit status: 0 they agree within tolerance (or the update/hash file was written);\n"
        "1 they differ; 2 bad command line or input (missing directory, bad config,\n"
        "unreadable or malformed file); 3 an output could not be written.\n",
        DS_COMPARE_DEFAULT_RTOL, DS_COMPARE_DEFAULT_ATOL, DS_COMPARE_DEFAULT_IMAGE_RMS);
}

static int parse_tolerance(const char *opt, const char *v, double *out) {
    char *end;
    double x = v ? strtod(v, &end) : -1;
    if (!v || end == v || *end || !isfinite(x) || x < 0) {
        ds_cli_error("compare", "%s needs a number >= 0, found '%s'", opt, v ? v : "nothing");
        return 0;
    }
    *out = x;
    return 1;
}

/* The command line as one string, for the page. */
static char *command_line(int argc, char **argv) {
    size_t n = sizeof "drillscope";
    for (int i = 0; i < argc; i++) n += strlen(argv[i]) + 3;
    char *s = malloc(n);
    if (!s) return NULL;
    strcpy(s, "drillscope");
    for (int i = 0; i < argc; i++) {
        int quote = argv[i][0] == '\0' || strpbrk(argv[i], " \t'\"*?") != NULL;
        strcat(s, quote ? " '" : " ");
        strcat(s, argv[i]);
        if (quote) strcat(s, "'");
    }
    return s;
}

static void print_result(const ds_compare_result *res, const char *diff) {
    static const char *const KIND[] = {"images", "tables", "values", "files"};
    size_t n[4] = {0}, f[4] = {0};
    for (size_t i = 0; i < res->n_items; i++) {
        n[res->items[i].kind]++;
        f[res->items[i].kind] += res->items[i].status == DS_COMPARE_FAIL;
    }
    printf("compare: %s: %zu of %zu check%s failed (", res->failed ? "FAILED" : "passed",
           res->failed, res->n_items, res->n_items == 1 ? "" : "s");
    for (int k = 0, first = 1; k < 4; k++)
        if (n[k]) {
            printf("%s%s %zu/%zu", first ? "" : ", ", KIND[k], f[k], n[k]);
            first = 0;
        }
    printf(")\n");
    if (res->skipped) printf("  %zu ignored\n", res->skipped);
    size_t shown = 0;
    for (size_t i = 0; i < res->n_items; i++) {
        const ds_compare_item *it = &res->items[i];
        if (it->status != DS_COMPARE_FAIL) continue;
        if (shown++ == 20) {
            printf("  ... and %zu more\n", res->failed - 20);
            break;
        }
        printf("  FAIL %s: %s\n", it->path, it->message ? it->message : "");
    }
    if (diff) printf("details: %s/index.html\n", diff);
}

int ds_cmd_compare(int argc, char **argv) {
    const char *pos[3] = {NULL, NULL, NULL};
    int n_pos = 0, update = 0, write_hashes = 0, quiet = 0;
    const char *diff = NULL, *config = NULL;
    double rtol = -1, atol = -1, rms = -1;
    ds_compare_options o = {0};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            help();
            return DS_EXIT_OK;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            if (!(diff = ds_cli_value(argc, argv, &i, "compare"))) return DS_EXIT_USAGE;
        } else if (strcmp(a, "--rtol") == 0 || strcmp(a, "--atol") == 0 ||
                   strcmp(a, "--image-rms") == 0) {
            const char *v = ds_cli_value(argc, argv, &i, "compare");
            double *t = a[2] == 'r' ? &rtol : a[2] == 'a' ? &atol : &rms;
            if (!v || !parse_tolerance(a, v, t)) return DS_EXIT_USAGE;
        } else if (strcmp(a, "--config") == 0) {
            if (!(config = ds_cli_value(argc, argv, &i, "compare"))) return DS_EXIT_USAGE;
        } else if (strcmp(a, "--hashes") == 0) {
            if (!(o.hashes = ds_cli_value(argc, argv, &i, "compare"))) return DS_EXIT_USAGE;
        } else if (strcmp(a, "--write-hashes") == 0) {
            write_hashes = 1;
        } else if (strcmp(a, "--update") == 0) {
            update = 1;
        } else if (strcmp(a, "--frames") == 0) {
            o.frames = 1;
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            quiet = 1;
        } else if (a[0] == '-' && a[1] != '\0') {
            ds_cli_error("compare", "unknown option '%s' (see --help)", a);
            return DS_EXIT_USAGE;
        } else {
            if (n_pos == 2) {
                ds_cli_error("compare", "unexpected argument '%s': give BASELINE and NEW", a);
                return DS_EXIT_USAGE;
            }
            pos[n_pos++] = a;
        }
    }
    if (n_pos == 2) {
        o.baseline = pos[0];
        o.new_dir = pos[1];
    } else if (n_pos == 1 && o.hashes) {
        o.new_dir = pos[0];
    } else {
        ds_cli_error("compare", "needs BASELINE and NEW, or NEW and --hashes FILE (see --help)");
        return DS_EXIT_USAGE;
    }
    if (write_hashes && (!o.hashes || o.baseline || update || diff)) {
        ds_cli_error("compare", "--write-hashes takes NEW and --hashes FILE only");
        return DS_EXIT_USAGE;
    }
    if (update && o.hashes) {
        ds_cli_error("compare", "--update refreshes a baseline directory; for a hash file use "
                                "--write-hashes");
        return DS_EXIT_USAGE;
    }
    if (!diff && !update && !write_hashes) {
        ds_cli_error("compare", "needs -o DIFF, the directory for the results (see --help)");
        return DS_EXIT_USAGE;
    }
    ds_error err;
    if (diff && (ds_compare_check_apart(diff, "-o", o.baseline, o.new_dir, &err) != DS_OK ||
                 ds_compare_report_check(diff, &err) != DS_OK)) {
        ds_cli_error("compare", "%s", err.message);
        return DS_EXIT_USAGE;
    }
    if (update && ds_compare_check_apart(o.baseline, "BASELINE", o.new_dir, NULL, &err) != DS_OK) {
        ds_cli_error("compare", "%s", err.message);
        return DS_EXIT_USAGE;
    }
    ds_compare_rules *rules = NULL;
    int rc =
        config ? ds_compare_rules_load(config, &rules, &err) : ds_compare_rules_new(&rules, &err);
    if (rc != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return DS_EXIT_USAGE;
    }
    ds_compare_rules_set_defaults(rules, rtol, atol, rms);
    o.rules = rules;
    int exit_code = DS_EXIT_OK;
    if (write_hashes) {
        size_t count = 0;
        rc = ds_compare_write_hashes(&o, o.hashes, &count, &err);
        if (rc != DS_OK) {
            fprintf(stderr, "%s\n", err.message);
            exit_code = rc == DS_ERR_IO ? DS_EXIT_IO : DS_EXIT_USAGE;
        } else if (!quiet) {
            printf("compare: wrote %zu digest%s of %s to %s\n", count, count == 1 ? "" : "s",
                   o.new_dir, o.hashes);
        }
        ds_compare_rules_free(rules);
        return exit_code;
    }
    if (diff) {
        ds_compare_result res;
        rc = ds_compare_run(&o, &res, &err);
        if (rc != DS_OK) {
            /* nothing has been written yet */
            fprintf(stderr, "%s\n", err.message);
            ds_compare_result_free(&res);
            ds_compare_rules_free(rules);
            return rc == DS_ERR_NOMEM ? DS_EXIT_FAILED : DS_EXIT_USAGE;
        }
        char *cmd = command_line(argc, argv);
        rc = ds_compare_report_write(&o, &res, diff, cmd, &err);
        free(cmd);
        if (rc != DS_OK) {
            fprintf(stderr, "%s\n", err.message);
            exit_code = DS_EXIT_IO;
        } else {
            if (!quiet) print_result(&res, diff);
            exit_code = res.failed ? DS_EXIT_FAILED : DS_EXIT_OK;
        }
        ds_compare_result_free(&res);
    }
    if (update && exit_code != DS_EXIT_IO) {
        ds_compare_update_stats st;
        rc = ds_compare_update(&o, &st, &err);
        if (rc != DS_OK) {
            fprintf(stderr, "%s\n", err.message);
            exit_code = rc == DS_ERR_IO ? DS_EXIT_IO : DS_EXIT_USAGE;
        } else {
            exit_code = DS_EXIT_OK;
            if (!quiet)
                printf("compare: baseline %s updated from %s: %zu copied, %zu unchanged, %zu "
                       "removed\n",
                       o.baseline, o.new_dir, st.copied, st.unchanged, st.removed);
        }
    }
    ds_compare_rules_free(rules);
    return exit_code;
}
