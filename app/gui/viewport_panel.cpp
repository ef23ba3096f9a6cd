#include "app/gui/viewport_panel.h"

#include "app/gui/application.h"
#include "app/gui/parts_panel.h"
#include "app/gui/shortcuts.h"
#include "app/gui/viewport_tools.h"
#include "app/gui/viewport_uploads.h"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

namespace a3d {
namespace {

// Viewport navigation while the pointer is over it (Blender's middle mouse, Maya's Alt).
void handle_viewport_input(AppState& state, float viewport_height) {
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 delta = io.MouseDelta;
  const bool middle = ImGui::IsMouseDown(ImGuiMouseButton_Middle);
  const bool alt_left = io.KeyAlt && ImGui::IsMouseDown(ImGuiMouseButton_Left);
  const bool alt_right = io.KeyAlt && ImGui::IsMouseDown(ImGuiMouseButton_Right);
  if ((middle && io.KeyShift) || (io.KeyAlt && middle)) {
    state.camera.pan(delta.x, delta.y, viewport_height);
  } else if (middle && io.KeyCtrl) {
    state.camera.zoom(-delta.y * 0.05f);
  } else if (middle || alt_left) {
    state.camera.orbit(delta.x, delta.y, viewport_height);
  } else if (alt_right) {
    state.camera.zoom(delta.x * 0.02f - delta.y * 0.02f);
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) state.camera.zoom(io.MouseWheel);
}

// Joints where the viewport draws them: posed, or at rest while the rest pose is edited.
std::vector<glm::vec3> shown_joints(const AppState& state) {
  std::vector<glm::vec3> joints;
  if (!state.document || !state.document->rig) return joints;
  const Skeleton& skeleton = state.document->rig->skeleton;
  const Animation* animation = state.document->animation ? &*state.document->animation : nullptr;
  const bool posed = !state.edit_rest_pose && animation &&
                     animation->posed_joints.size() == skeleton.joints.size();
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    joints.emplace_back(posed ? animation->posed_joints[j] : skeleton.joints[j].position);
  return joints;
}

// Frames the selected joint and the bones around it, with room to see what they move.
void frame_selected_joint(AppState& state, float aspect) {
  if (!state.document || !state.document->rig || state.selected_joint < 0) return;
  const std::vector<glm::vec3> joints = shown_joints(state);
  const Skeleton& skeleton = state.document->rig->skeleton;
  const glm::vec3 centre = joints[std::size_t(state.selected_joint)];
  float reach = 0.08f * state.document->report.bbox.diagonal();
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (int(j) == state.selected_joint || skeleton.joints[j].parent == state.selected_joint ||
        skeleton.joints[std::size_t(state.selected_joint)].parent == int(j))
      reach = std::max(reach, glm::length(joints[j] - centre));
  BoundingBox box{centre - glm::vec3(reach), centre + glm::vec3(reach)};
  state.camera.frame(box, aspect);
}

// The parent's posed frame: the axes the selected joint's rotation turns about.
std::array<glm::vec3, 3> rotation_axes(const AppState& state, int joint) {
  std::array<glm::vec3, 3> axes{glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)};
  const Document& document = *state.document;
  const int parent = document.rig->skeleton.joints[std::size_t(joint)].parent;
  if (parent < 0 || !document.animation || state.edit_rest_pose) return axes;
  const Pose& pose = document.animation->pose;
  if (pose.local.size() != document.rig->skeleton.joints.size()) return axes;
  const glm::dmat3 frame(
      compute_skinning_transforms(document.rig->skeleton, pose)[std::size_t(parent)]);
  for (int i = 0; i < 3; ++i) axes[std::size_t(i)] = glm::normalize(glm::vec3(frame[i]));
  return axes;
}

void draw_label(ImDrawList* draw, ImVec2 at, const char* text, ImU32 color) {
  const ImVec2 text_size = ImGui::CalcTextSize(text);
  draw->AddRectFilled(ImVec2(at.x - 4, at.y - 2),
                      ImVec2(at.x + text_size.x + 4, at.y + text_size.y + 2),
                      IM_COL32(20, 22, 26, 200), 3.0f);
  draw->AddText(at, color, text);
}

// Clicking joints and bones, their labels, the rotation gizmo (pose) and moving joints in the
// view plane (rest pose). Drags are previewed and become one edit when the button goes up.
void handle_joint_tools(AppState& state, ImDrawList* draw, ImVec2 origin, ImVec2 size,
                        bool hovered) {
  if (!state.document || !state.document->rig || !state.skeleton_style.control) return;
  const ImGuiIO& io = ImGui::GetIO();
  const Skeleton& skeleton = state.document->rig->skeleton;
  const float aspect = size.x / std::max(size.y, 1.0f);
  const glm::mat4 view = state.camera.view_matrix();
  ScreenProjector projector{state.camera.projection_matrix(aspect) * view, {size.x, size.y}};
  const glm::vec2 pointer(io.MousePos.x - origin.x, io.MousePos.y - origin.y);
  const std::vector<glm::vec3> joints = shown_joints(state);
  std::vector<int> parents;
  for (const Joint& joint : skeleton.joints) parents.push_back(joint.parent);
  auto screen = [&](glm::vec2 p) { return ImVec2(origin.x + p.x, origin.y + p.y); };

  ViewportDrag& drag = state.viewport_drag;
  const int selected = state.selected_joint;
  const bool posing = !state.edit_rest_pose && selected >= 0 && selected < int(joints.size());
  GizmoRings rings;
  int hovered_ring = -1;
  if (posing) {
    rings.centre = joints[std::size_t(selected)];
    rings.radius = world_size_of_pixels(view, state.camera.vertical_fov_radians(), size.y,
                                        rings.centre, 70.0f);
    const auto axes = rotation_axes(state, selected);
    for (int i = 0; i < 3; ++i) rings.axes[i] = axes[std::size_t(i)];
    if (hovered && drag.kind == ViewportDrag::Kind::kNone)
      hovered_ring = rings.hit(projector, pointer);
  }

  const bool navigating = io.KeyAlt || ImGui::IsMouseDown(ImGuiMouseButton_Middle);
  if (hovered && !navigating && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    if (hovered_ring >= 0) {
      Animation& animation = ensure_animation(state);
      set_playing(state, false);
      set_playback_frame(state, std::round(animation.frame));
      drag = {};
      drag.kind = ViewportDrag::Kind::kRotate;
      drag.joint = selected;
      drag.axis = hovered_ring;
      drag.axis_world = rings.axes[hovered_ring];
      drag.last_angle = pointer_angle(projector, rings.centre, pointer);
      drag.start_rotation = joint_local_rotation(state, selected);
      drag.start_pose_edits = animation.pose_edits;
    } else {
      const int picked = pick_joint(projector, joints, parents, pointer);
      select_joint(state, picked);
      if (picked >= 0 && state.edit_rest_pose) {
        drag = {};
        drag.kind = ViewportDrag::Kind::kMove;
        drag.joint = picked;
        drag.start_position = skeleton.joints[std::size_t(picked)].position;
        drag.start_mouse = pointer;
      }
    }
  }
  if (drag.kind == ViewportDrag::Kind::kRotate) {
    const float angle = pointer_angle(projector, rings.centre, pointer);
    drag.turned += ring_drag_turn(view, drag.axis_world, drag.last_angle, angle);
    drag.last_angle = angle;
    glm::dvec3 axis(0.0);
    axis[drag.axis] = 1.0;
    const glm::dquat rotation = glm::angleAxis(drag.turned, axis) * drag.start_rotation;
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      preview_joint_rotation(state, drag.joint, rotation);
    } else {
      if (std::abs(drag.turned) > 1e-6)
        set_joint_rotation(state, drag.joint, rotation, &drag.start_pose_edits);
      drag = {};
    }
  } else if (drag.kind == ViewportDrag::Kind::kMove) {
    const glm::vec3 anchor(drag.start_position);
    const glm::dvec3 position =
        drag.start_position + glm::dvec3(projector.unproject_on_plane(pointer, anchor) -
                                         projector.unproject_on_plane(drag.start_mouse, anchor));
    const bool moved = glm::length(pointer - drag.start_mouse) > 2.0f;
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      if (moved) preview_joint_position(state, drag.joint, position);
    } else {
      if (moved) move_joint(state, drag.joint, position, &drag.start_position);
      drag = {};
    }
  }

  // Blender's axis colours; the ring under the pointer or in hand brighter and thicker.
  if (posing) {
    static const ImU32 kRingColors[3] = {IM_COL32(230, 70, 80, 255), IM_COL32(120, 200, 60, 255),
                                         IM_COL32(60, 130, 240, 255)};
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<glm::vec2> outline = rings.outline(projector, axis);
      std::vector<ImVec2> points;
      for (const glm::vec2& p : outline) points.push_back(screen(p));
      const bool active =
          (drag.kind == ViewportDrag::Kind::kRotate && drag.axis == axis) || hovered_ring == axis;
      ImU32 color = kRingColors[axis];
      if (active) color = (color & 0x00FFFFFF) | 0xFF000000;
      draw->AddPolyline(points.data(), int(points.size()),
                        active ? color : (color & 0x00FFFFFF) | 0xC0000000, ImDrawFlags_None,
                        active ? 4.0f : 2.0f);
    }
  }
  const ImU32 label_color = IM_COL32(255, 170, 70, 255);
  if (selected >= 0 && selected < int(joints.size())) {
    if (auto p = projector.project(joints[std::size_t(selected)]))
      draw_label(draw, ImVec2(screen(*p).x + 12, screen(*p).y - 22),
                 skeleton.joints[std::size_t(selected)].name.c_str(), label_color);
  }
  if (hovered && drag.kind == ViewportDrag::Kind::kNone && hovered_ring < 0) {
    const int under = pick_joint(projector, joints, parents, pointer);
    if (under >= 0 && under != selected)
      if (auto p = projector.project(joints[std::size_t(under)]))
        draw_label(draw, ImVec2(screen(*p).x + 12, screen(*p).y - 22),
                   skeleton.joints[std::size_t(under)].name.c_str(), IM_COL32(210, 214, 220, 255));
  }
  if (state.edit_rest_pose) {
    const char* banner = "Rest pose: drag a joint to move it (Tab: pose)";
    draw_label(draw, ImVec2(origin.x + size.x - ImGui::CalcTextSize(banner).x - 14, origin.y + 8),
               banner, IM_COL32(255, 200, 120, 255));
  }
}

// Home and F (and a new model, a new up axis) ask for the view to be framed; done here, where
// the view's aspect is known.
void apply_frame_requests(AppState& state, float aspect) {
  if (state.frame_all_requested && state.document) {
    // The model as it stands now: a clip may have carried it far from its rest place.
    const auto& animation = state.document->animation;
    const bool posed = !state.edit_rest_pose && animation && !animation->posed_positions.empty();
    state.camera.frame(
        posed ? compute_bounding_box(animation->posed_positions) : state.document->report.bbox,
        aspect);
    state.frame_all_requested = false;
  }
  if (state.frame_selected_requested) {
    state.frame_selected_requested = false;
    frame_selected_joint(state, aspect);
  }
}

}  // namespace

bool same_picture(const ViewportPicture& a, const ViewportPicture& b) {
  // A style field added later must be compared here too.
  static_assert(sizeof(ViewportStyle) == 5 * sizeof(bool) + sizeof(Shading));
  static_assert(sizeof(SkeletonOverlayStyle) == 5 * sizeof(bool));
  const ViewportStyle &s = a.style, &t = b.style;
  const SkeletonOverlayStyle &o = a.overlays, &p = b.overlays;
  return a.width == b.width && a.height == b.height && a.view == b.view &&
         a.projection == b.projection && s.wireframe == t.wireframe && s.grid == t.grid &&
         s.vertex_colors == t.vertex_colors && s.xray == t.xray && s.weights == t.weights &&
         s.shading == t.shading && o.thinned == p.thinned && o.pruned == p.pruned &&
         o.control == p.control && o.graphs == p.graphs && o.artist == p.artist;
}

void draw_viewport(AppState& state, ViewportResources& viewport, const Rect& rect) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  if (begin_panel("Viewport", rect,
                  ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 size = ImGui::GetContentRegionAvail();
    const int width = std::max(int(size.x), 1), height = std::max(int(size.y), 1);

    // The renderers change only here; any upload means a new picture.
    const bool uploaded = upload_viewport_changes(state, viewport);
    apply_frame_requests(state, float(width) / float(height));

    const ViewportPicture picture{width,
                                  height,
                                  state.camera.view_matrix(),
                                  state.camera.projection_matrix(float(width) / float(height)),
                                  state.viewport_style,
                                  state.skeleton_style};
    if (uploaded || !viewport.drawn || !same_picture(*viewport.drawn, picture)) {
      viewport.framebuffer.begin(width, height);
      viewport.renderer.draw(state.camera, width, height, state.viewport_style);
      viewport.skeleton_renderer.draw(state.camera, width, height, state.skeleton_style);
      viewport.framebuffer.end();
      viewport.drawn = picture;
      ++viewport.pictures;
    }

    ImGui::InvisibleButton("scene", size,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    const bool hovered = ImGui::IsItemHovered();
    if (ImGui::IsItemActive() || hovered) handle_viewport_input(state, size.y);
    if (ImGui::IsWindowFocused() || hovered) handle_shortcuts(state, KeyContext::kViewport);

    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddImage(reinterpret_cast<ImTextureID>(std::intptr_t(viewport.framebuffer.texture())),
                   origin, ImVec2(origin.x + size.x, origin.y + size.y), ImVec2(0, 1),
                   ImVec2(1, 0));
    draw->PushClipRect(origin, ImVec2(origin.x + size.x, origin.y + size.y), true);
    handle_joint_tools(state, draw, origin, size, hovered);
    draw->PopClipRect();
    // The part under the pointer, highlighted and named, while the pointer rests over the view.
    const ImGuiIO& io = ImGui::GetIO();
    const bool resting = hovered && !io.KeyAlt && !ImGui::IsAnyMouseDown() &&
                         state.viewport_drag.kind == ViewportDrag::Kind::kNone;
    hover_viewport_part(
        state,
        {state.camera.projection_matrix(float(width) / float(height)) * state.camera.view_matrix(),
         {size.x, size.y}},
        {io.MousePos.x - origin.x, io.MousePos.y - origin.y}, resting);
    const ImU32 label = ImGui::GetColorU32(ImVec4(0.85f, 0.87f, 0.9f, 0.9f));
    if (state.document) {
      const std::string caption = state.document->mesh.file.filename().string() + "   " +
                                  std::to_string(state.document->report.vertices) + " vertices, " +
                                  std::to_string(state.document->report.faces) + " faces";
      draw->AddText(ImVec2(origin.x + 10, origin.y + 8), label, caption.c_str());
    } else {
      draw->AddText(ImVec2(origin.x + 10, origin.y + 8), label,
                    "No model. File > Open, or drop an .off or .obj file here.");
    }
    draw->AddText(ImVec2(origin.x + 10, origin.y + size.y - 22), ImGui::GetColorU32(kMutedColor),
                  "Click a joint to select   Drag a ring to rotate   I key   Middle-drag orbit   "
                  "Shift+middle pan   Wheel zoom   F frame   F1 help");
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace a3d
