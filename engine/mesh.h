// The runtime halfedge mesh (OpenMesh) built from a RawMesh (engine/raw_mesh.h) for
// rendering and surface queries. Only code that walks or draws the halfedge structure needs
// this header; code that needs positions and triangles includes engine/raw_mesh.h and does
// not compile OpenMesh.
#pragma once

#include "engine/raw_mesh.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <array>
#include <vector>

namespace a3d {

struct MeshTraits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Color);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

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
