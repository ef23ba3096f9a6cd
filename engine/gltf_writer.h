// glTF 2.0 files written from plain data: one triangle mesh with normals, optionally skinned
// by a tree of joint nodes under one armature node, and key-frame animations of those nodes.
//
// The writer knows glTF, nothing of Animate3D's skeletons or clips (app/gltf_export.h turns
// those into a GltfScene). What it writes (docs/formats.md, "glTF 2.0 export"):
//   scene 0: node "Armature" (no transform) holding the joint nodes, children under parents,
//            and the mesh node at the scene's root with the skin (the validator requires a
//            skinned mesh's node to be a root without a transform);
//   one buffer: positions, normals (VEC3 float), indices (unsigned short or int), JOINTS_0
//            (VEC4 unsigned byte, or unsigned short past 256 joints), WEIGHTS_0 (VEC4 float),
//            the inverse bind matrices (MAT4 float), then each animation's times and values.
// Accessor min and max are those of the float data actually written, as the validator checks.
// A .glb holds the JSON and the buffer as its two chunks; a .gltf holds the buffer embedded as
// a base64 data URI, so the file travels alone.
#pragma once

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

struct GltfScene {
  std::string mesh_name = "mesh";
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // one unit vector per position
  std::vector<std::array<int, 3>> triangles;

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

// The whole file: a .glb's bytes, or a .gltf's JSON with the buffer embedded.
std::string format_glb(const GltfScene& scene);
std::string format_gltf(const GltfScene& scene);

// By `file`'s extension (.glb or .gltf, any case; anything else throws std::invalid_argument),
// written atomically (write_file_atomically). Throws FileError when it cannot be written.
void write_gltf(const std::filesystem::path& file, const GltfScene& scene);

}  // namespace a3d
