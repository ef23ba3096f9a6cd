// The document's named clips (idle, walk, punch), as the Timeline lists them: one is active
// (it plays, and keys go into it); all are saved in the project package and exported as glTF
// animations. Every change below is one step of the document's history, so Undo takes it back
// bit for bit; a refused one changes nothing, logs why and returns false. Clips are indices
// into Document::clips.
#pragma once

#include "app/document/project.h"
#include "app/gui/app_state.h"

#include <filesystem>
#include <string>
#include <vector>

namespace a3d {

// `wanted` where no clip has that name, else "wanted 2", "wanted 3", ...; empty becomes "clip".
std::string unique_clip_name(const Document& document, const std::string& wanted);
int find_clip(const Document& document, const std::string& name);  // -1 for none

// Adds `clip` after the others (its name made unique) and makes it active, at its first
// frame. `edit` names the step for the Edit menu ("Open clip walk"). Needs a rig.
bool add_clip(AppState& state, DocumentClip clip, const std::string& edit);
// The active clip's keys replaced by `clip`'s (its name stays; `file` is where it came from).
bool replace_active_clip(AppState& state, Clip clip, const std::filesystem::path& file,
                         const std::string& edit);
bool switch_clip(AppState& state, int index);
// A name taken by another clip, or empty, is refused.
bool rename_clip(AppState& state, int index, const std::string& name);
// A copy named "NAME copy" (made unique) after the others, made active.
bool duplicate_clip(AppState& state, int index);
// The clip before it becomes active (the next one where it was the first).
bool delete_clip(AppState& state, int index);

// Not an edit: the document opened with these clips (a project's, or a file's own), the first
// one active, and the history starting here. Names are made unique in order; `folder` is
// where they came from (a package), for the Timeline's "from" line. Needs a rig for any clip
// to play; without one they are refused and false is returned.
bool set_document_clips(AppState& state, std::vector<ProjectClip> clips,
                        const std::filesystem::path& folder);
// The clips as a project saves them, in order.
std::vector<ProjectClip> document_project_clips(const Document& document);

}  // namespace a3d
