// Skinning: the rest mesh carried into a pose by the joints' transforms and the skin weights.
//
// Linear blend skinning averages the joints' transforms: fast, but a twisting or sharply
// bending joint shrinks (the "candy wrapper"). Dual-quaternion skinning (Kavan et al. 2007)
// blends the rigid part of each transform as a unit dual quaternion, which stays a rotation
// and keeps volume where a joint twists; scale and shear (the stretch of a polar
// decomposition, A = R P) are blended linearly before it. Both are computed as offsets from the
// rest position, so the rest pose gives back the input bit for bit.
#pragma once

#include "skeleton/skin_weights.h"

#include <array>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace a3d {

enum class SkinningMethod { kLinear, kDualQuaternion };

const char* skinning_method_name(SkinningMethod method);  // "lbs", "dqs"

// `transforms` from compute_skinning_transforms (animation/pose.h). Throws
// a3d::Error (bad input) when weights and positions disagree in count.
std::vector<glm::vec3> skin_positions(const std::vector<glm::vec3>& rest,
                                      const SkinWeights& weights,
                                      const std::vector<glm::dmat4>& transforms,
                                      SkinningMethod method);

// Volume enclosed by a closed, outward-oriented triangle surface (divergence theorem).
double enclosed_volume(const std::vector<glm::vec3>& positions,
                       const std::vector<std::array<int, 3>>& triangles);

}  // namespace a3d
