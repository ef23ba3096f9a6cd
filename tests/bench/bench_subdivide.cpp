// bench_subdivide IN OUT N: every triangle of IN cut into N*N (each edge in N, the new points on
// the flat triangle), written to OUT. The shape and its topology stay; only the face count
// grows, so a shared character stands in for a production-sized one in the window benchmarks
// (armadillo.off with N = 5: 1300000 faces).
#include "engine/mesh_io.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>
#include <utility>

namespace {

// A point of the triangle's barycentric grid: weights (i, j, k) of its corners, i + j + k = N.
struct GridPoint {
  int i, j, k;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || std::atoi(argv[3]) < 1) {
    std::fprintf(stderr, "usage: bench_subdivide IN OUT N (N >= 1)\n");
    return 2;
  }
  const int n = std::atoi(argv[3]);
  try {
    a3d::MeshWarnings warnings;
    const a3d::RawMesh in = a3d::read_raw_mesh(argv[1], warnings);
    a3d::RawMesh out;
    out.positions = in.positions;
    // A point on an edge belongs to both triangles beside it: found by its two corners and how
    // far along it lies from the lower-numbered one, so neighbours share it and no crack opens.
    std::map<std::pair<std::pair<int, int>, int>, int> edge_points;
    std::map<std::pair<int, int>, int> inside_points;
    for (const std::array<int, 3>& triangle : in.triangles) {
      inside_points.clear();
      auto point = [&](GridPoint p) {
        const int w[3] = {p.i, p.j, p.k};
        int nonzero = 0;
        for (const int x : w) nonzero += x > 0;
        if (nonzero == 1)
          for (int c = 0; c < 3; ++c)
            if (w[c] == n) return triangle[std::size_t(c)];
        glm::vec3 position(0.0f);
        for (int c = 0; c < 3; ++c)
          position += float(w[c]) / float(n) * in.positions[std::size_t(triangle[std::size_t(c)])];
        if (nonzero == 2) {
          int a = -1, b = -1, wa = 0;
          for (int c = 0; c < 3; ++c)
            if (w[c] > 0) {
              if (a < 0) {
                a = triangle[std::size_t(c)];
                wa = w[c];
              } else {
                b = triangle[std::size_t(c)];
              }
            }
          if (a > b) {
            std::swap(a, b);
            wa = n - wa;
          }
          const auto [it, added] = edge_points.try_emplace({{a, b}, wa}, int(out.positions.size()));
          if (added) out.positions.push_back(position);
          return it->second;
        }
        // Inside the triangle: shared by the small triangles around it, and by no other.
        const auto [it, added] = inside_points.try_emplace({p.i, p.j}, int(out.positions.size()));
        if (added) out.positions.push_back(position);
        return it->second;
      };
      // Triangles pointing like the original (the row below each grid point), then the ones
      // between them, turned the other way; both keep the original's winding.
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n - i; ++j) {
          const int k = n - 1 - i - j;
          out.triangles.push_back(
              {point({i + 1, j, k}), point({i, j + 1, k}), point({i, j, k + 1})});
        }
      for (int i = 0; i + 1 < n; ++i)
        for (int j = 0; j < n - 1 - i; ++j) {
          const int k = n - 2 - i - j;
          out.triangles.push_back(
              {point({i, j + 1, k + 1}), point({i + 1, j, k + 1}), point({i + 1, j + 1, k})});
        }
    }
    a3d::write_mesh(argv[2], out);
    std::printf("%s: %zu vertices, %zu faces\n", argv[2], out.positions.size(),
                out.triangles.size());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_subdivide: %s\n", error.what());
    return 1;
  }
  return 0;
}
