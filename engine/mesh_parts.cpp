#include "engine/mesh_parts.h"

#include "engine/error.h"

#include "engine/union_find.h"

#include <algorithm>
#include <cstdint>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <string>

namespace a3d {

int MeshPart::genus() const {
  if (!closed() || non_manifold_edges > 0) return -1;
  const long twice = 2 - euler_characteristic();
  return twice >= 0 && twice % 2 == 0 ? int(twice / 2) : -1;
}

MeshParts find_mesh_parts(const RawMesh& mesh) {
  const std::size_t vertex_count = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || std::size_t(v) >= vertex_count)
        throw Error(ErrorKind::kBadInput, "find_mesh_parts: triangle " + std::to_string(f) +
                                              " uses vertex " + std::to_string(v) + " of " +
                                              std::to_string(vertex_count));
  UnionFind sets(vertex_count);
  for (const auto& t : mesh.triangles) {
    sets.unite(std::uint32_t(t[0]), std::uint32_t(t[1]));
    sets.unite(std::uint32_t(t[0]), std::uint32_t(t[2]));
  }
  MeshParts result;
  result.part_of_triangle.assign(mesh.triangles.size(), -1);
  std::vector<int> part_of_root(vertex_count, -1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const std::uint32_t root = sets.find(std::uint32_t(mesh.triangles[f][0]));
    if (part_of_root[root] < 0) {
      part_of_root[root] = int(result.parts.size());
      result.parts.emplace_back();
    }
    const int p = part_of_root[root];
    result.part_of_triangle[f] = p;
    result.parts[std::size_t(p)].triangles.push_back(int(f));
  }

  // Vertices, area, volume and box per part.
  std::vector<int> seen(vertex_count, -1);
  for (std::size_t p = 0; p < result.parts.size(); ++p) {
    MeshPart& part = result.parts[p];
    std::vector<glm::vec3> corners;
    for (int f : part.triangles) {
      const auto& t = mesh.triangles[std::size_t(f)];
      const glm::dvec3 a(mesh.positions[std::size_t(t[0])]);
      const glm::dvec3 b(mesh.positions[std::size_t(t[1])]);
      const glm::dvec3 c(mesh.positions[std::size_t(t[2])]);
      part.area += 0.5 * glm::length(glm::cross(b - a, c - a));
      part.signed_volume += glm::dot(a, glm::cross(b, c)) / 6.0;
      for (int v : t) {
        if (seen[std::size_t(v)] == int(p)) continue;
        seen[std::size_t(v)] = int(p);
        ++part.vertices;
        corners.push_back(mesh.positions[std::size_t(v)]);
      }
    }
    part.bbox = compute_bounding_box(corners);
  }

  // Boundary edges: an undirected edge that one triangle of the mesh uses (parts share no
  // vertices, so an edge belongs to one part). Edges are grouped by their lower vertex (a
  // counting sort, linear), and each small group sorted by the other end to count its copies.
  std::vector<std::uint32_t> group_start(vertex_count + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++group_start[std::size_t(std::min(t[k], t[(k + 1) % 3])) + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) group_start[v + 1] += group_start[v];
  std::vector<std::uint32_t> other_end(group_start[vertex_count]);
  {
    std::vector<std::uint32_t> cursor(group_start.begin(), group_start.end() - 1);
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        other_end[cursor[std::size_t(std::min(a, b))]++] = std::uint32_t(std::max(a, b));
      }
  }
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const auto first = other_end.begin() + std::ptrdiff_t(group_start[v]);
    const auto last = other_end.begin() + std::ptrdiff_t(group_start[v + 1]);
    if (first == last) continue;
    std::sort(first, last);
    MeshPart& part = result.parts[std::size_t(part_of_root[sets.find(std::uint32_t(v))])];
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && *j == *i) ++j;
      ++part.edges;
      if (j - i == 1) ++part.boundary_edges;
      if (j - i >= 3) ++part.non_manifold_edges;
      i = j;
    }
  }
  return result;
}

}  // namespace a3d
