// Shape descriptors made up for the tests and benchmarks of the library's pruned ranking
// (skeleton/descriptor_bound.h): a descriptor with its cells moved, and one of random cells.
// Both keep what compute_shape_descriptor guarantees (reach holds core, every coarser level
// OR-ed up from the finest), so they are descriptors some surface could have.
#pragma once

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

}  // namespace a3d::test
