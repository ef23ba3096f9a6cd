// The skeleton library in a PostgreSQL database (libpq, loaded when first needed:
// app/document/libpq.h), for a team or a farm sharing one library; the same behaviour as the SQLite
// file (app/document/library_store.h), the same tables (docs/formats.md) in a schema of their own,
// `animate3d`, so the database may hold others.
//
// Opening takes a transaction-scoped advisory lock before it looks at or creates the schema,
// so two clients opening a fresh database at once create it once, and an older layout is
// upgraded by one of them while the other waits. Every change is one transaction; names are
// unique by a constraint, so of two writers adding the same name at once one is refused and
// neither loses anything else. A newer schema version or a schema `animate3d` that is not a
// library is refused, naming the database, before anything is written.
#pragma once

#include "app/document/library_store.h"

#include <memory>

namespace a3d {

class PostgresLibraryStore : public LibraryStore {
 public:
  // `url`: postgresql://[user[:password]@][host][:port]/db[?host=/socket/dir&...], anything
  // libpq takes. Throws LibraryStoreError (no server, no such database, not a library).
  explicit PostgresLibraryStore(const std::string& url);
  ~PostgresLibraryStore() override;
  PostgresLibraryStore(const PostgresLibraryStore&) = delete;
  PostgresLibraryStore& operator=(const PostgresLibraryStore&) = delete;

  std::string location() const override { return location_; }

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
  std::string location_;  // for messages, without the password
  struct Connection;      // libpq's, kept out of this header
  std::unique_ptr<Connection> connection_;
  // The summaries as last read, kept while the library's revision stays the same.
  mutable std::shared_ptr<const std::vector<SummaryEntry>> summaries_;
  mutable std::int64_t summaries_revision_ = -1;
};

}  // namespace a3d
