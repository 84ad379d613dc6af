/* ds_gl + ds_shader through a real OSMesa context: an asymmetric pattern
 * through PNG and back (orientation, channel order), multisampled edges,
 * resize, two contexts, multisampled layers resolved at an offset, shader
 * override directory and compile errors. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ds_gl.h"
#include "ds_png.h"
#include "ds_shader.h"
#include "ds_test.h"
#include "gl_impl.h"

/* Fills a rectangle given in TOP-DOWN pixel coordinates with a scissored
 * clear (GL's scissor origin is bottom-left by specification). */
static void block(int img_h, int x, int y, int w, int h, float r, float g, float b) {
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, img_h - y - h, w, h);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
}

typedef struct rect {
    int x, y, w, h;
    unsigned char rgb[3];
} rect;

/* red top-left, green top-right, blue bottom-left, white bottom-right,
 * all of different sizes, on black */
static const rect pattern[4] = {{0, 0, 20, 10, {255, 0, 0}},
                                {44, 0, 20, 16, {0, 255, 0}},
                                {0, 30, 12, 18, {0, 0, 255}},
                                {50, 40, 14, 8, {255, 255, 255}}};

static void draw_pattern(int w, int h) {
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    for (int i = 0; i < 4; i++)
        block(h, pattern[i].x, pattern[i].y, pattern[i].w, pattern[i].h, pattern[i].rgb[0] / 255.0f,
              pattern[i].rgb[1] / 255.0f, pattern[i].rgb[2] / 255.0f);
    (void)w;
}

static int check_pattern(const unsigned char *rgb, int w, int h) {
    int bad = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char want[3] = {0, 0, 0};
            for (int i = 0; i < 4; i++) {
                const rect *r = &pattern[i];
                if (x >= r->x && x < r->x + r->w && y >= r->y && y < r->y + r->h)
                    memcpy(want, r->rgb, 3);
            }
            const unsigned char *p = rgb + ((size_t)y * (size_t)w + (size_t)x) * 3;
            if (memcmp(p, want, 3) != 0) {
                if (bad < 5)
                    fprintf(stderr, "pixel (%d,%d) = %d %d %d, want %d %d %d\n", x, y, p[0], p[1],
                            p[2], want[0], want[1], want[2]);
                bad++;
            }
        }
    return bad == 0;
}

/* Every pixel its own colour, set by 1x1 scissored clears: the readback's
 * flip and RGBA -> RGB packing, over whole 16-pixel groups and a tail. */
static void test_readback_every_pixel(ds_gl *gl) {
    const int w = ds_gl_width(gl), h = ds_gl_height(gl);
    ds_error err;
    ds_gl_bind(gl);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            block(h, x, y, 1, 1, (float)(x * 5 % 256) / 255.0f, (float)(y * 23 % 256) / 255.0f,
                  (float)((x + 3 * y) * 7 % 256) / 255.0f);
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    CHECK(ds_gl_read_rgb(gl, rgb, &err) == DS_OK);
    int bad = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const unsigned char *p = rgb + ((size_t)y * (size_t)w + (size_t)x) * 3;
            bad += p[0] != x * 5 % 256 || p[1] != y * 23 % 256 || p[2] != (x + 3 * y) * 7 % 256;
        }
    CHECK(bad == 0);
    free(rgb);
}

static void test_pattern_through_png(ds_gl *gl, const char *png_path) {
    const int w = ds_gl_width(gl), h = ds_gl_height(gl);
    ds_error err;
    ds_gl_bind(gl);
    draw_pattern(w, h);
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    CHECK(ds_gl_read_rgb(gl, rgb, &err) == DS_OK);
    CHECK(check_pattern(rgb, w, h));
    CHECK(ds_png_write_rgb(png_path, rgb, w, h, 0, NULL, &err) == DS_OK);
    free(rgb);
    unsigned char *back = NULL;
    int bw = 0, bh = 0;
    CHECK(ds_png_read(png_path, &back, &bw, &bh, &err) == DS_OK);
    CHECK(bw == w && bh == h);
    if (back && bw == w && bh == h) CHECK(check_pattern(back, w, h));
    free(back);
}

static void write_file(const char *path, const char *text) {
    FILE *fp = fopen(path, "wb");
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

/* A half-plane triangle through a shader from DRILLSCOPE_SHADER_DIR: its
 * diagonal edge must show intermediate values when multisampled. */
/* A vertex array of one triangle (x, y pairs in clip space) at attribute 0,
 * left bound. */
static void triangle_array(const float tri[6], GLuint *vao, GLuint *vbo) {
    glGenVertexArrays(1, vao);
    glBindVertexArray(*vao);
    glGenBuffers(1, vbo);
    glBindBuffer(GL_ARRAY_BUFFER, *vbo);
    glBufferData(GL_ARRAY_BUFFER, 6 * sizeof(float), tri, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, NULL);
}

static void test_shaders_and_msaa(ds_gl *gl, const char *dir) {
    ds_error err;
    char path[512];
    snprintf(path, sizeof path, "%s/t.vert", dir);
    write_file(path, "#version 330 core\nlayout(location = 0) in vec2 p;\n"
                     "void main() { gl_Position = vec4(p, 0.0, 1.0); }\n");
    snprintf(path, sizeof path, "%s/t.frag", dir);
    write_file(path, "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n");
    snprintf(path, sizeof path, "%s/bad.frag", dir);
    write_file(path, "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0) + ; }\n");
    setenv("DRILLSCOPE_SHADER_DIR", dir, 1);

    unsigned int prog = 0;
    CHECK(ds_shader_program("t.vert", "bad.frag", NULL, &prog, &err) == DS_ERR_GL);
    CHECK(prog == 0 && strstr(err.message, "bad.frag") != NULL &&
          strstr(err.message, "compile error") != NULL);
    printf("expected shader error: %s\n", err.message);
    /* a shader file that cannot be read is bad input (exit 2), named */
    CHECK(ds_shader_program("t.vert", "nonexistent.frag", NULL, &prog, &err) == DS_ERR_CONFIG);
    CHECK(strstr(err.message, "nonexistent.frag") != NULL &&
          strstr(err.message, "DRILLSCOPE_SHADER_DIR") != NULL);
    CHECK(ds_shader_program("t.vert", "t.frag", NULL, &prog, &err) == DS_OK);
    CHECK(prog != 0);

    const int w = ds_gl_width(gl), h = ds_gl_height(gl);
    ds_gl_bind(gl);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    /* the lower-left half below a shallow diagonal */
    const float tri[6] = {-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 0.7f};
    GLuint vao = 0, vbo = 0;
    triangle_array(tri, &vao, &vbo);
    glUseProgram(prog);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    CHECK(ds_gl_read_rgb(gl, rgb, &err) == DS_OK);
    int partial = 0, full = 0, empty = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        unsigned char v = rgb[3 * i];
        if (v == 255)
            full++;
        else if (v == 0)
            empty++;
        else
            partial++;
    }
    printf("samples %d: %d full, %d empty, %d partial pixels\n", ds_gl_samples(gl), full, empty,
           partial);
    CHECK(full > w * h / 4 && empty > w * h / 4);
    if (ds_gl_samples(gl) > 0)
        CHECK(partial >= w / 2); /* every column crosses the edge once */
    else
        CHECK(partial == 0);
    /* bottom-left is inside the triangle, top-right outside: orientation */
    CHECK(rgb[((size_t)(h - 1) * (size_t)w) * 3] == 255);
    CHECK(rgb[((size_t)w - 1) * 3] == 0);
    free(rgb);
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    ds_shader_delete(prog);

    /* defines go in after #version: a shader that needs one compiles with
     * it only, and an error is reported at the file's own line */
    snprintf(path, sizeof path, "%s/def.frag", dir);
    write_file(path, "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(LEVEL); }\n");
    snprintf(path, sizeof path, "%s/bad_def.frag", dir);
    write_file(path, "#version 330 core\nout vec4 c;\n\nvoid main() { c = vec4(LEVEL) + ; }\n");
    CHECK(ds_shader_program("t.vert", "def.frag", NULL, &prog, &err) == DS_ERR_GL);
    CHECK(ds_shader_program("t.vert", "def.frag", "#define LEVEL 0.5\n", &prog, &err) == DS_OK);
    ds_shader_delete(prog);
    CHECK(ds_shader_program("t.vert", "bad_def.frag", "#define LEVEL 0.5\n", &prog, &err) ==
          DS_ERR_GL);
    printf("expected shader error, line 4: %s\n", err.message);
    CHECK(strstr(err.message, "0:4(") != NULL);

    /* a context's programs: built once per sources and defines, its own */
    unsigned int p1 = 0, p2 = 0, p3 = 0, p4 = 0;
    CHECK(ds_gl_program(gl, "t.vert", "t.frag", NULL, &p1, &err) == DS_OK && p1 != 0);
    CHECK(ds_gl_program(gl, "t.vert", "t.frag", NULL, &p2, &err) == DS_OK && p2 == p1);
    CHECK(ds_gl_program(gl, "t.vert", "def.frag", "#define LEVEL 1.0\n", &p3, &err) == DS_OK);
    CHECK(ds_gl_program(gl, "t.vert", "def.frag", "#define LEVEL 0.0\n", &p4, &err) == DS_OK);
    CHECK(p3 != 0 && p4 != 0 && p3 != p1 && p4 != p3);
    CHECK(ds_gl_program(gl, "t.vert", "def.frag", "#define LEVEL 1.0\n", &p2, &err) == DS_OK &&
          p2 == p3);
    CHECK(ds_gl_program(gl, "t.vert", "bad.frag", NULL, &p2, &err) == DS_ERR_GL && p2 == 0);
    CHECK(glIsProgram(p1) && glIsProgram(p4));

    /* one stage's separable programs: cached alike, apart from the pairs'
     * and per stage; a pipeline of them draws as the linked pair does */
    unsigned int v1 = 0, v2 = 0, f1 = 0, f0 = 0;
    CHECK(ds_gl_stage_program(gl, DS_SHADER_VERTEX, "t.vert", NULL, &v1, &err) == DS_OK && v1);
    CHECK(ds_gl_stage_program(gl, DS_SHADER_VERTEX, "t.vert", NULL, &v2, &err) == DS_OK &&
          v2 == v1 && v1 != p1);
    CHECK(ds_gl_stage_program(gl, DS_SHADER_FRAGMENT, "def.frag", "#define LEVEL 1.0\n", &f1,
                              &err) == DS_OK &&
          f1 != 0 && f1 != p3);
    CHECK(ds_gl_stage_program(gl, DS_SHADER_FRAGMENT, "def.frag", "#define LEVEL 0.0\n", &f0,
                              &err) == DS_OK &&
          f0 != f1);
    GLint separable = GL_FALSE;
    glGetProgramiv(f1, GL_PROGRAM_SEPARABLE, &separable);
    CHECK(separable == GL_TRUE);
    CHECK(ds_gl_stage_program(gl, DS_SHADER_FRAGMENT, "bad.frag", NULL, &v2, &err) == DS_ERR_GL &&
          v2 == 0 && strstr(err.message, "bad.frag") != NULL);
    CHECK(ds_gl_stage_program(gl, DS_SHADER_VERTEX, "nonexistent.vert", NULL, &v2, &err) ==
          DS_ERR_CONFIG);
    if (v1 && f1 && p3) {
        const float half[6] = {-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 1.0f};
        GLuint va = 0, vb = 0, pipe = 0;
        triangle_array(half, &va, &vb);
        glGenProgramPipelines(1, &pipe);
        glUseProgramStages(pipe, GL_VERTEX_SHADER_BIT, v1);
        glUseProgramStages(pipe, GL_FRAGMENT_SHADER_BIT, f1);
        const size_t n = (size_t)w * (size_t)h * 3;
        unsigned char *by_pair = malloc(n), *by_pipe = malloc(n);
        for (int k = 0; k < 2 && by_pair && by_pipe; k++) {
            glClearColor(0, 0, 0, 1);
            glClear(GL_COLOR_BUFFER_BIT);
            glUseProgram(k == 0 ? p3 : 0);
            glBindProgramPipeline(k == 0 ? 0 : pipe);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            CHECK(ds_gl_read_rgb(gl, k == 0 ? by_pair : by_pipe, &err) == DS_OK);
        }
        CHECK(by_pair && by_pipe && memcmp(by_pair, by_pipe, n) == 0);
        CHECK(by_pipe && by_pipe[((size_t)w - 1) * 3] == 0 &&
              by_pipe[((size_t)h - 1) * (size_t)w * 3] == 255); /* top right, bottom left */
        free(by_pair);
        free(by_pipe);
        glBindProgramPipeline(0);
        glDeleteProgramPipelines(1, &pipe);
        glDeleteBuffers(1, &vb);
        glDeleteVertexArrays(1, &va);
    }

    /* without the override, the embedded table serves shaders/ */
    unsetenv("DRILLSCOPE_SHADER_DIR");
    char *src = NULL, *origin = NULL;
    CHECK(ds_shader_source("scene_bg.frag", &src, &origin, &err) == DS_OK);
    CHECK(src && strstr(src, "#version 330") != NULL);
    free(src);
    free(origin);
    CHECK(ds_shader_source("t.vert", &src, NULL, &err) == DS_ERR_IO);
    CHECK(src == NULL);
}

/* A pixel of a 64-px wide image and the colour it must have. */
typedef struct probe {
    int x, y;
    unsigned char r, g, b;
} probe;

static void check_probes(const unsigned char *rgb, const probe *probes, size_t n) {
    for (size_t i = 0; i < n; i++) {
        const unsigned char *p = rgb + ((size_t)probes[i].y * 64 + (size_t)probes[i].x) * 3;
        CHECK(p[0] == probes[i].r && p[1] == probes[i].g && p[2] == probes[i].b);
    }
}

/* A multisampled layer resolved into a single-sampled image (cyan) at an
 * offset: red, with a green 5x4 block at its own top-left. */
static void test_layer(ds_gl *gl_ms, ds_gl *gl0, unsigned char *rgb) {
    ds_error err;
    ds_gl_layer *l = NULL;
    CHECK(ds_gl_layer_create(gl_ms, 20, 10, 4, &l, &err) == DS_ERR_GL && l == NULL);
    CHECK(ds_gl_layer_create(gl0, 65, 10, 4, &l, &err) == DS_ERR_RANGE && l == NULL);
    CHECK(ds_gl_layer_create(gl0, 20, 10, 4, &l, &err) == DS_OK);
    if (!l) return;
    CHECK(ds_gl_layer_samples(l) == 4);
    ds_gl_layer_bind(l);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(1, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    block(10, 0, 0, 5, 4, 0, 1, 0);
    CHECK(ds_gl_layer_resolve(l, ds_gl_layer_rect(l), 30, 20, &err) == DS_OK);
    CHECK(ds_gl_layer_resolve(l, ds_gl_layer_rect(l), 50, 20, &err) == DS_ERR_RANGE);
    CHECK(ds_gl_read_rgb(gl0, rgb, &err) == DS_OK);
    const probe probes[] = {{30, 20, 0, 255, 0},   {34, 23, 0, 255, 0},   {35, 20, 255, 0, 0},
                            {30, 24, 255, 0, 0},   {49, 29, 255, 0, 0},   {29, 20, 0, 255, 255},
                            {50, 25, 0, 255, 255}, {40, 19, 0, 255, 255}, {40, 30, 0, 255, 255}};
    check_probes(rgb, probes, sizeof probes / sizeof probes[0]);
    ds_gl_layer_free(l);
    /* without multisampling (limit 0) a layer is a plain target */
    setenv("DRILLSCOPE_GL_MAX_SAMPLES", "0", 1);
    CHECK(ds_gl_layer_create(gl0, 20, 10, 4, &l, &err) == DS_OK);
    unsetenv("DRILLSCOPE_GL_MAX_SAMPLES");
    if (l) {
        CHECK(ds_gl_layer_samples(l) == 0);
        ds_gl_layer_bind(l);
        glClearColor(0, 0, 1, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        CHECK(ds_gl_layer_resolve(l, ds_gl_layer_rect(l), 0, 0, &err) == DS_OK);
        CHECK(ds_gl_read_rgb(gl0, rgb, &err) == DS_OK);
        CHECK(rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 255);
        ds_gl_layer_free(l);
    }
}

/* Rectangles of layers: a copy moves only its rectangle's colour and
 * depth, every sample, or resolves it into a single-sampled layer; a resolve puts only its
 * rectangle into the image, at the layer's offset. */
static void test_layer_rects(ds_gl *gl0, unsigned char *rgb) {
    ds_error err;
    ds_gl_layer *a = NULL, *b = NULL, *flat = NULL;
    CHECK(ds_gl_layer_create(gl0, 20, 10, 4, &a, &err) == DS_OK);
    CHECK(ds_gl_layer_create(gl0, 20, 10, 4, &b, &err) == DS_OK);
    CHECK(ds_gl_layer_create(gl0, 20, 10, 0, &flat, &err) == DS_OK);
    if (a && b && flat) {
        ds_gl_layer_bind(a);
        block(10, 0, 0, 20, 10, 1, 0, 0);
        block(10, 4, 2, 6, 5, 0, 1, 0); /* green at columns 4-9, rows 2-6 */
        glClearDepth(0.25);
        glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        ds_gl_layer_bind(b);
        block(10, 0, 0, 20, 10, 0, 0, 1);
        glClearDepth(1.0);
        glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        const ds_gl_rect r = {2, 1, 10, 6}; /* columns 2-11, rows 1-6 */
        CHECK(ds_gl_layer_copy(b, a, r, &err) == DS_OK);
        /* the depth came along, inside the rectangle only (read through
         * the single-sampled layer: GL reads no multisampled depth) */
        CHECK(ds_gl_layer_copy(flat, b, ds_gl_layer_rect(flat), &err) == DS_OK);
        ds_gl_layer_bind(flat);
        float depth[2] = {-1, -1};
        glReadPixels(3, 10 - 1 - 2, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth[0]);  /* (3, 2) */
        glReadPixels(13, 10 - 1 - 2, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth[1]); /* (13, 2) */
        ds_gl_bind(gl0);
        printf("layer copy: depth %.4f inside the rectangle, %.4f beside it\n", (double)depth[0],
               (double)depth[1]);
        CHECK(fabsf(depth[0] - 0.25f) < 1e-4f && fabsf(depth[1] - 1.0f) < 1e-4f);
        block(48, 0, 0, 64, 48, 0, 1, 1);
        /* b's top five rows at (30, 20) of the image */
        CHECK(ds_gl_layer_resolve(b, (ds_gl_rect){0, 0, 20, 5}, 30, 20, &err) == DS_OK);
        CHECK(ds_gl_layer_copy(flat, b, ds_gl_layer_rect(flat), &err) == DS_OK);
        CHECK(ds_gl_layer_resolve(flat, ds_gl_layer_rect(flat), 0, 0, &err) == DS_OK);
        CHECK(ds_gl_layer_resolve(flat, (ds_gl_rect){3, 3, 0, 4}, 0, 0, &err) == DS_OK);
        CHECK(ds_gl_read_rgb(gl0, rgb, &err) == DS_OK);
        const probe probes[] = {
            {31, 21, 0, 0, 255},   /* b outside the copied rectangle */
            {32, 21, 255, 0, 0},   /* copied from a */
            {34, 22, 0, 255, 0},   /* a's green, copied */
            {42, 22, 0, 0, 255},   /* right of the rectangle */
            {34, 26, 0, 255, 255}, /* below the resolved rows: the image's cyan */
            {1, 1, 0, 0, 255},     /* flat = b, resolved whole at (0, 0) */
            {4, 2, 0, 255, 0},     {11, 6, 255, 0, 0}, {4, 8, 0, 0, 255}, {20, 5, 0, 255, 255},
        };
        check_probes(rgb, probes, sizeof probes / sizeof probes[0]);
        /* rectangles that leave a layer or the image, samples that cannot be copied */
        CHECK(ds_gl_layer_copy(b, a, (ds_gl_rect){15, 0, 10, 5}, &err) == DS_ERR_RANGE);
        CHECK(ds_gl_layer_copy(b, a, (ds_gl_rect){0, 0, -1, 5}, &err) == DS_ERR_RANGE);
        CHECK(ds_gl_layer_copy(a, flat, ds_gl_layer_rect(a), &err) == DS_ERR_RANGE);
        CHECK(ds_gl_layer_resolve(b, (ds_gl_rect){0, 0, 20, 10}, 50, 20, &err) == DS_ERR_RANGE);
        CHECK(ds_gl_layer_resolve(b, (ds_gl_rect){0, 8, 20, 3}, 0, 0, &err) == DS_ERR_RANGE);
        CHECK(ds_gl_layer_resolve(b, (ds_gl_rect){10, 0, 10, 5}, 45, 0, &err) == DS_ERR_RANGE);
        CHECK(ds_gl_layer_resolve(b, (ds_gl_rect){10, 0, 10, 5}, 44, 0, &err) == DS_OK);
    }
    ds_gl_layer_free(a);
    ds_gl_layer_free(b);
    ds_gl_layer_free(flat);
}

int main(void) {
    const char *bin = getenv("DS_BINARY_DIR");
    char dir[512], png[600];
    snprintf(dir, sizeof dir, "%s/test_gl_files", bin ? bin : ".");
    mkdir(dir, 0755);
    ds_error err;

    ds_gl *gl = NULL;
    CHECK(ds_gl_create(0, 10, 4, &gl, &err) == DS_ERR_RANGE && gl == NULL);
    CHECK(ds_gl_create(100000, 10, 4, &gl, &err) == DS_ERR_RANGE && gl == NULL);
    printf("expected size error: %s\n", err.message);

    int rc = ds_gl_create(64, 48, 4, &gl, &err);
    CHECK(rc == DS_OK);
    if (rc != DS_OK) { /* CI has OSMesa: no context is a failure, not a skip */
        fprintf(stderr, "cannot create a GL context: %s\n", err.message);
        return ds_test_finish();
    }
    printf("GL %s on %s\n", (const char *)glGetString(GL_VERSION),
           (const char *)glGetString(GL_RENDERER));
    CHECK(ds_gl_width(gl) == 64 && ds_gl_height(gl) == 48);
    CHECK(ds_gl_samples(gl) > 0); /* llvmpipe offers 4x */
    snprintf(png, sizeof png, "%s/pattern_msaa.png", dir);
    test_pattern_through_png(gl, png);
    test_shaders_and_msaa(gl, dir);

    /* resize keeps working and the pattern still lands the right way up */
    DS_CASE("resize keeps working and the pattern still lands the right way up");
    CHECK(ds_gl_resize(gl, 70, 52, &err) == DS_OK);
    CHECK(ds_gl_width(gl) == 70 && ds_gl_height(gl) == 52);
    CHECK(ds_gl_resize(gl, 0, 52, &err) == DS_ERR_RANGE && ds_gl_width(gl) == 70);
    test_readback_every_pixel(gl);
    /* pattern coordinates assume 64x48: restore that size */
    CHECK(ds_gl_resize(gl, 64, 48, &err) == DS_OK);
    test_pattern_through_png(gl, png);

    /* a driver without multisampling (its limit lowered to 0): the context
     * still comes up, with a warning, and renders without it */
    DS_CASE("a driver without multisampling");
    setenv("DRILLSCOPE_GL_MAX_SAMPLES", "0", 1);
    ds_gl *gl_nomsaa = NULL;
    CHECK(ds_gl_create(64, 48, 4, &gl_nomsaa, &err) == DS_OK);
    unsetenv("DRILLSCOPE_GL_MAX_SAMPLES");
    if (gl_nomsaa) {
        CHECK(ds_gl_samples(gl_nomsaa) == 0);
        snprintf(png, sizeof png, "%s/pattern_fallback.png", dir);
        test_pattern_through_png(gl_nomsaa, png);
        ds_gl_free(gl_nomsaa);
        ds_gl_bind(gl);
    }

    /* a second, single-sample context alive at the same time */
    DS_CASE("a second, single-sample context alive at the same time");
    ds_gl *gl0 = NULL;
    CHECK(ds_gl_create(64, 48, 0, &gl0, &err) == DS_OK);
    if (gl0) {
        CHECK(ds_gl_samples(gl0) == 0);
        snprintf(png, sizeof png, "%s/pattern_nomsaa.png", dir);
        test_pattern_through_png(gl0, png);
        test_shaders_and_msaa(gl0, dir);
        /* contexts do not share framebuffers: clear one, the other keeps its image */
        ds_gl_bind(gl);
        draw_pattern(64, 48);
        ds_gl_bind(gl0);
        glClearColor(0, 1, 1, 1);
        glClear(GL_COLOR_BUFFER_BIT);
        unsigned char *rgb = malloc(64 * 48 * 3);
        CHECK(ds_gl_read_rgb(gl, rgb, &err) == DS_OK);
        CHECK(check_pattern(rgb, 64, 48));
        CHECK(ds_gl_read_rgb(gl0, rgb, &err) == DS_OK);
        CHECK(rgb[0] == 0 && rgb[1] == 255 && rgb[2] == 255);
        test_layer(gl, gl0, rgb);
        test_layer_rects(gl0, rgb);
        free(rgb);
        ds_gl_free(gl0);
    }
    ds_gl_free(gl);
    ds_gl_free(NULL);
    return ds_test_finish();
}
