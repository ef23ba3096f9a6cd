// The main menu bar: File (project_dialogs.h), Edit, Pose, Rig, Timeline, View and Help.
// Each item's shortcut is shown as the keymap binds it (keymap.h).
#pragma once

#include "app/gui/app_state.h"

namespace a3d {

void draw_menu_bar(AppState& state);

}  // namespace a3d
