// The Animate3D window: five panels around a 3D viewport, driven by AppState.
#pragma once

#include "app/cli/cli.h"
#include "app/gui/app_state.h"
#include "skeleton/joint_labels.h"

#include <glm/gtc/quaternion.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

// The character the window opens when no file is named: a mesh with its rig (skeleton and
// weights, both or neither) and its loop.
struct SampleCharacter {
  std::filesystem::path mesh;
  std::optional<std::filesystem::path> skeleton, weights, clip;
};
// The sample as installed in `assets` (share/animate3d/assets beside the executable's bin/):
// the mesh named whether or not it is there (opening it says so), the rest where present.
SampleCharacter sample_character(const std::filesystem::path& assets);

// Runs the window until the user quits, or for a screenshot request until the picture is
// written. Returns an ExitCode.
int run_gui(const GuiRequest& request, const SampleCharacter& sample);

// Commands the panels issue.
// Loads a mesh and makes it the document; on failure logs the error, shows it in a popup
// and keeps the previous document. Returns whether the file was opened.
bool open_mesh(AppState& state, const std::filesystem::path& file);
// Stands the view on this mesh axis (View > Up Axis; saved with the project) and frames the
// model again. The mesh's coordinates do not change.
void set_up_axis(AppState& state, UpAxis axis);
// The view turned to stand the document's up axis up (after an undo of View > Up Axis).
void follow_up_axis(AppState& state);
// Shows or hides one of the viewport's overlays.
void show_overlay(AppState& state, Overlay overlay, bool shown);
// Adds a line graph (OBJ `v`/`l` records) to the document's overlays; a bad file is logged
// and shown like a bad mesh. Returns whether it was added.
bool add_overlay_graph(AppState& state, const std::filesystem::path& file);
void remember_recent_file(AppState& state, const std::filesystem::path& file);

// Starts the pipeline on the document's mesh in the background with state.rig_params.
void start_rig(AppState& state);
void cancel_rig(AppState& state);
// Called every frame: installs a finished rig (if its document is still open) and logs it.
void collect_finished_rig(AppState& state);
bool rig_running(const AppState& state);
// What the window's drawing has to keep up with now (see frame_pacing.h). `unattended` runs
// (--screenshot, --script) draw on every pass unless a script asked for `pacing interactive`.
FrameDemand frame_demand(const AppState& state, bool unattended);
void select_joint(AppState& state, int joint);
// Selects the rig's joint of that name; without a rig or such a joint, logs an error naming
// it and keeps the selection. Returns whether it was selected.
bool select_joint_by_name(AppState& state, const std::string& name);

// Reads a .skel and its .weights and makes them the document's rig (the pipeline's
// intermediate results left empty). Weights that do not fit the mesh, or unreadable files,
// are logged and shown like a bad mesh, and the previous rig stays. Returns whether it loaded.
bool load_rig_files(AppState& state, const std::filesystem::path& skel,
                    const std::filesystem::path& weights);
// Makes a skeleton and its weights the document's rig (from files, a project or the library);
// `source` names where they came from in messages. Weights that do not fit the mesh are
// logged and shown, and the previous rig stays. Returns whether it was installed.
bool install_rig(AppState& state, Skeleton skeleton, SkinWeights weights,
                 const std::filesystem::path& source);
// Where the file's own skeleton (LoadedMesh::file_skeleton, the "artist skeleton" overlay) stands
// now: joints the rig shares with it (the same name and rest position: the file's rig taken as
// it is) where the animation has put them, the others at the file's rest pose.
std::vector<glm::dvec3> artist_joint_positions(const AppState& state);
// Makes the open file's own rig (animation/file_rig.h: its skeleton, skin weights and clips)
// the document's rig, and plays its first clip. Failures (no bones, vertices no bone weighs)
// are logged and shown like a bad mesh, and the previous rig stays. Returns whether it loaded.
bool use_file_rig(AppState& state);
// Adds a clip to the document's clips (app/gui/clip_list.h; named after `name`'s stem, made
// unique), makes it active and plays it from its first frame: one undoable step that replaces
// no clip. `name` is its file. Needs a rig. Returns whether it was installed.
bool install_clip(AppState& state, Clip clip, const std::filesystem::path& name);
// Reads an .a3d clip, binds it to the rig's skeleton (joints it lacks are logged as warnings)
// and plays it from its first frame. Needs a rig; failures are logged and shown like a bad mesh.
bool load_animation(AppState& state, const std::filesystem::path& clip);

// Playback. All of them re-pose the mesh when the frame or the method changes.
// Moves the current frame on by `seconds` of wall time at the clip's frame rate while playing:
// past the end of the range it wraps (loop) or stops at the last frame.
void advance_playback(AppState& state, double seconds);
void set_playing(AppState& state, bool playing);
// Jumps to `frame`, clamped to the clip's range; playback goes on or stays paused.
void set_playback_frame(AppState& state, double frame);
// Pauses and moves to the whole frame `delta` frames away (clamped to the range).
void step_playback_frame(AppState& state, int delta);
// Pauses and moves to the next (direction > 0) or previous key of the selected joint, or of
// any track without a selection. Returns whether there was one to go to.
bool jump_to_key(AppState& state, int direction);
void set_skinning_method(AppState& state, SkinningMethod method);
// The frames holding keys of `joint`'s track, or of every track for -1; ascending, unique.
std::vector<int> animation_key_frames(const Document& document, int joint);

// Evaluates the clip at the current frame with the pose edits over it and skins the mesh.
void pose_document(Document& document);
// Matches the clip's tracks to the rig's joints by name (after either changed) and poses it.
void rebind_animation(AppState& state);

// Editing. Every edit below goes through the document's history, so Undo takes it back
// exactly; a refused edit changes nothing, logs why (naming the joint or frame) and returns
// false. Joints are skeleton indices; -1 means "every joint" where that is said.
bool undo(AppState& state);  // false when there is nothing to undo
bool redo(AppState& state);
// "Undo Insert key" and the like for the Edit menu; "Undo" alone when there is none.
std::string undo_label(const AppState& state);
std::string redo_label(const AppState& state);
// The joint of that name, or -1 (logging `what` failed because of it).
int find_joint(AppState& state, const std::string& name, const std::string& what);

// The animation posing and keys go into. A rig without a clip gets a new, empty one, as the
// first key in Blender makes an action: 24 fps, frames 1-48, holding its ends. Needs a rig.
Animation& ensure_animation(AppState& state);

// Posing at the current frame. A joint's local rotation is the clip's value with the pose
// edits over it (identity without a clip).
glm::dquat joint_local_rotation(const AppState& state, int joint);
glm::dvec3 joint_rotation_degrees(const AppState& state, int joint);  // Euler XYZ
// A pose edit: the joint turned to `rotation` at the current (whole) frame, shown at once and
// kept until the frame changes or it is keyed. Starts a clip when the rig has none.
// `edits_before`: the pose edits to record as the state before (a drag's start, which its
// preview has since changed); null for the current ones.
bool set_joint_rotation(AppState& state, int joint, const glm::dquat& rotation,
                        const PoseEdits* edits_before = nullptr);
bool set_joint_rotation_degrees(AppState& state, int joint, const glm::dvec3& degrees);
// The same shown live while the gizmo drags, without a history entry: the drag's end records
// one edit with set_joint_rotation from the rotation it started at.
void preview_joint_rotation(AppState& state, int joint, const glm::dquat& rotation);
// Keys at the current whole frame from the pose shown (clip and pose edits): of `joint`, or of
// every joint for -1. The first key on a rig without a clip makes one (24 fps, 1-48, hold).
bool insert_key(AppState& state, int joint);
bool delete_key(AppState& state, int joint);  // at the current frame; -1: every track's
// The keys at `from` (of `joint`, or all for -1) moved to `to`.
bool move_key(AppState& state, int from, int to, int joint);
bool insert_frames(AppState& state, int at, int count);
bool remove_frames(AppState& state, int at, int count);

// Tab, Rig > Edit rest pose: the rig drawn and edited at rest (joints moved, deleted) or posed.
// The viewport's rig changes either way, so it bumps rig_revision whoever asks.
void set_rest_pose(AppState& state, bool at_rest);

// Fixing the rig at rest. Names are 1-64 of A-Z a-z 0-9 _ . - : and unique; the clip's track
// follows a renamed joint and goes with a deleted one. Edits that change bones (all but
// rename) carry the weights over at once and compute them again on the weights worker.
bool rename_joint(AppState& state, int joint, const std::string& name);
// What each joint of the document's skeleton is (skeleton/joint_labels.h), standing on the
// document's up axis; empty without a rig.
JointLabels document_joint_labels(const AppState& state, bool flip_sides = false);
// The same, kept in state.joint_labels and computed again only when the rig has changed.
const JointLabels& current_joint_labels(AppState& state);
// Renames every joint by a preset (generic, labels, mixamo) as one edit; the clip follows.
bool name_joints(AppState& state, const std::string& preset, bool flip_sides);
// `from`: where the joint was before a drag that previewed the move; null for where it is.
bool move_joint(AppState& state, int joint, const glm::dvec3& position,
                const glm::dvec3* from = nullptr);
void preview_joint_position(AppState& state, int joint, const glm::dvec3& position);
bool delete_joint(AppState& state, int joint);                // children reattach to its parent
bool split_bone(AppState& state, int joint);                  // the bone from its parent to it
bool reparent_joint(AppState& state, int joint, int parent);  // -1: a root; cycles refused

// The weights worker: started by rig edits; collected every frame like the rig.
void start_weights(AppState& state);
void collect_finished_weights(AppState& state);
bool weights_running(const AppState& state);

// The heat map's data: `joint`'s skin weight at every vertex of the document's halfedge mesh
// (corner copies take their raw vertex's weight). Empty without a rig with weights or for a
// joint outside the skeleton; all zeros for a joint with no children, which moves nothing.
std::vector<float> joint_weight_scalars(const Document& document, int joint);

}  // namespace a3d
