// File > Import Motion...: a BVH capture, or a clip of an animated scene file (glTF, FBX,
// COLLADA, .x, .smd, .ms3d with a skeleton), put onto the document's rig. Opening the file
// reads it and matches its joints to ours (app/document/retarget_command.h); the dialog lists a
// scene file's clips to pick from and shows the mapping as a table the user may change (any of our
// joints to any capture joint, or to none), with the chains nothing drives; Apply makes the
// clip and plays it. Where the active clip has keys, Apply asks first: add the motion as a new
// clip, replace the current clip's keys, or cancel; nothing replaces keys unasked. Either
// choice is one step of the document's history. A motion whose body plan is not the rig's (a
// biped onto a quadruped) is applied only once the user has said so.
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
// Where Apply puts the motion: asked (kAsk: where the active clip has keys the dialog asks,
// else it goes in without asking: a new clip, or over an empty active one), a new clip (named
// after the file, made unique), or over the active clip's keys.
enum class MotionTarget { kAsk, kNewClip, kReplace };
// Retargets with the table's choices and installs the clip, playing from its first frame.
// Refused while the body plans differ and the user has not forced it. With kAsk over a clip
// with keys it applies nothing yet and returns true with state.motion_import.asking set.
bool apply_motion_import(AppState& state, MotionTarget target = MotionTarget::kAsk);
// The user's "Cancel" to the question: nothing applied, the dialog stays open.
void cancel_motion_choice(AppState& state);
void draw_motion_import_dialog(AppState& state);

}  // namespace a3d
