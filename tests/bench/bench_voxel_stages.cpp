// Times pipeline stages 1-3 (shape frame and grid, solid voxelization, distance transform,
// thinning) on every shared mesh at resolutions 128, 192 and 256 and prints Markdown tables.
// Usage: bench_voxel_stages [shared dir or meshes dir]
//
// Each stage's time is the median of three runs. "peak RSS" is the process's VmHWM after
// the row's runs, reset before each row where the kernel allows (/proc/self/clear_refs), so
// it includes the mesh and everything the process already holds (glibc; Linux). A second table
// counts the thinning's end points on elephant.off for each end-point rule and schedule (the spur
// measurement thinning.cpp quotes), and a third the cancel latency of each stage on
// armadillo.off: from the flag set at the stage's first progress report to Cancelled caught
// (engine/progress.h promises under 100 ms; tests check only that the cancel is honoured).
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/shape_frame.h"
#include "skeleton/voxel_grid.h"
#include "skeleton/voxel_skeleton.h"
#include "tests/bench/bench_support.h"

#include <malloc.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace a3d;

constexpr int kRuns = 3;
constexpr std::array<int, 3> kResolutions = {128, 192, 256};

// Peak resident set size in MiB (VmHWM), or -1 where /proc is not there.
double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1.0;
}

// Lets the next VmHWM reading start from the current size (Linux 4.0 and later), after
// handing freed heap memory back, so that one row's peak does not carry into the next.
void reset_peak_rss() {
  malloc_trim(0);
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

int end_points(const CurveSkeleton& skeleton) {
  std::set<std::tuple<int, int, int>> points;
  for (const auto& p : skeleton.points) points.insert({p.x, p.y, p.z});
  int ends = 0;
  for (const auto& p : skeleton.points) {
    int neighbours = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          neighbours += (dx || dy || dz) && points.count({p.x + dx, p.y + dy, p.z + dz});
    ends += neighbours == 1;
  }
  return ends;
}

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

void time_stages(const std::vector<std::filesystem::path>& files) {
  std::printf(
      "| mesh | res | grid | frame+grid ms | voxelize ms | EDT ms | thin ms | total ms "
      "| inside voxels | skeleton points | end points | peak RSS MiB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const Progress progress;
  for (const auto& file : files) {
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(file, warnings);
    for (int resolution : kResolutions) {
      reset_peak_rss();
      VoxelGrid grid;
      SolidVoxels solid;
      std::vector<std::uint32_t> distance;
      CurveSkeleton skeleton;
      const double frame_ms = bench::median_ms(
          kRuns, [&] { grid = make_voxel_grid(mesh, compute_shape_frame(mesh), resolution); });
      const double voxelize_ms =
          bench::median_ms(kRuns, [&] { solid = voxelize_solid(mesh, grid, progress); });
      const double edt_ms =
          bench::median_ms(kRuns, [&] { distance = squared_distance_transform(solid, progress); });
      const double thin_ms = bench::median_ms(
          kRuns, [&] { skeleton = thin_to_curve_skeleton(solid, distance, progress); });
      std::printf("| %s | %d | %dx%dx%d | %s | %s | %s | %s | %s | %zu | %zu | %d | %s |\n",
                  file.filename().string().c_str(), resolution, grid.size.x, grid.size.y,
                  grid.size.z, fixed(frame_ms, 1).c_str(), fixed(voxelize_ms, 1).c_str(),
                  fixed(edt_ms, 1).c_str(), fixed(thin_ms, 1).c_str(),
                  fixed(frame_ms + voxelize_ms + edt_ms + thin_ms, 1).c_str(), solid.inside_count,
                  skeleton.points.size(), end_points(skeleton), fixed(peak_rss_mib(), 0).c_str());
      std::fflush(stdout);
    }
  }
}

void count_spurs(const std::filesystem::path& file) {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(file, warnings);
  struct Variant {
    const char* name;
    ThinningSchedule schedule;
    EndPointRule rule;
  };
  const Variant variants[] = {
      {"one at a time, every end point", ThinningSchedule::one_at_a_time,
       EndPointRule::every_end_point},
      {"one at a time, persistent end points", ThinningSchedule::one_at_a_time,
       EndPointRule::persistent_end_point},
      {"directional passes, every end point", ThinningSchedule::directional_passes,
       EndPointRule::every_end_point},
      {"directional passes, centres of maximal balls", ThinningSchedule::directional_passes,
       EndPointRule::medial_end_point},
      {"directional passes, persistent end points (default)", ThinningSchedule::directional_passes,
       EndPointRule::persistent_end_point},
  };
  std::printf("\nEnd points of %s by thinning rule (ms: thinning alone, one run)\n\n",
              file.filename().string().c_str());
  std::printf("| schedule, end points |");
  for (int resolution : kResolutions) std::printf(" %d | ms |", resolution);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < kResolutions.size(); ++i) std::printf("---|---|");
  std::printf("\n");
  const Progress progress;
  std::vector<SolidVoxels> solids;
  std::vector<std::vector<std::uint32_t>> distances;
  for (int resolution : kResolutions) {
    solids.push_back(voxelize_solid(
        mesh, make_voxel_grid(mesh, compute_shape_frame(mesh), resolution), progress));
    distances.push_back(squared_distance_transform(solids.back(), progress));
  }
  for (const Variant& variant : variants) {
    std::printf("| %s |", variant.name);
    for (std::size_t r = 0; r < kResolutions.size(); ++r) {
      ThinningOptions options;
      options.schedule = variant.schedule;
      options.end_points = variant.rule;
      const a3d::Stopwatch clock;
      const CurveSkeleton skeleton =
          thin_to_curve_skeleton(solids[r], distances[r], progress, options);
      const double ms = clock.elapsed_ms();
      std::printf(" %d | %s |", end_points(skeleton), fixed(ms, 0).c_str());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}

// Each stage cancelled at its first progress report, at each resolution: the time from the
// request to Cancelled caught, the longest of three runs.
void cancel_latency(const std::filesystem::path& file) {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(file, warnings);
  std::printf("\nCancel latency on %s (ms, from the request to Cancelled; the longest of %d)\n\n",
              file.filename().string().c_str(), kRuns);
  std::printf("| stage |");
  for (int resolution : kResolutions) std::printf(" %d |", resolution);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < kResolutions.size(); ++i) std::printf("---|");
  std::printf("\n");
  auto latency_ms = [](auto&& stage) {
    double worst = 0.0;
    for (int run = 0; run < kRuns; ++run) {
      std::atomic<bool> flag{false};
      Stopwatch since_request;
      Progress progress;
      progress.cancel_requested = &flag;
      progress.on_update = [&](float) {
        if (!flag.exchange(true)) since_request.restart();
      };
      try {
        stage(progress);
      } catch (const Cancelled&) {
      }
      worst = std::max(worst, flag.load() ? since_request.elapsed_ms() : -1.0);
    }
    return worst;
  };
  std::vector<SolidVoxels> solids;
  std::vector<std::vector<std::uint32_t>> distances;
  std::vector<VoxelGrid> grids;
  for (int resolution : kResolutions) {
    grids.push_back(make_voxel_grid(mesh, compute_shape_frame(mesh), resolution));
    solids.push_back(voxelize_solid(mesh, grids.back(), Progress{}));
    distances.push_back(squared_distance_transform(solids.back(), Progress{}));
  }
  const char* stages[] = {"voxelize", "distance transform", "thinning"};
  for (int stage = 0; stage < 3; ++stage) {
    std::printf("| %s |", stages[stage]);
    for (std::size_t r = 0; r < kResolutions.size(); ++r) {
      const double ms = latency_ms([&](const Progress& p) {
        if (stage == 0) (void)voxelize_solid(mesh, grids[r], p);
        if (stage == 1) (void)squared_distance_transform(solids[r], p);
        if (stage == 2) (void)thin_to_curve_skeleton(solids[r], distances[r], p);
      });
      std::printf(" %s |", ms < 0.0 ? "no report" : fixed(ms, 2).c_str());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = bench::meshes_dir(argc > 1 ? argv[1] : "");
  const auto files = bench::mesh_files(dir);
  if (files.empty()) {
    std::fprintf(stderr, "no meshes in %s\n", dir.string().c_str());
    return 1;
  }
  time_stages(files);
  for (const auto& file : files)
    if (file.filename() == "elephant.off") count_spurs(file);
  for (const auto& file : files)
    if (file.filename() == "armadillo.off") cancel_latency(file);
  return 0;
}
