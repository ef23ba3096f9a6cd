#include "engine/mesh_report.h"

#include "engine/mesh_io.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>

namespace a3d {
namespace {

RawMesh cube(glm::vec3 offset = glm::vec3(0.0f)) {
  return test::make_box(offset, offset + glm::vec3(1.0f));
}

void append(RawMesh& mesh, const RawMesh& other) {
  mesh = test::append(std::move(mesh), other);
}

RawMesh tetrahedron(glm::vec3 apex_offset, float direction) {
  RawMesh mesh;
  mesh.positions = {apex_offset, apex_offset + glm::vec3(direction, 0, 0),
                    apex_offset + glm::vec3(0, direction, 0),
                    apex_offset + glm::vec3(0, 0, direction)};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

// An n x n grid of unit squares in the z = 0 plane, minus the squares listed.
RawMesh grid(int n, const std::vector<std::pair<int, int>>& holes) {
  RawMesh mesh;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) mesh.positions.emplace_back(x, y, 0);
  }
  auto at = [n](int x, int y) { return y * (n + 1) + x; };
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (std::find(holes.begin(), holes.end(), std::pair(x, y)) != holes.end()) continue;
      mesh.triangles.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      mesh.triangles.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  }
  return mesh;
}

MeshReport report_of(const std::string& shared_name) {
  MeshWarnings warnings;
  return compute_mesh_report(read_raw_mesh(test::test_mesh(shared_name), warnings));
}

}  // namespace

TEST_CASE("a closed cube is one component without boundary, Euler characteristic 2") {
  const MeshReport report = compute_mesh_report(cube());
  CHECK(report.vertices == 8);
  CHECK(report.faces == 12);
  CHECK(report.components == 1);
  CHECK(report.boundary_loops == 0);
  CHECK(report.non_manifold_edges == 0);
  CHECK(report.non_manifold_vertices == 0);
  CHECK(report.degenerate_faces == 0);
  CHECK(report.unreferenced_vertices == 0);
  CHECK(report.euler_characteristic == 2);
  CHECK(report.bbox.max == glm::vec3(1.0f));
}

TEST_CASE("a cube missing one face has one boundary loop and Euler characteristic 1") {
  RawMesh open = cube();
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);
  const MeshReport report = compute_mesh_report(open);
  CHECK(report.boundary_loops == 1);
  CHECK(report.components == 1);
  CHECK(report.euler_characteristic == 1);
}

TEST_CASE("two separate cubes are two components") {
  RawMesh two = cube();
  append(two, cube(glm::vec3(3.0f, 0.0f, 0.0f)));
  const MeshReport report = compute_mesh_report(two);
  CHECK(report.components == 2);
  CHECK(report.boundary_loops == 0);
  CHECK(report.euler_characteristic == 4);
}

TEST_CASE("three triangles sharing one edge make one non-manifold edge") {
  RawMesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshReport report = compute_mesh_report(fin);
  CHECK(report.non_manifold_edges == 1);
  CHECK(report.non_manifold_vertices == 0);
  CHECK(report.components == 1);
  CHECK(report.boundary_loops >= 1);
}

TEST_CASE("two tetrahedra touching at one vertex make one non-manifold vertex") {
  RawMesh pair = tetrahedron(glm::vec3(0.0f), 1.0f);
  append(pair, tetrahedron(glm::vec3(0.0f), -1.0f));
  // Weld the second apex onto the first.
  pair.positions.erase(pair.positions.begin() + 4);
  for (std::size_t t = 4; t < pair.triangles.size(); ++t) {
    for (int& i : pair.triangles[t]) i = i == 4 ? 0 : i - 1;
  }
  const MeshReport report = compute_mesh_report(pair);
  CHECK(report.non_manifold_vertices == 1);
  CHECK(report.non_manifold_edges == 0);
  CHECK(report.components == 2);
  CHECK(report.boundary_loops == 0);
  CHECK(report.euler_characteristic == 3);  // 7 - 12 + 8
}

TEST_CASE("a zero-area triangle and a triangle with a repeated corner are degenerate") {
  RawMesh mesh = cube();
  mesh.positions.emplace_back(0.5f, 0.0f, 0.0f);  // on the cube's edge 0-1
  mesh.triangles.push_back({0, 8, 1});
  CHECK(compute_mesh_report(mesh).degenerate_faces == 1);
  mesh.triangles.push_back({2, 2, 3});
  CHECK(compute_mesh_report(mesh).degenerate_faces == 2);
}

TEST_CASE("vertices no face uses are unreferenced and left out of the Euler characteristic") {
  RawMesh mesh = cube();
  mesh.positions.emplace_back(5.0f, 5.0f, 5.0f);
  mesh.positions.emplace_back(6.0f, 5.0f, 5.0f);
  const MeshReport report = compute_mesh_report(mesh);
  CHECK(report.unreferenced_vertices == 2);
  CHECK(report.vertices == 10);
  CHECK(report.euler_characteristic == 2);
}

// A pinched vertex counts as if it were split into one copy per fan (the standard way to
// make such a mesh manifold): two holes that touch at a corner are then one hole, its
// boundary a figure eight, while two triangles that touch at a corner stay two.
TEST_CASE("two holes touching at a corner are one boundary loop, plus the outer one") {
  const MeshReport report = compute_mesh_report(grid(4, {{1, 1}, {2, 2}}));
  CHECK(report.boundary_loops == 2);
  CHECK(report.non_manifold_vertices == 1);  // the corner the holes share
  CHECK(report.components == 1);
}

TEST_CASE("two triangles touching at a corner keep a boundary loop each") {
  RawMesh bow;
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  const MeshReport report = compute_mesh_report(bow);
  CHECK(report.boundary_loops == 2);
  CHECK(report.non_manifold_vertices == 1);
  CHECK(report.components == 2);
}

TEST_CASE("a flat grid is a disc: one boundary loop, Euler characteristic 1") {
  const MeshReport report = compute_mesh_report(grid(3, {}));
  CHECK(report.boundary_loops == 1);
  CHECK(report.euler_characteristic == 1);
}

TEST_CASE("faces with flipped orientation still close the boundary") {
  RawMesh mesh = cube();
  std::swap(mesh.triangles[3][0], mesh.triangles[3][1]);
  const MeshReport report = compute_mesh_report(mesh);
  CHECK(report.boundary_loops == 0);
  CHECK(report.euler_characteristic == 2);
}

TEST_CASE("an empty mesh reports zeros") {
  const MeshReport report = compute_mesh_report(RawMesh{});
  CHECK(report.components == 0);
  CHECK(report.boundary_loops == 0);
  CHECK(report.euler_characteristic == 0);
}

TEST_CASE("elephant.off is closed and manifold with genus 3 (Euler characteristic -4)") {
  const MeshReport report = report_of("elephant.off");
  CHECK(report.components == 1);
  CHECK(report.boundary_loops == 0);
  CHECK(report.non_manifold_edges == 0);
  CHECK(report.euler_characteristic == -4);
}

TEST_CASE("elephant-with-holes.off has boundary loops") {
  const MeshReport report = report_of("elephant-with-holes.off");
  CHECK(report.boundary_loops > 0);
}

TEST_CASE("femur.off has Euler characteristic -2") {
  CHECK(report_of("femur.off").euler_characteristic == -2);
}

TEST_CASE("knot.off is a closed torus (Euler characteristic 0), eight.off has genus 2") {
  const MeshReport knot = report_of("knot.off");
  CHECK(knot.boundary_loops == 0);
  CHECK(knot.euler_characteristic == 0);
  CHECK(report_of("eight.off").euler_characteristic == -2);
}

}  // namespace a3d
