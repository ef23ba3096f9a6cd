#include "engine/mesh_queries.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <limits>

namespace a3d {
namespace {

template <typename Vec>
typename Vec::value_type segment_distance(const Vec& point, const Vec& a, const Vec& b) {
  using T = typename Vec::value_type;
  const Vec ab = b - a;
  const T length2 = glm::dot(ab, ab);
  const T t = length2 > T(0) ? std::clamp(glm::dot(point - a, ab) / length2, T(0), T(1)) : T(0);
  return glm::length(point - (a + t * ab));
}

template <typename T, glm::qualifier Q>
std::optional<RayTriangleHit<T>> moeller_trumbore(const glm::vec<3, T, Q>& origin,
                                                  const glm::vec<3, T, Q>& direction,
                                                  const glm::vec<3, T, Q>& a,
                                                  const glm::vec<3, T, Q>& b,
                                                  const glm::vec<3, T, Q>& c, T parallel) {
  const glm::vec<3, T, Q> ab = b - a, ac = c - a;
  const glm::vec<3, T, Q> p = glm::cross(direction, ac);
  const T determinant = glm::dot(ab, p);
  if (determinant == T(0) || std::abs(determinant) < parallel) return std::nullopt;
  const T inverse = T(1) / determinant;
  const glm::vec<3, T, Q> s = origin - a;
  const T u = glm::dot(s, p) * inverse;
  if (u < T(0) || u > T(1)) return std::nullopt;
  const glm::vec<3, T, Q> q = glm::cross(s, ab);
  const T v = glm::dot(direction, q) * inverse;
  if (v < T(0) || u + v > T(1)) return std::nullopt;
  return RayTriangleHit<T>{glm::dot(ac, q) * inverse, determinant};
}

// Barycentric weights of the point of triangle abc closest to p (Ericson, Real-Time Collision
// Detection, 5.1.5).
glm::dvec3 closest_weights_on_triangle(const glm::dvec3& p, const glm::dvec3& a,
                                       const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    return {1.0 - t, t, 0.0};
  }
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    return {1.0 - t, 0.0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - t, t};
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  return {1.0 - v - w, v, w};
}

glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c) {
  const glm::dvec3 w = closest_weights_on_triangle(p, a, b, c);
  return w.x * a + w.y * b + w.z * c;
}

// Squared distance from p to the box [low, high] (0 inside it).
double box_distance2(const glm::dvec3& p, const glm::dvec3& low, const glm::dvec3& high) {
  const glm::dvec3 d = glm::max(glm::max(low - p, p - high), glm::dvec3(0.0));
  return glm::dot(d, d);
}

// Signed solid angle of the triangle seen from q (Van Oosterom and Strackee 1983).
double triangle_solid_angle(const std::array<glm::dvec3, 3>& t, const glm::dvec3& q) {
  const glm::dvec3 a = t[0] - q, b = t[1] - q, c = t[2] - q;
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  const double numerator = glm::dot(a, glm::cross(b, c));
  const double denominator =
      la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
  return 2.0 * std::atan2(numerator, denominator);
}

constexpr double kFarFactor = 2.0;
constexpr std::size_t kLeafSize = 4;

}  // namespace

ClosedWindingCounter::ClosedWindingCounter(const RawMesh& mesh) : mesh_(&mesh) {
  if (mesh.triangles.empty()) return;
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const auto& t : mesh.triangles)
    for (int v : t) {
      const glm::dvec2 q(mesh.positions[std::size_t(v)].y, mesh.positions[std::size_t(v)].z);
      lo = glm::min(lo, q);
      hi = glm::max(hi, q);
    }
  // About four triangles a bin when they spread evenly.
  cells_ = std::clamp(int(std::sqrt(double(mesh.triangles.size()) / 4.0)), 1, 512);
  low_ = lo;
  cell_ = glm::max((hi - lo) / double(cells_), glm::dvec2(1e-300));
  nudge_ = 1.2345678901234e-7 * std::max(hi.x - lo.x, hi.y - lo.y);
  auto range = [&](const std::array<int, 3>& t, int axis) {
    double a = 1e300, b = -1e300;
    for (int v : t) {
      const double c =
          axis == 0 ? mesh.positions[std::size_t(v)].y : mesh.positions[std::size_t(v)].z;
      a = std::min(a, c);
      b = std::max(b, c);
    }
    return std::pair<int, int>{
        std::clamp(int(std::floor((a - low_[axis]) / cell_[axis])), 0, cells_ - 1),
        std::clamp(int(std::floor((b - low_[axis]) / cell_[axis])), 0, cells_ - 1)};
  };
  std::vector<std::uint32_t> count(std::size_t(cells_) * std::size_t(cells_) + 1, 0);
  for (const auto& t : mesh.triangles) {
    const auto [y0, y1] = range(t, 0);
    const auto [z0, z1] = range(t, 1);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        ++count[std::size_t(z) * std::size_t(cells_) + std::size_t(y) + 1];
  }
  for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  start_ = count;
  triangles_.resize(count.back());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto [y0, y1] = range(mesh.triangles[f], 0);
    const auto [z0, z1] = range(mesh.triangles[f], 1);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        triangles_[count[std::size_t(z) * std::size_t(cells_) + std::size_t(y)]++] =
            std::uint32_t(f);
  }
}

int ClosedWindingCounter::at(const glm::dvec3& point) const {
  if (start_.empty()) return 0;
  const double y = point.y + nudge_, z = point.z + 0.61803398875 * nudge_;
  const int cy = int(std::floor((y - low_.x) / cell_.x)),
            cz = int(std::floor((z - low_.y) / cell_.y));
  if (cy < 0 || cz < 0 || cy >= cells_ || cz >= cells_) return 0;
  const std::size_t bin = std::size_t(cz) * std::size_t(cells_) + std::size_t(cy);
  int winding = 0;
  for (std::uint32_t k = start_[bin]; k < start_[bin + 1]; ++k) {
    const auto& t = mesh_->triangles[triangles_[k]];
    const glm::dvec3 a(mesh_->positions[std::size_t(t[0])]), b(mesh_->positions[std::size_t(t[1])]),
        c(mesh_->positions[std::size_t(t[2])]);
    // Where the line (y, z) meets the triangle's projection: barycentric in the (y, z) plane.
    const double d = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
    if (d == 0.0) continue;
    const double u = ((y - a.y) * (c.z - a.z) - (c.y - a.y) * (z - a.z)) / d;
    const double v = ((b.y - a.y) * (z - a.z) - (y - a.y) * (b.z - a.z)) / d;
    if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
    if (a.x + u * (b.x - a.x) + v * (c.x - a.x) <= point.x) continue;
    // d is the x component of the face's normal: leaving through a face turned toward +x
    // counts +1.
    winding += d > 0.0 ? 1 : -1;
  }
  return winding;
}

double winding_number(const RawMesh& mesh, const glm::dvec3& point) {
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    // Van Oosterom and Strackee's solid angle of a triangle.
    const glm::dvec3 a = glm::dvec3(mesh.positions[t[0]]) - point;
    const glm::dvec3 b = glm::dvec3(mesh.positions[t[1]]) - point;
    const glm::dvec3 c = glm::dvec3(mesh.positions[t[2]]) - point;
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double numerator = glm::dot(a, glm::cross(b, c));
    const double denominator =
        la * lb * lc + glm::dot(a, b) * lc + glm::dot(b, c) * la + glm::dot(c, a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * 3.14159265358979323846);
}

bool is_inside(const RawMesh& mesh, const glm::dvec3& point) {
  return std::abs(winding_number(mesh, point)) >= 0.5;
}

int closed_winding_number(const RawMesh& mesh, const glm::dvec3& point) {
  // Irrational components keep the ray off the edges and vertices of meshes built on round
  // numbers; a hit exactly on an edge is then as unlikely as a random one.
  const glm::dvec3 direction =
      glm::normalize(glm::dvec3(0.8506508083520399, 0.3090169943749474, 0.4253254041760200));
  int winding = 0;
  for (const auto& t : mesh.triangles) {
    // The ray meets the triangle at a positive distance.
    const auto hit =
        ray_triangle_hit(point, direction, glm::dvec3(mesh.positions[t[0]]),
                         glm::dvec3(mesh.positions[t[1]]), glm::dvec3(mesh.positions[t[2]]));
    if (!hit || hit->t <= 0.0) continue;
    // det = -(direction . normal): leaving through an outward face (its normal along the ray)
    // counts +1, as the point was inside it.
    winding += hit->determinant < 0.0 ? 1 : -1;
  }
  return winding;
}

double distance_to_segment(const glm::dvec3& point, const glm::dvec3& a, const glm::dvec3& b) {
  return segment_distance(point, a, b);
}

float distance_to_segment(glm::vec2 point, glm::vec2 a, glm::vec2 b) {
  return segment_distance(point, a, b);
}

std::optional<RayTriangleHit<double>> ray_triangle_hit(const glm::dvec3& origin,
                                                       const glm::dvec3& direction,
                                                       const glm::dvec3& a, const glm::dvec3& b,
                                                       const glm::dvec3& c, double parallel) {
  return moeller_trumbore(origin, direction, a, b, c, parallel);
}

std::optional<RayTriangleHit<float>> ray_triangle_hit(const glm::vec3& origin,
                                                      const glm::vec3& direction,
                                                      const glm::vec3& a, const glm::vec3& b,
                                                      const glm::vec3& c, float parallel) {
  return moeller_trumbore(origin, direction, a, b, c, parallel);
}

double distance_to_surface(const RawMesh& mesh, const glm::dvec3& point) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 q = closest_point_on_triangle(point, glm::dvec3(mesh.positions[t[0]]),
                                                   glm::dvec3(mesh.positions[t[1]]),
                                                   glm::dvec3(mesh.positions[t[2]]));
    best = std::min(best, glm::distance(point, q));
  }
  return best;
}

WindingNumberTree::WindingNumberTree(const std::vector<glm::dvec3>& corners, const RawMesh& mesh,
                                     const std::vector<int>& triangles) {
  triangles_.reserve(triangles.size());
  for (int t : triangles) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    triangles_.push_back(
        {corners[std::size_t(tri[0])], corners[std::size_t(tri[1])], corners[std::size_t(tri[2])]});
  }
  if (triangles_.empty()) return;
  nodes_.resize(1);
  build(0, 0, triangles_.size());
}

WindingNumberTree::WindingNumberTree(const RawMesh& mesh)
    : WindingNumberTree(
          [&] {
            std::vector<glm::dvec3> corners(mesh.positions.size());
            for (std::size_t i = 0; i < corners.size(); ++i)
              corners[i] = glm::dvec3(mesh.positions[i]);
            return corners;
          }(),
          mesh,
          [&] {
            std::vector<int> all(mesh.triangles.size());
            for (std::size_t i = 0; i < all.size(); ++i) all[i] = int(i);
            return all;
          }()) {}

double WindingNumberTree::at(const glm::dvec3& q) const {
  if (nodes_.empty()) return 0.0;
  double sum = 0.0;
  std::array<std::uint32_t, 128> stack;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const glm::dvec3 to_centre = node.centre - q;
    const double distance = glm::length(to_centre);
    if (distance > kFarFactor * node.radius) {
      sum += glm::dot(node.area, to_centre) / (distance * distance * distance);
    } else if (node.left == 0) {
      for (std::uint32_t t = node.first; t < node.first + node.count; ++t)
        sum += triangle_solid_angle(triangles_[t], q);
    } else if (top + 2 <= stack.size()) {
      stack[top++] = node.left;
      stack[top++] = node.left + 1;
    } else {  // deeper than any balanced tree over 2^64 triangles: never, but stay safe
      for (std::uint32_t t = node.first; t < node.first + node.count; ++t)
        sum += triangle_solid_angle(triangles_[t], q);
    }
  }
  return sum / (4.0 * 3.14159265358979323846);
}

bool WindingNumberTree::inside(const glm::dvec3& point) const {
  return std::abs(at(point)) >= 0.5;
}

void WindingNumberTree::build(std::uint32_t index, std::size_t first, std::size_t count) {
  Node node;
  node.first = std::uint32_t(first);
  node.count = std::uint32_t(count);
  double area_sum = 0.0;
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (std::size_t t = first; t < first + count; ++t) {
    const Triangle& tri = triangles_[t];
    const glm::dvec3 vector_area = 0.5 * glm::cross(tri[1] - tri[0], tri[2] - tri[0]);
    const double a = glm::length(vector_area);
    node.area += vector_area;
    node.centre += a * (tri[0] + tri[1] + tri[2]) / 3.0;
    area_sum += a;
    for (const auto& p : tri) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
  node.centre = area_sum > 0.0 ? node.centre / area_sum : 0.5 * (lo + hi);
  for (std::size_t t = first; t < first + count; ++t)
    for (const auto& p : triangles_[t])
      node.radius = std::max(node.radius, glm::length(p - node.centre));
  if (count > kLeafSize) {
    // Median split of the centroids along the box's longest side.
    const glm::dvec3 extent = hi - lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    auto key = [axis](const Triangle& t) { return t[0][axis] + t[1][axis] + t[2][axis]; };
    const auto begin = triangles_.begin() + std::ptrdiff_t(first);
    std::nth_element(begin, begin + std::ptrdiff_t(count / 2), begin + std::ptrdiff_t(count),
                     [&](const Triangle& a, const Triangle& b) { return key(a) < key(b); });
    node.left = std::uint32_t(nodes_.size());
    nodes_.resize(nodes_.size() + 2);  // the children are adjacent
  }
  nodes_[index] = node;
  if (node.left != 0) {
    build(node.left, first, count / 2);
    build(node.left + 1, first + count / 2, count - count / 2);
  }
}

TriangleTree::TriangleTree(const RawMesh& mesh, const std::vector<int>& triangles)
    : mesh_(&mesh), triangles_(triangles) {
  if (triangles_.empty()) return;
  nodes_.reserve(2 * (triangles_.size() / kLeafSize + 1));
  nodes_.resize(1);
  build(0, 0, triangles_.size());
  corners_.reserve(triangles_.size());
  for (int t : triangles_) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    corners_.push_back({glm::dvec3(mesh.positions[std::size_t(tri[0])]),
                        glm::dvec3(mesh.positions[std::size_t(tri[1])]),
                        glm::dvec3(mesh.positions[std::size_t(tri[2])])});
  }
}

void TriangleTree::build(std::uint32_t index, std::size_t first, std::size_t count) {
  Node node;
  node.first = std::uint32_t(first);
  node.count = std::uint32_t(count);
  node.low = glm::dvec3(std::numeric_limits<double>::infinity());
  node.high = -node.low;
  for (std::size_t t = first; t < first + count; ++t)
    for (int v : mesh_->triangles[std::size_t(triangles_[t])]) {
      const glm::dvec3 p(mesh_->positions[std::size_t(v)]);
      node.low = glm::min(node.low, p);
      node.high = glm::max(node.high, p);
    }
  if (count > kLeafSize) {
    const glm::dvec3 extent = node.high - node.low;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    auto key = [&](int t) {
      const auto& tri = mesh_->triangles[std::size_t(t)];
      return double(mesh_->positions[std::size_t(tri[0])][axis]) +
             mesh_->positions[std::size_t(tri[1])][axis] +
             mesh_->positions[std::size_t(tri[2])][axis];
    };
    const auto begin = triangles_.begin() + std::ptrdiff_t(first);
    std::nth_element(begin, begin + std::ptrdiff_t(count / 2), begin + std::ptrdiff_t(count),
                     [&](int a, int b) { return key(a) < key(b); });
    node.left = std::uint32_t(nodes_.size());
    nodes_.resize(nodes_.size() + 2);
  }
  nodes_[index] = node;
  if (node.left != 0) {
    build(node.left, first, count / 2);
    build(node.left + 1, first + count / 2, count - count / 2);
  }
}

TriangleTree::Nearest TriangleTree::nearest(const glm::dvec3& point) const {
  Nearest best;
  if (nodes_.empty()) return best;
  double best2 = std::numeric_limits<double>::infinity();
  // A balanced tree over 2^32 triangles is 32 deep; each level leaves at most one node waiting.
  std::array<std::pair<double, std::uint32_t>, 96> stack;
  std::size_t top = 0;
  stack[top++] = {box_distance2(point, nodes_[0].low, nodes_[0].high), 0};
  while (top > 0) {
    const auto [d2, index] = stack[--top];
    if (d2 >= best2) continue;
    const Node& node = nodes_[index];
    if (node.left == 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const auto& [a, b, c] = corners_[k];
        const glm::dvec3 w = closest_weights_on_triangle(point, a, b, c);
        const glm::dvec3 q = w.x * a + w.y * b + w.z * c;
        const double e2 = glm::dot(q - point, q - point);
        if (e2 < best2) {
          best2 = e2;
          best = {triangles_[k], q, w, 0.0};
        }
      }
      continue;
    }
    const double near2 = box_distance2(point, nodes_[node.left].low, nodes_[node.left].high);
    const double far2 = box_distance2(point, nodes_[node.left + 1].low, nodes_[node.left + 1].high);
    // The nearer child on top, searched first, so the farther one is often pruned.
    const bool left_nearer = near2 <= far2;
    const std::pair<double, std::uint32_t> first{left_nearer ? near2 : far2,
                                                 left_nearer ? node.left : node.left + 1};
    const std::pair<double, std::uint32_t> second{left_nearer ? far2 : near2,
                                                  left_nearer ? node.left + 1 : node.left};
    if (second.first < best2) stack[top++] = second;
    if (first.first < best2) stack[top++] = first;
  }
  best.distance = std::sqrt(best2);
  return best;
}

void TriangleTree::overlapping(const glm::dvec3& low, const glm::dvec3& high,
                               const std::function<void(int triangle)>& visit) const {
  if (nodes_.empty()) return;
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (glm::any(glm::greaterThan(low, node.high)) || glm::any(glm::lessThan(high, node.low)))
      continue;
    if (node.left == 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const auto& [a, b, c] = corners_[k];
        const glm::dvec3 lo = glm::min(glm::min(a, b), c), hi = glm::max(glm::max(a, b), c);
        if (!glm::any(glm::greaterThan(low, hi)) && !glm::any(glm::lessThan(high, lo)))
          visit(triangles_[k]);
      }
      continue;
    }
    stack.push_back(node.left);
    stack.push_back(node.left + 1);
  }
}

bool triangles_cross(const std::array<glm::dvec3, 3>& a, const std::array<glm::dvec3, 3>& b) {
  // Two triangles in general position cross exactly where an edge of one pierces the other:
  // its ends strictly on either side of the other's plane, and the crossing strictly inside it.
  // Within a ten-millionth of the sizes counts as touching (a figure standing on its base).
  constexpr double kSliver = 1e-7;
  auto pierces = [](const std::array<glm::dvec3, 3>& edges, const std::array<glm::dvec3, 3>& face) {
    const glm::dvec3 normal = glm::cross(face[1] - face[0], face[2] - face[0]);
    const double area2 = glm::dot(normal, normal);
    if (!(area2 > 0.0)) return false;
    const double size = std::sqrt(std::sqrt(area2));
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& from = edges[std::size_t(k)];
      const glm::dvec3& to = edges[std::size_t((k + 1) % 3)];
      const double side_from = glm::dot(from - face[0], normal) / size;
      const double side_to = glm::dot(to - face[0], normal) / size;
      const double margin = kSliver * std::max(size, glm::length(to - from)) * size;
      if (!((side_from > margin && side_to < -margin) || (side_from < -margin && side_to > margin)))
        continue;
      const glm::dvec3 x = from + (to - from) * (side_from / (side_from - side_to));
      // Barycentric coordinates of x from the sub-triangles' signed areas.
      const double u = glm::dot(glm::cross(face[1] - x, face[2] - x), normal) / area2;
      const double v = glm::dot(glm::cross(face[2] - x, face[0] - x), normal) / area2;
      const double w = 1.0 - u - v;
      if (u > kSliver && v > kSliver && w > kSliver) return true;
    }
    return false;
  };
  return pierces(a, b) || pierces(b, a);
}

}  // namespace a3d
