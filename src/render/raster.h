/* raster: the 2-D canvas's pixels, drawn on the CPU.
 *
 * An image is premultiplied RGBA8, rows top-down.  Every primitive blends
 * as glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA) does on an 8-bit target in
 * llvmpipe, which drew these pixels before: the source is
 * colour x alpha x 255 rounded to nearest (even), the destination is
 * scaled by (255 - alpha) / 255 rounded to nearest, and the sum saturates.
 * Pixels are sampled at their centres (x + 0.5, y + 0.5).
 *
 * Where SSE2 is there (every x86-64), runs of pixels go four at a time; the
 * scalar code gives the same bytes. */
#ifndef DS_RENDER_RASTER_H
#define DS_RENDER_RASTER_H

#include <stddef.h>

typedef struct raster_image {
    unsigned char *px; /* w * h * 4 bytes */
    int w, h;
} raster_image;

/* A fill's half width: coverage is 1 everywhere inside its triangles. */
#define RASTER_FILL_HW 1.0e6f

/* One vertex of the canvas's triangles.  u, v are interpolated; the rest
 * is the triangle's (taken from its last vertex). */
typedef struct raster_vertex {
    float x, y;            /* pixels */
    float u, v;            /* along / across the segment [px]; a glyph's atlas texel */
    float len, hw, s0;     /* segment length, half width, dash distance at its start */
    float dash[4];         /* on, off, on, off; dash[0] <= 0: solid */
    unsigned char rgba[4]; /* straight alpha */
} raster_vertex;

typedef enum raster_program {
    /* coverage clamp(hw + 0.5 - d) from the distance d to the segment
     * [0, len] x {0} in (u, v): lines, discs, fills */
    RASTER_SOLID,
    RASTER_DASHED, /* the same times the dash pattern's coverage along u */
    RASTER_GLYPH   /* coverage from the atlas texel (u, v), unfiltered */
} raster_program;

/* Pixels [x0, x1) x [y0, y1), of the rows this share of the work draws:
 * those whose group of RASTER_ROW_GROUP rows is `share` modulo `shares`
 * (share 0 of 1: all). */
enum { RASTER_ROW_GROUP = 4 };
typedef struct raster_clip {
    int x0, y0, x1, y1;
    int share, shares;
} raster_clip;

/* The coverage images text comes from: size x size bytes. */
typedef struct raster_atlas {
    const unsigned char *px;
    int size;
} raster_atlas;

/* Sets the pixels of rect (clipped to the image; its share of the rows) to rgba. */
void raster_fill(raster_image *im, raster_clip rect, const unsigned char rgba[4]);

/* Blends one triangle: the pixels whose centres it covers, within clip.  A
 * centre on an edge belongs to the triangle right of it, or above it for a
 * horizontal edge (llvmpipe's rule for GL's bottom-left origin), so two
 * triangles sharing an edge cover each pixel once. */
void raster_triangle(raster_image *im, const raster_vertex *a, const raster_vertex *b,
                     const raster_vertex *c, raster_program program, raster_clip clip,
                     const raster_atlas *atlas);

/* A convex quadrilateral a, b, c, d (in order around it) drawn as one
 * polygon: the pixels its two triangles would cover, each once.  u and v
 * must be affine over it (they are taken as the plane through a, b, c);
 * the flat attributes are d's. */
void raster_quad(raster_image *im, const raster_vertex *a, const raster_vertex *b,
                 const raster_vertex *c, const raster_vertex *d, raster_program program,
                 raster_clip clip, const raster_atlas *atlas);

/* Columns x0 .. x0+n-1, rows r0 .. r1 (inclusive) of a line drawn as
 * vertical spans: column k's own span lo[k] .. hi[k] and the union of its
 * neighbours' nlo[k] .. nhi[k] (pixel rows, top-down; an empty span is
 * (1e15, -1e15)), widened by half width hw (0.5 .. 1.5).  A pixel's
 * coverage is clamp(hw + 0.5 - sqrt(min(d0^2, 1 + d1^2))) for its distances
 * d0, d1 to the two spans; rgb straight, alpha the line's.  Each of the
 * four arrays holds n + 3 floats (the last three are read, not used).
 * Only the rows of share modulo shares, as in raster_clip. */
void raster_columns(raster_image *im, int x0, int n, int r0, int r1, const float *lo,
                    const float *hi, const float *nlo, const float *nhi, float hw,
                    const float rgb[3], float alpha, int share, int shares);

/* Blends (or, opaque, copies) a premultiplied RGBA image of w x h with rows
 * bottom-up, its top-left corner on pixel (x, y); what falls outside the
 * image is left out. */
void raster_image_over(raster_image *im, const unsigned char *rgba, int w, int h, int x, int y,
                       int opaque);

/* n RGBA pixels as n RGB ones (the alpha dropped). */
void raster_row_to_rgb(const unsigned char *rgba, unsigned char *rgb, int n);

/* The image's colour without its alpha, rows top-down, into rgb (w * h *
 * 3): the rows of share modulo shares, as in raster_clip. */
void raster_to_rgb(const raster_image *im, unsigned char *rgb, int share, int shares);

/* Threads that draw shares of an image's rows side by side (raster_clip's
 * groups of rows, interleaved, so each share meets about as much work
 * wherever it lies): every pixel is drawn by the same code whatever the
 * split, so the bytes do not depend on the thread count. */
typedef struct raster_pool raster_pool;
/* threads >= 1 (1: the caller's alone, no thread started); NULL when out
 * of memory or when no thread could start. */
raster_pool *raster_pool_create(int threads);
void raster_pool_free(raster_pool *p);
/* Runs fn(arg, share, shares) for share 0 .. shares-1, one a thread (the
 * caller's among them), and returns when all are done.  p NULL: fn(arg, 0,
 * 1) on the caller's thread. */
void raster_pool_run(raster_pool *p, void (*fn)(void *arg, int share, int shares), void *arg);
/* No job is coming soon: the helpers sleep instead of spinning for one. */
void raster_pool_rest(raster_pool *p);

/* The canvas's threads, for what is drawn into its image directly. */
struct ds_canvas;
raster_pool *ds_canvas_raster_pool(struct ds_canvas *c);

#endif
