#define _POSIX_C_SOURCE 200809L
/* ds_png: libpng writer and reader.
 *
 * The image data is compressed by drillscope's own deflate (deflate.c)
 * unless the options ask for zlib; libpng writes the signature, IHDR and
 * text chunks and frames the IDAT and IEND chunks either way.  With zlib,
 * filter NONE beats SUB on flat plot backgrounds in both time and size
 * (docs/performance.md compares the encoders).
 *
 * libpng reports errors by longjmp: every object a longjmp can skip is either
 * created before setjmp and unchanged after it, or volatile. */
#include "ds_png.h"

#include <errno.h>
#include <fcntl.h>
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "ds_file.h"
#include "deflate.h"
#include "drillscope/ds_version.h"

ds_png_options ds_png_options_default(void) {
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    int threads = cpus < 1 ? 1 : cpus > 8 ? 8 : (int)cpus;
    ds_png_options o = {DS_PNG_ENCODER_RUNS,     threads, 1,    DS_PNG_FILTER_NONE,
                        DS_PNG_STRATEGY_DEFAULT, NULL,    NULL, NULL};
    return o;
}

/* Shared by the libpng callbacks: where to put the message. */
typedef struct png_sink {
    const char *path;
    ds_error *err;
} png_sink;

static void on_error(png_structp png, png_const_charp msg) {
    const png_sink *s = png_get_error_ptr(png);
    /* libpng's "Write Error" comes from a failed fwrite: errno says why */
    if (strcmp(msg, "Write Error") == 0 && errno)
        ds_error_set(s->err, DS_ERR_IO, "%s: write failed: %s", s->path, strerror(errno));
    else
        ds_error_set(s->err, DS_ERR_IO, "%s: PNG: %s", s->path, msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg) {
    (void)png; /* libpng warnings (unknown chunks, gamma) are not our users' problem */
    (void)msg;
}

static int is_ascii(const char *s) {
    for (; *s; s++)
        if ((unsigned char)*s >= 0x80) return 0;
    return 1;
}

/* Fills one text entry: tEXt for ASCII, uncompressed iTXt (UTF-8) otherwise. */
static void set_text(png_text *t, const char *key, const char *value) {
    memset(t, 0, sizeof *t);
    t->key = (png_charp)key;
    t->text = (png_charp)value;
    if (is_ascii(value)) {
        t->compression = PNG_TEXT_COMPRESSION_NONE;
        t->text_length = strlen(value);
    } else {
        t->compression = PNG_ITXT_COMPRESSION_NONE;
        t->itxt_length = strlen(value);
    }
}

static int encode(FILE *fp, const char *path, const unsigned char *rgb, int width, int height,
                  size_t stride, const ds_png_options *o, ds_error *err) {
    static const int filters[] = {PNG_FILTER_NONE, PNG_FILTER_SUB,   PNG_FILTER_UP,
                                  PNG_FILTER_AVG,  PNG_FILTER_PAETH, PNG_ALL_FILTERS};
    static const int strategies[] = {Z_DEFAULT_STRATEGY, Z_FILTERED, Z_RLE};
    png_sink sink = {path, err};
    png_text text[4];
    int nt = 0;
    set_text(&text[nt++], "Software", "drillscope " DRILLSCOPE_VERSION);
    if (o->title) set_text(&text[nt++], "Title", o->title);
    if (o->config_name) set_text(&text[nt++], "Config-Name", o->config_name);
    if (o->config_text) set_text(&text[nt++], "Config", o->config_text);

    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
    if (!png) return ds_error_set(err, DS_ERR_NOMEM, "%s: PNG: out of memory", path);
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: PNG: out of memory", path);
    }
    /* the pieces live in memory, not registers, so a longjmp finds them */
    ds_deflate_pieces pieces = {0};
    ds_deflate_pieces *volatile held = NULL;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        if (held) ds_deflate_pieces_free(held);
        return DS_ERR_IO; /* on_error filled err */
    }
    png_init_io(png, fp);
    /* big zlib output chunks: fewer IDAT chunks, CRCs and write calls */
    png_set_compression_buffer_size(png, 1 << 18);
    png_set_compression_level(png, o->zlib_level);
    png_set_compression_strategy(png, strategies[o->strategy]);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, filters[o->filter]);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_text(png, info, text, nt);
    png_write_info(png, info);
    if (o->encoder == DS_PNG_ENCODER_ZLIB) {
        for (int y = 0; y < height; y++) png_write_row(png, rgb + (size_t)y * stride);
        png_write_end(png, NULL);
    } else {
        if (ds_deflate_image(rgb, width, height, stride, o->threads, &pieces) != 0)
            png_error(png, "out of memory");
        held = &pieces;
        /* libpng computes each chunk's CRC; IEND ends the file (png_write_end
         * would look for image data written through libpng's own rows) */
        const size_t chunk = (size_t)1 << 20;
        for (int k = 0; k < pieces.n; k++)
            for (size_t at = 0; at < pieces.len[k]; at += chunk)
                png_write_chunk(png, (png_const_bytep) "IDAT", pieces.data[k] + at,
                                pieces.len[k] - at < chunk ? pieces.len[k] - at : chunk);
        png_write_chunk(png, (png_const_bytep) "IEND", NULL, 0);
        held = NULL;
        ds_deflate_pieces_free(&pieces);
    }
    png_destroy_write_struct(&png, &info);
    return DS_OK;
}

int ds_png_write_rgb(const char *path, const unsigned char *rgb, int width, int height, int stride,
                     const ds_png_options *opts, ds_error *err) {
    ds_png_options o = opts ? *opts : ds_png_options_default();
    if (width < 1 || height < 1 || width > (1 << 24) / 3 || height > (1 << 24) ||
        (stride != 0 && stride < 3 * width))
        return ds_error_set(err, DS_ERR_RANGE, "%s: bad PNG size %dx%d (stride %d)", path, width,
                            height, stride);
    if ((int)o.encoder < 0 || o.encoder > DS_PNG_ENCODER_ZLIB || o.threads < 1 || o.threads > 64 ||
        o.zlib_level < 0 || o.zlib_level > 9 || (int)o.filter < 0 || o.filter > DS_PNG_FILTER_ALL ||
        (int)o.strategy < 0 || o.strategy > DS_PNG_STRATEGY_RLE)
        return ds_error_set(
            err, DS_ERR_RANGE,
            "%s: bad PNG options (encoder %d, threads %d, zlib level %d, filter %d, "
            "strategy %d)",
            path, (int)o.encoder, o.threads, o.zlib_level, (int)o.filter, (int)o.strategy);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    /* one large stdio buffer: the image leaves in a few big writes */
    if (rc == DS_OK) setvbuf(f.fp, NULL, _IOFBF, 1 << 20);
    if (rc != DS_OK) return rc;
    rc = encode(f.fp, path, rgb, width, height, stride ? (size_t)stride : (size_t)width * 3, &o,
                err);
    if (rc != DS_OK) {
        ds_afile_abort(&f);
        return rc;
    }
    return ds_afile_commit(&f, err);
}

/* Decodes path; fills the pixels if rgb != NULL, the text of `key` if
 * key != NULL. */
static int decode(const char *path, unsigned char **rgb, int *width, int *height, const char *key,
                  char **value, ds_error *err) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return ds_error_set(err, DS_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    unsigned char sig[8];
    if (fread(sig, 1, 8, fp) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
        fclose(fp);
        return ds_error_set(err, DS_ERR_IO, "%s: not a PNG file", path);
    }
    png_sink sink = {path, err};
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    png_infop end = info ? png_create_info_struct(png) : NULL;
    if (!end) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(fp);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: PNG: out of memory", path);
    }
    unsigned char *volatile pixels = NULL;
    png_bytep *volatile rows = NULL;
    char *volatile text = NULL;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, &end);
        fclose(fp);
        free(pixels);
        free(rows);
        free(text);
        return DS_ERR_IO; /* on_error filled err */
    }
    png_init_io(png, fp);
    png_set_sig_bytes(png, 8);
    png_set_user_limits(png, 16384, 16384); /* drillscope reads its own images */
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    png_set_expand(png); /* palette -> RGB, gray < 8 bits -> 8, tRNS -> alpha */
    png_set_strip_16(png);
    png_set_strip_alpha(png);
    png_set_gray_to_rgb(png);
    png_read_update_info(png, info);
    size_t row_bytes = png_get_rowbytes(png, info);
    if (row_bytes != (size_t)w * 3) png_error(png, "unexpected row size after conversion");
    pixels = malloc(row_bytes * h);
    rows = malloc(sizeof(png_bytep) * h);
    if (!pixels || !rows) png_error(png, "out of memory");
    for (png_uint_32 y = 0; y < h; y++) rows[y] = pixels + (size_t)y * row_bytes;
    png_read_image(png, rows);
    png_read_end(png, end);
    if (key) {
        png_infop where[2] = {info, end};
        for (int k = 0; k < 2 && !text; k++) {
            png_textp t = NULL;
            int n = png_get_text(png, where[k], &t, NULL);
            for (int i = 0; i < n && !text; i++) {
                if (strcmp(t[i].key, key) != 0) continue;
                size_t len = strlen(t[i].text);
                text = malloc(len + 1);
                if (!text) png_error(png, "out of memory");
                memcpy(text, t[i].text, len + 1);
            }
        }
        *value = text;
    } else {
        free(text);
    }
    png_destroy_read_struct(&png, &info, &end);
    fclose(fp);
    free(rows);
    if (rgb) {
        *rgb = pixels;
        *width = (int)w;
        *height = (int)h;
    } else {
        free(pixels);
    }
    return DS_OK;
}

int ds_png_read(const char *path, unsigned char **rgb, int *width, int *height, ds_error *err) {
    *rgb = NULL;
    *width = *height = 0;
    return decode(path, rgb, width, height, NULL, NULL, err);
}

int ds_png_read_text(const char *path, const char *key, char **value, ds_error *err) {
    *value = NULL;
    return decode(path, NULL, NULL, NULL, key, value, err);
}

static unsigned long be32(const unsigned char *b) {
    return (unsigned long)b[0] << 24 | (unsigned long)b[1] << 16 | (unsigned long)b[2] << 8 | b[3];
}

int ds_png_check_file(const char *path, long long *size, int *ours) {
    static const unsigned char SIGNATURE[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    static const unsigned char IEND[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    static const char SOFTWARE[] = "Software\0drillscope";
    if (size) *size = -1;
    if (ours) *ours = 0;
    /* a link planted in place of a frame is not a frame */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return 0;
    struct stat st;
    unsigned char head[8], tail[12];
    int complete = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= 8 + 25 + 12 &&
                   pread(fd, head, 8, 0) == 8 && memcmp(head, SIGNATURE, 8) == 0 &&
                   pread(fd, tail, 12, st.st_size - 12) == 12 && memcmp(tail, IEND, 12) == 0;
    if (complete && size) *size = (long long)st.st_size;
    /* the text chunks come before the image data: walk the chunk headers */
    off_t at = 8;
    for (int k = 0; complete && ours && k < 64 && at + 8 <= st.st_size; k++) {
        unsigned char h[8 + sizeof SOFTWARE];
        if (pread(fd, h, 8, at) != 8) break;
        const unsigned long len = be32(h);
        if (memcmp(h + 4, "IDAT", 4) == 0 || memcmp(h + 4, "IEND", 4) == 0) break;
        if (memcmp(h + 4, "tEXt", 4) == 0 && len >= sizeof SOFTWARE - 1 &&
            pread(fd, h + 8, sizeof SOFTWARE - 1, at + 8) == (ssize_t)(sizeof SOFTWARE - 1) &&
            memcmp(h + 8, SOFTWARE, sizeof SOFTWARE - 1) == 0)
            *ours = 1;
        at += 12 + (off_t)len;
    }
    close(fd);
    return complete;
}
