// `animate3d batch` run in the test's process: a broken file, a crash in our own code and a
// hang past --timeout each fail their asset alone; a second run skips what was done.
#include "animation/clip.h"
#include "app/cli/cli.h"
#include "app/document/batch.h"
#include "app/document/project.h"

#include "engine/file_io.h"
#include "tests/app/cli_run.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdlib>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace a3d {
namespace {

// Sets an environment variable for one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* before = std::getenv(name)) before_ = before;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (before_)
      ::setenv(name_, before_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> before_;
};

nlohmann::ordered_json read_json(const std::filesystem::path& file) {
  return nlohmann::ordered_json::parse(read_file(file));
}

const nlohmann::ordered_json& row_named(const nlohmann::ordered_json& summary,
                                        const std::string& name) {
  for (const auto& row : summary["assets"])
    if (row["name"] == name) return row;
  FAIL("no row " << name);
  return summary;
}

// `animate3d batch IN -o OUT` in a child process of its own, for a test to signal; its id.
pid_t fork_batch(const std::filesystem::path& in, const std::filesystem::path& out) {
  const pid_t batch = ::fork();
  REQUIRE(batch >= 0);
  if (batch == 0) {
    std::ostringstream ignored;
    ::_exit(std::get<int>(
        run_command_line({"batch", in.string(), "-o", out.string()}, ignored, ignored)));
  }
  return batch;
}

}  // namespace

TEST_CASE("a broken file, a crash and a hang fail three assets; the others are rigged") {
  test::ScratchDir dir;
  const auto in = dir / "in";
  std::filesystem::create_directories(in / "more");
  for (const char* mesh : {"eight.off", "femur.off", "knot.off"})
    std::filesystem::copy_file(test::test_mesh(mesh), in / mesh);
  std::filesystem::copy_file(test::test_mesh("eight.off"), in / "more" / "eight.off");
  std::filesystem::copy_file(test::test_data_dir() / "badinput" / "invalid.off",
                             in / "invalid.off");
  std::filesystem::copy_file(test::assimp_model("MS3D/Wuson.ms3d"), in / "more" / "wuson.ms3d");
  const auto out = dir / "out";
  const ScopedEnv fault("ANIMATE3D_TEST_FAULT", "crash:femur,hang:knot");
  const auto run = test::run(
      {"batch", in.string(), "-o", out.string(), "--jobs", "2", "--timeout", "30", "--json"});
  CHECK(run.exit_code() == kExitBadInput);
  const auto summary = read_json(out / "batch.json");
  CHECK(nlohmann::ordered_json::parse(run.out) == summary);
  CHECK(summary["counts"]["ok"] == 3);
  CHECK(summary["counts"]["failed"] == 3);
  CHECK(row_named(summary, "invalid")["error"].get<std::string>().find(
            "invalid.off:6: a face needs at least 3 corners") != std::string::npos);
  CHECK(row_named(summary, "femur")["error"] == "crashed: Segmentation fault (signal 11)");
  CHECK(row_named(summary, "knot")["error"] == "ran past --timeout 30 s and was stopped");
  // The two eights collide: each named with its path's hash; each rigged.
  int eights = 0;
  for (const auto& row : summary["assets"])
    if (row["name"].get<std::string>().starts_with("eight-")) {
      ++eights;
      CHECK(row["status"] == "ok");
      CHECK(row["joints"].get<int>() > 1);
    }
  CHECK(eights == 2);
  CHECK(row_named(summary, "wuson")["status"] == "ok");
  CHECK(std::filesystem::is_directory(out / "wuson" / "wuson.a3dproj"));
  const auto report = read_json(out / "wuson" / "report.json");
  CHECK(report["status"] == "ok");
  CHECK(report["input"]["size"] == std::filesystem::file_size(in / "more" / "wuson.ms3d"));
  CHECK(report["rig"]["counts"]["joints"] == row_named(summary, "wuson")["joints"]);
  const auto crashed = read_json(out / "femur" / "report.json");
  CHECK(crashed["status"] == "failed");
  CHECK(crashed["rig"].is_null());
  CHECK(read_file(out / "batch.csv")
            .starts_with("name,status,joints,roots,parts,plan,seconds,error\n"));
}

TEST_CASE("a second run skips what is done and redoes a changed input; shares merge") {
  test::ScratchDir dir;
  const auto in = dir / "in";
  std::filesystem::create_directories(in);
  for (const char* mesh : {"eight.off", "femur.off", "hand.off"})
    std::filesystem::copy_file(test::test_mesh(mesh), in / mesh);
  const auto out = dir / "out";
  REQUIRE(test::run({"batch", in.string(), "-o", out.string()}).exit_code() == kExitOk);
  const auto first = read_json(out / "batch.json");
  CHECK(first["counts"]["ok"] == 3);

  const auto again = test::run({"batch", in.string(), "-o", out.string()});
  CHECK(again.exit_code() == kExitOk);
  const auto second = read_json(out / "batch.json");
  CHECK(second["counts"]["skipped"] == 3);
  CHECK(batch_summaries_equal(first, second));

  // A changed input is rigged again.
  std::filesystem::copy_file(test::test_mesh("eight.off"), in / "hand.off",
                             std::filesystem::copy_options::overwrite_existing);
  REQUIRE(test::run({"batch", in.string(), "-o", out.string()}).exit_code() == kExitOk);
  const auto third = read_json(out / "batch.json");
  CHECK(row_named(third, "hand")["status"] == "ok");
  CHECK(row_named(third, "eight")["status"] == "skipped");
  CHECK(row_named(third, "hand")["joints"] == row_named(third, "eight")["joints"]);

  // The same batch as two tasks, merged, equals the batch run at once.
  const auto split = dir / "split";
  for (const char* task : {"0", "1"}) {
    const auto part =
        test::run({"batch", in.string(), "-o", split.string(), "--task", task, "--tasks", "2"});
    CHECK(part.exit_code() == kExitOk);
    CHECK_FALSE(std::filesystem::exists(split / "batch.json"));
  }
  CHECK(read_file(split / "assets.txt").find("femur\t1\t") != std::string::npos);
  CHECK(test::run({"batch", "--merge", split.string()}).exit_code() == kExitOk);
  CHECK(batch_summaries_equal(read_json(split / "batch.json"), third));
  // A task that never ran: its assets are failed, exit code 2.
  const auto half = dir / "half";
  REQUIRE(test::run({"batch", in.string(), "-o", half.string(), "--task", "0", "--tasks", "2"})
              .exit_code() == kExitOk);
  const auto merged = test::run({"batch", "--merge", half.string(), "--json"});
  CHECK(merged.exit_code() == kExitBadInput);
  CHECK(row_named(nlohmann::ordered_json::parse(merged.out), "femur")["error"] ==
        "no report: its task did not finish");
}

TEST_CASE("batch refuses a bad command line before it starts") {
  test::ScratchDir dir;
  const std::string mesh = test::test_mesh("eight.off").string();
  const std::string out = (dir / "out").string();
  CHECK(test::run({"batch", mesh}).exit_code() == kExitUsage);
  CHECK(test::run({"batch", mesh, "-o", out, "--task", "2", "--tasks", "2"}).exit_code() ==
        kExitUsage);
  CHECK(test::run({"batch", mesh, "-o", out, "--task", "1"}).exit_code() == kExitUsage);
  CHECK(test::run({"batch", mesh, "-o", out, "--export", "fbx"}).exit_code() == kExitUsage);
  CHECK(test::run({"batch", mesh, "-o", out, "--anim", "x.a3d"}).exit_code() == kExitUsage);
  const auto missing = test::run({"batch", (dir / "gone.off").string(), "-o", out});
  CHECK(missing.exit_code() == kExitBadInput);
  CHECK(missing.err.find("gone.off: no such file or folder") != std::string::npos);
  CHECK(test::run({"batch", "--merge", (dir / "nothing").string()}).exit_code() == kExitBadInput);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("killed with SIGKILL halfway and run again, a batch ends as one run at once would") {
  test::ScratchDir dir;
  const auto in = dir / "in";
  std::filesystem::create_directories(in);
  const std::vector<std::string> meshes = {"eight.off", "femur.off", "hand.off", "knot.off",
                                           "cow.off",   "dino.off",  "man.off"};
  for (const std::string& mesh : meshes)
    std::filesystem::copy_file(test::test_mesh(mesh), in / mesh);
  const auto whole = dir / "whole";
  REQUIRE(test::run({"batch", in.string(), "-o", whole.string()}).exit_code() == kExitOk);

  const auto out = dir / "out";
  const pid_t batch = fork_batch(in, out);
  // Killed once two assets are done, while the third is being rigged.
  const auto done = [&] {
    std::size_t reports = 0;
    for (const std::string& mesh : meshes)
      reports +=
          read_batch_report(out / std::filesystem::path(mesh).stem() / "report.json") ? 1 : 0;
    return reports;
  };
  int status = 0;
  pid_t ended = 0;
  while (done() < 2 && (ended = ::waitpid(batch, &status, WNOHANG)) == 0) ::poll(nullptr, 0, 5);
  REQUIRE(ended == 0);  // still running: the batch did not end on its own
  ::kill(batch, SIGKILL);
  ::waitpid(batch, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  CHECK(done() < meshes.size());
  CHECK_FALSE(std::filesystem::exists(out / "batch.json"));

  const auto resumed = test::run({"batch", in.string(), "-o", out.string()});
  CHECK(resumed.exit_code() == kExitOk);
  const auto summary = read_json(out / "batch.json");
  CHECK(summary["counts"]["skipped"].get<int>() >= 2);
  CHECK(batch_summaries_equal(summary, read_json(whole / "batch.json")));
  // Every package opens whole, and no temporary file is left.
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out))
    CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
  for (const std::string& mesh : meshes) {
    const std::string name = std::filesystem::path(mesh).stem().string();
    const LoadedProject project = load_project(out / name / (name + ".a3dproj"));
    CHECK(project.problems.empty());
    CHECK(project.project.skeleton.has_value());
  }
}

TEST_CASE(
    "each asset gets the glTF, the clip, the retargeted motion and the library's rig asked "
    "for") {
  test::ScratchDir dir;
  const std::string man = test::test_mesh("man.off").string();
  const std::string cow = test::test_mesh("cow.off").string();
  const std::string capture = (test::test_data_dir() / "motion" / "01_01.bvh").string();

  // --retarget with --export glb: the package and the glTF hold the motion.
  const auto moved = dir / "moved";
  REQUIRE(test::run({"batch", man, "-o", moved.string(), "--retarget", capture, "--export", "glb",
                     "--template", "mixamo"})
              .exit_code() == kExitOk);
  const LoadedProject retargeted = load_project(moved / "man" / "man.a3dproj");
  REQUIRE(retargeted.project.clips.size() == 1);
  CHECK(retargeted.project.clips[0].name == "01_01");
  CHECK(retargeted.project.rig_template == RigTemplate::kMixamo);
  CHECK(retargeted.project.skeleton->find("mixamorig:Hips") >= 0);
  const std::string glb = read_file(moved / "man" / "man.glb");
  CHECK(glb.starts_with("glTF"));
  CHECK(glb.find("mixamorig:Hips") != std::string::npos);
  const auto report = read_json(moved / "man" / "report.json");
  CHECK(report["outputs"] == nlohmann::ordered_json({"man.a3dproj", "man.glb"}));
  CHECK(report["rig"]["template"] == "mixamo");

  // --anim binds a clip by the labels' names.
  const auto rigged = dir / "rigged";
  REQUIRE(test::run({"rig", man, "--names", "labels", "--out", rigged.string()}).exit_code() ==
          kExitOk);
  const auto clip = dir / "walk.a3d";
  REQUIRE(test::run(
              {"retarget", capture, "--skel", (rigged / "man.skel").string(), "-o", clip.string()})
              .exit_code() == kExitOk);
  const auto animated = dir / "animated";
  REQUIRE(test::run(
              {"batch", man, "-o", animated.string(), "--anim", clip.string(), "--names", "labels"})
              .exit_code() == kExitOk);
  const LoadedProject with_clip = load_project(animated / "man" / "man.a3dproj");
  REQUIRE(with_clip.project.clips.size() == 1);
  std::vector<std::string> unknown;
  bind_clip(with_clip.project.clips[0].clip, *with_clip.project.skeleton, &unknown);
  CHECK(unknown.empty());
  CHECK(with_clip.project.clips[0].clip.tracks.size() > 10);

  // --library: the stored man is reused, the cow computed.
  const auto library = dir / "library.sqlite";
  REQUIRE(test::run({"library", "add", man, "--library", library.string()}).exit_code() == kExitOk);
  const auto matched = dir / "matched";
  REQUIRE(test::run({"batch", man, cow, "-o", matched.string(), "--library", library.string()})
              .exit_code() == kExitOk);
  CHECK(read_json(matched / "man" / "report.json")["rig"]["library"]["action"] == "reuse");
  CHECK(read_json(matched / "cow" / "report.json")["rig"]["library"]["action"] == "compute");
  const auto summary = read_json(matched / "batch.json");
  CHECK(row_named(summary, "man")["joints"].get<int>() > 10);
  CHECK(row_named(summary, "man")["plan"] == "biped");
  // With a template the counts are the conformed rig's.
  const auto conformed = dir / "conformed";
  REQUIRE(test::run({"batch", man, "-o", conformed.string(), "--library", library.string(),
                     "--template", "unreal"})
              .exit_code() == kExitOk);
  const auto unreal = read_json(conformed / "man" / "report.json")["rig"];
  CHECK(unreal["library"]["action"] == "reuse");
  const LoadedProject placed = load_project(conformed / "man" / "man.a3dproj");
  CHECK(unreal["counts"]["joints"] == placed.project.skeleton->joints.size());
  CHECK(unreal["joints"].size() == placed.project.skeleton->joints.size());
  CHECK(unreal["joints"][0]["label"].is_string());
  CHECK(placed.project.skeleton->find("pelvis") >= 0);
}

TEST_CASE("a resumed batch redoes an asset whose outputs are gone or newly asked for") {
  test::ScratchDir dir;
  const std::string eight = test::test_mesh("eight.off").string();
  const std::string femur = test::test_mesh("femur.off").string();
  const auto out = dir / "out";
  REQUIRE(test::run({"batch", eight, femur, "-o", out.string()}).exit_code() == kExitOk);
  std::filesystem::remove_all(out / "femur" / "femur.a3dproj");
  REQUIRE(test::run({"batch", eight, femur, "-o", out.string()}).exit_code() == kExitOk);
  auto summary = read_json(out / "batch.json");
  CHECK(row_named(summary, "eight")["status"] == "skipped");
  CHECK(row_named(summary, "femur")["status"] == "ok");
  CHECK(std::filesystem::is_directory(out / "femur" / "femur.a3dproj"));
  REQUIRE(test::run({"batch", eight, femur, "-o", out.string(), "--export", "glb"}).exit_code() ==
          kExitOk);
  summary = read_json(out / "batch.json");
  CHECK(summary["counts"]["ok"] == 2);
  CHECK(std::filesystem::is_regular_file(out / "eight" / "eight.glb"));
}

TEST_CASE("stopped by SIGTERM, a batch stops its children and exits 5; run again, it resumes") {
  test::ScratchDir dir;
  const auto in = dir / "in";
  std::filesystem::create_directories(in);
  for (const char* mesh : {"eight.off", "femur.off", "hand.off", "knot.off"})
    std::filesystem::copy_file(test::test_mesh(mesh), in / mesh);
  const auto out = dir / "out";
  // The second asset hangs, so the batch is surely still running when it is stopped.
  const ScopedEnv fault("ANIMATE3D_TEST_FAULT", "hang:femur");
  const pid_t batch = fork_batch(in, out);
  while (!read_batch_report(out / "eight" / "report.json")) ::poll(nullptr, 0, 5);
  ::poll(nullptr, 0, 200);  // femur's child started
  ::kill(batch, SIGTERM);
  int status = 0;
  ::waitpid(batch, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == kExitCancelled);
  CHECK_FALSE(std::filesystem::exists(out / "batch.json"));
  CHECK_FALSE(std::filesystem::exists(out / "femur" / "report.json"));

  ::unsetenv("ANIMATE3D_TEST_FAULT");
  const auto resumed = test::run({"batch", in.string(), "-o", out.string(), "--json"});
  CHECK(resumed.exit_code() == kExitOk);
  const auto summary = nlohmann::ordered_json::parse(resumed.out);
  CHECK(row_named(summary, "eight")["status"] == "skipped");
  CHECK(row_named(summary, "femur")["status"] == "ok");
  CHECK(summary["counts"]["ok"].get<int>() + summary["counts"]["skipped"].get<int>() == 4);
}

}  // namespace a3d
