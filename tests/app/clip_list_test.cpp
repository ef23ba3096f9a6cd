// The document's named clips and motion import over them, on AppState without a window: what
// the Timeline's clip list and the Import Motion dialog call.
#include "app/gui/clip_list.h"
#include "animation/clip_io.h"
#include "app/document/project.h"
#include "app/gui/application.h"
#include "app/gui/motion_import.h"
#include "app/gui/project_commands.h"
#include "engine/file_io.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>

namespace a3d {
namespace {

std::filesystem::path sample_asset(const std::string& name) {
  return test::source_dir() / "assets" / name;
}

// Every number of the two clips the same, to the bit (== on doubles, not a tolerance).
bool same_bits(const Clip& a, const Clip& b) {
  if (a.frame_rate != b.frame_rate || a.first_frame != b.first_frame ||
      a.last_frame != b.last_frame || a.extrapolation != b.extrapolation ||
      a.tracks.size() != b.tracks.size())
    return false;
  for (std::size_t t = 0; t < a.tracks.size(); ++t) {
    const Track &ta = a.tracks[t], &tb = b.tracks[t];
    if (ta.joint != tb.joint || ta.keys.size() != tb.keys.size()) return false;
    for (std::size_t k = 0; k < ta.keys.size(); ++k) {
      const Key &ka = ta.keys[k], &kb = tb.keys[k];
      if (ka.frame != kb.frame || ka.interpolation != kb.interpolation ||
          ka.value.translation != kb.value.translation || ka.value.rotation != kb.value.rotation ||
          ka.value.scale != kb.value.scale)
        return false;
    }
  }
  return true;
}

// The bundled elephant rigged from its files, with its walk loaded and a key of our own on it.
struct KeyedApp {
  test::ScratchDir dir;
  AppState state;
  Clip keyed;  // the clip as the user keyed it
  KeyedApp() {
    state.settings_file = dir / "settings.json";
    REQUIRE(open_mesh(state, sample_asset("elephant.off")));
    REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
    REQUIRE(load_animation(state, sample_asset("elephant.a3d")));
    set_playing(state, false);
    set_playback_frame(state, 7);
    REQUIRE(set_joint_rotation_degrees(state, 1, {0.0, 25.0, 10.0}));
    REQUIRE(insert_key(state, 1));
    keyed = *state.document->animation->clip;
    REQUIRE(keyed.key_count() > 0);
  }
  Document& document() { return *state.document; }
  // The CMU walk onto the elephant: a biped onto a quadruped, applied once told to.
  void read_motion() {
    REQUIRE(open_motion_import(state, test::test_data_dir() / "motion" / "01_01.bvh"));
    if (!state.motion_import.plan_mismatch.empty()) force_motion_import(state);
    REQUIRE(state.motion_import.preview.has_value());
  }
};

}  // namespace

TEST_CASE_FIXTURE(KeyedApp, "applying a motion over a keyed clip asks first and changes nothing") {
  read_motion();
  const std::size_t steps = document().history.size();
  REQUIRE(apply_motion_import(state));
  CHECK(state.motion_import.asking);
  CHECK(state.motion_import.dialog_open);
  CHECK(document().clips.size() == 1);
  CHECK(same_bits(*document().animation->clip, keyed));
  CHECK(document().history.size() == steps);
  cancel_motion_choice(state);
  CHECK_FALSE(state.motion_import.asking);
  CHECK(same_bits(*document().animation->clip, keyed));
  CHECK(document().history.size() == steps);
}

TEST_CASE_FIXTURE(KeyedApp,
                  "replacing the clip with a motion is one step: undo brings the keys "
                  "back bit for bit") {
  read_motion();
  REQUIRE(apply_motion_import(state, MotionTarget::kReplace));
  CHECK_FALSE(state.motion_import.dialog_open);
  REQUIRE(document().clips.size() == 1);
  CHECK(document().clips[0].name == "elephant");  // the clip keeps its name, the keys are new
  CHECK(document().animation->clip->frame_count() == state.motion_import.motion->frame_count);
  CHECK_FALSE(same_bits(*document().animation->clip, keyed));
  CHECK(undo_label(state) == "Undo Replace clip elephant with 01_01.bvh");
  REQUIRE(undo(state));
  CHECK(same_bits(*document().animation->clip, keyed));
  CHECK(document().animation->clip == document().clips[0].clip);
  // The mesh poses from the restored keys: the joint keyed at frame 7 turns as it was keyed.
  set_playback_frame(state, 7);
  const glm::dvec3 degrees = joint_rotation_degrees(state, 1);
  CHECK(degrees.y == doctest::Approx(25.0).epsilon(1e-6));
  REQUIRE(redo(state));
  CHECK(document().animation->clip->frame_count() == state.motion_import.motion->frame_count);
}

TEST_CASE_FIXTURE(KeyedApp, "a motion added as a new clip leaves the keyed clip as it was") {
  read_motion();
  REQUIRE(apply_motion_import(state));
  REQUIRE(apply_motion_import(state, MotionTarget::kNewClip));
  REQUIRE(document().clips.size() == 2);
  CHECK(document().active_clip == 1);
  CHECK(document().clips[1].name == "01_01");
  CHECK(same_bits(*document().clips[0].clip, keyed));
  CHECK(document().animation->clip == document().clips[1].clip);
  CHECK(document().animation->playing);
  // A second import of the same file is named apart.
  read_motion();
  REQUIRE(apply_motion_import(state, MotionTarget::kNewClip));
  CHECK(document().clips[2].name == "01_01 2");
  REQUIRE(undo(state));
  REQUIRE(undo(state));
  REQUIRE(document().clips.size() == 1);
  CHECK(same_bits(*document().clips[0].clip, keyed));
}

TEST_CASE_FIXTURE(KeyedApp, "a motion onto a rig without a clip goes in without asking") {
  REQUIRE(undo(state));  // the key
  REQUIRE(undo(state));  // the pose
  REQUIRE(undo(state));  // the loaded clip
  REQUIRE(document().clips.empty());
  CHECK_FALSE(document().animation.has_value());
  read_motion();
  REQUIRE(apply_motion_import(state));
  CHECK_FALSE(state.motion_import.asking);
  REQUIRE(document().clips.size() == 1);
  CHECK(document().clips[0].name == "01_01");
}

TEST_CASE_FIXTURE(KeyedApp, "clips are switched, renamed, duplicated and deleted, each undoable") {
  REQUIRE(duplicate_clip(state, 0));
  REQUIRE(document().clips.size() == 2);
  CHECK(document().clips[1].name == "elephant copy");
  CHECK(document().active_clip == 1);
  CHECK(same_bits(*document().clips[1].clip, keyed));
  CHECK(document().clips[1].clip != document().clips[0].clip);  // a copy, not the same clip

  // A key on the copy changes the copy alone.
  set_playback_frame(state, 30);
  REQUIRE(set_joint_rotation_degrees(state, 2, {40.0, 0.0, 0.0}));
  REQUIRE(insert_key(state, 2));
  CHECK(same_bits(*document().clips[0].clip, keyed));
  const Clip copy_keyed = *document().clips[1].clip;
  CHECK_FALSE(same_bits(copy_keyed, keyed));

  REQUIRE(rename_clip(state, 1, "walk"));
  CHECK(document().clips[1].name == "walk");
  CHECK_FALSE(rename_clip(state, 1, "elephant"));  // taken
  CHECK_FALSE(rename_clip(state, 1, ""));
  CHECK(find_clip(document(), "walk") == 1);

  REQUIRE(switch_clip(state, 0));
  CHECK(document().animation->clip == document().clips[0].clip);
  REQUIRE(delete_clip(state, 1));
  REQUIRE(document().clips.size() == 1);
  CHECK(document().clips[0].name == "elephant");

  REQUIRE(undo(state));  // the delete
  REQUIRE(document().clips.size() == 2);
  CHECK(document().clips[1].name == "walk");
  CHECK(same_bits(*document().clips[1].clip, copy_keyed));
  REQUIRE(undo(state));  // the switch: the copy plays again
  CHECK(document().active_clip == 1);
  REQUIRE(undo(state));  // the rename
  CHECK(document().clips[1].name == "elephant copy");
  REQUIRE(undo(state));  // the key, on the copy
  REQUIRE(undo(state));  // the pose
  CHECK(same_bits(*document().clips[1].clip, keyed));
  REQUIRE(undo(state));  // the duplicate
  CHECK(document().clips.size() == 1);
  CHECK(same_bits(*document().clips[0].clip, keyed));
  CHECK(document().animation->clip == document().clips[0].clip);
}

TEST_CASE_FIXTURE(KeyedApp, "renaming a joint renames its track in every clip") {
  REQUIRE(duplicate_clip(state, 0));
  const std::string old = document().rig->skeleton.joints[1].name;
  REQUIRE(rename_joint(state, 1, "trunk_base"));
  for (const DocumentClip& clip : document().clips) {
    CHECK(clip.clip->find_track("trunk_base") != nullptr);
    CHECK(clip.clip->find_track(old) == nullptr);
  }
  REQUIRE(undo(state));
  for (const DocumentClip& clip : document().clips) CHECK(same_bits(*clip.clip, keyed));
}

TEST_CASE_FIXTURE(KeyedApp, "a project keeps every clip and its name, and opens with them all") {
  read_motion();
  REQUIRE(apply_motion_import(state, MotionTarget::kNewClip));
  REQUIRE(rename_clip(state, 1, "walk"));
  const Clip walk = *document().clips[1].clip;
  const std::filesystem::path package = dir / "two.a3dproj";
  REQUIRE(save_document_as(state, package));
  const LoadedProject loaded = load_project(package);
  REQUIRE(loaded.project.clips.size() == 2);
  CHECK(loaded.project.clips[0].name == "elephant");
  CHECK(loaded.project.clips[1].name == "walk");

  AppState other;
  other.settings_file = dir / "settings.json";
  REQUIRE(open_project(other, package));
  REQUIRE(other.document->clips.size() == 2);
  CHECK(other.document->clips[0].name == "elephant");
  CHECK(other.document->clips[1].name == "walk");
  CHECK(other.document->active_clip == 0);
  CHECK(same_bits(*other.document->clips[0].clip, keyed));
  CHECK(same_bits(*other.document->clips[1].clip, walk));
  CHECK_FALSE(other.document->history.can_undo());  // opening is not an edit
}

TEST_CASE("a package written with one clip before clips were named opens with that clip") {
  // The manifest as version 1 wrote it, one clip, and the files it names.
  test::ScratchDir dir;
  const std::filesystem::path package = dir / "old.a3dproj";
  std::filesystem::create_directories(package);
  std::filesystem::copy_file(sample_asset("elephant.off"), package / "mesh-0000000000000001.off");
  std::filesystem::copy_file(sample_asset("elephant.skel"), package / "skeleton-1.skel");
  std::filesystem::copy_file(sample_asset("elephant.weights"), package / "weights-1.weights");
  std::filesystem::copy_file(sample_asset("elephant.a3d"), package / "clip-1-0.a3d");
  write_file_atomically(package / "manifest.json", R"({
  "format": "animate3d_project",
  "version": 1,
  "generation": 1,
  "mesh": {"file": "mesh-0000000000000001.off", "name": "elephant.off"},
  "skeleton": "skeleton-1.skel",
  "weights": "weights-1.weights",
  "clips": [{"name": "elephant", "file": "clip-1-0.a3d"}]
}
)");
  AppState state;
  state.settings_file = dir / "settings.json";
  REQUIRE(open_project(state, package));
  REQUIRE(state.document->clips.size() == 1);
  CHECK(state.document->clips[0].name == "elephant");
  CHECK(state.document->active_clip == 0);
  REQUIRE(state.document->animation.has_value());
  CHECK(same_bits(*state.document->animation->clip, read_clip(sample_asset("elephant.a3d"))));
}

TEST_CASE("using a rig is one step: undo brings back the rig before, and the edits under it") {
  test::ScratchDir dir;
  AppState state;
  state.settings_file = dir / "settings.json";
  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  Document& document = *state.document;
  const std::string old = document.rig->skeleton.joints[1].name;
  REQUIRE(rename_joint(state, 1, "trunk_base"));
  // A second rig over the edited one, as Rig or File > Load rig would put it there.
  Skeleton other = document.rig->skeleton;
  SkinWeights weights = document.rig->weights;
  other.joints[2].name = "other_rig";
  REQUIRE(install_rig(state, other, weights, dir / "other.skel"));
  CHECK(undo_label(state) == "Undo Use the rig of other.skel");
  CHECK(document.rig->skeleton.joints[2].name == "other_rig");
  REQUIRE(undo(state));  // the rig before, as edited
  CHECK(document.rig->skeleton.joints[1].name == "trunk_base");
  CHECK(document.rig->skeleton.joints[2].name != "other_rig");
  CHECK(document.rig_file.filename() == "elephant.skel");
  REQUIRE(undo(state));  // the edit under it
  CHECK(document.rig->skeleton.joints[1].name == old);
  REQUIRE(undo(state));  // the first rig itself
  CHECK_FALSE(document.rig.has_value());
  REQUIRE(redo(state));
  REQUIRE(redo(state));
  REQUIRE(redo(state));
  CHECK(document.rig->skeleton.joints[2].name == "other_rig");
  CHECK(document.rig->skeleton.joints[1].name == "trunk_base");
}

TEST_CASE("View > Up Axis is saved with the document, so it is a step Undo takes back") {
  test::ScratchDir dir;
  AppState state;
  state.settings_file = dir / "settings.json";
  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  const UpAxis first = state.document->up_axis.axis;
  const UpAxis other = first == UpAxis::kY ? UpAxis::kZ : UpAxis::kY;
  set_up_axis(state, other);
  CHECK(state.camera.up_axis() == other);
  REQUIRE(undo(state));
  CHECK(state.document->up_axis.axis == first);
  CHECK(state.camera.up_axis() == first);  // the view follows
  REQUIRE(redo(state));
  CHECK(state.document->up_axis.axis == other);
  CHECK(state.document->up_axis.source == "user");
  CHECK(state.camera.up_axis() == other);
}

}  // namespace a3d
