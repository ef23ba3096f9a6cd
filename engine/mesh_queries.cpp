#include "engine/mesh_queries.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace a3d {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

}  // namespace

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

}  // namespace a3d
