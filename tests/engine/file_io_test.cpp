#include "engine/file_io.h"

#include "tests/test_support.h"

#include <doctest/doctest.h>
#include <grp.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <string>

namespace a3d {
namespace {

using test::ScratchDir;
using test::write_text;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Files a save left behind: "<name>.tmp-<pid>-<n>".
int temporary_files_in(const std::filesystem::path& dir) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (contains(entry.path().filename().string(), ".tmp-")) ++count;
  }
  return count;
}

// Lowers the process's file size limit so that writes past it fail with EFBIG, the way a
// full disk makes them fail part way; restores the limit and the signal when done.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &previous_);
    rlimit lowered = previous_;
    lowered.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &lowered);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previous_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit previous_{};
  void (*previous_handler_)(int) = nullptr;
};

}  // namespace

TEST_CASE("read_file returns every byte, NUL and carriage returns included") {
  ScratchDir dir;
  const std::string bytes("a\0b\r\nc\rd\xFF", 9);
  write_text(dir / "bytes.bin", bytes);
  CHECK(read_file(dir / "bytes.bin") == bytes);
  write_text(dir / "empty", "");
  CHECK(read_file(dir / "empty").empty());
  const std::string big(3 * 65536 + 7, 'x');
  write_text(dir / "big", big);
  CHECK(read_file(dir / "big") == big);
  // The unzeroed buffer the mesh reader uses gives the same bytes, growing past its hint
  // (a pipe's size says nothing) as the string does.
  CHECK(read_file_bytes(dir / "bytes.bin").view() == bytes);
  CHECK(read_file_bytes(dir / "empty").view().empty());
  CHECK(read_file_bytes(dir / "big").view() == big);
  CHECK_THROWS_AS(read_file_bytes(dir / "missing"), FileError);
}

TEST_CASE("read_file names the file and the system's reason when it cannot read") {
  ScratchDir dir;
  try {
    read_file(dir / "missing.txt");
    FAIL("read a missing file");
  } catch (const FileError& error) {
    CHECK(error.file() == dir / "missing.txt");
    CHECK(std::string(error.what()) == (dir / "missing.txt").string() + ": " + error.problem());
    CHECK(error.problem() == "cannot open: No such file or directory");
  }
  try {
    read_file(dir.path());
    FAIL("read a directory");
  } catch (const FileError& error) {
    CHECK(contains(error.problem(), "Is a directory"));
  }
}

TEST_CASE("write_file_atomically replaces the contents and leaves no temporary file") {
  ScratchDir dir;
  write_file_atomically(dir / "a.txt", "first");
  CHECK(read_file(dir / "a.txt") == "first");
  write_file_atomically(dir / "a.txt", "second, longer");
  CHECK(read_file(dir / "a.txt") == "second, longer");
  write_file_atomically(dir / "a.txt", "");
  CHECK(read_file(dir / "a.txt").empty());
  CHECK(temporary_files_in(dir.path()) == 0);
}

TEST_CASE("a write that fails part way keeps the old contents and removes its temporary file") {
  ScratchDir dir;
  write_text(dir / "scene.off", "the old contents");
  const std::string big(1 << 20, 'x');
  {
    const FileSizeLimit limit(4096);
    CHECK_THROWS_AS(write_file_atomically(dir / "scene.off", big), FileError);
  }
  CHECK(read_file(dir / "scene.off") == "the old contents");
  CHECK(temporary_files_in(dir.path()) == 0);
}

TEST_CASE("a save into a directory that is gone throws FileError and leaves nothing behind") {
  ScratchDir dir;
  std::filesystem::create_directory(dir / "gone");
  std::filesystem::remove(dir / "gone");
  try {
    write_file_atomically(dir / "gone" / "mesh.obj", "v 0 0 0\n");
    FAIL("saved into a missing directory");
  } catch (const FileError& error) {
    CHECK(error.file() == dir / "gone" / "mesh.obj");
    CHECK(contains(error.what(), "No such file or directory"));
  }
  CHECK(temporary_files_in(dir.path()) == 0);
}

TEST_CASE("a save whose rename fails keeps what was there and removes its temporary file") {
  ScratchDir dir;
  // A non-empty directory cannot be replaced by a file.
  std::filesystem::create_directory(dir / "taken.off");
  write_text(dir / "taken.off" / "inside", "kept");
  CHECK_THROWS_AS(write_file_atomically(dir / "taken.off", "OFF\n"), FileError);
  CHECK(read_file(dir / "taken.off" / "inside") == "kept");
  CHECK(temporary_files_in(dir.path()) == 0);
}

TEST_CASE("a save whose folder is a file throws FileError and leaves that file alone") {
  // Refused for every user, root included (unlike a read-only folder, below).
  ScratchDir dir;
  write_text(dir / "notes", "kept");
  CHECK_THROWS_AS(write_file_atomically(dir / "notes" / "mesh.off", "new"), FileError);
  CHECK(read_file(dir / "notes") == "kept");
  CHECK(temporary_files_in(dir.path()) == 0);
}

// Root writes into read-only folders, so as root the save runs in a child that has become
// the unprivileged user nobody (65534), as a user's own session would be.
TEST_CASE("a save into a read-only directory throws FileError and keeps the old file") {
  ScratchDir dir;
  std::filesystem::create_directory(dir / "locked");
  write_text(dir / "locked" / "mesh.off", "old");
  const std::filesystem::path locked = dir / "locked";
  const std::filesystem::path target = locked / "mesh.off";
  if (::geteuid() != 0) {
    std::filesystem::permissions(
        locked, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    CHECK_THROWS_AS(write_file_atomically(target, "new"), FileError);
  } else {
    using std::filesystem::perms;
    std::filesystem::permissions(dir.path(), perms::owner_all | perms::group_read |
                                                 perms::group_exec | perms::others_read |
                                                 perms::others_exec);
    std::filesystem::permissions(locked, perms::owner_read | perms::owner_exec | perms::group_read |
                                             perms::group_exec | perms::others_read |
                                             perms::others_exec);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      // 0: refused with FileError; 1: the save went through; 2: could not become nobody;
      // 3: another exception.
      if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) _exit(2);
      try {
        write_file_atomically(target, "new");
        _exit(1);
      } catch (const FileError&) {
        _exit(0);
      } catch (...) {
        _exit(3);
      }
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
  }
  std::filesystem::permissions(locked, std::filesystem::perms::owner_all);
  CHECK(read_file(target) == "old");
  CHECK(temporary_files_in(locked) == 0);
}

TEST_CASE("a replaced file keeps its permissions") {
  ScratchDir dir;
  write_text(dir / "private.txt", "old");
  std::filesystem::permissions(dir / "private.txt", std::filesystem::perms::owner_read |
                                                        std::filesystem::perms::owner_write);
  write_file_atomically(dir / "private.txt", "new");
  CHECK(std::filesystem::status(dir / "private.txt").permissions() ==
        (std::filesystem::perms::owner_read | std::filesystem::perms::owner_write));
}

TEST_CASE("saving through a symbolic link replaces the file it points to") {
  ScratchDir dir;
  write_text(dir / "real.obj", "old");
  std::filesystem::create_symlink(dir / "real.obj", dir / "link.obj");
  write_file_atomically(dir / "link.obj", "new");
  CHECK(std::filesystem::is_symlink(dir / "link.obj"));
  CHECK(read_file(dir / "real.obj") == "new");
}

TEST_CASE("a temporary file left by a crashed save is neither reused nor touched") {
  ScratchDir dir;
  // A crash could leave "<name>.tmp-<pid>-0" behind; the next save must pick another name.
  const std::string leftover = "mesh.obj.tmp-" + std::to_string(::getpid()) + "-0";
  write_text(dir / leftover, "stale");
  write_file_atomically(dir / "mesh.obj", "fresh");
  CHECK(read_file(dir / "mesh.obj") == "fresh");
  CHECK(read_file(dir / leftover) == "stale");
}

}  // namespace a3d
