/* ds_compare: `drillscope compare`, two report (or map) directories, or one
 * and a file of digests, compared item by item.
 *
 * What is read: every *.png (pixel by pixel), *.csv (cell by cell) and *.json
 * (value by value, by path) under the directories, except parts/ (work
 * files of sharded runs), thumbs/ (small copies of the figures) and, unless
 * asked for, frames/.  Other files (index.html) are not compared.
 *
 * ds_compare_run only reads: every input is read and checked before the
 * caller writes anything (ds_compare_report.h writes the pages), so bad
 * input leaves nothing behind.  Errors: DS_ERR_CONFIG for a malformed file
 * ("FILE:LINE[:COLUMN]: ..."), DS_ERR_IO for one that cannot be read,
 * DS_ERR_USAGE for a missing directory, DS_ERR_NOMEM. */
#ifndef DS_COMPARE_H
#define DS_COMPARE_H

#include <stddef.h>

#include "drillscope/ds_error.h"
#include "ds_compare_rules.h"
#include "ds_sha256.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Inputs larger than this are refused: a report's JSON and CSV files are
 * kilobytes to a few megabytes. */
enum { DS_COMPARE_MAX_TEXT_BYTES = 256 << 20 };

typedef enum ds_compare_kind {
    DS_COMPARE_IMAGE = 0, /* a PNG */
    DS_COMPARE_TABLE,     /* a CSV */
    DS_COMPARE_VALUE,     /* one value of a JSON file */
    DS_COMPARE_FILE       /* a JSON file as a whole: missing, extra, or its digest */
} ds_compare_kind;

typedef enum ds_compare_status {
    DS_COMPARE_PASS = 0, /* identical, or within tolerance */
    DS_COMPARE_FAIL,
    DS_COMPARE_SKIP /* ignored by a rule */
} ds_compare_status;

typedef enum ds_compare_presence {
    DS_COMPARE_BOTH = 0,
    DS_COMPARE_ONLY_BASELINE, /* missing in NEW (or listed in the hash file only) */
    DS_COMPARE_ONLY_NEW       /* missing in the baseline (or the hash file) */
} ds_compare_presence;

typedef struct ds_compare_image_stats {
    double rms;         /* sqrt of the mean squared difference over every channel, 0-255 */
    int max_diff;       /* the largest channel difference, 0-255 */
    long long changed;  /* pixels with any channel different */
    int x0, y0, x1, y1; /* the changed pixels' bounding box, inclusive; x1 < x0 if none */
} ds_compare_image_stats;

/* The first differing cells of a table, kept for the report. */
enum { DS_COMPARE_CELL_DIFFS = 20 };
typedef struct ds_compare_cell_diff {
    size_t row; /* data row, from 0 */
    int line;   /* its line in the baseline's file */
    int column;
    char *a, *b;  /* the two cells as written (owned) */
    double delta; /* new - baseline when both are numbers, else NaN */
} ds_compare_cell_diff;

typedef struct ds_compare_item {
    ds_compare_kind kind;
    ds_compare_status status;
    ds_compare_presence presence;
    char *path;    /* "fig05.png", "summary.json:efficiency.ast_50", "fig10.csv" (owned) */
    char *file;    /* the file, relative to the directories (owned) */
    char *message; /* one line, what differs; NULL when identical (owned) */
    ds_compare_tol tol;
    /* DS_COMPARE_VALUE */
    int type_a, type_b;    /* ds_jdoc_type, -1 when absent */
    double a, b;           /* the numbers, NaN when not numbers */
    char *text_a, *text_b; /* each side as short JSON text, NULL when absent (owned) */
    /* DS_COMPARE_IMAGE */
    int width_a, height_a, width_b, height_b; /* 0 when absent or not read */
    ds_compare_image_stats image;             /* when both have the same size */
    /* DS_COMPARE_TABLE */
    int columns_a, columns_b;
    size_t rows_a, rows_b;
    size_t cells, cells_differ;       /* compared, and beyond tolerance */
    double max_delta;                 /* largest |new - baseline| of a numeric cell */
    ds_compare_cell_diff *cell_diffs; /* the first n_cell_diffs (owned) */
    int n_cell_diffs;
    /* hash mode: the digests (empty strings when not used) */
    char digest_expected[DS_SHA256_HEX], digest_new[DS_SHA256_HEX];
    int compared_with_baseline; /* 1 when the baseline's copy was read */
} ds_compare_item;

typedef struct ds_compare_result {
    ds_compare_item *items; /* files in path order; a file's values in document order */
    size_t n_items;
    size_t passed, failed, skipped;
    size_t cap_; /* private */
} ds_compare_result;

typedef struct ds_compare_options {
    const char *baseline; /* BASELINE directory; NULL when only a hash file is given */
    const char *new_dir;  /* NEW directory */
    const char *hashes;   /* a hash file NEW is checked against, or NULL */
    const ds_compare_rules *rules;
    int frames; /* read frames/ too */
} ds_compare_options;

/* Compares; res is owned by the caller (ds_compare_result_free, also after
 * a failure).  DS_OK whether or not the two agree: res->failed says. */
int ds_compare_run(const ds_compare_options *o, ds_compare_result *res, ds_error *err);
void ds_compare_result_free(ds_compare_result *res);

/* Pixel statistics of two width x height RGB8 images. */
void ds_compare_image_stats_of(const unsigned char *a, const unsigned char *b, int width,
                               int height, ds_compare_image_stats *s);
/* The difference image (RGB8, width x height): a faded grey copy of the
 * baseline with every changed pixel in red, amplified so that a difference
 * of one level shows, and the changed region framed. */
void ds_compare_diff_image(const unsigned char *baseline, const unsigned char *fresh, int width,
                           int height, unsigned char *out);

/* The files compare reads under dir (relative paths, sorted). */
typedef struct ds_compare_files {
    char **paths; /* owned */
    size_t n;
} ds_compare_files;
int ds_compare_list(const char *dir, int frames, ds_compare_files *out, ds_error *err);
void ds_compare_files_free(ds_compare_files *f);

/* Digest of what compare compares in dir/rel: a PNG's size and pixels (not
 * its metadata), a JSON file's values without the ignored members, a CSV
 * file's bytes. */
int ds_compare_digest(const char *dir, const char *rel, const ds_compare_rules *rules,
                      char hex[DS_SHA256_HEX], ds_error *err);

/* Writes a hash file for o->new_dir: one JSON object, path -> hex digest,
 * in path order (atomically). */
int ds_compare_write_hashes(const ds_compare_options *o, const char *path, size_t *count,
                            ds_error *err);

/* Makes o->baseline hold what compare reads of o->new_dir: every such file
 * is checked first (nothing is copied from a NEW with a bad file), then
 * copied atomically unless it is already identical, and the baseline's own
 * files of those kinds that NEW no longer has are removed. */
typedef struct ds_compare_update_stats {
    size_t copied, unchanged, removed;
} ds_compare_update_stats;
int ds_compare_update(const ds_compare_options *o, ds_compare_update_stats *st, ds_error *err);

/* Copies src to dst through a temporary file (ds_afile). */
int ds_compare_copy_file(const char *src, const char *dst, ds_error *err);

/* DS_ERR_USAGE unless out lies apart from both directories (not one of
 * them, not inside one, not around one); a or b may be NULL. */
int ds_compare_check_apart(const char *out, const char *what, const char *a, const char *b,
                           ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
