// glTF 2.0 files written from plain data: triangle meshes with normals, texture coordinates,
// vertex colours and PBR metallic-roughness materials with their images, optionally skinned by
// a tree of joint nodes under one armature node, and key-frame animations of those nodes.
//
// The writer knows glTF, nothing of Animate3D's skeletons or clips (app/document/gltf_export.h
// turns those into a GltfScene). What it writes (docs/formats.md, "glTF 2.0 export"):
//   scene 0: node "Armature" (no transform) holding the joint nodes, children under parents,
//            then one node per mesh part, named as the part's node, at the scene's root with
//            the skin (the validator requires a skinned mesh's node to be a root without a
//            transform); each part is a glTF mesh of its own name with one primitive;
//   one buffer: per part its positions, normals (VEC3 float), tangents (VEC4 float, where
//            given), TEXCOORD_n (VEC2 float),
//            COLOR_0 (VEC3 or VEC4 float), JOINTS_0 (VEC4 unsigned byte, or unsigned short
//            past 256 joints), WEIGHTS_0 (VEC4 float) and indices (unsigned short or int,
//            counted from the part's first vertex); the inverse bind matrices (MAT4 float);
//            each animation's times and values; then the images' bytes;
//   materials as given; one texture per image, all with one repeating, linear sampler.
// A part without triangles is left out (an accessor of no elements is invalid); a scene with
// none has no meshes: a skeleton and its animations alone.
// Accessor min and max are those of the float data actually written, as the validator checks.
// A .glb holds the JSON and the buffer as its two chunks, the images in buffer views; a .gltf
// holds the buffer embedded as a base64 data URI and, written by write_gltf, its images as
// files beside it (gltf_image_file_names), referred to by relative URIs.
#pragma once

#include "engine/mesh_look.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace a3d {

struct GltfJoint {
  std::string name;
  int parent = -1;  // index into GltfScene::joints, -1: directly under the armature node
  glm::dvec3 translation{0.0};              // relative to the parent's frame
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // relative to the parent's frame
};

enum class GltfPath { kTranslation, kRotation, kScale };
enum class GltfInterpolation { kStep, kLinear };

struct GltfChannel {
  int joint = 0;  // index into GltfScene::joints
  GltfPath path = GltfPath::kRotation;
  GltfInterpolation interpolation = GltfInterpolation::kLinear;
  std::vector<float> times;  // seconds, strictly increasing, from 0
  // One per time: xyz for translation and scale, xyzw (glTF's order) for rotation.
  std::vector<glm::dvec4> values;
};

struct GltfAnimation {
  std::string name;
  std::vector<GltfChannel> channels;
};

// One of the source's meshes: a range of GltfScene's vertices and of its triangles (whose
// corners lie in the vertex range), written as one glTF mesh shown by one node.
struct GltfMeshPart {
  std::string name;       // the glTF mesh's name
  std::string node_name;  // its node's; empty: the mesh's name
  int material = -1;      // index into GltfScene::materials; -1: glTF's default material
  int first_vertex = 0, vertex_count = 0;
  int first_triangle = 0, triangle_count = 0;
  int uv_sets = 0;  // TEXCOORD_0 .. TEXCOORD_{uv_sets-1}, from GltfScene::uvs
};

struct GltfScene {
  std::string mesh_name = "mesh";
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // one unit vector per position
  std::vector<std::array<int, 3>> triangles;

  // The look (engine/mesh_look.h's materials and images, which are glTF's own model).
  std::vector<glm::vec4> tangents;          // TANGENT: empty, or one per position (mesh_look.h)
  std::vector<std::vector<glm::vec2>> uvs;  // per set, one per position, V down as glTF's
  std::vector<glm::vec4> colors;            // COLOR_0: empty, or one RGBA in [0, 1] per position
  bool color_alpha = false;                 // COLOR_0 as VEC4; else VEC3 (alpha unused)
  std::vector<MeshMaterial> materials;
  std::vector<MeshTexture> images;  // MeshTextureRef::texture indexes these (one texture each)
  std::vector<GltfMeshPart> parts;  // empty: one part of all, named mesh_name

  // The skin; no joints: a mesh alone. Joints come parents first.
  std::string armature_name = "Armature";
  std::vector<GltfJoint> joints;
  std::vector<glm::dmat4> inverse_bind;  // one per joint
  // Per vertex, up to four joints (indices into `joints`) and their weights; unused slots
  // hold joint 0 with weight 0. Weights are written as given (see normalize_gltf_weights).
  std::vector<std::array<int, 4>> vertex_joints;
  std::vector<std::array<float, 4>> vertex_weights;

  std::vector<GltfAnimation> animations;
};

// Area-weighted vertex normals: each triangle adds its cross product (twice its area along its
// normal) to its corners, then each sum is normalised. A vertex no triangle with area touches
// gets +Y, so every normal is a unit vector.
std::vector<glm::vec3> area_weighted_normals(const std::vector<glm::vec3>& positions,
                                             const std::vector<std::array<int, 3>>& triangles);

// The weights made exact for glTF consumers: negative ones dropped, the rest divided by their
// sum in float, and the largest then set to 1 minus the others (summed in double, as the
// Khronos validator sums them), so |sum - 1| is a float rounding at most. Slots with weight
// 0 get joint 0, as the validator asks. A vertex with no weight at all gets joint 0 at 1.
void normalize_gltf_weights(std::array<int, 4>& joints, std::array<float, 4>& weights);

// The whole file: a .glb's bytes, or a .gltf's JSON with the buffer embedded. A .gltf's
// images are in the buffer too, unless `image_uris` (one per image) names where they are.
std::string format_glb(const GltfScene& scene);
std::string format_gltf(const GltfScene& scene, const std::vector<std::string>& image_uris = {});

// The file names a .gltf's images get beside it: each image's own name (its last path part,
// with .png or .jpg added when it has no such extension), or, when it has none or another
// image or the .gltf itself already has that name (case aside), "<stem>_image<i>.png|.jpg".
std::vector<std::string> gltf_image_file_names(const GltfScene& scene,
                                               const std::filesystem::path& gltf_file);

// By `file`'s extension (.glb or .gltf, any case; anything else is an a3d::Error of kind usage),
// written atomically (write_file_atomically); a .gltf's images first, beside it, by
// gltf_image_file_names (replacing files of those names). Throws FileError when it cannot be
// written.
void write_gltf(const std::filesystem::path& file, const GltfScene& scene);

}  // namespace a3d
