// What two readings of one look (engine/mesh_look.h) must share, as doctest checks: the
// material fields, images and source meshes that every reader and writer of a look keeps. A
// test adds the checks of what its own pair of readers keeps beyond these.
#pragma once

#include "engine/mesh_look.h"
#include "engine/raw_mesh.h"

#include <doctest/doctest.h>
#include <cstddef>
#include <vector>

namespace a3d::test {

inline void check_same_materials(const MeshLook& a, const MeshLook& b) {
  REQUIRE(a.materials.size() == b.materials.size());
  for (std::size_t m = 0; m < a.materials.size(); ++m) {
    const MeshMaterial &x = a.materials[m], &y = b.materials[m];
    CAPTURE(m);
    CHECK(x.name == y.name);
    CHECK(x.base_color == y.base_color);
    CHECK(x.base_color_texture.texture == y.base_color_texture.texture);
    CHECK(x.base_color_texture.uv_set == y.base_color_texture.uv_set);
    CHECK(x.metallic == y.metallic);
    CHECK(x.roughness == y.roughness);
    CHECK(x.normal_texture.texture == y.normal_texture.texture);
    CHECK(x.emissive_texture.texture == y.emissive_texture.texture);
    CHECK(x.emissive == y.emissive);
    CHECK(x.alpha_mode == y.alpha_mode);
    CHECK(x.alpha_cutoff == y.alpha_cutoff);
    CHECK(x.double_sided == y.double_sided);
  }
}

inline void check_same_textures(const MeshLook& a, const MeshLook& b) {
  REQUIRE(a.textures.size() == b.textures.size());
  for (std::size_t t = 0; t < a.textures.size(); ++t) {
    CHECK(a.textures[t].mime_type == b.textures[t].mime_type);
    CHECK(a.textures[t].bytes == b.textures[t].bytes);
  }
}

inline void check_same_source_meshes(const MeshLook& a, const MeshLook& b) {
  REQUIRE(a.meshes.size() == b.meshes.size());
  for (std::size_t m = 0; m < a.meshes.size(); ++m) {
    CHECK(a.meshes[m].name == b.meshes[m].name);
    CHECK(a.meshes[m].node_name == b.meshes[m].node_name);
    CHECK(a.meshes[m].material == b.meshes[m].material);
    CHECK(a.meshes[m].vertex_count == b.meshes[m].vertex_count);
    CHECK(a.meshes[m].uv_sets == b.meshes[m].uv_sets);
  }
}

// The promises of mesh_look.h: per-vertex arrays of the right length, source meshes that
// follow each other and cover the mesh, and triangles that stay inside their mesh's vertices.
inline void check_look_shape(const RawMesh& mesh, const MeshLook& look) {
  for (const std::vector<glm::vec2>& set : look.uvs) CHECK(set.size() == mesh.positions.size());
  if (!look.normals.empty()) CHECK(look.normals.size() == mesh.positions.size());
  int vertex = 0, triangle = 0;
  for (const SourceMesh& part : look.meshes) {
    CHECK(part.first_vertex == vertex);
    CHECK(part.first_triangle == triangle);
    vertex += part.vertex_count;
    triangle += part.triangle_count;
    CHECK(part.material < int(look.materials.size()));
    for (int t = part.first_triangle; t < part.first_triangle + part.triangle_count; ++t) {
      for (int corner : mesh.triangles[std::size_t(t)]) {
        CHECK(corner >= part.first_vertex);
        CHECK(corner < part.first_vertex + part.vertex_count);
      }
    }
  }
  if (!look.meshes.empty()) {
    CHECK(vertex == int(mesh.positions.size()));
    CHECK(triangle == int(mesh.triangles.size()));
  }
}

}  // namespace a3d::test
