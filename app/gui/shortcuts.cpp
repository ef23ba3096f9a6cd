#include "app/gui/shortcuts.h"

#include "app/gui/operators.h"

#include <imgui.h>

#include <cfloat>
#include <string>

namespace a3d {
namespace {

unsigned held_modifiers(const ImGuiIO& io) {
  return (io.KeyCtrl ? kCtrl : 0u) | (io.KeyShift ? kShift : 0u) | (io.KeyAlt ? kAlt : 0u);
}

}  // namespace

void run_binding(AppState& state, const KeyBinding& binding) {
  const std::string_view args = binding.args;
  run_operator(state, binding.op, args.empty() ? OperatorArgs{} : OperatorArgs{std::string(args)});
}

void handle_shortcuts(AppState& state, KeyContext context) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const unsigned modifiers = held_modifiers(io);
  for (const KeyBinding& binding : keymap())
    if (binding.context == context && binding.modifiers == modifiers &&
        ImGui::IsKeyPressed(binding.key, binding.repeat))
      run_binding(state, binding);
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
        ImGui::TextWrapped("%s", row.description.c_str());  // the table is narrower than some
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace a3d
