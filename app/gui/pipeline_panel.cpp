#include "app/gui/pipeline_panel.h"

#include "app/gui/application.h"
#include "app/gui/library_panel.h"
#include "app/gui/parts_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace a3d {
namespace {

void report_row(const char* name, std::size_t value, bool flag_nonzero = false) {
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  ImGui::TextUnformatted(name);
  ImGui::TableNextColumn();
  if (flag_nonzero && value > 0)
    ImGui::TextColored(kWarningColor, "%zu", value);
  else
    ImGui::Text("%zu", value);
}

// The engine template the next rig conforms to (`--template`), saved with the project.
void draw_template_choice(AppState& state, float width) {
  static const char* const kTitles[] = {"Mixamo", "Unreal (Manny)", "Unity (Humanoid)", "VRM 1.0",
                                        "Rigify"};
  const char* current =
      state.rig_template ? kTitles[std::size_t(*state.rig_template)] : "None: our own skeleton";
  ImGui::SetNextItemWidth(width);
  if (ImGui::BeginCombo("Template", current)) {
    if (ImGui::Selectable("None: our own skeleton", !state.rig_template))
      state.rig_template.reset();
    for (RigTemplate id : rig_templates())
      if (ImGui::Selectable(kTitles[std::size_t(id)], state.rig_template == id))
        state.rig_template = id;
    ImGui::EndCombo();
  }
  tooltip(
      "Conform the rig to an engine's humanoid skeleton: its bones and hierarchy (spine "
      "segments, clavicles, toes and the fingers found), its names and its bone roll, so its "
      "animations and retargeters take the rig as it is. The weights are computed for its "
      "joints. Needs a biped. Saved with the project.");
}

void draw_rig_controls(AppState& state) {
  RigParams& params = state.rig_params;
  const bool running = rig_running(state);
  // Every slider leaves room for the longest label, so none is clipped.
  const float slider_width =
      -(ImGui::CalcTextSize("Weight smoothing").x + ImGui::GetStyle().ItemInnerSpacing.x + 6.0f);
  ImGui::BeginDisabled(running);
  // 0 is the automatic grid; unticking starts from the grid the last rig used.
  bool automatic = params.resolution == 0;
  if (ImGui::Checkbox("Automatic resolution", &automatic)) {
    const int last =
        state.document && state.document->rig ? state.document->rig->body.resolution : 0;
    params.resolution = automatic ? 0
                                  : std::clamp(last > 0 ? last : 128, kResolutionSliderRange.min,
                                               kResolutionSliderRange.max);
  }
  tooltip(
      "The grid follows the body's thickness: about seven voxels across its typical limb, "
      "64 to 128 voxels along its longest side. Untick to set the grid yourself.");
  ImGui::BeginDisabled(automatic);
  ImGui::SetNextItemWidth(slider_width);
  int resolution = automatic ? 0 : params.resolution;
  if (ImGui::SliderInt("Resolution", &resolution, kResolutionSliderRange.min,
                       kResolutionSliderRange.max, automatic ? "Automatic" : "%d voxels") &&
      !automatic)
    params.resolution = resolution;
  ImGui::EndDisabled();
  tooltip(
      "Voxels along the body's longest side. Higher finds thinner limbs and costs time and "
      "memory; Automatic picks it from how thick the body is.");
  float threshold = float(params.threshold);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Threshold", &threshold, float(kThresholdRange.min),
                         float(kThresholdRange.max), "%.2f", ImGuiSliderFlags_AlwaysClamp))
    params.threshold = threshold;
  tooltip(
      "How sharp a bend must be to become a joint (normalised chord-to-point distance; 0.5 is "
      "about "
      "a 45-degree turn). The thesis used 0.45 and 0.55.");
  float spur = float(params.spur_length);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Spur length", &spur, float(kSpurLengthRange.min),
                         float(kSpurLengthRange.max), "%.1f x radius",
                         ImGuiSliderFlags_AlwaysClamp))
    params.spur_length = spur;
  tooltip(
      "Side branches shorter than this many times the body's radius where they leave are pruned: "
      "they come from bumps on the surface, not limbs.");
  float limb_volume = float(params.min_limb_volume * 100.0);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Min limb", &limb_volume, float(kMinLimbVolumeRange.min * 100.0),
                         float(kMinLimbVolumeRange.max * 100.0), "%.2f%% of body",
                         ImGuiSliderFlags_AlwaysClamp))
    params.min_limb_volume = limb_volume / 100.0;
  tooltip(
      "Limbs standing for less of the body's volume are pruned: fingers, ear tips, the bristles "
      "thin "
      "plates leave. 0 keeps every one.");
  bool fingers = params.fingers == FingerMode::kAuto;
  if (ImGui::Checkbox("Fingers", &fingers))
    params.fingers = fingers ? FingerMode::kAuto : FingerMode::kOff;
  tooltip(
      "Each hand is voxelized again on a finer grid and, where the mesh's fingers are apart, gets "
      "a chain per finger, thumb to pinky (--fingers auto|off).");
  ImGui::Checkbox("Knees and elbows at narrowings", &params.radius_cue);
  tooltip(
      "Straight limbs have no bend to find; this also places joints where a limb clearly narrows.");
  float falloff = float(params.weights.falloff);
  ImGui::SetNextItemWidth(slider_width);
  if (ImGui::SliderFloat("Weight falloff", &falloff, float(kWeightFalloffRange.min),
                         float(kWeightFalloffRange.max), "%.1f", ImGuiSliderFlags_AlwaysClamp))
    params.weights.falloff = falloff;
  tooltip(
      "How fast a bone's hold on the skin fades with distance through the body: a vertex's "
      "weight goes as (nearest distance / distance) to this power. Higher gives sharper bends "
      "at the joints, lower softer ones.");
  ImGui::SetNextItemWidth(slider_width);
  ImGui::SliderInt("Weight smoothing", &params.weights.smoothing, kWeightSmoothingRange.min,
                   kWeightSmoothingRange.max, "%d", ImGuiSliderFlags_AlwaysClamp);
  tooltip(
      "Rounds of averaging each vertex's weights with its neighbours'. More rounds smooth the "
      "seams between bones; 0 keeps the raw distances.");
  draw_template_choice(state, slider_width);
  ImGui::EndDisabled();

  if (!running) {
    ImGui::BeginDisabled(!state.document);
    if (ImGui::Button("Rig", ImVec2(-1, 0))) start_rig(state);
    ImGui::EndDisabled();
    ImGui::BeginDisabled(!state.document || state.document->mesh.file_skeleton.empty());
    if (ImGui::Button("Use the file's rig", ImVec2(-1, 0))) use_file_rig(state);
    ImGui::EndDisabled();
    tooltip(
        "Take the skeleton, skin weights and clips as the file has them (an artist's rig, or "
        "ours from an earlier export) instead of rigging; the first clip plays.");
  } else {
    if (ImGui::Button(state.rig_task.worker.cancel_requested() ? "Cancelling..." : "Cancel",
                      ImVec2(-1, 0))) {
      cancel_rig(state);
    }
    for (int stage = 0; stage < kRigStageCount; ++stage) {
      const float fraction =
          state.rig_task.shared->progress[std::size_t(stage)].load(std::memory_order_relaxed);
      ImGui::ProgressBar(fraction, ImVec2(-110, 0), "");
      ImGui::SameLine();
      ImGui::TextUnformatted(rig_stage_name(RigStage(stage)));
    }
  }

  if (state.weights_task.shared) {
    const WeightsTask::Shared& shared = *state.weights_task.shared;
    ImGui::TextUnformatted("Weights for the edited skeleton:");
    ImGui::ProgressBar(shared.voxelize_progress.load(), ImVec2(-110, 0), "");
    ImGui::SameLine();
    ImGui::TextUnformatted("voxelize");
    ImGui::ProgressBar(shared.weights_progress.load(), ImVec2(-110, 0), "");
    ImGui::SameLine();
    ImGui::TextUnformatted("weights");
  }
  if (state.document && state.document->rig) {
    const RigResult& rig = *state.document->rig;
    ImGui::Spacing();
    if (begin_two_column_table("rig")) {
      auto row = [](const char* name, const std::string& value) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(name);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(value.c_str());
      };
      const bool from_file = !state.document->rig_file.empty();
      if (from_file) {
        row("Read from", state.document->rig_file.filename().string());
      } else {
        row("Thinned points", std::to_string(rig.thinned.points.size()));
        row("Pruned points", std::to_string(rig.pruned.points.size()));
      }
      row("Joints", std::to_string(rig.skeleton.joints.size()));
      row("Ends / junctions", std::to_string(count_end_joints(rig.skeleton)) + " / " +
                                  std::to_string(count_junction_joints(rig.skeleton)));
      row("Loops cut", std::to_string(rig.skeleton.cut_bones.size()));
      if (!rig.weights.vertices.empty()) {
        const SkinWeightsReport& weights = rig.weights_report;
        char text[32];
        row("Influences", std::to_string(weights.influences));
        std::snprintf(text, sizeof text, "%.2f (max %d)", weights.avg_influences,
                      weights.max_influences);
        row("Influences per vertex", text);
        std::snprintf(text, sizeof text, "%.3g", weights.smoothness_energy);
        row("Smoothness energy", text);
        // Bleed and binding are measured through the voxel solid, which a file does not keep.
        if (!from_file) {
          std::snprintf(text, sizeof text, "%.1f%%", 100.0 * weights.bleed_fraction);
          row("Bleed fraction", text);
          report_row("Unbound vertices", std::size_t(weights.unbound_vertices), true);
        }
      }
      const JointLabels& labels = current_joint_labels(state);
      row("Body plan",
          std::string(body_plan_name(labels.plan)) +
              (labels.plan == BodyPlan::kOther ? "" : ", facing from the " + labels.facing_from));
      if (!from_file) {
        for (int stage = 0; stage < kRigStageCount; ++stage) {
          char ms[32];
          std::snprintf(ms, sizeof ms, "%.1f ms", rig.stage_ms[std::size_t(stage)]);
          row(rig_stage_name(RigStage(stage)), ms);
        }
        char total[32];
        std::snprintf(total, sizeof total, "%.1f ms", rig.total_ms);
        row("total", total);
      }
      ImGui::EndTable();
    }
    // Joint names from the labels: ours, the labels, or Mixamo's humanoid names for engines.
    auto& naming = state.joint_labels;
    const std::vector<std::string>& presets = joint_name_presets();
    ImGui::SetNextItemWidth(110.0f);
    if (ImGui::BeginCombo("##names", presets[std::size_t(naming.preset)].c_str())) {
      for (int p = 0; p < int(presets.size()); ++p)
        if (ImGui::Selectable(presets[std::size_t(p)].c_str(), p == naming.preset))
          naming.preset = p;
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::Button("Name joints"))
      name_joints(state, presets[std::size_t(naming.preset)], naming.flip_sides);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "Rename every joint from what it is: generic (root, limb6_2), labels "
          "(left_shin) or mixamo (mixamorig:LeftLeg), as one undoable edit");
    if (ImGui::Checkbox("Flip left and right", &naming.flip_sides)) naming.rig_revision = -1;
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "The facing is estimated from the toes, the head or the tail; tick this "
          "where it came out backwards");
  }
}

}  // namespace

void draw_pipeline_panel(AppState& state, const Rect& rect) {
  if (begin_panel("Pipeline", rect)) {
    if (state.document) {
      const MeshReport& report = state.document->report;
      ImGui::SetNextItemOpen(true, ImGuiCond_Once);
      if (ImGui::CollapsingHeader("Mesh")) {
        if (begin_two_column_table("report")) {
          report_row("Vertices", report.vertices);
          report_row("Faces", report.faces);
          report_row("Components", report.components);
          report_row("Boundary loops", report.boundary_loops, true);
          report_row("Non-manifold edges", report.non_manifold_edges, true);
          report_row("Non-manifold vertices", report.non_manifold_vertices, true);
          report_row("Degenerate faces", report.degenerate_faces, true);
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::TextUnformatted("Euler characteristic");
          ImGui::TableNextColumn();
          ImGui::Text("%ld", report.euler_characteristic);
          ImGui::TableNextRow();
          ImGui::TableNextColumn();
          ImGui::TextUnformatted("Size");
          ImGui::TableNextColumn();
          const glm::vec3 size = report.bbox.size();
          ImGui::Text("%.3g x %.3g x %.3g", size.x, size.y, size.z);
          ImGui::EndTable();
        }
        ImGui::TextDisabled("Read in %.1f ms", state.document->load_ms);
      }
    }
    draw_parts_section(state);
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (ImGui::CollapsingHeader("Skeleton extraction")) draw_rig_controls(state);
    if (ImGui::CollapsingHeader("Skeleton library")) draw_library_section(state);
  }
  ImGui::End();
}

}  // namespace a3d
