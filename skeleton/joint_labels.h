// What each joint of an extracted skeleton is, from the shape alone: pelvis, spine, chest,
// neck, head, upper arm, forearm, hand, thigh, shin, foot, tail (front legs of four-legged
// shapes as front_thigh, front_shin, front_foot), or unknown, and which side of the body it is
// on. Plain data in (the skeleton and the up direction), plain data out; no names are read,
// since ours (`limb6_2`) say nothing.
//
// The rule (docs/algorithm.md, "Joint labels"):
// 1. Feet: end joints within 12% of the skeleton's height from its lowest joint, grouped when
//    their common ancestor is low too (toes of one foot). Each group climbs to its leg's top:
//    the joint below the first junction that holds anything else. Two legs make a biped, four
//    a quadruped, three a quadruped whose skeleton lost a leg; anything else is unknown.
// 2. Biped: the pelvis is where the legs meet. The arms are the pair of other limbs, attached
//    above the pelvis, of like length, whose tips lie farthest apart across the hips' axis; the
//    chest is where they attach; the head is the subtree above the chest that reaches highest,
//    the tail a limb attached at or below the pelvis, not touching the ground.
// 3. Quadruped: the legs pair up by their nearest common ancestors; the pair whose end of the
//    body carries more of the rest (head, neck, trunk, ears) is the front.
// 4. Within an arm or leg each joint is labelled by where the bone it starts lies: along an arm
//    as a fraction of its length from its top (upper arm below 0.42, forearm to 0.78, hand
//    after); down a leg as a fraction of the drop from the joint it hangs from to its lowest
//    (thigh above 0.45, shin to 0.88, foot below).
// 5. Facing: the toes' direction (the feet's last bones), else the head's lean, else the tail's
//    (backwards), else the file convention (+Z for Y-up, -Y for Z-up); left = up x forward.
//    `flip_sides` swaps left and right where the estimate is wrong.
#pragma once

#include "skeleton/skeleton.h"

#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

enum class JointLabel {
  kUnknown,
  kPelvis,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kUpperArm,
  kForearm,
  kHand,
  kThigh,
  kShin,
  kFoot,
  kTail,
  kFrontThigh,
  kFrontShin,
  kFrontFoot,
  kClavicle,  // the shoulder bone between the chest and an upper arm
  kToe,       // past the ball of a foot
  kExtra,     // a chain that is no limb: a cape, a kilt, hair, a plume, a prop's bones
  kThumb,
  kIndex,
  kMiddle,
  kRing,
  kPinky,
};
enum class BodySide { kCenter, kLeft, kRight };
// kMultileg: more legs than four (spiders, insects), numbered front to back in JointLabels::legs.
enum class BodyPlan { kOther, kBiped, kQuadruped, kMultileg };

const char* joint_label_name(JointLabel label);  // "pelvis", "upper_arm", "front_thigh", ...
const char* body_side_name(BodySide side);       // "center", "left", "right"
const char* body_plan_name(BodyPlan plan);       // "other", "biped", "quadruped", "multileg"
// The inverses, for files that store labels (.skel version 2); nullopt for an unknown word.
std::optional<JointLabel> parse_joint_label(const std::string& name);
std::optional<BodySide> parse_body_side(const std::string& name);
std::optional<BodyPlan> parse_body_plan(const std::string& name);
bool is_finger_label(JointLabel label);  // thumb, index, middle, ring, pinky

struct JointLabelParams {
  glm::dvec3 up{0.0, 1.0, 0.0};  // the mesh's up direction (unit)
  bool flip_sides = false;       // the user's correction of the facing estimate
};

struct JointLabels {
  BodyPlan plan = BodyPlan::kOther;
  double confidence = 0.0;         // in [0,1]: how well the skeleton fits the plan
  std::vector<JointLabel> labels;  // per joint
  std::vector<BodySide> sides;     // per joint
  std::vector<int> segments;       // per joint: a finger joint's 1 (knuckle) to 3, else 0
  std::vector<char> tips;          // per joint: 1 for a fingertip end joint
  std::vector<int> legs;      // per joint: a multileg leg's number from the front (1..), else 0
  std::vector<int> extra_of;  // per joint: for an `extra` chain, the joint it hangs from, else -1
  glm::dvec3 forward{0.0}, left{0.0};
  std::string facing_from;  // "toes", "head", "tail", "convention"
  std::string reason;       // how the plan was found, in words

  // Every per-joint vector sized for `joint_count` joints, each joint unknown and centred.
  void reset(std::size_t joint_count);
};

JointLabels label_joints(const Skeleton& skeleton, const JointLabelParams& params);

// Joint names by preset: "generic" keeps ours (root, limb6_2), "labels" names each joint by its
// label and side (left_thigh, left_shin, left_shin_2, spine, spine_2), "mixamo" gives the main
// joint of each bone Mixamo's humanoid name (mixamorig:Hips, mixamorig:LeftUpLeg,
// mixamorig:LeftLeg, ...) and the rest their label names. Names stay unique and valid
// (is_valid_joint_name). Throws std::invalid_argument for an unknown preset.
std::vector<std::string> preset_joint_names(const Skeleton& skeleton, const JointLabels& labels,
                                            const std::string& preset);
const std::vector<std::string>& joint_name_presets();  // generic, labels, mixamo

}  // namespace a3d
