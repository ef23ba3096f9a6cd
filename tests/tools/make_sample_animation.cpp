// Makes the bundled sample's rig and animation from assets/elephant.off with the engine
// itself: the skeleton and weights at the pipeline's defaults, and a two-second loop in which
// the trunk swings and curls (each joint a little later than the one before, as a trunk
// follows through) and the body rises and settles with the steps of an idle sway.
//
//   make_sample_animation ASSETS_DIR     writes elephant.skel, elephant.weights, elephant.a3d
//
// tests/animation check that the shipped files are exactly what this makes.
#include "animation/clip_io.h"
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace a3d {
namespace {

// The tip and up to `count` joints above it, not the root, top first.
std::vector<int> chain_to(const Skeleton& skeleton, int tip, int count) {
  std::vector<int> chain{tip};
  for (int j = skeleton.joints[std::size_t(tip)].parent; j > 0 && int(chain.size()) <= count;
       j = skeleton.joints[std::size_t(j)].parent)
    chain.insert(chain.begin(), j);
  return chain;
}

Clip sample_clip(const Skeleton& skeleton) {
  // The trunk: the tip highest up (the model holds it raised).
  const auto children = skeleton.child_counts();
  int trunk_tip = -1;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
    if (children[j] == 0 &&
        (trunk_tip < 0 ||
         skeleton.joints[j].position.y > skeleton.joints[std::size_t(trunk_tip)].position.y))
      trunk_tip = int(j);
  // The trunk and the head it hangs from.
  const std::vector<int> trunk = chain_to(skeleton, trunk_tip, 5);

  Clip clip;
  clip.frame_rate = 24.0;
  clip.first_frame = 1;
  clip.last_frame = 48;
  clip.extrapolation = Extrapolation::kCycle;
  constexpr double kPi = 3.14159265358979323846;
  for (std::size_t i = 0; i + 1 < trunk.size(); ++i) {  // the tip moves nothing
    Track track{skeleton.joints[std::size_t(trunk[i])].name, {}};
    for (int f = 1; f <= 48; f += 6) {
      const double phase = 2.0 * kPi * (f - 1) / 48.0 - 0.7 * double(i);
      JointTransform t;
      // Small at the head, wider towards the tip.
      const double reach = 3.0 + 3.0 * double(i);
      t.rotation = rotation_from_euler_degrees(
          {reach * std::sin(phase), 0.0, 0.6 * reach * std::cos(phase)});
      track.keys.push_back({f, t, Interpolation::kSmooth});
    }
    clip.tracks.push_back(track);
  }
  Track body{skeleton.joints[0].name, {}};
  for (int f = 1; f <= 48; f += 12) {
    JointTransform t;
    t.translation.y = (f == 1 || f == 25) ? 0.0 : 0.012;
    t.rotation = rotation_from_euler_degrees({0.0, 0.0, f == 13 ? 2.0 : f == 37 ? -2.0 : 0.0});
    body.keys.push_back({f, t, Interpolation::kSmooth});
  }
  clip.tracks.push_back(body);
  return clip;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_sample_animation ASSETS_DIR\n");
    return 1;
  }
  try {
    const std::filesystem::path dir = argv[1];
    a3d::MeshWarnings warnings;
    const a3d::RawMesh mesh = a3d::read_raw_mesh(dir / "elephant.off", warnings);
    const a3d::RigResult rig = a3d::RigJob{&mesh, a3d::RigParams{}}.Run();
    a3d::write_skeleton(dir / "elephant.skel", rig.skeleton);
    a3d::write_skin_weights(dir / "elephant.weights", rig.weights, rig.skeleton);
    a3d::write_clip(dir / "elephant.a3d", a3d::sample_clip(rig.skeleton),
                    a3d::ClipFileKind::kKeyFrames);
    std::printf("wrote elephant.skel, elephant.weights and elephant.a3d in %s\n", dir.c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "make_sample_animation: %s\n", error.what());
    return 1;
  }
}
