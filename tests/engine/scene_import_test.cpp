// Scene files through assimp: Debian's assimp-testmodels characters read with their counts,
// their rest pose and their skeletons; damaged files are refused with the file and the problem.
#include "engine/scene_import.h"

#include "engine/mesh_io.h"
#include "engine/mesh_report.h"

#include "engine/file_io.h"
#include "tests/look_checks.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <iterator>
#include <string>

namespace a3d {
namespace {

using test::assimp_model;
using test::ScratchDir;

MeshReadError scene_error(const std::filesystem::path& file) {
  MeshWarnings warnings;
  try {
    read_scene(file, warnings);
  } catch (const MeshReadError& error) {
    return error;
  }
  FAIL("no MeshReadError for " << file);
  return MeshReadError(file, 0, "");
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

int joint_named(const FileSkeleton& skeleton, const std::string& name) {
  const auto found = std::find(skeleton.names.begin(), skeleton.names.end(), name);
  REQUIRE_MESSAGE(found != skeleton.names.end(), "no joint " << name);
  return int(found - skeleton.names.begin());
}

struct CountCase {
  const char* model;
  std::size_t vertices;
  std::size_t triangles;
  std::size_t joints;  // 0: the file has no bones
};

}  // namespace

// Vertices are `assimp info --raw`'s count (triangulating adds none and nothing is joined:
// these loaders give every face corner its own vertex); triangles are `assimp info`'s faces,
// except spider.fbx, where assimp's default FindDegenerates turns 28 collapsed triangles into
// lines (1340 faces); we keep them, as `assimp info --raw` does (1368).
TEST_CASE("the six rigged test characters read with assimp's vertex and face counts") {
  const CountCase cases[] = {
      {"X/BCN_Epileptic.X", 15378, 5126, 54}, {"FBX/animation_with_skeleton.fbx", 4224, 2112, 17},
      {"Collada/human.zae", 57592, 28796, 0}, {"SMD/WusonSMD.smd", 11196, 3732, 1},
      {"MS3D/Wuson.ms3d", 11196, 3732, 0},    {"FBX/spider.fbx", 4104, 1368, 0},
  };
  for (const CountCase& c : cases) {
    CAPTURE(c.model);
    MeshWarnings warnings;
    const ImportedScene scene = read_scene(assimp_model(c.model), warnings);
    CHECK(scene.mesh.positions.size() == c.vertices);
    CHECK(scene.mesh.triangles.size() == c.triangles);
    CHECK(scene.skeleton.size() == c.joints);
    // read_raw_mesh dispatches here by extension and gives the same surface.
    const RawMesh raw = read_raw_mesh(assimp_model(c.model), warnings);
    CHECK(raw.positions.size() == c.vertices);
    CHECK(raw.triangles.size() == c.triangles);
    for (const auto& t : scene.mesh.triangles)
      for (int corner : t) REQUIRE((corner >= 0 && std::size_t(corner) < c.vertices));
  }
}

TEST_CASE("BCN_Epileptic.X stands in its skinned rest pose, its joints inside the body") {
  MeshWarnings warnings;
  const ImportedScene scene = read_scene(assimp_model("X/BCN_Epileptic.X"), warnings);
  const RawMesh& mesh = scene.mesh;
  const FileSkeleton& skeleton = scene.skeleton;
  REQUIRE(mesh.positions.size() == 15378);
  // The file's meshes in node order: Torso, Head, Legs (3 vertices per triangle each).
  const std::size_t torso_end = 3 * 1966, head_end = torso_end + 3 * 2036;
  auto box_of = [&](std::size_t first, std::size_t last) {
    return compute_bounding_box(std::vector<glm::vec3>(mesh.positions.begin() + long(first),
                                                       mesh.positions.begin() + long(last)));
  };
  const BoundingBox torso = box_of(0, torso_end);
  const BoundingBox head = box_of(torso_end, head_end);
  const BoundingBox legs = box_of(head_end, mesh.positions.size());
  const BoundingBox all = compute_bounding_box(mesh.positions);

  // A standing man, y up: about 1.8 tall, much taller than wide.
  CHECK(all.size().y == doctest::Approx(1.81).epsilon(0.02));
  CHECK(all.size().y > 2.5 * all.size().x);
  // Placed by the mesh node alone the head would float 0.6 above the body; skinned, it sits
  // on the neck: above the shoulders, overlapping the torso's top, and the highest part.
  const double shoulders =
      std::max(skeleton.positions[joint_named(skeleton, "B_UpperArm_Left")].y,
               skeleton.positions[joint_named(skeleton, "B_UpperArm_Right")].y);
  CHECK(head.min.y > shoulders);
  CHECK(head.min.y < torso.max.y);
  CHECK(head.max.y == all.max.y);
  CHECK(head.max.y - torso.max.y < 0.3);
  // The legs meet the torso and reach the floor, where the toes are.
  CHECK(legs.max.y > torso.min.y);
  CHECK(legs.min.y == all.min.y);
  CHECK(skeleton.positions[joint_named(skeleton, "B_Toe_Left")].y - all.min.y < 0.05);
  CHECK(skeleton.positions[joint_named(skeleton, "B_Neck")].y > shoulders);
  CHECK(skeleton.positions[joint_named(skeleton, "B_Hip_Left")].y >
        skeleton.positions[joint_named(skeleton, "B_Knee_Left")].y);
  CHECK(skeleton.positions[joint_named(skeleton, "B_Hip_Left")].x > 0.0);
  CHECK(skeleton.positions[joint_named(skeleton, "B_Hip_Right")].x < 0.0);

  // Every artist joint within 1% of the diagonal of the mesh's box.
  const double slack = 0.01 * all.diagonal();
  for (std::size_t j = 0; j < skeleton.size(); ++j) {
    CAPTURE(skeleton.names[j]);
    for (int axis = 0; axis < 3; ++axis) {
      CHECK(skeleton.positions[j][axis] >= all.min[axis] - slack);
      CHECK(skeleton.positions[j][axis] <= all.max[axis] + slack);
    }
  }
  // One tree, parents first, rooted at the pelvis.
  CHECK(skeleton.names.front() == "B_Root_Pelvis_L");
  CHECK(skeleton.parents.front() == -1);
  for (std::size_t j = 1; j < skeleton.size(); ++j) {
    CHECK(skeleton.parents[j] >= 0);
    CHECK(skeleton.parents[j] < int(j));
  }
  CHECK(skeleton.parents[joint_named(skeleton, "B_Knee_Left")] ==
        joint_named(skeleton, "B_Hip_Left"));
  CHECK(skeleton.parents[joint_named(skeleton, "B_PTail1")] == joint_named(skeleton, "B_Neck"));
}

// Blender's export: two chains of seven bones from the armature, each ending in a tail node.
TEST_CASE("animation_with_skeleton.fbx's skeleton is the armature and its bones, as written") {
  MeshWarnings warnings;
  const ImportedScene scene = read_scene(assimp_model("FBX/animation_with_skeleton.fbx"), warnings);
  const FileSkeleton& skeleton = scene.skeleton;
  const std::vector<std::string> names = {
      "Armature", "Bone",     "Bone.001",     "Bone.002", "Bone.003",    "Bone.004",
      "Bone.005", "Bone.006", "Bone.006_end", "Bone.007", "Bone.008",    "Bone.009",
      "Bone.010", "Bone.011", "Bone.012",     "Bone.013", "Bone.013_end"};
  const std::vector<int> parents = {-1, 0, 1, 2, 3, 4, 5, 6, 7, 0, 9, 10, 11, 12, 13, 14, 15};
  CHECK(skeleton.names == names);
  CHECK(skeleton.parents == parents);
  REQUIRE(skeleton.positions.size() == names.size());
  // The two chains run from the middle of the bar out to its two ends.
  const BoundingBox box = compute_bounding_box(scene.mesh.positions);
  CHECK(skeleton.positions[joint_named(skeleton, "Bone.013_end")].x ==
        doctest::Approx(box.max.x).epsilon(0.1));
  CHECK(skeleton.positions[joint_named(skeleton, "Bone")].x ==
        doctest::Approx(box.min.x).epsilon(0.1));
  for (int chain : {1, 9}) {
    for (int j = chain; j < chain + 7; ++j) {
      const double step = std::abs(skeleton.positions[j + 1].x - skeleton.positions[j].x);
      CHECK(step > 0.05 * box.size().x);
    }
  }
}

TEST_CASE("files without bones have no skeleton; the SMD's single bone is its skeleton") {
  MeshWarnings warnings;
  CHECK(read_scene(assimp_model("Collada/human.zae"), warnings).skeleton.empty());
  CHECK(read_scene(assimp_model("FBX/spider.fbx"), warnings).skeleton.empty());
  const FileSkeleton smd = read_scene(assimp_model("SMD/WusonSMD.smd"), warnings).skeleton;
  REQUIRE(smd.size() == 1);
  CHECK(smd.names[0] == "root");
  CHECK(smd.parents[0] == -1);
}

TEST_CASE("unskinned meshes are placed by their nodes, in the file's own axes") {
  MeshWarnings warnings;
  // The same Wuson, Y up in the MilkShape file and Z up in the SMD: no axis is converted.
  const BoundingBox ms3d =
      compute_bounding_box(read_scene(assimp_model("MS3D/Wuson.ms3d"), warnings).mesh.positions);
  const BoundingBox smd =
      compute_bounding_box(read_scene(assimp_model("SMD/WusonSMD.smd"), warnings).mesh.positions);
  CHECK(ms3d.size().y == doctest::Approx(smd.size().z).epsilon(1e-4));
  CHECK(ms3d.size().z == doctest::Approx(smd.size().y).epsilon(1e-4));
  // The spider's legs are meshes of their own nodes; without the node transforms they would
  // all sit at the origin, inside a box a fraction of this size.
  const RawMesh spider = read_scene(assimp_model("FBX/spider.fbx"), warnings).mesh;
  const BoundingBox box = compute_bounding_box(spider.positions);
  CHECK(box.size().x > 10000.0);
  CHECK(box.size().z > 15000.0);
  // COLLADA's up axis is not applied either: human.zae is Y up as written.
  const BoundingBox human =
      compute_bounding_box(read_scene(assimp_model("Collada/human.zae"), warnings).mesh.positions);
  CHECK(human.size().y == doctest::Approx(1.6594).epsilon(1e-3));
}

TEST_CASE("a scene's bytes in memory read as the file does") {
  MeshWarnings warnings;
  const std::filesystem::path file = assimp_model("X/BCN_Epileptic.X");
  const ImportedScene from_disk = read_scene(file, warnings);
  const ImportedScene from_memory = parse_scene(read_file(file), file, warnings);
  CHECK(from_memory.mesh.positions == from_disk.mesh.positions);
  CHECK(from_memory.mesh.triangles == from_disk.mesh.triangles);
  CHECK(from_memory.skeleton.names == from_disk.skeleton.names);
  const std::filesystem::path zae = assimp_model("Collada/human.zae");
  CHECK(parse_mesh(read_file(zae), zae, warnings).triangles.size() == 28796);
}

TEST_CASE("an empty .fbx is refused, naming the file") {
  ScratchDir dir;
  test::write_text(dir / "empty.fbx", "");
  const MeshReadError error = scene_error(dir / "empty.fbx");
  CHECK(contains(error.what(), "empty.fbx"));
  CHECK(contains(error.what(), "the file is empty"));
  MeshWarnings warnings;
  CHECK_THROWS_AS(read_raw_mesh(dir / "empty.fbx", warnings), MeshReadError);
}

// A PLY header that promises three billion vertices (36 GB of positions) over one triangle: the
// reader's allocation meets the import's memory cap and the file is refused, naming it, instead
// of the machine going into swap. AddressSanitizer's shadow memory rules the cap out there, so
// under it the case is reported as skipped.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
TEST_CASE("a file whose sizes ask for tens of gigabytes is refused as damaged" *
          doctest::skip(kUnderAddressSanitizer)) {
  ScratchDir dir;
  test::write_text(dir / "huge.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3000000000\nproperty float x\n"
                   "property float y\nproperty float z\nelement face 1\n"
                   "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                   "3 0 1 2\n");
  const MeshReadError error = scene_error(dir / "huge.ply");
  CHECK(contains(error.what(), "huge.ply"));
  CHECK(contains(error.what(), "GiB of memory"));
  CHECK(contains(error.what(), "probably damaged"));
}

TEST_CASE("truncated and corrupted .glb files are refused, naming the file and the problem") {
  ScratchDir dir;
  const std::string glb = read_file(assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  REQUIRE(glb.size() > 1000);
  MeshWarnings warnings;
  test::write_text(dir / "whole.glb", glb);
  CHECK(read_scene(dir / "whole.glb", warnings).mesh.triangles.size() == 12);

  for (const std::size_t keep :
       {std::size_t(10), std::size_t(100), glb.size() / 2, glb.size() - 100}) {
    CAPTURE(keep);
    test::write_text(dir / "truncated.glb", glb.substr(0, keep));
    const MeshReadError error = scene_error(dir / "truncated.glb");
    CHECK(contains(error.what(), "truncated.glb: "));
    CHECK(contains(error.what(), "binary glTF"));
  }

  // The JSON chunk starts at byte 20: garbage there breaks the scene description.
  std::string corrupt = glb;
  for (std::size_t i = 40; i < 80; ++i) corrupt[i] = char(0xA5);
  test::write_text(dir / "corrupt.glb", corrupt);
  const MeshReadError error = scene_error(dir / "corrupt.glb");
  CHECK(contains(error.what(), "corrupt.glb: cannot be read as binary glTF: "));
  // A wrong magic number makes it no glTF at all.
  corrupt = glb;
  corrupt[0] = 'X';
  test::write_text(dir / "magic.glb", corrupt);
  CHECK(contains(scene_error(dir / "magic.glb").what(), "magic.glb: "));
}

TEST_CASE("bytes flipped anywhere in a .glb give a mesh or a MeshReadError, never a crash") {
  ScratchDir dir;
  const std::string glb = read_file(assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
  int refused = 0;
  for (std::size_t at = 0; at < glb.size(); at += 7) {
    std::string corrupt = glb;
    corrupt[at] = char(~corrupt[at]);
    test::write_text(dir / "flipped.glb", corrupt);
    MeshWarnings warnings;
    try {
      const ImportedScene scene = read_scene(dir / "flipped.glb", warnings);
      for (const auto& t : scene.mesh.triangles)
        for (int corner : t)
          REQUIRE((corner >= 0 && std::size_t(corner) < scene.mesh.positions.size()));
    } catch (const MeshReadError& error) {
      CHECK(contains(error.what(), "flipped.glb"));
      ++refused;
    }
  }
  CHECK(refused > 0);
}

TEST_CASE("a .gltf whose .bin buffer is missing is refused, naming the buffer") {
  ScratchDir dir;
  const std::filesystem::path source = assimp_model("glTF2/BoxTextured-glTF");
  test::write_text(dir / "BoxTextured.gltf", read_file(source / "BoxTextured.gltf"));
  const MeshReadError error = scene_error(dir / "BoxTextured.gltf");
  CHECK(contains(error.what(), "BoxTextured.gltf: cannot be read as glTF"));
  CHECK(contains(error.what(), "BoxTextured0.bin"));
  // With its buffer beside it, the same file reads.
  test::write_text(dir / "BoxTextured0.bin", read_file(source / "BoxTextured0.bin"));
  MeshWarnings warnings;
  CHECK(read_scene(dir / "BoxTextured.gltf", warnings).mesh.triangles.size() == 12);
}

TEST_CASE("a file with no triangles is refused: Animate3D needs a surface") {
  ScratchDir dir;
  // A glTF whose one primitive is three points (mode 0), its buffer inline.
  const std::string points_gltf =
      R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 0}]}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                "min": [0, 0, 0], "max": [1, 1, 0]}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "buffers": [{"byteLength": 36, "uri":
   "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
  test::write_text(dir / "points.gltf", points_gltf);
  CHECK(std::string(scene_error(dir / "points.gltf").what()) ==
        (dir / "points.gltf").string() +
            ": no triangles: the file has 1 mesh with 3 vertices and no triangles (only lines or "
            "points); Animate3D needs a surface mesh");
  // The same three points as lines (mode 1).
  std::string lines_gltf = points_gltf;
  lines_gltf.replace(lines_gltf.find(R"("mode": 0)"), 9, R"("mode": 1)");
  test::write_text(dir / "lines.gltf", lines_gltf);
  CHECK(contains(scene_error(dir / "lines.gltf").what(), "lines.gltf: no triangles"));

  test::write_text(dir / "points.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  // Assimp's own check refuses a PLY point cloud before ours sees it.
  CHECK(contains(scene_error(dir / "points.ply").what(), "points.ply: cannot be read as PLY: "));

  test::write_text(dir / "empty_solid.stl", "solid nothing\nendsolid nothing\n");
  const MeshReadError empty = scene_error(dir / "empty_solid.stl");
  CHECK(contains(empty.what(), "empty_solid.stl: "));
}

TEST_CASE("missing files and unknown extensions are refused by name") {
  ScratchDir dir;
  const MeshReadError missing = scene_error(dir / "nothing.glb");
  CHECK(contains(missing.what(), "nothing.glb: cannot open"));
  MeshWarnings warnings;
  CHECK_THROWS_AS(read_scene(dir / "model.blend", warnings), MeshReadError);
  CHECK(is_scene_file("A/B.FBX"));
  CHECK(is_scene_file("a.glb"));
  CHECK_FALSE(is_scene_file("a.off"));
  CHECK_FALSE(is_scene_file("a.obj"));
  const std::vector<std::string>& all = mesh_file_extensions();
  CHECK(std::find(all.begin(), all.end(), ".zae") != all.end());
  CHECK(std::find(all.begin(), all.end(), ".off") != all.end());
}

TEST_CASE("a skinned file's skin and bind frames cross from the reader whole") {
  MeshWarnings warnings;
  for (const char* model : {"FBX/animation_with_skeleton.fbx", "X/BCN_Epileptic.X"}) {
    CAPTURE(std::string(model));
    const ImportedScene scene = read_scene(assimp_model(model), warnings);
    const FileSkeleton& skeleton = scene.skeleton;
    REQUIRE(skeleton.rotations.size() == skeleton.size());
    for (const glm::dquat& q : skeleton.rotations) CHECK(std::abs(glm::length(q) - 1.0) <= 1e-9);
    // Every vertex weighted, by vertex, on the skeleton's joints, summing to 1.
    std::vector<double> total(scene.mesh.positions.size(), 0.0);
    std::uint32_t previous = 0;
    for (const FileBoneWeight& w : skeleton.weights) {
      CHECK(w.vertex >= previous);
      previous = w.vertex;
      REQUIRE(w.vertex < total.size());
      CHECK(w.joint >= 0);
      CHECK(std::size_t(w.joint) < skeleton.size());
      total[w.vertex] += w.weight;
    }
    for (const double sum : total) CHECK(std::abs(sum - 1.0) <= 1e-5);
    // The same read in this process, without the pipe.
    const std::string bytes = read_file(assimp_model(model));
    const ImportedScene here = parse_scene_in_process(bytes, assimp_model(model), warnings);
    REQUIRE(here.skeleton.weights.size() == skeleton.weights.size());
    CHECK(std::equal(here.skeleton.weights.begin(), here.skeleton.weights.end(),
                     skeleton.weights.begin(),
                     [](const FileBoneWeight& a, const FileBoneWeight& b) {
                       return a.vertex == b.vertex && a.joint == b.joint && a.weight == b.weight;
                     }));
  }
  // No bones, no skin.
  CHECK(read_scene(assimp_model("FBX/spider.fbx"), warnings).skeleton.weights.empty());
}

}  // namespace a3d

namespace a3d {
namespace {

std::string joined(const MeshWarnings& warnings) {
  std::string text;
  for (const std::string& warning : warnings) text += warning + '\n';
  return text;
}

// Every look is per vertex and its meshes cover the surface, as mesh_look.h promises.
void check_look_fits(const ImportedScene& scene) {
  for (const glm::vec3& n : scene.look.normals) CHECK(std::abs(glm::length(n) - 1.0f) < 1e-5f);
  CHECK_FALSE(scene.look.meshes.empty());
  test::check_look_shape(scene.mesh, scene.look);
}

}  // namespace

TEST_CASE("BoxTextured.gltf's look: its normals, UVs, material and the PNG beside it") {
  MeshWarnings warnings;
  const std::filesystem::path file = assimp_model("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  const ImportedScene scene = read_scene(file, warnings);
  check_look_fits(scene);
  const MeshLook& look = scene.look;
  REQUIRE(look.meshes.size() == 1);
  CHECK(look.meshes[0].name == "Mesh");
  CHECK(look.meshes[0].node_name == "");  // the node has no name (assimp calls it "nodes[1]")
  CHECK(look.meshes[0].uv_sets == 1);
  REQUIRE(look.uvs.size() == 1);
  REQUIRE(look.normals.size() == 24);
  // The file's first vertex (accessor 1, 2, 3 of BoxTextured0.bin): normal (0, 0, 1), turned
  // with the position by the root node's -90 degrees about X; UV (6, 0) with V down, which
  // MeshLook holds V up.
  CHECK(glm::length(look.normals[0] - glm::vec3(0.0f, 1.0f, 0.0f)) < 1e-6f);
  CHECK(look.uvs[0][0] == glm::vec2(6.0f, 1.0f));
  REQUIRE(look.materials.size() == 1);
  const MeshMaterial& material = look.materials[0];
  CHECK(material.name == "Texture");
  CHECK(material.metallic == 0.0f);
  CHECK(material.base_color_texture.texture == 0);
  CHECK(material.base_color_texture.uv_set == 0);
  REQUIRE(look.textures.size() == 1);
  CHECK(look.textures[0].name == "CesiumLogoFlat.png");
  CHECK(look.textures[0].mime_type == "image/png");
  CHECK(look.textures[0].bytes == read_file(file.parent_path() / "CesiumLogoFlat.png"));
}

TEST_CASE("the .glb embeds the same image, and its look crosses from the reader as read") {
  MeshWarnings warnings;
  const ImportedScene binary =
      read_scene(assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"), warnings);
  const ImportedScene text =
      read_scene(assimp_model("glTF2/BoxTextured-glTF/BoxTextured.gltf"), warnings);
  check_look_fits(binary);
  CHECK(binary.look.uvs == text.look.uvs);
  CHECK(binary.look.normals == text.look.normals);
  REQUIRE(binary.look.textures.size() == 1);
  CHECK(binary.look.textures[0].bytes == text.look.textures[0].bytes);
  CHECK(binary.look.materials[0].base_color_texture.texture == 0);
  // In this process (the fuzz targets' path) the look is the same as through the child.
  const std::filesystem::path glb = assimp_model("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  const ImportedScene here = parse_scene_in_process(read_file(glb), glb, warnings);
  CHECK(here.look.uvs == binary.look.uvs);
  CHECK(here.look.textures[0].bytes == binary.look.textures[0].bytes);
  CHECK(here.look.meshes[0].name == binary.look.meshes[0].name);
}

TEST_CASE("a .gltf read from memory leaves its image out, naming it") {
  const std::filesystem::path file = assimp_model("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  std::string bytes = read_file(file);
  // The buffer inline, so that only the image is a file beside it.
  const std::string bin = read_file(file.parent_path() / "BoxTextured0.bin");
  static const char* const kDigits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string base64;
  for (std::size_t i = 0; i < bin.size(); i += 3) {
    std::uint32_t triple = std::uint32_t(std::uint8_t(bin[i])) << 16;
    if (i + 1 < bin.size()) triple |= std::uint32_t(std::uint8_t(bin[i + 1])) << 8;
    if (i + 2 < bin.size()) triple |= std::uint32_t(std::uint8_t(bin[i + 2]));
    for (int k = 0; k < 4; ++k)
      base64.push_back(std::size_t(k) <= (bin.size() - i) ? kDigits[(triple >> (18 - 6 * k)) & 63]
                                                          : '=');
  }
  const std::string uri = "\"BoxTextured0.bin\"";
  REQUIRE(bytes.find(uri) != std::string::npos);
  bytes.replace(bytes.find(uri), uri.size(),
                "\"data:application/octet-stream;base64," + base64 + "\"");
  MeshWarnings warnings;
  const ImportedScene scene = parse_scene(bytes, file, warnings);
  CHECK(scene.look.textures.empty());
  CHECK(scene.look.materials.size() == 1);
  CHECK(scene.look.materials[0].base_color_texture.texture == -1);
  CHECK(scene.look.uvs.size() == 1);
  CHECK_MESSAGE(contains(joined(warnings), "image 'CesiumLogoFlat.png' left out"),
                joined(warnings));
}

TEST_CASE("DirectX and COLLADA looks: the diffuse map beside the file, a TGA one too") {
  MeshWarnings warnings;
  const std::filesystem::path x = assimp_model("X/test.x");
  const ImportedScene scene = read_scene(x, warnings);
  check_look_fits(scene);
  REQUIRE(scene.look.textures.size() == 1);
  CHECK(scene.look.textures[0].name == "test.png");
  CHECK(scene.look.textures[0].bytes == read_file(x.parent_path() / "test.png"));
  bool textured = false;
  for (const MeshMaterial& material : scene.look.materials) {
    CHECK(material.metallic == 0.0f);
    textured = textured || material.base_color_texture.texture == 0;
  }
  CHECK(textured);

  MeshWarnings duck_warnings;
  const ImportedScene duck = read_scene(assimp_model("Collada/duck.dae"), duck_warnings);
  check_look_fits(duck);
  REQUIRE(duck.look.textures.size() == 1);  // kept as TGA; the glTF export makes it PNG
  CHECK(duck.look.textures[0].name == "duckCM.tga");
  CHECK(duck.look.textures[0].mime_type == "image/x-tga");
  CHECK(duck.look.textures[0].bytes == read_file(assimp_model("Collada/duckCM.tga")));
  CHECK(duck.look.materials.at(0).base_color_texture.texture == 0);
  REQUIRE(duck.look.materials.size() == 1);
  CHECK(duck.look.materials[0].roughness < 1.0f);  // from the COLLADA shininess
}

TEST_CASE("an image named by the artist's absolute path is found by its name beside the file") {
  ScratchDir dir;
  const std::filesystem::path x = assimp_model("X/test.x");
  std::string text = read_file(x);
  const std::string relative = "\".\\\\test.png\"";
  REQUIRE(text.find(relative) != std::string::npos);
  text.replace(text.find(relative), relative.size(), "\"D:\\\\art\\\\skins\\\\test.png\"");
  test::write_text(dir / "test.x", text);
  MeshWarnings warnings;
  CHECK(read_scene(dir / "test.x", warnings).look.textures.empty());
  CHECK_MESSAGE(contains(joined(warnings), "no such file beside it"), joined(warnings));
  test::write_text(dir / "test.png", read_file(x.parent_path() / "test.png"));
  const ImportedScene scene = read_scene(dir / "test.x", warnings);
  REQUIRE(scene.look.textures.size() == 1);
  CHECK(scene.look.textures[0].bytes == read_file(dir / "test.png"));
}

TEST_CASE("vertex colours keep their alpha only when one is below 1") {
  MeshWarnings warnings;
  const ImportedScene cube = read_scene(assimp_model("X/kwxport_test_cubewithvcolors.x"), warnings);
  check_look_fits(cube);
  CHECK(cube.mesh.colors.size() == cube.mesh.positions.size());
  for (float alpha : cube.look.color_alpha) CHECK((alpha >= 0.0f && alpha < 1.0001f));
}

}  // namespace a3d

namespace a3d {

// The formats users bring beside glTF and FBX, each read on assimp-testmodels' own files:
// vertices as `assimp info FILE --raw` counts them (nothing is joined), triangles as `assimp
// info FILE` counts its faces (polygons split), and the up axis the format's programs use.
TEST_CASE("IQM, B3D, MD5, 3DS, LWO, ASE, Ogre XML and Blender up to 2.79 files read") {
  struct FormatCase {
    const char* model;
    std::size_t vertices, triangles;
    UpAxis up;
  };
  const FormatCase cases[] = {
      {"IQM/mrfixit.iqm", 1861, 2988, UpAxis::kZ},
      {"B3D/WusonBlitz.b3d", 11196, 3732, UpAxis::kY},
      {"MD5/SimpleCube.md5mesh", 36, 12, UpAxis::kZ},
      {"3DS/fels.3ds", 2304, 768, UpAxis::kZ},
      {"ASE/ThreeCubesGreen.ASE", 108, 36, UpAxis::kZ},
      {"LWO/LWO2/boxuv.lwo", 24, 12, UpAxis::kY},
      {"Ogre/TheThing/Mesh.mesh.xml", 7968, 2656, UpAxis::kY},
      {"BLEND/HUMAN.blend", 17120, 8560, UpAxis::kZ},
      {"BLEND/BlenderDefault_276.blend", 24, 12, UpAxis::kZ},
      {"BLEND/test_279.blend", 132, 44, UpAxis::kZ},
  };
  for (const FormatCase& c : cases) {
    CAPTURE(std::string(c.model));
    const std::filesystem::path file = assimp_model(c.model);
    CHECK(is_scene_file(file));
    MeshWarnings warnings;
    const ImportedScene scene = read_mesh_file(file, warnings);
    CHECK(scene.mesh.positions.size() == c.vertices);
    CHECK(scene.mesh.triangles.size() == c.triangles);
    REQUIRE(scene.file_up_axis.has_value());
    CHECK(scene.file_up_axis->axis == c.up);
    const MeshReport report = compute_mesh_report(scene.mesh);
    CHECK(report.faces == c.triangles);
    // The same bytes from memory (a project's copy) give the same surface.
    const ImportedScene copy = parse_mesh_file(read_file(file), file, warnings);
    CHECK(copy.mesh.positions == scene.mesh.positions);
  }
  // MD5's two bones are its skeleton.
  MeshWarnings warnings;
  CHECK(read_scene(assimp_model("MD5/SimpleCube.md5mesh"), warnings).skeleton.size() >= 2);
}

TEST_CASE("a Blender 2.80 file or later is refused by its version, naming the file") {
  ScratchDir dir;
  std::string bytes = read_file(assimp_model("BLEND/test_279.blend"));
  REQUIRE(bytes.starts_with("BLENDER-v279"));
  bytes.replace(9, 3, "293");
  test::write_text(dir / "new.blend", bytes);
  const MeshReadError error = scene_error(dir / "new.blend");
  CHECK(std::string(error.what()) ==
        (dir / "new.blend").string() +
            ": a Blender 2.93 file: Blender files are read up to 2.79; export it from Blender as "
            "glTF or FBX");
}

}  // namespace a3d
