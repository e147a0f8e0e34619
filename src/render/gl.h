// The one place that includes OpenGL: GL 3.3 core natively (Mesa, -lGL), WebGL2 under Emscripten.
#pragma once
#ifdef __EMSCRIPTEN__
#include <GLES3/gl3.h>
// WebGL2's getBufferSubData (tests read buffers back): in Emscripten's GL library, not in GLES 3.0's header.
extern "C" void glGetBufferSubData(GLenum target, GLintptr offset, GLsizeiptr size, void* data);
#else
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#endif

namespace bl::render {
// "#version 330 core" natively, "#version 300 es" + precision on the web.
const char* glslHeader();
}  // namespace bl::render
