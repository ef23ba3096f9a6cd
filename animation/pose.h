// Poses of a control skeleton, and the transforms that carry the rest mesh into them.
//
// A pose gives every joint a local transform relative to the rest pose: a translation, a
// rotation and a scale, applied about the joint's rest position in its parent's (posed)
// frame. Joints have no rest orientation of their own (the pipeline finds positions only), so
// rotation axes are the mesh's x, y and z axes as the parent chain has turned them. The rest
// pose is every transform at identity, and its skinning transforms are exactly identity, so
// skinning with it reproduces the mesh bit for bit.
#pragma once

#include "skeleton/skeleton.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

struct JointTransform {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
};

struct Pose {
  std::vector<JointTransform> local;  // one per joint of the skeleton

  static Pose rest(const Skeleton& skeleton) {
    return {std::vector<JointTransform>(skeleton.joints.size())};
  }
};

// Rotation from Euler angles in degrees, applied X first, then Y, then Z (Blender's XYZ).
glm::dquat rotation_from_euler_degrees(const glm::dvec3& degrees);

// The Euler angles in degrees (X, then Y, then Z) that give `rotation`: X and Z in
// [-180, 180], Y in [-90, 90]; at Y = +-90 (gimbal lock) X is 0 and Z takes the whole turn.
glm::dvec3 euler_degrees_from_rotation(const glm::dquat& rotation);

// Per joint, the transform from rest to posed mesh coordinates:
//   S_j = S_parent * T(p_j) * T(t_j) * R_j * Scale_j * T(-p_j),   S_(root's parent) = I.
// Throws a3d::Error (bad input) when the pose has the wrong number of joints.
std::vector<glm::dmat4> compute_skinning_transforms(const Skeleton& skeleton, const Pose& pose);

// Posed joint positions: S_parent applied to p_j + t_j.
std::vector<glm::dvec3> posed_joint_positions(const Skeleton& skeleton, const Pose& pose);

}  // namespace a3d
