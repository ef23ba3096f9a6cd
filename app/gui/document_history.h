// The document's one undo history: key edits (the clip's own ClipCommands), pose edits and
// rig edits (snapshots of skeleton, weights and the clip's tracks), in the order they were
// made. Commands change the Document only; the caller re-poses and redraws after each step.
#pragma once

#include "animation/clip_edit.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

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
  std::optional<Clip> clip;   // the clip's tracks follow joint names
};

// A clip edit through one of clip_edit.h's commands, with the pose edits it consumed.
std::unique_ptr<DocumentCommand> make_clip_change(std::unique_ptr<ClipCommand> command,
                                                  PoseEdits pose_before, PoseEdits pose_after);
// Pose edits at `frame`.
std::unique_ptr<DocumentCommand> make_pose_change(std::string name, double frame, PoseEdits before,
                                                  PoseEdits after);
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
