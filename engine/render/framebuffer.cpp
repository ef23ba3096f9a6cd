#include "engine/render/framebuffer.h"

#include "engine/error.h"

#include <stdexcept>
#include <string>

namespace a3d {

Framebuffer::~Framebuffer() {
  release();
}

void Framebuffer::release() {
  glDeleteFramebuffers(1, &multisampled_fbo_);
  glDeleteFramebuffers(1, &resolved_fbo_);
  glDeleteRenderbuffers(1, &color_rb_);
  glDeleteRenderbuffers(1, &depth_rb_);
  glDeleteTextures(1, &resolved_color_);
  multisampled_fbo_ = resolved_fbo_ = color_rb_ = depth_rb_ = resolved_color_ = 0;
}

void Framebuffer::allocate(int width, int height) {
  release();
  width_ = width;
  height_ = height;

  glGenRenderbuffers(1, &color_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_rb_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  glGenRenderbuffers(1, &depth_rb_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width, height);
  glGenFramebuffers(1, &multisampled_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, multisampled_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw Error(ErrorKind::kCannotWrite, "the multisampled viewport framebuffer (" +
                                             std::to_string(width) + "x" + std::to_string(height) +
                                             ") is incomplete");
  }

  glGenTextures(1, &resolved_color_);
  glBindTexture(GL_TEXTURE_2D, resolved_color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glGenFramebuffers(1, &resolved_fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolved_fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, resolved_color_, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw Error(ErrorKind::kCannotWrite, "the viewport's resolve framebuffer is incomplete");
  }
}

void Framebuffer::begin(int width, int height) {
  if (width != width_ || height != height_ || multisampled_fbo_ == 0) allocate(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, multisampled_fbo_);
  glViewport(0, 0, width_, height_);
}

void Framebuffer::end() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, multisampled_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved_fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image Framebuffer::read_image() const {
  std::vector<std::uint8_t> pixels(std::size_t(width_) * std::size_t(height_) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved_fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  Image image = image_from_bottom_up_rows(width_, height_, pixels.data());
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  return image;
}

}  // namespace a3d
