// The Viewport panel: the 3D view's picture (drawn off screen, only when it changed), the
// navigation under the pointer, and the joint tools: picking, the rotation gizmo (posing) and
// moving joints in the view plane (the rest pose).
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/panels.h"
#include "app/gui/widgets.h"

namespace a3d {

void draw_viewport(AppState& state, ViewportResources& viewport, const Rect& rect);

}  // namespace a3d
