// .weights files (parse_skin_weights) against the bundled sample's skeleton
// (assets/elephant.skel, which the seeds name). What the reader accepts must pass
// check_skin_weights, as a project load then requires.
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"
#include "tests/fuzz/fuzz_check.h"

namespace {
const a3d::Skeleton& sample_skeleton() {
  static const a3d::Skeleton skeleton = a3d::read_skeleton(A3D_FUZZ_SKELETON);
  return skeleton;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  sample_skeleton();  // a missing asset fails here, not as a finding
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const a3d::Skeleton& skeleton = sample_skeleton();
  try {
    const a3d::SkinWeights weights = a3d::parse_skin_weights(
        std::string(a3d::fuzz::text_of(data, size)), "fuzz.weights", skeleton);
    if (!a3d::check_skin_weights(weights, skeleton, weights.vertices.size()).empty())
      a3d::fuzz::inconsistent("weights that check_skin_weights refuses");
  } catch (const a3d::TextFileError&) {
  }
  return 0;
}
