// BVH motion capture: the reader's conventions and strict errors, garbage that must not crash
// it, the CMU capture, and our clips written as BVH and read back to the same joint positions.
#include "animation/bvh.h"
#include "animation/clip.h"
#include "animation/clip_io.h"
#include "animation/pose.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace a3d {
namespace {

// A root that moves and turns, an arm with an End Site, and a joint with no channels.
constexpr const char* kSmall =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Left Arm\n"
    "\t{\n"
    "\t\tOFFSET 1 2 3\n"
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 -1 0\n"
    "\t\t}\n"
    "\t}\n"
    "\tJOINT Still\n"
    "\t{\n"
    "\t\tOFFSET -1 0 0\n"
    "\t\tCHANNELS 0\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.0333333\n"
    "0 10 0 0 0 0 0 0 0\n"
    "1.5 10 -2 90 0 0 0 0 45\n";

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The error parse_bvh gives for `text`, or "" when it reads.
std::string error_of(const std::string& text, const char* name = "bad.bvh") {
  try {
    parse_bvh(text, name);
  } catch (const BvhError& error) {
    return error.what();
  }
  return "";
}

glm::dquat turn(double degrees, glm::dvec3 axis) {
  return glm::angleAxis(glm::radians(degrees), axis);
}

bool near(const glm::dvec3& a, const glm::dvec3& b, double tolerance = 1e-12) {
  return glm::length(a - b) <= tolerance;
}

}  // namespace

TEST_CASE("a small BVH: joints, End Site, channels, frames and values") {
  const BvhMotion motion = parse_bvh(kSmall, "small.bvh");
  REQUIRE(motion.joints.size() == 4);
  CHECK(motion.joints[0].name == "Hips");
  CHECK(motion.joints[0].parent == -1);
  CHECK(motion.joints[0].channels.size() == 6);
  CHECK(motion.joints[1].name == "Left Arm");  // the rest of the line, space and all
  CHECK(motion.joints[1].parent == 0);
  CHECK(motion.joints[1].offset == glm::dvec3(1, 2, 3));
  CHECK(motion.joints[1].first_channel == 6);
  CHECK(motion.joints[2].end_site);
  CHECK(motion.joints[2].name == "Left Arm_end");
  CHECK(motion.joints[2].parent == 1);
  CHECK(motion.joints[2].channels.empty());
  CHECK(motion.joints[3].name == "Still");
  CHECK(motion.joints[3].parent == 0);
  CHECK(motion.joints[3].channels.empty());
  CHECK(motion.channel_count() == 9);
  CHECK(motion.frame_count == 2);
  CHECK(motion.frame_time == 0.0333333);
  CHECK(motion.values.size() == 18);
  CHECK(motion.frame(1)[3] == 90.0);
  CHECK(motion.find("Still") == 3);
  CHECK(motion.find("Left Arm_end") == -1);  // End Sites are not looked up by name
  CHECK(motion.validate().empty());

  // Frame 0: the root where its position channels put it, everything else at its offsets.
  const auto rest = bvh_joint_positions(motion, 0);
  CHECK(near(rest[0], {0, 10, 0}));
  CHECK(near(rest[1], {1, 12, 3}));
  CHECK(near(rest[2], {1, 11, 3}));
  CHECK(near(rest[3], {-1, 10, 0}));
  // Frame 1: the root turned 90 degrees about Z, the arm 45 about its own Y.
  const auto global = bvh_global_transforms(motion, 1);
  const glm::dquat root = turn(90, {0, 0, 1});
  CHECK(near(global[0].position, {1.5, 10, -2}));
  CHECK(near(global[1].position, glm::dvec3(1.5, 10, -2) + root * glm::dvec3(1, 2, 3)));
  const glm::dquat arm = root * turn(45, {0, 1, 0});
  CHECK(glm::length(glm::dvec4(global[1].rotation.w - arm.w, global[1].rotation.x - arm.x,
                               global[1].rotation.y - arm.y, global[1].rotation.z - arm.z)) <
        1e-12);
  CHECK(near(global[2].position, global[1].position + arm * glm::dvec3(0, -1, 0)));
  CHECK(near(global[3].position, glm::dvec3(1.5, 10, -2) + root * glm::dvec3(-1, 0, 0)));
  CHECK(test::thrown_kind([&] { bvh_joint_positions(motion, 2); }) == ErrorKind::kInternal);
  CHECK(test::thrown_kind([&] { bvh_joint_positions(motion, -1); }) == ErrorKind::kInternal);
}

TEST_CASE("rotation channels multiply in file order: the first channel turns last") {
  // Zrotation 90 then Xrotation 90: R = Rz * Rx, so (0, 0, 1) goes to (0, -1, 0) by X, then to
  // (1, 0, 0) by Z. The other order would give (0, -1, 0).
  const std::string text =
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 Zrotation Xrotation\n"
      "JOINT b\n{\nOFFSET 0 0 1\nCHANNELS 0\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n90 90\n";
  CHECK(near(bvh_joint_positions(parse_bvh(text, "order.bvh"), 0)[1], {1, 0, 0}, 1e-12));

  // Every order of the three axes, position channels mixed in anywhere.
  const char* axes[] = {"X", "Y", "Z"};
  const glm::dvec3 unit[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double angles[] = {30.0, -50.0, 75.0};
  int order[] = {0, 1, 2};
  do {
    std::string channels, values;
    glm::dquat expected(1, 0, 0, 0);
    for (int k = 0; k < 3; ++k) {
      channels +=
          std::string(" ") + axes[order[k]] + "rotation " + axes[order[(k + 1) % 3]] + "position";
      values += " " + std::to_string(angles[k]) + " " + std::to_string(double(k + 1));
      expected = expected * turn(angles[k], unit[order[k]]);
    }
    CAPTURE(channels);
    const std::string file = "HIERARCHY\nROOT r\n{\nOFFSET 9 9 9\nCHANNELS 6" + channels +
                             "\nEnd Site\n{\nOFFSET 0.5 -2 0.25\n}\n}\nMOTION\nFrames: 1\n"
                             "Frame Time: 0.01\n" +
                             values + "\n";
    const BvhMotion motion = parse_bvh(file, "orders.bvh");
    const auto global = bvh_global_transforms(motion, 0);
    // The position channels replace the OFFSET: axis order[(k + 1) % 3] holds k + 1.
    glm::dvec3 position(0.0);
    for (int k = 0; k < 3; ++k) position[order[(k + 1) % 3]] = double(k + 1);
    CHECK(near(global[0].position, position));
    CHECK(near(global[1].position, position + expected * glm::dvec3(0.5, -2, 0.25), 1e-12));
  } while (std::next_permutation(order, order + 3));
}

TEST_CASE("6-channel joints below the root, a position channel alone, several roots") {
  const std::string text =
      "HIERARCHY\n"
      "ROOT first\n{\n OFFSET 1 0 0\n CHANNELS 3 Yrotation Xrotation Zrotation\n"
      " JOINT slider\n {\n  OFFSET 0 1 0\n"
      "  CHANNELS 6 Xrotation Yrotation Zrotation Xposition Yposition Zposition\n"
      "  JOINT lift\n  {\n   OFFSET 0 3 0\n   CHANNELS 1 Yposition\n"
      "   End Site\n   {\n    OFFSET 0 0 1\n   }\n  }\n }\n}\n"
      "ROOT second\n{\n OFFSET 0 0 5\n CHANNELS 0\n End Site\n {\n  OFFSET 1 0 0\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.5\n"
      "0 0 0  0 0 0 2 4 6  7\n";
  const BvhMotion motion = parse_bvh(text, "roots.bvh");
  REQUIRE(motion.joints.size() == 6);
  CHECK(motion.joints[4].name == "second");
  CHECK(motion.joints[4].parent == -1);
  const auto positions = bvh_joint_positions(motion, 0);
  CHECK(near(positions[0], {1, 0, 0}));
  CHECK(near(positions[1], {3, 4, 6}));   // the channels, not the offset
  CHECK(near(positions[2], {3, 11, 6}));  // Yposition replaces y; x and z keep the offset's
  CHECK(near(positions[3], {3, 11, 7}));
  CHECK(near(positions[4], {0, 0, 5}));
  CHECK(near(positions[5], {1, 0, 5}));
}

TEST_CASE("CRLF, CR-only, tabs, a byte order mark and a '{' on the joint's line read alike") {
  const BvhMotion lf = parse_bvh(kSmall, "lf.bvh");
  for (const std::string& text :
       {replace_all(kSmall, "\n", "\r\n"), replace_all(kSmall, "\n", "\r"),
        "\xEF\xBB\xBF" + replace_all(replace_all(kSmall, "\t", " \t "), " 0 ", "\t0\t"),
        replace_all(replace_all(kSmall, "Left Arm\n\t{", "Left Arm {"), "End Site\n\t\t{",
                    "End Site {"),
        replace_all(replace_all(kSmall, "Frames: 2", "frames :  2"), "CHANNELS 0", "channels 0")}) {
    const BvhMotion other = parse_bvh(text, "other.bvh");
    REQUIRE(other.joints.size() == lf.joints.size());
    for (std::size_t j = 0; j < lf.joints.size(); ++j) {
      CHECK(other.joints[j].name == lf.joints[j].name);
      CHECK(other.joints[j].offset == lf.joints[j].offset);
      CHECK(other.joints[j].channels == lf.joints[j].channels);
    }
    CHECK(other.values == lf.values);
  }
  // Line numbers count a lone CR as a line end.
  const std::string cr =
      replace_all(replace_all(kSmall, "CHANNELS 0", "CHANNELS 0 Wrotation"), "\n", "\r");
  CHECK(error_of(cr).find("bad.bvh:18: ") == 0);
  CHECK(
      error_of(replace_all(replace_all(kSmall, "CHANNELS 0", "CHANNELS 0 Wrotation"), "\n", "\r\n"))
          .find("bad.bvh:18: ") == 0);
}

TEST_CASE("the examples in docs/formats.md read as they say") {
  const std::string doc = read_text_file(test::source_dir() / "docs" / "formats.md");
  const auto block_after = [&doc](const std::string& heading) {
    const std::size_t start = doc.find("```\n", doc.find(heading)) + 4;
    return doc.substr(start, doc.find("```\n", start) - start);
  };
  const BvhMotion read = parse_bvh(block_after("### What is read"), "formats.md");
  REQUIRE(read.joints.size() == 3);
  CHECK(read.joints[1].name == "Left Up Leg");
  CHECK(read.frame_count == 2);
  const BvhMotion written = parse_bvh(block_after("### What is written"), "formats.md");
  REQUIRE(written.joints.size() == 4);
  CHECK(written.joints[3].end_site);
  CHECK(near(bvh_joint_positions(written, 0)[2], {0, 0, 0}, 1e-15));
}

TEST_CASE("frames past the count the file states are read, as Blender reads them") {
  const std::string small = kSmall;
  const BvhMotion motion = parse_bvh(replace_all(small, "Frames: 2", "Frames: 1"), "short.bvh");
  CHECK(motion.frame_count == 2);
  CHECK(motion.declared_frames == 1);
  CHECK(motion.validate().empty());
  CHECK(parse_bvh(small, "exact.bvh").declared_frames == -1);
  // assimp's boxing capture says 3069 frames and holds 3070.
  const BvhMotion boxing = read_bvh(test::assimp_model("BVH/Boxing_Toes.bvh"));
  CHECK(boxing.frame_count == 3070);
  CHECK(boxing.declared_frames == 3069);
}

TEST_CASE("every error names the file and the line") {
  struct Case {
    std::string text;
    int line;
    const char* says;
  };
  const std::string small = kSmall;
  const std::vector<Case> cases = {
      {"", 0, "empty file"},
      {"HIERARCHY\n", 1, "ends before any ROOT"},
      {"HIERACHY\nROOT a\n", 1, "must be HIERARCHY"},
      {replace_all(small, "\t{\n\t\tOFFSET 1 2 3", "\t\tOFFSET 1 2 3"), 7,
       "expected '{' after JOINT 'Left Arm' (line 6)"},
      {replace_all(small, "\t\t\tOFFSET 0 -1 0\n", "\t\t\tOFFSET 0 -1 0\n\t\t\tJOINT x\n"), 13,
       "JOINT 'x' inside an End Site"},
      {replace_all(small, "\t\t}\n\t}\n", "\t\t}\n"), 20,
       "MOTION while ROOT 'Hips' (line 2) is open"},
      {small.substr(0, small.find("MOTION")) + "}\nMOTION\n", 21, "'}' with nothing open"},
      {small.substr(0, small.find("\t}\n}\nMOTION")), 18, "ends inside JOINT 'Still' (line 15)"},
      {replace_all(small, "JOINT Still", "JOINT  \t"), 15, "JOINT with no name"},
      {replace_all(small, "ROOT Hips", "ROOT"), 2, "ROOT with no name"},
      {replace_all(small, "Xrotation Yrotation\n", "Xrotation Yrot\n"), 5,
       "unknown channel 'Yrot'"},
      {replace_all(small, "CHANNELS 3", "CHANNELS 4"), 9, "CHANNELS 4 names 3 channels"},
      {replace_all(small, "CHANNELS 3 Zrotation Xrotation", "CHANNELS 3 Zrotation Zrotation"), 9,
       "twice"},
      {replace_all(small, "CHANNELS 0", "CHANNELS 7 a b c d e f g"), 18, "is not 0 to 6"},
      {replace_all(small, "OFFSET 1 2 3", "OFFSET 1 2"), 8, "OFFSET needs 3 numbers, found 2"},
      {replace_all(small, "OFFSET 1 2 3", "OFFSET 1 two 3"), 8, "'two' is not a number"},
      {replace_all(small, "\t\tOFFSET -1 0 0\n", ""), 18, "JOINT 'Still' (line 15) has no OFFSET"},
      {replace_all(small, "JOINT Still", "JOINT Left Arm"), 15,
       "a second joint named 'Left Arm' (the first is on line 6)"},
      {replace_all(small, "JOINT Still", "ROOT Still"), 15, "ROOT inside ROOT 'Hips'"},
      {replace_all(small, "\t\t\tOFFSET 0 -1 0\n", "\t\t\tOFFSET 0 -1 0\n\t\t\tCHANNELS 0\n"), 13,
       "End Site has no CHANNELS"},
      {replace_all(small, "\tJOINT Still", "\tBONE Still"), 15, "unknown keyword 'BONE'"},
      {replace_all(small, "Frames: 2", "Frames 2"), 22, "expected 'Frames: N'"},
      {replace_all(small, "Frames: 2", "Frames: -2"), 22, "not a whole number"},
      {replace_all(small, "Frame Time: 0.0333333", "Frame Time: 0"), 23, "above 0"},
      {replace_all(small, "Frame Time: 0.0333333", "Frame Tim: 0.1"), 23,
       "expected 'Frame Time: SECONDS'"},
      {replace_all(small, "0 10 0 0 0 0 0 0 0\n", "0 10 0 0 0 0 0 0\n"), 24,
       "frame 1 has 8 numbers; the hierarchy has 9 channels"},
      {replace_all(small, "0 10 0 0 0 0 0 0 0\n", "0 10 0 0 0 0 0 0 0 0 0\n"), 24,
       "frame 1 has 11 numbers"},
      {replace_all(small, "1.5 10 -2", "1.5 1O -2"), 25, "'1O' is not a number"},
      {replace_all(small, "1.5 10 -2", "1.5 nan -2"), 25, "'nan' is not a number"},
      {replace_all(small, "Frames: 2", "Frames: 3"), 25,
       "ends after 2 frames; 'Frames: 3' promised more"},
      {small.substr(0, small.find("MOTION")), 20, "ends before MOTION"},
      {small.substr(0, small.find("Frame Time")), 22, "ends before 'Frame Time:'"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.text);
    const std::string message = error_of(c.text);
    CAPTURE(message);
    REQUIRE(!message.empty());
    const std::string place = c.line > 0 ? "bad.bvh:" + std::to_string(c.line) + ": " : "bad.bvh: ";
    CHECK(message.find(place) == 0);
    CHECK(message.find(c.says) != std::string::npos);
  }
  // read_bvh names the file it could not open.
  try {
    read_bvh("/no/such/file.bvh");
    FAIL("read a file that does not exist");
  } catch (const TextFileError& error) {
    CHECK(std::string(error.what()).find("/no/such/file.bvh") != std::string::npos);
  }
}

TEST_CASE("truncated files and flipped bytes give errors, never a crash or a hang") {
  const std::string cmu = read_text_file(test::test_data_dir() / "motion" / "01_01.bvh");
  // The hierarchy and a few frames of the real capture, Frames: made to match.
  std::size_t cut = cmu.find("MOTION");
  for (int line = 0; line < 6; ++line) cut = cmu.find('\n', cut) + 1;
  std::string capture = cmu.substr(0, cut);
  capture = replace_all(capture, "Frames: 2752", "Frames: 3");
  REQUIRE(parse_bvh(capture, "capture.bvh").frame_count == 3);

  int read = 0, refused = 0;
  const auto attempt = [&](const std::string& text) {
    try {
      const BvhMotion motion = parse_bvh(text, "fuzz.bvh");
      CHECK(motion.validate().empty());
      if (motion.frame_count > 0) bvh_joint_positions(motion, motion.frame_count - 1);
      ++read;
    } catch (const BvhError& error) {
      CHECK(std::string(error.what()).find("fuzz.bvh:") == 0);
      ++refused;
    }
  };
  for (const std::string& text : {std::string(kSmall), capture})
    for (std::size_t size = 0; size < text.size(); size += (text.size() > 2000 ? 7 : 1))
      attempt(text.substr(0, size));
  std::mt19937 random(20240501);
  const char bytes[] = {'{', '}', '\n', '\r', ' ', '\t', '-', '.', 'e', '9', '\0', '\xff', 'x'};
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = trial % 2 ? std::string(kSmall) : capture;
    const int flips = 1 + int(random() % 4);
    for (int f = 0; f < flips; ++f) {
      const std::size_t at = random() % text.size();
      text[at] = random() % 3 == 0 ? char(random()) : bytes[random() % sizeof bytes];
    }
    attempt(text);
  }
  CHECK(read > 0);
  CHECK(refused > 1000);
  // A frame count no file could hold reserves nothing it cannot fill; deep nesting is a stack
  // of indices, not recursion.
  attempt(replace_all(kSmall, "Frames: 2", "Frames: 2000000000"));
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n";
  for (int j = 0; j < 100000; ++j) deep += "JOINT j" + std::to_string(j) + "\n{\nOFFSET 0 1 0\n";
  deep += "MOTION\n";
  CHECK(error_of(deep).find("is open: a '}' is missing") != std::string::npos);
}

TEST_CASE("the CMU capture 01_01: joints and frames as the file states, a standing figure") {
  const std::filesystem::path file = test::test_data_dir() / "motion" / "01_01.bvh";
  const std::string text = read_text_file(file);
  // What the file says, counted by hand: ROOT and JOINT lines, End Site lines, Frames:.
  int joints = 0, end_sites = 0, frames = -1;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "ROOT" || word == "JOINT") ++joints;
    if (word == "End") ++end_sites;
    if (word == "Frames:") words >> frames;
  }
  const BvhMotion motion = read_bvh(file);
  CHECK(int(motion.joints.size()) == joints + end_sites);
  CHECK(std::count_if(motion.joints.begin(), motion.joints.end(),
                      [](const BvhJoint& j) { return j.end_site; }) == end_sites);
  CHECK(motion.frame_count == frames);
  CHECK(motion.frame_count == 2752);
  CHECK(motion.frame_time == doctest::Approx(1.0 / 120.0).epsilon(1e-4));
  CHECK(motion.channel_count() == 6 + 3 * (joints - 1));
  CHECK(motion.values.size() == std::size_t(frames) * std::size_t(motion.channel_count()));

  // The first frame: the head above the hips, the feet (toes, their End Sites) lowest (Y up).
  const auto positions = bvh_joint_positions(motion, 0);
  const int hips = motion.find("Hips"), head = motion.find("Head");
  REQUIRE(hips == 0);
  REQUIRE(head > 0);
  CHECK(positions[std::size_t(head)].y > positions[std::size_t(hips)].y + 5.0);
  const auto lowest = std::min_element(positions.begin(), positions.end(),
                                       [](const auto& a, const auto& b) { return a.y < b.y; });
  const BvhJoint& low = motion.joints[std::size_t(lowest - positions.begin())];
  const std::string low_name =
      low.end_site ? motion.joints[std::size_t(low.parent)].name : low.name;
  CAPTURE(low_name);
  CHECK((low_name.find("Foot") != std::string::npos || low_name.find("Toe") != std::string::npos));
  for (const char* foot : {"LeftFoot", "RightFoot"})
    CHECK(positions[std::size_t(motion.find(foot))].y < positions[std::size_t(hips)].y - 10.0);
  // And through the whole take the head stays above the hips (the subject never lies down).
  for (int f = 0; f < motion.frame_count; f += 97) {
    const auto at = bvh_joint_positions(motion, f);
    CHECK(at[std::size_t(head)].y > at[std::size_t(hips)].y);
  }
}

namespace {

// The largest distance, over every frame, between the joints of `skeleton` posed by `clip`
// and those of the BVH written from them and read back.
double round_trip_error(const Skeleton& skeleton, const Clip& clip, const test::ScratchDir& dir,
                        BvhMotion* written = nullptr) {
  std::vector<int> skeleton_joint;
  const BvhMotion motion = bvh_from_clip(skeleton, clip, &skeleton_joint);
  const std::filesystem::path file = dir / "round.bvh";
  write_bvh(file, motion);
  const BvhMotion back = read_bvh(file);
  REQUIRE(back.joints.size() == motion.joints.size());
  REQUIRE(back.frame_count == clip.frame_count());
  CHECK(back.frame_time == 1.0 / clip.frame_rate);
  CHECK(back.values == motion.values);  // numbers written bit for bit
  const BoundClip bound = bind_clip(clip, skeleton);
  Pose pose = Pose::rest(skeleton);
  double worst = 0.0;
  for (int f = 0; f < back.frame_count; ++f) {
    evaluate_pose(bound, double(clip.first_frame + f), pose);
    const auto ours = posed_joint_positions(skeleton, pose);
    const auto theirs = bvh_joint_positions(back, f);
    for (std::size_t b = 0; b < theirs.size(); ++b)
      if (skeleton_joint[b] >= 0)
        worst = std::max(worst, glm::length(theirs[b] - ours[std::size_t(skeleton_joint[b])]));
  }
  if (written) *written = back;
  return worst;
}

double diagonal_of(const std::filesystem::path& mesh) {
  MeshWarnings warnings;
  return double(compute_bounding_box(read_raw_mesh(mesh, warnings).positions).diagonal());
}

}  // namespace

TEST_CASE("the bundled elephant's loop as BVH reads back to the same joints at every frame") {
  test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  const Skeleton skeleton = read_skeleton(assets / "elephant.skel");
  const Clip clip = read_clip(assets / "elephant.a3d");
  BvhMotion back;
  const double error = round_trip_error(skeleton, clip, dir, &back);
  const double diagonal = diagonal_of(assets / "elephant.off");
  MESSAGE("elephant: largest joint error " << error << " (" << error / diagonal
                                           << " of the diagonal)");
  CHECK(error <= 1e-4 * diagonal);
  // The layout: a 6-channel root at 0 0 0, an End Site per end joint.
  const auto children = skeleton.child_counts();
  CHECK(std::count_if(back.joints.begin(), back.joints.end(), [](const BvhJoint& j) {
          return j.end_site;
        }) == std::count(children.begin(), children.end(), 0));
  CHECK(back.joints[0].name == skeleton.joints[0].name);
  CHECK(back.joints[0].offset == glm::dvec3(0.0));
  CHECK(bvh_channel_name(back.joints[0].channels[0]) == std::string("Xposition"));
  CHECK(bvh_channel_name(back.joints[0].channels[3]) == std::string("Zrotation"));
}

TEST_CASE("man.off's rig with a clip that turns, moves and scales joints survives BVH") {
  MeshWarnings warnings;
  const RawMesh man = read_raw_mesh(test::test_mesh("man.off"), warnings);
  RigParams params;
  params.skin_weights = false;
  const Skeleton skeleton = RigJob{&man, params}.Run().skeleton;
  REQUIRE(skeleton.joints.size() > 10);
  const double diagonal = double(compute_bounding_box(man.positions).diagonal());

  // Every joint turns (smooth keys, up to 80 degrees about every axis, so angles pass
  // through every quadrant); the root travels; one joint with children scales and one more
  // slides, so their children need position channels.
  Clip clip;
  clip.first_frame = 1;
  clip.last_frame = 40;
  const auto children = skeleton.child_counts();
  int scaled = -1, slid = -1;
  for (std::size_t j = 1; j < skeleton.joints.size(); ++j) {
    if (children[j] == 0) continue;
    if (scaled < 0)
      scaled = int(j);
    else if (slid < 0 && skeleton.joints[j].parent != scaled)
      slid = int(j);
  }
  REQUIRE(slid > 0);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-80.0, 80.0);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    Track track{skeleton.joints[j].name, {}};
    for (int f = 1; f <= 40; f += 13) {
      Key key;
      key.frame = f;
      key.interpolation = j % 3 == 0 ? Interpolation::kLinear : Interpolation::kSmooth;
      key.value.rotation =
          rotation_from_euler_degrees({angle(random), angle(random), angle(random)});
      if (j == 0)
        key.value.translation = 0.1 * diagonal * glm::dvec3(std::sin(f), 0.5, std::cos(f));
      if (int(j) == scaled) key.value.scale = glm::dvec3(1.0 + 0.02 * f, 1.0, 1.0 - 0.01 * f);
      if (int(j) == slid) key.value.translation = glm::dvec3(0.0, 0.001 * f * diagonal, 0.0);
      track.keys.push_back(key);
    }
    clip.tracks.push_back(track);
  }
  // A turn of exactly 90 degrees about X at one key: the writer's gimbal lock.
  clip.tracks[1].keys[1].value.rotation = rotation_from_euler_degrees({0, 0, 30}) *
                                          rotation_from_euler_degrees({90, 0, 0}) *
                                          rotation_from_euler_degrees({0, 20, 0});

  test::ScratchDir dir;
  BvhMotion back;
  const double error = round_trip_error(skeleton, clip, dir, &back);
  MESSAGE("man.off: largest joint error " << error << " (" << error / diagonal
                                          << " of the diagonal)");
  CHECK(error <= 1e-4 * diagonal);
  CHECK(error <= 1e-9 * diagonal);  // in fact it is exact to rounding
  // Position channels where the clip needs them, and only there.
  for (const BvhJoint& joint : back.joints) {
    if (joint.end_site) continue;
    const int j = skeleton.find(joint.name);
    const int parent = skeleton.joints[std::size_t(j)].parent;
    bool below_scaled = false;
    for (int up = parent; up >= 0; up = skeleton.joints[std::size_t(up)].parent)
      if (up == scaled) below_scaled = true;
    const bool needs = parent < 0 || j == slid || below_scaled;
    CAPTURE(joint.name);
    CHECK(joint.channels.size() == (needs ? 6u : 3u));
  }
}

TEST_CASE("two trees, children listed out of depth-first order, written as two ROOTs") {
  Skeleton skeleton;
  skeleton.joints = {{"a", -1, {0, 0, 0}, 0.1}, {"b", 0, {0, 1, 0}, 0.1}, {"c", -1, {3, 0, 0}, 0.2},
                     {"d", 2, {3, 0, 1}, 0.1},  {"e", 0, {1, 0, 0}, 0.1}, {"f", 1, {0, 2, 0}, 0.1}};
  Clip clip;
  clip.first_frame = 5;
  clip.last_frame = 9;
  for (const char* name : {"a", "b", "c", "e"}) {
    Track track{name, {}};
    for (int f : {5, 9}) {
      Key key;
      key.frame = f;
      key.interpolation = Interpolation::kLinear;
      key.value.rotation = rotation_from_euler_degrees({10.0 * f, -7.0 * f, 3.0 * f});
      if (std::string(name) == "c") key.value.translation = glm::dvec3(0.1 * f, 0, 0);
      track.keys.push_back(key);
    }
    clip.tracks.push_back(track);
  }
  test::ScratchDir dir;
  BvhMotion back;
  CHECK(round_trip_error(skeleton, clip, dir, &back) < 1e-12);
  std::vector<std::string> order;
  for (const BvhJoint& joint : back.joints) order.push_back(joint.name);
  CHECK(order == std::vector<std::string>{"a", "b", "f", "f_end", "e", "e_end", "c", "d", "d_end"});
  CHECK(back.joints[6].parent == -1);
  CHECK(back.joints[6].offset == glm::dvec3(0.0));
  CHECK(back.joints[7].offset == glm::dvec3(0, 0, 1));
  CHECK(back.joints[8].offset == glm::dvec3(0, 0, 0.5));  // half the bone, along it
  CHECK(back.frame_count == 5);
}

TEST_CASE("the writer refuses what a BVH cannot hold") {
  BvhMotion motion = parse_bvh(kSmall, "small.bvh");
  motion.values.pop_back();
  CHECK(test::thrown_kind([&] { format_bvh(motion); }) == ErrorKind::kBadInput);
  CHECK(test::thrown_kind([&] { bvh_joint_positions(motion, 0); }) == ErrorKind::kBadInput);
  motion = parse_bvh(kSmall, "small.bvh");
  motion.joints[3].parent = 2;  // inside the End Site
  CHECK(!motion.validate().empty());
  motion = parse_bvh(kSmall, "small.bvh");
  motion.joints[1].name = "two\nlines";
  CHECK(!motion.validate().empty());
  // What it writes reads back as it was.
  motion = parse_bvh(kSmall, "small.bvh");
  const BvhMotion again = parse_bvh(format_bvh(motion), "again.bvh");
  REQUIRE(again.joints.size() == motion.joints.size());
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    CHECK(again.joints[j].name == motion.joints[j].name);
    CHECK(again.joints[j].parent == motion.joints[j].parent);
    CHECK(again.joints[j].offset == motion.joints[j].offset);
    CHECK(again.joints[j].channels == motion.joints[j].channels);
  }
  CHECK(again.values == motion.values);
  CHECK(again.frame_time == motion.frame_time);
}

}  // namespace a3d
