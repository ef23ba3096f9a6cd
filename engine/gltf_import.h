// glTF 2.0 (.glb, .gltf) read in our own process: tinygltf (Debian's libtinygltf-dev, compiled
// into the project without its image decoders or file access: buffers and images come through
// a SideFileReader) parses the file, and every index and range it gives is checked before it is
// used. What comes out is the SceneGraph that assimp's reading gives (scene_graph.h: the same
// names, one mesh per primitive, the skins' bones and weights, the animations' keys in
// milliseconds), so read_scene and read_scene_motion give the same ImportedScene and SceneMotion
// for glTF through either reader.
//
// Checked as the text readers check their files: an accessor inside its buffer view, a buffer
// view inside its buffer, counts the file can hold, indices in range, every index into the
// file's arrays (accessors, nodes, meshes, skins, materials, textures, images) naming an element
// that exists, and a node tree without cycles or nodes shown twice. Anything else raises
// MeshReadError naming the file and what is wrong ("mesh 2 'Body' primitive 0: index 7 of its
// indices is vertex 1024 of 1000").
//
// Draco-compressed files (KHR_draco_mesh_compression) are assimp's to read: gltf_needs_assimp.
#pragma once

#include "engine/imported_scene.h"
#include "engine/scene_graph.h"
#include "engine/scene_import.h"

#include <filesystem>
#include <string_view>

namespace a3d {

// Whether the glTF's bytes use an extension this reader leaves to assimp (Draco compression).
bool gltf_needs_assimp(std::string_view bytes, const std::filesystem::path& file);

// The scene graph of a .glb or .gltf (by `file`'s extension) held in `bytes`; its buffers and
// images named by URI come through `side_files` (nullptr: none can be read; an image is then
// left out with a warning, a buffer is an error).
SceneGraph parse_gltf_graph(std::string_view bytes, const std::filesystem::path& file,
                            const SideFileReader* side_files, MeshWarnings& warnings);

// The file's ImportedScene (up axis Y, as glTF states) and SceneMotion, through the graph.
ImportedScene parse_gltf(std::string_view bytes, const std::filesystem::path& file,
                         const SideFileReader* side_files, MeshWarnings& warnings);
SceneMotion parse_gltf_motion(std::string_view bytes, const std::filesystem::path& file,
                              const SideFileReader* side_files, MeshWarnings& warnings);

}  // namespace a3d
