// The Pipeline panel: the mesh's report, its parts, the rig controls (the pipeline's
// parameters, Rig and its progress, what the rig came to, naming the joints) and the skeleton
// library.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/widgets.h"

namespace a3d {

void draw_pipeline_panel(AppState& state, const Rect& rect);

}  // namespace a3d
