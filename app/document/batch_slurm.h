// `animate3d batch ... --slurm --tasks N`: the batch as a Slurm job array and its summary job.
//
// OUTDIR/batch.sbatch is a job array of N tasks; task K runs `animate3d batch` on the same
// inputs and options with `--task K --tasks N`, its share of the assets. OUTDIR/merge.sbatch
// runs `animate3d batch --merge OUTDIR`, which builds batch.json and batch.csv from the
// reports the tasks left; `--submit` chains it after the array with --dependency=afterany, so
// it runs however the tasks ended. The files name the executable, the inputs, options and
// OUTDIR as given, and the folder they were given in (the jobs start there, so relative paths
// mean what they meant to the user); nothing else of this machine.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// What the two job files are made from.
struct SlurmBatchPlan {
  // The executable the jobs run: this one's absolute path, or what --animate3d gave (a name
  // on the nodes' PATH is fine).
  std::string animate3d;
  // The batch command's arguments as given (inputs, -o OUTDIR and the options), without those
  // of --slurm itself nor --tasks (slurm_task_arguments).
  std::vector<std::string> batch_arguments;
  std::string out_dir;                // -o as given
  std::filesystem::path working_dir;  // where the command was given (absolute)
  int tasks = 1;                      // the array's size, N
  std::optional<int> array_limit;     // at most this many tasks at once (`%M`); none: no limit
  std::string partition;              // empty: the cluster's default
  int cpus_per_task = 1;              // `--jobs`: the assets each task rigs side by side
};

struct SlurmBatchFiles {
  std::string batch_sbatch;  // OUTDIR/batch.sbatch
  std::string merge_sbatch;  // OUTDIR/merge.sbatch
};

// The two files' text. Throws a usage Error where the plan cannot be written as a job file:
// fewer than one task, an array limit under one, a newline in a path or argument, an empty
// executable or OUTDIR, a backslash in OUTDIR (Slurm's log names read it as "no substitutions")
// and a double quote in a value on an #SBATCH line (the working folder, OUTDIR, the partition).
SlurmBatchFiles slurm_batch_files(const SlurmBatchPlan& plan);

// `word` as one word of a POSIX shell command line: unchanged when it holds only characters
// no shell treats specially, else in single quotes.
std::string shell_quoted(std::string_view word);

// The batch's arguments (those after `batch`) without the options only --slurm takes
// (--slurm, --submit, --partition P, --array-limit M, --animate3d PATH), without --tasks N,
// which each task gets again with its --task, and without --json, which asks this command for
// its answer as JSON (the tasks' logs stay text).
std::vector<std::string> slurm_task_arguments(const std::vector<std::string>& batch_arguments);

// The job id in what `sbatch --parsable` prints ("ID" or "ID;CLUSTER" on one line). Throws
// an Error of kind kCannotWrite naming `what_was_submitted` where there is none.
std::string parse_sbatch_job_id(std::string_view output, const std::string& what_was_submitted);

struct SlurmSubmission {
  std::string array_job;  // the job array's id
  std::string merge_job;  // the summary job's id
};

// Submits batch.sbatch, then merge.sbatch with --dependency=afterany:ARRAY, through `sbatch`
// (a program name looked up on PATH, or a path). A submission sbatch refuses, or an sbatch
// that cannot be run, throws an Error of kind kCannotWrite with sbatch's own message; where
// the array went in but the summary did not, the message names the array's id.
SlurmSubmission submit_slurm_batch(const std::filesystem::path& batch_sbatch,
                                   const std::filesystem::path& merge_sbatch,
                                   const std::string& sbatch = "sbatch");

}  // namespace a3d
