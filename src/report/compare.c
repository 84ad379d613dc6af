/* ds_compare: listing, pairing and comparing the files of two directories
 * (or one and a hash file), the baseline update and the digests. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "ds_compare.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ds_file.h"
#include "ds_json.h"
#include "ds_png.h"
#include "ds_csv_read.h"
#include "ds_json_parse.h"

/* ---- small helpers ---- */

static char *dup_str(const char *s) {
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static char *
str_printf(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) return NULL;
    char *s = malloc((size_t)n + 1);
    if (!s) return NULL;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

/* A growable string for JSON paths. */
typedef struct strbuf {
    char *s;
    size_t n, cap;
    int failed;
} strbuf;

static void sb_append(strbuf *b, const char *s, size_t len) {
    if (b->failed) return;
    if (b->n + len + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->n + len + 1) cap *= 2;
        char *p = realloc(b->s, cap);
        if (!p) {
            b->failed = 1;
            return;
        }
        b->s = p;
        b->cap = cap;
    }
    memcpy(b->s + b->n, s, len);
    b->n += len;
    b->s[b->n] = '\0';
}

static void sb_truncate(strbuf *b, size_t n) {
    if (!b->failed && n <= b->n) {
        b->n = n;
        b->s[n] = '\0';
    }
}

static int has_suffix(const char *s, const char *suffix) {
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

static ds_compare_kind kind_of(const char *rel) {
    if (has_suffix(rel, ".png")) return DS_COMPARE_IMAGE;
    if (has_suffix(rel, ".csv")) return DS_COMPARE_TABLE;
    return DS_COMPARE_FILE;
}

static char *join(const char *dir, const char *rel) { return str_printf("%s/%s", dir, rel); }

static int no_memory(ds_error *err) {
    return ds_error_set(err, DS_ERR_NOMEM, "compare: out of memory");
}

/* A compared file that cannot be read, or is too large, is bad input. */
static int as_input_error(int rc, ds_error *err) {
    if (rc != DS_ERR_IO && rc != DS_ERR_RANGE) return rc;
    if (err) err->code = DS_ERR_CONFIG;
    return DS_ERR_CONFIG;
}

/* ---- results ---- */

static ds_compare_item *add_item(ds_compare_result *res, ds_compare_kind kind, const char *path,
                                 const char *file) {
    if (res->n_items == res->cap_) {
        size_t cap = res->cap_ ? res->cap_ * 2 : 64;
        ds_compare_item *p = realloc(res->items, cap * sizeof *p);
        if (!p) return NULL;
        res->items = p;
        res->cap_ = cap;
    }
    ds_compare_item *it = &res->items[res->n_items];
    *it = (ds_compare_item){
        .kind = kind, .type_a = -1, .type_b = -1, .a = (double)NAN, .b = (double)NAN};
    it->image.x1 = -1;
    it->path = dup_str(path);
    it->file = dup_str(file);
    if (!it->path || !it->file) {
        free(it->path);
        free(it->file);
        return NULL;
    }
    res->n_items++;
    return it;
}

/* Sets the outcome; a NULL fmt leaves no message. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int
settle(ds_compare_item *it, ds_compare_status st, const char *fmt, ...) {
    it->status = st;
    free(it->message);
    it->message = NULL;
    if (!fmt) return DS_OK;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) return DS_ERR_NOMEM;
    it->message = malloc((size_t)n + 1);
    if (!it->message) return DS_ERR_NOMEM;
    va_start(ap, fmt);
    vsnprintf(it->message, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return DS_OK;
}

void ds_compare_result_free(ds_compare_result *res) {
    if (!res) return;
    for (size_t i = 0; i < res->n_items; i++) {
        ds_compare_item *it = &res->items[i];
        free(it->path);
        free(it->file);
        free(it->message);
        free(it->text_a);
        free(it->text_b);
        for (int k = 0; k < it->n_cell_diffs; k++) {
            free(it->cell_diffs[k].a);
            free(it->cell_diffs[k].b);
        }
        free(it->cell_diffs);
    }
    free(res->items);
    *res = (ds_compare_result){0};
}

/* ---- listing ---- */

/* Report trees are shallow (DIR/frames/NAME/frame_N.png). */
enum { MAX_DEPTH = 8 };

static int cmp_str(const void *a, const void *b) {
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int list_below(const char *root, const char *rel, int depth, int frames,
                      ds_compare_files *out, size_t *cap, ds_error *err) {
    char *dir = rel[0] ? join(root, rel) : dup_str(root);
    if (!dir) return no_memory(err);
    DIR *d = opendir(dir);
    if (!d) {
        int rc =
            ds_error_set(err, DS_ERR_IO, "%s: cannot read the directory: %s", dir, strerror(errno));
        free(dir);
        return rc;
    }
    int rc = DS_OK;
    struct dirent *e;
    while (rc == DS_OK && (e = readdir(d)) != NULL) {
        const char *name = e->d_name;
        if (name[0] == '.' || strstr(name, ".tmp-drillscope-")) continue; /* hidden, temporaries */
        if (depth == 0 && (strcmp(name, "parts") == 0 || strcmp(name, "thumbs") == 0 ||
                           (!frames && strcmp(name, "frames") == 0)))
            continue;
        char *sub = rel[0] ? str_printf("%s/%s", rel, name) : dup_str(name);
        char *full = sub ? join(root, sub) : NULL;
        if (!sub || !full) {
            free(sub);
            free(full);
            rc = no_memory(err);
            break;
        }
        struct stat lst, st;
        if (lstat(full, &lst) != 0) {
            rc = ds_error_set(err, DS_ERR_IO, "%s: %s", full, strerror(errno));
        } else if (S_ISDIR(lst.st_mode)) {
            /* a symbolic link to a directory is not followed: no cycles */
            if (depth + 1 < MAX_DEPTH) rc = list_below(root, sub, depth + 1, frames, out, cap, err);
        } else if ((has_suffix(name, ".png") || has_suffix(name, ".csv") ||
                    has_suffix(name, ".json")) &&
                   stat(full, &st) == 0 && S_ISREG(st.st_mode)) {
            if (out->n == *cap) {
                size_t c = *cap ? *cap * 2 : 64;
                char **p = realloc(out->paths, c * sizeof *p);
                if (!p)
                    rc = no_memory(err);
                else {
                    out->paths = p;
                    *cap = c;
                }
            }
            if (rc == DS_OK) {
                out->paths[out->n++] = sub;
                sub = NULL;
            }
        }
        free(sub);
        free(full);
    }
    closedir(d);
    free(dir);
    return rc;
}

int ds_compare_list(const char *dir, int frames, ds_compare_files *out, ds_error *err) {
    *out = (ds_compare_files){0};
    struct stat st;
    if (stat(dir, &st) != 0) return ds_error_set(err, DS_ERR_USAGE, "%s: no such directory", dir);
    if (!S_ISDIR(st.st_mode)) return ds_error_set(err, DS_ERR_USAGE, "%s: not a directory", dir);
    size_t cap = 0;
    int rc = list_below(dir, "", 0, frames, out, &cap, err);
    if (rc != DS_OK) {
        ds_compare_files_free(out);
        return rc;
    }
    if (out->n) qsort(out->paths, out->n, sizeof *out->paths, cmp_str);
    return DS_OK;
}

void ds_compare_files_free(ds_compare_files *f) {
    for (size_t i = 0; i < f->n; i++) free(f->paths[i]);
    free(f->paths);
    *f = (ds_compare_files){0};
}

/* ---- images ---- */

void ds_compare_image_stats_of(const unsigned char *a, const unsigned char *b, int width,
                               int height, ds_compare_image_stats *s) {
    *s = (ds_compare_image_stats){.x0 = width, .y0 = height, .x1 = -1, .y1 = -1};
    unsigned long long sum2 = 0; /* exact: at most 255^2 * 3 per pixel */
    for (int y = 0; y < height; y++) {
        const unsigned char *pa = a + (size_t)y * (size_t)width * 3;
        const unsigned char *pb = b + (size_t)y * (size_t)width * 3;
        if (memcmp(pa, pb, (size_t)width * 3) == 0) continue;
        for (int x = 0; x < width; x++) {
            int changed = 0;
            for (int c = 0; c < 3; c++) {
                int d = abs((int)pa[3 * x + c] - (int)pb[3 * x + c]);
                if (d) {
                    changed = 1;
                    sum2 += (unsigned long long)(d * d);
                    if (d > s->max_diff) s->max_diff = d;
                }
            }
            if (changed) {
                s->changed++;
                if (x < s->x0) s->x0 = x;
                if (x > s->x1) s->x1 = x;
                if (y < s->y0) s->y0 = y;
                if (y > s->y1) s->y1 = y;
            }
        }
    }
    double n = (double)width * (double)height * 3.0;
    s->rms = n > 0 ? sqrt((double)sum2 / n) : 0.0;
}

void ds_compare_diff_image(const unsigned char *baseline, const unsigned char *fresh, int width,
                           int height, unsigned char *out) {
    ds_compare_image_stats s;
    ds_compare_image_stats_of(baseline, fresh, width, height, &s);
    size_t n = (size_t)width * (size_t)height;
    for (size_t i = 0; i < n; i++) {
        const unsigned char *a = baseline + 3 * i, *b = fresh + 3 * i;
        int d = 0;
        for (int c = 0; c < 3; c++) {
            int dc = abs((int)a[c] - (int)b[c]);
            if (dc > d) d = dc;
        }
        /* the baseline faded to a light grey, so the red stands out */
        int grey = (299 * a[0] + 587 * a[1] + 114 * a[2]) / 1000;
        int faded = 255 - (255 - grey) / 4;
        if (d == 0) {
            out[3 * i] = out[3 * i + 1] = out[3 * i + 2] = (unsigned char)faded;
        } else {
            /* one level already shows at 40 % red; 40 levels and more are full red */
            int alpha = d >= 40 ? 256 : 100 + d * 156 / 40;
            out[3 * i] = (unsigned char)((faded * (256 - alpha) + 220 * alpha) >> 8);
            out[3 * i + 1] = (unsigned char)((faded * (256 - alpha)) >> 8);
            out[3 * i + 2] = (unsigned char)((faded * (256 - alpha) + 40 * alpha) >> 8);
        }
    }
    if (s.x1 < s.x0) return;
    /* a frame 6 px around the changed region: a single pixel is found at a glance */
    int x0 = s.x0 - 6 < 0 ? 0 : s.x0 - 6, y0 = s.y0 - 6 < 0 ? 0 : s.y0 - 6;
    int x1 = s.x1 + 6 >= width ? width - 1 : s.x1 + 6,
        y1 = s.y1 + 6 >= height ? height - 1 : s.y1 + 6;
    for (int t = 0; t < 2; t++) {
        for (int x = x0; x <= x1; x++)
            for (int k = 0; k < 2; k++) {
                int y = k ? y1 - t : y0 + t;
                if (y < 0 || y >= height) continue;
                unsigned char *p = out + 3 * ((size_t)y * (size_t)width + (size_t)x);
                p[0] = 30, p[1] = 90, p[2] = 230;
            }
        for (int y = y0; y <= y1; y++)
            for (int k = 0; k < 2; k++) {
                int x = k ? x1 - t : x0 + t;
                if (x < 0 || x >= width) continue;
                unsigned char *p = out + 3 * ((size_t)y * (size_t)width + (size_t)x);
                p[0] = 30, p[1] = 90, p[2] = 230;
            }
    }
}

/* Reads a PNG as bad input (DS_ERR_CONFIG) rather than as an output failure. */
static int read_png(const char *path, unsigned char **rgb, int *w, int *h, ds_error *err) {
    return as_input_error(ds_png_read(path, rgb, w, h, err), err);
}

static int compare_images(const char *base_dir, const char *new_dir, ds_compare_item *it,
                          ds_error *err) {
    char *pa = join(base_dir, it->file), *pb = join(new_dir, it->file);
    unsigned char *a = NULL, *b = NULL;
    int rc = pa && pb ? DS_OK : no_memory(err);
    if (rc == DS_OK) rc = read_png(pa, &a, &it->width_a, &it->height_a, err);
    if (rc == DS_OK) rc = read_png(pb, &b, &it->width_b, &it->height_b, err);
    if (rc == DS_OK) {
        if (it->width_a != it->width_b || it->height_a != it->height_b) {
            if (settle(it, DS_COMPARE_FAIL, "sizes differ: baseline %dx%d, new %dx%d", it->width_a,
                       it->height_a, it->width_b, it->height_b) != DS_OK)
                rc = no_memory(err);
        } else {
            ds_compare_image_stats_of(a, b, it->width_a, it->height_a, &it->image);
            const ds_compare_image_stats *s = &it->image;
            double share = 100.0 * (double)s->changed / ((double)it->width_a * it->height_a);
            if (s->changed == 0)
                rc = settle(it, DS_COMPARE_PASS, NULL);
            else
                rc = settle(it, s->rms > it->tol.image_rms ? DS_COMPARE_FAIL : DS_COMPARE_PASS,
                            "%sRMS %.4g (limit %g), largest difference %d, %lld pixel%s changed "
                            "(%.3g %%) in x %d-%d, y %d-%d",
                            s->rms > it->tol.image_rms ? "" : "within tolerance: ", s->rms,
                            it->tol.image_rms, s->max_diff, s->changed, s->changed == 1 ? "" : "s",
                            share, s->x0, s->x1, s->y0, s->y1);
            if (rc != DS_OK) rc = no_memory(err);
        }
    }
    free(a);
    free(b);
    free(pa);
    free(pb);
    return rc;
}

/* ---- tables ---- */

static int keep_cell_diff(ds_compare_item *it, size_t row, int line, int col, const ds_csv_cell *a,
                          const ds_csv_cell *b) {
    if (it->n_cell_diffs == DS_COMPARE_CELL_DIFFS) return DS_OK;
    if (!it->cell_diffs) {
        it->cell_diffs = calloc(DS_COMPARE_CELL_DIFFS, sizeof *it->cell_diffs);
        if (!it->cell_diffs) return DS_ERR_NOMEM;
    }
    ds_compare_cell_diff *d = &it->cell_diffs[it->n_cell_diffs];
    d->row = row;
    d->line = line;
    d->column = col;
    d->a = dup_str(a->text);
    d->b = dup_str(b->text);
    d->delta =
        a->kind == DS_CSV_NUMBER && b->kind == DS_CSV_NUMBER ? b->number - a->number : (double)NAN;
    if (!d->a || !d->b) return DS_ERR_NOMEM;
    it->n_cell_diffs++;
    return DS_OK;
}

static int cells_agree(const ds_csv_cell *a, const ds_csv_cell *b, const ds_compare_tol *tol) {
    if (a->kind != b->kind) return 0;
    if (a->kind == DS_CSV_NUMBER) return ds_compare_rules_numbers_agree(a->number, b->number, tol);
    return strcmp(a->text, b->text) == 0;
}

static int compare_tables(const char *base_dir, const char *new_dir, const ds_compare_rules *rules,
                          ds_compare_item *it, ds_error *err) {
    char *pa = join(base_dir, it->file), *pb = join(new_dir, it->file);
    ds_csv_table *a = NULL, *b = NULL;
    ds_compare_tol *col_tol = NULL;
    int rc = pa && pb ? DS_OK : no_memory(err);
    if (rc == DS_OK) rc = ds_csv_read_load(pa, DS_COMPARE_MAX_TEXT_BYTES, &a, err);
    if (rc == DS_OK) rc = ds_csv_read_load(pb, DS_COMPARE_MAX_TEXT_BYTES, &b, err);
    rc = as_input_error(rc, err);
    if (rc == DS_OK) {
        it->columns_a = a->columns;
        it->columns_b = b->columns;
        it->rows_a = a->rows;
        it->rows_b = b->rows;
        col_tol = malloc((size_t)a->columns * sizeof *col_tol);
        if (!col_tol) rc = no_memory(err);
    }
    if (rc != DS_OK) goto done;
    /* the shape and the header, then every cell of the common part */
    char shape[256] = "";
    int header_differs = -1;
    int common_cols = a->columns < b->columns ? a->columns : b->columns;
    for (int c = 0; c < common_cols && header_differs < 0; c++)
        if (strcmp(a->header[c], b->header[c]) != 0) header_differs = c;
    if (a->columns != b->columns)
        snprintf(shape, sizeof shape, "columns: baseline %d, new %d; ", a->columns, b->columns);
    else if (header_differs >= 0)
        snprintf(shape, sizeof shape, "column %d is '%.40s' in the baseline, '%.40s' in new; ",
                 header_differs + 1, a->header[header_differs], b->header[header_differs]);
    if (a->rows != b->rows)
        snprintf(shape + strlen(shape), sizeof shape - strlen(shape),
                 "rows: baseline %zu, new %zu; ", a->rows, b->rows);
    for (int c = 0; c < a->columns; c++) {
        char *colpath = str_printf("%s:%s", it->file, a->header[c]);
        if (!colpath) {
            rc = no_memory(err);
            goto done;
        }
        col_tol[c] = ds_compare_rules_lookup(rules, colpath, it->file);
        free(colpath);
    }
    size_t rows = a->rows < b->rows ? a->rows : b->rows;
    size_t worst_row = 0;
    int worst_col = -1;
    for (size_t r = 0; r < rows; r++)
        for (int c = 0; c < common_cols; c++) {
            if (col_tol[c].ignore) continue;
            const ds_csv_cell *ca = ds_csv_read_cell(a, r, c), *cb = ds_csv_read_cell(b, r, c);
            it->cells++;
            if (ca->kind == DS_CSV_NUMBER && cb->kind == DS_CSV_NUMBER) {
                double d = fabs(cb->number - ca->number);
                if (d > it->max_delta) {
                    it->max_delta = d;
                    worst_row = r;
                    worst_col = c;
                }
            }
            if (cells_agree(ca, cb, &col_tol[c])) continue;
            it->cells_differ++;
            if (keep_cell_diff(it, r, a->row_line[r], c, ca, cb) != DS_OK) {
                rc = no_memory(err);
                goto done;
            }
        }
    if (shape[0] || it->cells_differ) {
        char cells[256] = "";
        if (it->cells_differ) {
            const ds_compare_cell_diff *f = &it->cell_diffs[0];
            snprintf(cells, sizeof cells,
                     "%zu of %zu cells differ, the first at line %d, column "
                     "'%.40s' (%.24s -> %.24s)",
                     it->cells_differ, it->cells, f->line, a->header[f->column], f->a, f->b);
        }
        size_t n = strlen(shape);
        if (!cells[0] && n >= 2) shape[n - 2] = '\0'; /* drop the last "; " */
        rc = settle(it, DS_COMPARE_FAIL, "%s%s", shape, cells);
    } else if (it->max_delta > 0) {
        rc = settle(it, DS_COMPARE_PASS,
                    "within tolerance: largest difference %.3g at line %d, column '%.40s'",
                    it->max_delta, a->row_line[worst_row], a->header[worst_col]);
    } else {
        rc = settle(it, DS_COMPARE_PASS, NULL);
    }
    if (rc != DS_OK) rc = no_memory(err);
done:
    free(col_tol);
    ds_csv_read_free(a);
    ds_csv_read_free(b);
    free(pa);
    free(pb);
    return rc;
}

/* ---- JSON values ---- */

/* A short JSON rendering of v (strings quoted, containers summarised). */
static char *value_text(const ds_jdoc_value *v) {
    switch (v->type) {
    case DS_JDOC_NULL: return dup_str("null");
    case DS_JDOC_BOOL: return dup_str(v->boolean ? "true" : "false");
    case DS_JDOC_NUMBER: return str_printf("%.17g", v->number);
    case DS_JDOC_ARRAY:
        return str_printf("[...] (%zu item%s)", v->length, v->length == 1 ? "" : "s");
    case DS_JDOC_OBJECT:
        return str_printf("{...} (%zu member%s)", v->length, v->length == 1 ? "" : "s");
    case DS_JDOC_STRING: {
        char *buf = NULL;
        size_t len = 0;
        FILE *fp = open_memstream(&buf, &len);
        if (!fp) return NULL;
        ds_json_write_string(fp, v->string);
        if (fclose(fp) != 0) {
            free(buf);
            return NULL;
        }
        return buf;
    }
    }
    return NULL;
}

typedef struct json_walk {
    ds_compare_result *res;
    const ds_compare_rules *rules;
    const char *file;
    strbuf path;
    ds_error *err;
} json_walk;

static int add_value(json_walk *w, const ds_jdoc_value *a, const ds_jdoc_value *b,
                     ds_compare_item **out) {
    ds_compare_item *it = add_item(w->res, DS_COMPARE_VALUE, w->path.s, w->file);
    if (!it) return no_memory(w->err);
    it->tol = ds_compare_rules_lookup(w->rules, w->path.s, w->file);
    if (a) {
        it->type_a = (int)a->type;
        it->text_a = value_text(a);
        if (a->type == DS_JDOC_NUMBER) it->a = a->number;
        if (!it->text_a) return no_memory(w->err);
    }
    if (b) {
        it->type_b = (int)b->type;
        it->text_b = value_text(b);
        if (b->type == DS_JDOC_NUMBER) it->b = b->number;
        if (!it->text_b) return no_memory(w->err);
    }
    it->presence = a && b ? DS_COMPARE_BOTH : a ? DS_COMPARE_ONLY_BASELINE : DS_COMPARE_ONLY_NEW;
    *out = it;
    return DS_OK;
}

static int leaf(json_walk *w, const ds_jdoc_value *a, const ds_jdoc_value *b) {
    ds_compare_item *it = NULL;
    int rc = add_value(w, a, b, &it);
    if (rc != DS_OK) return rc;
    if (it->tol.ignore)
        rc = settle(it, DS_COMPARE_SKIP, "ignored (%s)", it->tol.rule);
    else if (!b)
        rc = settle(it, DS_COMPARE_FAIL, "missing in new");
    else if (!a)
        rc = settle(it, DS_COMPARE_FAIL, "not in the baseline");
    else if (a->type != b->type)
        rc = settle(it, DS_COMPARE_FAIL, "%s in the baseline, %s in new",
                    ds_jdoc_type_name(a->type), ds_jdoc_type_name(b->type));
    else if (a->type == DS_JDOC_NUMBER) {
        double d = b->number - a->number;
        if (d == 0)
            rc = settle(it, DS_COMPARE_PASS, NULL);
        else if (ds_compare_rules_numbers_agree(a->number, b->number, &it->tol))
            rc = settle(it, DS_COMPARE_PASS, "within tolerance: %+.3g", d);
        else
            rc = settle(it, DS_COMPARE_FAIL, "%.10g -> %.10g (%+.3g; allowed %.3g)", a->number,
                        b->number, d, it->tol.atol + it->tol.rtol * fabs(a->number));
    } else if (strcmp(it->text_a, it->text_b) == 0 &&
               (a->type != DS_JDOC_STRING ||
                (a->length == b->length && memcmp(a->string, b->string, a->length) == 0)))
        rc = settle(it, DS_COMPARE_PASS, NULL);
    else if (a->type == DS_JDOC_STRING)
        rc = settle(it, DS_COMPARE_FAIL, "the strings differ");
    else
        rc = settle(it, DS_COMPARE_FAIL, "%s -> %s", it->text_a, it->text_b);
    return rc == DS_OK ? DS_OK : no_memory(w->err);
}

static int walk(json_walk *w, const ds_jdoc_value *a, const ds_jdoc_value *b);

static int walk_member(json_walk *w, const char *key, size_t key_len, size_t index, int is_index,
                       const ds_jdoc_value *a, const ds_jdoc_value *b) {
    size_t mark = w->path.n;
    if (is_index) {
        char idx[32];
        int n = snprintf(idx, sizeof idx, "[%zu]", index);
        sb_append(&w->path, idx, (size_t)n);
    } else {
        if (w->path.s[w->path.n - 1] != ':') sb_append(&w->path, ".", 1);
        sb_append(&w->path, key, key_len);
    }
    if (w->path.failed) return no_memory(w->err);
    int rc = walk(w, a, b);
    sb_truncate(&w->path, mark);
    return rc;
}

static int walk(json_walk *w, const ds_jdoc_value *a, const ds_jdoc_value *b) {
    /* a rule may ignore a whole object or array at once */
    if (ds_compare_rules_lookup(w->rules, w->path.s, NULL).ignore || !a || !b ||
        a->type != b->type || (a->type != DS_JDOC_OBJECT && a->type != DS_JDOC_ARRAY))
        return leaf(w, a, b);
    int rc = DS_OK;
    if (a->type == DS_JDOC_ARRAY) {
        size_t n = a->length > b->length ? a->length : b->length;
        for (size_t i = 0; i < n && rc == DS_OK; i++)
            rc = walk_member(w, NULL, 0, i, 1, i < a->length ? &a->items[i] : NULL,
                             i < b->length ? &b->items[i] : NULL);
        return rc;
    }
    for (size_t i = 0; i < a->length && rc == DS_OK; i++) {
        const ds_jdoc_value *k = &a->keys[i];
        const ds_jdoc_value *mb = NULL;
        /* the same place first: the usual case, which keeps big objects linear */
        if (i < b->length && b->keys[i].length == k->length &&
            memcmp(b->keys[i].string, k->string, k->length) == 0)
            mb = &b->items[i];
        for (size_t j = 0; j < b->length && !mb; j++)
            if (b->keys[j].length == k->length &&
                memcmp(b->keys[j].string, k->string, k->length) == 0)
                mb = &b->items[j];
        rc = walk_member(w, k->string, k->length, 0, 0, &a->items[i], mb);
    }
    for (size_t j = 0; j < b->length && rc == DS_OK; j++) {
        const ds_jdoc_value *k = &b->keys[j];
        int found = j < a->length && a->keys[j].length == k->length &&
                    memcmp(a->keys[j].string, k->string, k->length) == 0;
        for (size_t i = 0; i < a->length && !found; i++)
            found = a->keys[i].length == k->length &&
                    memcmp(a->keys[i].string, k->string, k->length) == 0;
        if (!found) rc = walk_member(w, k->string, k->length, 0, 0, NULL, &b->items[j]);
    }
    return rc;
}

static int load_json(const char *dir, const char *rel, ds_jdoc **doc, ds_error *err) {
    char *p = join(dir, rel);
    if (!p) return no_memory(err);
    int rc = ds_jdoc_load(p, DS_COMPARE_MAX_TEXT_BYTES, 0, doc, err);
    free(p);
    return as_input_error(rc, err);
}

static int compare_json(const char *base_dir, const char *new_dir, const ds_compare_rules *rules,
                        const char *rel, ds_compare_result *res, ds_error *err) {
    ds_jdoc *a = NULL, *b = NULL;
    int rc = load_json(base_dir, rel, &a, err);
    if (rc == DS_OK) rc = load_json(new_dir, rel, &b, err);
    if (rc == DS_OK) {
        json_walk w = {.res = res, .rules = rules, .file = rel, .err = err};
        sb_append(&w.path, rel, strlen(rel));
        sb_append(&w.path, ":", 1);
        rc = w.path.failed ? no_memory(err) : walk(&w, a->root, b->root);
        free(w.path.s);
    }
    ds_jdoc_free(a);
    ds_jdoc_free(b);
    return rc;
}

/* ---- digests ---- */

static void hash_str(ds_sha256 *s, const char *tag, const char *p, size_t n) {
    char head[40];
    int k = snprintf(head, sizeof head, "%s%zu:", tag, n);
    ds_sha256_update(s, head, (size_t)k);
    ds_sha256_update(s, p, n);
}

/* An unambiguous serialisation of the values compare compares: tags,
 * lengths and %.17g numbers, members in document order. */
static int hash_value(ds_sha256 *s, json_walk *w, const ds_jdoc_value *v) {
    char buf[40];
    int k;
    switch (v->type) {
    case DS_JDOC_NULL: ds_sha256_update(s, "z;", 2); return DS_OK;
    case DS_JDOC_BOOL: ds_sha256_update(s, v->boolean ? "t;" : "f;", 2); return DS_OK;
    case DS_JDOC_NUMBER:
        k = snprintf(buf, sizeof buf, "n%.17g;", v->number);
        ds_sha256_update(s, buf, (size_t)k);
        return DS_OK;
    case DS_JDOC_STRING: hash_str(s, "s", v->string, v->length); return DS_OK;
    case DS_JDOC_ARRAY:
    case DS_JDOC_OBJECT: break;
    }
    int object = v->type == DS_JDOC_OBJECT;
    ds_sha256_update(s, object ? "{" : "[", 1);
    for (size_t i = 0; i < v->length; i++) {
        size_t mark = w->path.n;
        if (object) {
            if (w->path.s[w->path.n - 1] != ':') sb_append(&w->path, ".", 1);
            sb_append(&w->path, v->keys[i].string, v->keys[i].length);
        } else {
            k = snprintf(buf, sizeof buf, "[%zu]", i);
            sb_append(&w->path, buf, (size_t)k);
        }
        if (w->path.failed) return no_memory(w->err);
        if (!ds_compare_rules_lookup(w->rules, w->path.s, NULL).ignore) {
            if (object) hash_str(s, "k", v->keys[i].string, v->keys[i].length);
            int rc = hash_value(s, w, &v->items[i]);
            if (rc != DS_OK) return rc;
        }
        sb_truncate(&w->path, mark);
    }
    ds_sha256_update(s, object ? "}" : "]", 1);
    return DS_OK;
}

int ds_compare_digest(const char *dir, const char *rel, const ds_compare_rules *rules,
                      char hex[DS_SHA256_HEX], ds_error *err) {
    unsigned char d[DS_SHA256_BYTES];
    ds_sha256 s;
    ds_sha256_init(&s);
    int rc = DS_OK;
    ds_compare_kind kind = kind_of(rel);
    if (kind == DS_COMPARE_IMAGE) {
        char *p = join(dir, rel);
        unsigned char *rgb = NULL;
        int w = 0, h = 0;
        rc = p ? read_png(p, &rgb, &w, &h, err) : no_memory(err);
        if (rc == DS_OK) {
            char head[64];
            int k = snprintf(head, sizeof head, "RGB8 %d %d\n", w, h);
            ds_sha256_update(&s, head, (size_t)k);
            ds_sha256_update(&s, rgb, (size_t)w * (size_t)h * 3);
        }
        free(rgb);
        free(p);
    } else if (kind == DS_COMPARE_TABLE) {
        char *p = join(dir, rel), *text = NULL;
        size_t len = 0;
        rc = p ? ds_file_read(p, DS_COMPARE_MAX_TEXT_BYTES, &text, &len, err) : no_memory(err);
        rc = as_input_error(rc, err);
        if (rc == DS_OK) ds_sha256_update(&s, text, len);
        free(text);
        free(p);
    } else {
        ds_jdoc *doc = NULL;
        rc = load_json(dir, rel, &doc, err);
        if (rc == DS_OK) {
            json_walk w = {.rules = rules, .file = rel, .err = err};
            sb_append(&w.path, rel, strlen(rel));
            sb_append(&w.path, ":", 1);
            rc = w.path.failed ? no_memory(err) : hash_value(&s, &w, doc->root);
            free(w.path.s);
        }
        ds_jdoc_free(doc);
    }
    if (rc != DS_OK) return rc;
    ds_sha256_final(&s, d);
    ds_sha256_hex(d, hex);
    return DS_OK;
}

/* ---- one file, both sides ---- */

static int compare_pair(const ds_compare_options *o, const char *rel, ds_compare_result *res,
                        ds_compare_item **file_item, ds_error *err) {
    *file_item = NULL;
    ds_compare_kind kind = kind_of(rel);
    if (kind == DS_COMPARE_FILE)
        return compare_json(o->baseline, o->new_dir, o->rules, rel, res, err);
    ds_compare_item *it = add_item(res, kind, rel, rel);
    if (!it) return no_memory(err);
    it->tol = ds_compare_rules_lookup(o->rules, rel, NULL);
    *file_item = it;
    if (kind == DS_COMPARE_IMAGE) return compare_images(o->baseline, o->new_dir, it, err);
    return compare_tables(o->baseline, o->new_dir, o->rules, it, err);
}

static int one_side(ds_compare_result *res, const ds_compare_rules *rules, const char *rel,
                    ds_compare_presence presence, const char *why, ds_error *err) {
    ds_compare_item *it = add_item(res, kind_of(rel), rel, rel);
    if (!it) return no_memory(err);
    it->presence = presence;
    it->tol = ds_compare_rules_lookup(rules, rel, NULL);
    int rc = it->tol.ignore ? settle(it, DS_COMPARE_SKIP, "ignored (%s)", it->tol.rule)
                            : settle(it, DS_COMPARE_FAIL, "%s", why);
    return rc == DS_OK ? DS_OK : no_memory(err);
}

static int ignored_file(ds_compare_result *res, const ds_compare_rules *rules, const char *rel,
                        ds_error *err) {
    ds_compare_tol t = ds_compare_rules_lookup(rules, rel, NULL);
    if (!t.ignore) return 0;
    ds_compare_item *it = add_item(res, kind_of(rel), rel, rel);
    if (!it) return no_memory(err);
    it->tol = t;
    return settle(it, DS_COMPARE_SKIP, "ignored (%s)", t.rule) == DS_OK ? 1 : no_memory(err);
}

/* ---- hash files ---- */

typedef struct digest_entry {
    const char *path;
    const char *hex;
} digest_entry;

static int cmp_entry(const void *a, const void *b) {
    return strcmp(((const digest_entry *)a)->path, ((const digest_entry *)b)->path);
}

static int is_hex64(const char *s, size_t n) {
    if (n != 64) return 0;
    for (size_t i = 0; i < n; i++)
        if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f'))) return 0;
    return 1;
}

static int load_hashes(const char *path, ds_jdoc **doc, digest_entry **entries, size_t *n,
                       ds_error *err) {
    *entries = NULL;
    *n = 0;
    int rc = as_input_error(ds_jdoc_load(path, 16 << 20, 4, doc, err), err);
    if (rc != DS_OK) return rc;
    const ds_jdoc_value *r = (*doc)->root;
    if (r->type != DS_JDOC_OBJECT)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d:%d: expected an object of \"path\": \"SHA-256 in hex\", found "
                            "%s",
                            path, r->line, r->column, ds_jdoc_type_name(r->type));
    *entries = malloc((r->length ? r->length : 1) * sizeof **entries);
    if (!*entries) return no_memory(err);
    for (size_t i = 0; i < r->length; i++) {
        const ds_jdoc_value *k = &r->keys[i], *v = &r->items[i];
        char name[84];
        size_t m = 0;
        for (; k->string[m] && m < 80; m++)
            name[m] = (unsigned char)k->string[m] < 0x20 ? '?' : k->string[m];
        name[m] = '\0';
        if (v->type != DS_JDOC_STRING || !is_hex64(v->string, v->length))
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d:%d: the digest of \"%s\" must be 64 lower-case "
                                "hexadecimal digits",
                                path, v->line, v->column, name);
        if (k->length == 0 || strlen(k->string) != k->length || k->string[0] == '/' ||
            strstr(k->string, "..") || strcspn(k->string, "\n\r\t") != k->length)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d:%d: \"%s\" is not a relative path inside the directory",
                                path, k->line, k->column, name);
        (*entries)[i] = (digest_entry){k->string, v->string};
    }
    *n = r->length;
    if (*n) qsort(*entries, *n, sizeof **entries, cmp_entry);
    return DS_OK;
}

static int file_exists(const char *dir, const char *rel) {
    char *p = join(dir, rel);
    struct stat st;
    int ok = p && stat(p, &st) == 0 && S_ISREG(st.st_mode);
    free(p);
    return ok;
}

/* NEW against a hash file; a baseline, when given, explains a mismatch. */
static int run_hashes(const ds_compare_options *o, const ds_compare_files *fresh,
                      ds_compare_result *res, ds_error *err) {
    ds_jdoc *doc = NULL;
    digest_entry *entries = NULL;
    size_t n = 0;
    int rc = load_hashes(o->hashes, &doc, &entries, &n, err);
    size_t i = 0, j = 0;
    while (rc == DS_OK && (i < n || j < fresh->n)) {
        int c = i >= n ? 1 : j >= fresh->n ? -1 : strcmp(entries[i].path, fresh->paths[j]);
        if (c < 0) {
            rc = one_side(res, o->rules, entries[i].path, DS_COMPARE_ONLY_BASELINE,
                          "listed in the hash file, missing in new", err);
            i++;
            continue;
        }
        const char *rel = fresh->paths[j];
        if (c > 0) {
            rc = one_side(res, o->rules, rel, DS_COMPARE_ONLY_NEW, "not in the hash file", err);
            j++;
            continue;
        }
        i++, j++;
        int ig = ignored_file(res, o->rules, rel, err);
        if (ig) {
            rc = ig < 0 ? ig : DS_OK;
            continue;
        }
        char hex[DS_SHA256_HEX];
        rc = ds_compare_digest(o->new_dir, rel, o->rules, hex, err);
        if (rc != DS_OK) break;
        const char *expected = entries[i - 1].hex;
        int match = strcmp(hex, expected) == 0;
        size_t first = res->n_items;
        ds_compare_item *fi = NULL;
        int with_baseline = !match && o->baseline && file_exists(o->baseline, rel);
        char base_hex[DS_SHA256_HEX] = "";
        if (with_baseline) {
            rc = ds_compare_digest(o->baseline, rel, o->rules, base_hex, err);
            if (rc == DS_OK) rc = compare_pair(o, rel, res, &fi, err);
            if (rc != DS_OK) break;
        }
        if (!fi) {
            /* JSON files (and files without a baseline) get an item of their own */
            fi = add_item(res, kind_of(rel), rel, rel);
            if (!fi) {
                rc = no_memory(err);
                break;
            }
            fi->tol = ds_compare_rules_lookup(o->rules, rel, NULL);
            /* it stands before the values it explains */
            if (res->n_items - 1 > first) {
                ds_compare_item t = res->items[res->n_items - 1];
                memmove(&res->items[first + 1], &res->items[first],
                        (res->n_items - 1 - first) * sizeof t);
                res->items[first] = t;
                fi = &res->items[first];
            }
        }
        snprintf(fi->digest_expected, sizeof fi->digest_expected, "%s", expected);
        snprintf(fi->digest_new, sizeof fi->digest_new, "%s", hex);
        fi->compared_with_baseline = with_baseline;
        if (match) {
            rc = settle(fi, DS_COMPARE_PASS, NULL);
        } else {
            char detail[600] = "";
            size_t values_failed = 0;
            for (size_t k = first; k < res->n_items; k++)
                values_failed += res->items[k].kind == DS_COMPARE_VALUE &&
                                 res->items[k].status == DS_COMPARE_FAIL;
            if (with_baseline && fi->kind == DS_COMPARE_FILE)
                snprintf(detail, sizeof detail, "; against the baseline: %zu value%s differ%s",
                         values_failed, values_failed == 1 ? "" : "s",
                         values_failed == 1 ? "s" : "");
            else if (with_baseline && fi->message)
                snprintf(detail, sizeof detail, "; against the baseline: %.500s", fi->message);
            else if (with_baseline)
                snprintf(detail, sizeof detail, "; identical to the baseline");
            rc = settle(fi, DS_COMPARE_FAIL,
                        "digest %.12s... differs from the hash file's %.12s...%s%s", hex, expected,
                        detail,
                        with_baseline && strcmp(base_hex, expected) != 0
                            ? " (the baseline's copy does not match the hash file either: it is "
                              "older than the hash file)"
                            : "");
        }
        if (rc != DS_OK) rc = no_memory(err);
    }
    free(entries);
    ds_jdoc_free(doc);
    return rc;
}

/* ---- the comparison ---- */

static void count(ds_compare_result *res) {
    res->passed = res->failed = res->skipped = 0;
    for (size_t i = 0; i < res->n_items; i++) {
        ds_compare_status s = res->items[i].status;
        if (s == DS_COMPARE_PASS)
            res->passed++;
        else if (s == DS_COMPARE_FAIL)
            res->failed++;
        else
            res->skipped++;
    }
}

int ds_compare_run(const ds_compare_options *o, ds_compare_result *res, ds_error *err) {
    *res = (ds_compare_result){0};
    ds_compare_files base = {0}, fresh = {0};
    int rc = ds_compare_list(o->new_dir, o->frames, &fresh, err);
    if (rc == DS_OK && o->baseline && !o->hashes)
        rc = ds_compare_list(o->baseline, o->frames, &base, err);
    if (rc == DS_OK && o->baseline && o->hashes) {
        struct stat st;
        if (stat(o->baseline, &st) != 0 || !S_ISDIR(st.st_mode))
            rc = ds_error_set(err, DS_ERR_USAGE, "%s: no such directory", o->baseline);
    }
    if (rc == DS_OK && o->hashes) {
        rc = run_hashes(o, &fresh, res, err);
    } else if (rc == DS_OK) {
        size_t i = 0, j = 0;
        while (rc == DS_OK && (i < base.n || j < fresh.n)) {
            int c = i >= base.n ? 1 : j >= fresh.n ? -1 : strcmp(base.paths[i], fresh.paths[j]);
            if (c < 0) {
                rc = one_side(res, o->rules, base.paths[i++], DS_COMPARE_ONLY_BASELINE,
                              "missing in new", err);
            } else if (c > 0) {
                rc = one_side(res, o->rules, fresh.paths[j++], DS_COMPARE_ONLY_NEW,
                              "not in the baseline", err);
            } else {
                const char *rel = base.paths[i];
                i++, j++;
                int ig = ignored_file(res, o->rules, rel, err);
                if (ig < 0) rc = ig;
                if (ig) continue;
                ds_compare_item *fi;
                rc = compare_pair(o, rel, res, &fi, err);
            }
        }
    }
    ds_compare_files_free(&base);
    ds_compare_files_free(&fresh);
    count(res);
    return rc;
}

/* ---- hash file, update ---- */

int ds_compare_write_hashes(const ds_compare_options *o, const char *path, size_t *count_out,
                            ds_error *err) {
    *count_out = 0;
    ds_compare_files fresh;
    int rc = ds_compare_list(o->new_dir, o->frames, &fresh, err);
    if (rc != DS_OK) return rc;
    char(*hex)[DS_SHA256_HEX] = calloc(fresh.n ? fresh.n : 1, sizeof *hex);
    if (!hex) rc = no_memory(err);
    /* every digest first: a bad file leaves the old hash file in place */
    for (size_t i = 0; rc == DS_OK && i < fresh.n; i++)
        if (!ds_compare_rules_lookup(o->rules, fresh.paths[i], NULL).ignore)
            rc = ds_compare_digest(o->new_dir, fresh.paths[i], o->rules, hex[i], err);
    ds_afile f;
    if (rc == DS_OK) rc = ds_afile_open(&f, path, err);
    if (rc == DS_OK) {
        ds_json j;
        ds_json_init(&j, f.fp);
        ds_json_begin_object(&j, NULL);
        for (size_t i = 0; i < fresh.n; i++)
            if (hex[i][0]) {
                ds_json_string(&j, fresh.paths[i], hex[i]);
                (*count_out)++;
            }
        ds_json_end_object(&j);
        rc = ds_afile_commit(&f, err);
    }
    free(hex);
    ds_compare_files_free(&fresh);
    return rc;
}

static int same_bytes(const char *a, const char *b) {
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    char ba[65536], bb[65536];
    while (same) {
        size_t na = fread(ba, 1, sizeof ba, fa), nb = fread(bb, 1, sizeof bb, fb);
        if (na != nb || memcmp(ba, bb, na) != 0) same = 0;
        if (na < sizeof ba) break;
    }
    if (same && (ferror(fa) || ferror(fb))) same = 0;
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

int ds_compare_copy_file(const char *src, const char *dst, ds_error *err) {
    FILE *in = fopen(src, "rb");
    if (!in) return ds_error_set(err, DS_ERR_IO, "%s: cannot read: %s", src, strerror(errno));
    ds_afile f;
    int rc = ds_afile_open(&f, dst, err);
    if (rc != DS_OK) {
        fclose(in);
        return rc;
    }
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, f.fp) != n) break;
    if (ferror(in)) {
        fclose(in);
        ds_afile_abort(&f);
        return ds_error_set(err, DS_ERR_IO, "%s: read error", src);
    }
    fclose(in);
    return ds_afile_commit(&f, err);
}

/* mkdir -p of the directory part of path. */
static int make_parent(const char *path, ds_error *err) {
    char *d = dup_str(path);
    if (!d) return no_memory(err);
    char *slash = strrchr(d, '/');
    int rc = DS_OK;
    if (slash && slash != d) {
        *slash = '\0';
        rc = ds_mkdir_p(d, err);
    }
    free(d);
    return rc;
}

/* Checks that compare can read dir/rel (nothing is copied from a bad NEW). */
static int check_readable(const char *dir, const char *rel, const ds_compare_rules *rules,
                          ds_error *err) {
    if (kind_of(rel) == DS_COMPARE_TABLE) {
        char *p = join(dir, rel);
        ds_csv_table *t = NULL;
        int rc = p ? ds_csv_read_load(p, DS_COMPARE_MAX_TEXT_BYTES, &t, err) : no_memory(err);
        rc = as_input_error(rc, err);
        ds_csv_read_free(t);
        free(p);
        return rc;
    }
    char hex[DS_SHA256_HEX];
    return ds_compare_digest(dir, rel, rules, hex, err); /* decodes PNGs, parses JSON */
}

int ds_compare_update(const ds_compare_options *o, ds_compare_update_stats *st, ds_error *err) {
    *st = (ds_compare_update_stats){0};
    ds_compare_files fresh = {0}, base = {0};
    int rc = ds_compare_list(o->new_dir, o->frames, &fresh, err);
    for (size_t i = 0; rc == DS_OK && i < fresh.n; i++)
        if (!ds_compare_rules_lookup(o->rules, fresh.paths[i], NULL).ignore)
            rc = check_readable(o->new_dir, fresh.paths[i], o->rules, err);
    if (rc == DS_OK) {
        rc = ds_mkdir_p(o->baseline, err);
        if (rc == DS_ERR_IO) err->code = rc = DS_ERR_USAGE;
    }
    if (rc == DS_OK) rc = ds_compare_list(o->baseline, o->frames, &base, err);
    for (size_t i = 0; rc == DS_OK && i < fresh.n; i++) {
        const char *rel = fresh.paths[i];
        if (ds_compare_rules_lookup(o->rules, rel, NULL).ignore) continue;
        char *src = join(o->new_dir, rel), *dst = join(o->baseline, rel);
        if (!src || !dst)
            rc = no_memory(err);
        else if (same_bytes(src, dst))
            st->unchanged++;
        else {
            rc = make_parent(dst, err);
            if (rc == DS_OK) rc = ds_compare_copy_file(src, dst, err);
            if (rc == DS_OK) st->copied++;
        }
        free(src);
        free(dst);
    }
    /* the baseline's files that NEW no longer has (both lists are sorted) */
    for (size_t i = 0, j = 0; rc == DS_OK && i < base.n; i++) {
        while (j < fresh.n && strcmp(fresh.paths[j], base.paths[i]) < 0) j++;
        int kept = (j < fresh.n && strcmp(fresh.paths[j], base.paths[i]) == 0) ||
                   ds_compare_rules_lookup(o->rules, base.paths[i], NULL).ignore;
        if (kept) continue;
        char *p = join(o->baseline, base.paths[i]);
        if (!p)
            rc = no_memory(err);
        else if (remove(p) != 0)
            rc = ds_error_set(err, DS_ERR_IO, "%s: cannot remove: %s", p, strerror(errno));
        else {
            st->removed++;
            /* empty directories left behind go too, up to the baseline itself */
            char *slash;
            while ((slash = strrchr(p, '/')) != NULL && (size_t)(slash - p) > strlen(o->baseline)) {
                *slash = '\0';
                if (rmdir(p) != 0) break;
            }
        }
        free(p);
    }
    ds_compare_files_free(&fresh);
    ds_compare_files_free(&base);
    return rc;
}

/* ---- where the output may go ---- */

/* The symlink-free form of the absolute path full, which need not exist
 * yet: its longest existing prefix resolved, the rest appended by hand. */
static char *resolve(const char *full) {
    char resolved[PATH_MAX];
    if (realpath(full, resolved)) return dup_str(resolved);
    char *copy = dup_str(full);
    if (!copy) return NULL;
    size_t n = strlen(copy);
    while (n > 1 && copy[n - 1] == '/') copy[--n] = '\0';
    char *slash = strrchr(copy, '/');
    if (!slash || n <= 1) { /* "/" always resolves; this is only a guard */
        free(copy);
        return NULL;
    }
    *slash = '\0';
    const char *base = slash + 1;
    char *parent = resolve(slash == copy ? "/" : copy);
    char *out = NULL;
    if (parent) {
        if (base[0] == '\0' || strcmp(base, ".") == 0) {
            out = dup_str(parent);
        } else if (strcmp(base, "..") == 0) {
            char *s2 = strrchr(parent, '/');
            if (s2 && s2 != parent)
                *s2 = '\0';
            else if (s2)
                s2[1] = '\0';
            out = dup_str(parent);
        } else {
            out = strcmp(parent, "/") == 0 ? str_printf("/%s", base)
                                           : str_printf("%s/%s", parent, base);
        }
    }
    free(parent);
    free(copy);
    return out;
}

static char *absolute(const char *path) {
    if (path[0] == '/') return resolve(path);
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd)) return NULL;
    char *full = str_printf("%s/%s", cwd, path);
    char *out = full ? resolve(full) : NULL;
    free(full);
    return out;
}

static int within(const char *inner, const char *outer) {
    size_t n = strlen(outer);
    if (strcmp(outer, "/") == 0) return 1;
    return strncmp(inner, outer, n) == 0 && (inner[n] == '\0' || inner[n] == '/');
}

int ds_compare_check_apart(const char *out, const char *what, const char *a, const char *b,
                           ds_error *err) {
    char *ao = absolute(out);
    if (!ao) return no_memory(err);
    const char *dirs[2] = {a, b};
    int rc = DS_OK;
    for (int k = 0; k < 2 && rc == DS_OK; k++) {
        if (!dirs[k]) continue;
        char *ad = absolute(dirs[k]);
        if (!ad)
            rc = no_memory(err);
        else if (strcmp(ao, ad) == 0)
            rc = ds_error_set(err, DS_ERR_USAGE, "%s %s is the directory %s itself: choose another",
                              what, out, dirs[k]);
        else if (within(ao, ad))
            rc = ds_error_set(err, DS_ERR_USAGE,
                              "%s %s is inside %s: choose a directory apart "
                              "from the compared ones",
                              what, out, dirs[k]);
        else if (within(ad, ao))
            rc = ds_error_set(err, DS_ERR_USAGE,
                              "%s %s contains %s: choose a directory apart "
                              "from the compared ones",
                              what, out, dirs[k]);
        free(ad);
    }
    free(ao);
    return rc;
}
