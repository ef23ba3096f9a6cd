#include "skeleton/prune.h"

#include <algorithm>
#include <functional>
#include <glm/geometric.hpp>
#include <limits>
#include <queue>

namespace a3d {
namespace {

struct QueueEntry {
  double distance;
  int point;
  bool operator>(const QueueEntry& other) const {
    return distance > other.distance || (distance == other.distance && point > other.point);
  }
};

// Thesis step 5: the region point nearest the region's mean, the larger ball on a tie.
int region_centroid(const CurveSkeleton& skeleton, const std::vector<int>& region) {
  glm::dvec3 mean(0.0);
  for (const int p : region) mean += glm::dvec3(skeleton.points[p]);
  mean /= double(region.size());
  int best = region.front();
  double best_distance = std::numeric_limits<double>::max();
  for (const int p : region) {
    const double d = glm::distance(glm::dvec3(skeleton.points[p]), mean);
    if (d < best_distance - 1e-9 ||
        (d < best_distance + 1e-9 && skeleton.radius[p] > skeleton.radius[best])) {
      best = p;
      best_distance = d;
    }
  }
  return best;
}

// Whether the neighbours of `point` form one 26-connected group among themselves.
bool neighbours_stay_connected(const std::vector<glm::ivec3>& points, const VoxelAdjacency& adjacency,
                               const std::vector<char>& alive, int point) {
  std::vector<int> neighbours;
  for (const int* n = adjacency.begin(point); n != adjacency.end(point); ++n) {
    if (alive[*n]) neighbours.push_back(*n);
  }
  if (neighbours.size() < 2) return false;
  std::vector<char> reached(neighbours.size(), 0);
  std::vector<std::size_t> stack{0};
  reached[0] = 1;
  std::size_t reached_count = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < neighbours.size(); ++j) {
      if (reached[j]) continue;
      const glm::ivec3 d = glm::abs(points[neighbours[i]] - points[neighbours[j]]);
      if (d.x <= 1 && d.y <= 1 && d.z <= 1) {
        reached[j] = 1;
        ++reached_count;
        stack.push_back(j);
      }
    }
  }
  return reached_count == neighbours.size();
}

}  // namespace

CurveSkeleton remove_redundant_points(const CurveSkeleton& skeleton) {
  const VoxelAdjacency adjacency = voxel_adjacency(skeleton.points);
  std::vector<int> order(skeleton.points.size());
  for (int i = 0; i < int(order.size()); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return skeleton.radius[a] < skeleton.radius[b]; });
  std::vector<char> alive(skeleton.points.size(), 1);
  for (bool changed = true; changed;) {
    changed = false;
    for (const int p : order) {
      if (alive[p] && neighbours_stay_connected(skeleton.points, adjacency, alive, p)) {
        alive[p] = 0;
        changed = true;
      }
    }
  }
  return select_points(skeleton, alive);
}

CurveSkeleton prune_branched_regions(const CurveSkeleton& skeleton, BranchedRegionStats* stats) {
  const VoxelAdjacency adjacency = voxel_adjacency(skeleton.points);
  const std::vector<PointKind> kinds = classify_skeleton_points(adjacency);
  const int count = int(skeleton.points.size());
  std::vector<char> keep(static_cast<std::size_t>(count), 1);
  std::vector<int> region_of(static_cast<std::size_t>(count), -1);
  BranchedRegionStats result;

  // Scratch for Dijkstra, reset only where touched.
  std::vector<double> distance(static_cast<std::size_t>(count), std::numeric_limits<double>::infinity());
  std::vector<int> previous(static_cast<std::size_t>(count), -1);
  std::vector<char> on_path(static_cast<std::size_t>(count), 0);

  for (int seed = 0; seed < count; ++seed) {
    if (kinds[seed] != PointKind::kBranchedConnection || region_of[seed] >= 0) continue;
    // Step 3: the 26-connected branched region around the seed.
    std::vector<int> region{seed};
    region_of[seed] = result.branched_regions;
    for (std::size_t i = 0; i < region.size(); ++i) {
      for (const int* n = adjacency.begin(region[i]); n != adjacency.end(region[i]); ++n) {
        if (kinds[*n] == PointKind::kBranchedConnection && region_of[*n] < 0) {
          region_of[*n] = result.branched_regions;
          region.push_back(*n);
        }
      }
    }
    ++result.branched_regions;

    // Step 4: terminators, the end and middle points touching the region.
    std::vector<int> terminators;
    for (const int p : region) {
      for (const int* n = adjacency.begin(p); n != adjacency.end(p); ++n) {
        if ((kinds[*n] == PointKind::kEnd || kinds[*n] == PointKind::kMiddle) &&
            std::find(terminators.begin(), terminators.end(), *n) == terminators.end()) {
          terminators.push_back(*n);
        }
      }
    }

    // Steps 5-7: shortest paths from the centroid through region and terminators.
    const int centroid = region_centroid(skeleton, region);
    std::vector<int> touched;
    auto allowed = [&](int p) {
      return region_of[p] == region_of[seed] ||
             std::find(terminators.begin(), terminators.end(), p) != terminators.end();
    };
    std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>> queue;
    distance[centroid] = 0.0;
    touched.push_back(centroid);
    queue.push({0.0, centroid});
    while (!queue.empty()) {
      const QueueEntry entry = queue.top();
      queue.pop();
      if (entry.distance > distance[entry.point]) continue;
      // Terminators end paths: the region is left through them, not crossed.
      if (region_of[entry.point] != region_of[seed]) continue;
      for (const int* n = adjacency.begin(entry.point); n != adjacency.end(entry.point); ++n) {
        if (!allowed(*n)) continue;
        const double d = entry.distance + voxel_step_length(skeleton.points[entry.point], skeleton.points[*n]);
        if (d < distance[*n]) {
          if (std::isinf(distance[*n])) touched.push_back(*n);
          distance[*n] = d;
          previous[*n] = entry.point;
          queue.push({d, *n});
        }
      }
    }

    // Step 8: region points on no path go.
    on_path[centroid] = 1;
    for (const int t : terminators) {
      for (int p = t; p >= 0 && !on_path[p]; p = previous[p]) on_path[p] = 1;
    }
    for (const int p : region) {
      if (!on_path[p]) {
        keep[p] = 0;
        ++result.removed_points;
      }
    }
    for (const int p : touched) {
      distance[p] = std::numeric_limits<double>::infinity();
      previous[p] = -1;
      on_path[p] = 0;
    }
    on_path[centroid] = 0;
  }
  if (stats) *stats = result;
  return select_points(skeleton, keep);
}

CurveSkeleton remove_spurs(const CurveSkeleton& skeleton, double spur_length, int* removed_spurs) {
  CurveSkeleton current = skeleton;
  int removed = 0;
  for (;;) {
    const VoxelAdjacency adjacency = voxel_adjacency(current.points);
    const BranchGraph graph = trace_branches(current, adjacency);
    // The shortest spur relative to its junction's radius goes first; the rest wait for the
    // graph to be traced again, since removing one can merge the branches around it.
    int best_branch = -1;
    double best_ratio = spur_length;
    for (int b = 0; b < int(graph.branches.size()); ++b) {
      const SkeletonBranch& branch = graph.branches[b];
      const SkeletonNode& a = graph.nodes[branch.from];
      const SkeletonNode& c = graph.nodes[branch.to];
      const bool a_end = a.kind == SkeletonNode::Kind::kEnd, c_end = c.kind == SkeletonNode::Kind::kEnd;
      if (a_end == c_end) continue;  // a spur runs from an end to a junction
      const SkeletonNode& junction = a_end ? c : a;
      if (junction.kind != SkeletonNode::Kind::kJunction) continue;
      const double ratio = branch.length / std::max(junction.radius, 1e-12);
      if (ratio < best_ratio) {
        best_ratio = ratio;
        best_branch = b;
      }
    }
    if (best_branch < 0) break;
    const SkeletonBranch& spur = graph.branches[best_branch];
    std::vector<char> keep(current.points.size(), 1);
    for (const int p : spur.points) keep[p] = 0;
    const SkeletonNode& end = graph.nodes[graph.nodes[spur.from].kind == SkeletonNode::Kind::kEnd ? spur.from : spur.to];
    for (const int p : end.points) keep[p] = 0;
    current = remove_redundant_points(select_points(current, keep));
    ++removed;
  }
  if (removed_spurs) *removed_spurs = removed;
  return current;
}

CurveSkeleton remove_small_loops(const CurveSkeleton& skeleton, double loop_length, int* removed_loops) {
  CurveSkeleton current = skeleton;
  int removed = 0;
  for (;;) {
    const VoxelAdjacency adjacency = voxel_adjacency(current.points);
    const BranchGraph graph = trace_branches(current, adjacency);
    int victim = -1;
    double victim_score = std::numeric_limits<double>::max();
    auto consider = [&](int branch_id, double loop, double radius) {
      if (loop < loop_length * radius && loop < victim_score) {
        victim_score = loop;
        victim = branch_id;
      }
    };
    for (int b = 0; b < int(graph.branches.size()); ++b) {
      const SkeletonBranch& branch = graph.branches[b];
      const double radius = std::max(graph.nodes[branch.from].radius, graph.nodes[branch.to].radius);
      if (branch.from == branch.to) {
        if (graph.nodes[branch.from].kind != SkeletonNode::Kind::kLoop) consider(b, branch.length, radius);
        continue;
      }
      // Two branches joining the same pair of nodes close a loop; the longer one goes.
      for (int other = b + 1; other < int(graph.branches.size()); ++other) {
        const SkeletonBranch& twin = graph.branches[other];
        const bool same_ends = (twin.from == branch.from && twin.to == branch.to) ||
                               (twin.from == branch.to && twin.to == branch.from);
        if (!same_ends) continue;
        consider(branch.length >= twin.length ? b : other, branch.length + twin.length, radius);
      }
    }
    if (victim < 0) break;
    const SkeletonBranch& branch = graph.branches[victim];
    std::vector<char> keep(current.points.size(), 1);
    for (const int p : branch.points) keep[p] = 0;
    if (branch.points.empty()) break;  // two nodes touching directly: nothing to remove
    current = remove_redundant_points(select_points(current, keep));
    ++removed;
  }
  if (removed_loops) *removed_loops = removed;
  return current;
}

}  // namespace a3d
