// Imported scenes, damaged: the surface a reader hands over (scene_bytes.h) through what `info`
// and `rig` do first with it, the clean-up (clean_mesh), the parts and their roles
// (find_model_parts) and each prop's collisions (find_part_collisions, `rig --json`). No file
// format and no assimp in between, and the contacts on a coarse grid (the readers' targets run
// the rig's own through RigJob), so it runs hundreds of scenes a second where the scene
// formats' targets run tens.
#include "engine/mesh_cleanup.h"
#include "skeleton/part_roles.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/scene_bytes.h"

namespace {
// kContactResolution (64) costs a scene of two parts about 50 ms under ASan; a quarter of it
// keeps every step of the contacts and roles.
constexpr int kFuzzContactResolution = 16;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::optional<a3d::RawMesh> mesh = a3d::fuzz::mesh_of_scene_bytes(data, size);
  if (!mesh) return 0;
  a3d::fuzz::check_raw_mesh(*mesh);
  const a3d::CleanMesh clean = a3d::clean_mesh(*mesh);
  if (clean.vertex_of.size() != mesh->positions.size() ||
      clean.triangle_of.size() != clean.mesh.triangles.size())
    a3d::fuzz::inconsistent("a clean mesh that does not map back to the file's");
  a3d::fuzz::check_raw_mesh(clean.mesh);
  const a3d::ModelParts model =
      a3d::find_model_parts(clean.mesh, {}, kFuzzContactResolution, {}, 1);
  const std::size_t parts = model.parts.parts.size();
  if (model.shapes.size() != parts || model.roles.roles.size() != parts ||
      model.roles.reasons.size() != parts)
    a3d::fuzz::inconsistent("part shapes or roles that are not one per part");
  if (parts > 0 && model.roles.body_parts() == 0)
    a3d::fuzz::inconsistent("parts of which none is the body");
  for (std::size_t p = 0; p < parts; ++p) {
    if (model.roles.roles[p] != a3d::PartRole::kProp) continue;
    for (int q : a3d::find_part_collisions(clean.mesh, model.parts, int(p)))
      if (q < 0 || std::size_t(q) >= parts || std::size_t(q) == p)
        a3d::fuzz::inconsistent("a collision with no other part");
  }
  return 0;
}
