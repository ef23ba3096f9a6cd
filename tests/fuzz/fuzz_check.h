// What every fuzz target shares: the input as text, and a hard stop (a crash libFuzzer
// records) when a reader accepts input but returns something inconsistent.
#pragma once

#include "engine/mesh.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace a3d::fuzz {

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

[[noreturn]] inline void inconsistent(const char* what) {
  std::fprintf(stderr, "reader accepted the input but returned %s\n", what);
  std::abort();
}

// A mesh a reader returns: finite positions, every triangle's corners are vertices, colours
// are per vertex.
inline void check_raw_mesh(const RawMesh& mesh) {
  for (const auto& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      inconsistent("a position that is not finite");
  if (!mesh.colors.empty() && mesh.colors.size() != mesh.positions.size())
    inconsistent("a colour count that is not the vertex count");
  for (const auto& triangle : mesh.triangles)
    for (int i = 0; i < 3; ++i)
      if (triangle[i] < 0 || std::size_t(triangle[i]) >= mesh.positions.size())
        inconsistent("a triangle corner that is not a vertex");
}

}  // namespace a3d::fuzz
