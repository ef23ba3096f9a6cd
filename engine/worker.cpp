#include "engine/worker.h"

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
    work(cancel_requested_);
    finished_.store(true, std::memory_order_release);
  });
}

void Worker::join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace a3d
