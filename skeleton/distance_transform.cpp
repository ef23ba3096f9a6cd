// Stage 2: exact squared Euclidean distance transform.
//
// Separable: the 1-D distance along x, then the lower envelope of parabolas
// (Felzenszwalb-Huttenlocher) along y and along z. The envelope's breakpoints are kept as
// integers (floor of the parabolas' intersection, as Meijster et al. do), which is exact
// because the envelope is only ever evaluated at integer positions; no floating point, no
// infinity. Lines are independent, so each pass runs over chunks of lines in parallel.
#include "engine/error.h"
#include "skeleton/parallel.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace a3d {
namespace {

// Integers: squared distances and positions of a grid under 2^14 voxels a side fit 32 bits
// with room for the sums below (checked by the caller), and 32-bit division is the cheaper.
std::int32_t floor_div(std::int32_t num, std::int32_t den) {  // den > 0
  const std::int32_t q = num / den;
  return (num % den != 0 && num < 0) ? q - 1 : q;
}

// Scratch for one line's lower envelope.
struct Envelope {
  std::vector<std::int32_t> site;   // parabola apex positions
  std::vector<std::int32_t> start;  // first position where site[k] is the lowest
  std::vector<std::int32_t> f;      // values on the line, with the outside sites
};

// In place: line[i] <- min_j ((i - j)^2 + line[j]) over j in [0, n), with virtual outside
// sites (value 0) at -1 and n. Only [lo, hi] (the span holding nonzero values) is worked on:
// a zero site dominates every site beyond it, so nothing outside the span can win inside it.
void squared_distance_1d(std::uint32_t* line, std::ptrdiff_t stride, int n, Envelope& env) {
  int lo = 0;
  while (lo < n && line[std::ptrdiff_t(lo) * stride] == 0) ++lo;
  if (lo == n) return;  // all zero
  int hi = n - 1;
  while (line[std::ptrdiff_t(hi) * stride] == 0) --hi;
  // Sites lo - 1 .. hi + 1; the end ones are zeros, real or virtual.
  const int first = lo - 1, count = hi - lo + 3;
  env.f.resize(std::size_t(count));
  env.site.resize(std::size_t(count));
  env.start.resize(std::size_t(count));
  std::int32_t* f = env.f.data();
  std::int32_t* site = env.site.data();
  std::int32_t* start = env.start.data();
  f[0] = 0;
  f[count - 1] = 0;
  for (int i = 1; i + 1 < count; ++i) f[i] = std::int32_t(line[std::ptrdiff_t(first + i) * stride]);
  auto value = [f](std::int32_t x, std::int32_t s) { return (x - s) * (x - s) + f[s]; };
  // Positions here are indices into f (0 .. count - 1).
  int k = 0;
  site[0] = 0;
  start[0] = 0;
  for (std::int32_t q = 1; q < count; ++q) {
    while (k >= 0 && value(start[k], site[k]) > value(start[k], q)) --k;
    if (k < 0) {
      k = 0;
      site[0] = q;
      start[0] = 0;
      continue;
    }
    const std::int32_t s = site[k];
    // q is strictly lower than s from floor(intersection) + 1 on.
    const std::int32_t w = 1 + floor_div(q * q - s * s + f[q] - f[s], 2 * (q - s));
    if (w < count) {
      ++k;
      site[k] = q;
      start[k] = w;
    }
  }
  for (std::int32_t x = count - 2; x >= 1; --x) {
    while (start[k] > x) --k;
    line[std::ptrdiff_t(first + x) * stride] = std::uint32_t(value(x, site[k]));
  }
}

// Below this many voxels the transform runs on the calling thread alone.
constexpr std::size_t kParallelFrom = std::size_t(1) << 20;
// 3 * side^2 and the envelope's sums must fit a 32-bit signed integer.
constexpr std::size_t kMaxSide = std::size_t(1) << 14;

}  // namespace

std::vector<std::uint32_t> squared_distance_transform(const SolidVoxels& solid,
                                                      const Progress& progress, unsigned threads) {
  progress.check();
  const glm::ivec3 size = solid.grid.size;
  const std::size_t nx = std::size_t(size.x), ny = std::size_t(size.y), nz = std::size_t(size.z);
  std::vector<std::uint32_t> d(solid.grid.count(), 0);
  if (d.empty()) return d;
  if (std::max({nx, ny, nz}) >= kMaxSide)
    throw Error(ErrorKind::kBadInput, "squared_distance_transform: voxel grid too large");
  // A team's threads cost more to start and to wait for than a small grid's passes take (on a
  // busy machine the wait is for a descheduled thread); the result is the same either way.
  ThreadTeam team(d.size() >= kParallelFrom ? threads : 1);

  // x: distance to the nearest outside voxel of the row (beyond the grid counts as outside).
  team.for_range(ny * nz, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      if ((r - begin) % 256 == 0) progress.check();
      const std::uint8_t* in = solid.inside.data() + r * nx;
      std::uint32_t* out = d.data() + r * nx;
      std::uint32_t run = 0;
      bool any = false;
      for (std::size_t x = 0; x < nx; ++x) {
        run = in[x] ? run + 1 : 0;
        out[x] = run;
        any |= run != 0;
      }
      if (!any) continue;
      run = 0;
      for (std::size_t x = nx; x-- > 0;) {
        run = in[x] ? run + 1 : 0;
        const std::uint32_t nearest = std::min(out[x], run);
        out[x] = nearest * nearest;
      }
    }
  });
  progress.update(0.34f);

  // y: columns of one z slice are neighbours in memory, so slices are the parallel unit.
  team.for_range(nz, 1, [&](std::size_t begin, std::size_t end) {
    Envelope env;
    for (std::size_t z = begin; z < end; ++z) {
      progress.check();
      for (std::size_t x = 0; x < nx; ++x)
        squared_distance_1d(d.data() + z * nx * ny + x, std::ptrdiff_t(nx), int(ny), env);
    }
  });
  progress.update(0.67f);

  // z: chunks of y rows; consecutive x share cache lines along the column.
  team.for_range(ny, 1, [&](std::size_t begin, std::size_t end) {
    Envelope env;
    for (std::size_t y = begin; y < end; ++y) {
      progress.check();
      for (std::size_t x = 0; x < nx; ++x)
        squared_distance_1d(d.data() + y * nx + x, std::ptrdiff_t(nx * ny), int(nz), env);
    }
  });
  progress.update(1.0f);
  return d;
}

}  // namespace a3d
