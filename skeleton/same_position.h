// Which vertices share a position, for the skeleton stages that compare positions, not
// indices (distinct_triangles, the voxelizer's connected parts).
#pragma once

#include "engine/raw_mesh.h"

#include <vector>

namespace a3d {

// For every vertex, the lowest-numbered vertex at the same position (itself when it is the
// first there, or when its position is not finite). -0.0 and +0.0 are one position.
std::vector<int> same_position_vertices(const RawMesh& mesh);

}  // namespace a3d
