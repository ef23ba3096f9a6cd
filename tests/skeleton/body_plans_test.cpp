// Body plans on made-up characters with known answers: bipeds in T-pose, A-pose and relaxed,
// a robot of touching boxes, a soldier with a kilt and a plumed helmet, a four-legged creature
// longer than it is tall, and an eight-legged spider. Each is rigged at the defaults and
// labelled; the plan, the limbs and their sides are what an animator would name them.
#include "skeleton/joint_labels.h"

#include "skeleton/rig.h"

#include "tests/synthetic_meshes.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>

namespace a3d {
namespace {

using test::append;
using test::make_box;
using test::make_cylinder;
using test::make_sphere;

// A figure standing on y = 0, facing +Z (its left on +X), 1.8 tall. `arm_drop_deg` lowers the
// arms from the horizontal: 0 is a T-pose, 45 an A-pose, 75 relaxed at the sides.
RawMesh make_figure(float arm_drop_deg) {
  RawMesh m = make_box({-0.17f, 0.9f, -0.1f}, {0.17f, 1.45f, 0.1f});      // torso
  m = append(m, make_box({-0.16f, 0.82f, -0.1f}, {0.16f, 0.98f, 0.1f}));  // hips
  m = append(m, make_cylinder({0, 1.42f, 0}, {0, 1.56f, 0}, 0.05f, 16));  // neck
  m = append(m, make_sphere({0, 1.66f, 0.01f}, 0.11f, 16, 10));           // head
  const float drop = arm_drop_deg * 3.14159265f / 180.0f;
  for (const float side : {1.0f, -1.0f}) {
    const glm::vec3 shoulder(side * 0.14f, 1.38f, 0.0f);
    const glm::vec3 way(side * std::cos(drop), -std::sin(drop), 0.0f);
    const glm::vec3 elbow = shoulder + 0.32f * way, wrist = elbow + 0.28f * way;
    m = append(m, make_cylinder(shoulder, elbow, 0.05f, 16));
    m = append(m, make_cylinder(elbow, wrist, 0.042f, 16));
    m = append(m, make_sphere(wrist + 0.08f * way, 0.06f, 12, 8));  // a mitten hand
    const glm::vec3 hip(side * 0.09f, 0.88f, 0.0f), knee(side * 0.1f, 0.47f, 0.01f),
        ankle(side * 0.1f, 0.08f, 0.0f);
    m = append(m, make_cylinder(hip, knee, 0.075f, 16));
    m = append(m, make_cylinder(knee, ankle, 0.058f, 16));
    m = append(m, make_box({side * 0.1f - 0.05f, 0.0f, -0.06f}, {side * 0.1f + 0.05f, 0.1f, 0.2f}));
  }
  return m;
}

// A robot of rigid boxes that touch face to face and do not overlap: each limb segment a part
// of its own, as hard-surface characters are modelled. T-posed, facing +Z.
RawMesh make_robot() {
  RawMesh m = make_box({-0.2f, 0.95f, -0.12f}, {0.2f, 1.5f, 0.12f});        // chest
  m = append(m, make_box({-0.18f, 0.8f, -0.11f}, {0.18f, 0.95f, 0.11f}));   // hips
  m = append(m, make_box({-0.05f, 1.5f, -0.05f}, {0.05f, 1.58f, 0.05f}));   // neck
  m = append(m, make_box({-0.12f, 1.58f, -0.12f}, {0.12f, 1.82f, 0.12f}));  // head
  for (const float s : {1.0f, -1.0f}) {
    auto span = [&](float a, float b) {
      return std::pair(std::min(s * a, s * b), std::max(s * a, s * b));
    };
    const auto [u0, u1] = span(0.2f, 0.52f);
    m = append(m, make_box({u0, 1.36f, -0.06f}, {u1, 1.46f, 0.06f}));  // upper arm
    const auto [f0, f1] = span(0.52f, 0.8f);
    m = append(m, make_box({f0, 1.37f, -0.05f}, {f1, 1.45f, 0.05f}));  // forearm
    const auto [h0, h1] = span(0.8f, 0.92f);
    m = append(m, make_box({h0, 1.36f, -0.06f}, {h1, 1.46f, 0.06f}));  // hand
    const auto [l0, l1] = span(0.03f, 0.16f);
    m = append(m, make_box({l0, 0.45f, -0.07f}, {l1, 0.8f, 0.07f}));   // thigh
    m = append(m, make_box({l0, 0.08f, -0.06f}, {l1, 0.45f, 0.06f}));  // shin
    m = append(m, make_box({l0, 0.0f, -0.08f}, {l1, 0.08f, 0.22f}));   // foot
  }
  return m;
}

// The relaxed figure in a kilt of four panels hanging from the hips to the knees, a helmet with
// a plume sweeping back, and nothing else: the kilt and the plume are no limbs.
RawMesh make_soldier() {
  RawMesh m = make_figure(75.0f);
  for (const float x : {-0.12f, 0.12f})
    for (const float z : {-0.11f, 0.11f})
      m = append(m, make_box({x - 0.07f, 0.5f, z - 0.015f}, {x + 0.07f, 0.9f, z + 0.015f}));
  m = append(m, make_sphere({0, 1.69f, 0.0f}, 0.13f, 16, 10));  // helmet
  m = append(m, make_cylinder({0, 1.8f, 0.0f}, {0, 1.86f, -0.2f}, 0.025f, 12));
  m = append(m, make_cylinder({0, 1.86f, -0.2f}, {0, 1.7f, -0.33f}, 0.02f, 12));
  return m;
}

// A horse-like creature facing +Z: a body much longer than it is tall, four legs, a neck rising
// to a head in front, a tail hanging behind. 2.5 long, 1.65 tall. `leg_x` is each leg's
// distance from the midline: at 0.05 the legs of a pair touch and the skeleton merges them.
RawMesh make_quadruped(float leg_x = 0.15f) {
  RawMesh m = make_box({-0.22f, 0.85f, -0.75f}, {0.22f, 1.3f, 0.75f});  // barrel
  for (const float x : {-leg_x, leg_x})
    for (const float z : {-0.6f, 0.6f}) {
      m = append(m, make_cylinder({x, 0.9f, z}, {x, 0.45f, z + 0.03f}, 0.07f, 16));
      m = append(m, make_cylinder({x, 0.45f, z + 0.03f}, {x, 0.05f, z}, 0.05f, 16));
      m = append(m, make_cylinder({x, 0.05f, z}, {x, 0.0f, z + 0.05f}, 0.06f, 12));
    }
  m = append(m, make_cylinder({0, 1.15f, 0.65f}, {0, 1.55f, 1.0f}, 0.12f, 16));     // neck
  m = append(m, make_cylinder({0, 1.55f, 0.95f}, {0, 1.45f, 1.35f}, 0.1f, 16));     // head
  m = append(m, make_cylinder({0, 1.2f, -0.72f}, {0, 0.75f, -1.05f}, 0.045f, 12));  // tail
  return m;
}

// An eight-legged spider facing +Z: a cephalothorax carrying the legs and two palps in front, a
// larger abdomen behind, each leg rising to a knee and down to the ground, four a side spread
// from front to back.
RawMesh make_spider() {
  RawMesh m = make_sphere({0, 0.45f, 0.05f}, 0.2f, 24, 12);
  m = append(m, make_sphere({0, 0.5f, -0.4f}, 0.28f, 24, 12));  // abdomen
  for (const float s : {1.0f, -1.0f})                           // palps
    m = append(m, make_cylinder({s * 0.05f, 0.42f, 0.2f}, {s * 0.08f, 0.3f, 0.42f}, 0.025f, 12));
  for (const float s : {1.0f, -1.0f})
    for (int k = 0; k < 4; ++k) {
      const float a = (55.0f - 35.0f * float(k)) * 3.14159265f / 180.0f;  // front to back
      const glm::vec3 out(s * std::cos(a), 0.0f, std::sin(a));
      const glm::vec3 base = glm::vec3(0, 0.45f, 0.05f) + 0.15f * out;
      const glm::vec3 knee = base + 0.35f * out + glm::vec3(0, 0.25f, 0);
      const glm::vec3 foot = base + 0.75f * out - glm::vec3(0, 0.45f, 0);
      m = append(m, make_cylinder(base, knee, 0.035f, 12));
      m = append(m, make_cylinder(knee, foot, 0.028f, 12));
    }
  return m;
}

struct Labelled {
  Skeleton skeleton;
  JointLabels labels;
};

Labelled rig_and_label(const RawMesh& mesh, const glm::dvec3& up = {0, 1, 0}) {
  RigParams params;
  params.skin_weights = false;
  Labelled out;
  out.skeleton = RigJob{&mesh, params}.Run().skeleton;
  out.labels = label_joints(out.skeleton, {up, false});
  return out;
}

std::string describe(const Labelled& l) {
  std::string text = std::string(body_plan_name(l.labels.plan)) + " (" + l.labels.reason + "):";
  for (std::size_t j = 0; j < l.skeleton.joints.size(); ++j) {
    const glm::dvec3 p = l.skeleton.joints[j].position;
    text += "\n  " + l.skeleton.joints[j].name + " " + body_side_name(l.labels.sides[j]) + " " +
            joint_label_name(l.labels.labels[j]) + " (" + std::to_string(p.x) + ", " +
            std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
  }
  return text;
}

int count(const Labelled& l, JointLabel label, BodySide side) {
  int n = 0;
  for (std::size_t j = 0; j < l.labels.labels.size(); ++j)
    n += l.labels.labels[j] == label && l.labels.sides[j] == side;
  return n;
}

// Every joint with the label lies on the side its x says (the figures face +Z: left is +X).
void check_sides(const Labelled& l) {
  for (std::size_t j = 0; j < l.labels.labels.size(); ++j) {
    const double x = l.skeleton.joints[j].position.x;
    if (l.labels.sides[j] == BodySide::kLeft) CHECK(x > 0.0);
    if (l.labels.sides[j] == BodySide::kRight) CHECK(x < 0.0);
  }
}

void check_two_arms_two_legs(const Labelled& l) {
  CAPTURE(describe(l));
  CHECK(l.labels.plan == BodyPlan::kBiped);
  CHECK(l.labels.forward.z > 0.9);
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    // A sparse arm chain (elbow, wrist, fingertip) has no joint at the shoulder: the chest
    // starts its upper arm.
    CHECK(count(l, JointLabel::kUpperArm, side) + count(l, JointLabel::kForearm, side) >= 1);
    CHECK(count(l, JointLabel::kHand, side) >= 1);
    // Likewise a leg whose first joint is below the middle of the thigh: the pelvis starts it.
    CHECK(count(l, JointLabel::kThigh, side) + count(l, JointLabel::kShin, side) >= 1);
    CHECK(count(l, JointLabel::kFoot, side) >= 1);
  }
  CHECK(count(l, JointLabel::kPelvis, BodySide::kCenter) == 1);
  CHECK(count(l, JointLabel::kHead, BodySide::kCenter) >= 1);
  CHECK(count(l, JointLabel::kTail, BodySide::kCenter) == 0);
  for (std::size_t j = 0; j < l.labels.labels.size(); ++j) {
    const JointLabel label = l.labels.labels[j];
    const double y = l.skeleton.joints[j].position.y;
    if (label == JointLabel::kHead) CHECK(y > 1.5);
    if (label == JointLabel::kHand) CHECK(std::abs(l.skeleton.joints[j].position.x) > 0.25);
    if (label == JointLabel::kFoot || label == JointLabel::kToe) CHECK(y < 0.2);
  }
  check_sides(l);
}

}  // namespace

TEST_CASE("bipeds in T-pose, A-pose and relaxed: two arms, two legs, a head on top") {
  for (const float drop : {0.0f, 45.0f, 75.0f}) {
    CAPTURE(drop);
    check_two_arms_two_legs(rig_and_label(make_figure(drop)));
  }
}

TEST_CASE("a robot of touching boxes is a biped with two arms") {
  check_two_arms_two_legs(rig_and_label(make_robot()));
}

TEST_CASE("a kilt and a helmet's plume are extra chains, not a tail or a head") {
  const Labelled soldier = rig_and_label(make_soldier());
  CAPTURE(describe(soldier));
  check_two_arms_two_legs(soldier);
  // The kilt's panels hang from the hips, the plume from the helmet: extra chains named after
  // the joint they hang from.
  int low_extras = 0, high_extras = 0;
  for (std::size_t j = 0; j < soldier.labels.labels.size(); ++j) {
    if (soldier.labels.labels[j] != JointLabel::kExtra) continue;
    const int from = soldier.labels.extra_of[j];
    REQUIRE(from >= 0);
    CHECK(soldier.labels.labels[std::size_t(from)] != JointLabel::kExtra);
    const double y = soldier.skeleton.joints[j].position.y;
    (y < 1.0 ? low_extras : high_extras) += 1;
    if (y < 1.0) CHECK(y > 0.45);  // the kilt ends at the knees
  }
  CHECK(low_extras >= 2);
  CHECK(high_extras >= 1);
  CHECK(count(soldier, JointLabel::kHead, BodySide::kCenter) <= 3);
  const std::vector<std::string> names =
      preset_joint_names(soldier.skeleton, soldier.labels, "labels");
  CHECK(std::count_if(names.begin(), names.end(), [](const std::string& name) {
          return name.rfind("pelvis_extra", 0) == 0;
        }) >= 2);
}

TEST_CASE("a four-legged creature longer than it is tall is a quadruped facing its head") {
  const Labelled horse = rig_and_label(make_quadruped());
  CAPTURE(describe(horse));
  CHECK(horse.labels.plan == BodyPlan::kQuadruped);
  CHECK(horse.labels.forward.z > 0.9);
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    CHECK(count(horse, JointLabel::kFrontFoot, side) >= 1);
    CHECK(count(horse, JointLabel::kFoot, side) >= 1);
  }
  CHECK(count(horse, JointLabel::kTail, BodySide::kCenter) >= 1);
  check_sides(horse);
  // With the legs of each pair touching, the skeleton has one leg in front and one behind: a
  // quadruped still, never a biped.
  const Labelled merged = rig_and_label(make_quadruped(0.05f));
  CAPTURE(describe(merged));
  CHECK(merged.labels.plan == BodyPlan::kQuadruped);
  CHECK(merged.labels.forward.z > 0.9);
  CHECK(count(merged, JointLabel::kTail, BodySide::kCenter) >= 1);
  CHECK(count(merged, JointLabel::kHead, BodySide::kCenter) >= 1);
}

TEST_CASE("an eight-legged spider is a multileg figure, legs numbered front to back") {
  const Labelled spider = rig_and_label(make_spider());
  CAPTURE(describe(spider));
  CHECK(spider.labels.plan == BodyPlan::kMultileg);
  CHECK(spider.labels.forward.z > 0.9);
  // Four legs a side, numbered 1 to 4 from the front (+Z) backwards; each one's foot on the
  // ground and its side the side it stands on.
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    double last_z = 1e9;
    for (int leg = 1; leg <= 4; ++leg) {
      CAPTURE(leg);
      double z = 0.0, lowest = 1e9;
      int joints = 0;
      for (std::size_t j = 0; j < spider.labels.legs.size(); ++j)
        if (spider.labels.legs[j] == leg && spider.labels.sides[j] == side) {
          z += spider.skeleton.joints[j].position.z;
          lowest = std::min(lowest, spider.skeleton.joints[j].position.y);
          ++joints;
        }
      REQUIRE(joints > 0);
      CHECK(z / joints < last_z);
      CHECK(lowest < 0.1);
      last_z = z / joints;
    }
  }
  check_sides(spider);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("the up axis comes from the labels where only the shape's guess said otherwise") {
  // The long quadruped in a Z-up file, as a guess from "the taller axis" would misread it: it
  // is longer along Y than it is tall along Z.
  const RawMesh z_up = test::transformed(
      make_quadruped(), glm::mat4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1));
  const Labelled horse = rig_and_label(z_up, {0, 0, 1});
  CAPTURE(describe(horse));
  REQUIRE(horse.labels.plan == BodyPlan::kQuadruped);
  const UpAxisChoice guessed{UpAxis::kY, "shape", "the taller of Y and Z"};
  const UpAxisChoice chosen = choose_up_axis_by_labels(horse.skeleton, guessed);
  CHECK(chosen.axis == UpAxis::kZ);
  CHECK(chosen.source == "labels");
  CHECK(chosen.evidence.find("quadruped") != std::string::npos);
  // What the file or the user says stays, and a guess the labels agree with stays a guess.
  const UpAxisChoice stated{UpAxis::kY, "file", "glTF is Y-up"};
  CHECK(choose_up_axis_by_labels(horse.skeleton, stated).axis == UpAxis::kY);
  CHECK(choose_up_axis_by_labels(horse.skeleton, {UpAxis::kZ, "shape", ""}).source == "shape");
  // The standing figure keeps Y.
  const Labelled figure = rig_and_label(make_figure(45.0f));
  CHECK(choose_up_axis_by_labels(figure.skeleton, {UpAxis::kY, "shape", ""}).axis == UpAxis::kY);
}

}  // namespace a3d
