// Game characters nobody here made (Debian's assimp-testmodels), rigged at the defaults as a
// user would open them: one tree, every joint inside, an animator's joint count, hands, feet,
// head and tail where the artist put them, accessories following the skin they sit on, and
// weights that sum to one.
#include "skeleton/rig.h"

#include "animation/pose.h"
#include "animation/skinning.h"
#include "engine/mesh_queries.h"
#include "engine/scene_import.h"
#include "skeleton/skeleton_metrics.h"
#include "tests/artist_models.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace a3d {
namespace {

// What each model must give, beyond what every character gives.
struct Expected {
  int min_joints = 12, max_joints = 60;  // the animator-sized range, fingers aside
  int body_parts = 1;
  int accessories = 0;
  // CD-J2J against the artist's whole skeleton, fingers and face included, over the diagonal:
  // the 3%, where we reach it (docs/results.md gives every model's figure).
  double cd_all = 0.03;
};

// The bar of animation_with_skeleton.fbx is no character: a bent box wants a chain, not 12
// joints. The spider's legs are eight separate parts around a body of eight more.
const std::map<std::string, Expected>& expectations() {
  static const std::map<std::string, Expected> table = {
      {"X/BCN_Epileptic.X", {12, 60, 1, 3}},
      {"FBX/animation_with_skeleton.fbx", {3, 20, 1, 0}},
      {"Collada/human.zae", {12, 60, 1, 4}},
      // The Wuson's spine runs along its back and its legs hang from it, where the medial axis
      // runs through the middle of the trunk: 3.7% today.
      {"SMD/WusonSMD.smd", {12, 60, 1, 48, 0.04}},
      {"MS3D/Wuson.ms3d", {12, 60, 1, 48, 0.04}},
      {"FBX/spider.fbx", {12, 60, 12, 6}},
  };
  return table;
}

// How far `p` is from the bones leaving `joint` (from the joint itself when it has none).
double distance_to_bones_of(const Skeleton& skeleton, int joint, const glm::dvec3& p) {
  const glm::dvec3 head = skeleton.joints[std::size_t(joint)].position;
  double best = glm::distance(p, head);
  for (const Joint& child : skeleton.joints)
    if (child.parent == joint) best = std::min(best, distance_to_segment(p, head, child.position));
  return best;
}

TEST_CASE("the artists' game characters rig at the defaults as an animator expects") {
  const std::filesystem::path models = test::assimp_model("");
  for (const test::ModelCase& c : test::model_cases()) {
    CAPTURE(c.model);
    const Expected expected = expectations().at(c.model);
    MeshWarnings warnings;
    const ImportedScene scene = read_scene(models / c.model, warnings);
    const RawMesh& mesh = scene.mesh;
    const double diagonal = compute_bounding_box(mesh.positions).diagonal();
    const RigResult rig = RigJob{&mesh, RigParams{}}.Run();
    const Skeleton& skeleton = rig.skeleton;

    // One tree, animator-sized, wholly inside the surface.
    CHECK(count_roots(skeleton) == 1);
    // The fingers stage adds its chains on top (an artist's hand has 15 finger joints).
    const int joints = int(skeleton.joints.size()) - 4 * rig.fingers.fingers;
    CHECK(joints >= expected.min_joints);
    CHECK(joints <= expected.max_joints);
    int outside = 0;
    for (const Joint& joint : skeleton.joints) outside += !is_inside(mesh, joint.position);
    CHECK(outside == 0);

    // Roles: the body found, eyes, ears, cards and small pieces left to follow it.
    int body = 0, accessories = 0, props = 0;
    for (PartRole role : rig.body.roles.roles) {
      body += role == PartRole::kBody;
      accessories += role == PartRole::kAccessory;
      props += role == PartRole::kProp;
    }
    CHECK(body == expected.body_parts);
    CHECK(accessories == expected.accessories);
    CHECK(props == 0);

    // Every accessory is named for a joint whose bones pass near it.
    const CleanMesh& clean = rig.body.clean;
    std::vector<int> part_of_clean_vertex(clean.mesh.positions.size(), -1);
    std::vector<int> body_triangles;
    for (std::size_t p = 0; p < rig.body.parts.parts.size(); ++p) {
      if (rig.body.roles.roles[p] == PartRole::kBody) {
        const auto& triangles = rig.body.parts.parts[p].triangles;
        body_triangles.insert(body_triangles.end(), triangles.begin(), triangles.end());
        continue;
      }
      CAPTURE(p);
      const int joint = rig.part_joints[p];
      REQUIRE(joint >= 0);
      glm::dvec3 centre(0.0);
      int corners = 0;
      for (int f : rig.body.parts.parts[p].triangles)
        for (int v : clean.mesh.triangles[std::size_t(f)]) {
          centre += glm::dvec3(clean.mesh.positions[std::size_t(v)]);
          ++corners;
          part_of_clean_vertex[std::size_t(v)] = int(p);
        }
      centre /= double(corners);
      CHECK(distance_to_bones_of(skeleton, joint, centre) < 0.15 * diagonal);
    }
    REQUIRE(rig.weights.vertices.size() == mesh.positions.size());
    int bad_sums = 0;
    SkinWeights clean_weights;
    clean_weights.vertices.resize(clean.mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const VertexInfluences& w = rig.weights.vertices[v];
      double sum = 0.0;
      for (int k = 0; k < w.count(); ++k) sum += w.weight[std::size_t(k)];
      bad_sums += std::abs(sum - 1.0) > 1e-5;
      if (clean.vertex_of[v] >= 0) clean_weights.vertices[std::size_t(clean.vertex_of[v])] = w;
    }
    CHECK(bad_sums == 0);
    // Every joint bent by 20 degrees: an accessory's vertex keeps its distance to the point of
    // the body's skin nearest it at rest, as a strap on the skin would, within 0.2 % of the
    // diagonal (bound rigidly to one joint, as they were before, these models' accessories
    // drift by three times that and more).
    Pose bent = Pose::rest(skeleton);
    for (JointTransform& joint : bent.local)
      joint.rotation = rotation_from_euler_degrees({20.0, 0.0, 10.0});
    const std::vector<glm::vec3> posed =
        skin_positions(clean.mesh.positions, clean_weights,
                       compute_skinning_transforms(skeleton, bent), SkinningMethod::kLinear);
    const TriangleTree body_tree(clean.mesh, body_triangles);
    int drifting = 0, accessory_vertices = 0;
    double worst = 0.0;
    for (std::size_t v = 0; v < clean.mesh.positions.size(); ++v) {
      const int p = part_of_clean_vertex[v];
      if (p < 0) continue;
      const VertexInfluences& w = clean_weights.vertices[v];
      if (rig.body.roles.roles[std::size_t(p)] == PartRole::kProp) {
        // A prop stays rigid, on the joint it is named for.
        CHECK((w.count() == 1 && w.joint[0] == rig.part_joints[std::size_t(p)]));
        continue;
      }
      ++accessory_vertices;
      const TriangleTree::Nearest under = body_tree.nearest(glm::dvec3(clean.mesh.positions[v]));
      const auto& t = clean.mesh.triangles[std::size_t(under.triangle)];
      glm::dvec3 skin(0.0);
      for (int k = 0; k < 3; ++k)
        skin += under.barycentric[k] * glm::dvec3(posed[std::size_t(t[std::size_t(k)])]);
      const double gap = glm::distance(glm::dvec3(posed[v]), skin);
      worst = std::max(worst, std::abs(gap - under.distance));
      drifting += std::abs(gap - under.distance) > 0.002 * diagonal;
    }
    if (accessory_vertices > 0)
      MESSAGE(std::string(c.model) << ": " << accessory_vertices
                                   << " accessory vertices, the largest drift from the skin "
                                   << 100.0 * worst / diagonal << " % of the diagonal");
    CHECK(drifting == 0);

    // Against the artist: the limb tips reached, the joints near the artist's.
    const std::optional<test::Artist> artist = test::load_artist(models, c, scene);
    if (!artist) continue;
    const auto tips = test::positions_named(*artist, c.tips, c.model);
    CHECK(limb_tip_recall(tips, end_joint_positions(skeleton), 0.10 * diagonal) >= 0.9);
    const auto major = test::positions_named(*artist, c.major, c.model);
    // The major joints leave the artist's fingers out; ours too.
    std::vector<glm::dvec3> body_joints;
    for (const Joint& joint : skeleton.joints)
      if (joint.name.rfind("finger", 0) != 0) body_joints.push_back(joint.position);
    CHECK(chamfer_joint_distance(body_joints, major, diagonal) <= 0.04);
    CHECK(chamfer_joint_distance(joint_positions(skeleton), artist->skeleton.positions, diagonal) <=
          expected.cd_all);
    CHECK(double(joints) >= 0.5 * double(major.size()));
    CHECK(double(joints) <= 1.5 * double(major.size()));
  }
}

}  // namespace
}  // namespace a3d
