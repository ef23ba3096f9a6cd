// Production characters: split vertices, separate eyes, clothes, hair cards, props and bases,
// robots made of separate closed parts. A real scan (CGAL's man.off, Z up, arms down) is
// dressed with made-up parts placed from its own geometry, so every case has a known answer:
// the body's skeleton stays the one of the bare man, and each added part gets the role and the
// bone an animator would give it (for an accessory, the one carrying most of its weights).
#include "skeleton/rig.h"

#include "engine/mesh_cleanup.h"
#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "engine/mesh_repair.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_support.h"
#include "tests/thrown_kind.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>

namespace a3d {
namespace {

RawMesh test_mesh_named(const std::string& name) {
  MeshWarnings warnings;
  return read_raw_mesh(test::test_mesh(name), warnings);
}

const RawMesh& man() {
  static const RawMesh mesh = test_mesh_named("man.off");
  return mesh;
}

// The body's skeleton without the fingers stage: the scan's right hand has its fingers at the
// margin of apart on the hand's grid, where a part that turns the body's frame by a degree
// decides whether a finger's branch reaches 4 of its radii (skeleton_fingers_test holds the
// fingers); here what parts do to the body is measured.
RigParams body_params() {
  RigParams params;
  params.fingers = FingerMode::kOff;
  return params;
}

RigResult rig(const RawMesh& mesh, RigParams params = body_params()) {
  return RigJob{&mesh, params}.Run();
}

const RigResult& bare_man() {
  static const RigResult result = rig(man());
  return result;
}

double diagonal(const RawMesh& mesh) {
  return compute_bounding_box(mesh.positions).diagonal();
}

std::vector<glm::dvec3> positions(const Skeleton& skeleton, bool ends_only = false) {
  std::vector<int> bones(skeleton.joints.size(), 0);
  for (const Joint& joint : skeleton.joints)
    if (joint.parent >= 0) {
      ++bones[std::size_t(joint.parent)];
      ++bones[&joint - skeleton.joints.data()];
    }
  std::vector<glm::dvec3> out;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (!ends_only || bones[j] == 1) out.push_back(skeleton.joints[j].position);
  return out;
}

double nearest(const glm::dvec3& p, const std::vector<glm::dvec3>& set) {
  double best = 1e300;
  for (const glm::dvec3& q : set) best = std::min(best, glm::distance(p, q));
  return best;
}

// Largest distance from a point of `a` to the nearest of `b`, both ways.
double hausdorff(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  double worst = 0.0;
  for (const glm::dvec3& p : a) worst = std::max(worst, nearest(p, b));
  for (const glm::dvec3& p : b) worst = std::max(worst, nearest(p, a));
  return worst;
}

// The mean distance from a point of one set to the nearest of the other, both ways averaged.
double chamfer(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  double sum_a = 0.0, sum_b = 0.0;
  for (const glm::dvec3& p : a) sum_a += nearest(p, b);
  for (const glm::dvec3& p : b) sum_b += nearest(p, a);
  return 0.5 * (sum_a / double(a.size()) + sum_b / double(b.size()));
}

double joint_hausdorff(const Skeleton& a, const Skeleton& b) {
  return hausdorff(positions(a), positions(b));
}

// Places on man.off, measured from its vertices (it stands along z, head up, arms down).
struct Landmarks {
  glm::vec3 head_centre{0.0f};        // the mean of the vertices within 8 cm of the top
  glm::vec3 head_top{0.0f};           // the highest vertex
  float head_depth = 0.0f;            // from the head centre to its surface along -y
  glm::vec3 right_hand{0.0f};         // the vertex farthest along +x at the hips' height (5 cm)
  glm::vec3 left_forearm{0.0f};       // the mean of the arm's vertices 10 cm above the hips' level
  float left_forearm_outside = 0.0f;  // the smallest x there
  glm::vec3 waist{0.0f};              // the mean of the torso's vertices at z = 0.05
  float waist_radius = 0.0f;
  float lowest = 0.0f;  // the soles
};

Landmarks find_landmarks(const RawMesh& mesh) {
  Landmarks l;
  const BoundingBox box = compute_bounding_box(mesh.positions);
  l.lowest = box.min.z;
  int top = 0, hand = -1;
  for (int v = 0; v < int(mesh.positions.size()); ++v) {
    const glm::vec3& p = mesh.positions[std::size_t(v)];
    if (p.z > mesh.positions[std::size_t(top)].z) top = v;
    if (std::abs(p.z) < 0.05f && (hand < 0 || p.x > mesh.positions[std::size_t(hand)].x)) hand = v;
  }
  l.head_top = mesh.positions[std::size_t(top)];
  l.right_hand = mesh.positions[std::size_t(hand)];
  int head_count = 0, fore_count = 0, waist_count = 0;
  float head_min_y = 1e9f;
  l.left_forearm_outside = 1e9f;
  for (const glm::vec3& p : mesh.positions) {
    if (p.z > l.head_top.z - 0.08f) {
      l.head_centre += p;
      ++head_count;
      head_min_y = std::min(head_min_y, p.y);
    }
    if (std::abs(p.z - 0.1f) < 0.01f && p.x < -0.12f) {
      l.left_forearm += p;
      ++fore_count;
      l.left_forearm_outside = std::min(l.left_forearm_outside, p.x);
    }
    if (std::abs(p.z - 0.05f) < 0.01f && std::abs(p.x) < 0.1f) {
      l.waist += p;
      ++waist_count;
    }
  }
  l.head_centre /= float(head_count);
  l.head_depth = l.head_centre.y - head_min_y;
  l.left_forearm /= float(fore_count);
  l.waist /= float(waist_count);
  for (const glm::vec3& p : mesh.positions)
    if (std::abs(p.z - 0.05f) < 0.01f && std::abs(p.x) < 0.1f)
      l.waist_radius += glm::length(glm::vec2(p - l.waist)) / float(waist_count);
  return l;
}

const Landmarks& landmarks() {
  static const Landmarks l = find_landmarks(man());
  return l;
}

RawMesh eyeballs() {
  const Landmarks& l = landmarks();
  const glm::vec3 front = l.head_centre - glm::vec3(0.0f, l.head_depth - 0.004f, 0.0f);
  return test::append(test::make_sphere(front + glm::vec3(0.015f, 0, 0.01f), 0.01f),
                      test::make_sphere(front + glm::vec3(-0.015f, 0, 0.01f), 0.01f));
}

RawMesh belt() {
  const Landmarks& l = landmarks();
  return test::transformed(test::make_torus(l.waist_radius, 0.012f),
                           glm::translate(glm::mat4(1.0f), l.waist));
}

RawMesh sleeve() {
  const Landmarks& l = landmarks();
  return test::make_open_cylinder(l.left_forearm - glm::vec3(0, 0, 0.04f),
                                  l.left_forearm + glm::vec3(0, 0, 0.04f), 0.036f);
}

RawMesh hair_cards() {
  const Landmarks& l = landmarks();
  RawMesh cards;
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 corner = l.head_top + glm::vec3(-0.03f + 0.02f * float(i), -0.03f, -0.03f);
    cards = test::append(std::move(cards), test::make_card(corner, glm::vec3(0.0f, 0.06f, 0.0f),
                                                           glm::vec3(0.005f, 0.0f, 0.05f)));
  }
  return cards;
}

RawMesh display_base() {
  const float z = landmarks().lowest;
  return test::make_box({-0.5f, -0.5f, z - 0.06f}, {0.5f, 0.5f, z});
}

RawMesh spear() {
  const glm::vec3 grip = landmarks().right_hand - glm::vec3(0.015f, 0.0f, 0.0f);
  // Pointing forward (along y, where nothing but the hand is near), held off its middle.
  return test::make_cylinder(grip - glm::vec3(0, 0.3f, 0), grip + glm::vec3(0, 0.45f, 0), 0.007f,
                             12);
}

RawMesh shield() {
  const Landmarks& l = landmarks();
  const float x = l.left_forearm_outside - 0.004f;
  const glm::vec3 centre(x, l.left_forearm.y, l.left_forearm.z);
  return test::make_cylinder(centre, centre - glm::vec3(0.012f, 0, 0), 0.1f, 32);
}

// The parts of `result` and the role of each, in part order.
std::vector<PartRole> roles_of(const RigResult& result) {
  return result.body.roles.roles;
}

// The part holding mesh triangle `triangle` (an index into the rigged mesh's triangles, which
// clean-up keeps in order when nothing is removed).
int part_of_triangle(const RigResult& result, int triangle) {
  const auto& of = result.body.clean.triangle_of;
  const auto it = std::find(of.begin(), of.end(), triangle);
  REQUIRE(it != of.end());
  return result.body.parts.part_of_triangle[std::size_t(it - of.begin())];
}

// The joint that moves most of the man's skin within `radius` of `place`.
int joint_moving(const RigResult& result, const glm::vec3& place, float radius) {
  std::vector<int> votes(result.skeleton.joints.size(), 0);
  for (std::size_t v = 0; v < man().positions.size(); ++v)
    if (glm::distance(man().positions[v], place) < radius)
      ++votes[std::size_t(result.weights.vertices[v].joint[0])];
  return int(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

// The joints that carry a fifth or more of the weight of the man's skin within `radius` of
// `place`.
std::vector<int> joints_moving(const RigResult& result, const glm::vec3& place, float radius) {
  std::vector<double> weight(result.skeleton.joints.size(), 0.0);
  double total = 0.0;
  for (std::size_t v = 0; v < man().positions.size(); ++v)
    if (glm::distance(man().positions[v], place) < radius) {
      const VertexInfluences& w = result.weights.vertices[v];
      for (int k = 0; k < w.count(); ++k)
        weight[std::size_t(w.joint[std::size_t(k)])] += w.weight[std::size_t(k)];
      total += 1.0;
    }
  std::vector<int> joints;
  for (std::size_t j = 0; j < weight.size(); ++j)
    if (weight[j] >= 0.2 * total) joints.push_back(int(j));
  return joints;
}

// The joint that moves most of the man's head (the vertices within 4 cm of its top).
int head_joint(const RigResult& result) {
  return joint_moving(result, landmarks().head_top, 0.04f);
}

bool is_ancestor(const Skeleton& skeleton, int ancestor, int joint) {
  for (int j = joint; j >= 0; j = skeleton.joints[std::size_t(j)].parent)
    if (j == ancestor) return true;
  return false;
}

// The body's skeleton is the bare man's: one tree, the same limb tips (within 6 % of the
// diagonal: a foot may end at its toe or its heel), the joints on average
// where they were (a part fused to the body, a belt, may move a joint near it), and every joint
// inside the body: `body` is what the body is made of, the man unless clothes widen it.
void check_same_body(const RigResult& dressed, const RawMesh& body = man()) {
  const Skeleton& bare = bare_man().skeleton;
  CHECK(count_roots(dressed.skeleton) == 1);
  CHECK(count_end_joints(dressed.skeleton) == count_end_joints(bare));
  CHECK(hausdorff(positions(dressed.skeleton, true), positions(bare, true)) <
        0.06 * diagonal(man()));
  CHECK(chamfer(positions(dressed.skeleton), positions(bare)) < 0.02 * diagonal(man()));
  for (const Joint& joint : dressed.skeleton.joints) CHECK(is_inside(body, joint.position));
}

}  // namespace

TEST_CASE("a mesh with every vertex split per face rigs as the welded one") {
  const RawMesh split = test::split_every_face(man());
  const RigResult result = rig(split);
  CHECK(result.body.clean.report.vertices_merged ==
        split.positions.size() - man().positions.size());
  CHECK(result.body.parts.parts.size() == 1);
  CHECK(result.skeleton.joints.size() == bare_man().skeleton.joints.size());
  CHECK(joint_hausdorff(result.skeleton, bare_man().skeleton) < 0.01 * diagonal(man()));
  // Copies of one vertex share its weights: a seam never tears.
  REQUIRE(result.weights.vertices.size() == split.positions.size());
  for (std::size_t v = 0; v < split.positions.size(); ++v) {
    const int welded = result.body.clean.vertex_of[v];
    const int first = int(
        std::find(result.body.clean.vertex_of.begin(), result.body.clean.vertex_of.end(), welded) -
        result.body.clean.vertex_of.begin());
    CHECK(result.weights.vertices[v].joint == result.weights.vertices[std::size_t(first)].joint);
  }
}

TEST_CASE("separate eyeballs are accessories that follow the head") {
  const RawMesh mesh = test::append(man(), eyeballs());
  const RigResult result = rig(mesh);
  check_same_body(result);
  const int eye = part_of_triangle(result, int(man().triangles.size()));
  CHECK(roles_of(result)[std::size_t(eye)] == PartRole::kAccessory);
  CHECK(result.part_joints[std::size_t(eye)] == head_joint(result));
  // They take the weights of the face under them: the head's, mostly, as its skin has.
  const std::vector<int> face = joints_moving(result, landmarks().head_centre, 0.04f);
  for (std::size_t v = man().positions.size(); v < mesh.positions.size(); ++v) {
    const VertexInfluences& w = result.weights.vertices[v];
    CHECK(w.joint[0] == head_joint(result));
    CHECK(w.weight[0] > 0.5f);
    for (int k = 0; k < w.count(); ++k)  // what carries a fifth of it carries the face too
      if (w.weight[std::size_t(k)] >= 0.2f)
        CHECK(std::count(face.begin(), face.end(), w.joint[std::size_t(k)]) == 1);
  }
}

TEST_CASE("an interpenetrating belt becomes body and leaves the skeleton as it was") {
  const RigResult result = rig(test::append(man(), belt()));
  check_same_body(result);
  const int belt_part = part_of_triangle(result, int(man().triangles.size()));
  CHECK(roles_of(result)[std::size_t(belt_part)] == PartRole::kBody);
}

TEST_CASE("an open sleeve is capped into the arm's solid and moves with the arm") {
  const RawMesh mesh = test::append(man(), sleeve());
  const RigResult result = rig(mesh);
  check_same_body(result, cap_boundary_loops(mesh));
  const int sleeve_part = part_of_triangle(result, int(man().triangles.size()));
  CHECK(roles_of(result)[std::size_t(sleeve_part)] == PartRole::kBody);
  CHECK(result.body.holes_capped == 2);
  // The sleeve follows the forearm: the joints that move it also move the arm under it.
  const VertexInfluences& cloth = result.weights.vertices[man().positions.size()];
  int arm = -1;
  double nearest = 1e9;
  for (std::size_t v = 0; v < man().positions.size(); ++v) {
    const double d = glm::distance(glm::dvec3(man().positions[v]),
                                   glm::dvec3(mesh.positions[man().positions.size()]));
    if (d < nearest) {
      nearest = d;
      arm = int(v);
    }
  }
  CHECK(cloth.joint[0] == result.weights.vertices[std::size_t(arm)].joint[0]);
}

TEST_CASE("hair cards enclose nothing: accessories on the head") {
  const RigResult result = rig(test::append(man(), hair_cards()));
  check_same_body(result);
  const int card = part_of_triangle(result, int(man().triangles.size()));
  CHECK(result.body.shapes[std::size_t(card)].kind == PartShapeKind::kCard);
  CHECK(roles_of(result)[std::size_t(card)] == PartRole::kAccessory);
  CHECK(result.part_joints[std::size_t(card)] == head_joint(result));
}

TEST_CASE("a display base larger than the figure is a prop that follows the root") {
  const RawMesh base = display_base();
  const RigResult result = rig(test::append(man(), base));
  check_same_body(result);
  const int base_part = part_of_triangle(result, int(man().triangles.size()));
  CHECK(roles_of(result)[std::size_t(base_part)] == PartRole::kProp);
  // Both feet stand on it: it follows a joint above both legs, not one foot.
  const int joint = result.part_joints[std::size_t(base_part)];
  int ends_below = 0;
  for (int j = 0; j < int(result.skeleton.joints.size()); ++j)
    if (result.skeleton.joints[std::size_t(j)].position.z < landmarks().lowest + 0.1 &&
        is_ancestor(result.skeleton, joint, j))
      ++ends_below;
  CHECK(ends_below >= 2);
}

TEST_CASE("a spear through a hand is a prop held by that hand's joints") {
  const RigResult result = rig(test::append(man(), spear()));
  check_same_body(result);
  const int spear_part = part_of_triangle(result, int(man().triangles.size()));
  CHECK(roles_of(result)[std::size_t(spear_part)] == PartRole::kProp);
  // It follows one of the joints that move the hand around it.
  const std::vector<int> hand = joints_moving(result, landmarks().right_hand, 0.03f);
  CHECK(std::count(hand.begin(), hand.end(), result.part_joints[std::size_t(spear_part)]) == 1);
}

TEST_CASE("a shield on the forearm is a prop") {
  const RigResult result = rig(test::append(man(), shield()));
  check_same_body(result);
  const int shield_part = part_of_triangle(result, int(man().triangles.size()));
  CHECK(result.body.shapes[std::size_t(shield_part)].kind == PartShapeKind::kPlate);
  CHECK(roles_of(result)[std::size_t(shield_part)] == PartRole::kProp);
}

TEST_CASE("a soldier with everything at once, moved, turned and scaled, rigs the same") {
  RawMesh soldier = man();
  for (const RawMesh& part :
       {eyeballs(), belt(), sleeve(), hair_cards(), display_base(), spear(), shield()})
    soldier = test::append(std::move(soldier), part);
  const RigResult result = rig(soldier);
  RawMesh body = man();
  for (const RawMesh& part : {eyeballs(), belt(), sleeve()})
    body = test::append(std::move(body), part);
  check_same_body(result, cap_boundary_loops(body));
  std::vector<PartRole> expected = {PartRole::kBody, PartRole::kAccessory, PartRole::kAccessory,
                                    PartRole::kBody, PartRole::kBody};
  for (int i = 0; i < 4; ++i) expected.push_back(PartRole::kAccessory);  // the hair cards
  expected.insert(expected.end(), {PartRole::kProp, PartRole::kProp, PartRole::kProp});
  CHECK(roles_of(result) == expected);

  std::mt19937 random(20261217);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  const glm::vec3 axis = glm::normalize(glm::vec3(unit(random), unit(random), unit(random)));
  const float scale = 3.7f;
  const glm::mat4 motion = glm::translate(glm::mat4(1.0f), glm::vec3(5.0f, -2.0f, 7.0f)) *
                           glm::rotate(glm::mat4(1.0f), 2.1f, axis) *
                           glm::scale(glm::mat4(1.0f), glm::vec3(scale));
  const RigResult moved = rig(test::transformed(soldier, motion));
  CHECK(roles_of(moved) == expected);
  CHECK(moved.skeleton.joints.size() == result.skeleton.joints.size());
  Skeleton back = moved.skeleton;
  const glm::dmat4 inverse = glm::inverse(glm::dmat4(motion));
  for (Joint& joint : back.joints)
    joint.position = glm::dvec3(inverse * glm::dvec4(joint.position, 1.0));
  CHECK(joint_hausdorff(back, result.skeleton) < 0.02 * diagonal(man()));
}

TEST_CASE("a chain of boxes with small gaps between them rigs as one tree") {
  RawMesh chain;
  for (int i = 0; i < 5; ++i)
    chain = test::append(std::move(chain), test::make_box({1.2f * float(i), 0.0f, 0.0f},
                                                          {1.2f * float(i) + 1.0f, 1.0f, 1.0f}));
  const RigResult result = rig(chain);
  CHECK(result.body.roles.body_parts() == 5);
  CHECK(count_roots(result.skeleton) == 1);
  CHECK(count_end_joints(result.skeleton) == 2);
  CHECK(result.body.connect.bridges == 4);
}

TEST_CASE("the user can name the body: a box beside it becomes a prop") {
  const RawMesh two =
      test::append(test::make_box({0, 0, 0}, {1, 1, 4}), test::make_box({3, 0, 0}, {4, 1, 4}));
  RigParams params;
  params.body_parts = {1};
  const RigResult result = rig(two, params);
  CHECK(roles_of(result) == std::vector<PartRole>{PartRole::kProp, PartRole::kBody});
  for (const Joint& joint : result.skeleton.joints) CHECK(joint.position.x > 2.9);
  params.body_parts = {2};
  CHECK(test::thrown_kind([&] { rig(two, params); }) == ErrorKind::kUsage);
}

namespace {

// A float with its high byte (sign and exponent) changed to 0x7e: what one damaged byte of a
// file's binary buffer makes of a coordinate (1 becomes 8.5e37, -0.5 becomes 4.3e37).
float with_high_byte_damaged(float value) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  bits = (bits & 0x00ffffffu) | 0x7e000000u;
  std::memcpy(&value, &bits, 4);
  return value;
}

}  // namespace

TEST_CASE("a model whose every face the clean-up drops has no parts, and the rig says why") {
  // One coordinate of 1e37 makes every other face degenerate beside the model's size. The
  // parts' roles once took part 0 of no parts as the body (SIGSEGV in assign_part_roles).
  RawMesh box = test::make_box({0, 0, 0}, {1, 1, 1});
  RawMesh eight = test_mesh_named("eight.off");
  for (RawMesh* mesh : {&box, &eight}) {
    glm::vec3& corner = mesh->positions[1];
    corner.x = with_high_byte_damaged(corner.x);
    REQUIRE(corner.x > 1e37f);
    const CleanMesh clean = clean_mesh(*mesh);
    CHECK(clean.mesh.triangles.empty());
    CHECK(clean.report.degenerate_faces_removed == mesh->triangles.size());
    const ModelParts model = find_model_parts(clean.mesh, {});
    CHECK(model.parts.parts.empty());
    CHECK(model.roles.roles.empty());
    CHECK(model.roles.body_parts() == 0);
    PartRoleParams chosen;
    chosen.body = {0};
    CHECK(test::thrown_kind([&] { find_model_parts(clean.mesh, chosen); }) == ErrorKind::kUsage);
    CHECK(voxelize_for_rig(*mesh, {}).solid.inside_count == 0);
    try {
      rig(*mesh);
      FAIL("the rig of a model with no face left ran");
    } catch (const RigError& error) {
      CHECK(std::string(error.what())
                .find("no face is left after the clean-up (" +
                      std::to_string(mesh->triangles.size()) + " of " +
                      std::to_string(mesh->triangles.size()) + " faces degenerate") !=
            std::string::npos);
    }
  }
}

}  // namespace a3d
