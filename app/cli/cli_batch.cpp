// `animate3d batch INPUT... -o OUTDIR`: every mesh the INPUTs name rigged into OUTDIR/NAME/,
// each asset in a child process of its own, so that a crash, a hang past --timeout or an
// input that takes all memory costs that asset alone. The planning (inputs, names, shares,
// reports) is app/document/batch.h; here are the options, the children and the progress.
//
// The batch process itself stays single-threaded: it forks the children, and forking a
// process with other threads running would copy their locks half-held. Each child runs the
// pipeline with cores / jobs threads.
#include "app/cli/cli_internal.h"
#include "app/document/batch.h"

#include "animation/clip_io.h"
#include "app/document/library_store.h"
#include "app/document/project.h"
#include "app/document/retarget_command.h"
#include "app/document/rig_report.h"
#include "engine/file_io.h"
#include "engine/mesh_io.h"
#include "engine/stop_signals.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_library.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

namespace a3d::cli {
namespace {

struct BatchOptions {
  std::vector<std::filesystem::path> inputs;
  std::optional<std::filesystem::path> out_dir, merge;
  int jobs = 1;
  std::optional<double> timeout;  // seconds
  int task = 0, tasks = 1;
  bool task_given = false, tasks_given = false;
  std::optional<std::string> export_format;  // "glb" or "gltf"
  std::optional<RigTemplate> rig_template;
  std::string names = "generic";
  bool names_given = false;
  bool preview = false;                  // --preview avi
  std::vector<std::string> render_args;  // --size, --fps, --codec, --view, --skeleton
  std::optional<std::filesystem::path> anim, retarget;
  std::optional<std::string> library;  // a file or a postgresql:// URL
  bool json = false;
  // --slurm: the batch written as a Slurm job array (app/document/batch_slurm.h) instead of run
  // here.
  bool slurm = false, submit = false;
  std::string partition;
  std::optional<int> array_limit;
  std::optional<std::string> animate3d;
};

BatchOptions parse_batch(const std::vector<std::string>& args) {
  BatchOptions o;
  ArgumentCursor cursor(args, 1, "batch");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "-o" || arg == "--out") {
      o.out_dir = cursor.value_of(arg);
    } else if (arg == "--merge") {
      o.merge = cursor.value_of(arg);
    } else if (arg == "--jobs") {
      o.jobs = parse_positive_int(cursor.value_of(arg), arg);
    } else if (arg == "--timeout") {
      o.timeout = parse_number(cursor.value_of(arg), arg);
      if (!(*o.timeout > 0.0)) throw UsageError("--timeout must be more than 0 seconds");
    } else if (arg == "--task") {
      o.task = parse_count(cursor.value_of(arg), arg);
      o.task_given = true;
    } else if (arg == "--tasks") {
      o.tasks = parse_positive_int(cursor.value_of(arg), arg);
      o.tasks_given = true;
    } else if (arg == "--export") {
      o.export_format = cursor.value_of(arg);
      if (*o.export_format != "glb" && *o.export_format != "gltf")
        throw UsageError("--export takes glb or gltf, not '" + *o.export_format + "'");
    } else if (arg == "--template") {
      o.rig_template = take_rig_template(cursor);
    } else if (arg == "--names") {
      o.names = take_joint_names(cursor);
      o.names_given = true;
    } else if (arg == "--preview") {
      const std::string& kind = cursor.value_of(arg);
      if (kind != "avi") throw UsageError("--preview takes avi, not '" + kind + "'");
      o.preview = true;
    } else if (arg == "--size" || arg == "--fps" || arg == "--codec" || arg == "--view") {
      o.render_args.push_back(arg);
      o.render_args.push_back(cursor.value_of(arg));
    } else if (arg == "--skeleton") {
      o.render_args.push_back(arg);
    } else if (arg == "--anim") {
      o.anim = cursor.value_of(arg);
    } else if (arg == "--retarget") {
      o.retarget = cursor.value_of(arg);
    } else if (arg == "--library") {
      o.library = cursor.value_of(arg);
    } else if (arg == "--json") {
      o.json = true;
    } else if (arg == "--slurm") {
      o.slurm = true;
    } else if (arg == "--submit") {
      o.submit = true;
    } else if (arg == "--partition") {
      o.partition = cursor.value_of(arg);
      if (o.partition.empty()) throw UsageError("--partition needs a partition's name");
    } else if (arg == "--array-limit") {
      o.array_limit = parse_positive_int(cursor.value_of(arg), arg);
    } else if (arg == "--animate3d") {
      o.animate3d = cursor.value_of(arg);
      if (o.animate3d->empty()) throw UsageError("--animate3d needs the executable's path");
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      o.inputs.emplace_back(arg);
    }
  }
  const bool slurm_options = o.submit || !o.partition.empty() || o.array_limit || o.animate3d;
  if (slurm_options && !o.slurm)
    throw UsageError("--submit, --partition, --array-limit and --animate3d are --slurm's");
  if (o.merge && o.slurm) throw UsageError("batch --merge runs here; --slurm writes the jobs");
  if (o.merge) {
    if (!o.inputs.empty() || o.out_dir)
      throw UsageError("batch --merge OUTDIR takes no INPUT and no -o");
    return o;
  }
  if (o.inputs.empty()) throw UsageError("batch needs an INPUT: mesh files, folders or a list");
  if (!o.out_dir) throw UsageError("batch needs -o OUTDIR");
  if (o.slurm && o.task_given)
    throw UsageError("--slurm gives each array task its --task; give --tasks N alone");
  if (o.slurm && !o.tasks_given) throw UsageError("--slurm needs --tasks N, the array's size");
  if (!o.slurm && o.task_given != o.tasks_given) throw UsageError("--task and --tasks go together");
  if (o.task >= o.tasks) throw UsageError("--task must be from 0 to --tasks - 1");
  refuse_template_with_names(o.rig_template, o.names_given);
  if (o.anim && o.retarget) throw UsageError("--anim and --retarget each give the motion: one");
  if (o.anim && !o.rig_template && o.names != "labels" && o.names != "mixamo")
    throw UsageError(
        "--anim binds the clip by joint names, which the pipeline's own names are not: give "
        "--template or --names labels");
  if (!o.render_args.empty() && !o.preview)
    throw UsageError("--size, --fps, --codec, --view and --skeleton are --preview's");
  if (o.preview) {
    // render's own checks, before any asset is started.
    std::vector<std::string> render = {"render", "check.a3dproj", "-o", "check.avi"};
    render.insert(render.end(), o.render_args.begin(), o.render_args.end());
    std::ostringstream ignored;
    parse_render(render, ignored);
  }
  if (o.anim) {
    try {
      read_clip(*o.anim);
    } catch (const Error& error) {
      throw bad_input(error.what());
    }
  }
  if (std::error_code error; o.retarget && !std::filesystem::is_regular_file(*o.retarget, error))
    throw bad_input(o.retarget->string() + ": no such motion file");
  if (o.retarget && !is_motion_file(*o.retarget))
    throw UsageError("--retarget takes a BVH capture or a scene file with an animation, not '" +
                     o.retarget->string() + "'");
  return o;
}

// ------------------------------------------------------------------------------------------
// One asset, in its child process.

// The executable to run `render` with: this one.
std::filesystem::path own_executable() {
  std::error_code error;
  std::filesystem::path path = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path("animate3d") : path;
}

// Runs `animate3d render` in a child of its own (it needs an OpenGL context, which main makes
// and this process has not) and waits; gives back what it printed when it failed.
void render_preview(const std::filesystem::path& package, const std::filesystem::path& avi,
                    const std::vector<std::string>& render_args) {
  std::vector<std::string> args = {own_executable().string(), "render", package.string(), "-o",
                                   avi.string()};
  args.insert(args.end(), render_args.begin(), render_args.end());
  int fds[2];
  if (::pipe(fds) != 0) throw Error(ErrorKind::kInternal, "cannot make a pipe for render");
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0)
    throw Error(ErrorKind::kInternal, "cannot start render: " + std::string(std::strerror(errno)));
  if (child == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string said;
  char buffer[4096];
  for (;;) {
    const ssize_t got = ::read(fds[0], buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    said.append(buffer, std::size_t(got));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  while (!said.empty() && said.back() == '\n') said.pop_back();
  const std::string how = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                            : "signal " + std::to_string(WTERMSIG(status));
  throw Error(
      WIFEXITED(status) && WEXITSTATUS(status) == kExitBadInput ? ErrorKind::kBadInput
                                                                : ErrorKind::kCannotWrite,
      "the preview (animate3d render) stopped with " + how + (said.empty() ? "" : ": " + said));
}

// The test hook ANIMATE3D_TEST_FAULT=crash:NAME,hang:NAME: the child of that asset crashes
// (SIGSEGV in our own code, after the mesh is read) or hangs, to show a batch survives both.
void test_fault(const std::string& name) {
  const char* faults = std::getenv("ANIMATE3D_TEST_FAULT");
  if (!faults) return;
  for (const std::string& fault : split_commas(faults)) {
    if (fault == "crash:" + name) std::raise(SIGSEGV);
    if (fault == "hang:" + name)
      for (;;) ::pause();
  }
}

std::vector<std::string> warning_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("warning: ")) line.erase(0, 9);
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

// The rig of a mesh the library placed a stored skeleton in (or computed, where it decided
// so): what `library rig` does, reported as the rig's counts and labels.
struct LibraryRig {
  Skeleton skeleton;
  SkinWeights weights;
  nlohmann::ordered_json report;
};

LibraryRig rig_from_library(const RawMesh& mesh, const BatchOptions& o, RigParams params,
                            const std::filesystem::path& input) {
  const std::unique_ptr<LibraryStore> store = open_library(*o.library);
  // As `library rig`: the models that may be reused or averaged, fetched by the pruned ranking.
  const StorePlan matched =
      plan_from_store(*store, compute_shape_descriptor(mesh), LibraryParams{}, {0});
  const std::vector<LibraryEntry>& entries = matched.pruned.entries;
  const LibraryRigJob job{&mesh, &entries, LibraryParams{}, params};
  if (const std::string problem = job.Validate(); !problem.empty())
    throw bad_input(input.string() + ": " + problem);
  LibraryRigResult result = run_rig_job(job, input);
  nlohmann::ordered_json matches = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < result.plan.ranked.size() && r < kDefaultMatchesShown; ++r) {
    const LibraryEntry& entry = entries[result.plan.ranked[r].entry];
    matches.push_back(
        {{"id", entry.id}, {"name", entry.name}, {"similarity", result.plan.ranked[r].similarity}});
  }
  nlohmann::ordered_json report = {
      {"mesh", {{"vertices", mesh.positions.size()}, {"faces", mesh.triangles.size()}}},
      {"library",
       {{"location", store->location()},
        {"action", library_action_name(result.plan.action)},
        {"reason", result.plan.reason},
        {"matches", matches}}},
      {"timings_ms", {{"match", result.match_ms}, {"total", result.total_ms}}}};
  return {std::move(result.skeleton), std::move(result.weights), std::move(report)};
}

// Rigs the asset into `dir` and gives back the rig's JSON (report.json's `rig`). Warnings go
// to `err`.
nlohmann::ordered_json make_asset(const BatchAsset& asset, const BatchOptions& o,
                                  const std::filesystem::path& dir, unsigned threads,
                                  std::vector<std::string>& outputs, std::ostream& err) {
  MeshWarnings side_warnings;
  Project project = project_from_mesh(asset.input, &side_warnings);
  for (const std::string& warning : side_warnings) err << "warning: " << warning << '\n';
  const ImportedScene scene = read_command_scene(asset.input, err);
  test_fault(asset.name);
  const RawMesh& mesh = scene.mesh;

  RigParams params;
  params.threads = threads;
  const bool template_given = o.rig_template.has_value();
  // With a template the pipeline's weights are computed once, for the conformed joints.
  if (template_given && !o.library) params.skin_weights = false;
  const UpAxisChoice guessed_up = choose_up_axis(scene, std::nullopt);
  params.up = up_vector(guessed_up.axis);

  nlohmann::ordered_json report;
  RigResult result;
  if (o.library) {
    LibraryRig rig = rig_from_library(mesh, o, params, asset.input);
    result.skeleton = std::move(rig.skeleton);
    result.weights = std::move(rig.weights);
    report = std::move(rig.report);
  } else {
    result = run_rig_job(RigJob{&mesh, params}, asset.input);
  }
  const UpAxisChoice up_axis = choose_up_axis_by_labels(result.skeleton, guessed_up);
  JointLabels labels = label_joints(result.skeleton, {up_vector(up_axis.axis), false});
  if (params.fingers == FingerMode::kAuto) label_fingers(result.skeleton, labels);
  double template_ms = 0.0;
  if (template_given && o.library) {
    // A placed skeleton has no solid of the pipeline's: the weights go through the mesh's.
    const Stopwatch conforming;
    ConformedSkeleton conformed =
        conform_for_command(result.skeleton, labels, *o.rig_template, asset.input);
    result.weights = weights_for_conformed(mesh, conformed, result.weights, asset.input, err);
    result.skeleton = std::move(conformed.skeleton);
    labels = std::move(conformed.labels);
    template_ms = conforming.elapsed_ms();
  } else if (template_given) {
    template_ms =
        conform_rig_result(mesh, params, true, *o.rig_template, asset.input, result, labels);
    params.skin_weights = true;
  } else {
    rename_joints(result.skeleton, labels, o.names);
  }
  if (o.library) {
    // The rig as it ends, after any template, with its joints as `rig --json` lists them.
    report["counts"] = {{"joints", result.skeleton.joints.size()},
                        {"bones", result.skeleton.bone_count()},
                        {"roots", count_roots(result.skeleton)}};
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (const Joint& joint : result.skeleton.joints)
      joints.push_back({{"name", joint.name},
                        {"parent", joint.parent},
                        {"position", {joint.position.x, joint.position.y, joint.position.z}},
                        {"radius", joint.radius}});
    report["joints"] = std::move(joints);
  } else {
    report = rig_report_json(mesh, params, result);
  }
  report["up_axis"] = up_axis_json(up_axis);
  add_labels_json(report, labels, template_given ? rig_template_name(*o.rig_template) : o.names);
  if (template_given) {
    report["template"] = rig_template_name(*o.rig_template);
    report["timings_ms"]["template"] = template_ms;
  }

  project.skeleton = result.skeleton;
  project.weights = result.weights;
  project.rig_template = o.rig_template;
  if (o.anim) {
    Clip clip = read_clip(*o.anim);
    bind_clip_warning(clip, *o.anim, result.skeleton, asset.input, err);
    project.clips.push_back({o.anim->stem().string(), std::move(clip)});
  } else if (o.retarget) {
    MeshWarnings motion_warnings;
    const MotionSource source = read_motion_source(*o.retarget, std::nullopt, motion_warnings);
    for (const std::string& warning : motion_warnings) err << "warning: " << warning << '\n';
    MotionRetarget retargeted;
    try {
      retargeted = retarget_motion(source.motion, result.skeleton, up_axis.axis, {});
    } catch (const Error& error) {
      throw Error(error.kind(),
                  asset.input.string() + ": " + o.retarget->string() + ": " + error.what());
    }
    for (const std::string& warning : undriven_warnings(retargeted))
      err << "warning: " << warning << '\n';
    report["retarget"] = {{"motion", o.retarget->string()},
                          {"frames", retargeted.clip.last_frame - retargeted.clip.first_frame + 1},
                          {"mean_bone_angle_deg", retargeted.report.mean_bone_angle_deg}};
    project.clips.push_back({o.retarget->stem().string(), std::move(retargeted.clip)});
  }
  if (!project.clips.empty()) {
    project.render.first_frame = project.clips[0].clip.first_frame;
    project.render.last_frame = project.clips[0].clip.last_frame;
    project.render.video.frame_rate = project.clips[0].clip.frame_rate;
  }
  const std::filesystem::path package = dir / (asset.name + kProjectExtension);
  writing([&] { save_project(package, project); });
  outputs.push_back(package.filename().string());

  if (o.export_format) {
    // The package holds the rig as conformed or renamed: exported as it is.
    const std::filesystem::path gltf = dir / (asset.name + "." + *o.export_format);
    std::ostringstream said;
    run_export({"export", package.string(), "-o", gltf.string()}, said, err);
    outputs.push_back(gltf.filename().string());
  }
  if (o.preview) {
    const std::filesystem::path avi = dir / (asset.name + ".avi");
    render_preview(package, avi, o.render_args);
    outputs.push_back(avi.filename().string());
  }
  return report;
}

void write_report(const std::filesystem::path& dir, const nlohmann::ordered_json& report) {
  write_file_atomically(dir / "report.json", report.dump(2) + "\n");
}

// What the child does: the asset rigged and its report written; the exit code says how it
// went (the report says why).
int run_asset_child(const BatchAsset& asset, const BatchInputStamp& stamp, const BatchOptions& o,
                    const std::filesystem::path& dir, unsigned threads) {
  const Stopwatch clock;
  std::ostringstream warnings;
  std::vector<std::string> outputs;
  nlohmann::ordered_json report;
  int code = kExitOk;
  try {
    nlohmann::ordered_json rig = make_asset(asset, o, dir, threads, outputs, warnings);
    report = batch_report_json("ok", "", clock.elapsed_seconds(), stamp, std::move(rig),
                               warning_lines(warnings.str()));
  } catch (const Error& error) {
    report = batch_report_json("failed", error.what(), clock.elapsed_seconds(), stamp, nullptr,
                               warning_lines(warnings.str()));
    code = exit_code_for(error.kind());
  } catch (const std::exception& error) {
    report =
        batch_report_json("failed", std::string("internal error: ") + error.what(),
                          clock.elapsed_seconds(), stamp, nullptr, warning_lines(warnings.str()));
    code = kExitInternal;
  }
  report["name"] = asset.name;
  report["outputs"] = outputs;
  try {
    write_report(dir, report);
  } catch (const std::exception&) {
    return kExitCannotWrite;
  }
  return code;
}

// ------------------------------------------------------------------------------------------
// The batch process: children started, watched and reaped, one row each.

unsigned available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return unsigned(std::max(1, CPU_COUNT(&set)));
  const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
  return online > 0 ? unsigned(online) : 1u;
}

// The bar a terminal shows on stderr (batch_progress_line), drawn over itself.
class ProgressBar {
 public:
  ProgressBar(bool shown, std::size_t total, int jobs) : shown_(shown) {
    progress_.total = total;
    progress_.jobs = jobs;
  }
  void finished(const BatchRow& row) {
    ++progress_.done;
    if (row.status == "failed") ++progress_.failed;
    if (row.status != "skipped") {
      progress_.timed_seconds += row.seconds;
      ++progress_.timed;
    }
  }
  void draw(const std::string& current) {
    if (!shown_) return;
    progress_.current = current;
    std::cerr << "\r\033[K" << batch_progress_line(progress_) << std::flush;
  }
  void clear() {
    if (shown_) std::cerr << "\r\033[K" << std::flush;
  }

 private:
  bool shown_;
  BatchProgress progress_;
};

// The files this run writes in an asset's folder: a resumed asset is skipped only where they
// are all there (a run that adds --export redoes the assets without the glTF).
std::vector<std::string> expected_outputs(const BatchOptions& o, const std::string& name) {
  std::vector<std::string> files = {name + kProjectExtension};
  if (o.export_format) files.push_back(name + "." + *o.export_format);
  if (o.preview) files.push_back(name + ".avi");
  return files;
}

bool outputs_present(const std::filesystem::path& dir, const std::vector<std::string>& files) {
  std::error_code error;
  for (const std::string& file : files)
    if (!std::filesystem::exists(dir / file, error)) return false;
  return true;
}

// Temporary files a killed run left in an asset's folder (write_file_atomically's
// "<name>.tmp-<pid>-<n>"), removed before the asset is done again.
void remove_temporaries(const std::filesystem::path& dir) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error))
    if (entry.path().filename().string().find(".tmp-") != std::string::npos)
      std::filesystem::remove_all(entry.path(), error);
}

struct Running {
  std::size_t asset;  // index into the share
  pid_t pid;
  int pidfd;  // readable when the child ends; -1 where the kernel has none
  Stopwatch clock;
  BatchInputStamp stamp;
};

// Sleeps until a child ends, its --timeout comes, or a quarter second passes (the bar's time
// left moves on).
void wait_for_children(const std::vector<Running>& running, std::optional<double> timeout) {
  std::vector<pollfd> fds;
  bool all = true;
  double wait_ms = 250.0;
  for (const Running& child : running) {
    if (child.pidfd >= 0)
      fds.push_back({child.pidfd, POLLIN, 0});
    else
      all = false;
    if (timeout) wait_ms = std::min(wait_ms, *timeout * 1000.0 - child.clock.elapsed_ms() + 1.0);
  }
  if (!all) wait_ms = std::min(wait_ms, 20.0);
  ::poll(fds.data(), nfds_t(fds.size()), int(std::max(0.0, wait_ms)));
}

BatchRow failed_row(const BatchAsset& asset, const BatchInputStamp& stamp,
                    const std::filesystem::path& dir, const std::string& why, double seconds) {
  nlohmann::ordered_json report = batch_report_json("failed", why, seconds, stamp, nullptr);
  report["name"] = asset.name;
  report["outputs"] = nlohmann::ordered_json::array();
  writing([&] { write_report(dir, report); });
  return batch_row_from_report(asset.name, report);
}

int run_batch_assets(const BatchOptions& o, std::ostream& out, std::ostream& err) {
  const std::filesystem::path& out_dir = *o.out_dir;
  const std::vector<std::string>& extensions = mesh_file_extensions();
  const std::vector<BatchAsset> assets =
      batch_asset_names(discover_batch_inputs(o.inputs, out_dir, extensions), extensions);
  writing([&] {
    std::filesystem::create_directories(out_dir);
    write_file_atomically(out_dir / "assets.txt", assets_list_text(assets, o.tasks));
  });
  const std::vector<std::size_t> share = share_of_task(assets.size(), o.task, o.tasks);
  const unsigned threads = std::max(1u, available_cores() / unsigned(o.jobs));
  const bool terminal = &err == &std::cerr && ::isatty(STDERR_FILENO);
  ProgressBar bar(terminal, share.size(), o.jobs);
  const Stopwatch batch_clock;

  std::vector<std::optional<BatchRow>> rows(share.size());
  std::size_t next = 0;
  std::vector<Running> running;
  std::string current;
  const auto finish = [&](std::size_t s, BatchRow row) {
    bar.finished(row);
    if (row.status == "failed") {
      bar.clear();
      err << "animate3d: " << row.name << ": " << row.error << '\n';
    } else if (!terminal && !o.json) {
      out << row.name << ": " << row.status << ", " << row.joints << " joints";
      if (!row.plan.empty()) out << " (" << row.plan << ")";
      out << ", " << std::fixed << std::setprecision(1) << row.seconds << std::defaultfloat
          << " s\n";
    }
    rows[s] = std::move(row);
  };
  const pid_t batch_pid = ::getpid();
  const StopSignals stop;
  while (next < share.size() || !running.empty()) {
    if (stop_signal() != 0) {
      // Ctrl-C or a TERM: what runs is stopped (its reports are not written, so a run of the
      // same command does those assets again), what is done stays done.
      for (const Running& child : running) {
        ::kill(-child.pid, SIGKILL);
        ::kill(child.pid, SIGKILL);
        int status = 0;
        while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
        }
        if (child.pidfd >= 0) ::close(child.pidfd);
      }
      bar.clear();
      std::size_t finished = 0;
      for (const auto& row : rows) finished += row ? 1 : 0;
      throw Error(ErrorKind::kCancelled, "batch stopped by " + signal_text(stop_signal()) +
                                             " with " + std::to_string(finished) + " of " +
                                             std::to_string(share.size()) +
                                             " assets done; the same command resumes it");
    }
    while (running.size() < std::size_t(o.jobs) && next < share.size() && stop_signal() == 0) {
      const std::size_t s = next++;
      const BatchAsset& asset = assets[share[s]];
      const std::filesystem::path dir = out_dir / asset.name;
      BatchInputStamp stamp;
      try {
        stamp = stamp_batch_input(asset.input);
      } catch (const Error& error) {
        writing([&] { std::filesystem::create_directories(dir); });
        finish(s, failed_row(asset, {asset.input.string(), 0, ""}, dir, error.what(), 0.0));
        continue;
      }
      if (const auto report = read_batch_report(dir / "report.json");
          report && batch_report_is_current(*report, stamp) &&
          outputs_present(dir, expected_outputs(o, asset.name))) {
        BatchRow row = batch_row_from_report(asset.name, *report);
        row.status = "skipped";
        finish(s, std::move(row));
        continue;
      }
      writing([&] {
        std::filesystem::create_directories(dir);
        std::filesystem::remove(dir / "report.json");
        remove_temporaries(dir);
      });
      out.flush();
      err.flush();
      std::cout.flush();
      std::cerr.flush();
      const pid_t pid = ::fork();
      if (pid < 0) {
        // Out of processes or memory for now: this asset fails, the next may start.
        finish(s, failed_row(asset, stamp, dir,
                             std::string("cannot start its child process: ") + std::strerror(errno),
                             0.0));
        continue;
      }
      if (pid == 0) {
        // Its own process group, so a timeout stops what it started too (render, the
        // importer's child); and it dies with the batch, so a killed batch leaves nothing
        // writing.
        ::setpgid(0, 0);
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != batch_pid) ::_exit(kExitCancelled);
        for (const int signal : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGINT, SIGTERM})
          std::signal(signal, SIG_DFL);
        const struct rlimit no_core = {0, 0};
        ::setrlimit(RLIMIT_CORE, &no_core);
        const int code = run_asset_child(asset, stamp, o, dir, threads);
        ::_exit(code);
      }
      ::setpgid(pid, pid);
      running.push_back(
          {s, pid, int(::syscall(SYS_pidfd_open, pid, 0)), Stopwatch(), std::move(stamp)});
    }
    current.clear();
    for (const Running& child : running)
      current.append(current.empty() ? "" : ", ").append(assets[share[child.asset]].name);
    bar.draw(current);
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      const BatchAsset& asset = assets[share[it->asset]];
      const std::filesystem::path dir = out_dir / asset.name;
      int status = 0;
      // Looked at without reaping: while the child is a zombie its process group cannot be
      // another's, so what it left running there (the importer's child, render) can be
      // killed safely before it is reaped.
      siginfo_t info{};
      const int looked = ::waitid(P_PID, id_t(it->pid), &info, WEXITED | WNOHANG | WNOWAIT);
      const bool ended = looked == 0 && info.si_pid == it->pid;
      const bool late = !ended && o.timeout && it->clock.elapsed_seconds() > *o.timeout;
      if (!ended && !late) {
        ++it;
        continue;
      }
      ::kill(-it->pid, SIGKILL);
      if (late) ::kill(it->pid, SIGKILL);
      while (::waitpid(it->pid, &status, 0) < 0 && errno == EINTR) {
      }
      std::string why;
      if (late) {
        std::ostringstream text;
        text << "ran past --timeout " << *o.timeout << " s and was stopped";
        why = text.str();
      } else if (WIFSIGNALED(status)) {
        why = "crashed: " + signal_text(WTERMSIG(status));
      }
      const double seconds = it->clock.elapsed_seconds();
      const auto report = why.empty() ? read_batch_report(dir / "report.json") : std::nullopt;
      if (report) {
        finish(it->asset, batch_row_from_report(asset.name, *report));
      } else {
        if (why.empty())
          why = "stopped with exit code " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + " and no report";
        finish(it->asset, failed_row(asset, it->stamp, dir, why, seconds));
      }
      if (it->pidfd >= 0) ::close(it->pidfd);
      it = running.erase(it);
      reaped = true;
    }
    if (!reaped && !running.empty()) wait_for_children(running, o.timeout);
  }
  bar.clear();

  std::vector<BatchRow> done;
  for (auto& row : rows) done.push_back(std::move(*row));
  const bool whole_batch = o.tasks == 1;
  // A task of a split writes its reports alone; `batch --merge` sums the tasks up.
  if (whole_batch) writing([&] { write_batch_summary(out_dir, done); });
  const nlohmann::ordered_json summary = batch_summary_json(done);
  const int failed = summary["counts"]["failed"].get<int>();
  if (o.json) {
    out << summary.dump(2) << '\n';
  } else {
    out << summary["counts"]["ok"].get<int>() << " ok, " << summary["counts"]["skipped"].get<int>()
        << " skipped, " << failed << " failed";
    if (o.tasks > 1) out << " (task " << o.task << " of " << o.tasks << ")";
    out << " in " << batch_duration_text(batch_clock.elapsed_seconds());
    if (whole_batch) out << ": " << (out_dir / "batch.json").string();
    out << '\n';
  }
  return failed > 0 ? kExitBadInput : kExitOk;
}

int run_batch_merge(const BatchOptions& o, std::ostream& out) {
  const std::vector<BatchRow> rows = merge_batch_reports(*o.merge);
  writing([&] { write_batch_summary(*o.merge, rows); });
  const nlohmann::ordered_json summary = batch_summary_json(rows);
  const int failed = summary["counts"]["failed"].get<int>();
  if (o.json) {
    out << summary.dump(2) << '\n';
  } else {
    out << summary["counts"]["ok"].get<int>() << " ok, " << failed
        << " failed: " << (*o.merge / "batch.json").string() << '\n';
  }
  return failed > 0 ? kExitBadInput : kExitOk;
}

}  // namespace

int run_batch(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const BatchOptions o = parse_batch(args);
  if (o.merge) return run_batch_merge(o, out);
  if (o.slurm) {
    BatchSlurmRequest request;
    request.batch_arguments.assign(args.begin() + 1, args.end());
    request.inputs = o.inputs;
    request.out_dir = *o.out_dir;
    request.tasks = o.tasks;
    request.array_limit = o.array_limit;
    request.partition = o.partition;
    request.animate3d = o.animate3d;
    request.jobs = o.jobs;
    request.submit = o.submit;
    request.json = o.json;
    return run_batch_slurm(request, out, err);
  }
  return run_batch_assets(o, out, err);
}

}  // namespace a3d::cli
