// Descriptor summaries (decode_descriptor_summary), whole or first tiers, as a library store
// holds them. Each input
// is read twice: as it is, and with its last four bytes made its checksum, so that the
// fuzzer reaches the checks behind the checksum. What is accepted must encode to the same
// bytes, and bound a query's similarity by a finite number no larger than 1 and the margin.
#include "skeleton/descriptor_bound.h"
#include "tests/fuzz/fuzz_check.h"

#include <vector>

namespace {

const a3d::DescriptorBound& query() {
  static const a3d::DescriptorBound bound = [] {
    a3d::RawMesh tetrahedron;
    tetrahedron.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
    tetrahedron.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    return a3d::DescriptorBound(a3d::compute_shape_descriptor(tetrahedron));
  }();
  return bound;
}

void read(const std::vector<std::uint8_t>& bytes) {
  try {
    const a3d::DescriptorSummary summary = a3d::decode_descriptor_summary(bytes);
    if (a3d::encode_descriptor_summary(summary) != bytes)
      a3d::fuzz::inconsistent("a summary that encodes to other bytes");
    // A first tier (levels 1 to 3) bounds through the levels it keeps.
    for (int through = 1; through <= int(summary.coarse.size()); ++through) {
      const double bound = query().upper_bound(summary, through);
      if (!std::isfinite(bound) || bound < 0.0 || bound > 1.0 + 2 * a3d::kBoundRoundingMargin)
        a3d::fuzz::inconsistent("a bound outside [0, 1]");
    }
  } catch (const a3d::DescriptorSummaryError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  read(bytes);
  if (size >= 4) {
    const std::uint32_t sum = a3d::descriptor_summary_checksum(bytes.data(), size - 4);
    for (int i = 0; i < 4; ++i) bytes[size - 4 + std::size_t(i)] = std::uint8_t(sum >> (8 * i));
    read(bytes);
  }
  return 0;
}
