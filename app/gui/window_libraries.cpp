#include "app/gui/window_libraries.h"

#include "engine/shared_library.h"
#include "engine/trampoline.h"

#include <mutex>

// Every GLFW function called by name: the window, the render context and ImGui's GLFW
// backend (imgui_impl_glfw.cpp in libimgui.a). A new one is a link error until added here.
// clang-format off
#define A3D_GLFW_FUNCTIONS(X)                                                                  \
  X(glfwCreateStandardCursor) X(glfwCreateWindow) X(glfwDestroyCursor) X(glfwDestroyWindow)    \
  X(glfwGetClipboardString) X(glfwGetCursorPos) X(glfwGetError) X(glfwGetFramebufferSize)      \
  X(glfwGetInputMode) X(glfwGetJoystickAxes) X(glfwGetJoystickButtons) X(glfwGetMouseButton)   \
  X(glfwGetTime) X(glfwGetWindowAttrib) X(glfwGetWindowSize) X(glfwGetWindowUserPointer)       \
  X(glfwInit) X(glfwMakeContextCurrent) X(glfwPollEvents) X(glfwPostEmptyEvent)                \
  X(glfwSetCharCallback) X(glfwSetClipboardString) X(glfwSetCursor)                            \
  X(glfwSetCursorEnterCallback) X(glfwSetCursorPos) X(glfwSetCursorPosCallback)                \
  X(glfwSetDropCallback) X(glfwSetErrorCallback) X(glfwSetFramebufferSizeCallback)             \
  X(glfwSetInputMode) X(glfwSetKeyCallback) X(glfwSetMonitorCallback)                          \
  X(glfwSetMouseButtonCallback) X(glfwSetScrollCallback) X(glfwSetWindowCloseCallback)         \
  X(glfwSetWindowFocusCallback) X(glfwSetWindowIconifyCallback)                                \
  X(glfwSetWindowMaximizeCallback) X(glfwSetWindowRefreshCallback) X(glfwSetWindowShouldClose) \
  X(glfwSetWindowTitle) X(glfwSetWindowUserPointer) X(glfwSwapBuffers) X(glfwSwapInterval)     \
  X(glfwTerminate) X(glfwWaitEvents) X(glfwWaitEventsTimeout) X(glfwWindowHint)                \
  X(glfwWindowShouldClose)
// clang-format on

// Every EGL function called by name (render_context.cpp; extensions come through
// eglGetProcAddress).
// clang-format off
#define A3D_EGL_FUNCTIONS(X)                                                                    \
  X(eglBindAPI) X(eglChooseConfig) X(eglCreateContext) X(eglDestroyContext) X(eglGetError)      \
  X(eglGetProcAddress) X(eglInitialize) X(eglMakeCurrent) X(eglQueryString) X(eglReleaseThread) \
  X(eglTerminate)
// clang-format on

A3D_GLFW_FUNCTIONS(A3D_TRAMPOLINE)
A3D_EGL_FUNCTIONS(A3D_TRAMPOLINE)

namespace a3d {

void load_glfw() {
  static std::once_flag loaded;
  // call_once: a throw leaves it unset, so a later call tries again.
  std::call_once(loaded, [] {
    const SharedLibrary glfw("libglfw.so.3", "opening a window", ErrorKind::kCannotWrite);
    A3D_BIND_TRAMPOLINES(glfw, A3D_GLFW_FUNCTIONS);
  });
}

void load_egl() {
  static std::once_flag loaded;
  std::call_once(loaded, [] {
    const SharedLibrary egl("libEGL.so.1", "drawing without a display (EGL)",
                            ErrorKind::kCannotWrite);
    A3D_BIND_TRAMPOLINES(egl, A3D_EGL_FUNCTIONS);
  });
}

}  // namespace a3d
