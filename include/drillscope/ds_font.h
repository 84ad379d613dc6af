/* ds_font: drillscope's own stroke (vector) font and a small TeX-like markup.
 *
 * Text is laid out into polylines (strokes) in pixel units; the canvas draws
 * them as anti-aliased lines.  No GL here: layout is pure geometry, so it is
 * testable without a context.
 *
 * Markup (a TeX subset, UTF-8 input):
 *   _x  _{xy}   subscript          ^x  ^{xy}   superscript
 *   \alpha \beta \gamma \delta \epsilon \zeta \eta \theta \kappa \lambda \mu
 *   \nu \xi \pi \rho \sigma \tau \phi \psi \omega \Omega \Phi \Lambda \Delta
 *   \Sigma \Gamma \Psi \Theta \Pi  Greek letters (UTF-8 Greek works too)
 *   \langle \rangle   angle brackets for averages   \deg  degree sign
 *   \times \cdot \pm \minus \infty \approx \leq \geq  symbols
 *   \\ \_ \^ \{ \}   literal characters
 * Plain '<' and '>' are less-than and greater-than.  Unknown commands are
 * drawn literally (so a label never silently loses text).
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
    DS_VALIGN_MIDDLE = 2,   /* anchor half-way up the x... cap height */
    DS_VALIGN_BOTTOM = 3    /* anchor at the descender line */
} ds_valign;

/* Polylines produced by layout.  Owned by the caller: ds_strokes_init before
 * first use, ds_strokes_free when done; layout appends (reuse the buffer
 * across calls with ds_strokes_clear to avoid allocation). */
typedef struct ds_strokes {
    float *xy;        /* point i is (xy[2i], xy[2i+1]) in pixels */
    int *start;       /* polyline k is points start[k] .. start[k+1]-1 */
    int n_points, n_lines;
    int cap_points, cap_lines;
} ds_strokes;

void ds_strokes_init(ds_strokes *s);
void ds_strokes_clear(ds_strokes *s);
void ds_strokes_free(ds_strokes *s);

typedef struct ds_text_metrics {
    float width;    /* advance width of the whole string [px] */
    float ascent;   /* highest point above the baseline, >= 0 [px] */
    float descent;  /* lowest point below the baseline, >= 0 [px] */
} ds_text_metrics;

typedef struct ds_text_style {
    float size;        /* cap height ... em size in pixels (the height of 'H' is 0.7 size) */
    ds_halign halign;
    ds_valign valign;
    float angle;       /* rotation in radians, counter-clockwise on screen (pi/2: reads bottom to top) */
} ds_text_style;

/* Measures markup at the style's size (angle and alignment ignored). */
ds_text_metrics ds_font_measure(const char *markup, float size);

/* Lays out markup with the anchor at (x, y) and appends its strokes to out.
 * Returns 0, or -1 if memory ran out (out keeps what it had). */
int ds_font_layout(const char *markup, float x, float y, const ds_text_style *style,
                   ds_strokes *out);

/* Recommended stroke width in pixels for text of this size. */
float ds_font_stroke_width(float size);

/* Number of glyphs the font defines, and whether a code point has one
 * (used by tests for coverage). */
int ds_font_glyph_count(void);
int ds_font_has_glyph(unsigned int codepoint);

#ifdef __cplusplus
}
#endif
#endif
