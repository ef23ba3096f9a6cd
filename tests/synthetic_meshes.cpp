#include "tests/synthetic_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <unordered_map>
#include <vector>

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

namespace {

// Appends the interpolated grid of a planar quad c0 c1 c2 c3 (nu cells from c0 to c1, nv from
// c0 to c3) or, with `triangle`, of the triangle c0 c1 c2 (nu cells along each side),
// unwelded.
void add_patch(RawMesh& mesh, const glm::vec3& c0, const glm::vec3& c1, const glm::vec3& c2,
               const glm::vec3& c3, bool triangle, int nu, int nv = 0) {
  if (triangle || nv == 0) nv = nu;
  auto at = [&](int i, int j) {
    const float u = float(i) / float(nu), v = float(j) / float(nv);
    if (triangle) return c0 + u * (c1 - c0) + v * (c2 - c0);
    return (1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2 + (1 - u) * v * c3;
  };
  auto add = [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const int base = int(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {a, b, c});
    mesh.triangles.push_back({base, base + 1, base + 2});
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      if (triangle && i + j >= nu) continue;
      add(at(i, j), at(i + 1, j), at(i, j + 1));
      if (!triangle || i + j + 1 < nu) add(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
}

// Merges vertices at the same position (to 1e-4) and turns every triangle's normal away from
// the origin: outward for shapes whose face planes all have the origin behind them.
RawMesh welded_outward(const RawMesh& soup) {
  RawMesh mesh;
  std::map<std::array<long, 3>, int> index;
  std::vector<int> remap(soup.positions.size());
  for (std::size_t i = 0; i < soup.positions.size(); ++i) {
    const glm::vec3& p = soup.positions[i];
    const std::array<long, 3> key = {std::lround(p.x * 1e4f), std::lround(p.y * 1e4f),
                                     std::lround(p.z * 1e4f)};
    const auto [it, added] = index.emplace(key, int(mesh.positions.size()));
    if (added) mesh.positions.push_back(p);
    remap[i] = it->second;
  }
  for (auto t : soup.triangles) {
    std::array<int, 3> w = {remap[std::size_t(t[0])], remap[std::size_t(t[1])],
                            remap[std::size_t(t[2])]};
    const glm::vec3 a = mesh.positions[std::size_t(w[0])], b = mesh.positions[std::size_t(w[1])],
                    c = mesh.positions[std::size_t(w[2])];
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0f) std::swap(w[1], w[2]);
    mesh.triangles.push_back(w);
  }
  return mesh;
}

}  // namespace

RawMesh make_tripod(float length, float half_width, int subdivisions) {
  const float side = 2.0f * half_width;
  const float corner_radius = side / std::sqrt(3.0f);
  std::array<glm::vec3, 3> top, bottom;
  for (int k = 0; k < 3; ++k) {
    const float angle = kPi / 2.0f + 2.0f * kPi * float(k) / 3.0f;
    const glm::vec2 p = corner_radius * glm::vec2(std::cos(angle), std::sin(angle));
    top[std::size_t(k)] = {p.x, p.y, half_width};
    bottom[std::size_t(k)] = {p.x, p.y, -half_width};
  }
  RawMesh soup;
  const int n = subdivisions;
  add_patch(soup, top[0], top[1], top[2], top[2], true, n);
  add_patch(soup, bottom[0], bottom[2], bottom[1], bottom[1], true, n);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t l = (k + 1) % 3;
    const glm::vec3 mid = 0.5f * (top[k] + top[l]);
    const glm::vec3 out = length * glm::normalize(glm::vec3(mid.x, mid.y, 0.0f));
    const int m = n * std::max(1, int(std::lround(length / side)));
    add_patch(soup, top[k], top[k] + out, top[l] + out, top[l], false, m, n);
    add_patch(soup, bottom[k], bottom[k] + out, bottom[l] + out, bottom[l], false, m, n);
    add_patch(soup, bottom[k], bottom[k] + out, top[k] + out, top[k], false, m, n);
    add_patch(soup, bottom[l], bottom[l] + out, top[l] + out, top[l], false, m, n);
    // A pointed tip, so each arm has one farthest point rather than four corners.
    const glm::vec3 tip = 0.5f * (bottom[k] + top[l]) + out + half_width * glm::normalize(out);
    add_patch(soup, bottom[k] + out, bottom[l] + out, tip, tip, true, n);
    add_patch(soup, bottom[l] + out, top[l] + out, tip, tip, true, n);
    add_patch(soup, top[l] + out, top[k] + out, tip, tip, true, n);
    add_patch(soup, top[k] + out, bottom[k] + out, tip, tip, true, n);
  }
  return welded_outward(soup);
}

RawMesh make_capsule(float radius, float length, int segments, float spacing) {
  // The profile from the left pole to the right: (x, distance from the axis).
  std::vector<glm::vec2> profile;
  const int cap_rings = 8;
  for (int i = 1; i <= cap_rings; ++i) {
    const float a = 0.5f * kPi * float(i) / float(cap_rings);
    profile.push_back({-0.5f * length - radius * std::cos(a), radius * std::sin(a)});
  }
  const int straight = std::max(1, int(std::lround(length / spacing)));
  for (int i = 1; i < straight; ++i)
    profile.push_back({-0.5f * length + length * float(i) / float(straight), radius});
  for (int i = cap_rings; i >= 1; --i) {
    const float a = 0.5f * kPi * float(i) / float(cap_rings);
    profile.push_back({0.5f * length + radius * std::cos(a), radius * std::sin(a)});
  }
  RawMesh mesh;
  mesh.positions.push_back({-0.5f * length - radius, 0, 0});
  for (const glm::vec2& p : profile)
    for (int s = 0; s < segments; ++s) {
      const float a = 2.0f * kPi * float(s) / float(segments);
      mesh.positions.push_back({p.x, p.y * std::cos(a), p.y * std::sin(a)});
    }
  mesh.positions.push_back({0.5f * length + radius, 0, 0});
  const int rings = int(profile.size());
  const int last = int(mesh.positions.size()) - 1;
  auto at = [&](int ring, int s) { return 1 + ring * segments + (s % segments); };
  // Outward: with the angle turning from +y to +z, a ring's order is counter-clockwise seen
  // from -x, so the left pole fan runs backwards.
  for (int s = 0; s < segments; ++s) {
    mesh.triangles.push_back({0, at(0, s + 1), at(0, s)});
    mesh.triangles.push_back({last, at(rings - 1, s), at(rings - 1, s + 1)});
  }
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      mesh.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      mesh.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  return mesh;
}

RawMesh make_bent_tube(float length, float radius) {
  return append(make_cylinder({-radius, 0, 0}, {length, 0, 0}, radius),
                make_cylinder({0, -radius, 0}, {0, length, 0}, radius));
}

RawMesh make_sphere(const glm::vec3& centre, float radius, int segments, int rings) {
  RawMesh m;
  m.positions.push_back(centre + glm::vec3(0, 0, radius));
  for (int r = 1; r < rings; ++r) {
    const float polar = kPi * float(r) / float(rings);
    for (int s = 0; s < segments; ++s) {
      const float azimuth = 2.0f * kPi * float(s) / float(segments);
      m.positions.push_back(centre + radius * glm::vec3(std::sin(polar) * std::cos(azimuth),
                                                        std::sin(polar) * std::sin(azimuth),
                                                        std::cos(polar)));
    }
  }
  const int south = int(m.positions.size());
  m.positions.push_back(centre - glm::vec3(0, 0, radius));
  auto at = [&](int ring, int s) { return 1 + (ring - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({0, at(1, s), at(1, s + 1)});
    m.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  }
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  return m;
}

RawMesh make_open_cylinder(const glm::vec3& a, const glm::vec3& b, float radius, int segments) {
  RawMesh m = make_cylinder(a, b, radius, segments);
  // make_cylinder's caps are its last two triangles of every four, around its last two points.
  RawMesh open;
  open.positions.assign(m.positions.begin(), m.positions.end() - 2);
  for (std::size_t t = 0; t < m.triangles.size(); t += 4) {
    open.triangles.push_back(m.triangles[t]);
    open.triangles.push_back(m.triangles[t + 1]);
  }
  return open;
}

RawMesh make_card(const glm::vec3& corner, const glm::vec3& u, const glm::vec3& v) {
  RawMesh m;
  m.positions = {corner, corner + u, corner + u + v, corner + v};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

namespace {

struct Capsule {
  glm::vec3 a, b;
  float radius;
};
struct RoundedBox {
  glm::vec3 centre, half;  // half extents of the inner box
  float rounding;
};

float capsule_distance(const Capsule& c, const glm::vec3& p) {
  const glm::vec3 ab = c.b - c.a;
  const float t = std::clamp(glm::dot(p - c.a, ab) / glm::dot(ab, ab), 0.0f, 1.0f);
  return glm::length(p - (c.a + t * ab)) - c.radius;
}
float rounded_box_distance(const RoundedBox& box, const glm::vec3& p) {
  const glm::vec3 q = glm::abs(p - box.centre) - box.half;
  return glm::length(glm::max(q, glm::vec3(0.0f))) + std::min(std::max({q.x, q.y, q.z}), 0.0f) -
         box.rounding;
}

// Grid coordinates from `lo` to `hi`: `fine` spacing inside the intervals `fine_at`, `coarse`
// elsewhere.
std::vector<float> axis_samples(float lo, float hi, float coarse, float fine,
                                const std::vector<std::pair<float, float>>& fine_at) {
  std::vector<float> out;
  for (float x = lo; x <= hi;) {
    out.push_back(x);
    bool in_fine = false;
    for (const auto& [a, b] : fine_at) in_fine = in_fine || (x + coarse > a && x < b);
    x += in_fine ? fine : coarse;
  }
  return out;
}

// Marching tetrahedra (six tetrahedra a cube around its main diagonal, the same split in every
// cube, so neighbouring cubes share their faces' triangulation) over the rectilinear grid
// xs x ys x zs of `distance` (negative inside): a closed, welded, outward surface.
RawMesh mesh_implicit(const std::function<float(const glm::vec3&)>& distance,
                      const std::vector<float>& xs, const std::vector<float>& ys,
                      const std::vector<float>& zs) {
  const std::size_t nx = xs.size(), ny = ys.size(), nz = zs.size();
  auto index = [&](std::size_t x, std::size_t y, std::size_t z) { return (z * ny + y) * nx + x; };
  auto point = [&](std::size_t i) {
    return glm::vec3(xs[i % nx], ys[(i / nx) % ny], zs[i / (nx * ny)]);
  };
  std::vector<float> value(nx * ny * nz);
  for (std::size_t i = 0; i < value.size(); ++i) {
    // No grid point on or next to the surface, so that no two vertices come close enough to be
    // welded (the distance is 1-Lipschitz: a vertex lies at least |value| from a grid point).
    value[i] = distance(point(i));
    if (std::abs(value[i]) < 4e-5f) value[i] = value[i] < 0.0f ? -4e-5f : 4e-5f;
  }
  RawMesh mesh;
  std::unordered_map<std::uint64_t, int> vertex_on_edge;
  auto vertex = [&](std::size_t a, std::size_t b) {
    const std::uint64_t key = std::uint64_t(std::min(a, b)) * value.size() + std::max(a, b);
    const auto [it, added] = vertex_on_edge.try_emplace(key, int(mesh.positions.size()));
    if (added) {
      const float t = value[a] / (value[a] - value[b]);
      mesh.positions.push_back(point(a) + t * (point(b) - point(a)));
    }
    return it->second;
  };
  auto emit = [&](int p, int q, int r, const glm::vec3& outward) {
    const glm::vec3 n = glm::cross(mesh.positions[std::size_t(q)] - mesh.positions[std::size_t(p)],
                                   mesh.positions[std::size_t(r)] - mesh.positions[std::size_t(p)]);
    if (glm::dot(n, outward) < 0.0f) std::swap(q, r);
    mesh.triangles.push_back({p, q, r});
  };
  static constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                      {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (std::size_t z = 0; z + 1 < nz; ++z)
    for (std::size_t y = 0; y + 1 < ny; ++y)
      for (std::size_t x = 0; x + 1 < nx; ++x) {
        std::array<std::size_t, 8> corner{};
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          corner[std::size_t(c)] = index(x + (c & 1), y + (c >> 1 & 1), z + (c >> 2 & 1));
          inside += value[corner[std::size_t(c)]] < 0.0f;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& tet : kTets) {
          std::vector<std::size_t> in, out;
          for (int k : tet) {
            const std::size_t g = corner[std::size_t(k)];
            (value[g] < 0.0f ? in : out).push_back(g);
          }
          if (in.empty() || out.empty()) continue;
          glm::vec3 from(0.0f), to(0.0f);
          for (std::size_t g : in) from += point(g) / float(in.size());
          for (std::size_t g : out) to += point(g) / float(out.size());
          const glm::vec3 outward = to - from;
          if (in.size() == 1 || out.size() == 1) {
            const std::size_t lone = in.size() == 1 ? in[0] : out[0];
            const auto& others = in.size() == 1 ? out : in;
            emit(vertex(lone, others[0]), vertex(lone, others[1]), vertex(lone, others[2]),
                 outward);
          } else {
            const int ac = vertex(in[0], out[0]), ad = vertex(in[0], out[1]);
            const int bd = vertex(in[1], out[1]), bc = vertex(in[1], out[0]);
            emit(ac, ad, bd, outward);
            emit(ac, bd, bc, outward);
          }
        }
      }
  return mesh;
}

struct FigureFinger {
  glm::vec3 base, direction;
  float length, radius;
};
// The left hand's fingers (x > 0), thumb first, then index to pinky.
std::vector<FigureFinger> figure_fingers() {
  auto fanned = [](float y, float degrees, float length) {
    const float a = degrees * kPi / 180.0f;
    return FigureFinger{{0.89f, y, 0.0f}, {std::cos(a), std::sin(a), 0.0f}, length, 0.011f};
  };
  return {{{0.82f, 1.45f, 0.004f}, glm::normalize(glm::vec3(0.55f, 0.83f, 0.05f)), 0.075f, 0.013f},
          fanned(1.453f, 28.0f, 0.085f),
          fanned(1.431f, 9.0f, 0.095f),
          fanned(1.409f, -9.0f, 0.088f),
          fanned(1.387f, -28.0f, 0.07f)};
}

}  // namespace

std::vector<glm::vec3> figure_fingertips(bool left) {
  std::vector<glm::vec3> tips;
  for (const FigureFinger& f : figure_fingers()) {
    glm::vec3 tip = f.base + f.length * f.direction;
    if (!left) tip.x = -tip.x;
    tips.push_back(tip);
  }
  return tips;
}

RawMesh make_fingered_figure(bool mittens) {
  std::vector<Capsule> capsules;
  std::vector<RoundedBox> boxes;
  capsules.push_back({{0.0f, 0.98f, 0.0f}, {0.0f, 1.40f, 0.0f}, 0.16f});    // torso
  capsules.push_back({{0.0f, 1.40f, 0.0f}, {0.0f, 1.60f, 0.0f}, 0.055f});   // neck
  capsules.push_back({{0.0f, 1.72f, 0.01f}, {0.0f, 1.74f, 0.01f}, 0.11f});  // head
  for (const float side : {1.0f, -1.0f}) {
    auto at = [side](float x, float y, float z) { return glm::vec3(side * x, y, z); };
    capsules.push_back({at(0.10f, 0.98f, 0.0f), at(0.11f, 0.52f, 0.01f), 0.075f});    // thigh
    capsules.push_back({at(0.11f, 0.52f, 0.01f), at(0.11f, 0.09f, 0.0f), 0.055f});    // shin
    capsules.push_back({at(0.11f, 0.06f, -0.02f), at(0.11f, 0.045f, 0.16f), 0.04f});  // foot
    capsules.push_back({at(0.12f, 1.42f, 0.0f), at(0.48f, 1.42f, 0.0f), 0.055f});     // upper arm
    capsules.push_back({at(0.48f, 1.42f, 0.0f), at(0.80f, 1.42f, 0.0f), 0.042f});     // forearm
    boxes.push_back({at(0.855f, 1.42f, 0.0f), {0.05f, 0.04f, 0.012f}, 0.009f});       // palm
    const std::vector<FigureFinger> fingers = figure_fingers();
    for (std::size_t f = 0; f < fingers.size(); ++f) {
      if (mittens && f > 0) continue;
      const FigureFinger& finger = fingers[f];
      const glm::vec3 base = at(finger.base.x, finger.base.y, finger.base.z);
      const glm::vec3 direction = at(finger.direction.x, finger.direction.y, finger.direction.z);
      capsules.push_back({base, base + finger.length * direction, finger.radius});
    }
    if (mittens) boxes.push_back({at(0.945f, 1.42f, 0.0f), {0.045f, 0.04f, 0.002f}, 0.01f});
  }
  const auto distance = [&](const glm::vec3& p) {
    float d = 1e9f;
    for (const Capsule& c : capsules) d = std::min(d, capsule_distance(c, p));
    for (const RoundedBox& b : boxes) d = std::min(d, rounded_box_distance(b, p));
    return d;
  };
  const float fine = 0.004f, coarse = 0.016f;
  return mesh_implicit(
      distance, axis_samples(-1.03f, 1.03f, coarse, fine, {{-1.02f, -0.77f}, {0.77f, 1.02f}}),
      axis_samples(-0.02f, 1.87f, coarse, fine, {{1.33f, 1.53f}}),
      axis_samples(-0.2f, 0.24f, coarse, fine, {{-0.03f, 0.035f}}));
}

RawMesh split_every_face(const RawMesh& mesh) {
  RawMesh split;
  for (const auto& t : mesh.triangles) {
    const int base = int(split.positions.size());
    for (int corner : t) split.positions.push_back(mesh.positions[std::size_t(corner)]);
    split.triangles.push_back({base, base + 1, base + 2});
  }
  return split;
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
