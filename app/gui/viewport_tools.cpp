#include "app/gui/viewport_tools.h"

#include "engine/mesh_queries.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

namespace a3d {
namespace {

constexpr float kPi = 3.14159265358979f;

glm::vec3 perpendicular(glm::vec3 d) {
  const glm::vec3 helper = std::abs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(d, helper));
}

}  // namespace

std::optional<glm::vec2> ScreenProjector::project(const glm::vec3& world) const {
  const glm::vec4 clip = view_projection * glm::vec4(world, 1.0f);
  if (clip.w <= 1e-6f) return std::nullopt;
  const glm::vec2 ndc(clip.x / clip.w, clip.y / clip.w);
  return glm::vec2((ndc.x * 0.5f + 0.5f) * size.x, (0.5f - ndc.y * 0.5f) * size.y);
}

glm::vec3 ScreenProjector::unproject_on_plane(glm::vec2 screen, const glm::vec3& anchor) const {
  const glm::mat4 inverse = glm::inverse(view_projection);
  const glm::vec2 ndc(screen.x / size.x * 2.0f - 1.0f, 1.0f - screen.y / size.y * 2.0f);
  glm::vec4 near_point = inverse * glm::vec4(ndc, -1.0f, 1.0f);
  glm::vec4 far_point = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  const glm::vec3 a = glm::vec3(near_point) / near_point.w;
  const glm::vec3 b = glm::vec3(far_point) / far_point.w;
  // The plane faces the camera: a perspective's clip w is the depth along the view, so its
  // row of the matrix is the view direction in world coordinates.
  const glm::vec3 normal = glm::normalize(
      glm::vec3(view_projection[0][3], view_projection[1][3], view_projection[2][3]));
  const glm::vec3 direction = b - a;
  const float denominator = glm::dot(direction, normal);
  if (std::abs(denominator) < 1e-12f) return anchor;
  const float t = glm::dot(anchor - a, normal) / denominator;
  return a + t * direction;
}

int pick_joint(const ScreenProjector& projector, const std::vector<glm::vec3>& joints,
               const std::vector<int>& parents, glm::vec2 pointer, float joint_radius,
               float bone_radius) {
  std::vector<std::optional<glm::vec2>> screen;
  screen.reserve(joints.size());
  for (const glm::vec3& joint : joints) screen.push_back(projector.project(joint));
  int best = -1;
  float best_distance = joint_radius;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (!screen[j]) continue;
    const float d = glm::length(*screen[j] - pointer);
    if (d <= best_distance) {
      best = int(j);
      best_distance = d;
    }
  }
  if (best >= 0) return best;
  best_distance = bone_radius;
  for (std::size_t j = 0; j < joints.size() && j < parents.size(); ++j) {
    const int parent = parents[j];
    if (parent < 0 || !screen[j] || !screen[std::size_t(parent)]) continue;
    const float d = distance_to_segment(pointer, *screen[std::size_t(parent)], *screen[j]);
    if (d <= best_distance) {
      best = parent;
      best_distance = d;
    }
  }
  return best;
}

int pick_triangle(const ScreenProjector& projector, const std::vector<glm::vec3>& positions,
                  const std::vector<std::array<int, 3>>& triangles, glm::vec2 pointer) {
  // The ray between the pointer's points on the near and far planes, in world coordinates.
  const glm::mat4 inverse = glm::inverse(projector.view_projection);
  const glm::vec2 ndc(pointer.x / projector.size.x * 2.0f - 1.0f,
                      1.0f - pointer.y / projector.size.y * 2.0f);
  const glm::vec4 near_point = inverse * glm::vec4(ndc, -1.0f, 1.0f);
  const glm::vec4 far_point = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  if (std::abs(near_point.w) < 1e-12f || std::abs(far_point.w) < 1e-12f) return -1;
  const glm::vec3 origin = glm::vec3(near_point) / near_point.w;
  const glm::vec3 direction = glm::vec3(far_point) / far_point.w - origin;
  // t in [0, 1] runs from the near plane to the far one.
  int best = -1;
  float best_t = 1.0f;
  const int count = int(positions.size());
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const std::array<int, 3>& t = triangles[f];
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= count || t[1] >= count || t[2] >= count)
      continue;
    // 1e-20: a ray running along the triangle misses it.
    const auto hit =
        ray_triangle_hit(origin, direction, positions[std::size_t(t[0])],
                         positions[std::size_t(t[1])], positions[std::size_t(t[2])], 1e-20f);
    if (hit && hit->t >= 0.0f && hit->t < best_t) {
      best_t = hit->t;
      best = int(f);
    }
  }
  return best;
}

std::vector<glm::vec2> GizmoRings::outline(const ScreenProjector& projector, int axis) const {
  const glm::vec3 n = glm::normalize(axes[axis]);
  const glm::vec3 u = perpendicular(n), v = glm::cross(n, u);
  std::vector<glm::vec2> points;
  points.reserve(kSegments + 1);
  for (int i = 0; i <= kSegments; ++i) {
    const float a = 2.0f * kPi * float(i) / float(kSegments);
    if (auto p = projector.project(centre + radius * (std::cos(a) * u + std::sin(a) * v)))
      points.push_back(*p);
  }
  return points;
}

int GizmoRings::hit(const ScreenProjector& projector, glm::vec2 pointer, float tolerance) const {
  int best = -1;
  float best_distance = tolerance;
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<glm::vec2> points = outline(projector, axis);
    for (std::size_t i = 1; i < points.size(); ++i) {
      const float d = distance_to_segment(pointer, points[i - 1], points[i]);
      if (d < best_distance) {
        best = axis;
        best_distance = d;
      }
    }
  }
  return best;
}

float world_size_of_pixels(const glm::mat4& view, float vertical_fov, float viewport_height,
                           const glm::vec3& centre, float pixels) {
  const float depth = std::max(-(view * glm::vec4(centre, 1.0f)).z, 1e-4f);
  return pixels * 2.0f * depth * std::tan(vertical_fov * 0.5f) / std::max(viewport_height, 1.0f);
}

float pointer_angle(const ScreenProjector& projector, const glm::vec3& centre, glm::vec2 pointer) {
  const glm::vec2 c = projector.project(centre).value_or(projector.size * 0.5f);
  // y down on screen: the angle is measured counter-clockwise as seen.
  return std::atan2(-(pointer.y - c.y), pointer.x - c.x);
}

double ring_drag_turn(const glm::mat4& view, const glm::vec3& axis, float from, float to) {
  double turn = double(to) - double(from);
  while (turn > kPi) turn -= 2.0 * kPi;
  while (turn < -kPi) turn += 2.0 * kPi;
  // Counter-clockwise on screen is a positive turn about an axis pointing at the viewer.
  const float facing = (glm::mat3(view) * axis).z;
  return facing >= 0.0f ? turn : -turn;
}

}  // namespace a3d
