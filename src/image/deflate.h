/* ds_deflate_image: drillscope's own zlib-stream encoder for PNG image
 * data (see io/deflate.c for why and how). */
#ifndef DS_IO_DEFLATE_H
#define DS_IO_DEFLATE_H

#include <stddef.h>

enum { DS_DEFLATE_MAX_PIECES = 8 };

/* A zlib stream in pieces, one per band of rows, to be stored one after
 * the other (a PNG's IDAT chunks may split the stream anywhere): the bands
 * are compressed apart and never copied into one buffer. */
typedef struct ds_deflate_pieces {
    unsigned char *data[DS_DEFLATE_MAX_PIECES]; /* malloc'd */
    size_t len[DS_DEFLATE_MAX_PIECES];
    int n;
} ds_deflate_pieces;

/* Compresses the height scanlines of an RGB8 image (rows `stride` bytes
 * apart), each led by PNG filter byte 0, into a zlib stream: the content of
 * a PNG's IDAT chunks.  Bands of rows are compressed by up to `threads`
 * threads; the bytes are the same for any number.  The pieces are the
 * caller's, for ds_deflate_pieces_free.  Returns 0, or -1 when memory runs
 * out (nothing to free then). */
int ds_deflate_image(const unsigned char *rgb, int width, int height, size_t stride, int threads,
                     ds_deflate_pieces *out);

void ds_deflate_pieces_free(ds_deflate_pieces *p);

#endif
