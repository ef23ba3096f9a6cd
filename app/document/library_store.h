// The skeleton library's storage: one interface, two stores with the same behaviour.
//
//   SkeletonLibraryStore (skeleton_library_store.h)  one SQLite file, the embedded default;
//   PostgresLibraryStore (postgres_library_store.h)  a database on a PostgreSQL server, for
//                                                    a team sharing one library.
//
// Both keep the same tables (docs/formats.md), with a schema version each upgrades in place
// and refuses when newer; every change is one transaction, so a failure half way leaves the
// library as it was; names are unique; and two writers at once (two app instances, two farm
// nodes) never lose a model: a store waits for the other's lock rather than failing or
// overwriting.
#pragma once

#include "engine/error.h"
#include "skeleton/descriptor_bound.h"
#include "skeleton/skeleton_library.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace a3d {

// 2 added thumbnails, 3 each model's descriptor summary (skeleton/descriptor_bound.h), 4 the
// finest level in the whole summary (summary format 3); older libraries are upgraded in place
// when opened, the summaries computed from the stored descriptors.
constexpr int kLibrarySchemaVersion = 4;

class LibraryStoreError : public Error {
 public:
  explicit LibraryStoreError(const std::string& what) : Error(ErrorKind::kBadInput, what) {}
};

// $XDG_DATA_HOME/animate3d/library.sqlite, else ~/.local/share/animate3d/library.sqlite;
// empty when neither variable is set.
std::filesystem::path default_library_path();

// Whether `location` names a PostgreSQL database (postgresql:// or postgres://) rather than a
// file.
bool is_postgresql_location(const std::string& location);

// The location as messages show it: a URL's password replaced by "***".
std::string library_location_for_display(const std::string& location);

struct LibraryRecord {
  std::int64_t id = 0;
  std::string name;
  std::string source;  // the mesh file it was made from, as given
  std::string added;   // UTC, ISO 8601
  int joints = 0;
  int vertices = 0;
  int triangles = 0;
};

// Everything one stored model holds: what add takes and copy carries.
struct LibraryModel {
  std::string name;
  std::string source;
  std::string added;  // UTC, ISO 8601; empty: now
  ShapeDescriptor descriptor;
  Skeleton unit_skeleton;  // in the descriptor's unit box (normalize_skeleton)
  int vertices = 0;
  int triangles = 0;
  std::vector<std::uint8_t> thumbnail;  // PNG; empty: none
};

class LibraryStore {
 public:
  virtual ~LibraryStore() = default;

  // The file or the URL (its password hidden), for messages.
  virtual std::string location() const = 0;

  // Adds every model in one transaction: all of them or, when one fails (a name taken, in the
  // library or twice in `models`), none. Gives back their ids in order. Throws
  // LibraryStoreError.
  virtual std::vector<std::int64_t> add_models(const std::vector<LibraryModel>& models) = 0;
  // One model without a picture.
  std::int64_t add(const std::string& name, const std::string& source,
                   const ShapeDescriptor& descriptor, const Skeleton& unit_skeleton, int vertices,
                   int triangles);
  std::int64_t add(const LibraryModel& model) { return add_models({model}).front(); }

  virtual std::vector<LibraryRecord> list() const = 0;  // in id order
  // Everything match needs, in id order.
  virtual std::vector<LibraryEntry> load_entries() const = 0;
  // The entries with these ids, in id order; ids not stored are left out.
  virtual std::vector<LibraryEntry> load_entries(const std::vector<std::int64_t>& ids) const = 0;
  // Every model's first-tier descriptor summary (first_tier_summary: levels 1 to 3, 244
  // bytes), in id order: what plan_from_library_pruned reads of every model before it fetches
  // the whole summaries (load_summaries) and then the entries (load_entries by id) of the few
  // whose bound can still count. Kept by the store while no add or remove (by anyone) changed
  // the library's revision, so a batch or the window matching many meshes reads and decodes
  // them once.
  virtual std::shared_ptr<const std::vector<SummaryEntry>> summaries() const = 0;
  // The whole summaries (every level, the finest packed: some 3 kB each) of these ids, in id
  // order; ids not stored are left out.
  virtual std::vector<SummaryEntry> load_summaries(const std::vector<std::int64_t>& ids) const = 0;
  // By name, else by id written in decimal: a name wins over an id spelled the same.
  std::optional<LibraryRecord> find(const std::string& id_or_name) const;
  virtual bool remove(std::int64_t id) = 0;  // with its thumbnail
  // A small PNG picture of the model, for the window's list of matches.
  virtual void set_thumbnail(std::int64_t id, const std::vector<std::uint8_t>& png) = 0;
  virtual std::optional<std::vector<std::uint8_t>> thumbnail(std::int64_t id) const = 0;

 protected:
  virtual std::optional<LibraryRecord> record_named(const std::string& name) const = 0;
  virtual std::optional<LibraryRecord> record_with_id(std::int64_t id) const = 0;
};

// For the stores: the summaries table's two columns for a descriptor (`head`, the first tier,
// and `summary`, the whole), and a stored summary decoded (LibraryStoreError naming `where`,
// the library and model, when damaged).
struct SummaryColumns {
  std::vector<std::uint8_t> head, whole;
};
SummaryColumns summary_columns(const ShapeDescriptor& descriptor);
SummaryColumns summary_columns_from_stored_descriptor(const std::vector<std::uint8_t>& descriptor,
                                                      const std::string& where);
DescriptorSummary decode_stored_summary(const std::vector<std::uint8_t>& bytes,
                                        const std::string& where);
// For the stores: a model's entry from its stored columns; a damaged descriptor or skeleton
// throws LibraryStoreError naming the library (`location`) and the model.
LibraryEntry entry_from_columns(const std::string& location, std::int64_t id, std::string name,
                                const std::vector<std::uint8_t>& descriptor,
                                const std::string& skeleton);

// A postgresql:// or postgres:// URL (postgresql://[user@][host][:port]/db, or
// postgresql:///db?host=/socket/dir for a Unix socket) opens PostgreSQL; anything else is
// the path of an SQLite file, created when missing. Throws LibraryStoreError.
std::unique_ptr<LibraryStore> open_library_store(const std::string& location);

// plan_from_library_pruned (skeleton/skeleton_library.h) against a store: every model's
// summary read, and the full entries fetched only of the models whose bound can still reach
// the first pruning.top places or the average threshold. The same decision as
// plan_from_library over store.load_entries(). Throws LibraryStoreError.
struct StorePlan {
  PrunedLibraryPlan pruned;
  std::size_t models = 0;  // in the library
};
StorePlan plan_from_store(const LibraryStore& store, const ShapeDescriptor& query,
                          const LibraryParams& params, const LibraryPruning& pruning = {},
                          const RawMesh* mesh = nullptr, const Progress& progress = {});

// Every model of `from` (name, source, time added, descriptor, skeleton, picture) added to
// `to` in one transaction. Refuses, copying nothing, when `to` already holds one of the
// names. Gives back how many were copied.
std::size_t copy_library(const LibraryStore& from, LibraryStore& to);

}  // namespace a3d
