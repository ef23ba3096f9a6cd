// A scene file's bytes through assimp and our conversion, in this process (what parse_scene
// runs in its child), then the halfedge mesh. The format comes from the extension the build
// gives each target (A3D_FUZZ_EXTENSION: ".glb", ".fbx", ...), as assimp's format hint.
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = "fuzz" A3D_FUZZ_EXTENSION;
  a3d::MeshWarnings warnings;
  try {
    a3d::ImportedScene scene =
        a3d::parse_scene_in_process(a3d::fuzz::text_of(data, size), file, warnings);
    a3d::fuzz::check_raw_mesh(scene.mesh);
    const a3d::FileSkeleton& skeleton = scene.skeleton;
    if (skeleton.parents.size() != skeleton.size() || skeleton.positions.size() != skeleton.size())
      a3d::fuzz::inconsistent("a skeleton whose tables differ in length");
    for (std::size_t i = 0; i < skeleton.size(); ++i)
      if (skeleton.parents[i] < -1 || skeleton.parents[i] >= int(i))
        a3d::fuzz::inconsistent("a skeleton joint whose parent does not come before it");
    a3d::loaded_mesh_from(std::move(scene), file);
  } catch (const a3d::MeshReadError&) {
  }
  return 0;
}
