// Clean-up and parts: what exporters leave in production files, and what welding must not do.
#include "engine/mesh_cleanup.h"
#include "engine/mesh_parts.h"

#include "engine/mesh_io.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <random>

namespace a3d {

TEST_CASE("every vertex split per face welds back to the shared mesh") {
  const RawMesh box = test::make_box({0, 0, 0}, {1, 2, 3});
  const RawMesh split = test::split_every_face(box);
  REQUIRE(split.positions.size() == 36);
  const CleanMesh clean = clean_mesh(split);
  CHECK(clean.mesh.positions.size() == 8);
  CHECK(clean.mesh.triangles.size() == 12);
  CHECK(clean.report.vertices_merged == 28);
  CHECK(clean.report.degenerate_faces_removed == 0);
  CHECK(clean.report.duplicate_faces_removed == 0);
  // Every copy maps to the vertex at its position.
  for (std::size_t v = 0; v < split.positions.size(); ++v)
    CHECK(clean.mesh.positions[std::size_t(clean.vertex_of[v])] == split.positions[v]);
  const MeshParts parts = find_mesh_parts(clean.mesh);
  REQUIRE(parts.parts.size() == 1);
  CHECK(parts.parts[0].closed());
  CHECK(parts.parts[0].signed_volume == doctest::Approx(6.0));
  CHECK(parts.parts[0].area == doctest::Approx(22.0));
}

TEST_CASE("copies a hair apart weld; neighbours a finely meshed spot keeps apart stay") {
  RawMesh mesh = test::make_box({0, 0, 0}, {1, 1, 1});
  // A copy of corner 7 a millionth away, used by a copy of the last face: a seam.
  mesh.positions.push_back(mesh.positions[7] + glm::vec3(1e-6f, 0, 0));
  mesh.triangles.back()[1] = 8;
  const CleanMesh seam = clean_mesh(mesh);
  CHECK(seam.report.vertices_merged == 1);
  CHECK(find_mesh_parts(seam.mesh).parts[0].closed());

  // Two triangles 1e-6 of the size apart whose own edges are as short: a fine detail, kept.
  RawMesh fine = test::make_box({0, 0, 0}, {1, 1, 1});
  const glm::vec3 p(2, 2, 2);
  const int base = int(fine.positions.size());
  fine.positions.insert(
      fine.positions.end(),
      {p, p + glm::vec3(2e-6f, 0, 0), p + glm::vec3(0, 2e-6f, 0), p + glm::vec3(1e-6f, 0, 1e-6f)});
  fine.triangles.push_back({base, base + 1, base + 2});
  fine.triangles.push_back({base + 3, base + 1, base + 2});
  CHECK(clean_mesh(fine).report.vertices_merged == 0);
}

TEST_CASE("a copy within the tolerance welds wherever it lies in the weld grid's cells") {
  // Small triangles scattered through a unit box, each with a copy whose corners moved by just
  // under the tolerance in random directions: near a cell's side or not, every copy welds to
  // its original, and no original to another.
  std::mt19937 random(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), signed_unit(-1.0f, 1.0f);
  RawMesh mesh;
  constexpr int kTriangles = 2000;
  for (int t = 0; t < kTriangles; ++t) {
    const glm::vec3 p(unit(random), unit(random), unit(random));
    const int base = int(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(),
                          {p, p + glm::vec3(0.01f, 0, 0), p + glm::vec3(0, 0.01f, 0.002f)});
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  glm::vec3 low = mesh.positions[0], high = low;
  for (const glm::vec3& p : mesh.positions) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  const double tolerance = kDefaultWeldTolerance * glm::length(glm::dvec3(high - low));
  for (int t = 0; t < kTriangles; ++t) {
    const int base = int(mesh.positions.size());
    for (int k = 0; k < 3; ++k) {
      glm::vec3 direction;
      do {
        direction = {signed_unit(random), signed_unit(random), signed_unit(random)};
      } while (glm::length(direction) < 0.1f || glm::length(direction) > 1.0f);
      mesh.positions.push_back(mesh.positions[std::size_t(3 * t + k)] +
                               float(0.9 * tolerance) * glm::normalize(direction));
    }
    mesh.triangles.push_back({base + 2, base + 1, base});  // the copy, flipped
  }
  const CleanMesh clean = clean_mesh(mesh);
  CHECK(clean.report.vertices_merged == 3 * kTriangles);
  CHECK(clean.mesh.positions.size() == 3 * kTriangles);
  CHECK(clean.report.duplicate_faces_removed == kTriangles);
  for (int v = 0; v < 3 * kTriangles; ++v)
    CHECK(clean.vertex_of[std::size_t(3 * kTriangles + v)] == clean.vertex_of[std::size_t(v)]);
}

TEST_CASE("collapsed, repeated and unused: dropped and counted") {
  RawMesh mesh = test::make_box({0, 0, 0}, {1, 1, 1});
  mesh.triangles.push_back(mesh.triangles[0]);  // the same face again
  mesh.triangles.push_back(
      {mesh.triangles[1][2], mesh.triangles[1][1], mesh.triangles[1][0]});  // flipped
  mesh.triangles.push_back({0, 0, 1});                                      // a repeated corner
  mesh.positions.push_back({0.5f, 0.0f, 0.0f});                             // on the edge 0-1
  mesh.triangles.push_back({0, 1, 8});                                      // no area
  mesh.positions.push_back({9, 9, 9});                                      // used by nothing
  const CleanMesh clean = clean_mesh(mesh);
  CHECK(clean.report.duplicate_faces_removed == 2);
  CHECK(clean.report.degenerate_faces_removed == 2);
  CHECK(clean.report.unreferenced_vertices == 1);
  CHECK(clean.vertex_of.back() == -1);
  CHECK(clean.mesh.triangles.size() == 12);
  for (std::size_t t = 0; t < clean.mesh.triangles.size(); ++t)
    CHECK(clean.triangle_of[t] == int(t));  // the kept faces are the box's, in order
}

TEST_CASE("welding depends on the shape, not on its size, place or turn") {
  const RawMesh man = [] {
    MeshWarnings warnings;
    return read_raw_mesh(test::test_mesh("man.off"), warnings);
  }();
  const RawMesh split = test::split_every_face(man);
  const glm::mat4 motion = glm::translate(glm::mat4(1.0f), glm::vec3(300.0f, -20.0f, 7.0f)) *
                           glm::rotate(glm::mat4(1.0f), 1.1f, glm::vec3(0.3f, 0.8f, 0.2f)) *
                           glm::scale(glm::mat4(1.0f), glm::vec3(250.0f));
  const CleanMesh a = clean_mesh(split), b = clean_mesh(test::transformed(split, motion));
  CHECK(a.mesh.positions.size() == man.positions.size());
  CHECK(a.vertex_of == b.vertex_of);
  CHECK(a.mesh.triangles == b.mesh.triangles);
}

TEST_CASE("parts are numbered by their first face and know whether they are closed") {
  const RawMesh three =
      test::append(test::append(test::make_box({0, 0, 0}, {1, 1, 1}),
                                test::make_open_cylinder({3, 0, 0}, {3, 0, 2}, 0.5f)),
                   test::make_card({5, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  const MeshParts parts = find_mesh_parts(clean_mesh(three).mesh);
  REQUIRE(parts.parts.size() == 3);
  CHECK(parts.parts[0].closed());
  CHECK(parts.parts[1].boundary_edges == 64);  // two rings of 32
  CHECK(parts.parts[2].boundary_edges == 4);
  CHECK(parts.part_of_triangle.front() == 0);
  CHECK(parts.part_of_triangle.back() == 2);
  CHECK(parts.parts[2].area == doctest::Approx(1.0));
}

}  // namespace a3d
