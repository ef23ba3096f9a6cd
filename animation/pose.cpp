#include "animation/pose.h"

#include "engine/error.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <stdexcept>

namespace a3d {

glm::dquat rotation_from_euler_degrees(const glm::dvec3& degrees) {
  const glm::dvec3 r = glm::radians(degrees);
  const glm::dquat x = glm::angleAxis(r.x, glm::dvec3(1, 0, 0));
  const glm::dquat y = glm::angleAxis(r.y, glm::dvec3(0, 1, 0));
  const glm::dquat z = glm::angleAxis(r.z, glm::dvec3(0, 0, 1));
  return z * y * x;
}

glm::dvec3 euler_degrees_from_rotation(const glm::dquat& rotation) {
  // R = Rz * Ry * Rx; glm matrices are indexed [column][row].
  const glm::dmat3 m = glm::mat3_cast(glm::normalize(rotation));
  const double sin_y = std::clamp(-m[0][2], -1.0, 1.0);
  glm::dvec3 radians;
  radians.y = std::asin(sin_y);
  if (std::abs(sin_y) < 1.0 - 1e-9) {
    radians.x = std::atan2(m[1][2], m[2][2]);
    radians.z = std::atan2(m[0][1], m[0][0]);
  } else {
    radians.x = 0.0;
    radians.z = std::atan2(-m[1][0], m[1][1]);
  }
  return glm::degrees(radians);
}

std::vector<glm::dmat4> compute_skinning_transforms(const Skeleton& skeleton, const Pose& pose) {
  if (pose.local.size() != skeleton.joints.size())
    throw Error(ErrorKind::kBadInput, "a pose for " + std::to_string(pose.local.size()) +
                                          " joints does not fit a skeleton of " +
                                          std::to_string(skeleton.joints.size()));
  std::vector<glm::dmat4> transforms(skeleton.joints.size(), glm::dmat4(1.0));
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    const JointTransform& local = pose.local[j];
    const glm::dmat4 parent =
        joint.parent >= 0 ? transforms[std::size_t(joint.parent)] : glm::dmat4(1.0);
    // Built term by term so that identity parts give exactly identity (p + t - p = p - p).
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), joint.position + local.translation);
    m = m * glm::mat4_cast(local.rotation);
    m = glm::scale(m, local.scale);
    m = glm::translate(m, -joint.position);
    transforms[j] = parent * m;
  }
  return transforms;
}

std::vector<glm::dvec3> posed_joint_positions(const Skeleton& skeleton, const Pose& pose) {
  const std::vector<glm::dmat4> transforms = compute_skinning_transforms(skeleton, pose);
  std::vector<glm::dvec3> positions(skeleton.joints.size());
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    const glm::dmat4 parent =
        joint.parent >= 0 ? transforms[std::size_t(joint.parent)] : glm::dmat4(1.0);
    positions[j] = glm::dvec3(parent * glm::dvec4(joint.position + pose.local[j].translation, 1.0));
  }
  return positions;
}

}  // namespace a3d
