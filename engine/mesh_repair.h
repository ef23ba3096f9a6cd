// Repairs that make a real-world surface usable for solid operations (voxelizing, inside
// tests), applied to a copy: the user's mesh is never changed.
#pragma once

#include "engine/raw_mesh.h"

namespace a3d {

// Closes every boundary loop with a fan of triangles around a new vertex at the loop's
// centroid, so an open surface (cut holes, a missing cap) bounds a solid. Closed meshes come
// back unchanged. Returns how many loops were capped through `capped`.
RawMesh cap_boundary_loops(const RawMesh& mesh, int* capped = nullptr);

}  // namespace a3d
