#include "app/gui/panels.h"

#include "app/gui/file_browser.h"
#include "app/gui/log_panel.h"
#include "app/gui/menu_bar.h"
#include "app/gui/outliner_panel.h"
#include "app/gui/pipeline_panel.h"
#include "app/gui/project_dialogs.h"
#include "app/gui/shortcuts.h"
#include "app/gui/timeline_panel.h"
#include "app/gui/viewport_panel.h"
#include "app/gui/widgets.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>

namespace a3d {
namespace {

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

void draw_error_popup(AppState& state) {
  if (!state.error_popup) return;
  ImGui::OpenPopup("Cannot open file");
  center_next_window();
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
  draw_operator_search(state);
  draw_project_dialogs(state);
  draw_error_popup(state);
}

}  // namespace a3d
