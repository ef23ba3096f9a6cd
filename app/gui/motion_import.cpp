#include "app/gui/motion_import.h"

#include "app/gui/application.h"
#include "app/gui/clip_list.h"
#include "app/gui/widgets.h"

#include <imgui.h>
#include <algorithm>

namespace a3d {
namespace {

bool fail(AppState& state, const std::string& message) {
  state.motion_import.error = message;
  state.log.error(message);
  state.error_popup = message;
  return false;
}

// The mapping again with the table's overrides; the preview's figures follow.
bool remake_preview(AppState& state) {
  auto& import = state.motion_import;
  try {
    import.preview =
        retarget_motion(*import.motion, state.document->rig->skeleton, state.document->up_axis.axis,
                        import.overrides, state.joint_labels.flip_sides, import.force);
    import.error.clear();
    import.plan_mismatch.clear();
    return true;
  } catch (const RetargetPlanMismatch& mismatch) {
    import.preview.reset();
    import.plan_mismatch = mismatch.what();
    import.error.clear();
    return true;                  // the dialog asks
  } catch (const Error& error) {  // nothing to match, or an override naming no joint
    if (error.kind() != ErrorKind::kBadInput) throw;
    import.preview.reset();
    import.error = error.what();
    return false;
  }
}

std::string clip_label(const SceneAnimation& clip, int index) {
  return std::to_string(index) + " " + (clip.name.empty() ? "(unnamed)" : clip.name) + " - " +
         std::to_string(clip.frames) + " frames";
}

// The capture joint (index) our joint follows in the preview, -1 for none.
int source_of(const MotionRetarget& preview, int joint) {
  for (const RetargetAnchor& a : preview.mapping.anchors)
    if (a.target == joint) return a.source_a;
  return -1;
}

}  // namespace

bool open_motion_import(AppState& state, const std::filesystem::path& file) {
  if (!state.document || !state.document->rig)
    return fail(state, "Cannot import " + file.filename().string() +
                           ": rig the model first (the motion goes onto its skeleton)");
  auto& import = state.motion_import;
  std::shared_ptr<const SceneMotion> scene;
  std::shared_ptr<const BvhMotion> motion;
  int clip = -1;
  try {
    if (is_scene_file(file)) {
      MeshWarnings warnings;
      auto read = std::make_shared<SceneMotion>(read_scene_motion(file, warnings));
      for (const std::string& warning : warnings) state.log.warning(warning);
      clip = int(pick_scene_clip(*read, "0", file));
      scene = std::move(read);
      motion = std::make_shared<const BvhMotion>(motion_from_scene(*scene, std::size_t(clip)));
    } else {
      motion = std::make_shared<const BvhMotion>(read_bvh(file));
    }
  } catch (const TextFileError& error) {
    return fail(state, std::string("Cannot import the motion: ") + error.what());
  }
  import.file = file;
  import.scene = std::move(scene);
  import.clip = clip;
  import.motion = std::move(motion);
  import.overrides.clear();
  import.force = false;
  import.asking = false;
  if (!remake_preview(state))
    return fail(state, "Cannot put " + file.filename().string() + " on this rig: " + import.error);
  import.dialog_open = true;
  state.log.info("Read " + file.filename().string() +
                 (import.scene ? " (clip '" + import.scene->animations[std::size_t(clip)].name +
                                     "' of " + std::to_string(import.scene->animations.size()) + ")"
                               : std::string()) +
                 ": " + std::to_string(import.motion->frame_count) + " frames, " +
                 (import.preview ? std::to_string(import.preview->mapping.anchors.size()) +
                                       " of our joints matched"
                                 : import.plan_mismatch));
  return true;
}

bool choose_motion_clip(AppState& state, int index) {
  auto& import = state.motion_import;
  if (!import.scene || !state.document || !state.document->rig) return false;
  if (index < 0 || index >= int(import.scene->animations.size()))
    return fail(state, import.file.filename().string() + " has no clip " + std::to_string(index));
  import.clip = index;
  import.motion =
      std::make_shared<const BvhMotion>(motion_from_scene(*import.scene, std::size_t(index)));
  import.overrides.clear();
  return remake_preview(state);
}

void force_motion_import(AppState& state) {
  auto& import = state.motion_import;
  if (!import.motion || !state.document || !state.document->rig) return;
  import.force = true;
  remake_preview(state);
}

void choose_motion_source(AppState& state, int joint, int source) {
  auto& import = state.motion_import;
  if (!import.motion || !state.document || !state.document->rig) return;
  const Skeleton& skeleton = state.document->rig->skeleton;
  if (joint < 0 || joint >= int(skeleton.joints.size())) return;
  const std::string& ours = skeleton.joints[std::size_t(joint)].name;
  import.overrides.erase(std::remove_if(import.overrides.begin(), import.overrides.end(),
                                        [&](const auto& o) { return o.first == ours;
}),
                         import.overrides.end());
import.overrides.push_back({ours, source >= 0 ? import.motion->joints[std::size_t(source)].name
                                              : std::string("-")});
remake_preview(state);
}  // namespace a3d

bool apply_motion_import(AppState& state, MotionTarget target) {
  auto& import = state.motion_import;
  if (!import.plan_mismatch.empty()) return fail(state, "Not applied: " + import.plan_mismatch);
  if (!import.preview || !state.document || !state.document->rig)
    return fail(state,
                "Nothing to import: " + (import.error.empty() ? "no motion read" : import.error));
  Document& document = *state.document;
  const bool has_keys = document.animation && document.animation->clip->key_count() > 0;
  if (target == MotionTarget::kAsk) {
    if (has_keys) {
      import.asking = true;
      state.log.info("Apply " + import.file.filename().string() + ": the clip '" +
                     document.clips[std::size_t(document.active_clip)].name + "' has " +
                     std::to_string(document.animation->clip->key_count()) +
                     " keys; add the motion as a new clip, replace the clip, or cancel?");
      return true;
    }
    // Nothing to lose: over an empty clip, else as the first.
    target = document.animation ? MotionTarget::kReplace : MotionTarget::kNewClip;
  }
  import.asking = false;
  for (const std::string& warning : undriven_warnings(*import.preview))
    state.log.warning(import.file.filename().string() + ": " + warning);
  const std::string file_name = import.file.filename().string();
  if (target == MotionTarget::kReplace && document.animation) {
    const std::string replaced = document.clips[std::size_t(document.active_clip)].name;
    if (!replace_active_clip(state, import.preview->clip, import.file,
                             "Replace clip " + replaced + " with " + file_name))
      return false;
  } else if (!add_clip(state,
                       {import.file.stem().string(), std::make_shared<Clip>(import.preview->clip),
                        import.file},
                       "Import " + file_name + " as a new clip")) {
    return false;
  }
  set_playback_frame(state, import.preview->clip.first_frame);
  set_playing(state, true);
  char text[160];
  std::snprintf(text, sizeof text, "%s on the rig: %d frames, mean bone angle %.1f degrees",
                import.file.filename().string().c_str(), import.preview->clip.frame_count(),
                import.preview->report.mean_bone_angle_deg);
  state.log.info(text);
  import.dialog_open = false;
  return true;
}

void cancel_motion_choice(AppState& state) {
  if (!state.motion_import.asking) return;
  state.motion_import.asking = false;
  state.log.info("Not applied: " + state.motion_import.file.filename().string() +
                 "; the clip stays as it was");
}

void draw_motion_import_dialog(AppState& state) {
  auto& import = state.motion_import;
  if (!import.dialog_open) return;
  if (!state.document || !state.document->rig || !import.motion) {
    import.dialog_open = false;
    return;
  }
  ImGui::OpenPopup("Import Motion");
  center_next_window();
  ImGui::SetNextWindowSize(ImVec2(560, 520), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Import Motion", nullptr)) return;
  const Skeleton& skeleton = state.document->rig->skeleton;
  const BvhMotion& motion = *import.motion;
  ImGui::Text("%s: %d frames at %.0f fps, %zu joints", import.file.filename().string().c_str(),
              motion.frame_count, 1.0 / motion.frame_time, motion.joints.size());
  if (import.scene && import.clip >= 0) {
    const auto& clips = import.scene->animations;
    int picked = -1;
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##clip",
                          clip_label(clips[std::size_t(import.clip)], import.clip).c_str())) {
      for (int c = 0; c < int(clips.size()); ++c)
        if (ImGui::Selectable(clip_label(clips[std::size_t(c)], c).c_str(), c == import.clip))
          picked = c;
      ImGui::EndCombo();
    }
    if (picked >= 0 && picked != import.clip) choose_motion_clip(state, picked);
  }
  if (!import.plan_mismatch.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s", import.plan_mismatch.c_str());
    if (ImGui::Button("Retarget anyway")) force_motion_import(state);
  }
  if (import.preview) {
    const RetargetReport& r = import.preview->report;
    ImGui::Text(
        "Matched %zu of our %zu joints; bones within %.1f degrees of the capture's on "
        "average (%.1f at most)",
        import.preview->mapping.anchors.size(), skeleton.joints.size(), r.mean_bone_angle_deg,
        r.max_bone_angle_deg);
    for (const std::string& warning : undriven_warnings(*import.preview))
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s", warning.c_str());
    for (const std::string& note : import.preview->mapping.notes)
      ImGui::TextDisabled("%s", note.c_str());
  }
  if (!import.error.empty()) ImGui::TextColored(kErrorColor, "%s", import.error.c_str());
  const JointLabels* labels = import.preview ? &import.preview->target_labels : nullptr;
  if (ImGui::BeginTable(
          "mapping", 3,
          ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV,
          ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * (import.asking ? 2.4f : 1.4f)))) {
    ImGui::TableSetupColumn("Our joint");
    ImGui::TableSetupColumn("What it is");
    ImGui::TableSetupColumn("Follows");
    ImGui::TableHeadersRow();
    int change_joint = -1, change_source = -2;
    for (int j = 0; j < int(skeleton.joints.size()); ++j) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(skeleton.joints[std::size_t(j)].name.c_str());
      ImGui::TableNextColumn();
      if (labels && std::size_t(j) < labels->labels.size()) {
        const BodySide side = labels->sides[std::size_t(j)];
        ImGui::Text("%s%s%s", side == BodySide::kCenter ? "" : body_side_name(side),
                    side == BodySide::kCenter ? "" : " ",
                    joint_label_name(labels->labels[std::size_t(j)]));
      }
      ImGui::TableNextColumn();
      const int source = import.preview ? source_of(*import.preview, j) : -1;
      ImGui::PushID(j);
      ImGui::SetNextItemWidth(-1);
      if (ImGui::BeginCombo("##source", source >= 0
                                            ? motion.joints[std::size_t(source)].name.c_str()
                                            : "(stays with its parent)")) {
        if (ImGui::Selectable("(stays with its parent)", source < 0))
          change_joint = j, change_source = -1;
        for (int k = 0; k < int(motion.joints.size()); ++k)
          if (!motion.joints[std::size_t(k)].end_site &&
              ImGui::Selectable(motion.joints[std::size_t(k)].name.c_str(), k == source))
            change_joint = j, change_source = k;
        ImGui::EndCombo();
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
    if (change_joint >= 0) choose_motion_source(state, change_joint, change_source);
  }
  if (import.asking && state.document->animation) {
    const Document& document = *state.document;
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                       "The clip '%s' has %zu keys. Put the motion into a new clip, or replace "
                       "its keys?",
                       document.clips[std::size_t(document.active_clip)].name.c_str(),
                       document.animation->clip->key_count());
    if (ImGui::Button("Add as new clip", ImVec2(150, 0))) {
      if (apply_motion_import(state, MotionTarget::kNewClip)) ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Replace current clip", ImVec2(170, 0))) {
      if (apply_motion_import(state, MotionTarget::kReplace)) ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) cancel_motion_choice(state);
  } else {
    if (ImGui::Button("Apply", ImVec2(100, 0))) {
      if (apply_motion_import(state) && !import.dialog_open) ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) {
      import.dialog_open = false;
      ImGui::CloseCurrentPopup();
    }
  }
  ImGui::EndPopup();
}

}  // namespace a3d
