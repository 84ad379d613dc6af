/* ds_deflate_image: drillscope's own zlib-stream encoder for PNG image
 * data (see io/deflate.c for why and how). */
#ifndef DS_IO_DEFLATE_H
#define DS_IO_DEFLATE_H

#include <stddef.h>

/* Compresses the height scanlines of an RGB8 image (rows `stride` bytes
 * apart), each led by PNG filter byte 0, into a zlib stream: the content of
 * a PNG's IDAT chunks.  Bands of rows are compressed by up to `threads`
 * threads; the bytes are the same for any number.  *out (malloc'd,
 * *out_len bytes) is the caller's.  Returns 0, or -1 when memory runs out
 * (nothing to free then). */
int ds_deflate_image(const unsigned char *rgb, int width, int height, size_t stride, int threads,
                     unsigned char **out, size_t *out_len);

#endif
