#include "app/gui/keymap.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <ranges>

namespace a3d {
namespace {

using enum Command;

// The order is the help's: View, Pose, Rig, Timeline, Edit, File, Help.
const std::vector<KeyBinding> kKeymap = {
    {GLFW_KEY_HOME, kNoModifier, kFrameAll, "frame-all", "Frame all", "View",
     KeyContext::kViewport},
    {GLFW_KEY_F, kNoModifier, kFrameSelected, "frame-selected", "Frame the selected joint", "View"},
    {GLFW_KEY_KP_DECIMAL, kNoModifier, kFrameSelected, "frame-selected", "Frame the selected joint",
     "View"},
    {GLFW_KEY_KP_1, kNoModifier, kViewFront, "view-front", "Front view", "View",
     KeyContext::kViewport},
    {GLFW_KEY_KP_3, kNoModifier, kViewRight, "view-right", "Right view", "View",
     KeyContext::kViewport},
    {GLFW_KEY_KP_7, kNoModifier, kViewTop, "view-top", "Top view", "View", KeyContext::kViewport},
    {GLFW_KEY_W, kShift, kToggleWireframe, "wireframe", "Wireframe overlay", "View"},
    {GLFW_KEY_Z, kAlt, kToggleXray, "xray", "X-ray: see through the surface", "View"},

    {GLFW_KEY_I, kNoModifier, kInsertKey, "insert-key", "Insert a key on the selected joint",
     "Pose"},
    {GLFW_KEY_I, kShift, kInsertKeyAll, "insert-key-all", "Insert a key on every joint", "Pose"},
    {GLFW_KEY_I, kAlt, kDeleteKey, "delete-key", "Delete the key at the current frame", "Pose"},
    {GLFW_KEY_DELETE, kNoModifier, kDeleteKey, "delete-key", "Delete the key at the current frame",
     "Pose", KeyContext::kTimeline},
    {GLFW_KEY_R, kAlt, kClearRotation, "clear-rotation", "Clear the selected joint's rotation",
     "Pose"},

    {GLFW_KEY_TAB, kNoModifier, kToggleRestPose, "rest-pose",
     "Edit the rest pose (drag joints to move them) / pose", "Rig"},
    {GLFW_KEY_X, kNoModifier, kDeleteJoint, "delete-joint",
     "Delete the selected joint (in the rest pose)", "Rig"},

    {GLFW_KEY_SPACE, kNoModifier, kPlayPause, "play", "Play / pause the animation", "Timeline"},
    {GLFW_KEY_RIGHT, kNoModifier, kNextFrame, "next-frame", "One frame on", "Timeline",
     KeyContext::kWindow, true},
    {GLFW_KEY_LEFT, kNoModifier, kPreviousFrame, "previous-frame", "One frame back", "Timeline",
     KeyContext::kWindow, true},
    {GLFW_KEY_UP, kNoModifier, kNextKey, "next-key", "Next key (of the selected joint)", "Timeline",
     KeyContext::kWindow, true},
    {GLFW_KEY_DOWN, kNoModifier, kPreviousKey, "previous-key",
     "Previous key (of the selected joint)", "Timeline", KeyContext::kWindow, true},
    {GLFW_KEY_EQUAL, kCtrl | kShift, kInsertFrame, "insert-frame",
     "Insert a frame before the current one", "Timeline"},
    {GLFW_KEY_MINUS, kCtrl | kShift, kRemoveFrame, "remove-frame", "Remove the current frame",
     "Timeline"},

    {GLFW_KEY_Z, kCtrl, kUndo, "undo", "Undo", "Edit"},
    {GLFW_KEY_Z, kCtrl | kShift, kRedo, "redo", "Redo", "Edit"},
    {GLFW_KEY_Y, kCtrl, kRedo, "redo", "Redo", "Edit"},
    {GLFW_KEY_F2, kNoModifier, kRenameJoint, "rename-joint", "Rename the selected joint", "Edit"},

    {GLFW_KEY_N, kCtrl, kNewProject, "new-project", "New project", "File"},
    {GLFW_KEY_O, kCtrl, kOpen, "open", "Open a mesh or project", "File"},
    {GLFW_KEY_I, kCtrl, kImport, "import", "Import a character (glTF, FBX, COLLADA, ...)", "File"},
    {GLFW_KEY_S, kCtrl, kSave, "save", "Save the project", "File"},
    {GLFW_KEY_S, kCtrl | kShift, kSaveAs, "save-as", "Save the project as", "File"},
    {GLFW_KEY_R, kCtrl | kShift, kRecord, "record", "Record an AVI preview", "File"},
    {GLFW_KEY_Q, kCtrl, kQuit, "quit", "Quit", "File"},

    {GLFW_KEY_F1, kNoModifier, kToggleHelp, "help", "This help", "Help"},
};

// The pointer's part of the help: what the keymap cannot hold.
const std::vector<HelpRow> kPointerHelp = {
    {"View", "Middle-drag / Alt+left-drag", "Orbit"},
    {"View", "Shift+middle-drag / Alt+middle-drag", "Pan"},
    {"View", "Wheel / Ctrl+middle-drag / Alt+right-drag", "Zoom"},
    {"Pose", "Click a joint or bone", "Select it (click empty space: none)"},
    {"Pose", "Drag a gizmo ring", "Rotate the selected joint (X red, Y green, Z blue)"},
    {"Edit", "Double-click a joint in the Outliner", "Rename it"},
    {"Rig", "Drag a joint onto another (Outliner)", "Parent it there"},
    {"Timeline", "Click or drag the frame ruler", "Go to that frame"},
    {"Timeline", "Drag a key on the frame ruler", "Move it in time"},
    {"File", "Drop a file on the window", "Open it"},
};

}  // namespace

const std::vector<KeyBinding>& keymap() {
  return kKeymap;
}

std::string key_name(int key) {
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return std::string(1, char('A' + key - GLFW_KEY_A));
  if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9) return std::string(1, char('0' + key - GLFW_KEY_0));
  if (key >= GLFW_KEY_KP_0 && key <= GLFW_KEY_KP_9)
    return std::string("Numpad ").append(1, char('0' + key - GLFW_KEY_KP_0));
  if (key >= GLFW_KEY_F1 && key <= GLFW_KEY_F25) {
    char name[8];
    std::snprintf(name, sizeof name, "F%d", key - GLFW_KEY_F1 + 1);
    return name;
  }
  switch (key) {
    case GLFW_KEY_SPACE:
      return "Space";
    case GLFW_KEY_EQUAL:
      return "=";
    case GLFW_KEY_MINUS:
      return "-";
    case GLFW_KEY_TAB:
      return "Tab";
    case GLFW_KEY_HOME:
      return "Home";
    case GLFW_KEY_DELETE:
      return "Delete";
    case GLFW_KEY_LEFT:
      return "Left";
    case GLFW_KEY_RIGHT:
      return "Right";
    case GLFW_KEY_UP:
      return "Up";
    case GLFW_KEY_DOWN:
      return "Down";
    case GLFW_KEY_KP_DECIMAL:
      return "Numpad .";
    default:
      break;
  }
  return std::string("key ").append(std::to_string(key));
}

std::string chord_name(const KeyBinding& binding) {
  std::string chord;
  if (binding.modifiers & kCtrl) chord.append("Ctrl+");
  if (binding.modifiers & kShift) chord.append("Shift+");
  if (binding.modifiers & kAlt) chord.append("Alt+");
  chord.append(key_name(binding.key));
  return chord;
}

std::string shortcut_label(Command command) {
  std::string label;
  for (const KeyBinding& binding : kKeymap) {
    if (binding.command != command) continue;
    if (!label.empty()) label.append(" / ");
    label.append(chord_name(binding));
    if (binding.context == KeyContext::kTimeline) label.append(" (over the timeline)");
  }
  return label;
}

const KeyBinding* find_binding(int key, unsigned modifiers, KeyContext context) {
  const auto found = std::find_if(kKeymap.begin(), kKeymap.end(), [&](const KeyBinding& b) {
    return b.key == key && b.modifiers == modifiers && b.context == context;
  });
  return found == kKeymap.end() ? nullptr : &*found;
}

std::vector<HelpRow> controls_help_rows() {
  std::vector<HelpRow> listed;
  std::vector<Command> seen;
  for (const KeyBinding& binding : kKeymap) {
    if (std::find(seen.begin(), seen.end(), binding.command) != seen.end()) continue;
    seen.push_back(binding.command);
    listed.push_back({binding.category, shortcut_label(binding.command), binding.description});
  }
  // Grouped by category, in the order the categories first appear in the keymap; in each, the
  // pointer's gestures first (navigation before the view keys), then the keys.
  listed.insert(listed.begin(), kPointerHelp.begin(), kPointerHelp.end());
  std::vector<std::string> categories;
  auto add_category = [&categories](const HelpRow& row) {
    if (std::find(categories.begin(), categories.end(), row.category) == categories.end())
      categories.push_back(row.category);
  };
  std::ranges::for_each(listed | std::views::drop(kPointerHelp.size()), add_category);
  std::ranges::for_each(listed, add_category);  // a gesture's category no key has
  std::vector<HelpRow> rows;
  for (const std::string& category : categories)
    for (const HelpRow& row : listed)
      if (row.category == category) rows.push_back(row);
  return rows;
}

}  // namespace a3d
