// Clips for the animation benchmarks: every joint of a skeleton keyed at regular frames with
// random rotations, smooth between keys. Fixed seeds, so figures stay comparable.
#pragma once

#include "animation/clip.h"

#include <random>

namespace a3d::bench {

inline Clip random_clip(const Skeleton& skeleton, int frames, int key_spacing, double max_degrees,
                        unsigned seed) {
  Clip clip;
  clip.first_frame = 1;
  clip.last_frame = frames;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> angle(-max_degrees, max_degrees);
  for (const Joint& joint : skeleton.joints) {
    Track track{joint.name, {}};
    for (int f = 1; f <= frames; f += key_spacing) {
      JointTransform value;
      value.rotation = rotation_from_euler_degrees({angle(random), angle(random), angle(random)});
      track.keys.push_back({f, value, Interpolation::kSmooth});
    }
    clip.tracks.push_back(track);
  }
  return clip;
}

}  // namespace a3d::bench
