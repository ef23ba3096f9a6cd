// libpq, PostgreSQL's C client, opened with dlopen("libpq.so.5") the first time a
// postgresql:// library is opened, so the executable does not link it and every command that
// never meets PostgreSQL starts without it. Only libpq.cpp reads libpq-fe.h (for the functions'
// types): every call goes through its table of function pointers, and nothing that includes
// this header needs libpq's include folder.
//
// PgConnection, PgResult and PgTransaction are the small RAII layer the PostgreSQL store and
// the tests' server use: statements with parameters (bytea passed as binary, never escaped) and
// results in text or binary form (resultFormat 1: a bytea column arrives as its bytes, a bigint
// as 8 big-endian bytes), errors as PostgresError with the server's SQLSTATE.
#pragma once

#include "engine/error.h"

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

// libpq's own handles, as libpq-fe.h declares them.
struct pg_conn;
struct pg_result;

namespace a3d {

// The soname asked for: the major version is libpq's ABI, and the unversioned libpq.so exists
// only with the -dev package.
inline constexpr const char* kLibPqSoname = "libpq.so.5";

// Opens `soname` and looks up every function of libpq the project calls (the table the store
// uses is kLibPqSoname's, made once, on the first connection). Throws SharedLibraryError (a
// bad input) naming `soname` and what the loader said, or the function it lacks.
void load_libpq(const char* soname);

// An error the server or the connection reported.
class PostgresError : public Error {
 public:
  PostgresError(const std::string& what, std::string sqlstate, bool connection_lost)
      : Error(ErrorKind::kBadInput, what),
        sqlstate_(std::move(sqlstate)),
        connection_lost_(connection_lost) {}
  // Five characters ("23505": a unique constraint), empty when the server sent none.
  const std::string& sqlstate() const { return sqlstate_; }
  bool connection_lost() const { return connection_lost_; }

 private:
  std::string sqlstate_;
  bool connection_lost_ = false;
};

// A statement's parameter: text (PostgreSQL infers its type from the statement) or bytes.
struct PgParam {
  // Implicit, so a call lists its values as they are.
  PgParam(std::string text) : value(std::move(text)) {}
  PgParam(const char* text) : value(text) {}
  PgParam(std::int64_t number) : value(std::to_string(number)) {}
  PgParam(int number) : value(std::to_string(number)) {}
  static PgParam bytes(const std::vector<std::uint8_t>& data) {
    PgParam param{std::string(data.begin(), data.end())};
    param.binary = true;
    return param;
  }
  std::string value;
  bool binary = false;
};

class PgResult {
 public:
  explicit PgResult(pg_result* result) : result_(result) {}
  int rows() const;
  bool empty() const { return rows() == 0; }
  // Of a text result: the value as text (a NULL as empty).
  std::string text(int row, int column) const;
  std::int64_t int64(int row, int column) const;  // a bigint in text or binary form
  // Of a binary result: a bytea's bytes, or a text column's characters.
  std::vector<std::uint8_t> bytes(int row, int column) const;
  const char* data(int row, int column) const;
  int length(int row, int column) const;
  // Rows an UPDATE, DELETE or INSERT touched.
  std::int64_t affected_rows() const;

 private:
  struct Clear {
    void operator()(pg_result* result) const;
  };
  std::unique_ptr<pg_result, Clear> result_;
};

class PgConnection {
 public:
  // `conninfo`: a postgresql:// URL or key=value pairs. Throws PostgresError with libpq's
  // message. Notices (a table that already exists, ...) are not printed.
  explicit PgConnection(const std::string& conninfo);
  ~PgConnection();
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  // One or more statements without parameters, text results. Throws PostgresError.
  PgResult exec(const std::string& sql);
  // One statement; `binary_result`: every column in binary form. Throws PostgresError.
  PgResult exec(const std::string& sql, const std::vector<PgParam>& params,
                bool binary_result = false);
  // The same, the statement parsed and planned once per connection under `name` (the first
  // call's `sql` is the one kept): a ranking that fetches its candidates in tens of rounds pays
  // the server's planning once.
  PgResult exec_prepared(const std::string& name, const std::string& sql,
                         const std::vector<PgParam>& params, bool binary_result = false);

 private:
  PgResult checked(pg_result* result);
  pg_conn* connection_ = nullptr;
  std::set<std::string> prepared_;
};

// BEGIN in the constructor, ROLLBACK in the destructor unless commit() was called: a throw
// half way leaves the database as it was.
class PgTransaction {
 public:
  // `mode` follows BEGIN: "", "READ ONLY", "ISOLATION LEVEL REPEATABLE READ READ ONLY".
  explicit PgTransaction(PgConnection& connection, const std::string& mode = "");
  ~PgTransaction();
  PgTransaction(const PgTransaction&) = delete;
  PgTransaction& operator=(const PgTransaction&) = delete;
  void commit();

 private:
  PgConnection& connection_;
  bool open_ = true;
};

}  // namespace a3d
