// glTF read in this process (gltf_import.h) against assimp's reading of the same files: every
// glTF of assimp-testmodels that both read gives the same surface, skeleton, skin, look and
// motion; what only one of them reads is refused by ours with the file and the problem, never
// a crash.
#include "engine/gltf_import.h"

#include "engine/mesh_io.h"
#include "engine/scene_import.h"

#include "engine/file_io.h"
#include "tests/look_character.h"
#include "tests/look_checks.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

namespace a3d {
namespace {

using test::assimp_model;
using test::ScratchDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::vector<std::filesystem::path> gltf_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(assimp_model("glTF2")))
    if (entry.path().extension() == ".glb" || entry.path().extension() == ".gltf")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Float positions placed through double transforms by both: equal to a few float steps.
bool near(const glm::dvec3& a, const glm::dvec3& b, double scale) {
  return glm::length(a - b) <= 1e-5 * std::max(scale, 1.0);
}

double extent(const RawMesh& mesh) {
  double most = 0.0;
  for (const glm::vec3& p : mesh.positions)
    most = std::max({most, double(std::abs(p.x)), double(std::abs(p.y)), double(std::abs(p.z))});
  return most;
}

void check_same_scene(const ImportedScene& ours, const ImportedScene& theirs) {
  REQUIRE(ours.mesh.positions.size() == theirs.mesh.positions.size());
  REQUIRE(ours.mesh.triangles.size() == theirs.mesh.triangles.size());
  const double scale = extent(theirs.mesh);
  std::size_t apart = 0;
  for (std::size_t v = 0; v < ours.mesh.positions.size(); ++v)
    apart += near(ours.mesh.positions[v], theirs.mesh.positions[v], scale) ? 0 : 1;
  CHECK(apart == 0);
  CHECK(ours.mesh.triangles == theirs.mesh.triangles);
  CHECK(ours.mesh.colors.size() == theirs.mesh.colors.size());
  // The skeleton and its skin.
  const FileSkeleton &a = ours.skeleton, &b = theirs.skeleton;
  CHECK(a.names == b.names);
  CHECK(a.parents == b.parents);
  REQUIRE(a.positions.size() == b.positions.size());
  for (std::size_t j = 0; j < a.positions.size(); ++j)
    CHECK(near(a.positions[j], b.positions[j], scale));
  REQUIRE(a.weights.size() == b.weights.size());
  for (std::size_t w = 0; w < a.weights.size(); ++w) {
    CHECK(a.weights[w].vertex == b.weights[w].vertex);
    CHECK(a.weights[w].joint == b.weights[w].joint);
    CHECK(std::abs(a.weights[w].weight - b.weights[w].weight) <= 1e-6f);
  }
  // The look.
  const MeshLook &la = ours.look, &lb = theirs.look;
  CHECK(la.normals.size() == lb.normals.size());
  for (std::size_t v = 0; v < std::min(la.normals.size(), lb.normals.size()); ++v)
    CHECK(glm::length(la.normals[v] - lb.normals[v]) <= 1e-4f);
  CHECK(la.tangents.size() == lb.tangents.size());
  CHECK(la.uvs == lb.uvs);
  test::check_same_materials(la, lb);
  for (std::size_t m = 0; m < la.materials.size(); ++m)
    CHECK(la.materials[m].metallic_roughness_texture.texture ==
          lb.materials[m].metallic_roughness_texture.texture);
  test::check_same_textures(la, lb);
  test::check_same_source_meshes(la, lb);
  for (std::size_t m = 0; m < la.meshes.size(); ++m)
    CHECK(la.meshes[m].triangle_count == lb.meshes[m].triangle_count);
  REQUIRE(ours.file_up_axis.has_value());
  CHECK(ours.file_up_axis->axis == UpAxis::kY);
}

void check_same_motion(const SceneMotion& ours, const SceneMotion& theirs) {
  CHECK(ours.names == theirs.names);
  CHECK(ours.parents == theirs.parents);
  REQUIRE(ours.animations.size() == theirs.animations.size());
  for (std::size_t a = 0; a < ours.animations.size(); ++a) {
    const SceneAnimation &x = ours.animations[a], &y = theirs.animations[a];
    CHECK(x.name == y.name);
    CHECK(x.rate == y.rate);
    CHECK(x.frames == y.frames);
    CHECK(x.joints == y.joints);
    REQUIRE(x.local.size() == y.local.size());
    for (std::size_t k = 0; k < x.local.size(); ++k) {
      CHECK(glm::length(x.local[k].translation - y.local[k].translation) <=
            1e-4 * std::max(1.0, glm::length(y.local[k].translation)));
      CHECK(std::abs(std::abs(glm::dot(x.local[k].rotation, y.local[k].rotation)) - 1.0) <= 1e-5);
    }
  }
}

}  // namespace

TEST_CASE("every glTF of assimp-testmodels that assimp reads reads the same in our process") {
  std::size_t compared = 0, motions = 0;
  std::vector<std::filesystem::path> only_assimp;
  for (const std::filesystem::path& file : gltf_files()) {
    CAPTURE(file.string());
    const std::string bytes = read_file(file);
    if (gltf_needs_assimp(bytes, file)) continue;  // Draco: assimp's alone
    MeshWarnings warnings;
    std::optional<ImportedScene> theirs;
    try {
      theirs = read_scene_with_assimp(file, warnings);
    } catch (const MeshReadError&) {
    }
    std::optional<ImportedScene> ours;
    std::string refused;
    try {
      ours = read_scene(file, warnings);
    } catch (const MeshReadError& error) {
      refused = error.what();
      // A refusal names the file.
      CHECK(contains(refused, file.string()));
    }
    if (theirs && !ours) only_assimp.push_back(file.parent_path().filename() / file.filename());
    if (!theirs || !ours) continue;
    check_same_scene(*ours, *theirs);
    ++compared;
    const SceneMotion our_motion = read_scene_motion(file, warnings);
    const SceneMotion their_motion = read_scene_motion_with_assimp(file, warnings);
    check_same_motion(our_motion, their_motion);
    motions += their_motion.animations.empty() ? 0 : 1;
  }
  // The set holds 46 glTF files, many of them damaged on purpose; of those assimp reads, ours
  // refuses only the two whose damage assimp passes over: a buffer view longer than its buffer,
  // and indices past the vertices (whose faces assimp drops).
  CHECK(compared >= 20);
  CHECK(motions >= 1);
  CHECK(only_assimp == std::vector<std::filesystem::path>{"IncorrectVertexArrays/Cube.gltf",
                                                          "IndexOutOfRange/IndexOutOfRange.gltf"});
}

TEST_CASE("a skinned, textured, animated character reads the same through both readers") {
  ScratchDir dir;
  test::write_look_character(dir.path());
  for (const char* name : {"character.gltf", "character.glb"}) {
    CAPTURE(std::string(name));
    MeshWarnings warnings;
    const ImportedScene ours = read_scene(dir / name, warnings);
    check_same_scene(ours, read_scene_with_assimp(dir / name, warnings));
    // Its skeleton, skin, two materials and one image, as the file has them.
    CHECK(ours.skeleton.names == std::vector<std::string>{"Hips", "Spine", "Head", "HeadTop"});
    CHECK(!ours.skeleton.weights.empty());
    CHECK(ours.look.materials.size() == 2);
    CHECK(ours.look.textures.size() == 1);
    CHECK(ours.look.uvs.size() == 2);
    const SceneMotion motion = read_scene_motion(dir / name, warnings);
    check_same_motion(motion, read_scene_motion_with_assimp(dir / name, warnings));
    REQUIRE(motion.animations.size() == 2);
    CHECK(motion.animations[0].name == "Idle");
    CHECK(motion.animations[1].name == "Wave");
    CHECK(motion.animations[1].frames > 1);
  }
}

TEST_CASE("a glTF's bytes read in memory as the file does, its beside-files left out") {
  const std::filesystem::path glb = assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  MeshWarnings warnings;
  const ImportedScene file = read_scene(glb, warnings);
  const ImportedScene bytes = parse_scene(read_file(glb), glb, warnings);
  CHECK(bytes.mesh.positions == file.mesh.positions);
  CHECK(bytes.look.textures.size() == 1);
  // A .gltf naming its .bin cannot be read from memory: the buffer is named.
  const std::filesystem::path gltf = assimp_model("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  try {
    parse_scene(read_file(gltf), gltf, warnings);
    FAIL("read without its buffer");
  } catch (const MeshReadError& error) {
    CHECK(contains(error.what(), "BoxTextured.gltf: cannot be read as glTF"));
    CHECK(contains(error.what(), "BoxTextured0.bin"));
  }
}

TEST_CASE("glTF indices, accessors and buffer views outside their ranges are refused by name") {
  ScratchDir dir;
  MeshWarnings warnings;
  // assimp drops the faces of out-of-range indices; a file that says so is damaged.
  const std::filesystem::path out_of_range =
      assimp_model("glTF2/IndexOutOfRange/IndexOutOfRange.gltf");
  try {
    read_scene(out_of_range, warnings);
    FAIL("read with indices out of range");
  } catch (const MeshReadError& error) {
    CHECK(contains(error.what(), "IndexOutOfRange.gltf: mesh 0"));
    CHECK(contains(error.what(), "of its indices is vertex"));
  }
  const std::string box = read_file(assimp_model("glTF2/BoxTextured-glTF/BoxTextured.gltf"));
  const std::string bin = read_file(assimp_model("glTF2/BoxTextured-glTF/BoxTextured0.bin"));
  test::write_text(dir / "BoxTextured0.bin", bin);
  auto refused = [&](const std::string& from, const std::string& to) {
    std::string text = box;
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    test::write_text(dir / "damaged.gltf", text);
    try {
      read_scene(dir / "damaged.gltf", warnings);
    } catch (const MeshReadError& error) {
      CHECK(contains(error.what(), (dir / "damaged.gltf").string() + ": "));
      return std::string(error.what());
    }
    FAIL("read " << to);
    return std::string();
  };
  // A buffer view past its buffer's end; an accessor past its view's; a count the file cannot
  // hold; an accessor that does not exist.
  CHECK(contains(refused(R"("byteLength": 72)", R"("byteLength": 7200)"), "lies outside buffer 0"));
  CHECK(contains(refused(R"("count": 24)", R"("count": 2400)"), "does not fit its buffer view"));
  CHECK(contains(refused(R"("count": 36)", R"("count": 4000000000)"), "accessor 0"));
  const std::string missing = refused(R"("indices": 0)", R"("indices": 17)");
  CHECK_MESSAGE(
      contains(missing, "cannot be read as glTF: primitive indices accessor out of bounds"),
      missing);
}

TEST_CASE("a Draco-compressed glTF is left to assimp, which reads it") {
  const std::filesystem::path draco = assimp_model("glTF2/draco/2CylinderEngine.gltf");
  CHECK(gltf_needs_assimp(read_file(draco), draco));
  const std::filesystem::path plain =
      assimp_model("glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
  CHECK(!gltf_needs_assimp(read_file(plain), plain));
  MeshWarnings warnings;
  const ImportedScene scene = read_scene(draco, warnings);
  // Its 34 meshes decoded (`assimp info FILE --raw`: 65311 faces), each placed once for every
  // node that shows it.
  CHECK(scene.mesh.triangles.size() >= 65311);
  CHECK(scene.look.meshes.size() >= 34);
}

TEST_CASE("a truncated .glb is told by the sizes its header states") {
  ScratchDir dir;
  const std::string glb = read_file(assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  test::write_text(dir / "half.glb", glb.substr(0, 3000));
  MeshWarnings warnings;
  try {
    read_scene(dir / "half.glb", warnings);
    FAIL("read half a file");
  } catch (const MeshReadError& error) {
    CHECK(std::string(error.what()) ==
          (dir / "half.glb").string() + ": a truncated binary glTF: the header says " +
              std::to_string(glb.size()) + " bytes, the file has 3000");
  }
}

TEST_CASE("bytes flipped anywhere in a .glb give a scene or a MeshReadError in our process") {
  const std::filesystem::path glb = assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  const std::string whole = read_file(glb);
  std::size_t read = 0, refused = 0;
  for (std::size_t at = 0; at < whole.size(); ++at) {
    std::string damaged = whole;
    damaged[at] = char(damaged[at] ^ 0x5a);
    MeshWarnings warnings;
    try {
      const ImportedScene scene = parse_gltf(damaged, glb, nullptr, warnings);
      for (const auto& tri : scene.mesh.triangles)
        for (const int corner : tri) REQUIRE(std::size_t(corner) < scene.mesh.positions.size());
      ++read;
    } catch (const MeshReadError& error) {
      CHECK(contains(error.what(), glb.string()));
      ++refused;
    }
  }
  CHECK(read + refused == whole.size());
  CHECK(read > 0);
  CHECK(refused > 0);
}

}  // namespace a3d
