// Reading and writing OFF and OBJ meshes; reading the scene formats of scene_import.h
// (glTF, FBX, COLLADA, DirectX, SMD, MilkShape 3D, PLY, STL) through the same calls.
//
// OFF: `#` comments, the OFF/COFF/NOFF/CNOFF/STOFF header family (counts on the header line
// or the next), per-vertex colours (0-1 floats or 0-255 integers), n-gon faces.
// OBJ: v (with optional colours), vt, vn, f with v, v/t, v//n and v/t/n corners, negative
// (relative) indices, n-gons, `\` line continuation, groups and objects, materials from
// mtllib/usemtl (parse_obj_scene); lines and points are ignored with a warning. UTF-16 files (with
// a byte-order mark) are decoded. Polygons are split into triangles by ear clipping in their own
// plane, so concave faces stay inside their outline.
//
// A file that cannot be read as a surface raises MeshReadError naming the file, the line
// and the problem; anything dropped on the way (a degenerate polygon, an unsupported
// element) is reported in the warnings.
#pragma once

#include "engine/imported_scene.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>

#include <cstdint>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// Parses file contents already in memory; `file` only names the source in messages.
// parse_obj reads the surface alone, its vertices in the file's order and numbering, as
// Animate3D read OBJ before it kept looks (a project saved then holds weights for these).
RawMesh parse_off(std::string_view text, const std::filesystem::path& file, MeshWarnings& warnings);
RawMesh parse_obj(std::string_view text, const std::filesystem::path& file, MeshWarnings& warnings);

// Every extension read_raw_mesh takes, lower case with the dot: ".off", ".obj", then
// scene_file_extensions().
const std::vector<std::string>& mesh_file_extensions();

// Reads a mesh file, the reader chosen by extension (case-insensitive): OFF and OBJ here,
// the scene formats through read_scene (the mesh at the file's rest pose; its skeleton, if
// any, is left out: read_scene gives it).
RawMesh read_raw_mesh(const std::filesystem::path& file, MeshWarnings& warnings);
// The same for a file's bytes already in memory; `file`'s extension picks the reader.
RawMesh parse_mesh(std::string_view bytes, const std::filesystem::path& file,
                   MeshWarnings& warnings);

// An OBJ with its look (what read_mesh_file gives for .obj): `vt` (one UV set), `vn`, and
// the materials of its `mtllib` files (Kd, d or Tr, Ns, Ke, map_Kd as PNG or JPEG bytes),
// read through `side_files` (nullptr: none can be read; materials keep their names, with a
// warning). One SourceMesh per (o/g name, usemtl material) pair that has faces, named after
// the group (group.material when a group has several), the material, or the file. A file
// with none of vt, vn and usemtl reads exactly as parse_obj. Otherwise a vertex is one
// (position, vt, vn) corner combination of one source mesh, so seams become several vertices
// at one place; vertex order: mesh by mesh (in the order their first faces come), within a
// mesh each position it is first to use, in the file's order, then the seams' copies as
// faces first use them (a file whose meshes keep their vertices together and need no copies
// keeps its numbering). A missing .mtl or image is a warning naming it, never an error.
ImportedScene parse_obj_scene(std::string_view text, const std::filesystem::path& file,
                              const SideFileReader* side_files, MeshWarnings& warnings);

// Any mesh file, the reader chosen by extension: read_raw_mesh's surface with the scene
// formats' skeleton and stated up axis (OFF and OBJ state neither).
ImportedScene read_mesh_file(const std::filesystem::path& file, MeshWarnings& warnings);
ImportedScene parse_mesh_file(std::string_view bytes, const std::filesystem::path& file,
                              MeshWarnings& warnings);

// The up axis for a mesh: the user's when given, else the file's, else guess_up_axis's.
UpAxisChoice choose_up_axis(const ImportedScene& scene, std::optional<UpAxis> user);

// Writes OFF or OBJ (by extension) atomically, with every coordinate written so that it
// reads back bit for bit. Throws FileError.
void write_mesh(const std::filesystem::path& file, const RawMesh& mesh);

}  // namespace a3d
