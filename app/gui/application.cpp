#include "app/gui/application.h"

#include "animation/clip_io.h"
#include "app/file_rig_import.h"
#include "app/gui/clip_list.h"
#include "app/gui/library_panel.h"
#include "app/gui/panels.h"
#include "app/gui/parts_panel.h"
#include "app/gui/preferences_dialog.h"
#include "app/gui/project_commands.h"
#include "app/gui/record_dialog.h"
#include "app/gui/script.h"
#include "engine/file_io.h"
#include "engine/image.h"
#include "engine/render/framebuffer.h"
#include "engine/render/gl.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_io.h"
#include "skeleton/weights_io.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <glm/geometric.hpp>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>

namespace a3d {
namespace {

// Milliseconds since the process started (the kernel's start time, in clock ticks since boot,
// against the boot-time clock), so the figure includes the dynamic linker and everything
// before main; -1 where /proc does not say.
double ms_since_process_start() {
  std::ifstream stat("/proc/self/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  // Field 22 (starttime) counts from the ')' that ends field 2, the command, which may hold
  // spaces itself.
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(close + 1));
  std::string field;
  for (int i = 3; i < 22 && fields >> field; ++i) {
  }
  unsigned long long start_ticks = 0;
  if (!(fields >> start_ticks)) return -1.0;
  timespec now{};
  const long ticks_per_second = sysconf(_SC_CLK_TCK);
  if (ticks_per_second <= 0 || clock_gettime(CLOCK_BOOTTIME, &now) != 0) return -1.0;
  return (double(now.tv_sec) + 1e-9 * double(now.tv_nsec)) * 1000.0 -
         double(start_ticks) * 1000.0 / double(ticks_per_second);
}

constexpr const char* kUiFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

std::string last_glfw_error;  // GLFW reports through a C callback with no user pointer

void on_glfw_error(int code, const char* description) {
  last_glfw_error = std::string(description) + " (GLFW error " + std::to_string(code) + ")";
}

// Any input may change what the window shows, so the frames after it are drawn.
void note_input(GLFWwindow* window) {
  if (auto* state = static_cast<AppState*>(glfwGetWindowUserPointer(window)))
    note_change(state->frame_pacer);
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
  auto* state = static_cast<AppState*>(glfwGetWindowUserPointer(window));
  if (!state) return;
  for (int i = 0; i < count; ++i) state->pending_opens.emplace_back(paths[i]);
  note_change(state->frame_pacer);
}

// The window's pixels were lost (uncovered, restored): the next frame is rendered whatever it
// shows.
void note_exposed(GLFWwindow* window) {
  if (auto* state = static_cast<AppState*>(glfwGetWindowUserPointer(window))) {
    note_change(state->frame_pacer);
    state->frame_pacer.present_owed = true;
  }
}

// Installed before Dear ImGui's backend, which keeps these and calls them after its own (it
// reads the cursor position itself and installs no callback for it, nor for the window's
// size or exposure: a window uncovered or resized must be drawn again).
void install_input_callbacks(GLFWwindow* window) {
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double, double) { note_input(w); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int, int, int) { note_input(w); });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double) { note_input(w); });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int, int, int, int) { note_input(w); });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned int) { note_input(w); });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int) { note_input(w); });
  glfwSetWindowFocusCallback(window, [](GLFWwindow* w, int) { note_input(w); });
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* w, int, int) { note_input(w); });
  glfwSetWindowRefreshCallback(window, [](GLFWwindow* w) { note_exposed(w); });
  glfwSetWindowIconifyCallback(window, [](GLFWwindow* w, int) { note_input(w); });
  glfwSetWindowMaximizeCallback(window, [](GLFWwindow* w, int) { note_input(w); });
  // The close button may open the unsaved-changes question, which must then be drawn.
  glfwSetWindowCloseCallback(window, [](GLFWwindow* w) { note_input(w); });
}

// A hash of what a frame shows: Dear ImGui's draw lists (every vertex, index, clip rectangle and
// texture), the viewport's picture and the window's size. Equal hashes: nothing to render.
std::uint64_t picture_hash(const ImDrawData& draw, int width, int height, int viewport_picture) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  auto mix = [&hash](std::uint64_t value) {
    hash = (hash ^ value) * 0x100000001b3ull;
    hash ^= hash >> 29;
  };
  auto mix_bytes = [&mix](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, bytes + i, 8);
      mix(word);
    }
    std::uint64_t tail = 0;
    if (i < size) std::memcpy(&tail, bytes + i, size - i);
    mix(tail ^ size);
  };
  mix(std::uint64_t(width) << 32 | std::uint32_t(height));
  mix(std::uint64_t(std::uint32_t(viewport_picture)));
  mix_bytes(&draw.DisplayPos, sizeof draw.DisplayPos);
  mix_bytes(&draw.DisplaySize, sizeof draw.DisplaySize);
  mix_bytes(&draw.FramebufferScale, sizeof draw.FramebufferScale);
  for (int l = 0; l < draw.CmdListsCount; ++l) {
    const ImDrawList& list = *draw.CmdLists[l];
    mix_bytes(list.VtxBuffer.Data, std::size_t(list.VtxBuffer.Size) * sizeof(ImDrawVert));
    mix_bytes(list.IdxBuffer.Data, std::size_t(list.IdxBuffer.Size) * sizeof(ImDrawIdx));
    for (const ImDrawCmd& command : list.CmdBuffer) {
      mix_bytes(&command.ClipRect, sizeof command.ClipRect);
      mix(reinterpret_cast<std::uintptr_t>(command.TextureId));
      mix(std::uint64_t(command.VtxOffset) << 32 | command.IdxOffset);
      mix(command.ElemCount);
      mix(command.UserCallback != nullptr);
      mix(reinterpret_cast<std::uintptr_t>(command.UserCallbackData));
    }
  }
  return hash;
}

void apply_style() {
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.WindowBorderSize = 1.0f;
  style.WindowPadding = ImVec2(8, 8);
  style.ItemSpacing = ImVec2(8, 5);
  ImVec4* colors = style.Colors;
  colors[ImGuiCol_WindowBg] = ImVec4(0.16f, 0.165f, 0.175f, 1.0f);
  colors[ImGuiCol_TitleBg] = ImVec4(0.12f, 0.125f, 0.135f, 1.0f);
  colors[ImGuiCol_TitleBgActive] = ImVec4(0.14f, 0.15f, 0.17f, 1.0f);
  colors[ImGuiCol_MenuBarBg] = ImVec4(0.12f, 0.125f, 0.135f, 1.0f);
  colors[ImGuiCol_Header] = ImVec4(0.24f, 0.33f, 0.46f, 1.0f);
  colors[ImGuiCol_HeaderHovered] = ImVec4(0.30f, 0.40f, 0.55f, 1.0f);
  colors[ImGuiCol_Button] = ImVec4(0.24f, 0.26f, 0.29f, 1.0f);
  colors[ImGuiCol_ButtonHovered] = ImVec4(0.32f, 0.36f, 0.42f, 1.0f);
  colors[ImGuiCol_FrameBg] = ImVec4(0.11f, 0.115f, 0.125f, 1.0f);
}

void load_fonts() {
  ImGuiIO& io = ImGui::GetIO();
  std::error_code error;
  if (std::filesystem::exists(kUiFont, error))
    io.Fonts->AddFontFromFileTTF(kUiFont, 15.0f);
  else
    io.Fonts->AddFontDefault();
}

// The whole window, or with `viewport` only the 3D view (its off-screen picture).
bool write_screenshot(GLFWwindow* window, const Framebuffer* viewport,
                      const std::filesystem::path& file, AppState& state) {
  Image image;
  if (viewport) {
    image = viewport->read_image();
  } else {
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    std::vector<std::uint8_t> pixels(std::size_t(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    image = image_from_bottom_up_rows(width, height, pixels.data());
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  }
  const int width = image.width, height = image.height;
  try {
    write_png(file, image);
  } catch (const FileError& error) {
    state.log.error(error.what());
    std::cerr << "animate3d: " << error.what() << '\n';
    return false;
  }
  std::cout << "screenshot " << file.string() << " (" << width << "x" << height << ")\n";
  return true;
}

// Logged and shown as a modal, like a mesh that cannot be read; returns false for the caller.
bool report_failure(AppState& state, const std::string& message) {
  state.log.error(message);
  state.error_popup = message;
  return false;
}

// What the pipeline panel shows for weights read from a file: the counts, not the voxel-path
// measures (no solid to measure them in).
SkinWeightsReport describe_loaded_weights(const RawMesh& mesh, const Skeleton& skeleton,
                                          const SkinWeights& weights) {
  SkinWeightsReport report;
  for (const int children : skeleton.child_counts())
    if (children > 0) ++report.influences;
  long total = 0;
  for (const VertexInfluences& vertex : weights.vertices) {
    const int count = vertex.count();
    if (count >= 1) ++report.influence_histogram[std::size_t(count - 1)];
    total += count;
    report.max_influences = std::max(report.max_influences, count);
  }
  if (!weights.vertices.empty()) report.avg_influences = double(total) / weights.vertices.size();
  report.smoothness_energy = skin_weight_smoothness(mesh, weights);
  return report;
}

}  // namespace

// Evaluates the clip at the current frame and skins the mesh with it. Weights that do not fit
// the mesh (a rig made for another one) leave the surface at rest; the skeleton still moves.
void pose_document(Document& document) {
  if (!document.animation || !document.rig) return;
  Animation& animation = *document.animation;
  const Skeleton& skeleton = document.rig->skeleton;
  const Stopwatch watch;
  evaluate_pose(animation.bound, animation.frame, animation.pose);
  for (const auto& [joint, transform] : animation.pose_edits)
    if (joint >= 0 && std::size_t(joint) < animation.pose.local.size())
      animation.pose.local[std::size_t(joint)] = transform;
  const std::vector<glm::dmat4> transforms = compute_skinning_transforms(skeleton, animation.pose);
  animation.posed_joints = posed_joint_positions(skeleton, animation.pose);
  const SkinWeights& weights = document.rig->weights;
  const std::vector<glm::vec3>& rest = document.mesh.raw.positions;
  if (!weights.vertices.empty() && weights.vertices.size() == rest.size())
    animation.posed_positions = skin_positions(rest, weights, transforms, animation.method);
  else
    animation.posed_positions.clear();
  animation.skinning_ms = watch.elapsed_ms();
  ++animation.pose_revision;
}

// Matches the animation's tracks to the rig's (new) skeleton by name and poses it again.
void rebind_animation(AppState& state) {
  Document& document = *state.document;
  if (!document.animation || !document.rig) return;
  Animation& animation = *document.animation;
  std::vector<std::string> unknown;
  animation.bound = bind_clip(*animation.clip, document.rig->skeleton, &unknown);
  for (const std::string& name : unknown)
    state.log.warning(animation.file.filename().string() + ": the skeleton has no joint '" + name +
                      "'; its track is left out");
  pose_document(document);
}

void remember_recent_file(AppState& state, const std::filesystem::path& file) {
  state.recent_files.add(file);
  try {
    state.recent_files.save(state.settings_file);
  } catch (const std::exception& error) {
    state.log.warning(std::string("recent files not saved: ") + error.what());
  }
}

bool rig_running(const AppState& state) {
  return state.rig_task.worker.running();
}

FrameDemand frame_demand(const AppState& state, bool unattended) {
  FrameDemand demand;
  demand.continuous = unattended && !state.script_paced;
  demand.animating =
      (state.document && state.document->animation && state.document->animation->playing) ||
      record_running(state);
  // `shared` stays until the rig is collected: a finished rig still wants its frame.
  demand.working = rig_running(state) || state.rig_task.shared != nullptr ||
                   weights_running(state) || library_busy(state) || parts_busy(state);
  demand.log_lines = state.log.size();
  demand.deadline = project_deadline(state);
  return demand;
}

namespace {

// The pipeline on the rig worker's thread: its result, progress and failure go to `shared`.
// With a template, the skeleton is labelled and conformed after the hierarchy, and the
// weights stage runs for the conformed joints.
struct RigTemplateRequest {
  std::optional<RigTemplate> rig_template;
  glm::dvec3 up{0.0, 1.0, 0.0};
  bool flip_sides = false;
};

void run_rig_job(RigTask::Shared& shared, const RawMesh& mesh, RigParams params,
                 const RigTemplateRequest& request, const std::atomic<bool>& cancel) {
  try {
    const bool weights = params.skin_weights;
    if (request.rig_template) params.skin_weights = false;
    const RigJob job{&mesh, params};
    Progress progress;
    progress.cancel_requested = &cancel;
    progress.on_update = [&shared](float overall) {
      const RigStageFraction at = rig_stage_at(overall);
      for (int stage = 0; stage < int(at.stage); ++stage)
        shared.progress[std::size_t(stage)].store(1.0f, std::memory_order_relaxed);
      shared.progress[std::size_t(at.stage)].store(at.fraction, std::memory_order_relaxed);
    };
    shared.result = job.Run(progress);
    if (request.rig_template) {
      RigResult& result = *shared.result;
      const Stopwatch conforming;
      JointLabels labels = label_joints(result.skeleton, {request.up, request.flip_sides});
      if (params.fingers == FingerMode::kAuto) label_fingers(result.skeleton, labels);
      result.skeleton =
          conform_to_template(result.skeleton, labels, *request.rig_template).skeleton;
      if (weights) {
        params.skin_weights = true;
        Progress weights_progress;
        weights_progress.cancel_requested = &cancel;
        weights_progress.on_update = [&shared](float fraction) {
          shared.progress[std::size_t(RigStage::kWeights)].store(fraction,
                                                                 std::memory_order_relaxed);
        };
        bind_rig_weights(mesh, params, result, weights_progress);
      }
      result.total_ms += conforming.elapsed_ms();
    }
  } catch (const Cancelled&) {
    shared.cancelled = true;
  } catch (const std::exception& error) {
    shared.error = error.what();
  }
}

// "Rigging man.off at automatic resolution, body parts 0,2...": what was asked for.
void log_rig_start(AppState& state) {
  std::string body;  // the parts the user chose, as `rig --body` takes them
  for (const int part : state.rig_params.body_parts)
    body += (body.empty() ? ", body parts " : ",") + std::to_string(part);
  state.log.info("Rigging " + state.document->mesh.file.filename().string() + " at " +
                 (state.rig_params.resolution == 0
                      ? std::string("automatic resolution")
                      : "resolution " + std::to_string(state.rig_params.resolution)) +
                 body + "...");
}

// Makes the pipeline's finished rig the document's, in place of the rig and the edits before.
void install_pipeline_rig(AppState& state, RigTask& task, RigTask::Shared& shared) {
  const RigResult& rig = *shared.result;
  // What the user waited, beside what the pipeline took: the window's own share shows.
  const double waited_ms = task.started.elapsed_ms();
  state.log.info(state.document->mesh.file.filename().string() + ": " +
                 std::to_string(rig.skeleton.joints.size()) + " joints, " +
                 std::to_string(rig.skeleton.bone_count()) + " bones from " +
                 std::to_string(rig.thinned.points.size()) + " skeleton points" +
                 (task.rig_template ? std::string(", conformed to the ") +
                                          rig_template_name(*task.rig_template) + " template,"
                                    : std::string()) +
                 " in " + std::to_string(int(rig.total_ms + 0.5)) + " ms (installed " +
                 std::to_string(int(waited_ms + 0.5)) + " ms after it started)");
  // One step of the history: undoing it brings back the rig before, under which the edits
  // recorded before it hold again.
  const int selected_before = state.selected_joint;
  state.document->history.push(
      make_rig_install("Rig " + state.document->mesh.file.filename().string(),
                       take_installed_rig(*state.document), selected_before));
  state.document->rig = std::move(shared.result);
  state.document->rig_params = task.params;
  state.document->rig_file.clear();
  state.document->skeleton_serial = ++state.document->last_skeleton_serial;
  state.document->part_joints_serial = state.document->skeleton_serial;
  state.document->weights_exact = true;
  if (state.document->animation) state.document->animation->pose_edits.clear();
  state.selected_joint = -1;
  ++state.rig_revision;
  // Where the shape guessed the up axis, the skeleton's body plan may know better.
  Document& document = *state.document;
  const UpAxisChoice up = choose_up_axis_by_labels(document.rig->skeleton, document.up_axis);
  if (up.axis != document.up_axis.axis) {
    document.up_axis = up;
    state.camera.set_up_axis(up.axis);
    state.frame_all_requested = true;
    state.log.info("Up axis " + std::string(up_axis_name(up.axis)) + ": " + up.evidence);
  }
  rebind_animation(state);
}

}  // namespace

void start_rig(AppState& state) {
  if (!state.document || rig_running(state)) return;
  const RigJob check{&state.document->mesh.raw, state.rig_params};
  if (const std::string problem = check.Validate(); !problem.empty()) {
    state.log.error("Cannot rig: " + problem);
    return;
  }
  RigTask& task = state.rig_task;
  task.shared = std::make_shared<RigTask::Shared>();
  task.document_revision = state.document_revision;
  task.params = state.rig_params;
  task.rig_template = state.rig_template;
  // The hands the fingers stage refines are found on the up axis the view stands the mesh on.
  task.params.up = up_vector(state.document->up_axis.axis);
  task.started.restart();
  const RigTemplateRequest request{state.rig_template, up_vector(state.document->up_axis.axis),
                                   state.joint_labels.flip_sides};
  // The worker gets its own copy of the mesh: the user may open another file meanwhile.
  task.worker.start([shared = task.shared, mesh = state.document->mesh.raw, params = task.params,
                     request](const std::atomic<bool>& cancel) {
    run_rig_job(*shared, mesh, params, request, cancel);
  });
  log_rig_start(state);
}

void cancel_rig(AppState& state) {
  if (rig_running(state)) state.rig_task.worker.request_cancel();
}

void collect_finished_rig(AppState& state) {
  RigTask& task = state.rig_task;
  if (!task.worker.finished()) return;
  task.worker.join();
  const std::shared_ptr<RigTask::Shared> shared = std::exchange(task.shared, nullptr);
  if (shared->cancelled) {
    state.log.warning("Rig cancelled; the previous skeleton stays.");
  } else if (!shared->error.empty()) {
    state.log.error("Rig failed: " + shared->error);
  } else if (!state.document || task.document_revision != state.document_revision) {
    state.log.info("A rig finished for a model that is no longer open; it was dropped.");
  } else {
    install_pipeline_rig(state, task, *shared);
  }
}

bool install_rig(AppState& state, Skeleton skeleton, SkinWeights weights,
                 const std::filesystem::path& source) {
  if (!state.document)
    return report_failure(state, "Cannot use " + source.string() + ": no model is open");
  Document& document = *state.document;
  if (const std::string problem =
          check_skin_weights(weights, skeleton, document.mesh.raw.positions.size());
      !problem.empty()) {
    return report_failure(state, source.string() + " does not fit " + document.mesh.file.string() +
                                     ": " + problem + "\n\nThe rig that was there stays.");
  }
  RigResult rig;
  rig.skeleton = std::move(skeleton);
  rig.weights = std::move(weights);
  rig.weights_report = describe_loaded_weights(document.mesh.raw, rig.skeleton, rig.weights);
  // One step of the history, as the pipeline's rig is.
  const int selected_before = state.selected_joint;
  document.history.push(make_rig_install("Use the rig of " + source.filename().string(),
                                         take_installed_rig(document), selected_before));
  document.rig = std::move(rig);
  document.rig_file = source;
  document.skeleton_serial = ++document.last_skeleton_serial;
  document.weights_exact = true;
  if (document.animation) document.animation->pose_edits.clear();
  state.selected_joint = -1;
  ++state.rig_revision;
  rebind_animation(state);
  return true;
}

bool load_rig_files(AppState& state, const std::filesystem::path& skel,
                    const std::filesystem::path& weights_file) {
  if (!state.document)
    return report_failure(state, "Cannot load " + skel.string() + ": no model is open");
  try {
    Skeleton skeleton = read_skeleton(skel);
    SkinWeights weights = read_skin_weights(weights_file, skeleton);
    const std::string counts =
        skel.filename().string() + ": " + std::to_string(skeleton.joints.size()) + " joints, " +
        std::to_string(skeleton.bone_count()) + " bones; " + weights_file.filename().string() +
        ": " + std::to_string(weights.vertices.size()) + " vertices weighted";
    if (!install_rig(state, std::move(skeleton), std::move(weights), weights_file)) return false;
    state.document->rig_file = skel;
    state.log.info(counts);
    return true;
  } catch (const TextFileError& error) {
    return report_failure(state, error.what());
  }
}

std::vector<glm::dvec3> artist_joint_positions(const AppState& state) {
  if (!state.document) return {};
  const Document& document = *state.document;
  const FileSkeleton& skeleton = document.mesh.file_skeleton;
  std::vector<glm::dvec3> at = skeleton.positions;
  const Animation* animation = document.animation ? &*document.animation : nullptr;
  if (!document.rig || !animation || state.edit_rest_pose ||
      animation->posed_joints.size() != document.rig->skeleton.joints.size())
    return at;
  const Skeleton& rig = document.rig->skeleton;
  const std::vector<std::string> names = file_joint_names(skeleton.names);
  const double same = 1e-6 * std::max(double(document.report.bbox.diagonal()), 1e-12);
  for (std::size_t j = 0; j < at.size(); ++j) {
    const int k = rig.find(names[j]);
    if (k >= 0 && glm::length(rig.joints[std::size_t(k)].position - at[j]) <= same)
      at[j] = animation->posed_joints[std::size_t(k)];
  }
  return at;
}

bool use_file_rig(AppState& state) {
  if (!state.document) return report_failure(state, "Cannot use the file's rig: no model is open");
  const LoadedMesh& mesh = state.document->mesh;
  try {
    // A project's mesh is its package's copy, not a file of that name.
    std::error_code error;
    const std::string_view bytes = std::filesystem::is_regular_file(mesh.file, error)
                                       ? std::string_view()
                                       : std::string_view(state.document->file.mesh_bytes);
    FileRig rig = read_file_rig(mesh.file, mesh.file_skeleton, mesh.raw.positions.size(), bytes);
    for (const std::string& warning : rig.warnings) state.log.warning(warning);
    const std::string counts = mesh.file.filename().string() + ": the file's rig, " +
                               std::to_string(rig.skeleton.joints.size()) + " joints, " +
                               std::to_string(rig.clips.size()) + " clips";
    if (!install_rig(state, std::move(rig.skeleton), std::move(rig.weights), mesh.file))
      return false;
    state.log.info(counts);
    // Every clip of the file joins the document's clips, each an undoable step beside the
    // clips already there; the first of them plays.
    const int first = int(state.document->clips.size());
    for (FileClip& named : rig.clips) {
      auto shared = std::make_shared<Clip>(std::move(named.clip));
      if (!add_clip(state, {named.name, shared, mesh.file}, "Use the file's clip " + named.name))
        return false;
    }
    if (!rig.clips.empty()) {
      switch_clip(state, first);
      set_playing(state, true);
    }
    return true;
  } catch (const Error& error) {
    return report_failure(state, error.what());
  }
}

bool install_clip(AppState& state, Clip clip, const std::filesystem::path& name) {
  if (!state.document || !state.document->rig) {
    return report_failure(state, "Cannot play " + name.string() +
                                     ": there is no skeleton to move (rig the model, or open it "
                                     "with --skel and --weights)");
  }
  // Added beside the clips there are, never over one: loading replaces no one's work.
  auto shared = std::make_shared<Clip>(std::move(clip));
  if (!add_clip(state, {name.stem().string(), shared, name},
                "Open clip " + name.filename().string()))
    return false;
  set_playing(state, true);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", shared->frame_rate);
  state.log.info(name.filename().string() + ": " + std::to_string(shared->tracks.size()) +
                 " tracks, " + std::to_string(shared->key_count()) + " keys, frames " +
                 std::to_string(shared->first_frame) + "-" + std::to_string(shared->last_frame) +
                 " at " + rate + " fps");
  return true;
}

bool load_animation(AppState& state, const std::filesystem::path& file) {
  if (!state.document || !state.document->rig) return install_clip(state, Clip{}, file);
  try {
    return install_clip(state, read_clip(file), file);
  } catch (const TextFileError& error) {
    return report_failure(state, error.what());
  }
}

void advance_playback(AppState& state, double seconds) {
  if (!state.document || !state.document->animation) return;
  Animation& animation = *state.document->animation;
  if (!animation.playing || !(seconds > 0.0)) return;
  const Clip& clip = *animation.clip;
  double frame = animation.frame + seconds * clip.frame_rate;
  if (animation.loop) {
    // One period is the whole range plus the span from the last frame back to the first, so
    // a cycling clip loops without a repeated or a skipped frame.
    const double period = clip.frame_count();
    frame = clip.first_frame + std::fmod(frame - clip.first_frame, period);
    if (frame < clip.first_frame) frame += period;
  } else if (frame >= clip.last_frame) {
    frame = clip.last_frame;
    animation.playing = false;
  }
  if (frame != animation.frame) animation.pose_edits.clear();
  animation.frame = frame;
  pose_document(*state.document);
}

void show_overlay(AppState& state, Overlay overlay, bool shown) {
  switch (overlay) {
    case Overlay::kThinned:
      state.skeleton_style.thinned = shown;
      break;
    case Overlay::kPruned:
      state.skeleton_style.pruned = shown;
      break;
    case Overlay::kControl:
      state.skeleton_style.control = shown;
      break;
    case Overlay::kGraph:
      state.skeleton_style.graphs = shown;
      break;
    case Overlay::kArtist:
      state.skeleton_style.artist = shown;
      break;
    case Overlay::kWireframe:
      state.viewport_style.wireframe = shown;
      break;
    case Overlay::kXray:
      state.viewport_style.xray = shown;
      break;
    case Overlay::kWeights:
      state.viewport_style.weights = shown;
      break;
  }
}

void set_playing(AppState& state, bool playing) {
  if (!state.document || !state.document->animation) return;
  Animation& animation = *state.document->animation;
  // Play at the end of a clip that does not loop starts it over, as a media player does.
  if (playing && !animation.playing && !animation.loop &&
      animation.frame >= animation.clip->last_frame)
    set_playback_frame(state, animation.clip->first_frame);
  animation.playing = playing;
}

void set_playback_frame(AppState& state, double frame) {
  if (!state.document || !state.document->animation || !std::isfinite(frame)) return;
  Animation& animation = *state.document->animation;
  frame =
      std::clamp(frame, double(animation.clip->first_frame), double(animation.clip->last_frame));
  if (frame == animation.frame) return;
  animation.frame = frame;
  animation.pose_edits.clear();  // unkeyed pose edits belong to the frame they were made at
  pose_document(*state.document);
}

void step_playback_frame(AppState& state, int delta) {
  if (!state.document || !state.document->animation || delta == 0) return;
  set_playing(state, false);
  const double frame = state.document->animation->frame;
  // From between two frames, one step lands on the nearer whole frame in that direction.
  const double whole = delta > 0 ? std::floor(frame + 1e-9) : std::ceil(frame - 1e-9);
  set_playback_frame(state, whole + delta);
}

bool jump_to_key(AppState& state, int direction) {
  if (!state.document || !state.document->animation || direction == 0) return false;
  const double frame = state.document->animation->frame;
  const std::vector<int> keys = animation_key_frames(*state.document, state.selected_joint);
  std::optional<int> target;
  if (direction > 0) {
    const auto next =
        std::find_if(keys.begin(), keys.end(), [&](int key) { return key > frame + 1e-9; });
    if (next != keys.end()) target = *next;
  } else {
    const auto previous =
        std::find_if(keys.rbegin(), keys.rend(), [&](int key) { return key < frame - 1e-9; });
    if (previous != keys.rend()) target = *previous;
  }
  if (!target) return false;
  set_playing(state, false);
  set_playback_frame(state, *target);
  return true;
}

void set_skinning_method(AppState& state, SkinningMethod method) {
  if (!state.document || !state.document->animation) return;
  if (state.document->animation->method == method) return;
  state.document->animation->method = method;
  pose_document(*state.document);
}

std::vector<int> animation_key_frames(const Document& document, int joint) {
  std::vector<int> frames;
  if (!document.animation) return frames;
  const Animation& animation = *document.animation;
  for (std::size_t t = 0; t < animation.clip->tracks.size(); ++t) {
    const int track_joint =
        t < animation.bound.joint_of_track.size() ? animation.bound.joint_of_track[t] : -1;
    if (joint >= 0 && track_joint != joint) continue;
    for (const Key& key : animation.clip->tracks[t].keys) frames.push_back(key.frame);
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

bool add_overlay_graph(AppState& state, const std::filesystem::path& file) {
  if (!state.document) return false;
  try {
    Document::OverlayGraph overlay{file, read_line_graph(file)};
    state.log.info(file.filename().string() + ": " + std::to_string(overlay.graph.points.size()) +
                   " points, " + std::to_string(overlay.graph.edges.size()) +
                   " edges shown beside the model");
    state.document->graphs.push_back(std::move(overlay));
    ++state.rig_revision;
    return true;
  } catch (const TextFileError& error) {
    state.log.error(error.what());
    state.error_popup = error.what();
    return false;
  }
}

void select_joint(AppState& state, int joint) {
  state.renaming_joint = -1;
  if (state.selected_joint == joint) return;
  state.selected_joint = joint;
  ++state.rig_revision;
}

bool select_joint_by_name(AppState& state, const std::string& name) {
  if (!state.document || !state.document->rig) {
    state.log.error("Cannot select joint '" + name + "': there is no skeleton");
    return false;
  }
  const int joint = state.document->rig->skeleton.find(name);
  if (joint < 0) {
    state.log.error("Cannot select joint '" + name + "': the skeleton has no joint of that name");
    return false;
  }
  select_joint(state, joint);
  return true;
}

std::vector<float> joint_weight_scalars(const Document& document, int joint) {
  if (!document.rig || joint < 0 || joint >= int(document.rig->skeleton.joints.size())) return {};
  const std::vector<VertexInfluences>& influences = document.rig->weights.vertices;
  if (influences.empty()) return {};
  std::vector<float> scalars;
  scalars.reserve(document.mesh.raw_vertex_of.size());
  for (const int raw : document.mesh.raw_vertex_of) {
    float weight = 0.0f;
    if (raw >= 0 && std::size_t(raw) < influences.size()) {
      const VertexInfluences& vertex = influences[std::size_t(raw)];
      for (int slot = 0; slot < kMaxInfluences; ++slot)
        if (vertex.joint[std::size_t(slot)] == joint) weight += vertex.weight[std::size_t(slot)];
    }
    scalars.push_back(weight);
  }
  return scalars;
}

void set_up_axis(AppState& state, UpAxis axis) {
  if (!state.document) return;
  Document& document = *state.document;
  if (document.up_axis.axis != axis) {  // saved with the document: a step of its history
    const UpAxisChoice before = document.up_axis;
    document.up_axis = {axis, "user", "chosen in View > Up Axis"};
    document.history.push(make_up_axis_change(before, document.up_axis));
  } else if (document.up_axis.source != "user") {
    document.up_axis = {axis, "user", "chosen in View > Up Axis"};
  }
  follow_up_axis(state);
}

void follow_up_axis(AppState& state) {
  const UpAxis axis = state.document->up_axis.axis;
  if (state.camera.up_axis() == axis) return;
  state.camera.set_up_axis(axis);
  state.joint_labels.rig_revision = -1;  // heads and feet are found along the up axis
  state.frame_all_requested = true;      // the old view's angles look at the model from elsewhere
  state.document->file.fingerprint_stale = true;
}

bool open_mesh(AppState& state, const std::filesystem::path& file) {
  const Stopwatch watch;
  try {
    Document document;
    document.mesh = load_mesh(file);
    // Kept so that Save As can copy the mesh into a package byte for byte.
    document.file.mesh_bytes = read_file(file);
    document.file.mesh_side_files = read_mesh_side_files(file, document.file.mesh_bytes);
    document.report = compute_mesh_report(document.mesh.raw);
    document.up_axis = document.mesh.up_axis;
    state.camera.set_up_axis(document.up_axis.axis);
    document.load_ms = watch.elapsed_ms();
    for (const auto& warning : document.mesh.warnings) state.log.warning(warning);
    state.log.info(file.filename().string() + ": " + std::to_string(document.report.vertices) +
                   " vertices, " + std::to_string(document.report.faces) + " faces, " +
                   std::to_string(document.report.components) + " component(s), read in " +
                   std::to_string(int(document.load_ms + 0.5)) + " ms");
    state.document = std::move(document);
    ++state.document_revision;
    ++state.rig_revision;
    state.selected_joint = -1;
    state.frame_all_requested = true;
    remember_recent_file(state, file);
    // One of our own exports brings our rig and clips back (docs/formats.md).
    if (!state.document->mesh.file_skeleton.empty() &&
        is_animate3d_gltf(state.document->file.mesh_bytes)) {
      state.log.info(file.filename().string() +
                     " was written by Animate3D: its rig and clips are taken as they are");
      use_file_rig(state);
    }
    return true;
  } catch (const std::runtime_error& error) {  // MeshReadError, or FileError re-reading it
    state.log.error(error.what());
    state.error_popup = std::string(error.what()) +
                        (state.document ? "\n\nThe model that was open stays open." : "");
    return false;
  }
}

SampleCharacter sample_character(const std::filesystem::path& assets) {
  SampleCharacter sample;
  sample.mesh = assets / "elephant.off";
  std::error_code error;
  const auto present = [&error](const std::filesystem::path& file) {
    return std::filesystem::exists(file, error) ? std::optional(file) : std::nullopt;
  };
  // The rig comes whole or not at all: a skeleton without its weights cannot move the skin.
  if (const auto skeleton = present(assets / "elephant.skel")) {
    if (const auto weights = present(assets / "elephant.weights")) {
      sample.skeleton = skeleton;
      sample.weights = weights;
      sample.clip = present(assets / "elephant.a3d");
    }
  }
  return sample;
}

namespace {

// GLFW from glfwInit to glfwTerminate; false when it could not start (no display).
class GlfwSession {
 public:
  GlfwSession() : started_(glfwInit() == GLFW_TRUE) {}
  ~GlfwSession() {
    if (started_) glfwTerminate();
  }
  GlfwSession(const GlfwSession&) = delete;
  GlfwSession& operator=(const GlfwSession&) = delete;
  explicit operator bool() const { return started_; }

 private:
  bool started_;
};

// A window with an OpenGL 3.3 core context, made current on this thread; null when the system
// refused one.
class GlfwWindow {
 public:
  GlfwWindow(int width, int height, const char* title) {
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title, nullptr, nullptr);
    if (window_) glfwMakeContextCurrent(window_);
  }
  ~GlfwWindow() {
    if (window_) glfwDestroyWindow(window_);
  }
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

// Dear ImGui's context and its GLFW and OpenGL 3 backends on a window, styled for the
// application; taken down in the reverse order, each part only if it was set up.
class ImGuiSession {
 public:
  ImGuiSession(GLFWwindow* window, bool unattended) {
    IMGUI_CHECKVERSION();
    context_.reset(ImGui::CreateContext());
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
    // A blinking text cursor would need a frame twice a second while nothing else changes.
    if (!unattended) ImGui::GetIO().ConfigInputTextCursorBlink = false;
    apply_style();
    load_fonts();
    glfw_backend_ = ImGui_ImplGlfw_InitForOpenGL(window, true);
    opengl_backend_ = ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~ImGuiSession() {
    if (opengl_backend_) ImGui_ImplOpenGL3_Shutdown();
    if (glfw_backend_) ImGui_ImplGlfw_Shutdown();
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;

 private:
  struct DestroyContext {
    void operator()(ImGuiContext* context) const { ImGui::DestroyContext(context); }
  };
  std::unique_ptr<ImGuiContext, DestroyContext> context_;  // destroyed after the backends
  bool glfw_backend_ = false, opengl_backend_ = false;
};

// The window's callbacks reach `state` while this lives; after it, they find none (the state
// is destroyed first, its workers joined, before GLFW ends).
class WindowStateBinding {
 public:
  WindowStateBinding(GLFWwindow* window, AppState& state) : window_(window) {
    glfwSetWindowUserPointer(window, &state);
    glfwSetDropCallback(window, on_drop);
    // A job's end wakes the loop at once, so its result is installed and shown without waiting
    // for the next progress frame. glfwPostEmptyEvent may be called from any thread.
    for (Worker* worker : {&state.rig_task.worker, &state.weights_task.worker,
                           &state.library.worker, &state.parts.worker})
      worker->set_on_finished([] { glfwPostEmptyEvent(); });
  }
  ~WindowStateBinding() { glfwSetWindowUserPointer(window_, nullptr); }
  WindowStateBinding(const WindowStateBinding&) = delete;
  WindowStateBinding& operator=(const WindowStateBinding&) = delete;

 private:
  GLFWwindow* window_;
};

// A script is checked whole before the window opens: a bad line never gets as far as a hang.
// Returns false (the error on stderr) for a script that cannot be read.
bool read_requested_script(const GuiRequest& request, std::optional<ScriptRunner>& script) {
  if (!request.script) return true;
  try {
    script.emplace(read_script(*request.script));
    return true;
  } catch (const ScriptError& error) {
    std::cerr << "animate3d: " << error.what() << '\n';
    return false;
  }
}

// The settings file and the recent files in it.
void load_settings(AppState& state) {
  state.settings_file = config_directory() / "settings.json";
  std::string settings_problem;
  state.recent_files = RecentFiles::load(state.settings_file, &settings_problem);
  if (!settings_problem.empty()) state.log.warning(settings_problem);
  state.library.library = read_library_location(state.settings_file);
}

// What the command line asked the window to open and show, carried out: some of it at once,
// some (a clip on a rig the pipeline makes, a joint of it to select) once that rig is
// installed. A failure fails a screenshot or script run with kExitBadInput.
class Launch {
 public:
  Launch(const GuiRequest& request, const SampleCharacter& sample, bool unattended)
      : request_(request),
        sample_(sample),
        unattended_(unattended),
        first_(request.file.value_or(sample.mesh)) {}

  // Opens the file (or the sample) with the rig, clip, overlays and view asked for.
  void start(AppState& state) {
    opened_ = open_document_file(state, first_);
    if (!opened_ && unattended_) {
      std::cerr << "animate3d: " << state.error_popup.value_or("cannot open " + first_.string())
                << '\n';
      exit_code_ = kExitBadInput;
    }
    apply_view_options(state);
    load_graphs(state);
    load_rig_and_clip(state);
    mark_document_saved(state);  // what the command line opened is the unchanged document
    if (request_.dialog == StartDialog::kRecord) open_record_dialog(state);
    if (request_.dialog == StartDialog::kSaveAs) open_save_as_dialog(state);
    if (request_.dialog == StartDialog::kPreferences) open_preferences_dialog(state);
    // A joint named on the command line can only be found once its rig is installed.
    selection_pending_ = opened_ && !request_.select.empty();
  }

  // Called every frame: what waited for the rig the pipeline was making, once it is in.
  void continue_after_rig(AppState& state, bool rig_outstanding) {
    if (rig_outstanding) return;
    if (animation_pending_) {
      animation_pending_ = false;
      start_animation(state);
      if (exit_code_ != kExitOk) return;
    }
    if (selection_pending_) {
      selection_pending_ = false;
      if (!select_joint_by_name(state, request_.select) && request_.screenshot) {
        std::cerr << "animate3d: --select: no joint named '" << request_.select << "' in "
                  << (state.document && state.document->rig ? "the skeleton of "
                                                            : "(no skeleton was made of) ")
                  << first_.filename().string() << '\n';
        exit_code_ = kExitBadInput;
      }
    }
  }

  // Whether a script may act: not while the command line's own requests are pending.
  bool settled() const { return !animation_pending_ && !selection_pending_; }
  int exit_code() const { return exit_code_; }

 private:
  void apply_view_options(AppState& state) {
    const GuiRequest& request = request_;
    if (!request.overlays.empty())
      for (const Overlay overlay : kOverlays)
        show_overlay(state, overlay,
                     std::find(request.overlays.begin(), request.overlays.end(), overlay) !=
                         request.overlays.end());
    if (request.up && opened_) set_up_axis(state, *request.up);
    if (request.view) state.camera.set_view(*request.view);
  }

  void load_graphs(AppState& state) {
    for (const auto& graph : request_.graphs)
      if (opened_ && !add_overlay_graph(state, graph) && request_.screenshot) {
        std::cerr << "animate3d: " << state.error_popup.value_or(graph.string()) << '\n';
        exit_code_ = kExitBadInput;
      }
  }

  // A bad rig or clip named on the command line fails a screenshot run like a bad mesh.
  bool loaded(const AppState& state, bool ok) {
    if (!ok && request_.screenshot) {
      std::cerr << "animate3d: " << state.error_popup.value_or("cannot load the animation") << '\n';
      exit_code_ = kExitBadInput;
    }
    return ok;
  }

  void load_rig_and_clip(AppState& state) {
    const GuiRequest& request = request_;
    // The bundled sample brings its rig and its loop beside it.
    skel_ = request.skel;
    weights_ = request.weights;
    anim_ = request.anim;
    if (!request.file && !skel_ && !request.rig && sample_.skeleton && sample_.weights) {
      skel_ = sample_.skeleton;
      weights_ = sample_.weights;
      if (!anim_) anim_ = sample_.clip;
    }
    bool rig_loaded = false;
    if (opened_ && skel_ && weights_)
      rig_loaded = loaded(state, load_rig_files(state, *skel_, *weights_));
    // --file-rig; our own exports took theirs on opening (open_mesh).
    const bool own_export = opened_ && !skel_ && !request.rig && state.document->rig &&
                            is_animate3d_gltf(state.document->file.mesh_bytes);
    if (opened_ && (request.file_rig || own_export)) {
      rig_loaded = own_export || loaded(state, use_file_rig(state));
      // Its clip plays unless a clip is named.
      if (rig_loaded && !anim_) {
        if (request.frame) set_playback_frame(state, *request.frame);
        if (request.pause) set_playing(state, false);
      }
    }
    if (opened_ && request.rig) start_rig(state);
    // A clip on a rig the pipeline makes is bound once that rig is installed.
    animation_pending_ = opened_ && anim_ && request.rig;
    if (rig_loaded && anim_ && exit_code_ == kExitOk) start_animation(state);
    if (opened_ && !anim_ && is_project_path(first_)) {  // a project brings its own clip
      if (request.frame) set_playback_frame(state, *request.frame);
      if (request.pause) set_playing(state, false);
    }
  }

  void start_animation(AppState& state) {
    if (!loaded(state, load_animation(state, *anim_))) return;
    if (request_.frame) {
      set_playback_frame(state, *request_.frame);
      state.frame_all_requested = true;  // the figure where that frame has carried it
    }
    if (request_.pause) set_playing(state, false);
  }

  const GuiRequest& request_;
  const SampleCharacter& sample_;
  const bool unattended_;
  const std::filesystem::path first_;
  bool opened_ = false;
  std::optional<std::filesystem::path> skel_, weights_, anim_;
  bool animation_pending_ = false;
  bool selection_pending_ = false;
  int exit_code_ = kExitOk;
};

// The window's frames until the user quits, a script ends or a screenshot is written: events,
// the background jobs' results, playback, the script's next line, then a frame drawn only when
// something changed (see frame_pacing.h).
class FrameLoop {
 public:
  FrameLoop(GLFWwindow* window, AppState& state, ViewportResources& viewport,
            const GuiRequest& request, std::optional<ScriptRunner>& script, Launch& launch,
            bool unattended)
      : window_(window),
        state_(state),
        viewport_(viewport),
        request_(request),
        script_(script),
        launch_(launch),
        unattended_(unattended),
        // Played in real time; a screenshot of a chosen frame shows that frame, not a later one.
        advance_time_(!(request.screenshot && request.frame)) {}

  // Returns the run's exit code.
  int run() {
    exit_code_ = launch_.exit_code();
    while (exit_code_ == kExitOk && !state_.quit_requested) {
      FramePacer& pacer = state_.frame_pacer;
      const FrameDemand demand = frame_demand(state_, unattended_);
      take_demand(pacer, demand);
      wait_for_events(demand);
      // The close button asks about unsaved changes first, as Quit does.
      if (glfwWindowShouldClose(window_)) {
        glfwSetWindowShouldClose(window_, GLFW_FALSE);
        request_quit(state_);
        if (state_.quit_requested) break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (!update(now)) break;
      if (!needs_frame(pacer, demand, now)) continue;
      if (!draw_frame(demand)) break;
    }
    return exit_code_;
  }

 private:
  // Sleeps until input, a job's end, its next progress frame or the next timer.
  void wait_for_events(const FrameDemand& demand) {
    if (const std::optional<double> wait =
            wait_seconds(state_.frame_pacer, demand, std::chrono::steady_clock::now());
        !wait)
      glfwWaitEvents();
    else if (*wait > 0.0)
      glfwWaitEventsTimeout(*wait);
    else
      glfwPollEvents();
  }

  // Everything between frames: files dropped, jobs finished, playback, the script's next line.
  // Returns false when the loop is to end (exit_code_ says how).
  bool update(std::chrono::steady_clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - last_tick_).count();
    last_tick_ = now;

    for (const auto& file : std::exchange(state_.pending_opens, {})) open_any(state_, file);
    collect_finished_rig(state_);
    collect_finished_weights(state_);
    update_document_parts(state_);
    collect_library_task(state_);
    tick_project(state_, now);
    step_record(state_, 12.0);  // a UI frame's worth of recording; the window keeps drawing
    if (const std::string title = window_title(state_); title != state_.project.window_title) {
      glfwSetWindowTitle(window_, title.c_str());
      state_.project.window_title = title;
    }
    // `shared` stays until the rig is collected: the worker may finish after the collect.
    rig_outstanding_ = rig_running(state_) || state_.rig_task.shared != nullptr;
    launch_.continue_after_rig(state_, rig_outstanding_);
    if (launch_.exit_code() != kExitOk) {
      exit_code_ = launch_.exit_code();
      return false;
    }
    if (advance_time_) advance_playback(state_, elapsed);
    return step_script();
  }

  // The script's next line, unless a screenshot it asked for is still to be taken.
  bool step_script() {
    if (!script_ || script_shot_ || !launch_.settled()) return true;
    const ScriptAction action = script_->step(state_);
    if (action.kind == ScriptAction::Kind::kFailed) {
      std::cerr << "animate3d: " << action.message << '\n';
      exit_code_ = kExitBadInput;
      return false;
    }
    if (action.kind == ScriptAction::Kind::kQuit) return false;
    if (action.kind == ScriptAction::Kind::kScreenshot) {
      script_shot_ = action;
      script_shot_frames_ = 0;
    }
    // A paced script acts as a user would: what a line did is drawn, and waiting for a job
    // shows its progress a few times a second.
    if (!action.waiting_for_jobs) note_change(state_.frame_pacer);
    return true;
  }

  // Lays the frame out, and renders and shows it when its picture changed or a screenshot
  // needs it. Returns false when the loop is to end (a screenshot taken, or one that failed).
  bool draw_frame(const FrameDemand& demand) {
    FramePacer& pacer = state_.frame_pacer;
    const auto frame_start = std::chrono::steady_clock::now();
    // The whole interval between frames (events, work, drawing, swap) is what a user feels.
    if (state_.frame_times)
      state_.frame_times->push_back(
          std::chrono::duration<float, std::milli>(frame_start - previous_frame_start_).count());
    previous_frame_start_ = frame_start;

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    draw_main_window(state_, viewport_, demand.continuous ? frame_ms_ : shown_frame_ms_);
    ImGui::Render();

    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    ++frame_;
    const std::uint64_t picture =
        picture_hash(*ImGui::GetDrawData(), width, height, viewport_.pictures);
    // A screenshot reads the frame back, so its frames are rendered whatever they show.
    if (!script_shot_ && !request_.screenshot && !needs_render(pacer, demand, picture)) {
      note_frame_work(frame_start);
      return true;
    }
    glViewport(0, 0, width, height);
    glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    if (!take_screenshots()) return false;
    glfwSwapBuffers(window_);
    // The first picture with the mesh in it: what a user waits for after starting the window.
    if (!first_frame_logged_ && state_.document &&
        viewport_.uploaded_revision == state_.document_revision && viewport_.pictures > 0) {
      first_frame_logged_ = true;
      state_.log.info("first frame: " + std::to_string(std::lround(ms_since_process_start())) +
                      " ms after start");
    }
    note_render(pacer, picture);
    note_frame_work(frame_start);
    if (frame_start - shown_at_ >= std::chrono::seconds(1)) {
      shown_frame_ms_ = frame_ms_;
      shown_at_ = frame_start;
    }
    return true;
  }

  // The screenshots due on this rendered frame: the script's, two frames after it asked (the
  // first lays out windows that just appeared), and --screenshot's, which ends the run.
  // Returns false when the loop is to end.
  bool take_screenshots() {
    if (script_shot_ && ++script_shot_frames_ >= 2) {
      glFinish();
      if (!write_screenshot(window_, script_shot_->viewport_only ? &viewport_.framebuffer : nullptr,
                            script_shot_->file, state_)) {
        exit_code_ = kExitCannotWrite;
        return false;
      }
      script_shot_.reset();
    }
    // A screenshot waits for a rig it asked for, so the picture shows the skeleton.
    if (request_.screenshot && frame_ >= request_.frames && !rig_outstanding_) {
      glFinish();
      if (!write_screenshot(window_, request_.viewport_only ? &viewport_.framebuffer : nullptr,
                            *request_.screenshot, state_))
        exit_code_ = kExitCannotWrite;
      return false;
    }
    return true;
  }

  // The frame's own work, not the idle wait before it: for the pacer and the status bar.
  void note_frame_work(std::chrono::steady_clock::time_point frame_start) {
    frame_ms_ =
        std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - frame_start)
            .count();
    note_frame(state_.frame_pacer, frame_start, frame_ms_ / 1000.0);
  }

  GLFWwindow* window_;
  AppState& state_;
  ViewportResources& viewport_;
  const GuiRequest& request_;
  std::optional<ScriptRunner>& script_;
  Launch& launch_;
  const bool unattended_;
  const bool advance_time_;
  int exit_code_ = kExitOk;
  bool rig_outstanding_ = false;
  bool first_frame_logged_ = false;

  std::chrono::steady_clock::time_point last_tick_ = std::chrono::steady_clock::now();
  int frame_ = 0;
  float frame_ms_ = 0.0f;  // the last frame's work, not the idle wait before it
  // What the status bar shows. Where frames are rendered only when their picture changes, it
  // is held for a second: a number new on every frame would make every frame a new picture.
  float shown_frame_ms_ = 0.0f;
  std::chrono::steady_clock::time_point shown_at_{};
  std::optional<ScriptAction> script_shot_;  // a screenshot the script asked for
  int script_shot_frames_ = 0;
  std::chrono::steady_clock::time_point previous_frame_start_ = std::chrono::steady_clock::now();
};

}  // namespace

int run_gui(const GuiRequest& request, const SampleCharacter& sample) {
  std::optional<ScriptRunner> script;
  if (!read_requested_script(request, script)) return kExitBadInput;
  const bool unattended = request.screenshot || script;

  glfwSetErrorCallback(on_glfw_error);
  const GlfwSession glfw;
  if (!glfw) {
    std::cerr << "animate3d: cannot open a window: " << last_glfw_error
              << "\n(no display? on a machine without one, run under xvfb-run)\n";
    return kExitCannotWrite;
  }
  const GlfwWindow window(request.width, request.height, "Animate3D");
  if (!window.get()) {
    std::cerr << "animate3d: cannot create an OpenGL 3.3 window: " << last_glfw_error << '\n';
    return kExitCannotWrite;
  }
  glfwSwapInterval(unattended ? 0 : 1);
  // Before Dear ImGui's backend, which keeps these and calls them after its own.
  install_input_callbacks(window.get());
  const ImGuiSession imgui(window.get(), unattended);

  // Destroyed before the window and GLFW, in the reverse order: the renderers while the
  // context is current, the state's workers joined while glfwPostEmptyEvent still may be
  // called.
  AppState state;
  load_settings(state);
  const WindowStateBinding binding(window.get(), state);
  start_project_session(state, request);

  SceneRenderer renderer;
  SkeletonRenderer skeleton_renderer;
  Framebuffer framebuffer;
  ViewportResources viewport{renderer, skeleton_renderer, framebuffer, -1, -1, -1, std::nullopt, 0};
  state.log.info(std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) +
                 " on " + reinterpret_cast<const char*>(glGetString(GL_RENDERER)));

  Launch launch(request, sample, unattended);
  launch.start(state);
  const int exit_code =
      FrameLoop(window.get(), state, viewport, request, script, launch, unattended).run();
  end_project_session(state, exit_code == kExitOk);
  return exit_code;
}

}  // namespace a3d
