#include "skeleton/skeleton_edit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtx/quaternion.hpp>
#include <numeric>
#include <optional>
#include <set>

namespace a3d {
namespace {

bool valid_index(const Skeleton& skeleton, int joint) {
  return joint >= 0 && joint < int(skeleton.joints.size());
}

std::string no_joint(int joint) {
  return "there is no joint " + std::to_string(joint);
}

// Rebuilds `out` from `joints` in a parents-first order that keeps the given order wherever
// it already is one (the smallest ready index first), with `new_index` composed through it.
void order_parents_first(std::vector<Joint> joints, std::vector<std::pair<int, int>> cut_bones,
                         const std::vector<int>& index_before, SkeletonEdit& out) {
  const int n = int(joints.size());
  std::vector<std::vector<int>> children(joints.size());
  std::vector<int> pending(std::size_t(n), 0);
  for (int j = 0; j < n; ++j)
    if (joints[std::size_t(j)].parent >= 0) {
      children[std::size_t(joints[std::size_t(j)].parent)].push_back(j);
      pending[std::size_t(j)] = 1;
    }
  std::vector<int> ready, order;
  for (int j = 0; j < n; ++j)
    if (!pending[std::size_t(j)]) ready.push_back(j);
  while (!ready.empty()) {
    const auto smallest = std::min_element(ready.begin(), ready.end());
    const int j = *smallest;
    ready.erase(smallest);
    order.push_back(j);
    for (const int child : children[std::size_t(j)]) ready.push_back(child);
  }
  std::vector<int> position(std::size_t(n), -1);
  for (int i = 0; i < n; ++i) position[std::size_t(order[std::size_t(i)])] = i;
  out.skeleton = {};
  for (const int j : order) {
    Joint joint = joints[std::size_t(j)];
    if (joint.parent >= 0) joint.parent = position[std::size_t(joint.parent)];
    out.skeleton.joints.push_back(std::move(joint));
  }
  for (auto [a, b] : cut_bones)
    out.skeleton.cut_bones.emplace_back(position[std::size_t(a)], position[std::size_t(b)]);
  out.new_index.assign(index_before.size(), -1);
  for (std::size_t old = 0; old < index_before.size(); ++old)
    if (index_before[old] >= 0) out.new_index[old] = position[std::size_t(index_before[old])];
}

std::vector<int> identity(std::size_t n) {
  std::vector<int> index(n);
  std::iota(index.begin(), index.end(), 0);
  return index;
}

bool has_rest_frames(const Skeleton& skeleton) {
  return !skeleton.joints.empty() && skeleton.rest_rotations.size() == skeleton.joints.size();
}

std::vector<std::vector<int>> children_of(const Skeleton& skeleton) {
  std::vector<std::vector<int>> children(skeleton.joints.size());
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (skeleton.joints[j].parent >= 0)
      children[std::size_t(skeleton.joints[j].parent)].push_back(int(j));
  return children;
}

std::optional<glm::dvec3> direction(const Skeleton& skeleton, int from, int to) {
  const glm::dvec3 d =
      skeleton.joints[std::size_t(to)].position - skeleton.joints[std::size_t(from)].position;
  const double length = glm::length(d);
  if (!(length > 1e-12)) return std::nullopt;
  return d / length;
}

// A frame "along" a bone points this local axis at the child (cosine): far tighter than any
// two real bones of a joint lie, loose enough for frames read back from a .skel file.
constexpr double kAlong = 0.99999;

// The local axis that the rest frames point along their bones: Y for most templates, X for
// Unreal's (skeleton/rig_template.h). Found from the frames, where most point one axis at a
// child, so an edit needs no word of which template made them; none for frames in no such
// convention (a file's own rig).
std::optional<glm::dvec3> bone_axis(const Skeleton& skeleton,
                                    const std::vector<std::vector<int>>& children) {
  const std::array<glm::dvec3, 3> axes = {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0),
                                          glm::dvec3(0, 0, 1)};
  std::array<int, 3> votes{};
  int bones = 0;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    for (const int child : children[j])
      if (const auto d = direction(skeleton, int(j), child)) {
        ++bones;
        const glm::dvec3 local = glm::inverse(skeleton.rest_rotations[j]) * *d;
        for (std::size_t a = 0; a < 3; ++a) votes[a] += glm::dot(local, axes[a]) > kAlong;
      }
  const auto best = std::max_element(votes.begin(), votes.end());
  // Each joint points at one child at most: a majority of the joints that have one.
  int pointing = 0;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) pointing += !children[j].empty();
  if (bones == 0 || *best * 2 <= pointing) return std::nullopt;
  return axes[std::size_t(best - votes.begin())];
}

// The child `joint`'s frame points its axis at, or -1.
int aimed_child(const Skeleton& skeleton, const std::vector<std::vector<int>>& children,
                const glm::dvec3& axis, int joint) {
  const glm::dvec3 along = skeleton.rest_rotations[std::size_t(joint)] * axis;
  int best = -1;
  double best_cosine = kAlong;
  for (const int child : children[std::size_t(joint)])
    if (const auto d = direction(skeleton, joint, child))
      if (const double cosine = glm::dot(along, *d); cosine > best_cosine)
        best = child, best_cosine = cosine;
  return best;
}

// `frame` turned by the smallest rotation that points its axis along `to`: the bone's roll
// about itself stays what it was.
glm::dquat aim(const glm::dquat& frame, const glm::dvec3& axis, const glm::dvec3& to) {
  const glm::dvec3 from = frame * axis;
  if (glm::dot(from, to) > 1.0 - 1e-15) return frame;
  return glm::normalize(glm::rotation(from, to) * frame);
}

// The rest frames of `before` (a template's bone roll) carried onto the edited skeleton. Each
// surviving joint keeps its frame; where the edit moved, removed or split off the child its
// bone pointed at, the frame turns (keeping its roll) to point at that child again, at the
// child that took a removed one's place, or at the nearest remaining child. A joint that had
// no child and gains one points at it. `inserted` (split_bone's new joint) starts from its
// parent's frame, pointed along its own bone. Frames in no along-the-bone convention are
// carried unturned.
void carry_rest_frames(const Skeleton& before, SkeletonEdit& out, int inserted = -1) {
  Skeleton& after = out.skeleton;
  after.rest_rotations.clear();
  if (!has_rest_frames(before)) return;
  after.rest_rotations.assign(after.joints.size(), glm::dquat(1.0, 0.0, 0.0, 0.0));
  for (std::size_t old = 0; old < before.joints.size(); ++old)
    if (const int j = out.new_index[old]; j >= 0)
      after.rest_rotations[std::size_t(j)] = before.rest_rotations[old];
  if (inserted >= 0)
    after.rest_rotations[std::size_t(inserted)] =
        after.rest_rotations[std::size_t(after.joints[std::size_t(inserted)].parent)];
  const auto children_before = children_of(before);
  const auto axis = bone_axis(before, children_before);
  if (!axis) return;
  const auto children_after = children_of(after);
  auto is_child = [&](int parent, int child) {
    return child >= 0 && after.joints[std::size_t(child)].parent == parent;
  };
  // Where `joint` (new index) points now: `target` when it is a child, else the nearest child
  // to where the frame points.
  auto point = [&](int joint, int target) {
    if (!is_child(joint, target)) {
      target = -1;
      double best = -2.0;
      const glm::dvec3 along = after.rest_rotations[std::size_t(joint)] * *axis;
      for (const int child : children_after[std::size_t(joint)])
        if (const auto d = direction(after, joint, child); d && glm::dot(along, *d) > best)
          target = child, best = glm::dot(along, *d);
    }
    if (target < 0) return;
    if (const auto d = direction(after, joint, target))
      after.rest_rotations[std::size_t(joint)] =
          aim(after.rest_rotations[std::size_t(joint)], *axis, *d);
  };
  for (std::size_t old = 0; old < before.joints.size(); ++old) {
    const int j = out.new_index[old];
    if (j < 0) continue;
    int aimed = aimed_child(before, children_before, *axis, int(old));
    if (aimed < 0) {
      if (children_before[old].empty() && !children_after[std::size_t(j)].empty()) point(j, -1);
      continue;
    }
    const int first = aimed;
    // Through removed joints to the one that took their place.
    while (aimed >= 0 && out.new_index[std::size_t(aimed)] < 0)
      aimed = aimed_child(before, children_before, *axis, aimed);
    int target = aimed >= 0 ? out.new_index[std::size_t(aimed)] : -1;
    if (target >= 0 && inserted >= 0 && after.joints[std::size_t(target)].parent == inserted &&
        after.joints[std::size_t(inserted)].parent == j)
      target = inserted;
    // A bone the edit left as it was keeps its frame to the last bit.
    if (aimed == first && target == out.new_index[std::size_t(first)] && is_child(j, target) &&
        after.joints[std::size_t(j)].position == before.joints[old].position &&
        after.joints[std::size_t(target)].position == before.joints[std::size_t(first)].position)
      continue;
    point(j, target);  // not a child any more (reparented elsewhere): the nearest one
  }
  if (inserted >= 0) point(inserted, inserted + 1);
}

}  // namespace

std::string rename_joint(const Skeleton& skeleton, int joint, const std::string& name,
                         SkeletonEdit& out) {
  if (!valid_index(skeleton, joint)) return no_joint(joint);
  if (!is_valid_joint_name(name))
    return "'" + name + "' is not a joint name: use 1 to 64 of A-Z a-z 0-9 _ . - :";
  const int other = skeleton.find(name);
  if (other >= 0 && other != joint) return "there is already a joint named '" + name + "'";
  out.skeleton = skeleton;
  out.skeleton.joints[std::size_t(joint)].name = name;
  out.new_index = identity(skeleton.joints.size());
  out.focus = joint;
  return {};
}

std::string rename_joints(const Skeleton& skeleton, const std::vector<std::string>& names,
                          SkeletonEdit& out) {
  if (names.size() != skeleton.joints.size())
    return std::to_string(names.size()) + " names for " + std::to_string(skeleton.joints.size()) +
           " joints";
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (!is_valid_joint_name(name))
      return "'" + name + "' is not a joint name: use 1 to 64 of A-Z a-z 0-9 _ . - :";
    if (!seen.insert(name).second) return "two joints would be named '" + name + "'";
  }
  out.skeleton = skeleton;
  for (std::size_t j = 0; j < names.size(); ++j) out.skeleton.joints[j].name = names[j];
  out.new_index = identity(skeleton.joints.size());
  out.focus = -1;
  return {};
}

std::string move_joint(const Skeleton& skeleton, int joint, const glm::dvec3& position,
                       SkeletonEdit& out) {
  if (!valid_index(skeleton, joint)) return no_joint(joint);
  if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z))
    return "a joint's position must be finite";
  out.skeleton = skeleton;
  out.skeleton.joints[std::size_t(joint)].position = position;
  out.new_index = identity(skeleton.joints.size());
  carry_rest_frames(skeleton, out);
  out.focus = joint;
  return {};
}

std::string delete_joint(const Skeleton& skeleton, int joint, SkeletonEdit& out) {
  if (!valid_index(skeleton, joint)) return no_joint(joint);
  if (skeleton.joints.size() == 1) return "a skeleton keeps at least one joint";
  const int parent = skeleton.joints[std::size_t(joint)].parent;
  // Removing one joint keeps the others in order, and a reattached child's new parent came
  // before the deleted joint, so before the child too: no reordering is needed.
  out.skeleton = {};
  out.new_index.assign(skeleton.joints.size(), -1);
  for (int j = 0; j < int(skeleton.joints.size()); ++j) {
    if (j == joint) continue;
    out.new_index[std::size_t(j)] = int(out.skeleton.joints.size());
    out.skeleton.joints.push_back(skeleton.joints[std::size_t(j)]);
  }
  for (Joint& j : out.skeleton.joints) {
    if (j.parent == joint) j.parent = parent;
    if (j.parent >= 0) j.parent = out.new_index[std::size_t(j.parent)];
  }
  for (const auto& [a, b] : skeleton.cut_bones)
    if (a != joint && b != joint)
      out.skeleton.cut_bones.emplace_back(out.new_index[std::size_t(a)],
                                          out.new_index[std::size_t(b)]);
  carry_rest_frames(skeleton, out);
  out.focus = parent >= 0 ? out.new_index[std::size_t(parent)] : -1;
  return {};
}

std::string split_bone(const Skeleton& skeleton, int joint, SkeletonEdit& out) {
  if (!valid_index(skeleton, joint)) return no_joint(joint);
  const Joint& child = skeleton.joints[std::size_t(joint)];
  if (child.parent < 0) return "'" + child.name + "' is a root: there is no bone to split";
  const Joint& parent = skeleton.joints[std::size_t(child.parent)];
  std::string name = child.name.substr(0, 60) + ".mid";
  for (int n = 1; skeleton.find(name) >= 0; ++n)
    name = child.name.substr(0, 56) + ".mid." + std::to_string(n);
  Joint middle;
  middle.name = name;
  middle.parent = child.parent;
  middle.position = 0.5 * (parent.position + child.position);
  middle.radius = 0.5 * (parent.radius + child.radius);
  // Inserted just before the child: after the parent, before the child and its subtree.
  out.skeleton = {};
  out.new_index.assign(skeleton.joints.size(), -1);
  for (int j = 0; j < int(skeleton.joints.size()); ++j) {
    if (j == joint) out.skeleton.joints.push_back(middle);
    out.new_index[std::size_t(j)] = int(out.skeleton.joints.size());
    out.skeleton.joints.push_back(skeleton.joints[std::size_t(j)]);
  }
  for (int j = 0; j < int(out.skeleton.joints.size()); ++j) {
    Joint& moved = out.skeleton.joints[std::size_t(j)];
    if (j == joint) continue;  // the new joint's parent index is below it, unshifted
    if (moved.parent >= 0) moved.parent = out.new_index[std::size_t(moved.parent)];
  }
  out.skeleton.joints[std::size_t(joint + 1)].parent = joint;
  for (const auto& [a, b] : skeleton.cut_bones)
    out.skeleton.cut_bones.emplace_back(out.new_index[std::size_t(a)],
                                        out.new_index[std::size_t(b)]);
  carry_rest_frames(skeleton, out, joint);
  out.focus = joint;
  return {};
}

std::string reparent_joint(const Skeleton& skeleton, int joint, int parent, SkeletonEdit& out) {
  if (!valid_index(skeleton, joint)) return no_joint(joint);
  if (parent != -1 && !valid_index(skeleton, parent)) return no_joint(parent);
  const std::string& name = skeleton.joints[std::size_t(joint)].name;
  if (parent == joint) return "'" + name + "' cannot be its own parent";
  for (int a = parent; a >= 0; a = skeleton.joints[std::size_t(a)].parent)
    if (a == joint)
      return "'" + skeleton.joints[std::size_t(parent)].name + "' lies below '" + name +
             "': making it the parent would close a cycle";
  std::vector<Joint> joints = skeleton.joints;
  joints[std::size_t(joint)].parent = parent;
  order_parents_first(std::move(joints), skeleton.cut_bones, identity(skeleton.joints.size()), out);
  carry_rest_frames(skeleton, out);
  out.focus = out.new_index[std::size_t(joint)];
  return {};
}

SkinWeights remap_skin_weights(const SkinWeights& weights, const Skeleton& before,
                               const SkeletonEdit& edit) {
  const Skeleton& after = edit.skeleton;
  if (after.bone_count() == 0) return {};
  const std::vector<int> children = after.child_counts();
  // Per old joint, the new joint that takes its weight: itself, else its nearest ancestor (in
  // the old tree, then the new) that exists and moves something.
  std::vector<int> target(before.joints.size(), -1);
  for (std::size_t old = 0; old < before.joints.size(); ++old) {
    int j = int(old);
    while (j >= 0 && edit.new_index[std::size_t(j)] < 0) j = before.joints[std::size_t(j)].parent;
    int k = j >= 0 ? edit.new_index[std::size_t(j)] : -1;
    while (k >= 0 && children[std::size_t(k)] == 0) k = after.joints[std::size_t(k)].parent;
    target[old] = k;
  }
  // A vertex whose every influence lost its bones goes to the first joint that has one.
  int fallback = 0;
  while (children[std::size_t(fallback)] == 0) ++fallback;
  SkinWeights out;
  out.vertices.resize(weights.vertices.size());
  std::vector<std::pair<int, float>> merged;
  for (std::size_t v = 0; v < weights.vertices.size(); ++v) {
    const VertexInfluences& in = weights.vertices[v];
    merged.clear();
    for (int slot = 0; slot < kMaxInfluences; ++slot) {
      const int old = in.joint[std::size_t(slot)];
      if (old < 0 || std::size_t(old) >= target.size()) continue;
      const int k = target[std::size_t(old)] >= 0 ? target[std::size_t(old)] : fallback;
      auto found = std::find_if(merged.begin(), merged.end(),
                                [k](const auto& entry) { return entry.first == k; });
      if (found == merged.end())
        merged.emplace_back(k, in.weight[std::size_t(slot)]);
      else
        found->second += in.weight[std::size_t(slot)];
    }
    if (merged.empty()) merged.emplace_back(fallback, 1.0f);
    std::stable_sort(merged.begin(), merged.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    if (merged.size() > std::size_t(kMaxInfluences)) merged.resize(std::size_t(kMaxInfluences));
    float total = 0.0f;
    for (const auto& entry : merged) total += entry.second;
    VertexInfluences& result = out.vertices[v];
    for (std::size_t slot = 0; slot < merged.size(); ++slot) {
      result.joint[slot] = merged[slot].first;
      result.weight[slot] =
          total > 0.0f ? merged[slot].second / total : 1.0f / float(merged.size());
    }
  }
  return out;
}

}  // namespace a3d
