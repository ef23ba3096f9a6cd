// Times the skin weights stage alone (bind_rig_weights: the body voxelized again at the
// weights' grid, then compute_skin_weights) on every shared mesh and every assimp-testmodels
// character, after the skeleton was made once, untimed. tests/bench/weights_vs_blender.sh runs
// it beside Blender's bone heat on the same surfaces and skeletons (blender_bone_heat.py).
//
//   bench_weights [--runs N] [--threads N] [--resolution N] [--vpr K] [--write-dir DIR] [FILE...]
//
// --resolution and --vpr are the rig's --resolution and weights_voxels_per_radius; --threads 1
// makes the thread-CPU column the whole work.
// Without FILE: the test data's meshes and the characters of the assimp test models. With
// --write-dir, each surface (as read, vertex for vertex) goes to DIR/<name>.off and its
// skeleton to DIR/<name>.skel, for the Blender side. One line per mesh, "@weights" first, so
// a script can parse it: vertices, the median wall and thread-CPU time of N runs, and the
// vertices with no influence (none may be: the figure is printed, never assumed).
#include "engine/mesh_io.h"
#include "skeleton/rig.h"
#include "skeleton/skeleton_io.h"
#include "tests/bench/bench_support.h"

#include <time.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace a3d {
namespace {

// The assimp test models with a body to rig (tests/artist_models.cpp's list and the OBJ
// Wuson), as paths under ANIMATE3D_ASSIMP_MODELS.
constexpr const char* kCharacters[] = {"X/BCN_Epileptic.X", "FBX/animation_with_skeleton.fbx",
                                       "Collada/human.zae", "SMD/WusonSMD.smd",
                                       "MS3D/Wuson.ms3d",   "FBX/spider.fbx",
                                       "OBJ/WusonOBJ.obj"};

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

int run(int argc, char** argv) {
  int runs = 5;
  unsigned threads = 0;
  double weights_vpr = kWeightsVoxelsPerRadius;
  int resolution = 0;
  std::filesystem::path write_dir;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--runs" || arg == "--threads" || arg == "--write-dir" || arg == "--vpr" ||
         arg == "--resolution") &&
        i + 1 < argc) {
      const std::string value = argv[++i];
      if (arg == "--runs") runs = std::max(1, std::atoi(value.c_str()));
      if (arg == "--threads") threads = unsigned(std::max(0, std::atoi(value.c_str())));
      if (arg == "--write-dir") write_dir = value;
      if (arg == "--vpr") weights_vpr = std::atof(value.c_str());
      if (arg == "--resolution") resolution = std::atoi(value.c_str());
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr,
                   "usage: bench_weights [--runs N] [--threads N] [--resolution N] [--vpr K] "
                   "[--write-dir DIR] [FILE...]\n");
      return 1;
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) {
    files = bench::mesh_files(bench::meshes_dir(""));
    for (const char* model : kCharacters)
      files.push_back(std::filesystem::path(ANIMATE3D_ASSIMP_MODELS) / model);
  }
  if (!write_dir.empty()) std::filesystem::create_directories(write_dir);
  for (const std::filesystem::path& file : files) {
    MeshWarnings warnings;
    const RawMesh mesh = read_mesh_file(file, warnings).mesh;
    RigParams params;
    params.threads = threads;
    params.skin_weights = false;
    params.weights_voxels_per_radius = weights_vpr;
    params.resolution = resolution;
    const RigResult rig = RigJob{&mesh, params}.Run();
    std::vector<double> wall, cpu;
    RigResult bound;
    for (int r = 0; r < runs; ++r) {
      bound = rig;  // no weights solid yet: each run voxelizes its own, as the rig does
      const Stopwatch watch;
      const double cpu_start = thread_cpu_ms();
      bind_rig_weights(mesh, params, bound);
      cpu.push_back(thread_cpu_ms() - cpu_start);
      wall.push_back(watch.elapsed_ms());
    }
    int unweighted = 0;
    for (const VertexInfluences& v : bound.weights.vertices) unweighted += v.count() == 0;
    const std::string name = file.stem().string();
    std::printf(
        "@weights %s vertices %zu joints %zu median of %d: wall %.2f ms cpu %.2f ms "
        "unweighted %d unbound %d bleed %.6f\n",
        name.c_str(), mesh.positions.size(), rig.skeleton.joints.size(), runs, bench::median(wall),
        bench::median(cpu), unweighted, bound.weights_report.unbound_vertices,
        bound.weights_report.bleed_fraction);
    std::fflush(stdout);
    if (!write_dir.empty()) {
      write_mesh(write_dir / (name + ".off"), mesh);
      write_skeleton(write_dir / (name + ".skel"), rig.skeleton);
    }
  }
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  return a3d::bench::guarded_main("bench_weights", 2, a3d::run, argc, argv);
}
