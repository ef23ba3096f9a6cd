#include "app/gui/operators.h"

#include "animation/clip_io.h"
#include "app/document/project.h"
#include "app/document/retarget_command.h"
#include "app/gui/application.h"
#include "app/gui/clip_list.h"
#include "app/gui/gltf_dialog.h"
#include "app/gui/motion_import.h"
#include "app/gui/outliner_panel.h"
#include "app/gui/preferences_dialog.h"
#include "app/gui/project_commands.h"
#include "app/gui/project_dialogs.h"
#include "app/gui/record_dialog.h"
#include "engine/error.h"
#include "engine/lowercase.h"
#include "skeleton/rig_template.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <glm/gtc/quaternion.hpp>

namespace a3d {
namespace {

using Reason = std::optional<std::string>;

bool rigged(const AppState& state) {
  return state.document && state.document->rig;
}
bool has_clip(const AppState& state) {
  return state.document && state.document->animation;
}

Reason need_model(const AppState& state) {
  if (!state.document) return "Open a model first (File > Open)";
  return std::nullopt;
}
Reason need_rig(const AppState& state) {
  if (!state.document) return "Open a model first (File > Open)";
  if (!state.document->rig) return "There is no skeleton yet: rig the model first (Rig > Rig)";
  return std::nullopt;
}
Reason need_clip(const AppState& state) {
  if (Reason reason = need_rig(state)) return reason;
  if (!state.document->animation) return "There is no clip yet: key a pose or open a clip first";
  return std::nullopt;
}

// The last error the app logged: what a refused edit says (the edits log why they refuse).
std::string last_error(const AppState& state, const std::string& fallback) {
  const auto entries = state.log.entries();
  for (auto it = entries.rbegin(); it != entries.rend(); ++it)
    if (it->level == LogLevel::kError) return it->text;
  return fallback;
}

std::string done(const AppState& state, bool ok, const char* id) {
  return ok ? std::string() : last_error(state, std::string("'") + id + "' was refused");
}

double number(const std::string& word) {
  return std::strtod(word.c_str(), nullptr);
}
int whole(const std::string& word) {
  return std::stoi(word);
}

// The joint a script names as word `i`, or without it the selected one; -1 (logged) when the
// skeleton has no joint of that name.
int joint_arg(AppState& state, const OperatorArgs& args, std::size_t i, const char* id) {
  if (i >= args.size()) return state.selected_joint;
  return find_joint(state, args[i], std::string(id) + " " + args[i]);
}

// A toggle's words: none flips it, on or off sets it.
void set_flag(bool& flag, const OperatorArgs& args, std::size_t i = 0) {
  flag = args.size() > i ? args[i] == "on" : !flag;
}
std::string check_on_off(const OperatorArgs& args) {
  if (!args.empty() && args.back() != "on" && args.back() != "off")
    return "takes on or off, not '" + args.back() + "'";
  return {};
}

int current_whole_frame(const AppState& state) {
  return state.document->animation ? int(std::lround(state.document->animation->frame)) : 1;
}

bool overlay_shown(const AppState& state, Overlay overlay) {
  switch (overlay) {
    case Overlay::kThinned:
      return state.skeleton_style.thinned;
    case Overlay::kPruned:
      return state.skeleton_style.pruned;
    case Overlay::kControl:
      return state.skeleton_style.control;
    case Overlay::kGraph:
      return state.skeleton_style.graphs;
    case Overlay::kArtist:
      return state.skeleton_style.artist;
    case Overlay::kWireframe:
      return state.viewport_style.wireframe;
    case Overlay::kXray:
      return state.viewport_style.xray;
    case Overlay::kWeights:
      return state.viewport_style.weights;
  }
  return false;
}

std::string export_gltf(AppState& state, const OperatorArgs& args) {
  if (args.empty()) {
    open_gltf_dialog(state);
    return {};
  }
  bool include_clip = true, z_up = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "no-clip")
      include_clip = false;
    else if (args[i] == "up-z")
      z_up = true;
  }
  if (!export_document_gltf(state, args[0], include_clip, z_up)) return state.gltf_export.error;
  return {};
}

std::string check_export_gltf(const OperatorArgs& args) {
  for (std::size_t i = 1; i < args.size(); ++i)
    if (args[i] != "no-clip" && args[i] != "up-z")
      return "takes no-clip or up-z after the file, not '" + args[i] + "'";
  return {};
}

// A script records to FILE at the saved render settings and the clip's range, as the dialog
// would with only the file changed; `wait` waits for the video to be written.
std::string record_video(AppState& state, const OperatorArgs& args) {
  open_record_dialog(state);
  if (args.empty()) return {};
  state.record.dialog_open = false;
  state.record.path = args[0];
  if (args.size() == 2)
    std::sscanf(args[1].c_str(), "%dx%d", &state.record.width, &state.record.height);
  if (!start_record(state))
    return state.record.error.empty() ? "the recording did not start" : state.record.error;
  return {};
}

std::string clip_arg(AppState& state, const std::string& name, const char* id, int& index) {
  index = state.document ? find_clip(*state.document, name) : -1;
  if (index >= 0) return {};
  const std::string problem = std::string("'") + id + "': the document has no clip '" + name + "'";
  state.log.error(problem);
  return problem;
}

std::vector<Operator> make_operators() {
  return {
      // File
      {.id = "new-project",
       .label = "New Project",
       .description = "Start an empty project (asks first about unsaved changes)",
       .category = "File",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         request_action(state, {PendingAction::Kind::kNew, {}});
         return {};
       }},
      {.id = "open",
       .label = "Open...",
       .description = "Open a mesh or project",
       .category = "File",
       .syntax = "[FILE]",
       .args = {1, 1, "w", true},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args.empty()) {
           open_browser_near_document(state, BrowseFor::kOpen);
           return {};
         }
         return done(state, open_any(state, args[0]), "open");
       }},
      {.id = "import",
       .label = "Import...",
       .description = "Import a character from another tool: .glb .gltf .fbx .dae .zae .x .smd "
                      ".ms3d .ply .stl, at its rest pose, with its own skeleton shown beside ours",
       .category = "File",
       .syntax = "[FILE]",
       .args = {1, 1, "w", true},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args.empty()) {
           open_browser_near_document(state, BrowseFor::kImport);
           return {};
         }
         return done(state, open_any(state, args[0]), "import");
       }},
      {.id = "open-recent",
       .label = "Open Recent",
       .description = "Open a file opened before",
       .category = "File",
       .syntax = "FILE",
       .args = {1, 1, "w"},
       .poll = [](const AppState& state) -> Reason {
         if (state.recent_files.files().empty()) return "No file has been opened yet";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         state.pending_opens.emplace_back(args[0]);
         return {};
       },
       .choices =
           [](const AppState& state) {
             std::vector<OperatorChoice> files;
             for (const auto& file : state.recent_files.files())
               files.push_back({file.string(), {file.string()}});
             return files;
           }},
      {.id = "save",
       .label = "Save",
       .description = "Save the project (Save As for a document not saved yet)",
       .category = "File",
       .syntax = "",
       .poll = need_model,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         if (state.document->file.project.empty()) {
           open_save_as_dialog(state);
           return {};
         }
         return done(state, save_document(state), "save");
       },
       .separator_before = true},
      {.id = "save-as",
       .label = "Save As...",
       .description = "Save the project as a package: the mesh copied in, with its rig, clips, "
                      "camera and render settings",
       .category = "File",
       .syntax = "[FILE.a3dproj]",
       .args = {1, 1, "w", true},
       .poll = need_model,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args.empty()) {
           open_save_as_dialog(state);
           return {};
         }
         return done(state, save_document_as(state, args[0]), "save-as");
       },
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (!args.empty() && !is_project_path(args[0]))
           return "the project's name must end in .a3dproj, not '" + args[0] + "'";
         return {};
       }},
      {.id = "record",
       .label = "Record AVI...",
       .description = "Record an AVI preview of the clip (or a turntable without one)",
       .category = "File",
       .syntax = "[FILE.avi [WIDTHxHEIGHT]]",
       .args = {1, 2, "ww", true},
       .poll = [](const AppState& state) -> Reason {
         if (Reason reason = need_model(state)) return reason;
         if (record_running(state)) return "A recording is already running";
         return std::nullopt;
       },
       .exec = record_video,
       .separator_before = true,
       .check_args = [](const OperatorArgs& args) -> std::string {
         int width = 0, height = 0;
         char end = 0;
         if (args.size() == 2 &&
             (std::sscanf(args[1].c_str(), "%dx%d%c", &width, &height, &end) != 2 || width < 16 ||
              height < 16 || width > 7680 || height > 4320))
           return "takes a size WIDTHxHEIGHT (16x16 to 7680x4320) after the file, not '" + args[1] +
                  "'";
         return {};
       }},
      {.id = "export-gltf",
       .label = "Export glTF...",
       .description = "Export the model with its rig and clips as glTF 2.0 (.glb or .gltf)",
       .category = "File",
       .syntax = "[FILE.glb|FILE.gltf [no-clip] [up-z]]",
       .args = {1, 3, "www", true},
       .poll = need_model,
       .exec = export_gltf,
       .check_args = check_export_gltf},
      {.id = "import-motion",
       .label = "Import Motion...",
       .description = "A BVH motion capture (or a scene file's clips) onto this rig: its joints "
                      "matched to ours by name or shape, the table yours to change, then played",
       .category = "File",
       .syntax = "[FILE]",
       .args = {1, 1, "w", true},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args.empty()) {
           open_browser_near_document(state, BrowseFor::kMotion);
           return {};
         }
         return done(state, open_motion_import(state, args[0]), "import-motion");
       }},
      {.id = "motion-source",
       .label = "Motion source",
       .description = "In Import Motion's table: which capture joint drives one of ours",
       .category = "File",
       .syntax = "JOINT CAPTURE_JOINT|none",
       .args = {2, 2, "ww"},
       .poll = [](const AppState& state) -> Reason {
         if (!state.motion_import.motion) return "'motion-source' needs an import-motion first";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "motion-source");
         if (joint < 0) return last_error(state, "'motion-source' was refused");
         const int source = args[1] == "none" ? -1 : state.motion_import.motion->find(args[1]);
         if (source < 0 && args[1] != "none") return "the capture has no joint '" + args[1] + "'";
         choose_motion_source(state, joint, source);
         return state.motion_import.error;
       },
       .in_menu = false},
      {.id = "motion-clip",
       .label = "Motion clip",
       .description = "In Import Motion: which of a scene file's clips to retarget (name or index)",
       .category = "File",
       .syntax = "NAME|INDEX",
       .args = {1, 1, "w"},
       .poll = [](const AppState& state) -> Reason {
         if (!state.motion_import.scene)
           return "'motion-clip' needs an import-motion of a scene file first";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const auto& import = state.motion_import;
         try {
           return done(
               state,
               choose_motion_clip(state, int(pick_scene_clip(*import.scene, args[0], import.file))),
               "motion-clip");
         } catch (const Error& error) {
           return error.what();
         }
       },
       .in_menu = false},
      {.id = "apply-motion",
       .label = "Apply motion",
       .description = "Import Motion's Apply (force: apply though the body plans differ)",
       .category = "File",
       .syntax = "[force]",
       .args = {0, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args.size() == 1) force_motion_import(state);
         return done(state, apply_motion_import(state), "apply-motion");
       },
       .in_menu = false,
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (!args.empty() && args[0] != "force") return "takes force, not '" + args[0] + "'";
         return {};
       }},
      {.id = "motion-choice",
       .label = "Motion choice",
       .description = "The answer to Apply's question over a keyed clip: a new clip, replace it, "
                      "or cancel",
       .category = "File",
       .syntax = "new|replace|cancel",
       .args = {1, 1, "w"},
       .poll = [](const AppState& state) -> Reason {
         if (!state.motion_import.asking) return "'motion-choice' needs an apply-motion that asks";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args[0] == "cancel") {
           cancel_motion_choice(state);
           return {};
         }
         return done(state,
                     apply_motion_import(
                         state, args[0] == "new" ? MotionTarget::kNewClip : MotionTarget::kReplace),
                     "motion-choice");
       },
       .in_menu = false,
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (args[0] != "new" && args[0] != "replace" && args[0] != "cancel")
           return "takes new, replace or cancel, not '" + args[0] + "'";
         return {};
       }},
      {.id = "preferences",
       .label = "Preferences...",
       .description = "The skeleton library's location and other settings",
       .category = "File",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         open_preferences_dialog(state);
         return {};
       },
       .separator_before = true},
      {.id = "quit",
       .label = "Quit",
       .description = "Quit (asks first about unsaved changes)",
       .category = "File",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         request_quit(state);
         return {};
       },
       .separator_before = true},

      // Edit
      {.id = "undo",
       .label = "Undo",
       .description = "Undo the last edit",
       .category = "Edit",
       .syntax = "",
       .poll = [](const AppState& state) -> Reason {
         if (!state.document || !state.document->history.can_undo()) return "Nothing to undo";
         return std::nullopt;
       },
       .exec = [](AppState& state,
                  const OperatorArgs&) { return done(state, undo(state), "undo"); },
       .menu_label = undo_label},
      {.id = "redo",
       .label = "Redo",
       .description = "Redo the edit undone last",
       .category = "Edit",
       .syntax = "",
       .poll = [](const AppState& state) -> Reason {
         if (!state.document || !state.document->history.can_redo()) return "Nothing to redo";
         return std::nullopt;
       },
       .exec = [](AppState& state,
                  const OperatorArgs&) { return done(state, redo(state), "redo"); },
       .menu_label = redo_label},
      {.id = "rename-joint",
       .label = "Rename joint",
       .description = "Rename the selected joint",
       .category = "Edit",
       .syntax = "[JOINT NEW_NAME]",
       .args = {2, 2, "ww", true},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args.empty()) {
           begin_rename(state, state.selected_joint);
           return {};
         }
         const int joint = joint_arg(state, args, 0, "rename-joint");
         if (joint < 0) return last_error(state, "'rename-joint' was refused");
         return done(state, rename_joint(state, joint, args[1]), "rename-joint");
       },
       .separator_before = true,
       .on_selected_joint = true,
       .aliases = {"rename"}},

      // Pose
      {.id = "insert-key",
       .label = "Insert key",
       .description = "Insert a key on the selected joint at the current frame",
       .category = "Pose",
       .syntax = "[JOINT|all]",
       .args = {1, 1, "w", true},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const bool all = !args.empty() && args[0] == "all";
         const int joint = all ? -1 : joint_arg(state, args, 0, "insert-key");
         if (!all && joint < 0) return last_error(state, "'insert-key' was refused");
         return done(state, insert_key(state, joint), "insert-key");
       },
       .choices =
           [](const AppState&) {
             return std::vector<OperatorChoice>{{"Insert key (selected joint)", {}},
                                                {"Insert key (all joints)", {"all"}}};
           },
       .inline_choices = true,
       .on_selected_joint = true,
       .aliases = {"key"}},
      {.id = "delete-key",
       .label = "Delete key",
       .description = "Delete the key at the current frame (every joint's without a selection)",
       .category = "Pose",
       .syntax = "[JOINT|all]",
       .args = {1, 1, "w", true},
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const bool all = !args.empty() && args[0] == "all";
         const int joint = all ? -1 : joint_arg(state, args, 0, "delete-key");
         if (!all && !args.empty() && joint < 0)
           return last_error(state, "'delete-key' was refused");
         return done(state, delete_key(state, joint), "delete-key");
       }},
      {.id = "clear-rotation",
       .label = "Clear rotation",
       .description = "Clear the selected joint's rotation at the current frame",
       .category = "Pose",
       .syntax = "[JOINT]",
       .args = {1, 1, "w", true},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "clear-rotation");
         if (joint < 0) return last_error(state, "'clear-rotation' was refused");
         return done(state, set_joint_rotation(state, joint, glm::dquat(1.0, 0.0, 0.0, 0.0)),
                     "clear-rotation");
       },
       .separator_before = true,
       .on_selected_joint = true},
      {.id = "rotate",
       .label = "Rotate joint",
       .description = "Turn a joint to X Y Z degrees (Euler XYZ) at the current frame",
       .category = "Pose",
       .syntax = "JOINT X Y Z",
       .args = {4, 4, "wddd"},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "rotate");
         if (joint < 0) return last_error(state, "'rotate' was refused");
         return done(state,
                     set_joint_rotation_degrees(
                         state, joint, {number(args[1]), number(args[2]), number(args[3])}),
                     "rotate");
       },
       .in_menu = false},
      {.id = "select",
       .label = "Select joint",
       .description = "Select a joint by name (none: no selection)",
       .category = "Pose",
       .syntax = "JOINT|none",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args[0] == "none") {
           select_joint(state, -1);
           return {};
         }
         return done(state, select_joint_by_name(state, args[0]), "select");
       },
       .in_menu = false},

      // Rig
      {.id = "rig",
       .label = "Rig the model",
       .description = "Make the skeleton and its weights (the Pipeline panel's Rig)",
       .category = "Rig",
       .syntax = "",
       .poll = [](const AppState& state) -> Reason {
         if (!state.document) return "no model is open";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         start_rig(state);
         return rig_running(state) ? "" : last_error(state, "the rig did not start");
       }},
      {.id = "rest-pose",
       .label = "Edit rest pose",
       .description = "Edit the rest pose (drag joints to move them) / pose",
       .category = "Rig",
       .syntax = "[on|off]",
       .args = {1, 1, "w", true},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         set_rest_pose(state, args.empty() ? !state.edit_rest_pose : args[0] == "on");
         return {};
       },
       .checked = [](const AppState& state) { return state.edit_rest_pose; },
       .check_args = check_on_off,
       .aliases = {"rest"}},
      {.id = "split-bone",
       .label = "Split bone",
       .description = "Add a joint halfway along the bone from the selected joint's parent",
       .category = "Rig",
       .syntax = "[JOINT]",
       .args = {1, 1, "w", true},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "split-bone");
         if (joint < 0) return last_error(state, "'split-bone' was refused");
         return done(state, split_bone(state, joint), "split-bone");
       },
       .separator_before = true,
       .on_selected_joint = true},
      {.id = "delete-joint",
       .label = "Delete joint",
       .description = "Delete the selected joint (in the rest pose)",
       .category = "Rig",
       .syntax = "[JOINT]",
       .args = {1, 1, "w", true},
       .poll = [](const AppState& state) -> Reason {
         if (Reason reason = need_rig(state)) return reason;
         if (!state.edit_rest_pose)
           return "Joints are deleted in the rest pose: press Tab (Rig > Edit rest pose) first";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "delete-joint");
         if (joint < 0) return last_error(state, "'delete-joint' was refused");
         return done(state, delete_joint(state, joint), "delete-joint");
       },
       .on_selected_joint = true},
      {.id = "reparent",
       .label = "Parent to",
       .description = "Hang a joint from another (none: make it a root); cycles are refused",
       .category = "Rig",
       .syntax = "JOINT PARENT|none",
       .args = {2, 2, "ww"},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "reparent");
         if (joint < 0) return last_error(state, "'reparent' was refused");
         int parent = -1;
         if (args[1] != "none") {
           parent = joint_arg(state, args, 1, "reparent");
           if (parent < 0) return last_error(state, "'reparent' was refused");
         }
         return done(state, reparent_joint(state, joint, parent), "reparent");
       },
       .choices =
           [](const AppState& state) {
             std::vector<OperatorChoice> parents;
             const Skeleton& skeleton = state.document->rig->skeleton;
             const std::string& name = skeleton.joints[std::size_t(state.selected_joint)].name;
             const int parent = skeleton.joints[std::size_t(state.selected_joint)].parent;
             parents.push_back({"(none: make it a root)", {name, "none"}, parent < 0});
             for (int j = 0; j < int(skeleton.joints.size()); ++j)
               if (j != state.selected_joint)
                 parents.push_back({skeleton.joints[std::size_t(j)].name,
                                    {name, skeleton.joints[std::size_t(j)].name},
                                    j == parent});
             return parents;
           },
       .on_selected_joint = true},
      {.id = "move-joint",
       .label = "Move joint",
       .description = "Move a joint of the rest pose to X Y Z (the mesh's coordinates)",
       .category = "Rig",
       .syntax = "JOINT X Y Z",
       .args = {4, 4, "wddd"},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         const int joint = joint_arg(state, args, 0, "move-joint");
         if (joint < 0) return last_error(state, "'move-joint' was refused");
         return done(state,
                     move_joint(state, joint, {number(args[1]), number(args[2]), number(args[3])}),
                     "move-joint");
       },
       .in_menu = false},
      {.id = "name-joints",
       .label = "Name joints",
       .description = "Rename every joint by a preset (generic, labels, mixamo; flip: sides "
                      "swapped)",
       .category = "Rig",
       .syntax = "generic|labels|mixamo [flip]",
       .args = {1, 2, "ww"},
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         return done(state, name_joints(state, args[0], args.size() == 2), "name-joints");
       },
       .in_menu = false,
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (args.size() == 2 && args[1] != "flip")
           return "takes flip after the preset, not '" + args[1] + "'";
         return {};
       }},
      {.id = "template",
       .label = "Template",
       .description = "The engine skeleton the next rig is conformed to (the Pipeline panel's "
                      "Template)",
       .category = "Rig",
       .syntax = "mixamo|unreal|unity|vrm|rigify|none",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args[0] == "none")
           state.rig_template.reset();
         else
           state.rig_template = parse_rig_template(args[0]);
         return {};
       },
       .in_menu = false,
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (args[0] != "none" && !parse_rig_template(args[0]))
           return "takes mixamo, unreal, unity, vrm, rigify or none, not '" + args[0] + "'";
         return {};
       }},

      // Timeline
      {.id = "play-pause",
       .label = "Play / pause",
       .description = "Play / pause the animation",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         set_playing(state, !state.document->animation->playing);
         return {};
       },
       .menu_label = [](const AppState& state) -> std::string {
         return has_clip(state) && state.document->animation->playing ? "Pause" : "Play";
       }},
      {.id = "play",
       .label = "Play",
       .description = "Play the animation",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         set_playing(state, true);
         return {};
       },
       .in_menu = false},
      {.id = "pause",
       .label = "Pause",
       .description = "Pause the animation",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         set_playing(state, false);
         return {};
       },
       .in_menu = false},
      {.id = "next-frame",
       .label = "Next frame",
       .description = "One frame on",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         step_playback_frame(state, 1);
         return {};
       }},
      {.id = "previous-frame",
       .label = "Previous frame",
       .description = "One frame back",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         step_playback_frame(state, -1);
         return {};
       }},
      {.id = "next-key",
       .label = "Next key",
       .description = "Next key (of the selected joint)",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         jump_to_key(state, 1);
         return {};
       }},
      {.id = "previous-key",
       .label = "Previous key",
       .description = "Previous key (of the selected joint)",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         jump_to_key(state, -1);
         return {};
       }},
      {.id = "frame",
       .label = "Go to frame",
       .description = "Go to frame N (a rig without a clip gets one)",
       .category = "Timeline",
       .syntax = "N",
       .args = {1, 1, "d"},
       .poll = [](const AppState& state) -> Reason {
         if (!rigged(state)) return "there is no skeleton to animate";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         ensure_animation(state);
         set_playback_frame(state, number(args[0]));
         return {};
       },
       .in_menu = false},
      {.id = "insert-frame",
       .label = "Insert frame before the current one",
       .description = "Insert a frame before the current one",
       .category = "Timeline",
       .syntax = "",
       .poll = need_rig,
       .exec =
           [](AppState& state, const OperatorArgs&) {
             return done(state, insert_frames(state, current_whole_frame(state), 1),
                         "insert-frame");
           },
       .separator_before = true},
      {.id = "remove-frame",
       .label = "Remove the current frame",
       .description = "Remove the current frame",
       .category = "Timeline",
       .syntax = "",
       .poll = need_clip,
       .exec =
           [](AppState& state, const OperatorArgs&) {
             return done(state, remove_frames(state, current_whole_frame(state), 1),
                         "remove-frame");
           }},
      {.id = "insert-frames",
       .label = "Insert frames",
       .description = "Insert COUNT frames before frame AT",
       .category = "Timeline",
       .syntax = "AT COUNT",
       .args = {2, 2, "ii"},
       .exec =
           [](AppState& state, const OperatorArgs& args) {
             return done(state, insert_frames(state, whole(args[0]), whole(args[1])),
                         "insert-frames");
           },
       .in_menu = false},
      {.id = "remove-frames",
       .label = "Remove frames",
       .description = "Remove COUNT frames from frame AT",
       .category = "Timeline",
       .syntax = "AT COUNT",
       .args = {2, 2, "ii"},
       .exec =
           [](AppState& state, const OperatorArgs& args) {
             return done(state, remove_frames(state, whole(args[0]), whole(args[1])),
                         "remove-frames");
           },
       .in_menu = false},
      {.id = "move-key",
       .label = "Move keys",
       .description = "Move every joint's keys at frame FROM to frame TO",
       .category = "Timeline",
       .syntax = "FROM TO",
       .args = {2, 2, "ii"},
       .exec =
           [](AppState& state, const OperatorArgs& args) {
             return done(state, move_key(state, whole(args[0]), whole(args[1]), -1), "move-key");
           },
       .in_menu = false},
      {.id = "new-clip",
       .label = "New clip",
       .description = "Add an empty clip and play it (the Timeline's +)",
       .category = "Timeline",
       .syntax = "[NAME]",
       .args = {0, 1, "w"},
       .poll = [](const AppState& state) -> Reason {
         if (!state.document) return "'new-clip' needs a model";
         return std::nullopt;
       },
       .exec =
           [](AppState& state, const OperatorArgs& args) {
             return done(
                 state,
                 add_clip(state, {args.empty() ? "clip" : args[0], std::make_shared<Clip>(), {}},
                          "New clip"),
                 "new-clip");
           },
       .in_menu = false},
      {.id = "clip",
       .label = "Play clip",
       .description = "Make the clip of that name the one that plays",
       .category = "Timeline",
       .syntax = "NAME",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         int clip = -1;
         if (std::string problem = clip_arg(state, args[0], "clip", clip); !problem.empty())
           return problem;
         return done(state, switch_clip(state, clip), "clip");
       },
       .in_menu = false},
      {.id = "rename-clip",
       .label = "Rename clip",
       .description = "Rename a clip",
       .category = "Timeline",
       .syntax = "NAME NEW_NAME",
       .args = {2, 2, "ww"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         int clip = -1;
         if (std::string problem = clip_arg(state, args[0], "rename-clip", clip); !problem.empty())
           return problem;
         return done(state, rename_clip(state, clip, args[1]), "rename-clip");
       },
       .in_menu = false},
      {.id = "duplicate-clip",
       .label = "Duplicate clip",
       .description = "Copy a clip under a new name",
       .category = "Timeline",
       .syntax = "NAME",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         int clip = -1;
         if (std::string problem = clip_arg(state, args[0], "duplicate-clip", clip);
             !problem.empty())
           return problem;
         return done(state, duplicate_clip(state, clip), "duplicate-clip");
       },
       .in_menu = false},
      {.id = "delete-clip",
       .label = "Delete clip",
       .description = "Delete a clip",
       .category = "Timeline",
       .syntax = "NAME",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         int clip = -1;
         if (std::string problem = clip_arg(state, args[0], "delete-clip", clip); !problem.empty())
           return problem;
         return done(state, delete_clip(state, clip), "delete-clip");
       },
       .in_menu = false},
      {.id = "save-anim",
       .label = "Save clip",
       .description = "Write the playing clip as an .a3d file",
       .category = "Timeline",
       .syntax = "FILE.a3d",
       .args = {1, 1, "w"},
       .poll = [](const AppState& state) -> Reason {
         if (!has_clip(state)) return "there is no clip to save";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         try {
           write_clip(args[0], *state.document->animation->clip, ClipFileKind::kKeyFrames);
         } catch (const std::exception& error) {
           return error.what();
         }
         state.log.info("Saved " + args[0]);
         return {};
       },
       .in_menu = false},

      // View
      {.id = "overlay",
       .label = "Overlay",
       .description = "Show or hide one of the viewport's overlays (help: the Controls window)",
       .category = "View",
       .syntax = "NAME [on|off]",
       .args = {1, 2, "ww"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (args[0] == "help") {
           set_flag(state.show_controls_help, args, 1);
           return {};
         }
         const std::optional<Overlay> overlay = parse_overlay(args[0]);
         if (!overlay) return "no overlay called '" + args[0] + "'";
         show_overlay(state, *overlay,
                      args.size() > 1 ? args[1] == "on" : !overlay_shown(state, *overlay));
         return {};
       },
       .choices =
           [](const AppState& state) {
             std::vector<OperatorChoice> overlays;
             for (const Overlay overlay : kOverlays)
               overlays.push_back({overlay_label(overlay),
                                   {overlay_name(overlay)},
                                   overlay_shown(state, overlay)});
             return overlays;
           },
       .inline_choices = true,
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (args.size() == 2 && args[1] != "on" && args[1] != "off")
           return "takes on or off after the name, not '" + args[1] + "'";
         return {};
       }},
      {.id = "grid",
       .label = "Ground grid",
       .description = "Show or hide the ground grid",
       .category = "View",
       .syntax = "[on|off]",
       .args = {0, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         set_flag(state.viewport_style.grid, args);
         return {};
       },
       .checked = [](const AppState& state) { return state.viewport_style.grid; },
       .check_args = check_on_off},
      {.id = "vertex-colours",
       .label = "Vertex colours",
       .description = "Show the file's vertex colours on the surface",
       .category = "View",
       .syntax = "[on|off]",
       .args = {0, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         set_flag(state.viewport_style.vertex_colors, args);
         return {};
       },
       .checked = [](const AppState& state) { return state.viewport_style.vertex_colors; },
       .check_args = check_on_off},
      {.id = "shading",
       .label = "Shading",
       .description = "Solid reads the shape; material shows the file's colours and textures",
       .category = "View",
       .syntax = "solid|material",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         state.viewport_style.shading =
             args[0] == "material" ? Shading::kMaterial : Shading::kSolid;
         return {};
       },
       .choices =
           [](const AppState& state) {
             const Shading shading = state.viewport_style.shading;
             return std::vector<OperatorChoice>{
                 {"Solid", {"solid"}, shading == Shading::kSolid},
                 {"Material", {"material"}, shading == Shading::kMaterial}};
           },
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (args[0] != "solid" && args[0] != "material")
           return "takes solid or material, not '" + args[0] + "'";
         return {};
       }},
      {.id = "up-axis",
       .label = "Up Axis",
       .description = "Stand the view on the mesh's Y or Z axis (saved with the project)",
       .category = "View",
       .syntax = "y|z",
       .args = {1, 1, "w"},
       .poll = [](const AppState& state) -> Reason {
         if (!state.document) return "there is no model to stand up";
         return std::nullopt;
       },
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         set_up_axis(state, *parse_up_axis(args[0]));
         return {};
       },
       .choices =
           [](const AppState& state) {
             const UpAxis axis = state.document->up_axis.axis;
             return std::vector<OperatorChoice>{{"Y up", {"y"}, axis == UpAxis::kY},
                                                {"Z up", {"z"}, axis == UpAxis::kZ}};
           },
       .menu_note = [](const AppState& state) -> std::string {
         const UpAxisChoice& up = state.document->up_axis;
         return "From " + up.source + ": " + up.evidence;
       },
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (!parse_up_axis(args[0])) return "takes y or z, not '" + args[0] + "'";
         return {};
       }},
      {.id = "frame-all",
       .label = "Frame all",
       .description = "Frame the whole model",
       .category = "View",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         state.frame_all_requested = true;
         return {};
       },
       .separator_before = true},
      {.id = "frame-selected",
       .label = "Frame selected",
       .description = "Frame the selected joint",
       .category = "View",
       .syntax = "",
       .poll = need_rig,
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         state.frame_selected_requested = true;
         return {};
       },
       .on_selected_joint = true},
      {.id = "view-front",
       .label = "Front",
       .description = "Front view",
       .category = "View",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         state.camera.set_view(OrbitCamera::View::kFront);
         return {};
       }},
      {.id = "view-right",
       .label = "Right",
       .description = "Right view",
       .category = "View",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         state.camera.set_view(OrbitCamera::View::kRight);
         return {};
       }},
      {.id = "view-top",
       .label = "Top",
       .description = "Top view",
       .category = "View",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         state.camera.set_view(OrbitCamera::View::kTop);
         return {};
       }},
      {.id = "view",
       .label = "View from",
       .description = "Look from the front, right or top, and frame the model (all: frame only)",
       .category = "View",
       .syntax = "front|right|top|all",
       .args = {1, 1, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         if (const auto view = parse_view(args[0])) state.camera.set_view(*view);
         state.frame_all_requested = true;
         return {};
       },
       .in_menu = false,
       .check_args = [](const OperatorArgs& args) -> std::string {
         if (!parse_view(args[0]) && args[0] != "all")
           return "takes front, right, top or all, not '" + args[0] + "'";
         return {};
       }},

      // Help
      {.id = "help",
       .label = "Controls",
       .description = "This help: every key and pointer gesture",
       .category = "Help",
       .syntax = "",
       .exec = [](AppState& state, const OperatorArgs&) -> std::string {
         state.show_controls_help = !state.show_controls_help;
         return {};
       },
       .checked = [](const AppState& state) { return state.show_controls_help; }},
      {.id = "search",
       .label = "Search operators",
       .description = "Find any operator by name and run it",
       .category = "Help",
       .syntax = "[TEXT]",
       .args = {0, 99, "w"},
       .exec = [](AppState& state, const OperatorArgs& args) -> std::string {
         state.operator_search.open = args.empty() ? !state.operator_search.open : true;
         state.operator_search.query.clear();
         for (const std::string& word : args)
           state.operator_search.query += (state.operator_search.query.empty() ? "" : " ") + word;
         state.operator_search.chosen = 0;
         return {};
       },
       .checked = [](const AppState& state) { return state.operator_search.open; }},
  };
}

}  // namespace

bool is_number(const std::string& word, bool whole) {
  if (whole) {
    int value = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    return error == std::errc() && end == word.data() + word.size();
  }
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  return !word.empty() && end == word.c_str() + word.size() && std::isfinite(value);
}

const std::vector<Operator>& operators() {
  static const std::vector<Operator> table = make_operators();
  return table;
}

const Operator* find_operator(std::string_view id) {
  for (const Operator& op : operators()) {
    if (id == op.id) return &op;
    for (const char* alias : op.aliases)
      if (id == alias) return &op;
  }
  return nullptr;
}

std::optional<std::string> poll_operator(const Operator& op, const AppState& state,
                                         const OperatorArgs& args) {
  if (op.poll)
    if (Reason reason = op.poll(state)) return reason;
  if (op.on_selected_joint && args.empty() && (!rigged(state) || state.selected_joint < 0))
    return std::string("Select a joint first (click it in the viewport or the Outliner)");
  return std::nullopt;
}

std::string run_operator(AppState& state, const Operator& op, const OperatorArgs& args) {
  if (Reason reason = poll_operator(op, state, args)) {
    state.log.warning(std::string(op.label) + ": " + *reason);
    return *reason;
  }
  return op.exec(state, args);
}

std::string run_operator(AppState& state, std::string_view id, const OperatorArgs& args) {
  const Operator* op = find_operator(id);
  if (!op) throw Error(ErrorKind::kInternal, "no operator '" + std::string(id) + "'");
  return run_operator(state, *op, args);
}

std::string check_syntax(const std::string& what, const ArgSyntax& syntax,
                         const OperatorArgs& args) {
  const int count = int(args.size());
  if (count == 0 && syntax.or_none) return {};
  if (count < syntax.min_args || count > syntax.max_args) {
    std::string wanted =
        syntax.min_args == syntax.max_args
            ? std::to_string(syntax.min_args)
            : std::to_string(syntax.min_args) + " to " + std::to_string(syntax.max_args);
    if (syntax.or_none) wanted = "0 or " + wanted;
    return "'" + what + "' takes " + wanted + " argument(s), got " + std::to_string(count);
  }
  const std::string types = syntax.types;
  for (std::size_t i = 0; i < args.size() && i < types.size(); ++i) {
    if (types[i] == 'i' && !is_number(args[i], true))
      return "'" + what + "': '" + args[i] + "' is not a whole number";
    if (types[i] == 'd' && !is_number(args[i], false))
      return "'" + what + "': '" + args[i] + "' is not a number";
  }
  return {};
}

std::string check_operator_args(const Operator& op, const OperatorArgs& args) {
  if (std::string problem = check_syntax(op.id, op.args, args); !problem.empty()) return problem;
  if (op.check_args && !args.empty())
    if (std::string problem = op.check_args(args); !problem.empty())
      return std::string("'").append(op.id).append("' ").append(problem);
  return {};
}

const std::vector<std::string>& operator_categories() {
  static const std::vector<std::string> categories = {"File",     "Edit", "Pose", "Rig",
                                                      "Timeline", "View", "Help"};
  return categories;
}

std::vector<const Operator*> search_operators(std::string_view query) {
  std::vector<std::string> words;
  const std::string text = lowercase(query);
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t space = std::min(text.find(' ', start), text.size());
    if (space > start) words.push_back(text.substr(start, space - start));
    start = space + 1;
  }
  std::vector<std::pair<int, const Operator*>> found;
  for (const Operator& op : operators()) {
    if (op.args.min_args > 0 && !op.args.or_none) continue;  // needs a script's words
    const std::string name = lowercase(op.label) + " " + lowercase(op.id);
    const std::string about = lowercase(op.description) + " " + lowercase(op.category);
    bool all = true, in_name = true;
    for (const std::string& word : words) {
      const bool named = name.find(word) != std::string::npos;
      in_name = in_name && named;
      all = all && (named || about.find(word) != std::string::npos);
    }
    if (all) found.push_back({in_name ? 0 : 1, &op});
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<const Operator*> result;
  for (const auto& [rank, op] : found) result.push_back(op);
  return result;
}

}  // namespace a3d
