// Clean-up before solid operations: what production files need before they bound a solid.
//
// Exporters split vertices wherever a UV seam, a normal crease or a material boundary runs
// (some split every vertex of every face), write triangles twice for double-sided cards, and
// leave zero-area slivers and unused vertices behind. clean_mesh welds the corners that sit at
// the same place, drops the faces that collapse or repeat, and says what it did; the file's
// vertices stay addressable through `vertex_of`, so results computed on the clean mesh (skin
// weights) can be handed back per file vertex.
//
// The weld tolerance is relative to the model's size: `relative_tolerance` times the diagonal
// of the box around the referenced vertices (1e-5 by default: 20 micrometres on a 2 m
// character, a thousand times below the edges of a 100k-face model), so millimetre and metre
// files weld alike and a rotated or moved copy welds the same vertices. Two vertices weld only
// when they are also closer than a tenth of the shortest edge at either of them: split copies
// are 0 to 1e-5 apart beside edges a thousand times longer, while a finely meshed scan can
// have distinct vertices 1.5e-5 of its size apart (CGAL's man.off), which must stay apart.
#pragma once

#include "engine/raw_mesh.h"

#include <cstddef>
#include <vector>

namespace a3d {

struct MeshCleanupReport {
  double weld_tolerance = 0.0;               // in mesh units
  std::size_t vertices_merged = 0;           // referenced vertices welded into another one
  std::size_t degenerate_faces_removed = 0;  // a repeated corner after welding, or no area
  std::size_t duplicate_faces_removed = 0;   // the same three corners as an earlier face
  std::size_t unreferenced_vertices = 0;     // used by no face: ignored
};

struct CleanMesh {
  RawMesh mesh;  // referenced, welded vertices (first occurrence's position) and kept faces
  std::vector<int> vertex_of;    // per file vertex: its vertex in `mesh`, -1 if unreferenced
  std::vector<int> triangle_of;  // per triangle of `mesh`: the file's triangle it is
  MeshCleanupReport report;
};

constexpr double kDefaultWeldTolerance = 1e-5;

// Welds vertices closer than the tolerance and a tenth of their shortest edges (greedily in file
// order: a vertex joins the first earlier kept vertex within reach, so chains do not drift), then
// keeps each face whose three
// welded corners differ and enclose area, and that no earlier face has with the same corners in
// either orientation. Vertices with a non-finite coordinate are never welded; faces using them
// count as degenerate.
CleanMesh clean_mesh(const RawMesh& mesh, double relative_tolerance = kDefaultWeldTolerance);

}  // namespace a3d
