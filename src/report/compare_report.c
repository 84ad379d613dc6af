/* ds_compare_report: DIFF/index.html, junit.xml, summary.json and the image
 * copies. */
#define _POSIX_C_SOURCE 200809L
#include "ds_compare_report.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ds_file.h"
#include "ds_html.h"
#include "ds_json.h"
#include "ds_png.h"
#include "ds_json_parse.h"
#include "drillscope/ds_version.h"

static const char TOOL[] = "drillscope compare";

/* ---- text ---- */

static const char *plural(size_t n, const char *one, const char *many) {
    return n == 1 ? one : many;
}

static const char *kind_name(ds_compare_kind k) {
    switch (k) {
    case DS_COMPARE_IMAGE: return "image";
    case DS_COMPARE_TABLE: return "table";
    case DS_COMPARE_VALUE: return "value";
    case DS_COMPARE_FILE: return "file";
    }
    return "?";
}

static const char *status_name(ds_compare_status s) {
    return s == DS_COMPARE_PASS ? "pass" : s == DS_COMPARE_FAIL ? "fail" : "skip";
}

/* ---- which images are copied ---- */

/* The images shown side by side: those that differ at all, or exist on one
 * side only, or failed their digest. */
static int shows_image(const ds_compare_item *it) {
    if (it->kind != DS_COMPARE_IMAGE || it->status == DS_COMPARE_SKIP) return 0;
    return it->status == DS_COMPARE_FAIL || it->message != NULL;
}

static int has_baseline_copy(const ds_compare_options *o, const ds_compare_item *it) {
    if (!o->baseline || it->presence == DS_COMPARE_ONLY_NEW) return 0;
    if (o->hashes) return it->compared_with_baseline;
    return 1;
}

static int has_new_copy(const ds_compare_item *it) {
    return it->presence != DS_COMPARE_ONLY_BASELINE;
}

static int has_diff(const ds_compare_options *o, const ds_compare_item *it) {
    return has_baseline_copy(o, it) && has_new_copy(it) && it->width_a > 0 &&
           it->width_a == it->width_b && it->height_a == it->height_b;
}

/* ---- the directory ---- */

static int is_compare_output(const char *dir) {
    size_t n = strlen(dir) + sizeof "/summary.json";
    char *p = malloc(n);
    if (!p) return 0;
    snprintf(p, n, "%s/summary.json", dir);
    ds_jdoc *doc = NULL;
    int ok = ds_jdoc_load(p, 64 << 20, 0, &doc, NULL) == DS_OK;
    free(p);
    if (ok) {
        const ds_jdoc_value *t = ds_jdoc_member(doc->root, "tool");
        ok = t && t->type == DS_JDOC_STRING && strcmp(t->string, TOOL) == 0;
    }
    ds_jdoc_free(doc);
    return ok;
}

int ds_compare_report_check(const char *diff_dir, ds_error *err) {
    struct stat st;
    if (stat(diff_dir, &st) != 0) return DS_OK;
    if (!S_ISDIR(st.st_mode))
        return ds_error_set(err, DS_ERR_USAGE, "%s: exists and is not a directory", diff_dir);
    DIR *d = opendir(diff_dir);
    if (!d)
        return ds_error_set(err, DS_ERR_USAGE, "%s: cannot read: %s", diff_dir, strerror(errno));
    int empty = 1;
    struct dirent *e;
    while (empty && (e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) empty = 0;
    closedir(d);
    if (empty || is_compare_output(diff_dir)) return DS_OK;
    return ds_error_set(err, DS_ERR_USAGE,
                        "%s: exists and is not the output of an earlier compare (no summary.json "
                        "of it): choose a new or empty directory",
                        diff_dir);
}

/* Removes the .png files under dir (and the directories they leave empty):
 * the image copies of an earlier output, which may no longer apply. */
static int remove_image(const char *path, const char *name, const struct stat *st, int depth,
                        void *user) {
    (void)depth;
    (void)user;
    const size_t n = strlen(name);
    if (S_ISREG(st->st_mode) && n > 4 && strcmp(name + n - 4, ".png") == 0) remove(path);
    return 1;
}

static void remove_if_empty(const char *dir, void *user) {
    (void)user;
    rmdir(dir); /* fails, harmlessly, when something else is inside */
}

static void remove_images(const char *dir) {
    ds_dir_walk(dir, 8, remove_image, remove_if_empty, NULL);
}

static char *path_in(const char *dir, const char *sub, const char *rel) {
    size_t n = strlen(dir) + strlen(sub) + strlen(rel) + 3;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s/%s", dir, sub, rel);
    return p;
}

static int make_parent(const char *path, ds_error *err) {
    size_t n = strlen(path) + 1;
    char *d = malloc(n);
    if (!d) return ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    memcpy(d, path, n);
    char *slash = strrchr(d, '/');
    int rc = DS_OK;
    if (slash) {
        *slash = '\0';
        rc = ds_mkdir_p(d, err);
    }
    free(d);
    return rc;
}

static int copy_into(const char *src_dir, const char *rel, const char *diff_dir, const char *sub,
                     ds_error *err) {
    char *src = path_in(src_dir, ".", rel), *dst = path_in(diff_dir, sub, rel);
    int rc = src && dst ? make_parent(dst, err) : ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    if (rc == DS_OK) rc = ds_compare_copy_file(src, dst, err);
    free(src);
    free(dst);
    return rc;
}

static int write_diff_image(const ds_compare_options *o, const ds_compare_item *it,
                            const char *diff_dir, ds_error *err) {
    char *pa = path_in(o->baseline, ".", it->file), *pb = path_in(o->new_dir, ".", it->file);
    char *dst = path_in(diff_dir, "diff", it->file);
    unsigned char *a = NULL, *b = NULL, *d = NULL;
    int wa, ha, wb, hb;
    int rc = pa && pb && dst ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    if (rc == DS_OK) rc = ds_png_read(pa, &a, &wa, &ha, err);
    if (rc == DS_OK) rc = ds_png_read(pb, &b, &wb, &hb, err);
    if (rc == DS_OK && (wa != wb || ha != hb))
        rc = ds_error_set(err, DS_ERR_IO, "%s: changed while it was compared", pb);
    if (rc == DS_OK) {
        d = malloc((size_t)wa * (size_t)ha * 3);
        if (!d) rc = ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    }
    if (rc == DS_OK) {
        ds_compare_diff_image(a, b, wa, ha, d);
        rc = make_parent(dst, err);
    }
    if (rc == DS_OK) rc = ds_png_write_rgb(dst, d, wa, ha, 0, NULL, err);
    free(a);
    free(b);
    free(d);
    free(pa);
    free(pb);
    free(dst);
    return rc;
}

static int write_images(const ds_compare_options *o, const ds_compare_result *res,
                        const char *diff_dir, ds_error *err) {
    int rc = DS_OK;
    for (size_t i = 0; i < res->n_items && rc == DS_OK; i++) {
        const ds_compare_item *it = &res->items[i];
        if (!shows_image(it)) continue;
        if (has_baseline_copy(o, it))
            rc = copy_into(o->baseline, it->file, diff_dir, "baseline", err);
        if (rc == DS_OK && has_new_copy(it))
            rc = copy_into(o->new_dir, it->file, diff_dir, "new", err);
        if (rc == DS_OK && has_diff(o, it)) rc = write_diff_image(o, it, diff_dir, err);
    }
    return rc;
}

/* ---- summary.json ---- */

static int write_summary(const ds_compare_options *o, const ds_compare_result *res,
                         const char *diff_dir, ds_error *err) {
    char *path = path_in(diff_dir, ".", "summary.json");
    if (!path) return ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    free(path);
    if (rc != DS_OK) return rc;
    ds_json j;
    ds_json_init(&j, f.fp);
    ds_json_begin_object(&j, NULL);
    ds_json_string(&j, "tool", TOOL);
    ds_json_string(&j, "software", "drillscope " DRILLSCOPE_VERSION);
    if (o->baseline) ds_json_string(&j, "baseline", o->baseline);
    ds_json_string(&j, "new", o->new_dir);
    if (o->hashes) ds_json_string(&j, "hashes", o->hashes);
    ds_json_bool(&j, "frames", o->frames);
    ds_json_bool(&j, "passed", res->failed == 0);
    ds_compare_tol d = ds_compare_rules_defaults(o->rules);
    ds_json_begin_object(&j, "defaults");
    ds_json_number(&j, "rtol", d.rtol);
    ds_json_number(&j, "atol", d.atol);
    ds_json_number(&j, "image_rms", d.image_rms);
    ds_json_end_object(&j);
    ds_json_begin_object(&j, "counts");
    ds_json_integer(&j, "checks", (long long)res->n_items);
    ds_json_integer(&j, "passed", (long long)res->passed);
    ds_json_integer(&j, "failed", (long long)res->failed);
    ds_json_integer(&j, "skipped", (long long)res->skipped);
    static const ds_compare_kind KINDS[] = {DS_COMPARE_IMAGE, DS_COMPARE_TABLE, DS_COMPARE_VALUE,
                                            DS_COMPARE_FILE};
    static const char *const KIND_KEYS[] = {"images", "tables", "values", "files"};
    for (int k = 0; k < 4; k++) {
        long long n = 0, failed = 0;
        for (size_t i = 0; i < res->n_items; i++)
            if (res->items[i].kind == KINDS[k]) {
                n++;
                failed += res->items[i].status == DS_COMPARE_FAIL;
            }
        ds_json_begin_object(&j, KIND_KEYS[k]);
        ds_json_integer(&j, "checks", n);
        ds_json_integer(&j, "failed", failed);
        ds_json_end_object(&j);
    }
    long long only_a = 0, only_b = 0;
    for (size_t i = 0; i < res->n_items; i++) {
        if (res->items[i].kind == DS_COMPARE_VALUE) continue;
        only_a += res->items[i].presence == DS_COMPARE_ONLY_BASELINE;
        only_b += res->items[i].presence == DS_COMPARE_ONLY_NEW;
    }
    ds_json_integer(&j, "files_only_in_baseline", only_a);
    ds_json_integer(&j, "files_only_in_new", only_b);
    ds_json_end_object(&j);
    ds_json_begin_array(&j, "checks");
    for (size_t i = 0; i < res->n_items; i++) {
        const ds_compare_item *it = &res->items[i];
        ds_json_begin_object(&j, NULL);
        ds_json_string(&j, "path", it->path);
        ds_json_string(&j, "kind", kind_name(it->kind));
        ds_json_string(&j, "status", status_name(it->status));
        if (it->presence != DS_COMPARE_BOTH)
            ds_json_string(&j, "only_in",
                           it->presence == DS_COMPARE_ONLY_BASELINE ? "baseline" : "new");
        if (it->message) ds_json_string(&j, "message", it->message);
        ds_json_string(&j, "rule", it->tol.rule);
        if (it->kind == DS_COMPARE_VALUE) {
            if (it->type_a == DS_JDOC_NUMBER && it->type_b == DS_JDOC_NUMBER) {
                ds_json_number(&j, "baseline", it->a);
                ds_json_number(&j, "new", it->b);
                ds_json_number(&j, "delta", it->b - it->a);
            } else {
                if (it->text_a) ds_json_string(&j, "baseline_text", it->text_a);
                if (it->text_b) ds_json_string(&j, "new_text", it->text_b);
            }
        } else if (it->kind == DS_COMPARE_IMAGE && it->width_a && it->width_b) {
            ds_json_integer(&j, "width", it->width_b);
            ds_json_integer(&j, "height", it->height_b);
            if (it->width_a == it->width_b && it->height_a == it->height_b) {
                ds_json_number(&j, "rms", it->image.rms);
                ds_json_integer(&j, "max_difference", it->image.max_diff);
                ds_json_integer(&j, "changed_pixels", it->image.changed);
            }
            if (has_diff(o, it) && shows_image(it)) {
                size_t n = strlen(it->file) + sizeof "diff/";
                char *p = malloc(n);
                if (p) {
                    snprintf(p, n, "diff/%s", it->file);
                    ds_json_string(&j, "difference_image", p);
                }
                free(p);
            }
        } else if (it->kind == DS_COMPARE_TABLE && it->columns_a) {
            ds_json_integer(&j, "cells", (long long)it->cells);
            ds_json_integer(&j, "cells_differ", (long long)it->cells_differ);
            ds_json_number(&j, "max_delta", it->max_delta);
        }
        if (it->digest_new[0]) {
            ds_json_string(&j, "digest_expected", it->digest_expected);
            ds_json_string(&j, "digest_new", it->digest_new);
        }
        ds_json_end_object(&j);
    }
    ds_json_end_array(&j);
    ds_json_end_object(&j);
    return ds_afile_commit(&f, err);
}

/* ---- junit.xml ---- */

static int write_junit(const ds_compare_result *res, const char *diff_dir, ds_error *err) {
    char *path = path_in(diff_dir, ".", "junit.xml");
    if (!path) return ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    free(path);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    fprintf(fp,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<testsuites name=\"%s\" tests=\"%zu\" failures=\"%zu\" errors=\"0\" "
            "skipped=\"%zu\" time=\"0\">\n",
            TOOL, res->n_items, res->failed, res->skipped);
    static const ds_compare_kind KINDS[] = {DS_COMPARE_IMAGE, DS_COMPARE_TABLE, DS_COMPARE_VALUE,
                                            DS_COMPARE_FILE};
    static const char *const SUITES[] = {"images", "tables", "values", "files"};
    for (int k = 0; k < 4; k++) {
        size_t n = 0, failed = 0, skipped = 0;
        for (size_t i = 0; i < res->n_items; i++)
            if (res->items[i].kind == KINDS[k]) {
                n++;
                failed += res->items[i].status == DS_COMPARE_FAIL;
                skipped += res->items[i].status == DS_COMPARE_SKIP;
            }
        if (!n) continue;
        fprintf(fp,
                "  <testsuite name=\"compare.%s\" tests=\"%zu\" failures=\"%zu\" errors=\"0\" "
                "skipped=\"%zu\" time=\"0\">\n",
                SUITES[k], n, failed, skipped);
        for (size_t i = 0; i < res->n_items; i++) {
            const ds_compare_item *it = &res->items[i];
            if (it->kind != KINDS[k]) continue;
            /* a value is named by its JSON path, under its file */
            const char *name = it->path;
            if (it->kind == DS_COMPARE_VALUE && strlen(it->path) > strlen(it->file))
                name = it->path + strlen(it->file) + 1;
            fputs("    <testcase classname=\"", fp);
            if (it->kind == DS_COMPARE_VALUE)
                ds_html_text(fp, it->file);
            else
                fprintf(fp, "compare.%s", SUITES[k]);
            fputs("\" name=\"", fp);
            ds_html_text(fp, name[0] ? name : "(root)");
            fputs("\" file=\"", fp);
            ds_html_text(fp, it->file);
            fputs("\" time=\"0\"", fp);
            if (it->status == DS_COMPARE_PASS) {
                fputs("/>\n", fp);
                continue;
            }
            fputs(">\n      <", fp);
            fputs(it->status == DS_COMPARE_FAIL ? "failure" : "skipped", fp);
            fputs(" message=\"", fp);
            ds_html_text(fp, it->message);
            fputs("\"", fp);
            if (it->status == DS_COMPARE_SKIP) {
                fputs("/>\n    </testcase>\n", fp);
                continue;
            }
            fprintf(fp, " type=\"%s\">", kind_name(it->kind));
            ds_html_text(fp, it->path);
            fputs(": ", fp);
            ds_html_text(fp, it->message);
            if (it->text_a || it->text_b) {
                fputs("\nbaseline: ", fp);
                ds_html_text(fp, it->text_a ? it->text_a : "(absent)");
                fputs("\nnew: ", fp);
                ds_html_text(fp, it->text_b ? it->text_b : "(absent)");
            }
            if (it->kind == DS_COMPARE_IMAGE && shows_image(it)) {
                fputs("\nsee diff/", fp);
                ds_html_text(fp, it->file);
                fputs(" and index.html", fp);
            }
            fputs("</failure>\n    </testcase>\n", fp);
        }
        fputs("  </testsuite>\n", fp);
    }
    fputs("</testsuites>\n", fp);
    return ds_afile_commit(&f, err);
}

/* ---- index.html ---- */

static const char STYLE[] =
    "body{font-family:sans-serif;margin:1.5em auto;max-width:1500px;padding:0 1em;color:#222;"
    "line-height:1.4}h1{font-size:1.5em;margin-bottom:0.2em}h2{margin-top:1.8em;"
    "border-bottom:1px solid #ccc}h3{margin-top:1.2em}"
    ".verdict{font-size:1.25em;font-weight:bold;padding:0.4em 0.8em;display:inline-block;"
    "border-radius:4px}.verdict.fail{background:#fde2e0;color:#a00}"
    ".verdict.pass{background:#e2f5e2;color:#060}.warn{background:#fff3cd;padding:0.6em;"
    "border:1px solid #e0c060}"
    "table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:3px 7px;"
    "vertical-align:top;font-size:0.88em}th{background:#f2f2f2;text-align:left}"
    ".num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}"
    "tr.fail td{background:#fff0ee}tr.within td{background:#fffbe6}td.text{max-width:40em;"
    "overflow-wrap:anywhere}"
    "code{background:#f4f4f4;padding:1px 4px;font-size:0.9em;overflow-wrap:anywhere}"
    ".card{border:1px solid #ddd;border-left:5px solid #c00;margin:1em 0;padding:0.5em 0.8em}"
    ".card.within{border-left-color:#d9a400}.card figcaption{margin-bottom:0.5em}"
    ".three{display:grid;grid-template-columns:repeat(3,1fr);gap:0.8em}"
    ".three .label{font-size:0.8em;color:#555;text-transform:uppercase;letter-spacing:0.05em}"
    ".three img{max-width:100%;height:auto;border:1px solid #ccc;display:block}"
    ".missing{border:1px dashed #c00;color:#a00;padding:2em 1em;text-align:center}"
    "details{margin:0.6em 0}summary{cursor:pointer;font-weight:bold}"
    "ul.files{columns:3;font-size:0.9em}";

/* The side-by-side card of one image. */
static void image_card(FILE *fp, const ds_compare_options *o, const ds_compare_item *it) {
    fprintf(fp, "<figure class=\"card%s\" id=\"", it->status == DS_COMPARE_FAIL ? "" : " within");
    ds_html_text(fp, it->path);
    fputs("\"><figcaption><b>", fp);
    ds_html_text(fp, it->path);
    fputs("</b>: ", fp);
    ds_html_text(fp, it->message);
    if (has_diff(o, it))
        fputs(". <small>Difference: changed pixels in red over a faded baseline, the changed "
              "region framed in blue.</small>",
              fp);
    fputs("</figcaption><div class=\"three\">\n", fp);
    const char *labels[3] = {"baseline", "new", "difference"};
    const char *subs[3] = {"baseline", "new", "diff"};
    int present[3] = {has_baseline_copy(o, it), has_new_copy(it), has_diff(o, it)};
    for (int k = 0; k < 3; k++) {
        fprintf(fp, "<div><div class=\"label\">%s</div>", labels[k]);
        if (present[k]) {
            fprintf(fp, "<a href=\"%s/", subs[k]);
            ds_html_text(fp, it->file);
            fprintf(fp, "\"><img src=\"%s/", subs[k]);
            ds_html_text(fp, it->file);
            fputs("\" alt=\"", fp);
            ds_html_text(fp, it->file);
            fprintf(fp, ", %s\"", subs[k]);
            int w = k == 0 ? it->width_a : it->width_b, h = k == 0 ? it->height_a : it->height_b;
            if (w > 0 && h > 0) fprintf(fp, " width=\"%d\" height=\"%d\"", w, h);
            fputs("></a>", fp);
        } else {
            const char *why =
                k == 2   ? (it->width_a && it->width_b ? "sizes differ: no difference image"
                                                       : "no difference image")
                : k == 0 ? (o->baseline ? "not in the baseline" : "no baseline directory given")
                         : "missing in new";
            fprintf(fp, "<div class=\"missing\">%s</div>", why);
        }
        fputs("</div>\n", fp);
    }
    fputs("</div></figure>\n", fp);
}

static void table_card(FILE *fp, const ds_compare_item *it) {
    fprintf(fp, "<div class=\"card%s\"><b>", it->status == DS_COMPARE_FAIL ? "" : " within");
    ds_html_text(fp, it->path);
    fputs("</b>: ", fp);
    ds_html_text(fp, it->message);
    if (it->n_cell_diffs) {
        fprintf(fp, "<table><tr><th>line</th><th>column</th><th>baseline</th><th>new</th>"
                    "<th>delta</th></tr>\n");
        for (int k = 0; k < it->n_cell_diffs; k++) {
            const ds_compare_cell_diff *d = &it->cell_diffs[k];
            fprintf(fp, "<tr><td class=\"num\">%d</td><td class=\"num\">%d</td><td class=\"num\">",
                    d->line, d->column + 1);
            ds_html_text(fp, d->a);
            fputs("</td><td class=\"num\">", fp);
            ds_html_text(fp, d->b);
            if (isnan(d->delta))
                fputs("</td><td></td></tr>\n", fp);
            else
                fprintf(fp, "</td><td class=\"num\">%+.3g</td></tr>\n", d->delta);
        }
        fputs("</table>", fp);
        if (it->cells_differ > (size_t)it->n_cell_diffs)
            fprintf(fp, "<p>... and %zu more.</p>", it->cells_differ - (size_t)it->n_cell_diffs);
    }
    fputs("</div>\n", fp);
}

static void value_row(FILE *fp, const ds_compare_item *it) {
    const char *cls = it->status == DS_COMPARE_FAIL ? " class=\"fail\""
                      : it->message                 ? " class=\"within\""
                                                    : "";
    fprintf(fp, "<tr%s><td><code>", cls);
    ds_html_text(fp, it->path);
    fputs("</code></td>", fp);
    int numbers = it->type_a == DS_JDOC_NUMBER && it->type_b == DS_JDOC_NUMBER;
    for (int k = 0; k < 2; k++) {
        const char *t = k == 0 ? it->text_a : it->text_b;
        fputs(numbers ? "<td class=\"num\">" : "<td class=\"text\">", fp);
        if (!t)
            fputs("<i>absent</i>", fp);
        else if (k == 0 ? it->type_a == DS_JDOC_NUMBER : it->type_b == DS_JDOC_NUMBER)
            fprintf(fp, "%.10g", k == 0 ? it->a : it->b);
        else
            ds_html_text(fp, t);
        fputs("</td>", fp);
    }
    if (numbers) {
        double d = it->b - it->a;
        fprintf(fp, "<td class=\"num\">%+.3g</td>", d);
        if (it->a != 0)
            fprintf(fp, "<td class=\"num\">%+.3g</td>", d / fabs(it->a));
        else
            fputs("<td></td>", fp);
    } else {
        fputs("<td></td><td></td>", fp);
    }
    fputs("<td>", fp);
    if (it->status == DS_COMPARE_FAIL || it->message) ds_html_text(fp, it->message);
    fputs("</td></tr>\n", fp);
}

static void values_table(FILE *fp, const ds_compare_result *res, ds_compare_status want,
                         int within_only) {
    fputs("<table><tr><th>path</th><th>baseline</th><th>new</th><th>delta</th>"
          "<th>relative</th><th></th></tr>\n",
          fp);
    for (size_t i = 0; i < res->n_items; i++) {
        const ds_compare_item *it = &res->items[i];
        if (it->kind != DS_COMPARE_VALUE || it->status != want) continue;
        if (within_only && !it->message) continue;
        value_row(fp, it);
    }
    fputs("</table>\n", fp);
}

static size_t count_of(const ds_compare_result *res, int kind, ds_compare_status st,
                       int within_only) {
    size_t n = 0;
    for (size_t i = 0; i < res->n_items; i++) {
        const ds_compare_item *it = &res->items[i];
        if ((kind < 0 || (int)it->kind == kind) && it->status == st &&
            (!within_only || it->message))
            n++;
    }
    return n;
}

/* One section (failures, or passes within tolerance) of every kind. */
static void items_section(FILE *fp, const ds_compare_options *o, const ds_compare_result *res,
                          ds_compare_status st, int within_only) {
    size_t ni = count_of(res, DS_COMPARE_IMAGE, st, within_only);
    size_t nt = count_of(res, DS_COMPARE_TABLE, st, within_only);
    size_t nv = count_of(res, DS_COMPARE_VALUE, st, within_only);
    size_t nf = count_of(res, DS_COMPARE_FILE, st, within_only);
    if (ni) {
        fprintf(fp, "<h3>Images (%zu)</h3>\n", ni);
        for (size_t i = 0; i < res->n_items; i++) {
            const ds_compare_item *it = &res->items[i];
            if (it->kind == DS_COMPARE_IMAGE && it->status == st && (!within_only || it->message))
                image_card(fp, o, it);
        }
    }
    if (nt) {
        fprintf(fp, "<h3>Tables (%zu)</h3>\n", nt);
        for (size_t i = 0; i < res->n_items; i++) {
            const ds_compare_item *it = &res->items[i];
            if (it->kind == DS_COMPARE_TABLE && it->status == st && (!within_only || it->message))
                table_card(fp, it);
        }
    }
    if (nv) {
        fprintf(fp, "<h3>Numbers and strings (%zu)</h3>\n", nv);
        values_table(fp, res, st, within_only);
    }
    if (nf) {
        fprintf(fp, "<h3>Files (%zu)</h3>\n<ul>\n", nf);
        for (size_t i = 0; i < res->n_items; i++) {
            const ds_compare_item *it = &res->items[i];
            if (it->kind != DS_COMPARE_FILE || it->status != st || (within_only && !it->message))
                continue;
            fputs("<li><code>", fp);
            ds_html_text(fp, it->path);
            fputs("</code>: ", fp);
            ds_html_text(fp, it->message);
            fputs("</li>\n", fp);
        }
        fputs("</ul>\n", fp);
    }
}

static void summary_row(FILE *fp, const char *what, const ds_compare_result *res, int kind) {
    size_t n = 0, failed = 0, skipped = 0;
    for (size_t i = 0; i < res->n_items; i++)
        if ((int)res->items[i].kind == kind) {
            n++;
            failed += res->items[i].status == DS_COMPARE_FAIL;
            skipped += res->items[i].status == DS_COMPARE_SKIP;
        }
    if (!n) return; /* nothing of that kind: no empty row */
    fprintf(fp,
            "<tr%s><td>%s</td><td class=\"num\">%zu</td><td class=\"num\">%zu</td>"
            "<td class=\"num\">%zu</td></tr>\n",
            failed ? " class=\"fail\"" : "", what, n, failed, skipped);
}

static const char CHECK_SCRIPT[] =
    "<script>\n"
    "/* Says on the page when an image did not load (an artefact uploaded without\n"
    "   its baseline/, new/ or diff/ folder), and leaves the count in data-\n"
    "   attributes of <body> for automated checks. */\n"
    "window.addEventListener('load', function () {\n"
    "  var imgs = document.images, bad = [];\n"
    "  for (var i = 0; i < imgs.length; i++)\n"
    "    if (!(imgs[i].complete && imgs[i].naturalWidth > 0)) bad.push(imgs[i].getAttribute('src'));\n"
    "  document.body.setAttribute('data-images', String(imgs.length));\n"
    "  document.body.setAttribute('data-images-broken', String(bad.length));\n"
    "  if (bad.length) {\n"
    "    var p = document.createElement('p');\n"
    "    p.className = 'warn';\n"
    "    p.textContent = bad.length + (bad.length === 1 ? ' image' : ' images') +\n"
    "      ' did not load (' + bad.slice(0, 5).join(', ') + (bad.length > 5 ? ', ...' : '') +\n"
    "      '): was the whole folder uploaded?';\n"
    "    document.body.insertBefore(p, document.body.firstChild);\n"
    "  }\n"
    "  document.body.setAttribute('data-checked', '1');\n"
    "});\n"
    "</script>\n";

static int write_html(const ds_compare_options *o, const ds_compare_result *res,
                      const char *diff_dir, const char *command, ds_error *err) {
    char *path = path_in(diff_dir, ".", "index.html");
    if (!path) return ds_error_set(err, DS_ERR_NOMEM, "out of memory");
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    free(path);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    int failed = res->failed > 0;
    fprintf(fp,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<title>%s: %zu of %zu %s failed</title>\n<style>%s</style></head>\n"
            "<body data-status=\"%s\" data-failed=\"%zu\">\n",
            failed ? "FAILED" : "passed", res->failed, res->n_items,
            plural(res->n_items, "check", "checks"), STYLE, failed ? "fail" : "pass", res->failed);
    fputs("<h1>drillscope compare</h1>\n", fp);
    fprintf(fp, "<p class=\"verdict %s\">", failed ? "fail" : "pass");
    if (failed)
        fprintf(fp, "%zu of %zu %s failed", res->failed, res->n_items,
                plural(res->n_items, "check", "checks"));
    else
        fprintf(fp, "All %zu %s passed", res->passed, plural(res->passed, "check", "checks"));
    if (res->skipped) fprintf(fp, " (%zu ignored)", res->skipped);
    fputs("</p>\n<p>", fp);
    if (o->baseline) {
        fputs("Baseline <code>", fp);
        ds_html_text(fp, o->baseline);
        fputs("</code>, ", fp);
    }
    if (o->hashes) {
        fputs("hash file <code>", fp);
        ds_html_text(fp, o->hashes);
        fputs("</code>, ", fp);
    }
    fputs("new <code>", fp);
    ds_html_text(fp, o->new_dir);
    fputs("</code>.", fp);
    if (command) {
        fputs(" Command: <code>", fp);
        ds_html_text(fp, command);
        fputs("</code>", fp);
    }
    fputs("</p>\n<table><tr><th>checked</th><th>checks</th><th>failed</th><th>ignored</th></tr>\n",
          fp);
    summary_row(fp, "images (PNG, pixel by pixel)", res, DS_COMPARE_IMAGE);
    summary_row(fp, "tables (CSV, cell by cell)", res, DS_COMPARE_TABLE);
    summary_row(fp, "numbers and strings (JSON, by path)", res, DS_COMPARE_VALUE);
    summary_row(fp, o->hashes ? "JSON files (digests, presence)" : "JSON files (presence)", res,
                DS_COMPARE_FILE);
    fputs("</table>\n", fp);
    ds_compare_tol d = ds_compare_rules_defaults(o->rules);
    fprintf(fp,
            "<p>A number passes when |new &minus; baseline| &le; atol + rtol &middot; "
            "|baseline|, with rtol %g and atol %g unless a rule says otherwise; an image "
            "passes when the RMS of its pixel differences (0-255, every channel) is at most "
            "%g; strings must be equal.%s</p>\n",
            d.rtol, d.atol, d.image_rms,
            o->hashes ? " A file of the hash file passes when the digest of its content (a PNG's "
                        "pixels, a JSON file's values, a CSV file's bytes) is the one listed."
                      : "");
    int nr = ds_compare_rules_count(o->rules);
    if (nr) {
        fputs("<table><tr><th>rule</th><th>globs and tolerance</th></tr>\n", fp);
        for (int i = 0; i < nr; i++) {
            const char *name, *value;
            ds_compare_tol t;
            ds_compare_rules_get(o->rules, i, &name, &value, &t);
            fputs("<tr><td>", fp);
            ds_html_text(fp, name);
            fputs("</td><td><code>", fp);
            ds_html_text(fp, value);
            fputs("</code></td></tr>\n", fp);
        }
        fputs("</table>\n", fp);
    }
    if (failed) {
        fprintf(fp, "<h2 id=\"failures\">Failures (%zu)</h2>\n", res->failed);
        items_section(fp, o, res, DS_COMPARE_FAIL, 0);
    }
    size_t within = count_of(res, -1, DS_COMPARE_PASS, 1);
    if (within) {
        fprintf(fp, "<h2 id=\"within\">Within tolerance, not identical (%zu)</h2>\n", within);
        items_section(fp, o, res, DS_COMPARE_PASS, 1);
    }
    if (res->passed) {
        fprintf(fp, "<h2 id=\"passed\">Passed (%zu)</h2>\n", res->passed);
        static const ds_compare_kind KINDS[] = {DS_COMPARE_IMAGE, DS_COMPARE_TABLE,
                                                DS_COMPARE_FILE};
        static const char *const NAMES[] = {"Images", "Tables", "Files"};
        for (int k = 0; k < 3; k++) {
            size_t n = count_of(res, (int)KINDS[k], DS_COMPARE_PASS, 0);
            if (!n) continue;
            fprintf(fp, "<details><summary>%s (%zu)</summary><ul class=\"files\">\n", NAMES[k], n);
            for (size_t i = 0; i < res->n_items; i++) {
                const ds_compare_item *it = &res->items[i];
                if (it->kind != KINDS[k] || it->status != DS_COMPARE_PASS) continue;
                fputs("<li><code>", fp);
                ds_html_text(fp, it->path);
                fputs("</code>", fp);
                if (it->kind == DS_COMPARE_IMAGE && it->width_b)
                    fprintf(fp, " %dx%d%s", it->width_b, it->height_b,
                            it->message ? ", within tolerance" : ", identical");
                else if (it->kind == DS_COMPARE_TABLE && it->columns_b)
                    fprintf(fp, " %zu %s x %d", it->rows_b, plural(it->rows_b, "row", "rows"),
                            it->columns_b);
                else if (it->digest_new[0])
                    fputs(" (digest matches)", fp);
                fputs("</li>\n", fp);
            }
            fputs("</ul></details>\n", fp);
        }
        size_t nv = count_of(res, DS_COMPARE_VALUE, DS_COMPARE_PASS, 0);
        if (nv) {
            fprintf(fp,
                    "<details><summary>Numbers and strings, with their deltas (%zu)</summary>\n",
                    nv);
            values_table(fp, res, DS_COMPARE_PASS, 0);
            fputs("</details>\n", fp);
        }
    }
    if (res->skipped) {
        fprintf(fp, "<h2 id=\"ignored\">Ignored (%zu)</h2>\n<ul class=\"files\">\n", res->skipped);
        for (size_t i = 0; i < res->n_items; i++) {
            const ds_compare_item *it = &res->items[i];
            if (it->status != DS_COMPARE_SKIP) continue;
            fputs("<li><code>", fp);
            ds_html_text(fp, it->path);
            fputs("</code>: ", fp);
            ds_html_text(fp, it->tol.rule);
            fputs("</li>\n", fp);
        }
        fputs("</ul>\n", fp);
    }
    fprintf(fp,
            "<p><small>Written by drillscope %s. <a href=\"summary.json\">summary.json</a> "
            "and <a href=\"junit.xml\">junit.xml</a> hold the same results.</small></p>\n%s"
            "</body></html>\n",
            DRILLSCOPE_VERSION, CHECK_SCRIPT);
    return ds_afile_commit(&f, err);
}

int ds_compare_report_write(const ds_compare_options *o, const ds_compare_result *res,
                            const char *diff_dir, const char *command, ds_error *err) {
    int rc = ds_mkdir_p(diff_dir, err);
    if (rc != DS_OK) return rc;
    static const char *const SUBS[] = {"baseline", "new", "diff"};
    for (int k = 0; k < 3; k++) {
        char *p = path_in(diff_dir, ".", SUBS[k]);
        if (!p) return ds_error_set(err, DS_ERR_NOMEM, "out of memory");
        remove_images(p);
        rmdir(p);
        free(p);
    }
    rc = write_images(o, res, diff_dir, err);
    if (rc == DS_OK) rc = write_summary(o, res, diff_dir, err);
    if (rc == DS_OK) rc = write_junit(res, diff_dir, err);
    if (rc == DS_OK) rc = write_html(o, res, diff_dir, command, err);
    if (rc != DS_OK && rc != DS_ERR_NOMEM) err->code = rc = DS_ERR_IO;
    return rc;
}
