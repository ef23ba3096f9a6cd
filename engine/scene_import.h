// Game and interchange scene files: glTF 2 (.glb, .gltf) in this process (gltf_import.h, but
// for Draco-compressed files), and through the Open Asset Import Library (assimp) FBX, COLLADA
// (.dae, and .zae archives), DirectX (.x), Source (.smd), MilkShape 3D (.ms3d), PLY and STL. OFF
// and OBJ keep their own readers (mesh_io.h), which read_raw_mesh picks by extension; these formats
// go through read_scene.
//
// What comes out is what the rest of Animate3D works on: one RawMesh holding every mesh of
// the file, in the file's own scene coordinates (each node's transform applied, no axis or
// unit conversion), at the rest pose the file's node hierarchy describes:
// - a skinned mesh (one with bones) is placed by its bones, every vertex at
//   sum_b w_b * (global(node of b) * offset_b) * v, weights normalised to sum to 1. Taking
//   the mesh node's transform instead is wrong for files whose bind pose differs from their
//   node pose (BCN_Epileptic.X's head would float above its body);
// - an unskinned mesh is placed by its node: global(node) * v, once for each node that
//   shows it.
// Polygons are triangulated; vertices are neither welded nor dropped (loaders that give
// each face corner its own vertex stay that way), so vertex i of a mesh is vertex i of the
// file as assimp reads it. Lines and points are not surface and are left out with a warning.
//
// When the file has bones, its skeleton comes too, as plain data (FileSkeleton): every bone
// node, the nodes between the bones and their lowest common ancestor (so the bones form one
// tree, rooted at that ancestor), and the nodes below a bone that hold no mesh (the bone
// tails some exporters write, Blender's `NAME_end`), each at its global translation in the
// same rest pose as the mesh.
//
// The file's look comes with it (ImportedScene::look, mesh_look.h), per vertex of that RawMesh:
// one SourceMesh per mesh placed (its name, its node's name: "" for a glTF node without one,
// which assimp calls "nodes[i]"), the normals and tangents turned as the positions are (a
// mesh without normals, beside one with, gets area-weighted ones), every texture coordinate
// set as assimp gives it (V up), the vertex colours' alpha, the materials used (glTF's PBR
// metallic-roughness as the file has it; other formats' diffuse colour and map, opacity, and
// roughness from shininess, docs/formats.md) and their PNG and JPEG images: embedded ones,
// and for read_scene files beside the source. An image that cannot be had (missing, another
// format, or any file beside a parse_scene source, which has no folder) is left out with a
// warning naming it.
//
// A file that cannot be read (empty, truncated, corrupt, an external buffer missing, no
// triangles) raises MeshReadError naming the file and the problem.
//
// read_scene_motion reads the same files as motion: the skeleton and its animations, sampled
// into plain numbers (SceneMotion). It needs no triangles, so a skeleton with clips and no
// skin (Mixamo's "without skin" downloads) reads.
#pragma once

#include "engine/imported_scene.h"
#include "engine/raw_mesh.h"

#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// The extensions read_scene takes, lower case with the dot: ".glb", ".gltf", ".fbx", ...
const std::vector<std::string>& scene_file_extensions();
// Whether `file`'s extension (any case) is one of them.
bool is_scene_file(const std::filesystem::path& file);

// Reads a scene file from disk; files it refers to (a .gltf's .bin buffers) are looked up
// beside it.
ImportedScene read_scene(const std::filesystem::path& file, MeshWarnings& warnings);

// The same for a file's bytes already in memory (a project package's copy); the format is
// taken from `file`'s extension, which also names the source in messages. A file that needs
// other files (a .gltf with external buffers) cannot be read this way, and images beside it
// are left out (read_scene the file where its images lie to have them).
ImportedScene parse_scene(std::string_view bytes, const std::filesystem::path& file,
                          MeshWarnings& warnings);

// parse_scene without the isolation: assimp runs in this process, so a crash or a hang in it
// is this process's. parse_scene runs exactly this in its child; the fuzz targets
// (tests/fuzz) call it directly so that the sanitizers see the conversion.
ImportedScene parse_scene_in_process(std::string_view bytes, const std::filesystem::path& file,
                                     MeshWarnings& warnings);

// A joint's transform relative to its parent joint: translation * rotation * scale.
struct SceneJointPose {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
};

// A transform as translation, rotation and scale (a zero or sheared scale still gives a unit
// rotation), and back.
SceneJointPose scene_joint_pose(const glm::dmat4& transform);
glm::dmat4 scene_joint_matrix(const SceneJointPose& pose);

// One of the file's animations (aiAnimation), sampled at `rate` from time 0 to its duration.
// `rate` is the file's frame rate where the format's ticks are frames (ticks per second of at
// most 240: FBX's time mode, SMD's frame rate), else 30 (glTF's and COLLADA's milliseconds,
// DirectX's 4800 ticks a second state no frame rate).
struct SceneAnimation {
  std::string name;                   // as the file spells it; may be empty
  double rate = 30.0;                 // samples per second
  int frames = 0;                     // samples, the first at time 0, the last at the duration
  int joints = 0;                     // skeleton joints it has keys for
  std::vector<SceneJointPose> local;  // frames * joint count, frame after frame
};

// A file's skeleton as motion sees it: the bone nodes and the nodes its animations move
// (nodes holding a mesh excepted), the nodes between them up to their lowest common ancestor,
// and the mesh-free nodes below them (bone tails). Assimp's `$AssimpFbx$` pivot helpers
// (Translation, PreRotation, Rotation, ... nodes that its FBX reader inserts) are no joints:
// each is folded into the joint below it, whose local transform is the product of theirs and
// its own. The root joint's local transform is its global one (what lies above it is still).
struct SceneMotion {
  std::vector<std::string> names;    // the nodes' names as the file spells them
  std::vector<int> parents;          // -1 for the root; parents before children (file order)
  std::vector<SceneJointPose> rest;  // the node hierarchy's own pose
  std::vector<SceneAnimation> animations;
  std::optional<UpAxisChoice> file_up_axis;  // as for ImportedScene
};

// The skeleton and animations of a scene file, isolated as read_scene is. A file with no
// skeleton has no joints; one with no animation has none. Throws MeshReadError as read_scene
// does, except that a file with no triangles (or no meshes at all) reads.
SceneMotion read_scene_motion(const std::filesystem::path& file, MeshWarnings& warnings);
// The same for a file's bytes already in memory (a project package's copy), isolated.
SceneMotion parse_scene_motion(std::string_view bytes, const std::filesystem::path& file,
                               MeshWarnings& warnings);
// The same for bytes, in this process (for the fuzz targets, as parse_scene_in_process).
SceneMotion parse_scene_motion_in_process(std::string_view bytes, const std::filesystem::path& file,
                                          MeshWarnings& warnings);

// read_scene and read_scene_motion through assimp for glTF too (which they read in this
// process, gltf_import.h, but for Draco-compressed files): what the two readers give is
// compared by the tests.
ImportedScene read_scene_with_assimp(const std::filesystem::path& file, MeshWarnings& warnings);
SceneMotion read_scene_motion_with_assimp(const std::filesystem::path& file,
                                          MeshWarnings& warnings);

}  // namespace a3d
