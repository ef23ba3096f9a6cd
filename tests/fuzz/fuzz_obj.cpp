// OBJ text as the window opens it: parse_obj, then the halfedge mesh (loaded_mesh_from); and
// with its look (parse_obj_scene: vt, vn, usemtl split into vertices and source meshes); the
// mesh as `rig` goes on from it (fuzz_rig.h).
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_rig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  a3d::MeshWarnings warnings;
  try {
    a3d::RawMesh raw = a3d::parse_obj(a3d::fuzz::text_of(data, size), "fuzz.obj", warnings);
    a3d::fuzz::check_raw_mesh(raw);
    a3d::fuzz::rig_on_small_grid(raw);
    a3d::loaded_mesh_from(std::move(raw), "fuzz.obj");
  } catch (const a3d::MeshReadError&) {
  }
  try {
    a3d::ImportedScene scene =
        a3d::parse_obj_scene(a3d::fuzz::text_of(data, size), "fuzz.obj", nullptr, warnings);
    a3d::fuzz::check_raw_mesh(scene.mesh);
    a3d::loaded_mesh_from(std::move(scene), "fuzz.obj");
  } catch (const a3d::MeshReadError&) {
  }
  return 0;
}
