#include "tests/postgres_server.h"

#include "app/document/libpq.h"

#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace a3d::test {
namespace {

std::filesystem::path postgres_bin() {
  if (const char* dir = std::getenv("ANIMATE3D_POSTGRES_BIN"); dir && *dir) return dir;
  return "/usr/lib/postgresql/15/bin";
}

std::string tail_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  return all.size() > 2000 ? all.substr(all.size() - 2000) : all;
}

// Runs `argv` (as `user` where given), its output appended to `log`; throws when it fails.
void run(const std::vector<std::string>& argv, const passwd* user,
         const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot fork for " + argv[0]);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    if (user && (setgid(user->pw_gid) != 0 || setuid(user->pw_uid) != 0)) _exit(126);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(argv[0] + " failed:\n" + tail_of(log));
}

}  // namespace

PostgresServer::PostgresServer() {
  const std::filesystem::path bin = postgres_bin();
  for (const char* tool : {"initdb", "postgres"})
    if (!std::filesystem::exists(bin / tool))
      throw std::runtime_error("PostgreSQL 15 is not installed: no " + (bin / tool).string() +
                               " (install postgresql-15, as .ci/install-deps does)");
  // Short, as a Unix socket's path must stay under 107 bytes.
  char dir_template[] = "/tmp/a3dpg-XXXXXX";
  if (!mkdtemp(dir_template)) throw std::runtime_error("cannot make a folder in /tmp");
  dir_ = dir_template;
  const passwd* user = nullptr;
  if (geteuid() == 0) {
    // PostgreSQL refuses to run as root.
    user = getpwnam("postgres");
    if (!user) throw std::runtime_error("running as root, but there is no user postgres");
    if (chown(dir_.c_str(), user->pw_uid, user->pw_gid) != 0)
      throw std::runtime_error("cannot give " + dir_.string() + " to postgres");
  }
  chmod(dir_.c_str(), 0755);
  const std::filesystem::path log = dir_ / "log";
  run({(bin / "initdb").string(), "-A", "trust", "-U", "postgres", "-E", "UTF8", "--no-sync", "-D",
       (dir_ / "data").string()},
      user, log);

  server_ = fork();
  if (server_ < 0) throw std::runtime_error("cannot fork the PostgreSQL server");
  if (server_ == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    if (user && (setgid(user->pw_gid) != 0 || setuid(user->pw_uid) != 0)) _exit(126);
    // After setuid, which clears it: the server dies (at once) with the test process.
    prctl(PR_SET_PDEATHSIG, SIGQUIT);
    const std::string postgres = (bin / "postgres").string();
    const std::string data = (dir_ / "data").string();
    const std::string sockets = "unix_socket_directories=" + dir_.string();
    execl(postgres.c_str(), postgres.c_str(), "-D", data.c_str(), "-c", "listen_addresses=", "-c",
          sockets.c_str(), "-c", "fsync=off", "-c", "max_connections=100", nullptr);
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::string last_error;
  while (true) {
    int status = 0;
    if (waitpid(server_, &status, WNOHANG) == server_) {
      server_ = -1;
      throw std::runtime_error("the PostgreSQL server stopped at once:\n" + tail_of(log));
    }
    try {
      a3d::PgConnection probe(url("postgres"));
      break;
    } catch (const std::exception& error) {
      last_error = error.what();
    }
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("the PostgreSQL server did not answer in 60 s: " + last_error +
                               "\n" + tail_of(log));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

PostgresServer::~PostgresServer() {
  if (server_ > 0) {
    kill(server_, SIGINT);  // fast shutdown: clients are cut off, nothing is worth keeping
    int status = 0;
    waitpid(server_, &status, 0);
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::string PostgresServer::url(const std::string& database) const {
  return "postgresql:///" + database + "?host=" + dir_.string() + "&user=postgres";
}

std::string PostgresServer::create_database() {
  const std::string name = "a3d_test_" + std::to_string(++databases_);
  a3d::PgConnection admin(url("postgres"));
  admin.exec("CREATE DATABASE " + name);
  return url(name);
}

PostgresServer& postgres_server() {
  static std::unique_ptr<PostgresServer> server;
  if (!server) server = std::make_unique<PostgresServer>();
  return *server;
}

}  // namespace a3d::test
