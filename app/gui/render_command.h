// `animate3d render`: records an AVI with no window on screen (a hidden one holds the OpenGL
// context; on a machine without a display, run it under xvfb-run).
#pragma once

#include "app/cli.h"

namespace a3d {

// Returns an ExitCode; progress and the result go to stdout, problems to stderr.
int run_render(const RenderRequest& request);

}  // namespace a3d
