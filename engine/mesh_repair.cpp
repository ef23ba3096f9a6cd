#include "engine/mesh_repair.h"

#include "engine/mesh_report.h"

namespace a3d {

RawMesh cap_boundary_loops(const RawMesh& mesh, int* capped) {
  RawMesh result = mesh;
  int count = 0;
  for (const std::vector<int>& loop : find_boundary_loops(mesh)) {
    if (loop.size() < 3) continue;
    glm::vec3 centroid(0.0f);
    for (const int v : loop) centroid += mesh.positions[std::size_t(v)];
    centroid /= float(loop.size());
    const int centre = int(result.positions.size());
    result.positions.push_back(centroid);
    if (!result.colors.empty()) result.colors.push_back(mesh.colors[std::size_t(loop.front())]);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      result.triangles.push_back({loop[i], loop[(i + 1) % loop.size()], centre});
    }
    ++count;
  }
  if (capped) *capped = count;
  return result;
}

}  // namespace a3d
