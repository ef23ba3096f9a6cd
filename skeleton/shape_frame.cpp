#include "skeleton/shape_frame.h"

#include "skeleton/parallel.h"
#include "skeleton/same_position.h"
#include "skeleton/symmetric_eigen.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace a3d {

glm::dvec3 ShapeFrame::to_local(const glm::dvec3& world) const {
  return glm::transpose(axes) * (world - origin);
}

glm::dvec3 ShapeFrame::to_world(const glm::dvec3& local) const {
  return origin + axes * local;
}

std::vector<int> same_position_vertices(const RawMesh& mesh) {
  const std::size_t count = mesh.positions.size();
  std::vector<int> first(count);
  // +0.0f for -0.0f so that keys compare positions, not bit patterns.
  auto key_of = [&](std::size_t i) {
    const glm::vec3& p = mesh.positions[i];
    return std::array<std::uint32_t, 3>{std::bit_cast<std::uint32_t>(p.x + 0.0f),
                                        std::bit_cast<std::uint32_t>(p.y + 0.0f),
                                        std::bit_cast<std::uint32_t>(p.z + 0.0f)};
  };
  // Open addressing over vertex numbers, at most half full: a probe mostly meets an empty
  // slot, and the table (4 bytes a slot) stays small enough for the cache on a large mesh.
  std::size_t capacity = 16;
  while (capacity < 2 * count) capacity *= 2;
  std::vector<int> table(capacity, -1);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::vec3& p = mesh.positions[i];
    first[i] = int(i);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const auto key = key_of(i);
    std::uint64_t h = (std::uint64_t(key[0]) << 32 | key[1]) * 0x9E3779B97F4A7C15ull;
    h = (h ^ key[2]) * 0xff51afd7ed558ccdull;
    for (std::size_t slot = std::size_t(h >> 32) & (capacity - 1);;
         slot = (slot + 1) & (capacity - 1)) {
      const int entry = table[slot];
      if (entry < 0) {
        table[slot] = int(i);
        break;
      }
      const auto other = key_of(std::size_t(entry));
      if (other[0] == key[0] && other[1] == key[1] && other[2] == key[2]) {
        first[i] = entry;
        break;
      }
    }
  }
  return first;
}

std::vector<int> distinct_triangles(const RawMesh& mesh) {
  return distinct_triangles(mesh, same_position_vertices(mesh));
}

std::vector<int> distinct_triangles(const RawMesh& mesh, const std::vector<int>& first) {
  const std::size_t vertex_count = mesh.positions.size();
  auto usable = [&](int i) {
    if (i < 0 || std::size_t(i) >= vertex_count) return false;
    const glm::vec3& p = mesh.positions[std::size_t(i)];
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  };
  // Each usable triangle as its corners' first vertices, ascending: the same three positions
  // give the same triple, in either orientation and whatever the indices.
  const std::size_t triangle_count = mesh.triangles.size();
  auto corners_of = [&](std::size_t t, std::array<std::uint32_t, 3>& c) {
    const auto& tri = mesh.triangles[t];
    if (!usable(tri[0]) || !usable(tri[1]) || !usable(tri[2])) return false;
    c = {std::uint32_t(first[std::size_t(tri[0])]), std::uint32_t(first[std::size_t(tri[1])]),
         std::uint32_t(first[std::size_t(tri[2])])};
    if (c[1] < c[0]) std::swap(c[0], c[1]);
    if (c[2] < c[1]) std::swap(c[1], c[2]);
    if (c[1] < c[0]) std::swap(c[0], c[1]);
    // Two corners at one position: no area, and no side to be inside of.
    return c[0] != c[1] && c[1] != c[2];
  };
  std::vector<char> candidate(triangle_count, 0);
  std::vector<std::uint32_t> bucket_start(vertex_count + 1, 0);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    std::array<std::uint32_t, 3> c;
    if (!corners_of(t, c)) continue;
    candidate[t] = 1;
    ++bucket_start[c[0] + 1];
  }
  // Triangles grouped by their lowest corner, in file order within a group (a counting sort):
  // copies share a group, and each group is small, so sorting it finds them. A group's
  // entries carry the other two corners, so the sort reads its own few entries, not the
  // triples of triangles all over the mesh (cache misses on every one on a large mesh).
  for (std::size_t v = 0; v < vertex_count; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<std::array<std::uint32_t, 3>> grouped(bucket_start[vertex_count]);  // c1, c2, t
  {
    std::vector<std::uint32_t> cursor(bucket_start.begin(), bucket_start.end() - 1);
    for (std::size_t t = 0; t < triangle_count; ++t) {
      std::array<std::uint32_t, 3> c;
      if (candidate[t] && corners_of(t, c))
        grouped[cursor[c[0]]++] = {c[1], c[2], std::uint32_t(t)};
    }
  }
  for (std::size_t v = 0; v < vertex_count; ++v) {
    const auto begin = grouped.begin() + std::ptrdiff_t(bucket_start[v]);
    const auto end = grouped.begin() + std::ptrdiff_t(bucket_start[v + 1]);
    if (end - begin < 2) continue;
    // First come, first kept: of each run of equal corners the lowest index stays.
    // Every triple here starts with v: the other two corners and the index decide.
    std::sort(begin, end);
    for (auto it = begin + 1; it != end; ++it)
      if ((*it)[0] == (*(it - 1))[0] && (*it)[1] == (*(it - 1))[1]) candidate[(*it)[2]] = 0;
  }
  std::vector<int> kept;
  kept.reserve(grouped.size());
  for (std::size_t t = 0; t < triangle_count; ++t)
    if (candidate[t]) kept.push_back(int(t));
  return kept;
}

namespace {

// Relative tolerance under which two variances count as equal and a third moment as zero.
constexpr double kTieTolerance = 1e-3;

using Tensor3 = std::array<double, 27>;  // symmetric, element (i, j, k) at 9i + 3j + k

double cubic_form(const Tensor3& t, const glm::dvec3& u) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) sum += t[std::size_t(9 * i + 3 * j + k)] * u[i] * u[j] * u[k];
  return sum;
}

struct SurfaceMoments {
  double area = 0.0;
  glm::dvec3 centroid{0.0};
  glm::dmat3 covariance{0.0};  // about the centroid, per unit area
  Tensor3 third{};             // about the centroid, per unit area
};

// Exact area integrals of 1, x, x x^T and x (x) x (x) x over the triangles (linear
// functions integrated against barycentric monomials), so the frame depends on the surface
// and not on how it is sampled by vertices.
SurfaceMoments surface_moments(const RawMesh& mesh, const std::vector<int>& triangles,
                               unsigned threads) {
  SurfaceMoments m;
  auto corners = [&](int t) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    return std::array<glm::dvec3, 3>{glm::dvec3(mesh.positions[std::size_t(tri[0])]),
                                     glm::dvec3(mesh.positions[std::size_t(tri[1])]),
                                     glm::dvec3(mesh.positions[std::size_t(tri[2])])};
  };
  // A first guess of the centre keeps the later sums small (no cancellation far from 0).
  glm::dvec3 guess{0.0};
  for (int t : triangles) {
    const auto c = corners(t);
    guess += (c[0] + c[1] + c[2]) / 3.0;
  }
  if (!triangles.empty()) guess /= double(triangles.size());

  glm::dvec3 first{0.0};
  for (int t : triangles) {
    auto c = corners(t);
    for (auto& p : c) p -= guess;
    const double a = 0.5 * glm::length(glm::cross(c[1] - c[0], c[2] - c[0]));
    m.area += a;
    first += a * (c[0] + c[1] + c[2]) / 3.0;
  }
  if (!(m.area > 0.0)) {
    m.area = 0.0;
    m.centroid = guess;
    return m;
  }
  m.centroid = guess + first / m.area;

  // The second and third moments, the costly part, in a fixed number of pieces summed in
  // order: the same bits on any number of threads.
  constexpr std::size_t kPieces = 16;
  std::array<glm::dmat3, kPieces> second_of{};
  std::array<Tensor3, kPieces> third_of{};
  ThreadTeam team(threads);
  team.run(plan_chunks(triangles.size(), 1024, kPieces),
           [&](std::size_t piece, std::size_t begin, std::size_t end) {
             glm::dmat3 second{0.0};
             Tensor3 third{};
             for (std::size_t n = begin; n < end; ++n) {
               auto c = corners(triangles[n]);
               for (auto& p : c) p -= m.centroid;
               const double a = 0.5 * glm::length(glm::cross(c[1] - c[0], c[2] - c[0]));
               if (a == 0.0) continue;
               const glm::dvec3 s = c[0] + c[1] + c[2];
               // Integral of x_i x_j over the triangle: a/12 (sum_v v_i v_j + s_i s_j).
               glm::dmat3 q{0.0};
               for (const auto& v : c) q += glm::outerProduct(v, v);
               second += (a / 12.0) * (q + glm::outerProduct(s, s));
               // Integral of x_i x_j x_k: a/60 (s_i s_j s_k + Q_ij s_k + Q_jk s_i + Q_ik s_j
               //                                 + 2 sum_v v_i v_j v_k).
               for (int i = 0; i < 3; ++i)
                 for (int j = i; j < 3; ++j)
                   for (int k = j; k < 3; ++k) {
                     double cube = 0.0;
                     for (const auto& v : c) cube += v[i] * v[j] * v[k];
                     const double value = s[i] * s[j] * s[k] + q[j][i] * s[k] + q[k][j] * s[i] +
                                          q[k][i] * s[j] + 2.0 * cube;
                     third[std::size_t(9 * i + 3 * j + k)] += (a / 60.0) * value;
                   }
             }
             second_of[piece] = second;
             third_of[piece] = third;
           });
  glm::dmat3 second{0.0};
  Tensor3 third{};
  for (std::size_t piece = 0; piece < kPieces; ++piece) {
    second += second_of[piece];
    for (std::size_t i = 0; i < third.size(); ++i) third[i] += third_of[piece][i];
  }
  m.covariance = second / m.area;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      for (int k = j; k < 3; ++k) {
        const double v = third[std::size_t(9 * i + 3 * j + k)] / m.area;
        const int perms[6][3] = {{i, j, k}, {i, k, j}, {j, i, k}, {j, k, i}, {k, i, j}, {k, j, i}};
        for (const auto& p : perms) m.third[std::size_t(9 * p[0] + 3 * p[1] + p[2])] = v;
      }
  return m;
}

struct Eigen3 {
  std::array<double, 3> values{};
  std::array<glm::dvec3, 3> vectors{};  // orthonormal, values descending
};

Eigen3 symmetric_eigen(const glm::dmat3& matrix) {
  std::array<std::array<double, 3>, 3> rows{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rows[std::size_t(i)][std::size_t(j)] = matrix[j][i];
  const SymmetricEigen<3> eigen = a3d::symmetric_eigen<3>(rows);
  Eigen3 e;
  for (std::size_t i = 0; i < 3; ++i) {
    e.values[i] = eigen.values[i];
    e.vectors[i] =
        glm::normalize(glm::dvec3(eigen.vectors[i][0], eigen.vectors[i][1], eigen.vectors[i][2]));
  }
  return e;
}

bool nearly_equal(double a, double b) {
  return std::abs(a - b) <= kTieTolerance * std::max(std::abs(a), std::abs(b));
}

// The world axis (x before y before z on a tie) whose projection onto the plane or space
// spanned by `basis` is longest, projected and normalised: the fallback when the shape
// itself does not single out a direction.
glm::dvec3 world_axis_in_span(const std::vector<glm::dvec3>& basis) {
  glm::dvec3 best{0.0};
  double best_length = -1.0;
  for (int w = 0; w < 3; ++w) {
    glm::dvec3 axis{0.0};
    axis[w] = 1.0;
    glm::dvec3 projection{0.0};
    for (const auto& b : basis) projection += glm::dot(axis, b) * b;
    const double length = glm::length(projection);
    if (length > best_length + 1e-9) {
      best_length = length;
      best = projection / length;
    }
  }
  return best;
}

// Largest component positive (the first of near-equal ones): the sign rule for an axis whose
// third moment is ~0.
glm::dvec3 sign_by_components(const glm::dvec3& u) {
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(u[i]) > std::abs(u[best]) + 1e-9) best = i;
  return u[best] < 0.0 ? -u : u;
}

double third_moment_tolerance(double variance) {
  return kTieTolerance * std::pow(std::max(variance, 0.0), 1.5);
}

// Signs an axis by its third moment (positive side = the heavier tail).
glm::dvec3 sign_by_skewness(const glm::dvec3& u, const SurfaceMoments& m) {
  const double variance = glm::dot(u, m.covariance * u);
  const double skew = cubic_form(m.third, u);
  if (std::abs(skew) <= third_moment_tolerance(variance)) return sign_by_components(u);
  return skew < 0.0 ? -u : u;
}

// In the plane of orthonormal p, q (where the variance is the same in every direction), the
// direction with the largest third moment, if there is a single clear one; otherwise the
// world-axis fallback. The third moment in the plane is a binary cubic form
// g(t) = A c^3 + 3B c^2 s + 3C c s^2 + D s^3 with c = cos t, s = sin t; it rotates with the
// shape, so its maximum does too.
glm::dvec3 skewest_direction_in_plane(const glm::dvec3& p, const glm::dvec3& q,
                                      const SurfaceMoments& m) {
  auto direction = [&](double t) { return std::cos(t) * p + std::sin(t) * q; };
  auto g = [&](double t) { return cubic_form(m.third, direction(t)); };
  constexpr int kSamples = 720;
  constexpr double kTwoPi = 6.283185307179586;
  std::array<double, kSamples> values{};
  for (int i = 0; i < kSamples; ++i) values[std::size_t(i)] = g(kTwoPi * i / kSamples);
  // Local maxima of the samples, best first.
  std::vector<int> peaks;
  for (int i = 0; i < kSamples; ++i) {
    const double here = values[std::size_t(i)];
    if (here > values[std::size_t((i + kSamples - 1) % kSamples)] &&
        here >= values[std::size_t((i + 1) % kSamples)])
      peaks.push_back(i);
  }
  std::sort(peaks.begin(), peaks.end(),
            [&](int a, int b) { return values[std::size_t(a)] > values[std::size_t(b)]; });
  const double variance = glm::dot(p, m.covariance * p);
  const double tolerance = third_moment_tolerance(variance);
  if (peaks.empty() || values[std::size_t(peaks[0])] <= tolerance ||
      (peaks.size() > 1 &&
       values[std::size_t(peaks[1])] >= values[std::size_t(peaks[0])] - tolerance))
    return world_axis_in_span({p, q});
  // Golden-section refinement between the neighbouring samples.
  double lo = kTwoPi * (peaks[0] - 1) / kSamples;
  double hi = kTwoPi * (peaks[0] + 1) / kSamples;
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double g1 = g(x1), g2 = g(x2);
  for (int i = 0; i < 80; ++i) {
    if (g1 < g2) {
      lo = x1;
      x1 = x2;
      g1 = g2;
      x2 = lo + kInvPhi * (hi - lo);
      g2 = g(x2);
    } else {
      hi = x2;
      x2 = x1;
      g2 = g1;
      x1 = hi - kInvPhi * (hi - lo);
      g1 = g(x1);
    }
  }
  return glm::normalize(direction(0.5 * (lo + hi)));
}

}  // namespace

ShapeFrame compute_shape_frame(const RawMesh& mesh, unsigned threads) {
  const std::vector<int> triangles = distinct_triangles(mesh);
  const SurfaceMoments m = surface_moments(mesh, triangles, threads);
  ShapeFrame frame;
  frame.origin = m.centroid;
  if (m.area == 0.0) return frame;  // nothing to measure: world axes at the centre

  const Eigen3 e = symmetric_eigen(m.covariance);
  const bool tie01 = nearly_equal(e.values[0], e.values[1]);
  const bool tie12 = nearly_equal(e.values[1], e.values[2]);
  glm::dvec3 a0, a1;
  if (tie01 && tie12) {
    // No preferred direction at all (sphere, cube): world axes, then third-moment signs.
    a0 = world_axis_in_span({e.vectors[0], e.vectors[1], e.vectors[2]});
    const glm::dvec3 rest_p = glm::normalize(
        glm::cross(a0, std::abs(a0.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 rest_q = glm::cross(a0, rest_p);
    a1 = world_axis_in_span({rest_p, rest_q});
    a0 = sign_by_skewness(a0, m);
  } else if (tie01) {
    a0 = skewest_direction_in_plane(e.vectors[0], e.vectors[1], m);
    a0 = sign_by_skewness(a0, m);
    a1 = glm::normalize(glm::cross(e.vectors[2], a0));
  } else if (tie12) {
    a0 = sign_by_skewness(e.vectors[0], m);
    a1 = skewest_direction_in_plane(e.vectors[1], e.vectors[2], m);
  } else {
    a0 = sign_by_skewness(e.vectors[0], m);
    a1 = e.vectors[1];
  }
  a1 = sign_by_skewness(a1, m);
  const glm::dvec3 a2 = glm::normalize(glm::cross(a0, a1));
  frame.axes = glm::dmat3(a0, a1, a2);
  frame.spread = glm::dvec3(glm::dot(a0, m.covariance * a0), glm::dot(a1, m.covariance * a1),
                            glm::dot(a2, m.covariance * a2));
  return frame;
}

}  // namespace a3d
