#include "app/postgres_library_store.h"

#include "skeleton/skeleton_io.h"

#include <pqxx/pqxx>

#include <algorithm>
#include <functional>

namespace a3d {

struct PostgresLibraryStore::Connection {
  explicit Connection(const std::string& url) : connection(url), quiet(connection) {}
  pqxx::connection connection;
  // Notices (a table that already exists, ...) are the store's business, not the user's.
  pqxx::quiet_errorhandler quiet;
};

namespace {

// Held for the opening transaction only: two clients never create or upgrade the schema at
// once. The key is "a3dl" in ASCII, a constant any Animate3D build agrees on.
constexpr const char* kSchemaLock = "SELECT pg_advisory_xact_lock(1630741612)";

// Every add and remove counts up, in its transaction: equal revisions, equal models.
constexpr const char* kNextRevision = "UPDATE animate3d.schema_version SET revision = revision + 1";

using Migration = std::function<void(pqxx::work&, const std::string& location)>;

void execute_all(pqxx::work& work, const std::vector<std::string>& statements) {
  for (const std::string& sql : statements) work.exec(sql);
}

pqxx::binarystring bytes_of(const std::vector<std::uint8_t>& bytes) {
  return pqxx::binarystring(bytes.data(), bytes.size());
}

std::vector<std::uint8_t> bytes_from(const pqxx::field& field) {
  const pqxx::binarystring bytes(field);
  return std::vector<std::uint8_t>(bytes.data(), bytes.data() + bytes.size());
}

// Version by version, so a fresh database goes the same way an old one is upgraded.
const std::vector<Migration>& migrations() {
  static const std::vector<Migration> steps = {
      // to 1
      [](pqxx::work& work, const std::string&) {
        execute_all(work, {"CREATE SCHEMA IF NOT EXISTS animate3d",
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
      [](pqxx::work& work, const std::string&) {
        work.exec(
            "CREATE TABLE animate3d.thumbnails ("
            " model BIGINT PRIMARY KEY REFERENCES animate3d.models (id) ON DELETE CASCADE,"
            " png BYTEA NOT NULL)");
      },
      // to 3: the descriptor summaries, computed from the stored descriptors, the first tiers in
      // a table of their own (what every match reads whole: 2.4 MB of pages for 10k models, a
      // new server process faulting in each) and the whole ones in another, and the revision
      // that says when they change
      [](pqxx::work& work, const std::string& location) {
        execute_all(work, {"CREATE TABLE animate3d.summaries ("
                           " model BIGINT PRIMARY KEY REFERENCES animate3d.models (id)"
                           " ON DELETE CASCADE,"
                           " head BYTEA NOT NULL)",
                           "CREATE TABLE animate3d.whole_summaries ("
                           " model BIGINT PRIMARY KEY REFERENCES animate3d.models (id)"
                           " ON DELETE CASCADE,"
                           " summary BYTEA NOT NULL)",
                           "ALTER TABLE animate3d.schema_version"
                           " ADD COLUMN revision BIGINT NOT NULL DEFAULT 0"});
        for (const pqxx::row& row :
             work.exec("SELECT id, name, descriptor FROM animate3d.models")) {
          const std::string where = location + ": model #" + row[0].as<std::string>() + " '" +
                                    row[1].as<std::string>() + "'";
          const SummaryColumns columns =
              summary_columns_from_stored_descriptor(bytes_from(row[2]), where);
          work.exec_params("INSERT INTO animate3d.summaries (model, head) VALUES ($1, $2)",
                           row[0].as<std::int64_t>(), bytes_of(columns.head));
          work.exec_params("INSERT INTO animate3d.whole_summaries (model, summary) VALUES ($1, $2)",
                           row[0].as<std::int64_t>(), bytes_of(columns.whole));
        }
      },
  };
  return steps;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// Runs `work`, turning libpqxx's errors into LibraryStoreError naming the library.
template <typename Work>
auto guarded(const std::string& location, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const Error&) {
    throw;
  } catch (const pqxx::broken_connection& error) {
    throw LibraryStoreError(location +
                            ": lost the connection to the server: " + trimmed(error.what()));
  } catch (const std::exception& error) {
    throw LibraryStoreError(location + ": " + trimmed(error.what()));
  }
}

constexpr const char* kRecordColumns = "id, name, source, added, joints, vertices, triangles";
constexpr const char* kEntryColumns = "id, name, descriptor, skeleton";

LibraryRecord record_from(const pqxx::row& row) {
  LibraryRecord r;
  r.id = row[0].as<std::int64_t>();
  r.name = row[1].as<std::string>();
  r.source = row[2].as<std::string>();
  r.added = row[3].as<std::string>();
  r.joints = row[4].as<int>();
  r.vertices = row[5].as<int>();
  r.triangles = row[6].as<int>();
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

LibraryEntry entry_from(const pqxx::row& row, const std::string& location) {
  return entry_from_columns(location, row[0].as<std::int64_t>(), row[1].as<std::string>(),
                            bytes_from(row[2]), row[3].as<std::string>());
}

}  // namespace

PostgresLibraryStore::PostgresLibraryStore(const std::string& url)
    : location_(library_location_for_display(url)) {
  try {
    connection_ = std::make_unique<Connection>(url);
  } catch (const std::exception& error) {
    throw LibraryStoreError(location_ +
                            ": cannot connect to the library: " + trimmed(error.what()));
  }
  guarded(location_, [&] {
    pqxx::work work(connection_->connection);
    work.exec(kSchemaLock);
    const bool has_schema =
        !work.exec("SELECT 1 FROM pg_namespace WHERE nspname = 'animate3d'").empty();
    bool has_version = false, has_models = false;
    for (const pqxx::row& row :
         work.exec("SELECT tablename FROM pg_tables WHERE schemaname = 'animate3d'")) {
      const std::string name = row[0].as<std::string>();
      has_version = has_version || name == "schema_version";
      has_models = has_models || name == "models";
    }
    int version = 0;
    if (has_schema && (has_version || has_models)) {
      if (!has_version || !has_models)
        throw LibraryStoreError(location_ +
                                ": the schema animate3d is not an Animate3D skeleton library");
      const pqxx::result rows = work.exec("SELECT version FROM animate3d.schema_version");
      if (rows.size() != 1)
        throw LibraryStoreError(location_ + ": the library has no schema version");
      version = rows[0][0].as<int>();
    } else if (has_schema) {
      // An empty schema of that name: ours, left by nothing else, or taken; tell apart by
      // whether anything at all is in it.
      const bool empty =
          work.exec(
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
      migrations()[std::size_t(step)](work, location_);
    work.exec_params("UPDATE animate3d.schema_version SET version = $1", kLibrarySchemaVersion);
    work.commit();
  });
}

PostgresLibraryStore::~PostgresLibraryStore() = default;

std::vector<std::int64_t> PostgresLibraryStore::add_models(
    const std::vector<LibraryModel>& models) {
  return guarded(location_, [&] {
    pqxx::work work(connection_->connection);
    std::vector<std::int64_t> ids;
    for (const LibraryModel& model : models) {
      if (model.name.empty()) throw LibraryStoreError(location_ + ": a model needs a name");
      const pqxx::result taken =
          work.exec_params("SELECT id FROM animate3d.models WHERE name = $1", model.name);
      if (!taken.empty())
        throw LibraryStoreError(location_ + ": the library already holds a model named '" +
                                model.name + "' (#" + taken[0][0].as<std::string>() +
                                "); remove it first or choose another name");
      try {
        const pqxx::row row = work.exec_params1(
            "INSERT INTO animate3d.models (name, source, added, vertices, triangles, joints,"
            " structure, descriptor, skeleton) VALUES ($1, $2, COALESCE(NULLIF($3, ''),"
            " to_char(now() AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS\"Z\"')),"
            " $4, $5, $6, $7, $8, $9) RETURNING id",
            model.name, model.source, model.added, model.vertices, model.triangles,
            int(model.unit_skeleton.joints.size()), skeleton_structure(model.unit_skeleton),
            bytes_of(encode_descriptor(model.descriptor)), format_skeleton(model.unit_skeleton));
        ids.push_back(row[0].as<std::int64_t>());
      } catch (const pqxx::unique_violation&) {
        // Another writer took the name between the look and the insert.
        throw LibraryStoreError(location_ + ": the library already holds a model named '" +
                                model.name + "' (added just now by another client)");
      }
      const SummaryColumns columns = summary_columns(model.descriptor);
      work.exec_params("INSERT INTO animate3d.summaries (model, head) VALUES ($1, $2)", ids.back(),
                       bytes_of(columns.head));
      work.exec_params("INSERT INTO animate3d.whole_summaries (model, summary) VALUES ($1, $2)",
                       ids.back(), bytes_of(columns.whole));
      if (!model.thumbnail.empty())
        work.exec_params("INSERT INTO animate3d.thumbnails (model, png) VALUES ($1, $2)",
                         ids.back(), bytes_of(model.thumbnail));
    }
    work.exec(kNextRevision);
    work.commit();
    return ids;
  });
}

std::vector<LibraryRecord> PostgresLibraryStore::list() const {
  return guarded(location_, [&] {
    pqxx::read_transaction work(connection_->connection);
    std::vector<LibraryRecord> out;
    for (const pqxx::row& row :
         work.exec(std::string("SELECT ") + kRecordColumns + " FROM animate3d.models ORDER BY id"))
      out.push_back(record_from(row));
    return out;
  });
}

std::vector<LibraryEntry> PostgresLibraryStore::load_entries() const {
  return guarded(location_, [&] {
    pqxx::read_transaction work(connection_->connection);
    std::vector<LibraryEntry> out;
    for (const pqxx::row& row :
         work.exec(std::string("SELECT ") + kEntryColumns + " FROM animate3d.models ORDER BY id"))
      out.push_back(entry_from(row, location_));
    return out;
  });
}

std::vector<LibraryEntry> PostgresLibraryStore::load_entries(
    const std::vector<std::int64_t>& ids) const {
  if (ids.empty()) return {};
  const std::string array = id_array(ids);
  return guarded(location_, [&] {
    pqxx::read_transaction work(connection_->connection);
    std::vector<LibraryEntry> out;
    for (const pqxx::row& row :
         work.exec_params(std::string("SELECT ") + kEntryColumns +
                              " FROM animate3d.models WHERE id = ANY($1::bigint[]) ORDER BY id",
                          array))
      out.push_back(entry_from(row, location_));
    return out;
  });
}

std::shared_ptr<const std::vector<SummaryEntry>> PostgresLibraryStore::summaries() const {
  return guarded(location_, [&] {
    // One snapshot: the revision and the rows of the same state.
    pqxx::transaction<pqxx::repeatable_read, pqxx::read_only> work(connection_->connection);
    const std::int64_t now =
        work.exec("SELECT revision FROM animate3d.schema_version")[0][0].as<std::int64_t>();
    if (summaries_ && summaries_revision_ == now) return summaries_;
    // Row by row: an aggregate into one bytea costs the server more than the rows cost here.
    const pqxx::result rows =
        work.exec("SELECT model, head FROM animate3d.summaries ORDER BY model");
    auto out = std::make_shared<std::vector<SummaryEntry>>();
    out->reserve(rows.size());
    for (const pqxx::row& row : rows) {
      const std::int64_t id = row[0].as<std::int64_t>();
      try {
        out->push_back({id, decode_descriptor_summary(bytes_from(row[1]))});
      } catch (const std::exception& error) {
        const pqxx::result named =
            work.exec_params("SELECT name FROM animate3d.models WHERE id = $1", id);
        throw LibraryStoreError(location_ + ": model #" + std::to_string(id) + " '" +
                                (named.empty() ? std::string() : named[0][0].as<std::string>()) +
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
  const std::string array = id_array(ids);
  return guarded(location_, [&] {
    pqxx::read_transaction work(connection_->connection);
    std::vector<SummaryEntry> out;
    for (const pqxx::row& row :
         work.exec_params("SELECT s.model, s.summary, m.name FROM animate3d.whole_summaries s"
                          " JOIN animate3d.models m ON m.id = s.model"
                          " WHERE s.model = ANY($1::bigint[]) ORDER BY s.model",
                          array)) {
      const std::int64_t id = row[0].as<std::int64_t>();
      out.push_back({id, decode_stored_summary(bytes_from(row[1]),
                                               location_ + ": model #" + std::to_string(id) + " '" +
                                                   row[2].as<std::string>() + "'")});
    }
    return out;
  });
}

std::optional<LibraryRecord> PostgresLibraryStore::record_named(const std::string& name) const {
  return guarded(location_, [&]() -> std::optional<LibraryRecord> {
    pqxx::read_transaction work(connection_->connection);
    const pqxx::result rows = work.exec_params(
        std::string("SELECT ") + kRecordColumns + " FROM animate3d.models WHERE name = $1", name);
    if (rows.empty()) return std::nullopt;
    return record_from(rows[0]);
  });
}

std::optional<LibraryRecord> PostgresLibraryStore::record_with_id(std::int64_t id) const {
  return guarded(location_, [&]() -> std::optional<LibraryRecord> {
    pqxx::read_transaction work(connection_->connection);
    const pqxx::result rows = work.exec_params(
        std::string("SELECT ") + kRecordColumns + " FROM animate3d.models WHERE id = $1", id);
    if (rows.empty()) return std::nullopt;
    return record_from(rows[0]);
  });
}

bool PostgresLibraryStore::remove(std::int64_t id) {
  return guarded(location_, [&] {
    pqxx::work work(connection_->connection);
    work.exec_params("DELETE FROM animate3d.thumbnails WHERE model = $1", id);
    work.exec_params("DELETE FROM animate3d.summaries WHERE model = $1", id);
    work.exec_params("DELETE FROM animate3d.whole_summaries WHERE model = $1", id);
    const pqxx::result erased = work.exec_params("DELETE FROM animate3d.models WHERE id = $1", id);
    work.exec(kNextRevision);
    work.commit();
    return erased.affected_rows() > 0;
  });
}

void PostgresLibraryStore::set_thumbnail(std::int64_t id, const std::vector<std::uint8_t>& png) {
  guarded(location_, [&] {
    pqxx::work work(connection_->connection);
    work.exec_params(
        "INSERT INTO animate3d.thumbnails (model, png) VALUES ($1, $2)"
        " ON CONFLICT (model) DO UPDATE SET png = EXCLUDED.png",
        id, bytes_of(png));
    work.commit();
  });
}

std::optional<std::vector<std::uint8_t>> PostgresLibraryStore::thumbnail(std::int64_t id) const {
  return guarded(location_, [&]() -> std::optional<std::vector<std::uint8_t>> {
    pqxx::read_transaction work(connection_->connection);
    const pqxx::result rows =
        work.exec_params("SELECT png FROM animate3d.thumbnails WHERE model = $1", id);
    if (rows.empty()) return std::nullopt;
    return bytes_from(rows[0][0]);
  });
}

}  // namespace a3d
