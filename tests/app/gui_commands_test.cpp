// The window's commands on AppState, without a window: what the panels and menus call.
#include "app/document/file_rig_import.h"
#include "app/document/gltf_export.h"
#include "app/document/project.h"
#include "app/gui/application.h"
#include "app/gui/project_commands.h"
#include "app/gui/script.h"
#include "app/gui/viewport_tools.h"
#include "engine/scene_import.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/skin_weights.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <chrono>
#include <glm/geometric.hpp>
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

void wait_for_weights(AppState& state) {
  while (weights_running(state)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    collect_finished_weights(state);
  }
}

// A fresh application state whose settings go to a scratch folder.
struct FreshApp {
  test::ScratchDir dir;
  AppState state;
  FreshApp() { state.settings_file = dir / "settings.json"; }
};

std::filesystem::path sample_asset(const std::string& name) {
  return test::source_dir() / "assets" / name;
}

// The bundled elephant with its rig and loop, as the window opens it.
struct SampleApp : FreshApp {
  SampleApp() {
    REQUIRE(open_mesh(state, sample_asset("elephant.off")));
    REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
    REQUIRE(load_animation(state, sample_asset("elephant.a3d")));
  }
  Animation& animation() { return *state.document->animation; }
};

}  // namespace

TEST_CASE_FIXTURE(FreshApp,
                  "a rig read from files becomes the document's rig, with no voxel skeletons") {
  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  const int revision = state.rig_revision;
  REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  REQUIRE(state.document->rig.has_value());
  const RigResult& rig = *state.document->rig;
  // As the files say, read on their own.
  const Skeleton file = read_skeleton(sample_asset("elephant.skel"));
  CHECK(rig.skeleton.joints.size() == file.joints.size());
  CHECK(rig.weights.vertices.size() == state.document->mesh.raw.positions.size());
  CHECK(rig.thinned.points.empty());
  CHECK(rig.pruned.points.empty());
  const std::vector<int> children = file.child_counts();
  CHECK(rig.weights_report.influences ==
        int(std::count_if(children.begin(), children.end(), [](int c) { return c > 0; })));
  CHECK(state.document->rig_file.filename() == "elephant.skel");
  CHECK(state.rig_revision > revision);
  CHECK_FALSE(state.error_popup.has_value());
  CHECK(joint_weight_scalars(*state.document, 0).size() == state.document->mesh.mesh.n_vertices());
}

TEST_CASE_FIXTURE(FreshApp,
                  "weights made for another mesh are refused, and the rig that was there stays") {
  REQUIRE(open_mesh(state, test::test_mesh("eight.off")));
  CHECK_FALSE(
      load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  CHECK_FALSE(state.document->rig.has_value());
  REQUIRE(state.error_popup.has_value());
  CHECK(state.error_popup->find("elephant.weights does not fit") != std::string::npos);
  CHECK(state.error_popup->find("eight.off") != std::string::npos);
  CHECK(log_contains(state, "does not fit"));
}

TEST_CASE_FIXTURE(FreshApp, "an animation needs a rig to play on") {
  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  CHECK_FALSE(load_animation(state, sample_asset("elephant.a3d")));
  CHECK_FALSE(state.document->animation.has_value());
  REQUIRE(state.error_popup.has_value());
  CHECK(state.error_popup->find("no skeleton") != std::string::npos);
}

TEST_CASE_FIXTURE(SampleApp, "a loaded clip plays from its first frame and poses the mesh") {
  CHECK(animation().playing);
  CHECK(animation().loop);
  CHECK(animation().frame == 1.0);
  CHECK(animation().method == SkinningMethod::kLinear);
  const std::vector<glm::vec3>& rest = state.document->mesh.raw.positions;
  REQUIRE(animation().posed_positions.size() == rest.size());
  CHECK(animation().posed_joints.size() == state.document->rig->skeleton.joints.size());
  CHECK(animation().posed_positions != rest);  // frame 1 is already a bend
  CHECK(log_contains(state, "6 tracks"));
  const int revision = animation().pose_revision;
  set_skinning_method(state, SkinningMethod::kDualQuaternion);
  CHECK(animation().pose_revision > revision);
  CHECK(animation().method == SkinningMethod::kDualQuaternion);
}

TEST_CASE_FIXTURE(SampleApp, "a clip with joints the skeleton lacks plays the rest and warns") {
  const std::string text =
      "Animate3D2 1 keyframes\nframe_rate 24\nrange 1 10\nextrapolation hold\njoints 2\n"
      "joint 0 root\njoint 1 tail_tip\n"
      "1 0 0 0 0 1 0 0 0 1 1 1 linear\n1 1 0 0 0 1 0 0 0 1 1 1 linear\nend\n";
  test::write_text(dir / "tail.a3d", text);
  REQUIRE(load_animation(state, dir / "tail.a3d"));
  CHECK(log_contains(state, "no joint 'tail_tip'"));
  CHECK(animation().method == SkinningMethod::kLinear);
}

TEST_CASE_FIXTURE(SampleApp,
                  "a clip that cannot be read names its line and keeps the one playing") {
  test::write_text(dir / "bad.a3d",
                   "Animate3D2 1 keyframes\nframe_rate 24\nrange 1 10\nextrapolation sideways\n");
  CHECK_FALSE(load_animation(state, dir / "bad.a3d"));
  REQUIRE(state.error_popup.has_value());
  CHECK(state.error_popup->find("bad.a3d:4:") != std::string::npos);
  CHECK(log_contains(state, "bad.a3d:4:"));
  CHECK(animation().file.filename() == "elephant.a3d");
}

TEST_CASE_FIXTURE(SampleApp,
                  "playing moves by wall time at the frame rate and wraps when looping") {
  advance_playback(state, 0.5);  // 12 frames at 24 fps
  CHECK(animation().frame == doctest::Approx(13.0));
  const std::vector<glm::vec3> at_13 = animation().posed_positions;
  // Frames 1-48 cycle with a period of 48: 2 s later is the same frame again.
  advance_playback(state, 2.0);
  CHECK(animation().frame == doctest::Approx(13.0));
  CHECK(animation().playing);
  advance_playback(state, 1.5);  // 13 + 36 = 49, one past the end: the first frame
  CHECK(animation().frame == doctest::Approx(1.0));
  set_playing(state, false);
  advance_playback(state, 1.0);
  CHECK(animation().frame == doctest::Approx(1.0));
  set_playback_frame(state, 13.0);
  CHECK(animation().posed_positions == at_13);
}

TEST_CASE_FIXTURE(SampleApp, "without looping, playing stops at the last frame; play starts over") {
  animation().loop = false;
  advance_playback(state, 1.9);
  CHECK(animation().frame == doctest::Approx(1.0 + 1.9 * 24.0));
  advance_playback(state, 1.0);
  CHECK(animation().frame == 48.0);
  CHECK_FALSE(animation().playing);
  set_playing(state, true);
  CHECK(animation().frame == 1.0);
  CHECK(animation().playing);
}

TEST_CASE_FIXTURE(SampleApp, "frames step by one and jump between the selected joint's keys") {
  set_playback_frame(state, 12.4);
  step_playback_frame(state, 1);
  CHECK_FALSE(animation().playing);
  CHECK(animation().frame == 13.0);
  step_playback_frame(state, -1);
  CHECK(animation().frame == 12.0);
  set_playback_frame(state, 1.0);
  step_playback_frame(state, -1);
  CHECK(animation().frame == 1.0);  // clamped to the range
  set_playback_frame(state, 200.0);
  CHECK(animation().frame == 48.0);

  // Every track's keys without a selection; the root's only with it selected.
  CHECK(animation_key_frames(*state.document, -1) ==
        std::vector<int>{1, 7, 13, 19, 25, 31, 37, 43});
  REQUIRE(select_joint_by_name(state, "root"));
  const std::vector<int> root_keys = animation_key_frames(*state.document, state.selected_joint);
  REQUIRE(root_keys.size() >= 2);
  set_playback_frame(state, 1.0);
  CHECK(jump_to_key(state, 1));
  CHECK(animation().frame == double(root_keys[1]));
  CHECK(jump_to_key(state, -1));
  CHECK(animation().frame == double(root_keys[0]));
  CHECK_FALSE(jump_to_key(state, -1));
}

TEST_CASE_FIXTURE(SampleApp, "a rig made by the pipeline takes over the playing clip") {
  state.rig_params.resolution = 48;
  start_rig(state);
  wait_for_rig(state);
  REQUIRE(state.document->rig.has_value());
  CHECK(state.document->rig_file.empty());
  REQUIRE(state.document->animation.has_value());
  CHECK(animation().bound.joint_count == state.document->rig->skeleton.joints.size());
  CHECK(animation().posed_joints.size() == state.document->rig->skeleton.joints.size());
}

TEST_CASE_FIXTURE(
    FreshApp,
    "opening a file that cannot be read keeps the open model and says why, in the log and a "
    "popup") {
  REQUIRE(open_mesh(state, test::test_mesh("elephant.off")));
  const int revision = state.document_revision;
  CHECK_FALSE(open_mesh(state, test::test_data_dir() / "badinput" / "invalid.off"));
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
  REQUIRE(open_mesh(state, test::test_mesh("eight.off")));
  REQUIRE(open_mesh(state, test::test_mesh("knot.off")));
  std::string problem;
  const RecentFiles saved = RecentFiles::load(state.settings_file, &problem);
  CHECK(problem.empty());
  REQUIRE(saved.files().size() == 2);
  CHECK(saved.files()[0].filename() == "knot.off");
}

TEST_CASE_FIXTURE(FreshApp,
                  "a rig runs in the background and is installed with the parameters it used") {
  REQUIRE(open_mesh(state, test::test_mesh("femur.off")));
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
  REQUIRE(open_mesh(state, test::test_mesh("armadillo.off")));
  start_rig(state);
  REQUIRE(open_mesh(state, test::test_mesh("eight.off")));
  wait_for_rig(state);
  CHECK_FALSE(state.document->rig.has_value());
  CHECK(log_contains(state, "no longer open"));
}

TEST_CASE_FIXTURE(FreshApp,
                  "a joint is selected by name once there is a rig; an unknown name is logged") {
  REQUIRE(open_mesh(state, test::test_mesh("hand.off")));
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
  REQUIRE(open_mesh(state, test::test_mesh("hand.off")));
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

// --- Editing: keys, poses, rig fixes and the one history -------------------------------------

namespace {

// The elephant rigged from its files with no clip: what a user has after rigging, posing next.
struct RiggedApp : FreshApp {
  RiggedApp() {
    REQUIRE(open_mesh(state, sample_asset("elephant.off")));
    REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  }
  const Skeleton& skeleton() const { return state.document->rig->skeleton; }
  int joint(const std::string& name) const { return skeleton().find(name); }
  // Joints found by the skeleton's shape, not by the names the pipeline happens to give:
  // the joint that moves the lowest limb tip (a foot's, from its knee or ankle),
  int knee() const {
    const std::vector<int> children = skeleton().child_counts();
    int lowest = -1;
    for (int j = 0; j < int(skeleton().joints.size()); ++j)
      if (children[std::size_t(j)] == 0 && skeleton().joints[std::size_t(j)].parent >= 0 &&
          (lowest < 0 || skeleton().joints[std::size_t(j)].position.y <
                             skeleton().joints[std::size_t(lowest)].position.y))
        lowest = j;
    REQUIRE(lowest >= 0);
    return skeleton().joints[std::size_t(lowest)].parent;
  }
  // a joint other than the root that branches (two children or more),
  int branching() const {
    const std::vector<int> children = skeleton().child_counts();
    for (int j = 1; j < int(skeleton().joints.size()); ++j)
      if (children[std::size_t(j)] >= 2) return j;
    FAIL("no branching joint below the root");
    return -1;
  }
  // and a limb tip below `joint`.
  int tip_below(int joint) const {
    const std::vector<int> children = skeleton().child_counts();
    for (int j = joint + 1; j < int(skeleton().joints.size()); ++j) {
      if (children[std::size_t(j)] != 0) continue;
      for (int a = j; a >= 0; a = skeleton().joints[std::size_t(a)].parent)
        if (a == joint) return j;
    }
    FAIL("no tip below the joint");
    return -1;
  }
};

}  // namespace

TEST_CASE_FIXTURE(RiggedApp,
                  "the first key on a rig without a clip makes one; keys follow the pose") {
  const int knee = this->knee();
  const std::string knee_name = skeleton().joints[std::size_t(knee)].name;
  REQUIRE(knee >= 0);
  CHECK_FALSE(state.document->animation.has_value());
  REQUIRE(set_joint_rotation_degrees(state, knee, {0, 0, 45}));
  REQUIRE(state.document->animation.has_value());
  const Clip& clip = *state.document->animation->clip;
  CHECK(clip.frame_rate == 24.0);
  CHECK(clip.first_frame == 1);
  CHECK(clip.last_frame == 48);
  CHECK(clip.extrapolation == Extrapolation::kHold);
  CHECK(clip.key_count() == 0);  // posed, not keyed
  CHECK(joint_rotation_degrees(state, knee).z == doctest::Approx(45.0));
  const std::vector<glm::vec3> bent = state.document->animation->posed_positions;
  CHECK(bent != state.document->mesh.raw.positions);

  REQUIRE(insert_key(state, knee));
  CHECK(clip.find_track(knee_name)->keys.size() == 1);
  CHECK(state.document->animation->pose_edits.empty());  // the clip gives the pose now
  CHECK(state.document->animation->posed_positions == bent);
  set_playback_frame(state, 24);
  REQUIRE(set_joint_rotation_degrees(state, knee, {0, 0, -30}));
  REQUIRE(insert_key(state, knee));
  CHECK(animation_key_frames(*state.document, knee) == std::vector<int>{1, 24});
  set_playback_frame(state, 12);
  const double between = joint_rotation_degrees(state, knee).z;
  CHECK(between < 45.0);
  CHECK(between > -30.0);
  CHECK(undo_label(state) == "Undo Insert key");
}

TEST_CASE_FIXTURE(RiggedApp,
                  "a pose edit not keyed is dropped when the frame changes; undo brings it") {
  const int knee = this->knee();
  REQUIRE(set_joint_rotation_degrees(state, knee, {30, 0, 0}));
  set_playback_frame(state, 5);
  CHECK(joint_rotation_degrees(state, knee).x == doctest::Approx(0.0));
  REQUIRE(undo(state));  // the rotation's undo goes back to it, at its frame
  REQUIRE(redo(state));
  CHECK(state.document->animation->frame == 1.0);
  CHECK(joint_rotation_degrees(state, knee).x == doctest::Approx(30.0));
  REQUIRE(undo(state));
  CHECK(joint_rotation_degrees(state, knee).x == doctest::Approx(0.0));
}

TEST_CASE_FIXTURE(RiggedApp,
                  "keys are deleted, moved, and frames inserted and removed, all undoable") {
  const int knee = this->knee();
  REQUIRE(insert_key(state, -1));  // every joint at frame 1
  CHECK(state.document->animation->clip->tracks.size() == skeleton().joints.size());
  set_playback_frame(state, 10);
  REQUIRE(set_joint_rotation_degrees(state, knee, {0, 20, 0}));
  REQUIRE(insert_key(state, knee));
  const Clip before = *state.document->animation->clip;
  REQUIRE(move_key(state, 10, 20, knee));
  CHECK(animation_key_frames(*state.document, knee) == std::vector<int>{1, 20});
  REQUIRE(insert_frames(state, 5, 3));
  CHECK(animation_key_frames(*state.document, knee) == std::vector<int>{1, 23});
  CHECK(state.document->animation->clip->last_frame == 51);
  REQUIRE(remove_frames(state, 2, 2));
  CHECK(animation_key_frames(*state.document, knee) == std::vector<int>{1, 21});
  set_playback_frame(state, 21);
  REQUIRE(delete_key(state, knee));
  CHECK(animation_key_frames(*state.document, knee) == std::vector<int>{1});
  CHECK_FALSE(delete_key(state, knee));  // none left there: refused, logged
  CHECK(log_contains(state, "no key at frame 21"));
  for (int i = 0; i < 4; ++i) REQUIRE(undo(state));
  const Clip& after = *state.document->animation->clip;
  CHECK(after.last_frame == before.last_frame);
  CHECK(after.key_count() == before.key_count());
  CHECK(animation_key_frames(*state.document, knee) == std::vector<int>{1, 10});
}

TEST_CASE_FIXTURE(SampleApp,
                  "renaming a joint renames the clip's track, so the animation follows") {
  // A joint the loop animates.
  const std::string name = animation().clip->tracks.front().joint;
  const int tail = state.document->rig->skeleton.find(name);
  REQUIRE(tail >= 0);
  set_playing(state, false);
  const std::vector<glm::vec3> posed = animation().posed_positions;
  REQUIRE(rename_joint(state, tail, "tail_tip"));
  CHECK(state.document->rig->skeleton.joints[std::size_t(tail)].name == "tail_tip");
  CHECK(animation().clip->find_track(name) == nullptr);
  CHECK(animation().clip->find_track("tail_tip") != nullptr);
  CHECK(animation().posed_positions == posed);  // still bound: the same pose
  CHECK(undo_label(state) == "Undo Rename " + name + " to tail_tip");
  CHECK_FALSE(rename_joint(state, tail, "root"));
  CHECK(log_contains(state, "already a joint named 'root'"));
  CHECK_FALSE(rename_joint(state, tail, "tail tip"));
  REQUIRE(undo(state));
  CHECK(state.document->rig->skeleton.joints[std::size_t(tail)].name == name);
  CHECK(animation().clip->find_track(name) != nullptr);
}

TEST_CASE_FIXTURE(RiggedApp,
                  "deleting a joint reattaches its children; undo restores the rig exactly") {
  const Skeleton original = skeleton();
  const SkinWeights weights = state.document->rig->weights;
  const int spine = branching();
  const std::string spine_name = original.joints[std::size_t(spine)].name;
  const int parent = original.joints[std::size_t(spine)].parent;
  std::vector<std::string> children;
  for (const Joint& j : original.joints)
    if (j.parent == spine) children.push_back(j.name);
  REQUIRE(children.size() >= 2);
  select_joint(state, spine);
  REQUIRE(delete_joint(state, spine));
  CHECK(skeleton().joints.size() == original.joints.size() - 1);
  CHECK(joint(spine_name) == -1);
  for (const std::string& child : children)
    CHECK(skeleton().joints[std::size_t(joint(child))].parent ==
          skeleton().find(original.joints[std::size_t(parent)].name));
  // Weights fit at once (carried over), and are computed again in the background.
  CHECK(check_skin_weights(state.document->rig->weights, skeleton(),
                           state.document->mesh.raw.positions.size())
            .empty());
  CHECK_FALSE(state.document->weights_exact);
  CHECK(weights_running(state));
  REQUIRE(undo(state));
  CHECK(skeleton().joints.size() == original.joints.size());
  for (std::size_t j = 0; j < original.joints.size(); ++j) {
    CHECK(skeleton().joints[j].name == original.joints[j].name);
    CHECK(skeleton().joints[j].parent == original.joints[j].parent);
    CHECK(skeleton().joints[j].position == original.joints[j].position);
  }
  CHECK(skeleton().cut_bones == original.cut_bones);
  CHECK(state.document->rig->weights.vertices.size() == weights.vertices.size());
  CHECK(state.document->weights_exact);
  CHECK(state.selected_joint == spine);
  wait_for_weights(state);
  // The weights computed for the deleted version stay with the redo, not the restored rig.
  for (std::size_t v = 0; v < weights.vertices.size(); v += 97)
    CHECK(state.document->rig->weights.vertices[v].joint == weights.vertices[v].joint);
}

TEST_CASE_FIXTURE(RiggedApp, "reparenting refuses a cycle and keeps the skeleton as it was") {
  const int spine = branching();
  const std::string below = skeleton().joints[std::size_t(tip_below(spine))].name;
  const std::string last_step = state.document->history.undo_name();  // the rig's install
  const std::size_t steps = state.document->history.size();
  CHECK_FALSE(reparent_joint(state, spine, joint(below)));
  CHECK(log_contains(state, "cycle"));
  CHECK(state.document->history.size() == steps);
  CHECK(state.document->history.undo_name() == last_step);
  REQUIRE(reparent_joint(state, joint(below), joint("root")));
  CHECK(skeleton().joints[std::size_t(joint(below))].parent == joint("root"));
  for (int j = 0; j < int(skeleton().joints.size()); ++j)
    CHECK(skeleton().joints[std::size_t(j)].parent < j);
}

TEST_CASE_FIXTURE(RiggedApp,
                  "a rig from files gets a solid and weights computed for a split bone") {
  const int knee = this->knee();
  const std::string mid = skeleton().joints[std::size_t(knee)].name + ".mid";
  REQUIRE(split_bone(state, knee));
  CHECK(skeleton().find(mid) == state.selected_joint);
  wait_for_weights(state);
  CHECK(state.document->weights_exact);
  CHECK_FALSE(state.document->rig->body.solid.inside.empty());
  CHECK(check_skin_weights(state.document->rig->weights, skeleton(),
                           state.document->mesh.raw.positions.size())
            .empty());
  // The new joint starts a bone of its own, and the weights give it some of the skin.
  CHECK_FALSE(joint_weight_scalars(*state.document, state.selected_joint).empty());
  float most = 0.0f;
  for (const float w : joint_weight_scalars(*state.document, state.selected_joint))
    most = std::max(most, w);
  CHECK(most > 0.2f);
  REQUIRE(move_joint(state, state.selected_joint, {0, 0, 0}));
  CHECK(undo_label(state) == "Undo Move " + mid);
  REQUIRE(undo(state));
  REQUIRE(undo(state));
  CHECK(skeleton().find(mid) == -1);
}

TEST_CASE("a joint is picked where it shows on screen, a bone selects the joint driving it") {
  ScreenProjector projector;  // identity: x, y in [-1, 1] map onto a 200 x 100 viewport
  projector.size = {200.0f, 100.0f};
  const std::vector<glm::vec3> joints = {{0, 0, 0}, {0.5f, 0, 0}, {0.5f, 0.5f, 0}};
  const std::vector<int> parents = {-1, 0, 1};
  CHECK(pick_joint(projector, joints, parents, {100, 50}) == 0);
  CHECK(pick_joint(projector, joints, parents, {152, 49}) == 1);
  CHECK(pick_joint(projector, joints, parents, {125, 51}) == 0);  // on the bone root - joint 1
  CHECK(pick_joint(projector, joints, parents, {150, 37}) == 1);  // on the bone 1 - 2
  CHECK(pick_joint(projector, joints, parents, {10, 10}) == -1);
  GizmoRings rings;
  rings.radius = 0.5f;
  // The Z ring lies in the screen's plane: a circle of 50 px across x.
  CHECK(rings.hit(projector, {150, 50}) != -1);
  CHECK(rings.hit(projector, {60, 20}) == -1);
}

TEST_CASE_FIXTURE(RiggedApp, "a script runs user actions through the commands and checks them") {
  const std::string k = skeleton().joints[std::size_t(knee())].name;
  test::write_text(dir / "ok.txt", "# comment\nselect " + k + "\nrotate " + k +
                                       " 0 0 30\nkey\nframe 12\n" + "rotate " + k +
                                       " 0 0 -20\nkey " + k + "\nexpect keys " + k + " 2\n" +
                                       "expect frame 12\nexpect selected " + k + "\nrename " + k +
                                       " tail\n" + "expect keys tail 2\nundo\nexpect keys " + k +
                                       " 2\nexpect undo Insert key\n");
  ScriptRunner runner(read_script(dir / "ok.txt"));
  const ScriptAction action = runner.step(state);
  CHECK(action.message == "");
  CHECK(action.kind == ScriptAction::Kind::kQuit);

  test::write_text(dir / "fails.txt", "select " + k + "\nexpect keys " + k + " 3\n");
  ScriptRunner failing(read_script(dir / "fails.txt"));
  const ScriptAction failed = failing.step(state);
  CHECK(failed.kind == ScriptAction::Kind::kFailed);
  CHECK(failed.message.find("fails.txt:2: expected 3 keys of '" + k + "', there are 2") !=
        std::string::npos);

  test::write_text(dir / "bad.txt", "select root\n\nfly away\n");
  try {
    read_script(dir / "bad.txt");
    FAIL("a bad line was accepted");
  } catch (const ScriptError& error) {
    CHECK(std::string(error.what()).find("bad.txt:3: unknown command 'fly'") != std::string::npos);
  }
  CHECK_THROWS_AS(parse_script("rotate root 1 2\n", "s.txt"), ScriptError);
  CHECK_THROWS_AS(parse_script("frame twelve\n", "s.txt"), ScriptError);
}

TEST_CASE_FIXTURE(FreshApp,
                  "the file's own rig plays its clip, and the artist skeleton follows it") {
  REQUIRE(open_mesh(state, test::assimp_model("FBX/animation_with_skeleton.fbx")));
  REQUIRE(use_file_rig(state));
  const Document& document = *state.document;
  REQUIRE(document.rig);
  CHECK(document.rig->skeleton.joints.size() == document.mesh.file_skeleton.size());
  REQUIRE(document.animation);
  CHECK(document.animation->playing);
  CHECK(log_contains(state, "the file's rig, 17 joints, 1 clips"));
  CHECK(log_contains(state, "Armature|ArmatureAction"));

  const std::vector<glm::dvec3>& rest = document.mesh.file_skeleton.positions;
  double moved = 0.0, apart = 0.0;
  for (int frame = 1; frame <= document.animation->clip->last_frame; ++frame) {
    set_playback_frame(state, double(frame));
    const std::vector<glm::dvec3> at = artist_joint_positions(state);
    REQUIRE(at.size() == rest.size());
    for (std::size_t j = 0; j < at.size(); ++j) {
      moved = std::max(moved, glm::length(at[j] - rest[j]));
      apart = std::max(apart, glm::length(at[j] - document.animation->posed_joints[j]));
    }
  }
  CHECK(moved > 0.02 * document.report.bbox.diagonal());
  CHECK(apart == 0.0);  // drawn where the rig's joints are posed
  // At rest (editing the rest pose) it stands where the file has it.
  state.edit_rest_pose = true;
  CHECK(artist_joint_positions(state) == rest);
}

TEST_CASE_FIXTURE(FreshApp, "a project's copy of a rigged file gives the file's rig too") {
  const std::filesystem::path package = dir / "soldier.a3dproj";
  save_project(package, project_from_mesh(test::assimp_model("X/Testwuson.X")));
  REQUIRE(open_project(state, package));
  REQUIRE(use_file_rig(state));
  CHECK(state.document->rig->skeleton.joints.size() == 46);
  REQUIRE(state.document->animation);
  // Every clip of the file joins the document's clips, and the first of them plays.
  REQUIRE(state.document->clips.size() == 3);
  CHECK(state.document->active_clip == 0);
  int moving = 0;  // Testwuson.X's clips: two runs and a one-frame pose
  for (const DocumentClip& clip : state.document->clips) moving += clip.clip->frame_count() > 1;
  CHECK(moving == 2);
  CHECK(state.document->animation->clip == state.document->clips[0].clip);
}

TEST_CASE_FIXTURE(FreshApp, "our own export opens with our rig and clip, unasked") {
  const std::filesystem::path fbx = test::assimp_model("FBX/animation_with_skeleton.fbx");
  MeshWarnings warnings;
  const ImportedScene scene = read_scene(fbx, warnings);
  const FileRig rig = read_file_rig(fbx, scene.skeleton, scene.mesh.positions.size());
  GltfExportInput input;
  input.mesh = &scene.mesh;
  input.skeleton = &rig.skeleton;
  input.weights = &rig.weights;
  input.clips.push_back({rig.clips[0].name, &rig.clips[0].clip});
  export_gltf(dir / "ours.glb", input);
  REQUIRE(open_mesh(state, dir / "ours.glb"));
  REQUIRE(state.document->rig);
  CHECK(state.document->rig->skeleton.joints.size() == rig.skeleton.joints.size());
  REQUIRE(state.document->animation);
  CHECK(state.document->animation->playing);
  CHECK(log_contains(state, "ours.glb was written by Animate3D"));
  // Another tool's file opens unrigged until asked.
  REQUIRE(open_mesh(state, fbx));
  CHECK_FALSE(state.document->rig);
}

TEST_CASE_FIXTURE(FreshApp, "a file without bones has no rig of its own to use") {
  REQUIRE(open_mesh(state, test::assimp_model("FBX/spider.fbx")));
  CHECK_FALSE(use_file_rig(state));
  REQUIRE(state.error_popup);
  CHECK(state.error_popup->find("spider.fbx: the file has no bones") != std::string::npos);
  CHECK_FALSE(state.document->rig);
}

}  // namespace a3d
