// A coordinate frame that moves with the shape, so the skeleton does too.
//
// Origin at the surface's area-weighted centroid; axes along its principal directions
// (largest spread first) from the area-weighted second moments of the triangles; each of the
// first two axes points to the side with the positive third moment (the heavier tail), the
// third completes a right-handed frame. Rotating or translating the mesh rotates and
// translates this frame with it, so a grid laid in it sees the same shape.
//
// Moments are exact area integrals over the triangles that distinct_triangles() keeps, so
// degenerate, duplicated and re-indexed triangles change nothing.
//
// Tie rules (a symmetric shape does not single out its axes; these keep the frame
// deterministic and, where the shape allows, still moving with it):
// - Two variances within 1e-3 (relative to the larger) span a plane in which every direction
//   is principal. The first axis taken from that plane is the direction of largest third
//   moment in it (rotates with the shape); if that maximum is ~0 or not unique (within
//   1e-3 sigma^3, e.g. a cylinder or a triangular prism), the world axis (x, then y, then z)
//   with the longest projection onto the plane is used instead. The other axis of the pair is
//   the perpendicular in the plane.
// - All three variances tied (sphere, cube): the world axes projected in the same way.
// - A third moment within 1e-3 sigma^3 of zero cannot pick a sign: the axis then points so
//   that its largest world component (x before y before z on a tie) is positive.
// - No area at all: world axes at the centre of the corners.
// The world-axis fallbacks are not rotation invariant (no rule can be for a symmetric shape),
// but an axis-aligned box or cylinder gets an axis-aligned frame.
#pragma once

#include "engine/raw_mesh.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

struct ShapeFrame {
  glm::dvec3 origin{0.0};
  glm::dmat3 axes{1.0};    // columns: the principal axes in world coordinates, orthonormal
  glm::dvec3 spread{0.0};  // area-weighted variance along each axis, descending

  glm::dvec3 to_local(const glm::dvec3& world) const;
  glm::dvec3 to_world(const glm::dvec3& local) const;
};

// `threads` as for ThreadTeam (0: one per hardware thread); the frame does not depend on it.
ShapeFrame compute_shape_frame(const RawMesh& mesh, unsigned threads = 0);

// Indices, ascending, of the triangles the skeleton stages use: those with three in-range
// corners at finite, pairwise different positions, keeping only the first of every group of
// triangles with the same three corner positions (in either orientation, whether or not the
// vertices are shared). Welds nothing.
std::vector<int> distinct_triangles(const RawMesh& mesh);
// The same, given same_position_vertices(mesh), for a caller that needs it too.
std::vector<int> distinct_triangles(const RawMesh& mesh, const std::vector<int>& same_position);

}  // namespace a3d
