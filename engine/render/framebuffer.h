// An off-screen render target: multisampled colour and depth, resolved into a texture the
// GUI shows (the viewport panel) or reads back (screenshots, video export).
#pragma once

#include "engine/media/image.h"
#include "engine/render/gl.h"

namespace a3d {

class Framebuffer {
 public:
  explicit Framebuffer(int samples = 4) : samples_(samples) {}
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  // Binds for drawing at this size, reallocating only when the size changed.
  void begin(int width, int height);
  // Resolves the samples into texture(); leaves the default framebuffer bound.
  void end();

  GLuint texture() const { return resolved_color_; }
  // The last resolved picture, opaque, rows top to bottom.
  Image read_image() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void allocate(int width, int height);
  void release();

  int samples_;
  int width_ = 0;
  int height_ = 0;
  GLuint multisampled_fbo_ = 0, color_rb_ = 0, depth_rb_ = 0;
  GLuint resolved_fbo_ = 0, resolved_color_ = 0;
};

}  // namespace a3d
