// The Log panel (every message, coloured by level) and the status bar under the window (the
// last message, the frame and its cost).
#pragma once

#include "app/app_log.h"
#include "app/gui/app_state.h"
#include "app/gui/widgets.h"

namespace a3d {

void draw_log(AppState& state, const Rect& rect);
void draw_status_bar(const AppState& state, const Rect& rect, float frame_ms);
// The text colour of a message of `level`.
ImVec4 log_level_color(LogLevel level);

}  // namespace a3d
