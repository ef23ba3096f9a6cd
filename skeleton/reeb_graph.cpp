#include "skeleton/reeb_graph.h"

#include "engine/error.h"

#include "engine/stopwatch.h"
#include "engine/union_find.h"
#include "skeleton/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace a3d {
namespace {

// Numbers the sets 0, 1, ... in order of their smallest member; returns the count.
std::size_t number_sets(UnionFind& sets, std::size_t count, std::vector<int>& label) {
  label.assign(count, -1);
  std::size_t next = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t root = sets.find(i);
    if (label[root] < 0) label[root] = int(next++);
    label[i] = label[root];
  }
  return next;
}

// Mesh edges once each, with the triangles that use them.
struct EdgeIncidence {
  struct Edge {
    int a, b;  // a < b
    std::size_t first_use, use_count;
  };
  std::vector<Edge> edges;
  std::vector<int> triangles;  // uses, grouped by edge
};

EdgeIncidence edge_incidence(const RawMesh& mesh) {
  struct Use {
    int a, b, triangle;
  };
  std::vector<Use> uses;
  uses.reserve(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int u = tri[std::size_t(k)], v = tri[std::size_t((k + 1) % 3)];
      if (u != v) uses.push_back({std::min(u, v), std::max(u, v), int(t)});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.triangle < y.triangle;
  });
  EdgeIncidence incidence;
  incidence.triangles.reserve(uses.size());
  for (std::size_t i = 0; i < uses.size();) {
    const std::size_t first = incidence.triangles.size();
    std::size_t j = i;
    for (; j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b; ++j)
      if (j == i || uses[j].triangle != uses[j - 1].triangle)
        incidence.triangles.push_back(uses[j].triangle);
    incidence.edges.push_back({uses[i].a, uses[i].b, first, incidence.triangles.size() - first});
    i = j;
  }
  return incidence;
}

// The mesh's edge graph in compressed rows, with Euclidean edge lengths.
struct EdgeGraph {
  std::vector<std::size_t> offsets;
  std::vector<int> neighbour;
  std::vector<double> length;
};

EdgeGraph edge_graph(const RawMesh& mesh, const EdgeIncidence& incidence) {
  EdgeGraph graph;
  graph.offsets.assign(mesh.positions.size() + 1, 0);
  for (const auto& e : incidence.edges) {
    ++graph.offsets[std::size_t(e.a) + 1];
    ++graph.offsets[std::size_t(e.b) + 1];
  }
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) graph.offsets[v + 1] += graph.offsets[v];
  graph.neighbour.resize(graph.offsets.back());
  graph.length.resize(graph.offsets.back());
  std::vector<std::size_t> cursor(graph.offsets.begin(), graph.offsets.end() - 1);
  for (const auto& e : incidence.edges) {
    const double length = glm::length(glm::dvec3(mesh.positions[std::size_t(e.a)]) -
                                      glm::dvec3(mesh.positions[std::size_t(e.b)]));
    graph.neighbour[cursor[std::size_t(e.a)]] = e.b;
    graph.length[cursor[std::size_t(e.a)]++] = length;
    graph.neighbour[cursor[std::size_t(e.b)]] = e.a;
    graph.length[cursor[std::size_t(e.b)]++] = length;
  }
  return graph;
}

constexpr double kUnreached = std::numeric_limits<double>::infinity();

// Shortest paths along mesh edges from `source`. With `bound`, a vertex is settled only
// where the new distance beats bound[v] (farthest-point sampling: only the new base point's
// Voronoi cell changes), and bound/nearest are updated in place.
void dijkstra(const EdgeGraph& graph, int source, std::vector<double>& distance,
              const Progress& progress, std::vector<double>* bound = nullptr,
              std::vector<int>* nearest = nullptr, int label = -1) {
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  if (!bound) std::fill(distance.begin(), distance.end(), kUnreached);
  auto relax = [&](int v, double d) {
    if (bound) {
      if (!(d < (*bound)[std::size_t(v)])) return;
      (*bound)[std::size_t(v)] = d;
      (*nearest)[std::size_t(v)] = label;
    } else {
      if (!(d < distance[std::size_t(v)])) return;
      distance[std::size_t(v)] = d;
    }
    queue.push({d, v});
  };
  relax(source, 0.0);
  std::size_t pops = 0;
  const std::vector<double>& settled = bound ? *bound : distance;
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (++pops % 8192 == 0) progress.check();
    if (d > settled[std::size_t(v)]) continue;
    for (std::size_t i = graph.offsets[std::size_t(v)]; i < graph.offsets[std::size_t(v) + 1]; ++i)
      relax(graph.neighbour[i], d + graph.length[i]);
  }
}

double triangle_area(const RawMesh& mesh, const std::array<int, 3>& tri) {
  const glm::dvec3 a(mesh.positions[std::size_t(tri[0])]), b(mesh.positions[std::size_t(tri[1])]),
      c(mesh.positions[std::size_t(tri[2])]);
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

// The clipped part of a triangle where a linear function lies in [low, high]: a convex
// polygon, as its area and area-weighted centroid.
struct Piece {
  double area = 0.0;
  glm::dvec3 centroid{0.0};
};

struct ValuedPoint {
  glm::dvec3 p;
  double value;
};

template <class Keep>
std::vector<ValuedPoint> clip(const std::vector<ValuedPoint>& polygon, double limit, Keep keep) {
  std::vector<ValuedPoint> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const ValuedPoint& s = polygon[i];
    const ValuedPoint& e = polygon[(i + 1) % polygon.size()];
    const bool s_in = keep(s.value), e_in = keep(e.value);
    if (s_in) out.push_back(s);
    if (s_in != e_in) {
      const double t = (limit - s.value) / (e.value - s.value);
      out.push_back({s.p + t * (e.p - s.p), limit});
    }
  }
  return out;
}

Piece clipped_piece(const std::array<ValuedPoint, 3>& corners, double low, double high,
                    bool clip_low, bool clip_high) {
  std::vector<ValuedPoint> polygon(corners.begin(), corners.end());
  if (clip_low) polygon = clip(polygon, low, [low](double v) { return v >= low; });
  if (clip_high) polygon = clip(polygon, high, [high](double v) { return v <= high; });
  Piece piece;
  if (polygon.size() < 3) return piece;
  glm::dvec3 weighted(0.0);
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    const double a =
        0.5 * glm::length(glm::cross(polygon[i].p - polygon[0].p, polygon[i + 1].p - polygon[0].p));
    piece.area += a;
    weighted += a * (polygon[0].p + polygon[i].p + polygon[i + 1].p) / 3.0;
  }
  glm::dvec3 mean(0.0);
  for (const auto& v : polygon) mean += v.p;
  piece.centroid = piece.area > 0.0 ? weighted / piece.area : mean / double(polygon.size());
  return piece;
}

// Intervals [first, last] of the 2^k-cut range that the values [lo, hi] cover with positive
// length (a range that is a single value: the interval holding it).
std::pair<int, int> covered_intervals(double lo, double hi, int intervals) {
  const double r = double(intervals);
  const int first = std::clamp(int(std::floor(lo * r)), 0, intervals - 1);
  if (!(hi > lo)) return {first, first};
  const int last = std::clamp(int(std::ceil(hi * r)) - 1, first, intervals - 1);
  return {first, last};
}

// Builds a level's nodes and edges from node-to-node adjacency pairs, merging nothing.
void finish_edges(std::vector<std::pair<int, int>>& edges) {
  for (auto& e : edges)
    if (e.first > e.second) std::swap(e.first, e.second);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
}

ReebLevel finest_level(const RawMesh& mesh, const std::vector<double>& mu, int intervals,
                       const EdgeIncidence& incidence, const Progress& progress) {
  const std::size_t triangle_count = mesh.triangles.size();
  // Pieces of triangle t: intervals first_interval[t] .. + count, at piece_offset[t].
  std::vector<int> first_interval(triangle_count), interval_count(triangle_count);
  std::vector<std::size_t> piece_offset(triangle_count + 1, 0);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const auto& tri = mesh.triangles[t];
    const double a = mu[std::size_t(tri[0])], b = mu[std::size_t(tri[1])],
                 c = mu[std::size_t(tri[2])];
    const auto [first, last] =
        covered_intervals(std::min({a, b, c}), std::max({a, b, c}), intervals);
    first_interval[t] = first;
    interval_count[t] = last - first + 1;
    piece_offset[t + 1] = piece_offset[t] + std::size_t(interval_count[t]);
  }
  const std::size_t piece_count = piece_offset.back();
  auto piece_of = [&](std::size_t t, int interval) -> long long {
    const int k = interval - first_interval[t];
    return k >= 0 && k < interval_count[t] ? (long long)(piece_offset[t] + std::size_t(k)) : -1;
  };

  std::vector<Piece> pieces(piece_count);
  const double r = double(intervals);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    if (t % 4096 == 0) progress.check();
    const auto& tri = mesh.triangles[t];
    std::array<ValuedPoint, 3> corners;
    for (std::size_t k = 0; k < 3; ++k)
      corners[k] = {glm::dvec3(mesh.positions[std::size_t(tri[k])]), mu[std::size_t(tri[k])]};
    for (int k = 0; k < interval_count[t]; ++k) {
      const int j = first_interval[t] + k;
      pieces[piece_offset[t] + std::size_t(k)] =
          clipped_piece(corners, j / r, (j + 1) / r, k > 0, k + 1 < interval_count[t]);
    }
  }

  // Regions: pieces of one interval joined across the mesh edges they share. Adjacency
  // between intervals: neighbouring pieces of one triangle, and pieces of neighbouring
  // intervals meeting along an edge that lies on the iso-line between them.
  UnionFind regions(piece_count);
  std::vector<std::pair<std::size_t, std::size_t>> touching;  // piece pairs, intervals j, j + 1
  for (std::size_t t = 0; t < triangle_count; ++t)
    for (int k = 0; k + 1 < interval_count[t]; ++k)
      touching.push_back({piece_offset[t] + std::size_t(k), piece_offset[t] + std::size_t(k) + 1});
  std::vector<std::pair<int, std::size_t>> on_edge;  // (interval, piece) touching the edge
  for (std::size_t e = 0; e < incidence.edges.size(); ++e) {
    if (e % 8192 == 0) progress.check();
    const auto& edge = incidence.edges[e];
    if (edge.use_count < 2) continue;
    const double lo = std::min(mu[std::size_t(edge.a)], mu[std::size_t(edge.b)]);
    const double hi = std::max(mu[std::size_t(edge.a)], mu[std::size_t(edge.b)]);
    // Every interval the closed edge range meets, so an edge exactly on an iso-value joins
    // the pieces of both intervals beside it.
    const int first = std::clamp(int(std::ceil(lo * r)) - 1, 0, intervals - 1);
    const int last = std::clamp(int(std::floor(hi * r)), 0, intervals - 1);
    on_edge.clear();
    for (std::size_t u = 0; u < edge.use_count; ++u) {
      const std::size_t t = std::size_t(incidence.triangles[edge.first_use + u]);
      for (int j = first; j <= last; ++j)
        if (const long long p = piece_of(t, j); p >= 0) on_edge.push_back({j, std::size_t(p)});
    }
    std::sort(on_edge.begin(), on_edge.end());
    for (std::size_t i = 1; i < on_edge.size(); ++i) {
      if (on_edge[i].first == on_edge[i - 1].first)
        regions.unite(on_edge[i].second, on_edge[i - 1].second);
      else if (on_edge[i].first == on_edge[i - 1].first + 1)
        touching.push_back({on_edge[i - 1].second, on_edge[i].second});
    }
  }

  std::vector<int> node_of;
  const std::size_t node_count = number_sets(regions, piece_count, node_of);
  ReebLevel level;
  level.intervals = intervals;
  level.nodes.resize(node_count);
  std::vector<glm::dvec3> weighted(node_count, glm::dvec3(0.0)), mean(node_count, glm::dvec3(0.0));
  std::vector<int> members(node_count, 0);
  for (std::size_t t = 0; t < triangle_count; ++t)
    for (int k = 0; k < interval_count[t]; ++k) {
      const std::size_t p = piece_offset[t] + std::size_t(k);
      const std::size_t n = std::size_t(node_of[p]);
      level.nodes[n].interval = first_interval[t] + k;
      level.nodes[n].area += pieces[p].area;
      weighted[n] += pieces[p].area * pieces[p].centroid;
      mean[n] += pieces[p].centroid;
      ++members[n];
    }
  for (std::size_t n = 0; n < node_count; ++n)
    level.nodes[n].position = level.nodes[n].area > 0.0 ? weighted[n] / level.nodes[n].area
                                                        : mean[n] / double(members[n]);
  for (const auto& [a, b] : touching) {
    const int na = node_of[a], nb = node_of[b];
    if (na != nb) level.edges.push_back({na, nb});
  }
  finish_edges(level.edges);
  return level;
}

// One level coarser: nodes of interval pairs (2i, 2i + 1) that touch become one.
ReebLevel coarser_level(ReebLevel& fine) {
  UnionFind merged(fine.nodes.size());
  for (const auto& [a, b] : fine.edges)
    if (fine.nodes[std::size_t(a)].interval / 2 == fine.nodes[std::size_t(b)].interval / 2)
      merged.unite(std::size_t(a), std::size_t(b));
  std::vector<int> node_of;
  const std::size_t count = number_sets(merged, fine.nodes.size(), node_of);
  ReebLevel coarse;
  coarse.intervals = fine.intervals / 2;
  coarse.nodes.resize(count);
  std::vector<glm::dvec3> weighted(count, glm::dvec3(0.0)), mean(count, glm::dvec3(0.0));
  std::vector<int> members(count, 0);
  for (std::size_t i = 0; i < fine.nodes.size(); ++i) {
    ReebNode& f = fine.nodes[i];
    const std::size_t n = std::size_t(node_of[i]);
    f.parent = int(n);
    coarse.nodes[n].interval = f.interval / 2;
    coarse.nodes[n].area += f.area;
    weighted[n] += f.area * f.position;
    mean[n] += f.position;
    ++members[n];
  }
  for (std::size_t n = 0; n < count; ++n)
    coarse.nodes[n].position = coarse.nodes[n].area > 0.0 ? weighted[n] / coarse.nodes[n].area
                                                          : mean[n] / double(members[n]);
  for (const auto& [a, b] : fine.edges) {
    const int na = node_of[std::size_t(a)], nb = node_of[std::size_t(b)];
    if (na != nb) coarse.edges.push_back({na, nb});
  }
  finish_edges(coarse.edges);
  return coarse;
}

}  // namespace

std::vector<double> compute_geodesic_mapping_function(const RawMesh& mesh, int base_points,
                                                      const Progress& progress,
                                                      std::vector<int>* base_vertices) {
  const std::size_t n = mesh.positions.size();
  std::vector<double> mu(n, 0.0);
  if (base_vertices) base_vertices->clear();
  if (mesh.triangles.empty()) return mu;
  const EdgeIncidence incidence = edge_incidence(mesh);
  const EdgeGraph graph = edge_graph(mesh, incidence);

  // Components, vertex areas (a third of each triangle's), and each component's share.
  UnionFind sets(n);
  std::vector<double> vertex_area(n, 0.0);
  std::vector<char> used(n, 0);
  for (const auto& tri : mesh.triangles) {
    const double third = triangle_area(mesh, tri) / 3.0;
    for (int k = 0; k < 3; ++k) {
      vertex_area[std::size_t(tri[std::size_t(k)])] += third;
      used[std::size_t(tri[std::size_t(k)])] = 1;
    }
    sets.unite(std::size_t(tri[0]), std::size_t(tri[1]));
    sets.unite(std::size_t(tri[0]), std::size_t(tri[2]));
  }
  std::vector<int> component;
  const std::size_t component_count = number_sets(sets, n, component);
  std::vector<double> component_area(component_count, 0.0);
  std::vector<std::vector<int>> component_vertices(component_count);
  for (std::size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    component_area[std::size_t(component[v])] += vertex_area[v];
    component_vertices[std::size_t(component[v])].push_back(int(v));
  }
  const double total_area = std::accumulate(component_area.begin(), component_area.end(), 0.0);

  // Farthest-point sampling per component; each Dijkstra from a new base point only visits
  // the vertices it takes over, and the Voronoi cells come for free.
  std::vector<int> bases;
  std::vector<double> nearest_distance(n, kUnreached);
  std::vector<int> nearest_base(n, -1);
  std::vector<double> scratch(n, kUnreached);
  for (std::size_t c = 0; c < component_count; ++c) {
    const auto& vertices = component_vertices[c];
    if (vertices.empty()) continue;
    const double share =
        total_area > 0.0 ? component_area[c] / total_area : double(vertices.size()) / double(n);
    const std::size_t wanted = std::clamp<std::size_t>(
        std::size_t(std::lround(double(base_points) * share)), 1, vertices.size());
    // Start from the vertex farthest from the component's first one: on a shape and its
    // rotated copy that is the same place, unlike the first vertex of the file.
    dijkstra(graph, vertices.front(), scratch, progress);
    int next = vertices.front();
    for (int v : vertices)
      if (scratch[std::size_t(v)] > scratch[std::size_t(next)]) next = v;
    for (std::size_t k = 0; k < wanted; ++k) {
      const int label = int(bases.size());
      bases.push_back(next);
      dijkstra(graph, next, scratch, progress, &nearest_distance, &nearest_base, label);
      for (int v : vertices)
        if (nearest_distance[std::size_t(v)] > nearest_distance[std::size_t(next)]) next = v;
      if (nearest_distance[std::size_t(next)] == 0.0) break;  // every vertex is a base point
    }
    progress.update(0.3f * float(c + 1) / float(component_count));
  }
  std::vector<double> base_area(bases.size(), 0.0);
  for (std::size_t v = 0; v < n; ++v)
    if (nearest_base[v] >= 0) base_area[std::size_t(nearest_base[v])] += vertex_area[v];

  // mu(v) = sum_b area(b) g(v, b): full Dijkstras in batches on every core, summed in base
  // order so the result does not depend on the thread count.
  ThreadTeam team;
  const std::size_t batch = std::size_t(team.size()) * 2;
  std::vector<std::vector<double>> distances(batch, std::vector<double>(n));
  for (std::size_t first = 0; first < bases.size(); first += batch) {
    const std::size_t count = std::min(batch, bases.size() - first);
    team.for_range(count, 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        dijkstra(graph, bases[first + i], distances[i], progress);
    });
    for (std::size_t i = 0; i < count; ++i) {
      const double area = base_area[first + i];
      const std::vector<double>& d = distances[i];
      for (std::size_t v = 0; v < n; ++v)
        if (d[v] != kUnreached) mu[v] += area * d[v];
    }
    progress.step(0.3f + 0.7f * float(first + count) / float(bases.size()));
  }

  // Normalised per component: its most central vertex at 0, its farthest at 1.
  std::vector<double> low(component_count, kUnreached), high(component_count, -kUnreached);
  for (std::size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    const std::size_t c = std::size_t(component[v]);
    low[c] = std::min(low[c], mu[v]);
    high[c] = std::max(high[c], mu[v]);
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (!used[v]) {
      mu[v] = 0.0;
      continue;
    }
    const std::size_t c = std::size_t(component[v]);
    const double range = high[c] - low[c];
    // A function that is flat up to rounding (a perfectly symmetric shape) says nothing.
    mu[v] = range > 1e-12 * std::max(1.0, std::abs(high[c])) ? (mu[v] - low[c]) / range : 0.0;
  }
  if (base_vertices) *base_vertices = std::move(bases);
  return mu;
}

std::vector<ReebLevel> compute_reeb_levels(const RawMesh& mesh, const std::vector<double>& mu,
                                           int levels, const Progress& progress) {
  if (levels < 0 || levels > 16)
    throw Error(ErrorKind::kInternal, "levels must lie between 0 and 16");
  if (mu.size() != mesh.positions.size())
    throw Error(ErrorKind::kInternal, "the mapping function needs one value per vertex");
  std::vector<ReebLevel> result(std::size_t(levels) + 1);
  result.back() = finest_level(mesh, mu, 1 << levels, edge_incidence(mesh), progress);
  for (int k = levels - 1; k >= 0; --k) {
    progress.check();
    result[std::size_t(k)] = coarser_level(result[std::size_t(k) + 1]);
  }
  return result;
}

int count_reeb_loops(const ReebLevel& level) {
  UnionFind sets(level.nodes.size());
  for (const auto& [a, b] : level.edges) sets.unite(std::size_t(a), std::size_t(b));
  std::vector<int> label;
  const std::size_t parts = number_sets(sets, level.nodes.size(), label);
  return int(level.edges.size()) - int(level.nodes.size()) + int(parts);
}

std::string MrgJob::Validate() const {
  if (!mesh) return "no mesh";
  if (mesh->triangles.empty()) return "the mesh has no faces";
  if (params.levels < 0 || params.levels > 12)
    return "levels " + std::to_string(params.levels) + " is out of range (0 to 12)";
  if (params.base_points < 1 || params.base_points > 4096)
    return "base points " + std::to_string(params.base_points) + " is out of range (1 to 4096)";
  return {};
}

MultiresolutionReebGraph MrgJob::Run(const Progress& progress) const {
  const std::string problem = Validate();
  if (!problem.empty()) throw Error(ErrorKind::kBadInput, problem);
  MultiresolutionReebGraph graph;
  const Stopwatch total;
  Stopwatch phase;
  graph.mu = compute_geodesic_mapping_function(*mesh, params.base_points, progress.sub(0.0f, 0.8f),
                                               &graph.base_vertices);
  graph.geodesic_ms = phase.lap_ms();
  progress.step(0.8f);
  graph.levels = compute_reeb_levels(*mesh, graph.mu, params.levels, progress.sub(0.8f, 1.0f));
  graph.regions_ms = phase.elapsed_ms();
  graph.total_ms = total.elapsed_ms();
  progress.update(1.0f);
  return graph;
}

}  // namespace a3d
