/* ds_deflate_image: a zlib stream (RFC 1950/1951) for the scanlines of an
 * RGB8 image, each led by PNG filter byte 0 (none).
 *
 * Why not zlib's deflate: drillscope's images are plots and rendered
 * frames, large flat areas with edges, and on them zlib spends most of its
 * time hashing every position.  Here the only match candidates are the pixel to the left (distance
 * 3: runs of one colour) and the pixel above (distance = one scanline: rows that repeat, vertical
 * lines), compared sixteen bytes at a time, so a flat area costs a compare per 258 bytes and
 * nothing is hashed; a stretch with neither candidate is found sixteen bytes at a time too and goes
 * out as literals.  Each block of symbols gets its own dynamic Huffman codes, so the literals of
 * anti-aliased edges and shading still compress.  Dense figures come out
 * smaller than zlib's, text-only ones larger (zlib finds the repeated
 * glyphs), in a fraction of the time: docs/performance.md has the figures. */
#define _GNU_SOURCE /* sched_getcpu, CPU sets, pthread_attr_setaffinity_np */
#include "deflate.h"

#include <pthread.h>
#include <sched.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

enum {
    MIN_MATCH = 3,
    MAX_MATCH = 258,
    WINDOW = 32768,
    BLOCK_SYMBOLS = 1 << 15, /* symbols per block: fresh codes this often */
    NLIT = 286,              /* literal/length alphabet (0-255, 256 end, 257-285) */
    NDIST = 30,
    NCL = 19, /* code-length alphabet */
    MAX_BITS = 15,
    MAX_CL_BITS = 7,
};

static const uint16_t LEN_BASE[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                      15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
static const uint8_t LEN_EXTRA[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t DIST_BASE[30] = {
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
static const uint8_t DIST_EXTRA[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                       6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
static const uint8_t CL_ORDER[NCL] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                      11, 4,  12, 3, 13, 2, 14, 1, 15};

/* A symbol of the LZ77 pass is one number: a literal byte (0..255), or a
 * match of length l from candidate k (0: the left pixel, 1: the pixel above)
 * at match_symbol(l, k).  One number indexes both the block's histogram and
 * its table of codes. */
typedef uint16_t symbol;
enum { MATCH_SYMBOLS = 256, N_SYM = MATCH_SYMBOLS + 2 * (MAX_MATCH - MIN_MATCH + 1) };

static inline symbol match_symbol(int len, int candidate) {
    return (symbol)(MATCH_SYMBOLS + 2 * (len - MIN_MATCH) + candidate);
}

typedef struct code {
    uint16_t bits; /* bit-reversed, ready for LSB-first output */
    uint8_t len;
} code;

typedef struct writer {
    unsigned char *buf;
    size_t len, cap;
    uint64_t acc;
    int n; /* bits in acc */
    int failed;
} writer;

static int reserve(writer *w, size_t more) {
    if (w->len + more <= w->cap) return 1;
    size_t cap = w->cap * 2 > w->len + more ? w->cap * 2 : w->len + more;
    unsigned char *b = realloc(w->buf, cap);
    if (!b) {
        w->failed = 1;
        return 0;
    }
    w->buf = b;
    w->cap = cap;
    return 1;
}

/* Appends len (<= 32) bits, LSB first; the caller reserved the room. */
static inline void put(writer *w, uint32_t bits, int len) {
    w->acc |= (uint64_t)bits << w->n;
    w->n += len;
    if (w->n >= 32) {
        uint32_t v = (uint32_t)w->acc;
        w->buf[w->len] = (unsigned char)v;
        w->buf[w->len + 1] = (unsigned char)(v >> 8);
        w->buf[w->len + 2] = (unsigned char)(v >> 16);
        w->buf[w->len + 3] = (unsigned char)(v >> 24);
        w->len += 4;
        w->acc >>= 32;
        w->n -= 32;
    }
}

static void flush_bits(writer *w) {
    while (w->n > 0) {
        w->buf[w->len++] = (unsigned char)w->acc;
        w->acc >>= 8;
        w->n -= 8;
    }
    w->acc = 0;
    w->n = 0;
}

/* ---- Huffman codes -------------------------------------------------------- */

/* Code lengths for freq[0..n) (n <= NLIT), none longer than limit.  At least
 * two symbols get a code (a one-symbol code is not complete), so a dummy is
 * added when fewer are used. */
static void code_lengths(const uint32_t *freq_in, int n, int limit, uint8_t *len) {
    uint32_t freq[NLIT];
    int used = 0;
    for (int i = 0; i < n; i++) {
        freq[i] = freq_in[i];
        used += freq[i] > 0;
    }
    for (int i = 0; used < 2 && i < n; i++)
        if (freq[i] == 0) {
            freq[i] = 1;
            used++;
        }
    for (;;) {
        /* leaves sorted by frequency, then the two-queue Huffman merge */
        int leaf[NLIT], m = 0;
        for (int i = 0; i < n; i++)
            if (freq[i] > 0) leaf[m++] = i;
        for (int i = 1; i < m; i++) { /* insertion sort: m <= 286 */
            int s = leaf[i], j = i - 1;
            while (j >= 0 && freq[leaf[j]] > freq[s]) {
                leaf[j + 1] = leaf[j];
                j--;
            }
            leaf[j + 1] = s;
        }
        uint64_t weight[2 * NLIT];
        int parent[2 * NLIT];
        for (int i = 0; i < m; i++) weight[i] = freq[leaf[i]];
        int next_leaf = 0, next_node = m, nodes = m;
        for (int k = 0; k < m - 1; k++) {
            int pick[2];
            for (int t = 0; t < 2; t++) {
                if (next_leaf < m && (next_node >= nodes || weight[next_leaf] <= weight[next_node]))
                    pick[t] = next_leaf++;
                else
                    pick[t] = next_node++;
            }
            weight[nodes] = weight[pick[0]] + weight[pick[1]];
            parent[pick[0]] = parent[pick[1]] = nodes;
            nodes++;
        }
        int depth[2 * NLIT], deepest = 0;
        depth[nodes - 1] = 0;
        for (int i = nodes - 2; i >= 0; i--) {
            depth[i] = depth[parent[i]] + 1;
            if (i < m && depth[i] > deepest) deepest = depth[i];
        }
        if (deepest <= limit) {
            memset(len, 0, (size_t)n);
            for (int i = 0; i < m; i++) len[leaf[i]] = (uint8_t)depth[i];
            return;
        }
        /* too deep: flatten the distribution and build again */
        for (int i = 0; i < n; i++)
            if (freq[i] > 0) freq[i] = (freq[i] >> 1) | 1;
    }
}

/* Canonical codes (RFC 1951 3.2.2), bit-reversed for LSB-first output. */
static void make_codes(const uint8_t *len, int n, code *out) {
    int count[MAX_BITS + 1] = {0};
    for (int i = 0; i < n; i++) count[len[i]]++;
    count[0] = 0;
    uint32_t next[MAX_BITS + 1], c = 0;
    for (int b = 1; b <= MAX_BITS; b++) {
        c = (c + (uint32_t)count[b - 1]) << 1;
        next[b] = c;
    }
    for (int i = 0; i < n; i++) {
        out[i].len = len[i];
        if (!len[i]) continue;
        uint32_t v = next[len[i]]++, r = 0;
        for (int b = 0; b < len[i]; b++) r |= ((v >> b) & 1u) << (len[i] - 1 - b);
        out[i].bits = (uint16_t)r;
    }
}

/* ---- LZ77 ---------------------------------------------------------------- */

/* Bytes equal at a and b, up to max, eight at a time.  (a and b may
 * overlap: a run copies from three bytes back.) */
static inline int match_length_rows(const unsigned char *a, const unsigned char *b, int max) {
    int l = 0;
#if defined(__SSE2__)
    while (l + 16 <= max) {
        const __m128i x = _mm_loadu_si128((const __m128i *)(const void *)(a + l));
        const __m128i y = _mm_loadu_si128((const __m128i *)(const void *)(b + l));
        const unsigned diff = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(x, y)) ^ 0xffffu;
        if (diff) return l + __builtin_ctz(diff);
        l += 16;
    }
#endif
    while (l + 8 <= max) {
        uint64_t x, y;
        memcpy(&x, a + l, 8);
        memcpy(&y, b + l, 8);
        if (x != y) return l + (__builtin_ctzll(x ^ y) >> 3); /* little-endian */
        l += 8;
    }
    while (l < max && a[l] == b[l]) l++;
    return l;
}

typedef struct tables {
    uint8_t len_sym[MAX_MATCH + 1]; /* length -> code index (0..28) */
    int dist_sym[2];                /* candidate -> distance code */
    size_t dist[2];
} tables;

static int dist_code(size_t d) {
    int c = 0;
    while (c + 1 < NDIST && DIST_BASE[c + 1] <= d) c++;
    return c;
}

/* One block: Huffman codes from the symbols' histogram (counted as the
 * symbols were made), header, symbols. */
static void write_block(writer *w, const symbol *s, int ns, const tables *t, const uint32_t *hist,
                        int final) {
    uint32_t lf[NLIT] = {0}, df[NDIST] = {0};
    memcpy(lf, hist, sizeof(uint32_t) * 256);
    lf[256] = 1;
    for (int l = MIN_MATCH; l <= MAX_MATCH; l++)
        for (int k = 0; k < 2; k++) {
            const uint32_t h = hist[match_symbol(l, k)];
            lf[257 + t->len_sym[l]] += h;
            df[t->dist_sym[k]] += h;
        }
    uint8_t ll[NLIT + NDIST];
    code lc[NLIT], dc[NDIST];
    code_lengths(lf, NLIT, MAX_BITS, ll);
    code_lengths(df, NDIST, MAX_BITS, ll + NLIT);
    make_codes(ll, NLIT, lc);
    make_codes(ll + NLIT, NDIST, dc);
    int hlit = NLIT, hdist = NDIST;
    while (hlit > 257 && ll[hlit - 1] == 0) hlit--;
    while (hdist > 1 && ll[NLIT + hdist - 1] == 0) hdist--;
    /* the code lengths, one sequence, run-length coded with 16/17/18 */
    uint8_t seq[NLIT + NDIST];
    memcpy(seq, ll, (size_t)hlit);
    memcpy(seq + hlit, ll + NLIT, (size_t)hdist);
    int nseq = hlit + hdist;
    uint8_t rle[NLIT + NDIST], extra[NLIT + NDIST];
    int nr = 0;
    uint32_t cf[NCL] = {0};
    for (int i = 0; i < nseq;) {
        int v = seq[i], run = 1;
        while (i + run < nseq && seq[i + run] == v) run++;
        if (v == 0 && run >= 3) {
            int r = run > 138 ? 138 : run;
            rle[nr] = r >= 11 ? 18 : 17;
            extra[nr++] = (uint8_t)(r >= 11 ? r - 11 : r - 3);
            i += r;
        } else if (v != 0 && run >= 4) {
            rle[nr] = (uint8_t)v; /* the length once, then repeats of it */
            extra[nr++] = 0;
            int r = run - 1 > 6 ? 6 : run - 1;
            rle[nr] = 16;
            extra[nr++] = (uint8_t)(r - 3);
            i += 1 + r;
        } else {
            rle[nr] = (uint8_t)v;
            extra[nr++] = 0;
            i++;
        }
    }
    for (int i = 0; i < nr; i++) cf[rle[i]]++;
    uint8_t cl[NCL];
    code cc[NCL];
    code_lengths(cf, NCL, MAX_CL_BITS, cl);
    make_codes(cl, NCL, cc);
    int hclen = NCL;
    while (hclen > 4 && cl[CL_ORDER[hclen - 1]] == 0) hclen--;

    /* room: the header (< 700 bytes), then at most 15 + 5 + 15 + 13 bits
     * per symbol */
    if (!reserve(w, 1024 + (size_t)ns * 6)) return;
    put(w, (uint32_t) final, 1);
    put(w, 2, 2); /* dynamic Huffman codes */
    put(w, (uint32_t)(hlit - 257), 5);
    put(w, (uint32_t)(hdist - 1), 5);
    put(w, (uint32_t)(hclen - 4), 4);
    for (int i = 0; i < hclen; i++) put(w, cl[CL_ORDER[i]], 3);
    static const int RLE_EXTRA_BITS[3] = {2, 3, 7};
    for (int i = 0; i < nr; i++) {
        put(w, cc[rle[i]].bits, cc[rle[i]].len);
        if (rle[i] >= 16) put(w, extra[i], RLE_EXTRA_BITS[rle[i] - 16]);
    }
    /* a match is two writes: length code with its extra bits, distance
     * code with its extra bits (both fit 32 bits), looked up per length
     * and per candidate */
    uint32_t len_bits[MAX_MATCH + 1], dist_bits[2];
    uint8_t len_n[MAX_MATCH + 1], dist_n[2];
    for (int l = MIN_MATCH; l <= MAX_MATCH; l++) {
        int ls = t->len_sym[l];
        const code *c = &lc[257 + ls];
        len_bits[l] = c->bits | (uint32_t)(l - LEN_BASE[ls]) << c->len;
        len_n[l] = (uint8_t)(c->len + LEN_EXTRA[ls]);
    }
    for (int k = 0; k < 2; k++) {
        int dsym = t->dist_sym[k];
        dist_bits[k] = dc[dsym].bits | (uint32_t)(t->dist[k] - DIST_BASE[dsym]) << dc[dsym].len;
        dist_n[k] = (uint8_t)(dc[dsym].len + DIST_EXTRA[dsym]);
    }
    /* Then every symbol is one write of at most 48 bits from one table
     * (literals at 0..255, a match of length l from candidate k at 256 +
     * 2 (l - 3) + k), stored eight bytes at a time: no branch on the kind
     * of symbol, which the rows' mix of literals and matches mispredicts.
     * The room reserved above covers the eight-byte stores'
     * overhang. */
    uint64_t sym_bits[N_SYM];
    uint8_t sym_n[N_SYM];
    for (int v = 0; v < 256; v++) {
        sym_bits[v] = lc[v].bits;
        sym_n[v] = lc[v].len;
    }
    for (int l = MIN_MATCH; l <= MAX_MATCH; l++)
        for (int k = 0; k < 2; k++) {
            const int i = match_symbol(l, k);
            sym_bits[i] = len_bits[l] | (uint64_t)dist_bits[k] << len_n[l];
            sym_n[i] = (uint8_t)(len_n[l] + dist_n[k]);
        }
    while (w->n >= 8) { /* fewer than 8 bits pending, so 48 more fit */
        w->buf[w->len++] = (unsigned char)w->acc;
        w->acc >>= 8;
        w->n -= 8;
    }
    unsigned char *out = w->buf + w->len;
    uint64_t acc = w->acc;
    int n = w->n;
    for (int i = 0; i < ns; i++) {
        acc |= sym_bits[s[i]] << n;
        n += sym_n[s[i]];
        memcpy(out, &acc, 8); /* little-endian: the low bits first */
        out += n >> 3;
        acc >>= n & ~7;
        n &= 7;
    }
    w->len = (size_t)(out - w->buf);
    w->acc = acc;
    w->n = n;
    put(w, lc[256].bits, lc[256].len);
}

/* Adler-32 (RFC 1950) continuing from `adler`; zlib's byte-serial loop was
 * a quarter of the encoder's time.  With SSE2 (every x86-64), 16 bytes at a
 * time: s1 gains their sum (psadbw), s2 gains 16 s1 plus the bytes weighted
 * 16..1 (pmaddwd), the 16 s1 terms summed as a prefix of the block sums.
 * Reduced modulo 65521 every 5552 bytes (zlib's bound for 32-bit sums). */
static uint32_t adler32_rows(uint32_t adler, const unsigned char *p, size_t n) {
    enum { BASE = 65521, NMAX = 5552 };
    uint32_t s1 = adler & 0xffff, s2 = adler >> 16;
    while (n > 0) {
        size_t chunk = n < NMAX ? n : NMAX, k = 0;
        n -= chunk;
#if defined(__SSE2__)
        const __m128i zero = _mm_setzero_si128();
        const __m128i w_lo = _mm_setr_epi16(16, 15, 14, 13, 12, 11, 10, 9);
        const __m128i w_hi = _mm_setr_epi16(8, 7, 6, 5, 4, 3, 2, 1);
        __m128i sums = zero, prefix = zero, weighted = zero;
        size_t blocks = chunk / 16;
        for (; k < blocks * 16; k += 16, p += 16) {
            __m128i v = _mm_loadu_si128((const __m128i *)(const void *)p);
            prefix = _mm_add_epi32(prefix, sums);
            sums = _mm_add_epi32(sums, _mm_sad_epu8(v, zero));
            weighted = _mm_add_epi32(
                weighted, _mm_add_epi32(_mm_madd_epi16(_mm_unpacklo_epi8(v, zero), w_lo),
                                        _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), w_hi)));
        }
        uint32_t a[4], b[4], c[4];
        _mm_storeu_si128((__m128i *)(void *)a, sums);
        _mm_storeu_si128((__m128i *)(void *)b, prefix);
        _mm_storeu_si128((__m128i *)(void *)c, weighted);
        uint64_t add2 = (uint64_t)16 * blocks * s1 + (uint64_t)16 * (b[0] + b[2]) + (uint64_t)c[0] +
                        c[1] + c[2] + c[3];
        s2 = (uint32_t)((s2 + add2) % BASE);
        s1 += a[0] + a[2];
#endif
        for (; k < chunk; k++) {
            s1 += *p++;
            s2 += s1;
        }
        s1 %= BASE;
        s2 %= BASE;
    }
    return s2 << 16 | s1;
}

/* The LZ77 pass over the stream without building it: row y is its filter
 * byte then its pixels, and the byte one scanline back is the same byte of
 * row y - 1.  Matches stop at the end of a row (one symbol more per row). */
typedef struct lz {
    writer w;
    symbol *sym;
    int ns;
    const tables *t;
    uint32_t hist[N_SYM]; /* this block's symbol counts */
} lz;

static void emit(lz *z, symbol s, int final) {
    z->sym[z->ns] = s;
    z->hist[s]++;
    if (++z->ns == BLOCK_SYMBOLS || final) {
        write_block(&z->w, z->sym, z->ns, z->t, z->hist, final);
        z->ns = 0;
        memset(z->hist, 0, sizeof z->hist);
    }
}

/* The n bytes at p as literals: in one loop while the block has room. */
static void emit_literals(lz *z, const unsigned char *p, int n) {
    if (z->ns + n >= BLOCK_SYMBOLS) {
        for (int k = 0; k < n; k++) emit(z, p[k], 0);
        return;
    }
    for (int k = 0; k < n; k++) {
        z->sym[z->ns + k] = p[k];
        z->hist[p[k]]++;
    }
    z->ns += n;
}

#if defined(__SSE2__)
/* Bit k (k < 14) set where the three bytes at a + k equal those at b + k:
 * where a match with b's distance can start. */
static inline unsigned match_starts(const unsigned char *a, const unsigned char *b) {
    const unsigned m = (unsigned)_mm_movemask_epi8(
        _mm_cmpeq_epi8(_mm_loadu_si128((const __m128i *)(const void *)a),
                       _mm_loadu_si128((const __m128i *)(const void *)b)));
    return m & m >> 1 & m >> 2 & 0x3fffu;
}
#endif

/* A band of rows, compressed on its own: bands are cut at fixed rows (so
 * the bytes do not depend on the number of threads) and joined as one
 * stream.  A band may match the row above it, which the decoder already
 * has; every band but the last ends on a byte boundary (an empty stored
 * block, as zlib's Z_SYNC_FLUSH does). */
typedef struct band {
    const unsigned char *rgb; /* the whole image */
    const tables *t;
    int width, y0, y1, first, last;
    size_t stride;
    unsigned char *out; /* malloc'd */
    size_t len;
    uint32_t adler; /* of this band's stream bytes */
    int failed;
} band;

static void encode_band(band *b) {
    const int bytes = b->width * 3;
    const size_t row = (size_t)bytes + 1;
    const int above_ok = row <= WINDOW;
    lz z = {{0}, malloc(sizeof(symbol) * BLOCK_SYMBOLS), 0, b->t, {0}};
    /* room for a quarter of the rows' bytes: frames and figures need less,
     * so the buffer rarely grows (growing copies it into fresh pages) */
    if (!z.sym || !reserve(&z.w, row * (size_t)(b->y1 - b->y0) / 4 + 1024)) {
        free(z.sym);
        free(z.w.buf);
        b->failed = 1;
        return;
    }
    if (b->first) {
        z.w.buf[z.w.len++] = 0x78; /* deflate, 32 KiB window */
        z.w.buf[z.w.len++] = 0x01; /* fastest; (0x78 * 256 + 0x01) % 31 == 0 */
    }
    uint32_t adler = 1; /* Adler-32 of nothing */
    static const unsigned char FILTER_NONE = 0;
    for (int y = b->y0; y < b->y1 && !z.w.failed; y++) {
        const unsigned char *r = b->rgb + (size_t)y * b->stride;
        const unsigned char *up = y > 0 && above_ok ? r - b->stride : NULL;
        const int final = b->last && y == b->y1 - 1;
        adler = adler32_rows(adler32_rows(adler, &FILTER_NONE, 1), r, (size_t)bytes);
        int i = 0; /* pixel bytes done */
        /* the filter byte: with the row above, as one match */
        int l1 =
            up ? 1 + match_length_rows(r, up, bytes < MAX_MATCH - 1 ? bytes : MAX_MATCH - 1) : 0;
        if (l1 >= MIN_MATCH) {
            i = l1 - 1;
            emit(&z, match_symbol(l1, 1), final && i == bytes);
        } else {
            emit(&z, 0, 0); /* filter byte 0 as a literal */
        }
        while (i < bytes) {
#if defined(__SSE2__)
            /* literals in bulk: 14 positions at a time are tested for three
             * bytes equal to the left pixel's or the above pixel's, the only
             * way a match starts; where none is, they are literals */
            if (i >= 3 && i + 18 <= bytes) {
                const unsigned starts =
                    match_starts(r + i, r + i - 3) | (up ? match_starts(r + i, up + i) : 0);
                const int lits = starts ? __builtin_ctz(starts) : 14;
                emit_literals(&z, r + i, lits);
                i += lits;
                if (lits == 14) continue;
            }
#endif
            int max = bytes - i < MAX_MATCH ? bytes - i : MAX_MATCH;
            int l0 = i >= 3 ? match_length_rows(r + i, r + i - 3, max) : 0;
            /* the left pixel wins a tie: no need to look above after a full match */
            l1 = up && l0 < max ? match_length_rows(r + i, up + i, max) : 0;
            if (l0 >= MIN_MATCH || l1 >= MIN_MATCH) {
                int k = l1 > l0; /* the nearer distance on a tie: fewer extra bits */
                int l = k ? l1 : l0;
                i += l;
                emit(&z, match_symbol(l, k), final && i == bytes);
            } else {
                emit(&z, r[i], final && i + 1 == bytes);
                i++;
            }
        }
    }
    if (!b->last && z.ns > 0 && !z.w.failed) write_block(&z.w, z.sym, z.ns, z.t, z.hist, 0);
    free(z.sym);
    if (z.w.failed || !reserve(&z.w, 16 + 4)) { /* the last band gets the Adler-32 too */
        free(z.w.buf);
        b->failed = 1;
        return;
    }
    if (!b->last) put(&z.w, 0, 3); /* empty stored block: BFINAL 0, BTYPE 00 */
    flush_bits(&z.w);
    if (!b->last) {
        static const unsigned char LEN_NLEN[4] = {0x00, 0x00, 0xff, 0xff};
        memcpy(z.w.buf + z.w.len, LEN_NLEN, 4);
        z.w.len += 4;
    }
    b->out = z.w.buf;
    b->len = z.w.len;
    b->adler = adler;
}

typedef struct band_run {
    band *first;
    int n;
} band_run;

static void *band_thread(void *arg) {
    const band_run *r = arg;
    for (int k = 0; k < r->n; k++) encode_band(r->first + k);
    return NULL;
}

/* Starts a band's thread on the CPUs other than this thread's, where it can
 * run at once.  Left to itself, Linux starts a new thread on its creator's
 * CPU, where it waits for this one to finish its own bands, and two
 * threads take as long as one.
 * Returns 1 when the thread started. */
static int start_elsewhere(pthread_t *t, void *(*fn)(void *), void *arg) {
#if defined(__linux__)
    cpu_set_t others;
    const int cpu = sched_getcpu();
    const size_t here = (size_t)cpu;
    if (cpu >= 0 && here < CPU_SETSIZE && sched_getaffinity(0, sizeof others, &others) == 0 &&
        CPU_ISSET(here, &others) && CPU_COUNT(&others) > 1) {
        CPU_CLR(here, &others);
        pthread_attr_t attr;
        if (pthread_attr_init(&attr) == 0) {
            int ok = pthread_attr_setaffinity_np(&attr, sizeof others, &others) == 0 &&
                     pthread_create(t, &attr, fn, arg) == 0;
            pthread_attr_destroy(&attr);
            if (ok) return 1;
        }
    }
#endif
    return pthread_create(t, NULL, fn, arg) == 0;
}

/* 8 bands for most images (720 rows and up): an even split on 2 or 4 threads */
enum { MAX_BANDS = DS_DEFLATE_MAX_PIECES, BAND_ROWS = 64 };

int ds_deflate_image(const unsigned char *rgb, int width, int height, size_t stride, int threads,
                     ds_deflate_pieces *out) {
    out->n = 0;
    const size_t row = (size_t)width * 3 + 1; /* a scanline in the stream */
    tables t;
    for (int l = MIN_MATCH, c = 0; l <= MAX_MATCH; l++) {
        while (c + 1 < 29 && LEN_BASE[c + 1] <= l) c++;
        t.len_sym[l] = (uint8_t)c;
    }
    t.dist[0] = 3;
    t.dist[1] = row;
    t.dist_sym[0] = dist_code(3);
    t.dist_sym[1] = dist_code(row);

    int nb = height / BAND_ROWS;
    nb = nb < 1 ? 1 : nb > MAX_BANDS ? MAX_BANDS : nb;
    band bands[MAX_BANDS];
    for (int k = 0; k < nb; k++)
        bands[k] = (band){.rgb = rgb,
                          .t = &t,
                          .width = width,
                          .y0 = (int)((long long)height * k / nb),
                          .y1 = (int)((long long)height * (k + 1) / nb),
                          .first = k == 0,
                          .last = k == nb - 1,
                          .stride = stride};
    /* threads take contiguous runs of bands; this thread takes the first */
    int nt = threads < 1 ? 1 : threads > nb ? nb : threads;
    pthread_t tid[MAX_BANDS];
    int started[MAX_BANDS] = {0};
    band_run runs[MAX_BANDS];
    for (int k = 0; k < nt; k++) {
        int a = nb * k / nt, e = nb * (k + 1) / nt;
        runs[k] = (band_run){bands + a, e - a};
    }
    for (int k = 1; k < nt; k++) {
        started[k] = start_elsewhere(&tid[k], band_thread, &runs[k]);
        if (!started[k]) band_thread(&runs[k]); /* no thread: do it here */
    }
    band_thread(&runs[0]);
    for (int k = 1; k < nt; k++)
        if (started[k]) pthread_join(tid[k], NULL);

    int failed = 0;
    for (int k = 0; k < nb; k++) failed |= bands[k].failed;
    if (failed) {
        for (int k = 0; k < nb; k++) free(bands[k].out);
        return -1;
    }
    uLong adler = adler32(0L, Z_NULL, 0);
    for (int k = 0; k < nb; k++)
        adler = adler32_combine(adler, bands[k].adler,
                                (z_off_t)(row * (size_t)(bands[k].y1 - bands[k].y0)));
    band *last = &bands[nb - 1];
    for (int sh = 24; sh >= 0; sh -= 8) last->out[last->len++] = (unsigned char)(adler >> sh);
    out->n = nb;
    for (int k = 0; k < nb; k++) {
        out->data[k] = bands[k].out;
        out->len[k] = bands[k].len;
    }
    return 0;
}

void ds_deflate_pieces_free(ds_deflate_pieces *p) {
    for (int k = 0; k < p->n; k++) free(p->data[k]);
    p->n = 0;
}
