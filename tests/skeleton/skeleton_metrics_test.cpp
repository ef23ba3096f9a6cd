// The artist-comparison metrics on point sets small enough to work out by hand.
#include "skeleton/skeleton_metrics.h"

#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <cmath>

namespace a3d {

TEST_CASE("CD-J2J of identical sets is 0, and it does not depend on the order") {
  const std::vector<glm::dvec3> a = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  const std::vector<glm::dvec3> shuffled = {{0, 2, 0}, {0, 0, 0}, {1, 0, 0}};
  CHECK(chamfer_joint_distance(a, a, 1.0) == 0.0);
  CHECK(chamfer_joint_distance(a, shuffled, 1.0) == 0.0);
}

TEST_CASE("CD-J2J averages both directions' mean nearest distances, over the diagonal") {
  // A: (0,0,0), (4,0,0). B: (0,1,0).
  // A to B: 1 and sqrt(17), mean (1 + sqrt 17) / 2. B to A: 1.
  // CD-J2J = ((1 + sqrt 17) / 2 + 1) / 2 / diagonal.
  const std::vector<glm::dvec3> a = {{0, 0, 0}, {4, 0, 0}};
  const std::vector<glm::dvec3> b = {{0, 1, 0}};
  const double expected = ((1.0 + std::sqrt(17.0)) / 2.0 + 1.0) / 2.0;
  CHECK(chamfer_joint_distance(a, b, 1.0) == doctest::Approx(expected));
  CHECK(chamfer_joint_distance(b, a, 1.0) == doctest::Approx(expected));  // symmetric
  CHECK(chamfer_joint_distance(a, b, 10.0) == doctest::Approx(expected / 10.0));
}

TEST_CASE("CD-J2J: a set shifted by d is d away, whatever the number of joints") {
  std::vector<glm::dvec3> a, b;
  for (int i = 0; i < 5; ++i) {
    a.push_back({10.0 * i, 0, 0});
    b.push_back({10.0 * i, 0, 0.5});  // every joint's nearest partner is the shifted copy
  }
  CHECK(chamfer_joint_distance(a, b, 2.0) == doctest::Approx(0.25));
  // A joint that only one side has counts in that side's mean alone: A to B gains one
  // distance of 10 (5 + 1 = 6 joints, mean (5 * 0.5 + 10) / 6); B to A stays 0.5.
  a.push_back({0, 10, 0.5});
  CHECK(chamfer_joint_distance(a, b, 1.0) == doctest::Approx(((2.5 + 10.0) / 6.0 + 0.5) / 2.0));
}

TEST_CASE("CD-J2J with an empty set, and a diagonal that is not positive") {
  const std::vector<glm::dvec3> a = {{0, 0, 0}};
  CHECK(std::isinf(chamfer_joint_distance(a, {}, 1.0)));
  CHECK(std::isinf(chamfer_joint_distance({}, a, 1.0)));
  CHECK(chamfer_joint_distance({}, {}, 1.0) == 0.0);
  CHECK(test::thrown_kind([&] { chamfer_joint_distance(a, a, 0.0); }) == ErrorKind::kInternal);
  CHECK(test::thrown_kind([&] { chamfer_joint_distance(a, a, -1.0); }) == ErrorKind::kInternal);
  CHECK(test::thrown_kind([&] { chamfer_joint_distance(a, a, NAN); }) == ErrorKind::kInternal);
}

TEST_CASE("tip recall counts the tips that have an end joint within the radius") {
  // Four tips of a made-up figure: two hands, two feet.
  const std::vector<glm::dvec3> tips = {{-1, 1, 0}, {1, 1, 0}, {-0.5, -1, 0}, {0.5, -1, 0}};
  // One end joint 0.125 from the left hand, one 0.25 from the right foot, one far away
  // (distances exact in binary, so the inclusive bound is tested exactly).
  const std::vector<glm::dvec3> ends = {{-1, 1.125, 0}, {0.5, -1.25, 0}, {5, 5, 5}};
  CHECK(limb_tip_recall(tips, ends, 0.0625) == 0.0);
  CHECK(limb_tip_recall(tips, ends, 0.125) == 0.25);  // the radius is inclusive
  CHECK(limb_tip_recall(tips, ends, 0.25) == 0.5);
  CHECK(limb_tip_recall(tips, ends, 100.0) == 1.0);
  CHECK(limb_tip_recall(tips, {}, 100.0) == 0.0);
  // One end joint between two close tips serves both.
  CHECK(limb_tip_recall({{0, 0, 0}, {0.5, 0, 0}}, {{0.25, 0, 0}}, 0.25) == 1.0);
}

TEST_CASE("tip recall refuses an empty tip list and a bad radius") {
  CHECK(test::thrown_kind([&] { limb_tip_recall({}, {{0, 0, 0}}, 1.0); }) == ErrorKind::kInternal);
  CHECK(test::thrown_kind([&] {
          limb_tip_recall({{0, 0, 0}}, {{0, 0, 0}}, -0.1);
        }) == ErrorKind::kInternal);
  CHECK(test::thrown_kind([&] {
          limb_tip_recall({{0, 0, 0}}, {{0, 0, 0}}, INFINITY);
        }) == ErrorKind::kInternal);
}

TEST_CASE("end joints, joint positions and roots of a small skeleton") {
  // root - a - b, root - c, and a cut bone b - c closing a loop: b and c are no longer ends.
  Skeleton skeleton;
  skeleton.joints = {{"root", -1, {0, 0, 0}, 1},
                     {"a", 0, {1, 0, 0}, 1},
                     {"b", 1, {2, 0, 0}, 1},
                     {"c", 0, {0, 1, 0}, 1},
                     {"lone", -1, {9, 9, 9}, 1}};
  CHECK(end_joint_positions(skeleton) == std::vector<glm::dvec3>{{2, 0, 0}, {0, 1, 0}, {9, 9, 9}});
  CHECK(count_roots(skeleton) == 2);
  CHECK(joint_positions(skeleton).size() == 5);
  CHECK(joint_positions(skeleton)[3] == glm::dvec3(0, 1, 0));
  skeleton.cut_bones = {{2, 3}};
  CHECK(end_joint_positions(skeleton) == std::vector<glm::dvec3>{{9, 9, 9}});
}

}  // namespace a3d
