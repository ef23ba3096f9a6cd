#include "engine/render/opengl_library.h"

#include "engine/shared_library.h"
#include "engine/trampoline.h"

#include <mutex>

// Every OpenGL function called by name in the project (the renderer and the window). A new
// one is a link error ("undefined reference to glFoo") until it is added here.
// clang-format off
#define A3D_OPENGL_FUNCTIONS(X)                                                                 \
  X(glActiveTexture) X(glAttachShader) X(glBindBuffer) X(glBindFramebuffer)                     \
  X(glBindRenderbuffer) X(glBindTexture) X(glBindVertexArray) X(glBlendFunc)                    \
  X(glBlitFramebuffer) X(glBufferData) X(glBufferSubData) X(glCheckFramebufferStatus)           \
  X(glClear) X(glClearColor) X(glCompileShader) X(glCreateProgram) X(glCreateShader)            \
  X(glDeleteBuffers) X(glDeleteFramebuffers) X(glDeleteProgram) X(glDeleteRenderbuffers)        \
  X(glDeleteShader) X(glDeleteTextures) X(glDeleteVertexArrays) X(glDepthFunc) X(glDepthMask)   \
  X(glDisable) X(glDrawArrays) X(glDrawElements) X(glEnable) X(glEnableVertexAttribArray)       \
  X(glFinish) X(glFlush) X(glFramebufferRenderbuffer) X(glFramebufferTexture2D) X(glGenBuffers) \
  X(glGenFramebuffers) X(glGenRenderbuffers) X(glGenTextures) X(glGenVertexArrays)              \
  X(glGenerateMipmap) X(glGetError) X(glGetFloatv) X(glGetIntegerv) X(glGetProgramInfoLog)      \
  X(glGetProgramiv) X(glGetShaderInfoLog) X(glGetShaderiv) X(glGetString)                       \
  X(glGetUniformLocation) X(glLinkProgram) X(glPixelStorei) X(glPolygonMode) X(glPolygonOffset) \
  X(glReadBuffer) X(glReadPixels) X(glRenderbufferStorageMultisample) X(glScissor)              \
  X(glShaderSource) X(glTexImage2D) X(glTexParameteri) X(glUniform1f) X(glUniform1i)            \
  X(glUniform3fv) X(glUniform4fv) X(glUniformMatrix3fv) X(glUniformMatrix4fv) X(glUseProgram)   \
  X(glVertexAttribPointer) X(glViewport)
// clang-format on

A3D_OPENGL_FUNCTIONS(A3D_TRAMPOLINE)

namespace a3d {

void load_opengl() {
  static std::once_flag loaded;
  // call_once: a throw leaves it unset, so a later call tries again.
  std::call_once(loaded, [] {
    const SharedLibrary gl("libGL.so.1", "drawing with OpenGL", ErrorKind::kCannotWrite);
    A3D_BIND_TRAMPOLINES(gl, A3D_OPENGL_FUNCTIONS);
  });
}

}  // namespace a3d
