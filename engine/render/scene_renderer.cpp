#include "engine/render/scene_renderer.h"

#include "engine/error.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace a3d {
namespace {

const char* kBackgroundVertex = R"(#version 330 core
out vec2 uv;
void main() {
  uv = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
})";
const char* kBackgroundFragment = R"(#version 330 core
in vec2 uv;
out vec4 color;
void main() {
  vec3 bottom = vec3(0.165, 0.170, 0.180), top = vec3(0.300, 0.315, 0.340);
  color = vec4(mix(bottom, top, uv.y), 1.0);
})";

const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 vertex_color;
layout(location = 3) in float vertex_scalar;
layout(location = 4) in vec2 vertex_uv;
uniform mat4 view, projection;
uniform mat3 normal_matrix;
out vec3 view_position, view_normal, base_color;
out float scalar;
out vec2 uv;
uniform int use_vertex_color;
uniform vec3 mesh_color;
void main() {
  vec4 p = view * vec4(position, 1.0);
  view_position = p.xyz;
  view_normal = normal_matrix * normal;
  base_color = use_vertex_color != 0 ? vertex_color : mesh_color;
  scalar = vertex_scalar;
  uv = vertex_uv;
  gl_Position = projection * p;
})";
// A studio rig in camera space (key, fill, rim) over a sky/ground ambient, so the shape reads
// from any orbit angle. Faces seen from behind are lit as front faces: real meshes have
// flipped triangles. The heat map's ramp is applied per fragment to the interpolated scalar,
// so a triangle between 0 and 1 passes through every hue instead of blending blue into red.
const char* kMeshFragment = R"(#version 330 core
in vec3 view_position, view_normal, base_color;
in float scalar;
in vec2 uv;
uniform vec4 material_color;  // material shading: the base colour factor (else white)
uniform int use_texture;
uniform sampler2D base_texture;
uniform vec4 wire_color;
uniform int wire_pass;
uniform int use_scalar;
uniform float surface_alpha;
uniform vec4 tint;  // rgb mixed over the surface's colour by a
out vec4 color;
vec3 weight_ramp(float w) {
  w = clamp(w, 0.0, 1.0);
  vec3 blue = vec3(0.0, 0.0, 1.0), cyan = vec3(0.0, 1.0, 1.0), green = vec3(0.0, 1.0, 0.0),
       yellow = vec3(1.0, 1.0, 0.0), red = vec3(1.0, 0.0, 0.0);
  if (w < 0.25) return mix(blue, cyan, w / 0.25);
  if (w < 0.5) return mix(cyan, green, (w - 0.25) / 0.25);
  if (w < 0.75) return mix(green, yellow, (w - 0.5) / 0.25);
  return mix(yellow, red, (w - 0.75) / 0.25);
}
void main() {
  if (wire_pass != 0) { color = wire_color; return; }
  vec3 surface = base_color * material_color.rgb;
  if (use_texture != 0) surface *= texture(base_texture, uv).rgb;
  vec3 albedo = use_scalar != 0 ? weight_ramp(scalar) : surface;
  albedo = mix(albedo, tint.rgb, tint.a);
  vec3 n = normalize(view_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-view_position);
  vec3 key = normalize(vec3(-0.5, 0.7, 0.6)), fill = normalize(vec3(0.7, 0.1, 0.5)),
       rim = normalize(vec3(0.0, 0.4, -1.0));
  float ambient_mix = 0.5 + 0.5 * n.y;
  vec3 light = mix(vec3(0.16, 0.15, 0.14), vec3(0.30, 0.32, 0.36), ambient_mix);
  light += vec3(0.78, 0.76, 0.72) * max(dot(n, key), 0.0);
  light += vec3(0.22, 0.25, 0.30) * max(dot(n, fill), 0.0);
  light += vec3(0.25) * pow(1.0 - max(dot(n, v), 0.0), 3.0) * max(dot(n, rim) + 0.5, 0.0);
  vec3 h = normalize(key + v);
  float specular = 0.25 * pow(max(dot(n, h), 0.0), 32.0);
  vec3 linear = albedo * light + vec3(specular);
  color = vec4(pow(linear, vec3(1.0 / 1.15)), surface_alpha);
})";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 line_color;
uniform mat4 view, projection;
out vec4 color_in;
out vec3 world;
void main() {
  color_in = line_color;
  world = position;
  gl_Position = projection * view * vec4(position, 1.0);
})";
const char* kLineFragment = R"(#version 330 core
in vec4 color_in;
in vec3 world;
uniform vec3 fade_center;
uniform float fade_radius;
out vec4 color;
void main() {
  float fade = 1.0 - smoothstep(0.4 * fade_radius, fade_radius, distance(world.xz, fade_center.xz));
  color = vec4(color_in.rgb, color_in.a * fade);
})";

// The highlighted faces' colour, mixed over the surface's by its alpha: a sky blue no other
// layer of the view uses (tests/app/image_check.cpp --highlight looks for it).
const glm::vec4 kHighlightTint(0.15f, 0.75f, 0.95f, 0.8f);

// Positions and normals change as a mesh is animated; colours never do, so they have a
// buffer of their own.
struct MeshVertex {
  float position[3];
  float normal[3];
};

struct LineVertex {
  float position[3];
  float color[4];
};

// 1, 2 or 5 times a power of ten: grid spacings a user can read off.
float round_spacing(float raw) {
  const float power = std::pow(10.0f, std::floor(std::log10(raw)));
  const float mantissa = raw / power;
  return power * (mantissa < 1.5f ? 1.0f : mantissa < 3.5f ? 2.0f : mantissa < 7.5f ? 5.0f : 10.0f);
}

}  // namespace

SceneRenderer::SceneRenderer()
    : background_program_(
          std::make_unique<GlProgram>("background", kBackgroundVertex, kBackgroundFragment)),
      mesh_program_(std::make_unique<GlProgram>("mesh", kMeshVertex, kMeshFragment)),
      line_program_(std::make_unique<GlProgram>("lines", kLineVertex, kLineFragment)) {
  glGenVertexArrays(1, &empty_vao_);
}

SceneRenderer::~SceneRenderer() {
  clear_mesh();
  glDeleteVertexArrays(1, &empty_vao_);
}

void SceneRenderer::clear_mesh() {
  glDeleteVertexArrays(1, &material_vao_);
  glDeleteBuffers(1, &material_ebo_);
  glDeleteBuffers(1, &uv_vbo_);
  material_vao_ = material_ebo_ = uv_vbo_ = 0;
  material_ranges_.clear();
  textures_.clear();
  normal_groups_.clear();
  glDeleteVertexArrays(1, &mesh_vao_);
  glDeleteBuffers(1, &mesh_vbo_);
  glDeleteBuffers(1, &color_vbo_);
  glDeleteBuffers(1, &mesh_ebo_);
  glDeleteBuffers(1, &scalar_vbo_);
  glDeleteVertexArrays(1, &highlight_vao_);
  glDeleteBuffers(1, &highlight_ebo_);
  glDeleteVertexArrays(1, &grid_vao_);
  glDeleteBuffers(1, &grid_vbo_);
  mesh_vao_ = mesh_vbo_ = color_vbo_ = mesh_ebo_ = scalar_vbo_ = grid_vao_ = grid_vbo_ = 0;
  highlight_vao_ = highlight_ebo_ = 0;
  indices_.clear();
  mesh_index_count_ = grid_vertex_count_ = highlight_index_count_ = 0;
  mesh_vertex_count_ = 0;
  mesh_has_scalars_ = false;
}

void SceneRenderer::set_vertex_scalars(const std::vector<float>& scalars) {
  if (scalars.size() != mesh_vertex_count_) {
    throw Error(ErrorKind::kInternal, "set_vertex_scalars: " + std::to_string(scalars.size()) +
                                          " values for " + std::to_string(mesh_vertex_count_) +
                                          " vertices");
  }
  if (mesh_vertex_count_ == 0) return;
  glBindBuffer(GL_ARRAY_BUFFER, scalar_vbo_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(scalars.size() * sizeof(float)), scalars.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  mesh_has_scalars_ = true;
}

void SceneRenderer::clear_vertex_scalars() {
  mesh_has_scalars_ = false;
}

void SceneRenderer::set_mesh(const TriMesh& mesh, bool file_has_colors) {
  clear_mesh();
  std::vector<MeshVertex> vertices(mesh.n_vertices());
  std::vector<float> colors(mesh.n_vertices() * 3, 0.0f);
  std::vector<glm::vec3> positions(mesh.n_vertices());
  mesh_has_colors_ = file_has_colors && mesh.has_vertex_colors();
  for (const auto vertex : mesh.vertices()) {
    const auto& p = mesh.point(vertex);
    const auto& n = mesh.normal(vertex);
    MeshVertex& out = vertices[vertex.idx()];
    for (int axis = 0; axis < 3; ++axis) {
      out.position[axis] = p[axis];
      out.normal[axis] = n[axis];
      if (mesh_has_colors_)
        colors[std::size_t(vertex.idx()) * 3 + axis] = mesh.color(vertex)[axis] / 255.0f;
    }
    positions[vertex.idx()] = {p[0], p[1], p[2]};
  }
  indices_.reserve(mesh.n_faces() * 3);
  for (const auto face : mesh.faces()) {
    for (const auto vertex : mesh.fv_range(face)) indices_.push_back(GLuint(vertex.idx()));
  }
  mesh_index_count_ = GLsizei(indices_.size());

  glGenBuffers(1, &mesh_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(MeshVertex)), vertices.data(),
               GL_DYNAMIC_DRAW);
  glGenBuffers(1, &color_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(colors.size() * sizeof(float)), colors.data(),
               GL_STATIC_DRAW);
  // The scalars have a buffer of their own: a new joint's weights replace only them.
  const std::vector<float> zeros(vertices.size(), 0.0f);
  glGenBuffers(1, &scalar_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, scalar_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(zeros.size() * sizeof(float)), zeros.data(),
               GL_DYNAMIC_DRAW);
  // Texture coordinates only matter to material shading; set_look fills them.
  const std::vector<float> no_uvs(vertices.size() * 2, 0.0f);
  glGenBuffers(1, &uv_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, uv_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(no_uvs.size() * sizeof(float)), no_uvs.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &mesh_ebo_);
  glGenBuffers(1, &highlight_ebo_);
  glGenBuffers(1, &material_ebo_);
  // Three vertex arrays over the same vertices: every face, the highlighted ones, and every
  // face again ordered by material.
  auto make_vertex_array = [&](GLuint& vao, GLuint ebo) {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
    for (GLuint attribute = 0; attribute < 2; ++attribute) {
      glEnableVertexAttribArray(attribute);
      glVertexAttribPointer(attribute, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                            reinterpret_cast<const void*>(attribute * 3 * sizeof(float)));
    }
    glBindBuffer(GL_ARRAY_BUFFER, color_vbo_);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, scalar_vbo_);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, sizeof(float), nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, uv_vbo_);
    glEnableVertexAttribArray(4);
    glVertexAttribPointer(4, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  };
  make_vertex_array(mesh_vao_, mesh_ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices_.size() * sizeof(GLuint)),
               indices_.data(), GL_STATIC_DRAW);
  make_vertex_array(highlight_vao_, highlight_ebo_);
  make_vertex_array(material_vao_, material_ebo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices_.size() * sizeof(GLuint)),
               indices_.data(), GL_STATIC_DRAW);
  material_ranges_.push_back({0, mesh_index_count_, glm::vec4(1.0f), -1, true});
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  mesh_vertex_count_ = vertices.size();
  rest_box_ = compute_bounding_box(positions);
  upload_grid();
}

void SceneRenderer::set_look(const SurfaceLook& look) {
  const std::size_t faces = indices_.size() / 3;
  if (!look.uvs.empty() && look.uvs.size() != mesh_vertex_count_)
    throw Error(ErrorKind::kInternal, "set_look: " + std::to_string(look.uvs.size()) +
                                          " texture coordinates for " +
                                          std::to_string(mesh_vertex_count_) + " vertices");
  if (!look.face_materials.empty() && look.face_materials.size() != faces)
    throw Error(ErrorKind::kInternal, "set_look: " + std::to_string(look.face_materials.size()) +
                                          " face materials for " + std::to_string(faces) +
                                          " faces");
  if (!look.normal_groups.empty() && look.normal_groups.size() != mesh_vertex_count_)
    throw Error(ErrorKind::kInternal, "set_look: " + std::to_string(look.normal_groups.size()) +
                                          " normal groups for " +
                                          std::to_string(mesh_vertex_count_) + " vertices");
  for (const int group : look.normal_groups)
    if (group < 0 || std::size_t(group) >= mesh_vertex_count_)
      throw Error(ErrorKind::kInternal, "set_look: normal group " + std::to_string(group));
  for (const int material : look.face_materials)
    if (material < -1 || material >= int(look.materials.size()))
      throw Error(ErrorKind::kInternal, "set_look: material " + std::to_string(material) + " of " +
                                            std::to_string(look.materials.size()));
  if (mesh_vertex_count_ == 0) return;
  normal_groups_ = look.normal_groups;  // used from the next update_positions on
  textures_.clear();
  for (const Image& image : look.textures)
    textures_.push_back(image.width > 0 && image.height > 0
                            ? std::make_unique<Texture>(image, Texture::Use::kSurface)
                            : nullptr);
  if (!look.uvs.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, uv_vbo_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(look.uvs.size() * sizeof(glm::vec2)),
                    look.uvs.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }
  // One draw per material: the faces bucketed by it, the default material first.
  const int materials = int(look.materials.size());
  std::vector<std::vector<GLuint>> buckets(std::size_t(materials) + 1);
  for (std::size_t f = 0; f < faces; ++f) {
    const int material = look.face_materials.empty() ? -1 : look.face_materials[f];
    std::vector<GLuint>& bucket = buckets[std::size_t(material + 1)];
    bucket.insert(bucket.end(), indices_.begin() + std::ptrdiff_t(3 * f),
                  indices_.begin() + std::ptrdiff_t(3 * f + 3));
  }
  std::vector<GLuint> ordered;
  ordered.reserve(indices_.size());
  material_ranges_.clear();
  for (int m = -1; m < materials; ++m) {
    const std::vector<GLuint>& bucket = buckets[std::size_t(m + 1)];
    if (bucket.empty()) continue;
    MaterialRange range;
    range.first = GLsizei(ordered.size());
    range.count = GLsizei(bucket.size());
    range.is_default = m < 0;
    if (m >= 0) {
      const SurfaceMaterial& material = look.materials[std::size_t(m)];
      range.base_color = material.base_color;
      const bool drawable = !look.uvs.empty() && material.texture >= 0 &&
                            material.texture < int(textures_.size()) &&
                            textures_[std::size_t(material.texture)] != nullptr;
      range.texture = drawable ? material.texture : -1;
    }
    ordered.insert(ordered.end(), bucket.begin(), bucket.end());
    material_ranges_.push_back(range);
  }
  glBindVertexArray(material_vao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(ordered.size() * sizeof(GLuint)), ordered.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
}

void SceneRenderer::draw_material_surface(const glm::vec4& default_color,
                                          float surface_alpha) const {
  glBindVertexArray(material_vao_);
  glActiveTexture(GL_TEXTURE0);
  mesh_program_->set("base_texture", 0);
  // Opaque materials first, then the see-through ones (alpha below 1) blended over them
  // without writing depth, so what is behind glass still shows.
  for (const bool translucent : {false, true}) {
    for (const MaterialRange& range : material_ranges_) {
      const glm::vec4 color = range.is_default ? default_color : range.base_color;
      if ((color.a < 1.0f) != translucent) continue;
      if (translucent && surface_alpha >= 1.0f) {
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glDepthMask(GL_FALSE);
      }
      mesh_program_->set("surface_alpha", std::min(surface_alpha, color.a));
      mesh_program_->set("material_color", color);
      mesh_program_->set("use_texture", range.texture >= 0 ? 1 : 0);
      glBindTexture(GL_TEXTURE_2D,
                    range.texture >= 0 ? textures_[std::size_t(range.texture)]->id() : 0);
      glDrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(std::size_t(range.first) * sizeof(GLuint)));
    }
  }
  if (surface_alpha >= 1.0f) {
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
  }
  mesh_program_->set("surface_alpha", surface_alpha);
  glBindTexture(GL_TEXTURE_2D, 0);
  mesh_program_->set("use_texture", 0);
  glBindVertexArray(mesh_vao_);
}

void SceneRenderer::set_up_axis(UpAxis axis) {
  if (axis == grid_up_) return;
  grid_up_ = axis;
  if (grid_vao_ != 0) upload_grid();
}

void SceneRenderer::set_highlighted_faces(const std::vector<int>& faces) {
  const int face_count = int(indices_.size() / 3);
  std::vector<GLuint> indices;
  indices.reserve(faces.size() * 3);
  for (const int face : faces) {
    if (face < 0 || face >= face_count)
      throw Error(ErrorKind::kInternal, "set_highlighted_faces: face " + std::to_string(face) +
                                            " of " + std::to_string(face_count));
    for (int corner = 0; corner < 3; ++corner)
      indices.push_back(indices_[std::size_t(face) * 3 + std::size_t(corner)]);
  }
  highlight_index_count_ = GLsizei(indices.size());
  if (indices.empty()) return;
  glBindVertexArray(highlight_vao_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(GLuint)), indices.data(),
               GL_DYNAMIC_DRAW);
  glBindVertexArray(0);
}

void SceneRenderer::update_positions(const std::vector<glm::vec3>& positions) {
  if (positions.size() != mesh_vertex_count_) {
    throw Error(ErrorKind::kInternal, "update_positions: " + std::to_string(positions.size()) +
                                          " positions for " + std::to_string(mesh_vertex_count_) +
                                          " vertices");
  }
  if (mesh_vertex_count_ == 0) return;
  // Unnormalised cross products weight each face by its area, as OpenMesh's normals do.
  std::vector<glm::vec3> normals(positions.size(), glm::vec3(0.0f));
  for (std::size_t i = 0; i + 2 < indices_.size(); i += 3) {
    const GLuint a = indices_[i], b = indices_[i + 1], c = indices_[i + 2];
    const glm::vec3 face = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    normals[a] += face;
    normals[b] += face;
    normals[c] += face;
  }
  if (!normal_groups_.empty()) {
    // A seam's copies get the normal of the whole surface around their point.
    std::vector<glm::vec3> summed(positions.size(), glm::vec3(0.0f));
    for (std::size_t v = 0; v < positions.size(); ++v)
      summed[std::size_t(normal_groups_[v])] += normals[v];
    for (std::size_t v = 0; v < positions.size(); ++v)
      normals[v] = summed[std::size_t(normal_groups_[v])];
  }
  moved_.resize(positions.size() * 6);
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const float length = glm::length(normals[v]);
    const glm::vec3 n = length > 0.0f ? normals[v] / length : glm::vec3(0.0f, 1.0f, 0.0f);
    float* out = &moved_[v * 6];
    out[0] = positions[v].x;
    out[1] = positions[v].y;
    out[2] = positions[v].z;
    out[3] = n.x;
    out[4] = n.y;
    out[5] = n.z;
  }
  glBindBuffer(GL_ARRAY_BUFFER, mesh_vbo_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(moved_.size() * sizeof(float)), moved_.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void SceneRenderer::upload_grid() {
  if (grid_vao_ != 0) {
    glDeleteVertexArrays(1, &grid_vao_);
    glDeleteBuffers(1, &grid_vbo_);
    grid_vao_ = grid_vbo_ = 0;
  }
  // The grid lies under the figure in the view's Y-up frame, whichever mesh axis is up.
  const glm::vec3 a = y_up_from(grid_up_, rest_box_.min), b = y_up_from(grid_up_, rest_box_.max);
  const BoundingBox box{glm::min(a, b), glm::max(a, b)};
  const glm::vec3 size = box.size();
  const float span = std::max({size.x, size.z, 1e-6f});
  const float spacing = round_spacing(span / 6.0f);
  const int half_lines = int(std::ceil(1.5f * span / spacing));
  grid_extent_ = float(half_lines) * spacing;
  grid_center_ = {std::round(box.center().x / spacing) * spacing, box.min.y,
                  std::round(box.center().z / spacing) * spacing};

  std::vector<LineVertex> lines;
  const float y = grid_center_.y;
  auto add_line = [&](glm::vec3 from, glm::vec3 to, glm::vec4 c) {
    lines.push_back({{from.x, from.y, from.z}, {c.r, c.g, c.b, c.a}});
    lines.push_back({{to.x, to.y, to.z}, {c.r, c.g, c.b, c.a}});
  };
  const glm::vec4 minor(0.55f, 0.55f, 0.58f, 0.35f);
  // Blender's axis colours: X red; the ground's other axis is the mesh's Z (blue) for a Y-up
  // mesh, its Y (green) for a Z-up one.
  const glm::vec4 x_axis(0.85f, 0.30f, 0.32f, 0.9f);
  const glm::vec4 z_axis = grid_up_ == UpAxis::kZ ? glm::vec4(0.45f, 0.75f, 0.30f, 0.9f)
                                                  : glm::vec4(0.35f, 0.55f, 0.90f, 0.9f);
  for (int i = -half_lines; i <= half_lines; ++i) {
    const float x = grid_center_.x + float(i) * spacing;
    const float z = grid_center_.z + float(i) * spacing;
    const bool x_is_zero = std::abs(x) < 0.5f * spacing;
    const bool z_is_zero = std::abs(z) < 0.5f * spacing;
    add_line({x, y, grid_center_.z - grid_extent_}, {x, y, grid_center_.z + grid_extent_},
             x_is_zero ? z_axis : minor);
    add_line({grid_center_.x - grid_extent_, y, z}, {grid_center_.x + grid_extent_, y, z},
             z_is_zero ? x_axis : minor);
  }
  grid_vertex_count_ = GLsizei(lines.size());
  glGenVertexArrays(1, &grid_vao_);
  glBindVertexArray(grid_vao_);
  glGenBuffers(1, &grid_vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, grid_vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(lines.size() * sizeof(LineVertex)), lines.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex),
                        reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
}

void SceneRenderer::draw(const OrbitCamera& camera, int width, int height,
                         const ViewportStyle& style) const {
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  background_program_->use();
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  const glm::mat4 view = camera.view_matrix();
  const glm::mat4 projection = camera.projection_matrix(float(width) / float(std::max(height, 1)));

  if (mesh_index_count_ > 0) {
    mesh_program_->use();
    mesh_program_->set("view", view);
    mesh_program_->set("projection", projection);
    const glm::mat3 normal_matrix = glm::inverseTranspose(glm::mat3(view));
    mesh_program_->set("normal_matrix", normal_matrix);
    const bool vertex_colors = style.vertex_colors && mesh_has_colors_;
    mesh_program_->set("use_vertex_color", vertex_colors ? 1 : 0);
    const bool heat_map = style.weights && mesh_has_scalars_;
    const bool material = style.shading == Shading::kMaterial && !heat_map;
    // Solid: the grey (or the vertex colours) as before. Material: the vertex colour (white
    // without) times each face's material; faces without one keep the solid look.
    const glm::vec3 grey(0.72f, 0.70f, 0.66f);
    mesh_program_->set("mesh_color", material ? glm::vec3(1.0f) : grey);
    mesh_program_->set("material_color", glm::vec4(1.0f));
    mesh_program_->set("use_texture", 0);
    mesh_program_->set("use_scalar", heat_map ? 1 : 0);
    mesh_program_->set("wire_pass", 0);
    mesh_program_->set("tint", glm::vec4(0.0f));
    // The heat map's hues need more opacity than the grey surface to read through x-ray.
    mesh_program_->set("surface_alpha", style.xray ? (heat_map ? 0.45f : 0.3f) : 1.0f);
    if (style.xray) {
      // Unsorted see-through faces: without depth writes every layer blends evenly.
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
    }
    glBindVertexArray(mesh_vao_);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);  // lets the wireframe win the depth test against its own faces
    if (material)
      draw_material_surface(glm::vec4(vertex_colors ? glm::vec3(1.0f) : grey, 1.0f),
                            style.xray ? 0.3f : 1.0f);
    else
      glDrawElements(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr);
    mesh_program_->set("material_color", glm::vec4(1.0f));
    mesh_program_->set("mesh_color", grey);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    if (highlight_index_count_ > 0) {
      // The highlighted faces again at the same depth (the same offset): faintly where the
      // surface hides them, then fully where they are in front.
      glBindVertexArray(highlight_vao_);
      mesh_program_->set("tint", kHighlightTint);
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
      glDepthFunc(GL_GREATER);
      mesh_program_->set("surface_alpha", 0.3f);
      glDrawElements(GL_TRIANGLES, highlight_index_count_, GL_UNSIGNED_INT, nullptr);
      glDepthFunc(GL_LEQUAL);
      mesh_program_->set("surface_alpha", style.xray ? 0.6f : 1.0f);
      glDrawElements(GL_TRIANGLES, highlight_index_count_, GL_UNSIGNED_INT, nullptr);
      glDepthFunc(GL_LESS);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      mesh_program_->set("tint", glm::vec4(0.0f));
      glBindVertexArray(mesh_vao_);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (style.wireframe) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
      glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
      mesh_program_->set("wire_pass", 1);
      mesh_program_->set("wire_color", glm::vec4(0.08f, 0.09f, 0.11f, 0.55f));
      glDrawElements(GL_TRIANGLES, mesh_index_count_, GL_UNSIGNED_INT, nullptr);
      glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
    }
  }

  if (style.grid && grid_vertex_count_ > 0) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    line_program_->use();
    line_program_->set("view", camera.display_view_matrix());
    line_program_->set("projection", projection);
    line_program_->set("fade_center", grid_center_);
    line_program_->set("fade_radius", grid_extent_);
    glBindVertexArray(grid_vao_);
    glDrawArrays(GL_LINES, 0, grid_vertex_count_);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
}

}  // namespace a3d
