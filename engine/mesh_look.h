// How a mesh file's surface looks and how it is divided, kept beside the RawMesh the rig
// works on so that an export gives it back: per-vertex normals and texture coordinates, the
// file's materials (glTF's PBR metallic-roughness model) and their images, and the file's
// separate meshes with their names and the nodes that show them.
//
// Everything here is per RawMesh vertex or triangle, in RawMesh's order, so whatever moves or
// skins the positions needs nothing else. Vertex colours stay in RawMesh::colors (the
// pipeline's OFF and OBJ readers have them too). A file that says nothing of its looks (an OFF
// scan) gives an empty MeshLook, and an export of it is one grey mesh as before.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

namespace a3d {

// An image as the file holds it (its bytes, never decoded and encoded again): PNG or JPEG,
// which glTF takes as they are, or TGA, BMP, GIF or PSD (game assets' usual maps), which its
// export turns into PNG.
struct MeshTexture {
  std::string name;       // the file name it had (its URI's last part, or the name an embedded
                          // image carries), or
  std::string mime_type;  // "image/png", "image/jpeg", "image/x-tga", "image/bmp", "image/gif",
                          // "image/vnd.adobe.photoshop"
  std::string bytes;      // the encoded image
};

// A texture slot of a material: which image, read through which texture coordinate set.
struct MeshTextureRef {
  int texture = -1;  // index into MeshLook::textures; -1: none
  int uv_set = 0;    // index into MeshLook::uvs (glTF's texCoord)
};

enum class MeshAlphaMode { kOpaque, kMask, kBlend };

// glTF 2.0's metallic-roughness material; other formats' materials are converted to it on
// reading (diffuse colour and map to base colour, no metal, roughness from shininess).
struct MeshMaterial {
  std::string name;
  glm::vec4 base_color{1.0f};  // linear RGBA factor
  MeshTextureRef base_color_texture;
  float metallic = 0.0f;
  float roughness = 1.0f;
  MeshTextureRef metallic_roughness_texture;
  MeshTextureRef normal_texture;
  MeshTextureRef emissive_texture;
  glm::vec3 emissive{0.0f};
  MeshAlphaMode alpha_mode = MeshAlphaMode::kOpaque;
  float alpha_cutoff = 0.5f;  // kMask only
  bool double_sided = false;
};

// One of the file's meshes (an aiMesh, a glTF primitive), as one range of RawMesh's vertices
// and one of its triangles: readers append each mesh's vertices and triangles in turn, so the
// ranges follow each other and cover the whole RawMesh.
struct SourceMesh {
  std::string name;       // the mesh's name in the file
  std::string node_name;  // the node that shows it
  int material = -1;      // index into MeshLook::materials; -1: the default material
  int first_vertex = 0, vertex_count = 0;
  int first_triangle = 0, triangle_count = 0;
  int uv_sets = -1;  // how many of MeshLook::uvs this mesh has (the others hold zeros); -1: all
};

struct MeshLook {
  std::vector<glm::vec3> normals;  // empty, or one unit vector per RawMesh position
  // Empty, or per RawMesh position glTF's TANGENT: xyz a unit tangent, w (+1 or -1) the side
  // the bitangent lies on (bitangent = w * cross(normal, tangent)); kept where every mesh has
  // them, as normal maps are drawn with them.
  std::vector<glm::vec4> tangents;
  // Per set (TEXCOORD_n), one per RawMesh position, V up as OBJ's vt and assimp have them
  // (origin at the image's bottom left); glTF's V runs down, so its export writes 1 - v.
  std::vector<std::vector<glm::vec2>> uvs;
  // Empty, or the alpha of RawMesh::colors per position (COLOR_0's fourth component), kept
  // only when one is below 1.
  std::vector<float> color_alpha;
  std::vector<MeshMaterial> materials;
  std::vector<MeshTexture> textures;
  std::vector<SourceMesh> meshes;  // empty: all of RawMesh is one mesh

  bool empty() const {
    return normals.empty() && tangents.empty() && uvs.empty() && color_alpha.empty() &&
           materials.empty() && textures.empty() && meshes.empty();
  }
};

}  // namespace a3d
