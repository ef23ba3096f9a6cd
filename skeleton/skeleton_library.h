// Knowledge-based skeletons (the ICIS 2009 paper, dissertation section 7): rig a model once,
// reuse its skeleton for models that look the same.
//
// A library entry keeps a model's shape descriptor (shape_descriptor.h) and its control
// skeleton in the model's unit box (normalize_skeleton), so the skeleton can be laid into any
// model whose descriptor matches (place_skeleton). plan_from_library ranks the entries by
// similarity and decides, with LibraryParams' thresholds:
//   reuse    the best match reaches reuse_threshold (1, to rounding): its skeleton, placed
//            in the new model's box with the sign flip that matched;
//   average  otherwise, of the average_count (16) most similar matches reaching
//            average_threshold (0.8), those that share the best one's joint tree (the same
//            names with the same parents), each placed in the new model's box and averaged
//            joint by joint, weighted by similarity. The count is what keeps a library of
//            many near-copies of one body cheap: past a few, more copies move the average by
//            little, and only the first places have to be found, not every model over 0.8;
//   compute  no match close enough: the pipeline (RigJob) computes a new skeleton.
// A placed skeleton is checked like a computed one: every joint must lie inside the new mesh
// (is_inside, the generalized winding number); if one does not, the plan says which and falls
// back to computing.
//
// plan_from_library_pruned makes the same decision without every descriptor: it ranks the
// stored models' summaries (descriptor_bound.h; first tiers, with the whole summaries asked
// for as models come to the top) by their bound on the similarity, tightened a level at a time,
// best bound first, until nothing left can reach the first `top` places or the average_count
// best at or above the average threshold. A model whose whole summary is at hand has its
// similarity computed from it (every level is there); a model without one has its entry
// fetched. Then only the entries of the models that make those first places are fetched: of a
// body held in a thousand near copies, the few it uses. Its plan.ranked holds only the models
// fetched, most similar first, and the first `exact` of them are the full ranking's first
// places; the action, the models used, the skeleton and the reason are plan_from_library's over
// every entry. Asked for no places (`top` 0), it names no best match below the average
// threshold: a model no stored one can bring there is decided from the bounds alone, and the
// reason says "none reaches" the threshold. docs/algorithm.md, "Pruned ranking", has the bound
// and the search.
//
// This is pure math on plain data: the entries come from wherever they are stored
// (app/document/skeleton_library_store.h keeps them in SQLite).
#pragma once

#include "engine/progress.h"
#include "engine/raw_mesh.h"
#include "skeleton/descriptor_bound.h"
#include "skeleton/rig.h"
#include "skeleton/shape_descriptor.h"
#include "skeleton/skeleton.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace a3d {

struct LibraryEntry {
  std::int64_t id = 0;
  std::string name;
  ShapeDescriptor descriptor;  // frame not kept: only the box and the octree matter
  Skeleton skeleton;           // in unit-box coordinates; radii as fractions of the diagonal
};

struct LibraryParams {
  // A similarity at or above this counts as the same model. 1 less rounding: a rotated,
  // moved or scaled copy matches at 1 within 1e-9.
  double reuse_threshold = 1.0 - 1e-9;
  double average_threshold = 0.8;
  // The most matches an average is made of: the first ones in the ranking (ties by entry
  // order), of them those with the best one's joint tree.
  std::size_t average_count = 16;
  bool check_inside = true;  // refuse a placed skeleton with a joint outside the mesh

  std::string Validate() const;  // empty when usable
};

enum class LibraryAction { kReuse, kAverage, kCompute };
const char* library_action_name(LibraryAction action);  // "reuse", "average", "compute"

struct LibraryMatch {
  std::size_t entry = 0;  // index into the entries given
  double similarity = 0.0;
  int flip = 0;  // see DescriptorMatch
};

struct LibraryPlan {
  LibraryAction action = LibraryAction::kCompute;
  // Every entry, most similar first (plan_from_library_pruned: the entries it fetched).
  std::vector<LibraryMatch> ranked;
  std::vector<std::size_t> used;  // indices into `ranked` the skeleton came from
  Skeleton skeleton;              // for reuse and average, in the new mesh's coordinates
  // Why the plan computes although a match was close enough: the joints that fell outside.
  std::vector<std::string> outside_joints;
  std::string reason;  // one sentence for the user
};

// The skeleton in the descriptor's unit box, and back (radii scale with the box diagonal).
Skeleton normalize_skeleton(const Skeleton& skeleton, const ShapeDescriptor& descriptor);
Skeleton place_skeleton(const Skeleton& unit_skeleton, const ShapeDescriptor& descriptor, int flip);

// "name<parent" per joint, in order: two skeletons with the same key have the same tree.
std::string skeleton_structure(const Skeleton& skeleton);

// The names of the joints that are not inside `mesh`.
std::vector<std::string> joints_outside(const RawMesh& mesh, const Skeleton& skeleton);

// Ranks `entries` against `query` and decides; with a mesh, a placed skeleton is checked
// inside it (params.check_inside).
LibraryPlan plan_from_library(const ShapeDescriptor& query,
                              const std::vector<LibraryEntry>& entries, const LibraryParams& params,
                              const RawMesh* mesh = nullptr, const Progress& progress = {});

// A stored model as the pruned ranking first sees it.
struct SummaryEntry {
  std::int64_t id = 0;
  DescriptorSummary summary;  // summarize_descriptor of the entry's descriptor
};

// The full entries of `ids`, in any order; an id no longer stored may be left out (the model
// was removed meanwhile, so it is not in the library the plan is made for).
using FetchLibraryEntries =
    std::function<std::vector<LibraryEntry>(const std::vector<std::int64_t>& ids)>;

// The whole summaries (all kWholeSummaryLevels levels) of `ids`, in any order; an id no
// longer stored may be left out.
using FetchSummaries =
    std::function<std::vector<SummaryEntry>(const std::vector<std::int64_t>& ids)>;

struct LibraryPruning {
  // How many first places ranked must hold exactly (match --top); 0: the decision alone.
  std::size_t top = 1;
  // Most ids one fetch of entries asks for while only the top is in question; the whole
  // summaries' fetches start at it and double, to 16 times it.
  std::size_t batch = 32;
  // The levels every model's first bound compares exactly (1 to kSummaryBitLevels).
  int first_levels = kFirstBoundLevels;
  // Where the summaries given are first-tier ones (first_tier_summary: what a store reads of
  // every model), the whole summaries of the models whose first bound comes to the top, asked
  // for `batch` at a time, so their bound is tightened before their entry is fetched. Without
  // it such a model's entry is fetched at once.
  FetchSummaries whole = {};
};

struct PrunedLibraryPlan {
  LibraryPlan plan;                   // ranked's entry indexes `entries`
  std::vector<LibraryEntry> entries;  // the models fetched, in the summaries' order
  std::size_t exact = 0;              // ranked[0, exact) is the full ranking's first places
  std::size_t bounds = 0;             // summaries bounded
  std::size_t refined = 0;            // of them, bounded again from a deeper level
  std::size_t whole_fetched = 0;      // whole summaries fetched (LibraryPruning::whole)
  std::size_t fetch_calls = 0;        // calls of fetch
};

// plan_from_library(query, every entry, params, mesh) without reading every entry.
// `summaries` in the order plan_from_library would get the entries (ties rank by it). Throws
// DescriptorSummaryError where a fetched entry's descriptor does not give its summary, and
// a3d::Error (internal) where fetch returns an id it was not asked for.
PrunedLibraryPlan plan_from_library_pruned(const ShapeDescriptor& query,
                                           const std::vector<SummaryEntry>& summaries,
                                           const FetchLibraryEntries& fetch,
                                           const LibraryParams& params,
                                           const LibraryPruning& pruning = {},
                                           const RawMesh* mesh = nullptr,
                                           const Progress& progress = {});

struct LibraryRigResult {
  ShapeDescriptor descriptor;
  LibraryPlan plan;
  Skeleton skeleton;  // the one to use: placed from the library or computed
  SkinWeights weights;
  SkinWeightsReport weights_report;
  bool computed = false;  // the pipeline ran (plan.action is kCompute)
  double match_ms = 0.0;
  double total_ms = 0.0;
};

// The library's decision turned into a rig: a skeleton placed from the library or computed
// by RigJob, then skin weights through the voxel solid (as RigJob's stage 7 does).
struct LibraryRigJob {
  const RawMesh* mesh = nullptr;
  const std::vector<LibraryEntry>* entries = nullptr;
  LibraryParams library;
  RigParams rig;

  std::string Validate() const;
  // Throws a3d::Error (bad input) when Validate() fails, RigError and Cancelled.
  LibraryRigResult Run(const Progress& progress = {}) const;
};

}  // namespace a3d
