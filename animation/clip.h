// Key-frame clips (thesis 5.3.1): per joint, keys at whole frames, filled in between.
//
// Offline data, plain and editable: a Clip holds its frame rate, frame range, what happens
// outside its keys, and one Track per animated joint (by name, so a clip applies to any
// skeleton with those joints). Each key holds a whole JointTransform and the interpolation of
// the span that follows it:
//   constant  the key's value until the next key;
//   linear    straight lines, rotations by spherical interpolation the short way round;
//   smooth    a cubic through the keys with clamped slopes (Blender's "auto clamped"): flat at
//             every key that is a peak or a dip of its channel and at the ends, never
//             overshooting between two keys (rotations per quaternion component, renormalised).
// Outside the keys a track holds its first or last value, or, with cycle, repeats with the
// period of the clip's range (last - first + 1 frames), the last key blending into the first
// key's next repeat, so a clip whose range is one cycle loops seamlessly.
//
// sample_track evaluates one track at any time (fractional frames included) by binary search,
// so jumping around the timeline costs the same as playing forward. bind_clip matches tracks
// to a skeleton's joints once; evaluate_pose then fills a Pose (untracked joints at rest).
#pragma once

#include "animation/pose.h"
#include "skeleton/skeleton.h"

#include <string>
#include <vector>

namespace a3d {

enum class Interpolation { kConstant, kLinear, kSmooth };
enum class Extrapolation { kHold, kCycle };

const char* interpolation_name(Interpolation mode);  // "constant", "linear", "smooth"
const char* extrapolation_name(Extrapolation mode);  // "hold", "cycle"

struct Key {
  int frame = 0;
  JointTransform value;
  Interpolation interpolation = Interpolation::kSmooth;  // of the span after this key
};

struct Track {
  std::string joint;
  std::vector<Key> keys;               // ascending frames, no two at the same frame
  const Key* key_at(int frame) const;  // null when none
};

struct Clip {
  double frame_rate = 24.0;
  int first_frame = 1;
  int last_frame = 48;
  Extrapolation extrapolation = Extrapolation::kHold;
  std::vector<Track> tracks;  // at most one per joint name

  Track* find_track(const std::string& joint);
  const Track* find_track(const std::string& joint) const;
  int frame_count() const { return last_frame - first_frame + 1; }
  std::size_t key_count() const;
  // Empty when valid, else what is wrong: rate, range, names, key order, unit rotations.
  std::string validate() const;
};

// The track's value at `frame`. A track with no keys is the rest transform.
JointTransform sample_track(const Track& track, const Clip& clip, double frame);

struct BoundClip {
  const Clip* clip = nullptr;
  std::vector<int> joint_of_track;  // per track, its joint; -1 when the skeleton lacks it
  std::size_t joint_count = 0;
};

// Tracks matched to joints by name; names the skeleton lacks are listed in `unknown` (their
// tracks are skipped when posing).
BoundClip bind_clip(const Clip& clip, const Skeleton& skeleton,
                    std::vector<std::string>* unknown = nullptr);

// Fills `pose` (resized to the skeleton) for `frame`: tracked joints sampled, others at rest.
void evaluate_pose(const BoundClip& bound, double frame, Pose& pose);

// A key at every frame of the range for every track, linear between them: the frame-based
// form of the clip.
Clip bake_clip(const Clip& clip);

// Fewest keys (greedily) that reproduce `clip` at every frame of its range within
// `tolerance`: translation and scale within that distance, rotation within that quaternion
// distance (about half the angle in radians). Smooth keys; the first frame (and, unless the
// clip cycles, the last) always keyed.
Clip reduce_clip(const Clip& clip, double tolerance);

// The largest difference between two transforms in the measure reduce_clip uses.
double transform_difference(const JointTransform& a, const JointTransform& b);

}  // namespace a3d
