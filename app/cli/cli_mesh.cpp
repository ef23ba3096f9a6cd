// The commands on a mesh: info, rig, mrg (the Reeb-graph baseline) and pose.
#include "app/cli/cli_internal.h"

#include "animation/clip_io.h"
#include "animation/pose.h"
#include "app/document/retarget_command.h"
#include "app/document/rig_report.h"
#include "engine/line_graph.h"
#include "engine/mesh_cleanup.h"
#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "engine/mesh_report.h"
#include "engine/scene_import.h"
#include "skeleton/reeb_graph.h"
#include "skeleton/skeleton_io.h"

#include <algorithm>
#include <iomanip>
#include <nlohmann/json.hpp>

namespace a3d::cli {
namespace {

nlohmann::json to_json(const glm::vec3& v) {
  return {v.x, v.y, v.z};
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

void print_animations(const SceneMotion& motion, std::ostream& out) {
  if (motion.animations.empty()) return;
  out << "  " << std::left << std::setw(24) << "animations" << motion.animations.size() << '\n';
  for (std::size_t a = 0; a < motion.animations.size(); ++a) {
    const SceneAnimation& clip = motion.animations[a];
    out << "    " << std::setw(4) << std::right << a << std::left << "  '" << clip.name << "' "
        << clip.frames << " frames at " << clip.rate << " fps, " << clip.joints
        << " joints animated\n";
  }
}

// A scene file with a skeleton and clips but no surface (a Mixamo download without skin):
// what motion it holds, and why there is no mesh.
int print_motion_info(const std::filesystem::path& file, const SceneMotion& motion,
                      const std::string& no_mesh, bool json, std::ostream& out) {
  const FileSkeleton skeleton = scene_motion_skeleton(motion);
  if (json) {
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (std::size_t j = 0; j < skeleton.size(); ++j) {
      const glm::dvec3& p = skeleton.positions[j];
      joints.push_back({{"name", skeleton.names[j]},
                        {"parent", skeleton.parents[j]},
                        {"position", {p.x, p.y, p.z}}});
    }
    nlohmann::ordered_json doc = {{"file", file.string()},
                                  {"vertices", 0},
                                  {"faces", 0},
                                  {"no_surface", no_mesh},
                                  {"file_skeleton", {{"joints", joints}}},
                                  {"animations", scene_animations_json(motion)}};
    if (motion.file_up_axis) doc["up_axis"] = up_axis_json(*motion.file_up_axis);
    out << doc.dump(2) << '\n';
  } else {
    out << file.string() << '\n';
    out << "  " << std::left << std::setw(24) << "surface"
        << "none (" << no_mesh << "): a motion source\n";
    out << "  " << std::left << std::setw(24) << "file skeleton" << skeleton.size()
        << " joints, root " << skeleton.names.front() << '\n';
    print_animations(motion, out);
  }
  return kExitOk;
}

}  // namespace

int run_info(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file;
  std::optional<UpAxis> up;
  bool json = false;
  ArgumentCursor cursor(args, 1, "info");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--json") {
      json = true;
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(file, arg, "info takes one MESH");
    }
  }
  if (!file) throw UsageError("info needs a MESH");

  MeshWarnings warnings;
  // Scene files may carry the artist's skeleton and its animations, which info shows beside
  // the surface; one with a skeleton and clips but no surface is a motion source.
  std::optional<SceneMotion> motion;
  if (is_scene_file(*file)) {
    try {
      MeshWarnings motion_warnings;
      motion = read_scene_motion(*file, motion_warnings);
    } catch (const MeshReadError&) {
      // What is wrong with the file is said by the mesh's reading below.
    }
  }
  ImportedScene scene;
  try {
    scene = read_mesh_file(*file, warnings);
  } catch (const MeshReadError& error) {
    if (!motion || motion->names.empty() || motion->animations.empty()) throw;
    return print_motion_info(*file, *motion, error.problem(), json, out);
  }
  const UpAxisChoice up_axis = choose_up_axis(scene, up);
  const std::optional<RawMesh> mesh = std::move(scene.mesh);
  const FileSkeleton file_skeleton = std::move(scene.skeleton);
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
    if (motion) doc["animations"] = scene_animations_json(*motion);
    out << doc.dump(2) << '\n';
  } else {
    print_report_text(*file, report, out);
    out << "  " << std::left << std::setw(24) << "up axis"
        << (up_axis.axis == UpAxis::kZ ? 'Z' : 'Y') << " (" << up_axis.source << ": "
        << up_axis.evidence << ")\n";
    const MeshCleanupReport& c = clean.report;
    out << "  " << std::left << std::setw(24) << "clean-up" << c.vertices_merged
        << " vertices welded, " << c.degenerate_faces_removed << " degenerate and "
        << c.duplicate_faces_removed << " duplicate faces dropped\n";
    out << "  " << std::left << std::setw(24) << "parts" << model.parts.parts.size() << " (";
    // A damaged file (one coordinate of 1e37) can lose every face to the clean-up.
    if (model.parts.parts.empty())
      out << "no face left after the clean-up: nothing to rig";
    else
      out << model.roles.body_parts() << " body";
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
    if (motion) print_animations(*motion, out);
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
  bool names_given = false;
  std::optional<RigTemplate> rig_template;
  bool flip_sides = false;
  ArgumentCursor cursor(args, 1, "rig");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--json") {
      json = true;
    } else if (arg == "--up") {
      up = take_up_axis(cursor);
    } else if (arg == "--names") {
      names = take_joint_names(cursor);
      names_given = true;
    } else if (arg == "--template") {
      rig_template = take_rig_template(cursor);
    } else if (arg == "--flip-sides") {
      flip_sides = true;
    } else if (arg == "--fingers") {
      params.fingers = take_finger_mode(cursor);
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
      params.weights.smoothing = parse_count(cursor.value_of(arg), arg);
    } else if (arg == "--threads") {
      params.threads = take_threads(cursor);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(file, arg, "rig takes one MESH");
    }
  }
  if (!file) throw UsageError("rig needs a MESH");
  refuse_template_with_names(rig_template, names_given);

  const ImportedScene scene = read_command_scene(*file, err);
  const RawMesh* mesh = &scene.mesh;
  // With a template the weights are computed once, for the conformed joints.
  const bool weights_wanted = params.skin_weights;
  if (rig_template) params.skin_weights = false;
  // The hands the fingers stage refines are found by the labels, on the mesh's up axis.
  const UpAxisChoice guessed_up = choose_up_axis(scene, up);
  params.up = up_vector(guessed_up.axis);
  const RigJob job{mesh, params};
  if (const std::string problem = job.Validate(); !problem.empty())
    throw UsageError("rig: " + problem);
  RigResult result;
  try {
    result = run_rig_job(job, *file);
  } catch (const Error& error) {
    if (error.kind() != ErrorKind::kUsage) throw;  // --body naming a part the model lacks
    throw UsageError("rig: " + std::string(error.what()));
  }

  // What each joint is, from the shape standing on its up axis; the names the preset gives.
  const UpAxisChoice up_axis = choose_up_axis_by_labels(result.skeleton, guessed_up);
  JointLabels labels = label_joints(result.skeleton, {up_vector(up_axis.axis), flip_sides});
  if (params.fingers == FingerMode::kAuto) label_fingers(result.skeleton, labels);
  double template_ms = 0.0;
  if (rig_template) {
    template_ms =
        conform_rig_result(*mesh, params, weights_wanted, *rig_template, *file, result, labels);
    params.skin_weights = weights_wanted;
  } else {
    rename_joints(result.skeleton, labels, names);
  }

  const auto [skeleton_file, weights_file] =
      write_rig_files(out_dir, file->stem().string(), result.skeleton, result.weights,
                      rig_template ? &labels : nullptr);
  if (json) {
    nlohmann::ordered_json report = rig_report_json(*mesh, params, result);
    report["up_axis"] = up_axis_json(up_axis);
    add_labels_json(report, labels, rig_template ? rig_template_name(*rig_template) : names);
    if (rig_template) {
      report["template"] = rig_template_name(*rig_template);
      report["timings_ms"]["template"] = template_ms;
    }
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

int run_mrg(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<std::filesystem::path> file, graph_out;
  bool json = false;
  MrgParams params;
  ArgumentCursor cursor(args, 1, "mrg");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--json") {
      json = true;
    } else if (arg == "--levels") {
      params.levels = parse_count(cursor.value_of(arg), arg);
    } else if (arg == "--base-points") {
      params.base_points = parse_positive_int(cursor.value_of(arg), arg);
    } else if (arg == "--graph-out") {
      graph_out = cursor.value_of(arg);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(file, arg, "mrg takes one MESH");
    }
  }
  if (!file) throw UsageError("mrg needs a MESH");

  const std::optional<RawMesh> mesh = read_command_scene(*file, err).mesh;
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
    writing([&] {
      write_line_graph(*graph_out, graph,
                       "Multiresolution Reeb graph of " + file->filename().string() + ", " +
                           std::to_string(finest.intervals) + " intervals (" + version_string() +
                           ")");
    });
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
  ArgumentCursor cursor(args, 1, "pose");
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
      method = take_skinning_method(cursor);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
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
  refuse_overwrite(*file, *output, "-o would overwrite the input mesh; choose another name");

  MeshWarnings warnings;
  const RawMesh mesh = read_mesh_file(*file, warnings).mesh;
  const auto [skeleton, weights, labels] =
      read_rig_files(*skel, *weights_file, *file, mesh.positions.size());
  Pose pose = Pose::rest(skeleton);
  if (anim) pose = clip_pose(read_clip(*anim), *anim, skeleton, *skel, *frame, err);
  for (const Edit& edit : edits) {
    const int joint = skeleton.find(edit.joint);
    if (joint < 0) throw bad_input(skel->string() + " has no joint '" + edit.joint + "'");
    JointTransform& local = pose.local[std::size_t(joint)];
    if (edit.kind == 'r') local.rotation = rotation_from_euler_degrees(edit.value) * local.rotation;
    if (edit.kind == 't') local.translation += edit.value;
    if (edit.kind == 's') local.scale *= edit.value;
  }
  RawMesh posed = mesh;
  posed.positions =
      skin_positions(mesh.positions, weights, compute_skinning_transforms(skeleton, pose), method);
  writing([&] { write_mesh(*output, posed); });
  out << output->string() << ": " << posed.positions.size() << " vertices posed with "
      << skinning_method_name(method) << " (" << edits.size() << " joint edits)\n";
  return kExitOk;
}

}  // namespace a3d::cli
