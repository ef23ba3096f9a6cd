#include "app/gui/file_browser.h"
#include "app/gui/widgets.h"

#include <imgui.h>
#include <imgui_stdlib.h>

namespace a3d {
namespace {

void change_directory(FileBrowser& browser, const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::weakly_canonical(directory, error);
  browser.directory = error ? directory : absolute;
  browser.directory_text = browser.directory.string();
  browser.listing_stale = true;
}

}  // namespace

void open_file_browser(FileBrowser& browser, const std::filesystem::path& directory) {
  std::error_code error;
  change_directory(browser, directory.empty() ? std::filesystem::current_path(error) : directory);
  browser.file_name.clear();
  browser.open = true;
}

std::optional<std::filesystem::path> draw_file_browser(FileBrowser& browser) {
  if (!browser.open) return std::nullopt;
  if (browser.listing_stale) {
    browser.listing = list_directory(browser.directory, browser.extensions);
    browser.listing_stale = false;
  }

  std::optional<std::filesystem::path> chosen;
  ImGui::SetNextWindowSize(ImVec2(640, 460), ImGuiCond_Appearing);
  center_next_window();
  ImGui::SetNextWindowFocus();
  if (ImGui::Begin(browser.title.c_str(), &browser.open, ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::Button("Up")) change_directory(browser, browser.directory.parent_path());
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##directory", &browser.directory_text,
                         ImGuiInputTextFlags_EnterReturnsTrue)) {
      change_directory(browser, browser.directory_text);
    }

    const float footer = ImGui::GetFrameHeightWithSpacing() * 2.0f;
    ImGui::BeginChild("entries", ImVec2(0, -footer), true);
    if (!browser.listing.problem.empty()) {
      ImGui::TextColored(kErrorColor, "%s", browser.listing.problem.c_str());
    }
    std::optional<std::filesystem::path> enter;
    for (const auto& entry : browser.listing.entries) {
      const std::string label =
          entry.is_directory ? "[dir]  " + entry.name + "/" : "       " + entry.name;
      const bool selected = !entry.is_directory && entry.name == browser.file_name;
      if (ImGui::Selectable(
              label.c_str(), selected,
              ImGuiSelectableFlags_AllowDoubleClick | ImGuiSelectableFlags_SpanAllColumns)) {
        if (entry.is_directory) {
          if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
            enter = browser.directory / entry.name;
        } else {
          browser.file_name = entry.name;
          if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
            chosen = browser.directory / entry.name;
        }
      }
      if (!entry.is_directory) {
        ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 90.0f);
        ImGui::TextDisabled("%s",
                            entry.is_package ? "project" : format_file_size(entry.size).c_str());
      }
    }
    if (browser.listing.entries.empty() && browser.listing.problem.empty()) {
      ImGui::TextDisabled("No folders, meshes or .a3dproj projects here.");
    }
    ImGui::EndChild();
    if (enter) change_directory(browser, *enter);

    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 170.0f);
    const bool typed_enter =
        ImGui::InputText("##file", &browser.file_name, ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    ImGui::BeginDisabled(browser.file_name.empty());
    if (ImGui::Button("Open", ImVec2(80, 0)) || (typed_enter && !browser.file_name.empty())) {
      chosen = browser.directory / browser.file_name;
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(80, 0)) ||
        (ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) &&
         ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))) {
      browser.open = false;
    }
  }
  ImGui::End();
  if (chosen) browser.open = false;
  return chosen;
}

}  // namespace a3d
