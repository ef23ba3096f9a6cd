#include "app/retarget_command.h"

#include "engine/file_io.h"
#include "engine/stopwatch.h"
#include "engine/text_file.h"
#include "skeleton/fingers.h"

#include <algorithm>
#include <sstream>

namespace a3d {
namespace {

int labelled_joints(const JointLabels& labels) {
  return int(std::count_if(labels.labels.begin(), labels.labels.end(),
                           [](JointLabel l) { return l != JointLabel::kUnknown; }));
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

UpAxis guess_skeleton_up_axis(const Skeleton& skeleton) {
  const JointLabels y = label_joints(skeleton, {up_vector(UpAxis::kY), false});
  const JointLabels z = label_joints(skeleton, {up_vector(UpAxis::kZ), false});
  auto score = [](const JointLabels& l) {
    return (l.plan == BodyPlan::kBiped       ? 2000
            : l.plan == BodyPlan::kQuadruped ? 1000
                                             : 0) +
           labelled_joints(l);
  };
  return score(z) > score(y) ? UpAxis::kZ : UpAxis::kY;
}

MotionRetarget retarget_motion(const BvhMotion& motion, const Skeleton& skeleton, UpAxis up,
                               const std::vector<std::pair<std::string, std::string>>& overrides,
                               bool flip_sides) {
  MotionRetarget result;
  Stopwatch stage;
  result.target_labels = label_joints(skeleton, {up_vector(up), flip_sides});
  label_fingers(skeleton, result.target_labels);
  result.source_labels = label_capture(motion);
  result.mapping =
      map_capture(skeleton, result.target_labels, motion, result.source_labels, overrides);
  result.map_ms = stage.lap_ms();
  const RetargetJob job{&skeleton, &result.target_labels, up_vector(up), &motion, &result.mapping};
  if (const std::string problem = job.Validate(); !problem.empty())
    throw std::invalid_argument(problem);
  result.clip = job.Run({}, &result.report);
  result.retarget_ms = stage.lap_ms();
  return result;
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
  return {
      {"mapping", mapping},
      {"unmapped", unmapped},
      {"unused", unused},
      {"notes", result.mapping.notes},
      {"plan",
       {{"target", body_plan_name(result.target_labels.plan)},
        {"source", body_plan_name(result.source_labels.plan)}}},
      {"frames", result.clip.frame_count()},
      {"frame_rate", result.clip.frame_rate},
      {"scale", r.scale},
      {"mean_bone_angle_deg", r.mean_bone_angle_deg},
      {"max_bone_angle_deg", r.max_bone_angle_deg},
      {"foot_sliding",
       {{"planted_frames", r.planted_frames},
        {"mean", r.mean_foot_slide},
        {"max", r.max_foot_slide},
        {"mean_of_leg", leg > 0.0 ? r.mean_foot_slide / leg : 0.0}}},
      {"timings_ms", {{"map", result.map_ms}, {"retarget", result.retarget_ms}}},
  };
}

}  // namespace a3d
