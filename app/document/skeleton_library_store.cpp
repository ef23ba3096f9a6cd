#include "app/document/skeleton_library_store.h"

#include "skeleton/skeleton_io.h"

#include <sqlite3.h>
#include <algorithm>

namespace a3d {
namespace {

constexpr const char* kSchema = R"(
CREATE TABLE schema_version (version INTEGER NOT NULL, revision INTEGER NOT NULL DEFAULT 0);
CREATE TABLE models (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL UNIQUE,
  source TEXT NOT NULL,
  added TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  vertices INTEGER NOT NULL,
  triangles INTEGER NOT NULL,
  joints INTEGER NOT NULL,
  structure TEXT NOT NULL,
  descriptor BLOB NOT NULL,
  skeleton TEXT NOT NULL
);
CREATE TABLE summaries (model INTEGER PRIMARY KEY, head BLOB NOT NULL);
CREATE TABLE whole_summaries (model INTEGER PRIMARY KEY, summary BLOB NOT NULL);
CREATE TABLE thumbnails (model INTEGER PRIMARY KEY, png BLOB NOT NULL);
)";

// Version 1 had no thumbnails; opening such a file adds the table (nothing else changes).
constexpr const char* kThumbnailsTable =
    "CREATE TABLE IF NOT EXISTS thumbnails (model INTEGER PRIMARY KEY, png BLOB NOT NULL)";

// Version 2 had no summaries; they are computed from the stored descriptors. The first tiers
// (244 bytes) in a table of their own, so reading every model's walks 2.4 MB of pages for 10k
// models, not past every 3 kB whole summary or 9.4 kB descriptor.
constexpr const char* kSummariesTable =
    "CREATE TABLE summaries (model INTEGER PRIMARY KEY, head BLOB NOT NULL);"
    "CREATE TABLE whole_summaries (model INTEGER PRIMARY KEY, summary BLOB NOT NULL);"
    "ALTER TABLE schema_version ADD COLUMN revision INTEGER NOT NULL DEFAULT 0";

// Every add and remove counts up, in its transaction: equal revisions, equal models.
constexpr const char* kNextRevision = "UPDATE schema_version SET revision = revision + 1";

// One prepared statement, finalized however the scope is left.
class Statement {
 public:
  Statement(sqlite3* db, const std::filesystem::path& file, const char* sql)
      : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail();
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(int i, const std::string& text) {
    sqlite3_bind_text(stmt_, i, text.c_str(), int(text.size()), SQLITE_TRANSIENT);
  }
  void bind(int i, std::int64_t value) { sqlite3_bind_int64(stmt_, i, value); }
  void bind_blob(int i, const std::vector<std::uint8_t>& bytes) {
    sqlite3_bind_blob(stmt_, i, bytes.data(), int(bytes.size()), SQLITE_TRANSIENT);
  }
  // For binding it again.
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  // True while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail();
    return false;
  }
  std::int64_t integer(int column) const { return sqlite3_column_int64(stmt_, column); }
  std::string text(int column) const {
    const auto* p = sqlite3_column_text(stmt_, column);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           std::size_t(sqlite3_column_bytes(stmt_, column)))
             : std::string();
  }
  std::vector<std::uint8_t> blob(int column) const {
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, column));
    return p ? std::vector<std::uint8_t>(p, p + sqlite3_column_bytes(stmt_, column))
             : std::vector<std::uint8_t>();
  }

  [[noreturn]] void fail() const {
    if (sqlite3_errcode(db_) == SQLITE_NOTADB)
      throw LibraryStoreError(
          file_.string() +
          ": not an Animate3D skeleton library (the file is not an SQLite database)");
    throw LibraryStoreError(file_.string() + ": " + sqlite3_errmsg(db_));
  }

 private:
  sqlite3* db_;
  const std::filesystem::path& file_;
  sqlite3_stmt* stmt_ = nullptr;
};

void execute(sqlite3* db, const std::filesystem::path& file, const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    std::string text = message ? message : sqlite3_errmsg(db);
    sqlite3_free(message);
    if (sqlite3_errcode(db) == SQLITE_NOTADB)
      text = "not an Animate3D skeleton library (the file is not an SQLite database)";
    throw LibraryStoreError(file.string() + ": " + text);
  }
}

// Rolls back unless committed: a throw half way leaves the file as it was.
class Transaction {
 public:
  // A writer's transaction takes the write lock at once (IMMEDIATE), so two writers queue on
  // the busy timeout instead of one failing when it upgrades from reading.
  Transaction(sqlite3* db, const std::filesystem::path& file, bool write = true)
      : db_(db), file_(file) {
    execute(db, file, write ? "BEGIN IMMEDIATE" : "BEGIN");
  }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    execute(db_, file_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  const std::filesystem::path& file_;
  bool done_ = false;
};

LibraryRecord record_from(const Statement& row) {
  LibraryRecord r;
  r.id = row.integer(0);
  r.name = row.text(1);
  r.source = row.text(2);
  r.added = row.text(3);
  r.joints = int(row.integer(4));
  r.vertices = int(row.integer(5));
  r.triangles = int(row.integer(6));
  return r;
}

constexpr const char* kRecordColumns = "id, name, source, added, joints, vertices, triangles";
constexpr const char* kEntryColumns = "id, name, descriptor, skeleton";

LibraryEntry entry_from(const Statement& row, const std::filesystem::path& file) {
  return entry_from_columns(file.string(), row.integer(0), row.text(1), row.blob(2), row.text(3));
}

}  // namespace

SkeletonLibraryStore::SkeletonLibraryStore(const std::filesystem::path& file, int busy_timeout_ms)
    : file_(file) {
  if (file.empty()) throw LibraryStoreError("no library file (set HOME or give --library FILE)");
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw LibraryStoreError(file.string() + ": cannot open the library: " + message);
  }
  try {
    sqlite3_busy_timeout(db_, busy_timeout_ms);
    // Looking before changing anything: a foreign file must come out as it went in.
    bool has_tables = false, has_version = false, has_models = false;
    {
      Transaction look(db_, file_);
      Statement tables(db_, file_, "SELECT name FROM sqlite_master WHERE type = 'table'");
      while (tables.step()) {
        has_tables = true;
        const std::string name = tables.text(0);
        has_version = has_version || name == "schema_version";
        has_models = has_models || name == "models";
      }
      if (!has_tables) {
        execute(db_, file_, kSchema);
        Statement insert(db_, file_, "INSERT INTO schema_version (version) VALUES (?)");
        insert.bind(1, std::int64_t(kLibrarySchemaVersion));
        insert.step();
        has_version = has_models = true;
      }
      look.commit();
    }
    if (!has_version || !has_models)
      throw LibraryStoreError(file.string() +
                              ": an SQLite database, but not an Animate3D skeleton library");
    {
      Transaction upgrade(db_, file_);  // IMMEDIATE: two instances never upgrade at once
      Statement version(db_, file_, "SELECT version FROM schema_version");
      if (!version.step())
        throw LibraryStoreError(file.string() + ": the library has no schema version");
      std::int64_t v = version.integer(0);
      if (v == 1) {
        execute(db_, file_, kThumbnailsTable);
        execute(db_, file_, "UPDATE schema_version SET version = 2");
        v = 2;
      }
      if (v == 2) {
        execute(db_, file_, kSummariesTable);
        v = 3;  // the summaries are computed below, as version 3's are recomputed
      }
      if (v == 3) {
        // Version 3's summaries are of format 2, whose whole summary stops at level 4: every
        // model's both tiers are made again from its stored descriptor.
        execute(db_, file_, "DELETE FROM summaries; DELETE FROM whole_summaries");
        Statement rows(db_, file_, "SELECT id, name, descriptor FROM models");
        Statement put(db_, file_, "INSERT INTO summaries (head, model) VALUES (?, ?)");
        Statement put_whole(db_, file_,
                            "INSERT INTO whole_summaries (summary, model) VALUES (?, ?)");
        while (rows.step()) {
          put.reset();
          put_whole.reset();
          const SummaryColumns columns = summary_columns_from_stored_descriptor(
              rows.blob(2), file_.string() + ": model #" + std::to_string(rows.integer(0)) + " '" +
                                rows.text(1) + "'");
          put.bind_blob(1, columns.head);
          put.bind(2, rows.integer(0));
          put.step();
          put_whole.bind_blob(1, columns.whole);
          put_whole.bind(2, rows.integer(0));
          put_whole.step();
        }
        execute(db_, file_, "UPDATE schema_version SET version = 4");
        v = 4;
      }
      upgrade.commit();
      if (v != kLibrarySchemaVersion)
        throw LibraryStoreError(file.string() + ": library schema version " + std::to_string(v) +
                                (v > kLibrarySchemaVersion ? " is newer than" : " differs from") +
                                " the version this build reads (" +
                                std::to_string(kLibrarySchemaVersion) + ")");
    }
    // WAL lets a reader and a writer (another app instance) proceed at once.
    execute(db_, file_, "PRAGMA journal_mode = WAL");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

SkeletonLibraryStore::~SkeletonLibraryStore() {
  sqlite3_close(db_);
}

std::vector<std::int64_t> SkeletonLibraryStore::add_models(
    const std::vector<LibraryModel>& models) {
  Transaction transaction(db_, file_);
  std::vector<std::int64_t> ids;
  Statement taken(db_, file_, "SELECT id FROM models WHERE name = ?");
  Statement insert(db_, file_,
                   "INSERT INTO models (name, source, added, vertices, triangles, joints, "
                   "structure, descriptor, skeleton) VALUES (?, ?, COALESCE(NULLIF(?, ''), "
                   "strftime('%Y-%m-%dT%H:%M:%SZ', 'now')), ?, ?, ?, ?, ?, ?)");
  Statement summary(db_, file_, "INSERT INTO summaries (model, head) VALUES (?, ?)");
  Statement whole(db_, file_, "INSERT INTO whole_summaries (model, summary) VALUES (?, ?)");
  Statement picture(db_, file_, "INSERT INTO thumbnails (model, png) VALUES (?, ?)");
  for (const LibraryModel& model : models) {
    if (model.name.empty()) throw LibraryStoreError(file_.string() + ": a model needs a name");
    taken.reset();
    taken.bind(1, model.name);
    if (taken.step())
      throw LibraryStoreError(file_.string() + ": the library already holds a model named '" +
                              model.name + "' (#" + std::to_string(taken.integer(0)) +
                              "); remove it first or choose another name");
    insert.reset();
    insert.bind(1, model.name);
    insert.bind(2, model.source);
    insert.bind(3, model.added);
    insert.bind(4, std::int64_t(model.vertices));
    insert.bind(5, std::int64_t(model.triangles));
    insert.bind(6, std::int64_t(model.unit_skeleton.joints.size()));
    insert.bind(7, skeleton_structure(model.unit_skeleton));
    insert.bind_blob(8, encode_descriptor(model.descriptor));
    insert.bind(9, format_skeleton(model.unit_skeleton));
    insert.step();
    ids.push_back(sqlite3_last_insert_rowid(db_));
    summary.reset();
    summary.bind(1, ids.back());
    const SummaryColumns columns = summary_columns(model.descriptor);
    summary.bind_blob(2, columns.head);
    summary.step();
    whole.reset();
    whole.bind(1, ids.back());
    whole.bind_blob(2, columns.whole);
    whole.step();
    if (!model.thumbnail.empty()) {
      picture.reset();
      picture.bind(1, ids.back());
      picture.bind_blob(2, model.thumbnail);
      picture.step();
    }
  }
  execute(db_, file_, kNextRevision);
  transaction.commit();
  return ids;
}

std::vector<LibraryRecord> SkeletonLibraryStore::list() const {
  Statement rows(db_, file_,
                 (std::string("SELECT ") + kRecordColumns + " FROM models ORDER BY id").c_str());
  std::vector<LibraryRecord> out;
  while (rows.step()) out.push_back(record_from(rows));
  return out;
}

std::vector<LibraryEntry> SkeletonLibraryStore::load_entries() const {
  Statement rows(db_, file_,
                 (std::string("SELECT ") + kEntryColumns + " FROM models ORDER BY id").c_str());
  std::vector<LibraryEntry> out;
  while (rows.step()) out.push_back(entry_from(rows, file_));
  return out;
}

std::vector<LibraryEntry> SkeletonLibraryStore::load_entries(
    const std::vector<std::int64_t>& ids) const {
  std::vector<std::int64_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  // One read transaction: the entries come from one state of the file.
  Transaction snapshot(db_, file_, false);
  Statement row(db_, file_,
                (std::string("SELECT ") + kEntryColumns + " FROM models WHERE id = ?").c_str());
  std::vector<LibraryEntry> out;
  for (const std::int64_t id : sorted) {
    row.reset();
    row.bind(1, id);
    if (row.step()) out.push_back(entry_from(row, file_));
  }
  snapshot.commit();
  return out;
}

std::shared_ptr<const std::vector<SummaryEntry>> SkeletonLibraryStore::summaries() const {
  Transaction snapshot(db_, file_, false);  // the revision and the rows of one state
  Statement revision(db_, file_, "SELECT revision FROM schema_version");
  if (!revision.step()) throw LibraryStoreError(file_.string() + ": the library has no revision");
  const std::int64_t now = revision.integer(0);
  if (summaries_ && summaries_revision_ == now) return summaries_;
  Statement rows(db_, file_, "SELECT model, head FROM summaries ORDER BY model");
  auto out = std::make_shared<std::vector<SummaryEntry>>();
  while (rows.step()) {
    const std::int64_t id = rows.integer(0);
    try {
      out->push_back({id, decode_descriptor_summary(rows.blob(1))});
    } catch (const std::exception& error) {
      const auto record = record_with_id(id);
      throw LibraryStoreError(file_.string() + ": model #" + std::to_string(id) + " '" +
                              (record ? record->name : std::string()) + "': " + error.what());
    }
  }
  snapshot.commit();
  summaries_ = std::move(out);
  summaries_revision_ = now;
  return summaries_;
}

std::vector<SummaryEntry> SkeletonLibraryStore::load_summaries(
    const std::vector<std::int64_t>& ids) const {
  std::vector<std::int64_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  Transaction snapshot(db_, file_, false);
  Statement row(db_, file_, "SELECT summary FROM whole_summaries WHERE model = ?");
  std::vector<SummaryEntry> out;
  for (const std::int64_t id : sorted) {
    row.reset();
    row.bind(1, id);
    if (!row.step()) continue;
    try {
      out.push_back({id, decode_descriptor_summary(row.blob(0))});
    } catch (const std::exception& error) {
      const auto record = record_with_id(id);
      throw LibraryStoreError(file_.string() + ": model #" + std::to_string(id) + " '" +
                              (record ? record->name : std::string()) + "': " + error.what());
    }
  }
  snapshot.commit();
  return out;
}

std::optional<LibraryRecord> SkeletonLibraryStore::record_named(const std::string& name) const {
  Statement by_name(
      db_, file_,
      (std::string("SELECT ") + kRecordColumns + " FROM models WHERE name = ?").c_str());
  by_name.bind(1, name);
  if (by_name.step()) return record_from(by_name);
  return std::nullopt;
}

std::optional<LibraryRecord> SkeletonLibraryStore::record_with_id(std::int64_t id) const {
  Statement by_id(db_, file_,
                  (std::string("SELECT ") + kRecordColumns + " FROM models WHERE id = ?").c_str());
  by_id.bind(1, id);
  if (by_id.step()) return record_from(by_id);
  return std::nullopt;
}

bool SkeletonLibraryStore::remove(std::int64_t id) {
  Transaction transaction(db_, file_);
  Statement erase(db_, file_, "DELETE FROM models WHERE id = ?");
  erase.bind(1, id);
  erase.step();
  const bool removed = sqlite3_changes(db_) > 0;
  Statement picture(db_, file_, "DELETE FROM thumbnails WHERE model = ?");
  picture.bind(1, id);
  picture.step();
  for (const char* sql :
       {"DELETE FROM summaries WHERE model = ?", "DELETE FROM whole_summaries WHERE model = ?"}) {
    Statement summary(db_, file_, sql);
    summary.bind(1, id);
    summary.step();
  }
  execute(db_, file_, kNextRevision);
  transaction.commit();
  return removed;
}

void SkeletonLibraryStore::set_thumbnail(std::int64_t id, const std::vector<std::uint8_t>& png) {
  Transaction transaction(db_, file_);
  Statement put(db_, file_, "INSERT OR REPLACE INTO thumbnails (model, png) VALUES (?, ?)");
  put.bind(1, id);
  put.bind_blob(2, png);
  put.step();
  transaction.commit();
}

std::optional<std::vector<std::uint8_t>> SkeletonLibraryStore::thumbnail(std::int64_t id) const {
  Statement get(db_, file_, "SELECT png FROM thumbnails WHERE model = ?");
  get.bind(1, id);
  if (!get.step()) return std::nullopt;
  return get.blob(0);
}

}  // namespace a3d
