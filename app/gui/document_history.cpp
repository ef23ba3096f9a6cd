#include "app/gui/document_history.h"

#include "app/gui/app_state.h"

#include <algorithm>

namespace a3d {
namespace {

PoseEdits* pose_edits_of(Document& document) {
  return document.animation ? &document.animation->pose_edits : nullptr;
}

class ClipChange : public DocumentCommand {
 public:
  ClipChange(std::unique_ptr<ClipCommand> command, PoseEdits before, PoseEdits after)
      : command_(std::move(command)), before_(std::move(before)), after_(std::move(after)) {}
  std::string name() const override { return command_->name(); }
  void redo(Document& document, int&) override {
    if (!document.animation) return;
    command_->apply(*document.animation->clip);
    document.animation->pose_edits = after_;
  }
  void undo(Document& document, int&) override {
    if (!document.animation) return;
    command_->undo(*document.animation->clip);
    document.animation->pose_edits = before_;
  }

 private:
  std::unique_ptr<ClipCommand> command_;
  PoseEdits before_, after_;
};

class PoseChange : public DocumentCommand {
 public:
  PoseChange(std::string name, double frame, PoseEdits before, PoseEdits after)
      : name_(std::move(name)),
        frame_(frame),
        before_(std::move(before)),
        after_(std::move(after)) {}
  std::string name() const override { return name_; }
  void redo(Document& document, int&) override { restore(document, after_); }
  void undo(Document& document, int&) override { restore(document, before_); }

 private:
  // Pose edits live at one frame: going back to them goes back to it.
  void restore(Document& document, const PoseEdits& edits) const {
    if (PoseEdits* current = pose_edits_of(document)) {
      document.animation->frame = frame_;
      document.animation->playing = false;
      *current = edits;
    }
  }
  std::string name_;
  double frame_;
  PoseEdits before_, after_;
};

class RigChange : public DocumentCommand {
 public:
  RigChange(std::string name, RigSnapshot before, RigSnapshot after, int selected_before,
            int selected_after)
      : name_(std::move(name)),
        before_(std::move(before)),
        after_(std::move(after)),
        selected_before_(selected_before),
        selected_after_(selected_after) {}
  std::string name() const override { return name_; }
  void redo(Document& document, int& selected) override {
    restore(document, after_);
    selected = selected_after_;
  }
  void undo(Document& document, int& selected) override {
    restore(document, before_);
    selected = selected_before_;
  }
  void weights_ready(int serial, const SkinWeights& weights,
                     const SkinWeightsReport& report) override {
    for (RigSnapshot* snapshot : {&before_, &after_})
      if (snapshot->serial == serial && !snapshot->weights_exact) {
        snapshot->weights = weights;
        snapshot->weights_report = report;
        snapshot->weights_exact = true;
      }
  }

 private:
  static void restore(Document& document, const RigSnapshot& snapshot) {
    if (!document.rig) return;
    document.rig->skeleton = snapshot.skeleton;
    document.rig->weights = snapshot.weights;
    document.rig->weights_report = snapshot.weights_report;
    document.skeleton_serial = snapshot.serial;
    document.weights_exact = snapshot.weights_exact;
    if (snapshot.clips.size() == document.clips.size())
      for (std::size_t c = 0; c < document.clips.size(); ++c)
        *document.clips[c].clip = snapshot.clips[c];
    if (document.animation)
      document.animation->pose_edits.clear();  // indexed by joint, which the edit renumbered
  }
  std::string name_;
  RigSnapshot before_, after_;
  int selected_before_, selected_after_;
};

class ClipListChange : public DocumentCommand {
 public:
  ClipListChange(std::string name, ClipListSnapshot before, ClipListSnapshot after)
      : name_(std::move(name)), before_(std::move(before)), after_(std::move(after)) {}
  std::string name() const override { return name_; }
  void redo(Document& document, int&) override { restore(document, after_); }
  void undo(Document& document, int&) override { restore(document, before_); }

 private:
  static void restore(Document& document, const ClipListSnapshot& snapshot) {
    // New objects, not the ones the snapshot was taken of: Animation::clip and the bound
    // tracks are set again from them.
    document.clips.clear();
    for (const ClipListSnapshot::Entry& entry : snapshot.clips)
      document.clips.push_back({entry.name, std::make_shared<Clip>(entry.clip), entry.file});
    document.active_clip = -1;
    make_clip_active(document, snapshot.active, snapshot.frame);
  }
  std::string name_;
  ClipListSnapshot before_, after_;
};

class RigInstall : public DocumentCommand {
 public:
  RigInstall(std::string name, InstalledRig other, int selected_other)
      : name_(std::move(name)), other_(std::move(other)), selected_other_(selected_other) {}
  std::string name() const override { return name_; }
  void redo(Document& document, int& selected) override { swap(document, selected); }
  void undo(Document& document, int& selected) override { swap(document, selected); }
  void weights_ready(int serial, const SkinWeights& weights,
                     const SkinWeightsReport& report) override {
    if (other_.rig && other_.skeleton_serial == serial && !other_.weights_exact) {
      other_.rig->weights = weights;
      other_.rig->weights_report = report;
      other_.weights_exact = true;
    }
  }

 private:
  void swap(Document& document, int& selected) {
    std::swap(document.rig, other_.rig);
    std::swap(document.rig_params, other_.rig_params);
    std::swap(document.rig_file, other_.rig_file);
    std::swap(document.skeleton_serial, other_.skeleton_serial);
    std::swap(document.part_joints_serial, other_.part_joints_serial);
    std::swap(document.weights_exact, other_.weights_exact);
    std::swap(selected, selected_other_);
    if (document.animation) document.animation->pose_edits.clear();  // by joint of the other rig
  }
  std::string name_;
  InstalledRig other_;
  int selected_other_;
};

class UpAxisChange : public DocumentCommand {
 public:
  UpAxisChange(UpAxisChoice before, UpAxisChoice after)
      : before_(std::move(before)), after_(std::move(after)) {}
  std::string name() const override {
    return std::string("Up axis ") + (after_.axis == UpAxis::kZ ? "Z" : "Y");
  }
  void redo(Document& document, int&) override { document.up_axis = after_; }
  void undo(Document& document, int&) override { document.up_axis = before_; }

 private:
  UpAxisChoice before_, after_;
};

}  // namespace

std::unique_ptr<DocumentCommand> make_up_axis_change(UpAxisChoice before, UpAxisChoice after) {
  return std::make_unique<UpAxisChange>(std::move(before), std::move(after));
}

InstalledRig take_installed_rig(Document& document) {
  InstalledRig taken{std::move(document.rig),  document.rig_params,         document.rig_file,
                     document.skeleton_serial, document.part_joints_serial, document.weights_exact};
  document.rig.reset();
  return taken;
}

std::unique_ptr<DocumentCommand> make_rig_install(std::string name, InstalledRig before,
                                                  int selected_before) {
  return std::make_unique<RigInstall>(std::move(name), std::move(before), selected_before);
}

ClipListSnapshot snapshot_clip_list(const Document& document) {
  ClipListSnapshot snapshot;
  for (const DocumentClip& clip : document.clips)
    snapshot.clips.push_back({clip.name, *clip.clip, clip.file});
  snapshot.active = document.active_clip;
  if (document.animation) snapshot.frame = document.animation->frame;
  return snapshot;
}

void make_clip_active(Document& document, int index, double frame) {
  std::optional<Animation> before = std::move(document.animation);
  document.animation.reset();
  document.active_clip = index >= 0 && index < int(document.clips.size()) ? index : -1;
  if (document.active_clip < 0) return;
  const DocumentClip& active = document.clips[std::size_t(index)];
  Animation animation;
  if (before) {
    animation.method = before->method;
    animation.loop = before->loop;
    // Counting on from the last clip, so the viewport sees the new one's pose as new.
    animation.pose_revision = before->pose_revision + 1;
  }
  animation.file = active.file;
  animation.clip = active.clip;
  animation.frame = std::clamp(frame, double(active.clip->first_frame),
                               double(std::max(active.clip->first_frame, active.clip->last_frame)));
  animation.playing = false;
  document.animation = std::move(animation);
}

std::unique_ptr<DocumentCommand> make_clip_list_change(std::string name, ClipListSnapshot before,
                                                       ClipListSnapshot after) {
  return std::make_unique<ClipListChange>(std::move(name), std::move(before), std::move(after));
}

std::unique_ptr<DocumentCommand> make_clip_change(std::unique_ptr<ClipCommand> command,
                                                  PoseEdits pose_before, PoseEdits pose_after) {
  return std::make_unique<ClipChange>(std::move(command), std::move(pose_before),
                                      std::move(pose_after));
}

std::unique_ptr<DocumentCommand> make_pose_change(std::string name, double frame, PoseEdits before,
                                                  PoseEdits after) {
  return std::make_unique<PoseChange>(std::move(name), frame, std::move(before), std::move(after));
}

std::unique_ptr<DocumentCommand> make_rig_change(std::string name, RigSnapshot before,
                                                 RigSnapshot after, int selected_before,
                                                 int selected_after) {
  return std::make_unique<RigChange>(std::move(name), std::move(before), std::move(after),
                                     selected_before, selected_after);
}

void DocumentHistory::push(std::unique_ptr<DocumentCommand> command) {
  done_.push_back(std::move(command));
  undone_.clear();
}

bool DocumentHistory::undo(Document& document, int& selected) {
  if (done_.empty()) return false;
  done_.back()->undo(document, selected);
  undone_.push_back(std::move(done_.back()));
  done_.pop_back();
  return true;
}

bool DocumentHistory::redo(Document& document, int& selected) {
  if (undone_.empty()) return false;
  undone_.back()->redo(document, selected);
  done_.push_back(std::move(undone_.back()));
  undone_.pop_back();
  return true;
}

void DocumentHistory::weights_ready(int serial, const SkinWeights& weights,
                                    const SkinWeightsReport& report) {
  for (auto* side : {&done_, &undone_})
    for (auto& command : *side) command->weights_ready(serial, weights, report);
}

void DocumentHistory::clear() {
  done_.clear();
  undone_.clear();
}

}  // namespace a3d
