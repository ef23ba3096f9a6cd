// The five panels and the menu, drawn each frame from AppState (Dear ImGui, immediate mode).
//
//   +---------------------------------------------------------------+
//   | menu bar                                                      |
//   +-----------+-----------------------------------+---------------+
//   | Outliner  | Viewport                          | Pipeline      |
//   |           |                                   |               |
//   +-----------+---------------------------+-------+---------------+
//   | Timeline                              | Log                   |
//   +---------------------------------------+-----------------------+
//   | status bar: the last message                                  |
//   +---------------------------------------------------------------+
#pragma once

#include "app/gui/app_state.h"
#include "engine/render/framebuffer.h"
#include "engine/render/scene_renderer.h"
#include "engine/render/skeleton_renderer.h"

#include <glm/mat4x4.hpp>

#include <optional>

namespace a3d {

// The file's own skeleton (View > Artist skeleton): a pink no other layer of the view uses
// (tests/app/image_check.cpp --artist looks for it).
inline constexpr glm::vec3 kArtistSkeletonColor{0.95f, 0.35f, 0.70f};

// What the 3D view's picture depends on besides what the renderers hold.
struct ViewportPicture {
  int width = 0, height = 0;
  glm::mat4 view{1.0f}, projection{1.0f};
  ViewportStyle style;
  SkeletonOverlayStyle overlays;
};
bool same_picture(const ViewportPicture& a, const ViewportPicture& b);

struct ViewportResources {
  SceneRenderer& renderer;
  SkeletonRenderer& skeleton_renderer;
  Framebuffer& framebuffer;
  int uploaded_revision;            // the document revision the renderer holds
  int uploaded_rig_revision;        // the rig revision the skeleton renderer holds
  int uploaded_pose_revision = -1;  // the animation's pose the renderers hold; -1: the rest pose
  // What the framebuffer shows. The same picture is not drawn again: on a software renderer it
  // is most of a frame's cost, and frames that only update a progress bar or a hover need not
  // pay it.
  std::optional<ViewportPicture> drawn;
  int pictures = 0;             // how many times it was rendered: a new one is a new frame to show
  int uploaded_highlight = -1;  // the part whose faces the renderer highlights; -1: none
};

void draw_main_window(AppState& state, ViewportResources& viewport, float frame_ms);

}  // namespace a3d
