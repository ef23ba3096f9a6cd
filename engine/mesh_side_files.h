// The files a mesh file needs beside it to be read whole: a .gltf's buffers and images (its
// URIs, data: URIs aside), a .glb's external images, an OBJ's mtllib files and the images
// those name (every map_ statement, bump, disp, decal, refl, norm). A project package copies
// them with the mesh so that it opens with its textures after the source folder is gone.
#pragma once

#include "engine/mesh_io.h"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace a3d {

// The names `bytes` (the contents of `file`) gives for its side files, as paths relative to
// `file`'s folder with '/' between names (percent-escapes decoded, '\' read as '/'), each
// once, in the order the file names them. `side_files` reads the ones that name more (an
// OBJ's .mtl); those it cannot read are still listed. Other formats: none. A malformed glTF
// gives none: reading it says what is wrong.
std::vector<std::string> mesh_side_file_names(std::string_view bytes,
                                              const std::filesystem::path& file,
                                              const SideFileReader& side_files);

// The file of an .mtl map statement's arguments ("-s 1 1 1 -clamp on skin tone.png" gives
// "skin tone.png"): options and their values skipped, the rest, blanks and all, is the name.
std::string mtl_map_file_name(std::string_view arguments);

// Whether a side file's name stays inside the mesh's folder (relative, no "..").
bool is_inside_name(const std::string& name);

}  // namespace a3d
