// The state behind the File menu: where the document is saved, whether it has changed since,
// autosave and recovery, and the Record AVI dialog. Kept apart from app_state.h so that the
// project and recording work stays in its own files (see project_commands.h, record_dialog.h).
#pragma once

#include "app/document/project.h"
#include "app/gui/video_export.h"
#include "engine/media/image.h"
#include "engine/render/texture.h"
#include "engine/stopwatch.h"
#include "engine/worker.h"
#include "skeleton/skeleton_library.h"

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

// What a document knows about the file it lives in.
struct DocumentFile {
  std::filesystem::path project;  // the .a3dproj it was opened from or saved to; empty: none yet
  std::string mesh_bytes;         // the mesh file's contents, copied into a package on save
  std::vector<ProjectSideFile> mesh_side_files;  // its buffers, .mtl files, images: saved too
  RenderSettings render;  // the Record dialog's last settings, saved with the project
  // The fingerprint (see document_fingerprint) of the last open or save; none: take the first
  // one computed as the baseline (a document made by open_mesh and the command line).
  std::optional<std::string> saved_fingerprint;
  std::string fingerprint;  // the latest one computed
  std::chrono::steady_clock::time_point fingerprinted{};
  // A check was skipped by the once-a-second limit, so the fingerprint may be behind the
  // document: the window must wake for it even if nothing else happens.
  bool fingerprint_stale = false;
};

// Something that would drop unsaved changes, waiting for the user's Save / Don't Save / Cancel.
struct PendingAction {
  enum class Kind { kNew, kOpen, kQuit, kRecover };
  Kind kind = Kind::kQuit;
  std::filesystem::path file;  // kOpen
};

struct RecoveryOffer {
  std::filesystem::path package;    // the recovery .a3dproj
  std::filesystem::path note;       // its JSON note
  std::filesystem::path original;   // the project it was autosaved from; empty: never saved
  std::filesystem::path mesh_file;  // the mesh the document was opened from
  std::string name;                 // the document's name, as the offer shows it
  std::string time;                 // when it was written, local time
};

struct ProjectSession {
  // Screenshots and scripts never wait for an answer: unsaved changes are then dropped.
  bool never_ask = false;
  std::optional<PendingAction> unsaved_prompt;  // the modal is shown while set
  std::optional<PendingAction> after_save_as;   // runs once Save As (from the prompt) succeeds
  bool save_as_open = false;                    // the Save As modal
  std::string save_as_path;
  std::string save_as_error;
  std::optional<std::string> problems_popup;    // "opened with problems: ..."
  std::optional<RecoveryOffer> recovery_offer;  // the modal shown at start
  std::filesystem::path recovery_directory;     // empty: autosave has nowhere to go
  double autosave_seconds = 180.0;              // 0: off
  std::chrono::steady_clock::time_point last_autosave = std::chrono::steady_clock::now();
  std::filesystem::path last_recovery;  // the package autosave wrote, removed when saved
  std::string window_title;             // what the window shows now
};

// A copy of what is being recorded: the export points into it, and the user may open another
// file while it runs.
struct RecordScene {
  LoadedMesh mesh;
  std::optional<Skeleton> skeleton;
  std::optional<SkinWeights> weights;
  std::optional<Clip> clip;
};

struct RecordSession {
  bool dialog_open = false;
  // The form.
  std::string path;
  int width = 1280, height = 720;
  double frame_rate = 24.0;
  int first_frame = 1, last_frame = 48;
  std::string codec = kDefaultVideoCodec;
  int quality = 80;
  bool draw_skeleton = false;
  bool dual_quaternion = false;
  std::vector<VideoCodecInfo> codecs;  // what this FFmpeg can put in an AVI, asked once
  std::string note;                    // e.g. "width rounded up to 642 (even sizes only)"
  std::string error;                   // why it cannot record, or why it failed
  std::string result;                  // the finished file: path, size, duration
  // The run.
  std::unique_ptr<RecordScene> scene;
  std::unique_ptr<VideoExport> video;
  std::filesystem::path file;  // what the run writes
  Stopwatch started;           // since the run began, for the time left
};

// File > Export glTF...: the form and the last export's outcome.
struct GltfExportSession {
  bool dialog_open = false;
  std::string path;
  bool include_clip = true;
  bool z_up = false;
  std::string error;   // why the last export failed
  std::string result;  // the last file written: path, counts, time
};

// The Pipeline panel's "Find similar": the open mesh matched against the skeleton library, and
// a match used as its rig. Both run on a worker thread, which writes only `shared`.
struct LibrarySession {
  struct Shared {
    std::vector<LibraryEntry> entries;         // the models the match read in full
    std::size_t models = 0;                    // in the library
    std::map<std::int64_t, Image> thumbnails;  // by entry id, for those that have one
    std::optional<LibraryPlan> plan;
    std::optional<LibraryRigResult> rig;
    std::string error;
    std::atomic<float> progress{0.0f};
    bool cancelled = false;
  };
  enum class Kind { kMatch, kUse };
  Worker worker;
  std::shared_ptr<Shared> shared;  // the running task's
  Kind kind = Kind::kMatch;
  int document_revision = -1;  // the document it works for
  std::string library;  // a file or a postgresql:// URL (settings.json); empty: the default file
  // The last finished match, for the mesh of `matched_revision`.
  std::vector<LibraryEntry> entries;
  std::optional<LibraryPlan> plan;
  std::map<std::int64_t, Image> thumbnails;
  std::map<std::int64_t, std::unique_ptr<Texture>> textures;  // uploaded when first drawn
  int matched_revision = -1;
  std::string message;  // what happened last, for the panel
};

// File > Preferences: the settings a user sets by hand (settings.json).
struct PreferencesSession {
  bool dialog_open = false;
  std::string library;  // the form's library location, applied by Save
  std::string message;  // what the last Save found there
  bool failed = false;  // the message is an error
};

}  // namespace a3d
