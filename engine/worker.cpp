#include "engine/worker.h"

#if defined(__linux__)
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace a3d {

Worker::~Worker() {
  request_cancel();
  join();
}

void Worker::start(std::function<void(const std::atomic<bool>& cancel_requested)> work) {
  join();
  cancel_requested_ = false;
  finished_ = false;
  thread_ = std::thread([this, work = std::move(work)] {
#if defined(__linux__)
    // Below the window's threads (and the software renderer's), so on a machine with few cores
    // the work waits for a frame instead of a frame waiting for the work. Linux keeps the nice
    // value per thread, and the work's own helper threads inherit it.
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
#endif
    work(cancel_requested_);
    finished_.store(true, std::memory_order_release);
    if (on_finished_) on_finished_();
  });
}

void Worker::join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace a3d
