/* raster: see raster.h. */
#include "raster.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* min and max as selects, so they compile to minss / maxss (fminf and
 * fmaxf are calls, for their NaN rules) */
#define MINF(a, b) ((a) < (b) ? (a) : (b))
#define MAXF(a, b) ((a) > (b) ? (a) : (b))

/* x rounded to nearest, ties to even, as GL's float-to-unorm conversion */
static inline unsigned round_byte(float x) {
#if defined(__SSE2__)
    return (unsigned)_mm_cvt_ss2si(_mm_set_ss(x));
#else
    return (unsigned)lrintf(x);
#endif
}

/* Is row r among those of share modulo shares (raster_clip)? */
static inline int in_share(int r, int share, int shares) {
    return (r / RASTER_ROW_GROUP) % shares == share;
}

/* a * b / 255, rounded to nearest */
static inline unsigned mul255(unsigned a, unsigned b) {
    unsigned t = a * b + 0x80u;
    return (t + (t >> 8)) >> 8;
}

/* One pixel: colour (straight, 0..1) at alpha a over d. */
static inline void over_px(unsigned char *d, const float *rgb, float a) {
    if (!(a > 0.0f)) return;
    const unsigned sa = round_byte(a * 255.0f), inv = 255u - sa;
    for (int k = 0; k < 3; k++) {
        unsigned v = round_byte(rgb[k] * a * 255.0f) + mul255(d[k], inv);
        d[k] = (unsigned char)(v > 255u ? 255u : v);
    }
    unsigned v = sa + mul255(d[3], inv);
    d[3] = (unsigned char)(v > 255u ? 255u : v);
}

#if defined(__SSE2__)
/* Four pixels at d: colour rgb1 (lanes r, g, b, 1) at alphas a over them,
 * the same bytes as over_px on each. */
static inline void over_4px(unsigned char *d, __m128 rgb1, __m128 a) {
    const __m128 k255 = _mm_set1_ps(255.0f);
    const __m128 r = _mm_shuffle_ps(rgb1, rgb1, 0x00), g = _mm_shuffle_ps(rgb1, rgb1, 0x55);
    const __m128 b = _mm_shuffle_ps(rgb1, rgb1, 0xaa), one = _mm_shuffle_ps(rgb1, rgb1, 0xff);
    /* per channel, then interleaved into pixels: r0 g0 b0 a0 r1 ... as 16-bit lanes */
    __m128i R = _mm_cvtps_epi32(_mm_mul_ps(_mm_mul_ps(r, a), k255));
    __m128i G = _mm_cvtps_epi32(_mm_mul_ps(_mm_mul_ps(g, a), k255));
    __m128i B = _mm_cvtps_epi32(_mm_mul_ps(_mm_mul_ps(b, a), k255));
    __m128i A = _mm_cvtps_epi32(_mm_mul_ps(_mm_mul_ps(one, a), k255));
    __m128i rg = _mm_packs_epi32(R, G), ba = _mm_packs_epi32(B, A);
    rg = _mm_unpacklo_epi16(rg, _mm_srli_si128(rg, 8));
    ba = _mm_unpacklo_epi16(ba, _mm_srli_si128(ba, 8));
    const __m128i s01 = _mm_unpacklo_epi32(rg, ba), s23 = _mm_unpackhi_epi32(rg, ba);
    const __m128i z = _mm_setzero_si128(), c255 = _mm_set1_epi16(255), c80 = _mm_set1_epi16(0x80);
    const __m128i dst = _mm_loadu_si128((const __m128i *)d);
    const __m128i i01 =
        _mm_sub_epi16(c255, _mm_shufflehi_epi16(_mm_shufflelo_epi16(s01, 0xff), 0xff));
    const __m128i i23 =
        _mm_sub_epi16(c255, _mm_shufflehi_epi16(_mm_shufflelo_epi16(s23, 0xff), 0xff));
    __m128i t01 = _mm_add_epi16(_mm_mullo_epi16(_mm_unpacklo_epi8(dst, z), i01), c80);
    __m128i t23 = _mm_add_epi16(_mm_mullo_epi16(_mm_unpackhi_epi8(dst, z), i23), c80);
    t01 = _mm_srli_epi16(_mm_add_epi16(t01, _mm_srli_epi16(t01, 8)), 8);
    t23 = _mm_srli_epi16(_mm_add_epi16(t23, _mm_srli_epi16(t23, 8)), 8);
    _mm_storeu_si128((__m128i *)d,
                     _mm_packus_epi16(_mm_adds_epu16(s01, t01), _mm_adds_epu16(s23, t23)));
}
#endif

void raster_fill(raster_image *im, raster_clip rect, const unsigned char rgba[4]) {
    const int x0 = MAXF(rect.x0, 0), y0 = MAXF(rect.y0, 0);
    const int x1 = MINF(rect.x1, im->w), y1 = MINF(rect.y1, im->h);
    uint32_t v;
    memcpy(&v, rgba, 4);
    for (int r = y0; r < y1; r++) {
        if (!in_share(r, rect.share, rect.shares)) continue;
        /* the image is malloc'd, its rows whole pixels: 32-bit stores */
        uint32_t *row = (uint32_t *)(void *)(im->px + ((size_t)r * (size_t)im->w + (size_t)x0) * 4);
        for (int i = 0; i < x1 - x0; i++) row[i] = v;
    }
}

/* ---- triangles and quads ------------------------------------------------ */

/* Edges in fixed point, as llvmpipe rasterised them: vertices snapped to
 * 1/SUBPIXEL of a pixel, so which pixel a shared or pixel-aligned edge
 * gives to which side is decided exactly, by the tie rule. */
enum { SUBPIXEL = 256 };

/* A polygon of up to 4 vertices keeps at most 8 once clipped to a rectangle. */
enum { MAX_OUTLINE = 8, GUARD = 64 };

typedef struct edges {
    int n;
    long long a[MAX_OUTLINE], b[MAX_OUTLINE], c[MAX_OUTLINE]; /* a X + b Y + c >= 0 inside,
                                                                 X, Y in 1/SUBPIXEL px */
    int tie_in[MAX_OUTLINE];                                  /* a centre on it is inside */
    double x0[MAX_OUTLINE], dx[MAX_OUTLINE]; /* where it crosses row y [px]: x0 + dx y */
} edges;

/* The outline (x, y pairs, n of them) clipped to the side x * sx >= lim
 * (sx = +1 or -1, on x or, with axis 1, on y); returns the count left. */
static int clip_side(const float *in, int n, float *out, int axis, float sx, float lim) {
    int m = 0;
    for (int k = 0; k < n; k++) {
        const float *p = in + 2 * k, *q = in + 2 * ((k + 1) % n);
        const float dp = sx * p[axis] - lim, dq = sx * q[axis] - lim;
        if (dp >= 0) {
            out[2 * m] = p[0];
            out[2 * m + 1] = p[1];
            m++;
        }
        if ((dp >= 0) != (dq >= 0)) {
            const float t = dp / (dp - dq);
            out[2 * m] = p[0] + t * (q[0] - p[0]);
            out[2 * m + 1] = p[1] + t * (q[1] - p[1]);
            m++;
        }
    }
    return m;
}

/* The outline of p clipped to the image widened by GUARD px: edges as far
 * out as the fixed point needs to stay exact, however far a vertex lies. */
static int outline(const raster_vertex *const *p, int n, const raster_image *im, float *xy) {
    float a[2 * MAX_OUTLINE], b[2 * MAX_OUTLINE];
    for (int k = 0; k < n; k++) {
        a[2 * k] = p[k]->x;
        a[2 * k + 1] = p[k]->y;
    }
    n = clip_side(a, n, b, 0, 1.0f, -(float)GUARD);
    n = clip_side(b, n, a, 0, -1.0f, -(float)(im->w + GUARD));
    n = clip_side(a, n, b, 1, 1.0f, -(float)GUARD);
    n = clip_side(b, n, xy, 1, -1.0f, -(float)(im->h + GUARD));
    return n;
}

static long long snap(float x) { return (long long)llrint((double)x * SUBPIXEL); }

/* Is the centre of pixel (i, r) inside? */
static int inside(const edges *e, int i, int r) {
    const long long X = (long long)i * SUBPIXEL + SUBPIXEL / 2;
    const long long Y = (long long)r * SUBPIXEL + SUBPIXEL / 2;
    for (int k = 0; k < e->n; k++) {
        const long long v = e->a[k] * X + e->b[k] * Y + e->c[k];
        if (v < 0 || (v == 0 && !e->tie_in[k])) return 0;
    }
    return 1;
}

/* The pixels [*i0, *i1] of row r (within [bx0, bx1)) whose centres are
 * inside; 0 if none.  The span from the edges is near enough: its ends are
 * then found by the exact test. */
static int row_span(const edges *e, int r, int bx0, int bx1, int *i0, int *i1) {
    double lo = bx0, hi = bx1;
    for (int k = 0; k < e->n; k++) {
        if (e->a[k] == 0) {
            const long long v = e->b[k] * ((long long)r * SUBPIXEL + SUBPIXEL / 2) + e->c[k];
            if (v < 0 || (v == 0 && !e->tie_in[k])) return 0;
        } else if (e->a[k] > 0) {
            lo = MAXF(lo, e->x0[k] + e->dx[k] * ((double)r + 0.5));
        } else {
            hi = MINF(hi, e->x0[k] + e->dx[k] * ((double)r + 0.5));
        }
    }
    if (!(lo <= hi)) return 0;
    int a = MAXF((int)ceil(lo - 0.5) - 1, bx0), b = MINF((int)floor(hi - 0.5) + 1, bx1 - 1);
    while (a <= b && !inside(e, a, r)) a++;
    while (b >= a && !inside(e, b, r)) b--;
    *i0 = a;
    *i1 = b;
    return a <= b;
}

/* The dash pattern's coverage at distance s along the polyline: inside an
 * "on" interval, +0.5 so a dash end is anti-aliased over one pixel. */
static float dash_coverage(const float *dash, float s) {
    const float period = dash[0] + dash[1] + dash[2] + dash[3];
    const float t = s - period * floorf(s / period);
    const float on2 = dash[0] + dash[1];
    const float in1 = MINF(t, dash[0] - t), in2 = MINF(t - on2, on2 + dash[2] - t);
    const float in3 = t - period; /* the next period's first dash, for the fade-in before it */
    const float in = MAXF(MAXF(in1, in2), in3);
    return MINF(MAXF(in + 0.5f, 0.0f), 1.0f);
}

/* A pixel's coverage under program at (u, v). */
static float coverage(raster_program program, const raster_vertex *q, const raster_atlas *atlas,
                      float u, float v) {
    if (program == RASTER_GLYPH) {
        const int tx = (int)floorf(u), ty = (int)floorf(v);
        if (!atlas || tx < 0 || ty < 0 || tx >= atlas->size || ty >= atlas->size) return 0.0f;
        return (float)atlas->px[(size_t)ty * (size_t)atlas->size + (size_t)tx] / 255.0f;
    }
    const float along = MAXF(MAXF(-u, u - q->len), 0.0f);
    const float d = sqrtf(along * along + v * v);
    float cov = MINF(MAXF(q->hw + 0.5f - d, 0.0f), 1.0f);
    if (program == RASTER_DASHED && q->dash[0] > 0.0f)
        cov *= dash_coverage(q->dash, q->s0 + MINF(MAXF(u, 0.0f), q->len));
    return cov;
}

/* A convex polygon of n (3 or 4) vertices in order around it; u and v
 * are the plane through the first three, the flat attributes the last's. */
static void polygon(raster_image *im, const raster_vertex *const *p, int n, raster_program program,
                    raster_clip clip, const raster_atlas *atlas) {
    const raster_vertex *a = p[0], *b = p[1], *c = p[2], *q = p[n - 1];
    const float x0 = a->x, y0 = a->y, x1 = b->x, y1 = b->y, x2 = c->x, y2 = c->y;
    const float area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (!(area != 0.0f)) return; /* degenerate, or NaN */
    for (int k = 0; k < n; k++)
        if (!isfinite(p[k]->x) || !isfinite(p[k]->y)) return;
    float xy[2 * MAX_OUTLINE];
    const int m = outline(p, n, im, xy);
    if (m < 3) return;
    float minx = xy[0], maxx = xy[0], miny = xy[1], maxy = xy[1];
    for (int k = 1; k < m; k++) {
        minx = MINF(minx, xy[2 * k]);
        maxx = MAXF(maxx, xy[2 * k]);
        miny = MINF(miny, xy[2 * k + 1]);
        maxy = MAXF(maxy, xy[2 * k + 1]);
    }
    int bx0 = (int)floorf(minx), bx1 = (int)ceilf(maxx);
    int by0 = (int)floorf(miny), by1 = (int)ceilf(maxy);
    bx0 = MAXF(bx0, MAXF(clip.x0, 0));
    by0 = MAXF(by0, MAXF(clip.y0, 0));
    bx1 = MINF(bx1, MINF(clip.x1, im->w));
    by1 = MINF(by1, MINF(clip.y1, im->h));
    if (bx0 >= bx1 || by0 >= by1) return;
    /* the orientation as the snapped outline has it (nothing if it collapsed) */
    long long X[MAX_OUTLINE], Y[MAX_OUTLINE], twice = 0;
    for (int k = 0; k < m; k++) {
        X[k] = snap(xy[2 * k]);
        Y[k] = snap(xy[2 * k + 1]);
    }
    for (int k = 0; k < m; k++) twice += X[k] * Y[(k + 1) % m] - X[(k + 1) % m] * Y[k];
    if (twice == 0) return;
    const long long sgn = twice > 0 ? 1 : -1;
    edges e = {m, {0}, {0}, {0}, {0}, {0}, {0}};
    for (int k = 0; k < m; k++) {
        const long long fx = X[k], fy = Y[k], tx = X[(k + 1) % m], ty = Y[(k + 1) % m];
        e.a[k] = -(ty - fy) * sgn;
        e.b[k] = (tx - fx) * sgn;
        e.c[k] = -(e.a[k] * fx + e.b[k] * fy);
        e.tie_in[k] = e.a[k] > 0 || (e.a[k] == 0 && e.b[k] < 0);
        if (e.a[k] != 0) {
            e.x0[k] = -(double)e.c[k] / (double)e.a[k] / SUBPIXEL;
            e.dx[k] = -(double)e.b[k] / (double)e.a[k];
        }
    }
    /* u and v as planes: value at a, slope in x and in y */
    const float inv = 1.0f / area;
    const float du1 = b->u - a->u, du2 = c->u - a->u, dv1 = b->v - a->v, dv2 = c->v - a->v;
    const float ux = (du1 * (y2 - y0) - du2 * (y1 - y0)) * inv;
    const float uy = (du2 * (x1 - x0) - du1 * (x2 - x0)) * inv;
    const float vx = (dv1 * (y2 - y0) - dv2 * (y1 - y0)) * inv;
    const float vy = (dv2 * (x1 - x0) - dv1 * (x2 - x0)) * inv;
    const float rgb[3] = {(float)q->rgba[0] / 255.0f, (float)q->rgba[1] / 255.0f,
                          (float)q->rgba[2] / 255.0f};
    const float alpha = (float)q->rgba[3] / 255.0f;
#if defined(__SSE2__)
    const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
    const __m128 len = _mm_set1_ps(q->len), edge = _mm_set1_ps(q->hw + 0.5f);
    const __m128 va = _mm_set1_ps(alpha), rgb1 = _mm_set_ps(1.0f, rgb[2], rgb[1], rgb[0]);
    const __m128 au = _mm_set1_ps(a->u), av = _mm_set1_ps(a->v);
    const __m128 sux = _mm_set1_ps(ux), svx = _mm_set1_ps(vx), vx0 = _mm_set1_ps(x0);
    const __m128 lane = _mm_set_ps(3.5f, 2.5f, 1.5f, 0.5f);
    const int fill = q->hw >= RASTER_FILL_HW;
#endif
    /* an axis-aligned polygon covers the same columns in every row it
     * covers, and the rows it covers run without a gap */
    int upright = 1;
    for (int k = 0; k < e.n; k++) upright &= e.a[k] == 0 || e.b[k] == 0;
    int ra = by0, rb = by1 - 1, span0 = 0, span1 = -1;
    if (upright) {
        while (ra <= rb && !row_span(&e, ra, bx0, bx1, &span0, &span1)) ra++;
        while (rb >= ra && !inside(&e, span0, rb)) rb--;
    }
    for (int g = ra / RASTER_ROW_GROUP; g * RASTER_ROW_GROUP <= rb; g++) {
        if (g % clip.shares != clip.share) continue;
        const int g0 = MAXF(ra, g * RASTER_ROW_GROUP);
        const int g1 = MINF(rb, g * RASTER_ROW_GROUP + RASTER_ROW_GROUP - 1);
        for (int r = g0; r <= g1; r++) {
            int i0 = span0, i1 = span1;
            if (!upright && !row_span(&e, r, bx0, bx1, &i0, &i1)) continue;
            const float py = (float)r + 0.5f;
            unsigned char *row = im->px + (size_t)r * (size_t)im->w * 4;
            int i = i0;
#if defined(__SSE2__)
            if (program == RASTER_SOLID) {
                const __m128 uyr = _mm_set1_ps(uy * (py - y0)), vyr = _mm_set1_ps(vy * (py - y0));
                /* four at a time; a last group reaching past i1 has those lanes at alpha 0
                 * (which leaves a pixel as it is), while it stays inside the row */
                for (; i <= i1 && i + 3 < im->w; i += 4) {
                    const __m128 dx = _mm_sub_ps(_mm_add_ps(_mm_set1_ps((float)i), lane), vx0);
                    const __m128 u = _mm_add_ps(_mm_add_ps(au, _mm_mul_ps(sux, dx)), uyr);
                    const __m128 v = _mm_add_ps(_mm_add_ps(av, _mm_mul_ps(svx, dx)), vyr);
                    __m128 cov = one;
                    if (!fill) {
                        const __m128 along =
                            _mm_max_ps(_mm_max_ps(_mm_sub_ps(zero, u), _mm_sub_ps(u, len)), zero);
                        const __m128 d =
                            _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(along, along), _mm_mul_ps(v, v)));
                        cov = _mm_min_ps(_mm_max_ps(_mm_sub_ps(edge, d), zero), one);
                    }
                    const int left = i1 - i + 1;
                    const __m128 in =
                        _mm_cmplt_ps(_mm_set_ps(3, 2, 1, 0), _mm_set1_ps((float)left));
                    const __m128 al = _mm_and_ps(in, _mm_mul_ps(va, cov));
                    if (_mm_movemask_ps(_mm_cmpgt_ps(al, zero))) over_4px(row + 4 * i, rgb1, al);
                }
            }
#endif
            for (; i <= i1; i++) {
                const float px = (float)i + 0.5f;
                const float u = a->u + ux * (px - x0) + uy * (py - y0);
                const float v = a->v + vx * (px - x0) + vy * (py - y0);
                over_px(row + 4 * i, rgb, alpha * coverage(program, q, atlas, u, v));
            }
        }
    }
}

void raster_triangle(raster_image *im, const raster_vertex *a, const raster_vertex *b,
                     const raster_vertex *c, raster_program program, raster_clip clip,
                     const raster_atlas *atlas) {
    const raster_vertex *p[3] = {a, b, c};
    polygon(im, p, 3, program, clip, atlas);
}

void raster_quad(raster_image *im, const raster_vertex *a, const raster_vertex *b,
                 const raster_vertex *c, const raster_vertex *d, raster_program program,
                 raster_clip clip, const raster_atlas *atlas) {
    const raster_vertex *p[4] = {a, b, c, d};
    polygon(im, p, 4, program, clip, atlas);
}

/* ---- column spans ----------------------------------------------------------- */

static inline float column_alpha(float lo, float hi, float nlo, float nhi, float y, float edge,
                                 float alpha) {
    const float d0 = MAXF(MAXF(lo - y, y - hi), 0.0f), d1 = MAXF(MAXF(nlo - y, y - nhi), 0.0f);
    const float best = MINF(d0 * d0, 1.0f + d1 * d1);
    return alpha * MINF(MAXF(edge - sqrtf(best), 0.0f), 1.0f);
}

void raster_columns(raster_image *im, int x0, int n, int r0, int r1, const float *lo,
                    const float *hi, const float *nlo, const float *nhi, float hw,
                    const float rgb[3], float alpha, int share, int shares) {
    /* the image's columns only */
    int k0 = x0 < 0 ? -x0 : 0, k1 = x0 + n > im->w ? im->w - x0 : n;
    r0 = r0 < 0 ? 0 : r0;
    r1 = r1 > im->h - 1 ? im->h - 1 : r1;
    const float edge = hw + 0.5f;
    for (int r = r0; r <= r1; r++) {
        if (!in_share(r, share, shares)) continue;
        const float y = (float)r + 0.5f;
        unsigned char *row = im->px + ((size_t)r * (size_t)im->w + (size_t)x0) * 4;
        int k = k0;
#if defined(__SSE2__)
        const __m128 vy = _mm_set1_ps(y), zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
        const __m128 vedge = _mm_set1_ps(edge), va = _mm_set1_ps(alpha);
        const __m128 rgb1 = _mm_set_ps(1.0f, rgb[2], rgb[1], rgb[0]);
        for (; k + 4 <= k1; k += 4) {
            const __m128 d0 = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_loadu_ps(lo + k), vy),
                                                    _mm_sub_ps(vy, _mm_loadu_ps(hi + k))),
                                         zero);
            const __m128 d1 = _mm_max_ps(_mm_max_ps(_mm_sub_ps(_mm_loadu_ps(nlo + k), vy),
                                                    _mm_sub_ps(vy, _mm_loadu_ps(nhi + k))),
                                         zero);
            const __m128 best = _mm_min_ps(_mm_mul_ps(d0, d0), _mm_add_ps(one, _mm_mul_ps(d1, d1)));
            const __m128 a = _mm_mul_ps(
                va, _mm_min_ps(_mm_max_ps(_mm_sub_ps(vedge, _mm_sqrt_ps(best)), zero), one));
            if (_mm_movemask_ps(_mm_cmpgt_ps(a, zero))) over_4px(row + 4 * k, rgb1, a);
        }
#endif
        for (; k < k1; k++)
            over_px(row + 4 * k, rgb, column_alpha(lo[k], hi[k], nlo[k], nhi[k], y, edge, alpha));
    }
}

/* ---- images --------------------------------------------------------------- */

void raster_image_over(raster_image *im, const unsigned char *rgba, int w, int h, int x, int y,
                       int opaque) {
    const int i0 = x < 0 ? -x : 0, i1 = x + w > im->w ? im->w - x : w;
    if (i1 <= i0) return;
    for (int r = 0; r < h; r++) {
        const int ty = y + r;
        if (ty < 0 || ty >= im->h) continue;
        const unsigned char *src = rgba + (size_t)(h - 1 - r) * (size_t)w * 4;
        unsigned char *dst = im->px + ((size_t)ty * (size_t)im->w + (size_t)x) * 4;
        if (opaque) {
            memcpy(dst + 4 * i0, src + 4 * i0, (size_t)(i1 - i0) * 4);
            continue;
        }
        for (int i = i0; i < i1; i++) {
            const unsigned char *s = src + 4 * i;
            unsigned char *d = dst + 4 * i;
            const unsigned inv = 255u - s[3];
            for (int ch = 0; ch < 4; ch++) {
                const unsigned v = s[ch] + mul255(d[ch], inv);
                d[ch] = (unsigned char)(v > 255u ? 255u : v);
            }
        }
    }
}

/* One row's n RGBA pixels as RGB: four bytes a pixel, each store's fourth
 * overwritten by the next, the last pixel three. */
static void row_to_rgb(const unsigned char *s, unsigned char *d, int n) {
    for (int i = 0; i + 1 < n; i++) memcpy(d + 3 * i, s + 4 * i, 4);
    if (n > 0) memcpy(d + 3 * (n - 1), s + 4 * (n - 1), 3);
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <tmmintrin.h>
/* The same with SSSE3, 16 pixels at a time: each 4 shuffled to 12 bytes
 * and joined into three 16-byte stores. */
__attribute__((target("ssse3"))) static void row_to_rgb_ssse3(const unsigned char *s,
                                                              unsigned char *d, int n) {
    const __m128i pack = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    int x = 0;
    for (; x + 16 <= n; x += 16, s += 64, d += 48) {
        const __m128i a = _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(const void *)s), pack);
        const __m128i b =
            _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(const void *)(s + 16)), pack);
        const __m128i c =
            _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(const void *)(s + 32)), pack);
        const __m128i e =
            _mm_shuffle_epi8(_mm_loadu_si128((const __m128i *)(const void *)(s + 48)), pack);
        /* 12 + 4 | 8 + 8 | 4 + 12 bytes */
        _mm_storeu_si128((__m128i *)(void *)d, _mm_or_si128(a, _mm_slli_si128(b, 12)));
        _mm_storeu_si128((__m128i *)(void *)(d + 16),
                         _mm_or_si128(_mm_srli_si128(b, 4), _mm_slli_si128(c, 8)));
        _mm_storeu_si128((__m128i *)(void *)(d + 32),
                         _mm_or_si128(_mm_srli_si128(c, 8), _mm_slli_si128(e, 4)));
    }
    row_to_rgb(s, d, n - x);
}
#endif

void raster_row_to_rgb(const unsigned char *rgba, unsigned char *rgb, int n) {
#if defined(__x86_64__) && defined(__GNUC__)
    if (__builtin_cpu_supports("ssse3")) {
        row_to_rgb_ssse3(rgba, rgb, n);
        return;
    }
#endif
    row_to_rgb(rgba, rgb, n);
}

void raster_to_rgb(const raster_image *im, unsigned char *rgb, int share, int shares) {
    for (int r = 0; r < im->h; r++)
        if (in_share(r, share, shares))
            raster_row_to_rgb(im->px + (size_t)r * (size_t)im->w * 4,
                              rgb + (size_t)r * (size_t)im->w * 3, im->w);
}

/* ---- threads ---------------------------------------------------------------- */

/* A figure hands its threads a job every fraction of a millisecond, and
 * waking a sleeping thread costs about as much as a job: so a thread waits
 * for the next job spinning, for up to SPIN polls (a few milliseconds),
 * before it sleeps, unless told to rest (raster_pool_rest). */
enum { POOL_MAX = 8, SPIN = 200000 };

typedef struct helper {
    struct raster_pool *pool;
    int index; /* 1 .. threads - 1 (the caller is 0) */
    pthread_t thread;
} helper;

struct raster_pool {
    int threads, started; /* threads: the caller's included; started: helpers running */
    helper helpers[POOL_MAX - 1];
    /* the job: written before `job` is raised, read after it is seen */
    void (*fn)(void *arg, int share, int shares);
    void *arg;
    atomic_ulong job;   /* counts the jobs handed out */
    atomic_int pending; /* helpers still on the job */
    atomic_int closing; /* 1: helpers leave */
    atomic_int resting; /* 1: helpers sleep at once when idle */
    pthread_mutex_t mu; /* for sleeping: */
    pthread_cond_t go, done;
    int sleepers, caller_sleeps;
};

static inline void relax(void) {
#if defined(__SSE2__)
    _mm_pause();
#endif
}

static void *helper_main(void *arg) {
    const helper *h = arg;
    raster_pool *p = h->pool;
    unsigned long seen = 0;
    for (;;) {
        unsigned long now = atomic_load_explicit(&p->job, memory_order_acquire);
        for (int k = 0; now == seen && k < SPIN && !atomic_load(&p->closing) &&
                        !atomic_load_explicit(&p->resting, memory_order_relaxed);
             k++) {
            relax();
            now = atomic_load_explicit(&p->job, memory_order_acquire);
        }
        if (now == seen) {
            pthread_mutex_lock(&p->mu);
            p->sleepers++;
            while ((now = atomic_load(&p->job)) == seen && !atomic_load(&p->closing))
                pthread_cond_wait(&p->go, &p->mu);
            p->sleepers--;
            pthread_mutex_unlock(&p->mu);
        }
        if (atomic_load(&p->closing)) return NULL;
        seen = now;
        p->fn(p->arg, h->index, p->threads);
        if (atomic_fetch_sub_explicit(&p->pending, 1, memory_order_acq_rel) == 1) {
            pthread_mutex_lock(&p->mu);
            if (p->caller_sleeps) pthread_cond_signal(&p->done);
            pthread_mutex_unlock(&p->mu);
        }
    }
}

raster_pool *raster_pool_create(int threads) {
    if (threads < 1) threads = 1;
    if (threads > POOL_MAX) threads = POOL_MAX;
    raster_pool *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->threads = threads;
    atomic_init(&p->job, 0);
    atomic_init(&p->pending, 0);
    atomic_init(&p->closing, 0);
    atomic_init(&p->resting, 0);
    pthread_mutex_init(&p->mu, NULL);
    pthread_cond_init(&p->go, NULL);
    pthread_cond_init(&p->done, NULL);
    for (int k = 1; k < threads; k++) {
        helper *h = &p->helpers[k - 1];
        h->pool = p;
        h->index = k;
        if (pthread_create(&h->thread, NULL, helper_main, h) != 0) break;
        p->started++;
    }
    if (p->started != threads - 1) {
        raster_pool_free(p);
        return NULL;
    }
    return p;
}

void raster_pool_free(raster_pool *p) {
    if (!p) return;
    pthread_mutex_lock(&p->mu);
    atomic_store(&p->closing, 1);
    pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    for (int k = 0; k < p->started; k++) pthread_join(p->helpers[k].thread, NULL);
    pthread_cond_destroy(&p->go);
    pthread_cond_destroy(&p->done);
    pthread_mutex_destroy(&p->mu);
    free(p);
}

void raster_pool_run(raster_pool *p, void (*fn)(void *arg, int share, int shares), void *arg) {
    if (!p || p->threads == 1) {
        fn(arg, 0, 1);
        return;
    }
    p->fn = fn;
    p->arg = arg;
    atomic_store_explicit(&p->resting, 0, memory_order_relaxed);
    atomic_store_explicit(&p->pending, p->threads - 1, memory_order_relaxed);
    atomic_fetch_add_explicit(&p->job, 1, memory_order_release);
    pthread_mutex_lock(&p->mu);
    if (p->sleepers > 0) pthread_cond_broadcast(&p->go);
    pthread_mutex_unlock(&p->mu);
    fn(arg, 0, p->threads);
    for (int k = 0; k < SPIN && atomic_load_explicit(&p->pending, memory_order_acquire) > 0; k++)
        relax();
    if (atomic_load_explicit(&p->pending, memory_order_acquire) > 0) {
        pthread_mutex_lock(&p->mu);
        p->caller_sleeps = 1;
        while (atomic_load(&p->pending) > 0) pthread_cond_wait(&p->done, &p->mu);
        p->caller_sleeps = 0;
        pthread_mutex_unlock(&p->mu);
    }
}

void raster_pool_rest(raster_pool *p) {
    if (p) atomic_store_explicit(&p->resting, 1, memory_order_relaxed);
}
