// File > Export glTF...: the document (mesh, rig, its clip) written as glTF 2.0 for Blender and
// game engines, through the same export_gltf as `animate3d export` (app/document/gltf_export.h).
// The export runs on the GUI thread: man.off (17495 vertices, 25 joints) with a 48-frame clip takes
// about 50 ms, file sync included (docs/benchmarks.md), as long as a few frames and less than a
// Save, so it needs no worker or progress bar.
#pragma once

#include "app/gui/app_state.h"

#include <filesystem>
#include <string>

namespace a3d {

// Fills the form: <name>.glb beside the project or mesh, the clips included when there are any.
void open_gltf_dialog(AppState& state);

// Writes the open document to `file` (.glb or .gltf): the mesh, the rig when there is one with
// weights that fit, and every clip of the document when `include_clip`; `z_up` turns a Z-up
// mesh into glTF's Y-up. Reports to the log and state.gltf_export (result or error); returns
// whether it wrote.
bool export_document_gltf(AppState& state, const std::filesystem::path& file, bool include_clip,
                          bool z_up);

// The dialog, while state.gltf_export.dialog_open.
void draw_gltf_dialog(AppState& state);

}  // namespace a3d
