// An imported scene's surface as bytes, for fuzz_parts: what a reader hands over (finite
// positions, corners that are vertices) in a form libFuzzer's byte mutations damage as a file's
// binary buffer is damaged (a flipped exponent bit, a changed index).
//
// Layout, little-endian, no header to get past: u16 vertex count V, u16 triangle count T,
// V positions as three float32, T triangles as three u16 corners (taken modulo V). A shorter
// input holds the vertices and triangles that fit.
#pragma once

#include "engine/raw_mesh.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

namespace a3d::fuzz {

constexpr std::size_t kSceneBytesMaxVertices = 65535;

inline std::string scene_bytes(const RawMesh& mesh) {
  std::string out;
  auto put16 = [&](std::uint16_t v) {
    out.push_back(char(v & 0xff));
    out.push_back(char(v >> 8));
  };
  put16(std::uint16_t(mesh.positions.size()));
  put16(std::uint16_t(mesh.triangles.size()));
  for (const glm::vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) {
      char bytes[4];
      std::memcpy(bytes, &p[k], 4);
      out.append(bytes, 4);
    }
  for (const auto& t : mesh.triangles)
    for (int v : t) put16(std::uint16_t(v));
  return out;
}

// The mesh the bytes describe; none where a position is not finite (readers refuse those).
inline std::optional<RawMesh> mesh_of_scene_bytes(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return std::nullopt;
  auto get16 = [&](std::size_t at) { return std::uint16_t(data[at] | (data[at + 1] << 8)); };
  std::size_t vertices = get16(0), triangles = get16(2);
  std::size_t at = 4;
  vertices = std::min(vertices, (size - at) / 12);
  RawMesh mesh;
  mesh.positions.resize(vertices);
  for (std::size_t v = 0; v < vertices; ++v, at += 12) {
    std::memcpy(&mesh.positions[v][0], data + at, 12);
    const glm::vec3& p = mesh.positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return std::nullopt;
  }
  if (vertices == 0) return mesh;
  triangles = std::min(triangles, (size - at) / 6);
  mesh.triangles.resize(triangles);
  for (std::size_t t = 0; t < triangles; ++t, at += 6)
    for (std::size_t k = 0; k < 3; ++k) mesh.triangles[t][k] = int(get16(at + 2 * k) % vertices);
  return mesh;
}

}  // namespace a3d::fuzz
