// Key-frame clips: interpolation, extrapolation, edits with undo, bake and reduce, .a3d files.
#include "animation/clip.h"
#include "animation/clip_edit.h"
#include "animation/clip_io.h"
#include "animation/pose.h"
#include "engine/file_io.h"
#include "engine/text_file.h"
#include "skeleton/skeleton_io.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace a3d {
namespace {

JointTransform moved_x(double x) {
  JointTransform t;
  t.translation.x = x;
  return t;
}

Clip one_track(std::vector<std::pair<int, double>> keys, Interpolation mode) {
  Clip clip;
  clip.first_frame = 1;
  clip.last_frame = 40;
  Track track{"arm", {}};
  for (const auto& [frame, x] : keys) track.keys.push_back({frame, moved_x(x), mode});
  clip.tracks.push_back(track);
  return clip;
}

double x_at(const Clip& clip, double frame) {
  return sample_track(clip.tracks[0], clip, frame).translation.x;
}

TEST_CASE("each interpolation mode at, between and outside its keys") {
  for (Interpolation mode :
       {Interpolation::kConstant, Interpolation::kLinear, Interpolation::kSmooth}) {
    CAPTURE(interpolation_name(mode));
    const Clip clip = one_track({{10, 0.0}, {20, 10.0}, {30, 4.0}}, mode);
    // At the keys: exactly their values.
    CHECK(x_at(clip, 10) == 0.0);
    CHECK(x_at(clip, 20) == 10.0);
    CHECK(x_at(clip, 30) == 4.0);
    // Outside: held.
    CHECK(x_at(clip, 1) == 0.0);
    CHECK(x_at(clip, 35.5) == 4.0);
    // Between.
    const double mid = x_at(clip, 15);
    if (mode == Interpolation::kConstant) CHECK(mid == 0.0);
    if (mode == Interpolation::kLinear) CHECK(mid == doctest::Approx(5.0));
    if (mode == Interpolation::kSmooth) {
      CHECK(mid > 0.0);
      CHECK(mid < 10.0);
      CHECK(x_at(clip, 12) < x_at(clip, 14));  // rising, eased out of the first key
    }
    CHECK(x_at(clip, 25.25) <= 10.0);
  }
}

TEST_CASE("smooth spans are the cubic Hermite of their keys, worked out by hand") {
  // A span from key a to key b, s = (frame - fa) / h with h = fb - fa, is
  //   x(s) = h00 xa + h10 h ma + h01 xb + h11 h mb,
  //   h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s, h01 = -2s^3 + 3s^2, h11 = s^3 - s^2,
  // with slopes ma, mb per frame: 0 at the first and last key (held outside); at an inner
  // key the chord of its neighbours, limited to 3 times the smaller secant either side.
  //   s:     0.25    0.5    0.75
  //   h00:  54/64    1/2   10/64
  //   h10:   9/64    1/8    3/64
  //   h01:  10/64    1/2   54/64
  //   h11:  -3/64   -1/8   -9/64
  struct Expected {
    double frame, x;
  };
  // Keys 10: 0, 20: 10, 30: 40. At 20 the secants are 1 and 3, the chord 40 / 20 = 2 (under
  // 3 * 1): slope 2, h = 10, so h * m = 20.
  //   10..20: x = 10 h01 + 20 h11: at s 0.25 100/64 - 60/64 = 0.625, at 0.5 5 - 2.5 = 2.5.
  //   20..30: x = 10 h00 + 20 h10 + 40 h01: at 0.25 540/64 + 180/64 + 400/64 = 17.5,
  //           at 0.5 5 + 2.5 + 20 = 27.5, at 0.75 100/64 + 60/64 + 2160/64 = 36.25.
  const Clip rising = one_track({{10, 0.0}, {20, 10.0}, {30, 40.0}}, Interpolation::kSmooth);
  const std::vector<Expected> rising_values = {
      {12.5, 0.625}, {15, 2.5}, {22.5, 17.5}, {25, 27.5}, {27.5, 36.25}};
  // Keys 10: 0, 20: 1, 30: 11. At 20 the secants are 0.1 and 1, the chord 11 / 20 = 0.55 is
  // limited to 3 * 0.1 = 0.3, so h * m = 3: 10..20 at s 0.5 is 0.5 - 3 / 8 = 0.125 (the limit
  // is what keeps it from dipping below 0 near the first key: at 0.25, 10/64 - 9/64 = 1/64).
  const Clip limited = one_track({{10, 0.0}, {20, 1.0}, {30, 11.0}}, Interpolation::kSmooth);
  const std::vector<Expected> limited_values = {{12.5, 1.0 / 64.0}, {15, 0.125}};
  // Jumping around the timeline (backwards, then forwards again) gives the same values.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < rising_values.size(); ++i) {
      const Expected& e = rising_values[pass == 0 ? rising_values.size() - 1 - i : i];
      CAPTURE(e.frame);
      CHECK(x_at(rising, e.frame) == doctest::Approx(e.x).epsilon(1e-12));
    }
  for (const Expected& e : limited_values) {
    CAPTURE(e.frame);
    CHECK(x_at(limited, e.frame) == doctest::Approx(e.x).epsilon(1e-12));
  }
  // A peak (at 20 in 10: 0, 20: 10, 30: 4) is flat, so both its spans ease: 10..20 at s 0.5
  // is 10 h01 = 5, 20..30 is 10 h00 + 4 h01 = 5 + 2 = 7.
  const Clip peak = one_track({{10, 0.0}, {20, 10.0}, {30, 4.0}}, Interpolation::kSmooth);
  CHECK(x_at(peak, 15) == doctest::Approx(5.0).epsilon(1e-12));
  CHECK(x_at(peak, 25) == doctest::Approx(7.0).epsilon(1e-12));
}

TEST_CASE("linear rotation takes the short way round") {
  Clip clip;
  Track track{"head", {}};
  JointTransform a, b;
  b.rotation = glm::angleAxis(glm::radians(350.0), glm::dvec3(0, 0, 1));  // = -10 degrees
  track.keys = {{1, a, Interpolation::kLinear}, {11, b, Interpolation::kLinear}};
  clip.tracks.push_back(track);
  const glm::dquat half = sample_track(clip.tracks[0], clip, 6).rotation;
  const double angle = glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(half.w))));
  CHECK(angle == doctest::Approx(5.0).epsilon(1e-6));
  clip.tracks[0].keys[0].interpolation = Interpolation::kSmooth;
  const glm::dquat smooth = sample_track(clip.tracks[0], clip, 6).rotation;
  CHECK(glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(smooth.w)))) < 10.0);
}

TEST_CASE("the smooth mode never overshoots between two keys") {
  const Clip clip = one_track({{1, 0.0}, {10, 10.0}, {12, 10.0}, {20, 0.0}, {21, 5.0}, {40, 4.9}},
                              Interpolation::kSmooth);
  const auto& keys = clip.tracks[0].keys;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const double lo = std::min(keys[k].value.translation.x, keys[k + 1].value.translation.x);
    const double hi = std::max(keys[k].value.translation.x, keys[k + 1].value.translation.x);
    for (double f = keys[k].frame; f <= keys[k + 1].frame; f += 0.05) {
      const double x = x_at(clip, f);
      REQUIRE(x >= lo - 1e-12);
      REQUIRE(x <= hi + 1e-12);
    }
  }
}

TEST_CASE("cycle repeats the range, the last key blending into the first") {
  Clip clip = one_track({{1, 0.0}, {13, 10.0}}, Interpolation::kLinear);
  clip.last_frame = 24;
  clip.extrapolation = Extrapolation::kCycle;
  CHECK(x_at(clip, 25) == doctest::Approx(0.0));  // one period on: the first key again
  CHECK(x_at(clip, 13 + 24) == doctest::Approx(10.0));
  CHECK(x_at(clip, 19) == doctest::Approx(5.0));    // halfway from 13 back to 25
  CHECK(x_at(clip, -11) == doctest::Approx(10.0));  // and backwards: -11 is 13 a period on
  CHECK(x_at(clip, 7 - 240) == doctest::Approx(x_at(clip, 7)));
}

TEST_CASE("edits shift keys as the timeline promises, and undo and redo restore them") {
  Clip clip = one_track({{5, 1.0}, {10, 2.0}, {20, 3.0}}, Interpolation::kLinear);
  clip.tracks.push_back({"leg", {{10, moved_x(7.0), Interpolation::kSmooth}}});
  const Clip original = clip;
  EditHistory history;

  CHECK(history.execute(std::make_unique<InsertFrames>(10, 3), clip) == "");
  CHECK(clip.tracks[0].keys[0].frame == 5);
  CHECK(clip.tracks[0].keys[1].frame == 13);
  CHECK(clip.tracks[0].keys[2].frame == 23);
  CHECK(clip.tracks[1].keys[0].frame == 13);
  CHECK(clip.last_frame == 43);

  CHECK(history.execute(std::make_unique<RemoveFrames>(4, 2), clip) == "");  // frames 4 and 5
  CHECK(clip.tracks[0].keys.size() == 2);  // the key at 5 went with its frame
  CHECK(clip.tracks[0].keys[0].frame == 11);
  CHECK(clip.tracks[0].keys[1].frame == 21);
  CHECK(clip.last_frame == 41);

  JointTransform pose = moved_x(9.0);
  CHECK(history.execute(std::make_unique<InsertKeys>(
                            30, std::vector<InsertKeys::Entry>{{"arm", pose}, {"neck", pose}}),
                        clip) == "");
  CHECK(clip.find_track("neck") != nullptr);
  CHECK(clip.find_track("arm")->key_at(30) != nullptr);
  CHECK(history.execute(std::make_unique<MoveKeys>(30, -5, std::vector<std::string>{"arm"}),
                        clip) == "");
  CHECK(clip.find_track("arm")->key_at(25) != nullptr);
  CHECK(clip.find_track("neck")->key_at(30) != nullptr);
  CHECK(history.execute(std::make_unique<DeleteKeys>(11, std::vector<std::string>{"arm"}), clip) ==
        "");
  CHECK(clip.find_track("arm")->key_at(11) == nullptr);
  CHECK(clip.find_track("leg")->key_at(11) != nullptr);  // only the arm had a key at 11
  CHECK(history.execute(std::make_unique<DeleteKeys>(99), clip) == "no key at frame 99");
  CHECK(history.execute(std::make_unique<SetTiming>(1, 60, 30.0), clip) == "");
  CHECK(clip.frame_rate == 30.0);

  while (history.undo(clip)) {
  }
  CHECK(format_clip(clip, ClipFileKind::kKeyFrames) ==
        format_clip(original, ClipFileKind::kKeyFrames));
  CHECK(history.redo(clip));
  CHECK(clip.last_frame == 43);
  CHECK(history.undo_name() == "Insert frames");
}

Clip walk_clip() {
  Clip clip;
  clip.first_frame = 1;
  clip.last_frame = 48;
  clip.extrapolation = Extrapolation::kCycle;
  const char* joints[] = {"hip", "knee", "ankle"};
  for (int j = 0; j < 3; ++j) {
    Track track{joints[j], {}};
    for (int f = 1; f <= 48; f += 12) {
      JointTransform t;
      t.rotation = glm::angleAxis(glm::radians(20.0 * std::sin(f * 0.3 + j)), glm::dvec3(1, 0, 0));
      t.translation = {0.01 * j, 0.02 * std::cos(f * 0.2), 0.0};
      track.keys.push_back({f, t, f == 25 ? Interpolation::kLinear : Interpolation::kSmooth});
    }
    clip.tracks.push_back(track);
  }
  return clip;
}

TEST_CASE("bake, then reduce, gives back the motion within the tolerance") {
  const Clip clip = walk_clip();
  const Clip baked = bake_clip(clip);
  CHECK(baked.key_count() == 3u * 48u);
  for (int f = 1; f <= 48; ++f)
    for (std::size_t t = 0; t < 3; ++t)
      REQUIRE(transform_difference(sample_track(baked.tracks[t], baked, f),
                                   sample_track(clip.tracks[t], clip, f)) < 1e-12);
  for (double tolerance : {1e-2, 1e-3, 1e-4}) {
    CAPTURE(tolerance);
    const Clip reduced = reduce_clip(baked, tolerance);
    for (int f = 1; f <= 48; ++f)
      for (std::size_t t = 0; t < 3; ++t)
        REQUIRE(transform_difference(sample_track(reduced.tracks[t], reduced, f),
                                     sample_track(clip.tracks[t], clip, f)) <= tolerance);
    CHECK(reduced.key_count() < (tolerance > 1e-4 ? baked.key_count() / 2 : baked.key_count()));
  }
  CHECK(reduce_clip(baked, 1e-2).key_count() <= clip.key_count() + 6);
  // The key counts docs/algorithm.md ("Bake and reduce") gives for this walk: 16, 29 and 65
  // keys (of 144 baked); 2 keys of margin, so a compiler's rounding may move a frame's error
  // across the tolerance but a reduce that keeps noticeably more (or fewer) keys fails here and
  // the docs must change with it.
  const std::pair<double, std::size_t> documented[] = {{1e-2, 16}, {1e-3, 29}, {1e-4, 65}};
  for (const auto& [tolerance, keys] : documented) {
    CAPTURE(tolerance);
    const std::size_t reduced = reduce_clip(baked, tolerance).key_count();
    MESSAGE("walk reduced at " << tolerance << ": " << reduced << " keys");
    CHECK(reduced + 2 >= keys);
    CHECK(reduced <= keys + 2);
  }
}

// Field by field, exactly (keys have no tangents of their own: the smooth mode's slopes come
// from the neighbouring keys, so equal keys give equal curves).
void check_same_clip(const Clip& back, const Clip& clip) {
  CHECK(back.frame_rate == clip.frame_rate);
  CHECK(back.first_frame == clip.first_frame);
  CHECK(back.last_frame == clip.last_frame);
  CHECK(back.extrapolation == clip.extrapolation);
  REQUIRE(back.tracks.size() == clip.tracks.size());
  for (std::size_t t = 0; t < clip.tracks.size(); ++t) {
    CAPTURE(t);
    CHECK(back.tracks[t].joint == clip.tracks[t].joint);
    REQUIRE(back.tracks[t].keys.size() == clip.tracks[t].keys.size());
    for (std::size_t k = 0; k < clip.tracks[t].keys.size(); ++k) {
      CAPTURE(k);
      const Key& a = back.tracks[t].keys[k];
      const Key& b = clip.tracks[t].keys[k];
      CHECK(a.frame == b.frame);
      CHECK(a.value.translation == b.value.translation);
      CHECK(a.value.rotation == b.value.rotation);
      CHECK(a.value.scale == b.value.scale);
      CHECK(a.interpolation == b.interpolation);
    }
  }
}

TEST_CASE("a clip saved and loaded is identical, in both kinds") {
  test::ScratchDir dir;
  const Clip clip = walk_clip();
  write_clip(dir / "walk.a3d", clip, ClipFileKind::kKeyFrames);
  ClipFileKind kind = ClipFileKind::kFrames;
  const Clip back = read_clip(dir / "walk.a3d", &kind);
  CHECK(kind == ClipFileKind::kKeyFrames);
  check_same_clip(back, clip);
  write_clip(dir / "walk-frames.a3d", clip, ClipFileKind::kFrames);
  const Clip frames = read_clip(dir / "walk-frames.a3d", &kind);
  CHECK(kind == ClipFileKind::kFrames);
  CHECK(frames.key_count() == 3u * 48u);
  check_same_clip(frames, bake_clip(clip));
}

// Every malformed variant of a valid file that changes one line: removed, or with one field
// spoiled. Each must be refused naming that line or a later one (where the damage shows),
// never accepted quietly.
void check_every_variant_is_refused(const std::string& text, ClipFileKind kind) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto join = [&](const std::vector<std::string>& parts) {
    std::string s;
    for (const auto& p : parts) s += p + "\n";
    return s;
  };
  int variants = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty() || lines[i][0] == '#') continue;
    const bool key_record = kind == ClipFileKind::kKeyFrames && std::isdigit(lines[i][0]);
    if (!key_record) {  // a key less is still a valid clip; any other line less is not
      std::vector<std::string> removed = lines;
      removed.erase(removed.begin() + std::ptrdiff_t(i));
      CAPTURE(i);
      CHECK_THROWS_AS(parse_clip(join(removed), "bad.a3d"), TextFileError);
      ++variants;
    }
    std::istringstream fields(lines[i]);
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);
    for (std::size_t f = 0; f < tokens.size(); ++f) {
      for (const char* spoil : {"x", "nan", "1e999", "-7"}) {
        std::vector<std::string> changed = tokens;
        if (changed[f] == spoil) continue;
        changed[f] = spoil;
        std::vector<std::string> variant = lines;
        std::string line;
        for (const auto& t : changed) line += (line.empty() ? "" : " ") + t;
        variant[i] = line;
        std::string error = "accepted";
        try {
          const Clip c = parse_clip(join(variant), "bad.a3d");
          // Another joint name is still a name, and "-7" is a fine translation or scale: such
          // variants must still give a sound clip.
          const bool name_field = tokens[0] == "joint" && f == 2;
          if (c.validate().empty() && (name_field || std::string(spoil) == "-7")) error = "fine";
        } catch (const TextFileError& e) {
          error = e.what();
        }
        CAPTURE(line);
        if (error == "fine") continue;
        // Named at this line, or where the damage shows (a range that no longer matches the
        // frame records is found at the first record).
        REQUIRE(error.rfind("bad.a3d:", 0) == 0);
        CHECK(std::stoul(error.substr(8)) >= i + 1);
        ++variants;
      }
    }
  }
  CHECK(variants > 100);
}

TEST_CASE("every malformed .a3d variant is rejected with its line") {
  Clip clip = walk_clip();
  clip.last_frame = 4;  // a short frame-based file, so every line of it can be spoiled
  for (auto& track : clip.tracks)
    for (auto& key : track.keys) key.frame = 1 + (key.frame - 1) / 12;
  check_every_variant_is_refused(format_clip(clip, ClipFileKind::kKeyFrames),
                                 ClipFileKind::kKeyFrames);
  check_every_variant_is_refused(format_clip(clip, ClipFileKind::kFrames), ClipFileKind::kFrames);
  // And the things a careless editor does.
  auto error_of = [](const std::string& text) {
    try {
      parse_clip(text, "e.a3d");
    } catch (const TextFileError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head =
      "Animate3D2 1 keyframes\nframe_rate 24\nrange 1 10\nextrapolation hold\njoints 1\njoint 0 "
      "arm\n";
  CHECK(error_of(head + "1 0 0 0 0 1 0 0 0 1 1 1 smooth\nend\n") == "accepted");
  CHECK(error_of(head + "1 0 0 0 0 2 0 0 0 1 1 1 smooth\nend\n")
            .find("e.a3d:7: the rotation is not a unit") != std::string::npos);
  CHECK(error_of(head + "5 0 0 0 0 1 0 0 0 1 1 1 smooth\n2 0 0 0 0 1 0 0 0 1 1 1 smooth\nend\n")
            .find("e.a3d:8: keys must come in frame order") != std::string::npos);
  CHECK(error_of(head + "1 0 0 0 0 1 0 0 0 1 1 1 bouncy\nend\n").find("interpolation 'bouncy'") !=
        std::string::npos);
  CHECK(error_of(head + "1 0 0 0 0 1 0 0 0 1 1 1 smooth\n").find("without 'end'") !=
        std::string::npos);
  CHECK(error_of("Animate3D2 9 keyframes\n").find("version 9 is not supported") !=
        std::string::npos);
}

TEST_CASE("a clip binds to any skeleton with its joints and reports the others") {
  Skeleton skeleton;
  skeleton.joints = {
      {"root", -1, {0, 0, 0}, 1}, {"hip", 0, {0, -1, 0}, 1}, {"knee", 1, {0, -2, 0}, 1}};
  const Clip clip = walk_clip();
  std::vector<std::string> unknown;
  const BoundClip bound = bind_clip(clip, skeleton, &unknown);
  CHECK(unknown == std::vector<std::string>{"ankle"});
  Pose pose;
  evaluate_pose(bound, 5.5, pose);
  REQUIRE(pose.local.size() == 3);
  CHECK(pose.local[0].rotation == glm::dquat(1, 0, 0, 0));  // untracked: at rest
  CHECK(pose.local[1].rotation == sample_track(clip.tracks[0], clip, 5.5).rotation);
}

}  // namespace
}  // namespace a3d

namespace a3d {

TEST_CASE("the shipped sample rig and loop are exactly what make_sample_animation makes") {
  test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  std::filesystem::copy_file(assets / "elephant.off", dir / "elephant.off");
  const std::string command =
      std::string(ANIMATE3D_MAKE_SAMPLE) + " '" + dir.path().string() + "' > /dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  for (const char* name : {"elephant.skel", "elephant.weights", "elephant.a3d"}) {
    CAPTURE(std::string(name));
    CHECK(read_file(dir / name) == read_file(assets / name));
  }
  // And the loop animates joints the sample's skeleton has, seamlessly.
  const Clip clip = read_clip(assets / "elephant.a3d");
  std::vector<std::string> unknown;
  bind_clip(clip, read_skeleton(assets / "elephant.skel"), &unknown);
  CHECK(unknown.empty());
  for (const Track& track : clip.tracks)
    CHECK(transform_difference(sample_track(track, clip, clip.first_frame),
                               sample_track(track, clip, clip.last_frame + 1)) < 1e-12);
}

TEST_CASE("a renamed joint's track follows it; a deleted joint's track goes") {
  Clip clip;
  clip.tracks = {{"knee", {{1, {}, Interpolation::kLinear}}}, {"hip", {}}};
  CHECK(rename_track(clip, "knee", "knee.L"));
  CHECK(clip.find_track("knee") == nullptr);
  REQUIRE(clip.find_track("knee.L") != nullptr);
  CHECK(clip.find_track("knee.L")->keys.size() == 1);
  CHECK_FALSE(rename_track(clip, "elbow", "elbow.L"));
  CHECK(rename_track(clip, "knee.L", "hip"));  // replaces the stale track of that name
  CHECK(clip.tracks.size() == 1);
  CHECK(clip.validate().empty());
  CHECK(remove_track(clip, "hip"));
  CHECK(clip.tracks.empty());
  CHECK_FALSE(remove_track(clip, "hip"));
}

TEST_CASE("Euler angles read back from a rotation give that rotation") {
  for (const glm::dvec3 degrees :
       {glm::dvec3(0, 0, 0), glm::dvec3(60, 0, 0), glm::dvec3(10, -35, 170),
        glm::dvec3(-120, 45, -80), glm::dvec3(30, 90, 10), glm::dvec3(0, -90, 45)}) {
    CAPTURE(degrees);
    const glm::dquat q = rotation_from_euler_degrees(degrees);
    const glm::dvec3 back = euler_degrees_from_rotation(q);
    const glm::dquat again = rotation_from_euler_degrees(back);
    CHECK(std::abs(glm::dot(q, again)) == doctest::Approx(1.0).epsilon(1e-9));
    if (std::abs(degrees.y) < 89.0) {
      CHECK(back.x == doctest::Approx(degrees.x));
      CHECK(back.y == doctest::Approx(degrees.y));
      CHECK(back.z == doctest::Approx(degrees.z));
    }
  }
}

}  // namespace a3d
