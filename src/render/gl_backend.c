/* ds_gl backend: OSMesa (Mesa 22.3, llvmpipe) -> GL 3.3 core context,
 * multisampled FBO, resolve by glBlitFramebuffer, top-down RGB readback. */
#define _POSIX_C_SOURCE 200809L /* setenv */
#include "ds_gl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_shader.h"
#include "gl_impl.h"
#include "raster.h"
/* glcorearb.h already declared everything; keep osmesa.h from pulling in the
 * legacy <GL/gl.h> on top of it. */
#define __gl_h_
#define GLAPIENTRY APIENTRY
#include <GL/osmesa.h>

/* A program ds_gl_program or ds_gl_stage_program built, under what it was
 * built from (NUL-separated: two file names and the defines, or a stage,
 * a file name and the defines). */
typedef struct built_program {
    char *key;
    size_t key_len;
    GLuint id;
} built_program;

struct ds_gl {
    OSMesaContext ctx;
    /* OSMesa insists on a colour buffer to make a context current; all real
     * rendering goes into FBOs, so one pixel is enough. */
    unsigned char dummy[4];
    int width, height, samples;
    GLuint fbo_ms, rb_ms_color, rb_ms_depth; /* multisampled render target (samples > 0) */
    GLuint fbo, rb_color, rb_depth; /* single-sample resolve (and render if samples == 0) */
    unsigned char *rgba;            /* readback scratch, width*height*4 (owned) */
    built_program *programs;        /* ds_gl_program's and ds_gl_stage_program's, owned */
    int n_programs, cap_programs;
};

const char *ds_gl_error_name(unsigned int e) {
    switch (e) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
    }
}

static const char *fbo_status_name(GLenum s) {
    switch (s) {
    case GL_FRAMEBUFFER_COMPLETE: return "complete";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "incomplete attachment";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "missing attachment";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "incomplete multisample";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "unsupported";
    default: return "incomplete";
    }
}

/* Reads and clears every pending GL error; returns the first. */
static GLenum take_gl_error(void) {
    GLenum first = glGetError(), e = first;
    while (e != GL_NO_ERROR) e = glGetError();
    return first;
}

static void make_current(ds_gl *gl) {
    if (OSMesaGetCurrentContext() != gl->ctx)
        OSMesaMakeCurrent(gl->ctx, gl->dummy, GL_UNSIGNED_BYTE, 1, 1);
}

static void delete_target(GLuint *fbo, GLuint *color, GLuint *depth) {
    GLuint rbs[2] = {*color, *depth};
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (*fbo) glDeleteFramebuffers(1, fbo);
    glDeleteRenderbuffers(2, rbs);
    *fbo = *color = *depth = 0;
}

static void delete_targets(ds_gl *gl) {
    delete_target(&gl->fbo_ms, &gl->rb_ms_color, &gl->rb_ms_depth);
    delete_target(&gl->fbo, &gl->rb_color, &gl->rb_depth);
}

/* One FBO with a colour and (optionally) a depth+stencil renderbuffer.
 * Returns the framebuffer status. */
static GLenum make_target(int w, int h, int samples, int with_depth, GLuint *fbo, GLuint *color,
                          GLuint *depth) {
    glGenFramebuffers(1, fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
    glGenRenderbuffers(1, color);
    glBindRenderbuffer(GL_RENDERBUFFER, *color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
    if (with_depth) {
        glGenRenderbuffers(1, depth);
        glBindRenderbuffer(GL_RENDERBUFFER, *depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                  *depth);
    }
    return glCheckFramebufferStatus(GL_FRAMEBUFFER);
}

/* Builds the framebuffers for gl->width x gl->height with up to `samples`;
 * falls back to no multisampling (with a warning) when that fails. */
/* The sample count to ask for: `samples` within the driver's limit, which
 * DRILLSCOPE_GL_MAX_SAMPLES lowers (to render without multisampling
 * anywhere, and to exercise the fallback on a driver that has it). */
static int usable_samples(int samples) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const char *limit = getenv("DRILLSCOPE_GL_MAX_SAMPLES");
    if (limit && *limit) {
        long l = strtol(limit, NULL, 10);
        if (l >= 0 && l < max_samples) max_samples = (GLint)l;
    }
    if (samples > max_samples) {
        if (max_samples < 2)
            fprintf(stderr,
                    "gl: multisampling unavailable (GL_MAX_SAMPLES = %d), rendering without "
                    "anti-aliasing\n",
                    (int)max_samples);
        samples = max_samples < 2 ? 0 : (int)max_samples;
    }
    return samples;
}

/* A multisampled target (colour and depth) of `samples` as usable_samples
 * allows; returns the samples it has, or 0 after a warning and with nothing
 * created when the driver refuses (the caller then renders without). */
static int make_multisampled(int w, int h, int samples, const char *what, GLuint *fbo,
                             GLuint *color, GLuint *depth) {
    samples = usable_samples(samples);
    if (samples == 0) return 0;
    GLenum st = make_target(w, h, samples, 1, fbo, color, depth);
    GLenum e = take_gl_error();
    if (st == GL_FRAMEBUFFER_COMPLETE && e == GL_NO_ERROR) return samples;
    fprintf(stderr,
            "gl: multisampling unavailable (%d-sample %s %s, %s), rendering without "
            "anti-aliasing\n",
            samples, what, fbo_status_name(st), ds_gl_error_name(e));
    delete_target(fbo, color, depth);
    return 0;
}

static int build_targets(ds_gl *gl, int samples, ds_error *err) {
    samples = make_multisampled(gl->width, gl->height, samples, "framebuffer", &gl->fbo_ms,
                                &gl->rb_ms_color, &gl->rb_ms_depth);
    GLenum st =
        make_target(gl->width, gl->height, 0, samples == 0, &gl->fbo, &gl->rb_color, &gl->rb_depth);
    GLenum e = take_gl_error();
    if (st != GL_FRAMEBUFFER_COMPLETE || e != GL_NO_ERROR) {
        delete_targets(gl);
        return ds_error_set(err, DS_ERR_GL, "gl: cannot create a %dx%d framebuffer (%s, %s)",
                            gl->width, gl->height, fbo_status_name(st), ds_gl_error_name(e));
    }
    gl->samples = samples;
    size_t n = (size_t)gl->width * (size_t)gl->height * 4;
    unsigned char *p = realloc(gl->rgba, n);
    if (!p) {
        delete_targets(gl);
        return ds_error_set(err, DS_ERR_NOMEM, "gl: out of memory for a %dx%d readback buffer",
                            gl->width, gl->height);
    }
    gl->rgba = p;
    ds_gl_bind(gl);
    return DS_OK;
}

static int check_size(int width, int height, ds_error *err) {
    GLint max_rb = 0, vp[2] = {0, 0};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
    if (width < 1 || height < 1 || width > max_rb || height > max_rb || width > vp[0] ||
        height > vp[1])
        return ds_error_set(err, DS_ERR_RANGE, "gl: image size %dx%d outside 1..%d x 1..%d", width,
                            height, (int)(max_rb < vp[0] ? max_rb : vp[0]),
                            (int)(max_rb < vp[1] ? max_rb : vp[1]));
    return DS_OK;
}

int ds_gl_disk_cache_chosen(void) {
    static const char *const chosen[] = {"MESA_SHADER_CACHE_DIR", "MESA_SHADER_CACHE_DISABLE",
                                         "MESA_GLSL_CACHE_DIR", "MESA_GLSL_CACHE_DISABLE"};
    for (size_t i = 0; i < sizeof chosen / sizeof chosen[0]; i++)
        if (getenv(chosen[i])) return 1;
    return 0;
}

void ds_gl_disk_cache_off(void) {
    if (!ds_gl_disk_cache_chosen()) setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
}

void ds_gl_disk_cache_at(const char *dir) {
    setenv("MESA_SHADER_CACHE_DIR", dir, 1);
    setenv("MESA_SHADER_CACHE_DISABLE", "false", 1);
}

int ds_gl_create(int width, int height, int samples, ds_gl **out, ds_error *err) {
    *out = NULL;
    if (width < 1 || height < 1 || samples < 0)
        return ds_error_set(err, DS_ERR_RANGE, "gl: bad image size %dx%d or sample count %d", width,
                            height, samples);
    ds_gl *gl = calloc(1, sizeof *gl);
    if (!gl) return ds_error_set(err, DS_ERR_NOMEM, "gl: out of memory");
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    gl->ctx = OSMesaCreateContextAttribs(attribs, NULL);
    if (!gl->ctx) {
        free(gl);
        return ds_error_set(err, DS_ERR_GL,
                            "gl: OSMesaCreateContextAttribs could not create an OpenGL 3.3 "
                            "core profile context (is libOSMesa built with llvmpipe?)");
    }
    if (!OSMesaMakeCurrent(gl->ctx, gl->dummy, GL_UNSIGNED_BYTE, 1, 1)) {
        OSMesaDestroyContext(gl->ctx);
        free(gl);
        return ds_error_set(err, DS_ERR_GL, "gl: OSMesaMakeCurrent failed for a new context");
    }
    int rc = check_size(width, height, err);
    if (rc == DS_OK) {
        gl->width = width;
        gl->height = height;
        rc = build_targets(gl, samples, err);
    }
    if (rc != DS_OK) {
        ds_gl_free(gl);
        return rc;
    }
    *out = gl;
    return DS_OK;
}

int ds_gl_resize(ds_gl *gl, int width, int height, ds_error *err) {
    make_current(gl);
    if (width == gl->width && height == gl->height) {
        ds_gl_bind(gl);
        return DS_OK;
    }
    int rc = check_size(width, height, err);
    if (rc != DS_OK) return rc;
    /* keep the sample count that worked; no second warning */
    int old_w = gl->width, old_h = gl->height, samples = gl->samples;
    delete_targets(gl);
    gl->width = width;
    gl->height = height;
    rc = build_targets(gl, samples, err);
    if (rc != DS_OK) {
        gl->width = old_w;
        gl->height = old_h;
        if (build_targets(gl, samples, NULL) != DS_OK) gl->width = gl->height = 0;
    }
    return rc;
}

void ds_gl_bind(ds_gl *gl) {
    make_current(gl);
    glBindFramebuffer(GL_FRAMEBUFFER, gl->samples > 0 ? gl->fbo_ms : gl->fbo);
    glViewport(0, 0, gl->width, gl->height);
}

int ds_gl_read_rgb(ds_gl *gl, unsigned char *rgb, ds_error *err) {
    make_current(gl);
    if (gl->width < 1)
        return ds_error_set(err, DS_ERR_GL, "gl: no framebuffer (an earlier resize failed)");
    int w = gl->width, h = gl->height;
    if (gl->samples > 0) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo_ms);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl->fbo);
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo);
    glFinish();
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, gl->rgba);
    GLenum e = take_gl_error();
    ds_gl_bind(gl);
    if (e != GL_NO_ERROR)
        return ds_error_set(err, DS_ERR_GL, "gl: rendering or readback failed: %s",
                            ds_gl_error_name(e));
    /* GL rows are bottom-up; PNG wants top-down, and RGB without alpha */
    for (int y = 0; y < h; y++)
        raster_row_to_rgb(gl->rgba + (size_t)(h - 1 - y) * (size_t)w * 4,
                          rgb + (size_t)y * (size_t)w * 3, w);
    return DS_OK;
}

int ds_gl_read_rgba(ds_gl *gl, int x, int y, int w, int h, unsigned char *dst, size_t dst_stride,
                    ds_error *err) {
    make_current(gl);
    if (gl->width < 1)
        return ds_error_set(err, DS_ERR_GL, "gl: no framebuffer (an earlier resize failed)");
    if (x < 0 || y < 0 || w < 1 || h < 1 || x + w > gl->width || y + h > gl->height)
        return ds_error_set(err, DS_ERR_RANGE, "gl: rectangle %dx%d at (%d, %d) outside %dx%d", w,
                            h, x, y, gl->width, gl->height);
    if (gl->samples > 0) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo_ms);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl->fbo);
        glBlitFramebuffer(x, gl->height - y - h, x + w, gl->height - y, x, gl->height - y - h,
                          x + w, gl->height - y, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl->fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, gl->height - y - h, w, h, GL_RGBA, GL_UNSIGNED_BYTE, gl->rgba);
    GLenum e = take_gl_error();
    ds_gl_bind(gl);
    if (e != GL_NO_ERROR)
        return ds_error_set(err, DS_ERR_GL, "gl: rendering or readback failed: %s",
                            ds_gl_error_name(e));
    for (int r = 0; r < h; r++) /* GL's rows are bottom-up */
        memcpy(dst + (size_t)r * dst_stride, gl->rgba + (size_t)(h - 1 - r) * (size_t)w * 4,
               (size_t)w * 4);
    return DS_OK;
}

struct ds_gl_layer {
    ds_gl *gl;
    int width, height, samples;
    GLuint fbo, color, depth;
};

int ds_gl_layer_create(ds_gl *gl, int width, int height, int samples, ds_gl_layer **out,
                       ds_error *err) {
    *out = NULL;
    make_current(gl);
    if (gl->samples > 0)
        return ds_error_set(err, DS_ERR_GL, "gl: a layer needs a single-sampled image");
    if (width < 1 || height < 1 || width > gl->width || height > gl->height || samples < 0)
        return ds_error_set(err, DS_ERR_RANGE, "gl: bad layer size %dx%d in a %dx%d image", width,
                            height, gl->width, gl->height);
    ds_gl_layer *l = calloc(1, sizeof *l);
    if (!l) return ds_error_set(err, DS_ERR_NOMEM, "gl: out of memory");
    l->gl = gl;
    l->width = width;
    l->height = height;
    l->samples = make_multisampled(width, height, samples, "layer", &l->fbo, &l->color, &l->depth);
    if (l->samples == 0) {
        GLenum st = make_target(width, height, 0, 1, &l->fbo, &l->color, &l->depth);
        GLenum e = take_gl_error();
        if (st != GL_FRAMEBUFFER_COMPLETE || e != GL_NO_ERROR) {
            ds_gl_layer_free(l);
            return ds_error_set(err, DS_ERR_GL, "gl: cannot create a %dx%d layer (%s, %s)", width,
                                height, fbo_status_name(st), ds_gl_error_name(e));
        }
    }
    ds_gl_bind(gl);
    *out = l;
    return DS_OK;
}

void ds_gl_layer_bind(ds_gl_layer *l) {
    make_current(l->gl);
    glBindFramebuffer(GL_FRAMEBUFFER, l->fbo);
    glViewport(0, 0, l->width, l->height);
}

ds_gl_rect ds_gl_layer_rect(const ds_gl_layer *l) {
    return (ds_gl_rect){0, 0, l->width, l->height};
}

static int rect_in_layer(ds_gl_rect r, const ds_gl_layer *l) {
    return r.x >= 0 && r.y >= 0 && r.w >= 0 && r.h >= 0 && r.x <= l->width - r.w &&
           r.y <= l->height - r.h;
}

/* Blits the buffers `mask` names of rectangle r of framebuffer `from`
 * (rows bottom-up, from_h high) to the same size at (x, y) top-down of `to`
 * (to_h high). */
static GLenum blit_rect(GLuint from, int from_h, ds_gl_rect r, GLuint to, int to_h, int x, int y,
                        GLbitfield mask) {
    const int sy = from_h - r.y - r.h, dy = to_h - y - r.h; /* GL rows are bottom-up */
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glDisable(GL_SCISSOR_TEST);
    glBlitFramebuffer(r.x, sy, r.x + r.w, sy + r.h, x, dy, x + r.w, dy + r.h, mask, GL_NEAREST);
    return take_gl_error();
}

int ds_gl_layer_resolve(ds_gl_layer *l, ds_gl_rect r, int x, int y, ds_error *err) {
    ds_gl *gl = l->gl;
    make_current(gl);
    if (!rect_in_layer(r, l) || x < 0 || y < 0 || x > gl->width - r.x - r.w ||
        y > gl->height - r.y - r.h)
        return ds_error_set(err, DS_ERR_RANGE,
                            "gl: rectangle %dx%d at (%d, %d) of a %dx%d layer at (%d, %d) leaves "
                            "the layer or the image",
                            r.w, r.h, r.x, r.y, l->width, l->height, x, y);
    if (r.w == 0 || r.h == 0) return DS_OK;
    GLenum e =
        blit_rect(l->fbo, l->height, r, gl->fbo, gl->height, x + r.x, y + r.y, GL_COLOR_BUFFER_BIT);
    ds_gl_bind(gl);
    if (e != GL_NO_ERROR)
        return ds_error_set(err, DS_ERR_GL, "gl: resolving a layer failed: %s",
                            ds_gl_error_name(e));
    return DS_OK;
}

int ds_gl_layer_samples(const ds_gl_layer *l) { return l->samples; }

int ds_gl_layer_copy(ds_gl_layer *dst, const ds_gl_layer *src, ds_gl_rect r, ds_error *err) {
    if (dst->gl != src->gl || dst->width != src->width || dst->height != src->height ||
        (dst->samples != src->samples && dst->samples != 0) || !rect_in_layer(r, dst))
        return ds_error_set(err, DS_ERR_RANGE,
                            "gl: rectangle %dx%d at (%d, %d) from a %dx%d layer (%d samples) to "
                            "a %dx%d layer (%d)",
                            r.w, r.h, r.x, r.y, src->width, src->height, src->samples, dst->width,
                            dst->height, dst->samples);
    make_current(dst->gl);
    GLenum e = GL_NO_ERROR;
    if (r.w > 0 && r.h > 0)
        /* depth with stencil: llvmpipe copies a whole D24S8 as memory, while
         * depth alone is drawn through a shader to keep the stencil bits */
        e = blit_rect(src->fbo, src->height, r, dst->fbo, dst->height, r.x, r.y,
                      GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    ds_gl_bind(dst->gl);
    if (e != GL_NO_ERROR)
        return ds_error_set(err, DS_ERR_GL, "gl: copying a layer failed: %s", ds_gl_error_name(e));
    return DS_OK;
}

void ds_gl_layer_free(ds_gl_layer *l) {
    if (!l) return;
    make_current(l->gl);
    delete_target(&l->fbo, &l->color, &l->depth);
    ds_gl_bind(l->gl);
    free(l);
}

int ds_gl_width(const ds_gl *gl) { return gl->width; }
int ds_gl_height(const ds_gl *gl) { return gl->height; }
int ds_gl_samples(const ds_gl *gl) { return gl->samples; }

/* Builds a program from parts[0..2] (the key's parts). */
typedef int (*program_builder)(const char *const parts[3], unsigned int *program, ds_error *err);

static int build_pair(const char *const parts[3], unsigned int *program, ds_error *err) {
    return ds_shader_program(parts[0], parts[1], parts[2], program, err);
}

static const char *const STAGE_KEYS[2] = {"vertex stage", "fragment stage"};

static int build_stage(const char *const parts[3], unsigned int *program, ds_error *err) {
    const ds_shader_stage stage =
        strcmp(parts[0], STAGE_KEYS[DS_SHADER_VERTEX]) == 0 ? DS_SHADER_VERTEX : DS_SHADER_FRAGMENT;
    return ds_shader_stage_program(stage, parts[1], parts[2], program, err);
}

/* gl's program of key parts[0..2], built by `build` on the first call. */
static int cached_program(ds_gl *gl, const char *const parts[3], program_builder build,
                          unsigned int *program, ds_error *err) {
    *program = 0;
    size_t len[3], key_len = 0;
    for (int k = 0; k < 3; k++) key_len += (len[k] = strlen(parts[k])) + 1;
    char *key = malloc(key_len);
    if (!key) return ds_error_set(err, DS_ERR_NOMEM, "gl: out of memory");
    for (size_t k = 0, at = 0; k < 3; at += len[k] + 1, k++) memcpy(key + at, parts[k], len[k] + 1);
    for (int i = 0; i < gl->n_programs; i++) {
        const built_program *b = &gl->programs[i];
        if (b->key_len == key_len && memcmp(b->key, key, key_len) == 0) {
            free(key);
            *program = b->id;
            return DS_OK;
        }
    }
    if (gl->n_programs == gl->cap_programs) {
        const int cap = gl->cap_programs ? 2 * gl->cap_programs : 16;
        built_program *q = realloc(gl->programs, sizeof *q * (size_t)cap);
        if (!q) {
            free(key);
            return ds_error_set(err, DS_ERR_NOMEM, "gl: out of memory");
        }
        gl->programs = q;
        gl->cap_programs = cap;
    }
    make_current(gl);
    GLuint id = 0;
    int rc = build(parts, &id, err);
    if (rc != DS_OK) {
        free(key);
        return rc;
    }
    gl->programs[gl->n_programs++] = (built_program){key, key_len, id};
    *program = id;
    return DS_OK;
}

int ds_gl_program(ds_gl *gl, const char *vert_name, const char *frag_name, const char *defines,
                  unsigned int *program, ds_error *err) {
    const char *const parts[3] = {vert_name, frag_name, defines ? defines : ""};
    return cached_program(gl, parts, build_pair, program, err);
}

int ds_gl_stage_program(ds_gl *gl, ds_shader_stage stage, const char *name, const char *defines,
                        unsigned int *program, ds_error *err) {
    const char *const parts[3] = {STAGE_KEYS[stage], name, defines ? defines : ""};
    return cached_program(gl, parts, build_stage, program, err);
}

void ds_gl_free(ds_gl *gl) {
    if (!gl) return;
    if (gl->ctx) {
        make_current(gl);
        for (int i = 0; i < gl->n_programs; i++) ds_shader_delete(gl->programs[i].id);
        delete_targets(gl);
        /* leave no dangling current context on this thread */
        OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
        OSMesaDestroyContext(gl->ctx);
    }
    for (int i = 0; i < gl->n_programs; i++) free(gl->programs[i].key);
    free(gl->programs);
    free(gl->rgba);
    free(gl);
}
