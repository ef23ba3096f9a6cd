// The Timeline panel: playback (play, loop, the skinning method), the frame ruler and the dope
// sheet below it (a summary row, then a row of keys per animated joint), scrubbing and
// dragging keys in time.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/widgets.h"

#include <string>

namespace a3d {

void draw_timeline(AppState& state, const Rect& rect);
// A frame as the user reads it: whole while playing (tenths would flicker), else as set.
std::string frame_label(const Animation& animation);

}  // namespace a3d
