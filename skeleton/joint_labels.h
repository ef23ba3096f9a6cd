// What each joint of an extracted skeleton is, from the shape alone: pelvis, spine, chest,
// neck, head, upper arm, forearm, hand, thigh, shin, foot, toe, tail (front legs of
// four-legged shapes as front_thigh, front_shin, front_foot), the fingers, `extra` for chains
// that are no limb (a kilt, a cape, a plume, a prop's bones), or unknown; which side of the
// body each is on; and the body plan (biped, quadruped, multileg or other) with a confidence.
// Plain data in (the skeleton and the up direction), plain data out; no names are read, since
// ours (`limb6_2`) say nothing.
//
// The rule (docs/algorithm.md, "Joint labels"):
// 1. Feet: end joints within 12% of the skeleton's height from its lowest joint, grouped when
//    their common ancestor is low too (toes of one foot). Each group climbs to its leg's top:
//    the joint below the first junction that holds anything else. Two legs make a biped, four
//    a quadruped, three a quadruped whose skeleton lost a leg, two far apart along the body a
//    quadruped whose legs merged in pairs, five or more a multileg figure; anything else is
//    other.
// 2. Biped: the pelvis is where the legs meet; the torso runs up to the head's top (the highest
//    joint less its reach across the hips, so raised T-pose hands are not a head). The arms
//    are the pair of side branches above the pelvis, of like length, whose tips lie farthest
//    apart across the hips; the chest is where they attach. Low branches that reach out along
//    the midline are a tail; those that hang down or off to the sides (a kilt) are extra, as
//    are thin chains that reach out from the skull (a plume, a ponytail).
// 3. Quadruped: the legs pair up by their nearest common ancestors; the pair whose end of the
//    body carries more of the rest (head, neck, trunk, ears) is the front; its heaviest branch
//    is the head, the hind end's the tail, any other branch extra.
// 4. Multileg: each leg climbs on to the junction it leaves the body at; the body's axis is the
//    line the legs' tops mirror across; the front is the end with less body past the legs (an
//    abdomen is behind). Legs are numbered front to back on each side (JointLabels::legs).
// 5. Within an arm each joint is labelled by the part that holds the point a tenth of the arm
//    past it, the arm measured from where it leaves the chest's ball (elbow at 0.4, wrist at
//    0.75); down a leg by where the bone it starts lies, as a fraction of the drop from the
//    joint it hangs from to its lowest (thigh above 0.45, shin to 0.88, foot below), and foot
//    joints past the first are its toes. `clavicle` comes from names (a capture's, an artist's)
//    and from templates, which insert one; the shape alone never calls a joint a clavicle.
// 6. Facing: the toes' direction (the feet's last bones), else the head's lean, else the tail's
//    (backwards), else the file convention (+Z for Y-up, -Y for Z-up); left = up x forward.
//    `flip_sides` swaps left and right where the estimate is wrong.
#pragma once

#include "engine/up_axis.h"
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

// The up axis where the file does not state it (`guess.source` "shape"): of +Y and +Z, the one
// under which the skeleton makes the surer body plan (JointLabels::confidence), so that a
// quadruped longer than it is tall stands on its legs rather than on "the taller axis". The
// guess stays on a tie, and any other source (file, user, project) always stays; a changed
// axis has source "labels" and says why in `evidence`.
UpAxisChoice choose_up_axis_by_labels(const Skeleton& skeleton, const UpAxisChoice& guess);

// Joint names by preset: "generic" keeps ours (root, limb6_2), "labels" names each joint by its
// label and side (left_thigh, left_shin, left_shin_2, spine, spine_2), "mixamo" gives the main
// joint of each bone Mixamo's humanoid name (mixamorig:Hips, mixamorig:LeftUpLeg,
// mixamorig:LeftLeg, ...) and the rest their label names. Names stay unique and valid
// (is_valid_joint_name). Throws a3d::Error (usage) for an unknown preset.
std::vector<std::string> preset_joint_names(const Skeleton& skeleton, const JointLabels& labels,
                                            const std::string& preset);
const std::vector<std::string>& joint_name_presets();  // generic, labels, mixamo

}  // namespace a3d
