/* ds_font: the stroke glyph table and the markup layout engine.
 *
 * Glyphs are short path strings on a design grid, parsed at layout time
 * (there is no cache: a label is a few hundred numbers, which costs
 * microseconds, and keeping no state keeps the font thread-safe). */
#include "ds_font.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "ds_constants.h"

/* Design grid: 60 units per em, y up from the baseline.  Cap height 42
 * (0.7 em, as the header promises), x-height 30, ascender 44, descender
 * -14, math axis (minus, plus, equals) 16.  Paths are written from the left
 * edge of the ink; every glyph gets the same bearing on both sides, so the
 * advance is w + 2 * BEAR. */
#define EM 60.0f
#define BEAR 5.0f
#define CAP 42.0f
#define DESC 14.0f
#define DOT_R 1.0f       /* half the length of a dot's stroke: a period at 12 px reads as a dot */
#define THIN_SPACE 10.0f /* \, as in TeX: 1/6 em */

/* Scripts: 0.7 of the parent size, never below 0.49 (TeX's scriptscript);
 * shifts are fractions of the parent's em. */
#define SCRIPT_SCALE 0.7f
#define SCRIPT_MIN 0.49f
#define SUP_RISE 0.37f
#define SUB_DROP 0.17f
#define STACK_GAP 0.08f /* extra shift of the second of x_i^2, so they do not touch */

/* Largest sagitta an arc chord may leave, in pixels: round at any size,
 * and few points at label sizes. */
#define ARC_TOL 0.04f

/* Path grammar (numbers in design units, angles in degrees, counter-
 * clockwise with y up):
 *   M x y                 start a stroke at (x, y)
 *   L x y                 line to (x, y)
 *   A cx cy rx ry a0 a1   elliptic arc from angle a0 to a1; it continues
 *                         the stroke if it starts where the pen is
 *   . x y                 a dot                                          */
typedef struct glyph {
    unsigned int cp;
    float w; /* ink width; advance is w + 2 * BEAR */
    const char *path;
} glyph;

#define MU_PATH "M0 30 L0 -14 M0 11 A11 11 11 11 180 360 M22 30 L22 0"
#define EPS_PATH "A12 22.5 9.5 7.5 35 265 L9.9 14.9 A12 7.5 12 7.5 100 325"
#define PHI_PATH "A12 15 12 15 0 360 M12 38 L12 -14"
#define OMEGA_PATH "M0 0 L9 0 L7 10.3 A14 25 14 17 240 -60 L19 0 L28 0"
#define LANGLE_PATH "M10 45 L0 18 L10 -9"
#define RANGLE_PATH "M0 45 L10 18 L0 -9"

/* Printable ASCII first, in code point order (glyph i is ' ' + i), then the
 * rest sorted by code point for binary search. */
static const glyph GLYPHS[] = {
    {' ', 7, ""},
    {'!', 0, "M0 42 L0 12 . 0 0"},
    {'"', 7, "M0 42 L0 32 M7 42 L7 32"},
    {'#', 22, "M9 42 L6 0 M18 42 L15 0 M1 28 L22 28 M0 14 L21 14"},
    {'$', 22, "A11 32 10 8 30 270 A11 14 11 10 90 -150 M11 46 L11 -2"},
    {'%', 24, "M2 0 L22 42 A5 35 5 7 0 360 A19 7 5 7 0 360"},
    {'&', 24, "M24 0 L7.56 29.27 A11 35 6 7 235 -55 L1.34 15 A10 10 10 10 150 370 L24 19"},
    {'\'', 0, "M0 42 L0 32"},
    {'(', 7.5f, "A13 17 13 30 115 245"},
    {')', 7.5f, "A-5.5 17 13 30 65 -65"},
    {'*', 14, "M7 42 L7 26 M0 38 L14 30 M0 30 L14 38"},
    {'+', 24, "M0 16 L24 16 M12 4 L12 28"},
    {',', 1.5f, "M1.5 1 L1.5 -1 L-1 -8"},
    {'-', 13, "M0 15 L13 15"},
    {'.', 0, ". 0 0"},
    {'/', 16, "M0 -4 L16 44"},
    {'0', 22, "A11 21 11 21 0 360"},
    {'1', 22, "M3 34 L12 42 L12 0"},
    {'2', 22, "A11 31 10.5 11 160 -40 L0 0 L22 0"},
    {'3', 22, "A11 32 10 10 150 -90 A11 11 11 11 90 -150"},
    {'4', 22, "M16 0 L16 42 L0 12 L22 12"},
    {'5', 22, "M20 42 L3.5 42 L3.22 23.05 A11 13.5 11 13.5 135 -155"},
    {'6', 22, "A11 13 11 13 0 360 A20 13 20 29 180 100"},
    {'7', 22, "M0 42 L22 42 L7 0"},
    {'8', 22, "A11 32 9.5 10 -90 270 A11 11 11 11 90 450"},
    {'9', 22, "A11 29 11 13 0 360 A2 29 20 29 0 -80"},
    {':', 0, ". 0 0 . 0 26"},
    {';', 1.5f, ". 0 26 M1.5 1 L1.5 -1 L-1 -8"},
    {'<', 22, "M22 30 L0 16 L22 2"},
    {'=', 24, "M0 22 L24 22 M0 10 L24 10"},
    {'>', 22, "M0 30 L22 16 L0 2"},
    {'?', 20, "A10 32 10 10 160 -90 L10 12 . 10 0"},
    {'@', 28, "A14 19 6 7 0 360 M20 26 L20 15 A24 15 4 4 180 360 L28 19 A14 19 14 19 0 300"},
    {'A', 28, "M0 0 L14 42 L28 0 M4.7 14 L23.3 14"},
    {'B', 24, "M0 22 L14 22 A14 11 10 11 90 -90 L0 0 L0 42 L13 42 A13 32 9 10 90 -90 L0 22"},
    {'C', 24, "A14 21 14 21 45 315"},
    {'D', 25, "M0 0 L0 42 L6 42 A6 21 19 21 90 -90 L0 0"},
    {'E', 21, "M21 42 L0 42 L0 0 L21 0 M0 22 L17 22"},
    {'F', 21, "M21 42 L0 42 L0 0 M0 22 L17 22"},
    {'G', 28, "A14 21 14 21 45 360 L17 21"},
    {'H', 24, "M0 0 L0 42 M24 0 L24 42 M0 22 L24 22"},
    {'I', 0, "M0 0 L0 42"},
    {'J', 18, "M18 42 L18 11 A9 11 9 11 0 -165"},
    {'K', 25, "M0 0 L0 42 M24 42 L0 14 M8.5 24 L25 0"},
    {'L', 20, "M0 42 L0 0 L20 0"},
    {'M', 30, "M0 0 L0 42 L15 6 L30 42 L30 0"},
    {'N', 24, "M0 0 L0 42 L24 0 L24 42"},
    {'O', 30, "A15 21 15 21 0 360"},
    {'P', 24, "M0 0 L0 42 L13 42 A13 31 11 11 90 -90 L0 20"},
    {'Q', 30, "A15 21 15 21 0 360 M18 9 L30 -3"},
    {'R', 24, "M0 0 L0 42 L13 42 A13 31.5 10.5 10.5 90 -90 L0 21 M13 21 L24 0"},
    {'S', 24, "A12 31.5 11 10.5 30 270 A12 10.5 12 10.5 90 -150"},
    {'T', 26, "M0 42 L26 42 M13 42 L13 0"},
    {'U', 24, "M0 42 L0 13 A12 13 12 13 180 360 L24 42"},
    {'V', 26, "M0 42 L13 0 L26 42"},
    {'W', 36, "M0 42 L9 0 L18 42 L27 0 L36 42"},
    {'X', 24, "M0 42 L24 0 M0 0 L24 42"},
    {'Y', 25, "M0 42 L12.5 21 L25 42 M12.5 21 L12.5 0"},
    {'Z', 24, "M0 42 L24 42 L0 0 L24 0"},
    {'[', 8, "M8 45 L0 45 L0 -9 L8 -9"},
    {'\\', 16, "M0 44 L16 -4"},
    {']', 8, "M0 45 L8 45 L8 -9 L0 -9"},
    {'^', 18, "M0 28 L9 42 L18 28"},
    {'_', 24, "M0 -8 L24 -8"},
    {'`', 6, "M0 44 L6 36"},
    {'a', 23.7f, "A12.7 15 12.7 15 30 330 M23.7 30 L23.7 0"},
    {'b', 23.7f, "M0 44 L0 0 A11 15 12.7 15 150 -150"},
    {'c', 21.2f, "A12 15 12 15 40 320"},
    {'d', 23.7f, "M23.7 44 L23.7 0 A12.7 15 12.7 15 30 330"},
    {'e', 24, "M0 15 L24 15 A12 15 12 15 0 320"},
    {'f', 15, "M6 0 L6 36 A13 36 7 7 180 60 M0 30 L14 30"},
    {'g', 23.7f, "M23.7 30 L23.7 -3 A12 -3 11.7 11 0 -150 A12.7 15 12.7 15 30 330"},
    {'h', 22, "M0 44 L0 0 M0 19 A11 19 11 11 180 0 L22 0"},
    {'i', 0, "M0 30 L0 0 . 0 40"},
    {'j', 6, "M6 30 L6 -8 A0 -8 6 6 0 -135 . 6 40"},
    {'k', 21, "M0 44 L0 0 M20 30 L0 10 M7 17 L21 0"},
    {'l', 6, "M0 44 L0 6 A6 6 6 6 180 270"},
    {'m', 32, "M0 30 L0 0 M0 21 A8 21 8 9 180 0 L16 0 M16 21 A24 21 8 9 180 0 L32 0"},
    {'n', 22, "M0 30 L0 0 M0 19 A11 19 11 11 180 0 L22 0"},
    {'o', 24, "A12 15 12 15 0 360"},
    {'p', 23.7f, "M0 30 L0 -14 A11 15 12.7 15 150 -150"},
    {'q', 23.7f, "M23.7 30 L23.7 -14 A12.7 15 12.7 15 30 330"},
    {'r', 16, "M0 30 L0 0 M0 17 A12 17 12 13 180 65"},
    {'s', 20, "A10 22.5 9.5 7.5 20 270 A10 7.5 10 7.5 90 -160"},
    {'t', 15, "M6 40 L6 6 A12 6 6 6 180 270 L15 0 M0 30 L14 30"},
    {'u', 22, "M0 30 L0 11 A11 11 11 11 180 360 M22 30 L22 0"},
    {'v', 22, "M0 30 L11 0 L22 30"},
    {'w', 32, "M0 30 L8 0 L16 30 L24 0 L32 30"},
    {'x', 21, "M0 30 L21 0 M0 0 L21 30"},
    {'y', 23, "M0 30 L11.5 0 M23 30 L6.1 -14"},
    {'z', 21, "M0 30 L21 30 L0 0 L21 0"},
    {'{', 10,
     "M10 45 A10 40 5 5 90 180 L5 23 A0 23 5 5 0 -90 A0 13 5 5 90 0 L5 -4 A10 -4 5 5 180 270"},
    {'|', 0, "M0 45 L0 -9"},
    {'}', 10,
     "M0 45 A0 40 5 5 90 0 L5 23 A10 23 5 5 180 270 A10 13 5 5 90 180 L5 -4 A0 -4 5 5 0 -90"},
    {'~', 24, "A6 16 6 4 180 0 A18 16 6 4 180 360"},
    /* Latin-1 symbols */
    {0x00B0, 12, "A6 36 6 6 0 360"},                       /* degree */
    {0x00B1, 24, "M0 22 L24 22 M12 10 L12 34 M0 3 L24 3"}, /* plus-minus */
    {0x00B5, 22, MU_PATH},                                 /* micro sign */
    {0x00B7, 0, ". 0 16"},                                 /* middle dot */
    {0x00D7, 22, "M0 5 L22 27 M0 27 L22 5"},               /* multiplication */
    /* Greek capitals */
    {0x0393, 21, "M21 42 L0 42 L0 0"},
    {0x0394, 28, "M0 0 L14 42 L28 0 L0 0"},
    {0x0398, 30, "A15 21 15 21 0 360 M7 21 L23 21"},
    {0x039B, 26, "M0 0 L13 42 L26 0"},
    {0x03A0, 24, "M0 0 L0 42 L24 42 L24 0"},
    {0x03A3, 24, "M24 42 L0 42 L13 21 L0 0 L24 0"},
    {0x03A6, 28, "M14 42 L14 0 A14 21 14 12 0 360"},
    {0x03A8, 28, "M0 42 L0 30 A14 30 14 12 180 360 L28 42 M14 42 L14 0"},
    {0x03A9, 28, OMEGA_PATH},
    /* Greek small letters */
    {0x03B1, 27, "M26 30 L20.53 7.5 A11 15 11 15 -30 -330 L27 0"},
    {0x03B2, 19, "M0 -14 L0 35 A8 35 8 9 180 -90 A8 13 11 13 90 -136.7"},
    {0x03B3, 24, "M0 30 L12 -6 M24 30 L12 -6 A12 -10 3 4 90 450"},
    {0x03B4, 22, "A11 12 11 12 0 360 M7.2 23.3 L4.5 32.75 A11 36 7.5 6.5 210 45"},
    {0x03B5, 22, EPS_PATH},
    {0x03B6, 21, "M4 42 L20 42 L2.53 26.75 A14 17 14 17 145 270 L17 0 A17 -5 4 5 90 -90 L14 -10"},
    {0x03B7, 22, "M0 30 L0 0 M0 19 A11 19 11 11 180 0 L22 -14"},
    {0x03B8, 22, "A11 21 11 21 0 360 M0 21 L22 21"},
    {0x03BA, 20, "M0 30 L0 0 M19 30 L0 12 M6 17.7 L20 0"},
    {0x03BB, 22, "M2 42 L22 0 M11.5 22 L0 0"},
    {0x03BC, 22, MU_PATH},
    {0x03BD, 22, "M0 30 L10 0 A10 30 12 30 -90 0"},
    {0x03BE, 20,
     "M4 42 L19 42 A12 34 8 7 70 270 A12 13.5 12 13.5 90 270 L15 0 A15 -5 4 5 90 -90 L12 -10"},
    {0x03C0, 24, "M-1 30 L25 30 M6 30 L6 0 M18 30 L18 0"},
    {0x03C1, 22, "M0 -14 L0 15 A11 15 11 15 180 540"},
    {0x03C3, 26, "M26 30 L11 30 A11 15 11 15 90 450"},
    {0x03C4, 22, "M0 30 L22 30 M11 30 L11 5 A16 5 5 5 180 270"},
    {0x03C6, 24, PHI_PATH},
    {0x03C8, 24, "M0 30 L0 20 A12 20 12 11 180 360 L24 30 M12 40 L12 -14"},
    {0x03C9, 28, "A7 14 7 14 120 360 A21 14 7 14 180 420"},
    {0x03D5, 24, PHI_PATH}, /* phi symbol */
    {0x03F5, 22, EPS_PATH}, /* lunate epsilon */
    /* symbols */
    {0x2126, 28, OMEGA_PATH},                            /* ohm sign */
    {0x2212, 24, "M0 16 L24 16"},                        /* minus */
    {0x221E, 32, "A8 16 8 7 0 360 A24 16 8 7 -180 180"}, /* infinity */
    {0x2248, 24, "A6 22 6 3 180 0 A18 22 6 3 180 360 A6 10 6 3 180 0 A18 10 6 3 180 360"},
    {0x2264, 22, "M22 34 L0 23 L22 12 M0 3 L22 3"}, /* less or equal */
    {0x2265, 22, "M0 34 L22 23 L0 12 M0 3 L22 3"},  /* greater or equal */
    {0x2329, 10, LANGLE_PATH},                      /* deprecated brackets */
    {0x232A, 10, RANGLE_PATH},
    {0x27E8, 10, LANGLE_PATH}, /* mathematical angle brackets */
    {0x27E9, 10, RANGLE_PATH},
};

#define N_GLYPHS ((int)(sizeof GLYPHS / sizeof GLYPHS[0]))
#define N_ASCII 95

/* Drawn for code points without a glyph and for invalid UTF-8. */
static const glyph MISSING = {0xFFFD, 20, "M0 0 L0 42 L20 42 L20 0 L0 0"};

typedef struct command {
    const char *name;
    unsigned int cp;
} command;

static const command COMMANDS[] = {
    {"alpha", 0x03B1},   {"beta", 0x03B2},       {"gamma", 0x03B3},  {"delta", 0x03B4},
    {"epsilon", 0x03B5}, {"varepsilon", 0x03B5}, {"zeta", 0x03B6},   {"eta", 0x03B7},
    {"theta", 0x03B8},   {"kappa", 0x03BA},      {"lambda", 0x03BB}, {"mu", 0x03BC},
    {"nu", 0x03BD},      {"xi", 0x03BE},         {"pi", 0x03C0},     {"rho", 0x03C1},
    {"sigma", 0x03C3},   {"tau", 0x03C4},        {"phi", 0x03C6},    {"varphi", 0x03C6},
    {"psi", 0x03C8},     {"omega", 0x03C9},      {"Omega", 0x03A9},  {"Phi", 0x03A6},
    {"Lambda", 0x039B},  {"Delta", 0x0394},      {"Sigma", 0x03A3},  {"Gamma", 0x0393},
    {"Psi", 0x03A8},     {"Theta", 0x0398},      {"Pi", 0x03A0},     {"langle", 0x27E8},
    {"rangle", 0x27E9},  {"deg", 0x00B0},        {"times", 0x00D7},  {"cdot", 0x00B7},
    {"pm", 0x00B1},      {"minus", 0x2212},      {"infty", 0x221E},  {"approx", 0x2248},
    {"leq", 0x2264},     {"le", 0x2264},         {"geq", 0x2265},    {"ge", 0x2265},
};

static const glyph *find_glyph(unsigned int cp) {
    if (cp >= 32 && cp <= 126) return &GLYPHS[cp - 32];
    int lo = N_ASCII, hi = N_GLYPHS - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (GLYPHS[mid].cp == cp) return &GLYPHS[mid];
        if (GLYPHS[mid].cp < cp)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return NULL;
}

/* ---- strokes buffer -------------------------------------------------- */

void ds_strokes_init(ds_strokes *s) { memset(s, 0, sizeof *s); }

void ds_strokes_clear(ds_strokes *s) {
    s->n_points = 0;
    s->n_lines = 0;
    if (s->start) s->start[0] = 0;
}

void ds_strokes_free(ds_strokes *s) {
    free(s->xy);
    free(s->start);
    ds_strokes_init(s);
}

/* Makes room for need elements of elem bytes (capacity doubles); 0 or -1. */
static int reserve(void **p, int *cap, int need, size_t elem) {
    if (need <= *cap) return 0;
    if (need > INT_MAX / 2) return -1;
    int n = *cap > 0 ? *cap : 256;
    while (n < need) n *= 2;
    void *q = realloc(*p, (size_t)n * elem);
    if (!q) return -1;
    *p = q;
    *cap = n;
    return 0;
}

/* ---- the engine ------------------------------------------------------ */

typedef enum mode {
    MODE_ADVANCE, /* widths only: no paths are read */
    MODE_MEASURE, /* ink extent, nothing stored */
    MODE_EMIT,    /* strokes appended to out */
    MODE_PLACE    /* glyph origins appended to places */
} mode;

typedef struct sink {
    mode mode;
    ds_strokes *out;
    ds_glyph_places *places;
    float ox, oy;     /* anchor on screen */
    float dx, dy;     /* alignment offset of the pen origin, unrotated */
    float c, s;       /* cos and sin of the angle */
    float ymin, ymax; /* ink extent, y up from the baseline [px] */
    int has_ink, failed;
    int line_start;       /* first point of the open stroke, -1 if none */
    float pen_gx, pen_gy; /* last design point of the open stroke */
    /* the glyph being drawn: pen x, baseline shift (y up) and px per unit */
    float gx0, gshift, gs;
} sink;

static void end_line(sink *k) {
    if (k->line_start < 0) return;
    ds_strokes *o = k->out;
    if (k->mode == MODE_EMIT && !k->failed) {
        if (o->n_points - k->line_start < 2) {
            o->n_points = k->line_start; /* a lone point draws nothing */
        } else if (reserve((void **)&o->start, &o->cap_lines, o->n_lines + 2, sizeof(int)) != 0) {
            k->failed = 1;
        } else {
            o->start[o->n_lines++] = k->line_start;
            o->start[o->n_lines] = o->n_points; /* sentinel */
        }
    }
    k->line_start = -1;
}

static void begin_line(sink *k) {
    end_line(k);
    k->line_start = k->mode == MODE_EMIT ? k->out->n_points : 0;
}

/* Adds design point (gx, gy) of the current glyph to the open stroke. */
/* Where the pen-relative point (lx, ly), y up, lands on the screen:
 * aligned, rotated by the sink's angle, at its anchor. */
static void to_screen(const sink *k, float lx, float ly, float *x, float *y) {
    lx += k->dx;
    ly = k->dy - ly;
    *x = k->ox + lx * k->c + ly * k->s;
    *y = k->oy - lx * k->s + ly * k->c;
}

static void point(sink *k, float gx, float gy) {
    k->pen_gx = gx;
    k->pen_gy = gy;
    float lx = k->gx0 + (BEAR + gx) * k->gs;
    float up = k->gshift + gy * k->gs;
    if (!k->has_ink || up < k->ymin) k->ymin = up;
    if (!k->has_ink || up > k->ymax) k->ymax = up;
    k->has_ink = 1;
    if (k->mode != MODE_EMIT || k->failed) return;
    ds_strokes *o = k->out;
    if (reserve((void **)&o->xy, &o->cap_points, o->n_points + 1, 2 * sizeof(float)) != 0) {
        k->failed = 1;
        return;
    }
    to_screen(k, lx, up, &o->xy[2 * o->n_points], &o->xy[2 * o->n_points + 1]);
    o->n_points++;
}

static void arc(sink *k, float cx, float cy, float rx, float ry, float a0, float a1) {
    const double deg = DS_PI / 180.0;
    double t0 = (double)a0 * deg, span = (double)(a1 - a0) * deg;
    float sx = cx + rx * (float)cos(t0), sy = cy + ry * (float)sin(t0);
    int cont = k->line_start >= 0 && fabsf(sx - k->pen_gx) < 0.1f && fabsf(sy - k->pen_gy) < 0.1f;
    if (!cont) {
        begin_line(k);
        point(k, sx, sy);
    }
    /* segments so that no chord strays more than ARC_TOL px from the curve */
    double r = (double)(rx > ry ? rx : ry) * (double)k->gs;
    double step = r > (double)ARC_TOL ? 2.0 * acos(1.0 - (double)ARC_TOL / r) : 1.6;
    int n = (int)ceil(fabs(span) / step);
    if (n < 2) n = 2;
    if (n > 512) n = 512;
    /* rotate (cos, sin) by a fixed step instead of calling cos/sin n times */
    double d = span / n, cd = cos(d), sd = sin(d), ct = cos(t0), st = sin(t0);
    for (int i = 1; i <= n; i++) {
        double c2 = ct * cd - st * sd;
        st = st * cd + ct * sd;
        ct = c2;
        point(k, cx + rx * (float)ct, cy + ry * (float)st);
    }
}

/* Design-data number: optional '-', digits, optional fraction. */
static const char *number(const char *p, float *v) {
    while (*p == ' ') p++;
    int neg = *p == '-';
    if (neg) p++;
    float x = 0.0f, f = 0.1f;
    while (*p >= '0' && *p <= '9') x = x * 10.0f + (float)(*p++ - '0');
    if (*p == '.') {
        for (p++; *p >= '0' && *p <= '9'; f *= 0.1f) x += f * (float)(*p++ - '0');
    }
    *v = neg ? -x : x;
    return p;
}

static void draw_path(sink *k, const char *p) {
    float v[6];
    for (;;) {
        while (*p == ' ') p++;
        char cmd = *p;
        if (!cmd) break;
        p++;
        int nv = cmd == 'A' ? 6 : 2;
        for (int i = 0; i < nv; i++) p = number(p, &v[i]);
        switch (cmd) {
        case 'M':
            begin_line(k);
            point(k, v[0], v[1]);
            break;
        case 'L': point(k, v[0], v[1]); break;
        case 'A': arc(k, v[0], v[1], v[2], v[3], v[4], v[5]); break;
        default: /* '.': a dot is one short stroke; its round caps make it a
                    disc (one segment, where a ring took a dozen) */
            begin_line(k);
            point(k, v[0], v[1]);
            point(k, v[0] + 2.0f * DOT_R, v[1]);
            break;
        }
    }
    end_line(k);
}

/* Records the glyph whose pen is at x, baseline shifted by `shift`: its
 * origin is where point() puts design point (-BEAR, 0). */
static void place(sink *k, unsigned int cp, float x, float shift, float em) {
    if (k->failed) return;
    ds_glyph_places *o = k->places;
    if (reserve((void **)&o->g, &o->cap, o->n + 1, sizeof *o->g) != 0) {
        k->failed = 1;
        return;
    }
    ds_glyph_place *g = &o->g[o->n++];
    g->cp = cp;
    g->em = em;
    to_screen(k, x, shift, &g->x, &g->y);
}

/* Draws code point cp with its pen at x; returns the advance. */
static float draw_glyph(sink *k, unsigned int cp, float x, float shift, float em) {
    const glyph *g = find_glyph(cp);
    if (!g) g = &MISSING;
    float gs = em / EM;
    if (k->mode == MODE_PLACE) {
        if (*g->path) place(k, cp, x, shift, em);
    } else if (k->mode != MODE_ADVANCE) {
        k->gx0 = x;
        k->gshift = shift;
        k->gs = gs;
        draw_path(k, g->path);
    }
    return (g->w + 2.0f * BEAR) * gs;
}

/* ---- markup tokens ---------------------------------------------------- */

typedef enum tok_kind { T_END, T_GLYPH, T_SUB, T_SUP, T_OPEN, T_CLOSE, T_THIN, T_SPACES } tok_kind;

typedef struct token {
    tok_kind kind;
    unsigned int cp; /* T_GLYPH: the code point; T_SPACES: how many */
} token;

/* One UTF-8 code point; invalid or truncated sequences give U+FFFD and
 * consume one byte.  Never reads past the terminating NUL, because NUL is
 * not a continuation byte. */
static const char *utf8(const char *p, unsigned int *cp) {
    const unsigned char *u = (const unsigned char *)p;
    unsigned int c = u[0];
    int n;
    unsigned int min;
    if (c < 0x80) {
        *cp = c;
        return p + 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
        n = 1, min = 0x80, c &= 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
        n = 2, min = 0x800, c &= 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 3, min = 0x10000, c &= 0x07;
    } else {
        *cp = 0xFFFD;
        return p + 1;
    }
    for (int i = 1; i <= n; i++) {
        if ((u[i] & 0xC0) != 0x80) {
            *cp = 0xFFFD;
            return p + 1;
        }
        c = (c << 6) | (u[i] & 0x3Fu);
    }
    if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) {
        *cp = 0xFFFD;
        return p + 1;
    }
    *cp = c;
    return p + 1 + n;
}

static int is_digit(char ch) { return ch >= '0' && ch <= '9'; }

static int is_letter(char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z'); }

/* A hyphen that is really a minus: a sign before a number ("-3", "10^{-3}",
 * "(-0.5"), a binary operator between spaces ("a - b") or anywhere in a
 * script ("y^{n-1}", which is maths), as TeX math and matplotlib's tick
 * labels draw them.  prev is the previous code point of the current group
 * (0 at its start). */
static int is_minus(const char *p, unsigned int prev, int script) {
    if (script) return 1;
    int word = prev < 128 && (is_letter((char)prev) || is_digit((char)prev) || prev == ')' ||
                              prev == ']' || prev == '.');
    if (!word && (is_digit(p[1]) || (p[1] == '.' && is_digit(p[2])))) return 1;
    return prev == ' ' && p[1] == ' ';
}

static const char *next_token(const char *p, unsigned int prev, int script, token *t) {
    t->cp = 0;
    switch (*p) {
    case '\0': t->kind = T_END; return p;
    case '_': t->kind = T_SUB; return p + 1;
    case '^': t->kind = T_SUP; return p + 1;
    case '{': t->kind = T_OPEN; return p + 1;
    case '}': t->kind = T_CLOSE; return p + 1;
    case ' ': { /* a run at once, so looking past it stays linear */
        const char *q = p;
        while (*q == ' ') q++;
        t->kind = T_SPACES;
        t->cp = (unsigned int)(q - p);
        return q;
    }
    case '-':
        t->kind = T_GLYPH;
        t->cp = is_minus(p, prev, script) ? 0x2212 : '-';
        return p + 1;
    case '\\': break;
    default: t->kind = T_GLYPH; return utf8(p, &t->cp);
    }
    t->kind = T_GLYPH;
    const char *q = p + 1;
    if (*q == ',') {
        t->kind = T_THIN;
        return q + 1;
    }
    if (*q && strchr("\\_^{}$%#& ", *q)) {
        t->cp = (unsigned char)*q;
        return q + 1;
    }
    size_t len = 0;
    while (is_letter(q[len])) len++;
    for (size_t i = 0; len > 0 && i < sizeof COMMANDS / sizeof COMMANDS[0]; i++) {
        if (strncmp(COMMANDS[i].name, q, len) == 0 && COMMANDS[i].name[len] == '\0') {
            t->cp = COMMANDS[i].cp;
            return q + len;
        }
    }
    t->cp = '\\'; /* unknown command, lone or trailing backslash: drawn as is */
    return q;
}

/* ---- layout ---------------------------------------------------------- */

enum { DEPTH = 32 };

typedef struct frame {
    float em, shift; /* size [px] and baseline shift (y up) [px] */
    int script;      /* 0: plain group, else T_SUB or T_SUP */
    int stacked;     /* sits over/under the previous script: ends at max */
    float x0, x_other;
} frame;

typedef struct engine {
    frame st[DEPTH];
    int depth, overflow;
    float pen;
    int last_kind; /* a script just ended: T_SUB or T_SUP, else 0 */
    float last_x0, last_x1;
} engine;

static frame script_frame(engine *e, const frame *parent, int kind) {
    frame f;
    f.em = parent->em * SCRIPT_SCALE;
    float floor_em = e->st[0].em * SCRIPT_MIN;
    if (f.em < floor_em) f.em = floor_em;
    f.script = kind;
    f.stacked = e->last_kind != 0 && e->last_kind != kind;
    float rise = kind == T_SUP ? SUP_RISE : -SUB_DROP;
    if (f.stacked) rise += kind == T_SUP ? STACK_GAP : -STACK_GAP;
    f.shift = parent->shift + rise * parent->em;
    if (f.stacked) {
        e->pen = e->last_x0; /* x_i^2: both scripts start after x */
        f.x_other = e->last_x1;
    } else {
        f.x_other = e->pen;
    }
    f.x0 = e->pen;
    return f;
}

static void end_script(engine *e, const frame *f) {
    if (f->stacked) {
        if (e->pen < f->x_other) e->pen = f->x_other;
        e->last_kind = 0;
    } else {
        e->last_kind = f->script;
        e->last_x0 = f->x0;
        e->last_x1 = e->pen;
    }
}

/* Runs markup through the sink; returns the advance width. */
static float run(const char *m, float size, sink *k) {
    engine e;
    e.st[0] = (frame){size, 0.0f, 0, 0, 0.0f, 0.0f};
    e.depth = 0;
    e.overflow = 0;
    e.pen = 0.0f;
    e.last_kind = 0;
    e.last_x0 = e.last_x1 = 0.0f;
    unsigned int prev = 0;
    const char *p = m;
    token t;
    while (!k->failed) {
        frame *f = &e.st[e.depth];
        const char *q = next_token(p, prev, f->em < size, &t);
        if (t.kind == T_END) break;
        if (t.kind != T_SUB && t.kind != T_SUP) e.last_kind = 0;
        switch (t.kind) {
        case T_GLYPH:
            e.pen += draw_glyph(k, t.cp, e.pen, f->shift, f->em);
            prev = t.cp;
            break;
        case T_THIN: e.pen += THIN_SPACE / EM * f->em; break;
        case T_SPACES: {
            /* TeX math ignores spaces, so "\langle W \rangle" must not pad
             * its brackets; elsewhere spaces are kept as typed */
            token u;
            next_token(q, 0, 0, &u);
            int hug = prev == 0x27E8 || prev == 0x2329 ||
                      (u.kind == T_GLYPH && (u.cp == 0x27E9 || u.cp == 0x232A));
            for (unsigned int i = 0; i < t.cp && !hug; i++)
                e.pen += draw_glyph(k, ' ', e.pen, f->shift, f->em);
            if (!hug) prev = ' ';
            break;
        }
        case T_OPEN:
            if (e.depth + 1 < DEPTH) {
                e.st[e.depth + 1] = *f;
                e.st[e.depth + 1].script = 0;
                e.st[e.depth + 1].stacked = 0;
                e.depth++;
            } else {
                e.overflow++;
            }
            prev = 0;
            break;
        case T_CLOSE:
            if (e.overflow > 0) {
                e.overflow--;
            } else if (e.depth > 0) {
                frame done = e.st[e.depth--];
                if (done.script) end_script(&e, &done);
            } else {
                e.pen += draw_glyph(k, '}', e.pen, f->shift, f->em); /* stray brace */
                prev = '}';
            }
            break;
        default: { /* T_SUB, T_SUP */
            token u;
            const char *r = next_token(q, 0, 1, &u);
            if ((u.kind != T_GLYPH && u.kind != T_OPEN) || e.depth + 1 >= DEPTH) {
                /* nothing to attach to: draw the marker itself */
                unsigned int cp = t.kind == T_SUB ? '_' : '^';
                e.pen += draw_glyph(k, cp, e.pen, f->shift, f->em);
                e.last_kind = 0;
                prev = cp;
                break;
            }
            frame s = script_frame(&e, f, (int)t.kind);
            if (u.kind == T_GLYPH) {
                e.pen += draw_glyph(k, u.cp, e.pen, s.shift, s.em);
                end_script(&e, &s);
                prev = u.cp;
            } else {
                e.st[++e.depth] = s;
                prev = 0;
            }
            q = r;
            break;
        }
        }
        p = q;
    }
    while (e.depth > 0) { /* unclosed groups end with the text */
        frame done = e.st[e.depth--];
        if (done.script) end_script(&e, &done);
        e.last_kind = 0;
    }
    return e.pen;
}

static void sink_init(sink *k, mode md) {
    memset(k, 0, sizeof *k);
    k->mode = md;
    k->c = 1.0f;
    k->line_start = -1;
}

static int valid_size(float size) { return size > 0.0f && size < 1e6f; /* also rejects NaN */ }

ds_text_metrics ds_font_measure(const char *markup, float size) {
    ds_text_metrics tm = {0.0f, 0.0f, 0.0f};
    if (!markup || !valid_size(size)) return tm;
    sink k;
    sink_init(&k, MODE_MEASURE);
    tm.width = run(markup, size, &k);
    if (k.has_ink) {
        tm.ascent = k.ymax > 0.0f ? k.ymax : 0.0f;
        tm.descent = k.ymin < 0.0f ? -k.ymin : 0.0f;
    }
    return tm;
}

static void sink_angle(sink *k, float angle) {
    float a = isfinite(angle) ? angle : 0.0f;
    k->c = cosf(a);
    k->s = sinf(a);
}

/* A sink for `md` with the anchor at (x, y) and the style's alignment
 * and angle. */
static void sink_anchor(sink *k, mode md, const char *markup, float x, float y,
                        const ds_text_style *style) {
    float size = style->size;
    sink_init(k, MODE_ADVANCE);
    float width = run(markup, size, k);

    sink_init(k, md);
    k->ox = x;
    k->oy = y;
    k->dx = style->halign == DS_ALIGN_CENTER  ? -0.5f * width
            : style->halign == DS_ALIGN_RIGHT ? -width
                                              : 0.0f;
    /* font-wide lines, not ink, so labels do not jump with their content */
    k->dy = style->valign == DS_VALIGN_TOP      ? CAP / EM * size
            : style->valign == DS_VALIGN_MIDDLE ? 0.5f * CAP / EM * size
            : style->valign == DS_VALIGN_BOTTOM ? -DESC / EM * size
                                                : 0.0f;
    sink_angle(k, style->angle);
}

/* The sink's strokes end; after a failure, out is as it was (n_points,
 * n_lines).  Returns 0, or -1 if memory ran out. */
static int end_strokes(sink *k, ds_strokes *out, int n_points, int n_lines) {
    end_line(k);
    if (!k->failed) return 0;
    out->n_points = n_points;
    out->n_lines = n_lines;
    if (out->start) out->start[n_lines] = n_points;
    return -1;
}

int ds_font_layout(const char *markup, float x, float y, const ds_text_style *style,
                   ds_strokes *out) {
    if (!markup || !style || !out || !valid_size(style->size)) return 0;
    sink k;
    sink_anchor(&k, MODE_EMIT, markup, x, y, style);
    k.out = out;
    int n_points = out->n_points, n_lines = out->n_lines;
    run(markup, style->size, &k);
    return end_strokes(&k, out, n_points, n_lines);
}

void ds_glyph_places_init(ds_glyph_places *p) { memset(p, 0, sizeof *p); }

void ds_glyph_places_free(ds_glyph_places *p) {
    free(p->g);
    ds_glyph_places_init(p);
}

int ds_font_layout_glyphs(const char *markup, float x, float y, const ds_text_style *style,
                          ds_glyph_places *out) {
    if (!out) return 0;
    out->n = 0;
    if (!markup || !style || !valid_size(style->size)) return 0;
    sink k;
    sink_anchor(&k, MODE_PLACE, markup, x, y, style);
    k.places = out;
    run(markup, style->size, &k);
    if (k.failed) {
        out->n = 0;
        return -1;
    }
    return 0;
}

int ds_font_glyph_strokes(unsigned int cp, float em, float angle, float x, float y,
                          ds_strokes *out) {
    if (!out || !valid_size(em)) return 0;
    sink k;
    sink_init(&k, MODE_EMIT);
    k.out = out;
    k.ox = x;
    k.oy = y;
    sink_angle(&k, angle);
    int n_points = out->n_points, n_lines = out->n_lines;
    draw_glyph(&k, cp, 0.0f, 0.0f, em);
    return end_strokes(&k, out, n_points, n_lines);
}

float ds_font_stroke_width(float size) {
    /* about 0.075 em at display sizes, a regular weight; small text gets a
     * little extra so that anti-aliasing does not fade it to grey */
    if (!valid_size(size)) return 1.0f;
    return 0.065f * size + 0.45f;
}

int ds_font_glyph_count(void) { return N_GLYPHS; }

int ds_font_has_glyph(unsigned int codepoint) {
    const glyph *g = find_glyph(codepoint);
    return g && g->cp == codepoint; /* also catches a misordered table */
}
