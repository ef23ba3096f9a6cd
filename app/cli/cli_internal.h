// Shared by the command line's files (app/cli*.cpp), not a public interface: the usage error,
// the argument cursor that takes only the options command_line_options() lists, value parsers,
// and the readers and writers several commands use.
//
// Errors are thrown, not printed: run_command_line prints every a3d::Error as
// "animate3d: <what>" and exits with exit_code_for(its kind). A command prints on its own only
// what goes on after success (warnings, notes).
#pragma once

#include "animation/clip.h"
#include "animation/pose.h"
#include "animation/skinning.h"
#include "app/cli/cli.h"
#include "app/document/skeleton_library_store.h"
#include "engine/error.h"
#include "engine/lowercase.h"
#include "engine/scene_import.h"
#include "skeleton/joint_labels.h"
#include "skeleton/rig.h"
#include "skeleton/rig_template.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <cstddef>
#include <filesystem>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace a3d {
class LibraryStore;
}

namespace a3d::cli {

// A malformed command line; what() is shown above the usage hint.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& what) : Error(ErrorKind::kUsage, what) {}
};

// An input that cannot be used, an output that was not written; what() is printed after
// "animate3d: ".
inline Error bad_input(const std::string& what) {
  return Error(ErrorKind::kBadInput, what);
}
inline Error cannot_write(const std::string& what) {
  return Error(ErrorKind::kCannotWrite, what);
}

// The library a command uses: `given` (--library, a file or a postgresql:// URL), else
// settings.json's "library", else the user's data directory's file (made on first use).
// Throws LibraryStoreError.
std::unique_ptr<LibraryStore> open_library(const std::string& given);

// `library match --top`: how many of the ranked models are shown.
constexpr std::size_t kDefaultMatchesShown = 10;

double parse_number(const std::string& text, const std::string& option);
int parse_positive_int(const std::string& text, const std::string& option);
int parse_count(const std::string& text, const std::string& option);  // 0 or more
// The items of a comma-separated list ("a,b,,c" has an empty third item).
std::vector<std::string> split_commas(const std::string& text);
// PART[,PART...]: part numbers as `info --json` lists them.
std::vector<int> parse_part_list(const std::string& text, const std::string& option);
// WxH, both positive.
std::pair<int, int> parse_size(const std::string& text);
// JOINT:X,Y,Z (or JOINT:S where `single` allows one number for all three).
std::pair<std::string, glm::dvec3> parse_joint_vector(const std::string& text,
                                                      const std::string& option, bool single);

// A command's arguments from args[first] on, in order. take() refuses an option the table
// does not give `command` ("COMMAND: unknown option X"), so the parser takes nothing --help
// does not show.
class ArgumentCursor {
 public:
  ArgumentCursor(const std::vector<std::string>& args, std::size_t first, std::string command);
  bool done() const { return next_ >= args_.size(); }
  const std::string& take();
  const std::string& value_of(const std::string& option);
  // For the end of a command's chain of options: the table lists `option` for the command,
  // but its parser does not handle it (a bug).
  [[noreturn]] void unhandled(const std::string& option) const;

 private:
  const std::vector<std::string>& args_;
  std::size_t next_;
  std::string command_;
};

// Whether an argument is an option (not an operand, nor "-" alone).
bool is_option(const std::string& arg);

// The one operand a command takes; a second one is a usage error naming the command.
void take_operand(std::optional<std::filesystem::path>& operand, const std::string& arg,
                  const std::string& usage);
UpAxis take_up_axis(ArgumentCursor& cursor);            // --up y|z
std::string take_joint_names(ArgumentCursor& cursor);   // --names, one of the presets
RigTemplate take_rig_template(ArgumentCursor& cursor);  // --template
FingerMode take_finger_mode(ArgumentCursor& cursor);    // --fingers auto|off
// --template renames and restructures; --names renames alone: both at once is a usage error.
void refuse_template_with_names(const std::optional<RigTemplate>& rig_template, bool names_given);
// conform_to_template, a misfit being bad input naming the mesh file and the plan.
ConformedSkeleton conform_for_command(const Skeleton& skeleton, const JointLabels& labels,
                                      RigTemplate rig_template,
                                      const std::filesystem::path& mesh_file);
// Weights for a rig read from files and then conformed: computed for the conformed joints
// through the mesh's solid at the default settings, as the rig's weights stage does; where the
// mesh encloses no volume, `weights` (the rig's own) carried over, with a warning on `err`.
SkinWeights weights_for_conformed(const RawMesh& mesh, const ConformedSkeleton& conformed,
                                  const SkinWeights& weights,
                                  const std::filesystem::path& mesh_file, std::ostream& err);
// After RigJob ran without weights: the skeleton conformed to the template (its labels in
// `labels`, replaced by the conformed ones), then stage 7 for the conformed joints where
// `weights` asks for them. Returns the milliseconds the conformance itself took.
double conform_rig_result(const RawMesh& mesh, RigParams params, bool weights,
                          RigTemplate rig_template, const std::filesystem::path& mesh_file,
                          RigResult& result, JointLabels& labels);
SkinningMethod take_skinning_method(ArgumentCursor& cursor);  // --method lbs|dqs
OrbitCamera::View take_view(ArgumentCursor& cursor);          // --view front|right|top
unsigned take_threads(ArgumentCursor& cursor);                // --threads N (0: all)
// -o would overwrite the input.
void refuse_overwrite(const std::filesystem::path& input, const std::filesystem::path& output,
                      const char* message);

// The mesh file a command works on; its warnings printed on `err`. Throws MeshReadError.
ImportedScene read_command_scene(const std::filesystem::path& file, std::ostream& err);

// A rig read from files (`animate3d rig` writes them), checked against the mesh it moves.
struct RigFiles {
  Skeleton skeleton;
  SkinWeights weights;
  std::optional<JointLabels> labels;  // a version 2 .skel's (a conformed rig's), else none
};
RigFiles read_rig_files(const std::filesystem::path& skel, const std::filesystem::path& weights,
                        const std::filesystem::path& mesh_file, std::size_t mesh_vertices);

// Runs the job (RigJob, LibraryRigJob); a mesh it cannot rig is bad input naming the file.
template <class Job>
auto run_rig_job(const Job& job, const std::filesystem::path& mesh_file) {
  try {
    return job.Run();
  } catch (const RigError& error) {
    std::string what = mesh_file.string();
    what.append(": ").append(error.what());
    throw bad_input(what);
  }
}

// Runs `write`; whatever it throws means the output was not written (exit code 3), printed as
// the error says.
template <class Write>
void writing(Write&& write) {
  try {
    write();
  } catch (const Error& error) {
    if (error.kind() == ErrorKind::kCannotWrite) throw;
    throw cannot_write(error.what());
  } catch (const std::exception& error) {
    throw cannot_write(error.what());
  }
}

// DIR/<stem>.skel and, when there are weights, DIR/<stem>.weights (DIR created).
struct RigFilePaths {
  std::filesystem::path skeleton, weights;
};
RigFilePaths write_rig_files(const std::filesystem::path& dir, const std::string& stem,
                             const Skeleton& skeleton, const SkinWeights& weights,
                             const JointLabels* labels = nullptr);

// Renames the joints as the preset (`--names`) does; gives back (old, new) per joint for the
// clips' tracks.
std::vector<std::pair<std::string, std::string>> rename_joints(Skeleton& skeleton,
                                                               const JointLabels& labels,
                                                               const std::string& preset);

// Warns on `err` about the clip's joints the skeleton lacks (their tracks move nothing).
BoundClip bind_clip_warning(const Clip& clip, const std::filesystem::path& clip_file,
                            const Skeleton& skeleton, const std::filesystem::path& skel_file,
                            std::ostream& err);
// The clip's pose of the skeleton at `frame` (fractions allowed; untracked joints at rest):
// what `pose --anim --frame` bends the mesh into and `anim joints` prints.
Pose clip_pose(const Clip& clip, const std::filesystem::path& clip_file, const Skeleton& skeleton,
               const std::filesystem::path& skel_file, double frame, std::ostream& err);

// The commands, one function each (cli_mesh.cpp, cli_anim.cpp, cli_library.cpp, cli_window.cpp).
int run_info(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_rig(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_mrg(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_pose(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_anim(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_export(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_retarget(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_project(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_library(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int run_batch(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
// `batch --slurm` (cli_batch_slurm.cpp), from what run_batch parsed: writes OUTDIR/assets.txt,
// batch.sbatch and merge.sbatch, and with `submit` hands them to sbatch.
struct BatchSlurmRequest {
  std::vector<std::string> batch_arguments;  // everything after `batch`, as given
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path out_dir;
  int tasks = 1;
  std::optional<int> array_limit;
  std::string partition;
  std::optional<std::string> animate3d;  // none: this executable's absolute path
  int jobs = 1;
  bool submit = false, json = false;
};
int run_batch_slurm(const BatchSlurmRequest& request, std::ostream& out, std::ostream& err);
// `open` options from args[first] on; with no command the file may be left out (the sample).
GuiRequest parse_open(const std::vector<std::string>& args, std::size_t first, bool needs_file);
CommandLineOutcome parse_render(const std::vector<std::string>& args, std::ostream& out);

}  // namespace a3d::cli
