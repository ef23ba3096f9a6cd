#include "skeleton/prune.h"

#include "engine/error.h"

#include "engine/union_find.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>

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
bool neighbours_stay_connected(const std::vector<glm::ivec3>& points,
                               const VoxelAdjacency& adjacency, const std::vector<char>& alive,
                               int point) {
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
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return skeleton.radius[a] < skeleton.radius[b]; });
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
  std::vector<double> distance(static_cast<std::size_t>(count),
                               std::numeric_limits<double>::infinity());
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
        const double d =
            entry.distance + voxel_step_length(skeleton.points[entry.point], skeleton.points[*n]);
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

double swept_volume(const std::vector<glm::dvec3>& polyline, const std::vector<double>& radii) {
  double volume = 0.0;
  for (std::size_t i = 1; i < polyline.size(); ++i) {
    const double r = 0.5 * (radii[i - 1] + radii[i]);
    volume += 3.14159265358979323846 * r * r * glm::distance(polyline[i - 1], polyline[i]);
  }
  return volume;
}

CurveSkeleton remove_spurs(const CurveSkeleton& skeleton, double spur_length, double min_volume,
                           int* removed_spurs, const Progress& progress) {
  CurveSkeleton current = skeleton;
  int removed = 0;
  for (;;) {
    progress.check();
    const VoxelAdjacency adjacency = voxel_adjacency(current.points);
    const BranchGraph graph = trace_branches(current, adjacency);
    // The shortest spur relative to its junction's radius goes first; the rest wait for the
    // graph to be traced again, since removing one can merge the branches around it.
    int best_branch = -1;
    double best_score = std::numeric_limits<double>::infinity();
    // Per branch: its end node, or -1 when it does not run from a junction to an end.
    std::vector<int> tip_of(graph.branches.size(), -1);
    for (int b = 0; b < int(graph.branches.size()); ++b) {
      const SkeletonBranch& branch = graph.branches[b];
      const bool a_end = graph.nodes[branch.from].kind == SkeletonNode::Kind::kEnd;
      const bool c_end = graph.nodes[branch.to].kind == SkeletonNode::Kind::kEnd;
      const int junction = a_end ? branch.to : branch.from;
      if (a_end != c_end && graph.nodes[junction].kind == SkeletonNode::Kind::kJunction)
        tip_of[b] = a_end ? branch.from : branch.to;
    }
    for (int b = 0; b < int(graph.branches.size()); ++b) {
      if (tip_of[b] < 0) continue;
      const SkeletonBranch& branch = graph.branches[b];
      const SkeletonNode& junction =
          graph.nodes[tip_of[b] == branch.from ? branch.to : branch.from];
      const double ratio = branch.length / std::max(junction.radius, 1e-12);
      const double volume = swept_volume(branch_polyline(current, graph, branch),
                                         branch_radii(current, graph, branch));
      // A limb that forks at its tip (a head thinned into two crowns) is one limb: of two tips
      // from one junction closer to each other than the junction's radius, the shorter goes.
      bool twin = false;
      for (int other = 0; other < int(graph.branches.size()); ++other) {
        if (other == b || tip_of[other] < 0) continue;
        const SkeletonBranch& o = graph.branches[other];
        const SkeletonNode& other_junction = graph.nodes[tip_of[other] == o.from ? o.to : o.from];
        twin |=
            glm::distance(graph.nodes[tip_of[other]].position, graph.nodes[tip_of[b]].position) <
                std::max(junction.radius, other_junction.radius) &&
            (o.length > branch.length || (o.length == branch.length && other < b));
      }
      // Short spurs first (by how short), then twins, then small limbs (by how small).
      const double score = ratio < spur_length   ? ratio / spur_length - 1.0
                           : twin                ? 0.0
                           : volume < min_volume ? volume / min_volume
                                                 : 2.0;
      if (score < 1.0 && score < best_score) {
        best_score = score;
        best_branch = b;
      }
    }
    if (best_branch < 0) break;
    const SkeletonBranch& spur = graph.branches[best_branch];

    std::vector<char> keep(current.points.size(), 1);
    for (const int p : spur.points) keep[p] = 0;
    const SkeletonNode& end =
        graph.nodes[graph.nodes[spur.from].kind == SkeletonNode::Kind::kEnd ? spur.from : spur.to];
    for (const int p : end.points) keep[p] = 0;
    current = remove_redundant_points(select_points(current, keep));
    ++removed;
  }
  if (removed_spurs) *removed_spurs = removed;
  return current;
}

int count_loops(const BranchGraph& graph) {
  UnionFind components(graph.nodes.size());
  int merged = 0;
  for (const SkeletonBranch& branch : graph.branches)
    merged += components.unite(std::uint32_t(branch.from), std::uint32_t(branch.to));
  const int component_count = int(graph.nodes.size()) - merged;
  return int(graph.branches.size()) - int(graph.nodes.size()) + component_count;
}

namespace {

struct Cycle {
  double length = 0.0;
  double radius = 0.0;        // largest node radius on it
  std::vector<int> branches;  // branch ids around it
};

// The shortest cycle through `through`: the branch plus the shortest path back between its
// ends that does not use it.
std::optional<Cycle> shortest_cycle_through(const BranchGraph& graph, int through) {
  const SkeletonBranch& closing = graph.branches[through];
  Cycle cycle;
  if (closing.from == closing.to) {
    cycle.length = closing.length;
    cycle.radius = graph.nodes[closing.from].radius;
    cycle.branches = {through};
    return cycle;
  }
  std::vector<double> distance(graph.nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<int> via(graph.nodes.size(), -1);
  std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>> queue;
  distance[closing.from] = 0.0;
  queue.push({0.0, closing.from});
  while (!queue.empty()) {
    const QueueEntry entry = queue.top();
    queue.pop();
    if (entry.distance > distance[entry.point]) continue;
    if (entry.point == closing.to) break;
    for (const int b : graph.nodes[entry.point].branches) {
      if (b == through) continue;
      const SkeletonBranch& branch = graph.branches[b];
      const int next = branch.from == entry.point ? branch.to : branch.from;
      const double d = entry.distance + branch.length;
      if (d < distance[next]) {
        distance[next] = d;
        via[next] = b;
        queue.push({d, next});
      }
    }
  }
  if (!std::isfinite(distance[closing.to])) return std::nullopt;
  cycle.length = closing.length + distance[closing.to];
  cycle.branches = {through};
  cycle.radius = std::max(graph.nodes[closing.from].radius, graph.nodes[closing.to].radius);
  for (int node = closing.to; node != closing.from;) {
    const SkeletonBranch& branch = graph.branches[via[node]];
    cycle.branches.push_back(via[node]);
    node = branch.from == node ? branch.to : branch.from;
    cycle.radius = std::max(cycle.radius, graph.nodes[node].radius);
  }
  return cycle;
}

double mean_radius(const CurveSkeleton& skeleton, const SkeletonBranch& branch) {
  if (branch.points.empty()) return std::numeric_limits<double>::infinity();  // nothing to remove
  double sum = 0.0;
  for (const int p : branch.points) sum += skeleton.radius[p];
  return sum / double(branch.points.size());
}

}  // namespace

CurveSkeleton close_spurious_loops(const CurveSkeleton& skeleton, int loops_to_keep,
                                   double loop_length, int* closed_loops,
                                   const Progress& progress) {
  CurveSkeleton current = skeleton;
  int closed = 0;
  for (;;) {
    progress.check();
    const BranchGraph graph = trace_branches(current, voxel_adjacency(current.points));
    const bool too_many = loops_to_keep >= 0 && count_loops(graph) > loops_to_keep;
    // The smallest loop, relative to its thickness, is the likeliest tunnel.
    std::optional<Cycle> smallest;
    double smallest_ratio = std::numeric_limits<double>::infinity();
    for (int b = 0; b < int(graph.branches.size()); ++b) {
      const std::optional<Cycle> cycle = shortest_cycle_through(graph, b);
      if (!cycle) continue;
      const double ratio = cycle->length / std::max(cycle->radius, 1e-12);
      if (ratio < smallest_ratio) {
        smallest_ratio = ratio;
        smallest = cycle;
      }
    }
    if (!smallest || !(too_many || (loops_to_keep < 0 && smallest_ratio < loop_length))) break;
    // Open it at its thinnest branch.
    int thinnest = -1;
    double thinnest_radius = std::numeric_limits<double>::infinity();
    for (const int b : smallest->branches) {
      const double r = mean_radius(current, graph.branches[b]);
      if (r < thinnest_radius) {
        thinnest_radius = r;
        thinnest = b;
      }
    }
    if (thinnest < 0 || !std::isfinite(thinnest_radius))
      break;  // only touching nodes: nothing to open
    std::vector<char> keep(current.points.size(), 1);
    for (const int p : graph.branches[thinnest].points) keep[p] = 0;
    current = remove_redundant_points(select_points(current, keep));
    ++closed;
  }
  if (closed_loops) *closed_loops = closed;
  return current;
}

CurveSkeleton restore_blunt_limbs(const CurveSkeleton& skeleton, const SolidVoxels& solid,
                                  const std::vector<std::uint32_t>& squared_distance,
                                  std::size_t min_voxels, int* restored, const Progress& progress) {
  if (restored) *restored = 0;
  const VoxelGrid& grid = solid.grid;
  if (skeleton.points.empty() || solid.inside_count == 0) return skeleton;
  const std::array<std::ptrdiff_t, 26> step = neighbour_steps(grid.size);
  // Only solid voxels and skeleton points are ever asked about; where none lies on the grid's faces
  // (a grid made with padding, as the rig's is), every one is interior, with no coordinates to work
  // out.
  bool solid_on_faces = false;
  for (int z = 0; z < grid.size.z && !solid_on_faces; ++z)
    for (int y = 0; y < grid.size.y && !solid_on_faces; ++y) {
      const std::uint8_t* row = solid.inside.data() + grid.index({0, y, z});
      const bool face_row = z == 0 || y == 0 || z + 1 == grid.size.z || y + 1 == grid.size.y;
      solid_on_faces = face_row ? std::find(row, row + grid.size.x, 1) != row + grid.size.x
                                : row[0] || row[grid.size.x - 1];
    }
  for (const glm::ivec3& p : skeleton.points)
    solid_on_faces |=
        glm::any(glm::equal(p, glm::ivec3(0))) || glm::any(glm::equal(p + 1, grid.size));
  auto interior = [&](std::size_t i) {
    if (!solid_on_faces) return true;
    const glm::ivec3 c = grid.coordinates(i);
    return c.x > 0 && c.y > 0 && c.z > 0 && c.x + 1 < grid.size.x && c.y + 1 < grid.size.y &&
           c.z + 1 < grid.size.z;
  };
  // 0 outside, 1 covered by a ball, 2 uncovered, 3 a skeleton point.
  std::vector<std::uint8_t> state(solid.inside.size());
  for (std::size_t i = 0; i < state.size(); ++i) state[i] = std::uint8_t(solid.inside[i] << 1);
  // Each ball is stamped a row at a time: the row's span of the sphere, clipped to the grid.
  // Largest first, and a ball inside one already stamped is skipped: along a limb each ball
  // lies almost wholly in its neighbour's, and stamping them all was most of this stage.
  std::vector<std::pair<double, std::size_t>> balls;  // (radius, point), largest first
  balls.reserve(skeleton.points.size());
  for (std::size_t i = 0; i < skeleton.points.size(); ++i)
    balls.push_back({std::sqrt(double(squared_distance[grid.index(skeleton.points[i])])) + 1.0, i});
  std::sort(balls.begin(), balls.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<std::pair<double, glm::dvec3>> stamped;
  for (const auto& [r, i] : balls) {
    const glm::ivec3& p = skeleton.points[i];
    const glm::dvec3 centre(p);
    bool inside_another = false;
    for (const auto& [big, at] : stamped)
      if (glm::distance(centre, at) + r <= big) {
        inside_another = true;
        break;
      }
    if (inside_another) continue;
    stamped.push_back({r, centre});
    const int reach = int(std::floor(r));
    for (int dz = -reach; dz <= reach; ++dz) {
      const int z = p.z + dz;
      if (z < 0 || z >= grid.size.z) continue;
      for (int dy = -reach; dy <= reach; ++dy) {
        const int y = p.y + dy;
        const double left = r * r - double(dy * dy + dz * dz);
        if (y < 0 || y >= grid.size.y || left < 0.0) continue;
        const int half = int(std::floor(std::sqrt(left)));
        const int x0 = std::max(0, p.x - half), x1 = std::min(grid.size.x - 1, p.x + half);
        std::uint8_t* row = state.data() + grid.index({0, y, z});
        for (int x = x0; x <= x1; ++x) row[x] = row[x] == 2 ? 1 : row[x];
      }
    }
  }
  progress.check();
  for (const glm::ivec3& p : skeleton.points) state[grid.index(p)] = 3;

  CurveSkeleton result = skeleton;
  std::vector<std::size_t> members;
  // Per piece: voxel -> its index in `members` (none elsewhere) while its paths are counted,
  // then the path out through each voxel reached (kNone where not reached); all kNone again
  // before each use, through `members` and `reached_voxels`. One array for both, made only for the
  // first piece large enough to count: most solids have none, and a fresh array the size of the
  // grid was most of this stage's time (its pages are touched for the first time).
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  if (grid.count() >= kNone)
    throw Error(ErrorKind::kBadInput, "restore_blunt_limbs: voxel grid too large");
  std::vector<std::uint32_t> scratch;
  std::vector<std::size_t> queue, reached_voxels;
  auto reach_from = [&](std::size_t voxel, std::size_t previous) {
    scratch[voxel] = std::uint32_t(previous);
    reached_voxels.push_back(voxel);
  };
  // 4 marks an uncovered voxel already given to a piece.
  for (std::size_t start = 0; start < grid.count(); ++start) {
    if (state[start] != 2) continue;
    // The piece, and where it meets the covered solid.
    members.assign(1, start);
    state[start] = 4;
    std::vector<std::size_t> border;
    for (std::size_t head = 0; head < members.size(); ++head) {
      const std::size_t u = members[head];
      if (!interior(u)) continue;
      bool touches = false;
      for (std::ptrdiff_t s : step) {
        const std::size_t w = std::size_t(std::ptrdiff_t(u) + s);
        if (state[w] == 1 || state[w] == 3) touches = true;
        if (state[w] == 2) {
          state[w] = 4;
          members.push_back(w);
        }
      }
      if (touches) border.push_back(u);
    }
    progress.check();
    if (members.size() < min_voxels || border.empty()) continue;
    // Paths through the piece from where it meets the rest; its tip is the farthest deep voxel.
    if (scratch.empty()) scratch.assign(grid.count(), kNone);
    for (std::size_t v : reached_voxels) scratch[v] = kNone;  // the last piece's paths
    reached_voxels.clear();
    std::vector<std::uint32_t>& local = scratch;
    std::vector<int> hops(members.size(), -1);
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < members.size(); ++k) local[members[k]] = std::uint32_t(k);
    for (std::size_t b : border) {
      hops[local[b]] = 0;
      order.push_back(b);
    }
    for (std::size_t head = 0; head < order.size(); ++head) {
      const std::size_t u = order[head];
      if (!interior(u)) continue;
      for (std::ptrdiff_t s : step) {
        const std::size_t w = std::size_t(std::ptrdiff_t(u) + s);
        const std::uint32_t k = local[w];
        if (k == kNone || hops[k] >= 0) continue;
        hops[k] = hops[local[u]] + 1;
        order.push_back(w);
      }
    }
    std::uint32_t deepest = 0;
    for (std::size_t v : members) deepest = std::max(deepest, squared_distance[v]);
    std::size_t tip = members.front();
    int farthest = -1;
    for (std::size_t k = 0; k < members.size(); ++k)
      if (4 * std::uint64_t(squared_distance[members[k]]) >= std::uint64_t(deepest) &&
          hops[k] > farthest) {
        farthest = hops[k];
        tip = members[k];
      }
    // The shortest path through the solid from the tip to the skeleton, deep voxels preferred
    // on a tie (breadth first, the deeper neighbour taken first).
    for (std::size_t v : members) local[v] = kNone;
    std::vector<std::uint32_t>& from = scratch;
    queue.assign(1, tip);
    reach_from(tip, tip);
    std::size_t reached = grid.count();
    for (std::size_t head = 0; head < queue.size() && reached == grid.count(); ++head) {
      const std::size_t u = queue[head];
      if (!interior(u)) continue;
      std::array<std::size_t, 26> next{};
      int count = 0;
      for (std::ptrdiff_t s : step) {
        const std::size_t w = std::size_t(std::ptrdiff_t(u) + s);
        if (state[w] == 0 || from[w] != kNone) continue;
        next[std::size_t(count++)] = w;
      }
      std::sort(next.begin(), next.begin() + count, [&](std::size_t a, std::size_t b) {
        return squared_distance[a] != squared_distance[b]
                   ? squared_distance[a] > squared_distance[b]
                   : a < b;
      });
      for (int k = 0; k < count; ++k) {
        reach_from(next[std::size_t(k)], u);
        if (state[next[std::size_t(k)]] == 3) {
          reached = next[std::size_t(k)];
          break;
        }
        queue.push_back(next[std::size_t(k)]);
      }
    }
    if (reached == grid.count()) continue;
    // A piece beyond a branch's tip extends that branch to the extremity (the tip of a neck
    // into the head it ends in) and needs only some depth; one beside a branch's middle makes
    // a new limb, and must be a limb's worth: large, and deeper than it is thick.
    int skeleton_neighbours = 0;
    if (interior(reached))
      for (std::ptrdiff_t s : step)
        skeleton_neighbours += state[std::size_t(std::ptrdiff_t(reached) + s)] == 3;
    const bool extends_tip = skeleton_neighbours <= 1;
    const bool deep = double(farthest) >= std::sqrt(double(deepest));
    if (farthest < 2 || (!extends_tip && (members.size() < 3 * min_voxels || !deep))) continue;
    for (std::size_t v = from[reached];; v = from[v]) {
      if (state[v] != 3) {
        state[v] = 3;
        result.points.push_back(grid.coordinates(v));
        result.radius.push_back(float(std::sqrt(double(squared_distance[v])) * grid.voxel_size));
      }
      if (from[v] == v) break;
    }
    if (restored) ++*restored;
  }
  // Points stay sorted by grid index, as every stage expects.
  std::vector<std::size_t> sort_order(result.points.size());
  for (std::size_t i = 0; i < sort_order.size(); ++i) sort_order[i] = i;
  std::sort(sort_order.begin(), sort_order.end(), [&](std::size_t a, std::size_t b) {
    return grid.index(result.points[a]) < grid.index(result.points[b]);
  });
  CurveSkeleton sorted{grid, {}, {}};
  for (std::size_t i : sort_order) {
    sorted.points.push_back(result.points[i]);
    sorted.radius.push_back(result.radius[i]);
  }
  return remove_redundant_points(sorted);
}

}  // namespace a3d
