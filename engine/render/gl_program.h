// A linked GLSL program, owned; compile and link errors throw with the driver's log.
#pragma once

#include "engine/render/gl.h"

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace a3d {

class GlProgram {
 public:
  GlProgram(const char* name, const char* vertex_source, const char* fragment_source);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void use() const { glUseProgram(id_); }
  void set(const char* uniform, const glm::mat3& value) const;
  void set(const char* uniform, const glm::mat4& value) const;
  void set(const char* uniform, const glm::vec3& value) const;
  void set(const char* uniform, const glm::vec4& value) const;
  void set(const char* uniform, float value) const;
  void set(const char* uniform, int value) const;

 private:
  GLuint id_ = 0;
};

}  // namespace a3d
