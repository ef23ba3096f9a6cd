#include "engine/mesh_report.h"

#include "engine/error.h"

#include "engine/union_find.h"

#include <algorithm>
#include <cstdint>
#include <glm/geometric.hpp>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace a3d {

namespace {

// Faces with a repeated corner have no edges of their own: they are counted as degenerate
// and left out of every topological figure (edges, fans, loops, components, Euler).
bool has_three_corners(const std::array<int, 3>& t) {
  return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
}

double triangle_area(const RawMesh& mesh, const std::array<int, 3>& t) {
  const glm::dvec3 a(mesh.positions[static_cast<std::size_t>(t[0])]);
  const glm::dvec3 b(mesh.positions[static_cast<std::size_t>(t[1])]);
  const glm::dvec3 c(mesh.positions[static_cast<std::size_t>(t[2])]);
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

void check_indices(const RawMesh& mesh) {
  const auto count = static_cast<long long>(mesh.positions.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int index : mesh.triangles[f]) {
      if (index < 0 || index >= count) {
        throw Error(ErrorKind::kBadInput, "compute_mesh_report: triangle " + std::to_string(f) +
                                              " uses vertex " + std::to_string(index) + " of " +
                                              std::to_string(count));
      }
    }
  }
}

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) | lo;
}

// Every undirected edge with the faces that use it, sorted by key so that an edge can be
// looked up by its two vertices.
class EdgeTable {
 public:
  struct Use {
    std::uint64_t key;
    std::uint32_t face;
  };

  // The uses sorted by (key, face): grouped first by the key's high half, the edge's higher
  // vertex (a counting sort, linear), then each small group sorted, which on a large mesh is
  // several times faster than sorting every use at once.
  EdgeTable(const RawMesh& mesh, const std::vector<std::uint32_t>& faces) {
    const std::size_t vertex_count = mesh.positions.size();
    std::vector<std::uint32_t> group_start(vertex_count + 1, 0);
    for (std::uint32_t f : faces) {
      const std::array<int, 3>& t = mesh.triangles[f];
      for (int i = 0; i < 3; ++i)
        ++group_start[static_cast<std::size_t>(std::max(t[i], t[(i + 1) % 3])) + 1];
    }
    for (std::size_t v = 0; v < vertex_count; ++v) group_start[v + 1] += group_start[v];
    uses_.resize(3 * faces.size());
    {
      std::vector<std::uint32_t> cursor(group_start.begin(), group_start.end() - 1);
      for (std::uint32_t f : faces) {
        const std::array<int, 3>& t = mesh.triangles[f];
        for (int i = 0; i < 3; ++i)
          uses_[cursor[static_cast<std::size_t>(std::max(t[i], t[(i + 1) % 3]))]++] = {
              edge_key(t[i], t[(i + 1) % 3]), f};
      }
    }
    for (std::size_t v = 0; v < vertex_count; ++v)
      std::sort(uses_.begin() + group_start[v], uses_.begin() + group_start[v + 1],
                [](const Use& a, const Use& b) {
                  return a.key != b.key ? a.key < b.key : a.face < b.face;
                });
    for (std::size_t i = 0; i < uses_.size(); ++i) {
      if (i == 0 || uses_[i].key != uses_[i - 1].key) {
        starts_.push_back(static_cast<std::uint32_t>(i));
        keys_.push_back(uses_[i].key);
      }
    }
    starts_.push_back(static_cast<std::uint32_t>(uses_.size()));
  }

  std::size_t size() const { return keys_.size(); }
  std::uint64_t key(std::size_t e) const { return keys_[e]; }
  std::size_t face_count(std::size_t e) const { return starts_[e + 1] - starts_[e]; }
  std::uint32_t face(std::size_t e, std::size_t i) const { return uses_[starts_[e] + i].face; }
  std::optional<std::size_t> find(int a, int b) const {
    const std::uint64_t k = edge_key(a, b);
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
    if (it == keys_.end() || *it != k) return std::nullopt;
    return static_cast<std::size_t>(it - keys_.begin());
  }

 private:
  std::vector<Use> uses_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> starts_;
};

int other_corner(const std::array<int, 3>& t, int a, int b) {
  for (int v : t) {
    if (v != a && v != b) return v;
  }
  return a;
}

int corner_slot(const std::array<int, 3>& t, int v) {
  return t[0] == v ? 0 : (t[1] == v ? 1 : 2);
}

// Boundary edges (used by one face) chained into loops.
class BoundaryLoops {
 public:
  BoundaryLoops(const RawMesh& mesh, const EdgeTable& edges) : mesh_(mesh), edges_(edges) {
    for (std::size_t e = 0; e < edges.size(); ++e) {
      if (edges.face_count(e) == 1) {
        boundary_of_edge_.emplace_back(e);
      }
    }
    index_by_vertex();
  }

  // Each walk goes from a boundary edge to the one reached by turning around their shared
  // vertex through the faces, the way a halfedge mesh links its boundary. At a pinched
  // vertex this counts loops as if the vertex were split into one copy per fan, the usual
  // way to make such a mesh manifold: two triangles touching at a corner keep a loop each,
  // and two holes touching at a corner make one figure-eight loop. Which gap between fans
  // a hole "is" depends on the geometry around the vertex, which topology does not see.
  // Where the turn is undefined (a non-manifold edge on the way) the walk takes any unused
  // boundary edge at the vertex.
  // Each loop as the vertices met along it, in walking order.
  std::vector<std::vector<int>> loops() const {
    std::vector<char> used(boundary_of_edge_.size(), 0);
    std::vector<std::vector<int>> loops;
    for (std::size_t start = 0; start < boundary_of_edge_.size(); ++start) {
      if (used[start]) continue;
      used[start] = 1;
      const auto [start_vertex, first_vertex] = endpoints(start);
      std::vector<int> loop{start_vertex};
      std::size_t current = start;
      int vertex = first_vertex;
      while (true) {
        const std::optional<std::size_t> turn = next_around(current, vertex);
        if (turn == start) break;
        std::optional<std::size_t> next;
        if (turn && !used[*turn]) {
          next = turn;
        } else if (vertex == start_vertex) {
          break;
        } else {
          next = unused_at(vertex, used);
        }
        if (!next) break;  // an open chain (only around non-manifold edges)
        used[*next] = 1;
        loop.push_back(vertex);
        const auto [a, b] = endpoints(*next);
        vertex = a == vertex ? b : a;
        current = *next;
      }
      loops.push_back(std::move(loop));
    }
    return loops;
  }

 private:
  std::pair<int, int> endpoints(std::size_t boundary) const {
    const std::uint64_t key = edges_.key(boundary_of_edge_[boundary]);
    return {static_cast<int>(key & 0xFFFFFFFFu), static_cast<int>(key >> 32)};
  }

  void index_by_vertex() {
    std::vector<std::pair<int, std::uint32_t>> incidences;
    for (std::size_t b = 0; b < boundary_of_edge_.size(); ++b) {
      const auto [v0, v1] = endpoints(b);
      incidences.emplace_back(v0, static_cast<std::uint32_t>(b));
      incidences.emplace_back(v1, static_cast<std::uint32_t>(b));
    }
    std::sort(incidences.begin(), incidences.end());
    vertex_incidences_ = std::move(incidences);
  }

  std::optional<std::size_t> unused_at(int vertex, const std::vector<char>& used) const {
    auto it = std::lower_bound(vertex_incidences_.begin(), vertex_incidences_.end(),
                               std::pair<int, std::uint32_t>(vertex, 0));
    for (; it != vertex_incidences_.end() && it->first == vertex; ++it) {
      if (!used[it->second]) return it->second;
    }
    return std::nullopt;
  }

  std::optional<std::size_t> boundary_index(std::size_t edge) const {
    const auto it = std::lower_bound(boundary_of_edge_.begin(), boundary_of_edge_.end(), edge);
    if (it == boundary_of_edge_.end() || *it != edge) return std::nullopt;
    return static_cast<std::size_t>(it - boundary_of_edge_.begin());
  }

  // Turns around `vertex` from boundary edge `boundary` through faces joined by manifold
  // edges until another boundary edge comes up.
  std::optional<std::size_t> next_around(std::size_t boundary, int vertex) const {
    const std::size_t edge = boundary_of_edge_[boundary];
    std::uint32_t face = edges_.face(edge, 0);
    const auto [a, b] = endpoints(boundary);
    int from = a == vertex ? b : a;
    for (std::size_t steps = 0; steps < mesh_.triangles.size(); ++steps) {
      const int to = other_corner(mesh_.triangles[face], vertex, from);
      const std::optional<std::size_t> crossed = edges_.find(vertex, to);
      if (!crossed) return std::nullopt;
      if (edges_.face_count(*crossed) == 1) return boundary_index(*crossed);
      if (edges_.face_count(*crossed) != 2) return std::nullopt;
      face = edges_.face(*crossed, 0) == face ? edges_.face(*crossed, 1) : edges_.face(*crossed, 0);
      from = to;
    }
    return std::nullopt;
  }

  const RawMesh& mesh_;
  const EdgeTable& edges_;
  std::vector<std::size_t> boundary_of_edge_;  // edge index of each boundary edge, ascending
  std::vector<std::pair<int, std::uint32_t>> vertex_incidences_;  // (vertex, boundary edge)
};

// Vertices whose corners fall into more than one fan, where corners of one vertex are in
// the same fan when their faces share an edge at that vertex.
std::size_t count_non_manifold_vertices(const RawMesh& mesh,
                                        const std::vector<std::uint32_t>& faces,
                                        const EdgeTable& edges) {
  UnionFind corners(3 * mesh.triangles.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::uint64_t key = edges.key(e);
    const std::array<int, 2> ends{static_cast<int>(key & 0xFFFFFFFFu), static_cast<int>(key >> 32)};
    const std::uint32_t first = edges.face(e, 0);
    for (std::size_t i = 1; i < edges.face_count(e); ++i) {
      const std::uint32_t other = edges.face(e, i);
      for (int v : ends) {
        corners.unite(3 * first + corner_slot(mesh.triangles[first], v),
                      3 * other + corner_slot(mesh.triangles[other], v));
      }
    }
  }
  std::vector<std::uint32_t> fans(mesh.positions.size(), 0);
  for (std::uint32_t f : faces) {
    for (int slot = 0; slot < 3; ++slot) {
      if (corners.is_root(3 * f + slot)) ++fans[static_cast<std::size_t>(mesh.triangles[f][slot])];
    }
  }
  return static_cast<std::size_t>(
      std::count_if(fans.begin(), fans.end(), [](std::uint32_t n) { return n > 1; }));
}

std::size_t count_components(const RawMesh& mesh, const std::vector<std::uint32_t>& faces,
                             const EdgeTable& edges) {
  UnionFind sets(mesh.triangles.size());
  for (std::size_t e = 0; e < edges.size(); ++e) {
    for (std::size_t i = 1; i < edges.face_count(e); ++i)
      sets.unite(edges.face(e, 0), edges.face(e, i));
  }
  return static_cast<std::size_t>(
      std::count_if(faces.begin(), faces.end(), [&](std::uint32_t f) { return sets.is_root(f); }));
}

std::vector<std::uint32_t> faces_with_three_corners(const RawMesh& mesh) {
  std::vector<std::uint32_t> faces;
  faces.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (has_three_corners(mesh.triangles[f])) faces.push_back(static_cast<std::uint32_t>(f));
  }
  return faces;
}

}  // namespace

std::vector<std::vector<int>> find_boundary_loops(const RawMesh& mesh) {
  check_indices(mesh);
  const EdgeTable edges(mesh, faces_with_three_corners(mesh));
  return BoundaryLoops(mesh, edges).loops();
}

MeshReport compute_mesh_report(const RawMesh& mesh) {
  check_indices(mesh);
  MeshReport report;
  report.vertices = mesh.positions.size();
  report.faces = mesh.triangles.size();
  report.bbox = compute_bounding_box(mesh.positions);

  // "Zero area" is relative to the model's size, so it means the same in millimetres and
  // in metres.
  const double diagonal = report.bbox.diagonal();
  const double smallest_area = 1e-12 * diagonal * diagonal;
  std::vector<char> referenced(mesh.positions.size(), 0);
  std::vector<char> on_surface(mesh.positions.size(), 0);
  std::vector<std::uint32_t> faces;  // those with three distinct corners
  faces.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const std::array<int, 3>& t = mesh.triangles[f];
    for (int v : t) referenced[static_cast<std::size_t>(v)] = 1;
    if (!has_three_corners(t)) {
      ++report.degenerate_faces;
      continue;
    }
    faces.push_back(static_cast<std::uint32_t>(f));
    for (int v : t) on_surface[static_cast<std::size_t>(v)] = 1;
    if (triangle_area(mesh, t) < smallest_area) ++report.degenerate_faces;
  }
  report.unreferenced_vertices =
      static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), 0));

  const EdgeTable edges(mesh, faces);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (edges.face_count(e) >= 3) ++report.non_manifold_edges;
  }
  report.components = count_components(mesh, faces, edges);
  report.boundary_loops = BoundaryLoops(mesh, edges).loops().size();
  report.non_manifold_vertices = count_non_manifold_vertices(mesh, faces, edges);
  const auto surface_vertices =
      static_cast<long>(std::count(on_surface.begin(), on_surface.end(), 1));
  report.euler_characteristic =
      surface_vertices - static_cast<long>(edges.size()) + static_cast<long>(faces.size());
  return report;
}

}  // namespace a3d
