// The file's own rig (animation/file_rig.h) as the commands and the window take it: read from
// a mesh file, or from a project package's copy of one; and whether a glTF file is one of our
// own exports, which open with their rig and clips without being asked (docs/formats.md).
#pragma once

#include "animation/file_rig.h"
#include "engine/mesh_io.h"

#include <filesystem>
#include <string_view>

namespace a3d {

// The rig of `file` (read again for its motion), whose surface read as `skeleton` with
// `vertex_count` vertices; `bytes`, when not empty, are the file's contents (a project's copy;
// `file` then only names it). OFF and OBJ files have no bones. Throws FileRigError and
// MeshReadError naming the file.
FileRig read_file_rig(const std::filesystem::path& file, const FileSkeleton& skeleton,
                      std::size_t vertex_count, std::string_view bytes = {});

// Whether a .glb's or .gltf's bytes say they were written by Animate3D (asset.generator, as
// engine/gltf_writer.cpp writes it); false for anything else, damaged files included.
bool is_animate3d_gltf(std::string_view bytes);
// The same for a file on disk (false when it cannot be read or is no glTF).
bool is_animate3d_gltf_file(const std::filesystem::path& file);

}  // namespace a3d
