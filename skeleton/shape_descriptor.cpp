#include "skeleton/shape_descriptor.h"

#include "engine/error.h"

#include "skeleton/bit_count.h"

#include "skeleton/voxel_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace a3d {
namespace {

constexpr std::array<glm::ivec3, kFrameFlipCount> kFlips{glm::ivec3(0, 0, 0), glm::ivec3(1, 1, 0),
                                                         glm::ivec3(1, 0, 1), glm::ivec3(0, 1, 1)};

std::size_t words_for(int cells) {
  return (std::size_t(cells) * cells * cells + 63) / 64;
}

void set_bit(std::vector<std::uint64_t>& bits, std::size_t i) {
  bits[i >> 6] |= std::uint64_t(1) << (i & 63);
}

bool get_bit(const std::vector<std::uint64_t>& bits, std::size_t i) {
  return (bits[i >> 6] >> (i & 63)) & 1;
}

// Every level from the finest by OR-ing children, which keeps reach a superset of core and a
// perturbed copy's core inside the original's reach at every level.
std::vector<DescriptorLevel> coarsen(DescriptorLevel finest) {
  std::vector<DescriptorLevel> levels(kDescriptorDepth);
  levels.back() = std::move(finest);
  for (int l = kDescriptorDepth - 2; l >= 0; --l) {
    const DescriptorLevel& fine = levels[std::size_t(l + 1)];
    DescriptorLevel& coarse = levels[std::size_t(l)];
    coarse.cells = fine.cells / 2;
    coarse.core.assign(words_for(coarse.cells), 0);
    coarse.reach.assign(words_for(coarse.cells), 0);
    for (int z = 0; z < fine.cells; ++z)
      for (int y = 0; y < fine.cells; ++y)
        for (int x = 0; x < fine.cells; ++x) {
          const std::size_t i = (std::size_t(z) * fine.cells + y) * fine.cells + x;
          const std::size_t j = (std::size_t(z / 2) * coarse.cells + y / 2) * coarse.cells + x / 2;
          if (get_bit(fine.core, i)) set_bit(coarse.core, j);
          if (get_bit(fine.reach, i)) set_bit(coarse.reach, j);
        }
  }
  return levels;
}

DescriptorLevel flipped_level(const DescriptorLevel& level, const glm::ivec3& flip) {
  DescriptorLevel out;
  out.cells = level.cells;
  out.core.assign(level.core.size(), 0);
  out.reach.assign(level.reach.size(), 0);
  const int n = level.cells;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (std::size_t(z) * n + y) * n + x;
        const int fx = flip.x ? n - 1 - x : x, fy = flip.y ? n - 1 - y : y,
                  fz = flip.z ? n - 1 - z : z;
        const std::size_t j = (std::size_t(fz) * n + fy) * n + fx;
        if (get_bit(level.core, i)) set_bit(out.core, j);
        if (get_bit(level.reach, i)) set_bit(out.reach, j);
      }
  return out;
}

// 1 - D over the levels, finer levels weighing double.
double shared_fraction(const std::vector<DescriptorLevel>& a,
                       const std::vector<DescriptorLevel>& b) {
  double weighted = 0.0, weights = 0.0;
  for (std::size_t l = 0; l < a.size() && l < b.size(); ++l) {
    std::size_t missed = 0, total = 0;
    const auto& la = a[l];
    const auto& lb = b[l];
    for (std::size_t w = 0; w < la.core.size(); ++w) {
      missed += std::size_t(bit_count(la.core[w] & ~lb.reach[w])) +
                std::size_t(bit_count(lb.core[w] & ~la.reach[w]));
      total += std::size_t(bit_count(la.core[w]) + bit_count(lb.core[w]));
    }
    const double weight = double(std::size_t(1) << l);
    weights += weight;
    weighted += weight * (total == 0 ? 0.0 : double(missed) / double(total));
  }
  return weights == 0.0 ? 0.0 : 1.0 - weighted / weights;
}

// shared_fraction with each level's total given (both models' core counts): half the counting
// per word, and the same sums in the same order, so the same result to the last bit.
double shared_fraction_counted(const std::vector<DescriptorLevel>& a,
                               const std::vector<DescriptorLevel>& b,
                               const std::array<std::uint32_t, kDescriptorDepth>& a_count,
                               const std::array<std::uint32_t, kDescriptorDepth>& b_count) {
  double weighted = 0.0, weights = 0.0;
  for (std::size_t l = 0; l < a.size() && l < b.size(); ++l) {
    const std::uint64_t* ac = a[l].core.data();
    const std::uint64_t* ar = a[l].reach.data();
    const std::uint64_t* bc = b[l].core.data();
    const std::uint64_t* br = b[l].reach.data();
    std::size_t missed = 0;
    for (std::size_t w = 0, words = a[l].core.size(); w < words; ++w)
      missed += std::size_t(bit_count(ac[w] & ~br[w])) + std::size_t(bit_count(bc[w] & ~ar[w]));
    const std::size_t total = std::size_t(a_count[l]) + std::size_t(b_count[l]);
    const double weight = double(std::size_t(1) << l);
    weights += weight;
    weighted += weight * (total == 0 ? 0.0 : double(missed) / double(total));
  }
  return weights == 0.0 ? 0.0 : 1.0 - weighted / weights;
}

}  // namespace

double box_proportion(const glm::dvec3& a, const glm::dvec3& b) {
  return std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), 0.0, 1.0);
}

DescriptorLevel flip_descriptor_level(const DescriptorLevel& level, int flip) {
  return flipped_level(level, kFlips[std::size_t(flip)]);
}

glm::dvec3 ShapeDescriptor::to_unit(const glm::dvec3& world) const {
  return (frame.to_local(world) - box_min) / box_size;
}

glm::dvec3 ShapeDescriptor::from_unit(const glm::dvec3& unit) const {
  return frame.to_world(box_min + unit * box_size);
}

double ShapeDescriptor::diagonal() const {
  return glm::length(box_size);
}

glm::dvec3 flip_unit(const glm::dvec3& unit, int flip) {
  const glm::ivec3& f = kFlips[std::size_t(flip)];
  return {f.x ? 1.0 - unit.x : unit.x, f.y ? 1.0 - unit.y : unit.y, f.z ? 1.0 - unit.z : unit.z};
}

ShapeDescriptor compute_shape_descriptor(const RawMesh& mesh) {
  const std::vector<int> triangles = distinct_triangles(mesh);
  if (triangles.empty())
    throw Error(ErrorKind::kBadInput, "the mesh has no usable triangle to describe");
  ShapeDescriptor d;
  d.frame = compute_shape_frame(mesh);
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  for (int t : triangles)
    for (int corner : mesh.triangles[std::size_t(t)]) {
      const glm::dvec3 p = d.frame.to_local(glm::dvec3(mesh.positions[std::size_t(corner)]));
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  // A flat side still needs a length: a sliver of the longest one.
  const double longest = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  d.box_min = lo;
  d.box_size = glm::max(hi - lo, glm::dvec3(std::max(longest, 1e-30) * 1e-6));

  DescriptorLevel finest;
  finest.cells = 1 << kDescriptorDepth;
  const int n = finest.cells;
  finest.core.assign(words_for(n), 0);
  finest.reach.assign(words_for(n), 0);
  const double tolerance = kDescriptorTolerance * n;  // in cells
  for (int t : triangles) {
    std::array<glm::dvec3, 3> g;
    for (int k = 0; k < 3; ++k)
      g[std::size_t(k)] =
          double(n) *
          d.to_unit(glm::dvec3(
              mesh.positions[std::size_t(mesh.triangles[std::size_t(t)][std::size_t(k)])]));
    glm::ivec3 first, last;
    for (int axis = 0; axis < 3; ++axis) {
      const double a = std::min({g[0][axis], g[1][axis], g[2][axis]}) - tolerance;
      const double b = std::max({g[0][axis], g[1][axis], g[2][axis]}) + tolerance;
      first[axis] = std::clamp(int(std::floor(a)), 0, n - 1);
      last[axis] = std::clamp(int(std::floor(b)), 0, n - 1);
    }
    for (int z = first.z; z <= last.z; ++z)
      for (int y = first.y; y <= last.y; ++y)
        for (int x = first.x; x <= last.x; ++x) {
          const glm::dvec3 centre(x + 0.5, y + 0.5, z + 0.5);
          const std::array<glm::dvec3, 3> v{g[0] - centre, g[1] - centre, g[2] - centre};
          const std::size_t i = (std::size_t(z) * n + y) * n + x;
          if (triangle_meets_cube(v, 0.5 + tolerance)) {
            set_bit(finest.reach, i);
            if (triangle_meets_cube(v, 0.5)) set_bit(finest.core, i);
          }
        }
  }
  d.levels = coarsen(std::move(finest));
  return d;
}

DescriptorMatcher::DescriptorMatcher(const ShapeDescriptor& query) : box_size_(query.box_size) {
  for (int f = 0; f < kFrameFlipCount; ++f)
    for (const DescriptorLevel& level : query.levels)
      flipped_[std::size_t(f)].push_back(flipped_level(level, kFlips[std::size_t(f)]));
  for (std::size_t l = 0; l < query.levels.size() && l < core_count_.size(); ++l)
    for (const std::uint64_t w : query.levels[l].core)
      core_count_[l] += std::uint32_t(bit_count(w));
}

namespace {

// The flip of highest similarity(f), comparing the flips in the order of their upper bounds
// and stopping at the first bounded below the best so far; ties go to the lowest flip, so with
// equal bounds it is the plain scan of every flip in turn.
template <typename Similarity>
DescriptorMatch best_flip(const std::array<double, kFrameFlipCount>& flip_bounds,
                          Similarity similarity) {
  std::array<int, kFrameFlipCount> order{0, 1, 2, 3};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return flip_bounds[std::size_t(a)] > flip_bounds[std::size_t(b)];
  });
  DescriptorMatch best;
  best.similarity = -1.0;
  for (int f : order) {
    // A flip bounded below the best one cannot win, nor tie with it.
    if (flip_bounds[std::size_t(f)] < best.similarity) break;
    const double s = similarity(f);
    if (s > best.similarity || (s == best.similarity && f < best.flip)) best = {s, f};
  }
  return best;
}

}  // namespace

DescriptorMatch DescriptorMatcher::match(const ShapeDescriptor& stored) const {
  std::array<double, kFrameFlipCount> unbounded;
  unbounded.fill(std::numeric_limits<double>::infinity());
  return match(stored, unbounded);
}

DescriptorMatch DescriptorMatcher::match(
    const ShapeDescriptor& stored, const std::array<double, kFrameFlipCount>& flip_bounds) const {
  const double proportion = box_proportion(box_size_, stored.box_size);
  return best_flip(flip_bounds, [&](int f) {
    return shared_fraction(flipped_[std::size_t(f)], stored.levels) * proportion;
  });
}

DescriptorMatch DescriptorMatcher::match(
    const ShapeDescriptor& stored, const std::array<double, kFrameFlipCount>& flip_bounds,
    const std::array<std::uint32_t, kDescriptorDepth>& stored_core_count) const {
  if (stored.levels.size() != std::size_t(kDescriptorDepth)) return match(stored, flip_bounds);
  const double proportion = box_proportion(box_size_, stored.box_size);
  return best_flip(flip_bounds, [&](int f) {
    return shared_fraction_counted(flipped_[std::size_t(f)], stored.levels, core_count_,
                                   stored_core_count) *
           proportion;
  });
}

DescriptorMatch descriptor_similarity(const ShapeDescriptor& a, const ShapeDescriptor& b) {
  return DescriptorMatcher(a).match(b);
}

namespace {

constexpr char kMagic[4] = {'A', '3', 'O', 'T'};

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}

class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  std::uint64_t take(int size) {
    if (at_ + std::size_t(size) > bytes_.size())
      throw Error(ErrorKind::kBadInput, "the shape descriptor is cut short");
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i) v |= std::uint64_t(bytes_[at_ + std::size_t(i)]) << (8 * i);
    at_ += std::size_t(size);
    return v;
  }
  // `count` little-endian words: a copy where the host is little-endian too (a library's
  // match decodes the descriptors of every candidate it fetches).
  void words(std::size_t count, std::vector<std::uint64_t>& out) {
    if (at_ + count * 8 > bytes_.size())
      throw Error(ErrorKind::kBadInput, "the shape descriptor is cut short");
    out.resize(count);
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(out.data(), bytes_.data() + at_, count * 8);
      at_ += count * 8;
    } else {
      for (std::uint64_t& w : out) w = take(8);
    }
  }
  double number() {
    const double v = std::bit_cast<double>(take(8));
    if (!std::isfinite(v))
      throw Error(ErrorKind::kBadInput, "the shape descriptor holds a non-finite box");
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::vector<std::uint8_t> encode_descriptor(const ShapeDescriptor& d) {
  std::vector<std::uint8_t> out(std::begin(kMagic), std::end(kMagic));
  put_u32(out, kDescriptorFormatVersion);
  put_u32(out, kDescriptorDepth);
  for (int i = 0; i < 3; ++i) put_u64(out, std::bit_cast<std::uint64_t>(d.box_min[i]));
  for (int i = 0; i < 3; ++i) put_u64(out, std::bit_cast<std::uint64_t>(d.box_size[i]));
  for (const DescriptorLevel& level : d.levels) {
    for (std::uint64_t w : level.core) put_u64(out, w);
    for (std::uint64_t w : level.reach) put_u64(out, w);
  }
  return out;
}

ShapeDescriptor decode_descriptor(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kMagic, 4) != 0)
    throw Error(ErrorKind::kBadInput, "not an Animate3D shape descriptor");
  Reader in(bytes);
  in.take(4);
  const auto version = in.take(4);
  if (version != kDescriptorFormatVersion)
    throw Error(ErrorKind::kBadInput, "shape descriptor version " + std::to_string(version) +
                                          " (this build reads version " +
                                          std::to_string(kDescriptorFormatVersion) + ")");
  if (in.take(4) != kDescriptorDepth)
    throw Error(ErrorKind::kBadInput, "the shape descriptor has another octree depth");
  ShapeDescriptor d;
  for (int i = 0; i < 3; ++i) d.box_min[i] = in.number();
  for (int i = 0; i < 3; ++i) {
    d.box_size[i] = in.number();
    if (!(d.box_size[i] > 0.0))
      throw Error(ErrorKind::kBadInput, "the shape descriptor's box is empty");
  }
  for (int l = 1; l <= kDescriptorDepth; ++l) {
    DescriptorLevel level;
    level.cells = 1 << l;
    const std::size_t words = words_for(level.cells);
    in.words(words, level.core);
    in.words(words, level.reach);
    d.levels.push_back(std::move(level));
  }
  if (!in.done()) throw Error(ErrorKind::kBadInput, "the shape descriptor has trailing bytes");
  return d;
}

}  // namespace a3d
