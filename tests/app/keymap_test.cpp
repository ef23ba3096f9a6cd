// The keymap: one table the shortcut handlers and the F1 help both read. Each key means one
// thing wherever it is heard, the help lists every binding, and a shortcut run as a command
// does what its key does. No window.
#include "app/gui/keymap.h"
#include "app/gui/application.h"
#include "app/gui/operators.h"
#include "app/gui/shortcuts.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace a3d {
namespace {

std::vector<std::string> split_chords(const std::string& keys) {
  std::vector<std::string> chords;
  std::size_t from = 0;
  while (from <= keys.size()) {
    const std::size_t bar = keys.find(" / ", from);
    chords.push_back(keys.substr(from, bar == std::string::npos ? std::string::npos : bar - from));
    if (bar == std::string::npos) break;
    from = bar + 3;
  }
  return chords;
}

TEST_CASE("every key and its modifiers mean one command in each context") {
  std::set<std::tuple<int, unsigned, KeyContext>> seen;
  for (const KeyBinding& binding : keymap()) {
    INFO(chord_name(binding), " (", binding.op, " ", binding.args, ")");
    CHECK(seen.insert({binding.key, binding.modifiers, binding.context}).second);
  }
}

TEST_CASE("a key heard anywhere in the window is bound in no narrower context") {
  // The window's bindings run whatever the pointer is over, so a viewport or timeline binding
  // of the same chord would run two commands at once.
  for (const KeyBinding& window : keymap()) {
    if (window.context != KeyContext::kWindow) continue;
    for (const KeyBinding& other : keymap()) {
      if (other.context == KeyContext::kWindow) continue;
      INFO(chord_name(window), " is ", window.op, " and ", other.op);
      CHECK_FALSE((other.key == window.key && other.modifiers == window.modifiers));
    }
  }
}

TEST_CASE("every binding runs an operator of the table, which says what it does") {
  for (const KeyBinding& binding : keymap()) {
    INFO(binding.op, " ", binding.args);
    const Operator* op = find_operator(binding.op);
    REQUIRE(op);
    CHECK(std::string(op->id) == binding.op);  // the id itself, not an alias
    CHECK(std::string(op->description).size() > 0);
    CHECK(std::string(op->category).size() > 0);
    CHECK(key_name(binding.key).rfind("key ", 0) == std::string::npos);  // a name, not a code
    // The words it runs the operator with are words a script may write.
    const OperatorArgs args =
        std::string(binding.args).empty() ? OperatorArgs{} : OperatorArgs{binding.args};
    CHECK(check_operator_args(*op, args) == "");
  }
}

TEST_CASE("the help lists every binding beside what its operator does") {
  const std::vector<HelpRow> rows = controls_help_rows();
  for (const KeyBinding& binding : keymap()) {
    INFO(chord_name(binding), " (", binding.op, ")");
    const Operator& op = *find_operator(binding.op);
    const bool listed = std::any_of(rows.begin(), rows.end(), [&](const HelpRow& row) {
      const std::vector<std::string> chords = split_chords(row.keys);
      return row.category == op.category &&
             std::any_of(chords.begin(), chords.end(), [&](const std::string& chord) {
               return chord.rfind(chord_name(binding), 0) == 0;
             });
    });
    CHECK(listed);
  }
  // A binding with a word says which item of its operator it is.
  CHECK(std::any_of(rows.begin(), rows.end(), [](const HelpRow& row) {
    return row.keys == "Shift+I" && row.description == "Insert key (all joints)";
  }));
  CHECK(std::any_of(rows.begin(), rows.end(), [](const HelpRow& row) {
    return row.keys == "Shift+W" && row.description == "Wireframe overlay";
  }));
}

TEST_CASE("the help shows each category once, its rows together") {
  const std::vector<HelpRow> rows = controls_help_rows();
  std::vector<std::string> order;
  for (const HelpRow& row : rows)
    if (order.empty() || order.back() != row.category) order.push_back(row.category);
  std::vector<std::string> unique = order;
  std::sort(unique.begin(), unique.end());
  CHECK(std::unique(unique.begin(), unique.end()) == unique.end());
  CHECK(order.front() == "View");  // navigation first, as a new user needs it
}

TEST_CASE("chords are named as the menus show them") {
  CHECK(shortcut_label("redo") == "Ctrl+Shift+Z / Ctrl+Y");
  CHECK(shortcut_label("frame-selected") == "F / Numpad .");
  CHECK(shortcut_label("insert-frame") == "Ctrl+Shift+=");
  CHECK(shortcut_label("delete-key") == "Alt+I / Delete (over the timeline)");
  CHECK(shortcut_label("insert-key") == "I");
  CHECK(shortcut_label("insert-key", "all") == "Shift+I");
  CHECK(shortcut_label("search") == "F3");
}

TEST_CASE("a key is found with exactly its modifiers, in its own context") {
  const KeyBinding* undo = find_binding(GLFW_KEY_Z, kCtrl, KeyContext::kWindow);
  REQUIRE(undo);
  CHECK(std::string(undo->op) == "undo");
  const KeyBinding* redo = find_binding(GLFW_KEY_Z, kCtrl | kShift, KeyContext::kWindow);
  REQUIRE(redo);
  CHECK(std::string(redo->op) == "redo");
  CHECK(find_binding(GLFW_KEY_Z, kCtrl | kAlt, KeyContext::kWindow) == nullptr);
  CHECK(find_binding(GLFW_KEY_HOME, kNoModifier, KeyContext::kWindow) == nullptr);
  const KeyBinding* home = find_binding(GLFW_KEY_HOME, kNoModifier, KeyContext::kViewport);
  REQUIRE(home);
  CHECK(std::string(home->op) == "frame-all");
}

TEST_CASE("keys run their operators, and only where they apply") {
  AppState state;
  auto press = [&state](int key, unsigned modifiers) {
    const KeyBinding* binding = find_binding(key, modifiers, KeyContext::kWindow);
    REQUIRE(binding);
    run_binding(state, *binding);
  };
  press(GLFW_KEY_F1, kNoModifier);
  CHECK(state.show_controls_help);
  press(GLFW_KEY_F1, kNoModifier);
  CHECK_FALSE(state.show_controls_help);
  press(GLFW_KEY_Z, kAlt);
  CHECK(state.viewport_style.xray);
  press(GLFW_KEY_W, kShift);
  CHECK(state.viewport_style.wireframe);
  press(GLFW_KEY_F3, kNoModifier);
  CHECK(state.operator_search.open);
  // Without a rig, the rig's keys leave everything as it was and say why.
  press(GLFW_KEY_TAB, kNoModifier);
  CHECK_FALSE(state.edit_rest_pose);
  const int revision = state.rig_revision;
  press(GLFW_KEY_I, kNoModifier);
  CHECK(state.rig_revision == revision);
  CHECK(state.log.size() == 2);
  CHECK(state.log.entries().back().text.find("Open a model first") != std::string::npos);
  const KeyBinding* home = find_binding(GLFW_KEY_HOME, kNoModifier, KeyContext::kViewport);
  REQUIRE(home);
  run_binding(state, *home);
  CHECK(state.frame_all_requested);
}

}  // namespace
}  // namespace a3d
