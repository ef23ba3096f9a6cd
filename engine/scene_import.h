// Game and interchange scene files read through the Open Asset Import Library (assimp):
// glTF 2 (.glb, .gltf), FBX, COLLADA (.dae, and .zae archives), DirectX (.x), Source (.smd),
// MilkShape 3D (.ms3d), PLY and STL. OFF and OBJ keep their own readers (mesh_io.h), which
// read_raw_mesh picks by extension; these formats go through read_scene.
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
// A file that cannot be read (empty, truncated, corrupt, an external buffer missing, no
// triangles) raises MeshReadError naming the file and the problem.
#pragma once

#include "engine/mesh_io.h"
#include "engine/raw_mesh.h"

#include <filesystem>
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
// other files (a .gltf with external buffers) cannot be read this way.
ImportedScene parse_scene(std::string_view bytes, const std::filesystem::path& file,
                          MeshWarnings& warnings);

// parse_scene without the isolation: assimp runs in this process, so a crash or a hang in it
// is this process's. parse_scene runs exactly this in its child; the fuzz targets
// (tests/fuzz) call it directly so that the sanitizers see the conversion.
ImportedScene parse_scene_in_process(std::string_view bytes, const std::filesystem::path& file,
                                     MeshWarnings& warnings);

}  // namespace a3d
