// Scripts of user actions: `animate3d open MESH --script FILE` runs them in the real window,
// one command a line, so tests (and the user guide's pictures) drive the GUI as a user would.
//
//   # a comment; blank lines are skipped
//   OPERATOR [WORDS]         any operator of the window (operators.h: `insert-key [JOINT|all]`,
//                            `delete-joint [JOINT]`, `save-as FILE.a3dproj`, `record FILE.avi`,
//                            ...; docs/user-guide.md lists them), run as its menu item
//                            runs it, refused where its poll refuses it; `key` is an
//                            alias of `insert-key`, `rename` of `rename-joint`, `rest` of
//                            `rest-pose`
//   wait                     until the rig, any weights, the parts being found and a
//                            recording are done
//   body-parts P[,P...]|auto the body the next rig uses (the Parts list's checkboxes), or the
//                            automatic rule (its Automatic button)
//   hover-part P|none        highlight part P in the viewport, as hovering its row does
//   screenshot FILE [viewport]  save a PNG of the window (or the 3D view alone)
//   idle N                   let the window draw N frames
//   frame-times start | frame-times save FILE   record each frame's time (ms), for benchmarks
//   print-log                the log's lines since the last print-log, on stdout
//   pacing interactive|continuous  draw as the window does for a user (only what changed, a
//                            job's progress a few times a second), or on every pass (the default)
//   quit                     end the script (and the window)
//   expect joints N | keys JOINT N | frame N | selected JOINT|none | parent JOINT PARENT|none
//          | rotation JOINT X Y Z | position JOINT X Y Z | undo NAME...
//          | parts N | part-role P body|accessory|prop | part-bone P JOINT|none
//   (lines about parts wait until the parts are found for the body list the next rig uses)
//
// Every line is checked before the first runs: an unknown command or a wrong number of
// arguments is an error naming the file and line. At run time a command the app refuses, or
// an expect that does not hold, stops the script with the same kind of message. Commands call
// the functions the panels call (application.h).
#pragma once

#include "app/gui/app_state.h"
#include "engine/error.h"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace a3d {

class ScriptError : public Error {
 public:
  explicit ScriptError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

struct ScriptLine {
  int number = 0;  // 1-based, in the file
  std::vector<std::string> words;
};

struct Script {
  std::filesystem::path file;
  std::vector<ScriptLine> lines;
};

// Throws ScriptError ("FILE:LINE: ...") for a bad line.
Script parse_script(const std::string& text, const std::filesystem::path& file);
Script read_script(const std::filesystem::path& file);  // also for an unreadable file

// What the window must do for the script next.
struct ScriptAction {
  enum class Kind { kNone, kScreenshot, kQuit, kFailed } kind = Kind::kNone;
  std::filesystem::path file;  // the screenshot's
  bool viewport_only = false;
  std::string message;            // why it failed: "FILE:LINE: ..."
  bool waiting_for_jobs = false;  // a `wait` for the rig or weights: nothing new to draw
};

class ScriptRunner {
 public:
  explicit ScriptRunner(Script script) : script_(std::move(script)) {}
  // Runs lines until one needs the window (a screenshot), must wait for the workers, or the
  // script ends (kQuit). Call once a frame.
  ScriptAction step(AppState& state);
  bool finished() const { return next_ >= script_.lines.size(); }

 private:
  // Empty when the line ran; else what went wrong. Sets `action` for screenshots and quit,
  // `waiting` when it must be tried again next frame.
  std::string run(AppState& state, const ScriptLine& line, ScriptAction& action, bool& waiting);

  Script script_;
  std::size_t next_ = 0;
  int idle_frames_ = -1;  // frames still to draw for an `idle` line; -1 outside one
  std::size_t printed_log_lines_ = 0;
};

}  // namespace a3d
