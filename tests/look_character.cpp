#include "tests/look_character.h"

#include "engine/media/image.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace a3d::test {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kSides = 8, kRings = 5;  // the body's tube: 8 sides, rings at y = 0, 0.25 .. 1

// The weights of a vertex at height y: Hips to Spine below 0.5, Spine to Head above.
void weigh(float y, std::array<int, 4>& joints, std::array<float, 4>& weights) {
  if (y <= 0.5f) {
    const float t = y / 0.5f;
    joints = {0, 1, 0, 0};
    weights = {1.0f - t, t, 0.0f, 0.0f};
  } else if (y <= 1.0f) {
    const float t = (y - 0.5f) / 0.5f;
    joints = {1, 2, 0, 0};
    weights = {1.0f - t, t, 0.0f, 0.0f};
  } else {
    joints = {2, 0, 0, 0};
    weights = {1.0f, 0.0f, 0.0f, 0.0f};
  }
  for (std::size_t k = 0; k < 4; ++k)  // the validator wants joint 0 where the weight is 0
    if (weights[k] == 0.0f) joints[k] = 0;
}

// An empty mesh of the character: NAME in the node Character_NAME, with its material and its
// number of texture coordinate sets.
LookCharacterMesh named_mesh(const std::string& name, int material, std::size_t uv_sets) {
  LookCharacterMesh mesh;
  mesh.name = name;
  mesh.node_name = "Character_" + name;
  mesh.material = material;
  mesh.uvs.resize(uv_sets);
  return mesh;
}

LookCharacterMesh body() {
  LookCharacterMesh mesh = named_mesh("Body", 0, 2);
  const float pi = 3.14159265358979f;
  for (int r = 0; r < kRings; ++r) {
    const float y = float(r) / float(kRings - 1);
    for (int s = 0; s <= kSides; ++s) {  // the seam's column twice, for its two U
      const float a = 2.0f * pi * float(s % kSides) / float(kSides);
      mesh.positions.emplace_back(0.15f * std::cos(a), y, -0.15f * std::sin(a));
      mesh.normals.emplace_back(std::cos(a), 0.0f, -std::sin(a));
      mesh.tangents.emplace_back(-std::sin(a), 0.0f, -std::cos(a), 1.0f);
      mesh.colors.emplace_back(float(r) / 4.0f, float(s) / 8.0f, 0.5f, 1.0f);
      mesh.uvs[0].emplace_back(float(s) / float(kSides), 1.0f - y);
      mesh.uvs[1].emplace_back(float(s) / 16.0f, 0.25f + y / 2.0f);
    }
  }
  const int row = kSides + 1;
  for (int r = 0; r + 1 < kRings; ++r)
    for (int s = 0; s < kSides; ++s) {
      const unsigned a = unsigned(r * row + s), b = a + 1, c = a + unsigned(row), d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  // The caps: a centre each, fanned to the ring.
  for (int cap = 0; cap < 2; ++cap) {
    const float y = float(cap);
    const unsigned centre = unsigned(mesh.positions.size());
    mesh.positions.emplace_back(0.0f, y, 0.0f);
    mesh.normals.emplace_back(0.0f, cap == 0 ? -1.0f : 1.0f, 0.0f);
    mesh.tangents.emplace_back(1.0f, 0.0f, 0.0f, cap == 0 ? -1.0f : 1.0f);
    mesh.colors.emplace_back(0.5f, 0.5f, 0.5f, 1.0f);
    mesh.uvs[0].emplace_back(0.5f, cap == 0 ? 0.9375f : 0.0625f);
    mesh.uvs[1].emplace_back(0.75f, 0.125f);
    const unsigned ring = unsigned(cap == 0 ? 0 : (kRings - 1) * row);
    for (int s = 0; s < kSides; ++s) {
      const unsigned a = ring + unsigned(s), b = ring + unsigned(s + 1);
      if (cap == 0)
        mesh.indices.insert(mesh.indices.end(), {centre, b, a});
      else
        mesh.indices.insert(mesh.indices.end(), {centre, a, b});
    }
  }
  for (const glm::vec3& p : mesh.positions)
    weigh(p.y, mesh.joints.emplace_back(), mesh.weights.emplace_back());
  return mesh;
}

LookCharacterMesh hat() {
  LookCharacterMesh mesh = named_mesh("Hat", 1, 1);
  const glm::vec3 lo(-0.125f, 1.0f, -0.125f), hi(0.125f, 1.1875f, 0.125f);
  // Six faces, four corners each with the face's normal.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      glm::vec3 normal(0.0f);
      normal[axis] = side == 0 ? -1.0f : 1.0f;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const unsigned first = unsigned(mesh.positions.size());
      for (int corner = 0; corner < 4; ++corner) {
        const int cu = corner == 1 || corner == 2, cv = corner >= 2;
        glm::vec3 p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        p[u] = cu ? hi[u] : lo[u];
        p[v] = cv ? hi[v] : lo[v];
        mesh.positions.push_back(p);
        mesh.normals.push_back(normal);
        glm::vec4 tangent(0.0f, 0.0f, 0.0f, -1.0f);
        tangent[u] = 1.0f;
        mesh.tangents.push_back(tangent);
        mesh.colors.emplace_back(1.0f, 0.25f, 0.125f, 0.5f);
        mesh.uvs[0].emplace_back(float(cu), float(cv));
      }
      // Counter-clockwise seen from outside: u x v is along +axis.
      if (side == 1)
        mesh.indices.insert(mesh.indices.end(),
                            {first, first + 1, first + 2, first, first + 2, first + 3});
      else
        mesh.indices.insert(mesh.indices.end(),
                            {first, first + 2, first + 1, first, first + 3, first + 2});
    }
  for (const glm::vec3& p : mesh.positions)
    weigh(p.y, mesh.joints.emplace_back(), mesh.weights.emplace_back());
  return mesh;
}

std::string skin_png() {
  Image image;
  image.width = image.height = 8;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const bool light = (x + y) % 2 == 0;
      image.rgba.insert(image.rgba.end(), {std::uint8_t(light ? 230 : 40), std::uint8_t(32 * y),
                                           std::uint8_t(32 * x), 255});
    }
  const std::vector<std::uint8_t> png = encode_png(image);
  if (png.empty()) throw std::runtime_error("look_character: the PNG could not be encoded");
  return std::string(png.begin(), png.end());
}

// The buffer and the JSON describing it, built together.
class Buffer {
 public:
  explicit Buffer(Json& doc) : doc_(doc) {
    doc_["bufferViews"] = Json::array();
    doc_["accessors"] = Json::array();
  }
  int view(const void* data, std::size_t size, int target) {
    while (bytes_.size() % 4 != 0) bytes_.push_back('\0');
    Json view = {{"buffer", 0}, {"byteOffset", bytes_.size()}, {"byteLength", size}};
    if (target) view["target"] = target;
    bytes_.append(static_cast<const char*>(data), size);
    doc_["bufferViews"].push_back(view);
    return int(doc_["bufferViews"].size()) - 1;
  }
  int floats(const std::vector<float>& data, int components, const char* type, bool bounds,
             int target = 34962) {
    Json accessor = {{"bufferView", view(data.data(), data.size() * 4, target)},
                     {"componentType", 5126},
                     {"count", data.size() / std::size_t(components)},
                     {"type", type}};
    if (bounds) {
      std::vector<float> lo(std::size_t(components), 1e30f), hi(std::size_t(components), -1e30f);
      for (std::size_t i = 0; i < data.size(); ++i) {
        lo[i % std::size_t(components)] = std::min(lo[i % std::size_t(components)], data[i]);
        hi[i % std::size_t(components)] = std::max(hi[i % std::size_t(components)], data[i]);
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    return push(accessor);
  }
  int bytes_accessor(const std::string& data, int component_type, std::size_t count,
                     const char* type, int target) {
    return push({{"bufferView", view(data.data(), data.size(), target)},
                 {"componentType", component_type},
                 {"count", count},
                 {"type", type}});
  }
  std::string& bytes() { return bytes_; }

 private:
  int push(const Json& accessor) {
    doc_["accessors"].push_back(accessor);
    return int(doc_["accessors"].size()) - 1;
  }
  Json& doc_;
  std::string bytes_;
};

std::string base64(const std::string& bytes) {
  static const char* const kDigits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t triple = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) triple |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) triple |= std::uint32_t(std::uint8_t(bytes[i + 2]));
    out.push_back(kDigits[(triple >> 18) & 63]);
    out.push_back(kDigits[(triple >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kDigits[(triple >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kDigits[triple & 63] : '=');
  }
  return out;
}

// The document and its buffer; the image in the buffer (`embed`) or named by its URI.
std::pair<Json, std::string> document(const LookCharacter& character, bool embed) {
  Json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "look_character (tests)"}};
  Buffer buffer(doc);
  doc["meshes"] = Json::array();
  for (const LookCharacterMesh& mesh : character.meshes) {
    std::vector<float> data;
    auto flat = [&](const auto& values) {
      data.clear();
      for (const auto& v : values)
        for (int k = 0; k < v.length(); ++k) data.push_back(v[k]);
      return data;
    };
    Json attributes = {{"POSITION", buffer.floats(flat(mesh.positions), 3, "VEC3", true)},
                       {"NORMAL", buffer.floats(flat(mesh.normals), 3, "VEC3", false)},
                       {"TANGENT", buffer.floats(flat(mesh.tangents), 4, "VEC4", false)},
                       {"COLOR_0", buffer.floats(flat(mesh.colors), 4, "VEC4", false)}};
    for (std::size_t k = 0; k < mesh.uvs.size(); ++k)
      attributes["TEXCOORD_" + std::to_string(k)] =
          buffer.floats(flat(mesh.uvs[k]), 2, "VEC2", false);
    std::string joints;
    for (const auto& j : mesh.joints)
      for (int i : j) joints.push_back(char(std::uint8_t(i)));
    attributes["JOINTS_0"] = buffer.bytes_accessor(joints, 5121, mesh.joints.size(), "VEC4", 34962);
    data.clear();
    for (const auto& w : mesh.weights) data.insert(data.end(), w.begin(), w.end());
    attributes["WEIGHTS_0"] = buffer.floats(data, 4, "VEC4", false);
    std::string indices;
    for (unsigned i : mesh.indices) {
      const std::uint16_t s = std::uint16_t(i);
      indices.append(reinterpret_cast<const char*>(&s), 2);
    }
    const int index_accessor =
        buffer.bytes_accessor(indices, 5123, mesh.indices.size(), "SCALAR", 34963);
    doc["meshes"].push_back({{"name", mesh.name},
                             {"primitives", Json::array({{{"attributes", attributes},
                                                          {"indices", index_accessor},
                                                          {"material", mesh.material},
                                                          {"mode", 4}}})}});
  }
  // Inverse bind matrices: the joints stand untwisted at their places.
  std::vector<float> ibm;
  for (std::size_t j = 0; j < 3; ++j) {
    const glm::vec3& p = character.joint_positions[j];
    ibm.insert(ibm.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p.x, -p.y, -p.z, 1});
  }
  const int ibm_accessor = buffer.floats(ibm, 16, "MAT4", false, 0);

  doc["nodes"] = Json::array({{{"name", "Armature"}, {"children", {1}}},
                              {{"name", "Hips"}, {"children", {2}}},
                              {{"name", "Spine"}, {"translation", {0, 0.5, 0}}, {"children", {3}}},
                              {{"name", "Head"}, {"translation", {0, 0.5, 0}}, {"children", {4}}},
                              {{"name", "HeadTop"}, {"translation", {0, 0.25, 0}}}});
  for (std::size_t m = 0; m < character.meshes.size(); ++m)
    doc["nodes"].push_back({{"name", character.meshes[m].node_name}, {"mesh", m}, {"skin", 0}});
  doc["skins"] = Json::array({{{"inverseBindMatrices", ibm_accessor}, {"joints", {1, 2, 3}}}});
  doc["scenes"] = Json::array({{{"nodes", {0, 5, 6}}}});
  doc["scene"] = 0;

  // Idle turns the spine, Wave the head, about Z by up to 0.2 radians.
  doc["animations"] = Json::array();
  for (const auto& [name, node] : {std::pair{"Idle", 2}, std::pair{"Wave", 3}}) {
    const std::vector<float> times = {0.0f, 0.5f, 1.0f};
    const float s = std::sin(0.1f), c = std::cos(0.1f);
    const std::vector<float> rotations = {0, 0, 0, 1, 0, 0, s, c, 0, 0, 0, 1};
    const int input = buffer.floats(times, 1, "SCALAR", true, 0);
    const int output = buffer.floats(rotations, 4, "VEC4", false, 0);
    doc["animations"].push_back(
        {{"name", name},
         {"samplers", Json::array({{{"input", input}, {"output", output}}})},
         {"channels",
          Json::array({{{"sampler", 0}, {"target", {{"node", node}, {"path", "rotation"}}}}})}});
  }

  doc["materials"] = Json::array({{{"name", "Skin"},
                                   {"pbrMetallicRoughness",
                                    {{"baseColorTexture", {{"index", 0}}},
                                     {"metallicFactor", 0.0},
                                     {"roughnessFactor", 0.75}}},
                                   {"normalTexture", {{"index", 0}}},
                                   {"emissiveTexture", {{"index", 0}, {"texCoord", 1}}},
                                   {"emissiveFactor", {0.25, 0.25, 0.25}}},
                                  {{"name", "Felt"},
                                   {"pbrMetallicRoughness",
                                    {{"baseColorFactor", {0.75, 0.125, 0.125, 1.0}},
                                     {"metallicFactor", 0.5},
                                     {"roughnessFactor", 0.25}}},
                                   {"alphaMode", "MASK"},
                                   {"alphaCutoff", 0.25},
                                   {"doubleSided", true}}});
  doc["samplers"] = Json::array({Json::object()});
  doc["textures"] = Json::array({{{"sampler", 0}, {"source", 0}}});
  if (embed)
    doc["images"] =
        Json::array({{{"name", character.image_name},
                      {"bufferView", buffer.view(character.png.data(), character.png.size(), 0)},
                      {"mimeType", "image/png"}}});
  else
    doc["images"] = Json::array({{{"uri", character.image_name}}});
  std::string bytes = std::move(buffer.bytes());
  while (bytes.size() % 4 != 0) bytes.push_back('\0');
  doc["buffers"] = Json::array({{{"byteLength", bytes.size()}}});
  return {doc, bytes};
}

void append_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(char((value >> (8 * i)) & 0xFF));
}

void write(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("look_character: cannot write " + file.string());
}

}  // namespace

LookCharacter look_character() {
  LookCharacter character;
  character.meshes = {body(), hat()};
  character.png = skin_png();
  return character;
}

std::string look_character_gltf(const LookCharacter& character) {
  auto [doc, bytes] = document(character, false);
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bytes);
  return doc.dump(1);
}

std::string look_character_glb(const LookCharacter& character) {
  auto [doc, bytes] = document(character, true);
  std::string json = doc.dump();
  while (json.size() % 4 != 0) json.push_back(' ');
  std::string out;
  append_u32(out, 0x46546C67);
  append_u32(out, 2);
  append_u32(out, std::uint32_t(28 + json.size() + bytes.size()));
  append_u32(out, std::uint32_t(json.size()));
  append_u32(out, 0x4E4F534A);
  out += json;
  append_u32(out, std::uint32_t(bytes.size()));
  append_u32(out, 0x004E4942);
  out += bytes;
  return out;
}

Skeleton look_character_skeleton(const LookCharacter& character) {
  Skeleton skeleton;
  for (std::size_t j = 0; j < character.joint_names.size(); ++j)
    skeleton.joints.push_back(
        {character.joint_names[j], int(j) - 1, glm::dvec3(character.joint_positions[j]), 0.05});
  return skeleton;
}

SkinWeights look_character_weights(const LookCharacter& character) {
  SkinWeights weights;
  for (const LookCharacterMesh& mesh : character.meshes)
    for (std::size_t v = 0; v < mesh.joints.size(); ++v) {
      VertexInfluences influences;
      int used = 0;
      for (int k = 0; k < 4; ++k)
        if (mesh.weights[v][std::size_t(k)] > 0.0f) {
          influences.joint[std::size_t(used)] = mesh.joints[v][std::size_t(k)];
          influences.weight[std::size_t(used)] = mesh.weights[v][std::size_t(k)];
          ++used;
        }
      if (used == 2 && influences.weight[1] > influences.weight[0]) {  // descending
        std::swap(influences.joint[0], influences.joint[1]);
        std::swap(influences.weight[0], influences.weight[1]);
      }
      weights.vertices.push_back(influences);
    }
  return weights;
}

void write_look_character(const std::filesystem::path& dir) {
  const LookCharacter character = look_character();
  std::filesystem::create_directories(dir);
  write(dir / "character.gltf", look_character_gltf(character));
  write(dir / character.image_name, character.png);
  write(dir / "character.glb", look_character_glb(character));
  const Skeleton skeleton = look_character_skeleton(character);
  write_skeleton(dir / "character.skel", skeleton);
  write_skin_weights(dir / "character.weights", look_character_weights(character), skeleton);
}

}  // namespace a3d::test
