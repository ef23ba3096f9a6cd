// The window's commands on AppState, without a window: what the panels and menus call.
#include "app/gui/application.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <chrono>
#include <thread>

namespace a3d {
namespace {

bool log_contains(const AppState& state, const std::string& words) {
  for (const LogEntry& entry : state.log.entries()) {
    if (entry.text.find(words) != std::string::npos) return true;
  }
  return false;
}

void wait_for_rig(AppState& state) {
  while (rig_running(state)) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  collect_finished_rig(state);
}

// A fresh application state whose settings go to a scratch folder.
struct FreshApp {
  test::ScratchDir dir;
  AppState state;
  FreshApp() { state.settings_file = dir / "settings.json"; }
};

}  // namespace

TEST_CASE_FIXTURE(
    FreshApp,
    "opening a file that cannot be read keeps the open model and says why, in the log and a "
    "popup") {
  REQUIRE(open_mesh(state, test::shared_mesh("elephant.off")));
  const int revision = state.document_revision;
  CHECK_FALSE(open_mesh(state, test::shared_dir() / "badinput" / "invalid.off"));
  REQUIRE(state.document.has_value());
  CHECK(state.document->mesh.file.filename() == "elephant.off");
  CHECK(state.document_revision == revision);
  REQUIRE(state.error_popup.has_value());
  CHECK(state.error_popup->find("invalid.off:6:") != std::string::npos);
  CHECK(state.error_popup->find("stays open") != std::string::npos);
  CHECK(log_contains(state, "invalid.off:6:"));
}

TEST_CASE_FIXTURE(
    FreshApp, "an opened file goes to the top of the recent files, saved in the settings file") {
  state.settings_file = dir / "config" / "settings.json";
  REQUIRE(open_mesh(state, test::shared_mesh("eight.off")));
  REQUIRE(open_mesh(state, test::shared_mesh("knot.off")));
  std::string problem;
  const RecentFiles saved = RecentFiles::load(state.settings_file, &problem);
  CHECK(problem.empty());
  REQUIRE(saved.files().size() == 2);
  CHECK(saved.files()[0].filename() == "knot.off");
}

TEST_CASE_FIXTURE(FreshApp,
                  "a rig runs in the background and is installed with the parameters it used") {
  REQUIRE(open_mesh(state, test::shared_mesh("femur.off")));
  state.rig_params.resolution = 64;
  start_rig(state);
  state.rig_params.resolution = 96;  // edited while it runs: the result keeps what it used
  wait_for_rig(state);
  REQUIRE(state.document->rig.has_value());
  CHECK(state.document->rig_params.resolution == 64);
  CHECK_FALSE(state.document->rig->skeleton.joints.empty());
  CHECK(log_contains(state, "joints"));
}

TEST_CASE_FIXTURE(
    FreshApp,
    "a rig that finishes after another model was opened is dropped, not put on the wrong mesh") {
  REQUIRE(open_mesh(state, test::shared_mesh("armadillo.off")));
  start_rig(state);
  REQUIRE(open_mesh(state, test::shared_mesh("eight.off")));
  wait_for_rig(state);
  CHECK_FALSE(state.document->rig.has_value());
  CHECK(log_contains(state, "no longer open"));
}

TEST_CASE_FIXTURE(FreshApp, "a cancelled rig leaves the previous skeleton in place") {
  REQUIRE(open_mesh(state, test::shared_mesh("hand.off")));
  state.rig_params.resolution = 48;
  start_rig(state);
  wait_for_rig(state);
  REQUIRE(state.document->rig.has_value());
  const std::size_t joints = state.document->rig->skeleton.joints.size();
  state.rig_params.resolution = 256;
  start_rig(state);
  cancel_rig(state);
  wait_for_rig(state);
  CHECK(state.document->rig->skeleton.joints.size() == joints);
  CHECK(state.document->rig_params.resolution == 48);
  CHECK(log_contains(state, "cancelled"));
}

}  // namespace a3d
