// Wall-clock time since a start, for the figures reports and benchmarks print.
//
// Timings are reported, never asserted: they belong in benchmarks and reports, not in the
// pass/fail logic of a test.
#pragma once

#include <chrono>

namespace a3d {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}

  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  double elapsed_seconds() const { return elapsed_ms() / 1000.0; }
  // The time so far, and the watch starts again from now (for one stage after another).
  double lap_ms() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace a3d
