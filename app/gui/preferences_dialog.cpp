#include "app/gui/preferences_dialog.h"

#include "app/document/library_store.h"
#include "app/document/settings.h"
#include "app/gui/widgets.h"
#include "engine/error.h"

#include <imgui.h>
#include <imgui_stdlib.h>

namespace a3d {

void open_preferences_dialog(AppState& state) {
  PreferencesSession& session = state.preferences;
  session.dialog_open = true;
  session.library = state.library.library;
  session.message.clear();
  session.failed = false;
}

bool apply_library_location(AppState& state, const std::string& location) {
  PreferencesSession& session = state.preferences;
  state.library.library = location;
  state.library.plan.reset();  // matched against the library before
  state.library.entries.clear();
  try {
    if (!state.settings_file.empty()) save_library_location(state.settings_file, location);
  } catch (const std::exception& error) {
    session.failed = true;
    session.message = "Cannot save the settings: " + std::string(error.what());
    state.log.error(session.message);
    return false;
  }
  const std::string used = location.empty() ? default_library_path().string() : location;
  try {
    if (used.empty()) throw LibraryStoreError("no library file (HOME is not set)");
    if (!is_postgresql_location(used)) {
      std::error_code ignored;
      std::filesystem::create_directories(std::filesystem::path(used).parent_path(), ignored);
    }
    const std::unique_ptr<LibraryStore> store = open_library_store(used);
    const std::size_t models = store->list().size();
    session.failed = false;
    session.message = "Library: " + store->location() + ", " + std::to_string(models) +
                      (models == 1 ? " model" : " models");
    state.log.info(session.message);
    return true;
  } catch (const std::exception& error) {
    session.failed = true;
    session.message = std::string(error.what()) + " (kept; Find similar will try again)";
    state.log.error("Skeleton library: " + session.message);
    return false;
  }
}

void draw_preferences_dialog(AppState& state) {
  PreferencesSession& session = state.preferences;
  if (!session.dialog_open) return;
  if (!begin_fixed_width_dialog("Preferences", 600)) return;
  ImGui::TextUnformatted("Skeleton library location");
  ImGui::SetNextItemWidth(-1.0f);
  ImGui::InputTextWithHint("##library", default_library_path().string().c_str(), &session.library);
  ImGui::PushTextWrapPos(580.0f);
  ImGui::TextDisabled(
      "An SQLite file, or a team library on PostgreSQL: postgresql://user@host:port/db, or "
      "postgresql:///db?host=/socket/dir. Empty: the file in your data folder. The command "
      "line uses the same one unless given --library.");
  if (!session.message.empty())
    ImGui::TextColored(session.failed ? kErrorColor : ImVec4(0.55f, 0.85f, 0.55f, 1.0f), "%s",
                       session.message.c_str());
  ImGui::PopTextWrapPos();
  ImGui::Separator();
  if (ImGui::Button("Save", ImVec2(120, 0))) apply_library_location(state, session.library);
  ImGui::SameLine();
  dialog_close_button(session.dialog_open);
  ImGui::EndPopup();
}

}  // namespace a3d
