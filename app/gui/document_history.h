// The document's one undo history: key edits (the clip's own ClipCommands), pose edits, rig
// edits (snapshots of skeleton, weights and the clips' tracks) and clip-list edits (snapshots
// of the named clips: added, imported, replaced, renamed, duplicated, deleted, switched), in
// the order they were made. Key edits act on the active clip: switching is an edit too, so
// undoing goes back through the switch before it reaches an edit of the clip before. Commands
// change the Document only; the caller re-poses and redraws after each step.
#pragma once

#include "animation/clip_edit.h"
#include "engine/up_axis.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

struct Document;

// Joints rotated (or moved) at the current frame and not keyed yet: they override the clip
// until the frame changes, as in Blender; `I` turns them into keys.
using PoseEdits = std::map<int, JointTransform>;

class DocumentCommand {
 public:
  virtual ~DocumentCommand() = default;
  virtual std::string name() const = 0;  // for the Edit menu: "Insert key", "Rename joint", ...
  // Both leave `selected` as the edit left it (a deleted joint's selection moves on).
  virtual void redo(Document& document, int& selected) = 0;
  virtual void undo(Document& document, int& selected) = 0;
  // Weights computed for the skeleton version `serial` arrived: snapshots of it take them.
  virtual void weights_ready(int /*serial*/, const SkinWeights& /*weights*/,
                             const SkinWeightsReport& /*report*/) {}
};

// The skeleton with what hangs on it, as a rig edit snapshots it.
struct RigSnapshot {
  Skeleton skeleton;
  SkinWeights weights;
  SkinWeightsReport weights_report;
  int serial = 0;             // Document::skeleton_serial of this version
  bool weights_exact = true;  // false: carried over from the skeleton before, to be recomputed
  std::vector<Clip> clips;    // every clip's, in the document's order: tracks follow joint names
};

// The document's clips as a clip-list edit records them, bit for bit.
struct ClipListSnapshot {
  struct Entry {
    std::string name;
    Clip clip;
    std::filesystem::path file;
  };
  std::vector<Entry> clips;
  int active = -1;
  double frame = 1.0;  // the active clip's current frame
};
ClipListSnapshot snapshot_clip_list(const Document& document);
// Makes clip `index` the one Document::animation plays (-1: none), keeping the playback
// settings; at `frame`, clamped to its range. The caller binds it again (rebind_animation).
void make_clip_active(Document& document, int index, double frame);

// A clip edit through one of clip_edit.h's commands, with the pose edits it consumed.
std::unique_ptr<DocumentCommand> make_clip_change(std::unique_ptr<ClipCommand> command,
                                                  PoseEdits pose_before, PoseEdits pose_after);
// Pose edits at `frame`.
std::unique_ptr<DocumentCommand> make_pose_change(std::string name, double frame, PoseEdits before,
                                                  PoseEdits after);
// The document's rig as installing another one (the pipeline's, from files, a project's)
// replaces it: the whole result, or none, with where it came from.
struct InstalledRig {
  std::optional<RigResult> rig;
  RigParams rig_params;
  std::filesystem::path rig_file;
  int skeleton_serial = 0;
  int part_joints_serial = -1;
  bool weights_exact = true;
};
InstalledRig take_installed_rig(Document& document);  // moved out of the document
// A rig installed over `before` (moved out of the document just before): undo and redo swap
// the two, so no copy of either is made; the edits recorded before it stay valid under it.
std::unique_ptr<DocumentCommand> make_rig_install(std::string name, InstalledRig before,
                                                  int selected_before);
// View > Up Axis: which axis the document stands up (saved with it), before and after. The
// caller turns the view to follow after each step.
std::unique_ptr<DocumentCommand> make_up_axis_change(UpAxisChoice before, UpAxisChoice after);
std::unique_ptr<DocumentCommand> make_clip_list_change(std::string name, ClipListSnapshot before,
                                                       ClipListSnapshot after);
std::unique_ptr<DocumentCommand> make_rig_change(std::string name, RigSnapshot before,
                                                 RigSnapshot after, int selected_before,
                                                 int selected_after);

class DocumentHistory {
 public:
  // Records a command whose change is already made; clears the redo side.
  void push(std::unique_ptr<DocumentCommand> command);
  bool undo(Document& document, int& selected);  // false when there is nothing to undo
  bool redo(Document& document, int& selected);
  bool can_undo() const { return !done_.empty(); }
  bool can_redo() const { return !undone_.empty(); }
  std::string undo_name() const { return done_.empty() ? "" : done_.back()->name(); }
  std::string redo_name() const { return undone_.empty() ? "" : undone_.back()->name(); }
  std::size_t size() const { return done_.size(); }
  void weights_ready(int serial, const SkinWeights& weights, const SkinWeightsReport& report);
  void clear();

 private:
  std::vector<std::unique_ptr<DocumentCommand>> done_, undone_;
};

}  // namespace a3d
