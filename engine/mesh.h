// Meshes as Animate3D holds them.
//
// RawMesh is plain data: a file's content as read (positions, optional colours, triangles
// after polygons were split), indexed exactly as the file indexed its vertices. Reports,
// writers and the skeleton pipeline work on it. TriMesh is the runtime halfedge mesh
// (OpenMesh) built from a RawMesh for rendering and surface queries.
#pragma once

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <array>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace a3d {

struct MeshTraits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Color);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

struct RawMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> colors;  // empty, or one RGB in [0, 1] per position
  std::vector<std::array<int, 3>> triangles;
};

struct BoundingBox {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
  glm::vec3 center() const { return 0.5f * (min + max); }
  glm::vec3 size() const { return max - min; }
  float diagonal() const;
};

// The box around every position (all zeros for no positions).
BoundingBox compute_bounding_box(const std::vector<glm::vec3>& positions);

// Builds the halfedge mesh with vertex and face normals. Vertex i of the result is vertex i
// of `raw`. A triangle OpenMesh cannot attach (it would make an edge or vertex
// non-manifold) gets its own copies of its corners, appended after the raw vertices, so no
// face is lost; the count of such triangles is returned through `split_triangles`.
// `raw_vertex_of` receives, for every vertex of the result, the raw vertex it stands for (i
// for i < raw.positions.size(), the copied corner after), so per-raw-vertex data such as skin
// weights can be laid on the halfedge mesh.
TriMesh build_trimesh(const RawMesh& raw, int* split_triangles = nullptr,
                      std::vector<int>* raw_vertex_of = nullptr);

// Per triangle of `raw`, the face build_trimesh makes of it (faces follow the triangles in
// order), or -1 for a triangle with a repeated corner, which gets none.
std::vector<int> trimesh_face_of(const RawMesh& raw);

}  // namespace a3d
