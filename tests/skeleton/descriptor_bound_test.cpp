// The descriptor summary and its bound on the similarity (skeleton/descriptor_bound.h): the
// bytes survive and refuse damage, and the bound is never below the similarity, on the CGAL
// meshes, assimp's test models and random perturbations of both.
#include "skeleton/descriptor_bound.h"
#include "engine/mesh_io.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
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

void set_bit(std::vector<std::uint64_t>& bits, std::size_t i) {
  bits[i >> 6] |= std::uint64_t(1) << (i & 63);
}

bool get_bit(const std::vector<std::uint64_t>& bits, std::size_t i) {
  return (bits[i >> 6] >> (i & 63)) & 1;
}

// The coarser levels OR-ed up from the finest, as compute_shape_descriptor makes them.
void coarsen(ShapeDescriptor& d) {
  for (int l = kDescriptorDepth - 2; l >= 0; --l) {
    const DescriptorLevel& fine = d.levels[std::size_t(l + 1)];
    DescriptorLevel& coarse = d.levels[std::size_t(l)];
    std::fill(coarse.core.begin(), coarse.core.end(), 0);
    std::fill(coarse.reach.begin(), coarse.reach.end(), 0);
    const int n = fine.cells, m = coarse.cells;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const std::size_t i = (std::size_t(z) * n + y) * n + x;
          const std::size_t j = (std::size_t(z / 2) * m + y / 2) * m + x / 2;
          if (get_bit(fine.core, i)) set_bit(coarse.core, j);
          if (get_bit(fine.reach, i)) set_bit(coarse.reach, j);
        }
  }
}

// A copy whose finest cells moved: each core cell dropped or shifted by one cell with
// probability `rate`, reach kept where it still covers core and grown where it no longer
// does; the box stretched by up to 10%.
ShapeDescriptor perturbed(const ShapeDescriptor& d, double rate, std::mt19937& rng) {
  ShapeDescriptor out = d;
  DescriptorLevel& finest = out.levels.back();
  const int n = finest.cells;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> step(-1, 1);
  std::fill(finest.core.begin(), finest.core.end(), 0);
  std::fill(finest.reach.begin(), finest.reach.end(), 0);
  const DescriptorLevel& before = d.levels.back();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (std::size_t(z) * n + y) * n + x;
        if (get_bit(before.reach, i) && unit(rng) > rate) set_bit(finest.reach, i);
        if (!get_bit(before.core, i)) continue;
        glm::ivec3 c(x, y, z);
        if (unit(rng) < rate) {
          if (unit(rng) < 0.3) continue;
          c = glm::clamp(c + glm::ivec3(step(rng), step(rng), step(rng)), 0, n - 1);
        }
        const std::size_t j = (std::size_t(c.z) * n + c.y) * n + c.x;
        set_bit(finest.core, j);
        set_bit(finest.reach, j);
      }
  coarsen(out);
  std::uniform_real_distribution<double> stretch(0.9, 1.1);
  out.box_size *= glm::dvec3(stretch(rng), stretch(rng), stretch(rng));
  return out;
}

// A descriptor of random cells: blobs of core cells of random density, reach a little more.
ShapeDescriptor random_descriptor(std::mt19937& rng) {
  ShapeDescriptor d = compute_shape_descriptor(test::make_box(glm::vec3(0.0f), glm::vec3(1.0f)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DescriptorLevel& finest = d.levels.back();
  const int n = finest.cells;
  std::fill(finest.core.begin(), finest.core.end(), 0);
  std::fill(finest.reach.begin(), finest.reach.end(), 0);
  const double density = 0.002 + 0.2 * unit(rng) * unit(rng);
  const glm::dvec3 centre(unit(rng) * n, unit(rng) * n, unit(rng) * n);
  const double radius = (0.2 + unit(rng)) * n;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (std::size_t(z) * n + y) * n + x;
        const double near = glm::distance(glm::dvec3(x, y, z), centre) < radius ? 1.0 : 0.1;
        const double r = unit(rng);
        if (r < density * near) set_bit(finest.core, i);
        if (r < 1.3 * density * near) set_bit(finest.reach, i);
      }
  set_bit(finest.core, 0);
  set_bit(finest.reach, 0);
  coarsen(d);
  d.box_size = glm::dvec3(0.1 + unit(rng), 0.1 + unit(rng), 0.1 + unit(rng));
  return d;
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

// Checks the bound against the similarity for every query and stored pair; returns the
// largest gap seen (bound minus similarity).
double check_bound(const std::vector<ShapeDescriptor>& queries,
                   const std::vector<ShapeDescriptor>& stored) {
  std::vector<DescriptorSummary> summaries;
  for (const auto& d : stored) summaries.push_back(summarize_descriptor(d));
  double widest = 0.0;
  int failures = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const DescriptorMatcher matcher(queries[q]);
    const DescriptorBound bound(queries[q]);
    for (std::size_t s = 0; s < stored.size(); ++s) {
      const double similarity = matcher.match(stored[s]).similarity;
      const double upper = bound.upper_bound(summaries[s]);
      if (upper < similarity && ++failures <= 5) {
        CAPTURE(q);
        CAPTURE(s);
        CHECK(upper >= similarity);
      }
      widest = std::max(widest, upper - similarity);
    }
  }
  CHECK(failures == 0);
  return widest;
}

}  // namespace

TEST_CASE("a summary survives its bytes and is small") {
  for (const Named& n : real_descriptors()) {
    CAPTURE(n.name);
    const DescriptorSummary summary = summarize_descriptor(n.descriptor);
    const std::vector<std::uint8_t> bytes = encode_descriptor_summary(summary);
    CHECK(bytes.size() == 244);
    CHECK(decode_descriptor_summary(bytes) == summary);
    // The stored descriptor's own summary is the one made before storing.
    CHECK(summarize_descriptor(decode_descriptor(encode_descriptor(n.descriptor))) == summary);
    CHECK(summary.core_count.back() > 0);
    CHECK(summary.core_count.back() <= summary.reach_count.back());
  }
  const DescriptorSummary a = summarize_descriptor(real_descriptors()[0].descriptor);
  const DescriptorSummary b = summarize_descriptor(real_descriptors()[1].descriptor);
  CHECK_FALSE(a == b);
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
  CHECK(refusal(bytes) == "the descriptor summary has version 9 (this build reads version 1)");
  bytes = good;
  bytes[8] = 6;
  CHECK(refusal(bytes) == "the descriptor summary is of an octree 6 levels deep, not 5");
  bytes = good;
  bytes[12] = 2;
  CHECK(refusal(bytes) == "the descriptor summary keeps 2 coarse levels, not 3");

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
  CHECK_THROWS_AS(summarize_descriptor(short_one), std::invalid_argument);
}

TEST_CASE("the bound is never below the similarity on every pair of real meshes") {
  std::vector<ShapeDescriptor> all;
  for (const Named& n : real_descriptors()) all.push_back(n.descriptor);
  const double widest = check_bound(all, all);
  MESSAGE("widest gap between bound and similarity: " << widest);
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
    for (double rate : {0.01, 0.1, 0.4}) copies.push_back(perturbed(n.descriptor, rate, rng));
  }
  // Mesh-level copies of the smaller CGAL meshes: moved, turned, stretched, nudged.
  for (const std::string name : {"cow.off", "man.off", "hand.off", "femur.off", "eight.off"}) {
    const RawMesh mesh = read(test::test_mesh(name));
    for (float nudge : {0.0f, 0.002f, 0.02f})
      copies.push_back(compute_shape_descriptor(
          jittered(test::transformed(mesh, random_similarity(rng)), nudge, rng)));
  }
  MESSAGE("originals against copies: widest gap " << check_bound(originals, copies));
  MESSAGE("copies against originals: widest gap " << check_bound(copies, originals));
  MESSAGE("copies against copies: widest gap " << check_bound(copies, copies));
}

TEST_CASE("the bound holds on random descriptors, sparse to dense") {
  std::mt19937 rng(31);
  std::vector<ShapeDescriptor> random;
  for (int i = 0; i < 120; ++i) random.push_back(random_descriptor(rng));
  MESSAGE("random descriptors: widest gap " << check_bound(random, random));
  std::vector<ShapeDescriptor> real;
  for (const Named& n : real_descriptors()) real.push_back(n.descriptor);
  check_bound(random, real);
  check_bound(real, random);
}

}  // namespace a3d
