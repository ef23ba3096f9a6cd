// A small team of threads for the voxel stages' data-parallel loops.
//
// Work is split into chunks that are fixed by the caller's count and grain alone, and every
// chunk writes only its own output, so results are identical whatever the thread count.
// The team lives as long as the stage that made it (no process-wide pool), and the calling
// thread works too. An exception thrown by any chunk (Cancelled, typically) is rethrown by
// run() once every chunk has stopped; the one from the lowest-numbered chunk wins.
#pragma once

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace a3d {

// How [0, count) is cut: `chunks` contiguous pieces of near-equal size.
struct ChunkPlan {
  std::size_t count = 0;
  std::size_t chunks = 0;
  std::size_t begin(std::size_t chunk) const { return count * chunk / chunks; }
  std::size_t end(std::size_t chunk) const { return count * (chunk + 1) / chunks; }
};

// Pieces of at least `grain` items (at least one piece), at most `max_chunks`.
inline ChunkPlan plan_chunks(std::size_t count, std::size_t grain, std::size_t max_chunks) {
  const std::size_t by_grain = count / std::max<std::size_t>(grain, 1);
  return {count, std::clamp<std::size_t>(by_grain, 1, std::max<std::size_t>(max_chunks, 1))};
}

class ThreadTeam {
 public:
  using ChunkFn = std::function<void(std::size_t chunk, std::size_t begin, std::size_t end)>;

  // 0 threads: one per hardware thread (at most 16).
  explicit ThreadTeam(unsigned threads = 0) {
    if (threads == 0) threads = std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
    for (unsigned i = 1; i < threads; ++i) helpers_.emplace_back([this] { help(); });
  }
  ~ThreadTeam() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : helpers_) t.join();
  }
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  unsigned size() const { return unsigned(helpers_.size()) + 1; }

  // A plan with a few chunks per thread (so uneven chunks even out), each >= grain items.
  ChunkPlan plan(std::size_t count, std::size_t grain) const {
    return plan_chunks(count, grain, std::size_t(size()) * 4);
  }

  // Calls fn for every chunk of `plan`, spread over the team, and waits for all of them.
  void run(const ChunkPlan& plan, const ChunkFn& fn) {
    if (plan.count == 0) return;
    if (plan.chunks == 1 || helpers_.empty()) {
      for (std::size_t c = 0; c < plan.chunks; ++c) fn(c, plan.begin(c), plan.end(c));
      return;
    }
    {
      std::lock_guard lock(mutex_);
      job_ = &fn;
      plan_ = plan;
      next_chunk_ = 0;
      unfinished_ = plan.chunks;
      errors_.assign(plan.chunks, nullptr);
      ++generation_;
    }
    wake_.notify_all();
    work_on_current_job();
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return unfinished_ == 0; });
    job_ = nullptr;
    for (auto& error : errors_)
      if (error) std::rethrow_exception(error);
  }

  // Convenience: fn(begin, end) over [0, count) in chunks of at least `grain` items.
  template <class Fn>
  void for_range(std::size_t count, std::size_t grain, Fn&& fn) {
    run(plan(count, grain),
        [&](std::size_t, std::size_t begin, std::size_t end) { fn(begin, end); });
  }

 private:
  void help() {
    std::size_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
      }
      work_on_current_job();
    }
  }

  // Takes chunks until none is left; the last one to finish wakes run().
  void work_on_current_job() {
    for (;;) {
      std::size_t chunk;
      const ChunkFn* fn;
      ChunkPlan plan;
      {
        std::lock_guard lock(mutex_);
        if (job_ == nullptr || next_chunk_ >= plan_.chunks) return;
        chunk = next_chunk_++;
        fn = job_;
        plan = plan_;
      }
      std::exception_ptr error;
      try {
        (*fn)(chunk, plan.begin(chunk), plan.end(chunk));
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(mutex_);
      errors_[chunk] = error;
      if (--unfinished_ == 0) done_.notify_all();
    }
  }

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const ChunkFn* job_ = nullptr;
  ChunkPlan plan_;
  std::size_t next_chunk_ = 0;
  std::size_t unfinished_ = 0;
  std::size_t generation_ = 0;
  bool stopping_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace a3d
