#include "engine/mesh_cleanup.h"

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

// Cells of twice the tolerance: a ball of the tolerance's radius around a point meets at most
// two cells per axis, the point's and the neighbour on the side it is nearer to, so eight cells
// hold every candidate. An open-addressing table maps a cell to the first kept vertex in it;
// `next` chains the rest.
class WeldGrid {
 public:
  WeldGrid(std::size_t capacity, const glm::dvec3& origin, double cell)
      : origin_(origin), cell_(cell) {
    std::size_t size = 16;
    while (size < 2 * capacity) size *= 2;
    keys_.assign(size, kEmpty);
    heads_.assign(size, -1);
  }

  // The kept vertex nearest in index order (the smallest) within `tolerance` of `p`, or -1.
  template <class Distance>
  int find(const glm::dvec3& p, double tolerance, const std::vector<int>& next,
           Distance&& distance_to) const {
    const glm::dvec3 g = (p - origin_) / cell_;
    const std::array<std::int64_t, 3> base = {std::int64_t(std::floor(g.x)),
                                              std::int64_t(std::floor(g.y)),
                                              std::int64_t(std::floor(g.z))};
    std::array<std::int64_t, 3> side;
    for (int a = 0; a < 3; ++a) side[a] = g[a] - double(base[a]) < 0.5 ? -1 : 1;
    int best = -1;
    for (int corner = 0; corner < 8; ++corner) {
      const std::array<std::int64_t, 3> c = {base[0] + ((corner & 1) ? side[0] : 0),
                                             base[1] + ((corner & 2) ? side[1] : 0),
                                             base[2] + ((corner & 4) ? side[2] : 0)};
      for (int v = head(key_of(c)); v >= 0; v = next[std::size_t(v)])
        if ((best < 0 || v < best) && distance_to(v) <= tolerance) best = v;
    }
    return best;
  }

  // Adds kept vertex `v` at `p`; returns the previous head of its cell (for `next`).
  int insert(const glm::dvec3& p, int v) {
    const glm::dvec3 g = (p - origin_) / cell_;
    const std::uint64_t key = key_of({std::int64_t(std::floor(g.x)), std::int64_t(std::floor(g.y)),
                                      std::int64_t(std::floor(g.z))});
    std::size_t slot = slot_of(key);
    while (keys_[slot] != kEmpty && keys_[slot] != key) slot = (slot + 1) & (keys_.size() - 1);
    keys_[slot] = key;
    const int previous = heads_[slot];
    heads_[slot] = v;
    return previous;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

  // Cells are within 2^20 of the box's corner on every axis (the box spans 1 / (2 * 1e-5)
  // cells at most), so 21 bits an axis hold them, with room for the -1 neighbours.
  static std::uint64_t key_of(const std::array<std::int64_t, 3>& c) {
    auto bits = [](std::int64_t x) { return std::uint64_t(x + 1) & 0x1FFFFFu; };
    return bits(c[0]) << 42 | bits(c[1]) << 21 | bits(c[2]);
  }
  std::size_t slot_of(std::uint64_t key) const {
    return std::size_t((key * 0x9E3779B97F4A7C15ull) >> 20) & (keys_.size() - 1);
  }
  int head(std::uint64_t key) const {
    for (std::size_t slot = slot_of(key); keys_[slot] != kEmpty;
         slot = (slot + 1) & (keys_.size() - 1))
      if (keys_[slot] == key) return heads_[slot];
    return -1;
  }

  glm::dvec3 origin_;
  double cell_;
  std::vector<std::uint64_t> keys_;
  std::vector<int> heads_;
};

}  // namespace

CleanMesh clean_mesh(const RawMesh& mesh, double relative_tolerance) {
  if (!(relative_tolerance >= 0.0 && relative_tolerance < 1e-2))
    throw std::invalid_argument("clean_mesh: weld tolerance " + std::to_string(relative_tolerance) +
                                " is out of range (0 to 0.01 of the diagonal)");
  const std::size_t vertex_count = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int v : mesh.triangles[f])
      if (v < 0 || std::size_t(v) >= vertex_count)
        throw std::out_of_range("clean_mesh: triangle " + std::to_string(f) + " uses vertex " +
                                std::to_string(v) + " of " + std::to_string(vertex_count));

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
  std::vector<float> shortest_edge(vertex_count, std::numeric_limits<float>::infinity());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const float length =
          glm::length(mesh.positions[std::size_t(a)] - mesh.positions[std::size_t(b)]);
      if (!(length > 0.0f)) continue;
      shortest_edge[std::size_t(a)] = std::min(shortest_edge[std::size_t(a)], length);
      shortest_edge[std::size_t(b)] = std::min(shortest_edge[std::size_t(b)], length);
    }

  // Weld: every referenced vertex maps to the first kept vertex within reach, or is kept.
  std::vector<int> representative(vertex_count, -1);
  {
    std::vector<int> next(vertex_count, -1);
    WeldGrid grid(vertex_count, low, tolerance > 0.0 ? 2.0 * tolerance : 1.0);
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
      const int found = grid.find(q, tolerance, next, [&](int k) {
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
        next[v] = grid.insert(q, int(v));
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

  // Faces: collapsed or arealess ones go; of faces with the same corners, the first stays (an
  // open-addressing table of the sorted corner triples, in file order).
  const double smallest_area = 1e-12 * diagonal * diagonal;
  std::size_t capacity = 16;
  while (capacity < 2 * mesh.triangles.size()) capacity *= 2;
  std::vector<int> table(capacity, -1);  // kept face numbers in clean.mesh
  auto hash_of = [](const std::array<int, 3>& t) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int v : t) {
      h ^= std::uint64_t(std::uint32_t(v));
      h *= 0xff51afd7ed558ccdull;
      h ^= h >> 32;
    }
    return std::size_t(h);
  };
  std::vector<std::array<int, 3>> sorted_corners;
  sorted_corners.reserve(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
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
    std::array<int, 3> key = t;
    std::sort(key.begin(), key.end());
    bool repeated = false;
    for (std::size_t slot = hash_of(key) & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
      if (table[slot] < 0) {
        table[slot] = int(clean.mesh.triangles.size());
        break;
      }
      if (sorted_corners[std::size_t(table[slot])] == key) {
        repeated = true;
        break;
      }
    }
    if (repeated) {
      ++clean.report.duplicate_faces_removed;
      continue;
    }
    clean.mesh.triangles.push_back(t);
    sorted_corners.push_back(key);
    clean.triangle_of.push_back(int(f));
  }
  return clean;
}

}  // namespace a3d
