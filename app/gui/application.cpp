#include "app/gui/application.h"

#include "app/gui/panels.h"
#include "engine/file_io.h"
#include "engine/image.h"
#include "engine/render/framebuffer.h"
#include "engine/render/gl.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

namespace a3d {
namespace {

constexpr const char* kUiFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

std::string last_glfw_error;  // GLFW reports through a C callback with no user pointer

void on_glfw_error(int code, const char* description) {
  last_glfw_error = std::string(description) + " (GLFW error " + std::to_string(code) + ")";
}

void on_drop(GLFWwindow* window, int count, const char** paths) {
  auto* state = static_cast<AppState*>(glfwGetWindowUserPointer(window));
  for (int i = 0; i < count; ++i) state->pending_opens.emplace_back(paths[i]);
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
  task.started = std::chrono::steady_clock::now();
  // The worker gets its own copy of the mesh: the user may open another file meanwhile.
  task.worker.start([shared = task.shared, mesh = state.document->mesh.raw,
                     params = state.rig_params](const std::atomic<bool>& cancel) {
    try {
      const RigJob job{&mesh, params};
      shared->result = job.Run(
          [&shared](RigStage stage, float fraction) {
            shared->progress[std::size_t(stage)].store(fraction, std::memory_order_relaxed);
          },
          &cancel);
    } catch (const Cancelled&) {
      shared->cancelled = true;
    } catch (const std::exception& error) {
      shared->error = error.what();
    }
  });
  state.log.info("Rigging " + state.document->mesh.file.filename().string() + " at resolution " +
                 std::to_string(state.rig_params.resolution) + "...");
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
    const RigResult& rig = *shared->result;
    state.log.info(state.document->mesh.file.filename().string() + ": " +
                   std::to_string(rig.skeleton.joints.size()) + " joints, " +
                   std::to_string(rig.skeleton.bone_count()) + " bones from " +
                   std::to_string(rig.thinned.points.size()) + " skeleton points in " +
                   std::to_string(int(rig.total_ms + 0.5)) + " ms");
    state.document->rig = std::move(shared->result);
    state.document->rig_params = task.params;
    state.selected_joint = -1;
    ++state.rig_revision;
  }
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

bool open_mesh(AppState& state, const std::filesystem::path& file) {
  const auto start = std::chrono::steady_clock::now();
  try {
    Document document;
    document.mesh = load_mesh(file);
    document.report = compute_mesh_report(document.mesh.raw);
    document.load_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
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
    return true;
  } catch (const MeshReadError& error) {
    state.log.error(error.what());
    state.error_popup = std::string(error.what()) +
                        (state.document ? "\n\nThe model that was open stays open." : "");
    return false;
  }
}

int run_gui(const GuiRequest& request, const std::filesystem::path& sample_mesh) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    std::cerr << "animate3d: cannot open a window: " << last_glfw_error
              << "\n(no display? on a machine without one, run under xvfb-run)\n";
    return kExitCannotWrite;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window =
      glfwCreateWindow(request.width, request.height, "Animate3D", nullptr, nullptr);
  if (!window) {
    std::cerr << "animate3d: cannot create an OpenGL 3.3 window: " << last_glfw_error << '\n';
    glfwTerminate();
    return kExitCannotWrite;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(request.screenshot ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
  apply_style();
  load_fonts();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int exit_code = kExitOk;
  {
    AppState state;
    state.settings_file = config_directory() / "settings.json";
    std::string settings_problem;
    state.recent_files = RecentFiles::load(state.settings_file, &settings_problem);
    if (!settings_problem.empty()) state.log.warning(settings_problem);
    glfwSetWindowUserPointer(window, &state);
    glfwSetDropCallback(window, on_drop);

    SceneRenderer renderer;
    SkeletonRenderer skeleton_renderer;
    Framebuffer framebuffer;
    ViewportResources viewport{renderer, skeleton_renderer, framebuffer, -1, -1};

    state.log.info(std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) +
                   " on " + reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    const std::filesystem::path first = request.file.value_or(sample_mesh);
    const bool opened = open_mesh(state, first);
    if (!opened && request.screenshot) {
      std::cerr << "animate3d: " << state.error_popup.value_or("cannot open " + first.string())
                << '\n';
      exit_code = kExitBadInput;
    }
    if (!request.overlays.empty()) {
      auto shown = [&](const char* name) {
        return std::find(request.overlays.begin(), request.overlays.end(), name) !=
               request.overlays.end();
      };
      state.skeleton_style = {shown("thinned"), shown("pruned"), shown("control"), shown("graph")};
      state.viewport_style.wireframe = shown("wireframe");
      state.viewport_style.xray = shown("xray");
      state.viewport_style.weights = shown("weights");
    }
    if (request.view == "front") state.camera.set_view(OrbitCamera::View::kFront);
    if (request.view == "right") state.camera.set_view(OrbitCamera::View::kRight);
    if (request.view == "top") state.camera.set_view(OrbitCamera::View::kTop);
    for (const auto& graph : request.graphs)
      if (opened && !add_overlay_graph(state, graph) && request.screenshot) {
        std::cerr << "animate3d: " << state.error_popup.value_or(graph.string()) << '\n';
        exit_code = kExitBadInput;
      }
    if (opened && request.rig) start_rig(state);
    // A joint named on the command line can only be found once its rig is installed.
    bool selection_pending = opened && !request.select.empty();

    int frame = 0;
    float frame_ms = 0.0f;  // the last frame's work, not the idle wait before it
    while (exit_code == kExitOk && !glfwWindowShouldClose(window) && !state.quit_requested) {
      // Redraw on input and idle otherwise; while a rig runs, keep drawing its progress.
      if (request.screenshot || rig_running(state))
        glfwPollEvents();
      else
        glfwWaitEventsTimeout(0.25);
      const auto frame_start = std::chrono::steady_clock::now();

      for (const auto& file : std::exchange(state.pending_opens, {})) open_mesh(state, file);
      collect_finished_rig(state);
      // `shared` stays until the rig is collected: the worker may finish after the collect.
      const bool rig_outstanding = rig_running(state) || state.rig_task.shared != nullptr;
      if (selection_pending && !rig_outstanding) {
        selection_pending = false;
        if (!select_joint_by_name(state, request.select) && request.screenshot) {
          std::cerr << "animate3d: --select: no joint named '" << request.select << "' in "
                    << (state.document && state.document->rig ? "the skeleton of "
                                                              : "(no skeleton was made of) ")
                    << first.filename().string() << '\n';
          exit_code = kExitBadInput;
          break;
        }
      }

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      draw_main_window(state, viewport, frame_ms);
      ImGui::Render();

      int width = 0, height = 0;
      glfwGetFramebufferSize(window, &width, &height);
      glViewport(0, 0, width, height);
      glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      ++frame;
      // A screenshot waits for a rig it asked for, so the picture shows the skeleton.
      if (request.screenshot && frame >= request.frames && !rig_outstanding) {
        glFinish();
        if (!write_screenshot(window, request.viewport_only ? &framebuffer : nullptr,
                              *request.screenshot, state))
          exit_code = kExitCannotWrite;
        break;
      }
      glfwSwapBuffers(window);
      frame_ms =
          std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - frame_start)
              .count();
    }
    glfwSetWindowUserPointer(window, nullptr);
  }

  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace a3d
