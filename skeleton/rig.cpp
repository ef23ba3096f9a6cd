#include "skeleton/rig.h"

#include "engine/mesh_repair.h"
#include "engine/mesh_report.h"
#include "skeleton/shape_frame.h"

#include <chrono>
#include <cmath>
#include <iterator>

namespace a3d {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The number of handles of a closed manifold surface, summed over its components; -1 when
// the surface is open or non-manifold and the genus says nothing.
int surface_genus(const MeshReport& report) {
  if (report.boundary_loops > 0 || report.non_manifold_edges > 0 ||
      report.non_manifold_vertices > 0)
    return -1;
  const long twice_genus = 2 * long(report.components) - report.euler_characteristic;
  return twice_genus >= 0 && twice_genus % 2 == 0 ? int(twice_genus / 2) : -1;
}

// Holes are capped on a copy first: parity along rays through a hole is meaningless. The
// report is of the surface voxelized, which the genus is read from.
SolidVoxels voxelize_capped(const RawMesh& mesh, int resolution, const Progress& progress,
                            int* holes_capped, MeshReport& report) {
  report = compute_mesh_report(mesh);
  int capped_count = 0;
  const RawMesh capped =
      report.boundary_loops > 0 ? cap_boundary_loops(mesh, &capped_count) : RawMesh{};
  const RawMesh& solid_mesh = report.boundary_loops > 0 ? capped : mesh;
  if (report.boundary_loops > 0) report = compute_mesh_report(solid_mesh);
  if (holes_capped) *holes_capped = capped_count;
  const ShapeFrame frame = compute_shape_frame(solid_mesh);
  const VoxelGrid grid = make_voxel_grid(solid_mesh, frame, resolution);
  return voxelize_solid(solid_mesh, grid, progress);
}

}  // namespace

SolidVoxels voxelize_for_rig(const RawMesh& mesh, int resolution, const Progress& progress,
                             int* holes_capped) {
  MeshReport report;
  return voxelize_capped(mesh, resolution, progress, holes_capped, report);
}

const char* rig_stage_name(RigStage stage) {
  // The names are the JSON keys of `animate3d rig --json`'s timings_ms: users' scripts read them.
  static constexpr const char* kNames[] = {"voxelize", "distance_transform", "thinning", "pruning",
                                           "joints",   "hierarchy",          "weights"};
  static_assert(std::size(kNames) == kRigStageCount);
  return kNames[int(stage)];
}

std::string RigJob::Validate() const {
  if (!mesh) return "no mesh to rig";
  if (mesh->triangles.empty()) return "the mesh has no faces to rig";
  if (params.resolution < 16 || params.resolution > 512) {
    return "resolution " + std::to_string(params.resolution) + " is out of range (16 to 512)";
  }
  if (!(params.threshold > 0.0 && params.threshold < 1.0))
    return "threshold must lie between 0 and 1";
  if (!(params.spur_length >= 0.0 && std::isfinite(params.spur_length)))
    return "spur length must be 0 or more";
  if (!(params.min_limb_volume >= 0.0 && params.min_limb_volume < 0.5))
    return "minimum limb volume must lie between 0 and 0.5";
  if (!(params.loop_length >= 0.0 && std::isfinite(params.loop_length)))
    return "loop length must be 0 or more";
  if (!(params.radius_dip > 0.0 && params.radius_dip < 1.0))
    return "radius dip must lie between 0 and 1";
  if (!(params.weights.falloff > 0.0 && params.weights.falloff <= 32.0))
    return "weight falloff must lie between 0 and 32";
  if (!(params.weights.cutoff_factor >= 1.0 && params.weights.cutoff_factor <= 100.0))
    return "weight cutoff factor must lie between 1 and 100";
  if (params.weights.smoothing < 0 || params.weights.smoothing > 100)
    return "weight smoothing must be 0 to 100 rounds";
  return {};
}

RigResult RigJob::Run(const std::function<void(RigStage, float)>& on_progress,
                      const std::atomic<bool>* cancel) const {
  const std::string problem = Validate();
  if (!problem.empty()) throw std::invalid_argument(problem);
  RigResult result;
  const auto start = Clock::now();
  auto stage_progress = [&](RigStage stage) {
    Progress progress;
    progress.cancel_requested = cancel;
    if (on_progress) progress.on_update = [&on_progress, stage](float f) { on_progress(stage, f); };
    progress.step(0.0f);
    return progress;
  };
  auto finish = [&](RigStage stage, Clock::time_point stage_start) {
    result.stage_ms[int(stage)] = elapsed_ms(stage_start);
    if (on_progress) on_progress(stage, 1.0f);
  };

  auto t = Clock::now();
  Progress progress = stage_progress(RigStage::kVoxelize);
  MeshReport report;
  result.solid = voxelize_capped(*mesh, params.resolution, progress, &result.holes_capped, report);
  result.grid = result.solid.grid;
  const SolidVoxels& solid = result.solid;
  result.solid_voxels = solid.inside_count;
  if (solid.inside_count == 0) {
    throw RigError("the mesh encloses no volume at resolution " +
                   std::to_string(params.resolution) +
                   " (it is flat, or too thin for this resolution): there is nothing to rig");
  }
  result.cavity_voxels_filled = solid.cavity_voxels_filled;
  finish(RigStage::kVoxelize, t);

  t = Clock::now();
  progress = stage_progress(RigStage::kDistance);
  const std::vector<std::uint32_t> distance = squared_distance_transform(solid, progress);
  finish(RigStage::kDistance, t);

  t = Clock::now();
  progress = stage_progress(RigStage::kThin);
  result.thinned = thin_to_curve_skeleton(solid, distance, progress);
  finish(RigStage::kThin, t);

  t = Clock::now();
  progress = stage_progress(RigStage::kPrune);
  CurveSkeleton pruned = prune_branched_regions(result.thinned, &result.branched_regions);
  progress.step(0.3f);
  const int genus = surface_genus(report);
  pruned = close_spurious_loops(pruned, genus, params.loop_length, &result.loops_closed, progress);
  progress.step(0.5f);
  const double body_volume = double(result.solid_voxels) * std::pow(result.grid.voxel_size, 3.0);
  pruned = remove_spurs(pruned, params.spur_length, params.min_limb_volume * body_volume,
                        &result.spurs_removed, progress);
  // Spurs can hide a small loop behind them (fingers touching at the tips): look once more.
  int closed_after_spurs = 0;
  pruned = close_spurious_loops(pruned, genus, params.loop_length, &closed_after_spurs, progress);
  result.loops_closed += closed_after_spurs;
  result.pruned = std::move(pruned);
  finish(RigStage::kPrune, t);

  t = Clock::now();
  progress = stage_progress(RigStage::kJoints);
  result.branches = trace_branches(result.pruned, voxel_adjacency(result.pruned.points));
  JointParams joint_params;
  joint_params.threshold = params.threshold;
  joint_params.use_radius_cue = params.radius_cue;
  joint_params.radius_dip = params.radius_dip;
  result.joint_graph = place_joints(result.pruned, result.branches, joint_params);
  finish(RigStage::kJoints, t);

  t = Clock::now();
  progress = stage_progress(RigStage::kHierarchy);
  result.skeleton = build_joint_hierarchy(result.joint_graph);
  finish(RigStage::kHierarchy, t);

  t = Clock::now();
  progress = stage_progress(RigStage::kWeights);
  if (params.skin_weights && result.skeleton.bone_count() > 0) {
    // The original mesh's vertices are bound (capped holes added none of them), through the
    // solid of the capped one.
    result.weights = compute_skin_weights(*mesh, result.skeleton, result.grid, solid.inside,
                                          params.weights, progress, &result.weights_report);
  }
  finish(RigStage::kWeights, t);

  result.total_ms = elapsed_ms(start);
  return result;
}

}  // namespace a3d
