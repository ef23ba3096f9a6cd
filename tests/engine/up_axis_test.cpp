// Which way a mesh stands: what the file says (glTF, FBX, COLLADA, the fixed conventions), the
// guess from the shape's feet elsewhere, on real models whose orientation is known by looking,
// and the turn the view and the glTF export apply.
#include "engine/up_axis.h"

#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "engine/scene_import.h"

#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <string>

namespace a3d {
namespace {

using test::append;
using test::assimp_model;
using test::make_box;

// The turn that lays a Y-up mesh on its back as Blender keeps it: (x, y, z) -> (x, -z, y),
// the inverse of y_up_from(kZ).
RawMesh to_z_up(RawMesh mesh) {
  for (glm::vec3& p : mesh.positions) p = glm::vec3(p.x, -p.z, p.y);
  return mesh;
}
RawMesh to_y_up(RawMesh mesh) {
  for (glm::vec3& p : mesh.positions) p = y_up_from(UpAxis::kZ, p);
  return mesh;
}

RawMesh read(const std::filesystem::path& file) {
  MeshWarnings warnings;
  return read_raw_mesh(file, warnings);
}

ImportedScene import(const std::filesystem::path& file) {
  MeshWarnings warnings;
  return read_mesh_file(file, warnings);
}

// A made-up quadruped standing on Y, twice as long (along Z) as it is tall: the shape a
// horse exported from Blender to OBJ has. Taller-axis rules call it Z-up.
RawMesh long_quadruped() {
  RawMesh body = make_box({-0.3f, 0.6f, -1.2f}, {0.3f, 1.0f, 1.2f});
  for (const float x : {-0.25f, 0.25f})
    for (const float z : {-1.0f, 1.0f})
      body = append(body, make_box({x - 0.06f, 0.0f, z - 0.06f}, {x + 0.06f, 0.62f, z + 0.06f}));
  return body;
}

}  // namespace

TEST_CASE("up axes are named and read as --up spells them") {
  CHECK(up_axis_name(UpAxis::kY) == "y");
  CHECK(up_axis_name(UpAxis::kZ) == "z");
  CHECK(parse_up_axis("z") == UpAxis::kZ);
  CHECK(parse_up_axis("Y") == UpAxis::kY);
  CHECK_FALSE(parse_up_axis("x").has_value());
  CHECK_FALSE(parse_up_axis("yz").has_value());
  CHECK_FALSE(parse_up_axis("").has_value());
}

TEST_CASE("the turn stands a Z-up mesh on Y, the same as a matrix and on points") {
  const glm::mat4 turn = y_up_from(UpAxis::kZ);
  CHECK(glm::length(glm::vec3(turn * glm::vec4(0, 0, 1, 0)) - glm::vec3(0, 1, 0)) < 1e-6f);
  CHECK(glm::length(glm::vec3(turn * glm::vec4(0, 1, 0, 0)) - glm::vec3(0, 0, -1)) < 1e-6f);
  const glm::vec3 p(0.3f, -1.5f, 2.0f);
  CHECK(glm::length(glm::vec3(turn * glm::vec4(p, 1)) - y_up_from(UpAxis::kZ, p)) < 1e-6f);
  CHECK(y_up_from(UpAxis::kY, p) == p);
  CHECK(y_up_from(UpAxis::kY) == glm::mat4(1.0f));
}

TEST_CASE("real characters are stood on the axis their feet are on") {
  // Each was looked at in the window: man.off and dino.off stand on Z (man.off lay on its back
  // before), the others on Y. Homer's feet touch, so only his height says Y; turned to lie on
  // his front he rests on his two outstretched hands, which look like feet to the rule.
  const struct {
    const char* mesh;
    UpAxis up;
    bool turned_too;
  } cases[] = {{"man.off", UpAxis::kZ, true},       {"dino.off", UpAxis::kZ, true},
               {"armadillo.off", UpAxis::kY, true}, {"cow.off", UpAxis::kY, true},
               {"elephant.off", UpAxis::kY, true},  {"homer.off", UpAxis::kY, false}};
  for (const auto& c : cases) {
    const std::string name = c.mesh;
    CAPTURE(name);
    const RawMesh mesh = read(test::test_mesh(c.mesh));
    const UpAxisChoice guess = guess_up_axis(mesh);
    CHECK(guess.axis == c.up);
    CHECK(guess.source == "shape");
    CHECK_FALSE(guess.evidence.empty());
    // The same figure turned onto the other axis is stood on that one: the rule follows the
    // shape, not the numbers' order.
    if (!c.turned_too) continue;
    const RawMesh turned = c.up == UpAxis::kY ? to_z_up(mesh) : to_y_up(mesh);
    CHECK(guess_up_axis(turned).axis == (c.up == UpAxis::kY ? UpAxis::kZ : UpAxis::kY));
  }
}

TEST_CASE("game models in formats that do not say are stood on their feet too") {
  // The Wuson, a four-legged creature longer (3.24 along Z) than tall (1.52 along Y), as OBJ and
  // PLY; assimp's STL spider, whose six feet are on Z.
  CHECK(guess_up_axis(read(assimp_model("OBJ/WusonOBJ.obj"))).axis == UpAxis::kY);
  CHECK(guess_up_axis(read(assimp_model("PLY/Wuson.ply"))).axis == UpAxis::kY);
  CHECK(guess_up_axis(read(assimp_model("STL/Spider_ascii.stl"))).axis == UpAxis::kZ);
  // The SMD Wuson is the same creature on Z: its shape says so as its format's convention does.
  CHECK(guess_up_axis(read(assimp_model("SMD/WusonSMD.smd"))).axis == UpAxis::kZ);
}

TEST_CASE("a quadruped longer than it is tall stands on its legs, not on its length") {
  const RawMesh horse = long_quadruped();
  const UpAxisChoice guess = guess_up_axis(horse);
  CHECK(guess.axis == UpAxis::kY);
  CHECK(guess.evidence.find("4 separate contacts") != std::string::npos);
  CHECK(guess_up_axis(to_z_up(horse)).axis == UpAxis::kZ);
}

TEST_CASE("without feet the taller axis is up, Y on a tie") {
  CHECK(guess_up_axis(make_box({0, 0, 0}, {1, 1, 3})).axis == UpAxis::kZ);
  CHECK(guess_up_axis(make_box({0, 0, 0}, {1, 3, 1})).axis == UpAxis::kY);
  CHECK(guess_up_axis(make_box({0, 0, 0}, {1, 1, 1})).axis == UpAxis::kY);
  CHECK(guess_up_axis(RawMesh{}).axis == UpAxis::kY);
}

TEST_CASE("files that state their up axis are believed, and say why") {
  const struct {
    const char* model;
    UpAxis up;
    const char* evidence;
  } cases[] = {
      {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", UpAxis::kY, "glTF 2.0 is Y-up"},
      {"FBX/animation_with_skeleton.fbx", UpAxis::kY, "UpAxis 1"},
      {"Collada/box_nested_animation.dae", UpAxis::kZ, "<up_axis> is Z_UP"},
      {"Collada/COLLADA.dae", UpAxis::kY, "<up_axis> is Y_UP"},
      {"SMD/WusonSMD.smd", UpAxis::kZ, "Source SMD"},
      {"MS3D/Wuson.ms3d", UpAxis::kY, "MilkShape"},
      {"X/BCN_Epileptic.X", UpAxis::kY, "DirectX"},
  };
  for (const auto& c : cases) {
    const std::string name = c.model;
    CAPTURE(name);
    const ImportedScene scene = import(assimp_model(c.model));
    REQUIRE(scene.file_up_axis.has_value());
    CHECK(scene.file_up_axis->axis == c.up);
    CHECK(scene.file_up_axis->source == "file");
    CHECK(scene.file_up_axis->evidence.find(c.evidence) != std::string::npos);
    CHECK(choose_up_axis(scene, std::nullopt).axis == c.up);
  }
  // The user overrides what the file says.
  const ImportedScene smd = import(assimp_model("SMD/WusonSMD.smd"));
  const UpAxisChoice user = choose_up_axis(smd, UpAxis::kY);
  CHECK(user.axis == UpAxis::kY);
  CHECK(user.source == "user");
}

TEST_CASE("formats that do not say leave it to the shape") {
  for (const char* model : {"PLY/Wuson.ply", "STL/Spider_ascii.stl", "OBJ/WusonOBJ.obj"}) {
    const std::string name = model;
    CAPTURE(name);
    const ImportedScene scene = import(assimp_model(model));
    CHECK_FALSE(scene.file_up_axis.has_value());
    CHECK(choose_up_axis(scene, std::nullopt).source == "shape");
  }
  const ImportedScene man = import(test::test_mesh("man.off"));
  CHECK_FALSE(man.file_up_axis.has_value());
  CHECK(load_mesh(test::test_mesh("man.off")).up_axis.axis == UpAxis::kZ);
}

TEST_CASE("the stated axis survives reading from memory, as a project package does") {
  const std::filesystem::path file = assimp_model("Collada/box_nested_animation.dae");
  MeshWarnings warnings;
  const std::string bytes = read_file(file);
  const ImportedScene scene = parse_mesh_file(bytes, file, warnings);
  REQUIRE(scene.file_up_axis.has_value());
  CHECK(scene.file_up_axis->axis == UpAxis::kZ);
  // A COLLADA file without <up_axis> is Y-up by the specification.
  std::string stripped = bytes;
  const std::size_t tag = stripped.find("<up_axis>");
  REQUIRE(tag != std::string::npos);
  stripped.erase(tag, stripped.find("</up_axis>") + 10 - tag);
  const ImportedScene plain = parse_mesh_file(stripped, file, warnings);
  REQUIRE(plain.file_up_axis.has_value());
  CHECK(plain.file_up_axis->axis == UpAxis::kY);
}

}  // namespace a3d
