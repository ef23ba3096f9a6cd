// .skel files (parse_skeleton). What it accepts must be a forest with parents before
// children and cut bones between joints that exist, with rest frames and labels (version 2)
// for every joint or none.
#include "skeleton/skeleton_io.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    std::optional<a3d::JointLabels> labels;
    const a3d::Skeleton skeleton =
        a3d::parse_skeleton(std::string(a3d::fuzz::text_of(data, size)), "fuzz.skel", &labels);
    const int joints = int(skeleton.joints.size());
    if (!skeleton.rest_rotations.empty() && int(skeleton.rest_rotations.size()) != joints)
      a3d::fuzz::inconsistent("rest rotations for another number of joints");
    if (labels && (int(labels->labels.size()) != joints || int(labels->extra_of.size()) != joints))
      a3d::fuzz::inconsistent("labels for another number of joints");
    for (int j = 0; j < joints; ++j)
      if (skeleton.joints[std::size_t(j)].parent < -1 ||
          skeleton.joints[std::size_t(j)].parent >= j)
        a3d::fuzz::inconsistent("a joint whose parent does not come before it");
    for (const auto& [a, b] : skeleton.cut_bones)
      if (a < 0 || a >= joints || b < 0 || b >= joints)
        a3d::fuzz::inconsistent("a cut bone between joints that do not exist");
  } catch (const a3d::TextFileError&) {
  }
  return 0;
}
