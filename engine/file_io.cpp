#include "engine/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <string>

namespace a3d {

namespace {

std::string system_reason(int error) {
  return std::strerror(error);
}

// Closes the descriptor when the scope ends, so every early throw releases it.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() { close(); }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  // Returns the errno of a failed close (0 on success): close() can report a deferred
  // write error, which a save must not ignore.
  int close() {
    if (fd_ < 0) return 0;
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// Writes all of `data`, retrying short writes and interrupted calls; returns errno or 0.
int write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t written = ::write(fd, data.data(), data.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data.remove_prefix(static_cast<std::size_t>(written));
  }
  return 0;
}

// Saving through a symbolic link should replace the file it points to, not the link.
std::filesystem::path resolve_link(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::is_symlink(file, error)) return file;
  std::filesystem::path target = std::filesystem::canonical(file, error);
  return error ? file : target;
}

// Creates "<name>.tmp-<pid>-<n>" beside `target` with the first n not already taken, so
// concurrent saves (other processes, other threads) never share a temporary file.
int create_temporary(const std::filesystem::path& target, std::filesystem::path& temporary) {
  const std::string stem = target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-";
  for (int n = 0; n < 10000; ++n) {
    temporary = target.parent_path() / (stem + std::to_string(n));
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

// Keeps a replaced file's permissions; a new file gets the umask's default.
void copy_permissions(const std::filesystem::path& from, int to_fd) {
  struct stat status {};
  if (::stat(from.c_str(), &status) == 0) ::fchmod(to_fd, status.st_mode & 07777);
}

// Makes the rename itself durable. Some file systems cannot sync a directory (EINVAL);
// there the rename is as durable as the system allows.
int sync_directory(const std::filesystem::path& directory) {
  const std::filesystem::path dir = directory.empty() ? std::filesystem::path(".") : directory;
  FileDescriptor fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!fd.valid()) return errno;
  if (::fsync(fd.get()) != 0 && errno != EINVAL) return errno;
  return 0;
}

}  // namespace

FileError::FileError(const std::filesystem::path& file, const std::string& problem, ErrorKind kind)
    : Error(kind, file.string() + ": " + problem), file_(file), problem_(problem) {}

namespace {

// Reads the whole file into `contents` (a std::string or FileBytes: data(), size(),
// resize(n)) and returns how many bytes it holds.
template <class Buffer>
std::size_t read_whole_file(const std::filesystem::path& file, Buffer& contents) {
  FileDescriptor fd(::open(file.c_str(), O_RDONLY | O_CLOEXEC));
  if (!fd.valid())
    throw FileError(file, "cannot open: " + system_reason(errno), ErrorKind::kBadInput);
  struct stat status {};
  if (::fstat(fd.get(), &status) != 0)
    throw FileError(file, "cannot read: " + system_reason(errno), ErrorKind::kBadInput);
  if (S_ISDIR(status.st_mode))
    throw FileError(file, "cannot read: " + system_reason(EISDIR), ErrorKind::kBadInput);

  // The size is only a hint: the loop reads until end of file in case the file changes.
  if (S_ISREG(status.st_mode) && status.st_size > 0) {
    contents.resize(static_cast<std::size_t>(status.st_size));
  }
  std::size_t used = 0;
  while (true) {
    if (used == contents.size()) {
      // Full: a small read first tells the end of the file (the usual case) from a file that
      // grew, so a file read whole is not copied into a larger string only to learn that.
      char probe[4096];
      const ssize_t more = ::read(fd.get(), probe, sizeof probe);
      if (more < 0) {
        if (errno == EINTR) continue;
        throw FileError(file, "cannot read: " + system_reason(errno), ErrorKind::kBadInput);
      }
      if (more == 0) break;
      contents.resize(contents.size() + 65536);
      std::memcpy(contents.data() + used, probe, static_cast<std::size_t>(more));
      used += static_cast<std::size_t>(more);
      continue;
    }
    const ssize_t got = ::read(fd.get(), contents.data() + used, contents.size() - used);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw FileError(file, "cannot read: " + system_reason(errno), ErrorKind::kBadInput);
    }
    if (got == 0) break;
    used += static_cast<std::size_t>(got);
  }
  return used;
}

}  // namespace

std::string read_file(const std::filesystem::path& file) {
  std::string contents;
  contents.resize(read_whole_file(file, contents));
  return contents;
}

void FileBytes::resize(std::size_t size) {
  std::unique_ptr<char[]> bigger(new char[size]);
  if (size_ > 0) std::memcpy(bigger.get(), data_.get(), std::min(size, size_));
  data_ = std::move(bigger);
  size_ = size;
}

FileBytes read_file_bytes(const std::filesystem::path& file) {
  FileBytes contents;
  contents.used_ = read_whole_file(file, contents);
  return contents;
}

void write_file_atomically(const std::filesystem::path& file, std::string_view contents) {
  const std::filesystem::path target = resolve_link(file);
  std::filesystem::path temporary;
  FileDescriptor fd(create_temporary(target, temporary));
  if (!fd.valid()) {
    throw FileError(file, "cannot create a temporary file beside it: " + system_reason(errno));
  }
  copy_permissions(target, fd.get());

  auto fail = [&](const std::string& step, int error) {
    fd.close();
    ::unlink(temporary.c_str());
    throw FileError(file, step + ": " + system_reason(error));
  };
  if (const int error = write_all(fd.get(), contents)) fail("cannot write", error);
  if (::fsync(fd.get()) != 0) fail("cannot flush to disk", errno);
  if (const int error = fd.close()) fail("cannot write", error);
  if (::rename(temporary.c_str(), target.c_str()) != 0) fail("cannot replace", errno);
  if (const int error = sync_directory(target.parent_path())) {
    throw FileError(file, "saved, but cannot sync its directory: " + system_reason(error));
  }
}

std::filesystem::path reserve_temporary_beside(const std::filesystem::path& file) {
  const std::filesystem::path target = resolve_link(file);
  std::filesystem::path temporary;
  FileDescriptor fd(create_temporary(target, temporary));
  if (!fd.valid())
    throw FileError(file, "cannot create a temporary file beside it: " + system_reason(errno));
  copy_permissions(target, fd.get());
  return temporary;
}

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& file) {
  const std::filesystem::path target = resolve_link(file);
  FileDescriptor fd(::open(temporary.c_str(), O_RDWR | O_CLOEXEC));
  if (!fd.valid()) throw FileError(file, "cannot reopen what was written: " + system_reason(errno));
  if (::fsync(fd.get()) != 0)
    throw FileError(file, "cannot flush to disk: " + system_reason(errno));
  if (const int error = fd.close()) throw FileError(file, "cannot write: " + system_reason(error));
  if (::rename(temporary.c_str(), target.c_str()) != 0)
    throw FileError(file, "cannot replace: " + system_reason(errno));
  if (const int error = sync_directory(target.parent_path()))
    throw FileError(file, "saved, but cannot sync its directory: " + system_reason(error));
}

}  // namespace a3d
