// The window's keyboard shortcuts as one table: the shortcut handlers (shortcuts.h) look keys
// up in it, the F1 help lists it and the menus show its chords beside their items, so none of
// them can disagree with the keys. Plain data, no window: the unit tests read it.
#pragma once

#include <string>
#include <vector>

namespace a3d {

// What a shortcut does (shortcuts.h runs it on the AppState).
enum class Command {
  kNewProject,
  kOpen,
  kImport,
  kSave,
  kSaveAs,
  kRecord,
  kQuit,
  kUndo,
  kRedo,
  kRenameJoint,
  kInsertKey,
  kInsertKeyAll,
  kDeleteKey,
  kClearRotation,
  kToggleRestPose,
  kDeleteJoint,
  kPlayPause,
  kNextFrame,
  kPreviousFrame,
  kNextKey,
  kPreviousKey,
  kInsertFrame,
  kRemoveFrame,
  kFrameAll,
  kFrameSelected,
  kViewFront,
  kViewRight,
  kViewTop,
  kToggleWireframe,
  kToggleXray,
  kToggleHelp,
};

// The modifier keys a binding needs, as bit flags. A binding fires with exactly these held
// (Super is ignored), so Ctrl+S and Ctrl+Shift+S are two bindings, never both.
enum KeyModifier : unsigned { kNoModifier = 0, kCtrl = 1, kShift = 2, kAlt = 4 };

// Where a binding is heard: anywhere in the window, only while the pointer or the focus is on
// the viewport, or only while the pointer is over the timeline's frame ruler. None is heard
// while text is typed.
enum class KeyContext { kWindow, kViewport, kTimeline };

struct KeyBinding {
  int key;             // a GLFW key code (GLFW_KEY_Z), as Dear ImGui's GLFW backend numbers keys
  unsigned modifiers;  // KeyModifier flags
  Command command;
  const char* name;         // the command's name, e.g. "undo"; one per command
  const char* description;  // what the F1 help says it does
  const char* category;     // the help's section: "File", "Edit", "View", ...
  KeyContext context = KeyContext::kWindow;
  bool repeat = false;  // fires again while held (the arrows step on through the frames)
};

// Every binding, in the order the help lists them.
const std::vector<KeyBinding>& keymap();

// "Z", "F1", "Numpad 1", "=", "Space": a key as the help and the menus name it.
std::string key_name(int key);
// "Ctrl+Shift+Z": the modifiers (Ctrl, Shift, Alt in that order) and the key.
std::string chord_name(const KeyBinding& binding);
// Every chord bound to `command`, "Ctrl+Shift+Z / Ctrl+Y", those heard over the timeline only
// marked so; empty when the command has no key.
std::string shortcut_label(Command command);

// The binding of `key` pressed with exactly `modifiers` in `context`; null when there is none.
const KeyBinding* find_binding(int key, unsigned modifiers, KeyContext context);

// A row of the F1 help: the keys of one command (or a pointer gesture) and what it does.
struct HelpRow {
  std::string category, keys, description;
};
// One row per command of the keymap, its chords as shortcut_label gives them, and the pointer's
// gestures (drags and clicks, which the keymap does not hold); grouped by category in the order
// the categories first appear.
std::vector<HelpRow> controls_help_rows();

}  // namespace a3d
