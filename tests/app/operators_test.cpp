// The operator table: every action a user can take is one operator that the menus, the keys,
// the scripts and F3 all run, refused for the same reason wherever it is asked for. No window.
#include "app/gui/operators.h"

#include "app/document/project.h"
#include "app/gui/application.h"
#include "app/gui/keymap.h"
#include "app/gui/script.h"
#include "app/gui/shortcuts.h"

#include "tests/test_support.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <string>

namespace a3d {
namespace {

std::filesystem::path sample_asset(const std::string& name) {
  return test::source_dir() / "assets" / name;
}

// The bundled elephant with its rig (no clip), settings in a scratch folder.
struct RiggedElephant {
  test::ScratchDir dir;
  AppState state;
  RiggedElephant() {
    state.settings_file = dir / "settings.json";
    REQUIRE(open_mesh(state, sample_asset("elephant.off")));
    REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  }
  const Skeleton& skeleton() const { return state.document->rig->skeleton; }
  // A joint with a parent and a child: one a user would delete or split.
  std::string inner_joint() const {
    const std::vector<int> children = skeleton().child_counts();
    for (int j = 1; j < int(skeleton().joints.size()); ++j)
      if (children[std::size_t(j)] == 1 && skeleton().joints[std::size_t(j)].parent >= 0)
        return skeleton().joints[std::size_t(j)].name;
    FAIL("no inner joint");
    return {};
  }
  int joints() const { return int(skeleton().joints.size()); }
};

const Operator& op(const char* id) {
  const Operator* found = find_operator(id);
  REQUIRE(found);
  return *found;
}

TEST_CASE("ids and aliases name one operator each, and each says what it does") {
  std::set<std::string> names;
  for (const Operator& o : operators()) {
    INFO(o.id);
    CHECK(names.insert(o.id).second);
    for (const char* alias : o.aliases) CHECK(names.insert(alias).second);
    CHECK(std::string(o.label).size() > 0);
    CHECK(std::string(o.description).size() > 0);
    CHECK(bool(o.exec));
    const auto& categories = operator_categories();
    CHECK(std::find(categories.begin(), categories.end(), o.category) != categories.end());
  }
  // Scripts keep their old words for the renamed operators.
  CHECK(find_operator("key") == &op("insert-key"));
  CHECK(find_operator("rename") == &op("rename-joint"));
  CHECK(find_operator("rest") == &op("rest-pose"));
  CHECK(find_operator("fly") == nullptr);
}

TEST_CASE("every menu item is an operator that runs as the menu runs it") {
  // Each item of a menu runs with no words or with its choice's words: both are words a
  // script may write, so a script can do whatever a menu does.
  RiggedElephant app;
  app.state.selected_joint = 1;  // the items a selection offers (Parent to) too
  int items = 0;
  for (const Operator& o : operators()) {
    if (!o.in_menu) continue;
    INFO(o.id);
    if (!o.choices) {
      CHECK(check_operator_args(o, {}) == "");
      ++items;
      continue;
    }
    for (const OperatorChoice& choice : o.choices(app.state)) {
      INFO(choice.label);
      CHECK(check_operator_args(o, choice.args) == "");
      ++items;
    }
  }
  CHECK(items > 40);
  // What the issue asked scripts to do that they could not: save a project, record a video,
  // split a bone and reparent.
  for (const char* id : {"save", "save-as", "record", "split-bone", "reparent", "export-gltf"})
    CHECK(find_operator(id) != nullptr);
  // The View menu's overlays are kOverlays, each an item.
  const std::vector<OperatorChoice> overlays = op("overlay").choices(app.state);
  REQUIRE(overlays.size() == std::size(kOverlays));
  for (std::size_t i = 0; i < overlays.size(); ++i) {
    CHECK(overlays[i].label == overlay_label(kOverlays[i]));
    CHECK(overlays[i].args == OperatorArgs{overlay_name(kOverlays[i])});
  }
}

TEST_CASE("poll says why an operator cannot run, and a refused operator changes nothing") {
  AppState empty;
  const std::optional<std::string> no_model = poll_operator(op("save"), empty);
  REQUIRE(no_model);
  CHECK(no_model->find("Open a model") != std::string::npos);
  CHECK(poll_operator(op("insert-key"), empty) == no_model);
  test::ScratchDir dir;
  AppState unrigged;
  unrigged.settings_file = dir / "settings.json";
  REQUIRE(open_mesh(unrigged, sample_asset("elephant.off")));
  const std::optional<std::string> no_rig = poll_operator(op("insert-key"), unrigged);
  REQUIRE(no_rig);
  CHECK(no_rig->find("rig the model first") != std::string::npos);
  CHECK_FALSE(poll_operator(op("rig"), unrigged));
  CHECK(poll_operator(op("undo"), empty) == std::optional<std::string>("Nothing to undo"));
  CHECK_FALSE(poll_operator(op("frame-all"), empty));

  RiggedElephant app;
  // Without a selection the menu's Insert key cannot run; the script's `insert-key all` can.
  const std::optional<std::string> no_joint = poll_operator(op("insert-key"), app.state);
  REQUIRE(no_joint);
  CHECK(no_joint->find("Select a joint") != std::string::npos);
  CHECK_FALSE(poll_operator(op("insert-key"), app.state, {"all"}));
  CHECK_FALSE(poll_operator(op("insert-key"), app.state, {app.inner_joint()}));
  // Play needs a clip.
  const std::optional<std::string> no_clip = poll_operator(op("play-pause"), app.state);
  REQUIRE(no_clip);
  CHECK(no_clip->find("no clip") != std::string::npos);
  // A refusal is what the caller gets back and what the log says.
  CHECK(run_operator(app.state, "play-pause") == *no_clip);
  CHECK(app.state.log.entries().back().text.find(*no_clip) != std::string::npos);
}

TEST_CASE("delete-joint runs only in the rest pose, whoever asks") {
  RiggedElephant app;
  const std::string joint = app.inner_joint();
  const int before = app.joints();
  REQUIRE(select_joint_by_name(app.state, joint));

  // The menu (and the Properties' Delete button) asks poll, which says why not.
  const std::optional<std::string> reason = poll_operator(op("delete-joint"), app.state);
  REQUIRE(reason);
  CHECK(reason->find("rest pose") != std::string::npos);
  // The X key.
  const KeyBinding* x = find_binding(GLFW_KEY_X, kNoModifier, KeyContext::kWindow);
  REQUIRE(x);
  run_binding(app.state, *x);
  CHECK(app.joints() == before);
  // A script naming the joint.
  const std::filesystem::path script = app.dir / "delete.txt";
  test::write_text(script, "delete-joint " + joint + "\n");
  ScriptRunner runner(read_script(script));
  const ScriptAction refused = runner.step(app.state);
  CHECK(refused.kind == ScriptAction::Kind::kFailed);
  CHECK(refused.message.find("delete.txt:1: ") != std::string::npos);
  CHECK(refused.message.find("rest pose") != std::string::npos);
  CHECK(app.joints() == before);

  // In the rest pose each of them deletes.
  CHECK(run_operator(app.state, "rest-pose", {"on"}) == "");
  run_binding(app.state, *x);
  CHECK(app.joints() == before - 1);
  CHECK(app.skeleton().find(joint) < 0);
  const std::string next = app.inner_joint();
  CHECK(run_operator(app.state, "delete-joint", {next}) == "");
  CHECK(app.joints() == before - 2);
}

TEST_CASE("toggling the rest pose bumps rig_revision from the key, the menu and a script") {
  RiggedElephant app;
  AppState& state = app.state;
  int revision = state.rig_revision;
  const KeyBinding* tab = find_binding(GLFW_KEY_TAB, kNoModifier, KeyContext::kWindow);
  REQUIRE(tab);
  run_binding(state, *tab);  // the key
  CHECK(state.edit_rest_pose);
  CHECK(state.rig_revision > revision);
  revision = state.rig_revision;
  run_operator(state, "rest-pose");  // the menu's item
  CHECK_FALSE(state.edit_rest_pose);
  CHECK(state.rig_revision > revision);
  revision = state.rig_revision;
  const std::filesystem::path script = app.dir / "rest.txt";
  test::write_text(script, "rest on\n");
  ScriptRunner runner(read_script(script));
  CHECK(runner.step(state).kind == ScriptAction::Kind::kQuit);
  CHECK(state.edit_rest_pose);
  CHECK(state.rig_revision > revision);
}

TEST_CASE("scripts key with `key` and `insert-key` alike, and split and reparent bones") {
  RiggedElephant app;
  const std::string joint = app.inner_joint();
  const std::filesystem::path script = app.dir / "keys.txt";
  test::write_text(script, "select " + joint + "\nkey\nframe 10\ninsert-key " + joint +
                               "\nexpect keys " + joint + " 2\nsplit-bone " + joint +
                               "\nreparent " + joint + " none\nexpect parent " + joint + " none\n");
  ScriptRunner runner(read_script(script));
  const ScriptAction action = runner.step(app.state);
  CHECK(action.message == "");
  CHECK(action.kind == ScriptAction::Kind::kQuit);
  CHECK(app.skeleton().find(joint + ".mid") >= 0);
  // Words a line cannot take are refused before anything runs, naming the file and line.
  try {
    parse_script("select x\nrest sideways\n", "bad.txt");
    FAIL("a bad line was accepted");
  } catch (const ScriptError& error) {
    CHECK(std::string(error.what()).find("bad.txt:2: 'rest-pose' takes on or off") !=
          std::string::npos);
  }
  CHECK_THROWS_AS(parse_script("save-as project.zip\n", "s.txt"), ScriptError);
  CHECK_THROWS_AS(parse_script("rename-joint only-one\n", "s.txt"), ScriptError);
  CHECK_NOTHROW(parse_script("rename-joint\nrecord out.avi\nsave-as out.a3dproj\n", "s.txt"));
}

TEST_CASE("a script saves a project as the File menu does") {
  RiggedElephant app;
  const std::filesystem::path package = app.dir / "elephant-ops.a3dproj";
  CHECK(run_operator(app.state, "save-as", {package.string()}) == "");
  CHECK(is_project_path(package));
  CHECK(std::filesystem::exists(package / "manifest.json"));
  CHECK(std::filesystem::equivalent(app.state.document->file.project, package));
  // Save now writes to it without asking.
  CHECK_FALSE(poll_operator(op("save"), app.state));
  CHECK(run_operator(app.state, "save") == "");
  CHECK_FALSE(app.state.project.save_as_open);
}

TEST_CASE("F3 finds operators by any word of their name, and not those needing a script's") {
  const std::vector<const Operator*> keys = search_operators("key");
  REQUIRE_FALSE(keys.empty());
  CHECK(std::string(keys.front()->id) == "insert-key");
  const std::vector<const Operator*> both = search_operators("DELETE joint");
  REQUIRE_FALSE(both.empty());
  CHECK(std::string(both.front()->id) == "delete-joint");
  // Described, not named: found after the named ones.
  const std::vector<const Operator*> video = search_operators("avi");
  REQUIRE_FALSE(video.empty());
  CHECK(std::string(video.front()->id) == "record");
  for (const Operator* found : search_operators(""))
    CHECK((found->args.min_args == 0 || found->args.or_none));
  CHECK(search_operators("no such words anywhere").empty());
}

}  // namespace
}  // namespace a3d
