#include "skeleton/skeleton.h"

#include "engine/mesh_queries.h"
#include "engine/union_find.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>

namespace a3d {
namespace {

struct Edge {
  int to;
  double length;
};

// Longest shortest-path distance from `source` to any joint of its component.
double eccentricity(const std::vector<std::vector<Edge>>& tree, int source) {
  std::vector<double> distance(tree.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  distance[source] = 0.0;
  queue.push({0.0, source});
  double farthest = 0.0;
  while (!queue.empty()) {
    const auto [d, j] = queue.top();
    queue.pop();
    if (d > distance[j]) continue;
    farthest = std::max(farthest, d);
    for (const Edge& e : tree[j]) {
      if (d + e.length < distance[e.to]) {
        distance[e.to] = d + e.length;
        queue.push({distance[e.to], e.to});
      }
    }
  }
  return farthest;
}

}  // namespace

int Skeleton::bone_count() const {
  return int(
      std::count_if(joints.begin(), joints.end(), [](const Joint& j) { return j.parent >= 0; }));
}

double Skeleton::bone_length(int joint) const {
  const Joint& j = joints[joint];
  return j.parent < 0 ? 0.0 : glm::distance(j.position, joints[j.parent].position);
}

std::vector<int> Skeleton::child_counts() const {
  std::vector<int> counts(joints.size(), 0);
  for (const Joint& j : joints) {
    if (j.parent >= 0) ++counts[j.parent];
  }
  return counts;
}

int Skeleton::find(const std::string& name) const {
  for (int i = 0; i < int(joints.size()); ++i) {
    if (joints[i].name == name) return i;
  }
  return -1;
}

namespace {
// Bones meeting at each joint in the skeleton graph: the tree's and the cut loop bones.
std::vector<int> graph_degrees(const Skeleton& skeleton) {
  std::vector<int> degree(skeleton.joints.size(), 0);
  for (std::size_t i = 0; i < skeleton.joints.size(); ++i) {
    if (skeleton.joints[i].parent < 0) continue;
    ++degree[i];
    ++degree[std::size_t(skeleton.joints[i].parent)];
  }
  for (const auto& [a, b] : skeleton.cut_bones) {
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
  }
  return degree;
}
}  // namespace

int count_end_joints(const Skeleton& skeleton) {
  const std::vector<int> degree = graph_degrees(skeleton);
  return int(std::count(degree.begin(), degree.end(), 1));
}

int count_junction_joints(const Skeleton& skeleton) {
  const std::vector<int> degree = graph_degrees(skeleton);
  return int(std::count_if(degree.begin(), degree.end(), [](int d) { return d >= 3; }));
}

Skeleton build_joint_hierarchy(const JointGraph& graph) {
  const int count = int(graph.positions.size());
  Skeleton skeleton;
  if (count == 0) return skeleton;

  // Spanning forest keeping the thickest bones: each loop loses its thinnest bone.
  std::vector<int> order(graph.bones.size());
  std::iota(order.begin(), order.end(), 0);
  auto thickness = [&](int b) {
    return std::min(graph.radii[graph.bones[b].first], graph.radii[graph.bones[b].second]);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return thickness(a) > thickness(b); });
  UnionFind components{std::size_t(count)};
  std::vector<std::vector<Edge>> tree(static_cast<std::size_t>(count));
  std::vector<std::pair<int, int>> cut;
  for (const int b : order) {
    const auto [u, v] = graph.bones[b];
    if (u == v) continue;
    if (components.unite(std::uint32_t(u), std::uint32_t(v))) {
      const double length = glm::distance(graph.positions[u], graph.positions[v]);
      tree[u].push_back({v, length});
      tree[v].push_back({u, length});
    } else {
      cut.emplace_back(u, v);
    }
  }
  for (auto& edges : tree) {
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.to < b.to; });
  }

  // Components, largest (by bone length) first; ties by lowest joint id.
  std::vector<std::vector<int>> members(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) members[components.find(std::uint32_t(j))].push_back(j);
  std::vector<int> roots_of_components;
  for (int j = 0; j < count; ++j) {
    if (components.is_root(std::uint32_t(j))) roots_of_components.push_back(j);
  }
  auto total_length = [&](int component) {
    double sum = 0.0;
    for (const int j : members[component]) {
      for (const Edge& e : tree[j]) sum += e.length;
    }
    return sum;
  };
  std::stable_sort(roots_of_components.begin(), roots_of_components.end(),
                   [&](int a, int b) { return total_length(a) > total_length(b); });

  std::vector<int> new_index(static_cast<std::size_t>(count), -1);
  int component_number = 0;
  for (const int component : roots_of_components) {
    // The root: least eccentric junction, else the thicker end.
    int root = -1;
    double best = std::numeric_limits<double>::infinity();
    for (const int j : members[component]) {
      if (tree[j].size() < 3) continue;
      const double e = eccentricity(tree, j);
      if (e < best - 1e-12) {
        best = e;
        root = j;
      }
    }
    if (root < 0) {
      for (const int j : members[component]) {
        if (tree[j].size() <= 1 && (root < 0 || graph.radii[j] > graph.radii[root] + 1e-12))
          root = j;
      }
    }
    if (root < 0) root = members[component].front();

    // Depth-first, parents first, children in joint-id order.
    std::vector<std::pair<int, int>> stack{{root, -1}};  // joint, parent's new index
    std::vector<char> seen(static_cast<std::size_t>(count), 0);
    seen[root] = 1;
    while (!stack.empty()) {
      const auto [joint_id, parent] = stack.back();
      stack.pop_back();
      new_index[joint_id] = int(skeleton.joints.size());
      Joint joint;
      joint.name =
          parent < 0
              ? (component_number == 0 ? "root" : "root" + std::to_string(component_number + 1))
              : "";
      joint.parent = parent;
      joint.position = graph.positions[joint_id];
      joint.radius = graph.radii[joint_id];
      skeleton.joints.push_back(joint);
      for (auto it = tree[joint_id].rbegin(); it != tree[joint_id].rend(); ++it) {
        if (seen[it->to]) continue;
        seen[it->to] = 1;
        stack.emplace_back(it->to, new_index[joint_id]);
      }
    }
    ++component_number;
  }

  // Chains: a child of a root or of a joint with several children starts a new one.
  const std::vector<int> children = skeleton.child_counts();
  std::vector<int> chain_of(skeleton.joints.size(), -1), place_in_chain(skeleton.joints.size(), 0);
  std::vector<int> chain_end;
  for (int i = 0; i < int(skeleton.joints.size()); ++i) {
    const int parent = skeleton.joints[i].parent;
    if (parent < 0) continue;
    if (skeleton.joints[parent].parent < 0 || children[parent] > 1) {
      chain_of[i] = int(chain_end.size());
      chain_end.push_back(i);
      place_in_chain[i] = 1;
    } else {
      chain_of[i] = chain_of[parent];
      place_in_chain[i] = place_in_chain[parent] + 1;
      chain_end[chain_of[i]] = i;
    }
  }
  for (int i = 0; i < int(skeleton.joints.size()); ++i) {
    if (chain_of[i] < 0) continue;
    const bool ends_at_tip = children[chain_end[chain_of[i]]] == 0;
    skeleton.joints[i].name = std::string(ends_at_tip ? "limb" : "spine") +
                              std::to_string(chain_of[i] + 1) + "_" +
                              std::to_string(place_in_chain[i]);
  }
  for (const auto& [u, v] : cut) skeleton.cut_bones.emplace_back(new_index[u], new_index[v]);
  return skeleton;
}

bool is_valid_joint_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-' || c == ':';
    if (!ok) return false;
  }
  return true;
}

int count_roots(const Skeleton& skeleton) {
  return int(std::count_if(skeleton.joints.begin(), skeleton.joints.end(),
                           [](const Joint& joint) { return joint.parent < 0; }));
}

int move_joints_inside(Skeleton& skeleton, const RawMesh& body,
                       const std::function<bool(const glm::dvec3&)>& near_surface) {
  std::vector<int> first_child(skeleton.joints.size(), -1);
  for (std::size_t j = skeleton.joints.size(); j-- > 0;)
    if (skeleton.joints[j].parent >= 0)
      first_child[std::size_t(skeleton.joints[j].parent)] = int(j);
  int moved = 0;
  std::optional<ClosedWindingCounter> counter;  // built for the first joint that needs it
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    Joint& joint = skeleton.joints[j];
    if (!near_surface(joint.position)) continue;
    if (!counter) counter.emplace(body);
    if (counter->at(joint.position) != 0) continue;
    const int toward = joint.parent >= 0 ? joint.parent : first_child[j];
    if (toward < 0) continue;
    const glm::dvec3 from = joint.position, to = skeleton.joints[std::size_t(toward)].position;
    constexpr int kSteps = 20;
    for (int step = 1; step < kSteps; ++step) {
      const glm::dvec3 p = from + (to - from) * (double(step) / kSteps);
      if (counter->at(p) != 0) {
        joint.position = p;
        ++moved;
        break;
      }
    }
  }
  return moved;
}

}  // namespace a3d
