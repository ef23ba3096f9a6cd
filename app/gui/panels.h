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

namespace a3d {

struct ViewportResources {
  SceneRenderer& renderer;
  SkeletonRenderer& skeleton_renderer;
  Framebuffer& framebuffer;
  int uploaded_revision;            // the document revision the renderer holds
  int uploaded_rig_revision;        // the rig revision the skeleton renderer holds
  int uploaded_pose_revision = -1;  // the animation's pose the renderers hold; -1: the rest pose
};

void draw_main_window(AppState& state, ViewportResources& viewport, float frame_ms);

}  // namespace a3d
