#include "animation/clip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <glm/geometric.hpp>

namespace a3d {
namespace {

// A track's keys as the sampler sees them: with cycle, the keys inside the range repeated
// every `period` frames, so key(i) exists for any i; with hold, only 0 .. count - 1.
class KeySequence {
 public:
  KeySequence(const Track& track, const Clip& clip) : keys_(track.keys) {
    cyclic_ = clip.extrapolation == Extrapolation::kCycle && clip.frame_count() > 0;
    if (cyclic_) {
      period_ = clip.frame_count();
      const auto by_frame = [](const Key& k, int f) { return k.frame < f; };
      first_ = std::size_t(
          std::lower_bound(keys_.begin(), keys_.end(), clip.first_frame, by_frame) - keys_.begin());
      last_ =
          std::size_t(std::lower_bound(keys_.begin(), keys_.end(), clip.last_frame + 1, by_frame) -
                      keys_.begin());
      if (first_ == last_) cyclic_ = false;  // no key inside the range: hold what there is
    }
    if (!cyclic_) {
      first_ = 0;
      last_ = keys_.size();
    }
  }

  long count() const { return long(last_ - first_); }
  bool cyclic() const { return cyclic_; }
  bool exists(long i) const { return cyclic_ || (i >= 0 && i < count()); }
  const Key& key(long i) const { return keys_[first_ + std::size_t(wrap(i))]; }
  double frame(long i) const {
    const long n = count();
    const long turns = i >= 0 ? i / n : -((-i + n - 1) / n);
    return double(key(i).frame) + double(turns) * double(period_);
  }

  // The segment [i, i + 1] holding t (cyclic, or t strictly inside the keys).
  long segment(double t) const {
    if (cyclic_) {
      const double first = double(key(0).frame);
      const double turns = std::floor((t - first) / double(period_));
      const double u = t - turns * double(period_);
      long i = local_segment(u);
      return i + long(turns) * count();
    }
    return local_segment(t);
  }

 private:
  long wrap(long i) const {
    const long n = count();
    return ((i % n) + n) % n;
  }
  // Within one repeat: the last key at or before u (the last key's span runs on to the
  // first key's next repeat).
  long local_segment(double u) const {
    const auto begin = keys_.begin() + std::ptrdiff_t(first_);
    const auto end = keys_.begin() + std::ptrdiff_t(last_);
    const auto after =
        std::upper_bound(begin, end, u, [](double f, const Key& k) { return f < k.frame; });
    return long(after - begin) -
           1;  // -1: before the first key (cyclic: the previous repeat's last)
  }

  const std::vector<Key>& keys_;
  bool cyclic_ = false;
  int period_ = 1;
  std::size_t first_ = 0, last_ = 0;
};

using Channels = std::array<double, 10>;  // translation, rotation (w x y z), scale

Channels to_channels(const JointTransform& t) {
  return {t.translation.x, t.translation.y, t.translation.z, t.rotation.w, t.rotation.x,
          t.rotation.y,    t.rotation.z,    t.scale.x,       t.scale.y,    t.scale.z};
}

JointTransform from_channels(const Channels& c) {
  JointTransform t;
  t.translation = {c[0], c[1], c[2]};
  t.rotation = glm::normalize(glm::dquat(c[3], c[4], c[5], c[6]));
  t.scale = {c[7], c[8], c[9]};
  return t;
}

glm::dquat same_side(const glm::dquat& q, const glm::dquat& reference) {
  return glm::dot(q, reference) < 0.0 ? -q : q;
}

glm::dquat slerp_short(const glm::dquat& a, glm::dquat b, double s) {
  b = same_side(b, a);
  const double cosine = std::clamp(glm::dot(a, b), -1.0, 1.0);
  if (cosine > 0.9995) return glm::normalize(a + s * (b - a));
  const double angle = std::acos(cosine);
  return (std::sin((1.0 - s) * angle) * a + std::sin(s * angle) * b) / std::sin(angle);
}

// Slope at a key between neighbours (frames fl < fm < fr): zero at a peak, dip or flat
// stretch; else the chord of the neighbours, limited to three times either side's secant so
// that neither segment overshoots (Fritsch and Carlson).
double clamped_slope(double fl, double vl, double fm, double vm, double fr, double vr) {
  const double left = (vm - vl) / (fm - fl), right = (vr - vm) / (fr - fm);
  if (left * right <= 0.0) return 0.0;
  const double chord = (vr - vl) / (fr - fl);
  const double limit = 3.0 * std::min(std::abs(left), std::abs(right));
  return std::copysign(std::min(std::abs(chord), limit), chord);
}

JointTransform interpolate(const KeySequence& seq, long i, double t) {
  const Key& a = seq.key(i);
  const Key& b = seq.key(i + 1);
  const double fa = seq.frame(i), fb = seq.frame(i + 1);
  const double s = std::clamp((t - fa) / (fb - fa), 0.0, 1.0);
  switch (a.interpolation) {
    case Interpolation::kConstant:
      return a.value;
    case Interpolation::kLinear: {
      JointTransform out;
      out.translation = glm::mix(a.value.translation, b.value.translation, s);
      out.rotation = slerp_short(a.value.rotation, b.value.rotation, s);
      out.scale = glm::mix(a.value.scale, b.value.scale, s);
      return out;
    }
    case Interpolation::kSmooth:
      break;
  }
  // Quaternions on one side of the sphere before their components are interpolated.
  JointTransform va = a.value, vb = b.value;
  vb.rotation = same_side(vb.rotation, va.rotation);
  Channels ca = to_channels(va), cb = to_channels(vb), cp{}, cn{};
  const bool has_prev = seq.exists(i - 1), has_next = seq.exists(i + 2);
  double fp = 0.0, fn = 0.0;
  if (has_prev) {
    JointTransform vp = seq.key(i - 1).value;
    vp.rotation = same_side(vp.rotation, va.rotation);
    cp = to_channels(vp);
    fp = seq.frame(i - 1);
  }
  if (has_next) {
    JointTransform vn = seq.key(i + 2).value;
    vn.rotation = same_side(vn.rotation, vb.rotation);
    cn = to_channels(vn);
    fn = seq.frame(i + 2);
  }
  const double h = fb - fa;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  Channels out;
  for (std::size_t c = 0; c < out.size(); ++c) {
    const double ma = has_prev ? clamped_slope(fp, cp[c], fa, ca[c], fb, cb[c]) : 0.0;
    const double mb = has_next ? clamped_slope(fa, ca[c], fb, cb[c], fn, cn[c]) : 0.0;
    out[c] = h00 * ca[c] + h10 * h * ma + h01 * cb[c] + h11 * h * mb;
  }
  return from_channels(out);
}

}  // namespace

const char* interpolation_name(Interpolation mode) {
  switch (mode) {
    case Interpolation::kConstant:
      return "constant";
    case Interpolation::kLinear:
      return "linear";
    case Interpolation::kSmooth:
      return "smooth";
  }
  return "smooth";
}

const char* extrapolation_name(Extrapolation mode) {
  return mode == Extrapolation::kCycle ? "cycle" : "hold";
}

const Key* Track::key_at(int frame) const {
  const auto it = std::lower_bound(keys.begin(), keys.end(), frame,
                                   [](const Key& k, int f) { return k.frame < f; });
  return it != keys.end() && it->frame == frame ? &*it : nullptr;
}

Track* Clip::find_track(const std::string& joint) {
  for (Track& track : tracks)
    if (track.joint == joint) return &track;
  return nullptr;
}

const Track* Clip::find_track(const std::string& joint) const {
  return const_cast<Clip*>(this)->find_track(joint);
}

std::size_t Clip::key_count() const {
  std::size_t count = 0;
  for (const Track& track : tracks) count += track.keys.size();
  return count;
}

std::string Clip::validate() const {
  if (!(frame_rate > 0.0 && frame_rate <= 1000.0)) return "the frame rate must lie in (0, 1000]";
  if (last_frame < first_frame) return "the frame range ends before it starts";
  std::unordered_set<std::string> names;
  for (const Track& track : tracks) {
    if (track.joint.empty()) return "a track without a joint name";
    if (!names.insert(track.joint).second) return "two tracks for joint '" + track.joint + "'";
    for (std::size_t k = 0; k < track.keys.size(); ++k) {
      const Key& key = track.keys[k];
      if (k > 0 && key.frame <= track.keys[k - 1].frame)
        return "keys of '" + track.joint + "' are not in ascending frame order";
      if (std::abs(glm::length(key.value.rotation) - 1.0) > 1e-6)
        return "a rotation of '" + track.joint + "' at frame " + std::to_string(key.frame) +
               " is not a unit quaternion";
    }
  }
  return {};
}

JointTransform sample_track(const Track& track, const Clip& clip, double frame) {
  if (track.keys.empty()) return {};
  const KeySequence seq(track, clip);
  if (seq.count() == 1) return seq.key(0).value;
  if (!seq.cyclic()) {
    if (frame <= seq.frame(0)) return seq.key(0).value;
    if (frame >= seq.frame(seq.count() - 1)) return seq.key(seq.count() - 1).value;
  }
  const long i = seq.segment(frame);
  if (double(seq.key(i).frame) == frame && !seq.cyclic()) return seq.key(i).value;
  return interpolate(seq, i, frame);
}

BoundClip bind_clip(const Clip& clip, const Skeleton& skeleton, std::vector<std::string>* unknown) {
  BoundClip bound;
  bound.clip = &clip;
  bound.joint_count = skeleton.joints.size();
  std::unordered_map<std::string, int> by_name;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    by_name.emplace(skeleton.joints[j].name, int(j));
  if (unknown) unknown->clear();
  for (const Track& track : clip.tracks) {
    const auto found = by_name.find(track.joint);
    bound.joint_of_track.push_back(found == by_name.end() ? -1 : found->second);
    if (found == by_name.end() && unknown) unknown->push_back(track.joint);
  }
  return bound;
}

void evaluate_pose(const BoundClip& bound, double frame, Pose& pose) {
  pose.local.assign(bound.joint_count, JointTransform{});
  for (std::size_t t = 0; t < bound.clip->tracks.size(); ++t) {
    const int joint = bound.joint_of_track[t];
    if (joint >= 0)
      pose.local[std::size_t(joint)] = sample_track(bound.clip->tracks[t], *bound.clip, frame);
  }
}

Clip bake_clip(const Clip& clip) {
  Clip baked = clip;
  for (std::size_t t = 0; t < clip.tracks.size(); ++t) {
    Track& track = baked.tracks[t];
    track.keys.clear();
    if (clip.tracks[t].keys.empty()) continue;
    for (int f = clip.first_frame; f <= clip.last_frame; ++f)
      track.keys.push_back({f, sample_track(clip.tracks[t], clip, f), Interpolation::kLinear});
  }
  return baked;
}

double transform_difference(const JointTransform& a, const JointTransform& b) {
  const double rotation =
      std::min(glm::length(a.rotation - b.rotation), glm::length(a.rotation + b.rotation));
  return std::max(
      {glm::length(a.translation - b.translation), rotation, glm::length(a.scale - b.scale)});
}

Clip reduce_clip(const Clip& clip, double tolerance) {
  Clip reduced = clip;
  for (std::size_t t = 0; t < clip.tracks.size(); ++t) {
    const Track& source = clip.tracks[t];
    Track& track = reduced.tracks[t];
    track.keys.clear();
    if (source.keys.empty()) continue;
    std::vector<JointTransform> target;
    for (int f = clip.first_frame; f <= clip.last_frame; ++f)
      target.push_back(sample_track(source, clip, f));
    auto add_key = [&](int f) {
      const Key key{f, target[std::size_t(f - clip.first_frame)], Interpolation::kSmooth};
      const auto at = std::lower_bound(track.keys.begin(), track.keys.end(), f,
                                       [](const Key& k, int frame) { return k.frame < frame; });
      track.keys.insert(at, key);
    };
    add_key(clip.first_frame);
    // A cycling clip runs on from its last frame into the first: no key needed there.
    if (clip.last_frame != clip.first_frame && clip.extrapolation != Extrapolation::kCycle)
      add_key(clip.last_frame);
    for (;;) {
      int worst = -1;
      double worst_error = tolerance;
      for (int f = clip.first_frame; f <= clip.last_frame; ++f) {
        if (track.key_at(f)) continue;
        const double error = transform_difference(sample_track(track, reduced, f),
                                                  target[std::size_t(f - clip.first_frame)]);
        if (error > worst_error) {
          worst_error = error;
          worst = f;
        }
      }
      if (worst < 0) break;
      add_key(worst);
    }
    // Greedy insertion keeps keys that later ones made redundant: drop each inner key whose
    // absence still leaves every frame within the tolerance.
    for (std::size_t k = 1; k + 1 < track.keys.size();) {
      const Key removed = track.keys[k];
      track.keys.erase(track.keys.begin() + std::ptrdiff_t(k));
      bool within = true;
      for (int f = clip.first_frame; f <= clip.last_frame && within; ++f)
        within = transform_difference(sample_track(track, reduced, f),
                                      target[std::size_t(f - clip.first_frame)]) <= tolerance;
      if (!within) {
        track.keys.insert(track.keys.begin() + std::ptrdiff_t(k), removed);
        ++k;
      }
    }
  }
  return reduced;
}

}  // namespace a3d
