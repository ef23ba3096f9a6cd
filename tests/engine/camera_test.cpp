#include "engine/camera.h"

#include <doctest/doctest.h>
#include <cmath>
#include <glm/glm.hpp>

namespace a3d {
namespace {

// Where a world point lands in normalised device coordinates.
glm::vec3 project(const OrbitCamera& camera, float aspect, glm::vec3 point) {
  const glm::vec4 clip =
      camera.projection_matrix(aspect) * camera.view_matrix() * glm::vec4(point, 1.0f);
  return glm::vec3(clip) / clip.w;
}

}  // namespace

TEST_CASE("frame all puts every corner of the box inside the view, for wide and tall viewports") {
  const BoundingBox box{{-2.0f, 0.0f, -1.0f}, {3.0f, 4.0f, 0.5f}};
  for (const float aspect : {0.5f, 1.0f, 2.2f}) {
    OrbitCamera camera;
    camera.orbit(137.0f, -41.0f, 800.0f);
    camera.frame(box, aspect);
    for (int corner = 0; corner < 8; ++corner) {
      const glm::vec3 p((corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                        (corner & 4) ? box.max.z : box.min.z);
      const glm::vec3 ndc = project(camera, aspect, p);
      CAPTURE(aspect);
      CAPTURE(corner);
      CHECK(std::abs(ndc.x) < 1.0f);
      CHECK(std::abs(ndc.y) < 1.0f);
      CHECK(ndc.z > -1.0f);
      CHECK(ndc.z < 1.0f);
    }
  }
}

TEST_CASE("orbiting keeps the target and the distance") {
  OrbitCamera camera;
  camera.frame({{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}}, 1.5f);
  const glm::vec3 target = camera.target();
  const float distance = camera.distance();
  camera.orbit(250.0f, 90.0f, 600.0f);
  CHECK(glm::length(camera.eye() - target) == doctest::Approx(distance).epsilon(1e-4));
  CHECK(glm::length(camera.target() - target) < 1e-6f);
}

TEST_CASE("orbiting never flips over the pole, so up stays up") {
  OrbitCamera camera;
  camera.orbit(0.0f, 100000.0f, 600.0f);
  const glm::mat4 view = camera.view_matrix();
  CHECK(std::isfinite(view[0][0]));
  const glm::vec3 up(view[0][1], view[1][1], view[2][1]);
  CHECK(up.y > 0.0f);
}

TEST_CASE("panning moves the target with the cursor and keeps the view direction") {
  OrbitCamera camera;
  camera.frame({{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}}, 1.0f);
  const glm::vec3 direction = glm::normalize(camera.target() - camera.eye());
  const glm::vec3 before = project(camera, 1.0f, camera.target());
  camera.pan(100.0f, 0.0f, 600.0f);
  CHECK(glm::length(glm::normalize(camera.target() - camera.eye()) - direction) < 1e-5f);
  // Dragging right carries the scene right: the old target now sits right of the centre.
  CHECK(before.x == doctest::Approx(0.0f).epsilon(1e-5));
  CHECK(project(camera, 1.0f, glm::vec3(0.0f)).x > 0.1f);
}

TEST_CASE("wheel zoom moves closer for positive steps and back again for negative ones") {
  OrbitCamera camera;
  camera.frame({{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}}, 1.0f);
  const float distance = camera.distance();
  camera.zoom(3.0f);
  CHECK(camera.distance() < distance);
  camera.zoom(-3.0f);
  CHECK(camera.distance() == doctest::Approx(distance).epsilon(1e-4));
}

TEST_CASE("the axis views look along the axes Blender's numpad uses") {
  OrbitCamera camera;
  camera.set_view(OrbitCamera::View::kFront);
  CHECK(glm::normalize(camera.eye() - camera.target()).z == doctest::Approx(1.0f));
  camera.set_view(OrbitCamera::View::kRight);
  CHECK(glm::normalize(camera.eye() - camera.target()).x == doctest::Approx(1.0f));
  camera.set_view(OrbitCamera::View::kTop);
  CHECK(glm::normalize(camera.eye() - camera.target()).y > 0.99f);
}

}  // namespace a3d

namespace a3d {

TEST_CASE("a Z-up mesh stands upright: its +Z is the screen's up, its -Y faces a front view") {
  // A figure 2 tall along Z, as Blender keeps it.
  const BoundingBox box{{-0.3f, -0.2f, 0.0f}, {0.3f, 0.2f, 2.0f}};
  OrbitCamera camera;
  camera.set_up_axis(UpAxis::kZ);
  camera.set_view(OrbitCamera::View::kFront);
  camera.frame(box, 1.0f);
  const glm::vec3 feet = project(camera, 1.0f, {0.0f, 0.0f, 0.0f});
  const glm::vec3 head = project(camera, 1.0f, {0.0f, 0.0f, 2.0f});
  CHECK(head.y - feet.y > 1.0f);  // tall on screen, head above the feet
  CHECK(std::abs(head.x - feet.x) < 1e-4f);
  // Blender's front view (numpad 1) looks along +Y: a point at -Y is nearer the eye.
  CHECK(project(camera, 1.0f, {0.0f, -0.2f, 1.0f}).z < project(camera, 1.0f, {0.0f, 0.2f, 1.0f}).z);
  // +X is to the right, as in a Y-up front view.
  CHECK(project(camera, 1.0f, {0.3f, 0.0f, 1.0f}).x > 0.0f);
  // Every corner of the turned box is in view.
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                      (corner & 4) ? box.max.z : box.min.z);
    const glm::vec3 ndc = project(camera, 1.0f, p);
    CHECK(std::abs(ndc.x) < 1.0f);
    CHECK(std::abs(ndc.y) < 1.0f);
  }
  // The same view with Y up lays the figure on its back: it is short on screen.
  OrbitCamera lying;
  lying.set_view(OrbitCamera::View::kFront);
  lying.frame(box, 1.0f);
  CHECK(std::abs(project(lying, 1.0f, {0, 0, 2}).y - project(lying, 1.0f, {0, 0, 0}).y) < 0.6f);
}

TEST_CASE("the display frame is the mesh frame turned: grid and mesh agree") {
  OrbitCamera camera;
  camera.set_up_axis(UpAxis::kZ);
  camera.orbit(80.0f, 30.0f, 600.0f);
  const glm::vec3 mesh_point(0.4f, -0.7f, 1.3f);
  const glm::vec4 a = camera.view_matrix() * glm::vec4(mesh_point, 1.0f);
  const glm::vec4 b =
      camera.display_view_matrix() * glm::vec4(y_up_from(UpAxis::kZ, mesh_point), 1.0f);
  CHECK(glm::length(glm::vec3(a - b)) < 1e-5f);
}

}  // namespace a3d
