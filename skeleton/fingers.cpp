#include "skeleton/fingers.h"

#include "skeleton/curve_graph.h"
#include "skeleton/joints.h"
#include "skeleton/parallel.h"
#include "skeleton/prune.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <limits>
#include <queue>

namespace a3d {
namespace {

// Knuckle to tip, in its own radii: 7-10 on human hands; a cartoon's are shorter.
constexpr double kFingerAspect = 8.0;

// A finger found on the fine grid: its path from the palm to the tip, smoothed, with radii.
struct FingerPath {
  std::vector<glm::dvec3> points;
  std::vector<double> radii;
  double start = 0.0;   // arc length along `points` where the finger leaves the palm
  double length = 0.0;  // of its own branch, apart from the others: how it ranks against them
};

double polyline_length(const std::vector<glm::dvec3>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += glm::distance(points[i - 1], points[i]);
  return length;
}

// The point and radius at arc length `s` along the polyline.
std::pair<glm::dvec3, double> at_arc_length(const std::vector<glm::dvec3>& points,
                                            const std::vector<double>& radii, double s) {
  double walked = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double step = glm::distance(points[i - 1], points[i]);
    if (walked + step >= s && step > 0.0) {
      const double t = std::clamp((s - walked) / step, 0.0, 1.0);
      return {points[i - 1] + t * (points[i] - points[i - 1]),
              radii[i - 1] + t * (radii[i] - radii[i - 1])};
    }
    walked += step;
  }
  return {points.back(), radii.back()};
}

// Keeps the 26-connected piece of the solid holding `seed` (or the inside voxel nearest it,
// within three voxels); everything else in the box (a thigh beside the hand) goes.
bool keep_piece_at(SolidVoxels& solid, const glm::ivec3& seed) {
  const VoxelGrid& grid = solid.grid;
  std::optional<glm::ivec3> start;
  double best = std::numeric_limits<double>::infinity();
  for (int dz = -3; dz <= 3; ++dz)
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const glm::ivec3 v = seed + glm::ivec3(dx, dy, dz);
        const double d = dx * dx + dy * dy + dz * dz;
        if (grid.contains(v) && solid.inside[grid.index(v)] && d < best) {
          best = d;
          start = v;
        }
      }
  if (!start) return false;
  // A flat breadth-first flood; only voxels on the box's faces (where the forearm leaves it)
  // need their neighbours checked against the grid.
  const std::array<std::ptrdiff_t, 26> step = neighbour_steps(grid.size);
  std::vector<std::uint8_t> keep(solid.inside.size(), 0);
  std::vector<std::uint32_t> queue{std::uint32_t(grid.index(*start))};
  keep[queue.front()] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t i = queue[head];
    const glm::ivec3 v = grid.coordinates(i);
    if (glm::all(glm::greaterThan(v, glm::ivec3(0))) && glm::all(glm::lessThan(v + 1, grid.size))) {
      for (const std::ptrdiff_t s : step) {
        const std::size_t n = std::size_t(std::ptrdiff_t(i) + s);
        if (!solid.inside[n] || keep[n]) continue;
        keep[n] = 1;
        queue.push_back(std::uint32_t(n));
      }
      continue;
    }
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const glm::ivec3 n = v + glm::ivec3(dx, dy, dz);
          if (!grid.contains(n)) continue;
          const std::size_t k = grid.index(n);
          if (!solid.inside[k] || keep[k]) continue;
          keep[k] = 1;
          queue.push_back(std::uint32_t(k));
        }
  }
  const std::size_t kept = queue.size();
  solid.inside = std::move(keep);
  solid.inside_count = kept;
  return true;
}

// Shortest paths along the branch graph from `source`: distance and the branch each node was
// reached through.
struct GraphPaths {
  std::vector<double> distance;
  std::vector<int> via;  // branch id, -1 for the source and unreached nodes
};
GraphPaths graph_paths(const BranchGraph& graph, int source) {
  GraphPaths out;
  out.distance.assign(graph.nodes.size(), std::numeric_limits<double>::infinity());
  out.via.assign(graph.nodes.size(), -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  out.distance[std::size_t(source)] = 0.0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    const auto [d, node] = queue.top();
    queue.pop();
    if (d > out.distance[std::size_t(node)]) continue;
    for (const int b : graph.nodes[std::size_t(node)].branches) {
      const SkeletonBranch& branch = graph.branches[std::size_t(b)];
      const int other = branch.from == node ? branch.to : branch.from;
      const double next = d + branch.length;
      if (next < out.distance[std::size_t(other)]) {
        out.distance[std::size_t(other)] = next;
        out.via[std::size_t(other)] = b;
        queue.push({next, other});
      }
    }
  }
  return out;
}

bool near_border(const CurveSkeleton& skeleton, const SkeletonNode& node, double margin_voxels) {
  const glm::ivec3 size = skeleton.grid.size;
  for (const int p : node.points) {
    const glm::ivec3 v = skeleton.points[std::size_t(p)];
    const double margin =
        margin_voxels + double(skeleton.radius[std::size_t(p)]) / skeleton.grid.voxel_size;
    for (int a = 0; a < 3; ++a)
      if (double(v[a]) < margin || double(size[a] - 1 - v[a]) < margin) return true;
  }
  return false;
}

// The fingers of one hand on its fine grid; empty where fewer than min_fingers are apart.
std::vector<FingerPath> find_fingers(const Skeleton& skeleton, const BodySolid& body,
                                     const VoxelSurface& surface, int hand,
                                     const FingerParams& params, HandReport& report,
                                     ThreadTeam& team, const Progress& progress) {
  const Joint& wrist = skeleton.joints[std::size_t(hand)];
  if (wrist.parent < 0) return {};
  const glm::dvec3 forearm = skeleton.joints[std::size_t(wrist.parent)].position;
  std::vector<int> subtree{hand};
  for (std::size_t j = std::size_t(hand) + 1; j < skeleton.joints.size(); ++j)
    if (std::find(subtree.begin(), subtree.end(), skeleton.joints[j].parent) != subtree.end())
      subtree.push_back(int(j));
  double hand_radius = 0.0;
  for (const int j : subtree)
    hand_radius = std::max(hand_radius, skeleton.joints[std::size_t(j)].radius);
  const double wrist_radius = wrist.radius > 0.0 ? wrist.radius : hand_radius;
  if (!(wrist_radius > 0.0)) return {};

  // The box: the hand's joints and the forearm up to two wrist radii before the wrist, in the
  // body's own frame, padded by a few hand radii for the fingers the coarse skeleton lost.
  const ShapeFrame& frame = body.frame;
  // Up to halfway along the forearm's last bone: where the labels put the hand joint at a
  // fingertip (no wrist joint on that arm), the palm lies on that bone.
  const double forearm_bone = glm::distance(forearm, wrist.position);
  const double toward_forearm =
      std::min(forearm_bone, std::max(2.0 * wrist_radius, 0.5 * forearm_bone));
  const glm::dvec3 entry =
      wrist.position + toward_forearm * glm::normalize(forearm - wrist.position);
  glm::dvec3 lo = frame.to_local(entry), hi = lo;
  for (const int j : subtree) {
    const glm::dvec3 local = frame.to_local(skeleton.joints[std::size_t(j)].position);
    lo = glm::min(lo, local);
    hi = glm::max(hi, local);
  }
  // Fingers the coarse skeleton lost (a thumb) reach out from the hand by up to about half its
  // length, and at least a few hand radii.
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double padding = std::max(params.box_padding * hand_radius, params.box_reach * extent);
  lo -= glm::dvec3(padding);
  hi += glm::dvec3(padding);
  const double voxel = body.solid.grid.voxel_size / params.refinement;
  // A box that cuts (or nearly touches) a finger away from the forearm's side (a thumb the
  // coarse skeleton lost, reaching past the padding) grows on that side, once. A cut wider than
  // the wrist is no finger (a thigh the hand rests on) and is left.
  SolidVoxels solid;
  for (int attempt = 0;; ++attempt) {
    VoxelGrid grid;
    grid.frame = frame;
    grid.voxel_size = std::max(
        voxel, std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) / double(params.max_resolution));
    grid.local_min = lo;
    grid.size = glm::max(glm::ivec3(glm::ceil((hi - lo) / grid.voxel_size)), glm::ivec3(3));
    report.resolution = std::max({grid.size.x, grid.size.y, grid.size.z});
    report.voxel_size = grid.voxel_size;
    solid = voxelize_solid(surface, grid,
                           progress.sub(0.2f * float(attempt), 0.2f * float(attempt + 1)), &team);
    const glm::ivec3 seed(glm::floor((frame.to_local(wrist.position) - lo) / grid.voxel_size));
    if (!keep_piece_at(solid, seed)) return {};
    if (attempt == 1) break;
    const glm::dvec3 entry_local = frame.to_local(entry);
    const glm::dvec3 to_forearm =
        glm::normalize(frame.to_local(forearm) - frame.to_local(wrist.position));
    std::array<std::size_t, 6> cut{};  // inside voxels in each face's two outer layers
    for (std::size_t i = 0; i < solid.inside.size(); ++i) {
      if (!solid.inside[i]) continue;
      const glm::ivec3 v = grid.coordinates(i);
      // The forearm leaves the box on purpose.
      if (glm::dot(grid.center_local(v) - entry_local, to_forearm) > -wrist_radius) continue;
      for (int a = 0; a < 3; ++a) {
        cut[std::size_t(2 * a)] += v[a] <= 1;
        cut[std::size_t(2 * a + 1)] += v[a] >= grid.size[a] - 2;
      }
    }
    // Two layers of a finger's cross-section: under two of the wrist's.
    const double finger_cut =
        2.0 * 3.14159265358979 * wrist_radius * wrist_radius / (grid.voxel_size * grid.voxel_size);
    bool grow = false;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        const std::size_t count = cut[std::size_t(2 * a + side)];
        if (count == 0 || double(count) > finger_cut) continue;
        grow = true;
        (side == 0 ? lo : hi)[a] += side == 0 ? -padding : padding;
      }
    if (!grow) break;
  }
  const std::vector<std::uint32_t> distance =
      squared_distance_transform(solid, progress.sub(0.4f, 0.5f), params.threads);
  ThinningOptions thinning;
  thinning.threads = params.threads;
  CurveSkeleton curve =
      thin_to_curve_skeleton(solid, distance, progress.sub(0.5f, 0.85f), thinning);
  curve = prune_branched_regions(curve);
  curve = close_spurious_loops(curve, -1, params.loop_length, nullptr, progress);
  // No minimum volume: a finger stands for a sliver of the body, and is what is sought here.
  curve = remove_spurs(curve, params.spur_length, 0.0, nullptr, progress);
  curve = close_spurious_loops(curve, -1, params.loop_length, nullptr, progress);
  progress.step(0.9f);
  const BranchGraph graph = trace_branches(curve, voxel_adjacency(curve.points));
  if (graph.nodes.empty()) return {};

  // Where the forearm comes in: the end nearest the box's forearm side.
  int wrist_end = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    if (graph.nodes[n].kind == SkeletonNode::Kind::kEnd &&
        glm::distance(graph.nodes[n].position, entry) < nearest) {
      nearest = glm::distance(graph.nodes[n].position, entry);
      wrist_end = int(n);
    }
  // Candidate tips: ends that are neither the wrist nor cut by the box, and their junctions.
  struct Tip {
    int node, junction, branch;
  };
  std::vector<Tip> tips;
  for (std::size_t n = 0; n < graph.nodes.size(); ++n) {
    const SkeletonNode& node = graph.nodes[n];
    if (int(n) == wrist_end || node.kind != SkeletonNode::Kind::kEnd || node.branches.size() != 1)
      continue;
    if (near_border(curve, node, 0.5)) continue;
    const SkeletonBranch& branch = graph.branches[std::size_t(node.branches[0])];
    const int other = branch.from == int(n) ? branch.to : branch.from;
    if (graph.nodes[std::size_t(other)].kind != SkeletonNode::Kind::kJunction) continue;
    tips.push_back({int(n), other, node.branches[0]});
  }
  report.tips = int(tips.size());
  if (int(tips.size()) < params.min_fingers) return {};

  // The palm: the junction nearest the middle of the tips' junctions.
  glm::dvec3 middle(0.0);
  for (const Tip& tip : tips) middle += graph.nodes[std::size_t(tip.junction)].position;
  middle /= double(tips.size());
  int palm = -1;
  nearest = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < graph.nodes.size(); ++n)
    if (graph.nodes[n].kind == SkeletonNode::Kind::kJunction &&
        glm::distance(graph.nodes[n].position, middle) < nearest) {
      nearest = glm::distance(graph.nodes[n].position, middle);
      palm = int(n);
    }
  const GraphPaths from_palm = graph_paths(graph, palm);
  const double palm_radius = graph.nodes[std::size_t(palm)].radius;

  std::vector<FingerPath> fingers;
  for (const Tip& tip : tips) {
    const double to_palm = from_palm.distance[std::size_t(tip.node)];
    if (!std::isfinite(to_palm)) continue;
    const SkeletonBranch& own = graph.branches[std::size_t(tip.branch)];
    const double apart = own.length - graph.nodes[std::size_t(tip.junction)].radius;
    // Where the finger would start, were the path beyond its own branch its knuckle's: a finger
    // is about kFingerAspect of its radii long, so a branch of half that is apart over half of it
    // however far into the palm the skeleton runs.
    std::vector<double> own_radii = branch_radii(curve, graph, own);
    std::nth_element(own_radii.begin(), own_radii.begin() + std::ptrdiff_t(own_radii.size() / 2),
                     own_radii.end());
    const double finger_radius = own_radii[own_radii.size() / 2];
    const double finger_length = std::max(apart, kFingerAspect * finger_radius);
    if (apart < params.apart_share * finger_length) continue;
    // The path from the palm to the tip, branch by branch.
    std::vector<int> chain;
    for (int n = tip.node; n != palm;) {
      const int b = from_palm.via[std::size_t(n)];
      chain.push_back(b);
      const SkeletonBranch& branch = graph.branches[std::size_t(b)];
      n = branch.from == n ? branch.to : branch.from;
    }
    std::reverse(chain.begin(), chain.end());
    FingerPath path;
    int at = palm;
    for (const int b : chain) {
      const SkeletonBranch& branch = graph.branches[std::size_t(b)];
      std::vector<glm::dvec3> points = branch_polyline(curve, graph, branch);
      std::vector<double> radii = branch_radii(curve, graph, branch);
      if (branch.from != at) {
        std::reverse(points.begin(), points.end());
        std::reverse(radii.begin(), radii.end());
      }
      const std::size_t skip = path.points.empty() ? 0 : 1;
      path.points.insert(path.points.end(), points.begin() + std::ptrdiff_t(skip), points.end());
      path.radii.insert(path.radii.end(), radii.begin() + std::ptrdiff_t(skip), radii.end());
      at = branch.from == at ? branch.to : branch.from;
    }
    path.points = smooth_polyline(path.points);
    // The knuckle: where the finger's own branch begins, or the palm's edge where it begins at
    // the palm.
    path.start = std::max(palm_radius, to_palm - own.length);
    path.length = apart;
    if (polyline_length(path.points) - path.start <= 0.0) continue;
    fingers.push_back(std::move(path));
  }
  report.apart = int(fingers.size());
  if (int(fingers.size()) < params.min_fingers) return {};
  // More than five: the longest are the fingers (a bump of the palm can leave a short tip).
  std::stable_sort(fingers.begin(), fingers.end(),
                   [](const FingerPath& a, const FingerPath& b) { return a.length > b.length; });
  if (fingers.size() > 5) fingers.resize(5);
  return fingers;
}

// Parents first, depth first, children in their present order: the order
// build_joint_hierarchy gives, kept for joints appended under a parent.
std::vector<int> depth_first_order(const Skeleton& skeleton) {
  const std::size_t n = skeleton.joints.size();
  std::vector<std::vector<int>> children(n);
  std::vector<int> order;
  for (std::size_t j = 0; j < n; ++j)
    if (skeleton.joints[j].parent >= 0)
      children[std::size_t(skeleton.joints[j].parent)].push_back(int(j));
  for (std::size_t r = 0; r < n; ++r) {
    if (skeleton.joints[r].parent >= 0) continue;
    std::vector<int> stack{int(r)};
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      order.push_back(j);
      const auto& c = children[std::size_t(j)];
      for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
    }
  }
  return order;
}

constexpr double kSegmentAt[] = {0.0, 0.45, 0.75, 1.0};  // knuckle, two joints, tip

}  // namespace

const char* finger_mode_name(FingerMode mode) {
  return mode == FingerMode::kOff ? "off" : "auto";
}

std::optional<FingerMode> parse_finger_mode(const std::string& name) {
  if (name == "auto") return FingerMode::kAuto;
  if (name == "off") return FingerMode::kOff;
  return std::nullopt;
}

const std::vector<std::string>& finger_mode_names() {
  static const std::vector<std::string> names{"auto", "off"};
  return names;
}

std::vector<int> hand_joints(const Skeleton& skeleton, const JointLabels& labels) {
  std::vector<int> hands;
  for (std::size_t j = 0; j < skeleton.joints.size() && j < labels.labels.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (labels.labels[j] == JointLabel::kHand &&
        (parent < 0 || labels.labels[std::size_t(parent)] != JointLabel::kHand))
      hands.push_back(int(j));
  }
  return hands;
}

void refine_hands(Skeleton& skeleton, const BodySolid& body, const std::vector<int>& hands,
                  const FingerParams& params, FingerReport* report, const Progress& progress) {
  FingerReport local;
  FingerReport& out = report ? *report : local;
  out = {};
  if (hands.empty()) return;
  ThreadTeam team(params.threads);
  // The body's triangles and parts once for every box: each box rasterizes only those near it.
  const VoxelSurface surface = voxel_surface(body.body);
  std::vector<std::vector<FingerPath>> found(hands.size());
  for (std::size_t h = 0; h < hands.size(); ++h) {
    HandReport& hand = out.hands.emplace_back();
    hand.hand = hands[h];
    const float from = float(h) / float(hands.size()), to = float(h + 1) / float(hands.size());
    found[h] =
        find_fingers(skeleton, body, surface, hands[h], params, hand, team, progress.sub(from, to));
    hand.grafted = !found[h].empty();
  }

  // Graft: drop each refined hand's coarse subtree, append its fingers under it.
  std::vector<char> removed(skeleton.joints.size(), 0);
  for (std::size_t h = 0; h < hands.size(); ++h) {
    if (found[h].empty()) continue;
    for (std::size_t j = std::size_t(hands[h]) + 1; j < skeleton.joints.size(); ++j) {
      const int parent = skeleton.joints[j].parent;
      if (parent == hands[h] || (parent >= 0 && removed[std::size_t(parent)])) removed[j] = 1;
    }
  }
  Skeleton grown;
  std::vector<int> index_of(skeleton.joints.size(), -1);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (removed[j]) continue;
    index_of[j] = int(grown.joints.size());
    Joint joint = skeleton.joints[j];
    if (joint.parent >= 0) joint.parent = index_of[std::size_t(joint.parent)];
    grown.joints.push_back(std::move(joint));
  }
  for (const auto& [a, b] : skeleton.cut_bones)
    if (index_of[std::size_t(a)] >= 0 && index_of[std::size_t(b)] >= 0)
      grown.cut_bones.emplace_back(index_of[std::size_t(a)], index_of[std::size_t(b)]);
  int finger_number = 0;
  for (std::size_t h = 0; h < hands.size(); ++h)
    for (const FingerPath& finger : found[h]) {
      ++finger_number;
      const double end = polyline_length(finger.points);
      int parent = index_of[std::size_t(hands[h])];
      for (std::size_t k = 0; k < std::size(kSegmentAt); ++k) {
        const double s = finger.start + kSegmentAt[k] * (end - finger.start);
        const auto [position, radius] = at_arc_length(finger.points, finger.radii, s);
        Joint joint;
        joint.name = "finger" + std::to_string(finger_number) + "_" + std::to_string(k + 1);
        joint.parent = parent;
        joint.position = position;
        joint.radius = radius;
        parent = int(grown.joints.size());
        grown.joints.push_back(std::move(joint));
      }
    }
  out.fingers = finger_number;
  if (finger_number == 0) return;

  // Back to depth-first order, so a hand's fingers follow it as a limb's joints do.
  const std::vector<int> order = depth_first_order(grown);
  std::vector<int> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[std::size_t(order[k])] = int(k);
  Skeleton sorted;
  for (const int j : order) {
    Joint joint = grown.joints[std::size_t(j)];
    if (joint.parent >= 0) joint.parent = new_index[std::size_t(joint.parent)];
    sorted.joints.push_back(std::move(joint));
  }
  for (const auto& [a, b] : grown.cut_bones)
    sorted.cut_bones.emplace_back(new_index[std::size_t(a)], new_index[std::size_t(b)]);
  for (HandReport& hand : out.hands)
    hand.hand = index_of[std::size_t(hand.hand)] < 0
                    ? -1
                    : new_index[std::size_t(index_of[std::size_t(hand.hand)])];
  skeleton = std::move(sorted);

  // A fingertip on a voxel's centre can sit a hair outside a thin finger's skin.
  move_joints_inside(skeleton, body.body, [&](const glm::dvec3& p) {
    for (const Joint& joint : skeleton.joints)
      if (joint.position == p) return joint.name.rfind("finger", 0) == 0;
    return false;
  });
}

void label_fingers(const Skeleton& skeleton, JointLabels& labels) {
  const std::size_t n = skeleton.joints.size();
  if (labels.labels.size() != n) return;
  if (labels.segments.size() != n) labels.segments.assign(n, 0);
  if (labels.tips.size() != n) labels.tips.assign(n, 0);
  std::vector<std::vector<int>> children(n);
  for (std::size_t j = 0; j < n; ++j)
    if (skeleton.joints[j].parent >= 0)
      children[std::size_t(skeleton.joints[j].parent)].push_back(int(j));
  auto on_arm = [&](std::size_t j) {
    const JointLabel l = labels.labels[j];
    return l == JointLabel::kHand || l == JointLabel::kForearm || l == JointLabel::kUpperArm;
  };
  // The chain from `first` down to its end joint; empty where it branches.
  auto chain_from = [&](int first) {
    std::vector<int> chain{first};
    while (!children[std::size_t(chain.back())].empty()) {
      if (children[std::size_t(chain.back())].size() != 1) return std::vector<int>{};
      chain.push_back(children[std::size_t(chain.back())][0]);
    }
    return chain;
  };
  for (std::size_t hand = 0; hand < n; ++hand) {
    if (!on_arm(hand) || labels.sides[hand] == BodySide::kCenter) continue;
    std::vector<std::vector<int>> chains;
    for (const int c : children[hand]) {
      std::vector<int> chain = chain_from(c);
      if (chain.size() >= 2) chains.push_back(std::move(chain));
    }
    // Every child a finger chain: a hand with a forearm still below it is not this joint.
    if (chains.size() < 3 || chains.size() > 5 || chains.size() != children[hand].size()) continue;
    const std::size_t count = chains.size();
    // Knuckles sit close together at the palm; where a finger goes is clearer from its joints'
    // mean.
    std::vector<glm::dvec3> centre(count, glm::dvec3(0.0));
    for (std::size_t c = 0; c < count; ++c) {
      for (const int j : chains[c]) centre[c] += skeleton.joints[std::size_t(j)].position;
      centre[c] /= double(chains[c].size());
    }
    std::size_t thumb = 0;
    double farthest = -1.0;
    for (std::size_t c = 0; c < count; ++c) {
      double sum = 0.0;
      for (std::size_t o = 0; o < count; ++o)
        if (o != c) sum += glm::distance(centre[c], centre[o]);
      if (sum > farthest) {
        farthest = sum;
        thumb = c;
      }
    }
    std::vector<std::size_t> across;
    for (std::size_t c = 0; c < count; ++c)
      if (c != thumb) across.push_back(c);
    // Across the hand: perpendicular to the hand's axis (from the hand joint to the fingers'
    // middle), from the thumb's side.
    const glm::dvec3 origin = skeleton.joints[hand].position;
    glm::dvec3 middle(0.0);
    for (const std::size_t c : across) middle += centre[c] / double(across.size());
    const glm::dvec3 axis =
        glm::length(middle - origin) > 0.0 ? glm::normalize(middle - origin) : glm::dvec3(0.0);
    auto sideways = [&](const glm::dvec3& p) {
      const glm::dvec3 d = p - origin;
      return d - glm::dot(d, axis) * axis;
    };
    const glm::dvec3 thumb_side = sideways(centre[thumb]);
    std::stable_sort(across.begin(), across.end(), [&](std::size_t a, std::size_t b) {
      return glm::dot(sideways(centre[a]), thumb_side) > glm::dot(sideways(centre[b]), thumb_side);
    });
    // Four fingers and a thumb; with fewer, the ring finger and then the middle are the ones
    // missing (a cartoon hand has three fingers and a thumb).
    static constexpr JointLabel kFive[] = {JointLabel::kIndex, JointLabel::kMiddle,
                                           JointLabel::kRing, JointLabel::kPinky};
    static constexpr JointLabel kFour[] = {JointLabel::kIndex, JointLabel::kMiddle,
                                           JointLabel::kPinky};
    static constexpr JointLabel kThree[] = {JointLabel::kIndex, JointLabel::kPinky};
    const JointLabel* names = count == 5 ? kFive : count == 4 ? kFour : kThree;
    auto label_chain = [&](const std::vector<int>& chain, JointLabel label) {
      for (std::size_t k = 0; k < chain.size(); ++k) {
        const std::size_t j = std::size_t(chain[k]);
        labels.labels[j] = label;
        labels.sides[j] = labels.sides[hand];
        const bool tip = k + 1 == chain.size();
        labels.tips[j] = tip ? 1 : 0;
        labels.segments[j] = tip ? 0 : int(std::min<std::size_t>(k + 1, 3));
      }
    };
    labels.labels[hand] = JointLabel::kHand;
    label_chain(chains[thumb], JointLabel::kThumb);
    for (std::size_t k = 0; k < across.size(); ++k) label_chain(chains[across[k]], names[k]);
  }
}

}  // namespace a3d
