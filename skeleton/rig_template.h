// Engine templates: a labelled skeleton conformed to the humanoid skeleton an engine or tool
// expects (Mixamo, Unreal 5's Manny, Unity's Humanoid avatar, VRM 1.0, Blender's Rigify), so a
// clip or retargeter made for that template plays on it without a mapping.
//
// Each template is a table of bones (docs/formats.md, "Engine templates", is the normative
// copy; a test holds this code to it): name, parent, and what the bone stands for (the hips,
// the k-th of the spine's segments, a clavicle, a finger's segment...). Conforming gives:
// - exactly the table's bones and hierarchy: spine and neck segments placed along our spine,
//   clavicles and toes inserted where the labels have none, a ground `root` below the hips where
//   the template has one; finger bones only for the fingers the labels found (a hand without
//   fingers keeps one hand bone); tables' leaf bones (`_End`) where the template has them;
// - chains that are no limb (`extra`, `tail`, unknown side chains) kept as extra bones under
//   the template bone they hang from, named after it (`mixamorig:Hips_extra1_2`);
// - each bone's rest frame in the template's convention: Y along the bone (Mixamo, Unity, VRM,
//   Rigify, as glTF tools show bones) or X along it (Unreal); the hinge of every bone is the
//   same local axis on both sides (X for Y-along, Z for Unreal), and a positive turn about it
//   bends the limb the way a body flexes: elbows carry the hands forward, knees the feet
//   backward, spine, neck and hips lean forward, hands, feet, toes and fingers curl down. Left
//   and right frames are mirror images.
// Where the plan does not fit (a quadruped onto a humanoid template, a biped whose labels lack
// an arm), it throws TemplateError naming the plan and what is missing.
#pragma once

#include "engine/error.h"
#include "skeleton/joint_labels.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <optional>
#include <string>
#include <vector>

namespace a3d {

enum class RigTemplate { kMixamo, kUnreal, kUnity, kVrm, kRigify };

const char* rig_template_name(RigTemplate id);  // "mixamo", "unreal", "unity", "vrm", "rigify"
std::optional<RigTemplate> parse_rig_template(const std::string& name);
const std::vector<RigTemplate>& rig_templates();  // in that order

// What a template bone stands for. kSpine and kNeck count their segments from the hips up
// (`index` 1..), kFinger its segment (1 the knuckle .. 3, 4 the fingertip end).
enum class TemplateRole {
  kGround,
  kHips,
  kSpine,
  kNeck,
  kHead,
  kHeadEnd,
  kClavicle,
  kUpperArm,
  kForearm,
  kHand,
  kFinger,
  kThigh,
  kShin,
  kFoot,
  kToe,
  kToeEnd,
};

struct TemplateBone {
  std::string name;
  std::string parent;  // empty for the root
  TemplateRole role = TemplateRole::kHips;
  BodySide side = BodySide::kCenter;
  int index = 0;                             // spine / neck segment, finger segment
  JointLabel finger = JointLabel::kUnknown;  // for kFinger
};

enum class BoneAxis { kY, kX };  // the local axis along the bone

struct RigTemplateTable {
  RigTemplate id = RigTemplate::kMixamo;
  std::string title;  // "Mixamo humanoid (auto-rigger, Standard Skeleton, 65 bones)"
  BoneAxis along = BoneAxis::kY;
  std::vector<TemplateBone> bones;  // parents before children, fingers included
};

const RigTemplateTable& rig_template_table(RigTemplate id);

class TemplateError : public Error {
 public:
  explicit TemplateError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

struct ConformedSkeleton {
  Skeleton skeleton;   // the template's names and hierarchy, rest_rotations set
  JointLabels labels;  // of the conformed joints (plan, facing kept from the input's)
  // Per conformed joint, the input joint it stands at, or -1 for one placed between them
  // (a spine segment, an inserted clavicle or toe, the ground root, a finger end).
  std::vector<int> origin;
  // Per input joint, the conformed joint that carries its skin and its clip track: its own,
  // the template bone whose segment it lies on, or its extra bone.
  std::vector<int> joint_of;
  int extra_bones = 0;  // of skeleton.joints, the extra chains' joints
};

// Conforms `skeleton` as `labels` (label_joints, or a file's) describe it to template `id`.
// Throws TemplateError where the plan is not a biped or a limb the template needs is missing.
ConformedSkeleton conform_to_template(const Skeleton& skeleton, const JointLabels& labels,
                                      RigTemplate id);

// Weights of the input skeleton carried onto the conformed one (joint_of): each vertex's
// influences summed per conformed joint, its four largest kept, renormalised. Exact where the
// conformed bones stand where the input's did; a stand-in for weights computed for the
// conformed joints (RigJob's stage 7, bind_rig_weights) where bones were inserted.
SkinWeights carry_skin_weights(const SkinWeights& weights, const ConformedSkeleton& conformed);

}  // namespace a3d
