// The command line's one table: the parser takes exactly the options --help shows, the
// defaults --help prints are the code's own, and errors keep their exit codes.
#include "app/cli/cli.h"

#include "app/document/settings.h"
#include "engine/media/video_encoder.h"
#include "skeleton/reeb_graph.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_library.h"

#include "tests/app/cli_run.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace a3d {
namespace {

using test::run;
using test::Run;

std::vector<std::string> words_of(const std::string& text, char separator) {
  std::vector<std::string> words;
  std::string word;
  std::istringstream in(text);
  while (std::getline(in, word, separator))
    if (!word.empty()) words.push_back(word);
  return words;
}

// The help of one option: from its label to the next entry, wrapped lines joined by a space.
std::string entry_of(const std::string& help, const std::string& label) {
  const std::size_t start = help.find("      " + label);
  if (start == std::string::npos) return {};
  std::size_t end = start;
  for (;;) {
    end = help.find('\n', end + 1);
    // Continuation lines start with the help column's spaces; entries with fewer.
    if (end == std::string::npos || help.compare(end + 1, 35, std::string(35, ' ')) != 0) break;
  }
  std::string entry;
  for (const std::string& word : words_of(help.substr(start, end - start), '\n')) {
    std::string trimmed = word.substr(std::min(word.find_first_not_of(' '), word.size()));
    if (!entry.empty()) entry += ' ';
    entry += trimmed;
  }
  return entry;
}

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

TEST_CASE("every option the parser takes appears in --help, and the parser takes every one") {
  test::ScratchDir dir;
  const std::string library = (dir / "library.sqlite").string();
  const std::string help = run({"--help"}).out;
  for (const CommandLineOption& option : command_line_options()) {
    for (const std::string& command : words_of(option.commands, '|')) {
      CAPTURE(command);
      CAPTURE(option.name);
      // Shown in the whole text and in the command's own.
      std::string label = option.name;
      if (!option.alias.empty()) label += ", " + option.alias;
      if (!option.value.empty()) label += " " + option.value;
      CHECK(help.find("      " + label) != std::string::npos);
      const Run own = run({"help", command});
      CHECK(own.exit_code() == kExitOk);
      CHECK(own.out.find("      " + label) != std::string::npos);
      CHECK(takes_option(command, option.name));
      // Taken: whatever else is wrong with the command line, not an unknown option.
      std::vector<std::string> args =
          words_of(command == "library" ? "library list" : command, ' ');
      for (const std::string& name : {option.name, option.alias}) {
        if (name.empty()) continue;
        std::vector<std::string> with = args;
        with.push_back(name);
        if (!option.value.empty()) with.push_back(name == "--library" ? library : "1");
        if (command.starts_with("library") && name != "--library") {
          with.push_back("--library");
          with.push_back(library);
        }
        const Run result = run(with);
        CHECK(result.err.find("unknown option") == std::string::npos);
        if (const int* code = std::get_if<int>(&result.outcome)) CHECK(*code != kExitInternal);
      }
    }
  }
  // And nothing else: an option the table does not give the command is refused.
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"rig", "m.off", "--levels", "3"},
                                             {"info", "m.off", "--out", "x"},
                                             {"anim", "info", "a.a3d", "-o", "b.a3d"},
                                             {"library", "add", "m.off", "--top", "3"},
                                             {"open", "m.off", "--quality", "3"}}) {
    CAPTURE(args[0]);
    const Run result = run(args);
    CHECK(result.exit_code() == kExitUsage);
    CHECK(result.err.find("unknown option") != std::string::npos);
    CHECK(
        !takes_option(args[0] == "anim" || args[0] == "library" ? args[0] + " " + args[1] : args[0],
                      args[args.size() - 2]));
  }
}

TEST_CASE("the ranges --help prints are the ones Validate and the sliders use") {
  const std::string help = run({"--help"}).out;
  const std::vector<std::pair<std::string, std::string>> ranges = {
      {"--resolution N", range_text(kResolutionRange)},
      {"--threshold T", range_text(kThresholdRange)},
      {"--spur-length S", range_text(kSpurLengthRange)},
      {"--min-limb-volume F", range_text(kMinLimbVolumeRange)},
      {"--weight-falloff F", range_text(kWeightFalloffRange)},
      {"--weight-smoothing N", range_text(kWeightSmoothingRange)},
  };
  for (const auto& [label, range] : ranges) {
    CAPTURE(label);
    CHECK(entry_of(help, label).find(range) != std::string::npos);
  }
}

TEST_CASE("the defaults --help prints are the ones the code uses") {
  const std::string help = run({"--help"}).out;
  const GuiRequest gui;
  const RigParams rig;
  const MrgParams mrg;
  const LibraryParams library;
  const VideoSettings video;
  const std::vector<std::pair<std::string, std::string>> defaults = {
      {"--frames N", std::to_string(gui.frames)},
      {"--size WxH", std::to_string(gui.width) + "x" + std::to_string(gui.height)},
      {"--voxels-per-radius K", number_text(rig.voxels_per_radius)},
      {"--threshold T", number_text(rig.threshold)},
      {"--spur-length S", number_text(rig.spur_length)},
      {"--min-limb-volume F", number_text(rig.min_limb_volume)},
      {"--weight-falloff F", number_text(rig.weights.falloff)},
      {"--weight-smoothing N", std::to_string(rig.weights.smoothing)},
      {"--accessory-volume F", number_text(rig.accessory_volume)},
      {"--fingers auto|off", finger_mode_name(rig.fingers)},
      {"--levels K", std::to_string(mrg.levels)},
      {"--base-points N", std::to_string(mrg.base_points)},
      {"--reuse-threshold T", number_text(library.reuse_threshold)},
      {"--average-threshold T", number_text(library.average_threshold)},
      {"--codec NAME", kDefaultVideoCodec},
      {"--quality Q", std::to_string(video.quality)},
  };
  for (const auto& [label, value] : defaults) {
    CAPTURE(label);
    CHECK(entry_of(help, label).find("(default " + value + ")") != std::string::npos);
  }
  // The GUI's --frames is the code's 3 (the text once said 6).
  CHECK(entry_of(help, "--frames N").find("(default 3)") != std::string::npos);
  const std::string resolution = entry_of(help, "--resolution N");
  CHECK(resolution.find(std::to_string(kResolutionRange.min) + " to " +
                        std::to_string(kResolutionRange.max)) != std::string::npos);
  CHECK(resolution.find(std::to_string(kMinResolution) + "-" + std::to_string(kMaxResolution)) !=
        std::string::npos);
  CHECK(entry_of(help, "--autosave-seconds N").find(number_text(kDefaultAutosaveMinutes)) !=
        std::string::npos);
  CHECK(entry_of(help, "--size WxH").find("(default 1600x960)") != std::string::npos);
  CHECK(entry_of(help, "--frames A:B").find("1:" + std::to_string(kTurntableLastFrame)) !=
        std::string::npos);
  // The slider offers a part of what the pipeline takes.
  CHECK(kResolutionRange.contains(kResolutionSliderRange.min));
  CHECK(kResolutionRange.contains(kResolutionSliderRange.max));
}

TEST_CASE("help COMMAND and COMMAND --help show that command alone; exit codes are documented") {
  const Run rig_help = run({"help", "rig"});
  CHECK(rig_help.exit_code() == kExitOk);
  CHECK(rig_help.out.find("--resolution N") != std::string::npos);
  CHECK(rig_help.out.find("--levels") == std::string::npos);
  CHECK(run({"rig", "--help"}).out == rig_help.out);
  CHECK(run({"rig", "m.off", "--json", "--help"}).out == rig_help.out);
  const Run joints = run({"anim", "joints", "--help"});
  CHECK(joints.out.find("anim joints") != std::string::npos);
  CHECK(joints.out.find("anim bake") == std::string::npos);
  const Run anim = run({"help", "anim"});
  CHECK(anim.out.find("anim bake") != std::string::npos);
  CHECK(anim.out.find("anim export-bvh") != std::string::npos);
  // A group's own option is shown once, and with each of its commands alone.
  CHECK(run({"help", "library", "rig"}).out.find("--library FILE") != std::string::npos);
  const Run unknown = run({"help", "frobnicate"});
  CHECK(unknown.exit_code() == kExitUsage);
  CHECK(unknown.err.find("frobnicate") != std::string::npos);
  const std::string help = run({"--help"}).out;
  for (int code : {kExitOk, kExitUsage, kExitBadInput, kExitCannotWrite, kExitInternal})
    CHECK(help.find("\n  " + std::to_string(code) + " ") != std::string::npos);
  CHECK(help.find("internal error") != std::string::npos);
}

TEST_CASE("render runs inside the one mapping from errors to exit codes") {
  const std::vector<std::string> render = {"render", "m.off", "-o", "out.avi", "--frames", "1:4"};
  // What the runner is given is what was parsed; what it returns is the exit code.
  const Run done = run(render, [](const RenderRequest& request, std::ostream& out, std::ostream&) {
    out << request.input.string() << " " << *request.first_frame << ":" << *request.last_frame;
    return int(kExitOk);
  });
  CHECK(done.exit_code() == kExitOk);
  CHECK(done.out == "m.off 1:4");
  // Each kind the recording can end with keeps its own code: a cancel is not bad input, and a
  // bug is neither.
  auto ending = [&](const std::function<void()>& fail) {
    return run(render, [&](const RenderRequest&, std::ostream&, std::ostream&) -> int {
      fail();
      return kExitOk;
    });
  };
  for (ErrorKind kind : {ErrorKind::kBadInput, ErrorKind::kCannotWrite, ErrorKind::kCancelled,
                         ErrorKind::kUsage, ErrorKind::kInternal}) {
    const Run r = ending([kind] { throw Error(kind, "m.off: what went wrong"); });
    CHECK(r.exit_code() == exit_code_for(kind));
    CHECK(r.err.rfind("animate3d: m.off: what went wrong\n", 0) == 0);
  }
  const Run bug = ending([] { throw std::logic_error("an index past the end"); });
  CHECK(bug.exit_code() == kExitInternal);
  CHECK(bug.err == "animate3d: internal error: an index past the end\n");
  // Its options are checked before it runs: a usage error never reaches the runner.
  bool ran = false;
  const Run odd = run({"render", "m.off", "-o", "out.mp4"},
                      [&](const RenderRequest&, std::ostream&, std::ostream&) {
                        ran = true;
                        return int(kExitOk);
                      });
  CHECK(odd.exit_code() == kExitUsage);
  CHECK_FALSE(ran);
}

TEST_CASE("errors map to exit codes by their kind") {
  CHECK(exit_code_for(ErrorKind::kUsage) == kExitUsage);
  CHECK(exit_code_for(ErrorKind::kBadInput) == kExitBadInput);
  CHECK(exit_code_for(ErrorKind::kCannotWrite) == kExitCannotWrite);
  CHECK(exit_code_for(ErrorKind::kInternal) == kExitInternal);
  CHECK(exit_code_for(ErrorKind::kCancelled) == kExitCancelled);
  // An unreadable mesh is bad input (2), an unwritable output 3, as before.
  const Run bad = run({"rig", test::source_dir().string() + "/no-such-mesh.off"});
  CHECK(bad.exit_code() == kExitBadInput);
  CHECK(bad.err.rfind("animate3d: ", 0) == 0);
}

TEST_CASE("--view and --dialog give enums; --threads reaches the pipeline's parameters") {
  const auto request =
      std::get<GuiRequest>(run({"open", "m.off", "--view", "top", "--dialog", "save-as"}).outcome);
  CHECK(request.view == OrbitCamera::View::kTop);
  CHECK(request.dialog == StartDialog::kSaveAs);
  CHECK(!std::get<GuiRequest>(run({"open", "m.off"}).outcome).view);
  for (OrbitCamera::View view :
       {OrbitCamera::View::kFront, OrbitCamera::View::kRight, OrbitCamera::View::kTop})
    CHECK(parse_view(view_name(view)) == view);
  CHECK(!parse_view("side"));
  CHECK(run({"open", "m.off", "--view", "side"}).exit_code() == kExitUsage);
  CHECK(run({"open", "m.off", "--dialog", "print"}).exit_code() == kExitUsage);
  const auto render =
      std::get<RenderRequest>(run({"render", "m.off", "-o", "out.avi", "--view", "right"}).outcome);
  CHECK(render.view == OrbitCamera::View::kRight);
  const Run threads = run({"rig", "m.off", "--threads", "many"});
  CHECK(threads.exit_code() == kExitUsage);
  CHECK(threads.err.find("--threads") != std::string::npos);
}

}  // namespace a3d
