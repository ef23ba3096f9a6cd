#include "app/gui/project_commands.h"

#include "app/gui/clip_list.h"
#include "app/gui/motion_import.h"

#include "animation/clip_io.h"
#include "app/gui/application.h"
#include "app/gui/record_dialog.h"
#include "engine/file_io.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace a3d {
namespace {

using Clock = std::chrono::steady_clock;

bool fail(AppState& state, const std::string& message) {
  state.log.error(message);
  state.error_popup = message;
  return false;
}

// FNV-1a, 64 bits, over several pieces with their lengths (so "ab"+"c" differs from "a"+"bc").
struct Fingerprint {
  std::uint64_t hash = 1469598103934665603ull;
  void add(std::string_view text) {
    for (const char c : text) mix(std::uint8_t(c));
    const std::uint64_t size = text.size();
    for (int i = 0; i < 8; ++i) mix(std::uint8_t(size >> (8 * i)));
  }
  void mix(std::uint8_t byte) {
    hash ^= byte;
    hash *= 1099511628211ull;
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
  }
};

// The name the title bar, the recovery package and its offer use.
std::string document_name(const Document& document) {
  return document.file.project.empty() ? document.mesh.file.filename().string()
                                       : document.file.project.filename().string();
}

std::string local_time_text(std::time_t time) {
  std::tm parts{};
  localtime_r(&time, &parts);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M", &parts);
  return text;
}

bool open_project_file(AppState& state, const std::filesystem::path& package, bool remember) {
  const Stopwatch watch;
  LoadedProject loaded;
  try {
    loaded = load_project(package);
  } catch (const std::exception& error) {  // ProjectError, or a file the system refuses
    return fail(state, "Cannot open " + package.string() + ": " + error.what() +
                           (state.document ? "\n\nThe model that was open stays open." : ""));
  }
  Project& project = loaded.project;
  Document document;
  document.mesh =
      loaded_mesh_from(ImportedScene{std::move(loaded.mesh), std::move(loaded.file_skeleton),
                                     loaded.file_up_axis, std::move(loaded.look)},
                       package / project.mesh_name);
  document.report = compute_mesh_report(document.mesh.raw);
  document.up_axis = project.up_axis
                         ? UpAxisChoice{*project.up_axis, "project", "saved with the project"}
                         : document.mesh.up_axis;
  state.camera.set_up_axis(document.up_axis.axis);
  state.rig_template = project.rig_template;  // the Pipeline panel's choice, as saved
  document.file.project = std::filesystem::absolute(package).lexically_normal();
  if (document.file.project.filename().empty())  // "x.a3dproj/" names the folder too
    document.file.project = document.file.project.parent_path();
  document.file.mesh_bytes = std::move(project.mesh_bytes);
  document.file.mesh_side_files = std::move(project.mesh_side_files);
  document.file.render = project.render;
  document.load_ms = watch.elapsed_ms();
  for (const auto& warning : document.mesh.warnings) state.log.warning(warning);
  state.document = std::move(document);
  ++state.document_revision;
  ++state.rig_revision;
  state.selected_joint = -1;
  if (project.camera) {
    state.camera.set_pose(*project.camera);
    state.frame_all_requested = false;
  } else {
    state.frame_all_requested = true;
  }

  std::vector<std::string> problems = loaded.problems;
  if (project.skeleton && project.weights) {
    if (!install_rig(state, std::move(*project.skeleton), std::move(*project.weights),
                     package / "weights")) {
      problems.push_back(state.error_popup.value_or("the weights do not fit the mesh"));
      state.error_popup.reset();
    } else {
      state.document->rig_file = package;  // the panel's "Read from" names the project
    }
  }
  if (!project.clips.empty()) {
    std::vector<std::string> names;
    for (const ProjectClip& clip : project.clips) names.push_back(clip.name);
    if (set_document_clips(state, std::move(project.clips), package)) {
      set_skinning_method(state, project.render.dual_quaternion ? SkinningMethod::kDualQuaternion
                                                                : SkinningMethod::kLinear);
    } else {
      for (const std::string& name : names)
        problems.push_back("the clip '" + name + "' has no rig to move; it is left out");
    }
  }
  state.document->history.clear();  // opening is not an edit: Undo does not unmake the package
  mark_document_saved(state);
  state.log.info(package.filename().string() + ": " + project.mesh_name + ", " +
                 std::to_string(state.document->report.vertices) + " vertices" +
                 (state.document->rig ? ", rigged" : "") +
                 (state.document->animation ? ", animated" : "") + "; opened in " +
                 std::to_string(int(watch.elapsed_ms() + 0.5)) + " ms");
  if (!problems.empty()) {
    std::string text = package.filename().string() + " opened with problems:";
    for (const std::string& problem : problems) {
      state.log.warning(package.filename().string() + ": " + problem);
      text += "\n  - " + problem;
    }
    state.project.problems_popup = text;
  }
  if (remember) remember_recent_file(state, state.document->file.project);
  return true;
}

void perform(AppState& state, const PendingAction& action) {
  switch (action.kind) {
    case PendingAction::Kind::kNew:
      new_project(state);
      break;
    case PendingAction::Kind::kOpen:
      open_document_file(state, action.file);
      break;
    case PendingAction::Kind::kQuit:
      state.quit_requested = true;
      break;
    case PendingAction::Kind::kRecover:
      recover_offered(state);
      break;
  }
}

std::filesystem::path recovery_package_of(const AppState& state) {
  const std::string name = document_name(*state.document);
  return state.project.recovery_directory /
         (std::filesystem::path(name).stem().string() + kProjectExtension);
}

std::filesystem::path note_of(const std::filesystem::path& package) {
  std::filesystem::path note = package;
  return note.replace_extension(".json");
}

}  // namespace

bool open_project(AppState& state, const std::filesystem::path& package) {
  return open_project_file(state, package, true);
}

bool open_document_file(AppState& state, const std::filesystem::path& file) {
  return is_project_path(file) ? open_project(state, file) : open_mesh(state, file);
}

void open_save_as_dialog(AppState& state) {
  if (!state.document) return;
  state.project.save_as_open = true;
  state.project.save_as_path = default_project_path(*state.document).string();
  state.project.save_as_error.clear();
}

void start_project_session(AppState& state, const GuiRequest& request) {
  ProjectSession& session = state.project;
  session.never_ask = request.screenshot.has_value();
  session.autosave_seconds =
      request.autosave_seconds.value_or(60.0 * read_autosave_minutes(state.settings_file));
  session.recovery_directory = default_recovery_directory();
  find_recovery(state);
}

void end_project_session(AppState& state, bool clean_exit) {
  cancel_record(state);
  if (clean_exit) remove_recovery(state);
}

bool open_any(AppState& state, const std::filesystem::path& file) {
  if (file.extension() == ".a3d") return load_animation(state, file);
  if (file.extension() == ".bvh" || file.extension() == ".BVH")
    return open_motion_import(state, file);
  request_action(state, {PendingAction::Kind::kOpen, file});
  return true;
}

Project project_of_document(const AppState& state) {
  const Document& document = *state.document;
  Project project;
  project.mesh_name = document.mesh.file.filename().string();
  project.mesh_bytes = document.file.mesh_bytes;
  project.mesh_side_files = document.file.mesh_side_files;
  if (document.rig) {
    project.skeleton = document.rig->skeleton;
    if (!document.rig->weights.vertices.empty()) project.weights = document.rig->weights;
  }
  project.clips = document_project_clips(document);
  project.render = document.file.render;
  project.camera = state.camera.pose();
  project.up_axis = document.up_axis.axis;
  project.rig_template = state.rig_template;
  return project;
}

std::filesystem::path default_project_path(const Document& document) {
  if (!document.file.project.empty()) return document.file.project;
  std::filesystem::path beside = std::filesystem::absolute(document.mesh.file);
  return beside.replace_extension(kProjectExtension);
}

bool save_document(AppState& state) {
  if (!state.document) return fail(state, "Nothing to save: no model is open");
  if (state.document->file.project.empty())
    return save_document_as(state, default_project_path(*state.document));
  return save_document_as(state, state.document->file.project);
}

bool save_document_as(AppState& state, const std::filesystem::path& package) {
  if (!state.document) return fail(state, "Nothing to save: no model is open");
  if (!is_project_path(package))
    return fail(state, "Cannot save as " + package.string() +
                           ": a project is a folder whose name ends in .a3dproj");
  if (state.document->file.mesh_bytes.empty())
    return fail(state, "Cannot save " + package.string() + ": the mesh's file contents are not " +
                           "in memory (open the mesh again)");
  const Stopwatch watch;
  try {
    save_project(package, project_of_document(state));
  } catch (const std::exception& error) {
    return fail(state, std::string("Cannot save: ") + error.what());
  }
  std::filesystem::path saved = std::filesystem::absolute(package).lexically_normal();
  if (saved.filename().empty()) saved = saved.parent_path();
  state.document->file.project = saved;
  mark_document_saved(state);
  remove_recovery(state);
  remember_recent_file(state, saved);
  state.log.info("Saved " + saved.string() + " in " +
                 std::to_string(int(watch.elapsed_ms() + 0.5)) + " ms");
  return true;
}

std::string document_fingerprint(const Document& document) {
  Fingerprint print;
  if (document.rig) {
    print.add(format_skeleton(document.rig->skeleton));
    print.add(document.rig->weights.vertices.empty()
                  ? std::string()
                  : format_skin_weights(document.rig->weights, document.rig->skeleton));
  } else {
    print.add("no rig");
  }
  // Every clip, by name and keys: any of them changed is an unsaved change.
  print.add(std::to_string(document.clips.size()) + " clips");
  for (const DocumentClip& clip : document.clips) {
    print.add(clip.name);
    print.add(format_clip(*clip.clip, ClipFileKind::kKeyFrames));
  }
  const RenderSettings& r = document.file.render;
  char render[256];
  std::snprintf(render, sizeof render, "%d %d %.17g %s %d %d %d %d %d", r.video.width,
                r.video.height, r.video.frame_rate, r.video.codec.c_str(), r.video.quality,
                r.first_frame, r.last_frame, int(r.draw_skeleton), int(r.dual_quaternion));
  print.add(render);
  print.add(std::string("up ") + std::string(up_axis_name(document.up_axis.axis)));
  return print.hex();
}

void update_fingerprint(AppState& state, Clock::time_point now, bool force) {
  if (!state.document) return;
  DocumentFile& file = state.document->file;
  if (!force && !file.fingerprint.empty() && now - file.fingerprinted < std::chrono::seconds(1)) {
    file.fingerprint_stale = true;
    return;
  }
  file.fingerprint = document_fingerprint(*state.document);
  file.fingerprinted = now;
  file.fingerprint_stale = false;
  if (!file.saved_fingerprint) file.saved_fingerprint = file.fingerprint;
}

bool has_unsaved_changes(const AppState& state) {
  if (!state.document) return false;
  const DocumentFile& file = state.document->file;
  return file.saved_fingerprint && !file.fingerprint.empty() &&
         file.fingerprint != *file.saved_fingerprint;
}

void mark_document_saved(AppState& state) {
  if (!state.document) return;
  update_fingerprint(state, Clock::now(), true);
  state.document->file.saved_fingerprint = state.document->file.fingerprint;
}

std::string window_title(const AppState& state) {
  if (!state.document) return "Animate3D";
  return "Animate3D - " + document_name(*state.document) + (has_unsaved_changes(state) ? " *" : "");
}

void request_action(AppState& state, const PendingAction& action) {
  update_fingerprint(state, Clock::now(), true);
  if (has_unsaved_changes(state) && !state.project.never_ask)
    state.project.unsaved_prompt = action;
  else
    perform(state, action);
}

void request_quit(AppState& state) {
  request_action(state, {PendingAction::Kind::kQuit, {}});
}

void answer_unsaved_prompt(AppState& state, int answer) {
  if (!state.project.unsaved_prompt) return;
  const PendingAction action = *std::exchange(state.project.unsaved_prompt, std::nullopt);
  if (answer == 0) {
    if (state.document && state.document->file.project.empty()) {
      state.project.after_save_as = action;
      open_save_as_dialog(state);
    } else if (save_document(state)) {
      perform(state, action);
    }
  } else if (answer == 1) {
    perform(state, action);
  }
}

void new_project(AppState& state) {
  remove_recovery(state);
  state.document.reset();
  ++state.document_revision;
  ++state.rig_revision;
  state.selected_joint = -1;
  state.log.info("New project: open a mesh (File > Open, or drop one on the window)");
}

std::filesystem::path default_recovery_directory() {
  std::filesystem::path data;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg)
    data = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home)
    data = std::filesystem::path(home) / ".local" / "share";
  else
    return {};
  return data / "animate3d" / "recovery";
}

void tick_project(AppState& state, Clock::time_point now) {
  update_fingerprint(state, now);
  ProjectSession& session = state.project;
  if (session.autosave_seconds <= 0.0 || !has_unsaved_changes(state)) {
    session.last_autosave = now;  // the countdown starts when the first change is seen
    return;
  }
  if (std::chrono::duration<double>(now - session.last_autosave).count() >=
      session.autosave_seconds) {
    session.last_autosave = now;
    autosave_now(state);
  }
}

std::optional<Clock::time_point> project_deadline(const AppState& state) {
  if (!state.document) return std::nullopt;
  std::optional<Clock::time_point> deadline;
  const DocumentFile& file = state.document->file;
  if (file.fingerprint_stale) deadline = file.fingerprinted + std::chrono::seconds(1);
  const ProjectSession& session = state.project;
  if (session.autosave_seconds > 0.0 && has_unsaved_changes(state)) {
    const Clock::time_point autosave =
        session.last_autosave + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(session.autosave_seconds));
    deadline = deadline ? std::min(*deadline, autosave) : autosave;
  }
  return deadline;
}

bool autosave_now(AppState& state) {
  if (!state.document || state.project.recovery_directory.empty()) return false;
  if (state.document->file.mesh_bytes.empty()) return false;
  const Stopwatch watch;
  const std::filesystem::path package = recovery_package_of(state);
  try {
    std::filesystem::create_directories(state.project.recovery_directory);
    save_project(package, project_of_document(state));
    const std::time_t now = std::time(nullptr);
    const nlohmann::ordered_json note = {
        {"format", "animate3d_recovery"},
        {"version", 1},
        {"name", document_name(*state.document)},
        {"original", state.document->file.project.string()},
        {"mesh_file", std::filesystem::absolute(state.document->mesh.file).string()},
        {"time", local_time_text(now)},
        {"unix_time", std::int64_t(now)}};
    write_file_atomically(note_of(package), note.dump(2) + "\n");
  } catch (const std::exception& error) {
    // Autosave must never interrupt the user's work: a warning in the log is enough.
    state.log.warning(std::string("Autosave failed: ") + error.what());
    return false;
  }
  if (!state.project.last_recovery.empty() && state.project.last_recovery != package)
    remove_recovery(state);
  state.project.last_recovery = package;
  state.log.info("Autosaved to " + package.string() + " in " +
                 std::to_string(int(watch.elapsed_ms() + 0.5)) + " ms");
  return true;
}

void remove_recovery(AppState& state) {
  std::filesystem::path& package = state.project.last_recovery;
  if (package.empty()) return;
  std::error_code error;
  std::filesystem::remove(note_of(package), error);
  std::filesystem::remove_all(package, error);
  if (error) state.log.warning("Cannot remove " + package.string() + ": " + error.message());
  package.clear();
}

void find_recovery(AppState& state) {
  const std::filesystem::path& directory = state.project.recovery_directory;
  std::error_code error;
  if (directory.empty() || !std::filesystem::is_directory(directory, error)) return;
  std::optional<RecoveryOffer> newest;
  std::int64_t newest_time = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.path().extension() != ".json") continue;
    std::filesystem::path package = entry.path();
    package.replace_extension(kProjectExtension);
    if (!std::filesystem::is_directory(package, error)) continue;
    try {
      const nlohmann::json note = nlohmann::json::parse(read_file(entry.path()));
      const std::int64_t time = note.at("unix_time").get<std::int64_t>();
      if (newest && time <= newest_time) continue;
      newest = RecoveryOffer{package,
                             entry.path(),
                             note.value("original", std::string()),
                             note.value("mesh_file", std::string()),
                             note.value("name", package.stem().string()),
                             note.value("time", local_time_text(std::time_t(time)))};
      newest_time = time;
    } catch (const std::exception& problem) {
      state.log.warning("Recovery note " + entry.path().string() + " ignored: " + problem.what());
    }
  }
  state.project.recovery_offer = newest;
}

bool recover_offered(AppState& state) {
  if (!state.project.recovery_offer) return false;
  const RecoveryOffer offer = *std::exchange(state.project.recovery_offer, std::nullopt);
  if (!open_project_file(state, offer.package, false)) return false;
  Document& document = *state.document;
  document.file.project = offer.original;
  if (offer.original.empty() && !offer.mesh_file.empty()) document.mesh.file = offer.mesh_file;
  document.file.saved_fingerprint = std::string();  // unsaved until the user saves it
  state.project.last_recovery = offer.package;
  state.log.info("Recovered unsaved work from " + offer.name + " (" + offer.time + ")" +
                 (offer.original.empty() ? "" : "; Save writes " + offer.original.string()));
  return true;
}

void discard_offered_recovery(AppState& state) {
  if (!state.project.recovery_offer) return;
  const RecoveryOffer offer = *std::exchange(state.project.recovery_offer, std::nullopt);
  std::error_code error;
  std::filesystem::remove(offer.note, error);
  std::filesystem::remove_all(offer.package, error);
  state.log.info("Discarded the recovery of " + offer.name);
}

}  // namespace a3d
