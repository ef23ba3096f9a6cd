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

// The heat map's data: `joint`'s skin weight at every vertex of the document's halfedge mesh
// (corner copies take their raw vertex's weight). Empty without a rig with weights or for a
// joint outside the skeleton; all zeros for a joint with no children, which moves nothing.
std::vector<float> joint_weight_scalars(const Document& document, int joint);

}  // namespace a3d
