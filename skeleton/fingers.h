// Fingers: the hands of a body skeleton resolved on a finer grid around them (pipeline step
// 6b, after the hierarchy), and the labels of the chains found.
//
//   hand_joints     the joints labelled hand whose parent is not: one per arm
//   refine_hands    per hand, the body voxelized again in a box around the hand at a finer
//                   grid, thinned and pruned (no minimum limb volume: fingers are what is
//                   sought), and, where at least three fingers are apart, their chains grafted
//                   onto the hand joint in place of its coarse subtree
//   label_fingers   thumb, index, middle, ring, pinky with segments 1-3 and tips, on any
//                   skeleton whose hand has three to five chains (ours or an artist's)
//
// The rule (docs/algorithm.md, "6b. Fingers"): a fine-grid tip is a finger apart where its own
// branch, from the tip to the junction it leaves (less that junction's radius), is at least
// `apart_share` of the finger's length, taken as 8 of the branch's median radii (human fingers
// are 7-10 of their radii long) or the branch's length where that is more. A mitten, whose
// fingers the fine solid does not separate, leaves fewer than three such tips, and the hand keeps
// its coarse joints.
#pragma once

#include "engine/progress.h"
#include "skeleton/body_solid.h"
#include "skeleton/joint_labels.h"
#include "skeleton/skeleton.h"

#include <optional>
#include <string>
#include <vector>

namespace a3d {

// `rig --fingers auto|off`.
enum class FingerMode { kAuto, kOff };
const char* finger_mode_name(FingerMode mode);  // "auto", "off"
std::optional<FingerMode> parse_finger_mode(const std::string& name);
const std::vector<std::string>& finger_mode_names();  // auto, off

struct FingerParams {
  double refinement = 4.0;   // the hand's voxels: the body's voxel over this
  int max_resolution = 192;  // voxels along the hand box's longest side, at most
  // The box reaches past the hand's joints by this many hand radii, or this share of their
  // extent, whichever is more.
  double box_padding = 2.0;
  double box_reach = 0.35;
  double apart_share = 0.5;  // of its length a finger's own branch must be
  int min_fingers = 3;       // fewer apart: a mitten, left as it is
  double spur_length = 1.5;  // as RigParams::spur_length, on the hand's grid
  double loop_length = 8.0;  // as RigParams::loop_length (fingers touching at the tips)
  unsigned threads = 0;
};

struct HandReport {
  int hand = -1;          // the hand joint, in the skeleton refine_hands leaves
  int resolution = 0;     // voxels along the hand box's longest side
  double voxel_size = 0;  // in mesh units
  int tips = 0;           // end points of the hand's fine skeleton, besides the wrist's
  int apart = 0;          // of those, fingers apart over at least apart_share of their length
  bool grafted = false;   // the fingers replaced the hand's coarse subtree
};

struct FingerReport {
  std::vector<HandReport> hands;
  int fingers = 0;  // chains grafted, over all hands
};

// The joints labelled hand whose parent is not labelled hand: where each arm's hand starts.
std::vector<int> hand_joints(const Skeleton& skeleton, const JointLabels& labels);

// Replaces, on each hand whose fingers are apart, the hand joint's subtree with one chain per
// finger (knuckle, two joints at 45% and 75% of the finger's length, tip: 4 joints), named
// `fingerN_K`, each inside the body's fine solid. `body` is the one the skeleton was made from.
// The other joints keep their order (parents first, depth first); cut bones that touch a removed
// joint are dropped. Throws Cancelled.
void refine_hands(Skeleton& skeleton, const BodySolid& body, const std::vector<int>& hands,
                  const FingerParams& params, FingerReport* report = nullptr,
                  const Progress& progress = {});

// On each arm whose hand (or the forearm's end, where the arm's labels stop short of it) has three
// to five chains hanging from one joint to an end joint, with no branching, labels them: the thumb
// is the chain whose first joint lies farthest from the other chains' first joints, then index to
// pinky by distance from the thumb's. Each chain's joints get segments 1, 2, 3 from the knuckle
// (further joints 3), and its end joint `tips` = 1 and no segment. The joint they hang from
// becomes `hand`. Call after label_joints; a hand with no such chains is left as it is.
void label_fingers(const Skeleton& skeleton, JointLabels& labels);

}  // namespace a3d
