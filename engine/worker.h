// One piece of long work (the pipeline, weights, an export) on its own thread, so the window
// keeps drawing. The UI starts it, polls finished() each frame, and can ask it to stop; the
// work itself watches the cancel flag (through Progress) and returns early.
#pragma once

#include <atomic>
#include <functional>
#include <thread>

namespace a3d {

class Worker {
 public:
  Worker() = default;
  ~Worker();  // asks the work to stop and waits for it
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Starts `work` on a new thread; waits for any previous work first. The work gets the
  // flag it should watch.
  void start(std::function<void(const std::atomic<bool>& cancel_requested)> work);
  void request_cancel() { cancel_requested_ = true; }
  bool cancel_requested() const { return cancel_requested_; }
  bool running() const { return thread_.joinable() && !finished_; }
  // True once the work has returned; everything it wrote is then visible to this thread.
  bool finished() const { return thread_.joinable() && finished_.load(std::memory_order_acquire); }
  void join();

 private:
  std::thread thread_;
  std::atomic<bool> cancel_requested_{false};
  std::atomic<bool> finished_{false};
};

}  // namespace a3d
