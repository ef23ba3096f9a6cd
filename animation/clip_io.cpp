#include "animation/clip_io.h"

#include "engine/file_io.h"

#include <cmath>
#include <limits>
#include <unordered_set>

#include <glm/geometric.hpp>

namespace a3d {
namespace {

void append_transform(std::string& out, const JointTransform& t) {
  const double values[10] = {t.translation.x, t.translation.y, t.translation.z, t.rotation.w,
                             t.rotation.x,    t.rotation.y,    t.rotation.z,    t.scale.x,
                             t.scale.y,       t.scale.z};
  for (double v : values) {
    out += ' ';
    append_number(out, v);
  }
}

bool keyed_every_frame(const Clip& clip) {
  for (const Track& track : clip.tracks) {
    if (track.keys.empty()) continue;
    if (int(track.keys.size()) != clip.frame_count()) return false;
    for (std::size_t k = 0; k < track.keys.size(); ++k)
      if (track.keys[k].frame != clip.first_frame + int(k)) return false;
  }
  return true;
}

JointTransform read_transform(const TextLineReader& reader, std::size_t first) {
  JointTransform t;
  t.translation = {reader.number(first, "tx"), reader.number(first + 1, "ty"),
                   reader.number(first + 2, "tz")};
  t.rotation = glm::dquat(reader.number(first + 3, "qw"), reader.number(first + 4, "qx"),
                          reader.number(first + 5, "qy"), reader.number(first + 6, "qz"));
  const double length = glm::length(t.rotation);
  if (std::abs(length - 1.0) > 1e-6)
    reader.fail("the rotation is not a unit quaternion (its length is " + std::to_string(length) +
                ")");
  t.scale = {reader.number(first + 7, "sx"), reader.number(first + 8, "sy"),
             reader.number(first + 9, "sz")};
  return t;
}

Interpolation read_interpolation(const TextLineReader& reader, std::size_t i) {
  const std::string& word = reader.token(i);
  if (word == "constant") return Interpolation::kConstant;
  if (word == "linear") return Interpolation::kLinear;
  if (word == "smooth") return Interpolation::kSmooth;
  reader.fail("interpolation '" + word + "' is not constant, linear or smooth");
}

}  // namespace

const char* clip_file_kind_name(ClipFileKind kind) {
  return kind == ClipFileKind::kFrames ? "frames" : "keyframes";
}

std::string format_clip(const Clip& source, ClipFileKind kind) {
  const Clip clip =
      kind == ClipFileKind::kFrames && !keyed_every_frame(source) ? bake_clip(source) : source;
  std::vector<const Track*> tracks;
  for (const Track& track : clip.tracks)
    if (!track.keys.empty()) tracks.push_back(&track);
  std::string out = kind == ClipFileKind::kFrames
                        ? "# Animate3D2 animation, a pose for every frame\n"
                        : "# Animate3D2 animation, key frames\n";
  out +=
      "Animate3D2 " + std::to_string(kClipFormatVersion) + " " + clip_file_kind_name(kind) + "\n";
  out += "frame_rate ";
  append_number(out, clip.frame_rate);
  out +=
      "\nrange " + std::to_string(clip.first_frame) + " " + std::to_string(clip.last_frame) + "\n";
  out += std::string("extrapolation ") + extrapolation_name(clip.extrapolation) + "\n";
  out += "joints " + std::to_string(tracks.size()) + "\n";
  for (std::size_t j = 0; j < tracks.size(); ++j)
    out += "joint " + std::to_string(j) + " " + tracks[j]->joint + "\n";
  if (kind == ClipFileKind::kFrames) {
    out += "# frame joint tx ty tz qw qx qy qz sx sy sz\n";
    for (int f = 0; f < clip.frame_count(); ++f)
      for (std::size_t j = 0; j < tracks.size(); ++j) {
        out += std::to_string(clip.first_frame + f) + " " + std::to_string(j);
        append_transform(out, tracks[j]->keys[std::size_t(f)].value);
        out += '\n';
      }
  } else {
    out += "# frame joint tx ty tz qw qx qy qz sx sy sz interpolation\n";
    // Frame order, then joint order: a reader sees the animation as it plays.
    std::vector<std::size_t> next(tracks.size(), 0);
    for (;;) {
      int frame = 0;
      bool any = false;
      for (std::size_t j = 0; j < tracks.size(); ++j)
        if (next[j] < tracks[j]->keys.size() && (!any || tracks[j]->keys[next[j]].frame < frame)) {
          frame = tracks[j]->keys[next[j]].frame;
          any = true;
        }
      if (!any) break;
      for (std::size_t j = 0; j < tracks.size(); ++j) {
        if (next[j] >= tracks[j]->keys.size() || tracks[j]->keys[next[j]].frame != frame) continue;
        const Key& key = tracks[j]->keys[next[j]++];
        out += std::to_string(frame) + " " + std::to_string(j);
        append_transform(out, key.value);
        out += std::string(" ") + interpolation_name(key.interpolation) + "\n";
      }
    }
  }
  out += "end\n";
  return out;
}

Clip parse_clip(std::string text, const std::filesystem::path& file, ClipFileKind* kind_out) {
  TextLineReader reader(std::move(text), file);
  reader.read_header({"Animate3D2", "an Animate3D2 animation", "Animate3D2 VERSION KIND",
                      "Animate3D2 version", kClipFormatVersion, 3});
  ClipFileKind kind;
  if (reader.token(2) == "keyframes")
    kind = ClipFileKind::kKeyFrames;
  else if (reader.token(2) == "frames")
    kind = ClipFileKind::kFrames;
  else
    reader.fail("the kind must be keyframes or frames, not '" + reader.token(2) + "'");

  Clip clip;
  reader.next_record("frame_rate");
  reader.expect_fields(2, "'frame_rate'");
  clip.frame_rate = reader.number(1, "frame rate");
  if (!(clip.frame_rate > 0.0 && clip.frame_rate <= 1000.0))
    reader.fail("the frame rate must lie in (0, 1000]");
  reader.next_record("range");
  reader.expect_fields(3, "'range'");
  const long first = reader.integer(1, "first frame"), last = reader.integer(2, "last frame");
  if (first < -1000000 || last > 1000000 || last < first)
    reader.fail("the range " + std::to_string(first) + " to " + std::to_string(last) +
                " is not a frame range");
  clip.first_frame = int(first);
  clip.last_frame = int(last);
  reader.next_record("extrapolation");
  reader.expect_fields(2, "'extrapolation'");
  if (reader.token(1) == "hold")
    clip.extrapolation = Extrapolation::kHold;
  else if (reader.token(1) == "cycle")
    clip.extrapolation = Extrapolation::kCycle;
  else
    reader.fail("extrapolation must be hold or cycle, not '" + reader.token(1) + "'");
  const long joints = reader.next_count("joints", "joint count");
  if (joints < 0 || joints > 100000) reader.fail("joint count is out of range");
  std::unordered_set<std::string> names;
  for (long j = 0; j < joints; ++j) {
    reader.next_row("joint", 3, "a joint", j);
    const std::string& name = reader.token(2);
    if (!is_valid_joint_name(name))
      reader.fail("joint name '" + name + "' must be 1-64 letters, digits, '_', '.' or '-'");
    if (!names.insert(name).second) reader.fail("joint '" + name + "' is listed twice");
    clip.tracks.push_back({name, {}});
  }

  const std::size_t fields = kind == ClipFileKind::kFrames ? 12 : 13;
  long expected_frame = clip.first_frame, expected_joint = 0;
  long last_frame_seen = std::numeric_limits<long>::min(), last_joint_seen = -1;
  for (;;) {
    if (!reader.next()) reader.fail("the file ends without 'end'");
    if (reader.token(0) == "end") break;
    reader.expect_fields(fields, kind == ClipFileKind::kFrames ? "a frame record" : "a key record");
    const long frame = reader.integer(0, "frame");
    const long joint = reader.integer(1, "joint");
    if (joint < 0 || joint >= joints)
      reader.fail("joint " + std::to_string(joint) + " is not in the joint table");
    if (kind == ClipFileKind::kFrames) {
      if (frame != expected_frame || joint != expected_joint)
        reader.fail("expected frame " + std::to_string(expected_frame) + " joint " +
                    std::to_string(expected_joint) + " (every joint at every frame, in order)");
      if (++expected_joint == joints) {
        expected_joint = 0;
        ++expected_frame;
      }
    } else {
      if (frame < -1000000 || frame > 1000000)
        reader.fail("frame " + std::to_string(frame) + " is out of range");
      if (frame < last_frame_seen || (frame == last_frame_seen && joint <= last_joint_seen))
        reader.fail("keys must come in frame order, each joint once a frame");
      last_frame_seen = frame;
      last_joint_seen = joint;
    }
    Key key;
    key.frame = int(frame);
    key.value = read_transform(reader, 2);
    key.interpolation =
        kind == ClipFileKind::kFrames ? Interpolation::kLinear : read_interpolation(reader, 12);
    clip.tracks[std::size_t(joint)].keys.push_back(key);
  }
  reader.expect_fields(1, "'end'");
  if (kind == ClipFileKind::kFrames && joints > 0 && expected_frame != clip.last_frame + 1)
    reader.fail("the frames stop at " + std::to_string(expected_frame - 1) +
                ", before the range's end " + std::to_string(clip.last_frame));
  if (reader.next()) reader.fail("unexpected content after 'end'");
  if (kind_out) *kind_out = kind;
  return clip;
}

void write_clip(const std::filesystem::path& file, const Clip& clip, ClipFileKind kind) {
  write_file_atomically(file, format_clip(clip, kind));
}

Clip read_clip(const std::filesystem::path& file, ClipFileKind* kind) {
  return parse_clip(read_text_file(file), file, kind);
}

}  // namespace a3d
