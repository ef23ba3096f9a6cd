// The commands that need a window or an OpenGL context, parsed here and run by main: open
// (and no command at all) and render.
#include "app/cli/cli_internal.h"

#include "app/document/file_rig_import.h"
#include "engine/media/video_encoder.h"

#include <tuple>

namespace a3d::cli {
namespace {

// Prints the codecs; runs without a window.
int list_codecs(std::ostream& out) {
  for (const VideoCodecInfo& codec : list_avi_codecs())
    out << codec.name << (codec.name == kDefaultVideoCodec ? " (default)" : "")
        << (codec.lossless ? " lossless" : "") << ": " << codec.description << '\n';
  return kExitOk;
}

}  // namespace

GuiRequest parse_open(const std::vector<std::string>& args, std::size_t first, bool needs_file) {
  GuiRequest request;
  ArgumentCursor cursor(args, first, "open");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--screenshot") {
      request.screenshot = cursor.value_of(arg);
    } else if (arg == "--up") {
      request.up = take_up_axis(cursor);
    } else if (arg == "--rig") {
      request.rig = true;
    } else if (arg == "--file-rig") {
      request.file_rig = true;
    } else if (arg == "--select") {
      request.select = cursor.value_of(arg);
    } else if (arg == "--viewport-only") {
      request.viewport_only = true;
    } else if (arg == "--graph") {
      request.graphs.emplace_back(cursor.value_of(arg));
    } else if (arg == "--view") {
      request.view = take_view(cursor);
    } else if (arg == "--overlay") {
      for (const std::string& name : split_commas(cursor.value_of(arg))) {
        const std::optional<Overlay> overlay = parse_overlay(name);
        if (!overlay) {
          std::string problem = "--overlay takes ";
          problem.append(overlay_names()).append(", not '").append(name).append("'");
          throw UsageError(problem);
        }
        request.overlays.push_back(*overlay);
      }
    } else if (arg == "--skel") {
      request.skel = cursor.value_of(arg);
    } else if (arg == "--weights") {
      request.weights = cursor.value_of(arg);
    } else if (arg == "--anim") {
      request.anim = cursor.value_of(arg);
    } else if (arg == "--frame") {
      request.frame = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--pause") {
      request.pause = true;
    } else if (arg == "--script") {
      request.script = cursor.value_of(arg);
    } else if (arg == "--frames") {
      request.frames = parse_positive_int(cursor.value_of(arg), arg);
    } else if (arg == "--size") {
      std::tie(request.width, request.height) = parse_size(cursor.value_of(arg));
    } else if (arg == "--autosave-seconds") {
      request.autosave_seconds = parse_number(cursor.value_of(arg), arg);
      if (!(*request.autosave_seconds >= 0.0))
        throw UsageError("--autosave-seconds takes 0 (off) or more");
    } else if (arg == "--dialog") {
      const std::string& name = cursor.value_of(arg);
      request.dialog = parse_start_dialog(name);
      if (!request.dialog) throw UsageError("--dialog takes record or save-as, not '" + name + "'");
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else if (request.file) {
      throw UsageError("open takes one file; got '" + request.file->string() + "' and '" + arg +
                       "'");
    } else {
      request.file = arg;
    }
  }
  if (needs_file && !request.file) throw UsageError("open needs a FILE");
  if (request.script && request.screenshot)
    throw UsageError("--script and --screenshot: a script takes its own (screenshot FILE)");
  if (!request.select.empty() && !request.rig)
    throw UsageError("--select needs --rig: only a rigged model has joints to select");
  if (request.skel.has_value() != request.weights.has_value())
    throw UsageError("--skel and --weights go together");
  if (request.skel && request.rig) throw UsageError("--rig and --skel both make a rig; choose one");
  if (request.file_rig && (request.rig || request.skel))
    throw UsageError("--file-rig takes the file's rig; --rig and --skel make another: choose one");
  if (request.file_rig && (!request.file || request.file->extension() == ".a3dproj"))
    throw UsageError("--file-rig needs a mesh file with bones (.glb .gltf .fbx .dae .x ...)");
  // The bundled sample (no file) brings its own rig and clip.
  const bool has_rig = request.skel || request.rig || request.file_rig || !request.file;
  if (request.anim && !has_rig)
    throw UsageError("--anim needs a rig: --skel S --weights W, or --rig");
  const bool project = request.file && request.file->extension() == ".a3dproj";
  // A file's own rig (asked for, or one of our exports) brings its clip.
  if ((request.frame || request.pause) && !request.anim && request.file && !project &&
      !request.file_rig && !is_animate3d_gltf_file(*request.file))
    throw UsageError(std::string(request.frame ? "--frame" : "--pause") +
                     " needs an animation (--anim CLIP.a3d)");
  return request;
}

CommandLineOutcome parse_render(const std::vector<std::string>& args, std::ostream& out) {
  RenderRequest request;
  bool has_input = false;
  ArgumentCursor cursor(args, 1, "render");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--list-codecs") {
      return list_codecs(out);
    } else if (arg == "-o" || arg == "--out") {
      request.output = cursor.value_of(arg);
    } else if (arg == "--size") {
      const std::string& size = cursor.value_of(arg);
      std::tie(request.width, request.height) = parse_size(size);
      if (*request.width % 2 || *request.height % 2)
        throw UsageError("--size " + size +
                         " must be even on both sides (video codecs halve the colour resolution)");
    } else if (arg == "--fps") {
      request.frame_rate = parse_number(cursor.value_of(arg), arg);
      if (!(*request.frame_rate >= 1.0 && *request.frame_rate <= 240.0))
        throw UsageError("--fps must lie in 1 to 240");
    } else if (arg == "--frames") {
      const std::string& range = cursor.value_of(arg);
      const auto colon = range.find(':');
      if (colon == std::string::npos)
        throw UsageError("--frames takes A:B, such as 1:48, not '" + range + "'");
      request.first_frame = int(parse_number(range.substr(0, colon), arg));
      request.last_frame = int(parse_number(range.substr(colon + 1), arg));
      if (*request.last_frame < *request.first_frame)
        throw UsageError("--frames " + range + " ends before it starts");
    } else if (arg == "--codec") {
      request.codec = cursor.value_of(arg);
      bool known = false;
      for (const VideoCodecInfo& codec : list_avi_codecs()) known |= codec.name == *request.codec;
      if (!known) throw UsageError("--codec " + *request.codec + " is not one of --list-codecs");
    } else if (arg == "--quality") {
      request.quality = parse_positive_int(cursor.value_of(arg), arg);
      if (*request.quality > 100) throw UsageError("--quality lies in 1 to 100");
    } else if (arg == "--skel") {
      request.skel = cursor.value_of(arg);
    } else if (arg == "--weights") {
      request.weights = cursor.value_of(arg);
    } else if (arg == "--anim") {
      request.anim = cursor.value_of(arg);
    } else if (arg == "--skeleton") {
      request.skeleton = true;
    } else if (arg == "--method") {
      request.dual_quaternion = take_skinning_method(cursor) == SkinningMethod::kDualQuaternion;
    } else if (arg == "--view") {
      request.view = take_view(cursor);
    } else if (arg == "--up") {
      request.up = take_up_axis(cursor);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else if (has_input) {
      throw UsageError("render takes one PROJECT_OR_MESH");
    } else {
      request.input = arg;
      has_input = true;
    }
  }
  if (!has_input) throw UsageError("render needs a PROJECT_OR_MESH");
  if (request.output.empty()) throw UsageError("render needs -o OUT.avi");
  if (lowercase_extension(request.output) != ".avi")
    throw UsageError("-o must name an .avi file, not '" + request.output.string() + "'");
  if (request.skel.has_value() != request.weights.has_value())
    throw UsageError("--skel and --weights go together");
  if (request.anim && !request.skel) throw UsageError("--anim needs --skel and --weights");
  return request;
}

}  // namespace a3d::cli
