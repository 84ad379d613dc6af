/* ds_gl: an offscreen OpenGL 3.3 core context with a multisampled framebuffer.
 *
 * The only module that knows about OSMesa (src/render/gl_backend.c), so an
 * EGL-surfaceless backend can replace it without touching scene or plot code.
 * Rendering goes into a framebuffer object with `samples` multisamples; the
 * readback resolves it into a single-sample buffer and returns rows TOP-DOWN
 * (first row = top of the image), RGB8, ready for PNG.
 *
 * Threads: a GL context is current per thread.  A ds_gl may be used by one
 * thread at a time; ds_gl_bind makes it current on the calling thread.
 * Several ds_gl may live in different threads (there is no global state here;
 * llvmpipe itself is thread safe per context). */
#ifndef DS_GL_H
#define DS_GL_H

#include <stddef.h>

#include "drillscope/ds_error.h"
#include "ds_shader.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_gl ds_gl;

/* Keeps Mesa's shader disk cache off, unless the environment already
 * chooses one (MESA_SHADER_CACHE_DIR, MESA_SHADER_CACHE_DISABLE or their
 * MESA_GLSL_ forms): by default it writes under $XDG_CACHE_HOME or
 * ~/.cache, outside any output directory.  Call once at the start of the
 * process, before any thread or context (it sets the environment). */
void ds_gl_disk_cache_off(void);

/* Whether the environment chooses a shader cache (one of the variables
 * above is set). */
int ds_gl_disk_cache_chosen(void);

/* Points Mesa's shader disk cache at dir, a directory of the caller's own
 * output: processes that start GL after this share their compiled
 * shaders, and a later run reuses them.  Call before any thread or context
 * (it sets the environment). */
void ds_gl_disk_cache_at(const char *dir);

/* Creates a context and framebuffers of width x height pixels with `samples`
 * multisamples (4 is the usual choice; 0 disables multisampling; more than
 * the driver supports is clamped).  If multisampling is unavailable, renders
 * with 0 samples and prints a warning on stderr.  The context is left current
 * on the calling thread with the render framebuffer bound.  On success *out
 * is owned by the caller (ds_gl_free).  Errors: DS_ERR_RANGE (bad size),
 * DS_ERR_NOMEM, DS_ERR_GL naming what failed; *out is then NULL. */
int ds_gl_create(int width, int height, int samples, ds_gl **out, ds_error *err);

/* Reallocates the framebuffers for a new size (contents are undefined
 * afterwards) and binds the render framebuffer.  Same errors as create; on
 * error the old size is kept. */
int ds_gl_resize(ds_gl *gl, int width, int height, ds_error *err);

/* Makes the context current on this thread, binds the render framebuffer and
 * sets the viewport to the whole image.  Call before drawing. */
void ds_gl_bind(ds_gl *gl);

/* Resolves the multisampled image, waits for rendering (glFinish) and copies
 * it into rgb_top_down: width*height*3 bytes, rows top-down, no padding.
 * Leaves the render framebuffer bound.  DS_ERR_GL if GL reported an error
 * since the last call (the message names the GL error). */
int ds_gl_read_rgb(ds_gl *gl, unsigned char *rgb_top_down, ds_error *err);

/* The w x h pixels from (x, y) (top-left origin) of the render framebuffer
 * (resolved first, if multisampled), RGBA8 as drawn, into dst: rows
 * top-down, dst_stride bytes apart.  Waits for the rendering.  DS_ERR_RANGE
 * for a rectangle outside the image, DS_ERR_GL as ds_gl_read_rgb. */
int ds_gl_read_rgba(ds_gl *gl, int x, int y, int w, int h, unsigned char *dst, size_t dst_stride,
                    ds_error *err);

int ds_gl_width(const ds_gl *gl);
int ds_gl_height(const ds_gl *gl);
int ds_gl_samples(const ds_gl *gl); /* samples actually in use (0 = none) */

/* A layer: a render target of its own size in gl's context, multisampled,
 * for the part of an image that needs it (the 3-D view) while the rest is
 * drawn single-sampled with analytic anti-aliasing: on llvmpipe 4x MSAA
 * costs in clears, blending and the resolve over every pixel it covers.
 * gl must be single-sampled (samples 0).  samples as for ds_gl_create,
 * with the same limit and fallback.  *out is the caller's (ds_gl_layer_free,
 * before ds_gl_free). */
typedef struct ds_gl_layer ds_gl_layer;
int ds_gl_layer_create(ds_gl *gl, int width, int height, int samples, ds_gl_layer **out,
                       ds_error *err);

/* Binds the layer's framebuffer with the viewport on the whole layer. */
void ds_gl_layer_bind(ds_gl_layer *l);

/* A rectangle of pixels: columns x .. x + w - 1 and rows y .. y + h - 1,
 * rows counted from the top. */
typedef struct ds_gl_rect {
    int x, y, w, h;
} ds_gl_rect;

ds_gl_rect ds_gl_layer_rect(const ds_gl_layer *l); /* the whole layer */

/* Resolves rectangle r of the layer into gl's image, the layer's top-left
 * corner at pixel (x, y) of the image (top-down; the rectangle must lie in
 * the layer and land in the image; an empty one does nothing), then binds
 * gl's render framebuffer again.  On llvmpipe a resolve costs per pixel,
 * so a frame resolves only where it drew.  DS_ERR_RANGE, DS_ERR_GL. */
int ds_gl_layer_resolve(ds_gl_layer *l, ds_gl_rect r, int x, int y, ds_error *err);

int ds_gl_layer_samples(const ds_gl_layer *l); /* samples in use (0 = none) */

/* Copies rectangle r of src's colour and depth into the same rectangle of
 * dst (same size, same context): every sample when both have the same
 * samples, resolved when dst has none.  Then binds gl's render framebuffer.  On
 * llvmpipe a copy of equal samples is a copy of memory, far cheaper than
 * drawing the same pixels again.  DS_ERR_RANGE when the layers differ or r
 * leaves them, DS_ERR_GL on a GL error. */
int ds_gl_layer_copy(ds_gl_layer *dst, const ds_gl_layer *src, ds_gl_rect r, ds_error *err);
void ds_gl_layer_free(ds_gl_layer *l);

/* The program built from shaders vert_name + frag_name with `defines` (as
 * ds_shader_program) in gl's context: built on the first call, the same one
 * after.  A frame is made anew for every scenario; on llvmpipe a new
 * program's first draws JIT-compile it again, a third of a second a frame.
 * The program is gl's, deleted by ds_gl_free (never by the caller).  Errors
 * as ds_shader_program's, and DS_ERR_NOMEM. */
int ds_gl_program(ds_gl *gl, const char *vert_name, const char *frag_name, const char *defines,
                  unsigned int *program, ds_error *err);

/* The same for one stage's separable program (ds_shader_stage_program), for
 * program pipelines: programs that differ in one stage share the other
 * stage's program, and llvmpipe compiles that stage once. */
int ds_gl_stage_program(ds_gl *gl, ds_shader_stage stage, const char *name, const char *defines,
                        unsigned int *program, ds_error *err);

/* Destroys the framebuffers and the context; NULL is allowed.  The context
 * must not be current on another thread. */
void ds_gl_free(ds_gl *gl);

/* Names a GL error code ("GL_INVALID_OPERATION", ...); never NULL. */
const char *ds_gl_error_name(unsigned int gl_error);

#ifdef __cplusplus
}
#endif
#endif
