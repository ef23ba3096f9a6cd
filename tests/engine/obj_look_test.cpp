// OBJ's looks: texture coordinates, normals, materials from .mtl files and their images,
// one source mesh per group and material (parse_obj_scene, read_mesh_file).
#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "tests/look_checks.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

namespace a3d {
namespace {

using test::assimp_model;
using test::ScratchDir;
using test::write_text;

bool any_contains(const MeshWarnings& warnings, const std::string& text) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

ImportedScene scene_of(const std::string& text, MeshWarnings& warnings,
                       const SideFileReader* side_files = nullptr) {
  return parse_obj_scene(text, "test.obj", side_files, warnings);
}

TEST_CASE("a plain OBJ reads with its look empty and its vertices as parse_obj numbers them") {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 5 5 5\no a\nf 1 2 4 3\n";
  MeshWarnings warnings;
  const ImportedScene scene = scene_of(text, warnings);
  MeshWarnings plain_warnings;
  const RawMesh plain = parse_obj(text, "test.obj", plain_warnings);
  CHECK(scene.look.empty());
  CHECK(scene.mesh.positions == plain.positions);
  CHECK(scene.mesh.triangles == plain.triangles);
  CHECK(warnings == plain_warnings);
}

TEST_CASE("a UV seam splits a position into one vertex per texture coordinate, the file's first") {
  // Two triangles share the edge 2-3; on the second, vertex 3 has another vt (a seam).
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0.25\n"
      "vn 0 0 1\n"
      "f 1/1/1 2/2/1 3/3/1\nf 2/2/1 4/4/1 3/5/1\n";
  MeshWarnings warnings;
  const ImportedScene scene = scene_of(text, warnings);
  const RawMesh& mesh = scene.mesh;
  CHECK(warnings.empty());
  REQUIRE(mesh.positions.size() == 5);
  // The file's four positions keep their numbers; the seam's copy comes after them.
  CHECK(mesh.positions[3] == glm::vec3(1, 1, 0));
  CHECK(mesh.positions[4] == mesh.positions[2]);
  CHECK(mesh.triangles == std::vector<std::array<int, 3>>{{0, 1, 2}, {1, 3, 4}});
  REQUIRE(scene.look.uvs.size() == 1);
  const std::vector<glm::vec2>& uv = scene.look.uvs[0];
  // As the file has them: MeshLook keeps OBJ's origin at the image's bottom left.
  CHECK(uv[2] == glm::vec2(0.0f, 1.0f));
  CHECK(uv[4] == glm::vec2(0.5f, 0.25f));
  CHECK(uv[3] == glm::vec2(1.0f, 1.0f));
  REQUIRE(scene.look.normals.size() == 5);
  for (const glm::vec3& n : scene.look.normals) CHECK(n == glm::vec3(0, 0, 1));
  REQUIRE(scene.look.meshes.size() == 1);
  CHECK(scene.look.meshes[0].name == "test");
  CHECK(scene.look.meshes[0].material == -1);
  test::check_look_shape(mesh, scene.look);
}

TEST_CASE("a crease's normals split vertices too; corners without vn get their faces' normal") {
  // A folded strip: each face names its own normal for the shared edge 2-3.
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nvn 0 0 1\nvn 0 -1 1\n"
      "f 1//1 2//1 3//1\nf 2//2 4//2 3//2\nf 1 3 2\n";
  MeshWarnings warnings;
  const ImportedScene scene = scene_of(text, warnings);
  CHECK(scene.look.uvs.empty());
  // 0,1,2 from the first face; 1 and 2 again for the second face's normal; 0,2,1 without one.
  CHECK(scene.mesh.positions.size() == 4 + 2 + 3);
  for (const glm::vec3& n : scene.look.normals) CHECK(glm::length(n) == doctest::Approx(1.0f));
  const std::array<int, 3>& last = scene.mesh.triangles.back();
  const glm::vec3 computed = scene.look.normals[std::size_t(last[0])];
  CHECK(computed.z == doctest::Approx(-1.0f));  // faces the other way, as the face winds
  test::check_look_shape(scene.mesh, scene.look);
}

TEST_CASE("one source mesh per group and material; a position in two of them is in each") {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0 0\nv 2 1 0\n"
      "g body\nusemtl skin\nf 1 2 3\n"
      "g belt\nusemtl leather\nf 2 5 6 4\n"
      "g body\nusemtl cloth\nf 2 4 3\n"
      "usemtl skin\nf 3 2 1\n";
  MeshWarnings warnings;
  const ImportedScene scene = scene_of(text, warnings);
  const MeshLook& look = scene.look;
  REQUIRE(look.meshes.size() == 3);
  CHECK(look.meshes[0].name == "body.skin");
  CHECK(look.meshes[1].name == "belt");
  CHECK(look.meshes[2].name == "body.cloth");
  CHECK(look.meshes[0].node_name == "body");
  CHECK(look.meshes[0].triangle_count == 2);  // both runs of body/skin
  CHECK(look.meshes[1].triangle_count == 2);
  CHECK(look.meshes[1].vertex_count == 4);
  CHECK(look.meshes[2].vertex_count == 3);
  // Materials the file names but no library defines keep their names (read from memory).
  REQUIRE(look.materials.size() == 3);
  CHECK(look.materials[std::size_t(look.meshes[1].material)].name == "leather");
  CHECK(scene.mesh.positions.size() == 3 + 4 + 3);
  test::check_look_shape(scene.mesh, look);
}

TEST_CASE("an exporter's OBJ, objects apart and no seams, keeps the file's vertex numbering") {
  const std::string text =
      "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m1\nf 1/1 2/2 3/3\n"
      "o b\nv 5 0 0\nv 6 0 0\nv 5 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m2\nf 4/4 5/5 6/6\n";
  MeshWarnings warnings;
  const ImportedScene scene = scene_of(text, warnings);
  MeshWarnings plain_warnings;
  const RawMesh plain = parse_obj(text, "test.obj", plain_warnings);
  CHECK(scene.mesh.positions == plain.positions);
  CHECK(scene.mesh.triangles == plain.triangles);
  REQUIRE(scene.look.meshes.size() == 2);
  CHECK(scene.look.meshes[1].first_vertex == 3);
  CHECK(scene.look.meshes[1].name == "b");
}

TEST_CASE("vt and vn indices out of range are errors naming the face's line") {
  MeshWarnings warnings;
  try {
    scene_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n\nf 1/1 2/2 3/1\n", warnings);
    FAIL("an out-of-range vt was accepted");
  } catch (const MeshReadError& error) {
    CHECK(error.line() == 6);
    CHECK(std::string(error.what()).find("texture coordinate index 2 is out of range") !=
          std::string::npos);
  }
  CHECK_THROWS_AS(scene_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//-1 2//1 3//1\n", warnings),
                  MeshReadError);
  CHECK_THROWS_AS(scene_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/1 3/1\n", warnings),
                  MeshReadError);
}

// A 1x1 PNG and JPEG signature are enough: the reader keeps the bytes as they are.
const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8) + "made-up image bytes";

TEST_CASE(".mtl materials and their images are read from the files beside the OBJ") {
  ScratchDir dir;
  std::filesystem::create_directories(dir / "maps");
  write_text(dir / "char.obj",
             "mtllib looks.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
             "usemtl skin\nf 1/1 2/2 3/3\nusemtl glass\nf 3/3 2/2 1/1\n");
  write_text(dir / "looks.mtl",
             "newmtl skin\nKd 0.8 0.5 0.25\nNs 0\nmap_Kd -s 1 1 1 -bm 0.5 maps\\skin tone.png\n"
             "newmtl glass\nKd 0.1 0.2 0.3\nd 0.25\nNs 1000\n");
  write_text(dir / "maps" / "skin tone.png", kPng);
  MeshWarnings warnings;
  const ImportedScene scene = read_mesh_file(dir / "char.obj", warnings);
  CHECK(warnings.empty());
  const MeshLook& look = scene.look;
  REQUIRE(look.materials.size() == 2);
  const MeshMaterial& skin = look.materials[0];
  CHECK(skin.name == "skin");
  CHECK(skin.base_color == glm::vec4(0.8f, 0.5f, 0.25f, 1.0f));
  CHECK(skin.roughness == doctest::Approx(1.0f));
  REQUIRE(skin.base_color_texture.texture == 0);
  REQUIRE(look.textures.size() == 1);
  CHECK(look.textures[0].bytes == kPng);
  CHECK(look.textures[0].mime_type == "image/png");
  CHECK(look.textures[0].name == "skin tone.png");
  const MeshMaterial& glass = look.materials[1];
  CHECK(glass.base_color.a == doctest::Approx(0.25f));
  CHECK(glass.alpha_mode == MeshAlphaMode::kBlend);
  CHECK(glass.roughness < 0.3f);  // a high Blinn-Phong exponent is a glossy surface
  CHECK(glass.base_color_texture.texture == -1);
  REQUIRE(look.meshes.size() == 2);
  CHECK(look.meshes[0].material == 0);
  CHECK(look.meshes[1].material == 1);
  test::check_look_shape(scene.mesh, look);
}

TEST_CASE("a missing .mtl, a missing image and an unknown image are warnings naming the file") {
  ScratchDir dir;
  write_text(dir / "a.obj",
             "mtllib gone.mtl here.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n"
             "usemtl n\nf 3 2 1\nusemtl p\nf 1 3 2\n");
  write_text(dir / "here.mtl", "newmtl m\nmap_Kd nothing.png\nnewmtl n\nmap_Kd picture.tga\n");
  write_text(dir / "picture.tga", "not an image we keep");
  MeshWarnings warnings;
  const ImportedScene scene = read_mesh_file(dir / "a.obj", warnings);
  CHECK(any_contains(warnings, "a.obj:1: material library 'gone.mtl' not found"));
  CHECK(any_contains(warnings, "here.mtl:2: texture 'nothing.png' not found"));
  CHECK(any_contains(warnings, "here.mtl:4: texture 'picture.tga' is neither PNG nor JPEG"));
  CHECK(any_contains(warnings, "defined in no material library read (the first, 'p')"));
  CHECK(scene.look.textures.empty());
  CHECK(scene.look.materials.size() == 3);
  CHECK(scene.look.meshes.size() == 3);
}

TEST_CASE("an OBJ read from bytes cannot see its .mtl: names only, no textures, a warning") {
  const std::string text = read_file(assimp_model("OBJ/spider.obj"));
  MeshWarnings warnings;
  const ImportedScene scene = parse_mesh_file(text, "spider.obj", warnings);
  CHECK(any_contains(warnings, "spider.obj:3: material library 'spider.mtl' not read"));
  CHECK(scene.look.textures.empty());
  CHECK(scene.look.materials.size() == 4);  // the ones its faces use, by name
  MeshWarnings file_warnings;
  const ImportedScene from_file = read_mesh_file(assimp_model("OBJ/spider.obj"), file_warnings);
  CHECK(scene.mesh.positions == from_file.mesh.positions);
  CHECK(scene.mesh.triangles == from_file.mesh.triangles);
}

TEST_CASE("assimp's textured spider: its groups, five materials and JPEG textures as the files") {
  const std::filesystem::path file = assimp_model("OBJ/spider.obj");
  MeshWarnings warnings;
  const ImportedScene scene = read_mesh_file(file, warnings);
  const MeshLook& look = scene.look;
  CHECK_FALSE(any_contains(warnings, "not found"));
  REQUIRE(look.materials.size() == 5);
  REQUIRE(look.textures.size() == 5);
  for (const MeshMaterial& material : look.materials) {
    REQUIRE(material.base_color_texture.texture >= 0);
    const MeshTexture& texture = look.textures[std::size_t(material.base_color_texture.texture)];
    CHECK(texture.mime_type == "image/jpeg");
    CHECK(texture.bytes == read_file(file.parent_path() / texture.name));
  }
  CHECK(look.materials[0].name == "Skin");
  CHECK(look.materials[0].base_color.r == doctest::Approx(0.827451f));
  REQUIRE(look.uvs.size() == 1);
  // Groups with one material each are named after the group alone.
  CHECK(std::any_of(look.meshes.begin(), look.meshes.end(),
                    [](const SourceMesh& m) { return m.name == "Bein1Li"; }));
  test::check_look_shape(scene.mesh, look);
  for (const glm::vec2& uv : look.uvs[0]) CHECK(std::isfinite(uv.x + uv.y));
  // Every vertex stands at a position of the file.
  MeshWarnings plain_warnings;
  const RawMesh plain = parse_obj(read_file(file), file, plain_warnings);
  CHECK(scene.mesh.positions.size() >= plain.positions.size());
  for (const glm::vec3& p : scene.mesh.positions)
    CHECK(std::find(plain.positions.begin(), plain.positions.end(), p) != plain.positions.end());
  // The window's halfedge mesh builds from it, with the look carried along.
  const LoadedMesh loaded = load_mesh(file);
  CHECK(loaded.look.meshes.size() == look.meshes.size());
  CHECK(loaded.raw.positions.size() == scene.mesh.positions.size());
}

}  // namespace
}  // namespace a3d
