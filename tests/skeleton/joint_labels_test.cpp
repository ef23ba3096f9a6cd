// Joint labels from the shape: on real characters rigged at the defaults, arms, legs, head and
// tail where each model has them (positions stated per mesh below, from looking at it), left
// and right consistent with its facing; naming presets unique, valid and Mixamo's where the
// labels allow.
#include "skeleton/joint_labels.h"

#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "skeleton/rig.h"

#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <glm/geometric.hpp>
#include <set>
#include <string>

namespace a3d {
namespace {

struct Labelled {
  Skeleton skeleton;
  JointLabels labels;
  double low = 0.0, high = 0.0;  // heights of the lowest and highest joint
  glm::dvec3 up{0.0};
};

Labelled rig_and_label(const std::filesystem::path& file, bool flip_sides = false) {
  MeshWarnings warnings;
  const ImportedScene scene = read_mesh_file(file, warnings);
  RigParams params;
  params.skin_weights = false;
  Labelled out;
  out.skeleton = RigJob{&scene.mesh, params}.Run().skeleton;
  out.up = up_vector(choose_up_axis(scene, std::nullopt).axis);
  out.labels = label_joints(out.skeleton, {out.up, flip_sides});
  out.low = 1e300, out.high = -1e300;
  for (const Joint& joint : out.skeleton.joints) {
    out.low = std::min(out.low, glm::dot(joint.position, out.up));
    out.high = std::max(out.high, glm::dot(joint.position, out.up));
  }
  return out;
}

std::vector<int> joints_with(const Labelled& l, JointLabel label, BodySide side) {
  std::vector<int> out;
  for (std::size_t j = 0; j < l.skeleton.joints.size(); ++j)
    if (l.labels.labels[j] == label && l.labels.sides[j] == side) out.push_back(int(j));
  return out;
}

// Every joint with the label and side lies where `where` says (and there is at least one).
template <typename Where>
void check_all(const Labelled& l, JointLabel label, BodySide side, Where where) {
  const std::vector<int> joints = joints_with(l, label, side);
  CAPTURE(std::string(body_side_name(side)) + " " + joint_label_name(label));
  REQUIRE_FALSE(joints.empty());
  for (const int j : joints) {
    CAPTURE(l.skeleton.joints[std::size_t(j)].name);
    CHECK(where(l.skeleton.joints[std::size_t(j)].position));
  }
}

double share_of_height(const Labelled& l, const glm::dvec3& p) {
  return (glm::dot(p, l.up) - l.low) / (l.high - l.low);
}

// Going down an arm or a leg the labels never go back up the limb (no shin above a thigh).
void check_limbs_in_order(const Labelled& l) {
  auto rank = [](JointLabel label) {
    switch (label) {
      case JointLabel::kUpperArm:
      case JointLabel::kThigh:
      case JointLabel::kFrontThigh:
        return 1;
      case JointLabel::kForearm:
      case JointLabel::kShin:
      case JointLabel::kFrontShin:
        return 2;
      case JointLabel::kHand:
      case JointLabel::kFoot:
      case JointLabel::kFrontFoot:
        return 3;
      default:
        return 0;
    }
  };
  for (std::size_t j = 0; j < l.skeleton.joints.size(); ++j) {
    const int parent = l.skeleton.joints[j].parent;
    if (parent < 0) continue;
    const int a = rank(l.labels.labels[std::size_t(parent)]), b = rank(l.labels.labels[j]);
    if (a > 0 && b > 0) {
      CAPTURE(l.skeleton.joints[j].name);
      CHECK(a <= b);
      CHECK(l.labels.sides[std::size_t(parent)] == l.labels.sides[j]);
    }
  }
}

}  // namespace

TEST_CASE("man.off: a biped facing -Y, its left on +X, head on top and feet at the bottom") {
  const Labelled man = rig_and_label(test::test_mesh("man.off"));
  CHECK(man.labels.plan == BodyPlan::kBiped);
  CHECK(man.labels.left.x > 0.8);
  CHECK(man.labels.forward.y < -0.8);
  CHECK(man.labels.facing_from == "toes");
  check_all(man, JointLabel::kHead, BodySide::kCenter,
            [&](const glm::dvec3& p) { return share_of_height(man, p) > 0.85; });
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    const double sign = side == BodySide::kLeft ? 1.0 : -1.0;
    check_all(man, JointLabel::kFoot, side, [&](const glm::dvec3& p) {
      return share_of_height(man, p) < 0.1 && sign * p.x > 0.05;
    });
    check_all(man, JointLabel::kShin, side,
              [&](const glm::dvec3& p) { return share_of_height(man, p) < 0.3; });
    check_all(man, JointLabel::kThigh, side,
              [&](const glm::dvec3& p) { return share_of_height(man, p) < 0.5; });
    // The arms hang at the sides: hands out from the hips, upper arms at the shoulders.
    check_all(man, JointLabel::kHand, side, [&](const glm::dvec3& p) { return sign * p.x > 0.08; });
    check_all(man, JointLabel::kUpperArm, side,
              [&](const glm::dvec3& p) { return share_of_height(man, p) > 0.7; });
    check_all(man, JointLabel::kForearm, side, [&](const glm::dvec3& p) {
      return share_of_height(man, p) > 0.45 && share_of_height(man, p) < 0.8;
    });
  }
  CHECK(joints_with(man, JointLabel::kPelvis, BodySide::kCenter).size() == 1);
  CHECK(joints_with(man, JointLabel::kChest, BodySide::kCenter).size() == 1);
  check_limbs_in_order(man);
}

TEST_CASE("homer, armadillo and dino: bipeds, the last two with their tails behind them") {
  const Labelled homer = rig_and_label(test::test_mesh("homer.off"));
  CHECK(homer.labels.plan == BodyPlan::kBiped);
  CHECK(homer.labels.forward.z > 0.8);  // Y-up, facing +Z: glTF's convention
  check_all(homer, JointLabel::kHand, BodySide::kLeft,
            [](const glm::dvec3& p) { return p.x > 0.15; });
  check_all(homer, JointLabel::kHand, BodySide::kRight,
            [](const glm::dvec3& p) { return p.x < -0.15; });
  check_all(homer, JointLabel::kHead, BodySide::kCenter,
            [&](const glm::dvec3& p) { return share_of_height(homer, p) > 0.7; });
  check_limbs_in_order(homer);

  const Labelled armadillo = rig_and_label(test::test_mesh("armadillo.off"));
  CHECK(armadillo.labels.plan == BodyPlan::kBiped);
  CHECK(armadillo.labels.forward.z < -0.8);  // it faces -Z: its tail reaches out along +Z
  check_all(armadillo, JointLabel::kTail, BodySide::kCenter,
            [](const glm::dvec3& p) { return p.z > 10.0; });
  check_all(armadillo, JointLabel::kHand, BodySide::kLeft,
            [](const glm::dvec3& p) { return p.x < -30.0; });
  check_all(armadillo, JointLabel::kFoot, BodySide::kRight, [&](const glm::dvec3& p) {
    return share_of_height(armadillo, p) < 0.15 && p.x > 15.0;
  });
  check_limbs_in_order(armadillo);

  const Labelled dino = rig_and_label(test::test_mesh("dino.off"));
  CHECK(dino.labels.plan == BodyPlan::kBiped);
  CHECK(dino.labels.forward.y < -0.8);  // Z-up, its snout toward -Y, its tail toward +Y
  check_all(dino, JointLabel::kTail, BodySide::kCenter,
            [](const glm::dvec3& p) { return p.y > 1.2; });
  check_all(dino, JointLabel::kHead, BodySide::kCenter,
            [&](const glm::dvec3& p) { return share_of_height(dino, p) > 0.6; });
  check_all(dino, JointLabel::kHand, BodySide::kLeft,
            [](const glm::dvec3& p) { return p.x > 0.6; });
  check_limbs_in_order(dino);
}

TEST_CASE("cow.off: a quadruped, head and front legs toward +X, the tail behind") {
  const Labelled cow = rig_and_label(test::test_mesh("cow.off"));
  CHECK(cow.labels.plan == BodyPlan::kQuadruped);
  CHECK(cow.labels.forward.x > 0.9);
  check_all(cow, JointLabel::kHead, BodySide::kCenter,
            [](const glm::dvec3& p) { return p.x > 0.25; });
  check_all(cow, JointLabel::kTail, BodySide::kCenter,
            [](const glm::dvec3& p) { return p.x < -0.4; });
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    // Facing +X with Y up, its left is -Z.
    const double sign = side == BodySide::kLeft ? -1.0 : 1.0;
    check_all(cow, JointLabel::kFrontFoot, side,
              [&](const glm::dvec3& p) { return p.x > 0.0 && sign * p.z > 0.03; });
    check_all(cow, JointLabel::kFoot, side,
              [&](const glm::dvec3& p) { return p.x < -0.2 && sign * p.z > 0.03; });
  }
  check_limbs_in_order(cow);
}

TEST_CASE("quadrupeds whose skeleton lost a leg: camel.off and elephant.off") {
  // The pipeline keeps three of the camel's legs; it still stands as a quadruped facing +Z,
  // its head up on its neck in front and its tail behind.
  const Labelled camel = rig_and_label(test::test_mesh("camel.off"));
  CHECK(camel.labels.plan == BodyPlan::kQuadruped);
  CHECK(camel.labels.forward.z > 0.9);
  check_all(camel, JointLabel::kHead, BodySide::kCenter,
            [](const glm::dvec3& p) { return p.z > 0.2; });
  check_all(camel, JointLabel::kTail, BodySide::kCenter,
            [](const glm::dvec3& p) { return p.z < -0.3; });
  check_limbs_in_order(camel);
  const Labelled elephant = rig_and_label(test::test_mesh("elephant.off"));
  CHECK(elephant.labels.plan == BodyPlan::kQuadruped);
  // The raised trunk's tip, the highest joint, is part of the head.
  std::size_t top = 0;
  for (std::size_t j = 0; j < elephant.skeleton.joints.size(); ++j)
    if (elephant.skeleton.joints[j].position.y > elephant.skeleton.joints[top].position.y) top = j;
  CHECK((elephant.labels.labels[top] == JointLabel::kHead ||
         elephant.labels.labels[top] == JointLabel::kNeck));
  check_limbs_in_order(elephant);
}

TEST_CASE("the same game creature in Y-up and Z-up files gets the same labels") {
  // Wuson.ms3d stands on Y, WusonSMD.smd on Z: the same surface, the same skeleton.
  const Labelled y = rig_and_label(test::assimp_model("MS3D/Wuson.ms3d"));
  const Labelled z = rig_and_label(test::assimp_model("SMD/WusonSMD.smd"));
  CHECK(y.labels.plan == BodyPlan::kQuadruped);
  REQUIRE(y.skeleton.joints.size() == z.skeleton.joints.size());
  CHECK(y.labels.labels == z.labels.labels);
  CHECK(y.labels.sides == z.labels.sides);
  check_limbs_in_order(y);
  // And the artist-built humans of the test set are bipeds with two arms.
  for (const char* model : {"X/BCN_Epileptic.X", "Collada/human.zae"}) {
    CAPTURE(std::string(model));
    const Labelled human = rig_and_label(test::assimp_model(model));
    CHECK(human.labels.plan == BodyPlan::kBiped);
    CHECK_FALSE(joints_with(human, JointLabel::kHand, BodySide::kLeft).empty());
    CHECK_FALSE(joints_with(human, JointLabel::kHand, BodySide::kRight).empty());
    check_limbs_in_order(human);
  }
}

TEST_CASE(
    "the spider of the test set is a multileg figure: four legs a side, numbered from its head") {
  // spider.fbx stands on Y (its FBX settings say so); its head ("Kopf") and the first pair of
  // legs ("Bein1") lie toward -X, its abdomen ("HLeib") toward +X.
  const Labelled spider = rig_and_label(test::assimp_model("FBX/spider.fbx"));
  CHECK(spider.labels.plan == BodyPlan::kMultileg);
  CHECK(spider.labels.forward.x < -0.9);
  for (const BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    CAPTURE(std::string(body_side_name(side)));
    double last_x = -1e300;
    for (int leg = 1; leg <= 4; ++leg) {
      double x = 0.0, lowest = 1e300;
      int joints = 0;
      for (std::size_t j = 0; j < spider.skeleton.joints.size(); ++j)
        if (spider.labels.legs[j] == leg && spider.labels.sides[j] == side) {
          x += spider.skeleton.joints[j].position.x;
          lowest = std::min(lowest, share_of_height(spider, spider.skeleton.joints[j].position));
          ++joints;
        }
      CAPTURE(leg);
      REQUIRE(joints > 0);
      CHECK(x / joints > last_x);  // front to back: along +X
      CHECK(lowest < 0.1);         // every leg reaches the ground
      last_x = x / joints;
    }
    CHECK(std::count(spider.labels.legs.begin(), spider.labels.legs.end(), 5) == 0);
  }
}

TEST_CASE("flipping the sides swaps left and right and nothing else") {
  const Labelled man = rig_and_label(test::test_mesh("homer.off"));
  const JointLabels flipped = label_joints(man.skeleton, {man.up, true});
  CHECK(flipped.labels == man.labels.labels);
  for (std::size_t j = 0; j < man.skeleton.joints.size(); ++j) {
    const BodySide a = man.labels.sides[j], b = flipped.sides[j];
    CHECK((a == BodySide::kCenter ? b == BodySide::kCenter : a != b));
  }
}

TEST_CASE("naming presets: label names and Mixamo's humanoid names, unique and valid") {
  const Labelled man = rig_and_label(test::test_mesh("man.off"));
  const std::vector<std::string> generic = preset_joint_names(man.skeleton, man.labels, "generic");
  for (std::size_t j = 0; j < generic.size(); ++j) CHECK(generic[j] == man.skeleton.joints[j].name);
  for (const char* preset : {"labels", "mixamo"}) {
    const std::vector<std::string> names = preset_joint_names(man.skeleton, man.labels, preset);
    CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
    for (const std::string& name : names) CHECK(is_valid_joint_name(name));
  }
  const std::vector<std::string> labels = preset_joint_names(man.skeleton, man.labels, "labels");
  CHECK(std::count(labels.begin(), labels.end(), "left_thigh") == 1);
  CHECK(std::count(labels.begin(), labels.end(), "pelvis") == 1);
  const std::vector<std::string> mixamo = preset_joint_names(man.skeleton, man.labels, "mixamo");
  for (const char* name :
       {"mixamorig:Hips", "mixamorig:Spine2", "mixamorig:Head", "mixamorig:LeftUpLeg",
        "mixamorig:LeftLeg", "mixamorig:LeftFoot", "mixamorig:RightUpLeg", "mixamorig:LeftArm",
        "mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightHand"}) {
    CAPTURE(std::string(name));
    const auto found = std::find(mixamo.begin(), mixamo.end(), name);
    REQUIRE(found != mixamo.end());
    const glm::dvec3 p = man.skeleton.joints[std::size_t(found - mixamo.begin())].position;
    // Mixamo's Left is the character's left: +X on this man.
    if (std::string(name).find("Left") != std::string::npos) CHECK(p.x > 0.0);
    if (std::string(name).find("Right") != std::string::npos) CHECK(p.x < 0.0);
  }
  CHECK(test::thrown_kind([&] { preset_joint_names(man.skeleton, man.labels, "unreal"); }) ==
        ErrorKind::kUsage);
}

TEST_CASE("shapes that are no body plan are labelled unknown, with the reason") {
  Skeleton bar;
  bar.joints = {{"root", -1, {0, 0, 0}, 0.1}, {"a", 0, {1, 0, 0}, 0.1}, {"b", 1, {2, 0, 0}, 0.1}};
  const JointLabels labels = label_joints(bar, {{0, 1, 0}, false});
  CHECK(labels.plan == BodyPlan::kOther);
  CHECK(std::all_of(labels.labels.begin(), labels.labels.end(),
                    [](JointLabel l) { return l == JointLabel::kUnknown; }));
  CHECK_FALSE(labels.reason.empty());
  CHECK(label_joints(Skeleton{}, {}).labels.empty());
}

}  // namespace a3d
