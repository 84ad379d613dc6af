/* ds_canvas: CPU-batched anti-aliased 2-D drawing.  One vertex format and
 * two programs: canvas.* for solid lines, circles and fills, canvas_dash.*
 * for dashed lines (see the shaders for the coverage model); the solid one
 * has fewer inputs, which is what llvmpipe's per-triangle cost depends on. */
#include "ds_canvas.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "ds_gl.h"
#include "gl_impl.h"
#include "polyline.h"

/* A fill's "half width": coverage is 1 everywhere. */
#define FILL_HW 1.0e6f

typedef struct vertex {
    float x, y;            /* pixels */
    float u, v;            /* along / across the segment [px] */
    float len, hw, s0;     /* segment length, half width, dash distance at its start */
    float dash[4];         /* on, off, on, off; dash[0] <= 0: solid */
    unsigned char rgba[4]; /* straight alpha */
} vertex;

typedef struct batch {
    int first;   /* first index */
    int dashed;  /* program: 0 solid, 1 dashed */
    int clipped; /* scissor on? */
    int clip[4]; /* x, y (top-left origin), w, h in pixels */
} batch;

/* What a primitive needs besides its geometry. */
typedef struct paint {
    unsigned char rgba[4];
    float dash[4];
} paint;

struct ds_canvas {
    GLuint program[2], vao, vbo, ibo; /* program[dashed] */
    GLint u_target[2];
    vertex *v;
    unsigned int *idx;
    batch *b;
    int nv, cap_v, ni, cap_i, nb, cap_b;
    int width, height;
    float clip[DS_CANVAS_CLIP_DEPTH][4]; /* x0, y0, x1, y1; clip[depth-1] is current */
    int clip_depth, clip_changed;
    ds_transform t;
    ds_strokes strokes; /* text layout buffer, reused */
    ds_error error;     /* sticky */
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
static int sync_batch(ds_canvas *c, int dashed) {
    if (c->nb > 0 && !c->clip_changed && c->b[c->nb - 1].dashed == dashed) return 1;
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
    b->dashed = dashed;
    b->clipped = c->clip_depth > 0;
    if (b->clipped) {
        const float *r = c->clip[c->clip_depth - 1];
        int x0 = (int)lroundf(r[0]), y0 = (int)lroundf(r[1]);
        int x1 = (int)lroundf(r[2]), y1 = (int)lroundf(r[3]);
        b->clip[0] = x0;
        b->clip[1] = y0;
        b->clip[2] = x1 > x0 ? x1 - x0 : 0;
        b->clip[3] = y1 > y0 ? y1 - y0 : 0;
    }
    c->clip_changed = 0;
    return 1;
}

/* Room for nv vertices and ni indices drawn with program[dashed]; returns
 * the first new vertex, or NULL (sticky error set). */
static vertex *reserve(ds_canvas *c, int nv, int ni, int dashed) {
    if (c->error.code != DS_OK) return NULL;
    if (!sync_batch(c, dashed)) goto oom;
    if (c->nv + nv > c->cap_v) {
        vertex *q = grow(c->v, &c->cap_v, c->nv + nv, sizeof *q);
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

static void put(vertex *v, float x, float y, float u, float w, float len, float hw, float s0,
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
    vertex *v = reserve(c, 4, 6, p->dash[0] > 0.0f);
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
    vertex *v = reserve(c, n, 3 * (n - 2), 0);
    if (!v) return;
    for (int i = 0; i < n; i++) {
        float px = xy[2 * i], py = xy[2 * i + 1];
        if (transform) map(c, (double)px, (double)py, &px, &py);
        put(v + i, px, py, 0, 0, 0, FILL_HW, 0, p);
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

static void stroke(ds_canvas *c, const points *pts, int n, const ds_line_style *st) {
    if (n < 2 || !(st->width > 0.0f)) return;
    float hw = st->width * 0.5f, alpha = 1.0f;
    if (st->width < 1.0f) { /* thinner than a pixel: fade instead */
        hw = 0.5f;
        alpha = st->width;
    }
    paint p = make_paint(st->color, alpha);
    if (p.rgba[3] == 0) return;
    if (st->n_dash > 0 && st->dash[0] > 0.0f) {
        float a = st->dash[0];
        float b = st->n_dash >= 2 ? st->dash[1] : a;
        float cc = st->n_dash >= 4 ? st->dash[2] : a;
        float d = st->n_dash >= 4 ? st->dash[3] : b;
        p.dash[0] = a;
        p.dash[1] = b > 0.0f ? b : 0.0f;
        p.dash[2] = cc > 0.0f ? cc : 0.0f;
        p.dash[3] = d > 0.0f ? d : 0.0f;
    }
    /* Collinear runs become one capsule: where two capsules meet, their
     * antialiased edges blend twice and a straight line turns beaded. */
    const float tol = 0.05f; /* px off the run's line */
    float s = st->dash_offset;
    float x0 = 0, y0 = 0, xe = 0, ye = 0, ux = 0, uy = 0, run = 0;
    int have = 0, open = 0;
    for (int i = 0; i < n; i++) {
        float x1, y1;
        if (!get_point(c, pts, i, &x1, &y1)) {
            if (open) capsule(c, x0, y0, xe, ye, hw, s, &p);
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
            capsule(c, x0, y0, xe, ye, hw, s, &p);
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
    if (open) capsule(c, x0, y0, xe, ye, hw, s, &p);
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

/* The stroke shader's coverage, clamp(hw + 0.5 - |across|), is the exact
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
    vertex *v = reserve(c, 4, 6, 0);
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
 * dropped points save a quad (two triangles) each: text is most of a
 * figure's triangles, and llvmpipe pays per triangle. */
static const float TEXT_TOLERANCE = 0.15f; /* [px] */

/* Text stroked `extra` px wider than the font's own stroke width. */
static void text_strokes(ds_canvas *c, const char *markup, float x, float y,
                         const ds_text_style *style, ds_rgba color, float extra) {
    if (c->error.code != DS_OK || !markup || !*markup) return;
    float px, py;
    map(c, (double)x, (double)y, &px, &py);
    ds_strokes_clear(&c->strokes);
    if (ds_font_layout(markup, px, py, style, &c->strokes) != 0) {
        fail(c, DS_ERR_NOMEM, "out of memory laying out text");
        return;
    }
    ds_line_style st = ds_line_solid(ds_font_stroke_width(style->size) + extra, color);
    points pts = {NULL, NULL, NULL, 0};
    ds_strokes *s = &c->strokes;
    for (int k = 0; k < s->n_lines; k++) {
        int a = s->start[k], b = k + 1 < s->n_lines ? s->start[k + 1] : s->n_points;
        pts.xy = s->xy + 2 * a;
        if (b - a == 1) { /* a dot (i, j, full stop) */
            paint p = make_paint(color, 1.0f);
            capsule(c, pts.xy[0], pts.xy[1], pts.xy[0], pts.xy[1], 0.5f * st.width, 0, &p);
        } else {
            stroke(c, &pts, ds_polyline_simplify(s->xy + 2 * a, b - a, TEXT_TOLERANCE), &st);
        }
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
}

void ds_canvas_clear(ds_canvas *c, ds_rgba color) {
    drop_pending(c);
    float a = color.a;
    glDisable(GL_SCISSOR_TEST);
    glClearColor(color.r * a, color.g * a, color.b * a, a);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

int ds_canvas_clear_rect(ds_canvas *c, float x, float y, float w, float h, ds_rgba color,
                         ds_error *err) {
    int rc = ds_canvas_flush(c, err);
    if (rc != DS_OK) return rc;
    int x0 = (int)lroundf(x), y0 = (int)lroundf(y);
    int x1 = (int)lroundf(x + w), y1 = (int)lroundf(y + h);
    if (x1 <= x0 || y1 <= y0) return DS_OK;
    glEnable(GL_SCISSOR_TEST);
    glScissor(x0, c->height - y1, x1 - x0, y1 - y0); /* GL's origin is bottom-left */
    glClearColor(color.r, color.g, color.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    return DS_OK;
}

/* Fresh storage of exactly `bytes`, filled: the driver never waits for a
 * draw still queued on the old storage, and llvmpipe allocates (and
 * clears) no more than is drawn, which counts when a frame flushes often. */
static void upload(GLenum target, const void *data, size_t bytes) {
    glBufferData(target, (GLsizeiptr)bytes, data, GL_STREAM_DRAW);
}

int ds_canvas_flush(ds_canvas *c, ds_error *err) {
    if (c->error.code != DS_OK) {
        int code = ds_error_set(err, c->error.code, "%s", c->error.message);
        drop_pending(c);
        ds_error_clear(&c->error);
        return code;
    }
    if (c->ni == 0) {
        drop_pending(c);
        return DS_OK;
    }
    for (int k = 0; k < 2; k++) {
        glUseProgram(c->program[k]);
        glUniform2f(c->u_target[k], (float)c->width, (float)c->height);
    }
    int current = 1;
    glBindVertexArray(c->vao);
    glBindBuffer(GL_ARRAY_BUFFER, c->vbo);
    upload(GL_ARRAY_BUFFER, c->v, (size_t)c->nv * sizeof *c->v);
    upload(GL_ELEMENT_ARRAY_BUFFER, c->idx, (size_t)c->ni * sizeof *c->idx);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    for (int i = 0; i < c->nb; i++) {
        const batch *b = &c->b[i];
        int end = i + 1 < c->nb ? c->b[i + 1].first : c->ni;
        if (end <= b->first) continue;
        if (b->dashed != current) {
            current = b->dashed;
            glUseProgram(c->program[current]);
        }
        if (b->clipped) {
            glEnable(GL_SCISSOR_TEST);
            glScissor(b->clip[0], c->height - b->clip[1] - b->clip[3], b->clip[2], b->clip[3]);
        } else {
            glDisable(GL_SCISSOR_TEST);
        }
        glDrawElements(GL_TRIANGLES, end - b->first, GL_UNSIGNED_INT,
                       (const void *)((uintptr_t)b->first * sizeof(unsigned int)));
    }
    glDisable(GL_SCISSOR_TEST);
    glBindVertexArray(0);
    drop_pending(c);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        return ds_error_set(err, DS_ERR_GL, "canvas: drawing failed: %s", ds_gl_error_name(e));
    return DS_OK;
}

/* ---- life cycle -------------------------------------------------------- */

int ds_canvas_create(ds_gl *gl, ds_canvas **out, ds_error *err) {
    *out = NULL;
    ds_canvas *c = calloc(1, sizeof *c);
    if (!c) return ds_error_set(err, DS_ERR_NOMEM, "canvas: out of memory");
    ds_strokes_init(&c->strokes);
    c->t = ds_transform_identity();
    int rc = ds_gl_program(gl, "canvas.vert", "canvas.frag", NULL, &c->program[0], err);
    if (rc == DS_OK)
        rc = ds_gl_program(gl, "canvas_dash.vert", "canvas_dash.frag", NULL, &c->program[1], err);
    if (rc != DS_OK) {
        ds_canvas_free(c);
        return rc;
    }
    for (int k = 0; k < 2; k++) c->u_target[k] = glGetUniformLocation(c->program[k], "u_target");
    glGenVertexArrays(1, &c->vao);
    glGenBuffers(1, &c->vbo);
    glGenBuffers(1, &c->ibo);
    glBindVertexArray(c->vao);
    glBindBuffer(GL_ARRAY_BUFFER, c->vbo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, c->ibo); /* recorded in the VAO */
    const GLsizei stride = (GLsizei)sizeof(vertex);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, (const void *)offsetof(vertex, x));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, (const void *)offsetof(vertex, u));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, (const void *)offsetof(vertex, len));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride, (const void *)offsetof(vertex, dash));
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                          (const void *)offsetof(vertex, rgba));
    glBindVertexArray(0);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR || c->u_target[0] < 0 || c->u_target[1] < 0) {
        ds_canvas_free(c);
        return ds_error_set(err, DS_ERR_GL, "canvas: cannot set up vertex arrays: %s",
                            e != GL_NO_ERROR ? ds_gl_error_name(e) : "u_target not found");
    }
    *out = c;
    return DS_OK;
}

void ds_canvas_free(ds_canvas *c) {
    if (!c) return;
    if (c->vao) glDeleteVertexArrays(1, &c->vao);
    if (c->vbo) glDeleteBuffers(1, &c->vbo);
    if (c->ibo) glDeleteBuffers(1, &c->ibo);
    ds_strokes_free(&c->strokes);
    free(c->v);
    free(c->idx);
    free(c->b);
    free(c);
}
