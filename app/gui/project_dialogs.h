// The File menu's modals (Save As, the unsaved-changes question, problems found on
// opening, the recovery offer, Record AVI), drawn from AppState; the logic is in
// project_commands.h and record_dialog.h.
#pragma once

#include "app/gui/app_state.h"

namespace a3d {

// File > Save: into the document's project, or Save As for a document that has none yet.
void save_or_save_as(AppState& state);
void draw_project_dialogs(AppState& state);
// Shows the file browser in the document's folder: for every mesh format and projects
// (File > Open), or for the scene formats other tools write (File > Import).
enum class BrowseFor { kOpen, kImport, kMotion };
void open_browser_near_document(AppState& state, BrowseFor what);

}  // namespace a3d
