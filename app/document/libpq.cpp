#include "app/document/libpq.h"

#include "engine/shared_library.h"

#include <libpq-fe.h>

#include <mutex>

namespace a3d {

// The functions of libpq the project calls.
struct LibPq {
  decltype(&PQconnectdb) connectdb = nullptr;
  decltype(&PQstatus) status = nullptr;
  decltype(&PQerrorMessage) errorMessage = nullptr;
  decltype(&PQfinish) finish = nullptr;
  decltype(&PQsetNoticeProcessor) setNoticeProcessor = nullptr;
  decltype(&PQexec) exec = nullptr;
  decltype(&PQexecParams) execParams = nullptr;
  decltype(&PQprepare) prepare = nullptr;
  decltype(&PQexecPrepared) execPrepared = nullptr;
  decltype(&PQresultStatus) resultStatus = nullptr;
  decltype(&PQresultErrorMessage) resultErrorMessage = nullptr;
  decltype(&PQresultErrorField) resultErrorField = nullptr;
  decltype(&PQntuples) ntuples = nullptr;
  decltype(&PQgetvalue) getvalue = nullptr;
  decltype(&PQgetlength) getlength = nullptr;
  decltype(&PQfformat) fformat = nullptr;
  decltype(&PQcmdTuples) cmdTuples = nullptr;
  decltype(&PQclear) clear = nullptr;
};

namespace {

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

LibPq bound_libpq(const char* soname) {
  // Never closed: results and connections may outlive any one caller.
  const SharedLibrary library(soname, "a postgresql:// library", ErrorKind::kBadInput);
  LibPq pq;
  library.bind(pq.connectdb, "PQconnectdb");
  library.bind(pq.status, "PQstatus");
  library.bind(pq.errorMessage, "PQerrorMessage");
  library.bind(pq.finish, "PQfinish");
  library.bind(pq.setNoticeProcessor, "PQsetNoticeProcessor");
  library.bind(pq.exec, "PQexec");
  library.bind(pq.execParams, "PQexecParams");
  library.bind(pq.prepare, "PQprepare");
  library.bind(pq.execPrepared, "PQexecPrepared");
  library.bind(pq.resultStatus, "PQresultStatus");
  library.bind(pq.resultErrorMessage, "PQresultErrorMessage");
  library.bind(pq.resultErrorField, "PQresultErrorField");
  library.bind(pq.ntuples, "PQntuples");
  library.bind(pq.getvalue, "PQgetvalue");
  library.bind(pq.getlength, "PQgetlength");
  library.bind(pq.fformat, "PQfformat");
  library.bind(pq.cmdTuples, "PQcmdTuples");
  library.bind(pq.clear, "PQclear");
  return pq;
}

// kLibPqSoname's table, made on the first call; a failed load is tried again on the next.
const LibPq& libpq() {
  static std::mutex mutex;
  static std::unique_ptr<LibPq> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!loaded) loaded = std::make_unique<LibPq>(bound_libpq(kLibPqSoname));
  return *loaded;
}

}  // namespace

void load_libpq(const char* soname) {
  (void)bound_libpq(soname);
}

void PgResult::Clear::operator()(pg_result* result) const {
  libpq().clear(result);
}

int PgResult::rows() const {
  return libpq().ntuples(result_.get());
}

const char* PgResult::data(int row, int column) const {
  return libpq().getvalue(result_.get(), row, column);
}

int PgResult::length(int row, int column) const {
  return libpq().getlength(result_.get(), row, column);
}

std::string PgResult::text(int row, int column) const {
  return std::string(data(row, column), std::size_t(length(row, column)));
}

std::int64_t PgResult::int64(int row, int column) const {
  const char* value = data(row, column);
  const int size = length(row, column);
  if (libpq().fformat(result_.get(), column) == 1) {
    if (size != 8)
      throw PostgresError("a bigint column of " + std::to_string(size) + " bytes", "", false);
    // Network byte order.
    std::uint64_t number = 0;
    for (int i = 0; i < 8; ++i) number = (number << 8) | std::uint8_t(value[i]);
    return std::int64_t(number);
  }
  return std::stoll(std::string(value, std::size_t(size)));
}

std::vector<std::uint8_t> PgResult::bytes(int row, int column) const {
  const auto* value = reinterpret_cast<const std::uint8_t*>(data(row, column));
  return std::vector<std::uint8_t>(value, value + length(row, column));
}

std::int64_t PgResult::affected_rows() const {
  const char* count = libpq().cmdTuples(result_.get());
  return count && *count ? std::stoll(count) : 0;
}

PgConnection::PgConnection(const std::string& conninfo) {
  const LibPq& pq = libpq();
  connection_ = pq.connectdb(conninfo.c_str());
  if (!connection_) throw PostgresError("out of memory opening a connection", "", true);
  if (pq.status(connection_) != CONNECTION_OK) {
    const std::string message = trimmed(pq.errorMessage(connection_));
    pq.finish(connection_);
    connection_ = nullptr;
    throw PostgresError(message, "", true);
  }
  pq.setNoticeProcessor(
      connection_, [](void*, const char*) {}, nullptr);
}

PgConnection::~PgConnection() {
  if (connection_) libpq().finish(connection_);
}

PgResult PgConnection::checked(pg_result* raw) {
  const LibPq& pq = libpq();
  PgResult result(raw);
  const ExecStatusType status = raw ? pq.resultStatus(raw) : PGRES_FATAL_ERROR;
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return result;
  const bool lost = pq.status(connection_) != CONNECTION_OK;
  const char* state = raw ? pq.resultErrorField(raw, PG_DIAG_SQLSTATE) : nullptr;
  std::string message = trimmed(raw ? pq.resultErrorMessage(raw) : pq.errorMessage(connection_));
  if (message.empty()) message = trimmed(pq.errorMessage(connection_));
  throw PostgresError(message, state ? state : "", lost);
}

namespace {

// Parameters as libpq takes them: three arrays side by side, pointing into `params`.
struct ParamArrays {
  explicit ParamArrays(const std::vector<PgParam>& params) {
    for (const PgParam& param : params) {
      values.push_back(param.value.data());
      lengths.push_back(int(param.value.size()));
      formats.push_back(param.binary ? 1 : 0);
    }
  }
  std::vector<const char*> values;
  std::vector<int> lengths, formats;
};

}  // namespace

PgResult PgConnection::exec(const std::string& sql) {
  return checked(libpq().exec(connection_, sql.c_str()));
}

PgResult PgConnection::exec(const std::string& sql, const std::vector<PgParam>& params,
                            bool binary_result) {
  const ParamArrays arrays(params);
  return checked(libpq().execParams(connection_, sql.c_str(), int(params.size()), nullptr,
                                    arrays.values.data(), arrays.lengths.data(),
                                    arrays.formats.data(), binary_result ? 1 : 0));
}

PgResult PgConnection::exec_prepared(const std::string& name, const std::string& sql,
                                     const std::vector<PgParam>& params, bool binary_result) {
  if (!prepared_.count(name)) {
    checked(libpq().prepare(connection_, name.c_str(), sql.c_str(), int(params.size()), nullptr));
    prepared_.insert(name);
  }
  const ParamArrays arrays(params);
  return checked(libpq().execPrepared(connection_, name.c_str(), int(params.size()),
                                      arrays.values.data(), arrays.lengths.data(),
                                      arrays.formats.data(), binary_result ? 1 : 0));
}

PgTransaction::PgTransaction(PgConnection& connection, const std::string& mode)
    : connection_(connection) {
  connection_.exec(mode.empty() ? "BEGIN" : "BEGIN " + mode);
}

PgTransaction::~PgTransaction() {
  if (!open_) return;
  try {
    connection_.exec("ROLLBACK");
  } catch (const std::exception&) {
    // The connection is gone: the server rolls the transaction back itself.
  }
}

void PgTransaction::commit() {
  open_ = false;
  connection_.exec("COMMIT");
}

}  // namespace a3d
