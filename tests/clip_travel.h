// How far a clip carries a skeleton's joints from their rest, at its farthest over its frames:
// the tests' measure of whether a clip moves anything.
#pragma once

#include "animation/clip.h"
#include "animation/pose.h"
#include "skeleton/skeleton.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <vector>

namespace a3d::test {

inline double clip_travel(const Skeleton& skeleton, const Clip& clip) {
  const BoundClip bound = bind_clip(clip, skeleton);
  Pose pose;
  double travel = 0.0;
  for (int f = clip.first_frame; f <= clip.last_frame; ++f) {
    evaluate_pose(bound, double(f), pose);
    const std::vector<glm::dvec3> at = posed_joint_positions(skeleton, pose);
    for (std::size_t j = 0; j < at.size(); ++j)
      travel = std::max(travel, glm::length(at[j] - skeleton.joints[j].position));
  }
  return travel;
}

}  // namespace a3d::test
