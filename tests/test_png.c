/* ds_png: round trip, text chunks, option combinations, conversions on
 * read, and failed writes that must leave neither a file nor a temporary. */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <png.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "ds_file.h"
#include "ds_png.h"
#include "ds_test.h"

static char dir[64];

static const char *at(const char *name) {
    static char buf[256];
    snprintf(buf, sizeof buf, "%s/%s", dir, name);
    return buf;
}

/* Number of entries in d other than . and .. whose name contains part. */
static int count_entries(const char *d, const char *part) {
    DIR *dp = opendir(d);
    if (!dp) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strstr(e->d_name, part)) n++;
    closedir(dp);
    return n;
}

static unsigned char *pattern(int w, int h) {
    unsigned char *p = malloc((size_t)w * (size_t)h * 3);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char *q = p + ((size_t)y * (size_t)w + (size_t)x) * 3;
            q[0] = (unsigned char)(x * 7);
            q[1] = (unsigned char)(y * 11);
            q[2] = (unsigned char)((x + 3 * y) * 5 + (x * y) % 13);
        }
    return p;
}

static int same_file_pixels(const char *path, const unsigned char *want, int w, int h) {
    unsigned char *rgb = NULL;
    int rw = 0, rh = 0;
    ds_error err;
    if (ds_png_read(path, &rgb, &rw, &rh, &err) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 0;
    }
    int ok = rw == w && rh == h && memcmp(rgb, want, (size_t)w * (size_t)h * 3) == 0;
    free(rgb);
    return ok;
}

static void test_round_trip(void) {
    const int w = 37, h = 23;
    unsigned char *img = pattern(w, h);
    ds_error err;
    ds_png_options o = ds_png_options_default();
    o.title = "Figure 5: E-S diagram";
    o.config_name = "configs/paper.ini";
    o.config_text = "[run]\nduration = 10 s\n# \xce\xb1 = 0.3 (UTF-8 goes to iTXt)\n";
    CHECK(ds_png_write_rgb(at("a.png"), img, w, h, 0, &o, &err) == DS_OK);
    CHECK(same_file_pixels(at("a.png"), img, w, h));

    char *v = NULL;
    CHECK(ds_png_read_text(at("a.png"), "Software", &v, &err) == DS_OK);
    CHECK(v && strncmp(v, "drillscope ", 11) == 0 && strlen(v) > 11);
    free(v);
    CHECK(ds_png_read_text(at("a.png"), "Title", &v, &err) == DS_OK);
    CHECK(v && strcmp(v, o.title) == 0);
    free(v);
    CHECK(ds_png_read_text(at("a.png"), "Config-Name", &v, &err) == DS_OK);
    CHECK(v && strcmp(v, o.config_name) == 0);
    free(v);
    CHECK(ds_png_read_text(at("a.png"), "Config", &v, &err) == DS_OK);
    CHECK(v && strcmp(v, o.config_text) == 0);
    free(v);
    CHECK(ds_png_read_text(at("a.png"), "Author", &v, &err) == DS_OK);
    CHECK(v == NULL);

    /* a stride wider than the row, and every filter/strategy/level */
    unsigned char *wide = calloc((size_t)(w * 3 + 5) * (size_t)h, 1);
    for (int y = 0; y < h; y++)
        memcpy(wide + (size_t)y * (size_t)(w * 3 + 5), img + (size_t)y * (size_t)w * 3,
               (size_t)w * 3);
    for (int f = DS_PNG_FILTER_NONE; f <= DS_PNG_FILTER_ALL; f++)
        for (int s = DS_PNG_STRATEGY_DEFAULT; s <= DS_PNG_STRATEGY_RLE; s++) {
            ds_png_options q = ds_png_options_default();
            q.encoder = DS_PNG_ENCODER_ZLIB;
            q.filter = (ds_png_filter)f;
            q.strategy = (ds_png_strategy)s;
            q.zlib_level = (f + s) % 10;
            CHECK(ds_png_write_rgb(at("b.png"), wide, w, h, w * 3 + 5, &q, &err) == DS_OK);
            CHECK(same_file_pixels(at("b.png"), img, w, h));
        }
    free(wide);
    /* NULL options mean the defaults */
    CHECK(ds_png_write_rgb(at("c.png"), img, w, h, 0, NULL, &err) == DS_OK);
    CHECK(same_file_pixels(at("c.png"), img, w, h));
    free(img);
    CHECK(count_entries(dir, ".tmp-drillscope-") == 0);
}

static int same_bytes(const char *a, const char *b) {
    char *x = NULL, *y = NULL;
    size_t nx = 0, ny = 0;
    ds_error err;
    int ok = ds_file_read(a, (size_t)1 << 26, &x, &nx, &err) == DS_OK &&
             ds_file_read(b, (size_t)1 << 26, &y, &ny, &err) == DS_OK && nx == ny &&
             memcmp(x, y, nx) == 0;
    free(x);
    free(y);
    return ok;
}

/* Inflates the IDAT stream of a PNG with zlib itself (which checks the
 * Adler-32, as libpng need not) and compares it with filter byte 0 + row. */
static int idat_inflates_to(const char *path, const unsigned char *img, int w, int h, int stride) {
    char *file = NULL;
    size_t n = 0;
    ds_error err;
    if (ds_file_read(path, (size_t)1 << 26, &file, &n, &err) != DS_OK) return 0;
    const unsigned char *d = (const unsigned char *)file;
    unsigned char *z = malloc(n);
    size_t zn = 0;
    for (size_t i = 8; i + 12 <= n;) {
        size_t len = (size_t)d[i] << 24 | (size_t)d[i + 1] << 16 | (size_t)d[i + 2] << 8 | d[i + 3];
        if (memcmp(d + i + 4, "IDAT", 4) == 0) {
            memcpy(z + zn, d + i + 8, len);
            zn += len;
        }
        i += 12 + len;
    }
    size_t row = (size_t)w * 3 + 1;
    uLongf out_len = (uLongf)(row * (size_t)h);
    unsigned char *out = malloc(out_len + 1);
    int ok = uncompress(out, &out_len, z, (uLong)zn) == Z_OK && out_len == row * (size_t)h;
    for (int y = 0; ok && y < h; y++)
        ok = out[(size_t)y * row] == 0 &&
             memcmp(out + (size_t)y * row + 1, img + (size_t)y * (size_t)stride, row - 1) == 0;
    free(out);
    free(z);
    free(file);
    return ok;
}

/* Writes img with the own encoder and with zlib; both must read back exact.
 * Returns the own encoder's size over zlib level 1's. */
static double both_encoders(const unsigned char *img, int w, int h, int stride) {
    ds_error err;
    ds_png_options o = ds_png_options_default();
    CHECK(o.encoder == DS_PNG_ENCODER_RUNS);
    CHECK(ds_png_write_rgb(at("e.png"), img, w, h, stride, &o, &err) == DS_OK);
    unsigned char *rgb = NULL;
    int rw = 0, rh = 0;
    CHECK(ds_png_read(at("e.png"), &rgb, &rw, &rh, &err) == DS_OK);
    int same = rgb && rw == w && rh == h;
    for (int y = 0; same && y < h; y++)
        same = memcmp(rgb + (size_t)y * (size_t)w * 3, img + (size_t)y * (size_t)stride,
                      (size_t)w * 3) == 0;
    CHECK(same);
    CHECK(idat_inflates_to(at("e.png"), img, w, h, stride));
    free(rgb);
    struct stat own, ref;
    stat(at("e.png"), &own);
    /* bands compressed on several threads: the same bytes */
    for (int threads = 2; threads <= 8; threads *= 2) {
        ds_png_options ot = o;
        ot.threads = threads;
        CHECK(ds_png_write_rgb(at("t.png"), img, w, h, stride, &ot, &err) == DS_OK);
        CHECK(same_bytes(at("e.png"), at("t.png")));
    }
    o.encoder = DS_PNG_ENCODER_ZLIB;
    CHECK(ds_png_write_rgb(at("e.png"), img, w, h, stride, &o, &err) == DS_OK);
    stat(at("e.png"), &ref);
    return (double)own.st_size / (double)ref.st_size;
}

/* The own deflate: runs, repeated rows, matches at row ends, several
 * Huffman blocks (noise: every byte a literal), one-pixel and very wide
 * images (a row beyond deflate's 32 KiB window: no match with the row
 * above), and all read back exact by libpng/zlib. */
static void test_own_encoder(void) {
    unsigned int seed = 7;
    const int sizes[][2] = {{1, 1},   {1, 40},    {2, 1},    {3, 3},
                            {37, 23}, {300, 200}, {40, 800}, {11000, 3}};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        int w = sizes[k][0], h = sizes[k][1], stride = w * 3 + (int)(k % 3);
        unsigned char *img = calloc((size_t)stride * (size_t)h, 1);
        for (int kind = 0; kind < 4; kind++) {
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w * 3; x++) {
                    seed = seed * 1103515245u + 12345u;
                    unsigned char *q = img + (size_t)y * (size_t)stride + (size_t)x;
                    switch (kind) {
                    case 0: *q = (unsigned char)(seed >> 24); break;               /* noise */
                    case 1: *q = (unsigned char)(x / 3 < w / 2 ? 255 : 30); break; /* flat */
                    case 2: *q = (unsigned char)((x / 3 + y) % 7 * 30); break;     /* diagonals */
                    default: /* plot-like: white, rows that repeat, a few lines */
                        if (y % 17 == 0 || x / 3 % 29 == 0)
                            *q = (unsigned char)(x % 3 * 90);
                        else
                            *q = (unsigned char)((seed >> 28) == 0 ? (seed >> 16) & 0xffu : 255u);
                    }
                }
            double ratio = both_encoders(img, w, h, stride);
            if (w == 300 && kind == 3) printf("own/zlib size on a plot-like image: %.2f\n", ratio);
            if (w == 300 && kind == 1) CHECK(ratio < 2.0); /* flat areas must compress */
        }
        free(img);
    }
}

static void test_bad_arguments(void) {
    unsigned char px[3] = {1, 2, 3};
    ds_error err;
    CHECK(ds_png_write_rgb(at("z.png"), px, 0, 1, 0, NULL, &err) == DS_ERR_RANGE);
    CHECK(ds_png_write_rgb(at("z.png"), px, 1, 1, 2, NULL, &err) == DS_ERR_RANGE);
    ds_png_options o = ds_png_options_default();
    o.zlib_level = 10;
    CHECK(ds_png_write_rgb(at("z.png"), px, 1, 1, 0, &o, &err) == DS_ERR_RANGE);
    o = ds_png_options_default();
    o.encoder = (ds_png_encoder)7;
    CHECK(ds_png_write_rgb(at("z.png"), px, 1, 1, 0, &o, &err) == DS_ERR_RANGE);
    o = ds_png_options_default();
    o.threads = 0;
    CHECK(ds_png_write_rgb(at("z.png"), px, 1, 1, 0, &o, &err) == DS_ERR_RANGE);
    CHECK(access(at("z.png"), F_OK) != 0);

    unsigned char *rgb = NULL;
    int w = 0, h = 0;
    CHECK(ds_png_read(at("missing.png"), &rgb, &w, &h, &err) == DS_ERR_IO);
    CHECK(strstr(err.message, "missing.png") != NULL);
    FILE *fp = fopen(at("text.png"), "wb");
    fputs("not a png at all", fp);
    fclose(fp);
    CHECK(ds_png_read(at("text.png"), &rgb, &w, &h, &err) == DS_ERR_IO);
    CHECK(rgb == NULL);

    /* a truncated PNG goes through libpng's longjmp on read */
    unsigned char *img = pattern(64, 64);
    CHECK(ds_png_write_rgb(at("full.png"), img, 64, 64, 0, NULL, &err) == DS_OK);
    free(img);
    fp = fopen(at("full.png"), "rb");
    unsigned char buf[4096];
    size_t n = fread(buf, 1, sizeof buf, fp);
    fclose(fp);
    fp = fopen(at("cut.png"), "wb");
    fwrite(buf, 1, n / 2, fp);
    fclose(fp);
    CHECK(ds_png_read(at("cut.png"), &rgb, &w, &h, &err) == DS_ERR_IO);
    CHECK(rgb == NULL && strstr(err.message, "cut.png") != NULL);
}

static void test_failed_writes(void) {
    unsigned char *img = pattern(16, 16);
    ds_error err;
    /* a path below a regular file fails even for root */
    FILE *fp = fopen(at("plainfile"), "wb");
    fclose(fp);
    char path[300];
    snprintf(path, sizeof path, "%s/x.png", at("plainfile"));
    CHECK(ds_png_write_rgb(path, img, 16, 16, 0, NULL, &err) == DS_ERR_IO);
    CHECK(strstr(err.message, "x.png") != NULL);
    CHECK(access(path, F_OK) != 0);

    /* a read-only directory, where that means something (not for root) */
    char ro[256];
    snprintf(ro, sizeof ro, "%s", at("ro"));
    mkdir(ro, 0755);
    chmod(ro, 0555);
    if (access(ro, W_OK) != 0) {
        snprintf(path, sizeof path, "%s/y.png", ro);
        CHECK(ds_png_write_rgb(path, img, 16, 16, 0, NULL, &err) == DS_ERR_IO);
        CHECK(count_entries(ro, "") == 0);
    } else {
        printf("note: running as root, read-only directory case not testable\n");
    }
    chmod(ro, 0755);
    rmdir(ro);
    free(img);

    /* a write that fails in the middle (file size limit): the old file under
     * the final name survives intact and no temporary is left */
    const int w = 400, h = 300;
    const size_t n_bytes = (size_t)w * (size_t)h * 3;
    unsigned char *noise = malloc(n_bytes);
    unsigned int s = 12345;
    for (size_t i = 0; i < n_bytes; i++) {
        s = s * 1103515245u + 12345u;
        noise[i] = (unsigned char)(s >> 23);
    }
    unsigned char *good = pattern(20, 10);
    CHECK(ds_png_write_rgb(at("keep.png"), good, 20, 10, 0, NULL, &err) == DS_OK);
    struct rlimit old, lim;
    getrlimit(RLIMIT_FSIZE, &old);
    lim = old;
    lim.rlim_cur = 64 * 1024;
    signal(SIGXFSZ, SIG_IGN);
    CHECK(setrlimit(RLIMIT_FSIZE, &lim) == 0);
    int rc = ds_png_write_rgb(at("keep.png"), noise, w, h, 0, NULL, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    CHECK(rc == DS_ERR_IO);
    if (rc == DS_ERR_IO) printf("expected failure: %s\n", err.message);
    CHECK(same_file_pixels(at("keep.png"), good, 20, 10));
    CHECK(count_entries(dir, ".tmp-drillscope-") == 0);
    free(noise);
    free(good);
}

/* Files written by libpng's simplified API in other formats read as RGB. */
static void test_read_conversions(void) {
    ds_error err;
    png_image im;
    unsigned char gray[6] = {0, 50, 100, 150, 200, 255};
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = 3;
    im.height = 2;
    im.format = PNG_FORMAT_GRAY;
    CHECK(png_image_write_to_file(&im, at("gray.png"), 0, gray, 0, NULL) != 0);
    unsigned char *rgb = NULL;
    int w = 0, h = 0;
    CHECK(ds_png_read(at("gray.png"), &rgb, &w, &h, &err) == DS_OK);
    CHECK(w == 3 && h == 2);
    if (rgb && w == 3 && h == 2)
        for (int i = 0; i < 6; i++)
            CHECK(rgb[3 * i] == gray[i] && rgb[3 * i + 1] == gray[i] && rgb[3 * i + 2] == gray[i]);
    free(rgb);

    unsigned char rgba[8] = {10, 20, 30, 255, 40, 50, 60, 255};
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = 2;
    im.height = 1;
    im.format = PNG_FORMAT_RGBA;
    CHECK(png_image_write_to_file(&im, at("rgba.png"), 0, rgba, 0, NULL) != 0);
    CHECK(ds_png_read(at("rgba.png"), &rgb, &w, &h, &err) == DS_OK);
    CHECK(rgb && w == 2 && h == 1 && rgb[0] == 10 && rgb[2] == 30 && rgb[3] == 40 && rgb[5] == 60);
    free(rgb);

    unsigned char map[6] = {255, 0, 0, 0, 0, 255}, idx[4] = {0, 1, 1, 0};
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = 2;
    im.height = 2;
    im.format = PNG_FORMAT_RGB_COLORMAP;
    im.colormap_entries = 2;
    CHECK(png_image_write_to_file(&im, at("pal.png"), 0, idx, 0, map) != 0);
    CHECK(ds_png_read(at("pal.png"), &rgb, &w, &h, &err) == DS_OK);
    CHECK(rgb && w == 2 && h == 2 && rgb[0] == 255 && rgb[1] == 0 && rgb[5] == 255 &&
          rgb[9] == 255 && rgb[11] == 0 && rgb[6] == 0 && rgb[8] == 255);
    free(rgb);
}

static void remove_all(void) {
    const char *names[] = {"a.png",   "b.png",     "c.png",    "text.png", "full.png",
                           "cut.png", "plainfile", "keep.png", "gray.png", "rgba.png",
                           "pal.png", "e.png",     "t.png"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) remove(at(names[i]));
    ds_remove_temporaries(dir, DS_TEMP_DIR_ONLY);
    CHECK(rmdir(dir) == 0); /* fails if anything unexpected was left behind */
}

int main(void) {
    snprintf(dir, sizeof dir, "/tmp/ds_test_png_XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    DS_RUN(test_round_trip);
    DS_RUN(test_own_encoder);
    DS_RUN(test_bad_arguments);
    DS_RUN(test_failed_writes);
    DS_RUN(test_read_conversions);
    remove_all();
    return ds_test_finish();
}
