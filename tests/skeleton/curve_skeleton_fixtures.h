// Hand-made curve skeletons with known structure, for the pruning and joint stages.
#pragma once

#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d::test {

// An identity-frame grid of unit voxels, large enough for the fixtures.
inline VoxelGrid unit_grid(int size = 96) {
  VoxelGrid grid;
  grid.voxel_size = 1.0;
  grid.size = glm::ivec3(size);
  return grid;
}

// Adds the 26-connected voxel line from a to b (inclusive), skipping voxels already present.
inline void add_line(CurveSkeleton& skeleton, glm::ivec3 a, glm::ivec3 b, float radius = 2.0f) {
  const glm::ivec3 d = b - a;
  const int steps = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
  for (int i = 0; i <= steps; ++i) {
    const double t = steps == 0 ? 0.0 : double(i) / steps;
    const glm::ivec3 p(int(std::lround(a.x + d.x * t)), int(std::lround(a.y + d.y * t)),
                       int(std::lround(a.z + d.z * t)));
    if (std::find(skeleton.points.begin(), skeleton.points.end(), p) != skeleton.points.end())
      continue;
    skeleton.points.push_back(p);
    skeleton.radius.push_back(radius);
  }
}

inline CurveSkeleton empty_skeleton() {
  return CurveSkeleton{unit_grid(), {}, {}};
}

}  // namespace a3d::test
