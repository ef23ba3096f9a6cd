#include "engine/gltf_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

// tinygltf's implementation, in this file only: no stb_image (images stay the file's bytes,
// which MeshLook keeps as they are), no reading of external images by tinygltf (we read them
// through the SideFileReader, as a .gltf's buffers are), no file writing.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
// A system header (/usr/include): its own warnings are not ours to see.
#include <tiny_gltf.h>

namespace a3d {

namespace {

bool is_binary(const std::filesystem::path& file) {
  return scene_file_extension(file) == ".glb";
}

// The JSON part of the file: a .glb's first chunk, a .gltf whole.
std::string_view json_of(std::string_view bytes, const std::filesystem::path& file) {
  if (!is_binary(file)) return bytes;
  if (bytes.size() < 20) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, sizeof length);
  return bytes.substr(20, std::min<std::size_t>(length, bytes.size() - 20));
}

// tinygltf's file callbacks, reading through the SideFileReader (names relative to the file's
// folder, as the URIs are), each file once.
struct FileAccess {
  const SideFileReader* side_files = nullptr;
  std::map<std::string, std::optional<std::string>> read;

  const std::optional<std::string>& get(std::string name) {
    if (name.starts_with("./")) name.erase(0, 2);
    if (const auto found = read.find(name); found != read.end()) return found->second;
    std::optional<std::string> bytes;
    if (side_files != nullptr && *side_files && !name.empty()) bytes = (*side_files)(name);
    return read.emplace(name, std::move(bytes)).first->second;
  }
};

bool file_exists(const std::string& name, void* user) {
  return static_cast<FileAccess*>(user)->get(name).has_value();
}
std::string expand_file_path(const std::string& name, void*) {
  return name;
}
bool read_whole_file(std::vector<unsigned char>* out, std::string* error, const std::string& name,
                     void* user) {
  const std::optional<std::string>& bytes = static_cast<FileAccess*>(user)->get(name);
  if (!bytes) {
    *error = "no such file beside it";
    return false;
  }
  out->assign(bytes->begin(), bytes->end());
  return true;
}
bool write_whole_file(std::string* error, const std::string&, const std::vector<unsigned char>&,
                      void*) {
  *error = "reading only";
  return false;
}

// Keeps an embedded data-URI image's bytes; an image in a buffer view is taken later, once its
// range is checked (tinygltf hands it over unchecked).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0 && bytes != nullptr && size > 0)
    image->image.assign(bytes, bytes + size);
  return true;
}

int components_of(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

std::size_t bytes_of(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

// Most elements an accessor may have: far above any character (a 10M-vertex scan), and below
// what would make the counts' products overflow.
constexpr std::size_t kMostElements = std::size_t(1) << 28;
constexpr std::size_t kMostZeros = std::size_t(1) << 20;

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::filesystem::path& file,
             const SideFileReader* side_files)
      : model_(model), file_(file), side_files_(side_files) {}

  SceneGraph build() {
    check_buffer_views();
    for (std::size_t m = 0; m < model_.materials.size(); ++m)
      graph_.materials.push_back(material(model_.materials[m]));
    // Assimp's default material, for primitives without one: glTF's defaults.
    MeshMaterial default_material;
    default_material.metallic = 1.0f;
    graph_.materials.push_back(default_material);
    for (std::size_t m = 0; m < model_.meshes.size(); ++m) add_mesh(int(m));
    add_nodes();
    for (std::size_t a = 0; a < model_.animations.size(); ++a) add_animation(int(a));
    return std::move(graph_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw MeshReadError(file_, 0, problem);
  }

  template <typename T>
  const T& element(const std::vector<T>& list, int index, const std::string& what,
                   const std::string& where) const {
    if (index < 0 || std::size_t(index) >= list.size())
      fail(where + " names " + what + " " + std::to_string(index) + " of " +
           std::to_string(list.size()));
    return list[std::size_t(index)];
  }

  void check_buffer_views() const {
    for (std::size_t v = 0; v < model_.bufferViews.size(); ++v) {
      const tinygltf::BufferView& view = model_.bufferViews[v];
      const std::string where = "buffer view " + std::to_string(v);
      const tinygltf::Buffer& buffer = element(model_.buffers, view.buffer, "buffer", where);
      if (view.byteOffset > buffer.data.size() ||
          view.byteLength > buffer.data.size() - view.byteOffset)
        fail(where + " (bytes " + std::to_string(view.byteOffset) + " to " +
             std::to_string(view.byteOffset + view.byteLength) + ") lies outside buffer " +
             std::to_string(view.buffer) + " of " + std::to_string(buffer.data.size()) + " bytes");
    }
  }

  // An accessor's elements as doubles, `components` each (the accessor's own count of them
  // must be that), normalised integers scaled to [0, 1] or [-1, 1] as glTF says.
  std::vector<double> read_accessor(int index, const std::string& where,
                                    std::initializer_list<int> types) const {
    const std::string label = where + ": accessor " + std::to_string(index);
    const tinygltf::Accessor& accessor = element(model_.accessors, index, "accessor", where);
    if (std::find(types.begin(), types.end(), accessor.type) == types.end())
      fail(label + " has the wrong type for it");
    const int components = components_of(accessor.type);
    const std::size_t size = bytes_of(accessor.componentType);
    if (size == 0 || size == 8) fail(label + " has no valid component type");
    if (accessor.count > kMostElements)
      fail(label + " claims " + std::to_string(accessor.count) + " elements");
    if (accessor.sparse.isSparse) fail(label + " is sparse, which is not read");
    const std::size_t element_bytes = size * std::size_t(components);
    // Without a buffer view an accessor is all zeros (the base of a sparse one, which is not
    // read); a count no buffer holds must not fill memory.
    if (accessor.bufferView < 0 && accessor.count > kMostZeros)
      fail(label + " claims " + std::to_string(accessor.count) + " elements and holds no data");
    std::vector<double> values(accessor.count * std::size_t(components), 0.0);
    if (accessor.bufferView < 0 || accessor.count == 0) return values;
    const tinygltf::BufferView& view =
        element(model_.bufferViews, accessor.bufferView, "buffer view", label);
    const std::size_t stride = view.byteStride > 0 ? view.byteStride : element_bytes;
    if (stride < element_bytes)
      fail(label + ": its buffer view's stride of " + std::to_string(stride) +
           " bytes is less than an element's " + std::to_string(element_bytes));
    // The last element must end inside the view.
    if (accessor.byteOffset > view.byteLength ||
        (accessor.count - 1) > (view.byteLength - accessor.byteOffset) / stride ||
        (accessor.count - 1) * stride + element_bytes > view.byteLength - accessor.byteOffset)
      fail(label + " (" + std::to_string(accessor.count) + " elements of " +
           std::to_string(element_bytes) + " bytes from byte " +
           std::to_string(accessor.byteOffset) + ", " + std::to_string(stride) +
           " apart) does not fit its buffer view of " + std::to_string(view.byteLength) + " bytes");
    const unsigned char* data = model_.buffers[std::size_t(view.buffer)].data.data() +
                                view.byteOffset + accessor.byteOffset;
    const bool normalized = accessor.normalized;
    for (std::size_t e = 0; e < accessor.count; ++e) {
      const unsigned char* at = data + e * stride;
      for (int c = 0; c < components; ++c) {
        const unsigned char* p = at + std::size_t(c) * size;
        double value = 0.0;
        switch (accessor.componentType) {
          case TINYGLTF_COMPONENT_TYPE_BYTE: {
            std::int8_t v;
            std::memcpy(&v, p, 1);
            value = normalized ? std::max(double(v) / 127.0, -1.0) : double(v);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            std::uint8_t v;
            std::memcpy(&v, p, 1);
            value = normalized ? double(v) / 255.0 : double(v);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v;
            std::memcpy(&v, p, 2);
            value = normalized ? std::max(double(v) / 32767.0, -1.0) : double(v);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            value = normalized ? double(v) / 65535.0 : double(v);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_INT: {
            std::int32_t v;
            std::memcpy(&v, p, 4);
            value = double(v);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v;
            std::memcpy(&v, p, 4);
            value = double(v);
            break;
          }
          default: {
            float v;
            std::memcpy(&v, p, 4);
            value = double(v);
            break;
          }
        }
        values[e * std::size_t(components) + std::size_t(c)] = value;
      }
    }
    return values;
  }

  std::size_t count_of(int index) const { return model_.accessors[std::size_t(index)].count; }

  std::vector<glm::vec3> vec3s(int index, const std::string& where) const {
    const std::vector<double> values = read_accessor(index, where, {TINYGLTF_TYPE_VEC3});
    std::vector<glm::vec3> out(values.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = glm::vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
    return out;
  }

  // The indices of a primitive, each checked against its vertex count.
  std::vector<std::uint32_t> indices(int index, std::size_t vertices, const std::string& where) {
    const tinygltf::Accessor& accessor = element(model_.accessors, index, "accessor", where);
    const int type = accessor.componentType;
    if (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(where + ": its indices are not unsigned integers");
    const std::vector<double> values = read_accessor(index, where, {TINYGLTF_TYPE_SCALAR});
    std::vector<std::uint32_t> out(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i] >= double(vertices))
        fail(where + ": index " + std::to_string(i) + " of its indices is vertex " +
             std::to_string(std::uint64_t(values[i])) + " of " + std::to_string(vertices));
      out[i] = std::uint32_t(values[i]);
    }
    return out;
  }

  // The faces of a primitive as assimp makes them from its mode: strips and fans as
  // triangles, one line or point per face of those modes.
  static void add_faces(SceneGraphMesh& mesh, int mode, const std::vector<std::uint32_t>& corner) {
    const std::size_t count = corner.size();
    switch (mode) {
      case TINYGLTF_MODE_POINTS:
        mesh.lines_and_points += count;
        break;
      case TINYGLTF_MODE_LINE:
        mesh.lines_and_points += count / 2;
        break;
      case TINYGLTF_MODE_LINE_LOOP:
        mesh.lines_and_points += count;
        break;
      case TINYGLTF_MODE_LINE_STRIP:
        mesh.lines_and_points += count > 0 ? count - 1 : 0;
        break;
      case TINYGLTF_MODE_TRIANGLE_STRIP:
        for (std::size_t i = 0; i + 2 < count; ++i) {
          if ((i + 1) % 2 == 0)
            mesh.triangles.push_back({corner[i + 1], corner[i], corner[i + 2]});
          else
            mesh.triangles.push_back({corner[i], corner[i + 1], corner[i + 2]});
        }
        break;
      case TINYGLTF_MODE_TRIANGLE_FAN:
        for (std::size_t i = 1; i + 1 < count; ++i)
          mesh.triangles.push_back({corner[0], corner[i], corner[i + 1]});
        break;
      default:  // triangles
        for (std::size_t i = 0; i + 2 < count; i += 3)
          mesh.triangles.push_back({corner[i], corner[i + 1], corner[i + 2]});
        break;
    }
  }

  void add_mesh(int m) {
    const tinygltf::Mesh& source = model_.meshes[std::size_t(m)];
    first_primitive_.push_back(graph_.meshes.size());
    const std::string name =
        source.name.empty() ? "meshes[" + std::to_string(m) + "]" : source.name;
    for (std::size_t p = 0; p < source.primitives.size(); ++p) {
      const tinygltf::Primitive& primitive = source.primitives[p];
      const std::string where = "mesh " + std::to_string(m) +
                                (source.name.empty() ? "" : " '" + source.name + "'") +
                                " primitive " + std::to_string(p);
      SceneGraphMesh& mesh = graph_.meshes.emplace_back();
      mesh.name = source.primitives.size() > 1 ? name + "-" + std::to_string(p) : name;
      auto attribute = [&](const std::string& key) {
        const auto found = primitive.attributes.find(key);
        return found == primitive.attributes.end() ? -1 : found->second;
      };
      if (const int position = attribute("POSITION"); position >= 0)
        mesh.positions = vec3s(position, where + " POSITION");
      const std::size_t vertices = mesh.positions.size();
      if (const int normal = attribute("NORMAL"); normal >= 0) {
        std::vector<glm::vec3> normals = vec3s(normal, where + " NORMAL");
        if (normals.size() == vertices) mesh.normals = std::move(normals);
      }
      if (const int tangent = attribute("TANGENT"); tangent >= 0 && !mesh.normals.empty()) {
        const std::vector<double> t =
            read_accessor(tangent, where + " TANGENT", {TINYGLTF_TYPE_VEC4});
        if (t.size() == 4 * vertices) {
          for (std::size_t v = 0; v < vertices; ++v) {
            const glm::vec3 xyz(t[4 * v], t[4 * v + 1], t[4 * v + 2]);
            mesh.tangents.push_back(xyz);
            mesh.bitangents.push_back(glm::cross(mesh.normals[v], xyz) * float(t[4 * v + 3]));
          }
        }
      }
      if (const int color = attribute("COLOR_0"); color >= 0) {
        const tinygltf::Accessor& accessor = element(model_.accessors, color, "accessor", where);
        const std::vector<double> c =
            read_accessor(color, where + " COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4});
        const std::size_t n = accessor.type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
        // Integer colours are normalised by glTF's rules whether or not the file says so.
        const double scale =
            accessor.normalized                                                ? 1.0
            : accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1.0 / 255.0
            : accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 1.0 / 65535.0
                                                                               : 1.0;
        if (c.size() == n * vertices)
          for (std::size_t v = 0; v < vertices; ++v)
            mesh.colors.emplace_back(c[n * v] * scale, c[n * v + 1] * scale, c[n * v + 2] * scale,
                                     n == 4 ? c[n * v + 3] * scale : 1.0);
      }
      for (int set = 0; set < 8; ++set) {
        const int uv = attribute("TEXCOORD_" + std::to_string(set));
        if (uv < 0) continue;
        const std::vector<double> values =
            read_accessor(uv, where + " TEXCOORD_" + std::to_string(set), {TINYGLTF_TYPE_VEC2});
        if (values.size() != 2 * vertices) continue;
        mesh.uvs.resize(std::size_t(set) + 1);
        for (std::size_t v = 0; v < vertices; ++v)  // V up, as assimp gives it
          mesh.uvs[std::size_t(set)].emplace_back(values[2 * v], 1.0 - values[2 * v + 1]);
      }
      std::vector<std::uint32_t> corners;
      if (primitive.indices >= 0) {
        corners = indices(primitive.indices, vertices, where);
      } else {
        corners.resize(vertices);
        for (std::size_t v = 0; v < vertices; ++v) corners[v] = std::uint32_t(v);
      }
      add_faces(mesh, primitive.mode, corners);
      if (primitive.material >= 0) {
        element(model_.materials, primitive.material, "material", where);
        mesh.material = primitive.material;
      } else {
        mesh.material = int(graph_.materials.size()) - 1;  // the default material
      }
    }
  }
  std::vector<std::size_t> first_primitive_;  // per glTF mesh, its first graph mesh

  static glm::dmat4 local_of(const tinygltf::Node& node, SceneJointPose& rest) {
    if (node.matrix.size() == 16) {
      glm::dmat4 m;
      for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = node.matrix[std::size_t(i)];
      rest = scene_joint_pose(m);
      return m;
    }
    if (node.translation.size() == 3)
      rest.translation = {node.translation[0], node.translation[1], node.translation[2]};
    if (node.rotation.size() == 4)  // x, y, z, w
      rest.rotation =
          glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (node.scale.size() == 3) rest.scale = {node.scale[0], node.scale[1], node.scale[2]};
    return scene_joint_matrix(rest);
  }

  std::string node_name(int index) const {
    const std::string& name = model_.nodes[std::size_t(index)].name;
    return name.empty() ? "nodes[" + std::to_string(index) + "]" : name;
  }

  void add_nodes() {
    int scene = model_.defaultScene;
    if (scene < 0 && !model_.scenes.empty()) scene = 0;
    std::vector<int> roots;
    if (scene >= 0) roots = element(model_.scenes, scene, "scene", "the file").nodes;
    // One root is the scene's root; several (or none) hang below a node "ROOT", as assimp does.
    std::vector<std::pair<int, int>> stack;  // (glTF node, parent in the graph)
    if (roots.size() != 1) {
      SceneGraphNode& root = graph_.nodes.emplace_back();
      root.name = "ROOT";
      for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.emplace_back(*r, 0);
    } else {
      stack.emplace_back(roots.front(), -1);
    }
    std::vector<bool> placed(model_.nodes.size(), false);
    while (!stack.empty()) {
      const auto [index, parent] = stack.back();
      stack.pop_back();
      const tinygltf::Node& node =
          element(model_.nodes, index, "node",
                  parent < 0 ? std::string("the scene")
                             : "node '" + graph_.nodes[std::size_t(parent)].name + "'");
      if (placed[std::size_t(index)])
        fail("node " + std::to_string(index) + " '" + node_name(index) +
             "' is placed twice in the node tree (a cycle, or two parents)");
      placed[std::size_t(index)] = true;
      const int ours = int(graph_.nodes.size());
      SceneGraphNode& added = graph_.nodes.emplace_back();
      added.name = node_name(index);
      added.local = local_of(node, added.rest);
      added.parent = parent;
      if (parent >= 0) graph_.nodes[std::size_t(parent)].children.push_back(ours);
      if (node.mesh >= 0) {
        const std::string where = "node '" + node_name(index) + "'";
        const tinygltf::Mesh& mesh = element(model_.meshes, node.mesh, "mesh", where);
        const std::size_t first = first_primitive_[std::size_t(node.mesh)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
          graph_.nodes[std::size_t(ours)].meshes.push_back(unsigned(first + p));
        if (node.skin >= 0) add_skin(node.skin, node.mesh, where);
      }
      for (auto child = node.children.rbegin(); child != node.children.rend(); ++child)
        stack.emplace_back(*child, ours);
    }
  }

  // The skin's joints as bones of each primitive of the mesh, with the weights of JOINTS_0 and
  // WEIGHTS_0.
  void add_skin(int skin_index, int mesh_index, const std::string& where) {
    const tinygltf::Skin& skin = element(model_.skins, skin_index, "skin", where);
    const std::string label = "skin " + std::to_string(skin_index);
    std::vector<glm::dmat4> inverse_bind(skin.joints.size(), glm::dmat4(1.0));
    if (skin.inverseBindMatrices >= 0) {
      const std::vector<double> m =
          read_accessor(skin.inverseBindMatrices, label, {TINYGLTF_TYPE_MAT4});
      if (m.size() < 16 * skin.joints.size())
        fail(label + ": " + std::to_string(m.size() / 16) + " inverse bind matrices for " +
             std::to_string(skin.joints.size()) + " joints");
      for (std::size_t j = 0; j < skin.joints.size(); ++j)
        for (int i = 0; i < 16; ++i)
          glm::value_ptr(inverse_bind[j])[i] = m[16 * j + std::size_t(i)];
    }
    for (const int joint : skin.joints) element(model_.nodes, joint, "node", label);
    const tinygltf::Mesh& mesh = model_.meshes[std::size_t(mesh_index)];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      SceneGraphMesh& ours = graph_.meshes[first_primitive_[std::size_t(mesh_index)] + p];
      ours.bones.clear();
      for (std::size_t j = 0; j < skin.joints.size(); ++j)
        ours.bones.push_back({node_name(skin.joints[j]), inverse_bind[j], {}});
      const tinygltf::Primitive& primitive = mesh.primitives[p];
      const auto joints = primitive.attributes.find("JOINTS_0");
      const auto weights = primitive.attributes.find("WEIGHTS_0");
      if (joints == primitive.attributes.end() || weights == primitive.attributes.end()) continue;
      const std::string at = where + " primitive " + std::to_string(p);
      const std::vector<double> j =
          read_accessor(joints->second, at + " JOINTS_0", {TINYGLTF_TYPE_VEC4});
      const std::vector<double> w =
          read_accessor(weights->second, at + " WEIGHTS_0", {TINYGLTF_TYPE_VEC4});
      if (j.size() != w.size()) continue;
      const std::size_t vertices = j.size() / 4;
      for (std::size_t v = 0; v < vertices && v < ours.positions.size(); ++v)
        for (std::size_t k = 0; k < 4; ++k) {
          const double bone = j[4 * v + k], weight = w[4 * v + k];
          if (weight > 0.0 && bone < double(ours.bones.size()))
            ours.bones[std::size_t(bone)].weights.emplace_back(std::uint32_t(v), float(weight));
        }
    }
  }

  void add_animation(int a) {
    const tinygltf::Animation& source = model_.animations[std::size_t(a)];
    const std::string label = "animation " + std::to_string(a);
    SceneGraphAnimation& animation = graph_.animations.emplace_back();
    animation.name = source.name;
    animation.ticks_per_second = 1000.0;  // milliseconds, as assimp keys glTF's seconds
    std::map<int, SceneGraphChannel> of_node;
    for (const tinygltf::AnimationChannel& channel : source.channels) {
      if (channel.sampler < 0 || std::size_t(channel.sampler) >= source.samplers.size()) continue;
      if (channel.target_node < 0) continue;
      element(model_.nodes, channel.target_node, "node", label);
      const bool translation = channel.target_path == "translation";
      const bool rotation = channel.target_path == "rotation";
      const bool scale = channel.target_path == "scale";
      if (!translation && !rotation && !scale) continue;  // morph weights move no joint
      const tinygltf::AnimationSampler& sampler = source.samplers[std::size_t(channel.sampler)];
      const std::vector<double> times = read_accessor(sampler.input, label, {TINYGLTF_TYPE_SCALAR});
      const std::vector<double> values = read_accessor(
          sampler.output, label, {rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3});
      const std::size_t n = rotation ? 4 : 3;
      // A cubic spline keeps an in-tangent, the value and an out-tangent per key.
      const bool cubic = sampler.interpolation == "CUBICSPLINE";
      const std::size_t per_key = cubic ? 3 : 1;
      if (values.size() < times.size() * per_key * n)
        fail(label + ": a sampler has " + std::to_string(values.size() / n) + " values for " +
             std::to_string(times.size()) + " keys");
      SceneGraphChannel& keys = of_node[channel.target_node];
      keys.node = node_name(channel.target_node);
      for (std::size_t k = 0; k < times.size(); ++k) {
        // Milliseconds in single precision, as assimp keys them: a clip's frame count
        // (floor(duration * rate) + 1) then rounds as it did.
        const double time = double(float(times[k]) * 1000.0f);
        const double* v = values.data() + (k * per_key + (cubic ? 1 : 0)) * n;
        if (rotation)
          keys.rotations.push_back({time, glm::dquat(v[3], v[0], v[1], v[2])});
        else if (translation)
          keys.positions.push_back({time, glm::dvec3(v[0], v[1], v[2])});
        else
          keys.scales.push_back({time, glm::dvec3(v[0], v[1], v[2])});
      }
    }
    // The duration is the latest of the channels' last keys, as assimp takes it.
    for (auto& [node, keys] : of_node) {
      for (const double last : {keys.positions.empty() ? 0.0 : keys.positions.back().time,
                                keys.rotations.empty() ? 0.0 : keys.rotations.back().time,
                                keys.scales.empty() ? 0.0 : keys.scales.back().time})
        if (last > animation.duration) animation.duration = last;
      animation.channels.push_back(std::move(keys));
    }
  }

  // A texture slot: its image in graph_.images (-1 for none) and its texture coordinate set.
  MeshTextureRef texture_slot(int texture, int uv_set, const std::string& where) {
    MeshTextureRef ref;
    if (texture < 0) return ref;
    const tinygltf::Texture& source = element(model_.textures, texture, "texture", where);
    if (source.source < 0) return ref;
    element(model_.images, source.source, "image", "texture " + std::to_string(texture));
    ref.texture = image(source.source);
    ref.uv_set = uv_set >= 0 && uv_set < 8 ? uv_set : 0;
    return ref;
  }

  MeshMaterial material(const tinygltf::Material& source) {
    MeshMaterial material;
    material.name = source.name;
    const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
    const std::string where = "material '" + source.name + "'";
    auto finite = [](double v) { return std::isfinite(v); };
    if (pbr.baseColorFactor.size() == 4 &&
        std::all_of(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(), finite))
      material.base_color = glm::clamp(glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                                 pbr.baseColorFactor[2], pbr.baseColorFactor[3]),
                                       0.0f, 1.0f);
    material.base_color_texture =
        texture_slot(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, where);
    if (finite(pbr.metallicFactor)) material.metallic = float(pbr.metallicFactor);
    if (finite(pbr.roughnessFactor)) material.roughness = float(pbr.roughnessFactor);
    material.metallic_roughness_texture = texture_slot(
        pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, where);
    material.normal_texture =
        texture_slot(source.normalTexture.index, source.normalTexture.texCoord, where);
    material.emissive_texture =
        texture_slot(source.emissiveTexture.index, source.emissiveTexture.texCoord, where);
    if (source.emissiveFactor.size() == 3 &&
        std::all_of(source.emissiveFactor.begin(), source.emissiveFactor.end(), finite))
      material.emissive = glm::clamp(
          glm::vec3(source.emissiveFactor[0], source.emissiveFactor[1], source.emissiveFactor[2]),
          0.0f, 1.0f);
    material.alpha_mode = source.alphaMode == "MASK"    ? MeshAlphaMode::kMask
                          : source.alphaMode == "BLEND" ? MeshAlphaMode::kBlend
                                                        : MeshAlphaMode::kOpaque;
    if (finite(source.alphaCutoff)) material.alpha_cutoff = float(source.alphaCutoff);
    material.double_sided = source.doubleSided;
    material.metallic = std::clamp(material.metallic, 0.0f, 1.0f);
    material.roughness = std::clamp(material.roughness, 0.0f, 1.0f);
    material.alpha_cutoff = std::max(material.alpha_cutoff, 0.0f);
    return material;
  }

  // The graph's image for glTF image `index`, taken once: embedded (in a buffer view or a data
  // URI) or read beside the file.
  int image(int index) {
    if (const auto found = image_of_.find(index); found != image_of_.end()) return found->second;
    const int ours = int(graph_.images.size());
    image_of_.emplace(index, ours);
    SceneGraphImage& image = graph_.images.emplace_back();
    const tinygltf::Image& source = model_.images[std::size_t(index)];
    const std::string reference = source.uri.empty() ? "*" + std::to_string(index) : source.uri;
    std::string kind;
    if (source.bufferView >= 0) {
      const tinygltf::BufferView& view = element(model_.bufferViews, source.bufferView,
                                                 "buffer view", "image " + std::to_string(index));
      const auto* data = model_.buffers[std::size_t(view.buffer)].data.data() + view.byteOffset;
      image.texture.bytes.assign(reinterpret_cast<const char*>(data), view.byteLength);
      image.texture.name = std::filesystem::path(source.name).filename().string();
      kind = source.mimeType;
    } else if (!source.image.empty()) {
      image.texture.bytes.assign(source.image.begin(), source.image.end());
      image.texture.name = std::filesystem::path(source.name).filename().string();
      kind = source.mimeType;
    } else if (side_files_ == nullptr || !*side_files_) {
      image.problem = "image '" + reference +
                      "' left out: a file read from memory has no folder to find its images in";
      return ours;
    } else {
      std::string name = reference;
      std::replace(name.begin(), name.end(), '\\', '/');  // Windows exporters' separators
      // Relative to the file; an absolute path names another machine's disk, so only its file
      // name is looked for beside the file.
      const bool absolute = name.starts_with("/") || (name.size() > 1 && name[1] == ':');
      std::vector<std::string> candidates;
      if (!absolute) candidates = {name, percent_decoded(name)};
      candidates.push_back(std::filesystem::path(percent_decoded(name)).filename().string());
      std::optional<std::string> bytes;
      std::string found;
      for (const std::string& candidate : candidates) {
        if (bytes) break;
        bytes = (*side_files_)(candidate);
        found = candidate;
      }
      if (!bytes) {
        image.problem = "image '" + reference + "' left out: no such file beside it (" +
                        (file_.parent_path() / candidates.back()).string() + ")";
        return ours;
      }
      image.texture.bytes = std::move(*bytes);
      image.texture.name = std::filesystem::path(found).filename().string();
      kind = scene_file_extension(found);
    }
    if (kind.starts_with("image/")) kind = kind.substr(6);
    image.texture.mime_type = image_mime_type(image.texture.bytes, kind);
    if (image.texture.mime_type.empty())
      image.problem = "image '" + reference +
                      "' left out: it is none of PNG, JPEG, TGA, BMP, GIF and PSD (glTF takes PNG "
                      "and JPEG; the others are turned into PNG)";
    return ours;
  }

  const tinygltf::Model& model_;
  const std::filesystem::path& file_;
  const SideFileReader* side_files_;
  SceneGraph graph_;
  std::unordered_map<int, int> image_of_;
};

// tinygltf's messages, one line.
std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ';');
  return text;
}

// A .glb's 12-byte header and its JSON chunk's, checked before tinygltf (which says only
// "Invalid glTF binary"): what a truncated or mislabelled file is told by.
void check_glb_header(std::string_view bytes, const std::filesystem::path& file) {
  auto fail = [&](const std::string& problem) { throw MeshReadError(file, 0, problem); };
  auto word = [&](std::size_t at) {
    std::uint32_t value = 0;
    std::memcpy(&value, bytes.data() + at, sizeof value);
    return value;
  };
  if (bytes.size() < 20)
    fail("not a binary glTF: " + std::to_string(bytes.size()) + " bytes, less than its headers");
  if (!bytes.starts_with("glTF")) fail("not a binary glTF: it does not start with \"glTF\"");
  if (word(4) != 2) fail("binary glTF version " + std::to_string(word(4)) + "; only 2 is read");
  if (word(8) > bytes.size())
    fail("a truncated binary glTF: the header says " + std::to_string(word(8)) +
         " bytes, the file has " + std::to_string(bytes.size()));
  if (word(16) != 0x4E4F534Au) fail("binary glTF whose first chunk is not its JSON");
  if (word(12) > bytes.size() - 20)
    fail("a truncated binary glTF: the JSON chunk says " + std::to_string(word(12)) + " bytes, " +
         std::to_string(bytes.size() - 20) + " follow");
}

}  // namespace

bool gltf_needs_assimp(std::string_view bytes, const std::filesystem::path& file) {
  return json_of(bytes, file).find("KHR_draco_mesh_compression") != std::string_view::npos;
}

SceneGraph parse_gltf_graph(std::string_view bytes, const std::filesystem::path& file,
                            const SideFileReader* side_files, MeshWarnings& warnings) {
  if (bytes.empty()) throw MeshReadError(file, 0, "the file is empty");
  if (bytes.size() > std::numeric_limits<unsigned int>::max())
    throw MeshReadError(file, 0, "the file is larger than 4 GiB");
  if (is_binary(file)) check_glb_header(bytes, file);
  FileAccess access;
  access.side_files = side_files;
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(
      {&file_exists, &expand_file_path, &read_whole_file, &write_whole_file, &access});
  loader.SetImageLoader(&keep_image_bytes, nullptr);
  tinygltf::Model model;
  std::string error, warning;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool read =
      is_binary(file)
          ? loader.LoadBinaryFromMemory(&model, &error, &warning, data, unsigned(bytes.size()), "")
          : loader.LoadASCIIFromString(&model, &error, &warning, bytes.data(),
                                       unsigned(bytes.size()), "");
  if (!read)
    throw MeshReadError(file, 0,
                        "cannot be read as " + scene_format_name(file) +
                            (error.empty() ? std::string() : ": " + one_line(error)));
  // tinygltf's own notes (an unknown extension, a field of the wrong type it passed over).
  std::size_t from = 0;
  while (from < warning.size()) {
    const std::size_t end = std::min(warning.find('\n', from), warning.size());
    if (end > from) warnings.push_back(located_message(file, 0, warning.substr(from, end - from)));
    from = end + 1;
  }
  return GltfReader(model, file, side_files).build();
}

ImportedScene parse_gltf(std::string_view bytes, const std::filesystem::path& file,
                         const SideFileReader* side_files, MeshWarnings& warnings) {
  const SceneGraph graph = parse_gltf_graph(bytes, file, side_files, warnings);
  if (graph.meshes.empty())
    throw MeshReadError(file, 0,
                        "no meshes: the file has no surface to read (only cameras, lights or "
                        "animation)");
  ImportedScene scene = imported_scene_from(graph, file, warnings);
  scene.file_up_axis = UpAxisChoice{UpAxis::kY, "file", "glTF 2.0 is Y-up by its specification"};
  return scene;
}

SceneMotion parse_gltf_motion(std::string_view bytes, const std::filesystem::path& file,
                              const SideFileReader* side_files, MeshWarnings& warnings) {
  const SceneGraph graph = parse_gltf_graph(bytes, file, side_files, warnings);
  SceneMotion motion = scene_motion_from(graph, file, warnings);
  motion.file_up_axis = UpAxisChoice{UpAxis::kY, "file", "glTF 2.0 is Y-up by its specification"};
  return motion;
}

}  // namespace a3d
