// The Parts list in the Pipeline panel: the open mesh's parts as the rig sees them (numbered as
// `animate3d info --json` lists them) with their roles, a "body" checkbox per part that sets
// the body list the next rig uses (as `animate3d rig --body` does), and the part under the
// pointer, in the list or on the surface, highlighted in the viewport.
//
// The parts are found on a worker thread (clean-up, parts, shapes, contacts and roles take tens
// of milliseconds on a large mesh) when a mesh is opened and whenever the body list changes,
// never while a frame is drawn.
#pragma once

#include "app/gui/app_state.h"
#include "app/gui/viewport_tools.h"

#include <glm/vec2.hpp>

#include <vector>

namespace a3d {

// The parts of `mesh` (a file's triangles) under `params`, with where they lie in the file and
// in the viewport's mesh. Throws a3d::Error (usage) for a body list naming no part, and
// Cancelled.
DocumentParts find_document_parts(const RawMesh& mesh, const PartRoleParams& params,
                                  const Progress& progress = {});

// Called every frame: takes finished parts for the open document, and starts finding them when
// the document has none yet or has them for another body list. A newly opened document starts
// with the automatic body (the list names another model's parts).
void update_document_parts(AppState& state);
bool parts_busy(const AppState& state);
// Whether the document's parts are found, for the body list the next rig will use.
bool parts_current(const AppState& state);
// The rule the next rig applies to the parts (state.rig_params' body list and accessory share).
PartRoleParams wanted_part_roles(const AppState& state);

// Makes `parts` the body (part numbers as listed; empty: the automatic rule) for the next rig
// and for the list's roles. A number the model lacks is logged as an error and changes
// nothing. Returns whether it was set.
bool set_body_parts(AppState& state, std::vector<int> parts);
// Ticks or unticks one part's "body" checkbox: the body shown (the user's list, else the
// automatic rule's) with `part` added or taken out becomes the user's list. The last body part
// cannot be taken out (refused and logged). Returns whether the list was set.
bool set_part_in_body(AppState& state, int part, bool in_body);
// The part highlighted in the viewport: a script's hover-part, else the row under the pointer,
// else the part under the pointer in the viewport; -1 for none.
int highlighted_part(const AppState& state);
// The bone (joint name) moving part `part` as an accessory or prop in the document's rig made
// by the pipeline; empty for a body part, without such a rig, or once its skeleton was edited.
std::string part_bone(const Document& document, int part);

// The viewport's hover: the part under `pointer` (viewport pixels, y down) on the surface as
// drawn, and a tooltip with its number and role. `resting`: the pointer is over the view and
// neither dragging nor navigating.
void hover_viewport_part(AppState& state, const ScreenProjector& projector, glm::vec2 pointer,
                         bool resting);

// The Parts section of the Pipeline panel (its header and the list), shown with a model open.
void draw_parts_section(AppState& state);

}  // namespace a3d
