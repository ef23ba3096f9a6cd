// bench_library_store: `library match`'s ranking over 10k models on each store, SQLite and
// PostgreSQL: every model's summary read, ranked by its bound, and only the candidates fetched
// (plan_from_store), against reading every entry and ranking all of them (load_entries and
// plan_from_library). The time starts after the query's descriptor is computed, as
// `library match` reports it. "first match" is a store's first (the summaries read and
// decoded: one `library match` command); "next match" a later one on the same store (the
// summaries kept while the library's revision stays: a batch's or the window's matches). The
// first match's CPU time is this thread's: on SQLite nearly all the work (the library is read
// in this process), on PostgreSQL the client's share only.
//
// The library is bench_library_pruned's: the shared meshes elephant, cow, man, hand, dino,
// homer and armadillo under random rotations, translations, uniform scales, stretched 2-5%
// along random axes and every vertex nudged by up to 0.1% of the size (one descriptor computed
// per variant), and each of those descriptors again with 0.5-5% of its finest cells moved
// (test::perturbed_descriptor), up to MODELS entries, added to each store in one transaction.
// PostgreSQL is a server of the bench's own (tests/postgres_server.h: initdb into a temporary
// folder, a Unix socket only, fsync off). Queries: a new variant of each body (not stored),
// a stored model, and shapes the library does not hold (camel, eight, femur, knot).
// Usage: bench_library_store [MESHES_DIR] [MODELS]
#include "app/document/library_store.h"
#include "bench_support.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/skeleton_library.h"
#include "tests/descriptor_variants.h"
#include "tests/postgres_server.h"

#include <unistd.h>
#include <cstdio>
#include <random>

using namespace a3d;
int main(int argc, char** argv) {
  const std::filesystem::path dir = bench::meshes_dir(argc > 1 ? argv[1] : "");
  const int count = argc > 2 ? std::atoi(argv[2]) : 10000;
  const std::vector<std::string> bodies{"elephant", "cow",   "man",      "hand",
                                        "dino",     "homer", "armadillo"};
  std::vector<RawMesh> meshes;
  for (const auto& name : bodies) {
    MeshWarnings warnings;
    meshes.push_back(read_raw_mesh(dir / (name + ".off"), warnings));
  }

  std::mt19937 rng(2009);
  const Stopwatch build;
  std::vector<LibraryModel> models;
  const int per_variant = 10;
  for (int i = 0; int(models.size()) < count; ++i) {
    const int body = i % int(bodies.size());
    const ShapeDescriptor d =
        compute_shape_descriptor(test::moved_copy(meshes[std::size_t(body)], rng));
    std::uniform_real_distribution<double> rate(0.005, 0.05);
    for (int p = 0; p < per_variant && int(models.size()) < count; ++p) {
      LibraryModel m;
      m.name = bodies[std::size_t(body)] + "_" + std::to_string(models.size() + 1);
      m.source = bodies[std::size_t(body)] + ".off";
      m.descriptor = p == 0 ? d : test::perturbed_descriptor(d, rate(rng), rng);
      // A two-joint skeleton per body: the ranking does not look at it, the average does.
      m.unit_skeleton.joints = {{"root", -1, glm::dvec3(0.5), 0.01},
                                {"tip", 0, glm::dvec3(0.5, 0.5 + 0.01 * body, 0.9), 0.01}};
      m.vertices = int(meshes[std::size_t(body)].positions.size());
      m.triangles = int(meshes[std::size_t(body)].triangles.size());
      models.push_back(std::move(m));
    }
  }
  std::printf("library: %zu models, made in %.1f s\n", models.size(), build.elapsed_ms() / 1000.0);

  struct Query {
    std::string what;
    ShapeDescriptor descriptor;
  };
  std::vector<Query> queries;
  std::mt19937 query_rng(77);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    queries.push_back({"new " + bodies[b] + " variant",
                       compute_shape_descriptor(test::moved_copy(meshes[b], query_rng))});
  queries.push_back({"stored " + models[5].name, models[5].descriptor});
  for (const std::string name : {"camel", "eight", "femur", "knot"}) {
    MeshWarnings warnings;
    queries.push_back({name + " (not held)",
                       compute_shape_descriptor(read_raw_mesh(dir / (name + ".off"), warnings))});
  }

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("bench_library_store_" + std::to_string(getpid()) + ".sqlite");
  std::filesystem::remove(file);
  test::PostgresServer server;
  const std::vector<std::pair<std::string, std::string>> stores{
      {"SQLite", file.string()}, {"PostgreSQL", server.create_database()}};
  // `library rig`'s (no places: only what may be reused or averaged) and `match`'s (--top 10).
  LibraryPruning decision, top10;
  decision.top = 0;
  top10.top = 10;
  for (const auto& [kind, location] : stores) {
    const Stopwatch adding;
    open_library_store(location)->add_models(models);
    std::printf("\n%s: %zu models added in one transaction in %.1f s\n\n", kind.c_str(),
                models.size(), adding.elapsed_ms() / 1000.0);
    std::printf(
        "| %s | decision (best) | read all + rank ms | first match, top 0, ms | its CPU ms | of "
        "it, read "
        "summaries ms | next match, top 0, ms | whole summaries | fetched | next match, top 10, "
        "ms | whole summaries | fetched | same plan |\n",
        kind.c_str());
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    std::vector<double> first_all, next_all;
    for (const Query& q : queries) {
      const std::unique_ptr<LibraryStore> store = open_library_store(location);
      LibraryPlan full;
      std::vector<LibraryEntry> entries;
      const double full_ms = bench::median_ms(1, [&] {
        entries = store->load_entries();
        full = plan_from_library(q.descriptor, entries, {});
      });
      // What one `library match` does: a store opened (not timed), the summaries read and
      // decoded, ranked, the candidates fetched.
      std::vector<double> first_ms, first_cpu_ms, read_ms;
      StorePlan pruned;
      for (int run = 0; run < 3; ++run) {
        const std::unique_ptr<LibraryStore> fresh = open_library_store(location);
        Stopwatch watch;
        const double cpu = bench::thread_cpu_ms();
        pruned = plan_from_store(*fresh, q.descriptor, {}, decision);
        first_cpu_ms.push_back(bench::thread_cpu_ms() - cpu);
        first_ms.push_back(watch.elapsed_ms());
        const std::unique_ptr<LibraryStore> again = open_library_store(location);
        watch.restart();
        (void)again->summaries();
        read_ms.push_back(watch.elapsed_ms());
      }
      // What every later match of a batch or the window does: the summaries kept.
      (void)store->summaries();
      const double next_ms = bench::median_ms(
          5, [&] { pruned = plan_from_store(*store, q.descriptor, {}, decision); });
      StorePlan ten;
      const double ten_ms =
          bench::median_ms(3, [&] { ten = plan_from_store(*store, q.descriptor, {}, top10); });
      const PrunedLibraryPlan& p = pruned.pruned;
      const PrunedLibraryPlan& t = ten.pruned;
      const bool same = p.plan.action == full.action && t.plan.action == full.action &&
                        t.plan.reason == full.reason && t.exact >= 10 &&
                        t.entries[t.plan.ranked[0].entry].id == entries[full.ranked[0].entry].id &&
                        t.plan.ranked[9].similarity == full.ranked[9].similarity &&
                        (full.action == LibraryAction::kCompute ||
                         p.entries[p.plan.ranked[0].entry].id == entries[full.ranked[0].entry].id);
      std::printf(
          "| %s | %s (%s %.3f) | %.0f | %.1f | %.1f | %.1f | %.1f | %zu | %zu | %.1f | %zu | %zu | "
          "%s "
          "|\n",
          q.what.c_str(), library_action_name(full.action),
          entries[full.ranked[0].entry].name.c_str(), full.ranked[0].similarity, full_ms,
          bench::median(first_ms), bench::median(first_cpu_ms), bench::median(read_ms), next_ms,
          p.whole_fetched, p.entries.size(), ten_ms, t.whole_fetched, t.entries.size(),
          same ? "yes" : "NO");
      first_all.push_back(bench::median(first_ms));
      next_all.push_back(next_ms);
    }
    std::printf("\n%s, median over the queries: first match %.1f ms, next match %.1f ms\n",
                kind.c_str(), bench::median(first_all), bench::median(next_all));
  }
  std::filesystem::remove(file);
  std::filesystem::remove(file.string() + "-wal");
  std::filesystem::remove(file.string() + "-shm");
  return 0;
}
