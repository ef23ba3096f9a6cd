#include "engine/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace a3d {
namespace {
constexpr float kPi = 3.14159265358979f;
constexpr float kMaxPitch = 0.5f * kPi - 0.01f;  // stay off the pole so "up" stays defined
}  // namespace

void OrbitCamera::set_pose(const CameraPose& pose) {
  target_ = pose.target;
  distance_ = std::max(pose.distance, 1e-6f);
  scene_radius_ = std::max(scene_radius_, distance_ * 1e-3f);
  yaw_ = pose.yaw;
  pitch_ = std::clamp(pose.pitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::orbit(float dx_pixels, float dy_pixels, float viewport_height) {
  const float radians_per_pixel = kPi / std::max(viewport_height, 1.0f);
  yaw_ -= dx_pixels * radians_per_pixel;
  pitch_ = std::clamp(pitch_ - dy_pixels * radians_per_pixel, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(float dx_pixels, float dy_pixels, float viewport_height) {
  // World units per pixel at the target's depth, so the grabbed point stays under the cursor.
  const float units_per_pixel =
      2.0f * distance_ * std::tan(0.5f * fov_y_) / std::max(viewport_height, 1.0f);
  const glm::mat4 view = display_view_matrix();
  const glm::vec3 right(view[0][0], view[1][0], view[2][0]);
  const glm::vec3 up(view[0][1], view[1][1], view[2][1]);
  target_ += (-dx_pixels * right + dy_pixels * up) * units_per_pixel;
}

void OrbitCamera::zoom(float steps) {
  distance_ *= std::pow(0.85f, steps);
  distance_ = std::clamp(distance_, 1e-4f * scene_radius_, 1e3f * scene_radius_);
}

void OrbitCamera::frame(const BoundingBox& mesh_box, float aspect) {
  // The box in the view's frame: the turn permutes axes (and flips one), so a box stays a box.
  const glm::vec3 a = y_up_from(up_, mesh_box.min), b = y_up_from(up_, mesh_box.max);
  const BoundingBox box{glm::min(a, b), glm::max(a, b)};
  scene_radius_ = std::max(0.5f * box.diagonal(), 1e-6f);
  target_ = box.center();
  // The closest distance at which every corner of the box is inside the view from the
  // current direction (a bounding sphere would leave the model small on screen).
  const float tan_y = std::tan(0.5f * fov_y_), tan_x = tan_y * std::max(aspect, 1e-3f);
  const glm::mat4 view = glm::lookAt(
      glm::vec3(0.0f), eye() - target_ == glm::vec3(0.0f) ? glm::vec3(0, 0, -1) : target_ - eye(),
      glm::vec3(0.0f, 1.0f, 0.0f));
  float needed = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? box.max.x : box.min.x, (corner & 2) ? box.max.y : box.min.y,
                      (corner & 4) ? box.max.z : box.min.z);
    const glm::vec3 c =
        glm::vec3(view * glm::vec4(p - target_, 0.0f));  // x right, y up, z towards the eye
    needed = std::max({needed, c.z + std::abs(c.x) / tan_x, c.z + std::abs(c.y) / tan_y});
  }
  distance_ = std::max(1.08f * needed, 1e-5f);
}

void OrbitCamera::set_view(View view) {
  switch (view) {
    case View::kFront:
      yaw_ = 0.0f;
      pitch_ = 0.0f;
      break;
    case View::kRight:
      yaw_ = 0.5f * kPi;
      pitch_ = 0.0f;
      break;
    case View::kTop:
      yaw_ = 0.0f;
      pitch_ = -kMaxPitch;
      break;
  }
}

glm::vec3 OrbitCamera::eye() const {
  // yaw 0, pitch 0 puts the eye on +Z looking along -Z (OpenGL's default front).
  const glm::vec3 offset(std::sin(yaw_) * std::cos(pitch_), -std::sin(pitch_),
                         std::cos(yaw_) * std::cos(pitch_));
  return target_ + distance_ * offset;
}

glm::mat4 OrbitCamera::display_view_matrix() const {
  return glm::lookAt(eye(), target_, glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::mat4 OrbitCamera::view_matrix() const {
  return display_view_matrix() * y_up_from(up_);
}

glm::mat4 OrbitCamera::projection_matrix(float aspect) const {
  const float near_plane = std::max(distance_ - 2.0f * scene_radius_, distance_ * 0.01f);
  const float far_plane = distance_ + 4.0f * scene_radius_;
  return glm::perspective(fov_y_, std::max(aspect, 1e-3f), near_plane, far_plane);
}

const char* view_name(OrbitCamera::View view) {
  switch (view) {
    case OrbitCamera::View::kFront:
      return "front";
    case OrbitCamera::View::kRight:
      return "right";
    case OrbitCamera::View::kTop:
      return "top";
  }
  return "front";
}

std::optional<OrbitCamera::View> parse_view(std::string_view name) {
  for (OrbitCamera::View view :
       {OrbitCamera::View::kFront, OrbitCamera::View::kRight, OrbitCamera::View::kTop})
    if (name == view_name(view)) return view;
  return std::nullopt;
}

}  // namespace a3d
