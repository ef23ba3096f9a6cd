// Bringing the viewport's renderers up to date with the document: the mesh, the rig's layers
// (skeleton, voxel points, comparison graphs, the file's own skeleton), the heat map, the
// posed surface and the highlighted part. Each is uploaded only when its revision changed.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/panels.h"

namespace a3d {

// Uploads what changed since the renderers last saw the state (the revisions kept in
// `viewport`), and stands the grid on the camera's up axis. Returns whether anything was
// uploaded: the viewport's picture is then new.
bool upload_viewport_changes(const AppState& state, ViewportResources& viewport);

// The mesh's look as material shading draws it, in the renderer's order: each halfedge
// vertex's texture coordinate (of its raw vertex; the first UV set), each face's material (of
// the source mesh its first corner is in), the materials' base colour factor and texture, and
// the images decoded (one that is not gives an empty image, and a line in `problems`), and
// which vertices share a normal: those at one position with one file normal (or none).
SurfaceLook surface_look(const LoadedMesh& mesh, std::vector<std::string>* problems = nullptr);

}  // namespace a3d
