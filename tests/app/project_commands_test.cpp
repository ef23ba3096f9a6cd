// The File menu's commands without a window: projects opened and saved, unsaved changes,
// the question before dropping them, autosave and recovery.
#include "app/gui/project_commands.h"
#include "app/gui/application.h"

#include "engine/file_io.h"
#include "skeleton/skeleton_io.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <chrono>
#include <thread>

namespace a3d {
namespace {

std::filesystem::path sample_asset(const std::string& name) {
  return test::source_dir() / "assets" / name;
}

bool log_contains(const AppState& state, const std::string& words) {
  for (const LogEntry& entry : state.log.entries())
    if (entry.text.find(words) != std::string::npos) return true;
  return false;
}

// An application state whose settings and recovery packages go to a scratch folder, with
// the bundled elephant, its rig and its loop open and unchanged.
struct ProjectApp {
  test::ScratchDir dir;
  AppState state;
  ProjectApp() {
    state.settings_file = dir / "settings.json";
    state.project.recovery_directory = dir / "recovery";
    state.project.never_ask = false;
    REQUIRE(open_mesh(state, sample_asset("elephant.off")));
    REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
    REQUIRE(load_animation(state, sample_asset("elephant.a3d")));
    mark_document_saved(state);
  }
  // A second window's state on the same settings and recovery folder.
  void share_folders(AppState& other) const {
    other.settings_file = state.settings_file;
    other.project.recovery_directory = state.project.recovery_directory;
  }
  void edit() {
    state.document->file.render.video.width = 640;  // the Record dialog's size, say
    update_fingerprint(state, std::chrono::steady_clock::now(), true);
  }
};

}  // namespace

TEST_CASE_FIXTURE(ProjectApp,
                  "a saved project opens again with its rig, clip, camera and settings") {
  const std::filesystem::path package = dir / "elephant.a3dproj";
  state.document->file.render.video.width = 320;
  state.document->file.render.draw_skeleton = true;
  CameraPose pose = state.camera.pose();
  pose.yaw = 1.25f;
  state.camera.set_pose(pose);
  REQUIRE(save_document_as(state, package));
  CHECK(state.document->file.project == std::filesystem::absolute(package));
  CHECK_FALSE(has_unsaved_changes(state));
  CHECK(state.recent_files.files().front().filename() == "elephant.a3dproj");

  AppState other;
  share_folders(other);
  REQUIRE(open_project(other, package));
  const Document& reopened = *other.document;
  CHECK(reopened.file.project.filename() == "elephant.a3dproj");
  CHECK(reopened.mesh.raw.positions.size() == state.document->mesh.raw.positions.size());
  CHECK(reopened.file.mesh_bytes == read_file(sample_asset("elephant.off")));
  REQUIRE(reopened.rig.has_value());
  CHECK(reopened.rig->skeleton.joints.size() == state.document->rig->skeleton.joints.size());
  CHECK(reopened.rig->weights.vertices.size() == reopened.mesh.raw.positions.size());
  REQUIRE(reopened.animation.has_value());
  CHECK(reopened.animation->clip->key_count() == state.document->animation->clip->key_count());
  CHECK(reopened.animation->file.stem() == "elephant");
  CHECK(reopened.file.render.video.width == 320);
  CHECK(reopened.file.render.draw_skeleton);
  CHECK(other.camera.pose().yaw == doctest::Approx(1.25f));
  CHECK_FALSE(other.frame_all_requested);
  CHECK_FALSE(other.project.problems_popup.has_value());
  CHECK_FALSE(other.error_popup.has_value());
  CHECK_FALSE(has_unsaved_changes(other));
  CHECK(window_title(other) == "Animate3D - elephant.a3dproj");
  CHECK(document_fingerprint(reopened) == document_fingerprint(*state.document));
  // The user's mesh is never written; the package holds its own copy.
  CHECK(read_file(sample_asset("elephant.off")) == reopened.file.mesh_bytes);
}

TEST_CASE_FIXTURE(ProjectApp, "a damaged package opens what it can and lists what is missing") {
  const std::filesystem::path package = dir / "damaged.a3dproj";
  REQUIRE(save_document_as(state, package));
  for (const auto& entry : std::filesystem::directory_iterator(package))
    if (entry.path().extension() == ".weights") std::filesystem::remove(entry.path());

  AppState other;
  share_folders(other);
  REQUIRE(open_project(other, package));
  CHECK(other.document.has_value());
  CHECK_FALSE(other.document->rig.has_value());
  REQUIRE(other.project.problems_popup.has_value());
  CHECK(other.project.problems_popup->find("damaged.a3dproj opened with problems") !=
        std::string::npos);
  CHECK(other.project.problems_popup->find("weights") != std::string::npos);
  CHECK(log_contains(other, "weights"));
  CHECK_FALSE(other.error_popup.has_value());
}

TEST_CASE_FIXTURE(ProjectApp, "a package with no mesh is refused and the open model stays") {
  const std::filesystem::path package = dir / "empty.a3dproj";
  std::filesystem::create_directories(package);
  CHECK_FALSE(open_project(state, package));
  REQUIRE(state.error_popup.has_value());
  CHECK(state.error_popup->find("empty.a3dproj") != std::string::npos);
  CHECK(state.document->mesh.file.filename() == "elephant.off");
}

TEST_CASE_FIXTURE(ProjectApp, "View > Up Axis is a change saved with the project") {
  CHECK(state.document->up_axis.axis == UpAxis::kY);  // the elephant stands on its feet on Y
  CHECK(state.document->up_axis.source == "shape");
  CHECK(state.camera.up_axis() == UpAxis::kY);
  set_up_axis(state, UpAxis::kZ);
  CHECK(state.camera.up_axis() == UpAxis::kZ);
  CHECK(state.document->up_axis.source == "user");
  CHECK(state.frame_all_requested);
  update_fingerprint(state, std::chrono::steady_clock::now(), true);
  CHECK(has_unsaved_changes(state));
  const std::filesystem::path package = dir / "turned.a3dproj";
  REQUIRE(save_document_as(state, package));
  CHECK_FALSE(has_unsaved_changes(state));
  const std::string mesh_before = read_file(sample_asset("elephant.off"));

  AppState other;
  share_folders(other);
  REQUIRE(open_project(other, package));
  CHECK(other.document->up_axis.axis == UpAxis::kZ);
  CHECK(other.document->up_axis.source == "project");
  CHECK(other.camera.up_axis() == UpAxis::kZ);
  CHECK_FALSE(has_unsaved_changes(other));
  // Only the view turned: the mesh's coordinates, in the package and on disk, are the file's.
  CHECK(other.document->mesh.raw.positions == state.document->mesh.raw.positions);
  CHECK(read_file(sample_asset("elephant.off")) == mesh_before);
  CHECK(other.document->file.mesh_bytes == mesh_before);
}

TEST_CASE("a scene file's own skeleton comes with the document, and its stated axis") {
  AppState state;
  REQUIRE(open_mesh(state, test::assimp_model("X/BCN_Epileptic.X")));
  CHECK(state.document->mesh.file_skeleton.size() > 20);
  CHECK(state.document->up_axis.source == "file");
  REQUIRE(open_mesh(state, test::test_mesh("man.off")));
  CHECK(state.document->mesh.file_skeleton.empty());
  CHECK(state.document->up_axis.axis == UpAxis::kZ);
  CHECK(state.camera.up_axis() == UpAxis::kZ);
}

TEST_CASE_FIXTURE(ProjectApp, "an edit marks the document unsaved and saving clears it") {
  CHECK_FALSE(has_unsaved_changes(state));
  CHECK(window_title(state) == "Animate3D - elephant.off");
  edit();
  CHECK(has_unsaved_changes(state));
  CHECK(window_title(state) == "Animate3D - elephant.off *");
  // The camera is not part of the document's changes.
  CameraPose pose = state.camera.pose();
  pose.distance *= 2.0f;
  state.camera.set_pose(pose);
  REQUIRE(save_document_as(state, dir / "edited.a3dproj"));
  CHECK_FALSE(has_unsaved_changes(state));
  CHECK(window_title(state) == "Animate3D - edited.a3dproj");
  // A clip loaded is added beside the others, replacing none: a change, and undone, none.
  const std::size_t clips = state.document->clips.size();
  REQUIRE(load_animation(state, sample_asset("elephant.a3d")));
  CHECK(state.document->clips.size() == clips + 1);
  update_fingerprint(state, std::chrono::steady_clock::now(), true);
  CHECK(has_unsaved_changes(state));
  REQUIRE(undo(state));
  CHECK(state.document->clips.size() == clips);
  update_fingerprint(state, std::chrono::steady_clock::now(), true);
  CHECK_FALSE(has_unsaved_changes(state));
  state.camera.set_pose(pose);
  REQUIRE(save_document(state));
  CHECK(log_contains(state, "Saved "));
}

TEST_CASE_FIXTURE(ProjectApp, "the fingerprint is recomputed at most once a second") {
  const auto start = std::chrono::steady_clock::now();
  update_fingerprint(state, start, true);
  state.document->file.render.video.height = 480;
  update_fingerprint(state, start + std::chrono::milliseconds(500));
  CHECK_FALSE(has_unsaved_changes(state));  // not looked at again yet
  update_fingerprint(state, start + std::chrono::milliseconds(1500));
  CHECK(has_unsaved_changes(state));
}

TEST_CASE_FIXTURE(ProjectApp, "dropping unsaved changes asks first: cancel keeps them") {
  edit();
  request_action(state, {PendingAction::Kind::kNew, {}});
  REQUIRE(state.project.unsaved_prompt.has_value());
  CHECK(state.document.has_value());
  answer_unsaved_prompt(state, 2);  // Cancel
  CHECK_FALSE(state.project.unsaved_prompt.has_value());
  CHECK(state.document.has_value());

  request_quit(state);
  REQUIRE(state.project.unsaved_prompt.has_value());
  CHECK_FALSE(state.quit_requested);
  answer_unsaved_prompt(state, 0);  // Save: no project yet, so Save As comes first
  CHECK(state.project.save_as_open);
  CHECK(state.project.save_as_path.ends_with("elephant.a3dproj"));
  CHECK(state.project.after_save_as.has_value());
  CHECK_FALSE(state.quit_requested);

  state.project.save_as_open = false;
  request_action(state, {PendingAction::Kind::kOpen, test::test_mesh("eight.off")});
  answer_unsaved_prompt(state, 1);  // Don't Save
  CHECK(state.document->mesh.file.filename() == "eight.off");
  CHECK_FALSE(has_unsaved_changes(state));
}

TEST_CASE_FIXTURE(ProjectApp, "saved work and scripts are not asked about") {
  request_action(state, {PendingAction::Kind::kNew, {}});
  CHECK_FALSE(state.project.unsaved_prompt.has_value());
  CHECK_FALSE(state.document.has_value());
  CHECK(window_title(state) == "Animate3D");

  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  // The rig came after the mesh: the document has changed since it was opened.
  update_fingerprint(state, std::chrono::steady_clock::now(), true);
  state.project.never_ask = true;  // a screenshot run
  edit();
  request_quit(state);
  CHECK(state.quit_requested);
}

TEST_CASE_FIXTURE(ProjectApp, "an autosave writes a recovery package that a clean exit removes") {
  edit();
  const auto now = std::chrono::steady_clock::now();
  state.project.autosave_seconds = 60.0;
  state.project.last_autosave = now;
  tick_project(state, now + std::chrono::seconds(30));
  CHECK(state.project.last_recovery.empty());  // not yet due
  tick_project(state, now + std::chrono::seconds(61));
  const std::filesystem::path package = dir / "recovery" / "elephant.a3dproj";
  CHECK(state.project.last_recovery == package);
  CHECK(std::filesystem::exists(package / "manifest.json"));
  CHECK(std::filesystem::exists(dir / "recovery" / "elephant.json"));
  CHECK(log_contains(state, "Autosaved to"));

  end_project_session(state, true);
  CHECK_FALSE(std::filesystem::exists(package));
  CHECK_FALSE(std::filesystem::exists(dir / "recovery" / "elephant.json"));
}

TEST_CASE_FIXTURE(ProjectApp, "nothing unsaved, no autosave; a save removes the recovery package") {
  const auto now = std::chrono::steady_clock::now();
  state.project.autosave_seconds = 1.0;
  tick_project(state, now + std::chrono::seconds(5));
  CHECK(state.project.last_recovery.empty());

  edit();
  REQUIRE(autosave_now(state));
  REQUIRE(std::filesystem::exists(state.project.last_recovery));
  REQUIRE(save_document_as(state, dir / "saved.a3dproj"));
  CHECK_FALSE(std::filesystem::exists(dir / "recovery" / "elephant.a3dproj"));
}

TEST_CASE_FIXTURE(ProjectApp, "a recovery package found at start is offered and recovers unsaved") {
  REQUIRE(save_document_as(state, dir / "work.a3dproj"));
  edit();
  REQUIRE(autosave_now(state));  // and then the app is killed: no clean exit

  AppState next;
  share_folders(next);
  find_recovery(next);
  REQUIRE(next.project.recovery_offer.has_value());
  const RecoveryOffer& offer = *next.project.recovery_offer;
  CHECK(offer.name == "work.a3dproj");
  CHECK(offer.original == std::filesystem::absolute(dir / "work.a3dproj"));
  CHECK_FALSE(offer.time.empty());

  REQUIRE(recover_offered(next));
  CHECK_FALSE(next.project.recovery_offer.has_value());
  REQUIRE(next.document.has_value());
  CHECK(next.document->file.project == std::filesystem::absolute(dir / "work.a3dproj"));
  CHECK(next.document->file.render.video.width == 640);
  CHECK(has_unsaved_changes(next));
  CHECK(window_title(next) == "Animate3D - work.a3dproj *");
  // The recovery package is not a recent file; the project it came from is.
  for (const auto& file : next.recent_files.files()) CHECK(file.parent_path() != dir / "recovery");

  // Saving writes the original project and removes the recovery.
  REQUIRE(save_document(next));
  CHECK_FALSE(std::filesystem::exists(dir / "recovery" / "work.a3dproj"));
  AppState third;
  share_folders(third);
  find_recovery(third);
  CHECK_FALSE(third.project.recovery_offer.has_value());
}

TEST_CASE_FIXTURE(ProjectApp, "a discarded recovery is gone") {
  edit();
  REQUIRE(autosave_now(state));
  AppState next;
  share_folders(next);
  find_recovery(next);
  REQUIRE(next.project.recovery_offer.has_value());
  CHECK(next.project.recovery_offer->name == "elephant.off");
  discard_offered_recovery(next);
  CHECK_FALSE(std::filesystem::exists(dir / "recovery" / "elephant.a3dproj"));
  CHECK_FALSE(std::filesystem::exists(dir / "recovery" / "elephant.json"));
}

TEST_CASE_FIXTURE(ProjectApp, "Save As refuses a name that is not a project's") {
  CHECK_FALSE(save_document_as(state, dir / "elephant.zip"));
  REQUIRE(state.error_popup.has_value());
  CHECK(state.error_popup->find(".a3dproj") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "elephant.zip"));
  CHECK(default_project_path(*state.document) ==
        std::filesystem::absolute(sample_asset("elephant.a3dproj")));
}

// How long the save and the fingerprint take is printed by bench_project, not asserted here.
TEST_CASE_FIXTURE(ProjectApp, "saving man.off with its rig completes and writes the whole rig") {
  REQUIRE(open_mesh(state, test::test_mesh("man.off")));
  state.rig_params.resolution = 64;
  start_rig(state);
  while (rig_running(state)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  collect_finished_rig(state);
  REQUIRE(state.document->rig.has_value());
  const std::filesystem::path package = dir / "man.a3dproj";
  REQUIRE(save_document_as(state, package));
  CHECK_FALSE(has_unsaved_changes(state));
  // The file is complete: opened again it has every vertex, joint and weight it was saved with.
  AppState other;
  share_folders(other);
  REQUIRE(open_project(other, package));
  const Document& reopened = *other.document;
  CHECK(reopened.mesh.raw.positions.size() == state.document->mesh.raw.positions.size());
  REQUIRE(reopened.rig.has_value());
  const Skeleton& saved = state.document->rig->skeleton;
  REQUIRE(reopened.rig->skeleton.joints.size() == saved.joints.size());
  for (std::size_t j = 0; j < saved.joints.size(); ++j) {
    CHECK(reopened.rig->skeleton.joints[j].name == saved.joints[j].name);
    CHECK(reopened.rig->skeleton.joints[j].parent == saved.joints[j].parent);
  }
  REQUIRE(reopened.rig->weights.vertices.size() == state.document->rig->weights.vertices.size());
  for (std::size_t v = 0; v < reopened.rig->weights.vertices.size(); ++v)
    REQUIRE(reopened.rig->weights.vertices[v].joint ==
            state.document->rig->weights.vertices[v].joint);
}

}  // namespace a3d

#include "app/document/skeleton_library_store.h"
#include "app/gui/library_panel.h"
#include "app/gui/preferences_dialog.h"
#include "skeleton/shape_descriptor.h"
#include "tests/postgres_server.h"

namespace a3d {

TEST_CASE_FIXTURE(ProjectApp, "Find similar ranks the library and Use rigs the mesh from a match") {
  state.library.library = (dir / "library.sqlite").string();
  {
    SkeletonLibraryStore store(state.library.library);
    const RawMesh& mesh = state.document->mesh.raw;
    const ShapeDescriptor descriptor = compute_shape_descriptor(mesh);
    store.add("elephant", "elephant.off", descriptor,
              normalize_skeleton(state.document->rig->skeleton, descriptor),
              int(mesh.positions.size()), int(mesh.triangles.size()));
  }
  state.document->rig.reset();
  auto wait = [&] {
    while (state.library.worker.running())
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    collect_library_task(state);
  };
  REQUIRE(start_library_match(state));
  wait();
  REQUIRE(state.library.plan.has_value());
  REQUIRE(state.library.plan->ranked.size() == 1);
  CHECK(state.library.plan->ranked[0].similarity > 0.99);
  CHECK(state.library.plan->action == LibraryAction::kReuse);

  REQUIRE(use_library_match(state, 0));
  wait();
  REQUIRE(state.document->rig.has_value());
  // The stored model is the sample itself: its skeleton comes back joint for joint.
  CHECK(state.document->rig->skeleton.joints.size() ==
        read_skeleton(sample_asset("elephant.skel")).joints.size());
  CHECK(state.document->rig->weights.vertices.size() == state.document->mesh.raw.positions.size());
  CHECK(log_contains(state, "Placed from the library"));
}

TEST_CASE_FIXTURE(ProjectApp, "Preferences point the window at a team library on PostgreSQL") {
  const std::string url = test::postgres_server().create_database();
  REQUIRE(apply_library_location(state, url));
  CHECK(state.preferences.message.find("0 models") != std::string::npos);
  CHECK(read_library_location(state.settings_file) == url);  // the command line's too
  // A second window starts with it.
  AppState other;
  share_folders(other);
  CHECK(read_library_location(other.settings_file) == url);

  REQUIRE(add_to_library(state));
  CHECK(log_contains(state, "to " + url));
  REQUIRE(start_library_match(state));
  while (state.library.worker.running()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  collect_library_task(state);
  REQUIRE(state.library.plan.has_value());
  REQUIRE(state.library.plan->ranked.size() == 1);
  CHECK(state.library.entries[0].name == "elephant");
  CHECK(state.library.plan->action == LibraryAction::kReuse);

  // A server that is not there: said so, and kept for when it is.
  const std::string down = "postgresql:///lib?host=" + dir.path().string() + "&user=postgres";
  CHECK_FALSE(apply_library_location(state, down));
  CHECK(state.preferences.failed);
  CHECK(state.preferences.message.find("cannot connect") != std::string::npos);
  CHECK(read_library_location(state.settings_file) == down);
  // Empty: back to the default file.
  apply_library_location(state, "");
  CHECK(read_library_location(state.settings_file).empty());
  CHECK(state.library.library.empty());
}

}  // namespace a3d
