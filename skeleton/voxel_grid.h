// A regular voxel grid laid in a ShapeFrame.
//
// Voxel (x, y, z) has its centre at local coordinates
//   local_min + (x + 0.5, y + 0.5, z + 0.5) * voxel_size
// and is stored at index (z * size.y + y) * size.x + x.
#pragma once

#include "engine/raw_mesh.h"
#include "skeleton/shape_frame.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

struct VoxelGrid {
  ShapeFrame frame;
  glm::dvec3 local_min{0.0};
  double voxel_size = 1.0;  // edge length in mesh units
  glm::ivec3 size{0};

  std::size_t count() const { return std::size_t(size.x) * size.y * size.z; }
  std::size_t index(const glm::ivec3& v) const {
    return (std::size_t(v.z) * size.y + v.y) * size.x + v.x;
  }
  glm::ivec3 coordinates(std::size_t index) const;
  bool contains(const glm::ivec3& v) const;
  glm::dvec3 center_local(const glm::ivec3& v) const;
  glm::dvec3 center_world(const glm::ivec3& v) const;
};

// Whether a triangle meets the axis-aligned cube of half-size `half_size` centred at the
// origin; `corners` are the triangle's corners relative to the cube's centre. Exact.
bool triangle_meets_cube(const std::array<glm::dvec3, 3>& corners, double half_size);

// The part of `grid` from voxel `first` on, `size` voxels a side (it may reach past the grid):
// the same frame and voxel size, so voxel v of the sub-grid is voxel first + v of the grid.
VoxelGrid sub_grid(const VoxelGrid& grid, const glm::ivec3& first, const glm::ivec3& size);

// A grid around the mesh in `frame` with `resolution` voxels along the frame's longest
// extent (so the voxel size scales with the shape), and `padding` empty voxels on every side.
// The extent is that of the corners of distinct_triangles() (all finite vertices when there
// are none), in frame coordinates; the shape is centred in the grid, so a rotated, moved or
// scaled copy of the mesh gets the same grid in its own frame. Throws a3d::Error: internal for
// a resolution below 1 or a negative padding (callers validate those), bad input for a grid too
// large to index.
VoxelGrid make_voxel_grid(const RawMesh& mesh, const ShapeFrame& frame, int resolution,
                          int padding = 2);

// The index offsets of a voxel's 26 neighbours in a grid of `size` (x fastest), z, y, x from
// -1 to 1: valid for any voxel off the grid's border.
inline std::array<std::ptrdiff_t, 26> neighbour_steps(const glm::ivec3& size) {
  std::array<std::ptrdiff_t, 26> step{};
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz)
          step[std::size_t(k++)] = (std::ptrdiff_t(dz) * size.y + dy) * size.x + dx;
  return step;
}

// One byte a voxel: 1 inside the solid, 0 outside.
struct SolidVoxels {
  VoxelGrid grid;
  std::vector<std::uint8_t> inside;
  std::size_t inside_count = 0;
  std::size_t cavity_voxels_filled = 0;  // enclosed background voxels made solid
  // Voxels of inside components in which no voxel had all three rays even and saying
  // inside: specks that only rays through holes of an open mesh (or the winding number near
  // them) voted in; made outside.
  std::size_t stray_voxels_dropped = 0;
};

}  // namespace a3d
