#include "engine/mesh_queries.h"

#include "engine/mesh_io.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

namespace a3d {
namespace {

RawMesh unit_cube() {
  RawMesh cube;
  cube.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                    {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  cube.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                    {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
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
  RawMesh open = unit_cube();
  open.triangles.resize(10);  // the x = 0 side is gone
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
  const LoadedMesh elephant = load_mesh(test::shared_mesh("elephant.off"));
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

}  // namespace a3d
