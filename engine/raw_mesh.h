// Plain mesh data, with no halfedge structure: what the readers produce, and what reports,
// writers and the skeleton pipeline work on. It has its own header so that code which only
// needs positions and triangles does not compile OpenMesh (engine/mesh.h has the TriMesh).
//
// A RawMesh is a file's content as read (positions, optional colours, triangles after
// polygons were split), indexed exactly as the file indexed its vertices.
#pragma once

#include <array>
#include <glm/vec3.hpp>
#include <vector>

namespace a3d {

struct RawMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> colors;  // empty, or one RGB in [0, 1] per position
  std::vector<std::array<int, 3>> triangles;
};

struct BoundingBox {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  glm::vec3 center() const { return 0.5f * (min + max); }
  glm::vec3 size() const { return max - min; }
  float diagonal() const;
};

// The box around every position (all zeros for no positions).
BoundingBox compute_bounding_box(const std::vector<glm::vec3>& positions);

}  // namespace a3d
