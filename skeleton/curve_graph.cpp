#include "skeleton/curve_graph.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <limits>
#include <vector>

namespace a3d {
namespace {

std::uint64_t voxel_key(const glm::ivec3& v) {
  // Grid coordinates are small and non-negative; 21 bits each leaves room for 2 million.
  return (std::uint64_t(std::uint32_t(v.x)) << 42) | (std::uint64_t(std::uint32_t(v.y)) << 21) |
         std::uint64_t(std::uint32_t(v.z));
}

bool is_node_point(const VoxelAdjacency& adjacency, int point) {
  return adjacency.degree(point) != 2;
}

}  // namespace

VoxelAdjacency voxel_adjacency(const std::vector<glm::ivec3>& points) {
  // A flat hash table (linear probing, at most half full): the 26 look-ups per point are
  // most of the work, and pruning builds the adjacency again on every round.
  int bits = 4;
  while ((std::size_t(1) << bits) < 2 * points.size()) ++bits;
  const std::size_t mask = (std::size_t(1) << bits) - 1;
  auto slot_of = [bits](std::uint64_t key) {
    return std::size_t((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
  };
  std::vector<std::uint64_t> keys(mask + 1);
  std::vector<int> id_of(mask + 1, -1);  // -1: empty slot
  for (int i = 0; i < int(points.size()); ++i) {
    const std::uint64_t key = voxel_key(points[std::size_t(i)]);
    std::size_t slot = slot_of(key);
    while (id_of[slot] >= 0 && keys[slot] != key) slot = (slot + 1) & mask;
    if (id_of[slot] >= 0) continue;  // a repeated point: the first one keeps the key
    keys[slot] = key;
    id_of[slot] = i;
  }
  auto find = [&](std::uint64_t key) {
    for (std::size_t slot = slot_of(key);; slot = (slot + 1) & mask) {
      if (id_of[slot] < 0) return -1;
      if (keys[slot] == key) return id_of[slot];
    }
  };

  VoxelAdjacency adjacency;
  adjacency.offsets.reserve(points.size() + 1);
  adjacency.offsets.push_back(0);
  for (const glm::ivec3& p : points) {
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const glm::ivec3 q = p + glm::ivec3(dx, dy, dz);
          if (q.x < 0 || q.y < 0 || q.z < 0) continue;
          if (const int id = find(voxel_key(q)); id >= 0) adjacency.ids.push_back(id);
        }
      }
    }
    adjacency.offsets.push_back(int(adjacency.ids.size()));
  }
  return adjacency;
}

std::vector<PointKind> classify_skeleton_points(const VoxelAdjacency& adjacency) {
  const int count = int(adjacency.offsets.size()) - 1;
  std::vector<PointKind> kinds(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const int degree = adjacency.degree(i);
    if (degree == 0) {
      kinds[i] = PointKind::kIsolated;
    } else if (degree == 1) {
      kinds[i] = PointKind::kEnd;
    } else if (degree == 2) {
      kinds[i] = PointKind::kMiddle;
    } else {
      const bool all_simple = std::all_of(adjacency.begin(i), adjacency.end(i),
                                          [&](int n) { return adjacency.degree(n) <= 2; });
      kinds[i] = all_simple ? PointKind::kConnection : PointKind::kBranchedConnection;
    }
  }
  return kinds;
}

double voxel_step_length(const glm::ivec3& a, const glm::ivec3& b) {
  const glm::ivec3 d = glm::abs(a - b);
  return std::sqrt(double(d.x + d.y + d.z));  // components are 0 or 1 for 26-neighbours
}

BranchGraph trace_branches(const CurveSkeleton& skeleton, const VoxelAdjacency& adjacency) {
  const int count = int(skeleton.points.size());
  BranchGraph graph;
  std::vector<int> node_of(static_cast<std::size_t>(count), -1);

  // Nodes: clusters of 26-adjacent node points (degree != 2).
  for (int seed = 0; seed < count; ++seed) {
    if (node_of[seed] >= 0 || !is_node_point(adjacency, seed)) continue;
    const int node_id = int(graph.nodes.size());
    SkeletonNode node;
    const int degree = adjacency.degree(seed);
    node.kind = degree == 0   ? SkeletonNode::Kind::kIsolated
                : degree == 1 ? SkeletonNode::Kind::kEnd
                              : SkeletonNode::Kind::kJunction;
    std::vector<int> stack{seed};
    node_of[seed] = node_id;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      node.points.push_back(p);
      if (adjacency.degree(p) == 1) continue;  // an end point is its own node
      for (const int* n = adjacency.begin(p); n != adjacency.end(p); ++n) {
        if (node_of[*n] < 0 && adjacency.degree(*n) >= 3) {
          node_of[*n] = node_id;
          stack.push_back(*n);
        }
      }
    }
    // Two adjacent end points, or an end point touching a junction, stay separate nodes.
    if (node.points.size() > 1) node.kind = SkeletonNode::Kind::kJunction;
    std::sort(node.points.begin(), node.points.end());
    graph.nodes.push_back(std::move(node));
  }

  std::vector<char> visited(static_cast<std::size_t>(count), 0);
  auto add_branch = [&](int from, int to, std::vector<int> interior) {
    SkeletonBranch branch{from, to, std::move(interior), 0.0};
    const int id = int(graph.branches.size());
    graph.nodes[from].branches.push_back(id);
    if (to != from)
      graph.nodes[to].branches.push_back(id);
    else
      graph.nodes[from].branches.push_back(id);  // a self-loop meets its node twice
    graph.branches.push_back(std::move(branch));
  };

  // Walks from a node point along middle points until another node point.
  auto walk = [&](int node_id, int start_point, int first) {
    std::vector<int> interior;
    int previous = start_point, current = first;
    while (node_of[current] < 0) {
      visited[current] = 1;
      interior.push_back(current);
      // A middle point has exactly two neighbours: where the walk came from, and onwards.
      const int* n = adjacency.begin(current);
      const int next = n[0] == previous ? n[1] : n[0];
      if (next != start_point && node_of[next] < 0 && visited[next]) break;  // closed on itself
      previous = current;
      current = next;
    }
    add_branch(node_id, node_of[current] >= 0 ? node_of[current] : node_id, std::move(interior));
  };

  for (int node_id = 0; node_id < int(graph.nodes.size()); ++node_id) {
    const std::vector<int> members = graph.nodes[node_id].points;
    for (const int p : members) {
      for (const int* n = adjacency.begin(p); n != adjacency.end(p); ++n) {
        if (node_of[*n] == node_id) continue;
        if (node_of[*n] >= 0) {
          // Two nodes touching directly: one branch with no interior, added from the lower id.
          if (node_of[*n] > node_id) {
            bool exists = false;
            for (const int b : graph.nodes[node_id].branches) {
              const auto& br = graph.branches[b];
              exists |= br.points.empty() && (br.to == node_of[*n] || br.from == node_of[*n]);
            }
            if (!exists) add_branch(node_id, node_of[*n], {});
          }
        } else if (!visited[*n]) {
          walk(node_id, p, *n);
        }
      }
    }
  }

  // Closed loops made only of middle points.
  for (int seed = 0; seed < count; ++seed) {
    if (visited[seed] || node_of[seed] >= 0) continue;
    const int node_id = int(graph.nodes.size());
    graph.nodes.push_back({SkeletonNode::Kind::kLoop, {seed}, {}, 0.0, {}});
    node_of[seed] = node_id;
    visited[seed] = 1;
    walk(node_id, seed, *adjacency.begin(seed));
  }

  for (SkeletonNode& node : graph.nodes) {
    glm::dvec3 mean(0.0);
    for (const int p : node.points) mean += skeleton.grid.center_world(skeleton.points[p]);
    mean /= double(node.points.size());
    double best = std::numeric_limits<double>::max();
    for (const int p : node.points) {
      const glm::dvec3 position = skeleton.grid.center_world(skeleton.points[p]);
      const double d = glm::distance(position, mean);
      // Nearest the mean; on a tie the larger ball, the more central point (thesis step 5).
      if (d < best - 1e-12 || (d < best + 1e-12 && skeleton.radius[p] > node.radius)) {
        best = d;
        node.position = position;
      }
      node.radius = std::max(node.radius, double(skeleton.radius[p]));
    }
  }
  for (SkeletonBranch& branch : graph.branches) {
    const auto polyline = branch_polyline(skeleton, graph, branch);
    for (std::size_t i = 1; i < polyline.size(); ++i)
      branch.length += glm::distance(polyline[i - 1], polyline[i]);
  }
  return graph;
}

std::vector<glm::dvec3> branch_polyline(const CurveSkeleton& skeleton, const BranchGraph& graph,
                                        const SkeletonBranch& branch) {
  std::vector<glm::dvec3> polyline;
  polyline.reserve(branch.points.size() + 2);
  polyline.push_back(graph.nodes[branch.from].position);
  for (const int p : branch.points)
    polyline.push_back(skeleton.grid.center_world(skeleton.points[p]));
  polyline.push_back(graph.nodes[branch.to].position);
  return polyline;
}

std::vector<double> branch_radii(const CurveSkeleton& skeleton, const BranchGraph& graph,
                                 const SkeletonBranch& branch) {
  std::vector<double> radii;
  radii.reserve(branch.points.size() + 2);
  radii.push_back(graph.nodes[branch.from].radius);
  for (const int p : branch.points) radii.push_back(skeleton.radius[p]);
  radii.push_back(graph.nodes[branch.to].radius);
  return radii;
}

CurveSkeleton select_points(const CurveSkeleton& skeleton, const std::vector<char>& keep) {
  CurveSkeleton result{skeleton.grid, {}, {}};
  for (std::size_t i = 0; i < skeleton.points.size(); ++i) {
    if (!keep[i]) continue;
    result.points.push_back(skeleton.points[i]);
    result.radius.push_back(skeleton.radius[i]);
  }
  return result;
}

}  // namespace a3d
