// Whole-file reads and crash-safe writes.
//
// write_file_atomically never leaves a half-written file under the final name: it writes a
// temporary file beside it, flushes it to disk, renames it over the target and syncs the
// directory, so after a crash the target holds either the old or the new contents.
#pragma once

#include "engine/error.h"

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace a3d {

// An I/O failure; what() names the file and the system's reason. Its kind is kCannotWrite,
// kBadInput when read_file could not read.
class FileError : public Error {
 public:
  FileError(const std::filesystem::path& file, const std::string& problem,
            ErrorKind kind = ErrorKind::kCannotWrite);
  const std::filesystem::path& file() const { return file_; }
  const std::string& problem() const { return problem_; }  // what() without the file name

 private:
  std::filesystem::path file_;
  std::string problem_;
};

std::string read_file(const std::filesystem::path& file);

// A whole file's bytes in a buffer that is never zeroed first: for a file of tens of
// megabytes (a million-face OFF), filling a string with zeros before the read cost as much as
// the read itself.
class FileBytes {
 public:
  std::string_view view() const { return {data_.get(), used_}; }
  // For the reader: the buffer's room and its growth, keeping what it holds.
  char* data() { return data_.get(); }
  std::size_t size() const { return size_; }
  void resize(std::size_t size);

 private:
  friend FileBytes read_file_bytes(const std::filesystem::path& file);
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;  // room
  std::size_t used_ = 0;  // bytes read
};
FileBytes read_file_bytes(const std::filesystem::path& file);
void write_file_atomically(const std::filesystem::path& file, std::string_view contents);

// The same guarantee for files that other code streams out (a video): reserve a fresh
// temporary file beside `file` (created empty, a name no other save uses), let the writer
// fill it, then commit it: flushed to disk, renamed over `file`, directory synced. Both throw
// FileError; a writer that gives up removes the temporary file itself.
std::filesystem::path reserve_temporary_beside(const std::filesystem::path& file);
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& file);

}  // namespace a3d
