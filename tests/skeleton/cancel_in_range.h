// For the tests that every stage of a job honours a cancel: the flag is set once the stage
// itself has reported progress, and the job must throw Cancelled before anything after the
// stage reports. No clock: the order of the reports is the evidence.
#pragma once

#include "engine/progress.h"

#include <atomic>

namespace a3d::test {

struct CancelInRange {
  bool cancel_set = false;  // a report fell strictly inside the stage's range
  bool threw_cancelled = false;
  bool reported_after = false;  // a report at or past the stage's end after the flag was set
};

// Runs `run(progress)` with a Progress that sets its cancel flag at the first report strictly
// between `from` and `to` (the stage has begun its own work and said so), then watches for
// reports at `to` or beyond: the stage finishing, or the next one starting. Reports may come
// from several threads at once.
template <class Run>
CancelInRange cancel_in_range(float from, float to, Run&& run) {
  std::atomic<bool> cancel{false}, after{false};
  Progress progress;
  progress.cancel_requested = &cancel;
  progress.on_update = [&, from, to](float fraction) {
    if (cancel.load()) {
      if (fraction >= to) after = true;
    } else if (fraction > from && fraction < to) {
      cancel = true;
    }
  };
  CancelInRange out;
  try {
    run(progress);
  } catch (const Cancelled&) {
    out.threw_cancelled = true;
  }
  out.cancel_set = cancel.load();
  out.reported_after = after.load();
  return out;
}

}  // namespace a3d::test
