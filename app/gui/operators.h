// The window's operators as one table, as Blender registers its operators: every action a user
// can take (a menu item, a key, a script line, an F3 search result, the Outliner's context
// menu) is one entry with its id, label, description, category, poll and exec. The menus, the
// keymap (keymap.h), the script runner (script.h), the F1 help and F3 all read this table, so
// an action cannot work one way from the menu and another from a key or a script.
//
// An operator runs with no arguments as the menu and its key run it (on the selected joint,
// through a dialog where it asks for a file), or with the words a script gives it.
#pragma once

#include "app/gui/app_state.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

using OperatorArgs = std::vector<std::string>;

// What follows an operator's id in a script: how many words, and what each must be: w a word,
// i a whole number, d a number. Past the types string, further words are words.
// `or_none`: no words at all is also accepted (as the menu runs it).
struct ArgSyntax {
  int min_args = 0, max_args = 0;
  const char* types = "";
  bool or_none = false;
};

// One item of an operator's submenu, or of the items it puts in its menu itself: what it
// shows, the arguments it runs with, and whether it shows a check mark.
struct OperatorChoice {
  std::string label;
  OperatorArgs args;
  bool checked = false;
};

struct Operator {
  const char* id;           // what a script writes and the keymap names: "insert-key"
  const char* label;        // the menu's item, F3's result: "Insert key"
  const char* description;  // the F1 help's line and the menu item's tooltip
  const char* category;     // the menu it sits in: File, Edit, Pose, Rig, Timeline, View, Help
  const char* syntax;       // the script's words after the id: "[JOINT|all]"
  ArgSyntax args = {};
  // Why it cannot run now, or nothing. A menu shows the item disabled with this as its
  // tooltip; a key or a script that asks anyway is refused with it.
  std::optional<std::string> (*poll)(const AppState&) = nullptr;
  // Runs it; returns why it was refused (what the app logged), empty when it ran.
  std::string (*exec)(AppState&, const OperatorArgs&) = nullptr;
  // The menu layout: shown in its category's menu (after a separator), a toggle's check mark,
  // a label that changes ("Undo Rename joint", "Pause"), and items of its own: a submenu
  // (Parent to, Open Recent) or, with `inline_choices`, items in the menu itself (the
  // overlays).
  bool in_menu = true;
  bool separator_before = false;
  bool (*checked)(const AppState&) = nullptr;
  std::string (*menu_label)(const AppState&) = nullptr;
  std::vector<OperatorChoice> (*choices)(const AppState&) = nullptr;
  bool inline_choices = false;
  std::string (*menu_note)(const AppState&) = nullptr;  // a greyed line closing its submenu
  // Without arguments it acts on the selected joint, so it needs one (poll_operator says so).
  bool on_selected_joint = false;
  // Checked when a script is read, before anything runs: "" or what is wrong with the words.
  std::string (*check_args)(const OperatorArgs&) = nullptr;
  std::vector<const char*> aliases = {};  // other ids a script may write: `key`
};

// Every operator, in the menus' order.
const std::vector<Operator>& operators();
// By id or alias; null when there is none.
const Operator* find_operator(std::string_view id);

// Why `op` cannot run with `args` now, or nothing: its poll, then (without arguments) the
// selected joint it acts on.
std::optional<std::string> poll_operator(const Operator& op, const AppState& state,
                                         const OperatorArgs& args = {});
// Runs `op` if poll_operator lets it; returns why not, or why it was refused, empty when it
// ran. A refusal is logged (a menu, a key and a script all say the same).
std::string run_operator(AppState& state, const Operator& op, const OperatorArgs& args = {});
// The same by id; an unknown id is an internal error (the tables name only operators).
std::string run_operator(AppState& state, std::string_view id, const OperatorArgs& args = {});

// Whether `word` is a whole number (`whole`) or any finite number, as a script's argument.
bool is_number(const std::string& word, bool whole);

// "'rotate' takes 4 argument(s), got 3", or empty: the words against the operator's syntax
// and its own checks.
std::string check_operator_args(const Operator& op, const OperatorArgs& args);
std::string check_syntax(const std::string& what, const ArgSyntax& syntax,
                         const OperatorArgs& args);

// The menus' categories in the menu bar's order: File Edit Pose Rig Timeline View Help.
const std::vector<std::string>& operator_categories();

// F3: the operators whose id, label or description holds every word of `query` (any case),
// best first (label matches before description matches); those that need words from a script
// are left out, as F3 runs an operator as its menu item does.
std::vector<const Operator*> search_operators(std::string_view query);

}  // namespace a3d
