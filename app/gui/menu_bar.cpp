#include "app/gui/menu_bar.h"

#include "app/gui/keymap.h"
#include "app/gui/widgets.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <string>

namespace a3d {
namespace {

std::string joined(const OperatorArgs& args) {
  std::string words;
  for (const std::string& word : args) words += (words.empty() ? "" : " ") + word;
  return words;
}

// Hovering an item says what it does, or (disabled) why it cannot run now.
void item_tooltip(const Operator& op, const std::optional<std::string>& reason) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("%s", reason ? reason->c_str() : op.description);
}

void draw_item(AppState& state, const Operator& op, const std::string& label,
               const OperatorArgs& args, bool checked) {
  const std::optional<std::string> reason = poll_operator(op, state, args);
  const std::string keys = shortcut_label(op.id, joined(args));
  if (ImGui::MenuItem(label.c_str(), keys.empty() ? nullptr : keys.c_str(), checked, !reason))
    run_operator(state, op, args);
  item_tooltip(op, reason);
}

}  // namespace

void draw_operator_items(AppState& state, const Operator& op) {
  const std::string label = op.menu_label ? op.menu_label(state) : op.label;
  if (!op.choices) {
    draw_item(state, op, label, {}, op.checked && op.checked(state));
    return;
  }
  if (op.inline_choices) {
    for (const OperatorChoice& choice : op.choices(state))
      draw_item(state, op, choice.label, choice.args, choice.checked);
    return;
  }
  const std::optional<std::string> reason = poll_operator(op, state);
  const bool open = ImGui::BeginMenu(label.c_str(), !reason);
  if (!open) item_tooltip(op, reason);
  if (!open) return;
  for (const OperatorChoice& choice : op.choices(state))
    if (ImGui::MenuItem(choice.label.c_str(), nullptr, choice.checked))
      run_operator(state, op, choice.args);
  if (op.menu_note) {
    ImGui::Separator();
    ImGui::TextDisabled("%s", op.menu_note(state).c_str());
  }
  ImGui::EndMenu();
}

void draw_menu_bar(AppState& state) {
  if (!ImGui::BeginMainMenuBar()) return;
  for (const std::string& category : operator_categories()) {
    if (!ImGui::BeginMenu(category.c_str())) continue;
    bool first = true;
    for (const Operator& op : operators()) {
      if (!op.in_menu || op.category != category) continue;
      if (op.separator_before && !first) ImGui::Separator();
      first = false;
      draw_operator_items(state, op);
    }
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void draw_operator_search(AppState& state) {
  auto& search = state.operator_search;
  if (!search.open) return;
  const ImGuiViewport& viewport = *ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(viewport.Pos.x + viewport.Size.x * 0.5f, viewport.Pos.y + 80.0f),
                          ImGuiCond_Always, ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(560, 0), ImGuiCond_Always);
  if (!ImGui::Begin("Search operators", &search.open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize |
                        ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputTextWithHint("##query", "Search by name: key, joint, save, overlay...",
                               &search.query))
    search.chosen = 0;
  const bool entered = ImGui::IsWindowFocused() && ImGui::IsKeyPressed(GLFW_KEY_ENTER);
  const std::vector<const Operator*> found = search_operators(search.query);
  if (ImGui::IsKeyPressed(GLFW_KEY_DOWN))
    search.chosen = std::min(search.chosen + 1, int(found.size()) - 1);
  if (ImGui::IsKeyPressed(GLFW_KEY_UP)) search.chosen = std::max(search.chosen - 1, 0);
  const Operator* run = nullptr;
  const int shown = std::min(int(found.size()), 14);
  for (int i = 0; i < shown; ++i) {
    const Operator& op = *found[std::size_t(i)];
    const std::optional<std::string> reason = poll_operator(op, state);
    const std::string keys = shortcut_label(op.id);
    const std::string label = std::string(op.category) + " > " +
                              (op.menu_label ? op.menu_label(state) : std::string(op.label));
    ImGui::BeginDisabled(reason.has_value());
    if (ImGui::Selectable(label.c_str(), i == search.chosen)) run = &op;
    ImGui::EndDisabled();
    item_tooltip(op, reason);
    if (!keys.empty()) {
      ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - ImGui::CalcTextSize(keys.c_str()).x);
      ImGui::TextDisabled("%s", keys.c_str());
    }
    if (reason && i == search.chosen) ImGui::TextColored(kMutedColor, "  %s", reason->c_str());
  }
  if (found.empty()) ImGui::TextDisabled("No operator matches '%s'", search.query.c_str());
  if (entered && search.chosen < int(found.size())) run = found[std::size_t(search.chosen)];
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) search.open = false;
  ImGui::End();
  if (run && !poll_operator(*run, state)) {
    search.open = false;
    run_operator(state, *run);
  }
}

}  // namespace a3d
