#include "app/document/rig_report.h"

namespace a3d {

nlohmann::ordered_json up_axis_json(const UpAxisChoice& choice) {
  return {{"axis", up_axis_name(choice.axis)},
          {"source", choice.source},
          {"evidence", choice.evidence}};
}

void add_labels_json(nlohmann::ordered_json& report, const JointLabels& labels,
                     const std::string& names) {
  nlohmann::ordered_json& joints = report["joints"];
  for (std::size_t j = 0; j < joints.size() && j < labels.labels.size(); ++j) {
    joints[j]["label"] = joint_label_name(labels.labels[j]);
    joints[j]["side"] = body_side_name(labels.sides[j]);
    if (j < labels.segments.size() && labels.segments[j] > 0)
      joints[j]["segment"] = labels.segments[j];
    if (j < labels.tips.size() && labels.tips[j]) joints[j]["tip"] = true;
    if (j < labels.legs.size() && labels.legs[j] > 0) joints[j]["leg"] = labels.legs[j];
  }
  report["labels"] = {{"plan", body_plan_name(labels.plan)},
                      {"confidence", labels.confidence},
                      {"forward", {labels.forward.x, labels.forward.y, labels.forward.z}},
                      {"left", {labels.left.x, labels.left.y, labels.left.z}},
                      {"facing_from", labels.facing_from},
                      {"reason", labels.reason},
                      {"names", names}};
}

nlohmann::ordered_json cleanup_json(const MeshCleanupReport& report) {
  return {{"weld_tolerance", report.weld_tolerance},
          {"vertices_merged", report.vertices_merged},
          {"degenerate_faces_removed", report.degenerate_faces_removed},
          {"duplicate_faces_removed", report.duplicate_faces_removed},
          {"unreferenced_vertices", report.unreferenced_vertices}};
}

nlohmann::ordered_json parts_json(const MeshParts& parts, const std::vector<PartShape>& shapes,
                                  const PartRoles& roles, const std::vector<int>* part_joints,
                                  const Skeleton* skeleton) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (std::size_t p = 0; p < parts.parts.size(); ++p) {
    const MeshPart& part = parts.parts[p];
    nlohmann::ordered_json entry = {
        {"index", p},
        {"role", part_role_name(roles.roles[p])},
        {"faces", part.triangles.size()},
        {"vertices", part.vertices},
        {"closed", part.closed()},
        {"shape", part_shape_name(shapes[p].kind)},
        {"volume", shapes[p].volume},
        {"reason", roles.reasons[p]},
    };
    if (part_joints && skeleton) {
      const int joint = p < part_joints->size() ? (*part_joints)[p] : -1;
      entry["bone"] = joint >= 0 ? nlohmann::ordered_json(skeleton->joints[std::size_t(joint)].name)
                                 : nlohmann::ordered_json(nullptr);
    }
    list.push_back(std::move(entry));
  }
  return list;
}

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
      {"max_influences", w.max_influences},
      {"avg_influences", w.avg_influences},
      {"smoothness_energy", w.smoothness_energy},
      {"bleed_fraction", w.bleed_fraction},
      {"influence_histogram", w.influence_histogram},
      {"influences", w.influences},
      {"unbound_vertices", w.unbound_vertices},
      {"rigid_vertices", w.rigid_vertices},
      {"transferred_vertices", w.transferred_vertices},
  };
  nlohmann::ordered_json hands = nlohmann::ordered_json::array();
  for (const HandReport& hand : result.fingers.hands)
    hands.push_back({{"joint", hand.hand < 0 ? std::string()
                                             : result.skeleton.joints[std::size_t(hand.hand)].name},
                     {"resolution", hand.resolution},
                     {"voxel_size", hand.voxel_size},
                     {"tips", hand.tips},
                     {"apart", hand.apart},
                     {"grafted", hand.grafted}});
  const BodySolid& body = result.body;
  int accessories = 0, props = 0;
  for (PartRole role : body.roles.roles) {
    accessories += role == PartRole::kAccessory;
    props += role == PartRole::kProp;
  }
  nlohmann::ordered_json body_parts = nlohmann::ordered_json::array();
  for (std::size_t p = 0; p < body.roles.roles.size(); ++p)
    if (body.roles.roles[p] == PartRole::kBody) body_parts.push_back(p);
  // Each prop, the joint holding it, and what it cuts into at rest: a grip through the fist
  // is expected, a blade through the thigh is a rest pose to fix before animating.
  nlohmann::ordered_json prop_list = nlohmann::ordered_json::array();
  for (std::size_t p = 0; p < body.roles.roles.size(); ++p) {
    if (body.roles.roles[p] != PartRole::kProp) continue;
    const int joint = p < result.part_joints.size() ? result.part_joints[p] : -1;
    nlohmann::ordered_json collides = nlohmann::ordered_json::array();
    for (int q : find_part_collisions(body.clean.mesh, body.parts, int(p)))
      collides.push_back({{"part", q}, {"role", part_role_name(body.roles.roles[std::size_t(q)])}});
    prop_list.push_back({{"part", p},
                         {"joint", joint >= 0 ? nlohmann::ordered_json(
                                                    result.skeleton.joints[std::size_t(joint)].name)
                                              : nlohmann::ordered_json(nullptr)},
                         {"collides_with", collides}});
  }
  return {
      {"mesh", {{"vertices", mesh.positions.size()}, {"faces", mesh.triangles.size()}}},
      {"params",
       {{"resolution", result.body.resolution},
        {"resolution_rule", params.resolution == 0 ? "automatic" : "given"},
        {"voxels_per_radius", params.voxels_per_radius},
        {"threshold", params.threshold},
        {"spur_length", params.spur_length},
        {"min_limb_volume", params.min_limb_volume},
        {"loop_length", params.loop_length},
        {"radius_cue", params.radius_cue},
        {"radius_dip", params.radius_dip},
        {"weight_falloff", params.weights.falloff},
        {"weight_smoothing", params.weights.smoothing},
        {"accessory_volume", params.accessory_volume},
        {"body", body_parts},
        {"fingers", finger_mode_name(params.fingers)}}},
      {"cleanup", cleanup_json(body.clean.report)},
      {"counts",
       {{"holes_capped", body.holes_capped},
        {"solid_voxels", body.solid.inside_count},
        {"skeleton_points", result.thinned.points.size()},
        {"pruned_points", result.pruned.points.size()},
        {"branched_regions", result.branched_regions.branched_regions},
        {"spurs_removed", result.spurs_removed},
        {"loops_closed", result.loops_closed},
        {"joints", result.skeleton.joints.size()},
        {"bones", result.skeleton.bone_count()},
        {"end_joints", count_end_joints(result.skeleton)},
        {"junction_joints", count_junction_joints(result.skeleton)},
        {"loops_cut", result.skeleton.cut_bones.size()},
        {"roots", count_roots(result.skeleton)},
        {"parts", body.parts.parts.size()},
        {"body_parts", body.roles.body_parts()},
        {"accessories", accessories},
        {"props", props},
        {"pieces_bridged", body.connect.bridges},
        {"speck_voxels_dropped", body.connect.speck_voxels}}},
      {"voxel_size", result.grid.voxel_size},
      {"parts",
       parts_json(body.parts, body.shapes, body.roles, &result.part_joints, &result.skeleton)},
      {"props", prop_list},
      {"joints", joints},
      {"fingers", {{"chains", result.fingers.fingers}, {"hands", hands}}},
      {"weights", weights},
      {"timings_ms", timings},
  };
}

}  // namespace a3d
