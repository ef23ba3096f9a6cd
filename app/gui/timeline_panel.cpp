#include "app/gui/timeline_panel.h"

#include "app/gui/application.h"
#include "app/gui/clip_list.h"
#include "app/gui/shortcuts.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace a3d {
namespace {

// Whole-frame tick spacing of 1, 2 or 5 times a power of ten, wide enough for its labels.
int ruler_step(float pixels_per_frame, float label_width) {
  for (int power = 1;; power *= 10) {
    for (const int mantissa : {1, 2, 5}) {
      if (float(mantissa * power) * pixels_per_frame >= label_width) return mantissa * power;
    }
    if (power > 1000000) return power;
  }
}

void draw_key_diamond(ImDrawList* draw, ImVec2 center, float radius, ImU32 fill, ImU32 outline) {
  const ImVec2 points[4] = {{center.x, center.y - radius},
                            {center.x + radius, center.y},
                            {center.x, center.y + radius},
                            {center.x - radius, center.y}};
  draw->AddConvexPolyFilled(points, 4, fill);
  draw->AddPolyline(points, 4, outline, ImDrawFlags_Closed, 1.0f);
}

// The frame ruler: ticks and labels from the first to the last frame, the keys below them,
// the current frame as a line. Clicking or dragging on it scrubs (and pauses).
// The dope sheet's rows below the frame numbers: a summary of every track, then one row per
// animated joint (Blender's dope sheet), the selected joint's highlighted.
struct DopeSheetRow {
  std::string label;
  int joint;  // -1: the summary
  std::vector<int> keys;
};

std::vector<DopeSheetRow> dope_sheet_rows(const Document& document, const Animation& animation) {
  std::vector<DopeSheetRow> rows{{"Summary", -1, animation_key_frames(document, -1)}};
  for (std::size_t t = 0; t < animation.clip->tracks.size(); ++t) {
    const int joint =
        t < animation.bound.joint_of_track.size() ? animation.bound.joint_of_track[t] : -1;
    if (joint < 0) continue;  // a track for a joint this skeleton lacks moves nothing
    rows.push_back({animation.clip->tracks[t].joint, joint, animation_key_frames(document, joint)});
  }
  return rows;
}

void draw_frame_ruler(AppState& state, const Animation& animation) {
  const Clip& clip = *animation.clip;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 size(std::max(avail.x, 50.0f), std::max(avail.y - 2.0f, 44.0f));
  ImGui::InvisibleButton("ruler", size);
  const float label_band = ImGui::GetTextLineHeight() + 4.0f;
  const float names = std::min(120.0f, size.x * 0.2f);  // the rows' joint names
  const float pad = 14.0f;                              // room for the first and last labels
  const float left = origin.x + names + pad, right = origin.x + size.x - pad;
  const double span = std::max(clip.last_frame - clip.first_frame, 1);
  auto x_of = [&](double frame) {
    return left + float((frame - clip.first_frame) / span) * (right - left);
  };
  const bool ruler_hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double pointer_frame =
      std::round(clip.first_frame + double((mouse.x - left) / (right - left)) * span);

  const std::vector<DopeSheetRow> rows = dope_sheet_rows(*state.document, animation);
  const float row_height = ImGui::GetTextLineHeight() + 3.0f;
  const int visible_rows = std::max(1, int((size.y - label_band) / row_height));
  const int most_first = std::max(0, int(rows.size()) - visible_rows);
  if (ruler_hovered && ImGui::GetIO().MouseWheel != 0.0f)
    state.timeline_first_row -= int(ImGui::GetIO().MouseWheel);
  // The selected joint's row is kept in view.
  for (int r = 0; r < int(rows.size()); ++r)
    if (rows[std::size_t(r)].joint >= 0 && rows[std::size_t(r)].joint == state.selected_joint &&
        ImGui::IsItemHovered() == false) {
      if (r < state.timeline_first_row + 1) state.timeline_first_row = std::max(0, r - 1);
      if (r >= state.timeline_first_row + visible_rows)
        state.timeline_first_row = r - visible_rows + 1;
    }
  state.timeline_first_row = std::clamp(state.timeline_first_row, 0, most_first);
  auto row_y = [&](int r) {
    return origin.y + label_band + float(r - state.timeline_first_row) * row_height;
  };
  const int pointer_row =
      state.timeline_first_row + int(std::floor((mouse.y - origin.y - label_band) / row_height));
  const bool on_row =
      mouse.y > origin.y + label_band && pointer_row >= 0 && pointer_row < int(rows.size());

  // Pressing on a key drags it in time (that row's joint, or every track's for the summary);
  // pressing a row's name selects its joint; pressing elsewhere scrubs.
  if (ImGui::IsItemActivated()) {
    state.dragged_key = -1;
    if (on_row && mouse.x < origin.x + names) {
      if (rows[std::size_t(pointer_row)].joint >= 0)
        select_joint(state, rows[std::size_t(pointer_row)].joint);
    } else if (on_row) {
      for (const int key : rows[std::size_t(pointer_row)].keys)
        if (std::abs(mouse.x - x_of(key)) <= 6.0f) {
          state.dragged_key = key;
          state.dragged_key_joint = rows[std::size_t(pointer_row)].joint;
        }
    }
  }
  const int drag_target =
      int(std::clamp(pointer_frame, double(clip.first_frame), double(clip.last_frame)));
  const bool pressed_names =
      ImGui::IsItemActive() && ImGui::GetIO().MouseClickedPos[0].x < origin.x + names;
  if (ImGui::IsItemActive() && state.dragged_key < 0 && !pressed_names) {
    set_playing(state, false);
    set_playback_frame(state, pointer_frame);  // whole frames, as Blender scrubs
  }
  if (ImGui::IsItemDeactivated() && state.dragged_key >= 0) {
    if (drag_target != state.dragged_key)
      move_key(state, state.dragged_key, drag_target, state.dragged_key_joint);
    state.dragged_key = -1;
  }
  if (ruler_hovered) handle_shortcuts(state, KeyContext::kTimeline);

  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  draw->AddRectFilled(origin, end, ImGui::GetColorU32(ImVec4(0.12f, 0.125f, 0.135f, 1.0f)), 3.0f);
  draw->AddRectFilled(origin, ImVec2(end.x, origin.y + label_band),
                      ImGui::GetColorU32(ImVec4(0.10f, 0.105f, 0.115f, 1.0f)), 3.0f);
  const float pixels_per_frame = (right - left) / float(span);
  const int step = ruler_step(pixels_per_frame, ImGui::CalcTextSize("0000").x + 10.0f);
  const ImU32 major = ImGui::GetColorU32(ImVec4(0.45f, 0.46f, 0.50f, 1.0f));
  const ImU32 minor = ImGui::GetColorU32(ImVec4(0.25f, 0.26f, 0.28f, 1.0f));
  const ImU32 label = ImGui::GetColorU32(kMutedColor);
  if (pixels_per_frame >= 5.0f) {
    for (int f = clip.first_frame; f <= clip.last_frame; ++f)
      draw->AddLine(ImVec2(x_of(f), origin.y + label_band), ImVec2(x_of(f), end.y), minor);
  }
  // Labels at multiples of the step, plus the range's own ends.
  std::vector<int> labelled;
  for (int f = (clip.first_frame / step) * step; f <= clip.last_frame; f += step)
    if (f >= clip.first_frame) labelled.push_back(f);
  if (labelled.empty() || labelled.front() != clip.first_frame)
    labelled.insert(labelled.begin(), clip.first_frame);
  if (labelled.back() != clip.last_frame) labelled.push_back(clip.last_frame);
  // The playhead's number covers the labels it would overlap.
  const float head_x =
      x_of(std::clamp(animation.frame, double(clip.first_frame), double(clip.last_frame)));
  const float head_half = ImGui::CalcTextSize(frame_label(animation).c_str()).x * 0.5f + 5.0f;
  float last_label_end = -1e9f;
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    const int f = labelled[i];
    const std::string text = std::to_string(f);
    const float width = ImGui::CalcTextSize(text.c_str()).x;
    const float x = x_of(f);
    draw->AddLine(ImVec2(x, origin.y + label_band - 4.0f), ImVec2(x, end.y), major);
    // A range end crowding a regular label wins the place; the regular one is left out.
    const bool crowds_next = i + 1 < labelled.size() && labelled[i + 1] == clip.last_frame &&
                             x_of(clip.last_frame) - x < width + 8.0f;
    if (x - width * 0.5f < last_label_end + 6.0f || (crowds_next && f != clip.first_frame) ||
        std::abs(x - head_x) < head_half + width * 0.5f + 2.0f)
      continue;
    draw->AddText(ImVec2(x - width * 0.5f, origin.y + 2.0f), label, text.c_str());
    last_label_end = x + width * 0.5f;
  }

  // The rows: names at the left, keys as diamonds (the selected joint's row highlighted, the
  // summary's keys paler), the key being dragged shown where it would land.
  const ImU32 name_color = ImGui::GetColorU32(kMutedColor);
  draw->PushClipRect(ImVec2(origin.x, origin.y + label_band), end, true);
  for (int r = state.timeline_first_row;
       r < int(rows.size()) && r < state.timeline_first_row + visible_rows + 1; ++r) {
    const DopeSheetRow& row = rows[std::size_t(r)];
    const float y = row_y(r);
    const bool selected = row.joint >= 0 && row.joint == state.selected_joint;
    if (selected)
      draw->AddRectFilled(ImVec2(origin.x, y), ImVec2(end.x, y + row_height),
                          ImGui::GetColorU32(ImVec4(0.24f, 0.33f, 0.46f, 0.45f)));
    else if (r % 2 == 1)
      draw->AddRectFilled(ImVec2(origin.x, y), ImVec2(end.x, y + row_height),
                          ImGui::GetColorU32(ImVec4(1.0f, 1.0f, 1.0f, 0.025f)));
    draw->PushClipRect(ImVec2(origin.x, y), ImVec2(origin.x + names - 4.0f, y + row_height), true);
    draw->AddText(ImVec2(origin.x + 6.0f, y + 1.0f),
                  selected ? IM_COL32(255, 255, 255, 255) : name_color, row.label.c_str());
    draw->PopClipRect();
    const float radius = std::clamp(row_height * 0.32f, 3.5f, 6.0f);
    const ImU32 fill = row.joint < 0 ? ImGui::GetColorU32(ImVec4(0.80f, 0.80f, 0.82f, 0.9f))
                       : selected    ? ImGui::GetColorU32(ImVec4(0.95f, 0.78f, 0.30f, 1.0f))
                                     : ImGui::GetColorU32(ImVec4(0.72f, 0.74f, 0.78f, 1.0f));
    for (const int key : row.keys) {
      if (state.dragged_key == key && state.dragged_key_joint == row.joint && ImGui::IsItemActive())
        continue;
      draw_key_diamond(draw, ImVec2(x_of(key), y + row_height * 0.5f), radius, fill,
                       ImGui::GetColorU32(ImVec4(0.05f, 0.05f, 0.05f, 1.0f)));
    }
    if (state.dragged_key >= 0 && state.dragged_key_joint == row.joint && ImGui::IsItemActive())
      draw_key_diamond(draw, ImVec2(x_of(drag_target), y + row_height * 0.5f), radius + 1.0f,
                       ImGui::GetColorU32(ImVec4(1.0f, 0.9f, 0.5f, 0.8f)),
                       ImGui::GetColorU32(ImVec4(1.0f, 1.0f, 1.0f, 0.9f)));
  }
  draw->PopClipRect();
  draw->AddLine(ImVec2(origin.x + names, origin.y), ImVec2(origin.x + names, end.y), minor);
  if (most_first > 0) {  // more rows than fit: say where the view is
    char where[48];
    std::snprintf(where, sizeof where, "%d-%d of %zu", state.timeline_first_row + 1,
                  std::min(state.timeline_first_row + visible_rows, int(rows.size())), rows.size());
    draw->AddText(ImVec2(origin.x + 6.0f, origin.y + 2.0f), name_color, where);
  }

  // The current frame: a blue line with its number on top, as Blender draws the playhead.
  const float x = head_x;
  const ImU32 head = ImGui::GetColorU32(ImVec4(0.28f, 0.52f, 0.92f, 1.0f));
  draw->AddLine(ImVec2(x, origin.y), ImVec2(x, end.y), head, 2.0f);
  const std::string current = frame_label(animation);
  const ImVec2 text_size = ImGui::CalcTextSize(current.c_str());
  const ImVec2 box_min(x - text_size.x * 0.5f - 5.0f, origin.y);
  draw->AddRectFilled(box_min, ImVec2(box_min.x + text_size.x + 10.0f, origin.y + label_band), head,
                      3.0f);
  draw->AddText(ImVec2(box_min.x + 5.0f, origin.y + 2.0f), IM_COL32(255, 255, 255, 255),
                current.c_str());
}

}  // namespace

std::string frame_label(const Animation& animation) {
  char text[32];
  const double frame = animation.frame;
  if (animation.playing || std::abs(frame - std::round(frame)) < 0.005)
    std::snprintf(text, sizeof text, "%d",
                  int(animation.playing ? std::floor(frame + 1e-9) : std::round(frame)));
  else
    std::snprintf(text, sizeof text, "%.2f", frame);
  return text;
}

// The document's clips as a row of tabs: the highlighted one plays and takes keys; a click
// switches, a double click (or Rename) names it. Each change is an undoable edit.
void draw_clip_bar(AppState& state) {
  Document& document = *state.document;
  int picked = -1;
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Clips:");
  for (int c = 0; c < int(document.clips.size()); ++c) {
    ImGui::SameLine();
    ImGui::PushID(c);
    if (c == state.renaming_clip) {
      ImGui::SetNextItemWidth(160.0f);
      if (ImGui::IsWindowAppearing() || !ImGui::IsAnyItemActive()) ImGui::SetKeyboardFocusHere();
      if (ImGui::InputText(
              "##name", &state.clip_name_buffer,
              ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll)) {
        rename_clip(state, c, state.clip_name_buffer);
        state.renaming_clip = -1;
      } else if (ImGui::IsKeyPressed(ImGuiKey_Escape)) {
        state.renaming_clip = -1;
      }
    } else {
      const DocumentClip& clip = document.clips[std::size_t(c)];
      const std::string label = clip.name + " (" + std::to_string(clip.clip->frame_count()) + ")";
      if (ImGui::Selectable(label.c_str(), c == document.active_clip,
                            ImGuiSelectableFlags_AllowDoubleClick,
                            ImVec2(ImGui::CalcTextSize(label.c_str()).x + 8.0f, 0.0f))) {
        picked = c;
        if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
          state.renaming_clip = c;
          state.clip_name_buffer = clip.name;
        }
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s: frames %d-%d at %g fps, %zu keys%s%s", clip.name.c_str(),
                          clip.clip->first_frame, clip.clip->last_frame, clip.clip->frame_rate,
                          clip.clip->key_count(), clip.file.empty() ? "" : ", from ",
                          clip.file.empty() ? "" : clip.file.filename().string().c_str());
    }
    ImGui::PopID();
  }
  const int active = document.active_clip;
  ImGui::SameLine(0.0f, 16.0f);
  if (ImGui::SmallButton("New"))
    add_clip(state, {"clip", std::make_shared<Clip>(), {}}, "New clip");
  tooltip("An empty clip (24 fps, frames 1-48) beside the others; the clip before keeps its keys.");
  ImGui::BeginDisabled(active < 0);
  ImGui::SameLine();
  if (ImGui::SmallButton("Rename") && active >= 0) {
    state.renaming_clip = active;
    state.clip_name_buffer = document.clips[std::size_t(active)].name;
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("Duplicate") && active >= 0) duplicate_clip(state, active);
  ImGui::SameLine();
  if (ImGui::SmallButton("Delete") && active >= 0) delete_clip(state, active);
  tooltip("Every clip is saved with the project and exported as a glTF animation. Ctrl+Z undoes.");
  ImGui::EndDisabled();
  if (picked >= 0 && picked != document.active_clip) switch_clip(state, picked);
}

void draw_timeline(AppState& state, const Rect& rect) {
  if (begin_panel("Timeline", rect, ImGuiWindowFlags_NoScrollbar)) {
    if (!state.document || !state.document->animation) {
      ImGui::PushStyleColor(ImGuiCol_Text, kMutedColor);
      if (state.document && state.document->rig)
        ImGui::TextWrapped(
            "No clip yet. Select a joint, turn it with the gizmo's rings (or type its angles in "
            "the Outliner) and press I: the first key starts a clip of 48 frames at 24 fps. Or "
            "drop an .a3d clip here.");
      else
        ImGui::TextWrapped(
            "No animation. Rig the model (Pipeline panel), or open it with --skel, --weights "
            "and --anim, or drop an .a3d clip on a rigged model: its frames, keys and playback "
            "are shown here.");
      ImGui::PopStyleColor();
    } else {
      draw_clip_bar(state);
      if (!state.document->animation) {
        ImGui::End();
        return;
      }
      Animation& animation = *state.document->animation;
      const Clip& clip = *animation.clip;
      if (ImGui::Button(animation.playing ? "Pause" : "Play", ImVec2(70, 0)))
        set_playing(state, !animation.playing);
      tooltip("Space plays and pauses. Left/Right: one frame; Up/Down: next/previous key.");
      ImGui::SameLine();
      ImGui::Checkbox("Loop", &animation.loop);
      ImGui::SameLine();
      int method = animation.method == SkinningMethod::kDualQuaternion ? 1 : 0;
      const char* methods[] = {"Linear blend", "Dual quaternion"};
      ImGui::SetNextItemWidth(ImGui::CalcTextSize("Dual quaternion").x + 40.0f);
      if (ImGui::Combo("Skinning", &method, methods, 2))
        set_skinning_method(
            state, method == 1 ? SkinningMethod::kDualQuaternion : SkinningMethod::kLinear);
      tooltip(
          "Linear blend is fast but thins twisting joints; dual quaternions keep their volume.");
      ImGui::SameLine();
      ImGui::Text("frame %s / %d", frame_label(animation).c_str(), clip.last_frame);
      ImGui::SameLine();
      ImGui::TextDisabled(
          "range %d-%d, %g fps, %s", clip.first_frame, clip.last_frame, clip.frame_rate,
          animation.file.empty() ? "made here" : animation.file.filename().string().c_str());
      const RigResult& rig = *state.document->rig;
      if (state.selected_joint >= 0 && state.selected_joint < int(rig.skeleton.joints.size())) {
        ImGui::SameLine();
        const std::string& name = rig.skeleton.joints[std::size_t(state.selected_joint)].name;
        if (animation_key_frames(*state.document, state.selected_joint).empty())
          ImGui::TextColored(kMutedColor, "  %s: no keys", name.c_str());
        else
          ImGui::TextColored(ImVec4(0.95f, 0.78f, 0.30f, 1.0f), "  keys of %s", name.c_str());
      }
      draw_frame_ruler(state, animation);
    }
  }
  ImGui::End();
}

}  // namespace a3d
