#include "tests/descriptor_variants.h"
#include "tests/synthetic_meshes.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace a3d::test {
namespace {

void set_bit(std::vector<std::uint64_t>& bits, std::size_t i) {
  bits[i >> 6] |= std::uint64_t(1) << (i & 63);
}

bool get_bit(const std::vector<std::uint64_t>& bits, std::size_t i) {
  return (bits[i >> 6] >> (i & 63)) & 1;
}

// The coarser levels OR-ed up from the finest, as compute_shape_descriptor makes them.
void coarsen(ShapeDescriptor& d) {
  for (int l = kDescriptorDepth - 2; l >= 0; --l) {
    const DescriptorLevel& fine = d.levels[std::size_t(l + 1)];
    DescriptorLevel& coarse = d.levels[std::size_t(l)];
    std::fill(coarse.core.begin(), coarse.core.end(), 0);
    std::fill(coarse.reach.begin(), coarse.reach.end(), 0);
    const int n = fine.cells, m = coarse.cells;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const std::size_t i = (std::size_t(z) * n + y) * n + x;
          const std::size_t j = (std::size_t(z / 2) * m + y / 2) * m + x / 2;
          if (get_bit(fine.core, i)) set_bit(coarse.core, j);
          if (get_bit(fine.reach, i)) set_bit(coarse.reach, j);
        }
  }
}

}  // namespace

ShapeDescriptor perturbed_descriptor(const ShapeDescriptor& d, double rate, std::mt19937& rng) {
  ShapeDescriptor out = d;
  DescriptorLevel& finest = out.levels.back();
  const int n = finest.cells;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> step(-1, 1);
  std::fill(finest.core.begin(), finest.core.end(), 0);
  std::fill(finest.reach.begin(), finest.reach.end(), 0);
  const DescriptorLevel& before = d.levels.back();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (std::size_t(z) * n + y) * n + x;
        if (get_bit(before.reach, i) && unit(rng) > rate) set_bit(finest.reach, i);
        if (!get_bit(before.core, i)) continue;
        glm::ivec3 c(x, y, z);
        if (unit(rng) < rate) {
          if (unit(rng) < 0.3) continue;
          c = glm::clamp(c + glm::ivec3(step(rng), step(rng), step(rng)), 0, n - 1);
        }
        const std::size_t j = (std::size_t(c.z) * n + c.y) * n + c.x;
        set_bit(finest.core, j);
        set_bit(finest.reach, j);
      }
  coarsen(out);
  std::uniform_real_distribution<double> stretch(0.9, 1.1);
  out.box_size *= glm::dvec3(stretch(rng), stretch(rng), stretch(rng));
  return out;
}

ShapeDescriptor random_descriptor(std::mt19937& rng) {
  ShapeDescriptor d = compute_shape_descriptor(make_box(glm::vec3(0.0f), glm::vec3(1.0f)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DescriptorLevel& finest = d.levels.back();
  const int n = finest.cells;
  std::fill(finest.core.begin(), finest.core.end(), 0);
  std::fill(finest.reach.begin(), finest.reach.end(), 0);
  const double density = 0.002 + 0.2 * unit(rng) * unit(rng);
  const glm::dvec3 centre(unit(rng) * n, unit(rng) * n, unit(rng) * n);
  const double radius = (0.2 + unit(rng)) * n;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (std::size_t(z) * n + y) * n + x;
        const double near = glm::distance(glm::dvec3(x, y, z), centre) < radius ? 1.0 : 0.1;
        const double r = unit(rng);
        if (r < density * near) set_bit(finest.core, i);
        if (r < 1.3 * density * near) set_bit(finest.reach, i);
      }
  set_bit(finest.core, 0);
  set_bit(finest.reach, 0);
  coarsen(d);
  d.box_size = glm::dvec3(0.1 + unit(rng), 0.1 + unit(rng), 0.1 + unit(rng));
  return d;
}

RawMesh moved_copy(const RawMesh& mesh, std::mt19937& rng) {
  const float size = compute_bounding_box(mesh.positions).diagonal();
  std::normal_distribution<float> normal;
  const glm::quat q = glm::normalize(glm::quat(normal(rng), normal(rng), normal(rng), normal(rng)));
  std::uniform_real_distribution<float> shift(-5.0f * size, 5.0f * size), log_scale(-1.0f, 1.0f),
      stretch(1.02f, 1.05f), nudge(-1e-3f * size, 1e-3f * size);
  const glm::mat4 t =
      glm::translate(glm::mat4(1.0f), glm::vec3(shift(rng), shift(rng), shift(rng))) *
      glm::scale(glm::mat4(1.0f), glm::vec3(std::pow(10.0f, log_scale(rng)))) * glm::mat4_cast(q) *
      glm::scale(glm::mat4(1.0f), glm::vec3(stretch(rng), stretch(rng), stretch(rng)));
  RawMesh out = mesh;
  for (auto& p : out.positions)
    p = glm::vec3(t * glm::vec4(p + glm::vec3(nudge(rng), nudge(rng), nudge(rng)), 1.0f));
  return out;
}

}  // namespace a3d::test
