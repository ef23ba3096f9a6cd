#include "tests/synthetic_meshes.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace a3d::test {

namespace {
constexpr float kPi = 3.14159265358979f;
}

RawMesh make_box(const glm::vec3& lo, const glm::vec3& hi) {
  RawMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  // Each face as a quad listed counter-clockwise from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

RawMesh make_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments) {
  const glm::vec3 axis = glm::normalize(b - a);
  const glm::vec3 helper = std::abs(axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 u = glm::normalize(glm::cross(axis, helper));
  const glm::vec3 v = glm::cross(axis, u);
  RawMesh m;
  for (int end = 0; end < 2; ++end)
    for (int i = 0; i < segments; ++i) {
      const float t = 2.0f * kPi * float(i) / float(segments);
      m.positions.push_back((end ? b : a) + radius * (std::cos(t) * u + std::sin(t) * v));
    }
  const int ca = int(m.positions.size()), cb = ca + 1;
  m.positions.push_back(a);
  m.positions.push_back(b);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.push_back({i, j, segments + j});
    m.triangles.push_back({i, segments + j, segments + i});
    m.triangles.push_back({ca, j, i});
    m.triangles.push_back({cb, segments + i, segments + j});
  }
  return m;
}

RawMesh make_torus(float major, float minor, int major_segments, int minor_segments) {
  RawMesh m;
  for (int i = 0; i < major_segments; ++i) {
    const float s = 2.0f * kPi * float(i) / float(major_segments);
    for (int j = 0; j < minor_segments; ++j) {
      const float t = 2.0f * kPi * float(j) / float(minor_segments);
      const float r = major + minor * std::cos(t);
      m.positions.emplace_back(r * std::cos(s), r * std::sin(s), minor * std::sin(t));
    }
  }
  auto at = [&](int i, int j) {
    return (i % major_segments) * minor_segments + (j % minor_segments);
  };
  for (int i = 0; i < major_segments; ++i)
    for (int j = 0; j < minor_segments; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

RawMesh make_three_armed_star(float length, float half_width) {
  RawMesh star;
  for (int arm = 0; arm < 3; ++arm) {
    const glm::mat4 turn =
        glm::rotate(glm::mat4(1.0f), 2.0f * kPi * float(arm) / 3.0f, glm::vec3(0, 0, 1));
    star = append(std::move(star), transformed(make_box({-half_width, -half_width, -half_width},
                                                        {length, half_width, half_width}),
                                               turn));
  }
  return star;
}

RawMesh make_bent_tube(float length, float radius) {
  return append(make_cylinder({-radius, 0, 0}, {length, 0, 0}, radius),
                make_cylinder({0, -radius, 0}, {0, length, 0}, radius));
}

RawMesh append(RawMesh a, const RawMesh& b) {
  const int shift = int(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  return a;
}

RawMesh transformed(RawMesh mesh, const glm::mat4& transform) {
  for (auto& p : mesh.positions) p = glm::vec3(transform * glm::vec4(p, 1.0f));
  return mesh;
}

RawMesh inverted(RawMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

}  // namespace a3d::test
