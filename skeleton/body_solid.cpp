#include "skeleton/body_solid.h"

#include "engine/mesh_repair.h"
#include "engine/union_find.h"
#include "skeleton/parallel.h"
#include "skeleton/shape_frame.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace a3d {
namespace {

bool on_border(const VoxelGrid& grid, std::size_t i) {
  const glm::ivec3 c = grid.coordinates(i);
  return c.x == 0 || c.y == 0 || c.z == 0 || c.x + 1 == grid.size.x || c.y + 1 == grid.size.y ||
         c.z + 1 == grid.size.z;
}

// Sets every voxel within `radius` of the segment between the two voxel centres.
std::size_t fill_tube(SolidVoxels& solid, const glm::ivec3& a, const glm::ivec3& b, double radius) {
  const VoxelGrid& grid = solid.grid;
  const glm::dvec3 pa(a), pb(b), ab = pb - pa;
  const double length2 = glm::dot(ab, ab);
  const int reach = int(std::ceil(radius));
  const glm::ivec3 lo = glm::max(glm::min(a, b) - reach, glm::ivec3(1));
  const glm::ivec3 hi = glm::min(glm::max(a, b) + reach, grid.size - 2);
  std::size_t added = 0;
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        const glm::dvec3 p(x, y, z);
        const double t = length2 > 0.0 ? std::clamp(glm::dot(p - pa, ab) / length2, 0.0, 1.0) : 0.0;
        if (glm::length(p - (pa + t * ab)) > radius) continue;
        std::uint8_t& v = solid.inside[grid.index({x, y, z})];
        if (!v) {
          v = 1;
          ++added;
        }
      }
  solid.inside_count += added;
  return added;
}

}  // namespace

int automatic_resolution(double longest_extent, double volume, double area,
                         double voxels_per_radius) {
  const double radius = area > 0.0 ? 2.0 * volume / area : 0.0;
  if (!(radius > 0.0) || !(longest_extent > 0.0)) return kMaxResolution;
  const double voxels = voxels_per_radius * longest_extent / radius;
  return int(std::lround(std::clamp(voxels, double(kMinResolution), double(kMaxResolution))));
}

void connect_solid(SolidVoxels& solid, double bridge_radius, double speck_share,
                   ConnectReport* report) {
  ConnectReport local;
  ConnectReport& out = report ? *report : local;
  out = {};
  const VoxelGrid& grid = solid.grid;
  const auto step = neighbour_steps(grid.size);
  // Pieces: runs of inside voxels along x, joined where runs of neighbouring rows touch
  // (26-connected: overlapping or meeting at a corner). Four earlier rows of the eight around
  // a row cover every pair once.
  const int nx = grid.size.x, ny = grid.size.y, nz = grid.size.z;
  struct Run {
    int x0, x1;
  };
  std::vector<Run> runs;
  std::vector<std::size_t> row_start(std::size_t(ny) * std::size_t(nz) + 1, 0);
  for (std::size_t row = 0; row + 1 < row_start.size(); ++row) {
    row_start[row] = runs.size();
    const std::uint8_t* voxel = solid.inside.data() + row * std::size_t(nx);
    for (int x = 0; x < nx;) {
      if (!voxel[x]) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < nx && voxel[x]) ++x;
      runs.push_back({x0, x});
    }
  }
  row_start.back() = runs.size();
  UnionFind sets(runs.size());
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const std::size_t row = std::size_t(z) * std::size_t(ny) + std::size_t(y);
      for (const auto& [dy, dz] : {std::pair{-1, 0}, {-1, -1}, {0, -1}, {1, -1}}) {
        if (y + dy < 0 || y + dy >= ny || z + dz < 0) continue;
        const std::size_t other = std::size_t(z + dz) * std::size_t(ny) + std::size_t(y + dy);
        std::size_t j = row_start[other];
        for (std::size_t i = row_start[row]; i < row_start[row + 1]; ++i) {
          while (j < row_start[other + 1] && runs[j].x1 < runs[i].x0) ++j;  // ends before i - 1
          for (std::size_t k = j; k < row_start[other + 1] && runs[k].x0 <= runs[i].x1; ++k)
            sets.unite(std::uint32_t(i), std::uint32_t(k));
        }
      }
    }
  std::vector<int> piece_of_run(runs.size(), -1);
  std::vector<std::size_t> piece_size;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::uint32_t root = sets.find(std::uint32_t(i));
    if (piece_of_run[root] < 0) {
      piece_of_run[root] = int(piece_size.size());
      piece_size.push_back(0);
    }
    piece_of_run[i] = piece_of_run[root];
    piece_size[std::size_t(piece_of_run[i])] += std::size_t(runs[i].x1 - runs[i].x0);
  }
  out.pieces = int(piece_size.size());
  if (piece_size.size() < 2) return;
  std::vector<int> piece(grid.count(), -1);
  for (std::size_t row = 0; row + 1 < row_start.size(); ++row)
    for (std::size_t i = row_start[row]; i < row_start[row + 1]; ++i)
      std::fill(piece.begin() + std::ptrdiff_t(row * std::size_t(nx) + std::size_t(runs[i].x0)),
                piece.begin() + std::ptrdiff_t(row * std::size_t(nx) + std::size_t(runs[i].x1)),
                piece_of_run[i]);

  std::size_t largest = 0;
  for (std::size_t p = 1; p < piece_size.size(); ++p)
    if (piece_size[p] > piece_size[largest]) largest = p;
  const double speck = std::min(64.0, speck_share * double(solid.inside_count));
  std::vector<char> dropped(piece_size.size(), 0);
  for (std::size_t p = 0; p < piece_size.size(); ++p)
    if (p != largest && double(piece_size[p]) < speck) dropped[p] = 1;
  for (std::size_t i = 0; i < grid.count(); ++i)
    if (piece[i] >= 0 && dropped[std::size_t(piece[i])]) {
      solid.inside[i] = 0;
      piece[i] = -1;
      --solid.inside_count;
      ++out.speck_voxels;
    }

  // Every kept piece grows through the empty voxels at once, a layer a step; where two fronts
  // of pieces not yet joined meet, the two voxels they started from are bridged. Fronts meet in
  // order of the gap, so the bridges are (up to a voxel) the shortest that join everything.
  UnionFind joined(piece_size.size());
  std::size_t groups = 0;
  for (std::size_t p = 0; p < piece_size.size(); ++p) groups += !dropped[p];
  std::vector<std::uint32_t> origin(grid.count(), ~0u);
  std::vector<std::size_t> frontier;
  for (std::size_t i = 0; i < grid.count(); ++i)
    if (piece[i] >= 0) {
      origin[i] = std::uint32_t(i);
      frontier.push_back(i);
    }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bridges;
  while (groups > 1 && !frontier.empty()) {
    std::vector<std::size_t> next;
    for (std::size_t u : frontier) {
      if (on_border(grid, u)) continue;
      for (std::ptrdiff_t s : step) {
        const std::size_t w = std::size_t(std::ptrdiff_t(u) + s);
        if (piece[w] < 0) {
          piece[w] = piece[u];
          origin[w] = origin[u];
          next.push_back(w);
        } else if (piece[w] != piece[u] &&
                   joined.unite(std::uint32_t(piece[u]), std::uint32_t(piece[w]))) {
          bridges.push_back({origin[u], origin[w]});
          --groups;
        }
      }
    }
    frontier.swap(next);
  }
  for (const auto& [a, b] : bridges)
    fill_tube(solid, grid.coordinates(a), grid.coordinates(b), bridge_radius);
  out.bridges = int(bridges.size());
}

int body_resolution(const BodySolid& body, double voxels_per_radius) {
  double volume = 0.0, area = 0.0;
  for (std::size_t p = 0; p < body.parts.parts.size(); ++p)
    if (body.roles.roles[p] == PartRole::kBody) {
      volume += body.shapes[p].volume;
      area += body.shapes[p].area + body.shapes[p].cap_area;
    }
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const auto& t : body.body.triangles)
    for (int v : t) {
      const glm::dvec3 local = body.frame.to_local(glm::dvec3(body.body.positions[std::size_t(v)]));
      lo = glm::min(lo, local);
      hi = glm::max(hi, local);
    }
  const glm::dvec3 extent = body.body.triangles.empty() ? glm::dvec3(0.0) : hi - lo;
  return automatic_resolution(std::max({extent.x, extent.y, extent.z}), volume, area,
                              voxels_per_radius);
}

SolidVoxels voxelize_body(const BodySolid& body, int resolution, const Progress& progress,
                          unsigned threads) {
  ThreadTeam team(threads);
  SolidVoxels solid = voxelize_solid(body.body, make_voxel_grid(body.body, body.frame, resolution),
                                     progress, &team);
  connect_solid(solid);
  return solid;
}

BodySolid prepare_body_solid(const RawMesh& mesh, const BodySolidParams& params,
                             const Progress& progress) {
  BodySolid body;
  body.clean = clean_mesh(mesh, params.weld_tolerance);
  progress.step(0.05f);
  const RawMesh& clean = body.clean.mesh;
  ModelParts model = find_model_parts(clean, params.roles, params.contact_resolution,
                                      progress.sub(0.05f, 0.25f), params.threads);
  body.parts = std::move(model.parts);
  body.shapes = std::move(model.shapes);
  body.roles = std::move(model.roles);

  body.body.positions = clean.positions;
  bool open = false;
  int heaviest = -1;
  for (std::size_t p = 0; p < body.parts.parts.size(); ++p) {
    if (body.roles.roles[p] != PartRole::kBody) continue;
    open |= !body.parts.parts[p].closed();
    if (heaviest < 0 || body.shapes[p].volume > body.shapes[std::size_t(heaviest)].volume)
      heaviest = int(p);
    for (int f : body.parts.parts[p].triangles)
      body.body.triangles.push_back(clean.triangles[std::size_t(f)]);
  }
  // The handles of the heaviest part are the body's: clothes, belts and bracelets fused to it
  // add none an animator wants as loops (a torus belt has one, which the waist fills), and where
  // parts of a robot meet, their contacts close no real handle either.
  if (heaviest >= 0) body.genus = body.parts.parts[std::size_t(heaviest)].genus();
  // Nothing left to bound a solid (every face degenerate or a card's): the solid stays empty,
  // which the callers report as a mesh that encloses no volume.
  if (body.body.triangles.empty()) {
    progress.step(1.0f);
    return body;
  }
  // Holes are capped first: parity along rays through a hole is meaningless.
  if (open) body.body = cap_boundary_loops(body.body, &body.holes_capped);
  progress.step(0.27f);
  // One closed part is its own body: its frame is already known (the same triangles).
  body.frame = body.roles.body_parts() == 1 && !open && heaviest >= 0
                   ? body.shapes[std::size_t(heaviest)].frame
                   : compute_shape_frame(body.body, params.threads);
  body.resolution =
      params.resolution > 0 ? params.resolution : body_resolution(body, params.voxels_per_radius);
  const VoxelGrid grid = make_voxel_grid(body.body, body.frame, body.resolution);
  progress.step(0.3f);
  ThreadTeam team(params.threads);
  body.solid = voxelize_solid(body.body, grid, progress.sub(0.3f, 0.95f), &team);
  connect_solid(body.solid, 1.5, 1e-3, &body.connect);
  progress.step(1.0f);
  return body;
}

}  // namespace a3d
