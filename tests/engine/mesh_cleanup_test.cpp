// Clean-up and parts: what exporters leave in production files, and what welding must not do.
#include "engine/mesh_cleanup.h"
#include "engine/mesh_parts.h"

#include "engine/mesh_io.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/gtc/matrix_transform.hpp>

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
