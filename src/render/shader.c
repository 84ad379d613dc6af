/* ds_shader: shader sources (embedded or DRILLSCOPE_SHADER_DIR) and programs. */
#include "ds_shader.h"

#include "ds_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gl_impl.h"

static char *dup_str(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* Reads a whole shader file (1 MiB is far beyond any shader). */
static int read_text(const char *path, char **out, ds_error *err) {
    return ds_file_read(path, (size_t)1 << 20, out, NULL, err);
}

int ds_shader_source(const char *name, char **source, char **origin, ds_error *err) {
    *source = NULL;
    if (origin) *origin = NULL;
    const char *dir = getenv("DRILLSCOPE_SHADER_DIR");
    if (dir && *dir) {
        size_t n = strlen(dir) + strlen(name) + 2;
        char *path = malloc(n);
        if (!path) return ds_error_set(err, DS_ERR_NOMEM, "shader: out of memory");
        snprintf(path, n, "%s/%s", dir, name);
        ds_error e;
        int rc = read_text(path, source, &e);
        /* a shader that cannot be read is bad input (the environment), not
         * an output that failed: exit 2 */
        if (rc != DS_OK)
            rc = ds_error_set(err, DS_ERR_CONFIG, "DRILLSCOPE_SHADER_DIR: %s", e.message);
        if (rc == DS_OK && origin)
            *origin = path;
        else
            free(path);
        return rc;
    }
    for (const ds_embedded_shader *s = ds_embedded_shaders; s->name; s++) {
        if (strcmp(s->name, name) == 0) {
            *source = dup_str(s->source);
            if (origin) *origin = dup_str(name);
            if (!*source || (origin && !*origin)) {
                free(*source);
                *source = NULL;
                if (origin) {
                    free(*origin);
                    *origin = NULL;
                }
                return ds_error_set(err, DS_ERR_NOMEM, "shader: out of memory");
            }
            return DS_OK;
        }
    }
    return ds_error_set(err, DS_ERR_IO, "%s: no such shader in shaders/ (not embedded)", name);
}

/* Copies the info log of a shader or program into err after `what`. */
static int log_error(GLuint obj, int is_program, const char *what, ds_error *err) {
    char log[DS_ERROR_MESSAGE_MAX];
    GLsizei len = 0;
    if (is_program)
        glGetProgramInfoLog(obj, (GLsizei)sizeof log, &len, log);
    else
        glGetShaderInfoLog(obj, (GLsizei)sizeof log, &len, log);
    log[len > 0 ? len : 0] = '\0';
    /* one line: the driver's log is multi-line */
    for (char *p = log; *p; p++)
        if (*p == '\n' || *p == '\r') *p = ' ';
    while (len > 0 && log[len - 1] == ' ') log[--len] = '\0';
    return ds_error_set(err, DS_ERR_GL, "%s: %s", what, len > 0 ? log : "(no info log)");
}

static int compile(GLenum type, const char *name, const char *defines, GLuint *shader,
                   ds_error *err) {
    char *src = NULL, *origin = NULL;
    *shader = 0;
    int rc = ds_shader_source(name, &src, &origin, err);
    if (rc != DS_OK) return rc;
    GLuint s = glCreateShader(type);
    if (s == 0) {
        free(src);
        free(origin);
        return ds_error_set(err, DS_ERR_GL, "%s: glCreateShader failed (no current context?)",
                            name);
    }
    /* the defines go after the #version line, which must come first; #line
     * keeps the driver's line numbers those of the file */
    const char *nl = strchr(src, '\n');
    const size_t head =
        defines && nl && strncmp(src, "#version", 8) == 0 ? (size_t)(nl + 1 - src) : 0;
    const GLchar *text[4] = {src, defines ? defines : "", "\n#line 2\n", src + head};
    const GLint len[4] = {(GLint)head, -1, head ? -1 : 0, -1};
    glShaderSource(s, 4, text, len);
    glCompileShader(s);
    free(src);
    GLint ok = GL_FALSE;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char what[512];
        snprintf(what, sizeof what, "%s: compile error", origin);
        rc = log_error(s, 0, what, err);
        glDeleteShader(s);
    } else {
        *shader = s;
    }
    free(origin);
    return rc;
}

/* Links the n compiled shaders into a new program (separable: one that a
 * pipeline combines with other stages' programs), `name` naming it in a
 * link error.  The shaders are flagged for deletion either way. */
static int link(const GLuint *shaders, int n, int separable, const char *name,
                unsigned int *program, ds_error *err) {
    GLuint p = glCreateProgram();
    if (separable) glProgramParameteri(p, GL_PROGRAM_SEPARABLE, GL_TRUE);
    for (int k = 0; k < n; k++) glAttachShader(p, shaders[k]);
    glLinkProgram(p);
    /* the program keeps what it needs; flag the shaders for deletion now */
    for (int k = 0; k < n; k++) glDeleteShader(shaders[k]);
    GLint ok = GL_FALSE;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char what[640];
        snprintf(what, sizeof what, "%s: link error", name);
        const int rc = log_error(p, 1, what, err);
        glDeleteProgram(p);
        return rc;
    }
    *program = p;
    return DS_OK;
}

int ds_shader_program(const char *vert_name, const char *frag_name, const char *defines,
                      unsigned int *program, ds_error *err) {
    GLuint sh[2] = {0, 0};
    *program = 0;
    int rc = compile(GL_VERTEX_SHADER, vert_name, defines, &sh[0], err);
    if (rc == DS_OK) rc = compile(GL_FRAGMENT_SHADER, frag_name, defines, &sh[1], err);
    if (rc != DS_OK) {
        glDeleteShader(sh[0]);
        return rc;
    }
    char name[512];
    snprintf(name, sizeof name, "%s + %s", vert_name, frag_name);
    return link(sh, 2, 0, name, program, err);
}

int ds_shader_stage_program(ds_shader_stage stage, const char *name, const char *defines,
                            unsigned int *program, ds_error *err) {
    GLuint sh = 0;
    *program = 0;
    const int rc = compile(stage == DS_SHADER_VERTEX ? GL_VERTEX_SHADER : GL_FRAGMENT_SHADER, name,
                           defines, &sh, err);
    return rc == DS_OK ? link(&sh, 1, 1, name, program, err) : rc;
}

void ds_shader_delete(unsigned int program) {
    if (program) glDeleteProgram(program);
}
