// Stage 3: distance-ordered homotopic thinning (after Pudney 1998) to a curve skeleton.
//
// Border voxels are taken in increasing squared distance (a bucket queue, one bucket per
// value); a voxel goes if it is simple for (26, 6) topology and is not a curve end point that
// deserves keeping. Topology is exact because every removal is re-checked against the
// current neighbourhood.
//
// Spurs. Removing voxels of equal distance one after another in a fixed order erodes
// plateaus (thin plates such as the elephant's ears, the flat middles of limbs) from one
// side; the points left behind are end points for a moment, get protected, and grow into
// brooms. Two changes, measured on elephant.off (end points at resolution 128 / 192 / 256;
// see tests/bench/bench_voxel_stages.cpp):
//   one at a time, every end point kept (the naive schedule)          : see ThinningOptions
//   directional passes, every end point kept                          :
//   directional passes, only end points that centre a maximal ball    : the default
// 1. Directional passes: a distance level is thinned in passes of six sub-passes (+x, -x,
//    +y, -y, +z, -z). A sub-pass considers the level's queued voxels whose neighbour in that
//    direction is background, decides from the neighbourhoods as they are when the sub-pass
//    starts which of them are deletable (simple and not an end point), then removes those
//    that are still simple and have not become end points. Like parallel thinning, a plateau
//    then loses one layer per sub-pass from all sides at once and shrinks to its middle
//    instead of being swept from its lowest index. End points are detected only at the
//    start of a sub-pass: one created during it waits for the next pass.
// 2. Medial end points: an end point is kept only if its maximal ball is not inside the ball
//    of one of its 26 neighbours (a centre of a maximal ball, tested on the distance map).
//    Otherwise it is removed like any simple point, so a curve that the thinning front has
//    left dangling inside the ball of a deeper voxel (bumps, the rounded ends of limbs)
//    retracts until its tip is medial. Thin limbs survive: their tips are medial.
#include "skeleton/parallel.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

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
constexpr std::uint32_t kFaces = mask_where([](int dx, int dy, int dz) {
  return std::abs(dx) + std::abs(dy) + std::abs(dz) == 1;
});
constexpr std::uint32_t kN18 = mask_where([](int dx, int dy, int dz) {
  const int l1 = std::abs(dx) + std::abs(dy) + std::abs(dz);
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

// The connected part of `within` that contains `seed` (one bit of it).
template <std::uint32_t (*Dilate)(std::uint32_t)>
constexpr std::uint32_t component(std::uint32_t seed, std::uint32_t within) {
  for (;;) {
    const std::uint32_t grown = Dilate(seed) & within;
    if (grown == seed) return seed;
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
constexpr bool is_simple(std::uint32_t neighbourhood) {
  const std::uint32_t object = neighbourhood & kFull & ~kCentre;
  if (object == 0) return false;
  if (component<dilate26>(object & (~object + 1), object) != object) return false;
  const std::uint32_t background = ~neighbourhood & kN18;
  const std::uint32_t faces = background & kFaces;
  if (faces == 0) return false;
  return (faces & ~component<dilate6>(faces & (~faces + 1), background)) == 0;
}

static_assert(!is_simple(kCentre));                               // isolated point
static_assert(is_simple(kCentre | 1u << 14));                     // end of a segment
static_assert(!is_simple(kCentre | 1u << 12 | 1u << 14));         // middle of a segment
static_assert(is_simple(mask_where([](int, int, int dz) { return dz <= 0; })));  // flat face
static_assert(!is_simple(kFull));                                 // interior
static_assert(!is_simple(mask_where([](int, int, int dz) { return dz == 0; })));  // in a sheet
static_assert(!is_simple(kCentre | 1u << 16 | 1u << 18 | 1u << 19 | 1u << 24 | 1u << 26));

// ---- Per-voxel state ----
//
// Thinning is memory-bound: every removal reads and writes around 26 neighbours. So the
// per-voxel state the inner loops touch is kept in bitmaps, 1/32 of a word per voxel, where
// a whole neighbourhood costs nine reads from cache: whether a voxel is still object, whether
// it is border (has a background face neighbour), whether it is protected (a kept end
// point), whether it holds a branch account, and whether it is idle (object, border, neither
// queued nor protected: the neighbours a removal must queue). The squared distance, read
// only when a voxel is queued, judged as an end point or output, is one word per voxel beside
// them. (One word holding distance and flags together was measured 1.5-2x slower: every
// neighbour visit then missed the cache.)

class Bitmap {
 public:
  void assign(std::size_t bits) { words_.assign(bits / 64 + 2, 0); }
  bool test(std::size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1u; }
  void set(std::size_t i) { words_[i >> 6] |= std::uint64_t(1) << (i & 63); }
  void clear(std::size_t i) { words_[i >> 6] &= ~(std::uint64_t(1) << (i & 63)); }
  // Bits i - 1, i, i + 1 as the low three bits (i >= 1).
  std::uint32_t three(std::size_t i) const {
    const std::size_t first = i - 1, word = first >> 6, shift = first & 63;
    std::uint64_t bits = words_[word] >> shift;
    if (shift > 61) bits |= words_[word + 1] << (64 - shift);
    return std::uint32_t(bits & 7u);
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
      : solid_(solid), progress_(progress), options_(options) {
    if (squared_distance.size() != solid.grid.count())
      throw std::invalid_argument("thin_to_curve_skeleton: distance map does not fit the grid");
    // One voxel of background around the grid, so neighbourhoods never leave the array.
    padded_ = solid.grid.size + 2;
    const std::size_t count = std::size_t(padded_.x) * std::size_t(padded_.y) * std::size_t(padded_.z);
    if (count >= (std::size_t(1) << 32))
      throw std::invalid_argument("thin_to_curve_skeleton: voxel grid too large");
    row_ = padded_.x;
    slice_ = std::ptrdiff_t(padded_.x) * padded_.y;
    for (int i = 0; i < 27; ++i) {
      const int dx = i % 3 - 1, dy = i / 3 % 3 - 1, dz = i / 9 - 1;
      offset_[std::size_t(i)] = dz * slice_ + dy * row_ + dx;
      length_[std::size_t(i)] = std::sqrt(double(dx * dx + dy * dy + dz * dz));
    }
    face_ = {1, -1, row_, -row_, slice_, -slice_};  // sub-pass directions +x, -x, +y, -y, +z, -z
    const int longest = std::max({solid.grid.size.x, solid.grid.size.y, solid.grid.size.z});
    spur_length_ = options.spur_length_fraction * longest;
    distance_.assign(count, 0);
    for (Bitmap* b : {&object_, &border_, &idle_, &protected_, &account_}) b->assign(count);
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
    std::vector<std::vector<std::uint32_t>> inside(plan.chunks), border(plan.chunks);
    std::vector<std::uint32_t> deepest(plan.chunks, 0);
    team_.run(plan, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
      for (std::size_t z = begin; z < end; ++z) {
        progress_.check();
        for (std::size_t y = 0; y < ny; ++y) {
          const std::uint8_t* row = solid_.inside.data() + (z * ny + y) * nx;
          for (std::size_t x = 0; x < nx; ++x) {
            if (!row[x]) continue;
            const std::size_t g = (z * ny + y) * nx + x;
            const std::uint32_t d = squared_distance[g];
            // Border from the solid itself (read-only), so that chunks never read what
            // others write.
            const bool is_border = x == 0 || !row[x - 1] || x + 1 == nx || !row[x + 1] ||
                                   y == 0 || !solid_.inside[g - nx] || y + 1 == ny ||
                                   !solid_.inside[g + nx] || z == 0 ||
                                   !solid_.inside[g - nx * ny] || z + 1 == std::size_t(n.z) ||
                                   !solid_.inside[g + nx * ny];
            const std::uint32_t w = padded_index(int(x), int(y), int(z));
            distance_[w] = d;
            inside[chunk].push_back(w);
            if (is_border) border[chunk].push_back(w);
            deepest[chunk] = std::max(deepest[chunk], d);
          }
        }
      }
    });
    // Bitmaps and buckets in order, single-threaded: neighbouring chunks share bitmap words.
    const std::uint32_t max_level = *std::max_element(deepest.begin(), deepest.end());
    buckets_.resize(std::size_t(max_level) + 1);
    for (std::size_t c = 0; c < plan.chunks; ++c) {
      total_ += inside[c].size();
      for (std::uint32_t w : inside[c]) object_.set(w);
      for (std::uint32_t w : border[c]) {
        border_.set(w);
        buckets_[distance_[w]].push_back(w);
      }
    }
  }

  std::uint32_t padded_index(int x, int y, int z) const {
    return std::uint32_t((std::size_t(z + 1) * std::size_t(padded_.y) + std::size_t(y + 1)) *
                             std::size_t(padded_.x) +
                         std::size_t(x + 1));
  }

  std::uint32_t distance(std::uint32_t v) const { return distance_[v]; }
  std::uint32_t at(std::uint32_t v, int i) const {
    return std::uint32_t(std::ptrdiff_t(v) + offset_[std::size_t(i)]);
  }

  std::uint32_t neighbourhood(std::uint32_t v) const {
    std::uint32_t m = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        m |= object_.three(std::size_t(std::ptrdiff_t(v) + dz * slice_ + dy * row_))
             << ((dz + 1) * 9 + (dy + 1) * 3);
    return m | kCentre;
  }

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

  // Takes v off the queue: from now on a change next to it queues it again (if it can go).
  void dequeue(std::uint32_t v) {
    if (object_.test(v) && border_.test(v) && !protected_.test(v)) idle_.set(v);
  }

  bool live(std::uint32_t v) const { return object_.test(v) && !protected_.test(v); }

  // Queues the idle neighbours of v, whose neighbourhood just changed: into the current
  // level's next pass when their distance is not above `level`, else their bucket.
  void queue_neighbours(std::uint32_t v, std::uint32_t level, std::vector<std::uint32_t>& next) {
    for (int i = 0; i < 27; ++i) {
      const std::uint32_t u = at(v, i);
      if (!idle_.test(u)) continue;
      idle_.clear(u);
      const std::uint32_t d = distance_[u];
      if (d <= level)
        next.push_back(u);
      else
        buckets_[d].push_back(u);
    }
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
  void remove(std::uint32_t v, std::uint32_t level, std::vector<std::uint32_t>& next,
              bool young_tip = false) {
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
        for (int i = 0; i < 27; ++i) {
          const std::uint32_t u = at(v, i);
          if (!object_.test(u)) continue;
          Account handed = account;
          handed.eroded += float(length_[std::size_t(i)]);
          credit(u, handed);
        }
      } else if (held) {
        const std::uint32_t d = distance(v);
        for (int i = 0; i < 27; ++i) {
          const std::uint32_t u = at(v, i);
          if (object_.test(u) && distance(u) > d) credit(u, account);
        }
      }
    }
    queue_neighbours(v, level, next);
  }

  // Keeps end point v for good and, for a persistent branch, puts back the tips eroded from
  // it while it proved itself, as long as each attaches as a new end point of the branch
  // (an end point is simple, so topology is unchanged), so kept branches keep their length.
  void protect(std::uint32_t v, std::uint32_t level, std::vector<std::uint32_t>& next) {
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
      queue_neighbours(w, level, next);
      tip = w;
    }
  }

  // The naive schedule: each queued voxel is judged and removed on its own, in index order.
  void thin_level_one_at_a_time(std::uint32_t level, std::vector<std::uint32_t>& pending) {
    std::vector<std::uint32_t> next;
    while (!pending.empty()) {
      std::sort(pending.begin(), pending.end());
      next.clear();
      for (std::size_t i = 0; i < pending.size(); ++i) {
        if (i % 4096 == 0) progress_.check();
        const std::uint32_t v = pending[i];
        dequeue(v);
        if (!live(v)) continue;
        const std::uint32_t m = neighbourhood(v);
        if (is_end_point(m)) {
          if (keeps_end_point(v))
            protect(v, level, next);
          else
            remove(v, level, next, true);
        } else if (is_simple(m)) {
          remove(v, level, next);
        }
      }
      pending.swap(next);
    }
  }

  enum Decision : std::uint8_t { kKeep, kDelete, kDeleteEndPoint, kProtect };

  void thin_level_in_directional_passes(std::uint32_t level, std::vector<std::uint32_t>& pending) {
    std::vector<std::uint32_t> next;
    std::vector<std::uint8_t> decision;
    std::vector<std::uint32_t> judged;  // the neighbourhood each decision was made on
    std::vector<std::uint8_t> kept;     // entries protected during this pass
    std::vector<std::uint32_t> deletable;
    while (!pending.empty()) {
      std::sort(pending.begin(), pending.end());
      std::size_t alive = 0;
      for (std::uint32_t v : pending) {
        dequeue(v);
        if (live(v)) pending[alive++] = v;
      }
      pending.resize(alive);
      kept.assign(pending.size(), 0);
      judged.resize(pending.size());
      next.clear();
      for (std::ptrdiff_t direction : face_) {
        progress_.check();
        // Judged on the neighbourhoods as they are now: read-only, so in parallel.
        decision.assign(pending.size(), kKeep);
        team_.for_range(pending.size(), 2048, [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i) {
            if ((i - begin) % 4096 == 0) progress_.check();
            const std::uint32_t v = pending[i];
            if (kept[i] || !object_.test(v) ||
                object_.test(std::size_t(std::ptrdiff_t(v) + direction)))
              continue;
            const std::uint32_t m = neighbourhood(v);
            judged[i] = m;
            if (is_end_point(m))
              decision[i] = keeps_end_point(v) ? kProtect : kDeleteEndPoint;
            else if (is_simple(m))
              decision[i] = kDelete;
          }
        });
        deletable.clear();
        for (std::size_t i = 0; i < pending.size(); ++i) {
          if (decision[i] == kProtect) {
            kept[i] = 1;
            protect(pending[i], level, next);
          } else if (decision[i] != kKeep) {
            deletable.push_back(std::uint32_t(i));
          }
        }
        for (std::size_t j = 0; j < deletable.size(); ++j) {
          if (j % 4096 == 0) progress_.check();
          const std::uint32_t i = deletable[j];
          const std::uint32_t v = pending[i];
          const bool was_end_point = decision[i] == kDeleteEndPoint;
          const std::uint32_t m = neighbourhood(v);
          if (m != judged[i]) {
            // Changed since it was judged: judge again, but a voxel that has only now become
            // an end point waits for the next pass (see the file comment).
            const bool end_point = is_end_point(m);
            if (end_point != was_end_point) continue;
            if (!end_point && !is_simple(m)) continue;
          }
          remove(v, level, next, was_end_point);
        }
      }
      pending.swap(next);
    }
  }

  CurveSkeleton collect() const {
    CurveSkeleton skeleton;
    skeleton.grid = solid_.grid;
    const glm::ivec3 n = solid_.grid.size;
    for (int z = 0; z < n.z; ++z) {
      progress_.check();
      for (int y = 0; y < n.y; ++y)
        for (int x = 0; x < n.x; ++x) {
          const std::uint32_t w = padded_index(x, y, z);
          if (!object_.test(w)) continue;
          skeleton.points.emplace_back(x, y, z);
          skeleton.radius.push_back(float(std::sqrt(double(distance(w))) * solid_.grid.voxel_size));
        }
    }
    return skeleton;
  }

  const SolidVoxels& solid_;
  const Progress& progress_;
  ThinningOptions options_;
  ThreadTeam team_;
  glm::ivec3 padded_{0};
  std::ptrdiff_t row_ = 0, slice_ = 0;
  std::array<std::ptrdiff_t, 27> offset_{};
  std::array<double, 27> length_{};
  std::array<std::ptrdiff_t, 6> face_{};
  double spur_length_ = 0.0;
  std::vector<std::uint32_t> distance_;  // squared distance, padded grid
  Bitmap object_, border_, idle_, protected_, account_;
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::unordered_map<std::uint32_t, Account> accounts_;
  std::vector<Link> trail_;
  std::size_t removed_ = 0;
  std::size_t total_ = 0;
};

}  // namespace

bool is_simple_voxel(std::uint32_t neighbourhood) { return is_simple(neighbourhood | kCentre); }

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
