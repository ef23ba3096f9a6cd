#include "app/document/gltf_export.h"

#include "animation/clip_io.h"
#include "animation/pose.h"
#include "app/cli/cli.h"
#include "app/document/project.h"
#include "engine/file_io.h"
#include "engine/media/image.h"
#include "engine/mesh_io.h"
#include "engine/scene_import.h"
#include "skeleton/skeleton_edit.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include "tests/look_character.h"
#include "tests/look_checks.h"
#include "tests/test_support.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <doctest/doctest.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace a3d {
namespace {

// A small tree: a root with a long spine (two joints) and a short arm, and a leaf.
Skeleton small_skeleton() {
  Skeleton s;
  s.joints = {{"root", -1, {0.0, 0.0, 0.0}, 0.1},  {"spine1", 0, {0.0, 0.0, 1.0}, 0.1},
              {"spine2", 1, {0.3, 0.0, 2.0}, 0.1}, {"head", 2, {0.3, 0.5, 2.5}, 0.1},
              {"arm", 0, {1.0, 0.0, 0.0}, 0.1},    {"hand", 4, {1.0, -1.0, 0.0}, 0.1}};
  return s;
}

glm::dmat4 trs(const glm::dvec3& t, const glm::dquat& r, const glm::dvec3& s) {
  return glm::scale(glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(r), s);
}

double max_difference(const glm::dmat4& a, const glm::dmat4& b) {
  double d = 0.0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

// The glTF nodes' global transforms at sample `index` of every channel (rest where a joint
// has none).
std::vector<glm::dmat4> node_globals(const GltfScene& scene, const GltfAnimation* animation,
                                     std::size_t index) {
  std::vector<glm::dvec3> t, s;
  std::vector<glm::dquat> r;
  for (const GltfJoint& joint : scene.joints) {
    t.push_back(joint.translation);
    r.push_back(joint.rotation);
    s.push_back(glm::dvec3(1.0));
  }
  if (animation)
    for (const GltfChannel& channel : animation->channels) {
      const glm::dvec4& v = channel.values.at(index);
      const std::size_t j = std::size_t(channel.joint);
      if (channel.path == GltfPath::kTranslation) t[j] = glm::dvec3(v);
      if (channel.path == GltfPath::kScale) s[j] = glm::dvec3(v);
      if (channel.path == GltfPath::kRotation) r[j] = glm::dquat(v.w, v.x, v.y, v.z);
    }
  std::vector<glm::dmat4> globals;
  for (std::size_t j = 0; j < scene.joints.size(); ++j) {
    const glm::dmat4 local = trs(t[j], r[j], s[j]);
    const int parent = scene.joints[j].parent;
    globals.push_back(parent >= 0 ? globals[std::size_t(parent)] * local : local);
  }
  return globals;
}

// An empty clip over frames first to last.
Clip clip_over(int first, int last) {
  Clip clip;
  clip.first_frame = first;
  clip.last_frame = last;
  return clip;
}

RawMesh one_triangle_per_joint(const Skeleton& skeleton, SkinWeights& weights) {
  RawMesh mesh;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const glm::vec3 p(skeleton.joints[j].position);
    const int first = int(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(),
                          {p + glm::vec3(0.1f, 0, 0), p + glm::vec3(0, 0.1f, 0), p});
    mesh.triangles.push_back({first, first + 1, first + 2});
    for (int k = 0; k < 3; ++k) {
      VertexInfluences v;
      const int parent = skeleton.joints[j].parent;
      v.joint = {parent >= 0 ? parent : int(j), -1, -1, -1};
      v.weight = {1.0f, 0, 0, 0};
      if (k == 2 && parent >= 0) {
        v.joint = {parent, 0, -1, -1};
        v.weight = {0.7f, 0.3f, 0, 0};
      }
      weights.vertices.push_back(v);
    }
  }
  return mesh;
}

// The exported glTF's node tree, posed: each node's rest transform from the file, with the
// rotations in `keyed` (by node name) put in place of its rest rotation, as a player applies
// a clip's rotation channels. Global positions by node name.
std::map<std::string, glm::dvec3> posed_node_positions(
    const nlohmann::json& doc, const std::map<std::string, glm::dquat>& keyed) {
  const auto& nodes = doc.at("nodes");
  std::vector<int> parent(nodes.size(), -1);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].contains("children"))
      for (const auto& child : nodes[i].at("children")) parent[child.get<std::size_t>()] = int(i);
  std::vector<glm::dmat4> global(nodes.size());
  std::vector<char> done(nodes.size(), 0);
  std::function<glm::dmat4(std::size_t)> solve = [&](std::size_t i) -> glm::dmat4 {
    if (done[i]) return global[i];
    const auto& node = nodes[i];
    glm::dvec3 t(0.0), sc(1.0);
    glm::dquat r(1.0, 0.0, 0.0, 0.0);
    if (node.contains("translation"))
      for (int k = 0; k < 3; ++k) t[k] = node.at("translation").at(std::size_t(k)).get<double>();
    if (node.contains("rotation")) {
      const auto& q = node.at("rotation");
      r = glm::dquat(q.at(3).get<double>(), q.at(0).get<double>(), q.at(1).get<double>(),
                     q.at(2).get<double>());
    }
    const std::string name = node.value("name", "");
    if (const auto it = keyed.find(name); it != keyed.end()) r = it->second;
    const glm::dmat4 local = trs(t, r, sc);
    global[i] = parent[i] >= 0 ? solve(std::size_t(parent[i])) * local : local;
    done[i] = 1;
    return global[i];
  };
  std::map<std::string, glm::dvec3> positions;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    positions[nodes[i].value("name", "")] = glm::dvec3(solve(i)[3]);
  return positions;
}

std::string base64(const std::string& bytes) {
  static const char* const kDigits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = unsigned(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= unsigned(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= unsigned(static_cast<unsigned char>(bytes[i + 2]));
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

// Adds to the glTF document an animation "bend" that holds each node of `keyed` (by name) at
// its rotation over one second: a clip keyed on bone names alone, as another tool writes one.
void add_clip_keyed_by_name(nlohmann::json& doc, const std::map<std::string, glm::dquat>& keyed) {
  std::string bytes;
  auto put = [&](float v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(0.0f);
  put(1.0f);
  const std::size_t buffer = doc.at("buffers").size();
  nlohmann::json& accessors = doc["accessors"];
  nlohmann::json& views = doc["bufferViews"];
  const std::size_t times = accessors.size();
  views.push_back({{"buffer", buffer}, {"byteOffset", 0}, {"byteLength", 8}});
  accessors.push_back({{"bufferView", views.size() - 1},
                       {"componentType", 5126},
                       {"count", 2},
                       {"type", "SCALAR"},
                       {"min", {0.0}},
                       {"max", {1.0}}});
  nlohmann::json animation = {{"name", "bend"},
                              {"samplers", nlohmann::json::array()},
                              {"channels", nlohmann::json::array()}};
  const auto& nodes = doc.at("nodes");
  for (const auto& [name, q] : keyed) {
    std::size_t node = 0;
    while (node < nodes.size() && nodes[node].value("name", "") != name) ++node;
    REQUIRE(node < nodes.size());
    const std::size_t offset = bytes.size();
    for (int k = 0; k < 2; ++k)
      for (double c : {q.x, q.y, q.z, q.w}) put(float(c));
    views.push_back({{"buffer", buffer}, {"byteOffset", offset}, {"byteLength", 32}});
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", 5126},
                         {"count", 2},
                         {"type", "VEC4"}});
    animation["samplers"].push_back(
        {{"input", times}, {"output", accessors.size() - 1}, {"interpolation", "LINEAR"}});
    animation["channels"].push_back({{"sampler", animation["samplers"].size() - 1},
                                     {"target", {{"node", node}, {"path", "rotation"}}}});
  }
  doc["buffers"].push_back({{"byteLength", bytes.size()},
                            {"uri", "data:application/octet-stream;base64," + base64(bytes)}});
  doc["animations"].push_back(animation);
}

// Global node positions of a file as assimp reads it, with the rotation keys of its animation
// `clip` (at its last key) in place of the nodes' rest rotations.
std::map<std::string, glm::dvec3> assimp_posed_positions(const std::filesystem::path& file,
                                                         const std::string& clip) {
  Assimp::Importer importer;
  const aiScene* ai = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  REQUIRE(ai != nullptr);
  std::map<std::string, aiQuaternion> keyed;
  for (unsigned a = 0; a < ai->mNumAnimations; ++a) {
    if (std::string(ai->mAnimations[a]->mName.C_Str()) != clip) continue;
    for (unsigned c = 0; c < ai->mAnimations[a]->mNumChannels; ++c) {
      const aiNodeAnim* channel = ai->mAnimations[a]->mChannels[c];
      REQUIRE(channel->mNumRotationKeys > 0);
      keyed[channel->mNodeName.C_Str()] =
          channel->mRotationKeys[channel->mNumRotationKeys - 1].mValue;
    }
  }
  REQUIRE_FALSE(keyed.empty());
  std::map<std::string, glm::dvec3> positions;
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node,
                                                                    const aiMatrix4x4& parent) {
    aiMatrix4x4 local = node->mTransformation;
    if (const auto it = keyed.find(node->mName.C_Str()); it != keyed.end()) {
      aiVector3D scale, translation;
      aiQuaternion rotation;
      local.Decompose(scale, rotation, translation);
      local = aiMatrix4x4(scale, it->second, translation);
    }
    const aiMatrix4x4 global = parent * local;
    positions[node->mName.C_Str()] = glm::dvec3(global.a4, global.b4, global.c4);
    for (unsigned k = 0; k < node->mNumChildren; ++k) walk(node->mChildren[k], global);
  };
  walk(ai->mRootNode, aiMatrix4x4());
  return positions;
}

struct Forearms {
  const char* left_fore;
  const char* left_hand;
  const char* right_fore;
  const char* right_hand;
};

// A clip that turns both forearms of the exported `doc` 90 degrees about the template's hinge
// (keyed on the bone names alone) carries both hands forward, as we pose it and as assimp
// reads it back from the file (written into `out`).
void check_forearm_turns_carry_hands_forward(const nlohmann::json& doc, const Forearms& bones,
                                             const glm::dvec3& forward, bool unreal,
                                             const std::filesystem::path& out);

TEST_CASE("a clip keyed on a template's bone names turns both forearms so the hands go forward") {
  const test::ScratchDir dir;
  const std::string mesh = test::test_mesh("man.off").string();
  const std::map<std::string, Forearms> forearms = {
      {"mixamo",
       {"mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightForeArm",
        "mixamorig:RightHand"}},
      {"unreal", {"lowerarm_l", "hand_l", "lowerarm_r", "hand_r"}},
      {"unity", {"LeftLowerArm", "LeftHand", "RightLowerArm", "RightHand"}},
      {"vrm", {"leftLowerArm", "leftHand", "rightLowerArm", "rightHand"}},
      {"rigify", {"DEF-forearm.L", "DEF-hand.L", "DEF-forearm.R", "DEF-hand.R"}},
  };
  for (const auto& [name, bones] : forearms) {
    CAPTURE(name);
    const auto out = dir / name;
    std::ostringstream rig_out, err;
    REQUIRE(std::get<int>(
                run_command_line({"rig", mesh, "--template", name, "--out", out.string(), "--json"},
                                 rig_out, err)) == kExitOk);
    const auto report = nlohmann::json::parse(rig_out.str());
    CHECK(report.at("template") == name);
    const auto& f = report.at("labels").at("forward");
    const glm::dvec3 forward(f.at(0).get<double>(), f.at(1).get<double>(), f.at(2).get<double>());
    const std::string gltf = (out / "man.gltf").string();
    std::ostringstream export_out;
    REQUIRE(
        std::get<int>(run_command_line({"export", mesh, "--skel", (out / "man.skel").string(),
                                        "--weights", (out / "man.weights").string(), "-o", gltf},
                                       export_out, err)) == kExitOk);
    const auto doc = nlohmann::json::parse(read_file(gltf));
    check_forearm_turns_carry_hands_forward(doc, bones, forward, name == "unreal", out);
  }
}

void check_forearm_turns_carry_hands_forward(const nlohmann::json& doc, const Forearms& bones,
                                             const glm::dvec3& forward, bool unreal,
                                             const std::filesystem::path& out) {
  // The clip: each forearm's rest rotation, then 90 degrees about the template's hinge.
  const glm::dquat turn =
      glm::angleAxis(glm::half_pi<double>(), unreal ? glm::dvec3(0, 0, 1) : glm::dvec3(1, 0, 0));
  std::map<std::string, glm::dquat> keyed;
  for (const auto& node : doc.at("nodes")) {
    const std::string node_name = node.value("name", "");
    if (node_name != bones.left_fore && node_name != bones.right_fore) continue;
    const auto& q = node.at("rotation");
    keyed[node_name] = glm::dquat(q.at(3).get<double>(), q.at(0).get<double>(),
                                  q.at(1).get<double>(), q.at(2).get<double>()) *
                       turn;
  }
  REQUIRE(keyed.size() == 2);
  const auto rest = posed_node_positions(doc, {});
  const auto posed = posed_node_positions(doc, keyed);
  // The same clip written into the file and read back by assimp, which knows nothing of us:
  // the hands go where the nodes above put them.
  nlohmann::json clip_doc = doc;
  add_clip_keyed_by_name(clip_doc, keyed);
  write_file_atomically(out / "bend.gltf", clip_doc.dump());
  const auto read_back = assimp_posed_positions(out / "bend.gltf", "bend");
  for (const char* hand : {bones.left_hand, bones.right_hand}) {
    REQUIRE(read_back.count(hand) == 1);
    CHECK(glm::length(read_back.at(hand) - posed.at(hand)) <
          1e-4 * (1.0 + glm::length(posed.at(hand))));
  }
  for (const auto& [fore, hand] : {std::pair{bones.left_fore, bones.left_hand},
                                   std::pair{bones.right_fore, bones.right_hand}}) {
    CAPTURE(std::string(hand));
    REQUIRE(posed.count(hand) == 1);
    const glm::dvec3 before = glm::normalize(rest.at(hand) - rest.at(fore));
    const glm::dvec3 after = glm::normalize(posed.at(hand) - rest.at(fore));
    // man.off's forearms lie across his facing: the turned forearm points forward, and the
    // hand moved forward (a wrong roll sends it up, down or back).
    CHECK(std::abs(glm::dot(before, forward)) < 0.5);
    CHECK(glm::dot(after, forward) > 0.85);
    CHECK(glm::dot(posed.at(hand) - rest.at(hand), forward) > 0.0);
  }
}

// The window's rest-pose edits after a template rig (a bone split, a spine segment deleted,
// the weights carried as the window carries them) keep the template's bone roll in the
// export: the same clip still carries both hands forward.
TEST_CASE("a template rig edited in its rest pose exports with its bone roll") {
  const test::ScratchDir dir;
  const std::string mesh = test::test_mesh("man.off").string();
  struct Case {
    const char* name;
    Forearms bones;
    const char* spine;  // a segment to delete
  };
  for (const Case& c :
       {Case{"mixamo",
             {"mixamorig:LeftForeArm", "mixamorig:LeftHand", "mixamorig:RightForeArm",
              "mixamorig:RightHand"},
             "mixamorig:Spine1"},
        Case{"unreal", {"lowerarm_l", "hand_l", "lowerarm_r", "hand_r"}, "spine_03"}}) {
    CAPTURE(std::string(c.name));
    const auto out = dir / c.name;
    std::ostringstream rig_out, err;
    REQUIRE(std::get<int>(run_command_line(
                {"rig", mesh, "--template", c.name, "--out", out.string(), "--json"}, rig_out,
                err)) == kExitOk);
    const auto report = nlohmann::json::parse(rig_out.str());
    const auto& f = report.at("labels").at("forward");
    const glm::dvec3 forward(f.at(0).get<double>(), f.at(1).get<double>(), f.at(2).get<double>());
    Skeleton skeleton = read_skeleton(out / "man.skel");
    SkinWeights weights = read_skin_weights(out / "man.weights", skeleton);
    for (const auto& [edit_name, joint] :
         {std::pair{"split", c.bones.left_hand}, std::pair{"delete", c.spine}}) {
      CAPTURE(std::string(edit_name) + " " + joint);
      const int j = skeleton.find(joint);
      REQUIRE(j >= 0);
      SkeletonEdit edit;
      REQUIRE((std::string(edit_name) == "split" ? split_bone(skeleton, j, edit)
                                                 : delete_joint(skeleton, j, edit))
                  .empty());
      weights = remap_skin_weights(weights, skeleton, edit);
      skeleton = edit.skeleton;
    }
    REQUIRE(skeleton.rest_rotations.size() == skeleton.joints.size());
    write_skeleton(out / "edited.skel", skeleton);
    write_skin_weights(out / "edited.weights", weights, skeleton);
    const std::string gltf = (out / "edited.gltf").string();
    std::ostringstream export_out;
    REQUIRE(
        std::get<int>(run_command_line({"export", mesh, "--skel", (out / "edited.skel").string(),
                                        "--weights", (out / "edited.weights").string(), "-o", gltf},
                                       export_out, err)) == kExitOk);
    check_forearm_turns_carry_hands_forward(nlohmann::json::parse(read_file(gltf)), c.bones,
                                            forward, std::string(c.name) == "unreal", out);
  }
}

TEST_CASE("--template: not with --names, refused for a quadruped, saved with the project") {
  const test::ScratchDir dir;
  auto run = [](std::vector<std::string> args, std::string* err_text = nullptr) {
    std::ostringstream out, err;
    const int code = std::get<int>(run_command_line(args, out, err));
    if (err_text) *err_text = err.str();
    return code;
  };
  const std::string man = test::test_mesh("man.off").string();
  std::string err;
  CHECK(run({"rig", man, "--template", "mixamo", "--names", "labels", "--out", dir.path().string()},
            &err) == kExitUsage);
  CHECK(err.find("--names") != std::string::npos);
  CHECK(run({"rig", man, "--template", "maya", "--out", dir.path().string()}, &err) == kExitUsage);
  const std::string cow = test::test_mesh("cow.off").string();
  CHECK(run({"rig", cow, "--template", "mixamo", "--no-weights", "--out", dir.path().string()},
            &err) == kExitBadInput);
  CHECK(err.find("cow.off") != std::string::npos);
  CHECK(err.find("plan is quadruped") != std::string::npos);
  const std::string project = (dir / "man.a3dproj").string();
  REQUIRE(run({"project", "new", man, "--rig", "--template", "vrm", "-o", project}) == kExitOk);
  const auto manifest = nlohmann::json::parse(read_file(dir / "man.a3dproj" / "manifest.json"));
  CHECK(manifest.at("template") == "vrm");
  const LoadedProject loaded = load_project(project);
  CHECK(loaded.project.rig_template == RigTemplate::kVrm);
  REQUIRE(loaded.project.skeleton.has_value());
  CHECK(loaded.project.skeleton->find("leftLowerArm") >= 0);
  CHECK(loaded.project.skeleton->rest_rotations.size() == loaded.project.skeleton->joints.size());
  // Its export keeps the template's names; --template on export conforms a plain rig too.
  CHECK(run({"export", project, "-o", (dir / "vrm.glb").string()}) == kExitOk);
  MeshWarnings warnings;
  const FileSkeleton read = read_scene(dir / "vrm.glb", warnings).skeleton;
  CHECK(std::find(read.names.begin(), read.names.end(), "rightUpperLeg") != read.names.end());
  REQUIRE(run({"rig", man, "--out", dir.path().string()}) == kExitOk);
  CHECK(run({"export", man, "--skel", (dir / "man.skel").string(), "--weights",
             (dir / "man.weights").string(), "--template", "unreal", "-o",
             (dir / "unreal.glb").string()}) == kExitOk);
  const FileSkeleton unreal = read_scene(dir / "unreal.glb", warnings).skeleton;
  CHECK(std::find(unreal.names.begin(), unreal.names.end(), "spine_05") != unreal.names.end());
  // A rig conformed to one template goes to another by the labels its .skel keeps.
  const auto mixamo = dir / "mixamo";
  REQUIRE(run({"rig", man, "--template", "mixamo", "--out", mixamo.string()}) == kExitOk);
  CHECK(read_file(mixamo / "man.skel").find("label 0 pelvis center") != std::string::npos);
  CHECK(run({"export", man, "--skel", (mixamo / "man.skel").string(), "--weights",
             (mixamo / "man.weights").string(), "--template", "unity", "-o",
             (dir / "unity.glb").string()}) == kExitOk);
  const FileSkeleton unity = read_scene(dir / "unity.glb", warnings).skeleton;
  // Unity's 22 bones without fingers and the 15 of man.off's right hand (its five fingers are
  // apart, the left hand's are not).
  CHECK(unity.size() == 22 + 15);
  CHECK(std::find(unity.names.begin(), unity.names.end(), "UpperChest") != unity.names.end());
  CHECK(run({"export", man, "--skel", (dir / "man.skel").string(), "--weights",
             (dir / "man.weights").string(), "--template", "unreal", "--names", "mixamo", "-o",
             (dir / "x.glb").string()}) == kExitUsage);
}

}  // namespace

TEST_CASE("main children are the largest subtrees, then the farthest") {
  const std::vector<int> main = main_children(small_skeleton());
  CHECK(main == std::vector<int>{1, 2, 3, -1, 5, -1});
  Skeleton tie;
  tie.joints = {{"root", -1, {0, 0, 0}, 1}, {"near", 0, {0, 1, 0}, 1}, {"far", 0, {0, 0, 3}, 1}};
  CHECK(main_children(tie) == std::vector<int>{2, -1, -1});
}

TEST_CASE("each joint's rest +Y points along its bone to its main child; ends keep the parent's") {
  const Skeleton skeleton = small_skeleton();
  const std::vector<glm::dquat> rests = joint_rest_rotations(skeleton);
  const std::vector<int> main = main_children(skeleton);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    CHECK(std::abs(glm::length(rests[j]) - 1.0) < 1e-12);
    if (main[j] < 0) {
      const int parent = skeleton.joints[j].parent;
      CHECK(max_difference(glm::mat4_cast(rests[j]), glm::mat4_cast(rests[std::size_t(parent)])) <
            1e-12);
      continue;
    }
    const glm::dvec3 bone = glm::normalize(skeleton.joints[std::size_t(main[j])].position -
                                           skeleton.joints[j].position);
    CHECK(glm::length(rests[j] * glm::dvec3(0, 1, 0) - bone) < 1e-12);
  }
  // A bone pointing straight down (opposite +Y) still gets a proper rotation.
  Skeleton down;
  down.joints = {{"root", -1, {0, 0, 0}, 1}, {"tip", 0, {0, -2, 0}, 1}};
  const glm::dquat q = joint_rest_rotations(down)[0];
  CHECK(glm::length(q * glm::dvec3(0, 1, 0) - glm::dvec3(0, -1, 0)) < 1e-9);
}

TEST_CASE("the glTF nodes skin exactly as our poses do, at rest and at every frame") {
  const Skeleton skeleton = small_skeleton();
  SkinWeights weights;
  const RawMesh mesh = one_triangle_per_joint(skeleton, weights);
  Clip clip = clip_over(3, 11);
  clip.frame_rate = 12.0;
  const char* names[] = {"root", "spine1", "spine2", "arm", "hand"};
  int n = 0;
  for (const char* name : names) {
    Track track{name, {}};
    for (int k = 0; k < 3; ++k) {
      Key key;
      key.frame = 3 + 4 * k;
      key.interpolation = Interpolation::kSmooth;  // baked: a sample at every frame
      key.value.rotation =
          glm::angleAxis(0.4 * std::sin(k + n), glm::normalize(glm::dvec3(1, n, 2)));
      key.value.translation = glm::dvec3(0.1 * k, -0.05 * n, 0.02);
      key.value.scale = glm::dvec3(1.0 + 0.1 * k);
      track.keys.push_back(key);
    }
    clip.tracks.push_back(track);
    ++n;
  }
  for (bool z_up : {false, true}) {
    CAPTURE(z_up);
    GltfExportInput input;
    input.mesh = &mesh;
    input.skeleton = &skeleton;
    input.weights = &weights;
    input.clips = {{"wave", &clip}};
    input.z_up = z_up;
    GltfExportReport report;
    const GltfScene scene = build_gltf_scene(input, &report);
    REQUIRE(scene.joints.size() == skeleton.joints.size());
    REQUIRE(scene.animations.size() == 1);
    CHECK(report.channels == scene.animations[0].channels.size());
    // The turn --up z applies: (x, y, z) -> (x, z, -y).
    glm::dmat4 turn(1.0);
    if (z_up) turn = glm::rotate(glm::dmat4(1.0), -glm::half_pi<double>(), glm::dvec3(1, 0, 0));
    CHECK(glm::length(glm::dvec3(turn * glm::dvec4(1, 2, 3, 1)) -
                      (z_up ? glm::dvec3(1, 3, -2) : glm::dvec3(1, 2, 3))) < 1e-12);

    // Rest: N_j * IBM_j is the identity.
    const std::vector<glm::dmat4> rest = node_globals(scene, nullptr, 0);
    for (std::size_t j = 0; j < rest.size(); ++j)
      CHECK(max_difference(rest[j] * scene.inverse_bind[j], glm::dmat4(1.0)) < 1e-12);

    const BoundClip bound = bind_clip(clip, skeleton);
    for (const GltfChannel& channel : scene.animations[0].channels) {
      REQUIRE(channel.times.size() == 9);  // smooth keys: baked at frames 3..11
      CHECK(channel.interpolation == GltfInterpolation::kLinear);
      CHECK(channel.times.front() == 0.0f);
      CHECK(channel.times.back() == doctest::Approx(8.0 / 12.0));
    }
    for (int frame = 3; frame <= 11; ++frame) {
      CAPTURE(frame);
      Pose pose = Pose::rest(skeleton);
      evaluate_pose(bound, frame, pose);
      const std::vector<glm::dmat4> ours = compute_skinning_transforms(skeleton, pose);
      const std::vector<glm::dmat4> nodes =
          node_globals(scene, &scene.animations[0], std::size_t(frame - 3));
      for (std::size_t j = 0; j < ours.size(); ++j) {
        CAPTURE(j);
        const glm::dmat4 expected = turn * ours[j] * glm::inverse(turn);
        CHECK(max_difference(nodes[j] * scene.inverse_bind[j], expected) < 1e-9);
      }
    }
  }
}

TEST_CASE("linear and constant tracks keep their keys as LINEAR and STEP channels") {
  const Skeleton skeleton = small_skeleton();
  SkinWeights weights;
  const RawMesh mesh = one_triangle_per_joint(skeleton, weights);
  Clip clip = clip_over(1, 24);
  Track linear{"spine1", {}}, constant{"arm", {}};
  for (int frame : {5, 12, 20}) {
    Key key;
    key.frame = frame;
    key.value.rotation = glm::angleAxis(0.02 * frame, glm::dvec3(0, 0, 1));
    key.interpolation = Interpolation::kLinear;
    linear.keys.push_back(key);
    key.interpolation = Interpolation::kConstant;
    constant.keys.push_back(key);
  }
  clip.tracks = {linear, constant, Track{"no_such_joint", {Key{}}}};
  GltfExportInput input;
  input.mesh = &mesh;
  input.skeleton = &skeleton;
  input.weights = &weights;
  input.clips = {{"steps", &clip}};
  GltfExportReport report;
  const GltfScene scene = build_gltf_scene(input, &report);
  REQUIRE(scene.animations.size() == 1);
  REQUIRE(scene.animations[0].channels.size() == 2);  // rotations only: nothing moves
  const GltfChannel& a = scene.animations[0].channels[0];
  const GltfChannel& b = scene.animations[0].channels[1];
  CHECK(a.interpolation == GltfInterpolation::kLinear);
  CHECK(b.interpolation == GltfInterpolation::kStep);
  // The range's ends, then the keys inside it: frames 1, 5, 12, 20, 24.
  const std::vector<float> times{0.0f, 4.0f / 24, 11.0f / 24, 19.0f / 24, 23.0f / 24};
  REQUIRE(a.times.size() == times.size());
  for (std::size_t i = 0; i < times.size(); ++i) CHECK(a.times[i] == doctest::Approx(times[i]));
  CHECK(b.times == a.times);
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].find("no_such_joint") != std::string::npos);
}

TEST_CASE("weights are normalised so that they sum to 1 as the validator sums them") {
  std::array<int, 4> joints{3, 1, 2, -1};
  std::array<float, 4> weights{0.5f, 0.3f, 0.2000001f, 0.0f};
  normalize_gltf_weights(joints, weights);
  CHECK(std::abs(double(weights[0]) + weights[1] + weights[2] + weights[3] - 1.0) < 1e-7);
  CHECK(joints[3] == 0);
  CHECK(weights[3] == 0.0f);
  std::array<int, 4> none{-1, -1, -1, -1};
  std::array<float, 4> zero{0, 0, 0, 0};
  normalize_gltf_weights(none, zero);
  CHECK(none == std::array<int, 4>{0, 0, 0, 0});
  CHECK(zero[0] == 1.0f);
}

TEST_CASE("area-weighted normals are unit vectors, +Y where no triangle has area") {
  const std::vector<glm::vec3> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  const auto normals = area_weighted_normals(positions, {{0, 1, 2}});
  CHECK(normals[0] == glm::vec3(0, 0, 1));
  CHECK(normals[3] == glm::vec3(0, 1, 0));
}

TEST_CASE("the elephant's export reads back through our importer: vertices, joints, weights") {
  const test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  const Skeleton skeleton = read_skeleton(assets / "elephant.skel");
  const SkinWeights weights = read_skin_weights(assets / "elephant.weights", skeleton);
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(assets / "elephant.off", warnings);
  const Clip clip = read_clip(assets / "elephant.a3d");
  for (const char* name : {"elephant.glb", "elephant.gltf"}) {
    CAPTURE(name);
    const auto file = dir / name;
    GltfExportInput input;
    input.mesh = &mesh;
    input.mesh_name = "elephant";
    input.skeleton = &skeleton;
    input.weights = &weights;
    input.clips = {{"elephant", &clip}};
    const GltfExportReport report = export_gltf(file, input);
    CHECK(report.joints == skeleton.joints.size());
    CHECK(report.animations == 1);

    MeshWarnings read_warnings;
    const ImportedScene scene = read_scene(file, read_warnings);
    REQUIRE(scene.mesh.positions.size() == mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
      REQUIRE(glm::length(scene.mesh.positions[v] - mesh.positions[v]) < 1e-5f);
    CHECK(scene.mesh.triangles == mesh.triangles);
    REQUIRE(scene.skeleton.size() == skeleton.joints.size());
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
      CAPTURE(j);
      CHECK(scene.skeleton.names[j] == skeleton.joints[j].name);
      CHECK(scene.skeleton.parents[j] == skeleton.joints[j].parent);
      CHECK(glm::length(scene.skeleton.positions[j] - skeleton.joints[j].position) < 1e-5);
    }

    // The weights, straight from assimp: per vertex and joint name, within 1/255.
    Assimp::Importer importer;
    const aiScene* ai = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
    REQUIRE(ai != nullptr);
    REQUIRE(ai->mNumMeshes == 1);
    const aiMesh* m = ai->mMeshes[0];
    REQUIRE(m->mNumVertices == mesh.positions.size());
    std::vector<std::map<std::string, float>> read(mesh.positions.size());
    for (unsigned b = 0; b < m->mNumBones; ++b)
      for (unsigned w = 0; w < m->mBones[b]->mNumWeights; ++w) {
        const aiVertexWeight& vw = m->mBones[b]->mWeights[w];
        read[vw.mVertexId][m->mBones[b]->mName.C_Str()] += vw.mWeight;
      }
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const VertexInfluences& ours = weights.vertices[v];
      int count = 0;
      for (const auto& [joint, weight] : read[v])
        if (weight > 0.0f) ++count;
      CHECK(count <= 4);
      for (int k = 0; k < ours.count(); ++k) {
        const std::string& joint_name =
            skeleton.joints[std::size_t(ours.joint[std::size_t(k)])].name;
        const float got = read[v].count(joint_name) ? read[v][joint_name] : 0.0f;
        if (std::abs(got - ours.weight[std::size_t(k)]) > 1.0f / 255) {
          FAIL_CHECK("vertex " << v << " joint " << joint_name << ": " << got << " vs "
                               << ours.weight[std::size_t(k)]);
          break;
        }
      }
    }
  }
}

TEST_CASE("animate3d export: a mesh alone, a rig, a project, and its errors") {
  const test::ScratchDir dir;
  const auto assets = test::source_dir() / "assets";
  auto run = [](std::vector<std::string> args, std::string* err_text = nullptr) {
    std::ostringstream out, err;
    const int code = std::get<int>(run_command_line(args, out, err));
    if (err_text) *err_text = err.str();
    return code;
  };
  const std::string mesh = (assets / "elephant.off").string();
  const std::string skel = (assets / "elephant.skel").string();
  const std::string w = (assets / "elephant.weights").string();
  const std::string anim = (assets / "elephant.a3d").string();
  CHECK(run({"export", mesh, "-o", (dir / "bare.glb").string()}) == kExitOk);
  MeshWarnings warnings;
  CHECK(read_scene(dir / "bare.glb", warnings).skeleton.empty());
  CHECK(run({"export", mesh, "--skel", skel, "--weights", w, "--anim", anim, "--up", "z", "-o",
             (dir / "rigged.gltf").string()}) == kExitOk);
  const auto doc = nlohmann::json::parse(read_file(dir / "rigged.gltf"));
  CHECK(doc.at("animations").at(0).at("name") == "elephant");
  CHECK(doc.at("nodes").at(0).at("name") == "Armature");
  CHECK(doc.at("buffers").at(0).at("uri").get<std::string>().starts_with("data:"));

  const std::string project = (dir / "walk.a3dproj").string();
  REQUIRE(run({"project", "new", mesh, "--skel", skel, "--weights", w, "--anim", anim, "-o",
               project}) == kExitOk);
  CHECK(run({"export", project, "-o", (dir / "walk.glb").string()}) == kExitOk);
  CHECK(read_scene(dir / "walk.glb", warnings).skeleton.size() == 43);

  std::string err;
  CHECK(run({"export", mesh, "-o", (dir / "x.fbx").string()}) == kExitUsage);
  CHECK(run({"export", mesh, "--anim", anim, "-o", (dir / "x.glb").string()}) == kExitUsage);
  CHECK(run({"export", (dir / "missing.off").string(), "-o", (dir / "x.glb").string()}, &err) ==
        kExitBadInput);
  CHECK(err.find("missing.off") != std::string::npos);
  test::write_text(dir / "bad.a3d",
                   "Animate3D2 1 keyframes\nframe_rate 24\nrange 1 10\nextrapolation sideways\n");
  CHECK(run({"export", mesh, "--skel", skel, "--weights", w, "--anim", (dir / "bad.a3d").string(),
             "-o", (dir / "x.glb").string()},
            &err) == kExitBadInput);
  CHECK(err.find("bad.a3d:4") != std::string::npos);
  const std::string unwritable = (dir / "no" / "such" / "dir" / "x.glb").string();
  CHECK(run({"export", mesh, "-o", unwritable}, &err) == kExitCannotWrite);
  CHECK(err.find(unwritable) != std::string::npos);
  CHECK(!std::filesystem::exists(dir / "x.glb"));
}

}  // namespace a3d

// ---------------------------------------------------------------------------------------
// The look's round trip on a character made by hand (tests/look_character.h): import, rig
// (the file's own weights, as Animate3D's .skel and .weights), export, import again.

namespace a3d {
namespace {

// A .glb's JSON chunk and binary chunk.
std::pair<nlohmann::json, std::string> glb_chunks(const std::string& glb) {
  REQUIRE(glb.size() > 20);
  std::uint32_t json_size = 0;
  std::memcpy(&json_size, glb.data() + 12, 4);
  nlohmann::json doc = nlohmann::json::parse(glb.substr(20, json_size));
  return {doc, glb.substr(20 + json_size + 8)};
}

// The float accessor `index` as read from the binary chunk (tightly packed).
std::vector<float> accessor_floats(const nlohmann::json& doc, const std::string& bin, int index) {
  const nlohmann::json& accessor = doc["accessors"][std::size_t(index)];
  const nlohmann::json& view = doc["bufferViews"][accessor["bufferView"].get<std::size_t>()];
  const std::map<std::string, std::size_t> sizes = {
      {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}};
  const std::size_t count =
      accessor["count"].get<std::size_t>() * sizes.at(accessor["type"].get<std::string>());
  REQUIRE(accessor["componentType"] == 5126);
  std::vector<float> values(count);
  std::memcpy(values.data(), bin.data() + view.value("byteOffset", std::size_t(0)), count * 4);
  return values;
}

void check_same_look(const ImportedScene& a, const ImportedScene& b) {
  CHECK(a.mesh.positions.size() == b.mesh.positions.size());
  CHECK(a.mesh.triangles == b.mesh.triangles);
  CHECK(a.mesh.colors == b.mesh.colors);
  CHECK(a.look.color_alpha == b.look.color_alpha);
  CHECK(a.look.uvs == b.look.uvs);
  REQUIRE(a.look.tangents.size() == b.look.tangents.size());
  for (std::size_t v = 0; v < a.look.tangents.size(); ++v)
    CHECK(glm::length(a.look.tangents[v] - b.look.tangents[v]) < 1e-6f);
  REQUIRE(a.look.normals.size() == b.look.normals.size());
  for (std::size_t v = 0; v < a.look.normals.size(); ++v)
    CHECK(glm::length(a.look.normals[v] - b.look.normals[v]) < 1e-6f);
  test::check_same_source_meshes(a.look, b.look);
  test::check_same_materials(a.look, b.look);
  for (std::size_t m = 0; m < a.look.materials.size(); ++m)
    CHECK(a.look.materials[m].emissive_texture.uv_set ==
          b.look.materials[m].emissive_texture.uv_set);
  test::check_same_textures(a.look, b.look);
}

}  // namespace

TEST_CASE("a textured, vertex-coloured, two-mesh character keeps its look through export") {
  test::ScratchDir dir;
  test::write_look_character(dir.path());
  const test::LookCharacter character = test::look_character();
  MeshWarnings warnings;
  const ImportedScene source = read_scene(dir / "character.gltf", warnings);
  CHECK_MESSAGE(warnings.empty(), warnings.front());

  // What the import holds is what the file says (V up, as MeshLook keeps it).
  REQUIRE(source.look.meshes.size() == 2);
  CHECK(source.look.meshes[0].name == "Body");
  CHECK(source.look.meshes[0].node_name == "Character_Body");
  CHECK(source.look.meshes[1].name == "Hat");
  CHECK(source.look.meshes[1].node_name == "Character_Hat");
  CHECK(source.look.meshes[0].uv_sets == 2);
  CHECK(source.look.meshes[1].uv_sets == 1);
  const test::LookCharacterMesh& body = character.meshes[0];
  REQUIRE(source.look.uvs.size() == 2);
  REQUIRE(source.look.tangents.size() == source.mesh.positions.size());
  for (std::size_t v = 0; v < body.positions.size(); ++v) {
    CHECK(glm::length(source.look.tangents[v] - body.tangents[v]) < 1e-6f);
    CHECK(source.look.uvs[0][v] == glm::vec2(body.uvs[0][v].x, 1.0f - body.uvs[0][v].y));
    CHECK(source.mesh.colors[v] == glm::vec3(body.colors[v]));
  }
  REQUIRE(source.look.color_alpha.size() == source.mesh.positions.size());
  CHECK(source.look.color_alpha.back() == 0.5f);  // the hat's
  CHECK(source.look.tangents.back().w == -1.0f);  // the hat's bitangents lie the other way
  REQUIRE(source.look.textures.size() == 1);
  CHECK(source.look.textures[0].bytes == character.png);
  REQUIRE(source.look.materials.size() == 2);
  CHECK(source.look.materials[1].name == "Felt");
  CHECK(source.look.materials[1].alpha_mode == MeshAlphaMode::kMask);
  CHECK(source.look.materials[0].emissive_texture.uv_set == 1);

  // The .glb, its image in a buffer view, reads the same.
  const ImportedScene binary = read_scene(dir / "character.glb", warnings);
  check_same_look(source, binary);

  const Skeleton skeleton = read_skeleton(dir / "character.skel");
  const SkinWeights weights = read_skin_weights(dir / "character.weights", skeleton);
  GltfExportInput input;
  input.mesh = &source.mesh;
  input.mesh_name = "character";
  input.look = &source.look;
  input.skeleton = &skeleton;
  input.weights = &weights;
  for (const char* name : {"out.glb", "out.gltf"}) {
    CAPTURE(name);
    const GltfExportReport report = export_gltf(dir / name, input);
    CHECK(report.warnings.empty());
    MeshWarnings again_warnings;
    const ImportedScene again = read_scene(dir / name, again_warnings);
    CHECK(again_warnings.empty());
    check_same_look(source, again);
    CHECK(again.skeleton.names == source.skeleton.names);
  }

  // The .glb holds the file's own numbers: TEXCOORD_0 as the source wrote it, exactly, and
  // the PNG's bytes in a buffer view.
  const auto [doc, bin] = glb_chunks(read_file(dir / "out.glb"));
  REQUIRE(doc["meshes"].size() == 2);
  CHECK(doc["meshes"][0]["name"] == "Body");
  CHECK(doc["meshes"][1]["name"] == "Hat");
  std::vector<std::string> skinned;
  for (const auto& node : doc["nodes"])
    if (node.contains("skin")) skinned.push_back(node["name"]);
  CHECK(skinned == std::vector<std::string>{"Character_Body", "Character_Hat"});
  const auto& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
  CHECK(attributes.contains("TEXCOORD_1"));
  CHECK(!doc["meshes"][1]["primitives"][0]["attributes"].contains("TEXCOORD_1"));
  const std::vector<float> uv0 = accessor_floats(doc, bin, attributes["TEXCOORD_0"].get<int>());
  std::vector<float> written;
  for (const glm::vec2& uv : body.uvs[0]) written.insert(written.end(), {uv.x, uv.y});
  CHECK(uv0 == written);
  const std::vector<float> colors = accessor_floats(doc, bin, attributes["COLOR_0"].get<int>());
  CHECK(colors.size() == body.colors.size() * 4);
  REQUIRE(doc["images"].size() == 1);
  const auto& view = doc["bufferViews"][doc["images"][0]["bufferView"].get<std::size_t>()];
  CHECK(bin.substr(view["byteOffset"].get<std::size_t>(), view["byteLength"].get<std::size_t>()) ==
        character.png);
  CHECK(doc["images"][0]["mimeType"] == "image/png");

  // The .gltf's image lies beside it under its own name.
  const nlohmann::json text = nlohmann::json::parse(read_file(dir / "out.gltf"));
  REQUIRE(text["images"].size() == 1);
  CHECK(text["images"][0]["uri"] == "character_skin.png");
  CHECK(read_file(dir / "character_skin.png") == character.png);
}

TEST_CASE("animate3d export and a project's export keep the character's look") {
  test::ScratchDir dir;
  test::write_look_character(dir.path());
  auto run = [](std::vector<std::string> args) {
    std::ostringstream out, err;
    const int code = std::get<int>(run_command_line(args, out, err));
    CHECK_MESSAGE(code == kExitOk, err.str());
    return err.str();
  };
  const std::string glb = (dir / "character.glb").string();
  const std::string skel = (dir / "character.skel").string();
  const std::string weights = (dir / "character.weights").string();
  MeshWarnings warnings;
  const ImportedScene source = read_scene(glb, warnings);
  run({"export", glb, "--skel", skel, "--weights", weights, "-o", (dir / "cli.glb").string()});
  check_same_look(source, read_scene(dir / "cli.glb", warnings));
  // The package's copy of the .glb holds its image; the project's export gives it back.
  const std::string project = (dir / "character.a3dproj").string();
  run({"project", "new", glb, "--skel", skel, "--weights", weights, "-o", project});
  run({"export", project, "-o", (dir / "project.glb").string()});
  const ImportedScene exported = read_scene(dir / "project.glb", warnings);
  check_same_look(source, exported);
  CHECK(exported.skeleton.names == source.skeleton.names);
}

TEST_CASE("a COLLADA duck's TGA map is written as a PNG of the same pixels") {
  test::ScratchDir dir;
  MeshWarnings warnings;
  const ImportedScene duck = read_scene(test::assimp_model("Collada/duck.dae"), warnings);
  REQUIRE(duck.look.textures.size() == 1);
  GltfExportInput input;
  input.mesh = &duck.mesh;
  input.look = &duck.look;
  const GltfExportReport report = export_gltf(dir / "duck.gltf", input);
  CHECK(report.warnings.empty());
  const nlohmann::json doc = nlohmann::json::parse(read_file(dir / "duck.gltf"));
  REQUIRE(doc["images"].size() == 1);
  CHECK(doc["images"][0]["uri"] == "duckCM.png");
  CHECK(doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] == 0);
  const std::string png = read_file(dir / "duckCM.png");
  const std::string& tga = duck.look.textures[0].bytes;
  const auto written = decode_image(reinterpret_cast<const std::uint8_t*>(png.data()), png.size());
  const auto source = decode_image(reinterpret_cast<const std::uint8_t*>(tga.data()), tga.size());
  REQUIRE(written);
  REQUIRE(source);
  CHECK(written->width == source->width);
  CHECK(written->rgba == source->rgba);
  const ImportedScene again = read_scene(dir / "duck.gltf", warnings);
  // V turned twice (written as 1 - v, read back as 1 - that) is v within a float rounding.
  REQUIRE(again.look.uvs.size() == 1);
  float off = 0.0f;
  for (std::size_t v = 0; v < duck.look.uvs[0].size(); ++v)
    off = std::max(off, glm::length(again.look.uvs[0][v] - duck.look.uvs[0][v]));
  CHECK(off <= 1.2e-7f);
  REQUIRE(again.look.textures.size() == 1);
  CHECK(again.look.textures[0].mime_type == "image/png");
}

TEST_CASE(".gltf images get their own names, or made-up ones where names clash") {
  GltfScene scene;
  MeshTexture png{"skin.png", "image/png", "\x89PNG"};
  MeshTexture jpeg{"", "image/jpeg", "\xff\xd8\xff"};
  MeshTexture clash{"SKIN.png", "image/png", "\x89PNG"};
  MeshTexture path{"textures\\face map", "image/png", "\x89PNG"};
  scene.images = {png, jpeg, clash, path};
  CHECK(gltf_image_file_names(scene, "out/hero.gltf") ==
        std::vector<std::string>{"skin.png", "hero_image1.jpg", "hero_image2.png", "face map.png"});
}

TEST_CASE("--up z turns the look's normals and tangents with the mesh, UVs flipped to V down") {
  test::ScratchDir dir;
  test::write_look_character(dir.path());
  MeshWarnings warnings;
  const ImportedScene source = read_scene(dir / "character.glb", warnings);
  GltfExportInput input;
  input.mesh = &source.mesh;
  input.look = &source.look;
  input.z_up = true;
  const GltfScene scene = build_gltf_scene(input);
  REQUIRE(scene.normals.size() == source.look.normals.size());
  REQUIRE(scene.tangents.size() == source.look.tangents.size());
  for (std::size_t v = 0; v < scene.normals.size(); ++v) {
    const glm::vec3 n = source.look.normals[v];
    const glm::vec4 t = source.look.tangents[v];
    CHECK(scene.normals[v] == glm::vec3(n.x, n.z, -n.y));
    CHECK(scene.tangents[v] == glm::vec4(t.x, t.z, -t.y, t.w));
    CHECK(scene.uvs[0][v] == glm::vec2(source.look.uvs[0][v].x, 1.0f - source.look.uvs[0][v].y));
  }
  CHECK(scene.parts.size() == 2);
}

TEST_CASE("a look made for another surface is left out with a warning, not written wrong") {
  RawMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  MeshLook look;
  look.uvs = {{{0, 0}, {1, 0}}};  // two, for three vertices
  GltfExportInput input;
  input.mesh = &mesh;
  input.look = &look;
  GltfExportReport report;
  const GltfScene scene = build_gltf_scene(input, &report);
  CHECK(scene.uvs.empty());
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0].find("another surface") != std::string::npos);
}

TEST_CASE("real textured assets round-trip: BoxTextured.gltf and DirectX test.x") {
  test::ScratchDir dir;
  for (const char* model : {"glTF2/BoxTextured-glTF/BoxTextured.gltf", "X/test.x"}) {
    CAPTURE(model);
    MeshWarnings warnings;
    const ImportedScene source = read_scene(test::assimp_model(model), warnings);
    REQUIRE(source.look.textures.size() == 1);
    GltfExportInput input;
    input.mesh = &source.mesh;
    input.look = &source.look;
    for (const char* name : {"out.glb", "out.gltf"}) {
      CAPTURE(name);
      export_gltf(dir / name, input);
      const ImportedScene again = read_scene(dir / name, warnings);
      CHECK(again.look.uvs == source.look.uvs);
      CHECK(again.look.meshes.size() == source.look.meshes.size());
      REQUIRE(again.look.textures.size() == 1);
      CHECK(again.look.textures[0].bytes == source.look.textures[0].bytes);
      CHECK(again.look.materials[0].base_color == source.look.materials[0].base_color);
    }
  }
}

}  // namespace a3d
