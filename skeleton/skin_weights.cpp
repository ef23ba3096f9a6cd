#include "skeleton/skin_weights.h"

#include "engine/error.h"

#include "engine/mesh_queries.h"

#include "skeleton/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace a3d {
namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();
constexpr int kCandidates = 6;  // nearest influences kept per voxel: four, one to fade, a spare

struct Bone {
  glm::dvec3 head, tail;  // in voxel coordinates
  int influence;
};

struct Candidate {
  float distance = kFar;
  int influence = -1;
};

// A voxel's nearest influences, ascending by distance.
using CandidateList = std::array<Candidate, kCandidates>;

void insert_candidate(CandidateList& list, int influence, float distance) {
  for (std::size_t k = 0; k < list.size(); ++k)
    if (list[k].influence == influence) {
      if (distance >= list[k].distance) return;
      // Re-inserted below at its new place, which can only be nearer the front.
      for (std::size_t j = k; j + 1 < list.size(); ++j) list[j] = list[j + 1];
      list.back() = Candidate{};
      break;
    }
  if (distance >= list.back().distance) return;
  std::size_t k = list.size() - 1;
  for (; k > 0 && list[k - 1].distance > distance; --k) list[k] = list[k - 1];
  list[k] = {distance, influence};
}

// The inside voxels as a graph: compact numbering, and the 26 neighbour steps. The grid's
// padding keeps inside voxels off its border, so neighbours never wrap.
struct InsideVoxels {
  std::vector<int> compact;             // per grid voxel: its number, or -1 outside
  std::vector<std::size_t> grid_index;  // per number
  std::array<std::ptrdiff_t, 26> step{};
  std::array<float, 26> length{};
};

InsideVoxels number_inside_voxels(const VoxelGrid& grid, const std::vector<std::uint8_t>& inside) {
  InsideVoxels voxels;
  voxels.compact.assign(grid.count(), -1);
  for (std::size_t i = 0; i < inside.size(); ++i) {
    if (!inside[i]) continue;
    const glm::ivec3 c = grid.coordinates(i);
    if (c.x == 0 || c.y == 0 || c.z == 0 || c.x + 1 == grid.size.x || c.y + 1 == grid.size.y ||
        c.z + 1 == grid.size.z)
      continue;  // never with make_voxel_grid's padding; kept out so neighbours stay in range
    voxels.compact[i] = int(voxels.grid_index.size());
    voxels.grid_index.push_back(i);
  }
  int k = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        voxels.step[std::size_t(k)] =
            (std::ptrdiff_t(dz) * grid.size.y + dy) * std::ptrdiff_t(grid.size.x) + dx;
        voxels.length[std::size_t(k)] = std::sqrt(float(dx * dx + dy * dy + dz * dz));
        ++k;
      }
  return voxels;
}

struct Seed {
  int voxel;
  float distance;
};

// Voxels along a bone (samples a quarter voxel apart), each at its distance from the bone;
// a bone that misses every inside voxel is seeded at the inside voxel nearest its middle.
std::vector<Seed> bone_seeds(const Bone& bone, const VoxelGrid& grid, const InsideVoxels& voxels) {
  std::vector<Seed> seeds;
  auto voxel_at = [&](const glm::ivec3& c) {
    return grid.contains(c) ? voxels.compact[grid.index(c)] : -1;
  };
  const double length = glm::length(bone.tail - bone.head);
  const int samples = std::max(1, int(std::ceil(length * 4.0)));
  for (int s = 0; s <= samples; ++s) {
    const glm::dvec3 p = bone.head + (bone.tail - bone.head) * (double(s) / samples);
    glm::ivec3 c(glm::round(p));
    int v = voxel_at(c);
    // A bone placed in another grid (the skeleton's, coarser) can run a hair outside a thin
    // limb of this one: the nearest inside neighbour still holds the bone there.
    if (v < 0) {
      double nearest = INFINITY;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const glm::ivec3 n = c + glm::ivec3(dx, dy, dz);
            const int w = voxel_at(n);
            const double d = glm::length(glm::dvec3(n) - p);
            if (w >= 0 && d < nearest) {
              nearest = d;
              v = w;
              c = n;
            }
          }
    }
    if (v >= 0)
      seeds.push_back({v, float(distance_to_segment(glm::dvec3(c), bone.head, bone.tail))});
  }
  if (!seeds.empty()) return seeds;
  const glm::dvec3 middle = 0.5 * (bone.head + bone.tail);
  const glm::ivec3 centre(glm::round(middle));
  for (int radius = 1; radius <= 4 && seeds.empty(); ++radius) {
    double best = INFINITY;
    for (int dz = -radius; dz <= radius; ++dz)
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const glm::ivec3 c = centre + glm::ivec3(dx, dy, dz);
          const int v = voxel_at(c);
          const double d = glm::length(glm::dvec3(c) - middle);
          if (v >= 0 && d < best) {
            best = d;
            seeds.assign(1, {v, float(distance_to_segment(glm::dvec3(c), bone.head, bone.tail))});
          }
        }
  }
  return seeds;
}

// Dial's bucket queue for a search whose keys never fall behind the last popped one and whose
// pushes reach at most `span` past it: keys are binned in buckets of `width` in a ring, and a
// pop takes any entry of the lowest non-empty bucket, in constant time (a binary heap spent
// most of the weights' time). Inside a bucket the order is arbitrary, so a voxel can be
// settled up to `width` too far before a nearer path arrives; it is then settled again, and
// every settle callback keeps the smaller distance. A sixty-fourth of a voxel changes no weight
// that matters ((d1 / d)^4 moves by under a percent at 25 voxels, the least d1 can be here).
class BucketQueue {
 public:
  BucketQueue(double width, double span)
      : inverse_width_(1.0 / width), buckets_(std::size_t(std::ceil(span * inverse_width_)) + 2) {}
  bool empty() const { return size_ == 0; }
  void push(float key, int value) {
    const std::size_t bucket = std::size_t(double(key) * inverse_width_);
    if (size_ == 0 || bucket < current_) current_ = bucket;
    buckets_[bucket % buckets_.size()].push_back({key, value});
    ++size_;
  }
  std::pair<float, int> pop() {
    for (;;) {
      auto& bucket = buckets_[current_ % buckets_.size()];
      if (!bucket.empty()) {
        const auto entry = bucket.back();
        bucket.pop_back();
        --size_;
        return entry;
      }
      ++current_;
    }
  }

 private:
  double inverse_width_;
  std::vector<std::vector<std::pair<float, int>>> buckets_;
  std::size_t current_ = 0, size_ = 0;
};

constexpr double kBucketWidth = 1.0 / 64.0;

// Dijkstra from `seeds` over the inside voxels. With `cutoff`, a voxel is entered only at a
// distance within its cutoff; every voxel reached is reported to `settle` at its final
// distance (and possibly before, at one up to kBucketWidth longer). `best` is scratch (all
// kFar on entry and on return).
template <class Settle>
void voxel_dijkstra(const InsideVoxels& voxels, const std::vector<Seed>& seeds,
                    const std::vector<float>* cutoff, std::vector<float>& best,
                    std::vector<int>& touched, const Progress& progress, Settle&& settle) {
  // Seeds lie within a few voxels of their bone; every step adds at most sqrt 3.
  float lowest_seed = kFar, highest_seed = 0.0f;
  for (const Seed& seed : seeds) {
    lowest_seed = std::min(lowest_seed, seed.distance);
    highest_seed = std::max(highest_seed, seed.distance);
  }
  BucketQueue queue(kBucketWidth, double(highest_seed - std::min(lowest_seed, highest_seed)) + 2.0);
  touched.clear();
  auto relax = [&](int v, float d) {
    if (!(d < best[std::size_t(v)])) return;
    if (cutoff && d > (*cutoff)[std::size_t(v)]) return;
    if (best[std::size_t(v)] == kFar) touched.push_back(v);
    best[std::size_t(v)] = d;
    queue.push(d, v);
  };
  for (const Seed& seed : seeds) relax(seed.voxel, seed.distance);
  std::size_t pops = 0;
  while (!queue.empty()) {
    const auto [d, v] = queue.pop();
    if (++pops % 16384 == 0) progress.check();
    if (d > best[std::size_t(v)]) continue;
    settle(v, d);
    const std::size_t g = voxels.grid_index[std::size_t(v)];
    for (std::size_t k = 0; k < 26; ++k) {
      const int n = voxels.compact[std::size_t(std::ptrdiff_t(g) + voxels.step[k])];
      if (n >= 0) relax(n, d + voxels.length[k]);
    }
  }
  for (int v : touched) best[std::size_t(v)] = kFar;
}

// Unique mesh edges (a < b), sorted. The edges are grouped by their lower vertex (a counting
// sort) and only each vertex's few upper ends sorted: on a 1.3M-triangle mesh, sorting all
// 3.9M pairs at once was the larger cost.
std::vector<std::pair<int, int>> mesh_edges(const RawMesh& mesh) {
  const std::size_t vertex_count = mesh.positions.size();
  std::vector<std::uint32_t> start(vertex_count + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      if (a != b) ++start[std::size_t(std::min(a, b)) + 1];
    }
  for (std::size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<int> upper(start[vertex_count]);
  {
    std::vector<std::uint32_t> cursor(start.begin(), start.end() - 1);
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
        if (a != b) upper[cursor[std::size_t(std::min(a, b))]++] = std::max(a, b);
      }
  }
  std::vector<std::pair<int, int>> edges;
  edges.reserve(upper.size() / 2 + 1);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const auto first = upper.begin() + std::ptrdiff_t(start[v]);
    const auto last = upper.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) edges.push_back({int(v), *it});
  }
  return edges;
}

// Each vertex's neighbours along the edges: those of vertex v are
// vertices[offsets[v] .. offsets[v + 1]).
struct VertexNeighbours {
  std::vector<std::size_t> offsets;
  std::vector<int> vertices;
};

VertexNeighbours vertex_neighbours(const std::vector<std::pair<int, int>>& edges,
                                   std::size_t vertex_count) {
  VertexNeighbours out;
  out.offsets.assign(vertex_count + 1, 0);
  for (const auto& [a, b] : edges) {
    ++out.offsets[std::size_t(a) + 1];
    ++out.offsets[std::size_t(b) + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) out.offsets[v + 1] += out.offsets[v];
  out.vertices.resize(out.offsets.back());
  std::vector<std::size_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (const auto& [a, b] : edges) {
    out.vertices[fill[std::size_t(a)]++] = b;
    out.vertices[fill[std::size_t(b)]++] = a;
  }
  return out;
}

double edge_smoothness(const std::vector<std::pair<int, int>>& edges, const SkinWeights& weights) {
  if (edges.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [a, b] : edges) {
    const VertexInfluences& x = weights.vertices[std::size_t(a)];
    const VertexInfluences& y = weights.vertices[std::size_t(b)];
    double energy = 0.0;
    for (int i = 0; i < x.count(); ++i) {
      double other = 0.0;
      for (int j = 0; j < y.count(); ++j)
        if (y.joint[std::size_t(j)] == x.joint[std::size_t(i)]) other = y.weight[std::size_t(j)];
      energy += std::pow(double(x.weight[std::size_t(i)]) - other, 2.0);
    }
    for (int j = 0; j < y.count(); ++j) {
      bool shared = false;
      for (int i = 0; i < x.count(); ++i)
        shared |= x.joint[std::size_t(i)] == y.joint[std::size_t(j)];
      if (!shared) energy += std::pow(double(y.weight[std::size_t(j)]), 2.0);
    }
    sum += energy;
  }
  return sum / double(edges.size());
}

// A vertex's candidate influences with their distances (voxel units), nearest first.
struct VertexCandidates {
  std::array<int, kCandidates> influence{};
  std::array<double, kCandidates> distance{};
  // The straight line to the influence's nearest bone, and how local its path is (locality).
  std::array<double, kCandidates> straight{};
  std::array<double, kCandidates> local{1, 1, 1, 1, 1, 1};
  int count = 0;
};

// A path through the inside up to 1.5 times the straight line (plus a voxel) is the body's own
// way to the bone: fully local. From there it fades to nothing at twice the straight line plus
// two voxels, where the straight way leaves the body (a leg with no bone of its own reaching
// the other leg's across the gap between them): moving that bone would drag the vertex across
// empty space, which Blender's bone heat rules out the same way (a bone heats only the vertices
// it sees through the inside). A fade rather than a cut, so that neighbouring vertices' weights
// do not jump.
double locality(double path, double straight) {
  const double full = 1.5 * straight + 1.0, none = 2.0 * straight + 2.0;
  if (path <= full) return 1.0;
  if (path >= none) return 0.0;
  return (none - path) / (none - full);
}

}  // namespace

int VertexInfluences::count() const {
  int n = 0;
  while (n < kMaxInfluences && joint[std::size_t(n)] >= 0) ++n;
  return n;
}

namespace {

// Joints with children, numbered in joint order, and back.
struct Influences {
  std::vector<int> influence_of;  // per joint, -1 for a joint with no child
  std::vector<int> joint_of;      // per influence
};

Influences find_influences(const Skeleton& skeleton) {
  Influences out;
  out.influence_of.assign(skeleton.joints.size(), -1);
  for (const Joint& joint : skeleton.joints)
    if (joint.parent >= 0) out.influence_of[std::size_t(joint.parent)] = 0;  // numbered below
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (out.influence_of[j] == 0) {
      out.influence_of[j] = int(out.joint_of.size());
      out.joint_of.push_back(int(j));
    }
  return out;
}

// Every influence's seeds: the voxels along its bones (bone_seeds), in bone order.
std::vector<std::vector<Seed>> influence_seeds(const std::vector<Bone>& bones,
                                               std::size_t influences, const VoxelGrid& grid,
                                               const InsideVoxels& voxels) {
  std::vector<std::vector<Seed>> seeds_of(influences);
  for (const Bone& bone : bones) {
    const auto seeds = bone_seeds(bone, grid, voxels);
    auto& list = seeds_of[std::size_t(bone.influence)];
    list.insert(list.end(), seeds.begin(), seeds.end());
  }
  return seeds_of;
}

// Phase 1: one Dijkstra from all bones at once gives every inside voxel its nearest bone's
// distance d1, and so the reach of every influence there: cutoff_factor * d1 + 2 voxels
// (-1 where no bone's path arrives, which admits nothing).
std::vector<float> influence_cutoffs(const InsideVoxels& voxels,
                                     const std::vector<std::vector<Seed>>& seeds_of,
                                     double cutoff_factor, const Progress& progress) {
  const std::size_t n = voxels.grid_index.size();
  std::vector<float> best(n, kFar);
  std::vector<int> touched;
  std::vector<Seed> all_seeds;
  for (const auto& list : seeds_of) all_seeds.insert(all_seeds.end(), list.begin(), list.end());
  std::vector<float> cutoff(n, -1.0f);
  std::size_t settled = 0;
  voxel_dijkstra(voxels, all_seeds, nullptr, best, touched, progress, [&](int v, float d) {
    cutoff[std::size_t(v)] = float(cutoff_factor) * d + 2.0f;
    // A voxel can be settled twice (see BucketQueue), so the count only nears n.
    if (++settled % 16384 == 0) progress.update(std::min(0.99f, float(settled) / float(n)));
  });
  progress.step(1.0f);
  return cutoff;
}

// Phase 2: each influence searched within its reach, every inside voxel keeping its nearest
// kCandidates influences. A voxel that already holds kCandidates nearer influences admits no
// farther one, which keeps each search to the region where its influence still counts. The
// searches run one after another in influence order, sharing the voxels' candidates: searched
// side by side in groups, each group with its own candidates, a voxel seldom held six of one
// group's influences, so nearly every search ran to its whole reach (twice the voxels settled,
// and twice the CPU time, for a wall time no shorter on two cores).
std::vector<CandidateList> nearest_influences(const InsideVoxels& voxels,
                                              const std::vector<std::vector<Seed>>& seeds_of,
                                              const std::vector<float>& cutoff,
                                              const Progress& progress) {
  const std::size_t n = voxels.grid_index.size();
  const std::size_t influences = seeds_of.size();
  std::vector<float> best(n, kFar);
  std::vector<int> touched;
  std::vector<float> reach = cutoff;
  std::vector<CandidateList> nearest(n);
  for (std::size_t i = 0; i < influences; ++i) {
    // A search far from the body's thick parts can be shorter than the Dijkstra's own check
    // interval: one check per influence keeps a cancel prompt.
    progress.check();
    voxel_dijkstra(voxels, seeds_of[i], &reach, best, touched, progress, [&](int v, float d) {
      CandidateList& list = nearest[std::size_t(v)];
      insert_candidate(list, int(i), d);
      if (list.back().influence >= 0)
        reach[std::size_t(v)] = std::min(reach[std::size_t(v)], list.back().distance);
    });
    progress.update(float(i + 1) / float(influences));
  }
  progress.step(1.0f);
  return nearest;
}

// Phase 3 for one point (voxel coordinates): the candidates of the inside voxels around it,
// each with the straight step to the voxel added, from the nearest shell of voxels (up to
// `max_reach` away) that has any.
VertexCandidates point_candidates(const glm::dvec3& p, int max_reach, const VoxelGrid& grid,
                                  const InsideVoxels& voxels,
                                  const std::vector<CandidateList>& nearest,
                                  std::vector<std::pair<double, int>>& found) {
  const glm::ivec3 base(glm::floor(p));
  found.clear();
  for (int reach = 1; reach <= max_reach && found.empty(); ++reach) {
    for (int dz = 1 - reach; dz <= reach; ++dz)
      for (int dy = 1 - reach; dy <= reach; ++dy)
        for (int dx = 1 - reach; dx <= reach; ++dx) {
          const glm::ivec3 c = base + glm::ivec3(dx, dy, dz);
          if (!grid.contains(c)) continue;
          const int voxel = voxels.compact[grid.index(c)];
          if (voxel < 0) continue;
          const double step = glm::length(glm::dvec3(c) - p);
          for (const Candidate& cand : nearest[std::size_t(voxel)])
            if (cand.influence >= 0) found.push_back({cand.distance + step, cand.influence});
        }
  }
  std::sort(found.begin(), found.end());
  VertexCandidates vc;
  for (const auto& [d, influence] : found) {
    bool seen = false;
    for (int k = 0; k < vc.count; ++k) seen |= vc.influence[std::size_t(k)] == influence;
    if (seen) continue;
    vc.influence[std::size_t(vc.count)] = influence;
    vc.distance[std::size_t(vc.count)] = d;
    if (++vc.count == kCandidates) break;
  }
  return vc;
}

// The bone nearest to `p` in a straight line, as the one candidate.
VertexCandidates nearest_bone(const glm::dvec3& p, const std::vector<Bone>& bones) {
  VertexCandidates vc;
  double nearest_distance = INFINITY;
  for (const Bone& bone : bones) {
    const double d = distance_to_segment(p, bone.head, bone.tail);
    if (d < nearest_distance) {
      nearest_distance = d;
      vc.influence[0] = bone.influence;
      vc.distance[0] = d;
    }
  }
  vc.count = 1;
  return vc;
}

// The joint a rigid group follows (see the header): votes of its touching vertices for their
// nearest influence.
int rigid_group_joint(const std::vector<int>& group, const RawMesh& mesh, const Skeleton& skeleton,
                      const Influences& influences, const std::vector<Bone>& bones,
                      const std::function<glm::dvec3(const glm::vec3&)>& to_voxel,
                      const VoxelGrid& grid, const InsideVoxels& voxels,
                      const std::vector<CandidateList>& nearest) {
  std::vector<int> votes(influences.joint_of.size(), 0);
  int voters = 0;
  std::vector<std::pair<double, int>> found;
  for (int v : group) {
    const VertexCandidates vc =
        point_candidates(to_voxel(mesh.positions[std::size_t(v)]), 2, grid, voxels, nearest, found);
    if (vc.count == 0) continue;
    ++votes[std::size_t(vc.influence[0])];
    ++voters;
  }
  if (voters == 0) {
    double best = INFINITY;
    int influence = 0;
    for (int v : group) {
      const VertexCandidates vc = nearest_bone(to_voxel(mesh.positions[std::size_t(v)]), bones);
      if (vc.distance[0] < best) {
        best = vc.distance[0];
        influence = vc.influence[0];
      }
    }
    return influences.joint_of[std::size_t(influence)];
  }
  const auto top = std::max_element(votes.begin(), votes.end());
  if (2 * *top >= voters) return influences.joint_of[std::size_t(top - votes.begin())];
  // No majority: the lowest joint above every joint with a fifth of the votes.
  std::vector<int> chosen;
  for (std::size_t i = 0; i < votes.size(); ++i)
    if (5 * votes[i] >= voters) chosen.push_back(influences.joint_of[i]);
  auto ancestors = [&](int joint) {
    std::vector<int> chain;
    for (int j = joint; j >= 0; j = skeleton.joints[std::size_t(j)].parent) chain.push_back(j);
    return chain;
  };
  std::vector<int> common = ancestors(chosen.front());
  for (std::size_t k = 1; k < chosen.size(); ++k) {
    const std::vector<int> other = ancestors(chosen[k]);
    std::erase_if(common,
                  [&](int j) { return std::find(other.begin(), other.end(), j) == other.end(); });
  }
  // `common` runs from the deepest shared ancestor up; one joint of a tree is always shared.
  return common.empty() ? chosen.front() : common.front();
}

// World coordinates to the grid's voxel coordinates (voxel centres at integers).
glm::dvec3 to_voxel(const VoxelGrid& grid, const glm::dvec3& world) {
  return (grid.frame.to_local(world) - grid.local_min) / grid.voxel_size - 0.5;
}

// Every bone in voxel coordinates, with the influence (its parent joint) that moves it.
std::vector<Bone> voxel_bones(const Skeleton& skeleton, const Influences& influences,
                              const VoxelGrid& grid) {
  std::vector<Bone> bones;
  for (const Joint& joint : skeleton.joints)
    if (joint.parent >= 0)
      bones.push_back({to_voxel(grid, skeleton.joints[std::size_t(joint.parent)].position),
                       to_voxel(grid, joint.position),
                       influences.influence_of[std::size_t(joint.parent)]});
  return bones;
}

// Rigid groups, before phase 3: each group's joint (rigid_group_joint) into `rigid->joints`;
// returned per vertex, the joint of its group, -1 for the vertices the smooth weights take.
std::vector<int> bind_rigid_groups(const RawMesh& mesh, const Skeleton& skeleton,
                                   const Influences& influences, const std::vector<Bone>& bones,
                                   const VoxelGrid& grid, const InsideVoxels& voxels,
                                   const std::vector<CandidateList>& nearest, RigidGroups* rigid,
                                   const Progress& progress) {
  std::vector<int> rigid_joint(mesh.positions.size(), -1);
  if (!rigid) return rigid_joint;
  rigid->joints.assign(rigid->vertices.size(), -1);
  const std::function<glm::dvec3(const glm::vec3&)> vertex_to_voxel = [&](const glm::vec3& p) {
    return to_voxel(grid, glm::dvec3(p));
  };
  for (std::size_t g = 0; g < rigid->vertices.size(); ++g) {
    if (rigid->vertices[g].empty()) continue;
    progress.check();
    const int joint = rigid_group_joint(rigid->vertices[g], mesh, skeleton, influences, bones,
                                        vertex_to_voxel, grid, voxels, nearest);
    rigid->joints[g] = joint;
    for (int v : rigid->vertices[g]) rigid_joint[std::size_t(v)] = joint;
  }
  return rigid_joint;
}

// Per vertex, its candidate influences; `fixed` (rigid or unbound) vertices keep their one
// influence: no smoothing, no bleed.
struct VertexBinding {
  std::vector<VertexCandidates> candidates;
  std::vector<char> unbound;  // no voxel path: bound to the nearest bone in a straight line
  std::vector<char> fixed;
};

constexpr std::size_t kVertexGrain = 1024;

// Phase 3: per vertex, the candidates of the inside voxels around it (point_candidates); a
// rigid vertex takes its group's joint, a transferred one the nearest bone until its weights
// come from the surface. Every chunk writes only its own vertices.
VertexBinding vertex_candidates(const RawMesh& mesh, const std::vector<Bone>& bones,
                                const std::vector<std::vector<int>>& bones_of,
                                const Influences& influences, const std::vector<int>& rigid_joint,
                                const std::vector<char>& transferred, const VoxelGrid& grid,
                                const InsideVoxels& voxels,
                                const std::vector<CandidateList>& nearest, ThreadTeam& team,
                                const Progress& progress) {
  const std::size_t vertex_count = mesh.positions.size();
  VertexBinding out;
  out.candidates.resize(vertex_count);
  out.unbound.assign(vertex_count, 0);
  out.fixed.assign(vertex_count, 0);
  std::atomic<std::size_t> done{0};
  team.for_range(vertex_count, kVertexGrain, [&](std::size_t begin, std::size_t end) {
    std::vector<std::pair<double, int>> found;
    for (std::size_t v = begin; v < end; ++v) {
      if ((v - begin) % 4096 == 0) progress.check();
      VertexCandidates& vc = out.candidates[v];
      if (rigid_joint[v] >= 0) {
        vc.influence[0] = influences.influence_of[std::size_t(rigid_joint[v])];
        vc.distance[0] = 0.0;
        vc.count = 1;
        out.fixed[v] = 1;
        continue;
      }
      const glm::dvec3 p = to_voxel(grid, glm::dvec3(mesh.positions[v]));
      if (transferred[v]) {
        vc = nearest_bone(p, bones);
        out.fixed[v] = 1;
        continue;
      }
      vc = point_candidates(p, 4, grid, voxels, nearest, found);
      if (vc.count == 0) {
        vc = nearest_bone(p, bones);
        out.unbound[v] = out.fixed[v] = 1;
        continue;
      }
      bool any_local = false;
      for (int k = 0; k < vc.count; ++k) {
        double straight = INFINITY;
        for (int b : bones_of[std::size_t(vc.influence[std::size_t(k)])])
          straight = std::min(straight, distance_to_segment(p, bones[std::size_t(b)].head,
                                                            bones[std::size_t(b)].tail));
        vc.straight[std::size_t(k)] = straight;
        vc.local[std::size_t(k)] = locality(vc.distance[std::size_t(k)], straight);
        any_local |= vc.local[std::size_t(k)] > 0.0;
      }
      // Every way out leaves the body: the paths alone decide, as without the fade.
      if (!any_local) vc.local.fill(1.0);
    }
    progress.update(float(done.fetch_add(end - begin) + (end - begin)) / float(vertex_count));
  });
  progress.step(1.0f);
  return out;
}

using CandidateWeights = std::array<double, kCandidates>;  // per candidate of a vertex

// Phase 4, first half: weight ~ (d1 / d)^falloff per candidate, normalised, then `smoothing`
// rounds of averaging with the neighbouring vertices over the vertex's own candidates.
std::vector<CandidateWeights> smoothed_candidate_weights(const VertexBinding& binding,
                                                         const VertexNeighbours& neighbours,
                                                         const SkinWeightsParams& params,
                                                         ThreadTeam& team,
                                                         const Progress& progress) {
  const std::vector<VertexCandidates>& candidates = binding.candidates;
  const std::size_t vertex_count = candidates.size();
  std::vector<CandidateWeights> raw(vertex_count);
  team.for_range(vertex_count, kVertexGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const VertexCandidates& vc = candidates[v];
      const double d1 = std::max(vc.distance[0], 0.5);
      double sum = 0.0;
      for (int k = 0; k < vc.count; ++k) {
        raw[v][std::size_t(k)] =
            vc.local[std::size_t(k)] *
            std::pow(d1 / std::max(vc.distance[std::size_t(k)], 0.5), params.falloff);
        sum += raw[v][std::size_t(k)];
      }
      for (int k = 0; k < vc.count; ++k) raw[v][std::size_t(k)] /= sum;
    }
  });
  const float steps = float(params.smoothing + 1);
  progress.step(1.0f / steps);
  // Per neighbour slot (neighbours.vertices[i]) and candidate k of its vertex: which of the
  // neighbour's candidates has the same influence, or -1. The lists stay the same in every
  // round, so the matching is done once rather than per round, candidate and neighbour.
  std::vector<std::array<std::int8_t, kCandidates>> same(neighbours.vertices.size());
  team.for_range(vertex_count, kVertexGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const VertexCandidates& vc = candidates[v];
      for (std::size_t i = neighbours.offsets[v]; i < neighbours.offsets[v + 1]; ++i) {
        const VertexCandidates& other = candidates[std::size_t(neighbours.vertices[i])];
        same[i].fill(-1);
        for (int k = 0; k < vc.count; ++k)
          for (int j = 0; j < other.count; ++j)
            if (other.influence[std::size_t(j)] == vc.influence[std::size_t(k)])
              same[i][std::size_t(k)] = std::int8_t(j);
      }
    }
  });
  std::vector<CandidateWeights> next(vertex_count);
  for (int round = 0; round < params.smoothing; ++round) {
    team.for_range(vertex_count, kVertexGrain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t v = begin; v < end; ++v) {
        next[v] = raw[v];
        const std::size_t first = neighbours.offsets[v], last = neighbours.offsets[v + 1];
        if (first == last || binding.fixed[v]) continue;
        const VertexCandidates& vc = candidates[v];
        // Summed over the neighbours in their order, as a sum per candidate would be.
        CandidateWeights mean{};
        for (std::size_t i = first; i < last; ++i) {
          const CandidateWeights& theirs = raw[std::size_t(neighbours.vertices[i])];
          for (int k = 0; k < vc.count; ++k) {
            const int j = same[i][std::size_t(k)];
            mean[std::size_t(k)] += j >= 0 ? theirs[std::size_t(j)] : 0.0;
          }
        }
        double sum = 0.0;
        for (int k = 0; k < vc.count; ++k) {
          // Smoothing brings in no influence the fade took out.
          next[v][std::size_t(k)] =
              vc.local[std::size_t(k)] *
              (0.5 * raw[v][std::size_t(k)] + 0.5 * (mean[std::size_t(k)] / double(last - first)));
          sum += next[v][std::size_t(k)];
        }
        if (sum > 0.0)
          for (int k = 0; k < vc.count; ++k) next[v][std::size_t(k)] /= sum;
      }
    });
    raw.swap(next);
    progress.step(float(round + 2) / steps);
  }
  return raw;
}

// Phase 4, second half: the four largest candidate weights with the fifth's subtracted (so
// an influence fades out instead of dropping), normalised in float so the stored weights
// themselves sum to 1. `bleed_of` receives, per vertex, its weight on influences whose path
// through the inside is longer than twice the straight line to their bones plus two voxels.
SkinWeights strongest_influences(const VertexBinding& binding,
                                 const std::vector<CandidateWeights>& raw,
                                 const Influences& influences, ThreadTeam& team,
                                 std::vector<double>& bleed_of, const Progress& progress) {
  const std::vector<VertexCandidates>& candidates = binding.candidates;
  const std::size_t vertex_count = candidates.size();
  SkinWeights weights;
  weights.vertices.resize(vertex_count);
  bleed_of.assign(vertex_count, 0.0);
  team.for_range(vertex_count, kVertexGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      if ((v - begin) % 4096 == 0) progress.check();
      const VertexCandidates& vc = candidates[v];
      std::array<std::pair<double, int>, kCandidates> order;
      for (int k = 0; k < vc.count; ++k) order[std::size_t(k)] = {raw[v][std::size_t(k)], k};
      // Largest first; an insertion sort (at most six entries).
      for (int i = 1; i < vc.count; ++i)
        for (int j = i; j > 0 && order[std::size_t(j)].first > order[std::size_t(j - 1)].first; --j)
          std::swap(order[std::size_t(j)], order[std::size_t(j - 1)]);
      const int kept = std::min(vc.count, kMaxInfluences);
      const double fade =
          vc.count > kMaxInfluences ? order[std::size_t(kMaxInfluences)].first : 0.0;
      double sum = 0.0;
      for (int k = 0; k < kept; ++k) sum += order[std::size_t(k)].first - fade;
      VertexInfluences& out = weights.vertices[v];
      int slot = 0;
      for (int k = 0; k < kept; ++k) {
        const double w =
            sum > 0.0 ? (order[std::size_t(k)].first - fade) / sum : (k == 0 ? 1.0 : 0.0);
        if (w <= 0.0) continue;
        const int c = order[std::size_t(k)].second;
        out.joint[std::size_t(slot)] =
            influences.joint_of[std::size_t(vc.influence[std::size_t(c)])];
        out.weight[std::size_t(slot)] = float(w);
        ++slot;
      }
      float total = 0.0f;
      for (int k = 0; k < slot; ++k) total += out.weight[std::size_t(k)];
      for (int k = 0; k < slot; ++k) out.weight[std::size_t(k)] /= total;

      if (!binding.fixed[v])
        for (int k = 0; k < slot; ++k) {
          const int influence = influences.influence_of[std::size_t(out.joint[std::size_t(k)])];
          for (int c = 0; c < vc.count; ++c)
            if (vc.influence[std::size_t(c)] == influence &&
                vc.distance[std::size_t(c)] > 2.0 * vc.straight[std::size_t(c)] + 2.0)
              bleed_of[v] += out.weight[std::size_t(k)];
        }
    }
  });
  progress.step(1.0f);
  return weights;
}

SkinWeightsReport weights_report(const SkinWeights& weights, const VertexBinding& binding,
                                 const std::vector<int>& rigid_joint,
                                 const std::vector<char>& transferred,
                                 const std::vector<double>& bleed_of,
                                 const std::vector<std::pair<int, int>>& edges,
                                 std::size_t influences) {
  const std::size_t vertex_count = weights.vertices.size();
  SkinWeightsReport report;
  report.influences = int(influences);
  for (char u : binding.unbound) report.unbound_vertices += u;
  for (int j : rigid_joint) report.rigid_vertices += j >= 0;
  for (char t : transferred) report.transferred_vertices += t;
  double bleed = 0.0;  // summed in vertex order: the same on any number of threads
  for (double b : bleed_of) bleed += b;
  report.bleed_fraction = vertex_count ? bleed / double(vertex_count) : 0.0;
  report.smoothness_energy = edge_smoothness(edges, weights);
  double total = 0.0;
  for (const VertexInfluences& vi : weights.vertices) {
    const int c = vi.count();
    if (c > 0) ++report.influence_histogram[std::size_t(c - 1)];
    report.max_influences = std::max(report.max_influences, c);
    total += c;
  }
  report.avg_influences = vertex_count ? total / double(vertex_count) : 0.0;
  return report;
}

// The influences of a blend of several vertices' weights (joint, weight; a joint may come more
// than once): summed per joint, the four largest kept with the fifth's subtracted, normalised
// in float.
VertexInfluences strongest_of_blend(std::vector<std::pair<int, double>>& blend) {
  std::sort(blend.begin(), blend.end());
  std::size_t n = 0;
  for (std::size_t k = 0; k < blend.size(); ++k) {
    if (n > 0 && blend[n - 1].first == blend[k].first)
      blend[n - 1].second += blend[k].second;
    else
      blend[n++] = blend[k];
  }
  blend.resize(n);
  std::sort(blend.begin(), blend.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  const std::size_t kept = std::min(blend.size(), std::size_t(kMaxInfluences));
  const double fade = blend.size() > kept ? blend[kept].second : 0.0;
  VertexInfluences out;
  int slot = 0;
  for (std::size_t k = 0; k < kept; ++k) {
    const double w = blend[k].second - fade;
    if (!(w > 0.0)) continue;
    out.joint[std::size_t(slot)] = blend[k].first;
    out.weight[std::size_t(slot)] = float(w);
    ++slot;
  }
  if (slot == 0) {  // every weight zero: a blend of nothing, so the strongest joint alone
    out.joint[0] = blend.empty() ? 0 : blend[0].first;
    out.weight[0] = 1.0f;
    return out;
  }
  float total = 0.0f;
  for (int k = 0; k < slot; ++k) total += out.weight[std::size_t(k)];
  for (int k = 0; k < slot; ++k) out.weight[std::size_t(k)] /= total;
  return out;
}

}  // namespace

std::vector<double> transfer_skin_weights(const RawMesh& mesh, const std::vector<int>& surface,
                                          const std::vector<int>& targets, SkinWeights& weights,
                                          unsigned threads, const Progress& progress) {
  std::vector<double> distance(targets.size(), 0.0);
  if (surface.empty() || targets.empty()) return distance;
  const TriangleTree tree(mesh, surface);
  ThreadTeam team(threads);
  std::atomic<std::size_t> done{0};
  team.for_range(targets.size(), kVertexGrain, [&](std::size_t begin, std::size_t end) {
    std::vector<std::pair<int, double>> blend;
    for (std::size_t i = begin; i < end; ++i) {
      if ((i - begin) % 4096 == 0) progress.check();
      const std::size_t v = std::size_t(targets[i]);
      const TriangleTree::Nearest nearest = tree.nearest(glm::dvec3(mesh.positions[v]));
      distance[i] = nearest.distance;
      const auto& corners = mesh.triangles[std::size_t(nearest.triangle)];
      blend.clear();
      for (std::size_t c = 0; c < 3; ++c) {
        const VertexInfluences& w = weights.vertices[std::size_t(corners[c])];
        for (int k = 0; k < w.count(); ++k)
          blend.push_back(
              {w.joint[std::size_t(k)], nearest.barycentric[int(c)] * w.weight[std::size_t(k)]});
      }
      weights.vertices[v] = strongest_of_blend(blend);
    }
    progress.update(float(done.fetch_add(end - begin) + (end - begin)) / float(targets.size()));
  });
  progress.step(1.0f);
  return distance;
}

SkinWeights compute_skin_weights(const RawMesh& mesh, const Skeleton& skeleton,
                                 const VoxelGrid& grid, const std::vector<std::uint8_t>& inside,
                                 const SkinWeightsParams& params, const Progress& progress,
                                 SkinWeightsReport* report, RigidGroups* rigid,
                                 const TransferredVertices* transferred) {
  if (inside.size() != grid.count())
    throw Error(ErrorKind::kInternal, "skin weights: the solid does not match its grid");
  const Influences influences = find_influences(skeleton);
  if (influences.joint_of.empty())
    throw Error(ErrorKind::kBadInput, "skin weights: the skeleton has no bone");
  auto phase = [&progress](int k) {  // phase k's share of the progress (1 to 4)
    return progress.sub(kSkinWeightsPhaseStart[std::size_t(k - 1)],
                        kSkinWeightsPhaseStart[std::size_t(k)]);
  };
  const std::vector<Bone> bones = voxel_bones(skeleton, influences, grid);
  const InsideVoxels voxels = number_inside_voxels(grid, inside);
  ThreadTeam team(params.threads);

  const auto seeds_of = influence_seeds(bones, influences.joint_of.size(), grid, voxels);
  const std::vector<float> cutoff =
      influence_cutoffs(voxels, seeds_of, params.cutoff_factor, phase(1));
  const std::vector<CandidateList> nearest = nearest_influences(voxels, seeds_of, cutoff, phase(2));
  // Rigid groups first: their vertices take no part in the smooth weights.
  const std::vector<int> rigid_joint =
      bind_rigid_groups(mesh, skeleton, influences, bones, grid, voxels, nearest, rigid, phase(3));
  // Accessories next: their weights come from the body's, so they take no part either.
  const bool transfer = transferred && !transferred->surface.empty();
  std::vector<char> transferred_vertex(mesh.positions.size(), 0);
  if (transfer) {
    for (int v : transferred->vertices)
      if (v >= 0 && std::size_t(v) < transferred_vertex.size() && rigid_joint[std::size_t(v)] < 0)
        transferred_vertex[std::size_t(v)] = 1;
    // A corner of the surface keeps its own weights: the others are read from it meanwhile.
    for (int t : transferred->surface)
      for (int v : mesh.triangles[std::size_t(t)]) transferred_vertex[std::size_t(v)] = 0;
  }
  std::vector<std::vector<int>> bones_of(influences.joint_of.size());
  for (std::size_t b = 0; b < bones.size(); ++b)
    bones_of[std::size_t(bones[b].influence)].push_back(int(b));
  const VertexBinding binding =
      vertex_candidates(mesh, bones, bones_of, influences, rigid_joint, transferred_vertex, grid,
                        voxels, nearest, team, phase(3));
  const auto edges = mesh_edges(mesh);
  const Progress weighing = phase(4);
  const float smoothing_share = float(params.smoothing + 1) / float(params.smoothing + 2);
  const std::vector<CandidateWeights> raw =
      smoothed_candidate_weights(binding, vertex_neighbours(edges, mesh.positions.size()), params,
                                 team, weighing.sub(0.0f, smoothing_share));
  std::vector<double> bleed_of;
  const float transfer_start = transfer ? 0.5f * (smoothing_share + 1.0f) : 1.0f;
  SkinWeights weights = strongest_influences(binding, raw, influences, team, bleed_of,
                                             weighing.sub(smoothing_share, transfer_start));
  if (transfer) {
    std::vector<int> targets;
    for (std::size_t v = 0; v < transferred_vertex.size(); ++v)
      if (transferred_vertex[v]) targets.push_back(int(v));
    transfer_skin_weights(mesh, transferred->surface, targets, weights, params.threads,
                          weighing.sub(transfer_start, 1.0f));
  }
  if (report)
    *report = weights_report(weights, binding, rigid_joint, transferred_vertex, bleed_of, edges,
                             influences.joint_of.size());
  progress.update(1.0f);
  return weights;
}

double skin_weight_smoothness(const RawMesh& mesh, const SkinWeights& weights) {
  return edge_smoothness(mesh_edges(mesh), weights);
}

std::string check_skin_weights(const SkinWeights& weights, const Skeleton& skeleton,
                               std::size_t vertex_count) {
  if (weights.vertices.size() != vertex_count)
    return "weights for " + std::to_string(weights.vertices.size()) + " vertices, the mesh has " +
           std::to_string(vertex_count);
  const std::vector<int> children = skeleton.child_counts();
  for (std::size_t v = 0; v < weights.vertices.size(); ++v) {
    const VertexInfluences& vi = weights.vertices[v];
    const int count = vi.count();
    const std::string where = "vertex " + std::to_string(v) + ": ";
    if (count == 0) return where + "no influence";
    double sum = 0.0;
    for (int k = 0; k < kMaxInfluences; ++k) {
      const int joint = vi.joint[std::size_t(k)];
      if (k >= count) {
        if (joint != -1) return where + "influences must fill the first slots";
        continue;
      }
      if (joint < 0 || std::size_t(joint) >= skeleton.joints.size())
        return where + "joint " + std::to_string(joint) + " does not exist";
      if (children[std::size_t(joint)] == 0)
        return where + "joint " + skeleton.joints[std::size_t(joint)].name +
               " has no bone to move (no children)";
      for (int other = 0; other < k; ++other)
        if (vi.joint[std::size_t(other)] == joint) return where + "a joint is listed twice";
      const float w = vi.weight[std::size_t(k)];
      if (!(w >= 0.0f && w <= 1.0f)) return where + "a weight outside [0, 1]";
      sum += w;
    }
    if (std::abs(sum - 1.0) > 1e-5)
      return where + "weights sum to " + std::to_string(sum) + ", not 1";
  }
  return {};
}

}  // namespace a3d
