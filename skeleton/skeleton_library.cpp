#include "skeleton/skeleton_library.h"

#include "engine/mesh_queries.h"
#include "engine/mesh_repair.h"
#include "engine/mesh_report.h"
#include "engine/stopwatch.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace a3d {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::string fixed4(double similarity) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", similarity);
  return text;
}

}  // namespace

std::string LibraryParams::Validate() const {
  if (!(average_threshold > 0.0 && average_threshold <= 1.0))
    return "the average threshold must lie in (0, 1]";
  if (!(reuse_threshold >= average_threshold && reuse_threshold <= 1.0))
    return "the reuse threshold must lie between the average threshold and 1";
  return {};
}

const char* library_action_name(LibraryAction action) {
  switch (action) {
    case LibraryAction::kReuse:
      return "reuse";
    case LibraryAction::kAverage:
      return "average";
    case LibraryAction::kCompute:
      return "compute";
  }
  return "compute";
}

Skeleton normalize_skeleton(const Skeleton& skeleton, const ShapeDescriptor& descriptor) {
  Skeleton out = skeleton;
  for (Joint& joint : out.joints) {
    joint.position = descriptor.to_unit(joint.position);
    joint.radius /= descriptor.diagonal();
  }
  return out;
}

Skeleton place_skeleton(const Skeleton& unit_skeleton, const ShapeDescriptor& descriptor,
                        int flip) {
  Skeleton out = unit_skeleton;
  for (Joint& joint : out.joints) {
    joint.position = descriptor.from_unit(flip_unit(joint.position, flip));
    joint.radius *= descriptor.diagonal();
  }
  return out;
}

std::string skeleton_structure(const Skeleton& skeleton) {
  std::string key;
  for (const Joint& joint : skeleton.joints) {
    key += joint.name;
    key += '<';
    if (joint.parent >= 0) key += skeleton.joints[std::size_t(joint.parent)].name;
    key += ';';
  }
  return key;
}

std::vector<std::string> joints_outside(const RawMesh& mesh, const Skeleton& skeleton) {
  std::vector<std::string> outside;
  for (const Joint& joint : skeleton.joints)
    if (!is_inside(mesh, joint.position)) outside.push_back(joint.name);
  return outside;
}

LibraryPlan plan_from_library(const ShapeDescriptor& query,
                              const std::vector<LibraryEntry>& entries, const LibraryParams& params,
                              const RawMesh* mesh, const Progress& progress) {
  LibraryPlan plan;
  const DescriptorMatcher matcher(query);
  plan.ranked.reserve(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i % 64 == 0) progress.step(0.9f * float(i) / float(entries.size()));
    const DescriptorMatch m = matcher.match(entries[i].descriptor);
    plan.ranked.push_back({i, m.similarity, m.flip});
  }
  // Ties broken by entry order, so the same library always gives the same plan.
  std::stable_sort(
      plan.ranked.begin(), plan.ranked.end(),
      [](const LibraryMatch& a, const LibraryMatch& b) { return a.similarity > b.similarity; });

  if (plan.ranked.empty() || plan.ranked[0].similarity < params.average_threshold) {
    plan.reason = plan.ranked.empty() ? "the library is empty: the pipeline computes a new skeleton"
                                      : "no model in the library is similar enough (best " +
                                            fixed4(plan.ranked[0].similarity) + " < " +
                                            fixed4(params.average_threshold) +
                                            "): the pipeline computes a new skeleton";
    return plan;
  }
  const LibraryMatch& best = plan.ranked[0];
  const LibraryEntry& best_entry = entries[best.entry];
  if (best.similarity >= params.reuse_threshold) {
    plan.action = LibraryAction::kReuse;
    plan.used = {0};
    plan.skeleton = place_skeleton(best_entry.skeleton, query, best.flip);
    plan.reason = "'" + best_entry.name + "' matches exactly: its skeleton is reused";
  } else {
    plan.action = LibraryAction::kAverage;
    const std::string structure = skeleton_structure(best_entry.skeleton);
    double total = 0.0;
    for (std::size_t r = 0; r < plan.ranked.size(); ++r) {
      const LibraryMatch& m = plan.ranked[r];
      if (m.similarity < params.average_threshold) break;
      const LibraryEntry& entry = entries[m.entry];
      if (skeleton_structure(entry.skeleton) != structure) continue;
      const Skeleton placed = place_skeleton(entry.skeleton, query, m.flip);
      if (plan.used.empty()) {
        plan.skeleton = placed;
        for (Joint& joint : plan.skeleton.joints) {
          joint.position = glm::dvec3(0.0);
          joint.radius = 0.0;
        }
      }
      for (std::size_t j = 0; j < placed.joints.size(); ++j) {
        plan.skeleton.joints[j].position += m.similarity * placed.joints[j].position;
        plan.skeleton.joints[j].radius += m.similarity * placed.joints[j].radius;
      }
      total += m.similarity;
      plan.used.push_back(r);
    }
    for (Joint& joint : plan.skeleton.joints) {
      joint.position /= total;
      joint.radius /= total;
    }
    plan.reason = std::to_string(plan.used.size()) + " close match" +
                  (plan.used.size() == 1 ? "" : "es") + " (best '" + best_entry.name + "' at " +
                  fixed4(best.similarity) +
                  ") with the same joint tree: their skeletons are averaged";
  }
  progress.step(0.9f);
  if (mesh && params.check_inside) {
    plan.outside_joints = joints_outside(*mesh, plan.skeleton);
    if (!plan.outside_joints.empty()) {
      plan.reason = std::string("the ") +
                    (plan.action == LibraryAction::kReuse ? "reused" : "averaged") +
                    " skeleton has joints outside the mesh (" + joined(plan.outside_joints) +
                    "): the pipeline computes a new skeleton instead";
      plan.action = LibraryAction::kCompute;
      plan.skeleton = {};
    }
  }
  return plan;
}

std::string LibraryRigJob::Validate() const {
  if (!mesh) return "no mesh to rig";
  if (!entries) return "no library to match against";
  if (std::string problem = library.Validate(); !problem.empty()) return problem;
  return RigJob{mesh, rig}.Validate();
}

LibraryRigResult LibraryRigJob::Run(const Progress& progress) const {
  if (const std::string problem = Validate(); !problem.empty())
    throw std::invalid_argument(problem);
  const Stopwatch clock;
  // Progress: matching 0-0.1, then the pipeline or the solid and weights 0.1-1.
  LibraryRigResult result;
  result.descriptor = compute_shape_descriptor(*mesh);
  result.plan =
      plan_from_library(result.descriptor, *entries, library, mesh, progress.sub(0.0f, 0.1f));
  result.match_ms = clock.elapsed_ms();

  if (result.plan.action == LibraryAction::kCompute) {
    result.computed = true;
    RigResult rigged = RigJob{mesh, rig}.Run(progress.sub(0.1f, 1.0f));
    result.skeleton = std::move(rigged.skeleton);
    result.weights = std::move(rigged.weights);
    result.weights_report = rigged.weights_report;
  } else {
    result.skeleton = result.plan.skeleton;
    if (rig.skin_weights && result.skeleton.bone_count() > 0) {
      // Stage 1 as RigJob's weights see it, and the same stage 7.
      const BodySolid body = voxelize_for_rig(*mesh, rig, progress.sub(0.1f, 0.4f));
      if (body.solid.inside_count == 0)
        throw RigError("the mesh encloses no volume at resolution " +
                       std::to_string(rig.resolution) + ": there is nothing to bind the skin to");
      SkinWeightsParams weights = rig.weights;
      weights.threads = rig.threads;
      result.weights = bind_skin(*mesh, body, body.solid, result.skeleton, weights,
                                 progress.sub(0.4f, 1.0f), &result.weights_report);
    }
  }
  progress.update(1.0f);
  result.total_ms = clock.elapsed_ms();
  return result;
}

}  // namespace a3d
