// Times pipeline stages 1-3 (shape frame and grid, solid voxelization, distance transform,
// thinning) on every shared mesh at resolutions 128, 192 and 256 and prints Markdown tables.
// Usage: bench_voxel_stages [shared dir or meshes dir]
//
// Each stage's time is the median of three runs. "peak RSS" is the process's VmHWM after
// the row's runs, reset before each row where the kernel allows (/proc/self/clear_refs), so
// it includes the mesh and everything the process already holds (glibc; Linux). A second table
// counts the thinning's end points on elephant.off for each end-point rule and schedule (the spur
// measurement thinning.cpp quotes).
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/shape_frame.h"
#include "skeleton/voxel_grid.h"
#include "skeleton/voxel_skeleton.h"
#include "tests/bench/bench_support.h"

#include <malloc.h>
#include <algorithm>
#include <array>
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

template <typename Work>
double median_ms(Work work) {
  std::array<double, kRuns> times{};
  for (double& t : times) {
    const a3d::Stopwatch clock;
    work();
    t = clock.elapsed_ms();
  }
  std::sort(times.begin(), times.end());
  return times[kRuns / 2];
}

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
      const double frame_ms =
          median_ms([&] { grid = make_voxel_grid(mesh, compute_shape_frame(mesh), resolution); });
      const double voxelize_ms = median_ms([&] { solid = voxelize_solid(mesh, grid, progress); });
      const double edt_ms =
          median_ms([&] { distance = squared_distance_transform(solid, progress); });
      const double thin_ms =
          median_ms([&] { skeleton = thin_to_curve_skeleton(solid, distance, progress); });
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
  return 0;
}
