// `animate3d batch ... --slurm --tasks N`: the batch written as Slurm jobs (and submitted with
// --submit) instead of run here. The jobs' text comes from app/document/batch_slurm.h; this checks
// the inputs now, so a batch that cannot run fails before anything is queued, and writes
// OUTDIR/assets.txt, so the summary knows every asset even where a task never started.
#include "app/cli/cli_internal.h"
#include "app/document/batch.h"
#include "app/document/batch_slurm.h"
#include "engine/file_io.h"
#include "engine/mesh_io.h"

#include <nlohmann/json.hpp>

#include <ostream>

namespace a3d::cli {
namespace {

// The executable the jobs run: --animate3d as given, else this one's absolute path.
std::string job_executable(const BatchSlurmRequest& request) {
  if (request.animate3d) return *request.animate3d;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    throw Error(ErrorKind::kInternal, "batch --slurm: cannot tell where this executable is (" +
                                          error.message() + "); name it with --animate3d PATH");
  }
  return self.string();
}

}  // namespace

int run_batch_slurm(const BatchSlurmRequest& request, std::ostream& out, std::ostream& err) {
  const std::vector<std::string>& extensions = mesh_file_extensions();
  const std::vector<BatchAsset> assets = batch_asset_names(
      discover_batch_inputs(request.inputs, request.out_dir, extensions), extensions);

  SlurmBatchPlan plan;
  plan.animate3d = job_executable(request);
  plan.batch_arguments = slurm_task_arguments(request.batch_arguments);
  plan.out_dir = request.out_dir.string();
  plan.working_dir = std::filesystem::current_path();
  plan.tasks = request.tasks;
  plan.array_limit = request.array_limit;
  plan.partition = request.partition;
  plan.cpus_per_task = request.jobs;
  const SlurmBatchFiles files = slurm_batch_files(plan);

  const std::filesystem::path batch_file = request.out_dir / "batch.sbatch";
  const std::filesystem::path merge_file = request.out_dir / "merge.sbatch";
  writing([&] {
    std::filesystem::create_directories(request.out_dir);
    write_file_atomically(request.out_dir / "assets.txt", assets_list_text(assets, request.tasks));
    write_file_atomically(batch_file, files.batch_sbatch);
    write_file_atomically(merge_file, files.merge_sbatch);
  });
  if (static_cast<std::size_t>(request.tasks) > assets.size()) {
    err << "animate3d: warning: " << request.tasks << " tasks for " << assets.size()
        << " assets: tasks " << assets.size() << " to " << request.tasks - 1
        << " have nothing to do\n";
  }

  std::optional<SlurmSubmission> submission;
  if (request.submit) submission = submit_slurm_batch(batch_file, merge_file);

  if (request.json) {
    nlohmann::ordered_json answer;
    answer["assets"] = assets.size();
    answer["tasks"] = request.tasks;
    answer["batch_sbatch"] = batch_file.string();
    answer["merge_sbatch"] = merge_file.string();
    if (submission) {
      answer["array_job"] = submission->array_job;
      answer["merge_job"] = submission->merge_job;
    }
    out << answer.dump(2) << '\n';
    return kExitOk;
  }
  out << "wrote " << batch_file.string() << " (" << assets.size() << " assets in " << request.tasks
      << (request.tasks == 1 ? " task" : " tasks") << ") and " << merge_file.string() << '\n';
  if (submission) {
    out << "submitted job array " << submission->array_job << " and summary job "
        << submission->merge_job << " (--dependency=afterany:" << submission->array_job << ")\n";
  } else {
    out << "submit them with: sbatch --dependency=afterany:$(sbatch --parsable "
        << shell_quoted(batch_file.string()) << ") " << shell_quoted(merge_file.string()) << '\n';
  }
  return kExitOk;
}

}  // namespace a3d::cli
