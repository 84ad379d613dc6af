/* glyph_atlas: keys in an open-addressed table, images on shelves (rows of
 * similar height, filled left to right), coverage as canvas.frag computes
 * it for a capsule, the capsules of one glyph combined as blending them one
 * over another would. */
#include "glyph_atlas.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum {
    SLOTS = 16384,           /* power of two */
    MAX_ENTRIES = SLOTS / 2, /* beyond this the atlas counts as full */
    MAX_SHELVES = 256
};

typedef struct entry {
    glyph_key key;
    glyph_cell cell;
} entry;

typedef struct shelf {
    int y, h, x; /* rows [y, y + h), filled up to column x */
} shelf;

struct glyph_atlas {
    int size;
    unsigned char *pixels;
    int slot[SLOTS]; /* index into entries + 1; 0: empty */
    entry *entries;
    int n_entries;
    shelf shelves[MAX_SHELVES];
    int n_shelves, next_y; /* the first row no shelf has */
    float *scratch;        /* coverage of the image being made */
    int cap_scratch;
};

static uint32_t mix(uint32_t h, uint32_t v) {
    h ^= v;
    h *= 16777619u; /* FNV-1a's prime, a word at a time */
    return h ^ (h >> 15);
}

static uint32_t bits(float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static uint32_t hash(const glyph_key *k) {
    uint32_t h = 2166136261u;
    h = mix(h, k->cp);
    h = mix(h, bits(k->em));
    h = mix(h, bits(k->angle));
    h = mix(h, bits(k->width));
    h = mix(h, (uint32_t)(k->fx * GLYPH_SUBPIXEL + k->fy));
    return h;
}

static int same(const glyph_key *a, const glyph_key *b) {
    return a->cp == b->cp && bits(a->em) == bits(b->em) && bits(a->angle) == bits(b->angle) &&
           bits(a->width) == bits(b->width) && a->fx == b->fx && a->fy == b->fy;
}

glyph_atlas *glyph_atlas_create(int size) {
    if (size <= 0 || size > 8192) return NULL;
    glyph_atlas *a = calloc(1, sizeof *a);
    if (!a) return NULL;
    a->size = size;
    a->pixels = calloc((size_t)size * (size_t)size, 1);
    a->entries = malloc(MAX_ENTRIES * sizeof *a->entries);
    if (!a->pixels || !a->entries) {
        glyph_atlas_free(a);
        return NULL;
    }
    return a;
}

void glyph_atlas_free(glyph_atlas *a) {
    if (!a) return;
    free(a->pixels);
    free(a->entries);
    free(a->scratch);
    free(a);
}

const glyph_cell *glyph_atlas_find(const glyph_atlas *a, const glyph_key *key) {
    for (uint32_t i = hash(key) & (SLOTS - 1);; i = (i + 1) & (SLOTS - 1)) {
        int e = a->slot[i];
        if (e == 0) return NULL;
        if (same(&a->entries[e - 1].key, key)) return &a->entries[e - 1].cell;
    }
}

void glyph_atlas_reset(glyph_atlas *a) {
    memset(a->slot, 0, sizeof a->slot);
    a->n_entries = 0;
    a->n_shelves = 0;
    a->next_y = 0;
}

/* A place for a w x h image: a shelf no more than a quarter taller (so
 * little is wasted), else a new shelf; 0 if there is none. */
static int place(glyph_atlas *a, int w, int h, int *x, int *y) {
    if (w > a->size || h > a->size) return 0;
    for (int i = 0; i < a->n_shelves; i++) {
        shelf *s = &a->shelves[i];
        if (s->h >= h && s->h <= h + h / 4 + 1 && s->x + w <= a->size) {
            *x = s->x;
            *y = s->y;
            s->x += w;
            return 1;
        }
    }
    if (a->n_shelves == MAX_SHELVES || a->next_y + h > a->size) return 0;
    shelf *s = &a->shelves[a->n_shelves++];
    s->y = a->next_y;
    s->h = h;
    s->x = w;
    a->next_y += h;
    *x = 0;
    *y = s->y;
    return 1;
}

/* Adds one capsule's coverage to the w x h image whose top-left pixel is
 * (bx, by): at each pixel centre, clamp(hw + 0.5 - distance) * alpha, as
 * canvas.frag, combined with what is there as a blend over it would. */
static void capsule_coverage(float *img, int w, int h, int bx, int by, const float *s, float hw,
                             float alpha) {
    float x0 = s[0], y0 = s[1], dx = s[2] - s[0], dy = s[3] - s[1];
    float len = sqrtf(dx * dx + dy * dy), ux = 1.0f, uy = 0.0f;
    if (len > 0.0f) {
        ux = dx / len;
        uy = dy / len;
    }
    float r = hw + 1.0f;
    int i0 = (int)floorf(fminf(s[0], s[2]) - r) - bx, i1 = (int)ceilf(fmaxf(s[0], s[2]) + r) - bx;
    int j0 = (int)floorf(fminf(s[1], s[3]) - r) - by, j1 = (int)ceilf(fmaxf(s[1], s[3]) + r) - by;
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 > w) i1 = w;
    if (j1 > h) j1 = h;
    for (int j = j0; j < j1; j++) {
        float py = (float)(by + j) + 0.5f - y0;
        for (int i = i0; i < i1; i++) {
            float px = (float)(bx + i) + 0.5f - x0;
            float u = px * ux + py * uy, v = py * ux - px * uy;
            float along = fmaxf(fmaxf(-u, u - len), 0.0f);
            float d = sqrtf(along * along + v * v);
            float c = hw + 0.5f - d;
            if (c <= 0.0f) continue;
            c = (c < 1.0f ? c : 1.0f) * alpha;
            float *p = &img[(size_t)j * (size_t)w + (size_t)i];
            *p += c * (1.0f - *p);
        }
    }
}

static unsigned char to_byte(float c) { return (unsigned char)(c * 255.0f + 0.5f); }

/* The columns [*i0, *i1) and rows [*j0, *j1) of the w x h image outside
 * which every pixel rounds to 0: the quad a glyph is drawn with covers no
 * more. */
static void ink_box(const float *img, int w, int h, int *i0, int *i1, int *j0, int *j1) {
    *i0 = w;
    *i1 = 0;
    *j0 = h;
    *j1 = 0;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++)
            if (to_byte(img[(size_t)j * (size_t)w + (size_t)i]) != 0) {
                if (i < *i0) *i0 = i;
                if (i + 1 > *i1) *i1 = i + 1;
                if (j < *j0) *j0 = j;
                if (j + 1 > *j1) *j1 = j + 1;
            }
    if (*i1 <= *i0) *i0 = *i1 = *j0 = *j1 = 0;
}

/* The caller has checked that there is room for one more. */
static void add_entry(glyph_atlas *a, const glyph_key *key, const glyph_cell *cell) {
    uint32_t i = hash(key) & (SLOTS - 1);
    while (a->slot[i] != 0) i = (i + 1) & (SLOTS - 1);
    entry *e = &a->entries[a->n_entries++];
    e->key = *key;
    e->cell = *cell;
    a->slot[i] = a->n_entries;
}

const glyph_cell *glyph_atlas_keep(glyph_atlas *a, const glyph_key *key, const float *seg, int n,
                                   float hw, float alpha, glyph_status *status) {
    *status = GLYPH_KEPT;
    glyph_cell cell = {0, 0, 0, 0, 0, 0};
    if (n > 0) {
        float x0 = seg[0], x1 = seg[0], y0 = seg[1], y1 = seg[1];
        for (int k = 0; k < 2 * n; k++) {
            x0 = fminf(x0, seg[2 * k]);
            x1 = fmaxf(x1, seg[2 * k]);
            y0 = fminf(y0, seg[2 * k + 1]);
            y1 = fmaxf(y1, seg[2 * k + 1]);
        }
        float r = hw + 1.0f; /* coverage ends hw + 0.5 from a stroke's centre */
        if (!(x1 - x0 + 2.0f * r < (float)a->size && y1 - y0 + 2.0f * r < (float)a->size)) {
            *status = GLYPH_TOO_LARGE;
            return NULL;
        }
        cell.dx = (int)floorf(x0 - r);
        cell.dy = (int)floorf(y0 - r);
        cell.w = (int)ceilf(x1 + r) - cell.dx;
        cell.h = (int)ceilf(y1 + r) - cell.dy;
    }
    if (a->n_entries == MAX_ENTRIES) {
        *status = GLYPH_FULL;
        return NULL;
    }
    if (cell.w > 0) {
        int need = cell.w * cell.h;
        if (need > a->cap_scratch) {
            float *q = realloc(a->scratch, (size_t)need * sizeof *q);
            if (!q) {
                *status = GLYPH_NO_MEMORY;
                return NULL;
            }
            a->scratch = q;
            a->cap_scratch = need;
        }
        memset(a->scratch, 0, (size_t)need * sizeof *a->scratch);
        for (int k = 0; k < n; k++)
            capsule_coverage(a->scratch, cell.w, cell.h, cell.dx, cell.dy, seg + 4 * k, hw, alpha);
        int i0, i1, j0, j1;
        ink_box(a->scratch, cell.w, cell.h, &i0, &i1, &j0, &j1);
        const float *src0 = a->scratch + (size_t)j0 * (size_t)cell.w + (size_t)i0;
        int stride = cell.w;
        cell.dx += i0;
        cell.dy += j0;
        cell.w = i1 - i0;
        cell.h = j1 - j0;
        if (cell.w > 0 && !place(a, cell.w, cell.h, &cell.ax, &cell.ay)) {
            *status = GLYPH_FULL;
            return NULL;
        }
        for (int j = 0; j < cell.h; j++) {
            unsigned char *row = a->pixels + (size_t)(cell.ay + j) * (size_t)a->size + cell.ax;
            const float *src = src0 + (size_t)j * (size_t)stride;
            for (int i = 0; i < cell.w; i++) row[i] = to_byte(src[i]);
        }
        if (cell.w == 0) cell.h = 0;
    }
    add_entry(a, key, &cell);
    return &a->entries[a->n_entries - 1].cell;
}

const unsigned char *glyph_atlas_pixels(const glyph_atlas *a) { return a->pixels; }
int glyph_atlas_size(const glyph_atlas *a) { return a->size; }
