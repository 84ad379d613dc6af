/* ds_canvas: batched anti-aliased 2-D drawing into an image in memory.
 * Primitives become triangles of one vertex format with one of three
 * coverage programs (raster.h): solid lines, circles and fills; dashed
 * lines; and text, each glyph one quad on whole pixels over its image in a
 * glyph atlas, where its strokes were a dozen capsules. */
#include "ds_canvas.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "glyph_atlas.h"
#include "polyline.h"
#include "raster.h"

/* The atlas's side in pixels: the paper report's frames of one scenario
 * keep about 1,200 glyph images (sizes, scripts, the sixteen positions
 * within a pixel), a tenth of it. */
#define ATLAS_SIZE 1024

/* Triangles of one program and clip, from index `first` to the next
 * batch's. */
typedef struct batch {
    int first; /* first index */
    raster_program program;
    raster_clip clip; /* the whole image when nothing is clipped */
} batch;

/* What a primitive needs besides its geometry. */
typedef struct paint {
    unsigned char rgba[4];
    float dash[4];
} paint;

struct ds_canvas {
    raster_image img;  /* what is drawn */
    size_t cap_px;     /* bytes img.px holds */
    raster_pool *pool; /* NULL: the caller's thread alone */
    glyph_atlas *atlas;
    raster_vertex *v;
    unsigned int *idx;
    batch *b;
    int nv, cap_v, ni, cap_i, nb, cap_b;
    int width, height;
    float clip[DS_CANVAS_CLIP_DEPTH][4]; /* x0, y0, x1, y1; clip[depth-1] is current */
    int clip_depth, clip_changed;
    ds_transform t;
    ds_strokes strokes;     /* one glyph's strokes, reused */
    ds_glyph_places places; /* text layout buffer, reused */
    float *seg;             /* a glyph's capsules, reused */
    int n_seg, cap_seg;
    ds_error error; /* sticky */
};

ds_rgba ds_rgb_hex(unsigned int rrggbb, float alpha) {
    ds_rgba c = {(float)((rrggbb >> 16) & 0xffu) / 255.0f, (float)((rrggbb >> 8) & 0xffu) / 255.0f,
                 (float)(rrggbb & 0xffu) / 255.0f, alpha};
    return c;
}

ds_line_style ds_line_solid(float width, ds_rgba color) {
    ds_line_style s = {width, color, {0, 0, 0, 0}, 0, 0};
    return s;
}

ds_transform ds_transform_identity(void) {
    ds_transform t = {1, 1, 0, 0};
    return t;
}

ds_transform ds_transform_data_to_rect(double x0, double x1, double y0, double y1, double px,
                                       double py, double pw, double ph) {
    ds_transform t;
    t.sx = x1 != x0 ? pw / (x1 - x0) : 0;
    t.tx = px - x0 * t.sx;
    t.sy = y1 != y0 ? -ph / (y1 - y0) : 0;
    t.ty = py + ph - y0 * t.sy;
    return t;
}

/* ---- growing arrays ---------------------------------------------------- */

/* Returns p reallocated for at least `need` elements (geometric growth,
 * *cap updated), or NULL with p untouched. */
static void *grow(void *p, int *cap, int need, size_t elem) {
    int n = *cap > 0 ? *cap : 1024;
    while (n < need) {
        if (n > INT32_MAX / 2) return NULL;
        n *= 2;
    }
    void *q = realloc(p, (size_t)n * elem);
    if (q) *cap = n;
    return q;
}

static void fail(ds_canvas *c, int code, const char *what) {
    if (c->error.code == DS_OK) ds_error_set(&c->error, code, "canvas: %s", what);
}

/* Opens a batch if the clip or the program changed since the last one. */
static int sync_batch(ds_canvas *c, raster_program program) {
    if (c->nb > 0 && !c->clip_changed && c->b[c->nb - 1].program == program) return 1;
    if (c->nb == 0 || c->b[c->nb - 1].first != c->ni) {
        if (c->nb + 1 > c->cap_b) {
            batch *q = grow(c->b, &c->cap_b, c->nb + 1, sizeof *q);
            if (!q) return 0;
            c->b = q;
        }
        c->nb++;
    }
    batch *b = &c->b[c->nb - 1];
    b->first = c->ni;
    b->program = program;
    b->clip = (raster_clip){0, 0, c->width, c->height, 0, 1};
    if (c->clip_depth > 0) {
        const float *r = c->clip[c->clip_depth - 1];
        b->clip = (raster_clip){
            (int)lroundf(r[0]), (int)lroundf(r[1]), (int)lroundf(r[2]), (int)lroundf(r[3]), 0, 1};
    }
    c->clip_changed = 0;
    return 1;
}

/* Room for nv vertices and ni indices drawn with program[program]; returns
 * the first new vertex, or NULL (sticky error set). */
static raster_vertex *reserve(ds_canvas *c, int nv, int ni, raster_program program) {
    if (c->error.code != DS_OK) return NULL;
    if (!sync_batch(c, program)) goto oom;
    if (c->nv + nv > c->cap_v) {
        raster_vertex *q = grow(c->v, &c->cap_v, c->nv + nv, sizeof *q);
        if (!q) goto oom;
        c->v = q;
    }
    if (c->ni + ni > c->cap_i) {
        unsigned int *q = grow(c->idx, &c->cap_i, c->ni + ni, sizeof *q);
        if (!q) goto oom;
        c->idx = q;
    }
    return c->v + c->nv;
oom:
    fail(c, DS_ERR_NOMEM, "out of memory for vertices");
    return NULL;
}

static unsigned char unit_byte(float x) {
    if (!(x > 0.0f)) return 0;
    if (x >= 1.0f) return 255;
    return (unsigned char)(x * 255.0f + 0.5f);
}

static paint make_paint(ds_rgba col, float alpha_scale) {
    paint p = {
        {unit_byte(col.r), unit_byte(col.g), unit_byte(col.b), unit_byte(col.a * alpha_scale)},
        {0, 0, 0, 0}};
    return p;
}

static void put(raster_vertex *v, float x, float y, float u, float w, float len, float hw, float s0,
                const paint *p) {
    v->x = x;
    v->y = y;
    v->u = u;
    v->v = w;
    v->len = len;
    v->hw = hw;
    v->s0 = s0;
    for (int i = 0; i < 4; i++) {
        v->dash[i] = p->dash[i];
        v->rgba[i] = p->rgba[i];
    }
}

/* Appends triangles (i0,i1,i2),(i2,i1,i3) over the last 4 vertices. */
static void quad_indices(ds_canvas *c) {
    unsigned int b = (unsigned int)c->nv;
    unsigned int *ix = c->idx + c->ni;
    ix[0] = b;
    ix[1] = b + 1;
    ix[2] = b + 2;
    ix[3] = b + 2;
    ix[4] = b + 1;
    ix[5] = b + 3;
    c->nv += 4;
    c->ni += 6;
}

/* One capsule from (x0,y0) to (x1,y1) with half width hw, in pixels; a
 * zero-length segment is a disc. */
static void capsule(ds_canvas *c, float x0, float y0, float x1, float y1, float hw, float s0,
                    const paint *p) {
    raster_vertex *v = reserve(c, 4, 6, p->dash[0] > 0.0f ? RASTER_DASHED : RASTER_SOLID);
    if (!v) return;
    float dx = x1 - x0, dy = y1 - y0;
    float len = sqrtf(dx * dx + dy * dy);
    float ux = 1.0f, uy = 0.0f;
    if (len > 0.0f) {
        ux = dx / len;
        uy = dy / len;
    }
    float e = hw + 1.0f; /* coverage reaches 0 at hw + 0.5: one pixel of margin */
    float ex = ux * e, ey = uy * e, nx = -uy * e, ny = ux * e;
    put(v + 0, x0 - ex + nx, y0 - ey + ny, -e, e, len, hw, s0, p);
    put(v + 1, x0 - ex - nx, y0 - ey - ny, -e, -e, len, hw, s0, p);
    put(v + 2, x1 + ex + nx, y1 + ey + ny, len + e, e, len, hw, s0, p);
    put(v + 3, x1 + ex - nx, y1 + ey - ny, len + e, -e, len, hw, s0, p);
    quad_indices(c);
}

static void map(const ds_canvas *c, double x, double y, float *px, float *py) {
    *px = (float)(x * c->t.sx + c->t.tx);
    *py = (float)(y * c->t.sy + c->t.ty);
}

/* Filled triangle fan over n points, in pixels or transformed. */
static void fan(ds_canvas *c, const float *xy, int n, int transform, const paint *p) {
    if (n < 3) return;
    raster_vertex *v = reserve(c, n, 3 * (n - 2), RASTER_SOLID);
    if (!v) return;
    for (int i = 0; i < n; i++) {
        float px = xy[2 * i], py = xy[2 * i + 1];
        if (transform) map(c, (double)px, (double)py, &px, &py);
        put(v + i, px, py, 0, 0, 0, RASTER_FILL_HW, 0, p);
    }
    unsigned int b = (unsigned int)c->nv;
    unsigned int *ix = c->idx + c->ni;
    for (int i = 1; i + 1 < n; i++, ix += 3) {
        ix[0] = b;
        ix[1] = b + (unsigned int)i;
        ix[2] = b + (unsigned int)i + 1;
    }
    c->nv += n;
    c->ni += 3 * (n - 2);
}

static void fill_px_rect(ds_canvas *c, float x0, float y0, float x1, float y1, const paint *p) {
    float xy[8] = {x0, y0, x1, y0, x1, y1, x0, y1};
    fan(c, xy, 4, 0, p);
}

/* ---- polylines --------------------------------------------------------- */

/* Points come either from interleaved floats or from two double arrays. */
typedef struct points {
    const float *xy;
    const double *x, *y;
    int transform; /* apply c->t? (text is already in pixels) */
} points;

static int get_point(const ds_canvas *c, const points *pts, int i, float *px, float *py) {
    double x, y;
    if (pts->xy) {
        x = (double)pts->xy[2 * i];
        y = (double)pts->xy[2 * i + 1];
    } else {
        x = pts->x[i];
        y = pts->y[i];
    }
    if (!isfinite(x) || !isfinite(y)) return 0;
    if (pts->transform)
        map(c, x, y, px, py);
    else {
        *px = (float)x;
        *py = (float)y;
    }
    return isfinite(*px) && isfinite(*py);
}

/* Where a stroke's capsules go: drawn, or into a glyph's image. */
typedef void (*capsule_fn)(void *ctx, float x0, float y0, float x1, float y1, float s0);

/* The capsules of a polyline, s0 its dash distance at the start.
 * Collinear runs become one capsule: where two capsules meet, their
 * antialiased edges blend twice and a straight line turns beaded. */
static void stroke_runs(const ds_canvas *c, const points *pts, int n, float s, capsule_fn emit,
                        void *ctx) {
    const float tol = 0.05f; /* px off the run's line */
    float x0 = 0, y0 = 0, xe = 0, ye = 0, ux = 0, uy = 0, run = 0;
    int have = 0, open = 0;
    for (int i = 0; i < n; i++) {
        float x1, y1;
        if (!get_point(c, pts, i, &x1, &y1)) {
            if (open) emit(ctx, x0, y0, xe, ye, s);
            s += run;
            have = open = 0;
            run = 0;
            continue;
        }
        if (!have) {
            x0 = xe = x1;
            y0 = ye = y1;
            have = 1;
            continue;
        }
        const float dx = x1 - xe, dy = y1 - ye, len = sqrtf(dx * dx + dy * dy);
        if (!(len > 0.0f)) continue; /* repeated point: the caps cover it */
        if (open) {
            const float along = (x1 - x0) * ux + (y1 - y0) * uy;
            const float off = fabsf((x1 - x0) * uy - (y1 - y0) * ux);
            if (off <= tol && along > run) { /* onward along the run */
                xe = x1;
                ye = y1;
                run = along;
                continue;
            }
            emit(ctx, x0, y0, xe, ye, s);
            s += run;
            x0 = xe;
            y0 = ye;
        }
        ux = dx / len;
        uy = dy / len;
        xe = x1;
        ye = y1;
        run = len;
        open = 1;
    }
    if (open) emit(ctx, x0, y0, xe, ye, s);
}

/* A line's half width and the alpha its paint is scaled by: a line
 * thinner than a pixel is drawn one pixel wide and faded instead. */
static float line_half_width(float width, float *alpha) {
    *alpha = width < 1.0f ? width : 1.0f;
    return width < 1.0f ? 0.5f : 0.5f * width;
}

typedef struct draw_ctx {
    ds_canvas *c;
    float hw;
    const paint *p;
} draw_ctx;

static void draw_capsule(void *ctx, float x0, float y0, float x1, float y1, float s0) {
    const draw_ctx *d = ctx;
    capsule(d->c, x0, y0, x1, y1, d->hw, s0, d->p);
}

static void stroke(ds_canvas *c, const points *pts, int n, const ds_line_style *st) {
    if (n < 2 || !(st->width > 0.0f)) return;
    float alpha;
    draw_ctx d = {c, line_half_width(st->width, &alpha), NULL};
    paint p = make_paint(st->color, alpha);
    if (p.rgba[3] == 0) return;
    if (st->n_dash > 0 && st->dash[0] > 0.0f) {
        float a = st->dash[0];
        float b = st->n_dash >= 2 ? st->dash[1] : a;
        float cc = st->n_dash >= 4 ? st->dash[2] : a;
        float dd = st->n_dash >= 4 ? st->dash[3] : b;
        p.dash[0] = a;
        p.dash[1] = b > 0.0f ? b : 0.0f;
        p.dash[2] = cc > 0.0f ? cc : 0.0f;
        p.dash[3] = dd > 0.0f ? dd : 0.0f;
    }
    d.p = &p;
    stroke_runs(c, pts, n, st->dash_offset, draw_capsule, &d);
}

void ds_canvas_polyline(ds_canvas *c, const float *xy, int n, const ds_line_style *style) {
    points pts = {xy, NULL, NULL, 1};
    stroke(c, &pts, n, style);
}

void ds_canvas_polyline_xy(ds_canvas *c, const double *x, const double *y, int n,
                           const ds_line_style *style) {
    points pts = {NULL, x, y, 1};
    stroke(c, &pts, n, style);
}

void ds_canvas_line(ds_canvas *c, float x0, float y0, float x1, float y1,
                    const ds_line_style *style) {
    float xy[4] = {x0, y0, x1, y1};
    ds_canvas_polyline(c, xy, 2, style);
}

/* ---- fills and markers ------------------------------------------------- */

void ds_canvas_fill_rect(ds_canvas *c, float x, float y, float w, float h, ds_rgba color) {
    paint p = make_paint(color, 1.0f);
    float x0, y0, x1, y1;
    map(c, (double)x, (double)y, &x0, &y0);
    map(c, (double)(x + w), (double)(y + h), &x1, &y1);
    fill_px_rect(c, x0, y0, x1, y1, &p);
}

/* The stroke coverage, clamp(hw + 0.5 - |across|), is the exact
 * overlap of a pixel column with a band at least one pixel wide; the quad
 * ends where the segment does, so no caps are drawn.  A narrower band is
 * drawn one pixel wide with its alpha scaled by its width (its coverage
 * then spreads over the two columns nearest its centre). */
void ds_canvas_fill_band(ds_canvas *c, float x0, float x1, float y0, float y1, ds_rgba color) {
    if (x1 < x0) {
        float t = x0;
        x0 = x1;
        x1 = t;
    }
    float hw = 0.5f * (x1 - x0), scale = 1.0f;
    if (hw < 0.5f) {
        scale = 2.0f * hw;
        hw = 0.5f;
    }
    if (!(scale > 0.0f) || !(y1 > y0)) return;
    paint p = make_paint(color, scale);
    raster_vertex *v = reserve(c, 4, 6, RASTER_SOLID);
    if (!v) return;
    const float mx = 0.5f * (x0 + x1), len = y1 - y0, e = hw + 1.0f;
    /* the segment runs down the band's middle: along = y - y0, across = mx - x */
    put(v + 0, mx + e, y0, 0, e, len, hw, 0, &p);
    put(v + 1, mx - e, y0, 0, -e, len, hw, 0, &p);
    put(v + 2, mx + e, y1, len, e, len, hw, 0, &p);
    put(v + 3, mx - e, y1, len, -e, len, hw, 0, &p);
    quad_indices(c);
}

void ds_canvas_stroke_rect(ds_canvas *c, float x, float y, float w, float h, float width,
                           ds_rgba color) {
    paint p = make_paint(color, 1.0f);
    float x0, y0, x1, y1;
    map(c, (double)x, (double)y, &x0, &y0);
    map(c, (double)(x + w), (double)(y + h), &x1, &y1);
    if (x1 < x0) {
        float t = x0;
        x0 = x1;
        x1 = t;
    }
    if (y1 < y0) {
        float t = y0;
        y0 = y1;
        y1 = t;
    }
    if (!(width > 0.0f)) return;
    if (2.0f * width >= x1 - x0 || 2.0f * width >= y1 - y0) {
        fill_px_rect(c, x0, y0, x1, y1, &p);
        return;
    }
    fill_px_rect(c, x0, y0, x1, y0 + width, &p);                 /* top */
    fill_px_rect(c, x0, y1 - width, x1, y1, &p);                 /* bottom */
    fill_px_rect(c, x0, y0 + width, x0 + width, y1 - width, &p); /* left */
    fill_px_rect(c, x1 - width, y0 + width, x1, y1 - width, &p); /* right */
}

void ds_canvas_fill_triangle(ds_canvas *c, float x0, float y0, float x1, float y1, float x2,
                             float y2, ds_rgba color) {
    float xy[6] = {x0, y0, x1, y1, x2, y2};
    ds_canvas_fill_convex(c, xy, 3, color);
}

void ds_canvas_fill_convex(ds_canvas *c, const float *xy, int n, ds_rgba color) {
    if (n < 3) return;
    paint p = make_paint(color, 1.0f);
    fan(c, xy, n, 1, &p);
}

void ds_canvas_fill_circle(ds_canvas *c, float x, float y, float radius, ds_rgba color) {
    if (!(radius > 0.0f)) return;
    paint p = make_paint(color, 1.0f);
    float px, py;
    map(c, (double)x, (double)y, &px, &py);
    capsule(c, px, py, px, py, radius, 0, &p);
}

void ds_canvas_marker(ds_canvas *c, ds_marker kind, float x, float y, float size, ds_rgba color) {
    if (!(size > 0.0f)) return;
    paint p = make_paint(color, 1.0f);
    float px, py;
    map(c, (double)x, (double)y, &px, &py);
    float r = 0.5f * size;
    float hw = fmaxf(0.5f, 0.09f * size); /* plus/cross stroke half width */
    switch (kind) {
    case DS_MARKER_CIRCLE: capsule(c, px, py, px, py, r, 0, &p); break;
    case DS_MARKER_SQUARE: {
        float h = 0.443f * size; /* same area as the circle */
        fill_px_rect(c, px - h, py - h, px + h, py + h, &p);
        break;
    }
    case DS_MARKER_TRIANGLE: {
        float rt = 1.15f * r; /* inscribed triangles look small: enlarge */
        float xy[6] = {
            px, py - rt, px + 0.866f * rt, py + 0.5f * rt, px - 0.866f * rt, py + 0.5f * rt};
        fan(c, xy, 3, 0, &p);
        break;
    }
    case DS_MARKER_DIAMOND: {
        float xy[8] = {px, py - r, px + 0.75f * r, py, px, py + r, px - 0.75f * r, py};
        fan(c, xy, 4, 0, &p);
        break;
    }
    case DS_MARKER_PLUS:
        capsule(c, px - r + hw, py, px + r - hw, py, hw, 0, &p);
        capsule(c, px, py - r + hw, px, py + r - hw, hw, 0, &p);
        break;
    case DS_MARKER_CROSS: {
        float k = 0.7071f * r - hw;
        capsule(c, px - k, py - k, px + k, py + k, hw, 0, &p);
        capsule(c, px - k, py + k, px + k, py - k, hw, 0, &p);
        break;
    }
    }
}

/* ---- text -------------------------------------------------------------- */

/* Glyph curves are finer than plot sizes need; see polyline.h.  The
 * dropped points shorten the capsule list a glyph's image is made from. */
static const float TEXT_TOLERANCE = 0.15f; /* [px] */

static void keep_capsule(void *ctx, float x0, float y0, float x1, float y1, float s0) {
    (void)s0;
    ds_canvas *c = ctx;
    if (c->n_seg + 1 > c->cap_seg) {
        float *q = grow(c->seg, &c->cap_seg, c->n_seg + 1, 4 * sizeof *q);
        if (!q) {
            fail(c, DS_ERR_NOMEM, "out of memory for a glyph's strokes");
            return;
        }
        c->seg = q;
    }
    float *g = c->seg + 4 * c->n_seg++;
    g[0] = x0;
    g[1] = y0;
    g[2] = x1;
    g[3] = y1;
}

/* The capsules of key's glyph into c->seg, at its offset in its pixel. */
static void glyph_capsules(ds_canvas *c, const glyph_key *key) {
    ds_strokes_clear(&c->strokes);
    float sub = 1.0f / GLYPH_SUBPIXEL;
    if (ds_font_glyph_strokes(key->cp, key->em, key->angle, (float)key->fx * sub,
                              (float)key->fy * sub, &c->strokes) != 0) {
        fail(c, DS_ERR_NOMEM, "out of memory laying out text");
        return;
    }
    c->n_seg = 0;
    points pts = {NULL, NULL, NULL, 0};
    const ds_strokes *s = &c->strokes;
    for (int k = 0; k < s->n_lines; k++) {
        int a = s->start[k], b = s->start[k + 1];
        pts.xy = s->xy + 2 * a;
        stroke_runs(c, &pts, ds_polyline_simplify(s->xy + 2 * a, b - a, TEXT_TOLERANCE), 0.0f,
                    keep_capsule, c);
    }
}

/* key's image in the atlas, made from its strokes the first time; when the
 * atlas is full, what is queued is drawn and the atlas starts again (the
 * images do not depend on which were kept, so no pixel changes).  NULL
 * with *too_large set for a glyph larger than the atlas, which is then
 * drawn from its capsules in c->seg. */
static const glyph_cell *glyph_image(ds_canvas *c, const glyph_key *key, int *too_large) {
    *too_large = 0;
    const glyph_cell *cell = glyph_atlas_find(c->atlas, key);
    if (cell) return cell;
    glyph_capsules(c, key);
    if (c->error.code != DS_OK) return NULL;
    float alpha, hw = line_half_width(key->width, &alpha);
    glyph_status status;
    cell = glyph_atlas_keep(c->atlas, key, c->seg, c->n_seg, hw, alpha, &status);
    if (status == GLYPH_FULL) {
        ds_error e = {0};
        if (ds_canvas_flush(c, &e) != DS_OK) {
            c->error = e;
            return NULL;
        }
        glyph_atlas_reset(c->atlas);
        cell = glyph_atlas_keep(c->atlas, key, c->seg, c->n_seg, hw, alpha, &status);
    }
    *too_large = status == GLYPH_TOO_LARGE;
    if (!cell && !*too_large) fail(c, DS_ERR_NOMEM, "out of memory for a glyph's image");
    return cell;
}

/* A glyph too large for the atlas: its capsules, moved to its pixel. */
static void glyph_strokes(ds_canvas *c, const glyph_key *key, long ix, long iy, const paint *p) {
    float alpha, hw = line_half_width(key->width, &alpha);
    paint faded = *p;
    faded.rgba[3] = unit_byte((float)p->rgba[3] / 255.0f * alpha);
    for (int k = 0; k < c->n_seg; k++) {
        const float *g = c->seg + 4 * k;
        capsule(c, g[0] + (float)ix, g[1] + (float)iy, g[2] + (float)ix, g[3] + (float)iy, hw, 0,
                &faded);
    }
}

/* One glyph: a quad on whole pixels whose texels are the cell's. */
static void glyph_quad(ds_canvas *c, int x, int y, const glyph_cell *g, const paint *p) {
    raster_vertex *v = reserve(c, 4, 6, RASTER_GLYPH);
    if (!v) return;
    float x0 = (float)x, y0 = (float)y, x1 = (float)(x + g->w), y1 = (float)(y + g->h);
    float u0 = (float)g->ax, v0 = (float)g->ay, u1 = (float)(g->ax + g->w),
          v1 = (float)(g->ay + g->h);
    put(v + 0, x0, y0, u0, v0, 0, 0, 0, p);
    put(v + 1, x0, y1, u0, v1, 0, 0, 0, p);
    put(v + 2, x1, y0, u1, v0, 0, 0, 0, p);
    put(v + 3, x1, y1, u1, v1, 0, 0, 0, p);
    quad_indices(c);
}

/* The pixel of v put on the nearest 1/GLYPH_SUBPIXEL pixel, and in
 * *part how many of those it lies past the pixel's edge. */
static long snap(float v, int *part) {
    const float q = roundf(v * GLYPH_SUBPIXEL), whole = floorf(q / GLYPH_SUBPIXEL);
    *part = (int)(q - whole * GLYPH_SUBPIXEL);
    return (long)whole;
}

/* Text stroked `extra` px wider than the font's own stroke width: each
 * glyph's origin is put on the nearest 1/GLYPH_SUBPIXEL pixel. */
static void text_strokes(ds_canvas *c, const char *markup, float x, float y,
                         const ds_text_style *style, ds_rgba color, float extra) {
    if (c->error.code != DS_OK || !markup || !*markup) return;
    float px, py;
    map(c, (double)x, (double)y, &px, &py);
    if (ds_font_layout_glyphs(markup, px, py, style, &c->places) != 0) {
        fail(c, DS_ERR_NOMEM, "out of memory laying out text");
        return;
    }
    paint p = make_paint(color, 1.0f);
    if (p.rgba[3] == 0) return;
    glyph_key key;
    memset(&key, 0, sizeof key);
    key.angle = isfinite(style->angle) ? style->angle : 0.0f;
    key.width = ds_font_stroke_width(style->size) + extra;
    const float far = 1.0e6f; /* beyond any target: not drawn */
    for (int i = 0; i < c->places.n && c->error.code == DS_OK; i++) {
        const ds_glyph_place *g = &c->places.g[i];
        if (!(fabsf(g->x) < far && fabsf(g->y) < far)) continue;
        long ix = snap(g->x, &key.fx), iy = snap(g->y, &key.fy);
        key.cp = g->cp;
        key.em = g->em;
        int too_large;
        const glyph_cell *cell = glyph_image(c, &key, &too_large);
        if (cell && cell->w > 0) glyph_quad(c, (int)ix + cell->dx, (int)iy + cell->dy, cell, &p);
        if (too_large) glyph_strokes(c, &key, ix, iy, &p);
    }
}

void ds_canvas_text(ds_canvas *c, const char *markup, float x, float y, const ds_text_style *style,
                    ds_rgba color) {
    text_strokes(c, markup, x, y, style, color, 0.0f);
}

void ds_canvas_text_halo(ds_canvas *c, const char *markup, float x, float y,
                         const ds_text_style *style, ds_rgba color, ds_rgba halo_color,
                         float halo) {
    if (halo > 0.0f) text_strokes(c, markup, x, y, style, halo_color, 2.0f * halo);
    text_strokes(c, markup, x, y, style, color, 0.0f);
}

/* ---- state ------------------------------------------------------------- */

void ds_canvas_push_clip(ds_canvas *c, float x, float y, float w, float h) {
    if (c->clip_depth == DS_CANVAS_CLIP_DEPTH) {
        fail(c, DS_ERR_RANGE, "clip stack deeper than DS_CANVAS_CLIP_DEPTH");
        return;
    }
    float r[4] = {fminf(x, x + w), fminf(y, y + h), fmaxf(x, x + w), fmaxf(y, y + h)};
    const float *cur = c->clip_depth > 0 ? c->clip[c->clip_depth - 1] : NULL;
    float full[4] = {0, 0, (float)c->width, (float)c->height};
    if (!cur) cur = full;
    float *n = c->clip[c->clip_depth++];
    n[0] = fmaxf(r[0], cur[0]);
    n[1] = fmaxf(r[1], cur[1]);
    n[2] = fminf(r[2], cur[2]);
    n[3] = fminf(r[3], cur[3]);
    c->clip_changed = 1;
}

void ds_canvas_pop_clip(ds_canvas *c) {
    if (c->clip_depth > 0) {
        c->clip_depth--;
        c->clip_changed = 1;
    }
}

void ds_canvas_set_transform(ds_canvas *c, ds_transform t) { c->t = t; }
ds_transform ds_canvas_transform(const ds_canvas *c) { return c->t; }
int ds_canvas_pending_vertices(const ds_canvas *c) { return c->nv; }

static void drop_pending(ds_canvas *c) {
    c->nv = c->ni = c->nb = 0;
    c->clip_changed = 1;
}

void ds_canvas_begin(ds_canvas *c, int width, int height) {
    drop_pending(c);
    c->width = width;
    c->height = height;
    c->clip_depth = 0;
    c->t = ds_transform_identity();
    ds_error_clear(&c->error);
    const size_t bytes = (size_t)(width > 0 ? width : 0) * (size_t)(height > 0 ? height : 0) * 4;
    if (bytes > c->cap_px) {
        unsigned char *q = realloc(c->img.px, bytes);
        if (!q) {
            c->width = c->height = 0;
            fail(c, DS_ERR_NOMEM, "out of memory for the image");
        } else {
            c->img.px = q;
            c->cap_px = bytes;
        }
    }
    c->img.w = c->width;
    c->img.h = c->height;
}

unsigned char *ds_canvas_pixels(ds_canvas *c) { return c->img.px; }

typedef struct rgb_job {
    const raster_image *im;
    unsigned char *rgb;
} rgb_job;

static void rgb_rows(void *arg, int share, int shares) {
    const rgb_job *j = arg;
    raster_to_rgb(j->im, j->rgb, share, shares);
}

void ds_canvas_read_rgb(const ds_canvas *c, unsigned char *rgb) {
    rgb_job job = {&c->img, rgb};
    raster_pool_run(c->pool, rgb_rows, &job);
    raster_pool_rest(c->pool); /* the image is done: its threads need not wait spinning */
}

void ds_canvas_size(const ds_canvas *c, int *width, int *height) {
    *width = c->width;
    *height = c->height;
}

void ds_rgba_premultiplied(ds_rgba color, unsigned char px[4]) {
    const float a = color.a < 0 ? 0 : color.a > 1 ? 1 : color.a;
    px[0] = unit_byte(color.r * a);
    px[1] = unit_byte(color.g * a);
    px[2] = unit_byte(color.b * a);
    px[3] = unit_byte(a);
}

typedef struct fill_job {
    raster_image *im;
    raster_clip rect;
    unsigned char px[4];
} fill_job;

static void fill_rows(void *arg, int share, int shares) {
    const fill_job *j = arg;
    raster_clip rect = j->rect; /* the job is shared: each thread its own share */
    rect.share = share;
    rect.shares = shares;
    raster_fill(j->im, rect, j->px);
}

/* Sets the pixels [x0, x1) x [y0, y1) to the premultiplied colour. */
static void fill(ds_canvas *c, int x0, int y0, int x1, int y1, ds_rgba color) {
    fill_job job = {&c->img, {x0, y0, x1, y1, 0, 1}, {0}};
    ds_rgba_premultiplied(color, job.px);
    raster_pool_run(c->pool, fill_rows, &job);
}

void ds_canvas_clear(ds_canvas *c, ds_rgba color) {
    drop_pending(c);
    fill(c, 0, 0, c->width, c->height, color);
}

int ds_canvas_clear_rect(ds_canvas *c, float x, float y, float w, float h, ds_rgba color,
                         ds_error *err) {
    int rc = ds_canvas_flush(c, err);
    if (rc != DS_OK) return rc;
    color.a = 1.0f;
    fill(c, (int)lroundf(x), (int)lroundf(y), (int)lroundf(x + w), (int)lroundf(y + h), color);
    return DS_OK;
}

/* The pending batches' pixels in one share of the rows. */
static void draw_rows(void *arg, int share, int shares) {
    ds_canvas *c = arg;
    const raster_atlas atlas = {glyph_atlas_pixels(c->atlas), glyph_atlas_size(c->atlas)};
    for (int i = 0; i < c->nb; i++) {
        const batch *b = &c->b[i];
        const int end = i + 1 < c->nb ? c->b[i + 1].first : c->ni;
        const raster_program program = b->program;
        raster_clip clip = b->clip;
        clip.share = share;
        clip.shares = shares;
        for (int t = b->first; t + 2 < end;) {
            const unsigned int *k = c->idx + t;
            const raster_vertex *v = c->v;
            /* two triangles of a quad (quad_indices) or of a fan, drawn as one */
            if (t + 5 < end && k[3] == k[2] && k[4] == k[1]) {
                raster_quad(&c->img, &v[k[0]], &v[k[1]], &v[k[5]], &v[k[2]], program, clip, &atlas);
                t += 6;
            } else if (t + 5 < end && k[3] == k[0] && k[4] == k[2]) {
                raster_quad(&c->img, &v[k[0]], &v[k[1]], &v[k[2]], &v[k[5]], program, clip, &atlas);
                t += 6;
            } else {
                raster_triangle(&c->img, &v[k[0]], &v[k[1]], &v[k[2]], program, clip, &atlas);
                t += 3;
            }
        }
    }
}

raster_pool *ds_canvas_raster_pool(ds_canvas *c) { return c->pool; }

int ds_canvas_flush(ds_canvas *c, ds_error *err) {
    if (c->error.code != DS_OK) {
        int code = ds_error_set(err, c->error.code, "%s", c->error.message);
        drop_pending(c);
        ds_error_clear(&c->error);
        return code;
    }
    if (c->ni > 0) raster_pool_run(c->pool, draw_rows, c);
    drop_pending(c);
    return DS_OK;
}

/* ---- life cycle -------------------------------------------------------- */

int ds_canvas_create(int threads, ds_canvas **out, ds_error *err) {
    *out = NULL;
    ds_canvas *c = calloc(1, sizeof *c);
    if (!c) return ds_error_set(err, DS_ERR_NOMEM, "canvas: out of memory");
    if (threads > 1 && !(c->pool = raster_pool_create(threads))) {
        ds_canvas_free(c);
        return ds_error_set(err, DS_ERR_NOMEM, "canvas: cannot start %d drawing threads", threads);
    }
    ds_strokes_init(&c->strokes);
    ds_glyph_places_init(&c->places);
    c->t = ds_transform_identity();
    c->atlas = glyph_atlas_create(ATLAS_SIZE);
    if (!c->atlas) {
        ds_canvas_free(c);
        return ds_error_set(err, DS_ERR_NOMEM, "canvas: out of memory for the text atlas");
    }
    *out = c;
    return DS_OK;
}

void ds_canvas_free(ds_canvas *c) {
    if (!c) return;
    raster_pool_free(c->pool);
    glyph_atlas_free(c->atlas);
    ds_strokes_free(&c->strokes);
    ds_glyph_places_free(&c->places);
    free(c->img.px);
    free(c->seg);
    free(c->v);
    free(c->idx);
    free(c->b);
    free(c);
}
