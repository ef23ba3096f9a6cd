// Draws the viewport's scene into the bound framebuffer: a background gradient, the ground
// grid, and the mesh lit and smooth-shaded, with an optional wireframe overlay and an
// optional heat map of one scalar per vertex (a joint's skin weights, say; the renderer only
// sees numbers in [0, 1]), and a set of faces drawn highlighted (the part under the pointer).
// Needs a current OpenGL 3.3 core context for its whole life.
#pragma once

#include "engine/camera.h"
#include "engine/mesh.h"
#include "engine/render/gl_program.h"

#include <memory>
#include <vector>

namespace a3d {

struct ViewportStyle {
  bool wireframe = false;
  bool grid = true;
  bool vertex_colors = true;  // use the file's colours where it has them
  bool xray = false;          // a see-through surface, so what is inside shows
  bool weights = true;        // colour by the vertex scalars, where some are set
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
  void clear_mesh();
  // New positions for the vertices of the mesh last set (TriMesh order, corner copies
  // included), as an animation moves them: the topology, colours and scalars stay, the
  // normals are recomputed (area-weighted face normals) and only positions and normals are
  // uploaded. The grid keeps the rest mesh's size. Throws std::invalid_argument when the
  // count does not match the mesh.
  void update_positions(const std::vector<glm::vec3>& positions);
  // One value in [0, 1] per vertex of the mesh last set (TriMesh order, corner copies
  // included), drawn with Blender's weight-paint ramp: blue 0, cyan, green, yellow, red 1.
  // Throws std::invalid_argument when the count does not match the mesh. set_mesh clears them.
  void set_vertex_scalars(const std::vector<float>& scalars);
  void clear_vertex_scalars();
  bool has_vertex_scalars() const { return mesh_has_scalars_; }
  // Faces of the mesh last set (TriMesh order) drawn once more over the surface, tinted with
  // a light sky blue, and faintly where other faces hide them, so a part inside another (an eye,
  // teeth) shows too. An empty list highlights nothing; set_mesh clears it. Throws
  // std::invalid_argument for a face the mesh does not have.
  void set_highlighted_faces(const std::vector<int>& faces);
  void clear_highlight() { highlight_index_count_ = 0; }
  // The mesh axis the ground grid lies across (it sits under the figure in the camera's
  // Y-up frame); keep it the camera's.
  void set_up_axis(UpAxis axis);
  void draw(const OrbitCamera& camera, int width, int height, const ViewportStyle& style) const;

 private:
  void upload_grid();

  std::unique_ptr<GlProgram> background_program_, mesh_program_, line_program_;
  GLuint empty_vao_ = 0;
  GLuint mesh_vao_ = 0, mesh_vbo_ = 0, color_vbo_ = 0, mesh_ebo_ = 0, scalar_vbo_ = 0;
  GLuint highlight_vao_ = 0, highlight_ebo_ = 0;  // the same vertices, the highlighted faces
  GLsizei highlight_index_count_ = 0;
  std::vector<GLuint> indices_;  // kept to recompute normals for moved positions
  std::vector<float> moved_;     // positions and normals interleaved, reused between updates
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
