#include "app/document/library_store.h"

#include "app/document/postgres_library_store.h"
#include "app/document/skeleton_library_store.h"

#include "engine/text_file.h"
#include "skeleton/skeleton_io.h"

#include <cstdlib>
#include <set>

namespace a3d {

std::filesystem::path default_library_path() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "animate3d" / "library.sqlite";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".local" / "share" / "animate3d" / "library.sqlite";
  return {};
}

bool is_postgresql_location(const std::string& location) {
  return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0;
}

std::string library_location_for_display(const std::string& location) {
  if (!is_postgresql_location(location)) return location;
  // postgresql://user:password@host/...: the user info ends at the last '@' before the path.
  const std::size_t start = location.find("://") + 3;
  const std::size_t path = location.find_first_of("/?", start);
  const std::size_t at = location.rfind('@', path == std::string::npos ? location.size() : path);
  if (at == std::string::npos || at < start) return location;
  const std::size_t colon = location.find(':', start);
  if (colon == std::string::npos || colon > at) return location;
  return location.substr(0, colon + 1) + "***" + location.substr(at);
}

std::int64_t LibraryStore::add(const std::string& name, const std::string& source,
                               const ShapeDescriptor& descriptor, const Skeleton& unit_skeleton,
                               int vertices, int triangles) {
  LibraryModel model;
  model.name = name;
  model.source = source;
  model.descriptor = descriptor;
  model.unit_skeleton = unit_skeleton;
  model.vertices = vertices;
  model.triangles = triangles;
  return add(model);
}

std::optional<LibraryRecord> LibraryStore::find(const std::string& id_or_name) const {
  if (auto named = record_named(id_or_name)) return named;
  std::int64_t id = 0;
  std::size_t used = 0;
  try {
    id = std::stoll(id_or_name, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != id_or_name.size()) return std::nullopt;
  return record_with_id(id);
}

SummaryColumns summary_columns(const ShapeDescriptor& descriptor) {
  const DescriptorSummary summary = summarize_descriptor(descriptor);
  return {encode_descriptor_summary(first_tier_summary(summary)),
          encode_descriptor_summary(summary)};
}

SummaryColumns summary_columns_from_stored_descriptor(const std::vector<std::uint8_t>& descriptor,
                                                      const std::string& where) {
  try {
    return summary_columns(decode_descriptor(descriptor));
  } catch (const std::exception& error) {
    throw LibraryStoreError(where + ": " + error.what());
  }
}

DescriptorSummary decode_stored_summary(const std::vector<std::uint8_t>& bytes,
                                        const std::string& where) {
  try {
    return decode_descriptor_summary(bytes);
  } catch (const std::exception& error) {
    throw LibraryStoreError(where + ": " + error.what());
  }
}

LibraryEntry entry_from_columns(const std::string& location, std::int64_t id, std::string name,
                                const std::vector<std::uint8_t>& descriptor,
                                const std::string& skeleton) {
  LibraryEntry entry;
  entry.id = id;
  entry.name = std::move(name);
  const std::string where =
      location + ": model #" + std::to_string(entry.id) + " '" + entry.name + "'";
  try {
    entry.descriptor = decode_descriptor(descriptor);
    entry.skeleton = parse_skeleton(skeleton, where);
  } catch (const TextFileError& error) {
    throw LibraryStoreError(std::string("damaged skeleton: ") + error.what());
  } catch (const Error& error) {  // a damaged descriptor
    throw LibraryStoreError(where + ": " + error.what());
  }
  return entry;
}

std::unique_ptr<LibraryStore> open_library_store(const std::string& location) {
  if (is_postgresql_location(location)) return std::make_unique<PostgresLibraryStore>(location);
  return std::make_unique<SkeletonLibraryStore>(location);
}

StorePlan plan_from_store(const LibraryStore& store, const ShapeDescriptor& query,
                          const LibraryParams& params, const LibraryPruning& pruning,
                          const RawMesh* mesh, const Progress& progress) {
  const std::shared_ptr<const std::vector<SummaryEntry>> summaries = store.summaries();
  LibraryPruning tiers = pruning;
  if (!tiers.whole)
    tiers.whole = [&store](const std::vector<std::int64_t>& ids) {
      return store.load_summaries(ids);
    };
  try {
    return {plan_from_library_pruned(
                query, *summaries,
                [&store](const std::vector<std::int64_t>& ids) { return store.load_entries(ids); },
                params, tiers, mesh, progress),
            summaries->size()};
  } catch (const DescriptorSummaryError& error) {
    // A stored summary that is not its descriptor's: the row was changed behind our back.
    throw LibraryStoreError(store.location() + ": " + error.what());
  }
}

std::size_t copy_library(const LibraryStore& from, LibraryStore& to) {
  const std::vector<LibraryRecord> records = from.list();
  const std::vector<LibraryEntry> entries = from.load_entries();
  if (records.size() != entries.size())
    throw LibraryStoreError(from.location() + ": changed while it was read; copy again");
  std::set<std::string> taken;
  for (const LibraryRecord& record : to.list()) taken.insert(record.name);
  std::string clashes;
  std::size_t clash_count = 0;
  for (const LibraryRecord& record : records)
    if (taken.count(record.name)) {
      if (clash_count < 10) clashes += (clash_count ? ", '" : "'") + record.name + "'";
      ++clash_count;
    }
  if (clash_count > 0)
    throw LibraryStoreError(to.location() + ": already holds " + std::to_string(clash_count) +
                            (clash_count == 1 ? " model" : " models") + " named as in " +
                            from.location() + " (" + clashes + (clash_count > 10 ? ", ..." : "") +
                            "); nothing was copied: remove or rename them first");
  std::vector<LibraryModel> models;
  models.reserve(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const LibraryRecord& record = records[i];
    const LibraryEntry& entry = entries[i];
    if (entry.id != record.id)
      throw LibraryStoreError(from.location() + ": changed while it was read; copy again");
    LibraryModel model;
    model.name = record.name;
    model.source = record.source;
    model.added = record.added;
    model.descriptor = entry.descriptor;
    model.unit_skeleton = entry.skeleton;
    model.vertices = record.vertices;
    model.triangles = record.triangles;
    if (auto png = from.thumbnail(record.id)) model.thumbnail = std::move(*png);
    models.push_back(std::move(model));
  }
  if (!models.empty()) to.add_models(models);
  return models.size();
}

}  // namespace a3d
