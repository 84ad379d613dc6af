/* ds_shader: GLSL sources from shaders/ and program building.
 *
 * Sources are embedded at build time (cmake/embed_shaders.cmake generates
 * ds_embedded_shaders[]).  When the environment variable
 * DRILLSCOPE_SHADER_DIR is set, files are read from that directory instead,
 * so shaders can be edited without rebuilding.  Errors name the shader file
 * and carry the driver's info log. */
#ifndef DS_SHADER_H
#define DS_SHADER_H

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One embedded shader file; the generated table ends with {NULL, NULL}. */
typedef struct ds_embedded_shader {
    const char *name;   /* file name in shaders/, e.g. "scene.vert" */
    const char *source; /* NUL-terminated GLSL */
} ds_embedded_shader;

extern const ds_embedded_shader ds_embedded_shaders[];

/* Returns the source of shader file `name` in *source (owned by the caller,
 * free()) and where it came from in *origin (a static string or the path
 * read, owned by the caller too; may be NULL if not wanted).
 * DS_ERR_IO if the file cannot be read / is not embedded. */
int ds_shader_source(const char *name, char **source, char **origin, ds_error *err);

/* Compiles and links vert_name + frag_name (files in shaders/) into a new
 * program; the GL context must be current.  defines (NULL for none), lines
 * such as "#define PATTERN 1\n", go into both sources after their #version
 * line.  *program is owned by the caller
 * (glDeleteProgram, or ds_shader_delete).  DS_ERR_GL with "file: compile
 * error: <info log>" or "vert+frag: link error: <info log>"; *program is 0
 * on error. */
int ds_shader_program(const char *vert_name, const char *frag_name, const char *defines,
                      unsigned int *program, ds_error *err);

typedef enum ds_shader_stage { DS_SHADER_VERTEX, DS_SHADER_FRAGMENT } ds_shader_stage;

/* Compiles shader file `name` for one stage into a new separable program,
 * for a program pipeline (glUseProgramStages) to combine with another
 * stage's; defines, ownership and errors as ds_shader_program's. */
int ds_shader_stage_program(ds_shader_stage stage, const char *name, const char *defines,
                            unsigned int *program, ds_error *err);

/* Deletes a program made by ds_shader_program or ds_shader_stage_program;
 * 0 is allowed. */
void ds_shader_delete(unsigned int program);

#ifdef __cplusplus
}
#endif
#endif
