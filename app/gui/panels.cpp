#include "app/gui/panels.h"

#include "app/gui/application.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdint>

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
  const float side_right = std::clamp(size.x * 0.20f, 240.0f, 340.0f);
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

void open_browser_near_document(AppState& state) {
  std::filesystem::path directory;
  if (state.document)
    directory = std::filesystem::absolute(state.document->mesh.file).parent_path();
  open_file_browser(state.file_browser, directory);
}

void draw_menu_bar(AppState& state) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) open_browser_near_document(state);
    if (ImGui::BeginMenu("Open Recent", !state.recent_files.files().empty())) {
      for (const auto& file : state.recent_files.files()) {
        if (ImGui::MenuItem(file.string().c_str())) state.pending_opens.push_back(file);
      }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) state.quit_requested = true;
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
    ImGui::Separator();
    if (ImGui::MenuItem("Frame all", "Home")) state.frame_all_requested = true;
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
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_O, false)) open_browser_near_document(state);
  if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false)) state.quit_requested = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) state.show_controls_help = !state.show_controls_help;
  if (io.KeyAlt && ImGui::IsKeyPressed(GLFW_KEY_Z, false))
    state.viewport_style.xray = !state.viewport_style.xray;
  if (io.KeyShift && ImGui::IsKeyPressed(GLFW_KEY_W, false)) {
    state.viewport_style.wireframe = !state.viewport_style.wireframe;
  }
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

void upload_rig(const AppState& state, SkeletonRenderer& renderer) {
  renderer.clear();
  if (!state.document) return;
  upload_graphs(*state.document, renderer);
  if (!state.document->rig) return;
  const RigResult& rig = *state.document->rig;
  renderer.set_points(PointLayer::kThinned, world_points(rig.thinned));
  renderer.set_points(PointLayer::kPruned, world_points(rig.pruned));
  SkeletonDrawing drawing;
  for (const Joint& joint : rig.skeleton.joints) {
    drawing.joints.emplace_back(joint.position);
    drawing.parents.push_back(joint.parent);
  }
  drawing.cut_links = rig.skeleton.cut_bones;
  drawing.joint_radius = 0.006f * state.document->report.bbox.diagonal();
  drawing.selected = state.selected_joint;
  renderer.set_skeleton(drawing);
}

void draw_viewport(AppState& state, ViewportResources& viewport, const Rect& rect) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  if (begin_panel("Viewport", rect,
                  ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 size = ImGui::GetContentRegionAvail();
    const int width = std::max(int(size.x), 1), height = std::max(int(size.y), 1);

    if (viewport.uploaded_revision != state.document_revision) {
      if (state.document) {
        viewport.renderer.set_mesh(state.document->mesh.mesh,
                                   !state.document->mesh.raw.colors.empty());
      } else
        viewport.renderer.clear_mesh();
      viewport.uploaded_revision = state.document_revision;
      viewport.uploaded_rig_revision = -1;  // a new mesh drops its heat map; lay it again
    }
    if (state.frame_all_requested && state.document) {
      state.camera.frame(state.document->report.bbox, float(width) / float(height));
      state.frame_all_requested = false;
    }

    if (viewport.uploaded_rig_revision != state.rig_revision) {
      upload_rig(state, viewport.skeleton_renderer);
      upload_weights(state, viewport.renderer);
      viewport.uploaded_rig_revision = state.rig_revision;
    }

    viewport.framebuffer.begin(width, height);
    viewport.renderer.draw(state.camera, width, height, state.viewport_style);
    viewport.skeleton_renderer.draw(state.camera, width, height, state.skeleton_style);
    viewport.framebuffer.end();

    ImGui::InvisibleButton("scene", size,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    if (ImGui::IsItemActive() || ImGui::IsItemHovered()) handle_viewport_input(state, size.y);
    if (ImGui::IsWindowFocused() || ImGui::IsItemHovered()) handle_viewport_keys(state);

    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddImage(reinterpret_cast<ImTextureID>(std::intptr_t(viewport.framebuffer.texture())),
                   origin, ImVec2(origin.x + size.x, origin.y + size.y), ImVec2(0, 1),
                   ImVec2(1, 0));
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
                  "Middle-drag orbit   Shift+middle pan   Wheel zoom   Home frame all   F1 help");
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void draw_joint_tree(AppState& state, const Skeleton& skeleton,
                     const std::vector<std::vector<int>>& children, int joint) {
  const bool leaf = children[joint].empty();
  ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen |
                             ImGuiTreeNodeFlags_SpanAvailWidth;
  if (leaf) flags |= ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen;
  if (joint == state.selected_joint) flags |= ImGuiTreeNodeFlags_Selected;
  const bool open = ImGui::TreeNodeEx(reinterpret_cast<void*>(std::intptr_t(joint)), flags, "%s",
                                      skeleton.joints[joint].name.c_str());
  if (ImGui::IsItemClicked()) select_joint(state, joint);
  if (open && !leaf) {
    for (const int child : children[joint]) draw_joint_tree(state, skeleton, children, child);
    ImGui::TreePop();
  }
}

void draw_joint_properties(const Skeleton& skeleton, int joint) {
  const Joint& j = skeleton.joints[joint];
  ImGui::Separator();
  ImGui::Text("%s", j.name.c_str());
  ImGui::TextDisabled("Parent");
  ImGui::SameLine(90);
  ImGui::Text("%s", j.parent >= 0 ? skeleton.joints[j.parent].name.c_str() : "(none: root)");
  ImGui::TextDisabled("Position");
  ImGui::SameLine(90);
  ImGui::Text("%.4g, %.4g, %.4g", j.position.x, j.position.y, j.position.z);
  ImGui::TextDisabled("From parent");
  ImGui::SameLine(90);
  ImGui::Text("%.4g", skeleton.bone_length(joint));
  ImGui::TextDisabled("Radius");
  ImGui::SameLine(90);
  ImGui::Text("%.4g", j.radius);
  // Weights belong to the bones a joint starts, so an end joint has none to show.
  if (skeleton.child_counts()[std::size_t(joint)] == 0)
    ImGui::TextColored(kMutedColor, "no bone: moves nothing");
}

void draw_outliner(AppState& state, const Rect& rect) {
  if (begin_panel("Outliner", rect)) {
    if (state.document) {
      const std::string name = state.document->mesh.file.filename().string();
      ImGui::SetNextItemOpen(true, ImGuiCond_Once);
      if (ImGui::TreeNode("scene", "%s", name.c_str())) {
        ImGui::TreeNodeEx("mesh", ImGuiTreeNodeFlags_Leaf | ImGuiTreeNodeFlags_NoTreePushOnOpen,
                          "Mesh  (%zu vertices)", state.document->report.vertices);
        if (state.document->rig) {
          const Skeleton& skeleton = state.document->rig->skeleton;
          std::vector<std::vector<int>> children(skeleton.joints.size());
          for (int j = 0; j < int(skeleton.joints.size()); ++j) {
            if (skeleton.joints[j].parent >= 0) children[skeleton.joints[j].parent].push_back(j);
          }
          ImGui::SetNextItemOpen(true, ImGuiCond_Once);
          if (ImGui::TreeNode("skeleton", "Skeleton  (%zu joints)", skeleton.joints.size())) {
            for (int j = 0; j < int(skeleton.joints.size()); ++j) {
              if (skeleton.joints[j].parent < 0) draw_joint_tree(state, skeleton, children, j);
            }
            ImGui::TreePop();
          }
        }
        ImGui::TreePop();
      }
      if (state.document->rig && state.selected_joint >= 0 &&
          state.selected_joint < int(state.document->rig->skeleton.joints.size())) {
        draw_joint_properties(state.document->rig->skeleton, state.selected_joint);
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
  if (ImGui::IsItemHovered()) {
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
  ImGui::SetNextItemWidth(slider_width);
  ImGui::SliderInt("Resolution", &params.resolution, 32, 384);
  tooltip(
      "Voxels along the model's longest side. Higher finds thinner parts and costs time and "
      "memory.");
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
      row("Thinned points", std::to_string(rig.thinned.points.size()));
      row("Pruned points", std::to_string(rig.pruned.points.size()));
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
        std::snprintf(text, sizeof text, "%.1f%%", 100.0 * weights.bleed_fraction);
        row("Bleed fraction", text);
        report_row("Unbound vertices", std::size_t(weights.unbound_vertices), true);
      }
      for (int stage = 0; stage < kRigStageCount; ++stage) {
        char ms[32];
        std::snprintf(ms, sizeof ms, "%.1f ms", rig.stage_ms[std::size_t(stage)]);
        row(rig_stage_name(RigStage(stage)), ms);
      }
      char total[32];
      std::snprintf(total, sizeof total, "%.1f ms", rig.total_ms);
      row("total", total);
      ImGui::EndTable();
    }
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
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (ImGui::CollapsingHeader("Skeleton extraction")) draw_rig_controls(state);
  }
  ImGui::End();
}

void draw_timeline(const Rect& rect) {
  if (begin_panel("Timeline", rect)) {
    ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
    ImGui::TextWrapped(
        "No animation. Key-frame animation will be edited here: the frame ruler and "
        "current frame, the keys of the selected joints, and playback.");
    ImGui::PopStyleColor();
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
      char timing[32];
      std::snprintf(timing, sizeof timing, "%.1f ms/frame", frame_ms);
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
  ImGui::SetNextWindowSize(ImVec2(440, 0), ImGuiCond_Appearing);
  if (ImGui::Begin("Controls", &state.show_controls_help, ImGuiWindowFlags_NoCollapse)) {
    const char* rows[][2] = {
        {"Middle-drag / Alt+left-drag", "Orbit"},
        {"Shift+middle-drag / Alt+middle-drag", "Pan"},
        {"Wheel / Ctrl+middle-drag / Alt+right-drag", "Zoom"},
        {"Home", "Frame all"},
        {"Numpad 1 / 3 / 7", "Front / right / top view"},
        {"Shift+W", "Wireframe overlay"},
        {"Alt+Z", "X-ray: see through the surface"},
        {"Ctrl+O", "Open a mesh"},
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
  draw_timeline(layout.timeline);
  draw_log(state, layout.log);
  draw_status_bar(state, layout.status, frame_ms);

  if (auto chosen = draw_file_browser(state.file_browser)) state.pending_opens.push_back(*chosen);
  draw_controls_help(state);
  draw_error_popup(state);
}

}  // namespace a3d
