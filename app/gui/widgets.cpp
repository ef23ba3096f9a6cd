#include "app/gui/widgets.h"

namespace a3d {

void center_next_window() {
  const ImGuiViewport* screen = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(
      ImVec2(screen->Pos.x + screen->Size.x * 0.5f, screen->Pos.y + screen->Size.y * 0.5f),
      ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
}

bool begin_fixed_width_dialog(const char* title, float width) {
  ImGui::OpenPopup(title);
  center_next_window();
  ImGui::SetNextWindowSize(ImVec2(width, 0), ImGuiCond_Appearing);
  return ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_NoResize);
}

void dialog_close_button(bool& open) {
  if (ImGui::Button("Close", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGuiKey_Escape)) {
    open = false;
    ImGui::CloseCurrentPopup();
  }
}

bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra) {
  ImGui::SetNextWindowPos(rect.pos);
  ImGui::SetNextWindowSize(rect.size);
  return ImGui::Begin(name, nullptr, kPanelFlags | extra);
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

void property_label(const char* name) {
  ImGui::TextDisabled("%s", name);
  ImGui::SameLine(90);
}

bool begin_two_column_table(const char* id) {
  if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_RowBg)) return false;
  ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch, 0.58f);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch, 0.42f);
  return true;
}

}  // namespace a3d
