// The File menu's commands: project packages opened and saved, unsaved changes tracked and
// asked about, autosave and recovery. Like application.h, they work on AppState alone, so
// they are tested without a window.
#pragma once

#include "app/cli/cli.h"
#include "app/gui/app_state.h"

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

namespace a3d {

// Opens a package as the document: its mesh, its skeleton and weights as the rig, its first
// clip as the animation, its camera and render settings. Each problem load_project found is
// logged as a warning and listed once in a popup; a package without a readable mesh is
// refused like a bad mesh (the open document stays). Returns whether it was opened.
bool open_project(AppState& state, const std::filesystem::path& package);

// A project or a mesh, by its name, with no question asked (the command line's file).
bool open_document_file(AppState& state, const std::filesystem::path& file);

// Opens whatever `file` is: a project, a clip (onto the rig) or a mesh.
bool open_any(AppState& state, const std::filesystem::path& file);

// The document as a package: mesh bytes, rig, the animation's clip, render settings, camera.
Project project_of_document(const AppState& state);

// Saves to the document's project, or to `package` (Save As; must end in .a3dproj). On
// success the document points at it, counts as unchanged, is a recent file, and its recovery
// package is removed. Errors are logged and shown. Returns whether it was saved.
bool save_document(AppState& state);
bool save_document_as(AppState& state, const std::filesystem::path& package);
// Shows the Save As modal, its path field prefilled with default_project_path.
void open_save_as_dialog(AppState& state);
// Where Save As proposes to save: the project itself, else <mesh name>.a3dproj beside the mesh.
std::filesystem::path default_project_path(const Document& document);

// A hash of what saving keeps and the user edits: skeleton, weights and clip in their text
// formats, and the render settings (not the camera or the selection).
std::string document_fingerprint(const Document& document);
// Recomputes the fingerprint when a second has passed since the last one (or `force`).
void update_fingerprint(AppState& state, std::chrono::steady_clock::time_point now,
                        bool force = false);
// Whether the document differs from its last open or save (as of the last fingerprint).
bool has_unsaved_changes(const AppState& state);
// Takes the document as it is now as its saved state.
void mark_document_saved(AppState& state);
// "Animate3D - elephant.a3dproj *": the project's name, else the mesh's; the star while
// there are unsaved changes.
std::string window_title(const AppState& state);

// New, Open and Quit through the unsaved-changes question: with unsaved changes (and someone
// to ask) the action waits in state.project.unsaved_prompt, else it runs now.
void request_action(AppState& state, const PendingAction& action);
void request_quit(AppState& state);
// The prompt's answers. Save with no project yet opens Save As and runs the action after.
void answer_unsaved_prompt(AppState& state, int answer);  // 0 save, 1 don't save, 2 cancel
// An empty window: no document, nothing to save.
void new_project(AppState& state);

// The window's start: never ask (screenshots), the autosave interval (settings.json or
// --autosave-seconds), the recovery folder and any recovery package to offer.
void start_project_session(AppState& state, const GuiRequest& request);
// The window's end: a running export is cancelled; a clean exit removes the recovery package.
void end_project_session(AppState& state, bool clean_exit);

// $XDG_DATA_HOME/animate3d/recovery (else ~/.local/share/animate3d/recovery).
std::filesystem::path default_recovery_directory();
// Called every frame: the fingerprint, then an autosave when one is due.
void tick_project(AppState& state, std::chrono::steady_clock::time_point now);
// When tick_project next has work with no input at all: the unsaved-changes check of an edit
// made within its once-a-second limit, or the autosave of unsaved changes. None: nothing due.
std::optional<std::chrono::steady_clock::time_point> project_deadline(const AppState& state);
// Writes the recovery package and its note now. Returns whether it was written.
bool autosave_now(AppState& state);
// Removes the recovery package (a clean exit, a save, or Discard).
void remove_recovery(AppState& state);
// Looks for a recovery package left by an earlier run and offers it (state.project.recovery_offer).
void find_recovery(AppState& state);
// Recover opens the package as an unsaved document pointing at its original project;
// Discard removes it.
bool recover_offered(AppState& state);
void discard_offered_recovery(AppState& state);

}  // namespace a3d
