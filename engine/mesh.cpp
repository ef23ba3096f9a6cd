#include "engine/mesh.h"

#include "engine/error.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace a3d {

namespace {

using VertexHandle = TriMesh::VertexHandle;
using HalfedgeHandle = TriMesh::HalfedgeHandle;

// Mirrors the "patch re-linking" test in OpenMesh's add_face: at a corner where both new
// edges already exist but are not consecutive, the patch between them must be moved to
// another gap in the vertex's boundary, and that fails when there is no other gap.
bool can_relink_at_corner(const TriMesh& mesh, HalfedgeHandle inner_prev,
                          HalfedgeHandle inner_next) {
  if (mesh.next_halfedge_handle(inner_prev) == inner_next) return true;
  HalfedgeHandle boundary_prev = mesh.opposite_halfedge_handle(inner_next);
  // The walk circles one vertex, so it ends within that vertex's valence; the bound only
  // guards against a connectivity OpenMesh itself would have rejected.
  for (std::size_t steps = 0; steps <= mesh.n_halfedges(); ++steps) {
    boundary_prev = mesh.opposite_halfedge_handle(mesh.next_halfedge_handle(boundary_prev));
    if (mesh.is_boundary(boundary_prev)) return boundary_prev != inner_prev;
  }
  return false;
}

// Whether OpenMesh's add_face would accept the triangle. Asking first keeps OpenMesh from
// printing an error for every non-manifold triangle of a real-world mesh.
bool can_attach(const TriMesh& mesh, const std::array<VertexHandle, 3>& corners) {
  std::array<HalfedgeHandle, 3> existing;
  for (int i = 0; i < 3; ++i) {
    if (!mesh.is_boundary(corners[i])) return false;  // the vertex has no free gap
    existing[i] = mesh.find_halfedge(corners[i], corners[(i + 1) % 3]);
    if (existing[i].is_valid() && !mesh.is_boundary(existing[i])) return false;  // edge full
  }
  for (int i = 0; i < 3; ++i) {
    const HalfedgeHandle prev = existing[i];
    const HalfedgeHandle next = existing[(i + 1) % 3];
    if (prev.is_valid() && next.is_valid() && !can_relink_at_corner(mesh, prev, next)) {
      return false;
    }
  }
  return true;
}

TriMesh::Color to_mesh_color(const glm::vec3& c) {
  auto channel = [](float v) {
    return static_cast<unsigned char>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  };
  return TriMesh::Color(channel(c.r), channel(c.g), channel(c.b));
}

VertexHandle add_vertex_copy(TriMesh& mesh, const RawMesh& raw, int index) {
  const glm::vec3& p = raw.positions[static_cast<std::size_t>(index)];
  const VertexHandle v = mesh.add_vertex(TriMesh::Point(p.x, p.y, p.z));
  // Without colours in the file the vertices are white, which leaves any lighting or
  // material colour they are multiplied with unchanged.
  mesh.set_color(v, raw.colors.empty()
                        ? TriMesh::Color(255, 255, 255)
                        : to_mesh_color(raw.colors[static_cast<std::size_t>(index)]));
  return v;
}

void check_indices(const RawMesh& raw) {
  if (!raw.colors.empty() && raw.colors.size() != raw.positions.size()) {
    throw Error(ErrorKind::kBadInput, "build_trimesh: " + std::to_string(raw.colors.size()) +
                                          " colours for " + std::to_string(raw.positions.size()) +
                                          " positions");
  }
  const int count = static_cast<int>(raw.positions.size());
  for (std::size_t f = 0; f < raw.triangles.size(); ++f) {
    for (int index : raw.triangles[f]) {
      if (index < 0 || index >= count) {
        throw Error(ErrorKind::kBadInput, "build_trimesh: triangle " + std::to_string(f) +
                                              " uses vertex " + std::to_string(index) + " of " +
                                              std::to_string(count));
      }
    }
  }
}

bool has_repeated_corner(const std::array<int, 3>& t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

}  // namespace

TriMesh build_trimesh(const RawMesh& raw, int* split_triangles, std::vector<int>* raw_vertex_of) {
  check_indices(raw);
  TriMesh mesh;
  mesh.reserve(raw.positions.size(), 3 * raw.triangles.size(), raw.triangles.size());
  for (std::size_t i = 0; i < raw.positions.size(); ++i) {
    add_vertex_copy(mesh, raw, static_cast<int>(i));
  }

  std::vector<int> copied_from;  // the raw vertex of each corner copy, in the order added
  int split = 0;
  for (const std::array<int, 3>& t : raw.triangles) {
    // A triangle with a repeated corner has no halfedge structure; the report counts it.
    if (has_repeated_corner(t)) continue;
    std::array<VertexHandle, 3> corners{VertexHandle(t[0]), VertexHandle(t[1]), VertexHandle(t[2])};
    if (can_attach(mesh, corners) && mesh.add_face(corners[0], corners[1], corners[2]).is_valid()) {
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      corners[i] = add_vertex_copy(mesh, raw, t[i]);
      copied_from.push_back(t[i]);
    }
    mesh.add_face(corners[0], corners[1], corners[2]);
    ++split;
  }

  mesh.update_normals();
  if (split_triangles != nullptr) *split_triangles = split;
  if (raw_vertex_of != nullptr) {
    raw_vertex_of->resize(raw.positions.size());
    for (std::size_t i = 0; i < raw.positions.size(); ++i) (*raw_vertex_of)[i] = int(i);
    raw_vertex_of->insert(raw_vertex_of->end(), copied_from.begin(), copied_from.end());
  }
  return mesh;
}

std::vector<int> trimesh_face_of(const RawMesh& raw) {
  std::vector<int> faces;
  faces.reserve(raw.triangles.size());
  int next = 0;
  for (const std::array<int, 3>& t : raw.triangles)
    faces.push_back(has_repeated_corner(t) ? -1 : next++);
  return faces;
}

}  // namespace a3d
