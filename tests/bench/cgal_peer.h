// CGAL's mean-curvature-flow skeleton as the peer of bench_rig. Only this header's plain
// types cross into bench_rig.cpp, so CGAL's headers are parsed by cgal_peer.cpp alone and the
// rest of the benchmark compiles fast (and without CGAL when it is not installed).
#pragma once

#include "engine/raw_mesh.h"

#include <cstddef>
#include <glm/vec3.hpp>
#include <string>
#include <utility>
#include <vector>

namespace a3d {

struct CgalPeerRun {
  std::string refused;         // empty when CGAL ran; else why its preconditions fail
  std::vector<double> run_ms;  // one entry per timed run
  std::vector<double> cpu_ms;  // the same runs' CPU time (the process's, every thread)
  std::size_t skeleton_vertices = 0;
  std::size_t skeleton_edges = 0;
  // The last run's skeleton curve: its vertices and edges.
  std::vector<glm::dvec3> points;
  std::vector<std::pair<int, int>> edges;
};

// Builds a CGAL Surface_mesh from `mesh` and checks what extract_mean_curvature_flow_skeleton
// requires (one closed, manifold triangle component), all untimed; then times the
// extraction `max_runs` times, or once when the first run takes longer than
// `single_run_over_ms` (a 30 s peer run repeated thrice buys no precision worth the wait).
CgalPeerRun run_cgal_peer(const RawMesh& mesh, int max_runs, double single_run_over_ms);

}  // namespace a3d
