#include "skeleton/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace a3d {

glm::ivec3 VoxelGrid::coordinates(std::size_t index) const {
  const std::size_t row = index / std::size_t(size.x);
  return {int(index % std::size_t(size.x)), int(row % std::size_t(size.y)),
          int(row / std::size_t(size.y))};
}

bool VoxelGrid::contains(const glm::ivec3& v) const {
  return v.x >= 0 && v.y >= 0 && v.z >= 0 && v.x < size.x && v.y < size.y && v.z < size.z;
}

glm::dvec3 VoxelGrid::center_local(const glm::ivec3& v) const {
  return local_min + (glm::dvec3(v) + 0.5) * voxel_size;
}

glm::dvec3 VoxelGrid::center_world(const glm::ivec3& v) const {
  return frame.to_world(center_local(v));
}

VoxelGrid make_voxel_grid(const RawMesh& mesh, const ShapeFrame& frame, int resolution,
                          int padding) {
  if (resolution < 1) throw std::invalid_argument("voxel resolution must be at least 1");
  if (padding < 0) throw std::invalid_argument("voxel padding must not be negative");

  // The corners of the triangles the voxelizer will see; a vertex no triangle uses (a stray
  // point in the file) would only waste resolution.
  std::vector<char> used(mesh.positions.size(), 0);
  for (int t : distinct_triangles(mesh))
    for (int corner : mesh.triangles[std::size_t(t)]) used[std::size_t(corner)] = 1;
  const bool any_used = std::find(used.begin(), used.end(), 1) != used.end();

  glm::dvec3 lo(std::numeric_limits<double>::infinity());
  glm::dvec3 hi(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    if (any_used ? !used[i] : !(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      continue;
    const glm::dvec3 local = frame.to_local(glm::dvec3(p));
    lo = glm::min(lo, local);
    hi = glm::max(hi, local);
  }
  if (!(lo.x <= hi.x)) lo = hi = glm::dvec3(0.0);

  const glm::dvec3 extent = hi - lo;
  const double longest = std::max({extent.x, extent.y, extent.z});
  VoxelGrid grid;
  grid.frame = frame;
  // A shape without extent (one point) still gets a valid grid: unit voxels.
  grid.voxel_size = longest > 0.0 ? longest / resolution : 1.0;
  const glm::dvec3 center = 0.5 * (lo + hi);
  for (int a = 0; a < 3; ++a) {
    // The slack keeps the longest side at exactly `resolution` voxels despite rounding (a
    // rotated copy of the mesh must get the same grid).
    const double cells = std::ceil(extent[a] / grid.voxel_size - 1e-6);
    const double n = std::max(cells, 1.0) + 2.0 * padding;
    if (n > double(std::numeric_limits<int>::max() / 4))
      throw std::invalid_argument("voxel grid too large: " + std::to_string(n) + " voxels a side");
    grid.size[a] = int(n);
    // Centred: the shape sits in the middle of its grid, so both ends see the same margin.
    grid.local_min[a] = center[a] - 0.5 * n * grid.voxel_size;
  }
  return grid;
}

}  // namespace a3d
