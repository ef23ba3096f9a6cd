#include "app/gui/parts_panel.h"

#include "app/gui/application.h"
#include "app/gui/widgets.h"
#include "engine/mesh.h"
#include "engine/mesh_cleanup.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace a3d {
namespace {

bool same_rule(const PartRoleParams& a, const PartRoleParams& b) {
  return a.body == b.body && a.accessory_volume == b.accessory_volume;
}

int part_count(const Document& document) {
  return document.parts ? int(document.parts->model.parts.parts.size()) : 0;
}

// The surface as the viewport draws it: posed by the clip, or at rest.
const std::vector<glm::vec3>& shown_positions(const AppState& state) {
  const Document& document = *state.document;
  if (!state.edit_rest_pose && document.animation && !document.animation->posed_positions.empty())
    return document.animation->posed_positions;
  return document.mesh.raw.positions;
}

std::string role_counts(const PartRoles& roles) {
  std::string text;
  for (PartRole role : {PartRole::kBody, PartRole::kAccessory, PartRole::kProp}) {
    const auto n = std::count(roles.roles.begin(), roles.roles.end(), role);
    if (n == 0) continue;
    const char* name = role == PartRole::kBody   ? "body"
                       : role == PartRole::kProp ? (n == 1 ? "prop" : "props")
                       : n == 1                  ? "accessory"
                                                 : "accessories";
    text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  }
  return text;
}

ImVec4 role_color(PartRole role) {
  switch (role) {
    case PartRole::kBody:
      return ImVec4(0.90f, 0.92f, 0.95f, 1.0f);
    case PartRole::kAccessory:
      return ImVec4(0.62f, 0.78f, 0.92f, 1.0f);
    case PartRole::kProp:
      return ImVec4(0.86f, 0.74f, 0.96f, 1.0f);
  }
  return ImVec4(1, 1, 1, 1);
}

// The body the checkboxes show: the user's list, or the automatic rule's body parts.
std::vector<int> shown_body(const AppState& state, const DocumentParts& parts) {
  if (!state.rig_params.body_parts.empty()) return state.rig_params.body_parts;
  std::vector<int> body;
  for (std::size_t p = 0; p < parts.model.roles.roles.size(); ++p)
    if (parts.model.roles.roles[p] == PartRole::kBody) body.push_back(int(p));
  return body;
}

void text_right_aligned(const char* text) {
  const float width = ImGui::CalcTextSize(text).x;
  const float room = ImGui::GetContentRegionAvail().x;
  if (room > width) ImGui::SetCursorPosX(ImGui::GetCursorPosX() + room - width);
  ImGui::TextUnformatted(text);
}

// The width the list needs to show every column whole: each column's widest cell or header,
// its padding, and the vertical scroll bar where the rows scroll.
float list_width(const AppState& state, const DocumentParts& parts, bool bones) {
  const int count = int(parts.model.parts.parts.size());
  auto text = [](const std::string& t) { return ImGui::CalcTextSize(t.c_str()).x; };
  float role = text("Role"), shape = text("Shape"), follows = text("Follows");
  for (int p = 0; p < count; ++p) {
    role = std::max(role, text(part_role_name(parts.model.roles.roles[std::size_t(p)])));
    shape = std::max(shape, text(part_shape_name(parts.model.shapes[std::size_t(p)].kind)));
    if (bones) follows = std::max(follows, text(part_bone(*state.document, p)));
  }
  std::size_t most_faces = 0;
  for (const MeshPart& part : parts.model.parts.parts)
    most_faces = std::max(most_faces, part.triangles.size());
  const float cells = std::max(text("Body"), ImGui::GetFrameHeight()) +
                      std::max(text("#"), text(std::to_string(count - 1))) + role +
                      std::max(text("Faces"), text(std::to_string(most_faces))) + shape +
                      (bones ? follows : 0.0f);
  const ImGuiStyle& style = ImGui::GetStyle();
  return cells + float(bones ? 6 : 5) * 2.0f * style.CellPadding.x +
         (count > 12 ? style.ScrollbarSize : 0.0f);
}

void part_tooltip(const Document& document, const DocumentParts& parts, int p) {
  const MeshPart& part = parts.model.parts.parts[std::size_t(p)];
  const PartRole role = parts.model.roles.roles[std::size_t(p)];
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 24.0f);
  ImGui::Text("Part %d: %s", p, part_role_name(role));
  ImGui::TextUnformatted(parts.model.roles.reasons[std::size_t(p)].c_str());
  ImGui::TextDisabled("%zu faces, %zu vertices, %s, %s", part.triangles.size(), part.vertices,
                      part.closed() ? "closed" : "open",
                      part_shape_name(parts.model.shapes[std::size_t(p)].kind));
  const std::string bone = part_bone(document, p);
  if (!bone.empty() && role == PartRole::kAccessory)
    ImGui::TextDisabled("Follows the skin under it, mostly %s", bone.c_str());
  else if (!bone.empty())
    ImGui::TextDisabled("Moves rigidly with %s", bone.c_str());
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

}  // namespace

DocumentParts find_document_parts(const RawMesh& mesh, const PartRoleParams& params,
                                  const Progress& progress) {
  DocumentParts out;
  out.params = params;
  // As `animate3d info` and the rig number them: the parts of the clean mesh.
  const CleanMesh clean = clean_mesh(mesh);
  progress.step(0.1f);
  out.model = find_model_parts(clean.mesh, params, kContactResolution, progress.sub(0.1f, 1.0f));
  // Triangles sharing a corner share a part, so a file triangle's part is its corners' (which
  // also places the faces clean-up dropped: a card's second side, a sliver).
  std::vector<int> part_of_vertex(clean.mesh.positions.size(), -1);
  for (std::size_t t = 0; t < clean.mesh.triangles.size(); ++t)
    for (const int v : clean.mesh.triangles[t])
      part_of_vertex[std::size_t(v)] = out.model.parts.part_of_triangle[t];
  out.part_of_triangle.assign(mesh.triangles.size(), -1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (const int corner : mesh.triangles[t]) {
      const int v = corner >= 0 && std::size_t(corner) < clean.vertex_of.size()
                        ? clean.vertex_of[std::size_t(corner)]
                        : -1;
      if (v >= 0 && part_of_vertex[std::size_t(v)] >= 0) {
        out.part_of_triangle[t] = part_of_vertex[std::size_t(v)];
        break;
      }
    }
  out.faces.resize(out.model.parts.parts.size());
  const std::vector<int> face_of = trimesh_face_of(mesh);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (face_of[t] >= 0 && out.part_of_triangle[t] >= 0)
      out.faces[std::size_t(out.part_of_triangle[t])].push_back(face_of[t]);
  progress.step(1.0f);
  return out;
}

PartRoleParams wanted_part_roles(const AppState& state) {
  PartRoleParams params;
  params.accessory_volume = state.rig_params.accessory_volume;
  params.body = state.rig_params.body_parts;
  return params;
}

bool parts_busy(const AppState& state) {
  return state.parts.worker.running() || state.parts.shared != nullptr;
}

bool parts_current(const AppState& state) {
  return state.document && state.document->parts &&
         same_rule(state.document->parts->params, wanted_part_roles(state));
}

void update_document_parts(AppState& state) {
  PartsSession& session = state.parts;
  if (session.worker.finished()) {
    session.worker.join();
    const std::shared_ptr<PartsSession::Shared> shared = std::exchange(session.shared, nullptr);
    if (shared && !shared->cancelled && state.document &&
        session.document_revision == state.document_revision) {
      if (shared->parts) {
        state.document->parts = std::move(shared->parts);
      } else {
        session.error = shared->error;
        state.log.error("Cannot find the parts: " + session.error);
      }
    }
  }
  if (session.seen_revision != state.document_revision) {
    // Another model: its parts are other parts.
    session.seen_revision = state.document_revision;
    state.rig_params.body_parts.clear();
    session.error.clear();
    session.list_hovered = session.viewport_hovered = session.script_hovered = -1;
  }
  if (!state.document) return;
  if (session.worker.running()) {
    // A job for another model stops; one for another rule finishes, then the next starts.
    if (session.document_revision != state.document_revision) session.worker.request_cancel();
    return;
  }
  const PartRoleParams wanted = wanted_part_roles(state);
  if (parts_current(state)) return;
  if (!session.error.empty() && session.document_revision == state.document_revision &&
      same_rule(session.params, wanted))
    return;  // it failed for this rule; a change of rule tries again
  session.error.clear();
  session.shared = std::make_shared<PartsSession::Shared>();
  session.document_revision = state.document_revision;
  session.params = wanted;
  // The worker gets its own copy of the mesh: the user may open another file meanwhile.
  session.worker.start([shared = session.shared, mesh = state.document->mesh.raw,
                        params = wanted](const std::atomic<bool>& cancel) {
    try {
      Progress progress;
      progress.cancel_requested = &cancel;
      shared->parts = find_document_parts(mesh, params, progress);
    } catch (const Cancelled&) {
      shared->cancelled = true;
    } catch (const std::exception& error) {
      shared->error = error.what();
    }
  });
}

bool set_body_parts(AppState& state, std::vector<int> parts) {
  if (!state.document) {
    state.log.error("Cannot choose the body: no model is open");
    return false;
  }
  if (!state.document->parts) {
    state.log.error("Cannot choose the body: the model's parts are still being found");
    return false;
  }
  std::sort(parts.begin(), parts.end());
  parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
  const int count = part_count(*state.document);
  for (const int p : parts)
    if (p < 0 || p >= count) {
      state.log.error("Cannot choose the body: there is no part " + std::to_string(p) +
                      " (the model has " + std::to_string(count) +
                      (count == 1 ? " part" : " parts") + ", numbered from 0)");
      return false;
    }
  state.rig_params.body_parts = std::move(parts);
  return true;
}

bool set_part_in_body(AppState& state, int part, bool in_body) {
  if (!state.document || !state.document->parts) return set_body_parts(state, {part});
  std::vector<int> body = shown_body(state, *state.document->parts);
  const auto at = std::lower_bound(body.begin(), body.end(), part);
  const bool was = at != body.end() && *at == part;
  if (in_body && !was) body.insert(at, part);
  if (!in_body && was) body.erase(at);
  if (body.empty()) {
    state.log.error("Cannot take part " + std::to_string(part) +
                    " out of the body: it is its only part");
    return false;
  }
  return set_body_parts(state, std::move(body));
}

int highlighted_part(const AppState& state) {
  const PartsSession& session = state.parts;
  const int part = session.script_hovered >= 0 ? session.script_hovered
                   : session.list_hovered >= 0 ? session.list_hovered
                                               : session.viewport_hovered;
  return state.document && part < part_count(*state.document) ? part : -1;
}

std::string part_bone(const Document& document, int part) {
  if (!document.rig || document.part_joints_serial != document.skeleton_serial) return {};
  const std::vector<int>& joints = document.rig->part_joints;
  if (part < 0 || std::size_t(part) >= joints.size()) return {};
  const int joint = joints[std::size_t(part)];
  const std::vector<Joint>& skeleton = document.rig->skeleton.joints;
  return joint >= 0 && std::size_t(joint) < skeleton.size() ? skeleton[std::size_t(joint)].name
                                                            : std::string();
}

void hover_viewport_part(AppState& state, const ScreenProjector& projector, glm::vec2 pointer,
                         bool resting) {
  PartsSession& session = state.parts;
  int part = -1;
  if (resting && state.document && part_count(*state.document) > 1) {
    const DocumentParts& parts = *state.document->parts;
    const int triangle = pick_triangle(projector, shown_positions(state),
                                       state.document->mesh.raw.triangles, pointer);
    if (triangle >= 0) part = parts.part_of_triangle[std::size_t(triangle)];
  }
  if (part != session.viewport_hovered) {
    session.viewport_hovered = part;
    note_change(state.frame_pacer);  // the highlight follows on the next frame
  }
  if (part < 0) return;
  const DocumentParts& parts = *state.document->parts;
  ImGui::BeginTooltip();
  ImGui::TextUnformatted(("Part " + std::to_string(part) + ": " +
                          part_role_name(parts.model.roles.roles[std::size_t(part)]))
                             .c_str());
  if (const std::string bone = part_bone(*state.document, part); !bone.empty())
    ImGui::TextDisabled("follows %s", bone.c_str());
  ImGui::EndTooltip();
}

namespace {

// The list; returns the part whose row is under the pointer, or -1.
int draw_parts_list(AppState& state) {
  PartsSession& session = state.parts;
  int hovered = -1;
  const Document& document = *state.document;
  if (!document.parts) {
    if (!session.error.empty())
      ImGui::TextColored(kErrorColor, "%s", session.error.c_str());
    else
      ImGui::TextDisabled("Finding the parts...");
  } else if (part_count(document) == 1) {
    ImGui::TextDisabled("One part: the whole model is the body.");
  } else {
    const DocumentParts& parts = *document.parts;
    const int count = part_count(document);
    const bool automatic = state.rig_params.body_parts.empty();
    const bool running = rig_running(state);
    ImGui::Text("%d parts: %s", count, role_counts(parts.model.roles).c_str());
    ImGui::TextDisabled(automatic ? "Body: automatic" : "Body: as ticked");
    if (!parts_current(state)) {
      ImGui::SameLine();
      ImGui::TextDisabled("(updating roles)");
    }
    const char* reset = "Automatic";
    ImGui::SameLine(ImGui::GetContentRegionAvail().x + ImGui::GetCursorStartPos().x -
                    ImGui::CalcTextSize(reset).x - 2.0f * ImGui::GetStyle().FramePadding.x);
    ImGui::BeginDisabled(automatic || running);
    if (ImGui::SmallButton(reset)) set_body_parts(state, {});
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
      ImGui::BeginTooltip();
      ImGui::TextUnformatted("Let the rig choose the body again");
      ImGui::EndTooltip();
    }

    const std::vector<int> body = shown_body(state, parts);
    bool bones = false;
    for (int p = 0; p < count; ++p) bones = bones || !part_bone(document, p).empty();
    // Compact cells, so that six columns fit the panel's width.
    ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(4.0f, 1.0f));
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(ImGui::GetStyle().FramePadding.x, 1.0f));
    const float row_height = ImGui::GetFrameHeight() + 2.0f;
    const int shown_rows = std::min(count, 12);
    const bool scroll_y = count > shown_rows;
    // Columns keep their width; where the panel is narrower, the list scrolls sideways.
    const bool scroll_x = list_width(state, parts, bones) > ImGui::GetContentRegionAvail().x;
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit |
                                  (scroll_y ? ImGuiTableFlags_ScrollY : 0) |
                                  (scroll_x ? ImGuiTableFlags_ScrollX : 0);
    const ImVec2 size(0.0f, scroll_x || scroll_y
                                ? row_height * float(shown_rows + 1) +
                                      (scroll_x ? ImGui::GetStyle().ScrollbarSize : 0.0f)
                                : 0.0f);
    if (ImGui::BeginTable("parts", bones ? 6 : 5, flags, size)) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("Body");
      ImGui::TableSetupColumn("#");
      ImGui::TableSetupColumn("Role");
      ImGui::TableSetupColumn("Faces");
      ImGui::TableSetupColumn("Shape", bones ? 0 : ImGuiTableColumnFlags_WidthStretch);
      if (bones) ImGui::TableSetupColumn("Follows", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableHeadersRow();
      const float header_bottom = ImGui::GetItemRectMax().y;  // the rows scroll under it
      const int highlighted = highlighted_part(state);
      for (int p = 0; p < count; ++p) {
        ImGui::PushID(p);
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        const bool is_body = std::binary_search(body.begin(), body.end(), p);
        bool ticked = is_body;
        // The body needs a part: the last one ticked stays.
        ImGui::BeginDisabled(running || (is_body && body.size() == 1));
        if (ImGui::Checkbox("##body", &ticked)) set_part_in_body(state, p, ticked);
        ImGui::EndDisabled();
        ImGui::TableNextColumn();
        char number[16];
        std::snprintf(number, sizeof number, "%d", p);
        ImGui::Selectable(
            number, p == highlighted,
            ImGuiSelectableFlags_SpanAllColumns | ImGuiSelectableFlags_AllowItemOverlap);
        // The whole row, not only this cell (the rectangle unclipped), nor under the header.
        if (ImGui::IsWindowHovered() && ImGui::GetIO().MousePos.y >= header_bottom &&
            ImGui::IsMouseHoveringRect(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), false))
          hovered = p;
        ImGui::TableNextColumn();
        const PartRole role = parts.model.roles.roles[std::size_t(p)];
        ImGui::TextColored(role_color(role), "%s", part_role_name(role));
        ImGui::TableNextColumn();
        char faces[24];
        std::snprintf(faces, sizeof faces, "%zu",
                      parts.model.parts.parts[std::size_t(p)].triangles.size());
        text_right_aligned(faces);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(part_shape_name(parts.model.shapes[std::size_t(p)].kind));
        if (bones) {
          ImGui::TableNextColumn();
          ImGui::TextUnformatted(part_bone(document, p).c_str());  // none for the body
        }
        ImGui::PopID();
      }
      ImGui::EndTable();
    }
    ImGui::PopStyleVar(2);
    if (hovered >= 0) part_tooltip(document, parts, hovered);
  }
  return hovered;
}

}  // namespace

void draw_parts_section(AppState& state) {
  PartsSession& session = state.parts;
  int hovered = -1;
  if (state.document) {
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    if (ImGui::CollapsingHeader("Parts")) hovered = draw_parts_list(state);
  }
  if (hovered != session.list_hovered) {
    session.list_hovered = hovered;
    note_change(state.frame_pacer);
  }
}

}  // namespace a3d
