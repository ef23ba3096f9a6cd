// Skin weights: normalised, local, present for every vertex, and their file format.
#include "skeleton/skin_weights.h"
#include "engine/mesh_io.h"
#include "engine/text_file.h"
#include "skeleton/rig.h"
#include "skeleton/weights_io.h"
#include "tests/skeleton/cancel_in_range.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>

namespace a3d {
namespace {

void check_normalised(const SkinWeights& weights, const Skeleton& skeleton, std::size_t vertices) {
  CHECK(check_skin_weights(weights, skeleton, vertices) == "");
  for (const VertexInfluences& v : weights.vertices) {
    REQUIRE(v.count() >= 1);
    REQUIRE(v.count() <= kMaxInfluences);
    double sum = 0.0;
    for (int k = 0; k < v.count(); ++k) sum += v.weight[std::size_t(k)];
    REQUIRE(std::abs(sum - 1.0) < 1e-6);
  }
}

// The figures docs/algorithm.md gives as measured ("Measured on the 12 shared meshes", skin
// weights): at most 4 influences, 2.5 to 3.9 on average; smoothness 0.0023 to 0.048; bleed 0 on
// every mesh, camel.off included (its skeleton has no bone in one front leg, whose weights once
// reached the other front leg's bones across the gap between them: 0.0177). The bounds allow a
// margin (stated at each) so that a small change in the pipeline passes, and a change the docs
// would have to follow fails.
TEST_CASE("every shared mesh gets normalised, local weights for every vertex") {
  int meshes_without_bleed = 0;
  for (const char* name :
       {"armadillo.off", "camel.off", "cow.off", "dino.off", "eight.off", "elephant-with-holes.off",
        "elephant.off", "femur.off", "hand.off", "homer.off", "knot.off", "man.off"}) {
    CAPTURE(std::string(name));
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(test::test_mesh(name), warnings);
    const RigResult rig = RigJob{&mesh, RigParams{}}.Run();
    check_normalised(rig.weights, rig.skeleton, mesh.positions.size());
    const SkinWeightsReport& report = rig.weights_report;
    MESSAGE(std::string(name) << ": " << report.avg_influences
                              << " influences on average, smoothness " << report.smoothness_energy
                              << ", bleed " << report.bleed_fraction);
    CHECK(report.max_influences <= kMaxInfluences);
    CHECK(report.unbound_vertices == 0);
    // Documented 2.5 to 3.9; 0.1 of margin either way (of at most 4).
    CHECK(report.avg_influences >= 2.4);
    CHECK(report.avg_influences <= 4.0);
    // Documented 0 everywhere; the bar for camel.off is 0.001, a tenth of it for all.
    CHECK(report.bleed_fraction < 1e-4);
    if (report.bleed_fraction == 0.0) ++meshes_without_bleed;
    // Per edge, so the coarsest mesh (eight.off, 315 vertices) changes most from edge to edge.
    // Documented 0.0023 to 0.048; a fifth of margin.
    CHECK(report.smoothness_energy >= 0.0018);
    CHECK(report.smoothness_energy <= 0.058);
  }
  // One mesh of margin: a new finger chain across a narrow gap may bring a trace back.
  CHECK(meshes_without_bleed >= 11);
}

// The two-bone tube of the tests below: make_capsule(0.2, 2, 24, 0.05) has 8 rings on each
// cap and length / spacing - 1 = 39 on the straight part, 55 rings of 24 vertices and the two
// poles: V = 1322. Its triangles are 24 per pole fan and 2 * 24 between each two of the 55
// rings: F = 48 + 54 * 48 = 2640, and as the tube is closed every edge has two triangles:
// E = 3F / 2 = 3960. The straight rings sit at x = -1 + i / 20 (i = 1..39), so ring i = 20 is
// at x = 0 and ring 19 at x = -0.05. Between two neighbouring rings there are two edges per
// segment (one along the axis, one diagonal): 48.
constexpr double kTubeEdges = 3960.0;
constexpr double kEdgesBetweenTwoRings = 48.0;

RawMesh two_bone_tube() {
  return test::make_capsule(0.2f, 2.0f, 24, 0.05f);
}

Skeleton two_bone_skeleton() {
  Skeleton skeleton;
  skeleton.joints = {
      {"root", -1, {-1, 0, 0}, 0.2}, {"mid", 0, {0, 0, 0}, 0.2}, {"tip", 1, {1, 0, 0}, 0.2}};
  return skeleton;
}

VertexInfluences only(int joint) {
  VertexInfluences v;
  v.joint[0] = joint;
  v.weight[0] = 1.0f;
  return v;
}

VertexInfluences half_and_half(int a, int b) {
  VertexInfluences v;
  v.joint = {a, b, -1, -1};
  v.weight = {0.5f, 0.5f, 0.0f, 0.0f};
  return v;
}

TEST_CASE("smoothness of weights worked out by hand on the two-bone tube") {
  const RawMesh tube = two_bone_tube();
  REQUIRE(tube.positions.size() == 1322);
  REQUIRE(tube.triangles.size() == 2640);
  SkinWeights weights;
  // One joint everywhere: no edge changes, energy 0.
  weights.vertices.assign(tube.positions.size(), only(0));
  CHECK(skin_weight_smoothness(tube, weights) == 0.0);
  // A hard cut between rings 19 and 20 (x < -0.025 on the root's bone, the rest on mid's):
  // each of the 48 edges across the cut goes from (1, 0) to (0, 1), energy 1 + 1 = 2; every
  // other edge 0. Mean: 2 * 48 / 3960.
  for (std::size_t v = 0; v < tube.positions.size(); ++v)
    weights.vertices[v] = tube.positions[v].x < -0.025f ? only(0) : only(1);
  CHECK(skin_weight_smoothness(tube, weights) ==
        doctest::Approx(2.0 * kEdgesBetweenTwoRings / kTubeEdges));
  // Ring 20 (x = 0) blended half and half: the 48 edges from ring 19 go from (1, 0) to
  // (0.5, 0.5), energy 0.25 + 0.25 = 0.5; the 48 to ring 21 from (0.5, 0.5) to (0, 1), 0.5
  // too; those around ring 20 itself 0. Mean: (48 * 0.5 + 48 * 0.5) / 3960, half the cut's.
  for (std::size_t v = 0; v < tube.positions.size(); ++v)
    if (std::abs(tube.positions[v].x) < 0.001f) weights.vertices[v] = half_and_half(1, 0);
  CHECK(skin_weight_smoothness(tube, weights) ==
        doctest::Approx(kEdgesBetweenTwoRings / kTubeEdges));
}

TEST_CASE("the tube's report gives the smoothness of its weights, within hand-worked bounds") {
  const RawMesh tube = two_bone_tube();
  const Skeleton skeleton = two_bone_skeleton();
  const VoxelGrid grid = make_voxel_grid(tube, compute_shape_frame(tube), 96);
  const SolidVoxels solid = voxelize_solid(tube, grid, {});
  SkinWeightsReport report;
  const SkinWeights weights =
      compute_skin_weights(tube, skeleton, grid, solid.inside, SkinWeightsParams{}, {}, &report);
  // skin_weight_smoothness is checked by hand above; the report must agree with it.
  CHECK(report.smoothness_energy == doctest::Approx(skin_weight_smoothness(tube, weights)));
  // Bounds by hand. Only root and mid have children, so every vertex splits its weight w0 +
  // w1 = 1 between them and an edge's energy is 2 (dw0)^2. The weights are checked below to
  // go from w0 > 0.99 (x < -0.6) to w0 < 0.01 (x > 0.6), so along each of the 24 lines of
  // axial edges and each of the 24 lines of diagonal edges w0 falls by at least 0.98 over the
  // 24 ring steps from x = -0.6 to 0.6. By Cauchy-Schwarz, 24 steps whose falls add up to at
  // least 0.98 have squares adding up to at least 0.98^2 / 24, so the 48 lines give at least
  // 48 * 2 * 0.98^2 / 24 = 4 * 0.98^2, and the mean over the 3960 edges is at least that over
  // 3960 (about 0.00097; the tube gives about 0.0014). From above: where w0 falls without
  // turning back, falls adding up to 1 have squares adding up to at most 1, so the 48 lines
  // are at most as rough as the hard cut, 2 * 48; the round edges of each ring, which this does
  // not bound, are allowed as much again: 4 * 48 / 3960.
  const double lower = 4.0 * 0.98 * 0.98 / kTubeEdges;
  const double upper = 2.0 * 2.0 * kEdgesBetweenTwoRings / kTubeEdges;
  CAPTURE(report.smoothness_energy);
  CHECK(report.smoothness_energy >= lower);
  CHECK(report.smoothness_energy <= upper);
}

TEST_CASE("a cancel is honoured by the weights phase it arrives in, before the next reports") {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(test::test_mesh("man.off"), warnings);
  RigParams params;
  params.skin_weights = false;
  const RigResult rig = RigJob{&mesh, params}.Run();
  const RawMesh& clean = rig.body.clean.mesh;
  const SolidVoxels& solid = rig.body.solid;
  for (std::size_t phase = 1; phase <= 4; ++phase) {
    CAPTURE(phase);
    const test::CancelInRange run = test::cancel_in_range(
        kSkinWeightsPhaseStart[phase - 1], kSkinWeightsPhaseStart[phase],
        [&](const Progress& progress) {
          compute_skin_weights(clean, rig.skeleton, solid.grid, solid.inside, {}, progress);
        });
    CHECK(run.cancel_set);  // the phase reports as it goes, not only at its ends
    CHECK(run.threw_cancelled);
    CHECK_FALSE(run.reported_after);
  }
}

TEST_CASE("a part with no bone in it is bound to the nearest bone and reported") {
  const RawMesh tube = test::make_capsule(0.2f, 2.0f, 24, 0.05f);
  const RawMesh pebble = test::transformed(test::make_capsule(0.1f, 0.2f, 12, 0.05f),
                                           glm::translate(glm::mat4(1.0f), {0, 0.8f, 0}));
  const RawMesh both = test::append(tube, pebble);
  Skeleton skeleton;
  skeleton.joints = {
      {"root", -1, {-1, 0, 0}, 0.2}, {"mid", 0, {0, 0, 0}, 0.2}, {"tip", 1, {1, 0, 0}, 0.2}};
  const VoxelGrid grid = make_voxel_grid(both, compute_shape_frame(both), 96);
  const SolidVoxels solid = voxelize_solid(both, grid, {});
  SkinWeightsReport report;
  const SkinWeights weights =
      compute_skin_weights(both, skeleton, grid, solid.inside, SkinWeightsParams{}, {}, &report);
  check_normalised(weights, skeleton, both.positions.size());
  CHECK(report.unbound_vertices == int(pebble.positions.size()));
  // The pebble sits over the middle of the tube: the bone that owns that stretch takes it.
  for (std::size_t v = tube.positions.size(); v < both.positions.size(); ++v)
    CHECK(weights.vertices[v].count() == 1);
}

TEST_CASE("the tube's two halves follow their own bones, blended only near the joint") {
  const RawMesh tube = test::make_capsule(0.2f, 2.0f, 24, 0.05f);
  Skeleton skeleton;
  skeleton.joints = {
      {"root", -1, {-1, 0, 0}, 0.2}, {"mid", 0, {0, 0, 0}, 0.2}, {"tip", 1, {1, 0, 0}, 0.2}};
  const VoxelGrid grid = make_voxel_grid(tube, compute_shape_frame(tube), 96);
  const SolidVoxels solid = voxelize_solid(tube, grid, {});
  const SkinWeights weights =
      compute_skin_weights(tube, skeleton, grid, solid.inside, SkinWeightsParams{});
  auto weight_of = [&](std::size_t v, int joint) {
    const VertexInfluences& vi = weights.vertices[v];
    for (int k = 0; k < vi.count(); ++k)
      if (vi.joint[std::size_t(k)] == joint) return double(vi.weight[std::size_t(k)]);
    return 0.0;
  };
  for (std::size_t v = 0; v < tube.positions.size(); ++v) {
    const float x = tube.positions[v].x;
    if (x < -0.6f) CHECK(weight_of(v, 0) > 0.99);
    if (x > 0.6f) CHECK(weight_of(v, 1) > 0.99);
    if (std::abs(x) < 0.02f) CHECK(std::abs(weight_of(v, 0) - 0.5) < 0.15);  // blended evenly
  }
}

TEST_CASE("a cancelled weights stage stops") {
  const RawMesh tube = test::make_capsule(0.2f, 2.0f, 24, 0.05f);
  Skeleton skeleton;
  skeleton.joints = {{"root", -1, {-1, 0, 0}, 0.2}, {"tip", 0, {1, 0, 0}, 0.2}};
  const VoxelGrid grid = make_voxel_grid(tube, compute_shape_frame(tube), 64);
  const SolidVoxels solid = voxelize_solid(tube, grid, {});
  std::atomic<bool> cancel{true};
  Progress progress;
  progress.cancel_requested = &cancel;
  CHECK_THROWS_AS(
      compute_skin_weights(tube, skeleton, grid, solid.inside, SkinWeightsParams{}, progress),
      Cancelled);
}

TEST_CASE("weights files round-trip exactly and bad ones name their line") {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(test::test_mesh("elephant.off"), warnings);
  const RigResult rig = RigJob{&mesh, RigParams{}}.Run();
  test::ScratchDir dir;
  write_skin_weights(dir / "e.weights", rig.weights, rig.skeleton);
  const SkinWeights back = read_skin_weights(dir / "e.weights", rig.skeleton);
  REQUIRE(back.vertices.size() == rig.weights.vertices.size());
  for (std::size_t v = 0; v < back.vertices.size(); ++v) {
    REQUIRE(back.vertices[v].joint == rig.weights.vertices[v].joint);
    REQUIRE(back.vertices[v].weight == rig.weights.vertices[v].weight);
  }

  Skeleton small;
  small.joints = {{"root", -1, {0, 0, 0}, 1}, {"arm", 0, {1, 0, 0}, 1}, {"hand", 1, {2, 0, 0}, 1}};
  auto error_of = [&](const std::string& text) {
    try {
      parse_skin_weights(text, "w.weights", small);
    } catch (const TextFileError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string head = "animate3d_weights 1\nvertices 2\njoints 2\njoint 0 root\njoint 1 arm\n";
  CHECK(error_of(head + "w 0 1 0 1\nw 1 2 0 0.5 1 0.5\nend\n") == "no error");
  CHECK(error_of(head + "w 0 1 0 0.9\nw 1 1 1 1\nend\n").find("w.weights:6: the weights sum to") !=
        std::string::npos);
  CHECK(error_of("animate3d_weights 1\nvertices 1\njoints 1\njoint 0 leg\nw 0 1 0 1\nend\n")
            .find("w.weights:4: joint 'leg' is not in the skeleton") != std::string::npos);
  CHECK(error_of("animate3d_weights 1\nvertices 1\njoints 1\njoint 0 hand\nw 0 1 0 1\nend\n")
            .find("no bone to move") != std::string::npos);
  CHECK(error_of(head + "w 0 5 0 1\n").find("1 to 4 influences") != std::string::npos);
  CHECK(error_of(head + "w 0 1 0 1\n").find("w.weights") != std::string::npos);  // truncated
  CHECK(error_of("animate3d_weights 2\n").find("version 2 is not supported") != std::string::npos);
  CHECK(error_of(head + "w 0 2 0 0.5 0 0.5\nw 1 1 1 1\nend\n").find("listed twice") !=
        std::string::npos);
}

// Found by fuzzing (tests/fuzz/fuzz_weights.cpp): the reader sized its table by the file's
// vertex count before reading a record, so 70 bytes claiming 99999999 vertices asked for
// 3.2 GB. Read in a child with 1 GB more address space than it has (not under AddressSanitizer,
// which reserves terabytes of shadow memory up front): the claim must cost nothing and end
// as the usual error at the line where the records stop.
TEST_CASE("a weights file's vertex count is not trusted beyond what the file holds") {
  Skeleton small;
  small.joints = {{"root", -1, {0, 0, 0}, 1}, {"arm", 0, {1, 0, 0}, 1}};
  const std::string text =
      "animate3d_weights 1\nvertices 99999999\njoints 1\njoint 0 root\n"
      "w 0 1 0 1\nend\n";
  auto read_it = [&] {
    try {
      parse_skin_weights(text, "big.weights", small);
    } catch (const TextFileError& error) {
      return std::string(error.what()).find("big.weights:6:") != std::string::npos ? 0 : 2;
    } catch (const std::bad_alloc&) {
      return 3;
    }
    return 4;
  };
#if defined(__SANITIZE_ADDRESS__)
  CHECK(read_it() == 0);
#else
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    long pages = 0;  // the address space in use now, from /proc/self/statm
    if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(statm, "%ld", &pages) != 1) pages = 0;
      std::fclose(statm);
    }
    const rlim_t cap = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + (rlim_t(1) << 30);
    const rlimit one_more_gigabyte = {cap, cap};
    setrlimit(RLIMIT_AS, &one_more_gigabyte);
    _exit(read_it());
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);  // 3: the count was believed (std::bad_alloc)
#endif
}

}  // namespace
}  // namespace a3d
