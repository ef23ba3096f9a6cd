// What a mesh is made of: the figures `animate3d info` prints and the GUI shows on load.
#pragma once

#include "engine/raw_mesh.h"

#include <cstddef>
#include <vector>

namespace a3d {

struct MeshReport {
  std::size_t vertices = 0;
  std::size_t faces = 0;                  // triangles
  std::size_t components = 0;             // edge-connected sets of faces
  std::size_t boundary_loops = 0;         // closed chains of edges used by one face only
  std::size_t non_manifold_edges = 0;     // edges used by three or more faces
  std::size_t non_manifold_vertices = 0;  // vertices whose faces form more than one fan
  std::size_t degenerate_faces = 0;       // zero area, or a repeated corner
  std::size_t unreferenced_vertices = 0;  // used by no face
  long euler_characteristic = 0;          // V - E + F over referenced vertices
  BoundingBox bbox;
};

MeshReport compute_mesh_report(const RawMesh& mesh);

// The surface's holes: each boundary loop as the vertices met walking along it.
std::vector<std::vector<int>> find_boundary_loops(const RawMesh& mesh);

}  // namespace a3d
