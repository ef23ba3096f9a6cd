#include "engine/gltf_writer.h"

#include "engine/file_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace a3d {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// The binary buffer and the JSON arrays that describe its pieces.
class BufferBuilder {
 public:
  explicit BufferBuilder(Json& doc) : doc_(doc) {
    doc_["bufferViews"] = Json::array();
    doc_["accessors"] = Json::array();
  }

  const std::string& bytes() const { return bytes_; }

  // Appends a buffer view holding `data`, aligned to 4 bytes; returns its index.
  int add_view(const void* data, std::size_t size, int target) {
    while (bytes_.size() % 4 != 0) bytes_.push_back('\0');
    Json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target != 0) view["target"] = target;
    bytes_.append(static_cast<const char*>(data), size);
    doc_["bufferViews"].push_back(view);
    return int(doc_["bufferViews"].size()) - 1;
  }

  // A float accessor of `components` per element (1 scalar, 3 VEC3, 4 VEC4, 16 MAT4), with
  // min and max when `bounds`.
  int add_floats(const std::vector<float>& data, int components, bool bounds, int target = 0) {
    const int view = add_view(data.data(), data.size() * sizeof(float), target);
    const std::size_t count = data.size() / std::size_t(components);
    Json accessor = {{"bufferView", view},
                     {"componentType", kFloat},
                     {"count", count},
                     {"type", type_name(components)}};
    if (bounds) {
      std::vector<float> lo(std::size_t(components), std::numeric_limits<float>::infinity());
      std::vector<float> hi(std::size_t(components), -std::numeric_limits<float>::infinity());
      for (std::size_t i = 0; i < data.size(); ++i) {
        const std::size_t c = i % std::size_t(components);
        lo[c] = std::min(lo[c], data[i]);
        hi[c] = std::max(hi[c], data[i]);
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    doc_["accessors"].push_back(accessor);
    return int(doc_["accessors"].size()) - 1;
  }

  // An unsigned integer accessor in the smallest of `types` (byte, short, int) that holds
  // `largest`.
  int add_unsigned(const std::vector<std::uint32_t>& data, int components, std::uint32_t largest,
                   bool allow_byte, int target) {
    int component_type = kUnsignedInt;
    std::string packed;
    if (allow_byte && largest <= 0xFF) {
      component_type = kUnsignedByte;
      for (std::uint32_t v : data) packed.push_back(char(std::uint8_t(v)));
    } else if (largest <= 0xFFFF) {
      component_type = kUnsignedShort;
      for (std::uint32_t v : data) {
        const std::uint16_t s = std::uint16_t(v);
        packed.append(reinterpret_cast<const char*>(&s), sizeof s);
      }
    } else {
      packed.assign(reinterpret_cast<const char*>(data.data()),
                    data.size() * sizeof(std::uint32_t));
    }
    const int view = add_view(packed.data(), packed.size(), target);
    doc_["accessors"].push_back({{"bufferView", view},
                                 {"componentType", component_type},
                                 {"count", data.size() / std::size_t(components)},
                                 {"type", type_name(components)}});
    return int(doc_["accessors"].size()) - 1;
  }

 private:
  static const char* type_name(int components) {
    switch (components) {
      case 1:
        return "SCALAR";
      case 3:
        return "VEC3";
      case 4:
        return "VEC4";
      case 16:
        return "MAT4";
      default:
        throw std::logic_error("no glTF accessor type has this many components");
    }
  }

  Json& doc_;
  std::string bytes_;
};

Json vector_json(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// The document and its buffer (byteLength set, uri left to the container).
std::pair<Json, std::string> build(const GltfScene& scene) {
  if (scene.normals.size() != scene.positions.size())
    throw std::invalid_argument("glTF export: one normal per position is needed");
  const bool skinned = !scene.joints.empty();
  if (skinned && (scene.inverse_bind.size() != scene.joints.size() ||
                  scene.vertex_joints.size() != scene.positions.size() ||
                  scene.vertex_weights.size() != scene.positions.size()))
    throw std::invalid_argument("glTF export: the skin does not fit the mesh or its joints");

  Json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "Animate3D"}};
  BufferBuilder buffer(doc);

  std::vector<float> floats;
  floats.reserve(scene.positions.size() * 3);
  for (const glm::vec3& p : scene.positions) floats.insert(floats.end(), {p.x, p.y, p.z});
  const int position_accessor = buffer.add_floats(floats, 3, true, kArrayBuffer);
  floats.clear();
  for (const glm::vec3& n : scene.normals) floats.insert(floats.end(), {n.x, n.y, n.z});
  const int normal_accessor = buffer.add_floats(floats, 3, false, kArrayBuffer);

  std::vector<std::uint32_t> indices;
  indices.reserve(scene.triangles.size() * 3);
  for (const auto& t : scene.triangles)
    for (int v : t) {
      if (v < 0 || std::size_t(v) >= scene.positions.size())
        throw std::invalid_argument("glTF export: a triangle names a vertex that does not exist");
      indices.push_back(std::uint32_t(v));
    }
  const std::uint32_t largest_index =
      indices.empty() ? 0 : *std::max_element(indices.begin(), indices.end());
  // Unsigned short indices only below 65535: that value is the primitive restart index.
  const int index_accessor = buffer.add_unsigned(
      indices, 1, largest_index >= 0xFFFF ? 0x10000 : largest_index, false, kElementArrayBuffer);

  Json attributes = {{"POSITION", position_accessor}, {"NORMAL", normal_accessor}};
  doc["nodes"] = Json::array();
  Json skin;
  if (skinned) {
    std::vector<std::uint32_t> joint_data;
    joint_data.reserve(scene.vertex_joints.size() * 4);
    for (const auto& vj : scene.vertex_joints)
      for (int j : vj) {
        if (j < 0 || std::size_t(j) >= scene.joints.size())
          throw std::invalid_argument("glTF export: a vertex names a joint that does not exist");
        joint_data.push_back(std::uint32_t(j));
      }
    attributes["JOINTS_0"] = buffer.add_unsigned(
        joint_data, 4, std::uint32_t(scene.joints.size() - 1), true, kArrayBuffer);
    floats.clear();
    for (const auto& w : scene.vertex_weights) floats.insert(floats.end(), w.begin(), w.end());
    attributes["WEIGHTS_0"] = buffer.add_floats(floats, 4, false, kArrayBuffer);

    floats.clear();
    for (const glm::dmat4& m : scene.inverse_bind)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)  // column-major, as glTF stores matrices
          floats.push_back(r == 3 ? (c == 3 ? 1.0f : 0.0f) : float(m[c][r]));
    const int ibm = buffer.add_floats(floats, 16, false);

    // Node 0 is the armature, joint j is node j + 1, the mesh comes last.
    Json armature = {{"name", scene.armature_name}};
    std::vector<std::vector<int>> children(scene.joints.size() + 1);
    for (std::size_t j = 0; j < scene.joints.size(); ++j) {
      const int parent = scene.joints[j].parent;
      if (parent >= int(j))
        throw std::invalid_argument("glTF export: joints must come parents first");
      children[std::size_t(parent + 1)].push_back(int(j) + 1);
    }
    armature["children"] = children[0];
    doc["nodes"].push_back(armature);
    Json skin_joints = Json::array();
    for (std::size_t j = 0; j < scene.joints.size(); ++j) {
      const GltfJoint& joint = scene.joints[j];
      const glm::dquat q = glm::normalize(joint.rotation);
      Json node = {{"name", joint.name},
                   {"translation", vector_json(joint.translation)},
                   {"rotation", {q.x, q.y, q.z, q.w}}};
      if (!children[j + 1].empty()) node["children"] = children[j + 1];
      doc["nodes"].push_back(node);
      skin_joints.push_back(int(j) + 1);
    }
    skin = {{"inverseBindMatrices", ibm}, {"skeleton", 0}, {"joints", skin_joints}};
  }
  const int mesh_node = int(doc["nodes"].size());
  Json mesh_node_json = {{"name", scene.mesh_name}, {"mesh", 0}};
  if (skinned) mesh_node_json["skin"] = 0;
  doc["nodes"].push_back(mesh_node_json);
  doc["meshes"] = Json::array(
      {{{"name", scene.mesh_name},
        {"primitives",
         Json::array({{{"attributes", attributes}, {"indices", index_accessor}, {"mode", 4}}})}}});
  if (skinned) doc["skins"] = Json::array({skin});
  Json roots = Json::array();
  if (skinned) roots.push_back(0);
  roots.push_back(mesh_node);
  doc["scenes"] = Json::array({{{"name", "Scene"}, {"nodes", roots}}});
  doc["scene"] = 0;

  Json animations = Json::array();
  for (const GltfAnimation& animation : scene.animations) {
    Json samplers = Json::array(), channels = Json::array();
    for (const GltfChannel& channel : animation.channels) {
      if (channel.joint < 0 || std::size_t(channel.joint) >= scene.joints.size())
        throw std::invalid_argument("glTF export: an animation channel names no joint");
      if (channel.times.empty() || channel.values.size() != channel.times.size())
        throw std::invalid_argument("glTF export: an animation channel needs one value per time");
      const int input = buffer.add_floats(channel.times, 1, true);
      const bool rotation = channel.path == GltfPath::kRotation;
      floats.clear();
      for (const glm::dvec4& v : channel.values) {
        if (rotation) {
          const glm::dvec4 q = glm::normalize(v);
          floats.insert(floats.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
        } else {
          floats.insert(floats.end(), {float(v.x), float(v.y), float(v.z)});
        }
      }
      const int output = buffer.add_floats(floats, rotation ? 4 : 3, false);
      samplers.push_back({{"input", input},
                          {"output", output},
                          {"interpolation",
                           channel.interpolation == GltfInterpolation::kStep ? "STEP" : "LINEAR"}});
      const char* path = channel.path == GltfPath::kTranslation ? "translation"
                         : rotation                             ? "rotation"
                                                                : "scale";
      channels.push_back({{"sampler", int(samplers.size()) - 1},
                          {"target", {{"node", channel.joint + 1}, {"path", path}}}});
    }
    if (channels.empty()) continue;  // the validator refuses an animation without channels
    animations.push_back(
        {{"name", animation.name}, {"samplers", samplers}, {"channels", channels}});
  }
  if (!animations.empty()) doc["animations"] = animations;

  std::string bytes = buffer.bytes();
  while (bytes.size() % 4 != 0) bytes.push_back('\0');
  doc["buffers"] = Json::array({{{"byteLength", bytes.size()}}});
  return {std::move(doc), std::move(bytes)};
}

std::string base64(const std::string& bytes) {
  static const char* const kDigits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = std::uint8_t(bytes[i]);
    const std::uint32_t b = i + 1 < bytes.size() ? std::uint8_t(bytes[i + 1]) : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? std::uint8_t(bytes[i + 2]) : 0;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out.push_back(kDigits[(triple >> 18) & 63]);
    out.push_back(kDigits[(triple >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kDigits[(triple >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kDigits[triple & 63] : '=');
  }
  return out;
}

void append_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(char((value >> (8 * i)) & 0xFF));  // little endian
}

}  // namespace

std::vector<glm::vec3> area_weighted_normals(const std::vector<glm::vec3>& positions,
                                             const std::vector<std::array<int, 3>>& triangles) {
  std::vector<glm::dvec3> sums(positions.size(), glm::dvec3(0.0));
  for (const auto& t : triangles) {
    const glm::dvec3 a(positions[std::size_t(t[0])]), b(positions[std::size_t(t[1])]),
        c(positions[std::size_t(t[2])]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    for (int v : t) sums[std::size_t(v)] += n;
  }
  std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f, 1.0f, 0.0f));
  for (std::size_t i = 0; i < sums.size(); ++i) {
    const double length = glm::length(sums[i]);
    if (length > 0.0 && std::isfinite(length)) normals[i] = glm::vec3(sums[i] / length);
  }
  return normals;
}

void normalize_gltf_weights(std::array<int, 4>& joints, std::array<float, 4>& weights) {
  float sum = 0.0f;
  for (int k = 0; k < 4; ++k) {
    if (!(weights[std::size_t(k)] > 0.0f) || joints[std::size_t(k)] < 0) {
      weights[std::size_t(k)] = 0.0f;
      joints[std::size_t(k)] = 0;
    }
    sum += weights[std::size_t(k)];
  }
  if (sum <= 0.0f) {
    joints = {0, 0, 0, 0};
    weights = {1.0f, 0.0f, 0.0f, 0.0f};
    return;
  }
  std::size_t largest = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    weights[k] /= sum;
    if (weights[k] > weights[largest]) largest = k;
  }
  double others = 0.0;
  for (std::size_t k = 0; k < 4; ++k)
    if (k != largest) others += double(weights[k]);
  weights[largest] = float(1.0 - others);
}

std::string format_gltf(const GltfScene& scene) {
  auto [doc, bytes] = build(scene);
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bytes);
  return doc.dump(1) + '\n';
}

std::string format_glb(const GltfScene& scene) {
  auto [doc, bytes] = build(scene);
  std::string json = doc.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  std::string out;
  out.reserve(12 + 8 + json.size() + 8 + bytes.size());
  append_u32(out, 0x46546C67);  // "glTF"
  append_u32(out, 2);
  append_u32(out, std::uint32_t(12 + 8 + json.size() + 8 + bytes.size()));
  append_u32(out, std::uint32_t(json.size()));
  append_u32(out, 0x4E4F534A);  // "JSON"
  out += json;
  append_u32(out, std::uint32_t(bytes.size()));
  append_u32(out, 0x004E4942);  // "BIN\0"
  out += bytes;
  return out;
}

void write_gltf(const std::filesystem::path& file, const GltfScene& scene) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (extension == ".glb")
    write_file_atomically(file, format_glb(scene));
  else if (extension == ".gltf")
    write_file_atomically(file, format_gltf(scene));
  else
    throw std::invalid_argument(file.string() + ": a glTF file ends in .glb or .gltf");
}

}  // namespace a3d
