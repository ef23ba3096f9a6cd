#include "tests/artist_models.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace a3d::test {
namespace {

// The Wuson of Testwuson.X carries the artist's 38 bones; Wuson.ms3d (no bones) and
// WusonSMD.smd (one bone, `root`, at the origin) are the same surface in other axes.
// assimp reads DirectX files into right-handed axes by negating z, so the MilkShape copy is
// (x, y, -z) of the DirectX one and the SMD, Z up, is (x, z, y).
const glm::dmat3 kNegateZ{1, 0, 0, 0, 1, 0, 0, 0, -1};
const glm::dmat3 kSwapYZ{1, 0, 0, 0, 0, 1, 0, 1, 0};

// Tips and major joints, chosen from each file's bone names:
// - tips: per limb (hand, foot, head, tail) the last joint of its chain, the one farthest
//   from the root: the end of the finger chain for a hand, the toe for a foot, the highest
//   head joint;
// - major: the joints an animator poses the body with; left out are fingers and thumbs,
//   toes, the face (lips, jaw, mouth, eyes, eyelids, brows, cheeks, ears), hair, zero-length
//   helpers sitting on their parent, and bone tails (`_end`).

// Mapped reference surface against the model's, vertex to nearest vertex both ways, as a
// fraction of the diagonal; small means the same surface.
double surface_mismatch(const RawMesh& model, const RawMesh& reference, const glm::dmat3& map,
                        double diagonal) {
  auto one_way = [](const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
    double worst = 0.0;
    for (std::size_t i = 0; i < from.size(); i += 7) {  // every 7th vertex: thousands suffice
      double nearest = INFINITY;
      for (const glm::dvec3& q : to) nearest = std::min(nearest, glm::distance(from[i], q));
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  std::vector<glm::dvec3> a, b;
  for (const glm::vec3& p : model.positions) a.push_back(glm::dvec3(p));
  for (const glm::vec3& p : reference.positions) b.push_back(map * glm::dvec3(p));
  return std::max(one_way(a, b), one_way(b, a)) / diagonal;
}

}  // namespace

std::vector<ModelCase> model_cases() {
  const std::vector<std::string> wuson_major = {
      "Root",          "Spine_Back01",  "Spine_Back02",  "Spine_Back03",  "Pelvis",
      "Tail01",        "Tail02",        "Tail03",        "Tail04",        "Tail05",
      "Tail06",        "HindLeg_L_01",  "HindLeg_L_02",  "HindLeg_L_03",  "HindLeg_L_04",
      "HindLeg_R_01",  "HindLeg_R_02",  "HindLeg_R_03",  "HindLeg_R_04",  "Spine_Front01",
      "Spine_Front02", "Spine_Front03", "Spine_Front04", "Spine_Front05", "Neck",
      "ForeLeg_L_01",  "ForeLeg_L_02",  "ForeLeg_L_03",  "ForeLeg_L_04",  "ForeLeg_L_05",
      "ForeLeg_R_01",  "ForeLeg_R_02",  "ForeLeg_R_03",  "ForeLeg_R_04",  "ForeLeg_R_05"};
  // Four feet, the tail, and the snout (Mouth, the head's joint farthest forward); the ears
  // are face bones.
  const std::vector<std::string> wuson_tips = {"ForeLeg_L_05", "ForeLeg_R_05", "HindLeg_L_04",
                                               "HindLeg_R_04", "Tail06",       "Mouth"};
  return {
      {"X/BCN_Epileptic.X",
       Reference{},
       // Hands: the end of the finger chains; feet: the toes; head: the brow, its highest
       // joint (the head has no crown joint). The B_PTail chain is a ponytail, not a tail.
       {"B_Finger3_Left", "B_Finger3_Right", "B_Toe_Left", "B_Toe_Right", "B_EyeBrow_Left"},
       // 21 of 54: B_Root_Pelvis_T, B_Root_Neck_T and B_Root_Neck_H sit on their parents.
       {"B_Root_Pelvis_L", "B_LowerPelvis",    "B_Hip_Left",
        "B_Knee_Left",     "B_Ankle_Left",     "B_Hip_Right",
        "B_Knee_Right",    "B_Ankle_Right",    "B_Spine1",
        "B_Spine2",        "B_Spine3",         "B_Spine4",
        "B_Clavicle_Left", "B_UpperArm_Left",  "B_ForeArm_Left",
        "B_Hand_Left",     "B_Clavicle_Right", "B_UpperArm_Right",
        "B_ForeArm_Right", "B_Hand_Right",     "B_Neck"},
       "a man, 54 bones with fingers, face and ponytail"},
      {"FBX/animation_with_skeleton.fbx",
       Reference{},
       // A bar bent by two chains of seven bones: its ends are the first bone and the second
       // chain's tail.
       {"Bone", "Bone.013_end"},
       {"Bone", "Bone.001", "Bone.002", "Bone.003", "Bone.004", "Bone.005", "Bone.006", "Bone.007",
        "Bone.008", "Bone.009", "Bone.010", "Bone.011", "Bone.012", "Bone.013"},
       "a bar on 14 bones (Blender), no character"},
      {"Collada/human.zae", std::nullopt, {}, {}, "MakeHuman base mesh and eyes, no bones"},
      {"SMD/WusonSMD.smd", Reference{"X/Testwuson.X", kSwapYZ}, wuson_tips, wuson_major,
       "its own one bone stands at the origin; the artist's 38 from Testwuson.X"},
      {"MS3D/Wuson.ms3d", Reference{"X/Testwuson.X", kNegateZ}, wuson_tips, wuson_major,
       "no bones of its own; the artist's 38 from Testwuson.X"},
      {"FBX/spider.fbx", std::nullopt, {}, {}, "one node per body part, no bones"},
  };
}

std::optional<Artist> load_artist(const std::filesystem::path& models, const ModelCase& c,
                                  const ImportedScene& scene) {
  if (!c.reference) return std::nullopt;
  Artist found;
  if (c.reference->file == nullptr) {
    found.skeleton = scene.skeleton;
    found.source = c.model;
    return found;
  }
  MeshWarnings ignored;
  const ImportedScene other = read_scene(models / c.reference->file, ignored);
  const double diagonal = compute_bounding_box(scene.mesh.positions).diagonal();
  const double mismatch = surface_mismatch(scene.mesh, other.mesh, c.reference->to_model, diagonal);
  if (mismatch > 1e-4) {
    char amount[32];
    std::snprintf(amount, sizeof amount, "%.3g%%", 100.0 * mismatch);
    throw std::runtime_error(std::string(c.model) + ": " + c.reference->file +
                             " mapped is not the same surface (off by " + amount +
                             " of the diagonal)");
  }
  found.skeleton = other.skeleton;
  for (glm::dvec3& p : found.skeleton.positions) p = c.reference->to_model * p;
  found.source = c.reference->file;
  return found;
}

std::vector<glm::dvec3> positions_named(const Artist& artist, const std::vector<std::string>& names,
                                        const std::string& model) {
  std::vector<glm::dvec3> positions;
  for (const std::string& name : names) {
    const auto& all = artist.skeleton.names;
    const auto found = std::find(all.begin(), all.end(), name);
    if (found == all.end())
      throw std::runtime_error(model + ": the artist skeleton has no joint '" + name + "'");
    positions.push_back(artist.skeleton.positions[std::size_t(found - all.begin())]);
  }
  return positions;
}

}  // namespace a3d::test
