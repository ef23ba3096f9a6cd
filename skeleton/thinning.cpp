// Stage 3: distance-ordered homotopic thinning (after Pudney 1998) to a curve skeleton.
//
// Border voxels are taken in increasing squared distance (a bucket queue, one bucket per
// value); a voxel goes if it is simple for (26, 6) topology and is not a curve end point that
// deserves keeping. The end point test comes first. Topology is exact because every removal
// is re-checked against the current neighbourhood.
//
// Spurs. Removing voxels of equal distance one after another in a fixed order erodes
// plateaus (thin plates such as the elephant's ears, the flat middles of limbs) from one
// side; the points left behind are end points for a moment, get protected, and grow into
// brooms; voxel-sized bumps of the surface add short spurs everywhere. End points on
// elephant.off at resolution 128 / 192 / 256 (tests/bench/bench_voxel_stages.cpp):
//   one at a time, every end point kept (Pudney's plain rule)   33 / 63 / 100
//   directional passes, every end point kept                    28 / 56 / 92
//   directional passes, only centres of maximal balls kept      28 / 56 / 92 (no change)
//   one at a time, persistent end points                        10 / 15 / 22
//   directional passes, persistent end points (the default)     12 / 18 / 22
// (The elephant has four legs, a tail, a trunk and two ears; the rest are spurs, most of
// them in the ears, which are plates and have no curve skeleton.) Keeping only end points
// that centre a maximal ball changes nothing: distance-ordered thinning only ever leaves
// such voxels as tips. What the default does:
// 1. Directional passes: a distance level is thinned in passes of six sub-passes (+x, -x,
//    +y, -y, +z, -z). A sub-pass considers the pass's voxels whose neighbour in that
//    direction was background when the pass began, decides from the neighbourhoods as they
//    are when the sub-pass starts which of them are deletable, then removes those that are
//    still simple and have not become end points. Like parallel thinning, a plateau loses one layer
//    per sub-pass from all sides at once and shrinks to its middle: the skeleton of a flat bar runs
//    along its centre line (one at a time, it runs along an edge, 8-15 voxels off). End
//    points are detected only at the start of a sub-pass: one created during it waits for
//    the next pass. Persistence alone cuts the spurs as well; the passes are for centring,
//    and cost about 1.5x the time.
// 2. Persistent end points: a tip is not kept when it appears. It is removed like any simple
//    point and hands its branch's account (length eroded so far, radius where the branch's
//    first tip was) to the new tip; a branch is kept once it has been eroded by
//    spur_radius_factor * that radius + spur_length_fraction * the grid's longest side, and
//    then gets its eroded tips back, so kept branches keep their full length. Branches
//    shorter than that vanish, whatever the resolution. Where a limb's curve forms from its
//    end inwards, level by level, the tip runs into the part that is not a curve yet and is
//    removed as an ordinary simple point; the account then goes on to its deepest neighbour
//    (the way the tip will retreat), so the limb keeps its history.
#include "engine/error.h"
#include "skeleton/parallel.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace a3d {
namespace {

// ---- The 3x3x3 neighbourhood as a 27-bit mask: bit (dz+1)*9 + (dy+1)*3 + (dx+1). ----

constexpr std::uint32_t kFull = (1u << 27) - 1;
constexpr std::uint32_t kCentre = 1u << 13;

constexpr std::uint32_t mask_where(bool (*keep)(int dx, int dy, int dz)) {
  std::uint32_t m = 0;
  for (int i = 0; i < 27; ++i)
    if (keep(i % 3 - 1, i / 3 % 3 - 1, i / 9 - 1)) m |= 1u << i;
  return m;
}
constexpr std::uint32_t kXLow = mask_where([](int dx, int, int) { return dx == -1; });
constexpr std::uint32_t kXHigh = mask_where([](int dx, int, int) { return dx == 1; });
constexpr std::uint32_t kYLow = mask_where([](int, int dy, int) { return dy == -1; });
constexpr std::uint32_t kYHigh = mask_where([](int, int dy, int) { return dy == 1; });
// Offsets are -1, 0 or 1, so a square is an absolute value (std::abs is not constexpr in
// C++20; GCC accepts it as an extension, clang does not).
constexpr std::uint32_t kFaces =
    mask_where([](int dx, int dy, int dz) { return dx * dx + dy * dy + dz * dz == 1; });
constexpr std::uint32_t kN18 = mask_where([](int dx, int dy, int dz) {
  const int l1 = dx * dx + dy * dy + dz * dz;
  return l1 == 1 || l1 == 2;
});

// Grows a set by one step of 26-adjacency (a separable 3x3x3 box), clipped to the cube.
// (Each step is clipped: a bit shifted past bit 26 would come back down with the next one.)
constexpr std::uint32_t dilate26(std::uint32_t m) {
  m |= ((m << 1) & ~kXLow & kFull) | ((m >> 1) & ~kXHigh);
  m |= ((m << 3) & ~kYLow & kFull) | ((m >> 3) & ~kYHigh);
  return (m | (m << 9) | (m >> 9)) & kFull;
}

// Grows a set by one step of 6-adjacency, clipped to the cube.
constexpr std::uint32_t dilate6(std::uint32_t m) {
  return (m | ((m << 1) & ~kXLow) | ((m >> 1) & ~kXHigh) | ((m << 3) & ~kYLow) |
          ((m >> 3) & ~kYHigh) | (m << 9) | (m >> 9)) &
         kFull;
}

// Whether the connected part of `within` that contains `seed` (one bit of it) covers all of
// `targets`. The flood stops as soon as it has reached them, often steps before it would
// stop growing.
template <std::uint32_t (*Dilate)(std::uint32_t)>
constexpr bool reaches_all(std::uint32_t seed, std::uint32_t within, std::uint32_t targets) {
  for (;;) {
    if ((targets & ~seed) == 0) return true;
    const std::uint32_t grown = Dilate(seed) & within;
    if (grown == seed) return false;
    seed = grown;
  }
}

constexpr bool is_end_point(std::uint32_t neighbourhood) {
  const std::uint32_t others = neighbourhood & ~kCentre;
  return others != 0 && (others & (others - 1)) == 0;
}

// Simple for (26, 6): the object voxels of the 26-neighbourhood form exactly one
// 26-component, and the background voxels of the 18-neighbourhood that are 6-adjacent to the
// centre lie in exactly one 6-component of the 18-neighbourhood's background.
// (The cheap tests come first; a single background face, the common case on a flat surface,
// is reached before any flooding.)
constexpr bool is_simple(std::uint32_t neighbourhood) {
  const std::uint32_t object = neighbourhood & kFull & ~kCentre;
  if (object == 0) return false;
  const std::uint32_t background = ~neighbourhood & kN18;
  const std::uint32_t faces = background & kFaces;
  if (faces == 0) return false;
  if (!reaches_all<dilate26>(object & (~object + 1), object, object)) return false;
  return reaches_all<dilate6>(faces & (~faces + 1), background, faces);
}

static_assert(!is_simple(kCentre));                        // isolated point
static_assert(is_simple(kCentre | 1u << 14));              // end of a segment
static_assert(!is_simple(kCentre | 1u << 12 | 1u << 14));  // middle of a segment
static_assert(is_simple(mask_where([](int, int, int dz) { return dz <= 0; })));   // flat face
static_assert(!is_simple(kFull));                                                 // interior
static_assert(!is_simple(mask_where([](int, int, int dz) { return dz == 0; })));  // in a sheet
static_assert(!is_simple(kCentre | 1u << 16 | 1u << 18 | 1u << 19 | 1u << 24 | 1u << 26));

// The same neighbourhoods come up again and again (a flat face, a limb's side at each step),
// so the answer is remembered in a direct-mapped table of 64 KiB, one per thread: the floods
// above were about a fifth of the thinning's time. An entry holds the neighbourhood (27 bits,
// the centre always set, so never 0: 0 marks an empty entry) and the answer in bit 31.
bool is_simple_remembered(std::uint32_t neighbourhood) {
  constexpr int kBits = 14;
  thread_local std::array<std::uint32_t, std::size_t(1) << kBits> table{};
  const std::uint32_t key = neighbourhood & kFull;
  std::uint32_t& entry = table[(key * 0x9E3779B1u) >> (32 - kBits)];
  if ((entry & kFull) == key) return entry >> 31;
  const bool simple = is_simple(key);
  entry = key | std::uint32_t(simple) << 31;
  return simple;
}

// ---- Per-voxel state ----
//
// Thinning is memory-bound: every removal reads and writes around 26 neighbours. So the
// per-voxel state the inner loops touch is kept in bitmaps, 1/32 of a word per voxel, where
// a whole neighbourhood costs nine reads from cache: whether a voxel is still object, whether
// it is border (has a background face neighbour), whether it is protected (a kept end
// point), whether it holds a branch account, and whether it is idle (object, border, neither
// queued nor protected: the neighbours a removal must queue). The squared distance, read
// only when a pass takes a voxel (in ascending order), when an end point is judged and for
// the output, is 16 bits per voxel beside them. (The first version, one 32-bit word per
// voxel holding distance and flags, took about 1.4x as long on armadillo.off at 256: most
// neighbour visits missed the cache.)

class Bitmap {
 public:
  void assign(std::size_t bits) { words_.assign(bits / 64 + 2, 0); }
  bool test(std::size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1u; }
  void set(std::size_t i) { words_[i >> 6] |= std::uint64_t(1) << (i & 63); }
  void clear(std::size_t i) { words_[i >> 6] &= ~(std::uint64_t(1) << (i & 63)); }
  std::uint64_t& word(std::size_t w) { return words_[w]; }
  std::uint64_t word(std::size_t w) const { return words_[w]; }
  // Bits i - 1, i, i + 1 as the low three bits (i >= 1).
  // On a little-endian machine bit k of the words is bit k % 8 of byte k / 8, so the three
  // bits lie in the two bytes from (i - 1) / 8: one unaligned 16-bit read, no branch on
  // whether they straddle a word (the extra word at the end keeps the read inside).
  std::uint32_t three(std::size_t i) const {
    const std::size_t first = i - 1;
    if constexpr (std::endian::native == std::endian::little) {
      std::uint16_t pair;
      std::memcpy(&pair, reinterpret_cast<const unsigned char*>(words_.data()) + (first >> 3),
                  sizeof pair);
      return std::uint32_t(pair >> (first & 7)) & 7u;
    } else {
      const std::size_t word = first >> 6, shift = first & 63;
      std::uint64_t bits = words_[word] >> shift;
      if (shift > 61) bits |= words_[word + 1] << (64 - shift);
      return std::uint32_t(bits & 7u);
    }
  }

 private:
  std::vector<std::uint64_t> words_;
};

// The largest sum of three squares below d: the squared radius a discrete ball
// {x : |x - p|^2 < d} actually reaches (integers 4^a (8b + 7) are not sums of three squares).
std::uint32_t reach_of_ball(std::uint32_t d) {
  if (d == 0) return 0;
  for (std::uint32_t n = d - 1;; --n) {
    std::uint32_t m = n;
    while (m != 0 && m % 4 == 0) m /= 4;
    if (m % 8 != 7) return n;
  }
}

class Thinner {
  static constexpr std::uint32_t kNoLink = ~0u;
  // A removed tip of a branch still on trial, and the tip removed before it.
  struct Link {
    std::uint32_t voxel;
    std::uint32_t previous;
  };
  // What a voxel next to a retracting branch knows about that branch.
  struct Account {
    float eroded = 0.0f;           // voxels of the branch removed from its tip so far
    float first_radius = 0.0f;     // distance (voxels) at the branch's first tip
    std::uint32_t last = kNoLink;  // the most recently removed tip, in trail_
  };

 public:
  Thinner(const SolidVoxels& solid, const std::vector<std::uint32_t>& squared_distance,
          const Progress& progress, const ThinningOptions& options)
      : solid_(solid),
        progress_(progress),
        options_(options),
        team_(solid.inside_count >= kParallelFrom ? options.threads : 1),
        squared_distance_(&squared_distance) {
    if (squared_distance.size() != solid.grid.count())
      throw Error(ErrorKind::kInternal,
                  "thin_to_curve_skeleton: distance map does not fit the grid");
    // One voxel of background around the grid, so neighbourhoods never leave the array.
    padded_ = solid.grid.size + 2;
    const std::size_t count =
        std::size_t(padded_.x) * std::size_t(padded_.y) * std::size_t(padded_.z);
    if (count >= (std::size_t(1) << 32))
      throw Error(ErrorKind::kBadInput, "thin_to_curve_skeleton: voxel grid too large");
    row_ = padded_.x;
    slice_ = std::ptrdiff_t(padded_.x) * padded_.y;
    for (int i = 0; i < 27; ++i) {
      const int dx = i % 3 - 1, dy = i / 3 % 3 - 1, dz = i / 9 - 1;
      offset_[std::size_t(i)] = dz * slice_ + dy * row_ + dx;
      length_[std::size_t(i)] = std::sqrt(double(dx * dx + dy * dy + dz * dz));
    }
    for (int k = 0; k < 9; ++k) rows_[std::size_t(k)] = (k / 3 - 1) * slice_ + (k % 3 - 1) * row_;
    face_ = {1, -1, row_, -row_, slice_, -slice_};  // sub-pass directions +x, -x, +y, -y, +z, -z
    const int longest = std::max({solid.grid.size.x, solid.grid.size.y, solid.grid.size.z});
    spur_length_ = options.spur_length_fraction * longest;
    distance_.assign(count, 0);
    for (Bitmap* b : {&object_, &border_, &idle_, &protected_, &account_, &sort_marks_})
      b->assign(count);
    sort_words_.assign(count / 64 + 2);
    initialise(squared_distance);
  }

  CurveSkeleton run() {
    for (std::size_t level = 0; level < buckets_.size(); ++level) {
      if (buckets_[level].empty()) continue;
      progress_.step(total_ == 0 ? 1.0f : float(double(removed_) / double(total_)));
      std::vector<std::uint32_t> pending;
      pending.swap(buckets_[level]);
      if (options_.schedule == ThinningSchedule::one_at_a_time)
        thin_level_one_at_a_time(std::uint32_t(level), pending);
      else
        thin_level_in_directional_passes(std::uint32_t(level), pending);
      std::vector<std::uint32_t>().swap(buckets_[level]);
    }
    progress_.update(1.0f);
    return collect();
  }

 private:
  void initialise(const std::vector<std::uint32_t>& squared_distance) {
    const glm::ivec3 n = solid_.grid.size;
    const std::size_t nx = std::size_t(n.x), ny = std::size_t(n.y);
    const ChunkPlan plan = team_.plan(std::size_t(n.z), 1);
    std::vector<std::vector<std::uint32_t>> border(plan.chunks), shared_words(plan.chunks);
    std::vector<std::uint32_t> deepest(plan.chunks, 0);
    std::vector<std::size_t> inside(plan.chunks, 0);
    team_.run(plan, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
      // Bitmap words wholly inside this chunk's slab are its own; bits in the two words it
      // may share with a neighbouring slab are set afterwards, in order.
      const std::size_t own_from = (std::size_t(padded_index(0, 0, int(begin))) + 63) / 64;
      const std::size_t own_to = std::size_t(padded_index(0, 0, int(end))) / 64;
      auto set_object = [&](std::uint32_t w) {
        if (w / 64 >= own_from && w / 64 < own_to)
          object_.set(w);
        else
          shared_words[chunk].push_back(w);
      };
      for (std::size_t z = begin; z < end; ++z) {
        progress_.check();
        for (std::size_t y = 0; y < ny; ++y) {
          const std::size_t g0 = (z * ny + y) * nx;
          const std::uint8_t* row = solid_.inside.data() + g0;
          const std::uint32_t w0 = padded_index(0, int(y), int(z));
          for (std::size_t x = 0; x < nx; ++x)
            distance_[w0 + x] =
                std::uint16_t(std::min<std::uint32_t>(squared_distance[g0 + x], kFar));
          for (std::size_t x = 0; x < nx; ++x) {
            if (!row[x]) continue;
            const std::size_t g = g0 + x;
            // Border from the solid itself (read-only), so that chunks never read what
            // others write.
            const bool is_border = x == 0 || !row[x - 1] || x + 1 == nx || !row[x + 1] || y == 0 ||
                                   !solid_.inside[g - nx] || y + 1 == ny ||
                                   !solid_.inside[g + nx] || z == 0 ||
                                   !solid_.inside[g - nx * ny] || z + 1 == std::size_t(n.z) ||
                                   !solid_.inside[g + nx * ny];
            const std::uint32_t w = w0 + std::uint32_t(x);
            set_object(w);
            if (is_border) border[chunk].push_back(w);
            deepest[chunk] = std::max(deepest[chunk], squared_distance[g]);
            ++inside[chunk];
          }
        }
      }
    });
    const std::uint32_t max_level = *std::max_element(deepest.begin(), deepest.end());
    buckets_.resize(std::size_t(max_level) + 1);
    for (std::size_t c = 0; c < plan.chunks; ++c) {
      total_ += inside[c];
      for (std::uint32_t w : shared_words[c]) object_.set(w);
      for (std::uint32_t w : border[c]) {
        border_.set(w);
        buckets_[distance(w)].push_back(w);
      }
    }
  }

  std::uint32_t padded_index(int x, int y, int z) const {
    return std::uint32_t((std::size_t(z + 1) * std::size_t(padded_.y) + std::size_t(y + 1)) *
                             std::size_t(padded_.x) +
                         std::size_t(x + 1));
  }

  // Squared distances up to kFar - 1 (grids up to ~290 voxels a side) are held in 16 bits,
  // half the memory traffic; larger ones are looked up in the input.
  std::uint32_t distance(std::uint32_t v) const {
    const std::uint16_t d = distance_[v];
    if (d < kFar) return d;
    const std::size_t x = v % std::size_t(padded_.x) - 1, rest = v / std::size_t(padded_.x);
    const std::size_t y = rest % std::size_t(padded_.y) - 1, z = rest / std::size_t(padded_.y) - 1;
    return (*squared_distance_)[(z * std::size_t(solid_.grid.size.y) + y) *
                                    std::size_t(solid_.grid.size.x) +
                                x];
  }
  std::uint32_t at(std::uint32_t v, int i) const {
    return std::uint32_t(std::ptrdiff_t(v) + offset_[std::size_t(i)]);
  }

  // The 3x3x3 block of `bits` around v as a 27-bit mask (bit i is neighbour at(v, i)).
  std::uint32_t block(const Bitmap& bits, std::uint32_t v) const {
    std::uint32_t m = 0;
    for (int k = 0; k < 9; ++k)
      m |= bits.three(std::size_t(std::ptrdiff_t(v) + rows_[std::size_t(k)])) << (3 * k);
    return m;
  }

  std::uint32_t neighbourhood(std::uint32_t v) const { return block(object_, v) | kCentre; }

  // Whether v's maximal ball is not inside a neighbour's: its farthest lattice point plus the
  // step to the neighbour must reach past the neighbour's radius (a sufficient test for
  // inclusion of the discrete balls, exact in integers where the radii are whole).
  bool centres_maximal_ball(std::uint32_t v) const {
    const double reach = std::sqrt(double(reach_of_ball(distance(v))));
    for (int i = 0; i < 27; ++i) {
      if (i == 13) continue;
      const double d = std::sqrt(double(distance(at(v, i))));
      if (d > reach + length_[std::size_t(i)] + 1e-9) return false;
    }
    return true;
  }

  bool keeps_end_point(std::uint32_t v) const {
    switch (options_.end_points) {
      case EndPointRule::every_end_point:
        return true;
      case EndPointRule::medial_end_point:
        return centres_maximal_ball(v);
      case EndPointRule::persistent_end_point:
        break;
    }
    if (!account_.test(v)) return false;  // a new tip: nothing of its branch eroded yet
    const Account& a = accounts_.at(v);
    return a.eroded >= options_.spur_radius_factor * a.first_radius + spur_length_;
  }

  // Ascending, for locality and so that the order never depends on how a list was built.
  void sort_voxels(std::vector<std::uint32_t>& voxels) {
    if (std::is_sorted(voxels.begin(), voxels.end())) return;  // buckets filled in order
    if (sort_by_marks(voxels)) return;
    if (voxels.size() < kRadixSortFrom) {
      std::sort(voxels.begin(), voxels.end());
      return;
    }
    sort_scratch_.resize(voxels.size());
    std::uint32_t* from = voxels.data();
    std::uint32_t* to = sort_scratch_.data();
    // Only as many 11-bit digits as the largest index has (two for grids under 4M voxels).
    const int bits = std::bit_width(std::uint32_t(distance_.size()));
    const int passes = (bits + 10) / 11;
    for (int pass = 0, shift = 0; pass < passes; ++pass, shift += 11) {
      std::array<std::size_t, 2048> start{};
      for (std::size_t i = 0; i < voxels.size(); ++i) ++start[(from[i] >> shift) & 2047u];
      std::size_t sum = 0;
      for (auto& c : start) sum += std::exchange(c, sum);
      for (std::size_t i = 0; i < voxels.size(); ++i)
        to[start[(from[i] >> shift) & 2047u]++] = from[i];
      std::swap(from, to);
    }
    if (passes % 2 == 1) voxels.swap(sort_scratch_);  // the result is in the scratch buffer
  }

  // Marking the list in a bitmap and reading the marks back in order costs a few cycles a
  // voxel: a second bitmap, one bit per word of the first, says which words hold marks, so
  // the read skips the empty stretches between the layers of the surface a pass queues
  // (reading every word of the range was half of the sort's time). False, with the list
  // unchanged, where it holds a voxel twice (which the queue never does, but the marks would
  // drop the copy).
  bool sort_by_marks(std::vector<std::uint32_t>& voxels) {
    const auto [low, high] = std::minmax_element(voxels.begin(), voxels.end());
    const std::size_t first = *low / 4096, last = *high / 4096;
    // (Against the comparison sort of short lists the marks win up to ~8 summary words a
    // voxel, against the radix sort of long ones up to ~2.)
    const std::size_t words_per_voxel = voxels.size() < kRadixSortFrom ? 8 : 2;
    if (last - first >= words_per_voxel * voxels.size()) return false;
    for (std::uint32_t v : voxels) {
      sort_marks_.set(v);
      sort_words_.set(v / 64);
    }
    sort_scratch_.resize(voxels.size());
    std::size_t k = 0;
    for (std::size_t s = first; s <= last; ++s) {
      for (std::uint64_t words = std::exchange(sort_words_.word(s), 0); words != 0;
           words &= words - 1) {
        const std::size_t w = s * 64 + std::size_t(std::countr_zero(words));
        for (std::uint64_t bits = std::exchange(sort_marks_.word(w), 0); bits != 0;
             bits &= bits - 1)
          sort_scratch_[k++] = std::uint32_t(w * 64 + std::size_t(std::countr_zero(bits)));
      }
    }
    if (k != voxels.size()) return false;
    voxels.swap(sort_scratch_);
    return true;
  }

  // Takes v off the queue: from now on a change next to it queues it again (if it can go).
  void dequeue(std::uint32_t v) {
    if (object_.test(v) && border_.test(v) && !protected_.test(v)) idle_.set(v);
  }

  bool live(std::uint32_t v) const { return object_.test(v) && !protected_.test(v); }

  // Queues the idle neighbours of v, whose neighbourhood just changed, for the current
  // level's next pass; take_pass() sends those that are deeper on to their own bucket.
  // (Reading their distances here, scattered over the shape, cost a cache miss each.) The
  // idle bits come as one 27-bit block, nine reads instead of 27 bit tests, and only the set
  // bits are visited, in ascending neighbour order.
  void queue_neighbours(std::uint32_t v, std::vector<std::uint32_t>& next) {
    for (std::uint32_t m = block(idle_, v); m != 0; m &= m - 1) {
      const std::uint32_t u = at(v, std::countr_zero(m));
      idle_.clear(u);
      next.push_back(u);
    }
  }

  // The voxels of the next pass of `level`, ascending and taken off the queue; queued voxels
  // that belong to a deeper level move to its bucket (still queued).
  void take_pass(std::uint32_t level, std::vector<std::uint32_t>& pending) {
    sort_voxels(pending);
    std::size_t alive = 0;
    for (std::uint32_t v : pending) {
      const std::uint32_t d = distance(v);
      if (d > level) {
        buckets_[d].push_back(v);
        continue;
      }
      dequeue(v);
      if (live(v)) pending[alive++] = v;
    }
    pending.resize(alive);
  }

  // Merges a branch account into u's (the branch eroded furthest wins).
  void credit(std::uint32_t u, const Account& account) {
    if (!account_.test(u)) {
      accounts_[u] = account;
      account_.set(u);
      return;
    }
    Account& held = accounts_[u];
    if (account.eroded > held.eroded) held = account;
  }

  // Clears v (see the persistent end points in the file comment for the accounts).
  void remove(std::uint32_t v, std::vector<std::uint32_t>& next, bool young_tip = false) {
    Account account;
    const bool held = account_.test(v);
    if (held) {
      const auto it = accounts_.find(v);
      account = it->second;
      accounts_.erase(it);
      account_.clear(v);
    } else if (young_tip) {
      account.first_radius = float(std::sqrt(double(distance(v))));
    }
    object_.clear(v);
    idle_.clear(v);
    ++removed_;
    // Face neighbours become border; one that was interior was neither queued nor protected.
    for (std::ptrdiff_t f : face_) {
      const std::uint32_t u = std::uint32_t(std::ptrdiff_t(v) + f);
      if (!object_.test(u) || border_.test(u)) continue;
      border_.set(u);
      idle_.set(u);
    }
    if (options_.end_points == EndPointRule::persistent_end_point) {
      if (young_tip) {
        // The new tip is v's one neighbour; the removed tip joins the branch's trail.
        trail_.push_back({v, account.last});
        account.last = std::uint32_t(trail_.size() - 1);
        for (std::uint32_t m = block(object_, v); m != 0; m &= m - 1) {
          const int i = std::countr_zero(m);
          Account handed = account;
          handed.eroded += float(length_[std::size_t(i)]);
          credit(at(v, i), handed);
        }
      } else if (held) {
        // Up the distance map, the way the tip will retreat: to the deepest neighbour.
        std::uint32_t deepest = 0, best = 0;
        for (std::uint32_t m = block(object_, v); m != 0; m &= m - 1) {
          const std::uint32_t u = at(v, std::countr_zero(m));  // never v: it is cleared
          if (distance(u) < best) continue;
          if (distance(u) > best || deepest == 0) {
            best = distance(u);
            deepest = u;
          }
        }
        if (deepest != 0) credit(deepest, account);
      }
    }
    queue_neighbours(v, next);
  }

  // Keeps end point v for good and, for a persistent branch, puts back the tips eroded from
  // it while it proved itself, as long as each attaches as a new end point of the branch
  // (an end point is simple, so topology is unchanged), so kept branches keep their length.
  void protect(std::uint32_t v, std::vector<std::uint32_t>& next) {
    protected_.set(v);
    idle_.clear(v);
    if (!account_.test(v)) return;
    std::uint32_t link = accounts_.at(v).last;
    std::uint32_t tip = v;
    while (link != kNoLink) {
      const std::uint32_t w = trail_[link].voxel;
      link = trail_[link].previous;
      if (object_.test(w)) break;
      const std::uint32_t m = neighbourhood(w) & ~kCentre;
      // Exactly one object neighbour, the current tip: w becomes the new tip.
      if (m == 0 || (m & (m - 1)) != 0 || at(w, std::countr_zero(m)) != tip) break;
      object_.set(w);
      protected_.set(w);
      border_.set(w);
      queue_neighbours(w, next);
      tip = w;
    }
  }

  // The naive schedule: each queued voxel is judged and removed on its own, in index order.
  void thin_level_one_at_a_time(std::uint32_t level, std::vector<std::uint32_t>& pending) {
    std::vector<std::uint32_t> next;
    while (!pending.empty()) {
      take_pass(level, pending);
      next.clear();
      for (std::size_t i = 0; i < pending.size(); ++i) {
        if (i % 4096 == 0) progress_.check();
        const std::uint32_t v = pending[i];
        if (!live(v)) continue;
        const std::uint32_t m = neighbourhood(v);
        if (is_end_point(m)) {
          if (keeps_end_point(v))
            protect(v, next);
          else
            remove(v, next, true);
        } else if (is_simple_remembered(m)) {
          remove(v, next);
        }
      }
      pending.swap(next);
    }
  }

  enum Decision : std::uint8_t { kKeep, kDelete, kDeleteEndPoint, kProtect };

  // Scratch of the directional passes, kept from level to level so that its buffers are
  // allocated once rather than for every level (each use starts by clearing or assigning).
  struct PassScratch {
    std::vector<std::uint32_t> next;
    std::vector<std::uint8_t> facing;  // per entry: directions whose neighbour is background
    std::array<std::vector<std::uint32_t>, 6> candidates;  // entries, per direction
    std::vector<std::uint8_t> alive;     // entry neither removed nor protected in this pass
    std::vector<std::uint8_t> stuck;     // entry last judged not simple (on judged[i])
    std::vector<std::uint32_t> judged;   // the neighbourhood an entry was last judged on
    std::vector<std::uint8_t> decision;  // per candidate of the current sub-pass
    std::vector<std::uint32_t> deletable;
  };

  void thin_level_in_directional_passes(std::uint32_t level, std::vector<std::uint32_t>& pending) {
    // (Plain references, not a structured binding: the lambdas below capture them.)
    auto& next = scratch_.next;
    auto& facing = scratch_.facing;
    auto& candidates = scratch_.candidates;
    auto& alive = scratch_.alive;
    auto& stuck = scratch_.stuck;
    auto& judged = scratch_.judged;
    auto& decision = scratch_.decision;
    auto& deletable = scratch_.deletable;
    while (!pending.empty()) {
      take_pass(level, pending);
      const std::size_t n = pending.size();
      facing.resize(n);
      team_.for_range(n, 4096, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          std::uint8_t bits = 0;
          for (int d = 0; d < 6; ++d)
            bits |= std::uint8_t(
                !object_.test(std::size_t(std::ptrdiff_t(pending[i]) + face_[std::size_t(d)]))
                << d);
          facing[i] = bits;
        }
      });
      // One pass, without branches: each entry is written to every list and kept (the list's
      // end advanced) only where its bit is set; whether a bit is set is unpredictable.
      std::array<std::size_t, 6> kept{};
      for (auto& list : candidates) list.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t d = 0; d < 6; ++d) {
          candidates[d][kept[d]] = std::uint32_t(i);
          kept[d] += facing[i] >> d & 1u;
        }
      for (std::size_t d = 0; d < 6; ++d) candidates[d].resize(kept[d]);
      alive.assign(n, 1);
      stuck.assign(n, 0);
      judged.resize(n);
      next.clear();
      for (const auto& sub_pass : candidates) {
        progress_.check();
        // Judged on the neighbourhoods as they are now: read-only, so in parallel.
        decision.assign(sub_pass.size(), kKeep);
        team_.for_range(sub_pass.size(), 2048, [&](std::size_t begin, std::size_t end) {
          for (std::size_t c = begin; c < end; ++c) {
            if ((c - begin) % 4096 == 0) progress_.check();
            const std::uint32_t i = sub_pass[c];
            if (!alive[i]) continue;
            const std::uint32_t v = pending[i];
            const std::uint32_t m = neighbourhood(v);
            if (stuck[i] && m == judged[i]) continue;  // unchanged since found not simple
            judged[i] = m;
            stuck[i] = 0;
            if (is_end_point(m))
              decision[c] = keeps_end_point(v) ? kProtect : kDeleteEndPoint;
            else if (is_simple_remembered(m))
              decision[c] = kDelete;
            else
              stuck[i] = 1;
          }
        });
        deletable.clear();
        for (std::size_t c = 0; c < sub_pass.size(); ++c) {
          if (decision[c] == kProtect) {
            alive[sub_pass[c]] = 0;
            protect(pending[sub_pass[c]], next);
          } else if (decision[c] != kKeep) {
            deletable.push_back(std::uint32_t(c));
          }
        }
        for (std::size_t j = 0; j < deletable.size(); ++j) {
          if (j % 4096 == 0) progress_.check();
          const std::uint32_t c = deletable[j], i = sub_pass[c];
          const std::uint32_t v = pending[i];
          const bool was_end_point = decision[c] == kDeleteEndPoint;
          const std::uint32_t m = neighbourhood(v);
          if (m != judged[i]) {
            // Changed since it was judged: judge again, but a voxel that has only now become
            // an end point waits for the next pass (see the file comment).
            const bool end_point = is_end_point(m);
            if (end_point != was_end_point) continue;
            if (!end_point && !is_simple_remembered(m)) continue;
          }
          alive[i] = 0;
          remove(v, next, was_end_point);
        }
      }
      pending.swap(next);
    }
  }

  CurveSkeleton collect() const {
    CurveSkeleton skeleton;
    skeleton.grid = solid_.grid;
    // Word by word: the skeleton is a few hundred voxels of a grid of hundreds of thousands,
    // so nearly every word is empty; set bits come out in index order, the grid's order.
    const std::size_t px = std::size_t(padded_.x), py = std::size_t(padded_.y);
    const std::size_t words = (distance_.size() + 63) / 64;
    for (std::size_t w = 0; w < words; ++w) {
      if (w % 16384 == 0) progress_.check();
      for (std::uint64_t bits = object_.word(w); bits != 0; bits &= bits - 1) {
        const std::uint32_t v = std::uint32_t(w * 64 + std::size_t(std::countr_zero(bits)));
        const std::size_t x = v % px, rest = v / px;
        skeleton.points.emplace_back(int(x) - 1, int(rest % py) - 1, int(rest / py) - 1);
        skeleton.radius.push_back(float(std::sqrt(double(distance(v))) * solid_.grid.voxel_size));
      }
    }
    return skeleton;
  }

  const SolidVoxels& solid_;
  const Progress& progress_;
  ThinningOptions options_;
  // Below this many solid voxels the thinning runs on the calling thread alone: its parallel
  // loops are short (a sub-pass of a few thousand voxels), and handing them to a second
  // thread cost more than it saved (cow.off at 128, 86k voxels: 12 ms alone, 13-17 ms on
  // two cores; hand.off, 444k: 58 ms against 66-80 ms).
  static constexpr std::size_t kParallelFrom = std::size_t(1) << 20;
  ThreadTeam team_;
  glm::ivec3 padded_{0};
  std::ptrdiff_t row_ = 0, slice_ = 0;
  std::array<std::ptrdiff_t, 27> offset_{};
  std::array<double, 27> length_{};
  std::array<std::ptrdiff_t, 9> rows_{};  // centres of the nine rows of a 3x3x3 block
  std::array<std::ptrdiff_t, 6> face_{};
  double spur_length_ = 0.0;
  static constexpr std::uint16_t kFar = 0xffff;
  const std::vector<std::uint32_t>* squared_distance_ = nullptr;
  std::vector<std::uint16_t> distance_;  // squared distance (up to kFar), padded grid
  Bitmap object_, border_, idle_, protected_, account_;
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::unordered_map<std::uint32_t, Account> accounts_;
  std::vector<Link> trail_;
  std::vector<std::uint32_t> sort_scratch_;
  Bitmap sort_marks_;  // all clear between sorts
  Bitmap sort_words_;  // bit w: word w of sort_marks_ holds a mark (all clear between sorts)
  static constexpr std::size_t kRadixSortFrom = 2048;
  PassScratch scratch_;
  std::size_t removed_ = 0;
  std::size_t total_ = 0;
};

}  // namespace

bool is_simple_voxel(std::uint32_t neighbourhood) {
  return is_simple(neighbourhood | kCentre);
}

CurveSkeleton thin_to_curve_skeleton(const SolidVoxels& solid,
                                     const std::vector<std::uint32_t>& squared_distance,
                                     const Progress& progress, const ThinningOptions& options) {
  progress.check();
  Thinner thinner(solid, squared_distance, progress, options);
  return thinner.run();
}

CurveSkeleton thin_to_curve_skeleton(const SolidVoxels& solid,
                                     const std::vector<std::uint32_t>& squared_distance,
                                     const Progress& progress) {
  return thin_to_curve_skeleton(solid, squared_distance, progress, ThinningOptions{});
}

}  // namespace a3d
