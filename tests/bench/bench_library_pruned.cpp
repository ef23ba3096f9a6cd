// bench_library_pruned: the library's ranking over 10k models from their summaries
// (plan_from_library_pruned) against the full scan of every descriptor (plan_from_library),
// in memory, so it measures the ranking alone: no store, no query descriptor.
//
// The library: the shared meshes elephant, cow, man, hand, dino, homer and armadillo under
// random rotations, translations, uniform scales, stretched 2-5% along random axes and every
// vertex nudged by up to 0.1% of the size (one descriptor computed per variant), and each of
// those descriptors again with 0.5-5% of its finest cells moved (test::perturbed_descriptor),
// up to MODELS entries. The descriptors are kept encoded, as a store keeps them: a fetch
// decodes the ones asked for, and the full scan decodes all of them.
// Queries: a new variant of each body (not stored), a stored model itself, and shapes the
// library does not hold (camel, eight, femur, knot, a torus).
// Times are the ranking thread's CPU time (medians of 3), which a machine shared with other
// work disturbs far less than the wall clock; with nothing else running they are the same.
// Usage: bench_library_pruned [MESHES_DIR] [MODELS] [FIRST_LEVELS]
#include "bench_support.h"
#include "engine/mesh_io.h"
#include "engine/stopwatch.h"
#include "skeleton/descriptor_bound.h"
#include "skeleton/skeleton_library.h"
#include "tests/descriptor_variants.h"
#include "tests/synthetic_meshes.h"

#include <cstdio>
#include <ctime>
#include <random>

using namespace a3d;
namespace {

// The median of 3 runs of work(), in milliseconds of this thread's CPU time.
template <typename Work>
double median_cpu_ms(Work work) {
  std::vector<double> times;
  for (int run = 0; run < 3; ++run) {
    const double start = bench::thread_cpu_ms();
    work();
    times.push_back(bench::thread_cpu_ms() - start);
  }
  return bench::median(times);
}

// A two-joint skeleton per body: the ranking does not look at it, the average does.
Skeleton stick(int body) {
  Skeleton s;
  s.joints.push_back({"root", -1, glm::dvec3(0.5), 0.01});
  s.joints.push_back({"tip", 0, glm::dvec3(0.5, 0.5 + 0.01 * body, 0.9), 0.01});
  return s;
}

struct Stored {
  std::int64_t id;
  std::string name;
  int body;
  std::vector<std::uint8_t> descriptor;  // encoded
};

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = bench::meshes_dir(argc > 1 ? argv[1] : "");
  const int count = argc > 2 ? std::atoi(argv[2]) : 10000;
  const int first_levels = argc > 3 ? std::atoi(argv[3]) : kFirstBoundLevels;
  const std::vector<std::string> bodies{"elephant", "cow",   "man",      "hand",
                                        "dino",     "homer", "armadillo"};
  std::vector<RawMesh> meshes;
  for (const auto& name : bodies) {
    MeshWarnings warnings;
    meshes.push_back(read_raw_mesh(dir / (name + ".off"), warnings));
  }

  std::mt19937 rng(2009);
  const Stopwatch build;
  std::vector<Stored> stored;
  std::vector<SummaryEntry> summaries;
  const int per_variant = 10;
  for (int i = 0; int(stored.size()) < count; ++i) {
    const int body = i % int(bodies.size());
    const ShapeDescriptor d =
        compute_shape_descriptor(test::moved_copy(meshes[std::size_t(body)], rng));
    std::uniform_real_distribution<double> rate(0.005, 0.05);
    for (int p = 0; p < per_variant && int(stored.size()) < count; ++p) {
      const ShapeDescriptor v = p == 0 ? d : test::perturbed_descriptor(d, rate(rng), rng);
      const std::int64_t id = std::int64_t(stored.size()) + 1;
      stored.push_back(
          {id, bodies[std::size_t(body)] + "_" + std::to_string(id), body, encode_descriptor(v)});
      summaries.push_back({id, summarize_descriptor(v)});
    }
  }
  std::size_t descriptor_bytes = 0, summary_bytes = 0;
  for (const Stored& s : stored) descriptor_bytes += s.descriptor.size();
  for (const SummaryEntry& s : summaries)
    summary_bytes += encode_descriptor_summary(s.summary).size();
  std::printf("library: %zu models, descriptors %.1f MB, summaries %.1f MB, built in %.1f s\n",
              stored.size(), double(descriptor_bytes) / 1e6, double(summary_bytes) / 1e6,
              build.elapsed_ms() / 1000.0);
  std::printf("first bound from levels 1 to %d, tightened from levels 1 to %d\n\n", first_levels,
              kWholeSummaryLevels);

  const auto entry_of = [&](const Stored& s) {
    LibraryEntry e;
    e.id = s.id;
    e.name = s.name;
    e.descriptor = decode_descriptor(s.descriptor);
    e.skeleton = stick(s.body);
    return e;
  };
  std::size_t fetched = 0;
  const FetchLibraryEntries fetch = [&](const std::vector<std::int64_t>& ids) {
    std::vector<LibraryEntry> out;
    for (std::int64_t id : ids) out.push_back(entry_of(stored[std::size_t(id - 1)]));
    fetched += out.size();
    return out;
  };

  struct Query {
    std::string what;
    ShapeDescriptor descriptor;
  };
  std::vector<Query> queries;
  std::mt19937 query_rng(77);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    queries.push_back({"new " + bodies[b] + " variant",
                       compute_shape_descriptor(test::moved_copy(meshes[b], query_rng))});
  queries.push_back({"stored " + stored[5].name, decode_descriptor(stored[5].descriptor)});
  for (const std::string name : {"camel", "eight", "femur", "knot"}) {
    MeshWarnings warnings;
    queries.push_back({name + " (not held)",
                       compute_shape_descriptor(read_raw_mesh(dir / (name + ".off"), warnings))});
  }
  queries.push_back({"torus (not held)", compute_shape_descriptor(test::make_torus(1.0f, 0.3f))});

  std::printf(
      "| query | decision (best) | full scan ms | pruned ms | fetched | tightened | fetches | same "
      "plan | top 0 ms | top 0 fetched |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---|---:|---:|\n");
  std::vector<double> full_all, pruned_all, decision_all;
  LibraryPruning pruning;
  pruning.first_levels = first_levels;
  for (const Query& q : queries) {
    LibraryPlan full;
    std::vector<LibraryEntry> entries;
    const double full_ms = median_cpu_ms([&] {
      entries.clear();
      entries.reserve(stored.size());
      for (const Stored& s : stored) entries.push_back(entry_of(s));
      full = plan_from_library(q.descriptor, entries, {});
    });
    PrunedLibraryPlan pruned;
    std::size_t pruned_fetched = 0;
    const double pruned_ms = median_cpu_ms([&] {
      fetched = 0;
      pruned = plan_from_library_pruned(q.descriptor, summaries, fetch, {}, pruning);
      pruned_fetched = fetched;
    });
    // Asked for no places: the decision alone (reuse, average or compute).
    PrunedLibraryPlan decision;
    LibraryPruning decision_only = pruning;
    decision_only.top = 0;
    std::size_t decision_fetched = 0;
    const double decision_ms = median_cpu_ms([&] {
      fetched = 0;
      decision = plan_from_library_pruned(q.descriptor, summaries, fetch, {}, decision_only);
      decision_fetched = fetched;
    });
    const bool same =
        pruned.plan.action == full.action && pruned.plan.reason == full.reason &&
        pruned.plan.used == full.used && pruned.exact >= 1 &&
        pruned.entries[pruned.plan.ranked[0].entry].id == entries[full.ranked[0].entry].id &&
        pruned.plan.ranked[0].similarity == full.ranked[0].similarity;
    std::printf("| %s | %s (%s %.3f) | %.1f | %.1f | %zu | %zu | %zu | %s | %.1f | %zu |\n",
                q.what.c_str(), library_action_name(full.action),
                entries[full.ranked[0].entry].name.c_str(), full.ranked[0].similarity, full_ms,
                pruned_ms, pruned_fetched, pruned.refined, pruned.fetch_calls, same ? "yes" : "NO",
                decision_ms, decision_fetched);
    full_all.push_back(full_ms);
    pruned_all.push_back(pruned_ms);
    decision_all.push_back(decision_ms);
  }
  std::printf("\nmedian over the queries: full scan %.1f ms, pruned %.1f ms, top 0 %.1f ms\n",
              bench::median(full_all), bench::median(pruned_all), bench::median(decision_all));
  return 0;
}
