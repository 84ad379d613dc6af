/* ds_font: drillscope's own stroke (vector) font and a small TeX-like markup.
 *
 * Text is laid out into polylines (strokes) in pixel units, as a whole
 * (ds_font_layout) or a glyph at a time (ds_font_layout_glyphs and
 * ds_font_glyph_strokes, which the canvas draws from: anti-aliased lines
 * with round caps and joins, ds_font_stroke_width wide).  No GL here: layout is pure geometry, so
 * it is testable without a context.  No state: every function is safe to call from any thread.
 *
 * Glyphs: printable ASCII, the Greek letters below, the symbols below, and
 * U+00B5 (micro), U+2126 (ohm), U+03D5, U+03F5, U+2329/U+232A as aliases.
 * Digits share one advance width, so tick labels line up.
 *
 * Markup (a TeX subset, UTF-8 input):
 *   _x  _{xy}   subscript          ^x  ^{xy}   superscript
 *   \alpha \beta \gamma \delta \epsilon \zeta \eta \theta \kappa \lambda \mu
 *   \nu \xi \pi \rho \sigma \tau \phi \psi \omega \Omega \Phi \Lambda \Delta
 *   \Sigma \Gamma \Psi \Theta \Pi  Greek letters (UTF-8 Greek works too)
 *   \langle \rangle   angle brackets for averages   \deg  degree sign
 *   \times \cdot \pm \minus \infty \approx \leq \geq  symbols
 *   \\ \_ \^ \{ \} \$ \% \# \& \(space)   literal characters
 *   \,   thin space (1/6 em)          {...}   a group (braces not drawn)
 * Plain '<' and '>' are less-than and greater-than.  Unknown commands are
 * drawn literally (so a label never silently loses text), as are a trailing
 * backslash, a stray '}', and a '_' or '^' with nothing after it.  Scripts
 * are 0.7 of their parent's size (not below 0.49); groups nest 31 deep
 * (beyond that '_' and '^' are drawn literally).  x_i^2 stacks the two
 * scripts.  Unlike TeX, spaces are kept as typed (a command does not
 * swallow the space after it), except just inside \langle ... \rangle.
 * A '-' is drawn as a minus sign before a number ("-3", "10^{-3}"), between
 * spaces ("a - b") and anywhere in a script; elsewhere it is a hyphen
 * ("stick-slip").  Invalid UTF-8 bytes and code points without a glyph
 * are drawn as a box.  Text is one line.
 *
 * Coordinates: x to the right, y DOWN (pixel convention), origin at the
 * anchor point given to ds_font_layout; the baseline passes through the
 * anchor for DS_VALIGN_BASELINE. */
#ifndef DS_FONT_H
#define DS_FONT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_halign { DS_ALIGN_LEFT = 0, DS_ALIGN_CENTER = 1, DS_ALIGN_RIGHT = 2 } ds_halign;
typedef enum ds_valign {
    DS_VALIGN_BASELINE = 0, /* anchor on the baseline */
    DS_VALIGN_TOP = 1,      /* anchor at cap height above the baseline */
    DS_VALIGN_MIDDLE = 2,   /* anchor half-way up the cap height */
    DS_VALIGN_BOTTOM = 3    /* anchor at the descender line */
} ds_valign;

/* Polylines produced by layout.  Owned by the caller: ds_strokes_init before
 * first use, ds_strokes_free when done; layout appends (reuse the buffer
 * across calls with ds_strokes_clear to avoid allocation).  Every polyline
 * has at least 2 points (dots are tiny closed rings). */
typedef struct ds_strokes {
    float *xy;  /* point i is (xy[2i], xy[2i+1]) in pixels */
    int *start; /* polyline k is points start[k] .. start[k+1]-1;
                   start[n_lines] == n_points once a line exists */
    int n_points, n_lines;
    int cap_points, cap_lines;
} ds_strokes;

void ds_strokes_init(ds_strokes *s);
void ds_strokes_clear(ds_strokes *s);
void ds_strokes_free(ds_strokes *s);

/* Ascent and descent are those of the stroke centre lines: add half the
 * stroke width for the inked extent. */
typedef struct ds_text_metrics {
    float width;   /* advance width of the whole string [px] */
    float ascent;  /* highest point above the baseline, >= 0 [px] */
    float descent; /* lowest point below the baseline, >= 0 [px] */
} ds_text_metrics;

/* Horizontal alignment uses the advance box (ink sits a side bearing,
 * 1/12 em, inside it); vertical alignment uses the font's fixed lines (cap
 * height 0.7 size, descender 0.233 size), not the ink, so labels in a row
 * share a baseline whatever their letters. */
typedef struct ds_text_style {
    float size; /* em size in pixels (the height of 'H' is 0.7 size) */
    ds_halign halign;
    ds_valign valign;
    float angle; /* rotation in radians, counter-clockwise on screen (pi/2: reads bottom to top) */
} ds_text_style;

/* Measures markup at the style's size (angle and alignment ignored). */
ds_text_metrics ds_font_measure(const char *markup, float size);

/* Lays out markup with the anchor at (x, y) and appends its strokes to out.
 * Returns 0, or -1 if memory ran out (out keeps what it had).  NULL markup,
 * a size that is not positive and finite, or no style lay out nothing. */
int ds_font_layout(const char *markup, float x, float y, const ds_text_style *style,
                   ds_strokes *out);

/* A glyph as ds_font_layout_glyphs places it: its code point, its em size
 * (scripts are smaller) and its origin on screen, the pen on the baseline
 * (rotated with the text).  ds_font_glyph_strokes at that origin gives the
 * strokes ds_font_layout draws for it, so text can be drawn (and its
 * glyphs kept as images) one glyph at a time. */
typedef struct ds_glyph_place {
    unsigned int cp;
    float em;
    float x, y;
} ds_glyph_place;

/* Owned by the caller like ds_strokes: zero it (or ds_glyph_places_init)
 * before first use, ds_glyph_places_free when done. */
typedef struct ds_glyph_places {
    ds_glyph_place *g;
    int n, cap;
} ds_glyph_places;

void ds_glyph_places_init(ds_glyph_places *p);
void ds_glyph_places_free(ds_glyph_places *p);

/* Lays out markup as ds_font_layout does and puts the glyphs that have ink
 * into out (replacing what it held), in drawing order.  Returns 0, or -1 if
 * memory ran out (out is then empty). */
int ds_font_layout_glyphs(const char *markup, float x, float y, const ds_text_style *style,
                          ds_glyph_places *out);

/* Appends the strokes of one glyph of em size `em`, turned by `angle` (as
 * in ds_text_style), with its origin at (x, y).  Returns 0, or -1 if memory
 * ran out (out keeps what it had). */
int ds_font_glyph_strokes(unsigned int cp, float em, float angle, float x, float y,
                          ds_strokes *out);

/* Recommended stroke width in pixels for text of this size: a regular
 * weight, about 0.075 size at display sizes, a little heavier below 16 px so
 * that small labels do not fade to grey. */
float ds_font_stroke_width(float size);

/* Number of glyphs the font defines, and whether a code point has one
 * (used by tests for coverage). */
int ds_font_glyph_count(void);
int ds_font_has_glyph(unsigned int codepoint);

#ifdef __cplusplus
}
#endif
#endif
