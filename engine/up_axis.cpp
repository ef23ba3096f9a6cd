#include "engine/up_axis.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <vector>

namespace a3d {
namespace {

constexpr float kFootSlab = 0.03f;       // of the height along the candidate axis
constexpr float kFootprintCell = 0.02f;  // of the bounding-box diagonal
constexpr float kTallerTie = 1.05f;
constexpr double kFeetApart = 0.1;  // of the width across X

// The separate contacts of the mesh's lowest slab along `up` (1 = Y, 2 = Z): the surface's
// edges within the slab, sampled at half a cell onto the plane of the other two axes, and
// the marked cells' 8-connected groups of comparable size counted; contacts all in one line
// along the midline count as one.
int count_foot_contacts(const RawMesh& mesh, const BoundingBox& box, int up) {
  const int a = 0, b = up == 1 ? 2 : 1;
  const float cell = std::max(kFootprintCell * box.diagonal(), 1e-12f);
  const float top = box.min[up] + kFootSlab * (box.max[up] - box.min[up]);
  const int nx = int(std::ceil((box.max[a] - box.min[a]) / cell)) + 1;
  const int ny = int(std::ceil((box.max[b] - box.min[b]) / cell)) + 1;
  std::vector<char> marked(std::size_t(nx) * std::size_t(ny), 0);
  auto mark = [&](const glm::vec3& p) {
    const int x = std::clamp(int((p[a] - box.min[a]) / cell), 0, nx - 1);
    const int y = std::clamp(int((p[b] - box.min[b]) / cell), 0, ny - 1);
    marked[std::size_t(y) * std::size_t(nx) + std::size_t(x)] = 1;
  };
  for (const auto& triangle : mesh.triangles)
    for (int corner = 0; corner < 3; ++corner) {
      glm::vec3 p = mesh.positions[std::size_t(triangle[std::size_t(corner)])];
      glm::vec3 q = mesh.positions[std::size_t(triangle[std::size_t((corner + 1) % 3)])];
      if (p[up] > q[up]) std::swap(p, q);
      if (p[up] > top) continue;
      if (q[up] > top) q = p + (q - p) * ((top - p[up]) / (q[up] - p[up]));  // clip to the slab
      const float length = std::hypot(q[a] - p[a], q[b] - p[b]);
      const int steps = std::min(int(length / (0.5f * cell)) + 1, 4 * (nx + ny));
      for (int s = 0; s <= steps; ++s) mark(p + (q - p) * (float(s) / float(steps)));
    }
  std::vector<int> sizes;      // cells per contact
  std::vector<double> mean_x;  // and where it is across X, in cells
  std::vector<int> stack;
  for (std::size_t start = 0; start < marked.size(); ++start) {
    if (marked[start] != 1) continue;
    sizes.push_back(0);
    mean_x.push_back(0.0);
    marked[start] = 2;
    stack.assign(1, int(start));
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = c % nx, cy = c / nx;
      ++sizes.back();
      mean_x.back() += cx;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
          char& m = marked[std::size_t(y) * std::size_t(nx) + std::size_t(x)];
          if (m != 1) continue;
          m = 2;
          stack.push_back(y * nx + x);
        }
    }
  }
  // Feet come in like sizes; a figure lying on its front touches with its belly and, far
  // smaller, its nose or toes: only contacts of a quarter of the largest's size count.
  // And feet stand apart across X, the left-right axis of both conventions, where a figure
  // lying on its front touches along its midline (belly and face, one behind the other).
  const int largest = sizes.empty() ? 0 : *std::max_element(sizes.begin(), sizes.end());
  int feet = 0;
  double left = nx, right = 0.0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (4 * sizes[k] < largest) continue;
    ++feet;
    left = std::min(left, mean_x[k] / sizes[k]);
    right = std::max(right, mean_x[k] / sizes[k]);
  }
  return feet >= 2 && right - left < kFeetApart * nx ? 1 : feet;
}

}  // namespace

std::string_view up_axis_name(UpAxis axis) {
  return axis == UpAxis::kZ ? "z" : "y";
}

std::optional<UpAxis> parse_up_axis(std::string_view text) {
  if (text.size() != 1) return std::nullopt;
  const char c = char(std::tolower(static_cast<unsigned char>(text[0])));
  if (c == 'y') return UpAxis::kY;
  if (c == 'z') return UpAxis::kZ;
  return std::nullopt;
}

UpAxisChoice guess_up_axis(const RawMesh& mesh) {
  UpAxisChoice choice;
  choice.source = "shape";
  if (mesh.positions.empty() || mesh.triangles.empty()) {
    choice.evidence = "no surface: Y, the OBJ and glTF convention";
    return choice;
  }
  const BoundingBox box = compute_bounding_box(mesh.positions);
  const int y_contacts = count_foot_contacts(mesh, box, 1);
  const int z_contacts = count_foot_contacts(mesh, box, 2);
  const glm::vec3 size = box.size();
  char text[160];
  // Feet decide when one axis stands on clearly more of them: at least two, and half as many
  // again as the other (a spider's six legs against the two ends of its body).
  const int more = std::max(y_contacts, z_contacts), fewer = std::min(y_contacts, z_contacts);
  if (more >= 2 && 2 * more >= 3 * fewer) {
    const bool on_y = y_contacts > z_contacts;
    choice.axis = on_y ? UpAxis::kY : UpAxis::kZ;
    std::snprintf(text, sizeof text, "stands on %d separate contacts along %s (%d along %s)", more,
                  on_y ? "Y" : "Z", fewer, on_y ? "Z" : "Y");
  } else {
    choice.axis = size.z > kTallerTie * size.y ? UpAxis::kZ : UpAxis::kY;
    std::snprintf(text, sizeof text, "%s (height %g along Y, %g along Z; %d and %d contacts)",
                  choice.axis == UpAxis::kZ ? "taller along Z" : "taller along Y, or a tie",
                  double(size.y), double(size.z), y_contacts, z_contacts);
  }
  choice.evidence = text;
  return choice;
}

glm::mat4 y_up_from(UpAxis axis) {
  if (axis == UpAxis::kY) return glm::mat4(1.0f);
  // Columns are the images of X, Y, Z: X stays, Y goes to -Z, Z goes to Y.
  return glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 0, -1, 0), glm::vec4(0, 1, 0, 0),
                   glm::vec4(0, 0, 0, 1));
}

glm::dvec3 up_vector(UpAxis axis) {
  return axis == UpAxis::kZ ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
}

glm::vec3 y_up_from(UpAxis axis, const glm::vec3& v) {
  return axis == UpAxis::kZ ? glm::vec3(v.x, v.z, -v.y) : v;
}

glm::dvec3 y_up_from(UpAxis axis, const glm::dvec3& v) {
  return axis == UpAxis::kZ ? glm::dvec3(v.x, v.z, -v.y) : v;
}

}  // namespace a3d
