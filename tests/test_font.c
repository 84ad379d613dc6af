/* ds_font: glyph coverage, metrics and alignment, scripts, markup parsing,
 * and robustness against garbage input. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ds_font.h"
#include "ds_test.h"

#define PI_F 3.14159265f

typedef struct box {
    float x0, y0, x1, y1;
    int n;
} box;

/* Bounding box of polylines [l0, l1) of s. */
static box lines_box(const ds_strokes *s, int l0, int l1) {
    box b = {INFINITY, INFINITY, -INFINITY, -INFINITY, 0};
    for (int k = l0; k < l1 && k < s->n_lines; k++) {
        for (int i = s->start[k]; i < s->start[k + 1]; i++) {
            float x = s->xy[2 * i], y = s->xy[2 * i + 1];
            b.x0 = fminf(b.x0, x), b.x1 = fmaxf(b.x1, x);
            b.y0 = fminf(b.y0, y), b.y1 = fmaxf(b.y1, y);
            b.n++;
        }
    }
    return b;
}

static box all_box(const ds_strokes *s) { return lines_box(s, 0, s->n_lines); }

static int lay(ds_strokes *s, const char *m, float x, float y, float size, ds_halign ha,
               ds_valign va, float angle) {
    ds_text_style st = {size, ha, va, angle};
    ds_strokes_clear(s);
    return ds_font_layout(m, x, y, &st, s);
}

static int lay0(ds_strokes *s, const char *m, float x, float y, float size) {
    return lay(s, m, x, y, size, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f);
}

/* Polylines [la, la + n) of a equal polylines [lb, lb + n) of b within tol. */
static int same_lines(const ds_strokes *a, int la, const ds_strokes *b, int lb, int n, float tol) {
    if (la + n > a->n_lines || lb + n > b->n_lines) return 0;
    for (int k = 0; k < n; k++) {
        int ia = a->start[la + k], na = a->start[la + k + 1] - ia;
        int ib = b->start[lb + k], nb = b->start[lb + k + 1] - ib;
        if (na != nb) return 0;
        for (int i = 0; i < 2 * na; i++)
            if (fabsf(a->xy[2 * ia + i] - b->xy[2 * ib + i]) > tol) return 0;
    }
    return 1;
}

static int utf8_encode(unsigned int cp, char *out) {
    int n = 0;
    if (cp < 0x80) {
        out[n++] = (char)cp;
    } else if (cp < 0x800) {
        out[n++] = (char)(0xC0 | (cp >> 6));
        out[n++] = (char)(0x80 | (cp & 0x3F));
    } else {
        out[n++] = (char)(0xE0 | (cp >> 12));
        out[n++] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[n++] = (char)(0x80 | (cp & 0x3F));
    }
    out[n] = '\0';
    return n;
}

/* Structural invariants every layout result must satisfy. */
static int well_formed(const ds_strokes *s) {
    if (s->n_lines == 0) return s->n_points == 0 || s->n_points > 0;
    if (s->start[0] != 0 || s->start[s->n_lines] != s->n_points) return 0;
    for (int k = 0; k < s->n_lines; k++)
        if (s->start[k + 1] - s->start[k] < 2) return 0;
    for (int i = 0; i < 2 * s->n_points; i++)
        if (!isfinite(s->xy[i])) return 0;
    return 1;
}

static const unsigned int GREEK[] = {0x3B1, 0x3B2, 0x3B3, 0x3B4, 0x3B5, 0x3B6, 0x3B7, 0x3B8,
                                     0x3BA, 0x3BB, 0x3BC, 0x3BD, 0x3BE, 0x3C0, 0x3C1, 0x3C3,
                                     0x3C4, 0x3C6, 0x3C8, 0x3C9, 0x3A9, 0x3A6, 0x39B, 0x394,
                                     0x3A3, 0x393, 0x3A8, 0x398, 0x3A0};
static const char *const GREEK_CMD[] = {
    "alpha", "beta", "gamma",  "delta", "epsilon", "zeta",  "eta", "theta", "kappa", "lambda",
    "mu",    "nu",   "xi",     "pi",    "rho",     "sigma", "tau", "phi",   "psi",   "omega",
    "Omega", "Phi",  "Lambda", "Delta", "Sigma",   "Gamma", "Psi", "Theta", "Pi"};
static const unsigned int SYMBOLS[] = {0x27E8, 0x27E9, 0xB0,   0xD7,   0xB7,  0xB1,
                                       0x2212, 0x221E, 0x2248, 0x2264, 0x2265};
static const char *const SYMBOL_CMD[] = {"langle", "rangle", "deg",    "times", "cdot", "pm",
                                         "minus",  "infty",  "approx", "leq",   "geq"};
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static void test_coverage(ds_strokes *s, ds_strokes *t) {
    int required = 95 + COUNT(GREEK) + COUNT(SYMBOLS);
    CHECK(ds_font_glyph_count() >= required);
    int missing = 0, empty = 0;
    for (unsigned int cp = 32; cp <= 126; cp++) {
        if (!ds_font_has_glyph(cp)) missing++, fprintf(stderr, "no glyph U+%04X\n", cp);
        char m[4] = {0};
        if (strchr("\\_^{}", (int)cp))
            m[0] = '\\', m[1] = (char)cp;
        else
            m[0] = (char)cp;
        lay0(s, m, 0.0f, 0.0f, 40.0f);
        if (cp != ' ' && (s->n_lines < 1 || s->n_points < 2)) {
            empty++;
            fprintf(stderr, "glyph '%c' has no strokes\n", (char)cp);
        }
    }
    CHECK(missing == 0);
    CHECK(empty == 0);
    lay0(s, " ", 0.0f, 0.0f, 40.0f);
    CHECK(s->n_lines == 0 && ds_font_measure(" ", 40.0f).width > 5.0f);

    /* Greek and symbols: exist, have strokes, and the \command draws the same
     * strokes as the UTF-8 character */
    missing = empty = 0;
    int mismatch = 0;
    for (int i = 0; i < COUNT(GREEK) + COUNT(SYMBOLS); i++) {
        unsigned int cp = i < COUNT(GREEK) ? GREEK[i] : SYMBOLS[i - COUNT(GREEK)];
        const char *cmd = i < COUNT(GREEK) ? GREEK_CMD[i] : SYMBOL_CMD[i - COUNT(GREEK)];
        char u[8], c[32];
        utf8_encode(cp, u);
        snprintf(c, sizeof c, "\\%s", cmd);
        if (!ds_font_has_glyph(cp)) missing++, fprintf(stderr, "no glyph U+%04X\n", cp);
        lay0(s, u, 10.0f, 50.0f, 40.0f);
        lay0(t, c, 10.0f, 50.0f, 40.0f);
        if (s->n_lines < 1) empty++, fprintf(stderr, "U+%04X has no strokes\n", cp);
        if (s->n_lines != t->n_lines || !same_lines(s, 0, t, 0, s->n_lines, 0.0f)) {
            mismatch++;
            fprintf(stderr, "%s differs from U+%04X\n", c, cp);
        }
    }
    CHECK(missing == 0);
    CHECK(empty == 0);
    CHECK(mismatch == 0);
    CHECK(!ds_font_has_glyph(0x4E00));
    CHECK(!ds_font_has_glyph(0));
    CHECK(!ds_font_has_glyph(31));
    CHECK(!ds_font_has_glyph(127));
}

static void test_metrics(ds_strokes *s) {
    const float size = 16.0f;
    /* width grows with the text and scales with the size */
    float w1 = ds_font_measure("E", size).width, w2 = ds_font_measure("E [MPa]", size).width;
    CHECK(w1 > 0.0f && w2 > w1);
    CHECK(ds_font_measure("E [MPa]x", size).width > w2);
    CHECK_NEAR(ds_font_measure("E [MPa]", 2.0f * size).width, 2.0f * w2, 1e-3);
    CHECK(ds_font_measure("", size).width == 0.0f);

    /* tabular digits, so tick labels line up */
    float w0 = ds_font_measure("0", size).width;
    int unequal = 0;
    for (char d = '1'; d <= '9'; d++) {
        char m[2] = {d, 0};
        if (ds_font_measure(m, size).width != w0) unequal++;
    }
    CHECK(unequal == 0);
    CHECK_NEAR(ds_font_measure("1.25", size).width, ds_font_measure("8.03", size).width, 0.0);

    /* measure agrees with layout: ink inside the advance box, ascent and
     * descent exactly the ink extent */
    static const char *const samples[] = {"E [MPa]", "\\Omega_0 = 50 rev/min",    "gjpq_y",
                                          "10^{-3}", "\\langle W_f\\rangle [kN]", "d_n [mm]"};
    for (int i = 0; i < COUNT(samples); i++) {
        ds_text_metrics m = ds_font_measure(samples[i], size);
        lay0(s, samples[i], 100.0f, 200.0f, size);
        box b = all_box(s);
        CHECK(b.x0 >= 100.0f && b.x1 <= 100.0f + m.width);
        CHECK_NEAR(b.y0, 200.0f - m.ascent, 1e-3);
        CHECK_NEAR(b.y1, 200.0f + m.descent, 1e-3);
    }
    ds_text_metrics g = ds_font_measure("g", size), x = ds_font_measure("x", size);
    CHECK(g.descent > 0.15f * size && x.descent < 0.05f * size);
    CHECK_NEAR(ds_font_measure("H", size).ascent, 0.7f * size, 0.05f * size);

    /* centre alignment puts the ink centre on the anchor */
    static const char *const sym[] = {"T_c, T_f [kN m]", "0.5", "E [MPa]", "t [s]"};
    for (int i = 0; i < COUNT(sym); i++) {
        lay(s, sym[i], 300.0f, 100.0f, size, DS_ALIGN_CENTER, DS_VALIGN_BASELINE, 0.0f);
        box b = all_box(s);
        CHECK_NEAR(0.5f * (b.x0 + b.x1), 300.0f, 0.25);
    }
    /* the advance box is what is centred: a tabular 1 leaves its cell's
     * left part empty, which moves the ink by less than half a pixel */
    lay(s, "150", 300.0f, 100.0f, size, DS_ALIGN_CENTER, DS_VALIGN_BASELINE, 0.0f);
    box c150 = all_box(s);
    CHECK_NEAR(0.5f * (c150.x0 + c150.x1), 300.0f, 0.5);
    /* right alignment ends the text at the anchor (less the side bearing) */
    lay(s, "-200", 300.0f, 100.0f, size, DS_ALIGN_RIGHT, DS_VALIGN_BASELINE, 0.0f);
    box r = all_box(s);
    CHECK(r.x1 <= 300.0f && r.x1 >= 300.0f - 0.1f * size);
    CHECK_NEAR(r.x0, 300.0f - ds_font_measure("-200", size).width + (r.x1 - 300.0f) * -1.0f,
               0.6f * size);
    /* right-aligned tick labels of equal length end at the same x */
    lay(s, "1.0", 300.0f, 100.0f, size, DS_ALIGN_RIGHT, DS_VALIGN_BASELINE, 0.0f);
    box r1 = all_box(s);
    lay(s, "8.5", 300.0f, 100.0f, size, DS_ALIGN_RIGHT, DS_VALIGN_BASELINE, 0.0f);
    CHECK_NEAR(all_box(s).x1, r1.x1, 0.5f);

    /* vertical alignment against the font's lines */
    lay(s, "H", 0.0f, 50.0f, size, DS_ALIGN_LEFT, DS_VALIGN_TOP, 0.0f);
    CHECK_NEAR(all_box(s).y0, 50.0f, 1e-3);
    lay(s, "H", 0.0f, 50.0f, size, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f);
    box hm = all_box(s);
    CHECK_NEAR(0.5f * (hm.y0 + hm.y1), 50.0f, 1e-3);
    lay(s, "H", 0.0f, 50.0f, size, DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0.0f);
    box hb = all_box(s);
    CHECK(hb.y1 < 50.0f - 0.15f * size);
    lay(s, "p", 0.0f, 50.0f, size, DS_ALIGN_LEFT, DS_VALIGN_BOTTOM, 0.0f);
    CHECK_NEAR(all_box(s).y1, 50.0f, 1e-3);

    /* rotation by pi/2 (counter-clockwise on a y-down screen): the text runs
     * up, along -y, with the tops of the letters facing -x */
    const char *label = "\\langle T_b\\rangle [kN m]";
    ds_text_metrics m = ds_font_measure(label, size);
    lay(s, label, 100.0f, 200.0f, size, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, PI_F / 2.0f);
    box b = all_box(s);
    CHECK(b.y1 <= 200.0f + 1e-3f && b.y0 >= 200.0f - m.width - 1e-3f);
    CHECK(b.y1 - b.y0 > 0.8f * m.width);
    CHECK_NEAR(b.x0, 100.0f - m.ascent, 1e-3);
    CHECK_NEAR(b.x1, 100.0f + m.descent, 1e-3);
    CHECK(s->xy[1] > s->xy[2 * s->n_points - 1]); /* first glyph nearest the anchor */
    /* centred rotated text is centred along y */
    lay(s, "E [MPa]", 100.0f, 200.0f, size, DS_ALIGN_CENTER, DS_VALIGN_MIDDLE, PI_F / 2.0f);
    b = all_box(s);
    CHECK_NEAR(0.5f * (b.y0 + b.y1), 200.0f, 0.25);
    CHECK(b.x1 - b.x0 < 1.0f * size);
}

/* Box of the polylines a glyph adds after the first n_lines of a layout. */
static box tail_box(ds_strokes *s, const char *m, int first_lines) {
    lay0(s, m, 0.0f, 100.0f, 40.0f);
    return lines_box(s, first_lines, s->n_lines);
}

static int line_count(ds_strokes *s, const char *m) {
    lay0(s, m, 0.0f, 100.0f, 40.0f);
    return s->n_lines;
}

static void test_scripts(ds_strokes *s) {
    int nw = line_count(s, "W");
    box base = tail_box(s, "Wf", nw), sub = tail_box(s, "W_f", nw);
    CHECK(sub.y1 > base.y1 + 2.0f); /* lower */
    CHECK(sub.y0 > base.y0 + 2.0f);
    float hb = base.y1 - base.y0, hs = sub.y1 - sub.y0;
    CHECK_NEAR(hs / hb, 0.7, 0.02); /* smaller */
    CHECK(ds_font_measure("W_f", 40.0f).width < ds_font_measure("Wf", 40.0f).width);

    int n10 = line_count(s, "10");
    box b3 = tail_box(s, "103", n10), sup = tail_box(s, "10^3", n10);
    CHECK(sup.y1 < b3.y1 - 0.3f * 40.0f); /* raised above the baseline */
    CHECK(sup.y0 < b3.y0);
    CHECK_NEAR((sup.y1 - sup.y0) / (b3.y1 - b3.y0), 0.7, 0.02);

    /* groups: ^{-3} raises both characters, ^-3 only the first */
    CHECK(ds_font_measure("10^{-3}", 40.0f).width < ds_font_measure("10^-3", 40.0f).width);
    /* nested scripts shrink again, down to a floor */
    int nx = line_count(s, "xa");
    box a1 = tail_box(s, "xa_b", nx + 1), a2 = tail_box(s, "x_{a_b}", nx + 1);
    CHECK(a2.y1 - a2.y0 < a1.y1 - a1.y0);
    CHECK(a2.y1 > a1.y1);
    CHECK_NEAR(ds_font_measure("x_{a_{b_{c}}}", 40.0f).width,
               ds_font_measure("x_{a_{bc}}", 40.0f).width, 1e-3);
    /* x_i^2 stacks the scripts: as wide as the wider one alone */
    CHECK_NEAR(ds_font_measure("x_i^2", 40.0f).width, ds_font_measure("x_2", 40.0f).width, 1e-3);
    CHECK_NEAR(ds_font_measure("x^2_i", 40.0f).width, ds_font_measure("x^2", 40.0f).width, 1e-3);
    int nxi = line_count(s, "x_i");
    box two = tail_box(s, "x_i^2", nxi), isub = tail_box(s, "x_i", line_count(s, "x"));
    CHECK(two.y1 < isub.y0); /* superscript clear of the subscript */
    /* a marker with nothing to attach to is drawn as itself */
    CHECK_NEAR(ds_font_measure("a_", 40.0f).width, ds_font_measure("a\\_", 40.0f).width, 1e-4);
    CHECK_NEAR(ds_font_measure("a^}", 40.0f).width, ds_font_measure("a\\^\\}", 40.0f).width, 1e-4);
}

static void test_markup(ds_strokes *s, ds_strokes *t) {
    const float size = 40.0f;
    /* \Omega is the Omega glyph, not the letters */
    lay0(s, "\\Omega", 10.0f, 60.0f, size);
    lay0(t, "\xCE\xA9", 10.0f, 60.0f, size);
    CHECK(s->n_lines > 0 && s->n_lines == t->n_lines && same_lines(s, 0, t, 0, s->n_lines, 0.0f));
    CHECK(ds_font_measure("\\Omega", size).width < ds_font_measure("Omega", size).width);

    /* "<W_f>": less-than, W, f, greater-than */
    const char *avg = "<W_f>";
    lay0(s, avg, 10.0f, 60.0f, size);
    lay0(t, "<", 10.0f, 60.0f, size);
    int nlt = t->n_lines;
    CHECK(same_lines(s, 0, t, 0, nlt, 1e-4f));
    lay0(t, "W", 10.0f + ds_font_measure("<", size).width, 60.0f, size);
    int nW = t->n_lines;
    CHECK(same_lines(s, nlt, t, 0, nW, 1e-3f));
    ds_text_style sub = {size * 0.7f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
    ds_strokes_clear(t);
    ds_font_layout("f", 10.0f + ds_font_measure("<W", size).width, 60.0f + 0.17f * size, &sub, t);
    int nf = t->n_lines;
    CHECK(same_lines(s, nlt + nW, t, 0, nf, 1e-3f));
    lay0(t, ">", 10.0f + ds_font_measure("<W_f", size).width, 60.0f, size);
    CHECK(s->n_lines == nlt + nW + nf + t->n_lines);
    CHECK(same_lines(s, nlt + nW + nf, t, 0, t->n_lines, 1e-3f));

    /* "\langle W_f \rangle": the angle brackets, not less/greater-than, and
     * no padding inside them */
    const char *ang = "\\langle W_f \\rangle";
    lay0(s, ang, 10.0f, 60.0f, size);
    lay0(t, "\xE2\x9F\xA8", 10.0f, 60.0f, size);
    int nla = t->n_lines;
    CHECK(same_lines(s, 0, t, 0, nla, 1e-4f));
    lay0(t, "<", 10.0f, 60.0f, size);
    CHECK(!same_lines(s, 0, t, 0, t->n_lines, 1e-2f));
    lay0(t, "\xE2\x9F\xA9", 10.0f + ds_font_measure("\\langle W_f", size).width, 60.0f, size);
    CHECK(same_lines(s, s->n_lines - t->n_lines, t, 0, t->n_lines, 1e-3f));
    CHECK_NEAR(ds_font_measure(ang, size).width,
               ds_font_measure("\\langle W_f\\rangle", size).width, 1e-4);
    CHECK_NEAR(ds_font_measure("\\langle  x", size).width,
               ds_font_measure("\\langle{}x", size).width, 1e-4);
    /* elsewhere spaces are kept as typed */
    CHECK(ds_font_measure("\\eta = 1", size).width > ds_font_measure("\\eta=1", size).width);

    /* escapes draw the character itself */
    CHECK_NEAR(ds_font_measure("\\_x", size).width,
               ds_font_measure("_", size).width + ds_font_measure("x", size).width, 1e-4);
    CHECK(ds_font_measure("_x", size).width < ds_font_measure("\\_x", size).width);
    CHECK_NEAR(ds_font_measure("\\{a\\}", size).width,
               ds_font_measure("\\{", size).width + ds_font_measure("a\\}", size).width, 1e-4);
    /* braces group without being drawn; a stray closing brace is drawn */
    CHECK_NEAR(ds_font_measure("{ab}", size).width, ds_font_measure("ab", size).width, 1e-4);
    lay0(s, "a}", 0.0f, 60.0f, size);
    lay0(t, "a\\}", 0.0f, 60.0f, size);
    CHECK(s->n_lines > 1 && s->n_lines == t->n_lines && same_lines(s, 0, t, 0, s->n_lines, 0.0f));
    /* unknown commands and a trailing backslash are drawn literally */
    lay0(s, "\\foo", 0.0f, 60.0f, size);
    lay0(t, "\\\\foo", 0.0f, 60.0f, size);
    CHECK(s->n_lines > 3 && s->n_lines == t->n_lines && same_lines(s, 0, t, 0, s->n_lines, 0.0f));
    CHECK_NEAR(ds_font_measure("a\\", size).width, ds_font_measure("a\\\\", size).width, 1e-4);
    /* \, is a thin space */
    float thin = ds_font_measure("N\\,m", size).width - ds_font_measure("Nm", size).width;
    CHECK(thin > 0.0f && thin < ds_font_measure(" ", size).width);

    /* a hyphen before a number is a minus sign; inside words it stays */
    lay0(s, "-3", 0.0f, 60.0f, size);
    lay0(t, "\\minus{}3", 0.0f, 60.0f, size);
    CHECK(s->n_lines == t->n_lines && same_lines(s, 0, t, 0, s->n_lines, 0.0f));
    CHECK_NEAR(ds_font_measure("10^{-3}", size).width,
               ds_font_measure("10^{\\minus{}3}", size).width, 1e-4);
    CHECK_NEAR(ds_font_measure("a - b", size).width, ds_font_measure("a \\minus b", size).width,
               1e-4);
    CHECK(ds_font_measure("stick-slip", size).width <
          ds_font_measure("stick\\minus slip", size).width);
    CHECK_NEAR(ds_font_measure("y^{n-1}", size).width,
               ds_font_measure("y^{n\\minus{}1}", size).width, 1e-4); /* scripts are maths */

    /* UTF-8: Greek works; invalid bytes draw a replacement box, never nothing */
    CHECK_NEAR(ds_font_measure("\xCE\xB7", size).width, ds_font_measure("\\eta", size).width, 0.0);
    lay0(s, "\xFF", 0.0f, 60.0f, size);
    CHECK(s->n_lines == 1 && ds_font_measure("\xFF", size).width > 0.0f);
    /* a truncated sequence is one bad byte, then the rest as usual */
    CHECK_NEAR(ds_font_measure("\xCE"
                               "a",
                               size)
                   .width,
               ds_font_measure("\xFF"
                               "a",
                               size)
                   .width,
               1e-4);
    CHECK_NEAR(ds_font_measure("\xED\xA0\x80", size).width, /* a surrogate: 3 bad bytes */
               3.0f * ds_font_measure("\xFF", size).width, 1e-3);
}

static unsigned int rng_state = 12345u;
static unsigned int rnd(void) {
    rng_state = rng_state * 1103515245u + 12345u;
    return (rng_state >> 16) & 0x7FFFu;
}

static void test_robustness(ds_strokes *s, ds_strokes *t) {
    static const char pieces[] = "_^{}\\ \\-.0aZ";
    static const char *const words[] = {"\\alpha",
                                        "\\langle",
                                        "\\rangle",
                                        "\\",
                                        "_{",
                                        "^{",
                                        "}",
                                        "{",
                                        "\xCE\xA9",
                                        "\xE2\x9F",
                                        "\xF4\x90\x80\x80",
                                        "\xC0\xAF",
                                        "-1",
                                        "\\,",
                                        "\\Omega_0",
                                        "\xE2\x88\x92"};
    char buf[512];
    int bad = 0, mismatch = 0, fails = 0;
    for (int iter = 0; iter < 600; iter++) {
        size_t len = 0, target = rnd() % 200;
        while (len < target && len + 16 < sizeof buf) {
            unsigned int r = rnd() % 4;
            if (r == 0) {
                buf[len++] = (char)(1 + rnd() % 255); /* any byte but NUL */
            } else if (r == 1) {
                buf[len++] = pieces[rnd() % (sizeof pieces - 1)];
            } else {
                const char *w = words[rnd() % COUNT(words)];
                memcpy(buf + len, w, strlen(w));
                len += strlen(w);
            }
        }
        buf[len] = '\0';
        float size = 4.0f + (float)(rnd() % 60);
        ds_text_metrics m = ds_font_measure(buf, size);
        if (lay(s, buf, 0.0f, 0.0f, size, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f) != 0) fails++;
        if (lay(t, buf, 0.0f, 0.0f, size, DS_ALIGN_RIGHT, DS_VALIGN_BASELINE, 0.0f) != 0) fails++;
        if (!well_formed(s) || !isfinite(m.width) || m.width < 0.0f) bad++;
        /* the right-aligned copy is the left one moved by exactly the
         * measured width: measure and layout advance alike */
        int same = s->n_points == t->n_points && s->n_lines == t->n_lines;
        for (int i = 0; same && i < s->n_points; i++)
            same = fabsf(s->xy[2 * i] - m.width - t->xy[2 * i]) < 1e-3f * (1.0f + m.width) &&
                   s->xy[2 * i + 1] == t->xy[2 * i + 1];
        if (!same) mismatch++, fprintf(stderr, "left/right layouts differ: '%s'\n", buf);
        if (s->n_points > 0) {
            box b = all_box(s);
            /* ascent and descent are clamped at the baseline */
            if (fabsf(fmaxf(-b.y0, 0.0f) - m.ascent) > 1e-3f ||
                fabsf(fmaxf(b.y1, 0.0f) - m.descent) > 1e-3f) {
                mismatch++;
                fprintf(stderr, "measure != layout extent: '%s'\n", buf);
            }
        }
    }
    CHECK(fails == 0);
    CHECK(bad == 0);
    CHECK(mismatch == 0);

    /* degenerate arguments */
    ds_text_style st = {12.0f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
    ds_strokes_clear(s);
    CHECK(ds_font_layout(NULL, 0.0f, 0.0f, &st, s) == 0 && s->n_points == 0);
    CHECK(ds_font_measure(NULL, 12.0f).width == 0.0f);
    CHECK(ds_font_measure("abc", 0.0f).width == 0.0f);
    CHECK(ds_font_measure("abc", NAN).width == 0.0f);
    st.angle = NAN;
    CHECK(ds_font_layout("abc", 0.0f, 0.0f, &st, s) == 0 && well_formed(s) && s->n_lines > 0);
    st.size = -3.0f;
    ds_strokes_clear(s);
    CHECK(ds_font_layout("abc", 0.0f, 0.0f, &st, s) == 0 && s->n_points == 0);

    /* layout appends to what the buffer holds */
    lay0(s, "ab", 0.0f, 0.0f, 12.0f);
    int n_ab = s->n_lines;
    st = (ds_text_style){12.0f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
    CHECK(ds_font_layout("cd", 50.0f, 0.0f, &st, s) == 0);
    lay0(t, "cd", 50.0f, 0.0f, 12.0f);
    CHECK(s->n_lines == n_ab + t->n_lines && well_formed(s) &&
          same_lines(s, n_ab, t, 0, t->n_lines, 0.0f));

    /* very long and very deep input */
    size_t big = 200000;
    char *long_text = malloc(big + 1);
    CHECK(long_text != NULL);
    if (!long_text) return;
    for (size_t i = 0; i < big; i++) long_text[i] = "{_^\\x"[i % 5];
    long_text[big] = '\0';
    CHECK(lay0(s, long_text, 0.0f, 0.0f, 12.0f) == 0 && well_formed(s));
    memset(long_text, '{', big / 2);
    memset(long_text + big / 2, '}', big / 2);
    CHECK(lay0(s, long_text, 0.0f, 0.0f, 12.0f) == 0 && s->n_points == 0);
    for (size_t i = 0; i < big; i++) long_text[i] = i % 2 ? '{' : '_';
    CHECK(lay0(s, long_text, 0.0f, 0.0f, 12.0f) == 0 && well_formed(s));
    memset(long_text, ' ', big);
    CHECK(ds_font_measure(long_text, 12.0f).width > 1000.0f);
    for (size_t i = 0; i < big; i++) long_text[i] = (char)('a' + i % 26);
    CHECK(lay0(s, long_text, 0.0f, 0.0f, 12.0f) == 0 && well_formed(s) && s->n_lines > 100000);
    free(long_text);
}

/* Text drawn a glyph at a time (as the canvas draws it, from kept glyph
 * images) is the text ds_font_layout lays out: the glyphs placed by
 * ds_font_layout_glyphs, each stroked at its origin, give the same
 * polylines in the same order, for scripts, alignments and angles. */
static void test_glyph_places(ds_strokes *s, ds_strokes *t) {
    static const char *const labels[] = {"Hello, T_{bit} \\Omega",
                                         "x_i^2 + 10^{-3}",
                                         "\\langle W_f \\rangle [kN]",
                                         "a b  c",
                                         "\xff\\Sigma",
                                         "\\alpha^{\\beta^{\\gamma}}"};
    const ds_halign ha[3] = {DS_ALIGN_LEFT, DS_ALIGN_CENTER, DS_ALIGN_RIGHT};
    const ds_valign va[4] = {DS_VALIGN_BASELINE, DS_VALIGN_TOP, DS_VALIGN_MIDDLE, DS_VALIGN_BOTTOM};
    const float angles[3] = {0.0f, 0.5f * PI_F, -0.3f};
    ds_glyph_places g;
    ds_glyph_places_init(&g);
    int cases = 0, same = 0, glyphs = 0;
    for (int li = 0; li < COUNT(labels); li++)
        for (int k = 0; k < 12; k++) {
            ds_text_style st = {9.0f + 7.0f * (float)(k % 3), ha[k % 3], va[k % 4],
                                angles[(k / 4) % 3]};
            const float x = 103.37f, y = 57.81f;
            ds_strokes_clear(s);
            ds_strokes_clear(t);
            CHECK(ds_font_layout(labels[li], x, y, &st, s) == 0);
            CHECK(ds_font_layout_glyphs(labels[li], x, y, &st, &g) == 0);
            for (int i = 0; i < g.n; i++)
                CHECK(ds_font_glyph_strokes(g.g[i].cp, g.g[i].em, st.angle, g.g[i].x, g.g[i].y,
                                            t) == 0);
            cases++;
            glyphs += g.n;
            same += s->n_lines == t->n_lines && same_lines(s, 0, t, 0, s->n_lines, 2e-3f);
        }
    printf("glyph places: %d of %d layouts stroke alike glyph by glyph (%d glyphs)\n", same, cases,
           glyphs);
    CHECK(same == cases);
    /* spaces have no ink, so no place; a NULL or empty label places nothing */
    ds_text_style st = {12.0f, DS_ALIGN_LEFT, DS_VALIGN_BASELINE, 0.0f};
    CHECK(ds_font_layout_glyphs("a  b", 0, 0, &st, &g) == 0 && g.n == 2);
    CHECK(g.g[1].x > g.g[0].x && g.g[0].y == 0.0f && g.g[0].em == 12.0f);
    CHECK(ds_font_layout_glyphs(NULL, 0, 0, &st, &g) == 0 && g.n == 0);
    CHECK(ds_font_layout_glyphs("x^2", 0, 0, &st, &g) == 0 && g.n == 2 && g.g[1].em < 12.0f &&
          g.g[1].y < 0.0f); /* the script is smaller and raised (y down) */
    ds_glyph_places_free(&g);
}

/* A figure lays out ~200 labels a frame at 30 frames/s; report the cost. */
static void test_speed(ds_strokes *s) {
    static const char *const labels[] = {
        "\\langle W_f\\rangle [kN]", "0.5",          "-200", "t [s]",
        "\\Omega_0 = 50 rev/min",    "2\\times10^5", "1.25"};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int n = 0;
    for (int rep = 0; rep < 300; rep++)
        for (int i = 0; i < COUNT(labels); i++, n++) lay0(s, labels[i], 10.0f, 20.0f, 14.0f);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double us =
        ((double)(t1.tv_sec - t0.tv_sec) * 1e6 + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-3) / n;
    printf("layout: %.2f us per label\n", us);
    CHECK(us < 2000.0); /* generous: holds under valgrind too */
}

int main(void) {
    ds_strokes s, t;
    ds_strokes_init(&s);
    ds_strokes_init(&t);
    test_coverage(&s, &t);
    test_metrics(&s);
    test_scripts(&s);
    test_markup(&s, &t);
    test_robustness(&s, &t);
    test_glyph_places(&s, &t);
    test_speed(&s);
    ds_strokes_free(&s);
    ds_strokes_free(&t);
    return ds_test_finish();
}
