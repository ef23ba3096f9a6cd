#include "app/gui/project_dialogs.h"

#include "app/gui/gltf_dialog.h"
#include "app/gui/keymap.h"
#include "app/gui/motion_import.h"
#include "app/gui/preferences_dialog.h"
#include "app/gui/project_commands.h"
#include "app/gui/record_dialog.h"
#include "app/gui/widgets.h"
#include "engine/scene_import.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

namespace a3d {
namespace {

bool escape_pressed() {
  return ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape));
}

void draw_save_as(AppState& state) {
  ProjectSession& session = state.project;
  if (!session.save_as_open) return;
  if (!begin_fixed_width_dialog("Save Project As", 620)) return;
  ImGui::TextUnformatted("A project is a folder package: the mesh is copied in, with its rig,");
  ImGui::TextUnformatted("clip, camera and render settings. The original mesh is never written.");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  const bool entered =
      ImGui::InputText("##path", &session.save_as_path, ImGuiInputTextFlags_EnterReturnsTrue);
  if (!session.save_as_error.empty())
    ImGui::TextColored(kErrorColor, "%s", session.save_as_error.c_str());
  bool close = false;
  if (ImGui::Button("Save", ImVec2(100, 0)) || entered) {
    const std::filesystem::path path = session.save_as_path;
    if (!is_project_path(path)) {
      session.save_as_error = "The name must end in .a3dproj";
    } else if (save_document_as(state, path)) {
      close = true;
      if (auto then = std::exchange(session.after_save_as, std::nullopt)) {
        request_action(state, *then);
      }
    } else {
      // The popup would hide behind this modal: show the reason here instead.
      session.save_as_error = state.error_popup.value_or("Cannot save");
      state.error_popup.reset();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) || escape_pressed()) {
    session.after_save_as.reset();
    close = true;
  }
  if (close) {
    session.save_as_open = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

void draw_unsaved_prompt(AppState& state) {
  if (!state.project.unsaved_prompt) return;
  ImGui::OpenPopup("Unsaved changes");
  center_next_window();
  if (!ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
    return;
  const std::string name = state.document ? window_title(state).substr(12) : "the document";
  ImGui::Text("Save the changes to %s?", name.c_str());
  ImGui::TextDisabled("Without saving, they are lost.");
  ImGui::Spacing();
  int answer = -1;
  if (ImGui::Button("Save", ImVec2(110, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ENTER)) answer = 0;
  ImGui::SameLine();
  if (ImGui::Button("Don't Save", ImVec2(110, 0))) answer = 1;
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(110, 0)) || escape_pressed()) answer = 2;
  if (answer >= 0) {
    ImGui::CloseCurrentPopup();
    answer_unsaved_prompt(state, answer);
  }
  ImGui::EndPopup();
}

void draw_problems_popup(AppState& state) {
  if (!state.project.problems_popup) return;
  ImGui::OpenPopup("Opened with problems");
  center_next_window();
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(760, 480));
  if (ImGui::BeginPopupModal("Opened with problems", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(720.0f);
    ImGui::TextUnformatted(state.project.problems_popup->c_str());
    ImGui::PopTextWrapPos();
    ImGui::Spacing();
    if (ImGui::Button("OK", ImVec2(100, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ENTER) ||
        escape_pressed()) {
      state.project.problems_popup.reset();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void draw_recovery_offer(AppState& state) {
  if (!state.project.recovery_offer) return;
  ImGui::OpenPopup("Recover unsaved work");
  center_next_window();
  if (!ImGui::BeginPopupModal("Recover unsaved work", nullptr, ImGuiWindowFlags_AlwaysAutoResize))
    return;
  const RecoveryOffer& offer = *state.project.recovery_offer;
  ImGui::Text("Recover unsaved work from %s (%s)?", offer.name.c_str(), offer.time.c_str());
  ImGui::TextDisabled("Animate3D did not close cleanly; this was autosaved before it stopped.");
  if (!offer.original.empty())
    ImGui::TextDisabled("Saving it writes %s.", offer.original.string().c_str());
  ImGui::Spacing();
  if (ImGui::Button("Recover", ImVec2(110, 0))) {
    ImGui::CloseCurrentPopup();
    request_action(state, {PendingAction::Kind::kRecover, {}});
  } else {
    ImGui::SameLine();
    if (ImGui::Button("Discard", ImVec2(110, 0))) {
      ImGui::CloseCurrentPopup();
      discard_offered_recovery(state);
    }
  }
  ImGui::EndPopup();
}

}  // namespace

void save_or_save_as(AppState& state) {
  if (!state.document) return;
  if (state.document->file.project.empty())
    open_save_as_dialog(state);
  else
    save_document(state);
}

void open_browser_near_document(AppState& state, BrowseFor what) {
  std::filesystem::path directory;
  if (state.document) {
    directory = state.document->file.project.empty()
                    ? std::filesystem::absolute(state.document->mesh.file).parent_path()
                    : state.document->file.project.parent_path();
  }
  FileBrowser& browser = state.file_browser;
  if (what == BrowseFor::kMotion) {
    browser.title =
        "Import Motion (BVH, or an animated glTF, FBX, COLLADA, DirectX, SMD, MilkShape)";
    browser.extensions = scene_file_extensions();
    browser.extensions.insert(browser.extensions.begin(), ".bvh");
  } else if (what == BrowseFor::kImport) {
    // The game and interchange formats, the ones an animator brings from elsewhere.
    browser.title = "Import Character (glTF, FBX, COLLADA, DirectX, SMD, MilkShape, PLY, STL)";
    browser.extensions = scene_file_extensions();
  } else {
    browser.title = "Open Mesh or Project";
    browser.extensions = mesh_file_extensions();
    browser.extensions.push_back(kProjectExtension);
  }
  browser.listing_stale = true;
  open_file_browser(browser, directory);
}

void draw_project_dialogs(AppState& state) {
  draw_record_dialog(state);
  draw_gltf_dialog(state);
  draw_preferences_dialog(state);
  draw_motion_import_dialog(state);
  draw_save_as(state);
  draw_unsaved_prompt(state);
  draw_problems_popup(state);
  draw_recovery_offer(state);
}

}  // namespace a3d
