// A project's several clips on the command line: project new --anim A --anim B, anim list,
// anim extract, export (one glTF animation per clip), and retarget that never writes over a
// clip with keys unless told.
#include "animation/clip_io.h"
#include "app/cli/cli.h"
#include "engine/file_io.h"

#include "tests/app/cli_run.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <sstream>

namespace a3d {
namespace {

using test::run;
using test::Run;

std::string asset(const std::string& name) {
  return (test::source_dir() / "assets" / name).string();
}

// The elephant with its walk three times over: as it ships, under another name, and again.
struct ClipsProject {
  test::ScratchDir dir;
  std::string package = (dir / "elephant.a3dproj").string();
  std::string walk = (dir / "walk.a3d").string();
  ClipsProject() {
    // Another clip: the walk's keys only every few frames, as a different file.
    REQUIRE(run({"anim", "reduce", asset("elephant.a3d"), "--tolerance", "0.05", "-o", walk})
                .exit_code() == kExitOk);
    const Run made = run({"project", "new", asset("elephant.off"), "--skel", asset("elephant.skel"),
                          "--weights", asset("elephant.weights"), "--anim", asset("elephant.a3d"),
                          "--anim", walk, "--anim", asset("elephant.a3d"), "-o", package});
    REQUIRE(made.exit_code() == kExitOk);
    CHECK(made.out.find("3 clips") != std::string::npos);
  }
  nlohmann::json list() const {
    const Run listed = run({"anim", "list", package, "--json"});
    REQUIRE(listed.exit_code() == kExitOk);
    return nlohmann::json::parse(listed.out);
  }
};

std::vector<std::string> names_of(const nlohmann::json& list) {
  std::vector<std::string> names;
  for (const auto& clip : list.at("clips")) names.push_back(clip.at("name").get<std::string>());
  return names;
}

// The JSON chunk of a .glb.
nlohmann::json glb_json(const std::filesystem::path& file) {
  const std::string bytes = read_file(file);
  REQUIRE(bytes.size() > 20);
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return nlohmann::json::parse(bytes.substr(20, length));
}

}  // namespace

TEST_CASE_FIXTURE(ClipsProject, "project new takes several clips, named after their files") {
  const nlohmann::json doc = list();
  CHECK(names_of(doc) == std::vector<std::string>{"elephant", "walk", "elephant 2"});
  for (const auto& clip : doc.at("clips")) {
    // Exactly these keys.
    CHECK(clip.size() == 3);
    CHECK(clip.at("frames") == 48);
    CHECK(clip.at("rate").get<double>() == 24.0);
  }
  const Run text = run({"anim", "list", package});
  REQUIRE(text.exit_code() == kExitOk);
  CHECK(text.out.find("3 clips") != std::string::npos);
  CHECK(text.out.find("  walk: 48 frames at 24 fps") != std::string::npos);
}

TEST_CASE_FIXTURE(ClipsProject,
                  "anim extract writes one clip out as it is; an unknown one lists "
                  "the names") {
  const std::string out = (dir / "out.a3d").string();
  const Run extracted = run({"anim", "extract", package, "--clip", "walk", "-o", out});
  REQUIRE(extracted.exit_code() == kExitOk);
  CHECK(format_clip(read_clip(out), ClipFileKind::kKeyFrames) ==
        format_clip(read_clip(walk), ClipFileKind::kKeyFrames));
  const Run unknown = run({"anim", "extract", package, "--clip", "run", "-o", out});
  CHECK(unknown.exit_code() == kExitBadInput);
  CHECK(unknown.err.find("elephant.a3dproj: no clip 'run'") != std::string::npos);
  CHECK(unknown.err.find("'elephant', 'walk', 'elephant 2'") != std::string::npos);
  CHECK(format_clip(read_clip(out), ClipFileKind::kKeyFrames) ==
        format_clip(read_clip(walk), ClipFileKind::kKeyFrames));  // left as it was
  CHECK(run({"anim", "extract", package, "-o", out}).exit_code() == kExitUsage);
  CHECK(run({"anim", "extract", package, "--clip", "walk"}).exit_code() == kExitUsage);
  CHECK(run({"anim", "list", walk}).exit_code() == kExitUsage);
  CHECK(run({"anim", "list", (dir / "none.a3dproj").string()}).exit_code() == kExitBadInput);
}

TEST_CASE_FIXTURE(ClipsProject, "export writes every clip of a project as a glTF animation") {
  const std::filesystem::path glb = dir / "elephant.glb";
  const Run exported = run({"export", package, "-o", glb.string()});
  REQUIRE(exported.exit_code() == kExitOk);
  const nlohmann::json gltf = glb_json(glb);
  REQUIRE(gltf.at("animations").size() == 3);
  std::vector<std::string> names;
  for (const auto& animation : gltf.at("animations"))
    names.push_back(animation.at("name").get<std::string>());
  CHECK(names == std::vector<std::string>{"elephant", "walk", "elephant 2"});
}

TEST_CASE_FIXTURE(ClipsProject, "retarget never writes over a clip with keys unless told") {
  // A capture of the elephant's own walk: the same body plan, nothing to force.
  const std::string bvh = (dir / "trot.bvh").string();
  REQUIRE(run({"anim", "export-bvh", asset("elephant.a3d"), "--skel", asset("elephant.skel"), "-o",
               bvh})
              .exit_code() == kExitOk);
  const std::string skel = asset("elephant.skel");

  // Into a clip file: an existing one is refused, and left as it was.
  const std::string before = read_file(walk);
  const Run refused = run({"retarget", bvh, "--skel", skel, "-o", walk});
  CHECK(refused.exit_code() == kExitCannotWrite);
  CHECK(refused.err.find("walk.a3d exists; not written over") != std::string::npos);
  CHECK(refused.err.find("--force") != std::string::npos);
  CHECK(read_file(walk) == before);
  CHECK(run({"retarget", bvh, "--skel", skel, "-o", walk, "--force"}).exit_code() == kExitOk);
  CHECK(read_file(walk) != before);
  CHECK(run({"retarget", bvh, "--skel", skel, "-o", walk, "--as-new-clip", "x"}).exit_code() ==
        kExitUsage);

  // Into the project: a new clip named after the file, with the project's own skeleton.
  const Run added = run({"retarget", bvh, "-o", package});
  REQUIRE(added.exit_code() == kExitOk);
  CHECK(added.out.find("clip 'trot' added") != std::string::npos);
  CHECK(names_of(list()) == std::vector<std::string>{"elephant", "walk", "elephant 2", "trot"});
  // Again: 'trot' has keys now.
  const Run again = run({"retarget", bvh, "-o", package});
  CHECK(again.exit_code() == kExitCannotWrite);
  CHECK(again.err.find("the clip 'trot' has") != std::string::npos);
  CHECK(again.err.find("--as-new-clip NAME") != std::string::npos);
  CHECK(names_of(list()).size() == 4);
  // Beside it under a new name; a name the project has is refused even with --force.
  CHECK(run({"retarget", bvh, "-o", package, "--as-new-clip", "trot 2"}).exit_code() == kExitOk);
  CHECK(run({"retarget", bvh, "-o", package, "--as-new-clip", "walk", "--force"}).exit_code() ==
        kExitCannotWrite);
  CHECK(names_of(list()) ==
        std::vector<std::string>{"elephant", "walk", "elephant 2", "trot", "trot 2"});
  // Told to, it replaces the clip in place.
  const Run replaced = run({"retarget", bvh, "-o", package, "--force"});
  REQUIRE(replaced.exit_code() == kExitOk);
  CHECK(replaced.out.find("clip 'trot' replaced") != std::string::npos);
  CHECK(names_of(list()).size() == 5);
}

}  // namespace a3d
