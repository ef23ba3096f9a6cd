// The comparison in docs/results.md: thesis table 4.1 rebuilt on the shared meshes, with the
// multiresolution Reeb graph (the thesis's baseline), our pipeline, and CGAL's
// mean-curvature-flow skeleton (today's standard peer) side by side.
//
//   bench_results [--meshes DIR] [--graphs DIR] [--runs N] > results-table.md
//       per mesh: counts, median times of N runs (default 5) in this process, the share of
//       joints inside the mesh, and the invariance error; writes DIR/<mesh>.mrg.obj and
//       DIR/<mesh>.cgal.obj for the pictures
//   bench_results --tile OUT.png A.png B.png ...
//       A, B, ... side by side at half size, for the pictures
//
// tests/bench/make_results.sh (`make results`) runs both and the application's screenshots.
#include "engine/line_graph.h"
#include "engine/media/image.h"
#include "engine/mesh_io.h"
#include "engine/mesh_queries.h"
#include "skeleton/reeb_graph.h"
#include "skeleton/rig.h"
#include "tests/bench/bench_support.h"
#ifdef ANIMATE3D_BENCH_WITH_CGAL
#include "cgal_peer.h"
#endif

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace a3d {
namespace {

// A random rotation (uniform), translation (up to a diagonal away) and uniform scale (0.5 to
// 2), and its inverse for mapping results back.
struct Similarity {
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
  double scale = 1.0;
  glm::dvec3 apply(const glm::dvec3& p) const { return scale * (rotation * p) + translation; }
  glm::dvec3 undo(const glm::dvec3& p) const {
    return glm::transpose(rotation) * ((p - translation) / scale);
  }
};

Similarity random_similarity(std::mt19937& random, double diagonal) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const glm::dquat q =
      glm::normalize(glm::dquat(normal(random), normal(random), normal(random), normal(random)));
  Similarity s;
  s.rotation = glm::mat3_cast(q);
  s.translation = diagonal * glm::dvec3(unit(random), unit(random), unit(random));
  s.scale = std::exp2(unit(random));
  return s;
}

RawMesh transformed(RawMesh mesh, const Similarity& s) {
  for (glm::vec3& p : mesh.positions) p = glm::vec3(s.apply(glm::dvec3(p)));
  return mesh;
}

// Symmetric Hausdorff distance between two point sets (each point to the nearest of the
// other set): the largest displacement of a joint when joints are matched by proximity.
double hausdorff(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty() ? 0.0 : INFINITY;
  auto one_way = [](const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
    double worst = 0.0;
    for (const glm::dvec3& p : from) {
      double nearest = INFINITY;
      for (const glm::dvec3& q : to) nearest = std::min(nearest, glm::length(p - q));
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  return std::max(one_way(a, b), one_way(b, a));
}

double share_inside(const RawMesh& mesh, const std::vector<glm::dvec3>& points) {
  if (points.empty()) return 0.0;
  std::size_t inside = 0;
  for (const glm::dvec3& p : points) inside += is_inside(mesh, p);
  return double(inside) / double(points.size());
}

// One method's answer on one mesh: the points compared, how long it took.
struct MethodRun {
  std::optional<std::string> refused;
  std::vector<glm::dvec3> points;
  std::vector<std::pair<int, int>> edges;
  std::vector<double> ms;
};

MethodRun run_ours(const RawMesh& mesh, int runs, RigResult* keep = nullptr) {
  MethodRun run;
  // The skeleton alone, the work the other two do; skin weights are benchmarked elsewhere.
  RigParams params;
  params.skin_weights = false;
  const RigJob job{&mesh, params};
  RigResult result;
  for (int r = 0; r < runs; ++r) {
    try {
      result = job.Run();
    } catch (const RigError& error) {
      run.refused = error.what();
      return run;
    }
    run.ms.push_back(result.total_ms);
  }
  for (const Joint& joint : result.skeleton.joints) run.points.push_back(joint.position);
  for (std::size_t j = 0; j < result.skeleton.joints.size(); ++j)
    if (result.skeleton.joints[j].parent >= 0)
      run.edges.push_back({result.skeleton.joints[j].parent, int(j)});
  if (keep) *keep = std::move(result);
  return run;
}

MethodRun run_mrg(const RawMesh& mesh, int runs) {
  MethodRun run;
  MrgJob job;
  job.mesh = &mesh;
  MultiresolutionReebGraph graph;
  for (int r = 0; r < runs; ++r) {
    graph = job.Run();
    run.ms.push_back(graph.total_ms);
  }
  for (const ReebNode& node : graph.finest().nodes) run.points.push_back(node.position);
  run.edges = graph.finest().edges;
  return run;
}

MethodRun run_cgal([[maybe_unused]] const RawMesh& mesh, [[maybe_unused]] int runs) {
  MethodRun run;
#ifdef ANIMATE3D_BENCH_WITH_CGAL
  CgalPeerRun peer = run_cgal_peer(mesh, runs, INFINITY);
  if (!peer.refused.empty()) {
    run.refused = peer.refused;
    return run;
  }
  run.ms = peer.run_ms;
  run.points = std::move(peer.points);
  run.edges = std::move(peer.edges);
#else
  run.refused = "not built (CGAL or Eigen missing)";
#endif
  return run;
}

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string percent(double fraction) {
  return fixed(100.0 * fraction, 0) + "%";
}

int branch_points(const MethodRun& run) {
  std::vector<int> degree(run.points.size(), 0);
  for (const auto& [a, b] : run.edges) {
    ++degree[std::size_t(a)];
    ++degree[std::size_t(b)];
  }
  return int(std::count_if(degree.begin(), degree.end(), [](int d) { return d >= 3; }));
}

struct Row {
  std::string mesh;
  std::size_t vertices = 0, faces = 0;
  RigResult rig;
  MethodRun ours, mrg, cgal;
  double ours_invariance = 0.0, mrg_invariance = 0.0, cgal_invariance = 0.0;
  bool same_joint_count = true;
  double ours_inside = 0.0, mrg_inside = 0.0, cgal_inside = 0.0;
};

int tile(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_results --tile OUT.png A.png B.png ...\n");
    return 1;
  }
  std::vector<Image> parts;
  for (int i = 3; i < argc; ++i) parts.push_back(read_image(argv[i]));
  constexpr int kGap = 4;
  Image out;
  for (const Image& part : parts) {
    out.width += part.width / 2 + (out.width > 0 ? kGap : 0);
    out.height = std::max(out.height, part.height / 2);
  }
  out.rgba.assign(std::size_t(out.width) * std::size_t(out.height) * 4, 255);
  int left = 0;
  for (const Image& part : parts) {
    // Half size by averaging 2x2 blocks: sharp enough, a quarter of the bytes.
    for (int y = 0; y < part.height / 2; ++y)
      for (int x = 0; x < part.width / 2; ++x)
        for (int c = 0; c < 4; ++c) {
          int sum = 0;
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx)
              sum += part.rgba[(std::size_t(2 * y + dy) * std::size_t(part.width) +
                                std::size_t(2 * x + dx)) *
                                   4 +
                               std::size_t(c)];
          out.rgba[(std::size_t(y) * std::size_t(out.width) + std::size_t(left + x)) * 4 +
                   std::size_t(c)] = std::uint8_t((sum + 2) / 4);
        }
    left += part.width / 2 + kGap;
  }
  write_png(argv[2], out);
  return 0;
}

int compare(const std::string& meshes, const std::filesystem::path& graphs, int runs) {
  std::filesystem::create_directories(graphs);
  std::vector<Row> rows;
  unsigned seed = 20261212;  // fixed: the same motions on every run of the table
  for (const std::filesystem::path& file : bench::mesh_files(bench::meshes_dir(meshes))) {
    std::fprintf(stderr, "bench_results: %s\n", file.filename().c_str());
    MeshWarnings warnings;
    const RawMesh mesh = read_raw_mesh(file, warnings);
    Row row;
    row.mesh = file.filename().string();
    row.vertices = mesh.positions.size();
    row.faces = mesh.triangles.size();
    row.ours = run_ours(mesh, runs, &row.rig);
    row.mrg = run_mrg(mesh, runs);
    row.cgal = run_cgal(mesh, runs);
    row.ours_inside = share_inside(mesh, row.ours.points);
    row.mrg_inside = share_inside(mesh, row.mrg.points);
    row.cgal_inside = share_inside(mesh, row.cgal.points);

    std::mt19937 random(seed++);
    const double diagonal = compute_bounding_box(mesh.positions).diagonal();
    const Similarity motion = random_similarity(random, diagonal);
    const RawMesh moved = transformed(mesh, motion);
    auto invariance = [&](const MethodRun& original, MethodRun again) -> double {
      if (original.refused || again.refused) return NAN;
      for (glm::dvec3& p : again.points) p = motion.undo(p);
      return hausdorff(original.points, again.points) / diagonal;
    };
    const MethodRun ours_moved = run_ours(moved, 1);
    row.same_joint_count = ours_moved.points.size() == row.ours.points.size();
    row.ours_invariance = invariance(row.ours, ours_moved);
    row.mrg_invariance = invariance(row.mrg, run_mrg(moved, 1));
    row.cgal_invariance = row.cgal.refused ? NAN : invariance(row.cgal, run_cgal(moved, 1));

    const std::string stem = file.stem().string();
    write_line_graph(graphs / (stem + ".mrg.obj"), {row.mrg.points, row.mrg.edges},
                     "Multiresolution Reeb graph of " + row.mesh);
    if (!row.cgal.refused)
      write_line_graph(graphs / (stem + ".cgal.obj"), {row.cgal.points, row.cgal.edges},
                       "CGAL mean-curvature-flow skeleton of " + row.mesh);
    rows.push_back(std::move(row));
  }

  std::printf(
      "| mesh | vertices | faces | MRG nodes | thinned points | pruned points | control joints | "
      "threshold | removed by smoothing | CGAL nodes | CGAL branch points |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    const double pruned = double(r.rig.pruned.points.size());
    const std::string cgal_nodes =
        r.cgal.refused ? "refused: " + *r.cgal.refused : std::to_string(r.cgal.points.size());
    const std::string cgal_branches = r.cgal.refused ? "-" : std::to_string(branch_points(r.cgal));
    std::printf("| %s | %zu | %zu | %zu | %zu | %zu | %zu | %.2f | %s | %s | %s |\n",
                r.mesh.c_str(), r.vertices, r.faces, r.mrg.points.size(),
                r.rig.thinned.points.size(), r.rig.pruned.points.size(), r.ours.points.size(),
                RigParams{}.threshold,
                percent(pruned > 0 ? 1.0 - double(r.ours.points.size()) / pruned : 0.0).c_str(),
                cgal_nodes.c_str(), cgal_branches.c_str());
  }
  std::printf("\n");
  std::printf(
      "| mesh | ours ms | MRG ms | CGAL ms | CGAL / ours | inside: ours | MRG | CGAL | "
      "invariance: ours | MRG | CGAL |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  auto invariance_text = [](double value) {
    return std::isnan(value) ? std::string("-") : fixed(100.0 * value, 2) + "%";
  };
  for (const Row& r : rows) {
    const double ours_ms = bench::median(r.ours.ms), mrg_ms = bench::median(r.mrg.ms);
    const std::string cgal_ms = r.cgal.refused ? "-" : fixed(bench::median(r.cgal.ms), 1);
    const std::string ratio =
        r.cgal.refused ? "-" : fixed(bench::median(r.cgal.ms) / ours_ms, 1) + "x";
    std::printf(
        "| %s | %.1f | %.1f | %s | %s | %s | %s | %s | %s%s | %s | %s |\n", r.mesh.c_str(), ours_ms,
        mrg_ms, cgal_ms.c_str(), ratio.c_str(), percent(r.ours_inside).c_str(),
        percent(r.mrg_inside).c_str(), r.cgal.refused ? "-" : percent(r.cgal_inside).c_str(),
        invariance_text(r.ours_invariance).c_str(), r.same_joint_count ? "" : " (count differs)",
        invariance_text(r.mrg_invariance).c_str(), invariance_text(r.cgal_invariance).c_str());
  }
  return 0;
}

}  // namespace
}  // namespace a3d

int main(int argc, char** argv) {
  try {
    if (argc >= 2 && std::string(argv[1]) == "--tile") return a3d::tile(argc, argv);
    std::string meshes;
    std::filesystem::path graphs = "results-graphs";
    int runs = 5;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--meshes" && i + 1 < argc) {
        meshes = argv[++i];
      } else if (arg == "--graphs" && i + 1 < argc) {
        graphs = argv[++i];
      } else if (arg == "--runs" && i + 1 < argc) {
        runs = std::max(1, std::atoi(argv[++i]));
      } else {
        std::fprintf(stderr,
                     "usage: bench_results [--meshes DIR] [--graphs DIR] [--runs N]\n"
                     "       bench_results --tile OUT.png A.png B.png ...\n");
        return 1;
      }
    }
    return a3d::compare(meshes, graphs, runs);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_results: %s\n", error.what());
    return 1;
  }
}
