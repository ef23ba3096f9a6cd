// glTF 2.0 export of a rigged, animated character: the glue between Animate3D's data
// (RawMesh, Skeleton, SkinWeights, Clip) and the file writer (engine/gltf_writer.h), shared by
// `animate3d export` and the window's File > Export glTF.
//
// Joint rests. Our joints have positions only; their rotation axes are the mesh's axes as the
// parents turned them (animation/pose.h). glTF and Blender want each bone to have a frame, so
// joint j gets a rest rotation Q_j (in the mesh's frame) whose +Y axis points from the joint
// to its main child: the child with the most joints below it, ties going to the farthest
// child. Q_j is the smallest rotation taking the parent's +Y (world +Y for a root) onto the
// bone, composed with the parent's Q, so rolls follow the chain instead of flipping. A joint
// with no child, or whose main child sits on it, keeps its parent's Q (identity for a root).
//
// A skeleton conformed to an engine template (skeleton/rig_template.h) brings its own Q_j
// (Skeleton::rest_rotations: the template's bone axis along the bone, its hinge axis the same
// on both sides), and those are written instead.
//
// With B_j = T(p_j) Q_j the rest frame (p_j the rest position) and our skinning transform
//   S_j = S_parent T(p_j) T(t_j) R_j Sc_j T(-p_j)     (animation/pose.h),
// a node whose global transform is N_j = S_j B_j skins exactly as we do, since glTF skins by
// N_j B_j^-1. Its transform relative to its parent's node, N_parent^-1 N_j, is then
//   translation  Q_parent^-1 (p_j - p_parent + t_j)
//   rotation     Q_parent^-1 R_j Q_j
//   scale        Q_j^-1 Sc_j Q_j, which is Sc_j for a uniform scale (a non-uniform one is
//                written as the diagonal of that matrix, exact only along the bone's axes)
// and at rest (t = 0, R = I, Sc = I) it is the node's rest transform. The inverse bind matrix
// is B_j^-1 = Q_j^-1 T(-p_j).
//
// Clips: every track becomes up to three channels (rotation always; translation and scale
// where they leave the rest). A track whose spans are all constant is written STEP, all
// linear LINEAR, both at its keys (plus the range's first and last frame, so every channel
// spans the clip); anything else (smooth keys, a mix, keys outside the range) is baked to
// LINEAR at every frame of the range, sampled with our own interpolation. Time of frame F is
// (F - first frame) / frame rate. Left and right multiplication by unit quaternions keeps
// spherical interpolation, so LINEAR reproduces our linear rotations exactly.
//
// The look (engine/mesh_look.h): one glTF mesh per source mesh, each in its own root node
// named as the source's node and skinned by the one skin; its normals, TEXCOORD_n (V turned
// to glTF's downward V: 1 - v), COLOR_0 (RawMesh::colors, with the look's alpha when it has
// one), materials and images (embedded in a .glb, files beside a .gltf).
//
// Up axis: --up z maps (x, y, z) to (x, z, -y) (a -90 degree turn about X) before anything
// else, on the mesh, the joints and every transform of the clips.
#pragma once

#include "animation/clip.h"
#include "engine/gltf_writer.h"
#include "engine/mesh_look.h"
#include "engine/raw_mesh.h"
#include "engine/up_axis.h"
#include "skeleton/skeleton.h"
#include "skeleton/skin_weights.h"

#include <filesystem>
#include <string>
#include <vector>

namespace a3d {

struct NamedClip {
  std::string name;  // the glTF animation's name (a file's stem)
  const Clip* clip = nullptr;
};

struct GltfExportInput {
  const RawMesh* mesh = nullptr;
  std::string mesh_name = "mesh";  // the glTF mesh's name when the look has no meshes
  // What the file had beyond the surface (normals, texture coordinates, materials, images, its
  // separate meshes), for RawMesh's vertices and triangles; null or empty: one grey mesh with
  // area-weighted normals (vertex colours still from RawMesh::colors).
  const MeshLook* look = nullptr;
  const Skeleton* skeleton = nullptr;    // null: the mesh alone
  const SkinWeights* weights = nullptr;  // required with a skeleton
  std::vector<NamedClip> clips;
  bool z_up = false;  // the mesh is Z-up: turn everything into glTF's Y-up
};

struct GltfExportReport {
  std::size_t vertices = 0, triangles = 0, joints = 0, animations = 0, channels = 0;
  std::vector<std::string> warnings;  // clip tracks naming joints the skeleton lacks
};

// Per joint, its main child (the child with the largest subtree, ties to the farthest), or -1.
std::vector<int> main_children(const Skeleton& skeleton);

// Per joint, its rest rotation Q_j in the mesh's frame (see above): the skeleton's own
// rest_rotations where it has one per joint.
std::vector<glm::dquat> joint_rest_rotations(const Skeleton& skeleton);

// (x, y, z) -> (x, z, -y) (up_axis.h's y_up_from) and the same turn on transforms: what
// --up z applies.
glm::dvec3 z_up_to_y_up(const glm::dvec3& v);
JointTransform z_up_to_y_up(const JointTransform& transform);

// The plain scene the writer takes. Throws a3d::Error (bad input) when the weights do not fit
// the mesh or the skeleton.
GltfScene build_gltf_scene(const GltfExportInput& input, GltfExportReport* report = nullptr);

// build_gltf_scene, then write_gltf (atomic; by the extension, .glb or .gltf). Throws
// FileError when the file cannot be written.
GltfExportReport export_gltf(const std::filesystem::path& file, const GltfExportInput& input);

}  // namespace a3d
