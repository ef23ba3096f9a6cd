// Fingers: made-up figures with known fingertips (five spread fingers a hand, and the same with
// mittens), the labels that name the chains, and real characters whose fingers are apart.
#include "skeleton/fingers.h"

#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "engine/scene_import.h"
#include "skeleton/rig.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <map>
#include <vector>

namespace a3d {
namespace {

struct Rigged {
  RigResult rig;
  JointLabels labels;
};

Rigged rig_and_label(const RawMesh& mesh, const glm::dvec3& up, FingerMode mode) {
  RigParams params;
  params.skin_weights = false;
  params.fingers = mode;
  Rigged out;
  out.rig = RigJob{&mesh, params}.Run();
  out.labels = label_joints(out.rig.skeleton, {up, false});
  if (mode == FingerMode::kAuto) label_fingers(out.rig.skeleton, out.labels);
  return out;
}

constexpr JointLabel kFingers[] = {JointLabel::kThumb, JointLabel::kIndex, JointLabel::kMiddle,
                                   JointLabel::kRing, JointLabel::kPinky};

// Per side, per finger label, the joints that carry it, in skeleton order.
std::map<std::pair<BodySide, JointLabel>, std::vector<int>> finger_joints(const Rigged& r) {
  std::map<std::pair<BodySide, JointLabel>, std::vector<int>> out;
  for (std::size_t j = 0; j < r.labels.labels.size(); ++j)
    if (is_finger_label(r.labels.labels[j]))
      out[{r.labels.sides[j], r.labels.labels[j]}].push_back(int(j));
  return out;
}

TEST_CASE("five spread fingers a hand give five chains labelled thumb to pinky") {
  const RawMesh mesh = test::make_fingered_figure(false);
  const Rigged r = rig_and_label(mesh, {0.0, 1.0, 0.0}, FingerMode::kAuto);
  REQUIRE(r.labels.plan == BodyPlan::kBiped);
  CHECK(r.rig.fingers.fingers == 10);
  const auto fingers = finger_joints(r);
  const double diagonal = compute_bounding_box(mesh.positions).diagonal();
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    CAPTURE(body_side_name(side));
    // The figure faces +Z with Y up, so its left hand is the one on +X.
    const std::vector<glm::vec3> known = test::figure_fingertips(side == BodySide::kLeft);
    for (std::size_t f = 0; f < std::size(kFingers); ++f) {
      CAPTURE(joint_label_name(kFingers[f]));
      const auto it = fingers.find({side, kFingers[f]});
      REQUIRE(it != fingers.end());
      const std::vector<int>& chain = it->second;
      // One chain from the hand: knuckle, two joints and the tip.
      REQUIRE(chain.size() == 4);
      const int hand = r.rig.skeleton.joints[std::size_t(chain[0])].parent;
      CHECK(r.labels.labels[std::size_t(hand)] == JointLabel::kHand);
      for (std::size_t k = 0; k < chain.size(); ++k) {
        const std::size_t j = std::size_t(chain[k]);
        if (k > 0) CHECK(r.rig.skeleton.joints[j].parent == chain[k - 1]);
        CHECK(r.labels.segments[j] == (k < 3 ? int(k) + 1 : 0));
        CHECK(bool(r.labels.tips[j]) == (k == 3));
      }
      // The tip at the finger's known end (the capsule's axis ends a radius inside the skin).
      const glm::dvec3 tip = r.rig.skeleton.joints[std::size_t(chain.back())].position;
      CHECK(glm::distance(tip, glm::dvec3(known[f])) < 0.01 * diagonal);
    }
  }
  // Every finger joint inside the mesh.
  for (const auto& [key, chain] : fingers)
    for (const int j : chain)
      CHECK(is_inside(mesh, r.rig.skeleton.joints[std::size_t(j)].position));
}

TEST_CASE("mittens keep one hand joint: no finger chains where the fingers are fused") {
  const RawMesh mesh = test::make_fingered_figure(true);
  const Rigged r = rig_and_label(mesh, {0.0, 1.0, 0.0}, FingerMode::kAuto);
  REQUIRE(r.labels.plan == BodyPlan::kBiped);
  CHECK(r.rig.fingers.fingers == 0);
  CHECK(finger_joints(r).empty());
  REQUIRE(r.rig.fingers.hands.size() == 2);
  for (const HandReport& hand : r.rig.fingers.hands) {
    CHECK_FALSE(hand.grafted);
    CHECK(hand.apart < 3);  // the thumb alone is apart
  }
  for (const Joint& joint : r.rig.skeleton.joints) CHECK(joint.name.rfind("finger", 0) != 0);
}

TEST_CASE("--fingers off leaves the spread hands as the body's grid made them") {
  const RawMesh mesh = test::make_fingered_figure(false);
  const Rigged off = rig_and_label(mesh, {0.0, 1.0, 0.0}, FingerMode::kOff);
  CHECK(off.rig.fingers.hands.empty());
  CHECK(finger_joints(off).empty());
  const Rigged on = rig_and_label(mesh, {0.0, 1.0, 0.0}, FingerMode::kAuto);
  // The fingers replace each hand's coarse subtree: 4 joints a finger, the rest unchanged.
  int coarse_hand_joints = 0;
  for (std::size_t j = 0; j < off.labels.labels.size(); ++j) {
    const int parent = off.rig.skeleton.joints[j].parent;
    coarse_hand_joints += off.labels.labels[j] == JointLabel::kHand && parent >= 0 &&
                          off.labels.labels[std::size_t(parent)] == JointLabel::kHand;
  }
  CHECK(on.rig.skeleton.joints.size() ==
        off.rig.skeleton.joints.size() - std::size_t(coarse_hand_joints) + 40);
}

TEST_CASE("label_fingers orders a hand's chains from the thumb across the hand") {
  // A right-angled hand in the xy plane: wrist at the origin, fingers along +x at heights 3, 1,
  // -1, -3, the thumb from near the wrist up along +y; an arm above it so the chains hang from
  // a hand joint labelled as label_joints would.
  Skeleton s;
  auto add = [&](const char* name, int parent, glm::dvec3 p) {
    s.joints.push_back({name, parent, p, 0.5});
    return int(s.joints.size()) - 1;
  };
  const int shoulder = add("shoulder", -1, {-20, 0, 0});
  const int elbow = add("elbow", shoulder, {-10, 0, 0});
  const int hand = add("hand", elbow, {0, 0, 0});
  const double heights[] = {-3.0, 1.0, -1.0, 3.0};  // pinky, middle, ring, index: shuffled
  for (const double y : heights) {
    int parent = hand;
    for (int k = 1; k <= 4; ++k) parent = add("f", parent, {4.0 + 1.5 * k, y, 0});
  }
  int parent = hand;
  for (int k = 1; k <= 4; ++k) parent = add("t", parent, {1.0 + 0.5 * k, 4.0 + 1.5 * k, 0});
  JointLabels labels;
  labels.reset(s.joints.size());
  labels.labels[0] = JointLabel::kUpperArm;
  labels.labels[1] = JointLabel::kForearm;
  for (std::size_t j = 2; j < s.joints.size(); ++j) labels.labels[j] = JointLabel::kHand;
  for (std::size_t j = 0; j < s.joints.size(); ++j) labels.sides[j] = BodySide::kRight;
  label_fingers(s, labels);
  CHECK(labels.labels[std::size_t(hand)] == JointLabel::kHand);
  // Chains in the order they were added: pinky (y -3), middle (1), ring (-1), index (3), thumb.
  const JointLabel expected[] = {JointLabel::kPinky, JointLabel::kMiddle, JointLabel::kRing,
                                 JointLabel::kIndex, JointLabel::kThumb};
  for (int c = 0; c < 5; ++c) {
    CAPTURE(c);
    for (int k = 0; k < 4; ++k) {
      const std::size_t j = std::size_t(3 + 4 * c + k);
      CHECK(labels.labels[j] == expected[c]);
      CHECK(labels.sides[j] == BodySide::kRight);
      CHECK(labels.segments[j] == (k < 3 ? k + 1 : 0));
      CHECK(bool(labels.tips[j]) == (k == 3));
    }
  }
  // Two chains are no hand: left as they are.
  Skeleton forked;
  forked.joints = {s.joints[0], s.joints[1], s.joints[2], s.joints[3],
                   s.joints[4], s.joints[7], s.joints[8]};
  forked.joints[3].parent = 2, forked.joints[4].parent = 3;
  forked.joints[5].parent = 2, forked.joints[6].parent = 5;
  JointLabels two;
  two.reset(forked.joints.size());
  for (std::size_t j = 0; j < forked.joints.size(); ++j) {
    two.labels[j] = j == 0   ? JointLabel::kUpperArm
                    : j == 1 ? JointLabel::kForearm
                             : JointLabel::kHand;
    two.sides[j] = BodySide::kLeft;
  }
  label_fingers(forked, two);
  for (const JointLabel label : two.labels) CHECK_FALSE(is_finger_label(label));
}

TEST_CASE("fingers on real characters whose fingers are apart") {
  // MakeHuman's base mesh (no bones) has five fingers apart on each hand.
  MeshWarnings warnings;
  const ImportedScene human = read_scene(test::assimp_model("Collada/human.zae"), warnings);
  const glm::dvec3 up = up_vector(choose_up_axis(human, std::nullopt).axis);
  const Rigged r = rig_and_label(human.mesh, up, FingerMode::kAuto);
  const auto fingers = finger_joints(r);
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    CAPTURE(body_side_name(side));
    for (const JointLabel finger : kFingers) {
      CAPTURE(joint_label_name(finger));
      const auto it = fingers.find({side, finger});
      REQUIRE(it != fingers.end());
      CHECK(it->second.size() == 4);
    }
  }
  for (const auto& [key, chain] : fingers)
    for (const int j : chain)
      CHECK(is_inside(human.mesh, r.rig.skeleton.joints[std::size_t(j)].position));
}

}  // namespace
}  // namespace a3d
