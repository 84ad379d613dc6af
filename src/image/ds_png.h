/* ds_png: PNG writer (8-bit RGB, fast by default) and reader (for tests).
 *
 * Files are written through ds_afile (temporary name + rename), so a failed
 * or interrupted write never leaves a truncated PNG under the final name,
 * and a failed write removes its temporary. */
#ifndef DS_PNG_H
#define DS_PNG_H

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_png_encoder {
    DS_PNG_ENCODER_RUNS = 0, /* drillscope's own deflate (runs and repeated rows,
                              * dynamic Huffman codes): several times faster than
                              * zlib on plots and frames, somewhat larger files */
    DS_PNG_ENCODER_ZLIB      /* zlib at zlib_level, with filter and strategy */
} ds_png_encoder;

/* filter, zlib_level and strategy apply to DS_PNG_ENCODER_ZLIB */
typedef enum ds_png_filter {
    DS_PNG_FILTER_NONE = 0,
    DS_PNG_FILTER_SUB,
    DS_PNG_FILTER_UP,
    DS_PNG_FILTER_AVG,
    DS_PNG_FILTER_PAETH,
    DS_PNG_FILTER_ALL /* libpng chooses per row: smallest files, slowest */
} ds_png_filter;

typedef enum ds_png_strategy {
    DS_PNG_STRATEGY_DEFAULT = 0, /* zlib Z_DEFAULT_STRATEGY */
    DS_PNG_STRATEGY_FILTERED,    /* Z_FILTERED */
    DS_PNG_STRATEGY_RLE          /* Z_RLE: fast, good on flat plot backgrounds */
} ds_png_strategy;

typedef struct ds_png_options {
    ds_png_encoder encoder;
    int threads;    /* own encoder: threads for one image, 1..64 (the
                     * file's bytes do not depend on it); default:
                     * one per CPU, at most 8 */
    int zlib_level; /* 0..9 */
    ds_png_filter filter;
    ds_png_strategy strategy;
    /* tEXt chunks (iTXt when not plain ASCII); NULL: not written.  Software
     * ("drillscope VERSION") is always written. */
    const char *title;       /* "Title" */
    const char *config_name; /* "Config-Name": the config file that produced the image */
    const char *config_text; /* "Config": its text */
} ds_png_options;

/* Fast defaults: the own encoder on one thread per CPU (docs/performance.md
 * gives the measurements behind them). */
ds_png_options ds_png_options_default(void);

/* Writes width x height RGB8 pixels, rows top-down with `stride` bytes
 * between rows (0 means width*3).  opts may be NULL (defaults).
 * DS_ERR_RANGE for a bad size, DS_ERR_IO naming the path and the reason. */
int ds_png_write_rgb(const char *path, const unsigned char *rgb, int width, int height, int stride,
                     const ds_png_options *opts, ds_error *err);

/* Reads any PNG as RGB8 (palette, gray, 16-bit are converted; alpha is
 * dropped).  *rgb (width*height*3 bytes, top-down) is owned by the caller
 * (free()).  DS_ERR_IO naming the path and the reason. */
int ds_png_read(const char *path, unsigned char **rgb, int *width, int *height, ds_error *err);

/* Reads the text chunk `key` (tEXt, zTXt or iTXt).  *value is owned by the
 * caller (free()), or NULL when the file has no such key (still DS_OK). */
int ds_png_read_text(const char *path, const char *key, char **value, ds_error *err);

/* Checks a PNG file without decoding it: 1 if path is a regular file (not a
 * symbolic link) that starts with the PNG signature and ends with an IEND
 * chunk, else 0 (missing, truncated, or something else).  *size (may be
 * NULL) gets its size, -1 when not complete; *ours (may be NULL) is 1 when a
 * tEXt chunk before the image data says Software "drillscope ...". */
int ds_png_check_file(const char *path, long long *size, int *ours);

#ifdef __cplusplus
}
#endif
#endif
