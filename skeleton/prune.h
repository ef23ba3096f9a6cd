// Pipeline stage 4: pruning the curve skeleton.
//
// prune_branched_regions is the thesis's method (section 3.2, figure 3.2): branched
// connection points are grouped into 26-connected branched regions; in each, Dijkstra
// shortest paths run from the region's centroid to its terminators (the end and middle
// points touching it), and region points on no path are removed. It thins the tangles
// where branches meet without cutting any branch.
//
// remove_spurs is the standard addition the thesis's figure 2.9 asks for: surface bumps leave
// short side branches. A branch that ends in an end point goes when it is shorter than
// `spur_length` times the radius at its junction, or when the body it stands for (the balls
// swept along it, sum of pi r^2 ds) is under `min_volume`: thin plates such as ears thin into
// brooms of long, thin bristles that no length rule relative to the radius can tell from
// limbs, and fingers are limbs an animator does not want at this level of detail. Removal goes
// smallest first and the graph is traced again after each, so branches that merge are judged
// whole; the last branch of a component is never removed.
//
// close_spurious_loops opens the loops that are not the shape's own handles. Voxelizing a
// self-intersecting or nearly touching surface opens tunnels that thinning faithfully keeps
// as small loops; the surface's genus says how many loops are real. Loops beyond that number
// are opened smallest first (length against the largest radius on the loop), each at its
// thinnest branch. When the genus is unknown (open or non-manifold meshes), a loop counts as
// a tunnel when it is shorter than `loop_length` times that radius.
#pragma once

#include "engine/progress.h"
#include "skeleton/curve_graph.h"
#include "skeleton/voxel_skeleton.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace a3d {

struct BranchedRegionStats {
  int branched_regions = 0;
  int removed_points = 0;
};

CurveSkeleton prune_branched_regions(const CurveSkeleton& skeleton,
                                     BranchedRegionStats* stats = nullptr);

// Both loop until nothing changes; they check `progress` for a cancel on every round.
CurveSkeleton remove_spurs(const CurveSkeleton& skeleton, double spur_length, double min_volume,
                           int* removed_spurs = nullptr, const Progress& progress = {});

// The volume of the balls swept along a branch's polyline, in mesh units cubed.
double swept_volume(const std::vector<glm::dvec3>& polyline, const std::vector<double>& radii);

// Removes points whose neighbours stay 26-connected without them (degree 2 or more, so never
// an end): the corners and knots that removing spurs and loops leaves at junctions. Thinner
// points go first, so what stays is the most central.
CurveSkeleton remove_redundant_points(const CurveSkeleton& skeleton);

// Independent loops of the branch graph (its cycle rank, E - V + components).
int count_loops(const BranchGraph& graph);

// Thinning keeps a tip only once its branch is longer than its radius, so a blunt extremity (a
// head on a short neck, a snout, a rounded body end) can lose its branch altogether, and then the
// skeleton stops short of it. This puts such limbs back. The solid that no skeleton point's
// maximal ball (grown by one voxel) covers falls into pieces; every piece holding at least
// `min_voxels` voxels is a limb the skeleton misses. Its tip is the piece's voxel farthest, along
// paths through the piece, from where the piece meets the covered solid, among the voxels at
// least half as deep as the piece's deepest (a snout, not a horn beside it); the shortest path
// through the solid from the tip to the nearest skeleton point becomes a branch. Returns the
// skeleton with the branches added (their points' radii from `squared_distance`).
CurveSkeleton restore_blunt_limbs(const CurveSkeleton& skeleton, const SolidVoxels& solid,
                                  const std::vector<std::uint32_t>& squared_distance,
                                  std::size_t min_voxels, int* restored = nullptr,
                                  const Progress& progress = {});

// `loops_to_keep` < 0: the genus is unknown.
CurveSkeleton close_spurious_loops(const CurveSkeleton& skeleton, int loops_to_keep,
                                   double loop_length, int* closed_loops = nullptr,
                                   const Progress& progress = {});

}  // namespace a3d
