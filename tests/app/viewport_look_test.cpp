// What material shading draws, in the renderer's order (surface_look): no OpenGL needed.
#include "app/gui/viewport_uploads.h"
#include "engine/file_io.h"
#include "engine/loaded_mesh.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <string>
#include <vector>

namespace a3d {
namespace {

// The source mesh whose vertex range holds raw vertex v.
const SourceMesh* source_of(const MeshLook& look, int v) {
  for (const SourceMesh& part : look.meshes)
    if (v >= part.first_vertex && v < part.first_vertex + part.vertex_count) return &part;
  return nullptr;
}

TEST_CASE("surface_look gives each face its source mesh's material and each vertex its UV") {
  const LoadedMesh mesh = load_mesh(test::assimp_model("OBJ/spider.obj"));
  std::vector<std::string> problems;
  const SurfaceLook surface = surface_look(mesh, &problems);
  CHECK(problems.empty());
  REQUIRE(surface.uvs.size() == mesh.mesh.n_vertices());
  REQUIRE(surface.face_materials.size() == mesh.mesh.n_faces());
  REQUIRE(surface.materials.size() == mesh.look.materials.size());
  for (const auto vertex : mesh.mesh.vertices()) {
    const int raw = mesh.raw_vertex_of[std::size_t(vertex.idx())];
    const glm::vec2 uv = mesh.look.uvs[0][std::size_t(raw)];
    CHECK(surface.uvs[std::size_t(vertex.idx())] == glm::vec2(uv.x, 1.0f - uv.y));
  }
  for (const auto face : mesh.mesh.faces()) {
    for (const auto corner : mesh.mesh.fv_range(face)) {
      const SourceMesh* part = source_of(mesh.look, mesh.raw_vertex_of[std::size_t(corner.idx())]);
      REQUIRE(part != nullptr);
      CHECK(part->material == surface.face_materials[std::size_t(face.idx())]);
    }
  }
  // A seam's copies share one normal: a group's vertices stand at one position.
  REQUIRE(surface.normal_groups.size() == mesh.mesh.n_vertices());
  for (std::size_t v = 0; v < surface.normal_groups.size(); ++v) {
    const int g = surface.normal_groups[v];
    CHECK(mesh.mesh.point(TriMesh::VertexHandle(g)) ==
          mesh.mesh.point(TriMesh::VertexHandle(int(v))));
  }
  // The five JPEG textures decoded, each material pointing at its own.
  REQUIRE(surface.textures.size() == 5);
  for (const Image& image : surface.textures) CHECK(image.width * image.height > 0);
  for (const SurfaceMaterial& material : surface.materials) CHECK(material.texture >= 0);
}

TEST_CASE("an image that cannot be decoded is drawn without, and said; a plain mesh has no look") {
  test::ScratchDir dir;
  test::write_text(dir / "a.obj",
                   "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                   "usemtl m\nf 1/1 2/2 3/3\n");
  test::write_text(dir / "a.mtl", "newmtl m\nKd 1 0 0\nmap_Kd broken.png\n");
  test::write_text(dir / "broken.png", std::string("\x89PNG\r\n\x1a\n", 8) + "truncated");
  std::vector<std::string> problems;
  const SurfaceLook surface = surface_look(load_mesh(dir / "a.obj"), &problems);
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].find("'broken.png' could not be decoded") != std::string::npos);
  REQUIRE(surface.textures.size() == 1);
  CHECK(surface.textures[0].width == 0);
  REQUIRE(surface.materials.size() == 1);
  CHECK(surface.materials[0].base_color == glm::vec4(1, 0, 0, 1));

  test::write_text(dir / "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const SurfaceLook plain = surface_look(load_mesh(dir / "plain.obj"));
  CHECK(plain.uvs.empty());
  CHECK(plain.face_materials.empty());
  CHECK(plain.normal_groups.empty());
  CHECK(plain.materials.empty());
}

}  // namespace
}  // namespace a3d
