#include "app/gui/shortcuts.h"

#include "app/gui/application.h"
#include "app/gui/outliner_panel.h"
#include "app/gui/project_commands.h"
#include "app/gui/project_dialogs.h"
#include "app/gui/record_dialog.h"

#include <imgui.h>

#include <cfloat>
#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>

namespace a3d {
namespace {

unsigned held_modifiers(const ImGuiIO& io) {
  return (io.KeyCtrl ? kCtrl : 0u) | (io.KeyShift ? kShift : 0u) | (io.KeyAlt ? kAlt : 0u);
}

// The frame a frame edit applies at: the current one, or the first on a rig without a clip.
int current_whole_frame(const AppState& state) {
  return state.document->animation ? int(std::lround(state.document->animation->frame)) : 1;
}

}  // namespace

void run_command(AppState& state, Command command) {
  const bool rigged = state.document && state.document->rig;
  const bool joint_selected = rigged && state.selected_joint >= 0;
  const bool has_clip = state.document && state.document->animation;
  switch (command) {
    case Command::kNewProject:
      request_action(state, {PendingAction::Kind::kNew, {}});
      break;
    case Command::kOpen:
      open_browser_near_document(state, BrowseFor::kOpen);
      break;
    case Command::kImport:
      open_browser_near_document(state, BrowseFor::kImport);
      break;
    case Command::kSave:
      save_or_save_as(state);
      break;
    case Command::kSaveAs:
      open_save_as_dialog(state);
      break;
    case Command::kRecord:
      if (state.document) open_record_dialog(state);
      break;
    case Command::kQuit:
      request_quit(state);
      break;
    case Command::kUndo:
      undo(state);
      break;
    case Command::kRedo:
      redo(state);
      break;
    case Command::kRenameJoint:
      if (joint_selected) begin_rename(state, state.selected_joint);
      break;
    case Command::kInsertKey:
      if (joint_selected)
        insert_key(state, state.selected_joint);
      else if (rigged)
        state.log.warning("Select a joint to key it (Shift+I keys every joint)");
      break;
    case Command::kInsertKeyAll:
      if (rigged) insert_key(state, -1);
      break;
    case Command::kDeleteKey:
      if (rigged) delete_key(state, state.selected_joint);
      break;
    case Command::kClearRotation:
      if (joint_selected)
        set_joint_rotation(state, state.selected_joint, glm::dquat(1.0, 0.0, 0.0, 0.0));
      break;
    case Command::kToggleRestPose:
      if (rigged) {
        state.edit_rest_pose = !state.edit_rest_pose;
        ++state.rig_revision;
      }
      break;
    case Command::kDeleteJoint:
      if (joint_selected && state.edit_rest_pose) delete_joint(state, state.selected_joint);
      break;
    case Command::kPlayPause:
      if (has_clip) set_playing(state, !state.document->animation->playing);
      break;
    case Command::kNextFrame:
      if (has_clip) step_playback_frame(state, 1);
      break;
    case Command::kPreviousFrame:
      if (has_clip) step_playback_frame(state, -1);
      break;
    case Command::kNextKey:
      if (has_clip) jump_to_key(state, 1);
      break;
    case Command::kPreviousKey:
      if (has_clip) jump_to_key(state, -1);
      break;
    case Command::kInsertFrame:
      if (rigged) insert_frames(state, current_whole_frame(state), 1);
      break;
    case Command::kRemoveFrame:
      if (rigged && has_clip) remove_frames(state, current_whole_frame(state), 1);
      break;
    case Command::kFrameAll:
      state.frame_all_requested = true;
      break;
    case Command::kFrameSelected:
      if (joint_selected) state.frame_selected_requested = true;
      break;
    case Command::kViewFront:
      state.camera.set_view(OrbitCamera::View::kFront);
      break;
    case Command::kViewRight:
      state.camera.set_view(OrbitCamera::View::kRight);
      break;
    case Command::kViewTop:
      state.camera.set_view(OrbitCamera::View::kTop);
      break;
    case Command::kToggleWireframe:
      state.viewport_style.wireframe = !state.viewport_style.wireframe;
      break;
    case Command::kToggleXray:
      state.viewport_style.xray = !state.viewport_style.xray;
      break;
    case Command::kToggleHelp:
      state.show_controls_help = !state.show_controls_help;
      break;
  }
}

void handle_shortcuts(AppState& state, KeyContext context) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const unsigned modifiers = held_modifiers(io);
  for (const KeyBinding& binding : keymap())
    if (binding.context == context && binding.modifiers == modifiers &&
        ImGui::IsKeyPressed(binding.key, binding.repeat))
      run_command(state, binding.command);
}

void draw_controls_help(AppState& state) {
  if (!state.show_controls_help) return;
  // As tall as its rows, but never past the window: the rest scrolls.
  ImGui::SetNextWindowSize(ImVec2(720, 0), ImGuiCond_Appearing);
  ImGui::SetNextWindowSizeConstraints(ImVec2(400, 200),
                                      ImVec2(FLT_MAX, ImGui::GetMainViewport()->Size.y * 0.9f));
  if (ImGui::Begin("Controls", &state.show_controls_help, ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
      ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthStretch, 0.45f);
      ImGui::TableSetupColumn("does", ImGuiTableColumnFlags_WidthStretch, 0.55f);
      std::string category;
      for (const HelpRow& row : controls_help_rows()) {
        if (row.category != category) {
          category = row.category;
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::TextDisabled("%s", category.c_str());
        }
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row.keys.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row.description.c_str());
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace a3d
