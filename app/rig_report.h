// What a rig run produced, as `animate3d rig --json` prints it and the pipeline panel shows it.
#pragma once

#include "engine/mesh.h"
#include "skeleton/rig.h"

#include <nlohmann/json.hpp>

namespace a3d {

// Keys: mesh {vertices, faces}, params {...}, counts {skeleton_points, pruned_points, joints,
// bones, end_joints, junction_joints, ...}, joints [{name, parent, position}], timings_ms
// {one per stage, total}.
nlohmann::ordered_json rig_report_json(const RawMesh& mesh, const RigParams& params,
                                       const RigResult& result);

}  // namespace a3d
