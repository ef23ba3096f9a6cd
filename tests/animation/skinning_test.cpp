// Poses and skinning: the rest pose is exact, a bent leg moves only its own side, dual
// quaternions keep volume where linear blending loses it.
#include "animation/skinning.h"
#include "animation/pose.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skin_weights.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace a3d {
namespace {

// The capsule of the published peer figure: radius 0.5, length 4, two bones meeting at the
// middle, with weights from our own interior geodesics.
struct CapsuleRig {
  RawMesh mesh = test::make_capsule(0.5f, 4.0f, 48, 0.04f);
  Skeleton skeleton;
  SkinWeights weights;
  CapsuleRig() {
    skeleton.joints = {
        {"root", -1, {-2, 0, 0}, 0.5}, {"elbow", 0, {0, 0, 0}, 0.5}, {"tip", 1, {2, 0, 0}, 0.5}};
    const VoxelGrid grid = make_voxel_grid(mesh, compute_shape_frame(mesh), 96);
    const SolidVoxels solid = voxelize_solid(mesh, grid, {});
    weights = compute_skin_weights(mesh, skeleton, grid, solid.inside, SkinWeightsParams{});
  }
  double volume_ratio(const Pose& pose, SkinningMethod method) const {
    const auto posed = skin_positions(mesh.positions, weights,
                                      compute_skinning_transforms(skeleton, pose), method);
    return enclosed_volume(posed, mesh.triangles) / enclosed_volume(mesh.positions, mesh.triangles);
  }
};

TEST_CASE("the rest pose gives back the mesh exactly, with both methods") {
  MeshWarnings warnings;
  const RawMesh man = read_raw_mesh(test::test_mesh("man.off"), warnings);
  const RigResult rig = RigJob{&man, RigParams{}}.Run();
  const auto transforms = compute_skinning_transforms(rig.skeleton, Pose::rest(rig.skeleton));
  for (const glm::dmat4& t : transforms) CHECK(t == glm::dmat4(1.0));
  for (SkinningMethod method : {SkinningMethod::kLinear, SkinningMethod::kDualQuaternion}) {
    CAPTURE(skinning_method_name(method));
    CHECK(skin_positions(man.positions, rig.weights, transforms, method) == man.positions);
  }
}

TEST_CASE("posed joints follow their parents") {
  Skeleton chain;
  chain.joints = {
      {"root", -1, {0, 0, 0}, 0.1}, {"knee", 0, {0, -1, 0}, 0.1}, {"foot", 1, {0, -2, 0}, 0.1}};
  Pose pose = Pose::rest(chain);
  pose.local[0].rotation = rotation_from_euler_degrees({0, 0, 90});   // the whole leg swings
  pose.local[1].rotation = rotation_from_euler_degrees({0, 0, -90});  // and the knee bends back
  const auto joints = posed_joint_positions(chain, pose);
  CHECK(glm::length(joints[0] - glm::dvec3(0, 0, 0)) < 1e-12);
  CHECK(glm::length(joints[1] - glm::dvec3(1, 0, 0)) < 1e-12);
  CHECK(glm::length(joints[2] - glm::dvec3(1, -1, 0)) < 1e-12);
  // Euler order X, then Y, then Z.
  const glm::dvec3 v =
      rotation_from_euler_degrees({90, 0, 90}) * glm::dvec3(0, 1, 0);  // X: y -> z; Z: z stays
  CHECK(glm::length(v - glm::dvec3(0, 0, 1)) < 1e-12);
}

// The leaf joints lowest along `up`, lowest first: the feet of a standing character.
std::vector<int> lowest_tips(const Skeleton& skeleton, int up) {
  const auto children = skeleton.child_counts();
  std::vector<int> tips;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (children[j] == 0) tips.push_back(int(j));
  std::sort(tips.begin(), tips.end(), [&](int a, int b) {
    return skeleton.joints[std::size_t(a)].position[up] <
           skeleton.joints[std::size_t(b)].position[up];
  });
  return tips;
}

void check_bending_one_leg_leaves_the_others(const char* name, int up, int legs) {
  CAPTURE(std::string(name));
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(test::test_mesh(name), warnings);
  // At 128 voxels along their length both bodies keep their legs apart in the grid, which is
  // what the weights' paths need (the elephant's automatic grid, 105, lets its front feet touch
  // and share about a percent of their weight: docs/algorithm.md, "The grid").
  RigParams params;
  params.resolution = 128;
  const RigResult rig = RigJob{&mesh, params}.Run();
  const Skeleton& skeleton = rig.skeleton;
  const std::vector<int> feet = lowest_tips(skeleton, up);
  REQUIRE(int(feet.size()) >= legs);
  // The bent leg: from its foot up to the first joint of its chain (the child of the
  // junction it hangs from), turned by 60 degrees: that moves the leg below it and nothing else.
  const int bent_foot = feet[0];
  const auto children = skeleton.child_counts();
  int knee = skeleton.joints[std::size_t(bent_foot)].parent;
  REQUIRE(knee >= 0);
  while (skeleton.joints[std::size_t(knee)].parent >= 0 &&
         children[std::size_t(skeleton.joints[std::size_t(knee)].parent)] == 1)
    knee = skeleton.joints[std::size_t(knee)].parent;
  auto below_knee = [&](int joint) {
    for (; joint >= 0; joint = skeleton.joints[std::size_t(joint)].parent)
      if (joint == knee) return true;
    return false;
  };
  Pose pose = Pose::rest(skeleton);
  pose.local[std::size_t(knee)].rotation = rotation_from_euler_degrees({60, 0, 0});
  const auto posed =
      skin_positions(mesh.positions, rig.weights, compute_skinning_transforms(skeleton, pose),
                     SkinningMethod::kLinear);
  const double diagonal = compute_bounding_box(mesh.positions).diagonal();
  auto near = [&](std::size_t v, int joint) {
    return glm::length(glm::dvec3(mesh.positions[v]) -
                       skeleton.joints[std::size_t(joint)].position) < 0.05 * diagonal;
  };
  double moved_bent = 0.0;
  int checked_others = 0;
  // A wide foot can end in two tips (heel and toes): the other feet are the low tips away from
  // the bent one.
  auto other_foot = [&](int tip) {
    return !below_knee(tip) &&
           glm::distance(skeleton.joints[std::size_t(tip)].position,
                         skeleton.joints[std::size_t(bent_foot)].position) > 0.15 * diagonal;
  };
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const double moved = glm::length(glm::dvec3(posed[v]) - glm::dvec3(mesh.positions[v]));
    if (near(v, bent_foot)) moved_bent = std::max(moved_bent, moved);
    for (int leg = 1; leg < legs; ++leg)
      if (other_foot(feet[std::size_t(leg)]) && near(v, feet[std::size_t(leg)])) {
        ++checked_others;
        CHECK(moved == 0.0);
      }
  }
  CHECK(checked_others > 10);
  CHECK(moved_bent > 0.02 * diagonal);
}

TEST_CASE("bending a leg moves that leg and leaves the others where they were") {
  check_bending_one_leg_leaves_the_others("man.off", 2, 2);       // z up, two feet
  check_bending_one_leg_leaves_the_others("elephant.off", 1, 4);  // y up, four feet
}

TEST_CASE("a capsule bent 90 degrees at its middle joint keeps its volume") {
  const CapsuleRig capsule;
  CHECK(enclosed_volume(capsule.mesh.positions, capsule.mesh.triangles) ==
        doctest::Approx(3.14159265 * 0.25 * 4.0 + 4.0 / 3.0 * 3.14159265 * 0.125).epsilon(0.02));
  Pose bend = Pose::rest(capsule.skeleton);
  bend.local[1].rotation = rotation_from_euler_degrees({0, 0, 90});
  const double linear = capsule.volume_ratio(bend, SkinningMethod::kLinear);
  const double dual = capsule.volume_ratio(bend, SkinningMethod::kDualQuaternion);
  MESSAGE("capsule bent 90 degrees, deformed / rest volume: linear blend "
          << linear << ", dual quaternion " << dual);
  // The open peer publishes 0.911 for linear blending and requires 0.9.
  CHECK(linear > 0.911);
  CHECK(dual > 0.911);
  CHECK(dual < 1.05);
}

TEST_CASE("dual quaternions keep a twisted capsule's volume better than linear blending") {
  const CapsuleRig capsule;
  Pose twist = Pose::rest(capsule.skeleton);
  twist.local[1].rotation = rotation_from_euler_degrees({150, 0, 0});  // about the bone
  const double linear = capsule.volume_ratio(twist, SkinningMethod::kLinear);
  const double dual = capsule.volume_ratio(twist, SkinningMethod::kDualQuaternion);
  MESSAGE("capsule twisted 150 degrees: linear blend " << linear << ", dual quaternion " << dual);
  CHECK(dual > linear + 0.02);
  CHECK(std::abs(dual - 1.0) < 0.03);
}

TEST_CASE("scale about a joint is blended too, and a rigid pose keeps every edge length") {
  const CapsuleRig capsule;
  Pose rigid = Pose::rest(capsule.skeleton);
  rigid.local[0].rotation = rotation_from_euler_degrees({10, 20, 30});
  rigid.local[0].translation = {1, 2, 3};
  const auto transforms = compute_skinning_transforms(capsule.skeleton, rigid);
  for (SkinningMethod method : {SkinningMethod::kLinear, SkinningMethod::kDualQuaternion}) {
    const auto posed = skin_positions(capsule.mesh.positions, capsule.weights, transforms, method);
    for (const auto& t : capsule.mesh.triangles) {
      const float rest = glm::length(capsule.mesh.positions[std::size_t(t[0])] -
                                     capsule.mesh.positions[std::size_t(t[1])]);
      const float now = glm::length(posed[std::size_t(t[0])] - posed[std::size_t(t[1])]);
      REQUIRE(std::abs(now - rest) < 1e-4f);
    }
  }
  Pose grow = Pose::rest(capsule.skeleton);
  grow.local[0].scale = glm::dvec3(2.0);
  for (SkinningMethod method : {SkinningMethod::kLinear, SkinningMethod::kDualQuaternion})
    CHECK(capsule.volume_ratio(grow, method) == doctest::Approx(8.0).epsilon(1e-4));
}

}  // namespace
}  // namespace a3d
