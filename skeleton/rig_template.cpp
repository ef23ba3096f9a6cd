#include "skeleton/rig_template.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <limits>
#include <map>
#include <queue>

namespace a3d {
namespace {

constexpr std::array<JointLabel, 5> kFingers{JointLabel::kThumb, JointLabel::kIndex,
                                             JointLabel::kMiddle, JointLabel::kRing,
                                             JointLabel::kPinky};
// An inserted clavicle starts this far from the chest toward the upper arm: the shoulder
// bone of the templates starts beside the spine, not at the arm.
constexpr double kClavicleStart = 0.3;
// An inserted toe (the ball of the foot) sits this far along the foot from ankle to tip.
constexpr double kBallOfFoot = 2.0 / 3.0;

int finger_number(JointLabel finger) {
  for (std::size_t f = 0; f < kFingers.size(); ++f)
    if (kFingers[f] == finger) return int(f);
  return -1;
}

// How a template names its bones; the hierarchy is the same for all five.
struct TemplateSpec {
  RigTemplate id;
  const char* title;
  BoneAxis along;
  bool ground;       // a `root` bone on the ground below the hips
  int spines;        // spine segments from the hips to the chest (the last carries the arms)
  int necks;         // neck segments
  bool head_end;     // a leaf bone at the top of the head
  bool toe_end;      // a leaf bone at the toes' tip
  bool finger_ends;  // a leaf bone at each fingertip
  std::function<std::string(TemplateRole, BodySide, int, JointLabel)> name;
};

const char* mixamo_finger(JointLabel f) {
  switch (f) {
    case JointLabel::kThumb:
      return "Thumb";
    case JointLabel::kIndex:
      return "Index";
    case JointLabel::kMiddle:
      return "Middle";
    case JointLabel::kRing:
      return "Ring";
    default:
      return "Pinky";
  }
}

std::string two_digits(int k) {
  std::string text = std::to_string(k);
  if (k < 10) text.insert(text.begin(), '0');
  return text;
}

std::string mixamo_name(TemplateRole role, BodySide side, int k, JointLabel finger) {
  const std::string s = side == BodySide::kLeft ? "Left" : "Right";
  std::string n;
  switch (role) {
    case TemplateRole::kHips:
      n = "Hips";
      break;
    case TemplateRole::kSpine:
      n = k == 1 ? "Spine" : "Spine" + std::to_string(k - 1);
      break;
    case TemplateRole::kNeck:
      n = "Neck";
      break;
    case TemplateRole::kHead:
      n = "Head";
      break;
    case TemplateRole::kHeadEnd:
      n = "HeadTop_End";
      break;
    case TemplateRole::kClavicle:
      n = s + "Shoulder";
      break;
    case TemplateRole::kUpperArm:
      n = s + "Arm";
      break;
    case TemplateRole::kForearm:
      n = s + "ForeArm";
      break;
    case TemplateRole::kHand:
      n = s + "Hand";
      break;
    case TemplateRole::kFinger:
      n = s + "Hand" + mixamo_finger(finger) + std::to_string(k);
      break;
    case TemplateRole::kThigh:
      n = s + "UpLeg";
      break;
    case TemplateRole::kShin:
      n = s + "Leg";
      break;
    case TemplateRole::kFoot:
      n = s + "Foot";
      break;
    case TemplateRole::kToe:
      n = s + "ToeBase";
      break;
    case TemplateRole::kToeEnd:
      n = s + "Toe_End";
      break;
    case TemplateRole::kGround:
      n = "root";
      break;
  }
  return "mixamorig:" + n;
}

std::string unreal_name(TemplateRole role, BodySide side, int k, JointLabel finger) {
  const std::string s = side == BodySide::kLeft ? "_l" : "_r";
  switch (role) {
    case TemplateRole::kGround:
      return "root";
    case TemplateRole::kHips:
      return "pelvis";
    case TemplateRole::kSpine:
      return "spine_" + two_digits(k);
    case TemplateRole::kNeck:
      return "neck_" + two_digits(k);
    case TemplateRole::kHead:
    case TemplateRole::kHeadEnd:
      return "head";
    case TemplateRole::kClavicle:
      return "clavicle" + s;
    case TemplateRole::kUpperArm:
      return "upperarm" + s;
    case TemplateRole::kForearm:
      return "lowerarm" + s;
    case TemplateRole::kHand:
      return "hand" + s;
    case TemplateRole::kFinger: {
      std::string f = mixamo_finger(finger);
      f[0] = char(f[0] - 'A' + 'a');
      return f + "_" + two_digits(k) + s;
    }
    case TemplateRole::kThigh:
      return "thigh" + s;
    case TemplateRole::kShin:
      return "calf" + s;
    case TemplateRole::kFoot:
      return "foot" + s;
    case TemplateRole::kToe:
    case TemplateRole::kToeEnd:
      return "ball" + s;
  }
  return {};
}

// Unity's HumanBodyBones and VRM 1.0's humanoid bones differ in case and in the thumb's
// segments (Unity: Proximal, Intermediate, Distal; VRM: Metacarpal, Proximal, Distal).
std::string humanoid_name(TemplateRole role, BodySide side, int k, JointLabel finger, bool vrm) {
  std::string s = side == BodySide::kLeft ? "Left" : "Right";
  std::string n;
  switch (role) {
    case TemplateRole::kHips:
      n = "Hips";
      break;
    case TemplateRole::kSpine:
      n = k == 1 ? "Spine" : k == 2 ? "Chest" : "UpperChest";
      break;
    case TemplateRole::kNeck:
      n = "Neck";
      break;
    case TemplateRole::kHead:
    case TemplateRole::kHeadEnd:
      n = "Head";
      break;
    case TemplateRole::kClavicle:
      n = s + "Shoulder";
      break;
    case TemplateRole::kUpperArm:
      n = s + "UpperArm";
      break;
    case TemplateRole::kForearm:
      n = s + "LowerArm";
      break;
    case TemplateRole::kHand:
      n = s + "Hand";
      break;
    case TemplateRole::kFinger: {
      const char* segments_unity[] = {"Proximal", "Intermediate", "Distal"};
      const char* segments_vrm_thumb[] = {"Metacarpal", "Proximal", "Distal"};
      const char* f = finger == JointLabel::kPinky ? "Little" : mixamo_finger(finger);
      const bool thumb = finger == JointLabel::kThumb;
      n = s + f + (vrm && thumb ? segments_vrm_thumb : segments_unity)[k - 1];
      break;
    }
    case TemplateRole::kThigh:
      n = s + "UpperLeg";
      break;
    case TemplateRole::kShin:
      n = s + "LowerLeg";
      break;
    case TemplateRole::kFoot:
      n = s + "Foot";
      break;
    case TemplateRole::kToe:
    case TemplateRole::kToeEnd:
      n = s + "Toes";
      break;
    case TemplateRole::kGround:
      n = "Root";
      break;
  }
  if (vrm) n[0] = char(std::tolower(static_cast<unsigned char>(n[0])));
  return n;
}

std::string rigify_name(TemplateRole role, BodySide side, int k, JointLabel finger) {
  const std::string s = side == BodySide::kLeft ? ".L" : ".R";
  switch (role) {
    case TemplateRole::kGround:
      return "root";
    case TemplateRole::kHips:
      return "DEF-spine";
    case TemplateRole::kSpine:
      return "DEF-spine.00" + std::to_string(k);
    case TemplateRole::kNeck:
      return "DEF-spine.00" + std::to_string(3 + k);
    case TemplateRole::kHead:
    case TemplateRole::kHeadEnd:
      return "DEF-spine.006";
    case TemplateRole::kClavicle:
      return "DEF-shoulder" + s;
    case TemplateRole::kUpperArm:
      return "DEF-upper_arm" + s;
    case TemplateRole::kForearm:
      return "DEF-forearm" + s;
    case TemplateRole::kHand:
      return "DEF-hand" + s;
    case TemplateRole::kFinger: {
      std::string f = mixamo_finger(finger);
      f[0] = char(f[0] - 'A' + 'a');
      return std::string("DEF-") + (finger == JointLabel::kThumb ? "" : "f_") + f + "." +
             two_digits(k) + s;
    }
    case TemplateRole::kThigh:
      return "DEF-thigh" + s;
    case TemplateRole::kShin:
      return "DEF-shin" + s;
    case TemplateRole::kFoot:
      return "DEF-foot" + s;
    case TemplateRole::kToe:
    case TemplateRole::kToeEnd:
      return "DEF-toe" + s;
  }
  return {};
}

RigTemplateTable build_table(const TemplateSpec& spec) {
  RigTemplateTable table;
  table.id = spec.id;
  table.title = spec.title;
  table.along = spec.along;
  auto add = [&](TemplateRole role, BodySide side, int index, JointLabel finger,
                 const std::string& parent) {
    table.bones.push_back(
        {spec.name(role, side, index, finger), parent, role, side, index, finger});
    return table.bones.back().name;
  };
  const BodySide c = BodySide::kCenter;
  const JointLabel none = JointLabel::kUnknown;
  const std::string ground = spec.ground ? add(TemplateRole::kGround, c, 0, none, "") : "";
  const std::string hips = add(TemplateRole::kHips, c, 0, none, ground);
  std::string top = hips;
  for (int k = 1; k <= spec.spines; ++k) top = add(TemplateRole::kSpine, c, k, none, top);
  const std::string chest = top;
  for (int k = 1; k <= spec.necks; ++k) top = add(TemplateRole::kNeck, c, k, none, top);
  const std::string head = add(TemplateRole::kHead, c, 0, none, top);
  if (spec.head_end) add(TemplateRole::kHeadEnd, c, 0, none, head);
  for (BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    std::string bone = add(TemplateRole::kClavicle, side, 0, none, chest);
    bone = add(TemplateRole::kUpperArm, side, 0, none, bone);
    bone = add(TemplateRole::kForearm, side, 0, none, bone);
    const std::string hand = add(TemplateRole::kHand, side, 0, none, bone);
    for (JointLabel finger : kFingers) {
      std::string segment = hand;
      for (int k = 1; k <= (spec.finger_ends ? 4 : 3); ++k)
        segment = add(TemplateRole::kFinger, side, k, finger, segment);
    }
  }
  for (BodySide side : {BodySide::kLeft, BodySide::kRight}) {
    std::string bone = add(TemplateRole::kThigh, side, 0, none, hips);
    bone = add(TemplateRole::kShin, side, 0, none, bone);
    bone = add(TemplateRole::kFoot, side, 0, none, bone);
    bone = add(TemplateRole::kToe, side, 0, none, bone);
    if (spec.toe_end) add(TemplateRole::kToeEnd, side, 0, none, bone);
  }
  return table;
}

std::vector<RigTemplateTable> build_tables() {
  const std::vector<TemplateSpec> specs = {
      {RigTemplate::kMixamo, "Mixamo humanoid (auto-rigger, Standard Skeleton: 65 bones)",
       BoneAxis::kY, false, 3, 1, true, true, true, mixamo_name},
      {RigTemplate::kUnreal,
       "Unreal Engine 5 Manny (SK_Mannequin), deform bones without twist, IK or metacarpals",
       BoneAxis::kX, true, 5, 2, false, false, false, unreal_name},
      {RigTemplate::kUnity,
       "Unity Humanoid (HumanBodyBones): the required bones and the optional chest, upper "
       "chest, neck, shoulders, toes and fingers",
       BoneAxis::kY, false, 3, 1, false, false, false,
       [](TemplateRole r, BodySide s, int k, JointLabel f) {
         return humanoid_name(r, s, k, f, false);
       }},
      {RigTemplate::kVrm, "VRM 1.0 humanoid (VRMC_vrm humanBones), without eyes and jaw",
       BoneAxis::kY, false, 3, 1, false, false, false,
       [](TemplateRole r, BodySide s, int k, JointLabel f) {
         return humanoid_name(r, s, k, f, true);
       }},
      {RigTemplate::kRigify, "Blender Rigify basic human, DEF- deform bones without the face",
       BoneAxis::kY, false, 3, 2, false, false, false, rigify_name},
  };
  std::vector<RigTemplateTable> tables;
  for (const TemplateSpec& spec : specs) tables.push_back(build_table(spec));
  return tables;
}

// The skeleton as an undirected tree, for paths that do not care where its root is.
class Tree {
 public:
  explicit Tree(const Skeleton& skeleton) : n_(skeleton.joints.size()), adjacent_(n_) {
    for (std::size_t j = 0; j < n_; ++j)
      if (const int p = skeleton.joints[j].parent; p >= 0) {
        adjacent_[j].push_back(int(p));
        adjacent_[std::size_t(p)].push_back(int(j));
      }
  }
  // Joints from a to b along the bones (both included); empty when they are not connected.
  std::vector<int> path(int a, int b) const {
    std::vector<int> previous(n_, -2);
    std::queue<int> open;
    open.push(a);
    previous[std::size_t(a)] = -1;
    while (!open.empty()) {
      const int j = open.front();
      open.pop();
      if (j == b) break;
      for (int k : adjacent_[std::size_t(j)])
        if (previous[std::size_t(k)] == -2) {
          previous[std::size_t(k)] = j;
          open.push(k);
        }
    }
    std::vector<int> out;
    if (previous[std::size_t(b)] == -2) return out;
    for (int j = b; j >= 0; j = previous[std::size_t(j)]) out.push_back(j);
    std::reverse(out.begin(), out.end());
    return out;
  }
  // Bones from `a` to every joint (-1 where not connected).
  std::vector<int> hops_from(int a) const {
    std::vector<int> hops(n_, -1);
    std::queue<int> open;
    open.push(a);
    hops[std::size_t(a)] = 0;
    while (!open.empty()) {
      const int j = open.front();
      open.pop();
      for (int k : adjacent_[std::size_t(j)])
        if (hops[std::size_t(k)] < 0) {
          hops[std::size_t(k)] = hops[std::size_t(j)] + 1;
          open.push(k);
        }
    }
    return hops;
  }
  // Per joint, its neighbour on the way to `a` (-1 for a itself and the unconnected).
  std::vector<int> toward(int a) const {
    std::vector<int> previous(n_, -1);
    std::vector<char> seen(n_, 0);
    std::queue<int> open;
    open.push(a);
    seen[std::size_t(a)] = 1;
    while (!open.empty()) {
      const int j = open.front();
      open.pop();
      for (int k : adjacent_[std::size_t(j)])
        if (!seen[std::size_t(k)]) {
          seen[std::size_t(k)] = 1;
          previous[std::size_t(k)] = j;
          open.push(k);
        }
    }
    return previous;
  }
  // Joints reachable from `a` without passing through `block`, a first.
  std::vector<int> beyond(int a, int block) const {
    std::vector<char> seen(n_, 0);
    if (block >= 0) seen[std::size_t(block)] = 1;
    std::vector<int> out{a};
    seen[std::size_t(a)] = 1;
    for (std::size_t i = 0; i < out.size(); ++i)
      for (int k : adjacent_[std::size_t(out[i])])
        if (!seen[std::size_t(k)]) {
          seen[std::size_t(k)] = 1;
          out.push_back(k);
        }
    return out;
  }
  const std::vector<int>& adjacent(int j) const { return adjacent_[std::size_t(j)]; }

 private:
  std::size_t n_;
  std::vector<std::vector<int>> adjacent_;
};

// A point `fraction` of the way along a polyline by length.
glm::dvec3 along_polyline(const std::vector<glm::dvec3>& points, double fraction) {
  double total = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) total += glm::length(points[i] - points[i - 1]);
  double wanted = fraction * total;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double piece = glm::length(points[i] - points[i - 1]);
    if (wanted <= piece && piece > 0.0)
      return points[i - 1] + (points[i] - points[i - 1]) * (wanted / piece);
    wanted -= piece;
  }
  return points.back();
}

double distance_to_segment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

bool is_core_label(JointLabel label) {
  switch (label) {
    case JointLabel::kUnknown:
    case JointLabel::kTail:
    case JointLabel::kExtra:
    case JointLabel::kFrontThigh:
    case JointLabel::kFrontShin:
    case JointLabel::kFrontFoot:
      return false;
    default:
      return true;
  }
}

JointLabel label_of_role(TemplateRole role, bool last_spine) {
  switch (role) {
    case TemplateRole::kGround:
      return JointLabel::kUnknown;
    case TemplateRole::kHips:
      return JointLabel::kPelvis;
    case TemplateRole::kSpine:
      return last_spine ? JointLabel::kChest : JointLabel::kSpine;
    case TemplateRole::kNeck:
      return JointLabel::kNeck;
    case TemplateRole::kHead:
    case TemplateRole::kHeadEnd:
      return JointLabel::kHead;
    case TemplateRole::kClavicle:
      return JointLabel::kClavicle;
    case TemplateRole::kUpperArm:
      return JointLabel::kUpperArm;
    case TemplateRole::kForearm:
      return JointLabel::kForearm;
    case TemplateRole::kHand:
      return JointLabel::kHand;
    case TemplateRole::kFinger:
      return JointLabel::kUnknown;  // the bone's own finger
    case TemplateRole::kThigh:
      return JointLabel::kThigh;
    case TemplateRole::kShin:
      return JointLabel::kShin;
    case TemplateRole::kFoot:
      return JointLabel::kFoot;
    case TemplateRole::kToe:
    case TemplateRole::kToeEnd:
      return JointLabel::kToe;
  }
  return JointLabel::kUnknown;
}

// Which way a positive turn about the hinge carries the bone's far end (see the header).
enum class Bend { kForward, kBackward, kDown };

Bend bend_of(TemplateRole role) {
  switch (role) {
    case TemplateRole::kShin:
      return Bend::kBackward;
    case TemplateRole::kHand:
    case TemplateRole::kFinger:
    case TemplateRole::kFoot:
    case TemplateRole::kToe:
    case TemplateRole::kToeEnd:
      return Bend::kDown;
    default:
      return Bend::kForward;
  }
}

// The rest frame of a bone pointing along `direction` (unit) in the template's convention.
glm::dquat rest_frame(const glm::dvec3& direction, Bend bend, const glm::dvec3& forward,
                      const glm::dvec3& up, BoneAxis along) {
  const glm::dvec3 d = direction;
  auto perpendicular = [&](const glm::dvec3& reference) {
    return reference - glm::dot(reference, d) * d;
  };
  glm::dvec3 reference = bend == Bend::kForward    ? forward
                         : bend == Bend::kBackward ? -forward
                                                   : -up;
  glm::dvec3 b = perpendicular(reference);
  if (glm::length(b) < 0.3) {  // the bone points (nearly) where it bends: the next best
    reference = bend == Bend::kDown ? forward : -up;
    b = perpendicular(reference);
  }
  b = glm::normalize(b);
  const glm::dvec3 hinge = glm::cross(d, b);  // a positive turn about it takes d toward b
  const glm::dmat3 frame =
      along == BoneAxis::kY ? glm::dmat3(hinge, d, b) : glm::dmat3(d, b, hinge);
  return glm::normalize(glm::quat_cast(frame));
}

struct SidePoints {
  int clavicle = -1, upper = -1, forearm = -1, hand = -1;  // input joints, -1 if none
  int thigh = -1, shin = -1, foot = -1, toe = -1, toe_end = -1;
  glm::dvec3 p_clavicle{0.0}, p_upper{0.0}, p_forearm{0.0}, p_hand{0.0}, p_hand_end{0.0};
  glm::dvec3 p_thigh{0.0}, p_shin{0.0}, p_foot{0.0}, p_toe{0.0}, p_toe_end{0.0};
  std::array<bool, 5> has_finger{};
  std::array<std::array<glm::dvec3, 4>, 5> p_finger{};
  std::array<std::array<int, 4>, 5> finger_joint{};
};

}  // namespace

const char* rig_template_name(RigTemplate id) {
  switch (id) {
    case RigTemplate::kMixamo:
      return "mixamo";
    case RigTemplate::kUnreal:
      return "unreal";
    case RigTemplate::kUnity:
      return "unity";
    case RigTemplate::kVrm:
      return "vrm";
    case RigTemplate::kRigify:
      return "rigify";
  }
  return "mixamo";
}

std::optional<RigTemplate> parse_rig_template(const std::string& name) {
  for (RigTemplate id : rig_templates())
    if (name == rig_template_name(id)) return id;
  return std::nullopt;
}

const std::vector<RigTemplate>& rig_templates() {
  static const std::vector<RigTemplate> all{RigTemplate::kMixamo, RigTemplate::kUnreal,
                                            RigTemplate::kUnity, RigTemplate::kVrm,
                                            RigTemplate::kRigify};
  return all;
}

const RigTemplateTable& rig_template_table(RigTemplate id) {
  static const std::vector<RigTemplateTable> tables = build_tables();
  return tables[std::size_t(id)];
}

ConformedSkeleton conform_to_template(const Skeleton& skeleton, const JointLabels& labels,
                                      RigTemplate id) {
  const RigTemplateTable& table = rig_template_table(id);
  const std::string name = rig_template_name(id);
  const std::size_t n = skeleton.joints.size();
  if (labels.plan != BodyPlan::kBiped) {
    std::string what = "the " + name + " template is a humanoid's and needs a biped; this " +
                       "skeleton's plan is " + body_plan_name(labels.plan);
    if (!labels.reason.empty()) what += " (" + labels.reason + ")";
    throw TemplateError(what);
  }
  if (labels.labels.size() != n || labels.sides.size() != n)
    throw TemplateError("the joint labels are for " + std::to_string(labels.labels.size()) +
                        " joints, the skeleton has " + std::to_string(n));
  auto fail = [&](const std::string& missing) {
    throw TemplateError("the " + name + " template does not fit this biped: " + missing);
  };
  if (!(glm::length(labels.forward) > 0.0) || !(glm::length(labels.left) > 0.0))
    fail("its labels have no facing");
  const glm::dvec3 forward = glm::normalize(labels.forward);
  const glm::dvec3 up = glm::normalize(glm::cross(forward, glm::normalize(labels.left)));
  auto segment_of = [&](int j) {
    return labels.segments.size() == n ? labels.segments[std::size_t(j)] : 0;
  };
  auto tip_of = [&](int j) { return labels.tips.size() == n && labels.tips[std::size_t(j)]; };
  auto pos = [&](int j) { return skeleton.joints[std::size_t(j)].position; };

  const Tree tree(skeleton);
  // The joint with `label` (on `side`, any side when none is given) fewest bones from `from`.
  auto closest = [&](JointLabel label, std::optional<BodySide> side, int from) {
    if (from < 0) return -1;
    const std::vector<int> hops = tree.hops_from(from);
    int best = -1, best_hops = std::numeric_limits<int>::max();
    for (std::size_t j = 0; j < n; ++j) {
      if (labels.labels[j] != label || (side && labels.sides[j] != *side) || hops[j] < 0) continue;
      if (hops[j] < best_hops) best = int(j), best_hops = hops[j];
    }
    return best;
  };
  auto polyline = [&](const std::vector<int>& joints) {
    std::vector<glm::dvec3> points;
    for (int j : joints) points.push_back(pos(j));
    return points;
  };
  // The end of the chain beyond `a` (away from `back`) farthest from it, skipping fingers.
  auto chain_end = [&](int a, int back) {
    int best = -1;
    double best_distance = 0.0;
    for (int j : tree.beyond(a, back)) {
      if (is_finger_label(labels.labels[std::size_t(j)])) continue;
      const double d = glm::length(pos(j) - pos(a));
      if (d > best_distance) best = j, best_distance = d;
    }
    return best;
  };
  auto toward = [&](int a, int b) {  // a's neighbour on the way to b
    const std::vector<int> p = tree.path(a, b);
    return p.size() >= 2 ? p[1] : -1;
  };

  int pelvis = -1;
  {
    int best_depth = std::numeric_limits<int>::max();
    for (std::size_t j = 0; j < n; ++j) {
      if (labels.labels[j] != JointLabel::kPelvis) continue;
      int depth = 0;
      for (int p = skeleton.joints[j].parent; p >= 0; p = skeleton.joints[std::size_t(p)].parent)
        ++depth;
      if (depth < best_depth) pelvis = int(j), best_depth = depth;
    }
  }
  if (pelvis < 0) fail("its labels have no pelvis");

  std::array<SidePoints, 2> sides;
  for (int s = 0; s < 2; ++s) {
    const BodySide side = s == 0 ? BodySide::kLeft : BodySide::kRight;
    const char* side_name = s == 0 ? "left" : "right";
    SidePoints& p = sides[std::size_t(s)];
    // Along the limb from the pelvis, the first joint of each label; a limb too short for
    // its top label (Homer's legs are shins and feet) starts at its first joint of that side.
    auto along_limb = [&](int end, std::initializer_list<JointLabel> tops, JointLabel middle,
                          int& top, int& mid) {
      const std::vector<int> chain = tree.path(pelvis, end);
      for (int j : chain)
        if (top < 0 &&
            std::find(tops.begin(), tops.end(), labels.labels[std::size_t(j)]) != tops.end())
          top = j;
      if (top < 0)
        for (int j : chain)
          if (j != pelvis && labels.sides[std::size_t(j)] == side &&
              labels.labels[std::size_t(j)] != JointLabel::kClavicle) {
            top = j;
            break;
          }
      bool after = false;
      for (int j : chain) {
        if (after && j != end && labels.labels[std::size_t(j)] == middle) {
          mid = j;
          break;
        }
        after = after || j == top;
      }
    };
    p.hand = closest(JointLabel::kHand, side, pelvis);
    if (p.hand >= 0)
      along_limb(p.hand, {JointLabel::kUpperArm}, JointLabel::kForearm, p.upper, p.forearm);
    if (p.upper < 0 || p.hand < 0 || p.upper == p.hand)
      fail(std::string("its labels have no ") + side_name + " arm (an upper arm and a hand)");
    p.foot = closest(JointLabel::kFoot, side, pelvis);
    if (p.foot >= 0) along_limb(p.foot, {JointLabel::kThigh}, JointLabel::kShin, p.thigh, p.shin);
    if (p.thigh < 0 || p.foot < 0 || p.thigh == p.foot)
      fail(std::string("its labels have no ") + side_name + " leg (a thigh and a foot)");
  }

  // The chest: where the arms leave the spine.
  int chest = closest(JointLabel::kChest, std::nullopt, pelvis);
  if (chest < 0) {
    const std::vector<int> a = tree.path(pelvis, sides[0].upper),
                           b = tree.path(pelvis, sides[1].upper);
    for (std::size_t i = 0; i < std::min(a.size(), b.size()) && a[i] == b[i]; ++i) chest = a[i];
  }
  if (chest == pelvis || chest < 0) fail("its arms leave the body at the pelvis");
  const int head = closest(JointLabel::kHead, std::nullopt, chest);
  if (head < 0) fail("its labels have no head");

  // The spine and neck.
  const std::vector<int> spine_path = tree.path(pelvis, chest);
  const std::vector<glm::dvec3> spine_line = polyline(spine_path);
  const std::vector<int> neck_path = tree.path(chest, head);
  int neck = -1;
  for (int j : neck_path)
    if (labels.labels[std::size_t(j)] == JointLabel::kNeck) {
      neck = j;
      break;
    }
  const glm::dvec3 neck_point = neck >= 0 ? pos(neck) : along_polyline(polyline(neck_path), 0.5);
  const int head_end_joint = chain_end(head, toward(head, chest));
  const glm::dvec3 head_end =
      head_end_joint >= 0 ? pos(head_end_joint) : pos(head) + 0.5 * (pos(head) - neck_point);

  for (int s = 0; s < 2; ++s) {
    const BodySide side = s == 0 ? BodySide::kLeft : BodySide::kRight;
    SidePoints& p = sides[std::size_t(s)];
    p.clavicle = closest(JointLabel::kClavicle, side, chest);
    p.p_upper = pos(p.upper);
    p.p_hand = pos(p.hand);
    p.p_clavicle =
        p.clavicle >= 0 ? pos(p.clavicle) : pos(chest) + kClavicleStart * (p.p_upper - pos(chest));
    p.p_forearm = p.forearm >= 0 ? pos(p.forearm) : 0.5 * (p.p_upper + p.p_hand);
    const int hand_end = chain_end(p.hand, toward(p.hand, p.upper));
    p.p_hand_end = hand_end >= 0 ? pos(hand_end) : p.p_hand + 0.35 * (p.p_hand - p.p_forearm);

    p.p_thigh = pos(p.thigh);
    p.p_foot = pos(p.foot);
    p.p_shin = p.shin >= 0 ? pos(p.shin) : 0.5 * (p.p_thigh + p.p_foot);
    p.toe_end = chain_end(p.foot, toward(p.foot, p.thigh));
    if (p.toe_end >= 0) {
      p.p_toe_end = pos(p.toe_end);
    } else {
      glm::dvec3 flat = forward - glm::dot(forward, up) * up;
      flat = glm::length(flat) > 0.0 ? glm::normalize(flat) : forward;
      p.p_toe_end = p.p_foot + 0.3 * glm::length(p.p_shin - p.p_foot) * flat;
    }
    p.toe = closest(JointLabel::kToe, side, p.foot);
    if (p.toe == p.toe_end) p.toe = -1;  // the tip itself is the toe's end, not its base
    if (p.toe >= 0) {
      p.p_toe = pos(p.toe);
    } else {
      const std::vector<glm::dvec3> foot_line =
          p.toe_end >= 0 ? polyline(tree.path(p.foot, p.toe_end))
                         : std::vector<glm::dvec3>{p.p_foot, p.p_toe_end};
      p.p_toe = along_polyline(foot_line, kBallOfFoot);
    }

    // Fingers: segments 1-3 and the tip, each taken where labelled, else spread evenly along
    // what was found.
    const std::vector<int> from_hand = tree.hops_from(p.hand);
    for (std::size_t f = 0; f < kFingers.size(); ++f) {
      std::array<int, 4> joint{-1, -1, -1, -1};
      for (std::size_t j = 0; j < n; ++j) {
        if (labels.labels[j] != kFingers[f] || labels.sides[j] != side || from_hand[j] < 0)
          continue;
        const int k = tip_of(int(j)) ? 3 : segment_of(int(j)) - 1;
        if (k < 0 || k > 3) continue;
        if (joint[std::size_t(k)] < 0 ||
            from_hand[j] < from_hand[std::size_t(joint[std::size_t(k)])])
          joint[std::size_t(k)] = int(j);
      }
      std::vector<glm::dvec3> found;
      for (int j : joint)
        if (j >= 0) found.push_back(pos(j));
      if (found.size() < 2) continue;
      p.has_finger[f] = true;
      const bool complete = found.size() == 4;
      for (std::size_t k = 0; k < 4; ++k) {
        p.p_finger[f][k] = complete ? found[k] : along_polyline(found, double(k) / 3.0);
        p.finger_joint[f][k] = complete ? joint[k] : -1;
      }
    }
  }

  // The template's bones: where each stands, which input joint it is, where it points.
  const int spines = int(std::count_if(table.bones.begin(), table.bones.end(), [](const auto& b) {
    return b.role == TemplateRole::kSpine;
  }));
  const int necks = int(std::count_if(table.bones.begin(), table.bones.end(),
                                      [](const auto& b) { return b.role == TemplateRole::kNeck; }));
  double lowest = std::numeric_limits<double>::max();
  for (const Joint& joint : skeleton.joints)
    lowest = std::min(lowest, glm::dot(joint.position, up));
  const glm::dvec3 hips = pos(pelvis);
  auto spine_point = [&](int k) {  // k = 0 the hips, spines the chest
    return k == 0 ? hips : along_polyline(spine_line, double(k) / double(spines));
  };
  auto neck_at = [&](int k) {  // k = 1.. necks; necks + 1 the head
    return k > necks ? pos(head) : neck_point + (pos(head) - neck_point) * (double(k - 1) / necks);
  };
  struct Placed {
    glm::dvec3 point, tail;
    int origin = -1;
  };
  auto place = [&](const TemplateBone& bone) -> std::optional<Placed> {
    const SidePoints* sp =
        bone.side == BodySide::kCenter ? nullptr : &sides[bone.side == BodySide::kLeft ? 0 : 1];
    switch (bone.role) {
      case TemplateRole::kGround:
        return Placed{hips - (glm::dot(hips, up) - lowest) * up, hips};
      case TemplateRole::kHips:
        return Placed{hips, spine_point(1), pelvis};
      case TemplateRole::kSpine:
        return Placed{spine_point(bone.index),
                      bone.index < spines ? spine_point(bone.index + 1) : neck_at(1),
                      bone.index == spines ? chest : -1};
      case TemplateRole::kNeck:
        return Placed{neck_at(bone.index), neck_at(bone.index + 1), bone.index == 1 ? neck : -1};
      case TemplateRole::kHead:
        return Placed{pos(head), head_end, head};
      case TemplateRole::kHeadEnd:
        return Placed{head_end, head_end + (head_end - pos(head)), head_end_joint};
      case TemplateRole::kClavicle:
        return Placed{sp->p_clavicle, sp->p_upper, sp->clavicle};
      case TemplateRole::kUpperArm:
        return Placed{sp->p_upper, sp->p_forearm, sp->upper};
      case TemplateRole::kForearm:
        return Placed{sp->p_forearm, sp->p_hand, sp->forearm};
      case TemplateRole::kHand: {
        glm::dvec3 tail = sp->p_hand_end;
        for (std::size_t f : {2u, 1u, 3u, 4u, 0u})  // middle first: the hand's axis
          if (sp->has_finger[f]) {
            tail = sp->p_finger[f][0];
            break;
          }
        return Placed{sp->p_hand, tail, sp->hand};
      }
      case TemplateRole::kFinger: {
        const std::size_t f = std::size_t(finger_number(bone.finger));
        if (!sp->has_finger[f]) return std::nullopt;
        const std::size_t k = std::size_t(bone.index - 1);
        const glm::dvec3 point = sp->p_finger[f][k];
        const glm::dvec3 tail =
            k < 3 ? sp->p_finger[f][k + 1] : point + (point - sp->p_finger[f][k - 1]);
        return Placed{point, tail, sp->finger_joint[f][k]};
      }
      case TemplateRole::kThigh:
        return Placed{sp->p_thigh, sp->p_shin, sp->thigh};
      case TemplateRole::kShin:
        return Placed{sp->p_shin, sp->p_foot, sp->shin};
      case TemplateRole::kFoot:
        return Placed{sp->p_foot, sp->p_toe, sp->foot};
      case TemplateRole::kToe:
        return Placed{sp->p_toe, sp->p_toe_end, sp->toe};
      case TemplateRole::kToeEnd:
        return Placed{sp->p_toe_end, sp->p_toe_end + (sp->p_toe_end - sp->p_toe), sp->toe_end};
    }
    return std::nullopt;
  };

  ConformedSkeleton out;
  Skeleton& result = out.skeleton;
  JointLabels& result_labels = out.labels;
  std::vector<glm::dvec3> tails;
  std::vector<Bend> bends;
  std::map<std::string, int> index_of;
  auto nearest_radius = [&](const glm::dvec3& p) {
    double best = std::numeric_limits<double>::max(), radius = 0.0;
    for (const Joint& joint : skeleton.joints)
      if (const double d = glm::length(joint.position - p); d < best)
        best = d, radius = joint.radius;
    return radius;
  };
  std::vector<JointLabel> out_labels;
  std::vector<BodySide> out_sides;
  std::vector<int> out_segments, out_extra_of;
  std::vector<char> out_tips;
  for (const TemplateBone& bone : table.bones) {
    const std::optional<Placed> placed = place(bone);
    if (!placed) continue;
    Joint joint;
    joint.name = bone.name;
    joint.parent = bone.parent.empty() ? -1 : index_of.at(bone.parent);
    joint.position = placed->point;
    joint.radius = placed->origin >= 0 ? skeleton.joints[std::size_t(placed->origin)].radius
                                       : nearest_radius(placed->point);
    index_of[bone.name] = int(result.joints.size());
    result.joints.push_back(joint);
    out.origin.push_back(placed->origin);
    tails.push_back(placed->tail);
    bends.push_back(bend_of(bone.role));
    const bool finger = bone.role == TemplateRole::kFinger;
    out_labels.push_back(finger ? bone.finger
                                : label_of_role(bone.role, bone.role == TemplateRole::kSpine &&
                                                               bone.index == spines));
    out_sides.push_back(bone.side);
    out_segments.push_back(finger ? std::min(bone.index, 3) : 0);
    out_tips.push_back(finger && bone.index == 4 ? 1 : 0);
    out_extra_of.push_back(-1);
  }
  const int template_joints = int(result.joints.size());

  // Which input joints the template's bones stand for: every labelled body joint, and those
  // between them; the rest hang off the body as extra chains.
  std::vector<char> core(n, 0);
  const std::vector<int> to_pelvis = tree.toward(pelvis);
  core[std::size_t(pelvis)] = 1;
  for (std::size_t j = 0; j < n; ++j)
    if (is_core_label(labels.labels[j]))
      for (int k = int(j); k >= 0 && !core[std::size_t(k)]; k = to_pelvis[std::size_t(k)])
        core[std::size_t(k)] = 1;
  out.joint_of.assign(n, -1);
  for (int c = 0; c < template_joints; ++c)
    if (const int o = out.origin[std::size_t(c)]; o >= 0) out.joint_of[std::size_t(o)] = c;
  for (std::size_t j = 0; j < n; ++j) {
    if (!core[j] || out.joint_of[j] >= 0) continue;
    int best = -1;
    double best_distance = std::numeric_limits<double>::max();
    for (int pass = 0; pass < 2 && best < 0; ++pass)
      for (int c = 0; c < template_joints; ++c) {
        if (pass == 0 && out_sides[std::size_t(c)] != labels.sides[j]) continue;
        const double d =
            distance_to_segment(skeleton.joints[j].position, result.joints[std::size_t(c)].position,
                                tails[std::size_t(c)]);
        if (d < best_distance) best = c, best_distance = d;
      }
    out.joint_of[j] = best;
  }

  // Extra chains, in the order they hang from the body, each under its anchor's bone; pieces
  // of the skeleton that do not touch the body (a second root: a prop) hang from the hips.
  std::map<int, int> chains_at;  // per conformed anchor, the chains named after it so far
  std::vector<char> placed_extra(n, 0);
  // `members` in breadth-first order from the chain's top; `back` per joint its neighbour
  // toward the anchor (or -1 / the anchor's input joint for the top).
  auto add_chain = [&](const std::vector<int>& members, const std::vector<int>& back, int top,
                       int anchor) {
    const std::string suffix = "_extra" + std::to_string(++chains_at[anchor]) + "_";
    const std::string base = result.joints[std::size_t(anchor)].name;
    int k = 0;
    for (int j : members) {
      placed_extra[std::size_t(j)] = 1;
      const std::string tail_name = suffix + std::to_string(++k);
      std::string joint_name = base.substr(0, 64 - tail_name.size()) + tail_name;
      for (int copy = 2; index_of.count(joint_name); ++copy) {  // an input name's clash
        const std::string again = tail_name + "_" + std::to_string(copy);
        joint_name = base.substr(0, 64 - again.size()) + again;
      }
      Joint joint = skeleton.joints[std::size_t(j)];
      joint.name = joint_name;
      joint.parent = j == top ? anchor : out.joint_of[std::size_t(back[std::size_t(j)])];
      index_of[joint_name] = int(result.joints.size());
      out.joint_of[std::size_t(j)] = int(result.joints.size());
      result.joints.push_back(joint);
      out.origin.push_back(j);
      bends.push_back(Bend::kForward);
      out_labels.push_back(JointLabel::kExtra);
      out_sides.push_back(labels.sides[std::size_t(j)]);
      out_segments.push_back(0);
      out_tips.push_back(0);
      out_extra_of.push_back(anchor);
      tails.push_back(glm::dvec3(std::numeric_limits<double>::quiet_NaN()));
    }
  };
  for (std::size_t a = 0; a < n; ++a) {
    if (!core[a]) continue;
    for (int top : tree.adjacent(int(a)))
      if (!core[std::size_t(top)] && !placed_extra[std::size_t(top)])
        add_chain(tree.beyond(top, int(a)), to_pelvis, top, out.joint_of[a]);
  }
  const int hips_bone = out.joint_of[std::size_t(pelvis)];
  for (std::size_t j = 0; j < n; ++j)
    if (!core[j] && !placed_extra[j])
      add_chain(tree.beyond(int(j), -1), tree.toward(int(j)), int(j), hips_bone);
  out.extra_bones = int(result.joints.size()) - template_joints;
  // An extra joint points to its first child, else on from its parent.
  for (std::size_t c = std::size_t(template_joints); c < result.joints.size(); ++c) {
    for (std::size_t k = c + 1; k < result.joints.size(); ++k)
      if (result.joints[k].parent == int(c)) {
        tails[c] = result.joints[k].position;
        break;
      }
    if (std::isnan(tails[c].x)) {
      const glm::dvec3& p = result.joints[std::size_t(result.joints[c].parent)].position;
      tails[c] = result.joints[c].position + (result.joints[c].position - p);
    }
  }

  // Rest frames: along the bone, rolled by the bend; a bone of no length takes its parent's.
  result.rest_rotations.resize(result.joints.size());
  for (std::size_t c = 0; c < result.joints.size(); ++c) {
    const glm::dvec3 bone = tails[c] - result.joints[c].position;
    const int parent = result.joints[c].parent;
    if (glm::length(bone) > 1e-9 * (1.0 + glm::length(tails[c]))) {
      result.rest_rotations[c] =
          rest_frame(glm::normalize(bone), bends[c], forward, up, table.along);
    } else {
      result.rest_rotations[c] = parent >= 0
                                     ? result.rest_rotations[std::size_t(parent)]
                                     : rest_frame(up, Bend::kForward, forward, up, table.along);
    }
  }

  result_labels.reset(result.joints.size());
  result_labels.plan = labels.plan;
  result_labels.confidence = labels.confidence;
  result_labels.labels = out_labels;
  result_labels.sides = out_sides;
  result_labels.segments = out_segments;
  result_labels.tips = out_tips;
  result_labels.extra_of = out_extra_of;
  result_labels.forward = labels.forward;
  result_labels.left = labels.left;
  result_labels.facing_from = labels.facing_from;
  result_labels.reason = labels.reason;
  return out;
}

SkinWeights carry_skin_weights(const SkinWeights& weights, const ConformedSkeleton& conformed) {
  SkinWeights out;
  out.vertices.reserve(weights.vertices.size());
  for (const VertexInfluences& v : weights.vertices) {
    std::map<int, float> sum;
    for (std::size_t k = 0; k < std::size_t(kMaxInfluences); ++k) {
      const int j = v.joint[k];
      if (j < 0 || std::size_t(j) >= conformed.joint_of.size()) continue;
      const int c = conformed.joint_of[std::size_t(j)];
      if (c >= 0) sum[c] += v.weight[k];
    }
    std::vector<std::pair<float, int>> ranked;
    for (const auto& [c, w] : sum) ranked.push_back({w, c});
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    ranked.resize(std::min(ranked.size(), std::size_t(kMaxInfluences)));
    float total = 0.0f;
    for (const auto& r : ranked) total += r.first;
    VertexInfluences carried;
    for (std::size_t k = 0; k < ranked.size() && total > 0.0f; ++k) {
      carried.joint[k] = ranked[k].second;
      carried.weight[k] = ranked[k].first / total;
    }
    out.vertices.push_back(carried);
  }
  return out;
}

}  // namespace a3d
