// A scene file's content as plain data, between a format's reader and what Animate3D takes from
// it: the node tree, the meshes with their bones, the materials and images, the animations'
// keys. Two readers fill it (assimp's scene for FBX, COLLADA and the rest, scene_import.cpp;
// our own glTF reader, gltf_import.h), and one conversion turns it into the ImportedScene or
// SceneMotion of scene_import.h, so that every format places skinned vertices, builds the
// file's skeleton, hangs unweighted vertices and samples clips in the same way.
#pragma once

#include "engine/imported_scene.h"
#include "engine/mesh_look.h"
#include "engine/scene_import.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

struct SceneGraphNode {
  std::string name;              // as the reader names it (assimp's "nodes[i]" for glTF's unnamed)
  glm::dmat4 local{1.0};         // relative to its parent
  SceneJointPose rest;           // the same transform as translation, rotation and scale
  int parent = -1;               // -1 for the root, node 0
  std::vector<int> children;     // in the file's order
  std::vector<unsigned> meshes;  // indices into SceneGraph::meshes
};

struct SceneGraphBone {
  std::string name;        // the node it follows, by name
  glm::dmat4 offset{1.0};  // mesh space to the bone's space at the bind pose
  std::vector<std::pair<std::uint32_t, float>> weights;  // (vertex of the mesh, weight)
};

// One mesh (an aiMesh, a glTF primitive): its vertices and faces as the reader gives them, every
// face index already checked against the vertex count.
struct SceneGraphMesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;           // empty, or one per position
  std::vector<glm::vec3> tangents;          // empty, or one per position, with bitangents
  std::vector<glm::vec3> bitangents;        // empty, or one per position
  std::vector<glm::vec4> colors;            // empty, or one per position (the first colour set)
  std::vector<std::vector<glm::vec2>> uvs;  // per set, empty or one per position, V up
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::size_t lines_and_points = 0;  // faces of one or two corners, which are no surface
  std::size_t polygons_left = 0;     // faces of more corners that triangulation left
  std::vector<SceneGraphBone> bones;
  int material = -1;  // index into SceneGraph::materials; -1: none
};

// An image as a material names it: its bytes, or why it cannot be had (said as a warning
// when a mesh uses it).
struct SceneGraphImage {
  MeshTexture texture;
  std::string problem;  // empty when `texture` holds the image
};

template <typename Value>
struct SceneGraphKey {
  double time = 0.0;  // in ticks
  Value value{};
};

struct SceneGraphChannel {
  std::string node;  // the node it moves, by name
  std::vector<SceneGraphKey<glm::dvec3>> positions, scales;
  std::vector<SceneGraphKey<glm::dquat>> rotations;
};

struct SceneGraphAnimation {
  std::string name;
  double ticks_per_second = 0.0;  // 0: unknown
  double duration = 0.0;          // in ticks
  std::vector<SceneGraphChannel> channels;
};

struct SceneGraph {
  std::vector<SceneGraphNode> nodes;  // node 0 is the root; parents before children
  std::vector<SceneGraphMesh> meshes;
  // Materials whose texture references index `images` (not yet MeshLook::textures).
  std::vector<MeshMaterial> materials;
  std::vector<SceneGraphImage> images;
  std::vector<SceneGraphAnimation> animations;
};

// The ImportedScene of a scene graph (see scene_import.h for what it holds), up axis not set.
// Throws MeshReadError naming `file` (a node cycle, a vertex that is not a finite number, no
// triangles).
ImportedScene imported_scene_from(const SceneGraph& graph, const std::filesystem::path& file,
                                  MeshWarnings& warnings);
// The SceneMotion of a scene graph, up axis not set; a graph without triangles reads.
SceneMotion scene_motion_from(const SceneGraph& graph, const std::filesystem::path& file,
                              MeshWarnings& warnings);

// The file's extension in lower case with the dot, Ogre's ".mesh.xml" whole.
std::string scene_file_extension(const std::filesystem::path& file);

// For messages: how the user would call the format of `file` ("binary glTF", "FBX", ...).
std::string scene_format_name(const std::filesystem::path& file);

// An image's MIME type by its bytes' signature; TGA has none, so `kind` (its file name's
// extension, or an embedded image's format hint) says it. "" for none of the formats kept.
std::string image_mime_type(std::string_view bytes, const std::string& kind);

// A file name as a glTF URI writes it (%20 for a space) read back.
std::string percent_decoded(const std::string& text);

}  // namespace a3d
