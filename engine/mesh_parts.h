// The separate pieces a model is made of: a body, its clothes, eyes, teeth, hair cards, a
// weapon, a display base. A part is a set of triangles connected through shared corners (run
// clean_mesh first, so that corners at one place are one vertex); parts are numbered in the
// order of their first triangle, which is how `animate3d info --json` lists them and how
// `animate3d rig --body` names them.
#pragma once

#include "engine/raw_mesh.h"

#include <cstddef>
#include <vector>

namespace a3d {

struct MeshPart {
  std::vector<int> triangles;  // ascending
  std::size_t vertices = 0;
  std::size_t edges = 0;               // distinct edges
  std::size_t boundary_edges = 0;      // edges one triangle of the part uses: 0 for a closed part
  std::size_t non_manifold_edges = 0;  // edges three or more triangles use
  double area = 0.0;
  // Signed volume by the divergence theorem: the enclosed volume of a closed, outward part,
  // negative for an inverted one, and for an open part the volume of the cone from the origin
  // (meaningful only once its holes are capped).
  double signed_volume = 0.0;
  BoundingBox bbox;
  bool closed() const { return boundary_edges == 0; }
  long euler_characteristic() const {
    return long(vertices) - long(edges) + long(triangles.size());
  }
  // The number of handles of a closed part without non-manifold edges ((2 - chi) / 2), -1 when
  // that says nothing (open or non-manifold). A vertex where two cones meet counts once.
  int genus() const;
};

struct MeshParts {
  std::vector<int> part_of_triangle;  // per triangle of the mesh
  std::vector<MeshPart> parts;
};

MeshParts find_mesh_parts(const RawMesh& mesh);

}  // namespace a3d
