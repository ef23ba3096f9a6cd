// Writes a clip that moves a skeleton's joints, for the export tests and the benchmark: every
// joint with children turns a little (about an axis of its own, up to 25 degrees) with the
// three interpolation kinds taken in turn (constant, linear, smooth), the root also moves and
// one joint scales uniformly, so every kind of glTF channel is exercised.
//
//   make_test_clip SKEL OUT.a3d [--frames N] [--kind linear|constant|smooth|mixed]
#include "animation/clip_io.h"
#include "skeleton/skeleton_io.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: make_test_clip SKEL OUT.a3d [--frames N] [--kind "
                 "linear|constant|smooth|mixed]\n");
    return 1;
  }
  int frames = 48;
  std::string kind = "mixed";
  for (int i = 3; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--frames") == 0) frames = std::stoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--kind") == 0) kind = argv[i + 1];
  }
  try {
    using namespace a3d;
    const Skeleton skeleton = read_skeleton(argv[1]);
    const auto children = skeleton.child_counts();
    Clip clip;
    clip.frame_rate = 24.0;
    clip.first_frame = 1;
    clip.last_frame = frames;
    const int keys[] = {1, 1 + frames / 3, 1 + 2 * frames / 3, frames};
    int animated = 0;
    double extent = 0.0;
    for (const Joint& joint : skeleton.joints)
      extent = std::max(extent, glm::length(joint.position - skeleton.joints[0].position));
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
      if (children[j] == 0) continue;
      const Interpolation modes[] = {Interpolation::kConstant, Interpolation::kLinear,
                                     Interpolation::kSmooth};
      Interpolation mode = modes[animated % 3];
      if (kind == "linear") mode = Interpolation::kLinear;
      if (kind == "constant") mode = Interpolation::kConstant;
      if (kind == "smooth") mode = Interpolation::kSmooth;
      const glm::dvec3 axis = glm::normalize(
          glm::dvec3(std::sin(1.7 * double(j) + 0.3), std::cos(2.3 * double(j)), 0.5));
      Track track{skeleton.joints[j].name, {}};
      for (int k = 0; k < 4; ++k) {
        if (keys[k] > frames || (k > 0 && keys[k] <= keys[k - 1])) continue;
        Key key;
        key.frame = keys[k];
        key.interpolation = mode;
        const double angle = glm::radians(25.0) * std::sin(1.9 * k + 0.7 * double(j));
        key.value.rotation = glm::angleAxis(angle, axis);
        if (j == 0)
          key.value.translation =
              0.05 * extent * glm::dvec3(std::sin(double(k)), std::cos(double(k)) - 1.0, 0.0);
        if (animated == 1) key.value.scale = glm::dvec3(1.0 + 0.1 * std::sin(double(k)));
        track.keys.push_back(key);
      }
      clip.tracks.push_back(track);
      ++animated;
    }
    write_clip(argv[2], clip, ClipFileKind::kKeyFrames);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "make_test_clip: %s\n", error.what());
    return 2;
  }
  return 0;
}
