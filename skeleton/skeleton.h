// The control skeleton an animator poses: named joints in a tree (pipeline stage 6).
//
// build_joint_hierarchy turns the joint graph, which keeps the shape's loops, into a tree:
// - each loop is cut at its thinnest bone (the smallest maximal-ball radius at its two
//   joints), where two parts of the body merely touch or a handle is narrowest; the cut bones
//   are kept in `cut_bones` so the graph can be drawn whole;
// - the root is the most central junction (least eccentric: the smallest longest path along
//   the bones to any joint) of the largest component; a component with no junction is rooted
//   at its end joint with the larger radius. Further components get roots of their own;
// - joints are ordered parents first (root = 0), children in a fixed order, so the same
//   input always gives the same skeleton;
// - names: `root`, then per chain (a run of joints from a junction or root to the next end or
//   junction) `limbN_K` for chains that end at a limb tip and `spineN_K` for chains that end
//   at another junction, K counting from 1 along the chain.
#pragma once

#include "skeleton/joints.h"

#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

struct Joint {
  std::string name;
  int parent = -1;           // index of the parent joint, -1 for a root
  glm::dvec3 position{0.0};  // rest position in the mesh's own coordinates
  double radius = 0.0;       // maximal-ball radius at the joint
};

struct Skeleton {
  std::vector<Joint> joints;                   // parents before children
  std::vector<std::pair<int, int>> cut_bones;  // graph bones left out of the tree, one per loop
  // Per joint, its bone's rest frame in the mesh's frame (an engine template's convention,
  // skeleton/rig_template.h), or empty: exports then derive one (app/document/gltf_export.h). Used
  // only while it has one entry per joint.
  std::vector<glm::dquat> rest_rotations;

  int bone_count() const;               // joints with a parent
  double bone_length(int joint) const;  // from the joint to its parent; 0 for a root
  std::vector<int> child_counts() const;
  int find(const std::string& name) const;  // -1 when absent
};

Skeleton build_joint_hierarchy(const JointGraph& graph);

// What every file format and the rename command accept: 1-64 of A-Z a-z 0-9 _ . - :
// (the colon for namespaced names such as Mixamo's `mixamorig:Hips`)
bool is_valid_joint_name(const std::string& name);

// Counted in the skeleton graph (the tree's bones plus the cut loop bones): an end joint
// meets one bone (a limb tip), a junction joint three or more.
int count_end_joints(const Skeleton& skeleton);
int count_junction_joints(const Skeleton& skeleton);
// Joints without a parent: one per tree.
int count_roots(const Skeleton& skeleton);

// Moves every joint that `body` (a closed surface) does not enclose (a tip the voxels left a hair
// outside a thin finger, where the voxel's centre was inside but the skin runs between it and the
// joint) along its bone toward its parent (a root toward its first child) to the first of twenty
// steps that is inside. Only joints for which `near_surface` says true are tested (the exact
// winding number costs a pass over the triangles). Returns how many joints moved; one with no
// inside point on its bone stays.
int move_joints_inside(Skeleton& skeleton, const RawMesh& body,
                       const std::function<bool(const glm::dvec3&)>& near_surface);

}  // namespace a3d
