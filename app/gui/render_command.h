// `animate3d render`: records an AVI with no window on screen, through the off-screen context
// of app/gui/render_context.h (a hidden GLFW window under X, EGL without a display).
#pragma once

#include "app/cli/cli.h"

namespace a3d {

// Returns an ExitCode; progress and the result go to stdout, problems to stderr.
int run_render(const RenderRequest& request);

}  // namespace a3d
