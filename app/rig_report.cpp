#include "app/rig_report.h"

namespace a3d {

nlohmann::ordered_json rig_report_json(const RawMesh& mesh, const RigParams& params,
                                       const RigResult& result) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (const Joint& joint : result.skeleton.joints) {
    joints.push_back({{"name", joint.name},
                      {"parent", joint.parent},
                      {"position", {joint.position.x, joint.position.y, joint.position.z}},
                      {"radius", joint.radius}});
  }
  nlohmann::ordered_json timings;
  for (int stage = 0; stage < kRigStageCount; ++stage) {
    timings[rig_stage_name(RigStage(stage))] = result.stage_ms[stage];
  }
  timings["total"] = result.total_ms;
  const SkinWeightsReport& w = result.weights_report;
  const nlohmann::ordered_json weights = {
      {"max_influences", w.max_influences},           {"avg_influences", w.avg_influences},
      {"smoothness_energy", w.smoothness_energy},     {"bleed_fraction", w.bleed_fraction},
      {"influence_histogram", w.influence_histogram}, {"influences", w.influences},
      {"unbound_vertices", w.unbound_vertices},
  };
  return {
      {"mesh", {{"vertices", mesh.positions.size()}, {"faces", mesh.triangles.size()}}},
      {"params",
       {{"resolution", params.resolution},
        {"threshold", params.threshold},
        {"spur_length", params.spur_length},
        {"min_limb_volume", params.min_limb_volume},
        {"loop_length", params.loop_length},
        {"radius_cue", params.radius_cue},
        {"radius_dip", params.radius_dip},
        {"weight_falloff", params.weights.falloff},
        {"weight_smoothing", params.weights.smoothing}}},
      {"counts",
       {{"holes_capped", result.holes_capped},
        {"solid_voxels", result.solid_voxels},
        {"skeleton_points", result.thinned.points.size()},
        {"pruned_points", result.pruned.points.size()},
        {"branched_regions", result.branched_regions.branched_regions},
        {"spurs_removed", result.spurs_removed},
        {"loops_closed", result.loops_closed},
        {"joints", result.skeleton.joints.size()},
        {"bones", result.skeleton.bone_count()},
        {"end_joints", count_end_joints(result.skeleton)},
        {"junction_joints", count_junction_joints(result.skeleton)},
        {"loops_cut", result.skeleton.cut_bones.size()}}},
      {"voxel_size", result.grid.voxel_size},
      {"joints", joints},
      {"weights", weights},
      {"timings_ms", timings},
  };
}

}  // namespace a3d
