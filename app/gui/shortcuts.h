// The keyboard shortcuts: keys pressed this frame looked up in the keymap (keymap.h) and their
// operators run (operators.h), and the F1 help, which lists that same table.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/keymap.h"

namespace a3d {

// Runs the binding's operator as its key does; one that does not apply now (Insert key with no
// rig, Delete joint outside the rest pose) does nothing but log its poll's reason.
void run_binding(AppState& state, const KeyBinding& binding);

// Runs the bindings of `context` whose keys were pressed this frame with exactly their
// modifiers held; nothing while text is typed. The window's are handled once a frame before
// the panels draw, the viewport's while it is hovered or focused, the timeline's while the
// pointer is over its frame ruler.
void handle_shortcuts(AppState& state, KeyContext context = KeyContext::kWindow);

// The Controls window (F1, Help > Controls): every binding of the keymap and the pointer's
// gestures, by category.
void draw_controls_help(AppState& state);

}  // namespace a3d
