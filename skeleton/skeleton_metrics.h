// How close a skeleton is to a reference skeleton (an artist's), in the measures rigging
// papers report, so that our rigs can be scored against hand-made ones. Pure functions of
// plain point sets: no GL, no UI, no file access; one function per quantity.
#pragma once

#include "skeleton/skeleton.h"

#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

// CD-J2J, the joint-to-joint chamfer distance of RigNet (Xu et al. 2020): the mean distance
// from each joint of `a` to the nearest joint of `b`, and the same from `b` to `a`, the two
// means averaged, then divided by `diagonal` (the mesh's bounding-box diagonal) so that
// models of any size compare.
//
// Inputs:
//   a, b      joint positions, in the same coordinates
//   diagonal  the normalising length, > 0
// Output: the distance as a fraction of `diagonal` (0 for identical sets); +infinity when
// one set is empty and the other is not (nothing to match), 0 when both are.
// Throws a3d::Error (internal) when `diagonal` is not a positive finite number.
double chamfer_joint_distance(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b,
                              double diagonal);

// The share of the reference's limb tips (hands, feet, head, tail) that one of our end
// joints reaches: a tip counts when some end joint lies within `radius` of it (inclusive).
// One end joint may serve two tips that lie close together.
//
// Inputs:
//   tips            the reference's limb-tip positions, not empty
//   our_end_joints  our skeleton's end joints (end_joint_positions)
//   radius          how far a tip may be from an end joint, >= 0 (the benchmark uses 10% of
//                   the mesh's bounding-box diagonal)
// Output: found tips / all tips, in [0, 1].
// Throws a3d::Error (internal) when `tips` is empty or `radius` is negative or not finite.
double limb_tip_recall(const std::vector<glm::dvec3>& tips,
                       const std::vector<glm::dvec3>& our_end_joints, double radius);

// The positions of the skeleton's end joints: those that meet exactly one bone of the
// skeleton graph (the tree's bones plus the cut loop bones), as count_end_joints counts them.
// A lone joint with no bone at all also ends its (one-joint) skeleton and is included.
std::vector<glm::dvec3> end_joint_positions(const Skeleton& skeleton);

// Every joint's position, in joint order.
std::vector<glm::dvec3> joint_positions(const Skeleton& skeleton);

}  // namespace a3d
