#include "engine/render/skeleton_renderer.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace a3d {
namespace {

const char* kSolidVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 view, projection;
out vec3 view_normal, base_color;
void main() {
  view_normal = mat3(view) * normal;
  base_color = color;
  gl_Position = projection * view * vec4(position, 1.0);
})";
const char* kSolidFragment = R"(#version 330 core
in vec3 view_normal, base_color;
out vec4 color;
void main() {
  vec3 n = normalize(view_normal);
  if (!gl_FrontFacing) n = -n;
  float light = 0.45 + 0.55 * max(dot(n, normalize(vec3(-0.4, 0.6, 0.7))), 0.0);
  color = vec4(base_color * light, 1.0);
})";
const char* kPointVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 view, projection;
uniform float point_size;
void main() {
  gl_Position = projection * view * vec4(position, 1.0);
  gl_PointSize = point_size;
})";
const char* kPointFragment = R"(#version 330 core
uniform vec4 point_color;
out vec4 color;
void main() {
  vec2 c = gl_PointCoord * 2.0 - 1.0;
  if (dot(c, c) > 1.0) discard;
  color = point_color;
})";

const glm::vec3 kBoneColor(0.62f, 0.70f, 0.80f);
const glm::vec3 kJointColor(0.85f, 0.88f, 0.92f);
const glm::vec3 kSelectedColor(1.0f, 0.62f, 0.18f);
const glm::vec3 kCutColor(0.55f, 0.45f, 0.75f);

void add_triangle(std::vector<float>& out, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 color) {
  glm::vec3 n = glm::cross(b - a, c - a);
  const float length = glm::length(n);
  n = length > 0.0f ? n / length : glm::vec3(0.0f, 1.0f, 0.0f);
  for (const glm::vec3& p : {a, b, c}) {
    out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, color.r, color.g, color.b});
  }
}

// Any unit vector perpendicular to d.
glm::vec3 perpendicular(glm::vec3 d) {
  const glm::vec3 helper = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  return glm::normalize(glm::cross(d, helper));
}

// Blender's octahedral bone: a ring a tenth of the way along, a tenth of the length wide.
void add_bone(std::vector<float>& out, glm::vec3 head, glm::vec3 tail, float width_limit,
              glm::vec3 color) {
  const glm::vec3 axis = tail - head;
  const float length = glm::length(axis);
  if (length <= 0.0f) return;
  const glm::vec3 d = axis / length;
  const float width = std::min(0.1f * length, width_limit);
  const glm::vec3 u = perpendicular(d) * width, v = glm::cross(d, perpendicular(d)) * width;
  const glm::vec3 ring_centre = head + d * (0.1f * length);
  const glm::vec3 ring[4] = {ring_centre + u, ring_centre + v, ring_centre - u, ring_centre - v};
  for (int i = 0; i < 4; ++i) {
    add_triangle(out, head, ring[(i + 1) % 4], ring[i], color);
    add_triangle(out, tail, ring[i], ring[(i + 1) % 4], color);
  }
}

// A four-sided stick of half-width `radius` from a to b.
void add_stick(std::vector<float>& out, glm::vec3 a, glm::vec3 b, float radius, glm::vec3 color) {
  const glm::vec3 axis = b - a;
  if (glm::length(axis) <= 0.0f) return;
  const glm::vec3 d = glm::normalize(axis);
  const glm::vec3 u = perpendicular(d) * radius, v = glm::cross(d, perpendicular(d)) * radius;
  const glm::vec3 corner[4] = {u, v, -u, -v};
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 p = corner[i], q = corner[(i + 1) % 4];
    add_triangle(out, a + p, b + p, b + q, color);
    add_triangle(out, a + p, b + q, a + q, color);
  }
}

void add_sphere(std::vector<float>& out, glm::vec3 centre, float radius, glm::vec3 color) {
  constexpr int kRings = 6, kSegments = 10;
  auto point = [&](int ring, int segment) {
    const float theta = 3.14159265f * float(ring) / kRings,
                phi = 6.2831853f * float(segment) / kSegments;
    return centre + radius * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                       std::sin(theta) * std::sin(phi));
  };
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      const glm::vec3 a = point(r, s), b = point(r + 1, s), c = point(r + 1, s + 1),
                      d = point(r, s + 1);
      // A sphere's normal is the direction from its centre: the ball shades round.
      for (const glm::vec3& p : {a, b, c, a, c, d}) {
        const glm::vec3 n = glm::normalize(p - centre);
        out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z, color.r, color.g, color.b});
      }
    }
  }
}

}  // namespace

SkeletonRenderer::SkeletonRenderer()
    : solid_program_(std::make_unique<GlProgram>("skeleton", kSolidVertex, kSolidFragment)),
      point_program_(std::make_unique<GlProgram>("skeleton points", kPointVertex, kPointFragment)) {
}

SkeletonRenderer::~SkeletonRenderer() {
  clear();
}

void SkeletonRenderer::release(Buffer& buffer) {
  glDeleteVertexArrays(1, &buffer.vao);
  glDeleteBuffers(1, &buffer.vbo);
  buffer = {};
}

void SkeletonRenderer::upload(Buffer& buffer, const std::vector<float>& data,
                              int floats_per_vertex) {
  release(buffer);
  buffer.count = GLsizei(data.size() / std::size_t(floats_per_vertex));
  if (buffer.count == 0) return;
  glGenVertexArrays(1, &buffer.vao);
  glBindVertexArray(buffer.vao);
  glGenBuffers(1, &buffer.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, buffer.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(),
               GL_STATIC_DRAW);
  const GLsizei stride = GLsizei(floats_per_vertex * sizeof(float));
  for (int attribute = 0; attribute * 3 < floats_per_vertex; ++attribute) {
    glEnableVertexAttribArray(GLuint(attribute));
    glVertexAttribPointer(
        GLuint(attribute), 3, GL_FLOAT, GL_FALSE, stride,
        reinterpret_cast<const void*>(std::size_t(attribute) * 3 * sizeof(float)));
  }
  glBindVertexArray(0);
}

void SkeletonRenderer::set_points(PointLayer layer, const std::vector<glm::vec3>& points) {
  std::vector<float> data;
  data.reserve(points.size() * 3);
  for (const glm::vec3& p : points) data.insert(data.end(), {p.x, p.y, p.z});
  upload(point_layers_[std::size_t(layer)], data, 3);
}

void SkeletonRenderer::set_skeleton(const SkeletonDrawing& drawing) {
  std::vector<float> data;
  for (std::size_t j = 0; j < drawing.joints.size(); ++j) {
    const bool selected = int(j) == drawing.selected;
    add_sphere(data, drawing.joints[j], drawing.joint_radius * (selected ? 1.4f : 1.0f),
               selected ? kSelectedColor : kJointColor);
    const int parent = drawing.parents[j];
    if (parent >= 0) {
      // A joint's bones are those to its children (they are what it moves, as in Blender):
      // the selected joint lights up the bones it drives.
      const bool driven = parent == drawing.selected;
      add_bone(data, drawing.joints[std::size_t(parent)], drawing.joints[j],
               2.0f * drawing.joint_radius, driven ? kSelectedColor : kBoneColor);
    }
  }
  for (const auto& [a, b] : drawing.cut_links) {
    add_bone(data, drawing.joints[std::size_t(a)], drawing.joints[std::size_t(b)],
             0.5f * drawing.joint_radius, kCutColor);
  }
  upload(skeleton_triangles_, data, 9);
}

namespace {
void add_graph(std::vector<float>& data, const GraphDrawing& graph) {
  for (const glm::vec3& p : graph.points) add_sphere(data, p, graph.radius, graph.color);
  for (const auto& [a, b] : graph.edges)
    add_stick(data, graph.points[std::size_t(a)], graph.points[std::size_t(b)],
              0.45f * graph.radius, 0.8f * graph.color);
}
}  // namespace

void SkeletonRenderer::set_graphs(const std::vector<GraphDrawing>& graphs) {
  std::vector<float> data;
  for (const GraphDrawing& graph : graphs) add_graph(data, graph);
  upload(graph_triangles_, data, 9);
}

void SkeletonRenderer::set_artist_skeleton(const GraphDrawing& skeleton) {
  std::vector<float> data;
  add_graph(data, skeleton);
  upload(artist_triangles_, data, 9);
}

void SkeletonRenderer::clear() {
  for (Buffer& layer : point_layers_) release(layer);
  release(skeleton_triangles_);
  release(graph_triangles_);
  release(artist_triangles_);
}

void SkeletonRenderer::draw(const OrbitCamera& camera, int width, int height,
                            const SkeletonOverlayStyle& style) const {
  const glm::mat4 view = camera.view_matrix();
  const glm::mat4 projection = camera.projection_matrix(float(width) / float(std::max(height, 1)));
  // In front of the surface: the overlay only hides itself.
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);

  glEnable(GL_PROGRAM_POINT_SIZE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  point_program_->use();
  point_program_->set("view", view);
  point_program_->set("projection", projection);
  const bool shown[2] = {style.thinned, style.pruned};
  const glm::vec4 colors[2] = {{0.95f, 0.80f, 0.30f, 0.55f}, {0.35f, 0.90f, 0.60f, 0.85f}};
  const float sizes[2] = {3.0f, 4.0f};
  for (int layer = 0; layer < 2; ++layer) {
    if (!shown[layer] || point_layers_[std::size_t(layer)].count == 0) continue;
    point_program_->set("point_color", colors[layer]);
    point_program_->set("point_size", sizes[layer]);
    glBindVertexArray(point_layers_[std::size_t(layer)].vao);
    glDrawArrays(GL_POINTS, 0, point_layers_[std::size_t(layer)].count);
  }
  glDisable(GL_BLEND);
  glDisable(GL_PROGRAM_POINT_SIZE);

  const bool graphs = style.graphs && graph_triangles_.count > 0;
  const bool control = style.control && skeleton_triangles_.count > 0;
  const bool artist = style.artist && artist_triangles_.count > 0;
  if (graphs || control || artist) {
    glClear(GL_DEPTH_BUFFER_BIT);
    solid_program_->use();
    solid_program_->set("view", view);
    solid_program_->set("projection", projection);
  }
  if (graphs) {
    glBindVertexArray(graph_triangles_.vao);
    glDrawArrays(GL_TRIANGLES, 0, graph_triangles_.count);
  }
  if (artist) {
    glBindVertexArray(artist_triangles_.vao);
    glDrawArrays(GL_TRIANGLES, 0, artist_triangles_.count);
  }
  if (control) {
    glBindVertexArray(skeleton_triangles_.vao);
    glDrawArrays(GL_TRIANGLES, 0, skeleton_triangles_.count);
  }
  glBindVertexArray(0);
}

}  // namespace a3d
