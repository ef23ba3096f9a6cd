#include "engine/mesh_queries.h"

#include "engine/loaded_mesh.h"
#include "engine/mesh_io.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <array>
#include <cmath>

namespace a3d {
namespace {

RawMesh unit_cube() {
  return test::make_box(glm::vec3(0.0f), glm::vec3(1.0f));
}

// The unit cube without its x = 0 side (make_box's fifth quad).
RawMesh open_cube() {
  RawMesh cube = unit_cube();
  cube.triangles.erase(cube.triangles.begin() + 8, cube.triangles.begin() + 10);
  return cube;
}

}  // namespace

TEST_CASE("the winding number is one inside a closed surface and zero outside") {
  const RawMesh cube = unit_cube();
  CHECK(winding_number(cube, {0.5, 0.5, 0.5}) == doctest::Approx(1.0));
  CHECK(winding_number(cube, {0.9, 0.1, 0.2}) == doctest::Approx(1.0));
  CHECK(winding_number(cube, {1.5, 0.5, 0.5}) == doctest::Approx(0.0));
  CHECK(is_inside(cube, {0.2, 0.8, 0.5}));
  CHECK_FALSE(is_inside(cube, {-0.1, 0.5, 0.5}));
}

TEST_CASE("an open surface still tells inside from outside away from its hole") {
  const RawMesh open = open_cube();
  CHECK(is_inside(open, {0.8, 0.5, 0.5}));
  CHECK_FALSE(is_inside(open, {2.0, 0.5, 0.5}));
}

TEST_CASE("distance to the surface is the distance to the nearest face") {
  const RawMesh cube = unit_cube();
  CHECK(distance_to_surface(cube, {0.5, 0.5, 0.5}) == doctest::Approx(0.5));
  CHECK(distance_to_surface(cube, {0.5, 0.5, 0.9}) == doctest::Approx(0.1));
  CHECK(distance_to_surface(cube, {2.0, 0.5, 0.5}) == doctest::Approx(1.0));
  CHECK(distance_to_surface(cube, {2.0, 2.0, 0.5}) == doctest::Approx(std::sqrt(2.0)));
}

TEST_CASE("just under the elephant's skin is inside it and just above is outside") {
  const LoadedMesh elephant = load_mesh(test::test_mesh("elephant.off"));
  const double step = 0.003 * compute_bounding_box(elephant.raw.positions).diagonal();
  int checked = 0;
  for (const auto vertex : elephant.mesh.vertices()) {
    if (vertex.idx() % 37 != 0) continue;
    const auto& p = elephant.mesh.point(vertex);
    const auto& n = elephant.mesh.normal(vertex);
    const glm::dvec3 position(p[0], p[1], p[2]), normal(n[0], n[1], n[2]);
    CHECK(is_inside(elephant.raw, position - step * normal));
    CHECK_FALSE(is_inside(elephant.raw, position + step * normal));
    CHECK(distance_to_surface(elephant.raw, position + step * normal) <= step * 1.0001);
    ++checked;
  }
  CHECK(checked > 50);
}

TEST_CASE("the ray count and the tree give the winding number the solid angles give") {
  const LoadedMesh elephant = load_mesh(test::test_mesh("elephant.off"));
  const WindingNumberTree tree(elephant.raw);
  const ClosedWindingCounter counter(elephant.raw);
  const BoundingBox box = compute_bounding_box(elephant.raw.positions);
  const RawMesh two_cubes =
      test::append(unit_cube(), test::make_box({0.5f, 0.0f, 0.0f}, {1.5f, 1.0f, 1.0f}));
  // Overlapping cubes: 2 where both hold the point, which the ray count says as well.
  CHECK(closed_winding_number(two_cubes, {0.75, 0.5, 0.5}) == 2);
  CHECK(ClosedWindingCounter(two_cubes).at({0.75, 0.5, 0.5}) == 2);
  CHECK(ClosedWindingCounter(unit_cube()).at({1.5, 0.5, 0.5}) == 0);
  CHECK(closed_winding_number(two_cubes, {1.25, 0.5, 0.5}) == 1);
  CHECK(closed_winding_number(test::inverted(unit_cube()), {0.5, 0.5, 0.5}) == -1);
  int inside = 0;
  for (int i = 0; i < 400; ++i) {
    // A fixed lattice of points through the box, inside and outside.
    const glm::dvec3 t((i % 7) / 6.0, (i / 7 % 8) / 7.0, (i / 56) / 7.0);
    const glm::dvec3 p = glm::dvec3(box.min) + t * glm::dvec3(box.size());
    const double exact = winding_number(elephant.raw, p);
    CHECK(closed_winding_number(elephant.raw, p) == int(std::lround(exact)));
    CHECK(counter.at(p) == int(std::lround(exact)));
    // The far field is a dipole approximation: a few percent off, never near the 1/2 that
    // separates inside from outside.
    CHECK(std::abs(tree.at(p) - exact) < 0.1);
    CHECK(tree.inside(p) == is_inside(elephant.raw, p));
    inside += is_inside(elephant.raw, p);
  }
  CHECK(inside > 20);  // the lattice reaches into the body, not only around it
}

TEST_CASE("a segment is as far from a point on screen as in space") {
  // Beside the middle, past either end, and a segment of no length.
  CHECK(distance_to_segment(glm::vec2(1, 2), glm::vec2(0, 0), glm::vec2(2, 0)) ==
        doctest::Approx(2.0));
  CHECK(distance_to_segment(glm::vec2(5, 4), glm::vec2(0, 0), glm::vec2(2, 0)) ==
        doctest::Approx(5.0));
  CHECK(distance_to_segment(glm::vec2(-3, 4), glm::vec2(0, 0), glm::vec2(0, 0)) ==
        doctest::Approx(5.0));
  CHECK(distance_to_segment(glm::dvec3(5, 4, 0), glm::dvec3(0, 0, 0), glm::dvec3(2, 0, 0)) ==
        doctest::Approx(5.0));
}

TEST_CASE("a ray crosses a triangle where it lies, from either side, and misses beside it") {
  const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);  // normal +z
  const auto down = ray_triangle_hit(glm::dvec3(0.25, 0.25, 2), glm::dvec3(0, 0, -1), a, b, c);
  REQUIRE(down);
  CHECK(down->t == doctest::Approx(2.0));
  CHECK(down->determinant > 0.0);  // against the normal
  const auto up = ray_triangle_hit(glm::dvec3(0.25, 0.25, -1), glm::dvec3(0, 0, 1), a, b, c);
  REQUIRE(up);
  CHECK(up->t == doctest::Approx(1.0));
  CHECK(up->determinant < 0.0);  // along the normal
  const auto behind = ray_triangle_hit(glm::dvec3(0.25, 0.25, 2), glm::dvec3(0, 0, 1), a, b, c);
  REQUIRE(behind);
  CHECK(behind->t < 0.0);
  CHECK_FALSE(ray_triangle_hit(glm::dvec3(0.75, 0.75, 2), glm::dvec3(0, 0, -1), a, b, c));
  CHECK_FALSE(ray_triangle_hit(glm::dvec3(0.25, 0.25, 0), glm::dvec3(1, 0, 0), a, b, c));
  // The float version answers the same; a tolerance turns near-grazing rays away.
  const auto single = ray_triangle_hit(glm::vec3(0.25f, 0.25f, 2.0f), glm::vec3(0, 0, -1),
                                       glm::vec3(a), glm::vec3(b), glm::vec3(c));
  REQUIRE(single);
  CHECK(single->t == doctest::Approx(2.0f));
  CHECK_FALSE(ray_triangle_hit(glm::vec3(0.25f, 0.25f, 2.0f), glm::vec3(0, 0, -1), glm::vec3(a),
                               glm::vec3(b), glm::vec3(c), 10.0f));
}

TEST_CASE("the triangle tree finds the nearest point of a surface as the brute force does") {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(test::test_mesh("man.off"), warnings);
  std::vector<int> all(mesh.triangles.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = int(t);
  const TriangleTree tree(mesh, all);
  for (int i = 0; i < 200; ++i) {
    const glm::dvec3 p(0.37 * std::sin(1.7 * i), 0.23 * std::cos(2.3 * i), 0.6 * std::sin(0.9 * i));
    const TriangleTree::Nearest nearest = tree.nearest(p);
    CHECK(nearest.distance == doctest::Approx(distance_to_surface(mesh, p)).epsilon(1e-9));
    const auto& t = mesh.triangles[std::size_t(nearest.triangle)];
    const glm::dvec3 from_weights = nearest.barycentric.x * glm::dvec3(mesh.positions[t[0]]) +
                                    nearest.barycentric.y * glm::dvec3(mesh.positions[t[1]]) +
                                    nearest.barycentric.z * glm::dvec3(mesh.positions[t[2]]);
    CHECK(glm::distance(from_weights, nearest.point) < 1e-12);
    CHECK(nearest.barycentric.x + nearest.barycentric.y + nearest.barycentric.z ==
          doctest::Approx(1.0));
  }
  CHECK(TriangleTree(mesh, {}).nearest({0, 0, 0}).triangle == -1);
}

TEST_CASE("triangles cross where an edge of one passes through the other") {
  const std::array<glm::dvec3, 3> flat{glm::dvec3(0, 0, 0), glm::dvec3(1, 0, 0),
                                       glm::dvec3(0, 1, 0)};
  // Standing through the flat one's middle.
  CHECK(triangles_cross(
      flat, {glm::dvec3(0.2, 0.2, -1), glm::dvec3(0.3, 0.2, 1), glm::dvec3(0.2, 0.3, 1)}));
  // The flat one's edge through a standing one's middle, no corner of it passing through.
  CHECK(triangles_cross(flat,
                        {glm::dvec3(0.5, -1, -1), glm::dvec3(0.5, -1, 1), glm::dvec3(0.5, 1, 0)}));
  // Above it, and beside it.
  CHECK_FALSE(triangles_cross(
      flat, {glm::dvec3(0.2, 0.2, 0.1), glm::dvec3(0.3, 0.2, 1), glm::dvec3(0.2, 0.3, 1)}));
  CHECK_FALSE(
      triangles_cross(flat, {glm::dvec3(2, 2, -1), glm::dvec3(3, 2, 1), glm::dvec3(2, 3, 1)}));
}

}  // namespace a3d
