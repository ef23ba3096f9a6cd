// The octree descriptor the skeleton library compares models by (the ICIS 2009 paper's
// octree similarity, dissertation section 7).
//
// compute_shape_descriptor lays the surface in its own frame (compute_shape_frame: centroid,
// principal axes, third-moment signs) and normalises it by its own oriented bounding box,
// each side one unit, so translation, rotation and scale drop out. In that unit box it marks,
// at every octree level from 2 to 2^kDescriptorDepth cells a side, the cells the surface's
// triangles touch (an exact triangle-box overlap test, so no sampling pattern depends on how
// large the model is). Each level keeps two bit sets: `core`, the cells a triangle meets, and
// `reach`, the cells a triangle comes within kDescriptorTolerance (in unit-box coordinates)
// of. A copy whose coordinates moved by less than the tolerance (single-precision rounding
// of a rotated, moved or scaled mesh) has all its core cells inside the original's reach,
// and so differs in nothing.
//
// descriptor_similarity is S = (1 - D) P, the paper's measure:
//   D  the share of core cells, summed over both models and weighted by level (finer levels
//      count double the level above), that the other model does not reach;
//   P  the cosine between the two boxes' diagonals (their proportions).
// The frame's axis signs are ambiguous for a shape whose third moment vanishes along an
// axis (left-right symmetric bodies); S is the best over the four sign flips that keep the
// frame right-handed, and the flip that gave it is returned so a stored skeleton can be laid
// into the new model the same way. A model matches any rotated, moved or uniformly scaled
// copy of itself at 1 within 1e-9 (D is exactly 0, P is 1 to rounding).
#pragma once

#include "engine/raw_mesh.h"
#include "skeleton/shape_frame.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace a3d {

constexpr int kDescriptorDepth = 5;  // the finest level has 32 cells a side
constexpr double kDescriptorTolerance = 1e-4;
constexpr int kDescriptorFormatVersion = 1;

struct DescriptorLevel {
  int cells = 0;                     // per side: 2^level
  std::vector<std::uint64_t> core;   // bit (z * cells + y) * cells + x
  std::vector<std::uint64_t> reach;  // a superset of core
};

struct ShapeDescriptor {
  ShapeFrame frame;                     // of the model it was computed for (not stored)
  glm::dvec3 box_min{0.0};              // oriented bounding box, in frame coordinates
  glm::dvec3 box_size{1.0};             // every side > 0
  std::vector<DescriptorLevel> levels;  // level 1 (2 cells) to kDescriptorDepth

  // Unit-box coordinates ([0, 1] on every axis) of a world point, and back.
  glm::dvec3 to_unit(const glm::dvec3& world) const;
  glm::dvec3 from_unit(const glm::dvec3& unit) const;
  double diagonal() const;  // of the box, in mesh units
};

// The four axis-sign flips that keep a right-handed frame: none, x and y, x and z, y and z.
constexpr int kFrameFlipCount = 4;
// Flips unit-box coordinates (u -> 1 - u on the flipped axes); its own inverse.
glm::dvec3 flip_unit(const glm::dvec3& unit, int flip);

// A level's bits under flip_unit's flip.
DescriptorLevel flip_descriptor_level(const DescriptorLevel& level, int flip);

// P, the cosine between two boxes' diagonals.
double box_proportion(const glm::dvec3& a, const glm::dvec3& b);

// Throws a3d::Error (bad input) for a mesh with no usable triangle.
ShapeDescriptor compute_shape_descriptor(const RawMesh& mesh);

struct DescriptorMatch {
  double similarity = 0.0;  // 0 to 1
  int flip = 0;             // apply flip_unit(., flip) to b's unit coordinates to get a's
};

DescriptorMatch descriptor_similarity(const ShapeDescriptor& a, const ShapeDescriptor& b);

// The same against many stored descriptors: the query's four flips are made once.
class DescriptorMatcher {
 public:
  explicit DescriptorMatcher(const ShapeDescriptor& query);
  DescriptorMatch match(const ShapeDescriptor& stored) const;
  // The same result, comparing only the flips whose upper bound (DescriptorBound's
  // flip_bounds) reaches the best flip compared so far, most promising first.
  DescriptorMatch match(const ShapeDescriptor& stored,
                        const std::array<double, kFrameFlipCount>& flip_bounds) const;
  // The same again, given the stored descriptor's core cell count per level (its summary's,
  // once summarizes() has checked them): each word then costs two bit counts instead of four.
  DescriptorMatch match(const ShapeDescriptor& stored,
                        const std::array<double, kFrameFlipCount>& flip_bounds,
                        const std::array<std::uint32_t, kDescriptorDepth>& stored_core_count) const;

 private:
  std::array<std::vector<DescriptorLevel>, kFrameFlipCount> flipped_;
  std::array<std::uint32_t, kDescriptorDepth> core_count_{};  // the query's, per level
  glm::dvec3 box_size_{1.0};
};

// A compact binary form for storage (box and every level's bits, little-endian). decode
// throws a3d::Error (bad input) naming what is wrong with a damaged or foreign blob.
std::vector<std::uint8_t> encode_descriptor(const ShapeDescriptor& descriptor);
ShapeDescriptor decode_descriptor(const std::vector<std::uint8_t>& bytes);

}  // namespace a3d
