#include "app/gui/outliner_panel.h"

#include "app/gui/application.h"
#include "app/gui/keymap.h"
#include "app/gui/menu_bar.h"
#include "app/gui/operators.h"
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

// A name cut at the panel's edge ("Artist skeleton (37 joints, the fi") shows whole as a
// tooltip. `text_x`: where the item's text starts on screen.
void tooltip_if_cut(const char* text, float text_x) {
  if (!ImGui::IsItemHovered()) return;
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  if (text_x + ImGui::CalcTextSize(text).x > right) ImGui::SetTooltip("%s", text);
}

// The joint the tree last scrolled to, kept in the panel's own storage: the tree scrolls to a
// joint selected anywhere (the viewport, a script) once, and the user may scroll away after.
constexpr ImGuiID kScrolledTo = 0x5c2011ed;

// The operators that act on a joint, on the row right-clicked (it is selected first).
void draw_joint_context_menu(AppState& state) {
  if (!ImGui::BeginPopupContextItem()) return;
  for (const Operator& op : operators())
    if (op.on_selected_joint && op.in_menu) draw_operator_items(state, op);
  ImGui::EndPopup();
}

void draw_joint_tree(AppState& state, const Skeleton& skeleton,
                     const std::vector<std::vector<int>>& children, int joint,
                     const std::vector<bool>& reveal) {
  const bool leaf = children[joint].empty();
  ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen |
                             ImGuiTreeNodeFlags_SpanAvailWidth;
  if (leaf) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
  if (joint == state.selected_joint) flags |= ImGuiTreeNodeFlags_Selected;
  const bool renaming = state.renaming_joint == joint;
  // Opened down to a joint selected elsewhere, so its row can be scrolled to.
  if (!reveal.empty() && reveal[std::size_t(joint)] && !leaf) ImGui::SetNextItemOpen(true);
  const float text_x = ImGui::GetCursorScreenPos().x + ImGui::GetTreeNodeToLabelSpacing();
  const bool open = ImGui::TreeNodeEx(reinterpret_cast<void*>(std::intptr_t(joint)), flags, "%s",
                                      renaming ? "" : skeleton.joints[joint].name.c_str());
  if (!renaming) tooltip_if_cut(skeleton.joints[joint].name.c_str(), text_x);
  if (!reveal.empty() && joint == state.selected_joint) {
    ImGui::SetScrollHereY(0.5f);
    ImGui::GetStateStorage()->SetInt(kScrolledTo, joint);
  }
  if (ImGui::IsItemClicked() || ImGui::IsItemClicked(ImGuiMouseButton_Right)) {
    select_joint(state, joint);
    ImGui::GetStateStorage()->SetInt(kScrolledTo, joint);  // in view already: no jump
  }
  draw_joint_context_menu(state);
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
      draw_joint_tree(state, skeleton, children, child, reveal);
    }
    ImGui::TreePop();
  }
}

// The joints on the way from the root to `joint` (itself included), to open them; empty
// when the tree has scrolled to it already.
std::vector<bool> joints_to_reveal(const Skeleton& skeleton, int joint) {
  if (joint < 0 || joint >= int(skeleton.joints.size()) ||
      ImGui::GetStateStorage()->GetInt(kScrolledTo, -1) == joint)
    return {};
  std::vector<bool> reveal(skeleton.joints.size(), false);
  for (int j = joint; j >= 0 && !reveal[std::size_t(j)]; j = skeleton.joints[std::size_t(j)].parent)
    reveal[std::size_t(j)] = true;
  return reveal;
}

void draw_scene_tree(AppState& state) {
  if (!state.document) {
    ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
    ImGui::TextWrapped("No model open: File > Open, or drop a mesh on the window.");
    ImGui::PopStyleColor();
    return;
  }
  if (state.selected_joint < 0) ImGui::GetStateStorage()->SetInt(kScrolledTo, -1);
  const std::string name = state.document->mesh.file.filename().string();
  const std::vector<bool> reveal =
      state.document->rig ? joints_to_reveal(state.document->rig->skeleton, state.selected_joint)
                          : std::vector<bool>{};
  ImGui::SetNextItemOpen(true, reveal.empty() ? ImGuiCond_Once : ImGuiCond_Always);
  float text_x = ImGui::GetCursorScreenPos().x + ImGui::GetTreeNodeToLabelSpacing();
  const bool scene_open = ImGui::TreeNode("scene", "%s", name.c_str());
  tooltip_if_cut(name.c_str(), text_x);
  if (scene_open) {
    ImGui::TreeNodeEx("mesh", ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen,
                      "Mesh  (%zu vertices)", state.document->report.vertices);
    if (const FileSkeleton& artist = state.document->mesh.file_skeleton; !artist.empty()) {
      // The file's own rig, for comparison with ours: pink, as the viewport draws it.
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(kArtistSkeletonColor.r, kArtistSkeletonColor.g,
                                                  kArtistSkeletonColor.b, 1.0f));
      const std::string label =
          "Artist skeleton  (" + std::to_string(artist.size()) + " joints, the file's)";
      const bool open = ImGui::TreeNode("artist", "%s", label.c_str());
      ImGui::PopStyleColor();
      // The whole name too: the panel is narrow and cuts it.
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s\nThe skeleton %s brings, drawn in pink (View > Artist skeleton)",
                          label.c_str(), name.c_str());
      if (open) {
        std::vector<int> depth(artist.size(), 0);
        for (std::size_t j = 0; j < artist.size(); ++j) {
          if (artist.parents[j] >= 0) depth[j] = depth[std::size_t(artist.parents[j])] + 1;
          const float indent =
              ImGui::GetStyle().IndentSpacing * 0.5f * float(std::min(depth[j], 12));
          ImGui::SetCursorPosX(ImGui::GetCursorPosX() + indent);
          text_x = ImGui::GetCursorScreenPos().x;
          ImGui::TextUnformatted(artist.names[j].c_str());
          tooltip_if_cut(artist.names[j].c_str(), text_x);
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
      ImGui::SetNextItemOpen(true, reveal.empty() ? ImGuiCond_Once : ImGuiCond_Always);
      if (ImGui::TreeNode("skeleton", "Skeleton  (%zu joints)", skeleton.joints.size())) {
        for (int j = 0; j < int(skeleton.joints.size()); ++j) {
          if (skeleton.joints.size() != children.size()) break;  // edited meanwhile
          if (skeleton.joints[j].parent < 0) draw_joint_tree(state, skeleton, children, j, reveal);
        }
        ImGui::TreePop();
      }
    }
    ImGui::TreePop();
  }
  if (!state.document->rig) {
    ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
    ImGui::TextWrapped(
        "Skeleton: none yet. Press Rig in the Pipeline panel; the joints are listed "
        "here as a tree, from the root to every limb tip.");
    ImGui::PopStyleColor();
  }
}

// The selection's Properties, below the tree and always in view whatever the tree's length:
// what a new user looks for first (name, label, rotation, Key) at the top.
void draw_joint_properties(AppState& state, int joint) {
  const Skeleton& skeleton = state.document->rig->skeleton;
  const Joint& j = skeleton.joints[std::size_t(joint)];
  const float name_x = ImGui::GetCursorScreenPos().x;
  ImGui::TextUnformatted(j.name.c_str());
  tooltip_if_cut(j.name.c_str(), name_x);
  const JointLabels& labels = current_joint_labels(state);
  if (std::size_t(joint) < labels.labels.size()) {
    const BodySide side = labels.sides[std::size_t(joint)];
    property_label("Label");
    ImGui::Text("%s%s%s", side == BodySide::kCenter ? "" : body_side_name(side),
                side == BodySide::kCenter ? "" : " ",
                joint_label_name(labels.labels[std::size_t(joint)]));
  }
  // The local rotation at the current frame, typed in as Blender's XYZ Euler angles.
  property_label("Rotation");
  const glm::dvec3 degrees = joint_rotation_degrees(state, joint);
  double angles[3] = {degrees.x, degrees.y, degrees.z};
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputScalarN("##rotation", ImGuiDataType_Double, angles, 3, nullptr, nullptr, "%.1f",
                          ImGuiInputTextFlags_EnterReturnsTrue))
    set_joint_rotation_degrees(state, joint, {angles[0], angles[1], angles[2]});
  const auto keys = animation_key_frames(*state.document, joint);
  const bool posed =
      state.document->animation && state.document->animation->pose_edits.count(joint);
  const std::string key_button = "Key (" + shortcut_label("insert-key") + ")";
  if (ImGui::Button(key_button.c_str())) run_operator(state, "insert-key");
  ImGui::SameLine();
  ImGui::TextDisabled(
      "frame %s, %zu key(s)%s",
      state.document->animation
          ? std::to_string(int(std::lround(state.document->animation->frame))).c_str()
          : "1",
      keys.size(), posed ? "; posed, not keyed" : "");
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
  property_label("From parent");
  ImGui::Text("%.4g", skeleton.bone_length(joint));
  property_label("Radius");
  ImGui::Text("%.4g", skeleton.joints[std::size_t(joint)].radius);
  // Weights belong to the bones a joint starts, so an end joint has none to show.
  if (skeleton.child_counts()[std::size_t(joint)] == 0)
    ImGui::TextColored(kMutedColor, "no bone: moves nothing");
  // The same operators as the Rig menu and their keys: disabled with the reason where they
  // cannot run (Delete outside the rest pose).
  // Short labels, to fit the panel: the tooltip says the rest.
  for (const auto& [id, label] :
       {std::pair{"rename-joint", "Rename"}, std::pair{"split-bone", "Split"},
        std::pair{"delete-joint", "Delete"}}) {
    const Operator& op = *find_operator(id);
    const std::optional<std::string> reason = poll_operator(op, state);
    ImGui::BeginDisabled(reason.has_value());
    const bool clicked = ImGui::Button(label);
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("%s", reason ? reason->c_str() : op.description);
    if (clicked) {
      run_operator(state, op);
      return;  // the skeleton may have changed: drawn afresh next frame
    }
    ImGui::SameLine();
  }
  ImGui::NewLine();
}

void draw_properties(AppState& state) {
  ImGui::Separator();
  ImGui::TextDisabled("Properties");
  const Document* document = state.document ? &*state.document : nullptr;
  if (document && document->rig && state.selected_joint >= 0 &&
      state.selected_joint < int(document->rig->skeleton.joints.size())) {
    draw_joint_properties(state, state.selected_joint);
    return;
  }
  ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
  ImGui::TextWrapped(document && document->rig
                         ? "No joint selected: click one in the viewport or the tree above."
                         : "Nothing to show until the model has a skeleton.");
  ImGui::PopStyleColor();
}

}  // namespace

void begin_rename(AppState& state, int joint) {
  if (!state.document || !state.document->rig || joint < 0) return;
  state.renaming_joint = joint;
  state.rename_buffer = state.document->rig->skeleton.joints[std::size_t(joint)].name;
}

void draw_outliner(AppState& state, const Rect& rect) {
  if (begin_panel("Outliner", rect)) {
    // The tree scrolls above; the Properties of the selection stay below it, in view.
    const float line = ImGui::GetFrameHeightWithSpacing();
    const float properties_height = std::min(ImGui::GetContentRegionAvail().y * 0.6f, 12.5f * line);
    // Deep chains (a hand's fingers) run past the panel's edge: the tree scrolls sideways too.
    if (ImGui::BeginChild("tree", ImVec2(0, -properties_height), false,
                          ImGuiWindowFlags_HorizontalScrollbar))
      draw_scene_tree(state);
    ImGui::EndChild();
    if (ImGui::BeginChild("properties", ImVec2(0, 0))) draw_properties(state);
    ImGui::EndChild();
  }
  ImGui::End();
}

}  // namespace a3d
