// Times File > Save As of man.off with its rig (a 64-voxel rig, as the project tests make it)
// and the document fingerprint the window takes to notice unsaved changes; prints the median
// of several runs. The tests check only that the save completes and the file is whole
// (tests/app/project_commands_test.cpp).
// Usage: bench_project [test-data dir or meshes dir]
#include "app/gui/application.h"
#include "app/gui/project_commands.h"
#include "engine/stopwatch.h"
#include "tests/bench/bench_support.h"

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  using namespace a3d;
  constexpr int kRuns = 7;
  const std::filesystem::path mesh = bench::meshes_dir(argc > 1 ? argv[1] : "") / "man.off";
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("bench_project." + std::to_string(::getpid()));
  std::filesystem::create_directories(scratch);
  AppState state;
  state.settings_file = scratch / "settings.json";
  state.project.recovery_directory = scratch / "recovery";
  if (!open_mesh(state, mesh)) {
    std::fprintf(stderr, "bench_project: cannot open %s\n", mesh.string().c_str());
    return 1;
  }
  state.rig_params.resolution = 64;
  start_rig(state);
  while (rig_running(state)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  collect_finished_rig(state);
  if (!state.document->rig) {
    std::fprintf(stderr, "bench_project: %s did not rig\n", mesh.string().c_str());
    return 1;
  }
  std::vector<double> save_ms, fingerprint_ms;
  for (int run = 0; run < kRuns; ++run) {
    Stopwatch watch;
    if (!save_document_as(state, scratch / ("man-" + std::to_string(run) + ".a3dproj"))) {
      std::fprintf(stderr, "bench_project: the save failed\n");
      return 1;
    }
    save_ms.push_back(watch.lap_ms());
    (void)document_fingerprint(*state.document);
    fingerprint_ms.push_back(watch.lap_ms());
  }
  std::filesystem::remove_all(scratch);
  std::printf("| %s, rig at 64 voxels | median of %d |\n|---|---|\n",
              mesh.filename().string().c_str(), kRuns);
  std::printf("| Save As (ms) | %.1f |\n| fingerprint (ms) | %.1f |\n", bench::median(save_ms),
              bench::median(fingerprint_ms));
  return 0;
}
