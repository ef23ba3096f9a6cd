// Everything the window shows and edits: the one piece of mutable application state.
// Panels read it and issue commands (functions in application.h); they keep no state of
// their own beyond what Dear ImGui holds for widgets.
#pragma once

#include "animation/clip.h"
#include "animation/pose.h"
#include "animation/skinning.h"
#include "app/app_log.h"
#include "app/document/retarget_command.h"
#include "app/document/settings.h"
#include "app/gui/document_history.h"
#include "app/gui/file_browser.h"
#include "app/gui/frame_pacing.h"
#include "app/gui/project_state.h"
#include "engine/camera.h"
#include "engine/line_graph.h"
#include "engine/loaded_mesh.h"
#include "engine/mesh_report.h"
#include "engine/render/scene_renderer.h"
#include "engine/render/skeleton_renderer.h"
#include "engine/stopwatch.h"
#include "engine/worker.h"
#include "skeleton/joint_labels.h"
#include "skeleton/part_roles.h"
#include "skeleton/rig.h"
#include "skeleton/rig_template.h"

#include <array>
#include <atomic>
#include <chrono>
#include <glm/gtc/quaternion.hpp>
#include <memory>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

// A key-frame clip playing on the document's rig. The clip lives behind a pointer because
// `bound` points at it and the document moves.
struct Animation {
  std::filesystem::path file;
  std::shared_ptr<Clip> clip;  // edited in place through the document's history
  BoundClip bound;             // the clip's tracks matched to the rig's joints
  double frame = 1.0;          // the current frame; fractional between frames while playing
  bool playing = true;
  bool loop = true;  // wrap at the end of the range, else stop there
  SkinningMethod method = SkinningMethod::kLinear;
  Pose pose;                               // at `frame`
  std::vector<glm::vec3> posed_positions;  // per raw vertex; empty when the weights do not fit
  std::vector<glm::dvec3> posed_joints;    // per joint of the rig's skeleton
  double skinning_ms = 0.0;                // the last pose's cost, shown beside the frame time
  int pose_revision = 0;                   // bumped whenever the posed positions change
  PoseEdits pose_edits;  // at `frame`, over the clip; dropped when the frame changes
};

// One of the document's named clips (idle, walk, punch). The active one plays as
// Document::animation, whose `clip` is this one's `clip` (the same object).
struct DocumentClip {
  std::string name;            // unique in the document; the glTF animation's and the package's
  std::shared_ptr<Clip> clip;  // edited in place through the document's history
  std::filesystem::path file;  // where it was read from; empty for one made here
};

// The open mesh's parts as the rig sees them (after clean-up, numbered as `animate3d info
// --json` lists them), their roles under the rule they were found with, and where they lie in
// the file's triangles and the viewport's faces.
struct DocumentParts {
  PartRoleParams params;                // the rule: the user's body list (empty: automatic)
  ModelParts model;                     // of the clean mesh
  std::vector<int> part_of_triangle;    // per triangle of the file; -1 where no part holds it
  std::vector<std::vector<int>> faces;  // per part, its faces in the viewport's mesh (TriMesh)
};

// The model being worked on.
struct Document {
  LoadedMesh mesh;
  MeshReport report;
  // Which mesh axis the view stands up (View > Up Axis): the file's or the shape's guess at
  // first, the project's or the user's after; saved with the project.
  UpAxisChoice up_axis;
  double load_ms = 0.0;
  std::optional<RigResult> rig;    // the last completed rig of this mesh
  RigParams rig_params;            // what it was made with
  std::filesystem::path rig_file;  // the .skel it was read from; empty when the pipeline made it
  std::optional<Animation> animation;  // the active clip playing; none with no clip
  std::vector<DocumentClip> clips;     // all of them, in the Timeline's order (app/gui/clip_list.h)
  int active_clip = -1;                // which one `animation` plays; -1 without one
  // Graphs shown beside the skeleton for comparison (a Reeb graph, another tool's skeleton).
  struct OverlayGraph {
    std::filesystem::path file;
    LineGraph graph;
  };
  std::vector<OverlayGraph> graphs;
  DocumentHistory history;  // every edit of the rig, the pose and the clip, for undo
  int skeleton_serial = 0;  // the skeleton's version; a weights job is for one version
  int last_skeleton_serial = 0;
  bool weights_exact = true;           // false while the weights are a stand-in after a rig edit
  DocumentFile file;                   // its project package, saved state and render settings
  std::optional<DocumentParts> parts;  // found on the parts worker after the mesh is opened
  int part_joints_serial = -1;         // the skeleton version rig->part_joints names joints of
};

// Finding the document's parts on a worker thread: when a mesh is opened, and again when the
// body list changes (the roles follow it). The worker writes only `shared`.
struct PartsSession {
  struct Shared {
    std::optional<DocumentParts> parts;
    std::string error;
    bool cancelled = false;
  };
  Worker worker;
  std::shared_ptr<Shared> shared;  // the running job's
  int document_revision = -1;      // the document the running or last job was for
  PartRoleParams params;           // and the rule it was asked for
  std::string error;               // why the last job failed; it is not run again for the same rule
  int seen_revision = -1;  // the document the body list was chosen for: another starts automatic
  // The part under the pointer, highlighted in the viewport: a row of the Parts list, the
  // surface in the viewport, or a script's `hover-part` (-1 for none of them).
  int list_hovered = -1;
  int viewport_hovered = -1;
  int script_hovered = -1;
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
  std::optional<RigTemplate> rig_template;  // what it conforms to
  Stopwatch started;                        // since the rig was asked for: what the user waited
};

// Skin weights computed again after a rig edit, on their own worker thread (voxelizing the
// mesh first when the rig came from files and has no solid).
struct WeightsTask {
  struct Shared {
    std::atomic<float> voxelize_progress{0.0f}, weights_progress{0.0f};
    std::optional<BodySolid> body;  // set when the job had to voxelize
    SkinWeights weights;
    SkinWeightsReport report;
    std::string error;
    bool cancelled = false;
  };
  Worker worker;
  std::shared_ptr<Shared> shared;
  int document_revision = -1;
  int serial = -1;               // the skeleton version it computes for
  bool restart_pending = false;  // the skeleton changed again while it ran
  Stopwatch started;
};

// A drag in the viewport that edits: a gizmo ring turning the selected joint (pose), or the
// selected joint moving in the view plane (rest pose). What it started from, so the drag is
// previewed live and recorded as one edit when the button goes up.
struct ViewportDrag {
  enum class Kind { kNone, kRotate, kMove } kind = Kind::kNone;
  int joint = -1;
  int axis = 0;             // the ring, 0 X, 1 Y, 2 Z
  float last_angle = 0.0f;  // of the pointer about the joint's picture, radians
  double turned = 0.0;      // radians about the ring's axis since the drag began
  glm::dquat start_rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 start_position{0.0};
  glm::vec2 start_mouse{0.0f};
  glm::vec3 axis_world{1.0f, 0.0f, 0.0f};
  PoseEdits start_pose_edits;
};

struct AppState {
  std::optional<Document> document;
  int document_revision = 0;  // bumped on every change the renderer must upload
  int rig_revision = 0;       // bumped when the document's rig or the selection changes

  RigParams rig_params;  // what the pipeline panel edits
  // The Pipeline panel's Template: the next rig is conformed to it (none: our own skeleton).
  // Saved with the project.
  std::optional<RigTemplate> rig_template;
  RigTask rig_task;
  int selected_joint = -1;
  SkeletonOverlayStyle skeleton_style;

  AppLog log;
  RecentFiles recent_files;
  std::filesystem::path settings_file;

  OrbitCamera camera;
  ViewportStyle viewport_style;
  bool frame_all_requested = false;
  bool frame_selected_requested = false;
  bool edit_rest_pose = false;  // Tab: fix the rig at rest (move joints) instead of posing it
  ViewportDrag viewport_drag;
  WeightsTask weights_task;
  int renaming_joint = -1;  // the outliner row whose name is being typed
  std::string rename_buffer;
  int renaming_clip = -1;  // the Timeline's clip whose name is being typed
  std::string clip_name_buffer;
  int dragged_key = -1;        // the timeline key (its frame) being dragged in time
  int dragged_key_joint = -1;  // whose key: a joint, or -1 for the summary row (every track)
  int timeline_first_row = 0;  // the dope sheet's scroll position, in rows

  FileBrowser file_browser;
  std::optional<std::string> error_popup;  // shown as a modal until dismissed
  bool show_controls_help = false;
  struct {
    bool open = false;  // F3: the operator search (operators.h)
    std::string query;
    int chosen = 0;  // the result Enter runs
  } operator_search;
  // File > Import Motion: the capture read, the mapping shown (and changed), its result.
  struct {
    bool dialog_open = false;
    std::filesystem::path file;
    std::shared_ptr<const BvhMotion> motion;
    std::shared_ptr<const SceneMotion> scene;  // a scene file's clips; null for a BVH
    int clip = -1;                             // the clip of `scene` picked
    std::vector<std::pair<std::string, std::string>> overrides;  // the user's table changes
    std::optional<MotionRetarget> preview;                       // with the overrides applied
    std::string error;
    std::string plan_mismatch;  // the motion's body plan is not the rig's: asked before applying
    bool force = false;         // the user said apply anyway
    bool asking = false;        // Apply met a clip with keys: new clip, replace it, or cancel?
  } motion_import;
  // The joints' labels as last computed (for rig_revision), and the naming the panel offers.
  struct {
    JointLabels labels;
    int rig_revision = -1;
    bool flip_sides = false;
    int preset = 0;  // into joint_name_presets()
  } joint_labels;
  bool quit_requested = false;

  std::optional<std::vector<float>> frame_times;  // each frame's ms while a script records

  FramePacer frame_pacer;  // what the window drew and when; it draws only when needed
  // A script's `pacing interactive`: from then on it draws as the window does for a user,
  // to measure what a user meets; scripts otherwise draw on every pass.
  bool script_paced = false;

  std::vector<std::filesystem::path> pending_opens;  // from drops and menus, opened next frame

  ProjectSession project;          // saving, unsaved changes, autosave and recovery
  RecordSession record;            // the Record AVI dialog and its export
  GltfExportSession gltf_export;   // the Export glTF dialog
  LibrarySession library;          // "Find similar" in the skeleton library
  PreferencesSession preferences;  // the File > Preferences dialog
  PartsSession parts;              // the open mesh's parts for the Parts list
};

}  // namespace a3d
