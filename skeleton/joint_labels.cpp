#include "skeleton/joint_labels.h"

#include <algorithm>
#include <array>
#include <cmath>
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

JointLabels label_joints(const Skeleton& skeleton, const JointLabelParams& params) {
  const std::size_t n = skeleton.joints.size();
  JointLabels out;
  out.reset(n);
  if (n < 3) {
    out.reason = "too few joints to tell a body plan";
    return out;
  }
  const glm::dvec3 up = unit_or(params.up, {0.0, 1.0, 0.0});
  const Tree tree(skeleton);
  std::vector<double> height(n);
  for (std::size_t j = 0; j < n; ++j) height[j] = glm::dot(tree.positions[j], up);
  const double lowest = *std::min_element(height.begin(), height.end());
  const double span = std::max(*std::max_element(height.begin(), height.end()) - lowest, 1e-12);

  // A foot may be lifted (a step, a raised paw): when the ends near the ground make neither two
  // nor four feet, ends up to twice as high are taken too.
  Feet feet = find_feet(skeleton, tree, height, lowest, span, kFootHeight);
  if (feet.tops.size() != 2 && feet.tops.size() != 4) {
    Feet higher = find_feet(skeleton, tree, height, lowest, span, 2.0 * kFootHeight);
    if (higher.tops.size() == 2 || higher.tops.size() == 4) feet = std::move(higher);
  }
  std::vector<Limb> legs;
  for (std::size_t g = 0; g < feet.tops.size(); ++g) {
    if (feet.attach[g] < 0) continue;
    legs.push_back(limb_below(tree, feet.tops[g], feet.attach[g], -up));
  }
  std::vector<char> in_leg(n, 0);
  for (const Limb& leg : legs)
    for (const int j : leg.joints) in_leg[std::size_t(j)] = 1;
  // Toes: the last bone of each leg's chain, along the ground.
  glm::dvec3 toes(0.0);
  for (const Limb& leg : legs)
    if (leg.chain.size() >= 2)
      toes += horizontal(tree.positions[std::size_t(leg.chain.back())] -
                             tree.positions[std::size_t(leg.chain[leg.chain.size() - 2])],
                         up);

  std::vector<Limb> arms;
  int chest = -1, pelvis = -1;
  std::vector<int> spine_path;  // the pelvis to the head's top (biped) or to the chest (quadruped)
  glm::dvec3 head_lean(0.0), tail_way(0.0), across(0.0);
  std::vector<int> tails;
  if (legs.size() == 2) {
    out.plan = BodyPlan::kBiped;
    const std::vector<int> between = path_between(tree, legs[0].attach, legs[1].attach);
    pelvis = between.empty() ? legs[0].attach : between[between.size() / 2];
    across = unit_or(horizontal(tree.positions[std::size_t(legs[0].chain.front())] -
                                    tree.positions[std::size_t(legs[1].chain.front())],
                                up),
                     {1.0, 0.0, 0.0});
    // The upper body: the branch from the pelvis that reaches highest.
    const Hanging from_pelvis = hang(tree, pelvis);
    int top = pelvis;
    for (const int j : from_pelvis.order)
      if (!in_leg[std::size_t(j)] && height[std::size_t(j)] > height[std::size_t(top)]) top = j;
    for (int j = top; j >= 0; j = from_pelvis.parent[std::size_t(j)]) spine_path.push_back(j);
    std::reverse(spine_path.begin(), spine_path.end());
    // Side branches along that path: arm candidates and tails.
    struct Branch {
      Limb limb;
      std::size_t at;  // index on the path
      double lateral;  // signed, of its farthest joint across the hips
    };
    std::vector<Branch> branches;
    std::vector<char> blocked = in_leg;
    for_each_side_branch(
        tree, spine_path, blocked,
        [&](std::size_t k, int v, int c, const std::vector<int>& joints) {
          double lateral = 0.0;
          for (const int j : joints) {
            const double d = glm::dot(
                tree.positions[std::size_t(j)] - tree.positions[std::size_t(pelvis)], across);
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
        if (shorter < 0.15 * span || longer > 2.0 * shorter) continue;
        const double score = std::min(std::abs(p.lateral), std::abs(q.lateral));
        if (score > best) best = score, pick = {int(a), int(b)};
      }
    // The chest: where the arms attach; without arms, two thirds of the way to the top.
    std::size_t chest_at = 0;
    if (pick.first >= 0) {
      arms = {branches[std::size_t(pick.first)].limb, branches[std::size_t(pick.second)].limb};
      chest_at =
          std::max(branches[std::size_t(pick.first)].at, branches[std::size_t(pick.second)].at);
    } else {
      while (chest_at + 1 < spine_path.size() &&
             from_pelvis.depth[std::size_t(spine_path[chest_at + 1])] <
                 0.67 * from_pelvis.depth[std::size_t(top)])
        ++chest_at;
    }
    chest = spine_path[chest_at];
    // Tails: other branches leaving in the lower quarter of the torso, not reaching upwards.
    const double torso = std::max(from_pelvis.depth[std::size_t(chest >= 0 ? chest : top)], 1e-12);
    for (std::size_t b = 0; b < branches.size(); ++b) {
      if (int(b) == pick.first || int(b) == pick.second) continue;
      const Branch& branch = branches[b];
      const double at = from_pelvis.depth[std::size_t(spine_path[branch.at])];
      const int tip = branch.limb.chain.back();
      if (at <= 0.25 * torso &&
          height[std::size_t(tip)] < height[std::size_t(spine_path[branch.at])] + 0.1 * span &&
          branch.limb.length > 0.1 * span) {
        tails.push_back(int(b));
        for (const int j : branch.limb.joints) out.labels[std::size_t(j)] = JointLabel::kTail;
        tail_way +=
            horizontal(tree.positions[std::size_t(tip)] - tree.positions[std::size_t(pelvis)], up);
      }
    }
    // The torso: pelvis, spine, chest; above the chest the neck, then the head with whatever
    // hangs from it (ears, a snout).
    const double chest_depth = from_pelvis.depth[std::size_t(spine_path[chest_at])];
    const double head_depth = from_pelvis.depth[std::size_t(top)] - chest_depth;
    for (std::size_t k = 0; k < spine_path.size(); ++k) {
      const int j = spine_path[k];
      JointLabel label = JointLabel::kSpine;
      if (k == 0)
        label = JointLabel::kPelvis;
      else if (k == chest_at)
        label = JointLabel::kChest;
      else if (k > chest_at)
        label = from_pelvis.depth[std::size_t(j)] - chest_depth < kNeckShare * head_depth
                    ? JointLabel::kNeck
                    : JointLabel::kHead;
      out.labels[std::size_t(j)] = label;
    }
    for (const Branch& branch : branches)
      if (branch.at > chest_at)
        for (const int j : branch.limb.joints) out.labels[std::size_t(j)] = JointLabel::kHead;
    head_lean = horizontal(
        tree.positions[std::size_t(top)] - tree.positions[std::size_t(spine_path[chest_at])], up);
    for (const Limb& arm : arms)
      label_limb(tree, arm, {JointLabel::kUpperArm, JointLabel::kForearm, JointLabel::kHand}, 0.42,
                 0.78, out.labels);
    for (const Limb& leg : legs)
      label_limb(tree, leg, {JointLabel::kThigh, JointLabel::kShin, JointLabel::kFoot}, kThighEnd,
                 kShinEnd, out.labels, &up);
    const glm::dvec3 candidate = unit_or(glm::cross(up, across), {0.0, 0.0, 1.0});
    out.forward = choose_facing(candidate, toes, head_lean, tail_way, up, out.facing_from);
    out.reason = "two feet; " + std::string(arms.empty() ? "no pair of arms" : "two arms") +
                 (tails.empty() ? "" : ", a tail");
  } else if (legs.size() == 4 || legs.size() == 3) {
    out.plan = BodyPlan::kQuadruped;
    // Pair the legs so that the two of each pair hang closest together. Three feet are a
    // quadruped whose skeleton lost a leg (the pipeline merged it, or it is lifted too high):
    // the two that pair best, and the third alone as the other end's pair.
    const std::vector<std::array<int, 4>> pairings =
        legs.size() == 4
            ? std::vector<std::array<int, 4>>{{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}}
            : std::vector<std::array<int, 4>>{{0, 1, 2, 2}, {0, 2, 1, 1}, {1, 2, 0, 0}};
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
    std::vector<char> blocked = in_leg;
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
    pelvis = hind;
    chest = front;
    for (const int j : spine) out.labels[std::size_t(j)] = JointLabel::kSpine;
    out.labels[std::size_t(hind)] = JointLabel::kPelvis;
    out.labels[std::size_t(front)] = JointLabel::kChest;
    // The heaviest limb at the front end is the neck and head; at the hind end, the tail.
    int head_limb = -1, tail_limb = -1;
    double head_volume = 0.0, tail_volume = 0.0;
    for (std::size_t h = 0; h < hanging.size(); ++h) {
      double volume = 0.0;
      for (const int j : hanging[h].first.joints)
        volume += std::pow(tree.radii[std::size_t(j)], 3.0);
      if (hanging[h].second == front_end && volume > head_volume)
        head_volume = volume, head_limb = int(h);
      if (hanging[h].second != front_end && volume > tail_volume)
        tail_volume = volume, tail_limb = int(h);
    }
    if (head_limb >= 0) {
      const Limb& head = hanging[std::size_t(head_limb)].first;
      for (const int j : head.joints) out.labels[std::size_t(j)] = JointLabel::kHead;
      label_limb(tree, head, {JointLabel::kNeck, JointLabel::kHead, JointLabel::kHead}, 0.4, 0.4,
                 out.labels);
    }
    if (tail_limb >= 0)
      for (const int j : hanging[std::size_t(tail_limb)].first.joints)
        out.labels[std::size_t(j)] = JointLabel::kTail;
    for (int k = 0; k < 4; ++k) {
      const Limb& leg = legs[std::size_t(chosen[std::size_t(k)])];
      const bool front_leg = (k < 2) == (front_end == 0);
      label_limb(
          tree, leg,
          front_leg
              ? std::array<JointLabel, 3>{JointLabel::kFrontThigh, JointLabel::kFrontShin,
                                          JointLabel::kFrontFoot}
              : std::array<JointLabel, 3>{JointLabel::kThigh, JointLabel::kShin, JointLabel::kFoot},
          kThighEnd, kShinEnd, out.labels, &up);
    }
    out.forward = unit_or(
        horizontal(tree.positions[std::size_t(front)] - tree.positions[std::size_t(hind)], up),
        {0.0, 0.0, 1.0});
    out.facing_from = "head";
    out.reason = legs.size() == 4 ? "four feet; the front carries the head"
                                  : "three feet, a leg missing; the front carries the head";
  } else {
    out.reason = std::to_string(legs.size()) + " feet found: labelled for two or four";
    return out;
  }
  if (params.flip_sides) out.forward = -out.forward;
  out.left = unit_or(glm::cross(up, out.forward), {1.0, 0.0, 0.0});

  // Sides: a whole arm or leg by its farthest joint across the body; other joints off the
  // midline by their own place.
  const glm::dvec3 centre = tree.positions[std::size_t(pelvis)];
  auto side_of = [&](const glm::dvec3& p) {
    const double d = glm::dot(p - centre, out.left);
    return std::abs(d) < kCentreBand * span ? BodySide::kCenter
           : d > 0                          ? BodySide::kLeft
                                            : BodySide::kRight;
  };
  for (std::size_t j = 0; j < n; ++j) {
    const JointLabel label = out.labels[j];
    const bool midline = label == JointLabel::kPelvis || label == JointLabel::kSpine ||
                         label == JointLabel::kChest || label == JointLabel::kNeck ||
                         label == JointLabel::kHead || label == JointLabel::kTail;
    out.sides[j] = midline ? BodySide::kCenter : side_of(tree.positions[j]);
  }
  std::vector<const Limb*> paired;
  for (const Limb& leg : legs) paired.push_back(&leg);
  for (const Limb& arm : arms) paired.push_back(&arm);
  for (const Limb* limb : paired) {
    double farthest = 0.0;
    for (const int j : limb->joints) {
      const double d = glm::dot(tree.positions[std::size_t(j)] - centre, out.left);
      if (std::abs(d) > std::abs(farthest)) farthest = d;
    }
    for (const int j : limb->joints)
      out.sides[std::size_t(j)] = farthest >= 0.0 ? BodySide::kLeft : BodySide::kRight;
  }
  return out;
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
    throw std::invalid_argument("joint names take generic, labels or mixamo, not '" + preset + "'");
  auto label_name = [&](std::size_t j) {
    const BodySide side = labels.sides[j];
    return std::string(side == BodySide::kCenter ? "" : body_side_name(side)) +
           (side == BodySide::kCenter ? "" : "_") + joint_label_name(labels.labels[j]);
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
      {"left_foot", {"LeftFoot", "LeftToeBase"}},
      {"right_thigh", {"RightUpLeg"}},
      {"right_shin", {"RightLeg"}},
      {"right_foot", {"RightFoot", "RightToeBase"}},
  };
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
