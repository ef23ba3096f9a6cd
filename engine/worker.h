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
  // Called on the work's thread each time a work has finished, once finished() is true: a
  // window that sleeps until something happens uses it to wake up and collect the result.
  // Set it while no work runs.
  void set_on_finished(std::function<void()> on_finished) { on_finished_ = std::move(on_finished); }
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
  std::function<void()> on_finished_;
};

}  // namespace a3d
