// Rest-pose edits of a control skeleton: rename, move, delete, split, reparent, and the
// weights carried over them.
#include "skeleton/skeleton_edit.h"

#include <doctest/doctest.h>

namespace a3d {
namespace {

//   root - spine - neck - head
//            \- arm - hand
Skeleton body() {
  Skeleton skeleton;
  skeleton.joints = {{"root", -1, {0, 0, 0}, 0.1},  {"spine", 0, {0, 1, 0}, 0.1},
                     {"neck", 1, {0, 2, 0}, 0.05},  {"head", 2, {0, 3, 0}, 0.08},
                     {"arm", 1, {1, 1.5, 0}, 0.04}, {"hand", 4, {2, 1.5, 0}, 0.03}};
  skeleton.cut_bones = {{3, 5}};
  return skeleton;
}

bool parents_first(const Skeleton& skeleton) {
  for (int j = 0; j < int(skeleton.joints.size()); ++j)
    if (skeleton.joints[std::size_t(j)].parent >= j) return false;
  return true;
}

std::string parent_of(const Skeleton& skeleton, const std::string& name) {
  const int parent = skeleton.joints[std::size_t(skeleton.find(name))].parent;
  return parent < 0 ? "none" : skeleton.joints[std::size_t(parent)].name;
}

}  // namespace

TEST_CASE("joint names are 1 to 64 letters, digits, underscores, dots and dashes") {
  CHECK(is_valid_joint_name("limb1_2"));
  CHECK(is_valid_joint_name("Knee.L-2"));
  CHECK(is_valid_joint_name(std::string(64, 'a')));
  CHECK_FALSE(is_valid_joint_name(""));
  CHECK_FALSE(is_valid_joint_name(std::string(65, 'a')));
  CHECK_FALSE(is_valid_joint_name("left knee"));
  CHECK_FALSE(is_valid_joint_name("knee#1"));
}

TEST_CASE("a rename must give a valid name no other joint has") {
  SkeletonEdit edit;
  CHECK(rename_joint(body(), 4, "upper_arm", edit).empty());
  CHECK(edit.skeleton.joints[4].name == "upper_arm");
  CHECK(rename_joint(body(), 4, "head", edit).find("already a joint named 'head'") !=
        std::string::npos);
  CHECK(rename_joint(body(), 4, "upper arm", edit).find("not a joint name") != std::string::npos);
  CHECK(rename_joint(body(), 4, "arm", edit).empty());  // its own name is fine
}

TEST_CASE("deleting a joint hangs its children from its parent and drops its loop bones") {
  SkeletonEdit edit;
  REQUIRE(delete_joint(body(), 1, edit).empty());
  const Skeleton& s = edit.skeleton;
  CHECK(s.joints.size() == 5);
  CHECK(s.find("spine") == -1);
  CHECK(parent_of(s, "neck") == "root");
  CHECK(parent_of(s, "arm") == "root");
  CHECK(parent_of(s, "hand") == "arm");
  CHECK(parents_first(s));
  CHECK(edit.new_index == std::vector<int>{0, -1, 1, 2, 3, 4});
  CHECK(edit.focus == 0);
  REQUIRE(s.cut_bones.size() == 1);
  CHECK(s.cut_bones[0] == std::pair<int, int>(2, 4));  // head - hand, renumbered

  REQUIRE(delete_joint(body(), 3, edit).empty());
  CHECK(edit.skeleton.cut_bones.empty());  // the loop bone ended at the head
}

TEST_CASE("splitting a bone puts a joint halfway, between the parent and the joint") {
  SkeletonEdit edit;
  REQUIRE(split_bone(body(), 5, edit).empty());
  const Skeleton& s = edit.skeleton;
  CHECK(s.joints.size() == 7);
  const int middle = s.find("hand.mid");
  REQUIRE(middle == edit.focus);
  CHECK(s.joints[std::size_t(middle)].position == glm::dvec3(1.5, 1.5, 0));
  CHECK(parent_of(s, "hand.mid") == "arm");
  CHECK(parent_of(s, "hand") == "hand.mid");
  CHECK(parents_first(s));
  CHECK(split_bone(body(), 0, edit).find("root") != std::string::npos);
  // A second split of the same joint's bone gets a name of its own.
  SkeletonEdit again;
  REQUIRE(split_bone(s, s.find("hand"), again).empty());
  CHECK(again.skeleton.find("hand.mid.1") >= 0);
}

TEST_CASE("reparenting keeps parents first and refuses cycles") {
  SkeletonEdit edit;
  // The head under the hand: the head's index must come after the hand's.
  REQUIRE(reparent_joint(body(), 3, 5, edit).empty());
  CHECK(parent_of(edit.skeleton, "head") == "hand");
  CHECK(parents_first(edit.skeleton));
  CHECK(edit.skeleton.joints[std::size_t(edit.focus)].name == "head");
  for (std::size_t old = 0; old < 6; ++old)
    CHECK(edit.skeleton.joints[std::size_t(edit.new_index[old])].name == body().joints[old].name);
  REQUIRE(edit.skeleton.cut_bones.size() == 1);
  const auto [a, b] = edit.skeleton.cut_bones[0];
  CHECK(edit.skeleton.joints[std::size_t(a)].name == "head");
  CHECK(edit.skeleton.joints[std::size_t(b)].name == "hand");

  CHECK(reparent_joint(body(), 1, 5, edit).find("cycle") != std::string::npos);
  CHECK(reparent_joint(body(), 1, 1, edit).find("own parent") != std::string::npos);
  REQUIRE(reparent_joint(body(), 4, -1, edit).empty());
  CHECK(parent_of(edit.skeleton, "arm") == "none");
}

TEST_CASE("weights follow an edit to the joints that still move something") {
  const Skeleton before = body();
  SkinWeights weights;
  VertexInfluences v;
  v.joint = {1, 4, -1, -1};  // spine and arm
  v.weight = {0.75f, 0.25f, 0, 0};
  weights.vertices = {v};
  SkeletonEdit edit;
  // Without the spine its weight passes to the root, which now starts the neck's bone.
  REQUIRE(delete_joint(before, 1, edit).empty());
  SkinWeights after = remap_skin_weights(weights, before, edit);
  CHECK(check_skin_weights(after, edit.skeleton, 1).empty());
  CHECK(after.vertices[0].joint[0] == 0);
  CHECK(after.vertices[0].weight[0] == doctest::Approx(0.75));
  CHECK(after.vertices[0].joint[1] == 3);  // the arm, renumbered
  // Deleting the hand leaves the arm with no bone: its weight goes up to the spine.
  REQUIRE(delete_joint(before, 5, edit).empty());
  after = remap_skin_weights(weights, before, edit);
  CHECK(check_skin_weights(after, edit.skeleton, 1).empty());
  CHECK(after.vertices[0].count() == 1);
  CHECK(after.vertices[0].joint[0] == 1);
  CHECK(after.vertices[0].weight[0] == doctest::Approx(1.0));
}

}  // namespace a3d
