// OFF text as the window opens it: parse_off, then the halfedge mesh (loaded_mesh_from), and as
// `rig` goes on from it (fuzz_rig.h).
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/fuzz_rig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  a3d::MeshWarnings warnings;
  try {
    a3d::RawMesh raw = a3d::parse_off(a3d::fuzz::text_of(data, size), "fuzz.off", warnings);
    a3d::fuzz::check_raw_mesh(raw);
    a3d::fuzz::rig_on_small_grid(raw);
    a3d::loaded_mesh_from(std::move(raw), "fuzz.off");
  } catch (const a3d::MeshReadError&) {
  }
  return 0;
}
