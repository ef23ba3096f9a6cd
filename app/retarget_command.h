// Motion capture onto a rig, as `animate3d retarget` and File > Import Motion run it: the
// capture read, both skeletons labelled, the mapping found (with the user's overrides), the
// clip made and measured (animation/retarget.h). Plain data in and out.
#pragma once

#include "animation/bvh.h"
#include "animation/clip.h"
#include "animation/retarget.h"
#include "engine/up_axis.h"
#include "skeleton/joint_labels.h"
#include "skeleton/skeleton.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

// A user's mapping overrides: one `OUR_JOINT CAPTURE_JOINT` a line (`-` for "drive nothing"),
// `#` comments. Throws TextFileError naming the file and line.
std::vector<std::pair<std::string, std::string>> read_retarget_map(
    const std::filesystem::path& file);

// The up axis a bare skeleton stands on: the one under which its joints make the surer body
// plan (choose_up_axis_by_labels), Y unless Z is clearly surer.
UpAxis guess_skeleton_up_axis(const Skeleton& skeleton);

struct MotionRetarget {
  JointLabels target_labels, source_labels;
  RetargetMapping mapping;
  Clip clip;
  RetargetReport report;
  double map_ms = 0.0, retarget_ms = 0.0;
};

// Throws std::invalid_argument when nothing can be matched or an override names no joint.
MotionRetarget retarget_motion(const BvhMotion& motion, const Skeleton& skeleton, UpAxis up,
                               const std::vector<std::pair<std::string, std::string>>& overrides,
                               bool flip_sides = false);

// `mapping` [{target, source, toward, t}], `unmapped` (our joints), `unused` (the capture's),
// `notes`, `frames`, `frame_rate`, `scale`, `mean_bone_angle_deg`, `max_bone_angle_deg`,
// `foot_sliding` {planted_frames, mean, max, mean_of_leg}, `plan` {target, source}.
nlohmann::ordered_json retarget_json(const MotionRetarget& result, const Skeleton& skeleton,
                                     const BvhMotion& motion);

}  // namespace a3d
