#include "engine/raw_mesh.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace a3d {

float BoundingBox::diagonal() const {
  return glm::length(size());
}

BoundingBox compute_bounding_box(const std::vector<glm::vec3>& positions) {
  BoundingBox box;
  if (positions.empty()) return box;
  box.min = box.max = positions.front();
  for (const glm::vec3& p : positions) {
    box.min = glm::min(box.min, p);
    box.max = glm::max(box.max, p);
  }
  return box;
}

}  // namespace a3d
