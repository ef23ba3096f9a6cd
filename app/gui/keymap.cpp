#include "app/gui/keymap.h"

#include "app/gui/operators.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <ranges>

namespace a3d {
namespace {

// The order is the help's: View, Pose, Rig, Timeline, Edit, File, Help.
const std::vector<KeyBinding> kKeymap = {
    {GLFW_KEY_HOME, kNoModifier, "frame-all", "", KeyContext::kViewport},
    {GLFW_KEY_F, kNoModifier, "frame-selected"},
    {GLFW_KEY_KP_DECIMAL, kNoModifier, "frame-selected"},
    {GLFW_KEY_KP_1, kNoModifier, "view-front", "", KeyContext::kViewport},
    {GLFW_KEY_KP_3, kNoModifier, "view-right", "", KeyContext::kViewport},
    {GLFW_KEY_KP_7, kNoModifier, "view-top", "", KeyContext::kViewport},
    {GLFW_KEY_W, kShift, "overlay", "wireframe"},
    {GLFW_KEY_Z, kAlt, "overlay", "xray"},

    {GLFW_KEY_I, kNoModifier, "insert-key"},
    {GLFW_KEY_I, kShift, "insert-key", "all"},
    {GLFW_KEY_I, kAlt, "delete-key"},
    {GLFW_KEY_DELETE, kNoModifier, "delete-key", "", KeyContext::kTimeline},
    {GLFW_KEY_R, kAlt, "clear-rotation"},

    {GLFW_KEY_TAB, kNoModifier, "rest-pose"},
    {GLFW_KEY_X, kNoModifier, "delete-joint"},

    {GLFW_KEY_SPACE, kNoModifier, "play-pause"},
    {GLFW_KEY_RIGHT, kNoModifier, "next-frame", "", KeyContext::kWindow, true},
    {GLFW_KEY_LEFT, kNoModifier, "previous-frame", "", KeyContext::kWindow, true},
    {GLFW_KEY_UP, kNoModifier, "next-key", "", KeyContext::kWindow, true},
    {GLFW_KEY_DOWN, kNoModifier, "previous-key", "", KeyContext::kWindow, true},
    {GLFW_KEY_EQUAL, kCtrl | kShift, "insert-frame"},
    {GLFW_KEY_MINUS, kCtrl | kShift, "remove-frame"},

    {GLFW_KEY_Z, kCtrl, "undo"},
    {GLFW_KEY_Z, kCtrl | kShift, "redo"},
    {GLFW_KEY_Y, kCtrl, "redo"},
    {GLFW_KEY_F2, kNoModifier, "rename-joint"},

    {GLFW_KEY_N, kCtrl, "new-project"},
    {GLFW_KEY_O, kCtrl, "open"},
    {GLFW_KEY_I, kCtrl, "import"},
    {GLFW_KEY_S, kCtrl, "save"},
    {GLFW_KEY_S, kCtrl | kShift, "save-as"},
    {GLFW_KEY_R, kCtrl | kShift, "record"},
    {GLFW_KEY_Q, kCtrl, "quit"},

    {GLFW_KEY_F1, kNoModifier, "help"},
    {GLFW_KEY_F3, kNoModifier, "search"},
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

std::string shortcut_label(std::string_view op, std::string_view args) {
  std::string label;
  for (const KeyBinding& binding : kKeymap) {
    if (binding.op != op || binding.args != args) continue;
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

// What the help says a binding does: its operator's description, or where the binding gives
// it a word, the label of the menu item with that word ("Insert key (all joints)").
std::string binding_description(const Operator& op, std::string_view args) {
  if (!args.empty() && op.choices && op.inline_choices) {
    const AppState none;
    for (const OperatorChoice& choice : op.choices(none))
      if (choice.args.size() == 1 && choice.args[0] == args) return choice.label;
  }
  return op.description;
}

std::vector<HelpRow> controls_help_rows() {
  std::vector<HelpRow> listed;
  std::vector<std::pair<std::string_view, std::string_view>> seen;
  for (const KeyBinding& binding : kKeymap) {
    const std::pair<std::string_view, std::string_view> bound{binding.op, binding.args};
    if (std::find(seen.begin(), seen.end(), bound) != seen.end()) continue;
    seen.push_back(bound);
    const Operator& op = *find_operator(binding.op);
    listed.push_back({op.category, shortcut_label(binding.op, binding.args),
                      binding_description(op, binding.args)});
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
