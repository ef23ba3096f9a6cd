// The Animate3D window: five panels around a 3D viewport, driven by AppState.
#pragma once

#include "app/cli.h"
#include "app/gui/app_state.h"

#include <filesystem>
#include <string>
#include <vector>

namespace a3d {

// Runs the window until the user quits, or for a screenshot request until the picture is
// written. Returns an ExitCode.
int run_gui(const GuiRequest& request, const std::filesystem::path& sample_mesh);

// Commands the panels issue.
// Loads a mesh and makes it the document; on failure logs the error, shows it in a popup
// and keeps the previous document. Returns whether the file was opened.
bool open_mesh(AppState& state, const std::filesystem::path& file);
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
// Binds a clip to the rig and plays it from its first frame; `name` is its file (or a name
// inside a project). Needs a rig. Returns whether it was installed.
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

// The heat map's data: `joint`'s skin weight at every vertex of the document's halfedge mesh
// (corner copies take their raw vertex's weight). Empty without a rig with weights or for a
// joint outside the skeleton; all zeros for a joint with no children, which moves nothing.
std::vector<float> joint_weight_scalars(const Document& document, int joint);

}  // namespace a3d
