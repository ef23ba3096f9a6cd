// Pipeline stages 1-3: shape frame, solid voxelization, exact distance transform, thinning.
#include "engine/mesh_io.h"
#include "skeleton/shape_frame.h"
#include "skeleton/voxel_grid.h"
#include "skeleton/voxel_skeleton.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <random>
#include <string>
#include <vector>

namespace a3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

RawMesh shared(const std::string& name) {
  MeshWarnings warnings;
  return read_raw_mesh(test::test_mesh(name), warnings);
}

struct Stages {
  SolidVoxels solid;
  std::vector<std::uint32_t> distance;
  CurveSkeleton skeleton;
};

Stages run_stages(const RawMesh& mesh, int resolution, const ThinningOptions& options = {}) {
  const Progress progress;
  Stages s;
  s.solid =
      voxelize_solid(mesh, make_voxel_grid(mesh, compute_shape_frame(mesh), resolution), progress);
  s.distance = squared_distance_transform(s.solid, progress);
  s.skeleton = thin_to_curve_skeleton(s.solid, s.distance, progress, options);
  return s;
}

double voxel_volume(const SolidVoxels& solid) {
  return double(solid.inside_count) * std::pow(solid.grid.voxel_size, 3);
}

// ---- Topology of voxel sets, (26, 6) adjacency ----

std::vector<std::uint8_t> occupancy(const VoxelGrid& grid, const std::vector<glm::ivec3>& points) {
  std::vector<std::uint8_t> occupied(grid.count(), 0);
  for (const auto& p : points) occupied[grid.index(p)] = 1;
  return occupied;
}

bool occupied_at(const glm::ivec3& size, const std::vector<std::uint8_t>& occupied,
                 const glm::ivec3& v) {
  if (v.x < 0 || v.y < 0 || v.z < 0 || v.x >= size.x || v.y >= size.y || v.z >= size.z)
    return false;
  return occupied[(std::size_t(v.z) * std::size_t(size.y) + std::size_t(v.y)) *
                      std::size_t(size.x) +
                  std::size_t(v.x)] != 0;
}

// The voxel set with one empty voxel around it, so that neighbours need no bounds checks
// (these helpers run on whole grids in sanitizer builds).
struct PaddedSet {
  glm::ivec3 size;  // padded
  std::ptrdiff_t sy, sz;
  std::vector<std::uint8_t> in;
  PaddedSet(const glm::ivec3& inner, const std::vector<std::uint8_t>& occupied)
      : size(inner + 2),
        sy(size.x),
        sz(std::ptrdiff_t(size.x) * size.y),
        in(std::size_t(size.x) * std::size_t(size.y) * std::size_t(size.z), 0) {
    std::size_t i = 0;
    for (int z = 0; z < inner.z; ++z)
      for (int y = 0; y < inner.y; ++y)
        for (int x = 0; x < inner.x; ++x, ++i)
          in[std::size_t((z + 1) * sz + (y + 1) * sy + x + 1)] = occupied[i] != 0;
  }
};

long components26(const glm::ivec3& size, const std::vector<std::uint8_t>& occupied) {
  PaddedSet set(size, occupied);
  std::vector<std::ptrdiff_t> steps;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) steps.push_back(dz * set.sz + dy * set.sy + dx);
  std::vector<std::ptrdiff_t> stack;
  long count = 0;
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(set.in.size()); ++i) {
    if (set.in[std::size_t(i)] != 1) continue;
    ++count;
    set.in[std::size_t(i)] = 2;
    stack.push_back(i);
    while (!stack.empty()) {
      const std::ptrdiff_t p = stack.back();
      stack.pop_back();
      for (std::ptrdiff_t step : steps)
        if (set.in[std::size_t(p + step)] == 1) {
          set.in[std::size_t(p + step)] = 2;
          stack.push_back(p + step);
        }
    }
  }
  return count;
}

// Euler characteristic of the union of the closed unit cubes of the voxels, the polyhedron
// whose topology (26, 6) digital topology describes: V - E + F - C over its cells. Each cell
// is counted at its lattice corner with the smallest coordinates.
long euler_characteristic(const glm::ivec3& size, const std::vector<std::uint8_t>& occupied) {
  const PaddedSet set(size, occupied);
  const std::uint8_t* in = set.in.data();
  const std::ptrdiff_t sx = 1, sy = set.sy, sz = set.sz;
  long chi = 0;
  // Padded voxel p = (x, y, z) is the cube [p, p + 1]; the voxels around lattice point p are
  // p - {0, sx} - {0, sy} - {0, sz}.
  for (int z = 1; z < set.size.z; ++z)
    for (int y = 1; y < set.size.y; ++y)
      for (int x = 1; x < set.size.x; ++x) {
        const std::ptrdiff_t p = z * sz + y * sy + x;
        const bool a = in[p], bx = in[p - sx], by = in[p - sy], bz = in[p - sz];
        const bool bxy = in[p - sx - sy], bxz = in[p - sx - sz], byz = in[p - sy - sz];
        const bool bxyz = in[p - sx - sy - sz];
        const bool vertex = a || bx || by || bz || bxy || bxz || byz || bxyz;
        // Edges from p towards +x, +y, +z, each shared by 4 voxels.
        const int edges = (a || by || bz || byz) + (a || bx || bz || bxz) + (a || bx || by || bxy);
        // Faces with p as their lowest corner, normal to x, y and z.
        const int faces = (a || bx) + (a || by) + (a || bz);
        chi += long(vertex) - edges + faces - long(a);
      }
  return chi;
}

// First Betti number (independent loops) of a voxel set without cavities: b0 - chi.
long loops(const glm::ivec3& size, const std::vector<std::uint8_t>& occupied) {
  return components26(size, occupied) - euler_characteristic(size, occupied);
}

int degree(const glm::ivec3& size, const std::vector<std::uint8_t>& occupied, const glm::ivec3& p) {
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if ((dx || dy || dz) && occupied_at(size, occupied, p + glm::ivec3(dx, dy, dz))) ++n;
  return n;
}

std::uint32_t neighbourhood_mask(const glm::ivec3& size, const std::vector<std::uint8_t>& occupied,
                                 const glm::ivec3& p) {
  std::uint32_t m = 0;
  for (int i = 0; i < 27; ++i)
    if (occupied_at(size, occupied, p + glm::ivec3(i % 3 - 1, i / 3 % 3 - 1, i / 9 - 1)))
      m |= 1u << i;
  return m;
}

int count_end_points(const CurveSkeleton& skeleton) {
  const auto occupied = occupancy(skeleton.grid, skeleton.points);
  int ends = 0;
  for (const auto& p : skeleton.points) ends += degree(skeleton.grid.size, occupied, p) == 1;
  return ends;
}

// The properties every thinning result must have: one voxel thick (no 2x2x2 block), every
// point an end point or not simple, and the solid's components and loops.
void check_thin_and_homotopic(const Stages& s) {
  const glm::ivec3 size = s.skeleton.grid.size;
  const auto occupied = occupancy(s.skeleton.grid, s.skeleton.points);
  REQUIRE(s.skeleton.radius.size() == s.skeleton.points.size());
  int blocks = 0, simple_non_ends = 0;
  for (const auto& p : s.skeleton.points) {
    bool block = true;
    for (int d = 1; d < 8; ++d)
      block &= occupied_at(size, occupied, p + glm::ivec3(d & 1, d >> 1 & 1, d >> 2 & 1));
    blocks += block;
    const bool end = degree(size, occupied, p) == 1;
    simple_non_ends += !end && is_simple_voxel(neighbourhood_mask(size, occupied, p));
  }
  CHECK(blocks == 0);
  CHECK(simple_non_ends == 0);
  CHECK(components26(size, occupied) == components26(size, s.solid.inside));
  CHECK(euler_characteristic(size, occupied) == euler_characteristic(size, s.solid.inside));
}

// ---- Shape frame ----

TEST_CASE("shape frame moves with a rotated, translated and scaled mesh") {
  const RawMesh mesh = shared("elephant.off");
  const ShapeFrame frame = compute_shape_frame(mesh);
  // The elephant's variances are clearly apart (no tie rule involved).
  CHECK(frame.spread[0] > 1.05 * frame.spread[1]);
  CHECK(frame.spread[1] > 1.05 * frame.spread[2]);
  std::mt19937 random(20240611);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (int trial = 0; trial < 3; ++trial) {
    const glm::vec3 axis = glm::normalize(glm::vec3(unit(random), unit(random), unit(random)));
    const float angle = 3.0f * unit(random);
    const float scale = 0.5f + 2.0f * (unit(random) + 1.0f);
    const glm::vec3 shift(10.0f * unit(random), 10.0f * unit(random), 10.0f * unit(random));
    const glm::mat4 transform = glm::scale(
        glm::rotate(glm::translate(glm::mat4(1.0f), shift), angle, axis), glm::vec3(scale));
    const ShapeFrame moved = compute_shape_frame(test::transformed(mesh, transform));
    const glm::dmat3 rotation = glm::dmat3(glm::rotate(glm::mat4(1.0f), angle, axis));
    const glm::dvec3 expected_origin = glm::dvec3(shift) + double(scale) * rotation * frame.origin;
    CHECK(glm::length(moved.origin - expected_origin) < 1e-6 * double(scale));
    for (int a = 0; a < 3; ++a) {
      CHECK(glm::length(moved.axes[a] - rotation * frame.axes[a]) < 1e-6);
      CHECK(moved.spread[a] ==
            doctest::Approx(double(scale) * scale * frame.spread[a]).epsilon(1e-6));
    }
    // The same grid in the moved frame.
    const VoxelGrid grid = make_voxel_grid(mesh, frame, 96);
    const VoxelGrid moved_grid = make_voxel_grid(test::transformed(mesh, transform), moved, 96);
    CHECK(moved_grid.size == grid.size);
    CHECK(moved_grid.voxel_size == doctest::Approx(scale * grid.voxel_size).epsilon(1e-6));
  }
}

TEST_CASE("voxels of a rotated mesh are the same voxels") {
  const RawMesh mesh = shared("elephant.off");
  const glm::mat4 transform = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(3, -2, 5)),
                                          2.1f, glm::normalize(glm::vec3(0.3f, -0.8f, 0.5f)));
  const Progress progress;
  const RawMesh moved = test::transformed(mesh, transform);
  const SolidVoxels a =
      voxelize_solid(mesh, make_voxel_grid(mesh, compute_shape_frame(mesh), 96), progress);
  const SolidVoxels b =
      voxelize_solid(moved, make_voxel_grid(moved, compute_shape_frame(moved), 96), progress);
  REQUIRE(a.grid.size == b.grid.size);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.inside.size(); ++i) differ += a.inside[i] != b.inside[i];
  CHECK(differ <= a.inside_count / 1000);
}

TEST_CASE("shape frame of a box follows its edges and is right-handed") {
  const ShapeFrame frame = compute_shape_frame(test::make_box({-1, -2, -3}, {3, 0, -2.5f}));
  CHECK(frame.origin.x == doctest::Approx(1.0));
  CHECK(frame.origin.y == doctest::Approx(-1.0));
  CHECK(frame.origin.z == doctest::Approx(-2.75));
  // Longest along x, then y, then z; a box has no skew, so the sign rule makes the largest
  // component positive.
  CHECK(glm::length(frame.axes[0] - glm::dvec3(1, 0, 0)) < 1e-9);
  CHECK(glm::length(frame.axes[1] - glm::dvec3(0, 1, 0)) < 1e-9);
  CHECK(glm::length(frame.axes[2] - glm::dvec3(0, 0, 1)) < 1e-9);
  CHECK(frame.spread[0] > frame.spread[1]);
  CHECK(frame.spread[1] > frame.spread[2]);
}

TEST_CASE("shape frame tie rules are deterministic for symmetric shapes") {
  // A cube: all three variances tie, so the world axes.
  const ShapeFrame cube = compute_shape_frame(test::make_box({0, 0, 0}, {1, 1, 1}));
  CHECK(glm::length(cube.axes[0] - glm::dvec3(1, 0, 0)) < 1e-9);
  CHECK(glm::length(cube.axes[1] - glm::dvec3(0, 1, 0)) < 1e-9);
  CHECK(glm::length(cube.axes[2] - glm::dvec3(0, 0, 1)) < 1e-9);
  // A cylinder along y: axis 0 along y, the tied cross-section axes from the world axes.
  const RawMesh cylinder = test::make_cylinder({0, -3, 0}, {0, 3, 0}, 1.0f, 64);
  const ShapeFrame c = compute_shape_frame(cylinder);
  CHECK(std::abs(std::abs(c.axes[0].y) - 1.0) < 1e-6);
  CHECK(glm::length(glm::cross(c.axes[1], glm::dvec3(1, 0, 0))) < 1e-6);
  CHECK(glm::determinant(c.axes) == doctest::Approx(1.0));
  // A three-armed star: in-plane variances tie and the third moment has three equal peaks.
  const ShapeFrame star = compute_shape_frame(test::make_three_armed_star(3.0f, 0.3f));
  CHECK(glm::determinant(star.axes) == doctest::Approx(1.0));
  const ShapeFrame again = compute_shape_frame(test::make_three_armed_star(3.0f, 0.3f));
  CHECK(again.axes == star.axes);
}

TEST_CASE("shape frame ignores duplicated triangles, duplicated vertices and degenerate ones") {
  const RawMesh mesh = shared("hand.off");
  RawMesh noisy = mesh;
  // A duplicate of triangle 0, a flipped duplicate of triangle 1 on copied vertices, and a
  // zero-area triangle.
  noisy.triangles.push_back(mesh.triangles[0]);
  const auto t1 = mesh.triangles[1];
  const int base = int(noisy.positions.size());
  for (int k = 0; k < 3; ++k)
    noisy.positions.push_back(mesh.positions[std::size_t(t1[std::size_t(k)])]);
  noisy.triangles.push_back({base, base + 2, base + 1});
  noisy.triangles.push_back({t1[0], t1[0], t1[1]});
  CHECK(distinct_triangles(noisy).size() == distinct_triangles(mesh).size());
  const ShapeFrame a = compute_shape_frame(mesh), b = compute_shape_frame(noisy);
  CHECK(glm::length(a.origin - b.origin) == doctest::Approx(0.0));
  CHECK(a.axes == b.axes);
}

// ---- Voxelization ----

TEST_CASE("voxelized box has the box's volume") {
  const RawMesh box = test::make_box({0.1f, -0.4f, 2.0f}, {2.1f, 0.9f, 2.7f});
  const SolidVoxels solid =
      voxelize_solid(box, make_voxel_grid(box, compute_shape_frame(box), 64), Progress{});
  CHECK(voxel_volume(solid) == doctest::Approx(2.0 * 1.3 * 0.7).epsilon(0.03));
  CHECK(solid.cavity_voxels_filled == 0);
  std::size_t counted = 0;
  for (auto v : solid.inside) counted += v;
  CHECK(counted == solid.inside_count);
}

TEST_CASE("voxelized cylinder has the cylinder's volume") {
  // Tilted, so that the grid meets it at an angle of the mesh's own choosing.
  const RawMesh cylinder = test::make_cylinder({-1, 0.5f, 2}, {2, 1.5f, 0}, 0.6f, 96);
  const SolidVoxels solid = voxelize_solid(
      cylinder, make_voxel_grid(cylinder, compute_shape_frame(cylinder), 96), Progress{});
  const double length = glm::length(glm::dvec3(3, 1, -2));
  // The 96-gon's area, not the circle's.
  const double section = 0.5 * 96 * 0.36 * std::sin(2 * kPi / 96);
  CHECK(voxel_volume(solid) == doctest::Approx(section * length).epsilon(0.03));
}

TEST_CASE("a cube with a flipped and a duplicated face voxelizes like the clean cube") {
  const RawMesh cube = test::make_box({0, 0, 0}, {1, 1, 1});
  RawMesh broken = cube;
  std::swap(broken.triangles[2][1], broken.triangles[2][2]);  // flipped
  broken.triangles.push_back(broken.triangles[5]);            // duplicated, shared vertices
  const auto t = cube.triangles[7];                           // duplicated, own vertices
  const int base = int(broken.positions.size());
  for (int k = 0; k < 3; ++k)
    broken.positions.push_back(cube.positions[std::size_t(t[std::size_t(k)])]);
  broken.triangles.push_back({base + 1, base, base + 2});
  const SolidVoxels clean =
      voxelize_solid(cube, make_voxel_grid(cube, compute_shape_frame(cube), 32), Progress{});
  const SolidVoxels fixed =
      voxelize_solid(broken, make_voxel_grid(broken, compute_shape_frame(broken), 32), Progress{});
  CHECK(fixed.grid.size == clean.grid.size);
  CHECK(fixed.inside == clean.inside);
  CHECK(clean.inside_count == 32u * 32u * 32u);
}

TEST_CASE("elephant with holes voxelizes to nearly the elephant's volume") {
  const Progress progress;
  const RawMesh whole = shared("elephant.off");
  const RawMesh holed = shared("elephant-with-holes.off");
  const SolidVoxels a =
      voxelize_solid(whole, make_voxel_grid(whole, compute_shape_frame(whole), 128), progress);
  const SolidVoxels b =
      voxelize_solid(holed, make_voxel_grid(holed, compute_shape_frame(holed), 128), progress);
  CHECK(voxel_volume(b) == doctest::Approx(voxel_volume(a)).epsilon(0.05));
  // And it is one solid, without stray pieces or tunnels from rays through the holes (the
  // elephant's own loops: trunk and tusks, tail and leg).
  CHECK(components26(b.grid.size, b.inside) == 1);
  CHECK(loops(b.grid.size, b.inside) <= loops(a.grid.size, a.inside) + 2);
}

TEST_CASE("an inverted box inside a box is filled") {
  const RawMesh outer = test::make_box({0, 0, 0}, {4, 3, 2});
  const RawMesh inner = test::inverted(test::make_box({1, 1, 0.5f}, {3, 2, 1.5f}));
  // As separate parts: their union.
  const RawMesh shells = test::append(outer, inner);
  const SolidVoxels two =
      voxelize_solid(shells, make_voxel_grid(shells, compute_shape_frame(shells), 64), Progress{});
  CHECK(voxel_volume(two) == doctest::Approx(24.0).epsilon(0.03));
  // Joined into one part by a zero-area sliver (no crossings of its own): the winding number
  // is 0 inside the inner box, an enclosed cavity, which is filled.
  RawMesh joined = shells;
  const int base = int(joined.positions.size());
  joined.positions.push_back({0, 0, 0});
  joined.positions.push_back({0.5f, 0.5f, 0.25f});
  joined.positions.push_back({1, 1, 0.5f});
  joined.triangles.push_back({base, base + 1, base + 2});
  const SolidVoxels one =
      voxelize_solid(joined, make_voxel_grid(joined, compute_shape_frame(joined), 64), Progress{});
  CHECK(voxel_volume(one) == doctest::Approx(24.0).epsilon(0.03));
  CHECK(double(one.cavity_voxels_filled) * std::pow(one.grid.voxel_size, 3) ==
        doctest::Approx(2.0).epsilon(0.05));
}

TEST_CASE("overlapping parts voxelize to their union") {
  // Three boxes crossing at the origin along x, y and z (a jack).
  const float l = 2.0f, w = 0.4f;
  RawMesh jack = test::make_box({-l, -w, -w}, {l, w, w});
  jack = test::append(std::move(jack), test::make_box({-w, -l, -w}, {w, l, w}));
  jack = test::append(std::move(jack), test::make_box({-w, -w, -l}, {w, w, l}));
  const SolidVoxels solid =
      voxelize_solid(jack, make_voxel_grid(jack, compute_shape_frame(jack), 80), Progress{});
  const double arm = 2 * l * 4 * w * w, core = 8 * w * w * w;
  CHECK(voxel_volume(solid) == doctest::Approx(3 * arm - 2 * core).epsilon(0.03));
  CHECK(components26(solid.grid.size, solid.inside) == 1);
  CHECK(solid.cavity_voxels_filled == 0);
  // Two tilted cylinders through each other at a corner: parity alone would leave their
  // common part (a Steinmetz solid, 16 r^3 / 3) empty and open to the outside.
  const float length = 3.0f, r = 0.4f;
  const RawMesh bent = test::make_bent_tube(length, r);
  const SolidVoxels tube =
      voxelize_solid(bent, make_voxel_grid(bent, compute_shape_frame(bent), 96), Progress{});
  const double section = 0.5 * 48 * r * r * std::sin(2 * kPi / 48);
  const double expected = 2 * section * (length + r) - 16.0 * r * r * r / 3.0;
  CHECK(voxel_volume(tube) == doctest::Approx(expected).epsilon(0.03));
  CHECK(loops(tube.grid.size, tube.inside) == 0);
}

TEST_CASE("a box's voxels from the triangles that reach it are the whole mesh's voxels") {
  // The hands' boxes (skeleton/fingers.cpp) rasterize only the triangles near them, with the
  // parts the whole mesh has: the same solid, on closed meshes, an open one (the winding number
  // decides near its holes) and overlapping parts.
  RawMesh jack = test::make_box({-2, -0.4f, -0.4f}, {2, 0.4f, 0.4f});
  jack = test::append(std::move(jack), test::make_box({-0.4f, -2, -0.4f}, {0.4f, 2, 0.4f}));
  const std::pair<const char*, RawMesh> meshes[] = {
      {"man.off", shared("man.off")},
      {"elephant-with-holes.off", shared("elephant-with-holes.off")},
      {"dino.off", shared("dino.off")},
      {"jack", jack}};
  for (const auto& [name, mesh] : meshes) {
    CAPTURE(name);
    const ShapeFrame frame = compute_shape_frame(mesh);
    const VoxelGrid body = make_voxel_grid(mesh, frame, 64);
    const VoxelSurface surface = voxel_surface(mesh);
    // Boxes of a tenth to a third of the body, at the corners, the middle and half outside.
    const glm::dvec3 extent = glm::dvec3(body.size) * body.voxel_size;
    const glm::dvec3 places[] = {{0.1, 0.1, 0.1}, {0.5, 0.5, 0.5}, {0.9, 0.2, 0.7},
                                 {0.3, 0.8, 0.4}, {1.0, 0.5, 0.0}, {0.5, 0.95, 0.5}};
    int solids = 0;
    for (std::size_t k = 0; k < std::size(places); ++k) {
      CAPTURE(k);
      VoxelGrid box;
      box.frame = frame;
      box.voxel_size = body.voxel_size / 3.0;
      const glm::dvec3 size = (0.1 + 0.05 * double(k)) * extent;
      box.local_min = body.local_min + places[k] * extent - 0.5 * size;
      box.size = glm::ivec3(glm::ceil(size / box.voxel_size));
      const SolidVoxels all = voxelize_solid(mesh, box, Progress{});
      const SolidVoxels near = voxelize_solid(surface, box, Progress{});
      CHECK(near.inside == all.inside);
      CHECK(near.inside_count == all.inside_count);
      CHECK(near.cavity_voxels_filled == all.cavity_voxels_filled);
      CHECK(near.stray_voxels_dropped == all.stray_voxels_dropped);
      solids += all.inside_count > 0;
    }
    // Not a run of empty boxes.
    CHECK(solids >= 2);
  }
}

// ---- Distance transform ----

TEST_CASE("distance transform equals brute force on a random solid") {
  std::mt19937 random(7);
  SolidVoxels solid;
  solid.grid.size = {13, 9, 11};
  solid.inside.resize(solid.grid.count());
  for (auto& v : solid.inside)
    v = std::uint8_t(random() % 100 < 85);  // mostly inside, so far apart
  const auto d = squared_distance_transform(solid, Progress{});
  const glm::ivec3 n = solid.grid.size;
  std::vector<glm::ivec3> outside;
  for (std::size_t i = 0; i < solid.inside.size(); ++i)
    if (!solid.inside[i]) outside.push_back(solid.grid.coordinates(i));
  for (std::size_t i = 0; i < solid.inside.size(); ++i) {
    const glm::ivec3 p = solid.grid.coordinates(i);
    std::uint32_t best = 0;
    if (solid.inside[i]) {
      // Beyond the grid counts as outside.
      best = ~0u;
      for (int a = 0; a < 3; ++a) {
        const auto below = std::uint32_t(p[a] + 1), above = std::uint32_t(n[a] - p[a]);
        best = std::min({best, below * below, above * above});
      }
      for (const auto& q : outside) {
        const glm::ivec3 e = p - q;
        best = std::min(best, std::uint32_t(e.x * e.x + e.y * e.y + e.z * e.z));
      }
    }
    REQUIRE(d[i] == best);
  }
}

TEST_CASE("distance transform of a voxelized box is the distance to its faces") {
  const RawMesh box = test::make_box({0, 0, 0}, {4, 2, 1});
  const SolidVoxels solid =
      voxelize_solid(box, make_voxel_grid(box, compute_shape_frame(box), 40), Progress{});
  const auto d = squared_distance_transform(solid, Progress{});
  const std::uint32_t deepest = *std::max_element(d.begin(), d.end());
  CHECK(deepest == 25u);  // 1 unit thick = 10 voxels: the middle two layers are 5 voxels in
}

// ---- Thinning ----

TEST_CASE("thinning a cylinder gives one curve along its axis with two end points") {
  const glm::vec3 a(-2, 1, 0.5f), b(3, 2, -1);
  const RawMesh cylinder = test::make_cylinder(a, b, 0.5f, 64);
  const Stages s = run_stages(cylinder, 96);
  check_thin_and_homotopic(s);
  const auto occupied = occupancy(s.skeleton.grid, s.skeleton.points);
  int ends = 0, junctions = 0;
  double farthest = 0.0;
  const glm::dvec3 axis = glm::normalize(glm::dvec3(b - a));
  for (const auto& p : s.skeleton.points) {
    const int n = degree(s.skeleton.grid.size, occupied, p);
    ends += n == 1;
    junctions += n > 2;
    const glm::dvec3 r = s.skeleton.grid.center_world(p) - glm::dvec3(a);
    farthest = std::max(farthest, glm::length(r - glm::dot(r, axis) * axis));
  }
  CHECK(ends == 2);
  CHECK(junctions == 0);
  CHECK(components26(s.skeleton.grid.size, occupied) == 1);
  CHECK(farthest <= 1.0 * s.skeleton.grid.voxel_size);
  // Most of the length: the medial axis of a flat-capped cylinder stops a radius short.
  CHECK(double(s.skeleton.points.size()) * s.skeleton.grid.voxel_size > 0.6 * glm::length(b - a));
  for (float r : s.skeleton.radius) CHECK(r == doctest::Approx(0.5).epsilon(0.15));
}

TEST_CASE("thinning a torus keeps exactly one loop") {
  const RawMesh torus = test::make_torus(2.0f, 0.6f);
  const Stages s = run_stages(torus, 80);
  check_thin_and_homotopic(s);
  const auto occupied = occupancy(s.skeleton.grid, s.skeleton.points);
  CHECK(loops(s.skeleton.grid.size, occupied) == 1);
  CHECK(count_end_points(s.skeleton) == 0);
}

TEST_CASE("thinning a bent tube and a three-armed star keeps one branch per arm") {
  const Stages bent = run_stages(test::make_bent_tube(3.0f, 0.4f), 80);
  check_thin_and_homotopic(bent);
  CHECK(count_end_points(bent.skeleton) == 2);
  const Stages star = run_stages(test::make_three_armed_star(3.0f, 0.35f), 96);
  check_thin_and_homotopic(star);
  CHECK(count_end_points(star.skeleton) == 3);
}

TEST_CASE("eight keeps two loops and knot keeps one") {
  const Stages eight = run_stages(shared("eight.off"), 96);
  check_thin_and_homotopic(eight);
  CHECK(loops(eight.skeleton.grid.size, occupancy(eight.skeleton.grid, eight.skeleton.points)) ==
        2);
  const Stages knot = run_stages(shared("knot.off"), 128);
  check_thin_and_homotopic(knot);
  CHECK(loops(knot.skeleton.grid.size, occupancy(knot.skeleton.grid, knot.skeleton.points)) == 1);
  CHECK(count_end_points(knot.skeleton) == 0);
}

TEST_CASE("every shared mesh thins to a thin curve per solid component, keeping its topology") {
  int meshes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::test_data_dir() / "meshes")) {
    if (entry.path().extension() != ".off") continue;
    ++meshes;
    CAPTURE(entry.path().filename().string());
    const Stages s = run_stages(shared(entry.path().filename().string()), 64);
    CHECK(s.solid.inside_count > 1000);
    CHECK(!s.skeleton.points.empty());
    check_thin_and_homotopic(s);
  }
  CHECK(meshes >=
        12);  // CGAL's data set as tests/test_data.cmake gathers it: an empty folder fails
}

TEST_CASE("every end-point rule and schedule keeps topology and thinness") {
  const RawMesh mesh = shared("elephant.off");
  for (auto schedule : {ThinningSchedule::one_at_a_time, ThinningSchedule::directional_passes})
    for (auto rule : {EndPointRule::every_end_point, EndPointRule::medial_end_point,
                      EndPointRule::persistent_end_point}) {
      CAPTURE(int(schedule));
      CAPTURE(int(rule));
      check_thin_and_homotopic(run_stages(mesh, 64, {schedule, rule}));
    }
}

TEST_CASE("persistent end points leave far fewer spurs than keeping every end point") {
  const RawMesh mesh = shared("elephant.off");
  ThinningOptions naive;
  naive.schedule = ThinningSchedule::one_at_a_time;
  naive.end_points = EndPointRule::every_end_point;
  const int naive_ends = count_end_points(run_stages(mesh, 128, naive).skeleton);
  const int ends = count_end_points(run_stages(mesh, 128).skeleton);
  CHECK(2 * ends < naive_ends);
  // Four legs, tail and trunk are not spurs: they stay.
  CHECK(ends >= 6);
}

TEST_CASE("directional passes keep the skeleton of a flat bar on its centre line") {
  // A plate-like bar: its medial surface is a sheet, which the curve skeleton must cross in
  // the middle, not along an edge.
  const float width = 1.5f, thickness = 0.3f;
  const RawMesh bar = test::make_box({0, 0, 0}, {4, width, thickness});
  auto mean_offset = [&](ThinningSchedule schedule) {
    ThinningOptions options;
    options.schedule = schedule;
    const Stages s = run_stages(bar, 96, options);
    double sum = 0.0;
    for (const auto& p : s.skeleton.points) {
      const glm::dvec3 c = s.skeleton.grid.center_world(p);
      sum += std::hypot(c.y - width / 2, c.z - thickness / 2);
    }
    return sum / double(s.skeleton.points.size()) / s.skeleton.grid.voxel_size;
  };
  const double centred = mean_offset(ThinningSchedule::directional_passes);
  CHECK(centred < 1.5);
  CHECK(mean_offset(ThinningSchedule::one_at_a_time) > 3 * centred);
}

TEST_CASE("two runs give identical skeletons") {
  const RawMesh mesh = shared("dino.off");
  const Stages a = run_stages(mesh, 80), b = run_stages(mesh, 80);
  CHECK(a.solid.inside == b.solid.inside);
  CHECK(a.distance == b.distance);
  CHECK(a.skeleton.points == b.skeleton.points);
  CHECK(a.skeleton.radius == b.skeleton.radius);
}

// Simple by definition, the slow way: labelled components of the neighbourhood.
bool simple_by_flood_fill(std::uint32_t m) {
  auto bit = [&](int i) { return (m >> i & 1u) != 0; };
  auto at = [](int x, int y, int z) { return (z + 1) * 9 + (y + 1) * 3 + (x + 1); };
  auto count = [&](bool object, bool six) {
    std::vector<int> label(27, 0);
    int components = 0;
    for (int i = 0; i < 27; ++i) {
      const int x = i % 3 - 1, y = i / 3 % 3 - 1, z = i / 9 - 1;
      const int l1 = std::abs(x) + std::abs(y) + std::abs(z);
      if (i == 13 || label[i] || bit(i) != object) continue;
      if (!object && l1 != 1) continue;  // background components must touch a face
      ++components;
      std::vector<int> stack{i};
      label[i] = components;
      while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              if (six && std::abs(dx) + std::abs(dy) + std::abs(dz) != 1) continue;
              const int qx = p % 3 - 1 + dx, qy = p / 3 % 3 - 1 + dy, qz = p / 9 - 1 + dz;
              if (std::abs(qx) > 1 || std::abs(qy) > 1 || std::abs(qz) > 1) continue;
              const int q = at(qx, qy, qz);
              const int ql1 = std::abs(qx) + std::abs(qy) + std::abs(qz);
              if (q == 13 || label[q] || bit(q) != object) continue;
              if (!object && ql1 > 2) continue;  // background paths stay in N18
              label[q] = components;
              stack.push_back(q);
            }
      }
    }
    return components;
  };
  return count(true, false) == 1 && count(false, true) == 1;
}

TEST_CASE("the simple-point test agrees with labelled components on random neighbourhoods") {
  std::mt19937 random(99);
  int disagreements = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const unsigned density = random() % 28;
    std::uint32_t m = 1u << 13;
    for (int i = 0; i < 27; ++i)
      if (random() % 27 < density) m |= 1u << i;
    disagreements += is_simple_voxel(m) != simple_by_flood_fill(m);
  }
  CHECK(disagreements == 0);
}

TEST_CASE("the simple-point test knows the textbook cases") {
  auto mask = [](std::initializer_list<glm::ivec3> offsets) {
    std::uint32_t m = 1u << 13;
    for (const auto& o : offsets) m |= 1u << ((o.z + 1) * 9 + (o.y + 1) * 3 + (o.x + 1));
    return m;
  };
  CHECK_FALSE(is_simple_voxel(mask({})));                           // isolated
  CHECK(is_simple_voxel(mask({{1, 0, 0}})));                        // end of a line
  CHECK_FALSE(is_simple_voxel(mask({{1, 0, 0}, {-1, 0, 0}})));      // middle of a line
  CHECK_FALSE(is_simple_voxel(mask({{1, 1, 1}, {-1, -1, -1}})));    // diagonal line
  CHECK(is_simple_voxel(mask({{1, 0, 0}, {1, 1, 0}})));             // corner of an L
  CHECK(is_simple_voxel(mask({{1, 0, 0}, {0, 1, 0}, {1, 1, 0}})));  // corner of a square
  // A ring around the centre in the z = 0 plane: removing the centre would make a tunnel.
  CHECK_FALSE(is_simple_voxel(mask({{1, 0, 0},
                                    {1, 1, 0},
                                    {0, 1, 0},
                                    {-1, 1, 0},
                                    {-1, 0, 0},
                                    {-1, -1, 0},
                                    {0, -1, 0},
                                    {1, -1, 0}})));
}

// ---- Cancellation ----

TEST_CASE("a set cancel flag stops every stage with Cancelled") {
  const RawMesh mesh = shared("armadillo.off");
  const VoxelGrid grid = make_voxel_grid(mesh, compute_shape_frame(mesh), 128);
  const SolidVoxels solid = voxelize_solid(mesh, grid, Progress{});
  const auto distance = squared_distance_transform(solid, Progress{});

  std::atomic<bool> cancel{true};
  Progress stopped;
  stopped.cancel_requested = &cancel;
  CHECK_THROWS_AS(voxelize_solid(mesh, grid, stopped), Cancelled);
  CHECK_THROWS_AS(squared_distance_transform(solid, stopped), Cancelled);
  CHECK_THROWS_AS(thin_to_curve_skeleton(solid, distance, stopped), Cancelled);

  // Cancelled from the first progress report on: each stage stops there, before the end of
  // its work (the last report it makes is short of done). How soon is a timing, printed by
  // bench_voxel_stages ("cancel latency"), never asserted here.
  auto stops_quickly = [&](auto&& stage) {
    std::atomic<bool> flag{false};
    float last_report = -1.0f;
    Progress progress;
    progress.cancel_requested = &flag;
    progress.on_update = [&](float fraction) {
      flag.store(true);
      last_report = fraction;
    };
    CHECK_THROWS_AS(stage(progress), Cancelled);
    REQUIRE(flag.load());
    CHECK(last_report < 1.0f);
  };
  stops_quickly([&](const Progress& p) { return voxelize_solid(mesh, grid, p); });
  stops_quickly([&](const Progress& p) { return squared_distance_transform(solid, p); });
  stops_quickly([&](const Progress& p) { return thin_to_curve_skeleton(solid, distance, p); });
}

}  // namespace
}  // namespace a3d
