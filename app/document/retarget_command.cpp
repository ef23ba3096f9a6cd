#include "app/document/retarget_command.h"

#include "engine/error.h"

#include "engine/file_io.h"
#include "engine/lowercase.h"
#include "engine/stopwatch.h"
#include "engine/text_file.h"
#include "skeleton/fingers.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <sstream>

namespace a3d {
namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

glm::dmat4 compose(const SceneJointPose& pose) {
  return scene_joint_matrix(pose);
}

// The rotation of a transform with its scale (and a mirror) taken out.
glm::dquat rotation_of(const glm::dmat4& m) {
  return scene_joint_pose(m).rotation;
}

// Angles in degrees (Z, X, Y) with R = Rz * Rx * Ry, as BVH's Zrotation Xrotation Yrotation.
glm::dvec3 zxy_degrees(const glm::dquat& q) {
  const glm::dmat3 m = glm::mat3_cast(q);  // m[column][row]
  const double x = std::asin(std::clamp(m[1][2], -1.0, 1.0));
  double z = 0.0, y = 0.0;
  if (std::abs(m[1][2]) < 1.0 - 1e-12) {
    z = std::atan2(-m[1][0], m[1][1]);
    y = std::atan2(-m[0][2], m[2][2]);
  } else {  // gimbal lock: Z and Y turn about one axis; put it all on Z
    z = std::atan2(m[0][1], m[0][0]);
  }
  return glm::dvec3(z, x, y) * kDegrees;
}

std::string joint_name(const std::string& name, std::size_t index) {
  std::string clean;
  for (const char c : name) clean += (c == '\n' || c == '\r') ? ' ' : c;
  while (!clean.empty() && std::isspace(static_cast<unsigned char>(clean.back()))) clean.pop_back();
  std::size_t start = 0;
  while (start < clean.size() && std::isspace(static_cast<unsigned char>(clean[start]))) ++start;
  clean.erase(0, start);
  return clean.empty() ? "joint" + std::to_string(index) : clean;
}

std::string clip_list(const SceneMotion& scene) {
  std::string list;
  for (std::size_t a = 0; a < scene.animations.size(); ++a) {
    if (a > 0) list += ", ";
    list += std::to_string(a) + " '" + scene.animations[a].name + "'";
  }
  return list;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> read_retarget_map(
    const std::filesystem::path& file) {
  std::string text;
  try {
    text = read_file(file);
  } catch (const FileError& error) {
    throw TextFileError(file, 0, error.problem());
  }
  std::vector<std::pair<std::string, std::string>> overrides;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string ours, theirs, extra;
    if (!(words >> ours)) continue;
    if (!(words >> theirs))
      throw TextFileError(file, number, "'" + ours + "' needs the capture joint it follows (or -)");
    if (words >> extra)
      throw TextFileError(
          file, number, "a line is OUR_JOINT CAPTURE_JOINT; '" + extra + "' is one word too many");
    overrides.push_back({ours, theirs});
  }
  return overrides;
}

BvhMotion motion_from_scene(const SceneMotion& scene, std::size_t animation) {
  const SceneAnimation& clip = scene.animations.at(animation);
  const std::size_t n = scene.names.size();
  if (n == 0) throw Error(ErrorKind::kBadInput, "the scene has no skeleton");
  // Standing on Z: turned -90 degrees about X, so that Z goes to Y (captures stand on Y).
  const glm::dmat4 upright = scene.file_up_axis && scene.file_up_axis->axis == UpAxis::kZ
                                 ? glm::dmat4(glm::mat4_cast(glm::angleAxis(
                                       -0.5 * 3.14159265358979323846, glm::dvec3(1.0, 0.0, 0.0))))
                                 : glm::dmat4(1.0);
  auto globals = [&](const SceneJointPose* local) {
    std::vector<glm::dmat4> global(n);
    for (std::size_t j = 0; j < n; ++j) {
      const int parent = scene.parents[j];
      global[j] = (parent < 0 ? upright : global[std::size_t(parent)]) * compose(local[j]);
    }
    return global;
  };
  const std::vector<glm::dmat4> rest = globals(scene.rest.data());
  std::vector<glm::dquat> rest_turn(n);
  for (std::size_t j = 0; j < n; ++j) rest_turn[j] = rotation_of(rest[j]);
  auto position = [](const glm::dmat4& m) { return glm::dvec3(m[3]); };

  BvhMotion motion;
  motion.frame_time = 1.0 / clip.rate;
  motion.frame_count = clip.frames;
  double size = 0.0;  // for "does not move": the rest pose's extent
  for (std::size_t j = 0; j < n; ++j) {
    BvhJoint joint;
    joint.name = joint_name(scene.names[j], j);
    joint.parent = scene.parents[j];
    joint.offset = position(rest[j]) -
                   (joint.parent >= 0 ? position(rest[std::size_t(joint.parent)]) : glm::dvec3(0));
    size = std::max(size, glm::length(position(rest[j]) - position(rest[0])));
    motion.joints.push_back(joint);
  }
  // Per frame: each joint's turn from its rest, and where it stands.
  std::vector<std::vector<glm::dquat>> turn(std::size_t(clip.frames), std::vector<glm::dquat>(n));
  std::vector<std::vector<glm::dvec3>> at(std::size_t(clip.frames), std::vector<glm::dvec3>(n));
  std::vector<char> moves(n, 0);
  moves[0] = 1;
  const double still = 1e-7 * std::max(size, 1e-12);
  for (int f = 0; f < clip.frames; ++f) {
    const std::vector<glm::dmat4> global = globals(clip.local.data() + std::size_t(f) * n);
    for (std::size_t j = 0; j < n; ++j) {
      turn[std::size_t(f)][j] = glm::normalize(rotation_of(global[j]) * glm::inverse(rest_turn[j]));
      at[std::size_t(f)][j] = position(global[j]);
      const int parent = scene.parents[j];
      if (parent < 0 || moves[j]) continue;
      const glm::dvec3 carried =
          at[std::size_t(f)][std::size_t(parent)] +
          turn[std::size_t(f)][std::size_t(parent)] * motion.joints[j].offset;
      if (glm::length(carried - at[std::size_t(f)][j]) > still) moves[j] = 1;
    }
  }
  int channels = 0;
  for (std::size_t j = 0; j < n; ++j) {
    BvhJoint& joint = motion.joints[j];
    joint.first_channel = channels;
    if (moves[j])
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    for (const BvhChannel c :
         {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation})
      joint.channels.push_back(c);
    channels += int(joint.channels.size());
  }
  motion.values.reserve(std::size_t(clip.frames) * std::size_t(channels));
  for (int f = 0; f < clip.frames; ++f) {
    const std::vector<glm::dquat>& q = turn[std::size_t(f)];
    const std::vector<glm::dvec3>& p = at[std::size_t(f)];
    for (std::size_t j = 0; j < n; ++j) {
      const int parent = scene.parents[j];
      const glm::dquat above = parent >= 0 ? q[std::size_t(parent)] : glm::dquat(1, 0, 0, 0);
      if (moves[j]) {
        const glm::dvec3 local =
            parent >= 0 ? glm::inverse(above) * (p[j] - p[std::size_t(parent)]) : p[j];
        motion.values.insert(motion.values.end(), {local.x, local.y, local.z});
      }
      const glm::dvec3 angles = zxy_degrees(glm::normalize(glm::inverse(above) * q[j]));
      motion.values.insert(motion.values.end(), {angles.x, angles.y, angles.z});
    }
  }
  return motion;
}

std::size_t pick_scene_clip(const SceneMotion& scene, const std::string& clip,
                            const std::filesystem::path& file) {
  if (scene.names.empty())
    throw MeshReadError(file, 0, "no skeleton: the file has no bones and no animated nodes");
  if (scene.animations.empty())
    throw MeshReadError(file, 0,
                        "no animation: the file has a skeleton of " +
                            std::to_string(scene.names.size()) + " joints and no clip to retarget");
  for (std::size_t a = 0; a < scene.animations.size(); ++a)
    if (scene.animations[a].name == clip) return a;
  const bool digits =
      !clip.empty() && clip.size() < 10 &&
      std::all_of(clip.begin(), clip.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
  if (digits && std::stoul(clip) < scene.animations.size()) return std::stoul(clip);
  throw MeshReadError(file, 0,
                      "no clip '" + clip + "': the file's clips are " + clip_list(scene) +
                          " (--clip takes a name or a 0-based index)");
}

FileSkeleton scene_motion_skeleton(const SceneMotion& scene) {
  FileSkeleton skeleton;
  std::vector<glm::dmat4> global(scene.names.size());
  for (std::size_t j = 0; j < scene.names.size(); ++j) {
    const int parent = scene.parents[j];
    global[j] =
        (parent < 0 ? glm::dmat4(1.0) : global[std::size_t(parent)]) * compose(scene.rest[j]);
    skeleton.names.push_back(scene.names[j]);
    skeleton.parents.push_back(parent);
    skeleton.positions.push_back(glm::dvec3(global[j][3]));
  }
  return skeleton;
}

nlohmann::ordered_json scene_animations_json(const SceneMotion& scene) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const SceneAnimation& a : scene.animations)
    list.push_back(
        {{"name", a.name}, {"frames", a.frames}, {"rate", a.rate}, {"joints", a.joints}});
  return list;
}

bool is_motion_file(const std::filesystem::path& file) {
  return lowercase_extension(file) == ".bvh" || is_scene_file(file);
}

MotionSource read_motion_source(const std::filesystem::path& file,
                                const std::optional<std::string>& clip, MeshWarnings& warnings) {
  MotionSource source;
  if (!is_scene_file(file)) {
    if (clip)
      throw MeshReadError(file, 0, "--clip picks a clip of a scene file; a BVH holds one motion");
    source.motion = read_bvh(file);
    return source;
  }
  const SceneMotion scene = read_scene_motion(file, warnings);
  const std::size_t index = pick_scene_clip(scene, clip.value_or("0"), file);
  const SceneAnimation& picked = scene.animations[index];
  if (picked.joints == 0)
    throw MeshReadError(file, 0,
                        "clip " + std::to_string(index) + " '" + picked.name +
                            "' moves no joint of the skeleton; the file's clips are " +
                            clip_list(scene));
  source.motion = motion_from_scene(scene, index);
  source.clip_name = picked.name;
  source.clip_index = int(index);
  source.clip_count = int(scene.animations.size());
  return source;
}

UpAxis guess_skeleton_up_axis(const Skeleton& skeleton) {
  return choose_up_axis_by_labels(skeleton, {UpAxis::kY, "shape", "a bare skeleton"}).axis;
}

MotionRetarget retarget_motion(const BvhMotion& motion, const Skeleton& skeleton, UpAxis up,
                               const std::vector<std::pair<std::string, std::string>>& overrides,
                               bool flip_sides, bool force) {
  MotionRetarget result;
  Stopwatch stage;
  result.target_labels = label_joints(skeleton, {up_vector(up), flip_sides});
  label_fingers(skeleton, result.target_labels);
  result.source_labels = label_capture(motion);
  if (!force && result.source_labels.plan != result.target_labels.plan)
    throw RetargetPlanMismatch(std::string("the motion is a ") +
                               body_plan_name(result.source_labels.plan) + " and the skeleton a " +
                               body_plan_name(result.target_labels.plan) +
                               ": their body plans differ (--force retargets anyway)");
  result.mapping =
      map_capture(skeleton, result.target_labels, motion, result.source_labels, overrides);
  result.map_ms = stage.lap_ms();
  const RetargetJob job{&skeleton, &result.target_labels, up_vector(up), &motion, &result.mapping};
  if (const std::string problem = job.Validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, problem);
  result.clip = job.Run({}, &result.report);
  result.retarget_ms = stage.lap_ms();
  return result;
}

std::vector<std::string> undriven_warnings(const MotionRetarget& result) {
  std::vector<std::string> warnings;
  for (const ChainCoverage& chain : result.mapping.coverage)
    if (chain.undriven())
      warnings.push_back(chain.chain + " of the skeleton (" + std::to_string(chain.joints.size()) +
                         (chain.joints.size() == 1 ? " joint" : " joints") +
                         "): nothing in the motion drives it");
  return warnings;
}

nlohmann::ordered_json retarget_json(const MotionRetarget& result, const Skeleton& skeleton,
                                     const BvhMotion& motion) {
  nlohmann::ordered_json mapping = nlohmann::ordered_json::array();
  std::vector<char> used(motion.joints.size(), 0);
  for (const RetargetAnchor& a : result.mapping.anchors) {
    nlohmann::ordered_json entry = {{"target", skeleton.joints[std::size_t(a.target)].name},
                                    {"source", motion.joints[std::size_t(a.source_a)].name}};
    used[std::size_t(a.source_a)] = 1;
    if (a.source_b >= 0) {
      entry["toward"] = motion.joints[std::size_t(a.source_b)].name;
      entry["t"] = a.t;
      used[std::size_t(a.source_b)] = 1;
    }
    mapping.push_back(entry);
  }
  nlohmann::ordered_json unmapped = nlohmann::ordered_json::array();
  for (const int j : result.mapping.unmapped)
    unmapped.push_back(skeleton.joints[std::size_t(j)].name);
  nlohmann::ordered_json unused = nlohmann::ordered_json::array();
  for (std::size_t j = 0; j < motion.joints.size(); ++j)
    if (!used[j] && !motion.joints[j].end_site) unused.push_back(motion.joints[j].name);
  const RetargetReport& r = result.report;
  double leg = 0.0;  // our pelvis above our lowest joint, for the slide as a share of it
  {
    double low = 1e300, pelvis = 0.0;
    const glm::dvec3 up =
        glm::length(result.target_labels.left) > 0.5
            ? glm::normalize(glm::cross(result.target_labels.forward, result.target_labels.left))
            : glm::dvec3(0, 1, 0);
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
      low = std::min(low, glm::dot(skeleton.joints[j].position, up));
      if (result.target_labels.labels[j] == JointLabel::kPelvis)
        pelvis = glm::dot(skeleton.joints[j].position, up);
    }
    leg = pelvis - low;
  }
  nlohmann::ordered_json coverage = nlohmann::ordered_json::array();
  nlohmann::ordered_json undriven = nlohmann::ordered_json::array();
  for (const ChainCoverage& chain : result.mapping.coverage) {
    coverage.push_back({{"chain", chain.chain},
                        {"joints", chain.joints.size()},
                        {"source", chain.source.empty() ? nlohmann::ordered_json(nullptr)
                                                        : nlohmann::ordered_json(chain.source)}});
    if (chain.undriven()) undriven.push_back(chain.chain);
  }
  return {
      {"mapping", mapping},
      {"unmapped", unmapped},
      {"unused", unused},
      {"coverage", coverage},
      {"undriven", undriven},
      {"notes", result.mapping.notes},
      {"plan",
       {{"target", body_plan_name(result.target_labels.plan)},
        {"source", body_plan_name(result.source_labels.plan)}}},
      {"frames", result.clip.frame_count()},
      {"frame_rate", result.clip.frame_rate},
      {"scale", r.scale},
      {"mean_bone_angle_deg", r.mean_bone_angle_deg},
      {"max_bone_angle_deg", r.max_bone_angle_deg},
      {"undriven_bones", r.undriven_bones},
      {"foot_sliding",
       {{"planted_frames", r.planted_frames},
        {"mean", r.mean_foot_slide},
        {"max", r.max_foot_slide},
        {"mean_of_leg", leg > 0.0 ? r.mean_foot_slide / leg : 0.0}}},
      {"timings_ms", {{"map", result.map_ms}, {"retarget", result.retarget_ms}}},
  };
}

}  // namespace a3d
