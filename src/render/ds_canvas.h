/* ds_canvas: batched, anti-aliased 2-D vector drawing into an image the
 * canvas keeps in memory, in PIXEL coordinates (origin top-left, x right,
 * y down).
 *
 * Used by the plot engine, the frame compositor and overlays.  Draw calls
 * only append vertices to CPU arrays (grown geometrically and reused, so a
 * warm canvas does no allocation per frame); ds_canvas_flush rasterises
 * them on the CPU, in order (painter's algorithm), also across clip
 * changes.  The image is premultiplied RGBA8, rows top-down
 * (ds_canvas_pixels).
 *
 * Colours are given with STRAIGHT (non-premultiplied) alpha in 0..1; the
 * canvas blends premultiplied internally (source plus destination times
 * one minus the source's alpha), which is exact for coverage and for
 * drawing onto transparent targets.
 *
 * Lines are capsules: coverage comes from the distance to each segment, so
 * caps and joins are round and sharp turns show no gaps.  Consecutive
 * segments overlap at joins, so a TRANSLUCENT polyline is slightly darker at
 * its vertices; opaque lines are exact.  Lines thinner than 1 px are drawn
 * 1 px wide with their alpha scaled by the width.  Filled shapes cover the
 * pixels whose centres they contain: their edges are not anti-aliased.
 *
 * Text is drawn a glyph at a time: each glyph's strokes are rasterised once
 * on the CPU, with the capsules' coverage, into an image the canvas keeps
 * (an atlas of 1024x1024 bytes), and drawn as one quad on whole pixels, its
 * origin put on the nearest quarter pixel.  An image depends on its glyph,
 * size, angle, stroke width and quarter-pixel offset alone, so the pixels
 * of text never depend on what the canvas drew before.
 *
 * Errors (out of memory) are sticky: drawing calls return nothing and
 * ds_canvas_flush reports the first error. */
#ifndef DS_CANVAS_H
#define DS_CANVAS_H

#include "drillscope/ds_error.h"
#include "ds_font.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_rgba {
    float r, g, b, a; /* 0..1, straight alpha */
} ds_rgba;

/* Convenience: ds_rgba from 0xRRGGBB and an alpha. */
ds_rgba ds_rgb_hex(unsigned int rrggbb, float alpha);
/* The colour as the canvas's image holds it: premultiplied RGBA8 bytes
 * (alpha clamped to 0..1). */
void ds_rgba_premultiplied(ds_rgba color, unsigned char px[4]);

typedef struct ds_line_style {
    float width; /* [px] */
    ds_rgba color;
    float dash[4];     /* on, off[, on, off] lengths [px] */
    int n_dash;        /* 0: solid; 2 or 4 (1 means on = off = dash[0]; 3 drops dash[2]) */
    float dash_offset; /* where in the pattern the polyline starts [px] */
} ds_line_style;

/* A solid line style. */
ds_line_style ds_line_solid(float width, ds_rgba color);

typedef enum ds_marker {
    DS_MARKER_CIRCLE = 0,
    DS_MARKER_SQUARE,
    DS_MARKER_TRIANGLE, /* pointing up */
    DS_MARKER_DIAMOND,
    DS_MARKER_PLUS,
    DS_MARKER_CROSS
} ds_marker;

/* Maps input coordinates to pixels: px = x * sx + tx, py = y * sy + ty.
 * Applies to positions only: widths, dash lengths, marker and text sizes stay
 * in pixels, and text is never mirrored. */
typedef struct ds_transform {
    double sx, sy, tx, ty; /* double: data such as time in seconds keeps its precision */
} ds_transform;

/* The identity transform. */
ds_transform ds_transform_identity(void);
/* The transform taking data range [x0, x1] x [y0, y1] onto the pixel rect
 * (px, py, pw, ph) with y0 at the BOTTOM (plot convention). */
ds_transform ds_transform_data_to_rect(double x0, double x1, double y0, double y1, double px,
                                       double py, double pw, double ph);

typedef struct ds_canvas ds_canvas;

/* A canvas that draws on `threads` threads (1: the caller's alone; the
 * bytes do not depend on it).  *out is owned by the caller
 * (ds_canvas_free).  DS_ERR_NOMEM. */
int ds_canvas_create(int threads, ds_canvas **out, ds_error *err);
/* NULL ok. */
void ds_canvas_free(ds_canvas *c);

/* Starts an image of width x height pixels: drops pending geometry, resets
 * clip, transform and sticky error.  The pixels are what the last image
 * left (ds_canvas_clear for a fresh one); out of memory is sticky. */
void ds_canvas_begin(ds_canvas *c, int width, int height);

/* The image: width x height premultiplied RGBA8, rows top-down, as drawn
 * by the last flush.  Callers may write it between flushes (a picture
 * drawn elsewhere pasted in).  Valid until the next ds_canvas_begin. */
unsigned char *ds_canvas_pixels(ds_canvas *c);
/* The image's colour, its alpha dropped, as RGB8 rows top-down
 * (width * height * 3 bytes): what an opaque image shows. */
void ds_canvas_read_rgb(const ds_canvas *c, unsigned char *rgb);
/* The image's size, as begun. */
void ds_canvas_size(const ds_canvas *c, int *width, int *height);

/* Draws everything pending, in order, and empties the batch (the image may
 * go on).  Returns the sticky error if a draw call ran out of memory. */
int ds_canvas_flush(ds_canvas *c, ds_error *err);

/* Clears the whole target to a colour (immediately) and drops pending
 * geometry, which that clear would have covered anyway. */
void ds_canvas_clear(ds_canvas *c, ds_rgba color);

/* Fills a rectangle in PIXELS (edges round to whole pixels; the transform
 * and the clip are not applied) with an opaque colour, set rather than
 * blended.  Draws what is pending first, so the order of drawing is kept;
 * returns what that ds_canvas_flush returns. */
int ds_canvas_clear_rect(ds_canvas *c, float x, float y, float w, float h, ds_rgba color,
                         ds_error *err);

/* Clipping: push intersects the current clip with a rectangle in PIXELS
 * (the transform is not applied; edges round to whole pixels); pop restores
 * the previous one.  Depth is limited to DS_CANVAS_CLIP_DEPTH; a deeper push
 * is a sticky DS_ERR_RANGE. */
enum { DS_CANVAS_CLIP_DEPTH = 16 };
void ds_canvas_push_clip(ds_canvas *c, float x, float y, float w, float h);
void ds_canvas_pop_clip(ds_canvas *c);

void ds_canvas_set_transform(ds_canvas *c, ds_transform t);
ds_transform ds_canvas_transform(const ds_canvas *c);

/* Polyline through n points xy[2i], xy[2i+1] (transformed).  A non-finite
 * point breaks the line (plot gaps); the dash pattern continues across. */
void ds_canvas_polyline(ds_canvas *c, const float *xy, int n, const ds_line_style *style);
/* Same from separate double arrays (plot data), no copy needed. */
void ds_canvas_polyline_xy(ds_canvas *c, const double *x, const double *y, int n,
                           const ds_line_style *style);
/* One segment. */
void ds_canvas_line(ds_canvas *c, float x0, float y0, float x1, float y1,
                    const ds_line_style *style);

/* Axis-aligned rectangle with corner (x, y) and size (w, h) (transformed;
 * negative sizes are allowed).  Stroke_rect draws its outline INSIDE the
 * rectangle, so it stays pixel-sharp on integer coordinates. */
void ds_canvas_fill_rect(ds_canvas *c, float x, float y, float w, float h, ds_rgba color);
void ds_canvas_stroke_rect(ds_canvas *c, float x, float y, float w, float h, float width,
                           ds_rgba color);
/* A band x0..x1 (pixels, fractional) over rows y0..y1, anti-aliased on its
 * left and right edges (each pixel column covered by its exact overlap, for
 * a band at least a pixel wide; a narrower one is a pixel wide with its
 * alpha scaled by its width) and hard at the top and bottom, as one quad.
 * Not transformed. */
void ds_canvas_fill_band(ds_canvas *c, float x0, float x1, float y0, float y1, ds_rgba color);
void ds_canvas_fill_triangle(ds_canvas *c, float x0, float y0, float x1, float y1, float x2,
                             float y2, ds_rgba color);
/* Convex polygon of n >= 3 points (a triangle fan from point 0). */
void ds_canvas_fill_convex(ds_canvas *c, const float *xy, int n, ds_rgba color);
/* Filled circle, anti-aliased by distance (radius in pixels). */
void ds_canvas_fill_circle(ds_canvas *c, float x, float y, float radius, ds_rgba color);
/* Marker of overall size `size` px centred on (x, y) (transformed). */
void ds_canvas_marker(ds_canvas *c, ds_marker kind, float x, float y, float size, ds_rgba color);

/* Text with the project's stroke font (ds_font_layout_glyphs), stroked with
 * ds_font_stroke_width(style->size).  The anchor (x, y) is transformed;
 * the glyphs are in pixels. */
void ds_canvas_text(ds_canvas *c, const char *markup, float x, float y, const ds_text_style *style,
                    ds_rgba color);

/* The same text on a halo: its strokes drawn first `halo` px wider on
 * each side in halo_color, so it stays readable over lines and colours. */
void ds_canvas_text_halo(ds_canvas *c, const char *markup, float x, float y,
                         const ds_text_style *style, ds_rgba color, ds_rgba halo_color, float halo);

/* Vertices pending (for tests and benchmarks). */
int ds_canvas_pending_vertices(const ds_canvas *c);

#ifdef __cplusplus
}
#endif
#endif
