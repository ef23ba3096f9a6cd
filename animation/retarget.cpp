#include "animation/retarget.h"

#include "engine/error.h"

#include "animation/pose.h"
#include "engine/lowercase.h"
#include "skeleton/symmetric_eigen.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>

namespace a3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool contains(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

// The capture's rest pose as one of our skeletons (End Sites included), for the labeller.
Skeleton rest_skeleton(const BvhMotion& motion) {
  Skeleton skeleton;
  for (const BvhJoint& joint : motion.joints) {
    Joint j;
    j.name = joint.name;
    j.parent = joint.parent;
    j.position =
        joint.offset +
        (joint.parent >= 0 ? skeleton.joints[std::size_t(joint.parent)].position : glm::dvec3(0.0));
    skeleton.joints.push_back(j);
  }
  // No radii in a capture: a bone's length stands in for its thickness.
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    skeleton.joints[j].radius =
        parent >= 0 ? 0.2 * glm::length(skeleton.joints[j].position -
                                        skeleton.joints[std::size_t(parent)].position)
                    : 0.0;
  }
  return skeleton;
}

// Side and part from a capture joint's name, where the name follows one of the usual
// conventions (CMU's LeftUpLeg and LHipJoint, Mixamo's mixamorig:LeftForeArm, 3ds Max's
// Bip01 L Thigh, simLeftArm). nullopt when the name says nothing.
std::optional<std::pair<JointLabel, BodySide>> label_from_name(const std::string& original) {
  std::string name = original;
  if (const auto colon = name.rfind(':'); colon != std::string::npos) name = name.substr(colon + 1);
  const std::string low = lowercase(name);
  BodySide side = BodySide::kCenter;
  std::string part = low;
  auto strip = [&](const std::string& word, BodySide s) {
    const auto at = part.find(word);
    if (at == std::string::npos) return false;
    part.erase(at, word.size());
    side = s;
    return true;
  };
  if (!strip("left", BodySide::kLeft) && !strip("right", BodySide::kRight)) {
    // A lone L or R: a capital before another capital (LHipJoint, RThumb), or a word of its own
    // (Bip01 L Thigh, thigh_l, thigh.L).
    const bool capital_l = name.size() > 1 && (name[0] == 'L' || name[0] == 'R') &&
                           std::isupper(static_cast<unsigned char>(name[1]));
    if (capital_l) {
      side = name[0] == 'L' ? BodySide::kLeft : BodySide::kRight;
      part = low.substr(1);
    } else {
      // The letter as a word: between separators, or a separator and the end of the name.
      auto lone_letter = [&](char letter, BodySide s) {
        for (const char* form : {" ? ", "_?_", "_?", ".?", " ?"}) {
          std::string word = form;
          word[word.find('?')] = letter;
          const auto at = low.find(word);
          if (at == std::string::npos || (word.size() != 3 && at + word.size() != low.size()))
            continue;
          side = s;
          part = low.substr(0, at) + low.substr(at + word.size());
          return true;
        }
        return false;
      };
      if (!lone_letter('l', BodySide::kLeft)) lone_letter('r', BodySide::kRight);
    }
  }
  JointLabel label;
  // Unreal's ball_l is the ball of the foot (an eyeball is the head's).
  if (contains(part, "toe") || contains(part, "foot") || contains(part, "ankle") ||
      (contains(part, "ball") && !contains(part, "eye")))
    label = JointLabel::kFoot;
  else if (contains(part, "foreleg") || contains(part, "frontleg"))
    label = JointLabel::kFrontShin;  // which segment, the shape says (label_capture)
  else if (contains(part, "upleg") || contains(part, "thigh") || contains(part, "upperleg"))
    label = JointLabel::kThigh;
  else if (contains(part, "hipjoint") || contains(part, "hips") || contains(part, "pelvis") ||
           part == "root")
    label = side == BodySide::kCenter ? JointLabel::kPelvis : JointLabel::kUnknown;  // a hip bone
  else if (contains(part, "hip"))
    label = JointLabel::kThigh;
  else if (contains(part, "leg") || contains(part, "knee") || contains(part, "shin") ||
           contains(part, "calf"))
    label = JointLabel::kShin;
  else if (contains(part, "forearm") || contains(part, "lowarm") || contains(part, "lowerarm") ||
           contains(part, "elbow"))
    label = JointLabel::kForearm;
  else if (contains(part, "shoulder") || contains(part, "collar") || contains(part, "clavicle"))
    label = JointLabel::kClavicle;  // not the arm yet (a shoulder below a collar is; see below)
  else if (contains(part, "arm") || contains(part, "humerus"))
    label = JointLabel::kUpperArm;
  else if (contains(part, "hand") || contains(part, "wrist") || contains(part, "finger") ||
           contains(part, "thumb") || contains(part, "index") || contains(part, "middle") ||
           contains(part, "ring") || contains(part, "pinky"))
    label = JointLabel::kHand;
  else if (contains(part, "neck"))
    label = JointLabel::kNeck;
  else if (contains(part, "head"))
    label = JointLabel::kHead;
  else if (contains(part, "chest"))
    label = JointLabel::kChest;
  else if (contains(part, "spine") || contains(part, "back") || contains(part, "torso") ||
           contains(part, "abdomen") || contains(part, "waist"))
    label = JointLabel::kSpine;
  else if (contains(part, "tail"))
    label = JointLabel::kTail;
  else
    return std::nullopt;
  const bool midline = label == JointLabel::kPelvis || label == JointLabel::kSpine ||
                       label == JointLabel::kChest || label == JointLabel::kNeck ||
                       label == JointLabel::kHead || label == JointLabel::kTail;
  if (midline)
    side = BodySide::kCenter;
  else if (side == BodySide::kCenter && label != JointLabel::kUnknown)
    return std::nullopt;
  return std::pair{label, side};
}

// The children lists of a skeleton, and each joint's longest path down.
struct Family {
  std::vector<std::vector<int>> children;
  std::vector<double> reach;  // longest path to an end below
};

Family family_of(const Skeleton& s) {
  Family f;
  f.children.resize(s.joints.size());
  for (std::size_t j = 0; j < s.joints.size(); ++j)
    if (s.joints[j].parent >= 0) f.children[std::size_t(s.joints[j].parent)].push_back(int(j));
  f.reach.assign(s.joints.size(), 0.0);
  for (std::size_t k = s.joints.size(); k-- > 0;)
    for (const int c : f.children[k])
      f.reach[k] = std::max(
          f.reach[k], f.reach[std::size_t(c)] +
                          glm::length(s.joints[std::size_t(c)].position - s.joints[k].position));
  return f;
}

// A part's main chain: from its top down through the child that reaches farthest and stays in
// the part. Returns the chain and, per key label (the first joint of each label in `keys`,
// then the end), its index in the chain (-1 when absent).
struct Chain {
  std::vector<int> joints;
  std::vector<int> keys;  // size keys + 1: first joint of each label, then the chain's end
};

// Fills chain.keys from chain.joints: per label of `keys`, the index of its first joint with
// that label (-1 when absent), then the chain's end.
void find_chain_keys(Chain& chain, const JointLabels& labels, std::span<const JointLabel> keys) {
  for (const JointLabel key : keys) {
    int at = -1;
    for (std::size_t k = 0; k < chain.joints.size() && at < 0; ++k)
      if (labels.labels[std::size_t(chain.joints[k])] == key) at = int(k);
    chain.keys.push_back(at);
  }
  chain.keys.push_back(int(chain.joints.size()) - 1);
}

Chain main_chain(const Skeleton& s, const Family& f, const JointLabels& labels, BodySide side,
                 const std::vector<JointLabel>& keys, bool include_end_children) {
  auto in_part = [&](int j) {
    return labels.sides[std::size_t(j)] == side &&
           std::find(keys.begin(), keys.end(), labels.labels[std::size_t(j)]) != keys.end();
  };
  Chain chain;
  int top = -1;
  // A toe only continues a foot: one whose foot is another part's (a front foot's toe among
  // the hind leg's labels) starts nothing.
  for (std::size_t j = 0; j < s.joints.size() && top < 0; ++j)
    if (in_part(int(j)) && labels.labels[j] != JointLabel::kToe &&
        (s.joints[j].parent < 0 || !in_part(s.joints[j].parent)))
      top = int(j);
  if (top < 0) return chain;
  // An arm goes on through its longest finger to the fingertip, so that its end is where a
  // capture's hand ends (a skeleton with finger chains has no hand tip of its own).
  const bool arm = std::find(keys.begin(), keys.end(), JointLabel::kHand) != keys.end();
  auto continues = [&](int j) {
    return in_part(j) || (arm && labels.sides[std::size_t(j)] == side &&
                          is_finger_label(labels.labels[std::size_t(j)]));
  };
  for (int j = top; j >= 0;) {
    chain.joints.push_back(j);
    int next = -1;
    for (const int c : f.children[std::size_t(j)])
      if ((continues(c) || (include_end_children && f.children[std::size_t(c)].empty())) &&
          (next < 0 || f.reach[std::size_t(c)] > f.reach[std::size_t(next)]))
        next = c;
    j = next;
  }
  find_chain_keys(chain, labels, keys);
  return chain;
}

// The torso from the pelvis to the top of the head: pelvis, chest, neck, head keys, then the end.
Chain torso_chain_from(const Family& f, const JointLabels& labels, int pelvis);

// Of several pelvis joints (BCN_Epileptic's B_LowerPelvis holds the legs, B_Root_Pelvis_T the
// spine), the one whose chain climbs farthest up the torso.
Chain torso_chain(const Skeleton& s, const Family& f, const JointLabels& labels) {
  Chain best;
  int best_rank = -1;
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    if (labels.labels[j] != JointLabel::kPelvis || labels.sides[j] != BodySide::kCenter) continue;
    Chain chain = torso_chain_from(f, labels, int(j));
    int rank = 0;
    for (std::size_t k = 0; k + 1 < chain.keys.size(); ++k)
      if (chain.keys[k] >= 0) rank = int(k);
    if (rank > best_rank) {
      best_rank = rank;
      best = std::move(chain);
    }
  }
  if (best.joints.empty() || best_rank >= 3) return best;
  // The head is not above the pelvis: the hierarchy hangs from the middle of the back (the
  // Wuson's Root, with the pelvis at the end of one spine and the head at the end of another).
  // The torso is then the path through the tree from the pelvis to the head.
  int head = -1;
  for (std::size_t j = 0; j < s.joints.size() && head < 0; ++j)
    if (labels.labels[j] == JointLabel::kHead && labels.sides[j] == BodySide::kCenter &&
        (s.joints[j].parent < 0 ||
         labels.labels[std::size_t(s.joints[j].parent)] != JointLabel::kHead))
      head = int(j);
  if (head < 0) return best;
  std::vector<int> up;  // the pelvis and its ancestors
  for (int j = best.joints[0]; j >= 0; j = s.joints[std::size_t(j)].parent) up.push_back(j);
  std::vector<int> down;  // the head and its ancestors up to the first one the pelvis shares
  int meet = head;
  while (meet >= 0 && std::find(up.begin(), up.end(), meet) == up.end()) {
    down.push_back(meet);
    meet = s.joints[std::size_t(meet)].parent;
  }
  if (meet < 0) return best;
  Chain path;
  for (const int j : up) {
    path.joints.push_back(j);
    if (j == meet) break;
  }
  path.joints.insert(path.joints.end(), down.rbegin(), down.rend());
  const Chain rest_of_head = torso_chain_from(f, labels, head);
  path.joints.insert(path.joints.end(), rest_of_head.joints.begin() + 1, rest_of_head.joints.end());
  constexpr std::array<JointLabel, 4> kKeys = {JointLabel::kPelvis, JointLabel::kChest,
                                               JointLabel::kNeck, JointLabel::kHead};
  find_chain_keys(path, labels, kKeys);
  return path;
}

Chain torso_chain_from(const Family& f, const JointLabels& labels, int pelvis) {
  Chain chain;
  const std::array<JointLabel, 5> order = {JointLabel::kPelvis, JointLabel::kSpine,
                                           JointLabel::kChest, JointLabel::kNeck,
                                           JointLabel::kHead};
  auto rank = [&](int j) {
    const auto at = std::find(order.begin(), order.end(), labels.labels[std::size_t(j)]);
    return labels.sides[std::size_t(j)] == BodySide::kCenter && at != order.end()
               ? int(at - order.begin())
               : -1;
  };
  for (int j = pelvis; j >= 0;) {
    chain.joints.push_back(j);
    int next = -1;
    for (const int c : f.children[std::size_t(j)]) {
      const bool end_of_head = f.children[std::size_t(c)].empty() && rank(j) == 4;
      if ((rank(c) >= rank(j) || end_of_head) &&
          (next < 0 || f.reach[std::size_t(c)] > f.reach[std::size_t(next)]))
        next = c;
    }
    j = next;
  }
  constexpr std::array<JointLabel, 4> kKeys = {JointLabel::kPelvis, JointLabel::kChest,
                                               JointLabel::kNeck, JointLabel::kHead};
  find_chain_keys(chain, labels, kKeys);
  return chain;
}

std::vector<double> lengths_along(const Skeleton& s, const std::vector<int>& chain) {
  std::vector<double> along(chain.size(), 0.0);
  for (std::size_t k = 1; k < chain.size(); ++k)
    along[k] = along[k - 1] + glm::length(s.joints[std::size_t(chain[k])].position -
                                          s.joints[std::size_t(chain[k - 1])].position);
  return along;
}

// Ties every joint of the target chain between two keys both chains have to the point of the
// source chain at the same fraction of the way between the same keys.
void tie_chains(const Skeleton& target, const Chain& ours, const Skeleton& source,
                const Chain& theirs, std::vector<RetargetAnchor>& anchors,
                std::vector<char>& tied) {
  if (ours.joints.empty() || theirs.joints.empty()) return;
  const std::vector<double> a = lengths_along(target, ours.joints),
                            b = lengths_along(source, theirs.joints);
  std::vector<std::pair<int, int>> common;  // chain indices of keys both have, in order
  for (std::size_t k = 0; k < ours.keys.size(); ++k)
    if (ours.keys[k] >= 0 && theirs.keys[k] >= 0 &&
        (common.empty() ||
         (ours.keys[k] > common.back().first && theirs.keys[k] > common.back().second)))
      common.push_back({ours.keys[k], theirs.keys[k]});
  for (std::size_t c = 0; c < common.size(); ++c) {
    const auto [o0, s0] = common[c];
    const bool last = c + 1 == common.size();
    const int o1 = last ? o0 : common[c + 1].first, s1 = last ? s0 : common[c + 1].second;
    for (int k = o0; k <= (last ? o0 : o1 - 1); ++k) {
      const int joint = ours.joints[std::size_t(k)];
      if (tied[std::size_t(joint)]) continue;
      const double span = a[std::size_t(o1)] - a[std::size_t(o0)];
      const double fraction = span > 0.0 ? (a[std::size_t(k)] - a[std::size_t(o0)]) / span : 0.0;
      const double want = b[std::size_t(s0)] + fraction * (b[std::size_t(s1)] - b[std::size_t(s0)]);
      int seg = s0;
      // The earliest joint at that distance: of joints stacked on one spot (CMU's Hips and
      // LowerBack), the one nearer the top of the chain.
      while (seg + 1 < s1 && b[std::size_t(seg + 1)] < want) ++seg;
      RetargetAnchor anchor{joint, theirs.joints[std::size_t(seg)], -1, 0.0};
      if (seg + 1 <= s1 && seg < int(theirs.joints.size()) - 1 &&
          b[std::size_t(seg + 1)] > b[std::size_t(seg)]) {
        anchor.source_b = theirs.joints[std::size_t(seg + 1)];
        anchor.t = std::clamp(
            (want - b[std::size_t(seg)]) / (b[std::size_t(seg + 1)] - b[std::size_t(seg)]), 0.0,
            1.0);
        if (anchor.t == 0.0) anchor.source_b = -1;
      }
      anchors.push_back(anchor);
      tied[std::size_t(joint)] = 1;
    }
  }
}

// The rotation that best turns each `from` onto its `to` (weighted least squares): Horn's
// quaternion, the eigenvector of the largest eigenvalue of his 4x4 matrix.
glm::dquat best_rotation(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to,
                         const std::vector<double>& weight) {
  double m[3][3] = {};
  for (std::size_t i = 0; i < from.size(); ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[r][c] += weight[i] * from[i][r] * to[i][c];
  const std::array<std::array<double, 4>, 4> n = {
      {{m[0][0] + m[1][1] + m[2][2], m[1][2] - m[2][1], m[2][0] - m[0][2], m[0][1] - m[1][0]},
       {m[1][2] - m[2][1], m[0][0] - m[1][1] - m[2][2], m[0][1] + m[1][0], m[2][0] + m[0][2]},
       {m[2][0] - m[0][2], m[0][1] + m[1][0], -m[0][0] + m[1][1] - m[2][2], m[1][2] + m[2][1]},
       {m[0][1] - m[1][0], m[2][0] + m[0][2], m[1][2] + m[2][1], -m[0][0] - m[1][1] + m[2][2]}}};
  const std::array<double, 4> q = symmetric_eigen<4>(n).vectors[0];
  return glm::normalize(glm::dquat(q[0], q[1], q[2], q[3]));
}

glm::dquat turn_between(const glm::dvec3& a, const glm::dvec3& b) {
  const double la = glm::length(a), lb = glm::length(b);
  if (la < 1e-15 || lb < 1e-15) return {1.0, 0.0, 0.0, 0.0};
  const glm::dvec3 u = a / la, v = b / lb;
  const double d = glm::dot(u, v);
  if (d < -1.0 + 1e-12) {
    glm::dvec3 axis = glm::cross(u, glm::dvec3(1, 0, 0));
    if (glm::length(axis) < 1e-6) axis = glm::cross(u, glm::dvec3(0, 1, 0));
    return glm::angleAxis(kPi, glm::normalize(axis));
  }
  return glm::normalize(glm::dquat(1.0 + d, glm::cross(u, v)));
}

glm::dvec3 horizontal(const glm::dvec3& v, const glm::dvec3& up) {
  return v - glm::dot(v, up) * up;
}

// A leg whose foot the capture plants: the joints IK turns and, per frame, where the foot is
// held (nullopt while it moves).
struct PlantedLeg {
  int hip = -1, knee = -1, ankle = -1;
  std::vector<int> thigh, shin;  // the chains hip..knee and knee..ankle, without their ends
  std::vector<char> planted;     // per frame
};

std::vector<PlantedLeg> planted_legs(const Skeleton& s, const JointLabels& labels,
                                     const std::vector<const RetargetAnchor*>& anchor_of,
                                     const std::vector<std::vector<glm::dvec3>>& goals,
                                     const glm::dvec3& up, double leg_length) {
  std::vector<int> child_count(s.joints.size(), 0);
  for (const Joint& joint : s.joints)
    if (joint.parent >= 0) ++child_count[std::size_t(joint.parent)];
  auto is = [&](int j, std::initializer_list<JointLabel> set) {
    return j >= 0 && std::find(set.begin(), set.end(), labels.labels[std::size_t(j)]) != set.end();
  };
  std::vector<PlantedLeg> legs;
  for (std::size_t f = 0; f < s.joints.size(); ++f) {
    const int parent = s.joints[f].parent;
    const bool foot = is(int(f), {JointLabel::kFoot, JointLabel::kFrontFoot});
    if (!foot || !anchor_of[f] || is(parent, {JointLabel::kFoot, JointLabel::kFrontFoot})) continue;
    PlantedLeg leg;
    leg.ankle = int(f);
    int j = parent;
    while (is(j, {JointLabel::kShin, JointLabel::kFrontShin}) &&
           is(s.joints[std::size_t(j)].parent, {JointLabel::kShin, JointLabel::kFrontShin})) {
      leg.shin.push_back(j);
      j = s.joints[std::size_t(j)].parent;
    }
    if (!is(j, {JointLabel::kShin, JointLabel::kFrontShin})) continue;
    leg.knee = j;
    leg.shin.push_back(j);
    j = s.joints[std::size_t(j)].parent;
    while (is(j, {JointLabel::kThigh, JointLabel::kFrontThigh}) &&
           is(s.joints[std::size_t(j)].parent, {JointLabel::kThigh, JointLabel::kFrontThigh})) {
      leg.thigh.push_back(j);
      j = s.joints[std::size_t(j)].parent;
    }
    // The hip turns the thigh; one that is also the pelvis (other limbs hang from it) cannot.
    if (!is(j, {JointLabel::kThigh, JointLabel::kFrontThigh}) || child_count[std::size_t(j)] != 1)
      continue;
    leg.hip = j;
    leg.thigh.push_back(j);
    double low = std::numeric_limits<double>::infinity();
    for (const auto& goal : goals) low = std::min(low, glm::dot(goal[f], up));
    leg.planted.assign(goals.size(), 0);
    for (std::size_t frame = 1; frame < goals.size(); ++frame) {
      const bool down = glm::dot(goals[frame][f], up) - low < 0.03 * leg_length;
      const bool still = glm::length(goals[frame][f] - goals[frame - 1][f]) < 0.005 * leg_length;
      leg.planted[frame] = down && still;
    }
    legs.push_back(std::move(leg));
  }
  return legs;
}

// Turns each planted leg's thigh and shin so its ankle reaches where the foot was put down;
// `held` (per leg, NaN while the foot moves) carries those places from frame to frame.
void lock_planted_feet(const Skeleton& s, const std::vector<PlantedLeg>& legs, int frame,
                       const Pose& pose, std::vector<glm::dquat>& global,
                       std::vector<glm::dvec3>& held) {
  // Posed joint positions from the globals (the pose's root translation and rest offsets).
  auto positions = [&] {
    std::vector<glm::dvec3> p(s.joints.size());
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
      const int parent = s.joints[j].parent;
      p[j] = parent < 0 ? s.joints[j].position + pose.local[j].translation
                        : p[std::size_t(parent)] +
                              global[std::size_t(parent)] *
                                  (s.joints[j].position - s.joints[std::size_t(parent)].position);
    }
    return p;
  };
  for (std::size_t l = 0; l < legs.size(); ++l) {
    const PlantedLeg& leg = legs[l];
    if (!leg.planted[std::size_t(frame)]) {
      held[l] = glm::dvec3(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const std::vector<glm::dvec3> p = positions();
    const glm::dvec3 hip = p[std::size_t(leg.hip)], knee = p[std::size_t(leg.knee)],
                     ankle = p[std::size_t(leg.ankle)];
    if (std::isnan(held[l].x)) held[l] = ankle;  // put down here
    const double l1 = glm::length(knee - hip), l2 = glm::length(ankle - knee);
    if (l1 < 1e-12 || l2 < 1e-12) continue;
    const glm::dvec3 reach = held[l] - hip;
    const double d = std::clamp(glm::length(reach), std::abs(l1 - l2) + 1e-9, l1 + l2 - 1e-9);
    const glm::dvec3 u =
        glm::length(reach) > 1e-12 ? glm::normalize(reach) : glm::normalize(ankle - hip);
    glm::dvec3 side = (knee - hip) - glm::dot(knee - hip, u) * u;  // keep the knee's side
    if (glm::length(side) < 1e-9) continue;
    side = glm::normalize(side);
    const double cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0);
    const glm::dvec3 new_knee = hip + l1 * (cos_a * u + std::sqrt(1.0 - cos_a * cos_a) * side);
    const glm::dvec3 new_ankle = hip + d * u;
    const glm::dquat q1 = turn_between(knee - hip, new_knee - hip);
    const glm::dquat q2 = turn_between(q1 * (ankle - knee), new_ankle - new_knee);
    for (const int j : leg.thigh)
      global[std::size_t(j)] = glm::normalize(q1 * global[std::size_t(j)]);
    for (const int j : leg.shin)
      global[std::size_t(j)] = glm::normalize(q2 * q1 * global[std::size_t(j)]);
  }
}

// Where the capture stands in our mesh: its Y up onto our up, its facing onto ours, scaled
// by leg lengths, its first frame's pelvis onto our rest pelvis.
struct Placement {
  bool z_up = false;
  glm::dquat yaw{1.0, 0.0, 0.0, 0.0};
  double scale = 1.0;
  glm::dvec3 offset{0.0};
  int pelvis = 0;        // our joint the capture's pelvis is put on
  double our_leg = 1.0;  // its height above our lowest joint
  glm::dvec3 axes(const glm::dvec3& v) const { return z_up ? glm::dvec3(v.x, -v.z, v.y) : v; }
  glm::dvec3 apply(const glm::dvec3& p) const { return scale * (yaw * axes(p)) + offset; }
};

glm::dvec3 anchor_at(const RetargetAnchor& a, const std::vector<glm::dvec3>& p) {
  const glm::dvec3 pa = p[std::size_t(a.source_a)];
  return a.source_b >= 0 ? pa + a.t * (p[std::size_t(a.source_b)] - pa) : pa;
}

Placement place_capture(const RetargetJob& job) {
  const Skeleton& s = *job.target;
  const glm::dvec3 vertical = glm::normalize(job.up);
  std::vector<const RetargetAnchor*> anchor_of(s.joints.size(), nullptr);
  for (const RetargetAnchor& a : job.mapping->anchors) anchor_of[std::size_t(a.target)] = &a;
  Placement place;
  place.z_up = std::abs(vertical.z) > std::abs(vertical.y);
  const JointLabels source_labels = label_capture(*job.motion);
  const glm::dvec3 their_forward = horizontal(place.axes(source_labels.forward), vertical);
  const glm::dvec3 our_forward = horizontal(job.target_labels->forward, vertical);
  if (glm::length(their_forward) > 1e-9 && glm::length(our_forward) > 1e-9)
    place.yaw = turn_between(their_forward, our_forward);
  int pelvis = -1;
  for (std::size_t j = 0; j < s.joints.size() && pelvis < 0; ++j)
    if (job.target_labels->labels[j] == JointLabel::kPelvis && anchor_of[j]) pelvis = int(j);
  for (std::size_t j = 0; j < s.joints.size() && pelvis < 0; ++j)
    if (anchor_of[j]) pelvis = int(j);
  place.pelvis = pelvis;
  const Skeleton source_rest = rest_skeleton(*job.motion);
  std::vector<glm::dvec3> rest_points(source_rest.joints.size());
  for (std::size_t j = 0; j < rest_points.size(); ++j)
    rest_points[j] = source_rest.joints[j].position;
  double their_low = std::numeric_limits<double>::infinity(), our_low = their_low;
  for (const glm::dvec3& p : rest_points) their_low = std::min(their_low, p.y);
  for (const Joint& joint : s.joints)
    our_low = std::min(our_low, glm::dot(joint.position, vertical));
  const RetargetAnchor& hips = *anchor_of[std::size_t(pelvis)];
  const double their_leg = anchor_at(hips, rest_points).y - their_low;
  place.our_leg = glm::dot(s.joints[std::size_t(pelvis)].position, vertical) - our_low;
  place.scale = their_leg > 1e-12 && place.our_leg > 1e-12 ? place.our_leg / their_leg : 1.0;
  const std::vector<glm::dvec3> first = bvh_joint_positions(*job.motion, 0);
  place.offset = s.joints[std::size_t(pelvis)].position -
                 place.scale * (place.yaw * place.axes(anchor_at(hips, first)));
  return place;
}

// The kind of part a chain is (its name's first word, the torso's two as one): what the
// automatic mapping keeps to.
std::string chain_kind(const std::string& chain) {
  if (chain == "spine" || chain == "head") return "torso";
  if (chain.starts_with("leg.front")) return "leg.front";
  return chain.substr(0, chain.find('.'));
}

std::vector<std::string> joint_names_of(const Skeleton& s) {
  std::vector<std::string> names;
  for (const Joint& joint : s.joints) names.push_back(joint.name);
  return names;
}

// Every labelled chain of ours, what drives it (by the anchors), and whether it counts.
std::vector<ChainCoverage> chain_coverage(const Skeleton& target, const JointLabels& ours,
                                          const Skeleton& source, const JointLabels& theirs,
                                          const std::vector<RetargetAnchor>& anchors) {
  const std::vector<std::string> our_names = joint_names_of(target),
                                 their_names = joint_names_of(source);
  std::vector<std::string> their_chain(source.joints.size());
  std::set<std::string> their_kinds;
  for (std::size_t j = 0; j < source.joints.size(); ++j) {
    their_chain[j] = chain_name(theirs, j, their_names);
    if (!their_chain[j].empty()) their_kinds.insert(chain_kind(their_chain[j]));
  }
  std::vector<const RetargetAnchor*> anchor_of(target.joints.size(), nullptr);
  for (const RetargetAnchor& a : anchors) anchor_of[std::size_t(a.target)] = &a;
  std::vector<ChainCoverage> coverage;
  std::map<std::string, std::size_t> index;
  for (std::size_t j = 0; j < target.joints.size(); ++j) {
    const std::string name = chain_name(ours, j, our_names);
    if (name.empty()) continue;
    const auto [at, added] = index.emplace(name, coverage.size());
    if (added) {
      ChainCoverage chain;
      chain.chain = name;
      const std::string kind = chain_kind(name);
      chain.counted =
          (kind != "finger" && kind != "tail" && kind != "extra") || their_kinds.count(kind) > 0;
      coverage.push_back(chain);
    }
    coverage[at->second].joints.push_back(int(j));
  }
  for (ChainCoverage& chain : coverage) {
    std::map<std::string, int> votes;
    for (const int j : chain.joints) {
      const RetargetAnchor* a = anchor_of[std::size_t(j)];
      if (!a) continue;
      std::string from = their_chain[std::size_t(a->source_a)];
      if (from.empty() && a->source_b >= 0) from = their_chain[std::size_t(a->source_b)];
      ++votes[from.empty() ? their_names[std::size_t(a->source_a)] : from];
    }
    int best = 0;
    for (const auto& [from, count] : votes)
      if (count > best) {
        best = count;
        chain.source = from;
      }
  }
  return coverage;
}

}  // namespace

std::string chain_name(const JointLabels& labels, std::size_t joint,
                       const std::vector<std::string>& joint_names) {
  const BodySide side = labels.sides[joint];
  const std::string sided =
      side == BodySide::kCenter ? "" : std::string(".") + body_side_name(side);
  switch (labels.labels[joint]) {
    case JointLabel::kUnknown:
      return "";
    case JointLabel::kPelvis:
    case JointLabel::kSpine:
    case JointLabel::kChest:
      return "spine";
    case JointLabel::kNeck:
    case JointLabel::kHead:
      return "head";
    case JointLabel::kClavicle:
    case JointLabel::kUpperArm:
    case JointLabel::kForearm:
    case JointLabel::kHand:
      return "arm" + sided;
    case JointLabel::kThigh:
    case JointLabel::kShin:
    case JointLabel::kFoot:
    case JointLabel::kToe: {
      const int leg = joint < labels.legs.size() ? labels.legs[joint] : 0;
      if (labels.plan == BodyPlan::kMultileg && leg > 0)
        return "leg." + std::to_string(leg) + sided;
      return (labels.plan == BodyPlan::kQuadruped ? "leg.hind" : "leg") + sided;
    }
    case JointLabel::kFrontThigh:
    case JointLabel::kFrontShin:
    case JointLabel::kFrontFoot:
      return "leg.front" + sided;
    case JointLabel::kTail:
      return "tail";
    case JointLabel::kExtra: {
      const int from = joint < labels.extra_of.size() ? labels.extra_of[joint] : -1;
      return from >= 0 && std::size_t(from) < joint_names.size()
                 ? "extra." + joint_names[std::size_t(from)]
                 : "extra";
    }
    case JointLabel::kThumb:
    case JointLabel::kIndex:
    case JointLabel::kMiddle:
    case JointLabel::kRing:
    case JointLabel::kPinky:
      return std::string("finger.") + joint_label_name(labels.labels[joint]) + sided;
  }
  return "";
}

JointLabels label_capture(const BvhMotion& motion) {
  const Skeleton rest = rest_skeleton(motion);
  JointLabels labels = label_joints(rest, {{0.0, 1.0, 0.0}, false});
  // Names, where they say, overrule the shape; End Sites follow their joints.
  bool named = false;
  std::vector<char> by_name(rest.joints.size(), 0);
  const JointLabels shape = labels;
  auto leg_label = [](JointLabel l) {
    return l == JointLabel::kThigh || l == JointLabel::kShin || l == JointLabel::kFoot ||
           l == JointLabel::kFrontThigh || l == JointLabel::kFrontShin ||
           l == JointLabel::kFrontFoot || l == JointLabel::kToe;
  };
  for (std::size_t j = 0; j < rest.joints.size(); ++j) {
    if (motion.joints[j].end_site) continue;
    if (const auto found = label_from_name(motion.joints[j].name)) {
      labels.labels[j] = found->first;
      labels.sides[j] = found->second;
      by_name[j] = 1;
      named = true;
      // A name that says only "leg" (the Wuson's HindLeg_L_02, ForeLeg_R_03) on a four-legged
      // shape: the shape knows front from hind and thigh from foot.
      const std::string low = lowercase(motion.joints[j].name);
      const bool just_leg =
          (found->first == JointLabel::kShin || found->first == JointLabel::kFrontShin) &&
          contains(low, "leg") && !contains(low, "knee") && !contains(low, "shin") &&
          !contains(low, "calf") && !contains(low, "lowleg") && !contains(low, "lowerleg");
      if (just_leg && shape.plan == BodyPlan::kQuadruped && leg_label(shape.labels[j])) {
        labels.labels[j] = shape.labels[j];
        if (labels.sides[j] == BodySide::kCenter) labels.sides[j] = shape.sides[j];
      }
    }
  }
  // A shoulder below a collar bone is the upper arm (Boxing_Toes: LeftCollar, LeftShoulder,
  // LeftElbow); without one it is the collar bone itself (CMU, Mixamo: LeftShoulder, LeftArm).
  for (std::size_t j = 0; j < rest.joints.size(); ++j) {
    const int parent = motion.joints[j].parent;
    if (parent < 0 || !contains(lowercase(motion.joints[j].name), "shoulder")) continue;
    const std::string above = lowercase(motion.joints[std::size_t(parent)].name);
    if (contains(above, "collar") || contains(above, "clavicle"))
      labels.labels[j] = JointLabel::kUpperArm;
  }
  // Unreal's ground `root` sits above its `pelvis`: where another joint is named the pelvis
  // (pelvis, hips), a joint named `root` is not.
  {
    bool named_pelvis = false;
    for (std::size_t j = 0; j < rest.joints.size(); ++j)
      named_pelvis = named_pelvis || (by_name[j] && labels.labels[j] == JointLabel::kPelvis &&
                                      lowercase(motion.joints[j].name) != "root");
    for (std::size_t j = 0; j < rest.joints.size() && named_pelvis; ++j)
      if (lowercase(motion.joints[j].name) == "root") {
        labels.labels[j] = JointLabel::kUnknown;
        by_name[j] = 0;
      }
  }
  // No joint named the head: the last neck joint, the one the face hangs from (three or more
  // children: jaw, eyes, lips), is the head (BCN_Epileptic's B_Neck).
  {
    bool head = false;
    std::vector<int> children(rest.joints.size(), 0);
    for (std::size_t j = 0; j < rest.joints.size(); ++j) {
      head = head || (by_name[j] && labels.labels[j] == JointLabel::kHead);
      if (motion.joints[j].parent >= 0) ++children[std::size_t(motion.joints[j].parent)];
    }
    for (std::size_t j = 0; j < rest.joints.size() && !head; ++j)
      if (by_name[j] && labels.labels[j] == JointLabel::kNeck && children[j] >= 3) {
        labels.labels[j] = JointLabel::kHead;
        head = true;
      }
  }
  // A "tail" hanging from the head is hair (BCN_Epileptic's ponytail, B_PTail1..3): an extra.
  for (std::size_t j = 0; j < rest.joints.size(); ++j) {
    if (labels.labels[j] != JointLabel::kTail) continue;
    int above = motion.joints[j].parent;
    while (above >= 0 && (labels.labels[std::size_t(above)] == JointLabel::kTail ||
                          labels.labels[std::size_t(above)] == JointLabel::kExtra))
      above = motion.joints[std::size_t(above)].parent;
    if (above < 0) continue;
    const JointLabel from = labels.labels[std::size_t(above)];
    if (from != JointLabel::kHead && from != JointLabel::kNeck) continue;
    labels.labels[j] = JointLabel::kExtra;
    if (j < labels.extra_of.size()) labels.extra_of[j] = above;
    labels.sides[j] = BodySide::kCenter;
  }
  for (std::size_t j = 0; j < rest.joints.size(); ++j)
    if (motion.joints[j].end_site && motion.joints[j].parent >= 0 &&
        by_name[std::size_t(motion.joints[j].parent)]) {
      labels.labels[j] = labels.labels[std::size_t(motion.joints[j].parent)];
      labels.sides[j] = labels.sides[std::size_t(motion.joints[j].parent)];
    }
  // Names that make a biped of a capture whose shape says nothing; a four-legged shape stays.
  if (named && labels.plan == BodyPlan::kOther) {
    labels.plan = BodyPlan::kBiped;
    labels.reason = "the capture's joint names";
  }
  if (glm::length(labels.forward) < 0.5) {
    labels.forward = {0.0, 0.0, 1.0};
    labels.facing_from = "convention";
  }
  return labels;
}

RetargetMapping map_capture(const Skeleton& target, const JointLabels& target_labels,
                            const BvhMotion& motion, const JointLabels& source_labels,
                            const std::vector<std::pair<std::string, std::string>>& overrides) {
  RetargetMapping mapping;
  const Skeleton source = rest_skeleton(motion);
  const Family ft = family_of(target), fs = family_of(source);
  std::vector<char> tied(target.joints.size(), 0);
  // User's overrides first: they win over anything found.
  for (const auto& [ours, theirs] : overrides) {
    const int t = target.find(ours);
    if (t < 0) throw Error(ErrorKind::kBadInput, "the skeleton has no joint '" + ours + "'");
    tied[std::size_t(t)] = 1;
    if (theirs == "-") continue;
    const int s = motion.find(theirs);
    if (s < 0) throw Error(ErrorKind::kBadInput, "the capture has no joint '" + theirs + "'");
    mapping.anchors.push_back({t, s, -1, 0.0});
  }
  tie_chains(target, torso_chain(target, ft, target_labels), source,
             torso_chain(source, fs, source_labels), mapping.anchors, tied);
  struct Part {
    const char* name;
    std::vector<JointLabel> ours, theirs;
  };
  const std::vector<Part> parts = {
      {"leg",
       {JointLabel::kThigh, JointLabel::kShin, JointLabel::kFoot, JointLabel::kToe},
       {JointLabel::kThigh, JointLabel::kShin, JointLabel::kFoot, JointLabel::kToe}},
      {"arm",
       {JointLabel::kClavicle, JointLabel::kUpperArm, JointLabel::kForearm, JointLabel::kHand},
       {JointLabel::kClavicle, JointLabel::kUpperArm, JointLabel::kForearm, JointLabel::kHand}},
      {"front leg",
       {JointLabel::kFrontThigh, JointLabel::kFrontShin, JointLabel::kFrontFoot, JointLabel::kToe},
       {JointLabel::kFrontThigh, JointLabel::kFrontShin, JointLabel::kFrontFoot, JointLabel::kToe}},
      {"tail", {JointLabel::kTail}, {JointLabel::kTail}},
  };
  for (const Part& part : parts)
    for (const BodySide side : {BodySide::kLeft, BodySide::kRight, BodySide::kCenter}) {
      const Chain ours = main_chain(target, ft, target_labels, side, part.ours, false);
      if (ours.joints.empty()) continue;
      Chain theirs = main_chain(source, fs, source_labels, side, part.theirs, true);
      if (theirs.joints.empty()) {
        mapping.notes.push_back(std::string("the capture has no ") +
                                (side == BodySide::kCenter ? "" : body_side_name(side)) +
                                (side == BodySide::kCenter ? "" : " ") + part.name);
        continue;
      }
      // Our clavicle where the capture has none follows the joint its upper arm hangs from
      // (a collar bone by another name, or the chest).
      const int their_top_parent = source.joints[std::size_t(theirs.joints[0])].parent;
      if (ours.keys[0] == 0 && theirs.keys[0] < 0 && their_top_parent >= 0) {
        theirs.joints.insert(theirs.joints.begin(), their_top_parent);
        for (int& key : theirs.keys)
          if (key >= 0) ++key;
        theirs.keys[0] = 0;
      }
      tie_chains(target, ours, source, theirs, mapping.anchors, tied);
    }
  // What was found keeps to its kind of part: an arm of ours never follows the capture's spine.
  {
    const std::vector<std::string> our_names = joint_names_of(target),
                                   their_names = joint_names_of(source);
    std::vector<char> overridden(target.joints.size(), 0);
    for (const auto& [ours, theirs] : overrides) overridden[std::size_t(target.find(ours))] = 1;
    auto kind_of = [](const JointLabels& labels, int j, const std::vector<std::string>& names) {
      const std::string chain = j >= 0 ? chain_name(labels, std::size_t(j), names) : "";
      return chain.empty() ? chain : chain_kind(chain);
    };
    std::vector<RetargetAnchor> kept;
    for (const RetargetAnchor& a : mapping.anchors) {
      const std::string ours = kind_of(target_labels, a.target, our_names);
      const std::string theirs = kind_of(source_labels, a.source_a, their_names);
      // Our longest finger follows the capture's hand where the capture has no fingers of its
      // own: it is the hand's continuation (main_chain).
      const bool finger_on_hand = ours == "finger" && theirs == "arm";
      const bool clash = !overridden[std::size_t(a.target)] && !ours.empty() && !theirs.empty() &&
                         ours != theirs && !finger_on_hand;
      if (clash) {
        mapping.notes.push_back("left '" + our_names[std::size_t(a.target)] + "' (" + ours +
                                ") undriven rather than following the capture's '" +
                                their_names[std::size_t(a.source_a)] + "' (" + theirs + ")");
        continue;
      }
      kept.push_back(a);
    }
    mapping.anchors = std::move(kept);
  }
  std::vector<char> anchored(target.joints.size(), 0);
  for (const RetargetAnchor& a : mapping.anchors) anchored[std::size_t(a.target)] = 1;
  for (std::size_t j = 0; j < target.joints.size(); ++j)
    if (!anchored[j]) mapping.unmapped.push_back(int(j));
  std::sort(mapping.anchors.begin(), mapping.anchors.end(),
            [](const RetargetAnchor& a, const RetargetAnchor& b) { return a.target < b.target; });
  mapping.coverage = chain_coverage(target, target_labels, source, source_labels, mapping.anchors);
  return mapping;
}

std::vector<glm::dvec3> capture_in_mesh(const RetargetJob& job, int frame) {
  if (const std::string problem = job.Validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, problem);
  const Placement place = place_capture(job);
  std::vector<glm::dvec3> points = bvh_joint_positions(*job.motion, frame);
  for (glm::dvec3& p : points) p = place.apply(p);
  return points;
}

std::string RetargetJob::Validate() const {
  if (!target || !target_labels || !motion || !mapping)
    return "a skeleton, its labels, a capture and a mapping are needed";
  if (target->joints.empty()) return "the skeleton has no joints";
  if (target_labels->labels.size() != target->joints.size())
    return "the labels do not fit the skeleton";
  if (motion->frame_count < 1) return "the capture has no frames";
  if (const std::string problem = motion->validate(); !problem.empty()) return problem;
  if (mapping->anchors.empty()) return "no joint of the skeleton matches one of the capture";
  for (const RetargetAnchor& a : mapping->anchors)
    if (a.target < 0 || a.target >= int(target->joints.size()) || a.source_a < 0 ||
        a.source_a >= int(motion->joints.size()) || a.source_b >= int(motion->joints.size()))
      return "the mapping does not fit the skeleton and the capture";
  return {};
}

Clip RetargetJob::Run(const Progress& progress, RetargetReport* report) const {
  if (const std::string problem = Validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, problem);
  const Skeleton& s = *target;
  const std::size_t n = s.joints.size();
  const glm::dvec3 vertical = glm::normalize(up);
  std::vector<const RetargetAnchor*> anchor_of(n, nullptr);
  for (const RetargetAnchor& a : mapping->anchors) anchor_of[std::size_t(a.target)] = &a;

  const Placement place = place_capture(*this);
  const int pelvis = place.pelvis;
  const double our_leg = place.our_leg;
  auto to_mesh = [&](const glm::dvec3& p) { return place.apply(p); };

  std::vector<std::vector<int>> children(n);
  for (std::size_t j = 0; j < n; ++j)
    if (s.joints[j].parent >= 0) children[std::size_t(s.joints[j].parent)].push_back(int(j));

  Clip clip;
  clip.frame_rate = 1.0 / motion->frame_time;
  clip.first_frame = 1;
  clip.last_frame = motion->frame_count;
  std::vector<Track> tracks(n);
  for (std::size_t j = 0; j < n; ++j) tracks[j].joint = s.joints[j].name;
  double angle_sum = 0.0, angle_max = 0.0;
  long angle_count = 0;
  int undriven_bones = 0;
  // The bones measured: every bone into a joint of a counted limb (the mapping's coverage:
  // arms, legs, and fingers and tails the capture has), 90 degrees where nothing drives it;
  // the spine's and head's where driven; of a chain that is not counted, only what a capture
  // chain drives. A mapping made without coverage measures the bones it drives.
  std::vector<char> counted_bone(n, 0), measured_bone(n, mapping->coverage.empty() ? 1 : 0);
  for (const ChainCoverage& chain : mapping->coverage) {
    const bool torso = chain.chain == "spine" || chain.chain == "head";
    for (const int j : chain.joints)
      if (j >= 0 && std::size_t(j) < n && s.joints[std::size_t(j)].parent >= 0) {
        counted_bone[std::size_t(j)] = chain.counted && !torso;
        // Fingers, tails and extras the capture lacks ride along with what they hang from and
        // are not measured, except a chain something of the capture drives (the longest
        // finger, which carries on the capture's hand).
        measured_bone[std::size_t(j)] = chain.counted || !chain.source.empty();
      }
  }
  std::vector<std::vector<glm::dvec3>> target_path, source_path;  // per frame, tied joints' places

  // Where the capture puts each tied joint, at every frame.
  std::vector<std::vector<glm::dvec3>> goals(std::size_t(motion->frame_count),
                                             std::vector<glm::dvec3>(n));
  // Progress: the capture's places 0-0.3, our poses 0.3-1.
  const Progress placing = progress.sub(0.0f, 0.3f), posing = progress.sub(0.3f, 1.0f);
  const float frames = float(motion->frame_count);
  for (int frame = 0; frame < motion->frame_count; ++frame) {
    if (frame % 64 == 0) placing.step(float(frame) / frames);
    const std::vector<glm::dvec3> points = bvh_joint_positions(*motion, frame);
    for (std::size_t j = 0; j < n; ++j)
      if (anchor_of[j]) goals[std::size_t(frame)][j] = to_mesh(anchor_at(*anchor_of[j], points));
  }
  const std::vector<PlantedLeg> legs =
      planted_legs(s, *target_labels, anchor_of, goals, vertical, our_leg);

  std::vector<glm::dquat> global(n);
  std::vector<glm::dvec3> held(legs.size(), glm::dvec3(std::numeric_limits<double>::quiet_NaN()));
  for (int frame = 0; frame < motion->frame_count; ++frame) {
    if (frame % 16 == 0) posing.step(float(frame) / frames);
    const std::vector<glm::dvec3>& goal = goals[std::size_t(frame)];
    Pose pose = Pose::rest(s);
    for (std::size_t j = 0; j < n; ++j) {
      const int parent = s.joints[j].parent;
      const glm::dquat above =
          parent >= 0 ? global[std::size_t(parent)] : glm::dquat(1.0, 0.0, 0.0, 0.0);
      std::vector<glm::dvec3> from, to;
      std::vector<double> weight;
      if (anchor_of[j])
        for (const int c : children[j]) {
          if (!anchor_of[std::size_t(c)]) continue;
          const glm::dvec3 rest = s.joints[std::size_t(c)].position - s.joints[j].position;
          const glm::dvec3 want = goal[std::size_t(c)] - goal[j];
          if (glm::length(rest) < 1e-12 || glm::length(want) < 1e-12) continue;
          from.push_back(glm::normalize(rest));
          to.push_back(glm::normalize(want));
          weight.push_back(glm::length(rest));
        }
      glm::dquat turned = above;
      if (from.size() == 1) {
        turned = turn_between(above * from[0], to[0]) * above;
      } else if (from.size() >= 2) {
        turned = best_rotation(from, to, weight);
      }
      global[j] = glm::normalize(turned);
    }
    // The root travels where the capture's pelvis goes.
    for (std::size_t j = 0; j < n; ++j)
      if (s.joints[j].parent < 0)
        pose.local[j].translation =
            goal[std::size_t(pelvis)] - s.joints[std::size_t(pelvis)].position;
    // A foot the capture holds on the ground stays where it was put down: the leg bends at the
    // knee to reach it (two-bone inverse kinematics in the leg's own plane).
    lock_planted_feet(s, legs, frame, pose, global, held);
    for (std::size_t j = 0; j < n; ++j) {
      const int parent = s.joints[j].parent;
      const glm::dquat above =
          parent >= 0 ? global[std::size_t(parent)] : glm::dquat(1.0, 0.0, 0.0, 0.0);
      pose.local[j].rotation = glm::normalize(glm::inverse(above) * global[j]);
    }
    for (std::size_t j = 0; j < n; ++j)
      tracks[j].keys.push_back({frame + 1, pose.local[j], Interpolation::kLinear});
    if (report) {
      const std::vector<glm::dvec3> posed = posed_joint_positions(s, pose);
      std::vector<glm::dvec3> ours, theirs;
      for (std::size_t j = 0; j < n; ++j) {
        // A bone is driven where its end is tied to the capture: measured from the nearest
        // tied joint above (its parent, unless that one rides along untied).
        int parent = s.joints[j].parent;
        while (parent >= 0 && !anchor_of[std::size_t(parent)])
          parent = s.joints[std::size_t(parent)].parent;
        const bool driven = anchor_of[j] && parent >= 0;
        if (counted_bone[j] && !driven) {
          angle_sum += 90.0;
          ++angle_count;
          if (frame == 0) ++undriven_bones;
        }
        if (!anchor_of[j]) continue;
        ours.push_back(posed[j]);
        theirs.push_back(goal[j]);
        if (!driven || (!counted_bone[j] && !measured_bone[j])) continue;
        const glm::dvec3 a = posed[j] - posed[std::size_t(parent)],
                         b = goal[j] - goal[std::size_t(parent)];
        if (glm::length(a) < 1e-12 || glm::length(b) < 1e-12) continue;
        const double angle =
            std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) *
            180.0 / kPi;
        angle_sum += angle;
        angle_max = std::max(angle_max, angle);
        ++angle_count;
      }
      target_path.push_back(std::move(ours));
      source_path.push_back(std::move(theirs));
    }
  }
  // Untouched joints need no track; a root that travels does.
  for (std::size_t j = 0; j < n; ++j) {
    bool moves = false;
    for (const Key& key : tracks[j].keys)
      moves = moves || std::abs(key.value.rotation.w) < 1.0 - 1e-12 ||
              glm::length(key.value.translation) > 0.0;
    if (moves) clip.tracks.push_back(std::move(tracks[j]));
  }
  if (report) {
    report->scale = place.scale;
    report->mean_bone_angle_deg = angle_count > 0 ? angle_sum / double(angle_count) : 0.0;
    report->max_bone_angle_deg = angle_max;
    report->undriven_bones = undriven_bones;
    // Feet the capture plants: an ankle or toe of ours tied to the capture, where the capture's
    // point is near its lowest and still; how far ours slides meanwhile, along the ground.
    std::vector<std::size_t> feet;  // indices into the per-frame lists
    std::size_t index = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (!anchor_of[j]) continue;
      const JointLabel label = target_labels->labels[j];
      if ((label == JointLabel::kFoot || label == JointLabel::kFrontFoot) &&
          (s.joints[j].parent < 0 ||
           target_labels->labels[std::size_t(s.joints[j].parent)] != label))
        feet.push_back(index);
      ++index;
    }
    double slide_sum = 0.0, slide_max = 0.0;
    int planted = 0;
    for (const std::size_t foot : feet) {
      double low = std::numeric_limits<double>::infinity();
      for (const auto& frame : source_path) low = std::min(low, glm::dot(frame[foot], vertical));
      for (std::size_t f = 1; f < source_path.size(); ++f) {
        const glm::dvec3 step = source_path[f][foot] - source_path[f - 1][foot];
        const bool down = glm::dot(source_path[f][foot], vertical) - low < 0.03 * our_leg;
        if (!down || glm::length(step) > 0.005 * our_leg) continue;
        const double slide =
            glm::length(horizontal(target_path[f][foot] - target_path[f - 1][foot], vertical));
        slide_sum += slide;
        slide_max = std::max(slide_max, slide);
        ++planted;
      }
    }
    report->planted_frames = planted;
    report->mean_foot_slide = planted > 0 ? slide_sum / planted : 0.0;
    report->max_foot_slide = slide_max;
  }
  progress.update(1.0f);
  return clip;
}

}  // namespace a3d
