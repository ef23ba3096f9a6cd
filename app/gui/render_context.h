// An OpenGL 3.3 core context for drawing off screen, with no window on screen: what
// `animate3d render` (and so `batch --preview`) records through.
//
// Under X it is GLFW's hidden window, a GLX context as the window has. Without a display it is
// EGL, which GLFW 3.3 cannot give: Mesa's surfaceless platform first (software or the first
// render node), else the device platform (a GPU driver's EGL, e.g. NVIDIA's, or Mesa's software
// device). Both are made current with no surface: everything is drawn into our own
// framebuffers (engine/render/framebuffer.h). The GL calls themselves go through libGL as
// everywhere else; the vendor-neutral dispatch (glvnd) routes them to the current context,
// whichever of GLX or EGL made it.
#pragma once

#include "engine/error.h"

#include <memory>
#include <string>
#include <vector>

namespace a3d {

enum class RenderPlatform {
  kGlx,             // GLFW's hidden window on the X display
  kEglSurfaceless,  // EGL_MESA_platform_surfaceless
  kEglDevice,       // EGL_EXT_platform_device, each device in turn
};

// "GLX", "EGL (surfaceless)", "EGL (device)".
const char* render_platform_name(RenderPlatform platform);

// The platforms to try, in order, given the DISPLAY variable's value (null or empty: unset).
// With a display GLX comes first; EGL follows it, so a stale DISPLAY (a closed ssh -X session)
// still records.
std::vector<RenderPlatform> render_platforms_for(const char* display);

// No platform gave a context: each one tried and why it failed.
class RenderContextError : public Error {
 public:
  explicit RenderContextError(const std::string& what) : Error(ErrorKind::kCannotWrite, what) {}
};

// A current OpenGL context on the calling thread for the object's life. One at a time per
// process (GLFW is initialised and terminated by the GLX one).
class RenderContext {
 public:
  // The first of `platforms` that gives an OpenGL 3.3 core context wins; it is current when
  // this returns. Throws RenderContextError naming every platform tried and why it failed.
  static std::unique_ptr<RenderContext> open(const std::vector<RenderPlatform>& platforms);

  virtual ~RenderContext() = default;
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;

  RenderPlatform platform() const { return platform_; }
  // What was chosen, for the log: "OpenGL through EGL (surfaceless), llvmpipe (LLVM 15.0.6,
  // 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6", with the platforms that failed before
  // it and why.
  const std::string& description() const { return description_; }

 protected:
  explicit RenderContext(RenderPlatform platform) : platform_(platform) {}

 private:
  RenderPlatform platform_;
  std::string description_;
};

}  // namespace a3d
