// Edits of a clip as undoable commands, for the timeline and the scripts that drive it.
//
// Each command applies itself to a clip and remembers what it needs to take itself back
// (the clip as it was: clips are small, and a whole copy cannot be restored wrongly). An
// EditHistory runs commands and walks undo and redo; a new command clears the redo side.
#pragma once

#include "animation/clip.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

class ClipCommand {
 public:
  virtual ~ClipCommand() = default;
  // Empty when the command can run on `clip`, else why not (nothing is changed then).
  virtual std::string check(const Clip& clip) const = 0;
  virtual void apply(Clip& clip) = 0;
  virtual std::string name() const = 0;  // for the Edit menu: "Insert key", ...

  void undo(Clip& clip) const { clip = before_; }

 protected:
  void remember(const Clip& clip) { before_ = clip; }

 private:
  Clip before_;
};

// A key at `frame` for each named joint with the given value (replacing a key there).
class InsertKeys : public ClipCommand {
 public:
  struct Entry {
    std::string joint;
    JointTransform value;
  };
  InsertKeys(int frame, std::vector<Entry> entries,
             Interpolation interpolation = Interpolation::kSmooth);
  std::string check(const Clip& clip) const override;
  void apply(Clip& clip) override;
  std::string name() const override { return "Insert key"; }

 private:
  int frame_;
  std::vector<Entry> entries_;
  Interpolation interpolation_;
};

// The keys at `frame` of the named joints (all tracks when `joints` is empty).
class DeleteKeys : public ClipCommand {
 public:
  DeleteKeys(int frame, std::vector<std::string> joints = {});
  std::string check(const Clip& clip) const override;
  void apply(Clip& clip) override;
  std::string name() const override { return "Delete key"; }

 private:
  int frame_;
  std::vector<std::string> joints_;
};

// The keys at `from` of the named joints (all when empty) moved by `offset` frames; a key
// already at the destination is replaced.
class MoveKeys : public ClipCommand {
 public:
  MoveKeys(int from, int offset, std::vector<std::string> joints = {});
  std::string check(const Clip& clip) const override;
  void apply(Clip& clip) override;
  std::string name() const override { return "Move keys"; }

 private:
  int from_, offset_;
  std::vector<std::string> joints_;
};

// `count` empty frames before frame `at`: every key at or after it, and the range's end,
// shift later by `count`.
class InsertFrames : public ClipCommand {
 public:
  InsertFrames(int at, int count);
  std::string check(const Clip& clip) const override;
  void apply(Clip& clip) override;
  std::string name() const override { return "Insert frames"; }

 private:
  int at_, count_;
};

// Frames at .. at + count - 1 removed with their keys; later keys and the range's end shift
// earlier by `count`.
class RemoveFrames : public ClipCommand {
 public:
  RemoveFrames(int at, int count);
  std::string check(const Clip& clip) const override;
  void apply(Clip& clip) override;
  std::string name() const override { return "Remove frames"; }

 private:
  int at_, count_;
};

// The frame range and rate (keys stay at their frames).
class SetTiming : public ClipCommand {
 public:
  SetTiming(int first_frame, int last_frame, double frame_rate);
  std::string check(const Clip& clip) const override;
  void apply(Clip& clip) override;
  std::string name() const override { return "Set frame range and rate"; }

 private:
  int first_, last_;
  double rate_;
};

// Keep a clip's tracks in step with edits of its skeleton's joints: the track of `from` is
// renamed `to` (replacing a track already called `to`); remove_track drops a joint's track.
// Both return whether the clip had such a track.
bool rename_track(Clip& clip, const std::string& from, const std::string& to);
bool remove_track(Clip& clip, const std::string& joint);
// Every track named in `names` (old name -> new) renamed at once, so that names may trade
// places (a -> b while b -> c); tracks not named keep theirs.
void rename_tracks(Clip& clip, const std::vector<std::pair<std::string, std::string>>& names);

class EditHistory {
 public:
  // Runs the command if it can run; returns check()'s answer.
  std::string execute(std::unique_ptr<ClipCommand> command, Clip& clip);
  bool undo(Clip& clip);  // false when there is nothing to undo
  bool redo(Clip& clip);
  bool can_undo() const { return !done_.empty(); }
  bool can_redo() const { return !undone_.empty(); }
  std::string undo_name() const { return done_.empty() ? "" : done_.back()->name(); }
  std::string redo_name() const { return undone_.empty() ? "" : undone_.back()->name(); }

 private:
  std::vector<std::unique_ptr<ClipCommand>> done_, undone_;
};

}  // namespace a3d
