// The structure of a one-voxel-thick curve skeleton: which voxels touch (26-adjacency), what
// kind of point each is (thesis definition 4), and the branches between end and junction
// points.
#pragma once

#include "skeleton/voxel_skeleton.h"

#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

// Compressed adjacency: the neighbours of point i are ids[offsets[i] .. offsets[i + 1]).
struct VoxelAdjacency {
  std::vector<int> offsets;
  std::vector<int> ids;
  int degree(int point) const { return offsets[point + 1] - offsets[point]; }
  const int* begin(int point) const { return ids.data() + offsets[point]; }
  const int* end(int point) const { return ids.data() + offsets[point + 1]; }
};

VoxelAdjacency voxel_adjacency(const std::vector<glm::ivec3>& points);

// Thesis definition 4, from the 26-neighbour degree.
enum class PointKind {
  kIsolated,            // degree 0
  kEnd,                 // degree 1
  kMiddle,              // degree 2
  kConnection,          // degree >= 3, every neighbour an end or middle point
  kBranchedConnection,  // degree >= 3, some neighbour neither
};

std::vector<PointKind> classify_skeleton_points(const VoxelAdjacency& adjacency);

// Length of the step between two 26-adjacent voxels, in voxels: 1, sqrt(2) or sqrt(3).
double voxel_step_length(const glm::ivec3& a, const glm::ivec3& b);

// The skeleton as a graph: nodes are end points and junctions (26-connected clusters of
// points of degree >= 3, merged), branches the chains of middle points between them. A
// closed loop with no node on it gets one node (kind kLoop) at its lowest grid index so it
// becomes a branch from that node to itself.
struct SkeletonNode {
  enum class Kind { kEnd, kJunction, kLoop, kIsolated } kind;
  std::vector<int> points;    // the skeleton points merged into this node
  glm::dvec3 position{0.0};   // world: the member point nearest the members' mean
  double radius = 0.0;        // largest member radius
  std::vector<int> branches;  // ids of branches that start or end here
};

struct SkeletonBranch {
  int from = -1;  // node ids
  int to = -1;
  std::vector<int> points;  // interior points in order from `from` to `to`
  double length = 0.0;      // world length node to node through the points
};

struct BranchGraph {
  std::vector<SkeletonNode> nodes;
  std::vector<SkeletonBranch> branches;
};

BranchGraph trace_branches(const CurveSkeleton& skeleton, const VoxelAdjacency& adjacency);

// The branch's polyline in world coordinates: from-node, interior points, to-node.
std::vector<glm::dvec3> branch_polyline(const CurveSkeleton& skeleton, const BranchGraph& graph,
                                        const SkeletonBranch& branch);
// Radii along the same polyline.
std::vector<double> branch_radii(const CurveSkeleton& skeleton, const BranchGraph& graph,
                                 const SkeletonBranch& branch);

// The skeleton restricted to the points whose keep flag is set.
CurveSkeleton select_points(const CurveSkeleton& skeleton, const std::vector<char>& keep);

}  // namespace a3d
