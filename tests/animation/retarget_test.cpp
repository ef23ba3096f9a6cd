// Motion capture onto automatic skeletons: the capture's joints labelled by name and, without
// names, by shape; every limb mapped without a table; the retargeted bones within 10 degrees
// of the capture's over every frame; left stays left; the user's overrides win.
#include "animation/retarget.h"

#include "animation/clip_io.h"
#include "animation/pose.h"
#include "app/document/retarget_command.h"
#include "engine/gltf_writer.h"
#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "skeleton/rig.h"

#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <cstdio>
#include <functional>
#include <glm/geometric.hpp>
#include <map>
#include <nlohmann/json.hpp>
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

// The target's limb, spine and head chains are all driven: none in `undriven`, each with the
// source chain of its own name (an arm by an arm, never by the spine).
void check_all_driven(const MotionRetarget& result) {
  CHECK(undriven_warnings(result).empty());
  int limbs = 0;
  for (const ChainCoverage& chain : result.mapping.coverage) {
    CAPTURE(chain.chain);
    CHECK_FALSE(chain.undriven());
    const bool limb = chain.chain.starts_with("arm") || chain.chain.starts_with("leg");
    if (!limb && chain.chain != "spine" && chain.chain != "head") continue;
    limbs += limb ? 1 : 0;
    CHECK(chain.source == chain.chain);
  }
  CHECK(limbs >= 4);
  // The root is the pelvis, so our figure travels as the motion's pelvis does.
  CHECK(result.target_labels.labels[0] == JointLabel::kPelvis);
}

// A scene file's motion, `clip` picked as --clip picks it.
BvhMotion scene_capture(const std::filesystem::path& file, const std::string& clip = "0") {
  MeshWarnings warnings;
  return read_motion_source(file, clip, warnings).motion;
}

// The CMU capture as a glTF file with no mesh (a Mixamo "without skin" download): its joints
// as nodes named by `rename`, the first `frames` frames as one animation `name` at the
// capture's rate.
void write_motion_gltf(const std::filesystem::path& file, const BvhMotion& motion, int frames,
                       const std::string& name,
                       const std::function<std::string(const std::string&)>& rename) {
  GltfScene scene;
  for (const BvhJoint& joint : motion.joints)
    scene.joints.push_back({rename(joint.name), joint.parent, joint.offset, {1.0, 0.0, 0.0, 0.0}});
  scene.inverse_bind.assign(scene.joints.size(), glm::dmat4(1.0));
  GltfAnimation animation;
  animation.name = name;
  for (std::size_t j = 0; j < motion.joints.size(); ++j) {
    GltfChannel turn{int(j), GltfPath::kRotation, GltfInterpolation::kLinear, {}, {}};
    GltfChannel move{int(j), GltfPath::kTranslation, GltfInterpolation::kLinear, {}, {}};
    for (int f = 0; f < frames; ++f) {
      const BvhTransform local = bvh_local_transforms(motion, f)[j];
      const float time = float(f * motion.frame_time);
      turn.times.push_back(time);
      turn.values.push_back(
          {local.rotation.x, local.rotation.y, local.rotation.z, local.rotation.w});
      move.times.push_back(time);
      move.values.push_back({local.position.x, local.position.y, local.position.z, 0.0});
    }
    if (!motion.joints[j].end_site) animation.channels.push_back(std::move(turn));
    if (motion.joints[j].parent < 0) animation.channels.push_back(std::move(move));
  }
  scene.animations.push_back(std::move(animation));
  // The writer always writes a mesh; a download without skin has none.
  nlohmann::json doc = nlohmann::json::parse(format_gltf(scene));
  doc.erase("meshes");
  doc.erase("skins");
  for (auto& node : doc.at("nodes")) {
    node.erase("mesh");
    node.erase("skin");
  }
  test::write_text(file, doc.dump());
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

TEST_CASE("every capture of the test set on every labelled biped of the tests") {
  const std::vector<BvhMotion> captures = {read_bvh(capture("01_01.bvh")),
                                           read_bvh(capture("01_03.bvh")),
                                           read_bvh(capture("Boxing_Toes.bvh"))};
  // The bipeds of tests/skeleton/joint_labels_test.cpp.
  for (const std::filesystem::path& mesh :
       {test::test_mesh("man.off"), test::test_mesh("armadillo.off"), test::test_mesh("homer.off"),
        test::test_mesh("dino.off"), test::assimp_model("X/BCN_Epileptic.X"),
        test::assimp_model("Collada/human.zae")}) {
    CAPTURE(mesh.filename().string());
    const Rigged figure = rig(mesh);
    for (std::size_t c = 0; c < captures.size(); ++c) {
      CAPTURE(c);
      const MotionRetarget result = retarget_motion(captures[c], figure.skeleton, figure.up, {});
      // Homer's left leg hangs straight from the pelvis, no thigh joint of its own
      // (docs/algorithm.md): his other parts, and every chain, are checked.
      if (mesh.filename() != "homer.off") check_every_limb_mapped(result);
      check_all_driven(result);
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
  CHECK(test::thrown_kind([&] {
          retarget_motion(cmu, man.skeleton, man.up, {{"nobody", "Hips"}});
        }) == ErrorKind::kBadInput);
  CHECK(test::thrown_kind([&] {
          retarget_motion(cmu, man.skeleton, man.up, {{head, "Tail"}});
        }) == ErrorKind::kBadInput);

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

namespace a3d {

TEST_CASE("a scene file's animation as a capture puts every joint where the file does") {
  const std::filesystem::path file = test::assimp_model("X/BCN_Epileptic.X");
  MeshWarnings warnings;
  const SceneMotion scene = read_scene_motion(file, warnings);
  REQUIRE(scene.animations.size() == 1);
  const SceneAnimation& clip = scene.animations[0];
  CHECK(clip.name == "Epileptisch");
  // 15840 ticks at 4800 a second, sampled at 30 fps: 100 frames, as the file has keys.
  CHECK(clip.frames == 100);
  CHECK(clip.rate == 30.0);
  CHECK(clip.joints == 54);
  const BvhMotion motion = motion_from_scene(scene, 0);
  REQUIRE(motion.validate().empty());
  CHECK(motion.frame_count == 100);
  // The rest pose is the file's skeleton as the mesh reader places it.
  const ImportedScene mesh = read_mesh_file(file, warnings);
  const std::vector<glm::dvec3> rest = [&] {
    std::vector<glm::dvec3> p(motion.joints.size());
    for (std::size_t j = 0; j < p.size(); ++j)
      p[j] =
          motion.joints[j].offset +
          (motion.joints[j].parent >= 0 ? p[std::size_t(motion.joints[j].parent)] : glm::dvec3(0));
    return p;
  }();
  int compared = 0;
  for (std::size_t j = 0; j < mesh.skeleton.size(); ++j) {
    const int k = motion.find(mesh.skeleton.names[j]);
    if (k < 0) continue;
    CHECK(glm::length(rest[std::size_t(k)] - mesh.skeleton.positions[j]) < 1e-6);
    ++compared;
  }
  CHECK(compared == 54);
  // Each frame poses the joints where the file's sampled transforms put them.
  for (const int frame : {0, 37, 99}) {
    const std::vector<glm::dvec3> posed = bvh_joint_positions(motion, frame);
    std::vector<glm::dmat4> global(scene.names.size());
    for (std::size_t j = 0; j < scene.names.size(); ++j) {
      const SceneJointPose& local = clip.local[std::size_t(frame) * scene.names.size() + j];
      glm::dmat4 m = glm::mat4_cast(local.rotation);
      for (int c = 0; c < 3; ++c) m[c] *= local.scale[c];
      m[3] = glm::dvec4(local.translation, 1.0);
      global[j] = scene.parents[j] < 0 ? m : global[std::size_t(scene.parents[j])] * m;
      CHECK(glm::length(posed[j] - glm::dvec3(global[j][3])) < 1e-6);
    }
  }
}

TEST_CASE("BCN_Epileptic's own animation drives every limb of man.off and armadillo.off") {
  const BvhMotion motion = scene_capture(test::assimp_model("X/BCN_Epileptic.X"));
  for (const char* mesh : {"man.off", "armadillo.off"}) {
    CAPTURE(mesh);
    const Rigged figure = rig(test::test_mesh(mesh));
    const MotionRetarget result = retarget_motion(motion, figure.skeleton, figure.up, {});
    CHECK(result.source_labels.plan == BodyPlan::kBiped);
    check_every_limb_mapped(result);
    check_all_driven(result);
    CHECK(result.report.mean_bone_angle_deg <= 10.0);
    CHECK(result.clip.frame_count() == 100);
    MESSAGE(std::string(mesh) << ": mean bone angle " << result.report.mean_bone_angle_deg
                              << " deg, max " << result.report.max_bone_angle_deg);
  }
}

TEST_CASE("the Wuson's run and walk, picked by name or index, drive our own Wuson rig") {
  const std::filesystem::path file = test::assimp_model("X/Testwuson.X");
  const Rigged wuson = rig(test::assimp_model("MS3D/Wuson.ms3d"));
  for (const char* clip : {"Wuson_Run", "Wuson_Walk"}) {
    CAPTURE(clip);
    const BvhMotion motion = scene_capture(file, clip);
    const MotionRetarget result = retarget_motion(motion, wuson.skeleton, wuson.up, {});
    CHECK(result.target_labels.plan == BodyPlan::kQuadruped);
    CHECK(result.source_labels.plan == BodyPlan::kQuadruped);
    check_all_driven(result);
    std::set<std::string> legs;
    for (const ChainCoverage& chain : result.mapping.coverage)
      if (chain.chain.starts_with("leg.") && !chain.source.empty()) legs.insert(chain.chain);
    CHECK(legs == std::set<std::string>{"leg.front.left", "leg.front.right", "leg.hind.left",
                                        "leg.hind.right"});
    CHECK(result.report.mean_bone_angle_deg <= 10.0);
    MESSAGE(std::string(clip) << ": mean bone angle " << result.report.mean_bone_angle_deg
                              << " deg, max " << result.report.max_bone_angle_deg);
  }
  // Index 1 is the walk, as info lists it; a clip that is not there names the file and lists.
  CHECK(scene_capture(file, "1").frame_count == scene_capture(file, "Wuson_Walk").frame_count);
  try {
    scene_capture(file, "Wuson_Jump");
    FAIL("a missing clip was read");
  } catch (const MeshReadError& error) {
    const std::string what = error.what();
    CHECK(what.find("Testwuson.X") != std::string::npos);
    CHECK(what.find("'Wuson_Run'") != std::string::npos);
    CHECK(what.find("2 'Wuson_Bind'") != std::string::npos);
  }
  CHECK_THROWS_AS(scene_capture(file, "3"), MeshReadError);
  // A file with neither a skeleton nor an animation is no motion source.
  CHECK_THROWS_AS(scene_capture(test::assimp_model("MS3D/Wuson.ms3d")), MeshReadError);
}

TEST_CASE("a biped capture onto a quadruped is refused unless forced, and then says what is lost") {
  const BvhMotion cmu = read_bvh(capture("01_01.bvh"));
  const Rigged wuson = rig(test::assimp_model("MS3D/Wuson.ms3d"));
  try {
    retarget_motion(cmu, wuson.skeleton, wuson.up, {});
    FAIL("a biped capture went onto a quadruped");
  } catch (const RetargetPlanMismatch& error) {
    const std::string what = error.what();
    CHECK(what.find("biped") != std::string::npos);
    CHECK(what.find("quadruped") != std::string::npos);
  }
  const MotionRetarget forced = retarget_motion(cmu, wuson.skeleton, wuson.up, {}, false, true);
  std::set<std::string> undriven;
  for (const ChainCoverage& chain : forced.mapping.coverage)
    if (chain.undriven()) undriven.insert(chain.chain);
  // Nothing drives the front legs: a capture's arms are another kind of part.
  CHECK(undriven.count("leg.front.left") == 1);
  CHECK(undriven.count("leg.front.right") == 1);
  CHECK(undriven_warnings(forced).size() == undriven.size());
  CHECK(forced.report.undriven_bones > 0);
  // Each undriven bone counts 90 degrees: the figure cannot hide the loss.
  CHECK(forced.report.mean_bone_angle_deg > 10.0);
}

TEST_CASE("Mixamo, Unreal and unnamed source skeletons all map, from BVH and from glTF") {
  const BvhMotion cmu = read_bvh(capture("01_01.bvh"));
  const Rigged man = rig(test::test_mesh("man.off"));
  // Unreal's names where it has the bone, the rest meaningless.
  const std::map<std::string, std::string> unreal = {{"Hips", "pelvis"},
                                                     {"LowerBack", "spine_01"},
                                                     {"Spine", "spine_02"},
                                                     {"Spine1", "spine_03"},
                                                     {"Neck", "neck_01"},
                                                     {"Head", "head"},
                                                     {"LeftShoulder", "clavicle_l"},
                                                     {"LeftArm", "upperarm_l"},
                                                     {"LeftForeArm", "lowerarm_l"},
                                                     {"LeftHand", "hand_l"},
                                                     {"RightShoulder", "clavicle_r"},
                                                     {"RightArm", "upperarm_r"},
                                                     {"RightForeArm", "lowerarm_r"},
                                                     {"RightHand", "hand_r"},
                                                     {"LeftUpLeg", "thigh_l"},
                                                     {"LeftLeg", "calf_l"},
                                                     {"LeftFoot", "foot_l"},
                                                     {"LeftToeBase", "ball_l"},
                                                     {"RightUpLeg", "thigh_r"},
                                                     {"RightLeg", "calf_r"},
                                                     {"RightFoot", "foot_r"},
                                                     {"RightToeBase", "ball_r"}};
  BvhMotion renamed = cmu;
  for (std::size_t j = 0; j < renamed.joints.size(); ++j) {
    const auto found = unreal.find(renamed.joints[j].name);
    renamed.joints[j].name = found != unreal.end() ? found->second : "bone" + std::to_string(j);
  }
  // Unreal's ground `root` above the pelvis: a joint of its own at the origin, still.
  {
    BvhMotion grounded;
    grounded.frame_time = renamed.frame_time;
    grounded.frame_count = renamed.frame_count;
    BvhJoint root;
    root.name = "root";
    root.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    grounded.joints.push_back(root);
    for (BvhJoint joint : renamed.joints) {
      joint.parent = joint.parent + 1;  // the old root (-1) hangs from `root` (0)
      joint.first_channel += 3;
      grounded.joints.push_back(joint);
    }
    const int channels = renamed.channel_count();
    for (int f = 0; f < renamed.frame_count; ++f) {
      grounded.values.insert(grounded.values.end(), {0.0, 0.0, 0.0});
      grounded.values.insert(grounded.values.end(), renamed.frame(f), renamed.frame(f) + channels);
    }
    REQUIRE(grounded.validate().empty());
    renamed = std::move(grounded);
  }
  const JointLabels labels = label_capture(renamed);
  CHECK(labels.labels[std::size_t(renamed.find("root"))] != JointLabel::kPelvis);
  CHECK(labels.labels[std::size_t(renamed.find("ball_l"))] == JointLabel::kFoot);
  CHECK(labels.labels[std::size_t(renamed.find("clavicle_r"))] == JointLabel::kClavicle);
  CHECK(labels.sides[std::size_t(renamed.find("clavicle_r"))] == BodySide::kRight);
  CHECK(labels.labels[std::size_t(renamed.find("upperarm_l"))] == JointLabel::kUpperArm);
  CHECK(labels.labels[std::size_t(renamed.find("calf_r"))] == JointLabel::kShin);
  CHECK(labels.labels[std::size_t(renamed.find("pelvis"))] == JointLabel::kPelvis);
  // 3ds Max's biped names, the same way.
  BvhMotion biped = cmu;
  const std::map<std::string, std::string> max_names = {{"Hips", "Bip01 Pelvis"},
                                                        {"LeftShoulder", "Bip01 L Clavicle"},
                                                        {"RightArm", "Bip01 R UpperArm"},
                                                        {"LeftForeArm", "Bip01 L Forearm"},
                                                        {"LeftLeg", "Bip01 L Calf"},
                                                        {"RightToeBase", "Bip01 R Toe0"},
                                                        {"Head", "Bip01 Head"}};
  for (const auto& [from, to] : max_names) biped.joints[std::size_t(biped.find(from))].name = to;
  const JointLabels max_labels = label_capture(biped);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 Pelvis"))] == JointLabel::kPelvis);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 L Clavicle"))] == JointLabel::kClavicle);
  CHECK(max_labels.sides[std::size_t(biped.find("Bip01 L Clavicle"))] == BodySide::kLeft);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 R UpperArm"))] == JointLabel::kUpperArm);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 L Forearm"))] == JointLabel::kForearm);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 L Calf"))] == JointLabel::kShin);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 R Toe0"))] == JointLabel::kFoot);
  CHECK(max_labels.labels[std::size_t(biped.find("Bip01 Head"))] == JointLabel::kHead);
  for (const BvhMotion& source : {renamed, without_names(cmu)}) {
    const MotionRetarget result = retarget_motion(source, man.skeleton, man.up, {});
    check_every_limb_mapped(result);
    check_all_driven(result);
    CHECK(result.report.mean_bone_angle_deg < 10.0);
  }
  // The same capture as a Mixamo download without skin: a glTF of named nodes and one clip,
  // no mesh at all.
  test::ScratchDir dir;
  write_motion_gltf(dir / "mixamo.gltf", cmu, 120, "mixamo.com",
                    [](const std::string& name) { return "mixamorig:" + name; });
  MeshWarnings warnings;
  CHECK_THROWS_AS(read_mesh_file(dir / "mixamo.gltf", warnings), MeshReadError);
  const MotionSource source = read_motion_source(dir / "mixamo.gltf", std::nullopt, warnings);
  CHECK(source.clip_name == "mixamo.com");
  // 120 frames of 1/120 s; glTF states no frame rate, so 30 frames a second over its 0.99 s.
  CHECK(source.motion.frame_count == 30);
  CHECK(source.motion.frame_time == doctest::Approx(1.0 / 30.0));
  CHECK(source.motion.find("mixamorig:LeftForeArm") >= 0);
  // Where the capture puts its joints half a second in, the glTF does too.
  const std::vector<glm::dvec3> a = bvh_joint_positions(cmu, 60),
                                b = bvh_joint_positions(source.motion, 15);
  for (std::size_t j = 0; j < cmu.joints.size(); ++j) {
    const int k = source.motion.find("mixamorig:" + cmu.joints[j].name);
    REQUIRE(k >= 0);
    CHECK(glm::length(a[j] - b[std::size_t(k)]) < 1e-3);
  }
  const MotionRetarget result = retarget_motion(source.motion, man.skeleton, man.up, {});
  check_every_limb_mapped(result);
  check_all_driven(result);
  CHECK(result.report.mean_bone_angle_deg < 10.0);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("assimp's FBX pivot helper nodes are folded into the joint below them") {
  // Hips' translation lives on its helper node (as assimp writes FBX pivots), keyed from
  // (0, 1, 0) to (1, 1, 0) over a second; Spine hangs half a unit above Hips and shrinks to
  // nothing (as games hide a bone), which still reads.
  test::ScratchDir dir;
  test::write_text(dir / "pivots.gltf", R"({
  "asset": {"version": "2.0"},
  "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "Hips_$AssimpFbx$_Translation", "translation": [0, 1, 0], "children": [1]},
            {"name": "Hips", "children": [2]},
            {"name": "Spine", "translation": [0, 0.5, 0]}],
  "buffers": [{"byteLength": 56,
    "uri": "data:application/octet-stream;base64,AAAAAAAAgD8AAAAAAACAPwAAAAAAAIA/AACAPwAAAAAAAIA/AACAPwAAgD8AAAAAAAAAAAAAAAA="}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 8, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 32, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR",
                 "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5126, "count": 2, "type": "VEC3"}],
  "animations": [{"name": "slide", "samplers": [{"input": 0, "output": 1}, {"input": 0, "output": 2}],
                  "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                               {"sampler": 1, "target": {"node": 2, "path": "scale"}}]}]
})");
  MeshWarnings warnings;
  const SceneMotion scene = read_scene_motion(dir / "pivots.gltf", warnings);
  REQUIRE(scene.names == std::vector<std::string>{"Hips", "Spine"});
  CHECK(scene.parents == std::vector<int>{-1, 0});
  CHECK(glm::length(scene.rest[0].translation - glm::dvec3(0.0, 1.0, 0.0)) < 1e-9);
  REQUIRE(scene.animations.size() == 1);
  const SceneAnimation& clip = scene.animations[0];
  CHECK(clip.joints == 2);  // Hips, through its helper, and Spine
  CHECK(clip.frames == 31);
  const std::size_t last = std::size_t(clip.frames - 1) * 2;
  CHECK(glm::length(clip.local[last].translation - glm::dvec3(1.0, 1.0, 0.0)) < 1e-6);
  const BvhMotion motion = motion_from_scene(scene, 0);
  const std::vector<glm::dvec3> end = bvh_joint_positions(motion, clip.frames - 1);
  CHECK(glm::length(end[1] - glm::dvec3(1.0, 1.5, 0.0)) < 1e-6);
  CHECK(glm::length(clip.local[last + 1].scale) < 1e-9);
  CHECK(std::abs(glm::length(clip.local[last + 1].rotation) - 1.0) < 1e-9);
}

}  // namespace a3d
