#include "engine/media/thumbnail.h"

#include "engine/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace a3d {

Image render_thumbnail(const RawMesh& mesh, UpAxis up, int size) {
  Image image{size, size, std::vector<std::uint8_t>(std::size_t(size) * std::size_t(size) * 4)};
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {  // the viewport's gradient, darker at the bottom
      std::uint8_t* p = &image.rgba[(std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4];
      const float t = float(y) / float(std::max(size - 1, 1));
      p[0] = std::uint8_t(72 - 30 * t);
      p[1] = std::uint8_t(76 - 30 * t);
      p[2] = std::uint8_t(86 - 32 * t);
      p[3] = 255;
    }
  if (mesh.positions.empty() || mesh.triangles.empty()) return image;

  const BoundingBox box = compute_bounding_box(mesh.positions);
  OrbitCamera camera;
  camera.set_up_axis(up);
  camera.frame(box, 1.0f);
  const glm::mat4 transform = camera.projection_matrix(1.0f) * camera.view_matrix();
  const glm::vec3 light = glm::normalize(glm::vec3(-0.4f, 0.6f, 0.7f));
  const glm::mat3 view(camera.view_matrix());

  std::vector<float> depth(std::size_t(size) * std::size_t(size),
                           std::numeric_limits<float>::infinity());
  auto to_screen = [&](const glm::vec3& p) {
    const glm::vec4 c = transform * glm::vec4(p, 1.0f);
    return glm::vec3((c.x / c.w * 0.5f + 0.5f) * float(size),
                     (0.5f - c.y / c.w * 0.5f) * float(size), c.z / c.w);
  };
  for (const auto& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[std::size_t(t[0])], b = mesh.positions[std::size_t(t[1])],
                    c = mesh.positions[std::size_t(t[2])];
    glm::vec3 n = glm::cross(b - a, c - a);
    if (glm::length(n) <= 0.0f) continue;
    n = glm::normalize(view * glm::normalize(n));
    // Lit from the viewport's light, both sides (a flipped face still reads as surface).
    const float shade = 0.35f + 0.65f * std::abs(glm::dot(n, light));
    const glm::vec3 sa = to_screen(a), sb = to_screen(b), sc = to_screen(c);
    const float area = (sb.x - sa.x) * (sc.y - sa.y) - (sb.y - sa.y) * (sc.x - sa.x);
    if (std::abs(area) < 1e-12f) continue;
    const int x0 = std::max(0, int(std::floor(std::min({sa.x, sb.x, sc.x}))));
    const int x1 = std::min(size - 1, int(std::ceil(std::max({sa.x, sb.x, sc.x}))));
    const int y0 = std::max(0, int(std::floor(std::min({sa.y, sb.y, sc.y}))));
    const int y1 = std::min(size - 1, int(std::ceil(std::max({sa.y, sb.y, sc.y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const float px = float(x) + 0.5f, py = float(y) + 0.5f;
        const float w0 = ((sb.x - px) * (sc.y - py) - (sb.y - py) * (sc.x - px)) / area;
        const float w1 = ((sc.x - px) * (sa.y - py) - (sc.y - py) * (sa.x - px)) / area;
        const float w2 = 1.0f - w0 - w1;
        if (w0 < 0.0f || w1 < 0.0f || w2 < 0.0f) continue;
        const float z = w0 * sa.z + w1 * sb.z + w2 * sc.z;
        float& nearest = depth[std::size_t(y) * std::size_t(size) + std::size_t(x)];
        if (!(z < nearest)) continue;
        nearest = z;
        std::uint8_t* p = &image.rgba[(std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4];
        p[0] = std::uint8_t(200 * shade);
        p[1] = std::uint8_t(196 * shade);
        p[2] = std::uint8_t(188 * shade);
      }
  }
  return image;
}

}  // namespace a3d
