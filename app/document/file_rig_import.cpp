#include "app/document/file_rig_import.h"

#include "engine/scene_import.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace a3d {

FileRig read_file_rig(const std::filesystem::path& file, const FileSkeleton& skeleton,
                      std::size_t vertex_count, std::string_view bytes) {
  SceneMotion motion;
  if (!skeleton.empty() && is_scene_file(file)) {
    MeshWarnings ignored;  // the surface's read already reported them
    motion =
        bytes.empty() ? read_scene_motion(file, ignored) : parse_scene_motion(bytes, file, ignored);
  }
  return file_rig_from_scene(skeleton, vertex_count, motion, file);
}

bool is_animate3d_gltf(std::string_view bytes) {
  std::string_view json = bytes;
  if (bytes.starts_with("glTF")) {  // binary: 12-byte header, then the JSON chunk
    std::uint32_t length = 0, type = 0;
    if (bytes.size() < 20) return false;
    std::memcpy(&length, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (type != 0x4E4F534Au || length > bytes.size() - 20) return false;  // "JSON"
    json = bytes.substr(20, length);
  }
  const nlohmann::json doc = nlohmann::json::parse(json, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return false;
  const auto asset = doc.find("asset");
  if (asset == doc.end() || !asset->is_object()) return false;
  const auto generator = asset->find("generator");
  return generator != asset->end() && generator->is_string() &&
         generator->get<std::string>() == "Animate3D";
}

bool is_animate3d_gltf_file(const std::filesystem::path& file) {
  const std::string extension = file.extension().string();
  if (extension != ".glb" && extension != ".gltf" && extension != ".GLB" && extension != ".GLTF")
    return false;
  std::ifstream stream(file, std::ios::binary);
  if (!stream) return false;
  const std::string bytes((std::istreambuf_iterator<char>(stream)),
                          std::istreambuf_iterator<char>());
  return is_animate3d_gltf(bytes);
}

}  // namespace a3d
