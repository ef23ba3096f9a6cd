// File > Import Motion...: a BVH capture put onto the document's rig. Opening the file reads it
// and matches its joints to ours (app/retarget_command.h); the dialog shows that mapping as a
// table the user may change (any of our joints to any capture joint, or to none); Apply makes
// the clip and plays it as the document's animation (one edit of the clip, like loading one).
#pragma once

#include "app/gui/app_state.h"

#include <filesystem>

namespace a3d {

// Reads the capture and opens the dialog with the automatic mapping. On a bad file or a
// document without a rig it logs the error, shows it, and returns false.
bool open_motion_import(AppState& state, const std::filesystem::path& bvh);
// Our joint `joint` follows capture joint `source` (-1: none); the preview is made again.
void choose_motion_source(AppState& state, int joint, int source);
// Retargets with the table's choices and installs the clip, playing from its first frame.
bool apply_motion_import(AppState& state);
void draw_motion_import_dialog(AppState& state);

}  // namespace a3d
