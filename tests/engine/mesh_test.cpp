#include "engine/mesh.h"

#include "tests/synthetic_meshes.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

namespace a3d {
namespace {

// A unit cube around the origin, outward-facing triangles.
RawMesh cube() {
  return test::make_box(glm::vec3(-0.5f), glm::vec3(0.5f));
}

}  // namespace

TEST_CASE("the bounding box spans every position, and is all zeros for none") {
  const BoundingBox box = compute_bounding_box({{1, -2, 3}, {-1, 4, 0}, {0, 0, 5}});
  CHECK(box.min == glm::vec3(-1, -2, 0));
  CHECK(box.max == glm::vec3(1, 4, 5));
  CHECK(box.center() == glm::vec3(0, 1, 2.5f));
  CHECK(box.diagonal() == doctest::Approx(std::sqrt(4.0 + 36.0 + 25.0)));
  const BoundingBox none = compute_bounding_box({});
  CHECK(none.min == glm::vec3(0.0f));
  CHECK(none.max == glm::vec3(0.0f));
  CHECK(none.diagonal() == 0.0f);
}

TEST_CASE("build_trimesh keeps raw vertex i as vertex i, with outward normals on a cube") {
  const RawMesh raw = cube();
  int split = -1;
  const TriMesh mesh = build_trimesh(raw, &split);
  CHECK(split == 0);
  REQUIRE(mesh.n_vertices() == 8);
  CHECK(mesh.n_faces() == 12);
  for (int i = 0; i < 8; ++i) {
    const TriMesh::Point p = mesh.point(TriMesh::VertexHandle(i));
    CHECK(glm::vec3(p[0], p[1], p[2]) == raw.positions[static_cast<std::size_t>(i)]);
    const TriMesh::Normal n = mesh.normal(TriMesh::VertexHandle(i));
    CHECK(glm::dot(glm::vec3(n[0], n[1], n[2]), raw.positions[static_cast<std::size_t>(i)]) > 0.0f);
    CHECK(mesh.color(TriMesh::VertexHandle(i)) == TriMesh::Color(255, 255, 255));
  }
  for (const TriMesh::FaceHandle f : mesh.faces()) {
    CHECK(mesh.normal(f).norm() == doctest::Approx(1.0f));
  }
}

TEST_CASE("vertex colours are carried into the halfedge mesh") {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  raw.colors = {{1, 0, 0}, {0, 0.5f, 0}, {0, 0, 1}};
  raw.triangles = {{0, 1, 2}};
  const TriMesh mesh = build_trimesh(raw);
  CHECK(mesh.color(TriMesh::VertexHandle(0)) == TriMesh::Color(255, 0, 0));
  CHECK(mesh.color(TriMesh::VertexHandle(1)) == TriMesh::Color(0, 128, 0));
}

TEST_CASE("a triangle on an edge that already has two faces gets its own corners") {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  raw.colors = {{0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  raw.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  int split = 0;
  const TriMesh mesh = build_trimesh(raw, &split);
  CHECK(split == 1);
  CHECK(mesh.n_faces() == 3);
  REQUIRE(mesh.n_vertices() == 8);
  // The copies follow the raw vertices, in the triangle's corner order, colours included.
  const TriMesh::Point copy = mesh.point(TriMesh::VertexHandle(7));
  CHECK(glm::vec3(copy[0], copy[1], copy[2]) == raw.positions[4]);
  CHECK(mesh.color(TriMesh::VertexHandle(6)) == TriMesh::Color(255, 255, 255));
}

TEST_CASE("build_trimesh says which raw vertex each corner copy stands for") {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  raw.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  std::vector<int> raw_vertex_of;
  const TriMesh mesh = build_trimesh(raw, nullptr, &raw_vertex_of);
  REQUIRE(raw_vertex_of.size() == mesh.n_vertices());
  CHECK(raw_vertex_of == std::vector<int>{0, 1, 2, 3, 4, 0, 1, 4});
}

TEST_CASE("two fans meeting at one vertex both attach without copies when OpenMesh can link them") {
  // Two triangles sharing only vertex 0: a bow tie, which OpenMesh can represent.
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  raw.triangles = {{0, 1, 2}, {0, 3, 4}};
  int split = -1;
  const TriMesh mesh = build_trimesh(raw, &split);
  CHECK(split == 0);
  CHECK(mesh.n_vertices() == 5);
  CHECK(mesh.n_faces() == 2);
}

TEST_CASE("an edge used twice in the same direction (a flipped face) is split off") {
  RawMesh raw;
  raw.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  raw.triangles = {{0, 1, 2}, {0, 1, 3}};
  int split = 0;
  const TriMesh mesh = build_trimesh(raw, &split);
  CHECK(split == 1);
  CHECK(mesh.n_faces() == 2);
}

TEST_CASE("triangles with a repeated corner are left out of the halfedge mesh") {
  RawMesh raw = cube();
  raw.triangles.push_back({0, 0, 1});
  int split = -1;
  const TriMesh mesh = build_trimesh(raw, &split);
  CHECK(mesh.n_faces() == 12);
  CHECK(split == 0);
}

TEST_CASE("build_trimesh refuses indices outside the positions") {
  RawMesh raw = cube();
  raw.triangles.push_back({0, 1, 8});
  CHECK(test::thrown_kind([&] { build_trimesh(raw); }) == ErrorKind::kBadInput);
  raw = cube();
  raw.colors.resize(3);
  CHECK(test::thrown_kind([&] { build_trimesh(raw); }) == ErrorKind::kBadInput);
}

}  // namespace a3d
