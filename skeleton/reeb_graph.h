// The multiresolution Reeb graph (MRG, Hilaga et al. 2001): the baseline the thesis's
// table 4.1 compares its pruning and smoothing against.
//
// compute_geodesic_mapping_function gives every vertex mu(v) = the integral of geodesic
// distance from v over the surface, approximated as sum_b area(b) * g(v, b) over base points
// b spread evenly over the surface (farthest-point sampling in geodesic distance; area(b) =
// the area of b's geodesic Voronoi cell), g = Dijkstra along mesh edges, then normalised to
// [0, 1] per connected component (a point with small mu is central, a limb tip has mu near 1).
//
// compute_multiresolution_reeb_graph cuts [0, 1] into 2^k equal intervals for k = 0..K. At
// the finest level every triangle is clipped into its pieces per interval; a node is a
// connected surface region of one interval (pieces joined across shared edges), placed at its
// area-weighted centroid; an edge joins regions of neighbouring intervals that touch. Each
// coarser level merges the regions of interval pairs that touch. The finest level's nodes are
// what the thesis counts as the MRG's joints; nothing keeps them inside the body.
#pragma once

#include "engine/progress.h"
#include "engine/raw_mesh.h"

#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

struct ReebNode {
  glm::dvec3 position{0.0};  // area-weighted centroid of the region, in mesh coordinates
  double area = 0.0;         // of the region
  int interval = 0;          // which of its level's intervals
  int parent = -1;           // the node containing it one level coarser; -1 at level 0
};

struct ReebLevel {
  int intervals = 1;  // 2^level
  std::vector<ReebNode> nodes;
  std::vector<std::pair<int, int>> edges;  // node indices, first < second, sorted, no repeats
};

struct MrgParams {
  int levels = 6;         // K: the finest level has 2^K intervals
  int base_points = 128;  // spread over the surface, shared out among components by area
};

struct MultiresolutionReebGraph {
  std::vector<double> mu;          // per vertex, in [0, 1]
  std::vector<int> base_vertices;  // the base points, as vertex indices
  std::vector<ReebLevel> levels;   // levels[k] has 2^k intervals, k = 0..K
  double geodesic_ms = 0.0, regions_ms = 0.0, total_ms = 0.0;

  const ReebLevel& finest() const { return levels.back(); }
};

// mu per vertex (see above); vertices on no triangle get 0. `base_vertices`, when given,
// receives the base points. Throws Cancelled.
std::vector<double> compute_geodesic_mapping_function(const RawMesh& mesh, int base_points,
                                                      const Progress& progress = {},
                                                      std::vector<int>* base_vertices = nullptr);

// The MRG of a mapping function given per vertex (values in [0, 1]).
std::vector<ReebLevel> compute_reeb_levels(const RawMesh& mesh, const std::vector<double>& mu,
                                           int levels, const Progress& progress = {});

// Independent cycles of a level's graph (edges - nodes + connected parts): the handles of the
// surface that the level resolves.
int count_reeb_loops(const ReebLevel& level);

struct MrgJob {
  const RawMesh* mesh = nullptr;
  MrgParams params;

  std::string Validate() const;  // empty when the job can run
  // Throws a3d::Error (bad input) when Validate() fails, and Cancelled.
  MultiresolutionReebGraph Run(const Progress& progress = {}) const;
};

}  // namespace a3d
