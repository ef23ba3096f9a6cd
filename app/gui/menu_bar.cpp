#include "app/gui/menu_bar.h"

#include "app/gui/application.h"
#include "app/gui/keymap.h"
#include "app/gui/outliner_panel.h"
#include "app/gui/project_dialogs.h"

#include <imgui.h>

#include <cmath>
#include <string>

#include <glm/gtc/quaternion.hpp>

namespace a3d {

void draw_menu_bar(AppState& state) {
  if (!ImGui::BeginMainMenuBar()) return;
  draw_file_menu(state);
  const bool rigged = state.document && state.document->rig;
  const bool joint_selected = rigged && state.selected_joint >= 0;
  const bool has_clip = state.document && state.document->animation;
  // Where a key works only in one place or mode, the menu says so beside it.
  const std::string rename_label = shortcut_label(Command::kRenameJoint).append(" / double-click");
  const std::string delete_joint_label =
      shortcut_label(Command::kDeleteJoint).append(" (rest pose)");
  if (ImGui::BeginMenu("Edit")) {
    const bool can_undo = state.document && state.document->history.can_undo();
    const bool can_redo = state.document && state.document->history.can_redo();
    if (ImGui::MenuItem(undo_label(state).c_str(), shortcut_label(Command::kUndo).c_str(), false,
                        can_undo))
      undo(state);
    if (ImGui::MenuItem(redo_label(state).c_str(), shortcut_label(Command::kRedo).c_str(), false,
                        can_redo))
      redo(state);
    ImGui::Separator();
    if (ImGui::MenuItem("Rename joint", rename_label.c_str(), false, joint_selected))
      begin_rename(state, state.selected_joint);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Pose")) {
    if (ImGui::MenuItem("Insert key (selected joint)", shortcut_label(Command::kInsertKey).c_str(),
                        false, joint_selected))
      insert_key(state, state.selected_joint);
    if (ImGui::MenuItem("Insert key (all joints)", shortcut_label(Command::kInsertKeyAll).c_str(),
                        false, rigged))
      insert_key(state, -1);
    if (ImGui::MenuItem("Delete key", shortcut_label(Command::kDeleteKey).c_str(), false, has_clip))
      delete_key(state, state.selected_joint);
    ImGui::Separator();
    if (ImGui::MenuItem("Clear rotation", shortcut_label(Command::kClearRotation).c_str(), false,
                        joint_selected))
      set_joint_rotation(state, state.selected_joint, glm::dquat(1.0, 0.0, 0.0, 0.0));
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Rig")) {
    ImGui::MenuItem("Edit rest pose", shortcut_label(Command::kToggleRestPose).c_str(),
                    &state.edit_rest_pose, rigged);
    ImGui::Separator();
    if (ImGui::MenuItem("Split bone (add a joint on it)", nullptr, false, joint_selected))
      split_bone(state, state.selected_joint);
    if (ImGui::MenuItem("Delete joint", delete_joint_label.c_str(), false, joint_selected))
      delete_joint(state, state.selected_joint);
    if (ImGui::BeginMenu("Parent to", joint_selected)) {
      const Skeleton& skeleton = state.document->rig->skeleton;
      if (ImGui::MenuItem("(none: make it a root)"))
        reparent_joint(state, state.selected_joint, -1);
      for (int j = 0; j < int(skeleton.joints.size()); ++j)
        if (j != state.selected_joint &&
            ImGui::MenuItem(skeleton.joints[std::size_t(j)].name.c_str()))
          reparent_joint(state, state.selected_joint, j);
      ImGui::EndMenu();
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Timeline")) {
    if (ImGui::MenuItem(has_clip && state.document->animation->playing ? "Pause" : "Play",
                        shortcut_label(Command::kPlayPause).c_str(), false, has_clip))
      set_playing(state, !state.document->animation->playing);
    if (ImGui::MenuItem("Next key", shortcut_label(Command::kNextKey).c_str(), false, has_clip))
      jump_to_key(state, 1);
    if (ImGui::MenuItem("Previous key", shortcut_label(Command::kPreviousKey).c_str(), false,
                        has_clip))
      jump_to_key(state, -1);
    ImGui::Separator();
    const int at = has_clip ? int(std::lround(state.document->animation->frame)) : 1;
    if (ImGui::MenuItem("Insert frame before the current one",
                        shortcut_label(Command::kInsertFrame).c_str(), false, rigged))
      insert_frames(state, at, 1);
    if (ImGui::MenuItem("Remove the current frame", shortcut_label(Command::kRemoveFrame).c_str(),
                        false, has_clip))
      remove_frames(state, at, 1);
    ImGui::Separator();
    if (ImGui::MenuItem("Delete key", shortcut_label(Command::kDeleteKey).c_str(), false, has_clip))
      delete_key(state, state.selected_joint);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Wireframe overlay", shortcut_label(Command::kToggleWireframe).c_str(),
                    &state.viewport_style.wireframe);
    ImGui::MenuItem("Ground grid", nullptr, &state.viewport_style.grid);
    ImGui::MenuItem("Vertex colours", nullptr, &state.viewport_style.vertex_colors);
    ImGui::MenuItem("X-ray surface", shortcut_label(Command::kToggleXray).c_str(),
                    &state.viewport_style.xray);
    ImGui::MenuItem("Weight heat map", nullptr, &state.viewport_style.weights);
    if (ImGui::BeginMenu("Shading")) {
      // Solid reads the shape; material shows the file's colours and textures.
      Shading& shading = state.viewport_style.shading;
      if (ImGui::MenuItem("Solid", nullptr, shading == Shading::kSolid)) shading = Shading::kSolid;
      if (ImGui::MenuItem("Material", nullptr, shading == Shading::kMaterial))
        shading = Shading::kMaterial;
      ImGui::EndMenu();
    }
    ImGui::Separator();
    ImGui::MenuItem("Control skeleton", nullptr, &state.skeleton_style.control);
    ImGui::MenuItem("Pruned skeleton points", nullptr, &state.skeleton_style.pruned);
    ImGui::MenuItem("Thinned skeleton points", nullptr, &state.skeleton_style.thinned);
    ImGui::MenuItem("Comparison graphs", nullptr, &state.skeleton_style.graphs);
    const bool has_artist = state.document && !state.document->mesh.file_skeleton.empty();
    ImGui::MenuItem("Artist skeleton (the file's own)", nullptr, &state.skeleton_style.artist,
                    has_artist);
    ImGui::Separator();
    if (ImGui::BeginMenu("Up Axis", state.document.has_value())) {
      const UpAxisChoice& up = state.document->up_axis;
      for (const UpAxis axis : {UpAxis::kY, UpAxis::kZ})
        if (ImGui::MenuItem(axis == UpAxis::kY ? "Y up" : "Z up", nullptr, up.axis == axis))
          set_up_axis(state, axis);
      ImGui::Separator();
      ImGui::TextDisabled("From %s: %s", up.source.c_str(), up.evidence.c_str());
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Frame all", shortcut_label(Command::kFrameAll).c_str()))
      state.frame_all_requested = true;
    if (ImGui::MenuItem("Frame selected", shortcut_label(Command::kFrameSelected).c_str(), false,
                        joint_selected))
      state.frame_selected_requested = true;
    if (ImGui::MenuItem("Front", shortcut_label(Command::kViewFront).c_str()))
      state.camera.set_view(OrbitCamera::View::kFront);
    if (ImGui::MenuItem("Right", shortcut_label(Command::kViewRight).c_str()))
      state.camera.set_view(OrbitCamera::View::kRight);
    if (ImGui::MenuItem("Top", shortcut_label(Command::kViewTop).c_str()))
      state.camera.set_view(OrbitCamera::View::kTop);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::MenuItem("Controls", shortcut_label(Command::kToggleHelp).c_str(),
                    &state.show_controls_help);
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

}  // namespace a3d
