#include "engine/mesh_cleanup.h"

#include "engine/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>
#include <string>

namespace a3d {
namespace {

// A weld must also be under this share of the shortest edge at either vertex.
constexpr double kLocalShare = 0.1;

bool is_finite(const glm::vec3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// Cells of eight times the tolerance: a ball of the tolerance's radius around a point reaches
// past its own cell along an axis only when the point lies within an eighth of a cell of that
// side, so most points look in one cell and few in more than two (with cells of twice the
// tolerance every point looked in eight). The cells' vertices are laid out once, before the
// weld, in buckets by a hash of the cell (a counting sort, in index order within a bucket):
// two small arrays, where a hash table of cells filled as the weld went missed the cache on
// every vertex of a large mesh. Cells sharing a bucket only add candidates, whose distance is
// checked.
class WeldGrid {
 public:
  static constexpr double kCellsPerTolerance = 8.0;

  // `members`: the vertices that may be found (finite, referenced), ascending.
  WeldGrid(const std::vector<glm::vec3>& positions, const std::vector<int>& members,
           const glm::dvec3& origin, double tolerance)
      : origin_(origin),
        cell_(tolerance > 0.0 ? kCellsPerTolerance * tolerance : 1.0),
        // A hair over the exact share, so rounding in the cell coordinates never hides a
        // neighbour at the tolerance's distance.
        reach_(tolerance > 0.0 ? (1.0 + 1e-6) / kCellsPerTolerance : 0.0) {
    std::size_t size = 16;
    while (size < members.size()) size *= 2;
    mask_ = size - 1;
    std::vector<std::uint32_t> bucket_of(members.size());
    start_.assign(size + 1, 0);
    for (std::size_t i = 0; i < members.size(); ++i) {
      bucket_of[i] = std::uint32_t(bucket(cell_of(glm::dvec3(positions[std::size_t(members[i])]))));
      ++start_[bucket_of[i] + 1];
    }
    for (std::size_t b = 0; b < size; ++b) start_[b + 1] += start_[b];
    vertices_.resize(members.size());
    std::vector<std::uint32_t> cursor(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < members.size(); ++i) vertices_[cursor[bucket_of[i]]++] = members[i];
  }

  // The smallest vertex below `before` that `usable` accepts within `tolerance` of `p`, or -1.
  template <class Usable, class Distance>
  int find(const glm::dvec3& p, int before, double tolerance, Usable&& usable,
           Distance&& distance_to) const {
    const glm::dvec3 g = (p - origin_) / cell_;
    const std::array<std::int64_t, 3> base = {std::int64_t(std::floor(g.x)),
                                              std::int64_t(std::floor(g.y)),
                                              std::int64_t(std::floor(g.z))};
    // Per axis the cells to look in: the point's, and the neighbour on a side it is near.
    std::array<int, 3> side{};
    for (int a = 0; a < 3; ++a) {
      const double fraction = g[a] - double(base[a]);
      side[a] = fraction <= reach_ ? -1 : (1.0 - fraction <= reach_ ? 1 : 0);
    }
    int best = -1;
    for (int corner = 0; corner < 8; ++corner) {
      if (((corner & 1) && !side[0]) || ((corner & 2) && !side[1]) || ((corner & 4) && !side[2]))
        continue;
      const std::size_t b =
          bucket({base[0] + ((corner & 1) ? side[0] : 0), base[1] + ((corner & 2) ? side[1] : 0),
                  base[2] + ((corner & 4) ? side[2] : 0)});
      for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
        const int v = vertices_[k];
        if (v >= before || (best >= 0 && v >= best)) break;  // ascending within a bucket
        if (usable(v) && distance_to(v) <= tolerance) best = v;
      }
    }
    return best;
  }

 private:
  std::array<std::int64_t, 3> cell_of(const glm::dvec3& p) const {
    const glm::dvec3 g = (p - origin_) / cell_;
    return {std::int64_t(std::floor(g.x)), std::int64_t(std::floor(g.y)),
            std::int64_t(std::floor(g.z))};
  }
  std::size_t bucket(const std::array<std::int64_t, 3>& c) const {
    std::uint64_t h = std::uint64_t(c[0]) * 0x9E3779B97F4A7C15ull;
    h = (h ^ std::uint64_t(c[1])) * 0xff51afd7ed558ccdull;
    h = (h ^ std::uint64_t(c[2])) * 0xc4ceb9fe1a85ec53ull;
    return std::size_t(h >> 32) & mask_;
  }

  glm::dvec3 origin_;
  double cell_;
  double reach_;  // of a cell, the share near a side within which the neighbour is looked in
  std::size_t mask_ = 0;
  std::vector<std::uint32_t> start_;  // bucket b holds vertices_[start_[b] .. start_[b + 1])
  std::vector<int> vertices_;
};

}  // namespace

CleanMesh clean_mesh(const RawMesh& mesh, double relative_tolerance) {
  if (!(relative_tolerance >= 0.0 && relative_tolerance < 1e-2))
    throw Error(ErrorKind::kInternal, "clean_mesh: weld tolerance " +
                                          std::to_string(relative_tolerance) +
                                          " is out of range (0 to 0.01 of the diagonal)");
  const std::size_t vertex_count = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || std::size_t(v) >= vertex_count)
        throw Error(ErrorKind::kBadInput, "clean_mesh: triangle " + std::to_string(f) +
                                              " uses vertex " + std::to_string(v) + " of " +
                                              std::to_string(vertex_count));

  CleanMesh clean;
  std::vector<char> referenced(vertex_count, 0);
  for (const auto& t : mesh.triangles)
    for (int v : t) referenced[std::size_t(v)] = 1;
  glm::dvec3 low(0.0), high(0.0);
  bool any = false;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (!referenced[v]) {
      ++clean.report.unreferenced_vertices;
      continue;
    }
    const glm::vec3& p = mesh.positions[v];
    if (!is_finite(p)) continue;
    low = any ? glm::min(low, glm::dvec3(p)) : glm::dvec3(p);
    high = any ? glm::max(high, glm::dvec3(p)) : glm::dvec3(p);
    any = true;
  }
  const double diagonal = glm::length(high - low);
  const double tolerance = relative_tolerance * diagonal;
  clean.report.weld_tolerance = tolerance;

  // The shortest edge at each vertex: a weld must also be small beside it, so the distinct
  // vertices of a finely meshed spot (man.off has neighbours 1.5e-5 of its size apart) stay.
  // Squared lengths first and one root a vertex at the end: the root is monotonic, so this is
  // the same number as the shortest of the lengths, for a sixth of the roots.
  std::vector<float> shortest_edge(vertex_count, std::numeric_limits<float>::infinity());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const glm::vec3 d = mesh.positions[std::size_t(a)] - mesh.positions[std::size_t(b)];
      const float squared = glm::dot(d, d);
      if (!(squared > 0.0f)) continue;
      shortest_edge[std::size_t(a)] = std::min(shortest_edge[std::size_t(a)], squared);
      shortest_edge[std::size_t(b)] = std::min(shortest_edge[std::size_t(b)], squared);
    }
  for (float& shortest : shortest_edge) shortest = std::sqrt(shortest);

  // Weld: every referenced vertex maps to the first kept vertex within reach, or is kept.
  std::vector<int> representative(vertex_count, -1);
  {
    std::vector<int> members;
    members.reserve(vertex_count);
    for (std::size_t v = 0; v < vertex_count; ++v)
      if (referenced[v] && is_finite(mesh.positions[v])) members.push_back(int(v));
    const WeldGrid grid(mesh.positions, members, low, tolerance);
    // A zero tolerance (a single point, or no tolerance asked) welds exact copies only; the
    // grid then still finds them in the point's own cell.
    for (std::size_t v = 0; v < vertex_count; ++v) {
      if (!referenced[v]) continue;
      const glm::vec3& p = mesh.positions[v];
      if (!is_finite(p)) {
        representative[v] = int(v);
        continue;
      }
      const glm::dvec3 q(p);
      // The vertices before v that were kept: what a grid filled as the weld went would hold.
      const int found = grid.find(
          q, int(v), tolerance, [&](int k) { return representative[std::size_t(k)] == k; },
          [&](int k) {
            const double d = glm::length(glm::dvec3(mesh.positions[std::size_t(k)]) - q);
            const double local =
                kLocalShare * std::min(shortest_edge[v], shortest_edge[std::size_t(k)]);
            return d <= local ? d : std::numeric_limits<double>::infinity();
          });
      if (found >= 0) {
        representative[v] = found;
        ++clean.report.vertices_merged;
      } else {
        representative[v] = int(v);
      }
    }
  }

  // Kept vertices, renumbered in file order.
  clean.vertex_of.assign(vertex_count, -1);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    if (representative[v] != int(v)) continue;
    clean.vertex_of[v] = int(clean.mesh.positions.size());
    clean.mesh.positions.push_back(mesh.positions[v]);
    if (!mesh.colors.empty()) clean.mesh.colors.push_back(mesh.colors[v]);
  }
  for (std::size_t v = 0; v < vertex_count; ++v)
    if (referenced[v] && representative[v] != int(v))
      clean.vertex_of[v] = clean.vertex_of[std::size_t(representative[v])];

  // Faces: collapsed or arealess ones go; of faces with the same corners, the first stays. The
  // sorted corner triples are grouped by their lowest corner (a counting sort, linear and in
  // file order within a group), and each small group sorted to find its repeats: on a large
  // mesh this reads memory in order, where a hash table of the triples missed the cache on
  // every face.
  const double smallest_area = 1e-12 * diagonal * diagonal;
  const std::size_t face_count = mesh.triangles.size();
  const std::size_t kept_vertices = clean.mesh.positions.size();
  std::vector<std::array<int, 3>> mapped(face_count);
  std::vector<std::array<int, 3>> sorted_corners(face_count);
  // 0: dropped as degenerate, 1: kept, 2: a repeat of an earlier face.
  std::vector<std::uint8_t> fate(face_count, 0);
  std::vector<std::uint32_t> group_start(kept_vertices + 1, 0);
  for (std::size_t f = 0; f < face_count; ++f) {
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) t[k] = clean.vertex_of[std::size_t(mesh.triangles[f][k])];
    bool degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (!degenerate) {
      const glm::dvec3 a(clean.mesh.positions[std::size_t(t[0])]);
      const glm::dvec3 b(clean.mesh.positions[std::size_t(t[1])]);
      const glm::dvec3 c(clean.mesh.positions[std::size_t(t[2])]);
      const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
      degenerate = !(area > smallest_area);  // also NaN
    }
    if (degenerate) {
      ++clean.report.degenerate_faces_removed;
      continue;
    }
    mapped[f] = t;
    std::sort(t.begin(), t.end());
    sorted_corners[f] = t;
    fate[f] = 1;
    ++group_start[std::size_t(t[0]) + 1];
  }
  for (std::size_t v = 0; v < kept_vertices; ++v) group_start[v + 1] += group_start[v];
  std::vector<std::uint32_t> grouped(group_start[kept_vertices]);
  {
    std::vector<std::uint32_t> cursor(group_start.begin(), group_start.end() - 1);
    for (std::size_t f = 0; f < face_count; ++f)
      if (fate[f]) grouped[cursor[std::size_t(sorted_corners[f][0])]++] = std::uint32_t(f);
  }
  for (std::size_t v = 0; v < kept_vertices; ++v) {
    const auto first = grouped.begin() + std::ptrdiff_t(group_start[v]);
    const auto last = grouped.begin() + std::ptrdiff_t(group_start[v + 1]);
    if (last - first < 2) continue;
    std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
      const auto &p = sorted_corners[x], &q = sorted_corners[y];
      if (p[1] != q[1]) return p[1] < q[1];
      if (p[2] != q[2]) return p[2] < q[2];
      return x < y;
    });
    for (auto it = first + 1; it != last; ++it) {
      const auto &p = sorted_corners[*it], &q = sorted_corners[*(it - 1)];
      if (p[1] == q[1] && p[2] == q[2]) fate[*it] = 2;
    }
  }
  clean.mesh.triangles.reserve(grouped.size());
  clean.triangle_of.reserve(grouped.size());
  for (std::size_t f = 0; f < face_count; ++f) {
    if (fate[f] == 2) ++clean.report.duplicate_faces_removed;
    if (fate[f] != 1) continue;
    clean.mesh.triangles.push_back(mapped[f]);
    clean.triangle_of.push_back(int(f));
  }
  return clean;
}

}  // namespace a3d
