// `animate3d batch --slurm` run in the test's process: the job files written from the inputs
// found now, the usage errors, and the submission (sbatch stood in for by a script on PATH).
#include "app/cli/cli.h"
#include "app/document/batch.h"

#include "engine/file_io.h"
#include "tests/app/cli_run.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <optional>

namespace a3d {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Two small characters of CGAL's in a folder, one of them in a subfolder.
void two_characters(const test::ScratchDir& dir) {
  std::filesystem::create_directories(dir / "in" / "more");
  std::filesystem::copy_file(test::test_mesh("eight.off"), dir / "in" / "eight.off");
  std::filesystem::copy_file(test::test_mesh("hand.off"), dir / "in" / "more" / "hand.off");
}

// PATH with `dir` first, for one test.
class PathFirst {
 public:
  explicit PathFirst(const std::filesystem::path& dir) {
    if (const char* path = std::getenv("PATH")) before_ = path;
    ::setenv("PATH", (dir.string() + ":" + before_.value_or("/usr/bin:/bin")).c_str(), 1);
  }
  ~PathFirst() {
    if (before_) {
      ::setenv("PATH", before_->c_str(), 1);
    } else {
      ::unsetenv("PATH");
    }
  }
  PathFirst(const PathFirst&) = delete;
  PathFirst& operator=(const PathFirst&) = delete;

 private:
  std::optional<std::string> before_;
};

}  // namespace

TEST_CASE("batch --slurm writes the job files and the asset list and rigs nothing here") {
  test::ScratchDir dir;
  two_characters(dir);
  const std::filesystem::path out = dir / "out";
  const test::Run run = test::run({"batch", (dir / "in").string(), "-o", out.string(), "--slurm",
                                   "--tasks", "3", "--export", "glb"});
  REQUIRE(run.exit_code() == kExitOk);
  CHECK(contains(run.out, "2 assets in 3 tasks"));
  CHECK(contains(run.err, "tasks 2 to 2 have nothing to do"));
  const std::string batch = read_file(out / "batch.sbatch");
  const std::string merge = read_file(out / "merge.sbatch");
  CHECK(contains(batch, "\n#SBATCH --array=0-2\n"));
  // The running executable by its absolute path, the inputs and options as given.
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  CHECK(contains(batch, "\nexec " + self.string() + " batch " + (dir / "in").string() + " -o " +
                            out.string() +
                            " --export glb --task \"$SLURM_ARRAY_TASK_ID\" --tasks 3\n"));
  CHECK(contains(merge, "\nexec " + self.string() + " batch --merge " + out.string() + "\n"));
  const std::vector<BatchAsset> assets =
      parse_assets_list(read_file(out / "assets.txt"), out / "assets.txt");
  REQUIRE(assets.size() == 2);
  CHECK(assets[0].name == "eight");
  CHECK(assets[1].name == "hand");
  CHECK(!std::filesystem::exists(out / "eight"));
  CHECK(!std::filesystem::exists(out / "batch.json"));
}

TEST_CASE("batch --slurm takes the executable, the partition and the limit it is given") {
  test::ScratchDir dir;
  two_characters(dir);
  const std::filesystem::path out = dir / "out";
  const test::Run run = test::run({"batch", (dir / "in").string(), "-o", out.string(), "--slurm",
                                   "--tasks", "2", "--animate3d", "animate3d", "--partition",
                                   "farm", "--array-limit", "1", "--jobs", "2"});
  REQUIRE(run.exit_code() == kExitOk);
  const std::string batch = read_file(out / "batch.sbatch");
  CHECK(contains(batch, "\n#SBATCH --array=0-1%1\n"));
  CHECK(contains(batch, "\n#SBATCH --partition=farm\n"));
  CHECK(contains(batch, "\n#SBATCH --cpus-per-task=2\n"));
  CHECK(contains(batch, "\nexec animate3d batch "));
  CHECK(contains(batch, " --jobs 2 --task "));
  CHECK(!contains(batch, "--array-limit"));
  CHECK(!contains(batch, "--slurm"));
  CHECK(contains(read_file(out / "merge.sbatch"), "\nexec animate3d batch --merge "));
}

TEST_CASE("what --slurm cannot do is a usage error, and a missing input is found before any job") {
  test::ScratchDir dir;
  two_characters(dir);
  const std::string in = (dir / "in").string();
  const std::string out = (dir / "out").string();
  CHECK(test::run({"batch", in, "-o", out, "--slurm"}).exit_code() == kExitUsage);
  CHECK(test::run({"batch", in, "-o", out, "--slurm", "--task", "0", "--tasks", "2"}).exit_code() ==
        kExitUsage);
  CHECK(test::run({"batch", in, "-o", out, "--submit"}).exit_code() == kExitUsage);
  CHECK(test::run({"batch", in, "-o", out, "--tasks", "2", "--partition", "p"}).exit_code() ==
        kExitUsage);
  CHECK(test::run({"batch", in, "-o", out, "--slurm", "--tasks", "0"}).exit_code() == kExitUsage);
  CHECK(test::run({"batch", in, "-o", out, "--slurm", "--tasks", "2", "--array-limit", "0"})
            .exit_code() == kExitUsage);
  CHECK(test::run({"batch", "--merge", out, "--slurm", "--tasks", "2"}).exit_code() == kExitUsage);
  CHECK(!std::filesystem::exists(dir / "out"));

  const test::Run missing =
      test::run({"batch", (dir / "no-such.off").string(), "-o", out, "--slurm", "--tasks", "2"});
  CHECK(missing.exit_code() == kExitBadInput);
  CHECK(contains(missing.err, "no-such.off"));
  CHECK(!std::filesystem::exists(dir / "out" / "batch.sbatch"));
}

TEST_CASE("batch --slurm --submit submits the array, then the summary after it") {
  test::ScratchDir dir;
  two_characters(dir);
  std::filesystem::create_directories(dir / "bin");
  const std::filesystem::path calls = dir / "calls.txt";
  test::write_text(dir / "bin" / "sbatch", "#!/bin/sh\necho \"$*\" >> '" + calls.string() +
                                               "'\nn=$(wc -l < '" + calls.string() +
                                               "')\necho \"$((700 + n))\"\n");
  std::filesystem::permissions(dir / "bin" / "sbatch", std::filesystem::perms::owner_all);
  const PathFirst path(dir / "bin");
  const std::filesystem::path out = dir / "out";

  const test::Run run = test::run({"batch", (dir / "in").string(), "-o", out.string(), "--slurm",
                                   "--tasks", "2", "--submit", "--json"});
  REQUIRE(run.exit_code() == kExitOk);
  const nlohmann::json answer = nlohmann::json::parse(run.out);
  CHECK(answer["array_job"] == "701");
  CHECK(answer["merge_job"] == "702");
  CHECK(answer["assets"] == 2);
  CHECK(answer["tasks"] == 2);
  const std::string recorded = read_file(calls);
  CHECK(contains(recorded, "--parsable " + (out / "batch.sbatch").string() + "\n"));
  CHECK(contains(recorded,
                 "--parsable --dependency=afterany:701 " + (out / "merge.sbatch").string()));

  const test::Run plain = test::run(
      {"batch", (dir / "in").string(), "-o", out.string(), "--slurm", "--tasks", "2", "--submit"});
  REQUIRE(plain.exit_code() == kExitOk);
  CHECK(contains(plain.out, "submitted job array 703 and summary job 704"));
}

TEST_CASE("a submission sbatch refuses exits 3 with sbatch's reason") {
  test::ScratchDir dir;
  two_characters(dir);
  std::filesystem::create_directories(dir / "bin");
  test::write_text(dir / "bin" / "sbatch",
                   "#!/bin/sh\necho 'sbatch: error: invalid partition specified: farm' >&2\n"
                   "exit 1\n");
  std::filesystem::permissions(dir / "bin" / "sbatch", std::filesystem::perms::owner_all);
  const PathFirst path(dir / "bin");
  const test::Run run = test::run({"batch", (dir / "in").string(), "-o", (dir / "out").string(),
                                   "--slurm", "--tasks", "2", "--partition", "farm", "--submit"});
  CHECK(run.exit_code() == kExitCannotWrite);
  CHECK(contains(run.err, "batch.sbatch"));
  CHECK(contains(run.err, "invalid partition specified: farm"));
  // The files stay, for a submission by hand.
  CHECK(std::filesystem::exists(dir / "out" / "batch.sbatch"));
}

}  // namespace a3d
