#include "animation/skinning.h"

#include "engine/error.h"

#include <cmath>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <stdexcept>

namespace a3d {
namespace {

// A = R P with R a rotation and P symmetric: Newton's iteration R <- (R + R^-T) / 2, which
// converges quadratically from A. A mirroring transform (det < 0) has no rotation part; it is
// left whole in P and blended linearly.
void polar_decomposition(const glm::dmat3& a, glm::dmat3& rotation, glm::dmat3& stretch) {
  if (!(glm::determinant(a) > 0.0)) {
    rotation = glm::dmat3(1.0);
    stretch = a;
    return;
  }
  glm::dmat3 r = a;
  for (int i = 0; i < 30; ++i) {
    const glm::dmat3 next = 0.5 * (r + glm::inverseTranspose(r));
    double change = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) change = std::max(change, std::abs(next[c][k] - r[c][k]));
    r = next;
    if (change < 1e-14) break;
  }
  rotation = r;
  stretch = glm::transpose(r) * a;
}

struct DualQuaternion {
  glm::dquat real{1.0, 0.0, 0.0, 0.0};
  glm::dquat dual{0.0, 0.0, 0.0, 0.0};
};

struct JointDeformation {
  glm::dmat3 stretch{1.0};
  DualQuaternion rigid;
  bool identity_stretch = true;
};

JointDeformation deformation_of(const glm::dmat4& transform) {
  JointDeformation d;
  glm::dmat3 rotation;
  polar_decomposition(glm::dmat3(transform), rotation, d.stretch);
  d.identity_stretch = d.stretch == glm::dmat3(1.0);
  d.rigid.real = glm::quat_cast(rotation);
  const glm::dvec3 t(transform[3]);
  d.rigid.dual = 0.5 * (glm::dquat(0.0, t.x, t.y, t.z) * d.rigid.real);
  return d;
}

}  // namespace

const char* skinning_method_name(SkinningMethod method) {
  return method == SkinningMethod::kLinear ? "lbs" : "dqs";
}

std::vector<glm::vec3> skin_positions(const std::vector<glm::vec3>& rest,
                                      const SkinWeights& weights,
                                      const std::vector<glm::dmat4>& transforms,
                                      SkinningMethod method) {
  if (weights.vertices.size() != rest.size())
    throw Error(ErrorKind::kBadInput, "skinning: weights for " +
                                          std::to_string(weights.vertices.size()) +
                                          " vertices, the mesh has " + std::to_string(rest.size()));
  std::vector<glm::vec3> posed(rest.size());
  std::vector<JointDeformation> deformation;
  if (method == SkinningMethod::kDualQuaternion) {
    deformation.reserve(transforms.size());
    for (const glm::dmat4& t : transforms) deformation.push_back(deformation_of(t));
  }
  for (std::size_t v = 0; v < rest.size(); ++v) {
    const glm::dvec3 x(rest[v]);
    const VertexInfluences& influences = weights.vertices[v];
    const int count = influences.count();
    if (method == SkinningMethod::kLinear) {
      glm::dvec3 offset(0.0);
      for (int k = 0; k < count; ++k) {
        const glm::dmat4& m = transforms[std::size_t(influences.joint[std::size_t(k)])];
        offset +=
            double(influences.weight[std::size_t(k)]) * (glm::dvec3(m * glm::dvec4(x, 1.0)) - x);
      }
      posed[v] = glm::vec3(x + offset);
      continue;
    }
    glm::dvec3 stretched = x;
    DualQuaternion blend{{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};
    const glm::dquat pivot = count > 0 ? deformation[std::size_t(influences.joint[0])].rigid.real
                                       : glm::dquat(1, 0, 0, 0);
    for (int k = 0; k < count; ++k) {
      const JointDeformation& d = deformation[std::size_t(influences.joint[std::size_t(k)])];
      const double w = influences.weight[std::size_t(k)];
      if (!d.identity_stretch) stretched += w * (d.stretch * x - x);
      // Antipodal quaternions are the same rotation: blend each on the pivot's side.
      const double sign = glm::dot(d.rigid.real, pivot) < 0.0 ? -1.0 : 1.0;
      blend.real += (sign * w) * d.rigid.real;
      blend.dual += (sign * w) * d.rigid.dual;
    }
    const double norm = glm::length(blend.real);
    if (!(norm > 0.0)) {
      posed[v] = rest[v];
      continue;
    }
    const glm::dquat real = blend.real / norm, dual = blend.dual / norm;
    const glm::dquat t = 2.0 * (dual * glm::conjugate(real));
    posed[v] = glm::vec3(real * stretched + glm::dvec3(t.x, t.y, t.z));
  }
  return posed;
}

double enclosed_volume(const std::vector<glm::vec3>& positions,
                       const std::vector<std::array<int, 3>>& triangles) {
  double six_volume = 0.0;
  for (const auto& t : triangles) {
    const glm::dvec3 a(positions[std::size_t(t[0])]), b(positions[std::size_t(t[1])]),
        c(positions[std::size_t(t[2])]);
    six_volume += glm::dot(a, glm::cross(b, c));
  }
  return six_volume / 6.0;
}

}  // namespace a3d
