#include "app/document/batch_slurm.h"

#include "engine/error.h"
#include "engine/file_io.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace a3d {
namespace {

SlurmBatchPlan sample_plan() {
  SlurmBatchPlan plan;
  plan.animate3d = "/opt/animate3d/bin/animate3d";
  plan.batch_arguments = {"characters/", "-o", "out", "--export", "glb", "--timeout", "60"};
  plan.out_dir = "out";
  plan.working_dir = "/home/studio/project";
  plan.tasks = 4;
  return plan;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

ErrorKind kind_thrown(const SlurmBatchPlan& plan) {
  try {
    slurm_batch_files(plan);
  } catch (const Error& error) {
    return error.kind();
  }
  return ErrorKind::kInternal;
}

// A stand-in executable that writes its arguments, one a line, into `record`.
std::filesystem::path argument_recorder(const test::ScratchDir& dir,
                                        const std::filesystem::path& record) {
  const std::filesystem::path program = dir / "record-args";
  test::write_text(program, "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > '" +
                                record.string() + "'\n");
  std::filesystem::permissions(program, std::filesystem::perms::owner_all);
  return program;
}

int run_shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("the job array has one task per share and each runs its share of the same batch") {
  const SlurmBatchFiles files = slurm_batch_files(sample_plan());
  const std::vector<std::string> lines = lines_of(files.batch_sbatch);
  REQUIRE(!lines.empty());
  CHECK(lines.front() == "#!/bin/bash");
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --array=0-3\n"));
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --chdir=/home/studio/project\n"));
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --output=out/slurm-%A_%a.out\n"));
  CHECK(!contains(files.batch_sbatch, "--partition"));
  CHECK(!contains(files.batch_sbatch, "--cpus-per-task"));
  CHECK(lines.back() ==
        "exec /opt/animate3d/bin/animate3d batch characters/ -o out --export glb --timeout 60 "
        "--task \"$SLURM_ARRAY_TASK_ID\" --tasks 4");
  // sbatch reads directives only before the first command.
  bool commands_started = false;
  for (const std::string& line : lines) {
    if (line.rfind("#SBATCH", 0) == 0) CHECK_FALSE(commands_started);
    if (!line.empty() && line[0] != '#') commands_started = true;
  }
}

TEST_CASE("the summary job merges the reports of the same output folder") {
  SlurmBatchPlan plan = sample_plan();
  plan.partition = "render";
  const SlurmBatchFiles files = slurm_batch_files(plan);
  const std::vector<std::string> lines = lines_of(files.merge_sbatch);
  REQUIRE(!lines.empty());
  CHECK(lines.front() == "#!/bin/bash");
  CHECK(lines.back() == "exec /opt/animate3d/bin/animate3d batch --merge out");
  CHECK(contains(files.merge_sbatch, "\n#SBATCH --partition=render\n"));
  CHECK(contains(files.merge_sbatch, "\n#SBATCH --chdir=/home/studio/project\n"));
  CHECK(contains(files.merge_sbatch, "\n#SBATCH --output=out/slurm-merge-%j.out\n"));
  CHECK(!contains(files.merge_sbatch, "--array"));
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --partition=render\n"));
}

TEST_CASE("the array limit, the partition and the jobs per task reach the directives") {
  SlurmBatchPlan plan = sample_plan();
  plan.tasks = 16;
  plan.array_limit = 3;
  plan.partition = "gpu";
  plan.cpus_per_task = 2;
  const SlurmBatchFiles files = slurm_batch_files(plan);
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --array=0-15%3\n"));
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --partition=gpu\n"));
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --cpus-per-task=2\n"));
  CHECK(contains(files.batch_sbatch, "--tasks 16\n"));
  plan.tasks = 1;
  plan.array_limit.reset();
  CHECK(contains(slurm_batch_files(plan).batch_sbatch, "\n#SBATCH --array=0-0\n"));
}

TEST_CASE("a % in the output folder stays a % in Slurm's log file names") {
  SlurmBatchPlan plan = sample_plan();
  plan.out_dir = "runs/100%/";
  plan.batch_arguments = {"in", "-o", plan.out_dir};
  const SlurmBatchFiles files = slurm_batch_files(plan);
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --output=runs/100%%/slurm-%A_%a.out\n"));
  CHECK(contains(files.merge_sbatch, "\n#SBATCH --output=runs/100%%/slurm-merge-%j.out\n"));
  CHECK(contains(files.merge_sbatch, "batch --merge runs/100%/\n"));
}

TEST_CASE("a task runs the executable with exactly the arguments given, odd characters too") {
  test::ScratchDir dir;
  const std::filesystem::path record = dir / "args.txt";
  SlurmBatchPlan plan;
  plan.animate3d = argument_recorder(dir, record).string();
  plan.out_dir = "my out's folder";
  plan.batch_arguments = {"a b.obj",    "it's.off", "$HOME",  "`x`",   "-o",
                          plan.out_dir, "--names",  "labels", "*.glb", "back\\slash"};
  plan.working_dir = dir.path();
  plan.tasks = 3;
  const SlurmBatchFiles files = slurm_batch_files(plan);
  write_file_atomically(dir / "batch.sbatch", files.batch_sbatch);
  write_file_atomically(dir / "merge.sbatch", files.merge_sbatch);

  REQUIRE(run_shell("cd '" + dir.path().string() +
                    "' && SLURM_ARRAY_TASK_ID=2 bash batch.sbatch") == 0);
  std::vector<std::string> expected = {"batch"};
  expected.insert(expected.end(), plan.batch_arguments.begin(), plan.batch_arguments.end());
  for (const char* word : {"--task", "2", "--tasks", "3"}) expected.push_back(word);
  CHECK(lines_of(read_file(record)) == expected);

  REQUIRE(run_shell("cd '" + dir.path().string() + "' && bash merge.sbatch") == 0);
  CHECK(lines_of(read_file(record)) ==
        std::vector<std::string>{"batch", "--merge", "my out's folder"});
  CHECK(contains(files.batch_sbatch, "\n#SBATCH --output=\"my out's folder/slurm-%A_%a.out\"\n"));
}

TEST_CASE("the job file run outside Slurm says so instead of running a task") {
  test::ScratchDir dir;
  const std::filesystem::path record = dir / "args.txt";
  SlurmBatchPlan plan = sample_plan();
  plan.animate3d = argument_recorder(dir, record).string();
  write_file_atomically(dir / "batch.sbatch", slurm_batch_files(plan).batch_sbatch);
  const std::string log = (dir / "err.txt").string();
  CHECK(run_shell("env -u SLURM_ARRAY_TASK_ID bash '" + (dir / "batch.sbatch").string() + "' 2> '" +
                  log + "'") != 0);
  CHECK(contains(read_file(log), "submit it with sbatch"));
  CHECK(!std::filesystem::exists(record));
}

TEST_CASE("what cannot go into a job file is a usage error") {
  SlurmBatchPlan plan = sample_plan();
  plan.tasks = 0;
  CHECK(kind_thrown(plan) == ErrorKind::kUsage);
  plan = sample_plan();
  plan.array_limit = 0;
  CHECK(kind_thrown(plan) == ErrorKind::kUsage);
  plan = sample_plan();
  plan.batch_arguments.push_back("two\nlines.obj");
  CHECK(kind_thrown(plan) == ErrorKind::kUsage);
  plan = sample_plan();
  plan.out_dir = "say \"out\"";
  CHECK(kind_thrown(plan) == ErrorKind::kUsage);
  plan = sample_plan();
  plan.out_dir = "back\\slash";
  CHECK(kind_thrown(plan) == ErrorKind::kUsage);
  plan = sample_plan();
  plan.animate3d.clear();
  CHECK(kind_thrown(plan) == ErrorKind::kUsage);
}

TEST_CASE("the tasks' arguments leave out what only --slurm takes, and --json") {
  const std::vector<std::string> given = {
      "in/",         "--slurm",     "-o",       "out",   "--tasks",       "4",
      "--partition", "batch",       "--jobs",   "2",     "--array-limit", "2",
      "--submit",    "--animate3d", "/bin/a3d", "--json"};
  CHECK(slurm_task_arguments(given) == std::vector<std::string>{"in/", "-o", "out", "--jobs", "2"});
}

TEST_CASE("shell quoting leaves plain words alone") {
  CHECK(shell_quoted("out/a-b_c.obj") == "out/a-b_c.obj");
  CHECK(shell_quoted("a b") == "'a b'");
  CHECK(shell_quoted("it's") == "'it'\\''s'");
  CHECK(shell_quoted("") == "''");
}

TEST_CASE("sbatch's parsable answer gives the job id, and no id is an error naming the file") {
  CHECK(parse_sbatch_job_id("1234\n", "batch.sbatch") == "1234");
  CHECK(parse_sbatch_job_id("77;cluster\n", "batch.sbatch") == "77");
  try {
    parse_sbatch_job_id("Submitted batch job\n", "out/batch.sbatch");
    FAIL("no error");
  } catch (const Error& error) {
    CHECK(error.kind() == ErrorKind::kCannotWrite);
    CHECK(contains(error.what(), "out/batch.sbatch"));
  }
}

TEST_CASE("submitting chains the summary after the array and gives both ids") {
  test::ScratchDir dir;
  const std::filesystem::path calls = dir / "calls.txt";
  const std::filesystem::path sbatch = dir / "sbatch";
  // Numbers its jobs from 41 and writes each call's arguments on a line.
  test::write_text(sbatch, "#!/bin/sh\necho \"$*\" >> '" + calls.string() + "'\nn=$(wc -l < '" +
                               calls.string() + "')\necho \"$((40 + n));cluster\"\n");
  std::filesystem::permissions(sbatch, std::filesystem::perms::owner_all);
  const SlurmSubmission submission =
      submit_slurm_batch(dir / "batch.sbatch", dir / "merge.sbatch", sbatch.string());
  CHECK(submission.array_job == "41");
  CHECK(submission.merge_job == "42");
  CHECK(lines_of(read_file(calls)) ==
        std::vector<std::string>{
            "--parsable " + (dir / "batch.sbatch").string(),
            "--parsable --dependency=afterany:41 " + (dir / "merge.sbatch").string()});
}

TEST_CASE("a refused submission is an error with sbatch's own message") {
  test::ScratchDir dir;
  const std::filesystem::path sbatch = dir / "sbatch";
  test::write_text(sbatch,
                   "#!/bin/sh\necho 'sbatch: error: Batch job submission failed: Invalid "
                   "partition name specified' >&2\nexit 1\n");
  std::filesystem::permissions(sbatch, std::filesystem::perms::owner_all);
  try {
    submit_slurm_batch(dir / "batch.sbatch", dir / "merge.sbatch", sbatch.string());
    FAIL("no error");
  } catch (const Error& error) {
    CHECK(error.kind() == ErrorKind::kCannotWrite);
    CHECK(contains(error.what(), "batch.sbatch"));
    CHECK(contains(error.what(), "Invalid partition name specified"));
  }

  // The array went in, the summary did not: the message tells how to submit it by hand.
  test::write_text(sbatch,
                   "#!/bin/sh\ncase \"$*\" in *dependency*) echo 'sbatch: error: no' >&2; exit "
                   "1;; esac\necho 9\n");
  try {
    submit_slurm_batch(dir / "batch.sbatch", dir / "merge.sbatch", sbatch.string());
    FAIL("no error");
  } catch (const Error& error) {
    CHECK(contains(error.what(), "merge.sbatch"));
    CHECK(contains(error.what(), "--dependency=afterany:9"));
  }

  try {
    submit_slurm_batch(dir / "batch.sbatch", dir / "merge.sbatch",
                       (dir / "no-such-sbatch").string());
    FAIL("no error");
  } catch (const Error& error) {
    CHECK(error.kind() == ErrorKind::kCannotWrite);
    CHECK(contains(error.what(), "cannot run"));
    CHECK(contains(error.what(), "no-such-sbatch"));
  }
}

}  // namespace a3d
