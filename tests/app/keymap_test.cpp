// The keymap: one table the shortcut handlers and the F1 help both read. Each key means one
// thing wherever it is heard, the help lists every binding, and a shortcut run as a command
// does what its key does. No window.
#include "app/gui/keymap.h"
#include "app/gui/application.h"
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
    INFO(chord_name(binding), " (", binding.name, ")");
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
      INFO(chord_name(window), " is ", window.name, " and ", other.name);
      CHECK_FALSE((other.key == window.key && other.modifiers == window.modifiers));
    }
  }
}

TEST_CASE("a command has one name, and every binding names its key and says what it does") {
  for (const KeyBinding& binding : keymap()) {
    INFO(binding.name);
    CHECK(std::string(binding.name).size() > 0);
    CHECK(std::string(binding.description).size() > 0);
    CHECK(std::string(binding.category).size() > 0);
    CHECK(key_name(binding.key).rfind("key ", 0) == std::string::npos);  // a name, not a code
    for (const KeyBinding& other : keymap())
      if (other.command == binding.command) CHECK(std::string(other.name) == binding.name);
  }
}

TEST_CASE("the help lists every binding beside what it does") {
  const std::vector<HelpRow> rows = controls_help_rows();
  for (const KeyBinding& binding : keymap()) {
    INFO(chord_name(binding), " (", binding.name, ")");
    const bool listed = std::any_of(rows.begin(), rows.end(), [&](const HelpRow& row) {
      const std::vector<std::string> chords = split_chords(row.keys);
      return row.description == binding.description && row.category == binding.category &&
             std::any_of(chords.begin(), chords.end(), [&](const std::string& chord) {
               return chord.rfind(chord_name(binding), 0) == 0;
             });
    });
    CHECK(listed);
  }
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
  CHECK(shortcut_label(Command::kRedo) == "Ctrl+Shift+Z / Ctrl+Y");
  CHECK(shortcut_label(Command::kFrameSelected) == "F / Numpad .");
  CHECK(shortcut_label(Command::kInsertFrame) == "Ctrl+Shift+=");
  CHECK(shortcut_label(Command::kDeleteKey) == "Alt+I / Delete (over the timeline)");
}

TEST_CASE("a key is found with exactly its modifiers, in its own context") {
  const KeyBinding* undo = find_binding(GLFW_KEY_Z, kCtrl, KeyContext::kWindow);
  REQUIRE(undo);
  CHECK(undo->command == Command::kUndo);
  const KeyBinding* redo = find_binding(GLFW_KEY_Z, kCtrl | kShift, KeyContext::kWindow);
  REQUIRE(redo);
  CHECK(redo->command == Command::kRedo);
  CHECK(find_binding(GLFW_KEY_Z, kCtrl | kAlt, KeyContext::kWindow) == nullptr);
  CHECK(find_binding(GLFW_KEY_HOME, kNoModifier, KeyContext::kWindow) == nullptr);
  const KeyBinding* home = find_binding(GLFW_KEY_HOME, kNoModifier, KeyContext::kViewport);
  REQUIRE(home);
  CHECK(home->command == Command::kFrameAll);
}

TEST_CASE("commands run as their keys do, and only where they apply") {
  AppState state;
  run_command(state, Command::kToggleHelp);
  CHECK(state.show_controls_help);
  run_command(state, Command::kToggleHelp);
  CHECK_FALSE(state.show_controls_help);
  run_command(state, Command::kToggleXray);
  CHECK(state.viewport_style.xray);
  // Without a rig, the rig's commands leave everything as it was.
  run_command(state, Command::kToggleRestPose);
  CHECK_FALSE(state.edit_rest_pose);
  run_command(state, Command::kInsertKey);
  CHECK(state.log.size() == 0);
  run_command(state, Command::kFrameAll);
  CHECK(state.frame_all_requested);
}

}  // namespace
}  // namespace a3d
