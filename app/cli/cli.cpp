// The command line's table of commands and options, the help printed from it, and the
// dispatcher: the one place errors become exit codes. The commands themselves are in
// cli_mesh.cpp, cli_anim.cpp, cli_library.cpp and cli_window.cpp.
#include "app/cli/cli.h"

#include "app/cli/cli_internal.h"
#include "app/document/settings.h"
#include "engine/media/video_encoder.h"
#include "skeleton/reeb_graph.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_library.h"

#include <sstream>

namespace a3d {
namespace {

// A default as the help prints it: 0.0025, 1.5, 1 (six significant digits, like the JSON).
std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string int_text(int value) {
  return std::to_string(value);
}

// "A to B".
std::string size_text(int width, int height) {
  std::string text = std::to_string(width);
  text.append("x").append(std::to_string(height));
  return text;
}

std::string joined(std::initializer_list<std::string> parts) {
  std::string text;
  for (const std::string& part : parts) text.append(part);
  return text;
}

constexpr const char* kIntro =
    "Animate3D: automatic skeletons, skin weights and key-frame animation for character "
    "meshes.";

std::vector<CommandLineCommand> make_commands() {
  return {
      {"", "[options]", "open the bundled sample character in the window (the options of open)"},
      {"open", "open FILE [options]",
       "open a mesh or a project (NAME.a3dproj); meshes: .off .obj, and .glb .gltf .fbx .dae "
       ".zae .x .smd .ms3d .ply .stl (at the file's rest pose)"},
      {"info", "info MESH [--json] [--up y|z]",
       "report what the mesh is made of, which way is up (what the file says, else guessed "
       "from the shape), and the file's own skeleton when it has one (file_skeleton in the "
       "JSON)"},
      {"rig", "rig MESH [options]",
       "extract the control skeleton and skin weights: DIR/<name>.skel and DIR/<name>.weights"},
      {"pose", "pose MESH --skel S --weights W [edits] -o OUT.obj",
       "bend the mesh into a pose and save it (.obj or .off)"},
      {"anim info", "anim info FILE.a3d [--skel S] [--json]",
       "frame rate, range, joints and keys of an Animate3D2 clip; with --skel, the joints that "
       "skeleton lacks"},
      {"anim bake", "anim bake IN.a3d -o OUT.a3d", "a pose for every frame (the frame-based kind)"},
      {"anim reduce", "anim reduce IN.a3d --tolerance T -o OUT.a3d",
       "the fewest smooth keys that stay within T (translation and scale in mesh units, "
       "rotation as quaternion distance)"},
      {"anim joints", "anim joints CLIP.a3d --skel S --frame F [--json]",
       "where the skeleton's joints stand at frame F of the clip (fractions allowed), in the "
       "mesh's coordinates: one line per joint (name x y z), or {\"joints\": [{\"name\", "
       "\"position\"}]}"},
      {"anim export-bvh", "anim export-bvh CLIP.a3d --skel S -o OUT.bvh",
       "the skeleton posed by the clip as BVH motion capture, one frame per clip frame "
       "(docs/formats.md, \"BVH\")"},
      {"anim list", "anim list PROJECT.a3dproj [--json]",
       "the project's clips, in order: name, frames and frame rate ({\"clips\": [{\"name\", "
       "\"frames\", \"rate\"}]})"},
      {"anim extract", "anim extract PROJECT.a3dproj --clip NAME -o CLIP.a3d",
       "write one of the project's clips out as an Animate3D2 clip"},
      {"export", "export PROJECT_OR_MESH -o OUT.glb|OUT.gltf [options]",
       "write glTF 2.0 for Blender and game engines: the mesh with normals, its skin (one node "
       "per joint under \"Armature\") and every clip as an animation named after its file"},
      {"retarget", "retarget MOTION --skel S -o CLIP.a3d [options]",
       "motion onto our skeleton, from a BVH capture or a scene file's animation (glTF, FBX, "
       "COLLADA, .x, .smd, .ms3d): its joints matched to ours by name or shape, one frame per "
       "frame of the motion"},
      {"render", "render PROJECT_OR_MESH -o OUT.avi [options]",
       "record an AVI off screen (through EGL where no display is open); a bare mesh turns once "
       "around over the frames"},
      {"project new", "project new MESH -o NAME.a3dproj [options]",
       "a project package: the mesh copied in, its rig and clips, and the up axis if given "
       "(else the file's or the guess)"},
      {"project info", "project info NAME.a3dproj [--json]",
       "what a package holds, and what is missing or damaged"},
      {"mrg", "mrg MESH [options]",
       "the multiresolution Reeb graph (Hilaga et al. 2001), the baseline the thesis compares "
       "against"},
      {"library", "library COMMAND [options]",
       "the skeleton library: rig once, reuse for similar models"},
      {"library add", "library add MESH [--skel S] [--name N]",
       "store the model with its skeleton (S, in the mesh's coordinates; without it the "
       "pipeline rigs the mesh)"},
      {"library match", "library match MESH [--json]",
       "the stored models ranked by similarity, and what would be done: reuse, average or "
       "compute"},
      {"library rig", "library rig MESH --out DIR [--add]",
       "skeleton by the library's decision and skin weights: DIR/<name>.skel and "
       "DIR/<name>.weights"},
      {"library list", "library list [--json]", "the stored models"},
      {"library remove", "library remove ID|NAME", "forget a model"},
      {"library thumbnail", "library thumbnail ID|NAME -o OUT.png",
       "the picture stored with a model"},
      {"batch", "batch INPUT... -o OUTDIR [options]",
       "rig every mesh the INPUTs name (mesh files, folders searched recursively, .txt lists of "
       "paths) into OUTDIR/NAME/: NAME.a3dproj, what was asked for and report.json, each asset "
       "in a child process; OUTDIR/batch.json and batch.csv sum it up. An asset whose report "
       "says ok for the same input is skipped, so a killed batch resumes; exit code 2 when any "
       "asset failed"},
      {"batch --slurm",
       "batch INPUT... -o OUTDIR --slurm --tasks N [--partition P] [--array-limit M] [--submit] "
       "[--animate3d PATH]",
       "instead of rigging here: OUTDIR/batch.sbatch, a Slurm job array of N tasks each doing "
       "its share (--task $SLURM_ARRAY_TASK_ID) of the same batch, and OUTDIR/merge.sbatch, "
       "which runs batch --merge OUTDIR; --submit submits both, the summary after the array, and "
       "prints the job ids"},
      {"batch --merge", "batch --merge OUTDIR [--json]",
       "batch.json and batch.csv from the reports of every task of a split batch (an asset "
       "without a report is failed)"},
      {"library copy", "library copy FROM TO",
       "add every model of one library to another (a file or a postgresql:// URL each); "
       "refuses names TO already holds"},
      {"help", "help [COMMAND]", "this text, or one command's (also: animate3d COMMAND --help)"},
      {"--help", "--help", "this text"},
      {"--version", "--version", "the version"},
  };
}

std::vector<CommandLineOption> make_options() {
  const GuiRequest gui;
  const RigParams rig;
  const MrgParams mrg;
  const LibraryParams library;
  const VideoSettings video;
  const std::string up_default = "the project's, what the file says, else guessed from the shape";
  const char* names_help =
      "joint names: ours (root, limb6_2), from the labels (left_shin) or Mixamo's humanoid "
      "names (mixamorig:LeftLeg)";
  const std::string threads_default =
      joined({int_text(int(rig.threads)), ", one per hardware thread"});
  const char* threads_help = "threads the skeleton pipeline uses";
  const char* skel_help = "a skeleton (from `animate3d rig`); with --weights";
  const char* weights_help = "its skin weights (from `animate3d rig`); with --skel";
  return {
      // open, and no command at all
      {"open", "--screenshot", "", "OUT.png", "render, save a PNG of the whole window, and exit",
       ""},
      {"open", "--frames", "", "N", "frames to render before the screenshot", int_text(gui.frames)},
      {"open", "--size", "", "WxH", "window size in pixels", size_text(gui.width, gui.height)},
      {"open", "--rig", "", "", "extract the skeleton when the mesh opens", ""},
      {"open|project new", "--file-rig", "", "",
       "take the skeleton, skin weights and clips as the file has them instead of rigging (our "
       "own glTF exports do so unasked); a project keeps every clip, the window plays the first",
       ""},
      {"open", "--view", "", "front|right|top", "start from an axis view (numpad 1, 3, 7)", ""},
      {"open", "--up", "", "y|z", "the mesh's up axis (View > Up Axis)", up_default},
      {"open", "--select", "", "JOINT",
       "select this joint once the rig is done (with --rig), e.g. to show its weights", ""},
      {"open", "--overlay", "", "LIST",
       "weights (the selected joint's weights as a heat map), thinned, pruned, control, graph, "
       "wireframe, xray (see-through surface), artist (the file's own skeleton, beside ours): "
       "these, comma-separated, shown from the start",
       ""},
      {"open", "--graph", "", "FILE.obj",
       "also draw this line graph (OBJ v and l records, such as `mrg --graph-out` writes); may "
       "be repeated",
       ""},
      {"open", "--viewport-only", "", "", "the screenshot shows the 3D view alone", ""},
      {"open", "--skel", "", "S",
       "use this skeleton (from `animate3d rig`) instead of rigging; with --weights", ""},
      {"open", "--weights", "", "W", weights_help, ""},
      {"open", "--anim", "", "CLIP.a3d",
       "play this Animate3D2 clip on the rig (--skel and --weights, or --rig: it starts once the "
       "rig is done)",
       ""},
      {"open", "--frame", "", "F",
       "start at frame F (fractions allowed); a screenshot shows that frame", ""},
      {"open", "--pause", "", "", "start paused", ""},
      {"open", "--script", "", "FILE",
       "run the user actions in FILE, one a line (rig, select, rotate, key, frame, screenshot, "
       "expect, quit, ...; see docs/user-guide.md), then exit; a bad line exits 2",
       ""},
      {"open", "--autosave-seconds", "", "N",
       "autosave unsaved changes every N seconds; 0 turns it off",
       joined({"the settings' autosave_minutes, ", number_text(kDefaultAutosaveMinutes)})},
      {"open", "--dialog", "", "record|save-as|preferences",
       "open that dialog at start (for screenshots)", ""},
      // info
      {"info", "--json", "", "", "print the report as JSON", ""},
      {"info", "--up", "", "y|z", "the mesh's up axis",
       "what the file says, else guessed from the shape"},
      // rig
      {"rig", "--out", "", "DIR", "where to write", "the current directory"},
      {"rig", "--resolution", "", "N",
       joined({"voxels along the body's longest side, ", range_text(kResolutionRange)}),
       joined({"from its thickness, ", int_text(kMinResolution), "-", int_text(kMaxResolution)})},
      {"rig", "--voxels-per-radius", "", "K",
       "the default grid puts K voxels across the body's typical limb radius",
       number_text(rig.voxels_per_radius)},
      {"rig", "--threshold", "", "T",
       joined({"joint threshold, ", range_text(kThresholdRange), " (0.4-0.6 typical)"}),
       number_text(rig.threshold)},
      {"rig", "--spur-length", "", "S",
       joined({"spurs shorter than S x radius are pruned, ", range_text(kSpurLengthRange)}),
       number_text(rig.spur_length)},
      {"rig", "--min-limb-volume", "", "F",
       joined({"limbs under this fraction of the body's volume are pruned (0 keeps fingers and "
               "ear tips), ",
               range_text(kMinLimbVolumeRange)}),
       number_text(rig.min_limb_volume)},
      {"rig", "--no-radius-cue", "", "", "no knee/elbow joints at narrowings of straight limbs",
       ""},
      {"rig", "--weight-falloff", "", "F",
       joined({"weight ~ (nearest distance / distance)^F, ", range_text(kWeightFalloffRange)}),
       number_text(rig.weights.falloff)},
      {"rig", "--weight-smoothing", "", "N",
       joined(
           {"rounds of averaging weights over the surface, ", range_text(kWeightSmoothingRange)}),
       int_text(rig.weights.smoothing)},
      {"rig", "--no-weights", "", "", "skip the skin weights (DIR/<name>.weights)", ""},
      {"rig", "--body", "", "PART[,PART...]",
       "these parts (numbered as info lists them) are the body; the rest follow it",
       "found automatically"},
      {"rig", "--accessory-volume", "", "F",
       "body parts under this fraction of the body's volume are accessories",
       number_text(rig.accessory_volume)},
      {"rig", "--up", "", "y|z",
       "the mesh's up axis, reported as up_axis in the JSON (the joint labels depend on it, and "
       "the skeleton through the hands they find for --fingers)",
       ""},
      {"rig", "--names", "", "generic|labels|mixamo", names_help, "generic"},
      {"rig|export|library rig|project new", "--template", "", "mixamo|unreal|unity|vrm|rigify",
       "conform the skeleton to that engine's humanoid template: its bones, hierarchy, names and "
       "bone roll (docs/formats.md); the weights are for its joints; not with --names",
       ""},
      {"rig", "--flip-sides", "", "", "swap left and right where the facing came out backwards",
       ""},
      {"rig|library rig|project new", "--fingers", "", "auto|off",
       "auto: each hand is voxelized again on a finer grid and, where the mesh's fingers are "
       "apart, gets finger chains labelled thumb to pinky; off: hands stay one joint",
       finger_mode_name(rig.fingers)},
      {"rig|library add|library rig|project new", "--threads", "", "N", threads_help,
       threads_default},
      {"rig", "--json", "", "", "print counts, joints, weights and timings as JSON", ""},
      // pose
      {"pose", "--skel", "", "S", skel_help, ""},
      {"pose", "--weights", "", "W", weights_help, ""},
      {"pose", "-o", "--out", "OUT.obj", "the posed mesh, .obj or .off", ""},
      {"pose", "--rotate", "", "JOINT:X,Y,Z",
       "rotate the joint by Euler angles in degrees (X, then Y, then Z, about the mesh's axes as "
       "its parents turned them)",
       ""},
      {"pose", "--translate", "", "JOINT:X,Y,Z", "move the joint (mesh units)", ""},
      {"pose", "--scale", "", "JOINT:S|JOINT:X,Y,Z", "scale about the joint", ""},
      {"pose", "--method", "", "lbs|dqs", "linear blend or dual-quaternion skinning", "lbs"},
      {"pose", "--anim", "", "CLIP.a3d",
       "start from the clip's pose at --frame (edits then apply on top)", ""},
      {"pose", "--frame", "", "F", "the clip's frame (fractions allowed); with --anim", ""},
      // anim
      {"anim info", "--skel", "", "S", "also list the clip's joints this skeleton lacks", ""},
      {"anim info|anim joints|anim list", "--json", "", "", "print it as JSON", ""},
      {"anim bake|anim reduce|anim extract", "-o", "--out", "OUT.a3d", "the clip to write", ""},
      {"anim extract", "--clip", "", "NAME", "which clip, by its name as `anim list` prints it",
       ""},
      {"anim reduce", "--tolerance", "", "T", "how far the reduced clip may stray", ""},
      {"anim joints|anim export-bvh", "--skel", "", "S", "the skeleton the clip moves", ""},
      {"anim joints", "--frame", "", "F", "the frame (fractions allowed)", ""},
      {"anim export-bvh", "-o", "--out", "OUT.bvh", "the BVH file to write", ""},
      // export
      {"export", "-o", "--out", "OUT.glb|OUT.gltf", "the glTF file to write", ""},
      {"export", "--skel", "", "S",
       "a bare mesh's skeleton (a project brings its own); with --weights", ""},
      {"export", "--weights", "", "W", weights_help, ""},
      {"export", "--anim", "", "CLIP.a3d",
       "a clip to include; may be repeated (a project's clip is always included)", ""},
      {"export", "--up", "", "y|z", "the mesh's up axis; z turns a Z-up mesh into glTF's Y-up",
       "y, coordinates kept"},
      {"export", "--names", "", "generic|labels|mixamo",
       "rename the joints (and the clips' tracks) as rig --names does, so engines' humanoid "
       "importers recognise the rig",
       "generic"},
      {"export", "--fingers", "", "auto|off",
       "with --names: auto names the rig's finger chains (thumb to pinky, segments 1-3); off "
       "names them as the hand",
       finger_mode_name(kDefaultFingerMode)},
      {"export", "--flip-sides", "", "",
       "with --names or --template: swap left and right where the facing came out backwards", ""},
      // retarget
      {"retarget", "-o", "--out", "CLIP.a3d|PROJECT.a3dproj",
       "the clip to write, or the project to write it into (as the clip named after the motion's "
       "file, or --as-new-clip); an existing clip with keys is refused without --force",
       ""},
      {"retarget", "--skel", "", "S",
       "the skeleton the motion goes onto (into a project: the project's, unless given)", ""},
      {"retarget", "--as-new-clip", "", "NAME",
       "with -o PROJECT.a3dproj: add the motion as a new clip NAME (a name the project has is "
       "refused)",
       ""},
      {"retarget", "--map", "", "FILE", "overrides, one OUR_JOINT CAPTURE_JOINT (or -) a line", ""},
      {"retarget", "--mesh", "", "MESH", "which way the skeleton stands: as this mesh does",
       "guessed from the skeleton"},
      {"retarget", "--up", "", "y|z", "which way the skeleton stands", "guessed from the skeleton"},
      {"retarget", "--flip-sides", "", "",
       "swap our left and right where the facing came out backwards", ""},
      {"retarget", "--json", "", "",
       "print mapping, unmapped, unused, coverage, undriven, bone angles, foot sliding", ""},
      {"retarget", "--clip", "", "NAME|INDEX",
       "which animation of a scene file: its exact name, else a 0-based index into info's "
       "animations",
       "the first"},
      {"retarget", "--force", "", "",
       "go ahead where retarget refuses: a motion whose body plan differs from the skeleton's (a "
       "biped onto a quadruped), an -o that exists or a project clip with keys (replaced)",
       ""},
      {"retarget", "--graph-out", "", "DIR",
       "with --graph-frames: also write the capture's bones at those frames, placed on our mesh, "
       "as DIR/capture-F.obj (for open --graph)",
       ""},
      {"retarget", "--graph-frames", "", "F[,F...]", "the frames --graph-out writes", ""},
      // render
      {"render", "-o", "--out", "OUT.avi", "the video to write", ""},
      {"render", "--size", "", "WxH", "even sizes",
       joined({"the project's, else ", size_text(video.width, video.height)})},
      {"render", "--fps", "", "N", "frame rate",
       joined({"the clip's, else ", number_text(video.frame_rate)})},
      {"render", "--frames", "", "A:B", "frames A to B inclusive",
       joined({"the clip's range, 1:", int_text(kTurntableLastFrame), " for a turntable"})},
      {"render", "--codec", "", "NAME", "one of --list-codecs", kDefaultVideoCodec},
      {"render", "--quality", "", "Q", "1 (smallest) to 100 (best)", int_text(video.quality)},
      {"render", "--skel", "", "S", "a bare mesh's skeleton; with --weights", ""},
      {"render", "--weights", "", "W", weights_help, ""},
      {"render", "--anim", "", "CLIP.a3d", "a bare mesh's animation (with --skel and --weights)",
       ""},
      {"render", "--skeleton", "", "", "draw the control skeleton over the surface", ""},
      {"render", "--method", "", "lbs|dqs", "skinning", "the project's, else lbs"},
      {"render", "--view", "", "front|right|top", "an axis view instead of the three-quarter one",
       ""},
      {"render", "--up", "", "y|z", "the mesh's up axis", up_default},
      {"render", "--list-codecs", "", "",
       "print the encoders this FFmpeg has that an AVI can hold, and exit", ""},
      // project
      {"project new", "-o", "--out", "NAME.a3dproj", "the package to write", ""},
      {"project new", "--rig", "", "", "rig the mesh with the pipeline", ""},
      {"project new", "--skel", "", "S", "the rig from files instead; with --weights", ""},
      {"project new", "--weights", "", "W", weights_help, ""},
      {"project new", "--anim", "", "CLIP.a3d",
       "a clip to include, named after its file (made unique); may be repeated", ""},
      {"project new", "--up", "", "y|z", "the mesh's up axis, saved with the project",
       "the file's, else guessed from the shape"},
      {"project info", "--json", "", "", "print it as JSON", ""},
      // mrg
      {"mrg", "--levels", "", "K", "finest level has 2^K intervals", int_text(mrg.levels)},
      {"mrg", "--base-points", "", "N", "geodesic base points", int_text(mrg.base_points)},
      {"mrg", "--graph-out", "", "FILE.obj",
       "write the finest level's nodes and edges as OBJ lines", ""},
      {"mrg", "--json", "", "", "print nodes, edges, levels, nodes_inside and timings", ""},
      // library
      {"library add|library match|library rig|library list|library remove|library thumbnail",
       "--library", "", "FILE|URL",
       "the library: an SQLite file, or postgresql://[user@][host][:port]/db (or "
       "postgresql:///db?host=/socket/dir)",
       "settings.json's library, else $XDG_DATA_HOME/animate3d/library.sqlite"},
      {"library add", "--skel", "", "S", "the model's skeleton, in the mesh's coordinates",
       "rigged by the pipeline"},
      {"library add", "--name", "", "N", "the model's name", "the mesh file's"},
      {"library match|library rig|library list", "--json", "", "", "print it as JSON", ""},
      {"library match", "--top", "", "N", "how many of the closest models to rank exactly and show",
       "those the decision ranks, up to " + int_text(int(cli::kDefaultMatchesShown))},
      {"library match|library rig", "--reuse-threshold", "", "T",
       "similarity that counts as the same model", number_text(library.reuse_threshold)},
      {"library match|library rig", "--average-threshold", "", "T",
       "similarity from which skeletons are averaged", number_text(library.average_threshold)},
      {"library rig", "--out", "", "DIR", "where to write", ""},
      {"library rig", "--add", "", "", "store a newly computed skeleton", ""},
      {"library thumbnail", "-o", "", "OUT.png", "the picture to write", ""},
      // batch
      {"batch", "-o", "--out", "OUTDIR", "where each asset's folder goes", ""},
      {"batch", "--jobs", "", "N",
       "assets rigged side by side; each gets the cores divided by the jobs", "1"},
      {"batch", "--timeout", "", "S", "seconds one asset may take; past it the asset is failed",
       "none"},
      {"batch", "--task", "", "K",
       "do the K-th share (0 to N-1) of --tasks N: the assets sorted by name whose index i has "
       "i mod N = K",
       ""},
      {"batch", "--tasks", "", "N", "the number of equal shares; with --task", "1"},
      {"batch", "--merge", "", "OUTDIR",
       "instead of rigging: batch.json and batch.csv from OUTDIR's reports", ""},
      {"batch", "--export", "", "glb|gltf", "also write OUTDIR/NAME/NAME.glb (or .gltf)", ""},
      {"batch", "--template", "", "mixamo|unreal|unity|vrm|rigify",
       "conform every rig to that engine's humanoid template, as rig --template does", ""},
      {"batch", "--names", "", "generic|labels|mixamo", names_help, "generic"},
      {"batch", "--preview", "", "avi",
       "also record OUTDIR/NAME/NAME.avi with `animate3d render` (with --size, --fps, --codec, "
       "--view, --skeleton)",
       ""},
      {"batch", "--size", "", "WxH", "the preview's size, as render's", ""},
      {"batch", "--fps", "", "N", "the preview's frame rate, as render's", ""},
      {"batch", "--codec", "", "NAME", "the preview's codec, as render's", ""},
      {"batch", "--view", "", "front|right|top", "the preview's view, as render's", ""},
      {"batch", "--skeleton", "", "", "the preview draws the control skeleton", ""},
      {"batch", "--anim", "", "CLIP.a3d",
       "every character gets this clip, bound by joint names (so with --template or --names "
       "labels)",
       ""},
      {"batch", "--retarget", "", "MOTION",
       "every character gets this motion (BVH or a scene file's animation) retargeted", ""},
      {"batch", "--library", "", "FILE",
       "match each mesh against this skeleton library first and reuse where it decides so", ""},
      {"batch", "--json", "", "", "print batch.json's summary as JSON", ""},
      {"batch", "--slurm", "", "",
       "write the batch as Slurm jobs (OUTDIR/batch.sbatch and merge.sbatch) instead of running "
       "it; needs --tasks N. With --json, what was written and submitted is printed as JSON",
       ""},
      {"batch", "--submit", "", "",
       "with --slurm: submit them with sbatch, the summary with --dependency=afterany:ARRAY, and "
       "print the job ids",
       ""},
      {"batch", "--partition", "", "P",
       "with --slurm: the partition the jobs run in; without it, the cluster's default", ""},
      {"batch", "--array-limit", "", "M", "with --slurm: at most M array tasks at once (%M)",
       "no limit"},
      {"batch", "--animate3d", "", "PATH",
       "with --slurm: the executable the jobs run, as the nodes see it",
       "this executable's absolute path"},
  };
}

// Whether `option` belongs to `command` by the option's list ("a|b") or the command's group.
bool option_for(const CommandLineOption& option, std::string_view command) {
  std::string_view list = option.commands;
  while (!list.empty()) {
    const std::size_t bar = std::min(list.find('|'), list.size());
    const std::string_view one = list.substr(0, bar);
    if (one == command) return true;
    // A group's option ("library") is every one of its commands' ("library add").
    if (command.size() > one.size() && command.starts_with(one) && command[one.size()] == ' ')
      return true;
    list.remove_prefix(std::min(bar + 1, list.size()));
  }
  return false;
}

std::string_view first_command(const CommandLineOption& option) {
  const std::string_view list = option.commands;
  return list.substr(0, std::min(list.find('|'), list.size()));
}

// One help entry: `label` and, from column 35, `help` wrapped to lines of 99 characters.
void append_entry(std::string& text, const std::string& label, const std::string& help) {
  constexpr std::size_t kHelpColumn = 35, kWidth = 99;
  std::string line = label;
  if (line.size() + 2 > kHelpColumn) {
    text.append(line).append("\n");
    line.assign(kHelpColumn, ' ');
  } else {
    line.resize(kHelpColumn, ' ');
  }
  std::istringstream words(help);
  std::string word;
  bool empty = true;
  while (words >> word) {
    if (!empty && line.size() + 1 + word.size() > kWidth) {
      text.append(line).append("\n");
      line.assign(kHelpColumn, ' ');
      empty = true;
    }
    if (!empty) line.append(" ");
    line.append(word);
    empty = false;
  }
  text.append(line).append("\n");
}

// `also`: name the option's other commands (the whole text prints it under its first alone).
void append_option(std::string& text, const CommandLineOption& option, bool also) {
  std::string label = "      ";
  label.append(option.name);
  if (!option.alias.empty()) label.append(", ").append(option.alias);
  if (!option.value.empty()) label.append(" ").append(option.value);
  std::string help = option.help;
  if (also && option.commands.find('|') != std::string::npos) {
    std::string others = option.commands.substr(first_command(option).size() + 1);
    for (std::size_t bar = others.find('|'); bar != std::string::npos; bar = others.find('|'))
      others.replace(bar, 1, ", ");
    help.append("; also for ").append(others);
  }
  if (!option.default_text.empty()) {
    // A value reads "(default 3)", a phrase "(default: the current directory)".
    const bool phrase = option.default_text.find(' ') != std::string::npos;
    help.append(phrase ? " (default: " : " (default ").append(option.default_text).append(")");
  }
  append_entry(text, label, help);
}

void append_exit_codes(std::string& text) {
  text.append("\nExit codes:\n");
  for (const auto& [code, meaning] : std::initializer_list<std::pair<int, const char*>>{
           {kExitOk, "success"},
           {kExitUsage, "bad command line"},
           {kExitBadInput, "unreadable input"},
           {kExitCannotWrite, "output not written"},
           {kExitInternal, "internal error: a bug, please report it with the message"},
           {kExitCancelled, "cancelled"}}) {
    std::string line = "  ";
    line.append(std::to_string(code));
    append_entry(text, line, meaning);
  }
}

// The command group an argument list names: "anim joints" for {"anim", "joints", ...},
// "rig" for {"rig", ...}; empty when args[0] is no command.
std::string command_named(const std::vector<std::string>& args) {
  if (args.empty()) return {};
  if (args.size() > 1) {
    const std::string two = args[0] + " " + args[1];
    for (const CommandLineCommand& command : command_line_commands())
      if (command.name == two) return two;
  }
  for (const CommandLineCommand& command : command_line_commands())
    if (!command.name.empty() &&
        (command.name == args[0] || command.name.starts_with(args[0] + " ")))
      return args[0];
  return {};
}

CommandLineOutcome dispatch(const std::vector<std::string>& args, std::ostream& out,
                            std::ostream& err) {
  using namespace cli;
  if (args.empty()) return GuiRequest{};
  const std::string& command = args[0];
  if (command == "--help" || command == "-h" || command == "help") {
    const std::vector<std::string> topic(args.begin() + 1, args.end());
    const std::string name = command_named(topic);
    if (!topic.empty() && name.empty()) throw UsageError("help: no command '" + topic[0] + "'");
    out << usage_text(name);
    return kExitOk;
  }
  if (command == "--version") {
    out << version_string() << '\n';
    return kExitOk;
  }
  // COMMAND --help: that command's help (options alone are open's). An option's value is
  // never "--help".
  if (const std::string name = command.starts_with("--") ? "open" : command_named(args);
      !name.empty())
    for (std::size_t i = 1; i < args.size(); ++i)
      if (args[i] == "--help" || args[i] == "-h") {
        out << usage_text(name);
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
  if (command == "library") return run_library(args, out, err);
  if (command == "batch") return run_batch(args, out, err);
  throw UsageError("unknown command '" + command + "'");
}

}  // namespace

int exit_code_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage:
      return kExitUsage;
    case ErrorKind::kBadInput:
      return kExitBadInput;
    case ErrorKind::kCannotWrite:
      return kExitCannotWrite;
    case ErrorKind::kCancelled:
      return kExitCancelled;
    case ErrorKind::kInternal:
      return kExitInternal;
  }
  return kExitInternal;
}

const char* start_dialog_name(StartDialog dialog) {
  switch (dialog) {
    case StartDialog::kRecord:
      return "record";
    case StartDialog::kSaveAs:
      return "save-as";
    case StartDialog::kPreferences:
      return "preferences";
  }
  return "";
}

std::optional<StartDialog> parse_start_dialog(std::string_view name) {
  for (StartDialog dialog : {StartDialog::kRecord, StartDialog::kSaveAs, StartDialog::kPreferences})
    if (name == start_dialog_name(dialog)) return dialog;
  return std::nullopt;
}

const std::vector<CommandLineCommand>& command_line_commands() {
  static const std::vector<CommandLineCommand> commands = make_commands();
  return commands;
}

const std::vector<CommandLineOption>& command_line_options() {
  static const std::vector<CommandLineOption> options = make_options();
  return options;
}

bool takes_option(std::string_view command, std::string_view option) {
  for (const CommandLineOption& o : command_line_options())
    if ((o.name == option || (!o.alias.empty() && o.alias == option)) && option_for(o, command))
      return true;
  return false;
}

std::string usage_text(std::string_view command) {
  std::string text;
  if (command.empty()) text.append(kIntro).append("\n\nUsage:\n");
  for (const CommandLineCommand& c : command_line_commands()) {
    const bool shown = command.empty() || c.name == command ||
                       (c.name.size() > command.size() && c.name.starts_with(command) &&
                        c.name[command.size()] == ' ');
    if (!shown) continue;
    append_entry(text, "  animate3d " + c.synopsis, c.help);
    for (const CommandLineOption& option : command_line_options()) {
      // The whole text prints an option once, under its first command; one command's text
      // prints every option it takes.
      // prints every option it takes, but a group's own options once, under the group.
      const bool listed = command.empty() ? first_command(option) == c.name
                                          : option_for(option, c.name) &&
                                                (c.name == command || !option_for(option, command));
      if (listed) append_option(text, option, command.empty());
    }
  }
  append_exit_codes(text);
  return text;
}

std::string version_string() {
  return std::string("animate3d ") + ANIMATE3D_VERSION;
}

CommandLineOutcome run_command_line(const std::vector<std::string>& args, std::ostream& out,
                                    std::ostream& err, const RenderRunner& render) {
  // The one place errors become messages and exit codes.
  try {
    CommandLineOutcome outcome = dispatch(args, out, err);
    if (const auto* request = std::get_if<RenderRequest>(&outcome); request && render)
      return render(*request, out, err);
    return outcome;
  } catch (const Error& error) {
    err << "animate3d: " << error.what() << '\n';
    if (error.kind() == ErrorKind::kUsage) err << "Run 'animate3d --help' for usage.\n";
    return exit_code_for(error.kind());
  } catch (const std::exception& error) {  // a bug: nothing we throw is anything else
    err << "animate3d: internal error: " << error.what() << '\n';
    return kExitInternal;
  }
}

}  // namespace a3d
