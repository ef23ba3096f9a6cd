// Stage 1: solid voxelization from ray crossings along the three grid axes.
//
// For each axis, every triangle is rasterized into the voxel-centre columns its projection
// covers; each column's crossings, sorted by connected part and depth, fill the column part
// by part (winding number, or parity where a part's crossings do not cancel), and the parts
// add up to their union. A voxel then takes the majority over the axes whose column crossed
// the surface an even number of times (an odd count means the ray went through a hole).
// Where that leaves doubt on an open mesh (fewer than two such axes agree: rays through two
// holes are even but wrong), the generalized winding number decides; three axes alone left
// elephant-with-holes.off with dozens of spurious tunnels, more at every resolution. Last,
// background the grid border cannot reach through 6-connected background (cavities) becomes
// inside, and inside specks without one voxel that all three rays vouch for are dropped.
#include "engine/error.h"
#include "engine/mesh_queries.h"
#include "engine/union_find.h"
#include "skeleton/parallel.h"
#include "skeleton/same_position.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace a3d {
namespace {

// The vote code of a voxel while voxelizing: per axis, "parity says inside" and "this column
// crossed the surface an odd number of times".
constexpr std::uint8_t inside_bit(int axis) {
  return std::uint8_t(1u << (2 * axis));
}
constexpr std::uint8_t odd_bit(int axis) {
  return std::uint8_t(2u << (2 * axis));
}

// Rays run through voxel centres moved by these fixed, irrational fractions of a voxel (per
// grid coordinate), so vertices and edges of meshes built on round numbers (boxes,
// axis-aligned tubes) do not lie exactly on a ray. Exact hits that remain are settled by
// the tie rule in on_inner_side.
constexpr std::array<double, 3> kRayOffset = {4.1421356237309505e-5, 7.3205080756887729e-5,
                                              2.3606797749978970e-5};

struct Point2 {
  double u, v;
};

double orient(const Point2& p, const Point2& q, const Point2& s) {
  return (q.u - p.u) * (s.v - p.v) - (q.v - p.v) * (s.u - p.u);
}

// Whether s lies on the left of the directed edge from -> to. The determinant is always
// evaluated with the edge's endpoints in one canonical (lexicographic) order, so the two
// triangles sharing an edge compute the same number and, for a ray exactly on the edge, the
// zero is given to exactly one side (as if the ray were moved by an infinitesimal, fixed
// vector): a ray through an edge or vertex of a closed surface is counted once.
bool on_inner_side(const Point2& from, const Point2& to, const Point2& s) {
  const bool forward = from.u < to.u || (from.u == to.u && from.v < to.v);
  const double e = forward ? orient(from, to, s) : orient(to, from, s);
  return forward ? e >= 0.0 : e < 0.0;
}

struct Crossing {
  std::uint32_t column;
  float depth;        // along the ray axis, in voxel units (voxel k's centre at k)
  std::uint32_t tag;  // part << 1 | (1 if the surface faces +axis, seen from the ray)
};

// A ray axis and the two grid axes that index its columns: column = b * size[a] + a, so
// neighbouring columns of the y and z rays are neighbours in memory.
struct RayAxis {
  int axis, a, b;
};

RayAxis ray_axis(int axis) {
  return {axis, axis == 0 ? 1 : 0, axis == 2 ? 1 : 2};
}

int clamp_to_int(double x, int lo, int hi) {
  if (!(x >= lo)) return lo;  // also NaN
  if (x > hi) return hi;
  return int(x);
}

// Appends a crossing for every column whose (offset) centre the triangle's projection covers.
void rasterize_triangle(const std::array<glm::dvec3, 3>& corner, std::uint32_t part,
                        const RayAxis& ray, const glm::ivec3& size, std::vector<Crossing>& out) {
  std::array<Point2, 3> q;
  for (int k = 0; k < 3; ++k)
    q[std::size_t(k)] = {corner[std::size_t(k)][ray.a], corner[std::size_t(k)][ray.b]};
  // The columns the projection's box holds come first: on a fine mesh most triangles hold
  // none (1.3M triangles on a grid of 90), and leave before anything else is computed.
  const double da = kRayOffset[std::size_t(ray.a)], db = kRayOffset[std::size_t(ray.b)];
  const int na = size[ray.a], nb = size[ray.b];
  const double min_u = std::min({q[0].u, q[1].u, q[2].u}),
               max_u = std::max({q[0].u, q[1].u, q[2].u});
  const double min_v = std::min({q[0].v, q[1].v, q[2].v}),
               max_v = std::max({q[0].v, q[1].v, q[2].v});
  const int a0 = clamp_to_int(std::ceil(min_u - da), 0, na),
            a1 = clamp_to_int(std::floor(max_u - da), -1, na - 1);
  if (a0 > a1) return;
  const int b0 = clamp_to_int(std::ceil(min_v - db), 0, nb),
            b1 = clamp_to_int(std::floor(max_v - db), -1, nb - 1);
  if (b0 > b1) return;
  std::array<double, 3> depth;
  for (int k = 0; k < 3; ++k) depth[std::size_t(k)] = corner[std::size_t(k)][ray.axis];
  const double area = orient(q[0], q[1], q[2]);
  if (area == 0.0) return;  // seen edge-on: its neighbours' shared edges close the gap
  const std::uint32_t tag = part << 1 | (area > 0.0 ? 1u : 0u);
  if (area < 0.0) {
    std::swap(q[1], q[2]);
    std::swap(depth[1], depth[2]);
  }
  for (int ib = b0; ib <= b1; ++ib) {
    for (int ia = a0; ia <= a1; ++ia) {
      const Point2 s{ia + da, ib + db};
      if (!on_inner_side(q[0], q[1], s) || !on_inner_side(q[1], q[2], s) ||
          !on_inner_side(q[2], q[0], s))
        continue;
      // Barycentric interpolation; the weights are clamped so a ray that the tie rule let in
      // from just outside still gets a depth between the corners'.
      const double w0 = std::max(0.0, orient(q[1], q[2], s));
      const double w1 = std::max(0.0, orient(q[2], q[0], s));
      const double w2 = std::max(0.0, orient(q[0], q[1], s));
      const double sum = w0 + w1 + w2;
      const double d = sum > 0.0 ? (w0 * depth[0] + w1 * depth[1] + w2 * depth[2]) / sum
                                 : (depth[0] + depth[1] + depth[2]) / 3.0;
      out.push_back(
          {std::uint32_t(std::size_t(ib) * std::size_t(na) + std::size_t(ia)), float(d), tag});
    }
  }
}

// Crossings per column, sorted by part and then depth (compressed rows: column c owns
// entries offsets[c] .. offsets[c + 1] - 1).
struct ColumnCrossings {
  struct Entry {
    float depth;
    std::uint32_t tag;
  };
  std::vector<std::size_t> offsets;
  std::vector<Entry> entries;
};

// Of the triangles (slots of `triangles`), those whose projection's box along each axis holds
// a ray column, as rasterize_triangle judges it: one pass over the corners for the three
// axes, where on a fine mesh nearly every triangle holds none.
std::array<std::vector<std::uint32_t>, 3> triangles_reaching_columns(
    const std::vector<glm::dvec3>& corners_in_grid, const RawMesh& mesh,
    const std::vector<int>& triangles, const glm::ivec3& size, ThreadTeam& team) {
  std::vector<std::uint8_t> reach(triangles.size(), 0);
  team.for_range(triangles.size(), 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const auto& tri = mesh.triangles[std::size_t(triangles[i])];
      const glm::dvec3 &p = corners_in_grid[std::size_t(tri[0])],
                       &q = corners_in_grid[std::size_t(tri[1])],
                       &r = corners_in_grid[std::size_t(tri[2])];
      std::array<bool, 3> holds{};  // per grid coordinate: a column centre within the box
      for (int c = 0; c < 3; ++c) {
        const double d = kRayOffset[std::size_t(c)];
        const int n = size[c];
        holds[std::size_t(c)] =
            clamp_to_int(std::ceil(std::min({p[c], q[c], r[c]}) - d), 0, n) <=
            clamp_to_int(std::floor(std::max({p[c], q[c], r[c]}) - d), -1, n - 1);
      }
      std::uint8_t bits = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const RayAxis ray = ray_axis(axis);
        if (holds[std::size_t(ray.a)] && holds[std::size_t(ray.b)]) bits |= std::uint8_t(1 << axis);
      }
      reach[i] = bits;
    }
  });
  std::array<std::vector<std::uint32_t>, 3> out;
  for (std::size_t i = 0; i < reach.size(); ++i)
    for (int axis = 0; axis < 3; ++axis)
      if (reach[i] & (1 << axis)) out[std::size_t(axis)].push_back(std::uint32_t(i));
  return out;
}

ColumnCrossings crossings_along_axis(const std::vector<glm::dvec3>& corners_in_grid,
                                     const RawMesh& mesh, const std::vector<int>& triangles,
                                     const std::vector<std::uint32_t>& visit,
                                     const std::vector<std::uint32_t>& part, const RayAxis& ray,
                                     const glm::ivec3& size, ThreadTeam& team,
                                     const Progress& progress) {
  const ChunkPlan plan = team.plan(visit.size(), 1024);
  std::vector<std::vector<Crossing>> pieces(plan.chunks);
  team.run(plan, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    auto& out = pieces[chunk];
    out.reserve((end - begin) * 2);
    for (std::size_t j = begin; j < end; ++j) {
      if ((j - begin) % 512 == 0) progress.check();
      const std::size_t i = visit[j];
      const auto& tri = mesh.triangles[std::size_t(triangles[i])];
      rasterize_triangle(
          {corners_in_grid[std::size_t(tri[0])], corners_in_grid[std::size_t(tri[1])],
           corners_in_grid[std::size_t(tri[2])]},
          part[i], ray, size, out);
    }
  });
  // Counting sort by column; each column is then sorted by (part, depth, tag), so the result
  // does not depend on how the triangles were shared out.
  const std::size_t columns = std::size_t(size[ray.a]) * std::size_t(size[ray.b]);
  ColumnCrossings cc;
  cc.offsets.assign(columns + 1, 0);
  for (const auto& piece : pieces)
    for (const Crossing& c : piece) ++cc.offsets[c.column + 1];
  for (std::size_t c = 0; c < columns; ++c) cc.offsets[c + 1] += cc.offsets[c];
  cc.entries.resize(cc.offsets[columns]);
  std::vector<std::size_t> cursor(cc.offsets.begin(), cc.offsets.end() - 1);
  for (auto& piece : pieces) {
    for (const Crossing& c : piece) cc.entries[cursor[c.column]++] = {c.depth, c.tag};
    std::vector<Crossing>().swap(piece);
  }
  progress.check();
  team.for_range(columns, 2048, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c)
      std::sort(cc.entries.begin() + std::ptrdiff_t(cc.offsets[c]),
                cc.entries.begin() + std::ptrdiff_t(cc.offsets[c + 1]),
                [](const ColumnCrossings::Entry& x, const ColumnCrossings::Entry& y) {
                  if (x.tag >> 1 != y.tag >> 1) return x.tag >> 1 < y.tag >> 1;
                  if (x.depth != y.depth) return x.depth < y.depth;
                  return x.tag < y.tag;
                });
  });
  return cc;
}

// Whether some column of one part crossed the surface an odd number of times: the mesh has
// holes (or is not closed some other way).
bool has_odd_column(const ColumnCrossings& cc) {
  for (std::size_t c = 0; c + 1 < cc.offsets.size(); ++c)
    for (std::size_t first = cc.offsets[c], last; first < cc.offsets[c + 1]; first = last) {
      for (last = first;
           last < cc.offsets[c + 1] && cc.entries[last].tag >> 1 == cc.entries[first].tag >> 1;
           ++last) {
      }
      if ((last - first) % 2 == 1) return true;
    }
  return false;
}

// ORs the axis's inside and odd-column bits into `code`, one part at a time, so that parts
// add up to their union. Within a part, a column whose crossings cancel in orientation (as a
// closed, consistently oriented surface's do) is inside where the winding number is not 0:
// a part that passes through itself stays solid. Otherwise (flipped faces) the column is
// filled by parity, and an odd count also marks the column as crossing a hole. Different
// columns are different voxels, so chunks of columns are filled at the same time.
void fill_column_votes(const ColumnCrossings& cc, const RayAxis& ray, const glm::ivec3& size,
                       std::vector<std::uint8_t>& code, ThreadTeam& team,
                       const Progress& progress) {
  const std::array<std::size_t, 3> stride = {1, std::size_t(size.x),
                                             std::size_t(size.x) * std::size_t(size.y)};
  const std::size_t step = stride[std::size_t(ray.axis)];
  const int n = size[ray.axis];
  const std::size_t na = std::size_t(size[ray.a]);
  const std::uint8_t inside = inside_bit(ray.axis), odd = odd_bit(ray.axis);
  team.for_range(cc.offsets.size() - 1, 1024, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      if ((c - begin) % 1024 == 0) progress.check();
      std::uint8_t* column = code.data() + (c % na) * stride[std::size_t(ray.a)] +
                             (c / na) * stride[std::size_t(ray.b)];
      // Voxel k lies after crossing j when depth_j < k.
      auto fill = [&](float from, float to) {
        const int start = clamp_to_int(std::floor(from) + 1.0, 0, n);
        const int stop = clamp_to_int(std::floor(to), -1, n - 1);
        for (int k = start; k <= stop; ++k) column[std::size_t(k) * step] |= inside;
      };
      const auto* entry = cc.entries.data();
      for (std::size_t first = cc.offsets[c], last; first < cc.offsets[c + 1]; first = last) {
        int winding_total = 0;
        for (last = first;
             last < cc.offsets[c + 1] && entry[last].tag >> 1 == entry[first].tag >> 1; ++last)
          winding_total += entry[last].tag & 1 ? 1 : -1;
        const std::size_t count = last - first;
        if (count % 2 == 1) {
          for (int k = 0; k < n; ++k) column[std::size_t(k) * step] |= odd;
          fill(entry[last - 1].depth, float(n));
        }
        if (winding_total == 0) {
          int winding = 0;
          float entered = 0.0f;
          for (std::size_t j = first; j < last; ++j) {
            if (winding == 0) entered = entry[j].depth;
            winding += entry[j].tag & 1 ? 1 : -1;
            if (winding == 0) fill(entered, entry[j].depth);
          }
        } else {
          for (std::size_t j = first; j + 1 < last; j += 2)
            fill(entry[j].depth, entry[j + 1].depth);
        }
      }
    }
  });
}

// The verdict for every vote code: majority over the axes with an even column; all three
// axes when none is even or the even ones split 1:1. Where fewer than two even axes agree,
// the verdict is kDoubtful and the winding number replaces it. kCertain: all three axes even
// and saying inside, the voxels that vouch for their component (see resolve_inside).
constexpr std::uint8_t kOutside = 0, kInside = 1, kCertain = 2;
constexpr std::uint8_t kDoubtful = 4;

std::array<std::uint8_t, 64> verdict_table() {
  std::array<std::uint8_t, 64> table{};
  for (unsigned code = 0; code < 64; ++code) {
    int votes = 0, voters = 0, all_votes = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const bool in = code & inside_bit(axis);
      all_votes += in;
      if (!(code & odd_bit(axis))) {
        ++voters;
        votes += in;
      }
    }
    const bool decided = voters > 0 && 2 * votes != voters;
    const bool inside = decided ? 2 * votes > voters : 2 * all_votes > 3;
    const bool agreed = voters >= 2 && (votes == 0 || votes == voters);
    const bool certain = voters == 3 && votes == 3;
    table[code] = std::uint8_t((!inside   ? kOutside
                                : certain ? kCertain
                                          : kInside) |
                               (agreed ? 0 : kDoubtful));
  }
  return table;
}

struct Run {
  int x0, x1;            // voxels x0 .. x1 - 1 of one row
  bool certain = false;  // (inside runs) holds a kCertain voxel
};

// Runs along x of inside (or of outside) voxels, row by row (row = z * size.y + y): run i of
// row r is runs[offsets[r] + i], sorted by x.
struct RowRuns {
  std::vector<std::size_t> offsets;
  std::vector<Run> runs;
  std::vector<std::uint32_t> row;  // per run (a binary search over offsets was a hot spot)
  std::size_t row_of(std::size_t run) const { return row[run]; }
};

RowRuns runs_of(const std::vector<std::uint8_t>& voxel, std::size_t nx, std::size_t rows,
                bool inside, ThreadTeam& team, const Progress& progress) {
  RowRuns rr;
  rr.offsets.assign(rows + 1, 0);
  team.for_range(rows, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      if ((r - begin) % 256 == 0) progress.check();
      const std::uint8_t* row = voxel.data() + r * nx;
      // A run starts where a voxel is in and the one before it is not; written without a
      // carried `previous` so that the loop vectorises.
      std::size_t count = nx > 0 && (row[0] != kOutside) == inside;
      for (std::size_t x = 1; x < nx; ++x)
        count += ((row[x] != kOutside) == inside) & ((row[x - 1] != kOutside) != inside);
      rr.offsets[r + 1] = count;
    }
  });
  for (std::size_t r = 0; r < rows; ++r) rr.offsets[r + 1] += rr.offsets[r];
  rr.runs.resize(rr.offsets[rows]);
  rr.row.resize(rr.offsets[rows]);
  team.for_range(rows, 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      const std::uint8_t* row = voxel.data() + r * nx;
      std::size_t out = rr.offsets[r];
      std::fill(rr.row.begin() + std::ptrdiff_t(out),
                rr.row.begin() + std::ptrdiff_t(rr.offsets[r + 1]), std::uint32_t(r));
      for (std::size_t x = 0; x < nx;) {
        if ((row[x] != kOutside) != inside) {
          ++x;
          continue;
        }
        Run run{int(x), 0};
        for (; x < nx && (row[x] != kOutside) == inside; ++x) run.certain |= row[x] == kCertain;
        run.x1 = int(x);
        rr.runs[out++] = run;
      }
    }
  });
  return rr;
}

// Marks every run connected to a seed, by breadth-first search over runs: 6-connected
// (rows y +- 1 and z +- 1, overlapping in x) or 26-connected (all 8 neighbouring rows, touching
// in x, diagonals included).
std::vector<std::uint8_t> reach_runs(const RowRuns& rr, std::vector<std::size_t> queue,
                                     const glm::ivec3& size, bool connect26,
                                     const Progress& progress) {
  const std::size_t ny = std::size_t(size.y), nz = std::size_t(size.z);
  const int slack = connect26 ? 1 : 0;
  std::vector<std::uint8_t> reached(rr.runs.size(), 0);
  for (std::size_t run : queue) reached[run] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    if (head % 4096 == 0) progress.check();
    const std::size_t run = queue[head];
    const std::size_t r = rr.row_of(run);
    const std::size_t y = r % ny, z = r / ny;
    const Run span = rr.runs[run];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy) {
        if ((dy == 0 && dz == 0) || (!connect26 && dy != 0 && dz != 0)) continue;
        if ((dy < 0 && y == 0) || (dy > 0 && y + 1 == ny) || (dz < 0 && z == 0) ||
            (dz > 0 && z + 1 == nz))
          continue;
        const std::size_t other = std::size_t(std::ptrdiff_t(r) + dz * std::ptrdiff_t(ny) + dy);
        const auto first = rr.runs.begin() + std::ptrdiff_t(rr.offsets[other]);
        const auto last = rr.runs.begin() + std::ptrdiff_t(rr.offsets[other + 1]);
        // Sorted, disjoint runs: from the first that ends at or after span.x0 - slack.
        auto it = std::upper_bound(first, last, span.x0 - slack,
                                   [](int x, const Run& s) { return x < s.x1; });
        for (; it != last && it->x0 < span.x1 + slack; ++it) {
          const std::size_t next = std::size_t(it - rr.runs.begin());
          if (reached[next]) continue;
          reached[next] = 1;
          queue.push_back(next);
        }
      }
  }
  return reached;
}

// Turns vote codes into inside bytes, fills every background voxel that the grid border
// cannot reach through 6-connected background, and drops inside components without a single
// certain voxel: those are made only of votes through holes or winding numbers near them (a
// closed part always has voxels all three of whose rays agree), stray specks beside an open
// mesh.
void resolve_inside(SolidVoxels& solid, bool open_surface, const std::vector<glm::dvec3>& corners,
                    const RawMesh& mesh, const std::vector<int>& triangles, ThreadTeam& team,
                    const Progress& progress) {
  const glm::ivec3 size = solid.grid.size;
  const std::size_t nx = std::size_t(size.x), ny = std::size_t(size.y), nz = std::size_t(size.z);
  const std::size_t rows = ny * nz;
  std::vector<std::uint8_t>& voxel = solid.inside;

  const auto table = verdict_table();
  const ChunkPlan plan = team.plan(voxel.size(), std::size_t(1) << 16);
  std::vector<std::vector<std::size_t>> doubtful(plan.chunks);
  team.run(plan, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if ((i - begin) % (std::size_t(1) << 16) == 0) progress.check();
      const std::uint8_t verdict = table[voxel[i] & 63u];
      if ((verdict & kDoubtful) && open_surface) doubtful[chunk].push_back(i);
      voxel[i] = verdict & ~kDoubtful;
    }
  });
  std::vector<std::size_t> doubts;
  for (auto& d : doubtful) doubts.insert(doubts.end(), d.begin(), d.end());
  if (!doubts.empty()) {
    // Only a mesh with holes (some column crossed it an odd number of times) pays for this: on
    // a closed one, the rare split vote (a voxel centre within rounding of the surface) is
    // settled by the majority.
    const WindingNumberTree winding(corners, mesh, triangles);
    team.for_range(doubts.size(), 256, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        if ((k - begin) % 256 == 0) progress.check();
        const std::size_t i = doubts[k];
        const glm::ivec3 v = solid.grid.coordinates(i);
        voxel[i] = winding.at(glm::dvec3(v)) > 0.5 ? kInside : kOutside;
      }
    });
  }
  progress.update(0.8f);

  {
    const RowRuns outside = runs_of(voxel, nx, rows, false, team, progress);
    std::vector<std::size_t> seeds;
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t y = r % ny, z = r / ny;
      const bool border_row = y == 0 || z == 0 || y + 1 == ny || z + 1 == nz;
      for (std::size_t i = outside.offsets[r]; i < outside.offsets[r + 1]; ++i)
        if (border_row || outside.runs[i].x0 == 0 || std::size_t(outside.runs[i].x1) == nx)
          seeds.push_back(i);
    }
    const auto reached = reach_runs(outside, std::move(seeds), size, false, progress);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t i = outside.offsets[r]; i < outside.offsets[r + 1]; ++i) {
        if (reached[i]) continue;
        const Run& run = outside.runs[i];
        std::fill(voxel.begin() + std::ptrdiff_t(r * nx + std::size_t(run.x0)),
                  voxel.begin() + std::ptrdiff_t(r * nx + std::size_t(run.x1)), kInside);
        solid.cavity_voxels_filled += std::size_t(run.x1 - run.x0);
      }
  }
  progress.update(0.9f);

  const RowRuns inside = runs_of(voxel, nx, rows, true, team, progress);
  std::vector<std::size_t> seeds;
  for (std::size_t i = 0; i < inside.runs.size(); ++i)
    if (inside.runs[i].certain) seeds.push_back(i);
  const auto reached = reach_runs(inside, std::move(seeds), size, true, progress);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t i = inside.offsets[r]; i < inside.offsets[r + 1]; ++i) {
      const Run& run = inside.runs[i];
      const auto first = voxel.begin() + std::ptrdiff_t(r * nx + std::size_t(run.x0));
      const auto last = voxel.begin() + std::ptrdiff_t(r * nx + std::size_t(run.x1));
      const std::size_t length = std::size_t(run.x1 - run.x0);
      if (reached[i]) {
        std::fill(first, last, std::uint8_t(1));
        solid.inside_count += length;
      } else {
        std::fill(first, last, std::uint8_t(0));
        solid.stray_voxels_dropped += length;
      }
    }
}

// Which connected part each triangle belongs to: triangles are connected through corners at
// the same position (whether or not they share the vertex), so a triangle soup with repeated
// vertices is one part, and separate shells that merely overlap are separate parts. Parts are
// numbered in order of their first triangle.
std::vector<std::uint32_t> connected_parts(const RawMesh& mesh, const std::vector<int>& triangles,
                                           const std::vector<int>& by_position) {
  UnionFind sets(mesh.positions.size());
  for (int t : triangles) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    for (int k = 1; k < 3; ++k)
      sets.unite(std::uint32_t(by_position[std::size_t(tri[0])]),
                 std::uint32_t(by_position[std::size_t(tri[std::size_t(k)])]));
  }
  std::vector<std::uint32_t> number(mesh.positions.size(), ~0u);
  std::vector<std::uint32_t> part(triangles.size());
  std::uint32_t parts = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const std::uint32_t root = sets.find(
        std::uint32_t(by_position[std::size_t(mesh.triangles[std::size_t(triangles[i])][0])]));
    if (number[root] == ~0u) number[root] = parts++;
    part[i] = number[root];
  }
  return part;
}

}  // namespace

VoxelSurface voxel_surface(const RawMesh& mesh) {
  VoxelSurface surface;
  surface.mesh = &mesh;
  // Which vertices share a position, found once for the triangles and their parts.
  const std::vector<int> same_position = same_position_vertices(mesh);
  surface.triangles = distinct_triangles(mesh, same_position);
  surface.parts = connected_parts(mesh, surface.triangles, same_position);
  return surface;
}

SolidVoxels voxelize_solid(const VoxelSurface& surface, const VoxelGrid& grid,
                           const Progress& progress, ThreadTeam* shared_team) {
  progress.check();
  if (grid.size.x < 1 || grid.size.y < 1 || grid.size.z < 1 || !(grid.voxel_size > 0.0))
    throw Error(ErrorKind::kInternal, "voxelize_solid: empty voxel grid");
  for (int a = 0; a < 3; ++a)
    if (std::size_t(grid.size[(a + 1) % 3]) * std::size_t(grid.size[(a + 2) % 3]) >= (1ull << 32))
      throw Error(ErrorKind::kBadInput, "voxelize_solid: voxel grid too large");
  const RawMesh& mesh = *surface.mesh;

  std::optional<ThreadTeam> own_team;
  ThreadTeam& team = shared_team ? *shared_team : own_team.emplace();
  // Corners in grid units (voxel centres at integers), computed once so that every triangle
  // sharing a vertex sees bit-identical coordinates.
  std::vector<glm::dvec3> corners(mesh.positions.size());
  team.for_range(corners.size(), 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      corners[i] =
          (grid.frame.to_local(glm::dvec3(mesh.positions[i])) - grid.local_min) / grid.voxel_size -
          0.5;
  });

  // The triangles some ray of the grid can cross: along some axis, the projection's box
  // overlaps the columns' centres (0 .. size - 1, moved by under a voxel). Along a ray, the
  // crossings outside the grid count too (where the ray enters the body), so the depth range
  // does not matter.
  std::vector<int> reaching;
  std::vector<std::uint32_t> reaching_parts;
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const auto& tri = mesh.triangles[std::size_t(surface.triangles[i])];
    glm::dvec3 lo = corners[std::size_t(tri[0])], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = glm::min(lo, corners[std::size_t(tri[std::size_t(k)])]);
      hi = glm::max(hi, corners[std::size_t(tri[std::size_t(k)])]);
    }
    int overlapping = 0;
    for (int a = 0; a < 3; ++a) overlapping += hi[a] >= -1.0 && lo[a] <= double(grid.size[a]);
    if (overlapping < 2) continue;
    reaching.push_back(surface.triangles[i]);
    reaching_parts.push_back(surface.parts[i]);
  }
  progress.check();

  SolidVoxels solid;
  solid.grid = grid;
  bool open_surface = false;
  solid.inside.assign(grid.count(), 0);
  const auto columns = triangles_reaching_columns(corners, mesh, reaching, grid.size, team);
  for (int axis = 0; axis < 3; ++axis) {
    const RayAxis ray = ray_axis(axis);
    const ColumnCrossings cc =
        crossings_along_axis(corners, mesh, reaching, columns[std::size_t(axis)], reaching_parts,
                             ray, grid.size, team, progress);
    progress.update(0.25f * float(axis) + 0.15f);
    fill_column_votes(cc, ray, grid.size, solid.inside, team, progress);
    open_surface = open_surface || has_odd_column(cc);
    progress.update(0.25f * float(axis + 1));
  }
  // The winding number is the whole surface's, where far triangles add to it too.
  resolve_inside(solid, open_surface, corners, mesh, surface.triangles, team, progress);
  progress.update(1.0f);
  return solid;
}

SolidVoxels voxelize_solid(const RawMesh& mesh, const VoxelGrid& grid, const Progress& progress,
                           ThreadTeam* shared_team) {
  return voxelize_solid(voxel_surface(mesh), grid, progress, shared_team);
}

}  // namespace a3d
