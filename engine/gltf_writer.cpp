#include "engine/gltf_writer.h"

#include "engine/error.h"

#include "engine/file_io.h"
#include "engine/lowercase.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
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
      case 2:
        return "VEC2";
      case 3:
        return "VEC3";
      case 4:
        return "VEC4";
      case 16:
        return "MAT4";
      default:
        throw Error(ErrorKind::kInternal, "no glTF accessor type has this many components");
    }
  }

  Json& doc_;
  std::string bytes_;
};

Json vector_json(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

// The parts to write: the scene's, or one of everything.
std::vector<GltfMeshPart> parts_of(const GltfScene& scene) {
  if (!scene.parts.empty()) return scene.parts;
  GltfMeshPart all;
  all.name = scene.mesh_name;
  all.vertex_count = int(scene.positions.size());
  all.triangle_count = int(scene.triangles.size());
  all.uv_sets = int(scene.uvs.size());
  return {all};
}

void check_look(const GltfScene& scene, const std::vector<GltfMeshPart>& parts) {
  const std::size_t vertices = scene.positions.size();
  for (const auto& set : scene.uvs)
    if (set.size() != vertices)
      throw Error(ErrorKind::kBadInput,
                  "glTF export: a texture coordinate set does not fit the mesh");
  if (!scene.tangents.empty() && scene.tangents.size() != vertices)
    throw Error(ErrorKind::kBadInput, "glTF export: one tangent per position is needed");
  if (!scene.colors.empty() && scene.colors.size() != vertices)
    throw Error(ErrorKind::kBadInput, "glTF export: one colour per position is needed");
  for (const GltfMeshPart& part : parts) {
    if (part.first_vertex < 0 || part.vertex_count < 0 ||
        std::size_t(part.first_vertex) + std::size_t(part.vertex_count) > vertices ||
        part.first_triangle < 0 || part.triangle_count < 0 ||
        std::size_t(part.first_triangle) + std::size_t(part.triangle_count) >
            scene.triangles.size())
      throw Error(ErrorKind::kBadInput,
                  "glTF export: mesh '" + part.name + "' lies outside the mesh");
    if (part.uv_sets < 0 || std::size_t(part.uv_sets) > scene.uvs.size())
      throw Error(ErrorKind::kBadInput, "glTF export: mesh '" + part.name +
                                            "' names texture coordinates the scene lacks");
    if (part.material < -1 || part.material >= int(scene.materials.size()))
      throw Error(ErrorKind::kBadInput, "glTF export: mesh '" + part.name + "' names no material");
  }
  for (const MeshMaterial& material : scene.materials)
    for (const MeshTextureRef& ref :
         {material.base_color_texture, material.metallic_roughness_texture, material.normal_texture,
          material.emissive_texture})
      if (ref.texture < -1 || ref.texture >= int(scene.images.size()) || ref.uv_set < 0)
        throw Error(ErrorKind::kBadInput, "glTF export: material '" + material.name +
                                              "' names an image that does not exist");
}

Json texture_json(const MeshTextureRef& ref) {
  Json texture = {{"index", ref.texture}};
  if (ref.uv_set != 0) texture["texCoord"] = ref.uv_set;
  return texture;
}

Json material_json(const MeshMaterial& material) {
  Json pbr = {{"baseColorFactor",
               {material.base_color.r, material.base_color.g, material.base_color.b,
                material.base_color.a}},
              {"metallicFactor", material.metallic},
              {"roughnessFactor", material.roughness}};
  if (material.base_color_texture.texture >= 0)
    pbr["baseColorTexture"] = texture_json(material.base_color_texture);
  if (material.metallic_roughness_texture.texture >= 0)
    pbr["metallicRoughnessTexture"] = texture_json(material.metallic_roughness_texture);
  Json json;
  if (!material.name.empty()) json["name"] = material.name;
  json["pbrMetallicRoughness"] = pbr;
  if (material.normal_texture.texture >= 0)
    json["normalTexture"] = texture_json(material.normal_texture);
  if (material.emissive_texture.texture >= 0)
    json["emissiveTexture"] = texture_json(material.emissive_texture);
  if (material.emissive != glm::vec3(0.0f))
    json["emissiveFactor"] = {material.emissive.r, material.emissive.g, material.emissive.b};
  if (material.alpha_mode == MeshAlphaMode::kMask) {
    json["alphaMode"] = "MASK";
    json["alphaCutoff"] = material.alpha_cutoff;
  } else if (material.alpha_mode == MeshAlphaMode::kBlend) {
    json["alphaMode"] = "BLEND";
  }
  if (material.double_sided) json["doubleSided"] = true;
  return json;
}

// The document and its buffer (byteLength set, uri left to the container). Images go into
// the buffer unless `image_uris` names them.
std::pair<Json, std::string> build(const GltfScene& scene,
                                   const std::vector<std::string>& image_uris) {
  if (scene.normals.size() != scene.positions.size())
    throw Error(ErrorKind::kBadInput, "glTF export: one normal per position is needed");
  const bool skinned = !scene.joints.empty();
  if (skinned && (scene.inverse_bind.size() != scene.joints.size() ||
                  scene.vertex_joints.size() != scene.positions.size() ||
                  scene.vertex_weights.size() != scene.positions.size()))
    throw Error(ErrorKind::kBadInput, "glTF export: the skin does not fit the mesh or its joints");
  const std::vector<GltfMeshPart> parts = parts_of(scene);
  check_look(scene, parts);
  if (!image_uris.empty() && image_uris.size() != scene.images.size())
    throw Error(ErrorKind::kBadInput, "glTF export: one URI per image is needed");

  Json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "Animate3D"}};
  BufferBuilder buffer(doc);

  // Each part's primitive; a part without triangles has nothing to draw (and an accessor of
  // no elements is invalid), so it is left out.
  Json meshes = Json::array();
  std::vector<std::string> node_names;
  std::vector<float> floats;
  for (const GltfMeshPart& part : parts) {
    if (part.triangle_count == 0 || part.vertex_count == 0) continue;
    const std::size_t first = std::size_t(part.first_vertex),
                      count = std::size_t(part.vertex_count);
    auto vec3s = [&](const std::vector<glm::vec3>& data) {
      floats.clear();
      for (std::size_t v = first; v < first + count; ++v)
        floats.insert(floats.end(), {data[v].x, data[v].y, data[v].z});
      return floats;
    };
    Json attributes = {
        {"POSITION", buffer.add_floats(vec3s(scene.positions), 3, true, kArrayBuffer)},
        {"NORMAL", buffer.add_floats(vec3s(scene.normals), 3, false, kArrayBuffer)}};
    if (!scene.tangents.empty()) {
      floats.clear();
      for (std::size_t v = first; v < first + count; ++v) {
        const glm::vec4& t = scene.tangents[v];
        floats.insert(floats.end(), {t.x, t.y, t.z, t.w < 0.0f ? -1.0f : 1.0f});
      }
      attributes["TANGENT"] = buffer.add_floats(floats, 4, false, kArrayBuffer);
    }
    for (int k = 0; k < part.uv_sets; ++k) {
      floats.clear();
      for (std::size_t v = first; v < first + count; ++v) {
        const glm::vec2 uv = scene.uvs[std::size_t(k)][v];
        floats.insert(floats.end(), {uv.x, uv.y});
      }
      attributes["TEXCOORD_" + std::to_string(k)] =
          buffer.add_floats(floats, 2, false, kArrayBuffer);
    }
    if (!scene.colors.empty()) {
      floats.clear();
      for (std::size_t v = first; v < first + count; ++v) {
        const glm::vec4 c = glm::clamp(scene.colors[v], 0.0f, 1.0f);
        floats.insert(floats.end(), {c.r, c.g, c.b});
        if (scene.color_alpha) floats.push_back(c.a);
      }
      attributes["COLOR_0"] =
          buffer.add_floats(floats, scene.color_alpha ? 4 : 3, false, kArrayBuffer);
    }
    if (skinned) {
      std::vector<std::uint32_t> joint_data;
      joint_data.reserve(count * 4);
      floats.clear();
      for (std::size_t v = first; v < first + count; ++v) {
        for (int j : scene.vertex_joints[v]) {
          if (j < 0 || std::size_t(j) >= scene.joints.size())
            throw Error(ErrorKind::kBadInput,
                        "glTF export: a vertex names a joint that does not exist");
          joint_data.push_back(std::uint32_t(j));
        }
        floats.insert(floats.end(), scene.vertex_weights[v].begin(), scene.vertex_weights[v].end());
      }
      attributes["JOINTS_0"] = buffer.add_unsigned(
          joint_data, 4, std::uint32_t(scene.joints.size() - 1), true, kArrayBuffer);
      attributes["WEIGHTS_0"] = buffer.add_floats(floats, 4, false, kArrayBuffer);
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(std::size_t(part.triangle_count) * 3);
    for (int t = part.first_triangle; t < part.first_triangle + part.triangle_count; ++t)
      for (int v : scene.triangles[std::size_t(t)]) {
        if (v < 0 || std::size_t(v) >= scene.positions.size())
          throw Error(ErrorKind::kBadInput,
                      "glTF export: a triangle names a vertex that does not exist");
        if (v < part.first_vertex || std::size_t(v) >= first + count)
          throw Error(ErrorKind::kBadInput, "glTF export: a triangle of mesh '" + part.name +
                                                "' names a vertex of another mesh");
        indices.push_back(std::uint32_t(v - part.first_vertex));
      }
    const std::uint32_t largest_index = *std::max_element(indices.begin(), indices.end());
    // Unsigned short indices only below 65535: that value is the primitive restart index.
    const int index_accessor = buffer.add_unsigned(
        indices, 1, largest_index >= 0xFFFF ? 0x10000 : largest_index, false, kElementArrayBuffer);
    Json primitive = {{"attributes", attributes}, {"indices", index_accessor}, {"mode", 4}};
    if (part.material >= 0) primitive["material"] = part.material;
    meshes.push_back({{"name", part.name}, {"primitives", Json::array({primitive})}});
    node_names.push_back(part.node_name.empty() ? part.name : part.node_name);
  }

  doc["nodes"] = Json::array();
  Json skin;
  if (skinned) {
    floats.clear();
    for (const glm::dmat4& m : scene.inverse_bind)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)  // column-major, as glTF stores matrices
          floats.push_back(r == 3 ? (c == 3 ? 1.0f : 0.0f) : float(m[c][r]));
    const int ibm = buffer.add_floats(floats, 16, false);

    // Node 0 is the armature, joint j is node j + 1, the mesh nodes come last.
    Json armature = {{"name", scene.armature_name}};
    std::vector<std::vector<int>> children(scene.joints.size() + 1);
    for (std::size_t j = 0; j < scene.joints.size(); ++j) {
      const int parent = scene.joints[j].parent;
      if (parent >= int(j))
        throw Error(ErrorKind::kBadInput, "glTF export: joints must come parents first");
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
  Json roots = Json::array();
  if (skinned) roots.push_back(0);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    Json node = {{"name", node_names[m]}, {"mesh", int(m)}};
    if (skinned) node["skin"] = 0;
    roots.push_back(int(doc["nodes"].size()));
    doc["nodes"].push_back(node);
  }
  if (!meshes.empty()) doc["meshes"] = meshes;  // none: a skeleton and its motion alone
  if (skinned) doc["skins"] = Json::array({skin});
  doc["scenes"] = Json::array({{{"name", "Scene"}, {"nodes", roots}}});
  doc["scene"] = 0;

  if (!scene.materials.empty()) {
    doc["materials"] = Json::array();
    for (const MeshMaterial& material : scene.materials)
      doc["materials"].push_back(material_json(material));
  }

  Json animations = Json::array();
  for (const GltfAnimation& animation : scene.animations) {
    Json samplers = Json::array(), channels = Json::array();
    for (const GltfChannel& channel : animation.channels) {
      if (channel.joint < 0 || std::size_t(channel.joint) >= scene.joints.size())
        throw Error(ErrorKind::kBadInput, "glTF export: an animation channel names no joint");
      if (channel.times.empty() || channel.values.size() != channel.times.size())
        throw Error(ErrorKind::kBadInput,
                    "glTF export: an animation channel needs one value per time");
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

  if (!scene.images.empty()) {
    doc["samplers"] = Json::array(
        {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 10497}, {"wrapT", 10497}}});
    doc["images"] = Json::array();
    doc["textures"] = Json::array();
    for (std::size_t i = 0; i < scene.images.size(); ++i) {
      const MeshTexture& image = scene.images[i];
      if (image.mime_type != "image/png" && image.mime_type != "image/jpeg")
        throw Error(ErrorKind::kBadInput,
                    "glTF export: image '" + image.name + "' is " +
                        (image.mime_type.empty() ? "of no type" : image.mime_type) +
                        "; glTF takes PNG and JPEG");
      Json json;
      if (!image.name.empty()) json["name"] = image.name;
      if (image_uris.empty()) {
        json["bufferView"] = buffer.add_view(image.bytes.data(), image.bytes.size(), 0);
        json["mimeType"] = image.mime_type;
      } else {
        json["uri"] = image_uris[i];
      }
      doc["images"].push_back(json);
      doc["textures"].push_back({{"sampler", 0}, {"source", int(i)}});
    }
  }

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

// A file name as a relative URI: RFC 3986's unreserved characters kept, every other byte
// (a space, UTF-8) percent-encoded.
std::string uri_escaped(const std::string& name) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out.push_back(char(c));
    } else {
      out.push_back('%');
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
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

std::string format_gltf(const GltfScene& scene, const std::vector<std::string>& image_uris) {
  auto [doc, bytes] = build(scene, image_uris);
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bytes);
  return doc.dump(1) + '\n';
}

std::string format_glb(const GltfScene& scene) {
  auto [doc, bytes] = build(scene, {});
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

std::vector<std::string> gltf_image_file_names(const GltfScene& scene,
                                               const std::filesystem::path& gltf_file) {
  std::vector<std::string> names;
  std::set<std::string> taken = {lowercase(gltf_file.filename().string())};
  for (std::size_t i = 0; i < scene.images.size(); ++i) {
    const MeshTexture& image = scene.images[i];
    const std::string extension = image.mime_type == "image/jpeg" ? ".jpg" : ".png";
    std::string name = image.name;
    std::replace(name.begin(), name.end(), '\\', '/');
    name = std::filesystem::path(name).filename().string();
    // Only a plain file name: no control characters, nothing a folder would read as a path.
    if (name == "." || name == ".." ||
        std::any_of(name.begin(), name.end(), [](unsigned char c) { return c < 0x20; }))
      name.clear();
    const std::string own = lowercase(std::filesystem::path(name).extension().string());
    const bool fits =
        image.mime_type == "image/jpeg" ? own == ".jpg" || own == ".jpeg" : own == ".png";
    if (!name.empty() && !fits) name += extension;
    if (name.empty() || taken.count(lowercase(name)))
      name = gltf_file.stem().string() + "_image" + std::to_string(i) + extension;
    for (int n = 1; taken.count(lowercase(name)); ++n)  // a made-up name another image has
      name = gltf_file.stem().string() + "_image" + std::to_string(i) + "_" + std::to_string(n) +
             extension;
    taken.insert(lowercase(name));
    names.push_back(name);
  }
  return names;
}

void write_gltf(const std::filesystem::path& file, const GltfScene& scene) {
  const std::string extension = lowercase(file.extension().string());
  if (extension == ".glb") {
    write_file_atomically(file, format_glb(scene));
  } else if (extension == ".gltf") {
    const std::vector<std::string> names = gltf_image_file_names(scene, file);
    std::vector<std::string> uris;
    for (std::size_t i = 0; i < names.size(); ++i) {
      write_file_atomically(file.parent_path() / names[i], scene.images[i].bytes);
      uris.push_back(uri_escaped(names[i]));
    }
    write_file_atomically(file, format_gltf(scene, uris));
  } else {
    throw Error(ErrorKind::kUsage, file.string() + ": a glTF file ends in .glb or .gltf");
  }
}

}  // namespace a3d
