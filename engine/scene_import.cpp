#include "engine/scene_import.h"

#include "engine/assimp_api.h"
#include "engine/shared_library.h"

#include <assimp/GltfMaterial.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <functional>
#include <glm/common.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>
#include <limits>
#include <map>
#include <new>
#include <set>
#include <system_error>
#include <type_traits>
#include <unordered_map>

namespace a3d {

namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string extension_of(const std::filesystem::path& file) {
  return lowercase(file.extension().string());
}

// For messages: what the user would call the format.
std::string format_name(const std::string& extension) {
  static const std::map<std::string, std::string> kNames = {
      {".glb", "binary glTF"}, {".gltf", "glTF"},           {".fbx", "FBX"},
      {".dae", "COLLADA"},     {".zae", "COLLADA archive"}, {".x", "DirectX"},
      {".smd", "Source SMD"},  {".ms3d", "MilkShape 3D"},   {".ply", "PLY"},
      {".stl", "STL"}};
  const auto found = kNames.find(extension);
  return found == kNames.end() ? extension : found->second;
}

std::string plural(std::size_t count, const std::string& noun) {
  if (count == 1) return "1 " + noun;
  const std::string word = noun == "vertex"       ? "vertices"
                           : noun.ends_with("sh") ? noun + "es"
                                                  : noun + "s";
  return std::to_string(count) + " " + word;
}

glm::dmat4 to_glm(const aiMatrix4x4& m) {
  // aiMatrix4x4 is row-major (a1..a4 the first row); glm indexes [column][row].
  glm::dmat4 result;
  const ai_real* rows[4] = {&m.a1, &m.b1, &m.c1, &m.d1};
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) result[column][row] = rows[row][column];
  return result;
}

glm::dvec3 transform_point(const glm::dmat4& m, const aiVector3D& v) {
  return glm::dvec3(m * glm::dvec4(v.x, v.y, v.z, 1.0));
}

bool finite(const glm::dvec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

class SceneConverter {
 public:
  SceneConverter(const aiScene& scene, const std::filesystem::path& file, MeshWarnings& warnings)
      : scene_(scene), file_(file), warnings_(warnings) {}

  // `images_beside`: whether images the file names (not embedded) are read from beside it;
  // a file read from bytes has no folder to look in.
  ImportedScene convert(bool images_beside) {
    images_beside_ = images_beside;
    if (scene_.mRootNode == nullptr) fail("the file holds no scene");
    collect_nodes(scene_.mRootNode, nullptr, glm::dmat4(1.0));
    std::vector<bool> emitted(scene_.mNumMeshes, false);
    for (const aiNode* node : nodes_) {
      for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const unsigned index = node->mMeshes[k];
        if (index >= scene_.mNumMeshes)
          fail("a node names mesh " + std::to_string(index) + " of " +
               std::to_string(scene_.mNumMeshes));
        if (scene_.mMeshes[index] == nullptr) fail("mesh " + std::to_string(index) + " is missing");
        const aiMesh& mesh = *scene_.mMeshes[index];
        // A skinned mesh's place is set by its bones, so a second node showing it would only
        // add a copy in the same place.
        if (mesh.mNumBones > 0 && emitted[index]) continue;
        add_mesh(mesh, index, node, node_name_of(*node));
        emitted[index] = true;
      }
    }
    // A mesh no node shows is still the file's geometry (some loaders leave it so).
    for (unsigned index = 0; index < scene_.mNumMeshes; ++index) {
      if (!emitted[index] && scene_.mMeshes[index] != nullptr)
        add_mesh(*scene_.mMeshes[index], index, nullptr, "");
    }
    finish_mesh();
    ImportedScene result;
    result.mesh = std::move(mesh_);
    std::unordered_map<const aiNode*, int> joint_of_node;
    result.skeleton = build_skeleton(&joint_of_node);
    result.skeleton.weights = skin_weights(joint_of_node, result.mesh.positions.size());
    result.look = std::move(look_);
    return result;
  }

  SceneMotion convert_motion() {
    if (scene_.mRootNode == nullptr) fail("the file holds no scene");
    collect_nodes(scene_.mRootNode, nullptr, glm::dmat4(1.0));
    std::set<const aiNode*> moved;  // the joints: bones and animated nodes
    for (unsigned m = 0; m < scene_.mNumMeshes; ++m) {
      const aiMesh* mesh = scene_.mMeshes[m];
      if (mesh == nullptr) continue;
      for (unsigned b = 0; b < mesh->mNumBones; ++b)
        if (mesh->mBones[b] != nullptr)
          if (const aiNode* node = node_named(mesh->mBones[b]->mName)) moved.insert(joint_of(node));
    }
    for (unsigned a = 0; a < scene_.mNumAnimations; ++a) {
      const aiAnimation* animation = scene_.mAnimations[a];
      if (animation == nullptr) fail("animation " + std::to_string(a) + " is missing");
      for (unsigned c = 0; c < animation->mNumChannels; ++c) {
        const aiNodeAnim* channel = animation->mChannels[c];
        if (channel == nullptr) fail("a channel of animation " + std::to_string(a) + " is missing");
        const aiNode* node = node_named(channel->mNodeName);
        // An animated mesh node (a prop's box) is no joint of the skeleton.
        if (node != nullptr && node->mNumMeshes == 0) moved.insert(joint_of(node));
      }
    }
    moved.erase(nullptr);
    SceneMotion motion;
    if (moved.empty()) return motion;
    const std::vector<const aiNode*> joints = joint_nodes(moved);
    std::unordered_map<const aiNode*, int> index_of;
    for (const aiNode* node : joints) {
      const int index = int(motion.names.size());
      index_of.emplace(node, index);
      motion.names.push_back(node->mName.C_Str());
      const aiNode* above = parent_.at(node);
      while (above != nullptr && !index_of.count(above)) above = parent_.at(above);
      motion.parents.push_back(above == nullptr ? -1 : index_of.at(above));
    }
    // Per joint, the nodes whose local transforms make its own: from below its parent joint
    // (or the scene's root, for the root joint) down to it, top first.
    std::vector<std::vector<const aiNode*>> folded(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const aiNode* stop = motion.parents[j] < 0 ? nullptr : joints[std::size_t(motion.parents[j])];
      for (const aiNode* node = joints[j]; node != stop; node = parent_.at(node))
        folded[j].push_back(node);
      std::reverse(folded[j].begin(), folded[j].end());
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      glm::dmat4 local(1.0);
      for (const aiNode* node : folded[j]) local *= to_glm(node->mTransformation);
      motion.rest.push_back(decompose(local));
    }
    for (unsigned a = 0; a < scene_.mNumAnimations; ++a)
      motion.animations.push_back(sample(*scene_.mAnimations[a], folded, index_of));
    return motion;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw MeshReadError(file_, 0, problem);
  }
  void warn(const std::string& message) { warnings_.push_back(located_message(file_, 0, message)); }

  void collect_nodes(const aiNode* node, const aiNode* parent, const glm::dmat4& parent_global) {
    // A corrupt file could link a node twice; walking it again would never end.
    if (global_.count(node))
      fail("the node hierarchy has a cycle at '" + std::string(node->mName.C_Str()) + "'");
    const glm::dmat4 global = parent_global * to_glm(node->mTransformation);
    global_.emplace(node, global);
    parent_.emplace(node, parent);
    nodes_.push_back(node);
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      if (node->mChildren[c] == nullptr) fail("a node has a missing child");
      collect_nodes(node->mChildren[c], node, global);
    }
  }

  // The first node of that name, depth first, as assimp's own lookup (aiNode::FindNode, which
  // lives in the library, not its headers) does; nullptr when none.
  const aiNode* node_named(const aiString& name) const {
    const aiNode* node = find_node(scene_.mRootNode, name);
    return node && global_.count(node) ? node : nullptr;
  }

  static const aiNode* find_node(const aiNode* node, const aiString& name) {
    if (node->mName == name) return node;
    for (unsigned c = 0; c < node->mNumChildren; ++c)
      if (const aiNode* found = find_node(node->mChildren[c], name)) return found;
    return nullptr;
  }

  static bool is_pivot_helper(const aiNode* node) {
    return std::string_view(node->mName.C_Str()).find("$AssimpFbx$") != std::string_view::npos;
  }

  // The joint a node stands for: itself, or for a pivot helper the first node below it in its
  // chain that is not one (the helpers of joint `Hips` are `Hips_$AssimpFbx$_Translation`, ...).
  static const aiNode* joint_of(const aiNode* node) {
    while (node != nullptr && is_pivot_helper(node))
      node = node->mNumChildren > 0 ? node->mChildren[0] : nullptr;
    return node;
  }

  // The lowest common ancestor of `nodes` (not empty) in the node hierarchy, and the nodes
  // from each of them up to it, it included: the one tree they make.
  const aiNode* lowest_common_ancestor(const std::set<const aiNode*>& nodes) const {
    auto path_from_root = [&](const aiNode* node) {
      std::vector<const aiNode*> path;
      for (; node != nullptr; node = parent_.at(node)) path.push_back(node);
      std::reverse(path.begin(), path.end());
      return path;
    };
    std::vector<const aiNode*> common = path_from_root(*nodes.begin());
    for (const aiNode* node : nodes) {
      const std::vector<const aiNode*> path = path_from_root(node);
      std::size_t shared = 0;
      while (shared < common.size() && shared < path.size() && common[shared] == path[shared])
        ++shared;
      common.resize(shared);
    }
    return common.back();  // every path starts at the root, so one is shared
  }
  std::set<const aiNode*> nodes_up_to(const std::set<const aiNode*>& nodes,
                                      const aiNode* top) const {
    std::set<const aiNode*> kept{top};
    for (const aiNode* node : nodes)
      for (const aiNode* at = node; at != top; at = parent_.at(at)) kept.insert(at);
    return kept;
  }

  // The joints, parents first: the moved nodes, the nodes between them and their lowest
  // common ancestor, and the mesh-free nodes below a moved one; pivot helpers left out.
  std::vector<const aiNode*> joint_nodes(const std::set<const aiNode*>& moved) const {
    const aiNode* top = lowest_common_ancestor(moved);
    std::set<const aiNode*> kept = nodes_up_to(moved, top);
    std::vector<const aiNode*> stack(moved.begin(), moved.end());
    while (!stack.empty()) {
      const aiNode* node = stack.back();
      stack.pop_back();
      for (unsigned c = 0; c < node->mNumChildren; ++c) {
        const aiNode* child = node->mChildren[c];
        if (child->mNumMeshes > 0 || kept.count(child)) continue;
        kept.insert(child);
        stack.push_back(child);
      }
    }
    std::vector<const aiNode*> joints;
    for (const aiNode* node : nodes_)
      if (kept.count(node) && !is_pivot_helper(node)) joints.push_back(node);
    return joints;
  }

  static SceneJointPose decompose(const glm::dmat4& m) { return scene_joint_pose(m); }
  static glm::dmat4 compose(const SceneJointPose& pose) { return scene_joint_matrix(pose); }

  // A channel's value at `time` (ticks): linear between keys, held before the first and
  // after the last.
  template <typename Key, typename Value, typename Blend>
  static Value key_at(const Key* keys, unsigned count, double time, Value fallback, Blend blend) {
    if (keys == nullptr || count == 0) return fallback;
    if (time <= keys[0].mTime) return Value(keys[0].mValue);
    for (unsigned k = 1; k < count; ++k) {
      if (time > keys[k].mTime) continue;
      const double span = keys[k].mTime - keys[k - 1].mTime;
      const double t = span > 0.0 ? (time - keys[k - 1].mTime) / span : 1.0;
      return blend(Value(keys[k - 1].mValue), Value(keys[k].mValue), t);
    }
    return Value(keys[count - 1].mValue);
  }

  SceneAnimation sample(const aiAnimation& animation,
                        const std::vector<std::vector<const aiNode*>>& folded,
                        const std::unordered_map<const aiNode*, int>& index_of) const {
    SceneAnimation result;
    result.name = animation.mName.C_Str();
    // Ticks of a frame or coarser are the file's frames; finer ones (milliseconds) state none.
    const double ticks = animation.mTicksPerSecond > 0.0 ? animation.mTicksPerSecond : 25.0;
    result.rate = ticks <= 240.0 ? ticks : 30.0;
    const double seconds = std::isfinite(animation.mDuration) && animation.mDuration > 0.0
                               ? animation.mDuration / ticks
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
    std::unordered_map<const aiNode*, const aiNodeAnim*> channel_of;
    std::set<int> animated;
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
      const aiNode* node = node_named(animation.mChannels[c]->mNodeName);
      if (node == nullptr) continue;
      channel_of.emplace(node, animation.mChannels[c]);
      if (const auto found = index_of.find(joint_of(node)); found != index_of.end())
        animated.insert(found->second);
    }
    result.joints = int(animated.size());
    const std::size_t count = folded.size();
    result.local.resize(std::size_t(result.frames) * count);
    auto lerp = [](const aiVector3D& a, const aiVector3D& b, double t) {
      return aiVector3D(a + (b - a) * ai_real(t));
    };
    auto slerp = [](const aiQuaternion& a, const aiQuaternion& b, double t) {
      aiQuaternion out;
      aiQuaternion::Interpolate(out, a, b, ai_real(t));
      return out;
    };
    for (int frame = 0; frame < result.frames; ++frame) {
      const double time = double(frame) / result.rate * ticks;
      for (std::size_t j = 0; j < count; ++j) {
        glm::dmat4 local(1.0);
        for (const aiNode* node : folded[j]) {
          const auto found = channel_of.find(node);
          if (found == channel_of.end()) {
            local *= to_glm(node->mTransformation);
            continue;
          }
          const aiNodeAnim& ch = *found->second;
          aiVector3D rest_scale, rest_position;
          aiQuaternion rest_rotation;
          node->mTransformation.Decompose(rest_scale, rest_rotation, rest_position);
          const aiVector3D p =
              key_at(ch.mPositionKeys, ch.mNumPositionKeys, time, rest_position, lerp);
          const aiQuaternion r =
              key_at(ch.mRotationKeys, ch.mNumRotationKeys, time, rest_rotation, slerp);
          const aiVector3D k = key_at(ch.mScalingKeys, ch.mNumScalingKeys, time, rest_scale, lerp);
          SceneJointPose pose;
          pose.translation = {p.x, p.y, p.z};
          pose.rotation = glm::normalize(glm::dquat(r.w, r.x, r.y, r.z));
          pose.scale = {k.x, k.y, k.z};
          local *= compose(pose);
        }
        const SceneJointPose pose = decompose(local);
        if (!finite(pose.translation) || !finite(pose.scale) ||
            !std::isfinite(pose.rotation.w + pose.rotation.x + pose.rotation.y + pose.rotation.z))
          fail("animation '" + result.name + "' moves joint '" + folded[j].back()->mName.C_Str() +
               "' by a key that is not a finite number");
        result.local[std::size_t(frame) * count + j] = pose;
      }
    }
    return result;
  }

  void add_mesh(const aiMesh& mesh, unsigned index, const aiNode* node,
                const std::string& node_name) {
    const glm::dmat4 node_global = node ? global_.at(node) : glm::dmat4(1.0);
    const std::string label =
        "mesh " + std::to_string(index) +
        (mesh.mName.length ? " '" + std::string(mesh.mName.C_Str()) + "'" : "");
    if (mesh.mVertices == nullptr && mesh.mNumVertices > 0)
      fail(label + " has no vertex positions");
    const std::size_t base = positions_.size();
    const unsigned count = mesh.mNumVertices;
    mesh_nodes_.push_back({base, count, node});

    // Per vertex, the transform that places it: its node's, or its bones' blend.
    std::vector<glm::dmat4> placement(count, node_global);
    if (mesh.mNumBones > 0) skin(mesh, label, base, placement);
    std::vector<glm::dvec3> placed(count);
    for (unsigned v = 0; v < count; ++v) {
      placed[v] = transform_point(placement[v], mesh.mVertices[v]);
      if (!finite(placed[v]))
        fail(label + ": vertex " + std::to_string(v) +
             " has a coordinate that is not a finite number");
      positions_.push_back(glm::vec3(placed[v]));
    }

    const aiColor4D* colors = mesh.mColors[0];
    meshes_with_colours_ += colors != nullptr ? 1 : 0;
    ++meshes_;
    for (unsigned v = 0; v < count; ++v) {
      const aiColor4D c = colors ? colors[v] : aiColor4D(1.0f, 1.0f, 1.0f, 1.0f);
      colours_.push_back(glm::clamp(glm::vec3(c.r, c.g, c.b), 0.0f, 1.0f));
      alphas_.push_back(std::isfinite(c.a) ? std::clamp(c.a, 0.0f, 1.0f) : 1.0f);
    }
    const std::size_t first_triangle = mesh_.triangles.size();

    if (mesh.mFaces == nullptr && mesh.mNumFaces > 0) fail(label + " has no face list");
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices > 0 && face.mIndices == nullptr)
        fail(label + ": face " + std::to_string(f) + " has no corners");
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= count)
          fail(label + ": face " + std::to_string(f) + " uses vertex " +
               std::to_string(face.mIndices[k]) + " of " + std::to_string(count));
      }
      if (face.mNumIndices == 3) {
        mesh_.triangles.push_back({int(base + face.mIndices[0]), int(base + face.mIndices[1]),
                                   int(base + face.mIndices[2])});
      } else if (face.mNumIndices < 3) {
        ++lines_and_points_;
      } else {
        ++polygons_left_;  // triangulation gave up on it
      }
    }
    add_look(mesh, node_name, placement, base, first_triangle);
  }

  // The mesh's part of MeshLook: its normals placed as its positions are, its texture
  // coordinates, its material, and its range.
  void add_look(const aiMesh& mesh, const std::string& node_name,
                const std::vector<glm::dmat4>& placement, std::size_t base,
                std::size_t first_triangle) {
    const unsigned count = mesh.mNumVertices;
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
    meshes_with_normals_ += mesh.mNormals != nullptr ? 1 : 0;
    glm::dmat4 last(0.0);
    glm::dmat3 normal_matrix(1.0);
    for (unsigned v = 0; v < count; ++v) {
      glm::dvec3 n = sums[v];
      if (mesh.mNormals != nullptr) {
        if (placement[v] != last) {  // one inverse per node, one per blend of bones
          last = placement[v];
          normal_matrix = glm::transpose(glm::inverse(glm::dmat3(last)));
        }
        const glm::dvec3 file_normal =
            normal_matrix * glm::dvec3(mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z);
        if (finite(file_normal) && glm::length(file_normal) > 1e-12) n = file_normal;
      }
      const double length = glm::length(n);
      normals_.push_back(length > 0.0 && std::isfinite(length) ? glm::vec3(n / length)
                                                               : glm::vec3(0.0f, 1.0f, 0.0f));
    }
    add_tangents(mesh, placement);
    int sets = 0;
    for (unsigned k = 0; k < AI_MAX_NUMBER_OF_TEXTURECOORDS; ++k)
      if (mesh.mTextureCoords[k] != nullptr) sets = int(k) + 1;
    if (std::size_t(sets) > look_.uvs.size()) look_.uvs.resize(std::size_t(sets));
    for (std::size_t k = 0; k < look_.uvs.size(); ++k) {
      std::vector<glm::vec2>& set = look_.uvs[k];
      set.resize(base, glm::vec2(0.0f));  // a set the meshes before did not have
      const aiVector3D* uv = k < AI_MAX_NUMBER_OF_TEXTURECOORDS ? mesh.mTextureCoords[k] : nullptr;
      for (unsigned v = 0; v < count; ++v)
        set.push_back(uv != nullptr && std::isfinite(uv[v].x) && std::isfinite(uv[v].y)
                          ? glm::vec2(uv[v].x, uv[v].y)
                          : glm::vec2(0.0f));
    }
    SourceMesh part;
    part.name = mesh.mName.C_Str();
    part.node_name = node_name;
    part.material = material_for(mesh.mMaterialIndex);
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
  std::string node_name_of(const aiNode& node) const {
    const std::string_view name = node.mName.C_Str();
    const std::string extension = extension_of(file_);
    if ((extension == ".glb" || extension == ".gltf") && name.starts_with("nodes[") &&
        name.ends_with("]") && name.size() > 7 &&
        std::all_of(name.begin() + 6, name.end() - 1,
                    [](char c) { return std::isdigit((unsigned char)c); }))
      return "";
    return std::string(name);
  }

  // The mesh's tangents turned as its positions are, with the bitangent's side as glTF's w.
  // A tangent that is not a direction gets one across the normal, so the vector stays unit.
  void add_tangents(const aiMesh& mesh, const std::vector<glm::dmat4>& placement) {
    const bool has = mesh.mTangents != nullptr && mesh.mBitangents != nullptr;
    meshes_with_tangents_ += has ? 1 : 0;
    const std::size_t base = normals_.size() - mesh.mNumVertices;
    for (unsigned v = 0; v < mesh.mNumVertices && has; ++v) {
      const glm::dmat3 turn(placement[v]);
      const glm::dvec3 n(normals_[base + v]);
      glm::dvec3 t =
          turn * glm::dvec3(mesh.mTangents[v].x, mesh.mTangents[v].y, mesh.mTangents[v].z);
      const glm::dvec3 b =
          turn * glm::dvec3(mesh.mBitangents[v].x, mesh.mBitangents[v].y, mesh.mBitangents[v].z);
      t -= glm::dot(t, n) * n;  // across the normal, as glTF's tangent frame is
      if (!finite(t) || glm::length(t) < 1e-12)
        t = glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
      t = glm::normalize(t);
      const double side = glm::dot(glm::cross(n, t), b);
      tangents_.emplace_back(glm::vec3(t), side < 0.0 ? -1.0f : 1.0f);
    }
  }

  // The MeshLook material for assimp's material `index`, converted on first use; -1 for none.
  int material_for(unsigned index) {
    if (index >= scene_.mNumMaterials || scene_.mMaterials[index] == nullptr) return -1;
    if (const auto found = material_of_.find(index); found != material_of_.end())
      return found->second;
    const aiMaterial& source = *scene_.mMaterials[index];
    MeshMaterial material;
    aiString name;
    if (source.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material.name = name.C_Str();
    auto color = [&](const char* key, unsigned type, unsigned slot, glm::vec4& out) {
      aiColor4D c;
      if (source.Get(key, type, slot, c) != AI_SUCCESS) return false;
      const glm::vec4 value(c.r, c.g, c.b, c.a);
      if (!std::isfinite(value.x + value.y + value.z + value.w)) return false;
      out = glm::clamp(value, 0.0f, 1.0f);
      return true;
    };
    auto number = [&](const char* key, unsigned type, unsigned slot, float& out) {
      ai_real value = 0;
      if (source.Get(key, type, slot, value) != AI_SUCCESS || !std::isfinite(value)) return false;
      out = float(value);
      return true;
    };
    glm::vec4 emissive(0.0f);
    const std::string extension = extension_of(file_);
    if (extension == ".glb" || extension == ".gltf") {
      if (!color(AI_MATKEY_BASE_COLOR, material.base_color))
        color(AI_MATKEY_COLOR_DIFFUSE, material.base_color);
      material.base_color_texture = texture_slot(source, aiTextureType_BASE_COLOR);
      if (material.base_color_texture.texture < 0)
        material.base_color_texture = texture_slot(source, aiTextureType_DIFFUSE);
      number(AI_MATKEY_METALLIC_FACTOR, material.metallic);
      number(AI_MATKEY_ROUGHNESS_FACTOR, material.roughness);
      material.metallic_roughness_texture =
          texture_slot(source, AI_MATKEY_GLTF_PBRMETALLICROUGHNESS_METALLICROUGHNESS_TEXTURE);
      aiString mode;
      if (source.Get(AI_MATKEY_GLTF_ALPHAMODE, mode) == AI_SUCCESS) {
        const std::string_view text = mode.C_Str();
        material.alpha_mode = text == "MASK"    ? MeshAlphaMode::kMask
                              : text == "BLEND" ? MeshAlphaMode::kBlend
                                                : MeshAlphaMode::kOpaque;
      }
      number(AI_MATKEY_GLTF_ALPHACUTOFF, material.alpha_cutoff);
    } else {
      // Phong-style formats: the diffuse colour and map, no metal, and the roughness whose
      // Beckmann lobe matches the Phong exponent (Walter et al. 2007: alpha^2 = 2 / (s + 2)).
      color(AI_MATKEY_COLOR_DIFFUSE, material.base_color);
      float opacity = 1.0f;
      if (number(AI_MATKEY_OPACITY, opacity) && opacity >= 0.0f && opacity < 1.0f) {
        material.base_color.a = opacity;
        material.alpha_mode = MeshAlphaMode::kBlend;
      } else {
        material.base_color.a = 1.0f;
      }
      material.base_color_texture = texture_slot(source, aiTextureType_DIFFUSE);
      material.metallic = 0.0f;
      float shininess = 0.0f;
      if (number(AI_MATKEY_SHININESS, shininess) && shininess > 0.0f)
        material.roughness =
            std::clamp(float(std::sqrt(std::sqrt(2.0 / (shininess + 2.0)))), 0.0f, 1.0f);
    }
    material.normal_texture = texture_slot(source, aiTextureType_NORMALS);
    material.emissive_texture = texture_slot(source, aiTextureType_EMISSIVE);
    if (color(AI_MATKEY_COLOR_EMISSIVE, emissive)) material.emissive = glm::vec3(emissive);
    int two_sided = 0;
    if (source.Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS) material.double_sided = two_sided;
    material.metallic = std::clamp(material.metallic, 0.0f, 1.0f);
    material.roughness = std::clamp(material.roughness, 0.0f, 1.0f);
    material.alpha_cutoff = std::max(material.alpha_cutoff, 0.0f);
    const int ours = int(look_.materials.size());
    look_.materials.push_back(std::move(material));
    material_of_.emplace(index, ours);
    return ours;
  }

  // The material's first texture of `type`: its image (embedded, or read beside the file)
  // and its texture coordinate set; no image when it cannot be had (with a warning).
  MeshTextureRef texture_slot(const aiMaterial& source, aiTextureType type, unsigned slot = 0) {
    MeshTextureRef ref;
    aiString path;
    if (assimp_api().aiGetMaterialTexture(&source, type, slot, &path, nullptr, nullptr, nullptr,
                                          nullptr, nullptr, nullptr) != AI_SUCCESS ||
        path.length == 0)
      return ref;
    int uv_set = 0;
    if (source.Get(AI_MATKEY_UVWSRC(type, slot), uv_set) == AI_SUCCESS && uv_set >= 0 &&
        uv_set < int(AI_MAX_NUMBER_OF_TEXTURECOORDS))
      ref.uv_set = uv_set;
    ref.texture = texture_for(path.C_Str());
    return ref;
  }

  // By the bytes' signature; TGA has none, so its file name's extension or the format hint
  // of an embedded image says it.
  static std::string image_mime_type(std::string_view bytes, const std::string& kind) {
    if (bytes.starts_with("\x89PNG\r\n\x1a\n")) return "image/png";
    if (bytes.starts_with("\xff\xd8\xff")) return "image/jpeg";
    if (bytes.starts_with("BM")) return "image/bmp";
    if (bytes.starts_with("GIF8")) return "image/gif";
    if (bytes.starts_with("8BPS")) return "image/vnd.adobe.photoshop";
    if (kind == "tga" || kind == ".tga") return "image/x-tga";
    return "";
  }

  // A file name as a glTF URI writes it (%20 for a space) read back; assimp gives it as written.
  static std::string percent_decoded(const std::string& text) {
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

  // The MeshLook texture for a material's image reference, read once; -1 when it is left out.
  int texture_for(const std::string& reference) {
    if (const auto found = texture_of_.find(reference); found != texture_of_.end())
      return found->second;
    int& index = texture_of_[reference];
    index = -1;
    MeshTexture texture;
    std::string kind;  // the format hint or the file's extension
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(reference.c_str())) {
      if (embedded->mHeight != 0 || embedded->pcData == nullptr) {
        warn("image '" + reference + "' left out: it is embedded as raw texels, not PNG or JPEG");
        return index;
      }
      texture.bytes.assign(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth);
      texture.name = std::filesystem::path(embedded->mFilename.C_Str()).filename().string();
      kind = lowercase(std::string(embedded->achFormatHint, strnlen(embedded->achFormatHint, 4)));
    } else if (reference.starts_with("*")) {
      warn("image '" + reference + "' left out: the file embeds no such image");
      return index;
    } else if (!images_beside_) {
      warn("image '" + reference +
           "' left out: a file read from memory has no folder to find its images in");
      return index;
    } else {
      std::string name = reference;
      std::replace(name.begin(), name.end(), '\\', '/');  // Windows exporters' separators
      // Where the file says, relative to it; an absolute path (the artist's "D:/art/skin.jpg")
      // names another machine's disk, so only its file name is looked for beside the file.
      const bool absolute = name.starts_with("/") || (name.size() > 1 && name[1] == ':');
      const std::filesystem::path folder = file_.parent_path();
      std::vector<std::filesystem::path> candidates;
      if (!absolute) candidates = {folder / name, folder / percent_decoded(name)};
      candidates.push_back(folder / std::filesystem::path(name).filename());
      std::filesystem::path image;
      std::error_code error;
      for (const std::filesystem::path& candidate : candidates)
        if (image.empty() && std::filesystem::is_regular_file(candidate, error)) image = candidate;
      if (image.empty()) {
        warn("image '" + reference + "' left out: no such file beside it (" +
             candidates.back().string() + ")");
        return index;
      }
      std::ifstream stream(image, std::ios::binary);
      texture.bytes.assign(std::istreambuf_iterator<char>(stream), {});
      if (!stream.good() && !stream.eof()) {
        warn("image '" + reference + "' left out: it cannot be read");
        return index;
      }
      texture.name = image.filename().string();
      kind = extension_of(image);
    }
    texture.mime_type = image_mime_type(texture.bytes, kind);
    if (texture.mime_type.empty()) {
      warn("image '" + reference +
           "' left out: it is none of PNG, JPEG, TGA, BMP, GIF and PSD (glTF takes PNG and JPEG; "
           "the others are turned into PNG)");
      return index;
    }
    index = int(look_.textures.size());
    look_.textures.push_back(std::move(texture));
    return index;
  }

  // Linear blend skinning at the node pose: the same transforms the bones are drawn with.
  void skin(const aiMesh& mesh, const std::string& label, std::size_t base,
            std::vector<glm::dmat4>& placement) {
    const unsigned count = mesh.mNumVertices;
    std::vector<glm::dmat4> blend(count, glm::dmat4(0.0));
    std::vector<double> total(count, 0.0);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone* bone = mesh.mBones[b];
      if (bone == nullptr) fail(label + ": bone " + std::to_string(b) + " is missing");
      bone_names_.insert(bone->mName.C_Str());
      const aiNode* node = node_named(bone->mName);
      if (node == nullptr) {
        warn(label + ": bone '" + std::string(bone->mName.C_Str()) +
             "' names no node of the scene; its weights are ignored");
        continue;
      }
      if (bone->mNumWeights > 0 && bone->mWeights == nullptr)
        fail(label + ": bone '" + std::string(bone->mName.C_Str()) + "' has no weight list");
      const glm::dmat4 transform = global_.at(node) * to_glm(bone->mOffsetMatrix);
      for (unsigned w = 0; w < bone->mNumWeights; ++w) {
        const aiVertexWeight& weight = bone->mWeights[w];
        if (weight.mVertexId >= count)
          fail(label + ": bone '" + std::string(bone->mName.C_Str()) + "' weighs vertex " +
               std::to_string(weight.mVertexId) + " of " + std::to_string(count));
        if (!std::isfinite(weight.mWeight) || weight.mWeight <= 0.0f) continue;
        blend[weight.mVertexId] += double(weight.mWeight) * transform;
        total[weight.mVertexId] += weight.mWeight;
        bone_weights_.push_back({base + weight.mVertexId, node, weight.mWeight});
      }
    }
    std::size_t unweighted = 0;
    for (unsigned v = 0; v < count; ++v) {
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
      fail("no triangles: the file has " + plural(scene_.mNumMeshes, "mesh") + " with " +
           plural(mesh_.positions.size(), "vertex") + " and no triangles" +
           (lines_and_points_ > 0 ? " (only lines or points)" : "") +
           "; Animate3D needs a surface mesh");
    }
  }

  // `joint_of_node` receives each joint's node.
  FileSkeleton build_skeleton(std::unordered_map<const aiNode*, int>* joint_of_node) const {
    std::set<const aiNode*> bones;
    for (const std::string& name : bone_names_) {
      if (const aiNode* node = node_named(aiString(name))) bones.insert(node);
    }
    if (bones.empty()) return {};

    const aiNode* top = lowest_common_ancestor(bones);
    std::set<const aiNode*> kept = nodes_up_to(bones, top);
    // Bone tails: mesh-free nodes below a bone mark where its limb ends.
    std::vector<const aiNode*> stack(bones.begin(), bones.end());
    while (!stack.empty()) {
      const aiNode* node = stack.back();
      stack.pop_back();
      for (unsigned c = 0; c < node->mNumChildren; ++c) {
        const aiNode* child = node->mChildren[c];
        if (child->mNumMeshes > 0) continue;
        kept.insert(child);
        stack.push_back(child);
      }
    }

    FileSkeleton skeleton;
    std::unordered_map<const aiNode*, int> index_of;
    // nodes_ is in depth-first order from the root, so parents come before children.
    for (const aiNode* node : nodes_) {
      if (!kept.count(node)) continue;
      const int index = int(skeleton.names.size());
      index_of.emplace(node, index);
      skeleton.names.push_back(node->mName.C_Str());
      skeleton.parents.push_back(node == top ? -1 : index_of.at(parent_.at(node)));
      skeleton.positions.push_back(glm::dvec3(global_.at(node)[3]));
      skeleton.rotations.push_back(scene_joint_pose(global_.at(node)).rotation);
    }
    *joint_of_node = std::move(index_of);
    return skeleton;
  }

  // The skin on the joints (FileSkeleton::weights): the bones' weights normalised per vertex,
  // and the vertices no bone weighs hung from the nearest joint at or above their mesh's node.
  std::vector<FileBoneWeight> skin_weights(
      const std::unordered_map<const aiNode*, int>& joint_of_node, std::size_t vertices) const {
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
      const aiNode* node = range.node;
      while (node != nullptr && !joint_of_node.count(node)) node = parent_.at(node);
      if (node == nullptr) continue;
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
    const aiNode* node;  // the bone's
    float weight;
  };
  struct MeshNode {
    std::size_t base, count;  // the mesh's vertices
    const aiNode* node;       // the node that shows it; nullptr for none
  };

  const aiScene& scene_;
  const std::filesystem::path& file_;
  MeshWarnings& warnings_;
  std::vector<const aiNode*> nodes_;  // depth-first, parents first
  std::unordered_map<const aiNode*, glm::dmat4> global_;
  std::unordered_map<const aiNode*, const aiNode*> parent_;
  std::set<std::string> bone_names_;
  std::vector<BoneWeight> bone_weights_;
  std::vector<MeshNode> mesh_nodes_;
  RawMesh mesh_;
  std::vector<glm::vec3> positions_;
  std::vector<glm::vec3> colours_;
  std::vector<float> alphas_;
  std::vector<glm::vec3> normals_;
  MeshLook look_;
  bool images_beside_ = false;
  std::unordered_map<unsigned, int> material_of_;    // assimp's index to look_'s
  std::unordered_map<std::string, int> texture_of_;  // image reference to look_'s, or -1
  std::size_t meshes_with_normals_ = 0;
  std::vector<glm::vec4> tangents_;
  std::size_t meshes_with_tangents_ = 0;
  std::size_t meshes_ = 0;
  std::size_t meshes_with_colours_ = 0;
  std::size_t lines_and_points_ = 0;
  std::size_t polygons_left_ = 0;
};

// One import through assimp's C API: the import settings, and the scene and its error text
// released however the conversion ends.
class Import {
 public:
  Import() : api_(assimp_api()), properties_(api_.aiCreatePropertyStore()) {
    // Positions stay in the file's own coordinates: no up-axis rotation on the root, no pivot
    // helper nodes (which would show up as joints), no stand-in geometry drawn from a bare
    // skeleton.
    api_.aiSetImportPropertyInteger(properties_, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
    api_.aiSetImportPropertyInteger(properties_, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    api_.aiSetImportPropertyInteger(properties_, AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
  }
  ~Import() {
    if (scene_) api_.aiReleaseImport(scene_);
    api_.aiReleasePropertyStore(properties_);
  }
  Import(const Import&) = delete;
  Import& operator=(const Import&) = delete;

  const aiScene* read_file(const std::string& file, unsigned flags) {
    scene_ = api_.aiImportFileExWithProperties(file.c_str(), flags, nullptr, properties_);
    return scene_;
  }
  const aiScene* read_bytes(std::string_view bytes, unsigned flags, const char* hint) {
    scene_ = api_.aiImportFileFromMemoryWithProperties(bytes.data(), unsigned(bytes.size()), flags,
                                                       hint, properties_);
    return scene_;
  }
  std::string error() const { return api_.aiGetErrorString(); }

 private:
  const AssimpApi& api_;
  aiPropertyStore* properties_;
  const aiScene* scene_ = nullptr;
};

// Triangulated and checked (indices in range, no dangling pointers), nothing joined or
// removed.
constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_ValidateDataStructure;

constexpr std::size_t kHeadBytes = 1 << 16;  // where a COLLADA file's <asset> block sits

// The up axis the file states, by its format's specification or its own setting.
std::optional<UpAxisChoice> stated_up_axis(const aiScene& scene, const std::string& extension,
                                           std::string_view head) {
  auto said = [](UpAxis axis, std::string evidence) {
    return std::optional<UpAxisChoice>(UpAxisChoice{axis, "file", std::move(evidence)});
  };
  if (extension == ".glb" || extension == ".gltf")
    return said(UpAxis::kY, "glTF 2.0 is Y-up by its specification");
  if (extension == ".fbx") {
    std::int32_t axis = -1, sign = 1;
    if (scene.mMetaData == nullptr || !scene.mMetaData->Get("UpAxis", axis)) return std::nullopt;
    scene.mMetaData->Get("UpAxisSign", sign);
    if ((axis != 1 && axis != 2) || sign < 0) return std::nullopt;  // X or down: not ours to show
    return said(axis == 1 ? UpAxis::kY : UpAxis::kZ,
                std::string("the FBX GlobalSettings say UpAxis ") + std::to_string(axis) +
                    (axis == 1 ? " (Y)" : " (Z)"));
  }
  if (extension == ".dae") {
    const std::size_t tag = head.find("<up_axis>");
    if (tag == std::string_view::npos)
      return said(UpAxis::kY, "COLLADA without <up_axis> is Y-up by its specification");
    const std::string_view value = head.substr(tag + 9, 6);
    if (value.starts_with("Y_UP")) return said(UpAxis::kY, "the COLLADA <up_axis> is Y_UP");
    if (value.starts_with("Z_UP")) return said(UpAxis::kZ, "the COLLADA <up_axis> is Z_UP");
    return std::nullopt;
  }
  if (extension == ".x") return said(UpAxis::kY, "DirectX files are Y-up by convention");
  if (extension == ".smd") return said(UpAxis::kZ, "Source SMD files are Z-up by convention");
  if (extension == ".ms3d") return said(UpAxis::kY, "MilkShape 3D files are Y-up by convention");
  return std::nullopt;  // PLY, STL and COLLADA archives do not say
}

// Some damaged files make assimp ask for tens of gigabytes (a count read as 2^32); in the
// child that would push the whole machine into swap before the time limit. Its address space
// is capped at half the machine's memory, at least 4 GiB: far above what a real character
// needs (man-sized FBX: under 200 MiB). Not under AddressSanitizer, whose shadow memory
// reserves terabytes of address space.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCapChildMemory = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kCapChildMemory = false;
#else
constexpr bool kCapChildMemory = true;
#endif
#else
constexpr bool kCapChildMemory = true;
#endif

std::uint64_t child_memory_cap_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
  const std::uint64_t physical =
      pages > 0 && page_size > 0 ? std::uint64_t(pages) * std::uint64_t(page_size) : 0;
  return std::max<std::uint64_t>(physical / 2, std::uint64_t(4) << 30);
}

// What a reader that ran out of that memory says.
MeshReadError out_of_memory(const std::filesystem::path& file) {
  std::string problem = "cannot be read as ";
  problem.append(format_name(extension_of(file)))
      .append(": the reader asked for more than ")
      .append(std::to_string(child_memory_cap_bytes() >> 30))
      .append(" GiB of memory; the file is probably damaged (a size or count far too large)");
  return MeshReadError(file, 0, problem);
}

// Fails unless assimp gave a scene; `motion`: a scene without meshes (only a skeleton and
// its animation) is wanted too.
void check_imported(const aiScene* scene, const Import& importer, const std::filesystem::path& file,
                    bool motion) {
  if (scene == nullptr) {
    std::string reason = importer.error();
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    // Assimp's loaders catch their own exceptions and keep only the text.
    if (reason == std::bad_alloc().what()) throw out_of_memory(file);
    throw MeshReadError(file, 0,
                        "cannot be read as " + format_name(extension_of(file)) +
                            (reason.empty() ? std::string() : ": " + reason));
  }
  if (!motion && (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw MeshReadError(file, 0,
                        "no meshes: the file has no surface to read (only cameras, lights or "
                        "animation)");
}

ImportedScene convert_or_fail(const aiScene* scene, const Import& importer,
                              const std::filesystem::path& file, std::string_view head,
                              MeshWarnings& warnings, bool images_beside) {
  check_imported(scene, importer, file, false);
  ImportedScene result = SceneConverter(*scene, file, warnings).convert(images_beside);
  result.file_up_axis = stated_up_axis(*scene, extension_of(file), head);
  return result;
}

SceneMotion convert_motion_or_fail(const aiScene* scene, const Import& importer,
                                   const std::filesystem::path& file, std::string_view head,
                                   MeshWarnings& warnings) {
  check_imported(scene, importer, file, true);
  SceneMotion result = SceneConverter(*scene, file, warnings).convert_motion();
  result.file_up_axis = stated_up_axis(*scene, extension_of(file), head);
  return result;
}

// The surface (ImportedScene) or the motion (SceneMotion) of what assimp read.
template <typename Result>
Result convert_as(const aiScene* scene, const Import& importer, const std::filesystem::path& file,
                  std::string_view head, MeshWarnings& warnings, bool images_beside) {
  if constexpr (std::is_same_v<Result, SceneMotion>)
    return convert_motion_or_fail(scene, importer, file, head, warnings);
  else
    return convert_or_fail(scene, importer, file, head, warnings, images_beside);
}

// Also loads assimp, here in the parent: a dlopen in the forked child of a threaded process
// could wait forever on a loader lock another thread held at the fork.
void check_known(const std::filesystem::path& file) {
  if (!is_scene_file(file))
    throw MeshReadError(file, 0, "unsupported file type '" + extension_of(file) + "'");
  try {
    assimp_api();
  } catch (const SharedLibraryError& error) {
    throw MeshReadError(file, 0, error.what());
  }
}

template <typename Result>
Result import_file_here(const std::filesystem::path& file, MeshWarnings& warnings) {
  Import importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.read_file(file.string(), kImportFlags);
  } catch (const std::bad_alloc&) {
    throw out_of_memory(file);
  } catch (const std::exception& failure) {
    // Assimp catches its own errors; what escapes is the system's (a corrupt size asking
    // for more memory than there is).
    throw MeshReadError(
        file, 0, "cannot be read as " + format_name(extension_of(file)) + ": " + failure.what());
  }
  std::string head(kHeadBytes, '\0');
  std::ifstream stream(file, std::ios::binary);
  stream.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(std::max<std::streamsize>(stream.gcount(), 0)));
  return convert_as<Result>(scene, importer, file, head, warnings, true);
}

template <typename Result>
Result import_bytes_here(std::string_view bytes, const std::filesystem::path& file,
                         MeshWarnings& warnings) {
  if (bytes.size() > std::numeric_limits<unsigned>::max())
    throw MeshReadError(file, 0, "the file is over 4 GiB, more than assimp can read from memory");
  Import importer;
  const std::string hint = extension_of(file).substr(1);
  const aiScene* scene = nullptr;
  try {
    scene = importer.read_bytes(bytes, kImportFlags, hint.c_str());
  } catch (const std::bad_alloc&) {
    throw out_of_memory(file);
  } catch (const std::exception& failure) {
    throw MeshReadError(
        file, 0, "cannot be read as " + format_name(extension_of(file)) + ": " + failure.what());
  }
  return convert_as<Result>(scene, importer, file, bytes.substr(0, kHeadBytes), warnings, false);
}

// ---------------------------------------------------------------------------------------
// Isolation. Assimp 5.2 crashes on some damaged files (a flipped byte in a .glb's JSON
// dereferences a null string) and its loaders have no time limit, so the import runs in a
// forked child that sends its result back through a pipe. A crash or a hang then costs the
// child, never the application, and becomes a MeshReadError like any other.

constexpr int kImportSeconds = 120;  // far above any real file (man-sized FBX: ~0.1 s)

class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_string(const std::string& text) {
    put(std::uint64_t(text.size()));
    bytes_ += text;
  }
  template <typename T>
  void put_vector(const std::vector<T>& values) {
    put(std::uint64_t(values.size()));
    if (!values.empty())
      bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what Writer wrote; false on anything short or inconsistent (a child that died
// half-way through writing).
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool get(T& value) {
    if (bytes_.size() - at_ < sizeof value) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return true;
  }
  bool get_string(std::string& text) {
    std::uint64_t size = 0;
    if (!get(size) || bytes_.size() - at_ < size) return false;
    text.assign(bytes_.data() + at_, size);
    at_ += size;
    return true;
  }
  template <typename T>
  bool get_vector(std::vector<T>& values) {
    std::uint64_t size = 0;
    if (!get(size) || (bytes_.size() - at_) / sizeof(T) < size) return false;
    values.resize(size);
    if (size > 0) std::memcpy(values.data(), bytes_.data() + at_, size * sizeof(T));
    at_ += size * sizeof(T);
    return true;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
};

enum class Outcome : std::uint8_t { kScene = 1, kError = 2 };

void put_up_axis(Writer& out, const std::optional<UpAxisChoice>& up) {
  out.put(std::uint8_t(up ? 1 + int(up->axis) : 0));
  if (up) out.put_string(up->evidence);
}

bool get_up_axis(Reader& in, std::optional<UpAxisChoice>& up) {
  std::uint8_t stated = 0;
  if (!in.get(stated) || stated > 2) return false;
  if (stated == 0) return true;
  up = UpAxisChoice{stated == 1 ? UpAxis::kY : UpAxis::kZ, "file", ""};
  return in.get_string(up->evidence);
}

bool get_strings(Reader& in, std::vector<std::string>& strings) {
  std::uint64_t count = 0;
  if (!in.get(count)) return false;
  for (std::uint64_t i = 0; i < count; ++i) {
    std::string text;
    if (!in.get_string(text)) return false;
    strings.push_back(std::move(text));
  }
  return true;
}

void put_strings(Writer& out, const std::vector<std::string>& strings) {
  out.put(std::uint64_t(strings.size()));
  for (const std::string& text : strings) out.put_string(text);
}

// The skeleton's bind frames and skin (FileSkeleton::rotations and weights).
void put_skin(Writer& out, const FileSkeleton& skeleton) {
  out.put_vector(skeleton.rotations);
  out.put_vector(skeleton.weights);
}

bool get_skin(Reader& in, FileSkeleton& skeleton, std::size_t vertices) {
  if (!in.get_vector(skeleton.rotations) || !in.get_vector(skeleton.weights) ||
      skeleton.rotations.size() != skeleton.names.size())
    return false;
  std::uint32_t previous = 0;
  for (const FileBoneWeight& w : skeleton.weights) {  // by vertex, on joints, in (0, 1]
    if (w.vertex < previous || w.vertex >= vertices || w.joint < 0 ||
        std::size_t(w.joint) >= skeleton.names.size() || !(w.weight > 0.0f && w.weight <= 1.0f))
      return false;
    previous = w.vertex;
  }
  return true;
}

void put_look(Writer& out, const MeshLook& look) {
  out.put_vector(look.normals);
  out.put_vector(look.tangents);
  out.put_vector(look.color_alpha);
  out.put(std::uint64_t(look.uvs.size()));
  for (const auto& set : look.uvs) out.put_vector(set);
  out.put(std::uint64_t(look.materials.size()));
  for (const MeshMaterial& m : look.materials) {
    out.put_string(m.name);
    for (const MeshTextureRef& ref :
         {m.base_color_texture, m.metallic_roughness_texture, m.normal_texture, m.emissive_texture})
      out.put(ref);
    out.put(m.base_color);
    out.put(m.emissive);
    out.put(glm::vec3(m.metallic, m.roughness, m.alpha_cutoff));
    out.put(std::uint8_t(m.alpha_mode));
    out.put(std::uint8_t(m.double_sided));
  }
  out.put(std::uint64_t(look.textures.size()));
  for (const MeshTexture& t : look.textures) {
    out.put_string(t.name);
    out.put_string(t.mime_type);
    out.put_string(t.bytes);
  }
  out.put(std::uint64_t(look.meshes.size()));
  for (const SourceMesh& m : look.meshes) {
    out.put_string(m.name);
    out.put_string(m.node_name);
    out.put(std::array<std::int32_t, 6>{m.material, m.first_vertex, m.vertex_count,
                                        m.first_triangle, m.triangle_count, m.uv_sets});
  }
}

// The look as put_look wrote it, and consistent with a mesh of `vertices` and `triangles`.
bool get_look(Reader& in, MeshLook& look, std::size_t vertices, std::size_t triangles) {
  std::uint64_t count = 0;
  if (!in.get_vector(look.normals) || !in.get_vector(look.tangents) ||
      !in.get_vector(look.color_alpha) || !in.get(count) ||
      (!look.tangents.empty() && look.tangents.size() != vertices) ||
      count > AI_MAX_NUMBER_OF_TEXTURECOORDS ||
      (!look.normals.empty() && look.normals.size() != vertices) ||
      (!look.color_alpha.empty() && look.color_alpha.size() != vertices))
    return false;
  look.uvs.resize(count);
  for (auto& set : look.uvs)
    if (!in.get_vector(set) || set.size() != vertices) return false;
  if (!in.get(count)) return false;
  for (std::uint64_t i = 0; i < count; ++i) {
    MeshMaterial& m = look.materials.emplace_back();
    glm::vec3 numbers;
    std::uint8_t mode = 0, sides = 0;
    if (!in.get_string(m.name) || !in.get(m.base_color_texture) ||
        !in.get(m.metallic_roughness_texture) || !in.get(m.normal_texture) ||
        !in.get(m.emissive_texture) || !in.get(m.base_color) || !in.get(m.emissive) ||
        !in.get(numbers) || !in.get(mode) || !in.get(sides) || mode > 2 || sides > 1)
      return false;
    m.metallic = numbers.x;
    m.roughness = numbers.y;
    m.alpha_cutoff = numbers.z;
    m.alpha_mode = MeshAlphaMode(mode);
    m.double_sided = sides != 0;
  }
  if (!in.get(count)) return false;
  for (std::uint64_t i = 0; i < count; ++i) {
    MeshTexture& t = look.textures.emplace_back();
    if (!in.get_string(t.name) || !in.get_string(t.mime_type) || !in.get_string(t.bytes))
      return false;
  }
  for (const MeshMaterial& m : look.materials)
    for (const MeshTextureRef& ref :
         {m.base_color_texture, m.metallic_roughness_texture, m.normal_texture, m.emissive_texture})
      if (ref.texture < -1 || ref.texture >= int(look.textures.size()) || ref.uv_set < 0)
        return false;
  if (!in.get(count)) return false;
  std::size_t next_vertex = 0, next_triangle = 0;  // the ranges follow each other
  for (std::uint64_t i = 0; i < count; ++i) {
    SourceMesh& m = look.meshes.emplace_back();
    std::array<std::int32_t, 6> numbers{};
    if (!in.get_string(m.name) || !in.get_string(m.node_name) || !in.get(numbers)) return false;
    m.material = numbers[0];
    m.first_vertex = numbers[1];
    m.vertex_count = numbers[2];
    m.first_triangle = numbers[3];
    m.triangle_count = numbers[4];
    m.uv_sets = numbers[5];
    if (m.material < -1 || m.material >= int(look.materials.size()) ||
        std::size_t(m.first_vertex) != next_vertex || m.vertex_count < 0 ||
        std::size_t(m.first_triangle) != next_triangle || m.triangle_count < 0 || m.uv_sets < -1 ||
        m.uv_sets > int(look.uvs.size()))
      return false;
    next_vertex += std::size_t(m.vertex_count);
    next_triangle += std::size_t(m.triangle_count);
  }
  return look.meshes.empty() || (next_vertex == vertices && next_triangle == triangles);
}

void encode_body(Writer& out, const ImportedScene& scene) {
  out.put_vector(scene.mesh.positions);
  out.put_vector(scene.mesh.colors);
  out.put_vector(scene.mesh.triangles);
  put_strings(out, scene.skeleton.names);
  out.put_vector(scene.skeleton.parents);
  out.put_vector(scene.skeleton.positions);
  put_skin(out, scene.skeleton);
  put_up_axis(out, scene.file_up_axis);
  put_look(out, scene.look);
}

bool decode_body(Reader& in, ImportedScene& scene) {
  return in.get_vector(scene.mesh.positions) && in.get_vector(scene.mesh.colors) &&
         in.get_vector(scene.mesh.triangles) && get_strings(in, scene.skeleton.names) &&
         in.get_vector(scene.skeleton.parents) && in.get_vector(scene.skeleton.positions) &&
         get_skin(in, scene.skeleton, scene.mesh.positions.size()) &&
         get_up_axis(in, scene.file_up_axis) &&
         get_look(in, scene.look, scene.mesh.positions.size(), scene.mesh.triangles.size()) &&
         scene.skeleton.parents.size() == scene.skeleton.names.size() &&
         scene.skeleton.positions.size() == scene.skeleton.names.size();
}

void encode_body(Writer& out, const SceneMotion& motion) {
  put_strings(out, motion.names);
  out.put_vector(motion.parents);
  out.put_vector(motion.rest);
  out.put(std::uint64_t(motion.animations.size()));
  for (const SceneAnimation& animation : motion.animations) {
    out.put_string(animation.name);
    out.put(animation.rate);
    out.put(std::int32_t(animation.frames));
    out.put(std::int32_t(animation.joints));
    out.put_vector(animation.local);
  }
  put_up_axis(out, motion.file_up_axis);
}

bool decode_body(Reader& in, SceneMotion& motion) {
  std::uint64_t count = 0;
  if (!get_strings(in, motion.names) || !in.get_vector(motion.parents) ||
      !in.get_vector(motion.rest) || !in.get(count))
    return false;
  const std::size_t joints = motion.names.size();
  if (motion.parents.size() != joints || motion.rest.size() != joints) return false;
  for (std::size_t j = 0; j < joints; ++j)  // parents first, one root
    if (motion.parents[j] >= int(j) || motion.parents[j] < -1 ||
        (motion.parents[j] == -1) != (j == 0))
      return false;
  for (std::uint64_t a = 0; a < count; ++a) {
    SceneAnimation animation;
    std::int32_t frames = 0, animated = 0;
    if (!in.get_string(animation.name) || !in.get(animation.rate) || !in.get(frames) ||
        !in.get(animated) || !in.get_vector(animation.local) || frames < 1 ||
        !(animation.rate > 0.0) || !std::isfinite(animation.rate) ||
        animation.local.size() != std::size_t(frames) * joints)
      return false;
    animation.frames = frames;
    animation.joints = animated;
    motion.animations.push_back(std::move(animation));
  }
  return get_up_axis(in, motion.file_up_axis);
}

template <typename Result>
std::string encode_result(const Result& result, const MeshWarnings& warnings) {
  Writer out;
  out.put(Outcome::kScene);
  put_strings(out, warnings);
  encode_body(out, result);
  return out.bytes();
}

std::string encode_error(const MeshReadError& error) {
  Writer out;
  out.put(Outcome::kError);
  out.put(std::int32_t(error.line()));
  out.put_string(error.problem());
  return out.bytes();
}

// The child's answer, rebuilt; a MeshReadError when it reported one.
template <typename Result>
Result decode(std::string_view bytes, const std::filesystem::path& file, MeshWarnings& warnings,
              const std::string& incomplete) {
  Reader in(bytes);
  Outcome outcome{};
  if (!in.get(outcome)) throw MeshReadError(file, 0, incomplete);
  if (outcome == Outcome::kError) {
    std::int32_t line = 0;
    std::string problem;
    if (!in.get(line) || !in.get_string(problem)) throw MeshReadError(file, 0, incomplete);
    throw MeshReadError(file, line, problem);
  }
  Result result;
  MeshWarnings received;
  const bool ok = outcome == Outcome::kScene && get_strings(in, received) &&
                  decode_body(in, result) && in.done();
  if (!ok) throw MeshReadError(file, 0, incomplete);
  warnings.insert(warnings.end(), received.begin(), received.end());
  return result;
}

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t written = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return;  // the parent gave up; nothing left to tell
    done += std::size_t(written);
  }
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGSEGV:
      return "a segmentation fault";
    case SIGBUS:
      return "a bus error";
    case SIGABRT:
      return "an abort";
    case SIGFPE:
      return "an arithmetic fault";
    case SIGILL:
      return "an illegal instruction";
    case SIGKILL:
      return "being killed (out of memory?)";
    default:
      return "signal " + std::to_string(signal);
  }
}

template <typename Result>
Result import_isolated(const std::filesystem::path& file, MeshWarnings& warnings,
                       const std::function<Result(MeshWarnings&)>& import) {
  int fds[2];
  if (::pipe(fds) != 0) return import(warnings);  // no isolation to be had: read it here
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return import(warnings);
  }
  if (child == 0) {
    ::close(fds[0]);
    // A crash here is the damaged file's, not the application's: no crash report from the
    // parent's handlers (a test runner's, say), and no core dump left behind.
    for (const int signal : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL})
      std::signal(signal, SIG_DFL);
    const struct rlimit no_core = {0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    const std::uint64_t memory_cap = child_memory_cap_bytes();
    if (kCapChildMemory) {
      const struct rlimit capped = {rlim_t(memory_cap), rlim_t(memory_cap)};
      ::setrlimit(RLIMIT_AS, &capped);
    }
    std::string answer;
    try {
      MeshWarnings child_warnings;
      const Result result = import(child_warnings);
      answer = encode_result(result, child_warnings);
    } catch (const MeshReadError& error) {
      answer = encode_error(error);
    } catch (const std::bad_alloc&) {
      answer = encode_error(out_of_memory(file));
    } catch (const std::exception& error) {
      answer = encode_error(MeshReadError(file, 0, error.what()));
    }
    write_all(fds[1], answer);
    // No destructors, no atexit handlers: they belong to the parent's process.
    ::_exit(0);
  }
  ::close(fds[1]);

  std::string received;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kImportSeconds);
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd wait_for{fds[0], POLLIN, 0};
    const int ready = ::poll(&wait_for, 1, int(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;  // end of file: the child is done (or dead)
    received.append(buffer, std::size_t(got));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }

  const std::string reader = "the " + format_name(extension_of(file)) + " reader";
  if (timed_out)
    throw MeshReadError(file, 0,
                        reader + " did not finish in " + std::to_string(kImportSeconds) +
                            " s; the file is probably damaged");
  if (WIFSIGNALED(status))
    throw MeshReadError(file, 0,
                        reader + " stopped with " + signal_name(WTERMSIG(status)) +
                            " on this file; it is probably damaged");
  return decode<Result>(received, file, warnings, reader + " stopped without a result");
}

}  // namespace

const std::vector<std::string>& scene_file_extensions() {
  static const std::vector<std::string> kExtensions = {".glb", ".gltf", ".fbx",  ".dae", ".zae",
                                                       ".x",   ".smd",  ".ms3d", ".ply", ".stl"};
  return kExtensions;
}

bool is_scene_file(const std::filesystem::path& file) {
  const std::vector<std::string>& known = scene_file_extensions();
  return std::find(known.begin(), known.end(), extension_of(file)) != known.end();
}

namespace {

template <typename Result>
Result read_scene_as(const std::filesystem::path& file, MeshWarnings& warnings) {
  check_known(file);
  // Assimp only says "unable to open file"; the system's reason is more use.
  std::error_code error;
  const auto size = std::filesystem::file_size(file, error);
  if (error) throw MeshReadError(file, 0, "cannot open: " + error.message());
  if (!std::ifstream(file, std::ios::binary))
    throw MeshReadError(file, 0, "cannot open: permission denied or not a file");
  if (size == 0) throw MeshReadError(file, 0, "the file is empty");
  return import_isolated<Result>(
      file, warnings, [&](MeshWarnings& w) { return import_file_here<Result>(file, w); });
}

}  // namespace

ImportedScene read_scene(const std::filesystem::path& file, MeshWarnings& warnings) {
  return read_scene_as<ImportedScene>(file, warnings);
}

SceneMotion parse_scene_motion_in_process(std::string_view bytes, const std::filesystem::path& file,
                                          MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  return import_bytes_here<SceneMotion>(bytes, file, warnings);
}

SceneJointPose scene_joint_pose(const glm::dmat4& m) {
  SceneJointPose pose;
  pose.translation = glm::dvec3(m[3]);
  glm::dmat3 basis(m);
  int flat = 0;  // axes scaled to nothing (a bone hidden by a zero scale)
  for (int c = 0; c < 3; ++c) {
    pose.scale[c] = glm::length(basis[c]);
    if (pose.scale[c] > 1e-12)
      basis[c] /= pose.scale[c];
    else
      ++flat;
  }
  if (flat >= 2) return pose;  // no direction left to read a rotation from
  for (int c = 0; c < 3 && flat == 1; ++c)
    if (pose.scale[c] <= 1e-12) basis[c] = glm::cross(basis[(c + 1) % 3], basis[(c + 2) % 3]);
  if (glm::determinant(basis) < 0.0) {  // a mirror: one negative scale, not a rotation
    pose.scale.x = -pose.scale.x;
    basis[0] = -basis[0];
  }
  // Orthonormal (a sheared or rounded basis is not a rotation), nearest the X and Y axes.
  const glm::dvec3 x = glm::normalize(basis[0]);
  glm::dvec3 y = basis[1] - glm::dot(basis[1], x) * x;
  if (glm::length(y) < 1e-12) return pose;
  y = glm::normalize(y);
  const glm::dmat3 rotation(x, y, glm::cross(x, y));
  pose.rotation = glm::normalize(glm::quat_cast(rotation));
  return pose;
}

glm::dmat4 scene_joint_matrix(const SceneJointPose& pose) {
  glm::dmat4 m = glm::mat4_cast(pose.rotation);
  for (int c = 0; c < 3; ++c) m[c] *= pose.scale[c];
  m[3] = glm::dvec4(pose.translation, 1.0);
  return m;
}

SceneMotion read_scene_motion(const std::filesystem::path& file, MeshWarnings& warnings) {
  return read_scene_as<SceneMotion>(file, warnings);
}

SceneMotion parse_scene_motion(std::string_view bytes, const std::filesystem::path& file,
                               MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  return import_isolated<SceneMotion>(file, warnings, [&](MeshWarnings& w) {
    return parse_scene_motion_in_process(bytes, file, w);
  });
}

ImportedScene parse_scene(std::string_view bytes, const std::filesystem::path& file,
                          MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  return import_isolated<ImportedScene>(
      file, warnings, [&](MeshWarnings& w) { return parse_scene_in_process(bytes, file, w); });
}

ImportedScene parse_scene_in_process(std::string_view bytes, const std::filesystem::path& file,
                                     MeshWarnings& warnings) {
  check_known(file);
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  return import_bytes_here<ImportedScene>(bytes, file, warnings);
}

}  // namespace a3d
