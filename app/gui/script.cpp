#include "app/gui/script.h"

#include "animation/clip_io.h"
#include "app/gui/application.h"
#include "app/gui/clip_list.h"
#include "app/gui/operators.h"
#include "app/gui/parts_panel.h"
#include "app/gui/record_dialog.h"
#include "engine/file_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

namespace a3d {
namespace {

// The script's own lines, which are no user action: waiting, checking, taking pictures and
// measuring. Every other line is an operator (operators.h) run with its words.
const std::map<std::string, ArgSyntax>& directives() {
  static const std::map<std::string, ArgSyntax> kDirectives = {
      {"wait", {0, 0, ""}},        {"screenshot", {1, 2, "ww"}},  {"quit", {0, 0, ""}},
      {"expect", {1, 99, "w"}},    {"frame-times", {1, 2, "ww"}}, {"idle", {1, 1, "i"}},
      {"print-log", {0, 0, ""}},   {"pacing", {1, 1, "w"}},       {"body-parts", {1, 1, "w"}},
      {"hover-part", {1, 1, "w"}},
  };
  return kDirectives;
}

const std::map<std::string, ArgSyntax>& expectations() {
  static const std::map<std::string, ArgSyntax> kExpectations = {
      {"joints", {1, 1, "i"}},        {"keys", {2, 2, "wi"}},      {"frame", {1, 1, "d"}},
      {"selected", {1, 1, "w"}},      {"parent", {2, 2, "ww"}},    {"rotation", {4, 4, "wddd"}},
      {"position", {4, 4, "wddd"}},   {"undo", {1, 99, "w"}},      {"parts", {1, 1, "i"}},
      {"part-role", {2, 2, "iw"}},    {"part-bone", {2, 2, "iw"}}, {"up-axis", {1, 2, "ww"}},
      {"artist-joints", {1, 1, "i"}}, {"label", {2, 3, "www"}},    {"clips", {1, 99, "w"}},
      {"clip", {1, 99, "w"}},
  };
  return kExpectations;
}

double number(const std::string& word) {
  return std::strtod(word.c_str(), nullptr);
}

int whole(const std::string& word) {
  return std::stoi(word);
}

// PART[,PART...] as `animate3d rig --body` takes them; nullopt for anything else.
std::optional<std::vector<int>> parse_part_list(const std::string& text) {
  std::vector<int> parts;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    if (!is_number(item, true) || item[0] == '-' || item[0] == '+') return std::nullopt;
    parts.push_back(std::stoi(item));
    start = comma + 1;
  }
  return parts;
}

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string format_vector(const glm::dvec3& v) {
  return format_value(v.x) + " " + format_value(v.y) + " " + format_value(v.z);
}

// The last error the app logged: what a refused command says.
std::string last_error(const AppState& state, const std::string& fallback) {
  const auto entries = state.log.entries();
  for (auto it = entries.rbegin(); it != entries.rend(); ++it)
    if (it->level == LogLevel::kError) return it->text;
  return fallback;
}

}  // namespace

Script parse_script(const std::string& text, const std::filesystem::path& file) {
  Script script;
  script.file = file;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    ScriptLine parsed{number, {}};
    for (std::string word; words >> word;) parsed.words.push_back(word);
    if (parsed.words.empty()) continue;
    const std::string& command = parsed.words.front();
    auto fail = [&](const std::string& problem) {
      throw ScriptError(file.string() + ":" + std::to_string(number) + ": " + problem);
    };
    std::vector<std::string> args(parsed.words.begin() + 1, parsed.words.end());
    const auto directive = directives().find(command);
    if (directive == directives().end()) {
      const Operator* op = find_operator(command);
      if (!op) fail("unknown command '" + command + "'");
      if (std::string problem = check_operator_args(*op, args); !problem.empty()) fail(problem);
      script.lines.push_back(std::move(parsed));
      continue;
    }
    if (std::string problem = check_syntax(command, directive->second, args); !problem.empty())
      fail(problem);
    if (command == "expect") {
      const auto what = expectations().find(args.front());
      if (what == expectations().end()) fail("cannot expect '" + args.front() + "'");
      const std::vector<std::string> rest(args.begin() + 1, args.end());
      if (std::string problem = check_syntax("expect " + args.front(), what->second, rest);
          !problem.empty())
        fail(problem);
    }
    if (command == "screenshot" && args.size() == 2 && args[1] != "viewport")
      fail("'screenshot FILE' takes 'viewport' or nothing after the file, not '" + args[1] + "'");
    if (command == "frame-times" && !(args.size() == 1 && args[0] == "start") &&
        !(args.size() == 2 && args[0] == "save"))
      fail("'frame-times' takes 'start' or 'save FILE'");
    if (command == "pacing" && args[0] != "interactive" && args[0] != "continuous")
      fail("'pacing' takes interactive or continuous, not '" + args[0] + "'");
    if (command == "body-parts" && args[0] != "auto" && !parse_part_list(args[0]))
      fail("'body-parts' takes part numbers separated by commas, or auto, not '" + args[0] + "'");
    if (command == "hover-part" && args[0] != "none" &&
        !(is_number(args[0], true) && args[0][0] != '-'))
      fail("'hover-part' takes a part number or none, not '" + args[0] + "'");
    if (command == "expect" && args[0] == "part-role" && args[2] != "body" &&
        args[2] != "accessory" && args[2] != "prop")
      fail("'expect part-role PART' takes body, accessory or prop, not '" + args[2] + "'");
    script.lines.push_back(std::move(parsed));
  }
  return script;
}

Script read_script(const std::filesystem::path& file) {
  try {
    return parse_script(read_file(file), file);
  } catch (const FileError& error) {
    throw ScriptError(std::string("cannot read the script: ") + error.what());
  }
}

ScriptAction ScriptRunner::step(AppState& state) {
  ScriptAction action;
  while (next_ < script_.lines.size()) {
    const ScriptLine& line = script_.lines[next_];
    bool waiting = false;
    const std::string problem = run(state, line, action, waiting);
    if (waiting) return action;
    if (!problem.empty()) {
      action.kind = ScriptAction::Kind::kFailed;
      action.message = script_.file.string() + ":" + std::to_string(line.number) + ": " + problem;
      return action;
    }
    ++next_;
    // A rig or a weights job started by this line is waited for only where the script says.
    if (action.kind != ScriptAction::Kind::kNone) return action;
  }
  action.kind = ScriptAction::Kind::kQuit;
  return action;
}

std::string ScriptRunner::run(AppState& state, const ScriptLine& line, ScriptAction& action,
                              bool& waiting) {
  const std::string& command = line.words[0];
  const std::vector<std::string> args(line.words.begin() + 1, line.words.end());
  const std::string refused = "'" + command + "' was refused";
  auto ok = [&](bool done) { return done ? std::string() : last_error(state, refused); };
  int joint = -1;
  if (!directives().contains(command)) {
    // A user action: the operator the menus and keys run, refused for the same reasons.
    const Operator& op = *find_operator(command);
    return run_operator(state, op, args);
  }
  if (command == "idle") {
    // The window draws N frames before the next line (a baseline for frame times, say).
    if (idle_frames_ < 0) idle_frames_ = whole(args[0]);
    waiting = idle_frames_-- > 0;
    if (!waiting) idle_frames_ = -1;
    return {};
  }
  if (command == "wait") {
    const bool rig_outstanding = rig_running(state) || state.rig_task.shared != nullptr;
    waiting =
        rig_outstanding || weights_running(state) || parts_busy(state) || record_running(state);
    action.waiting_for_jobs = waiting;
    return {};
  }
  // Lines about the parts wait until they are found for the body list the next rig uses.
  const bool about_parts = command == "body-parts" || command == "hover-part" ||
                           (command == "expect" && args[0].starts_with("part"));
  if (about_parts) {
    if (!state.document) return "no model is open";
    if (!state.parts.error.empty()) return "cannot find the parts: " + state.parts.error;
    if (!parts_current(state)) {
      waiting = true;
      action.waiting_for_jobs = true;
      return {};
    }
  }
  const int part_count = about_parts ? int(state.document->parts->model.parts.parts.size()) : 0;
  auto no_part = [&](int part) {
    return "there is no part " + std::to_string(part) + " (the model has " +
           std::to_string(part_count) + (part_count == 1 ? " part" : " parts") +
           ", numbered from 0)";
  };
  if (command == "body-parts") {
    return ok(
        set_body_parts(state, args[0] == "auto" ? std::vector<int>{} : *parse_part_list(args[0])));
  }
  if (command == "hover-part") {
    const int part = args[0] == "none" ? -1 : whole(args[0]);
    if (part >= part_count) return no_part(part);
    state.parts.script_hovered = part;
    return {};
  }
  if (command == "screenshot") {
    action.kind = ScriptAction::Kind::kScreenshot;
    action.file = args[0];
    action.viewport_only = args.size() == 2;
    return {};
  }
  if (command == "frame-times") {
    if (args[0] == "start") {
      state.frame_times.emplace();
      return {};
    }
    if (!state.frame_times) return "'frame-times save' needs 'frame-times start' before it";
    std::vector<float> times = std::move(*state.frame_times);
    state.frame_times.reset();
    std::string text;
    for (const float ms : times) text += format_value(ms) + "\n";
    try {
      write_file_atomically(args[1], text);
    } catch (const std::exception& error) {
      return error.what();
    }
    if (!times.empty()) {
      std::vector<float> sorted = times;
      std::sort(sorted.begin(), sorted.end());
      std::printf(
          "frame times: %zu frames, median %.1f ms, max %.1f ms, over 50 ms: %ld\n", sorted.size(),
          sorted[sorted.size() / 2], sorted.back(),
          long(std::count_if(sorted.begin(), sorted.end(), [](float t) { return t > 50.0f; })));
      std::fflush(stdout);
    }
    return {};
  }
  if (command == "pacing") {
    state.script_paced = args[0] == "interactive";
    return {};
  }
  if (command == "print-log") {
    // What the log panel shows, on stdout: benchmarks read the times the app reports there.
    const std::vector<LogEntry> entries = state.log.entries();
    for (std::size_t i = std::min(printed_log_lines_, entries.size()); i < entries.size(); ++i)
      std::printf("log %s: %s\n", log_level_name(entries[i].level), entries[i].text.c_str());
    std::fflush(stdout);
    printed_log_lines_ = entries.size();
    return {};
  }
  if (command == "quit") {
    action.kind = ScriptAction::Kind::kQuit;
    return {};
  }
  // expect
  const std::string& what = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  const Skeleton* skeleton =
      state.document && state.document->rig ? &state.document->rig->skeleton : nullptr;
  auto joint_named = [&](const std::string& name, int& index) -> std::string {
    if (!skeleton) return "expected a skeleton; there is none";
    index = skeleton->find(name);
    return index < 0 ? "expected a joint '" + name + "'; the skeleton has none" : "";
  };
  if (what == "joints") {
    const int count = skeleton ? int(skeleton->joints.size()) : 0;
    if (count != whole(rest[0]))
      return "expected " + rest[0] + " joints, there are " + std::to_string(count);
    return {};
  }
  if (what == "keys") {
    int count = 0;
    if (state.document && state.document->animation)
      if (const Track* track = state.document->animation->clip->find_track(rest[0]))
        count = int(track->keys.size());
    if (count != whole(rest[1]))
      return "expected " + rest[1] + " keys of '" + rest[0] + "', there are " +
             std::to_string(count);
    return {};
  }
  if (what == "clips") {  // expect clips NAME...: the document's clips, in order
    std::string names;
    if (state.document)
      for (const DocumentClip& c : state.document->clips)
        names += (names.empty() ? "" : " ") + c.name;
    std::string wanted;
    for (const std::string& name : rest) wanted += (wanted.empty() ? "" : " ") + name;
    if (rest.size() == 1 && rest[0] == "none" && names.empty()) return {};
    if (names != wanted)
      return "expected the clips " + wanted + ", there are: " + (names.empty() ? "none" : names);
    return {};
  }
  if (what == "clip") {  // expect clip NAME: the active one
    const Document* d = state.document ? &*state.document : nullptr;
    const std::string name =
        d && d->active_clip >= 0 ? d->clips[std::size_t(d->active_clip)].name : "none";
    std::string wanted;  // a name of several words is written as it is
    for (const std::string& word : rest) wanted += (wanted.empty() ? "" : " ") + word;
    if (name != wanted) return "expected the clip " + wanted + " to play, " + name + " does";
    return {};
  }
  if (what == "frame") {
    const double frame =
        state.document && state.document->animation ? state.document->animation->frame : 0.0;
    if (std::abs(frame - number(rest[0])) > 1e-6)
      return "expected frame " + rest[0] + ", at frame " + format_value(frame);
    return {};
  }
  if (what == "selected") {
    const std::string name = skeleton && state.selected_joint >= 0
                                 ? skeleton->joints[std::size_t(state.selected_joint)].name
                                 : "none";
    if (name != rest[0]) return "expected " + rest[0] + " selected, " + name + " is";
    return {};
  }
  if (what == "parent") {
    if (std::string problem = joint_named(rest[0], joint); !problem.empty()) return problem;
    const int parent = skeleton->joints[std::size_t(joint)].parent;
    const std::string name = parent >= 0 ? skeleton->joints[std::size_t(parent)].name : "none";
    if (name != rest[1])
      return "expected '" + rest[0] + "' to hang from " + rest[1] + ", it hangs from " + name;
    return {};
  }
  if (what == "rotation") {
    if (std::string problem = joint_named(rest[0], joint); !problem.empty()) return problem;
    const glm::dquat expected =
        rotation_from_euler_degrees({number(rest[1]), number(rest[2]), number(rest[3])});
    const glm::dquat actual = joint_local_rotation(state, joint);
    // Within a tenth of a degree, either sign of the quaternion.
    const double angle = 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(expected, actual))));
    if (glm::degrees(angle) > 0.1)
      return "expected '" + rest[0] + "' rotated " + rest[1] + " " + rest[2] + " " + rest[3] +
             ", it is " + format_vector(euler_degrees_from_rotation(actual));
    return {};
  }
  if (what == "position") {
    if (std::string problem = joint_named(rest[0], joint); !problem.empty()) return problem;
    const glm::dvec3 expected(number(rest[1]), number(rest[2]), number(rest[3]));
    const glm::dvec3 actual = skeleton->joints[std::size_t(joint)].position;
    if (glm::length(actual - expected) > 1e-4 * std::max(1.0, glm::length(expected)))
      return "expected '" + rest[0] + "' at " + format_vector(expected) + ", it is at " +
             format_vector(actual);
    return {};
  }
  if (what == "up-axis") {  // up-axis AXIS [SOURCE]
    if (!state.document) return "expected a model; none is open";
    const UpAxisChoice& up = state.document->up_axis;
    const std::string axis(up_axis_name(up.axis));
    if (axis != rest[0] || (rest.size() > 1 && up.source != rest[1]))
      return "expected up axis " + rest[0] + (rest.size() > 1 ? " from " + rest[1] : "") +
             ", it is " + axis + " from " + up.source + " (" + up.evidence + ")";
    if (state.camera.up_axis() != up.axis) return "the view does not stand on the document's axis";
    return {};
  }
  if (what == "label") {  // label JOINT LABEL [SIDE]
    int labelled = -1;
    if (const std::string problem = joint_named(rest[0], labelled); !problem.empty())
      return problem;
    const JointLabels& labels = current_joint_labels(state);
    const std::string label = joint_label_name(labels.labels[std::size_t(labelled)]);
    const std::string side = body_side_name(labels.sides[std::size_t(labelled)]);
    if (label != rest[1] || (rest.size() > 2 && side != rest[2]))
      return "expected " + rest[0] + " to be " + (rest.size() > 2 ? rest[2] + " " : "") + rest[1] +
             ", it is " + side + " " + label;
    return {};
  }
  if (what == "artist-joints") {
    const int count = state.document ? int(state.document->mesh.file_skeleton.size()) : 0;
    if (count != whole(rest[0]))
      return "expected " + rest[0] + " joints in the file's own skeleton, it has " +
             std::to_string(count);
    return {};
  }
  if (what == "parts") {
    if (part_count != whole(rest[0]))
      return "expected " + rest[0] + " parts, there are " + std::to_string(part_count);
    return {};
  }
  if (what == "part-role" || what == "part-bone") {
    const int part = whole(rest[0]);
    if (part < 0 || part >= part_count) return no_part(part);
    if (what == "part-role") {
      const std::string role =
          part_role_name(state.document->parts->model.roles.roles[std::size_t(part)]);
      if (role != rest[1])
        return "expected part " + rest[0] + " to be " + rest[1] + ", it is " + role + " (" +
               state.document->parts->model.roles.reasons[std::size_t(part)] + ")";
      return {};
    }
    std::string bone = part_bone(*state.document, part);
    if (bone.empty()) bone = "none";
    if (bone != rest[1])
      return "expected part " + rest[0] + " to follow " + rest[1] + ", it follows " + bone;
    return {};
  }
  // undo NAME...: what the Edit menu offers to undo.
  std::string name;
  for (const std::string& word : rest) name += (name.empty() ? "" : " ") + word;
  const std::string offered = state.document ? state.document->history.undo_name() : "";
  if (offered != name)
    return "expected 'Undo " + name + "' next, " +
           (offered.empty() ? std::string("there is nothing to undo")
                            : "it is 'Undo " + offered + "'");
  return {};
}

}  // namespace a3d
