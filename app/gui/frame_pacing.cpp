#include "app/gui/frame_pacing.h"

#include <algorithm>

namespace a3d {

void note_change(FramePacer& pacer, int frames) {
  pacer.frames_owed = std::max(pacer.frames_owed, frames);
}

void note_frame(FramePacer& pacer, FrameClock::time_point start, double seconds) {
  pacer.last_frame = start;
  pacer.last_frame_seconds = seconds;
  if (pacer.frames_owed > 0) --pacer.frames_owed;
}

void take_demand(FramePacer& pacer, const FrameDemand& demand) {
  if (demand.working != pacer.seen.working || demand.animating != pacer.seen.animating ||
      demand.log_lines != pacer.seen.log_lines)
    note_change(pacer, kFramesAfterChange);
  pacer.seen = demand;
}

std::optional<FrameClock::time_point> next_frame_due(const FramePacer& pacer,
                                                     const FrameDemand& demand) {
  if (demand.continuous || demand.animating || pacer.frames_owed > 0) return kAtOnce;
  if (demand.working) {
    const double period =
        std::max(kProgressIntervalSeconds, pacer.last_frame_seconds / kProgressDrawShare);
    return pacer.last_frame +
           std::chrono::duration_cast<FrameClock::duration>(std::chrono::duration<double>(period));
  }
  return std::nullopt;
}

bool needs_frame(const FramePacer& pacer, const FrameDemand& demand, FrameClock::time_point now) {
  const std::optional<FrameClock::time_point> due = next_frame_due(pacer, demand);
  return due && *due <= now;
}

std::optional<double> wait_seconds(const FramePacer& pacer, const FrameDemand& demand,
                                   FrameClock::time_point now) {
  std::optional<FrameClock::time_point> wake = next_frame_due(pacer, demand);
  if (demand.deadline) wake = wake ? std::min(*wake, *demand.deadline) : *demand.deadline;
  if (!wake) return std::nullopt;
  return std::max(0.0, std::chrono::duration<double>(*wake - now).count());
}

bool needs_render(const FramePacer& pacer, const FrameDemand& demand, std::uint64_t picture) {
  return demand.continuous || pacer.present_owed || picture != pacer.presented;
}

void note_render(FramePacer& pacer, std::uint64_t picture) {
  pacer.presented = picture;
  pacer.present_owed = false;
}

}  // namespace a3d
