// The editing commands of application.h: posing, keys, frames, rig fixes, undo and redo, and
// the weights worker that follows rig edits.
#include "app/gui/application.h"

#include "app/gui/clip_list.h"

#include "skeleton/fingers.h"
#include "skeleton/skeleton_edit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>

namespace a3d {
namespace {

bool refuse(AppState& state, const std::string& message) {
  state.log.error(message);
  return false;
}

bool has_rig(AppState& state, const std::string& what) {
  if (state.document && state.document->rig) return true;
  return refuse(state, "Cannot " + what + ": there is no skeleton (rig the model first)");
}

bool valid_joint(AppState& state, int joint, const std::string& what) {
  if (!has_rig(state, what)) return false;
  if (joint >= 0 && joint < int(state.document->rig->skeleton.joints.size())) return true;
  return refuse(state, "Cannot " + what + ": no joint is selected");
}

const std::string& joint_name(const AppState& state, int joint) {
  return state.document->rig->skeleton.joints[std::size_t(joint)].name;
}

int current_whole_frame(const Animation& animation) {
  return int(std::lround(animation.frame));
}

// After a step of the history or an edit: the clip bound again, the mesh posed, the view
// told, and weights that are a stand-in computed again.
void refresh_after_edit(AppState& state, bool rig_changed) {
  Document& document = *state.document;
  if (document.rig && (state.selected_joint < -1 ||
                       state.selected_joint >= int(document.rig->skeleton.joints.size())))
    state.selected_joint = -1;
  rebind_animation(state);
  follow_up_axis(state);  // a step of View > Up Axis turns the view with it
  if (rig_changed) ++state.rig_revision;
  if (!document.weights_exact && !weights_running(state)) start_weights(state);
}

std::vector<std::string> track_names(AppState& state, int joint) {
  if (joint >= 0) return {joint_name(state, joint)};
  return {};
}

bool run_clip_command(AppState& state, std::unique_ptr<ClipCommand> command,
                      const PoseEdits& pose_after) {
  Animation& animation = *state.document->animation;
  const std::string problem = command->check(*animation.clip);
  if (!problem.empty()) return refuse(state, "Cannot " + command->name() + ": " + problem);
  PoseEdits before = animation.pose_edits;
  command->apply(*animation.clip);
  animation.pose_edits = pose_after;
  state.log.info(command->name());
  state.document->history.push(make_clip_change(std::move(command), std::move(before), pose_after));
  refresh_after_edit(state, false);
  return true;
}

RigSnapshot snapshot_rig(const Document& document) {
  RigSnapshot snapshot;
  snapshot.skeleton = document.rig->skeleton;
  snapshot.weights = document.rig->weights;
  snapshot.weights_report = document.rig->weights_report;
  snapshot.serial = document.skeleton_serial;
  snapshot.weights_exact = document.weights_exact;
  for (const DocumentClip& clip : document.clips) snapshot.clips.push_back(*clip.clip);
  return snapshot;
}

// One rig edit made and recorded. `bones_changed`: the weights are carried over and computed
// again; else (a rename) they stay as they are.
bool apply_skeleton_edit(AppState& state, const std::string& name, const std::string& problem,
                         const SkeletonEdit& edit, bool bones_changed,
                         const std::function<void(Clip&)>& fix_clip = {}) {
  if (!problem.empty()) {
    std::string verb = name;
    verb[0] = char(std::tolower(static_cast<unsigned char>(verb[0])));
    return refuse(state, "Cannot " + verb + ": " + problem);
  }
  Document& document = *state.document;
  RigSnapshot before = snapshot_rig(document);
  const int selected_before = state.selected_joint;
  if (bones_changed) {
    document.rig->weights = remap_skin_weights(document.rig->weights, document.rig->skeleton, edit);
    document.weights_exact = false;
    document.skeleton_serial = ++document.last_skeleton_serial;
  }
  document.rig->skeleton = edit.skeleton;
  // Every clip's tracks follow the joints they name, not only the one playing.
  if (fix_clip)
    for (DocumentClip& clip : document.clips) fix_clip(*clip.clip);
  if (document.animation)
    document.animation->pose_edits.clear();  // indexed by joint, which the edit may renumber
  state.selected_joint = edit.focus;
  document.history.push(make_rig_change(name, std::move(before), snapshot_rig(document),
                                        selected_before, state.selected_joint));
  state.log.info(name);
  refresh_after_edit(state, true);
  return true;
}

}  // namespace

Animation& ensure_animation(AppState& state) {
  Document& document = *state.document;
  if (!document.animation) {
    // A step of its own: the keys that follow go into it, and undoing past them removes it.
    add_clip(state, {"clip", std::make_shared<Clip>(), {}}, "New clip: 24 fps, frames 1-48");
  }
  return *document.animation;
}

bool undo(AppState& state) {
  if (!state.document || !state.document->history.can_undo())
    return refuse(state, "Nothing to undo");
  const std::string name = state.document->history.undo_name();
  state.document->history.undo(*state.document, state.selected_joint);
  state.log.info("Undo " + name);
  refresh_after_edit(state, true);
  return true;
}

bool redo(AppState& state) {
  if (!state.document || !state.document->history.can_redo())
    return refuse(state, "Nothing to redo");
  const std::string name = state.document->history.redo_name();
  state.document->history.redo(*state.document, state.selected_joint);
  state.log.info("Redo " + name);
  refresh_after_edit(state, true);
  return true;
}

std::string undo_label(const AppState& state) {
  const std::string name = state.document ? state.document->history.undo_name() : "";
  return name.empty() ? "Undo" : "Undo " + name;
}

std::string redo_label(const AppState& state) {
  const std::string name = state.document ? state.document->history.redo_name() : "";
  return name.empty() ? "Redo" : "Redo " + name;
}

int find_joint(AppState& state, const std::string& name, const std::string& what) {
  if (!has_rig(state, what)) return -1;
  const int joint = state.document->rig->skeleton.find(name);
  if (joint < 0) refuse(state, "Cannot " + what + ": the skeleton has no joint '" + name + "'");
  return joint;
}

glm::dquat joint_local_rotation(const AppState& state, int joint) {
  if (!state.document || !state.document->animation) return {1.0, 0.0, 0.0, 0.0};
  const Pose& pose = state.document->animation->pose;
  if (joint < 0 || std::size_t(joint) >= pose.local.size()) return {1.0, 0.0, 0.0, 0.0};
  return pose.local[std::size_t(joint)].rotation;
}

glm::dvec3 joint_rotation_degrees(const AppState& state, int joint) {
  return euler_degrees_from_rotation(joint_local_rotation(state, joint));
}

void preview_joint_rotation(AppState& state, int joint, const glm::dquat& rotation) {
  if (!state.document || !state.document->rig || joint < 0 ||
      joint >= int(state.document->rig->skeleton.joints.size()))
    return;
  Animation& animation = ensure_animation(state);
  set_playing(state, false);
  JointTransform transform = std::size_t(joint) < animation.pose.local.size()
                                 ? animation.pose.local[std::size_t(joint)]
                                 : JointTransform{};
  transform.rotation = glm::normalize(rotation);
  animation.pose_edits[joint] = transform;
  pose_document(*state.document);
}

bool set_joint_rotation(AppState& state, int joint, const glm::dquat& rotation,
                        const PoseEdits* edits_before) {
  if (!valid_joint(state, joint, "rotate")) return false;
  if (!std::isfinite(rotation.w) || !std::isfinite(rotation.x) || !std::isfinite(rotation.y) ||
      !std::isfinite(rotation.z) || glm::length(rotation) < 1e-9)
    return refuse(state, "Cannot rotate '" + joint_name(state, joint) + "': not a rotation");
  Animation& animation = ensure_animation(state);
  set_playing(state, false);
  // Pose edits live on whole frames, where keys go.
  set_playback_frame(state, current_whole_frame(animation));
  PoseEdits before = edits_before ? *edits_before : animation.pose_edits;
  preview_joint_rotation(state, joint, rotation);
  state.document->history.push(make_pose_change("Rotate " + joint_name(state, joint),
                                                animation.frame, std::move(before),
                                                animation.pose_edits));
  return true;
}

bool set_joint_rotation_degrees(AppState& state, int joint, const glm::dvec3& degrees) {
  return set_joint_rotation(state, joint, rotation_from_euler_degrees(degrees));
}

bool insert_key(AppState& state, int joint) {
  if (joint >= 0 ? !valid_joint(state, joint, "insert a key") : !has_rig(state, "insert a key"))
    return false;
  Animation& animation = ensure_animation(state);
  set_playing(state, false);
  set_playback_frame(state, current_whole_frame(animation));
  const Skeleton& skeleton = state.document->rig->skeleton;
  std::vector<InsertKeys::Entry> entries;
  PoseEdits after = animation.pose_edits;
  for (int j = 0; j < int(skeleton.joints.size()); ++j) {
    if (joint >= 0 && j != joint) continue;
    entries.push_back({skeleton.joints[std::size_t(j)].name, animation.pose.local[std::size_t(j)]});
    after.erase(j);  // keyed: the clip now gives this pose
  }
  return run_clip_command(
      state, std::make_unique<InsertKeys>(current_whole_frame(animation), std::move(entries)),
      after);
}

bool delete_key(AppState& state, int joint) {
  if (joint >= 0 ? !valid_joint(state, joint, "delete a key") : !has_rig(state, "delete a key"))
    return false;
  if (!state.document->animation) return refuse(state, "Cannot delete a key: there is no clip");
  Animation& animation = *state.document->animation;
  return run_clip_command(
      state,
      std::make_unique<DeleteKeys>(current_whole_frame(animation), track_names(state, joint)),
      animation.pose_edits);
}

bool move_key(AppState& state, int from, int to, int joint) {
  if (joint >= 0 ? !valid_joint(state, joint, "move keys") : !has_rig(state, "move keys"))
    return false;
  if (!state.document->animation) return refuse(state, "Cannot move keys: there is no clip");
  return run_clip_command(state,
                          std::make_unique<MoveKeys>(from, to - from, track_names(state, joint)),
                          state.document->animation->pose_edits);
}

bool insert_frames(AppState& state, int at, int count) {
  if (!has_rig(state, "insert frames")) return false;
  const PoseEdits edits = ensure_animation(state).pose_edits;
  return run_clip_command(state, std::make_unique<InsertFrames>(at, count), edits);
}

bool remove_frames(AppState& state, int at, int count) {
  if (!has_rig(state, "remove frames")) return false;
  if (!state.document->animation) return refuse(state, "Cannot remove frames: there is no clip");
  if (!run_clip_command(state, std::make_unique<RemoveFrames>(at, count), {})) return false;
  // The range may have shrunk past the current frame.
  const Clip& clip = *state.document->animation->clip;
  set_playback_frame(state, std::clamp(state.document->animation->frame, double(clip.first_frame),
                                       double(clip.last_frame)));
  return true;
}

bool rename_joint(AppState& state, int joint, const std::string& name) {
  if (!valid_joint(state, joint, "rename")) return false;
  const std::string old = joint_name(state, joint);
  SkeletonEdit edit;
  const std::string problem = rename_joint(state.document->rig->skeleton, joint, name, edit);
  if (problem.empty() && old == name) return true;
  edit.focus = state.selected_joint;  // a rename leaves the selection alone
  return apply_skeleton_edit(state, "Rename " + old + " to " + name, problem, edit, false,
                             [&](Clip& clip) { rename_track(clip, old, name); });
}

JointLabels document_joint_labels(const AppState& state, bool flip_sides) {
  if (!state.document || !state.document->rig) return {};
  const Skeleton& skeleton = state.document->rig->skeleton;
  JointLabels labels =
      label_joints(skeleton, {up_vector(state.document->up_axis.axis), flip_sides});
  if (state.document->rig_params.fingers == FingerMode::kAuto) label_fingers(skeleton, labels);
  return labels;
}

const JointLabels& current_joint_labels(AppState& state) {
  auto& cache = state.joint_labels;
  if (cache.rig_revision != state.rig_revision) {
    cache.labels = document_joint_labels(state, cache.flip_sides);
    cache.rig_revision = state.rig_revision;
  }
  return cache.labels;
}

bool name_joints(AppState& state, const std::string& preset, bool flip_sides) {
  if (!state.document || !state.document->rig)
    return refuse(state, "Cannot name joints: there is no skeleton");
  // The sides the names were given by are the ones the labels show from now on.
  state.joint_labels.flip_sides = flip_sides;
  state.joint_labels.rig_revision = -1;
  const Skeleton& skeleton = state.document->rig->skeleton;
  std::vector<std::string> names;
  try {
    names = preset_joint_names(skeleton, document_joint_labels(state, flip_sides), preset);
  } catch (const Error& error) {  // an unknown preset
    return refuse(state, std::string("Cannot name joints: ") + error.what());
  }
  std::vector<std::pair<std::string, std::string>> renamed;
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] != skeleton.joints[j].name) renamed.push_back({skeleton.joints[j].name, names[j]});
  if (renamed.empty()) return true;
  SkeletonEdit edit;
  const std::string problem = rename_joints(skeleton, names, edit);
  edit.focus = state.selected_joint;
  return apply_skeleton_edit(state, "Name joints (" + preset + ")", problem, edit, false,
                             [&](Clip& clip) { rename_tracks(clip, renamed); });
}

void preview_joint_position(AppState& state, int joint, const glm::dvec3& position) {
  if (!state.document || !state.document->rig || joint < 0 ||
      joint >= int(state.document->rig->skeleton.joints.size()))
    return;
  state.document->rig->skeleton.joints[std::size_t(joint)].position = position;
  ++state.rig_revision;
  pose_document(*state.document);
}

bool move_joint(AppState& state, int joint, const glm::dvec3& position, const glm::dvec3* from) {
  if (!valid_joint(state, joint, "move a joint")) return false;
  if (from) state.document->rig->skeleton.joints[std::size_t(joint)].position = *from;
  SkeletonEdit edit;
  const std::string problem = move_joint(state.document->rig->skeleton, joint, position, edit);
  return apply_skeleton_edit(state, "Move " + joint_name(state, joint), problem, edit, true);
}

bool delete_joint(AppState& state, int joint) {
  if (!valid_joint(state, joint, "delete a joint")) return false;
  const std::string name = joint_name(state, joint);
  SkeletonEdit edit;
  const std::string problem = delete_joint(state.document->rig->skeleton, joint, edit);
  return apply_skeleton_edit(state, "Delete " + name, problem, edit, true,
                             [&](Clip& clip) { remove_track(clip, name); });
}

bool split_bone(AppState& state, int joint) {
  if (!valid_joint(state, joint, "split a bone")) return false;
  const std::string name = joint_name(state, joint);
  SkeletonEdit edit;
  const std::string problem = split_bone(state.document->rig->skeleton, joint, edit);
  return apply_skeleton_edit(state, "Split the bone of " + name, problem, edit, true);
}

bool reparent_joint(AppState& state, int joint, int parent) {
  if (!valid_joint(state, joint, "reparent")) return false;
  const std::string name = joint_name(state, joint);
  SkeletonEdit edit;
  const std::string problem = reparent_joint(state.document->rig->skeleton, joint, parent, edit);
  return apply_skeleton_edit(
      state, "Parent " + name + " to " + (parent >= 0 ? joint_name(state, parent) : "nothing"),
      problem, edit, true);
}

bool weights_running(const AppState& state) {
  return state.weights_task.worker.running() || state.weights_task.shared != nullptr;
}

void start_weights(AppState& state) {
  if (!state.document || !state.document->rig) return;
  WeightsTask& task = state.weights_task;
  if (task.worker.running()) {
    // Worker::start would wait for it: ask it to stop and start over once it has.
    task.worker.request_cancel();
    task.restart_pending = true;
    return;
  }
  Document& document = *state.document;
  if (document.rig->skeleton.bone_count() == 0) {
    document.rig->weights = {};
    document.weights_exact = true;
    state.log.warning("The skeleton has no bone left: the surface stays at rest");
    return;
  }
  task.shared = std::make_shared<WeightsTask::Shared>();
  task.document_revision = state.document_revision;
  task.serial = document.skeleton_serial;
  task.restart_pending = false;
  task.started.restart();
  // The rig's own solid for the weights, unless they had a finer one of their own.
  std::optional<BodySolid> body;
  if (!document.rig->body.solid.inside.empty()) {
    body = document.rig->body;
    body->solid = document.rig->binding_solid();
  }
  task.worker.start([shared = task.shared, mesh = document.mesh.raw,
                     skeleton = document.rig->skeleton, body = std::move(body),
                     params = document.rig_params](const std::atomic<bool>& cancel) mutable {
    try {
      Progress voxel_progress;
      voxel_progress.cancel_requested = &cancel;
      voxel_progress.on_update = [&shared](float f) { shared->voxelize_progress.store(f); };
      if (!body) {
        shared->body = voxelize_for_rig(mesh, params, voxel_progress);
        body = shared->body;
      }
      shared->voxelize_progress.store(1.0f);
      Progress progress;
      progress.cancel_requested = &cancel;
      progress.on_update = [&shared](float f) { shared->weights_progress.store(f); };
      SkinWeightsParams weights = params.weights;
      weights.threads = params.threads;  // as the pipeline's own weights stage
      shared->weights =
          bind_skin(mesh, *body, body->solid, skeleton, weights, progress, &shared->report);
      shared->weights_progress.store(1.0f);
    } catch (const Cancelled&) {
      shared->cancelled = true;
    } catch (const std::exception& error) {
      shared->error = error.what();
    }
  });
  state.log.info("Computing skin weights for the edited skeleton...");
}

void collect_finished_weights(AppState& state) {
  WeightsTask& task = state.weights_task;
  if (!task.worker.finished()) return;
  task.worker.join();
  const std::shared_ptr<WeightsTask::Shared> shared = std::exchange(task.shared, nullptr);
  const bool same_document = state.document && task.document_revision == state.document_revision;
  if (!same_document) return;
  Document& document = *state.document;
  if (shared->body && document.rig && document.rig->body.solid.inside.empty()) {
    // Kept, so the next edit does not voxelize again.
    document.rig->body = std::move(*shared->body);
    document.rig->grid = document.rig->body.solid.grid;
  }
  if (task.restart_pending) {
    start_weights(state);
    return;
  }
  if (shared->cancelled) return;
  if (!shared->error.empty()) {
    state.log.error("Skin weights failed: " + shared->error);
    return;
  }
  document.history.weights_ready(task.serial, shared->weights, shared->report);
  if (document.rig && task.serial == document.skeleton_serial && !document.weights_exact) {
    document.rig->weights = std::move(shared->weights);
    document.rig->weights_report = shared->report;
    document.weights_exact = true;
    ++state.rig_revision;
    pose_document(document);
    const double ms = task.started.elapsed_ms();
    state.log.info("Skin weights computed again in " + std::to_string(int(ms + 0.5)) + " ms");
  } else if (document.rig && !document.weights_exact) {
    start_weights(state);  // the skeleton moved on (an undo, say) while they were computed
  }
}

}  // namespace a3d
