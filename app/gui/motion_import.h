// File > Import Motion...: a BVH capture, or a clip of an animated scene file (glTF, FBX,
// COLLADA, .x, .smd, .ms3d with a skeleton), put onto the document's rig. Opening the file
// reads it and matches its joints to ours (app/retarget_command.h); the dialog lists a scene
// file's clips to pick from and shows the mapping as a table the user may change (any of our
// joints to any capture joint, or to none), with the chains nothing drives; Apply makes the
// clip and plays it as the document's animation (one edit of the clip, like loading one). A
// motion whose body plan is not the rig's (a biped onto a quadruped) is applied only once the
// user has said so.
#pragma once

#include "app/gui/app_state.h"

#include <filesystem>

namespace a3d {

// Reads the capture and opens the dialog with the automatic mapping. On a bad file or a
// document without a rig it logs the error, shows it, and returns false.
bool open_motion_import(AppState& state, const std::filesystem::path& file);
// Picks clip `index` of a scene file's (0-based, as `info` lists them); the mapping starts over.
bool choose_motion_clip(AppState& state, int index);
// The user's answer to "the body plans differ": retarget anyway.
void force_motion_import(AppState& state);
// Our joint `joint` follows capture joint `source` (-1: none); the preview is made again.
void choose_motion_source(AppState& state, int joint, int source);
// Retargets with the table's choices and installs the clip, playing from its first frame.
// Refused while the body plans differ and the user has not forced it.
bool apply_motion_import(AppState& state);
void draw_motion_import_dialog(AppState& state);

}  // namespace a3d
