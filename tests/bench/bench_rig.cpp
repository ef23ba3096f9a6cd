// Times the skeleton pipeline (RigJob) on every shared mesh against CGAL's mean-curvature-flow
// skeleton, and measures how fast a cancelled rig stops. Prints Markdown ready to paste.
//
//   bench_rig [meshes dir]                 everything below, one child process per measurement
//   bench_rig --only-ours FILE [--resolution N] [--runs N] [--one-core]
//   bench_rig --only-cgal FILE
//   bench_rig --cancel-latency FILE [--resolution N] [--trials N]   (N moments per stage)
//
// The voxel stages use every hardware thread and CGAL's flow uses one, so the driver also
// times ours pinned to one core (--one-core): the ratio is ours as the app runs it, the
// one-core column says how much of it is the algorithm rather than the thread count.
//
// Peak memory is the VmHWM of a process, which only ever grows; so each measurement runs in a
// child that does nothing else (this program re-executed with one of the flags above), and
// ours never carries CGAL's peak or the other way round. Children print "@" lines that the
// driver parses; everything else they write passes through.
#include "engine/mesh_io.h"
#include "engine/progress.h"
#include "engine/stopwatch.h"
#include "skeleton/rig.h"
#include "tests/bench/bench_support.h"
#ifdef ANIMATE3D_BENCH_WITH_CGAL
#include "cgal_peer.h"
#endif

#include <sched.h>
#include <time.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace a3d {
namespace {

constexpr int kOurRuns = 5;
constexpr int kCgalRuns = 3;
constexpr double kCgalSingleRunOverMs = 2000.0;
constexpr int kHighResolution = 256;
constexpr int kHighResolutionRuns = 3;
constexpr int kCancelTrials = 5;  // moments per stage
constexpr std::array<const char*, 2> kCancelMeshes = {"man.off", "armadillo.off"};

using bench::median;

// The process's peak resident set in kB, 0 when /proc cannot tell.
long peak_rss_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return 0;
}

// Pins this process (and the threads it starts later) to the first CPU it may use.
bool pin_to_one_core() {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return false;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (!CPU_ISSET(cpu, &allowed)) continue;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    return sched_setaffinity(0, sizeof one, &one) == 0;
  }
  return false;
}

// The CPU time of the whole process (every thread), in ms: on a machine others load, wall time
// measures the queue for a core as much as the work; CPU time is the work alone, on both sides.
double process_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return double(now.tv_sec) * 1e3 + double(now.tv_nsec) * 1e-6;
}

// Other builds on a shared machine slow both sides; the output says how busy it was.
std::string load_average() {
  std::ifstream loadavg("/proc/loadavg");
  std::string one, five, fifteen;
  loadavg >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown CPU";
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string mib(long kb) {
  return fixed(double(kb) / 1024.0, 0);
}

RawMesh read_mesh_file(const std::filesystem::path& file) {
  MeshWarnings warnings;
  return read_raw_mesh(file, warnings);
}

// ---- child modes: each prints "@" lines for the driver ----

// The skeleton stages, the work CGAL's skeleton does too; the skin weights (stage 7) are timed
// by bench_skinning.
constexpr int kSkeletonStages = int(RigStage::kHierarchy) + 1;

int only_ours(const std::filesystem::path& file, int resolution, int runs) {
  const RawMesh mesh = read_mesh_file(file);
  RigJob job{&mesh, RigParams{}};
  job.params.resolution = resolution;
  job.params.skin_weights = false;
  std::array<std::vector<double>, kRigStageCount> stage_ms;
  std::vector<double> total_ms, cpu_ms;
  RigResult last;
  for (int run = 0; run < runs; ++run) {
    const double cpu_before = process_cpu_ms();
    last = job.Run();
    cpu_ms.push_back(process_cpu_ms() - cpu_before);
    for (int s = 0; s < kRigStageCount; ++s)
      stage_ms[std::size_t(s)].push_back(last.stage_ms[std::size_t(s)]);
    total_ms.push_back(last.total_ms);
  }
  std::printf("@faces %zu\n", mesh.triangles.size());
  std::printf("@stage_ms");
  for (const auto& times : stage_ms) std::printf(" %.3f", median(times));
  std::printf("\n@total_ms %.3f\n", median(total_ms));
  std::printf("@cpu_ms %.3f\n", median(cpu_ms));
  std::printf("@counts %zu %zu %zu %zu\n", last.body.solid.inside_count, last.thinned.points.size(),
              last.pruned.points.size(), last.skeleton.joints.size());
  std::printf("@peak_kb %ld\n", peak_rss_kb());
  return 0;
}

#ifdef ANIMATE3D_BENCH_WITH_CGAL
int only_cgal(const std::filesystem::path& file) {
  const RawMesh mesh = read_mesh_file(file);
  const CgalPeerRun run = run_cgal_peer(mesh, kCgalRuns, kCgalSingleRunOverMs);
  if (!run.refused.empty()) {
    std::printf("@refused %s\n", run.refused.c_str());
  } else {
    std::printf("@cgal_ms %.3f %zu\n", median(run.run_ms), run.run_ms.size());
    std::printf("@cgal_cpu_ms %.3f\n", median(run.cpu_ms));
    std::printf("@cgal_skeleton %zu %zu\n", run.skeleton_vertices, run.skeleton_edges);
  }
  std::printf("@peak_kb %ld\n", peak_rss_kb());
  return 0;
}
#endif

// Cancels a rig in every stage at `trials` moments spread evenly over the time the stage took
// in an uncancelled run, and reports, per trial, the time from setting the flag to Run()
// throwing Cancelled as its caller sees it (stack unwinding and the stage's own clean-up
// included, since the UI waits for exactly that). The flag is set from another thread, as
// the window's Cancel button does; the stage it landed in is the last one that reported.
int cancel_latency(const std::filesystem::path& file, int resolution, int trials) {
  const RawMesh mesh = read_mesh_file(file);
  RigJob job{&mesh, RigParams{}};
  job.params.resolution = resolution;
  const RigResult full = job.Run();  // also warms caches and the allocator
  std::printf("@full_ms %.3f\n", full.total_ms);
  for (int planned = 0; planned < kRigStageCount; ++planned) {
    for (int trial = 0; trial < trials; ++trial) {
      const double delay_ms =
          full.stage_ms[std::size_t(planned)] * (double(trial) + 0.5) / double(trials);
      std::atomic<bool> cancel{false};
      std::atomic<int> stage{-1};
      std::atomic<bool> done{false};
      std::atomic<double> thrown_at{-1.0};
      Progress progress;
      progress.cancel_requested = &cancel;
      progress.on_update = [&stage](float f) {
        stage.store(int(rig_stage_at(f).stage), std::memory_order_relaxed);
      };
      const Stopwatch clock;
      std::thread worker([&] {
        try {
          job.Run(progress);
        } catch (const Cancelled&) {
          thrown_at = clock.elapsed_ms();
        }
        done = true;
      });
      while (stage.load() < planned && !done.load())
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      const Stopwatch in_stage;
      while (in_stage.elapsed_ms() < delay_ms && !done.load())
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      const int stage_at_flag = stage.load();
      const double set_at = clock.elapsed_ms();
      cancel = true;
      worker.join();
      const char* landed = stage_at_flag < 0 ? "start" : rig_stage_name(RigStage(stage_at_flag));
      if (thrown_at < 0.0) {
        std::printf("@trial %s %.1f %s finished\n", rig_stage_name(RigStage(planned)), delay_ms,
                    landed);
      } else {
        std::printf("@trial %s %.1f %s %.3f\n", rig_stage_name(RigStage(planned)), delay_ms, landed,
                    thrown_at - set_at);
      }
    }
  }
  std::printf("@peak_kb %ld\n", peak_rss_kb());
  return 0;
}

// ---- driver ----

using Lines = std::map<std::string, std::vector<std::vector<std::string>>>;

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Runs this program with `arguments` and returns its "@" lines, keyed by their first word,
// each split into the words after it. An "@refused" line keeps its reason as one word.
Lines run_child(const std::string& arguments, bool& ok) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string command = shell_quote(self) + " " + arguments;
  Lines lines;
  ok = false;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return lines;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) {
    std::string line(buffer);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (line.empty() || line[0] != '@') {
      std::fprintf(stderr, "%s\n", line.c_str());
      continue;
    }
    std::istringstream words(line.substr(1));
    std::string key;
    words >> key;
    std::vector<std::string> values;
    if (key == "refused") {
      std::string rest;
      std::getline(words, rest);
      values.push_back(rest.substr(rest.find_first_not_of(' ') == std::string::npos
                                       ? rest.size()
                                       : rest.find_first_not_of(' ')));
    } else {
      for (std::string word; words >> word;) values.push_back(word);
    }
    lines[key].push_back(values);
  }
  ok = pclose(pipe) == 0;
  return lines;
}

const std::vector<std::string>* first(const Lines& lines, const std::string& key) {
  const auto found = lines.find(key);
  return found == lines.end() || found->second.empty() ? nullptr : &found->second.front();
}

std::string field(const Lines& lines, const std::string& key, std::size_t index,
                  const std::string& otherwise = "-") {
  const std::vector<std::string>* values = first(lines, key);
  return values && index < values->size() ? (*values)[index] : otherwise;
}

double number(const Lines& lines, const std::string& key, std::size_t index) {
  return std::atof(field(lines, key, index, "0").c_str());
}

struct Row {
  std::string mesh;
  Lines ours;
  bool ours_ok = false;
  Lines cgal;
  bool cgal_ok = false;
  Lines one_core;
  bool one_core_ok = false;
  Lines high;
  bool high_ok = false;
};

// Per mesh and stage: how long Cancelled took to reach the caller once the flag was set.
void print_cancel_latency(const std::vector<std::pair<Lines, bool>>& cancels) {
  std::printf(
      "\nCancel latency (resolution %d): per stage, the flag is set at %d moments spread over "
      "the time the stage took uncancelled, from another thread; latency = flag set to Run() "
      "throwing Cancelled. Grouped by the stage the flag landed in.\n\n",
      RigParams{}.resolution, kCancelTrials);
  std::printf("| mesh | uncancelled ms | stage | trials | median ms | max ms |\n");
  std::printf("|---|---:|---|---:|---:|---:|\n");
  double worst = 0.0;
  std::string worst_where = "-";
  for (std::size_t m = 0; m < kCancelMeshes.size(); ++m) {
    const auto& [lines, ok] = cancels[m];
    if (!ok || !first(lines, "full_ms")) {
      std::printf("| %s | failed or missing | | | | |\n", kCancelMeshes[m]);
      continue;
    }
    std::map<std::string, std::vector<double>> by_stage;
    const auto trials = lines.find("trial");
    if (trials != lines.end())
      for (const std::vector<std::string>& trial : trials->second)
        if (trial.size() >= 4 && trial[3] != "finished")
          by_stage[trial[2]].push_back(std::atof(trial[3].c_str()));
    for (int s = 0; s < kRigStageCount; ++s) {
      const std::string name = rig_stage_name(RigStage(s));
      const auto found = by_stage.find(name);
      if (found == by_stage.end()) continue;
      const double most = *std::max_element(found->second.begin(), found->second.end());
      std::printf("| %s | %s | %s | %zu | %s | %s |\n", kCancelMeshes[m],
                  fixed(number(lines, "full_ms", 0), 1).c_str(), name.c_str(), found->second.size(),
                  fixed(median(found->second), 2).c_str(), fixed(most, 2).c_str());
      if (most >= worst) {
        worst = most;
        worst_where = std::string(kCancelMeshes[m]) + ", " + name;
      }
    }
  }
  std::printf("\nMax cancel latency: %s ms (%s; target under 100 ms: %s).\n",
              fixed(worst, 2).c_str(), worst_where.c_str(), worst < 100.0 ? "met" : "MISSED");
}

int driver(const std::string& command_line, const std::string& dir_argument) {
  const std::filesystem::path dir = bench::meshes_dir(dir_argument);
  const std::vector<std::filesystem::path> files = bench::mesh_files(dir);
  if (files.empty()) {
    std::fprintf(stderr, "bench_rig: no .off or .obj files in %s\n", dir.c_str());
    return 1;
  }
  const std::string load_before = load_average();
  std::vector<Row> rows;
  for (const std::filesystem::path& file : files) {
    Row row;
    row.mesh = file.filename().string();
    std::fprintf(stderr, "bench_rig: %s ours\n", row.mesh.c_str());
    row.ours = run_child("--only-ours " + shell_quote(file.string()), row.ours_ok);
    std::fprintf(stderr, "bench_rig: %s ours on one core\n", row.mesh.c_str());
    row.one_core =
        run_child("--only-ours " + shell_quote(file.string()) + " --one-core", row.one_core_ok);
#ifdef ANIMATE3D_BENCH_WITH_CGAL
    std::fprintf(stderr, "bench_rig: %s CGAL\n", row.mesh.c_str());
    row.cgal = run_child("--only-cgal " + shell_quote(file.string()), row.cgal_ok);
#endif
    std::fprintf(stderr, "bench_rig: %s ours at %d\n", row.mesh.c_str(), kHighResolution);
    row.high = run_child("--only-ours " + shell_quote(file.string()) + " --resolution " +
                             std::to_string(kHighResolution) + " --runs " +
                             std::to_string(kHighResolutionRuns),
                         row.high_ok);
    rows.push_back(std::move(row));
  }
  std::vector<std::pair<Lines, bool>> cancels;  // per kCancelMeshes
  for (const char* name : kCancelMeshes) {
    bool ok = false;
    Lines lines;
    const std::filesystem::path cancel_file = dir / name;
    if (std::filesystem::exists(cancel_file)) {
      std::fprintf(stderr, "bench_rig: cancel latency on %s\n", name);
      lines = run_child("--cancel-latency " + shell_quote(cancel_file.string()), ok);
    }
    cancels.emplace_back(std::move(lines), ok);
  }

  std::printf("Command: `%s`\n\n", command_line.c_str());
  std::printf(
      "Machine: %s, %u hardware threads (nproc), build type %s%s; load average %s "
      "before, %s after\n\n",
      cpu_model().c_str(), std::thread::hardware_concurrency(), ANIMATE3D_BENCH_BUILD_TYPE,
#ifdef NDEBUG
      "",
#else
      " (assertions on: figures are not meaningful, use a Release build)",
#endif
      load_before.c_str(), load_average().c_str());
#ifdef ANIMATE3D_BENCH_WITH_CGAL
  std::printf(
      "Peer: CGAL %s, extract_mean_curvature_flow_skeleton on "
      "Surface_mesh<Simple_cartesian<double>> "
      "with default parameters.\n\n",
      ANIMATE3D_BENCH_CGAL_VERSION);
#else
  std::printf(
      "Peer: CGAL was not found when this benchmark was built; only our figures follow.\n\n");
#endif
  std::printf(
      "Resolution %d (RigParams default). Ours: median of %d runs in one process, each stage's "
      "median taken separately (so they need not add up to the total's median). CGAL: median "
      "of %d runs, 1 when the first takes over %.0f s; the mesh is built and checked outside "
      "the timed region. Peak = VmHWM of a child process that ran only that side. Times in ms.\n\n",
      RigParams{}.resolution, kOurRuns, kCgalRuns, kCgalSingleRunOverMs / 1000.0);
  std::printf(
      "| mesh | faces | voxelize | distance | thinning | pruning | joints | hierarchy | "
      "ours total | ours on 1 core | CGAL | CGAL/ours | ours peak MiB | CGAL peak MiB |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& row : rows) {
    std::printf("| %s | %s |", row.mesh.c_str(), field(row.ours, "faces", 0).c_str());
    if (!row.ours_ok || !first(row.ours, "total_ms")) {
      std::printf(" failed | | | | | | | | | | | |\n");
      continue;
    }
    for (int s = 0; s < kSkeletonStages; ++s) {
      std::printf(" %s |", fixed(number(row.ours, "stage_ms", std::size_t(s)), 1).c_str());
    }
    const double ours_ms = number(row.ours, "total_ms", 0);
    std::printf(" %s | %s |", fixed(ours_ms, 1).c_str(),
                row.one_core_ok && first(row.one_core, "total_ms")
                    ? fixed(number(row.one_core, "total_ms", 0), 1).c_str()
                    : "failed");
    std::string cgal_ms = "-", ratio = "-", cgal_peak = "-";
#ifdef ANIMATE3D_BENCH_WITH_CGAL
    if (first(row.cgal, "refused")) {
      cgal_ms = "refused: " + field(row.cgal, "refused", 0);
    } else if (!row.cgal_ok || !first(row.cgal, "cgal_ms")) {
      cgal_ms = "crashed";
    } else {
      const double peer_ms = number(row.cgal, "cgal_ms", 0);
      cgal_ms = fixed(peer_ms, 1);
      if (field(row.cgal, "cgal_ms", 1) == "1") cgal_ms += " (1 run)";
      ratio = fixed(peer_ms / ours_ms, peer_ms < 10.0 * ours_ms ? 2 : 1) + "x";
    }
    if (first(row.cgal, "peak_kb"))
      cgal_peak = mib(std::atol(field(row.cgal, "peak_kb", 0).c_str()));
#endif
    std::printf(" %s | %s | %s | %s |\n", cgal_ms.c_str(), ratio.c_str(),
                mib(std::atol(field(row.ours, "peak_kb", 0).c_str())).c_str(), cgal_peak.c_str());
  }

  std::printf(
      "\nCPU time, the same runs (the process's, every thread; medians): what each side's work "
      "costs, whatever else the machine runs.\n\n");
  std::printf("| mesh | ours CPU ms | CGAL CPU ms | CGAL/ours CPU |\n");
  std::printf("|---|---:|---:|---:|\n");
  for (const Row& row : rows) {
    if (!row.ours_ok || !first(row.ours, "cpu_ms")) continue;
    const double ours_cpu = number(row.ours, "cpu_ms", 0);
    std::string peer = "-", ratio = "-";
    if (first(row.cgal, "cgal_cpu_ms")) {
      const double peer_cpu = number(row.cgal, "cgal_cpu_ms", 0);
      peer = fixed(peer_cpu, 1);
      ratio = fixed(peer_cpu / ours_cpu, peer_cpu < 10.0 * ours_cpu ? 2 : 1) + "x";
    } else if (first(row.cgal, "refused")) {
      peer = "refused";
    }
    std::printf("| %s | %s | %s | %s |\n", row.mesh.c_str(), fixed(ours_cpu, 1).c_str(),
                peer.c_str(), ratio.c_str());
  }

  std::printf(
      "\nWhat came out (resolution %d): solid voxels, thinned and pruned curve points, "
      "joints; CGAL's skeleton vertices and edges.\n\n",
      RigParams{}.resolution);
  std::printf(
      "| mesh | solid voxels | thinned points | pruned points | joints | CGAL skeleton |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (const Row& row : rows) {
    std::string peer = "-";
    if (first(row.cgal, "cgal_skeleton")) {
      peer = field(row.cgal, "cgal_skeleton", 0) + " v / " + field(row.cgal, "cgal_skeleton", 1) +
             " e";
    }
    std::printf("| %s | %s | %s | %s | %s | %s |\n", row.mesh.c_str(),
                field(row.ours, "counts", 0).c_str(), field(row.ours, "counts", 1).c_str(),
                field(row.ours, "counts", 2).c_str(), field(row.ours, "counts", 3).c_str(),
                peer.c_str());
  }

  std::printf(
      "\nResolution %d, ours only: median of %d runs; peak of its own child process "
      "(target under 1 GB).\n\n",
      kHighResolution, kHighResolutionRuns);
  std::printf(
      "| mesh | voxelize | distance | thinning | pruning | joints | hierarchy | total | "
      "peak MiB | thinned points | pruned points | joints |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  long worst_peak_kb = 0;
  for (const Row& row : rows) {
    std::printf("| %s |", row.mesh.c_str());
    if (!row.high_ok || !first(row.high, "total_ms")) {
      std::printf(" failed | | | | | | | | | | |\n");
      continue;
    }
    for (int s = 0; s < kSkeletonStages; ++s) {
      std::printf(" %s |", fixed(number(row.high, "stage_ms", std::size_t(s)), 1).c_str());
    }
    const long peak_kb = std::atol(field(row.high, "peak_kb", 0).c_str());
    worst_peak_kb = std::max(worst_peak_kb, peak_kb);
    std::printf(" %s | %s | %s | %s | %s |\n", fixed(number(row.high, "total_ms", 0), 1).c_str(),
                mib(peak_kb).c_str(), field(row.high, "counts", 1).c_str(),
                field(row.high, "counts", 2).c_str(), field(row.high, "counts", 3).c_str());
  }
  std::printf("\nLargest peak at %d: %s MiB (target under 1 GB: %s).\n", kHighResolution,
              mib(worst_peak_kb).c_str(),
              worst_peak_kb * 1024L < 1000L * 1000L * 1000L ? "met" : "MISSED");

  print_cancel_latency(cancels);
  return 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_rig [meshes dir]\n"
               "       bench_rig --only-ours FILE [--resolution N] [--runs N] [--one-core]\n"
               "       bench_rig --only-cgal FILE\n"
               "       bench_rig --cancel-latency FILE [--resolution N] [--trials N]\n");
  return 2;
}

int bench_main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string command_line = argv[0];
  for (const std::string& arg : args) command_line += " " + arg;
  if (args.empty() || args[0].rfind("--", 0) != 0) {
    return driver(command_line, args.empty() ? std::string() : args[0]);
  }
  if (args.size() < 2) return usage();
  const std::string mode = args[0];
  const std::filesystem::path file = args[1];
  int resolution = RigParams{}.resolution;
  int runs = kOurRuns;
  int trials = kCancelTrials;
  for (std::size_t i = 2; i < args.size(); ++i) {
    const bool has_value = i + 1 < args.size();
    if (args[i] == "--one-core") {
      if (!pin_to_one_core()) {
        std::fprintf(stderr, "bench_rig: cannot pin to one core\n");
        return 1;
      }
    } else if (args[i] == "--resolution" && has_value) {
      resolution = std::atoi(args[++i].c_str());
    } else if (args[i] == "--runs" && has_value) {
      runs = std::max(1, std::atoi(args[++i].c_str()));
    } else if (args[i] == "--trials" && has_value) {
      trials = std::max(1, std::atoi(args[++i].c_str()));
    } else {
      return usage();
    }
  }
  if (mode == "--only-ours") return only_ours(file, resolution, runs);
  if (mode == "--cancel-latency") return cancel_latency(file, resolution, trials);
  if (mode == "--only-cgal") {
#ifdef ANIMATE3D_BENCH_WITH_CGAL
    return only_cgal(file);
#else
    std::fprintf(stderr, "bench_rig: built without CGAL\n");
    return 1;
#endif
  }
  return usage();
}

}  // namespace
}  // namespace a3d

// A child's failure (an unreadable mesh, a rig that throws) ends that child only; the driver
// prints "failed" in its row.
int main(int argc, char** argv) {
  return a3d::bench::guarded_main("bench_rig", 1, a3d::bench_main, argc, argv);
}
