#include "app/gui/record_dialog.h"
#include "app/gui/widgets.h"

#include "engine/render/gl.h"
#include "engine/shared_library.h"
#include "engine/stopwatch.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>

namespace a3d {
namespace {

// The export binds its own framebuffer and viewport; the window's drawing expects its own back.
class SavedGlState {
 public:
  SavedGlState() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_);
    glGetIntegerv(GL_VIEWPORT, viewport_);
    glGetFloatv(GL_COLOR_CLEAR_VALUE, clear_);
  }
  ~SavedGlState() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
    glClearColor(clear_[0], clear_[1], clear_[2], clear_[3]);
  }
  SavedGlState(const SavedGlState&) = delete;
  SavedGlState& operator=(const SavedGlState&) = delete;

 private:
  GLint draw_ = 0, read_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
  GLfloat clear_[4] = {0, 0, 0, 0};
};

std::string format_seconds(double seconds) {
  char text[32];
  const int whole = int(seconds + 0.5);
  std::snprintf(text, sizeof text, "%d:%02d", whole / 60, whole % 60);
  return text;
}

void finish_record(AppState& state) {
  RecordSession& record = state.record;
  try {
    record.video->finish();
    const double mb = double(std::filesystem::file_size(record.file)) / (1024.0 * 1024.0);
    const int frames = record.video->frame_count();
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s: %.2f MB, %.2f s (%d frames at %g fps), recorded in %.1f s",
                  record.file.string().c_str(), mb, frames / record.frame_rate, frames,
                  record.frame_rate, record.started.elapsed_seconds());
    record.result = text;
    state.log.info("Recorded " + record.result);
  } catch (const std::exception& error) {
    record.error = "Recording failed: " + std::string(error.what());
    state.log.error(record.error);
  }
  record.video.reset();
  record.scene.reset();
}

}  // namespace

std::string make_even_size(int& width, int& height) {
  std::string note;
  if (width % 2 != 0) {
    ++width;
    note = "Width rounded up to " + std::to_string(width);
  }
  if (height % 2 != 0) {
    ++height;
    note += (note.empty() ? "Height" : ", height") + std::string(" rounded up to ") +
            std::to_string(height);
  }
  if (!note.empty()) note += ": video sizes must be even.";
  return note;
}

void open_record_dialog(AppState& state) {
  RecordSession& record = state.record;
  record.dialog_open = true;
  record.error.clear();
  record.note.clear();
  if (record.codecs.empty()) {
    try {
      record.codecs = list_avi_codecs();
    } catch (const SharedLibraryError& error) {
      record.error = error.what();  // FFmpeg missing: the dialog says so, Record refuses
    }
  }
  if (!state.document || record_running(state)) return;
  const Document& document = *state.document;
  const RenderSettings& render = document.file.render;
  std::filesystem::path beside = document.file.project.empty()
                                     ? std::filesystem::absolute(document.mesh.file)
                                     : document.file.project;
  record.path = beside.replace_extension(".avi").string();
  record.width = render.video.width;
  record.height = render.video.height;
  record.codec = render.video.codec;
  record.quality = render.video.quality;
  record.draw_skeleton = render.draw_skeleton;
  record.dual_quaternion = render.dual_quaternion;
  if (document.animation) {
    const Clip& clip = *document.animation->clip;
    record.first_frame = clip.first_frame;
    record.last_frame = clip.last_frame;
    record.frame_rate = clip.frame_rate;
    record.dual_quaternion =
        document.animation->method == SkinningMethod::kDualQuaternion || render.dual_quaternion;
  } else {
    record.first_frame = 1;  // one turn of the turntable in five seconds
    record.last_frame = 120;
    record.frame_rate = render.video.frame_rate;
  }
}

bool start_record(AppState& state) {
  RecordSession& record = state.record;
  record.error.clear();
  record.result.clear();
  if (record_running(state)) return false;
  if (!state.document) {
    record.error = "No model to record: open one first.";
    return false;
  }
  record.note = make_even_size(record.width, record.height);
  if (record.path.empty()) {
    record.error = "Choose a file to record to.";
    return false;
  }
  Document& document = *state.document;
  auto scene = std::make_unique<RecordScene>();
  scene->mesh = document.mesh;
  const bool weights_fit =
      document.rig && document.rig->weights.vertices.size() == document.mesh.raw.positions.size();
  if (document.rig) scene->skeleton = document.rig->skeleton;
  if (weights_fit) scene->weights = document.rig->weights;
  if (document.animation && weights_fit) scene->clip = *document.animation->clip;

  VideoExportJob job;
  job.mesh = &scene->mesh;
  if (scene->skeleton) job.skeleton = &*scene->skeleton;
  if (scene->weights) job.weights = &*scene->weights;
  if (scene->clip) job.clip = &*scene->clip;
  job.method = record.dual_quaternion ? SkinningMethod::kDualQuaternion : SkinningMethod::kLinear;
  job.camera = state.camera.pose();
  job.up_axis = state.camera.up_axis();
  job.style = state.viewport_style;
  job.style.weights = false;  // the heat map belongs to the viewport's selection, not a preview
  job.draw_skeleton = record.draw_skeleton;
  job.file = record.path;
  job.video.width = record.width;
  job.video.height = record.height;
  job.video.frame_rate = record.frame_rate;
  job.video.codec = record.codec;
  job.video.quality = record.quality;
  job.first_frame = record.first_frame;
  job.last_frame = record.last_frame;

  // What the user chose is kept with the document (and so in its project).
  RenderSettings& render = document.file.render;
  render.video = job.video;
  render.first_frame = job.first_frame;
  render.last_frame = job.last_frame;
  render.draw_skeleton = job.draw_skeleton;
  render.dual_quaternion = record.dual_quaternion;

  if (const std::string problem = job.Validate(); !problem.empty()) {
    record.error = "Cannot record: " + problem;
    return false;
  }
  try {
    SavedGlState saved;
    record.video = std::make_unique<VideoExport>(job);
  } catch (const std::exception& error) {  // VideoError: the file or the codec
    record.error = "Cannot record: " + std::string(error.what());
    state.log.error(record.error);
    return false;
  }
  record.scene = std::move(scene);
  record.file = job.file;
  record.started.restart();
  state.log.info("Recording " + record.file.string() + ": " +
                 std::to_string(record.video->frame_count()) + " frames at " +
                 std::to_string(record.width) + "x" + std::to_string(record.height) + ", " +
                 record.codec + (job.clip ? "" : " (turntable)"));
  return true;
}

bool record_running(const AppState& state) {
  return state.record.video != nullptr;
}

void step_record(AppState& state, double budget_ms) {
  RecordSession& record = state.record;
  if (!record.video) return;
  const Stopwatch watch;
  bool more = true;
  {
    SavedGlState saved;
    try {
      do {
        more = record.video->step();
      } while (more && watch.elapsed_ms() < budget_ms);
    } catch (const std::exception& error) {
      record.error = "Recording failed: " + std::string(error.what());
      state.log.error(record.error);
      record.video->cancel();
      record.video.reset();
      record.scene.reset();
      return;
    }
    if (!more) finish_record(state);
  }
}

void cancel_record(AppState& state) {
  RecordSession& record = state.record;
  if (!record.video) return;
  record.video->cancel();
  record.video.reset();
  record.scene.reset();
  state.log.info("Recording cancelled; nothing was written to " + record.file.string());
}

void draw_record_dialog(AppState& state) {
  RecordSession& record = state.record;
  if (!record.dialog_open) return;
  ImGui::OpenPopup("Record AVI");
  center_next_window();
  ImGui::SetNextWindowSize(ImVec2(560, 0), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Record AVI", nullptr, ImGuiWindowFlags_NoResize)) return;
  const bool running = record_running(state);
  const bool turntable = !state.document || !state.document->animation;

  ImGui::BeginDisabled(running);
  const float field = 380.0f;
  ImGui::SetNextItemWidth(field);
  ImGui::InputText("File", &record.path);
  int size[2] = {record.width, record.height};
  ImGui::SetNextItemWidth(field);
  if (ImGui::InputInt2("Size", size)) {
    record.width = std::clamp(size[0], 16, 7680);
    record.height = std::clamp(size[1], 16, 4320);
    record.note = make_even_size(record.width, record.height);
  }
  float fps = float(record.frame_rate);
  ImGui::SetNextItemWidth(field);
  if (ImGui::InputFloat("Frame rate", &fps, 1.0f, 5.0f, "%g fps"))
    record.frame_rate = std::clamp(double(fps), 1.0, 240.0);
  int range[2] = {record.first_frame, record.last_frame};
  ImGui::SetNextItemWidth(field);
  if (ImGui::InputInt2("Frames", range)) {
    record.first_frame = range[0];
    record.last_frame = std::max(range[1], range[0]);
  }
  if (turntable) {
    ImGui::SameLine();
    ImGui::TextDisabled("(turntable)");
  }
  ImGui::SetNextItemWidth(field);
  std::string current = record.codec;
  for (const VideoCodecInfo& codec : record.codecs)
    if (codec.name == record.codec) current = codec.name + (codec.lossless ? "  (lossless)" : "");
  if (ImGui::BeginCombo("Codec", current.c_str())) {
    for (const VideoCodecInfo& codec : record.codecs) {
      const std::string label =
          codec.name + (codec.lossless ? "  (lossless)  " : "  ") + codec.description;
      if (ImGui::Selectable(label.c_str(), codec.name == record.codec)) record.codec = codec.name;
    }
    ImGui::EndCombo();
  }
  ImGui::SetNextItemWidth(field);
  ImGui::SliderInt("Quality", &record.quality, 1, 100);
  ImGui::Checkbox("Draw skeleton", &record.draw_skeleton);
  ImGui::SameLine(0.0f, 24.0f);
  int method = record.dual_quaternion ? 1 : 0;
  const char* methods[] = {"Linear blend", "Dual quaternion"};
  ImGui::SetNextItemWidth(170.0f);
  if (ImGui::Combo("Skinning", &method, methods, 2)) record.dual_quaternion = method == 1;
  ImGui::EndDisabled();

  if (!record.note.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.78f, 0.35f, 1.0f), "%s", record.note.c_str());
  if (!record.error.empty()) {
    ImGui::PushTextWrapPos(540.0f);
    ImGui::TextColored(kErrorColor, "%s", record.error.c_str());
    ImGui::PopTextWrapPos();
  }
  if (!record.result.empty()) {
    ImGui::PushTextWrapPos(540.0f);
    ImGui::TextColored(ImVec4(0.55f, 0.85f, 0.55f, 1.0f), "Recorded %s", record.result.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Separator();
  if (running) {
    const int done = record.video->frames_done(), total = record.video->frame_count();
    const double elapsed = record.started.elapsed_seconds();
    const double remaining = done > 0 ? elapsed * double(total - done) / double(done) : 0.0;
    char overlay[128];
    std::snprintf(overlay, sizeof overlay, "frame %d of %d", done, total);
    ImGui::ProgressBar(total > 0 ? float(done) / float(total) : 0.0f, ImVec2(-1, 0), overlay);
    ImGui::Text("elapsed %s, about %s left", format_seconds(elapsed).c_str(),
                done > 0 ? format_seconds(remaining).c_str() : "?");
    if (ImGui::Button("Cancel", ImVec2(100, 0))) cancel_record(state);
  } else {
    ImGui::BeginDisabled(!state.document);
    if (ImGui::Button("Record", ImVec2(100, 0))) start_record(state);
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Close", ImVec2(100, 0)) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
      record.dialog_open = false;
      ImGui::CloseCurrentPopup();
    }
  }
  ImGui::EndPopup();
}

}  // namespace a3d
