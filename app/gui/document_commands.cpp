// The document commands application.h declares: opening a mesh, the rig (made in the
// background, read from files, the file's own), clips and playback, the overlays, selection
// and the up axis. They work on AppState alone, without a window, so they are tested without one.
#include "app/gui/application.h"

#include "animation/clip_io.h"
#include "app/document/file_rig_import.h"
#include "app/gui/clip_list.h"
#include "app/gui/project_commands.h"
#include "engine/file_io.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace a3d {
namespace {

// Logged and shown as a modal, like a mesh that cannot be read; returns false for the caller.
bool report_failure(AppState& state, const std::string& message) {
  state.log.error(message);
  state.error_popup = message;
  return false;
}

// What the pipeline panel shows for weights read from a file: the counts, not the voxel-path
// measures (no solid to measure them in).
SkinWeightsReport describe_loaded_weights(const RawMesh& mesh, const Skeleton& skeleton,
                                          const SkinWeights& weights) {
  SkinWeightsReport report;
  for (const int children : skeleton.child_counts())
    if (children > 0) ++report.influences;
  long total = 0;
  for (const VertexInfluences& vertex : weights.vertices) {
    const int count = vertex.count();
    if (count >= 1) ++report.influence_histogram[std::size_t(count - 1)];
    total += count;
    report.max_influences = std::max(report.max_influences, count);
  }
  if (!weights.vertices.empty()) report.avg_influences = double(total) / weights.vertices.size();
  report.smoothness_energy = skin_weight_smoothness(mesh, weights);
  return report;
}

}  // namespace

// Evaluates the clip at the current frame and skins the mesh with it. Weights that do not fit
// the mesh (a rig made for another one) leave the surface at rest; the skeleton still moves.
void pose_document(Document& document) {
  if (!document.animation || !document.rig) return;
  Animation& animation = *document.animation;
  const Skeleton& skeleton = document.rig->skeleton;
  const Stopwatch watch;
  evaluate_pose(animation.bound, animation.frame, animation.pose);
  for (const auto& [joint, transform] : animation.pose_edits)
    if (joint >= 0 && std::size_t(joint) < animation.pose.local.size())
      animation.pose.local[std::size_t(joint)] = transform;
  const std::vector<glm::dmat4> transforms = compute_skinning_transforms(skeleton, animation.pose);
  animation.posed_joints = posed_joint_positions(skeleton, animation.pose);
  const SkinWeights& weights = document.rig->weights;
  const std::vector<glm::vec3>& rest = document.mesh.raw.positions;
  if (!weights.vertices.empty() && weights.vertices.size() == rest.size())
    animation.posed_positions = skin_positions(rest, weights, transforms, animation.method);
  else
    animation.posed_positions.clear();
  animation.skinning_ms = watch.elapsed_ms();
  ++animation.pose_revision;
}

// Matches the animation's tracks to the rig's (new) skeleton by name and poses it again.
void rebind_animation(AppState& state) {
  Document& document = *state.document;
  if (!document.animation || !document.rig) return;
  Animation& animation = *document.animation;
  std::vector<std::string> unknown;
  animation.bound = bind_clip(*animation.clip, document.rig->skeleton, &unknown);
  for (const std::string& name : unknown)
    state.log.warning(animation.file.filename().string() + ": the skeleton has no joint '" + name +
                      "'; its track is left out");
  pose_document(document);
}

void remember_recent_file(AppState& state, const std::filesystem::path& file) {
  state.recent_files.add(file);
  try {
    state.recent_files.save(state.settings_file);
  } catch (const std::exception& error) {
    state.log.warning(std::string("recent files not saved: ") + error.what());
  }
}

bool rig_running(const AppState& state) {
  return state.rig_task.worker.running();
}

namespace {

// The pipeline on the rig worker's thread: its result, progress and failure go to `shared`.
// With a template, the skeleton is labelled and conformed after the hierarchy, and the
// weights stage runs for the conformed joints.
struct RigTemplateRequest {
  std::optional<RigTemplate> rig_template;
  glm::dvec3 up{0.0, 1.0, 0.0};
  bool flip_sides = false;
};

void run_rig_job(RigTask::Shared& shared, const RawMesh& mesh, RigParams params,
                 const RigTemplateRequest& request, const std::atomic<bool>& cancel) {
  try {
    const bool weights = params.skin_weights;
    if (request.rig_template) params.skin_weights = false;
    const RigJob job{&mesh, params};
    Progress progress;
    progress.cancel_requested = &cancel;
    progress.on_update = [&shared](float overall) {
      const RigStageFraction at = rig_stage_at(overall);
      for (int stage = 0; stage < int(at.stage); ++stage)
        shared.progress[std::size_t(stage)].store(1.0f, std::memory_order_relaxed);
      shared.progress[std::size_t(at.stage)].store(at.fraction, std::memory_order_relaxed);
    };
    shared.result = job.Run(progress);
    if (request.rig_template) {
      RigResult& result = *shared.result;
      const Stopwatch conforming;
      JointLabels labels = label_joints(result.skeleton, {request.up, request.flip_sides});
      if (params.fingers == FingerMode::kAuto) label_fingers(result.skeleton, labels);
      result.skeleton =
          conform_to_template(result.skeleton, labels, *request.rig_template).skeleton;
      if (weights) {
        params.skin_weights = true;
        Progress weights_progress;
        weights_progress.cancel_requested = &cancel;
        weights_progress.on_update = [&shared](float fraction) {
          shared.progress[std::size_t(RigStage::kWeights)].store(fraction,
                                                                 std::memory_order_relaxed);
        };
        bind_rig_weights(mesh, params, result, weights_progress);
      }
      result.total_ms += conforming.elapsed_ms();
    }
  } catch (const Cancelled&) {
    shared.cancelled = true;
  } catch (const std::exception& error) {
    shared.error = error.what();
  }
}

// "Rigging man.off at automatic resolution, body parts 0,2...": what was asked for.
void log_rig_start(AppState& state) {
  std::string body;  // the parts the user chose, as `rig --body` takes them
  for (const int part : state.rig_params.body_parts)
    body += (body.empty() ? ", body parts " : ",") + std::to_string(part);
  state.log.info("Rigging " + state.document->mesh.file.filename().string() + " at " +
                 (state.rig_params.resolution == 0
                      ? std::string("automatic resolution")
                      : "resolution " + std::to_string(state.rig_params.resolution)) +
                 body + "...");
}

// Makes the pipeline's finished rig the document's, in place of the rig and the edits before.
void install_pipeline_rig(AppState& state, RigTask& task, RigTask::Shared& shared) {
  const RigResult& rig = *shared.result;
  // What the user waited, beside what the pipeline took: the window's own share shows.
  const double waited_ms = task.started.elapsed_ms();
  state.log.info(state.document->mesh.file.filename().string() + ": " +
                 std::to_string(rig.skeleton.joints.size()) + " joints, " +
                 std::to_string(rig.skeleton.bone_count()) + " bones from " +
                 std::to_string(rig.thinned.points.size()) + " skeleton points" +
                 (task.rig_template ? std::string(", conformed to the ") +
                                          rig_template_name(*task.rig_template) + " template,"
                                    : std::string()) +
                 " in " + std::to_string(int(rig.total_ms + 0.5)) + " ms (installed " +
                 std::to_string(int(waited_ms + 0.5)) + " ms after it started)");
  // One step of the history: undoing it brings back the rig before, under which the edits
  // recorded before it hold again.
  const int selected_before = state.selected_joint;
  state.document->history.push(
      make_rig_install("Rig " + state.document->mesh.file.filename().string(),
                       take_installed_rig(*state.document), selected_before));
  state.document->rig = std::move(shared.result);
  state.document->rig_params = task.params;
  state.document->rig_file.clear();
  state.document->skeleton_serial = ++state.document->last_skeleton_serial;
  state.document->part_joints_serial = state.document->skeleton_serial;
  state.document->weights_exact = true;
  if (state.document->animation) state.document->animation->pose_edits.clear();
  state.selected_joint = -1;
  ++state.rig_revision;
  // Where the shape guessed the up axis, the skeleton's body plan may know better.
  Document& document = *state.document;
  const UpAxisChoice up = choose_up_axis_by_labels(document.rig->skeleton, document.up_axis);
  if (up.axis != document.up_axis.axis) {
    document.up_axis = up;
    state.camera.set_up_axis(up.axis);
    state.frame_all_requested = true;
    state.log.info("Up axis " + std::string(up_axis_name(up.axis)) + ": " + up.evidence);
  }
  rebind_animation(state);
}

}  // namespace

void start_rig(AppState& state) {
  if (!state.document || rig_running(state)) return;
  const RigJob check{&state.document->mesh.raw, state.rig_params};
  if (const std::string problem = check.Validate(); !problem.empty()) {
    state.log.error("Cannot rig: " + problem);
    return;
  }
  RigTask& task = state.rig_task;
  task.shared = std::make_shared<RigTask::Shared>();
  task.document_revision = state.document_revision;
  task.params = state.rig_params;
  task.rig_template = state.rig_template;
  // The hands the fingers stage refines are found on the up axis the view stands the mesh on.
  task.params.up = up_vector(state.document->up_axis.axis);
  task.started.restart();
  const RigTemplateRequest request{state.rig_template, up_vector(state.document->up_axis.axis),
                                   state.joint_labels.flip_sides};
  // The worker gets its own copy of the mesh: the user may open another file meanwhile.
  task.worker.start([shared = task.shared, mesh = state.document->mesh.raw, params = task.params,
                     request](const std::atomic<bool>& cancel) {
    run_rig_job(*shared, mesh, params, request, cancel);
  });
  log_rig_start(state);
}

void cancel_rig(AppState& state) {
  if (rig_running(state)) state.rig_task.worker.request_cancel();
}

void collect_finished_rig(AppState& state) {
  RigTask& task = state.rig_task;
  if (!task.worker.finished()) return;
  task.worker.join();
  const std::shared_ptr<RigTask::Shared> shared = std::exchange(task.shared, nullptr);
  if (shared->cancelled) {
    state.log.warning("Rig cancelled; the previous skeleton stays.");
  } else if (!shared->error.empty()) {
    state.log.error("Rig failed: " + shared->error);
  } else if (!state.document || task.document_revision != state.document_revision) {
    state.log.info("A rig finished for a model that is no longer open; it was dropped.");
  } else {
    install_pipeline_rig(state, task, *shared);
  }
}

bool install_rig(AppState& state, Skeleton skeleton, SkinWeights weights,
                 const std::filesystem::path& source) {
  if (!state.document)
    return report_failure(state, "Cannot use " + source.string() + ": no model is open");
  Document& document = *state.document;
  if (const std::string problem =
          check_skin_weights(weights, skeleton, document.mesh.raw.positions.size());
      !problem.empty()) {
    return report_failure(state, source.string() + " does not fit " + document.mesh.file.string() +
                                     ": " + problem + "\n\nThe rig that was there stays.");
  }
  RigResult rig;
  rig.skeleton = std::move(skeleton);
  rig.weights = std::move(weights);
  rig.weights_report = describe_loaded_weights(document.mesh.raw, rig.skeleton, rig.weights);
  // One step of the history, as the pipeline's rig is.
  const int selected_before = state.selected_joint;
  document.history.push(make_rig_install("Use the rig of " + source.filename().string(),
                                         take_installed_rig(document), selected_before));
  document.rig = std::move(rig);
  document.rig_file = source;
  document.skeleton_serial = ++document.last_skeleton_serial;
  document.weights_exact = true;
  if (document.animation) document.animation->pose_edits.clear();
  state.selected_joint = -1;
  ++state.rig_revision;
  rebind_animation(state);
  return true;
}

bool load_rig_files(AppState& state, const std::filesystem::path& skel,
                    const std::filesystem::path& weights_file) {
  if (!state.document)
    return report_failure(state, "Cannot load " + skel.string() + ": no model is open");
  try {
    Skeleton skeleton = read_skeleton(skel);
    SkinWeights weights = read_skin_weights(weights_file, skeleton);
    const std::string counts =
        skel.filename().string() + ": " + std::to_string(skeleton.joints.size()) + " joints, " +
        std::to_string(skeleton.bone_count()) + " bones; " + weights_file.filename().string() +
        ": " + std::to_string(weights.vertices.size()) + " vertices weighted";
    if (!install_rig(state, std::move(skeleton), std::move(weights), weights_file)) return false;
    state.document->rig_file = skel;
    state.log.info(counts);
    return true;
  } catch (const TextFileError& error) {
    return report_failure(state, error.what());
  }
}

std::vector<glm::dvec3> artist_joint_positions(const AppState& state) {
  if (!state.document) return {};
  const Document& document = *state.document;
  const FileSkeleton& skeleton = document.mesh.file_skeleton;
  std::vector<glm::dvec3> at = skeleton.positions;
  const Animation* animation = document.animation ? &*document.animation : nullptr;
  if (!document.rig || !animation || state.edit_rest_pose ||
      animation->posed_joints.size() != document.rig->skeleton.joints.size())
    return at;
  const Skeleton& rig = document.rig->skeleton;
  const std::vector<std::string> names = file_joint_names(skeleton.names);
  const double same = 1e-6 * std::max(double(document.report.bbox.diagonal()), 1e-12);
  for (std::size_t j = 0; j < at.size(); ++j) {
    const int k = rig.find(names[j]);
    if (k >= 0 && glm::length(rig.joints[std::size_t(k)].position - at[j]) <= same)
      at[j] = animation->posed_joints[std::size_t(k)];
  }
  return at;
}

bool use_file_rig(AppState& state) {
  if (!state.document) return report_failure(state, "Cannot use the file's rig: no model is open");
  const LoadedMesh& mesh = state.document->mesh;
  try {
    // A project's mesh is its package's copy, not a file of that name.
    std::error_code error;
    const std::string_view bytes = std::filesystem::is_regular_file(mesh.file, error)
                                       ? std::string_view()
                                       : std::string_view(state.document->file.mesh_bytes);
    FileRig rig = read_file_rig(mesh.file, mesh.file_skeleton, mesh.raw.positions.size(), bytes);
    for (const std::string& warning : rig.warnings) state.log.warning(warning);
    const std::string counts = mesh.file.filename().string() + ": the file's rig, " +
                               std::to_string(rig.skeleton.joints.size()) + " joints, " +
                               std::to_string(rig.clips.size()) + " clips";
    if (!install_rig(state, std::move(rig.skeleton), std::move(rig.weights), mesh.file))
      return false;
    state.log.info(counts);
    // Every clip of the file joins the document's clips, each an undoable step beside the
    // clips already there; the first of them plays.
    const int first = int(state.document->clips.size());
    for (FileClip& named : rig.clips) {
      auto shared = std::make_shared<Clip>(std::move(named.clip));
      if (!add_clip(state, {named.name, shared, mesh.file}, "Use the file's clip " + named.name))
        return false;
    }
    if (!rig.clips.empty()) {
      switch_clip(state, first);
      set_playing(state, true);
    }
    return true;
  } catch (const Error& error) {
    return report_failure(state, error.what());
  }
}

bool install_clip(AppState& state, Clip clip, const std::filesystem::path& name) {
  if (!state.document || !state.document->rig) {
    return report_failure(state, "Cannot play " + name.string() +
                                     ": there is no skeleton to move (rig the model, or open it "
                                     "with --skel and --weights)");
  }
  // Added beside the clips there are, never over one: loading replaces no one's work.
  auto shared = std::make_shared<Clip>(std::move(clip));
  if (!add_clip(state, {name.stem().string(), shared, name},
                "Open clip " + name.filename().string()))
    return false;
  set_playing(state, true);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", shared->frame_rate);
  state.log.info(name.filename().string() + ": " + std::to_string(shared->tracks.size()) +
                 " tracks, " + std::to_string(shared->key_count()) + " keys, frames " +
                 std::to_string(shared->first_frame) + "-" + std::to_string(shared->last_frame) +
                 " at " + rate + " fps");
  return true;
}

bool load_animation(AppState& state, const std::filesystem::path& file) {
  if (!state.document || !state.document->rig) return install_clip(state, Clip{}, file);
  try {
    return install_clip(state, read_clip(file), file);
  } catch (const TextFileError& error) {
    return report_failure(state, error.what());
  }
}

void advance_playback(AppState& state, double seconds) {
  if (!state.document || !state.document->animation) return;
  Animation& animation = *state.document->animation;
  if (!animation.playing || !(seconds > 0.0)) return;
  const Clip& clip = *animation.clip;
  double frame = animation.frame + seconds * clip.frame_rate;
  if (animation.loop) {
    // One period is the whole range plus the span from the last frame back to the first, so
    // a cycling clip loops without a repeated or a skipped frame.
    const double period = clip.frame_count();
    frame = clip.first_frame + std::fmod(frame - clip.first_frame, period);
    if (frame < clip.first_frame) frame += period;
  } else if (frame >= clip.last_frame) {
    frame = clip.last_frame;
    animation.playing = false;
  }
  if (frame != animation.frame) animation.pose_edits.clear();
  animation.frame = frame;
  pose_document(*state.document);
}

void show_overlay(AppState& state, Overlay overlay, bool shown) {
  switch (overlay) {
    case Overlay::kThinned:
      state.skeleton_style.thinned = shown;
      break;
    case Overlay::kPruned:
      state.skeleton_style.pruned = shown;
      break;
    case Overlay::kControl:
      state.skeleton_style.control = shown;
      break;
    case Overlay::kGraph:
      state.skeleton_style.graphs = shown;
      break;
    case Overlay::kArtist:
      state.skeleton_style.artist = shown;
      break;
    case Overlay::kWireframe:
      state.viewport_style.wireframe = shown;
      break;
    case Overlay::kXray:
      state.viewport_style.xray = shown;
      break;
    case Overlay::kWeights:
      state.viewport_style.weights = shown;
      break;
  }
}

void set_playing(AppState& state, bool playing) {
  if (!state.document || !state.document->animation) return;
  Animation& animation = *state.document->animation;
  // Play at the end of a clip that does not loop starts it over, as a media player does.
  if (playing && !animation.playing && !animation.loop &&
      animation.frame >= animation.clip->last_frame)
    set_playback_frame(state, animation.clip->first_frame);
  animation.playing = playing;
}

void set_playback_frame(AppState& state, double frame) {
  if (!state.document || !state.document->animation || !std::isfinite(frame)) return;
  Animation& animation = *state.document->animation;
  frame =
      std::clamp(frame, double(animation.clip->first_frame), double(animation.clip->last_frame));
  if (frame == animation.frame) return;
  animation.frame = frame;
  animation.pose_edits.clear();  // unkeyed pose edits belong to the frame they were made at
  pose_document(*state.document);
}

void step_playback_frame(AppState& state, int delta) {
  if (!state.document || !state.document->animation || delta == 0) return;
  set_playing(state, false);
  const double frame = state.document->animation->frame;
  // From between two frames, one step lands on the nearer whole frame in that direction.
  const double whole = delta > 0 ? std::floor(frame + 1e-9) : std::ceil(frame - 1e-9);
  set_playback_frame(state, whole + delta);
}

bool jump_to_key(AppState& state, int direction) {
  if (!state.document || !state.document->animation || direction == 0) return false;
  const double frame = state.document->animation->frame;
  const std::vector<int> keys = animation_key_frames(*state.document, state.selected_joint);
  std::optional<int> target;
  if (direction > 0) {
    const auto next =
        std::find_if(keys.begin(), keys.end(), [&](int key) { return key > frame + 1e-9; });
    if (next != keys.end()) target = *next;
  } else {
    const auto previous =
        std::find_if(keys.rbegin(), keys.rend(), [&](int key) { return key < frame - 1e-9; });
    if (previous != keys.rend()) target = *previous;
  }
  if (!target) return false;
  set_playing(state, false);
  set_playback_frame(state, *target);
  return true;
}

void set_skinning_method(AppState& state, SkinningMethod method) {
  if (!state.document || !state.document->animation) return;
  if (state.document->animation->method == method) return;
  state.document->animation->method = method;
  pose_document(*state.document);
}

std::vector<int> animation_key_frames(const Document& document, int joint) {
  std::vector<int> frames;
  if (!document.animation) return frames;
  const Animation& animation = *document.animation;
  for (std::size_t t = 0; t < animation.clip->tracks.size(); ++t) {
    const int track_joint =
        t < animation.bound.joint_of_track.size() ? animation.bound.joint_of_track[t] : -1;
    if (joint >= 0 && track_joint != joint) continue;
    for (const Key& key : animation.clip->tracks[t].keys) frames.push_back(key.frame);
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

bool add_overlay_graph(AppState& state, const std::filesystem::path& file) {
  if (!state.document) return false;
  try {
    Document::OverlayGraph overlay{file, read_line_graph(file)};
    state.log.info(file.filename().string() + ": " + std::to_string(overlay.graph.points.size()) +
                   " points, " + std::to_string(overlay.graph.edges.size()) +
                   " edges shown beside the model");
    state.document->graphs.push_back(std::move(overlay));
    ++state.rig_revision;
    return true;
  } catch (const TextFileError& error) {
    state.log.error(error.what());
    state.error_popup = error.what();
    return false;
  }
}

void set_rest_pose(AppState& state, bool at_rest) {
  state.edit_rest_pose = at_rest;
  ++state.rig_revision;
}

void select_joint(AppState& state, int joint) {
  state.renaming_joint = -1;
  if (state.selected_joint == joint) return;
  state.selected_joint = joint;
  ++state.rig_revision;
}

bool select_joint_by_name(AppState& state, const std::string& name) {
  if (!state.document || !state.document->rig) {
    state.log.error("Cannot select joint '" + name + "': there is no skeleton");
    return false;
  }
  const int joint = state.document->rig->skeleton.find(name);
  if (joint < 0) {
    state.log.error("Cannot select joint '" + name + "': the skeleton has no joint of that name");
    return false;
  }
  select_joint(state, joint);
  return true;
}

std::vector<float> joint_weight_scalars(const Document& document, int joint) {
  if (!document.rig || joint < 0 || joint >= int(document.rig->skeleton.joints.size())) return {};
  const std::vector<VertexInfluences>& influences = document.rig->weights.vertices;
  if (influences.empty()) return {};
  std::vector<float> scalars;
  scalars.reserve(document.mesh.raw_vertex_of.size());
  for (const int raw : document.mesh.raw_vertex_of) {
    float weight = 0.0f;
    if (raw >= 0 && std::size_t(raw) < influences.size()) {
      const VertexInfluences& vertex = influences[std::size_t(raw)];
      for (int slot = 0; slot < kMaxInfluences; ++slot)
        if (vertex.joint[std::size_t(slot)] == joint) weight += vertex.weight[std::size_t(slot)];
    }
    scalars.push_back(weight);
  }
  return scalars;
}

void set_up_axis(AppState& state, UpAxis axis) {
  if (!state.document) return;
  Document& document = *state.document;
  if (document.up_axis.axis != axis) {  // saved with the document: a step of its history
    const UpAxisChoice before = document.up_axis;
    document.up_axis = {axis, "user", "chosen in View > Up Axis"};
    document.history.push(make_up_axis_change(before, document.up_axis));
  } else if (document.up_axis.source != "user") {
    document.up_axis = {axis, "user", "chosen in View > Up Axis"};
  }
  follow_up_axis(state);
}

void follow_up_axis(AppState& state) {
  const UpAxis axis = state.document->up_axis.axis;
  if (state.camera.up_axis() == axis) return;
  state.camera.set_up_axis(axis);
  state.joint_labels.rig_revision = -1;  // heads and feet are found along the up axis
  state.frame_all_requested = true;      // the old view's angles look at the model from elsewhere
  state.document->file.fingerprint_stale = true;
}

bool open_mesh(AppState& state, const std::filesystem::path& file) {
  const Stopwatch watch;
  try {
    Document document;
    document.mesh = load_mesh(file);
    // Kept so that Save As can copy the mesh into a package byte for byte.
    document.file.mesh_bytes = read_file(file);
    document.file.mesh_side_files = read_mesh_side_files(file, document.file.mesh_bytes);
    document.report = compute_mesh_report(document.mesh.raw);
    document.up_axis = document.mesh.up_axis;
    state.camera.set_up_axis(document.up_axis.axis);
    document.load_ms = watch.elapsed_ms();
    for (const auto& warning : document.mesh.warnings) state.log.warning(warning);
    state.log.info(file.filename().string() + ": " + std::to_string(document.report.vertices) +
                   " vertices, " + std::to_string(document.report.faces) + " faces, " +
                   std::to_string(document.report.components) + " component(s), read in " +
                   std::to_string(int(document.load_ms + 0.5)) + " ms");
    state.document = std::move(document);
    ++state.document_revision;
    ++state.rig_revision;
    state.selected_joint = -1;
    state.frame_all_requested = true;
    remember_recent_file(state, file);
    // One of our own exports brings our rig and clips back (docs/formats.md).
    if (!state.document->mesh.file_skeleton.empty() &&
        is_animate3d_gltf(state.document->file.mesh_bytes)) {
      state.log.info(file.filename().string() +
                     " was written by Animate3D: its rig and clips are taken as they are");
      use_file_rig(state);
    }
    return true;
  } catch (const std::runtime_error& error) {  // MeshReadError, or FileError re-reading it
    state.log.error(error.what());
    state.error_popup = std::string(error.what()) +
                        (state.document ? "\n\nThe model that was open stays open." : "");
    return false;
  }
}

}  // namespace a3d
