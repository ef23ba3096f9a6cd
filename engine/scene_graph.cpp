#include "engine/scene_graph.h"

#include "engine/lowercase.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <glm/common.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>
#include <map>
#include <set>
#include <unordered_map>

namespace a3d {

namespace {

std::string plural(std::size_t count, const std::string& noun) {
  if (count == 1) return "1 " + noun;
  const std::string word = noun == "vertex"       ? "vertices"
                           : noun.ends_with("sh") ? noun + "es"
                                                  : noun + "s";
  return std::to_string(count) + " " + word;
}

bool finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

class GraphConverter {
 public:
  GraphConverter(const SceneGraph& graph, const std::filesystem::path& file, MeshWarnings& warnings)
      : graph_(graph), file_(file), warnings_(warnings) {}

  ImportedScene convert() {
    collect_nodes();
    std::vector<bool> emitted(graph_.meshes.size(), false);
    for (const int node : nodes_) {
      for (const unsigned index : graph_.nodes[std::size_t(node)].meshes) {
        if (index >= graph_.meshes.size())
          fail("a node names mesh " + std::to_string(index) + " of " +
               std::to_string(graph_.meshes.size()));
        const SceneGraphMesh& mesh = graph_.meshes[index];
        // A skinned mesh's place is set by its bones, so a second node showing it would only
        // add a copy in the same place.
        if (!mesh.bones.empty() && emitted[index]) continue;
        add_mesh(mesh, index, node, node_name_of(node));
        emitted[index] = true;
      }
    }
    // A mesh no node shows is still the file's geometry (some loaders leave it so).
    for (unsigned index = 0; index < graph_.meshes.size(); ++index)
      if (!emitted[index]) add_mesh(graph_.meshes[index], index, -1, "");
    finish_mesh();
    ImportedScene result;
    result.mesh = std::move(mesh_);
    std::unordered_map<int, int> joint_of_node;
    result.skeleton = build_skeleton(&joint_of_node);
    result.skeleton.weights = skin_weights(joint_of_node, result.mesh.positions.size());
    result.look = std::move(look_);
    return result;
  }

  SceneMotion convert_motion() {
    collect_nodes();
    std::set<int> moved;  // the joints: bones and animated nodes
    for (const SceneGraphMesh& mesh : graph_.meshes)
      for (const SceneGraphBone& bone : mesh.bones)
        if (const int node = node_named(bone.name); node >= 0) moved.insert(joint_of(node));
    for (const SceneGraphAnimation& animation : graph_.animations) {
      for (const SceneGraphChannel& channel : animation.channels) {
        const int node = node_named(channel.node);
        // An animated mesh node (a prop's box) is no joint of the skeleton.
        if (node >= 0 && graph_.nodes[std::size_t(node)].meshes.empty())
          moved.insert(joint_of(node));
      }
    }
    moved.erase(-1);
    SceneMotion motion;
    if (moved.empty()) return motion;
    const std::vector<int> joints = joint_nodes(moved);
    std::unordered_map<int, int> index_of;
    for (const int node : joints) {
      const int index = int(motion.names.size());
      index_of.emplace(node, index);
      motion.names.push_back(name_of(node));
      int above = parent_.at(node);
      while (above >= 0 && !index_of.count(above)) above = parent_.at(above);
      motion.parents.push_back(above < 0 ? -1 : index_of.at(above));
    }
    // Per joint, the nodes whose local transforms make its own: from below its parent joint
    // (or the scene's root, for the root joint) down to it, top first.
    std::vector<std::vector<int>> folded(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const int stop = motion.parents[j] < 0 ? -1 : joints[std::size_t(motion.parents[j])];
      for (int node = joints[j]; node != stop; node = parent_.at(node)) folded[j].push_back(node);
      std::reverse(folded[j].begin(), folded[j].end());
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      glm::dmat4 local(1.0);
      for (const int node : folded[j]) local *= graph_.nodes[std::size_t(node)].local;
      motion.rest.push_back(scene_joint_pose(local));
    }
    for (const SceneGraphAnimation& animation : graph_.animations)
      motion.animations.push_back(sample(animation, folded, index_of));
    return motion;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw MeshReadError(file_, 0, problem);
  }
  void warn(const std::string& message) { warnings_.push_back(located_message(file_, 0, message)); }

  const std::string& name_of(int node) const { return graph_.nodes[std::size_t(node)].name; }

  // The nodes below the root, depth first, parents first; their global transforms.
  void collect_nodes() {
    if (graph_.nodes.empty()) fail("the file holds no scene");
    std::vector<std::pair<int, int>> stack{{0, -1}};  // (node, parent)
    while (!stack.empty()) {
      const auto [node, parent] = stack.back();
      stack.pop_back();
      if (node < 0 || std::size_t(node) >= graph_.nodes.size()) fail("a node has a missing child");
      // A corrupt file could link a node twice; walking it again would never end.
      if (global_.count(node)) fail("the node hierarchy has a cycle at '" + name_of(node) + "'");
      const glm::dmat4 parent_global = parent < 0 ? glm::dmat4(1.0) : global_.at(parent);
      global_.emplace(node, parent_global * graph_.nodes[std::size_t(node)].local);
      parent_.emplace(node, parent);
      nodes_.push_back(node);
      first_named_.emplace(name_of(node), node);
      const std::vector<int>& children = graph_.nodes[std::size_t(node)].children;
      for (auto child = children.rbegin(); child != children.rend(); ++child)
        stack.emplace_back(*child, node);
    }
  }

  // The first node of that name in depth-first order, as assimp's own lookup finds it; -1.
  int node_named(const std::string& name) const {
    const auto found = first_named_.find(name);
    return found == first_named_.end() ? -1 : found->second;
  }

  bool is_pivot_helper(int node) const {
    return name_of(node).find("$AssimpFbx$") != std::string::npos;
  }

  // The joint a node stands for: itself, or for a pivot helper the first node below it in its
  // chain that is not one (the helpers of joint `Hips` are `Hips_$AssimpFbx$_Translation`, ...).
  int joint_of(int node) const {
    while (node >= 0 && is_pivot_helper(node)) {
      const std::vector<int>& children = graph_.nodes[std::size_t(node)].children;
      node = children.empty() ? -1 : children.front();
    }
    return node;
  }

  // The lowest common ancestor of `nodes` (not empty) in the node hierarchy, and the nodes
  // from each of them up to it, it included: the one tree they make.
  int lowest_common_ancestor(const std::set<int>& nodes) const {
    auto path_from_root = [&](int node) {
      std::vector<int> path;
      for (; node >= 0; node = parent_.at(node)) path.push_back(node);
      std::reverse(path.begin(), path.end());
      return path;
    };
    std::vector<int> common = path_from_root(*nodes.begin());
    for (const int node : nodes) {
      const std::vector<int> path = path_from_root(node);
      std::size_t shared = 0;
      while (shared < common.size() && shared < path.size() && common[shared] == path[shared])
        ++shared;
      common.resize(shared);
    }
    return common.back();  // every path starts at the root, so one is shared
  }
  std::set<int> nodes_up_to(const std::set<int>& nodes, int top) const {
    std::set<int> kept{top};
    for (const int node : nodes)
      for (int at = node; at != top; at = parent_.at(at)) kept.insert(at);
    return kept;
  }

  // The mesh-free nodes below `from` added to `kept` (bone tails), but for those already in it
  // when `skip_kept`.
  void add_tails(const std::set<int>& from, std::set<int>& kept, bool skip_kept) const {
    std::vector<int> stack(from.begin(), from.end());
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      for (const int child : graph_.nodes[std::size_t(node)].children) {
        if (!graph_.nodes[std::size_t(child)].meshes.empty() || (skip_kept && kept.count(child)))
          continue;
        kept.insert(child);
        stack.push_back(child);
      }
    }
  }

  // The joints, parents first: the moved nodes, the nodes between them and their lowest
  // common ancestor, and the mesh-free nodes below a moved one; pivot helpers left out.
  std::vector<int> joint_nodes(const std::set<int>& moved) const {
    std::set<int> kept = nodes_up_to(moved, lowest_common_ancestor(moved));
    add_tails(moved, kept, true);
    std::vector<int> joints;
    for (const int node : nodes_)
      if (kept.count(node) && !is_pivot_helper(node)) joints.push_back(node);
    return joints;
  }

  // A channel's value at `time` (ticks): linear between keys, held before the first and
  // after the last.
  template <typename Value, typename Blend>
  static Value key_at(const std::vector<SceneGraphKey<Value>>& keys, double time, Value fallback,
                      Blend blend) {
    if (keys.empty()) return fallback;
    if (time <= keys[0].time) return keys[0].value;
    for (std::size_t k = 1; k < keys.size(); ++k) {
      if (time > keys[k].time) continue;
      const double span = keys[k].time - keys[k - 1].time;
      const double t = span > 0.0 ? (time - keys[k - 1].time) / span : 1.0;
      return blend(keys[k - 1].value, keys[k].value, t);
    }
    return keys.back().value;
  }

  SceneAnimation sample(const SceneGraphAnimation& animation,
                        const std::vector<std::vector<int>>& folded,
                        const std::unordered_map<int, int>& index_of) const {
    SceneAnimation result;
    result.name = animation.name;
    // Ticks of a frame or coarser are the file's frames; finer ones (milliseconds) state none.
    const double ticks = animation.ticks_per_second > 0.0 ? animation.ticks_per_second : 25.0;
    result.rate = ticks <= 240.0 ? ticks : 30.0;
    const double seconds = std::isfinite(animation.duration) && animation.duration > 0.0
                               ? animation.duration / ticks
                               : 0.0;
    constexpr double kMostSeconds = 24.0 * 3600.0;  // a damaged duration must not fill memory
    if (seconds > kMostSeconds)
      fail("animation '" + result.name + "' lasts " + std::to_string(seconds) + " s");
    result.frames = int(std::floor(seconds * result.rate + 1e-6)) + 1;
    constexpr double kMostSamples = 2e7;  // joint-frames: hours of a full body at 60 fps
    if (double(result.frames) * double(folded.size()) > kMostSamples)
      fail("animation '" + result.name +
           "' is too long to sample: " + std::to_string(result.frames) + " frames of " +
           std::to_string(folded.size()) + " joints");
    std::unordered_map<int, const SceneGraphChannel*> channel_of;
    std::set<int> animated;
    for (const SceneGraphChannel& channel : animation.channels) {
      const int node = node_named(channel.node);
      if (node < 0) continue;
      channel_of.emplace(node, &channel);
      if (const auto found = index_of.find(joint_of(node)); found != index_of.end())
        animated.insert(found->second);
    }
    result.joints = int(animated.size());
    const std::size_t count = folded.size();
    result.local.resize(std::size_t(result.frames) * count);
    auto lerp = [](const glm::dvec3& a, const glm::dvec3& b, double t) { return a + (b - a) * t; };
    auto slerp = [](const glm::dquat& a, const glm::dquat& b, double t) {
      return glm::slerp(a, b, t);
    };
    for (int frame = 0; frame < result.frames; ++frame) {
      const double time = double(frame) / result.rate * ticks;
      for (std::size_t j = 0; j < count; ++j) {
        glm::dmat4 local(1.0);
        for (const int node : folded[j]) {
          const auto found = channel_of.find(node);
          if (found == channel_of.end()) {
            local *= graph_.nodes[std::size_t(node)].local;
            continue;
          }
          const SceneGraphChannel& ch = *found->second;
          const SceneJointPose& rest = graph_.nodes[std::size_t(node)].rest;
          SceneJointPose pose;
          pose.translation = key_at(ch.positions, time, rest.translation, lerp);
          pose.rotation = glm::normalize(key_at(ch.rotations, time, rest.rotation, slerp));
          pose.scale = key_at(ch.scales, time, rest.scale, lerp);
          local *= scene_joint_matrix(pose);
        }
        const SceneJointPose pose = scene_joint_pose(local);
        if (!finite(pose.translation) || !finite(pose.scale) ||
            !std::isfinite(pose.rotation.w + pose.rotation.x + pose.rotation.y + pose.rotation.z))
          fail("animation '" + result.name + "' moves joint '" + name_of(folded[j].back()) +
               "' by a key that is not a finite number");
        result.local[std::size_t(frame) * count + j] = pose;
      }
    }
    return result;
  }

  void add_mesh(const SceneGraphMesh& mesh, unsigned index, int node,
                const std::string& node_name) {
    const glm::dmat4 node_global = node >= 0 ? global_.at(node) : glm::dmat4(1.0);
    const std::string label =
        "mesh " + std::to_string(index) + (mesh.name.empty() ? "" : " '" + mesh.name + "'");
    const std::size_t base = positions_.size();
    const std::size_t count = mesh.positions.size();
    mesh_nodes_.push_back({base, count, node});

    // Per vertex, the transform that places it: its node's, or its bones' blend.
    std::vector<glm::dmat4> placement(count, node_global);
    if (!mesh.bones.empty()) skin(mesh, label, base, placement);
    for (std::size_t v = 0; v < count; ++v) {
      const glm::dvec3 placed(placement[v] * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0));
      if (!finite(placed))
        fail(label + ": vertex " + std::to_string(v) +
             " has a coordinate that is not a finite number");
      positions_.push_back(glm::vec3(placed));
    }

    const bool colored = !mesh.colors.empty();
    meshes_with_colours_ += colored ? 1 : 0;
    ++meshes_;
    for (std::size_t v = 0; v < count; ++v) {
      const glm::vec4 c = colored ? mesh.colors[v] : glm::vec4(1.0f);
      colours_.push_back(glm::clamp(glm::vec3(c), 0.0f, 1.0f));
      alphas_.push_back(std::isfinite(c.a) ? std::clamp(c.a, 0.0f, 1.0f) : 1.0f);
    }
    const std::size_t first_triangle = mesh_.triangles.size();
    for (const auto& tri : mesh.triangles) {
      for (const std::uint32_t corner : tri)
        if (corner >= count)
          fail(label + ": a face uses vertex " + std::to_string(corner) + " of " +
               std::to_string(count));
      mesh_.triangles.push_back({int(base + tri[0]), int(base + tri[1]), int(base + tri[2])});
    }
    lines_and_points_ += mesh.lines_and_points;
    polygons_left_ += mesh.polygons_left;
    add_look(mesh, node_name, placement, base, first_triangle);
  }

  // The mesh's part of MeshLook: its normals placed as its positions are, its texture
  // coordinates, its material, and its range.
  void add_look(const SceneGraphMesh& mesh, const std::string& node_name,
                const std::vector<glm::dmat4>& placement, std::size_t base,
                std::size_t first_triangle) {
    const std::size_t count = mesh.positions.size();
    const std::size_t end = positions_.size();
    // A mesh without normals gets area-weighted ones from its own triangles, so that the file's
    // normals elsewhere are kept.
    std::vector<glm::dvec3> sums(count, glm::dvec3(0.0));
    for (std::size_t t = first_triangle; t < mesh_.triangles.size(); ++t) {
      const auto& tri = mesh_.triangles[t];
      const glm::dvec3 a(positions_[std::size_t(tri[0])]), b(positions_[std::size_t(tri[1])]),
          c(positions_[std::size_t(tri[2])]);
      for (int corner : tri) sums[std::size_t(corner) - base] += glm::cross(b - a, c - a);
    }
    const bool has_normals = mesh.normals.size() == count && count > 0;
    meshes_with_normals_ += has_normals ? 1 : 0;
    glm::dmat4 last(0.0);
    glm::dmat3 normal_matrix(1.0);
    for (std::size_t v = 0; v < count; ++v) {
      glm::dvec3 n = sums[v];
      if (has_normals) {
        if (placement[v] != last) {  // one inverse per node, one per blend of bones
          last = placement[v];
          normal_matrix = glm::transpose(glm::inverse(glm::dmat3(last)));
        }
        const glm::dvec3 file_normal = normal_matrix * glm::dvec3(mesh.normals[v]);
        if (finite(file_normal) && glm::length(file_normal) > 1e-12) n = file_normal;
      }
      const double length = glm::length(n);
      normals_.push_back(length > 0.0 && std::isfinite(length) ? glm::vec3(n / length)
                                                               : glm::vec3(0.0f, 1.0f, 0.0f));
    }
    add_tangents(mesh, placement);
    int sets = 0;
    for (std::size_t k = 0; k < mesh.uvs.size(); ++k)
      if (!mesh.uvs[k].empty()) sets = int(k) + 1;
    if (std::size_t(sets) > look_.uvs.size()) look_.uvs.resize(std::size_t(sets));
    for (std::size_t k = 0; k < look_.uvs.size(); ++k) {
      std::vector<glm::vec2>& set = look_.uvs[k];
      set.resize(base, glm::vec2(0.0f));  // a set the meshes before did not have
      const bool has = k < mesh.uvs.size() && mesh.uvs[k].size() == count;
      for (std::size_t v = 0; v < count; ++v) {
        const glm::vec2 uv = has ? mesh.uvs[k][v] : glm::vec2(0.0f);
        set.push_back(std::isfinite(uv.x) && std::isfinite(uv.y) ? uv : glm::vec2(0.0f));
      }
    }
    SourceMesh part;
    part.name = mesh.name;
    part.node_name = node_name;
    part.material = material_for(mesh.material);
    part.first_vertex = int(base);
    part.vertex_count = int(end - base);
    part.first_triangle = int(first_triangle);
    part.triangle_count = int(mesh_.triangles.size() - first_triangle);
    part.uv_sets = sets;
    look_.meshes.push_back(std::move(part));
  }

  // The node's name as the file has it: assimp names a glTF node without one by its place
  // ("nodes[4]"), which is no name of the file's (and other readers then name it after its
  // mesh, as an export of "" makes them do).
  std::string node_name_of(int node) const {
    const std::string_view name = name_of(node);
    const std::string extension = scene_file_extension(file_);
    if ((extension == ".glb" || extension == ".gltf") && name.starts_with("nodes[") &&
        name.ends_with("]") && name.size() > 7 &&
        std::all_of(name.begin() + 6, name.end() - 1,
                    [](char c) { return std::isdigit((unsigned char)c); }))
      return "";
    return std::string(name);
  }

  // The mesh's tangents turned as its positions are, with the bitangent's side as glTF's w.
  // A tangent that is not a direction gets one across the normal, so the vector stays unit.
  void add_tangents(const SceneGraphMesh& mesh, const std::vector<glm::dmat4>& placement) {
    const std::size_t count = mesh.positions.size();
    const bool has = mesh.tangents.size() == count && mesh.bitangents.size() == count && count > 0;
    meshes_with_tangents_ += has ? 1 : 0;
    const std::size_t base = normals_.size() - count;
    for (std::size_t v = 0; v < count && has; ++v) {
      const glm::dmat3 turn(placement[v]);
      const glm::dvec3 n(normals_[base + v]);
      glm::dvec3 t = turn * glm::dvec3(mesh.tangents[v]);
      const glm::dvec3 b = turn * glm::dvec3(mesh.bitangents[v]);
      t -= glm::dot(t, n) * n;  // across the normal, as glTF's tangent frame is
      if (!finite(t) || glm::length(t) < 1e-12)
        t = glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
      t = glm::normalize(t);
      const double side = glm::dot(glm::cross(n, t), b);
      tangents_.emplace_back(glm::vec3(t), side < 0.0 ? -1.0f : 1.0f);
    }
  }

  // The MeshLook material for the graph's material `index`, taken on first use; -1 for none.
  int material_for(int index) {
    if (index < 0 || std::size_t(index) >= graph_.materials.size()) return -1;
    if (const auto found = material_of_.find(index); found != material_of_.end())
      return found->second;
    MeshMaterial material = graph_.materials[std::size_t(index)];
    for (MeshTextureRef* ref : {&material.base_color_texture, &material.metallic_roughness_texture,
                                &material.normal_texture, &material.emissive_texture})
      ref->texture = texture_for(ref->texture);
    const int ours = int(look_.materials.size());
    look_.materials.push_back(std::move(material));
    material_of_.emplace(index, ours);
    return ours;
  }

  // The MeshLook texture for the graph's image `index`, taken once; -1 when it is left out.
  int texture_for(int index) {
    if (index < 0 || std::size_t(index) >= graph_.images.size()) return -1;
    if (const auto found = texture_of_.find(index); found != texture_of_.end())
      return found->second;
    const SceneGraphImage& image = graph_.images[std::size_t(index)];
    int& ours = texture_of_[index];
    ours = -1;
    if (!image.problem.empty()) {
      warn(image.problem);
      return ours;
    }
    ours = int(look_.textures.size());
    look_.textures.push_back(image.texture);
    return ours;
  }

  // Linear blend skinning at the node pose: the same transforms the bones are drawn with.
  void skin(const SceneGraphMesh& mesh, const std::string& label, std::size_t base,
            std::vector<glm::dmat4>& placement) {
    const std::size_t count = mesh.positions.size();
    std::vector<glm::dmat4> blend(count, glm::dmat4(0.0));
    std::vector<double> total(count, 0.0);
    for (const SceneGraphBone& bone : mesh.bones) {
      bone_names_.insert(bone.name);
      const int node = node_named(bone.name);
      if (node < 0) {
        warn(label + ": bone '" + bone.name +
             "' names no node of the scene; its weights are ignored");
        continue;
      }
      const glm::dmat4 transform = global_.at(node) * bone.offset;
      for (const auto& [vertex, weight] : bone.weights) {
        if (vertex >= count)
          fail(label + ": bone '" + bone.name + "' weighs vertex " + std::to_string(vertex) +
               " of " + std::to_string(count));
        if (!std::isfinite(weight) || weight <= 0.0f) continue;
        blend[vertex] += double(weight) * transform;
        total[vertex] += weight;
        bone_weights_.push_back({base + vertex, node, weight});
      }
    }
    std::size_t unweighted = 0;
    for (std::size_t v = 0; v < count; ++v) {
      if (total[v] > 0.0) {
        placement[v] = blend[v] / total[v];
      } else {
        ++unweighted;  // placed by the mesh's node, as placement already holds
      }
    }
    if (unweighted > 0)
      warn(label + ": " + plural(unweighted, "vertex") +
           " carry no bone weight and were placed by the mesh's node instead");
  }

  void finish_mesh() {
    mesh_.positions = std::move(positions_);
    if (meshes_with_normals_ > 0) look_.normals = std::move(normals_);
    if (meshes_ > 0 && meshes_with_tangents_ == meshes_ && meshes_with_normals_ == meshes_)
      look_.tangents = std::move(tangents_);
    // Colours only mean something when every part has them; white fill-ins would lie.
    if (meshes_ > 0 && meshes_with_colours_ == meshes_) {
      mesh_.colors = std::move(colours_);
      if (std::any_of(alphas_.begin(), alphas_.end(), [](float a) { return a < 1.0f; }))
        look_.color_alpha = std::move(alphas_);
    } else if (meshes_with_colours_ > 0) {
      warn("vertex colours left out: " + plural(meshes_with_colours_, "mesh") + " of " +
           std::to_string(meshes_) + " have them");
    }
    if (lines_and_points_ > 0)
      warn(plural(lines_and_points_, "line or point") + " ignored: only triangles make a surface");
    if (polygons_left_ > 0)
      warn(plural(polygons_left_, "polygon") + " that could not be split into triangles ignored");
    if (mesh_.triangles.empty()) {
      fail("no triangles: the file has " + plural(graph_.meshes.size(), "mesh") + " with " +
           plural(mesh_.positions.size(), "vertex") + " and no triangles" +
           (lines_and_points_ > 0 ? " (only lines or points)" : "") +
           "; Animate3D needs a surface mesh");
    }
  }

  // `joint_of_node` receives each joint's node.
  FileSkeleton build_skeleton(std::unordered_map<int, int>* joint_of_node) const {
    std::set<int> bones;
    for (const std::string& name : bone_names_)
      if (const int node = node_named(name); node >= 0) bones.insert(node);
    if (bones.empty()) return {};

    const int top = lowest_common_ancestor(bones);
    std::set<int> kept = nodes_up_to(bones, top);
    // Bone tails: mesh-free nodes below a bone mark where its limb ends.
    add_tails(bones, kept, false);

    FileSkeleton skeleton;
    std::unordered_map<int, int> index_of;
    // nodes_ is in depth-first order from the root, so parents come before children.
    for (const int node : nodes_) {
      if (!kept.count(node)) continue;
      const int index = int(skeleton.names.size());
      index_of.emplace(node, index);
      skeleton.names.push_back(name_of(node));
      skeleton.parents.push_back(node == top ? -1 : index_of.at(parent_.at(node)));
      skeleton.positions.push_back(glm::dvec3(global_.at(node)[3]));
      skeleton.rotations.push_back(scene_joint_pose(global_.at(node)).rotation);
    }
    *joint_of_node = std::move(index_of);
    return skeleton;
  }

  // The skin on the joints (FileSkeleton::weights): the bones' weights normalised per vertex,
  // and the vertices no bone weighs hung from the nearest joint at or above their mesh's node.
  std::vector<FileBoneWeight> skin_weights(const std::unordered_map<int, int>& joint_of_node,
                                           std::size_t vertices) const {
    std::vector<std::vector<std::pair<int, double>>> of_vertex(vertices);
    for (const BoneWeight& w : bone_weights_) {
      const auto found = joint_of_node.find(w.node);
      if (found == joint_of_node.end()) continue;
      auto& list = of_vertex[w.vertex];
      auto same = std::find_if(list.begin(), list.end(),
                               [&](const auto& entry) { return entry.first == found->second; });
      if (same == list.end())
        list.emplace_back(found->second, double(w.weight));
      else
        same->second += double(w.weight);  // a bone listed twice
    }
    for (const MeshNode& range : mesh_nodes_) {
      int node = range.node;
      while (node >= 0 && !joint_of_node.count(node)) node = parent_.at(node);
      if (node < 0) continue;
      for (std::size_t v = range.base; v < range.base + range.count; ++v)
        if (of_vertex[v].empty()) of_vertex[v].emplace_back(joint_of_node.at(node), 1.0);
    }
    std::vector<FileBoneWeight> weights;
    for (std::size_t v = 0; v < of_vertex.size(); ++v) {
      auto& list = of_vertex[v];
      std::sort(list.begin(), list.end());
      double total = 0.0;
      for (const auto& entry : list) total += entry.second;
      for (const auto& entry : list)
        weights.push_back({std::uint32_t(v), entry.first, float(entry.second / total)});
    }
    return weights;
  }

  struct BoneWeight {
    std::size_t vertex;  // of the whole mesh
    int node;            // the bone's
    float weight;
  };
  struct MeshNode {
    std::size_t base, count;  // the mesh's vertices
    int node;                 // the node that shows it; -1 for none
  };

  const SceneGraph& graph_;
  const std::filesystem::path& file_;
  MeshWarnings& warnings_;
  std::vector<int> nodes_;  // depth-first, parents first
  std::unordered_map<int, glm::dmat4> global_;
  std::unordered_map<int, int> parent_;
  std::unordered_map<std::string, int> first_named_;
  std::set<std::string> bone_names_;
  std::vector<BoneWeight> bone_weights_;
  std::vector<MeshNode> mesh_nodes_;
  RawMesh mesh_;
  std::vector<glm::vec3> positions_;
  std::vector<glm::vec3> colours_;
  std::vector<float> alphas_;
  std::vector<glm::vec3> normals_;
  MeshLook look_;
  std::unordered_map<int, int> material_of_;  // the graph's index to look_'s
  std::unordered_map<int, int> texture_of_;   // the graph's image to look_'s, or -1
  std::size_t meshes_with_normals_ = 0;
  std::vector<glm::vec4> tangents_;
  std::size_t meshes_with_tangents_ = 0;
  std::size_t meshes_ = 0;
  std::size_t meshes_with_colours_ = 0;
  std::size_t lines_and_points_ = 0;
  std::size_t polygons_left_ = 0;
};

}  // namespace

ImportedScene imported_scene_from(const SceneGraph& graph, const std::filesystem::path& file,
                                  MeshWarnings& warnings) {
  return GraphConverter(graph, file, warnings).convert();
}

SceneMotion scene_motion_from(const SceneGraph& graph, const std::filesystem::path& file,
                              MeshWarnings& warnings) {
  return GraphConverter(graph, file, warnings).convert_motion();
}

std::string image_mime_type(std::string_view bytes, const std::string& kind) {
  if (bytes.starts_with("\x89PNG\r\n\x1a\n")) return "image/png";
  if (bytes.starts_with("\xff\xd8\xff")) return "image/jpeg";
  if (bytes.starts_with("BM")) return "image/bmp";
  if (bytes.starts_with("GIF8")) return "image/gif";
  if (bytes.starts_with("8BPS")) return "image/vnd.adobe.photoshop";
  if (kind == "tga" || kind == ".tga") return "image/x-tga";
  return "";
}

std::string percent_decoded(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size() && std::isxdigit((unsigned char)text[i + 1]) &&
        std::isxdigit((unsigned char)text[i + 2])) {
      out.push_back(char(std::stoi(text.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

std::string scene_file_extension(const std::filesystem::path& file) {
  const std::string name = lowercase(file.filename().string());
  if (name.ends_with(".mesh.xml")) return ".mesh.xml";
  return lowercase(file.extension().string());
}

std::string scene_format_name(const std::filesystem::path& file) {
  static const std::map<std::string, std::string> kNames = {{".glb", "binary glTF"},
                                                            {".gltf", "glTF"},
                                                            {".fbx", "FBX"},
                                                            {".dae", "COLLADA"},
                                                            {".zae", "COLLADA archive"},
                                                            {".x", "DirectX"},
                                                            {".smd", "Source SMD"},
                                                            {".ms3d", "MilkShape 3D"},
                                                            {".ply", "PLY"},
                                                            {".stl", "STL"},
                                                            {".iqm", "Inter-Quake Model"},
                                                            {".b3d", "Blitz3D"},
                                                            {".md5mesh", "Doom 3 MD5"},
                                                            {".3ds", "3D Studio"},
                                                            {".lwo", "LightWave"},
                                                            {".ase", "3ds Max ASCII"},
                                                            {".mesh.xml", "Ogre XML"},
                                                            {".blend", "Blender"}};
  const std::string extension = scene_file_extension(file);
  const auto found = kNames.find(extension);
  return found == kNames.end() ? extension : found->second;
}

}  // namespace a3d
