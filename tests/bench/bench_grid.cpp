// How fine the default grid must be: the skeleton's quality and speed against the number of
// voxels the automatic grid lays across the body's typical limb radius (RigParams::
// voxels_per_radius), on every test mesh. Prints Markdown for docs/benchmarks.md.
//
//   bench_grid [meshes dir]
//
// Quality is measured against the same pipeline on a fine grid (192 voxels along the longest
// side), which the coarser grids should reproduce: CD-J2J (joint-to-joint chamfer distance, %
// of the diagonal), and how many of the fine grid's end joints (limb tips) have one of ours
// within 5 % of the diagonal (recall) and how many of ours are near one of its (precision).
// Times are the skeleton stages (weights off), median of 3 runs; the weights are timed once.
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_metrics.h"
#include "tests/bench/bench_support.h"

#include <cstdio>
#include <string>
#include <vector>

namespace a3d {
namespace {

constexpr int kReferenceResolution = 192;
constexpr double kTipRadius = 0.05;
constexpr int kRuns = 3;
const std::vector<double> kStudied = {5, 6, 7, 8, 9, 10};

double share_near(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to,
                  double radius) {
  if (from.empty()) return 1.0;
  return limb_tip_recall(from, to, radius);
}

int run(const std::filesystem::path& dir) {
  std::printf(
      "Reference: resolution %d. K: voxels per radius (the default is %.0f); res: the "
      "resolution it gives (at most %d, at least %d); tips: recall / precision of the "
      "reference's end joints within %.0f %% of the diagonal.\n\n",
      kReferenceResolution, kVoxelsPerRadius, kMaxResolution, kMinResolution, 100.0 * kTipRadius);
  std::printf(
      "| mesh | K | res | solid voxels | joints | ends | CD-J2J | tips | skeleton ms | "
      "weights ms |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& file : bench::mesh_files(dir)) {
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(file, warnings);
    const double diagonal = compute_bounding_box(mesh.positions).diagonal();
    RigParams reference_params;
    reference_params.resolution = kReferenceResolution;
    reference_params.skin_weights = false;
    const RigResult reference = RigJob{&mesh, reference_params}.Run();
    const auto reference_joints = joint_positions(reference.skeleton);
    const auto reference_ends = end_joint_positions(reference.skeleton);
    std::printf("| %s | ref | %d | %zu | %zu | %zu | | | %.1f | |\n",
                file.filename().string().c_str(), kReferenceResolution,
                reference.body.solid.inside_count, reference.skeleton.joints.size(),
                reference_ends.size(), reference.total_ms);
    for (double k : kStudied) {
      RigParams params;
      params.voxels_per_radius = k;
      params.skin_weights = false;
      std::vector<double> times;
      RigResult result;
      for (int r = 0; r < kRuns; ++r) {
        result = RigJob{&mesh, params}.Run();
        times.push_back(result.total_ms);
      }
      params.skin_weights = true;
      const RigResult weighted = RigJob{&mesh, params}.Run();
      const auto ends = end_joint_positions(result.skeleton);
      std::printf("| | %.0f | %d | %zu | %zu | %zu | %.2f %% | %.0f / %.0f %% | %.1f | %.1f |\n", k,
                  result.body.resolution, result.body.solid.inside_count,
                  result.skeleton.joints.size(), ends.size(),
                  100.0 * chamfer_joint_distance(joint_positions(result.skeleton), reference_joints,
                                                 diagonal),
                  100.0 * share_near(reference_ends, ends, kTipRadius * diagonal),
                  100.0 * share_near(ends, reference_ends, kTipRadius * diagonal),
                  bench::median(times), weighted.stage_ms[int(RigStage::kWeights)]);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  return a3d::run(a3d::bench::meshes_dir(argc > 1 ? argv[1] : ""));
}
