// A mesh file as the window holds it: the surface as read, the halfedge mesh (OpenMesh)
// built from it for drawing and picking, and what the file said about its skeleton and up
// axis. Apart from mesh_io.h so that code which only reads or writes mesh files does not
// compile OpenMesh.
#pragma once

#include "engine/mesh.h"
#include "engine/mesh_io.h"
#include "engine/up_axis.h"

#include <filesystem>
#include <vector>

namespace a3d {

struct LoadedMesh {
  std::filesystem::path file;
  RawMesh raw;
  MeshLook look;  // what an export gives back (mesh_look.h); empty for OFF and plain OBJ
  TriMesh mesh;
  std::vector<int> raw_vertex_of;  // per vertex of `mesh`, the vertex of `raw` it stands for
  MeshWarnings warnings;
  FileSkeleton file_skeleton;  // the artist's skeleton, when the file has bones
  UpAxisChoice up_axis;        // the file's, or guessed from the shape
};

// read_mesh_file followed by build_trimesh; split triangles are reported as a warning.
LoadedMesh load_mesh(const std::filesystem::path& file);
// The same for a mesh already read (from a project package, say); `file` names it.
LoadedMesh loaded_mesh_from(RawMesh raw, const std::filesystem::path& file);
LoadedMesh loaded_mesh_from(ImportedScene scene, const std::filesystem::path& file);

}  // namespace a3d
