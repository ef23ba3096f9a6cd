#include "skeleton/skeleton_library.h"

#include "engine/error.h"

#include "engine/mesh_queries.h"
#include "engine/mesh_repair.h"
#include "engine/mesh_report.h"
#include "engine/stopwatch.h"
#include "skeleton/voxel_skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace a3d {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::string fixed4(double similarity) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", similarity);
  return text;
}

}  // namespace

std::string LibraryParams::Validate() const {
  if (!(average_threshold > 0.0 && average_threshold <= 1.0))
    return "the average threshold must lie in (0, 1]";
  if (!(reuse_threshold >= average_threshold && reuse_threshold <= 1.0))
    return "the reuse threshold must lie between the average threshold and 1";
  if (average_count < 1) return "an average needs at least one match";
  return {};
}

const char* library_action_name(LibraryAction action) {
  switch (action) {
    case LibraryAction::kReuse:
      return "reuse";
    case LibraryAction::kAverage:
      return "average";
    case LibraryAction::kCompute:
      return "compute";
  }
  return "compute";
}

Skeleton normalize_skeleton(const Skeleton& skeleton, const ShapeDescriptor& descriptor) {
  Skeleton out = skeleton;
  for (Joint& joint : out.joints) {
    joint.position = descriptor.to_unit(joint.position);
    joint.radius /= descriptor.diagonal();
  }
  return out;
}

Skeleton place_skeleton(const Skeleton& unit_skeleton, const ShapeDescriptor& descriptor,
                        int flip) {
  Skeleton out = unit_skeleton;
  for (Joint& joint : out.joints) {
    joint.position = descriptor.from_unit(flip_unit(joint.position, flip));
    joint.radius *= descriptor.diagonal();
  }
  return out;
}

std::string skeleton_structure(const Skeleton& skeleton) {
  std::string key;
  for (const Joint& joint : skeleton.joints) {
    key += joint.name;
    key += '<';
    if (joint.parent >= 0) key += skeleton.joints[std::size_t(joint.parent)].name;
    key += ';';
  }
  return key;
}

std::vector<std::string> joints_outside(const RawMesh& mesh, const Skeleton& skeleton) {
  std::vector<std::string> outside;
  for (const Joint& joint : skeleton.joints)
    if (!is_inside(mesh, joint.position)) outside.push_back(joint.name);
  return outside;
}

namespace {

// Ties broken by entry order, so the same library always gives the same plan.
void rank(std::vector<LibraryMatch>& ranked) {
  std::stable_sort(ranked.begin(), ranked.end(), [](const LibraryMatch& a, const LibraryMatch& b) {
    return a.similarity > b.similarity;
  });
}

// The decision from plan.ranked, ranked.
void decide(LibraryPlan& plan, const ShapeDescriptor& query,
            const std::vector<LibraryEntry>& entries, const LibraryParams& params,
            const RawMesh* mesh, const Progress& progress) {
  if (plan.ranked.empty() || plan.ranked[0].similarity < params.average_threshold) {
    plan.reason = plan.ranked.empty() ? "the library is empty: the pipeline computes a new skeleton"
                                      : "no model in the library is similar enough (best " +
                                            fixed4(plan.ranked[0].similarity) + " < " +
                                            fixed4(params.average_threshold) +
                                            "): the pipeline computes a new skeleton";
    return;
  }
  const LibraryMatch& best = plan.ranked[0];
  const LibraryEntry& best_entry = entries[best.entry];
  if (best.similarity >= params.reuse_threshold) {
    plan.action = LibraryAction::kReuse;
    plan.used = {0};
    plan.skeleton = place_skeleton(best_entry.skeleton, query, best.flip);
    plan.reason = "'" + best_entry.name + "' matches exactly: its skeleton is reused";
  } else {
    plan.action = LibraryAction::kAverage;
    const std::string structure = skeleton_structure(best_entry.skeleton);
    double total = 0.0;
    for (std::size_t r = 0; r < std::min(plan.ranked.size(), params.average_count); ++r) {
      const LibraryMatch& m = plan.ranked[r];
      if (m.similarity < params.average_threshold) break;
      const LibraryEntry& entry = entries[m.entry];
      if (skeleton_structure(entry.skeleton) != structure) continue;
      const Skeleton placed = place_skeleton(entry.skeleton, query, m.flip);
      if (plan.used.empty()) {
        plan.skeleton = placed;
        for (Joint& joint : plan.skeleton.joints) {
          joint.position = glm::dvec3(0.0);
          joint.radius = 0.0;
        }
      }
      for (std::size_t j = 0; j < placed.joints.size(); ++j) {
        plan.skeleton.joints[j].position += m.similarity * placed.joints[j].position;
        plan.skeleton.joints[j].radius += m.similarity * placed.joints[j].radius;
      }
      total += m.similarity;
      plan.used.push_back(r);
    }
    for (Joint& joint : plan.skeleton.joints) {
      joint.position /= total;
      joint.radius /= total;
    }
    plan.reason = std::to_string(plan.used.size()) + " close match" +
                  (plan.used.size() == 1 ? "" : "es") + " (best '" + best_entry.name + "' at " +
                  fixed4(best.similarity) +
                  ") with the same joint tree: their skeletons are averaged";
  }
  progress.step(0.9f);
  if (mesh && params.check_inside) {
    plan.outside_joints = joints_outside(*mesh, plan.skeleton);
    if (!plan.outside_joints.empty()) {
      plan.reason = std::string("the ") +
                    (plan.action == LibraryAction::kReuse ? "reused" : "averaged") +
                    " skeleton has joints outside the mesh (" + joined(plan.outside_joints) +
                    "): the pipeline computes a new skeleton instead";
      plan.action = LibraryAction::kCompute;
      plan.skeleton = {};
    }
  }
}

}  // namespace

LibraryPlan plan_from_library(const ShapeDescriptor& query,
                              const std::vector<LibraryEntry>& entries, const LibraryParams& params,
                              const RawMesh* mesh, const Progress& progress) {
  if (const std::string problem = params.Validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, problem);
  LibraryPlan plan;
  const DescriptorMatcher matcher(query);
  plan.ranked.reserve(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i % 64 == 0) progress.step(0.9f * float(i) / float(entries.size()));
    const DescriptorMatch m = matcher.match(entries[i].descriptor);
    plan.ranked.push_back({i, m.similarity, m.flip});
  }
  rank(plan.ranked);
  decide(plan, query, entries, params, mesh, progress);
  return plan;
}

namespace {

// Whether `whole` has `first_tier`'s box, counts and levels, without copying either.
bool same_first_tier(const DescriptorSummary& whole, const DescriptorSummary& first_tier) {
  if (whole.box_size != first_tier.box_size || whole.core_count != first_tier.core_count ||
      whole.reach_count != first_tier.reach_count ||
      first_tier.coarse.size() < std::size_t(kFirstTierLevels) ||
      whole.coarse.size() < std::size_t(kFirstTierLevels))
    return false;
  for (std::size_t l = 0; l < std::size_t(kFirstTierLevels); ++l)
    if (whole.coarse[l].cells != first_tier.coarse[l].cells ||
        whole.coarse[l].core != first_tier.coarse[l].core ||
        whole.coarse[l].reach != first_tier.coarse[l].reach)
      return false;
  return true;
}

}  // namespace

PrunedLibraryPlan plan_from_library_pruned(const ShapeDescriptor& query,
                                           const std::vector<SummaryEntry>& summaries,
                                           const FetchLibraryEntries& fetch,
                                           const LibraryParams& params,
                                           const LibraryPruning& pruning, const RawMesh* mesh,
                                           const Progress& progress) {
  if (!fetch) throw Error(ErrorKind::kInternal, "no way to fetch the library's entries");
  if (const std::string problem = params.Validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, problem);
  if (pruning.first_levels < 1 || pruning.first_levels > kSummaryBitLevels)
    throw Error(ErrorKind::kInternal,
                "the first bound compares 1 to " + std::to_string(kSummaryBitLevels) +
                    " levels exactly, not " + std::to_string(pruning.first_levels));
  const int first = pruning.first_levels;
  PrunedLibraryPlan out;
  const DescriptorBound bound(query);
  const DescriptorMatcher matcher(query);

  // Best first: each candidate's bound is made tighter (a deeper level compared exactly)
  // only when it comes to the top, and fetched only when its tightest bound is on top.
  struct Candidate {
    double bound = 0.0;  // the largest of `flips`
    int through = 0;
    std::size_t index = 0;  // into summaries
    std::array<double, kFrameFlipCount> flips{};
  };
  const auto bounded = [&](const DescriptorSummary& summary, std::size_t index, int through,
                           double cut) {
    Candidate c{0.0, through, index, bound.flip_bounds(summary, through, cut)};
    c.bound = *std::max_element(c.flips.begin(), c.flips.end());
    return c;
  };
  const auto below = [](const Candidate& a, const Candidate& b) {
    return a.bound != b.bound ? a.bound < b.bound : a.index > b.index;
  };

  // The similarities found, the best of them, and the lowest bound still worth a look. A
  // similarity is found from a whole summary (every level at hand: no entry needed to rank the
  // model) or from a fetched entry; only the models that end up among the first places have
  // their entries fetched.
  struct Found {
    std::size_t index = 0;  // into summaries
    DescriptorMatch match;
    bool fetched = false;  // its entry is in `entries`
  };
  std::vector<Found> found;
  std::unordered_map<std::size_t, LibraryEntry> fetched_entries;  // by summary index
  std::vector<double> best;                                       // sorted, the first places
  const std::size_t places = std::max({pruning.top, params.average_count, std::size_t(1)});
  const auto note_best = [&](double similarity) {
    best.insert(std::upper_bound(best.begin(), best.end(), similarity, std::greater<>()),
                similarity);
    if (best.size() > places) best.pop_back();
  };
  // The n-th best similarity found: nothing left below it can take one of the first n places.
  const auto kth = [&](std::size_t n) {
    if (n == 0) return std::numeric_limits<double>::infinity();  // no place asked for
    return best.size() < n ? -std::numeric_limits<double>::infinity() : best[n - 1];
  };
  const auto cut = [&] {
    // A match that reuses has to be the best; without one, the first average_count at or
    // above the average threshold may be averaged.
    const bool reuse = !best.empty() && best.front() >= params.reuse_threshold;
    const double decision =
        reuse ? kth(1) : std::max(params.average_threshold, kth(params.average_count));
    return std::min(decision, kth(pruning.top));
  };
  // Before anything is fetched the cut is the average threshold where no place is asked for.
  const double start = cut();
  std::vector<Candidate> heap;
  heap.reserve(summaries.size());
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    if (i % 256 == 0) progress.step(0.5f * float(i) / float(summaries.size()));
    if (summaries[i].summary.coarse.size() < std::size_t(first))
      throw Error(ErrorKind::kBadInput, "the summary of model " + std::to_string(summaries[i].id) +
                                            " keeps too few levels for the first bound");
    heap.push_back(bounded(summaries[i].summary, i, first, start));
  }
  std::make_heap(heap.begin(), heap.end(), below);
  out.bounds = summaries.size();
  std::vector<Candidate> pending;
  std::unordered_map<std::int64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < summaries.size(); ++i) index_of.emplace(summaries[i].id, i);
  // 1 asked for, 2 fetched, 3 gone (removed meanwhile).
  std::vector<char> asked(summaries.size(), 0);

  // The whole summaries fetched so far (LibraryPruning::whole), by summary index.
  std::unordered_map<std::size_t, DescriptorSummary> whole;
  const auto summary_of = [&](std::size_t index) -> const DescriptorSummary& {
    const auto it = whole.find(index);
    return it == whole.end() ? summaries[index].summary : it->second;
  };
  // The entries of `ids` (models asked for), each checked against its summary; returns how
  // many of them were gone.
  const auto fetch_entries = [&](const std::vector<std::int64_t>& ids) {
    std::vector<LibraryEntry> fetched = fetch(ids);
    ++out.fetch_calls;
    std::size_t gone = 0;
    for (LibraryEntry& entry : fetched) {
      const auto it = index_of.find(entry.id);
      if (it == index_of.end() || asked[it->second] != 1)
        throw Error(ErrorKind::kInternal, "the library returned model " + std::to_string(entry.id) +
                                              ", which was not asked for");
      const std::size_t i = it->second;
      asked[i] = 2;
      // A whole summary was checked against the first tier when it came, so it stands for
      // both; once it holds, its core counts are the descriptor's.
      if (!summarizes(summary_of(i), entry.descriptor))
        throw DescriptorSummaryError("the library's summary of model '" + entry.name + "' (id " +
                                     std::to_string(entry.id) + ") does not match its descriptor");
      fetched_entries.emplace(i, std::move(entry));
    }
    for (const std::int64_t id : ids)
      if (asked[index_of.at(id)] == 1) {
        asked[index_of.at(id)] = 3;
        ++gone;
      }
    return gone;
  };
  const auto fetch_pending = [&] {
    if (pending.empty()) return;
    std::vector<std::int64_t> ids;
    for (const Candidate& c : pending) ids.push_back(summaries[c.index].id);
    fetch_entries(ids);
    for (const Candidate& c : pending) {
      const auto it = fetched_entries.find(c.index);
      if (it == fetched_entries.end()) continue;  // removed meanwhile
      const DescriptorMatch m =
          matcher.match(it->second.descriptor, c.flips, summary_of(c.index).core_count);
      found.push_back({c.index, m, true});
      note_best(m.similarity);
    }
    pending.clear();
  };
  // Every level of the model at hand: its similarity from the summary, the same bits and box
  // the entry's descriptor holds (summarizes() checks it once the entry is fetched).
  const auto find_from_summary = [&](const Candidate& c) {
    const DescriptorSummary& summary = summary_of(c.index);
    ShapeDescriptor levels;
    levels.box_size = summary.box_size;
    // A fetched whole summary lends its levels for the match (a thousand of them are matched
    // for a body held a thousand times); one given in `summaries` is copied.
    const auto fetched = whole.find(c.index);
    if (fetched != whole.end())
      levels.levels.swap(fetched->second.coarse);
    else
      levels.levels = summary.coarse;
    const DescriptorMatch m = matcher.match(levels, c.flips, summary.core_count);
    if (fetched != whole.end()) levels.levels.swap(fetched->second.coarse);
    found.push_back({c.index, m, false});
    note_best(m.similarity);
  };

  const std::size_t batch = std::max<std::size_t>(pruning.batch, 1);
  // Whole summaries are asked for `batch` at first, twice as many each time after, to 16
  // times: a body held in a thousand copies needs a thousand, and a server answers many ids in
  // one round trip for little more than one.
  std::size_t whole_batch = batch;
  std::vector<Candidate> waiting;  // for their whole summary
  const auto fetch_whole = [&] {
    std::vector<std::int64_t> ids;
    for (const Candidate& c : waiting) ids.push_back(summaries[c.index].id);
    for (SummaryEntry& entry : pruning.whole(ids)) {
      const auto it = index_of.find(entry.id);
      if (it == index_of.end())
        throw Error(ErrorKind::kInternal, "the library returned the summary of model " +
                                              std::to_string(entry.id) +
                                              ", which was not asked for");
      const DescriptorSummary& first_tier = summaries[it->second].summary;
      if (entry.summary.coarse.size() != std::size_t(kWholeSummaryLevels) ||
          !same_first_tier(entry.summary, first_tier))
        throw DescriptorSummaryError("the library's whole summary of model " +
                                     std::to_string(entry.id) +
                                     " does not match its first-tier summary");
      whole[it->second] = std::move(entry.summary);
      ++out.whole_fetched;
    }
    // A model removed meanwhile has no whole summary: its entry is asked for, and left out.
    for (const Candidate& c : waiting) {
      if (whole.count(c.index)) {
        heap.push_back(bounded(summary_of(c.index), c.index, c.through + 1, cut()));
        ++out.refined;
      } else {
        heap.push_back(c);
        heap.back().through = kWholeSummaryLevels;
      }
      std::push_heap(heap.begin(), heap.end(), below);
    }
    waiting.clear();
    whole_batch = std::min(2 * whole_batch, 16 * batch);
  };
  const auto search = [&] {
    while (true) {
      if (heap.empty() || heap.front().bound < cut()) {
        // What waits for its whole summary may still reach the cut.
        if (!waiting.empty()) {
          fetch_whole();
          continue;
        }
        // Nothing left can reach the cut, and what is pending can only raise it.
        break;
      }
      std::pop_heap(heap.begin(), heap.end(), below);
      Candidate c = heap.back();
      heap.pop_back();
      if (c.through < kWholeSummaryLevels) {
        const std::size_t kept = summary_of(c.index).coarse.size();
        if (kept == std::size_t(kWholeSummaryLevels) && c.through + 1 == kWholeSummaryLevels) {
          find_from_summary(c);  // the bound through every level would be the similarity
        } else if (kept > std::size_t(c.through)) {
          heap.push_back(bounded(summary_of(c.index), c.index, c.through + 1, cut()));
          ++out.refined;
          std::push_heap(heap.begin(), heap.end(), below);
        } else if (pruning.whole) {
          waiting.push_back(c);
          if (waiting.size() >= whole_batch) fetch_whole();
        } else {
          c.through = kWholeSummaryLevels;  // no deeper bound to be had: the entry itself
          heap.push_back(c);
          std::push_heap(heap.begin(), heap.end(), below);
        }
        continue;
      }
      asked[c.index] = 1;
      pending.push_back(c);
      if (pending.size() >= batch) fetch_pending();
    }
    fetch_pending();
  };
  // The entries of the models found from their summaries that make the first places; where
  // one of them was removed meanwhile, the search goes on without it.
  while (true) {
    search();
    const double needed = cut();
    std::vector<std::int64_t> ids;
    for (const Found& f : found)
      if (!f.fetched && f.match.similarity >= needed) {
        ids.push_back(summaries[f.index].id);
        asked[f.index] = 1;
      }
    if (ids.empty()) break;
    const std::size_t gone = fetch_entries(ids);
    for (Found& f : found) f.fetched = f.fetched || fetched_entries.count(f.index);
    if (gone == 0) break;
    found.erase(std::remove_if(found.begin(), found.end(),
                               [&](const Found& f) { return asked[f.index] == 3; }),
                found.end());
    best.clear();
    for (const Found& f : found) note_best(f.match.similarity);
  }
  progress.step(0.8f);
  // The highest similarity no fetched model is known to reach: what is still in the heap and
  // what was found but not fetched.
  double unfetched = heap.empty() ? -1.0 : heap.front().bound;
  for (const Found& f : found)
    if (!f.fetched) unfetched = std::max(unfetched, f.match.similarity);

  // In the summaries' order, as plan_from_library would get them, so ties rank alike.
  std::vector<const Found*> order;
  for (const Found& f : found)
    if (f.fetched) order.push_back(&f);
  std::sort(order.begin(), order.end(),
            [](const Found* a, const Found* b) { return a->index < b->index; });
  LibraryPlan& plan = out.plan;
  for (const Found* f : order) {
    plan.ranked.push_back({out.entries.size(), f->match.similarity, f->match.flip});
    out.entries.push_back(std::move(fetched_entries.at(f->index)));
  }
  rank(plan.ranked);
  // What no candidate left out can come before.
  while (out.exact < plan.ranked.size() && plan.ranked[out.exact].similarity > unfetched)
    ++out.exact;
  decide(plan, query, out.entries, params, mesh, progress);
  // Asked for no places, the search does not look for the best of the models below the
  // threshold.
  if (pruning.top == 0 && !summaries.empty() &&
      (plan.ranked.empty() || plan.ranked[0].similarity < params.average_threshold))
    plan.reason = "no model in the library can be similar enough (none reaches " +
                  fixed4(params.average_threshold) + "): the pipeline computes a new skeleton";
  return out;
}

std::string LibraryRigJob::Validate() const {
  if (!mesh) return "no mesh to rig";
  if (!entries) return "no library to match against";
  if (std::string problem = library.Validate(); !problem.empty()) return problem;
  return RigJob{mesh, rig}.Validate();
}

LibraryRigResult LibraryRigJob::Run(const Progress& progress) const {
  if (const std::string problem = Validate(); !problem.empty())
    throw Error(ErrorKind::kBadInput, problem);
  const Stopwatch clock;
  // Progress: matching 0-0.1, then the pipeline or the solid and weights 0.1-1.
  LibraryRigResult result;
  result.descriptor = compute_shape_descriptor(*mesh);
  result.plan =
      plan_from_library(result.descriptor, *entries, library, mesh, progress.sub(0.0f, 0.1f));
  result.match_ms = clock.elapsed_ms();

  if (result.plan.action == LibraryAction::kCompute) {
    result.computed = true;
    RigResult rigged = RigJob{mesh, rig}.Run(progress.sub(0.1f, 1.0f));
    result.skeleton = std::move(rigged.skeleton);
    result.weights = std::move(rigged.weights);
    result.weights_report = rigged.weights_report;
  } else {
    result.skeleton = result.plan.skeleton;
    if (rig.skin_weights && result.skeleton.bone_count() > 0) {
      // Stage 1 as RigJob's weights see it, and the same stage 7.
      const BodySolid body = voxelize_for_rig(*mesh, rig, progress.sub(0.1f, 0.4f));
      if (body.solid.inside_count == 0)
        throw RigError("the mesh encloses no volume at resolution " +
                       std::to_string(rig.resolution) + ": there is nothing to bind the skin to");
      SkinWeightsParams weights = rig.weights;
      weights.threads = rig.threads;
      result.weights = bind_skin(*mesh, body, body.solid, result.skeleton, weights,
                                 progress.sub(0.4f, 1.0f), &result.weights_report);
    }
  }
  progress.update(1.0f);
  result.total_ms = clock.elapsed_ms();
  return result;
}

}  // namespace a3d
