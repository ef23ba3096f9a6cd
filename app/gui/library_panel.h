// "Find similar" in the Pipeline panel: the open mesh matched against the skeleton library
// (as `animate3d library match` does) and a match used as its rig (as `library rig` does:
// the skeleton placed from the library, then skin weights), each on a worker thread.
#pragma once

#include "app/gui/app_state.h"

#include <cstddef>

namespace a3d {

// Starts matching the document's mesh against the library (state.library.library, a file or a
// postgresql:// URL, else the default file). Returns whether it started.
bool start_library_match(AppState& state);
// Rigs the document from ranked match `rank` of the last match: its skeleton placed on this
// mesh (or the pipeline's, when it does not fit inside), then weights. Returns whether it
// started.
bool use_library_match(AppState& state, std::size_t rank);
bool library_busy(const AppState& state);
float library_progress(const AppState& state);
// Stores the document's rig (its skeleton in the mesh's own frame, the descriptor and a
// thumbnail) in the library under the mesh's name. Returns whether it was added; the reason it
// was not is in the library message and the log.
bool add_to_library(AppState& state);
// Called every frame: takes a finished match or rig (if its document is still open).
void collect_library_task(AppState& state);

// The panel's section: the button, the matches (name, joints, similarity, decision), Use.
void draw_library_section(AppState& state);

}  // namespace a3d
