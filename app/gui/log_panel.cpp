#include "app/gui/log_panel.h"

#include "app/gui/timeline_panel.h"

#include <imgui.h>

#include <cstdio>

namespace a3d {

ImVec4 log_level_color(LogLevel level) {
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
      ImGui::PushStyleColor(ImGuiCol_Text, log_level_color(entry.level));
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
      ImGui::PushStyleColor(ImGuiCol_Text, log_level_color(entries.back().level));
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

}  // namespace a3d
