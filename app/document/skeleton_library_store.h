// The skeleton library in one SQLite database file (schema in docs/formats.md), the embedded
// default store of app/document/library_store.h.
//
// Safe for two app instances at once: the file is in WAL mode (readers never wait for a
// writer), every connection waits up to `busy_timeout_ms` for a lock instead of failing, and
// every change is one IMMEDIATE transaction. A schema_version table says which layout the
// file has; a newer one, a foreign SQLite database or a file that is not SQLite at all is
// refused with a LibraryStoreError naming the file, before anything is written to it.
#pragma once

#include "app/document/library_store.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace a3d {

class SkeletonLibraryStore : public LibraryStore {
 public:
  // Opens or creates the database. Throws LibraryStoreError.
  explicit SkeletonLibraryStore(const std::filesystem::path& file, int busy_timeout_ms = 10000);
  ~SkeletonLibraryStore() override;
  SkeletonLibraryStore(const SkeletonLibraryStore&) = delete;
  SkeletonLibraryStore& operator=(const SkeletonLibraryStore&) = delete;

  const std::filesystem::path& file() const { return file_; }
  std::string location() const override { return file_.string(); }

  using LibraryStore::add;
  std::vector<std::int64_t> add_models(const std::vector<LibraryModel>& models) override;
  std::vector<LibraryRecord> list() const override;
  std::vector<LibraryEntry> load_entries() const override;
  std::vector<LibraryEntry> load_entries(const std::vector<std::int64_t>& ids) const override;
  std::shared_ptr<const std::vector<SummaryEntry>> summaries() const override;
  std::vector<SummaryEntry> load_summaries(const std::vector<std::int64_t>& ids) const override;
  bool remove(std::int64_t id) override;
  void set_thumbnail(std::int64_t id, const std::vector<std::uint8_t>& png) override;
  std::optional<std::vector<std::uint8_t>> thumbnail(std::int64_t id) const override;

 protected:
  std::optional<LibraryRecord> record_named(const std::string& name) const override;
  std::optional<LibraryRecord> record_with_id(std::int64_t id) const override;

 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  // The summaries as last read, kept while the library's revision stays the same.
  mutable std::shared_ptr<const std::vector<SummaryEntry>> summaries_;
  mutable std::int64_t summaries_revision_ = -1;
};

}  // namespace a3d
