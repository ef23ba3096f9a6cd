// From a triangle mesh to a one-voxel-thick curve skeleton (pipeline stages 1-3).
//
//   voxelize_solid                 inside/outside for every voxel, robust to holes, several
//                                  components, flipped and duplicated faces
//   squared_distance_transform     exact Euclidean distance to the outside (Blum's radius)
//   thin_to_curve_skeleton         topology-preserving, distance-ordered thinning
//
// Each takes plain data and a Progress (reports 0-1 for its own work, throws Cancelled).
#pragma once

#include "engine/progress.h"
#include "engine/raw_mesh.h"
#include "skeleton/voxel_grid.h"

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

class ThreadTeam;

// Inside = the majority vote of the three grid axes, counting in each voxel column only the
// axes whose ray crossed the surface an even number of times (a ray through a hole is not
// trusted). Where fewer than two such axes agree (only near the holes of an open mesh), the
// generalized winding number of the mesh at the voxel centre decides instead. Along a ray, each
// connected part of the mesh (triangles joined through corners at the same position) is filled on
// its own and the parts are united, so overlapping parts make their union; a part is filled where
// its winding number is not 0 (a part that passes through itself stays solid), or by parity where
// flipped faces make its crossings not cancel. Uses distinct_triangles() only. Then enclosed
// background (cavities; 6-connected, not reached from the grid border) is filled, and inside
// components without one voxel that two even rays agreed on are dropped (specks voted in through
// holes). Works on open meshes and triangle soups; welds nothing.
// `team` runs the data-parallel loops (a new team for the machine's threads when null; a
// one-thread team when parts are voxelized side by side).
SolidVoxels voxelize_solid(const RawMesh& mesh, const VoxelGrid& grid, const Progress& progress,
                           ThreadTeam* team = nullptr);

// What voxelize_solid works out from the whole mesh before it looks at a grid: the distinct
// triangles and the connected part of each. For one mesh voxelized on several small grids (the
// hands' boxes), made once.
struct VoxelSurface {
  const RawMesh* mesh = nullptr;
  std::vector<int> triangles;        // distinct_triangles(*mesh)
  std::vector<std::uint32_t> parts;  // per entry of `triangles`
};
VoxelSurface voxel_surface(const RawMesh& mesh);

// voxelize_solid(*surface.mesh, grid, ...), the same voxels, rasterizing only the triangles
// whose projection along some grid axis reaches the grid's columns: no ray of the grid crosses
// the others, and the parts are still the whole mesh's, so every column sees the crossings it
// would. On a grid around a hand, a small share of the body's triangles.
SolidVoxels voxelize_solid(const VoxelSurface& surface, const VoxelGrid& grid,
                           const Progress& progress, ThreadTeam* team = nullptr);

// Squared distance, in voxel units, from each inside voxel's centre to the nearest outside
// voxel's centre; 0 outside. Exact (Felzenszwalb-Huttenlocher, separable, linear time).
// Voxels beyond the grid count as outside, so a solid touching the border is still finite.
// `threads` as for ThreadTeam (0: one per hardware thread); grids under a million voxels run on
// the calling thread alone. Throws a3d::Error (bad input) for a grid 16384 voxels or more a side.
std::vector<std::uint32_t> squared_distance_transform(const SolidVoxels& solid,
                                                      const Progress& progress,
                                                      unsigned threads = 0);

struct CurveSkeleton {
  VoxelGrid grid;
  std::vector<glm::ivec3> points;  // sorted by grid index
  std::vector<float> radius;       // per point: the maximal-ball radius in mesh units
};

// Removes simple points (26-connected object, 6-connected background) in order of increasing
// distance, never removing a curve end point it keeps, until only a one-voxel-thick curve
// remains: every point is then a kept end point or not simple, and no 2x2x2 block is left.
// The result is centred and keeps the solid's topology: components, loops (a torus keeps
// one). `squared_distance` is squared_distance_transform(solid); radius = its square root
// times the voxel size. Uses the default ThinningOptions.
CurveSkeleton thin_to_curve_skeleton(const SolidVoxels& solid,
                                     const std::vector<std::uint32_t>& squared_distance,
                                     const Progress& progress);

// The order in which equal-distance voxels are removed (thinning.cpp explains and measures).
enum class ThinningSchedule {
  one_at_a_time,       // each queued voxel judged and removed on its own: Pudney's plain order
  directional_passes,  // per distance level, passes of six directional sub-passes
};

// Which end points become permanent (thinning.cpp measures them).
enum class EndPointRule {
  every_end_point,       // any voxel with one neighbour left (spurs wherever the front dawdles)
  medial_end_point,      // only end points whose maximal ball no 26-neighbour's ball contains
  persistent_end_point,  // only tips of branches that survived eroding from the tip (below)
};

struct ThinningOptions {
  ThinningSchedule schedule = ThinningSchedule::directional_passes;
  EndPointRule end_points = EndPointRule::persistent_end_point;
  // persistent_end_point: a branch is kept once it has been eroded from its tip by
  // spur_radius_factor * (the distance at its first tip) + spur_length_fraction * (the
  // grid's longest side) voxels, and then gets its eroded tips back; shorter branches go
  // entirely. Both terms scale with the shape, not with the voxel size.
  double spur_radius_factor = 1.0;
  double spur_length_fraction = 0.02;
  // For large solids (small ones run on one thread); 0: one per hardware thread. The result
  // does not depend on it.
  unsigned threads = 0;
};

// Every schedule and rule gives a one-voxel-thick result with the same topology: every
// remaining point is a kept end point or not simple. They differ in spurs and centring.
CurveSkeleton thin_to_curve_skeleton(const SolidVoxels& solid,
                                     const std::vector<std::uint32_t>& squared_distance,
                                     const Progress& progress, const ThinningOptions& options);

// The (26, 6) simple-point test thinning uses. `neighbourhood` has bit (dz+1)*9 + (dy+1)*3 +
// (dx+1) set for every object voxel at offset (dx, dy, dz); the centre bit is ignored.
bool is_simple_voxel(std::uint32_t neighbourhood);

}  // namespace a3d
