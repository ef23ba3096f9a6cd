#include "app/gui/panels.h"

#include "app/gui/application.h"
#include "app/gui/library_panel.h"
#include "app/gui/parts_panel.h"
#include "app/gui/project_dialogs.h"
#include "app/gui/viewport_tools.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <glm/gtc/quaternion.hpp>

namespace a3d {
namespace {

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                         ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus;

const ImVec4 kWarningColor(1.0f, 0.78f, 0.35f, 1.0f);
const ImVec4 kErrorColor(1.0f, 0.45f, 0.40f, 1.0f);
const ImVec4 kMutedColor(0.62f, 0.64f, 0.68f, 1.0f);

struct Rect {
  ImVec2 pos, size;
};

struct Layout {
  Rect outliner, viewport, pipeline, timeline, log, status;
};

Layout compute_layout(ImVec2 origin, ImVec2 size, float menu_height, float status_height) {
  const float side_left = std::clamp(size.x * 0.17f, 200.0f, 300.0f);
  // The Pipeline panel is the wider side: its Parts list has six columns.
  const float side_right = std::clamp(size.x * 0.22f, 250.0f, 380.0f);
  const float bottom = std::clamp(size.y * 0.22f, 140.0f, 260.0f);
  const float top = origin.y + menu_height;
  const float middle_height = size.y - menu_height - bottom - status_height;
  const float bottom_top = top + middle_height;
  const float log_width = std::clamp(size.x * 0.36f, 320.0f, 620.0f);
  Layout layout;
  layout.outliner = {{origin.x, top}, {side_left, middle_height}};
  layout.viewport = {{origin.x + side_left, top}, {size.x - side_left - side_right, middle_height}};
  layout.pipeline = {{origin.x + size.x - side_right, top}, {side_right, middle_height}};
  layout.timeline = {{origin.x, bottom_top}, {size.x - log_width, bottom}};
  layout.log = {{origin.x + size.x - log_width, bottom_top}, {log_width, bottom}};
  layout.status = {{origin.x, origin.y + size.y - status_height}, {size.x, status_height}};
  return layout;
}

bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra = 0) {
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  return ImGui::Begin(name, nullptr, kPanelFlags | extra);
}

void begin_rename(AppState& state, int joint) {
  if (!state.document || !state.document->rig || joint < 0) return;
  state.renaming_joint = joint;
  state.rename_buffer = state.document->rig->skeleton.joints[std::size_t(joint)].name;
}

void draw_menu_bar(AppState& state) {
  if (!ImGui::BeginMainMenuBar()) return;
  draw_file_menu(state);
  const bool rigged = state.document && state.document->rig;
  const bool joint_selected = rigged && state.selected_joint >= 0;
  const bool has_clip = state.document && state.document->animation;
  if (ImGui::BeginMenu("Edit")) {
    const bool can_undo = state.document && state.document->history.can_undo();
    const bool can_redo = state.document && state.document->history.can_redo();
    if (ImGui::MenuItem(undo_label(state).c_str(), "Ctrl+Z", false, can_undo)) undo(state);
    if (ImGui::MenuItem(redo_label(state).c_str(), "Ctrl+Shift+Z / Ctrl+Y", false, can_redo))
      redo(state);
    ImGui::Separator();
    if (ImGui::MenuItem("Rename joint", "F2 / double-click", false, joint_selected))
      begin_rename(state, state.selected_joint);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Pose")) {
    if (ImGui::MenuItem("Insert key (selected joint)", "I", false, joint_selected))
      insert_key(state, state.selected_joint);
    if (ImGui::MenuItem("Insert key (all joints)", "Shift+I", false, rigged)) insert_key(state, -1);
    if (ImGui::MenuItem("Delete key", "Alt+I", false, has_clip))
      delete_key(state, state.selected_joint);
    ImGui::Separator();
    if (ImGui::MenuItem("Clear rotation", "Alt+R", false, joint_selected))
      set_joint_rotation(state, state.selected_joint, glm::dquat(1.0, 0.0, 0.0, 0.0));
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Rig")) {
    ImGui::MenuItem("Edit rest pose", "Tab", &state.edit_rest_pose, rigged);
    ImGui::Separator();
    if (ImGui::MenuItem("Split bone (add a joint on it)", nullptr, false, joint_selected))
      split_bone(state, state.selected_joint);
    if (ImGui::MenuItem("Delete joint", "X (rest pose)", false, joint_selected))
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
    if (ImGui::MenuItem(has_clip && state.document->animation->playing ? "Pause" : "Play", "Space",
                        false, has_clip))
      set_playing(state, !state.document->animation->playing);
    if (ImGui::MenuItem("Next key", "Up", false, has_clip)) jump_to_key(state, 1);
    if (ImGui::MenuItem("Previous key", "Down", false, has_clip)) jump_to_key(state, -1);
    ImGui::Separator();
    const int at = has_clip ? int(std::lround(state.document->animation->frame)) : 1;
    if (ImGui::MenuItem("Insert frame before the current one", "Ctrl+Shift+=", false, rigged))
      insert_frames(state, at, 1);
    if (ImGui::MenuItem("Remove the current frame", "Ctrl+Shift+-", false, has_clip))
      remove_frames(state, at, 1);
    ImGui::Separator();
    if (ImGui::MenuItem("Delete key", "Delete (over the timeline)", false, has_clip))
      delete_key(state, state.selected_joint);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Wireframe overlay", "Shift+W", &state.viewport_style.wireframe);
    ImGui::MenuItem("Ground grid", nullptr, &state.viewport_style.grid);
    ImGui::MenuItem("Vertex colours", nullptr, &state.viewport_style.vertex_colors);
    ImGui::MenuItem("X-ray surface", "Alt+Z", &state.viewport_style.xray);
    ImGui::MenuItem("Weight heat map", nullptr, &state.viewport_style.weights);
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
    if (ImGui::MenuItem("Frame all", "Home")) state.frame_all_requested = true;
    if (ImGui::MenuItem("Frame selected", "F / Numpad .", false, joint_selected))
      state.frame_selected_requested = true;
    if (ImGui::MenuItem("Front", "Numpad 1")) state.camera.set_view(OrbitCamera::View::kFront);
    if (ImGui::MenuItem("Right", "Numpad 3")) state.camera.set_view(OrbitCamera::View::kRight);
    if (ImGui::MenuItem("Top", "Numpad 7")) state.camera.set_view(OrbitCamera::View::kTop);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::MenuItem("Controls", "F1", &state.show_controls_help);
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void handle_shortcuts(AppState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  handle_file_shortcuts(state);
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) state.show_controls_help = !state.show_controls_help;
  const bool shift = io.KeyShift;
  if (io.KeyCtrl && !io.KeyAlt && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) {
    if (shift)
      redo(state);
    else
      undo(state);
  }
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) redo(state);
  if (io.KeyAlt && !io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false))
    state.viewport_style.xray = !state.viewport_style.xray;
  const bool rigged = state.document && state.document->rig;
  const bool joint_selected = rigged && state.selected_joint >= 0;
  if (rigged && !io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_I, false)) {
    if (io.KeyAlt)
      delete_key(state, state.selected_joint);
    else if (shift)
      insert_key(state, -1);
    else if (joint_selected)
      insert_key(state, state.selected_joint);
    else
      state.log.warning("Select a joint to key it (Shift+I keys every joint)");
  }
  if (joint_selected && io.KeyAlt && ImGui::IsKeyPressed(GLFW_KEY_R, false))
    set_joint_rotation(state, state.selected_joint, glm::dquat(1.0, 0.0, 0.0, 0.0));
  if (rigged && !io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_TAB, false)) {
    state.edit_rest_pose = !state.edit_rest_pose;
    ++state.rig_revision;
  }
  if (joint_selected && ImGui::IsKeyPressed(GLFW_KEY_F2, false))
    begin_rename(state, state.selected_joint);
  if (joint_selected && (ImGui::IsKeyPressed(GLFW_KEY_KP_DECIMAL, false) ||
                         (!io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_F, false))))
    state.frame_selected_requested = true;
  if (joint_selected && state.edit_rest_pose && !io.KeyCtrl &&
      ImGui::IsKeyPressed(GLFW_KEY_X, false))
    delete_joint(state, state.selected_joint);
  if (rigged && io.KeyCtrl && shift && ImGui::IsKeyPressed(GLFW_KEY_EQUAL, false))
    insert_frames(
        state, state.document->animation ? int(std::lround(state.document->animation->frame)) : 1,
        1);
  if (rigged && io.KeyCtrl && shift && state.document->animation &&
      ImGui::IsKeyPressed(GLFW_KEY_MINUS, false))
    remove_frames(state, int(std::lround(state.document->animation->frame)), 1);
  if (io.KeyShift && ImGui::IsKeyPressed(GLFW_KEY_W, false)) {
    state.viewport_style.wireframe = !state.viewport_style.wireframe;
  }
  // Playback keys as in Blender's timeline; held arrows repeat.
  if (state.document && state.document->animation) {
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false))
      set_playing(state, !state.document->animation->playing);
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) step_playback_frame(state, 1);
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) step_playback_frame(state, -1);
    if (ImGui::IsKeyPressed(GLFW_KEY_UP)) jump_to_key(state, 1);
    if (ImGui::IsKeyPressed(GLFW_KEY_DOWN)) jump_to_key(state, -1);
  }
}

// A frame as the user reads it: whole while playing (tenths would flicker), else as set.
std::string frame_label(const Animation& animation) {
  char text[32];
  const double frame = animation.frame;
  if (animation.playing || std::abs(frame - std::round(frame)) < 0.005)
    std::snprintf(text, sizeof text, "%d",
                  int(animation.playing ? std::floor(frame + 1e-9) : std::round(frame)));
  else
    std::snprintf(text, sizeof text, "%.2f", frame);
  return text;
}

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

void handle_viewport_keys(AppState& state) {
  if (ImGui::GetIO().WantTextInput) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) state.frame_all_requested = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_1, false)) state.camera.set_view(OrbitCamera::View::kFront);
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_3, false)) state.camera.set_view(OrbitCamera::View::kRight);
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_7, false)) state.camera.set_view(OrbitCamera::View::kTop);
}

std::vector<glm::vec3> world_points(const CurveSkeleton& skeleton) {
  std::vector<glm::vec3> points;
  points.reserve(skeleton.points.size());
  for (const glm::ivec3& p : skeleton.points) points.emplace_back(skeleton.grid.center_world(p));
  return points;
}

// Comparison graphs in orange, green, then purple: as many as a reader tells apart.
void upload_graphs(const Document& document, SkeletonRenderer& renderer) {
  static constexpr glm::vec3 kColors[] = {
      {1.0f, 0.55f, 0.15f}, {0.25f, 0.85f, 0.45f}, {0.75f, 0.45f, 0.95f}};
  std::vector<GraphDrawing> drawings;
  for (std::size_t g = 0; g < document.graphs.size(); ++g) {
    GraphDrawing drawing;
    for (const glm::dvec3& p : document.graphs[g].graph.points) drawing.points.emplace_back(p);
    drawing.edges = document.graphs[g].graph.edges;
    drawing.color = kColors[g % std::size(kColors)];
    drawing.radius = 0.004f * document.report.bbox.diagonal();
    drawings.push_back(std::move(drawing));
  }
  renderer.set_graphs(drawings);
}

// The skeleton the file brought (an artist's rig), in a pink no other layer uses, so it can be
// compared with ours; the balls a little larger than a comparison graph's.
void upload_artist_skeleton(const Document& document, SkeletonRenderer& renderer) {
  const FileSkeleton& skeleton = document.mesh.file_skeleton;
  GraphDrawing drawing;
  for (const glm::dvec3& p : skeleton.positions) drawing.points.emplace_back(p);
  for (std::size_t j = 0; j < skeleton.size(); ++j)
    if (skeleton.parents[j] >= 0) drawing.edges.emplace_back(skeleton.parents[j], int(j));
  drawing.color = kArtistSkeletonColor;
  drawing.radius = 0.005f * document.report.bbox.diagonal();
  renderer.set_artist_skeleton(drawing);
}

// The selected joint's weights as the surface's heat map; without a selection or weights the
// surface keeps its own colours.
void upload_weights(const AppState& state, SceneRenderer& renderer) {
  std::vector<float> scalars;
  if (state.document) scalars = joint_weight_scalars(*state.document, state.selected_joint);
  if (scalars.empty())
    renderer.clear_vertex_scalars();
  else
    renderer.set_vertex_scalars(scalars);
}

// The control skeleton where the animation has put it, or at rest.
void upload_skeleton(const AppState& state, SkeletonRenderer& renderer) {
  if (!state.document || !state.document->rig) return;
  const RigResult& rig = *state.document->rig;
  const Animation* animation = state.document->animation ? &*state.document->animation : nullptr;
  const bool posed = !state.edit_rest_pose && animation &&
                     animation->posed_joints.size() == rig.skeleton.joints.size();
  SkeletonDrawing drawing;
  for (std::size_t j = 0; j < rig.skeleton.joints.size(); ++j) {
    drawing.joints.emplace_back(posed ? animation->posed_joints[j]
                                      : rig.skeleton.joints[j].position);
    drawing.parents.push_back(rig.skeleton.joints[j].parent);
  }
  drawing.cut_links = rig.skeleton.cut_bones;
  drawing.joint_radius = 0.006f * state.document->report.bbox.diagonal();
  drawing.selected = state.selected_joint;
  renderer.set_skeleton(drawing);
}

// A rig read from files has no voxel skeletons; their layers are then simply empty.
void upload_rig(const AppState& state, SkeletonRenderer& renderer) {
  renderer.clear();
  if (!state.document) return;
  upload_graphs(*state.document, renderer);
  upload_artist_skeleton(*state.document, renderer);
  if (!state.document->rig) return;
  const RigResult& rig = *state.document->rig;
  renderer.set_points(PointLayer::kThinned, world_points(rig.thinned));
  renderer.set_points(PointLayer::kPruned, world_points(rig.pruned));
  upload_skeleton(state, renderer);
}

// The skinned surface in the renderer's vertex order (corner copies follow their raw vertex);
// the rest surface when the weights could not move it.
void upload_posed_mesh(const Document& document, SceneRenderer& renderer, bool rest) {
  const LoadedMesh& mesh = document.mesh;
  const std::vector<glm::vec3>& raw =
      !rest && document.animation && !document.animation->posed_positions.empty()
          ? document.animation->posed_positions
          : mesh.raw.positions;
  std::vector<glm::vec3> positions;
  positions.reserve(mesh.raw_vertex_of.size());
  for (const int v : mesh.raw_vertex_of) positions.push_back(raw[std::size_t(v)]);
  renderer.update_positions(positions);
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

}  // namespace

bool same_picture(const ViewportPicture& a, const ViewportPicture& b) {
  // A style field added later must be compared here too.
  static_assert(sizeof(ViewportStyle) == 5 * sizeof(bool));
  static_assert(sizeof(SkeletonOverlayStyle) == 5 * sizeof(bool));
  const ViewportStyle &s = a.style, &t = b.style;
  const SkeletonOverlayStyle &o = a.overlays, &p = b.overlays;
  return a.width == b.width && a.height == b.height && a.view == b.view &&
         a.projection == b.projection && s.wireframe == t.wireframe && s.grid == t.grid &&
         s.vertex_colors == t.vertex_colors && s.xray == t.xray && s.weights == t.weights &&
         o.thinned == p.thinned && o.pruned == p.pruned && o.control == p.control &&
         o.graphs == p.graphs && o.artist == p.artist;
}

namespace {

void draw_viewport(AppState& state, ViewportResources& viewport, const Rect& rect) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  if (begin_panel("Viewport", rect,
                  ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 size = ImGui::GetContentRegionAvail();
    const int width = std::max(int(size.x), 1), height = std::max(int(size.y), 1);

    // The renderers change only here; any upload means a new picture.
    bool uploaded = false;
    if (viewport.uploaded_revision != state.document_revision) {
      uploaded = true;
      if (state.document) {
        viewport.renderer.set_mesh(state.document->mesh.mesh,
                                   !state.document->mesh.raw.colors.empty());
      } else
        viewport.renderer.clear_mesh();
      viewport.uploaded_revision = state.document_revision;
      viewport.uploaded_rig_revision = -1;  // a new mesh drops its heat map; lay it again
      viewport.uploaded_pose_revision = -1;
      viewport.uploaded_highlight = -1;
    }
    viewport.renderer.set_up_axis(state.camera.up_axis());  // the grid under the figure
    if (state.frame_all_requested && state.document) {
      // The model as it stands now: a clip may have carried it far from its rest place.
      const auto& animation = state.document->animation;
      const bool posed = !state.edit_rest_pose && animation && !animation->posed_positions.empty();
      state.camera.frame(posed ? compute_bounding_box(animation->posed_positions)
                               : state.document->report.bbox,
                         float(width) / float(height));
      state.frame_all_requested = false;
    }
    if (state.frame_selected_requested) {
      state.frame_selected_requested = false;
      frame_selected_joint(state, float(width) / float(height));
    }

    if (viewport.uploaded_rig_revision != state.rig_revision) {
      uploaded = true;
      upload_rig(state, viewport.skeleton_renderer);
      upload_weights(state, viewport.renderer);
      viewport.uploaded_rig_revision = state.rig_revision;
      viewport.uploaded_pose_revision = -1;
    }
    // The rest pose shows as its own revision, so toggling it uploads once.
    const int pose_revision = state.edit_rest_pose ? -2
                              : state.document && state.document->animation
                                  ? state.document->animation->pose_revision
                                  : -1;
    if (viewport.uploaded_pose_revision != pose_revision && state.document) {
      uploaded = true;
      upload_posed_mesh(*state.document, viewport.renderer, state.edit_rest_pose);
      upload_skeleton(state, viewport.skeleton_renderer);
      viewport.uploaded_pose_revision = pose_revision;
    }

    if (const int part = highlighted_part(state); viewport.uploaded_highlight != part) {
      uploaded = true;
      if (part >= 0)
        viewport.renderer.set_highlighted_faces(state.document->parts->faces[std::size_t(part)]);
      else
        viewport.renderer.clear_highlight();
      viewport.uploaded_highlight = part;
    }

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
    if (ImGui::IsWindowFocused() || hovered) handle_viewport_keys(state);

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

void property_label(const char* name) {
  ImGui::TextDisabled("%s", name);
  ImGui::SameLine(90);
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
                side == BodySide::kCenter ? "" : " ", joint_label_name(labels.labels[std::size_t(joint)]));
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
          ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(kArtistSkeletonColor.r, kArtistSkeletonColor.g,
                                                      kArtistSkeletonColor.b, 1.0f));
          const bool open = ImGui::TreeNode("artist", "Artist skeleton  (%zu joints, the file's)",
                                            artist.size());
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

// Names left, values right, the split fixed so tables never squeeze their names.
bool begin_two_column_table(const char* id) {
  if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_RowBg)) return false;
  ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch, 0.58f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.42f);
  return true;
}

void report_row(const char* name, std::size_t value, bool flag_nonzero = false) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(name);
  ImGui::TableNextColumn();
  if (flag_nonzero && value > 0)
    ImGui::TextColored(kWarningColor, "%zu", value);
  else
    ImGui::Text("%zu", value);
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(320.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

void draw_rig_controls(AppState& state) {
  RigParams& params = state.rig_params;
  const bool running = rig_running(state);
  // Every slider leaves room for the longest label, so none is clipped.
  const float slider_width =
      -(ImGui::CalcTextSize("Weight smoothing").x + ImGui::GetStyle().ItemInnerSpacing.x + 6.0f);
  ImGui::BeginDisabled(running);
  // 0 is the automatic grid; unticking starts from the grid the last rig used.
  bool automatic = params.resolution == 0;
  if (ImGui::Checkbox("Automatic resolution", &automatic)) {
    const int last =
        state.document && state.document->rig ? state.document->rig->body.resolution : 0;
    params.resolution = automatic ? 0 : std::clamp(last > 0 ? last : 128, 32, 384);
  }
  tooltip(
      "The grid follows the body's thickness: about seven voxels across its typical limb, "
      "64 to 128 voxels along its longest side. Untick to set the grid yourself.");
  ImGui::BeginDisabled(automatic);
  ImGui::SetNextItemWidth(slider_width);
  int resolution = automatic ? 0 : params.resolution;
  if (ImGui::SliderInt("Resolution", &resolution, kResolutionSliderRange.min,
                       kResolutionSliderRange.max, automatic ? "Automatic" : "%d voxels") &&
      !automatic)
    params.resolution = resolution;
  ImGui::EndDisabled();
  tooltip(
      "Voxels along the body's longest side. Higher finds thinner limbs and costs time and "
      "memory; Automatic picks it from how thick the body is.");
  float threshold = float(params.threshold);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Threshold", &threshold, 0.3f, 0.7f, "%.2f")) params.threshold = threshold;
  tooltip(
      "How sharp a bend must be to become a joint (normalised chord-to-point distance; 0.5 is "
      "about "
      "a 45-degree turn). The thesis used 0.45 and 0.55.");
  float spur = float(params.spur_length);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Spur length", &spur, 0.0f, 4.0f, "%.1f x radius"))
    params.spur_length = spur;
  tooltip(
      "Side branches shorter than this many times the body's radius where they leave are pruned: "
      "they come from bumps on the surface, not limbs.");
  float limb_volume = float(params.min_limb_volume * 100.0);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Min limb", &limb_volume, 0.0f, 2.0f, "%.2f%% of body"))
    params.min_limb_volume = limb_volume / 100.0;
  tooltip(
      "Limbs standing for less of the body's volume are pruned: fingers, ear tips, the bristles "
      "thin "
      "plates leave. 0 keeps every one.");
  ImGui::Checkbox("Knees and elbows at narrowings", &params.radius_cue);
  tooltip(
      "Straight limbs have no bend to find; this also places joints where a limb clearly narrows.");
  float falloff = float(params.weights.falloff);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Weight falloff", &falloff, 1.0f, 12.0f, "%.1f"))
    params.weights.falloff = falloff;
  tooltip(
      "How fast a bone's hold on the skin fades with distance through the body: a vertex's "
      "weight goes as (nearest distance / distance) to this power. Higher gives sharper bends "
      "at the joints, lower softer ones.");
  ImGui::SetNextItemWidth(slider_width);
  ImGui::SliderInt("Weight smoothing", &params.weights.smoothing, 0, 20);
  tooltip(
      "Rounds of averaging each vertex's weights with its neighbours'. More rounds smooth the "
      "seams between bones; 0 keeps the raw distances.");
  ImGui::EndDisabled();

  if (!running) {
    ImGui::BeginDisabled(!state.document);
    if (ImGui::Button("Rig", ImVec2(-1, 0))) start_rig(state);
    ImGui::EndDisabled();
  } else {
    if (ImGui::Button(state.rig_task.worker.cancel_requested() ? "Cancelling..." : "Cancel",
                      ImVec2(-1, 0))) {
      cancel_rig(state);
    }
    for (int stage = 0; stage < kRigStageCount; ++stage) {
      const float fraction =
          state.rig_task.shared->progress[std::size_t(stage)].load(std::memory_order_relaxed);
      ImGui::ProgressBar(fraction, ImVec2(-110, 0), "");
      ImGui::SameLine();
      ImGui::TextUnformatted(rig_stage_name(RigStage(stage)));
    }
  }

  if (state.weights_task.shared) {
    const WeightsTask::Shared& shared = *state.weights_task.shared;
    ImGui::TextUnformatted("Weights for the edited skeleton:");
    ImGui::ProgressBar(shared.voxelize_progress.load(), ImVec2(-110, 0), "");
    ImGui::SameLine();
    ImGui::TextUnformatted("voxelize");
    ImGui::ProgressBar(shared.weights_progress.load(), ImVec2(-110, 0), "");
    ImGui::SameLine();
    ImGui::TextUnformatted("weights");
  }
  if (state.document && state.document->rig) {
    const RigResult& rig = *state.document->rig;
    ImGui::Spacing();
    if (begin_two_column_table("rig")) {
      auto row = [](const char* name, const std::string& value) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(name);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(value.c_str());
      };
      const bool from_file = !state.document->rig_file.empty();
      if (from_file) {
        row("Read from", state.document->rig_file.filename().string());
      } else {
        row("Thinned points", std::to_string(rig.thinned.points.size()));
        row("Pruned points", std::to_string(rig.pruned.points.size()));
      }
      row("Joints", std::to_string(rig.skeleton.joints.size()));
      row("Ends / junctions", std::to_string(count_end_joints(rig.skeleton)) + " / " +
                                  std::to_string(count_junction_joints(rig.skeleton)));
      row("Loops cut", std::to_string(rig.skeleton.cut_bones.size()));
      if (!rig.weights.vertices.empty()) {
        const SkinWeightsReport& weights = rig.weights_report;
        char text[32];
        row("Influences", std::to_string(weights.influences));
        std::snprintf(text, sizeof text, "%.2f (max %d)", weights.avg_influences,
                      weights.max_influences);
        row("Influences per vertex", text);
        std::snprintf(text, sizeof text, "%.3g", weights.smoothness_energy);
        row("Smoothness energy", text);
        // Bleed and binding are measured through the voxel solid, which a file does not keep.
        if (!from_file) {
          std::snprintf(text, sizeof text, "%.1f%%", 100.0 * weights.bleed_fraction);
          row("Bleed fraction", text);
          report_row("Unbound vertices", std::size_t(weights.unbound_vertices), true);
        }
      }
      const JointLabels& labels = current_joint_labels(state);
      row("Body plan", std::string(body_plan_name(labels.plan)) +
                           (labels.plan == BodyPlan::kOther ? "" : ", facing from the " + labels.facing_from));
      if (!from_file) {
        for (int stage = 0; stage < kRigStageCount; ++stage) {
          char ms[32];
          std::snprintf(ms, sizeof ms, "%.1f ms", rig.stage_ms[std::size_t(stage)]);
          row(rig_stage_name(RigStage(stage)), ms);
        }
        char total[32];
        std::snprintf(total, sizeof total, "%.1f ms", rig.total_ms);
        row("total", total);
      }
      ImGui::EndTable();
    }
    // Joint names from the labels: ours, the labels, or Mixamo's humanoid names for engines.
    auto& naming = state.joint_labels;
    const std::vector<std::string>& presets = joint_name_presets();
    ImGui::SetNextItemWidth(110.0f);
    if (ImGui::BeginCombo("##names", presets[std::size_t(naming.preset)].c_str())) {
      for (int p = 0; p < int(presets.size()); ++p)
        if (ImGui::Selectable(presets[std::size_t(p)].c_str(), p == naming.preset)) naming.preset = p;
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::Button("Name joints"))
      name_joints(state, presets[std::size_t(naming.preset)], naming.flip_sides);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Rename every joint from what it is: generic (root, limb6_2), labels "
                        "(left_shin) or mixamo (mixamorig:LeftLeg), as one undoable edit");
    if (ImGui::Checkbox("Flip left and right", &naming.flip_sides)) naming.rig_revision = -1;
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("The facing is estimated from the toes, the head or the tail; tick this "
                        "where it came out backwards");
  }
}

void draw_pipeline_panel(AppState& state, const Rect& rect) {
  if (begin_panel("Pipeline", rect)) {
    if (state.document) {
      const MeshReport& report = state.document->report;
      ImGui::SetNextItemOpen(true, ImGuiCond_Once);
      if (ImGui::CollapsingHeader("Mesh")) {
        if (begin_two_column_table("report")) {
          report_row("Vertices", report.vertices);
          report_row("Faces", report.faces);
          report_row("Components", report.components);
          report_row("Boundary loops", report.boundary_loops, true);
          report_row("Non-manifold edges", report.non_manifold_edges, true);
          report_row("Non-manifold vertices", report.non_manifold_vertices, true);
          report_row("Degenerate faces", report.degenerate_faces, true);
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::TextUnformatted("Euler characteristic");
          ImGui::TableNextColumn();
          ImGui::Text("%ld", report.euler_characteristic);
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::TextUnformatted("Size");
          ImGui::TableNextColumn();
          const glm::vec3 size = report.bbox.size();
          ImGui::Text("%.3g x %.3g x %.3g", size.x, size.y, size.z);
          ImGui::EndTable();
        }
        ImGui::TextDisabled("Read in %.1f ms", state.document->load_ms);
      }
    }
    draw_parts_section(state);
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (ImGui::CollapsingHeader("Skeleton extraction")) draw_rig_controls(state);
    if (ImGui::CollapsingHeader("Skeleton library")) draw_library_section(state);
  }
  ImGui::End();
}

// Whole-frame tick spacing of 1, 2 or 5 times a power of ten, wide enough for its labels.
int ruler_step(float pixels_per_frame, float label_width) {
  for (int power = 1;; power *= 10) {
    for (const int mantissa : {1, 2, 5}) {
      if (float(mantissa * power) * pixels_per_frame >= label_width) return mantissa * power;
    }
    if (power > 1000000) return power;
  }
}

void draw_key_diamond(ImDrawList* draw, ImVec2 center, float radius, ImU32 fill, ImU32 outline) {
  const ImVec2 points[4] = {{center.x, center.y - radius},
                            {center.x + radius, center.y},
                            {center.x, center.y + radius},
                            {center.x - radius, center.y}};
  draw->AddConvexPolyFilled(points, 4, fill);
  draw->AddPolyline(points, 4, outline, ImDrawFlags_Closed, 1.0f);
}

// The frame ruler: ticks and labels from the first to the last frame, the keys below them,
// the current frame as a line. Clicking or dragging on it scrubs (and pauses).
// The dope sheet's rows below the frame numbers: a summary of every track, then one row per
// animated joint (Blender's dope sheet), the selected joint's highlighted.
struct DopeSheetRow {
  std::string label;
  int joint;  // -1: the summary
  std::vector<int> keys;
};

std::vector<DopeSheetRow> dope_sheet_rows(const Document& document, const Animation& animation) {
  std::vector<DopeSheetRow> rows{{"Summary", -1, animation_key_frames(document, -1)}};
  for (std::size_t t = 0; t < animation.clip->tracks.size(); ++t) {
    const int joint =
        t < animation.bound.joint_of_track.size() ? animation.bound.joint_of_track[t] : -1;
    if (joint < 0) continue;  // a track for a joint this skeleton lacks moves nothing
    rows.push_back({animation.clip->tracks[t].joint, joint, animation_key_frames(document, joint)});
  }
  return rows;
}

void draw_frame_ruler(AppState& state, const Animation& animation) {
  const Clip& clip = *animation.clip;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 size(std::max(avail.x, 50.0f), std::max(avail.y - 2.0f, 44.0f));
  ImGui::InvisibleButton("ruler", size);
  const float label_band = ImGui::GetTextLineHeight() + 4.0f;
  const float names = std::min(120.0f, size.x * 0.2f);  // the rows' joint names
  const float pad = 14.0f;                              // room for the first and last labels
  const float left = origin.x + names + pad, right = origin.x + size.x - pad;
  const double span = std::max(clip.last_frame - clip.first_frame, 1);
  auto x_of = [&](double frame) {
    return left + float((frame - clip.first_frame) / span) * (right - left);
  };
  const bool ruler_hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double pointer_frame =
      std::round(clip.first_frame + double((mouse.x - left) / (right - left)) * span);

  const std::vector<DopeSheetRow> rows = dope_sheet_rows(*state.document, animation);
  const float row_height = ImGui::GetTextLineHeight() + 3.0f;
  const int visible_rows = std::max(1, int((size.y - label_band) / row_height));
  const int most_first = std::max(0, int(rows.size()) - visible_rows);
  if (ruler_hovered && ImGui::GetIO().MouseWheel != 0.0f)
    state.timeline_first_row -= int(ImGui::GetIO().MouseWheel);
  // The selected joint's row is kept in view.
  for (int r = 0; r < int(rows.size()); ++r)
    if (rows[std::size_t(r)].joint >= 0 && rows[std::size_t(r)].joint == state.selected_joint &&
        ImGui::IsItemHovered() == false) {
      if (r < state.timeline_first_row + 1) state.timeline_first_row = std::max(0, r - 1);
      if (r >= state.timeline_first_row + visible_rows)
        state.timeline_first_row = r - visible_rows + 1;
    }
  state.timeline_first_row = std::clamp(state.timeline_first_row, 0, most_first);
  auto row_y = [&](int r) {
    return origin.y + label_band + float(r - state.timeline_first_row) * row_height;
  };
  const int pointer_row =
      state.timeline_first_row + int(std::floor((mouse.y - origin.y - label_band) / row_height));
  const bool on_row =
      mouse.y > origin.y + label_band && pointer_row >= 0 && pointer_row < int(rows.size());

  // Pressing on a key drags it in time (that row's joint, or every track's for the summary);
  // pressing a row's name selects its joint; pressing elsewhere scrubs.
  if (ImGui::IsItemActivated()) {
    state.dragged_key = -1;
    if (on_row && mouse.x < origin.x + names) {
      if (rows[std::size_t(pointer_row)].joint >= 0)
        select_joint(state, rows[std::size_t(pointer_row)].joint);
    } else if (on_row) {
      for (const int key : rows[std::size_t(pointer_row)].keys)
        if (std::abs(mouse.x - x_of(key)) <= 6.0f) {
          state.dragged_key = key;
          state.dragged_key_joint = rows[std::size_t(pointer_row)].joint;
        }
    }
  }
  const int drag_target =
      int(std::clamp(pointer_frame, double(clip.first_frame), double(clip.last_frame)));
  const bool pressed_names =
      ImGui::IsItemActive() && ImGui::GetIO().MouseClickedPos[0].x < origin.x + names;
  if (ImGui::IsItemActive() && state.dragged_key < 0 && !pressed_names) {
    set_playing(state, false);
    set_playback_frame(state, pointer_frame);  // whole frames, as Blender scrubs
  }
  if (ImGui::IsItemDeactivated() && state.dragged_key >= 0) {
    if (drag_target != state.dragged_key)
      move_key(state, state.dragged_key, drag_target, state.dragged_key_joint);
    state.dragged_key = -1;
  }
  if (ruler_hovered && ImGui::IsKeyPressed(GLFW_KEY_DELETE, false))
    delete_key(state, state.selected_joint);

  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  draw->AddRectFilled(origin, end, ImGui::GetColorU32(ImVec4(0.12f, 0.125f, 0.135f, 1.0f)), 3.0f);
  draw->AddRectFilled(origin, ImVec2(end.x, origin.y + label_band),
                      ImGui::GetColorU32(ImVec4(0.10f, 0.105f, 0.115f, 1.0f)), 3.0f);
  const float pixels_per_frame = (right - left) / float(span);
  const int step = ruler_step(pixels_per_frame, ImGui::CalcTextSize("0000").x + 10.0f);
  const ImU32 major = ImGui::GetColorU32(ImVec4(0.45f, 0.46f, 0.50f, 1.0f));
  const ImU32 minor = ImGui::GetColorU32(ImVec4(0.25f, 0.26f, 0.28f, 1.0f));
  const ImU32 label = ImGui::GetColorU32(kMutedColor);
  if (pixels_per_frame >= 5.0f) {
    for (int f = clip.first_frame; f <= clip.last_frame; ++f)
      draw->AddLine(ImVec2(x_of(f), origin.y + label_band), ImVec2(x_of(f), end.y), minor);
  }
  // Labels at multiples of the step, plus the range's own ends.
  std::vector<int> labelled;
  for (int f = (clip.first_frame / step) * step; f <= clip.last_frame; f += step)
    if (f >= clip.first_frame) labelled.push_back(f);
  if (labelled.empty() || labelled.front() != clip.first_frame)
    labelled.insert(labelled.begin(), clip.first_frame);
  if (labelled.back() != clip.last_frame) labelled.push_back(clip.last_frame);
  // The playhead's number covers the labels it would overlap.
  const float head_x =
      x_of(std::clamp(animation.frame, double(clip.first_frame), double(clip.last_frame)));
  const float head_half = ImGui::CalcTextSize(frame_label(animation).c_str()).x * 0.5f + 5.0f;
  float last_label_end = -1e9f;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    const int f = labelled[i];
    const std::string text = std::to_string(f);
    const float width = ImGui::CalcTextSize(text.c_str()).x;
    const float x = x_of(f);
    draw->AddLine(ImVec2(x, origin.y + label_band - 4.0f), ImVec2(x, end.y), major);
    // A range end crowding a regular label wins the place; the regular one is left out.
    const bool crowds_next = i + 1 < labelled.size() && labelled[i + 1] == clip.last_frame &&
                             x_of(clip.last_frame) - x < width + 8.0f;
    if (x - width * 0.5f < last_label_end + 6.0f || (crowds_next && f != clip.first_frame) ||
        std::abs(x - head_x) < head_half + width * 0.5f + 2.0f)
      continue;
    draw->AddText(ImVec2(x - width * 0.5f, origin.y + 2.0f), label, text.c_str());
    last_label_end = x + width * 0.5f;
  }

  // The rows: names at the left, keys as diamonds (the selected joint's row highlighted, the
  // summary's keys paler), the key being dragged shown where it would land.
  const ImU32 name_color = ImGui::GetColorU32(kMutedColor);
  draw->PushClipRect(ImVec2(origin.x, origin.y + label_band), end, true);
  for (int r = state.timeline_first_row;
       r < int(rows.size()) && r < state.timeline_first_row + visible_rows + 1; ++r) {
    const DopeSheetRow& row = rows[std::size_t(r)];
    const float y = row_y(r);
    const bool selected = row.joint >= 0 && row.joint == state.selected_joint;
    if (selected)
      draw->AddRectFilled(ImVec2(origin.x, y), ImVec2(end.x, y + row_height),
                          ImGui::GetColorU32(ImVec4(0.24f, 0.33f, 0.46f, 0.45f)));
    else if (r % 2 == 1)
      draw->AddRectFilled(ImVec2(origin.x, y), ImVec2(end.x, y + row_height),
                          ImGui::GetColorU32(ImVec4(1.0f, 1.0f, 1.0f, 0.025f)));
    draw->PushClipRect(ImVec2(origin.x, y), ImVec2(origin.x + names - 4.0f, y + row_height), true);
    draw->AddText(ImVec2(origin.x + 6.0f, y + 1.0f),
                  selected ? IM_COL32(255, 255, 255, 255) : name_color, row.label.c_str());
    draw->PopClipRect();
    const float radius = std::clamp(row_height * 0.32f, 3.5f, 6.0f);
    const ImU32 fill = row.joint < 0 ? ImGui::GetColorU32(ImVec4(0.80f, 0.80f, 0.82f, 0.9f))
                       : selected    ? ImGui::GetColorU32(ImVec4(0.95f, 0.78f, 0.30f, 1.0f))
                                     : ImGui::GetColorU32(ImVec4(0.72f, 0.74f, 0.78f, 1.0f));
    for (const int key : row.keys) {
      if (state.dragged_key == key && state.dragged_key_joint == row.joint && ImGui::IsItemActive())
        continue;
      draw_key_diamond(draw, ImVec2(x_of(key), y + row_height * 0.5f), radius, fill,
                       ImGui::GetColorU32(ImVec4(0.05f, 0.05f, 0.05f, 1.0f)));
    }
    if (state.dragged_key >= 0 && state.dragged_key_joint == row.joint && ImGui::IsItemActive())
      draw_key_diamond(draw, ImVec2(x_of(drag_target), y + row_height * 0.5f), radius + 1.0f,
                       ImGui::GetColorU32(ImVec4(1.0f, 0.9f, 0.5f, 0.8f)),
                       ImGui::GetColorU32(ImVec4(1.0f, 1.0f, 1.0f, 0.9f)));
  }
  draw->PopClipRect();
  draw->AddLine(ImVec2(origin.x + names, origin.y), ImVec2(origin.x + names, end.y), minor);
  if (most_first > 0) {  // more rows than fit: say where the view is
    char where[48];
    std::snprintf(where, sizeof where, "%d-%d of %zu", state.timeline_first_row + 1,
                  std::min(state.timeline_first_row + visible_rows, int(rows.size())), rows.size());
    draw->AddText(ImVec2(origin.x + 6.0f, origin.y + 2.0f), name_color, where);
  }

  // The current frame: a blue line with its number on top, as Blender draws the playhead.
  const float x = head_x;
  const ImU32 head = ImGui::GetColorU32(ImVec4(0.28f, 0.52f, 0.92f, 1.0f));
  draw->AddLine(ImVec2(x, origin.y), ImVec2(x, end.y), head, 2.0f);
  const std::string current = frame_label(animation);
  const ImVec2 text_size = ImGui::CalcTextSize(current.c_str());
  const ImVec2 box_min(x - text_size.x * 0.5f - 5.0f, origin.y);
  draw->AddRectFilled(box_min, ImVec2(box_min.x + text_size.x + 10.0f, origin.y + label_band), head,
                      3.0f);
  draw->AddText(ImVec2(box_min.x + 5.0f, origin.y + 2.0f), IM_COL32(255, 255, 255, 255),
                current.c_str());
}

void draw_timeline(AppState& state, const Rect& rect) {
  if (begin_panel("Timeline", rect, ImGuiWindowFlags_NoScrollbar)) {
    if (!state.document || !state.document->animation) {
      ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
      if (state.document && state.document->rig)
        ImGui::TextWrapped(
            "No clip yet. Select a joint, turn it with the gizmo's rings (or type its angles in "
            "the Outliner) and press I: the first key starts a clip of 48 frames at 24 fps. Or "
            "drop an .a3d clip here.");
      else
        ImGui::TextWrapped(
            "No animation. Rig the model (Pipeline panel), or open it with --skel, --weights "
            "and --anim, or drop an .a3d clip on a rigged model: its frames, keys and playback "
            "are shown here.");
      ImGui::PopStyleColor();
    } else {
      Animation& animation = *state.document->animation;
      const Clip& clip = *animation.clip;
      if (ImGui::Button(animation.playing ? "Pause" : "Play", ImVec2(70, 0)))
        set_playing(state, !animation.playing);
      tooltip("Space plays and pauses. Left/Right: one frame; Up/Down: next/previous key.");
      ImGui::SameLine();
      ImGui::Checkbox("Loop", &animation.loop);
      ImGui::SameLine();
      int method = animation.method == SkinningMethod::kDualQuaternion ? 1 : 0;
      const char* methods[] = {"Linear blend", "Dual quaternion"};
      ImGui::SetNextItemWidth(ImGui::CalcTextSize("Dual quaternion").x + 40.0f);
      if (ImGui::Combo("Skinning", &method, methods, 2))
        set_skinning_method(
            state, method == 1 ? SkinningMethod::kDualQuaternion : SkinningMethod::kLinear);
      tooltip(
          "Linear blend is fast but thins twisting joints; dual quaternions keep their volume.");
      ImGui::SameLine();
      ImGui::Text("frame %s / %d", frame_label(animation).c_str(), clip.last_frame);
      ImGui::SameLine();
      ImGui::TextDisabled(
          "range %d-%d, %g fps, %s", clip.first_frame, clip.last_frame, clip.frame_rate,
          animation.file.empty() ? "new clip" : animation.file.filename().string().c_str());
      const RigResult& rig = *state.document->rig;
      if (state.selected_joint >= 0 && state.selected_joint < int(rig.skeleton.joints.size())) {
        ImGui::SameLine();
        const std::string& name = rig.skeleton.joints[std::size_t(state.selected_joint)].name;
        if (animation_key_frames(*state.document, state.selected_joint).empty())
          ImGui::TextColored(kMutedColor, "  %s: no keys", name.c_str());
        else
          ImGui::TextColored(ImVec4(0.95f, 0.78f, 0.30f, 1.0f), "  keys of %s", name.c_str());
      }
      draw_frame_ruler(state, animation);
    }
  }
  ImGui::End();
}

ImVec4 level_color(LogLevel level) {
  switch (level) {
    case LogLevel::kWarning:
      return kWarningColor;
    case LogLevel::kError:
      return kErrorColor;
    case LogLevel::kInfo:
      break;
  }
  return ImGui::GetStyleColorVec4(ImGuiCol_Text);
}

void draw_log(AppState& state, const Rect& rect) {
  if (begin_panel("Log", rect, ImGuiWindowFlags_MenuBar)) {
    if (ImGui::BeginMenuBar()) {
      if (ImGui::MenuItem("Clear")) state.log.clear();
      ImGui::EndMenuBar();
    }
    ImGui::BeginChild("entries");
    const auto entries = state.log.entries();
    for (const auto& entry : entries) {
      ImGui::TextDisabled("%s", format_log_time(entry.time).c_str());
      ImGui::SameLine();
      ImGui::PushStyleColor(ImGuiCol_Text, level_color(entry.level));
      ImGui::TextWrapped("%s", entry.text.c_str());
      ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 1.0f) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
  }
  ImGui::End();
}

void draw_status_bar(const AppState& state, const Rect& rect, float frame_ms) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 3));
  if (begin_panel("##status", rect, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar)) {
    const auto entries = state.log.entries();
    if (!entries.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, level_color(entries.back().level));
      ImGui::TextUnformatted(entries.back().text.c_str());
      ImGui::PopStyleColor();
    }
    if (frame_ms > 0.0f) {
      char timing[96];
      if (state.document && state.document->animation) {
        const Animation& animation = *state.document->animation;
        std::snprintf(timing, sizeof timing, "frame %s / %d    skinning %.2f ms    %.1f ms/frame",
                      frame_label(animation).c_str(), animation.clip->last_frame,
                      animation.skinning_ms, frame_ms);
      } else {
        std::snprintf(timing, sizeof timing, "%.1f ms/frame", frame_ms);
      }
      ImGui::SameLine(rect.size.x - ImGui::CalcTextSize(timing).x - 12.0f);
      ImGui::TextDisabled("%s", timing);
    }
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void draw_error_popup(AppState& state) {
  if (!state.error_popup) return;
  ImGui::OpenPopup("Cannot open file");
  const ImGuiViewport* screen = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(
      ImVec2(screen->Pos.x + screen->Size.x * 0.5f, screen->Pos.y + screen->Size.y * 0.5f),
      ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(720, 400));
  if (ImGui::BeginPopupModal("Cannot open file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(680.0f);
    ImGui::TextUnformatted(state.error_popup->c_str());
    ImGui::PopTextWrapPos();
    ImGui::Spacing();
    if (ImGui::Button("OK", ImVec2(100, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ENTER) ||
        ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
      state.error_popup.reset();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void draw_controls_help(AppState& state) {
  if (!state.show_controls_help) return;
  ImGui::SetNextWindowSize(ImVec2(660, 0), ImGuiCond_Appearing);
  if (ImGui::Begin("Controls", &state.show_controls_help, ImGuiWindowFlags_NoCollapse)) {
    const char* rows[][2] = {
        {"Middle-drag / Alt+left-drag", "Orbit"},
        {"Shift+middle-drag / Alt+middle-drag", "Pan"},
        {"Wheel / Ctrl+middle-drag / Alt+right-drag", "Zoom"},
        {"Home", "Frame all"},
        {"F / Numpad .", "Frame the selected joint"},
        {"Click a joint or bone", "Select it (click empty space: none)"},
        {"Drag a gizmo ring", "Rotate the selected joint (X red, Y green, Z blue)"},
        {"Alt+R", "Clear the selected joint's rotation"},
        {"I / Shift+I", "Insert a key: selected joint / all joints"},
        {"Alt+I / Delete over the timeline", "Delete the key at the current frame"},
        {"Drag a key on the frame ruler", "Move it in time"},
        {"Ctrl+Shift+= / Ctrl+Shift+-", "Insert a frame / remove the current frame"},
        {"Tab", "Edit the rest pose (drag joints to move them) / pose"},
        {"X (rest pose)", "Delete the selected joint"},
        {"F2 / double-click in the Outliner", "Rename the joint"},
        {"Drag a joint onto another (Outliner)", "Parent it there"},
        {"Ctrl+Z", "Undo"},
        {"Ctrl+Shift+Z / Ctrl+Y", "Redo"},
        {"Numpad 1 / 3 / 7", "Front / right / top view"},
        {"Shift+W", "Wireframe overlay"},
        {"Alt+Z", "X-ray: see through the surface"},
        {"Space", "Play / pause the animation"},
        {"Left / Right", "One frame back / on"},
        {"Up / Down", "Next / previous key (of the selected joint)"},
        {"Click or drag the frame ruler", "Go to that frame"},
        {"Ctrl+O", "Open a mesh or project"},
        {"Ctrl+I", "Import a character (glTF, FBX, COLLADA, ...)"},
        {"Ctrl+S / Ctrl+Shift+S", "Save / Save the project as"},
        {"Ctrl+Shift+R", "Record an AVI preview"},
        {"Drop a file on the window", "Open it"},
        {"Ctrl+Q", "Quit"},
        {"F1", "This help"},
    };
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg)) {
      for (const auto& row : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[1]);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace

void draw_main_window(AppState& state, ViewportResources& viewport, float frame_ms) {
  handle_shortcuts(state);
  draw_menu_bar(state);
  const ImGuiViewport* screen = ImGui::GetMainViewport();
  const float menu_height = ImGui::GetFrameHeight();
  const Layout layout =
      compute_layout(screen->Pos, screen->Size, menu_height, ImGui::GetFrameHeight() + 4.0f);

  draw_outliner(state, layout.outliner);
  draw_viewport(state, viewport, layout.viewport);
  draw_pipeline_panel(state, layout.pipeline);
  draw_timeline(state, layout.timeline);
  draw_log(state, layout.log);
  draw_status_bar(state, layout.status, frame_ms);

  if (auto chosen = draw_file_browser(state.file_browser)) state.pending_opens.push_back(*chosen);
  draw_controls_help(state);
  draw_project_dialogs(state);
  draw_error_popup(state);
}

}  // namespace a3d
