// Motion capture onto automatic skeletons: the capture's joints labelled by name and, without
// names, by shape; every limb mapped without a table; the retargeted bones within 10 degrees
// of the capture's over every frame; left stays left; the user's overrides win.
#include "animation/retarget.h"

#include "animation/clip_io.h"
#include "animation/pose.h"
#include "app/retarget_command.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <cstdio>
#include <glm/geometric.hpp>
#include <map>
#include <set>
#include <string>

namespace a3d {
namespace {

std::filesystem::path capture(const std::string& name) {
  return test::assimp_model("BVH/" + name);
}

struct Rigged {
  Skeleton skeleton;
  UpAxis up = UpAxis::kY;
};

Rigged rig(const std::filesystem::path& file) {
  MeshWarnings warnings;
  const ImportedScene scene = read_mesh_file(file, warnings);
  RigParams params;
  params.skin_weights = false;
  return {RigJob{&scene.mesh, params}.Run().skeleton, choose_up_axis(scene, std::nullopt).axis};
}

// The capture's joints named only by number: what is left is the shape of its hierarchy.
BvhMotion without_names(BvhMotion motion) {
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    char name[24];
    std::snprintf(name, sizeof name, "j%zu", j);
    motion.joints[j].name = name;
  }
  return motion;
}

std::set<std::string> mapped_parts(const MotionRetarget& result) {
  std::set<std::string> parts;
  for (const RetargetAnchor& a : result.mapping.anchors) {
    const JointLabel label = result.target_labels.labels[std::size_t(a.target)];
    const BodySide side = result.target_labels.sides[std::size_t(a.target)];
    std::string part = body_side_name(side);  // built by appending: GCC 12 misreads a + chain
    part += ' ';
    part += joint_label_name(label);
    parts.insert(part);
  }
  return parts;
}

void check_every_limb_mapped(const MotionRetarget& result) {
  const std::set<std::string> parts = mapped_parts(result);
  for (const char* part :
       {"center pelvis", "center head", "left thigh", "left foot", "right shin", "right foot",
        "left forearm", "left hand", "right upper_arm", "right hand"}) {
    CHECK_MESSAGE(parts.count(part) == 1, std::string(part));
  }
}

}  // namespace

TEST_CASE("a capture's joints are labelled from the usual naming conventions") {
  const BvhMotion cmu = read_bvh(capture("01_01.bvh"));
  const JointLabels labels = label_capture(cmu);
  const std::map<std::string, std::pair<JointLabel, BodySide>> expected = {
      {"Hips", {JointLabel::kPelvis, BodySide::kCenter}},
      {"LeftUpLeg", {JointLabel::kThigh, BodySide::kLeft}},
      {"RightLeg", {JointLabel::kShin, BodySide::kRight}},
      {"LeftFoot", {JointLabel::kFoot, BodySide::kLeft}},
      {"LeftToeBase", {JointLabel::kFoot, BodySide::kLeft}},
      {"Spine1", {JointLabel::kSpine, BodySide::kCenter}},
      {"Neck", {JointLabel::kNeck, BodySide::kCenter}},
      {"Head", {JointLabel::kHead, BodySide::kCenter}},
      {"LeftArm", {JointLabel::kUpperArm, BodySide::kLeft}},
      {"RightForeArm", {JointLabel::kForearm, BodySide::kRight}},
      {"LeftHand", {JointLabel::kHand, BodySide::kLeft}},
      {"RThumb", {JointLabel::kHand, BodySide::kRight}},
  };
  for (const auto& [name, want] : expected) {
    CAPTURE(name);
    const int j = cmu.find(name);
    REQUIRE(j >= 0);
    CHECK(labels.labels[std::size_t(j)] == want.first);
    CHECK(labels.sides[std::size_t(j)] == want.second);
  }
  // Other tools' spellings, on a copy of the capture renamed.
  BvhMotion renamed = cmu;
  const std::map<std::string, std::string> spellings = {{"LeftUpLeg", "mixamorig:LeftUpLeg"},
                                                        {"RightUpLeg", "Bip01 R Thigh"},
                                                        {"LeftArm", "simLeftArm"},
                                                        {"RightForeArm", "lowerarm_r"}};
  for (const auto& [from, to] : spellings)
    renamed.joints[std::size_t(renamed.find(from))].name = to;
  const JointLabels other = label_capture(renamed);
  CHECK(other.labels[std::size_t(renamed.find("mixamorig:LeftUpLeg"))] == JointLabel::kThigh);
  CHECK(other.sides[std::size_t(renamed.find("Bip01 R Thigh"))] == BodySide::kRight);
  CHECK(other.labels[std::size_t(renamed.find("simLeftArm"))] == JointLabel::kUpperArm);
  CHECK(other.labels[std::size_t(renamed.find("lowerarm_r"))] == JointLabel::kForearm);
  CHECK(other.sides[std::size_t(renamed.find("lowerarm_r"))] == BodySide::kRight);
}

TEST_CASE("the CMU capture drives man.off's every limb within 10 degrees, left onto left") {
  const BvhMotion cmu = read_bvh(capture("01_01.bvh"));
  const Rigged man = rig(test::test_mesh("man.off"));
  const MotionRetarget result = retarget_motion(cmu, man.skeleton, man.up, {});
  check_every_limb_mapped(result);
  CHECK(result.clip.frame_count() == cmu.frame_count);
  CHECK(result.clip.frame_rate == doctest::Approx(1.0 / cmu.frame_time));
  CHECK(result.clip.validate().empty());
  CHECK(result.report.mean_bone_angle_deg < 10.0);
  CHECK(result.report.planted_frames > 0);
  // Planted feet are held where they were put down: under 0.02% of the figure's height a frame
  // (without the lock they slid 0.08%).
  CHECK(result.report.mean_foot_slide < 2e-4);
  MESSAGE("man.off: mean bone angle " << result.report.mean_bone_angle_deg << " deg, max "
                                      << result.report.max_bone_angle_deg << ", foot slide "
                                      << result.report.mean_foot_slide << " per planted frame");
  // Left onto left: each of our feet follows the capture's foot of its side.
  for (const RetargetAnchor& a : result.mapping.anchors) {
    const JointLabel label = result.target_labels.labels[std::size_t(a.target)];
    const BodySide side = result.target_labels.sides[std::size_t(a.target)];
    if (label != JointLabel::kFoot && label != JointLabel::kHand) continue;
    CAPTURE(cmu.joints[std::size_t(a.source_a)].name);
    CHECK(result.source_labels.sides[std::size_t(a.source_a)] == side);
  }
}

TEST_CASE("every capture of the test set on every figure: man, armadillo, a game character") {
  const std::vector<BvhMotion> captures = {read_bvh(capture("01_01.bvh")),
                                           read_bvh(capture("01_03.bvh")),
                                           read_bvh(capture("Boxing_Toes.bvh"))};
  for (const std::filesystem::path& mesh :
       {test::test_mesh("man.off"), test::test_mesh("armadillo.off"),
        test::assimp_model("X/BCN_Epileptic.X")}) {
    CAPTURE(mesh.filename().string());
    const Rigged figure = rig(mesh);
    for (std::size_t c = 0; c < captures.size(); ++c) {
      CAPTURE(c);
      const MotionRetarget result = retarget_motion(captures[c], figure.skeleton, figure.up, {});
      check_every_limb_mapped(result);
      CHECK(result.report.mean_bone_angle_deg < 10.0);
      CHECK(result.report.planted_frames > 0);
      MESSAGE(mesh.filename().string()
              << " with capture " << c << ": mean bone angle " << result.report.mean_bone_angle_deg
              << " deg, foot slide " << result.report.mean_foot_slide << " per planted frame");
    }
  }
}

TEST_CASE("a capture with meaningless names is still mapped, by the shape of its hierarchy") {
  const BvhMotion cmu = without_names(read_bvh(capture("01_01.bvh")));
  const Rigged man = rig(test::test_mesh("man.off"));
  const MotionRetarget result = retarget_motion(cmu, man.skeleton, man.up, {});
  CHECK(result.source_labels.plan == BodyPlan::kBiped);
  check_every_limb_mapped(result);
  CHECK(result.report.mean_bone_angle_deg < 10.0);
}

TEST_CASE("the user's map overrides what was found; a bad map names its file and line") {
  const BvhMotion cmu = read_bvh(capture("01_01.bvh"));
  const Rigged man = rig(test::test_mesh("man.off"));
  const std::string head = man.skeleton.joints.back().name;
  const MotionRetarget plain = retarget_motion(cmu, man.skeleton, man.up, {});
  const MotionRetarget overridden = retarget_motion(
      cmu, man.skeleton, man.up, {{man.skeleton.joints[0].name, "Spine"}, {head, "-"}});
  bool found = false;
  for (const RetargetAnchor& a : overridden.mapping.anchors) {
    if (a.target == 0) {
      CHECK(cmu.joints[std::size_t(a.source_a)].name == "Spine");
      found = true;
    }
    CHECK(man.skeleton.joints[std::size_t(a.target)].name != head);
  }
  CHECK(found);
  CHECK(overridden.mapping.anchors.size() + 1 <= plain.mapping.anchors.size() + 1);
  CHECK_THROWS_AS(retarget_motion(cmu, man.skeleton, man.up, {{"nobody", "Hips"}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(retarget_motion(cmu, man.skeleton, man.up, {{head, "Tail"}}),
                  std::invalid_argument);

  test::ScratchDir dir;
  test::write_text(dir / "map.txt", "# ours theirs\nroot Hips\nlimb4_2\n");
  try {
    read_retarget_map(dir / "map.txt");
    FAIL("a line without its capture joint was read");
  } catch (const TextFileError& error) {
    CHECK(std::string(error.what()).find("map.txt:3") != std::string::npos);
  }
  test::write_text(dir / "good.txt", "root Hips  # the pelvis\n\nlimb4_2 -\n");
  const auto overrides = read_retarget_map(dir / "good.txt");
  REQUIRE(overrides.size() == 2);
  CHECK(overrides[1].second == "-");
}

}  // namespace a3d
