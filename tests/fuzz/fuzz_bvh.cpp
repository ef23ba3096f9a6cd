// BVH motion capture as File > Import Motion reads it: parse_bvh, then the poses of the first
// and last frames. A motion parse_bvh accepts must be consistent (BvhMotion::validate).
#include "animation/bvh.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const a3d::BvhMotion motion = a3d::parse_bvh(a3d::fuzz::text_of(data, size), "fuzz.bvh");
    if (!motion.validate().empty()) a3d::fuzz::inconsistent("a motion that does not validate");
    if (motion.frame_count > 0) {
      a3d::bvh_joint_positions(motion, 0);
      a3d::bvh_joint_positions(motion, motion.frame_count - 1);
    }
  } catch (const a3d::BvhError&) {
  }
  return 0;
}
