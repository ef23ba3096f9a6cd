// Motion capture onto an automatic skeleton: which capture joint drives which of ours, and
// the clip that makes ours move as the capture does.
//
// Both skeletons are labelled (skeleton/joint_labels.h): ours from its shape, the capture's
// from its joint names where they follow the usual conventions (Hips, LeftUpLeg, LeftForeArm,
// mixamorig:Spine, Bip01 L Thigh, ...) and from the shape of its own rest pose otherwise. Each
// of our joints is then tied to a point of the capture: a limb's top, elbow or knee, wrist or
// ankle and tip to the capture's, the pelvis, chest, neck and head top likewise, and the
// joints between at the same fraction of the way along the capture's bones (so skeletons with
// other joint counts still match). Joints with nothing to follow (ears, a trunk, props) move
// rigidly with their parents.
//
// Per frame the capture's joints are posed (bvh.h), carried into our frame (its Y up onto our
// up axis, its facing onto ours, scaled by the ratio of leg lengths, its first frame's pelvis
// onto our rest pelvis), and each of our joints is turned so that its bones point where the
// capture's do: the smallest turn for one child, the best fitting rotation (Kabsch) for
// several. Directions, not angles, are copied, so a T-pose capture drives an A-pose mesh. The
// root travels as the capture's pelvis does, scaled the same way. The clip has one key per
// capture frame (linear), frame 1 the capture's first, at the capture's rate.
#pragma once

#include "animation/bvh.h"
#include "animation/clip.h"
#include "engine/progress.h"
#include "skeleton/joint_labels.h"
#include "skeleton/skeleton.h"

#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

// One of our joints tied to the capture: at source_a, or `t` of the way from source_a to
// source_b (indices into the BvhMotion's joints).
struct RetargetAnchor {
  int target = -1;
  int source_a = -1;
  int source_b = -1;
  double t = 0.0;
};

// One labelled chain of our skeleton and the capture's chain that drives it. Chains are named
// by part and side: `spine` (pelvis, spine, chest), `head` (neck, head), `arm.left` (clavicle
// to hand), `leg.right` (a biped's thigh to toe; a quadruped's `leg.front.left` and
// `leg.hind.left`, a multileg's `leg.N.left`), `tail`, `finger.index.left`, `extra.JOINT`
// (the joint an extra chain hangs from).
struct ChainCoverage {
  std::string chain;
  std::vector<int> joints;  // ours, in skeleton order
  std::string source;       // the capture's chain most of its tied joints follow; "" for none
  // Whether nothing driving it is a failure: limbs, the spine and the head always; fingers,
  // tails and extras where the capture has such a chain.
  bool counted = false;
  bool undriven() const { return counted && source.empty(); }
};

struct RetargetMapping {
  std::vector<RetargetAnchor> anchors;  // one per tied joint of ours
  std::vector<int> unmapped;            // our joints nothing drives
  std::vector<std::string> notes;       // what could not be matched, in words
  std::vector<ChainCoverage> coverage;  // every labelled chain of ours, skeleton order
};

// The chain a joint belongs to by its labels (ChainCoverage's names); "" for an unknown joint.
std::string chain_name(const JointLabels& labels, std::size_t joint,
                       const std::vector<std::string>& joint_names);

// The labels of a capture's joints: from names where they say, else from the rest pose's shape.
JointLabels label_capture(const BvhMotion& motion);

// Our joints tied to the capture's. `overrides` (our joint name, capture joint name; "-" for
// none) replace what was found. What is found never ties a joint of ours to a capture joint of
// another kind of part (an arm to the spine, a leg to an arm). Throws a3d::Error (bad input) for
// an override naming a joint that does not exist.
RetargetMapping map_capture(const Skeleton& target, const JointLabels& target_labels,
                            const BvhMotion& motion, const JointLabels& source_labels,
                            const std::vector<std::pair<std::string, std::string>>& overrides = {});

struct RetargetReport {
  double scale = 1.0;  // ours per capture unit (leg lengths)
  // Between our posed bones and the capture's, over all frames, over every bone of our counted
  // chains (ChainCoverage::counted): a bone nothing drives counts as 90 degrees in the mean.
  double mean_bone_angle_deg = 0;
  double max_bone_angle_deg = 0;  // over the bones driven
  int undriven_bones = 0;         // of those counted
  int planted_frames = 0;         // foot-frames the capture holds a foot still on the ground
  double mean_foot_slide = 0.0;   // our foot's travel over those, per frame, in mesh units
  double max_foot_slide = 0.0;
};

struct RetargetJob {
  const Skeleton* target = nullptr;
  const JointLabels* target_labels = nullptr;
  glm::dvec3 up{0.0, 1.0, 0.0};  // our mesh's up
  const BvhMotion* motion = nullptr;
  const RetargetMapping* mapping = nullptr;

  std::string Validate() const;  // empty when it can run
  // Throws a3d::Error (bad input) when Validate() fails, and Cancelled.
  Clip Run(const Progress& progress = {}, RetargetReport* report = nullptr) const;
};

// The capture's joints at `frame` (from 0) where Run puts them in our mesh's coordinates: to
// draw the capture beside the figure it drives. Throws a3d::Error (bad input) as Run does.
std::vector<glm::dvec3> capture_in_mesh(const RetargetJob& job, int frame);

}  // namespace a3d
