/* glyph_atlas: the canvas's glyphs kept as coverage images, in memory.
 *
 * A glyph's image is a function of its key alone (code point, em size,
 * angle, stroke width and where its origin falls within a pixel, in
 * quarters), rasterised here on the CPU with the canvas's own coverage
 * model: where it sits in the atlas and what was kept before never change
 * a pixel of it, so frames stay independent of what a process drew before. */
#ifndef DS_RENDER_GLYPH_ATLAS_H
#define DS_RENDER_GLYPH_ATLAS_H

/* Where a glyph's origin falls within its pixel is kept to 1/GLYPH_SUBPIXEL. */
enum { GLYPH_SUBPIXEL = 4 };

typedef struct glyph_key {
    unsigned int cp;
    float em, angle, width; /* width: the stroke's, px */
    int fx, fy;             /* the origin's offset in its pixel [1/GLYPH_SUBPIXEL px] */
} glyph_key;

/* A kept image: w x h pixels at (ax, ay) in the atlas (top-left origin);
 * its top-left pixel is (dx, dy) pixels from the glyph's whole-pixel
 * origin.  w == 0: the glyph has no ink. */
typedef struct glyph_cell {
    int ax, ay, w, h;
    int dx, dy;
} glyph_cell;

typedef struct glyph_atlas glyph_atlas;

/* Why glyph_atlas_keep kept no image. */
typedef enum glyph_status {
    GLYPH_KEPT = 0,
    GLYPH_FULL,      /* no room left: glyph_atlas_reset, then keep it again */
    GLYPH_TOO_LARGE, /* larger than the atlas: draw its strokes instead */
    GLYPH_NO_MEMORY
} glyph_status;

/* An atlas of size x size one-byte pixels; NULL if memory ran out. */
glyph_atlas *glyph_atlas_create(int size);
void glyph_atlas_free(glyph_atlas *a);

/* The kept image of key, or NULL. */
const glyph_cell *glyph_atlas_find(const glyph_atlas *a, const glyph_key *key);

/* Keeps key's image: the union of n capsules seg[4i .. 4i+3] = (x0, y0,
 * x1, y1), in pixels from the glyph's whole-pixel origin, of half width hw,
 * their coverage scaled by alpha.  Returns its cell, or NULL with *status
 * saying why. */
const glyph_cell *glyph_atlas_keep(glyph_atlas *a, const glyph_key *key, const float *seg, int n,
                                   float hw, float alpha, glyph_status *status);

/* Forgets every image. */
void glyph_atlas_reset(glyph_atlas *a);

/* The pixels, size x size, row 0 on top. */
const unsigned char *glyph_atlas_pixels(const glyph_atlas *a);
int glyph_atlas_size(const glyph_atlas *a);

#endif
