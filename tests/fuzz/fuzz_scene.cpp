// A scene file's bytes through assimp and our conversion, in this process (what parse_scene
// runs in its child), then the halfedge mesh and what `rig` does next (fuzz_rig.h), and the
// same bytes as motion. The format comes from the extension the build gives each target
// (A3D_FUZZ_EXTENSION: ".glb", ".fbx", ...), as assimp's format hint. The glTF targets
// (A3D_FUZZ_GLTF) drive our own glTF reader instead, which read_scene runs in this process, no
// child.
#include "engine/gltf_import.h"
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_rig.h"

namespace {

// Our glTF reader or assimp's in this process, as the target was built.
#ifdef A3D_FUZZ_GLTF
a3d::ImportedScene read_surface(std::string_view bytes, const std::filesystem::path& file,
                                a3d::MeshWarnings& warnings) {
  return a3d::parse_gltf(bytes, file, nullptr, warnings);
}
a3d::SceneMotion read_motion(std::string_view bytes, const std::filesystem::path& file,
                             a3d::MeshWarnings& warnings) {
  return a3d::parse_gltf_motion(bytes, file, nullptr, warnings);
}
#else
a3d::ImportedScene read_surface(std::string_view bytes, const std::filesystem::path& file,
                                a3d::MeshWarnings& warnings) {
  return a3d::parse_scene_in_process(bytes, file, warnings);
}
a3d::SceneMotion read_motion(std::string_view bytes, const std::filesystem::path& file,
                             a3d::MeshWarnings& warnings) {
  return a3d::parse_scene_motion_in_process(bytes, file, warnings);
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = "fuzz" A3D_FUZZ_EXTENSION;
  a3d::MeshWarnings warnings;
  try {
    a3d::ImportedScene scene = read_surface(a3d::fuzz::text_of(data, size), file, warnings);
    a3d::fuzz::check_raw_mesh(scene.mesh);
    a3d::fuzz::rig_on_small_grid(scene.mesh);
    const a3d::FileSkeleton& skeleton = scene.skeleton;
    if (skeleton.parents.size() != skeleton.size() || skeleton.positions.size() != skeleton.size())
      a3d::fuzz::inconsistent("a skeleton whose tables differ in length");
    for (std::size_t i = 0; i < skeleton.size(); ++i)
      if (skeleton.parents[i] < -1 || skeleton.parents[i] >= int(i))
        a3d::fuzz::inconsistent("a skeleton joint whose parent does not come before it");
    a3d::loaded_mesh_from(std::move(scene), file);
  } catch (const a3d::MeshReadError&) {
  }
  // The same bytes as motion (retarget's and info's reading): skeleton and sampled clips.
  try {
    const a3d::SceneMotion motion = read_motion(a3d::fuzz::text_of(data, size), file, warnings);
    const std::size_t joints = motion.names.size();
    if (motion.parents.size() != joints || motion.rest.size() != joints)
      a3d::fuzz::inconsistent("a motion skeleton whose tables differ in length");
    for (std::size_t i = 0; i < joints; ++i)
      if (motion.parents[i] >= int(i) || (motion.parents[i] == -1) != (i == 0))
        a3d::fuzz::inconsistent("a motion joint whose parent does not come before it");
    for (const a3d::SceneAnimation& clip : motion.animations)
      if (clip.frames < 1 || clip.local.size() != std::size_t(clip.frames) * joints)
        a3d::fuzz::inconsistent("a clip whose samples do not fit its frames and joints");
  } catch (const a3d::MeshReadError&) {
  }
  return 0;
}
