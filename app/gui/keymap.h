// The window's keyboard shortcuts as one table of keys bound to operators (operators.h): the
// shortcut handlers (shortcuts.h) look keys up in it and run the operator, the F1 help lists
// it with the operators' descriptions and the menus show its chords beside their items, so
// none of them can disagree with the keys. No window: the unit tests read it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// The modifier keys a binding needs, as bit flags. A binding fires with exactly these held
// (Super is ignored), so Ctrl+S and Ctrl+Shift+S are two bindings, never both.
enum KeyModifier : unsigned { kNoModifier = 0, kCtrl = 1, kShift = 2, kAlt = 4 };

// Where a binding is heard: anywhere in the window, only while the pointer or the focus is on
// the viewport, or only while the pointer is over the timeline's frame ruler. None is heard
// while text is typed.
enum class KeyContext { kWindow, kViewport, kTimeline };

struct KeyBinding {
  int key;                // a GLFW key code (GLFW_KEY_Z), as Dear ImGui's GLFW backend numbers keys
  unsigned modifiers;     // KeyModifier flags
  const char* op;         // the operator it runs (operators.h), e.g. "undo"
  const char* args = "";  // the one word it runs it with ("all", "wireframe"), or none
  KeyContext context = KeyContext::kWindow;
  bool repeat = false;  // fires again while held (the arrows step on through the frames)
};

// Every binding, in the order the help lists them.
const std::vector<KeyBinding>& keymap();

// "Z", "F1", "Numpad 1", "=", "Space": a key as the help and the menus name it.
std::string key_name(int key);
// "Ctrl+Shift+Z": the modifiers (Ctrl, Shift, Alt in that order) and the key.
std::string chord_name(const KeyBinding& binding);
// Every chord bound to operator `op` run with `args` ("" for none), "Ctrl+Shift+Z / Ctrl+Y",
// those heard over the timeline only marked so; empty when it has no key.
std::string shortcut_label(std::string_view op, std::string_view args = "");

// The binding of `key` pressed with exactly `modifiers` in `context`; null when there is none.
const KeyBinding* find_binding(int key, unsigned modifiers, KeyContext context);

// A row of the F1 help: the keys of one operator (or a pointer gesture) and what it does.
struct HelpRow {
  std::string category, keys, description;
};
// One row per operator (and words) the keymap binds, its chords as shortcut_label gives them,
// its category and description from the operator table (or its menu item's label where the
// binding gives it words), and the pointer's gestures (drags and clicks, which the keymap does not
// hold); grouped by category in the order the categories first appear.
std::vector<HelpRow> controls_help_rows();

}  // namespace a3d
