// The commands on clips and their rigs: anim (info, bake, reduce, joints, export-bvh, and a
// project's clips: list, extract),
// retarget (motion capture onto our skeleton) and export (glTF).
#include "app/cli/cli_internal.h"

#include "animation/bvh.h"
#include "animation/clip_edit.h"
#include "animation/clip_io.h"
#include "app/document/gltf_export.h"
#include "app/document/project.h"
#include "app/document/retarget_command.h"
#include "engine/file_io.h"
#include "engine/line_graph.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <algorithm>
#include <iomanip>
#include <nlohmann/json.hpp>

namespace a3d::cli {
namespace {

int write_output_clip(const std::filesystem::path& file, const Clip& clip, ClipFileKind kind,
                      std::ostream& out) {
  writing([&] { write_clip(file, clip, kind); });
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
  const BvhMotion motion = bvh_from_clip(skeleton, clip);
  writing([&] { write_bvh(output, motion); });
  const auto end_sites = std::count_if(motion.joints.begin(), motion.joints.end(),
                                       [](const BvhJoint& joint) { return joint.end_site; });
  out << output.string() << ": " << motion.joints.size() - std::size_t(end_sites) << " joints, "
      << end_sites << (end_sites == 1 ? " End Site, " : " End Sites, ") << motion.channel_count()
      << " channels, " << motion.frame_count << " frames at " << clip.frame_rate << " fps\n";
  return kExitOk;
}

// The clip an anim command reads, checked.
Clip read_checked_clip(const std::filesystem::path& file, ClipFileKind* kind = nullptr) {
  Clip clip = read_clip(file, kind);
  if (const std::string problem = clip.validate(); !problem.empty())
    throw bad_input(file.string() + ": " + problem);
  return clip;
}

// What every anim command takes: the clip, -o, --skel, --tolerance, --frame, --json, as far
// as the table gives them to the command.
struct AnimArgs {
  std::string command;  // "anim bake"
  std::optional<std::filesystem::path> file, output, skel;
  std::optional<std::string> clip;  // anim extract's --clip
  std::optional<double> tolerance, frame;
  bool json = false;
};

AnimArgs parse_anim_args(const std::vector<std::string>& args, const std::string& action) {
  AnimArgs a;
  a.command = "anim " + action;
  const std::string operand =
      action == "list" || action == "extract" ? "PROJECT.a3dproj" : "FILE.a3d";
  ArgumentCursor cursor(args, 2, a.command);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "-o" || arg == "--out") {
      a.output = cursor.value_of(arg);
    } else if (arg == "--tolerance") {
      a.tolerance = parse_number(cursor.value_of(arg), arg);
      if (!(*a.tolerance > 0.0)) throw UsageError("--tolerance must be more than 0");
    } else if (arg == "--skel") {
      a.skel = cursor.value_of(arg);
    } else if (arg == "--frame") {
      a.frame = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--json") {
      a.json = true;
    } else if (arg == "--clip") {
      a.clip = cursor.value_of(arg);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(a.file, arg, a.command + " takes one " + operand);
    }
  }
  if (!a.file) throw UsageError(a.command + " needs a " + operand);
  return a;
}

// -o for the commands that write: given, not the input, of the right kind.
void check_anim_output(const AnimArgs& a, const char* kind) {
  if (!a.output) throw UsageError(a.command + " needs -o " + kind);
  refuse_overwrite(*a.file, *a.output, "-o would overwrite the input; choose another name");
}

Skeleton read_anim_skeleton(const AnimArgs& a) {
  if (!a.skel) throw UsageError(a.command + " needs --skel S");
  return read_skeleton(*a.skel);
}

int run_anim_info(const AnimArgs& a, std::ostream& out, std::ostream& err) {
  ClipFileKind kind = ClipFileKind::kKeyFrames;
  const Clip clip = read_checked_clip(*a.file, &kind);
  std::vector<std::string> unknown;
  if (a.skel) bind_clip(clip, read_skeleton(*a.skel), &unknown);
  if (a.json) {
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (const Track& track : clip.tracks)
      joints.push_back({{"name", track.joint}, {"keys", track.keys.size()}});
    nlohmann::ordered_json doc = {
        {"file", a.file->string()},
        {"kind", clip_file_kind_name(kind)},
        {"frame_rate", clip.frame_rate},
        {"first_frame", clip.first_frame},
        {"last_frame", clip.last_frame},
        {"frames", clip.frame_count()},
        {"duration_s", clip.frame_count() / clip.frame_rate},
        {"extrapolation", extrapolation_name(clip.extrapolation)},
        {"keys", clip.key_count()},
        {"joints", joints},
    };
    if (a.skel) doc["unknown_joints"] = unknown;
    out << doc.dump(2) << '\n';
  } else {
    out << a.file->string() << ": " << clip_file_kind_name(kind) << ", frames " << clip.first_frame
        << " to " << clip.last_frame << " at " << clip.frame_rate << " fps ("
        << clip.frame_count() / clip.frame_rate << " s), " << extrapolation_name(clip.extrapolation)
        << ", " << clip.tracks.size() << " joints, " << clip.key_count() << " keys\n";
    for (const Track& track : clip.tracks)
      out << "  " << track.joint << ": " << track.keys.size() << " keys\n";
    if (!unknown.empty()) {
      err << "warning: " << a.skel->string() << " has no joint";
      for (const auto& name : unknown) err << " '" << name << "'";
      err << "; those tracks will not move anything\n";
    }
  }
  return kExitOk;
}

int run_anim_bake(const AnimArgs& a, std::ostream& out) {
  check_anim_output(a, "OUT.a3d");
  const Clip clip = read_checked_clip(*a.file);
  return write_output_clip(*a.output, bake_clip(clip), ClipFileKind::kFrames, out);
}

int run_anim_reduce(const AnimArgs& a, std::ostream& out) {
  check_anim_output(a, "OUT.a3d");
  if (!a.tolerance) throw UsageError("anim reduce needs --tolerance T");
  const Clip clip = read_checked_clip(*a.file);
  return write_output_clip(*a.output, reduce_clip(clip, *a.tolerance), ClipFileKind::kKeyFrames,
                           out);
}

int run_anim_joints(const AnimArgs& a, std::ostream& out, std::ostream& err) {
  if (!a.skel) throw UsageError("anim joints needs --skel S");
  if (!a.frame) throw UsageError("anim joints needs --frame F");
  const Clip clip = read_checked_clip(*a.file);
  return print_clip_joints(clip, *a.file, read_anim_skeleton(a), *a.skel, *a.frame, a.json, out,
                           err);
}

int run_anim_export_bvh(const AnimArgs& a, std::ostream& out, std::ostream& err) {
  if (!a.skel) throw UsageError("anim export-bvh needs --skel S");
  check_anim_output(a, "OUT.bvh");
  if (lowercase_extension(*a.output) != ".bvh")
    throw UsageError("-o must name a .bvh file, not '" + a.output->string() + "'");
  const Clip clip = read_checked_clip(*a.file);
  return export_clip_bvh(clip, *a.file, read_anim_skeleton(a), *a.skel, *a.output, out, err);
}

// The package anim list and anim extract read; what it lacks or has damaged is a warning.
LoadedProject read_anim_project(const AnimArgs& a, std::ostream& err) {
  if (!is_project_path(*a.file))
    throw UsageError(a.command + " reads a PROJECT.a3dproj, not '" + a.file->string() + "'");
  LoadedProject loaded = load_project(*a.file);
  for (const std::string& problem : loaded.problems) err << "warning: " << problem << '\n';
  return loaded;
}

int run_anim_list(const AnimArgs& a, std::ostream& out, std::ostream& err) {
  const LoadedProject loaded = read_anim_project(a, err);
  const std::vector<ProjectClip>& clips = loaded.project.clips;
  if (a.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const ProjectClip& clip : clips)
      list.push_back({{"name", clip.name},
                      {"frames", clip.clip.frame_count()},
                      {"rate", clip.clip.frame_rate}});
    out << nlohmann::ordered_json{{"clips", list}}.dump(2) << '\n';
  } else {
    out << a.file->string() << ": " << clips.size() << (clips.size() == 1 ? " clip\n" : " clips\n");
    for (const ProjectClip& clip : clips)
      out << "  " << clip.name << ": " << clip.clip.frame_count() << " frames at "
          << clip.clip.frame_rate << " fps, " << clip.clip.tracks.size() << " joints, "
          << clip.clip.key_count() << " keys\n";
  }
  return kExitOk;
}

int run_anim_extract(const AnimArgs& a, std::ostream& out, std::ostream& err) {
  if (!a.clip) throw UsageError("anim extract needs --clip NAME (anim list names them)");
  if (!a.output) throw UsageError("anim extract needs -o CLIP.a3d");
  if (lowercase_extension(*a.output) != ".a3d")
    throw UsageError("-o must name an .a3d file, not '" + a.output->string() + "'");
  const LoadedProject loaded = read_anim_project(a, err);
  std::string names;
  for (const ProjectClip& clip : loaded.project.clips) {
    if (clip.name == *a.clip)
      return write_output_clip(*a.output, clip.clip, ClipFileKind::kKeyFrames, out);
    names += (names.empty() ? "'" : ", '") + clip.name + "'";
  }
  throw bad_input(a.file->string() + ": no clip '" + *a.clip + "'; " +
                  (names.empty() ? std::string("it has no clips") : "its clips: " + names));
}

}  // namespace

int run_anim(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  const char* actions = "info, bake, reduce, joints, export-bvh, list or extract";
  if (args.size() < 2) throw UsageError(std::string("anim needs ") + actions);
  const std::string& action = args[1];
  if (action != "info" && action != "bake" && action != "reduce" && action != "joints" &&
      action != "export-bvh" && action != "list" && action != "extract")
    throw UsageError(std::string("anim takes ") + actions + ", not '" + action + "'");
  const AnimArgs a = parse_anim_args(args, action);
  if (action == "info") return run_anim_info(a, out, err);
  if (action == "bake") return run_anim_bake(a, out);
  if (action == "reduce") return run_anim_reduce(a, out);
  if (action == "joints") return run_anim_joints(a, out, err);
  if (action == "list") return run_anim_list(a, out, err);
  if (action == "extract") return run_anim_extract(a, out, err);
  return run_anim_export_bvh(a, out, err);
}

int run_retarget(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> input, output, skel, map_file, mesh_file, graph_dir;
  std::vector<int> graph_frames;
  std::optional<UpAxis> up;
  std::optional<std::string> clip_choice, as_new_clip;
  bool json = false, flip_sides = false, force = false;
  ArgumentCursor cursor(args, 1, "retarget");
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
    } else if (arg == "--clip") {
      clip_choice = cursor.value_of(arg);
    } else if (arg == "--force") {
      force = true;
    } else if (arg == "--as-new-clip") {
      as_new_clip = cursor.value_of(arg);
      if (as_new_clip->empty()) throw UsageError("--as-new-clip needs a name");
    } else if (arg == "--graph-out") {
      graph_dir = cursor.value_of(arg);
    } else if (arg == "--graph-frames") {
      for (const std::string& item : split_commas(cursor.value_of(arg)))
        graph_frames.push_back(parse_positive_int(item, arg));
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(input, arg, "retarget takes one MOTION");
    }
  }
  if (!input) throw UsageError("retarget needs a MOTION (a BVH or an animated scene file)");
  if (!output) throw UsageError("retarget needs -o CLIP.a3d (or -o PROJECT.a3dproj)");
  const bool into_project = is_project_path(*output);
  if (as_new_clip && !into_project)
    throw UsageError("--as-new-clip names a clip of a project: -o must be a PROJECT.a3dproj");
  if (!skel && !into_project)
    throw UsageError("retarget needs --skel S: the skeleton the motion goes onto");
  // Into a project: its skeleton (unless --skel) and its clips, which the motion joins.
  std::optional<LoadedProject> project;
  std::string clip_name;
  int replaced = -1;  // the project's clip the motion replaces
  if (into_project) {
    if (!std::filesystem::is_directory(*output))
      throw bad_input(output->string() +
                      ": no such project (make one with `animate3d project new`)");
    project = load_project(*output);
    if (!project->problems.empty())
      throw bad_input(output->string() +
                      " opened with problems, and retarget does not save over "
                      "them: " +
                      project->problems.front());
    if (!skel && !project->project.skeleton)
      throw bad_input(output->string() + ": the project has no skeleton; give --skel S");
    clip_name = as_new_clip.value_or(input->stem().string());
    const std::vector<ProjectClip>& clips = project->project.clips;
    for (std::size_t c = 0; c < clips.size(); ++c)
      if (clips[c].name == clip_name) replaced = int(c);
  }
  const std::string skel_name = skel ? skel->string() : output->string();
  const Stopwatch reading;
  if (!is_motion_file(*input))
    throw bad_input(input->string() +
                    ": not a motion file: retarget reads BVH and scene files (.glb, .gltf, .fbx, "
                    ".dae, .x, .smd, .ms3d)");
  MeshWarnings motion_warnings;
  const MotionSource source = read_motion_source(*input, clip_choice, motion_warnings);
  for (const std::string& warning : motion_warnings) err << "warning: " << warning << '\n';
  const BvhMotion& motion = source.motion;
  const Skeleton skeleton = skel ? read_skeleton(*skel) : *project->project.skeleton;
  if (!up && !mesh_file && project) up = project->project.up_axis;
  std::vector<std::pair<std::string, std::string>> overrides;
  if (map_file) overrides = read_retarget_map(*map_file);
  const double read_ms = reading.elapsed_ms();
  if (motion.declared_frames >= 0)
    err << "warning: " << input->string() << ": 'Frames: " << motion.declared_frames
        << "' but the file holds " << motion.frame_count << " frames; all are read\n";
  // Which way our skeleton stands: --up, else its mesh's, else what makes it a body.
  if (!up && mesh_file) {
    up = choose_up_axis(read_command_scene(*mesh_file, err), std::nullopt).axis;
  }
  const UpAxis axis = up.value_or(guess_skeleton_up_axis(skeleton));
  MotionRetarget result;
  try {
    result = retarget_motion(motion, skeleton, axis, overrides, flip_sides, force);
  } catch (const Error& error) {
    std::string what = input->string();
    what.append(" onto ").append(skel_name).append(": ").append(error.what());
    throw Error(error.kind(), what);
  }
  for (const std::string& warning : undriven_warnings(result))
    err << "warning: " << input->string() << " onto " << skel_name << ": " << warning << '\n';
  for (const int frame : graph_frames)
    if (graph_dir && frame > motion.frame_count)
      throw UsageError("--graph-frames: the capture has " + std::to_string(motion.frame_count) +
                       " frames");
  // What would be written over is refused once the inputs are known good, before anything is
  // written: a motion never replaces a clip or keys unasked.
  if (project && replaced >= 0) {
    const std::size_t keys = project->project.clips[std::size_t(replaced)].clip.key_count();
    if (as_new_clip)
      throw cannot_write(output->string() + " already has a clip '" + clip_name +
                         "'; --as-new-clip needs a name it does not have");
    if (keys > 0 && !force)
      throw cannot_write(output->string() + ": the clip '" + clip_name + "' has " +
                         std::to_string(keys) +
                         " keys; not replaced. Give --as-new-clip NAME to add the motion beside "
                         "it, or --force to replace it");
  } else if (!project && std::filesystem::exists(*output) && !force) {
    throw cannot_write(output->string() +
                       " exists; not written over. Give another -o, or --force to replace it");
  }
  writing([&] {
    if (project) {
      std::vector<ProjectClip>& clips = project->project.clips;
      if (replaced >= 0)
        clips[std::size_t(replaced)].clip = result.clip;
      else
        clips.push_back({clip_name, result.clip});
      save_project(*output, project->project);
    } else {
      write_clip(*output, result.clip, ClipFileKind::kFrames);
    }
    // The capture's bones at chosen frames, where they stand on our mesh, as line graphs
    // `open --graph` draws over the posed figure.
    if (graph_dir) {
      std::filesystem::create_directories(*graph_dir);
      const RetargetJob job{&skeleton, &result.target_labels, up_vector(axis), &motion,
                            &result.mapping};
      for (const int frame : graph_frames) {
        LineGraph graph;
        for (const glm::dvec3& p : capture_in_mesh(job, frame - 1)) graph.points.push_back(p);
        for (std::size_t j = 0; j < motion.joints.size(); ++j)
          if (motion.joints[j].parent >= 0)
            graph.edges.push_back({motion.joints[j].parent, int(j)});
        write_line_graph(*graph_dir / ("capture-" + std::to_string(frame) + ".obj"), graph,
                         input->filename().string() + " at frame " + std::to_string(frame));
      }
    }
  });
  if (json) {
    nlohmann::ordered_json doc = retarget_json(result, skeleton, motion);
    doc["up_axis"] = up_axis_name(axis);
    if (source.clip_index >= 0)
      doc["clip"] = {{"name", source.clip_name}, {"index", source.clip_index}};
    if (project) doc["project_clip"] = {{"name", clip_name}, {"replaced", replaced >= 0}};
    doc["timings_ms"]["read"] = read_ms;
    out << doc.dump(2) << '\n';
  } else {
    if (project)
      out << output->string() << ": clip '" << clip_name << "' "
          << (replaced >= 0 ? "replaced" : "added") << ", ";
    else
      out << output->string() << ": ";
    out << result.clip.frame_count() << " frames at " << result.clip.frame_rate << " fps, "
        << result.mapping.anchors.size() << " of " << skeleton.joints.size()
        << " joints following the capture (mean bone angle " << std::fixed << std::setprecision(1)
        << result.report.mean_bone_angle_deg << " degrees)\n";
    for (const std::string& note : result.mapping.notes) err << "note: " << note << '\n';
  }
  return kExitOk;
}

int run_export(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> input, output, skel, weights_file;
  std::vector<std::filesystem::path> anims;
  std::optional<UpAxis> up;
  std::string names = "generic";
  bool names_given = false;
  std::optional<RigTemplate> rig_template;
  bool flip_sides = false;
  FingerMode fingers = kDefaultFingerMode;
  ArgumentCursor cursor(args, 1, "export");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "-o" || arg == "--out") {
      output = cursor.value_of(arg);
    } else if (arg == "--names") {
      names = take_joint_names(cursor);
      names_given = true;
    } else if (arg == "--template") {
      rig_template = take_rig_template(cursor);
    } else if (arg == "--flip-sides") {
      flip_sides = true;
    } else if (arg == "--fingers") {
      fingers = take_finger_mode(cursor);
    } else if (arg == "--skel") {
      skel = cursor.value_of(arg);
    } else if (arg == "--weights") {
      weights_file = cursor.value_of(arg);
    } else if (arg == "--anim") {
      anims.push_back(cursor.value_of(arg));
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(input, arg, "export takes one PROJECT_OR_MESH");
    }
  }
  if (!input) throw UsageError("export needs a project (NAME.a3dproj) or a MESH");
  if (!output) throw UsageError("export needs -o OUT.glb or OUT.gltf");
  const std::string extension = lowercase_extension(*output);
  if (extension != ".glb" && extension != ".gltf")
    throw UsageError("-o must name a .glb or .gltf file, not '" + output->string() + "'");
  if (skel.has_value() != weights_file.has_value())
    throw UsageError("--skel and --weights go together");
  const bool project_input = is_project_path(*input);
  if (project_input && skel)
    throw UsageError("a project brings its own rig; --skel and --weights are for a bare mesh");
  if (!anims.empty() && !project_input && !skel)
    throw UsageError("--anim needs a rig: --skel and --weights, or a project");
  refuse_template_with_names(rig_template, names_given);
  if (rig_template && !project_input && !skel)
    throw UsageError("--template needs a rig: --skel and --weights, or a project");

  RawMesh mesh;
  MeshLook look;  // the file's normals, UVs, materials and meshes, written back
  std::string mesh_name;
  UpAxisChoice mesh_up;  // which way the mesh stands, for the joint labels behind --names
  std::optional<Skeleton> skeleton;
  std::optional<SkinWeights> weights;
  std::vector<ProjectClip> clips;
  if (project_input) {
    LoadedProject loaded = load_project(*input);
    for (const auto& problem : loaded.problems) err << "warning: " << problem << '\n';
    mesh_up = loaded.project.up_axis
                  ? UpAxisChoice{*loaded.project.up_axis, "project", ""}
                  : choose_up_axis({loaded.mesh, {}, loaded.file_up_axis, {}}, std::nullopt);
    mesh = std::move(loaded.mesh);
    look = std::move(loaded.look);
    mesh_name = std::filesystem::path(loaded.project.mesh_name).stem().string();
    if (loaded.project.skeleton && loaded.project.weights) {
      skeleton = std::move(loaded.project.skeleton);
      weights = std::move(loaded.project.weights);
      clips = std::move(loaded.project.clips);
    } else if (loaded.project.skeleton || !anims.empty()) {
      throw bad_input(input->string() +
                      ": the project has no complete rig (skeleton and weights) to export");
    }
    // A project's own rig is checked against its mesh as the package is read.
  } else {
    ImportedScene read = read_command_scene(*input, err);
    mesh_up = choose_up_axis(read, std::nullopt);
    mesh = std::move(read.mesh);
    look = std::move(read.look);
    mesh_name = input->stem().string();
  }
  std::optional<JointLabels> file_labels;  // what a conformed rig's .skel says its joints are
  if (skel) {
    RigFiles rig = read_rig_files(*skel, *weights_file, *input, mesh.positions.size());
    skeleton = std::move(rig.skeleton);
    weights = std::move(rig.weights);
    file_labels = std::move(rig.labels);
  }
  for (const auto& anim : anims) clips.push_back({anim.stem().string(), read_clip(anim)});

  if (skeleton && rig_template) {
    // The rig conformed to the template; its weights computed for the conformed joints, and
    // the clips' tracks following the joints they moved.
    const JointLabels labels =
        file_labels && !flip_sides
            ? *file_labels
            : label_joints(*skeleton, {up_vector(up.value_or(mesh_up.axis)), flip_sides});
    ConformedSkeleton conformed = conform_for_command(*skeleton, labels, *rig_template, *input);
    std::vector<std::pair<std::string, std::string>> pairs;
    for (std::size_t c = 0; c < conformed.origin.size(); ++c)
      if (const int o = conformed.origin[c]; o >= 0)
        pairs.push_back({skeleton->joints[std::size_t(o)].name, conformed.skeleton.joints[c].name});
    for (ProjectClip& clip : clips) {
      rename_tracks(clip.clip, pairs);
      std::erase_if(clip.clip.tracks,
                    [&](const Track& track) { return conformed.skeleton.find(track.joint) < 0; });
    }
    weights = weights_for_conformed(mesh, conformed, *weights, *input, err);
    skeleton = std::move(conformed.skeleton);
  } else if (skeleton && names != "generic") {
    // Engines' humanoid importers look for names they know: rename joints and clip tracks.
    JointLabels labels =
        label_joints(*skeleton, {up_vector(up.value_or(mesh_up.axis)), flip_sides});
    if (fingers == FingerMode::kAuto) label_fingers(*skeleton, labels);
    const auto pairs = rename_joints(*skeleton, labels, names);
    for (ProjectClip& clip : clips) rename_tracks(clip.clip, pairs);
  }

  GltfExportInput request;
  request.mesh = &mesh;
  request.mesh_name = mesh_name;
  request.look = &look;
  request.skeleton = skeleton ? &*skeleton : nullptr;
  request.weights = weights ? &*weights : nullptr;
  for (const ProjectClip& clip : clips) request.clips.push_back({clip.name, &clip.clip});
  request.z_up = up == UpAxis::kZ;
  const Stopwatch exporting;
  GltfExportReport report;
  try {
    report = export_gltf(*output, request);
  } catch (const FileError& error) {
    std::string what = "cannot write ";
    what.append(output->string()).append(": ").append(error.problem());
    throw cannot_write(what);
  } catch (const Error& error) {
    throw Error(error.kind(), input->string() + ": " + error.what());
  }
  const double ms = exporting.elapsed_ms();
  for (const auto& warning : report.warnings) err << "warning: " << warning << '\n';
  out << output->string() << ": " << report.vertices << " vertices, " << report.triangles
      << " triangles, " << report.joints << " joints, " << report.animations << " animations ("
      << report.channels << " channels), written in " << std::fixed << std::setprecision(1) << ms
      << " ms\n";
  return kExitOk;
}

}  // namespace a3d::cli
