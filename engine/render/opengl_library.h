// libGL.so.1 (GLVND's OpenGL dispatch, which exports every core function) is opened when a
// window or an off-screen context is about to be made, not at start-up: the gl* functions the
// renderer calls are trampolines (engine/trampoline.h) that this binds. Calls made before it
// are a bug and end the program with a message.
#pragma once

namespace a3d {

// Opens libGL.so.1 and binds every OpenGL function the renderer uses; again is free. Throws
// SharedLibraryError (ErrorKind::kCannotWrite: nothing can be drawn) naming what is missing.
void load_opengl();

}  // namespace a3d
