#include "app/gui/gltf_dialog.h"

#include "app/document/gltf_export.h"
#include "app/gui/widgets.h"
#include "engine/file_io.h"
#include "engine/lowercase.h"
#include "engine/stopwatch.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>

namespace a3d {

void open_gltf_dialog(AppState& state) {
  GltfExportSession& session = state.gltf_export;
  session.dialog_open = true;
  session.error.clear();
  session.result.clear();
  if (!state.document) return;
  const Document& document = *state.document;
  std::filesystem::path beside = document.file.project.empty()
                                     ? std::filesystem::absolute(document.mesh.file)
                                     : document.file.project;
  session.path = beside.replace_extension(".glb").string();
  session.include_clip = !document.clips.empty();
  // As the view stands it: a Z-up figure is turned so it stands in glTF's Y-up too.
  session.z_up = document.up_axis.axis == UpAxis::kZ;
}

bool export_document_gltf(AppState& state, const std::filesystem::path& file, bool include_clip,
                          bool z_up) {
  GltfExportSession& session = state.gltf_export;
  session.error.clear();
  session.result.clear();
  if (!state.document) {
    session.error = "No model to export: open one first.";
    state.log.error(session.error);
    return false;
  }
  const Document& document = *state.document;
  const std::string extension = lowercase_extension(file);
  if (extension != ".glb" && extension != ".gltf") {
    session.error = file.string() + ": a glTF file ends in .glb or .gltf";
    state.log.error(session.error);
    return false;
  }
  GltfExportInput input;
  input.mesh = &document.mesh.raw;
  input.mesh_name = document.mesh.file.stem().string();
  input.look = &document.mesh.look;
  input.z_up = z_up;
  const bool rigged =
      document.rig && document.rig->weights.vertices.size() == document.mesh.raw.positions.size();
  if (rigged) {
    input.skeleton = &document.rig->skeleton;
    input.weights = &document.rig->weights;
    if (include_clip)  // every clip, each an animation named as the Timeline lists it
      for (const DocumentClip& clip : document.clips)
        input.clips.push_back({clip.name, clip.clip.get()});
  }
  const Stopwatch watch;
  try {
    const GltfExportReport report = export_gltf(file, input);
    const double ms = watch.elapsed_ms();
    for (const auto& warning : report.warnings) state.log.warning(warning);
    char text[512];
    std::snprintf(text, sizeof text, "%s: %zu vertices, %zu joints, %zu animations, in %.1f ms",
                  file.string().c_str(), report.vertices, report.joints, report.animations, ms);
    session.result = text;
    state.log.info("Exported " + session.result);
    return true;
  } catch (const FileError& error) {
    session.error = "Cannot write " + file.string() + ": " + error.problem();
  } catch (const std::exception& error) {
    session.error = "Export failed: " + std::string(error.what());
  }
  state.log.error(session.error);
  return false;
}

void draw_gltf_dialog(AppState& state) {
  GltfExportSession& session = state.gltf_export;
  if (!session.dialog_open) return;
  if (!begin_fixed_width_dialog("Export glTF", 560)) return;
  const bool rigged = state.document && state.document->rig;
  const bool has_clip = rigged && !state.document->clips.empty();
  ImGui::SetNextItemWidth(420.0f);
  ImGui::InputText("File (.glb or .gltf)", &session.path);
  ImGui::TextDisabled(rigged ? "The mesh with normals, its skin (one node per joint) and:"
                             : "The mesh with normals (no rig to export yet).");
  ImGui::BeginDisabled(!has_clip);
  std::string clip_label = "Clips";
  if (has_clip) {
    const std::vector<DocumentClip>& clips = state.document->clips;
    clip_label = clips.size() == 1 ? "The clip " : std::to_string(clips.size()) + " clips: ";
    for (std::size_t c = 0; c < clips.size(); ++c)
      clip_label += (c ? ", " : "") + clips[c].name + " (" +
                    std::to_string(clips[c].clip->frame_count()) + " frames)";
  }
  bool include = has_clip && session.include_clip;
  if (ImGui::Checkbox(clip_label.c_str(), &include)) session.include_clip = include;
  ImGui::EndDisabled();
  int up = session.z_up ? 1 : 0;
  ImGui::TextUnformatted("The mesh's up axis:");
  ImGui::SameLine();
  ImGui::RadioButton("Y (kept)", &up, 0);
  ImGui::SameLine();
  ImGui::RadioButton("Z (turned to glTF's Y-up)", &up, 1);
  session.z_up = up == 1;
  if (!session.error.empty()) {
    ImGui::PushTextWrapPos(540.0f);
    ImGui::TextColored(kErrorColor, "%s", session.error.c_str());
    ImGui::PopTextWrapPos();
  }
  if (!session.result.empty()) {
    ImGui::PushTextWrapPos(540.0f);
    ImGui::TextColored(ImVec4(0.55f, 0.85f, 0.55f, 1.0f), "Exported %s", session.result.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Separator();
  if (ImGui::Button("Export", ImVec2(120, 0)))
    export_document_gltf(state, session.path, session.include_clip, session.z_up);
  ImGui::SameLine();
  dialog_close_button(session.dialog_open);
  ImGui::EndPopup();
}

}  // namespace a3d
