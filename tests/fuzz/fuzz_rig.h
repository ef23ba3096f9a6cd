// What `animate3d rig` does with a mesh a reader accepted, on a small grid so that a fuzz run
// stays fast: the clean-up, the parts and their roles, the body's solid and the skeleton
// (RigJob without its weights). A damaged file reaches all of it once its reader lets it
// through, so every reader's target runs it on what it read.
#pragma once

#include "engine/raw_mesh.h"
#include "skeleton/rig.h"
#include "tests/fuzz/fuzz_check.h"

namespace a3d::fuzz {

// The skeleton's grid: kResolutionRange's least, the coarsest the command line takes.
constexpr int kFuzzRigResolution = kResolutionRange.min;

// The parts' roles and the skeleton must describe the mesh they came from.
inline void check_rig_result(const RigResult& result) {
  const BodySolid& body = result.body;
  const std::size_t parts = body.parts.parts.size();
  if (body.roles.roles.size() != parts || body.roles.reasons.size() != parts ||
      body.shapes.size() != parts)
    inconsistent("part roles or shapes that are not one per part");
  if (body.clean.triangle_of.size() != body.clean.mesh.triangles.size())
    inconsistent("a clean mesh whose triangles do not say which file triangle they are");
  const std::vector<Joint>& joints = result.skeleton.joints;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].parent < -1 || joints[j].parent >= int(j))
      inconsistent("a skeleton joint whose parent does not come before it");
    const glm::dvec3& p = joints[j].position;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      inconsistent("a skeleton joint whose position is not finite");
  }
}

// Runs the rig's stages on `mesh`; a mesh RigJob::Validate refuses (no faces: `rig` reports
// that reason and stops) or one that holds nothing to rig (RigError) is an answer, anything else
// thrown is a finding (libFuzzer reports the uncaught exception).
inline void rig_on_small_grid(const RawMesh& mesh) {
  RigJob job;
  job.mesh = &mesh;
  job.params.resolution = kFuzzRigResolution;
  job.params.skin_weights = false;
  job.params.threads = 1;
  if (!job.Validate().empty()) return;
  try {
    check_rig_result(job.Run());
  } catch (const RigError&) {
  }
}

}  // namespace a3d::fuzz
