#include "skeleton/skeleton_edit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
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
