// File > Record AVI...: the dialog's commands. The export renders on the GUI thread (it owns
// OpenGL objects of the window's context) a few frames per UI frame, within a time budget,
// while its encoder thread compresses; the window keeps redrawing and can cancel it.
#pragma once

#include "app/gui/app_state.h"

#include <string>

namespace a3d {

// Fills the form from the document: <name>.avi beside the project or mesh, the saved render
// settings, the clip's range and rate (a turntable's range without a clip).
void open_record_dialog(AppState& state);
// Rounds odd sizes up to even ones; returns a note for the user, empty when none changed.
std::string make_even_size(int& width, int& height);
// Starts the export from the form (the form is kept as the document's render settings).
// Problems (bad settings, a file that cannot be written) go to state.record.error. Returns
// whether it started.
bool start_record(AppState& state);
bool record_running(const AppState& state);
// Renders frames for up to `budget_ms` (at least one), keeping the caller's framebuffer and
// viewport; finishes the file after the last frame and reports it in state.record.result and
// the log.
void step_record(AppState& state, double budget_ms);
// Stops the export; nothing is left under the chosen name.
void cancel_record(AppState& state);

// The dialog, while state.record.dialog_open.
void draw_record_dialog(AppState& state);

}  // namespace a3d
