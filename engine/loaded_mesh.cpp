#include "engine/loaded_mesh.h"

#include "engine/text_file.h"

#include <string>
#include <utility>

namespace a3d {

LoadedMesh load_mesh(const std::filesystem::path& file) {
  MeshWarnings warnings;
  LoadedMesh loaded = loaded_mesh_from(read_mesh_file(file, warnings), file);
  loaded.warnings.insert(loaded.warnings.begin(), warnings.begin(), warnings.end());
  return loaded;
}

LoadedMesh loaded_mesh_from(ImportedScene scene, const std::filesystem::path& file) {
  LoadedMesh loaded = loaded_mesh_from(std::move(scene.mesh), file);
  loaded.look = std::move(scene.look);
  loaded.file_skeleton = std::move(scene.skeleton);
  if (scene.file_up_axis) loaded.up_axis = *scene.file_up_axis;
  return loaded;
}

LoadedMesh loaded_mesh_from(RawMesh raw, const std::filesystem::path& file) {
  LoadedMesh loaded;
  loaded.file = file;
  loaded.raw = std::move(raw);
  int split = 0;
  loaded.mesh = build_trimesh(loaded.raw, &split, &loaded.raw_vertex_of);
  if (split > 0) {
    std::string message = std::to_string(split);
    message.append(split == 1 ? " triangle" : " triangles");
    message.append(
        " would make an edge or vertex non-manifold; each got its own copies of its corners");
    loaded.warnings.push_back(located_message(file, 0, message));
  }
  loaded.up_axis = guess_up_axis(loaded.raw);
  return loaded;
}

}  // namespace a3d
