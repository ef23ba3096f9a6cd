#include "skeleton/skeleton_metrics.h"

#include "engine/error.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>

namespace a3d {

namespace {

// Brute force: skeletons have tens of joints, and an exact answer is what a metric needs.
double distance_to_nearest(const glm::dvec3& point, const std::vector<glm::dvec3>& set) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const glm::dvec3& q : set) nearest = std::min(nearest, glm::distance(point, q));
  return nearest;
}

double mean_distance_to_nearest(const std::vector<glm::dvec3>& from,
                                const std::vector<glm::dvec3>& to) {
  double sum = 0.0;
  for (const glm::dvec3& p : from) sum += distance_to_nearest(p, to);
  return sum / double(from.size());
}

}  // namespace

double chamfer_joint_distance(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b,
                              double diagonal) {
  if (!(diagonal > 0.0) || !std::isfinite(diagonal))
    throw Error(ErrorKind::kInternal,
                "chamfer_joint_distance: the diagonal must be a positive number");
  if (a.empty() && b.empty()) return 0.0;
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  return 0.5 * (mean_distance_to_nearest(a, b) + mean_distance_to_nearest(b, a)) / diagonal;
}

double limb_tip_recall(const std::vector<glm::dvec3>& tips,
                       const std::vector<glm::dvec3>& our_end_joints, double radius) {
  if (tips.empty()) throw Error(ErrorKind::kInternal, "limb_tip_recall: there are no tips to find");
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw Error(ErrorKind::kInternal, "limb_tip_recall: the radius must be a finite number >= 0");
  const auto found = std::count_if(tips.begin(), tips.end(), [&](const glm::dvec3& tip) {
    return distance_to_nearest(tip, our_end_joints) <= radius;
  });
  return double(found) / double(tips.size());
}

std::vector<glm::dvec3> end_joint_positions(const Skeleton& skeleton) {
  std::vector<int> degree(skeleton.joints.size(), 0);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < 0) continue;
    ++degree[j];
    ++degree[std::size_t(parent)];
  }
  for (const auto& [a, b] : skeleton.cut_bones) {
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
  }
  std::vector<glm::dvec3> ends;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (degree[j] <= 1) ends.push_back(skeleton.joints[j].position);
  }
  return ends;
}

std::vector<glm::dvec3> joint_positions(const Skeleton& skeleton) {
  std::vector<glm::dvec3> positions;
  positions.reserve(skeleton.joints.size());
  for (const Joint& joint : skeleton.joints) positions.push_back(joint.position);
  return positions;
}

}  // namespace a3d
