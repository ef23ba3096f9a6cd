#include "skeleton/joints.h"

#include "engine/mesh_queries.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace a3d {
namespace {

std::vector<double> cumulative_length(const std::vector<glm::dvec3>& points) {
  std::vector<double> s(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i)
    s[i] = s[i - 1] + glm::distance(points[i - 1], points[i]);
  return s;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// Indices whose value is the largest within `half_window` on both sides and at least
// `minimum`, at least `margin` points from either end, strongest first, then thinned so no
// two are closer than `half_window`.
std::vector<int> peaks(const std::vector<double>& value, int half_window, int margin,
                       double minimum) {
  const int n = int(value.size());
  std::vector<int> candidates;
  for (int k = margin; k < n - margin; ++k) {
    if (value[k] < minimum) continue;
    bool is_peak = true;
    for (int j = std::max(0, k - half_window); j <= std::min(n - 1, k + half_window) && is_peak;
         ++j) {
      // Plateaus: the first point of equal value wins, so a flat top yields one joint.
      is_peak = value[j] < value[k] || (value[j] == value[k] && j >= k);
    }
    if (is_peak) candidates.push_back(k);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return value[a] > value[b]; });
  std::vector<int> chosen;
  for (const int k : candidates) {
    if (std::all_of(chosen.begin(), chosen.end(),
                    [&](int c) { return std::abs(c - k) > half_window; })) {
      chosen.push_back(k);
    }
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

// How far below the larger radius on each side (within `half_window`) point k sits, as a
// fraction of its own radius; 0 unless k is the narrowest point of that window.
std::vector<double> narrowing_depth(const std::vector<double>& radius, int half_window) {
  const int n = int(radius.size());
  std::vector<double> depth(radius.size(), 0.0);
  for (int k = 1; k + 1 < n; ++k) {
    double left = 0.0, right = 0.0;
    bool narrowest = true;
    for (int j = std::max(0, k - half_window); j < k; ++j) {
      left = std::max(left, radius[j]);
      narrowest &= radius[j] >= radius[k];
    }
    for (int j = k + 1; j <= std::min(n - 1, k + half_window); ++j) {
      right = std::max(right, radius[j]);
      narrowest &= radius[j] > radius[k] || (radius[j] == radius[k] && j > k + 1);
    }
    if (narrowest && radius[k] > 0.0) depth[k] = (std::min(left, right) - radius[k]) / radius[k];
  }
  return depth;
}

// The thesis's moving average (eq. 3.15) for points and for radii alike.
template <class T>
std::vector<T> moving_average(const std::vector<T>& values, int window) {
  const int n = int(values.size());
  std::vector<T> smoothed(values);
  for (int i = 1; i + 1 < n; ++i) {
    const int reach = std::min({window / 2, i, n - 1 - i});
    T sum(0.0);
    for (int j = i - reach; j <= i + reach; ++j) sum += values[j];
    smoothed[i] = sum / double(2 * reach + 1);
  }
  return smoothed;
}

// Splits every span between consecutive joints whose straight bone strays from the curve by
// more than `deviation` local radii, at the farthest point, until none does. A loop (both ends
// at the same node) always splits, so it keeps at least three bones.
void add_curve_joints(const std::vector<glm::dvec3>& curve, const std::vector<double>& radius,
                      double deviation, std::vector<std::pair<int, JointKind>>& joints) {
  std::vector<int> stops{0};
  for (const auto& joint : joints) stops.push_back(joint.first);
  stops.push_back(int(curve.size()) - 1);
  for (std::size_t s = 0; s + 1 < stops.size();) {
    const int a = stops[s], b = stops[s + 1];
    int farthest = -1;
    double worst = 0.0;
    for (int k = a + 1; k < b; ++k) {
      const double strayed =
          distance_to_segment(curve[k], curve[a], curve[b]) / std::max(radius[k], 1e-12);
      if (strayed > worst) {
        worst = strayed;
        farthest = k;
      }
    }
    if (farthest >= 0 && worst > deviation) {
      stops.insert(stops.begin() + std::ptrdiff_t(s) + 1, farthest);
      joints.emplace_back(farthest, JointKind::kCurve);
    } else {
      ++s;
    }
  }
  std::sort(joints.begin(), joints.end());
}

JointKind node_joint_kind(SkeletonNode::Kind kind) {
  switch (kind) {
    case SkeletonNode::Kind::kEnd:
      return JointKind::kEnd;
    case SkeletonNode::Kind::kJunction:
      return JointKind::kJunction;
    case SkeletonNode::Kind::kLoop:
      return JointKind::kLoop;
    case SkeletonNode::Kind::kIsolated:
      return JointKind::kIsolated;
  }
  return JointKind::kEnd;
}

}  // namespace

std::vector<glm::dvec3> smooth_polyline(const std::vector<glm::dvec3>& points, int window) {
  return moving_average(points, window);
}

std::vector<double> chord_to_point_distance_accumulation(const std::vector<glm::dvec3>& points,
                                                         int chord_length) {
  const int n = int(points.size());
  const int L = std::min(chord_length, n - 1);
  std::vector<double> result(points.size(), 0.0);
  if (L < 2) return result;
  const std::vector<double> s = cumulative_length(points);
  for (int k = 1; k + 1 < n; ++k) {
    double accumulated = 0.0, largest = 0.0;
    for (int i = std::max(0, k - L); i <= k && i + L < n; ++i) {
      if (i == k || i + L == k) continue;  // the point is the chord's end: distance 0
      accumulated += distance_to_segment(points[k], points[i], points[i + L]);
      largest += std::min(s[k] - s[i], s[i + L] - s[k]);
    }
    result[k] = largest > 0.0 ? std::min(1.0, accumulated / largest) : 0.0;
  }
  return result;
}

JointGraph place_joints(const CurveSkeleton& skeleton, const BranchGraph& graph,
                        const JointParams& params) {
  JointGraph joints;
  std::vector<int> joint_of_node(graph.nodes.size());
  for (std::size_t node = 0; node < graph.nodes.size(); ++node) {
    joint_of_node[node] = int(joints.positions.size());
    joints.positions.push_back(graph.nodes[node].position);
    joints.radii.push_back(graph.nodes[node].radius);
    joints.kinds.push_back(node_joint_kind(graph.nodes[node].kind));
  }

  for (const SkeletonBranch& branch : graph.branches) {
    const std::vector<glm::dvec3> smoothed =
        smooth_polyline(branch_polyline(skeleton, graph, branch));
    const std::vector<double> radius = moving_average(branch_radii(skeleton, graph, branch), 5);
    const int n = int(smoothed.size());
    const double step = n > 1 ? cumulative_length(smoothed).back() / double(n - 1) : 1.0;
    const double typical_radius = median(radius);
    const int chord = std::clamp(
        int(std::lround(params.chord_radius_ratio * typical_radius / std::max(step, 1e-12))), 10,
        40);
    const int half = std::max(1, chord / 2);

    std::vector<std::pair<int, JointKind>> interior;
    for (const int k : peaks(chord_to_point_distance_accumulation(smoothed, chord), half, half,
                             params.threshold)) {
      interior.emplace_back(k, JointKind::kBend);
    }
    if (params.use_radius_cue) {
      // A narrowing needs room on both sides to be seen: a full chord from either end.
      for (const int k : peaks(narrowing_depth(radius, chord), half, chord, params.radius_dip)) {
        const bool near_bend = std::any_of(interior.begin(), interior.end(), [&](const auto& j) {
          return std::abs(j.first - k) <= half;
        });
        if (!near_bend) interior.emplace_back(k, JointKind::kNarrowing);
      }
    }
    std::sort(interior.begin(), interior.end());
    add_curve_joints(smoothed, radius, params.max_bone_deviation, interior);

    int previous = joint_of_node[branch.from];
    for (const auto& [k, kind] : interior) {
      const int id = int(joints.positions.size());
      joints.positions.push_back(smoothed[k]);
      joints.radii.push_back(radius[k]);
      joints.kinds.push_back(kind);
      joints.bones.emplace_back(previous, id);
      previous = id;
    }
    if (previous != joint_of_node[branch.to] || !interior.empty()) {
      joints.bones.emplace_back(previous, joint_of_node[branch.to]);
    }
    joints.smoothed_branches.push_back(smoothed);
  }
  return joints;
}

int limit_joint_count(JointGraph& graph, int min_joints, int max_joints) {
  auto bones_at = [&](int joint) {
    std::vector<int> at;
    for (int b = 0; b < int(graph.bones.size()); ++b)
      if (graph.bones[std::size_t(b)].first == joint || graph.bones[std::size_t(b)].second == joint)
        at.push_back(b);
    return at;
  };
  auto other_end = [&](int bone, int joint) {
    const auto [a, b] = graph.bones[std::size_t(bone)];
    return a == joint ? b : a;
  };
  auto remove_joint = [&](int joint) {
    // Joint `joint` is on exactly two bones: they become one, and the last joint takes its slot.
    const std::vector<int> at = bones_at(joint);
    const int u = other_end(at[0], joint), v = other_end(at[1], joint);
    graph.bones[std::size_t(at[0])] = {u, v};
    graph.bones.erase(graph.bones.begin() + at[1]);
    const int last = int(graph.positions.size()) - 1;
    if (joint != last) {
      graph.positions[std::size_t(joint)] = graph.positions[std::size_t(last)];
      graph.radii[std::size_t(joint)] = graph.radii[std::size_t(last)];
      graph.kinds[std::size_t(joint)] = graph.kinds[std::size_t(last)];
      for (auto& [a, b] : graph.bones) {
        if (a == last) a = joint;
        if (b == last) b = joint;
      }
    }
    graph.positions.pop_back();
    graph.radii.pop_back();
    graph.kinds.pop_back();
  };
  int change = 0;
  while (int(graph.positions.size()) > max_joints) {
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int j = 0; j < int(graph.positions.size()); ++j) {
      const JointKind kind = graph.kinds[std::size_t(j)];
      if (kind != JointKind::kBend && kind != JointKind::kNarrowing && kind != JointKind::kCurve)
        continue;
      const std::vector<int> at = bones_at(j);
      if (at.size() != 2) continue;
      const glm::dvec3 a = graph.positions[std::size_t(other_end(at[0], j))];
      const glm::dvec3 b = graph.positions[std::size_t(other_end(at[1], j))];
      const glm::dvec3 p = graph.positions[std::size_t(j)];
      const glm::dvec3 ab = b - a;
      const double t =
          std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-300), 0.0, 1.0);
      const double cost =
          glm::length(p - (a + t * ab)) / std::max(graph.radii[std::size_t(j)], 1e-12);
      if (cost < best_cost) {
        best_cost = cost;
        best = j;
      }
    }
    if (best < 0) break;
    remove_joint(best);
    ++change;
  }
  int ends = 0;
  for (int j = 0; j < int(graph.positions.size()); ++j) ends += bones_at(j).size() == 1;
  while (ends >= 4 && int(graph.positions.size()) < min_joints) {
    int longest = -1;
    double longest_ratio = 0.0;
    for (int b = 0; b < int(graph.bones.size()); ++b) {
      const auto [u, v] = graph.bones[std::size_t(b)];
      if (u == v) continue;
      const double radius =
          std::max(0.5 * (graph.radii[std::size_t(u)] + graph.radii[std::size_t(v)]), 1e-12);
      const double ratio =
          glm::distance(graph.positions[std::size_t(u)], graph.positions[std::size_t(v)]) / radius;
      if (ratio > longest_ratio) {
        longest_ratio = ratio;
        longest = b;
      }
    }
    // A bone no longer than four radii has no room for a joint in its middle.
    if (longest < 0 || longest_ratio < 4.0) break;
    const auto [u, v] = graph.bones[std::size_t(longest)];
    const int middle = int(graph.positions.size());
    graph.positions.push_back(0.5 *
                              (graph.positions[std::size_t(u)] + graph.positions[std::size_t(v)]));
    graph.radii.push_back(0.5 * (graph.radii[std::size_t(u)] + graph.radii[std::size_t(v)]));
    graph.kinds.push_back(JointKind::kCurve);
    graph.bones[std::size_t(longest)] = {u, middle};
    graph.bones.push_back({middle, v});
    --change;
  }
  return change;
}

namespace {

// Cuts bone b into `pieces` equal bones, the new joints of kind kCurve on the straight bone.
void split_bone(JointGraph& graph, std::size_t b, int pieces) {
  const auto [u, v] = graph.bones[b];
  const glm::dvec3 a = graph.positions[std::size_t(u)], c = graph.positions[std::size_t(v)];
  int previous = u;
  for (int k = 1; k < pieces; ++k) {
    const double t = double(k) / double(pieces);
    const int joint = int(graph.positions.size());
    graph.positions.push_back(a + t * (c - a));
    graph.radii.push_back((1.0 - t) * graph.radii[std::size_t(u)] +
                          t * graph.radii[std::size_t(v)]);
    graph.kinds.push_back(JointKind::kCurve);
    if (previous == u)
      graph.bones[b] = {u, joint};
    else
      graph.bones.push_back({previous, joint});
    previous = joint;
  }
  if (pieces > 1) graph.bones.push_back({previous, v});
}

// Splits every bone longer than limit(u, v), its two joints' allowance, into that many equal
// bones; the bones added on the way are not looked at again.
template <class Limit>
int split_bones_longer_than(JointGraph& graph, const Limit& limit) {
  int added = 0;
  const std::size_t bones = graph.bones.size();
  for (std::size_t b = 0; b < bones; ++b) {
    const auto [u, v] = graph.bones[b];
    const double longest = limit(u, v);
    if (!(longest > 0.0)) continue;
    const int pieces = int(std::ceil(
        glm::distance(graph.positions[std::size_t(u)], graph.positions[std::size_t(v)]) / longest));
    if (pieces < 2) continue;
    split_bone(graph, b, pieces);
    added += pieces - 1;
  }
  return added;
}

}  // namespace

int split_long_bones(JointGraph& graph, double max_length) {
  if (!(max_length > 0.0)) return 0;
  return split_bones_longer_than(graph, [&](int, int) { return max_length; });
}

int split_thin_bones(JointGraph& graph, double max_radii) {
  if (!(max_radii > 0.0)) return 0;
  return split_bones_longer_than(graph, [&](int u, int v) {
    return max_radii * 0.5 * (graph.radii[std::size_t(u)] + graph.radii[std::size_t(v)]);
  });
}

int add_fold_tips(JointGraph& graph) {
  const std::size_t joints = graph.positions.size();
  std::vector<std::vector<int>> neighbours(joints);
  for (const auto& [a, b] : graph.bones) {
    if (a == b) continue;
    neighbours[std::size_t(a)].push_back(b);
    neighbours[std::size_t(b)].push_back(a);
  }
  int added = 0;
  for (std::size_t j = 0; j < joints; ++j) {
    if (neighbours[j].size() != 2) continue;
    const glm::dvec3 p = graph.positions[j];
    const int a = neighbours[j][0], b = neighbours[j][1];
    const glm::dvec3 da = graph.positions[std::size_t(a)] - p,
                     db = graph.positions[std::size_t(b)] - p;
    if (glm::length(da) <= 0.0 || glm::length(db) <= 0.0) continue;
    const glm::dvec3 ua = glm::normalize(da), ub = glm::normalize(db);
    if (glm::dot(ua, ub) < 0.2) continue;  // an angle over 78 degrees: no fold
    const double r = graph.radii[j];
    if (!(std::min(graph.radii[std::size_t(a)], graph.radii[std::size_t(b)]) < 0.5 * r)) continue;
    const glm::dvec3 outward = -(ua + ub);
    if (glm::length(outward) <= 0.0) continue;
    graph.positions.push_back(p + 0.75 * r * glm::normalize(outward));
    graph.radii.push_back(0.5 * r);
    graph.kinds.push_back(JointKind::kEnd);
    graph.bones.push_back({int(j), int(graph.positions.size()) - 1});
    ++added;
  }
  return added;
}

}  // namespace a3d
