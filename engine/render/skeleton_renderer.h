// Skeleton overlays, drawn over the scene and seen through the surface (as Blender's
// "In Front"): the thinned and pruned voxel skeletons as points, the control skeleton as
// octahedral bones (wide at the parent, pointed at the child) with a sphere per joint, and
// other graphs (for comparison) as sticks and balls, and the file's own skeleton (the artist's
// rig a scene file brings) as sticks and balls of its own colour.
// Takes plain arrays, so engine/ stays ignorant of the skeleton module.
#pragma once

#include "engine/camera.h"
#include "engine/render/gl_program.h"

#include <array>
#include <memory>
#include <utility>
#include <vector>

namespace a3d {

struct SkeletonDrawing {
  std::vector<glm::vec3> joints;               // world positions
  std::vector<int> parents;                    // per joint, -1 for a root
  std::vector<std::pair<int, int>> cut_links;  // loop bones left out of the tree, drawn thin
  float joint_radius = 0.01f;                  // world units
  int selected = -1;  // joint drawn in the selection colour, with the bones to its children
};

// A graph from elsewhere (a Reeb graph, another tool's skeleton) drawn as sticks and balls.
struct GraphDrawing {
  std::vector<glm::vec3> points;
  std::vector<std::pair<int, int>> edges;
  glm::vec3 color{1.0f, 0.55f, 0.2f};
  float radius = 0.005f;  // of a node ball; sticks are half as thick
};

enum class PointLayer { kThinned = 0, kPruned = 1 };

struct SkeletonOverlayStyle {
  bool thinned = false;
  bool pruned = false;
  bool control = true;
  bool graphs = true;
  bool artist = true;  // the file's own skeleton, where it has one
};

class SkeletonRenderer {
 public:
  SkeletonRenderer();
  ~SkeletonRenderer();
  SkeletonRenderer(const SkeletonRenderer&) = delete;
  SkeletonRenderer& operator=(const SkeletonRenderer&) = delete;

  void set_points(PointLayer layer, const std::vector<glm::vec3>& points);
  void set_skeleton(const SkeletonDrawing& drawing);
  void set_graphs(const std::vector<GraphDrawing>& graphs);
  void set_artist_skeleton(const GraphDrawing& skeleton);
  void clear();
  void draw(const OrbitCamera& camera, int width, int height,
            const SkeletonOverlayStyle& style) const;

 private:
  struct Buffer {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
  };
  static void upload(Buffer& buffer, const std::vector<float>& data, int floats_per_vertex);
  static void release(Buffer& buffer);

  std::unique_ptr<GlProgram> solid_program_, point_program_;
  std::array<Buffer, 2> point_layers_;
  Buffer skeleton_triangles_;
  Buffer graph_triangles_;
  Buffer artist_triangles_;
};

}  // namespace a3d
