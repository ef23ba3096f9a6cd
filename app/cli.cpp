#include "app/cli.h"

#include "animation/bvh.h"
#include "animation/clip.h"
#include "animation/clip_edit.h"
#include "animation/clip_io.h"
#include "animation/pose.h"
#include "animation/skinning.h"
#include "app/gltf_export.h"
#include "app/project.h"
#include "app/retarget_command.h"
#include "app/rig_report.h"
#include "app/skeleton_library_store.h"
#include "engine/file_io.h"
#include "engine/line_graph.h"
#include "engine/mesh_cleanup.h"
#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "engine/mesh_report.h"
#include "engine/scene_import.h"
#include "engine/thumbnail.h"
#include "skeleton/joint_labels.h"
#include "skeleton/reeb_graph.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/skeleton_library.h"
#include "skeleton/weights_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>

namespace a3d {
namespace {

constexpr const char* kUsage =
    R"(Animate3D: automatic skeletons, skin weights and key-frame animation for character meshes.

Usage:
  animate3d [options]              open the bundled sample character in the window
  animate3d open FILE [options]    open a mesh or a project (NAME.a3dproj); meshes: .off .obj,
                                   and .glb .gltf .fbx .dae .zae .x .smd .ms3d .ply .stl
                                   (at the file's rest pose)
      --screenshot OUT.png         render, save a PNG of the whole window, and exit
      --frames N                   frames to render before the screenshot (default 6)
      --size WxH                   window size in pixels (default 1600x960)
      --rig                        extract the skeleton when the mesh opens
      --view front|right|top       start from an axis view (numpad 1, 3, 7)
      --up y|z                     the mesh's up axis (default: the project's, what the file
                                   says, else guessed from the shape; View > Up Axis)
      --select JOINT               select this joint once the rig is done (with --rig),
                                   e.g. to show its weights
      --overlay LIST               show from the start, comma-separated: thinned, pruned,
                                   control, graph, wireframe, xray (see-through surface),
                                   weights (the selected joint's weights as a heat map),
                                   artist (the file's own skeleton, beside ours)
      --graph FILE.obj             also draw this line graph (OBJ v and l records, such as
                                   `mrg --graph-out` writes); may be repeated
      --viewport-only              the screenshot shows the 3D view alone
      --skel S --weights W         use this skeleton and these skin weights (from
                                   `animate3d rig`) instead of rigging
      --anim CLIP.a3d              play this Animate3D2 clip on the rig (--skel and
                                   --weights, or --rig: it starts once the rig is done)
      --frame F                    start at frame F (fractions allowed); a screenshot shows
                                   that frame
      --pause                      start paused
      --script FILE                run the user actions in FILE, one a line (rig, select,
                                   rotate, key, frame, screenshot, expect, quit, ...; see
                                   docs/user-guide.md), then exit; a bad line exits 2
      --autosave-seconds N         autosave unsaved changes every N seconds (default: the
                                   settings' autosave_minutes, 3; 0 turns it off)
      --dialog record|save-as      open that dialog at start (for screenshots)
  animate3d info MESH [--json] [--up y|z]
                                   report what the mesh is made of, which way is up (what the
                                   file says, else guessed from the shape), and the file's own
                                   skeleton when it has one (file_skeleton in the JSON)
  animate3d rig MESH [options]     extract the control skeleton and skin weights: DIR/<name>.skel
                                   and DIR/<name>.weights
      --out DIR                    where to write (default: the current directory)
      --resolution N               voxels along the body's longest side (default: from its
                                   thickness, 64-128)
      --voxels-per-radius K        the default grid puts K voxels across the body's typical
                                   limb radius (default 7)
      --threshold T                joint threshold, 0.4-0.6 typical (default 0.5)
      --spur-length S              spurs shorter than S x radius are pruned (default 1.5)
      --min-limb-volume F          limbs under this fraction of the body's volume are pruned
                                   (default 0.0025; 0 keeps fingers and ear tips)
      --no-radius-cue              no knee/elbow joints at narrowings of straight limbs
      --weight-falloff F           weight ~ (nearest distance / distance)^F (default 4)
      --weight-smoothing N         rounds of averaging weights over the surface (default 6)
      --no-weights                 skip the skin weights (DIR/<name>.weights)
      --body PART[,PART...]        these parts (numbered as info lists them) are the body;
                                   the rest follow it rigidly (default: found automatically)
      --accessory-volume F         body parts under this fraction of the body's volume are
                                   accessories (default 0.005)
      --up y|z                     the mesh's up axis, reported as up_axis in the JSON (the
                                   skeleton does not depend on it; the joint labels do)
      --names generic|labels|mixamo
                                   joint names: ours (root, limb6_2), from the labels
                                   (left_shin) or Mixamo's humanoid names (mixamorig:LeftLeg)
      --flip-sides                 swap left and right where the facing came out backwards
      --json                       print counts, joints, weights and timings as JSON
  animate3d pose MESH --skel S --weights W [edits] -o OUT.obj
                                   bend the mesh into a pose and save it (.obj or .off)
      --rotate JOINT:X,Y,Z         rotate the joint by Euler angles in degrees (X, then Y,
                                   then Z, about the mesh's axes as its parents turned them)
      --translate JOINT:X,Y,Z      move the joint (mesh units)
      --scale JOINT:S|JOINT:X,Y,Z  scale about the joint
      --method lbs|dqs             linear blend (default) or dual-quaternion skinning
      --anim CLIP.a3d --frame F    start from the clip's pose at frame F (fractions allowed);
                                   edits then apply on top
  animate3d anim info FILE.a3d [--skel S] [--json]
                                   frame rate, range, joints and keys of an Animate3D2 clip;
                                   with --skel, the joints that skeleton lacks
  animate3d anim bake IN.a3d -o OUT.a3d
                                   a pose for every frame (the frame-based kind)
  animate3d anim reduce IN.a3d --tolerance T -o OUT.a3d
                                   the fewest smooth keys that stay within T (translation and
                                   scale in mesh units, rotation as quaternion distance)
  animate3d anim joints CLIP.a3d --skel S --frame F [--json]
                                   where the skeleton's joints stand at frame F of the clip
                                   (fractions allowed), in the mesh's coordinates: one line
                                   per joint (name x y z), or {"joints": [{"name", "position"}]}
  animate3d anim export-bvh CLIP.a3d --skel S -o OUT.bvh
                                   the skeleton posed by the clip as BVH motion capture, one
                                   frame per clip frame (docs/formats.md, "BVH")
  animate3d export PROJECT_OR_MESH -o OUT.glb|OUT.gltf [options]
                                   write glTF 2.0 for Blender and game engines: the mesh with
                                   normals, its skin (one node per joint under "Armature") and
                                   every clip as an animation named after its file
      --skel S --weights W         a bare mesh's rig (a project brings its own)
      --anim CLIP.a3d              a clip to include; may be repeated (a project's clip is
                                   always included)
      --up y|z                     the mesh's up axis (default y: coordinates kept); z turns
                                   a Z-up mesh into glTF's Y-up
      --names generic|labels|mixamo [--flip-sides]
                                   rename the joints (and the clips' tracks) as rig --names
                                   does, so engines' humanoid importers recognise the rig
  animate3d retarget MOTION.bvh --skel S -o CLIP.a3d [options]
                                   motion capture onto our skeleton: the capture's joints
                                   matched to ours by name or shape, one frame per capture frame
      --map FILE                   overrides, one OUR_JOINT CAPTURE_JOINT (or -) a line
      --mesh MESH | --up y|z       which way the skeleton stands (default: guessed from it)
      --flip-sides                 swap our left and right where the facing came out backwards
      --json                       print mapping, unmapped, unused, bone angles, foot sliding
      --graph-out DIR --graph-frames F[,F...]
                                   also write the capture's bones at those frames, placed on
                                   our mesh, as DIR/capture-F.obj (for open --graph)
  animate3d render PROJECT_OR_MESH -o OUT.avi [options]
                                   record an AVI off screen (under xvfb-run without a
                                   display); a bare mesh turns once around over the frames
      --size WxH                   even sizes (default: the project's, else 1280x720)
      --fps N                      frame rate (default: the clip's, else 24)
      --frames A:B                 frames A to B inclusive (default: the clip's range, 1:120
                                   for a turntable)
      --codec NAME                 one of --list-codecs (default mpeg4)
      --quality Q                  1 (smallest) to 100 (best, default 80)
      --skel S --weights W --anim CLIP.a3d   a bare mesh's rig and animation
      --skeleton                   draw the control skeleton over the surface
      --method lbs|dqs             skinning (default: the project's, else lbs)
      --view front|right|top       an axis view instead of the three-quarter one
      --up y|z                     the mesh's up axis (default: the project's, the file's, or
                                   guessed from the shape)
  animate3d render --list-codecs   the encoders this FFmpeg has that an AVI can hold
  animate3d project new MESH -o NAME.a3dproj [--rig | --skel S --weights W] [--anim CLIP.a3d]
                   [--up y|z]      a project package: the mesh copied in, its rig and clips,
                                   and the up axis if given (else the file's or the guess)
  animate3d project info NAME.a3dproj [--json]
                                   what a package holds, and what is missing or damaged
  animate3d mrg MESH [options]     the multiresolution Reeb graph (Hilaga et al. 2001), the
                                   baseline the thesis compares against
      --levels K                   finest level has 2^K intervals (default 6)
      --base-points N              geodesic base points (default 128)
      --graph-out FILE.obj         write the finest level's nodes and edges as OBJ lines
      --json                       print nodes, edges, levels, nodes_inside and timings
  animate3d library COMMAND        the skeleton library: rig once, reuse for similar models
                                   (default file: $XDG_DATA_HOME/animate3d/library.sqlite)
      add MESH [--skel S] [--name N]
                                   store the model with its skeleton (S, in the mesh's
                                   coordinates; without it the pipeline rigs the mesh)
      match MESH [--json]          the stored models ranked by similarity, and what would be
                                   done: reuse (1), average (>= 0.8) or compute
      rig MESH --out DIR [--add]   skeleton by the library's decision and skin weights:
                                   DIR/<name>.skel and DIR/<name>.weights; --add stores a
                                   newly computed skeleton
      list [--json]                the stored models
      remove ID|NAME               forget a model
      thumbnail ID|NAME -o OUT.png the picture stored with a model
      --library FILE               the library to use
      --reuse-threshold T          similarity that counts as the same model (default 1)
      --average-threshold T        similarity from which skeletons are averaged (default 0.8)
  animate3d --help                 this text
  animate3d --version              the version

Exit codes: 0 success, 1 bad command line, 2 unreadable input, 3 output not written.
)";

// Thrown for a malformed command line; what() is shown above the usage hint.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parse_number(const std::string& text, const std::string& option) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw UsageError(option + " takes a number, not '" + text + "'");
  }
  return value;
}

int parse_positive_int(const std::string& text, const std::string& option) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value <= 0) {
    throw UsageError(option + " takes a positive whole number, not '" + text + "'");
  }
  return value;
}

// PART[,PART...]: part numbers as `info --json` lists them.
std::vector<int> parse_part_list(const std::string& text, const std::string& option) {
  std::vector<int> parts;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    int value = -1;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (error != std::errc() || end != item.data() + item.size() || value < 0)
      throw UsageError(option +
                       " takes part numbers separated by commas (as info --json lists "
                       "them), not '" +
                       text + "'");
    parts.push_back(value);
    start = comma + 1;
  }
  return parts;
}

// Options of the form --name VALUE, walked in order.
class ArgumentCursor {
 public:
  ArgumentCursor(const std::vector<std::string>& args, std::size_t first)
      : args_(args), next_(first) {}
  bool done() const { return next_ >= args_.size(); }
  const std::string& take() { return args_[next_++]; }
  const std::string& value_of(const std::string& option) {
    if (done()) throw UsageError(option + " needs a value");
    return take();
  }

 private:
  const std::vector<std::string>& args_;
  std::size_t next_;
};

// The one operand a command takes; a second one is a usage error naming the command.
void take_operand(std::optional<std::filesystem::path>& operand, const std::string& arg,
                  const std::string& usage) {
  if (operand) throw UsageError(usage);
  operand = arg;
}

// --up's value: y or z.
UpAxis take_up_axis(ArgumentCursor& cursor) {
  const std::string& value = cursor.value_of("--up");
  const std::optional<UpAxis> axis = parse_up_axis(value);
  if (!axis) throw UsageError("--up takes y or z, not '" + value + "'");
  return *axis;
}

// `open` options from args[first] on; with no command the file may be left out (the sample).
GuiRequest parse_open(const std::vector<std::string>& args, std::size_t first, bool needs_file) {
  GuiRequest request;
  ArgumentCursor cursor(args, first);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--screenshot") {
      request.screenshot = cursor.value_of(arg);
    } else if (arg == "--up") {
      request.up = take_up_axis(cursor);
    } else if (arg == "--rig") {
      request.rig = true;
    } else if (arg == "--select") {
      request.select = cursor.value_of(arg);
    } else if (arg == "--viewport-only") {
      request.viewport_only = true;
    } else if (arg == "--graph") {
      request.graphs.emplace_back(cursor.value_of(arg));
    } else if (arg == "--view") {
      request.view = cursor.value_of(arg);
      if (request.view != "front" && request.view != "right" && request.view != "top") {
        throw UsageError("--view takes front, right or top, not '" + request.view + "'");
      }
    } else if (arg == "--overlay") {
      std::string list = cursor.value_of(arg);
      for (std::size_t start = 0; start <= list.size();) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const std::string name = list.substr(start, comma - start);
        if (name != "thinned" && name != "pruned" && name != "control" && name != "graph" &&
            name != "wireframe" && name != "xray" && name != "weights" && name != "artist") {
          throw UsageError(
              "--overlay takes thinned, pruned, control, graph, wireframe, xray, weights or "
              "artist, not '" +
              name + "'");
        }
        request.overlays.push_back(name);
        start = comma + 1;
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
      const std::string& size = cursor.value_of(arg);
      const auto x = size.find('x');
      if (x == std::string::npos)
        throw UsageError("--size takes WxH, such as 1280x720, not '" + size + "'");
      request.width = parse_positive_int(size.substr(0, x), "--size width");
      request.height = parse_positive_int(size.substr(x + 1), "--size height");
    } else if (arg == "--autosave-seconds") {
      request.autosave_seconds = parse_number(cursor.value_of(arg), arg);
      if (!(*request.autosave_seconds >= 0.0))
        throw UsageError("--autosave-seconds takes 0 (off) or more");
    } else if (arg == "--dialog") {
      request.dialog = cursor.value_of(arg);
      if (request.dialog != "record" && request.dialog != "save-as")
        throw UsageError("--dialog takes record or save-as, not '" + request.dialog + "'");
    } else if (arg.starts_with("--")) {
      throw UsageError("open: unknown option " + arg);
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
  // The bundled sample (no file) brings its own rig and clip.
  const bool has_rig = request.skel || request.rig || !request.file;
  if (request.anim && !has_rig)
    throw UsageError("--anim needs a rig: --skel S --weights W, or --rig");
  const bool project = request.file && request.file->extension() == ".a3dproj";
  if ((request.frame || request.pause) && !request.anim && request.file && !project)
    throw UsageError(std::string(request.frame ? "--frame" : "--pause") +
                     " needs an animation (--anim CLIP.a3d)");
  return request;
}

nlohmann::json to_json(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

// The mesh file a command works on; an unreadable one is reported on `err` (file, line,
// problem).
std::optional<ImportedScene> read_input_scene(const std::filesystem::path& file,
                                              MeshWarnings& warnings, std::ostream& err) {
  try {
    return read_mesh_file(file, warnings);
  } catch (const MeshReadError& error) {
    err << "animate3d: " << error.what() << '\n';
    return std::nullopt;
  }
}

// The same, its warnings printed to `err`.
std::optional<ImportedScene> read_command_scene(const std::filesystem::path& file,
                                                std::ostream& err) {
  MeshWarnings warnings;
  std::optional<ImportedScene> scene = read_input_scene(file, warnings, err);
  for (const auto& warning : warnings) err << "warning: " << warning << '\n';
  return scene;
}

// The surface alone.
std::optional<RawMesh> read_command_mesh(const std::filesystem::path& file, std::ostream& err) {
  std::optional<ImportedScene> scene = read_command_scene(file, err);
  if (!scene) return std::nullopt;
  return std::move(scene->mesh);
}

void print_report_text(const std::filesystem::path& file, const MeshReport& report,
                       std::ostream& out) {
  auto row = [&](const char* name, auto value) {
    out << "  " << std::left << std::setw(24) << name << value << '\n';
  };
  out << file.string() << '\n';
  row("vertices", report.vertices);
  row("faces", report.faces);
  row("components", report.components);
  row("boundary loops", report.boundary_loops);
  row("non-manifold edges", report.non_manifold_edges);
  row("non-manifold vertices", report.non_manifold_vertices);
  row("degenerate faces", report.degenerate_faces);
  row("unreferenced vertices", report.unreferenced_vertices);
  row("Euler characteristic", report.euler_characteristic);
  const auto& box = report.bbox;
  out << "  " << std::left << std::setw(24) << "bounding box"
      << "(" << box.min.x << ", " << box.min.y << ", " << box.min.z << ") to (" << box.max.x << ", "
      << box.max.y << ", " << box.max.z << ")\n";
}

int run_info(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file;
  std::optional<UpAxis> up;
  bool json = false;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--json") {
      json = true;
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (arg.starts_with("--")) {
      throw UsageError("info: unknown option " + arg);
    } else {
      take_operand(file, arg, "info takes one MESH");
    }
  }
  if (!file) throw UsageError("info needs a MESH");

  MeshWarnings warnings;
  // Scene files may carry the artist's skeleton, which info shows beside the surface.
  std::optional<RawMesh> mesh;
  FileSkeleton file_skeleton;
  UpAxisChoice up_axis;
  try {
    ImportedScene scene = read_mesh_file(*file, warnings);
    up_axis = choose_up_axis(scene, up);
    mesh = std::move(scene.mesh);
    file_skeleton = std::move(scene.skeleton);
  } catch (const MeshReadError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  }
  const MeshReport report = compute_mesh_report(*mesh);
  // The parts as the rig sees them: after clean-up, numbered as `rig --body` takes them.
  const CleanMesh clean = clean_mesh(*mesh);
  const ModelParts model = find_model_parts(clean.mesh, {});
  if (json) {
    nlohmann::ordered_json doc = {
        {"file", file->string()},
        {"vertices", report.vertices},
        {"faces", report.faces},
        {"components", report.components},
        {"boundary_loops", report.boundary_loops},
        {"non_manifold_edges", report.non_manifold_edges},
        {"non_manifold_vertices", report.non_manifold_vertices},
        {"degenerate_faces", report.degenerate_faces},
        {"unreferenced_vertices", report.unreferenced_vertices},
        {"euler_characteristic", report.euler_characteristic},
        {"bbox_min", to_json(report.bbox.min)},
        {"bbox_max", to_json(report.bbox.max)},
        {"up_axis", up_axis_json(up_axis)},
        {"warnings", warnings},
        {"cleanup", cleanup_json(clean.report)},
        {"parts", parts_json(model.parts, model.shapes, model.roles)},
    };
    if (!file_skeleton.empty()) {
      nlohmann::ordered_json joints = nlohmann::ordered_json::array();
      for (std::size_t j = 0; j < file_skeleton.size(); ++j) {
        const glm::dvec3& p = file_skeleton.positions[j];
        joints.push_back({{"name", file_skeleton.names[j]},
                          {"parent", file_skeleton.parents[j]},
                          {"position", {p.x, p.y, p.z}}});
      }
      doc["file_skeleton"] = {{"joints", joints}};
    }
    out << doc.dump(2) << '\n';
  } else {
    print_report_text(*file, report, out);
    out << "  " << std::left << std::setw(24) << "up axis" << (up_axis.axis == UpAxis::kZ ? 'Z' : 'Y')
        << " (" << up_axis.source << ": " << up_axis.evidence << ")\n";
    const MeshCleanupReport& c = clean.report;
    out << "  " << std::left << std::setw(24) << "clean-up" << c.vertices_merged
        << " vertices welded, " << c.degenerate_faces_removed << " degenerate and "
        << c.duplicate_faces_removed << " duplicate faces dropped\n";
    out << "  " << std::left << std::setw(24) << "parts" << model.parts.parts.size() << " ("
        << model.roles.body_parts() << " body";
    for (PartRole role : {PartRole::kAccessory, PartRole::kProp}) {
      const auto n = std::count(model.roles.roles.begin(), model.roles.roles.end(), role);
      if (n > 0)
        out << ", " << n << ' '
            << (n == 1                    ? part_role_name(role)
                : role == PartRole::kProp ? "props"
                                          : "accessories");
    }
    out << ")\n";
    if (model.parts.parts.size() > 1)
      for (std::size_t p = 0; p < model.parts.parts.size(); ++p)
        out << "    " << std::setw(4) << std::right << p << std::left << "  " << std::setw(10)
            << part_role_name(model.roles.roles[p]) << std::setw(8)
            << model.parts.parts[p].triangles.size() << model.roles.reasons[p] << '\n';
    if (!file_skeleton.empty()) {
      out << "  " << std::left << std::setw(24) << "file skeleton" << file_skeleton.size()
          << " joints, root " << file_skeleton.names.front() << '\n';
    }
    for (const auto& warning : warnings) err << "warning: " << warning << '\n';
  }
  return kExitOk;
}

int run_rig(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file;
  std::filesystem::path out_dir = ".";
  bool json = false;
  RigParams params;
  std::optional<UpAxis> up;
  std::string names = "generic";
  bool flip_sides = false;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--json") {
      json = true;
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (arg == "--names") {
      names = cursor.value_of(arg);
      const auto& presets = joint_name_presets();
      if (std::find(presets.begin(), presets.end(), names) == presets.end())
        throw UsageError("--names takes generic, labels or mixamo, not '" + names + "'");
    } else if (arg == "--flip-sides") {
      flip_sides = true;
    } else if (arg == "--out") {
      out_dir = cursor.value_of(arg);
    } else if (arg == "--resolution") {
      params.resolution = parse_positive_int(cursor.value_of(arg), arg);
    } else if (arg == "--voxels-per-radius") {
      params.voxels_per_radius = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--threshold") {
      params.threshold = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--spur-length") {
      params.spur_length = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--min-limb-volume") {
      params.min_limb_volume = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--no-radius-cue") {
      params.radius_cue = false;
    } else if (arg == "--no-weights") {
      params.skin_weights = false;
    } else if (arg == "--body") {
      params.body_parts = parse_part_list(cursor.value_of(arg), arg);
    } else if (arg == "--accessory-volume") {
      params.accessory_volume = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--weight-falloff") {
      params.weights.falloff = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--weight-smoothing") {
      const std::string& value = cursor.value_of(arg);
      params.weights.smoothing = value == "0" ? 0 : parse_positive_int(value, arg);
    } else if (arg.starts_with("--")) {
      throw UsageError("rig: unknown option " + arg);
    } else {
      take_operand(file, arg, "rig takes one MESH");
    }
  }
  if (!file) throw UsageError("rig needs a MESH");

  const std::optional<ImportedScene> scene = read_command_scene(*file, err);
  if (!scene) return kExitBadInput;
  const RawMesh* mesh = &scene->mesh;
  const RigJob job{mesh, params};
  if (const std::string problem = job.Validate(); !problem.empty())
    throw UsageError("rig: " + problem);
  RigResult result;
  try {
    result = job.Run();
  } catch (const RigError& error) {
    err << "animate3d: " << file->string() << ": " << error.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& error) {  // --body naming a part the model lacks
    throw UsageError("rig: " + std::string(error.what()));
  }

  // What each joint is, from the shape standing on its up axis; the names the preset gives.
  const UpAxisChoice up_axis = choose_up_axis(*scene, up);
  const JointLabels labels =
      label_joints(result.skeleton, {up_vector(up_axis.axis), flip_sides});
  const std::vector<std::string> joint_names =
      preset_joint_names(result.skeleton, labels, names);
  for (std::size_t j = 0; j < joint_names.size(); ++j)
    result.skeleton.joints[j].name = joint_names[j];

  const std::filesystem::path skeleton_file = out_dir / (file->stem().string() + ".skel");
  const std::filesystem::path weights_file = out_dir / (file->stem().string() + ".weights");
  try {
    std::filesystem::create_directories(out_dir);
    write_skeleton(skeleton_file, result.skeleton);
    if (!result.weights.vertices.empty())
      write_skin_weights(weights_file, result.weights, result.skeleton);
  } catch (const std::exception& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  if (json) {
    nlohmann::ordered_json report = rig_report_json(*mesh, params, result);
    report["up_axis"] = up_axis_json(up_axis);
    add_labels_json(report, labels, names);
    out << report.dump(2) << '\n';
  } else {
    out << skeleton_file.string() << ": " << result.skeleton.joints.size() << " joints, "
        << result.skeleton.bone_count() << " bones (" << count_end_joints(result.skeleton)
        << " ends, " << count_junction_joints(result.skeleton) << " junctions) from "
        << result.thinned.points.size() << " skeleton points, " << result.pruned.points.size()
        << " after pruning, in " << int(result.total_ms + 0.5) << " ms\n";
    if (!result.weights.vertices.empty()) {
      out << weights_file.string() << ": " << result.weights.vertices.size()
          << " vertices bound to " << result.weights_report.influences << " joints ("
          << result.weights_report.avg_influences << " influences a vertex on average)\n";
    }
    if (result.weights_report.unbound_vertices > 0)
      err << "warning: " << result.weights_report.unbound_vertices
          << " vertices have no path through the inside to any bone (a loose part with no bone "
             "in it, or too thin for the voxels); each is bound to the nearest bone\n";
  }
  return kExitOk;
}

std::optional<Clip> read_input_clip(const std::filesystem::path& file, std::ostream& err,
                                    ClipFileKind* kind = nullptr) {
  try {
    return read_clip(file, kind);
  } catch (const TextFileError& error) {
    err << "animate3d: " << error.what() << '\n';
    return std::nullopt;
  }
}

// Warns on `err` about the clip's joints the skeleton lacks (their tracks move nothing).
BoundClip bind_clip_warning(const Clip& clip, const std::filesystem::path& clip_file,
                            const Skeleton& skeleton, const std::filesystem::path& skel_file,
                            std::ostream& err) {
  std::vector<std::string> unknown;
  BoundClip bound = bind_clip(clip, skeleton, &unknown);
  for (const auto& name : unknown)
    err << "warning: " << skel_file.string() << " has no joint '" << name << "' of "
        << clip_file.string() << '\n';
  return bound;
}

// The clip's pose of the skeleton at `frame` (fractions allowed; untracked joints at rest):
// what `pose --anim --frame` bends the mesh into and `anim joints` prints.
Pose clip_pose(const Clip& clip, const std::filesystem::path& clip_file, const Skeleton& skeleton,
               const std::filesystem::path& skel_file, double frame, std::ostream& err) {
  Pose pose = Pose::rest(skeleton);
  evaluate_pose(bind_clip_warning(clip, clip_file, skeleton, skel_file, err), frame, pose);
  return pose;
}

// JOINT:X,Y,Z (or JOINT:S where `single` allows one number for all three).
std::pair<std::string, glm::dvec3> parse_joint_vector(const std::string& text,
                                                      const std::string& option, bool single) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw UsageError(option + " takes JOINT:X,Y,Z, not '" + text + "'");
  const std::string joint = text.substr(0, colon), values = text.substr(colon + 1);
  std::vector<double> numbers;
  for (std::size_t start = 0; start <= values.size();) {
    const std::size_t comma = std::min(values.find(',', start), values.size());
    numbers.push_back(parse_number(values.substr(start, comma - start), option));
    start = comma + 1;
  }
  if (single && numbers.size() == 1) return {joint, glm::dvec3(numbers[0])};
  if (numbers.size() != 3)
    throw UsageError(option + " takes three numbers after the joint name, not '" + values + "'");
  return {joint, glm::dvec3(numbers[0], numbers[1], numbers[2])};
}

int run_pose(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file, skel, weights_file, output;
  SkinningMethod method = SkinningMethod::kLinear;
  struct Edit {
    char kind;  // 'r', 't' or 's'
    std::string joint;
    glm::dvec3 value;
  };
  std::vector<Edit> edits;
  std::optional<std::filesystem::path> anim;
  std::optional<double> frame;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--anim") {
      anim = cursor.value_of(arg);
    } else if (arg == "--frame") {
      frame = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--skel") {
      skel = cursor.value_of(arg);
    } else if (arg == "--weights") {
      weights_file = cursor.value_of(arg);
    } else if (arg == "-o" || arg == "--out") {
      output = cursor.value_of(arg);
    } else if (arg == "--rotate" || arg == "--translate" || arg == "--scale") {
      const auto [joint, value] = parse_joint_vector(cursor.value_of(arg), arg, arg == "--scale");
      edits.push_back({arg[2], joint, value});
    } else if (arg == "--method") {
      const std::string& name = cursor.value_of(arg);
      if (name == "lbs")
        method = SkinningMethod::kLinear;
      else if (name == "dqs")
        method = SkinningMethod::kDualQuaternion;
      else
        throw UsageError("--method takes lbs or dqs, not '" + name + "'");
    } else if (arg.starts_with("-")) {
      throw UsageError("pose: unknown option " + arg);
    } else {
      take_operand(file, arg, "pose takes one MESH");
    }
  }
  if (!file) throw UsageError("pose needs a MESH");
  if (!skel) throw UsageError("pose needs --skel S (from animate3d rig)");
  if (!weights_file) throw UsageError("pose needs --weights W (from animate3d rig)");
  if (!output) throw UsageError("pose needs -o OUT.obj or OUT.off");
  if (anim.has_value() != frame.has_value()) throw UsageError("--anim and --frame go together");
  const std::string extension = output->extension().string();
  if (extension != ".obj" && extension != ".off" && extension != ".OBJ" && extension != ".OFF")
    throw UsageError("-o must name an .obj or .off file, not '" + output->string() + "'");
  std::error_code same_error;
  if (std::filesystem::equivalent(*file, *output, same_error))
    throw UsageError("-o would overwrite the input mesh; choose another name");

  MeshWarnings warnings;
  std::optional<RawMesh> mesh;
  if (std::optional<ImportedScene> scene = read_input_scene(*file, warnings, err))
    mesh = std::move(scene->mesh);
  if (!mesh) return kExitBadInput;
  Skeleton skeleton;
  SkinWeights weights;
  try {
    skeleton = read_skeleton(*skel);
    weights = read_skin_weights(*weights_file, skeleton);
  } catch (const TextFileError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  }
  if (const std::string problem = check_skin_weights(weights, skeleton, mesh->positions.size());
      !problem.empty()) {
    err << "animate3d: " << weights_file->string() << " does not fit " << file->string() << ": "
        << problem << '\n';
    return kExitBadInput;
  }
  Pose pose = Pose::rest(skeleton);
  if (anim) {
    const std::optional<Clip> clip = read_input_clip(*anim, err);
    if (!clip) return kExitBadInput;
    pose = clip_pose(*clip, *anim, skeleton, *skel, *frame, err);
  }
  for (const Edit& edit : edits) {
    const int joint = skeleton.find(edit.joint);
    if (joint < 0) {
      err << "animate3d: " << skel->string() << " has no joint '" << edit.joint << "'\n";
      return kExitBadInput;
    }
    JointTransform& local = pose.local[std::size_t(joint)];
    if (edit.kind == 'r') local.rotation = rotation_from_euler_degrees(edit.value) * local.rotation;
    if (edit.kind == 't') local.translation += edit.value;
    if (edit.kind == 's') local.scale *= edit.value;
  }
  RawMesh posed = *mesh;
  posed.positions =
      skin_positions(mesh->positions, weights, compute_skinning_transforms(skeleton, pose), method);
  try {
    write_mesh(*output, posed);
  } catch (const std::exception& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  out << output->string() << ": " << posed.positions.size() << " vertices posed with "
      << skinning_method_name(method) << " (" << edits.size() << " joint edits)\n";
  return kExitOk;
}

int write_output_clip(const std::filesystem::path& file, const Clip& clip, ClipFileKind kind,
                      std::ostream& out, std::ostream& err) {
  try {
    write_clip(file, clip, kind);
  } catch (const std::exception& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  out << file.string() << ": " << clip_file_kind_name(kind) << ", " << clip.tracks.size()
      << " joints, " << clip.key_count() << " keys, frames " << clip.first_frame << " to "
      << clip.last_frame << " at " << clip.frame_rate << " fps\n";
  return kExitOk;
}

// `anim joints`: where the skeleton's joints stand at a frame of the clip, in mesh coordinates
// (the pose `pose --anim --frame` bends the mesh into).
int print_clip_joints(const Clip& clip, const std::filesystem::path& clip_file,
                      const Skeleton& skeleton, const std::filesystem::path& skel_file,
                      double frame, bool json, std::ostream& out, std::ostream& err) {
  const std::vector<glm::dvec3> positions =
      posed_joint_positions(skeleton, clip_pose(clip, clip_file, skeleton, skel_file, frame, err));
  if (json) {
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (std::size_t j = 0; j < positions.size(); ++j)
      joints.push_back({{"name", skeleton.joints[j].name},
                        {"position", {positions[j].x, positions[j].y, positions[j].z}}});
    out << nlohmann::ordered_json{{"joints", joints}}.dump(2) << '\n';
  } else {
    std::string line;
    for (std::size_t j = 0; j < positions.size(); ++j) {
      line = skeleton.joints[j].name;
      for (int axis = 0; axis < 3; ++axis) {
        line += ' ';
        append_number(line, positions[j][axis]);
      }
      out << line << '\n';
    }
  }
  return kExitOk;
}

// `anim export-bvh`: the skeleton posed by the clip, frame by frame, as a BVH file.
int export_clip_bvh(const Clip& clip, const std::filesystem::path& clip_file,
                    const Skeleton& skeleton, const std::filesystem::path& skel_file,
                    const std::filesystem::path& output, std::ostream& out, std::ostream& err) {
  bind_clip_warning(clip, clip_file, skeleton, skel_file, err);
  BvhMotion motion;
  try {
    motion = bvh_from_clip(skeleton, clip);
  } catch (const std::invalid_argument& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  }
  try {
    write_bvh(output, motion);
  } catch (const std::exception& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  const auto end_sites = std::count_if(motion.joints.begin(), motion.joints.end(),
                                       [](const BvhJoint& joint) { return joint.end_site; });
  out << output.string() << ": " << motion.joints.size() - std::size_t(end_sites) << " joints, "
      << end_sites << (end_sites == 1 ? " End Site, " : " End Sites, ") << motion.channel_count()
      << " channels, " << motion.frame_count << " frames at " << clip.frame_rate << " fps\n";
  return kExitOk;
}

int run_anim(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const char* actions = "info, bake, reduce, joints or export-bvh";
  if (args.size() < 2) throw UsageError(std::string("anim needs ") + actions);
  const std::string& action = args[1];
  if (action != "info" && action != "bake" && action != "reduce" && action != "joints" &&
      action != "export-bvh")
    throw UsageError(std::string("anim takes ") + actions + ", not '" + action + "'");
  const bool needs_skel = action == "joints" || action == "export-bvh";
  std::optional<std::filesystem::path> file, output, skel;
  std::optional<double> tolerance, frame;
  bool json = false;
  ArgumentCursor cursor(args, 2);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if ((arg == "-o" || arg == "--out") && action != "info" && action != "joints") {
      output = cursor.value_of(arg);
    } else if (arg == "--tolerance" && action == "reduce") {
      tolerance = parse_number(cursor.value_of(arg), arg);
      if (!(*tolerance > 0.0)) throw UsageError("--tolerance must be more than 0");
    } else if (arg == "--skel" && (action == "info" || needs_skel)) {
      skel = cursor.value_of(arg);
    } else if (arg == "--frame" && action == "joints") {
      frame = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--json" && (action == "info" || action == "joints")) {
      json = true;
    } else if (arg.starts_with("-")) {
      throw UsageError("anim " + action + ": unknown option " + arg);
    } else {
      take_operand(file, arg, "anim " + action + " takes one FILE.a3d");
    }
  }
  if (!file) throw UsageError("anim " + action + " needs a FILE.a3d");
  if (needs_skel && !skel) throw UsageError("anim " + action + " needs --skel S");
  if (action == "joints" && !frame) throw UsageError("anim joints needs --frame F");
  if (action == "bake" || action == "reduce" || action == "export-bvh") {
    const char* kind = action == "export-bvh" ? "OUT.bvh" : "OUT.a3d";
    if (!output) throw UsageError("anim " + action + " needs -o " + kind);
    std::error_code same_error;
    if (std::filesystem::equivalent(*file, *output, same_error))
      throw UsageError("-o would overwrite the input; choose another name");
    std::string extension = output->extension().string();
    for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (action == "export-bvh" && extension != ".bvh")
      throw UsageError("-o must name a .bvh file, not '" + output->string() + "'");
  }
  if (action == "reduce" && !tolerance) throw UsageError("anim reduce needs --tolerance T");
  ClipFileKind kind = ClipFileKind::kKeyFrames;
  const std::optional<Clip> clip = read_input_clip(*file, err, &kind);
  if (!clip) return kExitBadInput;
  if (const std::string problem = clip->validate(); !problem.empty()) {
    err << "animate3d: " << file->string() << ": " << problem << '\n';
    return kExitBadInput;
  }
  if (action == "bake")
    return write_output_clip(*output, bake_clip(*clip), ClipFileKind::kFrames, out, err);
  if (action == "reduce")
    return write_output_clip(*output, reduce_clip(*clip, *tolerance), ClipFileKind::kKeyFrames, out,
                             err);
  if (needs_skel) {
    Skeleton skeleton;
    try {
      skeleton = read_skeleton(*skel);
    } catch (const TextFileError& error) {
      err << "animate3d: " << error.what() << '\n';
      return kExitBadInput;
    }
    if (action == "joints")
      return print_clip_joints(*clip, *file, skeleton, *skel, *frame, json, out, err);
    return export_clip_bvh(*clip, *file, skeleton, *skel, *output, out, err);
  }

  std::vector<std::string> unknown;
  if (skel) {
    try {
      bind_clip(*clip, read_skeleton(*skel), &unknown);
    } catch (const TextFileError& error) {
      err << "animate3d: " << error.what() << '\n';
      return kExitBadInput;
    }
  }
  if (json) {
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (const Track& track : clip->tracks)
      joints.push_back({{"name", track.joint}, {"keys", track.keys.size()}});
    nlohmann::ordered_json doc = {
        {"file", file->string()},
        {"kind", clip_file_kind_name(kind)},
        {"frame_rate", clip->frame_rate},
        {"first_frame", clip->first_frame},
        {"last_frame", clip->last_frame},
        {"frames", clip->frame_count()},
        {"duration_s", clip->frame_count() / clip->frame_rate},
        {"extrapolation", extrapolation_name(clip->extrapolation)},
        {"keys", clip->key_count()},
        {"joints", joints},
    };
    if (skel) doc["unknown_joints"] = unknown;
    out << doc.dump(2) << '\n';
  } else {
    out << file->string() << ": " << clip_file_kind_name(kind) << ", frames " << clip->first_frame
        << " to " << clip->last_frame << " at " << clip->frame_rate << " fps ("
        << clip->frame_count() / clip->frame_rate << " s), "
        << extrapolation_name(clip->extrapolation) << ", " << clip->tracks.size() << " joints, "
        << clip->key_count() << " keys\n";
    for (const Track& track : clip->tracks)
      out << "  " << track.joint << ": " << track.keys.size() << " keys\n";
    if (!unknown.empty()) {
      err << "warning: " << skel->string() << " has no joint";
      for (const auto& name : unknown) err << " '" << name << "'";
      err << "; those tracks will not move anything\n";
    }
  }
  return kExitOk;
}

// Prints the codecs; runs without a window.
int list_codecs(std::ostream& out) {
  for (const VideoCodecInfo& codec : list_avi_codecs())
    out << codec.name << (codec.name == kDefaultVideoCodec ? " (default)" : "")
        << (codec.lossless ? " lossless" : "") << ": " << codec.description << '\n';
  return kExitOk;
}

CommandLineOutcome parse_render(const std::vector<std::string>& args, std::ostream& out) {
  RenderRequest request;
  bool has_input = false;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--list-codecs") {
      return list_codecs(out);
    } else if (arg == "-o" || arg == "--out") {
      request.output = cursor.value_of(arg);
    } else if (arg == "--size") {
      const std::string& size = cursor.value_of(arg);
      const auto x = size.find('x');
      if (x == std::string::npos)
        throw UsageError("--size takes WxH, such as 1280x720, not '" + size + "'");
      request.width = parse_positive_int(size.substr(0, x), "--size width");
      request.height = parse_positive_int(size.substr(x + 1), "--size height");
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
      const std::string& name = cursor.value_of(arg);
      if (name != "lbs" && name != "dqs")
        throw UsageError("--method takes lbs or dqs, not '" + name + "'");
      request.dual_quaternion = name == "dqs";
    } else if (arg == "--view") {
      request.view = cursor.value_of(arg);
      if (request.view != "front" && request.view != "right" && request.view != "top")
        throw UsageError("--view takes front, right or top, not '" + request.view + "'");
    } else if (arg == "--up") {
      request.up = take_up_axis(cursor);
    } else if (arg.starts_with("-")) {
      throw UsageError("render: unknown option " + arg);
    } else if (has_input) {
      throw UsageError("render takes one PROJECT_OR_MESH");
    } else {
      request.input = arg;
      has_input = true;
    }
  }
  if (!has_input) throw UsageError("render needs a PROJECT_OR_MESH");
  if (request.output.empty()) throw UsageError("render needs -o OUT.avi");
  std::string extension = request.output.extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".avi")
    throw UsageError("-o must name an .avi file, not '" + request.output.string() + "'");
  if (request.skel.has_value() != request.weights.has_value())
    throw UsageError("--skel and --weights go together");
  if (request.anim && !request.skel) throw UsageError("--anim needs --skel and --weights");
  return request;
}

int run_project(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() < 2) throw UsageError("project needs new or info");
  const std::string& action = args[1];
  if (action != "new" && action != "info")
    throw UsageError("project takes new or info, not '" + action + "'");
  std::optional<std::filesystem::path> input, output, skel, weights_file, anim;
  std::optional<UpAxis> up;
  bool rig = false, json = false;
  ArgumentCursor cursor(args, 2);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (action == "new" && arg == "--up") {
      up = take_up_axis(cursor);
    } else if (action == "new" && (arg == "-o" || arg == "--out")) {
      output = cursor.value_of(arg);
    } else if (action == "new" && arg == "--rig") {
      rig = true;
    } else if (action == "new" && arg == "--skel") {
      skel = cursor.value_of(arg);
    } else if (action == "new" && arg == "--weights") {
      weights_file = cursor.value_of(arg);
    } else if (action == "new" && arg == "--anim") {
      anim = cursor.value_of(arg);
    } else if (action == "info" && arg == "--json") {
      json = true;
    } else if (arg.starts_with("-")) {
      throw UsageError("project " + action + ": unknown option " + arg);
    } else {
      take_operand(input, arg, "project " + action + " takes one input");
    }
  }
  if (!input)
    throw UsageError(action == "new" ? "project new needs a MESH"
                                     : "project info needs NAME.a3dproj");
  if (action == "info") {
    LoadedProject loaded;
    try {
      loaded = load_project(*input);
    } catch (const ProjectError& error) {
      err << "animate3d: " << error.what() << '\n';
      return kExitBadInput;
    }
    const Project& p = loaded.project;
    if (json) {
      nlohmann::ordered_json clips = nlohmann::ordered_json::array();
      for (const ProjectClip& c : p.clips)
        clips.push_back(
            {{"name", c.name}, {"frames", c.clip.frame_count()}, {"keys", c.clip.key_count()}});
      const nlohmann::ordered_json doc = {
          {"project", input->string()},
          {"mesh",
           {{"name", p.mesh_name},
            {"vertices", loaded.mesh.positions.size()},
            {"faces", loaded.mesh.triangles.size()}}},
          {"up_axis", up_axis_json(p.up_axis ? UpAxisChoice{*p.up_axis, "project", "saved with the project"}
                                             : choose_up_axis({loaded.mesh, loaded.file_skeleton, loaded.file_up_axis}, std::nullopt))},
          {"joints", p.skeleton ? p.skeleton->joints.size() : 0},
          {"weights", p.weights.has_value()},
          {"clips", clips},
          {"render",
           {{"width", p.render.video.width},
            {"height", p.render.video.height},
            {"frame_rate", p.render.video.frame_rate},
            {"codec", p.render.video.codec},
            {"first_frame", p.render.first_frame},
            {"last_frame", p.render.last_frame}}},
          {"problems", loaded.problems},
      };
      out << doc.dump(2) << '\n';
    } else {
      out << input->string() << ": " << p.mesh_name << " (" << loaded.mesh.positions.size()
          << " vertices), "
          << (p.skeleton ? std::to_string(p.skeleton->joints.size()) + " joints" : "no skeleton")
          << ", " << (p.weights ? "weights" : "no weights") << ", " << p.clips.size() << " clips\n";
      for (const auto& problem : loaded.problems) err << "warning: " << problem << '\n';
    }
    return kExitOk;
  }

  if (!output) throw UsageError("project new needs -o NAME.a3dproj");
  if (!is_project_path(*output)) throw UsageError("-o must name a folder ending in .a3dproj");
  if (rig && skel) throw UsageError("--rig and --skel both give a skeleton: choose one");
  if (skel.has_value() != weights_file.has_value())
    throw UsageError("--skel and --weights go together");
  Project project;
  MeshWarnings warnings;
  std::optional<RawMesh> mesh;
  try {
    project = project_from_mesh(*input);
    project.up_axis = up;
    mesh = read_raw_mesh(*input, warnings);
  } catch (const MeshReadError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  }
  try {
    if (rig) {
      const RigResult result = RigJob{&*mesh, RigParams{}}.Run();
      project.skeleton = result.skeleton;
      project.weights = result.weights;
    } else if (skel) {
      project.skeleton = read_skeleton(*skel);
      project.weights = read_skin_weights(*weights_file, *project.skeleton);
      if (const std::string problem =
              check_skin_weights(*project.weights, *project.skeleton, mesh->positions.size());
          !problem.empty())
        throw TextFileError(*weights_file, 0, "does not fit " + input->string() + ": " + problem);
    }
    if (anim) project.clips.push_back({anim->stem().string(), read_clip(*anim)});
  } catch (const TextFileError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  } catch (const RigError& error) {
    err << "animate3d: " << input->string() << ": " << error.what() << '\n';
    return kExitBadInput;
  }
  if (!project.clips.empty()) {
    project.render.first_frame = project.clips[0].clip.first_frame;
    project.render.last_frame = project.clips[0].clip.last_frame;
    project.render.video.frame_rate = project.clips[0].clip.frame_rate;
  }
  try {
    save_project(*output, project);
  } catch (const std::exception& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  out << output->string() << ": " << project.mesh_name << ", "
      << (project.skeleton ? std::to_string(project.skeleton->joints.size()) + " joints"
                           : "no skeleton")
      << ", " << project.clips.size() << " clips\n";
  return kExitOk;
}

int run_retarget(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> input, output, skel, map_file, mesh_file, graph_dir;
  std::vector<int> graph_frames;
  std::optional<UpAxis> up;
  bool json = false, flip_sides = false;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "-o" || arg == "--out") {
      output = cursor.value_of(arg);
    } else if (arg == "--skel") {
      skel = cursor.value_of(arg);
    } else if (arg == "--map") {
      map_file = cursor.value_of(arg);
    } else if (arg == "--mesh") {
      mesh_file = cursor.value_of(arg);
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (arg == "--flip-sides") {
      flip_sides = true;
    } else if (arg == "--json") {
      json = true;
    } else if (arg == "--graph-out") {
      graph_dir = cursor.value_of(arg);
    } else if (arg == "--graph-frames") {
      const std::string list = cursor.value_of(arg);
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        graph_frames.push_back(parse_positive_int(list.substr(at, comma - at), arg));
        at = comma + 1;
      }
    } else if (arg.starts_with("-")) {
      throw UsageError("retarget: unknown option " + arg);
    } else {
      take_operand(input, arg, "retarget takes one MOTION.bvh");
    }
  }
  if (!input) throw UsageError("retarget needs a MOTION.bvh");
  if (!skel) throw UsageError("retarget needs --skel S: the skeleton the motion goes onto");
  if (!output) throw UsageError("retarget needs -o CLIP.a3d");
  const auto start = std::chrono::steady_clock::now();
  BvhMotion motion;
  Skeleton skeleton;
  std::vector<std::pair<std::string, std::string>> overrides;
  try {
    motion = read_bvh(*input);
    skeleton = read_skeleton(*skel);
    if (map_file) overrides = read_retarget_map(*map_file);
  } catch (const TextFileError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  }
  const double read_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (motion.declared_frames >= 0)
    err << "warning: " << input->string() << ": 'Frames: " << motion.declared_frames
        << "' but the file holds " << motion.frame_count << " frames; all are read\n";
  // Which way our skeleton stands: --up, else its mesh's, else what makes it a body.
  if (!up && mesh_file) {
    const std::optional<ImportedScene> scene = read_command_scene(*mesh_file, err);
    if (!scene) return kExitBadInput;
    up = choose_up_axis(*scene, std::nullopt).axis;
  }
  const UpAxis axis = up.value_or(guess_skeleton_up_axis(skeleton));
  MotionRetarget result;
  try {
    result = retarget_motion(motion, skeleton, axis, overrides, flip_sides);
  } catch (const std::invalid_argument& error) {
    err << "animate3d: " << input->string() << " onto " << skel->string() << ": " << error.what()
        << '\n';
    return kExitBadInput;
  }
  try {
    write_clip(*output, result.clip, ClipFileKind::kFrames);
    // The capture's bones at chosen frames, where they stand on our mesh, as line graphs
    // `open --graph` draws over the posed figure.
    if (graph_dir) {
      std::filesystem::create_directories(*graph_dir);
      const RetargetJob job{&skeleton, &result.target_labels, up_vector(axis), &motion, &result.mapping};
      for (const int frame : graph_frames) {
        if (frame > motion.frame_count)
          throw UsageError("--graph-frames: the capture has " + std::to_string(motion.frame_count) + " frames");
        LineGraph graph;
        for (const glm::dvec3& p : capture_in_mesh(job, frame - 1)) graph.points.push_back(p);
        for (std::size_t j = 0; j < motion.joints.size(); ++j)
          if (motion.joints[j].parent >= 0) graph.edges.push_back({motion.joints[j].parent, int(j)});
        write_line_graph(*graph_dir / ("capture-" + std::to_string(frame) + ".obj"), graph,
                         input->filename().string() + " at frame " + std::to_string(frame));
      }
    }
  } catch (const FileError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  if (json) {
    nlohmann::ordered_json doc = retarget_json(result, skeleton, motion);
    doc["up_axis"] = up_axis_name(axis);
    doc["timings_ms"]["read"] = read_ms;
    out << doc.dump(2) << '\n';
  } else {
    out << output->string() << ": " << result.clip.frame_count() << " frames at "
        << result.clip.frame_rate << " fps, " << result.mapping.anchors.size() << " of "
        << skeleton.joints.size() << " joints following the capture (mean bone angle "
        << std::fixed << std::setprecision(1) << result.report.mean_bone_angle_deg << " degrees)\n";
    for (const std::string& note : result.mapping.notes) err << "note: " << note << '\n';
  }
  return kExitOk;
}

int run_export(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> input, output, skel, weights_file;
  std::vector<std::filesystem::path> anims;
  std::optional<UpAxis> up;
  std::string names = "generic";
  bool flip_sides = false;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "-o" || arg == "--out") {
      output = cursor.value_of(arg);
    } else if (arg == "--names") {
      names = cursor.value_of(arg);
      const auto& presets = joint_name_presets();
      if (std::find(presets.begin(), presets.end(), names) == presets.end())
        throw UsageError("--names takes generic, labels or mixamo, not '" + names + "'");
    } else if (arg == "--flip-sides") {
      flip_sides = true;
    } else if (arg == "--skel") {
      skel = cursor.value_of(arg);
    } else if (arg == "--weights") {
      weights_file = cursor.value_of(arg);
    } else if (arg == "--anim") {
      anims.push_back(cursor.value_of(arg));
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (arg.starts_with("-")) {
      throw UsageError("export: unknown option " + arg);
    } else {
      take_operand(input, arg, "export takes one PROJECT_OR_MESH");
    }
  }
  if (!input) throw UsageError("export needs a project (NAME.a3dproj) or a MESH");
  if (!output) throw UsageError("export needs -o OUT.glb or OUT.gltf");
  std::string extension = output->extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (extension != ".glb" && extension != ".gltf")
    throw UsageError("-o must name a .glb or .gltf file, not '" + output->string() + "'");
  if (skel.has_value() != weights_file.has_value())
    throw UsageError("--skel and --weights go together");
  const bool project_input = is_project_path(*input);
  if (project_input && skel)
    throw UsageError("a project brings its own rig; --skel and --weights are for a bare mesh");
  if (!anims.empty() && !project_input && !skel)
    throw UsageError("--anim needs a rig: --skel and --weights, or a project");

  RawMesh mesh;
  std::string mesh_name;
  UpAxisChoice mesh_up;  // which way the mesh stands, for the joint labels behind --names
  std::optional<Skeleton> skeleton;
  std::optional<SkinWeights> weights;
  std::vector<ProjectClip> clips;
  if (project_input) {
    LoadedProject loaded;
    try {
      loaded = load_project(*input);
    } catch (const ProjectError& error) {
      err << "animate3d: " << error.what() << '\n';
      return kExitBadInput;
    }
    for (const auto& problem : loaded.problems) err << "warning: " << problem << '\n';
    mesh_up = loaded.project.up_axis
                  ? UpAxisChoice{*loaded.project.up_axis, "project", ""}
                  : choose_up_axis({loaded.mesh, {}, loaded.file_up_axis}, std::nullopt);
    mesh = std::move(loaded.mesh);
    mesh_name = std::filesystem::path(loaded.project.mesh_name).stem().string();
    if (loaded.project.skeleton && loaded.project.weights) {
      skeleton = std::move(loaded.project.skeleton);
      weights = std::move(loaded.project.weights);
      clips = std::move(loaded.project.clips);
    } else if (loaded.project.skeleton || !anims.empty()) {
      err << "animate3d: " << input->string()
          << ": the project has no complete rig (skeleton and weights) to export\n";
      return kExitBadInput;
    }
  } else {
    std::optional<ImportedScene> read = read_command_scene(*input, err);
    if (!read) return kExitBadInput;
    mesh_up = choose_up_axis(*read, std::nullopt);
    mesh = std::move(read->mesh);
    mesh_name = input->stem().string();
  }
  try {
    if (skel) {
      skeleton = read_skeleton(*skel);
      weights = read_skin_weights(*weights_file, *skeleton);
    }
    for (const auto& anim : anims) clips.push_back({anim.stem().string(), read_clip(anim)});
  } catch (const TextFileError& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitBadInput;
  }
  if (skeleton) {
    if (const std::string problem = check_skin_weights(*weights, *skeleton, mesh.positions.size());
        !problem.empty()) {
      err << "animate3d: " << (weights_file ? weights_file->string() : input->string())
          << " does not fit the mesh " << input->string() << ": " << problem << '\n';
      return kExitBadInput;
    }
  }

  if (skeleton && names != "generic") {
    // Engines' humanoid importers look for names they know: rename joints and clip tracks.
    const JointLabels labels =
        label_joints(*skeleton, {up_vector(up.value_or(mesh_up.axis)), flip_sides});
    const std::vector<std::string> renamed = preset_joint_names(*skeleton, labels, names);
    std::vector<std::pair<std::string, std::string>> pairs;
    for (std::size_t j = 0; j < renamed.size(); ++j) {
      pairs.push_back({skeleton->joints[j].name, renamed[j]});
      skeleton->joints[j].name = renamed[j];
    }
    for (ProjectClip& clip : clips) rename_tracks(clip.clip, pairs);
  }

  GltfExportInput request;
  request.mesh = &mesh;
  request.mesh_name = mesh_name;
  request.skeleton = skeleton ? &*skeleton : nullptr;
  request.weights = weights ? &*weights : nullptr;
  for (const ProjectClip& clip : clips) request.clips.push_back({clip.name, &clip.clip});
  request.z_up = up == UpAxis::kZ;
  const auto start = std::chrono::steady_clock::now();
  GltfExportReport report;
  try {
    report = export_gltf(*output, request);
  } catch (const FileError& error) {
    err << "animate3d: cannot write " << output->string() << ": " << error.problem() << '\n';
    return kExitCannotWrite;
  } catch (const std::invalid_argument& error) {
    err << "animate3d: " << input->string() << ": " << error.what() << '\n';
    return kExitBadInput;
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (const auto& warning : report.warnings) err << "warning: " << warning << '\n';
  out << output->string() << ": " << report.vertices << " vertices, " << report.triangles
      << " triangles, " << report.joints << " joints, " << report.animations << " animations ("
      << report.channels << " channels), written in " << std::fixed << std::setprecision(1) << ms
      << " ms\n";
  return kExitOk;
}

int run_mrg(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file, graph_out;
  bool json = false;
  MrgParams params;
  ArgumentCursor cursor(args, 1);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--json") {
      json = true;
    } else if (arg == "--levels") {
      const std::string& value = cursor.value_of(arg);
      params.levels = value == "0" ? 0 : parse_positive_int(value, arg);
    } else if (arg == "--base-points") {
      params.base_points = parse_positive_int(cursor.value_of(arg), arg);
    } else if (arg == "--graph-out") {
      graph_out = cursor.value_of(arg);
    } else if (arg.starts_with("--")) {
      throw UsageError("mrg: unknown option " + arg);
    } else {
      take_operand(file, arg, "mrg takes one MESH");
    }
  }
  if (!file) throw UsageError("mrg needs a MESH");

  const std::optional<RawMesh> mesh = read_command_mesh(*file, err);
  if (!mesh) return kExitBadInput;
  MrgJob job;
  job.mesh = &*mesh;
  job.params = params;
  if (const std::string problem = job.Validate(); !problem.empty())
    throw UsageError("mrg: " + problem);
  const MultiresolutionReebGraph mrg = job.Run();
  const ReebLevel& finest = mrg.finest();
  std::size_t inside = 0;
  std::vector<bool> node_inside;
  for (const ReebNode& node : finest.nodes) {
    node_inside.push_back(is_inside(*mesh, node.position));
    inside += node_inside.back();
  }
  if (graph_out) {
    LineGraph graph;
    for (const ReebNode& node : finest.nodes) graph.points.push_back(node.position);
    graph.edges = finest.edges;
    try {
      write_line_graph(*graph_out, graph,
                       "Multiresolution Reeb graph of " + file->filename().string() + ", " +
                           std::to_string(finest.intervals) + " intervals (" + version_string() +
                           ")");
    } catch (const std::exception& error) {
      err << "animate3d: " << error.what() << '\n';
      return kExitCannotWrite;
    }
  }
  if (json) {
    nlohmann::ordered_json nodes = nlohmann::ordered_json::array();
    for (std::size_t n = 0; n < finest.nodes.size(); ++n) {
      const ReebNode& node = finest.nodes[n];
      nodes.push_back({{"position", {node.position.x, node.position.y, node.position.z}},
                       {"interval", node.interval},
                       {"area", node.area},
                       {"inside", bool(node_inside[n])}});
    }
    nlohmann::ordered_json edges = nlohmann::ordered_json::array();
    for (const auto& [a, b] : finest.edges) edges.push_back({a, b});
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < mrg.levels.size(); ++k)
      levels.push_back({{"level", k},
                        {"intervals", mrg.levels[k].intervals},
                        {"nodes", mrg.levels[k].nodes.size()},
                        {"edges", mrg.levels[k].edges.size()},
                        {"loops", count_reeb_loops(mrg.levels[k])}});
    const nlohmann::ordered_json doc = {
        {"mesh", {{"vertices", mesh->positions.size()}, {"faces", mesh->triangles.size()}}},
        {"params", {{"levels", params.levels}, {"base_points", params.base_points}}},
        {"nodes", nodes},
        {"edges", edges},
        {"levels", levels},
        {"nodes_inside", inside},
        {"timings_ms",
         {{"geodesic", mrg.geodesic_ms}, {"regions", mrg.regions_ms}, {"total", mrg.total_ms}}},
    };
    out << doc.dump(2) << '\n';
  } else {
    out << file->string() << ": " << finest.nodes.size() << " nodes, " << finest.edges.size()
        << " edges at the finest level (" << finest.intervals << " intervals), "
        << count_reeb_loops(finest) << " loops; " << inside << " of " << finest.nodes.size()
        << " nodes inside the mesh; " << int(mrg.total_ms + 0.5) << " ms\n";
  }
  return kExitOk;
}

// The library file: --library, else the user's data directory (created on first use).
SkeletonLibraryStore open_library(const std::optional<std::filesystem::path>& given) {
  std::filesystem::path file = given ? *given : default_library_path();
  if (!given && !file.empty()) {
    std::error_code ignored;
    std::filesystem::create_directories(file.parent_path(), ignored);
  }
  return SkeletonLibraryStore(file);
}

nlohmann::ordered_json matches_json(const LibraryPlan& plan,
                                    const std::vector<LibraryEntry>& entries, std::size_t top) {
  nlohmann::ordered_json matches = nlohmann::ordered_json::array();
  for (std::size_t r = 0; r < plan.ranked.size() && r < top; ++r) {
    const LibraryEntry& entry = entries[plan.ranked[r].entry];
    const bool used = std::find(plan.used.begin(), plan.used.end(), r) != plan.used.end();
    matches.push_back({{"id", entry.id},
                       {"name", entry.name},
                       {"similarity", plan.ranked[r].similarity},
                       {"used", used}});
  }
  return matches;
}

void print_matches(const LibraryPlan& plan, const std::vector<LibraryEntry>& entries,
                   std::size_t top, std::ostream& out) {
  for (std::size_t r = 0; r < plan.ranked.size() && r < top; ++r) {
    const LibraryEntry& entry = entries[plan.ranked[r].entry];
    const bool used = std::find(plan.used.begin(), plan.used.end(), r) != plan.used.end();
    out << "  #" << std::left << std::setw(6) << entry.id << std::setw(28) << entry.name
        << std::fixed << std::setprecision(6) << plan.ranked[r].similarity << std::defaultfloat
        << (used ? "  used" : "") << '\n';
  }
}

int run_library(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() < 2) throw UsageError("library needs add, match, rig, list, remove or thumbnail");
  const std::string& action = args[1];
  if (action != "add" && action != "match" && action != "rig" && action != "list" &&
      action != "remove" && action != "thumbnail")
    throw UsageError("library takes add, match, rig, list, remove or thumbnail, not '" + action +
                     "'");
  std::optional<std::filesystem::path> picture;
  std::optional<std::filesystem::path> library_file, skel, out_dir;
  std::optional<std::string> operand, name;
  bool json = false, add_computed = false;
  std::size_t top = 10;
  LibraryParams params;
  ArgumentCursor cursor(args, 2);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--library") {
      library_file = cursor.value_of(arg);
    } else if (arg == "--json" && (action == "match" || action == "list" || action == "rig")) {
      json = true;
    } else if (arg == "--skel" && action == "add") {
      skel = cursor.value_of(arg);
    } else if (arg == "--name" && action == "add") {
      name = cursor.value_of(arg);
    } else if (arg == "--out" && action == "rig") {
      out_dir = cursor.value_of(arg);
    } else if (arg == "--add" && action == "rig") {
      add_computed = true;
    } else if (arg == "-o" && action == "thumbnail") {
      picture = cursor.value_of(arg);
    } else if (arg == "--top" && action == "match") {
      top = std::size_t(parse_positive_int(cursor.value_of(arg), arg));
    } else if (arg == "--reuse-threshold" && (action == "match" || action == "rig")) {
      params.reuse_threshold = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--average-threshold" && (action == "match" || action == "rig")) {
      params.average_threshold = parse_number(cursor.value_of(arg), arg);
    } else if (arg.starts_with("--")) {
      throw UsageError("library " + action + ": unknown option " + arg);
    } else if (operand || action == "list") {
      throw UsageError("library " + action +
                       (action == "list"                              ? " takes no operand"
                        : action == "remove" || action == "thumbnail" ? " takes one ID or NAME"
                                                                      : " takes one MESH"));
    } else {
      operand = arg;
    }
  }
  if (action != "list" && !operand)
    throw UsageError(
        "library " + action +
        (action == "remove" || action == "thumbnail" ? " needs an ID or NAME" : " needs a MESH"));
  if (action == "thumbnail" && !picture) throw UsageError("library thumbnail needs -o OUT.png");
  if (action == "rig" && !out_dir) throw UsageError("library rig needs --out DIR");
  if (const std::string problem = params.Validate(); !problem.empty())
    throw UsageError("library: " + problem);

  // The mesh first: a bad input is reported before the library is touched.
  std::optional<RawMesh> mesh;
  UpAxis up = UpAxis::kY;  // how its thumbnail stands
  if (action == "add" || action == "match" || action == "rig") {
    MeshWarnings warnings;
    if (std::optional<ImportedScene> scene = read_input_scene(*operand, warnings, err)) {
      up = choose_up_axis(*scene, std::nullopt).axis;
      mesh = std::move(scene->mesh);
    }
    if (!mesh) return kExitBadInput;
    for (const auto& warning : warnings) err << "warning: " << warning << '\n';
  }
  SkeletonLibraryStore store = open_library(library_file);
  std::vector<LibraryEntry> entries;
  if (action == "match" || action == "rig") entries = store.load_entries();

  if (action == "list") {
    const std::vector<LibraryRecord> records = store.list();
    if (json) {
      nlohmann::ordered_json models = nlohmann::ordered_json::array();
      for (const auto& r : records)
        models.push_back({{"id", r.id},
                          {"name", r.name},
                          {"source", r.source},
                          {"added", r.added},
                          {"joints", r.joints},
                          {"vertices", r.vertices},
                          {"triangles", r.triangles},
                          {"thumbnail", store.thumbnail(r.id).has_value()}});
      out << nlohmann::ordered_json{{"library", store.file().string()}, {"models", models}}.dump(2)
          << '\n';
    } else {
      out << store.file().string() << ": " << records.size() << " model"
          << (records.size() == 1 ? "" : "s") << '\n';
      for (const auto& r : records)
        out << "  #" << std::left << std::setw(6) << r.id << std::setw(28) << r.name << r.joints
            << " joints, from " << r.source << " (" << r.added << ")\n";
    }
    return kExitOk;
  }
  if (action == "thumbnail") {
    const std::optional<LibraryRecord> record = store.find(*operand);
    const auto png = record ? store.thumbnail(record->id) : std::nullopt;
    if (!png) {
      err << "animate3d: " << store.file().string() << ": "
          << (record ? "model '" + record->name + "' has no picture (added by an older version)"
                     : "no model with id or name '" + *operand + "'")
          << '\n';
      return kExitBadInput;
    }
    try {
      write_file_atomically(
          *picture, std::string_view(reinterpret_cast<const char*>(png->data()), png->size()));
    } catch (const FileError& error) {
      err << "animate3d: " << error.what() << '\n';
      return kExitCannotWrite;
    }
    out << picture->string() << ": the picture of #" << record->id << " '" << record->name << "'\n";
    return kExitOk;
  }
  if (action == "remove") {
    const std::optional<LibraryRecord> record = store.find(*operand);
    if (!record) {
      err << "animate3d: " << store.file().string() << ": no model with id or name '" << *operand
          << "'\n";
      return kExitBadInput;
    }
    store.remove(record->id);
    out << "removed #" << record->id << " '" << record->name << "' from " << store.file().string()
        << '\n';
    return kExitOk;
  }
  const std::filesystem::path mesh_file = *operand;
  if (action == "add") {
    Skeleton skeleton;
    if (skel) {
      try {
        skeleton = read_skeleton(*skel);
      } catch (const TextFileError& error) {
        err << "animate3d: " << error.what() << '\n';
        return kExitBadInput;
      }
    } else {
      RigParams params_no_weights;
      params_no_weights.skin_weights = false;
      try {
        skeleton = RigJob{&*mesh, params_no_weights}.Run().skeleton;
      } catch (const RigError& error) {
        err << "animate3d: " << mesh_file.string() << ": " << error.what() << '\n';
        return kExitBadInput;
      }
    }
    const ShapeDescriptor descriptor = compute_shape_descriptor(*mesh);
    const std::string model_name = name ? *name : mesh_file.stem().string();
    const std::int64_t id = store.add(model_name, mesh_file.string(), descriptor,
                                      normalize_skeleton(skeleton, descriptor),
                                      int(mesh->positions.size()), int(mesh->triangles.size()));
    store.set_thumbnail(id, encode_png(render_thumbnail(*mesh, up)));
    out << "added #" << id << " '" << model_name << "' (" << skeleton.joints.size() << " joints"
        << (skel ? ", from " + skel->string() : std::string(", rigged by the pipeline")) << ") to "
        << store.file().string() << '\n';
    return kExitOk;
  }
  if (action == "match") {
    const auto start = std::chrono::steady_clock::now();
    const LibraryPlan plan =
        plan_from_library(compute_shape_descriptor(*mesh), entries, params, &*mesh);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (json) {
      nlohmann::ordered_json doc = {
          {"file", mesh_file.string()},
          {"library", store.file().string()},
          {"models", entries.size()},
          {"action", library_action_name(plan.action)},
          {"reason", plan.reason},
          {"outside_joints", plan.outside_joints},
          {"reuse_threshold", params.reuse_threshold},
          {"average_threshold", params.average_threshold},
          {"matches", matches_json(plan, entries, top)},
          {"match_ms", ms},
      };
      out << doc.dump(2) << '\n';
    } else {
      out << mesh_file.string() << " against " << entries.size() << " models in "
          << store.file().string() << " (" << int(ms + 0.5) << " ms):\n";
      print_matches(plan, entries, top, out);
      out << library_action_name(plan.action) << ": " << plan.reason << '\n';
    }
    return kExitOk;
  }

  // rig
  LibraryRigJob job{&*mesh, &entries, params, RigParams{}};
  if (const std::string problem = job.Validate(); !problem.empty()) {
    err << "animate3d: " << mesh_file.string() << ": " << problem << '\n';
    return kExitBadInput;
  }
  LibraryRigResult result;
  try {
    result = job.Run();
  } catch (const RigError& error) {
    err << "animate3d: " << mesh_file.string() << ": " << error.what() << '\n';
    return kExitBadInput;
  }
  const std::filesystem::path skeleton_file = *out_dir / (mesh_file.stem().string() + ".skel");
  const std::filesystem::path weights_file = *out_dir / (mesh_file.stem().string() + ".weights");
  try {
    std::filesystem::create_directories(*out_dir);
    write_skeleton(skeleton_file, result.skeleton);
    if (!result.weights.vertices.empty())
      write_skin_weights(weights_file, result.weights, result.skeleton);
  } catch (const std::exception& error) {
    err << "animate3d: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  std::optional<std::int64_t> added;
  if (add_computed && result.computed) {
    added = store.add(mesh_file.stem().string(), mesh_file.string(), result.descriptor,
                      normalize_skeleton(result.skeleton, result.descriptor),
                      int(mesh->positions.size()), int(mesh->triangles.size()));
    store.set_thumbnail(*added, encode_png(render_thumbnail(*mesh, up)));
  }
  if (json) {
    nlohmann::ordered_json doc = {
        {"file", mesh_file.string()},
        {"library", store.file().string()},
        {"action", library_action_name(result.plan.action)},
        {"reason", result.plan.reason},
        {"outside_joints", result.plan.outside_joints},
        {"matches", matches_json(result.plan, entries, top)},
        {"skeleton", skeleton_file.string()},
        {"weights", result.weights.vertices.empty() ? "" : weights_file.string()},
        {"joints", result.skeleton.joints.size()},
        {"match_ms", result.match_ms},
        {"total_ms", result.total_ms},
    };
    if (added) doc["added_id"] = *added;
    out << doc.dump(2) << '\n';
  } else {
    out << library_action_name(result.plan.action) << ": " << result.plan.reason << '\n';
    out << skeleton_file.string() << ": " << result.skeleton.joints.size() << " joints, "
        << result.skeleton.bone_count() << " bones, in " << int(result.total_ms + 0.5) << " ms\n";
    if (!result.weights.vertices.empty())
      out << weights_file.string() << ": " << result.weights.vertices.size()
          << " vertices bound to " << result.weights_report.influences << " joints\n";
    if (added)
      out << "added #" << *added << " '" << mesh_file.stem().string() << "' to "
          << store.file().string() << '\n';
  }
  return kExitOk;
}

}  // namespace

std::string version_string() {
  return std::string("animate3d ") + ANIMATE3D_VERSION;
}

CommandLineOutcome run_command_line(const std::vector<std::string>& args, std::ostream& out,
                                    std::ostream& err) {
  try {
    if (args.empty()) return GuiRequest{};
    const std::string& command = args[0];
    if (command == "--help" || command == "-h" || command == "help") {
      out << kUsage;
      return kExitOk;
    }
    if (command == "--version") {
      out << version_string() << '\n';
      return kExitOk;
    }
    if (command == "open") return parse_open(args, 1, true);
    // Options alone are `open`'s options for the bundled sample.
    if (command.starts_with("--")) return parse_open(args, 0, false);
    if (command == "info") return run_info(args, out, err);
    if (command == "rig") return run_rig(args, out, err);
    if (command == "mrg") return run_mrg(args, out, err);
    if (command == "pose") return run_pose(args, out, err);
    if (command == "anim") return run_anim(args, out, err);
    if (command == "project") return run_project(args, out, err);
    if (command == "render") return parse_render(args, out);
    if (command == "export") return run_export(args, out, err);
    if (command == "retarget") return run_retarget(args, out, err);
    if (command == "library") {
      try {
        return run_library(args, out, err);
      } catch (const LibraryStoreError& error) {
        err << "animate3d: " << error.what() << '\n';
        return kExitBadInput;
      }
    }
    throw UsageError("unknown command '" + command + "'");
  } catch (const UsageError& error) {
    err << "animate3d: " << error.what() << "\nRun 'animate3d --help' for usage.\n";
    return kExitUsage;
  }
}

}  // namespace a3d
