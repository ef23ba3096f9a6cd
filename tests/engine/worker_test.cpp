#include "engine/worker.h"

#include "engine/progress.h"

#include <doctest/doctest.h>
#include <chrono>
#include <thread>

namespace a3d {

TEST_CASE("a worker runs its work on another thread and says when it has finished") {
  Worker worker;
  CHECK_FALSE(worker.running());
  std::atomic<bool> release{false};
  int result = 0;
  std::thread::id worker_thread;
  worker.start([&](const std::atomic<bool>&) {
    while (!release) std::this_thread::yield();
    worker_thread = std::this_thread::get_id();
    result = 42;
  });
  CHECK(worker.running());
  CHECK_FALSE(worker.finished());
  release = true;
  while (!worker.finished()) std::this_thread::yield();
  worker.join();
  CHECK(result == 42);  // visible once finished() said so
  CHECK(worker_thread != std::this_thread::get_id());
  CHECK_FALSE(worker.running());
}

TEST_CASE("the finish callback runs after the work, when finished() already says so") {
  // A window waiting for events is woken by it and must then find the work collectable.
  Worker worker;
  std::atomic<int> calls{0};
  std::atomic<bool> finished_when_called{false};
  worker.set_on_finished([&] {
    finished_when_called = worker.finished();
    ++calls;
  });
  worker.start([](const std::atomic<bool>&) {});
  worker.join();
  CHECK(calls == 1);
  CHECK(finished_when_called);
  worker.start([](const std::atomic<bool>&) {});  // and again for the next work
  worker.join();
  CHECK(calls == 2);
}

TEST_CASE("a cancel request reaches the work through Progress and stops it") {
  Worker worker;
  bool cancelled = false;
  worker.start([&](const std::atomic<bool>& cancel) {
    Progress progress;
    progress.cancel_requested = &cancel;
    try {
      for (;;) progress.step(0.5f);
    } catch (const Cancelled&) {
      cancelled = true;
    }
  });
  worker.request_cancel();
  worker.join();
  CHECK(cancelled);
}

TEST_CASE("destroying a worker stops and waits for work that watches its flag") {
  std::atomic<bool> stopped{false};
  {
    Worker worker;
    worker.start([&](const std::atomic<bool>& cancel) {
      while (!cancel) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      stopped = true;
    });
  }
  CHECK(stopped);
}

TEST_CASE("a progress report that asks to cancel is honoured at once") {
  std::atomic<bool> cancel{false};
  Progress progress;
  progress.cancel_requested = &cancel;
  progress.on_update = [&](float) { cancel = true; };
  CHECK_THROWS_AS(progress.step(0.1f), Cancelled);
}

}  // namespace a3d
