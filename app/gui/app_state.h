// Everything the window shows and edits: the one piece of mutable application state.
// Panels read it and issue commands (functions in application.h); they keep no state of
// their own beyond what Dear ImGui holds for widgets.
#pragma once

#include "app/app_log.h"
#include "app/gui/file_browser.h"
#include "app/settings.h"
#include "engine/camera.h"
#include "engine/line_graph.h"
#include "engine/mesh_io.h"
#include "engine/mesh_report.h"
#include "engine/render/scene_renderer.h"
#include "engine/render/skeleton_renderer.h"
#include "engine/worker.h"
#include "skeleton/rig.h"

#include <array>
#include <atomic>
#include <chrono>
#include <memory>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

// The model being worked on.
struct Document {
  LoadedMesh mesh;
  MeshReport report;
  double load_ms = 0.0;
  std::optional<RigResult> rig;  // the last completed rig of this mesh
  RigParams rig_params;          // what it was made with
  // Graphs shown beside the skeleton for comparison (a Reeb graph, another tool's skeleton).
  struct OverlayGraph {
    std::filesystem::path file;
    LineGraph graph;
  };
  std::vector<OverlayGraph> graphs;
};

// A rig running on its worker thread. The worker writes only `shared`; the UI reads the
// progress while it runs and the rest once the worker has finished.
struct RigTask {
  struct Shared {
    std::array<std::atomic<float>, kRigStageCount> progress{};
    std::optional<RigResult> result;
    std::string error;
    bool cancelled = false;
  };
  Worker worker;
  std::shared_ptr<Shared> shared;
  int document_revision = -1;  // the document it rigs; a result for another one is dropped
  RigParams params;
  std::chrono::steady_clock::time_point started;
};

struct AppState {
  std::optional<Document> document;
  int document_revision = 0;  // bumped on every change the renderer must upload
  int rig_revision = 0;       // bumped when the document's rig or the selection changes

  RigParams rig_params;  // what the pipeline panel edits
  RigTask rig_task;
  int selected_joint = -1;
  SkeletonOverlayStyle skeleton_style;

  AppLog log;
  RecentFiles recent_files;
  std::filesystem::path settings_file;

  OrbitCamera camera;
  ViewportStyle viewport_style;
  bool frame_all_requested = false;

  FileBrowser file_browser;
  std::optional<std::string> error_popup;  // shown as a modal until dismissed
  bool show_controls_help = false;
  bool quit_requested = false;

  std::vector<std::filesystem::path> pending_opens;  // from drops and menus, opened next frame
};

}  // namespace a3d
