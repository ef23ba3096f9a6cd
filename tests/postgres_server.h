// A PostgreSQL 15 server of the tests' own: initdb into a fresh temporary folder (trust
// authentication), the server listening on a Unix socket in that folder only (no TCP port,
// so parallel tests never meet), stopped and the folder removed when it goes. As root, as
// the PostgreSQL packages require, initdb and the server run as the user postgres.
//
// The server is this process's child and gets SIGQUIT when the process dies (PR_SET_PDEATHSIG),
// so a test that crashes leaves no server behind. Nothing is skipped: when PostgreSQL is not
// installed or does not start, the constructor throws saying why, and the test fails.
#pragma once

#include <sys/types.h>
#include <filesystem>
#include <string>

namespace a3d::test {

class PostgresServer {
 public:
  PostgresServer();  // throws std::runtime_error
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  const std::filesystem::path& socket_dir() const { return dir_; }
  // postgresql:///DATABASE?host=DIR[&user=postgres]
  std::string url(const std::string& database) const;
  // A new empty database on the server; its URL.
  std::string create_database();

 private:
  std::filesystem::path dir_;  // the socket, the data folder "data" and the server's "log"
  pid_t server_ = -1;
  int databases_ = 0;
};

// One server for the whole test process, started on first use.
PostgresServer& postgres_server();

}  // namespace a3d::test
