/* gl_impl: how render code inside drillscope reaches OpenGL 3.3 core.
 *
 * Mesa's libOSMesa (22.3) exports every core GL entry point directly, and so
 * does libOpenGL for a future EGL backend, so the prototypes of glcorearb.h
 * are linked against, no loader needed.  Private to src/render; only
 * gl_backend.c may include <GL/osmesa.h>. */
#ifndef DS_GL_IMPL_H
#define DS_GL_IMPL_H

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#endif
