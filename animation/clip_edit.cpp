#include "animation/clip_edit.h"

#include <algorithm>
#include <cmath>

namespace a3d {
namespace {

bool selected(const std::vector<std::string>& joints, const std::string& joint) {
  return joints.empty() || std::find(joints.begin(), joints.end(), joint) != joints.end();
}

void put_key(Track& track, const Key& key) {
  const auto at = std::lower_bound(track.keys.begin(), track.keys.end(), key.frame,
                                   [](const Key& k, int f) { return k.frame < f; });
  if (at != track.keys.end() && at->frame == key.frame)
    *at = key;
  else
    track.keys.insert(at, key);
}

}  // namespace

InsertKeys::InsertKeys(int frame, std::vector<Entry> entries, Interpolation interpolation)
    : frame_(frame), entries_(std::move(entries)), interpolation_(interpolation) {}

std::string InsertKeys::check(const Clip&) const {
  if (entries_.empty()) return "no joint to key";
  for (const Entry& e : entries_) {
    if (e.joint.empty()) return "a key needs a joint";
    if (std::abs(glm::length(e.value.rotation) - 1.0) > 1e-6)
      return "a key's rotation must be a unit quaternion";
  }
  return {};
}

void InsertKeys::apply(Clip& clip) {
  remember(clip);
  for (const Entry& e : entries_) {
    Track* track = clip.find_track(e.joint);
    if (!track) {
      clip.tracks.push_back({e.joint, {}});
      track = &clip.tracks.back();
    }
    put_key(*track, {frame_, e.value, interpolation_});
  }
}

DeleteKeys::DeleteKeys(int frame, std::vector<std::string> joints)
    : frame_(frame), joints_(std::move(joints)) {}

std::string DeleteKeys::check(const Clip& clip) const {
  for (const Track& track : clip.tracks)
    if (selected(joints_, track.joint) && track.key_at(frame_)) return {};
  return "no key at frame " + std::to_string(frame_);
}

void DeleteKeys::apply(Clip& clip) {
  remember(clip);
  for (Track& track : clip.tracks)
    if (selected(joints_, track.joint))
      track.keys.erase(std::remove_if(track.keys.begin(), track.keys.end(),
                                      [&](const Key& k) { return k.frame == frame_; }),
                       track.keys.end());
}

MoveKeys::MoveKeys(int from, int offset, std::vector<std::string> joints)
    : from_(from), offset_(offset), joints_(std::move(joints)) {}

std::string MoveKeys::check(const Clip& clip) const {
  if (offset_ == 0) return "the keys would not move";
  for (const Track& track : clip.tracks)
    if (selected(joints_, track.joint) && track.key_at(from_)) return {};
  return "no key at frame " + std::to_string(from_);
}

void MoveKeys::apply(Clip& clip) {
  remember(clip);
  for (Track& track : clip.tracks) {
    if (!selected(joints_, track.joint)) continue;
    const Key* key = track.key_at(from_);
    if (!key) continue;
    Key moved = *key;
    moved.frame = from_ + offset_;
    track.keys.erase(std::remove_if(track.keys.begin(), track.keys.end(),
                                    [&](const Key& k) { return k.frame == from_; }),
                     track.keys.end());
    put_key(track, moved);
  }
}

InsertFrames::InsertFrames(int at, int count) : at_(at), count_(count) {}

std::string InsertFrames::check(const Clip&) const {
  return count_ > 0 ? "" : "insert at least one frame";
}

void InsertFrames::apply(Clip& clip) {
  remember(clip);
  for (Track& track : clip.tracks)
    for (Key& key : track.keys)
      if (key.frame >= at_) key.frame += count_;
  if (clip.last_frame >= at_) clip.last_frame += count_;
  if (clip.first_frame > at_) clip.first_frame += count_;
}

RemoveFrames::RemoveFrames(int at, int count) : at_(at), count_(count) {}

std::string RemoveFrames::check(const Clip& clip) const {
  if (count_ <= 0) return "remove at least one frame";
  if (clip.frame_count() - count_ < 1) return "a clip keeps at least one frame";
  return {};
}

void RemoveFrames::apply(Clip& clip) {
  remember(clip);
  const int end = at_ + count_;
  for (Track& track : clip.tracks) {
    track.keys.erase(std::remove_if(track.keys.begin(), track.keys.end(),
                                    [&](const Key& k) { return k.frame >= at_ && k.frame < end; }),
                     track.keys.end());
    for (Key& key : track.keys)
      if (key.frame >= end) key.frame -= count_;
  }
  // Each end of the range moves back by the removed frames before it.
  auto removed_before = [&](int frame) {
    return std::clamp(std::min(end, frame) - at_, 0, count_);
  };
  clip.first_frame -= removed_before(clip.first_frame);
  clip.last_frame =
      std::max(clip.first_frame, clip.last_frame - removed_before(clip.last_frame + 1));
}

SetTiming::SetTiming(int first_frame, int last_frame, double frame_rate)
    : first_(first_frame), last_(last_frame), rate_(frame_rate) {}

std::string SetTiming::check(const Clip&) const {
  if (last_ < first_) return "the range must end at or after its start";
  if (!(rate_ > 0.0 && rate_ <= 1000.0)) return "the frame rate must lie in (0, 1000]";
  return {};
}

void SetTiming::apply(Clip& clip) {
  remember(clip);
  clip.first_frame = first_;
  clip.last_frame = last_;
  clip.frame_rate = rate_;
}

bool rename_track(Clip& clip, const std::string& from, const std::string& to) {
  Track* track = clip.find_track(from);
  if (!track) return false;
  if (from == to) return true;
  track->joint = to;
  // A stale track of the new name would now be a second track for the joint.
  clip.tracks.erase(std::remove_if(clip.tracks.begin(), clip.tracks.end(),
                                   [&](const Track& t) { return t.joint == to && &t != track; }),
                    clip.tracks.end());
  return true;
}

void rename_tracks(Clip& clip, const std::vector<std::pair<std::string, std::string>>& names) {
  for (Track& track : clip.tracks)
    for (const auto& [from, to] : names)
      if (track.joint == from) {
        track.joint = to;
        break;
      }
}

bool remove_track(Clip& clip, const std::string& joint) {
  const auto before = clip.tracks.size();
  clip.tracks.erase(std::remove_if(clip.tracks.begin(), clip.tracks.end(),
                                   [&](const Track& t) { return t.joint == joint; }),
                    clip.tracks.end());
  return clip.tracks.size() != before;
}

std::string EditHistory::execute(std::unique_ptr<ClipCommand> command, Clip& clip) {
  std::string problem = command->check(clip);
  if (!problem.empty()) return problem;
  command->apply(clip);
  done_.push_back(std::move(command));
  undone_.clear();
  return {};
}

bool EditHistory::undo(Clip& clip) {
  if (done_.empty()) return false;
  done_.back()->undo(clip);
  undone_.push_back(std::move(done_.back()));
  done_.pop_back();
  return true;
}

bool EditHistory::redo(Clip& clip) {
  if (undone_.empty()) return false;
  undone_.back()->apply(clip);
  done_.push_back(std::move(undone_.back()));
  undone_.pop_back();
  return true;
}

}  // namespace a3d
