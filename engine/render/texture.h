// An RGBA image uploaded as an OpenGL texture, for pictures the panels show (thumbnails).
#pragma once

#include "engine/image.h"
#include "engine/render/gl.h"

namespace a3d {

class Texture {
 public:
  explicit Texture(const Image& image);
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

}  // namespace a3d
