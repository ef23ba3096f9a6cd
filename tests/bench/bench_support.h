// What every benchmark needs: where the test meshes are and which files to run on.
#pragma once

#include "engine/stopwatch.h"

#include <ctime>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace a3d::bench {

inline double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

// The median of `runs` timings of work(), in milliseconds.
template <typename Work>
double median_ms(int runs, Work work) {
  std::vector<double> times;
  for (int run = 0; run < runs; ++run) {
    const Stopwatch watch;
    work();
    times.push_back(watch.elapsed_ms());
  }
  return median(times);
}

// This thread's CPU time, which a machine shared with other work disturbs far less than the
// wall clock.
inline double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) / 1e6;
}

// The meshes folder: `given` (a test-data folder or the meshes folder itself), else the
// test data the build gathered (tests/test_data.cmake).
inline std::filesystem::path meshes_dir(const std::string& given) {
  const std::filesystem::path dir = given.empty() ? ANIMATE3D_TEST_DATA_DIR : given;
  return std::filesystem::is_directory(dir / "meshes") ? dir / "meshes" : dir;
}

// Every .off and .obj file in `dir`, sorted by name so tables keep their order.
inline std::vector<std::filesystem::path> mesh_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && (extension == ".off" || extension == ".obj"))
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A benchmark's main: run(argc, argv), an exception ending it with "NAME: what it says" and the
// exit code `failure`.
template <typename Run>
int guarded_main(const char* name, int failure, Run run, int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", name, error.what());
    return failure;
  }
}

}  // namespace a3d::bench
