#include "skeleton/rig.h"

#include "engine/error.h"

#include "engine/mesh_queries.h"
#include "engine/stopwatch.h"
#include "engine/up_axis.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include <glm/geometric.hpp>

namespace a3d {
namespace {

// "threshold must lie between 0.05 and 0.95".
std::string outside_range(const char* what, const RealRange& range) {
  std::ostringstream text;
  text << what << " must lie between " << range.min << " and " << range.max;
  return text.str();
}

BodySolidParams body_solid_params(const RigParams& params) {
  BodySolidParams out;
  out.resolution = params.resolution;
  out.voxels_per_radius = params.voxels_per_radius;
  out.weld_tolerance = params.weld_tolerance;
  out.roles.accessory_volume = params.accessory_volume;
  out.roles.body = params.body_parts;
  out.threads = params.threads;
  return out;
}

}  // namespace

BodySolid voxelize_for_rig(const RawMesh& mesh, const RigParams& params, const Progress& progress) {
  BodySolidParams weights = body_solid_params(params);
  weights.voxels_per_radius = params.weights_voxels_per_radius;
  return prepare_body_solid(mesh, weights, progress);
}

SkinWeights bind_skin(const RawMesh& mesh, const BodySolid& body, const SolidVoxels& solid,
                      const Skeleton& skeleton, const SkinWeightsParams& params,
                      const Progress& progress, SkinWeightsReport* report,
                      std::vector<int>* part_joints) {
  const RawMesh& clean_mesh = body.clean.mesh;
  RigidGroups rigid;
  TransferredVertices accessories;
  std::vector<int> group_of_part(body.parts.parts.size(), -1);
  std::vector<int> seen(clean_mesh.positions.size(), -1);
  std::vector<std::pair<std::size_t, std::vector<int>>> accessory_parts;
  for (std::size_t p = 0; p < body.parts.parts.size(); ++p) {
    const std::vector<int>& triangles = body.parts.parts[p].triangles;
    if (body.roles.roles[p] == PartRole::kBody) {
      accessories.surface.insert(accessories.surface.end(), triangles.begin(), triangles.end());
      continue;
    }
    std::vector<int> part_vertices;
    for (int f : triangles)
      for (int v : clean_mesh.triangles[std::size_t(f)])
        if (seen[std::size_t(v)] != int(p)) {
          seen[std::size_t(v)] = int(p);
          part_vertices.push_back(v);
        }
    if (body.roles.roles[p] == PartRole::kAccessory) {
      accessory_parts.emplace_back(p, std::move(part_vertices));
      continue;
    }
    group_of_part[p] = int(rigid.vertices.size());
    rigid.vertices.push_back(std::move(part_vertices));
  }
  for (auto& [p, part_vertices] : accessory_parts) {
    if (accessories.surface.empty()) {
      // No body surface to take weights from (every part an accessory): rigid, as props are.
      group_of_part[p] = int(rigid.vertices.size());
      rigid.vertices.push_back(std::move(part_vertices));
    } else {
      accessories.vertices.insert(accessories.vertices.end(), part_vertices.begin(),
                                  part_vertices.end());
    }
  }
  const SkinWeights clean =
      compute_skin_weights(clean_mesh, skeleton, solid.grid, solid.inside, params, progress, report,
                           &rigid, accessories.surface.empty() ? nullptr : &accessories);
  if (part_joints) {
    part_joints->assign(body.parts.parts.size(), -1);
    for (std::size_t p = 0; p < group_of_part.size(); ++p) {
      if (group_of_part[p] >= 0) {
        (*part_joints)[p] = rigid.joints[std::size_t(group_of_part[p])];
        continue;
      }
      if (body.roles.roles[p] != PartRole::kAccessory) continue;
      // An accessory's weights are the body's under it; the joint named for it is the one that
      // carries most of them.
      std::vector<double> carried(skeleton.joints.size(), 0.0);
      for (int f : body.parts.parts[p].triangles)
        for (int v : clean_mesh.triangles[std::size_t(f)]) {
          const VertexInfluences& w = clean.vertices[std::size_t(v)];
          for (int k = 0; k < w.count(); ++k)
            carried[std::size_t(w.joint[std::size_t(k)])] += w.weight[std::size_t(k)];
        }
      (*part_joints)[p] = int(std::max_element(carried.begin(), carried.end()) - carried.begin());
    }
  }
  SkinWeights weights;
  weights.vertices.resize(mesh.positions.size());
  for (std::size_t v = 0; v < weights.vertices.size(); ++v) {
    const int at = v < body.clean.vertex_of.size() ? body.clean.vertex_of[v] : -1;
    if (at >= 0) {
      weights.vertices[v] = clean.vertices[std::size_t(at)];
      continue;
    }
    // No face uses it, so nothing shows it; it still needs a joint to follow: the nearest bone's.
    const glm::dvec3 p(mesh.positions[v]);
    double best = INFINITY;
    VertexInfluences& out = weights.vertices[v];
    for (const Joint& joint : skeleton.joints) {
      if (joint.parent < 0) continue;
      const double d = distance_to_segment(p, skeleton.joints[std::size_t(joint.parent)].position,
                                           joint.position);
      if (!(d >= best)) {
        best = d;
        out.joint[0] = joint.parent;
        out.weight[0] = 1.0f;
      }
    }
  }
  return weights;
}

const char* rig_stage_name(RigStage stage) {
  // The names are the JSON keys of `animate3d rig --json`'s timings_ms: users' scripts read them.
  static constexpr const char* kNames[] = {"voxelize", "distance_transform", "thinning", "pruning",
                                           "joints",   "hierarchy",          "fingers",  "weights"};
  static_assert(std::size(kNames) == kRigStageCount);
  return kNames[int(stage)];
}

RigStageFraction rig_stage_at(float overall) {
  int stage = 0;
  while (stage + 1 < kRigStageCount && overall >= kRigStageStart[std::size_t(stage + 1)]) ++stage;
  const float from = kRigStageStart[std::size_t(stage)];
  const float to = kRigStageStart[std::size_t(stage + 1)];
  return {RigStage(stage), std::clamp((overall - from) / (to - from), 0.0f, 1.0f)};
}

std::string range_text(const IntRange& range) {
  return std::to_string(range.min) + " to " + std::to_string(range.max);
}

std::string range_text(const RealRange& range) {
  std::ostringstream text;
  text << range.min << " to " << range.max;
  return text.str();
}

std::string RigJob::Validate() const {
  if (!mesh) return "no mesh to rig";
  if (mesh->triangles.empty()) return "the mesh has no faces to rig";
  if (params.resolution != 0 && !kResolutionRange.contains(params.resolution)) {
    std::string problem = "resolution ";
    problem.append(std::to_string(params.resolution))
        .append(" is out of range (")
        .append(std::to_string(kResolutionRange.min))
        .append(" to ")
        .append(std::to_string(kResolutionRange.max))
        .append(", or 0 for automatic)");
    return problem;
  }
  if (!kVoxelsPerRadiusRange.contains(params.voxels_per_radius) ||
      !kVoxelsPerRadiusRange.contains(params.weights_voxels_per_radius)) {
    std::string problem = "voxels per radius must lie between ";
    problem.append(std::to_string(int(kVoxelsPerRadiusRange.min)))
        .append(" and ")
        .append(std::to_string(int(kVoxelsPerRadiusRange.max)));
    return problem;
  }
  if (!kThresholdRange.contains(params.threshold))
    return outside_range("threshold", kThresholdRange);
  if (!kSpurLengthRange.contains(params.spur_length))
    return outside_range("spur length", kSpurLengthRange);
  if (!kMinLimbVolumeRange.contains(params.min_limb_volume))
    return outside_range("minimum limb volume", kMinLimbVolumeRange);
  if (!(params.loop_length >= 0.0 && std::isfinite(params.loop_length)))
    return "loop length must be 0 or more";
  if (!(params.radius_dip > 0.0 && params.radius_dip < 1.0))
    return "radius dip must lie between 0 and 1";
  if (!kWeightFalloffRange.contains(params.weights.falloff))
    return outside_range("weight falloff", kWeightFalloffRange);
  if (!(params.weights.cutoff_factor >= 1.0 && params.weights.cutoff_factor <= 100.0))
    return "weight cutoff factor must lie between 1 and 100";
  if (!kWeightSmoothingRange.contains(params.weights.smoothing)) {
    std::string problem = "weight smoothing must be ";
    problem.append(std::to_string(kWeightSmoothingRange.min))
        .append(" to ")
        .append(std::to_string(kWeightSmoothingRange.max))
        .append(" rounds");
    return problem;
  }
  if (!(params.weld_tolerance >= 0.0 && params.weld_tolerance < 1e-2))
    return "weld tolerance must lie between 0 and 0.01 of the diagonal";
  if (!(params.accessory_volume >= 0.0 && params.accessory_volume < 0.5))
    return "accessory volume must lie between 0 and 0.5";
  if (params.min_joints < 2 || params.max_joints < params.min_joints || params.max_joints > 1000)
    return "joint counts must satisfy 2 <= min <= max <= 1000";
  for (int part : params.body_parts)
    if (part < 0) return "part numbers start at 0, not " + std::to_string(part);
  if (params.threads > kMaxRigThreads)
    return "threads must lie between 1 and 256, or 0 for one per hardware thread";
  return {};
}

void bind_rig_weights(const RawMesh& mesh, const RigParams& params, RigResult& result,
                      const Progress& progress) {
  if (result.skeleton.bone_count() == 0) return;
  const int weights_resolution =
      params.resolution > 0 ? params.resolution
                            : body_resolution(result.body, params.weights_voxels_per_radius);
  if (weights_resolution != result.body.resolution && result.weights_solid.inside.empty())
    result.weights_solid =
        voxelize_body(result.body, weights_resolution, progress.sub(0.0f, 0.2f), params.threads);
  SkinWeightsParams weights = params.weights;
  weights.threads = params.threads;
  result.weights = bind_skin(mesh, result.body, result.binding_solid(), result.skeleton, weights,
                             progress.sub(0.2f, 1.0f), &result.weights_report, &result.part_joints);
}

RigResult RigJob::Run(const Progress& progress) const {
  const std::string problem = Validate();
  if (!problem.empty()) throw Error(ErrorKind::kBadInput, problem);
  RigResult result;
  const Stopwatch total;
  Stopwatch stage_clock;
  // Each stage reports in its own range, from its start; a cancel that arrived while it ran
  // is honoured before it reports its end.
  auto begin_stage = [&](RigStage stage) {
    const Progress piece =
        progress.sub(kRigStageStart[std::size_t(stage)], kRigStageStart[std::size_t(stage) + 1]);
    piece.step(0.0f);
    stage_clock.restart();
    return piece;
  };
  auto finish = [&](RigStage stage, const Progress& piece) {
    result.stage_ms[std::size_t(stage)] = stage_clock.elapsed_ms();
    piece.check();
    piece.update(1.0f);
  };

  Progress stage = begin_stage(RigStage::kVoxelize);
  result.body = prepare_body_solid(*mesh, body_solid_params(params), stage);
  const SolidVoxels& solid = result.body.solid;
  result.grid = solid.grid;
  if (result.body.clean.mesh.triangles.empty()) {
    const MeshCleanupReport& cleanup = result.body.clean.report;
    throw RigError(
        "no face is left after the clean-up (" + std::to_string(cleanup.degenerate_faces_removed) +
        " of " + std::to_string(mesh->triangles.size()) +
        " faces degenerate beside the model's size, " +
        std::to_string(cleanup.duplicate_faces_removed) + " repeated): there is nothing to rig");
  }
  if (solid.inside_count == 0) {
    throw RigError("the mesh encloses no volume at resolution " +
                   std::to_string(result.body.resolution) +
                   " (it is flat, or too thin for this resolution): there is nothing to rig");
  }
  finish(RigStage::kVoxelize, stage);

  stage = begin_stage(RigStage::kDistance);
  const std::vector<std::uint32_t> distance =
      squared_distance_transform(solid, stage, params.threads);
  finish(RigStage::kDistance, stage);

  stage = begin_stage(RigStage::kThin);
  ThinningOptions thinning;
  thinning.threads = params.threads;
  result.thinned = thin_to_curve_skeleton(solid, distance, stage, thinning);
  finish(RigStage::kThin, stage);

  stage = begin_stage(RigStage::kPrune);
  CurveSkeleton pruned = prune_branched_regions(result.thinned, &result.branched_regions);
  stage.step(0.3f);
  const int genus = result.body.genus;
  pruned = close_spurious_loops(pruned, genus, params.loop_length, &result.loops_closed, stage);
  stage.step(0.5f);
  const double body_volume = double(solid.inside_count) * std::pow(result.grid.voxel_size, 3.0);
  pruned = remove_spurs(pruned, params.spur_length, params.min_limb_volume * body_volume,
                        &result.spurs_removed, stage);
  // Blunt extremities the thinning gave no branch (a head, a snout): big enough to be limbs.
  pruned = restore_blunt_limbs(pruned, solid, distance,
                               std::size_t(params.blunt_limb_volume * double(solid.inside_count)),
                               &result.limbs_restored, stage);
  // Spurs can hide a small loop behind them (fingers touching at the tips): look once more.
  int closed_after_spurs = 0;
  pruned = close_spurious_loops(pruned, genus, params.loop_length, &closed_after_spurs, stage);
  result.loops_closed += closed_after_spurs;
  result.pruned = std::move(pruned);
  finish(RigStage::kPrune, stage);

  stage = begin_stage(RigStage::kJoints);
  result.branches = trace_branches(result.pruned, voxel_adjacency(result.pruned.points));
  stage.step(0.2f);
  JointParams joint_params;
  joint_params.threshold = params.threshold;
  joint_params.use_radius_cue = params.radius_cue;
  joint_params.radius_dip = params.radius_dip;
  result.joint_graph = place_joints(result.pruned, result.branches, joint_params);
  stage.step(0.6f);
  add_fold_tips(result.joint_graph);
  split_long_bones(result.joint_graph, params.max_bone_length * result.grid.voxel_size *
                                           double(result.body.resolution));
  split_thin_bones(result.joint_graph, params.max_bone_radii);
  limit_joint_count(result.joint_graph, params.min_joints, params.max_joints);
  finish(RigStage::kJoints, stage);

  stage = begin_stage(RigStage::kHierarchy);
  result.skeleton = build_joint_hierarchy(result.joint_graph);
  stage.step(0.5f);
  // A joint whose voxel is inside with inside neighbours all round is deeper than the voxel
  // grid can be wrong about; only the others are checked against the surface itself.
  const VoxelGrid& grid = result.grid;
  result.joints_moved_inside =
      move_joints_inside(result.skeleton, result.body.body, [&](const glm::dvec3& p) {
        const glm::ivec3 v(glm::floor((grid.frame.to_local(p) - grid.local_min) / grid.voxel_size));
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const glm::ivec3 n = v + glm::ivec3(dx, dy, dz);
              if (!grid.contains(n) || !solid.inside[grid.index(n)]) return true;
            }
        return false;
      });
  finish(RigStage::kHierarchy, stage);

  stage = begin_stage(RigStage::kFingers);
  if (params.fingers == FingerMode::kAuto) {
    // The hands are where the labels put them, standing on the mesh's up axis (the shape's
    // guess where the caller names none, as the window and the commands guess it).
    const glm::dvec3 up = glm::length(params.up) > 0.0 ? glm::normalize(params.up)
                                                       : up_vector(guess_up_axis(*mesh).axis);
    const std::vector<int> hands =
        hand_joints(result.skeleton, label_joints(result.skeleton, {up}));
    stage.step(0.05f);
    FingerParams fingers;
    fingers.spur_length = params.spur_length;
    fingers.loop_length = params.loop_length;
    fingers.threads = params.threads;
    refine_hands(result.skeleton, result.body, hands, fingers, &result.fingers,
                 stage.sub(0.05f, 1.0f));
  }
  finish(RigStage::kFingers, stage);

  stage = begin_stage(RigStage::kWeights);
  if (params.skin_weights) bind_rig_weights(*mesh, params, result, stage);
  finish(RigStage::kWeights, stage);

  result.total_ms = total.elapsed_ms();
  return result;
}

}  // namespace a3d
