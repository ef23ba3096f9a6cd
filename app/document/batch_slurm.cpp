#include "app/document/batch_slurm.h"

#include "engine/error.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace a3d {
namespace {

Error usage(const std::string& what) {
  return Error(ErrorKind::kUsage, what);
}

void refuse_newline(std::string_view text, const char* what) {
  if (text.find('\n') != std::string_view::npos || text.find('\r') != std::string_view::npos) {
    std::string message = "batch --slurm: ";
    message.append(what).append(" holds a line break, which a Slurm job file cannot carry: ");
    message.append(text);
    throw usage(message);
  }
}

// A value on an `#SBATCH` line: sbatch splits those lines at blanks and takes double quotes
// around a value that has them.
std::string sbatch_value(std::string_view value) {
  if (value.find_first_of(" \t\"'") == std::string_view::npos) return std::string(value);
  if (value.find('"') != std::string_view::npos) {
    std::string message = "batch --slurm: a double quote cannot stand in an #SBATCH value: ";
    message.append(value);
    throw usage(message);
  }
  std::string quoted = "\"";
  quoted.append(value).append("\"");
  return quoted;
}

// A path in a Slurm file name pattern, where % starts a substitution (%A, %a, %j) and %%
// stands for one %.
std::string literal_in_pattern(std::string_view path) {
  std::string literal;
  for (const char c : path) {
    if (c == '%') literal.push_back('%');
    literal.push_back(c);
  }
  return literal;
}

// OUTDIR/NAME in a file name pattern, with OUTDIR as given.
std::string out_dir_pattern(const std::string& out_dir, std::string_view name) {
  std::string pattern = literal_in_pattern(out_dir);
  if (!pattern.empty() && pattern.back() != '/') pattern.push_back('/');
  pattern.append(name);
  return pattern;
}

// OUTDIR/NAME as a path, with OUTDIR as given.
std::string out_dir_file(const std::string& out_dir, std::string_view name) {
  std::string file = out_dir;
  if (file.back() != '/') file.push_back('/');
  file.append(name);
  return file;
}

// The #SBATCH lines both jobs share.
void common_directives(const SlurmBatchPlan& plan, std::string& text) {
  if (!plan.partition.empty()) {
    text.append("#SBATCH --partition=").append(sbatch_value(plan.partition)).append("\n");
  }
  text.append("#SBATCH --chdir=").append(sbatch_value(plan.working_dir.string())).append("\n");
}

void check_plan(const SlurmBatchPlan& plan) {
  if (plan.tasks < 1) {
    throw usage("batch --slurm: --tasks must be 1 or more, not " + std::to_string(plan.tasks));
  }
  if (plan.array_limit && *plan.array_limit < 1) {
    throw usage("batch --slurm: --array-limit must be 1 or more, not " +
                std::to_string(*plan.array_limit));
  }
  if (plan.cpus_per_task < 1) throw usage("batch --slurm: --jobs must be 1 or more");
  if (plan.animate3d.empty()) throw usage("batch --slurm: no executable for the jobs to run");
  if (plan.out_dir.empty()) throw usage("batch --slurm: no output folder (-o OUTDIR)");
  if (!plan.working_dir.is_absolute()) {
    throw Error(ErrorKind::kInternal,
                "batch --slurm: the working folder is not absolute: " + plan.working_dir.string());
  }
  refuse_newline(plan.animate3d, "the executable's path");
  refuse_newline(plan.out_dir, "the output folder");
  if (plan.out_dir.find('\\') != std::string::npos) {
    // In a log file's name Slurm reads a backslash as "no substitutions", so the tasks' logs
    // would all be one file.
    throw usage("batch --slurm: the output folder's name cannot hold a backslash: " + plan.out_dir);
  }
  refuse_newline(plan.working_dir.string(), "the working folder");
  refuse_newline(plan.partition, "the partition");
  for (const std::string& argument : plan.batch_arguments) refuse_newline(argument, "an argument");
}

struct ProcessOutput {
  int status = 0;  // as waitpid gives it
  std::string out, err;
};

// Runs `argv` with stdin from /dev/null and gives back what it printed on each stream.
ProcessOutput run_process(const std::vector<std::string>& argv) {
  int out_pipe[2];
  int err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) {
    throw Error(ErrorKind::kInternal, std::string("cannot make a pipe: ") + std::strerror(errno));
  }
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    const int saved = errno;
    close(out_pipe[0]);
    close(out_pipe[1]);
    throw Error(ErrorKind::kInternal, std::string("cannot make a pipe: ") + std::strerror(saved));
  }
  std::vector<char*> pointers;
  for (const std::string& word : argv) pointers.push_back(const_cast<char*>(word.c_str()));
  pointers.push_back(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    const int saved = errno;
    for (const int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    throw Error(ErrorKind::kInternal, std::string("cannot fork: ") + std::strerror(saved));
  }
  if (child == 0) {
    // Only async-signal-safe calls from here on: the parent may have threads.
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, STDIN_FILENO);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    execvp(pointers[0], pointers.data());
    const char* reason = strerror(errno);
    const char prefix[] = "cannot run ";
    (void)!write(STDERR_FILENO, prefix, sizeof prefix - 1);
    (void)!write(STDERR_FILENO, pointers[0], strlen(pointers[0]));
    (void)!write(STDERR_FILENO, ": ", 2);
    (void)!write(STDERR_FILENO, reason, strlen(reason));
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  ProcessOutput output;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* targets[2] = {&output.out, &output.err};
  int open_streams = 2;
  while (open_streams > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buffer[4096];
      const ssize_t count = read(fds[i].fd, buffer, sizeof buffer);
      if (count > 0) {
        targets[i]->append(buffer, static_cast<std::size_t>(count));
      } else if (count == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_streams;
      }
    }
  }
  for (const pollfd& fd : fds) {
    if (fd.fd >= 0) close(fd.fd);
  }
  while (waitpid(child, &output.status, 0) < 0 && errno == EINTR) {
  }
  return output;
}

std::string trimmed(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(first, last - first + 1));
}

// Runs `sbatch --parsable [extra] FILE` and gives back the job id.
std::string sbatch_job(const std::string& sbatch, const std::vector<std::string>& extra,
                       const std::filesystem::path& file, const std::string& what) {
  std::vector<std::string> argv = {sbatch, "--parsable"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back(file.string());
  const ProcessOutput output = run_process(argv);
  if (!WIFEXITED(output.status) || WEXITSTATUS(output.status) != 0) {
    std::string message = "cannot submit " + what + ": ";
    const std::string said = trimmed(output.err.empty() ? output.out : output.err);
    if (!said.empty()) {
      message.append(said);
    } else if (WIFSIGNALED(output.status)) {
      message.append(sbatch).append(" was killed by signal ");
      message.append(std::to_string(WTERMSIG(output.status)));
    } else {
      message.append(sbatch).append(" exited with code ");
      message.append(std::to_string(WEXITSTATUS(output.status)));
    }
    throw Error(ErrorKind::kCannotWrite, message);
  }
  return parse_sbatch_job_id(output.out, what);
}

}  // namespace

std::string shell_quoted(std::string_view word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_-./=:,+@%") == std::string_view::npos;
  if (plain) return std::string(word);
  std::string quoted = "'";
  for (const char c : word) {
    if (c == '\'') {
      quoted.append("'\\''");
    } else {
      quoted.push_back(c);
    }
  }
  quoted.push_back('\'');
  return quoted;
}

std::vector<std::string> slurm_task_arguments(const std::vector<std::string>& batch_arguments) {
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < batch_arguments.size(); ++i) {
    const std::string& argument = batch_arguments[i];
    // --json says how this command answers (the files and job ids); the tasks' logs stay text.
    if (argument == "--slurm" || argument == "--submit" || argument == "--json") continue;
    if (argument == "--partition" || argument == "--array-limit" || argument == "--animate3d" ||
        argument == "--tasks") {
      ++i;  // and its value
      continue;
    }
    kept.push_back(argument);
  }
  return kept;
}

SlurmBatchFiles slurm_batch_files(const SlurmBatchPlan& plan) {
  check_plan(plan);
  SlurmBatchFiles files;

  std::string& batch = files.batch_sbatch;
  batch.append("#!/bin/bash\n");
  const std::string batch_file = shell_quoted(out_dir_file(plan.out_dir, "batch.sbatch"));
  const std::string merge_file = shell_quoted(out_dir_file(plan.out_dir, "merge.sbatch"));
  batch.append(
      "# animate3d batch as a Slurm job array: task K of N rigs the K-th share of the inputs\n"
      "# (the assets sorted by name, every N-th from the K-th), each asset into OUTDIR/NAME/.\n"
      "# Submitted from ");
  batch.append(plan.working_dir.string())
      .append(
          " with the summary after it, however the tasks end:\n"
          "#   sbatch --dependency=afterany:$(sbatch --parsable ");
  batch.append(batch_file).append(") ").append(merge_file).append("\n");
  batch.append("# A task submitted again (sbatch --array=K ").append(batch_file);
  batch.append(") skips the assets it finished.\n");
  batch.append("#SBATCH --job-name=animate3d-batch\n");
  batch.append("#SBATCH --array=0-").append(std::to_string(plan.tasks - 1));
  if (plan.array_limit) batch.append("%").append(std::to_string(*plan.array_limit));
  batch.append("\n");
  if (plan.cpus_per_task > 1) {
    batch.append("#SBATCH --cpus-per-task=").append(std::to_string(plan.cpus_per_task));
    batch.append("\n");
  }
  common_directives(plan, batch);
  batch.append("#SBATCH --output=")
      .append(sbatch_value(out_dir_pattern(plan.out_dir, "slurm-%A_%a.out")))
      .append("\n");
  batch.append(
      ": \"${SLURM_ARRAY_TASK_ID:?is not set: this is a Slurm job array, submit it with "
      "sbatch}\"\n");
  batch.append("exec ").append(shell_quoted(plan.animate3d)).append(" batch");
  for (const std::string& argument : plan.batch_arguments) {
    batch.append(" ").append(shell_quoted(argument));
  }
  batch.append(" --task \"$SLURM_ARRAY_TASK_ID\" --tasks ").append(std::to_string(plan.tasks));
  batch.append("\n");

  std::string& merge = files.merge_sbatch;
  merge.append("#!/bin/bash\n");
  merge.append(
      "# The summary of the animate3d batch in batch.sbatch: OUTDIR/batch.json and batch.csv\n"
      "# from the reports its tasks wrote (an asset without one is marked failed). Submitted\n"
      "# to run after the whole array, however its tasks end:\n"
      "#   sbatch --dependency=afterany:ARRAY_JOB_ID ");
  merge.append(merge_file).append("\n");
  merge.append("#SBATCH --job-name=animate3d-merge\n");
  common_directives(plan, merge);
  merge.append("#SBATCH --output=")
      .append(sbatch_value(out_dir_pattern(plan.out_dir, "slurm-merge-%j.out")))
      .append("\n");
  merge.append("exec ").append(shell_quoted(plan.animate3d)).append(" batch --merge ");
  merge.append(shell_quoted(plan.out_dir)).append("\n");
  return files;
}

std::string parse_sbatch_job_id(std::string_view output, const std::string& what_was_submitted) {
  // --parsable prints "ID" or "ID;CLUSTER"; an array's id is its first job's.
  const std::string line = trimmed(output.substr(0, output.find('\n')));
  const std::string id = line.substr(0, line.find(';'));
  const bool digits =
      !id.empty() && id.find_first_not_of("0123456789") == std::string::npos && id.size() < 20;
  if (!digits) {
    std::string message = "cannot submit " + what_was_submitted + ": sbatch printed no job id";
    if (!line.empty()) message.append(" (it printed \"").append(line).append("\")");
    throw Error(ErrorKind::kCannotWrite, message);
  }
  return id;
}

SlurmSubmission submit_slurm_batch(const std::filesystem::path& batch_sbatch,
                                   const std::filesystem::path& merge_sbatch,
                                   const std::string& sbatch) {
  SlurmSubmission submission;
  submission.array_job = sbatch_job(sbatch, {}, batch_sbatch, batch_sbatch.string());
  try {
    submission.merge_job = sbatch_job(sbatch, {"--dependency=afterany:" + submission.array_job},
                                      merge_sbatch, merge_sbatch.string());
  } catch (const Error& error) {
    std::string message = error.what();
    message.append(" (the job array ").append(submission.array_job);
    message.append(
        " was submitted; submit the summary after it by hand: sbatch "
        "--dependency=afterany:");
    message.append(submission.array_job).append(" ").append(shell_quoted(merge_sbatch.string()));
    message.append(")");
    throw Error(ErrorKind::kCannotWrite, message);
  }
  return submission;
}

}  // namespace a3d
