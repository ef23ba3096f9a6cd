// The viewport's hand tools as plain geometry (no OpenGL, no ImGui), so they are tested
// without a window: picking joints and bones on screen, and the rotation gizmo's rings.
//
// Screen coordinates are pixels from the viewport's top-left corner, y down, as the pointer
// gives them.
#pragma once

#include <array>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

namespace a3d {

struct ScreenProjector {
  glm::mat4 view_projection{1.0f};
  glm::vec2 size{1.0f};
  // None behind the camera.
  std::optional<glm::vec2> project(const glm::vec3& world) const;
  // The world point on the plane through `anchor` facing the camera that lies under `screen`
  // (how a joint dragged in the view plane follows the pointer).
  glm::vec3 unproject_on_plane(glm::vec2 screen, const glm::vec3& anchor) const;
};

// The joint under the pointer: the nearest joint within `joint_radius` pixels, else the bone
// (parent to child) nearest within `bone_radius` pixels, which selects the joint that drives
// it (its parent), as the skeleton is drawn lit from there. -1 when nothing is near.
int pick_joint(const ScreenProjector& projector, const std::vector<glm::vec3>& joints,
               const std::vector<int>& parents, glm::vec2 pointer, float joint_radius = 10.0f,
               float bone_radius = 6.0f);

// The triangle under the pointer: the nearest of `triangles` (corners in `positions`) that the
// ray from the camera through `pointer` crosses in front of the camera, either side facing
// it; -1 when the ray misses them all. Visits every triangle (a hover is a ray a frame).
int pick_triangle(const ScreenProjector& projector, const std::vector<glm::vec3>& positions,
                  const std::vector<std::array<int, 3>>& triangles, glm::vec2 pointer);

// The gizmo: one ring per axis about `centre`, a circle of `radius` (world units) in the
// plane perpendicular to axes[i].
struct GizmoRings {
  glm::vec3 centre{0.0f};
  float radius = 1.0f;
  glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  static constexpr int kSegments = 64;
  // The ring's outline on screen (points behind the camera left out).
  std::vector<glm::vec2> outline(const ScreenProjector& projector, int axis) const;
  // The ring nearest the pointer within `tolerance` pixels, or -1.
  int hit(const ScreenProjector& projector, glm::vec2 pointer, float tolerance = 7.0f) const;
};

// The world radius that shows as `pixels` at `centre` (the gizmo keeps its size on screen).
float world_size_of_pixels(const glm::mat4& view, float vertical_fov, float viewport_height,
                           const glm::vec3& centre, float pixels);

// The pointer's angle about the centre's picture, radians (for the drag's start and now).
float pointer_angle(const ScreenProjector& projector, const glm::vec3& centre, glm::vec2 pointer);

// The turn about `axis` a drag from angle `from` to `to` means: the pointer going round the
// ring's picture turns the joint the same way round as seen, whichever way the axis faces.
double ring_drag_turn(const glm::mat4& view, const glm::vec3& axis, float from, float to);

}  // namespace a3d
