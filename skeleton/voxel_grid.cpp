#include "skeleton/voxel_grid.h"

#include "engine/error.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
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

// The separating-axis test (Akenine-Moeller 2001): the three box normals, the triangle's
// normal and the nine edge cross products.
bool triangle_meets_cube(const std::array<glm::dvec3, 3>& v, double h) {
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = std::min({v[0][axis], v[1][axis], v[2][axis]});
    const double hi = std::max({v[0][axis], v[1][axis], v[2][axis]});
    if (lo > h || hi < -h) return false;
  }
  const std::array<glm::dvec3, 3> e{v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  auto separated = [&](const glm::dvec3& axis) {
    const double p0 = glm::dot(axis, v[0]), p1 = glm::dot(axis, v[1]), p2 = glm::dot(axis, v[2]);
    const double r = h * (std::abs(axis.x) + std::abs(axis.y) + std::abs(axis.z));
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (const auto& edge : e)
    for (int axis = 0; axis < 3; ++axis) {
      glm::dvec3 unit{0.0};
      unit[axis] = 1.0;
      if (separated(glm::cross(unit, edge))) return false;
    }
  return !separated(glm::cross(e[0], e[1]));
}

VoxelGrid sub_grid(const VoxelGrid& grid, const glm::ivec3& first, const glm::ivec3& size) {
  VoxelGrid sub = grid;
  sub.local_min = grid.local_min + glm::dvec3(first) * grid.voxel_size;
  sub.size = size;
  return sub;
}

VoxelGrid make_voxel_grid(const RawMesh& mesh, const ShapeFrame& frame, int resolution,
                          int padding) {
  if (resolution < 1) throw Error(ErrorKind::kInternal, "voxel resolution must be at least 1");
  if (padding < 0) throw Error(ErrorKind::kInternal, "voxel padding must not be negative");

  // The corners of the triangles the voxelizer will see; a vertex no triangle uses (a stray
  // point in the file) would only waste resolution. Those are distinct_triangles()'s, but the
  // positions of their corners are those of every triangle it would consider (a copy it drops
  // has its corners where the kept one has them), so the copies need not be found here.
  const int vertex_count = int(mesh.positions.size());
  auto finite = [](const glm::vec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  };
  std::vector<char> used(mesh.positions.size(), 0);
  bool any_used = false;
  for (const auto& t : mesh.triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= vertex_count || t[1] >= vertex_count ||
        t[2] >= vertex_count)
      continue;
    const glm::vec3 &a = mesh.positions[std::size_t(t[0])], &b = mesh.positions[std::size_t(t[1])],
                    &c = mesh.positions[std::size_t(t[2])];
    if (!finite(a) || !finite(b) || !finite(c) || a == b || b == c || a == c) continue;
    for (int corner : t) used[std::size_t(corner)] = 1;
    any_used = true;
  }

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
      throw Error(ErrorKind::kBadInput,
                  "voxel grid too large: " + std::to_string(n) + " voxels a side");
    grid.size[a] = int(n);
    // Centred: the shape sits in the middle of its grid, so both ends see the same margin.
    grid.local_min[a] = center[a] - 0.5 * n * grid.voxel_size;
  }
  return grid;
}

}  // namespace a3d
