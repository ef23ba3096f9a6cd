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

TEST_CASE_FIXTURE(FreshApp,
                  "a joint is selected by name once there is a rig; an unknown name is logged") {
  REQUIRE(open_mesh(state, test::shared_mesh("hand.off")));
  CHECK_FALSE(select_joint_by_name(state, "root"));
  CHECK(log_contains(state, "there is no skeleton"));
  state.rig_params.resolution = 48;
  start_rig(state);
  wait_for_rig(state);
  REQUIRE(state.document->rig.has_value());
  const Skeleton& skeleton = state.document->rig->skeleton;
  REQUIRE(skeleton.joints.size() >= 2);
  const std::string name = skeleton.joints[1].name;
  const int revision = state.rig_revision;
  CHECK(select_joint_by_name(state, name));
  CHECK(state.selected_joint == 1);
  CHECK(state.rig_revision > revision);
  CHECK_FALSE(select_joint_by_name(state, "no_such_joint"));
  CHECK(state.selected_joint == 1);
  CHECK(log_contains(state, "'no_such_joint'"));
}

TEST_CASE("the heat map gives each vertex its weight for the joint, corner copies included") {
  // A triangle on an edge that already has two faces is split off with copies of its corners
  // 0, 1 and 4, appended as halfedge vertices 5, 6 and 7.
  Document document;
  document.mesh.raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  document.mesh.raw.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  document.mesh.mesh = build_trimesh(document.mesh.raw, nullptr, &document.mesh.raw_vertex_of);
  REQUIRE(document.mesh.mesh.n_vertices() == 8);
  CHECK(joint_weight_scalars(document, 0).empty());  // no rig yet

  RigResult rig;
  rig.skeleton.joints = {{"root", -1, {}, 0.1}, {"elbow", 0, {}, 0.1}, {"hand", 1, {}, 0.1}};
  for (int v = 0; v < 5; ++v) {
    VertexInfluences influences;
    const float to_root = float(v) / 4.0f;
    influences.joint = {0, 1, -1, -1};
    influences.weight = {to_root, 1.0f - to_root, 0.0f, 0.0f};
    rig.weights.vertices.push_back(influences);
  }
  document.rig = rig;
  CHECK(joint_weight_scalars(document, 0) ==
        std::vector<float>{0.0f, 0.25f, 0.5f, 0.75f, 1.0f, 0.0f, 0.25f, 1.0f});
  CHECK(joint_weight_scalars(document, 1) ==
        std::vector<float>{1.0f, 0.75f, 0.5f, 0.25f, 0.0f, 1.0f, 0.75f, 0.0f});
  CHECK(joint_weight_scalars(document, 2) == std::vector<float>(8, 0.0f));  // moves nothing
  CHECK(joint_weight_scalars(document, -1).empty());
  CHECK(joint_weight_scalars(document, 3).empty());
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
