// When the window draws: the pacing decision as a pure function of what was drawn, what the app
// is doing and the time, and the demand the app's state makes. No window.
#include "app/gui/frame_pacing.h"
#include "app/gui/application.h"
#include "app/gui/project_commands.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <chrono>
#include <thread>

namespace a3d {
namespace {

using std::chrono::milliseconds;

const FrameClock::time_point kStart = FrameClock::time_point() + std::chrono::hours(1);

// Draws frames the way the loop does while they are due at `now`; returns how many it drew.
int draw_due_frames(FramePacer& pacer, const FrameDemand& demand, FrameClock::time_point now,
                    int at_most = 100) {
  int drawn = 0;
  while (drawn < at_most && needs_frame(pacer, demand, now)) {
    note_frame(pacer, now, 0.02);
    now += milliseconds(20);
    ++drawn;
  }
  return drawn;
}

// A pacer whose opening frames are drawn, as after the window's first moments.
FramePacer settled_pacer(const FrameDemand& demand = {}) {
  FramePacer pacer;
  take_demand(pacer, demand);
  draw_due_frames(pacer, demand, kStart);
  return pacer;
}

std::filesystem::path sample_asset(const std::string& name) {
  return test::source_dir() / "assets" / name;
}

}  // namespace

TEST_CASE("a new window draws its first frames, then waits for input without a timeout") {
  FramePacer pacer;
  const FrameDemand idle;
  take_demand(pacer, idle);
  CHECK(draw_due_frames(pacer, idle, kStart) == kSettleFrames);
  CHECK_FALSE(needs_frame(pacer, idle, kStart + std::chrono::hours(2)));
  CHECK_FALSE(next_frame_due(pacer, idle));
  CHECK_FALSE(wait_seconds(pacer, idle, kStart));  // glfwWaitEvents: no CPU while idle
}

TEST_CASE("input is drawn at once, with the frames that let the layout settle, then nothing") {
  const FrameDemand idle;
  FramePacer pacer = settled_pacer(idle);
  const auto now = kStart + std::chrono::seconds(10);
  note_change(pacer);
  CHECK(needs_frame(pacer, idle, now));
  CHECK(*wait_seconds(pacer, idle, now) == 0.0);
  CHECK(draw_due_frames(pacer, idle, now) == kSettleFrames);
  CHECK_FALSE(wait_seconds(pacer, idle, now + milliseconds(100)));
}

TEST_CASE("changes close together share their frames") {
  const FrameDemand idle;
  FramePacer pacer = settled_pacer(idle);
  note_change(pacer);
  note_frame(pacer, kStart, 0.02);  // the frame that handled the input started a job, say
  note_change(pacer, kFramesAfterChange);
  CHECK(draw_due_frames(pacer, idle, kStart) == kSettleFrames - 1);
}

TEST_CASE("unattended runs draw on every pass and never wait") {
  FrameDemand unattended;
  unattended.continuous = true;
  FramePacer pacer = settled_pacer();
  take_demand(pacer, unattended);
  CHECK(draw_due_frames(pacer, unattended, kStart, 50) == 50);
  CHECK(*wait_seconds(pacer, unattended, kStart) == 0.0);
}

TEST_CASE("playback and recording draw every frame") {
  FrameDemand playing;
  playing.animating = true;
  FramePacer pacer = settled_pacer(playing);
  CHECK(draw_due_frames(pacer, playing, kStart, 50) == 50);
}

TEST_CASE("a running job's progress is drawn four times a second, not continuously") {
  FrameDemand working;
  working.working = true;
  FramePacer pacer = settled_pacer(working);
  const auto last = pacer.last_frame;
  CHECK_FALSE(needs_frame(pacer, working, last + milliseconds(200)));
  CHECK(*wait_seconds(pacer, working, last + milliseconds(200)) == doctest::Approx(0.05));
  CHECK(needs_frame(pacer, working, last + milliseconds(250)));
  // Over ten seconds of the job: forty frames.
  int drawn = 0;
  for (auto now = last; now < last + std::chrono::seconds(10); now += milliseconds(10))
    if (needs_frame(pacer, working, now)) {
      note_frame(pacer, now, 0.02);
      ++drawn;
    }
  CHECK(drawn == doctest::Approx(40).epsilon(0.05));
}

TEST_CASE("where frames are dear, progress is drawn less often so the job keeps the machine") {
  FrameDemand working;
  working.working = true;
  FramePacer pacer = settled_pacer(working);
  note_frame(pacer, kStart, 0.25);  // a big mesh on a software renderer
  const double period = 0.25 / kProgressDrawShare;
  CHECK_FALSE(needs_frame(pacer, working, kStart + milliseconds(int(period * 1000) - 10)));
  CHECK(needs_frame(pacer, working, kStart + milliseconds(int(period * 1000) + 1)));
}

TEST_CASE("input while a job runs is drawn at once, as when idle") {
  FrameDemand working;
  working.working = true;
  FramePacer pacer = settled_pacer(working);
  note_change(pacer);  // the user orbits the camera during the rig
  CHECK(needs_frame(pacer, working, pacer.last_frame + milliseconds(1)));
}

TEST_CASE("a job that finishes, playback that stops and a new log line are changes to show") {
  FrameDemand working;
  working.working = true;
  FramePacer pacer = settled_pacer(working);
  const auto later = pacer.last_frame + milliseconds(50);
  REQUIRE_FALSE(needs_frame(pacer, working, later));

  FrameDemand done;  // the worker woke the loop; its result is installed
  take_demand(pacer, done);
  CHECK(draw_due_frames(pacer, done, later) == kFramesAfterChange);
  CHECK_FALSE(next_frame_due(pacer, done));

  FrameDemand playing;
  playing.animating = true;
  take_demand(pacer, playing);
  draw_due_frames(pacer, playing, later, 5);
  take_demand(pacer, done);  // the clip reached its end and stopped
  CHECK(draw_due_frames(pacer, done, later) == kFramesAfterChange);

  FrameDemand logged = done;
  logged.log_lines = 1;  // an autosave, say
  take_demand(pacer, logged);
  CHECK(draw_due_frames(pacer, logged, later) == kFramesAfterChange);
  take_demand(pacer, logged);
  CHECK(draw_due_frames(pacer, logged, later) == 0);
}

TEST_CASE("a timer wakes the loop at its deadline but draws nothing by itself") {
  FrameDemand timer;
  timer.deadline = kStart + std::chrono::seconds(180);
  FramePacer pacer = settled_pacer(timer);
  const auto now = kStart + std::chrono::seconds(60);
  CHECK(*wait_seconds(pacer, timer, now) == doctest::Approx(120.0));
  CHECK_FALSE(needs_frame(pacer, timer, *timer.deadline));
  CHECK(*wait_seconds(pacer, timer, *timer.deadline + std::chrono::seconds(1)) == 0.0);
  // A job's next frame comes first when it is sooner.
  timer.working = true;
  take_demand(pacer, timer);
  draw_due_frames(pacer, timer, now);
  CHECK(*wait_seconds(pacer, timer, now) < 1.0);
}

TEST_CASE("a frame that shows what is on screen already is laid out but not rendered") {
  FramePacer pacer;
  const FrameDemand idle;
  CHECK(needs_render(pacer, idle, 42));  // nothing is on screen yet
  note_render(pacer, 42);
  CHECK_FALSE(needs_render(pacer, idle, 42));  // a frame that settles a change, showing nothing new
  CHECK(needs_render(pacer, idle, 43));
  pacer.present_owed = true;  // the window was uncovered: its pixels are gone
  CHECK(needs_render(pacer, idle, 42));
  note_render(pacer, 42);
  FrameDemand unattended;  // screenshots and scripts render every frame, as they always did
  unattended.continuous = true;
  CHECK(needs_render(pacer, unattended, 42));
}

TEST_CASE("the app's demand: a rig running, a clip playing, a script, the project's timers") {
  test::ScratchDir dir;
  AppState state;
  state.settings_file = dir / "settings.json";
  CHECK_FALSE(frame_demand(state, false).continuous);
  CHECK(frame_demand(state, true).continuous);  // --screenshot, --script
  state.script_paced = true;                    // the script's `pacing interactive`
  CHECK_FALSE(frame_demand(state, true).continuous);
  state.script_paced = false;

  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  REQUIRE(load_animation(state, sample_asset("elephant.a3d")));
  CHECK(frame_demand(state, false).animating);
  set_playing(state, false);
  CHECK_FALSE(frame_demand(state, false).animating);
  const std::size_t lines = frame_demand(state, false).log_lines;
  CHECK(lines == state.log.size());

  CHECK_FALSE(frame_demand(state, false).working);
  start_rig(state);
  REQUIRE(rig_running(state));
  CHECK(frame_demand(state, false).working);
  CHECK(frame_demand(state, false).log_lines > lines);  // "Rigging elephant.off ..."
  while (rig_running(state)) std::this_thread::sleep_for(milliseconds(2));
  CHECK(frame_demand(state, false).working);  // finished, not yet installed: one more frame
  collect_finished_rig(state);
  CHECK_FALSE(frame_demand(state, false).working);
}

TEST_CASE("the project wakes the window for a skipped unsaved-changes check and for autosave") {
  test::ScratchDir dir;
  AppState state;
  state.settings_file = dir / "settings.json";
  CHECK_FALSE(project_deadline(state));  // nothing open
  REQUIRE(open_mesh(state, sample_asset("elephant.off")));
  REQUIRE(load_rig_files(state, sample_asset("elephant.skel"), sample_asset("elephant.weights")));
  mark_document_saved(state);
  state.project.autosave_seconds = 180.0;
  CHECK_FALSE(project_deadline(state));  // saved and checked: the window may sleep

  const auto checked = state.document->file.fingerprinted;
  state.document->file.render.video.width = 640;  // an edit, half a second after the check
  tick_project(state, checked + milliseconds(500));
  REQUIRE(project_deadline(state));
  CHECK(*project_deadline(state) == checked + std::chrono::seconds(1));

  tick_project(state, checked + std::chrono::seconds(1));  // the check the window woke for
  CHECK(has_unsaved_changes(state));
  const auto autosave = state.project.last_autosave + std::chrono::seconds(180);
  REQUIRE(project_deadline(state));
  CHECK(*project_deadline(state) == autosave);
  state.project.autosave_seconds = 0.0;  // autosave off
  CHECK_FALSE(project_deadline(state));
}

}  // namespace a3d
