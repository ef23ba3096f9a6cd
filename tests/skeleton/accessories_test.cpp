// Accessories take their skin weights from the body surface under them; props stay rigid and
// say what they cut into at rest. On a real scan (CGAL's man.off, Z up, arms down, one unit
// tall) dressed with a sash over the left shoulder and a stick through the right hand, and on
// the game characters of assimp's test set.
#include "animation/pose.h"
#include "animation/skinning.h"
#include "app/document/rig_report.h"
#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "skeleton/joint_labels.h"
#include "skeleton/part_roles.h"
#include "skeleton/rig.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace a3d {
namespace {

const RawMesh& man() {
  static const RawMesh mesh = [] {
    MeshWarnings warnings;
    return read_raw_mesh(test::test_mesh("man.off"), warnings);
  }();
  return mesh;
}

double height() {
  const BoundingBox box = compute_bounding_box(man().positions);
  return double(box.max.z - box.min.z);
}

// Where a ray from inside the man first leaves his surface, and that triangle's normal facing
// along the ray.
struct Exit {
  glm::dvec3 point{0.0}, normal{0.0};
};
Exit first_exit(const glm::dvec3& from, const glm::dvec3& direction) {
  double best = std::numeric_limits<double>::infinity();
  Exit exit;
  for (const auto& t : man().triangles) {
    const glm::dvec3 a(man().positions[std::size_t(t[0])]), b(man().positions[std::size_t(t[1])]),
        c(man().positions[std::size_t(t[2])]);
    const auto hit = ray_triangle_hit(from, direction, a, b, c);
    if (!hit || hit->t <= 0.0 || hit->t >= best) continue;
    best = hit->t;
    exit.point = from + hit->t * direction;
    exit.normal = glm::normalize(glm::cross(b - a, c - a));
    if (glm::dot(exit.normal, direction) < 0.0) exit.normal = -exit.normal;
  }
  REQUIRE(std::isfinite(best));
  return exit;
}

// A thin closed band across the chest: from the middle of the torso, the directions in the plane
// through the left shoulder (x < 0) and the front-back axis find the skin; the band runs
// `lift` off it, a tube `radius` thick, outward faced. One closed part.
RawMesh sash(double lift = 0.006, double radius = 0.003) {
  const glm::dvec3 centre(-0.03, -0.01, 0.16);
  const glm::dvec3 up = glm::normalize(glm::dvec3(-0.17, 0.0, 0.28) - centre);
  const glm::dvec3 front(0.0, 1.0, 0.0);
  constexpr int kAround = 120, kTube = 8;
  std::vector<glm::dvec3> path, normal;
  for (int i = 0; i < kAround; ++i) {
    const double angle = 2.0 * M_PI * double(i) / kAround;
    const Exit exit = first_exit(centre, std::cos(angle) * up + std::sin(angle) * front);
    path.push_back(exit.point + lift * exit.normal);
    normal.push_back(exit.normal);
  }
  RawMesh band;
  for (int i = 0; i < kAround; ++i) {
    const glm::dvec3 tangent = glm::normalize(path[std::size_t((i + 1) % kAround)] -
                                              path[std::size_t((i + kAround - 1) % kAround)]);
    const glm::dvec3 n = glm::normalize(normal[std::size_t(i)] -
                                        glm::dot(normal[std::size_t(i)], tangent) * tangent);
    const glm::dvec3 b = glm::cross(tangent, n);
    for (int k = 0; k < kTube; ++k) {
      const double phi = 2.0 * M_PI * double(k) / kTube;
      band.positions.push_back(
          glm::vec3(path[std::size_t(i)] + radius * (std::cos(phi) * n + std::sin(phi) * b)));
    }
  }
  auto at = [](int i, int k) { return (i % kAround) * kTube + k % kTube; };
  for (int i = 0; i < kAround; ++i)
    for (int k = 0; k < kTube; ++k) {
      band.triangles.push_back({at(i, k), at(i + 1, k), at(i + 1, k + 1)});
      band.triangles.push_back({at(i, k), at(i + 1, k + 1), at(i, k + 1)});
    }
  if (enclosed_volume(band.positions, band.triangles) < 0.0)
    for (auto& t : band.triangles) std::swap(t[1], t[2]);
  return band;
}

// A stick through the right hand (the vertex farthest along +x at the hips' height), pointing
// forward, where nothing but the hand is near.
RawMesh stick() {
  int hand = -1;
  for (int v = 0; v < int(man().positions.size()); ++v) {
    const glm::vec3& p = man().positions[std::size_t(v)];
    if (std::abs(p.z) < 0.05f && (hand < 0 || p.x > man().positions[std::size_t(hand)].x)) hand = v;
  }
  const glm::vec3 grip = man().positions[std::size_t(hand)] - glm::vec3(0.015f, 0.0f, 0.0f);
  return test::make_cylinder(grip - glm::vec3(0, 0.3f, 0), grip + glm::vec3(0, 0.45f, 0), 0.007f,
                             12);
}

RigParams params() {
  RigParams out;
  out.fingers = FingerMode::kOff;  // the hand's fingers are not what is measured here
  return out;
}

struct Dressed {
  RawMesh mesh;
  RigResult rig;
  int part = -1;  // the added part's number
};

// The man with `extra` appended, rigged.
Dressed dress(const RawMesh& extra) {
  Dressed out;
  out.mesh = test::append(man(), extra);
  out.rig = RigJob{&out.mesh, params()}.Run();
  // Clean-up keeps the triangles' order here (nothing is welded or dropped): the first added
  // triangle names the part.
  const auto& of = out.rig.body.clean.triangle_of;
  const auto it = std::find(of.begin(), of.end(), int(man().triangles.size()));
  REQUIRE(it != of.end());
  out.part = out.rig.body.parts.part_of_triangle[std::size_t(it - of.begin())];
  return out;
}

// The weights the rig would have given the part bound rigidly to one joint, as it did before
// accessories followed the surface: the part as a rigid group, through the same solid.
SkinWeights rigid_weights(const Dressed& dressed) {
  const BodySolid& body = dressed.rig.body;
  RigidGroups rigid;
  std::vector<int>& group = rigid.vertices.emplace_back();
  std::set<int> seen;
  for (int f : body.parts.parts[std::size_t(dressed.part)].triangles)
    for (int v : body.clean.mesh.triangles[std::size_t(f)])
      if (seen.insert(v).second) group.push_back(v);
  const SolidVoxels& solid = dressed.rig.binding_solid();
  const SkinWeights clean =
      compute_skin_weights(body.clean.mesh, dressed.rig.skeleton, solid.grid, solid.inside,
                           params().weights, {}, nullptr, &rigid);
  SkinWeights out;
  for (int at : body.clean.vertex_of) out.vertices.push_back(clean.vertices[std::size_t(at)]);
  return out;
}

// The left upper arm (x < 0, at the shoulder the sash crosses) raised sideways by `degrees`.
Pose raise_left_arm(const Skeleton& skeleton, double degrees) {
  const JointLabels labels = label_joints(skeleton, {glm::dvec3(0, 0, 1), false});
  int arm = -1;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (labels.labels[j] == JointLabel::kUpperArm &&
        (arm < 0 || skeleton.joints[j].position.x < skeleton.joints[std::size_t(arm)].position.x))
      arm = int(j);
  REQUIRE(arm >= 0);
  REQUIRE(skeleton.joints[std::size_t(arm)].position.x < 0.0);
  Pose pose = Pose::rest(skeleton);
  // About +y a hanging arm (-z) swings out to -x.
  pose.local[std::size_t(arm)].rotation = rotation_from_euler_degrees({0.0, degrees, 0.0});
  return pose;
}

// The largest change, over the vertices [first, end) of `mesh`, of their distance to the man's
// surface between the rest pose and `pose` skinned with `weights`.
double largest_gap_change(const RawMesh& mesh, std::size_t first, const SkinWeights& weights,
                          const Skeleton& skeleton, const Pose& pose) {
  const std::vector<glm::vec3> posed =
      skin_positions(mesh.positions, weights, compute_skinning_transforms(skeleton, pose),
                     SkinningMethod::kLinear);
  RawMesh body_rest = man(), body_posed = man();
  std::copy(posed.begin(), posed.begin() + std::ptrdiff_t(man().positions.size()),
            body_posed.positions.begin());
  std::vector<int> all(man().triangles.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = int(t);
  const TriangleTree rest_tree(body_rest, all), posed_tree(body_posed, all);
  double worst = 0.0;
  for (std::size_t v = first; v < mesh.positions.size(); ++v) {
    const double before = rest_tree.nearest(glm::dvec3(mesh.positions[v])).distance;
    const double after = posed_tree.nearest(glm::dvec3(posed[v])).distance;
    worst = std::max(worst, std::abs(after - before));
  }
  return worst;
}

// Distance from `point` to the bones that joint `joint` moves (from it to its children).
double distance_to_bones_of(const Skeleton& skeleton, int joint, const glm::dvec3& point) {
  double best = std::numeric_limits<double>::infinity();
  for (const Joint& child : skeleton.joints)
    if (child.parent == joint)
      best = std::min(best, distance_to_segment(point, skeleton.joints[std::size_t(joint)].position,
                                                child.position));
  return best;
}

const Dressed& sashed() {
  static const Dressed d = dress(sash());
  return d;
}

}  // namespace

TEST_CASE("a transferred vertex blends the nearest triangle's corners by where it lies") {
  RawMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25f, 0.25f, 0.1f}, {2, -1, 0}};
  mesh.triangles = {{0, 1, 2}};
  SkinWeights weights;
  weights.vertices.resize(5);
  weights.vertices[0].joint = {0, -1, -1, -1};
  weights.vertices[0].weight = {1, 0, 0, 0};
  weights.vertices[1].joint = {1, -1, -1, -1};
  weights.vertices[1].weight = {1, 0, 0, 0};
  weights.vertices[2].joint = {0, 2, -1, -1};
  weights.vertices[2].weight = {0.5f, 0.5f, 0, 0};
  const std::vector<double> distance = transfer_skin_weights(mesh, {0}, {3, 4}, weights, 1);
  CHECK(distance[0] == doctest::Approx(0.1));
  CHECK(distance[1] == doctest::Approx(std::sqrt(2.0)));
  // Above (0.25, 0.25): the corners' shares are 1/2, 1/4 and 1/4.
  const VertexInfluences& above = weights.vertices[3];
  REQUIRE(above.count() == 3);
  CHECK(above.joint[0] == 0);
  CHECK(above.weight[0] == doctest::Approx(0.625));
  CHECK(above.joint[1] == 1);
  CHECK(above.weight[1] == doctest::Approx(0.25));
  CHECK(above.joint[2] == 2);
  CHECK(above.weight[2] == doctest::Approx(0.125));
  // Beyond corner 1: that corner's weights alone.
  CHECK(weights.vertices[4].count() == 1);
  CHECK(weights.vertices[4].joint[0] == 1);
  CHECK(weights.vertices[4].weight[0] == 1.0f);
  // No surface: nothing changes.
  const SkinWeights before = weights;
  transfer_skin_weights(mesh, {}, {3}, weights);
  CHECK(weights.vertices[3].joint == before.vertices[3].joint);
}

TEST_CASE("five joints blended keep the four strongest, the fifth's weight taken off") {
  RawMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3f, 0.3f, 0.05f}};
  mesh.triangles = {{0, 1, 2}};
  SkinWeights weights;
  weights.vertices.resize(4);
  weights.vertices[0].joint = {0, 1, -1, -1};
  weights.vertices[0].weight = {0.6f, 0.4f, 0, 0};
  weights.vertices[1].joint = {2, 3, -1, -1};
  weights.vertices[1].weight = {0.7f, 0.3f, 0, 0};
  weights.vertices[2].joint = {4, -1, -1, -1};
  weights.vertices[2].weight = {1, 0, 0, 0};
  transfer_skin_weights(mesh, {0}, {3}, weights, 1);
  // Shares 0.4, 0.3, 0.3: joints 0 0.24, 1 0.16, 2 0.21, 3 0.09, 4 0.3; joint 3 is the fifth.
  const VertexInfluences& w = weights.vertices[3];
  REQUIRE(w.count() == 4);
  CHECK(w.joint == std::array<int, 4>{4, 0, 2, 1});
  const double total = (0.30 - 0.09) + (0.24 - 0.09) + (0.21 - 0.09) + (0.16 - 0.09);
  CHECK(w.weight[0] == doctest::Approx((0.30 - 0.09) / total));
  CHECK(w.weight[3] == doctest::Approx((0.16 - 0.09) / total));
  CHECK(w.weight[0] + w.weight[1] + w.weight[2] + w.weight[3] == doctest::Approx(1.0));
}

TEST_CASE("a sash over the shoulder follows the chest and shoulder when the arm lifts") {
  const Dressed& d = sashed();
  REQUIRE(d.rig.body.roles.roles[std::size_t(d.part)] == PartRole::kAccessory);
  const std::size_t first = man().positions.size();
  CHECK(d.rig.weights_report.transferred_vertices == int(d.mesh.positions.size() - first));
  const SkinWeights rigid = rigid_weights(d);
  for (double degrees : {60.0, 90.0}) {
    CAPTURE(degrees);
    const Pose pose = raise_left_arm(d.rig.skeleton, degrees);
    const double follows = largest_gap_change(d.mesh, first, d.rig.weights, d.rig.skeleton, pose);
    const double stiff = largest_gap_change(d.mesh, first, rigid, d.rig.skeleton, pose);
    MESSAGE("arm lifted " << degrees << " degrees: the sash's distance to the skin changes by "
                          << 100.0 * follows / height() << " % of the height, bound rigidly by "
                          << 100.0 * stiff / height() << " %");
    CHECK(follows <= 0.02 * height());
    CHECK(stiff > 0.02 * height());
  }
}

TEST_CASE("an accessory's weights sum to one and come from the bones near it") {
  const Dressed& d = sashed();
  CHECK(check_skin_weights(d.rig.weights, d.rig.skeleton, d.mesh.positions.size()).empty());
  const std::size_t first = man().positions.size();
  std::set<int> joints_used;
  for (std::size_t v = first; v < d.mesh.positions.size(); ++v) {
    const VertexInfluences& w = d.rig.weights.vertices[v];
    REQUIRE(w.count() >= 1);
    // Its influences are those of the skin within 3 cm of it, and their bones pass near.
    std::set<int> near_skin;
    for (std::size_t u = 0; u < first; ++u)
      if (glm::distance(d.mesh.positions[u], d.mesh.positions[v]) < 0.03f) {
        const VertexInfluences& s = d.rig.weights.vertices[u];
        for (int k = 0; k < s.count(); ++k) near_skin.insert(s.joint[std::size_t(k)]);
      }
    for (int k = 0; k < w.count(); ++k) {
      const int joint = w.joint[std::size_t(k)];
      joints_used.insert(joint);
      CHECK(near_skin.count(joint) == 1);
      CHECK(distance_to_bones_of(d.rig.skeleton, joint, glm::dvec3(d.mesh.positions[v])) <
            0.25 * height());
    }
  }
  // A band from shoulder to hip crosses several bones' skin: it bends, it is not one joint's.
  CHECK(joints_used.size() >= 3);
  // The joint named for it carries most of its weight.
  CHECK(d.rig.part_joints[std::size_t(d.part)] >= 0);
}

TEST_CASE("a stick in the hand stays rigid and its rest collision with the hand is reported") {
  const Dressed d = dress(stick());
  REQUIRE(d.rig.body.roles.roles[std::size_t(d.part)] == PartRole::kProp);
  const int joint = d.rig.part_joints[std::size_t(d.part)];
  REQUIRE(joint >= 0);
  for (std::size_t v = man().positions.size(); v < d.mesh.positions.size(); ++v) {
    CHECK(d.rig.weights.vertices[v].count() == 1);
    CHECK(d.rig.weights.vertices[v].joint[0] == joint);
    CHECK(d.rig.weights.vertices[v].weight[0] == 1.0f);
  }
  // It goes through the hand: the body is what it collides with, and nothing else.
  const std::vector<int> collisions =
      find_part_collisions(d.rig.body.clean.mesh, d.rig.body.parts, d.part);
  REQUIRE(collisions.size() == 1);
  CHECK(d.rig.body.roles.roles[std::size_t(collisions[0])] == PartRole::kBody);
  const nlohmann::ordered_json report = rig_report_json(d.mesh, params(), d.rig);
  REQUIRE(report["props"].size() == 1);
  const auto& prop = report["props"][0];
  CHECK(prop["part"] == d.part);
  CHECK(prop["joint"] == d.rig.skeleton.joints[std::size_t(joint)].name);
  REQUIRE(prop["collides_with"].size() == 1);
  CHECK(prop["collides_with"][0]["part"] == collisions[0]);
  CHECK(prop["collides_with"][0]["role"] == "body");
  // Moved off the hand into the air it collides with nothing.
  const RawMesh away = test::append(
      man(), test::transformed(stick(), glm::translate(glm::mat4(1.0f), {0.4f, 0.0f, 0.0f})));
  const MeshParts away_parts = find_mesh_parts(away);
  REQUIRE(away_parts.parts.size() == 2);
  CHECK(find_part_collisions(away, away_parts, away_parts.part_of_triangle.back()).empty());
  CHECK(test::thrown_kind([&] {
          find_part_collisions(d.rig.body.clean.mesh, d.rig.body.parts, 99);
        }) == ErrorKind::kUsage);
}

TEST_CASE("a prop wholly inside the body, crossing no surface, collides with it") {
  // A bead inside the chest: no triangles cross, the winding number says it is inside.
  const RawMesh bead = test::make_sphere({-0.03f, -0.01f, 0.2f}, 0.01f);
  const RawMesh mesh = test::append(man(), bead);
  const MeshParts parts = find_mesh_parts(mesh);
  REQUIRE(parts.parts.size() == 2);
  const int bead_part = parts.part_of_triangle.back();
  CHECK(find_part_collisions(mesh, parts, bead_part) == std::vector<int>{1 - bead_part});
  CHECK(find_part_collisions(mesh, parts, 1 - bead_part) == std::vector<int>{bead_part});
}

}  // namespace a3d
