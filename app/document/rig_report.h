// What a rig run produced, as `animate3d rig --json` prints it and the pipeline panel shows it.
#pragma once

#include "engine/mesh_cleanup.h"
#include "engine/raw_mesh.h"
#include "engine/up_axis.h"
#include "skeleton/joint_labels.h"
#include "skeleton/part_roles.h"
#include "skeleton/rig.h"

#include <nlohmann/json.hpp>

namespace a3d {

// Keys: mesh {vertices, faces}, params {...}, cleanup {...}, parts [...], props [{part, joint,
// collides_with [{part, role}]}] (docs/formats.md), counts
// {skeleton_points, pruned_points, joints, bones, end_joints, junction_joints, roots, ...},
// joints [{name, parent, position, radius}], weights {...}, timings_ms {one per stage, total}.
nlohmann::ordered_json rig_report_json(const RawMesh& mesh, const RigParams& params,
                                       const RigResult& result);

// Which way the mesh stands: axis ("y" or "z"), source ("file", "shape", "user", "project")
// and evidence (what the file says, or why the shape suggests it).
nlohmann::ordered_json up_axis_json(const UpAxisChoice& choice);

// Adds `label` and `side` to each of report["joints"], and report["labels"]: plan (biped,
// quadruped, other), forward, left, facing_from, reason, names (the preset).
void add_labels_json(nlohmann::ordered_json& report, const JointLabels& labels,
                     const std::string& names);

// What clean-up did: weld_tolerance, vertices_merged, degenerate_faces_removed,
// duplicate_faces_removed, unreferenced_vertices (`info --json` and `rig --json`).
nlohmann::ordered_json cleanup_json(const MeshCleanupReport& report);

// One entry per part: index, faces, vertices, closed, shape, volume, role, reason, and with
// `part_joints` and `skeleton` the bone (joint name) that moves a prop or carries most of an
// accessory's weights, null for the body (skinned smoothly).
nlohmann::ordered_json parts_json(const MeshParts& parts, const std::vector<PartShape>& shapes,
                                  const PartRoles& roles,
                                  const std::vector<int>* part_joints = nullptr,
                                  const Skeleton* skeleton = nullptr);

}  // namespace a3d
