// A few kB per stored model that bound how similar it can be to a query, so a library of
// thousands ranks without reading every 9.4 kB descriptor (dissertation section 7's
// similarity, shape_descriptor.h).
//
// A DescriptorSummary keeps, of a ShapeDescriptor: the box's size (the proportion term P is
// then exact), the popcount of `core` and `reach` at every level, and the levels' bits in
// tiers. The first tier keeps levels 1 to kFirstTierLevels (2, 4 and 8 cells a side: 244
// bytes); the whole summary keeps every level, 1 to 4 as words and the finest (32 cells a
// side) packed: one byte of core and one of reach children under each reach cell of level 4,
// so about 1.3 kB plus twice level 4's reach count (some 3 kB in all, a third of the
// descriptor's 9.4, whose finest level is mostly empty words). Keeping level 4 brings the bound
// from about 0.25 above the similarity of two different models to about 0.08, which is what
// lets a model unlike any stored one be ranked from a few whole summaries; keeping the finest
// level makes the bound the similarity itself, which is what ranks a body held in many near
// copies (a crowd's variants, every one at about 0.98) without fetching each copy's entry.
//
// DescriptorBound gives, from a summary alone, a number never below descriptor_similarity
// between the query and the model the summary came from. S = (1 - D) P, best over the four
// flips; per flip:
//   - P is computed as the similarity computes it;
//   - the levels compared exactly (1 to `through`) count their missed core cells from their
//     bits, as the similarity does;
//   - on a finer level l, the total (both models' core popcounts) is exact and the missed
//     count has a lower bound from what the coarse cells allow. Every fine cell lies in one
//     coarse cell, and a coarse cell is set where one of its fine cells is (the levels are
//     OR-ed up). So the query's core cells under a coarse cell the model does not reach are all
//     missed; under the cells the model reaches, the model has |reach_l| fine reach cells to
//     cover them with, at least one spent in each such coarse cell, the ones under cells the
//     query has no core in wasted. Likewise the model's core cells: at least one under each of
//     its coarse core cells, each missed where the query's reach has no cell there, and what
//     the query's fine reach under the model's coarse core cells cannot hold is missed too.
//     Each count is the least that the summary allows on its own.
// A lower bound on each level's missed share is a lower bound on D, so an upper bound on S.
// The query's fine counts per coarse cell are kept as bit planes, so one summary costs a few
// hundred popcounts per flip. The bound from fewer exact levels is cheaper and looser: a
// ranking bounds every model from kFirstBoundLevels first and tightens only those that come
// to the top, a level at a time.
#pragma once

#include "engine/error.h"
#include "skeleton/shape_descriptor.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace a3d {

// Levels 1 to 4 (8 to 4096 cells) are kept as words, and a bound compares any of them exactly
// with the finer ones bounded from their popcounts.
constexpr int kSummaryBitLevels = 4;
// A whole summary keeps every level, the finest packed under level 4's reach cells: its bound
// through kWholeSummaryLevels is the similarity (to kBoundRoundingMargin).
constexpr int kWholeSummaryLevels = kDescriptorDepth;
// A first-tier summary keeps levels 1 to 3 only (244 bytes instead of some 3 kB): what a store
// reads of every model, the whole summary read only for the models whose first bound comes
// to the top. The first bound needs no more.
constexpr int kFirstTierLevels = 3;
// 3 added the finest level to the whole summary (version 2 kept levels 1 to 4).
constexpr int kDescriptorSummaryVersion = 3;
// The bound every stored model gets first (levels 1 to 3 exactly, a third of the cost of the
// tightest); a ranking tightens it for the models that come to the top.
constexpr int kFirstBoundLevels = 3;
// What the bound adds for rounding: the similarity and the bound sum the same shares in
// another order.
constexpr double kBoundRoundingMargin = 1e-12;

struct DescriptorSummary {
  glm::dvec3 box_size{1.0};
  std::array<std::uint32_t, kDescriptorDepth> core_count{};   // per level, coarsest first
  std::array<std::uint32_t, kDescriptorDepth> reach_count{};  // core_count <= reach_count
  // The descriptor's levels 1 to kWholeSummaryLevels in a whole summary, or to
  // kFirstTierLevels in a first-tier one (kSummaryBitLevels is a summary too, what version 2
  // stored whole).
  std::vector<DescriptorLevel> coarse;
};

bool operator==(const DescriptorSummary& a, const DescriptorSummary& b);

// Throws a3d::Error (bad input) for a descriptor without kDescriptorDepth levels of the right
// size.
DescriptorSummary summarize_descriptor(const ShapeDescriptor& descriptor);

// Whether `summary` is summarize_descriptor(descriptor), or its first tier (or levels 1 to 4),
// without making one.
bool summarizes(const DescriptorSummary& summary, const ShapeDescriptor& descriptor);

// The summary with its coarse levels cut to kFirstTierLevels.
DescriptorSummary first_tier_summary(const DescriptorSummary& summary);

class DescriptorSummaryError : public Error {
 public:
  explicit DescriptorSummaryError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// Little-endian: "A3DS", version, octree depth, bit levels (kFirstTierLevels,
// kSummaryBitLevels or kWholeSummaryLevels), the box, the popcounts, the words of levels 1 to
// 4 (as many as kept), the finest level as two bytes under each reach cell of level 4 in cell
// order (core then reach children, bit (dz * 2 + dy) * 2 + dx), and an FNV-1a checksum of all
// before it (64-bit words at a time). decode throws
// DescriptorSummaryError naming what is wrong (not a summary, another version or depth, cut
// short, trailing bytes, a damaged checksum, counts or bits that no descriptor can have).
// Decoding is a copy of the words and a check of the checksum, the counts and how the levels
// OR up, visiting only the set bits: a few microseconds, as a library's first match decodes
// every stored model's.
std::vector<std::uint8_t> encode_descriptor_summary(const DescriptorSummary& summary);
DescriptorSummary decode_descriptor_summary(const std::vector<std::uint8_t>& bytes);
// That checksum (docs/formats.md): FNV-1a (64-bit) over little-endian 64-bit words, the tail
// byte by byte, its two halves XOR-ed; a word per multiply, so checking 10k summaries costs
// little next to reading them.
std::uint32_t descriptor_summary_checksum(const std::uint8_t* data, std::size_t size);

// The bound against many summaries: the query's flips and counts are made once.
class DescriptorBound {
 public:
  explicit DescriptorBound(const ShapeDescriptor& query);
  // Never below descriptor_similarity(query, d).similarity for the descriptor d that
  // `summary` summarizes; 1 + kBoundRoundingMargin at most. Levels 1 to `through` (1 to
  // kWholeSummaryLevels, at most the summary's levels) are compared exactly, the finer ones
  // bounded under the cells of level `through`: the deeper, the tighter and the dearer; through
  // every level, the similarity itself plus kBoundRoundingMargin at most. A result
  // below `cut` may be looser than it could be: counting stops once it is sure to fall below.
  double upper_bound(const DescriptorSummary& summary, int through = kSummaryBitLevels,
                     double cut = -1.0) const;
  // The same per sign flip (upper_bound is their largest), for DescriptorMatcher::match to
  // skip the flips that cannot win. A flip below the cut or below another flip may be looser.
  std::array<double, kFrameFlipCount> flip_bounds(const DescriptorSummary& summary,
                                                  int through = kSummaryBitLevels,
                                                  double cut = -1.0) const;

 private:
  // Per level `fine` finer than `through`: the query's core or reach counts under each cell
  // of level `through`, as bit planes (plane k holds bit k of every cell's count).
  struct Planes {
    std::vector<std::uint64_t> bits;  // plane k at [k * words, (k + 1) * words)
    std::size_t words = 0;
    int planes = 0;
  };
  struct Flipped {
    std::vector<DescriptorLevel> levels;
    // [through - 1][fine level]
    std::array<std::array<Planes, kDescriptorDepth>, kSummaryBitLevels> core, reach;
  };
  std::array<Flipped, kFrameFlipCount> flipped_;
  std::array<std::uint32_t, kDescriptorDepth> core_count_{};
  glm::dvec3 box_size_{1.0};
};

// One query against one summary.
double descriptor_similarity_bound(const ShapeDescriptor& query, const DescriptorSummary& summary);

}  // namespace a3d
