// What every mesh reader gives and how it fails, shared by the OFF/OBJ readers (mesh_io.h) and
// the scene formats' (scene_import.h, gltf_import.h), so neither header needs the other: the
// error naming the file and line, the warnings, the reader of the files beside a mesh, the
// file's own skeleton and skin, and ImportedScene, the surface with all of that.
#pragma once

#include "engine/mesh_look.h"
#include "engine/raw_mesh.h"
#include "engine/text_file.h"
#include "engine/up_axis.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

// line is 1-based; 0 when the problem is not tied to a line (an unreadable file).
class MeshReadError : public TextFileError {
 public:
  using TextFileError::TextFileError;
};

// Messages about what was read but not kept, each as "file:line: message".
using MeshWarnings = std::vector<std::string>;

// Reads a file a mesh names (an OBJ's .mtl, an .mtl's images), by its path relative to the
// mesh's folder with '/' between names; nullopt when it is not there.
using SideFileReader = std::function<std::optional<std::string>(const std::string& name)>;
// The reader for the files in `file`'s folder.
SideFileReader side_files_beside(const std::filesystem::path& file);

// The file's own skeleton, when it has bones (scene formats only; see scene_import.h).
// One weight of the file's skin: how much `joint` (an index into FileSkeleton) moves `vertex`
// (of ImportedScene::mesh).
struct FileBoneWeight {
  std::uint32_t vertex = 0;
  std::int32_t joint = 0;
  float weight = 0.0f;
};

struct FileSkeleton {
  std::vector<std::string> names;     // the nodes' names as the file spells them
  std::vector<int> parents;           // -1 for the root; parents come before their children
  std::vector<glm::dvec3> positions;  // each node's global translation at the rest pose
  // Each node's global rotation at the rest pose: the bone's frame, which the file's local
  // rotations and its clips are relative to.
  std::vector<glm::dquat> rotations;
  // The skin, by vertex (ascending), each vertex's weights summing to 1: the bone weights of a
  // skinned mesh, and weight 1 on the nearest joint at or above its node for the vertices of a
  // mesh without bones (or a skinned mesh's vertices no bone weighs). Vertices hung from no
  // joint have none.
  std::vector<FileBoneWeight> weights;

  std::size_t size() const { return names.size(); }
  bool empty() const { return names.empty(); }
};

// Everything a mesh file gives: the surface, the artist's skeleton if any, and the up axis
// when the file states one (glTF, FBX, COLLADA, the formats with a fixed convention).
struct ImportedScene {
  RawMesh mesh;
  FileSkeleton skeleton;                     // empty when the file has no bones
  std::optional<UpAxisChoice> file_up_axis;  // source "file"; nullopt: the file does not say
  MeshLook look;  // normals, UVs, materials, meshes: as the file has them (mesh_look.h)
};

}  // namespace a3d
