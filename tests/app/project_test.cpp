// Project packages: a save survives being killed at any moment, a damaged package opens what
// it can, and the user's own mesh is never written.
#include "app/document/project.h"
#include "animation/clip_io.h"
#include "engine/file_io.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <map>
#include <random>

namespace a3d {
namespace {

using test::write_text;

// A project whose every part says which save `n` it belongs to.
Project project_number(const Project& base, const RigResult& rig, int n) {
  Project p = base;
  p.skeleton = rig.skeleton;
  p.skeleton->joints[0].position.x = 0.001 * n;
  p.weights = rig.weights;
  Clip clip;
  clip.frame_rate = 24.0 + n;
  clip.tracks.push_back({rig.skeleton.joints[0].name, {{1, {}, Interpolation::kSmooth}}});
  clip.tracks[0].keys[0].value.translation.y = 0.01 * n;
  p.clips = {{"take " + std::to_string(n), clip}};
  p.render.last_frame = 10 + n;
  p.camera = CameraPose{{0, float(n), 0}, 2.0f, 0.1f, -0.2f};
  return p;
}

// Which save a loaded project is, checking that every part agrees (-1 when they do not).
int number_of(const LoadedProject& loaded) {
  const Project& p = loaded.project;
  if (!p.skeleton || !p.weights || p.clips.size() != 1 || !p.camera) return -1;
  const int n = int(std::lround(p.clips[0].clip.frame_rate - 24.0));
  const bool agree = p.skeleton->joints[0].position.x == 0.001 * n &&
                     p.clips[0].clip.tracks[0].keys[0].value.translation.y == 0.01 * n &&
                     p.clips[0].name == "take " + std::to_string(n) &&
                     p.render.last_frame == 10 + n && p.camera->target.y == float(n);
  return agree ? n : -1;
}

struct Fixture {
  test::ScratchDir dir;
  std::filesystem::path mesh_file = dir / "eight.off";
  Project base;
  RigResult rig;
  Fixture() {
    std::filesystem::copy_file(test::test_mesh("eight.off"), mesh_file);
    base = project_from_mesh(mesh_file);
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(mesh_file, warnings);
    rig = RigJob{&mesh, RigParams{}}.Run();
  }
};

TEST_CASE("a project saved and opened again is the same, and the user's mesh is untouched") {
  Fixture f;
  const std::string original = read_file(f.mesh_file);
  const auto package = f.dir / "eight.a3dproj";
  save_project(package, project_number(f.base, f.rig, 3));
  LoadedProject loaded = load_project(package);
  CHECK(loaded.problems.empty());
  CHECK(number_of(loaded) == 3);
  CHECK(loaded.project.mesh_bytes == original);
  CHECK(loaded.project.mesh_name == "eight.off");
  CHECK(loaded.mesh.positions.size() == 315);
  CHECK(format_skin_weights(*loaded.project.weights, *loaded.project.skeleton) ==
        format_skin_weights(f.rig.weights, f.rig.skeleton));

  // Saving again: the mesh file stays, the old generation goes, nothing else is left.
  save_project(package, project_number(f.base, f.rig, 4));
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(package))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  REQUIRE(names.size() == 5);
  CHECK(names[0] == "clip-2-0.a3d");
  CHECK(names[1] == "manifest.json");
  CHECK(names[2].rfind("mesh-", 0) == 0);
  CHECK(names[3] == "skeleton-2.skel");
  CHECK(names[4] == "weights-2.weights");
  CHECK(number_of(load_project(package)) == 4);
  CHECK(read_file(f.mesh_file) == original);
}

TEST_CASE("a save killed at any moment leaves the previous save or the new one, never a mix") {
  Fixture f;
  const auto package = f.dir / "killed.a3dproj";
  save_project(package, project_number(f.base, f.rig, 0));
  std::mt19937 random(20261212);
  std::uniform_int_distribution<int> wait_us(200, 40000);
  int highest_seen = 0;
  for (int trial = 0; trial < 25; ++trial) {
    int confirmed[2];
    REQUIRE(pipe(confirmed) == 0);
    const int first = highest_seen + 1;
    const pid_t child = fork();
    REQUIRE(child >= 0);
    if (child == 0) {  // saves over and over until it is killed
      close(confirmed[0]);
      for (int n = first;; ++n) {
        save_project(package, project_number(f.base, f.rig, n));
        if (write(confirmed[1], &n, sizeof n) != sizeof n) _exit(1);
      }
    }
    close(confirmed[1]);
    // Killed only once it has saved at least once, so every trial interrupts a live series of
    // saves however slow the machine is.
    int first_done = 0;
    REQUIRE(read(confirmed[0], &first_done, sizeof first_done) == sizeof first_done);
    usleep(useconds_t(wait_us(random)));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    int last_confirmed = first_done;
    for (int n; read(confirmed[0], &n, sizeof n) == sizeof n;) last_confirmed = n;
    close(confirmed[0]);

    const LoadedProject loaded = load_project(package);
    CAPTURE(trial);
    CHECK(loaded.problems.empty());
    const int n = number_of(loaded);
    // Every confirmed save is there, and at most the one being written when it died.
    CHECK(n >= last_confirmed);
    CHECK(n <= last_confirmed + 1);
    highest_seen = std::max(highest_seen, n);
  }
  CHECK(highest_seen >= 25);  // every trial saved at least once
}

TEST_CASE("a damaged package opens what it can and says what is missing") {
  Fixture f;
  const auto package = f.dir / "damaged.a3dproj";
  save_project(package, project_number(f.base, f.rig, 7));

  SUBCASE("missing weights") {
    std::filesystem::remove(package / "weights-1.weights");
    const LoadedProject loaded = load_project(package);
    REQUIRE(loaded.problems.size() == 1);
    CHECK(loaded.problems[0].find("weights-1.weights") != std::string::npos);
    CHECK(loaded.project.skeleton.has_value());
    CHECK(!loaded.project.weights.has_value());
    CHECK(loaded.project.clips.size() == 1);
  }
  SUBCASE("truncated weights") {
    const std::string text = read_file(package / "weights-1.weights");
    write_file_atomically(package / "weights-1.weights", text.substr(0, text.size() / 2));
    const LoadedProject loaded = load_project(package);
    REQUIRE(loaded.problems.size() == 1);
    CHECK(loaded.problems[0].find("weights-1.weights:") != std::string::npos);
    CHECK(!loaded.project.weights.has_value());
  }
  SUBCASE("a bad manifest") {
    write_file_atomically(package / "manifest.json", "{ \"format\": \"animate3d_proj");
    const LoadedProject loaded = load_project(package);
    REQUIRE(loaded.problems.size() == 1);
    CHECK(loaded.problems[0].find("manifest.json") != std::string::npos);
    CHECK(loaded.project.skeleton.has_value());  // found in the folder
    CHECK(loaded.project.weights.has_value());
    CHECK(loaded.project.clips.size() == 1);
  }
  SUBCASE("a broken clip") {
    write_file_atomically(package / "clip-1-0.a3d", "Animate3D2 1 keyframes\nframe_rate x\n");
    const LoadedProject loaded = load_project(package);
    REQUIRE(loaded.problems.size() == 1);
    CHECK(loaded.problems[0].find("clip-1-0.a3d:2:") != std::string::npos);
    CHECK(loaded.project.clips.empty());
  }
  SUBCASE("no mesh") {
    for (const auto& entry : std::filesystem::directory_iterator(package))
      if (entry.path().filename().string().rfind("mesh-", 0) == 0)
        std::filesystem::remove(entry.path());
    CHECK_THROWS_AS(load_project(package), ProjectError);
  }
  SUBCASE("a manifest pointing outside the package") {
    write_file_atomically(package / "manifest.json",
                          R"({"format": "animate3d_project", "version": 1, "generation": 1,
                              "mesh": {"file": "../../etc/passwd", "name": "x.off"}})");
    const LoadedProject loaded = load_project(package);  // falls back to the folder
    CHECK(loaded.problems.size() == 1);
    CHECK(loaded.mesh.positions.size() == 315);
  }
  CHECK_THROWS_AS(load_project(f.dir / "nothing.a3dproj"), ProjectError);
}

// Found by fuzzing (tests/fuzz/fuzz_manifest.cpp): numbers were converted unchecked, so a
// generation of 1e42 was undefined behaviour (UBSan stopped there), 2^40 wrapped round to 0
// and a camera distance of 1e300 became infinity. Each is now a ProjectError naming the file.
TEST_CASE("a manifest's numbers must fit what they are read into") {
  const std::string mesh = R"("mesh": {"file": "mesh-1.off", "name": "x.off"})";
  auto manifest = [&](const std::string& fields) {
    std::string text = R"({"format": "animate3d_project", "version": 1, )";
    text.append(mesh).append(", ").append(fields).append("}");
    return text;
  };
  auto error_of = [](const std::string& text) {
    try {
      parse_project_manifest(text, "p.a3dproj/manifest.json");
    } catch (const ProjectError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  CHECK(error_of(manifest(R"("generation": 3)")) == "no error");
  CHECK(parse_project_manifest(manifest(R"("generation": 3)"), "m.json").generation == 3);
  for (const char* generation : {"1.5e42", "1099511627776", "-1e300", "2.5", "\"3\""}) {
    CAPTURE(generation);
    const std::string field = std::string("\"generation\": ").append(generation);
    const std::string error = error_of(manifest(field));
    CHECK(error.find("p.a3dproj/manifest.json: ") == 0);
    CHECK(error.find("generation must be a whole number") != std::string::npos);
  }
  const std::string camera =
      R"("generation": 1, "camera": {"target": [0, 0, 0], "yaw": 0, "pitch": 0, "distance": )";
  CHECK(error_of(manifest(camera + "2.5}")) == "no error");
  CHECK(error_of(manifest(camera + "1e300}")).find("distance must be a finite number") !=
        std::string::npos);
  const std::string render =
      R"("generation": 1, "render": {"width": 1280, "height": 720, "frame_rate": 24,
         "codec": "mpeg4", "quality": 80, "first_frame": 1, "skeleton": false, "method": "lbs",
         "last_frame": )";
  CHECK(error_of(manifest(render + "48}")) == "no error");
  CHECK(error_of(manifest(render + "4.8e10}")).find("last_frame must be a whole number") !=
        std::string::npos);
  CHECK(error_of("{\"format\": ").find("p.a3dproj/manifest.json: ") == 0);  // not JSON
  // The engine template: absent in older packages (none), one of the five names, else refused.
  CHECK_FALSE(parse_project_manifest(manifest(R"("generation": 1)"), "m.json").rig_template);
  CHECK(parse_project_manifest(manifest(R"("generation": 1, "template": "rigify")"), "m.json")
            .rig_template == RigTemplate::kRigify);
  CHECK(error_of(manifest(R"("generation": 1, "template": "maya")")).find("template must be") !=
        std::string::npos);
}

}  // namespace
TEST_CASE("a scene file's project keeps its format, and reads back from the package") {
  test::ScratchDir dir;
  const std::filesystem::path model = dir / "Wuson.ms3d";
  std::filesystem::copy_file(test::assimp_model("MS3D/Wuson.ms3d"), model);
  const Project project = project_from_mesh(model);
  save_project(dir / "wuson.a3dproj", project);
  bool kept_format = false;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "wuson.a3dproj"))
    kept_format |= entry.path().extension() == ".ms3d";
  CHECK(kept_format);
  const LoadedProject loaded = load_project(dir / "wuson.a3dproj");
  CHECK(loaded.problems.empty());
  CHECK(loaded.project.mesh_name == "Wuson.ms3d");
  CHECK(loaded.mesh.positions.size() == 11196);
  CHECK(loaded.mesh.triangles.size() == 3732);
}

// The files of `folder` by relative name, with their bytes.
std::map<std::string, std::string> files_in(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files[entry.path().lexically_relative(folder).generic_string()] = read_file(entry.path());
  return files;
}

TEST_CASE("a .gltf's external buffer and image go into the package; it opens without its folder") {
  test::ScratchDir dir;
  const std::filesystem::path source = dir / "source";
  std::filesystem::create_directories(source / "maps");
  // assimp's textured box, its image moved into a subfolder (the URI says so, %20 and all).
  const std::filesystem::path box = test::assimp_model("glTF2/BoxTextured-glTF");
  std::string gltf = read_file(box / "BoxTextured.gltf");
  const std::string uri = "\"CesiumLogoFlat.png\"";
  REQUIRE(gltf.find(uri) != std::string::npos);
  gltf.replace(gltf.find(uri), uri.size(), "\"maps/Cesium%20Logo.png\"");
  write_text(source / "BoxTextured.gltf", gltf);
  std::filesystem::copy_file(box / "BoxTextured0.bin", source / "BoxTextured0.bin");
  std::filesystem::copy_file(box / "CesiumLogoFlat.png", source / "maps" / "Cesium Logo.png");
  const std::map<std::string, std::string> original = files_in(source);

  MeshWarnings warnings;
  const Project project = project_from_mesh(source / "BoxTextured.gltf", &warnings);
  CHECK(warnings.empty());
  REQUIRE(project.mesh_side_files.size() == 2);
  CHECK(project.mesh_side_files[0].name == "BoxTextured0.bin");
  CHECK(project.mesh_side_files[1].name == "maps/Cesium Logo.png");
  const std::filesystem::path package = dir / "box.a3dproj";
  save_project(package, project);
  std::filesystem::remove_all(source);

  const LoadedProject loaded = load_project(package);
  CHECK(loaded.problems.empty());
  CHECK(loaded.mesh.triangles.size() == 12);  // read through the packaged buffer
  CHECK(loaded.project.mesh_bytes == original.at("BoxTextured.gltf"));
  REQUIRE(loaded.project.mesh_side_files.size() == 2);
  for (const ProjectSideFile& side : loaded.project.mesh_side_files)
    CHECK(side.bytes == original.at(side.name));
  // The package holds one folder with the mesh and its side files as the source had them.
  const std::string file =
      parse_project_manifest(read_file(package / "manifest.json"), package / "manifest.json")
          .mesh_file;
  CHECK(files_in((package / file).parent_path()) == original);
}

TEST_CASE("an OBJ's .mtl and texture go into the package; it opens with the texture's bytes") {
  test::ScratchDir dir;
  const std::filesystem::path source = dir / "source";
  std::filesystem::create_directories(source / "textures");
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "a texture's bytes";
  write_text(source / "quad.obj",
             "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl painted\nf 1/1 2/2 3/3 4/4\n");
  write_text(source / "quad.mtl", "newmtl painted\nKd 1 0.5 0.5\nmap_Kd textures\\paint.png\n");
  write_text(source / "textures" / "paint.png", png);
  const std::string obj_bytes = read_file(source / "quad.obj");

  const std::filesystem::path package = dir / "quad.a3dproj";
  save_project(package, project_from_mesh(source / "quad.obj"));
  const std::map<std::string, std::string> first_save = files_in(package);
  std::filesystem::remove_all(source);

  LoadedProject loaded = load_project(package);
  CHECK(loaded.problems.empty());
  CHECK(loaded.project.mesh_bytes == obj_bytes);  // the source file, byte for byte
  REQUIRE(loaded.look.textures.size() == 1);
  CHECK(loaded.look.textures[0].bytes == png);
  REQUIRE(loaded.look.materials.size() == 1);
  CHECK(loaded.look.materials[0].name == "painted");
  CHECK(loaded.look.materials[0].base_color_texture.texture == 0);
  CHECK(loaded.look.uvs.size() == 1);

  // Saved again unchanged, the mesh folder stays as it was; a changed texture makes a new
  // folder and the old one goes once the manifest names the new one.
  save_project(package, loaded.project);
  std::map<std::string, std::string> second_save = files_in(package);
  for (const auto& [name, bytes] : first_save)
    if (name.rfind("mesh-", 0) == 0) CHECK(second_save.at(name) == bytes);
  loaded.project.mesh_side_files[1].bytes += "changed";
  save_project(package, loaded.project);
  int mesh_folders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(package))
    mesh_folders += entry.is_directory() && entry.path().filename().string().rfind("mesh-", 0) == 0;
  CHECK(mesh_folders == 1);
  CHECK(load_project(package).look.textures.at(0).bytes == png + "changed");
}

TEST_CASE(
    "a missing side file is a warning; a manifest's side file outside the folder is refused") {
  test::ScratchDir dir;
  write_text(dir / "a.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  MeshWarnings warnings;
  const Project project = project_from_mesh(dir / "a.obj", &warnings);
  CHECK(project.mesh_side_files.empty());
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("'gone.mtl' is not beside the file") != std::string::npos);

  const std::string manifest =
      R"({"format": "animate3d_project", "version": 1, "generation": 1,
          "mesh": {"file": "mesh-1/a.obj", "name": "a.obj", "side_files": ["../../etc/passwd"]}})";
  CHECK_THROWS_AS(parse_project_manifest(manifest, "manifest.json"), ProjectError);
  const std::string escaping_mesh =
      R"({"format": "animate3d_project", "version": 1, "generation": 1,
          "mesh": {"file": "mesh-1/../../a.obj", "name": "a.obj"}})";
  CHECK_THROWS_AS(parse_project_manifest(escaping_mesh, "manifest.json"), ProjectError);
}

TEST_CASE("a package saved before OBJ kept its looks opens with its weights, in the file's order") {
  Fixture f;
  // eight.off as an OBJ with a texture seam on every face: read with its look it has more
  // vertices than the weights saved for the file's own order.
  MeshWarnings warnings;
  const RawMesh eight = read_raw_mesh(f.mesh_file, warnings);
  std::string obj;
  for (const glm::vec3& p : eight.positions)
    obj +=
        "v " + std::to_string(p.x) + ' ' + std::to_string(p.y) + ' ' + std::to_string(p.z) + '\n';
  obj += "vt 0 0\nvt 1 0\nvt 0 1\n";
  for (std::size_t t = 0; t < eight.triangles.size(); ++t) {
    const int uv = int(t % 3) + 1;
    obj += "f";
    for (int corner : eight.triangles[t]) {
      obj += ' ';
      obj += std::to_string(corner + 1);
      obj += '/';
      obj += std::to_string(uv);
    }
    obj += "\n";
  }
  Project old = project_number(f.base, f.rig, 1);
  old.mesh_name = "eight.obj";
  old.mesh_bytes = obj;
  save_project(f.dir / "old.a3dproj", old);
  const LoadedProject loaded = load_project(f.dir / "old.a3dproj");
  CHECK(number_of(loaded) == 1);  // weights and all
  CHECK(loaded.mesh.positions.size() == eight.positions.size());
  CHECK(loaded.look.empty());
  CHECK(loaded.problems.size() == 1);
}

}  // namespace a3d
