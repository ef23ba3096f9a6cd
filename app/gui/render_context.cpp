#include "app/gui/render_context.h"

#include "app/gui/glfw_window.h"
#include "app/gui/window_libraries.h"
#include "engine/render/gl.h"
#include "engine/render/opengl_library.h"
#include "engine/shared_library.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <sstream>
#include <string_view>

namespace a3d {
namespace {

// Why one platform gave no context; open() gathers them into the error or the log line.
class PlatformFailure : public Error {
 public:
  explicit PlatformFailure(const std::string& what) : Error(ErrorKind::kCannotWrite, what) {}
};

bool has_word(const char* list, std::string_view word) {
  if (!list) return false;
  std::istringstream words(list);
  std::string each;
  while (words >> each)
    if (each == word) return true;
  return false;
}

std::string gl_string(GLenum name) {
  const auto* text = reinterpret_cast<const char*>(glGetString(name));
  return text ? text : "?";
}

// "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6": what the log
// line names, so a report of odd frames says which rasteriser drew them.
std::string current_renderer() {
  return gl_string(GL_RENDERER) + ", OpenGL " + gl_string(GL_VERSION);
}

// GLFW's hidden window on the X display, through the owners the window uses.
class GlfwContext final : public RenderContext {
 public:
  GlfwContext() : RenderContext(RenderPlatform::kGlx) {
    if (!glfw_) throw PlatformFailure(last_glfw_error("cannot open the X display"));
    if (!window_.get()) throw PlatformFailure(last_glfw_error("no OpenGL 3.3 core context"));
  }

 private:
  static std::string last_glfw_error(const char* otherwise) {
    const char* description = nullptr;
    glfwGetError(&description);
    return description && *description ? description : otherwise;
  }

  GlfwSession glfw_;  // before the window: made first, taken down last
  GlfwWindow window_{glfw_, 64, 64, "Animate3D render", false};
};

const char* egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT:
      return "EGL_BAD_DEVICE_EXT";
  }
  return "an unknown EGL error";
}

[[noreturn]] void fail_egl(const std::string& step) {
  throw PlatformFailure(step + " failed (" + egl_error_name(eglGetError()) + ")");
}

template <typename Function>
Function egl_function(const char* name) {
  auto function = reinterpret_cast<Function>(eglGetProcAddress(name));
  if (!function) throw PlatformFailure(std::string("the EGL library has no ") + name);
  return function;
}

// A context on one EGL display, current with no surface: the framebuffers we draw into are
// our own, so neither a window nor a pbuffer is needed (EGL_KHR_surfaceless_context).
class EglContext final : public RenderContext {
 public:
  EglContext(RenderPlatform platform, EGLenum egl_platform, void* native)
      : RenderContext(platform) {
    const auto get_platform_display =
        egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    display_ = get_platform_display(egl_platform, native, nullptr);
    if (display_ == EGL_NO_DISPLAY) fail_egl("eglGetPlatformDisplayEXT");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) fail_egl("eglInitialize");
    try {
      create(major, minor);
    } catch (...) {
      eglTerminate(display_);
      throw;
    }
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
    eglReleaseThread();
  }

 private:
  void create(EGLint major, EGLint minor) {
    const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_word(extensions, "EGL_KHR_surfaceless_context"))
      throw PlatformFailure("the display has no EGL_KHR_surfaceless_context");
    // The version, profile and forward-compatible attributes are EGL 1.5's, or the same
    // numbers from EGL_KHR_create_context.
    if ((major < 1 || (major == 1 && minor < 5)) && !has_word(extensions, "EGL_KHR_create_context"))
      throw PlatformFailure("EGL " + std::to_string(major) + "." + std::to_string(minor) +
                            " without EGL_KHR_create_context cannot ask for a core profile");
    if (!eglBindAPI(EGL_OPENGL_API)) fail_egl("eglBindAPI(EGL_OPENGL_API)");
    // Surface type 0: any config, whatever surfaces it could draw to; none is made.
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                        0,
                                        EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT,
                                        EGL_RED_SIZE,
                                        8,
                                        EGL_GREEN_SIZE,
                                        8,
                                        EGL_BLUE_SIZE,
                                        8,
                                        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &configs))
      fail_egl("eglChooseConfig");
    if (configs == 0) throw PlatformFailure("no EGL config renders desktop OpenGL");
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_CONTEXT_OPENGL_FORWARD_COMPATIBLE,
                                         EGL_TRUE,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) fail_egl("eglCreateContext (OpenGL 3.3 core)");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      const EGLint code = eglGetError();
      eglDestroyContext(display_, context_);
      throw PlatformFailure(std::string("eglMakeCurrent failed (") + egl_error_name(code) + ")");
    }
    // libGL's dispatch must reach this context, or every draw would silently do nothing.
    if (!glGetString(GL_VERSION)) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
      throw PlatformFailure("the context is current but libGL does not reach it");
    }
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

void require_client_extension(const char* extension) {
  // Null when the EGL library predates client extensions (EGL_EXT_client_extensions).
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_word(client, extension))
    throw PlatformFailure(std::string("the EGL library has no ") + extension);
}

std::unique_ptr<RenderContext> open_surfaceless(std::string& detail) {
  require_client_extension("EGL_MESA_platform_surfaceless");
  auto context = std::make_unique<EglContext>(RenderPlatform::kEglSurfaceless,
                                              EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY);
  detail = "EGL (surfaceless)";
  return context;
}

// "/dev/dri/renderD128", "software" or "?": which device a log line names.
std::string device_name(EGLDeviceEXT device) {
  const auto query_string = egl_function<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  const char* extensions = query_string(device, EGL_EXTENSIONS);
  if (has_word(extensions, "EGL_EXT_device_drm_render_node"))
    if (const char* node = query_string(device, EGL_DRM_RENDER_NODE_FILE_EXT)) return node;
  if (has_word(extensions, "EGL_EXT_device_drm"))
    if (const char* file = query_string(device, EGL_DRM_DEVICE_FILE_EXT)) return file;
  if (has_word(extensions, "EGL_MESA_device_software")) return "software";
  return "?";
}

// Each device in the order EGL lists them; the first that gives a context wins.
std::unique_ptr<RenderContext> open_device(std::string& detail) {
  require_client_extension("EGL_EXT_platform_device");
  const auto query_devices = egl_function<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count)) fail_egl("eglQueryDevicesEXT");
  if (count == 0) throw PlatformFailure("EGL lists no device");
  std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
  if (!query_devices(count, devices.data(), &count)) fail_egl("eglQueryDevicesEXT");
  std::string failures;
  for (EGLint i = 0; i < count; ++i) {
    const std::string name = "device " + std::to_string(i + 1) + " of " + std::to_string(count) +
                             ": " + device_name(devices[size_t(i)]);
    try {
      auto context = std::make_unique<EglContext>(RenderPlatform::kEglDevice,
                                                  EGL_PLATFORM_DEVICE_EXT, devices[size_t(i)]);
      detail = "EGL (" + name + ")";
      return context;
    } catch (const PlatformFailure& failure) {
      failures += (failures.empty() ? "" : "; ") + name + ": " + failure.what();
    }
  }
  throw PlatformFailure(failures);
}

std::unique_ptr<RenderContext> open_platform(RenderPlatform platform, std::string& detail) {
  // The platform's libraries are loaded only now; one that is missing is this platform's
  // failure, and the next one is tried.
  try {
    load_opengl();
    if (platform == RenderPlatform::kGlx)
      load_glfw();
    else
      load_egl();
  } catch (const SharedLibraryError& error) {
    throw PlatformFailure(error.what());
  }
  switch (platform) {
    case RenderPlatform::kGlx: {
      auto context = std::make_unique<GlfwContext>();
      detail = "GLX";
      return context;
    }
    case RenderPlatform::kEglSurfaceless:
      return open_surfaceless(detail);
    case RenderPlatform::kEglDevice:
      return open_device(detail);
  }
  throw PlatformFailure("unknown platform");
}

}  // namespace

const char* render_platform_name(RenderPlatform platform) {
  switch (platform) {
    case RenderPlatform::kGlx:
      return "GLX";
    case RenderPlatform::kEglSurfaceless:
      return "EGL (surfaceless)";
    case RenderPlatform::kEglDevice:
      return "EGL (device)";
  }
  return "?";
}

std::vector<RenderPlatform> render_platforms_for(const char* display) {
  std::vector<RenderPlatform> platforms;
  if (display && *display) platforms.push_back(RenderPlatform::kGlx);
  platforms.push_back(RenderPlatform::kEglSurfaceless);
  platforms.push_back(RenderPlatform::kEglDevice);
  return platforms;
}

std::unique_ptr<RenderContext> RenderContext::open(const std::vector<RenderPlatform>& platforms) {
  std::string failures;
  for (const RenderPlatform platform : platforms) {
    std::string detail;
    try {
      std::unique_ptr<RenderContext> context = open_platform(platform, detail);
      context->description_ = "OpenGL through " + detail + ", " + current_renderer();
      if (!failures.empty()) context->description_ += " (" + failures + ")";
      return context;
    } catch (const PlatformFailure& failure) {
      failures += (failures.empty() ? "" : "; ") + std::string(render_platform_name(platform)) +
                  ": " + failure.what();
    }
  }
  throw RenderContextError("cannot start OpenGL off screen: " +
                           (failures.empty() ? std::string("no platform to try") : failures));
}

}  // namespace a3d
