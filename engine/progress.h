// How long-running work reports how far it is and learns that it should stop.
//
// A stage calls update() with the fraction of its own work done and check() often enough
// (every few milliseconds) that a cancelled run stops within 100 ms. Both are cheap when no
// callback or flag is attached.
#pragma once

#include "engine/error.h"

#include <atomic>
#include <functional>
#include <stdexcept>

namespace a3d {

class Cancelled : public Error {
 public:
  Cancelled() : Error(ErrorKind::kCancelled, "cancelled") {}
};

struct Progress {
  std::function<void(float fraction)> on_update;        // may be empty
  const std::atomic<bool>* cancel_requested = nullptr;  // may be null

  void update(float fraction) const {
    if (on_update) on_update(fraction);
  }
  // Throws Cancelled once cancel_requested is set.
  void check() const {
    if (cancel_requested && cancel_requested->load(std::memory_order_relaxed)) throw Cancelled();
  }
  // Both at once, for loops that report as they go; a cancel the report itself triggered is
  // honoured straight away.
  void step(float fraction) const {
    update(fraction);
    check();
  }
  // The Progress of a piece of this work: its 0 to 1 is `from` to `to` here; the same cancel.
  Progress sub(float from, float to) const {
    Progress piece;
    piece.cancel_requested = cancel_requested;
    if (on_update)
      piece.on_update = [report = on_update, from, to](float f) { report(from + (to - from) * f); };
    return piece;
  }
};

}  // namespace a3d
