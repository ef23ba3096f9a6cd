#include "app/gui/application.h"

#include "animation/clip_io.h"
#include "app/document/file_rig_import.h"
#include "app/gui/clip_list.h"
#include "app/gui/glfw_window.h"
#include "app/gui/library_panel.h"
#include "app/gui/panels.h"
#include "app/gui/parts_panel.h"
#include "app/gui/preferences_dialog.h"
#include "app/gui/project_commands.h"
#include "app/gui/record_dialog.h"
#include "app/gui/script.h"
#include "app/gui/window_libraries.h"
#include "engine/file_io.h"
#include "engine/media/image.h"
#include "engine/render/framebuffer.h"
#include "engine/render/gl.h"
#include "engine/render/opengl_library.h"
#include "engine/shared_library.h"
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

}  // namespace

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

  try {
    load_glfw();
    load_opengl();
  } catch (const SharedLibraryError& error) {
    std::cerr << "animate3d: cannot open a window: " << error.what() << '\n';
    return kExitCannotWrite;
  }
  glfwSetErrorCallback(on_glfw_error);
  const GlfwSession glfw;
  if (!glfw) {
    std::cerr << "animate3d: cannot open a window: " << last_glfw_error
              << "\n(no display? on a machine without one, run under xvfb-run)\n";
    return kExitCannotWrite;
  }
  const GlfwWindow window(glfw, request.width, request.height, "Animate3D");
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
