// The skeleton library's math: the octree descriptor, its similarity, and the decision to
// reuse, average or compute (skeleton/shape_descriptor.h, skeleton/skeleton_library.h).
#include "skeleton/skeleton_library.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/shape_descriptor.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <mutex>
#include <random>

namespace a3d {
namespace {

RawMesh shared(const std::string& name) {
  MeshWarnings warnings;
  return read_raw_mesh(test::test_mesh(name), warnings);
}

// A random rotation, a translation of up to ten times the model's size and a uniform scale
// from 0.1 to 10.
glm::mat4 random_similarity(std::mt19937& rng, float size) {
  std::normal_distribution<float> normal;
  glm::quat q(normal(rng), normal(rng), normal(rng), normal(rng));
  q = glm::normalize(q);
  std::uniform_real_distribution<float> shift(-10.0f * size, 10.0f * size);
  std::uniform_real_distribution<float> log_scale(-1.0f, 1.0f);
  const float scale = std::pow(10.0f, log_scale(rng));
  return glm::translate(glm::mat4(1.0f), glm::vec3(shift(rng), shift(rng), shift(rng))) *
         glm::scale(glm::mat4(1.0f), glm::vec3(scale)) * glm::mat4_cast(q);
}

float size_of(const RawMesh& mesh) {
  return compute_bounding_box(mesh.positions).diagonal();
}

RigParams quick_rig() {
  RigParams params;
  params.resolution = 128;  // the default; at 96 the pipeline itself leaves a fingertip on the skin
  params.skin_weights = false;
  // The copies here are turned at random with no up axis to stand on, so the labels that find
  // the hands for the fingers stage cannot; the library is measured on the body's skeleton.
  params.fingers = FingerMode::kOff;
  return params;
}

LibraryEntry entry_for(const RawMesh& mesh, const std::string& name, std::int64_t id) {
  LibraryEntry entry;
  entry.id = id;
  entry.name = name;
  entry.descriptor = compute_shape_descriptor(mesh);
  const RigJob job{&mesh, quick_rig()};
  entry.skeleton = normalize_skeleton(job.Run().skeleton, entry.descriptor);
  return entry;
}

// A variant the way a studio makes them: stretched by 2-5% along random world axes and every
// vertex nudged by up to 0.1% of the size.
glm::mat4 small_stretch(std::mt19937& rng) {
  std::uniform_real_distribution<float> stretch(1.02f, 1.05f);
  return glm::scale(glm::mat4(1.0f), glm::vec3(stretch(rng), stretch(rng), stretch(rng)));
}

RawMesh jittered(RawMesh mesh, std::mt19937& rng) {
  const float size = size_of(mesh);
  std::uniform_real_distribution<float> nudge(-1e-3f * size, 1e-3f * size);
  for (auto& p : mesh.positions) p += glm::vec3(nudge(rng), nudge(rng), nudge(rng));
  return mesh;
}

Skeleton mapped(Skeleton skeleton, const glm::mat4& transform) {
  for (Joint& joint : skeleton.joints)
    joint.position = glm::dvec3(transform * glm::vec4(glm::vec3(joint.position), 1.0f));
  return skeleton;
}

// `count` copies of the cow, each stretched a little and jittered, as library entries named
// "cow variant V" with ids from `first_id`, each with the cow's skeleton placed in it.
std::vector<LibraryEntry> cow_variants(const RawMesh& cow, const Skeleton& cow_skeleton,
                                       std::mt19937& rng, int count, std::int64_t first_id) {
  std::vector<LibraryEntry> entries;
  for (int v = 0; v < count; ++v) {
    const glm::mat4 stretch = small_stretch(rng);
    const RawMesh variant = jittered(test::transformed(cow, stretch), rng);
    LibraryEntry entry;
    entry.id = first_id + v;
    entry.name = "cow variant " + std::to_string(v);
    entry.descriptor = compute_shape_descriptor(variant);
    entry.skeleton = normalize_skeleton(mapped(cow_skeleton, stretch), entry.descriptor);
    entries.push_back(entry);
  }
  return entries;
}

double largest_joint_distance(const Skeleton& a, const Skeleton& b) {
  REQUIRE(a.joints.size() == b.joints.size());
  double worst = 0.0;
  for (std::size_t j = 0; j < a.joints.size(); ++j)
    worst = std::max(worst, glm::distance(a.joints[j].position, b.joints[j].position));
  return worst;
}

}  // namespace

TEST_CASE("a model matches any rotated, moved and scaled copy of itself at 1") {
  for (const std::string name : {"elephant.off", "cow.off", "man.off", "hand.off"}) {
    const RawMesh mesh = shared(name);
    const ShapeDescriptor original = compute_shape_descriptor(mesh);
    for (unsigned seed : {1u, 2u, 3u, 4u}) {
      std::mt19937 rng(seed);
      const RawMesh copy = test::transformed(mesh, random_similarity(rng, size_of(mesh)));
      const DescriptorMatch m = descriptor_similarity(compute_shape_descriptor(copy), original);
      CAPTURE(name);
      CAPTURE(seed);
      CHECK(m.similarity == doctest::Approx(1.0).epsilon(1e-9));
      CHECK(m.similarity <= 1.0);
    }
  }
}

TEST_CASE("the descriptor survives its binary form") {
  const ShapeDescriptor d = compute_shape_descriptor(shared("cow.off"));
  const ShapeDescriptor back = decode_descriptor(encode_descriptor(d));
  CHECK(back.box_size == d.box_size);
  CHECK(descriptor_similarity(back, d).similarity == doctest::Approx(1.0).epsilon(1e-12));
  std::vector<std::uint8_t> bytes = encode_descriptor(d);
  bytes.resize(bytes.size() / 2);
  CHECK_THROWS_WITH(decode_descriptor(bytes), "the shape descriptor is cut short");
  CHECK(test::thrown_kind([&] { decode_descriptor(bytes); }) == ErrorKind::kBadInput);
  CHECK(test::thrown_kind([] { decode_descriptor({'n', 'o', 'p', 'e'}); }) == ErrorKind::kBadInput);
}

TEST_CASE("elephant, cow and man are not confused") {
  const std::vector<std::string> names{"elephant.off", "cow.off", "man.off"};
  std::vector<ShapeDescriptor> stored;
  for (const auto& name : names) stored.push_back(compute_shape_descriptor(shared(name)));
  const LibraryParams params;
  std::mt19937 rng(7);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const RawMesh mesh = shared(names[i]);
    const ShapeDescriptor query =
        compute_shape_descriptor(test::transformed(mesh, random_similarity(rng, size_of(mesh))));
    const DescriptorMatcher matcher(query);
    for (std::size_t j = 0; j < names.size(); ++j) {
      const double s = matcher.match(stored[j]).similarity;
      MESSAGE(names[i] << " vs " << names[j] << ": " << s);
      if (i == j) {
        CHECK(s >= params.reuse_threshold);
      } else {
        CHECK(s < params.reuse_threshold);
        CHECK(s < params.average_threshold);
      }
    }
  }
}

TEST_CASE("a transformed copy reuses the stored skeleton, where the pipeline would put it") {
  for (const std::string name : {"elephant.off", "man.off"}) {
    const RawMesh mesh = shared(name);
    const std::vector<LibraryEntry> entries{entry_for(shared("cow.off"), "cow", 1),
                                            entry_for(mesh, name, 2)};
    std::mt19937 rng(11);
    const RawMesh copy = test::transformed(mesh, random_similarity(rng, size_of(mesh)));
    const LibraryPlan plan = plan_from_library(compute_shape_descriptor(copy), entries, {}, &copy);
    CAPTURE(name);
    CAPTURE(plan.reason);
    REQUIRE(plan.action == LibraryAction::kReuse);
    CHECK(plan.ranked[0].entry == 1);
    CHECK(plan.outside_joints.empty());
    const Skeleton direct = RigJob{&copy, quick_rig()}.Run().skeleton;
    const double worst = largest_joint_distance(plan.skeleton, direct);
    MESSAGE(name << ": reused vs computed, largest joint distance " << worst / size_of(copy) * 100.0
                 << "% of the diagonal");
    CHECK(worst <= 0.02 * size_of(copy));
    CHECK(skeleton_structure(plan.skeleton) == skeleton_structure(direct));
  }
}

TEST_CASE("close variants with one joint tree are averaged, weighted by similarity") {
  const RawMesh cow = shared("cow.off");
  const Skeleton cow_skeleton = RigJob{&cow, quick_rig()}.Run().skeleton;
  std::vector<LibraryEntry> entries{entry_for(shared("elephant.off"), "elephant", 1)};
  std::mt19937 rng(5);
  for (LibraryEntry& entry : cow_variants(cow, cow_skeleton, rng, 3, 2)) entries.push_back(entry);
  const LibraryPlan plan = plan_from_library(compute_shape_descriptor(cow), entries, {}, &cow);
  for (const auto& m : plan.ranked) MESSAGE(entries[m.entry].name << ": " << m.similarity);
  REQUIRE(plan.action == LibraryAction::kAverage);
  CHECK(plan.used.size() == 3);
  CHECK(plan.ranked.back().entry == 0);  // the elephant last
  // The stretches average out: the result sits near the cow's own skeleton.
  CHECK(largest_joint_distance(plan.skeleton, cow_skeleton) <= 0.03 * size_of(cow));
}

TEST_CASE("an average is made of the average_count most similar matches only") {
  const RawMesh cow = shared("cow.off");
  const Skeleton cow_skeleton = RigJob{&cow, quick_rig()}.Run().skeleton;
  std::mt19937 rng(11);
  const std::vector<LibraryEntry> entries = cow_variants(cow, cow_skeleton, rng, 4, 1);
  const ShapeDescriptor query = compute_shape_descriptor(cow);
  const LibraryPlan all = plan_from_library(query, entries, {}, &cow);
  REQUIRE(all.action == LibraryAction::kAverage);
  REQUIRE(all.used.size() == 4);
  LibraryParams two;
  two.average_count = 2;
  const LibraryPlan plan = plan_from_library(query, entries, two, &cow);
  REQUIRE(plan.action == LibraryAction::kAverage);
  CHECK(plan.used == std::vector<std::size_t>{0, 1});
  CHECK(plan.reason.find("2 close matches") != std::string::npos);
  // The similarity-weighted mean of the two best placed skeletons, and not of all four.
  Skeleton expected =
      place_skeleton(entries[plan.ranked[0].entry].skeleton, query, plan.ranked[0].flip);
  const Skeleton second =
      place_skeleton(entries[plan.ranked[1].entry].skeleton, query, plan.ranked[1].flip);
  const double a = plan.ranked[0].similarity, b = plan.ranked[1].similarity;
  for (std::size_t j = 0; j < expected.joints.size(); ++j)
    expected.joints[j].position =
        (a * expected.joints[j].position + b * second.joints[j].position) / (a + b);
  CHECK(largest_joint_distance(plan.skeleton, expected) <= 1e-9 * size_of(cow));
  CHECK(largest_joint_distance(plan.skeleton, all.skeleton) > 0.0);

  LibraryParams none;
  none.average_count = 0;
  CHECK_FALSE(none.Validate().empty());
  CHECK(test::thrown_kind([&] { plan_from_library(query, entries, none); }) ==
        ErrorKind::kBadInput);
}

TEST_CASE("a placed skeleton with a joint outside the new mesh is refused") {
  const RawMesh mesh = shared("elephant.off");
  LibraryEntry entry = entry_for(mesh, "elephant", 1);
  // A corner of the unit box is empty for any body that is not a box.
  entry.skeleton.joints.back().position = glm::dvec3(0.0, 0.0, 0.0);
  const std::string moved = entry.skeleton.joints.back().name;
  const LibraryPlan plan = plan_from_library(compute_shape_descriptor(mesh), {entry}, {}, &mesh);
  CHECK(plan.action == LibraryAction::kCompute);
  CHECK(plan.ranked[0].similarity >= LibraryParams{}.reuse_threshold);
  CHECK(plan.outside_joints == std::vector<std::string>{moved});
  CHECK(plan.reason.find(moved) != std::string::npos);

  // The job then rigs from scratch.
  const std::vector<LibraryEntry> entries{entry};
  LibraryRigJob job{&mesh, &entries, {}, quick_rig()};
  const LibraryRigResult result = job.Run();
  CHECK(result.computed);
  CHECK(result.skeleton.joints.size() > 5);
}

TEST_CASE("a reused skeleton gets skin weights like a computed one") {
  const RawMesh mesh = shared("cow.off");
  const std::vector<LibraryEntry> entries{entry_for(mesh, "cow", 1)};
  std::mt19937 rng(3);
  const RawMesh copy = test::transformed(mesh, random_similarity(rng, size_of(mesh)));
  RigParams rig = quick_rig();
  rig.skin_weights = true;
  const LibraryRigJob job{&copy, &entries, {}, rig};
  CHECK(job.Validate().empty());
  std::vector<float> seen;
  Progress progress;
  std::mutex seen_mutex;  // the weights report from their worker threads too
  progress.on_update = [&](float f) {
    const std::lock_guard lock(seen_mutex);
    seen.push_back(f);
  };
  const LibraryRigResult result = job.Run(progress);
  CHECK_FALSE(result.computed);
  CHECK(result.plan.action == LibraryAction::kReuse);
  CHECK(check_skin_weights(result.weights, result.skeleton, copy.positions.size()).empty());
  REQUIRE_FALSE(seen.empty());
  CHECK(seen.back() == 1.0f);

  std::atomic<bool> cancel{true};
  progress.cancel_requested = &cancel;
  CHECK_THROWS_AS(job.Run(progress), Cancelled);
  LibraryParams bad;
  bad.average_threshold = 1.5;
  CHECK_FALSE(LibraryRigJob{&copy, &entries, bad, rig}.Validate().empty());
}

TEST_CASE("an empty library or a stranger computes") {
  const RawMesh mesh = shared("man.off");
  CHECK(plan_from_library(compute_shape_descriptor(mesh), {}, {}).action ==
        LibraryAction::kCompute);
  const std::vector<LibraryEntry> entries{entry_for(shared("cow.off"), "cow", 1)};
  const LibraryPlan plan = plan_from_library(compute_shape_descriptor(mesh), entries, {}, &mesh);
  CHECK(plan.action == LibraryAction::kCompute);
  CHECK(plan.reason.find("no model in the library is similar enough") != std::string::npos);
}

}  // namespace a3d
