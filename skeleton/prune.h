// Pipeline stage 4: pruning the curve skeleton.
//
// prune_branched_regions is the thesis's method (section 3.2, figure 3.2): branched
// connection points are grouped into 26-connected branched regions; in each, Dijkstra
// shortest paths run from the region's centroid to its terminators (the end and middle
// points touching it), and region points on no path are removed. It thins the tangles
// where branches meet without cutting any branch.
//
// remove_spurs is the standard addition the thesis's figure 2.9 asks for: surface bumps leave
// short side branches; a branch that ends in an end point and is shorter than
// `spur_length` times the radius at its junction is removed, repeatedly, shortest first,
// never the last branch of a component. remove_small_loops drops the shorter of two branches
// that close a loop much smaller than the local radius (tunnels that self-intersections and
// near-contacts open), keeping real handles.
#pragma once

#include "skeleton/curve_graph.h"
#include "skeleton/voxel_skeleton.h"

namespace a3d {

struct BranchedRegionStats {
  int branched_regions = 0;
  int removed_points = 0;
};

CurveSkeleton prune_branched_regions(const CurveSkeleton& skeleton, BranchedRegionStats* stats = nullptr);

CurveSkeleton remove_spurs(const CurveSkeleton& skeleton, double spur_length, int* removed_spurs = nullptr);

// Removes points whose neighbours stay 26-connected without them (degree 2 or more, so never
// an end): the corners and knots that removing spurs and loops leaves at junctions. Thinner
// points go first, so what stays is the most central.
CurveSkeleton remove_redundant_points(const CurveSkeleton& skeleton);

// A loop is small when its length is under `loop_length` times the largest radius on it.
CurveSkeleton remove_small_loops(const CurveSkeleton& skeleton, double loop_length, int* removed_loops = nullptr);

}  // namespace a3d
