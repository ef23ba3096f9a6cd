#include "app/gui/outliner_panel.h"

#include "app/gui/application.h"
#include "app/gui/panels.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace a3d {
namespace {

// An inline field in place of the row's name while it is renamed (F2 or double-click);
// Enter renames, Escape or clicking away keeps the old name.
void draw_rename_field(AppState& state, int joint) {
  char buffer[65] = {};
  std::strncpy(buffer, state.rename_buffer.c_str(), sizeof buffer - 1);
  ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(-1);
  const bool entered =
      ImGui::InputText("##rename", buffer, sizeof buffer,
                       ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
  state.rename_buffer = buffer;
  if (entered) {
    state.renaming_joint = -1;
    rename_joint(state, joint, state.rename_buffer);
  } else if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE) ||
             (!ImGui::IsItemActive() && ImGui::IsMouseClicked(ImGuiMouseButton_Left) &&
              !ImGui::IsItemHovered())) {
    state.renaming_joint = -1;
  }
}

void draw_joint_tree(AppState& state, const Skeleton& skeleton,
                     const std::vector<std::vector<int>>& children, int joint) {
  const bool leaf = children[joint].empty();
  ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen |
                             ImGuiTreeNodeFlags_SpanAvailWidth;
  if (leaf) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
  if (joint == state.selected_joint) flags |= ImGuiTreeNodeFlags_Selected;
  const bool renaming = state.renaming_joint == joint;
  const bool open = ImGui::TreeNodeEx(reinterpret_cast<void*>(std::intptr_t(joint)), flags, "%s",
                                      renaming ? "" : skeleton.joints[joint].name.c_str());
  if (ImGui::IsItemClicked()) select_joint(state, joint);
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
    begin_rename(state, joint);
  // Drag a joint onto another to parent it there.
  if (ImGui::BeginDragDropSource()) {
    ImGui::SetDragDropPayload("A3D_JOINT", &joint, sizeof joint);
    ImGui::Text("Parent %s to ...", skeleton.joints[joint].name.c_str());
    ImGui::EndDragDropSource();
  }
  if (ImGui::BeginDragDropTarget()) {
    if (const ImGuiPayload* payload = ImGui::AcceptDragDropPayload("A3D_JOINT")) {
      int dragged = -1;
      std::memcpy(&dragged, payload->Data, sizeof dragged);
      ImGui::EndDragDropTarget();
      reparent_joint(state, dragged, joint);
      if (open && !leaf) ImGui::TreePop();
      return;  // the tree changed under us; it is drawn afresh next frame
    }
    ImGui::EndDragDropTarget();
  }
  if (renaming) {
    ImGui::SameLine();
    draw_rename_field(state, joint);
  }
  if (open && !leaf) {
    for (const int child : children[joint]) {
      if (int(state.document->rig->skeleton.joints.size()) != int(children.size())) break;
      draw_joint_tree(state, skeleton, children, child);
    }
    ImGui::TreePop();
  }
}

void draw_joint_properties(AppState& state, int joint) {
  const Skeleton& skeleton = state.document->rig->skeleton;
  const Joint& j = skeleton.joints[std::size_t(joint)];
  ImGui::Separator();
  ImGui::Text("%s", j.name.c_str());
  ImGui::SameLine();
  if (ImGui::SmallButton("Rename")) begin_rename(state, joint);
  property_label("Parent");
  const std::string parent_name =
      j.parent >= 0 ? skeleton.joints[std::size_t(j.parent)].name : "(none: root)";
  ImGui::SetNextItemWidth(-1);
  int new_parent = -2;
  if (ImGui::BeginCombo("##parent", parent_name.c_str())) {
    if (ImGui::Selectable("(none: root)", j.parent < 0)) new_parent = -1;
    for (int k = 0; k < int(skeleton.joints.size()); ++k)
      if (k != joint &&
          ImGui::Selectable(skeleton.joints[std::size_t(k)].name.c_str(), k == j.parent))
        new_parent = k;
    ImGui::EndCombo();
  }
  if (new_parent != -2 && new_parent != j.parent) {
    reparent_joint(state, joint, new_parent);
    return;  // renumbered: drawn afresh next frame
  }
  property_label("Position");
  double position[3] = {j.position.x, j.position.y, j.position.z};
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputScalarN("##position", ImGuiDataType_Double, position, 3, nullptr, nullptr, "%.4g",
                          ImGuiInputTextFlags_EnterReturnsTrue))
    move_joint(state, joint, {position[0], position[1], position[2]});
  property_label("Label");
  const JointLabels& labels = current_joint_labels(state);
  if (std::size_t(joint) < labels.labels.size()) {
    const BodySide side = labels.sides[std::size_t(joint)];
    ImGui::Text("%s%s%s", side == BodySide::kCenter ? "" : body_side_name(side),
                side == BodySide::kCenter ? "" : " ",
                joint_label_name(labels.labels[std::size_t(joint)]));
  }
  property_label("From parent");
  ImGui::Text("%.4g", skeleton.bone_length(joint));
  property_label("Radius");
  ImGui::Text("%.4g", skeleton.joints[std::size_t(joint)].radius);
  // The local rotation at the current frame, typed in as Blender's XYZ Euler angles.
  property_label("Rotation");
  const glm::dvec3 degrees = joint_rotation_degrees(state, joint);
  double angles[3] = {degrees.x, degrees.y, degrees.z};
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputScalarN("##rotation", ImGuiDataType_Double, angles, 3, nullptr, nullptr, "%.1f",
                          ImGuiInputTextFlags_EnterReturnsTrue))
    set_joint_rotation_degrees(state, joint, {angles[0], angles[1], angles[2]});
  ImGui::TextDisabled(
      "X Y Z degrees at frame %s",
      state.document->animation
          ? std::to_string(int(std::lround(state.document->animation->frame))).c_str()
          : "1");
  const auto keys = animation_key_frames(*state.document, joint);
  ImGui::TextDisabled(
      "%zu key(s)%s", keys.size(),
      state.document->animation && state.document->animation->pose_edits.count(joint)
          ? "; posed, not keyed (I keys it)"
          : "");
  // Weights belong to the bones a joint starts, so an end joint has none to show.
  if (skeleton.child_counts()[std::size_t(joint)] == 0)
    ImGui::TextColored(kMutedColor, "no bone: moves nothing");
  if (ImGui::Button("Key (I)")) insert_key(state, joint);
  ImGui::SameLine();
  if (ImGui::Button("Split bone"))
    split_bone(state, joint);
  else if ((ImGui::SameLine(), ImGui::Button("Delete")))
    delete_joint(state, joint);
}

}  // namespace

void begin_rename(AppState& state, int joint) {
  if (!state.document || !state.document->rig || joint < 0) return;
  state.renaming_joint = joint;
  state.rename_buffer = state.document->rig->skeleton.joints[std::size_t(joint)].name;
}

void draw_outliner(AppState& state, const Rect& rect) {
  if (begin_panel("Outliner", rect)) {
    if (state.document) {
      const std::string name = state.document->mesh.file.filename().string();
      ImGui::SetNextItemOpen(true, ImGuiCond_Once);
      if (ImGui::TreeNode("scene", "%s", name.c_str())) {
        ImGui::TreeNodeEx("mesh", ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen,
                          "Mesh  (%zu vertices)", state.document->report.vertices);
        if (const FileSkeleton& artist = state.document->mesh.file_skeleton; !artist.empty()) {
          // The file's own rig, for comparison with ours: pink, as the viewport draws it.
          ImGui::PushStyleColor(
              ImGuiCol_Text,
              ImVec4(kArtistSkeletonColor.r, kArtistSkeletonColor.g, kArtistSkeletonColor.b, 1.0f));
          const bool open =
              ImGui::TreeNode("artist", "Artist skeleton  (%zu joints, the file's)", artist.size());
          ImGui::PopStyleColor();
          if (ImGui::IsItemHovered())
            ImGui::SetTooltip("The skeleton %s brings, drawn in pink (View > Artist skeleton)",
                              name.c_str());
          if (open) {
            std::vector<int> depth(artist.size(), 0);
            for (std::size_t j = 0; j < artist.size(); ++j) {
              if (artist.parents[j] >= 0) depth[j] = depth[std::size_t(artist.parents[j])] + 1;
              ImGui::Text("%*s%s", 2 * std::min(depth[j], 12), "", artist.names[j].c_str());
            }
            ImGui::TreePop();
          }
        }
        if (state.document->rig) {
          const Skeleton& skeleton = state.document->rig->skeleton;
          std::vector<std::vector<int>> children(skeleton.joints.size());
          for (int j = 0; j < int(skeleton.joints.size()); ++j) {
            if (skeleton.joints[j].parent >= 0) children[skeleton.joints[j].parent].push_back(j);
          }
          ImGui::SetNextItemOpen(true, ImGuiCond_Once);
          if (ImGui::TreeNode("skeleton", "Skeleton  (%zu joints)", skeleton.joints.size())) {
            for (int j = 0; j < int(skeleton.joints.size()); ++j) {
              if (skeleton.joints.size() != children.size()) break;  // edited meanwhile
              if (skeleton.joints[j].parent < 0) draw_joint_tree(state, skeleton, children, j);
            }
            ImGui::TreePop();
          }
        }
        ImGui::TreePop();
      }
      if (state.document->rig && state.selected_joint >= 0 &&
          state.selected_joint < int(state.document->rig->skeleton.joints.size())) {
        draw_joint_properties(state, state.selected_joint);
      }
    }
    if (!state.document || !state.document->rig) {
      ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
      ImGui::TextWrapped(
          "Skeleton: none yet. Press Rig in the Pipeline panel; the joints are listed "
          "here as a tree, from the root to every limb tip.");
      ImGui::PopStyleColor();
    }
  }
  ImGui::End();
}

}  // namespace a3d
