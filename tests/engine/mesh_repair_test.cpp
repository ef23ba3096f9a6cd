#include "engine/mesh_repair.h"

#include "engine/mesh_io.h"
#include "engine/mesh_report.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>

namespace a3d {
namespace {

// The unit cube without its x = 0 side (make_box's fifth quad).
RawMesh open_cube() {
  RawMesh cube = test::make_box(glm::vec3(0.0f), glm::vec3(1.0f));
  cube.triangles.erase(cube.triangles.begin() + 8, cube.triangles.begin() + 10);
  return cube;
}

}  // namespace

TEST_CASE("a boundary loop is found as the vertices around the hole") {
  const auto loops = find_boundary_loops(open_cube());
  REQUIRE(loops.size() == 1);
  std::vector<int> sorted = loops.front();
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == std::vector<int>{0, 2, 4, 6});  // the corners with x = 0
}

TEST_CASE("capping closes an open cube into a closed, manifold sphere-like surface") {
  int capped = 0;
  const RawMesh closed = cap_boundary_loops(open_cube(), &capped);
  CHECK(capped == 1);
  const MeshReport report = compute_mesh_report(closed);
  CHECK(report.boundary_loops == 0);
  CHECK(report.non_manifold_edges == 0);
  CHECK(report.euler_characteristic == 2);
  CHECK(closed.positions.size() == 9);  // one new vertex at the hole's centroid
  CHECK(closed.positions.back() == glm::vec3(0.0f, 0.5f, 0.5f));
}

TEST_CASE("capping elephant-with-holes closes all 106 holes and gives the elephant's genus") {
  MeshWarnings warnings;
  const RawMesh open = read_raw_mesh(test::test_mesh("elephant-with-holes.off"), warnings);
  int capped = 0;
  const RawMesh closed = cap_boundary_loops(open, &capped);
  CHECK(capped == 106);
  const MeshReport report = compute_mesh_report(closed);
  CHECK(report.boundary_loops == 0);
  CHECK(report.euler_characteristic == -4);  // genus 3, as elephant.off
}

TEST_CASE("a closed mesh comes back unchanged") {
  MeshWarnings warnings;
  const RawMesh elephant = read_raw_mesh(test::test_mesh("elephant.off"), warnings);
  int capped = -1;
  const RawMesh same = cap_boundary_loops(elephant, &capped);
  CHECK(capped == 0);
  CHECK(same.positions == elephant.positions);
  CHECK(same.triangles == elephant.triangles);
}

}  // namespace a3d
