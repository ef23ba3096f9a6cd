#include "skeleton/descriptor_bound.h"

#include "engine/error.h"

#include "skeleton/bit_count.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace a3d {
namespace {

constexpr char kMagic[4] = {'A', '3', 'D', 'S'};

int cells_at(std::size_t level) {  // level 0 is the descriptor's level 1
  return 2 << level;
}

std::size_t cell_count(std::size_t level) {
  const std::size_t n = std::size_t(cells_at(level));
  return n * n * n;
}

std::size_t words_at(std::size_t level) {
  return (cell_count(level) + 63) / 64;
}

std::uint32_t popcount(const std::vector<std::uint64_t>& bits) {
  std::uint32_t n = 0;
  for (std::uint64_t w : bits) n += std::uint32_t(bit_count(w));
  return n;
}

// Calls visit(cell) for every set bit, in cell order.
template <typename Visit>
void for_each_set(const std::vector<std::uint64_t>& bits, Visit&& visit) {
  for (std::size_t w = 0; w < bits.size(); ++w)
    for (std::uint64_t word = bits[w]; word; word &= word - 1)
      visit(w * 64 + std::size_t(std::countr_zero(word)));
}

// Level `fine` as counts under each cell of level `coarse`, split into bit planes.
template <typename PlanesT>
PlanesT count_planes(const std::vector<std::uint64_t>& fine_bits, std::size_t fine,
                     std::size_t coarse) {
  const int n = cells_at(fine), shift = int(fine - coarse), m = cells_at(coarse);
  std::vector<std::uint32_t> counts(cell_count(coarse), 0);
  // Only the set cells: most of a fine level is empty, and every query makes these planes.
  for_each_set(fine_bits, [&](std::size_t i) {
    const std::size_t x = i % std::size_t(n), y = i / std::size_t(n) % std::size_t(n),
                      z = i / (std::size_t(n) * std::size_t(n));
    ++counts[((z >> shift) * std::size_t(m) + (y >> shift)) * std::size_t(m) + (x >> shift)];
  });
  PlanesT out;
  // A coarse cell holds 8^shift fine ones.
  out.planes = std::bit_width(std::uint32_t(1) << (3 * shift));
  out.words = words_at(coarse);
  out.bits.assign(std::size_t(out.planes) * out.words, 0);
  for (std::size_t c = 0; c < counts.size(); ++c)
    for (int k = 0; k < out.planes; ++k)
      if ((counts[c] >> k) & 1)
        out.bits[std::size_t(k) * out.words + (c >> 6)] |= std::uint64_t(1) << (c & 63);
  return out;
}

// The sum of the counts of the cells set in `mask`, or of those not set.
template <bool kOutside, typename PlanesT>
std::uint64_t masked_sum(const PlanesT& p, const std::uint64_t* mask) {
  std::uint64_t sum = 0;
  for (int k = 0; k < p.planes; ++k) {
    const std::uint64_t* plane = p.bits.data() + std::size_t(k) * p.words;
    std::uint64_t n = 0;
    for (std::size_t w = 0; w < p.words; ++w)
      n += std::uint64_t(bit_count(plane[w] & (kOutside ? ~mask[w] : mask[w])));
    sum += n << k;
  }
  return sum;
}

std::uint64_t count_and_not(const std::vector<std::uint64_t>& a,
                            const std::vector<std::uint64_t>& b) {
  std::uint64_t n = 0;
  for (std::size_t w = 0; w < a.size(); ++w) n += std::uint64_t(bit_count(a[w] & ~b[w]));
  return n;
}

std::uint64_t count_and_not(const std::uint64_t* a, const std::uint64_t* b, std::size_t words) {
  std::uint64_t n = 0;
  for (std::size_t w = 0; w < words; ++w) n += std::uint64_t(bit_count(a[w] & ~b[w]));
  return n;
}

// max(0, a - b) without wrapping.
std::uint64_t less(std::uint64_t a, std::uint64_t b) {
  return a > b ? a - b : 0;
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

std::uint64_t get(const std::vector<std::uint8_t>& bytes, std::size_t& at, int size) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= std::uint64_t(bytes[at + std::size_t(i)]) << (8 * i);
  at += std::size_t(size);
  return v;
}

// The words of levels 1 to min(levels, kSummaryBitLevels), and with the finest level two bytes
// under each of level 4's `finest_parents` reach cells.
std::size_t encoded_size(std::size_t levels, std::size_t finest_parents) {
  std::size_t words = 0;
  for (std::size_t l = 0; l < std::min(levels, std::size_t(kSummaryBitLevels)); ++l)
    words += 2 * words_at(l);
  const std::size_t packed = levels > std::size_t(kSummaryBitLevels) ? 2 * finest_parents : 0;
  return 4 + 3 * 4 + 3 * 8 + std::size_t(kDescriptorDepth) * 2 * 4 + words * 8 + packed + 4;
}

bool summary_levels_allowed(std::size_t levels) {
  return levels == std::size_t(kFirstTierLevels) || levels == std::size_t(kSummaryBitLevels) ||
         levels == std::size_t(kWholeSummaryLevels);
}

std::string allowed_levels_text() {
  return std::to_string(kFirstTierLevels) + ", " + std::to_string(kSummaryBitLevels) + " or " +
         std::to_string(kWholeSummaryLevels);
}

// The eight cells of level index `fine` under cell `parent` of the level above, as a byte (bit
// (dz * 2 + dy) * 2 + dx): the finest level is stored this way, as most of its words are empty.
// Sides are powers of two (the level above has 2^fine cells a side), so shifts find the cell.
std::size_t first_child(std::size_t fine, std::size_t parent) {
  const std::size_t side = std::size_t(1) << fine, mask = side - 1;
  const std::size_t x = parent & mask, y = (parent >> fine) & mask, z = parent >> (2 * fine);
  return ((2 * z) * (2 * side) + 2 * y) * (2 * side) + 2 * x;
}

std::uint8_t children_of(const std::vector<std::uint64_t>& bits, std::size_t fine,
                         std::size_t parent) {
  const std::size_t n = std::size_t(cells_at(fine)), base = first_child(fine, parent);
  std::uint8_t out = 0;
  for (std::size_t pair = 0; pair < 4; ++pair) {
    const std::size_t i = base + (pair >> 1) * n * n + (pair & 1) * n;
    out = std::uint8_t(out | (((bits[i >> 6] >> (i & 63)) & 3u) << (2 * pair)));
  }
  return out;
}

// A children byte's pairs (dz, dy) = (0, 0) and (0, 1) as the low bits of two 32-bit lanes,
// and (1, 0) and (1, 1) likewise: shifted by 2x and OR-ed, a row's cells build four rows of the
// finer level in two words.
constexpr std::array<std::array<std::uint64_t, 256>, 2> kPairLanes = [] {
  std::array<std::array<std::uint64_t, 256>, 2> out{};
  for (std::uint64_t b = 0; b < 256; ++b)
    for (std::size_t half = 0; half < 2; ++half)
      out[half][b] = ((b >> (4 * half)) & 3u) | (((b >> (4 * half + 2)) & 3u) << 32);
  return out;
}();

[[noreturn]] void fail(const std::string& what) {
  throw DescriptorSummaryError("the descriptor summary " + what);
}

// What every descriptor's levels satisfy, checked on a decoded summary: the box and the counts
// first, then the levels' bits from level index `from` on: decoding checks levels 1 to 4 before it
// unpacks the finest under level 4's reach cells.
void check_counts(const DescriptorSummary& s) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(s.box_size[i]) || !(s.box_size[i] > 0.0))
      fail("has a box side that is not a positive number");
  for (std::size_t l = 0; l < std::size_t(kDescriptorDepth); ++l) {
    // The message is made only on failure: every stored summary is checked on every first read.
    const auto at = [l] { return " at level " + std::to_string(l + 1); };
    if (s.reach_count[l] > cell_count(l)) fail("counts more cells than there are" + at());
    if (s.core_count[l] > s.reach_count[l]) fail("counts more core cells than reach cells" + at());
    if (l > 0 && (s.core_count[l] < s.core_count[l - 1] ||
                  s.core_count[l] > 8 * std::uint64_t(s.core_count[l - 1]) ||
                  s.reach_count[l] < s.reach_count[l - 1] ||
                  s.reach_count[l] > 8 * std::uint64_t(s.reach_count[l - 1])))
      fail("has counts that do not follow from the level above" + at());
  }
}

void check_levels(const DescriptorSummary& s, std::size_t from) {
  for (std::size_t l = from; l < s.coarse.size(); ++l) {
    const auto at = [l] { return " at level " + std::to_string(l + 1); };
    const DescriptorLevel& level = s.coarse[l];
    const std::size_t used = cell_count(l) % 64;
    if (used && ((level.core.back() | level.reach.back()) >> used) != 0)
      fail("has bits beyond the last cell" + at());
    if (count_and_not(level.core, level.reach) != 0)
      fail("has core cells outside its reach" + at());
    if (popcount(level.core) != s.core_count[l] || popcount(level.reach) != s.reach_count[l])
      fail("has bits that disagree with its counts" + at());
    if (l == 0) continue;
    // Each coarse cell is set exactly where one of its eight children is. A row of n cells
    // (n <= 32) sits whole in one word, so the four rows under a coarse row are OR-ed as words
    // and their x pairs folded: decoding every stored summary is what a first match waits for.
    const DescriptorLevel& parent = s.coarse[l - 1];
    std::vector<std::uint64_t> core(parent.core.size(), 0), reach(parent.reach.size(), 0);
    const std::size_t n = std::size_t(cells_at(l)), m = std::size_t(cells_at(l - 1));
    const std::uint64_t row_mask = (std::uint64_t(1) << n) - 1;
    const auto row = [&](const std::vector<std::uint64_t>& bits, std::size_t z, std::size_t y) {
      const std::size_t first = (z * n + y) * n;
      return (bits[first >> 6] >> (first & 63)) & row_mask;
    };
    const auto or_up = [&](const std::vector<std::uint64_t>& fine, std::vector<std::uint64_t>& up) {
      for (std::size_t z = 0; z < m; ++z)
        for (std::size_t y = 0; y < m; ++y) {
          std::uint64_t r = row(fine, 2 * z, 2 * y) | row(fine, 2 * z, 2 * y + 1) |
                            row(fine, 2 * z + 1, 2 * y) | row(fine, 2 * z + 1, 2 * y + 1);
          // x pairs to one bit each, then the even bits packed together.
          r = (r | (r >> 1)) & 0x55555555u;
          r = (r | (r >> 1)) & 0x33333333u;
          r = (r | (r >> 2)) & 0x0f0f0f0fu;
          r = (r | (r >> 4)) & 0x00ff00ffu;
          r = (r | (r >> 8)) & 0x0000ffffu;
          const std::size_t first = (z * m + y) * m;
          up[first >> 6] |= r << (first & 63);
        }
    };
    or_up(level.core, core);
    or_up(level.reach, reach);
    if (core != parent.core || reach != parent.reach)
      fail("has bits that do not OR up to the level above" + at());
  }
}

// Little-endian words, as the encoding writes them.
void get_words(const std::vector<std::uint8_t>& bytes, std::size_t& at, std::size_t count,
               std::vector<std::uint64_t>& out) {
  out.resize(count);
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out.data(), bytes.data() + at, count * 8);
    at += count * 8;
  } else {
    for (std::uint64_t& w : out) w = get(bytes, at, 8);
  }
}

}  // namespace

std::uint32_t descriptor_summary_checksum(const std::uint8_t* data, std::size_t size) {
  std::uint64_t hash = 14695981039346656037ull;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t word = 0;
    for (int k = 0; k < 8; ++k) word |= std::uint64_t(data[i + std::size_t(k)]) << (8 * k);
    hash = (hash ^ word) * 1099511628211ull;
  }
  for (; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ull;
  return std::uint32_t(hash ^ (hash >> 32));
}

bool operator==(const DescriptorSummary& a, const DescriptorSummary& b) {
  if (a.box_size != b.box_size || a.core_count != b.core_count || a.reach_count != b.reach_count ||
      a.coarse.size() != b.coarse.size())
    return false;
  for (std::size_t l = 0; l < a.coarse.size(); ++l)
    if (a.coarse[l].cells != b.coarse[l].cells || a.coarse[l].core != b.coarse[l].core ||
        a.coarse[l].reach != b.coarse[l].reach)
      return false;
  return true;
}

DescriptorSummary summarize_descriptor(const ShapeDescriptor& d) {
  if (d.levels.size() != std::size_t(kDescriptorDepth))
    throw Error(ErrorKind::kBadInput, "the shape descriptor has " +
                                          std::to_string(d.levels.size()) + " levels, not " +
                                          std::to_string(kDescriptorDepth));
  DescriptorSummary s;
  s.box_size = d.box_size;
  for (std::size_t l = 0; l < d.levels.size(); ++l) {
    const DescriptorLevel& level = d.levels[l];
    if (level.cells != cells_at(l) || level.core.size() != words_at(l) ||
        level.reach.size() != words_at(l))
      throw Error(ErrorKind::kBadInput,
                  "the shape descriptor's level " + std::to_string(l + 1) + " has the wrong size");
    s.core_count[l] = popcount(level.core);
    s.reach_count[l] = popcount(level.reach);
    s.coarse.push_back(level);
  }
  return s;
}

bool summarizes(const DescriptorSummary& s, const ShapeDescriptor& d) {
  if (d.levels.size() != std::size_t(kDescriptorDepth) || s.box_size != d.box_size ||
      !summary_levels_allowed(s.coarse.size()))
    return false;
  for (std::size_t l = 0; l < d.levels.size(); ++l) {
    const DescriptorLevel& level = d.levels[l];
    if (popcount(level.core) != s.core_count[l] || popcount(level.reach) != s.reach_count[l])
      return false;
    if (l < s.coarse.size() && (level.cells != s.coarse[l].cells ||
                                level.core != s.coarse[l].core || level.reach != s.coarse[l].reach))
      return false;
  }
  return true;
}

DescriptorSummary first_tier_summary(const DescriptorSummary& summary) {
  DescriptorSummary out = summary;
  if (out.coarse.size() > std::size_t(kFirstTierLevels)) out.coarse.resize(kFirstTierLevels);
  return out;
}

std::vector<std::uint8_t> encode_descriptor_summary(const DescriptorSummary& s) {
  if (!summary_levels_allowed(s.coarse.size()))
    throw Error(ErrorKind::kBadInput, "the descriptor summary has " +
                                          std::to_string(s.coarse.size()) +
                                          " levels of bits, not " + allowed_levels_text());
  for (std::size_t l = 0; l < s.coarse.size(); ++l)
    if (s.coarse[l].core.size() != words_at(l) || s.coarse[l].reach.size() != words_at(l))
      throw Error(ErrorKind::kBadInput, "the descriptor summary's level " + std::to_string(l + 1) +
                                            " has the wrong size");
  const std::size_t finest = kWholeSummaryLevels - 1, parents = finest - 1;
  const bool packed = s.coarse.size() == std::size_t(kWholeSummaryLevels);
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  out.reserve(encoded_size(s.coarse.size(), packed ? popcount(s.coarse[parents].reach) : 0));
  put_u32(out, kDescriptorSummaryVersion);
  put_u32(out, kDescriptorDepth);
  put_u32(out, std::uint32_t(s.coarse.size()));
  for (int i = 0; i < 3; ++i) put_u64(out, std::bit_cast<std::uint64_t>(s.box_size[i]));
  for (std::size_t l = 0; l < std::size_t(kDescriptorDepth); ++l) {
    put_u32(out, s.core_count[l]);
    put_u32(out, s.reach_count[l]);
  }
  for (std::size_t l = 0; l < std::min(s.coarse.size(), std::size_t(kSummaryBitLevels)); ++l) {
    for (std::uint64_t w : s.coarse[l].core) put_u64(out, w);
    for (std::uint64_t w : s.coarse[l].reach) put_u64(out, w);
  }
  // A finest cell outside level 4's reach cannot be set where the levels OR up, and decode
  // refuses a summary where they do not.
  if (packed)
    for_each_set(s.coarse[parents].reach, [&](std::size_t parent) {
      out.push_back(children_of(s.coarse[finest].core, finest, parent));
      out.push_back(children_of(s.coarse[finest].reach, finest, parent));
    });
  put_u32(out, descriptor_summary_checksum(out.data(), out.size()));
  return out;
}

DescriptorSummary decode_descriptor_summary(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kMagic, 4) != 0)
    throw DescriptorSummaryError("not an Animate3D descriptor summary");
  if (bytes.size() < 16) fail("is cut short");
  std::size_t at = 4;
  const std::uint64_t version = get(bytes, at, 4);
  if (version != std::uint64_t(kDescriptorSummaryVersion))
    fail("has version " + std::to_string(version) + " (this build reads version " +
         std::to_string(kDescriptorSummaryVersion) + ")");
  const std::uint64_t depth = get(bytes, at, 4), bit_levels = get(bytes, at, 4);
  if (depth != std::uint64_t(kDescriptorDepth))
    fail("is of an octree " + std::to_string(depth) + " levels deep, not " +
         std::to_string(kDescriptorDepth));
  if (!summary_levels_allowed(bit_levels))
    fail("keeps " + std::to_string(bit_levels) + " levels of bits, not " + allowed_levels_text());
  // How many finest cells' bytes follow is how many reach bits level 4 has, counted in its
  // words (at a fixed place) before the rest is read.
  const std::size_t parents = kWholeSummaryLevels - 2, finest = parents + 1;
  std::size_t parent_count = 0;
  if (bit_levels == std::size_t(kWholeSummaryLevels)) {
    const std::size_t fixed = encoded_size(kSummaryBitLevels, 0);
    if (bytes.size() < fixed) fail("is cut short");
    const std::size_t reach_end = fixed - 4, reach_start = reach_end - words_at(parents) * 8;
    std::vector<std::uint64_t> reach;
    std::size_t word_at = reach_start;
    get_words(bytes, word_at, words_at(parents), reach);
    parent_count = popcount(reach);
  }
  if (bytes.size() < encoded_size(bit_levels, parent_count)) fail("is cut short");
  if (bytes.size() > encoded_size(bit_levels, parent_count)) fail("has trailing bytes");
  std::size_t checked = bytes.size() - 4;
  if (get(bytes, checked, 4) != descriptor_summary_checksum(bytes.data(), bytes.size() - 4))
    fail("is damaged: its checksum does not match");

  DescriptorSummary s;
  for (int i = 0; i < 3; ++i) s.box_size[i] = std::bit_cast<double>(get(bytes, at, 8));
  for (std::size_t l = 0; l < std::size_t(kDescriptorDepth); ++l) {
    s.core_count[l] = std::uint32_t(get(bytes, at, 4));
    s.reach_count[l] = std::uint32_t(get(bytes, at, 4));
  }
  check_counts(s);
  s.coarse.reserve(bit_levels);
  for (std::size_t l = 0; l < std::min(bit_levels, std::size_t(kSummaryBitLevels)); ++l) {
    DescriptorLevel level;
    level.cells = cells_at(l);
    get_words(bytes, at, words_at(l), level.core);
    get_words(bytes, at, words_at(l), level.reach);
    s.coarse.push_back(std::move(level));
  }
  check_levels(s, 0);  // level 4's reach count, so the bytes under its cells are all there
  if (bit_levels == std::size_t(kWholeSummaryLevels)) {
    DescriptorLevel level;
    level.cells = cells_at(finest);
    level.core.assign(words_at(finest), 0);
    level.reach.assign(words_at(finest), 0);
    // What check_levels asks of a level, asked of the bytes as they are unpacked (a first
    // match decodes a thousand of these): core children within reach, the counts, and the
    // OR up to level 4, which holds where every reach cell of level 4 has a reach child and its
    // core cells, and only they, a core child.
    // A row of the level above (m cells) unpacks into four rows of 2m cells, built in
    // registers: pair (dz, dy) of a cell at x lands at bits 2x, 2x + 1 of row (2z + dz, 2y + dy).
    const DescriptorLevel& above = s.coarse[parents];
    const std::size_t m = std::size_t(cells_at(parents)), n = 2 * m;
    const std::uint64_t row_mask = (std::uint64_t(1) << m) - 1;
    bool outside = false, orphan = false;
    std::uint64_t core_count = 0, reach_count = 0;
    for (std::size_t z = 0; z < m; ++z)
      for (std::size_t y = 0; y < m; ++y) {
        const std::size_t first = (z * m + y) * m;
        std::uint64_t cells = (above.reach[first >> 6] >> (first & 63)) & row_mask;
        if (!cells) continue;
        const std::uint64_t cores = (above.core[first >> 6] >> (first & 63)) & row_mask;
        // Two 32-bit lanes a word: pairs 0 and 1 in one, 2 and 3 in the other.
        std::array<std::uint64_t, 2> core_rows{}, reach_rows{};
        for (; cells; cells &= cells - 1) {
          const int x = std::countr_zero(cells);
          const std::uint8_t core = bytes[at], reach = bytes[at + 1];
          at += 2;
          outside = outside || (core & ~reach) != 0;
          orphan = orphan || reach == 0 || (core != 0) != bool((cores >> x) & 1);
          core_count += std::uint64_t(bit_count(core));
          reach_count += std::uint64_t(bit_count(reach));
          core_rows[0] |= kPairLanes[0][core] << (2 * x);
          core_rows[1] |= kPairLanes[1][core] << (2 * x);
          reach_rows[0] |= kPairLanes[0][reach] << (2 * x);
          reach_rows[1] |= kPairLanes[1][reach] << (2 * x);
        }
        for (std::size_t pair = 0; pair < 4; ++pair) {
          const std::size_t row = ((2 * z + (pair >> 1)) * n + 2 * y + (pair & 1)) * n;
          const std::size_t lane = 32 * (pair & 1);
          level.core[row >> 6] |= ((core_rows[pair >> 1] >> lane) & 0xffffffffu) << (row & 63);
          level.reach[row >> 6] |= ((reach_rows[pair >> 1] >> lane) & 0xffffffffu) << (row & 63);
        }
      }
    const auto at_finest = " at level " + std::to_string(finest + 1);
    if (outside) fail("has core cells outside its reach" + at_finest);
    if (core_count != s.core_count[finest] || reach_count != s.reach_count[finest])
      fail("has bits that disagree with its counts" + at_finest);
    if (orphan) fail("has bits that do not OR up to the level above" + at_finest);
    s.coarse.push_back(std::move(level));
  }
  return s;
}

DescriptorBound::DescriptorBound(const ShapeDescriptor& query) : box_size_(query.box_size) {
  const DescriptorSummary counted = summarize_descriptor(query);  // throws on a malformed one
  core_count_ = counted.core_count;
  for (int f = 0; f < kFrameFlipCount; ++f) {
    Flipped& out = flipped_[std::size_t(f)];
    for (const DescriptorLevel& level : query.levels)
      out.levels.push_back(flip_descriptor_level(level, f));
    for (std::size_t through = 0; through < std::size_t(kSummaryBitLevels); ++through)
      for (std::size_t l = through + 1; l < out.levels.size(); ++l) {
        out.core[through][l] = count_planes<Planes>(out.levels[l].core, l, through);
        out.reach[through][l] = count_planes<Planes>(out.levels[l].reach, l, through);
      }
  }
}

double DescriptorBound::upper_bound(const DescriptorSummary& s, int through, double cut) const {
  const std::array<double, kFrameFlipCount> flips = flip_bounds(s, through, cut);
  return *std::max_element(flips.begin(), flips.end());
}

std::array<double, kFrameFlipCount> DescriptorBound::flip_bounds(const DescriptorSummary& s,
                                                                 int through, double cut) const {
  if (through < 1 || through > kWholeSummaryLevels)
    throw Error(ErrorKind::kInternal, "the bound compares levels 1 to " +
                                          std::to_string(kWholeSummaryLevels) + " exactly, not " +
                                          std::to_string(through));
  if (s.coarse.size() < std::size_t(through))
    throw Error(ErrorKind::kBadInput,
                "the descriptor summary keeps " + std::to_string(s.coarse.size()) +
                    " levels, too few to compare " + std::to_string(through) + " exactly");
  const std::size_t exact = std::size_t(through), last = exact - 1;
  const double proportion = box_proportion(box_size_, s.box_size);
  // The weights and the finer levels' totals are the same for every flip.
  double weights = 0.0;
  std::array<double, kDescriptorDepth> weight{};
  for (std::size_t l = 0; l < weight.size(); ++l) weights += weight[l] = double(1u << l);
  const DescriptorLevel& b = s.coarse[last];
  const std::size_t words = b.core.size();
  const auto bound_of = [&](double weighted) {
    return (1.0 - weighted / weights + kBoundRoundingMargin) * proportion;
  };
  std::array<double, kFrameFlipCount> out;
  out.fill(bound_of(0.0));
  if (out[0] < cut) return out;
  double best = 0.0;
  for (std::size_t f = 0; f < flipped_.size(); ++f) {
    const Flipped& q = flipped_[f];
    double weighted = 0.0;
    for (std::size_t l = 0; l < std::size_t(kDescriptorDepth); ++l) {
      // The missed shares only lower the bound: a flip below the cut, or below another flip,
      // cannot give the result, so its finer levels are not worth counting.
      if (l >= 2 && bound_of(weighted) < std::max(cut, best)) break;
      const std::uint64_t total = std::uint64_t(core_count_[l]) + s.core_count[l];
      if (total == 0) continue;
      std::uint64_t missed = 0;
      if (l < exact) {
        const DescriptorLevel& la = q.levels[l];
        const DescriptorLevel& lb = s.coarse[l];
        missed = count_and_not(la.core.data(), lb.reach.data(), la.core.size()) +
                 count_and_not(lb.core.data(), la.reach.data(), la.core.size());
      } else {
        const DescriptorLevel& a = q.levels[last];
        // The query's core: all missed under cells the model does not reach; under the others
        // the model's reach_count[l] fine cells cover at most what is left after one each in
        // the cells where the query has no core.
        const std::uint64_t outside = masked_sum<true>(q.core[last][l], b.reach.data());
        const std::uint64_t inside = core_count_[l] - outside;
        const std::uint64_t wasted = count_and_not(b.reach.data(), a.core.data(), words);
        missed = outside + less(inside, less(s.reach_count[l], wasted));
        // The model's core: at least one cell under each of its coarse core cells, all missed
        // where the query has no reach there; and what the query's reach under the others
        // cannot hold.
        const std::uint64_t alone = count_and_not(b.core.data(), a.reach.data(), words);
        const std::uint64_t room = masked_sum<false>(q.reach[last][l], b.core.data());
        missed += alone + less(less(s.core_count[l], alone), room);
      }
      weighted += weight[l] * (double(missed) / double(total));
    }
    out[f] = bound_of(weighted);
    best = std::max(best, out[f]);
  }
  return out;
}

double descriptor_similarity_bound(const ShapeDescriptor& query, const DescriptorSummary& summary) {
  return DescriptorBound(query).upper_bound(summary);
}

}  // namespace a3d
