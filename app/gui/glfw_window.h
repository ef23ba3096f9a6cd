// GLFW's life and a window's, as owners: what the window (application.cpp) and `render`'s
// context under X (render_context.cpp) both open, so each is set up and taken down one way.
// The library must be loaded first (load_glfw, window_libraries.h).
#pragma once

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace a3d {

// GLFW from glfwInit to glfwTerminate; false when it could not start (no display).
class GlfwSession {
 public:
  GlfwSession() : started_(glfwInit() == GLFW_TRUE) {}
  ~GlfwSession() {
    if (started_) glfwTerminate();
  }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
  explicit operator bool() const { return started_; }

 private:
  bool started_;
};

// A window with an OpenGL 3.3 core context, made current on this thread; null when the session
// did not start or the system refused one (glfwGetError says why). A hidden one is a context
// to draw off screen with.
class GlfwWindow {
 public:
  GlfwWindow(const GlfwSession& session, int width, int height, const char* title,
             bool visible = true) {
    if (!session) return;
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title, nullptr, nullptr);
    if (window_) glfwMakeContextCurrent(window_);
  }
  ~GlfwWindow() {
    if (window_) glfwDestroyWindow(window_);  // its context, if current, is detached first
  }
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace a3d
