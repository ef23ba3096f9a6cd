// The command line: `animate3d [COMMAND] [ARGS]`.
//
// Commands that work without a window (info, --help, --version) run here to completion and
// give an exit code; `open` and no command at all give back the window the user asked for.
// One table (command_line_options) lists every command and option; the parser takes only
// what it lists and --help is printed from it.
#pragma once

#include "app/viewport_overlays.h"
#include "engine/camera.h"
#include "engine/error.h"
#include "engine/up_axis.h"

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace a3d {

// Exit codes every command shares.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,        // the command line itself is wrong
  kExitBadInput = 2,     // an input file cannot be read
  kExitCannotWrite = 3,  // an output cannot be written
  kExitInternal = 4,     // a bug: an error nothing handled (main's last resort)
  kExitCancelled = 5,    // the work was cancelled
};

// The exit code for an error of this kind: the one mapping from errors to exit codes.
int exit_code_for(ErrorKind kind);

// The dialog `open --dialog` shows at start (for screenshots).
enum class StartDialog { kRecord, kSaveAs, kPreferences };
// "record", "save-as", "preferences"
const char* start_dialog_name(StartDialog dialog);
std::optional<StartDialog> parse_start_dialog(std::string_view name);

// One command (`rig`, `anim joints`) or one of its options, as the parser takes it and --help
// prints it.
struct CommandLineCommand {
  std::string name;      // as typed after `animate3d`: "rig", "anim joints"; "" for none
  std::string synopsis;  // what follows `animate3d `: "rig MESH [options]"
  std::string help;
};
struct CommandLineOption {
  // The commands that take it, separated by '|' ("library match|library rig"); a group's
  // name ("library") lends it to every command of the group. Printed after the first.
  std::string commands;
  std::string name;   // "--frames"
  std::string alias;  // another spelling ("--out" for "-o"); empty: none
  std::string value;  // its value's placeholder ("N"); empty: a flag
  std::string help;
  std::string default_text;  // what the code uses when it is not given; empty: nothing to say
};
const std::vector<CommandLineCommand>& command_line_commands();
const std::vector<CommandLineOption>& command_line_options();
// Whether `command` takes `option` (by its name or its alias).
bool takes_option(std::string_view command, std::string_view option);
// The help of every command, or of one command or group ("anim"); empty for an unknown one.
std::string usage_text(std::string_view command = {});

struct GuiRequest {
  std::optional<std::filesystem::path> file;        // none: the bundled sample
  std::optional<std::filesystem::path> screenshot;  // render, save this PNG, exit
  bool rig = false;            // run the skeleton pipeline as soon as the mesh is open
  bool viewport_only = false;  // the screenshot shows the 3D view alone, not the panels
  std::vector<std::filesystem::path> graphs;  // line graphs (OBJ) drawn beside the model
  // Viewport overlays to show from the start, the others hidden; empty keeps the defaults.
  std::vector<Overlay> overlays;
  std::string select;  // the joint to select once the rig is done (needs `rig`); empty: none
  std::optional<OrbitCamera::View> view;  // start from an axis view; none: the default
  std::optional<UpAxis> up;  // the mesh's up axis; none: the project's, the file's or the guess
  // A rig read from files instead of the pipeline; both or neither. The bundled sample brings
  // its own when none is named.
  std::optional<std::filesystem::path> skel, weights;
  bool file_rig = false;  // the file's own skeleton, weights and clips (animation/file_rig.h)
  std::optional<std::filesystem::path> anim;  // a clip to play (needs a rig: files or --rig)
  std::optional<double> frame;                // start at this frame; a screenshot shows it
  bool pause = false;                         // start paused
  // User actions to run, one a line (app/gui/script.h); the window exits after the last.
  std::optional<std::filesystem::path> script;
  int frames = 3;                          // frames rendered before the screenshot
  std::optional<double> autosave_seconds;  // overrides settings.json (tests; 0: off)
  std::optional<StartDialog> dialog;       // open that dialog at start (for screenshots)
  int width = 1600;
  int height = 960;
};

// `animate3d render`: a video recorded off screen (needs an OpenGL context, so main runs it).
struct RenderRequest {
  std::filesystem::path input;  // a mesh or a project package (.a3dproj)
  std::filesystem::path output;
  std::optional<int> width, height;            // default: the project's, else 1280x720
  std::optional<double> frame_rate;            // default: the clip's or project's, else 24
  std::optional<int> first_frame, last_frame;  // --frames A:B, inclusive
  std::optional<std::string> codec;
  std::optional<int> quality;
  std::optional<std::filesystem::path> skel, weights, anim;  // a bare mesh's rig and clip
  bool skeleton = false;                                     // draw the control skeleton
  bool dual_quaternion = false;                              // skinning method
  std::optional<OrbitCamera::View> view;                     // none: the default three-quarter view
  std::optional<UpAxis> up;  // none: the project's, the file's or the shape's guess
};

// A bare mesh's turntable runs over frames 1 to this when --frames does not say.
constexpr int kTurntableLastFrame = 120;

using CommandLineOutcome = std::variant<int, GuiRequest, RenderRequest>;

// Records what `render` asked for and returns an exit code, throwing a3d::Error as every
// command does. It needs an OpenGL context, so it lives with the window (app/gui's run_render)
// and main passes it in.
using RenderRunner =
    std::function<int(const RenderRequest& request, std::ostream& out, std::ostream& err)>;

// `args` excludes the program name. Every command, `render` included when `render` is given,
// runs inside the one mapping from errors to messages and exit codes: an a3d::Error by its
// kind, anything else as an internal error (4). Without `render`, a render command gives its
// parsed request back.
CommandLineOutcome run_command_line(const std::vector<std::string>& args, std::ostream& out,
                                    std::ostream& err, const RenderRunner& render = {});

std::string version_string();

}  // namespace a3d
