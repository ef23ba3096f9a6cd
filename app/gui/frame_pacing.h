// When the window draws a frame. A frame costs 20-90 ms on a software renderer (the 3D view most
// of it), and the machines the app runs on often have two cores that the pipeline wants too, so
// the window draws when something changed, not continuously, as desktop tools do:
//   - after a change (input, a dropped file, a new log line, a job starting or finishing), a few
//     frames at once, so that Dear ImGui's layout settles (a window that appears is sized in
//     its second frame);
//   - every frame while a clip plays or a recording runs (the picture moves);
//   - a few frames a second while a rig, weights or library job runs, for its progress bar,
//     so that the second core stays the job's;
//   - every frame in unattended runs (--screenshot, --script), which must not wait for input.
// Timers (autosave, the unsaved-changes check) wake the loop without drawing. A frame whose
// picture (Dear ImGui's draw lists, the viewport's picture, the window's size) is the one on
// screen already is laid out but not rendered: most frames that settle a change show nothing
// new, and rendering is what costs.
//
// The decision is a pure function of the pacer (what was drawn, when) and the demand (what the
// app is doing), so it is tested without a window.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace a3d {

using FrameClock = std::chrono::steady_clock;

// Frames drawn at once after input: the one that handles it, then two in which what it changed
// settles (a window that appears is laid out in its first frame and drawn at its size in the
// second).
inline constexpr int kSettleFrames = 3;
// After a change seen once a frame has already shown it (a job that started in that frame, a
// log line it wrote): the two that settle it.
inline constexpr int kFramesAfterChange = 2;
// While a job runs and nothing else changes: its progress four times a second (a progress bar
// needs no more, and each frame is taken from the job on two cores)...
inline constexpr double kProgressIntervalSeconds = 0.25;
// ...or less often where frames are dear, so that drawing takes at most this share of the time.
inline constexpr double kProgressDrawShare = 0.1;

// A frame due at the clock's epoch is due at once: every pass is later.
inline constexpr FrameClock::time_point kAtOnce{};

// What the application is doing, as far as drawing goes; gathered on every pass of the loop.
struct FrameDemand {
  bool continuous = false;    // an unattended run: draw on every pass, never wait
  bool animating = false;     // a clip plays or a recording runs: draw on every pass
  bool working = false;       // a rig, weights or library job runs (or waits to be collected)
  std::size_t log_lines = 0;  // a new message is a change to show
  // When the app must next act with no input (autosave, the unsaved-changes check); none: never.
  std::optional<FrameClock::time_point> deadline;
};

// The loop's memory between passes.
struct FramePacer {
  FrameClock::time_point last_frame{};  // when the last frame drawn started
  double last_frame_seconds = 0.0;      // what drawing it cost
  int frames_owed = kSettleFrames;      // still to draw at once; the first frames are drawn
  FrameDemand seen;                     // the last pass's demand
  std::uint64_t presented = 0;          // a hash of the picture on screen
  bool present_owed = true;             // the window's pixels were lost (exposed): render anyway
};

// Something the user sees has changed (or may have): the next `frames` frames are drawn at once
// (changes close together share their frames).
void note_change(FramePacer& pacer, int frames = kSettleFrames);
// A frame was drawn, starting at `start` and costing `seconds`.
void note_frame(FramePacer& pacer, FrameClock::time_point start, double seconds);
// Takes this pass's demand: a job or playback that started or stopped, or a new log line, is a
// change (kFramesAfterChange).
void take_demand(FramePacer& pacer, const FrameDemand& demand);

// When the next frame is due: at or before now means at once; none means only after a change.
std::optional<FrameClock::time_point> next_frame_due(const FramePacer& pacer,
                                                     const FrameDemand& demand);
// Whether the pass at `now` draws a frame.
bool needs_frame(const FramePacer& pacer, const FrameDemand& demand, FrameClock::time_point now);
// How long the loop may wait for events before its next pass: zero to poll, none to wait for
// input alone.
std::optional<double> wait_seconds(const FramePacer& pacer, const FrameDemand& demand,
                                   FrameClock::time_point now);

// Whether a frame laid out with this picture (a hash) must be rendered and swapped: it differs
// from the one on screen, the screen was lost, or the run is unattended (which renders every
// frame, as screenshots read the frame back).
bool needs_render(const FramePacer& pacer, const FrameDemand& demand, std::uint64_t picture);
void note_render(FramePacer& pacer, std::uint64_t picture);

}  // namespace a3d
