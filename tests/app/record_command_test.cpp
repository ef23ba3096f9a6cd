// The Record AVI dialog's commands, driven step by step as the window's frame loop drives
// them. They need an OpenGL context: CTest runs this under Xvfb (run_under_xvfb.sh).
#include "app/gui/application.h"
#include "app/gui/record_dialog.h"
#include "app/gui/window_libraries.h"

#include "engine/render/gl.h"
#include "engine/render/opengl_library.h"
#include "tests/test_support.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <doctest/doctest.h>

namespace a3d {
namespace {

// A hidden window whose context the export renders in, with the bundled elephant open.
struct RecordApp {
  GLFWwindow* window = nullptr;
  test::ScratchDir dir;
  AppState state;
  RecordApp() {
    // As the window does before its first GLFW call: the libraries are loaded on first use.
    load_glfw();
    load_opengl();
    REQUIRE(glfwInit());
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window = glfwCreateWindow(64, 64, "record test", nullptr, nullptr);
    REQUIRE(window != nullptr);
    glfwMakeContextCurrent(window);
    state.settings_file = dir / "settings.json";
    const std::filesystem::path assets = test::source_dir() / "assets";
    REQUIRE(open_mesh(state, assets / "elephant.off"));
    REQUIRE(load_rig_files(state, assets / "elephant.skel", assets / "elephant.weights"));
    REQUIRE(load_animation(state, assets / "elephant.a3d"));
  }
  ~RecordApp() {
    cancel_record(state);  // the export's GL objects go while the context is current
    glfwDestroyWindow(window);
    glfwTerminate();
  }
};

}  // namespace

TEST_CASE_FIXTURE(RecordApp, "Record fills its form from the document and records step by step") {
  open_record_dialog(state);
  RecordSession& record = state.record;
  CHECK(record.dialog_open);
  CHECK(record.path.ends_with("elephant.avi"));
  CHECK(record.first_frame == state.document->animation->clip->first_frame);
  CHECK(record.last_frame == state.document->animation->clip->last_frame);
  REQUIRE_FALSE(record.codecs.empty());
  CHECK(record.codecs.front().name == "mpeg4");

  record.path = (dir / "tiny.avi").string();
  record.width = 63;  // odd: rounded up
  record.height = 48;
  record.first_frame = 1;
  record.last_frame = 8;
  // The window's own framebuffer binding and viewport survive the export's drawing.
  glViewport(3, 4, 50, 40);
  REQUIRE(start_record(state));
  CHECK(record.width == 64);
  CHECK(record.note.find("rounded up to 64") != std::string::npos);
  CHECK(record_running(state));
  int steps = 0;
  while (record_running(state)) {
    step_record(state, 0.0);  // one frame a step
    ++steps;
    GLint viewport[4];
    glGetIntegerv(GL_VIEWPORT, viewport);
    CHECK(viewport[0] == 3);
    CHECK(viewport[2] == 50);
    GLint framebuffer = -1;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
    CHECK(framebuffer == 0);
    REQUIRE(steps < 100);
  }
  CHECK(steps == 8);
  CHECK(record.error.empty());
  CHECK(std::filesystem::file_size(dir / "tiny.avi") > 0);
  CHECK(record.result.find("tiny.avi") != std::string::npos);
  CHECK(record.result.find("MB") != std::string::npos);
  CHECK(record.result.find("0.33 s") != std::string::npos);  // 8 frames at 24 fps
  // The choices are the document's render settings now (saved with its project).
  CHECK(state.document->file.render.video.width == 64);
  CHECK(state.document->file.render.last_frame == 8);
}

TEST_CASE_FIXTURE(RecordApp, "a cancelled recording leaves no file under the name") {
  open_record_dialog(state);
  state.record.path = (dir / "cancelled.avi").string();
  state.record.width = 64;
  state.record.height = 48;
  REQUIRE(start_record(state));
  step_record(state, 0.0);
  step_record(state, 0.0);
  cancel_record(state);
  CHECK_FALSE(record_running(state));
  CHECK_FALSE(std::filesystem::exists(dir / "cancelled.avi"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    CHECK(entry.path().extension() != ".avi");
}

TEST_CASE_FIXTURE(RecordApp, "a file that cannot be written is reported in the dialog") {
  open_record_dialog(state);
  state.record.path = (dir / "no-such-folder" / "x.avi").string();
  state.record.width = 64;
  state.record.height = 48;
  CHECK_FALSE(start_record(state));
  CHECK_FALSE(record_running(state));
  CHECK(state.record.error.find("Cannot record") != std::string::npos);

  state.record.path = (dir / "x.avi").string();
  state.record.codec = "no-such-codec";
  CHECK_FALSE(start_record(state));
  CHECK_FALSE(state.record.error.empty());
}

}  // namespace a3d
