// Geometric questions about a triangle surface, answered exactly (no acceleration
// structure: every triangle is visited), for checks that must not share the voxel grid's
// approximations: is a joint inside the body, how far is it from the skin.
#pragma once

#include "engine/mesh.h"

#include <glm/vec3.hpp>

namespace a3d {

// The generalized winding number (Jacobson et al. 2013): the signed solid angle the surface
// covers seen from `point`, over 4 pi. 1 inside a closed outward surface, 0 outside, and a
// smooth fraction near holes, so an open mesh still answers sensibly.
double winding_number(const RawMesh& mesh, const glm::dvec3& point);

// Inside when the winding number's magnitude reaches one half (either orientation).
bool is_inside(const RawMesh& mesh, const glm::dvec3& point);

// Distance from `point` to the nearest point of any triangle.
double distance_to_surface(const RawMesh& mesh, const glm::dvec3& point);

}  // namespace a3d
