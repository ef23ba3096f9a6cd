#include "skeleton/joint_labels.h"

#include "engine/error.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <stdexcept>

namespace a3d {
namespace {

constexpr double kFootHeight = 0.12;      // of the skeleton's height: an end this low is a foot
constexpr double kToeGroupHeight = 0.25;  // toes whose common ancestor is this low: one foot
constexpr double kSpurLength = 0.15;      // a side branch shorter than this stays on its leg
constexpr double kCentreBand = 0.04;      // of the height: joints this near the midline are centre
constexpr double kNeckShare = 0.5;        // of the path from the chest to the head's top
constexpr double kThighEnd = 0.45;        // of a leg's drop from the pelvis
constexpr double kShinEnd = 0.88;

// The skeleton as an undirected tree, so the analysis can hang it from any joint.
struct Tree {
  std::vector<std::vector<int>> neighbours;
  std::vector<glm::dvec3> positions;
  std::vector<double> radii;

  explicit Tree(const Skeleton& skeleton) {
    const std::size_t n = skeleton.joints.size();
    neighbours.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      positions.push_back(skeleton.joints[j].position);
      radii.push_back(skeleton.joints[j].radius);
      const int parent = skeleton.joints[j].parent;
      if (parent >= 0) {
        neighbours[j].push_back(parent);
        neighbours[std::size_t(parent)].push_back(int(j));
      }
    }
  }
  std::size_t size() const { return neighbours.size(); }
  double length(int a, int b) const {
    return glm::length(positions[std::size_t(a)] - positions[std::size_t(b)]);
  }
};

// The tree hung from `top`: parents and an order from the top down (only `top`'s component).
struct Hanging {
  std::vector<int> parent;
  std::vector<int> order;
  std::vector<double> depth;  // path length from the top
};

Hanging hang(const Tree& tree, int top) {
  Hanging h;
  h.parent.assign(tree.size(), -2);
  h.depth.assign(tree.size(), 0.0);
  h.parent[std::size_t(top)] = -1;
  h.order.push_back(top);
  for (std::size_t k = 0; k < h.order.size(); ++k) {
    const int j = h.order[k];
    for (const int next : tree.neighbours[std::size_t(j)]) {
      if (h.parent[std::size_t(next)] != -2) continue;
      h.parent[std::size_t(next)] = j;
      h.depth[std::size_t(next)] = h.depth[std::size_t(j)] + tree.length(j, next);
      h.order.push_back(next);
    }
  }
  return h;
}

// The joints of the subtree below `child` when hung from its parent, not entering `blocked`
// joints (the legs, when a branch of the torso is wanted).
std::vector<int> subtree(const Tree& tree, int child, int parent,
                         const std::vector<char>* blocked = nullptr) {
  std::vector<int> out{child};
  std::vector<char> seen(tree.size(), 0);
  seen[std::size_t(child)] = 1;
  seen[std::size_t(parent)] = 1;
  for (std::size_t k = 0; k < out.size(); ++k)
    for (const int next : tree.neighbours[std::size_t(out[k])]) {
      if (seen[std::size_t(next)] || (blocked && (*blocked)[std::size_t(next)])) continue;
      seen[std::size_t(next)] = 1;
      out.push_back(next);
    }
  return out;
}

// The branches hanging off `path`: for the path's k-th joint v and each neighbour c of it
// that is neither on the path nor `blocked`, visit(k, v, c, the subtree below c). The path's
// joints are added to `blocked` first, so no branch runs back along it.
template <class Visit>
void for_each_side_branch(const Tree& tree, const std::vector<int>& path,
                          std::vector<char>& blocked, Visit&& visit) {
  for (const int j : path) blocked[std::size_t(j)] = 1;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const int v = path[k];
    for (const int c : tree.neighbours[std::size_t(v)])
      if (!blocked[std::size_t(c)]) visit(k, v, c, subtree(tree, c, v, &blocked));
  }
}

std::vector<int> path_between(const Tree& tree, int from, int to) {
  const Hanging h = hang(tree, from);
  std::vector<int> path;
  if (h.parent[std::size_t(to)] == -2) return path;
  for (int j = to; j >= 0; j = h.parent[std::size_t(j)]) path.push_back(j);
  std::reverse(path.begin(), path.end());
  return path;
}

glm::dvec3 horizontal(const glm::dvec3& v, const glm::dvec3& up) {
  return v - glm::dot(v, up) * up;
}

glm::dvec3 unit_or(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double length = glm::length(v);
  return length > 1e-12 ? v / length : fallback;
}

// A limb hanging from the body: its joints, and its main chain from its top to its farthest
// end (the rest are side branches: toes, fingers).
struct Limb {
  int attach = -1;          // the body joint it hangs from
  std::vector<int> joints;  // the whole branch
  std::vector<int> chain;   // top to tip
  double length = 0.0;      // along the chain, from the attach joint
};

Limb limb_below(const Tree& tree, int top, int attach, const glm::dvec3& way,
                const std::vector<char>* blocked = nullptr) {
  Limb limb;
  limb.attach = attach;
  limb.joints = subtree(tree, top, attach, blocked);
  const Hanging h = hang(tree, attach);
  // The end farthest along the bones (a hanging arm's fingertip, not its elbow that sticks
  // out further), ties to the one farther along the limb's way.
  int tip = top;
  double best = -std::numeric_limits<double>::infinity();
  for (const int j : limb.joints) {
    const double score =
        h.depth[std::size_t(j)] + 1e-6 * glm::dot(tree.positions[std::size_t(j)], way);
    if (score > best) best = score, tip = j;
  }
  for (int j = tip; j >= 0 && j != attach; j = h.parent[std::size_t(j)]) limb.chain.push_back(j);
  std::reverse(limb.chain.begin(), limb.chain.end());
  limb.length = h.depth[std::size_t(tip)];
  return limb;
}

// Labels a limb's joints by where the bone each starts lies: for an arm (no `up`) as a
// fraction of the chain from its top (the first joint) to its tip, for a leg as a fraction of
// the drop from the joint it hangs from (the pelvis: some skeletons have no hip joint, their
// leg's top is the knee) to its lowest. Side branches take their chain joint's label.
void label_limb(const Tree& tree, const Limb& limb, const std::array<JointLabel, 3>& parts,
                double first_end, double second_end, std::vector<JointLabel>& labels,
                const glm::dvec3* up = nullptr) {
  const std::vector<int>& chain = limb.chain;
  std::vector<double> along(chain.size(), 0.0);
  if (up) {
    const double top = glm::dot(tree.positions[std::size_t(limb.attach)], *up);
    for (std::size_t k = 0; k < chain.size(); ++k)
      along[k] = top - glm::dot(tree.positions[std::size_t(chain[k])], *up);
  } else {
    for (std::size_t k = 1; k < chain.size(); ++k)
      along[k] = along[k - 1] + tree.length(chain[k - 1], chain[k]);
  }
  const double total = std::max(*std::max_element(along.begin(), along.end()), 1e-12);
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const double middle = k + 1 < chain.size() ? 0.5 * (along[k] + along[k + 1]) : along[k];
    const double share = middle / total;
    labels[std::size_t(chain[k])] = share < first_end    ? parts[0]
                                    : share < second_end ? parts[1]
                                                         : parts[2];
  }
  // Side branches (toes, fingers): the label of the chain joint they leave from.
  const Hanging h = hang(tree, chain.front());
  for (const int j : h.order) {
    if (std::find(limb.joints.begin(), limb.joints.end(), j) == limb.joints.end()) continue;
    if (std::find(chain.begin(), chain.end(), j) != chain.end()) continue;
    const int parent = h.parent[std::size_t(j)];
    if (parent >= 0) labels[std::size_t(j)] = labels[std::size_t(parent)];
  }
}

struct Feet {
  std::vector<std::vector<int>> groups;  // end joints per foot
  std::vector<int> tops;                 // per foot, its leg's top joint
  std::vector<int> attach;               // and the body joint the leg hangs from
};

Feet find_feet(const Skeleton& skeleton, const Tree& tree, const std::vector<double>& height,
               double lowest, double span, double foot_height) {
  const std::size_t n = skeleton.joints.size();
  std::vector<int> children(n, 0);
  for (const Joint& joint : skeleton.joints)
    if (joint.parent >= 0) ++children[std::size_t(joint.parent)];
  std::vector<int> low;
  for (std::size_t j = 0; j < n; ++j)
    if (children[j] == 0 && skeleton.joints[j].parent >= 0 &&
        height[j] - lowest < foot_height * span)
      low.push_back(int(j));
  // The common ancestor of two ends in the stored tree.
  auto ancestors = [&](int j) {
    std::vector<int> up;
    for (; j >= 0; j = skeleton.joints[std::size_t(j)].parent) up.push_back(j);
    return up;
  };
  auto common = [&](int a, int b) {
    const std::vector<int> up = ancestors(a);
    for (int j = b; j >= 0; j = skeleton.joints[std::size_t(j)].parent)
      if (std::find(up.begin(), up.end(), j) != up.end()) return j;
    return -1;
  };
  std::vector<int> group_of(low.size(), -1);
  Feet feet;
  for (std::size_t a = 0; a < low.size(); ++a) {
    if (group_of[a] < 0) {
      group_of[a] = int(feet.groups.size());
      feet.groups.push_back({low[a]});
    }
    for (std::size_t b = a + 1; b < low.size(); ++b) {
      if (group_of[b] >= 0) continue;
      const int c = common(low[a], low[b]);
      if (c >= 0 && height[std::size_t(c)] - lowest < kToeGroupHeight * span) {
        group_of[b] = group_of[a];
        feet.groups[std::size_t(group_of[a])].push_back(low[b]);
      }
    }
  }
  // Each foot climbs to its leg's top: past small spurs, stopping under a junction that holds
  // another foot or anything sizeable, and never above three quarters of the height.
  std::vector<int> foot_of(n, -1);
  for (std::size_t g = 0; g < feet.groups.size(); ++g)
    for (const int end : feet.groups[g]) foot_of[std::size_t(end)] = int(g);
  for (std::size_t g = 0; g < feet.groups.size(); ++g) {
    int j = feet.groups[g][0];
    for (const int end : feet.groups[g]) j = common(j, end);
    for (;;) {
      const int parent = skeleton.joints[std::size_t(j)].parent;
      if (parent < 0 || height[std::size_t(parent)] - lowest > 0.75 * span) break;
      bool holds_more = skeleton.joints[std::size_t(parent)].parent < 0 &&
                        tree.neighbours[std::size_t(parent)].size() > 2;
      for (const int other : tree.neighbours[std::size_t(parent)]) {
        if (other == j || other == skeleton.joints[std::size_t(parent)].parent) continue;
        double reach = 0.0;
        for (const int k : subtree(tree, other, parent)) {
          if (foot_of[std::size_t(k)] >= 0 && foot_of[std::size_t(k)] != int(g)) holds_more = true;
          reach = std::max(reach, tree.length(k, parent));
        }
        if (reach > kSpurLength * span) holds_more = true;
      }
      if (holds_more) break;
      j = parent;
    }
    feet.tops.push_back(j);
    feet.attach.push_back(skeleton.joints[std::size_t(j)].parent);
  }
  return feet;
}

// Which way the figure faces, of +-candidate: the toes, the head's lean, the tail, else the
// convention of the up axis (+Z forward when Y is up, -Y when Z is up).
glm::dvec3 choose_facing(const glm::dvec3& candidate, const glm::dvec3& toes,
                         const glm::dvec3& head_lean, const glm::dvec3& tail_way,
                         const glm::dvec3& up, std::string& from) {
  const double toe = glm::dot(toes, candidate), head = glm::dot(head_lean, candidate),
               tail = glm::dot(tail_way, candidate);
  double sign = 0.0;
  if (std::abs(toe) > 1e-9) {
    sign = toe, from = "toes";
  } else if (std::abs(head) > 1e-9) {
    sign = head, from = "head";
  } else if (std::abs(tail) > 1e-9) {
    sign = -tail, from = "tail";
  } else {
    const glm::dvec3 convention =
        std::abs(up.y) >= std::abs(up.z) ? glm::dvec3(0, 0, 1) : glm::dvec3(0, -1, 0);
    sign = glm::dot(convention, candidate), from = "convention";
  }
  return sign >= 0.0 ? candidate : -candidate;
}

}  // namespace

const char* joint_label_name(JointLabel label) {
  switch (label) {
    case JointLabel::kUnknown:
      return "unknown";
    case JointLabel::kPelvis:
      return "pelvis";
    case JointLabel::kSpine:
      return "spine";
    case JointLabel::kChest:
      return "chest";
    case JointLabel::kNeck:
      return "neck";
    case JointLabel::kHead:
      return "head";
    case JointLabel::kUpperArm:
      return "upper_arm";
    case JointLabel::kForearm:
      return "forearm";
    case JointLabel::kHand:
      return "hand";
    case JointLabel::kThigh:
      return "thigh";
    case JointLabel::kShin:
      return "shin";
    case JointLabel::kFoot:
      return "foot";
    case JointLabel::kTail:
      return "tail";
    case JointLabel::kFrontThigh:
      return "front_thigh";
    case JointLabel::kFrontShin:
      return "front_shin";
    case JointLabel::kFrontFoot:
      return "front_foot";
    case JointLabel::kClavicle:
      return "clavicle";
    case JointLabel::kToe:
      return "toe";
    case JointLabel::kExtra:
      return "extra";
    case JointLabel::kThumb:
      return "thumb";
    case JointLabel::kIndex:
      return "index";
    case JointLabel::kMiddle:
      return "middle";
    case JointLabel::kRing:
      return "ring";
    case JointLabel::kPinky:
      return "pinky";
  }
  return "unknown";
}

std::optional<JointLabel> parse_joint_label(const std::string& name) {
  for (int k = 0; k <= int(JointLabel::kPinky); ++k)
    if (name == joint_label_name(JointLabel(k))) return JointLabel(k);
  return std::nullopt;
}

std::optional<BodySide> parse_body_side(const std::string& name) {
  for (const BodySide side : {BodySide::kCenter, BodySide::kLeft, BodySide::kRight})
    if (name == body_side_name(side)) return side;
  return std::nullopt;
}

std::optional<BodyPlan> parse_body_plan(const std::string& name) {
  for (const BodyPlan plan :
       {BodyPlan::kOther, BodyPlan::kBiped, BodyPlan::kQuadruped, BodyPlan::kMultileg})
    if (name == body_plan_name(plan)) return plan;
  return std::nullopt;
}

bool is_finger_label(JointLabel label) {
  return label == JointLabel::kThumb || label == JointLabel::kIndex ||
         label == JointLabel::kMiddle || label == JointLabel::kRing || label == JointLabel::kPinky;
}

void JointLabels::reset(std::size_t joint_count) {
  labels.assign(joint_count, JointLabel::kUnknown);
  sides.assign(joint_count, BodySide::kCenter);
  segments.assign(joint_count, 0);
  tips.assign(joint_count, 0);
  legs.assign(joint_count, 0);
  extra_of.assign(joint_count, -1);
}

const char* body_side_name(BodySide side) {
  return side == BodySide::kLeft ? "left" : side == BodySide::kRight ? "right" : "center";
}

const char* body_plan_name(BodyPlan plan) {
  switch (plan) {
    case BodyPlan::kBiped:
      return "biped";
    case BodyPlan::kQuadruped:
      return "quadruped";
    case BodyPlan::kMultileg:
      return "multileg";
    case BodyPlan::kOther:
      break;
  }
  return "other";
}

namespace {

// What every plan's labelling starts from: the skeleton as a tree, heights along the up axis,
// and the legs found under it.
struct Body {
  const Tree& tree;
  glm::dvec3 up;
  std::vector<double> height;
  double lowest = 0.0, span = 1.0;
  std::vector<Limb> legs;
  std::vector<char> in_leg;
  glm::dvec3 toes{0.0};  // the feet's last bones, summed along the ground
};

// What a plan's labelling finds besides the labels: the joint the sides are measured from,
// the limbs whose sides are decided whole, and the facing.
struct Found {
  int pelvis = -1;
  std::vector<Limb> paired;  // arms and legs
  glm::dvec3 forward{0.0};
  std::string facing_from;
};

constexpr std::array<JointLabel, 3> kLegParts = {JointLabel::kThigh, JointLabel::kShin,
                                                 JointLabel::kFoot};
constexpr std::array<JointLabel, 3> kFrontLegParts = {
    JointLabel::kFrontThigh, JointLabel::kFrontShin, JointLabel::kFrontFoot};
// Along an arm from the shoulder: the elbow and the wrist as shares of its length, and how far
// past a joint the bone it starts is judged (a joint just short of the elbow starts the
// forearm).
constexpr double kElbowShare = 0.4;
constexpr double kWristShare = 0.75;
constexpr double kBoneReach = 0.1;
// A multileg figure's legs, labelled by where each bone's middle lies along the leg.
constexpr double kLegThighEnd = 0.42;
constexpr double kLegShinEnd = 0.78;
// A head's side branch or continuation thinner than this share of the head's radius, and
// farther from its centre than kHeadReach radii, is no part of the head: a plume, a ponytail.
constexpr double kThinShare = 0.45;
constexpr double kHeadReach = 1.2;
// A biped's low branch is a tail only where its tip stays within this share of the hips'
// half width of the midline and it reaches out at least as far as it hangs down.
constexpr double kTailMidline = 0.6;
// Two legs whose tops lie farther apart than this share of the height are no biped's.
constexpr double kMergedPairSpread = 0.45;
// A biped's fractions, each of the figure's span unless said otherwise:
// the narrowest hips counted (so a figure whose legs meet still has a side to each),
constexpr double kMinHipHalfWidth = 0.02;
// an arm at least this long, and the longer of the two at most kArmPairRatio times the shorter,
constexpr double kMinArmLength = 0.15;
constexpr double kArmPairRatio = 2.0;
// without arms, the chest this share of the way from the pelvis to the head's top,
constexpr double kArmlessChestShare = 0.67;
// a tail starts in this lowest share of the torso, its tip rises at most kTailRise and it is
// at least kMinTailLength long,
constexpr double kTailStartShare = 0.25;
constexpr double kTailRise = 0.1;
constexpr double kMinTailLength = 0.1;
// and a low branch shorter than this is no extra chain (a bump of the skeleton).
constexpr double kMinExtraLength = 0.05;
// How sure a biped's labels are: two feet, and more for a pair of arms and for a head.
constexpr double kBipedConfidence = 0.5;
constexpr double kArmsConfidence = 0.3;
constexpr double kHeadConfidence = 0.2;
// A quadruped's neck ends this share of the way along the limb its head hangs on; how sure its
// labels are: four feet (fewer when legs were lost or merged), and more for a head and a tail.
constexpr double kQuadrupedNeckShare = 0.4;
constexpr double kFourFeetConfidence = 0.7;
constexpr double kFewerFeetConfidence = 0.45;
constexpr double kQuadrupedHeadConfidence = 0.2;
constexpr double kTailConfidence = 0.1;

// Every joint of `joints` an extra chain hanging from `from`.
void mark_extra(JointLabels& out, const std::vector<int>& joints, int from) {
  for (const int j : joints) {
    out.labels[std::size_t(j)] = JointLabel::kExtra;
    out.extra_of[std::size_t(j)] = from;
  }
}

// A leg's foot joints past the first (the ball, the tip) are its toes.
void label_toes(const Limb& leg, std::vector<JointLabel>& labels) {
  const std::vector<int>& chain = leg.chain;
  bool past_foot = false;
  for (const int j : chain) {
    JointLabel& label = labels[std::size_t(j)];
    if (label != JointLabel::kFoot && label != JointLabel::kFrontFoot) continue;
    if (past_foot) label = JointLabel::kToe;
    past_foot = true;
  }
}

// An arm hung from `attach`: its length is measured from where it leaves the chest (the attach
// joint's ball, the chest's thickness), since a skeleton's first arm joint may sit anywhere
// from the collar bone to the elbow; each joint is labelled by the part that holds the point a
// little past it (kBoneReach), so that a sparse chain (shoulder, elbow, fingertip) reads upper
// arm, forearm, hand. A joint inside the chest's ball is still the upper arm: calling it a
// clavicle ties it to a capture's collar bone, and the arm then follows the capture worse
// (on armadillo.off by 2 degrees); templates insert their clavicles where they need them.
void label_arm(const Tree& tree, const Limb& arm, std::vector<JointLabel>& labels) {
  const std::vector<int>& chain = arm.chain;
  const double shoulder = tree.radii[std::size_t(arm.attach)];
  std::vector<double> along(chain.size());
  along[0] = tree.length(arm.attach, chain[0]) - shoulder;
  for (std::size_t k = 1; k < chain.size(); ++k)
    along[k] = along[k - 1] + tree.length(chain[k - 1], chain[k]);
  const double total = std::max(along.back(), 1e-12);
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const double share = along[k] / total + kBoneReach;
    labels[std::size_t(chain[k])] = share < kElbowShare   ? JointLabel::kUpperArm
                                    : share < kWristShare ? JointLabel::kForearm
                                                          : JointLabel::kHand;
  }
  // Side branches (fingers, a thumb the grid kept): the label of the chain joint they leave.
  const Hanging h = hang(tree, arm.attach);
  for (const int j : h.order) {
    if (std::find(arm.joints.begin(), arm.joints.end(), j) == arm.joints.end() ||
        std::find(chain.begin(), chain.end(), j) != chain.end())
      continue;
    labels[std::size_t(j)] = labels[std::size_t(h.parent[std::size_t(j)])];
  }
}

// A biped's head: `chain` runs from the chest up through the neck to the head's top and on into
// what hangs from the top, `neck_end` is the first head joint on it. The widest joint from
// there is the skull's centre; a thin continuation that reaches out from it (a plume, a
// ponytail, antennae) is extra, with what hangs below it.
void label_head(const Tree& tree, const std::vector<int>& chain, std::size_t neck_end,
                JointLabels& out) {
  std::size_t centre = std::min(neck_end, chain.size() - 1);
  for (std::size_t k = neck_end; k < chain.size(); ++k)
    if (tree.radii[std::size_t(chain[k])] > tree.radii[std::size_t(chain[centre])]) centre = k;
  const glm::dvec3 middle = tree.positions[std::size_t(chain[centre])];
  const double radius = tree.radii[std::size_t(chain[centre])];
  auto outside = [&](int j) {
    return tree.radii[std::size_t(j)] < kThinShare * radius &&
           glm::length(tree.positions[std::size_t(j)] - middle) > kHeadReach * radius;
  };
  for (std::size_t k = centre + 1; k < chain.size(); ++k)
    if (outside(chain[k])) {
      std::vector<int> rest(chain.begin() + std::ptrdiff_t(k), chain.end());
      // What hangs below the continuation goes with it.
      std::vector<char> blocked(tree.size(), 0);
      for (std::size_t i = 0; i < k; ++i) blocked[std::size_t(chain[i])] = 1;
      const std::vector<int> below = subtree(tree, chain[k], chain[k - 1], &blocked);
      mark_extra(out, below, chain[k - 1]);
      break;
    }
}

// Biped: the pelvis where the legs meet; the upper body up to the head's top; arms, tails and
// extras along it.
Found label_biped(const Body& body, JointLabels& out) {
  const Tree& tree = body.tree;
  const std::vector<Limb>& legs = body.legs;
  const glm::dvec3& up = body.up;
  const std::vector<double>& height = body.height;
  const double span = body.span;
  Found found;
  const std::vector<int> between = path_between(tree, legs[0].attach, legs[1].attach);
  const int pelvis = between.empty() ? legs[0].attach : between[between.size() / 2];
  found.pelvis = pelvis;
  const glm::dvec3 hips = tree.positions[std::size_t(legs[0].chain.front())] -
                          tree.positions[std::size_t(legs[1].chain.front())];
  const glm::dvec3 across = unit_or(horizontal(hips, up), {1.0, 0.0, 0.0});
  const double hip_half_width =
      std::max(0.5 * glm::length(horizontal(hips, up)), kMinHipHalfWidth * span);
  // The head's top: the highest joint of the upper body, less its distance across the hips
  // from the pelvis, so that a T-posed character's raised hands do not pass for the head (a
  // figure leaning forward keeps its head).
  const Hanging from_pelvis = hang(tree, pelvis);
  const glm::dvec3 base = tree.positions[std::size_t(pelvis)];
  int top = pelvis;
  double best_top = -std::numeric_limits<double>::infinity();
  for (const int j : from_pelvis.order) {
    if (body.in_leg[std::size_t(j)]) continue;
    const double off = std::abs(glm::dot(tree.positions[std::size_t(j)] - base, across));
    const double score = height[std::size_t(j)] - off;
    if (score > best_top) best_top = score, top = j;
  }
  std::vector<int> spine_path;
  for (int j = top; j >= 0; j = from_pelvis.parent[std::size_t(j)]) spine_path.push_back(j);
  std::reverse(spine_path.begin(), spine_path.end());
  // Side branches along that path: arm candidates, tails and extras.
  struct Branch {
    Limb limb;
    std::size_t at;  // index on the path
    double lateral;  // signed, of its farthest joint across the hips
  };
  std::vector<Branch> branches;
  std::vector<char> blocked = body.in_leg;
  for_each_side_branch(
      tree, spine_path, blocked, [&](std::size_t k, int v, int c, const std::vector<int>& joints) {
        double lateral = 0.0;
        for (const int j : joints) {
          const double d = glm::dot(tree.positions[std::size_t(j)] - base, across);
          if (std::abs(d) > std::abs(lateral)) lateral = d;
        }
        const glm::dvec3 out_dir = lateral >= 0.0 ? across : -across;
        branches.push_back({limb_below(tree, c, v, out_dir, &blocked), k, lateral});
      });
  // The arms: two branches above the pelvis on opposite sides, of like length, as far out as
  // can be found.
  double best = 0.0;
  std::pair<int, int> pick{-1, -1};
  for (std::size_t a = 0; a < branches.size(); ++a)
    for (std::size_t b = a + 1; b < branches.size(); ++b) {
      const Branch &p = branches[a], &q = branches[b];
      if (p.at == 0 || q.at == 0 || p.lateral * q.lateral >= 0.0) continue;
      const double shorter = std::min(p.limb.length, q.limb.length),
                   longer = std::max(p.limb.length, q.limb.length);
      if (shorter < kMinArmLength * span || longer > kArmPairRatio * shorter) continue;
      const double score = std::min(std::abs(p.lateral), std::abs(q.lateral));
      if (score > best) best = score, pick = {int(a), int(b)};
    }
  // The chest: where the arms attach; without arms, two thirds of the way to the top.
  std::size_t chest_at = 0;
  std::vector<Limb> arms;
  if (pick.first >= 0) {
    arms = {branches[std::size_t(pick.first)].limb, branches[std::size_t(pick.second)].limb};
    chest_at =
        std::max(branches[std::size_t(pick.first)].at, branches[std::size_t(pick.second)].at);
  } else {
    while (chest_at + 1 < spine_path.size() &&
           from_pelvis.depth[std::size_t(spine_path[chest_at + 1])] <
               kArmlessChestShare * from_pelvis.depth[std::size_t(top)])
      ++chest_at;
  }
  // Low branches: a tail reaches out along the midline; a kilt's panels, a coat's tails and a
  // cape hang down or off to the sides, and are extra.
  const double torso = std::max(from_pelvis.depth[std::size_t(spine_path[chest_at])], 1e-12);
  int tails = 0, extras = 0;
  glm::dvec3 tail_way(0.0);
  for (std::size_t b = 0; b < branches.size(); ++b) {
    if (int(b) == pick.first || int(b) == pick.second || branches[b].at > chest_at) continue;
    const Branch& branch = branches[b];
    const int from = spine_path[branch.at];
    const int tip = branch.limb.chain.back();
    const glm::dvec3 reach = tree.positions[std::size_t(tip)] - tree.positions[std::size_t(from)];
    const double drop = -glm::dot(reach, up), out_far = glm::length(horizontal(reach, up));
    const double off_midline = std::abs(glm::dot(tree.positions[std::size_t(tip)] - base, across));
    const bool low = from_pelvis.depth[std::size_t(from)] <= kTailStartShare * torso;
    const bool not_rising = height[std::size_t(tip)] < height[std::size_t(from)] + kTailRise * span;
    if (low && not_rising && branch.limb.length > kMinTailLength * span &&
        off_midline < kTailMidline * hip_half_width && out_far >= drop) {
      ++tails;
      for (const int j : branch.limb.joints) out.labels[std::size_t(j)] = JointLabel::kTail;
      tail_way += horizontal(reach, up);
    } else if (branch.limb.length > kMinExtraLength * span) {
      ++extras;
      mark_extra(out, branch.limb.joints, from);
    }
  }
  // The torso: pelvis, spine, chest; above the chest the neck, then the head with whatever
  // hangs from it (ears, a snout).
  const double chest_depth = from_pelvis.depth[std::size_t(spine_path[chest_at])];
  const double head_depth = from_pelvis.depth[std::size_t(top)] - chest_depth;
  std::size_t neck_end = spine_path.size();
  for (std::size_t k = 0; k < spine_path.size(); ++k) {
    const int j = spine_path[k];
    JointLabel label = JointLabel::kSpine;
    if (k == 0) {
      label = JointLabel::kPelvis;
    } else if (k == chest_at) {
      label = JointLabel::kChest;
    } else if (k > chest_at) {
      const bool neck = from_pelvis.depth[std::size_t(j)] - chest_depth < kNeckShare * head_depth;
      // Two joints above the chest are a neck and a head, however the lengths fall.
      const bool last = k + 1 == spine_path.size();
      label =
          (neck && !last) || (k == chest_at + 1 && !last) ? JointLabel::kNeck : JointLabel::kHead;
    }
    if (label == JointLabel::kHead && neck_end == spine_path.size()) neck_end = k;
    out.labels[std::size_t(j)] = label;
  }
  for (const Branch& branch : branches)
    if (branch.at > chest_at && int(&branch - branches.data()) != pick.first &&
        int(&branch - branches.data()) != pick.second)
      for (const int j : branch.limb.joints) out.labels[std::size_t(j)] = JointLabel::kHead;
  if (neck_end < spine_path.size()) {
    // The head's chain goes on into the branches above the top (a plume's end, hair).
    std::vector<int> head_chain(spine_path.begin() + std::ptrdiff_t(chest_at), spine_path.end());
    for (const Branch& branch : branches)
      if (branch.at + 1 == spine_path.size())
        head_chain.insert(head_chain.end(), branch.limb.chain.begin(), branch.limb.chain.end());
    label_head(tree, head_chain, neck_end - chest_at, out);
    for (const Branch& branch : branches)
      if (branch.at > chest_at && branch.at + 1 < spine_path.size() &&
          int(&branch - branches.data()) != pick.first &&
          int(&branch - branches.data()) != pick.second) {
        // A long thin branch off the head or neck (hair, a cape's strap) is extra.
        const double head_radius = tree.radii[std::size_t(spine_path[neck_end])];
        bool thin = true;
        for (const int j : branch.limb.joints)
          thin = thin && tree.radii[std::size_t(j)] < kThinShare * head_radius;
        if (thin && branch.limb.length > kHeadReach * head_radius)
          mark_extra(out, branch.limb.joints, spine_path[branch.at]);
      }
  }
  const glm::dvec3 head_lean = horizontal(
      tree.positions[std::size_t(top)] - tree.positions[std::size_t(spine_path[chest_at])], up);
  for (const Limb& arm : arms) label_arm(tree, arm, out.labels);
  for (const Limb& leg : legs) {
    label_limb(tree, leg, kLegParts, kThighEnd, kShinEnd, out.labels, &up);
    label_toes(leg, out.labels);
  }
  const glm::dvec3 candidate = unit_or(glm::cross(up, across), {0.0, 0.0, 1.0});
  found.forward = choose_facing(candidate, body.toes, head_lean, tail_way, up, found.facing_from);
  found.paired = legs;
  found.paired.insert(found.paired.end(), arms.begin(), arms.end());
  out.confidence = kBipedConfidence + (arms.empty() ? 0.0 : kArmsConfidence) +
                   (neck_end < spine_path.size() ? kHeadConfidence : 0.0);
  out.reason = "two feet; " + std::string(arms.empty() ? "no pair of arms" : "two arms") +
               (tails == 0 ? "" : ", a tail") +
               (extras == 0 ? "" : ", " + std::to_string(extras) + " extra chains");
  return found;
}

// Quadruped (three feet are a quadruped whose skeleton lost a leg): the legs pair up by their
// nearest common ancestors; the pair whose end of the body carries more of the rest (head,
// neck, trunk, ears) is the front.
Found label_quadruped(const Body& body, JointLabels& out) {
  const Tree& tree = body.tree;
  const std::vector<Limb>& legs = body.legs;
  const glm::dvec3& up = body.up;
  Found found;
  // Three feet are a quadruped whose skeleton lost a leg: the two that pair best, and the third
  // alone as the other end's pair. Two are a quadruped whose legs merged in pairs (front legs
  // that touch, hind legs that touch): each is its end's pair.
  const std::vector<std::array<int, 4>> pairings =
      legs.size() == 4   ? std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}}
      : legs.size() == 3 ? std::vector<std::array<int, 4>>{{0, 1, 2, 2}, {0, 2, 1, 1}, {1, 2, 0, 0}}
                         : std::vector<std::array<int, 4>>{{0, 0, 1, 1}};
  double best = std::numeric_limits<double>::infinity();
  std::array<int, 4> chosen = pairings[0];
  auto tree_distance = [&](int a, int b) {
    const std::vector<int> path = path_between(tree, a, b);
    double length = 0.0;
    for (std::size_t k = 1; k < path.size(); ++k) length += tree.length(path[k - 1], path[k]);
    return path.empty() ? std::numeric_limits<double>::infinity() : length;
  };
  for (const auto& p : pairings) {
    const double cost =
        tree_distance(legs[std::size_t(p[0])].attach, legs[std::size_t(p[1])].attach) +
        tree_distance(legs[std::size_t(p[2])].attach, legs[std::size_t(p[3])].attach);
    if (cost < best) best = cost, chosen = p;
  }
  // Each pair's girdle: the joint on its path nearest the other pair.
  auto girdle = [&](int a, int b, int other) {
    const std::vector<int> path = path_between(tree, a, b);
    int nearest = a;
    double d = std::numeric_limits<double>::infinity();
    for (const int j : path)
      if (const double e = tree_distance(j, other); e < d) d = e, nearest = j;
    return nearest;
  };
  const int g0 = girdle(legs[std::size_t(chosen[0])].attach, legs[std::size_t(chosen[1])].attach,
                        legs[std::size_t(chosen[2])].attach);
  const int g1 = girdle(legs[std::size_t(chosen[2])].attach, legs[std::size_t(chosen[3])].attach,
                        legs[std::size_t(chosen[0])].attach);
  const std::vector<int> spine = path_between(tree, g0, g1);
  // What hangs off the spine (head, tail, ears), weighed by volume, counted to the nearer end.
  double weight[2] = {0.0, 0.0};
  std::vector<std::pair<Limb, int>> hanging;  // limb, the end it counts to
  std::vector<char> blocked = body.in_leg;
  for_each_side_branch(
      tree, spine, blocked, [&](std::size_t k, int v, int c, const std::vector<int>& joints) {
        double volume = 0.0;
        for (const int j : joints) volume += std::pow(tree.radii[std::size_t(j)], 3.0);
        const int end = 2 * k < spine.size() ? 0 : 1;
        weight[end] += volume;
        const glm::dvec3 away =
            unit_or(tree.positions[std::size_t(c)] - tree.positions[std::size_t(v)], up);
        hanging.push_back({limb_below(tree, c, v, away, &blocked), end});
      });
  const int front_end = weight[0] >= weight[1] ? 0 : 1;
  const int front = front_end == 0 ? g0 : g1, hind = front_end == 0 ? g1 : g0;
  found.pelvis = hind;
  for (const int j : spine) out.labels[std::size_t(j)] = JointLabel::kSpine;
  out.labels[std::size_t(hind)] = JointLabel::kPelvis;
  out.labels[std::size_t(front)] = JointLabel::kChest;
  // The heaviest limb at the front end is the neck and head; at the hind end, the tail. The
  // rest is extra (a saddle's straps, a rider's props) unless it hangs from the head.
  int head_limb = -1, tail_limb = -1;
  double head_volume = 0.0, tail_volume = 0.0;
  for (std::size_t h = 0; h < hanging.size(); ++h) {
    double volume = 0.0;
    for (const int j : hanging[h].first.joints) volume += std::pow(tree.radii[std::size_t(j)], 3.0);
    if (hanging[h].second == front_end && volume > head_volume)
      head_volume = volume, head_limb = int(h);
    if (hanging[h].second != front_end && volume > tail_volume)
      tail_volume = volume, tail_limb = int(h);
  }
  if (head_limb >= 0) {
    const Limb& head = hanging[std::size_t(head_limb)].first;
    for (const int j : head.joints) out.labels[std::size_t(j)] = JointLabel::kHead;
    label_limb(tree, head, {JointLabel::kNeck, JointLabel::kHead, JointLabel::kHead},
               kQuadrupedNeckShare, kQuadrupedNeckShare, out.labels);
  }
  if (tail_limb >= 0)
    for (const int j : hanging[std::size_t(tail_limb)].first.joints)
      out.labels[std::size_t(j)] = JointLabel::kTail;
  for (std::size_t h = 0; h < hanging.size(); ++h)
    if (int(h) != head_limb && int(h) != tail_limb &&
        hanging[h].first.length > kMinExtraLength * body.span)
      mark_extra(out, hanging[h].first.joints, hanging[h].first.attach);
  for (int k = 0; k < 4; ++k) {
    const Limb& leg = legs[std::size_t(chosen[std::size_t(k)])];
    const bool front_leg = (k < 2) == (front_end == 0);
    label_limb(tree, leg, front_leg ? kFrontLegParts : kLegParts, kThighEnd, kShinEnd, out.labels,
               &up);
    label_toes(leg, out.labels);
  }
  found.forward = unit_or(
      horizontal(tree.positions[std::size_t(front)] - tree.positions[std::size_t(hind)], up),
      {0.0, 0.0, 1.0});
  found.facing_from = "head";
  // A merged pair stands on the midline: its side is its own joints' place.
  if (legs.size() > 2) found.paired = legs;
  out.confidence = (legs.size() == 4 ? kFourFeetConfidence : kFewerFeetConfidence) +
                   (head_limb >= 0 ? kQuadrupedHeadConfidence : 0.0) +
                   (tail_limb >= 0 ? kTailConfidence : 0.0);
  out.reason = legs.size() == 4   ? "four feet; the front carries the head"
               : legs.size() == 3 ? "three feet, a leg missing; the front carries the head"
                                  : "two feet, one behind the other (legs merged in pairs); the "
                                    "front carries the head";
  return found;
}

// Many legs (spiders, insects, centipedes): the body's long axis is the line the legs' tops
// spread along; its end that carries more of the rest (the head) is the front. Legs are
// numbered front to back on each side, and labelled along their length as arms are: a
// spider's leg rises to its knee before it falls to the ground.
Found label_multileg(const Body& standing, JointLabels& out) {
  const Tree& tree = standing.tree;
  const glm::dvec3& up = standing.up;
  Found found;
  // A leg climbs from its foot only to where it is highest; a spider's rises from the body to
  // its knee first. Each leg takes the chain above it, up to the junction it leaves the body at.
  Body body = standing;
  for (Limb& leg : body.legs) {
    int top = leg.chain.front(), attach = leg.attach;
    while (tree.neighbours[std::size_t(attach)].size() == 2 && !body.in_leg[std::size_t(attach)]) {
      const std::vector<int>& next = tree.neighbours[std::size_t(attach)];
      const int above = next[0] == top ? next[1] : next[0];
      top = attach, attach = above;
    }
    leg = limb_below(tree, top, attach, -up);
    for (const int j : leg.joints) body.in_leg[std::size_t(j)] = 1;
  }
  // The body's axis: the line across whose vertical plane the legs' tops mirror best (legs
  // come in left and right pairs).
  glm::dvec3 mean(0.0);
  for (const Limb& leg : body.legs) mean += tree.positions[std::size_t(leg.chain.front())];
  mean /= double(body.legs.size());
  const glm::dvec3 e1 = unit_or(horizontal({1.0, 0.0, 0.0}, up), horizontal({0.0, 0.0, 1.0}, up));
  const glm::dvec3 e2 = glm::cross(up, e1);
  glm::dvec3 axis = e1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 180; ++step) {
    const double angle = step * 3.14159265358979 / 180.0;
    const glm::dvec3 d = std::cos(angle) * e1 + std::sin(angle) * e2;
    const glm::dvec3 normal = glm::cross(up, d);
    double cost = 0.0;
    for (const Limb& a : body.legs) {
      const glm::dvec3 p = horizontal(tree.positions[std::size_t(a.chain.front())] - mean, up);
      const glm::dvec3 mirrored = p - 2.0 * glm::dot(p, normal) * normal;
      double nearest = std::numeric_limits<double>::infinity();
      for (const Limb& b : body.legs)
        if (&a != &b)
          nearest = std::min(
              nearest,
              glm::length(horizontal(tree.positions[std::size_t(b.chain.front())] - mean, up) -
                          mirrored));
      cost += nearest;
    }
    if (cost < best_cost - 1e-12) best_cost = cost, axis = d;
  }
  // The front: legs carry the fore body, and what the body holds beyond them is mostly behind
  // (a spider's or an insect's abdomen is larger than its head), so the end with less volume
  // past the legs' span is the front; where neither end holds more, the body's own ends (a
  // head, palps, antennae: ends that are no leg) point ahead.
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const Limb& leg : body.legs) {
    const double t = glm::dot(tree.positions[std::size_t(leg.chain.front())] - mean, axis);
    first = std::min(first, t), last = std::max(last, t);
  }
  double beyond_ahead = 0.0, beyond_behind = 0.0;
  glm::dvec3 ends(0.0);
  for (std::size_t j = 0; j < tree.size(); ++j) {
    if (body.in_leg[j]) continue;
    const double t = glm::dot(tree.positions[j] - mean, axis),
                 volume = std::pow(tree.radii[j], 3.0);
    if (t > last) beyond_ahead += volume;
    if (t < first) beyond_behind += volume;
    if (tree.neighbours[j].size() == 1) ends += tree.positions[j] - mean;
  }
  const double total = beyond_ahead + beyond_behind;
  double ahead = total > 0.0 && std::abs(beyond_ahead - beyond_behind) > 0.2 * total
                     ? beyond_behind - beyond_ahead
                     : glm::dot(ends, axis);
  if (ahead < 0.0) axis = -axis;
  found.forward = axis;
  found.facing_from = "head";
  // The root joint of the body nearest the legs' middle stands for the pelvis.
  int centre = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < tree.size(); ++j) {
    if (body.in_leg[j]) continue;
    const double d = glm::length(tree.positions[j] - mean);
    if (d < nearest) nearest = d, centre = int(j);
  }
  found.pelvis = centre;
  const glm::dvec3 left = unit_or(glm::cross(up, axis), {1.0, 0.0, 0.0});
  std::vector<std::pair<double, std::size_t>> order[2];  // per side: along the axis, leg
  for (std::size_t l = 0; l < body.legs.size(); ++l) {
    const glm::dvec3 top = tree.positions[std::size_t(body.legs[l].chain.front())] - mean;
    order[glm::dot(top, left) >= 0.0 ? 0 : 1].push_back({-glm::dot(top, axis), l});
  }
  for (auto& side : order) {
    std::sort(side.begin(), side.end());
    for (std::size_t rank = 0; rank < side.size(); ++rank) {
      const Limb& leg = body.legs[side[rank].second];
      label_limb(tree, leg, kLegParts, kLegThighEnd, kLegShinEnd, out.labels);
      label_toes(leg, out.labels);
      for (const int j : leg.joints) out.legs[std::size_t(j)] = int(rank) + 1;
    }
  }
  for (std::size_t j = 0; j < tree.size(); ++j)
    if (!body.in_leg[j]) out.labels[j] = JointLabel::kSpine;
  if (centre >= 0) out.labels[std::size_t(centre)] = JointLabel::kPelvis;
  // The body's joint farthest ahead is the head.
  int head = -1;
  double front_most = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < tree.size(); ++j)
    if (!body.in_leg[j] && glm::dot(tree.positions[j] - mean, axis) > front_most)
      front_most = glm::dot(tree.positions[j] - mean, axis), head = int(j);
  if (head >= 0 && head != centre) out.labels[std::size_t(head)] = JointLabel::kHead;
  found.paired = body.legs;
  out.confidence = std::min(1.0, 0.4 + 0.075 * double(body.legs.size()));
  out.reason = std::to_string(body.legs.size()) + " feet; numbered from the head's end";
  return found;
}

}  // namespace

JointLabels label_joints(const Skeleton& skeleton, const JointLabelParams& params) {
  const std::size_t n = skeleton.joints.size();
  JointLabels out;
  out.reset(n);
  if (n < 3) {
    out.reason = "too few joints to tell a body plan";
    return out;
  }
  const Tree tree(skeleton);
  Body body{tree, unit_or(params.up, {0.0, 1.0, 0.0}), std::vector<double>(n), 0.0, 1.0, {}, {}};
  const glm::dvec3 up = body.up;
  for (std::size_t j = 0; j < n; ++j) body.height[j] = glm::dot(tree.positions[j], up);
  body.lowest = *std::min_element(body.height.begin(), body.height.end());
  body.span =
      std::max(*std::max_element(body.height.begin(), body.height.end()) - body.lowest, 1e-12);

  // A foot may be lifted (a step, a raised paw): when the ends near the ground make neither two
  // nor four feet, ends up to twice as high are taken too.
  Feet feet = find_feet(skeleton, tree, body.height, body.lowest, body.span, kFootHeight);
  if (feet.tops.size() != 2 && feet.tops.size() != 4) {
    Feet higher = find_feet(skeleton, tree, body.height, body.lowest, body.span, 2.0 * kFootHeight);
    if (higher.tops.size() == 2 || higher.tops.size() == 4) feet = std::move(higher);
  }
  for (std::size_t g = 0; g < feet.tops.size(); ++g) {
    if (feet.attach[g] < 0) continue;
    body.legs.push_back(limb_below(tree, feet.tops[g], feet.attach[g], -up));
  }
  body.in_leg.assign(n, 0);
  for (const Limb& leg : body.legs)
    for (const int j : leg.joints) body.in_leg[std::size_t(j)] = 1;
  // Toes: the last bone of each leg's chain, along the ground.
  for (const Limb& leg : body.legs)
    if (leg.chain.size() >= 2)
      body.toes += horizontal(tree.positions[std::size_t(leg.chain.back())] -
                                  tree.positions[std::size_t(leg.chain[leg.chain.size() - 2])],
                              up);

  // Two feet far apart along the body, not side by side, are a quadruped's merged pairs of
  // legs: a biped's hips are narrow beside its height.
  bool merged_pairs = false;
  if (body.legs.size() == 2) {
    const glm::dvec3 hips = tree.positions[std::size_t(body.legs[0].chain.front())] -
                            tree.positions[std::size_t(body.legs[1].chain.front())];
    merged_pairs = glm::length(horizontal(hips, up)) > kMergedPairSpread * body.span;
  }
  Found found;
  if (body.legs.size() == 2 && !merged_pairs) {
    out.plan = BodyPlan::kBiped;
    found = label_biped(body, out);
  } else if (body.legs.size() >= 2 && body.legs.size() <= 4) {
    out.plan = BodyPlan::kQuadruped;
    found = label_quadruped(body, out);
  } else if (body.legs.size() >= 5) {
    out.plan = BodyPlan::kMultileg;
    found = label_multileg(body, out);
  } else {
    out.reason = std::to_string(body.legs.size()) + " feet found: no body plan stands on them";
    return out;
  }
  out.forward = params.flip_sides ? -found.forward : found.forward;
  out.facing_from = found.facing_from;
  out.left = unit_or(glm::cross(up, out.forward), {1.0, 0.0, 0.0});

  // Sides: a whole arm or leg by its farthest joint across the body; other joints off the
  // midline by their own place.
  const glm::dvec3 centre = tree.positions[std::size_t(found.pelvis)];
  auto side_of = [&](const glm::dvec3& p) {
    const double d = glm::dot(p - centre, out.left);
    return std::abs(d) < kCentreBand * body.span ? BodySide::kCenter
           : d > 0                               ? BodySide::kLeft
                                                 : BodySide::kRight;
  };
  for (std::size_t j = 0; j < n; ++j) {
    const JointLabel label = out.labels[j];
    const bool midline = label == JointLabel::kPelvis || label == JointLabel::kSpine ||
                         label == JointLabel::kChest || label == JointLabel::kNeck ||
                         label == JointLabel::kHead || label == JointLabel::kTail;
    out.sides[j] = midline ? BodySide::kCenter : side_of(tree.positions[j]);
  }
  for (const Limb& limb : found.paired) {
    double farthest = 0.0;
    for (const int j : limb.joints) {
      const double d = glm::dot(tree.positions[std::size_t(j)] - centre, out.left);
      if (std::abs(d) > std::abs(farthest)) farthest = d;
    }
    for (const int j : limb.joints)
      if (out.labels[std::size_t(j)] != JointLabel::kExtra)
        out.sides[std::size_t(j)] = farthest >= 0.0 ? BodySide::kLeft : BodySide::kRight;
  }
  return out;
}

UpAxisChoice choose_up_axis_by_labels(const Skeleton& skeleton, const UpAxisChoice& guess) {
  if (guess.source != "shape") return guess;
  const UpAxis other = guess.axis == UpAxis::kY ? UpAxis::kZ : UpAxis::kY;
  const JointLabels kept = label_joints(skeleton, {up_vector(guess.axis), false});
  const JointLabels turned = label_joints(skeleton, {up_vector(other), false});
  // A clear margin: both axes often give some plan, and the shape's guess saw the feet.
  constexpr double kMargin = 0.15;
  if (turned.confidence <= kept.confidence + kMargin) return guess;
  auto plan_text = [](const JointLabels& l, UpAxis axis) {
    char confidence[16];
    std::snprintf(confidence, sizeof confidence, "%.2f", l.confidence);
    return std::string(body_plan_name(l.plan)) + " on " + std::string(up_axis_name(axis)) +
           " (confidence " + confidence + ")";
  };
  return {other, "labels",
          "the skeleton stands as a " + plan_text(turned, other) + ", not a " +
              plan_text(kept, guess.axis) + " as the shape suggested (" + guess.evidence + ")"};
}

const std::vector<std::string>& joint_name_presets() {
  static const std::vector<std::string> kPresets = {"generic", "labels", "mixamo"};
  return kPresets;
}

std::vector<std::string> preset_joint_names(const Skeleton& skeleton, const JointLabels& labels,
                                            const std::string& preset) {
  const std::size_t n = skeleton.joints.size();
  std::vector<std::string> names(n);
  for (std::size_t j = 0; j < n; ++j) names[j] = skeleton.joints[j].name;
  if (preset == "generic") return names;
  if (preset != "labels" && preset != "mixamo")
    throw Error(ErrorKind::kUsage,
                "joint names take generic, labels or mixamo, not '" + preset + "'");
  // left_thigh, left_leg2_thigh (a multileg's second leg), left_index_1 (a finger's knuckle),
  // pelvis_extra (a chain hanging from the pelvis).
  auto plain_name = [&](std::size_t j) {
    const BodySide side = labels.sides[j];
    std::string name = side == BodySide::kCenter ? "" : std::string(body_side_name(side)) + "_";
    if (j < labels.legs.size() && labels.legs[j] > 0)
      name += "leg" + std::to_string(labels.legs[j]) + "_";
    name += joint_label_name(labels.labels[j]);
    if (j < labels.segments.size() && labels.segments[j] > 0)
      name += "_" + std::to_string(labels.segments[j]);
    return name;
  };
  auto label_name = [&](std::size_t j) {
    if (labels.labels[j] != JointLabel::kExtra) return plain_name(j);
    const int from = j < labels.extra_of.size() ? labels.extra_of[j] : -1;
    return (from >= 0 && labels.labels[std::size_t(from)] != JointLabel::kExtra
                ? plain_name(std::size_t(from)) + "_"
                : std::string()) +
           "extra";
  };
  // Mixamo's humanoid names for the first joints (parents first) of each label and side; the
  // bones of one part after the first keep their label names.
  std::map<std::string, std::vector<std::string>> mixamo = {
      {"pelvis", {"Hips"}},
      {"spine", {"Spine", "Spine1"}},
      {"chest", {"Spine2"}},
      {"neck", {"Neck"}},
      {"head", {"Head"}},
      {"left_upper_arm", {"LeftArm"}},
      {"left_forearm", {"LeftForeArm"}},
      {"left_hand", {"LeftHand"}},
      {"right_upper_arm", {"RightArm"}},
      {"right_forearm", {"RightForeArm"}},
      {"right_hand", {"RightHand"}},
      {"left_thigh", {"LeftUpLeg"}},
      {"left_shin", {"LeftLeg"}},
      {"left_foot", {"LeftFoot"}},
      {"left_toe", {"LeftToeBase"}},
      {"left_clavicle", {"LeftShoulder"}},
      {"right_thigh", {"RightUpLeg"}},
      {"right_shin", {"RightLeg"}},
      {"right_foot", {"RightFoot"}},
      {"right_toe", {"RightToeBase"}},
      {"right_clavicle", {"RightShoulder"}},
  };
  for (const char* side : {"left", "right"})
    for (const char* finger : {"thumb", "index", "middle", "ring", "pinky"}) {
      std::string word = finger;
      word[0] = char(std::toupper(word[0]));
      for (int segment = 1; segment <= 3; ++segment)
        mixamo[std::string(side) + "_" + finger + "_" + std::to_string(segment)] = {
            std::string(side[0] == 'l' ? "Left" : "Right") + "Hand" + word +
            std::to_string(segment)};
    }
  const bool humanoid = preset == "mixamo" && labels.plan == BodyPlan::kBiped;
  std::map<std::string, int> used;
  std::set<std::string> taken;
  for (std::size_t j = 0; j < n; ++j) {
    if (labels.labels[j] == JointLabel::kUnknown) continue;  // ours says more than "unknown"
    const std::string base = label_name(j);
    const int count = used[base]++;
    std::string name;
    if (humanoid) {
      const auto found = mixamo.find(base);
      if (found != mixamo.end() && std::size_t(count) < found->second.size())
        name = "mixamorig:" + found->second[std::size_t(count)];
    }
    if (name.empty()) name = count == 0 ? base : base + "_" + std::to_string(count + 1);
    names[j] = name;
  }
  // Keep every name unique: a generic name that a label name now repeats gets a suffix.
  for (std::size_t j = 0; j < n; ++j) {
    std::string name = names[j];
    for (int k = 2; taken.count(name); ++k) name = names[j] + "_" + std::to_string(k);
    names[j] = name;
    taken.insert(name);
  }
  return names;
}

}  // namespace a3d
