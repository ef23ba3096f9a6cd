// Engine templates: the tables in docs/formats.md are what the code builds; a hand-made biped
// with five fingers a hand and a tail, and the labelled bipeds of the test data, conform to
// every template with exactly its bones and parents, fingers only where found, the tail kept
// as an extra chain, and rest frames whose hinge carries both hands forward; a quadruped is
// refused naming its plan; .skel version 2 keeps the frames and labels; rest-pose edits
// (split, delete, move, reparent) keep the template's bone roll.
#include "skeleton/rig_template.h"

#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "engine/text_file.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_edit.h"
#include "skeleton/skeleton_io.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace a3d {
namespace {

struct DocBone {
  std::string name, parent;
};

// The bone rows of each "#### `NAME`: ..." table under "## Engine templates".
std::map<std::string, std::vector<DocBone>> doc_tables() {
  std::ifstream in(test::source_dir() / "docs" / "formats.md");
  REQUIRE(in);
  std::map<std::string, std::vector<DocBone>> tables;
  std::string line, current;
  bool in_section = false;
  auto quoted = [](const std::string& cell) {
    const std::size_t a = cell.find('`'), b = cell.rfind('`');
    return a != std::string::npos && b > a ? cell.substr(a + 1, b - a - 1) : std::string();
  };
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line.find("Engine templates") != std::string::npos;
    if (!in_section) continue;
    if (line.rfind("#### `", 0) == 0) {
      current = quoted(line.substr(0, line.find(':')));
      continue;
    }
    if (current.empty() || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    REQUIRE(cells.size() >= 3);
    tables[current].push_back({quoted(cells[0]), quoted(cells[1])});
  }
  return tables;
}

// A T-posed figure, Y up, facing +Z (left is +X), labelled by hand: spine, chest, neck, head,
// arms with five three-segment fingers and tips, legs with feet, and a tail.
struct HandMade {
  Skeleton skeleton;
  JointLabels labels;
};

HandMade hand_made_biped(bool fingers) {
  HandMade out;
  std::vector<JointLabel> labels;
  std::vector<BodySide> sides;
  std::vector<int> segments;
  std::vector<char> tips;
  auto add = [&](const std::string& name, int parent, glm::dvec3 p, JointLabel label,
                 BodySide side = BodySide::kCenter, int segment = 0, bool tip = false) {
    out.skeleton.joints.push_back({name, parent, p, 0.05});
    labels.push_back(label);
    sides.push_back(side);
    segments.push_back(segment);
    tips.push_back(tip ? 1 : 0);
    return int(out.skeleton.joints.size()) - 1;
  };
  const int pelvis = add("root", -1, {0, 1.0, 0}, JointLabel::kPelvis);
  const int spine = add("spine", pelvis, {0, 1.2, 0}, JointLabel::kSpine);
  const int chest = add("chest", spine, {0, 1.4, 0}, JointLabel::kChest);
  const int neck = add("neck", chest, {0, 1.55, 0}, JointLabel::kNeck);
  const int head = add("head", neck, {0, 1.65, 0}, JointLabel::kHead);
  add("head_2", head, {0, 1.85, 0}, JointLabel::kHead);
  const JointLabel finger_labels[] = {JointLabel::kThumb, JointLabel::kIndex, JointLabel::kMiddle,
                                      JointLabel::kRing, JointLabel::kPinky};
  // Each limb on the left (+x, names ending in "l"), then on the right.
  struct Side {
    double x;
    BodySide side;
    std::string n;
  };
  const Side both_sides[] = {{1.0, BodySide::kLeft, "l"}, {-1.0, BodySide::kRight, "r"}};
  for (const auto& [x, side, n] : both_sides) {
    const int upper = add("upper_" + n, chest, {0.2 * x, 1.45, 0}, JointLabel::kUpperArm, side);
    const int fore = add("fore_" + n, upper, {0.5 * x, 1.45, 0}, JointLabel::kForearm, side);
    const int hand = add("hand_" + n, fore, {0.75 * x, 1.45, 0}, JointLabel::kHand, side);
    if (!fingers) add("hand_" + n + "_2", hand, {0.85 * x, 1.45, 0}, JointLabel::kHand, side);
    for (int f = 0; fingers && f < 5; ++f) {
      const double z = 0.05 - 0.02 * f;
      int parent = hand;
      for (int k = 1; k <= 4; ++k)
        parent = add(std::string(1, 'f')
                         .append(std::to_string(f))
                         .append(1, '_')
                         .append(std::to_string(k))
                         .append(n),
                     parent, {(0.79 + 0.035 * k) * x, 1.45, z}, finger_labels[f], side,
                     std::min(k, 3), k == 4);
    }
  }
  for (const auto& [x, side, n] : both_sides) {
    const int thigh = add("thigh_" + n, pelvis, {0.1 * x, 0.95, 0}, JointLabel::kThigh, side);
    const int shin = add("shin_" + n, thigh, {0.1 * x, 0.5, 0}, JointLabel::kShin, side);
    const int foot = add("foot_" + n, shin, {0.1 * x, 0.08, 0}, JointLabel::kFoot, side);
    add("foot_" + n + "_2", foot, {0.1 * x, 0.02, 0.15}, JointLabel::kFoot, side);
  }
  const int tail = add("tail", pelvis, {0, 0.9, -0.1}, JointLabel::kTail);
  add("tail_2", tail, {0, 0.8, -0.25}, JointLabel::kTail);
  out.labels.reset(out.skeleton.joints.size());
  out.labels.plan = BodyPlan::kBiped;
  out.labels.confidence = 0.9;
  out.labels.labels = labels;
  out.labels.sides = sides;
  out.labels.segments = segments;
  out.labels.tips = tips;
  out.labels.forward = {0, 0, 1};
  out.labels.left = {1, 0, 0};
  out.labels.facing_from = "toes";
  return out;
}

// The template's bones as the conformed skeleton has them, extra bones left out.
std::vector<DocBone> template_bones(const ConformedSkeleton& conformed) {
  std::vector<DocBone> bones;
  const Skeleton& s = conformed.skeleton;
  for (std::size_t j = 0; j + std::size_t(conformed.extra_bones) < s.joints.size(); ++j)
    bones.push_back({s.joints[j].name,
                     s.joints[j].parent < 0 ? "" : s.joints[std::size_t(s.joints[j].parent)].name});
  return bones;
}

// The hand-made biped, with or without fingers, conformed to each template in turn, with the
// template's table as docs/formats.md gives it.
struct ConformedToTemplate {
  RigTemplate id;
  ConformedSkeleton conformed;
  std::vector<DocBone> table;
};
std::vector<ConformedToTemplate> conformed_to_every_template(bool fingers) {
  const auto tables = doc_tables();
  const HandMade biped = hand_made_biped(fingers);
  std::vector<ConformedToTemplate> all;
  for (RigTemplate id : rig_templates())
    all.push_back({id, conform_to_template(biped.skeleton, biped.labels, id),
                   tables.at(rig_template_name(id))});
  return all;
}

bool same(const std::vector<DocBone>& a, const std::vector<DocBone>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].parent != b[i].parent) return false;
  return true;
}

// Where joint `child` ends up when `joint` turns 90 degrees about its local hinge axis, as
// an engine plays a clip keyed on the bone (its rest frame Q, then the turn in its frame).
glm::dvec3 turned_about_hinge(const Skeleton& s, int joint, int child, BoneAxis along) {
  const glm::dquat q = s.rest_rotations[std::size_t(joint)];
  const glm::dvec3 hinge = along == BoneAxis::kY ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
  const glm::dquat turn = glm::angleAxis(glm::half_pi<double>(), hinge);
  const glm::dvec3 p = s.joints[std::size_t(joint)].position;
  const glm::dvec3 local = glm::inverse(q) * (s.joints[std::size_t(child)].position - p);
  return p + q * (turn * local);
}

// Both forearms turned +90 degrees about their hinge carry the hands forward (a wrong roll
// carries them up, down or sideways).
void check_hands_move_forward(const ConformedSkeleton& conformed, RigTemplate id) {
  const Skeleton& s = conformed.skeleton;
  const glm::dvec3 forward = glm::normalize(conformed.labels.forward);
  int checked = 0;
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    if (conformed.labels.labels[j] != JointLabel::kHand) continue;
    const int fore = s.joints[j].parent;
    REQUIRE(fore >= 0);
    REQUIRE(conformed.labels.labels[std::size_t(fore)] == JointLabel::kForearm);
    const glm::dvec3 moved = turned_about_hinge(s, fore, int(j), rig_template_table(id).along) -
                             s.joints[std::size_t(fore)].position;
    CAPTURE(s.joints[j].name);
    // As far forward as a turn about the elbow can carry it: all the way where the forearm
    // lies across the body's facing (a T or A pose), less where it already reaches forward.
    const glm::dvec3 bone =
        glm::normalize(s.joints[j].position - s.joints[std::size_t(fore)].position);
    const double reach = glm::length(forward - glm::dot(forward, bone) * bone);
    REQUIRE(reach > 0.3);
    CHECK(glm::dot(glm::normalize(moved), forward) > 0.99 * reach);
    ++checked;
  }
  CHECK(checked == 2);
}

TEST_CASE("each template's table in docs/formats.md is the code's") {
  const auto tables = doc_tables();
  CHECK(tables.size() == rig_templates().size());
  for (RigTemplate id : rig_templates()) {
    CAPTURE(std::string(rig_template_name(id)));
    REQUIRE(tables.count(rig_template_name(id)) == 1);
    const std::vector<DocBone>& doc = tables.at(rig_template_name(id));
    std::vector<DocBone> code;
    for (const TemplateBone& bone : rig_template_table(id).bones)
      code.push_back({bone.name, bone.parent});
    CHECK(same(doc, code));
    for (const DocBone& bone : code) CHECK(is_valid_joint_name(bone.name));
  }
  CHECK(rig_template_table(RigTemplate::kMixamo).bones.size() == 65);
}

TEST_CASE("a hand-made biped with fingers conforms to every template's whole table") {
  for (const auto& [id, conformed, table] : conformed_to_every_template(true)) {
    CAPTURE(std::string(rig_template_name(id)));
    CHECK(same(template_bones(conformed), table));
    // The tail stays, as two extra bones under the hips.
    REQUIRE(conformed.extra_bones == 2);
    const Skeleton& s = conformed.skeleton;
    const Joint& tail = s.joints[s.joints.size() - 2];
    const int hips = id == RigTemplate::kUnreal ? 1 : 0;
    CHECK(tail.parent == hips);
    CHECK(tail.name == s.joints[std::size_t(hips)].name + "_extra1_1");
    CHECK(s.joints.back().parent == int(s.joints.size()) - 2);
    CHECK(conformed.labels.labels.back() == JointLabel::kExtra);
    // Every input joint goes somewhere; the fingertips stand where they were.
    for (int c : conformed.joint_of) CHECK(c >= 0);
    REQUIRE(s.rest_rotations.size() == s.joints.size());
    check_hands_move_forward(conformed, id);
    // Knees: the same turn carries the feet backward.
    for (std::size_t j = 0; j < s.joints.size(); ++j)
      if (conformed.labels.labels[j] == JointLabel::kFoot) {
        const int shin = s.joints[j].parent;
        const glm::dvec3 moved = turned_about_hinge(s, shin, int(j), rig_template_table(id).along) -
                                 s.joints[std::size_t(shin)].position;
        CHECK(glm::normalize(moved).z < -0.95);
      }
    // Mirrored: the left and right hinge axes are mirror images through the body's middle
    // plane (x = 0), negated as an axis is.
    const glm::dvec3 hinge =
        rig_template_table(id).along == BoneAxis::kY ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
    std::vector<glm::dvec3> forearm_hinges;
    for (std::size_t j = 0; j < s.joints.size(); ++j)
      if (conformed.labels.labels[j] == JointLabel::kForearm)
        forearm_hinges.push_back(s.rest_rotations[j] * hinge);
    REQUIRE(forearm_hinges.size() == 2);
    const glm::dvec3 mirrored(-forearm_hinges[0].x, forearm_hinges[0].y, forearm_hinges[0].z);
    CHECK(glm::length(-mirrored - forearm_hinges[1]) < 1e-9);
  }
}

TEST_CASE("a hand without fingers keeps one hand bone; a finger's segments follow its labels") {
  for (const auto& [id, conformed, table] : conformed_to_every_template(false)) {
    CAPTURE(std::string(rig_template_name(id)));
    std::vector<DocBone> expected;
    const std::vector<TemplateBone>& bones = rig_template_table(id).bones;
    for (std::size_t i = 0; i < bones.size(); ++i)
      if (bones[i].role != TemplateRole::kFinger) expected.push_back(table[i]);
    CHECK(same(template_bones(conformed), expected));
  }
  // Mixamo's first index joint stands at the index finger's knuckle.
  const HandMade with = hand_made_biped(true);
  const ConformedSkeleton mixamo =
      conform_to_template(with.skeleton, with.labels, RigTemplate::kMixamo);
  const int index1 = mixamo.skeleton.find("mixamorig:LeftHandIndex1");
  const int tip = mixamo.skeleton.find("mixamorig:LeftHandIndex4");
  REQUIRE(index1 >= 0);
  REQUIRE(tip >= 0);
  CHECK(mixamo.skeleton.joints[std::size_t(index1)].position ==
        with.skeleton.joints[std::size_t(with.skeleton.find("f1_1l"))].position);
  CHECK(mixamo.origin[std::size_t(tip)] == with.skeleton.find("f1_4l"));
}

TEST_CASE("a piece of the skeleton apart from the body hangs from the hips as an extra chain") {
  HandMade biped = hand_made_biped(false);
  biped.skeleton.joints.push_back({"prop", -1, {0.9, 1.0, 0.3}, 0.02});
  biped.skeleton.joints.push_back(
      {"prop_2", int(biped.skeleton.joints.size()) - 1, {0.9, 1.3, 0.3}, 0.02});
  for (int k = 0; k < 2; ++k) {
    biped.labels.labels.push_back(JointLabel::kUnknown);
    biped.labels.sides.push_back(BodySide::kCenter);
    biped.labels.segments.push_back(0);
    biped.labels.tips.push_back(0);
    biped.labels.legs.push_back(0);
    biped.labels.extra_of.push_back(-1);
  }
  const ConformedSkeleton conformed =
      conform_to_template(biped.skeleton, biped.labels, RigTemplate::kMixamo);
  for (int c : conformed.joint_of) CHECK(c >= 0);
  const Skeleton& s = conformed.skeleton;
  const int prop = conformed.joint_of[std::size_t(biped.skeleton.find("prop"))];
  const int prop_2 = conformed.joint_of[std::size_t(biped.skeleton.find("prop_2"))];
  CHECK(s.joints[std::size_t(prop)].name == "mixamorig:Hips_extra2_1");
  CHECK(s.joints[std::size_t(prop)].parent == 0);
  CHECK(s.joints[std::size_t(prop_2)].parent == prop);
  CHECK(count_roots(s) == 1);
}

TEST_CASE("a quadruped, or a biped with no arm, is refused naming the plan") {
  HandMade biped = hand_made_biped(false);
  JointLabels four = biped.labels;
  four.plan = BodyPlan::kQuadruped;
  four.reason = "four feet";
  try {
    conform_to_template(biped.skeleton, four, RigTemplate::kMixamo);
    FAIL("a quadruped was conformed");
  } catch (const TemplateError& error) {
    CHECK(std::string(error.what()).find("plan is quadruped") != std::string::npos);
    CHECK(error.kind() == ErrorKind::kBadInput);
  }
  for (std::size_t j = 0; j < biped.labels.labels.size(); ++j)
    if (biped.labels.sides[j] == BodySide::kRight &&
        (biped.labels.labels[j] == JointLabel::kHand ||
         biped.labels.labels[j] == JointLabel::kForearm ||
         biped.labels.labels[j] == JointLabel::kUpperArm))
      biped.labels.labels[j] = JointLabel::kUnknown;
  CHECK_THROWS_WITH_AS(conform_to_template(biped.skeleton, biped.labels, RigTemplate::kUnity),
                       doctest::Contains("no right arm"), TemplateError);
}

TEST_CASE("the labelled bipeds of the test data conform with the tables' bones and hinges") {
  const auto tables = doc_tables();
  for (const std::filesystem::path& file :
       {test::test_mesh("man.off"), test::test_mesh("armadillo.off"), test::test_mesh("dino.off"),
        test::assimp_model("X/BCN_Epileptic.X"), test::assimp_model("Collada/human.zae")}) {
    CAPTURE(file.string());
    MeshWarnings warnings;
    const ImportedScene scene = read_mesh_file(file, warnings);
    RigParams params;
    params.skin_weights = false;
    const Skeleton skeleton = RigJob{&scene.mesh, params}.Run().skeleton;
    const JointLabels labels =
        label_joints(skeleton, {up_vector(choose_up_axis(scene, std::nullopt).axis), false});
    REQUIRE(labels.plan == BodyPlan::kBiped);
    for (RigTemplate id : rig_templates()) {
      CAPTURE(std::string(rig_template_name(id)));
      const ConformedSkeleton conformed = conform_to_template(skeleton, labels, id);
      // No fingers are labelled on these: the tables' rows without them, in order.
      std::vector<DocBone> expected;
      const std::vector<TemplateBone>& bones = rig_template_table(id).bones;
      for (std::size_t i = 0; i < bones.size(); ++i)
        if (bones[i].role != TemplateRole::kFinger)
          expected.push_back(tables.at(rig_template_name(id))[i]);
      CHECK(same(template_bones(conformed), expected));
      check_hands_move_forward(conformed, id);
      for (int c : conformed.joint_of) CHECK(c >= 0);
      for (const Joint& joint : conformed.skeleton.joints) CHECK(is_valid_joint_name(joint.name));
    }
  }
}

TEST_CASE("carried weights keep each vertex's total on the conformed joints") {
  const HandMade biped = hand_made_biped(false);
  const ConformedSkeleton conformed =
      conform_to_template(biped.skeleton, biped.labels, RigTemplate::kMixamo);
  SkinWeights weights;
  VertexInfluences v;
  v.joint = {biped.skeleton.find("spine"), biped.skeleton.find("chest"),
             biped.skeleton.find("hand_l_2"), biped.skeleton.find("tail")};
  v.weight = {0.4f, 0.3f, 0.2f, 0.1f};
  weights.vertices.push_back(v);
  const SkinWeights carried = carry_skin_weights(weights, conformed);
  REQUIRE(carried.vertices.size() == 1);
  float total = 0.0f;
  for (std::size_t k = 0; k < 4; ++k)
    if (carried.vertices[0].joint[k] >= 0) total += carried.vertices[0].weight[k];
  CHECK(total == doctest::Approx(1.0f));
  const int hand = conformed.skeleton.find("mixamorig:LeftHand");
  bool hand_found = false;
  for (std::size_t k = 0; k < 4; ++k)
    if (carried.vertices[0].joint[k] == hand) hand_found = carried.vertices[0].weight[k] > 0.19f;
  CHECK(hand_found);
}

TEST_CASE(".skel version 2 keeps rest frames and labels; version 1 still reads") {
  const HandMade biped = hand_made_biped(true);
  const ConformedSkeleton conformed =
      conform_to_template(biped.skeleton, biped.labels, RigTemplate::kUnreal);
  const std::string text = format_skeleton(conformed.skeleton, &conformed.labels);
  CHECK(text.find("animate3d_skeleton 2\n") != std::string::npos);
  std::optional<JointLabels> labels;
  const Skeleton read = parse_skeleton(text, "x.skel", &labels);
  REQUIRE(read.joints.size() == conformed.skeleton.joints.size());
  REQUIRE(read.rest_rotations.size() == read.joints.size());
  for (std::size_t j = 0; j < read.joints.size(); ++j) {
    CHECK(read.joints[j].name == conformed.skeleton.joints[j].name);
    CHECK(std::abs(glm::dot(read.rest_rotations[j], conformed.skeleton.rest_rotations[j])) >
          1.0 - 1e-12);
  }
  REQUIRE(labels.has_value());
  CHECK(labels->plan == BodyPlan::kBiped);
  CHECK(labels->labels == conformed.labels.labels);
  CHECK(labels->sides == conformed.labels.sides);
  CHECK(labels->segments == conformed.labels.segments);
  CHECK(labels->tips == conformed.labels.tips);
  CHECK(labels->extra_of == conformed.labels.extra_of);
  CHECK(labels->forward == conformed.labels.forward);
  // Without frames or labels it is version 1, as before.
  CHECK(format_skeleton(biped.skeleton).find("animate3d_skeleton 1\n") != std::string::npos);
  const Skeleton one = parse_skeleton(format_skeleton(biped.skeleton), "y.skel", &labels);
  CHECK(one.joints.size() == biped.skeleton.joints.size());
  CHECK(one.rest_rotations.empty());
  CHECK_FALSE(labels.has_value());
  // Strict, naming the line.
  auto error_line = [](const std::string& bad) {
    try {
      parse_skeleton(bad, "bad.skel");
    } catch (const TextFileError& error) {
      return std::to_string(error.line()) + ": " + error.problem();
    }
    return std::string("accepted");
  };
  const std::string head = "animate3d_skeleton 2\njoints 1\njoint 0 a -1 0 0 0 1\n";
  CHECK(error_line(head + "rest_rotations 1\nrest 0 2 0 0 0\nlabels 0\ncut_bones 0\nend\n") ==
        "5: a rest rotation must be a unit quaternion");
  CHECK(error_line(head + "rest_rotations 2\n").find("4: rest rotation count") == 0);
  CHECK(error_line(head + "rest_rotations 0\nlabels 1\nplan biped 0.5\nfacing 0 0 1 1 0 0 toes\n"
                          "label 0 wing center 0 0 0 -1\ncut_bones 0\nend\n") ==
        "8: unknown joint label 'wing'");
  CHECK(error_line(head + "rest_rotations 0\nlabels 1\nplan biped 1.5\n") ==
        "6: confidence must lie between 0 and 1");
}

// The joint labelled `label` on `side`.
int labelled(const ConformedSkeleton& conformed, JointLabel label, BodySide side) {
  for (std::size_t j = 0; j < conformed.labels.labels.size(); ++j)
    if (conformed.labels.labels[j] == label && conformed.labels.sides[j] == side) return int(j);
  FAIL("no such joint");
  return -1;
}

glm::dvec3 along_axis(BoneAxis along) {
  return along == BoneAxis::kY ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
}

// The joint's frame points its bone axis at `child`.
bool points_at(const Skeleton& s, int joint, int child, BoneAxis along) {
  const glm::dvec3 bone =
      glm::normalize(s.joints[std::size_t(child)].position - s.joints[std::size_t(joint)].position);
  return glm::dot(s.rest_rotations[std::size_t(joint)] * along_axis(along), bone) > 1.0 - 1e-9;
}

// Turning `joint` 90 degrees about its hinge carries `child` forward, as far as a turn about
// that joint can (check_hands_move_forward's measure).
void check_turn_carries_forward(const Skeleton& s, int joint, int child, BoneAxis along,
                                const glm::dvec3& forward) {
  CAPTURE(s.joints[std::size_t(joint)].name);
  const glm::dvec3 p = s.joints[std::size_t(joint)].position;
  const glm::dvec3 moved = turned_about_hinge(s, joint, child, along) - p;
  const glm::dvec3 bone = glm::normalize(s.joints[std::size_t(child)].position - p);
  const double reach = glm::length(forward - glm::dot(forward, bone) * bone);
  REQUIRE(reach > 0.3);
  CHECK(glm::dot(glm::normalize(moved), forward) > 0.99 * reach);
}

bool same_frame(const glm::dquat& a, const glm::dquat& b) {
  return std::abs(glm::dot(a, b)) > 1.0 - 1e-12;
}

// The edited skeleton has a frame per joint, every joint whose frame pointed at a child
// before the edit still points at one, and the frames of joints the edit did not touch are
// the same.
void check_frames_carried(const Skeleton& before, const SkeletonEdit& edit, BoneAxis along,
                          const std::vector<int>& touched) {
  const Skeleton& after = edit.skeleton;
  REQUIRE(after.rest_rotations.size() == after.joints.size());
  for (std::size_t old = 0; old < before.joints.size(); ++old) {
    const int j = edit.new_index[old];
    if (j < 0) continue;
    CAPTURE(after.joints[std::size_t(j)].name);
    bool pointed = false, points = false;
    for (std::size_t c = 0; c < before.joints.size(); ++c)
      if (before.joints[c].parent == int(old))
        pointed |= points_at(before, int(old), int(c), along);
    for (std::size_t c = 0; c < after.joints.size(); ++c)
      if (after.joints[c].parent == j) points |= points_at(after, j, int(c), along);
    const bool has_children = std::any_of(after.joints.begin(), after.joints.end(),
                                          [&](const Joint& joint) { return joint.parent == j; });
    if (pointed && has_children) CHECK(points);
    if (std::find(touched.begin(), touched.end(), int(old)) == touched.end())
      CHECK(same_frame(after.rest_rotations[std::size_t(j)], before.rest_rotations[old]));
  }
}

void check_edits_keep_the_roll(const ConformedSkeleton& conformed, RigTemplate id) {
  const Skeleton& s = conformed.skeleton;
  const BoneAxis along = rig_template_table(id).along;
  const glm::dvec3 forward = glm::normalize(conformed.labels.forward);
  const int fore = labelled(conformed, JointLabel::kForearm, BodySide::kLeft);
  const int hand = labelled(conformed, JointLabel::kHand, BodySide::kLeft);
  const int upper = s.joints[std::size_t(fore)].parent;
  REQUIRE(s.joints[std::size_t(hand)].parent == fore);
  REQUIRE(points_at(s, fore, hand, along));

  SUBCASE("a split bone's new joint takes its bone's frame and roll") {
    SkeletonEdit edit;
    REQUIRE(split_bone(s, hand, edit).empty());
    check_frames_carried(s, edit, along, {});
    const Skeleton& e = edit.skeleton;
    const int middle = edit.focus, new_hand = edit.new_index[std::size_t(hand)];
    CHECK(e.joints[std::size_t(new_hand)].parent == middle);
    CHECK(same_frame(e.rest_rotations[std::size_t(middle)], s.rest_rotations[std::size_t(fore)]));
    check_turn_carries_forward(e, edit.new_index[std::size_t(fore)], middle, along, forward);
    check_turn_carries_forward(e, middle, new_hand, along, forward);
  }
  SUBCASE("deleting the elbow points the upper arm at the hand, its hinge still the elbow's") {
    SkeletonEdit edit;
    REQUIRE(delete_joint(s, fore, edit).empty());
    check_frames_carried(s, edit, along, {upper});
    const Skeleton& e = edit.skeleton;
    const int new_upper = edit.new_index[std::size_t(upper)];
    const int new_hand = edit.new_index[std::size_t(hand)];
    CHECK(points_at(e, new_upper, new_hand, along));
    check_turn_carries_forward(e, new_upper, new_hand, along, forward);
  }
  SUBCASE("a hand moved up turns the forearm after it, about the forward axis, roll kept") {
    SkeletonEdit edit;
    const glm::dvec3 up_a_bit = s.joints[std::size_t(hand)].position +
                                0.4 *
                                    glm::length(s.joints[std::size_t(hand)].position -
                                                s.joints[std::size_t(fore)].position) *
                                    glm::normalize(glm::cross(forward, conformed.labels.left));
    REQUIRE(move_joint(s, hand, up_a_bit, edit).empty());
    check_frames_carried(s, edit, along, {fore, hand});
    const Skeleton& e = edit.skeleton;
    CHECK(points_at(e, fore, hand, along));
    CHECK_FALSE(
        same_frame(e.rest_rotations[std::size_t(fore)], s.rest_rotations[std::size_t(fore)]));
    check_turn_carries_forward(e, fore, hand, along, forward);
  }
  SUBCASE("a joint hung elsewhere keeps its frame; a leaf that gains it points at it") {
    // The left hand's chain onto the right hand's end: the left forearm is left a leaf.
    int leaf = -1;
    for (std::size_t j = 0; j < s.joints.size(); ++j)
      if (conformed.labels.sides[j] == BodySide::kRight &&
          std::none_of(s.joints.begin(), s.joints.end(),
                       [&](const Joint& joint) { return joint.parent == int(j); }))
        leaf = int(j);
    REQUIRE(leaf >= 0);
    SkeletonEdit edit;
    REQUIRE(reparent_joint(s, hand, leaf, edit).empty());
    check_frames_carried(s, edit, along, {leaf});
    const Skeleton& e = edit.skeleton;
    CHECK(
        points_at(e, edit.new_index[std::size_t(leaf)], edit.new_index[std::size_t(hand)], along));
    CHECK(same_frame(e.rest_rotations[std::size_t(edit.new_index[std::size_t(hand)])],
                     s.rest_rotations[std::size_t(hand)]));
  }
  SUBCASE("the frames travel through a .skel file after an edit") {
    SkeletonEdit edit;
    REQUIRE(split_bone(s, hand, edit).empty());
    const Skeleton read = parse_skeleton(format_skeleton(edit.skeleton), "edited.skel");
    REQUIRE(read.rest_rotations.size() == read.joints.size());
    for (std::size_t j = 0; j < read.joints.size(); ++j)
      CHECK(same_frame(read.rest_rotations[j], edit.skeleton.rest_rotations[j]));
  }
}

TEST_CASE("rest-pose edits keep a template's bone roll on the hand-made biped") {
  const HandMade biped = hand_made_biped(true);
  for (RigTemplate id : rig_templates()) {
    CAPTURE(std::string(rig_template_name(id)));
    check_edits_keep_the_roll(conform_to_template(biped.skeleton, biped.labels, id), id);
  }
}

TEST_CASE("rest-pose edits keep a template's bone roll on man.off's rig") {
  MeshWarnings warnings;
  const ImportedScene scene = read_mesh_file(test::test_mesh("man.off"), warnings);
  RigParams params;
  params.skin_weights = false;
  const Skeleton skeleton = RigJob{&scene.mesh, params}.Run().skeleton;
  const JointLabels labels =
      label_joints(skeleton, {up_vector(choose_up_axis(scene, std::nullopt).axis), false});
  for (RigTemplate id : rig_templates()) {
    CAPTURE(std::string(rig_template_name(id)));
    check_edits_keep_the_roll(conform_to_template(skeleton, labels, id), id);
  }
}

TEST_CASE("frames in no along-the-bone convention are carried over edits unturned") {
  Skeleton s;
  s.joints = {{"a", -1, {0, 0, 0}, 0.1}, {"b", 0, {0, 1, 0}, 0.1}, {"c", 1, {1, 1, 0}, 0.1}};
  // Each frame a turn that points none of X, Y, Z along its bone.
  s.rest_rotations = {glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3))),
                      glm::angleAxis(1.1, glm::normalize(glm::dvec3(-2, 1, 0.5))),
                      glm::angleAxis(0.7, glm::dvec3(0, 0, 1))};
  SkeletonEdit edit;
  REQUIRE(move_joint(s, 2, {1, 2, 0}, edit).empty());
  REQUIRE(edit.skeleton.rest_rotations.size() == 3);
  for (std::size_t j = 0; j < 3; ++j)
    CHECK(same_frame(edit.skeleton.rest_rotations[j], s.rest_rotations[j]));
  REQUIRE(split_bone(s, 2, edit).empty());
  REQUIRE(edit.skeleton.rest_rotations.size() == 4);
  CHECK(same_frame(edit.skeleton.rest_rotations[2], s.rest_rotations[1]));  // its parent's
  REQUIRE(delete_joint(s, 1, edit).empty());
  CHECK(edit.skeleton.rest_rotations.size() == 2);
  // A skeleton without frames gets none.
  s.rest_rotations.clear();
  REQUIRE(split_bone(s, 2, edit).empty());
  CHECK(edit.skeleton.rest_rotations.empty());
}
}  // namespace
}  // namespace a3d
