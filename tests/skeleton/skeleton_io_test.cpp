#include "skeleton/skeleton_io.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>

namespace a3d {
namespace {

Skeleton sample_skeleton() {
  Skeleton skeleton;
  skeleton.joints = {{"root", -1, {0.1, 0.2, 0.3}, 0.05},
                     {"limb1_1", 0, {1.0 / 3.0, -2.5e-7, 1e10}, 0.0125},
                     {"limb1_2", 1, {-0.7, 0.0, 123.456}, 0.01},
                     {"spine2_1", 0, {0.0, 1.0, 0.0}, 0.2}};
  skeleton.cut_bones = {{2, 3}};
  return skeleton;
}

void check_rejected(const std::string& text, int line, const std::string& words) {
  CAPTURE(text);
  try {
    parse_skeleton(text, "bad.skel");
    FAIL("accepted a malformed skeleton");
  } catch (const TextFileError& error) {
    CHECK(error.line() == line);
    CHECK(std::string(error.what()).find("bad.skel") != std::string::npos);
    CHECK(error.problem().find(words) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a skeleton saved and read back is identical, to the last bit") {
  test::ScratchDir dir;
  const Skeleton original = sample_skeleton();
  write_skeleton(dir / "a.skel", original);
  const Skeleton loaded = read_skeleton(dir / "a.skel");
  REQUIRE(loaded.joints.size() == original.joints.size());
  for (std::size_t i = 0; i < original.joints.size(); ++i) {
    CHECK(loaded.joints[i].name == original.joints[i].name);
    CHECK(loaded.joints[i].parent == original.joints[i].parent);
    CHECK(loaded.joints[i].position == original.joints[i].position);
    CHECK(loaded.joints[i].radius == original.joints[i].radius);
  }
  CHECK(loaded.cut_bones == original.cut_bones);
  CHECK(format_skeleton(loaded) == format_skeleton(original));
}

TEST_CASE("every malformed skeleton is rejected with its line and what is wrong") {
  const std::string good = format_skeleton(sample_skeleton());
  // Line numbers follow format_skeleton's layout: comment, version, joints, comment, 4 joints...
  check_rejected("", 0, "empty");
  check_rejected("hello 1\n", 1, "not an Animate3D skeleton");
  check_rejected("animate3d_skeleton 7\n", 1, "version 7");
  check_rejected("animate3d_skeleton 1\n", 1, "file ends");
  check_rejected("animate3d_skeleton 1\njoints two\n", 2, "not a whole number");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 root -1 0 0\n", 3, "needs 8 fields");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 root -1 0 nan 0 1\n", 3,
                 "not a finite number");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 root 0 0 0 0 1\n", 3, "parent 0");
  check_rejected("animate3d_skeleton 1\njoints 2\njoint 0 a -1 0 0 0 1\njoint 1 a 0 0 0 0 1\n", 4,
                 "used twice");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 a/b -1 0 0 0 1\n", 3, "joint name");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 3 a -1 0 0 0 1\n", 3, "out of order");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 a -1 0 0 0 -1\n", 3, "negative");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 a -1 0 0 0 1\ncut_bones 1\ncut 0 5\n", 5,
                 "two different joints");
  check_rejected("animate3d_skeleton 1\njoints 1\njoint 0 a -1 0 0 0 1\ncut_bones 0\nend\nextra\n",
                 6, "after 'end'");
  check_rejected("animate3d_skeleton 1\njoints 2\njoint 0 a -1 0 0 0 1\n", 3, "file ends");

  // Every truncation of a good file is rejected, never half-read.
  for (std::size_t cut = 0; cut + 4 < good.size(); cut += 7) {
    CAPTURE(cut);
    CHECK_THROWS_AS(parse_skeleton(good.substr(0, cut), "cut.skel"), TextFileError);
  }
}

TEST_CASE("reading a skeleton that is not there names the file") {
  CHECK_THROWS_WITH_AS(read_skeleton("/nonexistent/x.skel"),
                       doctest::Contains("/nonexistent/x.skel"), TextFileError);
}

}  // namespace a3d
