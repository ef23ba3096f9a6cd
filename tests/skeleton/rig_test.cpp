// The whole pipeline on made-up shapes with known answers and on the shared real meshes.
#include "skeleton/rig.h"

#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "engine/up_axis.h"
#include "skeleton/skeleton_io.h"
#include "tests/skeleton/cancel_in_range.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

namespace a3d {
namespace {

RigResult rig(const RawMesh& mesh, RigParams params = {}) {
  return RigJob{&mesh, params}.Run();
}

RawMesh shared(const std::string& name) {
  MeshWarnings warnings;
  return read_raw_mesh(test::test_mesh(name), warnings);
}

double diagonal(const RawMesh& mesh) {
  return compute_bounding_box(mesh.positions).diagonal();
}

// Largest distance from a joint of `a` to the nearest joint of `b`, both ways.
double joint_hausdorff(const Skeleton& a, const Skeleton& b) {
  auto one_way = [](const Skeleton& from, const Skeleton& to) {
    double worst = 0.0;
    for (const Joint& j : from.joints) {
      double best = 1e300;
      for (const Joint& k : to.joints) best = std::min(best, glm::distance(j.position, k.position));
      worst = std::max(worst, best);
    }
    return worst;
  };
  return std::max(one_way(a, b), one_way(b, a));
}

}  // namespace

TEST_CASE("a straight cylinder rigs to one chain: two ends, no junction, on the axis") {
  const RawMesh cylinder = test::make_cylinder({0, 0, 0}, {0, 10, 0}, 1.0f);
  const Skeleton skeleton = rig(cylinder).skeleton;
  CHECK(count_end_joints(skeleton) == 2);
  CHECK(count_junction_joints(skeleton) == 0);
  CHECK(skeleton.cut_bones.empty());
  CHECK(skeleton.bone_count() == int(skeleton.joints.size()) - 1);
  for (const Joint& joint : skeleton.joints)
    CHECK(std::hypot(joint.position.x, joint.position.z) < 0.15);
}

TEST_CASE("a three-armed star rigs to one junction and three ends") {
  const Skeleton skeleton = rig(test::make_three_armed_star(6.0f, 0.6f)).skeleton;
  CHECK(count_junction_joints(skeleton) == 1);
  CHECK(count_end_joints(skeleton) == 3);
  CHECK(glm::length(skeleton.joints[0].position) < 0.6);  // the root is the junction at the centre
}

TEST_CASE("a torus rigs to one loop, cut once to make the hierarchy a tree") {
  const Skeleton skeleton = rig(test::make_torus(4.0f, 1.0f)).skeleton;
  CHECK(skeleton.cut_bones.size() == 1);
  CHECK(count_end_joints(skeleton) == 0);
  for (const Joint& joint : skeleton.joints) {
    CHECK(std::hypot(joint.position.x, joint.position.y) == doctest::Approx(4.0).epsilon(0.08));
  }
}

TEST_CASE("an L-bent tube gets a joint at the bend") {
  const RawMesh tube = test::make_bent_tube(8.0f, 0.8f);
  const Skeleton skeleton = rig(tube).skeleton;
  CHECK(count_end_joints(skeleton) == 2);
  double nearest_to_corner = 1e9;
  for (const Joint& joint : skeleton.joints)
    nearest_to_corner = std::min(nearest_to_corner, glm::length(joint.position));
  CHECK(nearest_to_corner < 1.2);
}

TEST_CASE("every shared mesh rigs with every joint inside the mesh and bones through the body") {
  for (const std::string name :
       {"elephant.off", "cow.off", "dino.off", "homer.off", "man.off", "armadillo.off", "hand.off",
        "femur.off", "knot.off", "eight.off", "elephant-with-holes.off"}) {
    CAPTURE(name);
    const RawMesh mesh = shared(name);
    const Skeleton skeleton = rig(mesh).skeleton;
    CHECK(skeleton.joints.size() >= 2);
    CHECK(skeleton.joints.size() <= 60);
    for (const Joint& joint : skeleton.joints) {
      CAPTURE(joint.name);
      CHECK(is_inside(mesh, joint.position));
    }
    // Bones: points along them stay inside, away from the skin.
    int samples = 0, inside = 0;
    for (int j = 0; j < int(skeleton.joints.size()); ++j) {
      if (skeleton.joints[j].parent < 0) continue;
      const glm::dvec3 a = skeleton.joints[j].position,
                       b = skeleton.joints[skeleton.joints[j].parent].position;
      for (const double t : {0.25, 0.5, 0.75}) {
        ++samples;
        inside += is_inside(mesh, a + t * (b - a)) ? 1 : 0;
      }
    }
    CHECK(inside >= 0.95 * samples);
  }
}

TEST_CASE("characters get one end joint per limb tip and 15 to 45 joints") {
  SUBCASE("elephant: four feet, trunk and tail, and at most its ears and tusks besides") {
    const RawMesh mesh = shared("elephant.off");
    const Skeleton skeleton = rig(mesh).skeleton;
    CHECK(skeleton.joints.size() >= 15);
    CHECK(skeleton.joints.size() <= 45);
    CHECK(count_end_joints(skeleton) >= 6);
    // Its short, wide feet can end in two or three tips (heel and toes) a few radii apart.
    CHECK(count_end_joints(skeleton) <= 12);
    // The feet: end joints near the floor, one per leg.
    const BoundingBox box = compute_bounding_box(mesh.positions);
    int feet = 0;
    for (int j = 0; j < int(skeleton.joints.size()); ++j) {
      const bool tip = skeleton.child_counts()[std::size_t(j)] == 0;
      if (tip && skeleton.joints[j].position.y < box.min.y + 0.25 * box.size().y) ++feet;
    }
    CHECK(feet >= 3);
  }
  SUBCASE("man: head, hands and feet; five fingertips on the right hand") {
    const RawMesh mesh = shared("man.off");
    const Skeleton skeleton = rig(mesh).skeleton;
    CHECK(skeleton.joints.size() >= 15);
    CHECK(skeleton.joints.size() <= 45);
    // The scan's right hand has its fingers apart (the fingers stage gives it five chains, one
    // tip each, in place of the hand's one); its left hand is closed.
    CHECK(count_end_joints(skeleton) == 9);
    RigParams no_fingers;
    no_fingers.fingers = FingerMode::kOff;
    CHECK(count_end_joints(rig(mesh, no_fingers).skeleton) == 5);
  }
}

TEST_CASE("rigging a rotated, moved and scaled mesh gives the same skeleton, moved with it") {
  std::mt19937 random(20121212);
  std::uniform_real_distribution<float> angle(-3.14159f, 3.14159f);
  for (const std::string name : {"elephant.off", "man.off", "dino.off"}) {
    CAPTURE(name);
    const RawMesh mesh = shared(name);
    // The hands the fingers stage refines are found by the labels, which stand the skeleton on
    // the up axis: the turned copy is told its turned up axis, as a file would state it.
    RigParams params;
    params.up = up_vector(guess_up_axis(mesh).axis);
    const Skeleton original = rig(mesh, params).skeleton;
    for (int trial = 0; trial < 2; ++trial) {
      glm::mat4 motion = glm::translate(glm::mat4(1.0f), glm::vec3(3.0f, -1.5f, 7.0f));
      motion = glm::rotate(motion, angle(random),
                           glm::normalize(glm::vec3(angle(random), angle(random), angle(random))));
      motion = glm::scale(motion, glm::vec3(trial == 0 ? 3.7f : 0.21f));
      RigParams turned = params;
      turned.up = glm::normalize(glm::dvec3(glm::mat3(motion) * glm::vec3(params.up)));
      const Skeleton moved = rig(test::transformed(mesh, motion), turned).skeleton;
      CHECK(moved.joints.size() == original.joints.size());
      Skeleton mapped_back = moved;
      const glm::dmat4 inverse = glm::inverse(glm::dmat4(motion));
      for (Joint& joint : mapped_back.joints)
        joint.position = glm::dvec3(inverse * glm::dvec4(joint.position, 1.0));
      CHECK(joint_hausdorff(mapped_back, original) <= 0.02 * diagonal(mesh));
    }
  }
}

TEST_CASE("the same mesh gives the same skeleton, byte for byte") {
  const RawMesh mesh = shared("dino.off");
  CHECK(format_skeleton(rig(mesh).skeleton) == format_skeleton(rig(mesh).skeleton));
}

TEST_CASE("a cancel is honoured by the stage it arrives in, before the next stage reports") {
  const RawMesh mesh = shared("man.off");
  for (int stage = 0; stage < kRigStageCount; ++stage) {
    CAPTURE(rig_stage_name(RigStage(stage)));
    const test::CancelInRange run = test::cancel_in_range(kRigStageStart[std::size_t(stage)],
                                                          kRigStageStart[std::size_t(stage) + 1],
                                                          [&](const Progress& progress) {
                                                            RigJob{&mesh, {}}.Run(progress);
                                                          });
    CHECK(run.cancel_set);  // the stage reports as it goes, not only at its ends
    CHECK(run.threw_cancelled);
    CHECK_FALSE(run.reported_after);
  }
}

TEST_CASE("the stage a fraction of the rig's progress falls in") {
  CHECK(rig_stage_at(0.0f).stage == RigStage::kVoxelize);
  CHECK(rig_stage_at(0.0f).fraction == 0.0f);
  CHECK(rig_stage_at(kRigStageStart[2]).stage == RigStage::kThin);
  CHECK(rig_stage_at(1.0f).stage == RigStage::kWeights);
  CHECK(rig_stage_at(1.0f).fraction == 1.0f);
  const float middle = 0.5f * (kRigStageStart[3] + kRigStageStart[4]);
  CHECK(rig_stage_at(middle).stage == RigStage::kPrune);
  CHECK(rig_stage_at(middle).fraction == doctest::Approx(0.5f));
}

TEST_CASE("the rig is the same on 1, 2 and 5 threads") {
  for (const char* name : {"man.off", "armadillo.off"}) {
    CAPTURE(std::string(name));
    const RawMesh mesh = shared(name);
    RigParams params;
    params.threads = 1;
    const RigResult alone = rig(mesh, params);
    REQUIRE(alone.skeleton.bone_count() > 0);
    REQUIRE(alone.weights.vertices.size() == mesh.positions.size());
    for (const unsigned threads : {2u, 5u}) {
      CAPTURE(threads);
      params.threads = threads;
      const RigResult team = rig(mesh, params);
      CHECK(team.body.solid.inside == alone.body.solid.inside);
      CHECK(team.thinned.points == alone.thinned.points);
      REQUIRE(team.skeleton.joints.size() == alone.skeleton.joints.size());
      for (std::size_t j = 0; j < alone.skeleton.joints.size(); ++j) {
        const Joint& a = alone.skeleton.joints[j];
        const Joint& b = team.skeleton.joints[j];
        CHECK((a.name == b.name && a.parent == b.parent && a.position == b.position &&
               a.radius == b.radius));
      }
      REQUIRE(team.weights.vertices.size() == alone.weights.vertices.size());
      std::size_t differing = 0;
      for (std::size_t v = 0; v < alone.weights.vertices.size(); ++v) {
        const VertexInfluences& a = alone.weights.vertices[v];
        const VertexInfluences& b = team.weights.vertices[v];
        differing += a.joint != b.joint || a.weight != b.weight;
      }
      CHECK(differing == 0);
    }
  }
}

TEST_CASE("a flat mesh is refused with a reason instead of giving an empty skeleton") {
  RawMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}};
  CHECK_THROWS_WITH_AS(RigJob({&flat, {}}).Run(), doctest::Contains("encloses no volume"),
                       RigError);
}

TEST_CASE("each slider's range is exactly what Validate accepts, and the message names it") {
  const RawMesh mesh = test::make_box({0, 0, 0}, {1, 2, 3});
  struct Case {
    const char* name;  // in Validate's message
    RealRange range;
    std::function<void(RigParams&, double)> set;
  };
  const std::vector<Case> cases = {
      {"threshold", kThresholdRange, [](RigParams& p, double v) { p.threshold = v; }},
      {"spur length", kSpurLengthRange, [](RigParams& p, double v) { p.spur_length = v; }},
      {"minimum limb volume", kMinLimbVolumeRange,
       [](RigParams& p, double v) { p.min_limb_volume = v; }},
      {"weight falloff", kWeightFalloffRange,
       [](RigParams& p, double v) { p.weights.falloff = v; }},
      {"weight smoothing",
       RealRange{double(kWeightSmoothingRange.min), double(kWeightSmoothingRange.max)},
       [](RigParams& p, double v) { p.weights.smoothing = int(std::lround(v)); }},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const double step = c.range.max == 100.0 ? 1.0 : 1e-3;
    for (const double inside : {c.range.min, c.range.max, 0.5 * (c.range.min + c.range.max)}) {
      RigParams params;
      c.set(params, inside);
      CHECK(RigJob{&mesh, params}.Validate().empty());
    }
    for (const double outside : {c.range.min - step, c.range.max + step}) {
      RigParams params;
      c.set(params, outside);
      const std::string problem = RigJob{&mesh, params}.Validate();
      CHECK(problem.find(c.name) != std::string::npos);
    }
  }
  CHECK(range_text(kThresholdRange) == "0.05 to 0.95");
  CHECK(range_text(kWeightSmoothingRange) == "0 to 100");
}

TEST_CASE("Validate names what is wrong with the inputs") {
  const RawMesh mesh = test::make_box({0, 0, 0}, {1, 2, 3});
  CHECK(RigJob{&mesh, {}}.Validate().empty());
  CHECK(RigJob{nullptr, {}}.Validate().find("no mesh") != std::string::npos);
  RigParams params;
  params.resolution = 4;
  CHECK(RigJob{&mesh, params}.Validate().find("resolution") != std::string::npos);
  params = {};
  params.threshold = 1.5;
  CHECK(RigJob{&mesh, params}.Validate().find("threshold") != std::string::npos);
  params = {};
  params.threads = kMaxRigThreads + 1;
  CHECK(RigJob{&mesh, params}.Validate().find("threads") != std::string::npos);
  params.threads = kMaxRigThreads;
  CHECK(RigJob{&mesh, params}.Validate().empty());
  const RawMesh empty;
  CHECK(RigJob{&empty, {}}.Validate().find("no faces") != std::string::npos);
  CHECK_THROWS_WITH(RigJob({&empty, {}}).Run(), doctest::Contains("no faces"));
  CHECK(test::thrown_kind([&] { RigJob({&empty, {}}).Run(); }) == ErrorKind::kBadInput);
}

}  // namespace a3d
