// The reading and the voxelize stage of RigJob on the meshes given (or every shared mesh), the
// stage's total and its pieces, each the median of several runs in one process, and prints a
// Markdown table. Usage: bench_large_mesh [--runs N] [MESH... | meshes dir]
//
// "voxelize stage" is prepare_body_solid, what RigJob's first stage runs: the clean-up, the
// parts and their roles, the body's frame and grid, the solid and its pieces joined. The
// pieces are timed again on their own, from the same inputs, so their sum is close to the
// stage and shows where its time goes. "read" is read_raw_mesh, from the file to a RawMesh.
// The CPU columns are the process's CPU time (every thread) over the same runs, medians too: on
// a machine shared with other work they show what the wall times lose to waiting for a core.
#include "engine/mesh_cleanup.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/body_solid.h"
#include "skeleton/part_roles.h"
#include "skeleton/voxel_grid.h"
#include "skeleton/voxel_skeleton.h"
#include "tests/bench/bench_support.h"

#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace a3d;

double process_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return double(now.tv_sec) * 1e3 + double(now.tv_nsec) * 1e-6;
}

// The median wall time of `runs` runs of work(), and in `cpu_ms` their median CPU time.
template <typename Work>
double timed(int runs, double& cpu_ms, Work work) {
  std::vector<double> wall, cpu;
  for (int run = 0; run < runs; ++run) {
    const double cpu_start = process_cpu_ms();
    const Stopwatch watch;
    work();
    wall.push_back(watch.elapsed_ms());
    cpu.push_back(process_cpu_ms() - cpu_start);
  }
  cpu_ms = bench::median(cpu);
  return bench::median(wall);
}

void print_row(const std::filesystem::path& file, int runs) {
  MeshWarnings warnings;
  const RawMesh mesh = read_raw_mesh(file, warnings);
  double read_cpu_ms = 0.0, stage_cpu_ms = 0.0;
  const double read_ms = timed(runs, read_cpu_ms, [&] {
    MeshWarnings ignored;
    read_raw_mesh(file, ignored);
  });
  const BodySolidParams params;
  BodySolid body;
  const double stage_ms =
      timed(runs, stage_cpu_ms, [&] { body = prepare_body_solid(mesh, params); });
  const double clean_ms = bench::median_ms(runs, [&] { clean_mesh(mesh, params.weld_tolerance); });
  const double parts_ms = bench::median_ms(runs, [&] {
    find_model_parts(body.clean.mesh, params.roles, params.contact_resolution, Progress{},
                     params.threads);
  });
  const VoxelGrid grid = body.solid.grid;
  SolidVoxels solid;
  const double solid_ms =
      bench::median_ms(runs, [&] { solid = voxelize_solid(body.body, grid, Progress{}); });
  // Each run joins a fresh copy (connect_solid changes the solid); the copy is in the time.
  const double connect_ms = bench::median_ms(runs, [&] {
    SolidVoxels copy = solid;
    connect_solid(copy, 1.5, 1e-3);
  });
  std::printf(
      "| %s | %zu | %zu | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %d | %zu |\n",
      file.filename().string().c_str(), mesh.positions.size(), mesh.triangles.size(), read_ms,
      read_cpu_ms, stage_ms, stage_cpu_ms, clean_ms, parts_ms, solid_ms, connect_ms,
      body.resolution, body.solid.inside_count);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
      if (runs < 1) {
        std::fprintf(stderr, "bench_large_mesh: --runs takes a count of 1 or more\n");
        return 1;
      }
    } else if (std::filesystem::is_directory(arg)) {
      for (const auto& f : bench::mesh_files(bench::meshes_dir(arg))) files.push_back(f);
    } else {
      files.emplace_back(arg);
    }
  }
  if (files.empty()) files = bench::mesh_files(bench::meshes_dir(""));
  std::printf(
      "| mesh | vertices | faces | read ms | read CPU ms | voxelize stage ms | stage CPU ms | "
      "clean-up ms | parts and roles ms | solid ms | connect ms | res | solid voxels |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  try {
    for (const auto& file : files) print_row(file, runs);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_large_mesh: %s\n", error.what());
    return 2;
  }
  return 0;
}
