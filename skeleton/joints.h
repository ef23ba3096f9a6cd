// Pipeline stage 5: from the pruned skeleton's branches to joints (thesis section 3.3).
//
// Each branch (end and junction points split the skeleton) is smoothed with a 5-point moving
// average, ends fixed (eq. 3.15). Chord-to-point distance accumulation (Han and Poston, eq.
// 3.16, unsigned in 3-D) measures how much the branch bends at each point; joints go where
// the normalised value is a local maximum above the threshold. End and junction points are
// always joints. Straight limbs have no bend, so a second cue marks knees and elbows: local
// minima of the maximal-ball radius (a limb narrows at its joints) that dip clearly below the
// radius on both sides. Last, every bone must stay in the body: where the straight bone
// strays from the skeleton curve by more than a fraction of the local radius, the farthest
// point becomes a joint too (Douglas-Peucker against the radius), so a gently curving tail
// or a knot gets as many bones as its curve needs.
#pragma once

#include "skeleton/curve_graph.h"

#include <glm/vec3.hpp>
#include <utility>
#include <vector>

namespace a3d {

// v_i = mean of p_{i-2} .. p_{i+2}; the window shrinks symmetrically near the fixed ends.
std::vector<glm::dvec3> smooth_polyline(const std::vector<glm::dvec3>& points, int window = 5);

// h_L(k) = sum over chords p_i -> p_{i+L} with i in [k-L, k] of the distance from p_k to the
// chord, divided by the largest value that sum could take for p_k (each distance is at most
// the path length from p_k to the nearer chord end). The result lies in [0, 1], 0 on a
// straight run and 1 where the curve folds back, and depends only on the shape near k, not
// its size: a sharp corner turning by 30, 45, 60 and 90 degrees gives 0.34, 0.50, 0.64 and
// 0.86, so the thesis's thresholds 0.4-0.6 mean turns of about 35 to 57 degrees.
std::vector<double> chord_to_point_distance_accumulation(const std::vector<glm::dvec3>& points,
                                                         int chord_length);

struct JointParams {
  double threshold = 0.5;           // normalised CPDA a bend needs to become a joint
  bool use_radius_cue = true;       // also place joints at clear narrowings
  double radius_dip = 0.15;         // how clear: the narrowing is this fraction below both sides
  double max_bone_deviation = 0.7;  // how far a bone may stray from the curve, in local radii
  // Chord length in multiples of the branch's median radius, at least 10 points: shorter
  // chords see only part of a bend the 5-point smoothing has rounded.
  double chord_radius_ratio = 3.0;
};

enum class JointKind { kEnd, kJunction, kLoop, kBend, kNarrowing, kCurve, kIsolated };

// Joints and the bones between them; may contain loops (the shape's handles).
struct JointGraph {
  std::vector<glm::dvec3> positions;  // world
  std::vector<double> radii;
  std::vector<JointKind> kinds;
  std::vector<std::pair<int, int>> bones;
  std::vector<std::vector<glm::dvec3>> smoothed_branches;  // for the viewport and tests
};

JointGraph place_joints(const CurveSkeleton& skeleton, const BranchGraph& graph,
                        const JointParams& params);

// Keeps an animator-sized joint count. Above `max_joints`, the in-between joints (bends,
// narrowings, curve points: a joint on two bones) whose removal straightens the body least go,
// one at a time (the distance from the joint to the bone that would replace its two, over its
// radius), so a many-legged body keeps every leg and loses its least visible bends. Below
// `min_joints`, a figure (four limb tips or more) gets a joint at the middle of its longest bone
// (length over radius), one at a time, so straight limbs get knees and elbows. Ends and
// junctions never move. Returns joints removed minus joints added.
int limit_joint_count(JointGraph& graph, int min_joints, int max_joints);

// Where a chain folds back on itself (its two bones meet at under 78 degrees) at a joint, and
// leaves it through a part less than half as thick (a ponytail hanging from the back of a
// head), the joint is the extremity of the thick part, which thinning gave no tip of its own:
// it gets an end joint, three quarters of its radius out along the fold's outer bisector.
// Returns how many it added.
int add_fold_tips(JointGraph& graph);

// Splits every bone longer than `max_length` into equal bones no longer than it (the new
// joints on the straight bone, kind kCurve), as animators give spines and tails several bones
// to bend smoothly. Returns how many joints it added.
int split_long_bones(JointGraph& graph, double max_length);

// Splits every bone longer than `max_radii` times its radius (the mean of its two joints') into
// equal bones no longer than that (kind kCurve): a thin chain (a tail, a trunk, a tentacle, a
// spider's leg) bends along its length, and an animator gives it a bone every few widths,
// however short it is against the body. Returns how many joints it added.
int split_thin_bones(JointGraph& graph, double max_radii);

}  // namespace a3d
