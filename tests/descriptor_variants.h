// Shape descriptors made up for the tests and benchmarks of the library's pruned ranking
// (skeleton/descriptor_bound.h): a descriptor with its cells moved, and one of random cells.
// Both keep what compute_shape_descriptor guarantees (reach holds core, every coarser level
// OR-ed up from the finest), so they are descriptors some surface could have.
#pragma once

#include "engine/raw_mesh.h"
#include "skeleton/shape_descriptor.h"

#include <random>

namespace a3d::test {

// A copy whose finest cells moved: each core cell dropped or shifted by one cell with
// probability `rate`, reach cells kept with probability 1 - rate and grown where core moved;
// the box stretched by up to 10% per side.
ShapeDescriptor perturbed_descriptor(const ShapeDescriptor& d, double rate, std::mt19937& rng);

// A descriptor of random cells: a blob of core cells of random density and size, sparser
// around it, reach a little more; a random box.
ShapeDescriptor random_descriptor(std::mt19937& rng);

// The mesh randomly rotated, moved (up to 5 diagonals), scaled (0.1 to 10), stretched 2-5% on
// each axis and every vertex nudged by up to 0.1% of the diagonal: a variant the library should
// find close to the original (the benchmarks' libraries are made of these).
RawMesh moved_copy(const RawMesh& mesh, std::mt19937& rng);

}  // namespace a3d::test
