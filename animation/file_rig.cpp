#include "animation/file_rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <set>
#include <unordered_map>

namespace a3d {
namespace {

bool usable_character(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
         c == ':';
}

}  // namespace

std::vector<std::string> file_joint_names(const std::vector<std::string>& file_names) {
  std::vector<std::string> names;
  std::set<std::string> taken;
  for (std::size_t j = 0; j < file_names.size(); ++j) {
    std::string name;
    for (const char c : file_names[j]) name += usable_character(c) ? c : '_';
    if (name.empty()) name = "joint" + std::to_string(j);
    name.resize(std::min<std::size_t>(name.size(), 64));
    std::string unique = name;
    for (int n = 2; taken.count(unique); ++n) {
      std::string suffix(1, '_');
      suffix += std::to_string(n);
      unique.assign(name, 0, 64 - suffix.size());
      unique.append(suffix);
    }
    taken.insert(unique);
    names.push_back(unique);
  }
  return names;
}

namespace {

// Global transforms from local ones, parents first.
std::vector<glm::dmat4> globals(const std::vector<int>& parents, const SceneJointPose* local) {
  std::vector<glm::dmat4> global(parents.size());
  for (std::size_t j = 0; j < parents.size(); ++j) {
    const glm::dmat4 own = scene_joint_matrix(local[j]);
    global[j] = parents[j] < 0 ? own : global[std::size_t(parents[j])] * own;
  }
  return global;
}

bool is_rest(const JointTransform& t) {
  constexpr double kStill = 1e-9;
  return glm::length(t.translation) <= kStill && glm::length(t.scale - glm::dvec3(1.0)) <= kStill &&
         1.0 - std::abs(t.rotation.w) <= kStill;
}

}  // namespace

FileRig file_rig_from_scene(const FileSkeleton& file_skeleton, std::size_t vertex_count,
                            const SceneMotion& motion, const std::filesystem::path& file) {
  const std::string where = file.string() + ": ";
  if (file_skeleton.empty() || file_skeleton.weights.empty())
    throw FileRigError(where +
                       "the file has no bones, so it has no rig of its own to use; rig the "
                       "model instead");
  const std::size_t n = file_skeleton.size();
  if (file_skeleton.parents.size() != n || file_skeleton.positions.size() != n ||
      file_skeleton.rotations.size() != n)
    throw Error(ErrorKind::kInternal, where + "the file's skeleton is inconsistent");

  FileRig rig;
  Skeleton& skeleton = rig.skeleton;
  const std::vector<std::string> names = file_joint_names(file_skeleton.names);
  for (std::size_t j = 0; j < n; ++j) {
    skeleton.joints.push_back(
        {names[j], file_skeleton.parents[j], file_skeleton.positions[j], 0.0});
    skeleton.rest_rotations.push_back(glm::normalize(file_skeleton.rotations[j]));
  }

  // The skin, per vertex its largest weights.
  std::vector<std::vector<std::pair<float, int>>> of_vertex(vertex_count);
  for (const FileBoneWeight& w : file_skeleton.weights) {
    if (w.vertex >= vertex_count || w.joint < 0 || std::size_t(w.joint) >= n)
      throw Error(ErrorKind::kInternal, where + "a skin weight is outside the mesh or skeleton");
    of_vertex[w.vertex].emplace_back(w.weight, w.joint);
  }
  std::size_t unweighted = 0, crowded = 0, first_unweighted = 0;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (of_vertex[v].empty() && unweighted++ == 0) first_unweighted = v;
    crowded += of_vertex[v].size() > std::size_t(kMaxInfluences) ? 1 : 0;
  }
  if (unweighted > 0)
    throw FileRigError(where + std::to_string(unweighted) + " of " + std::to_string(vertex_count) +
                       " vertices carry no bone weight (vertex " +
                       std::to_string(first_unweighted) +
                       " the first): they belong to a mesh that is neither skinned nor hung "
                       "from a bone, so the file's rig cannot move them; rig the model instead");
  if (crowded > 0)
    rig.warnings.push_back(where + std::to_string(crowded) + " vertices have more than " +
                           std::to_string(kMaxInfluences) +
                           " bone weights; their largest 4 are kept, normalised again");

  // Tails for weighted leaves.
  std::vector<char> weighted(n, 0);
  for (const auto& list : of_vertex)
    for (const auto& [w, joint] : list) weighted[std::size_t(joint)] = 1;
  const std::vector<int> children = skeleton.child_counts();
  double extent = 0.0;
  for (const Joint& joint : skeleton.joints)
    extent = std::max(extent, glm::length(joint.position - skeleton.joints[0].position));
  for (std::size_t j = 0; j < n; ++j) {
    if (!weighted[j] || children[j] > 0) continue;
    const Joint& leaf = skeleton.joints[j];
    glm::dvec3 step =
        skeleton.rest_rotations[j] * glm::dvec3(0.0, 1.0, 0.0) * std::max(0.1 * extent, 1e-3);
    if (leaf.parent >= 0) {
      const glm::dvec3 bone = leaf.position - skeleton.joints[std::size_t(leaf.parent)].position;
      if (glm::length(bone) > 1e-12) step = bone;
    }
    std::string name(leaf.name, 0, 60);
    name.append("_end");
    for (int k = 2; skeleton.find(name) >= 0; ++k) {
      name.assign(leaf.name, 0, 56);
      name.append("_end").append(std::to_string(k));
    }
    skeleton.joints.push_back({name, int(j), leaf.position + step, 0.0});
    skeleton.rest_rotations.push_back(skeleton.rest_rotations[j]);
  }
  // Each tail right after its leaf: depth first, the order a reader gives the export's nodes
  // back in, so that the joints read again are these.
  std::vector<int> tail_of(n, -1), order;  // order: per joint, the one it was above
  for (std::size_t t = n; t < skeleton.joints.size(); ++t)
    tail_of[std::size_t(skeleton.joints[t].parent)] = int(t);
  for (std::size_t j = 0; j < n; ++j) {
    order.push_back(int(j));
    if (tail_of[j] >= 0) order.push_back(tail_of[j]);
  }
  std::vector<int> new_index(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_index[std::size_t(order[k])] = int(k);
  Skeleton sorted;
  for (const int old : order) {
    Joint joint = skeleton.joints[std::size_t(old)];
    if (joint.parent >= 0) joint.parent = new_index[std::size_t(joint.parent)];
    sorted.joints.push_back(joint);
    sorted.rest_rotations.push_back(skeleton.rest_rotations[std::size_t(old)]);
  }
  skeleton = std::move(sorted);
  for (auto& list : of_vertex)
    for (auto& entry : list) entry.second = new_index[std::size_t(entry.second)];

  rig.weights.vertices.resize(vertex_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    auto& list = of_vertex[v];
    std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    list.resize(std::min<std::size_t>(list.size(), kMaxInfluences));
    double total = 0.0;
    for (const auto& [w, joint] : list) total += w;
    VertexInfluences& influences = rig.weights.vertices[v];
    for (std::size_t k = 0; k < list.size(); ++k) {
      influences.joint[k] = list[k].second;
      influences.weight[k] = float(double(list[k].first) / total);
    }
  }
  if (const std::string problem = check_skin_weights(rig.weights, skeleton, vertex_count);
      !problem.empty())
    throw Error(ErrorKind::kInternal, where + "the file's skin came out wrong: " + problem);

  // The clips.
  std::unordered_map<std::string, std::size_t> motion_joint;
  for (std::size_t m = 0; m < motion.names.size(); ++m) motion_joint.emplace(motion.names[m], m);
  std::vector<int> source(skeleton.joints.size(), -1);  // per joint, the motion's; tails none
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (order[k] >= int(n)) continue;
    const auto found = motion_joint.find(file_skeleton.names[std::size_t(order[k])]);
    if (found != motion_joint.end()) source[k] = int(found->second);
  }
  const std::vector<glm::dmat4> rest_global = motion.names.empty()
                                                  ? std::vector<glm::dmat4>{}
                                                  : globals(motion.parents, motion.rest.data());
  std::vector<glm::dmat4> rest_inverse(rest_global.size());
  for (std::size_t m = 0; m < rest_global.size(); ++m)
    rest_inverse[m] = glm::inverse(rest_global[m]);

  const std::size_t joints = skeleton.joints.size();
  for (std::size_t a = 0; a < motion.animations.size(); ++a) {
    const SceneAnimation& animation = motion.animations[a];
    FileClip named;
    named.name = animation.name.empty() ? "animation " + std::to_string(a + 1) : animation.name;
    Clip& clip = named.clip;
    clip.frame_rate = animation.rate;
    clip.first_frame = 1;
    clip.last_frame = std::max(animation.frames, 1);
    std::vector<Track> tracks(joints);
    for (std::size_t j = 0; j < joints; ++j) tracks[j].joint = skeleton.joints[j].name;
    std::vector<char> moves(joints, 0);
    std::vector<glm::dmat4> skinning(joints);
    for (int f = 0; f < animation.frames; ++f) {
      const std::vector<glm::dmat4> global =
          globals(motion.parents, animation.local.data() + std::size_t(f) * motion.names.size());
      for (std::size_t j = 0; j < joints; ++j) {
        const int parent = skeleton.joints[j].parent;
        const glm::dmat4 above = parent < 0 ? glm::dmat4(1.0) : skinning[std::size_t(parent)];
        skinning[j] = source[j] >= 0
                          ? global[std::size_t(source[j])] * rest_inverse[std::size_t(source[j])]
                          : above;
        const glm::dmat4 local = glm::inverse(above) * skinning[j];
        const SceneJointPose parts = scene_joint_pose(local);
        const glm::dvec3& p = skeleton.joints[j].position;
        JointTransform value;
        value.rotation = parts.rotation;
        value.scale = parts.scale;
        value.translation = glm::dvec3(local * glm::dvec4(p, 1.0)) - p;
        moves[j] = moves[j] || !is_rest(value);
        tracks[j].keys.push_back({f + 1, value, Interpolation::kLinear});
      }
    }
    for (std::size_t j = 0; j < joints; ++j)
      if (moves[j]) clip.tracks.push_back(std::move(tracks[j]));
    if (const std::string problem = clip.validate(); !problem.empty())
      throw FileRigError(where + "animation '" + named.name + "' cannot be a clip: " + problem);
    rig.clips.push_back(std::move(named));
  }
  return rig;
}

}  // namespace a3d
