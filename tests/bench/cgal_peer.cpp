#include "cgal_peer.h"
#include "engine/stopwatch.h"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>

#include <time.h>

#include <exception>

namespace a3d {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;

// Fills `out` with the same vertices and triangles our pipeline gets, so both sides read the
// same surface; returns a refusal reason, empty when the mesh is usable.
std::string build_surface_mesh(const RawMesh& mesh, SurfaceMesh& out) {
  std::vector<SurfaceMesh::Vertex_index> vertices;
  vertices.reserve(mesh.positions.size());
  for (const glm::vec3& p : mesh.positions)
    vertices.push_back(out.add_vertex(Point(p.x, p.y, p.z)));
  std::size_t rejected = 0;
  for (const std::array<int, 3>& t : mesh.triangles) {
    const auto face = out.add_face(vertices[std::size_t(t[0])], vertices[std::size_t(t[1])],
                                   vertices[std::size_t(t[2])]);
    if (face == SurfaceMesh::null_face()) ++rejected;
  }
  // Surface_mesh refuses a face that would make an edge or vertex non-manifold; CGAL's MCF
  // would then run on a different surface, so the row is refused rather than compared.
  if (rejected > 0)
    return "non-manifold (" + std::to_string(rejected) + " faces cannot be attached)";
  // Unreferenced vertices are harmless to us but would sit in CGAL's Laplacian unconnected.
  CGAL::Polygon_mesh_processing::remove_isolated_vertices(out);
  out.collect_garbage();
  if (!CGAL::is_triangle_mesh(out)) return "not a triangle mesh";
  if (!CGAL::is_closed(out)) {
    std::size_t border_edges = 0;
    for (const auto h : out.halfedges()) {
      if (out.is_border(h)) ++border_edges;
    }
    return "not closed (" + std::to_string(border_edges) + " boundary edges)";
  }
  auto component = out.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:component").first;
  const std::size_t components =
      CGAL::Polygon_mesh_processing::connected_components(out, component);
  out.remove_property_map(component);
  if (components != 1) return std::to_string(components) + " connected components";
  return {};
}

double process_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return double(now.tv_sec) * 1e3 + double(now.tv_nsec) * 1e-6;
}

}  // namespace

CgalPeerRun run_cgal_peer(const RawMesh& mesh, int max_runs, double single_run_over_ms) {
  CgalPeerRun result;
  SurfaceMesh surface;
  result.refused = build_surface_mesh(mesh, surface);
  if (!result.refused.empty()) return result;
  try {
    for (int run = 0; run < max_runs; ++run) {
      Skeletonization::Skeleton skeleton;
      const double cpu_before = process_cpu_ms();
      const Stopwatch clock;
      CGAL::extract_mean_curvature_flow_skeleton(surface, skeleton);
      result.run_ms.push_back(clock.elapsed_ms());
      result.cpu_ms.push_back(process_cpu_ms() - cpu_before);
      result.skeleton_vertices = num_vertices(skeleton);
      result.skeleton_edges = num_edges(skeleton);
      result.points.clear();
      result.edges.clear();
      for (const auto v : CGAL::make_range(vertices(skeleton))) {
        const Point& p = skeleton[v].point;
        result.points.push_back({p.x(), p.y(), p.z()});
      }
      for (const auto e : CGAL::make_range(edges(skeleton)))
        result.edges.push_back({int(source(e, skeleton)), int(target(e, skeleton))});
      if (result.run_ms.front() > single_run_over_ms) break;
    }
  } catch (const std::exception& error) {
    // A solver failure is CGAL refusing the mesh too, just later; the row says so.
    result.refused = std::string("failed: ") + error.what();
    result.run_ms.clear();
    result.cpu_ms.clear();
  }
  return result;
}

}  // namespace a3d
