// The main menu bar, drawn from the operator table (operators.h): one menu per category (File,
// Edit, Pose, Rig, Timeline, View, Help), each item an operator with its key from the keymap
// (keymap.h), disabled with its poll's reason as the tooltip where it cannot run. F3's
// operator search, and the operators' items for other menus (the Outliner's context menu).
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/operators.h"

namespace a3d {

void draw_menu_bar(AppState& state);

// `op` as menu items: one item, its own items in the menu (the overlays), or a submenu of
// them (Parent to, Open Recent). A click runs it as the menu does; hovering shows what it
// does, or why it cannot run now.
void draw_operator_items(AppState& state, const Operator& op);

// F3: a search field over every operator by name; Enter or a click runs the one chosen.
void draw_operator_search(AppState& state);

}  // namespace a3d
