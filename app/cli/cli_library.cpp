// The commands on files that hold more than one model's worth: project (new, info) and
// library (add, match, rig, list, remove, thumbnail, copy).
#include "app/cli/cli_internal.h"

#include "animation/clip_io.h"
#include "app/document/file_rig_import.h"
#include "app/document/library_store.h"
#include "app/document/project.h"
#include "app/document/rig_report.h"
#include "app/document/settings.h"
#include "engine/file_io.h"
#include "engine/media/image.h"
#include "engine/media/thumbnail.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/skeleton_library.h"

#include <algorithm>
#include <iomanip>
#include <nlohmann/json.hpp>

namespace a3d::cli {

std::unique_ptr<LibraryStore> open_library(const std::string& given) {
  const std::string location = choose_library_location(given, settings_file_path());
  if (location.empty())
    throw LibraryStoreError("no library (set HOME, or give --library FILE or a postgresql:// URL)");
  if (given.empty() && !is_postgresql_location(location)) {
    // The user's data directory, or the one settings.json names, made on first use.
    std::error_code ignored;
    std::filesystem::create_directories(std::filesystem::path(location).parent_path(), ignored);
  }
  return open_library_store(location);
}

namespace {

int run_project_info(const std::filesystem::path& input, bool json, std::ostream& out,
                     std::ostream& err) {
  const LoadedProject loaded = load_project(input);
  const Project& p = loaded.project;
  if (json) {
    nlohmann::ordered_json clips = nlohmann::ordered_json::array();
    for (const ProjectClip& c : p.clips)
      clips.push_back(
          {{"name", c.name}, {"frames", c.clip.frame_count()}, {"keys", c.clip.key_count()}});
    const nlohmann::ordered_json doc = {
        {"project", input.string()},
        {"mesh",
         {{"name", p.mesh_name},
          {"vertices", loaded.mesh.positions.size()},
          {"faces", loaded.mesh.triangles.size()}}},
        {"up_axis",
         up_axis_json(p.up_axis ? UpAxisChoice{*p.up_axis, "project", "saved with the project"}
                                : choose_up_axis(
                                      {loaded.mesh, loaded.file_skeleton, loaded.file_up_axis, {}},
                                      std::nullopt))},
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
    out << input.string() << ": " << p.mesh_name << " (" << loaded.mesh.positions.size()
        << " vertices), "
        << (p.skeleton ? std::to_string(p.skeleton->joints.size()) + " joints" : "no skeleton")
        << ", " << (p.weights ? "weights" : "no weights") << ", " << p.clips.size() << " clips\n";
    for (const auto& problem : loaded.problems) err << "warning: " << problem << '\n';
  }
  return kExitOk;
}

struct ProjectNewArgs {
  std::filesystem::path input, output;
  std::optional<std::filesystem::path> skel, weights_file;
  std::vector<std::filesystem::path> anims;  // in order, each a clip named after its file
  std::optional<UpAxis> up;
  std::optional<RigTemplate> rig_template;
  bool rig = false;
  bool file_rig = false;
  unsigned threads = 0;
  FingerMode fingers = kDefaultFingerMode;
};

int run_project_new(const ProjectNewArgs& a, std::ostream& out, std::ostream& err) {
  MeshWarnings side_warnings;
  Project project = project_from_mesh(a.input, &side_warnings);
  for (const std::string& warning : side_warnings) err << "warning: " << warning << '\n';
  project.up_axis = a.up;
  project.rig_template = a.rig_template;
  MeshWarnings warnings;
  ImportedScene scene = read_mesh_file(a.input, warnings);
  const RawMesh& mesh = scene.mesh;
  const UpAxis up = choose_up_axis(scene, a.up).axis;
  if (a.rig) {
    RigParams params;
    params.threads = a.threads;
    params.fingers = a.fingers;
    if (a.up) params.up = up_vector(*a.up);
    params.skin_weights = !a.rig_template;  // with a template, for the conformed joints only
    RigResult result = run_rig_job(RigJob{&mesh, params}, a.input);
    if (a.rig_template) {
      JointLabels labels = label_joints(result.skeleton, {up_vector(up), false});
      if (params.fingers == FingerMode::kAuto) label_fingers(result.skeleton, labels);
      conform_rig_result(mesh, params, true, *a.rig_template, a.input, result, labels);
    }
    project.skeleton = result.skeleton;
    project.weights = result.weights;
  } else if (a.file_rig ||
             (!a.skel && is_animate3d_gltf(project.mesh_bytes) && !scene.skeleton.empty())) {
    // Taken as the file has it; one of our own exports unasked.
    FileRig rig = read_file_rig(a.input, scene.skeleton, mesh.positions.size());
    for (const std::string& warning : rig.warnings) err << "warning: " << warning << '\n';
    project.skeleton = std::move(rig.skeleton);
    project.weights = std::move(rig.weights);
    for (FileClip& clip : rig.clips)
      project.clips.push_back({std::move(clip.name), std::move(clip.clip)});
  } else if (a.skel) {
    RigFiles rig = read_rig_files(*a.skel, *a.weights_file, a.input, mesh.positions.size());
    if (a.rig_template) {
      const JointLabels labels =
          rig.labels ? *rig.labels : label_joints(rig.skeleton, {up_vector(up), false});
      ConformedSkeleton conformed =
          conform_for_command(rig.skeleton, labels, *a.rig_template, a.input);
      rig.weights = weights_for_conformed(mesh, conformed, rig.weights, a.input, err);
      rig.skeleton = std::move(conformed.skeleton);
    }
    project.skeleton = std::move(rig.skeleton);
    project.weights = std::move(rig.weights);
  }
  for (const std::filesystem::path& anim : a.anims) {
    std::vector<std::string> taken;
    for (const ProjectClip& clip : project.clips) taken.push_back(clip.name);
    project.clips.push_back({unique_clip_name(taken, anim.stem().string()), read_clip(anim)});
  }
  if (!project.clips.empty()) {
    project.render.first_frame = project.clips[0].clip.first_frame;
    project.render.last_frame = project.clips[0].clip.last_frame;
    project.render.video.frame_rate = project.clips[0].clip.frame_rate;
  }
  writing([&] { save_project(a.output, project); });
  out << a.output.string() << ": " << project.mesh_name << ", "
      << (project.skeleton ? std::to_string(project.skeleton->joints.size()) + " joints"
                           : "no skeleton")
      << ", " << project.clips.size() << " clips\n";
  return kExitOk;
}

}  // namespace

int run_project(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() < 2) throw UsageError("project needs new or info");
  const std::string& action = args[1];
  if (action != "new" && action != "info")
    throw UsageError("project takes new or info, not '" + action + "'");
  std::optional<std::filesystem::path> input, output;
  ProjectNewArgs a;
  bool json = false;
  ArgumentCursor cursor(args, 2, "project " + action);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--up") {
      a.up = take_up_axis(cursor);
    } else if (arg == "-o" || arg == "--out") {
      output = cursor.value_of(arg);
    } else if (arg == "--rig") {
      a.rig = true;
    } else if (arg == "--file-rig" && action == "new") {
      a.file_rig = true;
    } else if (arg == "--template" && action == "new") {
      a.rig_template = take_rig_template(cursor);
    } else if (arg == "--threads") {
      a.threads = take_threads(cursor);
    } else if (arg == "--fingers") {
      a.fingers = take_finger_mode(cursor);
    } else if (arg == "--skel") {
      a.skel = cursor.value_of(arg);
    } else if (arg == "--weights") {
      a.weights_file = cursor.value_of(arg);
    } else if (arg == "--anim") {
      a.anims.push_back(cursor.value_of(arg));
    } else if (arg == "--json") {
      json = true;
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else {
      take_operand(input, arg, "project " + action + " takes one input");
    }
  }
  if (!input)
    throw UsageError(action == "new" ? "project new needs a MESH"
                                     : "project info needs NAME.a3dproj");
  if (action == "info") return run_project_info(*input, json, out, err);

  if (!output) throw UsageError("project new needs -o NAME.a3dproj");
  if (!is_project_path(*output)) throw UsageError("-o must name a folder ending in .a3dproj");
  if (a.rig && a.skel) throw UsageError("--rig and --skel both give a skeleton: choose one");
  if (a.file_rig && (a.rig || a.skel))
    throw UsageError("--file-rig takes the file's rig; --rig and --skel make another: choose one");
  if (a.file_rig && a.rig_template)
    throw UsageError("--template conforms a rig we make; --file-rig keeps the file's as it is");
  if (a.rig_template && !a.rig && !a.skel)
    throw UsageError("--template needs a rig: --rig, or --skel and --weights");
  if (a.skel.has_value() != a.weights_file.has_value())
    throw UsageError("--skel and --weights go together");
  a.input = *input;
  a.output = *output;
  return run_project_new(a, out, err);
}

namespace {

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

// What the library commands take; the table says which command takes which.
struct LibraryArgs {
  std::string command;  // "library add"
  std::optional<std::filesystem::path> picture, skel, out_dir;
  std::string library;  // --library: a file or a postgresql:// URL; empty: the settings' or default
  std::optional<std::string> operand, name;
  bool json = false, add_computed = false;
  std::size_t top = kDefaultMatchesShown;
  bool top_given = false;  // --top: that many places ranked exactly, whatever they cost
  LibraryParams params;
  RigParams rig_params;                     // the pipeline's, where a command runs it
  std::optional<RigTemplate> rig_template;  // library rig --template
};

LibraryArgs parse_library_args(const std::vector<std::string>& args, const std::string& action) {
  LibraryArgs a;
  a.command = "library " + action;
  ArgumentCursor cursor(args, 2, a.command);
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (arg == "--library") {
      a.library = cursor.value_of(arg);
    } else if (arg == "--json") {
      a.json = true;
    } else if (arg == "--skel") {
      a.skel = cursor.value_of(arg);
    } else if (arg == "--name") {
      a.name = cursor.value_of(arg);
    } else if (arg == "--out") {
      a.out_dir = cursor.value_of(arg);
    } else if (arg == "--add") {
      a.add_computed = true;
    } else if (arg == "--template" && action == "rig") {
      a.rig_template = take_rig_template(cursor);
    } else if (arg == "-o") {
      a.picture = cursor.value_of(arg);
    } else if (arg == "--top") {
      a.top = std::size_t(parse_positive_int(cursor.value_of(arg), arg));
      a.top_given = true;
    } else if (arg == "--reuse-threshold") {
      a.params.reuse_threshold = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--average-threshold") {
      a.params.average_threshold = parse_number(cursor.value_of(arg), arg);
    } else if (arg == "--threads") {
      a.rig_params.threads = take_threads(cursor);
    } else if (arg == "--fingers" && action == "rig") {
      a.rig_params.fingers = take_finger_mode(cursor);
    } else if (is_option(arg)) {
      cursor.unhandled(arg);
    } else if (a.operand || action == "list") {
      throw UsageError(a.command + (action == "list" ? " takes no operand"
                                    : action == "remove" || action == "thumbnail"
                                        ? " takes one ID or NAME"
                                        : " takes one MESH"));
    } else {
      a.operand = arg;
    }
  }
  if (action != "list" && !a.operand)
    throw UsageError(a.command + (action == "remove" || action == "thumbnail"
                                      ? " needs an ID or NAME"
                                      : " needs a MESH"));
  if (action == "thumbnail" && !a.picture) throw UsageError("library thumbnail needs -o OUT.png");
  if (action == "rig" && !a.out_dir) throw UsageError("library rig needs --out DIR");
  if (const std::string problem = a.params.Validate(); !problem.empty())
    throw UsageError("library: " + problem);
  return a;
}

// The mesh a command adds or matches, and how its thumbnail stands. Read before the library is
// opened, so a bad input is reported before the library is touched.
struct LibraryMesh {
  RawMesh mesh;
  UpAxis up = UpAxis::kY;
};

LibraryMesh read_library_mesh(const std::filesystem::path& file, std::ostream& err) {
  ImportedScene scene = read_command_scene(file, err);
  const UpAxis up = choose_up_axis(scene, std::nullopt).axis;
  return {std::move(scene.mesh), up};
}

// Stores the model with its skeleton and picture in one transaction; gives back its id.
std::int64_t add_to_library(LibraryStore& store, const std::string& name,
                            const std::filesystem::path& mesh_file,
                            const ShapeDescriptor& descriptor, const Skeleton& skeleton,
                            const LibraryMesh& model) {
  LibraryModel stored;
  stored.name = name;
  stored.source = mesh_file.string();
  stored.descriptor = descriptor;
  stored.unit_skeleton = normalize_skeleton(skeleton, descriptor);
  stored.vertices = int(model.mesh.positions.size());
  stored.triangles = int(model.mesh.triangles.size());
  stored.thumbnail = encode_png(render_thumbnail(model.mesh, model.up));
  return store.add(stored);
}

int run_library_list(const LibraryArgs& a, std::ostream& out) {
  const std::unique_ptr<LibraryStore> opened = open_library(a.library);
  LibraryStore& store = *opened;
  const std::vector<LibraryRecord> records = store.list();
  if (a.json) {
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
    out << nlohmann::ordered_json{{"library", store.location()}, {"models", models}}.dump(2)
        << '\n';
  } else {
    out << store.location() << ": " << records.size() << " model"
        << (records.size() == 1 ? "" : "s") << '\n';
    for (const auto& r : records)
      out << "  #" << std::left << std::setw(6) << r.id << std::setw(28) << r.name << r.joints
          << " joints, from " << r.source << " (" << r.added << ")\n";
  }
  return kExitOk;
}

// The model named by ID or NAME; none is bad input naming the library.
LibraryRecord find_model(const LibraryStore& store, const std::string& id_or_name) {
  const std::optional<LibraryRecord> record = store.find(id_or_name);
  if (!record)
    throw bad_input(store.location() + ": no model with id or name '" + id_or_name + "'");
  return *record;
}

int run_library_thumbnail(const LibraryArgs& a, std::ostream& out) {
  const std::unique_ptr<LibraryStore> opened = open_library(a.library);
  LibraryStore& store = *opened;
  const LibraryRecord record = find_model(store, *a.operand);
  const auto png = store.thumbnail(record.id);
  if (!png)
    throw bad_input(store.location() + ": model '" + record.name +
                    "' has no picture (added by an older version)");
  writing([&] {
    write_file_atomically(
        *a.picture, std::string_view(reinterpret_cast<const char*>(png->data()), png->size()));
  });
  out << a.picture->string() << ": the picture of #" << record.id << " '" << record.name << "'\n";
  return kExitOk;
}

int run_library_remove(const LibraryArgs& a, std::ostream& out) {
  const std::unique_ptr<LibraryStore> opened = open_library(a.library);
  LibraryStore& store = *opened;
  const LibraryRecord record = find_model(store, *a.operand);
  store.remove(record.id);
  out << "removed #" << record.id << " '" << record.name << "' from " << store.location() << '\n';
  return kExitOk;
}

int run_library_add(const LibraryArgs& a, std::ostream& out, std::ostream& err) {
  const std::filesystem::path mesh_file = *a.operand;
  const LibraryMesh model = read_library_mesh(mesh_file, err);
  const std::unique_ptr<LibraryStore> opened = open_library(a.library);
  LibraryStore& store = *opened;
  Skeleton skeleton;
  if (a.skel) {
    skeleton = read_skeleton(*a.skel);
  } else {
    RigParams params_no_weights = a.rig_params;
    params_no_weights.skin_weights = false;
    skeleton = run_rig_job(RigJob{&model.mesh, params_no_weights}, mesh_file).skeleton;
  }
  const ShapeDescriptor descriptor = compute_shape_descriptor(model.mesh);
  const std::string model_name = a.name ? *a.name : mesh_file.stem().string();
  const std::int64_t id = add_to_library(store, model_name, mesh_file, descriptor, skeleton, model);
  out << "added #" << id << " '" << model_name << "' (" << skeleton.joints.size() << " joints"
      << (a.skel ? ", from " + a.skel->string() : std::string(", rigged by the pipeline"))
      << ") to " << store.location() << '\n';
  return kExitOk;
}

int run_library_match(const LibraryArgs& a, std::ostream& out, std::ostream& err) {
  const std::filesystem::path mesh_file = *a.operand;
  const LibraryMesh model = read_library_mesh(mesh_file, err);
  const std::unique_ptr<LibraryStore> opened = open_library(a.library);
  LibraryStore& store = *opened;
  const ShapeDescriptor descriptor = compute_shape_descriptor(model.mesh);
  // From here on is the match's time: the summaries read, ranked, the candidates fetched.
  const Stopwatch matching;
  // Without --top the decision is made first and the places shown are those it ranked
  // exactly: ten exact places for a shape unlike every stored one would read nearly every
  // descriptor, to list models too far off to be used.
  const StorePlan matched =
      plan_from_store(store, descriptor, a.params, {a.top_given ? a.top : 0}, &model.mesh);
  const double ms = matching.elapsed_ms();
  const LibraryPlan& plan = matched.pruned.plan;
  const std::vector<LibraryEntry>& entries = matched.pruned.entries;
  const std::size_t shown = std::min(a.top, matched.pruned.exact);
  if (a.json) {
    nlohmann::ordered_json doc = {
        {"file", mesh_file.string()},
        {"library", store.location()},
        {"models", matched.models},
        {"fetched", entries.size()},
        {"action", library_action_name(plan.action)},
        {"reason", plan.reason},
        {"outside_joints", plan.outside_joints},
        {"reuse_threshold", a.params.reuse_threshold},
        {"average_threshold", a.params.average_threshold},
        {"matches", matches_json(plan, entries, shown)},
        {"match_ms", ms},
    };
    out << doc.dump(2) << '\n';
  } else {
    out << mesh_file.string() << " against " << matched.models << " models in " << store.location()
        << " (" << int(ms + 0.5) << " ms, " << entries.size() << " compared in full):\n";
    print_matches(plan, entries, shown, out);
    if (!a.top_given && shown < a.top && shown < matched.models)
      out << "  (" << (shown == 0 ? "no model" : "only these")
          << " ranked exactly for the decision; --top " << a.top << " ranks the " << a.top
          << " closest)\n";
    out << library_action_name(plan.action) << ": " << plan.reason << '\n';
  }
  return kExitOk;
}

int run_library_rig(const LibraryArgs& a, std::ostream& out, std::ostream& err) {
  const std::filesystem::path mesh_file = *a.operand;
  const LibraryMesh model = read_library_mesh(mesh_file, err);
  const std::unique_ptr<LibraryStore> opened = open_library(a.library);
  LibraryStore& store = *opened;
  // The models that can count, fetched by the pruned ranking: the job's decision over them is
  // the one over the whole library. No places asked for: only the models that may be reused or
  // averaged are read, and the matches shown are those of them that are exact.
  const StorePlan matched =
      plan_from_store(store, compute_shape_descriptor(model.mesh), a.params, {0});
  const std::vector<LibraryEntry>& entries = matched.pruned.entries;
  RigParams rig_params = a.rig_params;
  if (a.rig_template) rig_params.skin_weights = false;  // computed for the conformed joints
  const LibraryRigJob job{&model.mesh, &entries, a.params, rig_params};
  if (const std::string problem = job.Validate(); !problem.empty())
    throw bad_input(mesh_file.string() + ": " + problem);
  LibraryRigResult result = run_rig_job(job, mesh_file);
  std::optional<std::int64_t> added;
  // The library keeps our own skeletons: what it stores is the one before any template.
  if (a.add_computed && result.computed)
    added = add_to_library(store, mesh_file.stem().string(), mesh_file, result.descriptor,
                           result.skeleton, model);
  std::optional<JointLabels> conformed_labels;
  if (a.rig_template) {
    const Stopwatch conforming;
    const JointLabels labels = label_joints(result.skeleton, {up_vector(model.up), false});
    ConformedSkeleton conformed =
        conform_for_command(result.skeleton, labels, *a.rig_template, mesh_file);
    result.skeleton = std::move(conformed.skeleton);
    conformed_labels = std::move(conformed.labels);
    if (a.rig_params.skin_weights) {
      const BodySolid body = voxelize_for_rig(model.mesh, a.rig_params);
      SkinWeightsParams weights = a.rig_params.weights;
      weights.threads = a.rig_params.threads;
      result.weights = bind_skin(model.mesh, body, body.solid, result.skeleton, weights, {},
                                 &result.weights_report);
    }
    result.total_ms += conforming.elapsed_ms();
  }
  const auto [skeleton_file, weights_file] =
      write_rig_files(*a.out_dir, mesh_file.stem().string(), result.skeleton, result.weights,
                      conformed_labels ? &*conformed_labels : nullptr);
  if (a.json) {
    nlohmann::ordered_json doc = {
        {"file", mesh_file.string()},
        {"library", store.location()},
        {"action", library_action_name(result.plan.action)},
        {"reason", result.plan.reason},
        {"outside_joints", result.plan.outside_joints},
        {"matches", matches_json(result.plan, entries, std::min(a.top, matched.pruned.exact))},
        {"skeleton", skeleton_file.string()},
        {"weights", result.weights.vertices.empty() ? "" : weights_file.string()},
        {"joints", result.skeleton.joints.size()},
        {"template", a.rig_template ? nlohmann::ordered_json(rig_template_name(*a.rig_template))
                                    : nlohmann::ordered_json()},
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
      out << "added #" << *added << " '" << mesh_file.stem().string() << "' to " << store.location()
          << '\n';
  }
  return kExitOk;
}

// library copy FROM TO: every model of one library added to another, of either kind.
int run_library_copy(const std::vector<std::string>& args, std::ostream& out) {
  std::vector<std::string> locations;
  ArgumentCursor cursor(args, 2, "library copy");
  while (!cursor.done()) {
    const std::string& arg = cursor.take();
    if (is_option(arg)) cursor.unhandled(arg);
    if (locations.size() == 2) throw UsageError("library copy takes FROM and TO, nothing more");
    locations.push_back(arg);
  }
  if (locations.size() != 2)
    throw UsageError("library copy needs FROM and TO (each a file or a postgresql:// URL)");
  if (locations[0] == locations[1])
    throw UsageError("library copy: FROM and TO are the same library");
  // A FROM that is not there is a mistake, not an empty library to create.
  if (!is_postgresql_location(locations[0]) && !std::filesystem::exists(locations[0]))
    throw bad_input(locations[0] + ": no such library");
  const std::unique_ptr<LibraryStore> from = open_library_store(locations[0]);
  const std::unique_ptr<LibraryStore> to = open_library_store(locations[1]);
  const std::size_t copied = copy_library(*from, *to);
  out << "copied " << copied << " model" << (copied == 1 ? "" : "s") << " from " << from->location()
      << " to " << to->location() << " (" << to->list().size() << " there now)\n";
  return kExitOk;
}

}  // namespace

int run_library(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() < 2)
    throw UsageError("library needs add, match, rig, list, remove, thumbnail or copy");
  const std::string& action = args[1];
  if (action == "copy") return run_library_copy(args, out);
  if (action != "add" && action != "match" && action != "rig" && action != "list" &&
      action != "remove" && action != "thumbnail")
    throw UsageError("library takes add, match, rig, list, remove, thumbnail or copy, not '" +
                     action + "'");
  const LibraryArgs a = parse_library_args(args, action);
  if (action == "list") return run_library_list(a, out);
  if (action == "thumbnail") return run_library_thumbnail(a, out);
  if (action == "remove") return run_library_remove(a, out);
  if (action == "add") return run_library_add(a, out, err);
  if (action == "match") return run_library_match(a, out, err);
  return run_library_rig(a, out, err);
}

}  // namespace a3d::cli
