// Draws the viewport's scene into the bound framebuffer: a background gradient, the ground
// grid, and the mesh lit and smooth-shaded, with an optional wireframe overlay and an
// optional heat map of one scalar per vertex (a joint's skin weights, say; the renderer only
// sees numbers in [0, 1]), and a set of faces drawn highlighted (the part under the pointer).
// Shading is solid (one grey, or the file's vertex colours) or material: each face's
// material, base colour factor x base-colour texture x vertex colour, lit the same way.
// Needs a current OpenGL 3.3 core context for its whole life.
#pragma once

#include "engine/camera.h"
#include "engine/media/image.h"
#include "engine/mesh.h"
#include "engine/render/gl_program.h"
#include "engine/render/texture.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <memory>
#include <vector>

namespace a3d {

// View > Shading: solid (one grey, or the vertex colours) or material (the file's materials).
enum class Shading : unsigned char { kSolid, kMaterial };

struct ViewportStyle {
  bool wireframe = false;
  bool grid = true;
  bool vertex_colors = true;  // use the file's colours where it has them
  bool xray = false;          // a see-through surface, so what is inside shows
  bool weights = true;        // colour by the vertex scalars, where some are set
  Shading shading = Shading::kSolid;
};

// What material shading needs beyond the mesh: per vertex of the mesh (TriMesh order, corner
// copies included) its texture coordinate (origin at the image's top left, as glTF's), per
// face its material, and the materials with their decoded images.
struct SurfaceMaterial {
  glm::vec4 base_color{1.0f};  // the factor; linear RGBA
  int texture = -1;            // index into SurfaceLook::textures; -1: none
};
struct SurfaceLook {
  // Per vertex, V down (the images' top row first); empty: no texture coordinates (textures
  // are not drawn).
  std::vector<glm::vec2> uvs;
  std::vector<int> face_materials;  // empty, or per face: index into materials; -1: default
  std::vector<SurfaceMaterial> materials;
  std::vector<Image> textures;  // an empty image (0 x 0): one that could not be decoded
  // Per vertex: vertices of one group share one normal (the copies a UV seam or a material
  // boundary made of one smooth surface point). Empty: each vertex its own.
  std::vector<int> normal_groups;
};

class SceneRenderer {
 public:
  SceneRenderer();
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Uploads the mesh and sizes the grid to it; replaces any previous mesh. The vertex colours
  // are drawn only where the file had its own (`file_has_colors`).
  void set_mesh(const TriMesh& mesh, bool file_has_colors);
  // The mesh's look for material shading; set_mesh clears it (every face the default material:
  // the solid grey, or white under vertex colours). Throws a3d::Error (internal) when the
  // counts do not match the mesh or a face names a material that is not there.
  void set_look(const SurfaceLook& look);
  void clear_mesh();
  // New positions for the vertices of the mesh last set (TriMesh order, corner copies
  // included), as an animation moves them: the topology, colours and scalars stay, the
  // normals are recomputed (area-weighted face normals) and only positions and normals are
  // uploaded. The grid keeps the rest mesh's size. Throws a3d::Error (internal) when the
  // count does not match the mesh.
  void update_positions(const std::vector<glm::vec3>& positions);
  // One value in [0, 1] per vertex of the mesh last set (TriMesh order, corner copies
  // included), drawn with Blender's weight-paint ramp: blue 0, cyan, green, yellow, red 1.
  // Throws a3d::Error (internal) when the count does not match the mesh. set_mesh clears them.
  void set_vertex_scalars(const std::vector<float>& scalars);
  void clear_vertex_scalars();
  bool has_vertex_scalars() const { return mesh_has_scalars_; }
  // Faces of the mesh last set (TriMesh order) drawn once more over the surface, tinted with
  // a light sky blue, and faintly where other faces hide them, so a part inside another (an eye,
  // teeth) shows too. An empty list highlights nothing; set_mesh clears it. Throws
  // a3d::Error (internal) for a face the mesh does not have.
  void set_highlighted_faces(const std::vector<int>& faces);
  void clear_highlight() { highlight_index_count_ = 0; }
  // The mesh axis the ground grid lies across (it sits under the figure in the camera's
  // Y-up frame); keep it the camera's.
  void set_up_axis(UpAxis axis);
  void draw(const OrbitCamera& camera, int width, int height, const ViewportStyle& style) const;

 private:
  void upload_grid();

  struct MaterialRange {
    GLsizei first = 0, count = 0;  // in indices of material_ebo_
    glm::vec4 base_color{1.0f};
    int texture = -1;         // index into textures_
    bool is_default = false;  // no material: the solid grey, or white under vertex colours
  };
  // Every face by its material (see-through ones blended last); faces without one in
  // `default_color`; `surface_alpha` below 1: the x-ray's, already blending.
  void draw_material_surface(const glm::vec4& default_color, float surface_alpha) const;

  std::unique_ptr<GlProgram> background_program_, mesh_program_, line_program_;
  GLuint uv_vbo_ = 0, material_vao_ = 0, material_ebo_ = 0;  // faces ordered by material
  std::vector<MaterialRange> material_ranges_;
  std::vector<std::unique_ptr<Texture>> textures_;
  GLuint empty_vao_ = 0;
  GLuint mesh_vao_ = 0, mesh_vbo_ = 0, color_vbo_ = 0, mesh_ebo_ = 0, scalar_vbo_ = 0;
  GLuint highlight_vao_ = 0, highlight_ebo_ = 0;  // the same vertices, the highlighted faces
  GLsizei highlight_index_count_ = 0;
  std::vector<GLuint> indices_;     // kept to recompute normals for moved positions
  std::vector<int> normal_groups_;  // SurfaceLook::normal_groups
  std::vector<float> moved_;        // positions and normals interleaved, reused between updates
  GLsizei mesh_index_count_ = 0;
  std::size_t mesh_vertex_count_ = 0;
  bool mesh_has_colors_ = false;
  bool mesh_has_scalars_ = false;
  GLuint grid_vao_ = 0, grid_vbo_ = 0;
  GLsizei grid_vertex_count_ = 0;
  float grid_extent_ = 1.0f;
  BoundingBox rest_box_;
  UpAxis grid_up_ = UpAxis::kY;
  glm::vec3 grid_center_{0.0f};
};

}  // namespace a3d
