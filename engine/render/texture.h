// An RGBA image uploaded as an OpenGL texture: pictures the panels show (thumbnails), and a
// surface's base-colour images (repeating, mipmapped, as a model's textures are sampled).
#pragma once

#include "engine/media/image.h"
#include "engine/render/gl.h"

namespace a3d {

class Texture {
 public:
  enum class Use { kPicture, kSurface };
  explicit Texture(const Image& image, Use use = Use::kPicture);
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

}  // namespace a3d
