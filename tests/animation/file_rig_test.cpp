// The file's own rig: assimp-testmodels characters' skeletons, skins and clips taken as they
// are, and taken again from our own glTF export of them.
#include "animation/file_rig.h"

#include "animation/clip.h"
#include "animation/pose.h"
#include "app/document/gltf_export.h"
#include "engine/scene_import.h"

#include "tests/clip_travel.h"
#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <set>
#include <string>
#include <vector>

namespace a3d {
namespace {

struct ReadRig {
  ImportedScene scene;
  SceneMotion motion;
  FileRig rig;
};

ReadRig read_rig(const std::filesystem::path& file) {
  ReadRig read;
  MeshWarnings warnings;
  read.scene = read_scene(file, warnings);
  read.motion = read_scene_motion(file, warnings);
  read.rig =
      file_rig_from_scene(read.scene.skeleton, read.scene.mesh.positions.size(), read.motion, file);
  return read;
}

double extent(const Skeleton& skeleton) {
  double size = 0.0;
  for (const Joint& a : skeleton.joints)
    for (const Joint& b : skeleton.joints)
      size = std::max(size, glm::length(a.position - b.position));
  return size;
}

// Per frame, the joints' global positions in the file's own motion, by the file's name.
std::vector<glm::dvec3> file_joint_positions(const SceneMotion& motion, std::size_t animation,
                                             int frame) {
  const std::size_t n = motion.names.size();
  std::vector<glm::dmat4> global(n);
  const SceneJointPose* local = motion.animations[animation].local.data() + std::size_t(frame) * n;
  std::vector<glm::dvec3> positions(n);
  for (std::size_t j = 0; j < n; ++j) {
    const glm::dmat4 own = scene_joint_matrix(local[j]);
    global[j] = motion.parents[j] < 0 ? own : global[std::size_t(motion.parents[j])] * own;
    positions[j] = glm::dvec3(global[j][3]);
  }
  return positions;
}

}  // namespace

TEST_CASE("animation_with_skeleton.fbx gives its own skeleton, skin and clip") {
  const std::filesystem::path file = test::assimp_model("FBX/animation_with_skeleton.fbx");
  const ReadRig read = read_rig(file);
  const FileRig& rig = read.rig;
  const FileSkeleton& artist = read.scene.skeleton;
  // The file's joints, as named, where they stand; no tails needed (the file has its _end nodes).
  REQUIRE(rig.skeleton.joints.size() == artist.size());
  for (std::size_t j = 0; j < artist.size(); ++j) {
    CHECK(rig.skeleton.joints[j].name == artist.names[j]);
    CHECK(rig.skeleton.joints[j].parent == artist.parents[j]);
    CHECK(glm::length(rig.skeleton.joints[j].position - artist.positions[j]) == 0.0);
  }
  CHECK(rig.skeleton.find("Bone.013_end") >= 0);
  CHECK(check_skin_weights(rig.weights, rig.skeleton, read.scene.mesh.positions.size()).empty());
  // Every vertex is moved by some bone: the weights are the skin's, not a stand-in.
  std::set<int> influences;
  for (const VertexInfluences& v : rig.weights.vertices)
    for (int k = 0; k < v.count(); ++k) influences.insert(v.joint[std::size_t(k)]);
  CHECK(influences.size() >= 10);

  REQUIRE(rig.clips.size() == 1);
  const FileClip& clip = rig.clips[0];
  CHECK(clip.name == "Armature|ArmatureAction");
  CHECK(clip.clip.frame_count() == read.motion.animations[0].frames);
  CHECK(clip.clip.frame_count() > 10);
  CHECK(test::clip_travel(rig.skeleton, clip.clip) > 0.05 * extent(rig.skeleton));

  // Posed by the clip, each joint stands where the file's own animation puts its node.
  const BoundClip bound = bind_clip(clip.clip, rig.skeleton);
  Pose pose;
  double worst = 0.0;
  for (int frame : {0, clip.clip.frame_count() / 3, clip.clip.frame_count() - 1}) {
    evaluate_pose(bound, double(frame + 1), pose);
    const std::vector<glm::dvec3> ours = posed_joint_positions(rig.skeleton, pose);
    const std::vector<glm::dvec3> theirs = file_joint_positions(read.motion, 0, frame);
    for (std::size_t m = 0; m < read.motion.names.size(); ++m) {
      const int j = rig.skeleton.find(read.motion.names[m]);
      if (j >= 0) worst = std::max(worst, glm::length(ours[std::size_t(j)] - theirs[m]));
    }
  }
  CHECK(worst <= 1e-6 * extent(rig.skeleton));
}

TEST_CASE("a weighted leaf bone gets a tail, and the glTF skin's weights are the file's") {
  const std::filesystem::path file = test::assimp_model("glTF2/simple_skin/simple_skin.gltf");
  const ReadRig read = read_rig(file);
  const FileRig& rig = read.rig;
  REQUIRE(read.scene.skeleton.size() == 2);
  REQUIRE(rig.skeleton.joints.size() == 3);  // the leaf bone's tail
  CHECK(rig.skeleton.joints[2].name.ends_with("_end"));
  CHECK(rig.skeleton.joints[2].parent == 1);
  // The weights as the file has them: each vertex's two, summing to 1.
  for (const FileBoneWeight& w : read.scene.skeleton.weights) {
    const VertexInfluences& v = rig.weights.vertices[w.vertex];
    bool found = false;
    for (int k = 0; k < v.count(); ++k)
      if (v.joint[std::size_t(k)] == w.joint) {
        found = true;
        CHECK(std::abs(v.weight[std::size_t(k)] - w.weight) <= 1e-6f);
      }
    CHECK(found);
  }
  REQUIRE(rig.clips.size() == 1);
  CHECK(test::clip_travel(rig.skeleton, rig.clips[0].clip) > 0.1 * extent(rig.skeleton));
}

TEST_CASE("our glTF export of a file's rig reads back as the same joints, weights and motion") {
  test::ScratchDir dir;
  for (const char* model : {"FBX/animation_with_skeleton.fbx", "glTF2/simple_skin/simple_skin.gltf",
                            "X/Testwuson.X", "X/BCN_Epileptic.X"}) {
    const std::string name = model;
    CAPTURE(name);
    const ReadRig first = read_rig(test::assimp_model(model));
    GltfExportInput input;
    input.mesh = &first.scene.mesh;
    input.skeleton = &first.rig.skeleton;
    input.weights = &first.rig.weights;
    for (const FileClip& clip : first.rig.clips) input.clips.push_back({clip.name, &clip.clip});
    const std::filesystem::path exported = dir / "exported.glb";
    export_gltf(exported, input);
    const ReadRig again = read_rig(exported);

    const Skeleton& a = first.rig.skeleton;
    const Skeleton& b = again.rig.skeleton;
    REQUIRE(a.joints.size() == b.joints.size());
    const double tolerance = 1e-5 * extent(a);
    for (std::size_t j = 0; j < a.joints.size(); ++j) {
      CHECK(a.joints[j].name == b.joints[j].name);
      CHECK(a.joints[j].parent == b.joints[j].parent);
      CHECK(glm::length(a.joints[j].position - b.joints[j].position) <= tolerance);
    }
    REQUIRE(first.rig.weights.vertices.size() == again.rig.weights.vertices.size());
    float worst = 0.0f;
    for (std::size_t v = 0; v < first.rig.weights.vertices.size(); ++v) {
      std::vector<float> wa(a.joints.size(), 0.0f), wb(a.joints.size(), 0.0f);
      const VertexInfluences& va = first.rig.weights.vertices[v];
      const VertexInfluences& vb = again.rig.weights.vertices[v];
      for (int k = 0; k < va.count(); ++k)
        wa[std::size_t(va.joint[std::size_t(k)])] = va.weight[std::size_t(k)];
      for (int k = 0; k < vb.count(); ++k)
        wb[std::size_t(vb.joint[std::size_t(k)])] = vb.weight[std::size_t(k)];
      for (std::size_t j = 0; j < wa.size(); ++j) worst = std::max(worst, std::abs(wa[j] - wb[j]));
    }
    CHECK(worst <= 1.0f / 255.0f);

    // The clip comes back and moves the joints as it did (glTF keeps times, and the reader
    // samples at its own 30 fps, so poses are compared at equal times).
    REQUIRE(again.rig.clips.size() == first.rig.clips.size());
    double most = 0.0;
    for (std::size_t c = 0; c < first.rig.clips.size(); ++c) {
      const Clip& ca = first.rig.clips[c].clip;
      const Clip& cb = again.rig.clips[c].clip;
      CAPTURE(first.rig.clips[c].name);
      CHECK(again.rig.clips[c].name == first.rig.clips[c].name);
      const BoundClip ba = bind_clip(ca, a), bb = bind_clip(cb, b);
      Pose pa, pb;
      double drift = 0.0;
      for (int frame = ca.first_frame; frame <= ca.last_frame; frame += 3) {
        const double seconds = double(frame - ca.first_frame) / ca.frame_rate;
        evaluate_pose(ba, double(frame), pa);
        evaluate_pose(bb, cb.first_frame + seconds * cb.frame_rate, pb);
        const std::vector<glm::dvec3> ja = posed_joint_positions(a, pa),
                                      jb = posed_joint_positions(b, pb);
        for (std::size_t j = 0; j < ja.size(); ++j)
          drift = std::max(drift, glm::length(ja[j] - jb[j]));
      }
      CHECK(drift <= 1e-3 * extent(a));
      CHECK(std::abs(test::clip_travel(b, cb) - test::clip_travel(a, ca)) <= 1e-3 * extent(a));
      most = std::max(most, test::clip_travel(b, cb));
    }
    CHECK(most > 0.05 * extent(b));  // a clip that plays (Testwuson's Wuson_Bind stands still)
  }
}

TEST_CASE("a file without bones, and one with vertices no bone holds, are refused by name") {
  MeshWarnings warnings;
  const std::filesystem::path spider = test::assimp_model("FBX/spider.fbx");
  const ImportedScene scene = read_scene(spider, warnings);
  try {
    file_rig_from_scene(scene.skeleton, scene.mesh.positions.size(), {}, spider);
    FAIL("a file without bones gave a rig");
  } catch (const FileRigError& error) {
    CHECK(std::string(error.what()).find("spider.fbx: the file has no bones") != std::string::npos);
    CHECK(error.kind() == ErrorKind::kBadInput);
  }
  // A skeleton that weighs only some vertices.
  FileSkeleton partial;
  partial.names = {"root", "tip"};
  partial.parents = {-1, 0};
  partial.positions = {glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0)};
  partial.rotations = {glm::dquat(1.0, 0.0, 0.0, 0.0), glm::dquat(1.0, 0.0, 0.0, 0.0)};
  partial.weights = {{0, 0, 1.0f}, {2, 0, 1.0f}};
  try {
    file_rig_from_scene(partial, 4, {}, "partial.glb");
    FAIL("vertices without weights gave a rig");
  } catch (const FileRigError& error) {
    CHECK(std::string(error.what()) ==
          "partial.glb: 2 of 4 vertices carry no bone weight (vertex 1 the first): they belong "
          "to a mesh that is neither skinned nor hung from a bone, so the file's rig cannot "
          "move them; rig the model instead");
  }
}

TEST_CASE("file joint names are made valid and unique") {
  FileSkeleton odd;
  odd.names = {"Bip01 Pelvis", "Bip01 Pelvis", ""};
  odd.parents = {-1, 0, 1};
  odd.positions = {glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(0.0, 2.0, 0.0)};
  odd.rotations.assign(3, glm::dquat(1.0, 0.0, 0.0, 0.0));
  odd.weights = {{0, 0, 0.5f}, {0, 1, 0.5f}};
  const FileRig rig = file_rig_from_scene(odd, 1, {}, "odd.x");
  REQUIRE(rig.skeleton.joints.size() == 3);
  CHECK(rig.skeleton.joints[0].name == "Bip01_Pelvis");
  CHECK(rig.skeleton.joints[1].name == "Bip01_Pelvis_2");
  CHECK(rig.skeleton.joints[2].name == "joint2");
  for (const Joint& joint : rig.skeleton.joints) CHECK(is_valid_joint_name(joint.name));
}

}  // namespace a3d
