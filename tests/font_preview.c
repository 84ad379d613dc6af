/* font_preview: rasterises ds_font strokes on the CPU and writes PNGs, so
 * the glyph design can be judged without a GL context.
 *
 *   font_preview [outdir]     (default /tmp/font_preview)
 *
 * Coverage is the distance to the nearest segment (round caps and joins,
 * like ds_canvas); lines under 1 px are drawn 1 px wide and lighter, also
 * like ds_canvas. */
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ds_font.h"

typedef struct image {
    int w, h;
    float *cov;          /* ink coverage 0..1 */
    unsigned char *mark; /* 0 none, 1 red guide, 2 blue guide */
} image;

static float seg_dist(float px, float py, float ax, float ay, float bx, float by) {
    float vx = bx - ax, vy = by - ay, wx = px - ax, wy = py - ay;
    float l2 = vx * vx + vy * vy;
    float t = l2 > 0.0f ? (wx * vx + wy * vy) / l2 : 0.0f;
    t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
    float dx = wx - t * vx, dy = wy - t * vy;
    return sqrtf(dx * dx + dy * dy);
}

static void draw_segment(image *im, const float *a, const float *b, float width) {
    float alpha = width < 1.0f ? width : 1.0f;
    float hw = (width < 1.0f ? 1.0f : width) * 0.5f;
    int x0 = (int)floorf(fminf(a[0], b[0]) - hw - 1), x1 = (int)ceilf(fmaxf(a[0], b[0]) + hw + 1);
    int y0 = (int)floorf(fminf(a[1], b[1]) - hw - 1), y1 = (int)ceilf(fmaxf(a[1], b[1]) + hw + 1);
    for (int y = y0 < 0 ? 0 : y0; y <= y1 && y < im->h; y++) {
        for (int x = x0 < 0 ? 0 : x0; x <= x1 && x < im->w; x++) {
            float d = seg_dist((float)x + 0.5f, (float)y + 0.5f, a[0], a[1], b[0], b[1]);
            float c = hw + 0.5f - d;
            c = (c < 0.0f ? 0.0f : c > 1.0f ? 1.0f : c) * alpha;
            float *p = &im->cov[(size_t)y * (size_t)im->w + (size_t)x];
            if (c > *p) *p = c; /* max, not sum: joins do not darken */
        }
    }
}

static void draw_strokes(image *im, const ds_strokes *s, float width) {
    for (int k = 0; k < s->n_lines; k++) {
        int a = s->start[k], b = s->start[k + 1];
        for (int i = a; i + 1 < b; i++) draw_segment(im, &s->xy[2 * i], &s->xy[2 * i + 2], width);
    }
}

static void text(image *im, ds_strokes *s, const char *markup, float x, float y, float size,
                 ds_halign ha, ds_valign va, float angle) {
    ds_text_style st = {size, ha, va, angle};
    ds_strokes_clear(s);
    if (ds_font_layout(markup, x, y, &st, s) != 0) {
        fprintf(stderr, "font_preview: out of memory laying out '%s'\n", markup);
        exit(1);
    }
    draw_strokes(im, s, ds_font_stroke_width(size));
}

static void guide(image *im, int x0, int y0, int x1, int y1, unsigned char kind) {
    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++)
            if (x >= 0 && y >= 0 && x < im->w && y < im->h) im->mark[y * im->w + x] = kind;
}

/* zoom > 1 repeats pixels, to inspect small text without resampling. */
static int write_png(const image *im, const char *path, int zoom) {
    FILE *f = fopen(path, "wb");
    if (!f) {
        fprintf(stderr, "font_preview: %s: %s\n", path, strerror(errno));
        return -1;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    unsigned char *row = malloc((size_t)im->w * 3 * (size_t)zoom);
    if (!png || !info || !row || setjmp(png_jmpbuf(png))) {
        fprintf(stderr, "font_preview: %s: PNG write failed\n", path);
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)(im->w * zoom), (png_uint_32)(im->h * zoom), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < im->h; y++) {
        for (int x = 0; x < im->w; x++) {
            size_t i = (size_t)y * (size_t)im->w + (size_t)x;
            float bg[3] = {1.0f, 1.0f, 1.0f};
            if (im->mark[i] == 1) bg[1] = bg[2] = 0.75f;
            if (im->mark[i] == 2) bg[0] = bg[1] = 0.8f;
            for (int c = 0; c < 3; c++) {
                /* black ink blended in sRGB space, as the GL canvas does */
                unsigned char v = (unsigned char)lroundf(255.0f * bg[c] * (1.0f - im->cov[i]));
                for (int z = 0; z < zoom; z++) row[3 * (x * zoom + z) + c] = v;
            }
        }
        for (int z = 0; z < zoom; z++) png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    return fclose(f) == 0 ? 0 : -1;
}

static image make_image(int w, int h) {
    image im = {w, h, calloc((size_t)w * (size_t)h, sizeof(float)),
                calloc((size_t)w * (size_t)h, 1)};
    if (!im.cov || !im.mark) {
        fprintf(stderr, "font_preview: out of memory\n");
        exit(1);
    }
    return im;
}

static void free_image(image *im) {
    free(im->cov);
    free(im->mark);
}

/* Every glyph at 40 px in rows, with guides at the baseline (blue), the
 * x-height and the cap height (red). */
static int glyph_table(const char *dir, ds_strokes *s, int cols, int zoom, const char *name) {
    static const unsigned int extra[] = {
        0x3B1,  0x3B2, 0x3B3, 0x3B4, 0x3B5, 0x3B6,  0x3B7,  0x3B8,  0x3BA,  0x3BB,
        0x3BC,  0x3BD, 0x3BE, 0x3C0, 0x3C1, 0x3C3,  0x3C4,  0x3C6,  0x3C8,  0x3C9,
        0x3A9,  0x3A6, 0x39B, 0x394, 0x3A3, 0x393,  0x3A8,  0x398,  0x3A0,  0x27E8,
        0x27E9, 0xB0,  0xD7,  0xB7,  0xB1,  0x2212, 0x221E, 0x2248, 0x2264, 0x2265};
    const int cell = 44, size = 40;
    int n = 95 + (int)(sizeof extra / sizeof extra[0]);
    int rows = (n + cols - 1) / cols;
    image im = make_image(cols * cell + 20, rows * 64 + 20);
    for (int i = 0; i < n; i++) {
        unsigned int cp = i < 95 ? (unsigned int)(32 + i) : extra[i - 95];
        char buf[8];
        /* encode as UTF-8; escape the markup characters */
        int len = 0;
        if (cp == '\\' || cp == '_' || cp == '^' || cp == '{' || cp == '}') buf[len++] = '\\';
        if (cp < 0x80) {
            buf[len++] = (char)cp;
        } else if (cp < 0x800) {
            buf[len++] = (char)(0xC0 | (cp >> 6));
            buf[len++] = (char)(0x80 | (cp & 0x3F));
        } else {
            buf[len++] = (char)(0xE0 | (cp >> 12));
            buf[len++] = (char)(0x80 | ((cp >> 6) & 0x3F));
            buf[len++] = (char)(0x80 | (cp & 0x3F));
        }
        buf[len] = '\0';
        float x = 10.0f + (float)(i % cols * cell) + 0.5f * (float)cell;
        float y = 10.0f + (float)(i / cols * 64) + 46.0f;
        int bx = (int)x - cell / 2 + 2, ex = (int)x + cell / 2 - 2;
        guide(&im, bx, (int)y, ex, (int)y, 2);
        guide(&im, bx, (int)lroundf(y - 0.7f * (float)size), ex,
              (int)lroundf(y - 0.7f * (float)size), 1);
        guide(&im, bx, (int)lroundf(y - 0.5f * (float)size), ex,
              (int)lroundf(y - 0.5f * (float)size), 1);
        text(&im, s, buf, x, y, (float)size, DS_ALIGN_CENTER, DS_VALIGN_BASELINE, 0.0f);
    }
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int rc = write_png(&im, path, zoom);
    free_image(&im);
    return rc;
}

static const char *const LABELS[] = {
    "\\langle W_f\\rangle [kN]",
    "\\Omega_0 = 50 rev/min",
    "E [MPa]",
    "T_c, T_f [kN m]",
    "d_n [mm]",
    "\\eta = \\epsilon/E = 0.372",
    "V_0 = 20 ft/hr",
    "10^{-3}",
    "t [s]",
    "(a)",
    "30\\deg",
    "2\\times10^5",
    "x_i^2 + y_{k+1}^{n-1} \\leq \\infty",
    "-0.5  0  0.5  1.0  1.5",
    "\\alpha\\beta\\gamma\\delta\\epsilon\\zeta\\eta\\theta\\kappa\\lambda\\mu\\nu\\xi\\pi\\rho\\sigma\\tau\\phi\\psi\\omega",
    "The quick brown fox jumps over the lazy dog.",
    "SPHINX OF BLACK QUARTZ, JUDGE MY VOW 0123456789",
};

/* Labels at 12, 14 and 16 px beside a plot-like frame with tick labels. */
static int labels(const char *dir, ds_strokes *s, float size, const char *name) {
    int n = (int)(sizeof LABELS / sizeof LABELS[0]);
    float line = size * 1.6f;
    image im = make_image(760, (int)((float)n * line + 40.0f) > 260 ? (int)((float)n * line + 40.0f)
                                                                    : 260);
    for (int i = 0; i < n; i++)
        text(&im, s, LABELS[i], 20.0f, 10.0f + line * (float)(i + 1), size, DS_ALIGN_LEFT,
             DS_VALIGN_BASELINE, 0.0f);
    /* a small axis: right-aligned tick labels, a centred x label, a rotated y label */
    const float ax = 560.0f, ay = 30.0f, aw = 170.0f, ah = 150.0f;
    guide(&im, (int)ax, (int)ay, (int)ax, (int)(ay + ah), 2);
    guide(&im, (int)ax, (int)(ay + ah), (int)(ax + aw), (int)(ay + ah), 2);
    static const char *const yt[] = {"0", "50", "100", "150", "-200"};
    for (int i = 0; i < 5; i++) {
        float ty = ay + ah - (float)i * ah / 4.0f;
        guide(&im, (int)ax - 4, (int)ty, (int)ax, (int)ty, 2);
        text(&im, s, yt[i], ax - 6.0f, ty, size, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0.0f);
    }
    static const char *const xt[] = {"0", "0.5", "1.0", "1.5"};
    for (int i = 0; i < 4; i++) {
        float tx = ax + (float)i * aw / 3.0f;
        guide(&im, (int)tx, (int)(ay + ah), (int)tx, (int)(ay + ah) + 4, 2);
        text(&im, s, xt[i], tx, ay + ah + 6.0f, size, DS_ALIGN_CENTER, DS_VALIGN_TOP, 0.0f);
    }
    text(&im, s, "t [s]", ax + aw / 2.0f, ay + ah + 10.0f + 2.0f * size, size, DS_ALIGN_CENTER,
         DS_VALIGN_TOP, 0.0f);
    text(&im, s, "\\langle T_b\\rangle [kN m]", ax - 50.0f, ay + ah / 2.0f, size, DS_ALIGN_CENTER,
         DS_VALIGN_BOTTOM, 1.57079633f);
    char path[512];
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    int rc = write_png(&im, path, 1);
    snprintf(path, sizeof path, "%s/%s_zoom2.png", dir, name);
    rc |= write_png(&im, path, 2);
    free_image(&im);
    return rc;
}

/* The same labels at 40 px, to judge shapes in context. */
static int large(const char *dir, ds_strokes *s) {
    image im = make_image(1100, 560);
    for (int i = 0; i < 8; i++)
        text(&im, s, LABELS[i], 20.0f, 60.0f + 64.0f * (float)i, 40.0f, DS_ALIGN_LEFT,
             DS_VALIGN_BASELINE, 0.0f);
    text(&im, s, "rotated 30\\deg", 800.0f, 400.0f, 32.0f, DS_ALIGN_CENTER, DS_VALIGN_MIDDLE,
         0.5235988f);
    char path[512];
    snprintf(path, sizeof path, "%s/labels_40px.png", dir);
    int rc = write_png(&im, path, 1);
    free_image(&im);
    return rc;
}

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : "/tmp/font_preview";
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "font_preview: %s: %s\n", dir, strerror(errno));
        return 1;
    }
    ds_strokes s;
    ds_strokes_init(&s);
    int rc = glyph_table(dir, &s, 24, 1, "glyphs_40px.png");
    rc |= glyph_table(dir, &s, 12, 2, "glyphs_40px_zoom2.png");
    rc |= labels(dir, &s, 12.0f, "labels_12px");
    rc |= labels(dir, &s, 14.0f, "labels_14px");
    rc |= labels(dir, &s, 16.0f, "labels_16px");
    rc |= large(dir, &s);
    ds_strokes_free(&s);
    if (rc == 0) printf("font_preview: wrote %s/*.png\n", dir);
    return rc == 0 ? 0 : 1;
}
