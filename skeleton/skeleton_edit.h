// Edits of a control skeleton's rest pose, as an animator fixes a rig the pipeline made:
// rename, move, delete, split a bone, reparent. Pure functions on a Skeleton, so the window,
// scripts and tests share one definition of what each edit does.
//
// Every structural edit keeps the Skeleton's invariant (parents before children) and returns
// where each old joint went (`new_index[old]`, -1 for a deleted one), so the skin weights and
// anything else indexed by joint can follow (remap_skin_weights).
//
// Rest frames (Skeleton::rest_rotations, a template's bone roll) travel with the joints:
// where an edit moves, removes or splits off the child a joint's frame pointed along its bone
// at, that frame turns by the smallest rotation to point along the bone again, so its roll
// stays; a split's new joint takes the frame of the bone it splits (docs/formats.md).
#pragma once

#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace a3d {

struct SkeletonEdit {
  Skeleton skeleton;
  std::vector<int> new_index;  // per old joint, its index in `skeleton`; -1 when deleted
  int focus = -1;              // the joint the edit is about, in the new skeleton
};

// Each returns an empty string when the edit can be made, else why not, in words for the user;
// `out` is written only on success.
std::string rename_joint(const Skeleton& skeleton, int joint, const std::string& name,
                         SkeletonEdit& out);
std::string move_joint(const Skeleton& skeleton, int joint, const glm::dvec3& position,
                       SkeletonEdit& out);
// Every joint renamed at once (a naming preset): `names` has one valid, unique name per joint.
std::string rename_joints(const Skeleton& skeleton, const std::vector<std::string>& names,
                          SkeletonEdit& out);
// The joint goes; its children hang from its parent (a deleted root's children become roots).
// Loop bones that ended at it go with it. `focus` is the parent (-1 for a root).
std::string delete_joint(const Skeleton& skeleton, int joint, SkeletonEdit& out);
// A new joint halfway along the bone from `joint`'s parent to `joint`, which becomes the new
// joint's child. Named `joint`'s name with ".mid" (".mid.1", ... when taken). `focus` is it.
std::string split_bone(const Skeleton& skeleton, int joint, SkeletonEdit& out);
// `joint` (with its subtree) hangs from `parent` instead, or becomes a root for -1. Refused
// when `parent` is `joint` or below it (a cycle).
std::string reparent_joint(const Skeleton& skeleton, int joint, int parent, SkeletonEdit& out);

// Weights made for the skeleton before an edit, carried to the skeleton after it: an
// influence on a deleted joint, or on a joint that no longer has a child (and so moves
// nothing), passes to the nearest ancestor that still has one; each vertex keeps its four
// largest, renormalised. A stand-in until the weights are computed again for the new bones;
// empty when the new skeleton has no bone.
SkinWeights remap_skin_weights(const SkinWeights& weights, const Skeleton& before,
                               const SkeletonEdit& edit);

}  // namespace a3d
