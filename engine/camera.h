// The viewport's orbit camera: a target point, a distance and two angles, Y up.
//
// Plain math, no OpenGL: the viewport feeds it mouse deltas (Blender's middle-drag orbit,
// shift-middle pan, wheel zoom) and reads back view and projection matrices.
//
// The camera lives in the view's Y-up frame; a Z-up mesh is turned into it (up_axis.h's
// y_up_from) by view_matrix, so the mesh, its skeleton and picking stay in the mesh's own
// coordinates while the figure stands upright. The pose (target, angles) is in that frame.
#pragma once

#include "engine/raw_mesh.h"
#include "engine/up_axis.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string_view>

namespace a3d {

// Where an orbit camera is, as a project file stores it.
struct CameraPose {
  glm::vec3 target{0.0f};
  float distance = 3.0f;
  float yaw = 0.6f;
  float pitch = -0.35f;
};

class OrbitCamera {
 public:
  CameraPose pose() const { return {target_, distance_, yaw_, pitch_}; }
  void set_pose(const CameraPose& pose);
  // Orbits by pixel deltas; a full viewport width turns the view about half a turn.
  void orbit(float dx_pixels, float dy_pixels, float viewport_height);
  // Moves the target so the point under the cursor follows it.
  void pan(float dx_pixels, float dy_pixels, float viewport_height);
  // Positive steps move closer; each step scales the distance by a fixed factor.
  void zoom(float steps);
  // Looks at the box from the current direction, fitting it in view with a margin.
  void frame(const BoundingBox& box, float aspect);
  // Axis views (Blender's numpad 1, 3, 7): front looks along -Z, right along -X, top down Y.
  enum class View { kFront, kRight, kTop };
  void set_view(View view);
  // Which mesh axis is drawn up; call frame() after a change to look at the model again.
  void set_up_axis(UpAxis axis) { up_ = axis; }
  UpAxis up_axis() const { return up_; }

  glm::vec3 eye() const;  // eye and target in the view's Y-up frame
  glm::vec3 target() const { return target_; }
  float distance() const { return distance_; }
  // Mesh coordinates to eye coordinates (the up axis's turn, then the orbit's view).
  glm::mat4 view_matrix() const;
  // The view's Y-up frame to eye coordinates: for what is drawn upright whatever the mesh's
  // axes (the ground grid).
  glm::mat4 display_view_matrix() const;
  glm::mat4 projection_matrix(float aspect) const;
  float vertical_fov_radians() const { return fov_y_; }

 private:
  glm::vec3 target_{0.0f};
  float distance_ = 3.0f;
  float yaw_ = 0.6f;      // about +Y, 0 looks along -Z
  float pitch_ = -0.35f;  // negative looks down
  float fov_y_ = 0.7f;    // about 40 degrees
  float scene_radius_ = 1.0f;
  UpAxis up_ = UpAxis::kY;
};

// The axis views by name, as --view and the script's `view` spell them: "front", "right",
// "top"; parse_view gives none for any other name.
const char* view_name(OrbitCamera::View view);
std::optional<OrbitCamera::View> parse_view(std::string_view name);

}  // namespace a3d
