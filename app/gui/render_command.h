// `animate3d render`: records an AVI with no window on screen, through the off-screen context
// of app/gui/render_context.h (a hidden GLFW window under X, EGL without a display).
#pragma once

#include "app/cli/cli.h"

#include <iosfwd>

namespace a3d {

// The RenderRunner main gives run_command_line: returns kExitOk with the result line on `out`
// and warnings and progress on `err`; throws a3d::Error for the rest: the input's own errors
// (bad input), an output, FFmpeg or OpenGL that cannot be had (cannot write), Ctrl-C or TERM
// while recording (cancelled, with nothing left under the output's name).
int run_render(const RenderRequest& request, std::ostream& out, std::ostream& err);

}  // namespace a3d
