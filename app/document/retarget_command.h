// Motion capture onto a rig, as `animate3d retarget` and File > Import Motion run it: the
// capture read, both skeletons labelled, the mapping found (with the user's overrides), the
// clip made and measured (animation/retarget.h). Plain data in and out.
#pragma once

#include "animation/bvh.h"
#include "animation/clip.h"
#include "animation/retarget.h"
#include "engine/error.h"
#include "engine/scene_import.h"
#include "engine/up_axis.h"
#include "skeleton/joint_labels.h"
#include "skeleton/skeleton.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

// A user's mapping overrides: one `OUR_JOINT CAPTURE_JOINT` a line (`-` for "drive nothing"),
// `#` comments. Throws TextFileError naming the file and line.
std::vector<std::pair<std::string, std::string>> read_retarget_map(
    const std::filesystem::path& file);

// One animation of a scene file as a capture: the same joints and parents, each joint's
// OFFSET its rest position (the node hierarchy's pose) less its parent's, and per frame the
// rotation that takes its rest frame to its posed one, so that bvh_joint_positions puts every
// joint where the file's animation does (scale included). The root, and any joint the
// animation moves other than by turning its parent, has position channels. A file that stands
// on Z (its format or settings say so) is turned to stand on Y, as captures do. Joints without
// a name are called `joint<N>`. Throws a3d::Error (bad input) for an animation that is not
// there.
BvhMotion motion_from_scene(const SceneMotion& scene, std::size_t animation);

// `clip` among the scene's animations: the one of that exact name, else a 0-based index into
// them. Throws MeshReadError naming `file` where there is no animation or no such clip, listing
// the clips.
std::size_t pick_scene_clip(const SceneMotion& scene, const std::string& clip,
                            const std::filesystem::path& file);

// The scene's joints at their rest pose (global positions, as ImportedScene's skeleton).
FileSkeleton scene_motion_skeleton(const SceneMotion& scene);

// What motion a file holds, for `info` and the window: `name` (may be empty), `frames` at
// `rate`, `joints` animated.
nlohmann::ordered_json scene_animations_json(const SceneMotion& scene);

// A motion source: a BVH file, or a scene file (glTF, FBX, COLLADA, .x, .smd, .ms3d) with a
// skeleton and an animation, `clip` picking one (pick_scene_clip; the first when not given).
struct MotionSource {
  BvhMotion motion;
  std::string clip_name;  // the scene clip's; empty for a BVH
  int clip_index = -1;    // -1 for a BVH
  int clip_count = 0;     // the scene's animations
};
// Throws BvhError or MeshReadError naming the file; `clip` given for a BVH (which holds one
// motion) is a MeshReadError too.
MotionSource read_motion_source(const std::filesystem::path& file,
                                const std::optional<std::string>& clip, MeshWarnings& warnings);
bool is_motion_file(const std::filesystem::path& file);  // .bvh or a scene file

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

// The motion's body plan is not the skeleton's (a biped capture onto a quadruped); what()
// names both.
class RetargetPlanMismatch : public Error {
 public:
  explicit RetargetPlanMismatch(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// Throws a3d::Error (bad input) when nothing can be matched or an override names no joint,
// and RetargetPlanMismatch where the plans differ, unless `force`.
MotionRetarget retarget_motion(const BvhMotion& motion, const Skeleton& skeleton, UpAxis up,
                               const std::vector<std::pair<std::string, std::string>>& overrides,
                               bool flip_sides = false, bool force = false);

// The target's chains nothing drives (ChainCoverage::undriven), in words for a warning each:
// "arm.left of the skeleton: nothing in the motion drives it".
std::vector<std::string> undriven_warnings(const MotionRetarget& result);

// `mapping` [{target, source, toward, t}], `unmapped` (our joints), `unused` (the capture's),
// `coverage` [{chain, joints, source}] (source null where nothing drives the chain),
// `undriven` (chain names), `notes`, `frames`, `frame_rate`, `scale`, `mean_bone_angle_deg`,
// `max_bone_angle_deg`, `foot_sliding` {planted_frames, mean, max, mean_of_leg},
// `plan` {target, source}.
nlohmann::ordered_json retarget_json(const MotionRetarget& result, const Skeleton& skeleton,
                                     const BvhMotion& motion);

}  // namespace a3d
