// Seeds for fuzz_parts (scene_bytes.h): made-up models of several parts, which the test data
// has few of (a body with a held stick, a base it stands on, a card, an eye inside the head, a
// robot's limbs that nearly touch, a vertex split per face), and each mesh file named on the
// command line that fits the target's -max_len.
//   make_scene_seeds OUT_DIR MAX_BYTES [MESH_FILE...]
#include "engine/mesh_io.h"
#include "tests/fuzz/scene_bytes.h"
#include "tests/synthetic_meshes.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using a3d::RawMesh;
using namespace a3d::test;

void write_seed(const std::filesystem::path& file, const RawMesh& mesh, std::size_t max_bytes) {
  if (mesh.positions.size() > a3d::fuzz::kSceneBytesMaxVertices || mesh.triangles.size() > 65535)
    return;
  const std::string bytes = a3d::fuzz::scene_bytes(mesh);
  if (bytes.size() > max_bytes) return;
  std::ofstream(file, std::ios::binary) << bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_scene_seeds OUT_DIR MAX_BYTES [MESH_FILE...]\n");
    return 1;
  }
  const std::filesystem::path out = argv[1];
  const std::size_t max_bytes = std::stoul(argv[2]);
  std::filesystem::create_directories(out);
  const RawMesh body = append(make_cylinder({0, -0.6f, 0}, {0, 0.9f, 0}, 0.3f, 6),
                              make_sphere({0, 1.2f, 0}, 0.35f, 6, 3));
  const RawMesh spear = make_cylinder({0.5f, -0.6f, 0.0f}, {0.5f, 1.8f, 0.0f}, 0.03f, 8);
  const RawMesh hand = make_sphere({0.45f, 0.4f, 0.0f}, 0.12f, 10, 5);
  const RawMesh base = make_box({-1.0f, -1.0f, -1.0f}, {1.0f, -0.9f, 1.0f});
  const RawMesh card = make_card({-0.3f, 1.4f, -0.2f}, {0.6f, 0.0f, 0.0f}, {0.0f, 0.5f, -0.2f});
  const RawMesh eye = make_sphere({0.1f, 1.25f, 0.25f}, 0.05f, 4, 3);
  write_seed(out / "made_up_body.bin", body, max_bytes);
  write_seed(out / "made_up_held_spear.bin", append(append(body, hand), spear), max_bytes);
  write_seed(out / "made_up_on_a_base.bin", append(body, base), max_bytes);
  write_seed(out / "made_up_card_and_eye.bin", append(append(body, card), eye), max_bytes);
  write_seed(out / "made_up_robot.bin",
             append(append(make_box({-0.2f, 0, -0.2f}, {0.2f, 1, 0.2f}),
                           make_box({-0.2f, 1.01f, -0.2f}, {0.2f, 2, 0.2f})),
                    make_cylinder({0.21f, 1.5f, 0}, {1.2f, 1.5f, 0}, 0.08f, 5)),
             max_bytes);
  write_seed(out / "made_up_split_faces.bin", split_every_face(append(body, card)), max_bytes);
  write_seed(out / "made_up_torus.bin", make_torus(1.0f, 0.3f, 8, 4), max_bytes);
  for (int i = 3; i < argc; ++i) {
    const std::filesystem::path file = argv[i];
    try {
      a3d::MeshWarnings warnings;
      const a3d::ImportedScene scene = a3d::read_mesh_file(file, warnings);
      write_seed(
          out / (file.parent_path().filename().string() + "_" + file.filename().string() + ".bin"),
          scene.mesh, max_bytes);
    } catch (const std::exception& error) {
      // Damaged seeds (the bad inputs) give no scene: the readers' own targets take those.
      std::fprintf(stderr, "make_scene_seeds: skipped %s: %s\n", file.c_str(), error.what());
    }
  }
  return 0;
}
