#include "app/document/postgres_library_store.h"

#include "skeleton/skeleton_io.h"

#include "app/document/libpq.h"

#include <algorithm>
#include <functional>

namespace a3d {

struct PostgresLibraryStore::Connection {
  explicit Connection(const std::string& url) : connection(url) {}
  PgConnection connection;
};

namespace {

// Held for the opening transaction only: two clients never create or upgrade the schema at
// once. The key is "a3dl" in ASCII, a constant any Animate3D build agrees on.
constexpr const char* kSchemaLock = "SELECT pg_advisory_xact_lock(1630741612)";

// Every add and remove counts up, in its transaction: equal revisions, equal models.
constexpr const char* kNextRevision = "UPDATE animate3d.schema_version SET revision = revision + 1";

// The server's SQLSTATE for a unique constraint violated.
constexpr const char* kUniqueViolation = "23505";

using Migration = std::function<void(PgConnection&, const std::string& location)>;

void execute_all(PgConnection& db, const std::vector<std::string>& statements) {
  for (const std::string& sql : statements) db.exec(sql);
}

// Every model's summaries, computed from its stored descriptor.
void fill_summaries(PgConnection& db, const std::string& location) {
  const PgResult rows = db.exec("SELECT id, name, descriptor FROM animate3d.models", {}, true);
  for (int row = 0; row < rows.rows(); ++row) {
    const std::int64_t id = rows.int64(row, 0);
    const std::string where =
        location + ": model #" + std::to_string(id) + " '" + rows.text(row, 1) + "'";
    const SummaryColumns columns =
        summary_columns_from_stored_descriptor(rows.bytes(row, 2), where);
    db.exec("INSERT INTO animate3d.summaries (model, head) VALUES ($1, $2)",
            {id, PgParam::bytes(columns.head)});
    db.exec("INSERT INTO animate3d.whole_summaries (model, summary) VALUES ($1, $2)",
            {id, PgParam::bytes(columns.whole)});
  }
}

// Version by version, so a fresh database goes the same way an old one is upgraded.
const std::vector<Migration>& migrations() {
  static const std::vector<Migration> steps = {
      // to 1
      [](PgConnection& db, const std::string&) {
        execute_all(db, {"CREATE SCHEMA IF NOT EXISTS animate3d",
                         "CREATE TABLE animate3d.schema_version (version INTEGER NOT NULL)",
                         "INSERT INTO animate3d.schema_version (version) VALUES (0)",
                         "CREATE TABLE animate3d.models ("
                         " id BIGSERIAL PRIMARY KEY,"
                         " name TEXT NOT NULL UNIQUE,"
                         " source TEXT NOT NULL,"
                         " added TEXT NOT NULL DEFAULT"
                         "  to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS\"Z\"'),"
                         " vertices INTEGER NOT NULL,"
                         " triangles INTEGER NOT NULL,"
                         " joints INTEGER NOT NULL,"
                         " structure TEXT NOT NULL,"
                         " descriptor BYTEA NOT NULL,"
                         " skeleton TEXT NOT NULL)"});
      },
      // to 2: pictures
      [](PgConnection& db, const std::string&) {
        db.exec(
            "CREATE TABLE animate3d.thumbnails ("
            " model BIGINT PRIMARY KEY REFERENCES animate3d.models (id) ON DELETE CASCADE,"
            " png BYTEA NOT NULL)");
      },
      // to 3: the descriptor summaries (computed in the step to 4), the first tiers in
      // a table of their own (what every match reads whole: 2.4 MB of pages for 10k models, a
      // new server process faulting in each) and the whole ones in another, and the revision
      // that says when they change
      [](PgConnection& db, const std::string&) {
        execute_all(db, {"CREATE TABLE animate3d.summaries ("
                         " model BIGINT PRIMARY KEY REFERENCES animate3d.models (id)"
                         " ON DELETE CASCADE,"
                         " head BYTEA NOT NULL)",
                         "CREATE TABLE animate3d.whole_summaries ("
                         " model BIGINT PRIMARY KEY REFERENCES animate3d.models (id)"
                         " ON DELETE CASCADE,"
                         " summary BYTEA NOT NULL)",
                         "ALTER TABLE animate3d.schema_version"
                         " ADD COLUMN revision BIGINT NOT NULL DEFAULT 0"});
      },
      // to 4: the whole summary keeps the finest level too (summary format 3), so both tiers
      // are made again from the stored descriptors
      [](PgConnection& db, const std::string& location) {
        execute_all(db,
                    {"DELETE FROM animate3d.summaries", "DELETE FROM animate3d.whole_summaries"});
        fill_summaries(db, location);
      },
  };
  return steps;
}

// Runs `work`, turning the server's errors into LibraryStoreError naming the library.
template <typename Work>
auto guarded(const std::string& location, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const PostgresError& error) {
    if (error.connection_lost())
      throw LibraryStoreError(location + ": lost the connection to the server: " + error.what());
    throw LibraryStoreError(location + ": " + error.what());
  } catch (const Error&) {
    throw;
  } catch (const std::exception& error) {
    throw LibraryStoreError(location + ": " + error.what());
  }
}

constexpr const char* kRecordColumns = "id, name, source, added, joints, vertices, triangles";
constexpr const char* kEntryColumns = "id, name, descriptor, skeleton";

LibraryRecord record_from(const PgResult& rows, int row) {
  LibraryRecord r;
  r.id = rows.int64(row, 0);
  r.name = rows.text(row, 1);
  r.source = rows.text(row, 2);
  r.added = rows.text(row, 3);
  r.joints = int(rows.int64(row, 4));
  r.vertices = int(rows.int64(row, 5));
  r.triangles = int(rows.int64(row, 6));
  return r;
}

// A bigint[] literal for `= ANY($1::bigint[])`.
std::string id_array(const std::vector<std::int64_t>& ids) {
  std::string array = "{";
  for (const std::int64_t id : ids) {
    if (array.size() > 1) array += ',';
    array += std::to_string(id);
  }
  return array + '}';
}

// Of a binary result of kEntryColumns.
std::vector<LibraryEntry> entries_from(const PgResult& rows, const std::string& location) {
  std::vector<LibraryEntry> out;
  out.reserve(std::size_t(rows.rows()));
  for (int row = 0; row < rows.rows(); ++row)
    out.push_back(entry_from_columns(location, rows.int64(row, 0), rows.text(row, 1),
                                     rows.bytes(row, 2), rows.text(row, 3)));
  return out;
}

}  // namespace

PostgresLibraryStore::PostgresLibraryStore(const std::string& url)
    : location_(library_location_for_display(url)) {
  try {
    connection_ = std::make_unique<Connection>(url);
  } catch (const PostgresError& error) {
    throw LibraryStoreError(location_ + ": cannot connect to the library: " + error.what());
  }
  guarded(location_, [&] {
    PgConnection& db = connection_->connection;
    PgTransaction work(db);
    db.exec(kSchemaLock);
    const bool has_schema =
        !db.exec("SELECT 1 FROM pg_namespace WHERE nspname = 'animate3d'").empty();
    bool has_version = false, has_models = false;
    const PgResult tables =
        db.exec("SELECT tablename FROM pg_tables WHERE schemaname = 'animate3d'");
    for (int row = 0; row < tables.rows(); ++row) {
      const std::string name = tables.text(row, 0);
      has_version = has_version || name == "schema_version";
      has_models = has_models || name == "models";
    }
    int version = 0;
    if (has_schema && (has_version || has_models)) {
      if (!has_version || !has_models)
        throw LibraryStoreError(location_ +
                                ": the schema animate3d is not an Animate3D skeleton library");
      const PgResult rows = db.exec("SELECT version FROM animate3d.schema_version");
      if (rows.rows() != 1)
        throw LibraryStoreError(location_ + ": the library has no schema version");
      version = int(rows.int64(0, 0));
    } else if (has_schema) {
      // An empty schema of that name: ours, left by nothing else, or taken; tell apart by
      // whether anything at all is in it.
      const bool empty =
          db.exec(
                "SELECT 1 FROM pg_class c JOIN pg_namespace n ON n.oid = c.relnamespace"
                " WHERE n.nspname = 'animate3d' LIMIT 1")
              .empty();
      if (!empty)
        throw LibraryStoreError(location_ +
                                ": the schema animate3d is not an Animate3D skeleton library");
    }
    if (version > kLibrarySchemaVersion || version < 0)
      throw LibraryStoreError(location_ + ": library schema version " + std::to_string(version) +
                              " is newer than the version this build reads (" +
                              std::to_string(kLibrarySchemaVersion) + ")");
    if (version == kLibrarySchemaVersion) {
      work.commit();
      return;
    }
    for (int step = version; step < kLibrarySchemaVersion; ++step)
      migrations()[std::size_t(step)](db, location_);
    db.exec("UPDATE animate3d.schema_version SET version = $1", {kLibrarySchemaVersion});
    work.commit();
  });
}

PostgresLibraryStore::~PostgresLibraryStore() = default;

std::vector<std::int64_t> PostgresLibraryStore::add_models(
    const std::vector<LibraryModel>& models) {
  return guarded(location_, [&] {
    PgConnection& db = connection_->connection;
    PgTransaction work(db);
    std::vector<std::int64_t> ids;
    for (const LibraryModel& model : models) {
      if (model.name.empty()) throw LibraryStoreError(location_ + ": a model needs a name");
      const PgResult taken =
          db.exec("SELECT id FROM animate3d.models WHERE name = $1", {model.name});
      if (!taken.empty())
        throw LibraryStoreError(location_ + ": the library already holds a model named '" +
                                model.name + "' (#" + taken.text(0, 0) +
                                "); remove it first or choose another name");
      try {
        const PgResult row = db.exec(
            "INSERT INTO animate3d.models (name, source, added, vertices, triangles, joints,"
            " structure, descriptor, skeleton) VALUES ($1, $2, COALESCE(NULLIF($3, ''),"
            " to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS\"Z\"')),"
            " $4, $5, $6, $7, $8, $9) RETURNING id",
            {model.name, model.source, model.added, model.vertices, model.triangles,
             int(model.unit_skeleton.joints.size()), skeleton_structure(model.unit_skeleton),
             PgParam::bytes(encode_descriptor(model.descriptor)),
             format_skeleton(model.unit_skeleton)});
        ids.push_back(row.int64(0, 0));
      } catch (const PostgresError& error) {
        if (error.sqlstate() != kUniqueViolation) throw;
        // Another writer took the name between the look and the insert.
        throw LibraryStoreError(location_ + ": the library already holds a model named '" +
                                model.name + "' (added just now by another client)");
      }
      const SummaryColumns columns = summary_columns(model.descriptor);
      db.exec("INSERT INTO animate3d.summaries (model, head) VALUES ($1, $2)",
              {ids.back(), PgParam::bytes(columns.head)});
      db.exec("INSERT INTO animate3d.whole_summaries (model, summary) VALUES ($1, $2)",
              {ids.back(), PgParam::bytes(columns.whole)});
      if (!model.thumbnail.empty())
        db.exec("INSERT INTO animate3d.thumbnails (model, png) VALUES ($1, $2)",
                {ids.back(), PgParam::bytes(model.thumbnail)});
    }
    db.exec(kNextRevision);
    work.commit();
    return ids;
  });
}

std::vector<LibraryRecord> PostgresLibraryStore::list() const {
  return guarded(location_, [&] {
    const PgResult rows = connection_->connection.exec(std::string("SELECT ") + kRecordColumns +
                                                       " FROM animate3d.models ORDER BY id");
    std::vector<LibraryRecord> out;
    for (int row = 0; row < rows.rows(); ++row) out.push_back(record_from(rows, row));
    return out;
  });
}

std::vector<LibraryEntry> PostgresLibraryStore::load_entries() const {
  return guarded(location_, [&] {
    return entries_from(connection_->connection.exec(std::string("SELECT ") + kEntryColumns +
                                                         " FROM animate3d.models ORDER BY id",
                                                     {}, true),
                        location_);
  });
}

std::vector<LibraryEntry> PostgresLibraryStore::load_entries(
    const std::vector<std::int64_t>& ids) const {
  if (ids.empty()) return {};
  return guarded(location_, [&] {
    return entries_from(connection_->connection.exec_prepared(
                            "a3d_entries_by_id",
                            std::string("SELECT ") + kEntryColumns +
                                " FROM animate3d.models WHERE id = ANY($1::bigint[]) ORDER BY id",
                            {id_array(ids)}, true),
                        location_);
  });
}

std::shared_ptr<const std::vector<SummaryEntry>> PostgresLibraryStore::summaries() const {
  return guarded(location_, [&] {
    PgConnection& db = connection_->connection;
    // One snapshot: the revision and the rows of the same state.
    PgTransaction work(db, "ISOLATION LEVEL REPEATABLE READ READ ONLY");
    const std::int64_t now = db.exec("SELECT revision FROM animate3d.schema_version").int64(0, 0);
    if (summaries_ && summaries_revision_ == now) return summaries_;
    // Row by row: an aggregate into one bytea costs the server more than the rows cost here.
    // Binary: the bytes as stored, half of what bytea's hex text carries, with nothing to
    // unescape.
    const PgResult rows =
        db.exec("SELECT model, head FROM animate3d.summaries ORDER BY model", {}, true);
    auto out = std::make_shared<std::vector<SummaryEntry>>();
    out->reserve(std::size_t(rows.rows()));
    for (int row = 0; row < rows.rows(); ++row) {
      const std::int64_t id = rows.int64(row, 0);
      try {
        out->push_back({id, decode_descriptor_summary(rows.bytes(row, 1))});
      } catch (const std::exception& error) {
        const PgResult named = db.exec("SELECT name FROM animate3d.models WHERE id = $1", {id});
        throw LibraryStoreError(location_ + ": model #" + std::to_string(id) + " '" +
                                (named.empty() ? std::string() : named.text(0, 0)) +
                                "': " + error.what());
      }
    }
    work.commit();
    summaries_ = std::move(out);
    summaries_revision_ = now;
    return summaries_;
  });
}

std::vector<SummaryEntry> PostgresLibraryStore::load_summaries(
    const std::vector<std::int64_t>& ids) const {
  if (ids.empty()) return {};
  return guarded(location_, [&] {
    const PgResult rows = connection_->connection.exec_prepared(
        "a3d_whole_summaries_by_id",
        "SELECT s.model, s.summary, m.name FROM animate3d.whole_summaries s"
        " JOIN animate3d.models m ON m.id = s.model"
        " WHERE s.model = ANY($1::bigint[]) ORDER BY s.model",
        {id_array(ids)}, true);
    std::vector<SummaryEntry> out;
    out.reserve(std::size_t(rows.rows()));
    for (int row = 0; row < rows.rows(); ++row) {
      const std::int64_t id = rows.int64(row, 0);
      out.push_back({id, decode_stored_summary(rows.bytes(row, 1), location_ + ": model #" +
                                                                       std::to_string(id) + " '" +
                                                                       rows.text(row, 2) + "'")});
    }
    return out;
  });
}

std::optional<LibraryRecord> PostgresLibraryStore::record_named(const std::string& name) const {
  return guarded(location_, [&]() -> std::optional<LibraryRecord> {
    const PgResult rows = connection_->connection.exec(
        std::string("SELECT ") + kRecordColumns + " FROM animate3d.models WHERE name = $1", {name});
    if (rows.empty()) return std::nullopt;
    return record_from(rows, 0);
  });
}

std::optional<LibraryRecord> PostgresLibraryStore::record_with_id(std::int64_t id) const {
  return guarded(location_, [&]() -> std::optional<LibraryRecord> {
    const PgResult rows = connection_->connection.exec(
        std::string("SELECT ") + kRecordColumns + " FROM animate3d.models WHERE id = $1", {id});
    if (rows.empty()) return std::nullopt;
    return record_from(rows, 0);
  });
}

bool PostgresLibraryStore::remove(std::int64_t id) {
  return guarded(location_, [&] {
    PgConnection& db = connection_->connection;
    PgTransaction work(db);
    db.exec("DELETE FROM animate3d.thumbnails WHERE model = $1", {id});
    db.exec("DELETE FROM animate3d.summaries WHERE model = $1", {id});
    db.exec("DELETE FROM animate3d.whole_summaries WHERE model = $1", {id});
    const PgResult erased = db.exec("DELETE FROM animate3d.models WHERE id = $1", {id});
    db.exec(kNextRevision);
    work.commit();
    return erased.affected_rows() > 0;
  });
}

void PostgresLibraryStore::set_thumbnail(std::int64_t id, const std::vector<std::uint8_t>& png) {
  guarded(location_, [&] {
    connection_->connection.exec(
        "INSERT INTO animate3d.thumbnails (model, png) VALUES ($1, $2)"
        " ON CONFLICT (model) DO UPDATE SET png = EXCLUDED.png",
        {id, PgParam::bytes(png)});
  });
}

std::optional<std::vector<std::uint8_t>> PostgresLibraryStore::thumbnail(std::int64_t id) const {
  return guarded(location_, [&]() -> std::optional<std::vector<std::uint8_t>> {
    const PgResult rows = connection_->connection.exec(
        "SELECT png FROM animate3d.thumbnails WHERE model = $1", {id}, true);
    if (rows.empty()) return std::nullopt;
    return rows.bytes(0, 0);
  });
}

}  // namespace a3d
