#include "skeleton/part_roles.h"

#include "engine/error.h"
#include "engine/mesh_queries.h"
#include "engine/mesh_repair.h"
#include "engine/union_find.h"
#include "skeleton/parallel.h"
#include "skeleton/shape_frame.h"
#include "skeleton/voxel_grid.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <map>
#include <numeric>
#include <stdexcept>

namespace a3d {
namespace {

// Shape kinds (measure_part_shapes): a stick is at least this many times as long as it is
// wide, a plate this many times as wide as it is thick.
constexpr double kStickRatio = 0.15;
constexpr double kPlateRatio = 0.2;
// An open part whose capped holes would add more than this share of its area is a sheet.
constexpr double kCardCapShare = 0.6;
// Held sticks: a contact nearer the middle than this share of the length from it; a holder at
// least this many times thicker.
constexpr double kHeldMiddle = 0.35;
constexpr double kHolderRatio = 3.0;
// One-sided plates: the share of the other parts' vertices allowed on the plate's far side.
constexpr double kOneSidedSlack = 0.03;
// Detached groups this much lighter than the body are accessories, heavier ones props.
constexpr double kDetachedAccessoryShare = 0.1;

// The part as a mesh of its own: its triangles over the vertices they use.
// `index` is scratch, one entry per mesh vertex, -1 on entry and on return.
RawMesh part_mesh(const RawMesh& mesh, const MeshPart& part, std::vector<int>& index) {
  RawMesh out;
  out.triangles.reserve(part.triangles.size());
  for (int f : part.triangles) {
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[std::size_t(f)][std::size_t(k)];
      int& slot = index[std::size_t(v)];
      if (slot < 0) {
        slot = int(out.positions.size());
        out.positions.push_back(mesh.positions[std::size_t(v)]);
      }
      t[std::size_t(k)] = slot;
    }
    out.triangles.push_back(t);
  }
  for (const auto& t : part.triangles)
    for (int v : mesh.triangles[std::size_t(t)]) index[std::size_t(v)] = -1;
  return out;
}

double mesh_area(const RawMesh& mesh) {
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[std::size_t(t[0])]), b(mesh.positions[std::size_t(t[1])]),
        c(mesh.positions[std::size_t(t[2])]);
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  return area;
}

double mesh_signed_volume(const RawMesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[std::size_t(t[0])]), b(mesh.positions[std::size_t(t[1])]),
        c(mesh.positions[std::size_t(t[2])]);
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return volume;
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, share >= 0.1 ? "%.0f %%" : "%.2g %%", 100.0 * share);
  return text;
}

}  // namespace

const char* part_shape_name(PartShapeKind kind) {
  switch (kind) {
    case PartShapeKind::kCard:
      return "card";
    case PartShapeKind::kStick:
      return "stick";
    case PartShapeKind::kPlate:
      return "plate";
    case PartShapeKind::kBlob:
      break;
  }
  return "blob";
}

const char* part_role_name(PartRole role) {
  switch (role) {
    case PartRole::kBody:
      return "body";
    case PartRole::kAccessory:
      return "accessory";
    case PartRole::kProp:
      break;
  }
  return "prop";
}

int PartRoles::body_parts() const {
  return int(std::count(roles.begin(), roles.end(), PartRole::kBody));
}

std::vector<PartShape> measure_part_shapes(const RawMesh& mesh, const MeshParts& parts,
                                           unsigned threads) {
  std::vector<PartShape> shapes(parts.parts.size());
  std::vector<int> index(mesh.positions.size(), -1);
  for (std::size_t p = 0; p < parts.parts.size(); ++p) {
    const MeshPart& part = parts.parts[p];
    PartShape& shape = shapes[p];
    const RawMesh own = part_mesh(mesh, part, index);
    shape.area = part.area;
    if (part.closed()) {
      shape.volume = std::abs(part.signed_volume);
    } else {
      const RawMesh capped = cap_boundary_loops(own);
      shape.cap_area = mesh_area(capped) - part.area;
      shape.volume = std::abs(mesh_signed_volume(capped));
    }
    shape.frame = compute_shape_frame(own, threads);
    const ShapeFrame& frame = shape.frame;
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::vec3& p3 : own.positions) {
      const glm::dvec3 local = frame.to_local(glm::dvec3(p3));
      lo = glm::min(lo, local);
      hi = glm::max(hi, local);
    }
    const glm::dvec3 extent = own.positions.empty() ? glm::dvec3(0.0) : hi - lo;
    std::array<int, 3> order = {0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return extent[a] > extent[b]; });
    for (int k = 0; k < 3; ++k) {
      shape.axes[k] = frame.axes[order[std::size_t(k)]];
      shape.extent[k] = extent[order[std::size_t(k)]];
    }
    // The middle of its box, not its centroid: where "the middle of a stick" is.
    shape.centre = frame.to_world(0.5 * (lo + hi));
    shape.radius = shape.area > 0.0 ? 2.0 * shape.volume / shape.area : 0.0;
    const bool sheet = !part.closed() && shape.cap_area > kCardCapShare * shape.area;
    if (sheet || !(shape.radius > 1e-3 * shape.extent[0])) {
      shape.kind = PartShapeKind::kCard;
      shape.volume = 0.0;
      shape.radius = 0.0;
    } else if (shape.extent[1] < kStickRatio * shape.extent[0]) {
      shape.kind = PartShapeKind::kStick;
    } else if (shape.extent[2] < kPlateRatio * shape.extent[1]) {
      shape.kind = PartShapeKind::kPlate;
    }
  }
  return shapes;
}

PartContacts find_part_contacts(const RawMesh& mesh, const MeshParts& parts,
                                const std::vector<PartShape>& shapes, int resolution,
                                double max_gap, const Progress& progress, unsigned threads) {
  PartContacts contacts;
  contacts.points.resize(parts.parts.size());
  if (parts.parts.size() < 2) return contacts;
  const ShapeFrame frame = compute_shape_frame(mesh, threads);
  VoxelGrid grid = make_voxel_grid(mesh, frame, resolution);
  const int gap_voxels = std::clamp(int(std::ceil(max_gap / grid.voxel_size)), 0, 12);
  grid = make_voxel_grid(mesh, frame, resolution, 2 + gap_voxels);
  contacts.voxel_size = grid.voxel_size;
  auto to_grid = [&](const glm::vec3& p) {
    return (grid.frame.to_local(glm::dvec3(p)) - grid.local_min) / grid.voxel_size - 0.5;
  };

  // Every part's voxels: those its surface passes through, and the solid of a part that
  // encloses volume (teeth inside a head touch it only through the head's solid).
  std::vector<std::vector<std::uint32_t>> occupied(parts.parts.size());
  ThreadTeam team(threads);
  team.run(team.plan(parts.parts.size(), 1), [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<int> index(mesh.positions.size(), -1);
    for (std::size_t p = begin; p < end; ++p) {
      progress.check();
      const MeshPart& part = parts.parts[p];
      auto& out = occupied[p];
      glm::ivec3 lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());
      for (int f : part.triangles) {
        std::array<glm::dvec3, 3> g;
        for (int k = 0; k < 3; ++k)
          g[std::size_t(k)] =
              to_grid(mesh.positions[std::size_t(mesh.triangles[std::size_t(f)][std::size_t(k)])]);
        glm::ivec3 first, last;
        for (int a = 0; a < 3; ++a) {
          first[a] = std::clamp(int(std::floor(std::min({g[0][a], g[1][a], g[2][a]}) + 0.5)), 0,
                                grid.size[a] - 1);
          last[a] = std::clamp(int(std::floor(std::max({g[0][a], g[1][a], g[2][a]}) + 0.5)), 0,
                               grid.size[a] - 1);
        }
        lo = glm::min(lo, first);
        hi = glm::max(hi, last);
        if (first == last) {  // most triangles of a detailed model: within one voxel
          out.push_back(std::uint32_t(grid.index(first)));
          continue;
        }
        for (int z = first.z; z <= last.z; ++z)
          for (int y = first.y; y <= last.y; ++y)
            for (int x = first.x; x <= last.x; ++x) {
              const glm::dvec3 c(x, y, z);
              if (triangle_meets_cube({g[0] - c, g[1] - c, g[2] - c}, 0.5))
                out.push_back(std::uint32_t(grid.index({x, y, z})));
            }
      }
      if (shapes[p].kind != PartShapeKind::kCard && lo.x <= hi.x) {
        RawMesh own = part_mesh(mesh, part, index);
        if (!part.closed()) own = cap_boundary_loops(own);
        const glm::ivec3 first = lo - 2, size = hi - lo + 5;
        ThreadTeam alone(1);
        const SolidVoxels solid =
            voxelize_solid(own, sub_grid(grid, first, size), progress, &alone);
        for (std::size_t i = 0; i < solid.inside.size(); ++i) {
          if (!solid.inside[i]) continue;
          const glm::ivec3 v = first + solid.grid.coordinates(i);
          if (grid.contains(v)) out.push_back(std::uint32_t(grid.index(v)));
        }
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    }
  });
  progress.update(0.6f);

  std::map<std::pair<int, int>, double> gaps;
  std::vector<std::vector<std::uint32_t>> meeting(parts.parts.size());  // voxels, per part
  auto meet = [&](int a, int b, double gap, std::uint32_t voxel_a, std::uint32_t voxel_b) {
    if (a == b) return;
    const auto key = std::minmax(a, b);
    const auto [it, added] = gaps.emplace(key, gap);
    if (!added) it->second = std::min(it->second, gap);
    if (shapes[std::size_t(b)].kind != PartShapeKind::kCard)
      meeting[std::size_t(a)].push_back(voxel_a);
    if (shapes[std::size_t(a)].kind != PartShapeKind::kCard)
      meeting[std::size_t(b)].push_back(voxel_b);
  };

  std::vector<int> label(grid.count(), -1);
  std::vector<std::uint8_t> distance(grid.count(), 0);
  std::vector<std::uint32_t> frontier;
  for (std::size_t p = 0; p < parts.parts.size(); ++p)
    for (std::uint32_t v : occupied[p]) {
      if (label[v] < 0) {
        label[v] = int(p);
        frontier.push_back(v);
      } else {
        meet(label[v], int(p), 0.0, v, v);
      }
    }
  // Breadth first from every part at once through empty voxels: fronts of two parts that meet
  // within the allowed gap are a contact across it.
  const std::array<std::ptrdiff_t, 26> step = neighbour_steps(grid.size);
  for (int layer = 0; !frontier.empty(); ++layer) {
    progress.check();
    std::vector<std::uint32_t> next;
    for (std::uint32_t u : frontier) {
      const glm::ivec3 cu = grid.coordinates(u);
      if (cu.x == 0 || cu.y == 0 || cu.z == 0 || cu.x + 1 == grid.size.x ||
          cu.y + 1 == grid.size.y || cu.z + 1 == grid.size.z)
        continue;
      for (std::ptrdiff_t s : step) {
        const std::uint32_t w = std::uint32_t(std::ptrdiff_t(u) + s);
        if (label[w] >= 0) {
          if (label[w] != label[u])
            meet(label[u], label[w], double(distance[u] + distance[w]) * grid.voxel_size, u, w);
        } else if (layer < gap_voxels) {
          label[w] = label[u];
          distance[w] = std::uint8_t(layer + 1);
          next.push_back(w);
        }
      }
    }
    frontier.swap(next);
  }

  for (const auto& [key, gap] : gaps)
    if (gap <= max_gap) contacts.pairs.push_back({key.first, key.second, gap});
  for (std::size_t p = 0; p < parts.parts.size(); ++p) {
    auto& voxels = meeting[p];
    std::sort(voxels.begin(), voxels.end());
    voxels.erase(std::unique(voxels.begin(), voxels.end()), voxels.end());
    for (std::uint32_t v : voxels)
      contacts.points[p].push_back(grid.center_world(grid.coordinates(v)));
  }
  progress.update(1.0f);
  return contacts;
}

PartRoles assign_part_roles(const RawMesh& mesh, const MeshParts& parts,
                            const std::vector<PartShape>& shapes, const PartContacts& contacts,
                            const PartRoleParams& params) {
  const int n = int(parts.parts.size());
  PartRoles out;
  out.roles.assign(std::size_t(n), PartRole::kAccessory);
  out.reasons.assign(std::size_t(n), "");
  for (int p : params.body)
    if (p < 0 || p >= n)
      throw Error(ErrorKind::kUsage, "there is no part " + std::to_string(p) + " (the model has " +
                                         std::to_string(n) + (n == 1 ? " part" : " parts") +
                                         ", numbered from 0)");
  // A damaged file can lose every face to the clean-up (one coordinate of 1e37 makes every
  // other face degenerate beside the model's size): no parts, no roles, and nothing below may
  // pick part 0 as the body.
  if (n == 0) return out;
  if (shapes.size() != std::size_t(n) || contacts.points.size() != std::size_t(n))
    throw Error(ErrorKind::kInternal, "assign_part_roles: " + std::to_string(shapes.size()) +
                                          " shapes and " + std::to_string(contacts.points.size()) +
                                          " contact lists for " + std::to_string(n) + " parts");
  auto solid = [&](int p) { return shapes[std::size_t(p)].kind != PartShapeKind::kCard; };
  auto volume = [&](int p) { return shapes[std::size_t(p)].volume; };

  // Contacts that join body parts: overlapping or touching, or a gap narrower than the thinner
  // of the two, the local limb radius.
  std::vector<std::vector<std::pair<int, double>>> touching(static_cast<std::size_t>(n));
  for (const PartContact& c : contacts.pairs) {
    if (!solid(c.a) || !solid(c.b)) continue;
    const double allowed =
        std::min(shapes[std::size_t(c.a)].radius, shapes[std::size_t(c.b)].radius);
    if (c.gap > allowed) continue;
    touching[std::size_t(c.a)].push_back({c.b, c.gap});
    touching[std::size_t(c.b)].push_back({c.a, c.gap});
  }

  // Props: held sticks and one-sided plates.
  std::vector<char> prop(std::size_t(n), 0);
  for (int p = 0; p < n; ++p) {
    const PartShape& s = shapes[std::size_t(p)];
    if (s.kind == PartShapeKind::kStick) {
      bool held_in_middle = false;
      for (const glm::dvec3& point : contacts.points[std::size_t(p)]) {
        const double t = glm::dot(point - s.centre, s.axes[0]) / std::max(s.extent[0], 1e-300);
        held_in_middle |= std::abs(t) < kHeldMiddle;
      }
      bool thick_holder = false;
      for (const auto& [q, gap] : touching[std::size_t(p)])
        thick_holder |= shapes[std::size_t(q)].radius > kHolderRatio * s.radius;
      if (held_in_middle) {
        prop[std::size_t(p)] = 1;
        out.reasons[std::size_t(p)] = "a stick held along its middle (a spear, a staff)";
      } else if (thick_holder) {
        prop[std::size_t(p)] = 1;
        out.reasons[std::size_t(p)] = "a stick held by a part over three times as thick (a sword)";
      }
    } else if (s.kind == PartShapeKind::kPlate) {
      std::size_t near_side = 0, far_side = 0;
      for (int q = 0; q < n; ++q) {
        if (q == p || !solid(q)) continue;
        const MeshPart& other = parts.parts[std::size_t(q)];
        for (int f : other.triangles)
          for (int v : mesh.triangles[std::size_t(f)]) {
            const double d =
                glm::dot(glm::dvec3(mesh.positions[std::size_t(v)]) - s.centre, s.axes[2]);
            if (d > 0.5 * s.extent[2]) ++near_side;
            if (d < -0.5 * s.extent[2]) ++far_side;
          }
      }
      const std::size_t total = near_side + far_side;
      if (total > 0 && double(std::min(near_side, far_side)) < kOneSidedSlack * double(total)) {
        prop[std::size_t(p)] = 1;
        out.reasons[std::size_t(p)] =
            "a plate with the rest of the model on one side (a base, a shield)";
      }
    }
  }

  std::vector<char> body(std::size_t(n), 0);
  if (!params.body.empty()) {
    for (int p : params.body) {
      body[std::size_t(p)] = 1;
      out.reasons[std::size_t(p)] = "chosen by the user";
    }
  } else {
    // Groups of solid, non-prop parts joined by contacts; the heaviest is the body.
    UnionFind groups{std::size_t(n)};
    for (int p = 0; p < n; ++p)
      if (solid(p) && !prop[std::size_t(p)])
        for (const auto& [q, gap] : touching[std::size_t(p)])
          if (!prop[std::size_t(q)]) groups.unite(std::uint32_t(p), std::uint32_t(q));
    std::vector<double> group_volume(std::size_t(n), 0.0);
    for (int p = 0; p < n; ++p)
      if (solid(p) && !prop[std::size_t(p)])
        group_volume[groups.find(std::uint32_t(p))] += volume(p);
    int best = -1;
    for (int g = 0; g < n; ++g)
      if (group_volume[std::size_t(g)] > 0.0 &&
          (best < 0 || group_volume[std::size_t(g)] > group_volume[std::size_t(best)]))
        best = g;
    if (best < 0) {
      // Nothing but props and cards: the heaviest solid part is the body after all.
      for (int p = 0; p < n; ++p)
        if (solid(p) && (best < 0 || volume(p) > volume(best))) best = p;
      if (best < 0) best = 0;  // cards only: nothing encloses volume; the rig will say so
      prop[std::size_t(best)] = 0;
      body[std::size_t(best)] = 1;
      out.reasons[std::size_t(best)] = "the heaviest part (nothing else could be the body)";
    } else {
      std::vector<int> members;
      double body_volume = 0.0;
      for (int p = 0; p < n; ++p)
        if (solid(p) && !prop[std::size_t(p)] && int(groups.find(std::uint32_t(p))) == best) {
          members.push_back(p);
          body_volume += volume(p);
        }
      // Small parts are accessories unless they link larger ones.
      const double small = params.accessory_volume * body_volume;
      std::vector<char> large(std::size_t(n), 0);
      bool any_large = false;
      for (int p : members) {
        large[std::size_t(p)] = volume(p) >= small;
        any_large = any_large || large[std::size_t(p)];
      }
      if (!any_large)
        for (int p : members) large[std::size_t(p)] = 1;
      for (bool changed = true; changed;) {
        changed = false;
        UnionFind big{std::size_t(n)}, little{std::size_t(n)};
        for (int p : members)
          for (const auto& [q, gap] : touching[std::size_t(p)]) {
            if (large[std::size_t(p)] && large[std::size_t(q)])
              big.unite(std::uint32_t(p), std::uint32_t(q));
            if (!large[std::size_t(p)] && !large[std::size_t(q)] && !prop[std::size_t(q)])
              little.unite(std::uint32_t(p), std::uint32_t(q));
          }
        std::map<std::uint32_t, std::vector<std::uint32_t>> linked;  // small group -> large groups
        for (int p : members) {
          if (large[std::size_t(p)]) continue;
          auto& list = linked[little.find(std::uint32_t(p))];
          for (const auto& [q, gap] : touching[std::size_t(p)])
            if (large[std::size_t(q)]) list.push_back(big.find(std::uint32_t(q)));
        }
        for (auto& [group, list] : linked) {
          std::sort(list.begin(), list.end());
          if (std::unique(list.begin(), list.end()) - list.begin() < 2) continue;
          for (int p : members)
            if (!large[std::size_t(p)] && little.find(std::uint32_t(p)) == group) {
              large[std::size_t(p)] = 1;
              out.reasons[std::size_t(p)] = "small, but it links larger body parts";
              changed = true;
            }
        }
      }
      for (int p : members) {
        if (large[std::size_t(p)]) {
          body[std::size_t(p)] = 1;
          if (out.reasons[std::size_t(p)].empty())
            out.reasons[std::size_t(p)] = members.size() == 1
                                              ? "the heaviest solid part"
                                              : "one of " + std::to_string(members.size()) +
                                                    " touching solid parts, the heaviest group";
        } else {
          out.reasons[std::size_t(p)] =
              "small: " + percent(volume(p) / body_volume) + " of the body";
        }
      }
    }
  }

  double body_volume = 0.0;
  for (int p = 0; p < n; ++p)
    if (body[std::size_t(p)]) body_volume += volume(p);
  for (int p = 0; p < n; ++p) {
    auto& reason = out.reasons[std::size_t(p)];
    if (body[std::size_t(p)]) {
      out.roles[std::size_t(p)] = PartRole::kBody;
    } else if (!solid(p)) {
      out.roles[std::size_t(p)] = PartRole::kAccessory;
      reason = "a card: it encloses no volume (hair, lashes, a cape)";
    } else if (prop[std::size_t(p)]) {
      out.roles[std::size_t(p)] = PartRole::kProp;
    } else if (reason.empty()) {
      const bool light = volume(p) < kDetachedAccessoryShare * body_volume;
      out.roles[std::size_t(p)] = light ? PartRole::kAccessory : PartRole::kProp;
      reason = std::string(params.body.empty() ? "not joined to the body" : "not chosen as body") +
               ", " + percent(body_volume > 0.0 ? volume(p) / body_volume : 0.0) + " of its volume";
    } else {
      out.roles[std::size_t(p)] = PartRole::kAccessory;
    }
  }
  return out;
}

ModelParts find_model_parts(const RawMesh& clean, const PartRoleParams& params,
                            int contact_resolution, const Progress& progress, unsigned threads) {
  ModelParts model;
  model.parts = find_mesh_parts(clean);
  progress.check();
  model.shapes = measure_part_shapes(clean, model.parts, threads);
  progress.step(0.2f);
  PartContacts contacts;
  contacts.points.resize(model.parts.parts.size());
  if (model.parts.parts.size() > 1) {
    // No pair may be bridged across more than the thinner part's radius.
    double max_gap = 0.0;
    for (const PartShape& shape : model.shapes) max_gap = std::max(max_gap, shape.radius);
    contacts = find_part_contacts(clean, model.parts, model.shapes, contact_resolution, max_gap,
                                  progress.sub(0.2f, 0.95f), threads);
  }
  model.roles = assign_part_roles(clean, model.parts, model.shapes, contacts, params);
  progress.step(1.0f);
  return model;
}

std::vector<int> find_part_collisions(const RawMesh& mesh, const MeshParts& parts, int part) {
  if (part < 0 || std::size_t(part) >= parts.parts.size())
    throw Error(ErrorKind::kUsage, "no part " + std::to_string(part) + " in a model of " +
                                       std::to_string(parts.parts.size()) + " parts");
  const MeshPart& own = parts.parts[std::size_t(part)];
  std::vector<int> others;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (parts.part_of_triangle[t] != part) others.push_back(int(t));
  const TriangleTree others_tree(mesh, others);
  auto corners = [&](int t) {
    const auto& tri = mesh.triangles[std::size_t(t)];
    return std::array<glm::dvec3, 3>{glm::dvec3(mesh.positions[std::size_t(tri[0])]),
                                     glm::dvec3(mesh.positions[std::size_t(tri[1])]),
                                     glm::dvec3(mesh.positions[std::size_t(tri[2])])};
  };
  std::vector<char> hit(parts.parts.size(), 0);
  for (int t : own.triangles) {
    const auto a = corners(t);
    const glm::dvec3 low = glm::min(glm::min(a[0], a[1]), a[2]);
    const glm::dvec3 high = glm::max(glm::max(a[0], a[1]), a[2]);
    others_tree.overlapping(low, high, [&](int u) {
      const int q = parts.part_of_triangle[std::size_t(u)];
      if (!hit[std::size_t(q)] && triangles_cross(a, corners(u))) hit[std::size_t(q)] = 1;
    });
  }
  // No surfaces crossing, yet one inside the other: a bead wholly in the fist. A corner inside
  // (winding number past 1/2) and off the surface says so; one on it (a figure standing on its
  // base) says nothing, its winding number there being any of 0, 1/2 or 1.
  const std::vector<glm::dvec3> positions(mesh.positions.begin(), mesh.positions.end());
  auto box_holds = [](const BoundingBox& box, const glm::dvec3& p) {
    return !glm::any(glm::greaterThan(glm::vec3(p), box.max)) &&
           !glm::any(glm::lessThan(glm::vec3(p), box.min));
  };
  auto any_corner_inside = [&](const MeshPart& inner, const MeshPart& outer) {
    if (!outer.closed()) return false;
    const WindingNumberTree winding(positions, mesh, outer.triangles);
    const TriangleTree surface(mesh, outer.triangles);
    const double touching = 1e-6 * double(outer.bbox.diagonal());
    for (int t : inner.triangles)
      for (int v : mesh.triangles[std::size_t(t)]) {
        const glm::dvec3& p = positions[std::size_t(v)];
        if (box_holds(outer.bbox, p) && winding.inside(p) && surface.nearest(p).distance > touching)
          return true;
      }
    return false;
  };
  auto boxes_meet = [](const BoundingBox& x, const BoundingBox& y) {
    return !glm::any(glm::greaterThan(x.min, y.max)) && !glm::any(glm::lessThan(x.max, y.min));
  };
  for (std::size_t q = 0; q < parts.parts.size(); ++q) {
    const MeshPart& other = parts.parts[q];
    if (int(q) == part || hit[q] || !boxes_meet(own.bbox, other.bbox)) continue;
    hit[q] = any_corner_inside(own, other) || any_corner_inside(other, own);
  }
  std::vector<int> out;
  for (std::size_t q = 0; q < hit.size(); ++q)
    if (hit[q]) out.push_back(int(q));
  return out;
}

}  // namespace a3d
