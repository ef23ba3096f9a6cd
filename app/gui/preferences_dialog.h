// File > Preferences: where the skeleton library is (an SQLite file or a PostgreSQL database,
// the same locations --library takes), kept in settings.json as `library` so the window and
// the command line use the same library.
#pragma once

#include "app/gui/app_state.h"

#include <string>

namespace a3d {

// Fills the form from the location in use.
void open_preferences_dialog(AppState& state);

// The library the window uses from now on: `location` (empty: the default file) saved to
// settings.json, the last match forgotten, and the library opened once to say what is there
// (state.preferences.message: its model count, or why it cannot be opened; the location is
// kept either way, as a server may be down for now). Returns whether it opened.
bool apply_library_location(AppState& state, const std::string& location);

// The dialog, while state.preferences.dialog_open.
void draw_preferences_dialog(AppState& state);

}  // namespace a3d
