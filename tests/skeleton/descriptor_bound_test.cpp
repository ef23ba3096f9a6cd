// The descriptor summary and its bound on the similarity (skeleton/descriptor_bound.h): the
// bytes survive and refuse damage, and the bound is never below the similarity, on the CGAL
// meshes, assimp's test models and random perturbations of both. And the pruned ranking
// (plan_from_library_pruned) decides as plan_from_library over every entry does.
#include "skeleton/descriptor_bound.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_library.h"
#include "tests/descriptor_variants.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <random>

namespace a3d {
namespace {

const std::vector<std::string>& cgal_meshes() {
  static const std::vector<std::string> names{
      "armadillo.off", "camel.off", "cow.off",  "dino.off",  "eight.off", "elephant-with-holes.off",
      "elephant.off",  "femur.off", "hand.off", "homer.off", "knot.off",  "man.off"};
  return names;
}

// Characters, animals, props and boxes in the scene formats; the Wusons are one model in five
// formats, so near-equal pairs are among them.
const std::vector<std::string>& assimp_models() {
  static const std::vector<std::string> names{
      "X/BCN_Epileptic.X",     "X/Testwuson.X",    "FBX/animation_with_skeleton.fbx",
      "Collada/human.zae",     "SMD/WusonSMD.smd", "MS3D/Wuson.ms3d",
      "FBX/spider.fbx",        "OBJ/spider.obj",   "OBJ/WusonOBJ.obj",
      "STL/Wuson.stl",         "PLY/Wuson.ply",    "OBJ/box.obj",
      "STL/sphereWithHole.stl"};
  return names;
}

RawMesh read(const std::filesystem::path& file) {
  MeshWarnings warnings;
  return read_raw_mesh(file, warnings);
}

struct Named {
  std::string name;
  ShapeDescriptor descriptor;
};

// Every test mesh's descriptor, computed once for the whole file.
const std::vector<Named>& real_descriptors() {
  static const std::vector<Named> all = [] {
    std::vector<Named> out;
    for (const auto& name : cgal_meshes())
      out.push_back({name, compute_shape_descriptor(read(test::test_mesh(name)))});
    for (const auto& name : assimp_models())
      out.push_back({name, compute_shape_descriptor(read(test::assimp_model(name)))});
    return out;
  }();
  return all;
}

glm::mat4 random_similarity(std::mt19937& rng) {
  std::normal_distribution<float> normal;
  const glm::quat q = glm::normalize(glm::quat(normal(rng), normal(rng), normal(rng), normal(rng)));
  std::uniform_real_distribution<float> stretch(0.9f, 1.1f), shift(-3.0f, 3.0f);
  return glm::translate(glm::mat4(1.0f), glm::vec3(shift(rng), shift(rng), shift(rng))) *
         glm::mat4_cast(q) *
         glm::scale(glm::mat4(1.0f), glm::vec3(stretch(rng), stretch(rng), stretch(rng)));
}

RawMesh jittered(RawMesh mesh, float amount, std::mt19937& rng) {
  const float size = compute_bounding_box(mesh.positions).diagonal();
  std::uniform_real_distribution<float> nudge(-amount * size, amount * size);
  for (auto& p : mesh.positions) p += glm::vec3(nudge(rng), nudge(rng), nudge(rng));
  return mesh;
}

struct Gaps {
  double widest = 0.0;  // bound minus similarity, levels 1 to 4 compared exactly
  // The mean gap per level compared exactly, over the pairs of different models.
  std::array<double, kWholeSummaryLevels> mean{};
};

// Checks the bound against the similarity for every query and stored pair, with every level
// compared exactly and with cuts below, near and above the similarity.
Gaps check_bound(const std::vector<ShapeDescriptor>& queries,
                 const std::vector<ShapeDescriptor>& stored) {
  std::vector<DescriptorSummary> summaries, first_tiers;
  for (const auto& d : stored) {
    summaries.push_back(summarize_descriptor(d));
    first_tiers.push_back(first_tier_summary(summaries.back()));
  }
  Gaps gaps;
  std::size_t different = 0;
  int failures = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const DescriptorMatcher matcher(queries[q]);
    const DescriptorBound bound(queries[q]);
    for (std::size_t s = 0; s < stored.size(); ++s) {
      const DescriptorMatch match = matcher.match(stored[s]);
      const double similarity = match.similarity;
      const bool apart = similarity < 0.99;
      // The match that skips the flips bounded below the best gives the same answer.
      for (double cut : {-1.0, similarity}) {
        const DescriptorMatch skipping =
            matcher.match(stored[s], bound.flip_bounds(summaries[s], kWholeSummaryLevels, cut));
        CHECK(skipping.similarity == similarity);
        CHECK(skipping.flip == match.flip);
      }
      different += apart;
      for (int through = 1; through <= kWholeSummaryLevels; ++through)
        for (double cut : {-1.0, similarity - 0.05, similarity + 0.01, 0.9}) {
          const double upper = bound.upper_bound(summaries[s], through, cut);
          // The first tier bounds alike as far as it reaches.
          if (through <= kFirstTierLevels)
            CHECK(bound.upper_bound(first_tiers[s], through, cut) == upper);
          if (upper < similarity && ++failures <= 5) {
            CAPTURE(q);
            CAPTURE(s);
            CAPTURE(through);
            CAPTURE(cut);
            CHECK(upper >= similarity);
          }
          if (cut != -1.0) continue;
          // Every level compared exactly: the similarity itself, in another order of sums.
          if (through == kWholeSummaryLevels)
            CHECK(upper <= similarity + 2 * kBoundRoundingMargin + 1e-12);
          if (through == kSummaryBitLevels) gaps.widest = std::max(gaps.widest, upper - similarity);
          if (apart) gaps.mean[std::size_t(through - 1)] += upper - similarity;
        }
    }
  }
  CHECK(failures == 0);
  for (double& mean : gaps.mean) mean /= double(std::max<std::size_t>(different, 1));
  return gaps;
}

}  // namespace

TEST_CASE("a summary survives its bytes and is small") {
  for (const Named& n : real_descriptors()) {
    CAPTURE(n.name);
    const DescriptorSummary summary = summarize_descriptor(n.descriptor);
    CHECK(summary.coarse.size() == std::size_t(kWholeSummaryLevels));
    const std::vector<std::uint8_t> bytes = encode_descriptor_summary(summary);
    // Levels 1 to 4 in 1268 bytes, the finest two bytes under each reach cell of level 4: well
    // under the descriptor's 9.4 kB.
    CHECK(bytes.size() == 1268 + 2 * std::size_t(summary.reach_count[3]));
    CHECK(bytes.size() < encode_descriptor(n.descriptor).size() / 2);
    CHECK(decode_descriptor_summary(bytes) == summary);
    CHECK(summarizes(summary, n.descriptor));
    // The stored descriptor's own summary is the one made before storing.
    CHECK(summarize_descriptor(decode_descriptor(encode_descriptor(n.descriptor))) == summary);
    CHECK(summary.core_count.back() > 0);
    CHECK(summary.core_count.back() <= summary.reach_count.back());
    // The finest level is the descriptor's, bit for bit.
    CHECK(summary.coarse.back().core == n.descriptor.levels.back().core);
    CHECK(summary.coarse.back().reach == n.descriptor.levels.back().reach);
    // Levels 1 to 4 (what format 2 kept whole) are a summary too, in 1268 bytes.
    DescriptorSummary four = summary;
    four.coarse.resize(kSummaryBitLevels);
    CHECK(encode_descriptor_summary(four).size() == 1268);
    CHECK(decode_descriptor_summary(encode_descriptor_summary(four)) == four);
    CHECK(summarizes(four, n.descriptor));
    CHECK(test::thrown_kind([&] {
            DescriptorBound(n.descriptor).upper_bound(four, kWholeSummaryLevels);
          }) == ErrorKind::kBadInput);
    // The first tier: levels 1 to 3 in 244 bytes, a summary of the same descriptor.
    const DescriptorSummary first = first_tier_summary(summary);
    CHECK(first.coarse.size() == std::size_t(kFirstTierLevels));
    const std::vector<std::uint8_t> first_bytes = encode_descriptor_summary(first);
    CHECK(first_bytes.size() == 244);
    CHECK(decode_descriptor_summary(first_bytes) == first);
    CHECK(summarizes(first, n.descriptor));
    CHECK_FALSE(first == summary);
    CHECK(first_tier_summary(first) == first);
    CHECK(test::thrown_kind([&] {
            DescriptorBound(n.descriptor).upper_bound(first, kSummaryBitLevels);
          }) == ErrorKind::kBadInput);
  }
  const DescriptorSummary a = summarize_descriptor(real_descriptors()[0].descriptor);
  const DescriptorSummary b = summarize_descriptor(real_descriptors()[1].descriptor);
  CHECK_FALSE(a == b);
  CHECK_FALSE(summarizes(a, real_descriptors()[1].descriptor));
  ShapeDescriptor one_more = real_descriptors()[0].descriptor;
  one_more.levels.back().reach[0] ^= 1;  // a finest-level change shows in the counts alone
  CHECK_FALSE(summarizes(a, one_more));
  CHECK_FALSE(summarizes(first_tier_summary(a), one_more));
  // A finest cell moved, the counts the same: only the whole summary sees it.
  ShapeDescriptor moved = real_descriptors()[0].descriptor;
  std::vector<std::uint64_t>& finest_core = moved.levels.back().core;
  std::size_t set = 0, clear = 0;
  while (!((finest_core[set >> 6] >> (set & 63)) & 1)) ++set;
  while (((finest_core[clear >> 6] >> (clear & 63)) & 1) ||
         !((moved.levels.back().reach[clear >> 6] >> (clear & 63)) & 1))
    ++clear;
  finest_core[set >> 6] ^= std::uint64_t(1) << (set & 63);
  finest_core[clear >> 6] ^= std::uint64_t(1) << (clear & 63);
  CHECK(summarizes(first_tier_summary(a), moved));
  CHECK_FALSE(summarizes(a, moved));
}

TEST_CASE("damaged summary bytes are refused, saying what is wrong") {
  const DescriptorSummary summary = summarize_descriptor(real_descriptors()[2].descriptor);
  const std::vector<std::uint8_t> good = encode_descriptor_summary(summary);
  auto refusal = [](const std::vector<std::uint8_t>& bytes) -> std::string {
    try {
      decode_descriptor_summary(bytes);
    } catch (const DescriptorSummaryError& e) {
      CHECK(e.kind() == ErrorKind::kBadInput);
      return e.what();
    }
    return "accepted";
  };
  CHECK(refusal({}) == "not an Animate3D descriptor summary");
  CHECK(refusal(encode_descriptor(real_descriptors()[2].descriptor)) ==
        "not an Animate3D descriptor summary");
  std::vector<std::uint8_t> bytes = good;
  bytes.resize(100);
  CHECK(refusal(bytes) == "the descriptor summary is cut short");
  bytes = good;
  bytes.push_back(0);
  CHECK(refusal(bytes) == "the descriptor summary has trailing bytes");
  bytes = good;
  bytes[4] = 9;
  CHECK(refusal(bytes) == "the descriptor summary has version 9 (this build reads version 3)");
  bytes = good;
  bytes[8] = 6;
  CHECK(refusal(bytes) == "the descriptor summary is of an octree 6 levels deep, not 5");
  bytes = good;
  bytes[12] = 2;
  CHECK(refusal(bytes) == "the descriptor summary keeps 2 levels of bits, not 3, 4 or 5");
  for (std::uint8_t fewer : {3, 4}) {  // a first tier's or format 2's levels on whole bytes
    bytes = good;
    bytes[12] = fewer;
    CHECK(refusal(bytes) == "the descriptor summary has trailing bytes");
  }
  // Level 4's reach bits say how many finest bytes follow: two fewer or more are refused.
  bytes = good;
  bytes.erase(bytes.end() - 6, bytes.end() - 4);
  CHECK(refusal(bytes) == "the descriptor summary is cut short");
  bytes = good;
  bytes.insert(bytes.end() - 4, {0, 0});
  CHECK(refusal(bytes) == "the descriptor summary has trailing bytes");

  // Any one byte changed is caught, never read as another summary.
  std::mt19937 rng(23);
  for (std::size_t i = 0; i < good.size(); ++i) {
    bytes = good;
    bytes[i] ^= std::uint8_t(1 + rng() % 255);
    CAPTURE(i);
    CHECK(refusal(bytes) != "accepted");
  }

  // A well-formed blob no descriptor can give: counts or bits that contradict each other.
  DescriptorSummary wrong = summary;
  wrong.core_count[2] += 1;
  wrong.reach_count[2] += 1;
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary has bits that disagree with its counts at level 3");
  wrong = summary;
  wrong.core_count[4] = wrong.reach_count[4] + 1;
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary counts more core cells than reach cells at level 5");
  wrong = summary;
  wrong.reach_count[4] = 40000;
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary counts more cells than there are at level 5");
  wrong = summary;
  wrong.core_count[3] = 8 * wrong.core_count[2] + 1;
  wrong.reach_count[3] = std::max(wrong.reach_count[3], wrong.core_count[3]);
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary has counts that do not follow from the level above at level 4");
  // A cell at level 3 under an empty cell of level 2 (every model leaves some corner empty).
  wrong = summary;
  int empty = -1;
  for (int j = 0; j < 64 && empty < 0; ++j)
    if (!((wrong.coarse[1].reach[0] >> j) & 1)) empty = j;
  REQUIRE(empty >= 0);
  const int x = empty % 4, y = empty / 4 % 4, z = empty / 16;
  const std::size_t child = (std::size_t(2 * z) * 8 + 2 * y) * 8 + 2 * x;
  wrong.coarse[2].core[child >> 6] |= std::uint64_t(1) << (child & 63);
  wrong.coarse[2].reach[child >> 6] |= std::uint64_t(1) << (child & 63);
  wrong.core_count[2] += 1;
  wrong.reach_count[2] += 1;
  wrong.core_count[3] += 1;  // the finer counts follow, so only the bits are wrong
  wrong.reach_count[3] += 1;
  wrong.core_count[4] += 1;
  wrong.reach_count[4] += 1;
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary has bits that do not OR up to the level above at level 3");
  // A finest cell gone, its counts kept.
  wrong = summary;
  for (std::size_t i = 0;; ++i)
    if (((wrong.coarse[4].core[i >> 6] >> (i & 63)) & 1)) {
      wrong.coarse[4].core[i >> 6] ^= std::uint64_t(1) << (i & 63);
      wrong.coarse[4].reach[i >> 6] ^= std::uint64_t(1) << (i & 63);
      break;
    }
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary has bits that disagree with its counts at level 5");
  wrong = summary;
  wrong.box_size.y = -1.0;
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary has a box side that is not a positive number");
  wrong = summary;
  wrong.coarse[0].core[0] |= std::uint64_t(1) << 9;
  CHECK(refusal(encode_descriptor_summary(wrong)) ==
        "the descriptor summary has bits beyond the last cell at level 1");

  ShapeDescriptor short_one = real_descriptors()[2].descriptor;
  short_one.levels.pop_back();
  CHECK(test::thrown_kind([&] { summarize_descriptor(short_one); }) == ErrorKind::kBadInput);
}

TEST_CASE("the bound is never below the similarity on every pair of real meshes") {
  std::vector<ShapeDescriptor> all;
  for (const Named& n : real_descriptors()) all.push_back(n.descriptor);
  const Gaps gaps = check_bound(all, all);
  MESSAGE(all.size() << " meshes: the bound above the similarity by " << gaps.widest
                     << " at most; on average, over pairs of different meshes, by " << gaps.mean[3]
                     << " from levels 1-4 compared exactly, " << gaps.mean[2] << " from 1-3, "
                     << gaps.mean[1] << " from 1-2, " << gaps.mean[0] << " from level 1");
  // A model against itself: the bound is 1, as the similarity.
  for (const ShapeDescriptor& d : all) {
    const double self = descriptor_similarity_bound(d, summarize_descriptor(d));
    CHECK(self >= 1.0);
    CHECK(self <= 1.0 + 2 * kBoundRoundingMargin);
  }
}

TEST_CASE("the bound holds on perturbed, moved and stretched copies") {
  std::mt19937 rng(2023);
  std::vector<ShapeDescriptor> originals, copies;
  for (const Named& n : real_descriptors()) {
    originals.push_back(n.descriptor);
    for (double rate : {0.01, 0.1, 0.4})
      copies.push_back(test::perturbed_descriptor(n.descriptor, rate, rng));
  }
  // Mesh-level copies of the smaller CGAL meshes: moved, turned, stretched, nudged.
  for (const std::string name : {"cow.off", "man.off", "hand.off", "femur.off", "eight.off"}) {
    const RawMesh mesh = read(test::test_mesh(name));
    for (float nudge : {0.0f, 0.002f, 0.02f})
      copies.push_back(compute_shape_descriptor(
          jittered(test::transformed(mesh, random_similarity(rng)), nudge, rng)));
  }
  MESSAGE(copies.size() << " copies of " << originals.size() << " meshes");
  MESSAGE("originals against copies: widest gap " << check_bound(originals, copies).widest);
  MESSAGE("copies against originals: widest gap " << check_bound(copies, originals).widest);
  MESSAGE("copies against copies: widest gap " << check_bound(copies, copies).widest);
}

TEST_CASE("the bound holds on random descriptors, sparse to dense") {
  std::mt19937 rng(31);
  std::vector<ShapeDescriptor> random;
  for (int i = 0; i < 120; ++i) random.push_back(test::random_descriptor(rng));
  MESSAGE("random descriptors: widest gap " << check_bound(random, random).widest);
  std::vector<ShapeDescriptor> real;
  for (const Named& n : real_descriptors()) real.push_back(n.descriptor);
  check_bound(random, real);
  check_bound(real, random);
}

namespace {

RigParams quick_rig() {
  RigParams params;
  params.skin_weights = false;
  params.fingers = FingerMode::kOff;  // the copies are turned with no up axis to find hands by
  return params;
}

// A library the way a studio grows one: a few bodies, each in many variants (turned, moved,
// stretched, nudged, and cells moved in their descriptors), every variant with its body's
// skeleton, a few exact duplicates so that ties occur, and strangers of other shapes.
struct TestLibrary {
  std::vector<LibraryEntry> entries;
  std::vector<SummaryEntry> summaries;
  std::vector<SummaryEntry> first_tiers;  // what a store reads of every model
  std::vector<RawMesh> bodies;
  std::vector<Skeleton> skeletons;  // per body, in its coordinates
};

const TestLibrary& test_library() {
  static const TestLibrary library = [] {
    TestLibrary out;
    std::mt19937 rng(99);
    for (const std::string name : {"cow.off", "man.off"}) {
      out.bodies.push_back(read(test::test_mesh(name)));
      out.skeletons.push_back(RigJob{&out.bodies.back(), quick_rig()}.Run().skeleton);
    }
    std::int64_t id = 100;
    auto add = [&](const std::string& name, const ShapeDescriptor& d, const Skeleton& unit) {
      LibraryEntry entry;
      entry.id = id;
      id += 7;
      entry.name = name;
      entry.descriptor = d;
      entry.skeleton = unit;
      out.summaries.push_back({entry.id, summarize_descriptor(d)});
      out.first_tiers.push_back({entry.id, first_tier_summary(out.summaries.back().summary)});
      out.entries.push_back(std::move(entry));
    };
    for (std::size_t b = 0; b < out.bodies.size(); ++b) {
      const ShapeDescriptor own = compute_shape_descriptor(out.bodies[b]);
      const Skeleton unit = normalize_skeleton(out.skeletons[b], own);
      add("body " + std::to_string(b), own, unit);
      for (int v = 0; v < 6; ++v) {
        const RawMesh copy = jittered(test::transformed(out.bodies[b], random_similarity(rng)),
                                      0.001f * float(v), rng);
        const ShapeDescriptor d = compute_shape_descriptor(copy);
        for (int p = 0; p < 20; ++p) {
          const ShapeDescriptor moved = test::perturbed_descriptor(d, 0.01 * (p % 10), rng);
          add("body " + std::to_string(b) + " variant " + std::to_string(v) + "." +
                  std::to_string(p),
              moved, unit);
          if (p % 9 == 0) add("duplicate of the last", moved, unit);
        }
      }
    }
    // Strangers: the other test shapes, with the first body's skeleton (never used: no match).
    for (const Named& n : real_descriptors())
      if (n.name != "cow.off" && n.name != "man.off" && n.name != "hand.off" &&
          n.name.find("Wuson") == std::string::npos)
        add(n.name, n.descriptor, out.entries[0].skeleton);
    return out;
  }();
  return library;
}

FetchLibraryEntries fetch_from(const std::vector<LibraryEntry>& entries, std::size_t* fetched) {
  return [&entries, fetched](const std::vector<std::int64_t>& ids) {
    std::vector<LibraryEntry> out;
    for (std::int64_t id : ids)
      for (const LibraryEntry& e : entries)
        if (e.id == id) out.push_back(e);
    std::reverse(out.begin(), out.end());  // any order
    *fetched += out.size();
    return out;
  };
}

FetchSummaries whole_from(const std::vector<SummaryEntry>& summaries, std::size_t* fetched) {
  return [&summaries, fetched](const std::vector<std::int64_t>& ids) {
    std::vector<SummaryEntry> out;
    for (std::int64_t id : ids)
      for (const SummaryEntry& s : summaries)
        if (s.id == id) out.push_back(s);
    *fetched += out.size();
    return out;
  };
}

// The pruned plan is the full plan: the same action, reason, joints and models used, and
// the full ranking's first places.
void check_same(const LibraryPlan& full, const std::vector<LibraryEntry>& all,
                const PrunedLibraryPlan& pruned, std::size_t top, const LibraryParams& params) {
  CHECK(library_action_name(pruned.plan.action) == std::string(library_action_name(full.action)));
  const bool no_match = full.ranked.empty() || full.ranked[0].similarity < params.average_threshold;
  if (top == 0 && no_match && !full.ranked.empty())
    CHECK(pruned.plan.reason ==
          "no model in the library can be similar enough (none reaches 0.8000): the pipeline "
          "computes a new skeleton");
  else
    CHECK(pruned.plan.reason == full.reason);
  CHECK(pruned.plan.used == full.used);
  CHECK(pruned.plan.outside_joints == full.outside_joints);
  REQUIRE(pruned.plan.skeleton.joints.size() == full.skeleton.joints.size());
  for (std::size_t j = 0; j < full.skeleton.joints.size(); ++j) {
    CHECK(pruned.plan.skeleton.joints[j].name == full.skeleton.joints[j].name);
    CHECK(pruned.plan.skeleton.joints[j].parent == full.skeleton.joints[j].parent);
    CHECK(pruned.plan.skeleton.joints[j].position == full.skeleton.joints[j].position);
    CHECK(pruned.plan.skeleton.joints[j].radius == full.skeleton.joints[j].radius);
  }
  // The first `top`, and where none is reused every match that may be averaged: the first
  // average_count at or above the threshold.
  const bool reused = !full.ranked.empty() && full.ranked[0].similarity >= params.reuse_threshold;
  std::size_t first = std::min(std::max<std::size_t>(top, reused ? 1 : 0), full.ranked.size());
  std::size_t may_average = 0;
  while (!reused && may_average < std::min(full.ranked.size(), params.average_count) &&
         full.ranked[may_average].similarity >= params.average_threshold)
    ++may_average;
  first = std::max(first, may_average);
  REQUIRE(pruned.exact >= first);
  REQUIRE(pruned.plan.ranked.size() >= pruned.exact);
  for (std::size_t r = 0; r < pruned.exact; ++r) {
    CAPTURE(r);
    CHECK(pruned.entries[pruned.plan.ranked[r].entry].id == all[full.ranked[r].entry].id);
    CHECK(pruned.plan.ranked[r].similarity == full.ranked[r].similarity);
    CHECK(pruned.plan.ranked[r].flip == full.ranked[r].flip);
  }
}

// How many models make the first places the decision and `top` need, from the full ranking:
// those at or above the `top`-th best, and the best where it is reused, else the first
// average_count at or above the average threshold (ties included). With every level of every
// candidate at hand, the pruned ranking fetches the entries of these and of no others.
std::size_t first_places(const LibraryPlan& full, std::size_t top, const LibraryParams& params) {
  const auto kth = [&](std::size_t n) {
    if (n == 0) return std::numeric_limits<double>::infinity();
    return full.ranked.size() < n ? -std::numeric_limits<double>::infinity()
                                  : full.ranked[n - 1].similarity;
  };
  const bool reused = !full.ranked.empty() && full.ranked[0].similarity >= params.reuse_threshold;
  const double cut = std::min(
      reused ? kth(1) : std::max(params.average_threshold, kth(params.average_count)), kth(top));
  std::size_t n = 0;
  while (n < full.ranked.size() && full.ranked[n].similarity >= cut) ++n;
  return n;
}

}  // namespace

TEST_CASE("the pruned ranking decides as the full one, fetching a few models") {
  const TestLibrary& library = test_library();
  const std::size_t size = library.entries.size();
  MESSAGE(size << " models in the library");
  std::mt19937 rng(5);
  struct Query {
    std::string what;
    RawMesh mesh;
    LibraryAction expected;
  };
  std::vector<Query> queries;
  for (std::size_t b = 0; b < library.bodies.size(); ++b) {
    queries.push_back({"body " + std::to_string(b) + " turned and moved",
                       test::transformed(library.bodies[b], random_similarity(rng)),
                       LibraryAction::kAverage});
    queries.push_back(
        {"body " + std::to_string(b) + " as stored", library.bodies[b], LibraryAction::kReuse});
  }
  queries.push_back({"a hand", read(test::test_mesh("hand.off")), LibraryAction::kCompute});
  queries.push_back({"a torus", test::make_torus(1.0f, 0.3f), LibraryAction::kCompute});
  for (const Query& query : queries) {
    CAPTURE(query.what);
    const ShapeDescriptor d = compute_shape_descriptor(query.mesh);
    const LibraryParams params;
    const LibraryPlan full = plan_from_library(d, library.entries, params, &query.mesh);
    CAPTURE(full.reason);
    // Stretched copies are never exact: a turned body averages its variants.
    if (query.expected != LibraryAction::kAverage) CHECK(full.action == query.expected);
    for (std::size_t top : {0, 1, 5, 40}) {
      for (std::size_t batch : {1, 32}) {
        CAPTURE(top);
        CAPTURE(batch);
        std::size_t fetched = 0;
        const PrunedLibraryPlan pruned =
            plan_from_library_pruned(d, library.summaries, fetch_from(library.entries, &fetched),
                                     params, {top, batch}, &query.mesh);
        check_same(full, library.entries, pruned, top, params);
        CHECK(fetched == pruned.entries.size());
        CHECK(pruned.bounds == size);
        // The whole summaries rank the near copies: only the first places are fetched.
        CHECK(fetched == first_places(full, top, params));
        // From the first tiers, with the whole summaries fetched for the models that come to
        // the top (as a store ranks), and with none (each such model's entry fetched at once).
        std::size_t tiered_fetched = 0, wholes = 0, untightened = 0;
        LibraryPruning tiers{top, batch};
        tiers.whole = whole_from(library.summaries, &wholes);
        const PrunedLibraryPlan tiered = plan_from_library_pruned(
            d, library.first_tiers, fetch_from(library.entries, &tiered_fetched), params, tiers,
            &query.mesh);
        check_same(full, library.entries, tiered, top, params);
        CHECK(wholes == tiered.whole_fetched);
        CHECK(tiered_fetched == first_places(full, top, params));
        const PrunedLibraryPlan direct = plan_from_library_pruned(
            d, library.first_tiers, fetch_from(library.entries, &untightened), params, {top, batch},
            &query.mesh);
        check_same(full, library.entries, direct, top, params);
        CHECK(direct.whole_fetched == 0);
        if (top == 1 && batch == 1)
          MESSAGE(query.what << " (" << std::string(library_action_name(full.action))
                             << "): fetched " << fetched << " of " << size << ", " << pruned.refined
                             << " bounds refined, " << pruned.fetch_calls << " fetches");
      }
    }
  }
}

TEST_CASE("the pruned ranking on thresholds that average many, and on an empty library") {
  const TestLibrary& library = test_library();
  std::mt19937 rng(8);
  const RawMesh cow =
      jittered(test::transformed(library.bodies[0], random_similarity(rng)), 0.002f, rng);
  const ShapeDescriptor d = compute_shape_descriptor(cow);
  for (double threshold : {0.3, 0.6, 0.95}) {
    LibraryParams params;
    params.average_threshold = threshold;
    params.check_inside = false;
    CAPTURE(threshold);
    const LibraryPlan full = plan_from_library(d, library.entries, params, &cow);
    std::size_t fetched = 0;
    const PrunedLibraryPlan pruned = plan_from_library_pruned(
        d, library.summaries, fetch_from(library.entries, &fetched), params, {3, 16}, &cow);
    check_same(full, library.entries, pruned, 3, params);
    CHECK(fetched == first_places(full, 3, params));
    CHECK(full.action == LibraryAction::kAverage);
    MESSAGE("threshold " << threshold << ": " << full.used.size() << " averaged, " << fetched
                         << " fetched of " << library.entries.size());
  }
  std::size_t fetched = 0;
  const std::vector<LibraryEntry> none;
  const PrunedLibraryPlan empty =
      plan_from_library_pruned(d, {}, fetch_from(none, &fetched), {}, {}, &cow);
  CHECK(empty.plan.action == LibraryAction::kCompute);
  CHECK(empty.plan.reason == plan_from_library(d, {}, {}).reason);
  CHECK(fetched == 0);
}

TEST_CASE("the pruned ranking: a model removed meanwhile, a stale summary, a wrong fetch") {
  const TestLibrary& library = test_library();
  const RawMesh& man = library.bodies[1];
  const ShapeDescriptor d = compute_shape_descriptor(man);
  const LibraryParams params;
  // The best match is gone by the time it is fetched: the plan is the one for what is left.
  std::size_t fetched = 0;
  const LibraryPlan before = plan_from_library(d, library.entries, params, &man);
  const std::int64_t gone = library.entries[before.ranked[0].entry].id;
  std::vector<LibraryEntry> left;
  for (const LibraryEntry& e : library.entries)
    if (e.id != gone) left.push_back(e);
  const PrunedLibraryPlan pruned =
      plan_from_library_pruned(d, library.summaries, fetch_from(left, &fetched), params, {}, &man);
  check_same(plan_from_library(d, left, params, &man), left, pruned, 1, params);
  // The same from the first tiers, the removed model's whole summary gone too.
  std::vector<SummaryEntry> left_summaries;
  for (const SummaryEntry& s : library.summaries)
    if (s.id != gone) left_summaries.push_back(s);
  std::size_t wholes = 0;
  LibraryPruning tiers;
  tiers.whole = whole_from(left_summaries, &wholes);
  fetched = 0;
  const PrunedLibraryPlan tiered = plan_from_library_pruned(
      d, library.first_tiers, fetch_from(left, &fetched), params, tiers, &man);
  check_same(plan_from_library(d, left, params, &man), left, tiered, 1, params);
  CHECK(wholes > 0);

  // A summary that is not its model's: refused, naming the model. A stranger given the
  // query's own summary is bounded at 1, so it is fetched first.
  std::vector<SummaryEntry> stale = library.summaries;
  stale.back().summary = summarize_descriptor(d);
  const LibraryEntry& stranger = library.entries.back();
  std::size_t ignored = 0;
  CHECK_THROWS_WITH_AS(
      plan_from_library_pruned(d, stale, fetch_from(library.entries, &ignored), params, {}, &man),
      ("the library's summary of model '" + stranger.name + "' (id " + std::to_string(stranger.id) +
       ") does not match its descriptor")
          .c_str(),
      DescriptorSummaryError);

  // A fetch that answers what was not asked is a bug in the store.
  const FetchLibraryEntries wrong = [&](const std::vector<std::int64_t>&) {
    return std::vector<LibraryEntry>{library.entries.back()};
  };
  CHECK_THROWS_AS(plan_from_library_pruned(d, library.summaries, wrong, params), Error);
}

}  // namespace a3d
