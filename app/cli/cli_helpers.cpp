// The parsing, reading and writing the command line's commands share (app/cli/cli_internal.h).
#include "app/cli/cli_internal.h"

#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace a3d::cli {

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

int parse_count(const std::string& text, const std::string& option) {
  return text == "0" ? 0 : parse_positive_int(text, option);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    items.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return items;
}

std::vector<int> parse_part_list(const std::string& text, const std::string& option) {
  std::vector<int> parts;
  for (const std::string& item : split_commas(text)) {
    int value = -1;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (error != std::errc() || end != item.data() + item.size() || value < 0)
      throw UsageError(option +
                       " takes part numbers separated by commas (as info --json lists "
                       "them), not '" +
                       text + "'");
    parts.push_back(value);
  }
  return parts;
}

std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos)
    throw UsageError("--size takes WxH, such as 1280x720, not '" + text + "'");
  return {parse_positive_int(text.substr(0, x), "--size width"),
          parse_positive_int(text.substr(x + 1), "--size height")};
}

std::pair<std::string, glm::dvec3> parse_joint_vector(const std::string& text,
                                                      const std::string& option, bool single) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw UsageError(option + " takes JOINT:X,Y,Z, not '" + text + "'");
  const std::string joint = text.substr(0, colon), values = text.substr(colon + 1);
  std::vector<double> numbers;
  for (const std::string& item : split_commas(values))
    numbers.push_back(parse_number(item, option));
  if (single && numbers.size() == 1) return {joint, glm::dvec3(numbers[0])};
  if (numbers.size() != 3)
    throw UsageError(option + " takes three numbers after the joint name, not '" + values + "'");
  return {joint, glm::dvec3(numbers[0], numbers[1], numbers[2])};
}

ArgumentCursor::ArgumentCursor(const std::vector<std::string>& args, std::size_t first,
                               std::string command)
    : args_(args), next_(first), command_(std::move(command)) {}

const std::string& ArgumentCursor::take() {
  const std::string& arg = args_[next_++];
  if (is_option(arg) && !takes_option(command_, arg))
    throw UsageError(command_ + ": unknown option " + arg);
  return arg;
}

const std::string& ArgumentCursor::value_of(const std::string& option) {
  if (done()) throw UsageError(option + " needs a value");
  return args_[next_++];
}

void ArgumentCursor::unhandled(const std::string& option) const {
  std::string what = "the option table gives ";
  what.append(command_).append(" ").append(option).append(", which its parser does not handle");
  throw Error(ErrorKind::kInternal, what);
}

bool is_option(const std::string& arg) {
  return arg.size() > 1 && arg[0] == '-';
}

void take_operand(std::optional<std::filesystem::path>& operand, const std::string& arg,
                  const std::string& usage) {
  if (operand) throw UsageError(usage);
  operand = arg;
}

UpAxis take_up_axis(ArgumentCursor& cursor) {
  const std::string& value = cursor.value_of("--up");
  const std::optional<UpAxis> axis = parse_up_axis(value);
  if (!axis) throw UsageError("--up takes y or z, not '" + value + "'");
  return *axis;
}

std::string take_joint_names(ArgumentCursor& cursor) {
  const std::string& names = cursor.value_of("--names");
  const auto& presets = joint_name_presets();
  if (std::find(presets.begin(), presets.end(), names) == presets.end())
    throw UsageError("--names takes generic, labels or mixamo, not '" + names + "'");
  return names;
}

RigTemplate take_rig_template(ArgumentCursor& cursor) {
  const std::string& name = cursor.value_of("--template");
  const std::optional<RigTemplate> id = parse_rig_template(name);
  if (!id)
    throw UsageError("--template takes mixamo, unreal, unity, vrm or rigify, not '" + name + "'");
  return *id;
}

void refuse_template_with_names(const std::optional<RigTemplate>& rig_template, bool names_given) {
  if (rig_template && names_given)
    throw UsageError(
        "--template gives the template's names itself; --names is for renaming alone: choose one");
}

ConformedSkeleton conform_for_command(const Skeleton& skeleton, const JointLabels& labels,
                                      RigTemplate rig_template,
                                      const std::filesystem::path& mesh_file) {
  try {
    return conform_to_template(skeleton, labels, rig_template);
  } catch (const TemplateError& error) {
    throw bad_input(mesh_file.string() + ": --template " + rig_template_name(rig_template) + ": " +
                    error.what());
  }
}

SkinWeights weights_for_conformed(const RawMesh& mesh, const ConformedSkeleton& conformed,
                                  const SkinWeights& weights,
                                  const std::filesystem::path& mesh_file, std::ostream& err) {
  try {
    const RigParams rig;
    const BodySolid body = voxelize_for_rig(mesh, rig);
    if (body.solid.inside_count > 0)
      return bind_skin(mesh, body, body.solid, conformed.skeleton, rig.weights);
  } catch (const RigError&) {
  }
  err << "warning: " << mesh_file.string()
      << ": the mesh encloses no volume to compute the conformed rig's weights through; the "
         "rig's own weights are carried over\n";
  return carry_skin_weights(weights, conformed);
}

double conform_rig_result(const RawMesh& mesh, RigParams params, bool weights,
                          RigTemplate rig_template, const std::filesystem::path& mesh_file,
                          RigResult& result, JointLabels& labels) {
  const Stopwatch conforming;
  ConformedSkeleton conformed =
      conform_for_command(result.skeleton, labels, rig_template, mesh_file);
  result.skeleton = std::move(conformed.skeleton);
  labels = std::move(conformed.labels);
  const double ms = conforming.elapsed_ms();
  if (weights) {
    params.skin_weights = true;
    const Stopwatch binding;
    bind_rig_weights(mesh, params, result);
    result.stage_ms[std::size_t(RigStage::kWeights)] += binding.elapsed_ms();
    result.total_ms += binding.elapsed_ms();
  }
  result.total_ms += ms;
  return ms;
}

FingerMode take_finger_mode(ArgumentCursor& cursor) {
  const std::string& name = cursor.value_of("--fingers");
  const std::optional<FingerMode> mode = parse_finger_mode(name);
  if (!mode) throw UsageError("--fingers takes auto or off, not '" + name + "'");
  return *mode;
}

SkinningMethod take_skinning_method(ArgumentCursor& cursor) {
  const std::string& name = cursor.value_of("--method");
  for (SkinningMethod method : {SkinningMethod::kLinear, SkinningMethod::kDualQuaternion})
    if (name == skinning_method_name(method)) return method;
  throw UsageError("--method takes lbs or dqs, not '" + name + "'");
}

OrbitCamera::View take_view(ArgumentCursor& cursor) {
  const std::string& name = cursor.value_of("--view");
  const std::optional<OrbitCamera::View> view = parse_view(name);
  if (!view) throw UsageError("--view takes front, right or top, not '" + name + "'");
  return *view;
}

unsigned take_threads(ArgumentCursor& cursor) {
  return unsigned(parse_count(cursor.value_of("--threads"), "--threads"));
}

void refuse_overwrite(const std::filesystem::path& input, const std::filesystem::path& output,
                      const char* message) {
  std::error_code same_error;
  if (std::filesystem::equivalent(input, output, same_error)) throw UsageError(message);
}

ImportedScene read_command_scene(const std::filesystem::path& file, std::ostream& err) {
  MeshWarnings warnings;
  ImportedScene scene = read_mesh_file(file, warnings);
  for (const auto& warning : warnings) err << "warning: " << warning << '\n';
  return scene;
}

RigFiles read_rig_files(const std::filesystem::path& skel, const std::filesystem::path& weights,
                        const std::filesystem::path& mesh_file, std::size_t mesh_vertices) {
  RigFiles rig;
  rig.skeleton = read_skeleton(skel, &rig.labels);
  rig.weights = read_skin_weights(weights, rig.skeleton);
  if (const std::string problem = check_skin_weights(rig.weights, rig.skeleton, mesh_vertices);
      !problem.empty()) {
    std::string what = weights.string();
    what.append(" does not fit ").append(mesh_file.string()).append(": ").append(problem);
    throw bad_input(what);
  }
  return rig;
}

RigFilePaths write_rig_files(const std::filesystem::path& dir, const std::string& stem,
                             const Skeleton& skeleton, const SkinWeights& weights,
                             const JointLabels* labels) {
  const RigFilePaths paths{dir / (stem + ".skel"), dir / (stem + ".weights")};
  writing([&] {
    std::filesystem::create_directories(dir);
    write_skeleton(paths.skeleton, skeleton, labels);
    if (!weights.vertices.empty()) write_skin_weights(paths.weights, weights, skeleton);
  });
  return paths;
}

std::vector<std::pair<std::string, std::string>> rename_joints(Skeleton& skeleton,
                                                               const JointLabels& labels,
                                                               const std::string& preset) {
  const std::vector<std::string> renamed = preset_joint_names(skeleton, labels, preset);
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t j = 0; j < renamed.size(); ++j) {
    pairs.push_back({skeleton.joints[j].name, renamed[j]});
    skeleton.joints[j].name = renamed[j];
  }
  return pairs;
}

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

Pose clip_pose(const Clip& clip, const std::filesystem::path& clip_file, const Skeleton& skeleton,
               const std::filesystem::path& skel_file, double frame, std::ostream& err) {
  Pose pose = Pose::rest(skeleton);
  evaluate_pose(bind_clip_warning(clip, clip_file, skeleton, skel_file, err), frame, pose);
  return pose;
}

}  // namespace a3d::cli
