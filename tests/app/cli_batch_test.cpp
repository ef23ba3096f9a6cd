// `animate3d batch` run in the test's process: a broken file, a crash in our own code and a
// hang past --timeout each fail their asset alone; a second run skips what was done.
#include "app/batch.h"
#include "app/cli.h"

#include "engine/file_io.h"
#include "tests/app/cli_run.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>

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
      {"batch", in.string(), "-o", out.string(), "--jobs", "2", "--timeout", "10", "--json"});
  CHECK(run.exit_code() == kExitBadInput);
  const auto summary = read_json(out / "batch.json");
  CHECK(nlohmann::ordered_json::parse(run.out) == summary);
  CHECK(summary["counts"]["ok"] == 3);
  CHECK(summary["counts"]["failed"] == 3);
  CHECK(row_named(summary, "invalid")["error"].get<std::string>().find(
            "invalid.off:6: a face needs at least 3 corners") != std::string::npos);
  CHECK(row_named(summary, "femur")["error"] == "crashed: Segmentation fault (signal 11)");
  CHECK(row_named(summary, "knot")["error"] == "ran past --timeout 10 s and was stopped");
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

}  // namespace a3d
