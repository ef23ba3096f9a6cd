// Geometric questions about a triangle surface, answered exactly, for checks that must not
// share the voxel grid's approximations: is a joint inside the body, how far is it from the
// skin. The plain functions visit every triangle; the classes at the end answer many points.
#pragma once

#include "engine/raw_mesh.h"

#include <array>
#include <cstdint>
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <vector>

namespace a3d {

// The generalized winding number (Jacobson et al. 2013): the signed solid angle the surface
// covers seen from `point`, over 4 pi. 1 inside a closed outward surface, 0 outside, and a
// smooth fraction near holes, so an open mesh still answers sensibly.
double winding_number(const RawMesh& mesh, const glm::dvec3& point);

// Inside when the winding number's magnitude reaches one half (either orientation).
bool is_inside(const RawMesh& mesh, const glm::dvec3& point);

// The winding number of a closed surface (every part closed, as capping makes them) counted
// along a ray: the signed crossings of a fixed, generic direction from `point`. The same
// integer as winding_number there, for a ray-triangle test per triangle instead of a solid
// angle: several times faster. Meaningless for an open surface.
int closed_winding_number(const RawMesh& mesh, const glm::dvec3& point);

// Distance from `point` to the segment from `a` to `b` (to `a` when they coincide): how far a
// vertex or a part is from a bone, or on screen the pointer from a bone's picture. One
// implementation for both.
double distance_to_segment(const glm::dvec3& point, const glm::dvec3& a, const glm::dvec3& b);
float distance_to_segment(glm::vec2 point, glm::vec2 a, glm::vec2 b);

// Where the ray `origin + t * direction` crosses the triangle `a`, `b`, `c` (Moeller-Trumbore),
// from either side: `t` (negative behind the origin), and `determinant`, which is
// -(direction . the triangle's normal (b - a) x (c - a)) and so says which way the ray goes
// through. None when it misses, or runs along the triangle's plane (|determinant| below
// `parallel`, or zero). The same arithmetic in float (picking on screen) and double.
template <typename T>
struct RayTriangleHit {
  T t, determinant;
};
std::optional<RayTriangleHit<double>> ray_triangle_hit(const glm::dvec3& origin,
                                                       const glm::dvec3& direction,
                                                       const glm::dvec3& a, const glm::dvec3& b,
                                                       const glm::dvec3& c, double parallel = 0.0);
std::optional<RayTriangleHit<float>> ray_triangle_hit(const glm::vec3& origin,
                                                      const glm::vec3& direction,
                                                      const glm::vec3& a, const glm::vec3& b,
                                                      const glm::vec3& c, float parallel = 0.0f);

// Distance from `point` to the nearest point of any triangle.
double distance_to_surface(const RawMesh& mesh, const glm::dvec3& point);

// closed_winding_number at many points, fast: the triangles are binned by where they cross the
// (y, z) plane, so a query counts the crossings of a ray along +x (moved off round numbers by a
// fixed sliver) with the triangles of its own bin only.
class ClosedWindingCounter {
 public:
  explicit ClosedWindingCounter(const RawMesh& mesh);
  int at(const glm::dvec3& point) const;

 private:
  const RawMesh* mesh_;
  glm::dvec2 low_{0.0}, cell_{1.0};
  int cells_ = 1;
  double nudge_ = 0.0;
  std::vector<std::uint32_t> start_;  // per bin, its triangles in `triangles_`
  std::vector<std::uint32_t> triangles_;
};

// The generalized winding number at many points, fast: a bounding-volume hierarchy over the
// triangles, and for clusters seen from farther than twice their size their dipole
// approximation (Barill et al. 2018: a cluster of total vector area A at centre c, seen from q,
// adds about A . (c - q) / (4 pi |c - q|^3)). Near the surface it is the exact sum, so it
// answers inside / outside like winding_number, at a logarithmic cost per point.
class WindingNumberTree {
 public:
  // The triangles `triangles` of `mesh`, with their corners taken from `corners` (the mesh's
  // positions in any frame, e.g. voxel units).
  WindingNumberTree(const std::vector<glm::dvec3>& corners, const RawMesh& mesh,
                    const std::vector<int>& triangles);
  // Every triangle of `mesh` at its own positions.
  explicit WindingNumberTree(const RawMesh& mesh);

  double at(const glm::dvec3& point) const;
  bool inside(const glm::dvec3& point) const;  // |winding number| >= 1/2

 private:
  using Triangle = std::array<glm::dvec3, 3>;
  struct Node {
    glm::dvec3 centre{0.0};  // area-weighted
    glm::dvec3 area{0.0};    // sum of the triangles' vector areas
    double radius = 0.0;     // of a ball around centre holding every corner
    std::uint32_t first = 0, count = 0;
    std::uint32_t left = 0;  // children at left and left + 1; 0 for a leaf
  };
  void build(std::uint32_t index, std::size_t first, std::size_t count);

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
};

// The nearest point of a set of triangles to many points, and the triangles near a box: a
// hierarchy of bounding boxes over them (median splits, a few triangles a leaf), searched
// nearer box first and pruned by the best distance so far, so a query costs about the log of
// the triangles instead of all of them (an accessory's 100k vertices against the body).
class TriangleTree {
 public:
  // The triangles `triangles` of `mesh` (indices into mesh.triangles), at its positions.
  TriangleTree(const RawMesh& mesh, const std::vector<int>& triangles);

  struct Nearest {
    int triangle = -1;  // into mesh.triangles; -1 when the tree holds no triangle
    glm::dvec3 point{0.0};
    glm::dvec3 barycentric{0.0};  // of `point`, per corner of the triangle, summing to 1
    double distance = 0.0;
  };
  Nearest nearest(const glm::dvec3& point) const;

  // Calls `visit` with every triangle (into mesh.triangles) whose box meets [low, high].
  void overlapping(const glm::dvec3& low, const glm::dvec3& high,
                   const std::function<void(int triangle)>& visit) const;

  bool empty() const { return nodes_.empty(); }

 private:
  struct Node {
    glm::dvec3 low{0.0}, high{0.0};
    std::uint32_t first = 0, count = 0;
    std::uint32_t left = 0;  // children at left and left + 1; 0 for a leaf
  };
  void build(std::uint32_t index, std::size_t first, std::size_t count);

  const RawMesh* mesh_;
  std::vector<int> triangles_;                      // reordered so every node's are contiguous
  std::vector<std::array<glm::dvec3, 3>> corners_;  // per entry of triangles_, read in place
  std::vector<Node> nodes_;
};

// Whether two triangles cross: an edge of one passes through the other (touching at a corner
// or lying in one plane counts as not crossing, as two faces resting on each other do not).
bool triangles_cross(const std::array<glm::dvec3, 3>& a, const std::array<glm::dvec3, 3>& b);

}  // namespace a3d
