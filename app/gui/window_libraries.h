// GLFW (libglfw.so.3, and through it X11) and EGL (libEGL.so.1) are opened when the window or
// an off-screen context is about to be made, not at start-up: the glfw* and egl* functions the
// window, the render context and ImGui's GLFW backend call are trampolines
// (engine/trampoline.h) that these bind. OpenGL itself is engine/render/opengl_library.h.
#pragma once

namespace a3d {

// Each opens its library and binds every function used; again is free. Throws
// SharedLibraryError (ErrorKind::kCannotWrite) naming what is missing.
void load_glfw();
void load_egl();

}  // namespace a3d
