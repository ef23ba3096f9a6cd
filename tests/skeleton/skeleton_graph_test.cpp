// Pruning, branches, joints and the hierarchy on hand-made curve skeletons with known answers.
#include "skeleton/curve_graph.h"
#include "skeleton/joints.h"
#include "skeleton/prune.h"
#include "skeleton/skeleton.h"
#include "skeleton/voxel_skeleton.h"
#include "tests/skeleton/curve_skeleton_fixtures.h"

#include <doctest/doctest.h>
#include <cmath>
#include <glm/geometric.hpp>
#include <set>

namespace a3d {
namespace {

int count_nodes(const BranchGraph& graph, SkeletonNode::Kind kind) {
  return int(std::count_if(graph.nodes.begin(), graph.nodes.end(),
                           [&](const SkeletonNode& n) { return n.kind == kind; }));
}

BranchGraph graph_of(const CurveSkeleton& skeleton) {
  return trace_branches(skeleton, voxel_adjacency(skeleton.points));
}

CurveSkeleton three_armed_star(int arm = 20) {
  CurveSkeleton star = test::empty_skeleton();
  const glm::ivec3 centre(40, 40, 40);
  test::add_line(star, centre, centre + glm::ivec3(arm, 0, 0), 3.0f);
  test::add_line(star, centre, centre + glm::ivec3(-arm, arm, 0), 3.0f);
  test::add_line(star, centre, centre + glm::ivec3(-arm, -arm, 0), 3.0f);
  return star;
}

// A bar with a blunt knob at each end (two heads on a short body): the bar's branch stops
// well short of both, as thinning leaves it, and both must come back, the second knob found
// as surely as the first.
TEST_CASE("restore_blunt_limbs gives back every blunt end, not only the first") {
  SolidVoxels solid;
  solid.grid = test::unit_grid();
  solid.grid.size = {64, 24, 24};
  solid.inside.assign(solid.grid.count(), 0);
  const glm::dvec3 knobs[2] = {{9.0, 12.0, 12.0}, {54.0, 12.0, 12.0}};
  for (int z = 0; z < solid.grid.size.z; ++z)
    for (int y = 0; y < solid.grid.size.y; ++y)
      for (int x = 0; x < solid.grid.size.x; ++x) {
        const glm::dvec3 c(x, y, z);
        const bool bar = x >= 9 && x <= 54 && std::abs(y - 12) <= 3 && std::abs(z - 12) <= 3;
        const bool knob = glm::distance(c, knobs[0]) <= 7.5 || glm::distance(c, knobs[1]) <= 7.5;
        if (bar || knob) {
          solid.inside[solid.grid.index({x, y, z})] = 1;
          ++solid.inside_count;
        }
      }
  const std::vector<std::uint32_t> distance = squared_distance_transform(solid, {}, 1);
  CurveSkeleton bar{solid.grid, {}, {}};
  test::add_line(bar, {22, 12, 12}, {41, 12, 12});
  for (std::size_t i = 0; i < bar.points.size(); ++i)
    bar.radius[i] = float(std::sqrt(double(distance[solid.grid.index(bar.points[i])])));
  int restored = 0;
  const CurveSkeleton out = restore_blunt_limbs(bar, solid, distance, 100, &restored);
  CHECK(restored == 2);
  int lowest = solid.grid.size.x, highest = 0;
  for (const glm::ivec3& p : out.points) {
    lowest = std::min(lowest, p.x);
    highest = std::max(highest, p.x);
  }
  // Each branch reaches into its knob, past where the bar's branch stopped.
  CHECK(lowest < 14);
  CHECK(highest > 49);
  CHECK(std::is_sorted(out.points.begin(), out.points.end(),
                       [&](const glm::ivec3& a, const glm::ivec3& b) {
                         return solid.grid.index(a) < solid.grid.index(b);
                       }));
}

}  // namespace

TEST_CASE("a straight voxel line is one branch between two end points") {
  CurveSkeleton line = test::empty_skeleton();
  test::add_line(line, {5, 5, 5}, {30, 12, 9});
  const VoxelAdjacency adjacency = voxel_adjacency(line.points);
  const auto kinds = classify_skeleton_points(adjacency);
  CHECK(std::count(kinds.begin(), kinds.end(), PointKind::kEnd) == 2);
  CHECK(std::count(kinds.begin(), kinds.end(), PointKind::kMiddle) == int(line.points.size()) - 2);
  const BranchGraph graph = graph_of(line);
  CHECK(graph.nodes.size() == 2);
  REQUIRE(graph.branches.size() == 1);
  CHECK(graph.branches[0].points.size() == line.points.size() - 2);
  // Along the voxels: at least the straight distance, and a digital line is not much longer.
  const double straight = std::sqrt(25.0 * 25 + 7 * 7 + 4 * 4);
  CHECK(graph.branches[0].length >= straight);
  CHECK(graph.branches[0].length < 1.15 * straight);
}

TEST_CASE("a three-armed star has one junction and three end branches") {
  const BranchGraph graph = graph_of(three_armed_star());
  CHECK(count_nodes(graph, SkeletonNode::Kind::kJunction) == 1);
  CHECK(count_nodes(graph, SkeletonNode::Kind::kEnd) == 3);
  CHECK(graph.branches.size() == 3);
}

TEST_CASE("a closed ring of voxels becomes one loop branch") {
  CurveSkeleton ring = test::empty_skeleton();
  test::add_line(ring, {11, 10, 10},
                 {29, 10, 10});  // corners cut diagonally, as thinning leaves them
  test::add_line(ring, {30, 11, 10}, {30, 29, 10});
  test::add_line(ring, {29, 30, 10}, {11, 30, 10});
  test::add_line(ring, {10, 29, 10}, {10, 11, 10});
  const BranchGraph graph = graph_of(ring);
  REQUIRE(graph.branches.size() == 1);
  CHECK(graph.branches[0].from == graph.branches[0].to);
  CHECK(graph.nodes[0].kind == SkeletonNode::Kind::kLoop);
}

TEST_CASE("thesis pruning thins a tangled junction but keeps every arm attached") {
  CurveSkeleton star = three_armed_star();
  // A solid 3x3x3 tangle where the arms meet, as thinning leaves at thick junctions.
  for (int z = 39; z <= 41; ++z)
    for (int y = 39; y <= 41; ++y)
      for (int x = 39; x <= 41; ++x) test::add_line(star, {x, y, z}, {x, y, z}, 4.0f);
  BranchedRegionStats stats;
  const CurveSkeleton pruned = prune_branched_regions(star, &stats);
  CHECK(stats.branched_regions >= 1);
  CHECK(stats.removed_points > 0);
  CHECK(pruned.points.size() < star.points.size());
  const BranchGraph graph = graph_of(pruned);
  CHECK(count_nodes(graph, SkeletonNode::Kind::kEnd) == 3);
  // Still one piece: every arm reaches the junction.
  CHECK(count_nodes(graph, SkeletonNode::Kind::kJunction) == 1);
  for (const SkeletonBranch& branch : graph.branches) {
    const bool touches_junction = graph.nodes[branch.from].kind == SkeletonNode::Kind::kJunction ||
                                  graph.nodes[branch.to].kind == SkeletonNode::Kind::kJunction;
    CHECK(touches_junction);
  }
}

TEST_CASE("redundant corner points go, end points and straight runs stay") {
  CurveSkeleton corner = test::empty_skeleton();
  test::add_line(corner, {10, 10, 10}, {20, 10, 10});
  test::add_line(corner, {20, 11, 10}, {20, 20, 10});  // (20,10,10) is a redundant corner
  const CurveSkeleton cleaned = remove_redundant_points(corner);
  CHECK(cleaned.points.size() == corner.points.size() - 1);
  const BranchGraph graph = graph_of(cleaned);
  CHECK(graph.branches.size() == 1);
  CHECK(count_nodes(graph, SkeletonNode::Kind::kEnd) == 2);
}

TEST_CASE("a spur shorter than the radius at its junction is removed, a limb is not") {
  CurveSkeleton limb = test::empty_skeleton();
  test::add_line(limb, {10, 40, 40}, {70, 40, 40}, 6.0f);
  test::add_line(limb, {40, 41, 40}, {40, 44, 40}, 6.0f);  // a 4-voxel bump off the middle
  int removed = 0;
  const CurveSkeleton cleaned = remove_spurs(limb, 1.5, 0.0, &removed);
  CHECK(removed == 1);
  const BranchGraph graph = graph_of(cleaned);
  CHECK(graph.branches.size() == 1);
  CHECK(count_nodes(graph, SkeletonNode::Kind::kEnd) == 2);

  // With a thin body the same bump is long relative to the radius: a real branch.
  for (auto& r : limb.radius) r = 1.0f;
  CHECK(graph_of(remove_spurs(limb, 1.5, 0.0)).branches.size() == 3);
}

TEST_CASE(
    "loops beyond the surface's genus are opened, smallest first; without a genus, small ones") {
  auto limb_with_loop = [](float radius) {
    CurveSkeleton skeleton = test::empty_skeleton();
    test::add_line(skeleton, {10, 40, 40}, {38, 40, 40}, radius);
    for (const glm::ivec3 p :
         {glm::ivec3(39, 41, 40), glm::ivec3(40, 42, 40), glm::ivec3(41, 42, 40),
          glm::ivec3(42, 42, 40), glm::ivec3(43, 41, 40), glm::ivec3(39, 39, 40),
          glm::ivec3(40, 38, 40), glm::ivec3(41, 38, 40), glm::ivec3(42, 38, 40),
          glm::ivec3(43, 39, 40)}) {
      test::add_line(skeleton, p, p, radius);
    }
    test::add_line(skeleton, {44, 40, 40}, {75, 40, 40}, radius);
    return skeleton;
  };
  const CurveSkeleton thick = limb_with_loop(6.0f);
  REQUIRE(graph_of(thick).branches.size() == 4);
  CHECK(count_loops(graph_of(thick)) == 1);
  for (const int genus : {0, -1}) {
    CAPTURE(genus);
    int closed = 0;
    const BranchGraph cleaned = graph_of(close_spurious_loops(thick, genus, 4.0, &closed));
    CHECK(closed == 1);
    CHECK(cleaned.branches.size() == 1);
    CHECK(count_loops(cleaned) == 0);
    CHECK(count_nodes(cleaned, SkeletonNode::Kind::kEnd) == 2);
  }
  // A genus-1 surface keeps its loop, and so does a loop around a thin part when the genus is
  // unknown.
  CHECK(count_loops(graph_of(close_spurious_loops(thick, 1, 4.0))) == 1);
  CHECK(count_loops(graph_of(close_spurious_loops(limb_with_loop(1.0f), -1, 4.0))) == 1);
}

TEST_CASE("smoothing keeps the ends and leaves a straight line straight") {
  std::vector<glm::dvec3> line;
  for (int i = 0; i < 12; ++i) line.emplace_back(i, 2.0 * i, 0.0);
  const auto smoothed = smooth_polyline(line);
  for (std::size_t i = 0; i < line.size(); ++i) CHECK(glm::distance(smoothed[i], line[i]) < 1e-12);

  std::vector<glm::dvec3> zigzag;
  for (int i = 0; i < 12; ++i) zigzag.emplace_back(i, (i % 2) ? 1.0 : 0.0, 0.0);
  const auto flattened = smooth_polyline(zigzag);
  CHECK(flattened.front() == zigzag.front());
  CHECK(flattened.back() == zigzag.back());
  for (std::size_t i = 2; i + 2 < zigzag.size(); ++i)
    CHECK(std::abs(flattened[i].y - 0.5) <= 0.1 + 1e-12);
}

TEST_CASE("chord-to-point distance is zero on a straight line and peaks at a corner") {
  std::vector<glm::dvec3> straight;
  for (int i = 0; i < 30; ++i) straight.emplace_back(i, 0.0, 0.0);
  for (const double h : chord_to_point_distance_accumulation(straight, 8))
    CHECK(h == doctest::Approx(0.0));

  std::vector<glm::dvec3> corner;
  for (int i = 0; i <= 15; ++i) corner.emplace_back(i, 0.0, 0.0);
  for (int i = 1; i <= 15; ++i) corner.emplace_back(15.0, i, 0.0);
  const auto h = chord_to_point_distance_accumulation(corner, 8);
  const auto peak = std::max_element(h.begin(), h.end()) - h.begin();
  CHECK(peak == 15);
  CHECK(h[15] == doctest::Approx(0.859).epsilon(0.01));  // a 90-degree turn (docs/algorithm.md)
  CHECK(h[3] < 0.05);
}

TEST_CASE("an L-bent branch gets a joint at the bend and a straight one gets none") {
  CurveSkeleton bent = test::empty_skeleton();
  test::add_line(bent, {10, 10, 10}, {40, 10, 10}, 2.0f);
  test::add_line(bent, {41, 11, 10}, {41, 40, 10}, 2.0f);
  const JointGraph joints = place_joints(bent, graph_of(bent), JointParams{});
  REQUIRE(joints.positions.size() == 3);
  CHECK(joints.kinds[2] == JointKind::kBend);
  CHECK(glm::distance(joints.positions[2], bent.grid.center_world({40, 10, 10})) < 2.0);

  CurveSkeleton straight = test::empty_skeleton();
  test::add_line(straight, {10, 10, 10}, {60, 10, 10}, 2.0f);
  CHECK(place_joints(straight, graph_of(straight), JointParams{}).positions.size() == 2);
}

TEST_CASE("the radius cue puts a knee at the narrowing of a straight limb, and only with it on") {
  CurveSkeleton leg = test::empty_skeleton();
  test::add_line(leg, {10, 40, 40}, {70, 40, 40});
  for (std::size_t i = 0; i < leg.points.size(); ++i) {
    const double x = leg.points[i].x;
    leg.radius[i] =
        float(3.0 - 1.2 * std::exp(-(x - 40.0) * (x - 40.0) / 18.0));  // narrowest at x = 40
  }
  JointParams with_cue;
  const JointGraph joints = place_joints(leg, graph_of(leg), with_cue);
  REQUIRE(joints.positions.size() == 3);
  CHECK(joints.kinds[2] == JointKind::kNarrowing);
  CHECK(std::abs(joints.positions[2].x - 40.5) < 1.5);

  JointParams without_cue;
  without_cue.use_radius_cue = false;
  CHECK(place_joints(leg, graph_of(leg), without_cue).positions.size() == 2);
}

TEST_CASE("a star's hierarchy is rooted at its junction with one limb chain per arm") {
  const CurveSkeleton star = three_armed_star();
  const Skeleton skeleton =
      build_joint_hierarchy(place_joints(star, graph_of(star), JointParams{}));
  REQUIRE(skeleton.joints.size() == 4);
  CHECK(skeleton.joints[0].name == "root");
  CHECK(skeleton.joints[0].parent == -1);
  CHECK(glm::distance(skeleton.joints[0].position, star.grid.center_world({40, 40, 40})) < 1.0);
  CHECK(count_end_joints(skeleton) == 3);
  CHECK(count_junction_joints(skeleton) == 1);
  for (int i = 1; i < 4; ++i) {
    CHECK(skeleton.joints[i].parent == 0);
    CHECK(skeleton.joints[i].name.rfind("limb", 0) == 0);
  }
}

TEST_CASE("a loop is cut once at its thinnest bone so the hierarchy is a tree") {
  CurveSkeleton ring = test::empty_skeleton();
  test::add_line(ring, {11, 10, 10}, {29, 10, 10}, 3.0f);
  test::add_line(ring, {30, 11, 10}, {30, 29, 10}, 3.0f);
  test::add_line(ring, {29, 30, 10}, {11, 30, 10}, 1.0f);  // the thin side
  test::add_line(ring, {10, 29, 10}, {10, 11, 10}, 3.0f);
  const JointGraph joints = place_joints(ring, graph_of(ring), JointParams{});
  const Skeleton skeleton = build_joint_hierarchy(joints);
  CHECK(skeleton.cut_bones.size() == 1);
  CHECK(skeleton.bone_count() == int(skeleton.joints.size()) - 1);
  auto thickness = [&](int a, int b) {
    return std::min(skeleton.joints[a].radius, skeleton.joints[b].radius);
  };
  const auto [a, b] = skeleton.cut_bones.front();
  for (int j = 0; j < int(skeleton.joints.size()); ++j) {
    if (skeleton.joints[j].parent >= 0)
      CHECK(thickness(a, b) <= thickness(j, skeleton.joints[j].parent));
  }
}

TEST_CASE("parents always come before their children and names are unique") {
  const CurveSkeleton star = three_armed_star(30);
  const Skeleton skeleton =
      build_joint_hierarchy(place_joints(star, graph_of(star), JointParams{}));
  std::set<std::string> names;
  for (int i = 0; i < int(skeleton.joints.size()); ++i) {
    CHECK(skeleton.joints[i].parent < i);
    CHECK(names.insert(skeleton.joints[i].name).second);
  }
}

// A tail of radius 1 and length 40 hung from a trunk of radius 10 and length 20: the tail is
// 40 of its radii long and bends along its length, the trunk is two of its own.
TEST_CASE("a thin bone is split every few of its radii, a thick one of the same length is not") {
  JointGraph graph;
  graph.positions = {{0, 0, 0}, {20, 0, 0}, {60, 0, 0}};
  graph.radii = {10.0, 1.0, 1.0};
  graph.kinds = {JointKind::kEnd, JointKind::kJunction, JointKind::kEnd};
  graph.bones = {{0, 1}, {1, 2}};
  // At most 10 radii a bone: the trunk's is 20 / 5.5 = 3.6 radii long; the tail's 40 / 1 = 40,
  // so three more joints make four bones of 10 radii each.
  CHECK(split_thin_bones(graph, 10.0) == 3);
  REQUIRE(graph.positions.size() == 6);
  CHECK(graph.bones.size() == 5);
  std::vector<double> along;
  for (std::size_t j = 3; j < graph.positions.size(); ++j) {
    CHECK(graph.kinds[j] == JointKind::kCurve);
    CHECK(graph.positions[j].y == 0.0);
    CHECK(graph.radii[j] == doctest::Approx(1.0));
    along.push_back(graph.positions[j].x);
  }
  CHECK(along == std::vector<double>{30.0, 40.0, 50.0});
  // Every bone of the tail now 10 long, joined end to end from the junction to the tip.
  std::vector<int> degree(graph.positions.size(), 0);
  for (const auto& [a, b] : graph.bones) {
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
    if (a != 0 && b != 0)
      CHECK(glm::distance(graph.positions[std::size_t(a)], graph.positions[std::size_t(b)]) ==
            doctest::Approx(10.0));
  }
  CHECK(degree == std::vector<int>{1, 2, 1, 2, 2, 2});
  // Already short enough: nothing more.
  CHECK(split_thin_bones(graph, 10.0) == 0);
  CHECK(split_thin_bones(graph, 0.0) == 0);
  CHECK(graph.positions.size() == 6);
}

}  // namespace a3d
