// The multiresolution Reeb graph baseline on shapes with known answers and on real meshes.
#include "skeleton/reeb_graph.h"
#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <atomic>

namespace a3d {
namespace {

MultiresolutionReebGraph mrg_of(const RawMesh& mesh, int levels = 6) {
  MrgJob job;
  job.mesh = &mesh;
  job.params.levels = levels;
  return job.Run();
}

std::vector<int> degrees(const ReebLevel& level) {
  std::vector<int> degree(level.nodes.size(), 0);
  for (const auto& [a, b] : level.edges) {
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
  }
  return degree;
}

// How many times the graph splits going up the function: a node meeting k > 1 nodes of the
// next interval splits k - 1 times.
int count_splits(const ReebLevel& level) {
  std::vector<int> up(level.nodes.size(), 0);
  for (const auto& [a, b] : level.edges) {
    const auto& na = level.nodes[std::size_t(a)];
    const auto& nb = level.nodes[std::size_t(b)];
    ++up[std::size_t(na.interval < nb.interval ? a : b)];
  }
  int splits = 0;
  for (int u : up) splits += std::max(0, u - 1);
  return splits;
}

TEST_CASE("the mapping function runs from 0 at the centre to 1 at the far ends") {
  const RawMesh tripod = test::make_tripod(1.0f, 0.12f);
  std::vector<int> bases;
  const std::vector<double> mu = compute_geodesic_mapping_function(tripod, 32, {}, &bases);
  CHECK(bases.size() == 32);
  double low = 1.0, high = 0.0;
  for (std::size_t v = 0; v < mu.size(); ++v) {
    low = std::min(low, mu[v]);
    high = std::max(high, mu[v]);
    const float from_centre = glm::length(glm::vec2(tripod.positions[v]));
    if (from_centre < 0.1f) CHECK(mu[v] < 0.25);
    if (from_centre > 1.1f) CHECK(mu[v] > 0.8);
  }
  CHECK(low == 0.0);
  CHECK(high == 1.0);
}

TEST_CASE("a torus's Reeb graph has one loop") {
  // Stretched along x so the function is not constant (a round torus is too symmetric).
  const RawMesh ring = test::transformed(test::make_torus(1.0f, 0.25f, 96, 24),
                                         glm::scale(glm::mat4(1.0f), glm::vec3(2, 1, 1)));
  const MultiresolutionReebGraph mrg = mrg_of(ring);
  REQUIRE(mrg.levels.size() == 7);
  CHECK(mrg.levels[0].nodes.size() == 1);
  CHECK(mrg.levels[0].edges.empty());
  CHECK(count_reeb_loops(mrg.finest()) == 1);
  CHECK(count_reeb_loops(mrg.levels[3]) == 1);
  // Parents link every level to the next coarser one.
  for (std::size_t k = 1; k < mrg.levels.size(); ++k)
    for (const ReebNode& node : mrg.levels[k].nodes) {
      REQUIRE(node.parent >= 0);
      REQUIRE(std::size_t(node.parent) < mrg.levels[k - 1].nodes.size());
      CHECK(mrg.levels[k - 1].nodes[std::size_t(node.parent)].interval == node.interval / 2);
    }
}

TEST_CASE("a three-armed star's Reeb graph splits once into three arms") {
  const RawMesh tripod = test::make_tripod(1.0f, 0.12f);
  const MultiresolutionReebGraph mrg = mrg_of(tripod, 4);
  for (int k = 2; k <= 4; ++k) {
    CAPTURE(k);
    const ReebLevel& level = mrg.levels[std::size_t(k)];
    CHECK(count_reeb_loops(level) == 0);
    CHECK(count_splits(level) == 2);  // one node meets three arms
    const auto degree = degrees(level);
    // The three arm tips are leaves at the top of the range.
    int tips = 0;
    for (std::size_t n = 0; n < level.nodes.size(); ++n)
      if (degree[n] == 1 && level.nodes[n].interval == level.intervals - 1) ++tips;
    CHECK(tips == 3);
  }
}

TEST_CASE("area is shared out exactly: each level's regions cover the surface once") {
  const RawMesh tripod = test::make_tripod(1.0f, 0.12f, 4);
  double surface = 0.0;
  for (const auto& t : tripod.triangles) {
    const glm::dvec3 a(tripod.positions[std::size_t(t[0])]), b(tripod.positions[std::size_t(t[1])]),
        c(tripod.positions[std::size_t(t[2])]);
    surface += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  const MultiresolutionReebGraph mrg = mrg_of(tripod, 5);
  for (const ReebLevel& level : mrg.levels) {
    double total = 0.0;
    for (const ReebNode& node : level.nodes) total += node.area;
    CHECK(total == doctest::Approx(surface).epsilon(1e-9));
  }
}

TEST_CASE("separate parts get separate graphs") {
  const RawMesh two = test::append(test::make_cylinder({-3, 0, 0}, {-1, 0, 0}, 0.2f, 24),
                                   test::make_cylinder({1, 0, 0}, {3, 0, 0}, 0.2f, 24));
  const MultiresolutionReebGraph mrg = mrg_of(two, 3);
  CHECK(mrg.levels[0].nodes.size() == 2);
  CHECK(count_reeb_loops(mrg.finest()) == 0);
}

TEST_CASE("the same input gives the same graph") {
  const RawMesh tripod = test::make_tripod(1.0f, 0.12f, 4);
  const MultiresolutionReebGraph a = mrg_of(tripod), b = mrg_of(tripod);
  REQUIRE(a.finest().nodes.size() == b.finest().nodes.size());
  CHECK(a.mu == b.mu);
  CHECK(a.finest().edges == b.finest().edges);
  for (std::size_t n = 0; n < a.finest().nodes.size(); ++n)
    CHECK(a.finest().nodes[n].position == b.finest().nodes[n].position);
}

TEST_CASE("a cancelled run stops") {
  const RawMesh tripod = test::make_tripod(1.0f, 0.12f);
  std::atomic<bool> cancel{true};
  Progress progress;
  progress.cancel_requested = &cancel;
  MrgJob job;
  job.mesh = &tripod;
  CHECK_THROWS_AS(job.Run(progress), Cancelled);
}

TEST_CASE("bad parameters are refused in words") {
  const RawMesh tripod = test::make_tripod(1.0f, 0.12f, 2);
  MrgJob job;
  job.mesh = &tripod;
  job.params.levels = 40;
  CHECK(job.Validate().find("levels") != std::string::npos);
  CHECK(test::thrown_kind([&] { job.Run(); }) == ErrorKind::kBadInput);
  const RawMesh empty;
  job.mesh = &empty;
  job.params.levels = 4;
  CHECK(job.Validate() == "the mesh has no faces");
}

TEST_CASE("real meshes: the handles show as loops, and many nodes fall outside the body") {
  struct Case {
    const char* mesh;
    int genus;
  };
  // femur.off (genus 2) is left out on purpose: its two small tunnels each fit inside one
  // interval, and the MRG does not see them (the thesis's graph-theoretic skeleton does).
  for (const Case c : {Case{"knot.off", 1}, Case{"eight.off", 2}}) {
    CAPTURE(std::string(c.mesh));
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(test::test_mesh(c.mesh), warnings);
    const MultiresolutionReebGraph mrg = mrg_of(mesh);
    CHECK(count_reeb_loops(mrg.finest()) == c.genus);
  }
  MeshWarnings warnings;
  const RawMesh dino = read_raw_mesh(test::test_mesh("dino.off"), warnings);
  const MultiresolutionReebGraph mrg = mrg_of(dino);
  std::size_t inside = 0;
  for (const ReebNode& node : mrg.finest().nodes) inside += is_inside(dino, node.position);
  // The thesis's complaint about the MRG: centroids of curved regions leave the body.
  CHECK(mrg.finest().nodes.size() > 30);
  CHECK(inside < mrg.finest().nodes.size());
}

}  // namespace
}  // namespace a3d
