// The Outliner panel: the scene as a tree (the mesh, the file's own skeleton, our joints from
// the root out), renaming and re-parenting joints in it, and the selected joint's properties.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/widgets.h"

namespace a3d {

void draw_outliner(AppState& state, const Rect& rect);
// Opens the inline name field on `joint`'s row (F2, double-click, Edit > Rename joint).
void begin_rename(AppState& state, int joint);

}  // namespace a3d
